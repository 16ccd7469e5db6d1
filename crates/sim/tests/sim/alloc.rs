//! The simulator's tick allocates nothing of its own: a tick through `Hardware` and
//! `Instrumented` (sensor and actuator chains) makes exactly the allocations of rapier's own
//! physics step on the same motion (counting allocator, per thread).

use linkwork_control::{
    ActuatorChain, Drive, EFFORT, Hardware, Instrumented, SensorChain, interface_name,
};
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::testing::allocations_during;
use linkwork_sim::RapierSystem;

#[test]
fn a_tick_adds_no_allocation_to_rapiers_step() {
    let model = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
    let q0 = [0.1, 0.6, -2.5, 0.2, 0.4, -0.3];
    let build = || {
        let mut sim = RapierSystem::builder(model.clone()).build().unwrap();
        sim.set_joint_state(&q0, &[0.0; 6]).unwrap();
        sim
    };
    // rapier alone, 200 steps from rest under gravity.
    let mut raw = build();
    let rapier = allocations_during(|| {
        for _ in 0..200 {
            raw.step_world(1e-3);
        }
    });
    // The same motion through the hardware interface: zero effort commands through actuator
    // chains (no friction), noisy encoders on every joint.
    let mut system = Instrumented::new(build());
    let joints: Vec<String> = system.inner().joint_names().map(str::to_owned).collect();
    for (k, j) in joints.iter().enumerate() {
        let sensor = SensorChain::new(1, 1e-4, 1e-5, k as u64, 1e-3).unwrap();
        let actuator = ActuatorChain::new(1, Drive::Torque, 100.0, 0.0, 0.0).unwrap();
        system = system.with_sensor(j, sensor).unwrap().with_actuator(j, actuator).unwrap();
    }
    let mut hw = Hardware::new(system).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let names: Vec<String> = joints.iter().map(|j| interface_name(j, EFFORT)).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    hw.switch_command_modes(&refs, &[]).unwrap();
    let ours = allocations_during(|| {
        for k in 0..200 {
            let t = k as f64 * 1e-3;
            hw.read(t, 1e-3).unwrap();
            hw.write(t, 1e-3).unwrap();
        }
    });
    // The same motion, bit for bit, so the same branches of rapier ran.
    hw.read(0.2, 1e-3).unwrap();
    let end = hw.system().true_state().to_vec();
    let mut back = vec![0.0; end.len()];
    linkwork_control::System::read(&mut raw, 0.2, 1e-3, &mut back).unwrap();
    assert_eq!(end[0].to_bits(), back[0].to_bits());
    println!(
        "200 steps of the PUMA: rapier allocates {rapier} times, a tick through the interface {ours}"
    );
    assert!(rapier > 0, "positive control: rapier's multibody step allocates");
    assert_eq!(ours, rapier);
}
