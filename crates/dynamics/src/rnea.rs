//! Inverse dynamics by the recursive Newton-Euler algorithm (lecture 8), and its special cases
//! `g(q)` and `C(q, v)·v + g(q)`.
//!
//! The forward pass carries velocities and accelerations from the base to the leaves, each in
//! its body's joint frame: `v_i = X_i⁻¹ v_λ + S_i q̇_i`, `a_i = X_i⁻¹ a_λ + S_i q̈_i + v_i × S_i q̇_i`
//! with `a_0 = −g` (gravity as a base acceleration), and gives each body the force it needs,
//! `f_i = I_i a_i + v_i ×* I_i v_i` (Newton's and Euler's equations in one spatial equation). The
//! backward pass sums the forces from the leaves to the base, `f_λ += X_i f_i`, and reads each
//! joint's share `τ_i = S_iᵀ f_i`.

use linkwork_description::Model;
use linkwork_geometry::check_len;
use linkwork_geometry::{Force, Motion};
use linkwork_kinematics::joint::transform;
use nalgebra::DVector;

use crate::data::Data;
use crate::error::{Error, Result, check_inputs, check_output};

/// `τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q)`: the joint torques (N·m) and forces (N) that give the
/// robot acceleration `a` at configuration `q` and velocity `v`, into `data.tau` (len nv).
///
/// `q`: len nq; `v`, `a`: len nv. Also leaves the joint placements, body velocities,
/// accelerations (with gravity) and joint forces in `data`. The model's
/// [armature](Model::armature) adds `armature_k · a_k`; URDF damping and friction do not enter
/// (see [`joint_friction`](crate::joint_friction)).
///
/// # Errors
/// [`Error::NotFinite`] naming the first NaN or infinite input entry (`v[3]`), and
/// [`Error::Overflow`] naming the torque and the largest input when finite inputs are too large
/// for `f64` (`v = 1e200`). No NaN or infinity is returned as a result.
///
/// # Panics
/// If a vector has the wrong length (a caller bug).
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DVector<f64>> {
    rnea_impl(model, data, q, v, a, None)
}

/// [`rnea`] with external forces: `f_ext[i]` (len njoints; entry 0 unused) is the wrench the
/// environment applies to body `i`, expressed in its joint frame (N, N·m; linear first), as in
/// Pinocchio. The result is `τ = M q̈ + C q̇ + g − Σ_i J_iᵀ f_ext,i`.
///
/// # Errors
/// As [`rnea`], and [`Error::NotFinite`] naming a non-finite wrench (`f_ext[2]`).
///
/// # Panics
/// If a vector has the wrong length.
pub fn rnea_with_external_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    f_ext: &[Force],
) -> Result<&'a DVector<f64>> {
    check_len("f_ext", f_ext.len(), model.njoints());
    check_forces("f_ext", f_ext)?;
    rnea_impl(model, data, q, v, a, Some(f_ext))
}

#[inline(always)]
fn rnea_impl<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    f_ext: Option<&[Force]>,
) -> Result<&'a DVector<f64>> {
    check_len("a", a.len(), model.nv());
    let inputs = [("q", q), ("v", v), ("a", a)];
    check_inputs(&inputs)?;
    forward_pass(model, data, q, Some(v), Some(a));
    if let Some(f_ext) = f_ext {
        for (f, e) in data.force.iter_mut().zip(f_ext).skip(1) {
            *f -= *e;
        }
    }
    backward_pass(model, data);
    for (t, (arm, ak)) in data.tau.iter_mut().zip(model.armature().iter().zip(a)) {
        *t += arm * ak;
    }
    check_output("τ", data.tau.as_slice(), 0, &inputs)?;
    Ok(&data.tau)
}

