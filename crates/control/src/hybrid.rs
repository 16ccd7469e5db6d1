//! Hybrid control of force and position (lecture 9): in a *compliance frame* (the notes' task
//! frame, e.g. `z` along the normal of a surface) a selection `S` decides per axis whether
//! the tool's position or the force it applies is controlled — position along the surface,
//! force against it — after Raibert and Craig, at the torque level through the transposed
//! Jacobian:
//!
//! ```text
//! F_C,k = K_k e_k + D_k (ẋ_d,k − ẋ_k)                               (position axes, S_k = 1)
//! F_C,k = F_d,k + k_f (F_d,k − F_k) + k_i ∫(F_d,k − F_k) dt − D_f ẋ_k  (force axes,    S_k = 0)
//!          (the integral runs only while the sensor reads a force on the axis)
//! τ = Jᵀ [R_WC F_C]₆ + g(q) − d q̇
//! ```
//!
//! where `e` is the task error of [`task_error`] and `ẋ = J q̇` in the compliance frame's axes,
//! `F` the wrench the tool applies to the environment measured by a force–torque sensor,
//! `[R_WC ·]₆` rotates both halves of a wrench to world axes, and `J` is the frame's Jacobian at
//! its origin in world axes.
//!
//! The sensor is six state interfaces `<sensor>/force.x`, `force.y`, `force.z`, `torque.x`,
//! `torque.y`, `torque.z` (ros2_control's force–torque sensor names): the wrench the
//! environment exerts on the robot at the controlled frame's origin, in that frame's axes
//! (N, N·m) — what a wrist sensor reads. [`DynamicsSystem::with_contact`](crate::DynamicsSystem::with_contact)
//! exports them.

use linkwork_description::Model;
use linkwork_dynamics::{Data as DynamicsData, gravity};
use linkwork_geometry::nalgebra::{Matrix6xX, Vector6};
use linkwork_geometry::{Pose, Rotation3, Vector3};
use linkwork_kinematics::ik::task_error;
use linkwork_kinematics::{Data as KinematicsData, Reference, compute_frame_jacobian, frame_pose};
use linkwork_trajectory::CartesianTrajectory;

use crate::error::{Error, Result};
use crate::interface::{EFFORT, interface_name};
use crate::joints::{PlantJoint, load_joint_state, plant_joints, position_velocity_interfaces};
use crate::manager::Controller;

/// The six wrench interfaces of a force–torque sensor, in order.
pub const WRENCH_INTERFACES: [&str; 6] =
    ["force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z"];

/// Gains of [`HybridController`], per compliance-frame axis `[x, y, z, rx, ry, rz]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HybridGains {
    /// Position stiffness `K` (N/m, N·m/rad), used on position axes.
    pub stiffness: [f64; 6],
    /// Position damping `D` (N·s/m, N·m·s/rad), used on position axes.
    pub damping: [f64; 6],
    /// Proportional force gain `k_f` (dimensionless), used on force axes.
    pub force_p: f64,
    /// Integral force gain `k_i` (1/s), used on force axes.
    pub force_i: f64,
    /// Velocity damping on force axes `D_f` (N·s/m, N·m·s/rad): what keeps the free approach to a
    /// surface slow.
    pub force_damping: [f64; 6],
    /// Joint damping `d` (N·m·s/rad or N·s/m).
    pub joint_damping: f64,
}

/// Position along the axes of a selection, force along the others (see the
/// [module docs](self)).
pub struct HybridController {
    name: String,
    model: Model,
    frame: usize,
    sensor: String,
    compliance: Rotation3<f64>,
    position_axes: [bool; 6],
    gains: HybridGains,
    force_target: [f64; 6],
    reference: Box<dyn CartesianTrajectory>,
    joints: Vec<PlantJoint>,
    kinematics: KinematicsData,
    dynamics: DynamicsData,
    jacobian: Matrix6xX<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    integral: [f64; 6],
    applied: [f64; 6],
}

