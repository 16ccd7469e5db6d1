//! Analytical derivatives of inverse and forward dynamics (Carpentier & Mansard, "Analytical
//! derivatives of rigid body dynamics algorithms", RSS 2018): `∂τ/∂q`, `∂τ/∂v`, `∂τ/∂a = M` of
//! RNEA, `∂q̈/∂q`, `∂q̈/∂v`, `∂q̈/∂τ = M⁻¹` of forward dynamics, and `∂g/∂q`.
//!
//! # How
//! Everything is expressed in the world frame, where a joint's motion moves its whole subtree
//! rigidly. With `Ŝ_j` the world column of velocity index `j`, a derivative with respect to
//! `q_j` (`j` an ancestor of body `i`, or of `i`'s own joint) transports every world quantity
//! of body `i` by `Ŝ_j ×` and leaves a remainder that is the same for all of `j`'s subtree:
//! - velocity: `∂v̂_i/∂q_j = Ŝ_j × v̂_i + dV_j`, `dV_j = v̂_λ × Ŝ_j` (λ: the parent of `j`'s body);
//! - acceleration (with gravity): `∂â_i/∂q_j = Ŝ_j × â_i + dA_j + dV_j × v̂_i`,
//!   `dA_j = â_λ × Ŝ_j + v̂_λ × dV_j`;
//! - the body force `f̂_i = Î_i â_i + v̂_i ×* Î_i v̂_i`: `∂f̂_i/∂q_j = Ŝ_j ×* f̂_i + Î_i dA_j +
//!   Ẏ_i dV_j` with `Ẏ_i w = Î_i (w × v̂_i) + w ×* (Î_i v̂_i) + v̂_i ×* (Î_i w)`.
//!
//! `Ẏ_i` (Pinocchio's `doYcrb`) has only two non-zero blocks, `[[0  −2[h_l]×]; [0  D]]` with
//! `h_l` the body's linear momentum and `D = [ω]×I − I[ω]× − h uᵀ − u hᵀ + 2 (u·h) 𝟙 − [h_a]×`
//! (world inertia `(m, h, I)` about the world origin, `v̂ = [u; ω]`, `Î v̂ = [h_l; h_a]`): it reads
//! only the angular part of what it multiplies. The transport cancels in `τ_k = Ŝ_kᵀ F̂_k`
//! (`F̂_k` the force of `k`'s subtree) when `k` is in `j`'s subtree, and the composite sums
//! `Ŷ_k = Σ Î_i`, `Ẏ_k = Σ Ẏ_i` give, for `j` an ancestor of `k` or in the same joint:
//! `∂τ_k/∂q_j = (Ŷ_k Ŝ_k)·dA_j + (Ẏ_kᵀ Ŝ_k)·dV_j`; for `k` a strict ancestor of `j`:
//! `∂τ_k/∂q_j = Ŝ_k·(Ŷ_j dA_j + Ẏ_j dV_j + Ŝ_j ×* F̂_j)`. The velocity derivatives have the
//! same form with `dA_j → v̂_j × Ŝ_j + dV_j` and `dV_j → Ŝ_j`, and `M_kj = (Ŷ_k Ŝ_k)·Ŝ_j`
//! falls out of the same loop. One forward and one backward pass, O(n) 6-vector work and
//! O(n·d) pair terms (d: the tree depth) of a few dot products each.
//!
//! Forward dynamics: with `q̈ = ABA(q, v, τ)`, `τ = RNEA(q, v, q̈)` holds identically, so
//! `∂q̈/∂x = −M⁻¹ ∂τ/∂x|_{q̈}`, solved column by column with the tree-sparse `Lᵀ D L` factor of
//! the `M` this pass computed.
//!
//! # Free-flyer and other Lie-group joints
//! The derivative with respect to `q` is with respect to the tangent space, as in Pinocchio:
//! column `j` of `∂τ/∂q` is `d/dε τ(q ⊕ ε e_j)` at `ε = 0`, where `q ⊕ δ` is
//! [`integrate`](linkwork_kinematics::integrate) (for a free flyer, a body-frame twist), so the
//! matrices are nv × nv.

use linkwork_description::Model;
use linkwork_geometry::{Force, Matrix3, Motion, Pose, Vector3, check_len};
use linkwork_kinematics::joint::transform;
use nalgebra::DMatrix;

