//! Centre of mass (position, velocity, acceleration, Jacobian) and the energies.
//!
//! As in Pinocchio, these sum the bodies moved by joints 1…n: the inertia attached to the
//! universe (a fixed base link) does not move and is left out; [`Data::subtree_mass`]`[0]` is
//! the moving mass.

use linkwork_description::Model;
use linkwork_geometry::Vector3;
use linkwork_kinematics::joint::transform;
use nalgebra::Matrix3xX;

use crate::data::Data;
use crate::error::{Result, check_inputs, check_output};
use crate::rnea::forward_pass;
use linkwork_geometry::check_len;

/// `joint_in_parent` and `joint_in_world` for `q`.
pub(crate) fn placements(model: &Model, data: &mut Data, q: &[f64]) {
    check_len("q", q.len(), model.nq());
    for (i, j) in model.joints().iter().enumerate().skip(1) {
        let x = transform(&j.kind, &j.placement, &q[j.idx_q..j.idx_q + j.nq()]);
        data.joint_in_world[i] =
            if j.parent == 0 { x } else { &data.joint_in_world[j.parent] * &x };
        data.joint_in_parent[i] = x;
    }
}

/// World placements from the local ones already in `data`.
pub(crate) fn world_from_local(model: &Model, data: &mut Data) {
    for (i, j) in model.joints().iter().enumerate().skip(1) {
        data.joint_in_world[i] = if j.parent == 0 {
            data.joint_in_parent[i]
        } else {
            &data.joint_in_world[j.parent] * &data.joint_in_parent[i]
        };
    }
}

/// Subtree masses and first moments (world), leaves to root; returns the moving mass.
fn subtrees(model: &Model, data: &mut Data) -> f64 {
    let joints = model.joints();
    for i in 1..joints.len() {
        let b = &data.body[i];
        let x = &data.joint_in_world[i];
        data.subtree_mass[i] = b.mass;
        data.subtree_moment[i] = x.rotation * b.h + x.translation * b.mass;
    }
    data.subtree_mass[0] = 0.0;
    data.subtree_moment[0] = Vector3::zeros();
    for i in (1..joints.len()).rev() {
        let p = joints[i].parent;
        data.subtree_mass[p] += data.subtree_mass[i];
        let m = data.subtree_moment[i];
        data.subtree_moment[p] += m;
    }
    data.subtree_mass[0]
}

fn divide(moment: Vector3<f64>, mass: f64) -> Vector3<f64> {
    if mass > 0.0 { moment / mass } else { Vector3::zeros() }
}

/// The robot's centre of mass in the world (m) for `q` (len nq), into `data.com`; also the
/// world placements and the subtree masses. A robot without moving mass gives the origin.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite input entry,
/// and [`Error::Overflow`](crate::Error::Overflow) naming the result entry that overflowed from
/// finite inputs. No NaN or infinity is returned as a result.
///
/// # Panics
/// If `q` has the wrong length (a caller bug).
pub fn center_of_mass<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a Vector3<f64>> {
    let inputs = [("q", q)];
    check_inputs(&inputs)?;
    placements(model, data, q);
    let mass = subtrees(model, data);
    data.com = divide(data.subtree_moment[0], mass);
    check_output("c", data.com.as_slice(), 0, &inputs)?;
    Ok(&data.com)
}

/// The centre of mass and its velocity `ċ` (m/s, world) for `q` (len nq) and `v` (len nv), into
/// `data.com` and `data.com_velocity`.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite input entry,
/// and [`Error::Overflow`](crate::Error::Overflow) naming the result entry that overflowed from
/// finite inputs. No NaN or infinity is returned as a result.
///
/// # Panics
/// If a vector has the wrong length.
pub fn center_of_mass_velocity<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a Vector3<f64>> {
    let inputs = [("q", q), ("v", v)];
    check_inputs(&inputs)?;
    forward_pass(model, data, q, Some(v), None);
    world_from_local(model, data);
    let mass = subtrees(model, data);
    data.com = divide(data.subtree_moment[0], mass);
    let mut momentum = Vector3::zeros();
    for i in 1..model.njoints() {
        let (b, vel) = (&data.body[i], &data.velocity[i]);
        momentum +=
            data.joint_in_world[i].rotation * (vel.linear * b.mass + vel.angular.cross(&b.h));
    }
    data.com_velocity = divide(momentum, mass);
    check_output("c", data.com.as_slice(), 0, &inputs)?;
    check_output("ċ", data.com_velocity.as_slice(), 0, &inputs)?;
    Ok(&data.com_velocity)
}

