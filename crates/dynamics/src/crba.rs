//! The joint-space mass matrix `M(q)` by the composite-rigid-body algorithm.
//!
//! Leaves first, each body's composite inertia `I^c_i` (the body and everything it carries) is
//! the force needed per unit joint acceleration when the subtree moves as one rigid body:
//! `F_i = I^c_i S_i`. One 6 × nv buffer holds these force columns; since a subtree's velocity
//! indices are contiguous (depth-first numbering), when joint `i` is reached the columns of its
//! whole subtree are already expressed in its frame, its rows of `M` are `S_iᵀ F[:, subtree]`,
//! and one batched transform `F[:, subtree] ← X_i F[:, subtree]` hands them to the parent. Then
//! `I^c_λ += X_i I^c_i X_i⁻¹`. The buffer is stored by component (six rows of nv), so the
//! batched transform runs along rows, two columns per SIMD operation.
//!
//! **Body frames of its own** (`reframe.rs`). `M` does not depend on the frames the bodies are
//! described in, so CRBA re-frames the model once ([`Data::new`]): a joint whose placement rotation is a
//! signed permutation of the axes (the ±90° turns of DH-style URDFs such as the Panda's) gets
//! its body frame turned by that permutation, which moves the turn into the body's inertia and
//! leaves the joint transform a plane rotation about a coordinate axis; so does a placement
//! rotation about the joint's own axis (UR arms), kept as an angle offset. The recursion then
//! turns two of three coordinates per joint (`add_rotated_about`, `act_force_rows_about`)
//! instead of multiplying by a 3 × 3 rotation, and builds no rotation matrix at all. Joints that
//! fit neither (other placements, general axes, planar and free-flyer joints) keep the general
//! path. Placement entries within 1e-15 of 0 or ±1 count as exact (`cos(π/2)` is 6e-17 in
//! floating point), so the result differs from the unframed recursion by rounding only.

use linkwork_description::Model;
use linkwork_geometry::trig::{sin_cos, sin_cos_pair};
use linkwork_geometry::{Pose, Vector3};
use linkwork_kinematics::joint::transform;
use nalgebra::DMatrix;

use crate::data::Data;
use crate::error::{Result, SAFE_MAGNITUDE, check_inputs, check_output, within};
use crate::inertia::BodyInertia;
use crate::joint::{Shape, Subspace};
use crate::reframe::{FramedJoint, FramedTransform, GENERAL};
use linkwork_geometry::check_len;

/// `M(q)` (nv × nv, kg·m² / kg, symmetric with both triangles filled) into the buffer read by
/// [`Data::mass_matrix`], for `q` (len nq). The model's [armature](Model::armature) is added to
/// the diagonal.
///
/// Only the entries of the tree's sparsity pattern are written (rows `i` and columns `j` with
/// one joint an ancestor of the other); the others are the zeros of [`Data::new`].
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite entry of `q`,
/// and [`Error::Overflow`](crate::Error::Overflow) naming the entry of `M` that overflowed (a
/// prismatic coordinate beyond f64's range). No NaN or infinity is returned as a result.
///
/// # Panics
/// If `q` has the wrong length (a caller bug).
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DMatrix<f64>> {
    // Small inputs on a small model cannot overflow M (see `SAFE_MAGNITUDE`): one pass over q
    // instead of one over the nv² entries of M.
    let checked = !(data.small_model && within(q, SAFE_MAGNITUDE));
    let inputs = [("q", q)];
    if checked {
        check_inputs(&inputs)?;
    }
    crba_unchecked(model, data, q);
    if checked {
        check_output("M", data.mass_matrix.as_slice(), model.nv(), &inputs)?;
    }
    Ok(&data.mass_matrix)
}

