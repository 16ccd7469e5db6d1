//! The tree-sparse factorisation `M = Lᵀ D L` (Featherstone's LTDL) and what it solves:
//! forward dynamics by CRBA and `M⁻¹`.
//!
//! `M_ij` is zero unless one of `i`, `j` is an ancestor of the other in the tree of velocity
//! coordinates, and eliminating from the leaves keeps that pattern: `L` (unit lower triangular)
//! has entries only at ancestors, so the factorisation costs O(n d²) and a solve O(n d) for
//! tree depth d, with no fill-in (a chain is the dense case).

use linkwork_description::Model;
use nalgebra::{DMatrix, DVector};

use crate::crba::crba;
use crate::data::{Data, NO_DOF};
use crate::error::{Error, Result};
use crate::rnea::{check_len, nonlinear_effects};

/// Factorises `data.mass_matrix` into `data.factor` (`D` on the diagonal, `L` below it).
fn factor(model: &Model, data: &mut Data) -> Result<()> {
    let h = &mut data.factor;
    h.copy_from(&data.mass_matrix);
    let parent = &data.dof_parent;
    for k in (0..h.nrows()).rev() {
        let d = h[(k, k)];
        if !(d > 0.0 && d.is_finite()) {
            let joint = model.joint(data.dof_joint[k]);
            return Err(Error::Singular {
                what: format!(
                    "the mass matrix (pivot {d:e} at v[{k}], joint \"{}\": no inertia moves with it)",
                    joint.name
                ),
            });
        }
        let mut i = parent[k];
        while i != NO_DOF {
            let a = h[(k, i)] / d;
            let mut j = i;
            while j != NO_DOF {
                h[(i, j)] -= a * h[(k, j)];
                j = parent[j];
            }
            h[(k, i)] = a;
            i = parent[i];
        }
    }
    Ok(())
}

/// Solves `M x = b` in place with the factor.
fn solve_in_place(factor: &DMatrix<f64>, parent: &[usize], x: &mut [f64]) {
    let n = x.len();
    for k in (0..n).rev() {
        let mut i = parent[k];
        while i != NO_DOF {
            x[i] -= factor[(k, i)] * x[k];
            i = parent[i];
        }
    }
    for k in 0..n {
        x[k] /= factor[(k, k)];
    }
    for k in 0..n {
        let mut i = parent[k];
        while i != NO_DOF {
            x[k] -= factor[(k, i)] * x[i];
            i = parent[i];
        }
    }
}

/// Forward dynamics by CRBA and the sparse factorisation: `q̈ = M(q)⁻¹ (τ − nle(q, v))` into
/// `data.ddq` (len nv), for `q` (len nq), `v` and `tau` (len nv). Leaves `data.mass_matrix` and
/// `data.nle`. Same result as [`aba`](crate::aba) (to rounding), faster when `M` is needed anyway.
///
/// # Errors
/// [`Error::Singular`] if `M` is not positive definite (a joint that moves no inertia), naming
/// the joint.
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
    nonlinear_effects(model, data, q, v);
    crba(model, data, q);
    factor(model, data)?;
    for (d, (t, n)) in data.ddq.iter_mut().zip(tau.iter().zip(data.nle.iter())) {
        *d = t - n;
    }
    solve_in_place(&data.factor, &data.dof_parent, data.ddq.as_mut_slice());
    Ok(&data.ddq)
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
/// [`Error::Singular`] if `M` is not positive definite.
///
/// # Panics
/// If `q` has the wrong length.
pub fn inverse_mass_matrix<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DMatrix<f64>> {
    crba(model, data, q);
    factor(model, data)?;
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
            let l = data.factor[(k, j)];
            let sj = start[j];
            // N_j occupies the first p + 1 places of k's list.
            let (head, tail) = rows.split_at_mut(s);
            for (x, y) in tail[..=p].iter_mut().zip(&head[sj..sj + p + 1]) {
                *x -= l * y;
            }
        }
        for p in 0..len {
            scaled[s + p] = rows[s + p] / data.factor[(anc[s + p], anc[s + p])];
        }
    }
    let inv = &mut data.mass_matrix_inverse;
    for b in 0..n {
        let (sb, eb) = (start[b], start[b + 1]);
        for a in b..n {
            let (sa, ea) = (start[a], start[a + 1]);
            let m = anc[sa..ea].iter().zip(&anc[sb..eb]).take_while(|(x, y)| x == y).count();
            let value: f64 =
                rows[sa..sa + m].iter().zip(&scaled[sb..sb + m]).map(|(x, y)| x * y).sum();
            inv[(a, b)] = value;
            inv[(b, a)] = value;
        }
    }
    Ok(&data.mass_matrix_inverse)
}

/// Solves `M(q) x = b` for the mass matrix of the last [`forward_dynamics`] or
/// [`inverse_mass_matrix`] call (its factor is kept in `data`); `b` (len nv) is overwritten by `x`.
///
/// # Panics
/// If `b` has the wrong length.
pub fn solve_mass_matrix(model: &Model, data: &Data, b: &mut [f64]) {
    check_len("b", b.len(), model.nv());
    solve_in_place(&data.factor, &data.dof_parent, b);
}
