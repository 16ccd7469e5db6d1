//! The tree-sparse factorisation `M = Lᵀ D L` (Featherstone's LTDL) and what it solves:
//! forward dynamics by CRBA and `M⁻¹`.
//!
//! `M_ij` is zero unless one of `i`, `j` is an ancestor of the other in the tree of velocity
//! coordinates, and eliminating from the leaves keeps that pattern: `L` (unit lower triangular)
//! has entries only at ancestors, so the factorisation costs O(n d²) and a solve O(n d) for
//! tree depth d, with no fill-in (a chain is the dense case).

use linkwork_description::Model;
use nalgebra::{DMatrix, DVector};

use crate::crba::crba_unchecked;
use crate::data::Data;
use crate::error::{Error, Inputs, Result, check_inputs, check_output, overflow_of};
use crate::rnea::nonlinear_effects_unchecked;
use linkwork_geometry::check_len;

/// Factorises `data.mass_matrix` into `data.factor_rows`: row `k` of `H = L + D` packed along
/// `k`'s ancestor list (root first, `D_k` last). An ancestor's list is a prefix of its
/// descendant's, so eliminating `k` from ancestor `i` at place `p` is one contiguous
/// `H_i[..=p] -= a · H_k[..=p]`.
pub(crate) fn factor(model: &Model, data: &mut Data, inputs: Inputs<'_>) -> Result<()> {
    data.factored = false;
    let (start, anc) = (&data.dof_ancestors_start, &data.dof_ancestors);
    let h = &mut data.factor_rows;
    let m = &data.mass_matrix;
    let n = start.len() - 1;
    for k in 0..n {
        for p in start[k]..start[k + 1] {
            h[p] = m[(anc[p], k)];
        }
    }
    for k in (0..n).rev() {
        let (s, e) = (start[k], start[k + 1]);
        let d = h[e - 1];
        if !(d > 0.0 && d.is_finite()) {
            let joint = model.joint(data.dof_joint[k]);
            if !d.is_finite() {
                let entry = format!("the mass matrix's pivot at v[{k}] (joint \"{}\")", joint.name);
                return Err(overflow_of(entry, d, inputs));
            }
            return Err(Error::Singular {
                what: format!(
                    "the mass matrix (pivot {d:e} at v[{k}], joint \"{}\": no inertia moves with it)",
                    joint.name
                ),
            });
        }
        for p in (0..e - s - 1).rev() {
            let si = start[anc[s + p]];
            let (head, tail) = h.split_at_mut(s);
            let a = tail[p] / d;
            for (x, y) in head[si..=si + p].iter_mut().zip(&tail[..=p]) {
                *x -= a * y;
            }
            tail[p] = a;
        }
    }
    data.factored = true;
    Ok(())
}

/// Solves `M x = b` in place with the packed factor.
pub(crate) fn solve_in_place(data: &Data, x: &mut [f64]) {
    let (start, anc, h) = (&data.dof_ancestors_start, &data.dof_ancestors, &data.factor_rows);
    let n = x.len();
    for k in (0..n).rev() {
        let xk = x[k];
        for p in start[k]..start[k + 1] - 1 {
            x[anc[p]] -= h[p] * xk;
        }
    }
    for k in 0..n {
        x[k] /= h[start[k + 1] - 1];
    }
    for k in 0..n {
        let mut sum = 0.0;
        for p in start[k]..start[k + 1] - 1 {
            sum += h[p] * x[anc[p]];
        }
        x[k] -= sum;
    }
}

