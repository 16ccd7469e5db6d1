//! `MockSystem`: hardware that mirrors its commands to its states, as ros2_control's
//! `mock_components/GenericSystem` — for testing controllers and the manager without a plant.

use linkwork_description::Model;

use crate::error::{Error, Result};
use crate::joints::{joint_interfaces, plant_joints};
use crate::system::System;

/// Per joint: state and command interfaces `position`, `velocity`, `effort`. On `write`, an
/// active position command becomes the position state (plus [`position_offset`]); an active
/// velocity command becomes the velocity state and, without a position command, is integrated
/// into the position over the period; an active effort command becomes the effort state.
/// Without a velocity command the velocity state is the position's change over the period.
///
/// [`position_offset`]: MockSystem::with_position_offset
#[derive(Debug, Clone)]
pub struct MockSystem {
    name: String,
    joints: Vec<String>,
    offset: f64,
    /// position, velocity, effort per joint.
    state: Vec<f64>,
}

impl MockSystem {
    /// A mock of the joints `joints` (names), at zero.
    ///
    /// # Errors
    /// [`Error::Invalid`] for no joints or a name with a `/`.
    pub fn new(name: &str, joints: &[&str]) -> Result<Self> {
        if joints.is_empty() || joints.iter().any(|j| j.is_empty() || j.contains('/')) {
            return Err(Error::Invalid {
                what: format!("joints of mock \"{name}\""),
                reason: format!("need at least one name without '/', got {joints:?}"),
            });
        }
        Ok(MockSystem {
            name: name.into(),
            joints: joints.iter().map(|j| (*j).to_owned()).collect(),
            offset: 0.0,
            state: vec![0.0; 3 * joints.len()],
        })
    }

    /// A mock of the moving joints of `model`.
    ///
    /// # Errors
    /// As [`DynamicsSystem::new`](crate::DynamicsSystem::new) for models it cannot expose.
    pub fn for_model(model: &Model) -> Result<Self> {
        let joints = plant_joints(model)?;
        let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
        Self::new(model.name(), &names)
    }

    /// Position states follow position commands shifted by `offset` (rad or m): a tracking
    /// error a controller must see.
    pub fn with_position_offset(mut self, offset: f64) -> Self {
        self.offset = offset;
        self
    }

    /// Sets joint `k`'s position and velocity state (rad or m, rad/s or m/s).
    ///
    /// # Errors
    /// [`Error::Dimension`]-like [`Error::Invalid`] for `k` out of range, [`Error::NotFinite`].
    pub fn set_joint(&mut self, k: usize, position: f64, velocity: f64) -> Result<()> {
        if k >= self.joints.len() {
            return Err(Error::Invalid {
                what: "joint index".into(),
                reason: format!("{k} is out of range (the mock has {})", self.joints.len()),
            });
        }
        for (what, x) in [("position", position), ("velocity", velocity)] {
            if !x.is_finite() {
                return Err(Error::NotFinite {
                    what: format!("{} {what}", self.joints[k]),
                    value: x,
                });
            }
        }
        self.state[3 * k] = position;
        self.state[3 * k + 1] = velocity;
        Ok(())
    }
}

impl System for MockSystem {
    fn name(&self) -> &str {
        &self.name
    }

    fn state_interface_names(&self) -> Vec<String> {
        joint_interfaces(self.joints.iter().map(String::as_str))
    }

    fn command_interface_names(&self) -> Vec<String> {
        self.state_interface_names()
    }

    fn read(&mut self, _t: f64, _period: f64, state: &mut [f64]) -> Result<()> {
        state.copy_from_slice(&self.state);
        Ok(())
    }

    fn write(&mut self, _t: f64, period: f64, command: &[f64], active: &[bool]) -> Result<()> {
        for k in 0..self.joints.len() {
            let (p, v, e) = (3 * k, 3 * k + 1, 3 * k + 2);
            let old = self.state[p];
            if active[p] {
                self.state[p] = command[p] + self.offset;
            } else if active[v] {
                self.state[p] += command[v] * period;
            }
            if active[v] {
                self.state[v] = command[v];
            } else if period > 0.0 {
                self.state[v] = (self.state[p] - old) / period;
            }
            if active[e] {
                self.state[e] = command[e];
            }
        }
        Ok(())
    }
}
