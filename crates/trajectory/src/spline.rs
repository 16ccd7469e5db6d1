//! Cubic polynomials through waypoints (lecture 6): one cubic per segment, the velocity at each
//! waypoint given, chosen by the notes' heuristic, or solved for so that the acceleration is
//! continuous too (a tridiagonal system per coordinate).

use crate::error::{Error, Result, ensure_finite};
use crate::polynomial::{Polynomial, cubic_hermite};
use crate::trajectory::representable;
use crate::trajectory::{Continuity, Sample, Trajectory, clamp_time};
use crate::trajectory::{PiecewisePolynomial, PolynomialPiece};

/// How the velocities at the waypoints are chosen.
#[derive(Clone, Debug, PartialEq)]
pub enum WaypointVelocities {
    /// Given for every waypoint: `velocities[i]` (len n) at waypoint `i`.
    Given(Vec<Vec<f64>>),
    /// The notes' heuristic: zero at an interior waypoint where the motion of a coordinate turns
    /// back (the slopes of the adjacent segments change sign), else the mean of the two slopes;
    /// `start` and `end` (len n) at the ends.
    Heuristic {
        /// Velocity at the first waypoint.
        start: Vec<f64>,
        /// Velocity at the last waypoint.
        end: Vec<f64>,
    },
    /// Chosen so that the acceleration is continuous at the interior waypoints (the clamped
    /// cubic spline, class C2), with `start` and `end` velocities at the ends.
    ContinuousAcceleration {
        /// Velocity at the first waypoint.
        start: Vec<f64>,
        /// Velocity at the last waypoint.
        end: Vec<f64>,
    },
}

impl WaypointVelocities {
    /// [`Heuristic`](Self::Heuristic) from and to rest, for `n` coordinates.
    pub fn heuristic_at_rest(n: usize) -> Self {
        WaypointVelocities::Heuristic { start: vec![0.0; n], end: vec![0.0; n] }
    }

    /// [`ContinuousAcceleration`](Self::ContinuousAcceleration) from and to rest.
    pub fn continuous_at_rest(n: usize) -> Self {
        WaypointVelocities::ContinuousAcceleration { start: vec![0.0; n], end: vec![0.0; n] }
    }
}

/// A cubic per segment through waypoints `q_i` at times `t_i`, velocity continuous (class C1;
/// C2 with [`WaypointVelocities::ContinuousAcceleration`]).
#[derive(Clone, Debug, PartialEq)]
pub struct CubicSpline {
    times: Vec<f64>,
    /// `segments[s][k]`: coordinate k on segment s, in time from the segment's start.
    segments: Vec<Vec<Polynomial>>,
    velocities: Vec<Vec<f64>>,
    continuity: Continuity,
}

