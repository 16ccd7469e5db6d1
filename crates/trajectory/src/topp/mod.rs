//! Time-optimal path parameterisation (beyond the notes): given a geometric path `q(s)` — any
//! path made of polynomial pieces in its parameter `s` that is at least C¹ (a [`CubicSpline`]
//! through waypoints, a Bézier curve, a quintic, …) — the fastest `s(t)` under per-joint
//! velocity, acceleration and (optionally) torque limits, from a given path speed `ṡ` at the start
//! to a given one at the end (zero by default), by reachability analysis in the style of TOPP-RA
//! (Pham and Pham, 2018): a backward pass computes, at each gridpoint, the interval of `x = ṡ²`
//! from which the end can still be reached; a forward pass then takes the largest admissible
//! `u = s̈` at every step.
//!
//! **No overshoot between gridpoints.** TOPP-RA enforces the limits at the gridpoints only, and
//! its output exceeds them in between. Here `u` is constant and `x` linear on each grid interval
//! `[s_i, s_i + Δ]`, so at `σ = s − s_i` the acceleration is `q̈ = A(σ) u + B(σ) x_i` with
//! `A = q′ + 2σ q″`, `B = q″`, and the squared velocity `q̇² = C(σ) x_i + D(σ) u` with `C = q′²`,
//! `D = 2σ q′²` — polynomials in σ (the grid contains the pieces' joins), and for each σ linear in
//! `(x_i, u_i)`. A limit then holds on the whole interval if it holds on a polygon containing the
//! curve `(A(σ), B(σ))`, `σ ∈ [0, Δ]`, and a linear function is extreme at the polygon's corners.
//! The polygon is the curve's chord widened by a box around the deviation from it, the box taken
//! from the deviation's Bernstein coefficients (the convex-hull property: rigorous, no root
//! finding). The box is `O(Δ²)`, so the constraints give away only `O(Δ²)` of the admissible set:
//! at 1000 intervals the durations on the reference paths are within 0.15 % of TOPP-RA's at the
//! same grid (which overshoots) and 0.5 % of its 5000-gridpoint ones (`tests/toppra.rs`). Each
//! stage stays a two-variable linear program.
//!
//! **Torque.** With the robot's inverse dynamics the torque along the path is
//! `τ(s) = a(s) u + b(s) x + c(s)` with `a = M(q) q′`, `b = M(q) q″ + C(q, q′) q′` and `c = g(q)`,
//! each from one RNEA call (`a = RNEA(q, 0, q′) − g`, `b = RNEA(q, q′, q″) − g`). These are not
//! polynomials, so on each interval they are evaluated at both ends, the midpoint and a quarter
//! point, and three terms keep the torque within its limit, all linear in `(x_i, u_i)`: the values
//! at the ends and the midpoint; the excess of the quadratic through them over its node values,
//! at most `|τ₀ − 2τ_m + τ₁| / 8` (its deviation from the chords); and the quadratic's
//! interpolation error `|τ‴| h³/(9√3)` (`h = Δ/2`), with `τ‴` estimated by the third divided
//! difference over the four nodes and taken four times over. The last is an estimate, not a
//! proof — `τ(s)` is not a polynomial — but it is third order in the interval length and
//! overestimates the remainder fourfold: on the reference paths no torque sample exceeds its
//! limit beyond rounding (1e-9 relative) at 100 or 1000 intervals (`tests/toppra.rs`), where the
//! quadratic alone went 1.2e-7 over at 1000.

mod constraints;
mod stage;

use linkwork_description::Model;
use linkwork_dynamics::Data;

use crate::error::{Error, Result, ensure_len, ensure_positive};
use crate::polynomial::Polynomial;
use crate::trajectory::representable;
use crate::trajectory::{Continuity, Sample, Trajectory, clamp_time};
use crate::trajectory::{PiecewisePolynomial, PolynomialPiece};
use constraints::{Geometry, Node, Scratch};
use stage::{Constraints, Interval, controllable, u_range};

#[cfg(doc)]
use crate::CubicSpline;

