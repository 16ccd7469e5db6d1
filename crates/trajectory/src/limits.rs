//! Exact limit checks on polynomial pieces (the [`PiecewisePolynomial`] trajectories) (lecture 6, the dynamical constraints
//! `|q̇| ≤ q̇_max`, `|q̈| ≤ q̈_max`, eqs. 83–84, and the jerk): the largest `|q⁽ʳ⁾|` per joint is
//! found from the real roots of `q⁽ʳ⁺¹⁾` on each piece — not by sampling — and a check reports
//! the first violation in time (joint, time, value).
//!
//! Roots are isolated recursively: between consecutive roots of `p'` the polynomial `p` is
//! monotone, so each such interval holds at most one root, found by bisection to the last bit.

use crate::error::{Error, Result, ensure_len};
use crate::polynomial::Polynomial;
use crate::trajectory::PiecewisePolynomial;

/// The real roots of `p` in `[a, b]`, sorted (a root of multiplicity > 1 is reported once when
/// `p` touches zero there within rounding).
pub fn real_roots(p: &Polynomial, a: f64, b: f64) -> Vec<f64> {
    let c = p.coefficients();
    // Drop leading zeros.
    let degree = c.iter().rposition(|x| *x != 0.0).unwrap_or(0);
    if degree == 0 {
        return Vec::new();
    }
    if degree == 1 {
        let x = -c[0] / c[1];
        return if (a..=b).contains(&x) { vec![x] } else { Vec::new() };
    }
    let mut points = vec![a];
    points.extend(real_roots(&p.derivative(), a, b));
    points.push(b);
    let mut roots: Vec<f64> = Vec::new();
    for w in points.windows(2) {
        let (mut lo, mut hi) = (w[0], w[1]);
        let (flo, fhi) = (p.eval(lo), p.eval(hi));
        if flo == 0.0 {
            if roots.last() != Some(&lo) {
                roots.push(lo);
            }
            continue;
        }
        if fhi == 0.0 {
            roots.push(hi);
            continue;
        }
        if flo.signum() == fhi.signum() {
            continue;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if p.eval(mid).signum() == flo.signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        roots.push(0.5 * (lo + hi));
    }
    roots.dedup();
    roots
}

/// The largest `|q⁽ʳ⁾|` of one joint, and when.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extremum {
    /// The joint (coordinate).
    pub joint: usize,
    /// When (s).
    pub time: f64,
    /// `q⁽ʳ⁾` there (signed).
    pub value: f64,
}

/// Per joint, the largest `|q⁽ʳ⁾(t)|` over the trajectory for `order` r = 1 (velocity), 2
/// (acceleration) or 3 (jerk), exactly: at a piece's ends or at a root of `q⁽ʳ⁺¹⁾` inside it.
pub fn max_abs_derivative(trajectory: &dyn PiecewisePolynomial, order: usize) -> Vec<Extremum> {
    let mut best: Vec<Extremum> =
        (0..trajectory.dim()).map(|joint| Extremum { joint, time: 0.0, value: 0.0 }).collect();
    for piece in trajectory.pieces() {
        let length = piece.end - piece.start;
        for (k, p) in piece.polynomials.iter().enumerate() {
            let d = nth_derivative(p, order);
            let mut candidates = vec![0.0, length];
            candidates.extend(real_roots(&d.derivative(), 0.0, length));
            for s in candidates {
                let value = d.eval(s);
                if value.abs() > best[k].value.abs() {
                    best[k] = Extremum { joint: k, time: piece.start + s, value };
                }
            }
        }
    }
    best
}

fn nth_derivative(p: &Polynomial, order: usize) -> Polynomial {
    (0..order).fold(p.clone(), |q, _| q.derivative())
}

/// Which quantity a limit bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// `|q̇|`.
    Velocity,
    /// `|q̈|`.
    Acceleration,
    /// `|q⃛|`.
    Jerk,
    /// `|τ|` through inverse dynamics ([`torques`](crate::torque::torques)).
    Torque,
}

/// The first place a trajectory breaks a limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Violation {
    /// The joint.
    pub joint: usize,
    /// The bounded quantity.
    pub quantity: Quantity,
    /// The first time (s) at which `|value| > limit`.
    pub time: f64,
    /// The value there, signed (just past the crossing when it starts inside a piece).
    pub value: f64,
    /// The limit.
    pub limit: f64,
}

/// Per-joint limits (each `None` or len n, positive).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Limits {
    /// `q̇_max` per joint (rad/s or m/s, len = the trajectory's dimension; `f64::INFINITY`: no
    /// limit); `None` checks no velocity.
    pub velocity: Option<Vec<f64>>,
    /// `q̈_max` per joint (rad/s² or m/s²).
    pub acceleration: Option<Vec<f64>>,
    /// `q⃛_max` per joint (rad/s³ or m/s³).
    pub jerk: Option<Vec<f64>>,
}

