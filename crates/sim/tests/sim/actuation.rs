//! Effort commands become exactly the commanded generalised forces (checked by linkwork's
//! RNEA on the accelerations rapier produces), never beyond their limits; position and
//! velocity drives; an actuator chain's delay shifts a response by whole ticks.

use linkwork_control::{
    ActuatorChain, Drive, EFFORT, Hardware, Instrumented, POSITION, VELOCITY, interface_name,
};
use linkwork_description::{Model, robots, urdf::UrdfOptions};
use linkwork_dynamics::{Data, gravity, rnea};
use linkwork_geometry::random::Rng;
use linkwork_sim::RapierSystem;

fn load(name: &str) -> Model {
    if name == "slider" {
        return linkwork_description::urdf::read_urdf_str(
            &SLIDER,
            "slider.urdf",
            &UrdfOptions::default(),
        )
        .unwrap()
        .model;
    }
    robots::load(name, &UrdfOptions::default()).unwrap().model
}

fn link(name: &str, mass: f64, com: &str) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="{com}"/><mass value="{mass}"/>
        <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0.002" izz="0.025"/></inertial></link>"#
    )
}

/// A revolute–prismatic–revolute arm with off-axis masses (no robot in robots/ has a massive
/// prismatic joint).
static SLIDER: std::sync::LazyLock<String> = std::sync::LazyLock::new(|| {
    format!(
        r#"<robot name="slider"><link name="base"/>{}{}{}
        <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
          <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="5"/></joint>
        <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
          <origin xyz="0.1 0 0.3" rpy="0.2 0 0"/><axis xyz="0.6 0.8 0"/>
          <limit lower="-0.5" upper="0.5" effort="100" velocity="1"/></joint>
        <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
          <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="5"/></joint>
        </robot>"#,
        link("l1", 3.0, "0.05 0 0.1"),
        link("l2", 2.0, "0.1 0.05 0"),
        link("l3", 1.0, "0.2 0 0.02")
    )
});

fn efforts(hw: &mut Hardware<impl linkwork_control::System>) {
    let names: Vec<String> =
        hw.commands().names().iter().filter(|n| n.ends_with(EFFORT)).cloned().collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    hw.switch_command_modes(&refs, &[]).unwrap();
}

/// Over one very short step (1 µs) from a random state under random torques, the acceleration
/// rapier integrates is `(v⁺ − v) / h`; RNEA of it must give back the torques commanded.
fn check_generalised_forces(name: &str, seed: u64) -> f64 {
    let model = load(name);
    let n = model.nv();
    let mut rng = Rng::seed_from_u64(seed);
    let mut data = Data::new(&model);
    let mut worst = 0.0f64;
    for _ in 0..5 {
        let q: Vec<f64> = (0..n)
            .map(|i| {
                let (lo, hi) = (model.lower_limits()[i], model.upper_limits()[i]);
                rng.uniform_range(lo.max(-2.0), hi.min(2.0))
            })
            .collect();
        let v: Vec<f64> = (0..n).map(|_| rng.uniform_range(-1.0, 1.0)).collect();
        let tau: Vec<f64> = (0..n).map(|_| rng.uniform_range(-5.0, 5.0)).collect();
        let mut sim = RapierSystem::builder(model.clone())
            .joint_limits(false)
            .solver_iterations(1)
            .build()
            .unwrap();
        sim.set_joint_state(&q, &v).unwrap();
        let mut hw = Hardware::new(sim).unwrap();
        hw.configure().unwrap();
        hw.activate().unwrap();
        efforts(&mut hw);
        for (k, t) in tau.iter().enumerate() {
            let h = hw
                .commands()
                .handle(&format!("{}/{EFFORT}", hw.system().joint_names().nth(k).unwrap()))
                .unwrap();
            hw.commands_mut().set(h, *t);
        }
        let dt = 1e-6;
        hw.read(0.0, dt).unwrap();
        let v0: Vec<f64> = (0..n).map(|k| hw.states().values()[3 * k + 1]).collect();
        hw.write(0.0, dt).unwrap();
        hw.read(dt, dt).unwrap();
        let a: Vec<f64> = (0..n).map(|k| (hw.states().values()[3 * k + 1] - v0[k]) / dt).collect();
        let applied = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
        let scale = tau
            .iter()
            .chain(gravity(&model, &mut data, &q).unwrap().iter())
            .fold(1.0f64, |m, x| m.max(x.abs()));
        for k in 0..n {
            assert!(applied[k].is_finite());
            worst = worst.max((applied[k] - tau[k]).abs() / scale);
        }
    }
    println!("{name}: max |RNEA(q, v, a_rapier) − τ| / max(|τ|, |g|) = {worst:.2e}");
    worst
}

