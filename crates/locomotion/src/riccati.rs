//! The discrete algebraic Riccati equation of an LQ regulator, solved by the structure-preserving
//! doubling algorithm.
//!
//! For `x(k+1) = A x(k) + B u(k)` and the cost `Σ x(k)ᵀ Q x(k) + u(k)ᵀ R u(k)`, the stabilising
//! solution `P = Pᵀ ⪰ 0` of
//!
//! `P = AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA + Q`
//!
//! gives the optimal feedback `u = −(R + BᵀPB)⁻¹ BᵀPA x`. The doubling algorithm (Chu, Fan,
//! Lin & Wang 2004) writes the equation as `P = Q + AᵀP (I + GP)⁻¹ A` with `G = B R⁻¹ Bᵀ` and
//! squares the horizon at every iteration: after `k` iterations it holds the solution of the
//! `2ᵏ`-step finite-horizon problem, so it converges quadratically where iterating the Riccati
//! recursion step by step converges only as `ρ(A − BK)^{2k}` — slowly for the near-unit
//! closed-loop poles of a finely sampled model such as Kajita's cart-table at 5 ms.

use linkwork_geometry::nalgebra::{DMatrix, SymmetricEigen};

use crate::error::{Error, Result, check_finite};

/// How many doubling iterations before giving up: `2⁶⁰` steps of horizon, far beyond any
/// closed loop that is stable in f64.
const MAX_ITERATIONS: usize = 60;

/// The stabilising solution `P` (N × N, symmetric) of the discrete algebraic Riccati equation of
/// `A` (N × N), `B` (N × M), `Q` (N × N, symmetric positive semi-definite) and `R` (M × M,
/// symmetric positive definite).
///
/// # Errors
/// [`Error::NotFinite`] for an entry that is not finite; [`Error::Invalid`] naming `Q` or `R`
/// when it is not symmetric or not (semi-)definite, or naming the system when the doubling does
/// not converge or its result does not solve the equation (the pair `(A, B)` not stabilisable or
/// `(A, Q)` not detectable).
///
/// # Panics
/// If the shapes do not fit (a caller bug).
pub fn solve_dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>> {
    let (n, m) = b.shape();
    assert_eq!(a.shape(), (n, n), "A must be N × N for B of N = {n} rows");
    assert_eq!(q.shape(), (n, n), "Q must be N × N = {n} × {n}");
    assert_eq!(r.shape(), (m, m), "R must be M × M for B of M = {m} columns");
    check_finite("A", a.as_slice())?;
    check_finite("B", b.as_slice())?;
    check_finite("Q", q.as_slice())?;
    check_finite("R", r.as_slice())?;
    check_symmetric("Q", q, false)?;
    check_symmetric("R", r, true)?;
    let r_chol = r.clone().cholesky().ok_or_else(|| invalid("R", "not positive definite"))?;
    let identity = DMatrix::<f64>::identity(n, n);
    let mut ak = a.clone();
    let mut gk = b * r_chol.solve(&b.transpose());
    let mut hk = q.clone();
    for _ in 0..MAX_ITERATIONS {
        // LU solves, not inverses: `I + G H` is badly conditioned (10⁷ for the cart-table at
        // 5 ms), and nalgebra inverts a 4 × 4 by cofactors, which loses five more digits there.
        let lu = (&identity + &gk * &hk).lu();
        let (Some(wa), Some(wg)) = (lu.solve(&ak), lu.solve(&gk)) else {
            return Err(invalid("system", "I + G H became singular in the doubling"));
        };
        let h_next = &hk + ak.transpose() * &hk * &wa;
        let g_next = &gk + &ak * wg * ak.transpose();
        ak *= &wa;
        // Symmetrise against rounding; the exact iterates are symmetric.
        let h_next = (&h_next + h_next.transpose()) * 0.5;
        gk = (&g_next + g_next.transpose()) * 0.5;
        let change = (&h_next - &hk).amax();
        hk = h_next;
        if !hk.iter().all(|v| v.is_finite()) {
            break;
        }
        if change <= 1e-15 * hk.amax() {
            return checked(a, b, q, r, hk);
        }
    }
    Err(invalid(
        "system",
        "the Riccati doubling did not converge: (A, B) is not stabilisable or (A, Q) not detectable",
    ))
}