/// Every wrench of `forces` finite, else [`Error::NotFinite`] naming it (`f_ext[2]`).
#[inline(always)]
pub(crate) fn check_forces(what: &str, forces: &[Force]) -> Result<()> {
    let finite = |f: &Force| {
        linkwork_geometry::all_finite(f.linear.as_slice())
            & linkwork_geometry::all_finite(f.angular.as_slice())
    };
    if forces.iter().fold(true, |ok, f| ok & finite(f)) {
        return Ok(());
    }
    let i = forces.iter().position(|f| !finite(f)).unwrap_or(0);
    let value = forces[i].to_vector6().iter().copied().find(|x| !x.is_finite()).unwrap_or(f64::NAN);
    Err(Error::NotFinite { what: format!("{what}[{i}]"), value })
}

/// `C(q, v)·v + g(q)` (len nv) into `data.nle`: [`rnea`] with `q̈ = 0`.
///
/// # Errors
/// As [`rnea`].
///
/// # Panics
/// If a vector has the wrong length.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a DVector<f64>> {
    let inputs = [("q", q), ("v", v)];
    check_inputs(&inputs)?;
    nonlinear_effects_unchecked(model, data, q, v);
    check_output("C·v + g", data.nle.as_slice(), 0, &inputs)?;
    Ok(&data.nle)
}

/// [`nonlinear_effects`] without the finiteness checks, for callers that check their own
/// inputs and result.
pub(crate) fn nonlinear_effects_unchecked(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) {
    forward_pass(model, data, q, Some(v), None);
    backward_pass(model, data);
    data.nle.copy_from(&data.tau);
}

/// The generalised gravity `g(q)` (len nv, N·m or N) into `data.gravity_torque`: the torques
/// that hold the robot still at `q` (len nq), [`rnea`] with `v = a = 0`.
///
/// # Errors
/// As [`rnea`].
///
/// # Panics
/// If `q` has the wrong length.
pub fn gravity<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DVector<f64>> {
    let inputs = [("q", q)];
    check_inputs(&inputs)?;
    forward_pass(model, data, q, None, None);
    backward_pass(model, data);
    data.gravity_torque.copy_from(&data.tau);
    check_output("g", data.gravity_torque.as_slice(), 0, &inputs)?;
    Ok(&data.gravity_torque)
}

/// The forward pass: placements, velocities (if `v`), accelerations with gravity and body
/// forces.
#[inline(always)]
pub(crate) fn forward_pass(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
) {
    check_len("q", q.len(), model.nq());
    if let Some(v) = v {
        check_len("v", v.len(), model.nv());
    }
    data.velocity[0] = Motion::zero();
    data.acceleration[0] = Motion::new(-model.gravity(), nalgebra::Vector3::zeros());
    let joints = model.joints();
    for i in 1..joints.len() {
        let j = &joints[i];
        let x = transform(&j.kind, &j.placement, &q[j.idx_q..j.idx_q + j.nq()]);
        let s = &data.subspace[i];
        let r = j.idx_v..j.idx_v + j.nv();
        let mut acc = x.inv_act_motion(&data.acceleration[j.parent]);
        if let Some(a) = a {
            s.add_motion(&mut acc, &a[r.clone()]);
        }
        data.force[i] = match v {
            Some(v) => {
                let vj = &v[r];
                let mut vel = if j.parent == 0 {
                    Motion::zero()
                } else {
                    x.inv_act_motion(&data.velocity[j.parent])
                };
                s.add_motion(&mut vel, vj);
                acc += s.cross(&vel, vj);
                data.velocity[i] = vel;
                data.body[i].body_force(&acc, &vel)
            }
            None => {
                data.velocity[i] = Motion::zero();
                data.body[i].mul_motion(&acc)
            }
        };
        data.acceleration[i] = acc;
        data.joint_in_parent[i] = x;
    }
}

/// The backward pass: `τ_i = S_iᵀ f_i`, `f_λ += X_i f_i`.
#[inline(always)]
fn backward_pass(model: &Model, data: &mut Data) {
    let joints = model.joints();
    for i in (1..joints.len()).rev() {
        let j = &joints[i];
        let f = data.force[i];
        data.subspace[i]
            .transpose_force(&f, &mut data.tau.as_mut_slice()[j.idx_v..j.idx_v + j.nv()]);
        if j.parent != 0 {
            let fp = data.joint_in_parent[i].act_force(&f);
            data.force[j.parent] += fp;
        }
    }
}