impl HybridController {
    /// Controls frame `frame` of `model`: the axes of the compliance frame (rotation `R_WC`,
    /// world) marked `true` in `position_axes` follow `reference`, the others apply
    /// `force_target` (N, N·m, compliance axes: the wrench the tool applies to the
    /// environment), measured by the sensor `sensor` (its interfaces
    /// `<sensor>/force.x`, … — see the [module docs](self)).
    ///
    /// # Errors
    /// [`Error::Invalid`] for an unknown frame, negative or non-finite gains or a non-finite
    /// force target; the model errors of the plant joints.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: &str,
        model: Model,
        frame: &str,
        sensor: &str,
        compliance: Rotation3<f64>,
        position_axes: [bool; 6],
        gains: HybridGains,
        force_target: [f64; 6],
        reference: Box<dyn CartesianTrajectory>,
    ) -> Result<Self> {
        let joints = plant_joints(&model)?;
        let frame_index = model
            .frame_index(frame)
            .map_err(|e| Error::Invalid { what: "frame".into(), reason: e.to_string() })?;
        let scalars = [gains.force_p, gains.force_i, gains.joint_damping];
        for (what, values) in [
            ("stiffness", &gains.stiffness[..]),
            ("damping", &gains.damping[..]),
            ("force damping", &gains.force_damping[..]),
            ("force gains (force_p, force_i, joint_damping)", &scalars[..]),
        ] {
            if let Some(k) = values.iter().position(|g| !(g.is_finite() && *g >= 0.0)) {
                return Err(Error::Invalid {
                    what: format!("{what}[{k}]"),
                    reason: format!("must be ≥ 0 and finite, got {}", values[k]),
                });
            }
        }
        if let Some(k) = force_target.iter().position(|f| !f.is_finite()) {
            return Err(Error::NotFinite {
                what: format!("force target[{k}]"),
                value: force_target[k],
            });
        }
        if compliance.matrix().iter().any(|x| !x.is_finite()) {
            return Err(Error::Invalid {
                what: "compliance frame".into(),
                reason: "its rotation has a NaN or infinite entry".into(),
            });
        }
        let nv = model.nv();
        Ok(HybridController {
            name: name.into(),
            frame: frame_index,
            sensor: sensor.into(),
            compliance,
            position_axes,
            gains,
            force_target,
            reference,
            kinematics: KinematicsData::new(&model),
            dynamics: DynamicsData::new(&model),
            jacobian: Matrix6xX::zeros(nv),
            q: model.neutral(),
            v: vec![0.0; nv],
            integral: [0.0; 6],
            applied: [0.0; 6],
            joints,
            model,
        })
    }

    /// Changes the wrench to apply on the force axes (N, N·m, compliance axes); the force
    /// integral is kept (bumpless).
    ///
    /// # Errors
    /// [`Error::NotFinite`] naming a NaN or infinite entry.
    pub fn set_force_target(&mut self, force_target: [f64; 6]) -> Result<()> {
        if let Some(k) = force_target.iter().position(|f| !f.is_finite()) {
            return Err(Error::NotFinite {
                what: format!("force target[{k}]"),
                value: force_target[k],
            });
        }
        self.force_target = force_target;
        Ok(())
    }

    /// The wrench the tool applied to the environment at the last update (N, N·m, compliance
    /// axes), from the sensor.
    pub fn applied_wrench(&self) -> [f64; 6] {
        self.applied
    }

    /// The controlled frame's pose at the last update.
    pub fn frame_pose(&self) -> Pose {
        frame_pose(&self.model, &self.kinematics, self.frame)
    }

    fn load_state(&mut self, state: &[f64]) {
        load_joint_state(&self.joints, state, &mut self.q, &mut self.v);
    }

    /// A world 6-vector `[linear; angular]` in compliance axes.
    fn to_compliance(&self, x: &Vector6<f64>) -> Vector6<f64> {
        let rt = self.compliance.inverse();
        let (l, a) = (rt * x.fixed_rows::<3>(0), rt * x.fixed_rows::<3>(3));
        Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
    }
}

impl Controller for HybridController {
    fn name(&self) -> &str {
        &self.name
    }

    fn command_interfaces(&self) -> Vec<String> {
        self.joints.iter().map(|j| interface_name(&j.name, EFFORT)).collect()
    }

    fn state_interfaces(&self) -> Vec<String> {
        let mut names = position_velocity_interfaces(&self.joints);
        names.extend(WRENCH_INTERFACES.iter().map(|w| interface_name(&self.sensor, w)));
        names
    }

    fn on_activate(&mut self, state: &[f64]) -> Result<()> {
        self.load_state(state);
        self.integral = [0.0; 6];
        linkwork_kinematics::forward_kinematics_frames(&self.model, &mut self.kinematics, &self.q);
        Ok(())
    }

    fn update(&mut self, t: f64, period: f64, state: &[f64], command: &mut [f64]) -> Result<()> {
        self.load_state(state);
        let n = self.joints.len();
        compute_frame_jacobian(
            &self.model,
            &mut self.kinematics,
            &self.q,
            self.frame,
            Reference::LocalWorldAligned,
            &mut self.jacobian,
        );
        let x = frame_pose(&self.model, &self.kinematics, self.frame);
        let (target, motion) = self.reference.pose_at(t);
        let e = self.to_compliance(&task_error(&x, &target, &[true; 6]));
        let twist = Vector6::new(
            motion.linear.x,
            motion.linear.y,
            motion.linear.z,
            motion.angular.x,
            motion.angular.y,
            motion.angular.z,
        );
        let desired_rate = self.to_compliance(&twist);
        let mut xdot = Vector6::zeros();
        for (c, v) in self.v.iter().enumerate() {
            xdot += self.jacobian.column(c) * *v;
        }
        let xdot = self.to_compliance(&xdot);
        // The sensor: the environment's wrench on the robot in the frame's axes; the tool
        // applies its opposite.
        let w = &state[2 * n..2 * n + 6];
        let (f, m) = (
            x.rotation * Vector3::new(w[0], w[1], w[2]),
            x.rotation * Vector3::new(w[3], w[4], w[5]),
        );
        let applied = -self.to_compliance(&Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z));
        let g = self.gains;
        let mut wrench_c = Vector6::zeros();
        for k in 0..6 {
            self.applied[k] = applied[k];
            wrench_c[k] = if self.position_axes[k] {
                g.stiffness[k] * e[k] + g.damping[k] * (desired_rate[k] - xdot[k])
            } else {
                let error = self.force_target[k] - applied[k];
                // Conditional integration: only in contact (the sensor reads a force on this
                // axis), so the free approach does not wind the integral up.
                if applied[k] != 0.0 {
                    self.integral[k] += error * period;
                }
                self.force_target[k] + g.force_p * error + g.force_i * self.integral[k]
                    - g.force_damping[k] * xdot[k]
            };
        }
        let (l, a) = (
            self.compliance * wrench_c.fixed_rows::<3>(0),
            self.compliance * wrench_c.fixed_rows::<3>(3),
        );
        let wrench = Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z);
        let gq = gravity(&self.model, &mut self.dynamics, &self.q)?;
        for (k, j) in self.joints.iter().enumerate() {
            let i = j.idx_v;
            command[k] = self.jacobian.column(i).dot(&wrench) + gq[i] - g.joint_damping * self.v[i];
        }
        Ok(())
    }
}
