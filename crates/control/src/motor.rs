//! The DC motor and gear of lecture 9: the armature circuit `L di/dt + R i = U − k_e θ̇_m`, the
//! torque `τ_m = k_t i`, and a gear of ratio `η` (`θ_m = η θ`): at the joint the torque is
//! `η k_t i`, the inertia `I_l + η² I_m` and the viscous friction `b_l + η² b_m`; the drive's
//! voltage and current limits give the torque–speed envelope.

use crate::error::{Error, Result};

/// A DC motor with its gear and drive limits (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcMotor {
    /// Armature resistance `R` (Ω).
    pub resistance: f64,
    /// Armature inductance `L` (H).
    pub inductance: f64,
    /// Torque constant `k_t` (N·m/A).
    pub torque_constant: f64,
    /// Back-EMF constant `k_e` (V·s/rad); equal to `k_t` in SI for an ideal motor.
    pub back_emf_constant: f64,
    /// Rotor inertia `I_m` (kg·m²).
    pub rotor_inertia: f64,
    /// Rotor viscous friction `b_m` (N·m·s/rad).
    pub rotor_damping: f64,
    /// Gear ratio `η` (motor turns per joint turn, ≥ 1 for a reduction).
    pub gear_ratio: f64,
    /// The drive's largest voltage magnitude (V).
    pub max_voltage: f64,
    /// The drive's largest current magnitude (A).
    pub max_current: f64,
}

impl DcMotor {
    /// Checks the parameters: `R`, `L`, `k_t`, `k_e`, `η` and the limits positive and finite (the
    /// limits may be infinite), `I_m` and `b_m` non-negative.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the parameter.
    pub fn check(&self) -> Result<()> {
        let positive = [
            ("resistance", self.resistance),
            ("inductance", self.inductance),
            ("torque_constant", self.torque_constant),
            ("back_emf_constant", self.back_emf_constant),
            ("gear_ratio", self.gear_ratio),
        ];
        for (what, x) in positive {
            if !(x.is_finite() && x > 0.0) {
                return Err(Error::Invalid {
                    what: format!("motor {what}"),
                    reason: format!("must be positive and finite, got {x}"),
                });
            }
        }
        for (what, x) in
            [("rotor_inertia", self.rotor_inertia), ("rotor_damping", self.rotor_damping)]
        {
            if !(x.is_finite() && x >= 0.0) {
                return Err(Error::Invalid {
                    what: format!("motor {what}"),
                    reason: format!("must be ≥ 0 and finite, got {x}"),
                });
            }
        }
        for (what, x) in [("max_voltage", self.max_voltage), ("max_current", self.max_current)] {
            if x.is_nan() || x <= 0.0 {
                return Err(Error::Invalid {
                    what: format!("motor {what}"),
                    reason: format!("must be positive (infinite for none), got {x}"),
                });
            }
        }
        Ok(())
    }

    /// The electrical time constant `L/R` (s).
    pub fn time_constant(&self) -> f64 {
        self.inductance / self.resistance
    }

    /// The inertia at the joint, `I_l + η² I_m` (kg·m²), for a load inertia `load`.
    pub fn reflected_inertia(&self, load: f64) -> f64 {
        load + self.gear_ratio * self.gear_ratio * self.rotor_inertia
    }

    /// The viscous friction at the joint, `b_l + η² b_m` (N·m·s/rad), for a load's `load`.
    pub fn reflected_damping(&self, load: f64) -> f64 {
        load + self.gear_ratio * self.gear_ratio * self.rotor_damping
    }

    /// The largest joint torque (N·m) the drive can give at joint speed `speed` (rad/s) in the
    /// direction of `sign` (±1): the current limit, or the voltage left after the back-EMF,
    /// `η k_t min(I_max, (U_max ∓ k_e η θ̇)/R)`, never below zero.
    pub fn max_torque_at(&self, speed: f64, sign: f64) -> f64 {
        let emf = self.back_emf_constant * self.gear_ratio * speed * sign.signum();
        let by_voltage = (self.max_voltage - emf) / self.resistance;
        self.gear_ratio * self.torque_constant * by_voltage.min(self.max_current).max(0.0)
    }

    /// Advances the armature current `current` (A) by `dt` (s) under `voltage` (V, clamped to
    /// the drive's limit) at joint speed `speed` (rad/s), exactly for `U` and `θ̇` constant over
    /// the step (`i(dt) = i_∞ + (i − i_∞) e^{−dt R/L}` with `i_∞ = (U − k_e η θ̇)/R`), then clamps
    /// it to the current limit; returns the joint torque `η k_t i` (N·m).
    pub fn step(&self, current: &mut f64, voltage: f64, speed: f64, dt: f64) -> f64 {
        let u = voltage.clamp(-self.max_voltage, self.max_voltage);
        let steady = (u - self.back_emf_constant * self.gear_ratio * speed) / self.resistance;
        let decay = (-dt / self.time_constant()).exp();
        *current =
            (steady + (*current - steady) * decay).clamp(-self.max_current, self.max_current);
        self.gear_ratio * self.torque_constant * *current
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motor() -> DcMotor {
        DcMotor {
            resistance: 2.0,
            inductance: 4e-3,
            torque_constant: 0.05,
            back_emf_constant: 0.05,
            rotor_inertia: 1e-5,
            rotor_damping: 1e-6,
            gear_ratio: 100.0,
            max_voltage: 24.0,
            max_current: f64::INFINITY,
        }
    }

    /// Issue 15: with the rotor locked, the current reaches 63.2 % of U/R at t = L/R.
    #[test]
    fn a_locked_rotor_reaches_63_percent_of_u_over_r_in_one_time_constant() {
        let m = motor();
        m.check().unwrap();
        let (mut i, steps) = (0.0, 1000);
        let dt = m.time_constant() / steps as f64;
        for _ in 0..steps {
            m.step(&mut i, 12.0, 0.0, dt);
        }
        let ratio = i / (12.0 / m.resistance);
        assert!((ratio - 0.632).abs() < 0.01, "{ratio}");
        assert!((ratio - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
    }

    #[test]
    fn gear_reflection_and_the_torque_speed_envelope() {
        let m = motor();
        assert!((m.reflected_inertia(0.5) - (0.5 + 1e4 * 1e-5)).abs() < 1e-15);
        assert!((m.reflected_damping(0.0) - 1e-2).abs() < 1e-15);
        // Stall torque η k_t U/R = 100 · 0.05 · 12 A = 60 N·m; zero at the no-load speed
        // U/(k_e η) = 4.8 rad/s.
        assert!((m.max_torque_at(0.0, 1.0) - 60.0).abs() < 1e-9);
        assert!(m.max_torque_at(4.8, 1.0).abs() < 1e-9);
        assert_eq!(m.max_torque_at(10.0, 1.0), 0.0);
        // Braking against the motion has more voltage than driving with it.
        assert!(m.max_torque_at(2.0, -1.0) > m.max_torque_at(2.0, 1.0));
        let limited = DcMotor { max_current: 5.0, ..m };
        assert!((limited.max_torque_at(0.0, 1.0) - 25.0).abs() < 1e-9);
        let mut i = 0.0;
        limited.step(&mut i, 24.0, 0.0, 1.0);
        assert_eq!(i, 5.0);
        assert!(DcMotor { resistance: 0.0, ..m }.check().is_err());
        assert!(DcMotor { max_current: f64::NAN, ..m }.check().is_err());
    }
}
