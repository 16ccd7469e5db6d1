//! `DynamicsSystem`: a contact-free plant that integrates the robot's forward dynamics (ABA of
//! linkwork-dynamics) under the effort commands, with the model's joint friction and armature.

use linkwork_description::Model;
use linkwork_dynamics::{Data, aba, joint_friction};
use linkwork_kinematics::integrate;

use crate::error::{Error, Result};
use crate::joints::{PlantJoint, joint_interfaces, plant_joints};
use crate::system::System;

/// The integration scheme of [`DynamicsSystem`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta on `(q, q̇)`, configurations moved by `q ⊕ h v`.
    Rk4,
    /// Semi-implicit (symplectic) Euler: `q̇ += h q̈(q, q̇)`, then `q ← q ⊕ h q̇`.
    SemiImplicitEuler,
}

/// A fixed-base robot without contacts: per joint, state interfaces `position`, `velocity`,
/// `effort` (the commanded effort applied) and the command interface `effort` (N·m or N).
/// Each `write` advances the robot by the period in `substeps` steps of the [`Integrator`],
/// with `τ − τ_friction(q̇)` (the model's URDF damping and Coulomb friction, smoothed over
/// `|q̇| < friction_epsilon`) and the model's armature through ABA. Joints whose effort command
/// is not active get zero effort.
pub struct DynamicsSystem {
    name: String,
    model: Model,
    data: Data,
    joints: Vec<PlantJoint>,
    integrator: Integrator,
    substeps: usize,
    friction_epsilon: f64,
    q: Vec<f64>,
    v: Vec<f64>,
    tau: Vec<f64>,
    // Scratch, sized once.
    net: Vec<f64>,
    friction: Vec<f64>,
    qs: Vec<f64>,
    vs: Vec<f64>,
    dq: Vec<f64>,
    acc: [Vec<f64>; 4],
    vel: [Vec<f64>; 4],
}

impl DynamicsSystem {
    /// The plant of `model` at its neutral configuration and at rest, RK4 with one substep per
    /// period and a friction smoothing of 1e-3 rad/s.
    ///
    /// # Errors
    /// [`Error::Unsupported`] for a floating base, a planar joint or no moving joints.
    pub fn new(model: Model) -> Result<Self> {
        let joints = plant_joints(&model)?;
        let (nq, nv) = (model.nq(), model.nv());
        let zeros = || vec![0.0; nv];
        Ok(DynamicsSystem {
            name: model.name().to_owned(),
            data: Data::new(&model),
            joints,
            integrator: Integrator::Rk4,
            substeps: 1,
            friction_epsilon: 1e-3,
            q: model.neutral(),
            v: zeros(),
            tau: zeros(),
            net: zeros(),
            friction: zeros(),
            qs: vec![0.0; nq],
            vs: zeros(),
            dq: zeros(),
            acc: [zeros(), zeros(), zeros(), zeros()],
            vel: [zeros(), zeros(), zeros(), zeros()],
            model,
        })
    }

    /// Sets the integrator and the steps per control period.
    ///
    /// # Errors
    /// [`Error::Invalid`] for zero substeps.
    pub fn with_integrator(mut self, integrator: Integrator, substeps: usize) -> Result<Self> {
        if substeps == 0 {
            return Err(Error::Invalid {
                what: "substeps".into(),
                reason: "must be at least 1 step per control period, got 0".into(),
            });
        }
        self.integrator = integrator;
        self.substeps = substeps;
        Ok(self)
    }

    /// Sets the velocity (rad/s or m/s) below which Coulomb friction ramps linearly to zero
    /// (0: the discontinuous sign).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a negative or non-finite value.
    pub fn with_friction_epsilon(mut self, epsilon: f64) -> Result<Self> {
        if !(epsilon.is_finite() && epsilon >= 0.0) {
            return Err(Error::Invalid {
                what: "friction_epsilon".into(),
                reason: format!("must be ≥ 0 and finite (rad/s or m/s), got {epsilon}"),
            });
        }
        self.friction_epsilon = epsilon;
        Ok(self)
    }

    /// The model simulated.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Sets the joint positions (one per exposed joint, rad or m; an angle for a continuous
    /// joint) and velocities.
    ///
    /// # Errors
    /// [`Error::Dimension`] for wrong lengths, [`Error::NotFinite`] naming the entry.
    pub fn set_state(&mut self, positions: &[f64], velocities: &[f64]) -> Result<()> {
        let n = self.joints.len();
        for (what, x) in [("positions", positions), ("velocities", velocities)] {
            if x.len() != n {
                return Err(Error::Dimension { what: what.into(), expected: n, found: x.len() });
            }
            if let Some(i) = x.iter().position(|x| !x.is_finite()) {
                return Err(Error::NotFinite { what: format!("{what}[{i}]"), value: x[i] });
            }
        }
        for (k, j) in self.joints.iter().enumerate() {
            if j.continuous {
                self.q[j.idx_q] = positions[k].cos();
                self.q[j.idx_q + 1] = positions[k].sin();
            } else {
                self.q[j.idx_q] = positions[k];
            }
            self.v[j.idx_v] = velocities[k];
        }
        Ok(())
    }

