//! Per-update benchmarks of the controllers (issue 15: a 7-DoF computed-torque update on the
//! Panda within 2 µs), and of a whole manager tick on the forward-dynamics plant. Run with
//! `cargo xtask bench control`.
//!
//! | id | what |
//! | --- | --- |
//! | `control/update/<law>/panda` | one `JointController::update` (reference sample, law, dynamics) |
//! | `control/pid` | one scalar `Pid::update` |
//! | `control/tick/ctc/panda` | one `ControllerManager::tick`: read, CTC update, write with an RK4 step |
//! | `control/cartesian/<method>/panda` | one `CartesianController::update` of the hand's TCP along an arc |
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use linkwork_control::*;
use linkwork_description::Model;
use linkwork_description::urdf::{UrdfOptions, read_urdf_file};
use linkwork_trajectory::{CartesianArc, CartesianLimits, Sinusoid};

/// The Panda arm with Franka's inertial parameters (the dynamics benchmarks' file).
fn panda() -> Model {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../dynamics/tests/fixtures/panda_arm.urdf");
    read_urdf_file(path.as_ref(), &UrdfOptions::default()).unwrap().model
}

fn reference(n: usize) -> Box<Sinusoid> {
    let c: Vec<f64> = (0..n).map(|k| 0.1 * k as f64).collect();
    let a = vec![0.3; n];
    let w: Vec<f64> = (0..n).map(|k| 1.0 + 0.3 * k as f64).collect();
    // Long enough that a benchmark never reaches its end.
    Box::new(Sinusoid::new(&c, &a, &w, &vec![0.0; n], 1e6).unwrap())
}

fn benches(c: &mut Criterion) {
    let model = panda();
    let n = model.nv();
    let state: Vec<f64> = (0..2 * n).map(|k| 0.05 * k as f64).collect();
    let mut command = vec![0.0; n];
    for (name, law) in [
        ("pd", JointLaw::Pd),
        ("pdg", JointLaw::PdGravity),
        ("ctc", JointLaw::ComputedTorque),
        ("ctc_i", JointLaw::ComputedTorqueIntegral),
    ] {
        let gains = JointGains::natural_with_integral(20.0);
        let mut ctl = JointController::new("c", law, gains, model.clone(), reference(n)).unwrap();
        ctl.on_activate(&state).unwrap();
        let mut t = 0.0;
        c.bench_function(&format!("control/update/{name}/panda"), |b| {
            b.iter(|| {
                t += 1e-3;
                ctl.update(black_box(t), 1e-3, black_box(&state), &mut command).unwrap();
                black_box(&command);
            })
        });
    }
    let mut pid = Pid::new(PidGains::new(100.0, 10.0, 5.0).with_derivative_filter(1e-3)).unwrap();
    let mut y = 0.0;
    c.bench_function("control/pid", |b| {
        b.iter(|| {
            y += 1e-6;
            black_box(pid.update(black_box(1.0), y, 0.0, 1e-3))
        })
    });
    // The Cartesian methods: the TCP along a 1 rad arc of a 5 cm circle (the hand turning with
    // it), over and over.
    // (A configuration inside the Panda's limits: joint 4 stays below −0.07 rad.)
    let q = [0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8];
    let state: Vec<f64> = q.iter().flat_map(|q| [*q, 0.0]).collect();
    let tcp = model.frame_index("panda_hand_tcp").unwrap();
    let start = model.frame_pose_at(&q, tcp);
    let centre = start.translation + linkwork_geometry::Vector3::new(0.05, 0.0, 0.0);
    let limits = CartesianLimits {
        linear_velocity: 0.2,
        linear_acceleration: 1.0,
        angular_velocity: 1.0,
        angular_acceleration: 4.0,
        jerk: None,
    };
    let effort = JointOutput::Effort(JointGains::natural(20.0, 1.0));
    for (name, method) in [
        ("ik", CartesianMethod::InverseKinematics),
        (
            "resolved_rate",
            CartesianMethod::ResolvedRate { gain: 10.0, damping: Damping::default() },
        ),
        (
            "jacobian_transpose",
            CartesianMethod::JacobianTranspose {
                stiffness: [1000.0, 1000.0, 1000.0, 10.0, 10.0, 10.0],
                damping: [50.0, 50.0, 50.0, 0.5, 0.5, 0.5],
                joint_damping: 0.1,
            },
        ),
        ("operational_space", CartesianMethod::operational_space(20.0, 1.0, 0.5)),
    ] {
        let z = linkwork_geometry::Vector3::z();
        let arc = CartesianArc::new(&start, &centre, &z, 1.0, &limits).unwrap();
        let duration = arc.duration();
        let mut ctl = CartesianController::new(
            "c",
            model.clone(),
            "panda_hand_tcp",
            method,
            effort,
            Box::new(arc),
        )
        .unwrap();
        ctl.on_activate(&state).unwrap();
        let mut t = 0.0;
        c.bench_function(&format!("control/cartesian/{name}/panda"), |b| {
            b.iter(|| {
                t = (t + 1e-3) % duration;
                ctl.update(black_box(t), 1e-3, black_box(&state), &mut command).unwrap();
                black_box(&command);
            })
        });
    }
    let mut hw = Hardware::new(DynamicsSystem::new(model.clone()).unwrap()).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let mut m = ControllerManager::new(hw, 1000.0).unwrap();
    let gains = JointGains::natural(20.0, 1.0);
    let ctl =
        JointController::new("ctc", JointLaw::ComputedTorque, gains, model, reference(n)).unwrap();
    let id = m.load(Box::new(ctl), 1).unwrap();
    m.activate(id).unwrap();
    c.bench_function("control/tick/ctc/panda", |b| b.iter(|| black_box(m.tick().unwrap())));
}

criterion_group!(control, benches);
criterion_main!(control);
