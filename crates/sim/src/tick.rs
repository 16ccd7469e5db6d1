//! The control tick of [`RapierSystem`]: reading the joints, base and sensors, and writing the
//! commands into drives and body torques before stepping the world.

use linkwork_control::{
    EFFORT, Error as ControlError, POSITION, Result as ControlResult, System, VELOCITY,
    WRENCH_INTERFACES, interface_name,
};
use linkwork_geometry::{UnitQuaternion, Vector3};
use rapier3d_f64::prelude::{JointAxesMask, MotorModel};

use crate::contacts::{Owner, for_each_contact};
use crate::convert::{from_glam, pose_from_glam, to_glam};
use crate::error::{Error, Result};
use crate::system::{BASE_INTERFACES, IMU_INTERFACES, RapierSystem, WORLD_BOUND};

/// The name of a floating base's state interfaces' prefix.
pub(crate) const BASE: &str = "root_joint";

impl RapierSystem {
    /// Sets the joint drives for this tick's commands: motors for position and velocity
    /// commands, stored efforts (clamped to the effort limit) for effort commands.
    fn load_commands(&mut self, command: &[f64]) {
        let drives = self.modes.iter().any(|[p, v, _]| *p || *v);
        for (k, j) in self.robot.joints.iter().enumerate() {
            let limit = j.effort_limit;
            self.effort[k] =
                if self.modes[k][2] { command[3 * k + 2].clamp(-limit, limit) } else { 0.0 };
        }
        // The multibody's motors are set only when a drive is (or was) on: nothing to do
        // otherwise.
        if !drives && !self.drives_on {
            return;
        }
        self.drives_on = drives;
        let mb =
            self.robot.multibody.and_then(|i| self.physics.multibody_joints.get_multibody_mut(i));
        let Some(mb) = mb else { return };
        for (k, j) in self.robot.joints.iter().enumerate() {
            let [position, velocity, _] = self.modes[k];
            let limit = j.effort_limit;
            let Some(link) = mb.link_mut(j.link) else { continue };
            let data = &mut link.joint.data;
            let bit: JointAxesMask = j.axis.into();
            if position || velocity {
                let g = self.gains[k];
                let (target, kp) = if position { (command[3 * k], g.kp) } else { (0.0, 0.0) };
                let target_velocity = if velocity { command[3 * k + 1] } else { 0.0 };
                self.targets[k] = [target, target_velocity];
                data.set_motor(j.axis, target, target_velocity, kp, g.kd);
                data.set_motor_model(j.axis, MotorModel::ForceBased);
                data.set_motor_max_force(j.axis, if limit.is_finite() { limit } else { f64::MAX });
            } else {
                data.motor_axes &= !bit;
                data.motors[j.axis as usize].impulse = 0.0;
            }
        }
    }

