//! The dynamics part of `linkwork demo` (lecture 8): the torques a PUMA 560 needs along a
//! motion, split into the inertial, Coriolis/centrifugal and gravity parts of
//! `τ = M(Θ)·Θ̈ + V(Θ, Θ̇) + G(Θ)`, and the same motion back from the torques by forward dynamics.

use std::io::Write;

use anyhow::{Result, ensure};
use linkwork::description::robots;
use linkwork::description::urdf::UrdfOptions;
use linkwork::dynamics::{Data, aba, crba, gravity, nonlinear_effects, rnea};
use linkwork::geometry::nalgebra::DVector;

use super::report::{Pictures, section};

pub(super) fn torques(out: &mut dyn Write, _: &mut Pictures) -> Result<()> {
    section(out, "9. Dynamics of the PUMA 560 along a motion (lecture 8): τ = M·Θ̈ + V + G")?;
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let mut data = Data::new(&model);
    // Each joint swings as θ_j(t) = c_j + A_j sin(ω t).
    let (centre, amplitude, omega) =
        ([0.0, -0.6, 0.3, 0.0, 0.4, 0.0], [0.8, 0.5, 0.6, 1.0, 0.7, 1.2], 2.0);
    writeln!(out, "Each joint swings as θ = c + A·sin(2t); torques of joints 1–3 in N·m:")?;
    writeln!(
        out,
        "   t (s)   τ = RNEA                    inertial M·Θ̈               Coriolis V                 gravity G"
    )?;
    let (mut worst_sum, mut worst_back) = (0.0f64, 0.0f64);
    for k in 0..=6 {
        let t = 0.25 * k as f64;
        let (s, c) = (omega * t).sin_cos();
        let q: Vec<f64> = (0..6).map(|j| centre[j] + amplitude[j] * s).collect();
        let v: Vec<f64> = (0..6).map(|j| amplitude[j] * omega * c).collect();
        let a: Vec<f64> = (0..6).map(|j| -amplitude[j] * omega * omega * s).collect();
        let tau = rnea(&model, &mut data, &q, &v, &a)?.clone();
        let inertial = crba(&model, &mut data, &q)? * DVector::from_column_slice(&a);
        let g = gravity(&model, &mut data, &q)?.clone();
        let coriolis = nonlinear_effects(&model, &mut data, &q, &v)? - &g;
        worst_sum = worst_sum.max((&tau - (&inertial + &coriolis + &g)).abs().max());
        let back = aba(&model, &mut data, &q, &v, tau.as_slice())?;
        worst_back = worst_back.max((back - DVector::from_column_slice(&a)).abs().max());
        let three = |x: &DVector<f64>| format!("[{:>7.3}, {:>7.3}, {:>7.3}]", x[0], x[1], x[2]);
        writeln!(
            out,
            "  {t:>5.2}   {}   {}   {}   {}",
            three(&tau),
            three(&inertial),
            three(&coriolis),
            three(&g)
        )?;
    }
    ensure!(worst_sum < 1e-9, "the parts do not add up to the RNEA torques");
    ensure!(worst_back < 1e-8, "forward dynamics did not give the motion back");
    writeln!(
        out,
        "  the parts add up to τ within {worst_sum:.0e} N·m; ABA(Θ, Θ̇, τ) gives Θ̈ back within {worst_back:.0e} rad/s²"
    )?;
    writeln!(
        out,
        "  gravity dominates the shoulder (joint 2); joint 1 turns about the vertical and needs none\n"
    )?;
    Ok(())
}
