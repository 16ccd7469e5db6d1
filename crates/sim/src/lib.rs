#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod builder;
mod contacts;
mod convert;
mod error;
mod faults;
mod ft;
mod physics;
mod record;
#[cfg(feature = "rerun")]
mod rerun_log;
mod robot;
pub mod scene;
mod system;
mod tick;

pub use builder::{DriveGains, ImuSpec, MAX_SIM_DOFS, MeshLoader, SimBuilder};
pub use contacts::{ContactPoint, Owner};
pub use error::{Error, Result};
pub use faults::{Fault, FaultEffect, FaultInjector, Stalled, Window};
pub use record::{OwnerNames, RecordFormat, Recorded, Recorder};
#[cfg(feature = "rerun")]
pub use rerun_log::{FORCE_ARROW_SCALE, RerunLog};
pub use scene::{Ground, SceneObject, Shape, Surface};
pub use system::{BASE_INTERFACES, IMU_INTERFACES, RapierSystem};
