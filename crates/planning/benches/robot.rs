//! The Panda among a table and a shelf (the `panda_table` example's problem): one RRT-Connect
//! plan, one state check and one batched motion check, with the sphere model and with the
//! links' capsules (parry). `cargo bench -p linkwork-planning --bench robot`.
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use linkwork_description::urdf::{UrdfOptions, read_urdf_str};
use linkwork_geometry::{Pose, Vector3};
use linkwork_planning::robot::{CollisionModel, RobotOptions, RobotWorld, Scene, Solid};
use linkwork_planning::{DEFAULT_RESOLUTION, PlanOptions, Problem, StateValidity, rrt_connect};

const PANDA: &str = include_str!(
    "../../description/tests/fixtures/erd/panda_description/urdf/panda_collision.urdf"
);

// The panda_table example's problem.
/// The hand in the lower compartment, pointing into the shelf.
const START: [f64; 7] = [-1.2488, 1.7581, 1.3376, -1.9036, 2.7038, 2.4308, -0.5474];
/// The hand in the compartment above.
const GOAL: [f64; 7] = [-1.2965, 1.1209, 1.6210, -1.9302, -2.8558, 2.5126, -0.5959];

/// A table (top and four legs) in front of the robot, and on it a shelf: two sides, a back,
/// a bottom, two boards and a top. Metres, the world frame at the robot's base.
fn scene() -> Result<Scene, linkwork_planning::Error> {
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

fn world(model: CollisionModel) -> RobotWorld {
    let panda =
        read_urdf_str(PANDA, "panda_collision.urdf", &UrdfOptions::default()).unwrap().model;
    let options = RobotOptions {
        joints: Some((1..=7).map(|i| format!("panda_joint{i}")).collect()),
        fixed: vec![("panda_finger_joint1".into(), 0.02), ("panda_finger_joint2".into(), 0.02)],
        collision_model: model,
        allowed_states: vec![vec![0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]],
        ..RobotOptions::default()
    };
    RobotWorld::new(panda, scene().unwrap(), options).unwrap()
}

fn bench(c: &mut Criterion) {
    for (name, model) in [("spheres", CollisionModel::Spheres), ("shapes", CollisionModel::Shapes)]
    {
        let w = world(model);
        let problem = Problem::new(
            w.bounds().unwrap(),
            w.clone(),
            START.to_vec(),
            GOAL.to_vec(),
            DEFAULT_RESOLUTION,
        )
        .unwrap();
        c.bench_function(&format!("robot/{name}/state check"), |b| {
            b.iter(|| black_box(w.is_valid(black_box(&START))))
        });
        let mut scratch = vec![0.0; 7];
        let mid: Vec<f64> = START.iter().zip(&GOAL).map(|(a, b)| a + 0.3 * (b - a)).collect();
        c.bench_function(&format!("robot/{name}/motion check"), |b| {
            b.iter(|| {
                let mut checks = 0;
                black_box(problem.motion_valid(&START, &mid, &mut scratch, &mut checks))
            })
        });
        let mut seed = 0;
        c.bench_function(&format!("robot/{name}/rrt-connect plan"), |b| {
            b.iter(|| {
                seed += 1;
                black_box(rrt_connect(&problem, &PlanOptions { seed, ..PlanOptions::default() }))
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
