//! Bernstein polynomials and Bézier curves of any degree (lecture 7).
//!
//! `B_{i,k}(t) = C(k, i) (1 − t)^{k−i} tⁱ` on `t ∈ [0, 1]`; a Bézier curve is
//! `y(t) = Σ bᵢ B_{i,k}(t)` with control points `bᵢ`, evaluated by de Casteljau's repeated linear
//! interpolation (numerically stable) and differentiated as the Bézier curve of degree `k − 1`
//! with control points `k (b_{i+1} − b_i)`.

use crate::error::{Error, Result, ensure_duration, ensure_finite};
use crate::polynomial::Polynomial;
use crate::trajectory::representable;
use crate::trajectory::{Continuity, Sample, Trajectory, clamp_time};
use crate::trajectory::{PiecewisePolynomial, PolynomialPiece};

/// The binomial coefficient `C(k, i)` as a float (exact for `k ≤ 56`).
pub fn binomial(k: usize, i: usize) -> f64 {
    if i > k {
        return 0.0;
    }
    let i = i.min(k - i);
    (0..i).fold(1.0, |acc, j| acc * (k - j) as f64 / (j + 1) as f64)
}

/// The Bernstein polynomial `B_{i,k}(t) = C(k, i) (1 − t)^{k−i} tⁱ` (zero for `i > k`).
pub fn bernstein(i: usize, k: usize, t: f64) -> f64 {
    if i > k {
        return 0.0;
    }
    binomial(k, i) * (1.0 - t).powi((k - i) as i32) * t.powi(i as i32)
}

/// A Bézier curve of degree `k` (k + 1 control points of dimension n) traversed in `duration`
/// s: `q(t) = Σ bᵢ B_{i,k}(t / T)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Bezier {
    /// Control points, then those of the first three derivatives (in τ = t/T).
    levels: [Vec<Vec<f64>>; 4],
    duration: f64,
}

impl Bezier {
    /// From `control` points (at least one, each len n) and a duration (s).
    ///
    /// # Errors
    /// [`Error::Sequence`] for no control points, [`Error::Dimension`] or
    /// [`Error::NotFinite`] naming the point, a duration not positive.
    pub fn new(control: &[Vec<f64>], duration: f64) -> Result<Self> {
        ensure_duration("duration", duration)?;
        let Some(first) = control.first() else {
            return Err(Error::Sequence { what: "control points".into(), reason: "none".into() });
        };
        let n = first.len();
        for (i, p) in control.iter().enumerate() {
            crate::error::ensure_len(&format!("control[{i}]"), p, n)?;
            ensure_finite(&format!("control[{i}]"), p)?;
        }
        let derive = |points: &[Vec<f64>]| -> Vec<Vec<f64>> {
            let k = points.len().saturating_sub(1) as f64;
            points.windows(2).map(|w| (0..n).map(|j| k * (w[1][j] - w[0][j])).collect()).collect()
        };
        let d1 = derive(control);
        let d2 = derive(&d1);
        let d3 = derive(&d2);
        representable(
            Bezier { levels: [control.to_vec(), d1, d2, d3], duration },
            "the Bézier curve",
        )
    }

    /// The degree `k`.
    pub fn degree(&self) -> usize {
        self.levels[0].len() - 1
    }

    /// The point at formal time `tau ∈ [0, 1]` by de Casteljau's algorithm (`out`: len n).
    pub fn point(&self, tau: f64, out: &mut [f64]) {
        de_casteljau(&self.levels[0], tau, out);
    }

    /// The control points.
    pub fn control_points(&self) -> &[Vec<f64>] {
        &self.levels[0]
    }
}

/// `Σ bᵢ B_{i,k}(τ)` by repeated linear interpolation, coordinate by coordinate, in a stack
/// buffer (zero for no points). Beyond degree 15 the Bernstein sum is evaluated directly, so no
/// degree allocates.
fn de_casteljau(points: &[Vec<f64>], tau: f64, out: &mut [f64]) {
    let k = points.len();
    for (j, o) in out.iter_mut().enumerate() {
        if k == 0 {
            *o = 0.0;
        } else if k > 16 {
            *o = points.iter().enumerate().map(|(i, p)| p[j] * bernstein(i, k - 1, tau)).sum();
        } else {
            let mut buf = [0.0; 16];
            for (b, p) in buf.iter_mut().zip(points) {
                *b = p[j];
            }
            for level in 1..k {
                for i in 0..k - level {
                    buf[i] = (1.0 - tau) * buf[i] + tau * buf[i + 1];
                }
            }
            *o = buf[0];
        }
    }
}

