//! Control in Cartesian space: the notes' methods I, II and III and operational-space control
//! bring the PUMA 560's tool to the same pose on the forward-dynamics plant; following a
//! Cartesian line; the damped resolved rate at a wrist singularity; bad input.
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_control::*;
use linkwork_description::{Model, robots, urdf::UrdfOptions};
use linkwork_geometry::{Pose, Vector3};
use linkwork_kinematics::ik::task_error;
use linkwork_trajectory::{CartesianLimits, CartesianLine, CartesianTrajectory, HoldPose};

const START: [f64; 6] = [0.1, 0.2, -0.4, 0.4, 0.6, -0.3];
const GOAL: [f64; 6] = [0.4, 0.45, -0.7, 0.15, 0.9, 0.1];

fn puma() -> Model {
    robots::load("puma560", &UrdfOptions::default()).unwrap().model
}

fn tool_pose(model: &Model, q: &[f64]) -> Pose {
    model.frame_pose_at(q, model.frame_index("tool").unwrap())
}

/// Runs `controller` on the PUMA plant at 1 kHz from `START` for `seconds`; returns the tool's
/// final pose, the largest |command| seen and the largest distance (m) of the tool from
/// `follow`'s position at each tick.
fn run(
    controller: CartesianController,
    seconds: f64,
    follow: Option<&dyn CartesianTrajectory>,
) -> (Pose, f64, f64) {
    let model = puma();
    let mut plant = DynamicsSystem::new(model.clone()).unwrap();
    plant.set_state(&START, &[0.0; 6]).unwrap();
    let mut hw = Hardware::new(plant).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let mut m = ControllerManager::new(hw, 1000.0).unwrap();
    let names: Vec<String> = (1..=6).map(|k| format!("joint{k}/position")).collect();
    let handles: Vec<Handle> =
        names.iter().map(|n| m.hardware().states().handle(n).unwrap()).collect();
    let id = m.load(Box::new(controller), 1).unwrap();
    m.activate(id).unwrap();
    let ticks = (seconds * 1000.0).round() as usize;
    let effort: Vec<Handle> = (1..=6)
        .map(|k| m.hardware().commands().handle(&format!("joint{k}/effort")).unwrap())
        .collect();
    let (mut largest, mut deviation) = (0.0f64, 0.0f64);
    let mut q = vec![0.0; 6];
    for tick in 0..ticks {
        m.tick().unwrap();
        for h in &effort {
            largest = largest.max(m.hardware().commands().get(*h).abs());
        }
        if let Some(reference) = follow {
            for (x, h) in q.iter_mut().zip(&handles) {
                *x = m.hardware().states().get(*h);
            }
            // The states after tick k are those read at its start, t = k ms.
            let want = reference.pose_at(tick as f64 * 1e-3).0;
            deviation =
                deviation.max((tool_pose(&model, &q).translation - want.translation).norm());
        }
    }
    for (x, h) in q.iter_mut().zip(&handles) {
        *x = m.hardware().states().get(*h);
    }
    (tool_pose(&model, &q), largest, deviation)
}

fn controller(
    method: CartesianMethod,
    target: Box<dyn CartesianTrajectory>,
) -> CartesianController {
    let output = JointOutput::Effort(JointGains::natural(20.0, 1.0));
    CartesianController::new("cartesian", puma(), "tool", method, output, target).unwrap()
}