use crate::data::{Data, Derivatives};
use crate::error::{Inputs, Result, check_inputs, check_output};
use crate::factorization::{accelerations, solve_rows};
use crate::inertia::BodyInertia;
use crate::rnea::check_forces;

/// The partial derivatives of inverse dynamics, from [`rnea_derivatives`] (views into
/// [`Data`]).
#[derive(Clone, Copy, Debug)]
pub struct RneaDerivatives<'a> {
    /// `∂τ/∂q` (nv × nv; N·m/rad, N/m, …): column `j` is the change of the torques per unit of
    /// the tangent coordinate `j` (see the [module docs](crate#derivatives)). [`Data::dtau_dq`].
    pub dtau_dq: &'a DMatrix<f64>,
    /// `∂τ/∂v` (nv × nv; N·m·s/rad, …). [`Data::dtau_dv`].
    pub dtau_dv: &'a DMatrix<f64>,
    /// `∂τ/∂a = M(q)` (nv × nv, both triangles, armature included). [`Data::mass_matrix`].
    pub dtau_da: &'a DMatrix<f64>,
}

/// The partial derivatives of forward dynamics, from [`aba_derivatives`] (views into [`Data`]).
#[derive(Clone, Copy, Debug)]
pub struct AbaDerivatives<'a> {
    /// `∂q̈/∂q` (nv × nv; rad/s² per rad, …), with respect to the tangent space.
    /// [`Data::ddq_dq`].
    pub ddq_dq: &'a DMatrix<f64>,
    /// `∂q̈/∂v` (nv × nv; 1/s). [`Data::ddq_dv`].
    pub ddq_dv: &'a DMatrix<f64>,
    /// `∂q̈/∂τ = M(q)⁻¹` (nv × nv, both triangles). [`Data::mass_matrix_inverse`].
    pub ddq_dtau: &'a DMatrix<f64>,
}

/// The partial derivatives of [`rnea`](crate::rnea): `∂τ/∂q` into `data.dtau_dq`, `∂τ/∂v` into
/// `data.dtau_dv` and `∂τ/∂a = M` into the mass matrix, at `q` (len nq), `v` and `a` (len nv).
/// `∂τ/∂q` is with respect to the tangent space (`q ⊕ δ`, see the [crate docs](crate#derivatives)).
/// Also leaves `data.tau` (the torques themselves) and the world placements of the joints in
/// `data.joint_in_world`.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite input entry,
/// and [`Error::Overflow`](crate::Error::Overflow) naming the first entry that overflowed from
/// finite inputs (`∂τ/∂q[2][0]`). No NaN or infinity is returned as a result.
///
/// # Panics
/// If a vector has the wrong length (a caller bug).
pub fn rnea_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<RneaDerivatives<'a>> {
    rnea_derivatives_impl(model, data, q, v, a, None)
}

/// [`rnea_derivatives`] of [`rnea_with_external_forces`](crate::rnea_with_external_forces):
/// `f_ext[i]` (len njoints, entry 0 unused) is the wrench on body `i` in its joint frame (N,
/// N·m; linear first), which moves with the body.
///
/// # Errors
/// As [`rnea_derivatives`], and [`Error::NotFinite`](crate::Error::NotFinite) naming a
/// non-finite wrench (`f_ext[2]`).
///
/// # Panics
/// If a vector has the wrong length.
pub fn rnea_derivatives_with_external_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    f_ext: &[Force],
) -> Result<RneaDerivatives<'a>> {
    check_len("f_ext", f_ext.len(), model.njoints());
    check_forces("f_ext", f_ext)?;
    rnea_derivatives_impl(model, data, q, v, a, Some(f_ext))
}

fn rnea_derivatives_impl<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    f_ext: Option<&[Force]>,
) -> Result<RneaDerivatives<'a>> {
    check_len("q", q.len(), model.nq());
    check_len("v", v.len(), model.nv());
    check_len("a", a.len(), model.nv());
    let inputs = [("q", q), ("v", v), ("a", a)];
    check_inputs(&inputs)?;
    data.size_derivatives(model.nv(), Derivatives::Rnea);
    forward::<true, true>(model, data, q, v, Some(a), f_ext);
    pulp::Arch::new().dispatch(Backward::<true, false> { model, data });
    for (t, (arm, ak)) in data.tau.iter_mut().zip(model.armature().iter().zip(a)) {
        *t += arm * ak;
    }
    check_results(model, data, &inputs)?;
    Ok(RneaDerivatives {
        dtau_dq: &data.dtau_dq,
        dtau_dv: &data.dtau_dv,
        dtau_da: &data.mass_matrix,
    })
}

