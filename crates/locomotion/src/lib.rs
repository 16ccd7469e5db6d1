#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod capture;
pub mod cop;
pub mod error;
pub mod lipm;
pub mod preview;
pub mod riccati;
pub mod support;
pub mod zmp;

pub use cop::{center_of_pressure, center_of_pressure_of_wrench};
pub use error::{Error, Result};
pub use lipm::{G, Lipm, State, State2};
pub use support::{Foot, SupportPolygon, static_margin, zmp_margin};
pub use zmp::zmp;
