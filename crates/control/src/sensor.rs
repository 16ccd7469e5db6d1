//! Position sensors of lecture 9 and what a controller makes of them: an incremental encoder
//! (lines, 4× quadrature decoding, a gear between joint and encoder, a counter of finite width
//! that wraps, unwrapped by the decoder), an absolute encoder of `bits` bits, a resolver with
//! its converter, a tachometer generator, and the velocity estimate by differencing with an
//! optional first-order low-pass.

use core::f64::consts::TAU;

use linkwork_geometry::random::Rng;

use crate::error::{Error, Result};

/// An incremental encoder and its decoder: `counts_per_turn = lines · 4` (quadrature) or
/// `lines`, on the motor side of a gear `η`, read through a `counter_bits`-bit counter.
#[derive(Debug, Clone)]
pub struct IncrementalEncoder {
    counts_per_joint_radian: f64,
    modulus: i64,
    last_counter: Option<i64>,
    total: i64,
}

impl IncrementalEncoder {
    /// `lines` per motor turn, decoded 4× when `quadrature`, behind a gear `gear_ratio` (motor
    /// turns per joint turn), with a counter of `counter_bits` bits (2 … 62).
    ///
    /// # Errors
    /// [`Error::Invalid`] for zero lines, a gear that is not positive and finite, or a counter
    /// width outside 2 … 62.
    pub fn new(lines: u32, quadrature: bool, gear_ratio: f64, counter_bits: u32) -> Result<Self> {
        let invalid = |what: &str, reason: String| Error::Invalid { what: what.into(), reason };
        if lines == 0 {
            return Err(invalid("encoder lines", "must be at least 1".into()));
        }
        if !(gear_ratio.is_finite() && gear_ratio > 0.0) {
            return Err(invalid(
                "encoder gear_ratio",
                format!("must be positive, got {gear_ratio}"),
            ));
        }
        if !(2..=62).contains(&counter_bits) {
            return Err(invalid(
                "encoder counter_bits",
                format!("must be 2 … 62, got {counter_bits}"),
            ));
        }
        let per_turn = f64::from(lines) * if quadrature { 4.0 } else { 1.0 };
        Ok(IncrementalEncoder {
            counts_per_joint_radian: per_turn * gear_ratio / TAU,
            modulus: 1 << counter_bits,
            last_counter: None,
            total: 0,
        })
    }

    /// The joint angle of one count (rad).
    pub fn resolution(&self) -> f64 {
        1.0 / self.counts_per_joint_radian
    }

    /// What the hardware counter shows at joint angle `angle` (rad, from the power-up
    /// position): the whole counts, modulo the counter's width.
    pub fn counter(&self, angle: f64) -> i64 {
        let counts = (angle * self.counts_per_joint_radian).floor();
        let counts = if counts.is_finite() { counts.clamp(-9e18, 9e18) as i64 } else { 0 };
        counts.rem_euclid(self.modulus)
    }

    /// Decodes a counter reading into the joint angle (rad), unwrapping the counter's overflow
    /// (readings must come often enough that the counter moves less than half its range between
    /// them).
    pub fn decode(&mut self, counter: i64) -> f64 {
        let counter = counter.rem_euclid(self.modulus);
        if let Some(last) = self.last_counter {
            let mut delta = (counter - last).rem_euclid(self.modulus);
            if delta >= self.modulus / 2 {
                delta -= self.modulus;
            }
            self.total += delta;
        } else {
            self.total = counter;
        }
        self.last_counter = Some(counter);
        self.total as f64 / self.counts_per_joint_radian
    }
}

/// An absolute encoder: the angle modulo one turn in `2^bits` steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AbsoluteEncoder {
    steps: f64,
}

impl AbsoluteEncoder {
    /// An encoder of `bits` bits (1 … 52).
    ///
    /// # Errors
    /// [`Error::Invalid`] outside 1 … 52.
    pub fn new(bits: u32) -> Result<Self> {
        if !(1..=52).contains(&bits) {
            return Err(Error::Invalid {
                what: "absolute encoder bits".into(),
                reason: format!("must be 1 … 52, got {bits}"),
            });
        }
        Ok(AbsoluteEncoder { steps: (1u64 << bits) as f64 })
    }

