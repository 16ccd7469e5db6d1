//! Sections 13 and 14 of the demo: control (lecture 9) — PD, PD + gravity and computed torque
//! on `arm2`, the PUMA's two loop rates through the program runner — and the same controller on
//! simulated hardware (rapier).

use std::io::Write;

use anyhow::{Result, ensure};
use core::f64::consts::PI;
use linkwork::control::{
    ControllerManager, DynamicsSystem, Hardware, JointController, JointGains, JointLaw, System,
};
use linkwork::description::{Model, robots, urdf::UrdfOptions};
use linkwork::planning::program::{Cell, Program, RunOptions, Runner, Statement, Target};
use linkwork::sim::RapierSystem;
use linkwork::trajectory::{Sinusoid, Trajectory};

use super::report::{Pictures, section};
use crate::plot::{Panel, svg};

/// The benchmark reference of lecture 9 on `arm2`: q1 = 0.3 + 0.8 sin πt, q2 = 0.6 + 0.6 sin 2πt.
fn reference() -> Result<Sinusoid> {
    Ok(Sinusoid::new(&[0.3, 0.6], &[0.8, 0.6], &[PI, 2.0 * PI], &[0.0, 0.0], 2.0)?)
}

/// RMS tracking errors per joint (rad), the sample times (s) and both joints' error series.
type Tracked = ([f64; 2], Vec<f64>, [Vec<f64>; 2]);

/// RMS tracking error per joint (rad) of `law` on `system` over 2 s at 1 kHz, and the error
/// series of both joints (every 10th tick).
fn track<S: System>(system: S, model: &Model, law: JointLaw) -> Result<Tracked> {
    let mut hw = Hardware::new(system)?;
    hw.configure()?;
    hw.activate()?;
    let mut m = ControllerManager::new(hw, 1000.0)?;
    let gains = JointGains::natural(20.0, 1.0);
    let c = JointController::new("c", law, gains, model.clone(), Box::new(reference()?))?;
    let id = m.load(Box::new(c), 1)?;
    m.activate(id)?;
    let handles = [
        m.hardware().states().handle("joint1/position")?,
        m.hardware().states().handle("joint2/position")?,
    ];
    let r = reference()?;
    let (mut sum, mut times, mut errors) = ([0.0; 2], Vec::new(), [Vec::new(), Vec::new()]);
    for k in 0..2000 {
        m.tick()?;
        let want = r.sample(k as f64 * 1e-3);
        if k % 10 == 0 {
            times.push(k as f64 * 1e-3);
        }
        for j in 0..2 {
            let e = want.position[j] - m.hardware().states().get(handles[j]);
            sum[j] += e * e;
            if k % 10 == 0 {
                errors[j].push(e);
            }
        }
    }
    Ok((sum.map(|s| (s / 2000.0).sqrt()), times, errors))
}

fn plant(model: &Model) -> Result<DynamicsSystem> {
    let start = reference()?.sample(0.0);
    let mut p = DynamicsSystem::new(model.clone())?;
    p.set_state(start.position.as_slice(), start.velocity.as_slice())?;
    Ok(p)
}

