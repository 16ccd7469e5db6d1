//! The `panda_table` problem, shared by the example and the `robot` bench: the Panda's
//! collision model, the start and the goal, the table with its shelf.

use linkwork_geometry::{Pose, Vector3};
use linkwork_planning::robot::{CollisionModel, RobotOptions, Scene, Solid};

/// franka_description's collision model (capsules as cylinders with end balls), from the
/// example-robot-data fixtures.
pub(crate) const PANDA: &str = include_str!(
    "../../../description/tests/fixtures/erd/panda_description/urdf/panda_collision.urdf"
);

/// The hand in the lower compartment, pointing into the shelf.
pub(crate) const START: [f64; 7] = [-1.2488, 1.7581, 1.3376, -1.9036, 2.7038, 2.4308, -0.5474];
/// The hand in the compartment above.
pub(crate) const GOAL: [f64; 7] = [-1.2965, 1.1209, 1.6210, -1.9302, -2.8558, 2.5126, -0.5959];

/// A table (top and four legs) in front of the robot, and on it a shelf: two sides, a back,
/// a bottom, two boards and a top. Metres, the world frame at the robot's base.
pub(crate) fn scene() -> Result<Scene, linkwork_planning::Error> {
    let mut s = Scene::new().with_box("table top", [0.8, 1.4, 0.04], [0.7, 0.0, -0.02])?;
    for (i, (x, y)) in [(0.35, -0.65), (0.35, 0.65), (1.05, -0.65), (1.05, 0.65)].iter().enumerate()
    {
        s = s.with_box(format!("table leg {i}"), [0.05, 0.05, 0.7], [*x, *y, -0.39])?;
    }
    let (x0, depth, width, height) = (0.55, 0.35, 1.0, 0.8);
    let xc = x0 + depth / 2.0;
    s = s
        .with_box("shelf side left", [depth, 0.02, height], [xc, width / 2.0, height / 2.0])?
        .with_box("shelf side right", [depth, 0.02, height], [xc, -width / 2.0, height / 2.0])?
        .with_box("shelf back", [0.02, width, height], [x0 + depth, 0.0, height / 2.0])?;
    for (name, z) in [("shelf bottom", 0.01), ("shelf board", 0.3), ("shelf top", height)] {
        s = s.with_box(name, [depth, width, 0.02], [xc, 0.0, z])?;
    }
    // A lamp post behind the robot, as a cylinder.
    s.with_obstacle(
        "post",
        Solid::Cylinder { radius: 0.04, length: 1.5 },
        Pose::from_translation(Vector3::new(-0.45, 0.35, 0.4)),
    )
}

/// The planned joints (panda_joint1 … 7), the fingers fixed half open, `model`'s geometry, and
/// the home pose's touching pairs not checked (the capsules of neighbouring links overlap there
/// by design).
pub(crate) fn options(model: CollisionModel) -> RobotOptions {
    RobotOptions {
        joints: Some((1..=7).map(|i| format!("panda_joint{i}")).collect()),
        fixed: vec![("panda_finger_joint1".into(), 0.02), ("panda_finger_joint2".into(), 0.02)],
        collision_model: model,
        allowed_states: vec![vec![0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]],
        ..RobotOptions::default()
    }
}
