//! What `linkwork control` and `linkwork sim` share: checking the loop's options, the tick
//! count, the gains of a law, and the tracking record — errors against the reference per joint
//! (continuous joints wrapped), largest efforts, the SVG and the per-joint text lines.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use clap::Args;
use linkwork::control::{ActuatorChain, Drive, Instrumented, JointGains, SensorChain, System};
use linkwork::description::{JointKind, Model};
use serde::Serialize;

use crate::control_cmd::Law;
use crate::plot::{Panel, svg};

/// The options `linkwork control` and `linkwork sim` share: the law, its reference and gains,
/// the loop's rate and length, sensors and delays, and the output.
#[derive(Args, Debug)]
pub(crate) struct LoopArgs {
    /// The joint-space law.
    #[arg(long, value_enum, default_value = "ctc")]
    pub(crate) controller: Law,
    /// The reference: a `linkwork traj` spec (JSON, docs/cli.md) with one coordinate per
    /// moving joint, in the model's joint order.
    #[arg(long)]
    pub(crate) reference: PathBuf,
    /// How long to run (s); default: the reference's duration.
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) duration: Option<f64>,
    /// Control rate (Hz).
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    pub(crate) rate: f64,
    /// Natural frequency ω_n of the gains (rad/s): K_p = ω_n², K_v = 2ζω_n (the integral laws:
    /// a triple pole at −ω_n).
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    pub(crate) omega: f64,
    /// Damping ratio ζ of the PD gains.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub(crate) zeta: f64,
    /// Measure positions by encoders of B bits per turn (1 … 52; rad resolution 2π/2^B) and
    /// velocities by differencing them.
    #[arg(long)]
    pub(crate) encoder_bits: Option<u32>,
    /// Delay (ticks) of the measurements and of the torque commands.
    #[arg(long, default_value_t = 0)]
    pub(crate) delay: usize,
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// Draw reference, actual, error and torque per joint into this SVG file.
    #[arg(long, visible_alias = "png")]
    pub(crate) svg: Option<PathBuf>,
}

impl LoopArgs {
    /// The joint-space controller of these options on `model`, following `reference`.
    ///
    /// # Errors
    /// The controller's refusal (a model it cannot control, a reference of the wrong size).
    pub(crate) fn controller(
        &self,
        model: &Model,
        reference: Box<dyn linkwork::trajectory::Trajectory>,
    ) -> Result<linkwork::control::JointController> {
        Ok(linkwork::control::JointController::new(
            self.controller.name(),
            self.controller.law(),
            gains(self.controller, self.omega, self.zeta),
            model.clone(),
            reference,
        )?)
    }

    /// The reference, checked against `robot`'s moving `joints`, and the run's ticks.
    ///
    /// # Errors
    /// A reference that cannot be read or built, one with another number of coordinates than
    /// joints, a duration out of range.
    pub(crate) fn reference_for(
        &self,
        robot: &str,
        joints: &[String],
    ) -> Result<(Box<dyn linkwork::trajectory::Trajectory>, u64)> {
        let reference = crate::traj_cmd::load_reference(&self.reference)?;
        if reference.dim() != joints.len() {
            bail!(
                "{}: the reference has {} coordinates, {robot} has {} moving joints ({})",
                self.reference.display(),
                reference.dim(),
                joints.len(),
                joints.join(", ")
            );
        }
        let duration = self.duration.unwrap_or_else(|| reference.duration());
        let ticks = tick_count(duration, self.rate)?;
        Ok((reference, ticks))
    }
}

/// `system` with a sensor chain (an encoder of `encoder_bits` bits, `delay` ticks) on every
/// joint of `joints` and, with a delay, an actuator chain delaying its effort commands.
pub(crate) fn instrument<S: System>(
    system: S,
    joints: &[String],
    encoder_bits: Option<u32>,
    delay: usize,
) -> Result<Instrumented<S>> {
    let mut system = Instrumented::new(system);
    if encoder_bits.is_none() && delay == 0 {
        return Ok(system);
    }
    let resolution = match encoder_bits {
        Some(b) if (1..=52).contains(&b) => core::f64::consts::TAU / 2f64.powi(b as i32),
        Some(b) => bail!("--encoder-bits must be in 1 … 52, got {b}"),
        None => 0.0,
    };
    for (k, j) in joints.iter().enumerate() {
        system = system.with_sensor(j, SensorChain::new(delay, resolution, 0.0, k as u64, 0.0)?)?;
        if delay > 0 {
            let chain = ActuatorChain::new(delay, Drive::Torque, f64::INFINITY, 0.0, 0.0)?;
            system = system.with_actuator(j, chain)?;
        }
    }
    Ok(system)
}
/// The most ticks one run may take (10⁷: about 3 h at 1 kHz).
pub(crate) const MAX_TICKS: f64 = 1e7;

