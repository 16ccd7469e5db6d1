//! The joint trajectory controller (ros2_control's `joint_trajectory_controller`): follows any
//! [`Trajectory`] by commanding each joint's position and its velocity as feed-forward, and
//! aborts with a typed reason when a joint leaves its path tolerance, or is not within its goal
//! tolerance `goal_time` after the end.

use linkwork_trajectory::{Sample, Trajectory};

use crate::error::{Error, Result};
use crate::interface::{POSITION, VELOCITY, interface_name};
use crate::manager::Controller;

/// Path and goal tolerances per joint (rad or m; infinite for none) and the time (s) after the
/// trajectory's end by which the goal must be reached.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerances {
    /// `|q_d(t) − q(t)|` allowed while the trajectory runs.
    pub path: Vec<f64>,
    /// `|q_d(T) − q|` required by `T + goal_time`.
    pub goal: Vec<f64>,
    /// Time allowed after the end (s).
    pub goal_time: f64,
}

impl Tolerances {
    /// No tolerance on `n` joints.
    pub fn none(n: usize) -> Self {
        Tolerances { path: vec![f64::INFINITY; n], goal: vec![f64::INFINITY; n], goal_time: 0.0 }
    }

    /// Checks the lengths and signs for `n` joints.
    ///
    /// # Errors
    /// [`Error::Dimension`] or [`Error::Invalid`] naming the entry.
    pub fn check(&self, n: usize) -> Result<()> {
        for (what, x) in [("path tolerances", &self.path), ("goal tolerances", &self.goal)] {
            if x.len() != n {
                return Err(Error::Dimension { what: what.into(), expected: n, found: x.len() });
            }
            if let Some(i) = x.iter().position(|t| t.is_nan() || *t < 0.0) {
                return Err(Error::Invalid {
                    what: format!("{what}[{i}]"),
                    reason: format!("must be ≥ 0 (infinite for none), got {}", x[i]),
                });
            }
        }
        if !(self.goal_time.is_finite() && self.goal_time >= 0.0) {
            return Err(Error::Invalid {
                what: "goal_time".into(),
                reason: format!("must be ≥ 0 s and finite, got {}", self.goal_time),
            });
        }
        Ok(())
    }

    /// The tolerance failure of joint `k` (named `joint`) at time `t` with error `e`, if any.
    pub(crate) fn violation(
        &self,
        controller: &str,
        joint: &str,
        k: usize,
        t: f64,
        duration: f64,
        e: f64,
    ) -> Option<Error> {
        let (phase, tolerance) = if t <= duration {
            ("path", self.path[k])
        } else if t >= duration + self.goal_time {
            ("goal", self.goal[k])
        } else {
            return None;
        };
        (e.abs() > tolerance).then(|| Error::Tolerance {
            controller: controller.into(),
            phase,
            joint: joint.into(),
            time: t,
            error: e,
            tolerance,
        })
    }
}

/// Commands `joint/position` = `q_d(t)` and `joint/velocity` = `q̇_d(t)` for the named joints,
/// reading `joint/position`.
pub struct TrajectoryController {
    name: String,
    joints: Vec<String>,
    reference: Box<dyn Trajectory>,
    sample: Sample,
    tolerances: Tolerances,
    /// Time (s) of the trajectory's start on the manager's clock, set at activation.
    start: Option<f64>,
}

impl TrajectoryController {
    /// Follows `reference` (one coordinate per joint of `joints`) from the tick it is activated
    /// on, within `tolerances`.
    ///
    /// # Errors
    /// [`Error::Dimension`] for a reference or tolerances of the wrong size, [`Error::Invalid`]
    /// for bad tolerances.
    pub fn new(
        name: &str,
        joints: &[&str],
        reference: Box<dyn Trajectory>,
        tolerances: Tolerances,
    ) -> Result<Self> {
        if reference.dim() != joints.len() {
            return Err(Error::Dimension {
                what: "the reference".into(),
                expected: joints.len(),
                found: reference.dim(),
            });
        }
        tolerances.check(joints.len())?;
        Ok(TrajectoryController {
            name: name.into(),
            joints: joints.iter().map(|j| (*j).to_owned()).collect(),
            sample: Sample::zeros(joints.len()),
            reference,
            tolerances,
            start: None,
        })
    }
}

impl Controller for TrajectoryController {
    fn name(&self) -> &str {
        &self.name
    }

    fn command_interfaces(&self) -> Vec<String> {
        self.joints
            .iter()
            .flat_map(|j| [interface_name(j, POSITION), interface_name(j, VELOCITY)])
            .collect()
    }

    fn state_interfaces(&self) -> Vec<String> {
        self.joints.iter().map(|j| interface_name(j, POSITION)).collect()
    }

    fn on_activate(&mut self, _state: &[f64]) -> Result<()> {
        self.start = None;
        Ok(())
    }

    fn update(&mut self, t: f64, _period: f64, state: &[f64], command: &mut [f64]) -> Result<()> {
        let start = *self.start.get_or_insert(t);
        let local = t - start;
        let duration = self.reference.duration();
        // The error of the previous command, measured now.
        for (k, joint) in self.joints.iter().enumerate() {
            if local > 0.0 {
                let e = command[2 * k] - state[k];
                if let Some(v) = self.tolerances.violation(&self.name, joint, k, local, duration, e)
                {
                    return Err(v);
                }
            }
        }
        self.reference.sample_into(local, &mut self.sample);
        for k in 0..self.joints.len() {
            command[2 * k] = self.sample.position[k];
            command[2 * k + 1] = if local <= duration { self.sample.velocity[k] } else { 0.0 };
        }
        Ok(())
    }
}
