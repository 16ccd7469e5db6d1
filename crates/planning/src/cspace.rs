//! Configuration-space maps (lecture 11): bitmaps of 2- and 3-DoF chains, rotation slices of a
//! polygon robot in SE(2).
//!
//! The notes build the configuration space of a robot among obstacles as a bitmap — one bit per
//! cell of a uniform grid over the joint ranges ("squares partitioning", the 2-DOF and 3-DOF
//! chains of poles) — and plan on it; they remark that serial computers manage a 3-DOF C-space
//! and massively parallel ones up to 6 DOF. Here:
//!
//! - [`JointGrid`] / [`JointAxis`]: the grid over 1 to [`MAX_AXES`] joint ranges (an axis of a
//!   continuous revolute joint spanning 2π wraps round); [`CSpaceMap`]: the bitmap, computed in
//!   parallel over the cores with rayon — bitwise the same as the serial result, whatever the
//!   number of threads, because every cell's bit depends on that cell alone — with its counts
//!   and an A* search over its free cells ([`CSpaceMap::search`], 3ᵈ − 1 neighbours: 8 in 2-D,
//!   26 in 3-D).
//! - [`PlanarChain`] / [`ChainWorld`]: a planar serial chain of thick links among the convex
//!   obstacles of a [`PolygonWorld`](crate::PolygonWorld): the exact test of one configuration,
//!   a conservative test of a whole cell (the links grown by how far any of their points can
//!   move inside the cell), its map, and [`ChainWorld::plan_on_map`], whose every returned path
//!   passed a dense re-check of the exact test.
//! - [`Se2Slices`]: a convex polygon robot that translates and rotates in the plane; for each of
//!   K angles the C-obstacle slice `CO(θₖ) = obstacle ⊕ (−R(θₖ)·robot)`, the exact test at the
//!   actual angle, and a conservative test over the angle interval `[θₖ, θₖ₊₁]`.
//! - [`svg`]: the 2-D map with a path, and the workspace with the arm along it, as SVG text.
//!
//! Any other robot with 2 to 6 joints (a [`linkwork_kinematics`] model, say) gets a map through
//! [`CSpaceMap::compute`] and a function of the cell (its centre and half-widths) with one
//! scratch state per worker thread.

mod chain;
mod geom;
mod grid;
mod se2;
mod search;
pub mod svg;

pub use chain::{ChainWorld, Contact, MapPlan, MapPlanOptions, PlanarChain};
pub use grid::{CSpaceMap, CellTest, JointAxis, JointGrid, MAX_AXES, MAX_CELLS};
pub use se2::Se2Slices;
pub use search::CellRoute;