#[test]
fn effort_commands_are_the_generalised_forces() {
    // Revolute joints (the PUMA) and a prismatic one between two revolute ones.
    assert!(check_generalised_forces("puma560", 1) < 1e-4);
    assert!(check_generalised_forces("slider", 2) < 1e-4);
}

fn hardware(sim: RapierSystem) -> Hardware<RapierSystem> {
    let mut hw = Hardware::new(sim).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    hw
}

/// Commands far beyond arm2's 100 N·m limit, alternating: the effort applied (state and, from
/// the motion, RNEA's) never exceeds it.
#[test]
fn efforts_never_exceed_their_limit() {
    let model = load("arm2");
    let mut hw =
        hardware(RapierSystem::builder(model.clone()).joint_limits(false).build().unwrap());
    efforts(&mut hw);
    let cmd = [
        hw.commands().handle("joint1/effort").unwrap(),
        hw.commands().handle("joint2/effort").unwrap(),
    ];
    let mut data = Data::new(&model);
    let dt = 1e-3;
    let (mut worst_state, mut worst_rnea) = (0.0f64, 0.0f64);
    hw.read(0.0, dt).unwrap();
    for k in 0..300 {
        let s = hw.states().values().to_vec();
        let sign = if (k / 7) % 2 == 0 { 1.0 } else { -1.0 };
        hw.commands_mut().set(cmd[0], sign * 1e4);
        hw.commands_mut().set(cmd[1], -sign * 3e3);
        hw.write(k as f64 * dt, dt).unwrap();
        hw.read((k + 1) as f64 * dt, dt).unwrap();
        let after = hw.states().values();
        for j in 0..2 {
            worst_state = worst_state.max(after[3 * j + 2].abs());
        }
        // The torque that produced this tick's motion, by RNEA at the mid-point.
        let q = [0.5 * (s[0] + after[0]), 0.5 * (s[3] + after[3])];
        let v = [0.5 * (s[1] + after[1]), 0.5 * (s[4] + after[4])];
        let a = [(after[1] - s[1]) / dt, (after[4] - s[4]) / dt];
        let tau = rnea(&model, &mut data, &q, &v, &a).unwrap();
        worst_rnea = worst_rnea.max(tau.amax());
    }
    println!("max |τ| over 300 ticks: state {worst_state}, RNEA of the motion {worst_rnea:.3}");
    assert_eq!(worst_state, 100.0);
    assert!(worst_rnea < 100.0 * 1.03 && worst_rnea > 90.0, "{worst_rnea}");
}