/// The most grid intervals [`TimeOptimal`] takes (its stage constraints need a few kB each).
pub const MAX_INTERVALS: usize = 100_000;

/// The grid is refined to at least this many intervals per piece of the path (up to
/// [`MAX_INTERVALS`]), whatever [`TimeOptimalOptions::intervals`] asks: a path of many short
/// pieces on a coarse grid is traversed far slower than it can be.
pub const MIN_INTERVALS_PER_PIECE: usize = 8;

/// Joint torque limits for [`TimeOptimal`]: the robot whose inverse dynamics gives the torques
/// (its nq = nv = the path's dimension: revolute and prismatic joints) and the largest `|τ_j|`
/// (N·m or N, len nv; `f64::INFINITY` for no limit).
#[derive(Clone, Copy, Debug)]
pub struct TorqueLimits<'a> {
    /// The robot.
    pub model: &'a Model,
    /// Per joint, the largest `|τ|` (N·m or N).
    pub max_torque: &'a [f64],
}

/// What a [`TimeOptimal`] traversal must respect, and how it starts and ends.
#[derive(Clone, Copy, Debug)]
pub struct TimeOptimalOptions<'a> {
    /// Per joint, the largest `|q̇|` (rad/s or m/s; len = the path's dimension).
    pub max_velocity: &'a [f64],
    /// Per joint, the largest `|q̈|` (rad/s² or m/s²).
    pub max_acceleration: &'a [f64],
    /// Joint torque limits through the robot's inverse dynamics, if any.
    pub torque: Option<TorqueLimits<'a>>,
    /// `ṡ` at the start (path parameter per second, ≥ 0).
    pub start_speed: f64,
    /// `ṡ` at the end (≥ 0).
    pub end_speed: f64,
    /// Grid intervals of uniform length in `s` (the pieces' joins are added to the grid), 1 to
    /// [`MAX_INTERVALS`]; raised to [`MIN_INTERVALS_PER_PIECE`] times the path's pieces when that
    /// is more (see [`TimeOptimal::grid_intervals`] for the grid used).
    pub intervals: usize,
}

impl<'a> TimeOptimalOptions<'a> {
    /// Velocity and acceleration limits, rest to rest, on `intervals` grid intervals.
    pub fn new(max_velocity: &'a [f64], max_acceleration: &'a [f64], intervals: usize) -> Self {
        TimeOptimalOptions {
            max_velocity,
            max_acceleration,
            torque: None,
            start_speed: 0.0,
            end_speed: 0.0,
            intervals,
        }
    }
}

/// The time-optimal traversal of a path: `s(t)` on a grid, and the path.
#[derive(Clone, Debug)]
pub struct TimeOptimal {
    /// The path's pieces in `s`.
    pieces: Vec<PolynomialPiece>,
    /// The pieces' starts and the last end (for lookups).
    breaks: Vec<f64>,
    /// Gridpoints `s_i` (the path parameter).
    grid: Vec<f64>,
    /// `ṡ_i = √x_i` at the gridpoints.
    speed: Vec<f64>,
    /// `u_i = s̈` on `[s_i, s_{i+1}]`.
    control: Vec<f64>,
    /// `t_i` at the gridpoints (s).
    times: Vec<f64>,
}

impl TimeOptimal {
    /// The fastest traversal of `path` from rest to rest with `|q̇_j| ≤ max_velocity[j]` and
    /// `|q̈_j| ≤ max_acceleration[j]` everywhere, on a uniform grid of `intervals` steps of the
    /// path parameter (refined to contain the pieces' joins). See [`TimeOptimal::with_options`].
    ///
    /// # Errors
    /// As [`TimeOptimal::with_options`].
    pub fn new(
        path: &dyn PiecewisePolynomial,
        max_velocity: &[f64],
        max_acceleration: &[f64],
        intervals: usize,
    ) -> Result<Self> {
        Self::with_options(
            path,
            &TimeOptimalOptions::new(max_velocity, max_acceleration, intervals),
        )
    }

