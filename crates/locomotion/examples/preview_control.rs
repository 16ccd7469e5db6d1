//! Kajita's ZMP preview control (lecture 8): the gains at T = 5 ms, z_c = 0.814 m, Q_e = 1,
//! R = 10⁻⁶ and a 1.6 s preview, and the cart-table walking the issue's 10-step plan (0.3 m
//! steps, 0.2 m wide, 0.7 s single and 0.1 s double support, 0.24 × 0.14 m soles).
//!
//! Checks: the closed loop is stable; the ZMP follows its reference with an RMS below 2 mm and
//! a maximum below 12 mm and stays 50 mm inside the feet; before the first step the centre of
//! mass moves the "wrong" way first — the ZMP's counter-movement that starts the sway.
#![allow(clippy::print_stdout)]

use linkwork_locomotion::footsteps::{FootstepPlan, GaitParams};
use linkwork_locomotion::preview::{PreviewController, PreviewGains, PreviewParams};

fn main() -> anyhow::Result<()> {
    let params = PreviewParams::default();
    let gains = PreviewGains::new(params)?;
    let g_p = gains.g_p();
    println!(
        "T = {} s, z_c = {} m, Q_e = {}, R = {:e}, preview {} s ({} samples)",
        params.dt,
        params.z_c,
        params.q_e,
        params.r,
        params.horizon,
        gains.horizon_samples()
    );
    println!(
        "G_i = {:.4}, G_x = [{:.3}, {:.3}, {:.4}], G_p(1) = {:.4}, G_p(N/4) = {:.4}, G_p(N) = {:.6}",
        gains.g_i(),
        gains.g_x()[0],
        gains.g_x()[1],
        gains.g_x()[2],
        g_p[0],
        g_p[g_p.len() / 4],
        g_p[g_p.len() - 1]
    );
    println!("closed-loop spectral radius {:.6}", gains.spectral_radius());
    assert!(gains.spectral_radius() < 1.0);
    assert!((g_p[0] + gains.g_i()).abs() < 1e-9 * gains.g_i(), "G_p(1) = −G_i");
    assert!(g_p[g_p.len() - 1].abs() < 0.01 * g_p[0].abs(), "the far preview weighs little");

    // The issue's gait is the default one: 0.2 m wide, 0.24 × 0.14 m soles, 0.7 s + 0.1 s.
    let gait = GaitParams::default();
    let issue = (gait.step_width, gait.foot_size, gait.single_support, gait.double_support);
    assert_eq!(issue, (0.2, [0.24, 0.14], 0.7, 0.1));
    let plan = FootstepPlan::straight(10, 0.3, gait)?;
    let reference = plan.sample_zmp(params.dt)?;
    let mut controller = PreviewController::new(gains, reference[0])?;
    let (mut sum, mut max, mut margin) = (0.0, 0.0f64, f64::INFINITY);
    let mut earliest_lateral = 0.0f64;
    let first_shift = plan.params().settle;
    for k in 0..reference.len() - 1 {
        let state = controller.step(&reference[k..])?;
        let t = (k + 1) as f64 * params.dt;
        let e = (state.zmp - reference[k + 1]).norm();
        sum += e * e;
        max = max.max(e);
        margin = margin.min(plan.support_at(t)?.margin(&state.zmp)?);
        if t < first_shift {
            // The first shift goes onto the right foot (−y): the ZMP moves to +y first.
            earliest_lateral = earliest_lateral.max(state.zmp.y);
        }
    }
    let rms = (sum / (reference.len() - 1) as f64).sqrt();
    println!(
        "10 steps, {:.1} s: ZMP error RMS {:.3} mm, max {:.3} mm; smallest margin to the feet {:.1} mm",
        plan.duration(),
        rms * 1e3,
        max * 1e3,
        margin * 1e3
    );
    println!(
        "counter-movement: before the first shift towards −y the ZMP goes {:.2} mm to +y",
        earliest_lateral * 1e3
    );
    assert!(rms < 2e-3 && max < 12e-3 && margin >= 50e-3);
    assert!(earliest_lateral > 1e-4);
    Ok(())
}
