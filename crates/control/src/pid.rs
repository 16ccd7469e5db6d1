//! The PID law of lecture 9 as practised: derivative on the measurement through a first-order
//! filter (no kick when the set point steps), an output clamp with anti-windup by
//! back-calculation or by conditional integration, bumpless transfer between manual and
//! automatic, angle wrapping for continuous joints, and a feed-forward input.
//!
//! In discrete time with step `dt` (s): `e = r − y` (wrapped into (−π, π] for a continuous
//! joint), `P = K_p e`, `D = −K_d ẏ_f` with `ẏ_f` the measured rate `(y − y_prev)/dt` through
//! the filter `T_f ẏ_f' + ẏ_f = ẏ` (backward Euler), `u = clamp(P + I + D + u_ff)`; then the
//! integral `I` (kept in output units) takes `K_i e dt`, plus `K_t (u − u_unclamped) dt` with
//! back-calculation, or nothing while the clamp is active and the error pushes further into it
//! with conditional integration.

use core::f64::consts::{PI, TAU};

use crate::error::{Error, Result};

/// How the integral is kept from winding up while the output is clamped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AntiWindup {
    /// None: the integral keeps integrating (what the notes warn against).
    None,
    /// Back-calculation: `İ = K_i e + K_t (u − u_unclamped)`; `tracking_gain` `K_t` (1/s) is
    /// typically `1/√(T_i T_d)` or `K_i/K_p`.
    BackCalculation {
        /// `K_t` (1/s).
        tracking_gain: f64,
    },
    /// Conditional integration (clamping): no integration while the output is clamped and the
    /// error drives it further into the clamp.
    Conditional,
}

/// The gains and limits of a [`Pid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    /// Proportional gain (output per unit error, e.g. N·m/rad).
    pub kp: f64,
    /// Integral gain (output per unit error per second).
    pub ki: f64,
    /// Derivative gain (output per unit error rate, e.g. N·m·s/rad).
    pub kd: f64,
    /// Time constant `T_f` (s) of the derivative's first-order filter; 0 for none.
    pub derivative_filter: f64,
    /// The output's lower clamp (−∞ for none).
    pub output_min: f64,
    /// The output's upper clamp (+∞ for none).
    pub output_max: f64,
    /// The anti-windup scheme.
    pub anti_windup: AntiWindup,
    /// Wrap errors and measured rates into (−π, π] (a continuous joint's angle).
    pub wrap: bool,
}

impl PidGains {
    /// `kp`, `ki`, `kd` without filter, clamp or wrapping, anti-windup off.
    pub fn new(kp: f64, ki: f64, kd: f64) -> Self {
        PidGains {
            kp,
            ki,
            kd,
            derivative_filter: 0.0,
            output_min: f64::NEG_INFINITY,
            output_max: f64::INFINITY,
            anti_windup: AntiWindup::None,
            wrap: false,
        }
    }

    /// Clamps the output to `[min, max]`.
    pub fn with_limits(mut self, min: f64, max: f64) -> Self {
        (self.output_min, self.output_max) = (min, max);
        self
    }

    /// Sets the anti-windup scheme.
    pub fn with_anti_windup(mut self, anti_windup: AntiWindup) -> Self {
        self.anti_windup = anti_windup;
        self
    }

    /// Filters the derivative with time constant `t_f` (s).
    pub fn with_derivative_filter(mut self, t_f: f64) -> Self {
        self.derivative_filter = t_f;
        self
    }

    /// Wraps errors into (−π, π] (continuous joints).
    pub fn wrapping(mut self) -> Self {
        self.wrap = true;
        self
    }

