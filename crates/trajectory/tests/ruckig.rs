//! Jerk-limited motion against Ruckig: on the 300 seeded 7-DoF problems of
//! `tests/fixtures/ruckig.json` (written by `cargo xtask oracle trajectory` with the `ruckig`
//! Python package), linkwork's durations are no longer than Ruckig's × (1 + 1e-6), every motion
//! ends in its target state, and no limit is exceeded anywhere (exact checks on the pieces).
// The fixture's shape is fixed by its generator: a malformed file is a test failure.
#![allow(clippy::unwrap_used)]

mod common;

use common::ruckig_cases::cases;
use linkwork_trajectory::limits::{Limits, first_violation};
use linkwork_trajectory::{JerkLimited, Synchronization, Trajectory};

#[test]
fn durations_match_ruckig_and_limits_hold() {
    let cases = cases();
    assert!(cases.len() >= 100);
    let mut worst_ratio = 0.0f64;
    for (i, c) in cases.iter().enumerate() {
        let (start, target, limits) = (&c.start, &c.target, &c.limits);
        let motion = JerkLimited::new(start, target, limits, Synchronization::Time)
            .unwrap_or_else(|e| panic!("case {i}: {e}"));
        let want = c.duration;
        let ratio = motion.duration() / want;
        assert!(ratio <= 1.0 + 1e-6, "case {i}: {} s vs Ruckig's {want} s", motion.duration());
        worst_ratio = worst_ratio.max((ratio - 1.0).abs());
        let end = motion.sample(motion.duration());
        for k in 0..7 {
            assert!((end.position[k] - target.position[k]).abs() < 1e-8, "case {i} joint {k}");
            assert!((end.velocity[k] - target.velocity[k]).abs() < 1e-8, "case {i} joint {k}");
            assert!(
                (end.acceleration[k] - target.acceleration[k]).abs() < 1e-8,
                "case {i} joint {k}"
            );
        }
        let bounds = Limits {
            velocity: Some(limits.velocity.clone()),
            acceleration: Some(limits.acceleration.clone()),
            jerk: Some(limits.jerk.clone()),
        };
        // The fixtures keep starts from which every limit can hold (a start whose acceleration
        // carries the velocity past its limit forces an overshoot while braking).
        if let Some(v) = first_violation(&motion, &bounds, 1e-12).unwrap() {
            panic!("case {i}: {v:?}");
        }
    }
    assert!(worst_ratio < 1e-6, "durations agree with Ruckig's to {worst_ratio:e}");
}
