//! Joint-space control of lecture 9: PD, PD + gravity compensation, PID + gravity, and
//! computed torque (optionally with an integral term), following a reference
//! [`Trajectory`] — each a [`Controller`] on the `position`/`velocity` states and the `effort`
//! commands of the model's joints.
//!
//! With `e = q_d − q`, `ė = q̇_d − q̇` and gains given as a natural frequency and damping
//! (`K_p = ω_n²`, `K_v = 2ζω_n`, `K_i`), per joint:
//! - PD: `τ = m (K_p e + K_v ė)`, PD + G: `+ g(q)`, PID + G: `τ = m (K_p e + K_v ė + K_i ∫e) + g(q)`,
//!   where `m` is the diagonal of `M` at activation (so that the same `ω_n` means the same
//!   stiffness per unit inertia across the laws);
//! - computed torque: `τ = M(q) (q̈_d + K_v ė + K_p e [+ K_i ∫e]) + C(q, q̇) q̇ + g(q)` — by one
//!   RNEA call with the commanded acceleration, which is exactly that sum.

use linkwork_description::Model;
use linkwork_dynamics::{Data, crba, gravity, rnea};
use linkwork_trajectory::{Sample, Trajectory};

use crate::error::{Error, Result};
use crate::interface::{EFFORT, interface_name};
use crate::joints::{PlantJoint, load_joint_state, plant_joints, position_velocity_interfaces};
use crate::manager::Controller;
use crate::trajectory_controller::Tolerances;

/// Which joint-space law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointLaw {
    /// Proportional–derivative.
    Pd,
    /// PD plus the model's gravity torque `g(q)`.
    PdGravity,
    /// PID plus `g(q)`.
    PidGravity,
    /// Computed torque (inverse dynamics of the commanded acceleration).
    ComputedTorque,
    /// Computed torque with an integral of the error in the commanded acceleration.
    ComputedTorqueIntegral,
}

/// The gains of the joint-space laws, per unit inertia.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointGains {
    /// `K_p` (1/s²).
    pub kp: f64,
    /// `K_v` (1/s).
    pub kv: f64,
    /// `K_i` (1/s³), used by the laws with an integral.
    pub ki: f64,
}

impl JointGains {
    /// `K_p = ω_n²`, `K_v = 2ζω_n` (rad/s, dimensionless), `K_i = 0`.
    pub fn natural(omega: f64, zeta: f64) -> Self {
        JointGains { kp: omega * omega, kv: 2.0 * zeta * omega, ki: 0.0 }
    }

    /// The gains of an integral law with a triple pole at `−ω_n` (rad/s): the error dynamics
    /// `s³ + K_v s² + K_p s + K_i = (s + ω_n)³`, so `K_v = 3ω_n`, `K_p = 3ω_n²`, `K_i = ω_n³` —
    /// the critically damped choice once the integral adds a third state.
    pub fn natural_with_integral(omega: f64) -> Self {
        JointGains { kp: 3.0 * omega * omega, kv: 3.0 * omega, ki: omega * omega * omega }
    }

    /// With the integral gain `ki` (1/s³).
    pub fn with_integral(mut self, ki: f64) -> Self {
        self.ki = ki;
        self
    }
}

/// A joint-space controller of `model` following `reference` (one coordinate per joint).
pub struct JointController {
    name: String,
    law: JointLaw,
    gains: JointGains,
    model: Model,
    data: Data,
    joints: Vec<PlantJoint>,
    reference: Box<dyn Trajectory>,
    sample: Sample,
    scale: Vec<f64>,
    integral: Vec<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tolerances: Option<Tolerances>,
}