    fn check(&self) -> Result<()> {
        let invalid = |what: &str, reason: String| Error::Invalid { what: what.into(), reason };
        for (what, g) in [("kp", self.kp), ("ki", self.ki), ("kd", self.kd)] {
            if !(g.is_finite() && g >= 0.0) {
                return Err(invalid(what, format!("must be ≥ 0 and finite, got {g}")));
            }
        }
        let tf = self.derivative_filter;
        if !(tf.is_finite() && tf >= 0.0) {
            return Err(invalid(
                "derivative_filter",
                format!("must be ≥ 0 s and finite, got {tf}"),
            ));
        }
        if self.output_min.is_nan()
            || self.output_max.is_nan()
            || self.output_min >= self.output_max
        {
            return Err(invalid(
                "output limits",
                format!("need min < max, got [{}, {}]", self.output_min, self.output_max),
            ));
        }
        if let AntiWindup::BackCalculation { tracking_gain: k } = self.anti_windup
            && !(k.is_finite() && k > 0.0)
        {
            return Err(invalid("tracking_gain", format!("must be > 0 and finite (1/s), got {k}")));
        }
        Ok(())
    }
}

/// One PID loop; see the module docs for the law. Allocation-free.
#[derive(Debug, Clone)]
pub struct Pid {
    gains: PidGains,
    integral: f64,
    rate: f64,
    previous: Option<f64>,
    manual: Option<f64>,
    output: f64,
}

/// `x` wrapped into (−π, π].
fn wrap(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(TAU) - PI;
    if y == -PI { PI } else { y }
}

impl Pid {
    /// A loop with `gains`, in automatic mode, integral zero.
    ///
    /// # Errors
    /// [`Error::Invalid`] for negative or non-finite gains, `min ≥ max`, or a non-positive
    /// tracking gain.
    pub fn new(gains: PidGains) -> Result<Self> {
        gains.check()?;
        Ok(Pid { gains, integral: 0.0, rate: 0.0, previous: None, manual: None, output: 0.0 })
    }

    /// The gains.
    pub fn gains(&self) -> &PidGains {
        &self.gains
    }

    /// The integral term (output units).
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// The last output.
    pub fn output(&self) -> f64 {
        self.output
    }

    /// Forgets the integral, the derivative's filter and the previous measurement.
    pub fn reset(&mut self) {
        (self.integral, self.rate, self.previous) = (0.0, 0.0, None);
    }

    /// Manual mode: the output is `output` until [`set_automatic`](Self::set_automatic); the
    /// loop keeps tracking the measurement so that the return is bumpless.
    pub fn set_manual(&mut self, output: f64) {
        self.manual = Some(output);
    }

    /// Back to automatic: the integral is set so that the next output continues from the manual
    /// one (bumpless transfer).
    pub fn set_automatic(&mut self) {
        self.manual = None;
    }

    /// Whether the loop is in manual mode.
    pub fn is_manual(&self) -> bool {
        self.manual.is_some()
    }