/// The derivative of the generalised gravity, `∂g/∂q` (nv × nv; N·m/rad, …, with respect to the
/// tangent space), into `data.dg_dq`, at `q` (len nq). Also leaves `g(q)` in
/// `data.gravity_torque`. Cheaper than [`rnea_derivatives`] at `v = a = 0`: the velocity terms
/// are skipped.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite entry of `q`,
/// and [`Error::Overflow`](crate::Error::Overflow) if an entry overflows.
///
/// # Panics
/// If `q` has the wrong length.
pub fn gravity_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DMatrix<f64>> {
    check_len("q", q.len(), model.nq());
    let inputs = [("q", q)];
    check_inputs(&inputs)?;
    data.size_derivatives(model.nv(), Derivatives::Gravity);
    forward::<false, true>(model, data, q, &[], None, None);
    pulp::Arch::new().dispatch(Backward::<false, false> { model, data });
    data.gravity_torque.copy_from(&data.tau);
    check_output("g", data.gravity_torque.as_slice(), 0, &inputs)?;
    check_output("∂g/∂q", data.dg_dq.as_slice(), model.nv(), &inputs)?;
    Ok(&data.dg_dq)
}

/// The partial derivatives of forward dynamics [`aba`](crate::aba): `∂q̈/∂q` into
/// `data.ddq_dq`, `∂q̈/∂v` into `data.ddq_dv` and `∂q̈/∂τ = M⁻¹` into
/// `data.mass_matrix_inverse`, at `q` (len nq), `v` and `tau` (len nv, N·m or N). `∂q̈/∂q` is
/// with respect to the tangent space. Also leaves `q̈` in `data.ddq` and `M` in the mass
/// matrix; the results are `−M⁻¹ ∂τ/∂q` and `−M⁻¹ ∂τ/∂v` of RNEA's derivatives at `(q, v, q̈)`
/// (which are not kept: they are solved in place). The model's armature is included.
///
/// # Errors
/// As [`aba`](crate::aba): [`Error::Singular`](crate::Error::Singular) naming the joint where
/// the inertia along a joint's motion is not positive definite,
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite input entry,
/// and [`Error::Overflow`](crate::Error::Overflow) naming the first entry that overflowed.
///
/// # Panics
/// If a vector has the wrong length (a caller bug).
pub fn aba_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<AbaDerivatives<'a>> {
    aba_derivatives_impl(model, data, q, v, tau, None)
}

/// [`aba_derivatives`] of [`aba_with_external_forces`](crate::aba_with_external_forces), with
/// `f_ext` (len njoints, entry 0 unused) the wrench on each body in its joint frame.
///
/// # Errors
/// As [`aba_derivatives`], and [`Error::NotFinite`](crate::Error::NotFinite) naming a
/// non-finite wrench.
///
/// # Panics
/// If a vector has the wrong length.
pub fn aba_derivatives_with_external_forces<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    f_ext: &[Force],
) -> Result<AbaDerivatives<'a>> {
    check_len("f_ext", f_ext.len(), model.njoints());
    check_forces("f_ext", f_ext)?;
    aba_derivatives_impl(model, data, q, v, tau, Some(f_ext))
}

