//! `Instrumented`: the sensors and actuators of a real robot around any [`System`] — a
//! [`SensorChain`] on a joint's position state (delay, quantisation, noise; its velocity state
//! becomes the chain's estimate) and an [`ActuatorChain`] on its effort command (delay, drive,
//! clamp, friction), so that a controller sees what an encoder would report and its torques
//! arrive as a motor would deliver them.

use crate::actuator::ActuatorChain;
use crate::error::{Error, Result};
use crate::interface::{EFFORT, POSITION, VELOCITY, interface_name};
use crate::sensor::SensorChain;
use crate::system::System;

struct Sensed {
    position: usize,
    velocity: Option<usize>,
    chain: SensorChain,
}

struct Actuated {
    command: usize,
    position: usize,
    velocity: usize,
    chain: ActuatorChain,
}

/// A [`System`] whose joints' states pass through sensor chains and whose effort commands pass
/// through actuator chains: a [`SensorChain`] on a joint's position state (delay, quantisation,
/// noise; its velocity state becomes the chain's estimate) and an [`ActuatorChain`] on its
/// effort command (delay, drive, clamp, friction), so that a controller sees what an encoder
/// would report and its torques arrive as a motor would deliver them. Its interfaces are the
/// inner system's.
pub struct Instrumented<S> {
    inner: S,
    states: Vec<String>,
    commands: Vec<String>,
    sensed: Vec<Sensed>,
    actuated: Vec<Actuated>,
    /// The inner system's last state, before the sensors (what the actuators act on).
    truth: Vec<f64>,
    command: Vec<f64>,
}

fn find(names: &[String], name: &str, owner: &str, kind: &'static str) -> Result<usize> {
    names.iter().position(|n| n == name).ok_or_else(|| Error::UnknownInterface {
        owner: owner.into(),
        kind,
        name: name.into(),
        known: names.iter().take(6).cloned().collect::<Vec<_>>().join(", "),
    })
}

impl<S: System> Instrumented<S> {
    /// `inner` without sensors or actuators (a pass-through).
    pub fn new(inner: S) -> Self {
        let (states, commands) = (inner.state_interface_names(), inner.command_interface_names());
        Instrumented {
            truth: vec![0.0; states.len()],
            command: vec![0.0; commands.len()],
            inner,
            states,
            commands,
            sensed: Vec::new(),
            actuated: Vec::new(),
        }
    }

    /// Measures joint `joint`'s position through `chain` (and reports the chain's velocity
    /// estimate on its velocity state, if it has one).
    ///
    /// # Errors
    /// [`Error::UnknownInterface`] when the system has no `<joint>/position` state,
    /// [`Error::Invalid`] for a joint given a sensor twice.
    pub fn with_sensor(mut self, joint: &str, chain: SensorChain) -> Result<Self> {
        let position =
            find(&self.states, &interface_name(joint, POSITION), self.inner.name(), "state")?;
        if self.sensed.iter().any(|s| s.position == position) {
            return Err(Error::Invalid {
                what: format!("sensor of {joint}"),
                reason: "given twice".into(),
            });
        }
        let velocity = self.states.iter().position(|n| *n == interface_name(joint, VELOCITY));
        self.sensed.push(Sensed { position, velocity, chain });
        Ok(self)
    }

    /// Delivers joint `joint`'s effort command through `chain`.
    ///
    /// # Errors
    /// [`Error::UnknownInterface`] when the system has no `<joint>/effort` command or no
    /// position and velocity states for the joint, [`Error::Invalid`] for a joint given an
    /// actuator twice.
    pub fn with_actuator(mut self, joint: &str, chain: ActuatorChain) -> Result<Self> {
        let owner = self.inner.name().to_owned();
        let command = find(&self.commands, &interface_name(joint, EFFORT), &owner, "command")?;
        if self.actuated.iter().any(|a| a.command == command) {
            return Err(Error::Invalid {
                what: format!("actuator of {joint}"),
                reason: "given twice".into(),
            });
        }
        let position = find(&self.states, &interface_name(joint, POSITION), &owner, "state")?;
        let velocity = find(&self.states, &interface_name(joint, VELOCITY), &owner, "state")?;
        self.actuated.push(Actuated { command, position, velocity, chain });
        Ok(self)
    }

    /// The inner system.
    pub fn inner(&self) -> &S {
        &self.inner
    }

    /// The inner system, mutably.
    pub fn inner_mut(&mut self) -> &mut S {
        &mut self.inner
    }

    /// The inner system's state interfaces at the last read, before the sensors.
    pub fn true_state(&self) -> &[f64] {
        &self.truth
    }
}

impl<S: System> System for Instrumented<S> {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn state_interface_names(&self) -> Vec<String> {
        self.states.clone()
    }
    fn command_interface_names(&self) -> Vec<String> {
        self.commands.clone()
    }
    fn on_configure(&mut self) -> Result<()> {
        self.inner.on_configure()
    }
    fn on_cleanup(&mut self) -> Result<()> {
        self.inner.on_cleanup()
    }
    fn on_activate(&mut self) -> Result<()> {
        self.inner.on_activate()
    }
    fn on_deactivate(&mut self) -> Result<()> {
        self.inner.on_deactivate()
    }
    fn on_shutdown(&mut self) -> Result<()> {
        self.inner.on_shutdown()
    }
    fn on_error(&mut self) -> Result<()> {
        self.inner.on_error()
    }
    fn command_modes_changed(&mut self, active: &[bool]) -> Result<()> {
        self.inner.command_modes_changed(active)
    }

    fn attach_object(&mut self, object: &str, link: &str) -> Result<bool> {
        self.inner.attach_object(object, link)
    }
    fn detach_object(&mut self, object: &str) -> Result<bool> {
        self.inner.detach_object(object)
    }
    fn object_pose(&self, object: &str) -> Option<linkwork_geometry::Pose> {
        self.inner.object_pose(object)
    }

    fn read(&mut self, t: f64, period: f64, state: &mut [f64]) -> Result<()> {
        self.inner.read(t, period, state)?;
        self.truth.copy_from_slice(state);
        for s in &mut self.sensed {
            let (p, v) = s.chain.measure(state[s.position], period);
            state[s.position] = p;
            if let Some(i) = s.velocity {
                state[i] = v;
            }
        }
        Ok(())
    }

    fn write(&mut self, t: f64, period: f64, command: &[f64], active: &[bool]) -> Result<()> {
        self.command.copy_from_slice(command);
        for a in &mut self.actuated {
            if active[a.command] {
                let (q, qd) = (self.truth[a.position], self.truth[a.velocity]);
                self.command[a.command] = a.chain.torque(command[a.command], q, qd, period);
            }
        }
        self.inner.write(t, period, &self.command, active)
    }
}
