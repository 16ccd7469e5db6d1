//! Control in Cartesian space (lecture 9): the notes' three methods and operational-space
//! control, each a [`Controller`] that makes a frame of the robot follow a
//! [`CartesianTrajectory`].
//!
//! Every method works on the task error `e = [p_d − p ; log(R_d Rᵀ)]` (world axes, m and rad;
//! [`task_error`]) and the frame's geometric Jacobian `J` at its origin, world axes
//! ([`Reference::LocalWorldAligned`], 6 × nv, linear rows first), restricted to the kept task
//! axes ([`CartesianController::with_mask`]).
//!
//! - **Method I** ([`CartesianMethod::InverseKinematics`]): the Cartesian reference is turned
//!   into a joint reference before the joint controller — each update solves the inverse
//!   kinematics of the reference pose (Levenberg–Marquardt, warm-started from the previous
//!   solution, no random restarts so the branch never jumps), `q̇_r = J(q_r)⁺ ẋ_d`, and `q̈_r` is
//!   the backward difference of `q̇_r` over the period.
//! - **Method II** ([`CartesianMethod::ResolvedRate`]): the controller works in Cartesian space
//!   and converts to joint space inside the cycle — closed-loop inverse kinematics: the error is
//!   measured by forward kinematics of the joint reference `q_r`,
//!   `q̇_r = J⁺_λ (ẋ_d + K e(q_r))`, and `q_r` integrates `q̇_r`. `J⁺_λ` is the damped
//!   pseudo-inverse `Jᵀ (J Jᵀ + λ I)⁻¹` with λ zero away from singularities and raised to
//!   `λ_max (1 − (σ_min/ε)²)` when the smallest singular value `σ_min` falls below `ε`
//!   (Nakamura's rule), so the rates stay bounded through a singularity.
//! - **Method III** ([`CartesianMethod::JacobianTranspose`]): no joint reference at all — a
//!   Cartesian spring and damper mapped to joint torques by the transposed Jacobian,
//!   `τ = Jᵀ (K ∘ e + D ∘ (ẋ_d − J q̇)) + g(q) − d q̇` (impedance control with a stiffness and
//!   damping per axis; `d` a joint damping for the null space of redundant arms).
//! - **Operational space** ([`CartesianMethod::OperationalSpace`]): Khatib's law with the
//!   task-space inertia `Λ = (J M⁻¹ Jᵀ)⁻¹`,
//!   `τ = Jᵀ Λ (ẍ_d + K_d ∘ (ẋ_d − J q̇) + K_p ∘ e − J̇ q̇) + C q̇ + g(q) + (I − Jᵀ J̄ᵀ)(−d q̇)`
//!   with `J̄ = M⁻¹ Jᵀ Λ`: the error dynamics are `ë + K_d ė + K_p e = 0` per axis on the nominal
//!   model. `ẍ_d` is the backward difference of the reference twist.
//!
//! Methods I and II hand their joint reference `(q_r, q̇_r, q̈_r)` to a [`JointOutput`]: the
//! position interfaces (`q_r`), the velocity interfaces (`q̇_r + k (q_r − q)`), or the effort
//! interfaces through computed torque `τ = M(q)(q̈_r + K_v (q̇_r − q̇) + K_p (q_r − q)) + C q̇ + g`.
//! Method III and operational space command effort.

use linkwork_description::Model;
use linkwork_dynamics::{
    Data as DynamicsData, gravity, inverse_mass_matrix, nonlinear_effects, rnea,
};
use linkwork_geometry::nalgebra::{Matrix6, Matrix6xX, SymmetricEigen, Vector6};
use linkwork_geometry::{Motion, Pose};
use linkwork_kinematics::configuration::integrate;
use linkwork_kinematics::ik::{IkMethod, IkOptions, IkSolver, Search, task_error};
use linkwork_kinematics::{
    Data as KinematicsData, Reference, compute_frame_jacobian,
    compute_joint_jacobians_time_variation, frame_jacobian, frame_jacobian_time_variation,
    frame_pose, update_frame_placements,
};
use linkwork_trajectory::CartesianTrajectory;

use crate::error::{Error, Result};
use crate::interface::{EFFORT, POSITION, VELOCITY, interface_name};
use crate::joint_space::JointGains;
use crate::joints::{PlantJoint, load_joint_state, plant_joints, position_velocity_interfaces};
use crate::manager::Controller;

