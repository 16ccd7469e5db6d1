#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
// The recursions index several joint-indexed buffers by the same joint index, and multiply
// 96-byte poses by reference so that the hot loops do not copy them.
#![allow(clippy::needless_range_loop, clippy::op_ref)]

pub mod analytic;
pub mod configuration;
mod data;
mod error;
pub mod fk;
pub mod hessian;
pub mod ik;
pub mod jacobian;
pub mod jacobian_analysis;
pub mod joint;
pub mod reachable;

pub use configuration::{clamp_to_limits, difference, integrate};
pub use data::Data;
pub use error::{Error, Result};
pub use fk::{
    check_configuration, forward_kinematics, forward_kinematics_acceleration,
    forward_kinematics_frames, forward_kinematics_velocity, frame_pose, update_frame_placements,
};
pub use jacobian::{
    Reference, compute_frame_jacobian, compute_joint_jacobians,
    compute_joint_jacobians_time_variation, frame_jacobian, frame_jacobian_from_placements,
    frame_jacobian_time_variation, joint_jacobian, point_jacobian,
};
