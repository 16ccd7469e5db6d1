//! The PUMA 560 on its position drives swings its forearm (horizontal at 0.65 m) over a table
//! and pushes the box standing on it: where the box goes, the largest contact force, and the
//! box at rest on the table afterwards.
//!
//! Checks: the arm touches the box, the box moves more than 5 cm and ends at rest on the table.
#![allow(clippy::print_stdout)]

use linkwork_control::System;
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::Pose;
use linkwork_sim::{Ground, Owner, RapierSystem, SceneObject, Shape};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let table = SceneObject::fixed(
        "table",
        Shape::Box { size: [0.5, 1.0, 0.1] },
        Pose::translation_xyz(0.75, 0.2, 0.5),
    );
    let parcel = SceneObject::free(
        "box",
        Shape::Box { size: [0.1, 0.1, 0.1] },
        Pose::translation_xyz(0.7, 0.25, 0.6),
        0.5,
    );
    let mut sim = RapierSystem::builder(model)
        .ground(Ground::default())
        .object(table)
        .object(parcel)
        .build()?;
    let mut q = [-0.3, 0.0, -1.57, 0.0, 0.0, 0.0];
    sim.set_joint_state(&q, &[0.0; 6])?;
    let names = sim.command_interface_names();
    let active: Vec<bool> = names.iter().map(|n| n.ends_with("/position")).collect();
    sim.command_modes_changed(&active)?;
    let mut command = vec![0.0; names.len()];
    let start = sim.object_pose("box")?.translation;
    let (mut first_touch, mut max_force) = (None, 0.0f64);
    for k in 0..3000 {
        // Joint 1 from −0.3 to 0.6 rad over 2 s, then held.
        q[0] = -0.3 + 0.9 * (k as f64 / 2000.0).min(1.0);
        for (j, x) in q.iter().enumerate() {
            command[3 * j] = *x;
        }
        sim.write(k as f64 * 1e-3, 1e-3, &command, &active)?;
        for c in sim
            .contacts()
            .iter()
            .filter(|c| c.on == Owner::Object(1) && matches!(c.by, Owner::Robot(_)))
        {
            first_touch.get_or_insert((k, sim.owner_name(c.by).to_owned()));
            max_force = max_force.max(c.force.norm());
        }
    }
    let end = sim.object_pose("box")?.translation;
    let (tick, link) = first_touch.ok_or("the arm never touched the box")?;
    let moved = (end - start).xy().norm();
    println!(
        "{link} touches the box at t = {:.3} s; largest contact force {max_force:.1} N",
        tick as f64 * 1e-3
    );
    println!(
        "box from ({:.3}, {:.3}, {:.3}) to ({:.3}, {:.3}, {:.3}): {moved:.3} m",
        start.x, start.y, start.z, end.x, end.y, end.z
    );
    assert!(
        moved > 0.05 && (end.z - 0.6).abs() < 0.01 && sim.object_velocity("box")?.norm() < 1e-2
    );
    Ok(())
}
