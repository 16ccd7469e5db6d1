//! The lifecycle of a hardware component or controller, as in ros2_control (ROS 2 managed
//! nodes): `Unconfigured → Inactive → Active`, back by `deactivate` and `cleanup`, and
//! `Finalized` at shutdown. A transition that the current state does not allow is an error, not
//! a panic; a callback that fails sends the component through `on_error`, which returns it to
//! `Unconfigured` when it recovers and to `Finalized` when it does not.

use core::fmt;

/// The primary states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LifecycleState {
    /// Created, not configured: no resources, no interfaces to read.
    Unconfigured,
    /// Configured: states can be read, commands are not written.
    Inactive,
    /// Running: read, update and write every tick.
    Active,
    /// Shut down; no transition leaves it.
    Finalized,
}

/// The transitions between the primary states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Transition {
    /// `Unconfigured → Inactive` (`on_configure`).
    Configure,
    /// `Inactive → Unconfigured` (`on_cleanup`).
    Cleanup,
    /// `Inactive → Active` (`on_activate`).
    Activate,
    /// `Active → Inactive` (`on_deactivate`).
    Deactivate,
    /// `Unconfigured | Inactive | Active → Finalized` (`on_shutdown`).
    Shutdown,
}

impl Transition {
    /// The state this transition leads to from `from`, or `None` where it is not allowed.
    pub fn target(self, from: LifecycleState) -> Option<LifecycleState> {
        use LifecycleState::*;
        match (self, from) {
            (Transition::Configure, Unconfigured) => Some(Inactive),
            (Transition::Cleanup, Inactive) => Some(Unconfigured),
            (Transition::Activate, Inactive) => Some(Active),
            (Transition::Deactivate, Active) => Some(Inactive),
            (Transition::Shutdown, Unconfigured | Inactive | Active) => Some(Finalized),
            _ => None,
        }
    }

    /// The name of the callback that runs during the transition.
    pub fn callback(self) -> &'static str {
        match self {
            Transition::Configure => "on_configure",
            Transition::Cleanup => "on_cleanup",
            Transition::Activate => "on_activate",
            Transition::Deactivate => "on_deactivate",
            Transition::Shutdown => "on_shutdown",
        }
    }
}

impl fmt::Display for LifecycleState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            LifecycleState::Unconfigured => "unconfigured",
            LifecycleState::Inactive => "inactive",
            LifecycleState::Active => "active",
            LifecycleState::Finalized => "finalized",
        })
    }
}

impl fmt::Display for Transition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Transition::Configure => "configure",
            Transition::Cleanup => "clean up",
            Transition::Activate => "activate",
            Transition::Deactivate => "deactivate",
            Transition::Shutdown => "shut down",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use LifecycleState::*;

    #[test]
    fn the_transition_table_is_ros2_controls() {
        let all = [Unconfigured, Inactive, Active, Finalized];
        let transitions = [
            Transition::Configure,
            Transition::Cleanup,
            Transition::Activate,
            Transition::Deactivate,
            Transition::Shutdown,
        ];
        let mut allowed = 0;
        for from in all {
            for t in transitions {
                if let Some(to) = t.target(from) {
                    allowed += 1;
                    assert_ne!(to, from, "{t} from {from}");
                }
            }
        }
        // configure, cleanup, activate, deactivate, and shutdown from three states.
        assert_eq!(allowed, 7);
        assert_eq!(Transition::Activate.target(Unconfigured), None);
        assert_eq!(Transition::Configure.target(Finalized), None);
        assert_eq!(Transition::Shutdown.target(Active), Some(Finalized));
    }
}
