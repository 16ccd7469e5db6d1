//! The DC motor of lecture 9: `L di/dt + R i = U − k_e θ̇`, `τ = k_t i`, behind a gear η —
//! the locked-rotor current rise, the torque–speed line of the drive, and a step in voltage
//! spinning up a load whose inertia the gear reflects (`I_l + η² I_m`).
//!
//! Checks: 63.2 % of U/R at t = L/R; the no-load speed U/(k_e η); the speed's time constant
//! `(I_l + η² I_m) R / (η² k_t k_e)` for a motor whose inductance is negligible.
#![allow(clippy::print_stdout)]

use linkwork_control::DcMotor;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let motor = DcMotor {
        resistance: 2.0,
        inductance: 4e-3,
        torque_constant: 0.05,
        back_emf_constant: 0.05,
        rotor_inertia: 1e-5,
        rotor_damping: 0.0,
        gear_ratio: 100.0,
        max_voltage: 24.0,
        max_current: f64::INFINITY,
    };
    motor.check()?;
    let (u, tau_e) = (12.0, motor.time_constant());
    // Locked rotor: the current after one electrical time constant.
    let (mut i, steps) = (0.0, 1000);
    for _ in 0..steps {
        motor.step(&mut i, u, 0.0, tau_e / steps as f64);
    }
    let ratio = i / (u / motor.resistance);
    println!(
        "locked rotor at {u} V: i(L/R = {:.1} ms) = {:.3} A = {:.1} % of U/R",
        tau_e * 1e3,
        i,
        100.0 * ratio
    );
    assert!((ratio - 0.632).abs() < 0.01);

    // The drive's torque–speed envelope at the joint.
    println!("torque–speed envelope (24 V): speed (rad/s) → largest joint torque (N·m)");
    for speed in [0.0, 1.0, 2.0, 3.0, 4.0, 4.8] {
        println!("  {speed:4.1} → {:6.2}", motor.max_torque_at(speed, 1.0));
    }
    let no_load = motor.max_voltage / (motor.back_emf_constant * motor.gear_ratio);
    assert!(motor.max_torque_at(no_load, 1.0).abs() < 1e-9);

    // 12 V onto a load of 0.05 kg·m²: the joint speed rises to U/(k_e η) with the mechanical
    // time constant of the reflected inertia.
    let load = 0.05;
    let inertia = motor.reflected_inertia(load);
    let (mut i, mut w, dt) = (0.0, 0.0, 1e-5);
    let eta = motor.gear_ratio;
    let tau_m =
        inertia * motor.resistance / (eta * eta * motor.torque_constant * motor.back_emf_constant);
    let mut at_tau = None;
    let final_speed = u / (motor.back_emf_constant * eta);
    for k in 0..(5.0 * tau_m / dt) as usize {
        let torque = motor.step(&mut i, u, w, dt);
        w += torque / inertia * dt;
        if at_tau.is_none() && (k + 1) as f64 * dt >= tau_m {
            at_tau = Some(w);
        }
    }
    let at_tau = at_tau.unwrap_or(0.0);
    println!(
        "12 V onto {load} kg·m² (reflected {inertia:.3} kg·m²): {:.3} rad/s after τ_m = {:.1} ms ({:.1} % of {final_speed:.2}), {w:.3} rad/s after 5 τ_m",
        at_tau,
        tau_m * 1e3,
        100.0 * at_tau / final_speed
    );
    assert!((at_tau / final_speed - 0.632).abs() < 0.02);
    assert!((w / final_speed - 1.0).abs() < 0.01);
    Ok(())
}
