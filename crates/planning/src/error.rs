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
    /// A program statement that cannot be done (refused before the robot moved, or a
    /// failure of the system while it ran).
    #[error("statement {index} ({op}): {reason}")]
    Statement {
        /// Its index in the program (from 0).
        index: usize,
        /// Its name (`movej`, `movel`, …).
        op: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A joint left its tolerance while a statement ran; the robot is held where it stopped.
    #[error(
        "statement {index} ({op}): joint \"{joint}\" is {error:.3e} from the reference at t = \
         {time:.3} s, beyond its {phase} tolerance {tolerance:.3e}"
    )]
    Tolerance {
        /// Its index in the program (from 0).
        index: usize,
        /// Its name.
        op: &'static str,
        /// `path` (while moving) or `goal` (after the end).
        phase: &'static str,
        /// The joint.
        joint: String,
        /// The controller manager's time (s).
        time: f64,
        /// `q_d − q` (rad or m).
        error: f64,
        /// The tolerance (rad or m).
        tolerance: f64,
    },
}

/// `Err(NotFinite)` for the first non-finite entry of `values`, named `what[i]`.
pub(crate) fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(Error::NotFinite { what: format!("{what}[{i}]"), value: values[i] }),
        None => Ok(()),
    }
}
