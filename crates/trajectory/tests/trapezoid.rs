//! Trapezoidal profiles: durations from the closed forms, limits held on dense samples, the
//! boundary states reached, synchronisation in time and in phase, and typed errors.

use linkwork_geometry::random::Rng;
use linkwork_testkit::MaxAbs;
use linkwork_trajectory::{Error, Synchronization, Trajectory, Trapezoid, TrapezoidMove};

/// Samples `p` densely and checks |v| ≤ vmax, |a| ≤ amax and that position integrates velocity.
fn check_limits(p: &Trapezoid, vmax: f64, amax: f64) {
    let n = 2000;
    let t_end = p.duration();
    let mut previous = p.eval(0.0);
    for i in 1..=n {
        let t = t_end * i as f64 / n as f64;
        let s = p.eval(t);
        assert!(s[1].abs() <= vmax * (1.0 + 1e-12), "v {} > {vmax} at {t}", s[1]);
        assert!(s[2].abs() <= amax * (1.0 + 1e-12), "a {} > {amax} at {t}", s[2]);
        // Trapezoidal rule on the velocity: exact within a phase, off by at most a·dt² across
        // a switch.
        let dt = t_end / n as f64;
        let step = 0.5 * (previous[1] + s[1]) * dt;
        assert!((s[0] - previous[0] - step).abs() <= amax * dt * dt + 1e-12, "at {t}");
        previous = s;
    }
}

#[test]
fn rest_to_rest_durations_are_the_closed_forms() {
    // Trapezoid: D ≥ v²/a, T = D/v + v/a.
    let p = Trapezoid::new(0.0, 3.0, 0.0, 0.0, 1.0, 2.0).unwrap();
    assert!((p.duration() - (3.0 / 1.0 + 1.0 / 2.0)).abs() < 1e-12);
    assert_eq!(p.cruise_velocity(), 1.0);
    let [t1, t2, t3] = p.phases();
    assert!((t1 - 0.5).abs() < 1e-15 && (t3 - 0.5).abs() < 1e-15 && (t2 - 2.5).abs() < 1e-12);
    // Triangle: T = 2 √(D/a), peak √(D a).
    let p = Trapezoid::new(1.0, 0.8, 0.0, 0.0, 1.0, 2.0).unwrap();
    assert!((p.duration() - 2.0 * (0.2f64 / 2.0).sqrt()).abs() < 1e-12);
    assert!((p.cruise_velocity() + (0.2f64 * 2.0).sqrt()).abs() < 1e-12);
    let end = p.eval(p.duration());
    assert!((end[0] - 0.8).abs() < 1e-14 && end[1].abs() < 1e-14);
    let mut rng = Rng::seed_from_u64(1);
    for _ in 0..200 {
        let (q0, q1) = (rng.uniform_range(-3.0, 3.0), rng.uniform_range(-3.0, 3.0));
        let (v, a) = (rng.uniform_range(0.2, 3.0), rng.uniform_range(0.2, 6.0));
        let d = (q1 - q0).abs();
        let want = if d >= v * v / a { d / v + v / a } else { 2.0 * (d / a).sqrt() };
        let p = Trapezoid::new(q0, q1, 0.0, 0.0, v, a).unwrap();
        assert!((p.duration() - want).abs() < 1e-9, "{} vs {want}", p.duration());
        check_limits(&p, v, a);
    }
}