    /// Equal and opposite torques (forces at the joint origin, for prismatic joints) on each
    /// effort-commanded joint's two bodies: `Jᵀ` of the pair is then the joint's column alone.
    fn apply_efforts(&mut self) {
        let any = self.effort.iter().any(|t| *t != 0.0);
        // Bodies are touched only when there is something to apply or to clear.
        if !any && !self.forces_on {
            return;
        }
        self.forces_on = any;
        let bodies = &mut self.physics.bodies;
        for b in &self.robot.bodies {
            if let Some(rb) = bodies.get_mut(b.handle) {
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        for (k, j) in self.robot.joints.iter().enumerate() {
            let tau = self.effort[k];
            if tau == 0.0 {
                continue;
            }
            let pose = *bodies[j.body].position();
            let axis = pose.rotation * to_glam(&j.axis_in_body);
            let at = pose.translation;
            for (handle, sign) in [(j.body, 1.0), (j.parent_body, -1.0)] {
                let Some(rb) = bodies.get_mut(handle) else { continue };
                if j.prismatic {
                    rb.add_force_at_point(axis * (sign * tau), at, false);
                } else {
                    rb.add_torque(axis * (sign * tau), false);
                }
            }
        }
    }

    /// The first robot body or object whose state is not finite or out of the world, or joint
    /// moving faster than [`WORLD_BOUND`] (rad/s or m/s).
    fn instability(&self) -> Option<(String, &'static str)> {
        let mb = self.robot.multibody.and_then(|i| self.physics.multibody_joints.get_multibody(i));
        if let Some(mb) = mb {
            let v = mb.generalized_velocity();
            for j in &self.robot.joints {
                let x = v[j.dof];
                if !x.is_finite() || x.abs() > WORLD_BOUND {
                    let body = self.robot.bodies[j.model_joint].name.clone();
                    return Some((body, "moves its joint faster than 1e6 rad/s or m/s"));
                }
            }
        }
        let robot = self.robot.bodies.iter().skip(1).map(|b| (b.name.as_str(), b.handle));
        let objects = self.objects.iter().map(|o| (o.0.as_str(), o.1));
        for (name, handle) in robot.chain(objects) {
            let rb = &self.physics.bodies[handle];
            let p = rb.translation();
            let finite = |v: glamx::DVec3| v.is_finite();
            if !finite(p) || !rb.rotation().is_finite() {
                return Some((name.to_owned(), "has a non-finite position"));
            }
            if !finite(rb.linvel()) || !finite(rb.angvel()) {
                return Some((name.to_owned(), "has a non-finite velocity"));
            }
            if p.abs().max_element() > WORLD_BOUND {
                return Some((name.to_owned(), "left the world (|position| > 1e6 m)"));
            }
        }
        None
    }

    /// Collects the last step's contact points and adds them to the contact sensors.
    fn collect_contacts(&mut self, dt: f64) {
        self.contacts.clear();
        let contacts = &mut self.contacts;
        for_each_contact(&self.physics.narrow_phase, &self.physics.colliders, dt, |c| {
            contacts.push(c)
        });
        for s in &mut self.sensors {
            let origin =
                pose_from_glam(self.physics.bodies[self.robot.bodies[s.body].handle].position())
                    * s.placement;
            for c in self.contacts.iter().filter(|c| c.on == Owner::Robot(s.body)) {
                s.force += c.force;
                s.torque += (c.point - origin.translation).cross(&c.force);
            }
            s.steps += 1;
        }
    }

    /// Advances the world by one control period of `period` (s).
    pub(crate) fn advance(&mut self, command: &[f64], period: f64) -> Result<()> {
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::Invalid {
                what: "period".into(),
                reason: format!("must be positive and finite (s), got {period}"),
            });
        }
        self.load_commands(command);
        for s in &mut self.sensors {
            s.force = Vector3::zeros();
            s.torque = Vector3::zeros();
            s.steps = 0;
        }
        let h = period / self.substeps as f64;
        self.step_dt = h;
        for s in 0..self.substeps {
            if s + 1 == self.substeps
                && let Some(mut ft) = self.ft.take()
            {
                // The joint F/T sensors difference the velocities over the last step.
                self.model_state(&mut ft.q, &mut ft.v_before);
                self.ft = Some(ft);
            }
            self.apply_efforts();
            self.physics.step(h);
            self.collect_contacts(h);
            if let Some((body, reason)) = self.instability() {
                return Err(Error::Unstable {
                    tick: self.tick,
                    time: self.time,
                    body,
                    reason: reason.to_owned(),
                });
            }
        }
        self.tick += 1;
        self.time += period;
        Ok(())
    }

    /// Fills `state` (the layout of [`System::state_interface_names`]).
    ///
    /// # Errors
    /// The joint F/T sensors' RNEA failing (an overflow).
    fn fill_state(&mut self, state: &mut [f64]) -> Result<()> {
        let mut at = 0;
        for (k, j) in self.robot.joints.iter().enumerate() {
            let (q, v) = self.joint_state(j);
            let [position, velocity, _] = self.modes[k];
            // rapier does not write back a multibody motor's impulse: the drive's effort is its
            // law at the state read, clamped as the motor is.
            let effort = if position || velocity {
                let g = self.gains[k];
                let [target, target_velocity] = self.targets[k];
                let kp = if position { g.kp } else { 0.0 };
                let law = kp * (target - q) + g.kd * (target_velocity - v);
                law.clamp(-j.effort_limit, j.effort_limit)
            } else {
                self.effort[k]
            };
            state[at..at + 3].copy_from_slice(&[q, v, effort]);
            at += 3;
        }
        if let Some(base) = self.robot.floating {
            let rb = &self.physics.bodies[base];
            let pose = pose_from_glam(rb.position());
            let q = UnitQuaternion::from_rotation_matrix(&pose.rotation);
            let v = from_glam(rb.velocity_at_point(to_glam(&pose.translation)));
            let w = from_glam(rb.angvel());
            let values = [
                pose.translation.x,
                pose.translation.y,
                pose.translation.z,
                q.i,
                q.j,
                q.k,
                q.w,
                v.x,
                v.y,
                v.z,
                w.x,
                w.y,
                w.z,
            ];
            state[at..at + 13].copy_from_slice(&values);
            at += 13;
        }
        for s in &self.sensors {
            let r =
                (pose_from_glam(self.physics.bodies[self.robot.bodies[s.body].handle].position())
                    * s.placement)
                    .rotation;
            let n = s.steps.max(1) as f64;
            let f = r.inverse() * (s.force / n);
            let t = r.inverse() * (s.torque / n);
            state[at..at + 3].copy_from_slice(f.as_slice());
            state[at + 3..at + 6].copy_from_slice(t.as_slice());
            at += 6;
        }
        let gravity = *self.model.gravity();
        let time = self.time;
        for imu in &mut self.imus {
            let rb = &self.physics.bodies[self.robot.bodies[imu.body].handle];
            let pose = pose_from_glam(rb.position()) * imu.placement;
            let v = from_glam(rb.velocity_at_point(to_glam(&pose.translation)));
            let w = from_glam(rb.angvel());
            match imu.last_velocity {
                Some((last, t0)) if time > t0 => imu.acceleration = (v - last) / (time - t0),
                Some(_) => {}
                None => imu.acceleration = Vector3::zeros(),
            }
            imu.last_velocity = Some((v, time));
            let r_inv = pose.rotation.inverse();
            let q = UnitQuaternion::from_rotation_matrix(&pose.rotation);
            let w_l = r_inv * w;
            let a_l = r_inv * (imu.acceleration - gravity);
            let values = [q.i, q.j, q.k, q.w, w_l.x, w_l.y, w_l.z, a_l.x, a_l.y, a_l.z];
            state[at..at + 10].copy_from_slice(&values);
            at += 10;
        }
        if let Some(mut ft) = self.ft.take() {
            let (mut q, mut v) = (std::mem::take(&mut ft.q), std::mem::take(&mut ft.v));
            self.model_state(&mut q, &mut v);
            (ft.q, ft.v) = (q, v);
            ft.f_ext.fill(linkwork_geometry::Force::zero());
            for c in &self.contacts {
                if let Owner::Robot(i) = c.on
                    && i > 0
                {
                    let x_wj =
                        pose_from_glam(self.physics.bodies[self.robot.bodies[i].handle].position());
                    ft.add_contact(i, &x_wj, &c.point, &c.force);
                }
            }
            let n = 6 * ft.sensors.len();
            let result = if self.step_dt > 0.0 {
                ft.compute(&self.model, self.step_dt, &mut state[at..at + n])
            } else {
                state[at..at + n].fill(0.0);
                Ok(())
            };
            self.ft = Some(ft);
            result?;
        }
        Ok(())
    }
}

