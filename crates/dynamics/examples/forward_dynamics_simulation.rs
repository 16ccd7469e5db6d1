//! Forward dynamics (lecture 8): the PUMA 560 released at rest with no torque falls under
//! gravity. Integrated with fourth-order Runge–Kutta on `q̈ = ABA(q, q̇, 0)`; without friction the
//! total energy T + U must stay constant, and its drift measures the integration error.
//!
//! `cargo run -p linkwork-dynamics --example forward_dynamics_simulation`
#![allow(clippy::print_stdout)]

// The NaN-aware largest |x| of the workspace's test support (a NaN must fail the check).
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_dynamics::{Data, aba, forward_dynamics, kinetic_energy, potential_energy};
use linkwork_testkit::MaxAbs;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let mut data = Data::new(&model);
    let n = model.nv();
    let tau = vec![0.0; n];
    let mut q = vec![0.0, 0.3, -0.2, 0.0, 0.4, 0.0];
    let mut v = vec![0.0; n];
    let (dt, steps) = (2e-4, 5000);
    let energy = |data: &mut Data, q: &[f64], v: &[f64]| -> Result<f64, linkwork_dynamics::Error> {
        Ok(kinetic_energy(&model, data, q, v)? + potential_energy(&model, data, q)?)
    };
    let e0 = energy(&mut data, &q, &v)?;
    // The derivative of (q, v): (v, ABA(q, v, 0)).
    let deriv = |data: &mut Data, q: &[f64], v: &[f64]| -> (Vec<f64>, Vec<f64>) {
        let ddq = aba(&model, data, q, v, &tau).expect("the pendulum's mass matrix is invertible");
        (v.to_vec(), ddq.as_slice().to_vec())
    };
    let axpy = |x: &[f64], a: f64, y: &[f64]| -> Vec<f64> {
        x.iter().zip(y).map(|(xi, yi)| xi + a * yi).collect()
    };
    println!("PUMA 560 falling from rest, RK4 with dt = {dt} s");
    println!("   t (s)   q1..q3 (rad)                 T + U (J)     drift (J)");
    let mut worst = 0.0f64;
    for step in 0..=steps {
        let e = energy(&mut data, &q, &v)?;
        worst = worst.max([e - e0].max_abs());
        if step % 1000 == 0 {
            println!(
                "  {:>5.2}   [{:>7.4}, {:>7.4}, {:>7.4}]    {e:>11.6}    {:>9.2e}",
                step as f64 * dt,
                q[0],
                q[1],
                q[2],
                e - e0
            );
        }
        if step == steps {
            break;
        }
        let (k1q, k1v) = deriv(&mut data, &q, &v);
        let (k2q, k2v) = deriv(&mut data, &axpy(&q, dt / 2.0, &k1q), &axpy(&v, dt / 2.0, &k1v));
        let (k3q, k3v) = deriv(&mut data, &axpy(&q, dt / 2.0, &k2q), &axpy(&v, dt / 2.0, &k2v));
        let (k4q, k4v) = deriv(&mut data, &axpy(&q, dt, &k3q), &axpy(&v, dt, &k3v));
        for j in 0..n {
            q[j] += dt / 6.0 * (k1q[j] + 2.0 * k2q[j] + 2.0 * k3q[j] + k4q[j]);
            v[j] += dt / 6.0 * (k1v[j] + 2.0 * k2v[j] + 2.0 * k3v[j] + k4v[j]);
        }
    }
    // The same accelerations through CRBA and the sparse factorisation.
    let by_aba = aba(&model, &mut data, &q, &v, &tau)?.clone();
    let by_crba = forward_dynamics(&model, &mut data, &q, &v, &tau)?.clone();
    let diff = (by_aba - by_crba).max_abs();
    println!("largest energy drift over {} s: {worst:.2e} J (of {e0:.3} J)", steps as f64 * dt);
    println!("ABA and CRBA + LᵀDL agree on the final accelerations to {diff:.1e} rad/s²");
    if worst > 1e-6 * e0.abs().max(1.0) || diff > 1e-8 {
        return Err("energy not conserved or the two forward dynamics disagree".into());
    }
    Ok(())
}