/// Which Cartesian control law (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CartesianMethod {
    /// Method I: inverse kinematics of the reference, then joint control.
    InverseKinematics,
    /// Method II: resolved-rate closed-loop inverse kinematics.
    ResolvedRate {
        /// `K` (1/s), the rate at which the Cartesian error of the joint reference decays; `K ·
        /// period` must stay below 1.
        gain: f64,
        /// Damping of the pseudo-inverse ([`Damping`]).
        damping: Damping,
    },
    /// Method III: Jacobian transpose (Cartesian impedance).
    JacobianTranspose {
        /// `K` per task axis `[x, y, z, rx, ry, rz]` (N/m for the first three, N·m/rad for the
        /// last three).
        stiffness: [f64; 6],
        /// `D` per task axis (N·s/m, N·m·s/rad).
        damping: [f64; 6],
        /// `d`, a joint damping (N·m·s/rad or N·s/m) that settles motion the task does not see.
        joint_damping: f64,
    },
    /// Operational-space (inverse-dynamics) control in the task space.
    OperationalSpace {
        /// `K_p` per task axis (1/s²): the squared natural frequency of the axis' error.
        kp: [f64; 6],
        /// `K_d` per task axis (1/s).
        kd: [f64; 6],
        /// `d` (N·m·s/rad or N·s/m), the joint damping of redundant arms, projected into the
        /// task's dynamically consistent null space.
        null_damping: f64,
        /// Damping of the inverse of `J M⁻¹ Jᵀ` near singularities ([`Damping`]).
        damping: Damping,
    },
}

impl CartesianMethod {
    /// Operational space with `K_p = ω²`, `K_d = 2ζω` on every axis.
    pub fn operational_space(omega: f64, zeta: f64, null_damping: f64) -> Self {
        CartesianMethod::OperationalSpace {
            kp: [omega * omega; 6],
            kd: [2.0 * zeta * omega; 6],
            null_damping,
            damping: Damping::default(),
        }
    }

    fn commands_effort_only(&self) -> bool {
        matches!(
            self,
            CartesianMethod::JacobianTranspose { .. } | CartesianMethod::OperationalSpace { .. }
        )
    }
}

/// The singularity-dependent damping `λ = λ_max (1 − (σ_min/ε)²)` for `σ_min < ε`, else 0, of a
/// damped least-squares inverse (σ in the units of the matrix inverted: m/rad for a Jacobian).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    /// `ε`, the smallest singular value below which damping starts (> 0).
    pub threshold: f64,
    /// `λ_max`, the damping at a singularity (σ², > 0).
    pub max: f64,
}

impl Default for Damping {
    /// `ε = 0.05`, `λ_max = 0.01`: a bound of `1/(2√λ_max) = 5` on the gain of any direction.
    fn default() -> Self {
        Damping { threshold: 0.05, max: 0.01 }
    }
}

/// Where methods I and II send their joint reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointOutput {
    /// `q_r` on the position interfaces.
    Position,
    /// `q̇_r + gain · (q_r − q)` on the velocity interfaces (`gain` in 1/s, ≥ 0).
    Velocity {
        /// The position-error gain (1/s).
        gain: f64,
    },
    /// Computed torque on the effort interfaces with these gains.
    Effort(JointGains),
}

/// Makes a frame of the robot follow a Cartesian reference (see the [module docs](self)).
pub struct CartesianController {
    name: String,
    method: CartesianMethod,
    output: JointOutput,
    model: Model,
    frame: usize,
    mask: [bool; 6],
    joints: Vec<PlantJoint>,
    reference: Box<dyn CartesianTrajectory>,
    kinematics: KinematicsData,
    dynamics: DynamicsData,
    ik: Option<IkSolver>,
    jacobian: Matrix6xX<f64>,
    jacobian_dot: Matrix6xX<f64>,
    /// `M⁻¹ Jᵀ` (operational space), one column per task axis.
    minv_jt: Vec<Vector6<f64>>,
    q: Vec<f64>,
    v: Vec<f64>,
    q_ref: Vec<f64>,
    q_next: Vec<f64>,
    v_ref: Vec<f64>,
    v_prev: Vec<f64>,
    a_ref: Vec<f64>,
    step: Vec<f64>,
    tau: Vec<f64>,
    twist_prev: Vector6<f64>,
    started: bool,
}

