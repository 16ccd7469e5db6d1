//! The actuator chain between a controller's command and the joint torque, as a drive and its
//! limits behave: command → delay (whole ticks) → drive (the command as a torque, a PD position
//! servo, or a voltage into a [`DcMotor`]) → clamp (the effort limit, and a motor's torque–speed
//! envelope) → friction (viscous and Coulomb, opposing the motion). Allocation-free after
//! construction.

use crate::error::{Error, Result};
use crate::motor::DcMotor;

/// How the drive turns the (delayed) command into a torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// The command is the torque (N·m or N).
    Torque,
    /// The command is a position (rad or m) held by `kp (q_c − q) − kd q̇`.
    PdServo {
        /// Stiffness (N·m/rad).
        kp: f64,
        /// Damping (N·m·s/rad).
        kd: f64,
    },
    /// The command is the motor voltage (V); the torque is the motor's through its gear.
    DcMotor(DcMotor),
}

/// One joint's actuator chain.
#[derive(Debug, Clone)]
pub struct ActuatorChain {
    ring: Vec<f64>,
    head: usize,
    drive: Drive,
    current: f64,
    effort_limit: f64,
    viscous: f64,
    coulomb: f64,
}

impl ActuatorChain {
    /// A chain of `delay` ticks, `drive`, an effort limit `effort_limit` (N·m or N; infinite for
    /// none) and friction `viscous` (N·m·s/rad) and `coulomb` (N·m).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a negative or NaN limit or friction, bad servo gains, or a motor
    /// whose parameters fail [`DcMotor::check`].
    pub fn new(
        delay: usize,
        drive: Drive,
        effort_limit: f64,
        viscous: f64,
        coulomb: f64,
    ) -> Result<Self> {
        let invalid = |what: &str, x: f64| Error::Invalid {
            what: format!("actuator {what}"),
            reason: format!("must be ≥ 0, got {x}"),
        };
        if effort_limit.is_nan() || effort_limit < 0.0 {
            return Err(invalid("effort_limit", effort_limit));
        }
        for (what, x) in [("viscous friction", viscous), ("Coulomb friction", coulomb)] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(invalid(what, x));
            }
        }
        match drive {
            Drive::Torque => {}
            Drive::PdServo { kp, kd } => {
                for (what, x) in [("servo kp", kp), ("servo kd", kd)] {
                    if !(x.is_finite() && x >= 0.0) {
                        return Err(invalid(what, x));
                    }
                }
            }
            Drive::DcMotor(m) => m.check()?,
        }
        Ok(ActuatorChain {
            ring: vec![0.0; delay + 1],
            head: 0,
            drive,
            current: 0.0,
            effort_limit,
            viscous,
            coulomb,
        })
    }

    /// The motor current (A) of a [`Drive::DcMotor`] chain, 0 otherwise.
    pub fn current(&self) -> f64 {
        self.current
    }

    /// Takes this tick's `command` and the joint's position `q` and velocity `qd`, advances the
    /// drive by `dt` (s), and returns the torque on the joint. A non-finite command counts as 0.
    pub fn torque(&mut self, command: f64, q: f64, qd: f64, dt: f64) -> f64 {
        let n = self.ring.len();
        self.ring[self.head] = if command.is_finite() { command } else { 0.0 };
        self.head = (self.head + 1) % n;
        let delayed = self.ring[self.head];
        let (driven, envelope) = match self.drive {
            Drive::Torque => (delayed, f64::INFINITY),
            Drive::PdServo { kp, kd } => (kp * (delayed - q) - kd * qd, f64::INFINITY),
            Drive::DcMotor(m) => {
                let tau = m.step(&mut self.current, delayed, qd, dt);
                (tau, m.max_torque_at(qd, tau).max(0.0))
            }
        };
        let limit = self.effort_limit.min(envelope);
        let clamped = driven.clamp(-limit, limit);
        let friction = self.viscous * qd + self.coulomb * qd.signum() * f64::from(qd != 0.0);
        clamped - friction
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delay_clamp_and_friction_in_order() {
        let mut chain = ActuatorChain::new(2, Drive::Torque, 5.0, 0.5, 1.0).unwrap();
        let out: Vec<f64> =
            [1.0, 2.0, 10.0, 3.0, 3.0].iter().map(|c| chain.torque(*c, 0.0, 0.0, 1e-3)).collect();
        // Two ticks late, then clamped to 5.
        assert_eq!(out, [0.0, 0.0, 1.0, 2.0, 5.0]);
        // Friction opposes the motion: 3 − 0.5·2 − 1 at q̇ = 2.
        let mut chain = ActuatorChain::new(0, Drive::Torque, f64::INFINITY, 0.5, 1.0).unwrap();
        assert_eq!(chain.torque(3.0, 0.0, 2.0, 1e-3), 1.0);
        assert_eq!(chain.torque(3.0, 0.0, -2.0, 1e-3), 5.0);
        assert_eq!(chain.torque(f64::NAN, 0.0, 0.0, 1e-3), 0.0);
        assert!(ActuatorChain::new(0, Drive::Torque, -1.0, 0.0, 0.0).is_err());
        assert!(
            ActuatorChain::new(0, Drive::PdServo { kp: f64::NAN, kd: 0.0 }, 1.0, 0.0, 0.0).is_err()
        );
    }

    #[test]
    fn a_pd_servo_drive_brings_a_unit_inertia_to_its_command() {
        let mut chain =
            ActuatorChain::new(1, Drive::PdServo { kp: 100.0, kd: 20.0 }, f64::INFINITY, 0.0, 0.0)
                .unwrap();
        let (mut q, mut v, dt) = (0.0, 0.0, 1e-3);
        for _ in 0..3000 {
            let tau = chain.torque(0.7, q, v, dt);
            v += tau * dt;
            q += v * dt;
        }
        assert!((q - 0.7).abs() < 1e-4, "{q}");
    }

    #[test]
    fn a_dc_motor_drive_is_limited_by_its_torque_speed_envelope() {
        let motor = DcMotor {
            resistance: 2.0,
            inductance: 4e-3,
            torque_constant: 0.05,
            back_emf_constant: 0.05,
            rotor_inertia: 0.0,
            rotor_damping: 0.0,
            gear_ratio: 100.0,
            max_voltage: 24.0,
            max_current: 10.0,
        };
        let mut chain =
            ActuatorChain::new(0, Drive::DcMotor(motor), f64::INFINITY, 0.0, 0.0).unwrap();
        // Stalled at 24 V the current limit (10 A) binds: 100 · 0.05 · 10 = 50 N·m.
        let mut tau = 0.0;
        for _ in 0..100 {
            tau = chain.torque(24.0, 0.0, 0.0, 1e-3);
        }
        assert!((tau - 50.0).abs() < 1e-9 && (chain.current() - 10.0).abs() < 1e-12, "{tau}");
        // At the no-load speed (4.8 rad/s at the joint) there is no torque left.
        for _ in 0..100 {
            tau = chain.torque(24.0, 0.0, 4.8, 1e-3);
        }
        assert!(tau.abs() < 1e-6, "{tau}");
    }
}
