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

/// Mesh collision shapes enter as the convex hull of the file's vertices (read by the loader
/// the caller gives; the library reads no files): the block (a unit-cube STL scaled to 0.2 m)
/// lands with its centre 0.1 m above the ground, the cylinder foot (0.3 m along z) 0.15 m;
/// without a loader the mesh is left out, listed, and the block falls through.
#[test]
fn mesh_and_cylinder_collisions_land_on_the_ground() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mesh_slider.urdf");
    let model =
        linkwork_description::urdf::read_urdf_file(&path, &UrdfOptions::default()).unwrap().model;
    let land = |loader: bool| {
        let mut b = RapierSystem::builder(model.clone()).ground(Ground::default());
        if loader {
            b = b.mesh_loader(Box::new(|p, s| linkwork_description::read_mesh_vertices(p, s).ok()));
        }
        let mut sim = b.build().unwrap();
        settle(&mut sim, 1500);
        let z = |l: &str| sim.link_pose(l).unwrap().translation.z;
        (
            z("block"),
            z("foot"),
            sim.skipped_meshes().to_vec(),
            sim.link_contact_wrench("block").unwrap(),
        )
    };
    let (block, foot, skipped, (force, _)) = land(true);
    println!(
        "block at z = {block:.4}, foot at z = {foot:.4}, contact force on the block {force:?}"
    );
    assert!(skipped.is_empty(), "{skipped:?}");
    assert!((block - 0.1).abs() < 3e-3, "{block}");
    assert!((foot - 0.15).abs() < 3e-3, "{foot}");
    assert!((force.z - 2.0 * 9.81).abs() < 0.02 * 2.0 * 9.81, "{force:?}");
    let (block, _, skipped, _) = land(false);
    assert_eq!(skipped, vec!["block: cube_binary.stl".to_owned()]);
    assert!(block < -1.0, "{block}");
}