/// The earliest violation of `limits` (exceeding by more than `tolerance`, relative to the
/// limit), or `None` if the trajectory keeps every limit everywhere. Exact: the first crossing
/// of `|q⁽ʳ⁾| = limit` is a root of `q⁽ʳ⁾ ∓ limit` on a piece.
///
/// # Errors
/// A limit vector whose length is not the trajectory's dimension ([`Error::Dimension`]), a limit
/// that is NaN or not positive (`f64::INFINITY` means no limit), or a tolerance that is negative
/// or not finite ([`Error::NotPositive`]).
pub fn first_violation(
    trajectory: &dyn PiecewisePolynomial,
    limits: &Limits,
    tolerance: f64,
) -> Result<Option<Violation>> {
    let n = trajectory.dim();
    let bounds = [
        (Quantity::Velocity, 1, &limits.velocity),
        (Quantity::Acceleration, 2, &limits.acceleration),
        (Quantity::Jerk, 3, &limits.jerk),
    ];
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(Error::NotPositive { what: "tolerance (≥ 0)".into(), value: tolerance });
    }
    for &(quantity, _, limit) in &bounds {
        let Some(limit) = limit else { continue };
        let what = format!("{quantity:?} limits").to_lowercase();
        ensure_len(&what, limit, n)?;
        if let Some(k) = limit.iter().position(|l| l.is_nan() || *l <= 0.0) {
            return Err(Error::NotPositive { what: format!("{what}[{k}]"), value: limit[k] });
        }
    }
    let mut first: Option<Violation> = None;
    for piece in trajectory.pieces() {
        let length = piece.end - piece.start;
        for &(quantity, order, limit) in &bounds {
            let Some(limit) = limit else { continue };
            for (joint, p) in piece.polynomials.iter().enumerate() {
                let d = nth_derivative(p, order);
                let bound = limit[joint] * (1.0 + tolerance);
                let over = |s: f64| d.eval(s).abs() > bound;
                let mut times = vec![0.0];
                for shift in [bound, -bound] {
                    let mut shifted = d.coefficients().to_vec();
                    if shifted.is_empty() {
                        shifted.push(0.0);
                    }
                    shifted[0] -= shift;
                    times.extend(real_roots(&Polynomial::new(shifted), 0.0, length));
                }
                times.sort_by(f64::total_cmp);
                // The first instant at or just past a candidate where the bound is exceeded.
                let step = length * 1e-9;
                let hit = times.iter().find_map(|&s| {
                    if over(s) {
                        Some(s)
                    } else if s + step <= length && over(s + step) {
                        Some(s + step)
                    } else {
                        None
                    }
                });
                if let Some(s) = hit {
                    let time = piece.start + s;
                    if first.is_none_or(|f| time < f.time) {
                        first = Some(Violation {
                            joint,
                            quantity,
                            time,
                            value: d.eval(s),
                            limit: limit[joint],
                        });
                    }
                }
            }
        }
        if first.is_some() {
            // Pieces come in time order: a later piece cannot break earlier.
            return Ok(first);
        }
    }
    Ok(first)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Synchronization;
    use crate::trajectory::Trajectory;
    use crate::{Bezier, CubicSpline, PolynomialSegment, TrapezoidMove};

    #[test]
    fn roots_are_isolated_exactly() {
        // (x − 0.2)(x − 0.5)(x − 1.7)(x + 1) on [−2, 2].
        let p = Polynomial::new(vec![-0.17, 1.12, -1.11, -1.4, 1.0]);
        let want = [-1.0, 0.2, 0.5, 1.7];
        let got = real_roots(&p, -2.0, 2.0);
        assert_eq!(got.len(), 4, "{got:?}");
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-14, "{g} vs {w}");
        }
        assert_eq!(real_roots(&p, 0.3, 0.4), Vec::<f64>::new());
        // A double root: x² touches zero.
        let r = real_roots(&Polynomial::new(vec![0.0, 0.0, 1.0]), -1.0, 1.0);
        assert_eq!(r, vec![0.0]);
    }

    #[test]
    fn maxima_of_a_quintic_match_dense_sampling_from_above() {
        let q = PolynomialSegment::quintic(
            (&[0.0, 1.0], &[0.5, 0.0], &[0.0, 2.0]),
            (&[2.0, -1.0], &[0.0, 0.3], &[1.0, 0.0]),
            1.5,
        )
        .unwrap();
        for order in 1..=3 {
            let exact = max_abs_derivative(&q, order);
            for k in 0..2 {
                let sampled = (0..=100_000)
                    .map(|i| {
                        let s = q.sample(1.5 * i as f64 / 100_000.0);
                        [s.velocity[k], s.acceleration[k], s.jerk[k]][order - 1].abs()
                    })
                    .fold(0.0, f64::max);
                let e = exact[k].value.abs();
                assert!(e >= sampled - 1e-12, "the exact maximum is never below a sample");
                assert!(
                    e - sampled < 1e-6 * (1.0 + e),
                    "order {order} joint {k}: {e} vs {sampled}"
                );
            }
        }
    }

    #[test]
    fn the_first_violation_is_found_at_its_crossing() {
        let m = TrapezoidMove::rest_to_rest(
            &[0.0, 0.0],
            &[2.0, 1.0],
            &[1.0, 1.0],
            &[2.0, 2.0],
            Synchronization::Time,
        )
        .unwrap();
        let fine = Limits {
            velocity: Some(vec![1.0, 1.0]),
            acceleration: Some(vec![2.0, 2.0]),
            jerk: None,
        };
        assert_eq!(first_violation(&m, &fine, 1e-9).unwrap(), None);
        // A tighter velocity limit on joint 0: crossed while accelerating, at t = v/a.
        let tight = Limits { velocity: Some(vec![0.8, 1.0]), acceleration: None, jerk: None };
        let v = first_violation(&m, &tight, 0.0).unwrap().unwrap();
        assert_eq!((v.joint, v.quantity), (0, Quantity::Velocity));
        assert!((v.time - 0.4).abs() < 1e-8, "{v:?}");
        let max = max_abs_derivative(&m, 1);
        assert!((max[0].value - 1.0).abs() < 1e-12);
        // A spline's acceleration limit.
        let s = CubicSpline::new(
            &[vec![0.0], vec![1.0], vec![0.0]],
            &[0.0, 1.0, 2.0],
            crate::WaypointVelocities::heuristic_at_rest(1),
        )
        .unwrap();
        // Segment 0: q = 3t² − 2t³, q̈ = 6 − 12t: |q̈| = 6 at t = 0.
        let v = first_violation(
            &s,
            &Limits { acceleration: Some(vec![5.0]), ..Limits::default() },
            0.0,
        )
        .unwrap()
        .unwrap();
        assert_eq!(v.time, 0.0);
        assert!((v.value - 6.0).abs() < 1e-12);
        // Bad limits are errors; an infinite one is no limit.
        let none = Limits { velocity: Some(vec![f64::INFINITY, 1.0]), ..Limits::default() };
        assert_eq!(first_violation(&m, &none, 0.0).unwrap(), None);
        let short = Limits { velocity: Some(vec![1.0]), ..Limits::default() };
        assert!(matches!(first_violation(&m, &short, 0.0), Err(Error::Dimension { .. })));
        let nan = Limits { jerk: Some(vec![1.0, f64::NAN]), ..Limits::default() };
        let err = first_violation(&m, &nan, 0.0).unwrap_err();
        assert!(
            matches!(&err, Error::NotPositive { what, .. } if what == "jerk limits[1]"),
            "{err}"
        );
        assert!(first_violation(&m, &fine, f64::NAN).is_err());
    }

    #[test]
    fn bezier_power_form_is_the_same_curve() {
        let b = Bezier::new(&[vec![0.0], vec![2.0], vec![-1.0], vec![1.0]], 2.0).unwrap();
        let piece = &b.pieces()[0];
        for i in 0..=10 {
            let t = 0.2 * i as f64;
            assert!((piece.polynomials[0].eval(t) - b.sample(t).position[0]).abs() < 1e-13);
        }
    }

    /// The pieces of `t` reproduce its samples: position, velocity, acceleration and jerk.
    fn pieces_match_samples(t: &dyn PiecewisePolynomial, tolerance: f64) {
        let pieces = t.pieces();
        assert!((pieces[0].start).abs() < 1e-15);
        assert!((pieces[pieces.len() - 1].end - t.duration()).abs() < 1e-12);
        for piece in &pieces {
            for i in 0..=20 {
                let time =
                    piece.start + (piece.end - piece.start) * (0.01 + 0.98 * i as f64 / 20.0);
                let s = t.sample(time);
                for (k, p) in piece.polynomials.iter().enumerate() {
                    let d = p.eval_derivatives(time - piece.start);
                    let want = [s.position[k], s.velocity[k], s.acceleration[k], s.jerk[k]];
                    for order in 0..4 {
                        let scale = 1.0 + want[order].abs();
                        assert!(
                            (d[order] - want[order]).abs() < tolerance * scale,
                            "order {order} at {time}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn formal_time_and_b_splines_are_polynomial_pieces() {
        for blend in [crate::Blend::Cubic, crate::Blend::Quintic] {
            let f = crate::FormalTime::new(&[0.0, 1.0], &[2.0, -1.0], 1.5, blend).unwrap();
            pieces_match_samples(&f, 1e-12);
            // Its largest velocity, exactly: the blend's peak slope times |B − A| / T.
            let peak = match blend {
                crate::Blend::Cubic => 1.5,
                crate::Blend::Quintic => 1.875,
            };
            let v = max_abs_derivative(&f, 1);
            assert!((v[0].value.abs() - peak * 2.0 / 1.5).abs() < 1e-12, "{blend:?}");
        }
        let points: Vec<Vec<f64>> =
            (0..9).map(|i| vec![(i as f64).sin(), (0.5 * i as f64).cos()]).collect();
        let times: Vec<f64> = (0..9).map(|i| 0.3 * i as f64).collect();
        for order in [2, 3, 4, 5, 6] {
            let b = crate::BSpline::interpolate(&points, &times, order).unwrap();
            pieces_match_samples(&b, 1e-9);
        }
    }
}