#[test]
fn methods_one_two_three_and_operational_space_reach_the_same_pose() {
    let model = puma();
    let goal = tool_pose(&model, &GOAL);
    let start = tool_pose(&model, &START);
    let moved = (goal.translation - start.translation).norm();
    assert!(moved > 0.1, "the goal is {moved} m from the start");
    let methods = [
        ("I (inverse kinematics)", CartesianMethod::InverseKinematics, 1.5),
        (
            "II (resolved rate)",
            CartesianMethod::ResolvedRate { gain: 10.0, damping: Damping::default() },
            2.5,
        ),
        (
            "III (Jacobian transpose)",
            CartesianMethod::JacobianTranspose {
                // The wrist's inertias are small (4e-5 kg·m² about joint 6): a rotational
                // damping much above 0.02 N·m·s/rad is beyond what a 1 kHz loop can apply.
                stiffness: [4000.0, 4000.0, 4000.0, 2.0, 2.0, 2.0],
                damping: [400.0, 400.0, 400.0, 0.018, 0.018, 0.018],
                joint_damping: 0.005,
            },
            5.0,
        ),
        ("operational space", CartesianMethod::operational_space(20.0, 1.0, 1.0), 1.5),
    ];
    let mut reached = Vec::new();
    for (label, method, seconds) in methods {
        let target = Box::new(HoldPose::new(&goal).unwrap());
        let (pose, largest, _) = run(controller(method, target), seconds, None);
        let e = task_error(&pose, &goal, &[true; 6]);
        let (dp, dr) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
        eprintln!(
            "method {label}: {dp:.2e} m, {dr:.2e} rad from the goal after {seconds} s (largest torque {largest:.1} N·m)"
        );
        assert!(dp < 1e-6 && dr < 1e-6, "method {label}: {dp} m, {dr} rad");
        reached.push(pose.translation);
    }
    assert_eq!(reached.len(), 4);
    for a in &reached {
        for b in &reached {
            assert!((a - b).norm() < 1e-6, "{a} vs {b}");
        }
    }
}

#[test]
fn following_a_cartesian_line() {
    let model = puma();
    let from = tool_pose(&model, &START);
    let to = Pose::new(from.rotation, from.translation + Vector3::new(-0.1, 0.12, -0.05));
    let limits = CartesianLimits {
        linear_velocity: 0.5,
        linear_acceleration: 2.0,
        angular_velocity: 1.0,
        angular_acceleration: 4.0,
        jerk: None,
    };
    let line = CartesianLine::new(&from, &to, &limits).unwrap();
    let duration = line.duration();
    for (label, method) in [
        ("I", CartesianMethod::InverseKinematics),
        ("II", CartesianMethod::ResolvedRate { gain: 50.0, damping: Damping::default() }),
        ("operational space", CartesianMethod::operational_space(30.0, 1.0, 1.0)),
    ] {
        let line = CartesianLine::new(&from, &to, &limits).unwrap();
        let follow = CartesianLine::new(&from, &to, &limits).unwrap();
        let (pose, _, deviation) =
            run(controller(method, Box::new(line)), duration + 1.0, Some(&follow));
        let e = (pose.translation - to.translation).norm();
        eprintln!(
            "line of {duration:.3} s with method {label}: at most {deviation:.2e} m off the line, \
             {e:.2e} m from its end 1 s after it"
        );
        assert!(e < 1e-6, "method {label}: {e} m");
        assert!(deviation < 2e-4, "method {label}: {deviation} m");
    }
    // Outwards the same line straightens the elbow before its end: method I says where.
    let out = Pose::new(from.rotation, from.translation + Vector3::new(0.1, -0.15, 0.05));
    let line = CartesianLine::new(&from, &out, &limits).unwrap();
    let c = controller(CartesianMethod::InverseKinematics, Box::new(line));
    let model = puma();
    let mut plant = DynamicsSystem::new(model.clone()).unwrap();
    plant.set_state(&START, &[0.0; 6]).unwrap();
    let mut hw = Hardware::new(plant).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let mut m = ControllerManager::new(hw, 1000.0).unwrap();
    let id = m.load(Box::new(c), 1).unwrap();
    m.activate(id).unwrap();
    let failure = (0..2000).find_map(|_| m.tick().err()).unwrap();
    eprintln!("outwards: {failure}");
    assert!(failure.to_string().contains("unreachable"), "{failure}");
}