    /// The reading (rad, in `[0, 2π)`) at `angle` (rad).
    pub fn read(&self, angle: f64) -> f64 {
        let turn = angle.rem_euclid(TAU) / TAU;
        ((turn * self.steps).floor() / self.steps * TAU).rem_euclid(TAU)
    }
}

/// Velocity from successive positions, `(x_k − x_{k−1})/dt`, through the low-pass
/// `v ← v + α (raw − v)` with `α = dt/(T + dt)` (`T` = 0: no filter).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityEstimator {
    time_constant: f64,
    last: Option<f64>,
    velocity: f64,
}

impl VelocityEstimator {
    /// An estimator with low-pass time constant `time_constant` (s, 0 for none).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a negative or non-finite time constant.
    pub fn new(time_constant: f64) -> Result<Self> {
        if !(time_constant.is_finite() && time_constant >= 0.0) {
            return Err(Error::Invalid {
                what: "velocity filter time constant".into(),
                reason: format!("must be ≥ 0 s and finite, got {time_constant}"),
            });
        }
        Ok(VelocityEstimator { time_constant, last: None, velocity: 0.0 })
    }

    /// Takes position `x` after `dt` (s) and returns the estimate (0 at the first sample; a
    /// non-finite input or `dt ≤ 0` leaves it unchanged).
    pub fn update(&mut self, x: f64, dt: f64) -> f64 {
        if !(x.is_finite() && dt.is_finite() && dt > 0.0) {
            return self.velocity;
        }
        if let Some(last) = self.last {
            let raw = (x - last) / dt;
            self.velocity += dt / (self.time_constant + dt) * (raw - self.velocity);
        }
        self.last = Some(x);
        self.velocity
    }
}

/// A joint sensor as the controller sees it: truth → delay (whole ticks) → quantisation (a
/// resolution step) → seeded Gaussian noise → velocity estimate. The same seed gives the same
/// readings on every run and platform (`linkwork_geometry::random::Rng`). Allocation-free after
/// construction.
#[derive(Debug, Clone)]
pub struct SensorChain {
    ring: Vec<f64>,
    head: usize,
    filled: bool,
    resolution: f64,
    noise: f64,
    rng: Rng,
    velocity: VelocityEstimator,
}

impl SensorChain {
    /// `delay` ticks of delay, quantisation to multiples of `resolution` (rad or m; 0 for
    /// none), noise of standard deviation `noise` (0 for none) from `seed`, and a velocity
    /// estimate filtered with time constant `velocity_filter` (s).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a negative or non-finite resolution, noise or time constant.
    pub fn new(
        delay: usize,
        resolution: f64,
        noise: f64,
        seed: u64,
        velocity_filter: f64,
    ) -> Result<Self> {
        for (what, x) in [("resolution", resolution), ("noise", noise)] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(Error::Invalid {
                    what: format!("sensor {what}"),
                    reason: format!("must be ≥ 0 and finite, got {x}"),
                });
            }
        }
        Ok(SensorChain {
            ring: vec![0.0; delay + 1],
            head: 0,
            filled: false,
            resolution,
            noise,
            rng: Rng::seed_from_u64(seed),
            velocity: VelocityEstimator::new(velocity_filter)?,
        })
    }

    /// Takes the true value `truth` of this tick (`dt` s after the last) and returns the
    /// measured position and the velocity estimate. Before `delay` ticks have passed the delayed
    /// value is the first one. A non-finite `truth` is held as the last value.
    pub fn measure(&mut self, truth: f64, dt: f64) -> (f64, f64) {
        let n = self.ring.len();
        let last = self.ring[(self.head + n - 1) % n];
        let truth = if truth.is_finite() {
            truth
        } else if self.filled {
            last
        } else {
            0.0
        };
        if !self.filled {
            self.ring.fill(truth);
            self.filled = true;
        }
        self.ring[self.head] = truth;
        self.head = (self.head + 1) % n;
        // The oldest entry is the one `delay` ticks ago.
        let delayed = self.ring[self.head % n];
        let quantised = if self.resolution > 0.0 {
            (delayed / self.resolution).floor() * self.resolution
        } else {
            delayed
        };
        let measured =
            quantised + if self.noise > 0.0 { self.noise * self.rng.normal() } else { 0.0 };
        (measured, self.velocity.update(measured, dt))
    }
}