impl CubicSpline {
    /// Through `waypoints` (at least two, each len n) at `times` (s, strictly increasing, one
    /// per waypoint). The trajectory's own time starts at 0 at the first waypoint: `times` are
    /// shifted by `times[0]`.
    ///
    /// # Errors
    /// [`Error::Sequence`] for fewer than two waypoints, times that do not increase strictly or
    /// a count that differs from the waypoints'; [`Error::Dimension`] for a waypoint or velocity
    /// of the wrong length; [`Error::NotFinite`] naming the value.
    pub fn new(
        waypoints: &[Vec<f64>],
        times: &[f64],
        velocities: WaypointVelocities,
    ) -> Result<Self> {
        let m = waypoints.len();
        if m < 2 {
            return Err(Error::Sequence {
                what: "waypoints".into(),
                reason: format!("need at least two, got {m}"),
            });
        }
        if times.len() != m {
            return Err(Error::Sequence {
                what: "times".into(),
                reason: format!("{} times for {m} waypoints", times.len()),
            });
        }
        ensure_finite("times", times)?;
        if let Some(i) = (1..m).find(|&i| times[i] <= times[i - 1]) {
            return Err(Error::Sequence {
                what: "times".into(),
                reason: format!(
                    "must increase: times[{i}] = {} after times[{}] = {}",
                    times[i],
                    i - 1,
                    times[i - 1]
                ),
            });
        }
        let n = waypoints[0].len();
        for (i, w) in waypoints.iter().enumerate() {
            crate::error::ensure_len(&format!("waypoints[{i}]"), w, n)?;
            ensure_finite(&format!("waypoints[{i}]"), w)?;
        }
        let h: Vec<f64> = (0..m - 1).map(|i| times[i + 1] - times[i]).collect();
        let slope = |i: usize, k: usize| (waypoints[i + 1][k] - waypoints[i][k]) / h[i];
        let check_end = |what: &str, v: &[f64]| -> Result<()> {
            crate::error::ensure_len(what, v, n)?;
            ensure_finite(what, v)
        };
        let (velocities, continuity) = match &velocities {
            WaypointVelocities::Given(v) => {
                if v.len() != m {
                    return Err(Error::Sequence {
                        what: "velocities".into(),
                        reason: format!("{} velocities for {m} waypoints", v.len()),
                    });
                }
                for (i, vi) in v.iter().enumerate() {
                    check_end(&format!("velocities[{i}]"), vi)?;
                }
                (v.clone(), Continuity::C(1))
            }
            WaypointVelocities::Heuristic { start, end } => {
                check_end("start velocity", start)?;
                check_end("end velocity", end)?;
                let mut v = vec![start.clone()];
                for i in 1..m - 1 {
                    v.push(
                        (0..n)
                            .map(|k| {
                                let (before, after) = (slope(i - 1, k), slope(i, k));
                                if before * after <= 0.0 { 0.0 } else { 0.5 * (before + after) }
                            })
                            .collect(),
                    );
                }
                v.push(end.clone());
                (v, Continuity::C(1))
            }
            WaypointVelocities::ContinuousAcceleration { start, end } => {
                check_end("start velocity", start)?;
                check_end("end velocity", end)?;
                let mut v = vec![start.clone(); m];
                v[m - 1] = end.clone();
                for k in 0..n {
                    let solved = continuous_velocities(&h, &|i| slope(i, k), start[k], end[k]);
                    for (i, x) in solved.into_iter().enumerate() {
                        v[i + 1][k] = x;
                    }
                }
                (v, Continuity::C(2))
            }
        };
        let segments = (0..m - 1)
            .map(|s| {
                (0..n)
                    .map(|k| {
                        let (v0, v1) = (velocities[s][k], velocities[s + 1][k]);
                        cubic_hermite(waypoints[s][k], waypoints[s + 1][k], v0, v1, h[s])
                    })
                    .collect()
            })
            .collect();
        let t0 = times[0];
        representable(
            CubicSpline {
                times: times.iter().map(|t| t - t0).collect(),
                segments,
                velocities,
                continuity,
            },
            "the spline",
        )
    }

    /// The velocity (len n) at each waypoint.
    pub fn waypoint_velocities(&self) -> &[Vec<f64>] {
        &self.velocities
    }

    /// The waypoint times (s), shifted to start at 0.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The cubic of coordinate `k` on segment `s`, in time from the segment's start.
    ///
    /// # Panics
    /// If `s` or `k` is out of range.
    pub fn polynomial(&self, s: usize, k: usize) -> &Polynomial {
        &self.segments[s][k]
    }
}

/// The interior velocities `v_1 … v_{m−2}` of the clamped cubic spline with segment durations `h`
/// and slopes `slope(i)`: continuity of acceleration at waypoint i gives
/// `h_i v_{i−1} + 2 (h_{i−1} + h_i) v_i + h_{i−1} v_{i+1} = 3 (h_i s_{i−1} + h_{i−1} s_i)`,
/// a diagonally dominant tridiagonal system solved by the Thomas algorithm.
fn continuous_velocities(h: &[f64], slope: &dyn Fn(usize) -> f64, v0: f64, vn: f64) -> Vec<f64> {
    let m = h.len() + 1;
    let unknowns = m - 2;
    if unknowns == 0 {
        return Vec::new();
    }
    let (mut diag, mut upper, mut rhs) =
        (vec![0.0; unknowns], vec![0.0; unknowns], vec![0.0; unknowns]);
    let mut lower = vec![0.0; unknowns];
    for r in 0..unknowns {
        let i = r + 1;
        lower[r] = h[i];
        diag[r] = 2.0 * (h[i - 1] + h[i]);
        upper[r] = h[i - 1];
        rhs[r] = 3.0 * (h[i] * slope(i - 1) + h[i - 1] * slope(i));
    }
    rhs[0] -= lower[0] * v0;
    rhs[unknowns - 1] -= upper[unknowns - 1] * vn;
    // Forward elimination, then back substitution.
    for r in 1..unknowns {
        let w = lower[r] / diag[r - 1];
        diag[r] -= w * upper[r - 1];
        rhs[r] -= w * rhs[r - 1];
    }
    let mut x = vec![0.0; unknowns];
    x[unknowns - 1] = rhs[unknowns - 1] / diag[unknowns - 1];
    for r in (0..unknowns - 1).rev() {
        x[r] = (rhs[r] - upper[r] * x[r + 1]) / diag[r];
    }
    x
}

impl Trajectory for CubicSpline {
    fn dim(&self) -> usize {
        self.segments[0].len()
    }