/// An actuator chain of 3 ticks' delay shifts the response to a torque step by exactly 3 ticks
/// (gravity off, so that the arm rests until the torque arrives): bit for bit.
#[test]
fn an_actuator_delay_shifts_a_step_response_by_whole_ticks() {
    let model = load("arm2").with_gravity(linkwork_geometry::Vector3::zeros());
    let response = |delay: usize| {
        let sim = RapierSystem::builder(model.clone()).build().unwrap();
        let chain = |_| ActuatorChain::new(delay, Drive::Torque, f64::INFINITY, 0.0, 0.0).unwrap();
        let system = Instrumented::new(sim)
            .with_actuator("joint1", chain(0))
            .unwrap()
            .with_actuator("joint2", chain(1))
            .unwrap();
        let mut hw = Hardware::new(system).unwrap();
        hw.configure().unwrap();
        hw.activate().unwrap();
        efforts(&mut hw);
        let c1 = hw.commands().handle(&interface_name("joint1", EFFORT)).unwrap();
        let q2 = hw.states().handle(&interface_name("joint2", POSITION)).unwrap();
        let w2 = hw.states().handle(&interface_name("joint2", VELOCITY)).unwrap();
        let mut out = Vec::new();
        for k in 0..60 {
            hw.read(k as f64 * 1e-3, 1e-3).unwrap();
            out.push((hw.states().get(q2).to_bits(), hw.states().get(w2).to_bits()));
            hw.commands_mut().set(c1, if k >= 10 { 5.0 } else { 0.0 });
            hw.write(k as f64 * 1e-3, 1e-3).unwrap();
        }
        out
    };
    let (now, late) = (response(0), response(3));
    assert!(now[..=10].iter().all(|s| *s == now[0]), "at rest before the step");
    assert!(now[11] != now[0], "the step moves joint 2 (coupling)");
    assert!(late[..=13].iter().all(|s| *s == late[0]));
    assert_eq!(&late[3..], &now[..57], "the delayed response is the prompt one, 3 ticks later");
}

/// Position commands hold arm2 against gravity (the force-based joint motor with the default
/// gains, kp = 2000); velocity commands drive towards their speed through the damping kd.
#[test]
fn position_and_velocity_drives_follow_their_commands() {
    let model = load("arm2");
    let mut hw = hardware(RapierSystem::builder(model.clone()).build().unwrap());
    hw.switch_command_modes(&["joint1/position", "joint2/position"], &[]).unwrap();
    for (name, x) in [("joint1/position", 0.4), ("joint2/position", -0.3)] {
        let h = hw.commands().handle(name).unwrap();
        hw.commands_mut().set(h, x);
    }
    for k in 0..2000 {
        hw.read(k as f64 * 1e-3, 1e-3).unwrap();
        hw.write(k as f64 * 1e-3, 1e-3).unwrap();
    }
    hw.read(2.0, 1e-3).unwrap();
    let s = hw.states().values().to_vec();
    let mut data = Data::new(&model);
    let g = gravity(&model, &mut data, &[s[0], s[3]]).unwrap().clone();
    println!(
        "position drive at 2 s: q = ({:.5}, {:.5}), effort {:.3?}, g(q) {:.3?}",
        s[0],
        s[3],
        [s[2], s[5]],
        g.as_slice()
    );
    // The stiffness's steady-state error under gravity: g / kp.
    assert!((s[0] - 0.4).abs() < 1.5 * g[0].abs() / 2000.0 + 1e-4, "{}", s[0]);
    assert!((s[3] + 0.3).abs() < 1.5 * g[1].abs() / 2000.0 + 1e-4, "{}", s[3]);
    // The effort state is the drive's law: it holds the arm up.
    for j in 0..2 {
        assert!(
            (s[3 * j + 2] - g[j]).abs() < 0.02 * g[j].abs() + 1e-3,
            "{} {}",
            s[3 * j + 2],
            g[j]
        );
    }
    hw.switch_command_modes(&["joint1/velocity"], &["joint1/position"]).unwrap();
    let h = hw.commands().handle("joint1/velocity").unwrap();
    hw.commands_mut().set(h, 0.5);
    for k in 0..500 {
        hw.read(2.0 + k as f64 * 1e-3, 1e-3).unwrap();
        hw.write(2.0 + k as f64 * 1e-3, 1e-3).unwrap();
    }
    hw.read(2.5, 1e-3).unwrap();
    let s = hw.states().values().to_vec();
    let (v, effort) = (s[1], s[2]);
    let g = gravity(&model, &mut data, &[s[0], s[3]]).unwrap()[0];
    println!(
        "velocity drive after 0.5 s: q̇1 = {v:.4} rad/s (commanded 0.5), effort {effort:.3}, g1 {g:.3}"
    );
    // A velocity drive is a damper towards the commanded speed, kd = 100: it turns at the speed
    // where kd (0.5 − q̇) carries the arm's weight.
    assert!((effort - 100.0 * (0.5 - v)).abs() < 1e-9, "{effort}");
    assert!((effort - g).abs() < 0.03 * g.abs(), "{effort} {g}");
    assert!(v > 0.2 && v < 0.5, "{v}");
}

