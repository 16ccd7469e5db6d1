//! The joint-torque regressor of the inverse dynamics: `τ = Y(q, v, a) π`, linear in the
//! inertial parameters `π` of the bodies — the basis of identification and of adaptive control.
//!
//! Each body contributes ten parameters in Pinocchio's order (`Inertia::toDynamicParameters`):
//! `[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]`, with `c` the centre of mass
//! and `I` the rotational inertia about the body's joint-frame origin, both in the joint frame
//! (kg, kg·m, kg·m²). The body's spatial force `f = I(π) a + v ×* I(π) v` is linear in `π`, so
//! the regressor's columns for body `j` are the forces of the ten unit parameter vectors, moved
//! up the tree and projected on each supporting joint's motion subspace — the backward pass of
//! RNEA applied to columns instead of one force. The model's armature is not a body parameter:
//! `rnea = Y π + armature ∘ a`.

use linkwork_description::Model;
use linkwork_geometry::{Force, Inertia, Motion, Vector3};
use nalgebra::{DMatrix, DVector};

use crate::data::Data;
use crate::error::{Result, check_inputs, check_output};
use crate::rnea::forward_pass;

/// Inertial parameters per body.
pub const PARAMETERS_PER_BODY: usize = 10;

/// `π` of one body from its spatial inertia, in Pinocchio's order `[m, m c_x, m c_y, m c_z,
/// I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]` (`I` about the joint-frame origin; kg, kg·m, kg·m²).
pub fn dynamic_parameters(inertia: &Inertia) -> [f64; PARAMETERS_PER_BODY] {
    let m = inertia.mass();
    let h = inertia.com() * m;
    let i = inertia.inertia_origin();
    [m, h.x, h.y, h.z, i[(0, 0)], i[(0, 1)], i[(1, 1)], i[(0, 2)], i[(1, 2)], i[(2, 2)]]
}

/// The parameters of every body of `model` in joint order (len 10·(njoints − 1)): the `π` with
/// `τ = Y π` for the model itself.
pub fn model_parameters(model: &Model) -> DVector<f64> {
    let mut pi = DVector::zeros(PARAMETERS_PER_BODY * (model.njoints() - 1));
    for (j, joint) in model.joints().iter().enumerate().skip(1) {
        let p = dynamic_parameters(&joint.inertia);
        pi.as_mut_slice()[PARAMETERS_PER_BODY * (j - 1)..PARAMETERS_PER_BODY * j]
            .copy_from_slice(&p);
    }
    pi
}

/// `I(π) v` for the parameters `p` (any values: the map is linear in them), linear first:
/// `[m v − h × ω ; I_o ω + h × v]`.
fn momentum(p: &[f64; PARAMETERS_PER_BODY], v: &Motion) -> Force {
    let h = Vector3::new(p[1], p[2], p[3]);
    let w = &v.angular;
    let io_w = Vector3::new(
        p[4] * w.x + p[5] * w.y + p[7] * w.z,
        p[5] * w.x + p[6] * w.y + p[8] * w.z,
        p[7] * w.x + p[8] * w.y + p[9] * w.z,
    );
    Force { linear: v.linear * p[0] - h.cross(w), angular: io_w + h.cross(&v.linear) }
}

/// The joint-torque regressor `Y(q, v, a)` into `data.torque_regressor` (nv × 10·(njoints −
/// 1)), for `q` (len nq) and `v`, `a` (len nv), gravity included: `rnea(q, v, a) = Y π +
/// armature ∘ a` with `π` = [`model_parameters`]. Column block `j − 1` belongs to body `j`; its
/// rows are zero outside the joints that support the body. Also leaves RNEA's placements,
/// velocities and accelerations in `data`. The first call sizes the buffer; later calls
/// allocate nothing.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite input entry,
/// [`Error::Overflow`](crate::Error::Overflow) when an entry overflows.
///
/// # Panics
/// If a vector has the wrong length.
pub fn joint_torque_regressor<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DMatrix<f64>> {
    linkwork_geometry::check_len("a", a.len(), model.nv());
    let inputs = [("q", q), ("v", v), ("a", a)];
    check_inputs(&inputs)?;
    forward_pass(model, data, q, Some(v), Some(a));
    let (nv, bodies) = (model.nv(), model.njoints() - 1);
    let columns = PARAMETERS_PER_BODY * bodies;
    if data.torque_regressor.nrows() != nv || data.torque_regressor.ncols() != columns {
        data.torque_regressor = DMatrix::zeros(nv, columns);
    } else {
        data.torque_regressor.fill(0.0);
    }
    let joints = model.joints();
    let mut rows = [0.0; 6];
    for j in 1..joints.len() {
        let (vel, acc) = (&data.velocity[j], &data.acceleration[j]);
        let mut forces = [Force::zero(); PARAMETERS_PER_BODY];
        for (k, f) in forces.iter_mut().enumerate() {
            let mut unit = [0.0; PARAMETERS_PER_BODY];
            unit[k] = 1.0;
            *f = momentum(&unit, acc) + vel.cross_force(&momentum(&unit, vel));
        }
        let mut i = j;
        while i != 0 {
            let joint = &joints[i];
            let n = joint.nv();
            for (k, f) in forces.iter_mut().enumerate() {
                data.subspace[i].transpose_force(f, &mut rows[..n]);
                for (c, r) in rows[..n].iter().enumerate() {
                    data.torque_regressor[(joint.idx_v + c, PARAMETERS_PER_BODY * (j - 1) + k)] =
                        *r;
                }
                if joint.parent != 0 {
                    *f = data.joint_in_parent[i].act_force(f);
                }
            }
            i = joint.parent;
        }
    }
    check_output("Y", data.torque_regressor.as_slice(), 0, &inputs)?;
    Ok(&data.torque_regressor)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rnea;
    use linkwork_description::{RandomModel, RootJoint};
    use linkwork_geometry::random::Rng;

    #[test]
    fn the_regressor_times_the_parameters_is_rnea_on_random_trees() {
        let mut rng = Rng::seed_from_u64(16);
        let mut checked = 0;
        for seed in 0..20 {
            for root in [RootJoint::Fixed, RootJoint::FreeFlyer] {
                let random = RandomModel::tree(3 + seed as usize % 9, seed);
                let model = Model::new(random.description(), root).unwrap();
                let mut data = Data::new(&model);
                let q = model.random_configuration(&mut rng);
                let v: Vec<f64> = (0..model.nv()).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
                let a: Vec<f64> = (0..model.nv()).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
                let y = joint_torque_regressor(&model, &mut data, &q, &v, &a).unwrap().clone();
                let pi = model_parameters(&model);
                let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
                let mut predicted = &y * &pi;
                for (p, (arm, ak)) in predicted.iter_mut().zip(model.armature().iter().zip(&a)) {
                    *p += arm * ak;
                }
                let scale = tau.amax().max(1.0);
                let err = (&predicted - &tau).amax();
                assert!(err <= 1e-10 * scale, "seed {seed} {root:?}: {err} of {scale}");
                checked += 1;
            }
        }
        assert_eq!(checked, 40);
    }
}
