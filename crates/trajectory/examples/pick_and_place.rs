//! The notes' pick-and-place (lecture 6): pick at rest, lift off slowly, transfer through two
//! waypoints at full speed without stopping, set down slowly, place at rest — on the PUMA 560,
//! with the tool positions from forward kinematics and the torques from inverse dynamics.
//!
//! `cargo run -p linkwork-trajectory --example pick_and_place`
#![allow(clippy::print_stdout)]

use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_kinematics::{Data, forward_kinematics, frame_pose};
use linkwork_trajectory::limits::{Limits, first_violation};
use linkwork_trajectory::torque::torques;
use linkwork_trajectory::{JerkLimits, PickAndPlace, PickAndPlaceSpec, Trajectory};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let tool = model.link_frame("tool")?;
    let spec = PickAndPlaceSpec {
        pick: vec![0.0, -0.3, 0.9, 0.0, 0.9, 0.0],
        lift_off: vec![0.0, -0.4, 0.8, 0.0, 1.1, 0.0],
        via: vec![vec![0.5, -0.6, 0.6, 0.0, 1.2, 0.3], vec![1.1, -0.6, 0.6, 0.0, 1.2, 0.6]],
        set_down: vec![1.5, -0.4, 0.8, 0.0, 1.1, 0.8],
        place: vec![1.5, -0.3, 0.9, 0.0, 0.9, 0.8],
    };
    let full =
        JerkLimits { velocity: vec![1.5; 6], acceleration: vec![4.0; 6], jerk: vec![40.0; 6] };
    let approach =
        JerkLimits { velocity: vec![0.2; 6], acceleration: vec![0.6; 6], jerk: vec![6.0; 6] };
    let motion = PickAndPlace::new(&spec, &full, &approach)?;
    let names = ["lift-off", "transfer 1", "transfer 2", "transfer 3", "set-down"];
    let mut data = Data::new(&model);
    println!(
        "pick-and-place on the PUMA 560: {:.3} s in {} legs",
        motion.duration(),
        motion.legs().len()
    );
    for (k, leg) in motion.legs().iter().enumerate() {
        let t = motion.starts()[k];
        let s = motion.sample(t);
        forward_kinematics(&model, &mut data, s.position.as_slice());
        let p = frame_pose(&model, &data, tool).translation;
        println!(
            "  {:<10} from t = {t:6.3} s, {:.3} s long, tool at [{:.3}, {:.3}, {:.3}] m, |q̇| = {:.3} rad/s",
            names[k],
            leg.duration(),
            p.x,
            p.y,
            p.z,
            s.velocity.norm()
        );
    }
    let bound = |l: &JerkLimits| Limits {
        velocity: Some(l.velocity.clone()),
        acceleration: Some(l.acceleration.clone()),
        jerk: Some(l.jerk.clone()),
    };
    let legs = motion.legs();
    assert_eq!(first_violation(&legs[0], &bound(&approach), 1e-9)?, None);
    assert_eq!(first_violation(&legs[legs.len() - 1], &bound(&approach), 1e-9)?, None);
    assert_eq!(first_violation(&motion, &bound(&full), 1e-9)?, None);
    // No stop at the waypoints of the transfer.
    assert!(motion.sample(motion.starts()[2]).velocity.norm() > 0.1);
    let tau = torques(&model, &motion, &[f64::INFINITY; 6], 4000)?;
    println!("  peak |τ| (N·m): {:.2?}", tau.max);
    Ok(())
}
