//! The crate's one error type.

/// Result alias of this crate.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// What can go wrong in dynamics, with the offending names and values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A value that must be finite is not.
    #[error("{what} is not finite: {value}")]
    NotFinite {
        /// Which value, e.g. `v[3]`.
        what: String,
        /// The value.
        value: f64,
    },
    /// A matrix that must be invertible (positive definite) is not.
    #[error("{what} is singular")]
    Singular {
        /// Which matrix, and where the factorisation failed.
        what: String,
    },
    /// An input that is out of range, e.g. a negative armature.
    #[error("invalid input: {reason}")]
    Invalid {
        /// What is wrong, with the value.
        reason: String,
    },
    /// A name lookup or model property failed (from `linkwork-description`).
    #[error(transparent)]
    Model(#[from] linkwork_description::Error),
}

/// Checks that every entry of `values` is finite; the error names `what[i]`.
pub fn ensure_finite(what: &str, values: &[f64]) -> Result<()> {
    linkwork_geometry::check_finite(what, values, |what, value| Error::NotFinite { what, value })
}