/// Forward dynamics and its derivatives without ABA: the world pass at `a = 0` gives `M`
/// (with the composite inertias it needs anyway) and `nle`, the factor of `M` gives
/// `q̈ = M⁻¹ (τ − nle)`, the pass's acceleration terms are then brought to `a = q̈` (they are
/// linear in `a`: one 6-vector per joint), and the derivative sweep and one row-major solve give
/// `M⁻¹ [−∂τ/∂q | −∂τ/∂v | 𝟙]`.
fn aba_derivatives_impl<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    f_ext: Option<&[Force]>,
) -> Result<AbaDerivatives<'a>> {
    check_len("q", q.len(), model.nq());
    check_len("v", v.len(), model.nv());
    check_len("tau", tau.len(), model.nv());
    let inputs = [("q", q), ("v", v), ("tau", tau)];
    check_inputs(&inputs)?;
    data.factored = false;
    data.size_derivatives(model.nv(), Derivatives::Aba);
    forward::<true, true>(model, data, q, v, None, f_ext);
    mass_sweep(model, data);
    accelerations(model, data, tau, &inputs)?;
    acceleration_update(model, data);
    let nv = model.nv();
    let width = padded_width(nv);
    // The sweep writes −∂τ/∂q and −∂τ/∂v on the tree's pattern.
    data.deriv_rows.fill(0.0);
    pulp::Arch::new().dispatch(Backward::<true, true> { model, data });
    let mut buffer = core::mem::take(&mut data.deriv_rows);
    let rows = row_window(&mut buffer, nv * width);
    for r in 0..nv {
        rows[r * width + 2 * nv + r] = 1.0;
    }
    let mut terms = core::mem::take(&mut data.deriv_terms);
    solve_rows(data, &mut terms, rows, width);
    data.deriv_terms = terms;
    transpose_block(rows, width, 0, data.ddq_dq.as_mut_slice());
    transpose_block(rows, width, nv, data.ddq_dv.as_mut_slice());
    // M⁻¹ is symmetric: its rows are its columns.
    for (r, column) in
        data.mass_matrix_inverse.as_mut_slice().chunks_exact_mut(nv.max(1)).enumerate()
    {
        column.copy_from_slice(&rows[r * width + 2 * nv..r * width + 3 * nv]);
    }
    data.deriv_rows = buffer;
    let checked = check_output("∂q̈/∂q", data.ddq_dq.as_slice(), nv, &inputs)
        .and_then(|()| check_output("∂q̈/∂v", data.ddq_dv.as_slice(), nv, &inputs))
        .and_then(|()| check_output("M⁻¹", data.mass_matrix_inverse.as_slice(), nv, &inputs));
    if let Err(e) = checked {
        data.factored = false;
        return Err(e);
    }
    Ok(AbaDerivatives {
        ddq_dq: &data.ddq_dq,
        ddq_dv: &data.ddq_dv,
        ddq_dtau: &data.mass_matrix_inverse,
    })
}

/// The nv × nv block at column `offset` of the row-major buffer `rows` (rows of `width`) into
/// the column-major `out`, eight rows at a time: each source line is read once while eight of
/// its columns are written, and the writes are contiguous runs of eight.
fn transpose_block(rows: &[f64], width: usize, offset: usize, out: &mut [f64]) {
    let nv = out.len().isqrt();
    let mut r = 0;
    while r + 8 <= nv {
        for c in 0..nv {
            let src = &rows[r * width + offset + c..];
            let dst = &mut out[c * nv + r..c * nv + r + 8];
            for (i, d) in dst.iter_mut().enumerate() {
                *d = src[i * width];
            }
        }
        r += 8;
    }
    for r in r..nv {
        for c in 0..nv {
            out[c * nv + r] = rows[r * width + offset + c];
        }
    }
}

/// The window of `len` numbers of the row buffer (allocated with eight to spare) that starts on
/// a 64-byte line, so that each 32-column block of the solve is four whole cache lines (one
/// element off the line, Talos with a free flyer took 33.3 instead of 31.1 µs in back-to-back
/// criterion runs; where the allocator put the buffer decided which one a run got).
pub(crate) fn row_window(buffer: &mut [f64], len: usize) -> &mut [f64] {
    let offset = buffer.as_ptr().align_offset(64).min(buffer.len() - len);
    &mut buffer[offset..offset + len]
}

/// The row length of the ABA derivatives' buffer `[∂q̈/∂q | ∂q̈/∂v | M⁻¹ | padding]`: 3nv rounded
/// up to whole 32-column blocks of the row solve.
pub(crate) fn padded_width(nv: usize) -> usize {
    (3 * nv).next_multiple_of(32)
}

/// Every result of the RNEA derivative pass finite, else the first overflowed entry.
fn check_results(model: &Model, data: &Data, inputs: Inputs<'_>) -> Result<()> {
    let nv = model.nv();
    check_output("τ", data.tau.as_slice(), 0, inputs)?;
    check_output("∂τ/∂q", data.dtau_dq.as_slice(), nv, inputs)?;
    check_output("∂τ/∂v", data.dtau_dv.as_slice(), nv, inputs)?;
    check_output("M", data.mass_matrix.as_slice(), nv, inputs)
}

