//! Jerk-limited motion (lecture 6's S-curves and beyond): time-optimal, time-synchronised
//! motion of several joints from any state (position, velocity, acceleration) to any target
//! state under velocity, acceleration and jerk limits. From rest to rest each joint's profile is
//! the seven-phase S-curve (jerk up, constant acceleration, jerk down, cruise, and the mirror).
//!
//! The profiles come from `rsruckig`, a pure-Rust port of Ruckig (Berscheid and Kröger, RSS 2021),
//! which linkwork wraps rather than re-derives: its durations are tested against the `ruckig`
//! Python package's (`tests/ruckig.rs`). Inputs are checked here first, so bad input is a typed
//! [`Error`] naming the joint, and a target Ruckig cannot reach becomes [`Error::Infeasible`].

use rsruckig::prelude::{
    InputParameter, Ruckig, Synchronization as RuckigSync, ThrowErrorHandler,
    Trajectory as Profiles,
};

use crate::error::{Error, Result, ensure_finite, ensure_len, ensure_positive};
use crate::trajectory::representable;
use crate::trajectory::{Continuity, Sample, Trajectory};
use crate::trajectory::{PiecewisePolynomial, PolynomialPiece};
use crate::trapezoid::Synchronization;

/// A kinematic state of n joints: position (rad or m), velocity (per s), acceleration (per s²),
/// each len n.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Position.
    pub position: Vec<f64>,
    /// Velocity.
    pub velocity: Vec<f64>,
    /// Acceleration.
    pub acceleration: Vec<f64>,
}

impl State {
    /// At rest at `position`.
    pub fn at_rest(position: &[f64]) -> Self {
        State {
            position: position.to_vec(),
            velocity: vec![0.0; position.len()],
            acceleration: vec![0.0; position.len()],
        }
    }
}

/// Per-joint limits of a jerk-limited motion (each len n, positive): `|v| ≤ velocity`,
/// `|a| ≤ acceleration`, `|j| ≤ jerk`.
#[derive(Clone, Debug, PartialEq)]
pub struct JerkLimits {
    /// Maximum |velocity|.
    pub velocity: Vec<f64>,
    /// Maximum |acceleration|.
    pub acceleration: Vec<f64>,
    /// Maximum |jerk|.
    pub jerk: Vec<f64>,
}

