//! The same computed-torque controller of linkwork-control, unchanged, on two simulators of the
//! PUMA 560: linkwork-control's forward-dynamics plant (ABA, RK4) and rapier's multibody — a
//! quintic move of every joint in 1.5 s at 1 kHz, the tracking errors side by side.
//!
//! Checks: both below 0.1 mrad RMS on every joint; rapier within 5× of the plant (its
//! semi-implicit, first-order integration: measured 0.9 … 4.2× on the six joints).
#![allow(clippy::print_stdout)]

use linkwork_control::{
    ControllerManager, DynamicsSystem, Hardware, JointController, JointGains, JointLaw, System,
};
use linkwork_description::{Model, robots, urdf::UrdfOptions};
use linkwork_sim::RapierSystem;
use linkwork_trajectory::{PolynomialSegment, Trajectory};

fn reference() -> Result<PolynomialSegment, Box<dyn std::error::Error>> {
    let q0 = [0.0, 0.5, -1.2, 0.0, 0.4, 0.0];
    let q1 = [0.8, 0.9, -0.6, 0.5, -0.3, 1.0];
    let z = [0.0; 6];
    Ok(PolynomialSegment::quintic((&q0, &z, &z), (&q1, &z, &z), 1.5)?)
}

fn rms<S: System>(model: &Model, system: S) -> Result<Vec<f64>, Box<dyn std::error::Error>> {
    let mut hw = Hardware::new(system)?;
    hw.configure()?;
    hw.activate()?;
    let mut m = ControllerManager::new(hw, 1000.0)?;
    let gains = JointGains::natural(30.0, 1.0);
    let c = JointController::new(
        "ctc",
        JointLaw::ComputedTorque,
        gains,
        model.clone(),
        Box::new(reference()?),
    )?;
    let id = m.load(Box::new(c), 1)?;
    m.activate(id)?;
    let r = reference()?;
    let mut sum = [0.0; 6];
    for k in 0..1500 {
        m.tick()?;
        let want = r.sample(k as f64 * 1e-3);
        for (j, s) in sum.iter_mut().enumerate() {
            let e = want.position[j] - m.hardware().states().values()[3 * j];
            *s += e * e;
        }
    }
    Ok(sum.iter().map(|s| (s / 1500.0).sqrt()).collect())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let start = reference()?.sample(0.0);
    let (q0, v0) = (start.position.as_slice(), start.velocity.as_slice());
    let mut plant = DynamicsSystem::new(model.clone())?;
    plant.set_state(q0, v0)?;
    let mut sim = RapierSystem::builder(model.clone()).build()?;
    sim.set_joint_state(q0, v0)?;
    let on_plant = rms(&model, plant)?;
    let on_rapier = rms(&model, sim)?;
    println!("computed torque, ω_n = 30 rad/s, PUMA 560 quintic move, RMS error (rad):");
    println!("  joint   DynamicsSystem      rapier");
    for j in 0..6 {
        println!("  {}       {:.3e}          {:.3e}", j + 1, on_plant[j], on_rapier[j]);
    }
    for j in 0..6 {
        assert!(on_plant[j] < 1e-4 && on_rapier[j] < 1e-4, "joint {}", j + 1);
        assert!(on_rapier[j] < 5.0 * on_plant[j], "joint {}", j + 1);
    }
    Ok(())
}