/// A resolver and its resolver-to-digital converter: the rotor carries `pole_pairs` electrical
/// cycles per turn; the two windings give `cos` and `sin` of the electrical angle `p θ`, each
/// with seeded Gaussian noise of standard deviation `noise` (relative to the amplitude), and the
/// converter reports `atan2` of them quantised to `bits` bits per electrical cycle. A
/// multi-speed resolver (`p > 1`) is `p` times finer but knows the angle only within one
/// electrical cycle (`2π / p` of the turn).
#[derive(Debug, Clone)]
pub struct Resolver {
    pole_pairs: f64,
    steps: f64,
    noise: f64,
    rng: Rng,
}

impl Resolver {
    /// A resolver of `pole_pairs` (≥ 1) electrical cycles per turn, converted to `bits`
    /// (1 … 32) per cycle, with winding noise `noise` (≥ 0, relative) from `seed`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for values out of those ranges.
    pub fn new(pole_pairs: u32, bits: u32, noise: f64, seed: u64) -> Result<Self> {
        let invalid =
            |what: &str, reason: String| Err(Error::Invalid { what: what.into(), reason });
        if pole_pairs == 0 {
            return invalid("resolver pole_pairs", "must be at least 1".into());
        }
        if !(1..=32).contains(&bits) {
            return invalid("resolver bits", format!("must be 1 … 32, got {bits}"));
        }
        if !(noise.is_finite() && noise >= 0.0) {
            return invalid("resolver noise", format!("must be ≥ 0 and finite, got {noise}"));
        }
        Ok(Resolver {
            pole_pairs: f64::from(pole_pairs),
            steps: 2f64.powi(bits as i32),
            noise,
            rng: Rng::seed_from_u64(seed),
        })
    }

    /// The mechanical angle of one converter step (rad).
    pub fn resolution(&self) -> f64 {
        TAU / (self.steps * self.pole_pairs)
    }

    /// The reading (rad, within one electrical cycle: `[0, 2π / p)`) at joint angle `angle`.
    pub fn read(&mut self, angle: f64) -> f64 {
        let electrical =
            if angle.is_finite() { (angle * self.pole_pairs).rem_euclid(TAU) } else { 0.0 };
        let (s, c) = electrical.sin_cos();
        let (s, c) = (s + self.noise * self.rng.normal(), c + self.noise * self.rng.normal());
        let decoded = s.atan2(c).rem_euclid(TAU);
        let step = TAU / self.steps;
        ((decoded / step).floor() * step).rem_euclid(TAU) / self.pole_pairs
    }
}

/// A DC tachometer generator: a voltage `k ω` (V) with a ripple of relative amplitude
/// `ripple` at `ripple_cycles` per turn (the commutator's), seeded Gaussian noise of standard
/// deviation `noise` (V), read back as a velocity by dividing by `k`.
#[derive(Debug, Clone)]
pub struct Tachometer {
    gain: f64,
    ripple: f64,
    ripple_cycles: f64,
    noise: f64,
    rng: Rng,
}

impl Tachometer {
    /// A tachometer of `gain` V per rad/s (> 0), `ripple` (≥ 0, relative) at `ripple_cycles`
    /// per turn, noise `noise` V (≥ 0) from `seed`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for values out of those ranges.
    pub fn new(gain: f64, ripple: f64, ripple_cycles: u32, noise: f64, seed: u64) -> Result<Self> {
        let invalid =
            |what: &str, reason: String| Err(Error::Invalid { what: what.into(), reason });
        if !(gain.is_finite() && gain > 0.0) {
            return invalid(
                "tachometer gain",
                format!("must be > 0 and finite (V·s/rad), got {gain}"),
            );
        }
        for (what, x) in [("tachometer ripple", ripple), ("tachometer noise", noise)] {
            if !(x.is_finite() && x >= 0.0) {
                return invalid(what, format!("must be ≥ 0 and finite, got {x}"));
            }
        }
        Ok(Tachometer {
            gain,
            ripple,
            ripple_cycles: f64::from(ripple_cycles),
            noise,
            rng: Rng::seed_from_u64(seed),
        })
    }

