//! The hardware: the [`System`] trait that a robot, a plant or a simulator implements (as
//! ros2_control's `SystemInterface`), and [`Hardware`], which owns one, runs its lifecycle,
//! holds its interface buffers and checks every command mode switch and every command.

use linkwork_geometry::Pose;

use crate::error::{Error, Result};
use crate::interface::{CURRENT, EFFORT, Handle, InterfaceSet, POSITION, VELOCITY};
use crate::lifecycle::{LifecycleState, Transition};

/// A hardware component with state interfaces it fills and command interfaces it takes.
///
/// The lifecycle callbacks default to doing nothing. `read` and `write` run every control tick
/// and must not allocate; `t` is the time (s) of the tick and `period` (s) the time since the
/// previous one, both from the caller's deterministic clock.
pub trait System {
    /// The component's name, for messages.
    fn name(&self) -> &str;
    /// The names of its state interfaces (`joint1/position`, …), in buffer order; asked once.
    fn state_interface_names(&self) -> Vec<String>;
    /// The names of its command interfaces, in buffer order; asked once.
    fn command_interface_names(&self) -> Vec<String>;
    /// `Unconfigured → Inactive`: acquire what is needed (connections, buffers).
    ///
    /// # Errors
    /// Whatever the component cannot do; the component then goes through `on_error`.
    fn on_configure(&mut self) -> Result<()> {
        Ok(())
    }
    /// `Inactive → Unconfigured`: release it.
    ///
    /// # Errors
    /// As [`on_configure`](Self::on_configure).
    fn on_cleanup(&mut self) -> Result<()> {
        Ok(())
    }
    /// `Inactive → Active`: start (enable the drives).
    ///
    /// # Errors
    /// As [`on_configure`](Self::on_configure).
    fn on_activate(&mut self) -> Result<()> {
        Ok(())
    }
    /// `Active → Inactive`: stop (disable the drives, hold the brakes).
    ///
    /// # Errors
    /// As [`on_configure`](Self::on_configure).
    fn on_deactivate(&mut self) -> Result<()> {
        Ok(())
    }
    /// `→ Finalized`.
    ///
    /// # Errors
    /// As [`on_configure`](Self::on_configure).
    fn on_shutdown(&mut self) -> Result<()> {
        Ok(())
    }
    /// After a failed callback: `Ok` returns the component to `Unconfigured`, `Err` finalizes it.
    ///
    /// # Errors
    /// When the component cannot recover.
    fn on_error(&mut self) -> Result<()> {
        Ok(())
    }
    /// The active command interfaces changed (after [`Hardware`] checked the switch):
    /// `active[i]` for command interface `i`.
    ///
    /// # Errors
    /// A combination the hardware cannot run; the switch is then undone.
    fn command_modes_changed(&mut self, active: &[bool]) -> Result<()> {
        let _ = active;
        Ok(())
    }
    /// Fills `state` (one value per state interface).
    ///
    /// # Errors
    /// A failed read (a lost connection, a dynamics overflow).
    fn read(&mut self, t: f64, period: f64, state: &mut [f64]) -> Result<()>;
    /// Takes `command` (one value per command interface; only those with `active[i]` are
    /// meaningful, all finite).
    ///
    /// # Errors
    /// A failed write.
    fn write(&mut self, t: f64, period: f64, command: &[f64], active: &[bool]) -> Result<()>;

    /// A grasp: rigidly attaches the scene object `object` to link `link` where they are now,
    /// so that the object moves with the link until [`detach_object`](Self::detach_object).
    /// Returns `true` when the system simulates the object (a simulator's scene), `false` when
    /// it has no objects (the default: a robot, a plant without a scene), in which case the
    /// caller keeps track of the object itself.
    ///
    /// # Errors
    /// An object or link the system does not have, an object already attached.
    fn attach_object(&mut self, object: &str, link: &str) -> Result<bool> {
        let _ = (object, link);
        Ok(false)
    }
    /// A release: undoes [`attach_object`](Self::attach_object). Returns `true` when the system
    /// simulates the object, `false` when it has no objects (the default).
    ///
    /// # Errors
    /// An object the system does not have or that is not attached.
    fn detach_object(&mut self, object: &str) -> Result<bool> {
        let _ = object;
        Ok(false)
    }
    /// `X_W_O`: the pose of the scene object `object` in the world, when the system simulates
    /// it; `None` otherwise (the default).
    fn object_pose(&self, object: &str) -> Option<Pose> {
        let _ = object;
        None
    }
}

