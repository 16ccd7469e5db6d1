#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

mod error;
pub mod kdtree;
pub mod polygon;
mod rrt;
mod simplify;
pub mod space;

pub use error::{Error, Result};
pub use polygon::{ConvexPolygon, convex_hull};
pub use rrt::{Plan, PlanOptions, rrt_connect};
pub use space::{AxisBox, BoxWorld, DEFAULT_RESOLUTION, Discretized, Problem, StateValidity};
