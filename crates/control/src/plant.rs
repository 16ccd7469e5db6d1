//! `DynamicsSystem`: a contact-free plant that integrates the robot's forward dynamics (ABA of
//! linkwork-dynamics) under the effort commands, with the model's joint friction and armature.

use linkwork_description::Model;
use linkwork_dynamics::{Data, aba, joint_friction};
use linkwork_geometry::nalgebra::Matrix6xX;
use linkwork_geometry::{Unit, Vector3};
use linkwork_kinematics::{
    Data as KinematicsData, Reference, compute_frame_jacobian, frame_pose, integrate,
};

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

/// A unilateral contact of one frame's origin with a plane (a tool tip on a table): a
/// spring–damper along the normal that only pushes, and regularised Coulomb friction along the
/// plane.
///
/// With the depth `δ = (p₀ − p)·n` of the frame origin `p` below the plane through `p₀` with
/// unit normal `n` (pointing to the free side), the force on the robot is
/// `f_n = max(0, k δ − c ṗ·n)` along `n` and `f_t = −μ f_n v_t / max(|v_t|, v_ε)` along the
/// plane (`v_t` the sliding velocity: full Coulomb friction above `v_ε`, linear below it).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactPlane {
    /// The touching frame (a frame name of the model); its origin is the contact point.
    pub frame: String,
    /// A point of the plane (m, world).
    pub point: Vector3<f64>,
    /// The plane's normal, towards the free side (world; need not be unit).
    pub normal: Vector3<f64>,
    /// `k` (N/m, > 0).
    pub stiffness: f64,
    /// `c` (N·s/m, ≥ 0).
    pub damping: f64,
    /// `μ` (≥ 0).
    pub friction: f64,
    /// `v_ε` (m/s, > 0).
    pub slip_velocity: f64,
}

/// A [`ContactPlane`] with its frame found and its buffers.
struct Contact {
    plane: ContactPlane,
    frame: usize,
    normal: Unit<Vector3<f64>>,
    kinematics: KinematicsData,
    jacobian: Matrix6xX<f64>,
    /// The force on the robot at the last evaluation (N, world).
    force: Vector3<f64>,
}

impl Contact {
    /// The contact force on the robot at `(q, v)` (world), and its joint torques added to `tau`.
    fn apply(&mut self, model: &Model, q: &[f64], v: &[f64], tau: &mut [f64]) {
        compute_frame_jacobian(
            model,
            &mut self.kinematics,
            q,
            self.frame,
            Reference::LocalWorldAligned,
            &mut self.jacobian,
        );
        let p = frame_pose(model, &self.kinematics, self.frame).translation;
        let mut pdot = Vector3::zeros();
        for (c, x) in v.iter().enumerate() {
            pdot += self.jacobian.fixed_view::<3, 1>(0, c) * *x;
        }
        let n = self.normal.into_inner();
        let depth = (self.plane.point - p).dot(&n);
        let normal_speed = pdot.dot(&n);
        let f_n = if depth > 0.0 {
            (self.plane.stiffness * depth - self.plane.damping * normal_speed).max(0.0)
        } else {
            0.0
        };
        let slide = pdot - n * normal_speed;
        let f_t = -slide * (self.plane.friction * f_n / slide.norm().max(self.plane.slip_velocity));
        self.force = n * f_n + f_t;
        for (c, t) in tau.iter_mut().enumerate() {
            *t += self.jacobian.fixed_view::<3, 1>(0, c).dot(&self.force);
        }
    }
}

/// A fixed-base robot without contacts (or with one [`ContactPlane`]): per joint, state interfaces `position`, `velocity`,
/// `effort` (the commanded effort applied) and the command interface `effort` (N·m or N).
/// Each `write` advances the robot by the period in `substeps` steps of the [`Integrator`],
/// with `τ − τ_friction(q̇)` (the model's URDF damping and Coulomb friction, smoothed over
/// `|q̇| < friction_epsilon`) and the model's armature through ABA. Joints whose effort command
/// is not active get zero effort.
///
/// With a contact ([`DynamicsSystem::with_contact`]) it also exports the six state interfaces
/// of a force–torque sensor at the touching frame, `<frame>/force.x`, … `<frame>/torque.z`:
/// the contact wrench on the robot at the frame's origin in the frame's axes (N, N·m; the
/// torques of a point contact at the origin are zero).
pub struct DynamicsSystem {
    name: String,
    model: Model,
    data: Data,
    joints: Vec<PlantJoint>,
    integrator: Integrator,
    contact: Option<Contact>,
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
            contact: None,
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

    /// Adds a contact of a frame with a plane (one per plant).
    ///
    /// # Errors
    /// [`Error::Invalid`] for an unknown frame, a zero or non-finite normal or point, or
    /// parameters out of their ranges (named).
    pub fn with_contact(mut self, plane: ContactPlane) -> Result<Self> {
        let frame = self
            .model
            .frame_index(&plane.frame)
            .map_err(|e| Error::Invalid { what: "contact frame".into(), reason: e.to_string() })?;
        let bad = |what: &str, reason: String| Err(Error::Invalid { what: what.into(), reason });
        if !plane.point.iter().all(|x| x.is_finite()) {
            return bad("contact point", format!("must be finite, got {:?}", plane.point));
        }
        let Some(normal) =
            Unit::try_new(plane.normal, 1e-12).filter(|n| n.iter().all(|x| x.is_finite()))
        else {
            return bad(
                "contact normal",
                format!("must be finite and non-zero, got {:?}", plane.normal),
            );
        };
        for (what, x, positive) in [
            ("contact stiffness", plane.stiffness, true),
            ("contact damping", plane.damping, false),
            ("contact friction", plane.friction, false),
            ("contact slip_velocity", plane.slip_velocity, true),
        ] {
            if !(x.is_finite() && (x > 0.0 || (!positive && x == 0.0))) {
                let range = if positive { "> 0" } else { "≥ 0" };
                return bad(what, format!("must be {range} and finite, got {x}"));
            }
        }
        self.contact = Some(Contact {
            frame,
            normal,
            kinematics: KinematicsData::new(&self.model),
            jacobian: Matrix6xX::zeros(self.model.nv()),
            force: Vector3::zeros(),
            plane,
        });
        Ok(self)
    }

    /// The contact force on the robot at the current state (N, world), if it has a contact.
    pub fn contact_force(&mut self) -> Option<Vector3<f64>> {
        let contact = self.contact.as_mut()?;
        self.net.fill(0.0);
        contact.apply(&self.model, &self.q, &self.v, &mut self.net);
        Some(contact.force)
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
        if let Some(contact) = &mut self.contact {
            contact.apply(&self.model, &self.qs, &self.vs, &mut self.net);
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
        let mut names = joint_interfaces(self.joints.iter().map(|j| j.name.as_str()));
        if let Some(c) = &self.contact {
            names.extend(
                crate::hybrid::WRENCH_INTERFACES
                    .iter()
                    .map(|w| crate::interface::interface_name(&c.plane.frame, w)),
            );
        }
        names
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
        if let Some(contact) = &mut self.contact {
            self.net.fill(0.0);
            contact.apply(&self.model, &self.q, &self.v, &mut self.net);
            let r = frame_pose(&self.model, &contact.kinematics, contact.frame).rotation;
            let f = r.inverse() * contact.force;
            let n = 3 * self.joints.len();
            state[n..n + 3].copy_from_slice(f.as_slice());
            state[n + 3..n + 6].fill(0.0);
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