/// A [`System`] with its lifecycle state, its interface buffers and its active command modes.
pub struct Hardware<S: System> {
    system: S,
    name: String,
    state: LifecycleState,
    states: InterfaceSet,
    commands: InterfaceSet,
    active: Vec<bool>,
}

impl<S: System> Hardware<S> {
    /// Takes `system`, `Unconfigured`, with its interfaces allocated and no command mode active.
    ///
    /// # Errors
    /// [`Error::DuplicateInterface`] or [`Error::Invalid`] for the names it exports.
    pub fn new(system: S) -> Result<Self> {
        let name = system.name().to_owned();
        let states = InterfaceSet::new(&name, "state", system.state_interface_names())?;
        let commands = InterfaceSet::new(&name, "command", system.command_interface_names())?;
        let active = vec![false; commands.len()];
        Ok(Hardware { system, name, state: LifecycleState::Unconfigured, states, commands, active })
    }

    /// The lifecycle state.
    pub fn lifecycle_state(&self) -> LifecycleState {
        self.state
    }

    /// The component.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// The component, writable (for its own settings between ticks).
    pub fn system_mut(&mut self) -> &mut S {
        &mut self.system
    }

    /// The state interfaces and their values of the last [`read`](Self::read).
    pub fn states(&self) -> &InterfaceSet {
        &self.states
    }

    /// The command interfaces and their values for the next [`write`](Self::write).
    pub fn commands(&self) -> &InterfaceSet {
        &self.commands
    }

    /// The command interfaces, writable.
    pub fn commands_mut(&mut self) -> &mut InterfaceSet {
        &mut self.commands
    }

    /// Whether command interface `h` is active.
    pub fn is_active(&self, h: Handle) -> bool {
        self.active[h.0]
    }

    /// `configure`: `Unconfigured → Inactive`.
    ///
    /// # Errors
    /// [`Error::IllegalTransition`] from another state; [`Error::Hardware`] if `on_configure`
    /// fails (the component then went through `on_error`).
    pub fn configure(&mut self) -> Result<()> {
        self.transition(Transition::Configure)
    }

    /// `activate`: `Inactive → Active`.
    ///
    /// # Errors
    /// As [`configure`](Self::configure).
    pub fn activate(&mut self) -> Result<()> {
        self.transition(Transition::Activate)
    }

    /// `deactivate`: `Active → Inactive`.
    ///
    /// # Errors
    /// As [`configure`](Self::configure).
    pub fn deactivate(&mut self) -> Result<()> {
        self.transition(Transition::Deactivate)
    }

    /// `cleanup`: `Inactive → Unconfigured`.
    ///
    /// # Errors
    /// As [`configure`](Self::configure).
    pub fn cleanup(&mut self) -> Result<()> {
        self.transition(Transition::Cleanup)
    }

    /// `shutdown`: `→ Finalized`.
    ///
    /// # Errors
    /// As [`configure`](Self::configure).
    pub fn shutdown(&mut self) -> Result<()> {
        self.transition(Transition::Shutdown)
    }

    fn transition(&mut self, t: Transition) -> Result<()> {
        let Some(to) = t.target(self.state) else {
            return Err(Error::IllegalTransition {
                owner: self.name.clone(),
                from: self.state,
                transition: t,
            });
        };
        let result = match t {
            Transition::Configure => self.system.on_configure(),
            Transition::Cleanup => self.system.on_cleanup(),
            Transition::Activate => self.system.on_activate(),
            Transition::Deactivate => self.system.on_deactivate(),
            Transition::Shutdown => self.system.on_shutdown(),
        };
        match result {
            Ok(()) => {
                self.state = to;
                Ok(())
            }
            Err(e) => {
                self.state = match self.system.on_error() {
                    Ok(()) => LifecycleState::Unconfigured,
                    Err(_) => LifecycleState::Finalized,
                };
                Err(Error::Hardware {
                    owner: self.name.clone(),
                    during: t.callback(),
                    reason: e.to_string(),
                })
            }
        }
    }

