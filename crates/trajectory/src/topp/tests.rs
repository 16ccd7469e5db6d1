//! Behaviour of the time-optimal parameterisation: limits, end speeds, torque, bad input.

use super::*;
use crate::limits::{Limits, first_violation};
use crate::{CubicSpline, WaypointVelocities};
use linkwork_dynamics::gravity;

fn path() -> CubicSpline {
    let waypoints = vec![
        vec![0.0, 0.0, 0.0],
        vec![0.6, -0.4, 0.3],
        vec![1.0, 0.2, -0.2],
        vec![1.5, 0.5, 0.4],
        vec![1.2, 1.0, 0.0],
    ];
    CubicSpline::new(
        &waypoints,
        &[0.0, 1.0, 2.0, 3.0, 4.0],
        WaypointVelocities::continuous_at_rest(3),
    )
    .unwrap()
}

#[test]
fn never_exceeds_a_limit_and_converges_with_the_grid() {
    let p = path();
    let (vm, am) = ([1.0, 0.8, 1.2], [2.0, 1.5, 3.0]);
    let limits =
        Limits { velocity: Some(vm.to_vec()), acceleration: Some(am.to_vec()), jerk: None };
    let mut durations = Vec::new();
    for intervals in [50, 200, 1000, 4000] {
        let t = TimeOptimal::new(&p, &vm, &am, intervals).unwrap();
        // Exact on the composed pieces, and densely sampled.
        assert_eq!(first_violation(&t, &limits, 1e-9).unwrap(), None, "{intervals} intervals");
        let mut s = Sample::zeros(3);
        for i in 0..=5_000 {
            t.sample_into(t.duration() * i as f64 / 5_000.0, &mut s);
            for k in 0..3 {
                assert!(s.velocity[k].abs() <= vm[k] * (1.0 + 1e-9));
                assert!(s.acceleration[k].abs() <= am[k] * (1.0 + 1e-9));
            }
        }
        let end = t.sample(t.duration());
        assert!((end.position[1] - 1.0).abs() < 1e-9 && end.velocity.norm() < 1e-6);
        durations.push(t.duration());
    }
    // Finer grids are faster (the interval bounds are less conservative) and converge: the
    // overshoot guarantee costs about 1/N of the duration.
    assert!(durations.windows(2).all(|w| w[1] <= w[0] + 1e-9), "{durations:?}");
    assert!((durations[2] - durations[3]) / durations[3] < 0.01, "{durations:?}");
}

#[test]
fn given_path_speeds_at_both_ends() {
    let p = path();
    let (vm, am) = ([1.0, 0.8, 1.2], [2.0, 1.5, 3.0]);
    let mut options = TimeOptimalOptions::new(&vm, &am, 400);
    options.start_speed = 0.3;
    options.end_speed = 0.2;
    let t = TimeOptimal::with_options(&p, &options).unwrap();
    let limits =
        Limits { velocity: Some(vm.to_vec()), acceleration: Some(am.to_vec()), jerk: None };
    assert_eq!(first_violation(&t, &limits, 1e-9).unwrap(), None);
    // q̇ = q′(s) ṡ at both ends.
    let (start, end) = (t.sample(0.0), t.sample(t.duration()));
    let (q0, q1) = (p.sample(0.0), p.sample(p.duration()));
    assert!((start.velocity.clone() - q0.velocity * 0.3).norm() < 1e-12);
    assert!((end.velocity.clone() - q1.velocity * 0.2).norm() < 1e-9);
    assert!((t.path_speed()[0] - 0.3).abs() < 1e-12);
    assert!((t.path_speed().last().unwrap() - 0.2).abs() < 1e-9);
    // A moving start is faster than one from rest.
    let rest = TimeOptimal::new(&p, &vm, &am, 400).unwrap();
    assert!(t.duration() < rest.duration());
    // The path's end tangent is zero (clamped spline), so any end speed is kinematically
    // allowed; a start speed beyond what the acceleration limits can brake is not.
    options.start_speed = 50.0;
    let err = TimeOptimal::with_options(&p, &options).unwrap_err();
    assert!(matches!(err, Error::NotTraversable { parameter, .. } if parameter == 0.0), "{err}");
    options.start_speed = -1.0;
    assert!(matches!(TimeOptimal::with_options(&p, &options), Err(Error::NotPositive { .. })));
}

#[test]
fn an_end_speed_beyond_the_velocity_limit_is_not_traversable() {
    // A straight quintic whose end tangent is 1: ṡ at the end is capped by v = 0.5.
    let q = crate::PolynomialSegment::cubic(&[0.0], &[1.0], &[1.0], &[1.0], 1.0).unwrap();
    let (vm, am) = ([0.5], [4.0]);
    let mut options = TimeOptimalOptions::new(&vm, &am, 50);
    options.start_speed = 0.4;
    options.end_speed = 0.4;
    let ok = TimeOptimal::with_options(&q, &options).unwrap();
    assert!((ok.sample(ok.duration()).velocity[0] - 0.4).abs() < 1e-9);
    options.end_speed = 0.6;
    let err = TimeOptimal::with_options(&q, &options).unwrap_err();
    assert!(matches!(&err, Error::NotTraversable { reason, .. } if reason.contains("end speed")));
}

