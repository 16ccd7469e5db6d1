//! Trapezoidal velocity profiles (lecture 6): accelerate at the limit, cruise at the velocity
//! limit, decelerate — or a triangle when the distance is too short to reach it — per joint, and
//! synchronised across joints to the slowest one, either in time (all joints arrive together) or
//! in phase (the motion is a straight line in joint space).
//!
//! A profile has three phases: a ramp from the start velocity `v₀` to a cruise velocity `v_c` at
//! `±a_max`, a cruise, and a ramp from `v_c` to the end velocity `v₁`. Start and end velocities
//! need not be zero (as long as `|v₀|, |v₁| ≤ v_max`), which lets profiles be chained.
//! Velocity is continuous, acceleration jumps at the phase switches: class
//! [`Continuity::C`]`(1)` — the jerk is unbounded there, which is what the notes' jerk-limited
//! profiles remove.

use crate::error::{Error, Result, ensure_finite, ensure_len, ensure_positive};
use crate::trajectory::representable;
use crate::trajectory::{Continuity, Sample, Trajectory, clamp_time};
use crate::trajectory::{PiecewisePolynomial, PolynomialPiece, taylor_pieces};

/// One coordinate's trapezoidal (or triangular) profile from `q₀` with velocity `v₀`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trapezoid {
    q0: f64,
    v0: f64,
    /// Durations (s) of the ramp, the cruise and the final ramp.
    t1: f64,
    t2: f64,
    t3: f64,
    /// Accelerations of the two ramps (signed) and the cruise velocity.
    a1: f64,
    vc: f64,
    a3: f64,
}

/// Distance covered with the three phases for cruise velocity `vc` in total time `t`, and the
/// cruise time (negative when the ramps alone take longer than `t`).
fn distance(v0: f64, v1: f64, vc: f64, a: f64, t: f64) -> (f64, f64) {
    let (t1, t3) = ((vc - v0).abs() / a, (v1 - vc).abs() / a);
    let t2 = t - t1 - t3;
    (0.5 * (v0 + vc) * t1 + vc * t2 + 0.5 * (vc + v1) * t3, t2)
}

impl Trapezoid {
    fn from_cruise(q0: f64, v0: f64, v1: f64, vc: f64, t2: f64, a: f64) -> Self {
        let signed = |from: f64, to: f64| {
            if to > from {
                a
            } else if to < from {
                -a
            } else {
                0.0
            }
        };
        Trapezoid {
            q0,
            v0,
            t1: (vc - v0).abs() / a,
            t2: t2.max(0.0),
            t3: (v1 - vc).abs() / a,
            a1: signed(v0, vc),
            vc,
            a3: signed(vc, v1),
        }
    }

    /// The time-optimal profile from `q0` (rad or m; velocity `v0`, per s) to `q1` (velocity
    /// `v1`) with `|v| ≤ v_max` (per s), `|a| ≤ a_max` (per s²). From rest to rest it is the notes' trapezoid, of duration
    /// `D/v_max + v_max/a_max` for a distance `D ≥ v_max²/a_max`, and otherwise the triangle of
    /// duration `2√(D/a_max)`.
    ///
    /// # Errors
    /// Values that are not finite, limits that are not positive, or `|v₀|` or `|v₁|` above
    /// `v_max` ([`Error::Infeasible`], joint 0; [`TrapezoidMove`] names the joint).
    pub fn new(q0: f64, q1: f64, v0: f64, v1: f64, v_max: f64, a_max: f64) -> Result<Self> {
        check_scalar(q0, q1, v0, v1, v_max, a_max)?;
        Self::time_optimal(q0, q1, v0, v1, v_max, a_max).map_err(|r| infeasible(0, r))
    }

    fn time_optimal(
        q0: f64,
        q1: f64,
        v0: f64,
        v1: f64,
        v_max: f64,
        a: f64,
    ) -> core::result::Result<Self, String> {
        within_limit(v0, v1, v_max)?;
        let d = q1 - q0;
        // Candidate peaks: above both boundary velocities (`sign = 1`) or below both (mirrored).
        let mut best: Option<(f64, Trapezoid)> = None;
        for sign in [1.0, -1.0] {
            let (d, v0s, v1s) = (sign * d, sign * v0, sign * v1);
            // Ramps to the limit and back, cruising in between if the distance allows.
            let ramps = (2.0 * v_max * v_max - v0s * v0s - v1s * v1s) / (2.0 * a);
            let (vc, t2) = if ramps <= d {
                (v_max, (d - ramps) / v_max)
            } else {
                let squared = a * d + 0.5 * (v0s * v0s + v1s * v1s);
                if squared < 0.0 {
                    continue;
                }
                let peak = squared.sqrt();
                if peak < v0s.max(v1s) {
                    continue;
                }
                (peak, 0.0)
            };
            let p = Trapezoid::from_cruise(q0, v0, v1, sign * vc, t2, a);
            let t = p.duration();
            if best.is_none_or(|(b, _)| t < b) {
                best = Some((t, p));
            }
        }
        best.map(|(_, p)| p).ok_or_else(|| format!("no profile reaches {q1} from {q0}"))
    }

