#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod capture;
pub mod cop;
pub mod error;
pub mod footsteps;
pub mod lipm;
pub mod preview;
pub mod riccati;
pub mod support;
pub mod zmp;

pub use cop::{center_of_pressure, center_of_pressure_of_wrench};
pub use error::{Error, Result};
pub use footsteps::{FootstepPlan, GaitParams, Side, StepCommand};
pub use lipm::{G, Lipm, State, State2};
pub use preview::{PreviewController, PreviewGains, PreviewParams};
pub use support::{Foot, SupportPolygon, static_margin, zmp_margin};
pub use zmp::zmp;