impl CartesianController {
    /// `method` making `frame` (a frame name of `model`, the controller's nominal model)
    /// follow `reference`, its joint reference sent to `output` (methods I and II).
    ///
    /// # Errors
    /// [`Error::Invalid`] for an unknown frame, negative or non-finite gains, a damping that is
    /// not positive, or an output other than effort for method III and operational space; the
    /// model errors of the plant joints (a floating base, no moving joints).
    pub fn new(
        name: &str,
        model: Model,
        frame: &str,
        method: CartesianMethod,
        output: JointOutput,
        reference: Box<dyn CartesianTrajectory>,
    ) -> Result<Self> {
        let joints = plant_joints(&model)?;
        let frame_index = model
            .frame_index(frame)
            .map_err(|e| Error::Invalid { what: "frame".into(), reason: e.to_string() })?;
        check_method(&method)?;
        check_output(&output)?;
        if method.commands_effort_only() && !matches!(output, JointOutput::Effort(_)) {
            return Err(Error::Invalid {
                what: "output".into(),
                reason: "method III and operational-space control command joint efforts: use \
                         JointOutput::Effort (its gains are not used)"
                    .into(),
            });
        }
        let ik = match method {
            CartesianMethod::InverseKinematics => Some(
                IkSolver::new(
                    &model,
                    IkOptions {
                        method: IkMethod::LevenbergMarquardt,
                        max_attempts: 1,
                        max_iterations: 100,
                        stall_iterations: 100,
                        search: Search::First,
                        tolerance: [1e-12; 6],
                        ..IkOptions::default()
                    },
                )
                .map_err(|e| Error::Invalid {
                    what: "inverse kinematics".into(),
                    reason: e.to_string(),
                })?,
            ),
            _ => None,
        };
        let (nq, nv) = (model.nq(), model.nv());
        Ok(CartesianController {
            name: name.into(),
            method,
            output,
            frame: frame_index,
            mask: [true; 6],
            kinematics: KinematicsData::new(&model),
            dynamics: DynamicsData::new(&model),
            ik,
            jacobian: Matrix6xX::zeros(nv),
            jacobian_dot: Matrix6xX::zeros(nv),
            minv_jt: vec![Vector6::zeros(); nv],
            q: model.neutral(),
            v: vec![0.0; nv],
            q_ref: model.neutral(),
            q_next: vec![0.0; nq],
            v_ref: vec![0.0; nv],
            v_prev: vec![0.0; nv],
            a_ref: vec![0.0; nv],
            step: vec![0.0; nv],
            tau: vec![0.0; nv],
            twist_prev: Vector6::zeros(),
            started: false,
            joints,
            reference,
            model,
        })
    }

    /// Keeps only the task axes `[x, y, z, rx, ry, rz]` (world-aligned) marked `true`: the
    /// others are neither controlled nor constrained (a planar arm keeps its plane's axes).
    ///
    /// # Errors
    /// [`Error::Invalid`] when no axis is kept.
    pub fn with_mask(mut self, mask: [bool; 6]) -> Result<Self> {
        if !mask.iter().any(|&m| m) {
            return Err(Error::Invalid {
                what: "task mask".into(),
                reason: "keeps no axis; keep at least one of x, y, z, rx, ry, rz".into(),
            });
        }
        self.mask = mask;
        if let Some(ik) = &mut self.ik {
            let mut options = *ik.options();
            options.mask = mask;
            *ik = IkSolver::new(&self.model, options).map_err(|e| Error::Invalid {
                what: "inverse kinematics".into(),
                reason: e.to_string(),
            })?;
        }
        Ok(self)
    }

    /// The controlled frame's pose `X_WF` at the configuration of the last update (or
    /// activation).
    pub fn frame_pose(&self) -> Pose {
        frame_pose(&self.model, &self.kinematics, self.frame)
    }

    /// The joint reference `q_r` (len nq) of methods I and II.
    pub fn joint_reference(&self) -> &[f64] {
        &self.q_ref
    }