    /// The profile from `q0` (velocity `v0`) to `q1` (velocity `v1`) that takes exactly
    /// `duration` s within the limits: the three phases with the cruise velocity lowered (found by
    /// bisection: the distance grows monotonically with it). This is how a joint is slowed to
    /// arrive with the slowest one.
    ///
    /// # Errors
    /// As [`new`](Self::new), and [`Error::Infeasible`] if no such profile exists (a duration
    /// below the time-optimal one, or boundary velocities that force overshoot).
    pub fn with_duration(
        (q0, q1): (f64, f64),
        (v0, v1): (f64, f64),
        (v_max, a_max): (f64, f64),
        duration: f64,
    ) -> Result<Self> {
        check_scalar(q0, q1, v0, v1, v_max, a_max)?;
        crate::error::ensure_duration("duration", duration)?;
        Self::stretched(q0, q1, v0, v1, v_max, a_max, duration).map_err(|r| infeasible(0, r))
    }

    fn stretched(
        q0: f64,
        q1: f64,
        v0: f64,
        v1: f64,
        v_max: f64,
        a: f64,
        t: f64,
    ) -> core::result::Result<Self, String> {
        within_limit(v0, v1, v_max)?;
        // Cruise velocities whose ramps fit in t: |vc − v0| + |v1 − vc| ≤ a t.
        let (lo_v, hi_v) = (v0.min(v1), v0.max(v1));
        if hi_v - lo_v > a * t {
            return Err(format!("{t} s is too short to change velocity from {v0} to {v1}"));
        }
        let slack = 0.5 * (a * t - (hi_v - lo_v));
        let (mut lo, mut hi) = ((lo_v - slack).max(-v_max), (hi_v + slack).min(v_max));
        let d = q1 - q0;
        let (d_lo, d_hi) = (distance(v0, v1, lo, a, t).0, distance(v0, v1, hi, a, t).0);
        let tolerance = 1e-12 * (d.abs() + v_max * t);
        if d < d_lo - tolerance || d > d_hi + tolerance {
            return Err(format!(
                "in {t} s the reachable displacement is [{d_lo}, {d_hi}], not {d}"
            ));
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if distance(v0, v1, mid, a, t).0 < d {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let mut vc = 0.5 * (lo + hi);
        if vc.abs() < 1e-12 * v_max {
            // A joint that stays put (or turns around in place) cruises at rest.
            vc = 0.0;
        }
        let (covered, t2) = distance(v0, v1, vc, a, t);
        let mut p = Trapezoid::from_cruise(q0, v0, v1, vc, t2, a);
        // Absorb the last rounding of the distance into the cruise, so the end is exact; the
        // correction is a few ulps of the duration.
        if vc != 0.0 {
            let corrected = p.t2 + (d - covered) / vc;
            if (corrected - p.t2).abs() <= 1e-9 * t {
                p.t2 = corrected.max(0.0);
            }
        }
        Ok(p)
    }

    /// `(position, velocity, acceleration, jerk)` at `t` (s, clamped to the duration). At a
    /// phase switch the acceleration is the next phase's (at the end, the last phase's); the jerk
    /// is zero inside the phases (it is a Dirac pulse at the switches).
    pub fn eval(&self, t: f64) -> [f64; 4] {
        let t = clamp_time(t, self.duration());
        let (t1, t2, t3) = (self.t1, self.t2, self.t3);
        if t < t1 {
            return [
                self.q0 + self.v0 * t + 0.5 * self.a1 * t * t,
                self.v0 + self.a1 * t,
                self.a1,
                0.0,
            ];
        }
        let q1 = self.q0 + self.v0 * t1 + 0.5 * self.a1 * t1 * t1;
        if t < t1 + t2 || t3 == 0.0 {
            let s = (t - t1).min(t2);
            let a = if t3 == 0.0 && t2 == 0.0 { self.a1 } else { 0.0 };
            return [q1 + self.vc * s, self.vc, a, 0.0];
        }
        let s = (t - t1 - t2).min(t3);
        let q2 = q1 + self.vc * t2;
        [q2 + self.vc * s + 0.5 * self.a3 * s * s, self.vc + self.a3 * s, self.a3, 0.0]
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.t1 + self.t2 + self.t3
    }

    /// Durations (s) of the first ramp, the cruise and the last ramp.
    pub fn phases(&self) -> [f64; 3] {
        [self.t1, self.t2, self.t3]
    }

    /// The cruise velocity (the peak of a triangle).
    pub fn cruise_velocity(&self) -> f64 {
        self.vc
    }

    /// The profile scaled by `factor` about its start: `q₀ + factor · (q(t) − q₀)` (phase
    /// synchronisation scales one unit profile per joint).
    fn scaled(&self, q0: f64, factor: f64) -> Trapezoid {
        Trapezoid {
            q0,
            v0: factor * self.v0,
            t1: self.t1,
            t2: self.t2,
            t3: self.t3,
            a1: factor * self.a1,
            vc: factor * self.vc,
            a3: factor * self.a3,
        }
    }
}

impl Trajectory for Trapezoid {
    fn dim(&self) -> usize {
        1
    }

    fn duration(&self) -> f64 {
        Trapezoid::duration(self)
    }

    fn continuity(&self) -> Continuity {
        Continuity::C(1)
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        out.set(0, self.eval(t));
    }
}

/// Both boundary velocities within `±v_max`, else the reason.
fn within_limit(v0: f64, v1: f64, v_max: f64) -> core::result::Result<(), String> {
    if v0.abs() > v_max || v1.abs() > v_max {
        return Err(format!("boundary velocities {v0} and {v1} must be within the limit {v_max}"));
    }
    Ok(())
}

fn check_scalar(q0: f64, q1: f64, v0: f64, v1: f64, v_max: f64, a_max: f64) -> Result<()> {
    ensure_finite("q", &[q0, q1])?;
    ensure_finite("v", &[v0, v1])?;
    ensure_positive("max_velocity", &[v_max])?;
    ensure_positive("max_acceleration", &[a_max])
}

fn infeasible(joint: usize, reason: String) -> Error {
    Error::Infeasible { joint, reason }
}

/// How the joints of a multi-joint move are coordinated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Synchronization {
    /// Each joint moves as fast as it can and stops when it arrives (the notes' problem: the
    /// joints finish at different times and the path is no straight line).
    None,
    /// Every joint is slowed to finish with the slowest one.
    Time,
    /// One profile shape for all joints, scaled per joint: the motion is a straight line in
    /// joint space, as fast as the most limiting joint allows.
    Phase,
}

/// A trapezoidal move of several joints from `q₀` to `q₁` (each of len n, rad or m), with
/// per-joint limits, boundary velocities and a [`Synchronization`].
#[derive(Clone, Debug, PartialEq)]
pub struct TrapezoidMove {
    profiles: Vec<Trapezoid>,
    duration: f64,
}

impl TrapezoidMove {
    /// From rest at `q0` to rest at `q1` (len n each) under `max_velocity` and
    /// `max_acceleration` (len n, positive).
    ///
    /// # Errors
    /// Lengths that differ, values that are not finite, limits that are not positive.
    pub fn rest_to_rest(
        q0: &[f64],
        q1: &[f64],
        max_velocity: &[f64],
        max_acceleration: &[f64],
        sync: Synchronization,
    ) -> Result<Self> {
        let zeros = vec![0.0; q0.len()];
        Self::new((q0, &zeros), (q1, &zeros), max_velocity, max_acceleration, sync)
    }

