#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod brep;
pub mod cells;
mod error;
pub mod graph;
pub mod kdtree;
pub mod planners;
pub mod polygon;
mod rrt;
mod simplify;
pub mod space;
pub mod visibility;

pub use brep::BRep;
pub use cells::{Cell, Classify, Decomposition, Occupancy};
pub use error::{Error, Result};
pub use graph::{Graph, Route};
pub use planners::{PLANNERS, PlannerKind, PlannerSettings, plan_box_world};
pub use polygon::{ConvexPolygon, convex_hull};
pub use rrt::{Plan, PlanOptions, rrt_connect};
pub use space::{AxisBox, BoxWorld, DEFAULT_RESOLUTION, Discretized, Problem, StateValidity};
pub use visibility::PolygonWorld;
