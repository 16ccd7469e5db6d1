//! The notes' two-link manipulator (lecture 8) by Lagrange's equations in closed form, next to
//! the recursive algorithms on the same arm as a URDF (`robots/two_link.urdf`).
//!
//! `cargo run -p linkwork-dynamics --example lagrange_two_link`
#![allow(clippy::print_stdout)]

// The NaN-aware largest |x| of the workspace's test support (a NaN must fail the check).
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_dynamics::lagrange::TwoLinkArm;
use linkwork_dynamics::{Data, crba, gravity, nonlinear_effects, rnea};
use linkwork_testkit::MaxAbs;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("two_link", &UrdfOptions::default())?.model;
    let arm = TwoLinkArm { m1: 2.0, m2: 1.0, d1: 0.6, d2: 0.4, g: -model.gravity().z };
    let (theta, theta_dot, theta_ddot) = ([0.6, -1.1], [1.5, -0.7], [0.4, 2.0]);
    let c = arm.coefficients(theta);
    println!("two-link arm at θ = {theta:?} rad (m1 = 2 kg, m2 = 1 kg, d1 = 0.6 m, d2 = 0.4 m)");
    println!("  D11 = {:.6}, D12 = D21 = {:.6}, D22 = {:.6}  (kg·m²)", c.d11, c.d12, c.d22);
    println!(
        "  D122 = D112 = D121 = {:.6}, D211 = {:.6}, D111 = D222 = D212 = D221 = 0",
        c.d122, c.d211
    );
    println!("  D1 = {:.6}, D2 = {:.6}  (N·m)", c.d1, c.d2);
    let mut data = Data::new(&model);
    let m = crba(&model, &mut data, &theta)?.clone();
    let g = gravity(&model, &mut data, &theta)?.clone();
    let nle = nonlinear_effects(&model, &mut data, &theta, &theta_dot)?.clone();
    let tau = rnea(&model, &mut data, &theta, &theta_dot, &theta_ddot)?.clone();
    let closed = arm.torques(theta, theta_dot, theta_ddot);
    let v = c.velocity_terms(theta_dot);
    println!(
        "  CRBA   M = [[{:.6}, {:.6}], [{:.6}, {:.6}]]",
        m[(0, 0)],
        m[(0, 1)],
        m[(1, 0)],
        m[(1, 1)]
    );
    println!(
        "  RNEA   G = [{:.6}, {:.6}], V = [{:.6}, {:.6}]",
        g[0],
        g[1],
        nle[0] - g[0],
        nle[1] - g[1]
    );
    println!("  τ Lagrange = [{:.9}, {:.9}] N·m", closed[0], closed[1]);
    println!("  τ RNEA     = [{:.9}, {:.9}] N·m", tau[0], tau[1]);
    let diff = [
        (m[(0, 0)] - c.d11).abs(),
        (m[(0, 1)] - c.d12).abs(),
        (m[(1, 1)] - c.d22).abs(),
        g[0] - c.d1,
        g[1] - c.d2,
        nle[0] - g[0] - v[0],
        nle[1] - g[1] - v[1],
        tau[0] - closed[0],
        tau[1] - closed[1],
    ]
    .max_abs();
    println!("  largest difference between the closed form and the recursions: {diff:.1e}");
    if diff > 1e-12 {
        return Err("the Lagrange closed form and the recursions disagree".into());
    }
    Ok(())
}
