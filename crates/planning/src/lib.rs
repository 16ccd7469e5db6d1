#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod benchmark;
pub mod bounding;
pub mod brep;
pub mod cells;
pub mod csg;
pub mod cspace;
mod error;
pub mod graph;
pub mod kdtree;
pub mod planners;
pub mod polygon;
pub mod potential;
pub mod prm;
pub mod program;
pub mod robot;
mod rrt;
pub mod rrt_star;
mod simplify;
pub mod space;
pub mod timing;
pub mod trapezoid;
pub mod visibility;
pub mod voronoi;
pub mod voxel;

pub use brep::BRep;
pub use cells::{Cell, Classify, Decomposition, Occupancy};
pub use error::{Error, Result};
pub use graph::{Graph, Route};
pub use planners::{
    PLANNERS, PlannerKind, PlannerSettings, Structure, plan_box_world, plan_sampling,
    planner_structure,
};
pub use polygon::{ConvexPolygon, convex_hull};
pub use rrt::{Plan, PlanOptions, rrt_connect};
pub use space::{AxisBox, BoxWorld, DEFAULT_RESOLUTION, Discretized, Problem, StateValidity};
pub use timing::{TimedPath, TimingOptions, time_parameterize};
pub use visibility::PolygonWorld;
