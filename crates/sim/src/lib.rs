#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod builder;
mod contacts;
mod convert;
mod error;
mod physics;
mod robot;
pub mod scene;
mod system;
mod tick;

pub use builder::{DriveGains, ImuSpec, MeshLoader, SimBuilder};
pub use contacts::{ContactPoint, Owner};
pub use error::{Error, Result};
pub use scene::{Ground, SceneObject, Shape, Surface};
pub use system::{BASE_INTERFACES, IMU_INTERFACES, RapierSystem};