    fn load_state(&mut self, state: &[f64]) {
        load_joint_state(&self.joints, state, &mut self.q, &mut self.v);
    }

    fn masked(&self, e: &Vector6<f64>) -> Vector6<f64> {
        Vector6::from_fn(|k, _| if self.mask[k] { e[k] } else { 0.0 })
    }

    /// The placements and the masked Jacobian at the joint reference `q_r`.
    fn masked_jacobian_at_reference(&mut self) {
        compute_frame_jacobian(
            &self.model,
            &mut self.kinematics,
            &self.q_ref,
            self.frame,
            Reference::LocalWorldAligned,
            &mut self.jacobian,
        );
        self.mask_jacobian();
    }

    fn mask_jacobian(&mut self) {
        for (k, &keep) in self.mask.iter().enumerate() {
            if !keep {
                self.jacobian.row_mut(k).fill(0.0);
                self.jacobian_dot.row_mut(k).fill(0.0);
            }
        }
    }

    /// `out = J⁺_λ x` for the (masked) Jacobian in `self.jacobian`, `λ` per `damping`.
    fn damped_solve(&self, x: &Vector6<f64>, damping: Damping, out: &mut [f64]) {
        let mut gram = Matrix6::zeros();
        for c in 0..self.jacobian.ncols() {
            let col = self.jacobian.fixed_view::<6, 1>(0, c);
            gram += col * col.transpose();
        }
        let y = damped_inverse_times(&gram, &self.mask, damping, x);
        for (c, o) in out.iter_mut().enumerate() {
            *o = self.jacobian.column(c).dot(&y);
        }
    }

    /// The joint reference of method I at time `t`.
    fn inverse_kinematics_reference(
        &mut self,
        t: f64,
        target: &Pose,
        twist: &Vector6<f64>,
    ) -> Result<()> {
        let Some(ik) = self.ik.as_mut() else { return Ok(()) };
        let report = ik.solve(&self.model, self.frame, target, &self.q_ref).map_err(|e| {
            Error::Unreachable { controller: self.name.clone(), time: t, reason: e.to_string() }
        })?;
        if !report.converged {
            return Err(Error::Unreachable {
                controller: self.name.clone(),
                time: t,
                reason: format!(
                    "inverse kinematics did not converge (left {:.3e} m, {:.3e} rad)",
                    report.position_error, report.orientation_error
                ),
            });
        }
        self.q_ref.copy_from_slice(ik.solution());
        self.masked_jacobian_at_reference();
        let mut v_ref = core::mem::take(&mut self.v_ref);
        self.damped_solve(&self.masked(twist), Damping::default(), &mut v_ref);
        self.v_ref = v_ref;
        Ok(())
    }

    /// The joint reference of method II: `q̇_r` at the current `q_r`; `q_r` moves on after the
    /// output.
    fn resolved_rate_reference(
        &mut self,
        target: &Pose,
        twist: &Vector6<f64>,
        gain: f64,
        damping: Damping,
    ) {
        self.masked_jacobian_at_reference();
        let x = frame_pose(&self.model, &self.kinematics, self.frame);
        let e = task_error(&x, target, &self.mask);
        let mut v_ref = core::mem::take(&mut self.v_ref);
        self.damped_solve(&(self.masked(twist) + e * gain), damping, &mut v_ref);
        self.v_ref = v_ref;
    }

    /// The joint reference's command for methods I and II.
    fn joint_output(&mut self, period: f64, command: &mut [f64]) -> Result<()> {
        if self.started {
            for ((a, v), p) in self.a_ref.iter_mut().zip(&self.v_ref).zip(&self.v_prev) {
                *a = (v - p) / period;
            }
        } else {
            self.a_ref.fill(0.0);
        }
        self.v_prev.copy_from_slice(&self.v_ref);
        match self.output {
            JointOutput::Position => {
                for (k, j) in self.joints.iter().enumerate() {
                    command[k] = self.position_of(j);
                }
            }
            JointOutput::Velocity { gain } => {
                for (k, j) in self.joints.iter().enumerate() {
                    command[k] = self.v_ref[j.idx_v] + gain * self.joint_error(j);
                }
            }
            JointOutput::Effort(g) => {
                for j in &self.joints {
                    let i = j.idx_v;
                    self.tau[i] = self.a_ref[i]
                        + g.kv * (self.v_ref[i] - self.v[i])
                        + g.kp * self.joint_error(j);
                }
                let tau = rnea(&self.model, &mut self.dynamics, &self.q, &self.v, &self.tau)?;
                for (k, j) in self.joints.iter().enumerate() {
                    command[k] = tau[j.idx_v];
                }
            }
        }
        Ok(())
    }

