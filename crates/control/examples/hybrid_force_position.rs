//! Hybrid control of force and position (lecture 9): the PUMA 560's tool, 1 cm above a table,
//! presses on it with 20 N along the table's normal while it slides 12.8 cm along it and keeps
//! its orientation — force along z of the compliance frame, position along the others. The
//! table is a stiff frictional contact of the forward-dynamics plant (2·10⁴ N/m, μ = 0.3),
//! which reports its wrench as a wrist force–torque sensor.
//!
//! Checks: after the impact the normal force stays within 1 N of 20 N; the tool stays on its
//! line within the friction's dead band (μ f_n / K) plus 1 mm.
#![allow(clippy::print_stdout)]

use linkwork_control::{
    ContactPlane, ControllerManager, DynamicsSystem, Hardware, HybridController, HybridGains,
};
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::{Pose, Rotation3, Vector3};
use linkwork_trajectory::{CartesianLimits, CartesianLine};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let q0 = [0.1, 0.2, -0.4, 0.4, 0.6, -0.3];
    let tool = model.frame_index("tool")?;
    let start = model.frame_pose_at(&q0, tool);
    let table = start.translation.z - 0.01;
    let plane = ContactPlane {
        frame: "tool".into(),
        point: Vector3::new(0.0, 0.0, table),
        normal: Vector3::z(),
        stiffness: 2e4,
        damping: 100.0,
        friction: 0.3,
        slip_velocity: 1e-3,
    };
    let mut plant = DynamicsSystem::new(model.clone())?.with_contact(plane.clone())?;
    plant.set_state(&q0, &[0.0; 6])?;
    let mut hw = Hardware::new(plant)?;
    hw.configure()?;
    hw.activate()?;
    let mut m = ControllerManager::new(hw, 1000.0)?;
    let end = Pose::new(start.rotation, start.translation + Vector3::new(-0.1, 0.08, 0.0));
    let limits = CartesianLimits {
        linear_velocity: 0.2,
        linear_acceleration: 1.0,
        angular_velocity: 1.0,
        angular_acceleration: 4.0,
        jerk: None,
    };
    let line = CartesianLine::new(&start, &end, &limits)?;
    let duration = line.duration();
    let gains = HybridGains {
        stiffness: [4000.0, 4000.0, 0.0, 2.0, 2.0, 2.0],
        damping: [400.0, 400.0, 0.0, 0.018, 0.018, 0.018],
        force_p: 0.5,
        force_i: 20.0,
        force_damping: [0.0, 0.0, 200.0, 0.0, 0.0, 0.0],
        joint_damping: 0.005,
    };
    let c = HybridController::new(
        "hybrid",
        model.clone(),
        "tool",
        "tool",
        Rotation3::identity(),
        [true, true, false, true, true, true],
        gains,
        [0.0, 0.0, -20.0, 0.0, 0.0, 0.0],
        Box::new(CartesianLine::new(&start, &end, &limits)?),
    )?;
    let id = m.load(Box::new(c), 1)?;
    m.activate(id)?;
    let states = m.hardware().states();
    let force = ["tool/force.x", "tool/force.y", "tool/force.z"].map(|n| states.handle(n));
    let force = [force[0].clone()?, force[1].clone()?, force[2].clone()?];
    let joints = (1..=6)
        .map(|k| states.handle(&format!("joint{k}/position")))
        .collect::<Result<Vec<_>, _>>()?;
    let (mut contact, mut worst_force, mut worst_line) = (None, 0.0f64, 0.0f64);
    let ticks = ((duration + 1.0) * 1000.0) as usize;
    println!("time (s)   normal force (N)   tool x, y (m)");
    for k in 0..ticks {
        m.tick()?;
        let t = k as f64 * 1e-3;
        let s = m.hardware().states();
        let q: Vec<f64> = joints.iter().map(|h| s.get(*h)).collect();
        let pose = model.frame_pose_at(&q, tool);
        let sensed =
            pose.rotation * Vector3::new(s.get(force[0]), s.get(force[1]), s.get(force[2]));
        if contact.is_none() && sensed.z > 0.0 {
            contact = Some(t);
        }
        if k % 250 == 0 {
            println!(
                "{t:7.3}    {:10.3}         {:.4}, {:.4}",
                sensed.z, pose.translation.x, pose.translation.y
            );
        }
        if t > 0.5 {
            worst_force = worst_force.max((sensed.z - 20.0).abs());
            let want = line.pose_at(t).0.translation;
            worst_line = worst_line.max((pose.translation - want).xy().norm());
        }
    }
    let dead_band = plane.friction * 20.0 / gains.stiffness[0];
    println!(
        "contact at {:.3} s; after 0.5 s the normal force within {worst_force:.3} N of 20 N, the tool within {worst_line:.2e} m of its line (dead band μ f_n / K = {dead_band:.1e} m)",
        contact.unwrap_or(f64::NAN)
    );
    assert!(contact.is_some_and(|t| t < 0.3));
    assert!(worst_force < 1.0 && worst_line < dead_band + 1e-3);
    Ok(())
}
