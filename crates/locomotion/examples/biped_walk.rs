//! The 12-DoF biped of robots/ walks 10 steps on rapier's ground (feature `sim`): footsteps,
//! Kajita's preview control, two rounds of the dynamics filter on the multibody ZMP, whole-body
//! IK per 5 ms tick warm-started from the last, position and velocity targets for the joints'
//! drives, re-anchoring at each touchdown and attitude feedback from the pelvis.
//!
//! Checks: the robot does not fall and stands at the end of its plan; the measured centre of
//! pressure stays in the support polygon of the soles on the ground outside the exchange
//! instants; the multibody ZMP of the planned motion stays inside the feet.
#![allow(clippy::print_stdout)]

use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_locomotion::footsteps::FootstepPlan;
use linkwork_locomotion::sim_walk::{SimWalkOptions, walk_in_sim};
use linkwork_locomotion::{BipedConfig, WalkingPattern, refine};

fn main() -> anyhow::Result<()> {
    let model = robots::load("biped", &UrdfOptions::floating())?.model;
    let config = BipedConfig::default();
    let gait = config.gait();
    let preview = config.preview(&model)?;
    println!(
        "biped, {:.2} kg, centre of mass {:.3} m high: 10 steps of 5 cm, {} m wide, {} s single and {} s double support",
        model.total_mass(),
        preview.z_c,
        gait.step_width,
        gait.single_support,
        gait.double_support
    );
    let plan = FootstepPlan::straight(10, 0.05, gait)?;
    let pattern = WalkingPattern::new(plan, preview)?;
    let (pattern, playback, errors) = refine(&model, &config, pattern, 2)?;
    let mm: Vec<String> = errors.iter().map(|e| format!("{:.2}", e * 1e3)).collect();
    println!(
        "largest multibody ZMP error of the pattern, per dynamics-filter round: {} mm",
        mm.join(" → ")
    );
    let mut margin = f64::INFINITY;
    for (k, p) in playback.zmp.iter().enumerate() {
        margin = margin.min(pattern.plan().support_at(pattern.time(k))?.margin(p)?);
    }
    println!("the planned motion's multibody ZMP stays {:.1} mm inside the feet", margin * 1e3);
    assert!(errors[2] < errors[0] && margin > 0.02);

    let report = walk_in_sim(&model, &config, &pattern, &SimWalkOptions::default())?;
    let [start, end] = report.com_path;
    let planned = pattern.plan().end();
    let middle = (planned[0].centre.coords + planned[1].centre.coords) / 2.0;
    let (cop_margin, outside) = report.cop_margin();
    let (rms, max) = report.cop_tracking();
    println!(
        "simulated: {} ticks, {}; centre of mass ({:.3}, {:.3}) → ({:.3}, {:.3}) m (the plan ends at ({:.3}, {:.3})), {:.4} m/s at the end",
        report.samples.len(),
        report.fell.map_or("did not fall".to_owned(), |t| format!("fell at {t:.2} s")),
        start.x,
        start.y,
        end.x,
        end.y,
        middle.x,
        middle.y,
        report.final_speed
    );
    println!(
        "measured CoP: {outside} samples outside the support polygon (exchanges aside), smallest margin {:.2} mm; from the ZMP reference RMS {:.1} mm, max {:.1} mm",
        cop_margin * 1e3,
        rms * 1e3,
        max * 1e3
    );
    assert!(report.fell.is_none());
    assert!((end.xy() - middle).norm() < 0.03 && report.final_speed < 0.01);
    assert_eq!(outside, 0);
    Ok(())
}
