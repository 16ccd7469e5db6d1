//! Inverse dynamics of the PUMA 560 along a motion (lecture 8): the torques a quintic
//! rest-to-rest move needs, split into the notes' parts τ = M(Θ)·Θ̈ + V(Θ, Θ̇) + G(Θ).
//!
//! `cargo run -p linkwork-dynamics --example inverse_dynamics`
#![allow(clippy::print_stdout)]

// The NaN-aware largest |x| of the workspace's test support (a NaN must fail the check).
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_dynamics::{Data, crba, gravity, nonlinear_effects, rnea};
use linkwork_testkit::MaxAbs;
use nalgebra::DVector;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let mut data = Data::new(&model);
    let (q0, q1) = ([0.0, -0.8, 0.4, 0.0, 0.5, 0.0], [1.2, 0.3, -0.6, 0.8, -0.4, 1.0]);
    let duration = 1.5;
    println!("PUMA 560, quintic rest-to-rest move in {duration} s; torques of joints 1-3 (N·m)");
    println!(
        "   t (s)   τ (RNEA)                   = M·q̈                       + V (Coriolis)             + G (gravity)"
    );
    let mut worst = 0.0f64;
    for k in 0..=10 {
        let t = duration * k as f64 / 10.0;
        // s(τ) = 10τ³ − 15τ⁴ + 6τ⁵: zero velocity and acceleration at both ends.
        let u = t / duration;
        let s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
        let ds = 30.0 * u * u * (1.0 - u) * (1.0 - u) / duration;
        let dds = 60.0 * u * (1.0 - 3.0 * u + 2.0 * u * u) / (duration * duration);
        let q: Vec<f64> = (0..6).map(|j| q0[j] + (q1[j] - q0[j]) * s).collect();
        let v: Vec<f64> = (0..6).map(|j| (q1[j] - q0[j]) * ds).collect();
        let a: Vec<f64> = (0..6).map(|j| (q1[j] - q0[j]) * dds).collect();
        let tau = rnea(&model, &mut data, &q, &v, &a)?.clone();
        let inertial = crba(&model, &mut data, &q)? * DVector::from_column_slice(&a);
        let g = gravity(&model, &mut data, &q)?.clone();
        let coriolis = nonlinear_effects(&model, &mut data, &q, &v)? - &g;
        worst = worst.max((&tau - (&inertial + &coriolis + &g)).max_abs());
        let three = |x: &DVector<f64>| format!("[{:>7.3}, {:>7.3}, {:>7.3}]", x[0], x[1], x[2]);
        println!(
            "  {t:>5.2}   {}  {}  {}  {}",
            three(&tau),
            three(&inertial),
            three(&coriolis),
            three(&g)
        );
    }
    println!("largest |τ − (M·q̈ + V + G)| over the samples: {worst:.1e} N·m");
    if worst > 1e-9 {
        return Err("the parts do not add up to the RNEA torques".into());
    }
    Ok(())
}
