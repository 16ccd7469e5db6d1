//! The crate's one error type.

/// Result alias of this crate.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// What can be wrong with a planning problem or a geometric input, naming the coordinate,
/// obstacle, vertex or value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A value that must be finite is not.
    #[error("{what} is not finite: {value}")]
    NotFinite {
        /// Which value, e.g. `start[2]`.
        what: String,
        /// The value.
        value: f64,
    },
    /// A vector of the wrong length.
    #[error("{what} has {found} values, expected {expected}")]
    Dimension {
        /// Which vector.
        what: String,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        found: usize,
    },
    /// An input out of its range or inconsistent with the rest of the problem.
    #[error("invalid {what}: {reason}")]
    Invalid {
        /// Which input, e.g. `bounds` or `obstacle "wall"`.
        what: String,
        /// What is wrong and what would be valid.
        reason: String,
    },
    /// The start or the goal is not a valid state.
    #[error("the {which} {state:?} is not valid: {reason}")]
    InvalidEndpoint {
        /// `start` or `goal`.
        which: &'static str,
        /// The state.
        state: Vec<f64>,
        /// Why: outside the bounds (which coordinate) or in collision (with what).
        reason: String,
    },
}

/// `Err(NotFinite)` for the first non-finite entry of `values`, named `what[i]`.
pub(crate) fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(Error::NotFinite { what: format!("{what}[{i}]"), value: values[i] }),
        None => Ok(()),
    }
}