/// `Ẏ w` for the two blocks `(h_l, D)` of `Ẏ` and the angular part `w_a` of `w`:
/// `[−2 h_l × w_a; D w_a]`.
#[inline(always)]
pub(crate) fn inertia_rate_mul(
    momentum: &Vector3<f64>,
    d: &Matrix3<f64>,
    w_a: &Vector3<f64>,
) -> Force {
    Force { linear: -2.0 * momentum.cross(w_a), angular: d * w_a }
}

/// The `D` block of `Ẏ` for a world inertia, a world velocity `[u; ω]` and the momentum
/// `[h_l; h_a] = Î v̂` (see the module docs).
#[inline(always)]
fn inertia_rate_block(inertia: &BodyInertia, v: &Motion, momentum: &Force) -> Matrix3<f64> {
    let (u, w, h, i) = (&v.linear, &v.angular, &inertia.h, &inertia.rot);
    let wi = Matrix3::from_fn(|r, c| {
        // ([ω]× I)_rc = (ω × I_c)_r.
        let col = i.column(c);
        match r {
            0 => w[1] * col[2] - w[2] * col[1],
            1 => w[2] * col[0] - w[0] * col[2],
            _ => w[0] * col[1] - w[1] * col[0],
        }
    });
    // [ω]× I − I [ω]× = [ω]× I + ([ω]× I)ᵀ, I symmetric.
    let ha = &momentum.angular;
    let uh = 2.0 * u.dot(h);
    Matrix3::from_fn(|r, c| {
        let hat_ha = match (r, c) {
            (0, 1) => -ha[2],
            (1, 0) => ha[2],
            (0, 2) => ha[1],
            (2, 0) => -ha[1],
            (1, 2) => -ha[0],
            (2, 1) => ha[0],
            _ => 0.0,
        };
        let diag = if r == c { uh } else { 0.0 };
        wi[(r, c)] + wi[(c, r)] - h[r] * u[c] - u[r] * h[c] + diag - hat_ha
    })
}

/// The forward pass in world coordinates: placements, columns `Ŝ`, velocities, accelerations
/// with gravity, body inertias and forces, and the per-column terms `dV`, `dA`, `dA/dv`.
/// `VELOCITY = false`: `v = 0` (gravity's derivative; `v` is not read). `BODIES = false`: the
/// kinematics only (no inertias, forces or inertia rates).
#[inline(always)]
pub(crate) fn forward<const VELOCITY: bool, const BODIES: bool>(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: Option<&[f64]>,
    f_ext: Option<&[Force]>,
) {
    let joints = model.joints();
    data.kinematics_pass = None;
    data.joint_in_world[0] = Pose::identity();
    data.world_velocity[0] = Motion::zero();
    data.world_acceleration[0] = Motion::new(-model.gravity(), Vector3::zeros());
    for i in 1..joints.len() {
        let j = &joints[i];
        let p = j.parent;
        let x = transform(&j.kind, &j.placement, &q[j.idx_q..j.idx_q + j.nq()]);
        let xw = &data.joint_in_world[p] * &x;
        let s = &data.subspace[i];
        let (iv, nvi) = (j.idx_v, j.nv());
        let vp = data.world_velocity[p];
        let ap = data.world_acceleration[p];
        let mut joint_velocity = Motion::zero();
        let mut acc = ap;
        for k in 0..nvi {
            let col = xw.act_motion(&s.column(k));
            data.world_columns[iv + k] = col;
            if let Some(a) = a {
                acc += col * a[iv + k];
            }
            if VELOCITY {
                joint_velocity += col * v[iv + k];
            }
        }
        let vel = vp + joint_velocity;
        if VELOCITY {
            acc += vel.cross(&joint_velocity);
        }
        for k in 0..nvi {
            let col = data.world_columns[iv + k];
            if VELOCITY {
                let dv = vp.cross(&col);
                data.deriv_dv[iv + k] = dv;
                data.deriv_da_dq[iv + k] = ap.cross(&col) + vp.cross(&dv);
                data.deriv_da_dv[iv + k] = vel.cross(&col) + dv;
            } else {
                data.deriv_da_dq[iv + k] = ap.cross(&col);
            }
        }
        data.world_velocity[i] = vel;
        data.world_acceleration[i] = acc;
        data.joint_in_world[i] = xw;
        data.joint_in_parent[i] = x;
        if !BODIES {
            continue;
        }
        let inertia = data.body[i].expressed_in_parent(&xw);
        let mut f = inertia.mul_motion(&acc);
        if VELOCITY {
            let h = inertia.mul_motion(&vel);
            f += vel.cross_force(&h);
            data.deriv_momentum[i] = h.linear;
            data.deriv_rate[i] = inertia_rate_block(&inertia, &vel, &h);
        }
        if let Some(f_ext) = f_ext {
            f -= xw.act_force(&f_ext[i]);
        }
        data.world_force[i] = f;
        data.world_inertia[i] = inertia;
        data.world_body[i] = inertia;
    }
}

