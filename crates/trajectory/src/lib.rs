#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
// Per-joint vectors (positions, velocities, limits) are indexed in parallel by the joint index.
#![allow(clippy::needless_range_loop)]

pub mod bezier;
pub mod bspline;
pub mod cartesian;
pub mod concatenation;
mod error;
pub mod interpolation;
pub mod jerk;
pub mod limits;
pub mod linear;
pub mod measures;
pub mod pick_place;
pub mod polynomial;
pub mod sinusoid;
pub mod spline;
pub mod topp;
pub mod torque;
mod trajectory;
pub mod trapezoid;
pub mod via;

pub use bezier::{Bezier, bernstein};
pub use bspline::{BSpline, BSplineBasis, Knots};
pub use cartesian::{
    BoundedDeviation, CartesianArc, CartesianLimits, CartesianLine, CartesianTrajectory,
    DeviationOptions, HoldPose, bounded_deviation,
};
pub use concatenation::Concatenation;
pub use error::{Error, Result, ensure_finite};
pub use interpolation::{Lagrange, Newton};
pub use jerk::{JerkLimited, JerkLimits, State};
pub use linear::LinearInterpolation;
pub use pick_place::{PickAndPlace, PickAndPlaceSpec};
pub use polynomial::{Blend, FormalTime, Polynomial, PolynomialSegment};
pub use sinusoid::Sinusoid;
pub use spline::{CubicSpline, WaypointVelocities};
pub use topp::{
    MAX_INTERVALS, MIN_INTERVALS_PER_PIECE, TimeOptimal, TimeOptimalOptions, TorqueLimits,
};
pub use trajectory::{
    Continuity, MAX_SERIES_VALUES, PiecewisePolynomial, PolynomialPiece, Sample, TimeSeries,
    Trajectory, ensure_representable, sample_series,
};
pub use trapezoid::{Synchronization, Trapezoid, TrapezoidMove};
pub use via::CartesianViaPath;
