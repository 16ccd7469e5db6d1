//! The crate's one error type.

use crate::lifecycle::{LifecycleState, Transition};

/// Result alias of this crate.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// What can go wrong in the hardware interface, the plants and the controllers, naming the
/// interface, joint, transition or value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An interface name that the system does not export.
    #[error("{owner} has no {kind} interface \"{name}\" (it has: {known})")]
    UnknownInterface {
        /// The system or controller asked.
        owner: String,
        /// `state` or `command`.
        kind: &'static str,
        /// The name asked for, e.g. `joint1/position`.
        name: String,
        /// The names it has (the first few).
        known: String,
    },
    /// Two interfaces of one kind with the same name.
    #[error("{owner} exports the {kind} interface \"{name}\" twice")]
    DuplicateInterface {
        /// The system.
        owner: String,
        /// `state` or `command`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A command interface already claimed by another controller.
    #[error("the command interface \"{interface}\" is already claimed by \"{by}\"")]
    AlreadyClaimed {
        /// The interface.
        interface: String,
        /// The controller that holds it.
        by: String,
    },
    /// A lifecycle transition that is not allowed from the current state.
    #[error("{owner}: cannot {transition} from the {from} state")]
    IllegalTransition {
        /// The system or controller.
        owner: String,
        /// The state it is in.
        from: LifecycleState,
        /// The transition asked for.
        transition: Transition,
    },
    /// A hardware callback (`on_configure`, `read`, …) failed.
    #[error("{owner}: {during} failed: {reason}")]
    Hardware {
        /// The system.
        owner: String,
        /// The callback, e.g. `on_activate` or `write`.
        during: &'static str,
        /// Why.
        reason: String,
    },
    /// Command modes that cannot be active together, or a switch that names a mode twice.
    #[error("{owner}: command mode switch refused: {reason}")]
    ModeConflict {
        /// The system.
        owner: String,
        /// Which joint and modes.
        reason: String,
    },
    /// A value that must be finite is not (a NaN command, an infinite gain).
    #[error("{what} is not finite: {value}")]
    NotFinite {
        /// Which value, e.g. `command joint2/effort`.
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
    /// An option or parameter out of its range.
    #[error("invalid {what}: {reason}")]
    Invalid {
        /// Which parameter, e.g. `substeps`.
        what: String,
        /// What is wrong and what would be valid.
        reason: String,
    },
    /// A joint left its path tolerance, or missed its goal tolerance.
    #[error(
        "{controller}: joint \"{joint}\" is {error:e} from its reference at t = {time} s, beyond \
         its {phase} tolerance {tolerance}"
    )]
    Tolerance {
        /// The controller that aborted.
        controller: String,
        /// `path` or `goal`.
        phase: &'static str,
        /// The joint.
        joint: String,
        /// Time since the trajectory's start (s).
        time: f64,
        /// The error (rad or m).
        error: f64,
        /// The tolerance exceeded.
        tolerance: f64,
    },
    /// A Cartesian reference the controller cannot turn into joint motion (its inverse
    /// kinematics did not converge: out of reach, or beyond a joint limit).
    #[error("{controller}: the reference at t = {time} s is unreachable: {reason}")]
    Unreachable {
        /// The controller.
        controller: String,
        /// Time of the update (s).
        time: f64,
        /// What the inverse kinematics reported.
        reason: String,
    },
    /// A model the plant cannot simulate (a floating base, a planar joint).
    #[error("unsupported model: {reason}")]
    Unsupported {
        /// Why.
        reason: String,
    },
    /// The robot's dynamics failed (an overflow, a singular mass matrix).
    #[error(transparent)]
    Dynamics(#[from] linkwork_dynamics::Error),
}
