//! The CMAC and the B-spline network of the notes' last part: both learn sin on [0, 2π] online
//! (5 epochs of 256 samples), then a hashed 2-input CMAC learns the gravity torques of the
//! `arm2` benchmark arm from samples, the way Miller's CMAC learned a robot's dynamics.
//!
//! Checks: RMS below 0.02 for sin, 0 outside the trained support, and the learnt gravity
//! within 2 % (RMS) of the model's.
#![allow(clippy::print_stdout)]

use core::f64::consts::{PI, TAU};

use linkwork_control::cmac::{BSplineNetwork, Cmac, CmacMemory};
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_dynamics::{Data, gravity};
use linkwork_geometry::random::Rng;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // sin on [0, 2π], in a box twice as wide.
    let mut cmac = Cmac::new(&[-PI], &[3.0 * PI], 512, 16, 1, CmacMemory::Dense, 0.5)?;
    let mut net = BSplineNetwork::new(&[-PI], &[3.0 * PI], &[64], 4, 1, 0.8)?;
    let n = 256;
    for epoch in 1..=5 {
        for k in 0..n {
            let x = ((k * 97) % n) as f64 / (n - 1) as f64 * TAU;
            cmac.train(&[x], &[x.sin()])?;
            net.train(&[x], &[x.sin()])?;
        }
        let (mut c, mut b) = (0.0, 0.0);
        let (mut y, m) = ([0.0], 1000);
        for k in 0..m {
            let x = (k as f64 + 0.5) / m as f64 * TAU;
            cmac.predict(&[x], &mut y)?;
            c += (y[0] - x.sin()).powi(2);
            net.predict(&[x], &mut y)?;
            b += (y[0] - x.sin()).powi(2);
        }
        let (c, b) = ((c / m as f64).sqrt(), (b / m as f64).sqrt());
        println!("epoch {epoch}: RMS on sin — CMAC {c:.4}, cubic B-spline network {b:.5}");
        if epoch == 5 {
            assert!(c < 0.02 && b < 0.02, "CMAC {c}, B-splines {b}");
        }
    }
    let mut y = [0.0];
    for x in [-2.5, 8.5] {
        cmac.predict(&[x], &mut y)?;
        assert_eq!(y[0], 0.0);
        println!("CMAC at x = {x} (never trained there): {}", y[0]);
    }

    // arm2's gravity torques g(q1, q2) from 40 000 random samples: 128 intervals and ρ = 8 make
    // 2 592 cells, hashed into 32 768 weights (few collisions).
    let model = robots::load("arm2", &UrdfOptions::default())?.model;
    let mut data = Data::new(&model);
    let mut learner =
        Cmac::new(&[-PI, -PI], &[PI, PI], 128, 8, 2, CmacMemory::Hashed(32_768), 0.3)?;
    let mut rng = Rng::seed_from_u64(15);
    for _ in 0..40_000 {
        let q = [rng.uniform_range(-PI, PI), rng.uniform_range(-PI, PI)];
        let g = gravity(&model, &mut data, &q)?;
        learner.train(&q, g.as_slice())?;
    }
    let (mut sum, mut peak, mut count) = (0.0, 0.0f64, 0);
    let mut out = [0.0; 2];
    for i in 0..50 {
        for j in 0..50 {
            let q = [-PI + TAU * (i as f64 + 0.5) / 50.0, -PI + TAU * (j as f64 + 0.5) / 50.0];
            let g = gravity(&model, &mut data, &q)?;
            learner.predict(&q, &mut out)?;
            for k in 0..2 {
                sum += (out[k] - g[k]).powi(2);
                peak = peak.max(g[k].abs());
            }
            count += 2;
        }
    }
    let rms = (sum / count as f64).sqrt();
    println!(
        "arm2 gravity learnt by a hashed CMAC ({} weights): RMS {rms:.3} N·m of a peak {peak:.1} N·m ({:.2} %)",
        learner.weights(),
        100.0 * rms / peak
    );
    assert!(rms / peak < 0.02, "{rms} of {peak}");
    Ok(())
}