/// The world pass's first sweep at `a = 0`: composite inertias `Ŷ_i` (in `world_inertia`,
/// summed in place), `nle = Ŝᵀ F̂⁰` and `M_kj = (Ŷ_k Ŝ_k)·Ŝ_j` (both triangles, armature
/// included). The subtree forces are summed in `bias`, so that `world_force` keeps each body's own.
fn mass_sweep(model: &Model, data: &mut Data) {
    let joints = model.joints();
    let nv = model.nv();
    let Data {
        dof_ancestors_start: start,
        dof_ancestors: anc,
        world_columns: cols,
        world_inertia,
        world_force,
        bias,
        nle,
        mass_matrix,
        ..
    } = data;
    bias.copy_from_slice(world_force);
    let m_out = mass_matrix.as_mut_slice();
    let armature = model.armature();
    for i in (1..joints.len()).rev() {
        let j = &joints[i];
        let (iv, nvi) = (j.idx_v, j.nv());
        let y = world_inertia[i];
        let f = bias[i];
        let above = &anc[start[iv]..start[iv + 1] - 1];
        for row in iv..iv + nvi {
            let sk = cols[row];
            nle[row] = sk.dot(&f);
            let ys = y.mul_motion(&sk);
            for &c in above {
                let m = cols[c].dot(&ys);
                m_out[row + nv * c] = m;
                m_out[c + nv * row] = m;
            }
            for c in iv..iv + nvi {
                let m = cols[c].dot(&ys);
                m_out[row + nv * c] = m;
            }
            m_out[row + nv * row] += armature[row];
        }
        let p = j.parent;
        if p != 0 {
            world_inertia[p].add_assign(&y);
            bias[p] += f;
        }
    }
}

/// Brings the world pass from `a = 0` to `a = q̈` (`data.ddq`): the accelerations gain
/// `Δ_i = Δ_λ + Σ Ŝ q̈` (in `velocity_product`, as scratch), each body's force `Î_i Δ_i`, and each
/// column's `dA_j = â_λ × Ŝ_j + …` the term `Δ_λ × Ŝ_j`.
fn acceleration_update(model: &Model, data: &mut Data) {
    let joints = model.joints();
    let delta = &mut data.velocity_product;
    delta[0] = Motion::zero();
    for i in 1..joints.len() {
        let j = &joints[i];
        let dp = delta[j.parent];
        let mut d = dp;
        for k in j.idx_v..j.idx_v + j.nv() {
            let col = data.world_columns[k];
            data.deriv_da_dq[k] += dp.cross(&col);
            d += col * data.ddq[k];
        }
        delta[i] = d;
        data.world_acceleration[i] += d;
        data.world_force[i] += data.world_body[i].mul_motion(&d);
    }
}