/// The 12-DoF biped on a floating base, its joints held at zero by the position drives, stands
/// on the ground: its weight on its feet, the CoP of the foot contacts (from the points, and
/// from the feet's contact wrench sensors as a controller would see them) inside the feet.
#[test]
fn a_standing_biped_has_its_cop_inside_its_feet() {
    let model = robots::load("biped", &UrdfOptions::floating()).unwrap().model;
    let q0 = model.neutral();
    let sole = model.frame_pose_at(&q0, model.frame_index("l_sole").unwrap()).translation.z;
    let mut sim = RapierSystem::builder(model.clone())
        .base_pose(Pose::translation_xyz(0.0, 0.0, -sole + 0.002))
        .ground(Ground::default())
        .contact_sensor("l_foot")
        .contact_sensor("r_foot")
        .force_torque_sensor("l_ankle_ft", "l_ankle_roll")
        .build()
        .unwrap();
    let names = sim.command_interface_names();
    let active: Vec<bool> = names.iter().map(|n| n.ends_with("/position")).collect();
    sim.command_modes_changed(&active).unwrap();
    let command = vec![0.0; names.len()];
    for _ in 0..1500 {
        sim.write(0.0, 1e-3, &command, &active).unwrap();
    }
    let states = sim.state_interface_names();
    let mut values = vec![0.0; states.len()];
    sim.read(1.5, 1e-3, &mut values).unwrap();
    let at = |n: &str| values[states.iter().position(|s| s == n).unwrap()];
    // The base stands still at its height.
    let base_z = at("root_joint/position.z");
    assert!((base_z - (-sole)).abs() < 5e-3, "{base_z} vs {}", -sole);
    assert!(at("root_joint/linear_velocity.z").abs() < 1e-2);
    // Weight on the feet.
    let feet: Vec<_> = sim.contacts().iter().filter(|c| c.by == Owner::Ground).collect();
    let fz: f64 = feet.iter().map(|c| c.force.z).sum();
    let weight = model.total_mass() * 9.81;
    assert!((fz - weight).abs() < 0.02 * weight, "{fz} vs {weight}");
    let on_feet: Vec<&str> = feet.iter().map(|c| sim.owner_name(c.on)).collect();
    assert!(on_feet.iter().all(|n| *n == "l_foot" || *n == "r_foot"), "{on_feet:?}");
    // CoP from the points.
    let cop = feet.iter().fold(Vector3::zeros(), |s, c| s + c.point * c.force.z) / fz;
    // CoP from the two wrench sensors (link axes, about the link origins): back to the world.
    let mut from_sensors = Vector3::zeros();
    let mut total = 0.0;
    for foot in ["l_foot", "r_foot"] {
        let pose = sim.link_pose(foot).unwrap();
        let f = pose.rotation
            * Vector3::new(
                at(&format!("{foot}/force.x")),
                at(&format!("{foot}/force.y")),
                at(&format!("{foot}/force.z")),
            );
        let t = pose.rotation
            * Vector3::new(
                at(&format!("{foot}/torque.x")),
                at(&format!("{foot}/torque.y")),
                at(&format!("{foot}/torque.z")),
            );
        // On the ground plane z = 0: p_x = o_x + (−o_z f_x − τ_y) / f_z, p_y = o_y + (τ_x − o_z f_y) / f_z.
        let o = pose.translation;
        let p = Vector3::new(o.x + (-o.z * f.x - t.y) / f.z, o.y + (t.x - o.z * f.y) / f.z, 0.0);
        from_sensors += p * f.z;
        total += f.z;
    }
    from_sensors /= total;
    // The support polygon's bounding box: the contact points.
    let (lo, hi) = feet.iter().fold(
        (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)),
        |(lo, hi), c| (lo.inf(&c.point), hi.sup(&c.point)),
    );
    println!(
        "biped: {} contact points, Σf_z = {fz:.3} N (weight {weight:.3}), CoP {:.4?} (sensors {:.4?}), feet span x {:.3}…{:.3}, y {:.3}…{:.3}",
        feet.len(),
        cop.as_slice(),
        from_sensors.as_slice(),
        lo.x,
        hi.x,
        lo.y,
        hi.y
    );
    assert!(feet.len() >= 8);
    // The left ankle's F/T sensor (floating base: the RNEA runs on the free-flyer model) carries
    // what the ground pushes on the left foot less the foot's own weight.
    let x_wj = sim.link_pose("l_foot").unwrap();
    let f = x_wj.rotation
        * Vector3::new(
            at("l_ankle_ft/force.x"),
            at("l_ankle_ft/force.y"),
            at("l_ankle_ft/force.z"),
        );
    let left: f64 =
        feet.iter().filter(|c| sim.owner_name(c.on) == "l_foot").map(|c| c.force.z).sum();
    let foot_weight = 0.06934 * 9.81;
    println!(
        "left ankle F/T: f_z = {:.4} N (ground on the foot {left:.4} N, foot {foot_weight:.4} N)",
        -f.z
    );
    // The joint pushes the foot down onto the ground: −f_z = ground − foot weight.
    assert!((-f.z - (left - foot_weight)).abs() < 0.02 * left, "{f:?} {left}");
    assert!((cop.xy() - from_sensors.xy()).norm() < 2e-3, "{cop:?} {from_sensors:?}");
    for p in [cop, from_sensors] {
        assert!(p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y, "{p:?}");
    }
}