/// The gain `K = (R + BᵀPB)⁻¹ BᵀPA` (M × N) of the optimal feedback `u = −K x` for the
/// solution `P` of [`solve_dare`].
///
/// # Errors
/// [`Error::Invalid`] when `R + BᵀPB` is singular.
///
/// # Panics
/// If the shapes do not fit (a caller bug).
pub fn lq_gain(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> Result<DMatrix<f64>> {
    (r + b.transpose() * p * b)
        .lu()
        .solve(&(b.transpose() * p * a))
        .ok_or_else(|| invalid("R + BᵀPB", "singular"))
}

/// Accepts `p` if it is finite, symmetric positive semi-definite and solves the equation to a
/// residual small against its terms.
fn checked(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: DMatrix<f64>,
) -> Result<DMatrix<f64>> {
    let k = lq_gain(a, b, r, &p)?;
    let atpa = a.transpose() * &p * a;
    let coupling = a.transpose() * &p * b * k;
    let residual = (&atpa - &coupling + q - &p).amax();
    let scale = atpa.amax().max(coupling.amax()).max(q.amax()).max(p.amax());
    // NaN-aware: a NaN residual is refused as well.
    if residual.is_nan() || residual > 1e-9 * scale {
        return Err(invalid(
            "system",
            &format!(
                "the doubling's result leaves a Riccati residual of {residual:e} (scale {scale:e})"
            ),
        ));
    }
    Ok(p)
}

/// `Err(Invalid)` unless `m` is symmetric and positive semi-definite (`definite`: definite).
fn check_symmetric(what: &str, m: &DMatrix<f64>, definite: bool) -> Result<()> {
    let scale = m.amax();
    if (m - m.transpose()).amax() > 1e-12 * scale {
        return Err(invalid(what, "not symmetric"));
    }
    let eigen = SymmetricEigen::new(m.clone());
    let smallest = eigen.eigenvalues.min();
    let tolerance = 1e-12 * scale;
    if definite && (smallest.is_nan() || smallest <= tolerance) {
        return Err(invalid(what, &format!("not positive definite (eigenvalue {smallest:e})")));
    }
    if !definite && smallest < -tolerance {
        return Err(invalid(
            what,
            &format!("not positive semi-definite (eigenvalue {smallest:e})"),
        ));
    }
    Ok(())
}

fn invalid(what: &str, reason: &str) -> Error {
    Error::Invalid { what: what.into(), reason: reason.into() }
}

#[cfg(test)]
mod tests {

    use super::*;

    /// A matrix from its rows.
    fn m<const R: usize, const C: usize>(rows: [[f64; C]; R]) -> DMatrix<f64> {
        DMatrix::from_fn(R, C, |i, j| rows[i][j])
    }

    /// The Riccati recursion iterated until it stops changing: the slow, independent method.
    fn iterate_riccati(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
    ) -> (DMatrix<f64>, usize) {
        let mut p = q.clone();
        for i in 0..2_000_000 {
            let s = (r + b.transpose() * &p * b).try_inverse().unwrap();
            let next =
                a.transpose() * &p * a - a.transpose() * &p * b * s * b.transpose() * &p * a + q;
            let next = (&next + next.transpose()) * 0.5;
            if (&next - &p).amax() <= 1e-15 * next.amax() {
                return (next, i);
            }
            p = next;
        }
        panic!("the Riccati recursion did not converge");
    }

    #[test]
    fn scalar_case_has_its_closed_form() {
        // x' = a x + b u, cost q x² + r u²: p = (a²r + b²q − r + √((a²r + b²q − r)² + 4b²qr)) / 2b²
        // ... solved for p in b²p² + (r − a²r − b²q) p − q r = 0.
        let (a, b, q, r) = (1.2f64, 0.5f64, 2.0f64, 0.3f64);
        let c = r - a * a * r - b * b * q;
        let exact = (-c + (c * c + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b);
        let p = solve_dare(&m([[a]]), &m([[b]]), &m([[q]]), &m([[r]])).unwrap();
        assert!((p[0] - exact).abs() <= 1e-12 * exact, "{} vs {exact}", p[0]);
    }

    #[test]
    fn doubling_agrees_with_the_iterated_recursion() {
        // A double integrator at 10 ms: marginally stable, two poles at 1.
        let dt = 0.01;
        let a = m([[1.0, dt], [0.0, 1.0]]);
        let b = m([[0.5 * dt * dt], [dt]]);
        let q = m([[1.0, 0.0], [0.0, 0.1]]);
        let r = m([[0.01]]);
        let p = solve_dare(&a, &b, &q, &r).unwrap();
        let (slow, iterations) = iterate_riccati(&a, &b, &q, &r);
        assert!(iterations > 100, "a positive control: the recursion is the slow method");
        assert!((&p - &slow).amax() <= 1e-10 * p.amax(), "{p} vs {slow}");
    }

    #[test]
    fn bad_weights_and_uncontrollable_systems_are_named() {
        let a = m([[1.0, 0.01], [0.0, 1.0]]);
        let b = m([[0.0], [0.01]]);
        let q = DMatrix::identity(2, 2);
        let r = m([[1.0]]);
        let err = |e: Error| e.to_string();
        assert!(err(solve_dare(&a, &b, &q, &m([[0.0]])).unwrap_err()).contains("R"));
        assert!(err(solve_dare(&a, &b, &q, &m([[f64::NAN]])).unwrap_err()).contains("R"));
        let asymmetric = m([[1.0, 0.5], [0.0, 1.0]]);
        assert!(err(solve_dare(&a, &b, &asymmetric, &r).unwrap_err()).contains("symmetric"));
        let indefinite = m([[1.0, 0.0], [0.0, -1.0]]);
        assert!(err(solve_dare(&a, &b, &indefinite, &r).unwrap_err()).contains("semi-definite"));
        // An unstable mode the input cannot reach.
        let unstable = m([[1.1, 0.0], [0.0, 1.0]]);
        let e = solve_dare(&unstable, &b, &q, &r).unwrap_err();
        assert!(err(e).contains("stabilisable"));
        // The same system, controllable, solves.
        assert!(solve_dare(&a, &b, &q, &r).is_ok());
    }
}