    /// The output voltage (V) at joint velocity `velocity` (rad/s) and angle `angle` (rad).
    pub fn voltage(&mut self, velocity: f64, angle: f64) -> f64 {
        let ripple = 1.0 + self.ripple * (self.ripple_cycles * angle).sin();
        let v = self.gain * velocity * ripple + self.noise * self.rng.normal();
        if v.is_finite() { v } else { 0.0 }
    }

    /// The velocity (rad/s) a controller reads from `voltage` (V).
    pub fn velocity(&self, voltage: f64) -> f64 {
        voltage / self.gain
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 15: position error at most one count through counter overflows, and the
    /// differenced velocity unbiased at constant speed.
    #[test]
    fn an_encoder_is_within_one_count_across_overflows_and_its_velocity_is_unbiased() {
        // 500 lines, 4×, gear 50, a 12-bit counter that wraps every 4096 counts (0.13 rad).
        let mut enc = IncrementalEncoder::new(500, true, 50.0, 12).unwrap();
        let resolution = enc.resolution();
        assert!((resolution - TAU / (2000.0 * 50.0)).abs() < 1e-18);
        let mut velocity = VelocityEstimator::new(0.0).unwrap();
        let (speed, dt, n) = (1.7, 1e-3, 5000);
        let (mut worst, mut sum) = (0.0f64, 0.0);
        for k in 0..n {
            let angle = 0.123 + speed * k as f64 * dt;
            let measured = enc.decode(enc.counter(angle));
            worst = worst.max((measured - (angle - 0.0)).abs());
            let v = velocity.update(measured, dt);
            if k > 0 {
                sum += v;
            }
        }
        assert!(worst <= resolution, "{worst} vs {resolution}");
        let mean = sum / (n - 1) as f64;
        // The differences telescope: the mean is off by at most one count over the window.
        assert!((mean - speed).abs() <= resolution / ((n - 1) as f64 * dt), "{mean}");
        // Backwards through zero too.
        let mut enc = IncrementalEncoder::new(100, false, 1.0, 8).unwrap();
        for k in 0..2000 {
            let angle = -0.01 * k as f64;
            let measured = enc.decode(enc.counter(angle));
            assert!((measured - angle).abs() <= enc.resolution(), "{k}");
        }
        assert!(IncrementalEncoder::new(0, true, 1.0, 16).is_err());
        assert!(IncrementalEncoder::new(10, true, 1.0, 63).is_err());
    }

    #[test]
    fn an_absolute_encoder_quantises_one_turn() {
        let enc = AbsoluteEncoder::new(12).unwrap();
        let step = TAU / 4096.0;
        for k in 0..1000 {
            let angle = -7.0 + 0.0137 * k as f64;
            let r = enc.read(angle);
            let err = (angle.rem_euclid(TAU) - r).rem_euclid(TAU);
            assert!((0.0..step + 1e-12).contains(&err) || (TAU - err) < 1e-9, "{angle}: {err}");
        }
        assert!(AbsoluteEncoder::new(0).is_err());
    }

    #[test]
    fn a_sensor_chain_delays_quantises_and_adds_reproducible_noise() {
        // Delay only: the reading is the truth three ticks before (the first value until then).
        let mut chain = SensorChain::new(3, 0.0, 0.0, 1, 0.0).unwrap();
        let readings: Vec<f64> = (0..8).map(|k| chain.measure(k as f64, 1.0).0).collect();
        assert_eq!(readings, [0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0]);
        // Quantisation: within one step, below the truth.
        let mut chain = SensorChain::new(0, 0.01, 0.0, 1, 0.0).unwrap();
        for k in 0..1000 {
            let x = -3.0 + 0.00731 * k as f64;
            let (m, _) = chain.measure(x, 1e-3);
            assert!((0.0..0.01 + 1e-12).contains(&(x - m)), "{x} {m}");
        }
        // Noise: the standard deviation asked for, the same stream for the same seed.
        let noisy = |seed| {
            let mut chain = SensorChain::new(0, 0.0, 0.02, seed, 0.0).unwrap();
            (0..20_000).map(|_| chain.measure(1.0, 1e-3).0 - 1.0).collect::<Vec<f64>>()
        };
        let (a, b, c) = (noisy(7), noisy(7), noisy(8));
        assert_eq!(a, b);
        assert_ne!(a, c);
        let std = (a.iter().map(|x| x * x).sum::<f64>() / a.len() as f64).sqrt();
        assert!((std - 0.02).abs() < 0.001, "{std}");
        assert!(SensorChain::new(0, -1.0, 0.0, 1, 0.0).is_err());
        assert!(SensorChain::new(0, 0.0, f64::NAN, 1, 0.0).is_err());
    }

    #[test]
    fn the_low_pass_smooths_and_bad_samples_change_nothing() {
        let mut v = VelocityEstimator::new(0.01).unwrap();
        v.update(0.0, 1e-3);
        let first = v.update(1e-3, 1e-3); // raw 1 rad/s, α = 1/11
        assert!((first - 1.0 / 11.0).abs() < 1e-12);
        assert_eq!(v.update(f64::NAN, 1e-3), first);
        assert!(VelocityEstimator::new(-1.0).is_err());
    }

    #[test]
    fn a_resolver_is_within_one_step_and_a_multi_speed_one_within_its_cycle() {
        let mut r = Resolver::new(1, 12, 0.0, 1).unwrap();
        let step = r.resolution();
        assert!((step - TAU / 4096.0).abs() < 1e-15);
        let mut worst = 0.0f64;
        for k in 0..10_000 {
            let angle = k as f64 * 0.000_731;
            let read = r.read(angle);
            let wrapped = angle.rem_euclid(TAU);
            let e = (wrapped - read + TAU / 2.0).rem_euclid(TAU) - TAU / 2.0;
            worst = worst.max(e.abs());
        }
        assert!(worst <= step + 1e-12 && worst > 0.5 * step, "{worst} vs step {step}");
        // Four pole pairs: four times finer, and the reading repeats every quarter turn.
        let mut r4 = Resolver::new(4, 12, 0.0, 1).unwrap();
        assert!((r4.resolution() - step / 4.0).abs() < 1e-15);
        let a = r4.read(0.3);
        let b = r4.read(0.3 + TAU / 4.0);
        assert!((a - b).abs() <= r4.resolution() + 1e-12, "{a} {b}");
        assert!(a < TAU / 4.0);
        // Winding noise of 1 % gives angle noise of about 1 % rad.
        let mut noisy = Resolver::new(1, 16, 0.01, 7).unwrap();
        let n = 20_000;
        let errors: Vec<f64> = (0..n).map(|_| noisy.read(1.0) - 1.0).collect();
        let mean = errors.iter().sum::<f64>() / n as f64;
        let sd = (errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
        assert!(mean.abs() < 1e-3 && (sd - 0.01).abs() < 0.001, "mean {mean}, sd {sd}");
        assert!(Resolver::new(0, 12, 0.0, 1).is_err() && Resolver::new(1, 33, 0.0, 1).is_err());
    }

    #[test]
    fn a_tachometer_reads_the_speed_through_its_ripple_and_noise() {
        let mut t = Tachometer::new(0.05, 0.02, 12, 0.001, 3).unwrap();
        // One turn at 10 rad/s: the ripple averages out.
        let n = 12_000;
        let mut sum = 0.0;
        for k in 0..n {
            let angle = TAU * k as f64 / n as f64;
            let volts = t.voltage(10.0, angle);
            sum += t.velocity(volts);
        }
        let mean = sum / n as f64;
        assert!((mean - 10.0).abs() < 0.01, "{mean}");
        // The ripple's peak: 2 % of the speed.
        let mut quiet = Tachometer::new(0.05, 0.02, 12, 0.0, 3).unwrap();
        let peak = (0..n)
            .map(|k| {
                let volts = quiet.voltage(10.0, TAU * k as f64 / n as f64);
                quiet.velocity(volts)
            })
            .fold(0.0, f64::max);
        assert!((peak - 10.2).abs() < 1e-3, "{peak}");
        assert!(Tachometer::new(0.0, 0.0, 1, 0.0, 1).is_err());
    }
}
