//! Polynomials in time (lecture 6): the cubic between two configurations at rest (the notes'
//! `a0 … a3`), the cubic with given boundary velocities, the quintic with positions, velocities
//! and accelerations at both ends, and the formal-time form `P(τ) = A f(τ) + B f(1 − τ)`.

use crate::error::{Result, ensure_duration, ensure_finite, ensure_len};
use crate::trajectory::representable;
use crate::trajectory::{Continuity, Sample, Trajectory, clamp_time};
use crate::trajectory::{PiecewisePolynomial, PolynomialPiece};

/// A polynomial `a₀ + a₁ t + … + a_d t^d` in one variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Polynomial {
    coefficients: Vec<f64>,
}

impl Polynomial {
    /// From the coefficients `[a₀, a₁, …]`, lowest degree first (an empty list is the zero
    /// polynomial).
    pub fn new(coefficients: Vec<f64>) -> Self {
        Polynomial { coefficients }
    }

    /// The coefficients, lowest degree first.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// The degree (0 for a constant or the zero polynomial).
    pub fn degree(&self) -> usize {
        self.coefficients.len().saturating_sub(1)
    }

    /// The value at `t` (Horner).
    pub fn eval(&self, t: f64) -> f64 {
        self.coefficients.iter().rev().fold(0.0, |acc, &a| acc * t + a)
    }

    /// The value and the first three derivatives at `t`, by one Horner pass per order.
    pub fn eval_derivatives(&self, t: f64) -> [f64; 4] {
        let mut out = [0.0; 4];
        let c = &self.coefficients;
        for (order, slot) in out.iter_mut().enumerate() {
            // d^order/dt^order of a_k t^k = a_k · k!/(k−order)! · t^(k−order).
            let mut acc = 0.0;
            for k in (order..c.len()).rev() {
                let falling: f64 = ((k - order + 1)..=k).map(|m| m as f64).product();
                acc = acc * t + c[k] * falling;
            }
            *slot = acc;
        }
        out
    }

    /// `self(inner(t))`, by Horner's scheme on polynomials.
    pub fn compose(&self, inner: &Polynomial) -> Polynomial {
        let mut result = vec![0.0];
        for &c in self.coefficients.iter().rev() {
            // result = result · inner + c
            let mut next = vec![0.0; result.len() + inner.coefficients.len().max(1) - 1];
            for (i, r) in result.iter().enumerate() {
                for (j, x) in inner.coefficients.iter().enumerate() {
                    next[i + j] += r * x;
                }
            }
            next[0] += c;
            result = next;
        }
        Polynomial::new(result)
    }

    /// The derivative polynomial.
    pub fn derivative(&self) -> Polynomial {
        Polynomial {
            coefficients: self
                .coefficients
                .iter()
                .enumerate()
                .skip(1)
                .map(|(k, a)| a * k as f64)
                .collect(),
        }
    }
}

/// One polynomial per coordinate over `[0, duration]`: a [`Trajectory`] of class
/// [`Continuity::Smooth`]. Time inside is the trajectory's own (s from its start).
#[derive(Clone, Debug, PartialEq)]
pub struct PolynomialSegment {
    polynomials: Vec<Polynomial>,
    duration: f64,
}

impl PolynomialSegment {
    /// From one polynomial per coordinate (coefficients in seconds) and a duration (s).
    ///
    /// # Errors
    /// A duration that is not positive and finite, or coefficients that are not finite.
    pub fn new(polynomials: Vec<Polynomial>, duration: f64) -> Result<Self> {
        ensure_duration("duration", duration)?;
        for (k, p) in polynomials.iter().enumerate() {
            ensure_finite(&format!("coefficients of coordinate {k}"), p.coefficients())?;
        }
        representable(PolynomialSegment { polynomials, duration }, "the polynomial segment")
    }