    /// Starts the command interfaces `start` and stops `stop` (names), checked: each must be a
    /// command interface, those started not active and those stopped active, and per joint
    /// (interface prefix) an effort or current command excludes every other mode, while position
    /// and velocity may run together (velocity as feed-forward). The component may refuse the
    /// result in [`System::command_modes_changed`], and the switch is then undone.
    ///
    /// # Errors
    /// [`Error::UnknownInterface`] or [`Error::ModeConflict`] naming the joint and modes.
    pub fn switch_command_modes(&mut self, start: &[&str], stop: &[&str]) -> Result<()> {
        let conflict = |reason: String| Error::ModeConflict { owner: self.name.clone(), reason };
        let mut next = self.active.clone();
        for name in stop {
            let h = self.commands.handle(name)?;
            if !next[h.0] {
                return Err(conflict(format!("\"{name}\" is not active, so it cannot stop")));
            }
            next[h.0] = false;
        }
        for name in start {
            let h = self.commands.handle(name)?;
            if next[h.0] {
                return Err(conflict(format!("\"{name}\" is already active")));
            }
            next[h.0] = true;
        }
        // Per joint: the active modes must be {position}, {velocity}, {position, velocity},
        // {effort}, {current} or a custom interface alone.
        let names = self.commands.names();
        for (i, name) in names.iter().enumerate().filter(|(i, _)| next[*i]) {
            let (prefix, mode) = name.split_once('/').unwrap_or((name, ""));
            for (k, other) in names.iter().enumerate().filter(|(k, _)| *k != i && next[*k]) {
                let (p, m) = other.split_once('/').unwrap_or((other, ""));
                if p != prefix {
                    continue;
                }
                let together = matches!((mode, m), (POSITION, VELOCITY) | (VELOCITY, POSITION));
                if !together && k > i {
                    return Err(conflict(format!(
                        "joint \"{prefix}\" cannot take {mode} and {m} commands at once{}",
                        if [EFFORT, CURRENT].contains(&mode) || [EFFORT, CURRENT].contains(&m) {
                            " (an effort or current command excludes the others)"
                        } else {
                            ""
                        }
                    )));
                }
            }
        }
        self.system.command_modes_changed(&next).map_err(|e| conflict(e.to_string()))?;
        self.active = next;
        Ok(())
    }

    /// Reads the component's state into [`states`](Self::states); allowed when `Inactive` or
    /// `Active`. Does not allocate.
    ///
    /// # Errors
    /// [`Error::IllegalTransition`]-like [`Error::Hardware`] when not configured, and the
    /// component's own failure.
    pub fn read(&mut self, t: f64, period: f64) -> Result<()> {
        if !matches!(self.state, LifecycleState::Inactive | LifecycleState::Active) {
            return Err(self.not_running("read"));
        }
        self.system.read(t, period, self.states.values_mut())
    }

    /// Writes the active commands to the component; allowed when `Active`. Every active command
    /// must be finite. Does not allocate.
    ///
    /// # Errors
    /// [`Error::NotFinite`] naming the interface of a NaN or infinite active command,
    /// [`Error::Hardware`] when not active, and the component's own failure.
    pub fn write(&mut self, t: f64, period: f64) -> Result<()> {
        if self.state != LifecycleState::Active {
            return Err(self.not_running("write"));
        }
        let values = self.commands.values();
        let finite =
            values.iter().zip(&self.active).fold(true, |ok, (x, a)| ok & (!a | x.is_finite()));
        if !finite {
            let i =
                (0..values.len()).find(|&i| self.active[i] && !values[i].is_finite()).unwrap_or(0);
            return Err(Error::NotFinite {
                what: format!("{} command {}", self.name, self.commands.names()[i]),
                value: values[i],
            });
        }
        self.system.write(t, period, self.commands.values(), &self.active)
    }

    #[cold]
    fn not_running(&self, during: &'static str) -> Error {
        Error::Hardware {
            owner: self.name.clone(),
            during,
            reason: format!("the component is {}", self.state),
        }
    }
}
