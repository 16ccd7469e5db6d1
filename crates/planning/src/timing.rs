//! From a planned path to a motion in time (lecture 12 to lectures 6–7): the planner's polyline
//! gets a parabolic blend at each corner (a quadratic Bézier curve tangent to both segments),
//! and linkwork-trajectory's [`TimeOptimal`] traverses it as fast as per-joint velocity and
//! acceleration limits allow.
//!
//! **The motion never leaves what was checked.** A blend cuts its corner, through space the
//! planner never checked; so every blend is checked before it is used, as chords at most half
//! a check step ([`Problem::step`]) from the curve, each chord a motion of the problem. A blend
//! that fails is halved (up to [`MAX_SHRINKS`] times) and, if it still fails, dropped: the motion
//! then stops at that corner (rest to rest), where the polyline's own segments, already checked
//! by the planner, are followed exactly. A path of straight segments is C⁰ only; a blended one
//! is C¹, which the time-optimal parameterisation needs.

use linkwork_trajectory::{
    Concatenation, Continuity, PiecewisePolynomial, Polynomial, PolynomialPiece, Sample,
    TimeOptimal, Trajectory,
};

use crate::error::{Error, Result, check_finite};
use crate::space::{Problem, StateValidity};

/// How often a blend that collides is halved before the motion stops at its corner instead.
pub const MAX_SHRINKS: u32 = 12;

/// Limits and blending of [`time_parameterize`].
#[derive(Debug, Clone, PartialEq)]
pub struct TimingOptions {
    /// Largest `|q̇_j|` (units of coordinate j per second; len = the problem's dimension).
    pub max_velocity: Vec<f64>,
    /// Largest `|q̈_j|` (units per second²; len = the problem's dimension).
    pub max_acceleration: Vec<f64>,
    /// Largest distance of a blend from its corner (the problem's units); `f64::INFINITY` lets
    /// blends grow until they reach halfway along each segment; 0 stops at every corner.
    pub max_deviation: f64,
    /// Grid intervals of the time-optimal parameterisation per stretch between stops.
    pub intervals: usize,
}

impl TimingOptions {
    /// Velocity and acceleration limits, blends as large as the segments allow, 1000 grid
    /// intervals.
    pub fn new(max_velocity: Vec<f64>, max_acceleration: Vec<f64>) -> Self {
        TimingOptions {
            max_velocity,
            max_acceleration,
            max_deviation: f64::INFINITY,
            intervals: 1000,
        }
    }
}

/// A timed path: the motion, and how its corners were taken.
#[derive(Debug)]
pub struct TimedPath {
    /// The motion from the path's first state to its last, at rest at both ends (and at every
    /// corner without a blend). Positions in the problem's units, time in seconds.
    pub trajectory: Concatenation,
    /// Corners taken by a blend.
    pub blends: usize,
    /// Blends that had to be made smaller than the limits allowed, to stay valid.
    pub shrunk: usize,
    /// Corners where the motion stops (no valid blend).
    pub stops: usize,
}

