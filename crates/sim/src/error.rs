//! The crate's one error type.

/// Result alias of this crate.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// What can go wrong building or running a simulation, naming the joint, link, object, tick or
/// value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A model the simulator cannot build (a planar joint).
    #[error("unsupported model: {reason}")]
    Unsupported {
        /// Why.
        reason: String,
    },
    /// An option, a scene object or a parameter out of its range.
    #[error("invalid {what}: {reason}")]
    Invalid {
        /// Which, e.g. `substeps` or `object "crate"`.
        what: String,
        /// What is wrong and what would be valid.
        reason: String,
    },
    /// A value that must be finite is not.
    #[error("{what} is not finite: {value}")]
    NotFinite {
        /// Which value, e.g. `positions[2]`.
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
    /// A name that is not a link, joint or object of the simulation.
    #[error("no {kind} \"{name}\" in {owner} (it has: {known})")]
    Unknown {
        /// `link`, `joint`, `object`.
        kind: &'static str,
        /// The name asked for.
        name: String,
        /// The robot or scene asked.
        owner: String,
        /// The names it has (the first few).
        known: String,
    },
    /// The simulation became unstable: a state that is not finite, or a body that left the
    /// bounds of the world.
    #[error("the simulation became unstable at tick {tick} (t = {time} s): {body} {reason}")]
    Unstable {
        /// The control tick at whose step it happened (0-based).
        tick: u64,
        /// Simulated time at the start of that tick (s).
        time: f64,
        /// The body (link or object name).
        body: String,
        /// What was found, e.g. `has a non-finite velocity`.
        reason: String,
    },
    /// The robot's dynamics (joint F/T sensors, the RNEA check) failed.
    #[error(transparent)]
    Dynamics(#[from] linkwork_dynamics::Error),
    /// The hardware interface refused something.
    #[error(transparent)]
    Control(#[from] linkwork_control::Error),
}

impl Error {
    /// As a hardware-interface error of `owner` during `during` (`read`, `write`).
    pub(crate) fn into_control(self, owner: &str, during: &'static str) -> linkwork_control::Error {
        match self {
            Error::Control(e) => e,
            e => linkwork_control::Error::Hardware {
                owner: owner.to_owned(),
                during,
                reason: e.to_string(),
            },
        }
    }
}