    /// The fastest traversal of `path` under `options` (velocity, acceleration and torque limits;
    /// start and end path speeds).
    ///
    /// # Errors
    /// Limits of the wrong length or not positive, a path speed that is negative or not finite,
    /// fewer than one interval, a path that is not C¹ or not finite, a torque model whose
    /// dimensions are not the path's ([`Error::Dimension`]), and a path the limits do not let
    /// traverse — e.g. gravity beyond a torque limit, or an end speed above what the velocity
    /// limits allow ([`Error::NotTraversable`], naming the place on the path).
    pub fn with_options(
        path: &dyn PiecewisePolynomial,
        options: &TimeOptimalOptions<'_>,
    ) -> Result<Self> {
        let n = path.dim();
        ensure_len("max_velocity", options.max_velocity, n)?;
        ensure_len("max_acceleration", options.max_acceleration, n)?;
        ensure_positive("max_velocity", options.max_velocity)?;
        ensure_positive("max_acceleration", options.max_acceleration)?;
        for (what, v) in [("start_speed", options.start_speed), ("end_speed", options.end_speed)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::NotPositive { what: format!("{what} (≥ 0)"), value: v });
            }
        }
        if !(1..=MAX_INTERVALS).contains(&options.intervals) {
            return Err(Error::Sequence {
                what: "intervals".into(),
                reason: format!("need 1 to {MAX_INTERVALS}, got {}", options.intervals),
            });
        }
        if path.continuity() < Continuity::C(1) {
            return Err(Error::Sequence {
                what: "path".into(),
                reason: format!(
                    "is only {}: its velocity would jump; a time-optimal traversal needs C1",
                    path.continuity()
                ),
            });
        }
        if let Some(torque) = &options.torque {
            let model = torque.model;
            if let Some(j) = model.joints().iter().find(|j| j.nq() != j.nv()) {
                return Err(Error::Sequence {
                    what: "max_torque".into(),
                    reason: format!(
                        "the torque model's joint \"{}\" has {} position coordinates for {} velocities (a continuous or floating joint); torque limits need a robot of revolute and prismatic joints, whose path coordinates are its joint values",
                        j.name,
                        j.nq(),
                        j.nv()
                    ),
                });
            }
            if model.nq() != n || model.nv() != n {
                return Err(Error::Dimension {
                    what: "path (for the torque model)".into(),
                    expected: model.nv(),
                    found: n,
                });
            }
            ensure_len("max_torque", torque.max_torque, n)?;
            if let Some(k) = torque.max_torque.iter().position(|t| t.is_nan() || *t <= 0.0) {
                return Err(Error::NotPositive {
                    what: format!("max_torque[{k}]"),
                    value: torque.max_torque[k],
                });
            }
        }
        // Zero-length pieces (a phase of duration 0) carry nothing.
        let pieces: Vec<PolynomialPiece> =
            path.pieces().into_iter().filter(|p| p.end != p.start).collect();
        if pieces.is_empty() {
            return Err(Error::Sequence { what: "path".into(), reason: "has no pieces".into() });
        }
        for (p, piece) in pieces.iter().enumerate() {
            if piece.polynomials.len() != n {
                return Err(Error::Dimension {
                    what: format!("path piece {p}"),
                    expected: n,
                    found: piece.polynomials.len(),
                });
            }
            if !(piece.start.is_finite() && piece.end.is_finite() && piece.end > piece.start) {
                return Err(Error::Sequence {
                    what: "path".into(),
                    reason: format!("piece {p} spans [{}, {}]", piece.start, piece.end),
                });
            }
            for (k, poly) in piece.polynomials.iter().enumerate() {
                if poly.coefficients().iter().any(|c| !c.is_finite()) {
                    return Err(Error::NotFinite {
                        what: format!("path piece {p}, joint {k}"),
                        value: f64::NAN,
                    });
                }
            }
        }
        let mut breaks: Vec<f64> = pieces.iter().map(|p| p.start).collect();
        breaks.push(pieces.last().map_or(0.0, |p| p.end));
        let (s_start, s_end) = (breaks[0], breaks[breaks.len() - 1]);
        let length = s_end - s_start;
        // A grid coarser than the path (5 000 waypoints on 1 000 intervals) would leave whole
        // pieces with one interval and a traversal far slower than the optimum (4 073 s against
        // 2 624 s): each piece gets MIN_INTERVALS_PER_PIECE on average at least.
        let intervals =
            options.intervals.max((MIN_INTERVALS_PER_PIECE * pieces.len()).min(MAX_INTERVALS));
        // The uniform grid merged with the joins (both sorted), near-duplicates dropped.
        let mut grid: Vec<f64> = Vec::with_capacity(intervals + breaks.len());
        let mut joins = breaks.iter().copied().peekable();
        for i in 0..=intervals {
            let s = s_start + length * i as f64 / intervals as f64;
            while let Some(b) = joins.next_if(|&b| b < s) {
                grid.push(b);
            }
            grid.push(s);
        }
        grid.extend(joins);
        grid.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * length.max(1.0));
        let stages = grid.len() - 1;
        let geometry = Geometry::new(&pieces, &breaks);
        let mut scratch = Scratch::default();
        let mut torque = options.torque.map(|t| (t, Data::new(t.model), Node::new(n)));
        let mut constraints = Constraints::default();
        let mut rows = Vec::new();
        for i in 0..stages {
            rows.clear();
            let piece = geometry.piece_for(grid[i], grid[i + 1]);
            geometry.kinematic_rows(
                piece,
                grid[i],
                grid[i + 1],
                options.max_velocity,
                options.max_acceleration,
                &mut scratch,
                &mut rows,
            );
            if let Some((limits, data, node)) = torque.as_mut() {
                geometry.torque_rows(piece, grid[i], grid[i + 1], limits, data, node, &mut rows)?;
            }
            constraints.push(&rows);
        }
        let stage = |i: usize| constraints.stage(i);
        // Backward pass: the controllable x at each gridpoint.
        let x_end = options.end_speed * options.end_speed;
        let mut reach = vec![Interval { lo: x_end, hi: x_end }; stages + 1];
        for i in (0..stages).rev() {
            let delta = grid[i + 1] - grid[i];
            let Some(set) = controllable(stage(i), delta, reach[i + 1]) else {
                let why = if i + 1 == stages && x_end > 0.0 {
                    format!(
                        "the end speed {} cannot be reached within the limits",
                        options.end_speed
                    )
                } else if let Some(why) = torque.as_mut().and_then(|(limits, data, node)| {
                    geometry.gravity_beyond(
                        geometry.piece_for(grid[i], grid[i + 1]),
                        grid[i],
                        limits,
                        data,
                        node,
                    )
                }) {
                    why
                } else {
                    "no path speed there keeps every limit and still reaches the end".to_owned()
                };
                return Err(Error::NotTraversable { parameter: grid[i], reason: why });
            };
            reach[i] = set;
        }
        // Forward pass: the largest u keeping x_{i+1} controllable.
        let mut x = vec![0.0; stages + 1];
        x[0] = options.start_speed * options.start_speed;
        let tolerance = 1e-9 * (1.0 + reach[0].hi);
        if x[0] > reach[0].hi + tolerance || x[0] < reach[0].lo - tolerance {
            return Err(Error::NotTraversable {
                parameter: grid[0],
                reason: format!(
                    "the start speed {} is outside the controllable speeds [{}, {}]",
                    options.start_speed,
                    reach[0].lo.max(0.0).sqrt(),
                    reach[0].hi.sqrt()
                ),
            });
        }
        x[0] = x[0].clamp(reach[0].lo, reach[0].hi);
        let mut control = vec![0.0; stages];
        for i in 0..stages {
            let delta = grid[i + 1] - grid[i];
            let (lo, hi) = u_range(stage(i), delta, x[i], reach[i + 1]);
            let next = (x[i] + 2.0 * delta * hi.max(lo)).clamp(reach[i + 1].lo, reach[i + 1].hi);
            x[i + 1] = next.max(0.0);
            control[i] = (x[i + 1] - x[i]) / (2.0 * delta);
        }
        let speed: Vec<f64> = x.iter().map(|v| v.max(0.0).sqrt()).collect();
        let mut times = vec![0.0];
        for i in 0..stages {
            let sum = speed[i] + speed[i + 1];
            if sum <= 0.0 {
                return Err(Error::NotTraversable {
                    parameter: grid[i],
                    reason: format!(
                        "the path cannot move between s = {} and {}",
                        grid[i],
                        grid[i + 1]
                    ),
                });
            }
            let last = times[i];
            times.push(last + 2.0 * (grid[i + 1] - grid[i]) / sum);
        }
        representable(
            TimeOptimal { pieces, breaks, grid, speed, control, times },
            "the time-optimal motion",
        )
    }

    /// The gridpoints of the path parameter.
    pub fn grid(&self) -> &[f64] {
        &self.grid
    }

    /// The grid intervals used (the uniform grid, refined per [`MIN_INTERVALS_PER_PIECE`], with
    /// the pieces' joins).
    pub fn grid_intervals(&self) -> usize {
        self.grid.len().saturating_sub(1)
    }

    /// `ṡ` at the gridpoints (path parameter per second).
    pub fn path_speed(&self) -> &[f64] {
        &self.speed
    }

    /// `s̈` on each grid interval (path parameter per s²; len = gridpoints − 1).
    pub fn path_acceleration(&self) -> &[f64] {
        &self.control
    }

    /// The times (s) at which the gridpoints are passed.
    pub fn grid_times(&self) -> &[f64] {
        &self.times
    }

    /// The interval of the grid playing at time `t`, and the time since its start.
    fn locate(&self, t: f64) -> (usize, f64) {
        let t = clamp_time(t, self.duration());
        let k = crate::concatenation::piece_at(&self.times, t);
        (k, t - self.times[k])
    }

    /// The path piece holding grid interval `i`.
    fn piece_of_interval(&self, i: usize) -> usize {
        crate::concatenation::piece_at(&self.breaks, 0.5 * (self.grid[i] + self.grid[i + 1]))
    }
}

