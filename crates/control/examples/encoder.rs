//! Position and velocity sensing of lecture 9: an incremental encoder (500 lines, 4× quadrature,
//! behind a 50:1 gear, a 16-bit counter that overflows) and an absolute encoder of 12 bits on a
//! joint turning at a constant speed; velocity by differencing the decoded angle, with and
//! without a low-pass; a resolver and a tachometer.
//!
//! Checks: the decoded angle within one count through many counter overflows; the velocity
//! estimate unbiased on the constant speed.
#![allow(clippy::print_stdout)]

use linkwork_control::{
    AbsoluteEncoder, IncrementalEncoder, Resolver, Tachometer, VelocityEstimator,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut encoder = IncrementalEncoder::new(500, true, 50.0, 16)?;
    let absolute = AbsoluteEncoder::new(12)?;
    let mut resolver = Resolver::new(1, 14, 0.002, 9)?;
    let mut tacho = Tachometer::new(0.05, 0.02, 12, 0.002, 5)?;
    let (mut raw, mut filtered) = (VelocityEstimator::new(0.0)?, VelocityEstimator::new(0.01)?);
    let (speed, dt, ticks) = (2.0, 1e-3, 5000);
    let (mut worst, mut sum_raw, mut sum_filtered, mut sum_tacho, mut counted) =
        (0.0f64, 0.0, 0.0, 0.0, 0);
    let mut worst_resolver = 0.0f64;
    let mut last_counter = 0;
    let mut overflows = 0;
    for k in 0..ticks {
        let angle = speed * k as f64 * dt;
        let counter = encoder.counter(angle);
        if counter < last_counter {
            overflows += 1;
        }
        last_counter = counter;
        let decoded = encoder.decode(counter);
        worst = worst.max((decoded - angle).abs());
        let (v_raw, v_filtered) = (raw.update(decoded, dt), filtered.update(decoded, dt));
        let r = resolver.read(angle);
        let e = (angle.rem_euclid(std::f64::consts::TAU) - r + std::f64::consts::PI)
            .rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        worst_resolver = worst_resolver.max(e.abs());
        let volts = tacho.voltage(speed, angle);
        let v_tacho = tacho.velocity(volts);
        if k >= 1000 {
            sum_raw += v_raw;
            sum_filtered += v_filtered;
            sum_tacho += v_tacho;
            counted += 1;
        }
    }
    let n = counted as f64;
    println!(
        "incremental encoder: {:.3e} rad per count, {overflows} counter overflows in {} s, decoded within {worst:.3e} rad",
        encoder.resolution(),
        ticks as f64 * dt
    );
    println!(
        "absolute encoder of 12 bits at 1 rad: {:.6} rad (step {:.3e} rad)",
        absolute.read(1.0),
        std::f64::consts::TAU / 4096.0
    );
    println!(
        "velocity at {speed} rad/s (mean of 4 s): differenced {:.6}, low-passed {:.6}, tachometer {:.6}",
        sum_raw / n,
        sum_filtered / n,
        sum_tacho / n
    );
    println!("resolver (14 bits, 0.2 % winding noise): within {worst_resolver:.3e} rad");
    assert!(overflows > 0, "the counter never wrapped");
    assert!(worst <= encoder.resolution() + 1e-12, "{worst}");
    assert!((sum_raw / n - speed).abs() < 1e-3 && (sum_filtered / n - speed).abs() < 1e-3);
    assert!((sum_tacho / n - speed).abs() < 0.01);
    assert!(worst_resolver < 0.01);
    Ok(())
}