    /// The notes' cubic between two configurations at rest (eqs. 70–73): `a₀ = θ₀`, `a₁ = 0`,
    /// `a₂ = 3 (θ_f − θ₀) / t_f²`, `a₃ = −2 (θ_f − θ₀) / t_f³`, per coordinate.
    ///
    /// # Errors
    /// Lengths that differ, values that are not finite, `tf` not positive.
    pub fn cubic_rest_to_rest(q0: &[f64], qf: &[f64], tf: f64) -> Result<Self> {
        let zeros = vec![0.0; q0.len()];
        Self::cubic(q0, qf, &zeros, &zeros, tf)
    }

    /// The notes' cubic with boundary velocities (eqs. 74–77): `a₀ = θ₀`, `a₁ = θ̇₀`,
    /// `a₂ = 3 (θ_f − θ₀)/t_f² − 2 θ̇₀/t_f − θ̇_f/t_f`, `a₃ = −2 (θ_f − θ₀)/t_f³ + (θ̇_f + θ̇₀)/t_f²`.
    ///
    /// # Errors
    /// Lengths that differ, values that are not finite, `tf` not positive.
    pub fn cubic(q0: &[f64], qf: &[f64], v0: &[f64], vf: &[f64], tf: f64) -> Result<Self> {
        check_boundary(&[("q0", q0), ("qf", qf), ("v0", v0), ("vf", vf)], tf)?;
        let polynomials =
            (0..q0.len()).map(|k| cubic_hermite(q0[k], qf[k], v0[k], vf[k], tf)).collect();
        representable(PolynomialSegment { polynomials, duration: tf }, "the cubic")
    }

    /// The quintic with positions, velocities and accelerations given at both ends (the notes'
    /// fifth-degree example, six boundary conditions), per coordinate: with `Δ = q_f − q₀`,
    /// `a₀ = q₀`, `a₁ = v₀`, `a₂ = a₀/2`,
    /// `a₃ = (20Δ − (8v_f + 12v₀)T − (3a₀ − a_f)T²) / 2T³`,
    /// `a₄ = (−30Δ + (14v_f + 16v₀)T + (3a₀ − 2a_f)T²) / 2T⁴`,
    /// `a₅ = (12Δ − 6(v_f + v₀)T + (a_f − a₀)T²) / 2T⁵`.
    ///
    /// # Errors
    /// Lengths that differ, values that are not finite, `tf` not positive.
    pub fn quintic(
        (q0, v0, a0): (&[f64], &[f64], &[f64]),
        (qf, vf, af): (&[f64], &[f64], &[f64]),
        tf: f64,
    ) -> Result<Self> {
        check_boundary(
            &[("q0", q0), ("qf", qf), ("v0", v0), ("vf", vf), ("a0", a0), ("af", af)],
            tf,
        )?;
        let t = tf;
        let polynomials = (0..q0.len())
            .map(|k| {
                let d = qf[k] - q0[k];
                let (v0, vf, a0, af) = (v0[k], vf[k], a0[k], af[k]);
                Polynomial::new(vec![
                    q0[k],
                    v0,
                    0.5 * a0,
                    (20.0 * d - (8.0 * vf + 12.0 * v0) * t - (3.0 * a0 - af) * t * t)
                        / (2.0 * t.powi(3)),
                    (-30.0 * d + (14.0 * vf + 16.0 * v0) * t + (3.0 * a0 - 2.0 * af) * t * t)
                        / (2.0 * t.powi(4)),
                    (12.0 * d - 6.0 * (vf + v0) * t + (af - a0) * t * t) / (2.0 * t.powi(5)),
                ])
            })
            .collect();
        representable(PolynomialSegment { polynomials, duration: tf }, "the quintic")
    }

    /// The polynomial of coordinate `k`.
    ///
    /// # Panics
    /// If `k` is out of range.
    pub fn polynomial(&self, k: usize) -> &Polynomial {
        &self.polynomials[k]
    }
}