/// The centre of mass, its velocity and its acceleration `c̈` (m/s², world, without gravity)
/// for `q` (len nq), `v` and `a` (len nv), into `data.com`, `data.com_velocity` and
/// `data.com_acceleration`.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite input entry,
/// and [`Error::Overflow`](crate::Error::Overflow) naming the result entry that overflowed from
/// finite inputs. No NaN or infinity is returned as a result.
///
/// # Panics
/// If a vector has the wrong length.
pub fn center_of_mass_acceleration<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a Vector3<f64>> {
    check_len("a", a.len(), model.nv());
    let inputs = [("q", q), ("v", v), ("a", a)];
    check_inputs(&inputs)?;
    forward_pass(model, data, q, Some(v), Some(a));
    world_from_local(model, data);
    let mass = subtrees(model, data);
    data.com = divide(data.subtree_moment[0], mass);
    let (mut momentum, mut rate) = (Vector3::zeros(), Vector3::zeros());
    for i in 1..model.njoints() {
        let (b, vel, acc) = (&data.body[i], &data.velocity[i], &data.acceleration[i]);
        let r = &data.joint_in_world[i].rotation;
        // Σ m (v + ω × c) and Σ m (a + α × c + ω × (v + ω × c)), body axes.
        let p = vel.linear * b.mass + vel.angular.cross(&b.h);
        momentum += r * p;
        rate += r * (acc.linear * b.mass + acc.angular.cross(&b.h) + vel.angular.cross(&p));
    }
    data.com_velocity = divide(momentum, mass);
    // The accelerations carry the base acceleration −g, which moves every point by −g.
    data.com_acceleration =
        if mass > 0.0 { rate / mass + model.gravity() } else { Vector3::zeros() };
    check_output("c", data.com.as_slice(), 0, &inputs)?;
    check_output("ċ", data.com_velocity.as_slice(), 0, &inputs)?;
    check_output("c̈", data.com_acceleration.as_slice(), 0, &inputs)?;
    Ok(&data.com_acceleration)
}

/// The centre-of-mass Jacobian `J_com` (3 × nv, world axes, `ċ = J_com · v`) for `q` (len nq),
/// into `data.com_jacobian`; also `data.com`. Column k is the velocity that a unit `v_k` gives
/// the centre of mass of the subtree it moves, weighted by that subtree's share of the mass.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite input entry,
/// and [`Error::Overflow`](crate::Error::Overflow) naming the result entry that overflowed from
/// finite inputs. No NaN or infinity is returned as a result.
///
/// # Panics
/// If `q` has the wrong length.
pub fn center_of_mass_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a Matrix3xX<f64>> {
    let inputs = [("q", q)];
    check_inputs(&inputs)?;
    placements(model, data, q);
    let mass = subtrees(model, data);
    data.com = divide(data.subtree_moment[0], mass);
    let scale = if mass > 0.0 { 1.0 / mass } else { 0.0 };
    for (i, j) in model.joints().iter().enumerate().skip(1) {
        let x = &data.joint_in_world[i];
        let (m_sub, h_sub) = (data.subtree_mass[i], data.subtree_moment[i]);
        for k in 0..j.nv() {
            // World spatial velocity at the origin, then its velocity at the subtree's centre:
            // (m v_O + ω × m c) / M.
            let w = x.act_motion(&data.subspace[i].column(k));
            let col = (w.linear * m_sub + w.angular.cross(&h_sub)) * scale;
            data.com_jacobian.set_column(j.idx_v + k, &col);
        }
    }
    check_output("c", data.com.as_slice(), 0, &inputs)?;
    check_output("J_com", data.com_jacobian.as_slice(), 3, &inputs)?;
    Ok(&data.com_jacobian)
}

/// Kinetic energy `T = ½ Σ v_iᵀ I_i v_i + ½ Σ armature_k v_k²` (J) for `q` (len nq) and `v`
/// (len nv), into `data.kinetic_energy`: equal to `½ vᵀ M(q) v`.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite input entry,
/// and [`Error::Overflow`](crate::Error::Overflow) naming the result entry that overflowed from
/// finite inputs. No NaN or infinity is returned as a result.
///
/// # Panics
/// If a vector has the wrong length.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<f64> {
    let inputs = [("q", q), ("v", v)];
    check_inputs(&inputs)?;
    forward_pass(model, data, q, Some(v), None);
    let mut t = 0.0;
    for i in 1..model.njoints() {
        let vel = &data.velocity[i];
        t += vel.dot(&data.body[i].mul_motion(vel));
    }
    for (arm, vk) in model.armature().iter().zip(v) {
        t += arm * vk * vk;
    }
    data.kinetic_energy = 0.5 * t;
    check_output("T", &[data.kinetic_energy], 0, &inputs)?;
    Ok(data.kinetic_energy)
}

/// Potential energy `U = −Σ m_i g · c_i` (J) of the moving bodies in the model's gravity field
/// for `q` (len nq), into `data.potential_energy`; also `data.com`. Zero at the world origin
/// height, so `∂U/∂q = g(q)` (see [`gravity`](crate::gravity)).
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite input entry,
/// and [`Error::Overflow`](crate::Error::Overflow) naming the result entry that overflowed from
/// finite inputs. No NaN or infinity is returned as a result.
///
/// # Panics
/// If `q` has the wrong length.
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> Result<f64> {
    center_of_mass(model, data, q)?;
    data.potential_energy = -model.gravity().dot(&data.subtree_moment[0]);
    check_output("U", &[data.potential_energy], 0, &[("q", q)])?;
    Ok(data.potential_energy)
}