/// An IMU on arm2's second link: at rest it reads the orientation of the link and +g "up" in
/// its axes; with gravity off and joint 1 turning at 2 rad/s on its velocity drive (joint 2 held
/// at 0), it reads the joint's rate about its axis and the centripetal ω²r of its origin 0.5 m
/// out.
#[test]
fn an_imu_reads_orientation_rate_and_proper_acceleration() {
    let read = |model: Model, commands: &[(&str, f64)], ticks: usize| {
        let sim = RapierSystem::builder(model).imu("imu", "link2").build().unwrap();
        let mut hw = hardware(sim);
        let names: Vec<&str> = commands.iter().map(|(n, _)| *n).collect();
        hw.switch_command_modes(&names, &[]).unwrap();
        for (n, x) in commands {
            let h = hw.commands().handle(n).unwrap();
            hw.commands_mut().set(h, *x);
        }
        for k in 0..ticks {
            hw.read(k as f64 * 1e-3, 1e-3).unwrap();
            hw.write(k as f64 * 1e-3, 1e-3).unwrap();
        }
        hw.read(ticks as f64 * 1e-3, 1e-3).unwrap();
        let get = |n: &str| hw.states().get(hw.states().handle(&format!("imu/{n}")).unwrap());
        let q = linkwork_geometry::UnitQuaternion::from_quaternion(
            linkwork_geometry::nalgebra::Quaternion::new(
                get("orientation.w"),
                get("orientation.x"),
                get("orientation.y"),
                get("orientation.z"),
            ),
        );
        let w = linkwork_geometry::Vector3::new(
            get("angular_velocity.x"),
            get("angular_velocity.y"),
            get("angular_velocity.z"),
        );
        let a = linkwork_geometry::Vector3::new(
            get("linear_acceleration.x"),
            get("linear_acceleration.y"),
            get("linear_acceleration.z"),
        );
        let pose = hw.system().link_pose("link2").unwrap();
        (q, w, a, pose)
    };
    // At rest, held at (0.4, −0.3).
    let (q, w, a, pose) =
        read(load("arm2"), &[("joint1/position", 0.4), ("joint2/position", -0.3)], 1500);
    let up_in_link = pose.rotation.inverse() * linkwork_geometry::Vector3::new(0.0, 0.0, 9.81);
    println!("IMU at rest: ω {:.2e}, a {a:.4?} (g up in the link {up_in_link:.4?})", w.norm());
    assert!((q.to_rotation_matrix().matrix() - pose.rotation.matrix()).amax() < 1e-12);
    assert!(w.norm() < 1e-3, "{w}");
    assert!((a - up_in_link).norm() < 0.02, "{a} vs {up_in_link}");
    // Spinning, without gravity.
    let spinning = load("arm2").with_gravity(linkwork_geometry::Vector3::zeros());
    let (_, w, a, pose) =
        read(spinning, &[("joint1/velocity", 2.0), ("joint2/position", 0.0)], 1000);
    let to_axis = pose.rotation.inverse() * -pose.translation.normalize();
    println!("IMU spinning: ω {w:.4?}, a {a:.4?} (ω²r = {})", 4.0 * 0.5);
    // Joint 1 turns about −y (arm2's axis): the rate in the link's axes.
    assert!((w - linkwork_geometry::Vector3::new(0.0, -2.0, 0.0)).norm() < 0.02, "{w}");
    assert!((a - to_axis * 2.0).norm() < 0.05, "{a} vs {}", to_axis * 2.0);
}

