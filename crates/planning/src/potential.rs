//! Potential fields (lecture 12): attractive and repulsive terms, local minima, escapes.
//!
//! The robot moves in a field of forces: the goal attracts, `F_goal(x) = −κ_ρ (x − x_goal)`,
//! and every obstacle within `ρ0` repels with the potential `U(x) = ½ η (1/ρ(x) − 1/ρ0)²`,
//! whose force is `η (1/ρ − 1/ρ0) (1/ρ²) dρ/dx` ([`PotentialField`]). The distances `ρ` and
//! their gradients come exactly from the world ([`ObstacleDistance`], for boxes, polygons and
//! the walls of the bounds).
//!
//! The method uses a heuristic and is fast enough for real time, but it is not complete: the
//! sum of the terms has local minima (a concave obstacle in front of the goal traps the
//! descent), a path that exists may not be found, and without a limit the search might not
//! end. [`plan_potential`] descends the field, detects where it stalls and escapes: by random
//! walks (Barraquand and Latombe's randomized path planner) or by a numerical navigation
//! function ([`NavigationGrid`], a wavefront that has no local minima but the goal).

mod descent;
mod distance;
mod field;
mod navigation;

pub use descent::{DescentOptions, Escape, PotentialReport, RandomWalk, Stop, plan_potential};
pub use distance::{BoundedWorld, ObstacleDistance, box_distance, polygon_distance};
pub use field::PotentialField;
pub use navigation::NavigationGrid;