    /// From `q0` with velocity `v0` to `q1` with velocity `v1` (len n each).
    ///
    /// With [`Synchronization::Phase`] the boundary velocities must lie along `q1 − q0` with the
    /// same ratio for every joint (else the motion cannot stay on the line); with
    /// [`Synchronization::None`] the end velocities must be zero (a joint that arrives early
    /// stops there).
    ///
    /// # Errors
    /// Lengths that differ, values that are not finite, limits that are not positive;
    /// [`Error::Infeasible`] naming the joint whose boundary velocity exceeds its limit or breaks
    /// the conditions above.
    pub fn new(
        (q0, v0): (&[f64], &[f64]),
        (q1, v1): (&[f64], &[f64]),
        max_velocity: &[f64],
        max_acceleration: &[f64],
        sync: Synchronization,
    ) -> Result<Self> {
        let n = q0.len();
        for (name, v) in [
            ("q0", q0),
            ("q1", q1),
            ("v0", v0),
            ("v1", v1),
            ("max_velocity", max_velocity),
            ("max_acceleration", max_acceleration),
        ] {
            ensure_len(name, v, n)?;
            ensure_finite(name, v)?;
        }
        ensure_positive("max_velocity", max_velocity)?;
        ensure_positive("max_acceleration", max_acceleration)?;
        let (vm, am) = (max_velocity, max_acceleration);
        let optimal = |k: usize| {
            Trapezoid::time_optimal(q0[k], q1[k], v0[k], v1[k], vm[k], am[k])
                .map_err(|r| infeasible(k, r))
        };
        let profiles: Vec<Trapezoid> = match sync {
            Synchronization::None => {
                if let Some(k) = v1.iter().position(|v| *v != 0.0) {
                    return Err(infeasible(
                        k,
                        format!("end velocity {} needs synchronised joints", v1[k]),
                    ));
                }
                (0..n).map(optimal).collect::<Result<_>>()?
            }
            Synchronization::Time => {
                let fastest: Vec<Trapezoid> = (0..n).map(optimal).collect::<Result<_>>()?;
                let t = fastest.iter().map(Trapezoid::duration).fold(0.0, f64::max);
                (0..n)
                    .map(|k| {
                        if fastest[k].duration() == t || t == 0.0 {
                            Ok(fastest[k])
                        } else {
                            Trapezoid::stretched(q0[k], q1[k], v0[k], v1[k], vm[k], am[k], t)
                                .map_err(|r| infeasible(k, r))
                        }
                    })
                    .collect::<Result<_>>()?
            }
            Synchronization::Phase => phase_profiles(q0, q1, v0, v1, vm, am)?,
        };
        let duration = profiles.iter().map(Trapezoid::duration).fold(0.0, f64::max);
        representable(TrapezoidMove { profiles, duration }, "the trapezoid move")
    }

