//! The notes' multidimensional trapezoid (lecture 6): six joints move from one configuration to
//! another under their own velocity and acceleration limits, unsynchronised (each as fast as it
//! can), time-synchronised (all arrive with the slowest) and phase-synchronised (a straight line
//! in joint space), next to a jerk-limited S-curve move with the same limits.
//!
//! `cargo run -p linkwork-trajectory --example trapezoid_sync`
#![allow(clippy::print_stdout)]

use linkwork_trajectory::limits::{Limits, first_violation, max_abs_derivative};
use linkwork_trajectory::{JerkLimited, JerkLimits, Synchronization, Trajectory, TrapezoidMove};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // A PUMA-like arm: large proximal joints are slower than the wrist.
    let q0 = [0.0, -0.5, 0.8, 0.0, 0.3, 0.0];
    let q1 = [1.2, 0.4, -0.6, 2.0, -0.9, 3.0];
    let vmax = [1.0, 1.0, 1.2, 3.0, 3.0, 3.0];
    let amax = [2.0, 2.0, 2.5, 8.0, 8.0, 8.0];
    println!("joint:           {}", (1..=6).map(|k| format!("{k:>7}")).collect::<String>());
    let mut durations = Vec::new();
    for sync in [Synchronization::None, Synchronization::Time, Synchronization::Phase] {
        let m = TrapezoidMove::rest_to_rest(&q0, &q1, &vmax, &amax, sync)?;
        let finish: String = (0..6).map(|k| format!("{:7.3}", m.profile(k).duration())).collect();
        println!("{sync:?} finish (s): {finish}   total {:.3} s", m.duration());
        let limits =
            Limits { velocity: Some(vmax.to_vec()), acceleration: Some(amax.to_vec()), jerk: None };
        assert_eq!(first_violation(&m, &limits, 1e-9)?, None, "{sync:?} keeps every limit");
        durations.push(m.duration());
        if sync == Synchronization::Phase {
            // A straight line: at mid-time every joint has covered the same fraction.
            let mid = m.sample(0.5 * m.duration());
            let fractions: Vec<f64> =
                (0..6).map(|k| (mid.position[k] - q0[k]) / (q1[k] - q0[k])).collect();
            println!("  fraction of the distance covered at mid-time: {fractions:.4?}");
            assert!(fractions.iter().all(|f| (f - fractions[0]).abs() < 1e-9));
        }
    }
    assert!((durations[0] - durations[1]).abs() < 1e-12, "time sync waits for the slowest");
    assert!(durations[2] >= durations[1] - 1e-12, "the line is never faster");
    // The same move with a jerk limit: continuous acceleration, a little slower.
    let jerk =
        JerkLimits { velocity: vmax.to_vec(), acceleration: amax.to_vec(), jerk: vec![20.0; 6] };
    let s = JerkLimited::rest_to_rest(&q0, &q1, &jerk, Synchronization::Time)?;
    let peak_jerk = max_abs_derivative(&s, 3);
    println!(
        "jerk-limited (|j| ≤ 20 rad/s³): {:.3} s, peak |jerk| joint 1 {:.3} rad/s³",
        s.duration(),
        peak_jerk[0].value.abs()
    );
    assert!(s.duration() > durations[1]);
    assert!(peak_jerk.iter().all(|e| e.value.abs() <= 20.0 + 1e-9));
    Ok(())
}
