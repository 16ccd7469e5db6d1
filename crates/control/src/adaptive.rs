//! A self-tuning computed-torque controller (the notes' adaptive control: "model-based control,
//! adaptive control"): computed torque on the *estimated* model, whose base parameters are
//! re-identified online by recursive least squares from the torques it applied and the motion
//! they produced — certainty equivalence, as in a self-tuning regulator.
//!
//! Each update at time `t_k`:
//! 1. the acceleration over the last period is `q̈ ≈ (q̇_k − q̇_{k−1}) / Δt` (the plant moved
//!    under the torque `τ_{k−1}` held over it, which the joints' `effort` state interfaces
//!    report: the estimator learns from the torques measured, not the ones it asked for);
//! 2. the nv rows of `τ_{k−1} = Y_B(q_{k−1}, q̇_{k−1}, q̈) β` update `β̂` by RLS
//!    (`k = P φ / (λ + φᵀ P φ)`, `β̂ += k (τ − φᵀ β̂)`, `P = (P − k φᵀ P) / λ`);
//! 3. `τ_k = Y_B(q_k, q̇_k, q̈_d + K_v ė + K_p e) β̂` — the estimated `M̂ a + n̂`.
//!
//! `β̂` starts at the nominal model's base parameters, so the controller starts as plain
//! computed torque and improves as the motion excites the parameters.

use linkwork_description::Model;
use linkwork_dynamics::Data;
use linkwork_geometry::nalgebra::{DMatrix, DVector};
use linkwork_trajectory::{Sample, Trajectory};

use crate::error::{Error, Result};
use crate::identification::{BaseParameters, full_regressor};
use crate::interface::{EFFORT, interface_name};
use crate::joint_space::JointGains;
use crate::joints::{PlantJoint, load_joint_state, plant_joints, position_velocity_interfaces};
use crate::manager::Controller;

/// Settings of the RLS estimator of [`AdaptiveController`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adaptation {
    /// The initial covariance `P₀ = p₀ I` (parameter units² per N·m²): how far the nominal
    /// parameters may be off.
    pub initial_covariance: f64,
    /// The forgetting factor λ ∈ (0, 1] (1: every sample counts forever).
    pub forgetting: f64,
}

impl Default for Adaptation {
    /// `P₀ = 10 I`, `λ = 1`.
    fn default() -> Self {
        Adaptation { initial_covariance: 10.0, forgetting: 1.0 }
    }
}

/// Self-tuning computed torque (see the [module docs](self)).
pub struct AdaptiveController {
    name: String,
    gains: JointGains,
    model: Model,
    data: Data,
    joints: Vec<PlantJoint>,
    base: BaseParameters,
    reference: Box<dyn Trajectory>,
    sample: Sample,
    adaptation: Adaptation,
    estimate: DVector<f64>,
    covariance: DMatrix<f64>,
    block: DMatrix<f64>,
    phi: DVector<f64>,
    gain: DVector<f64>,
    p_phi: DVector<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    q_last: Vec<f64>,
    v_last: Vec<f64>,
    tau_last: Vec<f64>,
    started: bool,
    updates: u64,
}

impl AdaptiveController {
    /// Self-tuning computed torque with `gains` for `model` (the nominal model: the estimates
    /// start at its base parameters `base`), following `reference`.
    ///
    /// # Errors
    /// [`Error::Dimension`] for a reference without one coordinate per joint or base parameters
    /// of another model, [`Error::Invalid`] for gains or settings out of range.
    pub fn new(
        name: &str,
        gains: JointGains,
        model: Model,
        base: BaseParameters,
        reference: Box<dyn Trajectory>,
        adaptation: Adaptation,
    ) -> Result<Self> {
        let joints = plant_joints(&model)?;
        if reference.dim() != joints.len() {
            return Err(Error::Dimension {
                what: "the reference".into(),
                expected: joints.len(),
                found: reference.dim(),
            });
        }
        for (what, g) in [("kp", gains.kp), ("kv", gains.kv)] {
            if !(g.is_finite() && g >= 0.0) {
                return Err(Error::Invalid {
                    what: format!("gain {what}"),
                    reason: format!("must be ≥ 0 and finite, got {g}"),
                });
            }
        }
        let Adaptation { initial_covariance: p0, forgetting: lambda } = adaptation;
        if !(p0.is_finite() && p0 > 0.0) {
            return Err(Error::Invalid {
                what: "initial covariance".into(),
                reason: format!("must be > 0 and finite, got {p0}"),
            });
        }
        if !(lambda > 0.0 && lambda <= 1.0) {
            return Err(Error::Invalid {
                what: "forgetting factor".into(),
                reason: format!("must be in (0, 1], got {lambda}"),
            });
        }
        let estimate = base.base_values(&base.model_values(&model))?;
        let (r, nv) = (base.len(), model.nv());
        Ok(AdaptiveController {
            name: name.into(),
            gains,
            data: Data::new(&model),
            sample: Sample::zeros(joints.len()),
            covariance: DMatrix::identity(r, r) * p0,
            block: DMatrix::zeros(nv, base.full),
            phi: DVector::zeros(r),
            gain: DVector::zeros(r),
            p_phi: DVector::zeros(r),
            q: model.neutral(),
            v: vec![0.0; nv],
            a: vec![0.0; nv],
            q_last: model.neutral(),
            v_last: vec![0.0; nv],
            tau_last: vec![0.0; nv],
            started: false,
            updates: 0,
            estimate,
            adaptation,
            joints,
            base,
            reference,
            model,
        })
    }

