//! The one abstraction every generator implements: [`Trajectory`], sampled into a [`Sample`] or a
//! [`TimeSeries`].

use nalgebra::{DMatrix, DVector};

use crate::error::{Result, ensure_duration};
use crate::polynomial::Polynomial;

/// How smooth a trajectory is: `C(k)` when the derivatives up to the k-th exist and are
/// continuous over the whole duration (the notes: "smooth" is at least `C(2)`), `Smooth` for a
/// single polynomial piece. Ordered: `C(0) < C(1) < … < Smooth`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Continuity {
    /// The derivatives up to order k are continuous.
    C(u8),
    /// Every derivative is continuous.
    Smooth,
}

impl Continuity {
    /// The highest continuous derivative, `u8::MAX` for `Smooth`.
    pub fn order(self) -> u8 {
        match self {
            Continuity::C(k) => k,
            Continuity::Smooth => u8::MAX,
        }
    }
}

impl core::fmt::Display for Continuity {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Continuity::C(k) => write!(f, "C{k}"),
            Continuity::Smooth => write!(f, "C∞"),
        }
    }
}

/// The state of a trajectory at one time: position (rad or m per joint), velocity (per s),
/// acceleration (per s²) and jerk (per s³), each of len [`Trajectory::dim`].
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Position.
    pub position: DVector<f64>,
    /// First derivative.
    pub velocity: DVector<f64>,
    /// Second derivative.
    pub acceleration: DVector<f64>,
    /// Third derivative (at a jump, the value just after it).
    pub jerk: DVector<f64>,
}

impl Sample {
    /// All zeros, for `dim` coordinates.
    pub fn zeros(dim: usize) -> Self {
        Sample {
            position: DVector::zeros(dim),
            velocity: DVector::zeros(dim),
            acceleration: DVector::zeros(dim),
            jerk: DVector::zeros(dim),
        }
    }

    /// Sets coordinate `k` to `(position, velocity, acceleration, jerk)`.
    #[inline]
    pub fn set(&mut self, k: usize, [p, v, a, j]: [f64; 4]) {
        self.position[k] = p;
        self.velocity[k] = v;
        self.acceleration[k] = a;
        self.jerk[k] = j;
    }
}

/// A motion of `dim` coordinates (joints, or Cartesian components) over `[0, duration]`.
///
/// Times are in seconds from the start. `sample_into` clamps `t` to `[0, duration]` and gives
/// the derivatives there (so a trajectory that ends at rest holds its final position). Where a
/// derivative jumps (a trapezoid's acceleration at a phase switch) the value just after the jump
/// is returned; the [`continuity`](Trajectory::continuity) says which derivatives never jump.
pub trait Trajectory {
    /// Number of coordinates.
    fn dim(&self) -> usize;
    /// Duration (s): positive, or zero for a move that stays where it is.
    fn duration(&self) -> f64;
    /// The continuity class over the whole duration.
    fn continuity(&self) -> Continuity;
    /// The state at time `t` (s, clamped to `[0, duration]`) into `out` (vectors of len `dim`).
    /// Allocates nothing.
    ///
    /// # Panics
    /// If `out`'s vectors do not have len `dim` (a caller bug).
    fn sample_into(&self, t: f64, out: &mut Sample);

    /// The state at time `t` (s), in a new [`Sample`].
    fn sample(&self, t: f64) -> Sample {
        let mut out = Sample::zeros(self.dim());
        self.sample_into(t, &mut out);
        out
    }
}

/// A trajectory sampled at a fixed period: row `i` of each matrix is the state at `times[i]`
/// (one column per coordinate).
#[derive(Clone, Debug, PartialEq)]
pub struct TimeSeries {
    /// Sample times (s): `0, dt, 2dt, …` and the duration itself as the last one.
    pub times: Vec<f64>,
    /// Positions, `times.len() × dim`.
    pub position: DMatrix<f64>,
    /// Velocities, same shape.
    pub velocity: DMatrix<f64>,
    /// Accelerations, same shape.
    pub acceleration: DMatrix<f64>,
    /// Jerks, same shape.
    pub jerk: DMatrix<f64>,
}

/// The most values per quantity (samples × coordinates) [`sample_series`] gives: 2.5 · 10⁷, 800 MB
/// for the four matrices.
pub const MAX_SERIES_VALUES: f64 = 2.5e7;

/// Samples `trajectory` every `dt` seconds from 0, ending with a sample at its duration (which
/// the grid may not hit exactly).
///
/// # Errors
/// [`Error::NotPositive`](crate::Error::NotPositive) if `dt` is not positive and finite;
/// [`Error::TooManySamples`](crate::Error::TooManySamples) if the series would hold more than
/// [`MAX_SERIES_VALUES`] values per quantity (samples × joints).
pub fn sample_series(trajectory: &dyn Trajectory, dt: f64) -> Result<TimeSeries> {
    ensure_duration("dt", dt)?;
    let duration = trajectory.duration();
    let dim = trajectory.dim().max(1) as f64;
    let steps = (duration / dt).floor();
    // Written so that a NaN count (an infinite duration) is refused too.
    let within = (steps + 2.0) * dim <= MAX_SERIES_VALUES;
    if !within {
        // The grid steps plus the final sample: `duration / dt + 2` samples at most.
        return Err(crate::Error::TooManySamples {
            samples: steps + 2.0,
            dimension: trajectory.dim(),
            limit: MAX_SERIES_VALUES,
            min_dt: duration / (MAX_SERIES_VALUES / dim - 2.0),
        });
    }
    let mut times: Vec<f64> = (0..=steps as usize).map(|i| i as f64 * dt).collect();
    if duration - times.last().copied().unwrap_or(0.0) > 1e-12 * duration.max(1.0) {
        times.push(duration);
    } else if let Some(last) = times.last_mut() {
        *last = duration;
    }
    let (n, dim) = (times.len(), trajectory.dim());
    let mut series = TimeSeries {
        position: DMatrix::zeros(n, dim),
        velocity: DMatrix::zeros(n, dim),
        acceleration: DMatrix::zeros(n, dim),
        jerk: DMatrix::zeros(n, dim),
        times,
    };
    let mut s = Sample::zeros(dim);
    for (i, &t) in series.times.iter().enumerate() {
        trajectory.sample_into(t, &mut s);
        series.position.row_mut(i).copy_from(&s.position.transpose());
        series.velocity.row_mut(i).copy_from(&s.velocity.transpose());
        series.acceleration.row_mut(i).copy_from(&s.acceleration.transpose());
        series.jerk.row_mut(i).copy_from(&s.jerk.transpose());
    }
    Ok(series)
}