impl Trajectory for TimeOptimal {
    fn dim(&self) -> usize {
        self.pieces[0].polynomials.len()
    }

    fn duration(&self) -> f64 {
        *self.times.last().unwrap_or(&0.0)
    }

    fn continuity(&self) -> Continuity {
        // s̈ jumps between grid intervals.
        Continuity::C(1)
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        let (i, tau) = self.locate(t);
        let (v0, u) = (self.speed[i], self.control[i]);
        let s = (self.grid[i] + v0 * tau + 0.5 * u * tau * tau).min(self.grid[i + 1]);
        let sd = (v0 + u * tau).max(0.0);
        let piece = &self.pieces[self.piece_of_interval(i)];
        let local = s - piece.start;
        for (k, q) in piece.polynomials.iter().enumerate() {
            let [p, d1, d2, d3] = q.eval_derivatives(local);
            out.set(k, [p, d1 * sd, d1 * u + d2 * sd * sd, d3 * sd * sd * sd + 3.0 * d2 * sd * u]);
        }
    }
}

impl PiecewisePolynomial for TimeOptimal {
    /// Per grid interval and joint, `q(s(τ))`: the path's piece composed with `s(τ) = s_i + ṡ_i τ
    /// + u τ²/2` (degree 6 in τ for a cubic path).
    fn pieces(&self) -> Vec<PolynomialPiece> {
        (0..self.control.len())
            .map(|i| {
                let piece = &self.pieces[self.piece_of_interval(i)];
                let s = Polynomial::new(vec![
                    self.grid[i] - piece.start,
                    self.speed[i],
                    0.5 * self.control[i],
                ]);
                PolynomialPiece {
                    start: self.times[i],
                    end: self.times[i + 1],
                    polynomials: piece.polynomials.iter().map(|q| q.compose(&s)).collect(),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests;
