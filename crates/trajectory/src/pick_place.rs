//! The notes' pick-and-place motion (lecture 6, boundary constraints): pick at rest on the
//! object, lift off with limited velocity and acceleration, transfer through waypoints at full
//! speed without stopping, set down as slowly as the lift-off, and place at rest.
//!
//! Each leg is a jerk-limited time-optimal motion between states ([`JerkLimited`]), so the whole
//! is class C2. The lift-off and set-down legs are straight lines in joint space between states
//! at rest (phase-synchronised), so the gripper leaves and meets the surfaces along them and
//! changes speed limits at rest. The transfer runs under the full limits: at its waypoints the
//! velocity follows the notes' heuristic — zero where a joint turns back, else the mean of the
//! neighbouring slopes, the slopes from each leg's synchronised trapezoid time at full speed —
//! times a gain (0 to 3, whichever makes the transfer fastest) and clamped to the velocity
//! limit; the acceleration there is zero. A leg that cannot end in its chosen state stops at the
//! waypoint instead.

use crate::error::Result;
use crate::jerk::{JerkLimited, JerkLimits, State};
use crate::trajectory::representable;
use crate::trajectory::{Continuity, Sample, Trajectory};
use crate::trajectory::{PiecewisePolynomial, PolynomialPiece};
use crate::trapezoid::{Synchronization, TrapezoidMove};

/// The configurations of a pick-and-place (each len n).
#[derive(Clone, Debug, PartialEq)]
pub struct PickAndPlaceSpec {
    /// At the object.
    pub pick: Vec<f64>,
    /// Clear of the pick surface.
    pub lift_off: Vec<f64>,
    /// The transfer's intermediate waypoints (may be empty).
    pub via: Vec<Vec<f64>>,
    /// Above the place surface.
    pub set_down: Vec<f64>,
    /// At the place location.
    pub place: Vec<f64>,
}

/// A pick-and-place motion: five kinds of legs played in order.
#[derive(Debug)]
pub struct PickAndPlace {
    legs: Vec<JerkLimited>,
    starts: Vec<f64>,
}

impl PickAndPlace {
    /// Builds the motion: lift-off and set-down within `approach` limits, the transfer within
    /// `full` limits (both len n, positive).
    ///
    /// # Errors
    /// Configurations of different lengths or not finite, limits that are not positive, or a
    /// leg that no jerk-limited motion can make ([`Error::Infeasible`](crate::Error::Infeasible)
    /// naming the joint); the errors name the configuration (`pick`, `via[2]`, …).
    pub fn new(spec: &PickAndPlaceSpec, full: &JerkLimits, approach: &JerkLimits) -> Result<Self> {
        let n = spec.pick.len();
        let mut points = vec![spec.lift_off.clone()];
        points.extend(spec.via.iter().cloned());
        points.push(spec.set_down.clone());
        let mut named =
            vec![("place".to_owned(), &spec.place), ("lift_off".to_owned(), &spec.lift_off)];
        named.extend(spec.via.iter().enumerate().map(|(i, v)| (format!("via[{i}]"), v)));
        named.push(("set_down".to_owned(), &spec.set_down));
        named.insert(0, ("pick".to_owned(), &spec.pick));
        for (what, p) in named {
            crate::error::ensure_len(&what, p, n)?;
            crate::error::ensure_finite(&what, p)?;
        }
        // Leg times at full speed (synchronised trapezoids), for the slopes of the heuristic.
        let mut times = Vec::new();
        for w in points.windows(2) {
            let t = TrapezoidMove::rest_to_rest(
                &w[0],
                &w[1],
                &full.velocity,
                &full.acceleration,
                Synchronization::Time,
            )?;
            times.push(t.duration().max(1e-9));
        }
        // The heuristic's via velocities are mean slopes, below what the legs reach between the
        // waypoints; scaled up they make the transfer faster until a leg must brake hard or stop
        // (measured on the example: gain 1 → 1.79 s, 2.5 → 1.53 s, 4 → 2.99 s). So the
        // transfer is built for a few gains and the fastest kept.
        let mut transfer: Option<(f64, Vec<JerkLimited>)> = None;
        for gain in [3.0, 2.5, 2.0, 1.5, 1.0, 0.5, 0.0] {
            let legs = transfer_legs(&points, &times, full, gain)?;
            let duration: f64 = legs.iter().map(Trajectory::duration).sum();
            if transfer.as_ref().is_none_or(|(best, _)| duration < *best) {
                transfer = Some((duration, legs));
            }
        }
        let mut legs = vec![JerkLimited::rest_to_rest(
            &spec.pick,
            &spec.lift_off,
            approach,
            Synchronization::Phase,
        )?];
        legs.extend(transfer.map(|(_, legs)| legs).unwrap_or_default());
        legs.push(JerkLimited::rest_to_rest(
            &spec.set_down,
            &spec.place,
            approach,
            Synchronization::Phase,
        )?);
        let mut starts = vec![0.0];
        for leg in &legs {
            let last = *starts.last().unwrap_or(&0.0);
            starts.push(last + leg.duration());
        }
        representable(PickAndPlace { legs, starts }, "the pick-and-place motion")
    }