/// A grasp makes the box part of the link: the arm swinging under gravity with it held moves
/// as linkwork-dynamics' model with the box on the tool does (and not as the bare arm); a
/// release lets it go where it is, at the speed the tool gave it.
#[test]
fn a_grasped_box_swings_with_the_arm_and_falls_when_released() {
    use linkwork_control::{DynamicsSystem, Integrator};
    use linkwork_description::{Inertial, Joint, JointType, Link, Model, Origin, RootJoint};
    let arm = robots::load("arm2", &UrdfOptions::default()).unwrap().model;
    let base = Pose::translation_xyz(5.0, 5.0, 2.0);
    // The box's centre 5 cm beyond the tool (at 1 m along link 2) with q = (0.2, 0.3).
    let q0 = [0.2, 0.3];
    let (c1, s1, c12, s12) = (0.2f64.cos(), 0.2f64.sin(), 0.5f64.cos(), 0.5f64.sin());
    // The joints turn about −y: the arm moves in the x–z plane.
    let tip = Vector3::new(0.5 * c1 + 0.55 * c12, 0.0, 0.5 * s1 + 0.55 * s12);
    let at = base * Pose::translation_xyz(tip.x, tip.y, tip.z);
    let size = [0.04, 0.04, 0.04];
    let mass = 1.5;
    let box_ = SceneObject::free("box", Shape::Box { size }, at, mass);
    let mut sim = RapierSystem::builder(arm.clone())
        .base_pose(base)
        .object(box_)
        .robot_collisions(false, Surface::default())
        .build()
        .unwrap();
    sim.set_joint_state(&q0, &[0.0, 0.0]).unwrap();
    assert!(sim.release("box").is_err(), "nothing is held yet");
    sim.grasp("box", "tool").unwrap();
    assert!(sim.grasp("box", "tool").is_err(), "held twice");
    assert!(sim.grasp("nothing", "tool").is_err());
    assert_eq!(sim.held_objects().collect::<Vec<_>>(), ["box"]);
    // The model with the box on the tool (0.05 m along x), and without it.
    let mut d = arm.description().clone();
    let mut link = Link::new("held");
    let i = mass * (size[0] * size[0] + size[1] * size[1]) / 12.0;
    link.inertial = Some(Inertial {
        origin: Origin { xyz: [0.05, 0.0, 0.0], rpy: [0.0; 3] },
        mass,
        inertia: [i, 0.0, 0.0, i, 0.0, i],
    });
    d.links.push(link);
    d.joints.push(Joint::new("held_joint", JointType::Fixed, "tool".to_owned(), "held".to_owned()));
    let with_box = Model::new(d, RootJoint::Fixed).unwrap();
    let swing = |model: &Model| {
        let mut p = DynamicsSystem::new(model.clone())
            .unwrap()
            .with_integrator(Integrator::Rk4, 1)
            .unwrap();
        p.set_state(&q0, &[0.0, 0.0]).unwrap();
        let n = p.command_interface_names().len();
        let (command, active) = (vec![0.0; n], vec![false; n]);
        let mut state = vec![0.0; p.state_interface_names().len()];
        for k in 0..300 {
            p.write(k as f64 * 1e-3, 1e-3, &command, &active).unwrap();
        }
        p.read(0.3, 1e-3, &mut state).unwrap();
        p.configuration().0.to_vec()
    };
    let (want, bare) = (swing(&with_box), swing(&arm));
    settle(&mut sim, 300);
    let mut state = vec![0.0; sim.state_interface_names().len()];
    sim.read(0.3, 1e-3, &mut state).unwrap();
    let got = [state[0], state[3]];
    let err = (got[0] - want[0]).abs().max((got[1] - want[1]).abs());
    let bare_err = (got[0] - bare[0]).abs().max((got[1] - bare[1]).abs());
    println!("arm2 swinging 0.3 s with the box held: {got:?} against {want:?} (bare arm {bare:?})");
    assert!(err < 2e-3, "{err}");
    assert!(bare_err > 10.0 * err, "the box made no difference: {bare_err} vs {err}");
    // Released: free at the tool's point velocity, then it falls away from the tool.
    let tool = sim.link_pose("tool").unwrap();
    let held = sim.object_pose("box").unwrap();
    assert!(
        ((tool * Pose::translation_xyz(0.05, 0.0, 0.0)).translation - held.translation).norm()
            < 1e-9
    );
    sim.release("box").unwrap();
    assert_eq!(sim.held_objects().count(), 0);
    let v0 = sim.object_velocity("box").unwrap();
    assert!(v0.norm() > 0.1, "the arm was swinging: {v0:?}");
    settle(&mut sim, 200);
    let tool = sim.link_pose("tool").unwrap();
    let apart = ((tool * Pose::translation_xyz(0.05, 0.0, 0.0)).translation
        - sim.object_pose("box").unwrap().translation)
        .norm();
    assert!(apart > 0.01, "the released box still follows the tool: {apart}");
}
