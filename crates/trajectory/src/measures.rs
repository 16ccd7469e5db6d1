//! Measures of a curve in n dimensions (lecture 6, "factors for time-optimal motion"): arc length
//! `L = ∫ |q̇| dt`, curvature `κ = |dU/ds|` in both of the notes' forms, bending energy
//! `E = ∫ κ² |q̇| dt`, and the total motion time of successive segments.
//!
//! Curvature is a property of the curve in its n-dimensional space: a one-coordinate
//! trajectory moves along a line and has none. For the bend of a single joint's profile, measure
//! its graph `(t, q(t))` as a planar curve.

use crate::error::{Error, Result};
use crate::trajectory::{Sample, Trajectory};

/// The relative tolerance of the adaptive quadratures.
pub const QUADRATURE_TOLERANCE: f64 = 1e-12;

/// Curvature from velocity and acceleration of any dimension (len n each, in units of q per s
/// and per s²), the notes' second form: `κ = √(|q̇|² |q̈|² − (q̇·q̈)²) / |q̇|³`, in 1 per unit of
/// q (1/m for a tool path). `Ok(None)` where the velocity vanishes (the curve has no tangent
/// there).
///
/// # Errors
/// [`Error::Dimension`] if the lengths differ; [`Error::NotFinite`] for NaN or infinities.
pub fn curvature(velocity: &[f64], acceleration: &[f64]) -> Result<Option<f64>> {
    crate::error::ensure_len("acceleration", acceleration, velocity.len())?;
    crate::error::ensure_finite("velocity", velocity)?;
    crate::error::ensure_finite("acceleration", acceleration)?;
    let vv: f64 = velocity.iter().map(|x| x * x).sum();
    if vv == 0.0 {
        return Ok(None);
    }
    let aa: f64 = acceleration.iter().map(|x| x * x).sum();
    let va: f64 = velocity.iter().zip(acceleration).map(|(v, a)| v * a).sum();
    Ok(Some((vv * aa - va * va).max(0.0).sqrt() / (vv * vv.sqrt())))
}

/// Curvature in three dimensions, the notes' first form: `κ = |q̇ × q̈| / |q̇|³` (1 per unit of
/// q). `None` where the velocity vanishes.
pub fn curvature_3d(velocity: &[f64; 3], acceleration: &[f64; 3]) -> Option<f64> {
    let v = nalgebra::Vector3::from(*velocity);
    let a = nalgebra::Vector3::from(*acceleration);
    let speed = v.norm();
    (speed > 0.0).then(|| v.cross(&a).norm() / (speed * speed * speed))
}

/// Arc length of `trajectory` over its duration: `∫₀ᵀ |q̇(t)| dt` (in the units of its
/// coordinates: m for a tool path, rad for joints) by adaptive Simpson quadrature to
/// [`QUADRATURE_TOLERANCE`] (relative).
pub fn arc_length(trajectory: &dyn Trajectory) -> f64 {
    let mut s = Sample::zeros(trajectory.dim());
    integrate(
        &mut |t| {
            trajectory.sample_into(t, &mut s);
            s.velocity.norm()
        },
        0.0,
        trajectory.duration(),
    )
}

/// Bending energy `∫₀ᵀ κ(t)² |q̇(t)| dt = ∫ κ² ds` along the arc length (1 per unit of the
/// coordinates; adaptive quadrature; instants at rest contribute nothing).
pub fn bending_energy(trajectory: &dyn Trajectory) -> f64 {
    let mut s = Sample::zeros(trajectory.dim());
    integrate(
        &mut |t| {
            trajectory.sample_into(t, &mut s);
            // Equal lengths by construction; a non-finite sample contributes nothing.
            let kappa = curvature(s.velocity.as_slice(), s.acceleration.as_slice())
                .ok()
                .flatten()
                .unwrap_or(0.0);
            kappa * kappa * s.velocity.norm()
        },
        0.0,
        trajectory.duration(),
    )
}

/// The notes' total motion time `T = Σ u_j` of successive segments of durations `u_j` (s).
///
/// # Errors
/// [`Error::NotPositive`] naming a duration that is negative or not finite.
pub fn total_motion_time(durations: &[f64]) -> Result<f64> {
    match durations.iter().position(|u| !(u.is_finite() && *u >= 0.0)) {
        Some(j) => Err(Error::NotPositive { what: format!("durations[{j}]"), value: durations[j] }),
        None => Ok(durations.iter().sum()),
    }
}

/// The most integrand evaluations one quadrature spends; past it the remaining panels keep their
/// current estimate (an integrand with rounding noise never meets a tolerance near 1e-12).
const EVALUATION_BUDGET: usize = 400_000;

