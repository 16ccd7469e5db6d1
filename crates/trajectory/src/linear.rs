//! Linear interpolation between two configurations (lecture 6), the notes' first improvement on
//! the naive approach.
//!
//! The naive approach — command `B` at the next control period — asks for the velocity
//! `(B − A)/Δt`, which grows without bound as the period shrinks (see [`naive_velocity`]): possible
//! only in simulation. Linear interpolation divides the distance into sub-distances, one per
//! period, each no longer than the velocity limit allows; the velocity is then constant and
//! within the limit, but it jumps at both ends (class `C0`): infinite acceleration, which the
//! trapezoid and the polynomials fix.

use crate::error::{Result, ensure_duration, ensure_finite, ensure_len, ensure_positive};
use crate::trajectory::representable;
use crate::trajectory::{Continuity, Sample, Trajectory, clamp_time};
use crate::trajectory::{PiecewisePolynomial, PolynomialPiece, taylor_pieces};

/// The velocity (per s, len n) the naive approach commands when it jumps from `a` to `b` (len
/// n each) within one control period `dt` (s): `(b − a)/dt`. Shown to be avoided, not used.
///
/// # Errors
/// Lengths that differ, values that are not finite, or a period that is not positive.
pub fn naive_velocity(a: &[f64], b: &[f64], dt: f64) -> Result<Vec<f64>> {
    ensure_len("b", b, a.len())?;
    ensure_finite("a", a)?;
    ensure_finite("b", b)?;
    ensure_duration("dt", dt)?;
    Ok(a.iter().zip(b).map(|(a, b)| (b - a) / dt).collect())
}

/// A straight line from `A` to `B` cut into `steps` sub-distances of one control period each,
/// at constant velocity.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearInterpolation {
    a: Vec<f64>,
    b: Vec<f64>,
    period: f64,
    steps: usize,
}

impl LinearInterpolation {
    /// From `a` to `b` (len n), with per-joint velocity limits `max_velocity` (len n) and the
    /// control period `period` (s): the number of sub-distances is the smallest that keeps every
    /// joint within its limit (at least one), so the duration is a whole number of periods.
    ///
    /// # Errors
    /// Lengths that differ, values that are not finite, limits or period that are not positive,
    /// or more than 10⁹ sub-distances.
    pub fn new(a: &[f64], b: &[f64], max_velocity: &[f64], period: f64) -> Result<Self> {
        let n = a.len();
        for (name, v) in [("a", a), ("b", b), ("max_velocity", max_velocity)] {
            ensure_len(name, v, n)?;
            ensure_finite(name, v)?;
        }
        ensure_positive("max_velocity", max_velocity)?;
        ensure_duration("period", period)?;
        let slowest = (0..n).map(|k| (b[k] - a[k]).abs() / max_velocity[k]).fold(0.0, f64::max);
        // A relative slack so that a duration of exactly k periods is not rounded up to k + 1.
        let steps = (slowest / period * (1.0 - 1e-12)).ceil().max(1.0);
        if steps > 1e9 {
            return Err(crate::Error::NotPositive {
                what: format!("period (too small for a {slowest} s line)"),
                value: period,
            });
        }
        representable(
            LinearInterpolation { a: a.to_vec(), b: b.to_vec(), period, steps: steps as usize },
            "the linear interpolation",
        )
    }

    /// The number of sub-distances.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The `steps + 1` points at the period boundaries, `A` first and `B` last.
    pub fn waypoints(&self) -> Vec<Vec<f64>> {
        (0..=self.steps)
            .map(|i| {
                let s = i as f64 / self.steps as f64;
                self.a.iter().zip(&self.b).map(|(a, b)| a + s * (b - a)).collect()
            })
            .collect()
    }
}

impl Trajectory for LinearInterpolation {
    fn dim(&self) -> usize {
        self.a.len()
    }

    fn duration(&self) -> f64 {
        self.steps as f64 * self.period
    }

    fn continuity(&self) -> Continuity {
        Continuity::C(0)
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        let duration = self.duration();
        let s = clamp_time(t, duration) / duration;
        for k in 0..self.a.len() {
            let d = self.b[k] - self.a[k];
            out.set(k, [self.a[k] + s * d, d / duration, 0.0, 0.0]);
        }
    }
}

impl PiecewisePolynomial for LinearInterpolation {
    fn pieces(&self) -> Vec<PolynomialPiece> {
        taylor_pieces(self, &[0.0, self.duration()])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sub_distances_respect_the_velocity_limit() {
        let line = LinearInterpolation::new(&[0.0, 1.0], &[1.0, -1.0], &[0.5, 2.0], 0.01).unwrap();
        // Joint 0 needs 2 s, joint 1 needs 1 s: 200 periods.
        assert_eq!(line.steps(), 200);
        assert!((line.duration() - 2.0).abs() < 1e-12);
        let s = line.sample(0.7);
        assert!(s.velocity[0].abs() <= 0.5 + 1e-12 && s.velocity[1].abs() <= 2.0);
        let w = line.waypoints();
        assert_eq!(w.len(), 201);
        assert_eq!(w[0], vec![0.0, 1.0]);
        assert_eq!(w[200], vec![1.0, -1.0]);
        // The naive jump asks for 100 rad/s in one 10 ms period.
        assert_eq!(naive_velocity(&[0.0], &[1.0], 0.01).unwrap(), vec![100.0]);
        assert!(naive_velocity(&[0.0], &[1.0], 0.0).is_err());
        assert!(naive_velocity(&[0.0, 1.0], &[1.0], 0.01).is_err());
        assert_eq!(line.continuity(), Continuity::C(0));
    }
}
