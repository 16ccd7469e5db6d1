//! The notes' inverted-pendulum cases (lecture 8, "Inverted Pendulum", after Kajita): a point
//! mass `M` on a massless telescopic leg from the ankle at the origin, pushed along the leg by
//! the kick force `f`, in the sagittal plane (x ahead, z up). Which `f` the leg applies decides
//! the motion:
//!
//! - (a) `f = 0`: the mass falls freely;
//! - (b) `f = M g cos θ − M l θ̇²`: the leg keeps its length, the mass falls on a circle;
//! - (c) `f = M g`: it falls and accelerates;
//! - (d) `f = M g / cos θ`: the mass keeps its height and accelerates horizontally,
//!   `ẍ = g x / z` — the linear inverted pendulum ([`Lipm`](crate::Lipm)).
//!
//! And the counter-movement of the upper body ("Counter Movements with Upper Body"): a torque
//! `τ` of the torso about the mass shifts the point the ground reaction acts through from the
//! ZMP `p` to the centroidal moment pivot `p − τ / (M g)` (τ about +y, the axis that pitches the
//! torso forward): for as long as the torso can turn, the pendulum moves as if its foot were
//! beyond the sole's edge. Lengths in m, times in s, angles in rad.

use crate::error::{Error, Result, check_finite, check_positive, check_result};

/// The notes' four laws of the leg's kick force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegForce {
    /// (a) `f = 0`: free fall.
    Zero,
    /// (b) `f = M g cos θ − M l θ̇²`: constant leg length.
    ConstantLength,
    /// (c) `f = M g`.
    Weight,
    /// (d) `f = M g / cos θ`: constant height, the linear inverted pendulum.
    ConstantHeight,
}

/// The mass's position and velocity in the sagittal plane (m, m/s; x ahead of the ankle, z up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarState {
    /// Ahead of the ankle, m.
    pub x: f64,
    /// Height, m.
    pub z: f64,
    /// Horizontal velocity, m/s.
    pub vx: f64,
    /// Vertical velocity, m/s.
    pub vz: f64,
}