#[test]
fn boundary_velocities_are_met_and_the_profile_is_no_slower_than_a_stop_and_go() {
    let mut rng = Rng::seed_from_u64(2);
    for _ in 0..500 {
        let (v, a) = (rng.uniform_range(0.5, 2.0), rng.uniform_range(0.5, 4.0));
        let (q0, q1) = (rng.uniform_range(-2.0, 2.0), rng.uniform_range(-2.0, 2.0));
        let (v0, v1) = (rng.uniform_range(-v, v), rng.uniform_range(-v, v));
        let p = Trapezoid::new(q0, q1, v0, v1, v, a).unwrap();
        let (s, e) = (p.eval(0.0), p.eval(p.duration()));
        assert!((s[0] - q0).abs() < 1e-14 && (s[1] - v0).abs() < 1e-14);
        assert!((e[0] - q1).abs() < 1e-9 && (e[1] - v1).abs() < 1e-9, "{e:?} vs {q1} {v1}");
        check_limits(&p, v, a);
        // Braking to rest, moving rest to rest and accelerating to v1 is one admissible motion;
        // the time-optimal profile cannot be slower.
        let brake = v0.abs() / a;
        let q_stop = q0 + v0 * brake - 0.5 * v0.signum() * a * brake * brake;
        let launch = v1.abs() / a;
        let q_launch = q1 - v1 * launch + 0.5 * v1.signum() * a * launch * launch;
        let middle = Trapezoid::new(q_stop, q_launch, 0.0, 0.0, v, a).unwrap();
        assert!(p.duration() <= brake + middle.duration() + launch + 1e-12);
    }
    let err = Trapezoid::new(0.0, 1.0, 2.0, 0.0, 1.0, 1.0).unwrap_err();
    assert!(matches!(err, Error::Infeasible { joint: 0, .. }), "{err}");
}

#[test]
fn stretched_profiles_take_the_requested_time() {
    let mut rng = Rng::seed_from_u64(3);
    for _ in 0..300 {
        let (v, a) = (rng.uniform_range(0.5, 2.0), rng.uniform_range(0.5, 4.0));
        let (q0, q1) = (rng.uniform_range(-2.0, 2.0), rng.uniform_range(-2.0, 2.0));
        let fastest = Trapezoid::new(q0, q1, 0.0, 0.0, v, a).unwrap();
        let t = fastest.duration() * rng.uniform_range(1.0, 3.0);
        let p = Trapezoid::with_duration((q0, q1), (0.0, 0.0), (v, a), t).unwrap();
        assert!((p.duration() - t).abs() < 1e-9 * t);
        let e = p.eval(t);
        assert!((e[0] - q1).abs() < 1e-9 && e[1].abs() < 1e-9);
        check_limits(&p, v, a);
    }
    let err = Trapezoid::with_duration((0.0, 1.0), (0.0, 0.0), (1.0, 1.0), 1.0).unwrap_err();
    assert!(matches!(err, Error::Infeasible { .. }), "faster than time-optimal: {err}");
}

#[test]
fn synchronised_joints_finish_together_and_phase_sync_stays_on_the_line() {
    let mut rng = Rng::seed_from_u64(4);
    for _ in 0..100 {
        let n = 6;
        let q0: Vec<f64> = (0..n).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
        let q1: Vec<f64> = (0..n).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
        let vm: Vec<f64> = (0..n).map(|_| rng.uniform_range(0.5, 3.0)).collect();
        let am: Vec<f64> = (0..n).map(|_| rng.uniform_range(0.5, 6.0)).collect();
        let fastest: Vec<f64> = (0..n)
            .map(|k| Trapezoid::new(q0[k], q1[k], 0.0, 0.0, vm[k], am[k]).unwrap().duration())
            .collect();
        let slowest = fastest.max_abs();
        let free = TrapezoidMove::rest_to_rest(&q0, &q1, &vm, &am, Synchronization::None).unwrap();
        let time = TrapezoidMove::rest_to_rest(&q0, &q1, &vm, &am, Synchronization::Time).unwrap();
        let phase =
            TrapezoidMove::rest_to_rest(&q0, &q1, &vm, &am, Synchronization::Phase).unwrap();
        assert!((free.duration() - slowest).abs() < 1e-12);
        assert!((time.duration() - slowest).abs() < 1e-12);
        assert!(phase.duration() >= slowest - 1e-12, "a line cannot beat the slowest joint");
        for k in 0..n {
            assert!((free.profile(k).duration() - fastest[k]).abs() < 1e-12);
            assert!((time.profile(k).duration() - slowest).abs() < 1e-9, "joint {k} arrives late");
            for m in [&time, &phase] {
                let p = m.profile(k);
                let e = p.eval(m.duration());
                assert!((e[0] - q1[k]).abs() < 1e-9 && e[1].abs() < 1e-9);
                check_limits(p, vm[k], am[k]);
            }
        }
        // Phase: q(t) − q0 = s(t) (q1 − q0) with one s for all joints.
        for i in 0..=100 {
            let x = phase.sample(phase.duration() * i as f64 / 100.0);
            let s = (x.position[0] - q0[0]) / (q1[0] - q0[0]);
            for k in 0..n {
                assert!((x.position[k] - q0[k] - s * (q1[k] - q0[k])).abs() < 1e-9, "joint {k}");
            }
        }
    }
}

