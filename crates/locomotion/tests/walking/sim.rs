//! The biped walking on rapier's ground (feature `sim`): ten steps forward and standing, the
//! measured centre of pressure in the feet on the ground, the same run twice bitwise, and the
//! multibody ZMP of the simulated motion against the simulator's centre of pressure.

use linkwork_description::{Model, robots, urdf::UrdfOptions};
use linkwork_geometry::nalgebra::Point2;
use linkwork_locomotion::footsteps::FootstepPlan;
use linkwork_locomotion::sim_walk::{SimWalkOptions, SimWalkReport, walk_in_sim};
use linkwork_locomotion::{BipedConfig, WalkingPattern, multibody_zmp, refine};

fn walk() -> (Model, WalkingPattern, Vec<f64>, SimWalkReport, SimWalkReport) {
    let model = robots::load("biped", &UrdfOptions::floating()).unwrap().model;
    let config = BipedConfig::default();
    let plan = FootstepPlan::straight(10, 0.05, config.gait()).unwrap();
    let pattern = WalkingPattern::new(plan, config.preview(&model).unwrap()).unwrap();
    let (pattern, _, errors) = refine(&model, &config, pattern, 2).unwrap();
    let options = SimWalkOptions::default();
    let first = walk_in_sim(&model, &config, &pattern, &options).unwrap();
    let second = walk_in_sim(&model, &config, &pattern, &options).unwrap();
    (model, pattern, errors, first, second)
}

fn bits(r: &SimWalkReport) -> Vec<u64> {
    let mut out = Vec::new();
    for s in &r.samples {
        out.extend([s.t, s.com.x, s.com.y, s.com.z, s.normal_force].map(f64::to_bits));
        out.extend(s.cop.map_or([u64::MAX; 2], |c| [c.x.to_bits(), c.y.to_bits()]));
    }
    for q in &r.q {
        out.extend(q.iter().map(|v| v.to_bits()));
    }
    out
}

#[test]
fn the_biped_walks_ten_steps_and_stands() {
    let (model, pattern, errors, report, again) = walk();
    // The dynamics filter halves the multibody ZMP error at least.
    assert!(errors[2] < 0.5 * errors[0], "{errors:?}");
    assert_eq!(report.fell, None, "fell");
    let end = pattern.plan().end();
    let middle = (end[0].centre.coords + end[1].centre.coords) / 2.0;
    let [start, finish] = report.com_path;
    eprintln!(
        "sim walk: CoM {:.4?} → {:.4?} (plan ends at {:.3?}), final speed {:.4} m/s, feet {:?}",
        start.as_slice(),
        finish.as_slice(),
        middle.as_slice(),
        report.final_speed,
        report.final_feet.map(|f| [f.centre.x, f.centre.y, f.yaw])
    );
    assert!((finish.xy() - middle).norm() < 0.03, "{finish:?} vs {middle:?}");
    assert!(report.final_speed < 0.01, "{}", report.final_speed);
    for (foot, planned) in report.final_feet.iter().zip(&end) {
        assert!((foot.centre - planned.centre).norm() < 0.03, "{foot:?} vs {planned:?}");
        assert!(foot.yaw.abs() < 0.05, "{foot:?}");
    }
    // The CoP is in the support polygon of the soles on the ground, away from the exchanges.
    let (margin, outside) = report.cop_margin();
    let (rms, max) = report.cop_tracking();
    eprintln!(
        "sim walk: CoP margin ≥ {:.2} mm, {outside} outside; CoP − ZMP reference RMS {:.1} mm, max {:.1} mm",
        margin * 1e3,
        rms * 1e3,
        max * 1e3
    );
    assert_eq!(outside, 0);
    assert!(margin >= 0.0 && margin.is_finite());
    // Always on the ground but for the first ticks, while the soles settle into contact.
    let airborne: Vec<f64> =
        report.samples.iter().filter(|s| s.cop.is_none()).map(|s| s.t).collect();
    assert!(airborne.iter().all(|t| *t < 0.05), "no contact at {airborne:?}");
    assert!(report.samples.len() >= pattern.len());
    // Bitwise the same run.
    let (a, b) = (bits(&report), bits(&again));
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 10_000);
    assert!(a == b, "two runs differ");
    zmp_agrees_with_the_cop(&model, &pattern, &report);
}

/// The ZMP of the multibody dynamics of the simulated motion (central differences of the
/// measured configurations) against the simulator's CoP: standing still, and while the robot
/// shifts its weight onto one foot (both soles down, a smooth motion).
fn zmp_agrees_with_the_cop(model: &Model, pattern: &WalkingPattern, report: &SimWalkReport) {
    let settle = pattern.plan().params().settle;
    let shift = pattern.plan().params().shift;
    // From 0.4 s (the soles have settled into contact; in the first tick the robot drops a
    // fraction of a millimetre and the ground does not push) to the end of the first shift.
    let first = report.samples.iter().position(|s| s.t > 0.4).unwrap();
    let last = report.samples.iter().position(|s| s.t > settle + shift).unwrap();
    let zmp = multibody_zmp(model, &report.q[first..last], pattern.dt()).unwrap();
    let (mut rest, mut moving) = (0.0f64, 0.0f64);
    let (mut n_rest, mut n_moving) = (0, 0);
    for (p, sample) in zmp.iter().zip(&report.samples[first..last]) {
        let t = sample.t;
        let still = t > 0.5 && t < settle - 0.1;
        let shifting = t > settle + 0.1 && t < settle + shift - 0.1;
        if !(still || shifting) {
            continue;
        }
        let cop: Point2<f64> = sample.cop.unwrap();
        let e = (p - cop).norm();
        if still {
            rest = rest.max(e);
            n_rest += 1;
        } else {
            moving = moving.max(e);
            n_moving += 1;
        }
    }
    eprintln!(
        "multibody ZMP vs simulated CoP: at rest ≤ {:.2} mm ({n_rest} samples), shifting ≤ {:.2} mm ({n_moving})",
        rest * 1e3,
        moving * 1e3
    );
    assert!(n_rest > 100 && n_moving > 50);
    // rapier's soft contacts leave the standing robot's CoP 1.6 mm from its CoM projection.
    assert!(rest < 2e-3, "{rest}");
    assert!(moving < 5e-3, "{moving}");
}