/// Forward dynamics by CRBA and the sparse factorisation: `q̈ = M(q)⁻¹ (τ − nle(q, v))` into
/// `data.ddq` (len nv), for `q` (len nq), `v` and `tau` (len nv). Leaves `data.mass_matrix` and
/// `data.nle`. Same result as [`aba`](crate::aba) (to rounding), faster when `M` is needed anyway.
///
/// # Errors
/// [`Error::Singular`] if `M` is not positive definite (a joint that moves no inertia), naming
/// the joint; [`Error::NotFinite`] naming the first NaN or infinite input entry; and
/// [`Error::Overflow`] if an acceleration overflows from finite inputs.
///
/// # Panics
/// If a vector has the wrong length (a caller bug).
pub fn forward_dynamics<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'a DVector<f64>> {
    check_len("tau", tau.len(), model.nv());
    data.factored = false;
    let inputs = [("q", q), ("v", v), ("tau", tau)];
    check_inputs(&inputs)?;
    nonlinear_effects_unchecked(model, data, q, v);
    crba_unchecked(model, data, q);
    accelerations(model, data, tau, &inputs)?;
    Ok(&data.ddq)
}

/// `q̈ = M⁻¹ (τ − nle)` into `data.ddq` from `data.mass_matrix` and `data.nle`: factorises `M`
/// and solves, checking the result.
pub(crate) fn accelerations(
    model: &Model,
    data: &mut Data,
    tau: &[f64],
    inputs: Inputs<'_>,
) -> Result<()> {
    factor(model, data, inputs)?;
    for (d, (t, n)) in data.ddq.iter_mut().zip(tau.iter().zip(data.nle.iter())) {
        *d = t - n;
    }
    let mut ddq = core::mem::take(&mut data.ddq);
    solve_in_place(data, ddq.as_mut_slice());
    data.ddq = ddq;
    if let Err(e) = check_output("q̈", data.ddq.as_slice(), 0, inputs) {
        // An overflowed M can factor with finite pivots; its factor is not kept.
        data.factored = false;
        return Err(e);
    }
    Ok(())
}

/// `M(q)⁻¹` (nv × nv, symmetric, both triangles) into `data.mass_matrix_inverse`, by CRBA and
/// the sparse factorisation, for `q` (len nq). Leaves `data.mass_matrix`.
///
/// With `M = Lᵀ D L`, `M⁻¹ = N D⁻¹ Nᵀ` for `N = L⁻¹`, which keeps `L`'s pattern: row `k` of `N`
/// is non-zero only at `k`'s ancestors and itself. Those rows are kept packed along each
/// coordinate's ancestor list (root first), where an ancestor's list is a prefix of its
/// descendant's, so row `k` is `e_k − Σ_j L_kj N_j` over `k`'s ancestors `j` with contiguous
/// slices, and `(M⁻¹)_ab` is one short dot product over the common prefix of `a`'s and `b`'s lists
/// (their common ancestors): O(n·d²) for `N` and O(n²·d) for the entries, d the tree depth.
///
/// # Errors
/// [`Error::Singular`] if `M` is not positive definite, [`Error::NotFinite`] naming the first
/// NaN or infinite entry of `q`, and [`Error::Overflow`] if an entry of `M⁻¹` overflows.
///
/// # Panics
/// If `q` has the wrong length.
pub fn inverse_mass_matrix<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DMatrix<f64>> {
    data.factored = false;
    let inputs = [("q", q)];
    check_inputs(&inputs)?;
    crba_unchecked(model, data, q);
    factor(model, data, &inputs)?;
    inverse_from_factor(model, data);
    let n = model.nv();
    if let Err(e) = check_output("M⁻¹", data.mass_matrix_inverse.as_slice(), n, &inputs) {
        data.factored = false;
        return Err(e);
    }
    Ok(&data.mass_matrix_inverse)
}

/// Solves `M X = B` in place for a row-major `B` of nv rows and `width` columns (`x[r·width +
/// c]`) with the packed factor of `data` (the ABA derivatives solve `[−∂τ/∂q | −∂τ/∂v | 𝟙 |
/// zero padding]`, so that `width` is a multiple of the 32-column blocks of [`pull`]).
///
/// Both triangular passes are written as *pulls*: row `a` gathers `Σ_k L_ka X_k` over the rows
/// it depends on (its subtree from the leaves, its ancestors from the root) in registers, one
/// block of columns at a time, and is stored once, so that the pass costs one load per
/// multiply-add instead of a load and a store; it runs in `pulp`'s SIMD context. `L_ka` of a
/// descendant `k` of `a` sits at place `depth(a)` of `k`'s ancestor list.
pub(crate) fn solve_rows(data: &Data, terms: &mut Vec<(f64, usize)>, x: &mut [f64], width: usize) {
    pulp::Arch::new().dispatch(SolveRows { data, terms, x, width });
}

