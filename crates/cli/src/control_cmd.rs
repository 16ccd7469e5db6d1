//! `linkwork control ROBOT --controller pd|pdg|pid|ctc|ctc-i --reference SPEC.json [--duration T]
//! [--rate HZ] [--omega W] [--zeta Z] [--mass-error F] [--payload KG] [--encoder-bits B]
//! [--delay N] [--json] [--svg FILE]`: a joint-space controller of lecture 9 following a
//! reference (any `linkwork traj` spec) on the forward-dynamics plant of the robot, with an
//! optional model error, payload, encoders and delays; tracking errors and torques per joint.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use linkwork::control::System;
use linkwork::control::{
    ActuatorChain, ControllerManager, Drive, DynamicsSystem, Hardware, Instrumented,
    JointController, JointGains, JointLaw, SensorChain, interface_name,
};
use linkwork::description::{
    Inertial, Joint, JointKind, JointType, Link, Model, Origin, RootJoint,
};
use serde::Serialize;

use crate::description_cmd::load_robot;
use crate::format;
use crate::plot::{Panel, svg};

/// The joint-space laws, by their short names.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Law {
    /// Proportional–derivative.
    Pd,
    /// PD plus gravity compensation g(q).
    Pdg,
    /// PID plus gravity compensation.
    Pid,
    /// Computed torque.
    Ctc,
    /// Computed torque with an integral term.
    #[value(name = "ctc-i")]
    CtcI,
}

impl Law {
    pub(crate) fn law(self) -> JointLaw {
        match self {
            Law::Pd => JointLaw::Pd,
            Law::Pdg => JointLaw::PdGravity,
            Law::Pid => JointLaw::PidGravity,
            Law::Ctc => JointLaw::ComputedTorque,
            Law::CtcI => JointLaw::ComputedTorqueIntegral,
        }
    }

    pub(crate) fn name(self) -> &'static str {
        match self {
            Law::Pd => "pd",
            Law::Pdg => "pdg",
            Law::Pid => "pid",
            Law::Ctc => "ctc",
            Law::CtcI => "ctc-i",
        }
    }
}

#[derive(Args, Debug)]
pub(crate) struct ControlArgs {
    /// A built-in robot name or a URDF file (fixed base).
    robot: String,
    /// The joint-space law.
    #[arg(long, value_enum, default_value = "ctc")]
    controller: Law,
    /// The reference: a `linkwork traj` spec (JSON, docs/cli.md) with one coordinate per
    /// moving joint, in the model's joint order.
    #[arg(long)]
    reference: PathBuf,
    /// How long to run (s); default: the reference's duration.
    #[arg(long, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Servo rate (Hz).
    #[arg(long, default_value_t = 1000.0, allow_negative_numbers = true)]
    rate: f64,
    /// Natural frequency ω_n of the gains (rad/s): K_p = ω_n², K_v = 2ζω_n (the integral laws:
    /// a triple pole at −ω_n).
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    omega: f64,
    /// Damping ratio ζ of the PD gains.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    zeta: f64,
    /// Scales every link's mass and inertia of the plant by 1 + F (the controller keeps the
    /// nominal model): 0.2 is a plant 20 % heavier than the model.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    mass_error: f64,
    /// A point mass (kg) on the plant at the origin of the last moving joint's link (the
    /// controller does not know it).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    payload: f64,
    /// Measure positions by encoders of B bits per turn (1 … 52; rad resolution 2π/2^B) and
    /// velocities by differencing them.
    #[arg(long)]
    encoder_bits: Option<u32>,
    /// Delay (ticks) of the measurements and of the torque commands.
    #[arg(long, default_value_t = 0)]
    delay: usize,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Draw reference, actual, error and torque per joint into this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
}

/// The most ticks one run may take (10⁷: about 3 h at 1 kHz).
const MAX_TICKS: f64 = 1e7;

/// The plant's model: `model` with every inertia × `factor` and a point mass `payload` (kg) on
/// the link of the last moving joint.
fn plant_model(model: &Model, factor: f64, payload: f64) -> Result<Model> {
    let mut description = model.description().clone();
    for link in &mut description.links {
        if let Some(inertial) = &mut link.inertial {
            inertial.mass *= factor;
            for i in &mut inertial.inertia {
                *i *= factor;
            }
        }
    }
    if payload > 0.0 {
        let last = model.joints().last().context("the robot has no joints")?;
        let parent = description.links[last.link].name.clone();
        let mut name = "payload".to_owned();
        while description.links.iter().any(|l| l.name == name) {
            name.push('_');
        }
        let mut link = Link::new(name.clone());
        link.inertial =
            Some(Inertial { origin: Origin::default(), mass: payload, inertia: [0.0; 6] });
        description.links.push(link);
        description.joints.push(Joint::new(
            format!("{name}_joint"),
            JointType::Fixed,
            parent,
            name,
        ));
    }
    Ok(Model::new(description, model.root())?)
}

