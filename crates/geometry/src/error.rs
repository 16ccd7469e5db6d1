//! The crate's one error type.

/// Result alias of this crate.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// Everything that can be wrong with the input of a `linkwork-geometry` function.
///
/// Every variant names what was wrong (which quantity, which frame) and carries the offending
/// value, so that a message alone is enough to find the mistake.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A number that must be finite is NaN or infinite.
    #[error("{what} is not finite: {}", Num(*value))]
    NotFinite {
        /// Which quantity, e.g. `"roll angle"` or `"matrix[1][2]"`.
        what: String,
        /// The value found.
        value: f64,
    },

    /// A rotation axis of (numerically) zero length.
    #[error("rotation axis [{}, {}, {}] has zero length and cannot be normalised", Num(axis[0]), Num(axis[1]), Num(axis[2]))]
    ZeroAxis {
        /// The axis given.
        axis: [f64; 3],
    },

    /// A 3×3 matrix that is not orthonormal within the tolerance.
    #[error(
        "matrix is not orthonormal: the largest entry of RᵀR − I is {deviation:e} (tolerance {tolerance:e})"
    )]
    NotOrthonormal {
        /// `max |(RᵀR − I)ᵢⱼ|`.
        deviation: f64,
        /// The tolerance used.
        tolerance: f64,
    },

    /// An orthonormal matrix whose determinant is not +1 (a reflection).
    #[error("matrix is not a rotation: its determinant is {} (a rotation has +1)", Num(*determinant))]
    NotProperRotation {
        /// The determinant found.
        determinant: f64,
    },

    /// A 4×4 matrix whose last row is not `[0 0 0 1]` (perspective or scaling part).
    #[error(
        "matrix is not a rigid transform: its last row is [{}, {}, {}, {}], expected [0, 0, 0, 1]",
        Num(row[0]), Num(row[1]), Num(row[2]), Num(row[3])
    )]
    NotRigidBottomRow {
        /// The last row found.
        row: [f64; 4],
    },

    /// A quaternion whose norm is too far from one to be a rotation.
    #[error("quaternion is not a unit quaternion: its norm is {} (tolerance {tolerance:e})", Num(*norm))]
    QuaternionNotUnit {
        /// The norm found.
        norm: f64,
        /// Allowed `|norm − 1|`.
        tolerance: f64,
    },

    /// An Euler-angle sequence that does not parse.
    #[error(
        "unknown Euler sequence \"{0}\": expected three axis letters from x, y, z, all upper case \
         (intrinsic, e.g. \"ZYX\") or all lower case (extrinsic, e.g. \"xyz\"), no axis repeated \
         next to itself"
    )]
    UnknownEulerSequence(String),

    /// A 4×4 matrix that should be a differential transform Δ (or a twist matrix) but is not.
    #[error("matrix is not a differential transform Δ: {reason}")]
    NotDifferential {
        /// What is wrong, e.g. "the upper-left 3×3 block is not skew-symmetric (…)".
        reason: String,
    },

    /// A spatial inertia that is not physically valid.
    #[error("invalid inertia: {reason}")]
    InvalidInertia {
        /// What is wrong, with the offending numbers.
        reason: String,
    },

    /// A size or length of a geometric primitive that must be positive.
    #[error("{what} must be positive and finite, got {}", Num(*value))]
    NotPositive {
        /// Which quantity.
        what: String,
        /// The value found.
        value: f64,
    },

    /// A frame name that the frame graph does not know.
    #[error("unknown frame \"{0}\"")]
    UnknownFrame(String),

    /// A transform from a frame to itself.
    #[error("a transform needs two different frames, got \"{0}\" twice")]
    SelfTransform(String),

    /// A second transform between the same pair of frames.
    #[error("there is already a transform between \"{parent}\" and \"{child}\"")]
    DuplicateTransform {
        /// Parent frame of the new transform.
        parent: String,
        /// Child frame of the new transform.
        child: String,
    },

    /// No chain of known transforms joins two frames.
    #[error("frames \"{from}\" and \"{to}\" are not connected by known transforms")]
    Disconnected {
        /// Start frame.
        from: String,
        /// End frame.
        to: String,
    },

    /// The transform equation has no unknown to solve for.
    #[error("the transform equation has no unknown transform to solve for")]
    NoUnknown,

    /// The transform equation has more than one unknown.
    #[error(
        "the transform equation has {} unknown transforms ({}); exactly one can be solved for",
        unknowns.len(), unknowns.join(", ")
    )]
    TooManyUnknowns {
        /// The unknown transforms, as "parent→child" or by name.
        unknowns: Vec<String>,
    },

    /// A closed loop of known transforms that does not close within the tolerance.
    #[error(
        "the loop {} does not close: residual {translation:e} m and {rotation:e} rad \
         (tolerance {translation_tolerance:e} m, {rotation_tolerance:e} rad)",
        frames.join(" → ")
    )]
    InconsistentLoop {
        /// The frames around the loop, first frame repeated at the end.
        frames: Vec<String>,
        /// Translation residual, m.
        translation: f64,
        /// Rotation residual (angle of the residual rotation), rad.
        rotation: f64,
        /// Allowed translation residual, m.
        translation_tolerance: f64,
        /// Allowed rotation residual, rad.
        rotation_tolerance: f64,
    },

    /// A tolerance argument that is negative, NaN, or too large for the check to mean anything.
    #[error("{what} must be a finite number in [0, {max}], got {}", Num(*value))]
    InvalidTolerance {
        /// Which tolerance.
        what: &'static str,
        /// The value given.
        value: f64,
        /// The largest accepted value.
        max: f64,
    },

    /// A transform equation whose factor list is malformed.
    #[error("invalid transform equation: {0}")]
    InvalidEquation(String),
}

