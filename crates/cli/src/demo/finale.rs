//! Section 17 of the demo, the finale: the PUMA 560 picks a box from a table and places it on a
//! shelf behind a pillar — the program of examples/programs/pick_place.json (built in) on
//! rapier: the grasp by the position equation, IK of the grasp, the transfer planned around the
//! pillar with the box, time-optimal, computed torque at 1143 Hz on the simulated hardware.

use std::io::Write;
use std::path::Path;

use anyhow::{Result, ensure};

use super::report::{Pictures, section};
use crate::plot::{Panel, svg};
use crate::run_cmd::{Backend, execute, load_str};
use crate::view_cmd::{OBJECT_COLOR, ObjectTrack, Scene, obstacle_boxes, page};

/// The program, as shipped in examples/programs/ (`programs` in this crate links there, so
/// that the packaged crate carries it).
const PROGRAM: &str = include_str!("../../programs/pick_place.json");

pub(super) fn pick_and_place(out: &mut dyn Write, pictures: &mut Pictures) -> Result<()> {
    section(out, "17. Finale: the PUMA 560 picks a box from a table and places it on a shelf")?;
    let loaded = load_str(PROGRAM, "examples/programs/pick_place.json", Path::new("."))?;
    let (report, stopped) = execute(&loaded, Backend::Rapier, 16)?;
    if let Some(e) = stopped {
        anyhow::bail!("the pick and place stopped: {e}");
    }
    let ops: Vec<&str> = report.statements.iter().map(|s| s.op).collect();
    writeln!(out, "the program (examples/programs/pick_place.json): {}", ops.join(" → "))?;
    let grasp = report.statements.iter().find(|s| s.op == "movej").map_or(0.0, |s| s.end);
    let planned: Vec<String> = report
        .statements
        .iter()
        .filter_map(|s| {
            s.planned
                .map(|(n, l)| format!("{n} samples, {l:.2} rad in {:.1} ms", 1e3 * s.planning_time))
        })
        .collect();
    writeln!(
        out,
        "  grasp frame by Z·T6·E = box·G, reached at t = {grasp:.2} s; transfers planned around the pillar with the box held ({}), time-optimal",
        planned.join("; ")
    )?;
    let peak: Vec<String> = report.peak_effort.iter().map(|t| format!("{t:.1}")).collect();
    writeln!(
        out,
        "  on rapier, computed torque at 1143 Hz: planning {:.1} ms in all, motion {:.2} s of {:.2} s, tracking RMS {:.2e} rad (largest {:.2e}), peak |τ| [{}] N·m",
        1e3 * report.planning_time,
        report.motion_time,
        report.duration,
        report.rms_error,
        report.max_error,
        peak.join(", ")
    )?;
    let b = &report.objects[0];
    let place = linkwork::geometry::Vector3::new(0.35, -0.5, 0.536);
    let off = (b.pose.translation - place).norm();
    let p = b.pose.translation;
    writeln!(
        out,
        "  the box arrived: it rests on the shelf at ({:.3}, {:.3}, {:.3}) m, {:.1} mm from its place, released and simulated",
        p.x,
        p.y,
        p.z,
        1e3 * off
    )?;
    ensure!(!b.held && b.simulated && off < 5e-3, "the box did not arrive: {off} m off");
    ensure!(report.max_error < 5e-3, "tracking out of tolerance");
    let times: Vec<f64> = report.records.iter().map(|r| r.t).collect();
    let n = report.joints.len();
    let column =
        |f: &dyn Fn(&linkwork::planning::program::RecordSample, usize) -> f64| -> Vec<Vec<f64>> {
            (0..n).map(|j| report.records.iter().map(|r| f(r, j)).collect()).collect()
        };
    let (q, e, tau) = (
        column(&|r, j| r.q[j]),
        column(&|r, j| r.reference[j] - r.q[j]),
        column(&|r, j| r.effort[j]),
    );
    pictures.add(
        "pick_and_place.svg",
        "The pick and place on rapier: joints, tracking errors and torques (section 17)",
        || {
            let panels = [
                Panel::new("joints", "rad", q.clone()),
                Panel::new("tracking error", "rad", e.clone()),
                Panel::new("torque", "N·m", tau.clone()),
            ];
            Ok(svg("PUMA 560 pick and place on rapier", &times, &panels, &report.joints))
        },
    )?;
    // The run in 3D: the arm from its records, the box carried and set down, the obstacles.
    let order = linkwork::description::JointOrder::new(&loaded.model, None)?;
    let mut samples = Vec::with_capacity(report.records.len());
    for r in &report.records {
        samples.push((r.t, order.q(&loaded.model, &r.q, "a record")?));
    }
    let mut objects: Vec<ObjectTrack> = loaded
        .cell
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| ObjectTrack {
            size: o.size,
            poses: report.records.iter().map(|r| r.objects[i]).collect(),
            color: OBJECT_COLOR,
        })
        .collect();
    objects.extend(obstacle_boxes(&loaded.cell));
    let scene = Scene {
        model: &loaded.model,
        samples,
        shown: report.records.iter().map(|r| r.q.clone()).collect(),
        joint_names: report.joints.clone(),
        units: vec!["rad"; report.joints.len()],
        objects,
        frames: false,
        base: loaded.cell.base,
    };
    let (html, _) = page(&scene, "linkwork demo: the PUMA 560's pick and place on rapier")?;
    pictures.add_view(
        "pick_and_place.html",
        "The pick and place in 3D (section 17): orbit, play, scrub",
        &html,
    )?;
    writeln!(
        out,
        "  the run in 3D: pick_and_place.html (`linkwork view puma560 --record FILE --program PROGRAM.json` draws any run)"
    )?;
    writeln!(
        out,
        "  (`linkwork run examples/programs/pick_place.json --backend mock|dynamics|rapier` runs it on each)"
    )?;
    writeln!(out)?;
    Ok(())
}
