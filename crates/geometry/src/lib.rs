#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod error;

pub mod differential;
pub mod euler;
pub mod frame_graph;
pub mod pose;
pub mod quaternion;
pub mod random;
pub mod rotation;
pub mod se3;
pub mod so3;
pub mod spatial;
pub mod testing;
pub mod transform_equation;
pub mod trig;

#[cfg(feature = "serde")]
mod serde_impls;

pub use error::{Error, Num, Result, all_finite, check_finite, check_len, ensure_finite};
pub use euler::{Axis, Decomposition, EulerKind, EulerSequence, Rpy};
pub use frame_graph::{FrameGraph, LoopTolerance, Residual, Solution};
pub use pose::Pose;
pub use spatial::{Force, Inertia, Motion};
pub use transform_equation::TransformEquation;

/// The nalgebra this crate is built on, so that dependants use the very same types.
pub use nalgebra;
pub use nalgebra::{
    Isometry3, Matrix3, Matrix4, Matrix6, Point3, Rotation3, Unit, UnitQuaternion, Vector3, Vector6,
};
