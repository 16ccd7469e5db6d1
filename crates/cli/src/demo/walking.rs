//! Section 12 of the demo: walking (lecture 8) — Kajita's preview control on the issue's
//! 10-step plan, then the 12-DoF biped's pattern through whole-body IK (its multibody ZMP in its
//! feet) and 10 steps on rapier's ground.

use std::io::Write;

use anyhow::{Result, ensure};
use linkwork::description::{robots, urdf::UrdfOptions};
use linkwork::locomotion::footsteps::{FootstepPlan, GaitParams};
use linkwork::locomotion::preview::{PreviewController, PreviewGains, PreviewParams};
use linkwork::locomotion::sim_walk::{SimWalkOptions, walk_in_sim};
use linkwork::locomotion::{BipedConfig, WalkingPattern, refine};

use super::report::{Pictures, section};

pub(super) fn walk(out: &mut dyn Write, pictures: &mut Pictures) -> Result<()> {
    section(out, "12. Walking (lecture 8): ZMP preview control and a biped on rapier's ground")?;
    let params = PreviewParams::default();
    let gains = PreviewGains::new(params)?;
    writeln!(
        out,
        "Kajita's preview control, T = 5 ms, z_c = 0.814 m, Q_e = 1, R = 1e-6, 1.6 s preview: G_i = {:.2}, closed-loop spectral radius {:.5}",
        gains.g_i(),
        gains.spectral_radius()
    )?;
    ensure!(gains.spectral_radius() < 1.0, "the preview loop is unstable");
    let plan = FootstepPlan::straight(10, 0.3, GaitParams::default())?;
    let reference = plan.sample_zmp(params.dt)?;
    let mut cart = PreviewController::new(gains, reference[0])?;
    let (mut sum, mut max, mut margin) = (0.0, 0.0f64, f64::INFINITY);
    for k in 0..reference.len() - 1 {
        let state = cart.step(&reference[k..])?;
        let e = (state.zmp - reference[k + 1]).norm();
        sum += e * e;
        max = max.max(e);
        margin = margin.min(plan.support_at((k + 1) as f64 * params.dt)?.margin(&state.zmp)?);
    }
    let rms = (sum / (reference.len() - 1) as f64).sqrt();
    writeln!(
        out,
        "  10 steps of 0.3 m: the cart-table's ZMP follows its reference to RMS {:.2} mm, max {:.2} mm, {:.1} mm inside the feet",
        rms * 1e3,
        max * 1e3,
        margin * 1e3
    )?;
    ensure!(rms < 2e-3 && max < 12e-3 && margin >= 50e-3, "preview tracking out of bounds");

    let model = robots::load("biped", &UrdfOptions::floating())?.model;
    let config = BipedConfig::default();
    let plan = FootstepPlan::straight(10, 0.05, config.gait())?;
    let pattern = WalkingPattern::new(plan, config.preview(&model)?)?;
    let (pattern, playback, errors) = refine(&model, &config, pattern, 2)?;
    let mut inside = f64::INFINITY;
    for (k, p) in playback.zmp.iter().enumerate() {
        inside = inside.min(pattern.plan().support_at(pattern.time(k))?.margin(p)?);
    }
    writeln!(
        out,
        "The 12-DoF biped ({:.2} kg), 10 steps of 5 cm by whole-body IK: the multibody ZMP error {:.1} → {:.1} mm after two rounds of the dynamics filter, {:.1} mm inside the feet",
        model.total_mass(),
        errors[0] * 1e3,
        errors[2] * 1e3,
        inside * 1e3
    )?;
    ensure!(inside > 0.0, "the planned ZMP leaves the feet");
    let report = walk_in_sim(&model, &config, &pattern, &SimWalkOptions::default())?;
    let [start, end] = report.com_path;
    // No "-0.000" for a start a picometre behind the origin.
    let shown = |v: f64| if v.abs() < 5e-4 { 0.0 } else { v };
    let (cop_margin, outside) = report.cop_margin();
    writeln!(
        out,
        "  on rapier: {}, the centre of mass from x = {:.3} to {:.3} m (planned 0.500), the measured CoP in the soles on the ground at every sample off the exchanges ({outside} outside, smallest margin {:.2} mm)",
        if report.fell.is_none() { "no fall" } else { "FELL" },
        shown(start.x),
        shown(end.x),
        cop_margin * 1e3
    )?;
    ensure!(report.fell.is_none(), "the biped fell");
    ensure!(outside == 0 && (end.x - 0.5).abs() < 0.03, "the walk missed its plan");
    let series = crate::walk_cmd::Series {
        t: report.samples.iter().map(|s| s.t).collect(),
        reference: report.samples.iter().map(|s| s.zmp_reference).collect(),
        actual: report.samples.iter().map(|s| s.cop).collect(),
        com: report.samples.iter().map(|s| s.com.into()).collect(),
        margin: cop_margin,
        fell_at: report.fell,
        ik_error: report.ik_error,
    };
    pictures.add("biped_walk.svg", "The biped's 10 steps on rapier: footprints, the ZMP reference and the measured CoP, the centre of mass (section 12)", || {
        Ok(crate::walk_cmd::picture(&pattern, &series))
    })?;
    writeln!(out, "  (`linkwork walk --backend sim --svg walk.svg` draws it)")?;
    writeln!(out)?;
    Ok(())
}