struct SolveRows<'a> {
    data: &'a Data,
    /// The `(L_ka, offset of row k)` of the row being pulled (capacity nv).
    terms: &'a mut Vec<(f64, usize)>,
    x: &'a mut [f64],
    width: usize,
}

impl pulp::WithSimd for SolveRows<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        let SolveRows { data, terms, x, width } = self;
        let (start, h, end) = (&data.dof_ancestors_start, &data.factor_rows, &data.dof_subtree_end);
        let n = start.len() - 1;
        // From the leaves: X_a −= Σ_{k in a's subtree, k ≠ a} L_ka X_k.
        for a in (0..n).rev() {
            let depth = start[a + 1] - 1 - start[a];
            let (head, tail) = x.split_at_mut((a + 1) * width);
            let row = &mut head[a * width..];
            terms.clear();
            terms.extend((a + 1..end[a]).map(|k| (h[start[k] + depth], (k - a - 1) * width)));
            // One range of whole 32-column blocks (the caller pads the width): carrying the
            // identity block's zeros costs less than the short, latency-bound tails that the
            // ranges of its non-zeros leave.
            pull(row, tail, terms, 0, width);
        }
        for k in 0..n {
            let d = 1.0 / h[start[k + 1] - 1];
            for v in &mut x[k * width..(k + 1) * width] {
                *v *= d;
            }
        }
        // From the root: X_k −= Σ_{a ancestor of k} L_ka X_a.
        let anc = &data.dof_ancestors;
        for k in 0..n {
            let (head, tail) = x.split_at_mut(k * width);
            terms.clear();
            terms.extend((start[k]..start[k + 1] - 1).map(|p| (h[p], anc[p] * width)));
            pull(&mut tail[..width], head, terms, 0, width);
        }
    }
}

/// `row[c0..c1] −= Σ l · rows[o + c0..o + c1]` over the `(l, o)` of `terms`, a block of
/// columns at a time in registers: 32 (eight AVX2 registers, so that eight independent chains
/// of subtractions hide their latency), then 8, then single columns.
#[inline(always)]
fn pull(row: &mut [f64], rows: &[f64], terms: &[(f64, usize)], c0: usize, c1: usize) {
    let mut c = pull_blocks::<32>(row, rows, terms, c0, c1);
    c = pull_blocks::<8>(row, rows, terms, c, c1);
    for c in c..c1 {
        let mut acc = row[c];
        for &(l, o) in terms {
            acc -= l * rows[o + c];
        }
        row[c] = acc;
    }
}

/// [`pull`] on whole blocks of `B` columns from `c`; returns where the blocks end.
#[inline(always)]
fn pull_blocks<const B: usize>(
    row: &mut [f64],
    rows: &[f64],
    terms: &[(f64, usize)],
    mut c: usize,
    c1: usize,
) -> usize {
    while c + B <= c1 {
        let mut acc = [0.0; B];
        acc.copy_from_slice(&row[c..c + B]);
        for &(l, o) in terms {
            let other = &rows[o + c..o + c + B];
            for i in 0..B {
                acc[i] -= l * other[i];
            }
        }
        row[c..c + B].copy_from_slice(&acc);
        c += B;
    }
    c
}