/// Formats a number for a message: plainly when it reads well that way (`0.25`, `-1`, `NaN`),
/// in scientific notation when it is very small or very large (`1e-200`, not 200 digits).
#[derive(Clone, Copy, Debug)]
pub struct Num(pub f64);

impl core::fmt::Display for Num {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let a = self.0.abs();
        if !self.0.is_finite() || a == 0.0 || (1e-4..1e15).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// Checks a tolerance argument: finite, non-negative and at most `max`.
pub(crate) fn ensure_tolerance(what: &'static str, value: f64, max: f64) -> Result<f64> {
    if value.is_finite() && (0.0..=max).contains(&value) {
        Ok(value)
    } else {
        Err(Error::InvalidTolerance { what, value, max })
    }
}

impl Error {
    /// A [`Error::NotFinite`] for `what`.
    pub(crate) fn not_finite(what: impl Into<String>, value: f64) -> Self {
        Error::NotFinite { what: what.into(), value }
    }
}

/// Returns `value` if it is finite, else [`Error::NotFinite`] naming `what`.
pub fn ensure_finite(what: &str, value: f64) -> Result<f64> {
    if value.is_finite() { Ok(value) } else { Err(Error::not_finite(what, value)) }
}

/// Checks that every entry of `values` is finite; the error names `what[index]`.
pub(crate) fn ensure_all_finite(what: &str, values: &[f64]) -> Result<()> {
    check_finite(what, values, Error::not_finite)
}

/// Whether every entry of `values` is finite: one branch-free pass (the comparisons are folded
/// with `&`, not short-circuited, so the loop vectorises), cheap enough for a hot path's output.
#[inline]
pub fn all_finite(values: &[f64]) -> bool {
    values.iter().fold(true, |ok, x| ok & x.is_finite())
}

/// Checks that every entry of `values` is finite; otherwise the error `not_finite` makes of the
/// entry's name (`what[i]`) and value. The one check behind every crate's `ensure_finite`, each
/// with its own error type.
///
/// # Errors
/// `not_finite("what[i]", value)` for the first NaN or infinite entry.
pub fn check_finite<E>(
    what: &str,
    values: &[f64],
    not_finite: impl FnOnce(String, f64) -> E,
) -> core::result::Result<(), E> {
    if all_finite(values) {
        return Ok(());
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(not_finite(format!("{what}[{i}]"), values[i])),
        None => Ok(()),
    }
}

/// The check of a vector sized by a model (`q` of length nq, `v` of length nv, …): a wrong
/// length is the caller's bug, so it panics.
///
/// # Panics
/// With `"{what} has length {got}, the model needs {want}"` when `got ≠ want`.
#[track_caller]
pub fn check_len(what: &str, got: usize, want: usize) {
    assert_eq!(got, want, "{what} has length {got}, the model needs {want}");
}
