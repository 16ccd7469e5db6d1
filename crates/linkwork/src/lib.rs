#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

/// Spatial mathematics: rotations, poses, frame graphs, differential motion, spatial algebra.
/// See [`linkwork_geometry`].
pub use linkwork_geometry as geometry;

/// Robot control (lecture 9): a ros2_control-shaped hardware interface with its lifecycle and
/// named interfaces, a mock system and a forward-dynamics plant. See [`linkwork_control`].
pub use linkwork_control as control;
/// The robot model: links, joints, inertias, limits; URDF and DH tables in and out; built-in
/// robots. See [`linkwork_description`].
pub use linkwork_description as description;
/// Rigid-body dynamics: inverse dynamics (RNEA), the mass matrix (CRBA), forward dynamics (ABA),
/// `M⁻¹`, gravity, centre of mass and energies. See [`linkwork_dynamics`].
pub use linkwork_dynamics as dynamics;
/// Forward kinematics, Jacobians, singularities, inverse kinematics (closed-form and numerical)
/// and workspaces. See [`linkwork_kinematics`].
pub use linkwork_kinematics as kinematics;
/// Walking (lecture 8): support polygons and stability margins, the centre of pressure and the
/// ZMP of a multibody motion, the linear inverted pendulum, support exchange and the capture
/// point. See [`linkwork_locomotion`].
pub use linkwork_locomotion as locomotion;
/// Path planning (lectures 10–12): convex polygons and Minkowski sums, C-obstacles, planning
/// problems with dense motion checks, sampling planners (RRT-Connect) with shortcutting. See
/// [`linkwork_planning`].
pub use linkwork_planning as planning;
/// Simulated hardware on rapier: a model as a reduced-coordinate multibody with contacts, a
/// ground and objects, behind the control crate's `System`. See [`linkwork_sim`].
#[cfg(feature = "sim")]
pub use linkwork_sim as sim;
/// Trajectory generation (lectures 6–7): trapezoidal profiles synchronised across joints,
/// polynomials, splines and B-splines, Bézier curves, jerk-limited motion, time-optimal path
/// parameterisation under velocity, acceleration and torque limits, Cartesian lines, arcs and
/// via points, pick-and-place, concatenation. See [`linkwork_trajectory`].
pub use linkwork_trajectory as trajectory;

/// The names most programs need, in one `use linkwork::prelude::*;`.
pub mod prelude {
    pub use crate::description::{Model, ModelBuilder, RootJoint, robots, urdf::UrdfOptions};
    pub use crate::geometry::{
        Decomposition, EulerSequence, Force, FrameGraph, Inertia, Isometry3, Matrix3, Matrix4,
        Motion, Point3, Pose, Rotation3, Rpy, TransformEquation, UnitQuaternion, Vector3,
    };
    pub use crate::kinematics::ik::{IkOptions, IkSolver};
    pub use crate::kinematics::{
        Data, Reference, compute_frame_jacobian, compute_joint_jacobians, forward_kinematics,
        forward_kinematics_frames, frame_pose,
    };
}
