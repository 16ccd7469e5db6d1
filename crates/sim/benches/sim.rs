//! Per-tick benchmarks of the simulated hardware (issue 16) on the Panda arm at 1 kHz, run with
//! `cargo xtask bench sim`; `cargo xtask bench-compare sim` times MuJoCo next to them.
//!
//! | id | what |
//! | --- | --- |
//! | `sim/step/panda/rapier_raw` | one rapier physics step of the robot's multibody, nothing else |
//! | `sim/step/panda/rapier` | one tick through `Hardware`: read and write of `RapierSystem` inside `Instrumented` (an encoder `SensorChain` and an `ActuatorChain` on every joint), effort commands |
//! | `sim/step/panda/dynamics` | the same tick on linkwork-control's `DynamicsSystem` (our ABA, semi-implicit Euler, the contact-free fast path) |
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use linkwork_control::{
    ActuatorChain, Drive, DynamicsSystem, EFFORT, Hardware, Instrumented, Integrator, SensorChain,
    System, interface_name,
};
use linkwork_description::Model;
use linkwork_description::urdf::{UrdfOptions, read_urdf_file};
use linkwork_sim::RapierSystem;

/// The Panda arm with Franka's inertial parameters (the dynamics benchmarks' file).
fn panda() -> Model {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../dynamics/tests/fixtures/panda_arm.urdf");
    read_urdf_file(path.as_ref(), &UrdfOptions::default()).unwrap().model
}

const Q0: [f64; 7] = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8];

/// `system` with a 16-bit encoder, one tick of delay and a torque drive on every joint, through
/// `Hardware`, in effort mode with constant commands.
fn instrumented<S: System>(system: S, joints: &[String]) -> Hardware<Instrumented<S>> {
    let mut s = Instrumented::new(system);
    for (k, j) in joints.iter().enumerate() {
        let sensor =
            SensorChain::new(1, core::f64::consts::TAU / 65536.0, 1e-5, k as u64, 1e-3).unwrap();
        let actuator = ActuatorChain::new(1, Drive::Torque, 80.0, 0.01, 0.05).unwrap();
        s = s.with_sensor(j, sensor).unwrap().with_actuator(j, actuator).unwrap();
    }
    let mut hw = Hardware::new(s).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let names: Vec<String> = joints.iter().map(|j| interface_name(j, EFFORT)).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    hw.switch_command_modes(&refs, &[]).unwrap();
    for (k, n) in names.iter().enumerate() {
        let h = hw.commands().handle(n).unwrap();
        hw.commands_mut().set(h, 0.1 * k as f64);
    }
    hw
}

fn benches(c: &mut Criterion) {
    let model = panda();
    let joints: Vec<String> =
        model.joints().iter().filter(|j| j.nv() > 0).map(|j| j.name.clone()).collect();
    let dt = 1e-3;
    // Every 5000 ticks the arm is put back, so that no benchmark runs into a pose far from the
    // others'.
    let mut raw = RapierSystem::builder(model.clone()).build().unwrap();
    raw.set_joint_state(&Q0, &[0.0; 7]).unwrap();
    let mut k = 0u64;
    c.bench_function("sim/step/panda/rapier_raw", |b| {
        b.iter(|| {
            k += 1;
            if k.is_multiple_of(5000) {
                raw.set_joint_state(&Q0, &[0.0; 7]).unwrap();
            }
            raw.step_world(black_box(dt));
        })
    });
    let mut sim = RapierSystem::builder(model.clone()).build().unwrap();
    sim.set_joint_state(&Q0, &[0.0; 7]).unwrap();
    let mut hw = instrumented(sim, &joints);
    let mut t = 0.0;
    c.bench_function("sim/step/panda/rapier", |b| {
        b.iter(|| {
            t += dt;
            hw.read(t, dt).unwrap();
            hw.write(t, dt).unwrap();
            if hw.system().inner().tick().is_multiple_of(5000) {
                hw.system_mut().inner_mut().set_joint_state(&Q0, &[0.0; 7]).unwrap();
            }
        })
    });
    let mut plant = DynamicsSystem::new(model.clone())
        .unwrap()
        .with_integrator(Integrator::SemiImplicitEuler, 1)
        .unwrap();
    plant.set_state(&Q0, &[0.0; 7]).unwrap();
    let mut hw = instrumented(plant, &joints);
    let mut ticks = 0u64;
    c.bench_function("sim/step/panda/dynamics", |b| {
        b.iter(|| {
            t += dt;
            ticks += 1;
            hw.read(t, dt).unwrap();
            hw.write(t, dt).unwrap();
            if ticks.is_multiple_of(5000) {
                hw.system_mut().inner_mut().set_state(&Q0, &[0.0; 7]).unwrap();
            }
        })
    });
}

criterion_group!(sim, benches);
criterion_main!(sim);