/// [`crba`] without the finiteness checks, for callers that check their own inputs and result.
pub(crate) fn crba_unchecked(model: &Model, data: &mut Data, q: &[f64]) {
    check_len("q", q.len(), model.nq());
    let joints = model.joints();
    let framed = &data.crba;
    let n = joints.len();
    let mut i = 1;
    while i < n {
        // Two revolute joints in a row share one two-lane `sin_cos`.
        if i + 1 < n && framed.joints[i].angle && framed.joints[i + 1].angle {
            let (a, b) = (&framed.joints[i], &framed.joints[i + 1]);
            let [sa, sb] = sin_cos_pair([q[a.idx_q], q[b.idx_q]]);
            data.crba_transform[i] = a.turned(sa);
            data.crba_transform[i + 1] = b.turned(sb);
            data.composite[i] = framed.bodies[i];
            data.composite[i + 1] = framed.bodies[i + 1];
            i += 2;
            continue;
        }
        let fj = &framed.joints[i];
        let qi = &q[fj.idx_q..fj.idx_q + fj.nq];
        let x = &mut data.crba_transform[i];
        if fj.parent == 0 {
            // A root's composite is not carried anywhere: no transform needed.
        } else if fj.axis == GENERAL {
            data.crba_pose[i] = transform(&joints[i].kind, &framed.placements[i], qi);
        } else if fj.prismatic {
            let mut shift = Vector3::zeros();
            shift[fj.axis as usize] = fj.sign * qi[0];
            *x = FramedTransform { cs: fj.offset, translation: fj.translation + shift };
        } else if fj.angle {
            *x = fj.turned(sin_cos(qi[0]));
        } else {
            // A continuous joint's q = (cos θ, sin θ).
            let n = (qi[0] * qi[0] + qi[1] * qi[1]).sqrt();
            *x = fj.turned((qi[1] / n, qi[0] / n));
        }
        data.composite[i] = framed.bodies[i];
        i += 1;
    }
    let nv = model.nv();
    let f = data.crba_forces.as_mut_slice();
    let m = data.mass_matrix.as_mut_slice();
    for i in (1..joints.len()).rev() {
        let fj = &framed.joints[i];
        // The parent comes before the child in the joint order.
        let (before, from_child) = data.composite.split_at_mut(i);
        let child = &from_child[0];
        let parent = if fj.parent != 0 { Some(&mut before[fj.parent]) } else { None };
        let x = &data.crba_transform[i];
        match (fj.axis, fj.prismatic) {
            (0, false) => plane_joint::<0, 3>(fj, x, child, parent, f, m, nv),
            (1, false) => plane_joint::<1, 4>(fj, x, child, parent, f, m, nv),
            (2, false) => plane_joint::<2, 5>(fj, x, child, parent, f, m, nv),
            (0, true) => plane_joint::<0, 0>(fj, x, child, parent, f, m, nv),
            (1, true) => plane_joint::<1, 1>(fj, x, child, parent, f, m, nv),
            (2, true) => plane_joint::<2, 2>(fj, x, child, parent, f, m, nv),
            _ => {
                let s = &data.subspace[i];
                general_joint(fj, s, &data.crba_pose[i], child, parent, f, m, nv);
            }
        }
    }
    for (k, arm) in model.armature().iter().enumerate() {
        m[k * nv + k] += arm;
    }
}

/// One joint of the backward pass on the plane-rotation path: rotation about (or translation
/// along) axis `K` of its CRBA frame, `S = sign · e_U`. Writes the joint's force column, its row
/// and column of `M`, and, below a root, carries its subtree's force columns and its composite
/// inertia to the parent.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn plane_joint<const K: usize, const U: usize>(
    fj: &FramedJoint,
    x: &FramedTransform,
    child: &BodyInertia,
    parent: Option<&mut BodyInertia>,
    f: &mut [f64],
    m: &mut [f64],
    nv: usize,
) {
    let (iv, end) = (fj.idx_v, fj.end);
    let c = child.column(U).to_vector6();
    for r in 0..6 {
        f[r * nv + iv] = fj.sign * c[r];
    }
    copy_row(m, nv, iv, iv, fj.sign, &f[U * nv + iv..U * nv + end]);
    if let Some(parent) = parent {
        act_force_rows_about::<K>(x.cs, &x.translation, f, nv, iv, end);
        child.add_rotated_about::<K>(x.cs, &x.translation, parent);
    }
}