pub(super) fn control_loops(out: &mut dyn Write, pictures: &mut Pictures) -> Result<()> {
    section(
        out,
        "13. Control (lecture 9): PD, PD + gravity, computed torque; the PUMA's two loop rates",
    )?;
    let arm = robots::load("arm2", &UrdfOptions::default())?.model;
    writeln!(
        out,
        "arm2 (two 2 kg rods of 0.5 m, vertical plane) follows q1 = 0.3 + 0.8 sin πt, q2 = 0.6 + 0.6 sin 2πt at 1 kHz, ω_n = 20 rad/s, ζ = 1:"
    )?;
    let mut rms = Vec::new();
    let mut series = Vec::new();
    let mut times = Vec::new();
    for (name, law) in [
        ("PD", JointLaw::Pd),
        ("PD + gravity", JointLaw::PdGravity),
        ("computed torque", JointLaw::ComputedTorque),
    ] {
        let (r, t, e) = track(plant(&arm)?, &arm, law)?;
        writeln!(out, "  {name:<16} RMS error {:.2e} / {:.2e} rad", r[0], r[1])?;
        rms.push(r);
        series.push((name, e));
        times = t;
    }
    let ordered =
        |j: usize| rms[2][j] < 1e-3 && rms[2][j] < 0.1 * rms[1][j] && rms[1][j] < 0.6 * rms[0][j];
    ensure!(ordered(0) && ordered(1), "the laws are out of order");
    writeln!(
        out,
        "  gravity compensation halves PD's error; the model's full dynamics take another factor of ten"
    )?;
    pictures.add(
        "control_laws.svg",
        "Tracking errors of PD, PD + gravity and computed torque on arm2 (section 13)",
        || {
            let error = |j: usize| series.iter().map(|(_, e)| e[j].clone()).collect();
            let panels = [
                Panel::new("joint 1 error", "rad", error(0)),
                Panel::new("joint 2 error", "rad", error(1)),
            ];
            let names: Vec<String> = series.iter().map(|(n, _)| (*n).to_owned()).collect();
            Ok(svg("arm2: PD, PD + gravity, computed torque", &times, &panels, &names))
        },
    )?;

    let puma = robots::load("puma560", &UrdfOptions::default())?.model;
    let mut p = DynamicsSystem::new(puma.clone())?;
    p.set_state(&[0.0; 6], &[0.0; 6])?;
    let mut runner = Runner::new(puma, p, Cell::new("tool"), RunOptions::new(6))?;
    let program = Program {
        statements: vec![
            Statement::MoveJ { target: Target::Joints(vec![0.8, -0.2, 0.3, 1.0, -0.5, 1.5]) },
            Statement::MoveJ { target: Target::Joints(vec![0.0; 6]) },
        ],
    };
    let report = runner.run(&program)?;
    writeln!(
        out,
        "The PUMA 560 there and back ({:.2} s of motion): the servo at 1143 Hz ({} ticks) runs computed torque on set points the trajectory level makes every 32nd tick ({} updates, 35.7 Hz), held to second order in between — tracking RMS {:.2e} rad, largest {:.2e} rad",
        report.motion_time,
        report.ticks,
        report.trajectory_updates,
        report.rms_error,
        report.max_error
    )?;
    ensure!(
        report.trajectory_updates == report.ticks.div_ceil(32),
        "the trajectory level did not run every 32nd tick"
    );
    ensure!(report.max_error < 5e-3, "the PUMA left its path");
    writeln!(out)?;
    Ok(())
}

pub(super) fn simulated(out: &mut dyn Write, _: &mut Pictures) -> Result<()> {
    section(out, "14. Simulated hardware: the same controller on rapier")?;
    let arm = robots::load("arm2", &UrdfOptions::default())?.model;
    let (on_plant, _, _) = track(plant(&arm)?, &arm, JointLaw::ComputedTorque)?;
    let start = reference()?.sample(0.0);
    let mut sim = RapierSystem::builder(arm.clone()).build()?;
    sim.set_joint_state(start.position.as_slice(), start.velocity.as_slice())?;
    let (on_rapier, _, _) = track(sim, &arm, JointLaw::ComputedTorque)?;
    writeln!(
        out,
        "computed torque on arm2 through the same hardware interface: RMS {:.2e} / {:.2e} rad on rapier's multibody, {:.2e} / {:.2e} on the forward-dynamics plant",
        on_rapier[0], on_rapier[1], on_plant[0], on_plant[1]
    )?;
    for j in 0..2 {
        ensure!(
            on_rapier[j] < 1e-3 && on_rapier[j] < 10.0 * on_plant[j],
            "rapier's tracking is off"
        );
    }
    writeln!(
        out,
        "  (rapier's solver is first order per substep; `linkwork sim arm2 --reference examples/inputs/arm2_reference.json --fault …` injects faults)"
    )?;
    writeln!(out)?;
    Ok(())
}