/// Ruckig's error as ours: [`Error::Infeasible`] naming the joint where its message names a
/// degree of freedom (without the input dump it appends), else [`Error::Sequence`].
fn ruckig_failure(error: &rsruckig::prelude::RuckigError, limits: &JerkLimits) -> Error {
    let message = error.to_string();
    let message = message.split(" input:").next().unwrap_or(&message).trim_end_matches(',');
    let joint = ["DoF ", "dof: "].iter().find_map(|key| {
        let rest = &message[message.find(key)? + key.len()..];
        let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
        digits.parse::<usize>().ok()
    });
    let reason = if message.contains("Calculator error") {
        // Ruckig's root finding fails on limits far from 1; say which and what to do.
        let all = limits.velocity.iter().chain(&limits.acceleration).chain(&limits.jerk);
        let (lo, hi) = all.fold((f64::INFINITY, 0.0_f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        format!(
            "Ruckig's profile calculation failed; the limits span {} to {}, and limits far \
             from 1 (beyond about 1e-6 … 1e9) are outside its numerics: rescale the units",
            linkwork_geometry::Num(lo),
            linkwork_geometry::Num(hi)
        )
    } else {
        format!("no jerk-limited motion reaches the target ({message})")
    };
    match joint {
        Some(joint) => Error::Infeasible { joint, reason },
        None => Error::Sequence { what: "jerk-limited motion".into(), reason },
    }
}

/// A Ruckig instance and its input, kept per thread (see [`JerkLimited::new`]).
struct Planner {
    dofs: usize,
    ruckig: Ruckig<0, ThrowErrorHandler>,
    input: InputParameter<0>,
}

thread_local! {
    static PLANNER: core::cell::RefCell<Option<Planner>> = const { core::cell::RefCell::new(None) };
}

/// A time-optimal jerk-limited motion between two states, class `C(2)` (jerk piecewise
/// constant).
pub struct JerkLimited {
    profiles: Profiles<0>,
    dim: usize,
    /// The synchronisation achieved (phase sync falls back to time sync where it cannot hold).
    synchronization: Synchronization,
}

impl core::fmt::Debug for JerkLimited {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("JerkLimited")
            .field("dim", &self.dim)
            .field("duration", &self.profiles.get_duration())
            .finish()
    }
}

impl JerkLimited {
    /// The fastest motion from `start` to `target` within `limits`. With
    /// [`Synchronization::Time`] every joint arrives at the slowest joint's time (Ruckig's
    /// default), with [`Synchronization::Phase`] the joints also stay in phase where the states
    /// allow it (a straight line between states at rest; Ruckig falls back to time
    /// synchronisation otherwise), with [`Synchronization::None`] each joint is time-optimal on
    /// its own.
    ///
    /// A start velocity beyond its limit is allowed: the motion first brakes into the limits
    /// (Ruckig's behaviour), so it exceeds the limit only until then.
    ///
    /// # Errors
    /// Lengths that differ, values that are not finite, limits that are not positive; a target
    /// velocity, or a start or target acceleration, beyond its limit, or a target state that
    /// cannot be reached within the limits (e.g. one that must have come from beyond the velocity
    /// limit): [`Error::Infeasible`] naming the joint ([`Error::Sequence`] when Ruckig's failure
    /// names none).
    pub fn new(
        start: &State,
        target: &State,
        limits: &JerkLimits,
        sync: Synchronization,
    ) -> Result<Self> {
        let n = start.position.len();
        for (name, v) in [
            ("start position", &start.position),
            ("start velocity", &start.velocity),
            ("start acceleration", &start.acceleration),
            ("target position", &target.position),
            ("target velocity", &target.velocity),
            ("target acceleration", &target.acceleration),
            ("max_velocity", &limits.velocity),
            ("max_acceleration", &limits.acceleration),
            ("max_jerk", &limits.jerk),
        ] {
            ensure_len(name, v, n)?;
            ensure_finite(name, v)?;
        }
        ensure_positive("max_velocity", &limits.velocity)?;
        ensure_positive("max_acceleration", &limits.acceleration)?;
        ensure_positive("max_jerk", &limits.jerk)?;
        for k in 0..n {
            let (v, a) = (limits.velocity[k], limits.acceleration[k]);
            for (what, value, limit) in [
                ("target velocity", target.velocity[k], v),
                ("start acceleration", start.acceleration[k], a),
                ("target acceleration", target.acceleration[k], a),
            ] {
                if value.abs() > limit {
                    return Err(Error::Infeasible {
                        joint: k,
                        reason: format!("{what} {value} exceeds its limit {limit}"),
                    });
                }
            }
        }
        if n == 0 {
            return Err(Error::Dimension { what: "start position".into(), expected: 1, found: 0 });
        }
        let requested = sync;
        let sync = match sync {
            Synchronization::None => RuckigSync::None,
            Synchronization::Time => RuckigSync::Time,
            Synchronization::Phase => RuckigSync::Phase,
        };
        let mut profiles = Profiles::<0>::new(Some(n));
        PLANNER.with_borrow_mut(|slot| {
            // One Ruckig instance and input per thread, rebuilt when the number of joints
            // changes: building them is a sixth of a 7-DoF solve.
            if slot.as_ref().is_some_and(|p| p.dofs != n) {
                *slot = None;
            }
            let planner = slot.get_or_insert_with(|| Planner {
                dofs: n,
                ruckig: Ruckig::new(Some(n), 0.001),
                input: InputParameter::new(Some(n)),
            });
            let input = &mut planner.input;
            for k in 0..n {
                input.current_position[k] = start.position[k];
                input.current_velocity[k] = start.velocity[k];
                input.current_acceleration[k] = start.acceleration[k];
                input.target_position[k] = target.position[k];
                input.target_velocity[k] = target.velocity[k];
                input.target_acceleration[k] = target.acceleration[k];
                input.max_velocity[k] = limits.velocity[k];
                input.max_acceleration[k] = limits.acceleration[k];
                input.max_jerk[k] = limits.jerk[k];
            }
            input.synchronization = sync;
            planner
                .ruckig
                .calculate(&planner.input, &mut profiles)
                .map_err(|e| ruckig_failure(&e, limits))
        })?;
        let mut motion = JerkLimited { profiles, dim: n, synchronization: requested };
        if requested == Synchronization::Phase && !motion.in_phase() {
            motion.synchronization = Synchronization::Time;
        }
        representable(motion, "the jerk-limited motion")
    }

    /// From rest at `q0` to rest at `q1`: per joint the seven-phase S-curve, synchronised.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn rest_to_rest(
        q0: &[f64],
        q1: &[f64],
        limits: &JerkLimits,
        sync: Synchronization,
    ) -> Result<Self> {
        Self::new(&State::at_rest(q0), &State::at_rest(q1), limits, sync)
    }

    /// The synchronisation the motion has: the one asked for, except that
    /// [`Synchronization::Phase`] becomes [`Synchronization::Time`] when the joints cannot stay
    /// in phase (states not on one straight line in joint space, as from rest to rest; Ruckig
    /// then synchronises the arrival time only). Callers that asked for phase sync should say
    /// so when it did not hold.
    pub fn synchronization(&self) -> Synchronization {
        self.synchronization
    }

    /// Whether every moving joint has the same phase durations (phase synchronised).
    fn in_phase(&self) -> bool {
        let Some(profiles) = self.profiles.get_profiles().first() else { return true };
        let tolerance = 1e-9 * self.duration().max(1.0);
        let moving: Vec<&[f64; 7]> = profiles
            .iter()
            .filter(|p| p.t.iter().any(|&t| t > tolerance) && p.p.first() != p.p.last())
            .map(|p| &p.t)
            .collect();
        moving.windows(2).all(|w| w[0].iter().zip(w[1]).all(|(a, b)| (a - b).abs() <= tolerance))
    }

    /// Per joint, the durations (s) of its seven phases, after any braking phase Ruckig adds
    /// when the start state is beyond the limits' reach; `None` for a joint index ≥ the
    /// dimension.
    pub fn phases(&self, joint: usize) -> Option<[f64; 7]> {
        self.profiles.get_profiles().first()?.get(joint).map(|p| p.t)
    }
}