    /// Joint `j`'s coordinate in `q` as the position interface reads it (continuous joints as
    /// the angle nearest the measured one).
    fn position_of(&self, j: &PlantJoint) -> f64 {
        if j.continuous {
            let measured = self.q[j.idx_q + 1].atan2(self.q[j.idx_q]);
            measured + self.joint_error(j)
        } else {
            self.q_ref[j.idx_q]
        }
    }

    /// `q_r − q` for joint `j` (continuous joints: the shorter way round).
    fn joint_error(&self, j: &PlantJoint) -> f64 {
        let i = j.idx_q;
        if j.continuous {
            let (c, s) = (self.q[i], self.q[i + 1]);
            let (cr, sr) = (self.q_ref[i], self.q_ref[i + 1]);
            // The angle from θ to θ_r: atan2(sin(θ_r − θ), cos(θ_r − θ)).
            (sr * c - cr * s).atan2(cr * c + sr * s)
        } else {
            self.q_ref[i] - self.q[i]
        }
    }

    fn jacobian_transpose(
        &mut self,
        target: &Pose,
        twist: &Vector6<f64>,
        stiffness: &[f64; 6],
        damping: &[f64; 6],
        joint_damping: f64,
        command: &mut [f64],
    ) -> Result<()> {
        compute_frame_jacobian(
            &self.model,
            &mut self.kinematics,
            &self.q,
            self.frame,
            Reference::LocalWorldAligned,
            &mut self.jacobian,
        );
        self.mask_jacobian();
        let x = frame_pose(&self.model, &self.kinematics, self.frame);
        let e = task_error(&x, target, &self.mask);
        let xdot = self.jacobian_times_v();
        let force = Vector6::from_fn(|k, _| {
            if self.mask[k] { stiffness[k] * e[k] + damping[k] * (twist[k] - xdot[k]) } else { 0.0 }
        });
        let g = gravity(&self.model, &mut self.dynamics, &self.q)?;
        for (k, j) in self.joints.iter().enumerate() {
            let i = j.idx_v;
            command[k] = self.jacobian.column(i).dot(&force) + g[i] - joint_damping * self.v[i];
        }
        Ok(())
    }

    fn jacobian_times_v(&self) -> Vector6<f64> {
        let mut out = Vector6::zeros();
        for (c, v) in self.v.iter().enumerate() {
            out += self.jacobian.column(c) * *v;
        }
        out
    }