impl System for RapierSystem {
    fn name(&self) -> &str {
        &self.name
    }

    fn state_interface_names(&self) -> Vec<String> {
        let mut names: Vec<String> = self
            .robot
            .joints
            .iter()
            .flat_map(|j| [POSITION, VELOCITY, EFFORT].map(|q| interface_name(&j.name, q)))
            .collect();
        if self.robot.floating.is_some() {
            names.extend(BASE_INTERFACES.iter().map(|i| interface_name(BASE, i)));
        }
        for s in &self.sensors {
            names.extend(WRENCH_INTERFACES.iter().map(|w| interface_name(&s.link, w)));
        }
        for imu in &self.imus {
            names.extend(IMU_INTERFACES.iter().map(|i| interface_name(&imu.name, i)));
        }
        if let Some(ft) = &self.ft {
            for (name, _) in &ft.sensors {
                names.extend(WRENCH_INTERFACES.iter().map(|w| interface_name(name, w)));
            }
        }
        names
    }

    fn attach_object(&mut self, object: &str, link: &str) -> ControlResult<bool> {
        self.grasp(object, link).map_err(|e| e.into_control(&self.name, "attach_object"))?;
        Ok(true)
    }

    fn detach_object(&mut self, object: &str) -> ControlResult<bool> {
        self.release(object).map_err(|e| e.into_control(&self.name, "detach_object"))?;
        Ok(true)
    }

    fn object_pose(&self, object: &str) -> Option<linkwork_geometry::Pose> {
        RapierSystem::object_pose(self, object).ok()
    }

    fn command_interface_names(&self) -> Vec<String> {
        self.robot
            .joints
            .iter()
            .flat_map(|j| [POSITION, VELOCITY, EFFORT].map(|q| interface_name(&j.name, q)))
            .collect()
    }

    fn command_modes_changed(&mut self, active: &[bool]) -> ControlResult<()> {
        for (k, m) in self.modes.iter_mut().enumerate() {
            *m = [active[3 * k], active[3 * k + 1], active[3 * k + 2]];
        }
        Ok(())
    }

    fn read(&mut self, _t: f64, _period: f64, state: &mut [f64]) -> ControlResult<()> {
        let result = self.fill_state(state);
        result.map_err(|e: Error| -> ControlError { e.into_control(&self.name, "read") })
    }

    fn write(
        &mut self,
        _t: f64,
        period: f64,
        command: &[f64],
        active: &[bool],
    ) -> ControlResult<()> {
        // The modes come from `command_modes_changed`; `active` is the same mask.
        debug_assert_eq!(active.len(), 3 * self.modes.len());
        let result = self.advance(command, period);
        result.map_err(|e: Error| -> ControlError { e.into_control(&self.name, "write") })
    }
}