/// `M⁻¹` (both triangles) into `data.mass_matrix_inverse` from the factor in
/// `data.factor_rows` (see [`inverse_mass_matrix`]).
pub(crate) fn inverse_from_factor(model: &Model, data: &mut Data) {
    let n = model.nv();
    let (start, anc) = (&data.dof_ancestors_start, &data.dof_ancestors);
    let rows = &mut data.inverse_rows;
    let scaled = &mut data.inverse_rows_scaled;
    for k in 0..n {
        let (s, e) = (start[k], start[k + 1]);
        let len = e - s;
        rows[s..e].fill(0.0);
        rows[e - 1] = 1.0;
        for p in 0..len - 1 {
            let j = anc[s + p];
            let l = data.factor_rows[s + p];
            let sj = start[j];
            // N_j occupies the first p + 1 places of k's list.
            let (head, tail) = rows.split_at_mut(s);
            for (x, y) in tail[..=p].iter_mut().zip(&head[sj..sj + p + 1]) {
                *x -= l * y;
            }
        }
        for p in 0..len {
            scaled[s + p] = rows[s + p] / data.factor_rows[start[anc[s + p] + 1] - 1];
        }
    }
    let inv = &mut data.mass_matrix_inverse;
    let subtree_end = &data.dof_subtree_end;
    for b in 0..n {
        let (sb, eb) = (start[b], start[b + 1]);
        // For a ≥ b the common ancestors of a and b are the first t + 1 of b's list, where
        // anc_b[t] is the deepest of b's ancestors-or-self whose subtree holds a: walk b's
        // list from itself to the root, each level covering the next range of a.
        let mut a = b;
        for t in (0..eb - sb).rev() {
            let hi = subtree_end[anc[sb + t]];
            let common = t + 1;
            while a < hi {
                let sa = start[a];
                let value = dot(&rows[sa..sa + common], &scaled[sb..sb + common]);
                inv[(a, b)] = value;
                inv[(b, a)] = value;
                a += 1;
            }
        }
        // Coordinates in other root subtrees share no ancestor with b.
        while a < n {
            inv[(a, b)] = 0.0;
            inv[(b, a)] = 0.0;
            a += 1;
        }
    }
}

/// Solves `M(q) x = b` for the mass matrix of the last [`forward_dynamics`] or
/// [`inverse_mass_matrix`] call (its factor is kept in `data`); `b` (len nv) is overwritten by `x`.
///
/// # Errors
/// [`Error::Invalid`] if `data` holds no factor (no [`forward_dynamics`] or
/// [`inverse_mass_matrix`] call has succeeded on it, or the last one failed),
/// [`Error::NotFinite`] naming the first NaN or infinite entry of `b`, and [`Error::Overflow`]
/// naming the entry of `x` that overflowed and the largest entry of `b`.
///
/// # Panics
/// If `b` has the wrong length.
pub fn solve_mass_matrix(model: &Model, data: &Data, b: &mut [f64]) -> Result<()> {
    check_len("b", b.len(), model.nv());
    if !data.factored {
        return Err(Error::Invalid {
            reason: "no factorised mass matrix in this Data: call forward_dynamics or \
                     inverse_mass_matrix first (none has succeeded on it, or the last one failed)"
                .into(),
        });
    }
    check_inputs(&[("b", b)])?;
    // The largest entry of `b`, kept for the error: the solve overwrites `b`.
    let (mut k, mut largest) = (0, 0.0_f64);
    for (i, x) in b.iter().enumerate() {
        if x.abs() > largest.abs() {
            (k, largest) = (i, *x);
        }
    }
    solve_in_place(data, b);
    if linkwork_geometry::all_finite(b) {
        return Ok(());
    }
    let i = b.iter().position(|x| !x.is_finite()).unwrap_or(0);
    Err(Error::Overflow {
        output: format!("x[{i}]"),
        value: b[i],
        input: format!("b[{k}]"),
        input_value: largest,
    })
}

/// `x · y` with four partial sums, so that a long product is not one chain of dependent
/// additions.
#[inline(always)]
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (xc, yc) = (x.chunks_exact(4), y.chunks_exact(4));
    let tail: f64 = xc.remainder().iter().zip(yc.remainder()).map(|(a, b)| a * b).sum();
    for (a, b) in xc.zip(yc) {
        for k in 0..4 {
            acc[k] += a[k] * b[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}