/// Times `path` (e.g. a [`Plan`](crate::Plan)'s, valid for `problem`) under `options`: see the
/// [module documentation](self).
///
/// # Errors
/// [`Error::Dimension`] for limits or states of the wrong length, [`Error::NotFinite`] for a
/// state or limit that is not finite, [`Error::Invalid`] for limits that are not positive, a
/// path with fewer than two distinct states, or a failure of the parameterisation (its message).
pub fn time_parameterize<V: StateValidity>(
    problem: &Problem<V>,
    path: &[Vec<f64>],
    options: &TimingOptions,
) -> Result<TimedPath> {
    let n = problem.dimension();
    for (what, limit) in
        [("max_velocity", &options.max_velocity), ("max_acceleration", &options.max_acceleration)]
    {
        if limit.len() != n {
            return Err(Error::Dimension { what: what.into(), expected: n, found: limit.len() });
        }
        check_finite(what, limit)?;
        if let Some(j) = limit.iter().position(|&x| x <= 0.0) {
            return Err(Error::Invalid {
                what: format!("{what}[{j}]"),
                reason: format!("must be positive, got {}", limit[j]),
            });
        }
    }
    if options.max_deviation.is_nan() || options.max_deviation < 0.0 {
        return Err(Error::Invalid {
            what: "max_deviation".into(),
            reason: format!("must be ≥ 0, got {}", options.max_deviation),
        });
    }
    for (i, q) in path.iter().enumerate() {
        if q.len() != n {
            return Err(Error::Dimension {
                what: format!("path[{i}]"),
                expected: n,
                found: q.len(),
            });
        }
        check_finite(&format!("path[{i}]"), q)?;
    }
    let corners = corners(path);
    if corners.len() < 2 {
        return Err(Error::Invalid {
            what: "path".into(),
            reason: "needs at least two distinct states".into(),
        });
    }
    let m = corners.len();
    // Blend sizes d (distance from the corner to where the blend meets each segment).
    let mut sizes = vec![0.0; m];
    let (mut blends, mut shrunk, mut stops) = (0, 0, 0);
    let mut scratch = vec![0.0; n];
    for i in 1..m - 1 {
        let (a, la) = unit(&corners[i - 1], &corners[i]);
        let (b, lb) = unit(&corners[i], &corners[i + 1]);
        let turn = a.iter().zip(&b).map(|(x, y)| (y - x) * (y - x)).sum::<f64>().sqrt();
        // The blend's farthest point from the corner is its midpoint, d·|b − a|/4 away.
        let mut d = (0.5 * la).min(0.5 * lb).min(4.0 * options.max_deviation / turn);
        let mut tries = 0;
        while d > 0.0 && !blend_valid(problem, &corners[i], &a, &b, d, turn, &mut scratch) {
            tries += 1;
            d = if tries > MAX_SHRINKS { 0.0 } else { 0.5 * d };
        }
        if d > 0.0 {
            blends += 1;
            shrunk += usize::from(tries > 0);
        } else {
            stops += 1;
        }
        sizes[i] = d;
    }
    let mut stretches: Vec<Box<dyn Trajectory + Send + Sync>> = Vec::new();
    let mut pieces = Vec::new();
    let mut s = 0.0;
    for j in 0..m - 1 {
        let (dir, length) = unit(&corners[j], &corners[j + 1]);
        let (d0, d1) = (sizes[j], sizes[j + 1]);
        let line = length - d0 - d1;
        if line > 0.0 {
            let start: Vec<f64> = corners[j].iter().zip(&dir).map(|(q, u)| q + d0 * u).collect();
            let polynomials =
                start.iter().zip(&dir).map(|(&p, &u)| Polynomial::new(vec![p, u])).collect();
            pieces.push(PolynomialPiece { start: s, end: s + line, polynomials });
            s += line;
        }
        if j + 1 == m - 1 || d1 == 0.0 {
            let stretch = BlendedPath::new(n, std::mem::take(&mut pieces), s);
            let timed = TimeOptimal::new(
                &stretch,
                &options.max_velocity,
                &options.max_acceleration,
                options.intervals,
            )
            .map_err(|e| Error::Invalid {
                what: "time parameterisation".into(),
                reason: e.to_string(),
            })?;
            stretches.push(Box::new(timed));
            s = 0.0;
        } else {
            let (next, _) = unit(&corners[j + 1], &corners[j + 2]);
            // B(u) = P0 + a·u + (b − a)/(4d)·u², u ∈ [0, 2d]: |B′| = 1 at both ends (C¹).
            let polynomials = (0..n)
                .map(|k| {
                    Polynomial::new(vec![
                        corners[j + 1][k] - d1 * dir[k],
                        dir[k],
                        (next[k] - dir[k]) / (4.0 * d1),
                    ])
                })
                .collect();
            pieces.push(PolynomialPiece { start: s, end: s + 2.0 * d1, polynomials });
            s += 2.0 * d1;
        }
    }
    let tolerance = 1e-9 * problem.bounds().diagonal().max(1.0);
    let trajectory = Concatenation::new(stretches, tolerance).map_err(|e| Error::Invalid {
        what: "time parameterisation".into(),
        reason: e.to_string(),
    })?;
    Ok(TimedPath { trajectory, blends, shrunk, stops })
}

/// The path without repeated states and without interior states on a straight line.
fn corners(path: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(path.len());
    for q in path {
        if out.last().is_some_and(|p| p == q) {
            continue;
        }
        if out.len() >= 2 {
            let (a, _) = unit(&out[out.len() - 2], &out[out.len() - 1]);
            let (b, _) = unit(&out[out.len() - 1], q);
            let dot: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            if dot > 1.0 - 1e-12 {
                out.pop();
            }
        }
        out.push(q.clone());
    }
    out
}

/// The unit direction from `a` to `b` and the distance.
fn unit(a: &[f64], b: &[f64]) -> (Vec<f64>, f64) {
    let length = a.iter().zip(b).map(|(x, y)| (y - x) * (y - x)).sum::<f64>().sqrt();
    (a.iter().zip(b).map(|(x, y)| (y - x) / length).collect(), length)
}