    /// One step of `dt` (s) towards `setpoint` from `measurement`, plus `feed_forward`; returns
    /// the clamped output. A non-finite input or a non-positive `dt` returns the last output
    /// unchanged (the caller's checks name the value; the loop never produces a NaN).
    pub fn update(&mut self, setpoint: f64, measurement: f64, feed_forward: f64, dt: f64) -> f64 {
        let inputs = [setpoint, measurement, feed_forward, dt];
        if !(linkwork_geometry::all_finite(&inputs) && dt > 0.0) {
            return self.output;
        }
        let g = &self.gains;
        let mut e = setpoint - measurement;
        if g.wrap {
            e = wrap(e);
        }
        let raw_rate = match self.previous {
            None => 0.0,
            Some(p) => {
                let d = measurement - p;
                (if g.wrap { wrap(d) } else { d }) / dt
            }
        };
        self.previous = Some(measurement);
        self.rate += dt / (g.derivative_filter + dt) * (raw_rate - self.rate);
        let p = g.kp * e;
        let d = -g.kd * self.rate;
        if let Some(u) = self.manual {
            // Track: the integral that would give the manual output now.
            self.integral = u - p - d - feed_forward;
            self.output = u;
            return u;
        }
        let unclamped = p + self.integral + d + feed_forward;
        let u = unclamped.clamp(g.output_min, g.output_max);
        self.integral += match g.anti_windup {
            AntiWindup::None => g.ki * e * dt,
            AntiWindup::BackCalculation { tracking_gain } => {
                (g.ki * e + tracking_gain * (u - unclamped)) * dt
            }
            AntiWindup::Conditional => {
                let deeper =
                    (unclamped > g.output_max && e > 0.0) || (unclamped < g.output_min && e < 0.0);
                if deeper { 0.0 } else { g.ki * e * dt }
            }
        };
        self.output = u;
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit-inertia joint `J ÿ = u` under the loop, for `steps` of `dt`; returns the positions.
    fn run(pid: &mut Pid, setpoint: impl Fn(usize) -> f64, steps: usize, dt: f64) -> Vec<f64> {
        let (mut y, mut v) = (0.0, 0.0);
        (0..steps)
            .map(|k| {
                let u = pid.update(setpoint(k), y, 0.0, dt);
                v += u * dt;
                y += v * dt;
                y
            })
            .collect()
    }

    #[test]
    fn a_critically_damped_step_does_not_overshoot_and_the_derivative_does_not_kick() {
        // K_v = 2√K_p on a unit inertia: ζ = 1.
        let (kp, dt) = (400.0, 1e-3);
        let mut pid = Pid::new(PidGains::new(kp, 0.0, 2.0 * kp.sqrt())).unwrap();
        let y = run(&mut pid, |_| 1.0, 2000, dt);
        let peak = y.iter().cloned().fold(f64::MIN, f64::max);
        assert!(peak < 1.005, "overshoot {}", peak - 1.0);
        assert!((y[1999] - 1.0).abs() < 1e-3);
        // At the set point's step the output is K_p · e alone: no derivative kick.
        let mut pid = Pid::new(PidGains::new(kp, 0.0, 50.0)).unwrap();
        pid.update(0.0, 0.0, 0.0, dt);
        assert_eq!(pid.update(1.0, 0.0, 0.0, dt), kp);
    }

    #[test]
    fn back_calculation_and_conditional_integration_overshoot_less_than_windup() {
        let gains = PidGains::new(100.0, 200.0, 20.0).with_limits(-5.0, 5.0);
        let overshoot = |aw| {
            let mut pid = Pid::new(gains.with_anti_windup(aw)).unwrap();
            let y = run(&mut pid, |_| 1.0, 6000, 1e-3);
            y.iter().cloned().fold(f64::MIN, f64::max) - 1.0
        };
        let windup = overshoot(AntiWindup::None);
        let back = overshoot(AntiWindup::BackCalculation { tracking_gain: 10.0 });
        let conditional = overshoot(AntiWindup::Conditional);
        assert!(windup > 0.2, "{windup}");
        assert!(back < 0.5 * windup && conditional < 0.5 * windup, "{windup} {back} {conditional}");
    }

    #[test]
    fn manual_to_automatic_is_bumpless_and_errors_wrap() {
        let mut pid = Pid::new(PidGains::new(10.0, 5.0, 1.0)).unwrap();
        pid.set_manual(3.0);
        for _ in 0..10 {
            assert_eq!(pid.update(1.0, 0.2, 0.0, 0.01), 3.0);
        }
        pid.set_automatic();
        let u = pid.update(1.0, 0.2, 0.0, 0.01);
        assert!((u - 3.0).abs() < 0.1, "{u}");
        // Across ±π the error is the short way round.
        let mut pid = Pid::new(PidGains::new(1.0, 0.0, 0.0).wrapping()).unwrap();
        let u = pid.update(PI - 0.1, -PI + 0.1, 0.0, 0.01);
        assert!((u + 0.2).abs() < 1e-12, "{u}");
        // Bad inputs change nothing and give no NaN; bad gains are refused.
        assert_eq!(pid.update(f64::NAN, 0.0, 0.0, 0.01), u);
        assert!(Pid::new(PidGains::new(-1.0, 0.0, 0.0)).is_err());
        assert!(Pid::new(PidGains::new(1.0, 0.0, 0.0).with_limits(1.0, -1.0)).is_err());
    }
}