/// [`plane_joint`] for a joint on the general path: subspace `s` (in its joint frame, which is
/// its CRBA frame), transform `pose` to the parent.
#[allow(clippy::too_many_arguments)]
fn general_joint(
    fj: &FramedJoint,
    s: &Subspace,
    pose: &Pose,
    child: &BodyInertia,
    parent: Option<&mut BodyInertia>,
    f: &mut [f64],
    m: &mut [f64],
    nv: usize,
) {
    let (iv, nvi, end) = (fj.idx_v, fj.nv, fj.end);
    for k in 0..nvi {
        let c = match (s.unit_index(), s.shape) {
            (Some(u), _) => child.column(u),
            (_, Shape::Free) => child.column(k),
            _ => child.mul_motion(&s.column(k)),
        };
        let c = c.to_vector6();
        for r in 0..6 {
            f[r * nv + iv + k] = c[r];
        }
    }
    // Rows iv..iv+nvi of M over the subtree's columns, and the same numbers as columns
    // iv..iv+nvi: both triangles at once.
    match s.shape {
        Shape::Unit => copy_row(m, nv, iv, iv, 1.0, &f[s.unit * nv + iv..s.unit * nv + end]),
        // S = 𝟙: the rows are the force components themselves. Row by row the columns are
        // contiguous in the column-major storage, and column by column the six rows are.
        Shape::Free => {
            for l in 0..6 {
                m[(iv + l) * nv + iv..(iv + l) * nv + end]
                    .copy_from_slice(&f[l * nv + iv..l * nv + end]);
            }
            let row = |l: usize| &f[l * nv + iv..l * nv + end];
            let rows = [row(0), row(1), row(2), row(3), row(4), row(5)];
            for (k, column) in m[iv * nv..end * nv].chunks_exact_mut(nv).enumerate() {
                let block = &mut column[iv..iv + 6];
                for (l, r) in rows.iter().enumerate() {
                    block[l] = r[k];
                }
            }
        }
        _ => {
            for l in 0..nvi {
                let sc = s.column(l).to_vector6();
                for col in iv..end {
                    let value = (0..6).map(|r| sc[r] * f[r * nv + col]).sum();
                    m[col * nv + iv + l] = value;
                    m[(iv + l) * nv + col] = value;
                }
            }
        }
    }
    if let Some(parent) = parent {
        act_force_rows(pose, f, nv, iv, end);
        child.add_expressed_in_parent(pose, parent);
    }
}

/// Row `row` and column `row` of the column-major `m` (nv × nv) from index `first` on:
/// `sign · values`.
#[inline(always)]
fn copy_row(m: &mut [f64], nv: usize, row: usize, first: usize, sign: f64, values: &[f64]) {
    // Element by element: these rows are short, and `copy_from_slice` is a call to memmove.
    let start = row * nv + first;
    for (k, &x) in values.iter().enumerate() {
        let x = sign * x;
        m[start + k] = x;
        m[(first + k) * nv + row] = x;
    }
}

/// The six component rows (len `end − start` each) of the force columns `start..end` in the
/// by-component buffer `f` (6 rows of nv).
#[inline(always)]
fn rows(f: &mut [f64], nv: usize, start: usize, end: usize) -> [&mut [f64]; 6] {
    let (f0, rest) = f.split_at_mut(nv);
    let (f1, rest) = rest.split_at_mut(nv);
    let (f2, rest) = rest.split_at_mut(nv);
    let (n0, rest) = rest.split_at_mut(nv);
    let (n1, n2) = rest.split_at_mut(nv);
    [
        &mut f0[start..end],
        &mut f1[start..end],
        &mut f2[start..end],
        &mut n0[start..end],
        &mut n1[start..end],
        &mut n2[start..end],
    ]
}

/// `f ← X f` for the force columns `start..end` of `f`, with `x = X_parent_i`: `f' = R f`,
/// `τ' = R τ + p × f'`. Runs along the component rows, two columns per SIMD operation.
#[inline(always)]
fn act_force_rows(x: &Pose, f: &mut [f64], nv: usize, start: usize, end: usize) {
    let r = x.rotation.matrix();
    let (r00, r01, r02) = (r[(0, 0)], r[(0, 1)], r[(0, 2)]);
    let (r10, r11, r12) = (r[(1, 0)], r[(1, 1)], r[(1, 2)]);
    let (r20, r21, r22) = (r[(2, 0)], r[(2, 1)], r[(2, 2)]);
    let (px, py, pz) = (x.translation.x, x.translation.y, x.translation.z);
    let [f0, f1, f2, n0, n1, n2] = rows(f, nv, start, end);
    general_rows(
        [[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]],
        (px, py, pz),
        f0,
        f1,
        f2,
        n0,
        n1,
        n2,
    );
}