/// The cubic from `q0` (velocity `v0`) to `q1` (velocity `v1`) in `t` s: the notes' eqs. 74–77.
pub(crate) fn cubic_hermite(q0: f64, q1: f64, v0: f64, v1: f64, t: f64) -> Polynomial {
    let d = q1 - q0;
    Polynomial::new(vec![
        q0,
        v0,
        3.0 * d / (t * t) - 2.0 * v0 / t - v1 / t,
        -2.0 * d / (t * t * t) + (v1 + v0) / (t * t),
    ])
}

fn check_boundary(vectors: &[(&str, &[f64])], tf: f64) -> Result<()> {
    ensure_duration("duration", tf)?;
    let n = vectors[0].1.len();
    for (name, v) in vectors {
        ensure_len(name, v, n)?;
        ensure_finite(name, v)?;
    }
    Ok(())
}

impl Trajectory for PolynomialSegment {
    fn dim(&self) -> usize {
        self.polynomials.len()
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn continuity(&self) -> Continuity {
        Continuity::Smooth
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        let t = clamp_time(t, self.duration);
        for (k, p) in self.polynomials.iter().enumerate() {
            out.set(k, p.eval_derivatives(t));
        }
    }
}

/// The blend `f` of the formal-time form, with `f(0) = 1`, `f(1) = 0` and zero derivatives at
/// both ends up to the order the name says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Blend {
    /// `f(τ) = 1 − 3τ² + 2τ³` (velocity zero at both ends).
    Cubic,
    /// `f(τ) = 1 − 10τ³ + 15τ⁴ − 6τ⁵` (velocity and acceleration zero at both ends).
    Quintic,
}

impl Blend {
    /// `f` and its first three derivatives with respect to τ.
    fn eval(self, tau: f64) -> [f64; 4] {
        let t = tau;
        match self {
            Blend::Cubic => {
                [1.0 - 3.0 * t * t + 2.0 * t * t * t, -6.0 * t + 6.0 * t * t, -6.0 + 12.0 * t, 12.0]
            }
            Blend::Quintic => {
                let (t2, t3) = (t * t, t * t * t);
                [
                    1.0 - 10.0 * t3 + 15.0 * t2 * t2 - 6.0 * t3 * t2,
                    -30.0 * t2 + 60.0 * t3 - 30.0 * t2 * t2,
                    -60.0 * t + 180.0 * t2 - 120.0 * t3,
                    -60.0 + 360.0 * t - 360.0 * t2,
                ]
            }
        }
    }
}

/// The notes' formal-time interpolation from `A` to `B`: `P(τ) = A f(τ) + B f(1 − τ)` with
/// `τ = t / T ∈ [0, 1]` and a [`Blend`] `f`; since `f(τ) + f(1 − τ) = 1`, every point lies on
/// the segment between `A` and `B`.
#[derive(Clone, Debug, PartialEq)]
pub struct FormalTime {
    a: Vec<f64>,
    b: Vec<f64>,
    duration: f64,
    blend: Blend,
}

impl FormalTime {
    /// From `A` to `B` (same length) in `duration` s.
    ///
    /// # Errors
    /// Lengths that differ, values that are not finite, a duration not positive.
    pub fn new(a: &[f64], b: &[f64], duration: f64, blend: Blend) -> Result<Self> {
        check_boundary(&[("A", a), ("B", b)], duration)?;
        representable(
            FormalTime { a: a.to_vec(), b: b.to_vec(), duration, blend },
            "the formal-time motion",
        )
    }
}

impl Blend {
    /// `f(τ)` as a polynomial in τ.
    fn polynomial(self) -> Polynomial {
        Polynomial::new(match self {
            Blend::Cubic => vec![1.0, 0.0, -3.0, 2.0],
            Blend::Quintic => vec![1.0, 0.0, 0.0, -10.0, 15.0, -6.0],
        })
    }
}

