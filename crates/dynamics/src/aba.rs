//! Forward dynamics by the articulated-body algorithm (Featherstone), O(n).
//!
//! Three passes, all in the bodies' joint frames:
//! 1. base to leaves: placements, velocities `v_i`, velocity-product accelerations
//!    `c_i = v_i × S_i q̇_i`, and each body's own inertia `I^A_i = I_i` and bias force
//!    `p^A_i = v_i ×* I_i v_i − f_ext,i`;
//! 2. leaves to base: with `U = I^A S`, `D = Sᵀ U` and `u = τ − Sᵀ p^A`, a body hands its parent
//!    the articulated inertia `I^a = I^A − U D⁻¹ Uᵀ` and bias `p^a = p^A + I^a c + U D⁻¹ u`,
//!    both moved to the parent frame;
//! 3. base to leaves: `a' = X⁻¹ a_λ + c` (with `a_0 = −g`), `q̈ = D⁻¹ (u − Uᵀ a')`, `a = a' + S q̈`.

use linkwork_description::Model;
use linkwork_geometry::{Force, Motion};
use linkwork_kinematics::joint::transform;
use nalgebra::{DVector, Matrix6, Vector6};

use crate::data::Data;
use crate::inertia::add_articulated_to_parent;
use crate::rnea::check_len;

/// The joint accelerations `q̈ = M⁻¹ (τ − C q̇ − g)` (len nv) into `data.ddq`, for `q` (len nq),
/// `v` and `tau` (len nv, N·m or N). The model's [armature](Model::armature) is included.
///
/// A joint whose subtree has no inertia for its motion (a massless leaf) makes `M` singular;
/// its acceleration then comes out infinite or NaN. [`forward_dynamics`](crate::forward_dynamics)
/// reports that case as an error instead.
///
/// # Panics
/// If a vector has the wrong length (a caller bug).
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> &'a DVector<f64> {
    aba_impl(model, data, q, v, tau, None)
}

/// [`aba`] with external forces `f_ext` (len njoints, entry 0 unused): the wrench on each body in
/// its joint frame (N, N·m; linear first).
///
/// # Panics
/// If a vector has the wrong length.
pub fn aba_with_external_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    f_ext: &[Force],
) -> &'a DVector<f64> {
    check_len("f_ext", f_ext.len(), model.njoints());
    aba_impl(model, data, q, v, tau, Some(f_ext))
}

fn aba_impl<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    f_ext: Option<&[Force]>,
) -> &'a DVector<f64> {
    check_len("q", q.len(), model.nq());
    check_len("v", v.len(), model.nv());
    check_len("tau", tau.len(), model.nv());
    let joints = model.joints();
    let n = joints.len();

    // Pass 1.
    data.velocity[0] = Motion::zero();
    for i in 1..n {
        let j = &joints[i];
        let x = transform(&j.kind, &j.placement, &q[j.idx_q..j.idx_q + j.nq()]);
        let s = &data.subspace[i];
        let vj = &v[j.idx_v..j.idx_v + j.nv()];
        let mut vel =
            if j.parent == 0 { Motion::zero() } else { x.inv_act_motion(&data.velocity[j.parent]) };
        s.add_motion(&mut vel, vj);
        data.velocity_product[i] = s.cross(&vel, vj);
        let body = &data.body[i];
        data.articulated[i] = body.matrix();
        let mut p = vel.cross_force(&body.mul_motion(&vel));
        if let Some(f) = f_ext {
            p -= f[i];
        }
        data.bias[i] = p;
        data.velocity[i] = vel;
        data.joint_in_parent[i] = x;
    }

    // Pass 2.
    let armature = model.armature();
    for i in (1..n).rev() {
        let j = &joints[i];
        let nvi = j.nv();
        let iv = j.idx_v;
        let s = data.subspace[i];
        let ia = data.articulated[i];
        let pa = data.bias[i];
        let mut d = Matrix6::<f64>::identity();
        for k in 0..nvi {
            let u = match s.unit_index() {
                Some(c) => ia.column(c).into_owned(),
                None => ia * s.column(k).to_vector6(),
            };
            data.aba_u[iv + k] = Force::from_vector6(&u);
            data.aba_bias_torque[iv + k] = tau[iv + k] - s.column_dot(k, &pa);
        }
        for k in 0..nvi {
            for l in 0..nvi {
                d[(l, k)] = s.column_dot(l, &data.aba_u[iv + k]);
            }
            d[(k, k)] += armature[iv + k];
        }
        let d_inv = if nvi == 1 {
            let mut m = Matrix6::identity();
            m[(0, 0)] = 1.0 / d[(0, 0)];
            m
        } else {
            d.try_inverse().unwrap_or_else(|| Matrix6::from_element(f64::NAN))
        };
        data.aba_d_inv[i] = d_inv;
        if j.parent == 0 {
            continue;
        }
        // I^a = I^A − U D⁻¹ Uᵀ and p^a = p^A + I^a c + U D⁻¹ u.
        let mut ia_art = ia;
        let mut pa_art = pa.to_vector6();
        let mut dinv_u = [0.0; 6];
        for k in 0..nvi {
            dinv_u[k] = (0..nvi).map(|l| d_inv[(k, l)] * data.aba_bias_torque[iv + l]).sum();
        }
        for k in 0..nvi {
            let uk = data.aba_u[iv + k].to_vector6();
            let mut w = Vector6::zeros();
            for l in 0..nvi {
                w += data.aba_u[iv + l].to_vector6() * d_inv[(l, k)];
            }
            ia_art -= w * uk.transpose();
            pa_art += data.aba_u[iv + k].to_vector6() * dinv_u[k];
        }
        pa_art += ia_art * data.velocity_product[i].to_vector6();
        let x = data.joint_in_parent[i];
        add_articulated_to_parent(&ia_art, &x, &mut data.articulated[j.parent]);
        let up = x.act_force(&Force::from_vector6(&pa_art));
        data.bias[j.parent] += up;
    }

    // Pass 3.
    data.acceleration[0] = Motion::new(-model.gravity(), nalgebra::Vector3::zeros());
    for i in 1..n {
        let j = &joints[i];
        let nvi = j.nv();
        let iv = j.idx_v;
        let s = data.subspace[i];
        let mut acc = data.joint_in_parent[i].inv_act_motion(&data.acceleration[j.parent])
            + data.velocity_product[i];
        let mut rhs = [0.0; 6];
        for k in 0..nvi {
            rhs[k] = data.aba_bias_torque[iv + k]
                - data.aba_u[iv + k].to_vector6().dot(&acc.to_vector6());
        }
        let d_inv = &data.aba_d_inv[i];
        for k in 0..nvi {
            data.ddq[iv + k] = (0..nvi).map(|l| d_inv[(k, l)] * rhs[l]).sum();
        }
        s.add_motion(&mut acc, &data.ddq.as_slice()[iv..iv + nvi]);
        data.acceleration[i] = acc;
    }
    &data.ddq
}
