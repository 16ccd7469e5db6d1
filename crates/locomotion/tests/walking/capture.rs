//! The capture step and DCM feedback on the linear inverted pendulum (the figures).

use linkwork_geometry::nalgebra::{Point2, Vector2};
use linkwork_locomotion::dcm::{DcmFeedback, DcmReference, DcmSample};
use linkwork_locomotion::footsteps::{FootstepPlan, GaitParams, Support};
use linkwork_locomotion::{Foot, Lipm, State2, SupportPolygon};

const Z_C: f64 = 0.814;
const STEP_TIME: f64 = 0.3;

/// The speed one second after stepping onto `target(capture point at touchdown)` from 0.5 m/s.
fn speed_after_step(target: impl Fn(Point2<f64>) -> Point2<f64>) -> f64 {
    let lipm = Lipm::with_gravity(Z_C, 9.81).unwrap();
    let stance = Point2::origin();
    let start = State2 { x: stance, v: Vector2::new(0.5, 0.0) };
    let touchdown = lipm.after2(start, &stance, STEP_TIME).unwrap();
    let foot = target(lipm.capture_point(&touchdown).unwrap());
    let sole =
        SupportPolygon::of_feet(&[Foot { centre: foot, yaw: 0.0, size: [0.24, 0.14] }]).unwrap();
    // On the new foot, DCM feedback towards its centre, in 5 ms ticks, the ZMP on the sole.
    let feedback = DcmFeedback::new(&lipm, 3.0, 0.005).unwrap();
    let rest = DcmSample { xi: foot, xi_rate: Vector2::zeros(), zmp: foot };
    let mut s = touchdown;
    for _ in 0..200 {
        let xi = lipm.capture_point(&s).unwrap();
        let (p, _) = feedback.zmp(&xi, &rest, &rest, &sole).unwrap();
        s = lipm.after2(s, &p, 0.005).unwrap();
    }
    s.v.norm()
}

#[test]
fn stepping_onto_the_capture_point_stops_a_half_metre_per_second_walk() {
    let v = speed_after_step(|xi| xi);
    eprintln!("capture step: {v:.4} m/s one second after touchdown");
    assert!(v < 0.03, "{v} m/s");
    // A positive control: 15 cm short of the capture point the sole cannot hold it.
    let short = speed_after_step(|xi| xi - Vector2::new(0.15, 0.0));
    assert!(short > 0.1, "{short} m/s");
}

/// Walks the pendulum along `plan` by DCM feedback of `gain`; at the touchdown of step `moved`
/// the foot lands `offset` off its plan and the rest of the walk is re-planned from there.
/// Returns the DCM error at that touchdown and how long after it the error stays below 1 mm
/// (s; infinity if it never does).
fn misplaced(offset: Vector2<f64>, gain: f64) -> (f64, f64) {
    let lipm = Lipm::with_gravity(Z_C, 9.81).unwrap();
    let gait = GaitParams::default();
    let plan = FootstepPlan::straight(6, 0.3, gait).unwrap();
    let moved = 2;
    let mut steps = plan.steps().to_vec();
    steps[moved].foot.centre += offset;
    let actual = FootstepPlan::with_steps(*plan.start(), &steps, gait).unwrap();
    // The touchdown: the end of the single support in which step `moved` swings.
    let touchdown = plan
        .phases()
        .iter()
        .filter(|p| matches!(p.support, Support::Single(_)))
        .nth(moved)
        .map(|p| p.start + p.duration)
        .unwrap();
    let (before, after) = (DcmReference::new(plan, lipm), DcmReference::new(actual, lipm));
    let dt = 0.005;
    let feedback = DcmFeedback::new(&lipm, gain, dt).unwrap();
    let mut s = State2 { x: before.start(), v: Vector2::zeros() };
    let (mut error_at_touchdown, mut settled_since) = (f64::NAN, f64::INFINITY);
    let end = after.plan().duration() + 2.0;
    let mut k = 0;
    loop {
        let t = k as f64 * dt;
        if t > end {
            break;
        }
        let reference = if t < touchdown { &before } else { &after };
        let (r, r_next) = (reference.at(t), reference.at(t + dt));
        let xi = lipm.capture_point(&s).unwrap();
        let error = (xi - r.xi).norm();
        if t >= touchdown {
            if error_at_touchdown.is_nan() {
                error_at_touchdown = error;
            }
            if error < 1e-3 {
                settled_since = settled_since.min(t - touchdown);
            } else {
                settled_since = f64::INFINITY;
            }
        }
        let support = reference.plan().support_at(t).unwrap();
        let (p, _) = feedback.zmp(&xi, &r, &r_next, &support).unwrap();
        assert!(support.margin(&p).unwrap() >= -1e-12, "t = {t}: ZMP off the feet");
        s = lipm.after2(s, &p, dt).unwrap();
        k += 1;
    }
    (error_at_touchdown, settled_since)
}

#[test]
fn dcm_feedback_absorbs_a_five_centimetre_misplacement_within_three_seconds() {
    for offset in [
        Vector2::new(0.05, 0.0),
        Vector2::new(-0.05, 0.0),
        Vector2::new(0.0, 0.05),
        Vector2::new(0.0, -0.05),
    ] {
        let (initial, settled) = misplaced(offset, 3.0);
        eprintln!(
            "misplaced by {offset:?}: error {:.1} mm at touchdown, < 1 mm after {settled:.3} s",
            initial * 1e3
        );
        assert!(initial > 0.02, "the misplacement must disturb: {initial} m");
        assert!(settled <= 3.0, "{offset:?}: {settled} s");
    }
    // A positive control: feedback too weak to absorb it in time.
    let (_, weak) = misplaced(Vector2::new(0.05, 0.0), 0.3);
    assert!(weak > 3.0, "{weak} s");
}