#[test]
fn time_synchronised_moves_between_moving_states() {
    let mut rng = Rng::seed_from_u64(5);
    let mut checked = 0;
    for _ in 0..200 {
        let n = 5;
        let q0: Vec<f64> = (0..n).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
        let q1: Vec<f64> = (0..n).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
        let vm: Vec<f64> = (0..n).map(|_| rng.uniform_range(0.5, 3.0)).collect();
        let am: Vec<f64> = (0..n).map(|_| rng.uniform_range(0.5, 6.0)).collect();
        // Boundary velocities within a third of the limit.
        let v0: Vec<f64> = vm.iter().map(|v| v * rng.uniform_range(-0.3, 0.3)).collect();
        let v1: Vec<f64> = vm.iter().map(|v| v * rng.uniform_range(-0.3, 0.3)).collect();
        let Ok(m) = TrapezoidMove::new((&q0, &v0), (&q1, &v1), &vm, &am, Synchronization::Time)
        else {
            // Some boundary pairs leave no common duration (a joint that must overshoot
            // cannot be slowed to every time); those are typed errors, checked below.
            continue;
        };
        checked += 1;
        let slowest = (0..n)
            .map(|k| Trapezoid::new(q0[k], q1[k], v0[k], v1[k], vm[k], am[k]).unwrap().duration())
            .collect::<Vec<f64>>()
            .max_abs();
        assert!(m.duration() >= slowest - 1e-12);
        for k in 0..n {
            let p = m.profile(k);
            assert!((p.duration() - m.duration()).abs() < 1e-9, "joint {k} arrives with the rest");
            let (start, end) = (p.eval(0.0), p.eval(m.duration()));
            assert!((start[0] - q0[k]).abs() < 1e-12 && (start[1] - v0[k]).abs() < 1e-12);
            assert!((end[0] - q1[k]).abs() < 1e-9 && (end[1] - v1[k]).abs() < 1e-9, "joint {k}");
            check_limits(p, vm[k], am[k]);
        }
    }
    assert!(checked > 100, "only {checked} of 200 moves were feasible");
}

#[test]
fn bad_input_names_the_joint() {
    let ok = [1.0, 1.0];
    let err = TrapezoidMove::rest_to_rest(
        &[0.0, 0.0],
        &[1.0, 1.0],
        &[1.0, 0.0],
        &ok,
        Synchronization::Time,
    )
    .unwrap_err();
    assert!(matches!(&err, Error::NotPositive { what, .. } if what == "max_velocity[1]"), "{err}");
    let err =
        TrapezoidMove::rest_to_rest(&[0.0, f64::NAN], &[1.0, 1.0], &ok, &ok, Synchronization::Time)
            .unwrap_err();
    assert!(matches!(&err, Error::NotFinite { what, .. } if what == "q0[1]"), "{err}");
    let err = TrapezoidMove::rest_to_rest(&[0.0], &[1.0, 1.0], &ok, &ok, Synchronization::Time)
        .unwrap_err();
    assert!(matches!(err, Error::Dimension { .. }));
    let err = TrapezoidMove::new(
        (&[0.0, 0.0], &[0.0, 0.5]),
        (&[1.0, 1.0], &[0.0, 0.0]),
        &ok,
        &ok,
        Synchronization::Phase,
    )
    .unwrap_err();
    assert!(matches!(err, Error::Infeasible { joint: 1, .. }), "{err}");
    let err = TrapezoidMove::new(
        (&[0.0, 0.0], &[0.0, 0.0]),
        (&[1.0, 1.0], &[0.0, 0.3]),
        &ok,
        &ok,
        Synchronization::None,
    )
    .unwrap_err();
    assert!(matches!(err, Error::Infeasible { joint: 1, .. }), "{err}");
    let err = Trapezoid::new(0.0, 1.0, 0.0, 0.0, 1.0, -2.0).unwrap_err();
    assert!(matches!(err, Error::NotPositive { .. }));
}