impl Trajectory for JerkLimited {
    fn dim(&self) -> usize {
        self.dim
    }

    fn duration(&self) -> f64 {
        self.profiles.get_duration()
    }

    fn continuity(&self) -> Continuity {
        Continuity::C(2)
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        let t = crate::trajectory::clamp_time(t, self.duration());
        let mut section = 0;
        self.profiles.state_to_integrate_from(t, &mut section, |k, dt, p, v, a, j| {
            let position = p + dt * (v + dt * (0.5 * a + dt * j / 6.0));
            out.set(k, [position, v + dt * (a + 0.5 * dt * j), a + dt * j, j]);
        });
    }
}

impl PiecewisePolynomial for JerkLimited {
    /// Cubic pieces between every joint's phase switches (its braking phases, then its seven
    /// phases).
    fn pieces(&self) -> Vec<PolynomialPiece> {
        let duration = self.duration();
        let mut breaks = vec![0.0, duration];
        let profiles = &self.profiles.get_profiles()[0];
        for k in 0..self.dim {
            let p = &profiles[k];
            let brake = p.brake.duration;
            if brake > 0.0 {
                breaks.push(p.brake.t[0]);
            }
            breaks.extend(p.t_sum.iter().map(|t| brake + t));
            breaks.push(brake);
        }
        breaks.retain(|&t| t >= 0.0 && t <= duration);
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        crate::trajectory::taylor_pieces(self, &breaks)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limits::{Limits, first_violation, max_abs_derivative};

    fn limits(n: usize) -> JerkLimits {
        JerkLimits { velocity: vec![1.0; n], acceleration: vec![2.0; n], jerk: vec![10.0; n] }
    }

    #[test]
    fn rest_to_rest_is_the_seven_phase_s_curve_within_the_limits() {
        let m =
            JerkLimited::rest_to_rest(&[0.0, 1.0], &[2.0, 0.5], &limits(2), Synchronization::Time)
                .unwrap();
        // Joint 0 is the slow one: 2 rad at v = 1, a = 2, j = 10. Reaching v_max takes
        // a/j + v/a = 0.2 + 0.5 = 0.7 s, covering 0.7 rad on each ramp; the cruise is
        // (2 − 0.7)/1 = 1.3 s: T = 2.7 s.
        assert!((m.duration() - 2.7).abs() < 1e-9, "{}", m.duration());
        let p = m.phases(0).unwrap();
        assert!(m.phases(2).is_none());
        assert!(
            (p[0] - 0.2).abs() < 1e-9 && (p[1] - 0.3).abs() < 1e-9 && (p[3] - 1.3).abs() < 1e-9
        );
        let end = m.sample(m.duration());
        assert!((end.position[0] - 2.0).abs() < 1e-9 && (end.position[1] - 0.5).abs() < 1e-9);
        assert!(end.velocity.norm() < 1e-9 && end.acceleration.norm() < 1e-9);
        let l = Limits {
            velocity: Some(vec![1.0; 2]),
            acceleration: Some(vec![2.0; 2]),
            jerk: Some(vec![10.0; 2]),
        };
        assert_eq!(first_violation(&m, &l, 1e-9).unwrap(), None);
        let vmax = max_abs_derivative(&m, 1);
        assert!((vmax[0].value - 1.0).abs() < 1e-9);
    }

    #[test]
    fn any_state_to_any_state() {
        let start = State {
            position: vec![0.0, 0.5],
            velocity: vec![0.8, -0.5],
            acceleration: vec![1.0, 0.0],
        };
        let target = State {
            position: vec![-0.3, 1.5],
            velocity: vec![0.0, 0.4],
            acceleration: vec![0.0, -1.0],
        };
        let m = JerkLimited::new(&start, &target, &limits(2), Synchronization::Time).unwrap();
        let (s, e) = (m.sample(0.0), m.sample(m.duration()));
        for k in 0..2 {
            assert!((s.position[k] - start.position[k]).abs() < 1e-12);
            assert!((s.velocity[k] - start.velocity[k]).abs() < 1e-12);
            assert!((e.position[k] - target.position[k]).abs() < 1e-8);
            assert!((e.velocity[k] - target.velocity[k]).abs() < 1e-8);
            assert!((e.acceleration[k] - target.acceleration[k]).abs() < 1e-8);
        }
        // Position integrates velocity (the sampled pieces are consistent).
        let h = 1e-6;
        let t = 0.37 * m.duration();
        let (a, b, x) = (m.sample(t - h), m.sample(t + h), m.sample(t));
        assert!(((&b.position - &a.position) / (2.0 * h) - &x.velocity).norm() < 1e-6);
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let ok = limits(2);
        let mut bad = ok.clone();
        bad.jerk[1] = 0.0;
        let err = JerkLimited::rest_to_rest(&[0.0, 0.0], &[1.0, 1.0], &bad, Synchronization::Time)
            .unwrap_err();
        assert!(matches!(&err, Error::NotPositive { what, .. } if what == "max_jerk[1]"), "{err}");
        let mut target = State::at_rest(&[1.0, 1.0]);
        target.velocity[1] = 3.0;
        let err =
            JerkLimited::new(&State::at_rest(&[0.0, 0.0]), &target, &ok, Synchronization::Time)
                .unwrap_err();
        assert!(matches!(err, Error::Infeasible { joint: 1, .. }), "{err}");
        let err =
            JerkLimited::rest_to_rest(&[0.0, f64::NAN], &[1.0, 1.0], &ok, Synchronization::Time)
                .unwrap_err();
        assert!(matches!(err, Error::NotFinite { .. }));
        // Within every limit, but arriving while still braking hard from beyond the velocity
        // limit: Ruckig rejects it, and the error names the joint without Ruckig's input dump.
        let mut target = State::at_rest(&[1.0, 1.0, 1.0]);
        let three = limits(3);
        target.velocity[2] = 0.95 * three.velocity[2];
        target.acceleration[2] = -0.9 * three.acceleration[2];
        let err =
            JerkLimited::new(&State::at_rest(&[0.0; 3]), &target, &three, Synchronization::Time)
                .unwrap_err();
        assert!(
            matches!(&err, Error::Infeasible { joint: 2, reason } if !reason.contains("input")),
            "{err}"
        );
    }
}
