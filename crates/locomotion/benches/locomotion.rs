//! Criterion benchmarks of linkwork-locomotion's per-tick paths and their set-up.
//!
//! | name | what |
//! | --- | --- |
//! | `locomotion/preview_gains/kajita` | [`PreviewGains::new`] at Kajita's parameters: the Riccati equation by doubling and 320 preview gains |
//! | `locomotion/preview_step/kajita` | one [`PreviewController::step`] with a 1.6 s window |
//! | `locomotion/dcm_feedback/lipm` | a DCM reference sample now and one period on, and the clamped feedback |
//! | `locomotion/pattern/biped_10_steps` | [`WalkingPattern::new`]: the preview controller over the biped's 10-step plan |
//! | `locomotion/wbik_tick/biped` | one warm-started [`Walker::step`] of the biped's walk (whole-body IK to the next sample's targets), cycling through the walk |
//! | `locomotion/wbik_hold/biped` | the same with the targets already met: the tasks' linearisation (kinematics, Jacobians, CoM Jacobian) without a QP |
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_locomotion::dcm::{DcmFeedback, DcmReference};
use linkwork_locomotion::footsteps::{FootstepPlan, GaitParams};
use linkwork_locomotion::preview::{PreviewController, PreviewGains, PreviewParams};
use linkwork_locomotion::{BipedConfig, Lipm, Walker, WalkingPattern};

fn locomotion(c: &mut Criterion) {
    let mut g = c.benchmark_group("locomotion");
    let params = PreviewParams::default();
    g.bench_function("preview_gains/kajita", |b| {
        b.iter(|| black_box(PreviewGains::new(black_box(params)).unwrap()))
    });

    let plan = FootstepPlan::straight(10, 0.3, GaitParams::default()).unwrap();
    let reference = plan.sample_zmp(params.dt).unwrap();
    let gains = PreviewGains::new(params).unwrap();
    let mut controller = PreviewController::new(gains, reference[0]).unwrap();
    let mut k = 0;
    g.bench_function("preview_step/kajita", |b| {
        b.iter(|| {
            let state = controller.step(&reference[k..]).unwrap();
            k = (k + 1) % (reference.len() - 1);
            black_box(state)
        })
    });

    let lipm = Lipm::new(params.z_c).unwrap();
    let dcm = DcmReference::new(plan.clone(), lipm);
    let feedback = DcmFeedback::new(&lipm, 3.0, params.dt).unwrap();
    let support = plan.support_at(3.0).unwrap();
    let mut t = 0.0;
    g.bench_function("dcm_feedback/lipm", |b| {
        b.iter(|| {
            let (now, next) = (dcm.at(t), dcm.at(t + params.dt));
            t = (t + params.dt) % plan.duration();
            black_box(feedback.zmp(&now.xi, &now, &next, &support).unwrap())
        })
    });

    let model = robots::load("biped", &UrdfOptions::floating()).unwrap().model;
    let config = BipedConfig::default();
    let biped_plan = FootstepPlan::straight(10, 0.05, config.gait()).unwrap();
    let preview = config.preview(&model).unwrap();
    g.bench_function("pattern/biped_10_steps", |b| {
        b.iter(|| black_box(WalkingPattern::new(biped_plan.clone(), preview).unwrap()))
    });
    let pattern = WalkingPattern::new(biped_plan, preview).unwrap();
    let mut walker = Walker::new(&model, &config, &pattern).unwrap();
    let mut k = 1;
    g.bench_function("wbik_tick/biped", |b| {
        b.iter(|| {
            if k == pattern.len() {
                walker = Walker::new(&model, &config, &pattern).unwrap();
                k = 1;
            }
            let report = walker.step(&model, &pattern, k).unwrap();
            k += 1;
            black_box(report)
        })
    });
    // Holding the last sample: the targets are met, so no QP — the linearisation alone.
    let mut holding = Walker::new(&model, &config, &pattern).unwrap();
    holding.step(&model, &pattern, 0).unwrap();
    g.bench_function("wbik_hold/biped", |b| {
        b.iter(|| black_box(holding.step(&model, &pattern, 0).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, locomotion);
criterion_main!(benches);