    #[allow(clippy::too_many_arguments)]
    fn operational_space(
        &mut self,
        target: &Pose,
        twist: &Vector6<f64>,
        accel: &Vector6<f64>,
        kp: &[f64; 6],
        kd: &[f64; 6],
        null_damping: f64,
        damping: Damping,
        command: &mut [f64],
    ) -> Result<()> {
        compute_joint_jacobians_time_variation(&self.model, &mut self.kinematics, &self.q, &self.v);
        update_frame_placements(&self.model, &mut self.kinematics);
        frame_jacobian(
            &self.model,
            &self.kinematics,
            self.frame,
            Reference::LocalWorldAligned,
            &mut self.jacobian,
        );
        frame_jacobian_time_variation(
            &self.model,
            &self.kinematics,
            self.frame,
            Reference::LocalWorldAligned,
            &mut self.jacobian_dot,
        );
        self.mask_jacobian();
        let x = frame_pose(&self.model, &self.kinematics, self.frame);
        let e = task_error(&x, target, &self.mask);
        let xdot = self.jacobian_times_v();
        let mut jdot_v = Vector6::zeros();
        for (c, v) in self.v.iter().enumerate() {
            jdot_v += self.jacobian_dot.column(c) * *v;
        }
        let nv = self.model.nv();
        let minv = inverse_mass_matrix(&self.model, &mut self.dynamics, &self.q)?;
        // M⁻¹ Jᵀ, row by row of M⁻¹ (symmetric): row i is Σ_c M⁻¹_ic J_c.
        for i in 0..nv {
            let mut row = Vector6::zeros();
            for c in 0..nv {
                row += self.jacobian.column(c) * minv[(i, c)];
            }
            self.minv_jt[i] = row;
        }
        // J M⁻¹ Jᵀ = Σ_i J_i (M⁻¹ Jᵀ)_iᵀ.
        let mut inverse_lambda = Matrix6::zeros();
        for i in 0..nv {
            inverse_lambda += self.jacobian.column(i) * self.minv_jt[i].transpose();
        }
        let desired = Vector6::from_fn(|k, _| {
            if self.mask[k] {
                accel[k] + kd[k] * (twist[k] - xdot[k]) + kp[k] * e[k] - jdot_v[k]
            } else {
                0.0
            }
        });
        // Null space: τ₀ = −d q̇ projected by (I − Jᵀ J̄ᵀ), J̄ᵀ = Λ J M⁻¹, so
        // (I − Jᵀ J̄ᵀ) τ₀ = τ₀ − Jᵀ Λ (J M⁻¹ τ₀), and the task force and the projection share
        // one (damped) Λ: τ = Jᵀ Λ (desired − J M⁻¹ τ₀) + τ₀ + nle.
        for i in 0..nv {
            self.tau[i] = -null_damping * self.v[i];
        }
        let mut jminv_tau0 = Vector6::zeros();
        for i in 0..nv {
            jminv_tau0 += self.minv_jt[i] * self.tau[i];
        }
        let total =
            damped_inverse_times(&inverse_lambda, &self.mask, damping, &(desired - jminv_tau0));
        let nle = nonlinear_effects(&self.model, &mut self.dynamics, &self.q, &self.v)?;
        for (k, j) in self.joints.iter().enumerate() {
            let i = j.idx_v;
            command[k] = self.jacobian.column(i).dot(&total) + self.tau[i] + nle[i];
        }
        Ok(())
    }
}

/// `(A + λ I)⁻¹ x` over the kept axes of a symmetric positive semi-definite 6 × 6 `A`, with λ
/// from the smallest eigenvalue σ² of `A` by `damping` (so σ is a singular value of the matrix
/// whose Gram `A` is); axes not kept give 0.
fn damped_inverse_times(
    a: &Matrix6<f64>,
    mask: &[bool; 6],
    damping: Damping,
    x: &Vector6<f64>,
) -> Vector6<f64> {
    let mut a = *a;
    // Axes not kept are decoupled (their rows of J are zero): give them an eigenvalue above
    // every kept one, so the smallest eigenvalue is a kept axis'.
    let big = 1.0 + a.trace();
    for (k, &keep) in mask.iter().enumerate() {
        if !keep {
            a.row_mut(k).fill(0.0);
            a.column_mut(k).fill(0.0);
            a[(k, k)] = big;
        }
    }
    let eigen = SymmetricEigen::new(a);
    let smallest = eigen.eigenvalues.iter().copied().fold(f64::INFINITY, f64::min).max(0.0);
    let sigma = smallest.sqrt();
    let lambda = if sigma < damping.threshold {
        let r = sigma / damping.threshold;
        damping.max * (1.0 - r * r)
    } else {
        0.0
    };
    let mut y = Vector6::zeros();
    for (k, value) in eigen.eigenvalues.iter().enumerate() {
        let u = eigen.eigenvectors.column(k);
        let denominator = value.max(0.0) + lambda;
        if denominator > 0.0 {
            y += u * (u.dot(x) / denominator);
        }
    }
    for (k, &keep) in mask.iter().enumerate() {
        if !keep {
            y[k] = 0.0;
        }
    }
    y
}

fn check_gains(what: &str, values: &[f64]) -> Result<()> {
    for (k, g) in values.iter().enumerate() {
        if !(g.is_finite() && *g >= 0.0) {
            return Err(Error::Invalid {
                what: format!("{what}[{k}]"),
                reason: format!("must be ≥ 0 and finite, got {g}"),
            });
        }
    }
    Ok(())
}

fn check_damping(d: &Damping) -> Result<()> {
    for (what, x) in [("damping threshold", d.threshold), ("damping max", d.max)] {
        if !(x.is_finite() && x > 0.0) {
            return Err(Error::Invalid {
                what: what.into(),
                reason: format!("must be > 0 and finite, got {x}"),
            });
        }
    }
    Ok(())
}