    /// The legs: lift-off, the transfer legs, set-down.
    pub fn legs(&self) -> &[JerkLimited] {
        &self.legs
    }

    /// When (s) each leg starts, and the end of the last (len = legs + 1).
    pub fn starts(&self) -> &[f64] {
        &self.starts
    }
}

/// The transfer through `points` (from `lift_off` to `set_down`, at rest at both): jerk-limited
/// legs with the heuristic's velocity at each via point — zero where a joint turns back, else the
/// mean of the neighbouring slopes (from the legs' full-speed trapezoid `times`) — times `gain`,
/// clamped to the velocity limit, and zero acceleration. A leg that cannot end in its chosen
/// state stops at the waypoint instead.
fn transfer_legs(
    points: &[Vec<f64>],
    times: &[f64],
    full: &JerkLimits,
    gain: f64,
) -> Result<Vec<JerkLimited>> {
    let n = points[0].len();
    let mut velocities = vec![vec![0.0; n]; points.len()];
    for i in 1..points.len() - 1 {
        for k in 0..n {
            let before = (points[i][k] - points[i - 1][k]) / times[i - 1];
            let after = (points[i + 1][k] - points[i][k]) / times[i];
            let v = if before * after <= 0.0 { 0.0 } else { 0.5 * gain * (before + after) };
            velocities[i][k] = v.clamp(-full.velocity[k], full.velocity[k]);
        }
    }
    let mut legs = Vec::with_capacity(points.len() - 1);
    for i in 0..points.len() - 1 {
        let start = State {
            position: points[i].clone(),
            velocity: velocities[i].clone(),
            acceleration: vec![0.0; n],
        };
        let target = State {
            position: points[i + 1].clone(),
            velocity: velocities[i + 1].clone(),
            acceleration: vec![0.0; n],
        };
        let leg = match JerkLimited::new(&start, &target, full, Synchronization::Time) {
            Ok(leg) => leg,
            Err(_) => {
                // Stop at the waypoint instead: this leg and the next start from rest.
                velocities[i + 1] = vec![0.0; n];
                let target = State::at_rest(&points[i + 1]);
                JerkLimited::new(&start, &target, full, Synchronization::Time)?
            }
        };
        legs.push(leg);
    }
    Ok(legs)
}

impl Trajectory for PickAndPlace {
    fn dim(&self) -> usize {
        self.legs[0].dim()
    }

    fn duration(&self) -> f64 {
        self.starts[self.legs.len()]
    }

    fn continuity(&self) -> Continuity {
        Continuity::C(2)
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        let k = crate::concatenation::piece_at(&self.starts, t);
        self.legs[k].sample_into(t - self.starts[k], out);
    }
}

