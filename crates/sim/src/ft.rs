//! Joint force–torque sensors: the wrench a joint transmits from its parent body to its child,
//! as a six-axis sensor mounted at the joint measures it — from linkwork-dynamics' RNEA on the
//! simulated motion (the last physics step's joint accelerations) with the step's contact forces
//! as external wrenches.

use linkwork_description::Model;
use linkwork_dynamics::{Data, rnea_with_external_forces};
use linkwork_geometry::{Force, Pose, Vector3};

use crate::error::Result;

/// The joint F/T sensors of a simulation and the buffers of their RNEA, sized once.
pub(crate) struct JointSensors {
    /// `(name, model joint index)` per sensor.
    pub(crate) sensors: Vec<(String, usize)>,
    data: Data,
    pub(crate) q: Vec<f64>,
    pub(crate) v: Vec<f64>,
    pub(crate) v_before: Vec<f64>,
    a: Vec<f64>,
    pub(crate) f_ext: Vec<Force>,
}

impl JointSensors {
    pub(crate) fn new(model: &Model, sensors: Vec<(String, usize)>) -> Self {
        JointSensors {
            sensors,
            data: Data::new(model),
            q: model.neutral(),
            v: vec![0.0; model.nv()],
            v_before: vec![0.0; model.nv()],
            a: vec![0.0; model.nv()],
            f_ext: vec![Force::zero(); model.njoints()],
        }
    }

    /// Adds the force `f` (N, world) acting at `point` (m, world) on the body of joint `i`, whose
    /// joint frame is at `X_WJ`, to its external wrench (in the joint frame, about its origin).
    pub(crate) fn add_contact(
        &mut self,
        i: usize,
        x_wj: &Pose,
        point: &Vector3<f64>,
        f: &Vector3<f64>,
    ) {
        let r = x_wj.rotation.inverse();
        let f_j = r * f;
        let lever = r * (point - x_wj.translation);
        self.f_ext[i] += Force { linear: f_j, angular: lever.cross(&f_j) };
    }

    /// The transmitted wrenches, after `q`, `v`, `v_before` and `f_ext` are loaded for a step
    /// of `h` (s): `out[6k..6k+6]` = `[force; torque]` of sensor `k` (N, N·m, the child's joint
    /// frame, about its origin).
    pub(crate) fn compute(&mut self, model: &Model, h: f64, out: &mut [f64]) -> Result<()> {
        for ((a, v), v0) in self.a.iter_mut().zip(&self.v).zip(&self.v_before) {
            *a = (v - v0) / h;
        }
        rnea_with_external_forces(model, &mut self.data, &self.q, &self.v, &self.a, &self.f_ext)?;
        for (k, (_, joint)) in self.sensors.iter().enumerate() {
            let f = &self.data.force[*joint];
            out[6 * k..6 * k + 3].copy_from_slice(f.linear.as_slice());
            out[6 * k + 3..6 * k + 6].copy_from_slice(f.angular.as_slice());
        }
        Ok(())
    }
}
