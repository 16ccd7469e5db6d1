//! The Coriolis matrix `C(q, v)` and the centroidal momentum (matrix), from world-frame body
//! quantities.
//!
//! With world-frame body Jacobians `J_i`, inertias `I_i` and velocities `v_i`, the mass matrix is
//! `M = Σ J_iᵀ I_i J_i`, and `C = Σ J_iᵀ (I_i J̇_i + B_i J_i)` with the body Coriolis matrix
//! `B(v, I) = ½ [(v×*) I − I (v×) + (I v)×̄]` (`(f)×̄ m = m ×* f`) gives `C v` = the Coriolis and
//! centrifugal torques and `C + Cᵀ = Ṁ` (so `Ṁ − 2C` is skew-symmetric): the symmetric part of
//! `B` is `½ İ_i`, its skew part keeps `C v` right. Summed over subtrees, entry `(j, k)` for `j` an
//! ancestor of `k` (or the same joint) is `S_jᵀ (I^c_k Ṡ_k + B^c_k S_k)` and the mirrored entry
//! `(I^c_k S_k)·Ṡ_j + (B^cᵀ_k S_k)·S_j`, with `S`, `Ṡ = v × S` the world columns: O(n²) after
//! O(n) 6 × 6 sums.

use linkwork_description::Model;
use linkwork_geometry::so3::hat;
use linkwork_geometry::{Force, Motion, Vector3};
use nalgebra::{DMatrix, Matrix6, Matrix6xX, Vector6};

use crate::com::world_from_local;
use crate::data::Data;
use crate::error::{Result, SAFE_MAGNITUDE, check_inputs, check_output, within};
use crate::inertia::BodyInertia;
use crate::rnea::forward_pass;
use linkwork_geometry::check_len;

/// `B(v, I) = ½ [(v×*) I − I (v×) + (I v)×̄]` for a world-frame inertia and velocity.
fn body_coriolis(inertia: &BodyInertia, v: &Motion) -> Matrix6<f64> {
    let i = inertia.matrix();
    let crm = v.cross_matrix();
    let f = inertia.mul_motion(v);
    // (f)×̄ = [[0  −[f_l]×]; [−[f_l]×  −[f_a]×]].
    let (fl, fa) = (hat(&f.linear), hat(&f.angular));
    let mut bar = Matrix6::zeros();
    bar.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-fl));
    bar.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-fl));
    bar.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-fa));
    (-(crm.transpose() * i) - i * crm + bar) * 0.5
}

/// World placements, world inertias (in `data.composite`, not yet summed), world velocities
/// (in `data.world_velocity`) and world columns `S`, `Ṡ = v × S` of every velocity index.
fn world_quantities(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) {
    data.kinematics_pass = None;
    forward_pass(model, data, q, Some(v), None);
    world_from_local(model, data);
    for (i, j) in model.joints().iter().enumerate().skip(1) {
        let x = data.joint_in_world[i];
        let vw = x.act_motion(&data.velocity[i]);
        data.composite[i] = data.body[i].expressed_in_parent(&x);
        data.world_velocity[i] = vw;
        for k in 0..j.nv() {
            let s = x.act_motion(&data.subspace[i].column(k));
            data.world_columns[j.idx_v + k] = s;
            data.world_columns_dot[j.idx_v + k] = vw.cross(&s);
        }
    }
}

/// The Coriolis matrix `C(q, v)` (nv × nv) into `data.coriolis`, for `q` (len nq) and `v`
/// (len nv): `C·v = nle − g` and `Ṁ − 2C` is skew-symmetric (the factorisation Pinocchio's
/// `computeCoriolisMatrix` returns).
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite input entry,
/// and [`Error::Overflow`](crate::Error::Overflow) naming the result entry that overflowed from
/// finite inputs. No NaN or infinity is returned as a result.
///
/// # Panics
/// If a vector has the wrong length (a caller bug).
pub fn coriolis_matrix<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a DMatrix<f64>> {
    check_len("v", v.len(), model.nv());
    // Small inputs on a small model cannot overflow C (see `SAFE_MAGNITUDE`).
    let checked = !(data.small_model && within(q, SAFE_MAGNITUDE) && within(v, SAFE_MAGNITUDE));
    let inputs = [("q", q), ("v", v)];
    if checked {
        check_inputs(&inputs)?;
    }
    world_quantities(model, data, q, v);
    let joints = model.joints();
    let n = joints.len();
    for i in 1..n {
        data.articulated[i] = body_coriolis(&data.composite[i], &data.world_velocity[i]);
    }
    for i in (1..n).rev() {
        let p = joints[i].parent;
        if p != 0 {
            let (c, b) = (data.composite[i], data.articulated[i]);
            data.composite[p].add_assign(&c);
            data.articulated[p] += b;
        }
    }
    let c = &mut data.coriolis;
    c.fill(0.0);
    for i in 1..n {
        let j = &joints[i];
        let (ic, bc) = (&data.composite[i], &data.articulated[i]);
        for col in j.idx_v..j.idx_v + j.nv() {
            let s = data.world_columns[col];
            let sd = data.world_columns_dot[col];
            let s6 = s.to_vector6();
            let f1 = ic.mul_motion(&sd).to_vector6() + bc * s6;
            let f2 = ic.mul_motion(&s).to_vector6();
            let f3 = bc.transpose() * s6;
            // The joint's own coordinates: the formula holds both ways.
            for row in j.idx_v..j.idx_v + j.nv() {
                c[(row, col)] = data.world_columns[row].to_vector6().dot(&f1);
            }
            // Strict ancestors.
            let mut a = j.parent;
            while a != 0 {
                let ja = &joints[a];
                for row in ja.idx_v..ja.idx_v + ja.nv() {
                    let (sa, sda) = (
                        data.world_columns[row].to_vector6(),
                        data.world_columns_dot[row].to_vector6(),
                    );
                    c[(row, col)] = sa.dot(&f1);
                    c[(col, row)] = f2.dot(&sda) + f3.dot(&sa);
                }
                a = ja.parent;
            }
        }
    }
    if checked {
        check_output("C", data.coriolis.as_slice(), model.nv(), &inputs)?;
    }
    Ok(&data.coriolis)
}