/// A controller for a robot the simulator does not have claims interfaces it lacks: refused at
/// load, naming the interface.
#[test]
fn a_controller_for_another_robot_is_refused() {
    let sim = RapierSystem::builder(load("arm2")).build().unwrap();
    let mut m = linkwork_control::ControllerManager::new(hardware(sim), 1000.0).unwrap();
    let puma = load("puma560");
    let reference =
        linkwork_trajectory::Sinusoid::new(&[0.0; 6], &[0.1; 6], &[1.0; 6], &[0.0; 6], 1.0)
            .unwrap();
    let c = linkwork_control::JointController::new(
        "ctc",
        linkwork_control::JointLaw::ComputedTorque,
        linkwork_control::JointGains::natural(20.0, 1.0),
        puma,
        Box::new(reference),
    )
    .unwrap();
    let e = m.load(Box::new(c), 1).unwrap_err().to_string();
    assert!(e.contains("joint3"), "{e}");
}

/// Force–torque sensors at arm2's joints while the position drives hold it still: each joint
/// carries the weight beyond it (2 kg at joint 2, 4 kg at joint 1) and, about its axis, the
/// drive's effort — which is g(q).
#[test]
fn joint_force_torque_sensors_carry_the_weight_beyond_them() {
    let model = load("arm2");
    let sim = RapierSystem::builder(model.clone())
        .force_torque_sensor("ft1", "joint1")
        .force_torque_sensor("ft2", "joint2")
        .build()
        .unwrap();
    let mut hw = hardware(sim);
    hw.switch_command_modes(&["joint1/position", "joint2/position"], &[]).unwrap();
    for (n, x) in [("joint1/position", 0.4), ("joint2/position", -0.3)] {
        let h = hw.commands().handle(n).unwrap();
        hw.commands_mut().set(h, x);
    }
    for k in 0..1500 {
        hw.read(k as f64 * 1e-3, 1e-3).unwrap();
        hw.write(k as f64 * 1e-3, 1e-3).unwrap();
    }
    hw.read(1.5, 1e-3).unwrap();
    let get = |n: &str| hw.states().get(hw.states().handle(n).unwrap());
    let wrench = |s: &str| {
        let v = |q: &str| get(&format!("{s}/{q}"));
        (
            linkwork_geometry::Vector3::new(v("force.x"), v("force.y"), v("force.z")),
            linkwork_geometry::Vector3::new(v("torque.x"), v("torque.y"), v("torque.z")),
        )
    };
    let axis = linkwork_geometry::Vector3::new(0.0, -1.0, 0.0);
    for (sensor, joint, mass) in [("ft1", "joint1", 4.0), ("ft2", "joint2", 2.0)] {
        let (f, t) = wrench(sensor);
        let effort = get(&format!("{joint}/effort"));
        println!(
            "{sensor}: |f| = {:.4} N (m g = {:.4}), τ·axis = {:.4} N·m (effort {effort:.4})",
            f.norm(),
            mass * 9.81,
            t.dot(&axis)
        );
        assert!((f.norm() - mass * 9.81).abs() < 0.01 * mass * 9.81, "{f}");
        assert!((t.dot(&axis) - effort).abs() < 0.01 * effort.abs(), "{t} {effort}");
    }
    // The force on link 2 holds it up: in the world, along +z.
    let (f, _) = wrench("ft2");
    let x_wj2 = hw.system().link_pose("link2").unwrap();
    let up = x_wj2.rotation * f;
    assert!(up.z > 0.99 * up.norm(), "{up}");
    let e =
        RapierSystem::builder(model).force_torque_sensor("x", "tool_joint").build().err().unwrap();
    assert!(e.to_string().contains("tool_joint"), "{e}");
}