/// `∫ₐᵇ f` by adaptive Simpson with Richardson extrapolation: relative tolerance
/// [`QUADRATURE_TOLERANCE`] of the first estimate's magnitude, shared among panels in proportion
/// to their width, at most 40 halvings and [`EVALUATION_BUDGET`] evaluations.
fn integrate(f: &mut dyn FnMut(f64) -> f64, a: f64, b: f64) -> f64 {
    if b <= a {
        return 0.0;
    }
    let (fa, fm, fb) = (f(a), f(0.5 * (a + b)), f(b));
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    // Start from a few panels so that a symmetric integrand cannot fool the first estimate.
    let panels = 16;
    let h = (b - a) / panels as f64;
    let mut q = Quadrature {
        f,
        // The local error budget per unit width.
        density: whole.abs().max(f64::MIN_POSITIVE) / (b - a) * QUADRATURE_TOLERANCE,
        budget: EVALUATION_BUDGET,
    };
    let mut total = 0.0;
    for p in 0..panels {
        let (x0, x1) = (a + p as f64 * h, a + (p + 1) as f64 * h);
        let (f0, fm, f1) = ((q.f)(x0), (q.f)(0.5 * (x0 + x1)), (q.f)(x1));
        let estimate = h / 6.0 * (f0 + 4.0 * fm + f1);
        total += q.refine((x0, f0), (0.5 * (x0 + x1), fm), (x1, f1), estimate, 40);
    }
    total
}

struct Quadrature<'a> {
    f: &'a mut dyn FnMut(f64) -> f64,
    density: f64,
    budget: usize,
}

impl Quadrature<'_> {
    fn refine(
        &mut self,
        (a, fa): (f64, f64),
        (m, fm): (f64, f64),
        (b, fb): (f64, f64),
        whole: f64,
        depth: u32,
    ) -> f64 {
        if self.budget < 2 {
            return whole;
        }
        self.budget -= 2;
        let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
        let (flm, frm) = ((self.f)(lm), (self.f)(rm));
        let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
        let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
        let delta = left + right - whole;
        if depth == 0 || delta.abs() <= 15.0 * self.density * (b - a) {
            return left + right + delta / 15.0;
        }
        self.refine((a, fa), (lm, flm), (m, fm), left, depth - 1)
            + self.refine((m, fm), (rm, frm), (b, fb), right, depth - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::Continuity;

    /// The notes' circle `c(t) = [r cos t, r sin t]`, `t ∈ [0, 2π]`.
    struct Circle(f64);

    impl Trajectory for Circle {
        fn dim(&self) -> usize {
            2
        }
        fn duration(&self) -> f64 {
            2.0 * std::f64::consts::PI
        }
        fn continuity(&self) -> Continuity {
            Continuity::Smooth
        }
        fn sample_into(&self, t: f64, out: &mut Sample) {
            let (s, c) = t.sin_cos();
            let r = self.0;
            out.set(0, [r * c, -r * s, -r * c, r * s]);
            out.set(1, [r * s, r * c, -r * s, -r * c]);
        }
    }

    #[test]
    fn the_notes_circle() {
        for r in [0.5, 1.0, 3.0] {
            let circle = Circle(r);
            let l = arc_length(&circle);
            assert!((l - 2.0 * std::f64::consts::PI * r).abs() < 1e-9, "L = {l}");
            for t in [0.0, 0.4, 2.0, 5.5] {
                let s = circle.sample(t);
                let k =
                    curvature(s.velocity.as_slice(), s.acceleration.as_slice()).unwrap().unwrap();
                assert!((k - 1.0 / r).abs() < 1e-12);
                let v3 = [s.velocity[0], s.velocity[1], 0.0];
                let a3 = [s.acceleration[0], s.acceleration[1], 0.0];
                assert!((curvature_3d(&v3, &a3).unwrap() - 1.0 / r).abs() < 1e-12);
            }
            // E = ∫ κ² ds = (1/r²) · 2πr.
            let e = bending_energy(&circle);
            assert!((e - 2.0 * std::f64::consts::PI / r).abs() < 1e-9, "E = {e}");
        }
    }

    #[test]
    fn straight_lines_have_no_curvature_and_rest_has_no_tangent() {
        let line = crate::linear::LinearInterpolation::new(
            &[0.0, 0.0, 0.0],
            &[3.0, 4.0, 0.0],
            &[1.0; 3],
            0.01,
        )
        .unwrap();
        assert!((arc_length(&line) - 5.0).abs() < 1e-9);
        assert_eq!(bending_energy(&line), 0.0);
        assert_eq!(curvature(&[0.0, 0.0], &[1.0, 0.0]).unwrap(), None);
        assert!(curvature(&[1.0, 0.0], &[1.0]).is_err());
        assert!(curvature(&[1.0, f64::NAN], &[1.0, 0.0]).is_err());
        assert_eq!(total_motion_time(&[0.5, 1.25, 2.0]).unwrap(), 3.75);
        assert!(total_motion_time(&[0.5, -1.0]).is_err());
    }
}