/// Whether the blend of size `d` at `corner` (incoming unit `a`, outgoing `b`, `turn = |b − a|`)
/// is valid: as chords within half a check step of the curve, each a motion of `problem`.
fn blend_valid<V: StateValidity>(
    problem: &Problem<V>,
    corner: &[f64],
    a: &[f64],
    b: &[f64],
    d: f64,
    turn: f64,
    scratch: &mut [f64],
) -> bool {
    // A chord over Δτ = 1/k of B(τ) (τ ∈ [0, 1]) is within |B″|/(8k²) = d·turn/(4k²) of it.
    let chords = (d * turn / (2.0 * problem.step())).sqrt().ceil().clamp(1.0, 1e6) as usize;
    let point = |tau: f64| -> Vec<f64> {
        let u = 2.0 * d * tau;
        (0..corner.len())
            .map(|k| corner[k] - d * a[k] + a[k] * u + (b[k] - a[k]) / (4.0 * d) * u * u)
            .collect()
    };
    let mut checks = 0;
    let mut from = point(0.0);
    if !problem.state_valid(&from) {
        return false;
    }
    for i in 1..=chords {
        let to = point(i as f64 / chords as f64);
        if !problem.motion_valid(&from, &to, scratch, &mut checks) {
            return false;
        }
        from = to;
    }
    true
}

/// A geometric path of polynomial pieces in its parameter `s` (lines and blends), for
/// [`TimeOptimal`].
#[derive(Debug)]
struct BlendedPath {
    dim: usize,
    pieces: Vec<PolynomialPiece>,
    length: f64,
}

impl BlendedPath {
    fn new(dim: usize, pieces: Vec<PolynomialPiece>, length: f64) -> Self {
        BlendedPath { dim, pieces, length }
    }
}

impl Trajectory for BlendedPath {
    fn dim(&self) -> usize {
        self.dim
    }

    fn duration(&self) -> f64 {
        self.length
    }

    fn continuity(&self) -> Continuity {
        Continuity::C(1)
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        let t = t.clamp(0.0, self.length);
        let i = self.pieces.partition_point(|p| p.end < t).min(self.pieces.len().saturating_sub(1));
        if let Some(piece) = self.pieces.get(i) {
            for (k, p) in piece.polynomials.iter().enumerate() {
                out.set(k, p.eval_derivatives(t - piece.start));
            }
        }
    }
}

