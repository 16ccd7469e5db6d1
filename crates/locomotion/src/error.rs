//! The crate's one error type.

/// Result alias of this crate.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// What can be wrong with a walking input, naming the value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A value that must be finite is not.
    #[error("{what} is not finite: {value}")]
    NotFinite {
        /// Which value, e.g. `contacts[3][0]`.
        what: String,
        /// The value.
        value: f64,
    },
    /// A result that is not finite for finite inputs (they are too large or too small for f64).
    #[error("the {what} overflows f64 for these inputs")]
    Overflow {
        /// Which result, e.g. `margin`.
        what: String,
    },
    /// A solver that could not solve (a target out of reach, a problem it could not set up).
    #[error("{what} not solved: {reason}")]
    Unsolved {
        /// Which solver, e.g. `whole-body IK`.
        what: String,
        /// Its status or the reason.
        reason: String,
    },
    /// The simulator refused an input or became unstable (feature `sim`).
    #[error("simulation: {reason}")]
    Simulation {
        /// What the simulator said.
        reason: String,
    },
    /// An input out of its range.
    #[error("invalid {what}: {reason}")]
    Invalid {
        /// Which input, e.g. `z_c`.
        what: String,
        /// What is wrong and what would be valid.
        reason: String,
    },
}

/// `Err(NotFinite)` naming the first value of `values` that is NaN or infinite.
pub(crate) fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    linkwork_geometry::check_finite(what, values, |what, value| Error::NotFinite { what, value })
}

/// `Err(NotFinite)` or `Err(Invalid)` unless `value` is finite and above zero.
pub(crate) fn check_positive(what: &str, value: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(Error::NotFinite { what: what.into(), value });
    }
    if value > 0.0 {
        Ok(())
    } else {
        Err(Error::Invalid { what: what.into(), reason: format!("{value} must be above 0") })
    }
}

/// `Err(Overflow)` naming `what` unless every one of `values` is finite.
pub(crate) fn check_result(what: &str, values: &[f64]) -> Result<()> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::Overflow { what: what.into() })
    }
}