impl Trajectory for Bezier {
    fn dim(&self) -> usize {
        self.levels[0][0].len()
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn continuity(&self) -> Continuity {
        Continuity::Smooth
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        let tau = clamp_time(t, self.duration) / self.duration;
        let inv = 1.0 / self.duration;
        de_casteljau(&self.levels[0], tau, out.position.as_mut_slice());
        de_casteljau(&self.levels[1], tau, out.velocity.as_mut_slice());
        de_casteljau(&self.levels[2], tau, out.acceleration.as_mut_slice());
        de_casteljau(&self.levels[3], tau, out.jerk.as_mut_slice());
        out.velocity *= inv;
        out.acceleration *= inv * inv;
        out.jerk *= inv * inv * inv;
    }
}

impl PiecewisePolynomial for Bezier {
    /// One piece: the Bernstein form expanded into powers of `t`,
    /// `c_j = C(k, j) Σ_{i ≤ j} (−1)^{j−i} C(j, i) b_i / T^j`.
    fn pieces(&self) -> Vec<PolynomialPiece> {
        let b = self.control_points();
        let k = self.degree();
        let t = self.duration();
        let polynomials = (0..self.dim())
            .map(|c| {
                Polynomial::new(
                    (0..=k)
                        .map(|j| {
                            let sum: f64 = (0..=j)
                                .map(|i| {
                                    let sign = if (j - i) % 2 == 0 { 1.0 } else { -1.0 };
                                    sign * binomial(j, i) * b[i][c]
                                })
                                .sum();
                            binomial(k, j) * sum / t.powi(j as i32)
                        })
                        .collect(),
                )
            })
            .collect();
        vec![PolynomialPiece { start: 0.0, end: t, polynomials }]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bernstein_polynomials_have_the_notes_properties() {
        for k in [1usize, 2, 3, 5, 15] {
            for step in 0..=40 {
                let t = step as f64 / 40.0;
                // Decomposition of one and positivity.
                let sum: f64 = (0..=k).map(|i| bernstein(i, k, t)).sum();
                assert!((sum - 1.0).abs() < 1e-13, "k = {k}, t = {t}: {sum}");
                for i in 0..=k {
                    assert!(bernstein(i, k, t) >= 0.0);
                    // Recursion: B_{i,k} = (1 − t) B_{i,k−1} + t B_{i−1,k−1}.
                    let rec = (1.0 - t) * bernstein(i, k - 1, t)
                        + if i > 0 { t * bernstein(i - 1, k - 1, t) } else { 0.0 };
                    assert!((bernstein(i, k, t) - rec).abs() < 1e-13);
                }
            }
        }
        assert_eq!(binomial(15, 7), 6435.0);
        assert_eq!(bernstein(4, 3, 0.5), 0.0);
    }

    #[test]
    fn de_casteljau_equals_the_bernstein_sum_and_derivatives_match() {
        let control =
            vec![vec![0.0, 1.0], vec![1.0, 3.0], vec![2.5, -1.0], vec![3.0, 0.5], vec![1.0, 2.0]];
        let curve = Bezier::new(&control, 2.0).unwrap();
        assert_eq!(curve.degree(), 4);
        let mut p = [0.0; 2];
        for step in 0..=20 {
            let tau = step as f64 / 20.0;
            curve.point(tau, &mut p);
            for j in 0..2 {
                let sum: f64 = (0..=4).map(|i| control[i][j] * bernstein(i, 4, tau)).sum();
                assert!((p[j] - sum).abs() < 1e-13);
            }
        }
        // End points are the first and last control points, end tangents along the legs.
        let (s, e) = (curve.sample(0.0), curve.sample(2.0));
        assert_eq!(s.position.as_slice(), &control[0][..]);
        assert!((e.position[1] - 2.0).abs() < 1e-15);
        assert!((s.velocity[0] - 4.0 * (1.0 - 0.0) / 2.0).abs() < 1e-14);
        let h = 1e-6;
        for t in [0.3, 1.0, 1.7] {
            let (a, b, x) = (curve.sample(t - h), curve.sample(t + h), curve.sample(t));
            assert!(((&b.position - &a.position) / (2.0 * h) - &x.velocity).norm() < 1e-7);
            assert!(((&b.velocity - &a.velocity) / (2.0 * h) - &x.acceleration).norm() < 1e-6);
            assert!(((&b.acceleration - &a.acceleration) / (2.0 * h) - &x.jerk).norm() < 1e-5);
        }
        // Convex hull: every point lies within the control points' bounding box.
        for step in 0..=50 {
            let x = curve.sample(2.0 * step as f64 / 50.0);
            assert!((0.0..=3.0).contains(&x.position[0]) && (-1.0..=3.0).contains(&x.position[1]));
        }
    }

    #[test]
    fn degree_twenty_works_past_the_stack_buffer() {
        let control: Vec<Vec<f64>> = (0..21).map(|i| vec![(i as f64).sin()]).collect();
        let curve = Bezier::new(&control, 1.0).unwrap();
        let mut p = [0.0];
        curve.point(0.37, &mut p);
        let sum: f64 = (0..=20).map(|i| control[i][0] * bernstein(i, 20, 0.37)).sum();
        assert!((p[0] - sum).abs() < 1e-12);
        assert!(Bezier::new(&[], 1.0).is_err());
    }
}