/// The centroidal momentum matrix `A_G(q)` (6 × nv, linear rows first) into
/// `data.centroidal_matrix`: `h_G = A_G v` is the robot's momentum about its centre of mass in
/// world axes (`[m ċ; L_G]`, kg·m/s and kg·m²/s). Also leaves `data.com`. `q`: len nq.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite input entry,
/// and [`Error::Overflow`](crate::Error::Overflow) naming the result entry that overflowed from
/// finite inputs. No NaN or infinity is returned as a result.
///
/// # Panics
/// If `q` has the wrong length.
pub fn centroidal_momentum_matrix<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a Matrix6xX<f64>> {
    let inputs = [("q", q)];
    check_inputs(&inputs)?;
    crate::com::placements(model, data, q);
    let joints = model.joints();
    let n = joints.len();
    for i in 1..n {
        let x = data.joint_in_world[i];
        data.composite[i] = data.body[i].expressed_in_parent(&x);
    }
    data.composite[0] = BodyInertia::zero();
    for i in (1..n).rev() {
        let c = data.composite[i];
        data.composite[joints[i].parent].add_assign(&c);
    }
    let total = data.composite[0];
    data.com = if total.mass > 0.0 { total.h / total.mass } else { Vector3::zeros() };
    let com = data.com;
    for (i, j) in joints.iter().enumerate().skip(1) {
        let x = data.joint_in_world[i];
        for k in 0..j.nv() {
            let s = x.act_motion(&data.subspace[i].column(k));
            let h = data.composite[i].mul_motion(&s);
            let col = shift_to(&h, &com);
            data.centroidal_matrix.set_column(j.idx_v + k, &col);
        }
    }
    check_output("c", data.com.as_slice(), 0, &inputs)?;
    check_output("A_G", data.centroidal_matrix.as_slice(), 6, &inputs)?;
    Ok(&data.centroidal_matrix)
}

/// The centroidal momentum `h_G = [m ċ; L_G]` (world axes, about the centre of mass) into
/// `data.centroidal_momentum`, for `q` (len nq) and `v` (len nv); also `data.com`.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite input entry,
/// and [`Error::Overflow`](crate::Error::Overflow) naming the result entry that overflowed from
/// finite inputs. No NaN or infinity is returned as a result.
///
/// # Panics
/// If a vector has the wrong length.
pub fn centroidal_momentum<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a Force> {
    check_len("v", v.len(), model.nv());
    let inputs = [("q", q), ("v", v)];
    check_inputs(&inputs)?;
    forward_pass(model, data, q, Some(v), None);
    world_from_local(model, data);
    let (mut h, mut mass, mut moment) = (Force::zero(), 0.0, Vector3::zeros());
    for i in 1..model.njoints() {
        let x = &data.joint_in_world[i];
        h += x.act_force(&data.body[i].mul_motion(&data.velocity[i]));
        mass += data.body[i].mass;
        moment += x.rotation * data.body[i].h + x.translation * data.body[i].mass;
    }
    data.com = if mass > 0.0 { moment / mass } else { Vector3::zeros() };
    data.centroidal_momentum = Force::from_vector6(&shift_to(&h, &data.com));
    check_output("c", data.com.as_slice(), 0, &inputs)?;
    check_output("h_G", data.centroidal_momentum.to_vector6().as_slice(), 0, &inputs)?;
    Ok(&data.centroidal_momentum)
}

/// A momentum about the world origin moved to the point `c` (world axes), as a 6-vector.
fn shift_to(h: &Force, c: &Vector3<f64>) -> Vector6<f64> {
    let angular = h.angular - c.cross(&h.linear);
    Vector6::new(h.linear.x, h.linear.y, h.linear.z, angular.x, angular.y, angular.z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    #[test]
    fn body_coriolis_gives_the_gyroscopic_force_and_half_the_inertia_rate() {
        let mut rng = Rng::seed_from_u64(11);
        for _ in 0..50 {
            let inertia = BodyInertia::from_inertia(&rng.inertia());
            let v = rng.motion(2.0);
            let b = body_coriolis(&inertia, &v);
            let want = v.cross_force(&inertia.mul_motion(&v)).to_vector6();
            assert!((b * v.to_vector6() - want).abs().max() < 1e-12);
            // B + Bᵀ = İ = (v×*) I − I (v×) for a body moving with v.
            let i = inertia.matrix();
            let crm = v.cross_matrix();
            let rate = -(crm.transpose() * i) - i * crm;
            assert!((b + b.transpose() - rate).abs().max() < 1e-12);
        }
    }
}