    /// The current estimate `β̂` of the base parameters.
    pub fn estimate(&self) -> &DVector<f64> {
        &self.estimate
    }

    /// Estimator updates so far.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// One RLS step per row of `τ_{k−1} = Y_B β` at the last state with acceleration `self.a`.
    fn adapt(&mut self) -> Result<()> {
        full_regressor(
            &self.model,
            &mut self.data,
            self.base.terms,
            &self.q_last,
            &self.v_last,
            &self.a,
            &mut self.block,
        )?;
        let lambda = self.adaptation.forgetting;
        let r = self.base.len();
        for row in 0..self.model.nv() {
            for (i, &c) in self.base.columns().iter().enumerate() {
                self.phi[i] = self.block[(row, c)];
            }
            if self.phi.iter().all(|x| *x == 0.0) {
                continue;
            }
            self.p_phi.gemv(1.0, &self.covariance, &self.phi, 0.0);
            let denominator = lambda + self.phi.dot(&self.p_phi);
            self.gain.copy_from(&self.p_phi);
            self.gain /= denominator;
            let error = self.tau_last[row] - self.phi.dot(&self.estimate);
            self.estimate.axpy(error, &self.gain, 1.0);
            // P ← (P − k (P φ)ᵀ) / λ (P symmetric, so φᵀ P = (P φ)ᵀ).
            for i in 0..r {
                for j in 0..r {
                    self.covariance[(i, j)] =
                        (self.covariance[(i, j)] - self.gain[i] * self.p_phi[j]) / lambda;
                }
            }
        }
        self.updates += 1;
        Ok(())
    }
}

impl Controller for AdaptiveController {
    fn name(&self) -> &str {
        &self.name
    }

    fn command_interfaces(&self) -> Vec<String> {
        self.joints.iter().map(|j| interface_name(&j.name, EFFORT)).collect()
    }

    fn state_interfaces(&self) -> Vec<String> {
        let mut names = position_velocity_interfaces(&self.joints);
        names.extend(self.joints.iter().map(|j| interface_name(&j.name, EFFORT)));
        names
    }

    fn on_activate(&mut self, state: &[f64]) -> Result<()> {
        load_joint_state(&self.joints, state, &mut self.q, &mut self.v);
        self.started = false;
        Ok(())
    }

    fn update(&mut self, t: f64, period: f64, state: &[f64], command: &mut [f64]) -> Result<()> {
        load_joint_state(&self.joints, state, &mut self.q, &mut self.v);
        let n = self.joints.len();
        for (k, j) in self.joints.iter().enumerate() {
            self.tau_last[j.idx_v] = state[2 * n + k];
        }
        if self.started {
            for ((a, v), v0) in self.a.iter_mut().zip(&self.v).zip(&self.v_last) {
                *a = (v - v0) / period;
            }
            self.adapt()?;
        }
        self.reference.sample_into(t, &mut self.sample);
        let g = self.gains;
        for (k, j) in self.joints.iter().enumerate() {
            let mut e = self.sample.position[k] - state[2 * k];
            if j.continuous {
                e = (e + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU)
                    - core::f64::consts::PI;
            }
            let de = self.sample.velocity[k] - self.v[j.idx_v];
            self.a[j.idx_v] = self.sample.acceleration[k] + g.kv * de + g.kp * e;
        }
        full_regressor(
            &self.model,
            &mut self.data,
            self.base.terms,
            &self.q,
            &self.v,
            &self.a,
            &mut self.block,
        )?;
        for (k, j) in self.joints.iter().enumerate() {
            let row = j.idx_v;
            let tau: f64 = self
                .base
                .columns()
                .iter()
                .zip(self.estimate.iter())
                .map(|(&c, b)| self.block[(row, c)] * b)
                .sum();
            command[k] = tau;
        }
        self.q_last.copy_from_slice(&self.q);
        self.v_last.copy_from_slice(&self.v);
        self.started = true;
        Ok(())
    }
}
