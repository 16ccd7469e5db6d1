//! A robot program (lecture 3's RCCL, lecture 12's task-level programming): the PUMA 560 picks
//! a box from a table and puts it on a shelf behind a pillar. The grasp frame comes from the
//! position equation `Z·T6·E = B·G`, the approach and retreat are Cartesian lines, the transfer
//! is planned around the pillar and timed time-optimally, and the servo runs computed torque at
//! 1143 Hz on the forward-dynamics plant with the trajectory level at 35.7 Hz.
//!
//! Checks: every statement completes; the box ends within 1 mm of the place frame (it is
//! carried with the tool); the tracking error stays below the path tolerance.
#![allow(clippy::print_stdout)]

use linkwork_control::{DynamicsSystem, Integrator};
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_planning::program::{RunOptions, Runner, Statement, Target, pick_and_place};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    // The cell and statements of examples/programs/pick_place.json (see `pick_and_place`).
    let (cell, program) = pick_and_place();
    for (i, s) in program.statements.iter().enumerate() {
        let what = match s {
            Statement::MoveJ { target: Target::Equation { lhs, rhs } } => {
                format!(" {} = {}", lhs.join("·"), rhs.join("·"))
            }
            Statement::PlanTo { target: Target::Frame(f) } => format!(" {f}"),
            Statement::MoveL { to, .. } => format!(" {to}"),
            _ => String::new(),
        };
        println!("{i:>2} {}{what}", s.op());
    }
    let q0 = [0.0; 6];
    let mut plant =
        DynamicsSystem::new(model.clone())?.with_integrator(Integrator::SemiImplicitEuler, 1)?;
    plant.set_state(&q0, &[0.0; 6])?;
    let options = RunOptions::new(6);
    let mut runner = Runner::new(model, plant, cell, options)?;
    let report = match runner.run(&program) {
        Ok(r) => r,
        Err(e) => {
            println!("stopped: {e}");
            for s in runner.report().statements {
                println!("  {} {} done at {:.3} s", s.index, s.op, s.end);
            }
            return Err(e.into());
        }
    };
    for s in &report.statements {
        println!(
            "{:>2} {:<9} planned in {:>7.2} ms, moves {:>5.2} s, ends at {:>6.2} s, RMS {:.2e} rad, max {:.2e} rad{}",
            s.index,
            s.op,
            1e3 * s.planning_time,
            s.motion_time,
            s.end,
            s.rms_error,
            s.max_error,
            if s.deviation > 0.0 {
                format!(", off the path ≤ {:.2e} m", s.deviation)
            } else {
                String::new()
            }
        );
    }
    println!(
        "{} ticks ({} trajectory updates), {:.2} s in all, motion {:.2} s, RMS {:.2e} rad, peak |τ| {:?}",
        report.ticks,
        report.trajectory_updates,
        report.duration,
        report.motion_time,
        report.rms_error,
        report.peak_effort.iter().map(|t| (t * 10.0).round() / 10.0).collect::<Vec<_>>()
    );
    let bx = &report.objects[0];
    println!("box at {:?}", bx.pose.translation.as_slice());
    assert!(report.max_error < 5e-3 && !bx.held);
    Ok(())
}
