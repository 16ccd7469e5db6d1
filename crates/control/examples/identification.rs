//! Identification of the PUMA 560's inertial parameters from measured torques (lecture 9's
//! model-based control needs them): its 60 body parameters have 36 identifiable combinations
//! (the base parameters, found by QR with column pivoting of the stacked regressor); least
//! squares over 500 random states recovers them — exactly from exact torques, to the noise level
//! from noisy ones.
//!
//! Checks: noise-free identification predicts the model's torques on new states to 1e-9; with
//! 0.05 N·m noise the residual is the noise.
#![allow(clippy::print_stdout)]

use linkwork_control::{BaseParameters, Identification, JointTerms};
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_dynamics::{Data, rnea};
use linkwork_geometry::random::Rng;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let base = BaseParameters::of_model(&model, JointTerms::default(), 200, 1)?;
    println!("{}: {} base parameters of {}", model.name(), base.len(), base.full_len());
    let truth = base.base_values(&base.model_values(&model))?;
    let mut data = Data::new(&model);
    let mut rng = Rng::seed_from_u64(2);
    let state = |rng: &mut Rng| {
        let q = model.random_configuration(rng);
        let v: Vec<f64> = (0..6).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
        let a: Vec<f64> = (0..6).map(|_| rng.uniform_range(-5.0, 5.0)).collect();
        (q, v, a)
    };
    for noise in [0.0, 0.05] {
        let mut id = Identification::new(model.clone(), base.clone());
        for _ in 0..500 {
            let (q, v, a) = state(&mut rng);
            let mut tau = rnea(&model, &mut data, &q, &v, &a)?.as_slice().to_vec();
            for t in &mut tau {
                *t += noise * rng.normal();
            }
            id.add_sample(&q, &v, &a, &tau)?;
        }
        let found = id.solve()?;
        let error = (&found.base - &truth).amax();
        let mut worst = 0.0f64;
        for _ in 0..50 {
            let (q, v, a) = state(&mut rng);
            let predicted = id.predict(&found.base, &q, &v, &a)?;
            let tau = rnea(&model, &mut data, &q, &v, &a)?;
            worst = worst.max((&predicted - tau).amax() / tau.amax().max(1.0));
        }
        println!(
            "noise {noise} N·m: residual {:.2e} N·m, condition {:.1}, β̂ − β up to {error:.2e}, torques on 50 new states within {worst:.2e} (relative)",
            found.residual_rms, found.condition
        );
        if noise == 0.0 {
            assert!(worst < 1e-9, "{worst}");
        } else {
            assert!((found.residual_rms - noise).abs() < 0.1 * noise, "{}", found.residual_rms);
        }
    }
    Ok(())
}
