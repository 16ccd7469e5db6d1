//! The joint-space mass matrix `M(q)` by the composite-rigid-body algorithm.
//!
//! Leaves first, each body's composite inertia `I^c_i` (the body and everything it carries,
//! in its joint frame) is the force needed per unit joint acceleration when the subtree moves as
//! one rigid body: `F = I^c_i S_i` gives the diagonal block `M_ii = S_iᵀ F`, and carried up the
//! chain of ancestors `j` (`F ← X_j F`) the off-diagonal blocks `M_ji = S_jᵀ F`. Then
//! `I^c_λ += X_i I^c_i X_i⁻¹`. With axis-aligned joints `I^c S` is a column of the inertia and
//! `S_jᵀ F` one entry of `F`, so the cost is one force transform per (ancestor, joint) pair.

use linkwork_description::Model;
use linkwork_geometry::Force;
use linkwork_kinematics::joint::transform;
use nalgebra::DMatrix;

use crate::data::Data;
use crate::rnea::check_len;

/// `M(q)` (nv × nv, kg·m² / kg, symmetric with both triangles filled) into
/// `data.mass_matrix`, for `q` (len nq). The model's [armature](Model::armature) is added to
/// the diagonal. Also leaves `data.joint_in_parent`.
///
/// # Panics
/// If `q` has the wrong length (a caller bug).
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a DMatrix<f64> {
    check_len("q", q.len(), model.nq());
    let joints = model.joints();
    for i in 1..joints.len() {
        let j = &joints[i];
        data.joint_in_parent[i] = transform(&j.kind, &j.placement, &q[j.idx_q..j.idx_q + j.nq()]);
        data.composite[i] = data.body[i];
    }
    let m = &mut data.mass_matrix;
    m.fill(0.0);
    let mut cols = [Force::zero(); 6];
    for i in (1..joints.len()).rev() {
        let j = &joints[i];
        let nvi = j.nv();
        let s = &data.subspace[i];
        let ic = &data.composite[i];
        for (k, c) in cols.iter_mut().enumerate().take(nvi) {
            *c = match s.unit_index() {
                Some(u) => ic.column(u),
                None => ic.mul_motion(&s.column(k)),
            };
        }
        for k in 0..nvi {
            for l in 0..=k {
                let value = s.column_dot(l, &cols[k]);
                m[(j.idx_v + l, j.idx_v + k)] = value;
                m[(j.idx_v + k, j.idx_v + l)] = value;
            }
        }
        let mut a = i;
        while joints[a].parent != 0 {
            let x = &data.joint_in_parent[a];
            for c in cols.iter_mut().take(nvi) {
                *c = x.act_force(c);
            }
            a = joints[a].parent;
            let ja = &joints[a];
            let sa = &data.subspace[a];
            for k in 0..nvi {
                for l in 0..ja.nv() {
                    let value = sa.column_dot(l, &cols[k]);
                    m[(ja.idx_v + l, j.idx_v + k)] = value;
                    m[(j.idx_v + k, ja.idx_v + l)] = value;
                }
            }
        }
        if j.parent != 0 {
            let up = data.composite[i].expressed_in_parent(&data.joint_in_parent[i]);
            data.composite[j.parent].add_assign(&up);
        }
    }
    for (k, arm) in model.armature().iter().enumerate() {
        m[(k, k)] += arm;
    }
    &data.mass_matrix
}
