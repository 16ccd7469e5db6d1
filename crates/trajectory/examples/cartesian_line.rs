//! A straight line of the PUMA 560's tool in Cartesian space (lectures 6–7): the line timed by a
//! trapezoid under linear and angular limits, then the notes' Bounded_Deviation turning it into
//! joint-space knots whose straight joint-space segments stay within ε of the line; and a path
//! through three via poses with parabolic blends at the corners, followed by IK.
//!
//! `cargo run -p linkwork-trajectory --example cartesian_line`
#![allow(clippy::print_stdout)]

use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_kinematics::ik::{IkOptions, IkSolver};
use linkwork_kinematics::{Data, forward_kinematics, frame_pose};
use linkwork_trajectory::{
    CartesianLimits, CartesianLine, CartesianViaPath, DeviationOptions, bounded_deviation,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let tool = model.link_frame("tool")?;
    let mut data = Data::new(&model);
    let (qa, qb) = ([0.2, -0.6, 0.4, 0.1, 0.8, 0.0], [0.9, -0.3, 0.1, -0.2, 0.5, 0.4]);
    forward_kinematics(&model, &mut data, &qa);
    let w0 = frame_pose(&model, &data, tool);
    forward_kinematics(&model, &mut data, &qb);
    let w1 = frame_pose(&model, &data, tool);
    let limits = CartesianLimits {
        linear_velocity: 0.25,
        linear_acceleration: 0.5,
        angular_velocity: 0.8,
        angular_acceleration: 1.5,
        jerk: None,
    };
    let line = CartesianLine::new(&w0, &w1, &limits)?;
    let length = (w1.translation - w0.translation).norm();
    println!(
        "line of {length:.4} m from {:.3?} to {:.3?}: {:.3} s at ≤ 0.25 m/s, ≤ 0.8 rad/s",
        w0.translation.as_slice(),
        w1.translation.as_slice(),
        line.duration()
    );
    let (_, v_mid) = line.pose_at(0.5 * line.duration());
    println!("  at mid-time: {:.4} m/s, {:.4} rad/s", v_mid.linear.norm(), v_mid.angular.norm());
    assert!(v_mid.linear.norm() <= 0.25 + 1e-9 && v_mid.angular.norm() <= 0.8 + 1e-9);
    let mut ik = IkSolver::new(&model, IkOptions::default())?;
    println!("Bounded_Deviation:");
    let mut previous = 0;
    for epsilon in [1e-2, 1e-3, 1e-4] {
        let options = DeviationOptions { epsilon, ..DeviationOptions::default() };
        let b = bounded_deviation(&model, tool, (&w0, &w1), &qa, &mut ik, &options)?;
        println!(
            "  ε = {epsilon:.0e} m: {:3} knots, largest remaining deviation {:.2e} m",
            b.parameters.len(),
            b.deviation
        );
        assert!(b.deviation < epsilon && b.parameters.len() > previous);
        previous = b.parameters.len();
    }
    // Via points: w0 → a third pose → w1 → back near w0, corners rounded within 5 mm.
    forward_kinematics(&model, &mut data, &[0.6, -0.2, 0.5, 0.3, 0.6, -0.2]);
    let wm = frame_pose(&model, &data, tool);
    let vias = [w0, wm, w1, w0];
    let path = CartesianViaPath::new(&vias, &limits, Some(5e-3))?;
    let deviations = path.deviations();
    println!(
        "via path through {} poses: {:.3} s; passes the via points at {:.2?} s, within {:.2?} mm",
        vias.len(),
        path.duration(),
        path.via_times(),
        deviations.iter().map(|d| d * 1e3).collect::<Vec<_>>()
    );
    assert!(deviations.iter().all(|d| *d <= 5e-3 + 1e-12));
    // Follow it by IK every 20 ms, each solve seeded with the previous configuration.
    let (mut q, mut worst_step, steps) = (qa.to_vec(), 0.0f64, (path.duration() / 0.02) as usize);
    for i in 0..=steps {
        let (target, _) = path.pose_at(i as f64 * 0.02);
        let report = ik.solve(&model, tool, &target, &q)?;
        assert!(report.converged, "IK failed at t = {}", i as f64 * 0.02);
        let next = ik.solution().to_vec();
        worst_step = next.iter().zip(&q).map(|(a, b)| (a - b).abs()).fold(worst_step, f64::max);
        q = next;
    }
    println!("  tracked by IK at 50 Hz: largest joint step {worst_step:.4} rad");
    Ok(())
}
