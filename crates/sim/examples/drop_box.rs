//! A box dropped on the ground (rapier): it falls 0.4 m, bounces a little, and comes to rest
//! held up by exactly its weight; a ball with restitution 0.6 bounces lower each time.
//!
//! Checks: the box at rest 5 cm above the ground (its half height), the contact force m·g within
//! 1 %, the ball's second bounce lower than its first.
#![allow(clippy::print_stdout)]

use linkwork_control::System;
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::{Pose, Vector3};
use linkwork_sim::{Ground, Owner, RapierSystem, SceneObject, Shape, Surface};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The scene needs a robot: arm2, out of the way.
    let model = robots::load("arm2", &UrdfOptions::default())?.model;
    let crate_box = SceneObject::free(
        "box",
        Shape::Box { size: [0.3, 0.2, 0.1] },
        Pose::from_xyz_rpy([0.0, 0.0, 0.45], [0.2, 0.1, 0.0])?,
        2.0,
    );
    let mut ball = SceneObject::free(
        "ball",
        Shape::Sphere { radius: 0.05 },
        Pose::translation_xyz(1.0, 0.0, 1.0),
        0.2,
    );
    ball.surface = Surface { friction: 0.5, restitution: 0.6 };
    let mut sim = RapierSystem::builder(model)
        .base_pose(Pose::translation_xyz(5.0, 5.0, 2.0))
        .ground(Ground { height: 0.0, surface: Surface { friction: 0.8, restitution: 0.6 } })
        .object(crate_box)
        .object(ball)
        .build()?;
    let n = sim.command_interface_names().len();
    let (command, active) = (vec![0.0; n], vec![false; n]);
    let mut peaks = Vec::new();
    let (mut last_z, mut rising) = (1.0, false);
    println!("   t (s)   box z (m)   ball z (m)");
    for k in 0..2500 {
        sim.write(k as f64 * 1e-3, 1e-3, &command, &active)?;
        let z = sim.object_pose("ball")?.translation.z;
        if rising && z < last_z {
            peaks.push(last_z);
        }
        rising = z > last_z;
        last_z = z;
        if k % 250 == 249 {
            println!(
                "  {:6.3}   {:9.5}   {:10.5}",
                (k + 1) as f64 * 1e-3,
                sim.object_pose("box")?.translation.z,
                z
            );
        }
    }
    let rest = sim.object_pose("box")?.translation;
    let speed = sim.object_velocity("box")?.norm();
    let force: Vector3<f64> =
        sim.contacts().iter().filter(|c| c.on == Owner::Object(0)).map(|c| c.force).sum();
    println!(
        "box at rest: z = {:.5} m, |v| = {speed:.1e} m/s, contact force {:.4} N (m·g = {:.4} N)",
        rest.z,
        force.z,
        2.0 * 9.81
    );
    println!(
        "ball bounce peaks: {:?}",
        peaks.iter().map(|p| format!("{p:.3}")).collect::<Vec<_>>()
    );
    assert!((rest.z - 0.05).abs() < 2e-3, "the box rests on its 0.1 m side");
    assert!(speed < 1e-3 && (force.z - 2.0 * 9.81).abs() < 0.01 * 2.0 * 9.81);
    assert!(peaks.len() >= 2 && peaks[1] < peaks[0], "the ball bounces lower each time");
    Ok(())
}
