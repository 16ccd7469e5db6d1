//! The crate's one error type.

use linkwork_geometry::Num;

/// Result alias of this crate.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// What can go wrong when a trajectory is built, with the offending joint, segment and value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A value that must be finite is not.
    #[error("{what} is not finite: {}", Num(*value))]
    NotFinite {
        /// Which value, e.g. `q0[3]`.
        what: String,
        /// The value.
        value: f64,
    },
    /// A limit (velocity, acceleration, jerk, torque) or a duration that must be positive is not.
    #[error("{what} must be positive and finite, got {}", Num(*value))]
    NotPositive {
        /// Which limit, e.g. `max_velocity[2]` or `duration`.
        what: String,
        /// The value.
        value: f64,
    },
    /// Vectors that must have one entry per joint disagree.
    #[error("{what} has {found} entries, expected {expected}")]
    Dimension {
        /// Which vector.
        what: String,
        /// The length it should have.
        expected: usize,
        /// The length it has.
        found: usize,
    },
    /// No motion of the requested kind reaches the target within the limits.
    #[error("joint {joint}: {reason}")]
    Infeasible {
        /// The joint (index into the vectors).
        joint: usize,
        /// Why, with the numbers.
        reason: String,
    },
    /// Two pieces do not join: the later one does not start where the earlier one ends.
    #[error(
        "segment {segment} starts away from the end of segment {previous}: joint {joint} {quantity} jumps by {gap:e}"
    )]
    Discontinuous {
        /// The earlier piece.
        previous: usize,
        /// The later piece.
        segment: usize,
        /// The joint whose value jumps.
        joint: usize,
        /// `position` (a jump in velocity or higher only lowers the continuity class).
        quantity: &'static str,
        /// The size of the jump.
        gap: f64,
    },
    /// A Cartesian pose that inverse kinematics cannot reach.
    #[error("unreachable at path parameter {parameter}: {reason}")]
    Unreachable {
        /// Where on the path (0 … 1).
        parameter: f64,
        /// Why, with the IK errors.
        reason: String,
    },
    /// A configuration on the path where the Jacobian is singular (Cartesian velocities would
    /// need unbounded joint velocities).
    #[error(
        "singular configuration at path parameter {parameter}: smallest singular value {min_singular_value:e}"
    )]
    Singular {
        /// Where on the path (0 … 1).
        parameter: f64,
        /// The Jacobian's smallest singular value there.
        min_singular_value: f64,
    },
    /// Neighbouring knots of a Cartesian path whose IK solutions lie on different branches: a
    /// joint jumps.
    #[error("configuration change near path parameter {parameter}: joint {joint} jumps by {step}")]
    ConfigurationChange {
        /// Where on the path (0 … 1).
        parameter: f64,
        /// The joint (index into q).
        joint: usize,
        /// The jump (rad or m).
        step: f64,
    },
    /// A path the limits do not let traverse at some place (a time-optimal parameterisation
    /// found no admissible path speed there).
    #[error("the path cannot be traversed at s = {parameter}: {reason}")]
    NotTraversable {
        /// The path parameter `s` where it fails.
        parameter: f64,
        /// Why, with the numbers.
        reason: String,
    },
    /// A trajectory whose values cannot be represented: the inputs are finite, but a
    /// coefficient, a derivative or a duration computed from them overflows f64 (a distance of
    /// 1e300 rad, a duration of 1e-300 s).
    #[error("{what} overflows: {reason}")]
    Overflow {
        /// Which trajectory and part, e.g. `joint 0's jerk on piece 2`.
        what: String,
        /// Which inputs make it so, and what would be valid.
        reason: String,
    },
    /// A sampled series that would hold more values than the limit.
    #[error(
        "{} samples of {dimension} coordinates exceed the limit of {} values per quantity; use dt ≥ {}",
        Num(*samples),
        Num(*limit),
        Num(*min_dt)
    )]
    TooManySamples {
        /// The samples asked for (duration / dt + 1).
        samples: f64,
        /// Coordinates per sample.
        dimension: usize,
        /// The limit on samples × coordinates.
        limit: f64,
        /// The smallest period within the limit (s).
        min_dt: f64,
    },
    /// The robot's dynamics cannot be evaluated on the trajectory: a torque overflows f64 (or an
    /// input of the dynamics is not finite) at the named place.
    #[error("the joint torques at {at}: {source}")]
    Dynamics {
        /// Where, e.g. `s = 0.25` or `t = 1.5 s`.
        at: String,
        /// The dynamics error, naming the quantity.
        source: linkwork_dynamics::Error,
    },
    /// Knots or times that must increase do not, or a sequence is too short.
    #[error("{what}: {reason}")]
    Sequence {
        /// Which sequence, e.g. `times` or `knots`.
        what: String,
        /// What is wrong, with the index and values.
        reason: String,
    },
}

/// Checks that every entry of `values` is finite; the error names `what[i]`.
pub fn ensure_finite(what: &str, values: &[f64]) -> Result<()> {
    linkwork_geometry::check_finite(what, values, |what, value| Error::NotFinite { what, value })
}

/// Checks that every entry of `values` is positive and finite; the error names `what[i]`.
pub(crate) fn ensure_positive(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        Some(i) => Err(Error::NotPositive { what: format!("{what}[{i}]"), value: values[i] }),
        None => Ok(()),
    }
}

/// Checks that `values` has `expected` entries.
pub(crate) fn ensure_len(what: &str, values: &[f64], expected: usize) -> Result<()> {
    if values.len() == expected {
        Ok(())
    } else {
        Err(Error::Dimension { what: what.to_owned(), expected, found: values.len() })
    }
}

/// Checks that a duration is positive and finite.
pub(crate) fn ensure_duration(what: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::NotPositive { what: what.to_owned(), value })
    }
}