#[test]
fn any_c1_polynomial_path_and_bad_input() {
    let control = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0], vec![2.0, 1.5]];
    let bezier = crate::Bezier::new(&control, 2.0).unwrap();
    let (vm, am) = ([0.7, 0.5], [1.0, 2.0]);
    let t = TimeOptimal::new(&bezier, &vm, &am, 200).unwrap();
    let limits =
        Limits { velocity: Some(vm.to_vec()), acceleration: Some(am.to_vec()), jerk: None };
    assert_eq!(first_violation(&t, &limits, 1e-9).unwrap(), None);
    assert!((t.sample(t.duration()).position[1] - 1.5).abs() < 1e-9);
    // A trapezoidal move (C¹, quadratic pieces, zero-length phases dropped) is a path too.
    let trapezoid = crate::TrapezoidMove::rest_to_rest(
        &[0.0, 0.0],
        &[1.0, 0.5],
        &[1.0, 1.0],
        &[1.0, 1.0],
        crate::Synchronization::Phase,
    )
    .unwrap();
    let t = TimeOptimal::new(&trapezoid, &vm, &am, 100).unwrap();
    assert_eq!(first_violation(&t, &limits, 1e-9).unwrap(), None);
    assert!((t.sample(t.duration()).position[0] - 1.0).abs() < 1e-9);
    // A cubic B-spline through points (piecewise cubic on its knot spans).
    let points =
        vec![vec![0.0, 0.0], vec![0.5, 0.4], vec![1.0, 0.1], vec![1.4, 0.8], vec![2.0, 1.0]];
    let bspline = crate::BSpline::interpolate(&points, &[0.0, 1.0, 2.0, 3.0, 4.0], 4).unwrap();
    let t = TimeOptimal::new(&bspline, &vm, &am, 200).unwrap();
    assert_eq!(first_violation(&t, &limits, 1e-9).unwrap(), None);
    assert!((t.sample(t.duration()).position[1] - 1.0).abs() < 1e-9);
    // A straight line (degree 1: its second derivative has no coefficients) — this panicked.
    let straight = crate::Bezier::new(&[vec![0.0, 0.0], vec![2.0, 1.0]], 1.0).unwrap();
    let t = TimeOptimal::new(&straight, &vm, &am, 50).unwrap();
    assert_eq!(first_violation(&t, &limits, 1e-9).unwrap(), None);
    assert!((t.sample(t.duration()).position[0] - 2.0).abs() < 1e-9);
    // A path whose tangent jumps is refused, as are bad limits and grids.
    let line = crate::LinearInterpolation::new(&[0.0, 0.0], &[1.0, 1.0], &[1.0, 1.0], 0.1).unwrap();
    assert!(matches!(TimeOptimal::new(&line, &vm, &am, 10), Err(Error::Sequence { .. })));
    assert!(matches!(TimeOptimal::new(&bezier, &[0.7], &am, 10), Err(Error::Dimension { .. })));
    assert!(matches!(
        TimeOptimal::new(&bezier, &[0.7, f64::NAN], &am, 10),
        Err(Error::NotPositive { .. })
    ));
    assert!(matches!(TimeOptimal::new(&bezier, &vm, &am, 0), Err(Error::Sequence { .. })));
}

#[test]
fn torque_limits_bind_and_gravity_beyond_them_is_not_traversable() {
    use linkwork_description::{robots, urdf::UrdfOptions};
    let model = robots::load("two_link", &UrdfOptions::default()).unwrap().model;
    let waypoints = vec![vec![1.0, 0.3], vec![1.6, -0.5], vec![2.2, 0.4]];
    let p =
        CubicSpline::new(&waypoints, &[0.0, 1.0, 2.0], WaypointVelocities::continuous_at_rest(2))
            .unwrap();
    let (vm, am) = ([3.0, 3.0], [20.0, 20.0]);
    let free = TimeOptimal::new(&p, &vm, &am, 400).unwrap();
    let peak = crate::torque::torques(&model, &free, &[f64::INFINITY; 2], 4000).unwrap().max;
    // Gravity along the path, and at the start.
    let mut data = Data::new(&model);
    let mut hold = [0.0f64; 2];
    for i in 0..=200 {
        let q = p.sample(2.0 * i as f64 / 200.0).position;
        let g = gravity(&model, &mut data, q.as_slice()).unwrap();
        hold[0] = hold[0].max(g[0].abs());
        hold[1] = hold[1].max(g[1].abs());
    }
    let g0 = gravity(&model, &mut data, &waypoints[0]).unwrap()[0].abs();
    assert!(g0 > 1.0, "{g0}");
    // Limits at 80 % of the unconstrained peak (but above gravity along the path).
    let tmax: Vec<f64> = peak.iter().zip(&hold).map(|(p, h)| (0.8 * p).max(1.2 * h)).collect();
    let mut options = TimeOptimalOptions::new(&vm, &am, 400);
    options.torque = Some(TorqueLimits { model: &model, max_torque: &tmax });
    let slow = TimeOptimal::with_options(&p, &options).unwrap();
    assert!(slow.duration() > free.duration());
    let loose: Vec<f64> = tmax.iter().map(|t| t * (1.0 + 1e-9)).collect();
    let report = crate::torque::torques(&model, &slow, &loose, 8000).unwrap();
    assert_eq!(report.first_violation, None);
    assert!(report.max.iter().zip(&tmax).any(|(m, t)| m / t > 0.99), "{:?}", report.max);
    // Below the shoulder's gravity torque at the start the path cannot even begin.
    let weak = [0.5 * g0, tmax[1]];
    options.torque = Some(TorqueLimits { model: &model, max_torque: &weak });
    let err = TimeOptimal::with_options(&p, &options).unwrap_err();
    assert!(
        matches!(&err, Error::NotTraversable { reason, .. } if reason.contains("joint 0 needs")),
        "{err}"
    );
    // The model must match the path.
    let puma = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
    options.torque = Some(TorqueLimits { model: &puma, max_torque: &tmax });
    assert!(matches!(TimeOptimal::with_options(&p, &options), Err(Error::Dimension { .. })));
}
