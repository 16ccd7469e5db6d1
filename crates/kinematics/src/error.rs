//! The crate's one error type.

/// Result alias of this crate.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// What can go wrong in kinematics, with the offending names and values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A value that must be finite is not.
    #[error("{what} is not finite: {value}")]
    NotFinite {
        /// Which value, e.g. `q[3]` or `target translation[1]`.
        what: String,
        /// The value.
        value: f64,
    },
    /// A target no configuration reaches.
    #[error("unreachable: {reason}")]
    Unreachable {
        /// Why, with the numbers.
        reason: String,
    },
    /// A robot that a closed-form solver does not cover.
    #[error("not supported: {reason}")]
    Unsupported {
        /// The condition that fails.
        reason: String,
    },
    /// A matrix that must be invertible is singular.
    #[error("{what} is singular")]
    Singular {
        /// Which matrix.
        what: String,
    },
    /// A solver setting is out of range.
    #[error("invalid options: {reason}")]
    InvalidOptions {
        /// Which setting and its value.
        reason: String,
    },
    /// A vector does not have the length the model gives it.
    #[error("{what} has {found} values, expected {expected}")]
    Dimension {
        /// Which vector, e.g. `seed`.
        what: String,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        found: usize,
    },
    /// An index (of a frame, a joint) past the end of the model's list.
    #[error("{what} index {index} is out of range (the model has {len})")]
    Index {
        /// What is indexed, e.g. `frame`.
        what: &'static str,
        /// The index given.
        index: usize,
        /// How many there are.
        len: usize,
    },
    /// A name lookup or model property failed (from `linkwork-description`).
    #[error(transparent)]
    Model(#[from] linkwork_description::Error),
    /// A geometric value is invalid (from `linkwork-geometry`).
    #[error(transparent)]
    Geometry(#[from] linkwork_geometry::Error),
}

/// Checks that every entry of `values` is finite; the error names `what[i]`.
pub(crate) fn ensure_finite(what: &str, values: &[f64]) -> Result<()> {
    linkwork_geometry::check_finite(what, values, |what, value| Error::NotFinite { what, value })
}

/// A length (m) for messages: six decimals, or scientific notation beyond a million metres (a
/// target of 1e100 m is not printed as 101 digits).
pub(crate) fn metres(v: f64) -> String {
    if v.abs() < 1e6 { format!("{v:.6}") } else { format!("{v:.6e}") }
}
