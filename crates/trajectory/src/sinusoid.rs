//! Sinusoids per joint, `q_k(t) = c_k + A_k sin(ω_k t + φ_k)`: the reference of the control
//! benchmarks (issue 15's `arm2` runs), smooth with every derivative in closed form.

use nalgebra::DVector;

use crate::error::{Error, Result, ensure_finite};
use crate::trajectory::{Continuity, Sample, Trajectory};

/// `q_k(t) = c_k + A_k sin(ω_k t + φ_k)` on `[0, duration]` (rad or m, rad/s for `ω`, rad for
/// `φ`).
#[derive(Debug, Clone, PartialEq)]
pub struct Sinusoid {
    center: DVector<f64>,
    amplitude: DVector<f64>,
    frequency: DVector<f64>,
    phase: DVector<f64>,
    duration: f64,
}

impl Sinusoid {
    /// The sinusoids with centres `center`, amplitudes `amplitude`, angular frequencies
    /// `frequency` (rad/s) and phases `phase` (rad), one entry per joint, for `duration` (s).
    ///
    /// # Errors
    /// [`Error::Dimension`] for vectors of different lengths (or none), [`Error::NotFinite`]
    /// naming a value, [`Error::NotPositive`] for the duration.
    pub fn new(
        center: &[f64],
        amplitude: &[f64],
        frequency: &[f64],
        phase: &[f64],
        duration: f64,
    ) -> Result<Self> {
        let n = center.len();
        for (what, x) in [
            ("center", center),
            ("amplitude", amplitude),
            ("frequency", frequency),
            ("phase", phase),
        ] {
            if x.len() != n || n == 0 {
                return Err(Error::Dimension {
                    what: what.into(),
                    expected: n.max(1),
                    found: x.len(),
                });
            }
            ensure_finite(what, x)?;
        }
        if !(duration.is_finite() && duration > 0.0) {
            return Err(Error::NotPositive { what: "duration".into(), value: duration });
        }
        // |c| + |A| bounds the position, |A| |ω|^d the d-th derivative: all must be finite for
        // every sample (and the reported maxima up to the jerk) to be.
        const QUANTITIES: [&str; 4] = ["position", "velocity", "acceleration", "jerk"];
        for k in 0..n {
            let (a, w) = (amplitude[k].abs(), frequency[k].abs());
            let bounds = [center[k].abs() + a, a * w, a * w * w, a * w * w * w];
            if let Some(d) = bounds.iter().position(|b| !b.is_finite()) {
                return Err(Error::Overflow {
                    what: format!("the sinusoid: joint {k}'s {}", QUANTITIES[d]),
                    reason: "the values are too large for f64; rescale the units".into(),
                });
            }
        }
        let v = DVector::from_column_slice;
        Ok(Sinusoid {
            center: v(center),
            amplitude: v(amplitude),
            frequency: v(frequency),
            phase: v(phase),
            duration,
        })
    }
}

impl Trajectory for Sinusoid {
    fn dim(&self) -> usize {
        self.center.len()
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn continuity(&self) -> Continuity {
        Continuity::Smooth
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, self.duration) };
        for k in 0..self.dim() {
            let (a, w) = (self.amplitude[k], self.frequency[k]);
            let (s, c) = (w * t + self.phase[k]).sin_cos();
            out.position[k] = self.center[k] + a * s;
            out.velocity[k] = a * w * c;
            out.acceleration[k] = -a * w * w * s;
            out.jerk[k] = -a * w * w * w * c;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_are_those_of_the_sine_and_bad_input_is_named() {
        let s = Sinusoid::new(
            &[0.3, 0.6],
            &[0.8, 0.6],
            &[core::f64::consts::PI, 2.0 * core::f64::consts::PI],
            &[0.0, 0.0],
            6.0,
        )
        .unwrap();
        let (t, h) = (0.37, 1e-6);
        let (a, b, c) = (s.sample(t - h), s.sample(t), s.sample(t + h));
        for k in 0..2 {
            assert!(((c.position[k] - a.position[k]) / (2.0 * h) - b.velocity[k]).abs() < 1e-8);
            assert!(((c.velocity[k] - a.velocity[k]) / (2.0 * h) - b.acceleration[k]).abs() < 1e-7);
        }
        assert!((s.sample(0.0).position[0] - 0.3).abs() < 1e-15);
        assert!(Sinusoid::new(&[0.0], &[1.0, 2.0], &[1.0], &[0.0], 1.0).is_err());
        assert!(Sinusoid::new(&[0.0], &[f64::NAN], &[1.0], &[0.0], 1.0).is_err());
        assert!(Sinusoid::new(&[0.0], &[1.0], &[1.0], &[0.0], 0.0).is_err());
    }
}
