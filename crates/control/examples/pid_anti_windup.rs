//! The PID law in practice (lecture 9): a unit inertia driven to a set point 1 m away through
//! an actuator that saturates at ±5 N. Without anti-windup the integral charges during the
//! saturated rise and the position overshoots; back-calculation and conditional integration
//! keep it in check. Also: the critically damped PD step (K_v = 2√K_p) and the derivative on
//! the measurement, which does not kick when the set point jumps.
//!
//! Checks: both anti-windup schemes overshoot less than half of the wound-up loop; the
//! critically damped step overshoots less than 0.5 %; the first output after the step is K_p e.
#![allow(clippy::print_stdout)]

use linkwork_control::{AntiWindup, Pid, PidGains};

/// The step response of `pid` on a unit inertia: positions at every tick of `dt`.
fn response(pid: &mut Pid, steps: usize, dt: f64) -> Vec<f64> {
    let (mut y, mut v) = (0.0, 0.0);
    (0..steps)
        .map(|_| {
            let u = pid.update(1.0, y, 0.0, dt);
            v += u * dt;
            y += v * dt;
            y
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dt = 1e-3;
    let gains = PidGains::new(100.0, 200.0, 20.0).with_limits(-5.0, 5.0);
    let mut overshoot = Vec::new();
    for (name, aw) in [
        ("no anti-windup", AntiWindup::None),
        ("back-calculation (T_t gain 10)", AntiWindup::BackCalculation { tracking_gain: 10.0 }),
        ("conditional integration", AntiWindup::Conditional),
    ] {
        let mut pid = Pid::new(gains.with_anti_windup(aw))?;
        let y = response(&mut pid, 6000, dt);
        let peak = y.iter().copied().fold(f64::MIN, f64::max);
        let settled =
            y.iter().rposition(|x| (x - 1.0).abs() > 0.02).map_or(0.0, |k| (k + 1) as f64 * dt);
        println!("{name:<32} overshoot {:7.4} m, within 2 % after {settled:.3} s", peak - 1.0);
        overshoot.push(peak - 1.0);
    }
    assert!(
        overshoot[1] < 0.5 * overshoot[0] && overshoot[2] < 0.5 * overshoot[0],
        "{overshoot:?}"
    );

    let kp = 400.0f64;
    let mut pd = Pid::new(PidGains::new(kp, 0.0, 2.0 * kp.sqrt()))?;
    let y = response(&mut pd, 2000, dt);
    let peak = y.iter().copied().fold(f64::MIN, f64::max);
    println!(
        "critically damped PD (K_p = {kp}, K_v = 2√K_p): overshoot {:.2e} m",
        (peak - 1.0).max(0.0)
    );
    assert!(peak < 1.005);
    let mut pd = Pid::new(PidGains::new(kp, 0.0, 50.0))?;
    pd.update(0.0, 0.0, 0.0, dt);
    let first = pd.update(1.0, 0.0, 0.0, dt);
    println!(
        "the set point jumps by 1: the first output is {first} = K_p · e (no derivative kick)"
    );
    assert_eq!(first, kp);
    Ok(())
}