    /// The profile of joint `k`.
    ///
    /// # Panics
    /// If `k` is out of range.
    pub fn profile(&self, k: usize) -> &Trapezoid {
        &self.profiles[k]
    }
}

/// One unit profile `s: 0 → 1` under the tightest scaled limits, scaled per joint.
fn phase_profiles(
    q0: &[f64],
    q1: &[f64],
    v0: &[f64],
    v1: &[f64],
    vm: &[f64],
    am: &[f64],
) -> Result<Vec<Trapezoid>> {
    let n = q0.len();
    let moving: Vec<usize> = (0..n).filter(|&k| q1[k] != q0[k]).collect();
    let Some(&first) = moving.first() else {
        // Nothing moves: every joint holds (boundary velocities must then be zero).
        if let Some(k) = (0..n).find(|&k| v0[k] != 0.0 || v1[k] != 0.0) {
            return Err(infeasible(k, "moves with no displacement to follow".into()));
        }
        return Ok((0..n)
            .map(|k| Trapezoid {
                q0: q0[k],
                v0: 0.0,
                t1: 0.0,
                t2: 0.0,
                t3: 0.0,
                a1: 0.0,
                vc: 0.0,
                a3: 0.0,
            })
            .collect());
    };
    let delta = |k: usize| q1[k] - q0[k];
    let (s0, s1) = (v0[first] / delta(first), v1[first] / delta(first));
    for k in 0..n {
        let (e0, e1) = (s0 * delta(k), s1 * delta(k));
        let tol = 1e-12 * (1.0 + v0[k].abs().max(v1[k].abs()));
        if (v0[k] - e0).abs() > tol || (v1[k] - e1).abs() > tol {
            return Err(infeasible(
                k,
                format!(
                    "boundary velocities ({}, {}) do not lie along the line (expected ({e0}, {e1}))",
                    v0[k], v1[k]
                ),
            ));
        }
    }
    let s_vmax = moving.iter().map(|&k| vm[k] / delta(k).abs()).fold(f64::INFINITY, f64::min);
    let s_amax = moving.iter().map(|&k| am[k] / delta(k).abs()).fold(f64::INFINITY, f64::min);
    let unit = Trapezoid::time_optimal(0.0, 1.0, s0, s1, s_vmax, s_amax).map_err(|r| {
        let k = moving.iter().copied().find(|&k| (v0[k] / vm[k]).abs() > 1.0).unwrap_or(first);
        infeasible(k, r)
    })?;
    Ok((0..n).map(|k| unit.scaled(q0[k], delta(k))).collect())
}

impl Trajectory for TrapezoidMove {
    fn dim(&self) -> usize {
        self.profiles.len()
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn continuity(&self) -> Continuity {
        Continuity::C(1)
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        for (k, p) in self.profiles.iter().enumerate() {
            out.set(k, p.eval(t));
        }
    }
}

fn trapezoid_breaks(profiles: &[&Trapezoid], duration: f64) -> Vec<f64> {
    let mut breaks = vec![0.0, duration];
    for p in profiles {
        let [t1, t2, _] = p.phases();
        breaks.extend([t1, t1 + t2, p.duration()].into_iter().filter(|&t| t > 0.0 && t < duration));
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    breaks
}

impl PiecewisePolynomial for Trapezoid {
    fn pieces(&self) -> Vec<PolynomialPiece> {
        taylor_pieces(self, &trapezoid_breaks(&[self], self.duration()))
    }
}

impl PiecewisePolynomial for TrapezoidMove {
    fn pieces(&self) -> Vec<PolynomialPiece> {
        let profiles: Vec<&Trapezoid> = (0..self.dim()).map(|k| self.profile(k)).collect();
        taylor_pieces(self, &trapezoid_breaks(&profiles, self.duration()))
    }
}
