//! The capture point of lecture 8 ("Capture Step"): a pendulum walking at 0.5 m/s steps onto
//! its capture point and stops; the one-step capture region of a push; and DCM feedback on a
//! walk whose foot lands 5 cm off its plan.
//!
//! Checks: one second after stepping onto the capture point the speed is below 0.03 m/s; a step
//! 15 cm short does not stop it; soles inside the capture region capture, one beside it does
//! not; the DCM error of the misplacement is below 1 mm within 3 s.
#![allow(clippy::print_stdout)]

use linkwork_geometry::nalgebra::{Point2, Vector2};
use linkwork_locomotion::dcm::{DcmFeedback, DcmReference, DcmSample};
use linkwork_locomotion::footsteps::{FootstepPlan, GaitParams, Support};
use linkwork_locomotion::{Foot, Lipm, State2, SupportPolygon};

fn main() -> anyhow::Result<()> {
    let lipm = Lipm::with_gravity(0.814, 9.81)?;
    let dt = 0.005;
    let feedback = DcmFeedback::new(&lipm, 3.0, dt)?;
    let sole = |c: Point2<f64>| Foot { centre: c, yaw: 0.0, size: [0.24, 0.14] };

    // Step after 0.3 s onto where the capture point is then.
    let start = State2 { x: Point2::origin(), v: Vector2::new(0.5, 0.0) };
    let touchdown = lipm.after2(start, &Point2::origin(), 0.3)?;
    let xi = lipm.capture_point(&touchdown)?;
    let stop = |foot: Point2<f64>| -> anyhow::Result<f64> {
        let support = SupportPolygon::of_feet(&[sole(foot)])?;
        let rest = DcmSample { xi: foot, xi_rate: Vector2::zeros(), zmp: foot };
        let mut s = touchdown;
        for _ in 0..200 {
            let (p, _) = feedback.zmp(&lipm.capture_point(&s)?, &rest, &rest, &support)?;
            s = lipm.after2(s, &p, dt)?;
        }
        Ok(s.v.norm())
    };
    let (on, short) = (stop(xi)?, stop(xi - Vector2::new(0.15, 0.0))?);
    println!(
        "0.5 m/s, a step after 0.3 s onto the capture point {:.3} m: {on:.4} m/s one second later",
        xi.x
    );
    println!("the same step 15 cm short: {short:.3} m/s");
    assert!(on < 0.03 && short > 0.1);

    // The one-step capture region of a push, for a step of at least 0.3 s and at most 0.4 m.
    let pushed = State2 { x: Point2::origin(), v: Vector2::new(0.3, 0.15) };
    let region = lipm
        .capture_region(&pushed, &Point2::origin(), 0.3, 0.4)?
        .ok_or_else(|| anyhow::anyhow!("not capturable"))?;
    println!(
        "a push of (0.3, 0.15) m/s: capture points from ({:.3}, {:.3}) to ({:.3}, {:.3}) m",
        region.nearest.x, region.nearest.y, region.farthest.x, region.farthest.y
    );
    let mid = Point2::from((region.nearest.coords + region.farthest.coords) / 2.0);
    assert!(region.captured_by(&sole(mid))?);
    assert!(!region.captured_by(&sole(mid + Vector2::new(-0.1, 0.2)))?);

    // DCM feedback: the third step lands 5 cm to the side; the rest is re-planned from there.
    let gait = GaitParams::default();
    let plan = FootstepPlan::straight(6, 0.3, gait)?;
    let mut steps = plan.steps().to_vec();
    steps[2].foot.centre.y += 0.05;
    let actual = FootstepPlan::with_steps(*plan.start(), &steps, gait)?;
    let land = plan
        .phases()
        .iter()
        .filter(|p| matches!(p.support, Support::Single(_)))
        .nth(2)
        .map(|p| p.start + p.duration)
        .ok_or_else(|| anyhow::anyhow!("no third step"))?;
    let (before, after) = (DcmReference::new(plan, lipm), DcmReference::new(actual, lipm));
    let mut s = State2 { x: before.start(), v: Vector2::zeros() };
    let (mut first, mut settled) = (None, None);
    let mut k = 0;
    while (k as f64) * dt < after.plan().duration() {
        let t = k as f64 * dt;
        let r = if t < land { &before } else { &after };
        let (now, next) = (r.at(t), r.at(t + dt));
        let x = lipm.capture_point(&s)?;
        let e = (x - now.xi).norm();
        if t >= land {
            first.get_or_insert(e);
            if e < 1e-3 {
                settled.get_or_insert(t - land);
            } else {
                settled = None;
            }
        }
        let (p, _) = feedback.zmp(&x, &now, &next, &r.plan().support_at(t)?)?;
        s = lipm.after2(s, &p, dt)?;
        k += 1;
    }
    let (first, settled) = (first.unwrap_or(f64::NAN), settled.unwrap_or(f64::INFINITY));
    println!(
        "a foot 5 cm off: DCM error {:.1} mm at touchdown, below 1 mm after {settled:.2} s",
        first * 1e3
    );
    assert!(first > 0.02 && settled <= 3.0);
    Ok(())
}
