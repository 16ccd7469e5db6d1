//! PD, PD with gravity compensation and computed torque on the same arm (lecture 9): `arm2`,
//! two uniform 2 kg rods of 0.5 m in a vertical plane, following q1 = 0.3 + 0.8 sin πt,
//! q2 = 0.6 + 0.6 sin 2πt at 1 kHz with ω_n = 20 rad/s, ζ = 1, on the forward-dynamics plant —
//! then the same with every link 20 % heavier than the controller's model, where an integral
//! term recovers most of what computed torque loses.
//!
//! Checks: computed torque below 1 mrad and under a tenth of PD + gravity, PD + gravity under
//! 0.6 × PD; with the heavier plant, CTC + integral under a quarter of CTC.
#![allow(clippy::print_stdout)]

use core::f64::consts::PI;

use linkwork_control::{
    ControllerManager, DynamicsSystem, Hardware, JointController, JointGains, JointLaw,
};
use linkwork_description::urdf::{UrdfOptions, read_urdf_str};
use linkwork_description::{Model, robots};
use linkwork_trajectory::{Sinusoid, Trajectory};

fn reference(duration: f64) -> Sinusoid {
    Sinusoid::new(&[0.3, 0.6], &[0.8, 0.6], &[PI, 2.0 * PI], &[0.0, 0.0], duration)
        .unwrap_or_else(|e| panic!("{e}"))
}

/// arm2 with every mass and inertia × `factor`.
fn arm2(factor: f64) -> Result<Model, Box<dyn std::error::Error>> {
    let text = robots::robot("arm2")?.urdf;
    let scaled = text
        .replace(r#"<mass value="2"/>"#, &format!(r#"<mass value="{}"/>"#, 2.0 * factor))
        .replace(
            r#"ixx="0.0004" ixy="0" ixz="0" iyy="0.0418667" iyz="0" izz="0.0418667""#,
            &format!(
                r#"ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}""#,
                0.0004 * factor,
                0.0418667 * factor,
                0.0418667 * factor
            ),
        );
    Ok(read_urdf_str(&scaled, "arm2.urdf", &UrdfOptions::default())?.model)
}

/// RMS tracking error per joint (rad) of `law` over `seconds` on a plant of masses × `factor`.
fn track(
    law: JointLaw,
    gains: JointGains,
    factor: f64,
    seconds: f64,
) -> Result<[f64; 2], Box<dyn std::error::Error>> {
    let r = reference(seconds);
    let start = r.sample(0.0);
    let mut plant = DynamicsSystem::new(arm2(factor)?)?;
    plant.set_state(start.position.as_slice(), start.velocity.as_slice())?;
    let mut hw = Hardware::new(plant)?;
    hw.configure()?;
    hw.activate()?;
    let mut m = ControllerManager::new(hw, 1000.0)?;
    let c = JointController::new("c", law, gains, arm2(1.0)?, Box::new(reference(seconds)))?;
    let id = m.load(Box::new(c), 1)?;
    m.activate(id)?;
    let handles = [
        m.hardware().states().handle("joint1/position")?,
        m.hardware().states().handle("joint2/position")?,
    ];
    let ticks = (seconds * 1000.0) as usize;
    let mut sum = [0.0; 2];
    for k in 0..ticks {
        m.tick()?;
        let want = r.sample(k as f64 * 1e-3);
        for j in 0..2 {
            sum[j] += (want.position[j] - m.hardware().states().get(handles[j])).powi(2);
        }
    }
    Ok(sum.map(|s| (s / ticks as f64).sqrt()))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seconds = 2.0;
    let g = JointGains::natural(20.0, 1.0);
    let pd = track(JointLaw::Pd, g, 1.0, seconds)?;
    let pdg = track(JointLaw::PdGravity, g, 1.0, seconds)?;
    let ctc = track(JointLaw::ComputedTorque, g, 1.0, seconds)?;
    println!("RMS tracking error over {seconds} s (rad, joint 1 / joint 2):");
    println!("  PD               {:.2e} / {:.2e}", pd[0], pd[1]);
    println!("  PD + gravity     {:.2e} / {:.2e}", pdg[0], pdg[1]);
    println!("  computed torque  {:.2e} / {:.2e}", ctc[0], ctc[1]);
    for j in 0..2 {
        assert!(ctc[j] < 1e-3 && ctc[j] < 0.1 * pdg[j] && pdg[j] < 0.6 * pd[j]);
    }
    let heavy = track(JointLaw::ComputedTorque, g, 1.2, seconds)?;
    let heavy_i = track(
        JointLaw::ComputedTorqueIntegral,
        JointGains::natural_with_integral(20.0),
        1.2,
        seconds,
    )?;
    println!("every link 20 % heavier than the model:");
    println!("  computed torque             {:.2e} / {:.2e}", heavy[0], heavy[1]);
    println!("  computed torque + integral  {:.2e} / {:.2e}", heavy_i[0], heavy_i[1]);
    for j in 0..2 {
        assert!(heavy_i[j] < 0.25 * heavy[j]);
    }
    Ok(())
}