/// The loop of [`act_force_rows`], not inlined for the reason given at [`plane_rows`].
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn general_rows(
    [[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]]: [[f64; 3]; 3],
    (px, py, pz): (f64, f64, f64),
    f0: &mut [f64],
    f1: &mut [f64],
    f2: &mut [f64],
    n0: &mut [f64],
    n1: &mut [f64],
    n2: &mut [f64],
) {
    let len = f0.len();
    let (f1, f2, n0, n1, n2) =
        (&mut f1[..len], &mut f2[..len], &mut n0[..len], &mut n1[..len], &mut n2[..len]);
    for c in 0..len {
        let (a0, a1, a2) = (f0[c], f1[c], f2[c]);
        let (b0, b1, b2) = (n0[c], n1[c], n2[c]);
        let g0 = r00 * a0 + r01 * a1 + r02 * a2;
        let g1 = r10 * a0 + r11 * a1 + r12 * a2;
        let g2 = r20 * a0 + r21 * a1 + r22 * a2;
        f0[c] = g0;
        f1[c] = g1;
        f2[c] = g2;
        n0[c] = r00 * b0 + r01 * b1 + r02 * b2 + (py * g2 - pz * g1);
        n1[c] = r10 * b0 + r11 * b1 + r12 * b2 + (pz * g0 - px * g2);
        n2[c] = r20 * b0 + r21 * b1 + r22 * b2 + (px * g1 - py * g0);
    }
}

/// [`act_force_rows`] for `X = (R, p)` with `R` the rotation about the coordinate axis `K` by
/// an angle of cosine `c` and sine `s`: the components `a, b = K+1, K+2 (mod 3)` turn in their
/// plane, then `τ += p × f'`.
#[inline(always)]
fn act_force_rows_about<const K: usize>(
    (c, s): (f64, f64),
    p: &Vector3<f64>,
    f: &mut [f64],
    nv: usize,
    start: usize,
    end: usize,
) {
    let (a, b) = ((K + 1) % 3, (K + 2) % 3);
    let (pk, pa, pb) = (p[K], p[a], p[b]);
    let [f0, f1, f2, n0, n1, n2] = rows(f, nv, start, end);
    // (k, a, b) is a cyclic order of the axes, so p × f keeps its usual form in it.
    let (fk, fa, fb, nk, na, nb) = match K {
        0 => (f0, f1, f2, n0, n1, n2),
        1 => (f1, f2, f0, n1, n2, n0),
        _ => (f2, f0, f1, n2, n0, n1),
    };
    plane_rows((c, s), (pk, pa, pb), fk, fa, fb, nk, na, nb);
}

/// The loop of [`act_force_rows_about`] on the rows in cyclic axis order `(k, a, b)`. Not
/// inlined: as arguments the six `&mut` rows are known not to overlap, so the loop is
/// vectorised without run-time overlap checks.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn plane_rows(
    (c, s): (f64, f64),
    (pk, pa, pb): (f64, f64, f64),
    fk: &mut [f64],
    fa: &mut [f64],
    fb: &mut [f64],
    nk: &mut [f64],
    na: &mut [f64],
    nb: &mut [f64],
) {
    let len = fk.len();
    let (fa, fb, nk, na, nb) =
        (&mut fa[..len], &mut fb[..len], &mut nk[..len], &mut na[..len], &mut nb[..len]);
    for i in 0..len {
        let gk = fk[i];
        let (ga, gb) = (c * fa[i] - s * fb[i], s * fa[i] + c * fb[i]);
        let (ta, tb) = (c * na[i] - s * nb[i], s * na[i] + c * nb[i]);
        fa[i] = ga;
        fb[i] = gb;
        nk[i] += pa * gb - pb * ga;
        na[i] = ta + (pb * gk - pk * gb);
        nb[i] = tb + (pk * ga - pa * gk);
    }
}
