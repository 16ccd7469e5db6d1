//! Time-optimal path parameterisation against TOPP-RA: on the 16 seeded 7-DoF paths of
//! `tests/fixtures/toppra.json` (written by `cargo xtask oracle trajectory` with the `toppra`
//! Python package; 12 under velocity and acceleration limits, 4 Panda paths with torque limits
//! through Pinocchio's RNEA), linkwork builds the same spline (to 1e-9), its durations at 1000
//! intervals are no longer than TOPP-RA's at 5000 gridpoints × 1.01, and no limit is exceeded
//! anywhere: exactly on the polynomial pieces for velocity and acceleration, and on 10 000 torque
//! samples (to rounding, 1e-9 relative; also at 100 intervals; see the `topp` module docs for the
//! torque bound).
#![allow(missing_docs, clippy::unwrap_used, clippy::needless_range_loop)]

mod common;

use common::toppra_cases::{cases, panda};
use linkwork_testkit::MaxAbs;
use linkwork_trajectory::limits::{Limits, first_violation};
use linkwork_trajectory::torque::torques;
use linkwork_trajectory::{TimeOptimal, TimeOptimalOptions, TorqueLimits, Trajectory};

#[test]
fn the_path_is_scipys_clamped_spline() {
    for (i, c) in cases().iter().enumerate() {
        let (s, [q, d1, d2]) = &c.probe;
        for (k, &sk) in s.iter().enumerate() {
            let p = c.path.sample(sk);
            for j in 0..7 {
                assert!((p.position[j] - q[k][j]).abs() < 1e-9, "case {i} s {sk} joint {j}");
                assert!((p.velocity[j] - d1[k][j]).abs() < 1e-9, "case {i} s {sk} joint {j}");
                assert!((p.acceleration[j] - d2[k][j]).abs() < 1e-9, "case {i} s {sk} joint {j}");
            }
        }
    }
}

#[test]
fn durations_within_one_percent_of_toppra_and_no_limit_exceeded() {
    let panda = panda();
    let cases = cases();
    assert!(cases.len() >= 10);
    let (mut ratios, mut same_grid) = (Vec::new(), Vec::new());
    for (i, c) in cases.iter().enumerate() {
        let mut options = TimeOptimalOptions::new(&c.max_velocity, &c.max_acceleration, 1000);
        options.torque =
            c.max_torque.as_deref().map(|max_torque| TorqueLimits { model: &panda, max_torque });
        let motion = TimeOptimal::with_options(&c.path, &options).unwrap();
        let ratio = motion.duration() / c.toppra_5000;
        assert!(
            ratio <= 1.01,
            "case {i}: {} s vs TOPP-RA's {} s",
            motion.duration(),
            c.toppra_5000
        );
        ratios.push(ratio);
        same_grid.push(motion.duration() / c.toppra_1000);
        let end = motion.sample(motion.duration());
        let last = c.waypoints.last().unwrap();
        for j in 0..7 {
            assert!((end.position[j] - last[j]).abs() < 1e-9, "case {i} joint {j}");
            assert!(end.velocity[j].abs() < 1e-6, "case {i} joint {j}");
        }
        let limits = Limits {
            velocity: Some(c.max_velocity.clone()),
            acceleration: Some(c.max_acceleration.clone()),
            jerk: None,
        };
        if let Some(v) = first_violation(&motion, &limits, 1e-9).unwrap() {
            panic!("case {i}: {v:?}");
        }
        if let Some(tmax) = &c.max_torque {
            // Rounding only: the torque bound keeps a margin for the cubic remainder.
            let loose: Vec<f64> = tmax.iter().map(|t| t * (1.0 + 1e-9)).collect();
            let report = torques(&panda, &motion, &loose, 10_000).unwrap();
            assert_eq!(report.first_violation, None, "case {i}");
            // Also on a coarse grid, where the remainder is a thousand times larger.
            let mut coarse = options;
            coarse.intervals = 100;
            let rough = TimeOptimal::with_options(&c.path, &coarse).unwrap();
            let report_coarse = torques(&panda, &rough, &loose, 10_000).unwrap();
            assert_eq!(report_coarse.first_violation, None, "case {i} at 100 intervals");
            // The torque limits bind: the result is not merely kinematically limited.
            let ratios: Vec<f64> = report.max.iter().zip(tmax).map(|(m, t)| m / t).collect();
            assert!(ratios.iter().all(|r| r.is_finite()), "case {i}: {ratios:?}");
            let peak = ratios.max_abs();
            assert!(peak > 0.99, "case {i}: peak torque ratio {peak}");
        }
    }
    let summary = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        format!("min {:.5}, median {:.5}, max {:.5}", v[0], v[v.len() / 2], v[v.len() - 1])
    };
    eprintln!("duration / TOPP-RA's at 5000 gridpoints: {}", summary(ratios));
    eprintln!("duration / TOPP-RA's at 1000 gridpoints: {}", summary(same_grid));
}