#[test]
fn resolved_rate_on_the_mock_is_closed_loop_inverse_kinematics() {
    // Position output on the mock: the joints are the reference, the tool converges to the
    // goal at the rate K (the error shrinks by 1 − K·dt per tick).
    let model = puma();
    let goal = tool_pose(&model, &GOAL);
    let mut mock = MockSystem::for_model(&model).unwrap();
    for (k, q) in START.iter().enumerate() {
        mock.set_joint(k, *q, 0.0).unwrap();
    }
    let mut hw = Hardware::new(mock).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let names: Vec<String> = (1..=6).map(|k| format!("joint{k}/position")).collect();
    let mut m = ControllerManager::new(hw, 1000.0).unwrap();
    let method = CartesianMethod::ResolvedRate { gain: 20.0, damping: Damping::default() };
    let c = CartesianController::new(
        "clik",
        model.clone(),
        "tool",
        method,
        JointOutput::Position,
        Box::new(HoldPose::new(&goal).unwrap()),
    )
    .unwrap();
    let id = m.load(Box::new(c), 1).unwrap();
    m.activate(id).unwrap();
    let handles: Vec<Handle> =
        names.iter().map(|n| m.hardware().states().handle(n).unwrap()).collect();
    let error_at = |m: &ControllerManager<MockSystem>| {
        let q: Vec<f64> = handles.iter().map(|h| m.hardware().states().get(*h)).collect();
        task_error(&tool_pose(&model, &q), &goal, &[true; 6]).norm()
    };
    let e0 = error_at(&m);
    for _ in 0..100 {
        m.tick().unwrap();
    }
    let e100 = error_at(&m);
    // e^{−K t} at t = 0.1 s is 0.135; the first-order loop on a curved map is near it.
    eprintln!("resolved rate on the mock: error {e0:.3} → {e100:.4} in 0.1 s (e^(-2) = 0.135)");
    assert!(e100 / e0 < 0.2 && e100 / e0 > 0.08, "{e0} → {e100}");
    for _ in 0..1900 {
        m.tick().unwrap();
    }
    let e = error_at(&m);
    assert!(e < 1e-12, "{e}");
}

