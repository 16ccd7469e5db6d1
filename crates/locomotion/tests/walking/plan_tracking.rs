//! The issue's 10-step plan tracked by Kajita's preview controller on the cart-table.

use linkwork_locomotion::footsteps::{FootstepPlan, GaitParams, Support};
use linkwork_locomotion::preview::{PreviewController, PreviewGains, PreviewParams};

/// What tracking the plan gives: RMS and largest ZMP error and the smallest margin of the
/// cart-table's ZMP to the support polygon (m), over `samples` samples.
struct Tracking {
    rms: f64,
    max: f64,
    margin: f64,
    samples: usize,
}

fn track(plan: &FootstepPlan, params: PreviewParams) -> Tracking {
    let reference = plan.sample_zmp(params.dt).unwrap();
    let gains = PreviewGains::new(params).unwrap();
    let mut controller = PreviewController::new(gains, reference[0]).unwrap();
    let states = controller.run(&reference).unwrap();
    let (mut sum, mut max, mut margin, mut samples) = (0.0, 0.0f64, f64::INFINITY, 0);
    // `states[k]` is the cart-table one period after `reference[k]`.
    for (k, state) in states.iter().enumerate().take(reference.len() - 1) {
        let t = (k + 1) as f64 * params.dt;
        let e = (state.zmp - reference[k + 1]).norm();
        assert!(e.is_finite(), "sample {k}");
        sum += e * e;
        max = max.max(e);
        margin = margin.min(plan.support_at(t).unwrap().margin(&state.zmp).unwrap());
        samples += 1;
    }
    Tracking { rms: (sum / samples as f64).sqrt(), max, margin, samples }
}

#[test]
fn ten_steps_are_tracked_within_the_issues_bounds() {
    // The issue's gait is the default one: 0.2 m wide, 0.24 × 0.14 m soles, 0.7 s + 0.1 s.
    let gait = GaitParams::default();
    let issue = (gait.step_width, gait.foot_size, gait.single_support, gait.double_support);
    assert_eq!(issue, (0.2, [0.24, 0.14], 0.7, 0.1));
    let plan = FootstepPlan::straight(10, 0.3, gait).unwrap();
    assert_eq!(plan.steps().len(), 11, "ten steps and the closing one");
    let singles = plan.phases().iter().filter(|p| matches!(p.support, Support::Single(_))).count();
    assert_eq!(singles, 11);
    let result = track(&plan, PreviewParams::default());
    assert!(result.samples as f64 >= plan.duration() / 0.005 - 1.0);
    eprintln!(
        "10 steps: ZMP error RMS {:.3} mm, max {:.3} mm, smallest margin {:.1} mm",
        result.rms * 1e3,
        result.max * 1e3,
        result.margin * 1e3
    );
    assert!(result.rms < 2e-3, "RMS {} m", result.rms);
    assert!(result.max < 12e-3, "max {} m", result.max);
    assert!(result.margin >= 50e-3, "margin {} m", result.margin);
}

#[test]
fn a_shorter_preview_tracks_worse() {
    // A positive control of the measure: the same plan with a tenth of the horizon.
    let plan = FootstepPlan::straight(4, 0.3, GaitParams::default()).unwrap();
    let long = track(&plan, PreviewParams::default());
    let short = track(&plan, PreviewParams { horizon: 0.16, ..PreviewParams::default() });
    assert!(short.max > 3.0 * long.max, "short {} vs long {}", short.max, long.max);
}