impl JointController {
    /// `law` with `gains` on `model` (the controller's *nominal* model, which may differ from
    /// the plant's), following `reference`.
    ///
    /// # Errors
    /// [`Error::Dimension`] when the reference does not have one coordinate per joint,
    /// [`Error::Invalid`] for negative or non-finite gains, and the plant's model errors.
    pub fn new(
        name: &str,
        law: JointLaw,
        gains: JointGains,
        model: Model,
        reference: Box<dyn Trajectory>,
    ) -> Result<Self> {
        let joints = plant_joints(&model)?;
        if reference.dim() != joints.len() {
            return Err(Error::Dimension {
                what: "the reference".into(),
                expected: joints.len(),
                found: reference.dim(),
            });
        }
        for (what, g) in [("kp", gains.kp), ("kv", gains.kv), ("ki", gains.ki)] {
            if !(g.is_finite() && g >= 0.0) {
                return Err(Error::Invalid {
                    what: format!("gain {what}"),
                    reason: format!("must be ≥ 0 and finite, got {g}"),
                });
            }
        }
        let (n, nv) = (joints.len(), model.nv());
        Ok(JointController {
            name: name.into(),
            law,
            gains,
            data: Data::new(&model),
            sample: Sample::zeros(n),
            scale: vec![1.0; nv],
            integral: vec![0.0; nv],
            q: model.neutral(),
            v: vec![0.0; nv],
            a: vec![0.0; nv],
            tolerances: None,
            joints,
            reference,
            model,
        })
    }

    /// Aborts (the update returns [`Error::Tolerance`]) when a joint leaves its path tolerance
    /// while the reference runs, or is outside its goal tolerance `goal_time` after its end;
    /// times are those of the manager's clock, the reference starting at 0.
    ///
    /// # Errors
    /// [`Error::Dimension`] or [`Error::Invalid`] for tolerances that do not fit the joints.
    pub fn with_tolerances(mut self, tolerances: Tolerances) -> Result<Self> {
        tolerances.check(self.joints.len())?;
        self.tolerances = Some(tolerances);
        Ok(self)
    }

    fn load_state(&mut self, state: &[f64]) {
        load_joint_state(&self.joints, state, &mut self.q, &mut self.v);
    }
}

impl Controller for JointController {
    fn name(&self) -> &str {
        &self.name
    }

    fn command_interfaces(&self) -> Vec<String> {
        self.joints.iter().map(|j| interface_name(&j.name, EFFORT)).collect()
    }

    fn state_interfaces(&self) -> Vec<String> {
        position_velocity_interfaces(&self.joints)
    }

    fn on_activate(&mut self, state: &[f64]) -> Result<()> {
        self.load_state(state);
        let m = crba(&self.model, &mut self.data, &self.q)?;
        for (s, k) in self.scale.iter_mut().zip(0..) {
            *s = m[(k, k)];
        }
        self.integral.fill(0.0);
        Ok(())
    }

    fn update(&mut self, t: f64, period: f64, state: &[f64], command: &mut [f64]) -> Result<()> {
        self.load_state(state);
        self.reference.sample_into(t, &mut self.sample);
        let g = self.gains;
        let integral = matches!(self.law, JointLaw::PidGravity | JointLaw::ComputedTorqueIntegral);
        for (k, j) in self.joints.iter().enumerate() {
            let i = j.idx_v;
            let mut e = self.sample.position[k] - state[2 * k];
            if j.continuous {
                e = (e + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU)
                    - core::f64::consts::PI;
            }
            if let Some(tol) = &self.tolerances {
                let duration = self.reference.duration();
                if let Some(v) = tol.violation(&self.name, &j.name, k, t, duration, e) {
                    return Err(v);
                }
            }
            let de = self.sample.velocity[k] - self.v[i];
            if integral {
                self.integral[i] += e * period;
            }
            // The commanded acceleration (or, for the PD family, the stiffness term per unit
            // inertia).
            self.a[i] = g.kp * e + g.kv * de + if integral { g.ki * self.integral[i] } else { 0.0 };
        }
        match self.law {
            JointLaw::Pd | JointLaw::PdGravity | JointLaw::PidGravity => {
                for (k, j) in self.joints.iter().enumerate() {
                    command[k] = self.scale[j.idx_v] * self.a[j.idx_v];
                }
                if self.law != JointLaw::Pd {
                    let gq = gravity(&self.model, &mut self.data, &self.q)?;
                    for (k, j) in self.joints.iter().enumerate() {
                        command[k] += gq[j.idx_v];
                    }
                }
            }
            JointLaw::ComputedTorque | JointLaw::ComputedTorqueIntegral => {
                for (k, j) in self.joints.iter().enumerate() {
                    self.a[j.idx_v] += self.sample.acceleration[k];
                }
                let tau = rnea(&self.model, &mut self.data, &self.q, &self.v, &self.a)?;
                for (k, j) in self.joints.iter().enumerate() {
                    command[k] = tau[j.idx_v];
                }
            }
        }
        Ok(())
    }
}