fn check_method(method: &CartesianMethod) -> Result<()> {
    match method {
        CartesianMethod::InverseKinematics => Ok(()),
        CartesianMethod::ResolvedRate { gain, damping } => {
            check_gains("resolved-rate gain", &[*gain])?;
            check_damping(damping)
        }
        CartesianMethod::JacobianTranspose { stiffness, damping, joint_damping } => {
            check_gains("stiffness", stiffness)?;
            check_gains("damping", damping)?;
            check_gains("joint damping", &[*joint_damping])
        }
        CartesianMethod::OperationalSpace { kp, kd, null_damping, damping } => {
            check_gains("kp", kp)?;
            check_gains("kd", kd)?;
            check_gains("null damping", &[*null_damping])?;
            check_damping(damping)
        }
    }
}

fn check_output(output: &JointOutput) -> Result<()> {
    match output {
        JointOutput::Position => Ok(()),
        JointOutput::Velocity { gain } => check_gains("velocity output gain", &[*gain]),
        JointOutput::Effort(g) => check_gains("effort output gains (kp, kv)", &[g.kp, g.kv]),
    }
}

fn twist_vector(m: &Motion) -> Vector6<f64> {
    Vector6::new(m.linear.x, m.linear.y, m.linear.z, m.angular.x, m.angular.y, m.angular.z)
}

impl Controller for CartesianController {
    fn name(&self) -> &str {
        &self.name
    }

    fn command_interfaces(&self) -> Vec<String> {
        let kind = match self.output {
            JointOutput::Position => POSITION,
            JointOutput::Velocity { .. } => VELOCITY,
            JointOutput::Effort(_) => EFFORT,
        };
        self.joints.iter().map(|j| interface_name(&j.name, kind)).collect()
    }

    fn state_interfaces(&self) -> Vec<String> {
        position_velocity_interfaces(&self.joints)
    }

    fn on_activate(&mut self, state: &[f64]) -> Result<()> {
        self.load_state(state);
        self.q_ref.copy_from_slice(&self.q);
        self.v_ref.fill(0.0);
        self.v_prev.fill(0.0);
        self.started = false;
        linkwork_kinematics::forward_kinematics_frames(&self.model, &mut self.kinematics, &self.q);
        Ok(())
    }

    fn update(&mut self, t: f64, period: f64, state: &[f64], command: &mut [f64]) -> Result<()> {
        self.load_state(state);
        let (target, motion) = self.reference.pose_at(t);
        let twist = twist_vector(&motion);
        let accel =
            if self.started { (twist - self.twist_prev) / period } else { Vector6::zeros() };
        self.twist_prev = twist;
        let result = match self.method {
            CartesianMethod::InverseKinematics => {
                self.inverse_kinematics_reference(t, &target, &twist)?;
                self.joint_output(period, command)
            }
            CartesianMethod::ResolvedRate { gain, damping } => {
                if gain * period >= 1.0 {
                    return Err(Error::Invalid {
                        what: "resolved-rate gain".into(),
                        reason: format!(
                            "K · period = {gain} · {period} = {} must stay below 1 for the discrete \
                             loop to settle without overshoot; lower K or raise the rate",
                            gain * period
                        ),
                    });
                }
                self.resolved_rate_reference(&target, &twist, gain, damping);
                self.joint_output(period, command)?;
                for (s, v) in self.step.iter_mut().zip(&self.v_ref) {
                    *s = v * period;
                }
                integrate(&self.model, &self.q_ref, &self.step, &mut self.q_next);
                self.q_ref.copy_from_slice(&self.q_next);
                Ok(())
            }
            CartesianMethod::JacobianTranspose { stiffness, damping, joint_damping } => self
                .jacobian_transpose(&target, &twist, &stiffness, &damping, joint_damping, command),
            CartesianMethod::OperationalSpace { kp, kd, null_damping, damping } => self
                .operational_space(
                    &target,
                    &twist,
                    &accel,
                    &kp,
                    &kd,
                    null_damping,
                    damping,
                    command,
                ),
        };
        self.started = true;
        result
    }
}