/// The backward pass: torques, the pair terms of `∂τ/∂q` (into `dtau_dq`, or `dg_dq` without
/// velocity), `∂τ/∂v` and `M`, and the subtree sums handed to the parents. With `ROWS`,
/// `−∂τ/∂q` and `−∂τ/∂v` go to the row-major `[· | · | ·]` buffer of the ABA derivatives
/// instead (which must hold zeros off the tree's pattern), `M` is not written and the composite
/// inertias are taken as [`mass_sweep`] left them.
#[inline(always)]
fn backward<const VELOCITY: bool, const ROWS: bool>(model: &Model, data: &mut Data) {
    let joints = model.joints();
    let nv = model.nv();
    let width = padded_width(nv);
    let Data {
        dof_ancestors_start: start,
        dof_ancestors: anc,
        world_columns: cols,
        deriv_dv: dv,
        deriv_da_dq: da_dq,
        deriv_da_dv: da_dv,
        world_inertia,
        world_force,
        deriv_momentum,
        deriv_rate,
        tau,
        dtau_dq,
        dtau_dv,
        dg_dq,
        mass_matrix,
        deriv_rows,
        ..
    } = data;
    let dq = if VELOCITY { dtau_dq.as_mut_slice() } else { dg_dq.as_mut_slice() };
    let dv_out = dtau_dv.as_mut_slice();
    let m_out = mass_matrix.as_mut_slice();
    let rows: &mut [f64] =
        if ROWS { row_window(deriv_rows.as_mut_slice(), nv * width) } else { &mut [] };
    // Entry (row, c) of ∂τ/∂q and ∂τ/∂v.
    macro_rules! put {
        (q, $row:expr, $c:expr, $x:expr) => {
            if ROWS { rows[$row * width + $c] = -$x } else { dq[$row + nv * $c] = $x }
        };
        (v, $row:expr, $c:expr, $x:expr) => {
            if ROWS { rows[$row * width + nv + $c] = -$x } else { dv_out[$row + nv * $c] = $x }
        };
    }
    let armature = model.armature();
    for i in (1..joints.len()).rev() {
        let j = &joints[i];
        let (iv, nvi) = (j.idx_v, j.nv());
        let y = world_inertia[i];
        let f = world_force[i];
        let (momentum, rate) = (deriv_momentum[i], deriv_rate[i]);
        // The strict ancestors of the joint (root first), then its own columns.
        let above = &anc[start[iv]..start[iv + 1] - 1];
        let own = iv..iv + nvi;
        for row in own.clone() {
            let sk = cols[row];
            tau[row] = sk.dot(&f);
            let ys = y.mul_motion(&sk);
            let rate_s = if VELOCITY {
                2.0 * momentum.cross(&sk.linear) + rate.tr_mul(&sk.angular)
            } else {
                Vector3::zeros()
            };
            // Row `row`, column `c` for `c` an ancestor or in the same joint.
            macro_rules! pair {
                ($c:expr) => {{
                    let c = $c;
                    let mut d = da_dq[c].dot(&ys);
                    if VELOCITY {
                        d += rate_s.dot(&dv[c].angular);
                        put!(v, row, c, da_dv[c].dot(&ys) + rate_s.dot(&cols[c].angular));
                        if !ROWS {
                            let m = cols[c].dot(&ys);
                            m_out[row + nv * c] = m;
                            m_out[c + nv * row] = m;
                        }
                    }
                    put!(q, row, c, d);
                }};
            }
            for &c in above {
                pair!(c);
            }
            for c in own.clone() {
                pair!(c);
            }
            if VELOCITY && !ROWS {
                m_out[row + nv * row] += armature[row];
            }
        }
        if !above.is_empty() {
            for c in own {
                let sj = cols[c];
                let mut df_dq = y.mul_motion(&da_dq[c]) + sj.cross_force(&f);
                let mut df_dv = Force::zero();
                if VELOCITY {
                    df_dq += inertia_rate_mul(&momentum, &rate, &dv[c].angular);
                    df_dv =
                        y.mul_motion(&da_dv[c]) + inertia_rate_mul(&momentum, &rate, &sj.angular);
                }
                for &row in above {
                    put!(q, row, c, cols[row].dot(&df_dq));
                    if VELOCITY {
                        put!(v, row, c, cols[row].dot(&df_dv));
                    }
                }
            }
        }
        let p = j.parent;
        if p != 0 {
            if !ROWS {
                // (With ROWS, `mass_sweep` has summed the composite inertias already.)
                world_inertia[p].add_assign(&y);
            }
            world_force[p] += f;
            if VELOCITY {
                deriv_momentum[p] += momentum;
                deriv_rate[p] += rate;
            }
        }
    }
}

/// [`backward`] compiled for the machine's SIMD level (pulp's runtime
/// dispatch: AVX2 + FMA, AVX-512, NEON or SSE2): the VEX encoding alone took the sweep from 14.6
/// to 12.5 thousand cycles on Talos with a free flyer.
struct Backward<'a, const VELOCITY: bool, const ROWS: bool> {
    model: &'a Model,
    data: &'a mut Data,
}

impl<const VELOCITY: bool, const ROWS: bool> pulp::WithSimd for Backward<'_, VELOCITY, ROWS> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        backward::<VELOCITY, ROWS>(self.model, self.data);
    }
}
