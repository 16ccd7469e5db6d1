//! The joint-space mass matrix `M(q)` by the composite-rigid-body algorithm.
//!
//! Leaves first, each body's composite inertia `I^c_i` (the body and everything it carries,
//! in its joint frame) is the force needed per unit joint acceleration when the subtree moves as
//! one rigid body: `F_i = I^c_i S_i`. One 6 × nv buffer holds these force columns; since a
//! subtree's velocity indices are contiguous (depth-first numbering), when joint `i` is reached
//! the columns of its whole subtree are already expressed in its frame, its rows of `M` are
//! `S_iᵀ F[:, subtree]`, and one batched transform `F[:, subtree] ← X_i F[:, subtree]` hands
//! them to the parent — the same count of transforms as carrying each column up alone, but with
//! `X_i` loaded once per joint. Then `I^c_λ += X_i I^c_i X_i⁻¹`. With axis-aligned joints
//! `I^c S` is a column of the inertia and `S_iᵀ F` one row of `F`.

use linkwork_description::Model;
use linkwork_geometry::Pose;
use linkwork_kinematics::joint::transform;
use nalgebra::DMatrix;

use crate::data::Data;
use crate::joint::Shape;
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
    let nv = model.nv();
    let f = data.crba_forces.as_mut_slice();
    for i in (1..joints.len()).rev() {
        let j = &joints[i];
        let (iv, nvi) = (j.idx_v, j.nv());
        let end = data.subtree_v_end[i];
        let s = &data.subspace[i];
        let ic = &data.composite[i];
        for k in 0..nvi {
            let c = match s.unit_index() {
                Some(u) => ic.column(u),
                None => ic.mul_motion(&s.column(k)),
            };
            f[6 * (iv + k)..6 * (iv + k) + 6].copy_from_slice(c.to_vector6().as_slice());
        }
        // Rows iv..iv+nvi of M over the subtree's columns, and the same numbers as columns
        // iv..iv+nvi (contiguous in the column-major storage): both triangles at once.
        let m = data.mass_matrix.as_mut_slice();
        for col in iv..end {
            let fc = &f[6 * col..6 * col + 6];
            match (s.unit_index(), s.shape) {
                (Some(u), _) => {
                    m[col * nv + iv] = fc[u];
                    m[iv * nv + col] = fc[u];
                }
                _ => {
                    for l in 0..nvi {
                        let value = match s.shape {
                            // S = 𝟙: the rows are the force columns themselves.
                            Shape::Free => fc[l],
                            _ => {
                                let sc = s.column(l).to_vector6();
                                (0..6).map(|r| sc[r] * fc[r]).sum()
                            }
                        };
                        m[col * nv + iv + l] = value;
                        m[(iv + l) * nv + col] = value;
                    }
                }
            }
        }
        // Indices after the subtree belong to other branches: zero in these rows and columns.
        for l in 0..nvi {
            m[(iv + l) * nv + end..(iv + l + 1) * nv].fill(0.0);
            for col in end..nv {
                m[col * nv + iv + l] = 0.0;
            }
        }
        if j.parent != 0 {
            act_force_columns(&data.joint_in_parent[i], &mut f[6 * iv..6 * end]);
            let child = data.composite[i];
            child.add_expressed_in_parent(&data.joint_in_parent[i], &mut data.composite[j.parent]);
        }
    }
    let m = &mut data.mass_matrix;
    for (k, arm) in model.armature().iter().enumerate() {
        m[(k, k)] += arm;
    }
    &data.mass_matrix
}

/// `f ← X f` for each force column (6 values, linear first) of `columns`, with `x = X_parent_i`:
/// `f' = R f`, `τ' = R τ + p × f'`.
#[inline(always)]
fn act_force_columns(x: &Pose, columns: &mut [f64]) {
    let r = x.rotation.matrix();
    let p = &x.translation;
    for c in columns.chunks_exact_mut(6) {
        let rot = |a: f64, b: f64, d: f64, i: usize| r[(i, 0)] * a + r[(i, 1)] * b + r[(i, 2)] * d;
        let (f0, f1, f2) =
            (rot(c[0], c[1], c[2], 0), rot(c[0], c[1], c[2], 1), rot(c[0], c[1], c[2], 2));
        let (n0, n1, n2) =
            (rot(c[3], c[4], c[5], 0), rot(c[3], c[4], c[5], 1), rot(c[3], c[4], c[5], 2));
        c[0] = f0;
        c[1] = f1;
        c[2] = f2;
        c[3] = n0 + p.y * f2 - p.z * f1;
        c[4] = n1 + p.z * f0 - p.x * f2;
        c[5] = n2 + p.x * f1 - p.y * f0;
    }
}