/// The motion of the telescopic pendulum from `start` under `force` and gravity `g` (m/s²):
/// its state every `dt` s for `duration` s (classical Runge–Kutta; len ⌊duration/dt⌋ + 1), or
/// until the mass reaches the ground (z ≤ 0) — then the last state is the one that got there.
/// The leg force per unit mass is `f/M` along the leg, `θ` its angle from the vertical.
///
/// # Errors
/// [`Error::NotFinite`] for a value that is not finite; [`Error::Invalid`] for a start not
/// above the ground, a `g`, `dt` or `duration` not above 0, or more than 10⁷ steps;
/// [`Error::Overflow`] if the motion leaves f64.
pub fn telescopic_pendulum(
    start: PlanarState,
    force: LegForce,
    g: f64,
    dt: f64,
    duration: f64,
) -> Result<Vec<PlanarState>> {
    check_finite("start", &[start.x, start.z, start.vx, start.vz])?;
    check_positive("start.z", start.z)?;
    check_positive("g", g)?;
    check_positive("dt", dt)?;
    check_positive("duration", duration)?;
    let steps = (duration / dt).floor();
    if steps > 1e7 {
        return Err(Error::Invalid {
            what: "dt".into(),
            reason: format!("{steps} steps; at most 10⁷ are allowed"),
        });
    }
    let accel = |s: &[f64; 4]| -> [f64; 4] {
        let [x, z, vx, vz] = *s;
        let l2 = x * x + z * z;
        let l = l2.sqrt();
        // f/M along the unit leg (x, z)/l.
        let per_mass = match force {
            LegForce::Zero => 0.0,
            LegForce::ConstantLength => {
                // g cos θ − l θ̇², θ̇ = (z vx − x vz)/l².
                let theta_dot = (z * vx - x * vz) / l2;
                g * z / l - l * theta_dot * theta_dot
            }
            LegForce::Weight => g,
            LegForce::ConstantHeight => g * l / z,
        };
        [vx, vz, per_mass * x / l, per_mass * z / l - g]
    };
    let mut s = [start.x, start.z, start.vx, start.vz];
    let mut out = Vec::with_capacity(steps as usize + 1);
    let state = |s: &[f64; 4]| PlanarState { x: s[0], z: s[1], vx: s[2], vz: s[3] };
    out.push(state(&s));
    for _ in 0..steps as usize {
        let add = |a: &[f64; 4], k: &[f64; 4], h: f64| core::array::from_fn(|i| a[i] + h * k[i]);
        let k1 = accel(&s);
        let k2 = accel(&add(&s, &k1, dt / 2.0));
        let k3 = accel(&add(&s, &k2, dt / 2.0));
        let k4 = accel(&add(&s, &k3, dt));
        s = core::array::from_fn(|i| s[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        check_result("pendulum state", &s)?;
        out.push(state(&s));
        if s[1] <= 0.0 {
            break;
        }
    }
    Ok(out)
}

/// The centroidal moment pivot `p − τ / (M g)` (m): where the ground reaction acts through
/// when the torso applies the torque `tau` (N·m, about +y) to the mass `mass` (kg) standing on
/// the ZMP `p` under gravity `g`. The pendulum's horizontal motion about it is the linear
/// inverted pendulum's about a ZMP there.
///
/// # Errors
/// [`Error::NotFinite`] for a value that is not finite; [`Error::Invalid`] for a mass or
/// gravity not above 0; [`Error::Overflow`] for a pivot beyond f64.
pub fn centroidal_moment_pivot(p: f64, tau: f64, mass: f64, g: f64) -> Result<f64> {
    check_finite("p", &[p])?;
    check_finite("tau", &[tau])?;
    check_positive("mass", mass)?;
    check_positive("g", g)?;
    let cmp = p - tau / (mass * g);
    check_result("centroidal moment pivot", &[cmp])?;
    Ok(cmp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lipm::{Lipm, State};

    const G: f64 = 9.81;

    fn start() -> PlanarState {
        // 0.8 m high, 5 cm ahead of the ankle, at rest.
        PlanarState { x: 0.05, z: 0.8, vx: 0.0, vz: 0.0 }
    }

    #[test]
    fn the_four_cases_fall_as_the_notes_draw_them() {
        let run = |f| telescopic_pendulum(start(), f, G, 1e-4, 0.3).unwrap();
        // (a) Free fall: x stays, z drops g t²/2.
        let a = run(LegForce::Zero);
        let end = a.last().unwrap();
        let t = (a.len() - 1) as f64 * 1e-4;
        assert!((t - 0.3).abs() < 2e-4);
        assert!((end.x - 0.05).abs() < 1e-12 && (end.z - (0.8 - G * t * t / 2.0)).abs() < 1e-9);
        // (b) Constant length: on the circle of the start's radius.
        let r = 0.05f64.hypot(0.8);
        for s in run(LegForce::ConstantLength) {
            assert!((s.x.hypot(s.z) - r).abs() < 1e-9, "{s:?}");
        }
        // (c) f = M g: no vertical acceleration at first, then it falls and accelerates ahead.
        let c = run(LegForce::Weight);
        let end_c = c.last().unwrap();
        assert!(end_c.z < 0.8 && end_c.vx > 0.0 && end_c.z > end.z);
        // (d) Constant height, and exactly the linear inverted pendulum.
        let d = run(LegForce::ConstantHeight);
        let lipm = Lipm::with_gravity(0.8, G).unwrap();
        let exact = lipm.after(State { x: 0.05, v: 0.0 }, 0.0, t).unwrap();
        let end_d = d.last().unwrap();
        assert!(d.iter().all(|s| (s.z - 0.8).abs() < 1e-9));
        assert!((end_d.x - exact.x).abs() < 1e-9 && (end_d.vx - exact.v).abs() < 1e-9);
        // Case (d) gains the most ground speed, (a) none.
        assert!(end_d.vx > end_c.vx && end.vx == 0.0);
    }

    #[test]
    fn a_fall_stops_at_the_ground_and_bad_input_is_named() {
        let fall = telescopic_pendulum(start(), LegForce::Zero, G, 1e-3, 10.0).unwrap();
        assert!(fall.last().unwrap().z <= 0.0 && fall.len() < 1000);
        let err = |r: Result<Vec<PlanarState>>| r.unwrap_err().to_string();
        let low = PlanarState { z: 0.0, ..start() };
        assert!(err(telescopic_pendulum(low, LegForce::Zero, G, 1e-3, 1.0)).contains("start.z"));
        let nan = PlanarState { vx: f64::NAN, ..start() };
        assert!(err(telescopic_pendulum(nan, LegForce::Zero, G, 1e-3, 1.0)).contains("start"));
        assert!(err(telescopic_pendulum(start(), LegForce::Zero, G, 1e-12, 1.0)).contains("dt"));
    }

    #[test]
    fn a_torso_torque_moves_the_pivot_beyond_the_foot() {
        // 30 kg, a 5.886 N·m torque: the pivot 2 cm behind the ZMP.
        let cmp = centroidal_moment_pivot(0.1, 0.02 * 30.0 * 9.81, 30.0, 9.81).unwrap();
        assert!((cmp - 0.08).abs() < 1e-12, "{cmp}");
        assert!(centroidal_moment_pivot(0.1, 1.0, 0.0, 9.81).is_err());
        assert!(centroidal_moment_pivot(0.1, 1e308, 1e-300, 9.81).is_err());
    }
}
