//! Criterion benchmarks of linkwork-trajectory: building each generator and sampling it.
//!
//! | name | what |
//! | --- | --- |
//! | `trajectory/jerk_limited/7dof` | [`JerkLimited::new`] on the 300 Ruckig fixture problems, cycled |
//! | `trajectory/jerk_limited_sample/7dof` | one `sample_into` of such a motion |
//! | `trajectory/trapezoid_phase/7dof` | a phase-synchronised trapezoidal move |
//! | `trajectory/trapezoid_time/7dof` | a time-synchronised one (per-joint bisection) |
//! | `trajectory/cubic_spline/7x20` | a C² cubic spline through 20 waypoints of 7 joints |
//! | `trajectory/bspline_interpolate/200` | a cubic B-spline through 200 points of 7 coordinates |
//! | `trajectory/bspline_fit/1000x30` | least squares with smoothing: 1000 points, 30 control points |
//! | `trajectory/time_optimal/7dof_100` | [`TimeOptimal::new`] on the 12 velocity- and acceleration-limited paths of the TOPP-RA fixture (7 joints, splines through 8 waypoints), cycled, 100 grid intervals |
//! | `trajectory/time_optimal_torque/panda_100` | [`TimeOptimal::with_options`] with the Panda's torque limits on the 4 torque paths of the fixture, cycled, 100 intervals |
//!
//! `cargo xtask bench-compare trajectory` times Ruckig (`jerk_limited/7dof/ruckig`) and TOPP-RA
//! (`time_optimal…/toppra`) on the same problems in the same run.
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use linkwork_geometry::random::Rng;
use linkwork_trajectory::{
    BSpline, CubicSpline, JerkLimited, JerkLimits, Sample, State, Synchronization, TimeOptimal,
    TimeOptimalOptions, TorqueLimits, Trajectory, TrapezoidMove, WaypointVelocities,
};

// The bench times the problems; the references' durations are read by the tests only.
#[allow(dead_code)]
#[path = "../tests/common/ruckig_cases.rs"]
mod ruckig_cases;
#[allow(dead_code)]
#[path = "../tests/common/toppra_cases.rs"]
mod toppra_cases;

fn trajectory(c: &mut Criterion) {
    let mut g = c.benchmark_group("trajectory");
    let cases: Vec<(State, State, JerkLimits)> =
        ruckig_cases::cases().into_iter().map(|c| (c.start, c.target, c.limits)).collect();
    let mut next = 0;
    g.bench_function("jerk_limited/7dof", |b| {
        b.iter(|| {
            let (s, t, l) = &cases[next];
            next = (next + 1) % cases.len();
            black_box(JerkLimited::new(s, t, l, Synchronization::Time).unwrap())
        })
    });
    let (s, t, l) = &cases[0];
    let motion = JerkLimited::new(s, t, l, Synchronization::Time).unwrap();
    let mut sample = Sample::zeros(7);
    let mut time = 0.0;
    g.bench_function("jerk_limited_sample/7dof", |b| {
        b.iter(|| {
            time = (time + 0.0137) % motion.duration();
            motion.sample_into(black_box(time), &mut sample);
            black_box(&sample);
        })
    });
    let mut rng = Rng::seed_from_u64(1);
    let q0: Vec<f64> = (0..7).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
    let q1: Vec<f64> = (0..7).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
    let vm: Vec<f64> = (0..7).map(|_| rng.uniform_range(0.5, 2.0)).collect();
    let am: Vec<f64> = (0..7).map(|_| rng.uniform_range(1.0, 5.0)).collect();
    for (name, sync) in [
        ("trapezoid_phase/7dof", Synchronization::Phase),
        ("trapezoid_time/7dof", Synchronization::Time),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| black_box(TrapezoidMove::rest_to_rest(&q0, &q1, &vm, &am, sync).unwrap()))
        });
    }
    let waypoints: Vec<Vec<f64>> =
        (0..20).map(|_| (0..7).map(|_| rng.uniform_range(-2.0, 2.0)).collect()).collect();
    let times: Vec<f64> = (0..20).map(|i| i as f64 * 0.5).collect();
    g.bench_function("cubic_spline/7x20", |b| {
        b.iter(|| {
            black_box(
                CubicSpline::new(&waypoints, &times, WaypointVelocities::continuous_at_rest(7))
                    .unwrap(),
            )
        })
    });
    let points: Vec<Vec<f64>> =
        (0..200).map(|_| (0..7).map(|_| rng.uniform_range(-2.0, 2.0)).collect()).collect();
    let t200: Vec<f64> = (0..200).map(|i| i as f64 * 0.05).collect();
    g.bench_function("bspline_interpolate/200", |b| {
        b.iter(|| black_box(BSpline::interpolate(&points, &t200, 4).unwrap()))
    });
    let t1000: Vec<f64> = (0..1000).map(|i| i as f64 * 0.01).collect();
    let noisy: Vec<Vec<f64>> =
        t1000.iter().map(|&t| vec![t, t.sin() + rng.uniform_range(-0.05, 0.05)]).collect();
    g.bench_function("bspline_fit/1000x30", |b| {
        b.iter(|| black_box(BSpline::fit(&noisy, &t1000, 30, 4, 1e-3).unwrap()))
    });
    let paths = toppra_cases::cases();
    let (torque_cases, box_cases): (Vec<_>, Vec<_>) =
        paths.iter().partition(|c| c.max_torque.is_some());
    let mut next = 0;
    g.bench_function("time_optimal/7dof_100", |b| {
        b.iter(|| {
            let c = box_cases[next];
            next = (next + 1) % box_cases.len();
            black_box(TimeOptimal::new(&c.path, &c.max_velocity, &c.max_acceleration, 100).unwrap())
        })
    });
    let panda = toppra_cases::panda();
    let mut next = 0;
    g.bench_function("time_optimal_torque/panda_100", |b| {
        b.iter(|| {
            let c = torque_cases[next];
            next = (next + 1) % torque_cases.len();
            let mut options = TimeOptimalOptions::new(&c.max_velocity, &c.max_acceleration, 100);
            let max_torque = c.max_torque.as_deref().unwrap();
            options.torque = Some(TorqueLimits { model: &panda, max_torque });
            black_box(TimeOptimal::with_options(&c.path, &options).unwrap())
        })
    });
    g.finish();
}

criterion_group!(benches, trajectory);
criterion_main!(benches);