/// Checks that `trajectory` (named `what` in the error, e.g. `the cubic`) can be evaluated over
/// its whole duration without overflow: its duration is finite, and on each piece every
/// coefficient is finite and so is a bound on |position|, |velocity|, |acceleration| and |jerk|
/// (`Σ_k |c_k| · k!/(k−d)! · h^(k−d)` for derivative d over the piece's length h). The
/// generators call it before they return, so that no NaN or infinity is ever sampled from one.
///
/// # Errors
/// [`Error::Overflow`](crate::Error::Overflow) naming the joint, the quantity and the piece.
pub fn ensure_representable(trajectory: &dyn PiecewisePolynomial, what: &str) -> Result<()> {
    let duration = trajectory.duration();
    let overflow = |part: String| crate::Error::Overflow {
        what: format!("{what}: {part}"),
        reason: "the values or limits are too large, or the duration too short, for f64; \
                 rescale the units or lengthen the motion"
            .into(),
    };
    if !duration.is_finite() {
        return Err(overflow(format!("its duration ({duration} s)")));
    }
    const QUANTITIES: [&str; 4] = ["position", "velocity", "acceleration", "jerk"];
    for (i, piece) in trajectory.pieces().iter().enumerate() {
        let h = (piece.end - piece.start).abs();
        for (k, p) in piece.polynomials.iter().enumerate() {
            let c = p.coefficients();
            for (d, quantity) in QUANTITIES.iter().enumerate() {
                // Σ_{n ≥ d} |c_n| · n!/(n−d)! · h^(n−d), evaluated from the top degree down.
                let mut bound = 0.0_f64;
                for n in (d..c.len()).rev() {
                    let falling: f64 = ((n - d + 1)..=n).map(|m| m as f64).product();
                    bound = bound * h + c[n].abs() * falling;
                }
                if !bound.is_finite() {
                    return Err(overflow(format!(
                        "joint {k}'s {quantity} on piece {i} ([{}, {}] s)",
                        linkwork_geometry::Num(piece.start),
                        linkwork_geometry::Num(piece.end)
                    )));
                }
            }
        }
    }
    Ok(())
}

/// `trajectory` if [`ensure_representable`], for the generators' constructors.
pub(crate) fn representable<T: PiecewisePolynomial>(trajectory: T, what: &str) -> Result<T> {
    ensure_representable(&trajectory, what)?;
    Ok(trajectory)
}

/// Clamps `t` to `[0, duration]` (NaN to 0).
#[inline]
pub(crate) fn clamp_time(t: f64, duration: f64) -> f64 {
    if t > 0.0 { t.min(duration) } else { 0.0 }
}

/// One polynomial piece of a trajectory: on `[start, end]` (s), coordinate k is
/// `polynomials[k]` evaluated at `t − start`.
#[derive(Clone, Debug, PartialEq)]
pub struct PolynomialPiece {
    /// Start time (s).
    pub start: f64,
    /// End time (s).
    pub end: f64,
    /// One polynomial per coordinate, in time from `start`.
    pub polynomials: Vec<Polynomial>,
}

/// A trajectory made of polynomial pieces, which the exact checks of this module read.
pub trait PiecewisePolynomial: Trajectory {
    /// The pieces, in time order, covering `[0, duration]`.
    fn pieces(&self) -> Vec<PolynomialPiece>;
}

/// The pieces of a trajectory whose pieces have degree ≤ 3 between `breaks` (sorted, from 0 to
/// the duration): each cubic is recovered exactly from the state at the piece's midpoint.
pub(crate) fn taylor_pieces(trajectory: &dyn Trajectory, breaks: &[f64]) -> Vec<PolynomialPiece> {
    let n = trajectory.dim();
    let mut s = Sample::zeros(n);
    breaks
        .windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| {
            let (start, end) = (w[0], w[1]);
            let mid = 0.5 * (start + end);
            trajectory.sample_into(mid, &mut s);
            let h = mid - start;
            let polynomials = (0..n)
                .map(|k| {
                    // p(x) around the midpoint, re-expanded around the start: x = h + y.
                    let (p, v, a, j) = (s.position[k], s.velocity[k], s.acceleration[k], s.jerk[k]);
                    Polynomial::new(vec![
                        p - v * h + 0.5 * a * h * h - j * h * h * h / 6.0,
                        v - a * h + 0.5 * j * h * h,
                        0.5 * a - 0.5 * j * h,
                        j / 6.0,
                    ])
                })
                .collect();
            PolynomialPiece { start, end, polynomials }
        })
        .collect()
}