/// `--rate` and `--omega` positive, `--zeta` non-negative, all finite.
pub(crate) fn check_rates(rate: f64, omega: f64, zeta: f64) -> Result<()> {
    for (what, x, positive) in
        [("--rate", rate, true), ("--omega", omega, true), ("--zeta", zeta, false)]
    {
        if !(x.is_finite() && (x > 0.0 || (!positive && x == 0.0))) {
            bail!("{what} must be {} and finite, got {x}", if positive { "> 0" } else { "≥ 0" });
        }
    }
    Ok(())
}

/// The ticks of `duration` (s) at `rate` (Hz): at least one, at most [`MAX_TICKS`].
pub(crate) fn tick_count(duration: f64, rate: f64) -> Result<u64> {
    let period = 1.0 / rate;
    if !(duration.is_finite() && duration > 0.0) {
        bail!("--duration must be positive and finite (s), got {}", crate::format::short(duration));
    }
    let ticks = (duration / period).round();
    if ticks > MAX_TICKS {
        bail!(
            "{ticks:.3e} ticks exceed the limit of {MAX_TICKS:e}; use a lower --rate or a shorter \
             --duration"
        );
    }
    if ticks < 1.0 {
        bail!(
            "--duration {} s is shorter than one period of the {} Hz loop ({} s)",
            crate::format::short(duration),
            crate::format::short(rate),
            crate::format::short(period)
        );
    }
    Ok(ticks as u64)
}

/// The gains of `law` from ω_n and ζ (the integral laws: a triple pole at −ω_n).
pub(crate) fn gains(law: Law, omega: f64, zeta: f64) -> JointGains {
    match law {
        Law::Pid | Law::CtcI => JointGains::natural_with_integral(omega),
        _ => JointGains::natural(omega, zeta),
    }
}

/// The moving joints of `model` (names) and whether each is continuous.
pub(crate) fn moving_joints(model: &Model) -> (Vec<String>, Vec<bool>) {
    model
        .joints()
        .iter()
        .filter(|j| j.nv() > 0 && j.kind != JointKind::FreeFlyer)
        .map(|j| (j.name.clone(), matches!(j.kind, JointKind::Continuous(_))))
        .unzip()
}

/// The effort limits (N·m or N; infinite where none) of the named joints of `model`.
pub(crate) fn effort_limits(model: &Model, joints: &[String]) -> Vec<f64> {
    joints
        .iter()
        .map(|name| {
            model
                .joint_index(name)
                .map(|j| model.effort_limits()[model.joint(j).idx_v])
                .unwrap_or(f64::INFINITY)
        })
        .collect()
}

/// Tracking errors and efforts per joint over a run, and the samples of its plot.
pub(crate) struct Tracking {
    continuous: Vec<bool>,
    sum: Vec<f64>,
    pub(crate) max_error: Vec<f64>,
    pub(crate) max_torque: Vec<f64>,
    count: u64,
    plot: bool,
    stride: u64,
    times: Vec<f64>,
    want: Vec<Vec<f64>>,
    got: Vec<Vec<f64>>,
    torque: Vec<Vec<f64>>,
}

impl Tracking {
    /// For joints with `continuous` flags over `ticks` ticks, keeping about 2000 plot samples
    /// when `plot`.
    pub(crate) fn new(continuous: Vec<bool>, ticks: u64, plot: bool) -> Self {
        let n = continuous.len();
        Tracking {
            continuous,
            sum: vec![0.0; n],
            max_error: vec![0.0; n],
            max_torque: vec![0.0; n],
            count: 0,
            plot,
            stride: (ticks / 2000).max(1),
            times: Vec::new(),
            want: vec![Vec::new(); n],
            got: vec![Vec::new(); n],
            torque: vec![Vec::new(); n],
        }
    }

    /// Tick `k` at `t`: joint `j`'s reference `reference[j]`, true position `position(j)` and
    /// effort `effort(j)`.
    pub(crate) fn record(
        &mut self,
        k: u64,
        t: f64,
        reference: &[f64],
        position: impl Fn(usize) -> f64,
        effort: impl Fn(usize) -> f64,
    ) {
        let sample = self.plot && k.is_multiple_of(self.stride);
        for (j, want) in reference.iter().enumerate().take(self.sum.len()) {
            let q = position(j);
            let mut e = want - q;
            if self.continuous[j] {
                e = (e + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU)
                    - core::f64::consts::PI;
            }
            self.sum[j] += e * e;
            self.max_error[j] = self.max_error[j].max(e.abs());
            let tau = effort(j);
            self.max_torque[j] = self.max_torque[j].max(tau.abs());
            if sample {
                self.want[j].push(*want);
                self.got[j].push(q);
                self.torque[j].push(tau);
            }
        }
        if sample {
            self.times.push(t);
        }
        self.count += 1;
    }