impl PiecewisePolynomial for PickAndPlace {
    fn pieces(&self) -> Vec<PolynomialPiece> {
        self.legs
            .iter()
            .zip(&self.starts)
            .flat_map(|(leg, &offset)| {
                leg.pieces().into_iter().map(move |mut p| {
                    p.start += offset;
                    p.end += offset;
                    p
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use crate::limits::{Limits, first_violation};

    #[test]
    fn picks_lifts_transfers_sets_down_and_places() {
        let spec = PickAndPlaceSpec {
            pick: vec![0.0, -0.9, 0.6],
            lift_off: vec![0.0, -0.7, 0.5],
            via: vec![vec![0.6, -0.4, 0.2], vec![1.2, -0.5, 0.3]],
            set_down: vec![1.6, -0.7, 0.5],
            place: vec![1.6, -0.9, 0.6],
        };
        let full =
            JerkLimits { velocity: vec![1.5; 3], acceleration: vec![4.0; 3], jerk: vec![30.0; 3] };
        let approach =
            JerkLimits { velocity: vec![0.2; 3], acceleration: vec![0.5; 3], jerk: vec![5.0; 3] };
        let m = PickAndPlace::new(&spec, &full, &approach).unwrap();
        assert_eq!(m.legs().len(), 5);
        // The transfer at full speed: faster than stopping at every waypoint (gain 0), and no
        // slower than the plain heuristic (gain 1).
        let mut points = vec![spec.lift_off.clone()];
        points.extend(spec.via.iter().cloned());
        points.push(spec.set_down.clone());
        let times: Vec<f64> = points
            .windows(2)
            .map(|w| {
                TrapezoidMove::rest_to_rest(
                    &w[0],
                    &w[1],
                    &full.velocity,
                    &full.acceleration,
                    Synchronization::Time,
                )
                .unwrap()
                .duration()
            })
            .collect();
        let transfer: f64 = m.legs()[1..4].iter().map(Trajectory::duration).sum();
        let total = |gain| -> f64 {
            transfer_legs(&points, &times, &full, gain)
                .unwrap()
                .iter()
                .map(Trajectory::duration)
                .sum()
        };
        assert!(transfer < total(0.0) && transfer <= total(1.0) + 1e-12, "{transfer}");
        // Bad input names the configuration.
        let mut bad = spec.clone();
        bad.via[1] = vec![0.0; 2];
        let err = PickAndPlace::new(&bad, &full, &approach).unwrap_err();
        assert!(matches!(&err, Error::Dimension { what, .. } if what == "via[1]"), "{err}");
        let (s, e) = (m.sample(0.0), m.sample(m.duration()));
        for k in 0..3 {
            assert!((s.position[k] - spec.pick[k]).abs() < 1e-12 && s.velocity[k] == 0.0);
            assert!((e.position[k] - spec.place[k]).abs() < 1e-8 && e.velocity[k].abs() < 1e-8);
        }
        // The legs meet in position, velocity and acceleration, at the given configurations.
        let points = [&spec.lift_off, &spec.via[0], &spec.via[1], &spec.set_down];
        for (j, p) in points.iter().enumerate() {
            let t = m.starts()[j + 1];
            let (before, after) = (m.sample(t - 1e-9), m.sample(t));
            for k in 0..3 {
                assert!((after.position[k] - p[k]).abs() < 1e-8, "join {j}");
                assert!((before.velocity[k] - after.velocity[k]).abs() < 1e-6);
                assert!((before.acceleration[k] - after.acceleration[k]).abs() < 1e-4);
            }
        }
        // Joint 1 keeps rising through the first via point: no stop there.
        assert!(m.sample(m.starts()[2]).velocity[0] > 0.1);
        // Lift-off and set-down keep the approach limits, the transfer the full ones.
        let bound = |l: &JerkLimits| Limits {
            velocity: Some(l.velocity.clone()),
            acceleration: Some(l.acceleration.clone()),
            jerk: Some(l.jerk.clone()),
        };
        let legs = m.legs();
        for (i, leg) in legs.iter().enumerate() {
            let l = if i == 0 || i == legs.len() - 1 { &approach } else { &full };
            assert_eq!(first_violation(leg, &bound(l), 1e-9).unwrap(), None, "leg {i}");
        }
        assert_eq!(first_violation(&m, &bound(&full), 1e-9).unwrap(), None);
    }
}