impl PiecewisePolynomial for BlendedPath {
    fn pieces(&self) -> Vec<PolynomialPiece> {
        self.pieces.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::{AxisBox, BoxWorld};

    fn world(obstacle: Option<AxisBox>, start: [f64; 2], goal: [f64; 2]) -> Problem<BoxWorld> {
        let bounds = AxisBox::new("bounds", vec![0.0, 0.0], vec![10.0, 10.0]).unwrap();
        let mut w = BoxWorld::new(2);
        if let Some(o) = obstacle {
            w = w.with_obstacle("block", o).unwrap();
        }
        Problem::new(bounds, w, start.to_vec(), goal.to_vec(), crate::DEFAULT_RESOLUTION).unwrap()
    }

    /// Distance of `q` to the polyline `path`.
    fn off_path(path: &[Vec<f64>], q: &[f64]) -> f64 {
        path.windows(2)
            .map(|w| {
                let (u, l) = unit(&w[0], &w[1]);
                let t = (0..2).map(|k| (q[k] - w[0][k]) * u[k]).sum::<f64>().clamp(0.0, l);
                (0..2).map(|k| (q[k] - w[0][k] - t * u[k]).powi(2)).sum::<f64>().sqrt()
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Samples every 1 ms: limits, validity, distance to the path; returns the largest distance.
    fn check(problem: &Problem<BoxWorld>, path: &[Vec<f64>], timed: &TimedPath) -> f64 {
        let tr = &timed.trajectory;
        let (vmax, amax) = ([1.0, 2.0], [3.0, 1.5]);
        let steps = (tr.duration() / 1e-3).ceil() as usize;
        assert!(steps > 100, "{steps}");
        let mut worst: f64 = 0.0;
        let mut s = Sample::zeros(2);
        for i in 0..=steps {
            tr.sample_into(i as f64 * tr.duration() / steps as f64, &mut s);
            let q = [s.position[0], s.position[1]];
            assert!(q.iter().all(|x| x.is_finite()));
            assert!(problem.state_valid(&q), "sample {i} at {q:?} is not valid");
            for k in 0..2 {
                assert!(s.velocity[k].abs() <= vmax[k] * (1.0 + 1e-6), "v{k} = {}", s.velocity[k]);
                assert!(s.acceleration[k].abs() <= amax[k] * (1.0 + 1e-6));
            }
            worst = worst.max(off_path(path, &q));
        }
        let (first, last) = (tr.sample(0.0), tr.sample(tr.duration()));
        let (a, b) = (&path[0], &path[path.len() - 1]);
        for (k, (qa, qb)) in a.iter().zip(b).enumerate() {
            assert!((first.position[k] - qa).abs() < 1e-9);
            assert!((last.position[k] - qb).abs() < 1e-9);
            assert!(first.velocity[k].abs() < 1e-9 && last.velocity[k].abs() < 1e-6);
        }
        worst
    }

    #[test]
    fn blends_are_faster_than_stopping_and_stay_within_their_deviation() {
        let problem = world(None, [1.0, 1.0], [9.0, 9.0]);
        let path = vec![vec![1.0, 1.0], vec![9.0, 1.0], vec![9.0, 5.0], vec![9.0, 9.0]];
        let mut options = TimingOptions::new(vec![1.0, 2.0], vec![3.0, 1.5]);
        options.max_deviation = 0.5;
        let blended = time_parameterize(&problem, &path, &options).unwrap();
        // The collinear state (9, 5) is no corner: one corner, blended.
        assert_eq!((blended.blends, blended.stops, blended.shrunk), (1, 0, 0));
        // The blend's midpoint is 0.5 from the right-angled corner, 0.5/√2 from both segments.
        let deviation = check(&problem, &path, &blended);
        assert!((deviation - 0.5 / 2f64.sqrt()).abs() < 1e-3, "{deviation}");
        options.max_deviation = 0.0;
        let stopping = time_parameterize(&problem, &path, &options).unwrap();
        assert_eq!((stopping.blends, stopping.stops), (0, 1));
        assert!(check(&problem, &path, &stopping) < 1e-9);
        let (tb, ts) = (blended.trajectory.duration(), stopping.trajectory.duration());
        assert!(tb < ts - 0.3, "blended {tb} s, stopping {ts} s");
    }

    #[test]
    fn a_blend_that_would_cut_through_an_obstacle_shrinks_or_stops() {
        // The path goes up beside the block's left face and turns right over its top, around its
        // corner (5, 5) with a margin of 0.01: the blend's side of the corner is the block's.
        let block = AxisBox::new("block", vec![5.0, 0.0], vec![10.0, 5.0]).unwrap();
        let problem = world(Some(block), [4.0, 1.0], [9.0, 5.01]);
        let path = vec![vec![4.0, 1.0], vec![4.99, 5.01], vec![9.0, 5.01]];
        assert!(problem.path_valid(&path));
        let timed =
            time_parameterize(&problem, &path, &TimingOptions::new(vec![1.0, 2.0], vec![3.0, 1.5]))
                .unwrap();
        assert_eq!(timed.blends + timed.stops, 1);
        // The full-size blend (halfway along both segments) would cut deep into the block.
        assert!(timed.shrunk == 1 || timed.stops == 1);
        // Not through the block: every sample of the motion is valid.
        check(&problem, &path, &timed);
    }

    #[test]
    fn bad_limits_and_paths_are_refused() {
        let problem = world(None, [1.0, 1.0], [9.0, 9.0]);
        let path = vec![vec![1.0, 1.0], vec![9.0, 9.0]];
        let ok = TimingOptions::new(vec![1.0, 1.0], vec![1.0, 1.0]);
        assert!(time_parameterize(&problem, &path, &ok).is_ok());
        let mut o = ok.clone();
        o.max_velocity = vec![1.0];
        assert!(matches!(time_parameterize(&problem, &path, &o), Err(Error::Dimension { .. })));
        o.max_velocity = vec![1.0, f64::NAN];
        assert!(matches!(time_parameterize(&problem, &path, &o), Err(Error::NotFinite { .. })));
        o.max_velocity = vec![1.0, 0.0];
        let e = time_parameterize(&problem, &path, &o).unwrap_err().to_string();
        assert!(e.contains("max_velocity[1]"), "{e}");
        let mut o = ok.clone();
        o.max_deviation = f64::NAN;
        assert!(time_parameterize(&problem, &path, &o).is_err());
        let one = vec![vec![1.0, 1.0], vec![1.0, 1.0]];
        let e = time_parameterize(&problem, &one, &ok).unwrap_err().to_string();
        assert!(e.contains("two distinct"), "{e}");
        let nan = vec![vec![1.0, 1.0], vec![f64::NAN, 1.0]];
        assert!(matches!(time_parameterize(&problem, &nan, &ok), Err(Error::NotFinite { .. })));
    }
}