    /// The RMS error per joint over the ticks recorded.
    pub(crate) fn rms(&self) -> Vec<f64> {
        self.sum.iter().map(|s| (s / self.count.max(1) as f64).sqrt()).collect()
    }

    /// Draws reference and actual positions, errors and efforts per joint into `path`.
    /// `torque_limits` (per joint) are drawn dashed in the torque panel.
    pub(crate) fn write_svg(
        &self,
        path: &Path,
        title: &str,
        joints: &[String],
        torque_limits: &[f64],
    ) -> Result<()> {
        let mut lines: Vec<Vec<f64>> = self.want.clone();
        lines.extend(self.got.iter().cloned());
        let mut names: Vec<String> = joints.iter().map(|j| format!("{j} reference")).collect();
        names.extend(joints.iter().map(|j| format!("{j} actual")));
        let errors: Vec<Vec<f64>> = self
            .want
            .iter()
            .zip(&self.got)
            .map(|(w, g)| w.iter().zip(g).map(|(a, b)| a - b).collect())
            .collect();
        let panels = [
            Panel::new("position", "rad or m", lines),
            Panel::new("error", "rad or m", errors),
            Panel::new("torque", "N·m or N", self.torque.clone()).with_limits(torque_limits),
        ];
        crate::plot::write_picture(path, &svg(title, &self.times, &panels, &names))
    }
}

/// What both commands report of a run (the JSON fields of docs/cli.md).
#[derive(Serialize)]
pub(crate) struct Summary {
    pub(crate) robot: String,
    pub(crate) controller: &'static str,
    pub(crate) rate: f64,
    pub(crate) duration: f64,
    pub(crate) joints: Vec<String>,
    pub(crate) rms_error: Vec<f64>,
    pub(crate) max_error: Vec<f64>,
    pub(crate) max_torque: Vec<f64>,
    pub(crate) ticks: u64,
    pub(crate) overruns: u64,
}

impl Summary {
    /// The run of `tracking` on `robot` over `duration` (s) with `joints`, `ticks` and `overruns`.
    pub(crate) fn new(
        tracking: &Tracking,
        robot: &str,
        args: &LoopArgs,
        duration: f64,
        joints: &[String],
        (ticks, overruns): (u64, u64),
    ) -> Summary {
        Summary {
            robot: robot.to_owned(),
            controller: args.controller.name(),
            rate: args.rate,
            duration,
            joints: joints.to_vec(),
            rms_error: tracking.rms(),
            max_error: tracking.max_error.clone(),
            max_torque: tracking.max_torque.clone(),
            ticks,
            overruns,
        }
    }

    /// `LAW on ROBOT[ (BACKEND)] at RATE Hz for T s (N ticks, M overruns):` and a line per joint.
    pub(crate) fn write_text(&self, out: &mut dyn Write, backend: Option<&str>) -> Result<()> {
        let backend = backend.map(|b| format!(" ({b})")).unwrap_or_default();
        writeln!(
            out,
            "{} on {}{backend} at {} Hz for {} s ({} ticks, {} overruns):",
            self.controller,
            self.robot,
            self.rate,
            crate::format::number(self.duration, 6),
            self.ticks,
            self.overruns
        )?;
        for (j, name) in self.joints.iter().enumerate() {
            writeln!(
                out,
                "  {name:<12} RMS error {:.3e}, max error {:.3e}, max |τ| {:.4}",
                self.rms_error[j], self.max_error[j], self.max_torque[j]
            )?;
        }
        Ok(())
    }

    /// The plot of `tracking` into `--svg`, if asked, titled after the run, with the joints'
    /// `torque_limits`.
    pub(crate) fn plot(
        &self,
        tracking: &Tracking,
        args: &LoopArgs,
        backend: Option<&str>,
        torque_limits: &[f64],
    ) -> Result<()> {
        let Some(path) = &args.svg else { return Ok(()) };
        let backend = backend.map(|b| format!(" ({b})")).unwrap_or_default();
        let title = format!("{} on {}{backend} at {} Hz", self.controller, self.robot, self.rate);
        tracking.write_svg(path, &title, &self.joints, torque_limits)
    }
}