#[test]
fn damped_resolved_rate_stays_bounded_at_a_wrist_singularity() {
    // The goal has q5 = 0 (joints 4 and 6 aligned): J loses rank there. Undamped, the rates
    // would grow without bound as q5 → 0; damped, the commands stay bounded and the position
    // is still reached.
    let model = puma();
    let mut singular = GOAL;
    singular[4] = 0.0;
    let goal = tool_pose(&model, &singular);
    let method = CartesianMethod::ResolvedRate { gain: 10.0, damping: Damping::default() };
    let target = Box::new(HoldPose::new(&goal).unwrap());
    let (pose, largest, _) = run(controller(method, target), 2.5, None);
    let dp = (pose.translation - goal.translation).norm();
    eprintln!(
        "at the wrist singularity: {dp:.2e} m from the goal, largest torque {largest:.1} N·m"
    );
    assert!(largest.is_finite() && largest < 500.0, "{largest}");
    assert!(dp < 1e-3, "{dp}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let model = puma();
    let hold = || Box::new(HoldPose::new(&tool_pose(&model, &GOAL)).unwrap());
    let effort = JointOutput::Effort(JointGains::natural(20.0, 1.0));
    let err = |r: Result<CartesianController>| r.err().unwrap().to_string();
    let m = CartesianMethod::InverseKinematics;
    let e = err(CartesianController::new("c", model.clone(), "nowhere", m, effort, hold()));
    assert!(e.contains("nowhere"), "{e}");
    let iii = CartesianMethod::JacobianTranspose {
        stiffness: [1.0; 6],
        damping: [1.0; 6],
        joint_damping: 0.0,
    };
    let e = err(CartesianController::new(
        "c",
        model.clone(),
        "tool",
        iii,
        JointOutput::Position,
        hold(),
    ));
    assert!(e.contains("JointOutput::Effort"), "{e}");
    let bad = CartesianMethod::JacobianTranspose {
        stiffness: [1.0, 1.0, f64::NAN, 1.0, 1.0, 1.0],
        damping: [1.0; 6],
        joint_damping: 0.0,
    };
    let e = err(CartesianController::new("c", model.clone(), "tool", bad, effort, hold()));
    assert!(e.contains("stiffness[2]"), "{e}");
    let bad =
        CartesianMethod::ResolvedRate { gain: 1.0, damping: Damping { threshold: 0.0, max: 1.0 } };
    let e = err(CartesianController::new("c", model.clone(), "tool", bad, effort, hold()));
    assert!(e.contains("damping threshold"), "{e}");
    let ok = CartesianController::new("c", model.clone(), "tool", m, effort, hold()).unwrap();
    let e = err(ok.with_mask([false; 6]));
    assert!(e.contains("task mask"), "{e}");

    // K · period ≥ 1 at the update.
    let fast = CartesianMethod::ResolvedRate { gain: 2000.0, damping: Damping::default() };
    let mut c =
        CartesianController::new("fast", model.clone(), "tool", fast, effort, hold()).unwrap();
    let state: Vec<f64> = START.iter().flat_map(|q| [*q, 0.0]).collect();
    c.on_activate(&state).unwrap();
    let mut command = [0.0; 6];
    let e = c.update(0.0, 1e-3, &state, &mut command).unwrap_err().to_string();
    assert!(e.contains("K · period"), "{e}");

    // Method I with a target out of reach: Unreachable, naming the controller and the time.
    let far = Pose::from_translation(Vector3::new(5.0, 0.0, 0.0));
    let mut c = CartesianController::new(
        "reach",
        model.clone(),
        "tool",
        m,
        effort,
        Box::new(HoldPose::new(&far).unwrap()),
    )
    .unwrap();
    c.on_activate(&state).unwrap();
    let e = c.update(0.25, 1e-3, &state, &mut command).unwrap_err();
    assert!(matches!(e, Error::Unreachable { .. }), "{e}");
    let e = e.to_string();
    assert!(e.contains("reach") && e.contains("0.25"), "{e}");
    assert!(HoldPose::new(&Pose::from_translation(Vector3::new(f64::NAN, 0.0, 0.0))).is_err());

    // Hybrid control: a NaN force target; a plant without the sensor names the interface.
    let gains = HybridGains {
        stiffness: [1.0; 6],
        damping: [1.0; 6],
        force_p: 0.5,
        force_i: 1.0,
        force_damping: [1.0; 6],
        joint_damping: 0.0,
    };
    let hybrid = |force: [f64; 6]| {
        HybridController::new(
            "h",
            model.clone(),
            "tool",
            "wrist_ft",
            linkwork_geometry::Rotation3::identity(),
            [true, true, false, true, true, true],
            gains,
            force,
            hold(),
        )
    };
    let e = hybrid([0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0]).err().unwrap().to_string();
    assert!(e.contains("force target[2]"), "{e}");
    let mut bad_gains = gains;
    bad_gains.force_damping[4] = -1.0;
    let e = HybridController::new(
        "h",
        model.clone(),
        "tool",
        "wrist_ft",
        linkwork_geometry::Rotation3::identity(),
        [true; 6],
        bad_gains,
        [0.0; 6],
        hold(),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("force damping[4]"), "{e}");
    let mut hw = Hardware::new(DynamicsSystem::new(model.clone()).unwrap()).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let mut manager = ControllerManager::new(hw, 1000.0).unwrap();
    let e = manager.load(Box::new(hybrid([0.0; 6]).unwrap()), 1).err().unwrap().to_string();
    assert!(e.contains("wrist_ft/force.x"), "{e}");

    // Contact planes out of range.
    let plane = ContactPlane {
        frame: "tool".into(),
        point: Vector3::zeros(),
        normal: Vector3::z(),
        stiffness: 1e4,
        damping: 10.0,
        friction: 0.3,
        slip_velocity: 1e-3,
    };
    let contact = |p: ContactPlane| {
        DynamicsSystem::new(model.clone()).unwrap().with_contact(p).err().unwrap().to_string()
    };
    let e = contact(ContactPlane { normal: Vector3::zeros(), ..plane.clone() });
    assert!(e.contains("contact normal"), "{e}");
    let e = contact(ContactPlane { stiffness: 0.0, ..plane.clone() });
    assert!(e.contains("contact stiffness"), "{e}");
    let e = contact(ContactPlane { friction: f64::INFINITY, ..plane.clone() });
    assert!(e.contains("contact friction"), "{e}");
    let e = contact(ContactPlane { frame: "nowhere".into(), ..plane.clone() });
    assert!(e.contains("nowhere"), "{e}");
}

/// Hybrid force/position control: the PUMA's tool, 1 cm above a table, is pressed onto it with
/// 20 N while it slides 12.8 cm along it (friction μ = 0.3) and holds its orientation.
#[test]
fn hybrid_control_presses_on_a_plane_while_sliding_along_it() {
    use linkwork_geometry::Rotation3;
    let model = puma();
    let start = tool_pose(&model, &START);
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
    let mut plant =
        DynamicsSystem::new(model.clone()).unwrap().with_contact(plane.clone()).unwrap();
    plant.set_state(&START, &[0.0; 6]).unwrap();
    let mut hw = Hardware::new(plant).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let mut m = ControllerManager::new(hw, 1000.0).unwrap();
    let end = Pose::new(start.rotation, start.translation + Vector3::new(-0.1, 0.08, 0.0));
    let limits = CartesianLimits {
        linear_velocity: 0.2,
        linear_acceleration: 1.0,
        angular_velocity: 1.0,
        angular_acceleration: 4.0,
        jerk: None,
    };
    let slide = || Box::new(CartesianLine::new(&start, &end, &limits).unwrap());
    let duration = slide().duration();
    let gains = HybridGains {
        stiffness: [4000.0, 4000.0, 0.0, 2.0, 2.0, 2.0],
        damping: [400.0, 400.0, 0.0, 0.018, 0.018, 0.018],
        force_p: 0.5,
        force_i: 20.0,
        force_damping: [0.0, 0.0, 200.0, 0.0, 0.0, 0.0],
        joint_damping: 0.005,
    };
    let position_axes = [true, true, false, true, true, true];
    let press = [0.0, 0.0, -20.0, 0.0, 0.0, 0.0];
    let c = HybridController::new(
        "hybrid",
        model.clone(),
        "tool",
        "tool",
        Rotation3::identity(),
        position_axes,
        gains,
        press,
        slide(),
    )
    .unwrap();
    let id = m.load(Box::new(c), 1).unwrap();
    m.activate(id).unwrap();
    let fz = m.hardware().states().handle("tool/force.z").unwrap();
    let handles: Vec<Handle> = (1..=6)
        .map(|k| m.hardware().states().handle(&format!("joint{k}/position")).unwrap())
        .collect();
    let line = slide();
    let ticks = ((duration + 1.0) * 1000.0) as usize;
    let (mut first_contact, mut worst_force, mut worst_offset, mut checked) =
        (None, 0.0f64, 0.0f64, 0);
    for tick in 0..ticks {
        m.tick().unwrap();
        let t = tick as f64 * 1e-3;
        // The sensor reads in the tool's axes: turn it to the world's.
        let q: Vec<f64> = handles.iter().map(|h| m.hardware().states().get(*h)).collect();
        let pose = tool_pose(&model, &q);
        let sensed = pose.rotation
            * Vector3::new(
                m.hardware().states().get(m.hardware().states().handle("tool/force.x").unwrap()),
                m.hardware().states().get(m.hardware().states().handle("tool/force.y").unwrap()),
                m.hardware().states().get(fz),
            );
        if first_contact.is_none() && sensed.z > 0.0 {
            first_contact = Some(t);
        }
        if t > 0.5 {
            // After the impact: 20 N on the table (the table pushes up with 20 N), the tool on
            // the line along the table.
            worst_force = worst_force.max((sensed.z - 20.0).abs());
            let want = line.pose_at(t).0.translation;
            worst_offset = worst_offset.max(((pose.translation - want).xy()).norm());
            checked += 1;
        }
    }
    let q: Vec<f64> = handles.iter().map(|h| m.hardware().states().get(*h)).collect();
    let pose = tool_pose(&model, &q);
    let left = (pose.translation - end.translation).xy().norm();
    let depth = table - pose.translation.z;
    eprintln!(
        "hybrid: contact at {:.3} s; after 0.5 s the normal force within {worst_force:.3} N of 20 N \
         and the tool within {worst_offset:.2e} m of the line over {checked} ticks; {left:.2e} m \
         from the end (friction's dead band μ f_n / K = {:.2e} m), {depth:.2e} m into the table \
         (20 N / k = {:.2e})",
        first_contact.unwrap(),
        plane.friction * 20.0 / gains.stiffness[0],
        20.0 / plane.stiffness
    );
    assert!(first_contact.unwrap() < 0.3);
    assert!(checked > 500);
    assert!(worst_force < 1.0, "{worst_force} N");
    // A spring K against Coulomb friction μ f_n stops anywhere within μ f_n / K of its set
    // point: the dead band of the position axes (1.5 mm here).
    let dead_band = plane.friction * 20.0 / gains.stiffness[0];
    assert!(worst_offset < dead_band + 1e-3, "{worst_offset} m");
    assert!(left < dead_band, "{left} m");
    assert!((depth - 20.0 / plane.stiffness).abs() < 1e-5, "{depth}");
}
