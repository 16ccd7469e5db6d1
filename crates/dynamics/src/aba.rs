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
use crate::error::{Error, Inputs, Result, check_inputs, check_output, overflow_of};
use crate::inertia::add_articulated_to_parent;
use linkwork_geometry::check_len;

/// The joint accelerations `q̈ = M⁻¹ (τ − C q̇ − g)` (len nv) into `data.ddq`, for `q` (len nq),
/// `v` and `tau` (len nv, N·m or N). The model's [armature](Model::armature) is included.
///
/// # Errors
/// [`Error::Singular`] naming the joint where the articulated inertia along a joint's motion is
/// not positive definite: a joint whose subtree has no inertia for its motion (a massless leaf
/// link), or body inertias that are not physical (the description's warnings name both);
/// [`Error::NotFinite`] naming the first NaN or infinite input entry; and [`Error::Overflow`]
/// if an acceleration overflows from finite inputs. No NaN or infinity is returned as a result.
///
/// # Panics
/// If a vector has the wrong length (a caller bug).
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'a DVector<f64>> {
    aba_impl(model, data, q, v, tau, None)
}

/// [`aba`] with external forces `f_ext` (len njoints, entry 0 unused): the wrench on each body in
/// its joint frame (N, N·m; linear first).
///
/// # Errors
/// As [`aba`].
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
) -> Result<&'a DVector<f64>> {
    check_len("f_ext", f_ext.len(), model.njoints());
    crate::rnea::check_forces("f_ext", f_ext)?;
    aba_impl(model, data, q, v, tau, Some(f_ext))
}

/// The error of a joint whose articulated inertia `d` (along its motion) is not positive.
#[cold]
fn not_positive(model: &Model, joint: usize, d: f64, inputs: Inputs<'_>) -> Error {
    if !d.is_finite() {
        // Finite inputs whose inertias overflow (a prismatic coordinate of 1e160 m).
        let entry = format!("the articulated inertia along joint \"{}\"", model.joint(joint).name);
        return overflow_of(entry, d, inputs);
    }
    Error::Singular {
        what: format!(
            "the articulated inertia along joint \"{}\" (D = {d:e}; no inertia moves with the \
             joint, or a body inertia is not physical)",
            model.joint(joint).name
        ),
    }
}

fn aba_impl<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    f_ext: Option<&[Force]>,
) -> Result<&'a DVector<f64>> {
    check_len("q", q.len(), model.nq());
    check_len("v", v.len(), model.nv());
    check_len("tau", tau.len(), model.nv());
    let inputs = [("q", q), ("v", v), ("tau", tau)];
    check_inputs(&inputs)?;
    velocity_pass(model, data, q, v, f_ext);
    articulated_pass(model, data, tau, &inputs)?;
    acceleration_pass(model, data);
    check_output("q̈", data.ddq.as_slice(), 0, &inputs)?;
    Ok(&data.ddq)
}

/// Pass 1, base to leaves: placements, velocities, velocity-product accelerations and each
/// body's own inertia and bias force (less the external force).
fn velocity_pass(model: &Model, data: &mut Data, q: &[f64], v: &[f64], f_ext: Option<&[Force]>) {
    let joints = model.joints();
    let n = joints.len();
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
}

/// Pass 2, leaves to base: each body's articulated inertia and bias force handed to its parent;
/// fails where the articulated inertia along a joint's motion is not positive definite.
fn articulated_pass(model: &Model, data: &mut Data, tau: &[f64], inputs: Inputs<'_>) -> Result<()> {
    let joints = model.joints();
    let n = joints.len();
    let armature = model.armature();
    for i in (1..n).rev() {
        let j = &joints[i];
        let iv = j.idx_v;
        let s = data.subspace[i];
        if let Some(k) = s.unit_index() {
            // S = e_k: U is column k of I^A, D its k-th entry, u one component of p^A.
            let ia = &data.articulated[i];
            let u = ia.column(k).into_owned();
            let d = u[k] + armature[iv];
            if !(d > 0.0 && d.is_finite()) {
                return Err(not_positive(model, i, d, inputs));
            }
            let d_inv = 1.0 / d;
            let pa = data.bias[i].to_vector6();
            let ui = tau[iv] - pa[k];
            data.aba_u[iv] = Force::from_vector6(&u);
            data.aba_bias_torque[iv] = ui;
            data.aba_d_inv[i][(0, 0)] = d_inv;
            if j.parent == 0 {
                continue;
            }
            // I^a = I^A − U Uᵀ / D and p^a = p^A + I^a c + U u / D.
            let scaled = u * d_inv;
            let ia_art = ia - scaled * u.transpose();
            let pa_art = pa + ia_art * data.velocity_product[i].to_vector6() + scaled * ui;
            let x = data.joint_in_parent[i];
            add_articulated_to_parent(&ia_art, &x, &mut data.articulated[j.parent]);
            data.bias[j.parent] += x.act_force(&Force::from_vector6(&pa_art));
            continue;
        }
        let nvi = j.nv();
        let ia = data.articulated[i];
        let pa = data.bias[i];
        let mut d = Matrix6::<f64>::identity();
        for k in 0..nvi {
            let u = ia * s.column(k).to_vector6();
            data.aba_u[iv + k] = Force::from_vector6(&u);
            data.aba_bias_torque[iv + k] = tau[iv + k] - s.column_dot(k, &pa);
        }
        for k in 0..nvi {
            for l in 0..nvi {
                d[(l, k)] = s.column_dot(l, &data.aba_u[iv + k]);
            }
            d[(k, k)] += armature[iv + k];
        }
        // D must be positive definite (the identity pads the unused rows and columns).
        let Some(d_inv) = d.cholesky().map(|c| c.inverse()) else {
            let least = (0..nvi).map(|k| d[(k, k)]).fold(f64::INFINITY, f64::min);
            return Err(not_positive(model, i, least, inputs));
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
    Ok(())
}

/// Pass 3, base to leaves: the accelerations `q̈` into `data.ddq` and the body accelerations.
fn acceleration_pass(model: &Model, data: &mut Data) {
    let joints = model.joints();
    let n = joints.len();
    data.acceleration[0] = Motion::new(-model.gravity(), nalgebra::Vector3::zeros());
    for i in 1..n {
        let j = &joints[i];
        let nvi = j.nv();
        let iv = j.idx_v;
        let s = data.subspace[i];
        let mut acc = data.joint_in_parent[i].inv_act_motion(&data.acceleration[j.parent])
            + data.velocity_product[i];
        if s.unit_index().is_some() {
            let a6 = acc.to_vector6();
            let ddq = data.aba_d_inv[i][(0, 0)]
                * (data.aba_bias_torque[iv] - data.aba_u[iv].to_vector6().dot(&a6));
            data.ddq[iv] = ddq;
            s.add_motion(&mut acc, &[ddq]);
            data.acceleration[i] = acc;
            continue;
        }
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
}
