#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod builder;
mod compile;
mod description;
mod error;
mod file;
mod joint;
mod joint_order;
mod mesh;
mod model;
mod validate;

pub mod dh;
pub mod robots;
pub mod urdf;

pub use builder::{ModelBuilder, RandomModel};
pub use description::{
    Calibration, Collision, Geometry, Inertial, Joint, JointDynamics, JointLimit, JointType, Link,
    Material, Mesh, Mimic, Origin, RobotDescription, SafetyController, Visual,
};
pub use error::{Error, Problem, Result, Warning, WarningKind};
pub use file::{DEFAULT_MAX_FILE_BYTES, read_file_bytes, read_text_file};
pub use joint::{JointAxis, JointKind};
pub use joint_order::JointOrder;
pub use mesh::{MAX_MESH_VERTICES, read_mesh_vertices};
pub use model::{
    Frame, FrameKind, JointModel, LIMIT_TOLERANCE, LimitViolation, Loaded, MimicJoint, Model,
    RootJoint,
};
