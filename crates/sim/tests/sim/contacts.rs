//! Contacts: a dropped box comes to rest held by m·g, friction opposes sliding at μ·N, a
//! contact sensor reads a link's contact wrench.

use linkwork_control::System;
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::{Pose, Vector3};
use linkwork_sim::{Ground, Owner, RapierSystem, SceneObject, Shape, Surface};

fn world(objects: Vec<SceneObject>, ground: Surface) -> RapierSystem {
    let model = robots::load("arm2", &UrdfOptions::default()).unwrap().model;
    let mut b = RapierSystem::builder(model)
        .base_pose(Pose::translation_xyz(5.0, 5.0, 2.0))
        .ground(Ground { height: 0.0, surface: ground });
    for o in objects {
        b = b.object(o);
    }
    b.build().unwrap()
}

/// Steps `sim` for `ticks` of 1 ms with no commands active.
fn settle(sim: &mut RapierSystem, ticks: usize) {
    let n = sim.command_interface_names().len();
    let (command, active) = (vec![0.0; n], vec![false; n]);
    for _ in 0..ticks {
        sim.write(0.0, 1e-3, &command, &active).unwrap();
    }
}

/// The total contact force on object `i` (N, world).
fn force_on(sim: &RapierSystem, i: usize) -> Vector3<f64> {
    sim.contacts().iter().filter(|c| c.on == Owner::Object(i)).map(|c| c.force).sum()
}

#[test]
fn a_dropped_box_comes_to_rest_on_the_ground() {
    let size = [0.2, 0.3, 0.1];
    let drop =
        SceneObject::free("box", Shape::Box { size }, Pose::translation_xyz(0.0, 0.0, 0.5), 2.0);
    let mut sim = world(vec![drop], Surface::default());
    settle(&mut sim, 2000);
    let pose = sim.object_pose("box").unwrap();
    let speed = sim.object_velocity("box").unwrap().norm();
    let f = force_on(&sim, 0);
    println!(
        "box after 2 s: z = {:.5} m, |v| = {speed:.2e} m/s, contact force {f:?}",
        pose.translation.z
    );
    assert!((pose.translation.z - 0.05).abs() < 2e-3, "{}", pose.translation.z);
    assert!(speed < 1e-3, "{speed}");
    // Held up by its weight, no net sideways force.
    assert!((f.z - 2.0 * 9.81).abs() < 0.01 * 2.0 * 9.81, "{f:?}");
    assert!(f.xy().norm() < 1e-3, "{f:?}");
    assert!(sim.contacts().iter().all(|c| c.force.iter().all(|x| x.is_finite())));
    assert!(sim.contacts().iter().any(|c| c.on == Owner::Ground && c.by == Owner::Object(0)));
}

/// The friction read on a sliding box is what decelerates it (its momentum's change), against
/// its motion. rapier's solver (Coulomb model, friction in the relaxation pass) reaches about
/// 0.9 μ·N while sliding — measured 4.416 m/s² for μ g = 4.905 at 1 kHz with 4, 16 iterations or
/// 4 substeps alike; the test allows 0.85 … 1.0 μ.
#[test]
fn friction_opposes_sliding_at_mu_n() {
    let mu = 0.5;
    let surface = Surface { friction: mu, restitution: 0.0 };
    let mut slider = SceneObject::free(
        "puck",
        Shape::Box { size: [0.2, 0.2, 0.1] },
        Pose::translation_xyz(0.0, 0.0, 0.05),
        1.0,
    );
    slider.surface = surface;
    slider.velocity = Vector3::new(2.0, 0.0, 0.0);
    let mut sim = world(vec![slider], surface);
    let _ = 0;
    settle(&mut sim, 50);
    let v0 = sim.object_velocity("puck").unwrap().x;
    let f = force_on(&sim, 0);
    settle(&mut sim, 100);
    let v1 = sim.object_velocity("puck").unwrap().x;
    let deceleration = (v0 - v1) / 0.1;
    println!(
        "sliding at {v0:.3} m/s: deceleration {deceleration:.4} m/s² (μg = {:.4}), contact force {f:?}",
        mu * 9.81
    );
    assert!(v1 > 0.0, "still sliding: {v1}");
    assert!((f.z - 9.81).abs() < 0.01 * 9.81, "{f:?}");
    // The friction force is on the puck, against its motion, and is what decelerates it.
    assert!(f.x < 0.0 && (-f.x - deceleration).abs() < 0.01 * deceleration, "{f:?}");
    let effective = -f.x / f.z;
    assert!((0.85 * mu..=1.0 * mu).contains(&effective), "effective μ {effective}");
}