#[derive(Serialize)]
struct Output {
    robot: String,
    controller: &'static str,
    rate: f64,
    duration: f64,
    joints: Vec<String>,
    rms_error: Vec<f64>,
    max_error: Vec<f64>,
    max_torque: Vec<f64>,
    ticks: u64,
    overruns: u64,
}

pub(crate) fn control(args: &ControlArgs, out: &mut dyn Write) -> Result<()> {
    for (what, x, positive) in [
        ("--rate", args.rate, true),
        ("--omega", args.omega, true),
        ("--zeta", args.zeta, false),
        ("--payload", args.payload, false),
    ] {
        if !(x.is_finite() && (x > 0.0 || (!positive && x == 0.0))) {
            bail!("{what} must be {} and finite, got {x}", if positive { "> 0" } else { "≥ 0" });
        }
    }
    if !(args.mass_error.is_finite() && args.mass_error > -1.0) {
        bail!(
            "--mass-error must be finite and > −1 (the plant's masses are × (1 + F)), got {}",
            args.mass_error
        );
    }
    let model = load_robot(&args.robot, RootJoint::Fixed)?.model;
    let n = model.nv();
    if n > crate::dynamics_cmd::MAX_NV {
        bail!(
            "{} has nv = {n}: control runs robots up to nv = {}",
            model.name(),
            crate::dynamics_cmd::MAX_NV
        );
    }
    let reference = crate::traj_cmd::load_reference(&args.reference)?;
    let plant = DynamicsSystem::new(plant_model(&model, 1.0 + args.mass_error, args.payload)?)?;
    let joints: Vec<String> =
        model.joints().iter().filter(|j| j.nv() > 0).map(|j| j.name.clone()).collect();
    if reference.dim() != joints.len() {
        bail!(
            "{}: the reference has {} coordinates, {} has {} moving joints ({})",
            args.reference.display(),
            reference.dim(),
            model.name(),
            joints.len(),
            joints.join(", ")
        );
    }
    let period = 1.0 / args.rate;
    let duration = args.duration.unwrap_or_else(|| reference.duration());
    if !(duration.is_finite() && duration > 0.0) {
        bail!("--duration must be positive and finite (s), got {duration}");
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
            "--duration {duration} s is shorter than one period of the {} Hz servo ({period} s)",
            args.rate
        );
    }
    let ticks = (ticks as u64).max(1);
    // The hardware: sensors and actuators around the plant when asked.
    let mut system = Instrumented::new(plant);
    if args.encoder_bits.is_some() || args.delay > 0 {
        let resolution = match args.encoder_bits {
            Some(b) if (1..=52).contains(&b) => core::f64::consts::TAU / 2f64.powi(b as i32),
            Some(b) => bail!("--encoder-bits must be in 1 … 52, got {b}"),
            None => 0.0,
        };
        for (k, j) in joints.iter().enumerate() {
            system = system
                .with_sensor(j, SensorChain::new(args.delay, resolution, 0.0, k as u64, 0.0)?)?;
            if args.delay > 0 {
                let chain = ActuatorChain::new(args.delay, Drive::Torque, f64::INFINITY, 0.0, 0.0)?;
                system = system.with_actuator(j, chain)?;
            }
        }
    }
    // Where the true positions are (before the sensors), and which joints wrap.
    let names = system.state_interface_names();
    let truth_index = joints
        .iter()
        .map(|j| {
            let want = interface_name(j, "position");
            names
                .iter()
                .position(|n| *n == want)
                .context("the plant exports every joint's position")
        })
        .collect::<Result<Vec<usize>>>()?;
    let continuous: Vec<bool> = model
        .joints()
        .iter()
        .filter(|j| j.nv() > 0)
        .map(|j| matches!(j.kind, JointKind::Continuous(_)))
        .collect();
    // Start on the reference's initial state.
    let start = reference.sample(0.0);
    system.inner_mut().set_state(start.position.as_slice(), start.velocity.as_slice())?;
    let mut hw = Hardware::new(system)?;
    hw.configure()?;
    hw.activate()?;
    let mut manager = ControllerManager::new(hw, args.rate)?;
    let gains = match args.controller {
        Law::Pid | Law::CtcI => JointGains::natural_with_integral(args.omega),
        _ => JointGains::natural(args.omega, args.zeta),
    };
    let controller = JointController::new(
        args.controller.name(),
        args.controller.law(),
        gains,
        model.clone(),
        reference,
    )?;
    let id = manager.load(Box::new(controller), 1)?;
    manager.activate(id)?;
    let reference = crate::traj_cmd::load_reference(&args.reference)?;
    let handle = |name: String| manager.hardware().states().handle(&name);
    let efforts = joints
        .iter()
        .map(|j| handle(interface_name(j, "effort")))
        .collect::<Result<Vec<_>, _>>()?;
    let (mut sum, mut max_error, mut max_torque) = (vec![0.0; n], vec![0.0f64; n], vec![0.0f64; n]);
    let plot = args.svg.is_some();
    let stride = (ticks / 2000).max(1);
    let (mut times, mut want, mut got, mut torque) =
        (Vec::new(), vec![Vec::new(); n], vec![Vec::new(); n], vec![Vec::new(); n]);
    let mut previous = 0.0;
    for k in 0..ticks {
        // The clock the manager counts overruns against: this tick's schedule plus how long the
        // previous tick took to compute.
        let started = Instant::now();
        manager
            .tick_at(k as f64 * period + previous)
            .with_context(|| format!("at t = {} s", format::number(k as f64 * period, 6)))?;
        previous = started.elapsed().as_secs_f64();
        let t = k as f64 * period;
        let r = reference.sample(t);
        let truth = manager.hardware().system().true_state();
        for j in 0..n {
            let q = truth[truth_index[j]];
            let mut e = r.position[j] - q;
            if continuous[j] {
                e = (e + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU)
                    - core::f64::consts::PI;
            }
            sum[j] += e * e;
            max_error[j] = max_error[j].max(e.abs());
            let tau = manager.hardware().states().get(efforts[j]);
            max_torque[j] = max_torque[j].max(tau.abs());
            if plot && k % stride == 0 {
                want[j].push(r.position[j]);
                got[j].push(q);
                torque[j].push(tau);
            }
        }
        if plot && k % stride == 0 {
            times.push(t);
        }
    }
    let output = Output {
        robot: model.name().to_owned(),
        controller: args.controller.name(),
        rate: args.rate,
        duration: ticks as f64 * period,
        joints: joints.clone(),
        rms_error: sum.iter().map(|s| (s / ticks as f64).sqrt()).collect(),
        max_error,
        max_torque,
        ticks: manager.ticks(),
        overruns: manager.overruns(),
    };
    if let Some(path) = &args.svg {
        let mut lines = Vec::new();
        let mut names = Vec::new();
        for j in 0..n {
            lines.push(want[j].clone());
            names.push(format!("{} reference", joints[j]));
        }
        for j in 0..n {
            lines.push(got[j].clone());
            names.push(format!("{} actual", joints[j]));
        }
        let errors: Vec<Vec<f64>> =
            (0..n).map(|j| want[j].iter().zip(&got[j]).map(|(a, b)| a - b).collect()).collect();
        let panels = [
            Panel { title: "position", unit: "rad or m", lines },
            Panel { title: "error", unit: "rad or m", lines: errors },
            Panel { title: "torque", unit: "N·m or N", lines: torque },
        ];
        let title = format!("{} on {} at {} Hz", output.controller, output.robot, args.rate);
        std::fs::write(path, svg(&title, &times, &panels, &names))
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if args.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&output)?)?;
        return Ok(());
    }
    writeln!(
        out,
        "{} on {} at {} Hz for {} s ({} ticks, {} overruns):",
        output.controller,
        output.robot,
        args.rate,
        format::number(output.duration, 6),
        output.ticks,
        output.overruns
    )?;
    for (j, name) in joints.iter().enumerate() {
        writeln!(
            out,
            "  {name:<12} RMS error {:.3e}, max error {:.3e}, max |τ| {:.4}",
            output.rms_error[j], output.max_error[j], output.max_torque[j]
        )?;
    }
    if let Some(path) = &args.svg {
        writeln!(out, "plot written to {}", path.display())?;
    }
    Ok(())
}