    /// The configuration `q` (len nq) and velocity `v` (len nv) of the model.
    pub fn configuration(&self) -> (&[f64], &[f64]) {
        (&self.q, &self.v)
    }

    /// `acc ← q̈(qs, vs)` under the held torques less friction.
    fn acceleration(&mut self, stage: usize) -> Result<()> {
        joint_friction(&self.model, &self.vs, self.friction_epsilon, &mut self.friction)?;
        for ((n, t), f) in self.net.iter_mut().zip(&self.tau).zip(&self.friction) {
            *n = t - f;
        }
        let a = aba(&self.model, &mut self.data, &self.qs, &self.vs, &self.net)?;
        self.acc[stage].copy_from_slice(a.as_slice());
        self.vel[stage].copy_from_slice(&self.vs);
        Ok(())
    }

    /// `qs ← q ⊕ h·vel[stage]`, `vs ← v + h·acc[stage]`.
    fn stage_point(&mut self, stage: usize, h: f64) {
        for (d, x) in self.dq.iter_mut().zip(&self.vel[stage]) {
            *d = h * x;
        }
        integrate(&self.model, &self.q, &self.dq, &mut self.qs);
        for ((s, v), a) in self.vs.iter_mut().zip(&self.v).zip(&self.acc[stage]) {
            *s = v + h * a;
        }
    }

    fn step(&mut self, h: f64) -> Result<()> {
        self.qs.copy_from_slice(&self.q);
        self.vs.copy_from_slice(&self.v);
        match self.integrator {
            Integrator::SemiImplicitEuler => {
                self.acceleration(0)?;
                for (v, a) in self.v.iter_mut().zip(&self.acc[0]) {
                    *v += h * a;
                }
                for (d, v) in self.dq.iter_mut().zip(&self.v) {
                    *d = h * v;
                }
            }
            Integrator::Rk4 => {
                self.acceleration(0)?;
                self.stage_point(0, 0.5 * h);
                self.acceleration(1)?;
                self.stage_point(1, 0.5 * h);
                self.acceleration(2)?;
                self.stage_point(2, h);
                self.acceleration(3)?;
                for i in 0..self.v.len() {
                    let w = |x: &[Vec<f64>; 4]| x[0][i] + 2.0 * x[1][i] + 2.0 * x[2][i] + x[3][i];
                    self.dq[i] = h / 6.0 * w(&self.vel);
                    self.v[i] += h / 6.0 * w(&self.acc);
                }
            }
        }
        integrate(&self.model, &self.q, &self.dq, &mut self.qs);
        self.q.copy_from_slice(&self.qs);
        Ok(())
    }
}

impl System for DynamicsSystem {
    fn name(&self) -> &str {
        &self.name
    }

    fn state_interface_names(&self) -> Vec<String> {
        joint_interfaces(self.joints.iter().map(|j| j.name.as_str()))
    }

    fn command_interface_names(&self) -> Vec<String> {
        self.joints
            .iter()
            .map(|j| crate::interface::interface_name(&j.name, crate::EFFORT))
            .collect()
    }

    fn read(&mut self, _t: f64, _period: f64, state: &mut [f64]) -> Result<()> {
        for (k, j) in self.joints.iter().enumerate() {
            state[3 * k] = if j.continuous {
                self.q[j.idx_q + 1].atan2(self.q[j.idx_q])
            } else {
                self.q[j.idx_q]
            };
            state[3 * k + 1] = self.v[j.idx_v];
            state[3 * k + 2] = self.tau[j.idx_v];
        }
        Ok(())
    }

    fn write(&mut self, _t: f64, period: f64, command: &[f64], active: &[bool]) -> Result<()> {
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::Invalid {
                what: "period".into(),
                reason: format!("must be positive and finite (s), got {period}"),
            });
        }
        for (k, j) in self.joints.iter().enumerate() {
            self.tau[j.idx_v] = if active[k] { command[k] } else { 0.0 };
        }
        let h = period / self.substeps as f64;
        for _ in 0..self.substeps {
            self.step(h)?;
        }
        Ok(())
    }
}