impl crate::trajectory::PiecewisePolynomial for FormalTime {
    /// One piece: coordinate k is `A_k f(t/T) + B_k f(1 − t/T)`.
    fn pieces(&self) -> Vec<crate::trajectory::PolynomialPiece> {
        let f = self.blend.polynomial();
        let (forward, backward) = (
            f.compose(&Polynomial::new(vec![0.0, 1.0 / self.duration])),
            f.compose(&Polynomial::new(vec![1.0, -1.0 / self.duration])),
        );
        let polynomials = self
            .a
            .iter()
            .zip(&self.b)
            .map(|(a, b)| {
                let (p, q) = (forward.coefficients(), backward.coefficients());
                Polynomial::new(
                    (0..p.len().max(q.len()))
                        .map(|i| {
                            a * p.get(i).copied().unwrap_or(0.0)
                                + b * q.get(i).copied().unwrap_or(0.0)
                        })
                        .collect(),
                )
            })
            .collect();
        vec![crate::trajectory::PolynomialPiece { start: 0.0, end: self.duration, polynomials }]
    }
}

impl Trajectory for FormalTime {
    fn dim(&self) -> usize {
        self.a.len()
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn continuity(&self) -> Continuity {
        Continuity::Smooth
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        let tau = clamp_time(t, self.duration) / self.duration;
        let (f, g) = (self.blend.eval(tau), self.blend.eval(1.0 - tau));
        let inv = 1.0 / self.duration;
        for k in 0..self.a.len() {
            let (a, b) = (self.a[k], self.b[k]);
            // d/dt f(1 − τ) = −f'(1 − τ)/T: odd derivatives of the second term flip sign.
            out.set(
                k,
                [
                    a * f[0] + b * g[0],
                    (a * f[1] - b * g[1]) * inv,
                    (a * f[2] + b * g[2]) * inv * inv,
                    (a * f[3] - b * g[3]) * inv * inv * inv,
                ],
            );
        }
    }
}

impl PiecewisePolynomial for PolynomialSegment {
    fn pieces(&self) -> Vec<PolynomialPiece> {
        vec![PolynomialPiece {
            start: 0.0,
            end: self.duration(),
            polynomials: (0..self.dim()).map(|k| self.polynomial(k).clone()).collect(),
        }]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_rest_to_rest_has_the_notes_coefficients() {
        let c = PolynomialSegment::cubic_rest_to_rest(&[0.2, -1.0], &[1.4, 0.5], 2.0).unwrap();
        let p = c.polynomial(0).coefficients();
        let d = 1.2;
        assert_eq!(p[0], 0.2);
        assert_eq!(p[1], 0.0);
        assert!((p[2] - 3.0 / 4.0 * d).abs() < 1e-15);
        assert!((p[3] + 2.0 / 8.0 * d).abs() < 1e-15);
        let end = c.sample(2.0);
        assert!((end.position[1] - 0.5).abs() < 1e-14);
        assert!(end.velocity.norm() < 1e-14);
    }

    #[test]
    fn cubic_and_quintic_meet_their_boundary_conditions() {
        let (q0, qf, v0, vf, a0, af) =
            ([0.3, -2.0], [1.1, 0.7], [0.5, -0.2], [-0.4, 1.0], [2.0, 0.0], [-1.0, 3.0]);
        let t = 1.7;
        let c = PolynomialSegment::cubic(&q0, &qf, &v0, &vf, t).unwrap();
        let q = PolynomialSegment::quintic((&q0, &v0, &a0), (&qf, &vf, &af), t).unwrap();
        for k in 0..2 {
            let (s, e) = (c.sample(0.0), c.sample(t));
            assert!((s.position[k] - q0[k]).abs() < 1e-14 && (s.velocity[k] - v0[k]).abs() < 1e-14);
            assert!((e.position[k] - qf[k]).abs() < 1e-13 && (e.velocity[k] - vf[k]).abs() < 1e-13);
            let (s, e) = (q.sample(0.0), q.sample(t));
            for (got, want) in [
                (s.position[k], q0[k]),
                (s.velocity[k], v0[k]),
                (s.acceleration[k], a0[k]),
                (e.position[k], qf[k]),
                (e.velocity[k], vf[k]),
                (e.acceleration[k], af[k]),
            ] {
                assert!((got - want).abs() < 1e-12, "{got} vs {want}");
            }
        }
        // The notes' a₂, a₃ with velocities.
        let p = c.polynomial(1).coefficients();
        let d = qf[1] - q0[1];
        assert!((p[2] - (3.0 * d / (t * t) - 2.0 * v0[1] / t - vf[1] / t)).abs() < 1e-15);
        assert!((p[3] - (-2.0 * d / t.powi(3) + (vf[1] + v0[1]) / (t * t))).abs() < 1e-15);
    }

    #[test]
    fn derivatives_are_those_of_the_coefficients() {
        let p = Polynomial::new(vec![1.0, -2.0, 0.5, 3.0, -1.5]);
        let d1 = p.derivative();
        let (d2, d3) = (d1.derivative(), d1.derivative().derivative());
        for t in [-1.3, 0.0, 0.4, 2.2] {
            let e = p.eval_derivatives(t);
            assert!((e[0] - p.eval(t)).abs() < 1e-12);
            assert!((e[1] - d1.eval(t)).abs() < 1e-12);
            assert!((e[2] - d2.eval(t)).abs() < 1e-12);
            assert!((e[3] - d3.eval(t)).abs() < 1e-12);
        }
        assert_eq!(p.degree(), 4);
    }

    #[test]
    fn formal_time_interpolates_on_the_segment_and_rests_at_the_ends() {
        let (a, b) = ([0.0, 1.0, -2.0], [1.0, -1.0, 4.0]);
        for blend in [Blend::Cubic, Blend::Quintic] {
            let p = FormalTime::new(&a, &b, 2.5, blend).unwrap();
            let (s, e) = (p.sample(0.0), p.sample(2.5));
            for k in 0..3 {
                assert!((s.position[k] - a[k]).abs() < 1e-15);
                assert!((e.position[k] - b[k]).abs() < 1e-15);
                assert!(s.velocity[k].abs() < 1e-15 && e.velocity[k].abs() < 1e-15);
            }
            if blend == Blend::Quintic {
                assert!(s.acceleration.norm() < 1e-14 && e.acceleration.norm() < 1e-14);
            }
            // On the segment: P − A is parallel to B − A with a factor in [0, 1].
            for i in 0..=50 {
                let x = p.sample(2.5 * i as f64 / 50.0);
                let lambda = (x.position[0] - a[0]) / (b[0] - a[0]);
                assert!((-1e-12..=1.0 + 1e-12).contains(&lambda));
                for k in 0..3 {
                    let on_line = a[k] + lambda * (b[k] - a[k]);
                    assert!((x.position[k] - on_line).abs() < 1e-12);
                }
            }
            // Velocity is the derivative of position (central differences).
            let h = 1e-6;
            for t in [0.3, 1.1, 2.0] {
                let (xm, xp, x) = (p.sample(t - h), p.sample(t + h), p.sample(t));
                let fd = (&xp.position - &xm.position) / (2.0 * h);
                assert!((fd - &x.velocity).norm() < 1e-7);
                let fd = (&xp.acceleration - &xm.acceleration) / (2.0 * h);
                assert!((fd - &x.jerk).norm() < 1e-5);
            }
        }
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        use crate::Error;
        assert!(matches!(
            PolynomialSegment::cubic_rest_to_rest(&[0.0], &[1.0], 0.0),
            Err(Error::NotPositive { .. })
        ));
        assert!(matches!(
            PolynomialSegment::cubic_rest_to_rest(&[0.0, 1.0], &[1.0], 1.0),
            Err(Error::Dimension { .. })
        ));
        let err = PolynomialSegment::cubic_rest_to_rest(&[0.0, f64::NAN], &[1.0, 2.0], 1.0);
        assert!(matches!(err, Err(Error::NotFinite { what, .. }) if what == "q0[1]"));
    }
}
