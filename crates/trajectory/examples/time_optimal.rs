//! Time-optimal path parameterisation (beyond the notes): the PUMA 560 follows a C² cubic spline
//! through five configurations as fast as its joint velocity and acceleration limits allow, and
//! the result never exceeds them — checked exactly on the pieces, not only at the gridpoints.
//! The torques along the motion come from inverse dynamics; with joint torque limits added the
//! motion slows where the arm needs more than they allow, and none is exceeded.
//!
//! `cargo run -p linkwork-trajectory --example time_optimal`
#![allow(clippy::print_stdout)]

use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_trajectory::limits::{Limits, first_violation, max_abs_derivative};
use linkwork_trajectory::torque::torques;
use linkwork_trajectory::{
    CubicSpline, TimeOptimal, TimeOptimalOptions, TorqueLimits, Trajectory, WaypointVelocities,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let waypoints = vec![
        vec![0.0, -0.8, 0.5, 0.0, 0.4, 0.0],
        vec![0.5, -0.5, 0.3, 0.4, 0.2, 0.3],
        vec![1.0, -0.2, -0.1, 0.8, -0.1, 0.9],
        vec![1.3, 0.0, -0.3, 0.4, -0.3, 1.5],
        vec![1.5, 0.1, -0.4, 0.0, -0.2, 2.0],
    ];
    // The path: the spline's parameter runs 0 … 4; only its shape matters here.
    let path = CubicSpline::new(
        &waypoints,
        &[0.0, 1.0, 2.0, 3.0, 4.0],
        WaypointVelocities::continuous_at_rest(6),
    )?;
    let vmax = [1.0, 1.0, 1.2, 2.5, 2.5, 2.5];
    let amax = [2.0, 2.0, 2.5, 6.0, 6.0, 6.0];
    let limits =
        Limits { velocity: Some(vmax.to_vec()), acceleration: Some(amax.to_vec()), jerk: None };
    println!("PUMA 560 along a spline through {} configurations:", waypoints.len());
    let mut previous = f64::INFINITY;
    for intervals in [50, 200, 1000] {
        let motion = TimeOptimal::new(&path, &vmax, &amax, intervals)?;
        assert_eq!(first_violation(&motion, &limits, 1e-9)?, None, "a limit is exceeded");
        let v = max_abs_derivative(&motion, 1);
        let a = max_abs_derivative(&motion, 2);
        let saturated = (0..6)
            .filter(|&k| v[k].value.abs() > 0.999 * vmax[k] || a[k].value.abs() > 0.999 * amax[k])
            .count();
        println!(
            "  {intervals:5} grid intervals: {:.4} s; {saturated} of 6 joints reach a limit somewhere",
            motion.duration()
        );
        assert!(motion.duration() <= previous + 1e-9);
        previous = motion.duration();
    }
    let motion = TimeOptimal::new(&path, &vmax, &amax, 1000)?;
    println!("  the path's own timing (its parameter as time) takes 4 s");
    let tau = torques(&model, &motion, &[f64::INFINITY; 6], 4000)?;
    println!("  peak |τ| (N·m) along the time-optimal motion: {:.2?}", tau.max);
    // Torque limits below those peaks for the first three joints (above gravity on the path).
    let tmax = [5.0, 40.5, 3.0, 1.0, 1.0, 1.0];
    let mut options = TimeOptimalOptions::new(&vmax, &amax, 1000);
    options.torque = Some(TorqueLimits { model: &model, max_torque: &tmax });
    let limited = TimeOptimal::with_options(&path, &options)?;
    assert_eq!(first_violation(&limited, &limits, 1e-9)?, None, "a limit is exceeded");
    let loose: Vec<f64> = tmax.iter().map(|t| t * (1.0 + 1e-9)).collect();
    let tau = torques(&model, &limited, &loose, 4000)?;
    assert_eq!(tau.first_violation, None, "a torque limit is exceeded");
    println!("  with |τ| ≤ {tmax:?} N·m: {:.4} s, peak |τ| {:.2?}", limited.duration(), tau.max);
    Ok(())
}