    fn duration(&self) -> f64 {
        *self.times.last().unwrap_or(&0.0)
    }

    fn continuity(&self) -> Continuity {
        self.continuity
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        let t = clamp_time(t, self.duration());
        let s = crate::concatenation::piece_at(&self.times, t);
        let local = t - self.times[s];
        for (k, p) in self.segments[s].iter().enumerate() {
            out.set(k, p.eval_derivatives(local));
        }
    }
}

impl PiecewisePolynomial for CubicSpline {
    fn pieces(&self) -> Vec<PolynomialPiece> {
        let t = self.times();
        (0..t.len() - 1)
            .map(|s| PolynomialPiece {
                start: t[s],
                end: t[s + 1],
                polynomials: (0..self.dim()).map(|k| self.polynomial(s, k).clone()).collect(),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn waypoints() -> (Vec<Vec<f64>>, Vec<f64>) {
        (
            vec![vec![0.0, 1.0], vec![1.0, 0.5], vec![0.5, 0.0], vec![2.0, 0.2], vec![2.5, 1.0]],
            vec![0.0, 1.0, 2.5, 3.0, 4.2],
        )
    }

    #[test]
    fn passes_through_the_waypoints_with_the_chosen_velocities() {
        let (w, t) = waypoints();
        for choice in [
            WaypointVelocities::heuristic_at_rest(2),
            WaypointVelocities::continuous_at_rest(2),
            WaypointVelocities::Given(vec![vec![0.1, -0.2]; 5]),
        ] {
            let s = CubicSpline::new(&w, &t, choice.clone()).unwrap();
            for (i, ti) in t.iter().enumerate() {
                let x = s.sample(*ti);
                for k in 0..2 {
                    assert!((x.position[k] - w[i][k]).abs() < 1e-12, "{choice:?} waypoint {i}");
                    let v = s.waypoint_velocities()[i][k];
                    assert!((x.velocity[k] - v).abs() < 1e-12);
                    // The velocity is continuous: the earlier segment ends with it too.
                    if i > 0 {
                        let before = s.sample(ti - 1e-9);
                        assert!((before.velocity[k] - v).abs() < 1e-6);
                    }
                }
            }
        }
        // The heuristic: w[1][0] is a peak of coordinate 0 (up then down): zero velocity there.
        let s = CubicSpline::new(&w, &t, WaypointVelocities::heuristic_at_rest(2)).unwrap();
        assert_eq!(s.waypoint_velocities()[1][0], 0.0);
        // Coordinate 0 rises on both sides of waypoint 3: the mean of the slopes.
        let mean = 0.5 * ((2.0 - 0.5) / 0.5 + (2.5 - 2.0) / 1.2);
        assert!((s.waypoint_velocities()[3][0] - mean).abs() < 1e-15);
    }

    #[test]
    fn continuous_acceleration_makes_the_spline_c2() {
        let (w, t) = waypoints();
        let s = CubicSpline::new(&w, &t, WaypointVelocities::continuous_at_rest(2)).unwrap();
        assert_eq!(s.continuity(), Continuity::C(2));
        for i in 1..t.len() - 1 {
            let (before, after) = (s.polynomial(i - 1, 1), s.polynomial(i, 1));
            let a_before = before.eval_derivatives(t[i] - t[i - 1])[2];
            let a_after = after.eval_derivatives(0.0)[2];
            assert!((a_before - a_after).abs() < 1e-12, "waypoint {i}: {a_before} vs {a_after}");
        }
        let heuristic = CubicSpline::new(&w, &t, WaypointVelocities::heuristic_at_rest(2)).unwrap();
        assert_eq!(heuristic.continuity(), Continuity::C(1));
    }

    #[test]
    fn bad_times_and_waypoints_are_typed_errors() {
        let (w, _) = waypoints();
        let v = WaypointVelocities::heuristic_at_rest(2);
        let err = CubicSpline::new(&w, &[0.0, 1.0, 1.0, 2.0, 3.0], v.clone()).unwrap_err();
        assert!(
            matches!(&err, Error::Sequence { reason, .. } if reason.contains("times[2]")),
            "{err}"
        );
        assert!(CubicSpline::new(&w[..1], &[0.0], v.clone()).is_err());
        let mut bad = w.clone();
        bad[2][1] = f64::INFINITY;
        let err = CubicSpline::new(&bad, &[0.0, 1.0, 2.0, 3.0, 4.0], v).unwrap_err();
        assert!(
            matches!(&err, Error::NotFinite { what, .. } if what == "waypoints[2][1]"),
            "{err}"
        );
    }
}
