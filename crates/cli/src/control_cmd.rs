//! `linkwork control ROBOT --controller pd|pdg|pid|ctc|ctc-i --reference SPEC.json [--duration T]
//! [--rate HZ] [--omega W] [--zeta Z] [--mass-error F] [--payload KG] [--encoder-bits B]
//! [--delay N] [--json] [--svg FILE]`: a joint-space controller of lecture 9 following a
//! reference (any `linkwork traj` spec) on the forward-dynamics plant of the robot, with an
//! optional model error, payload, encoders and delays; tracking errors and torques per joint.

use std::io::Write;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use linkwork::control::System;
use linkwork::control::{ControllerManager, DynamicsSystem, Hardware, JointLaw, interface_name};
use linkwork::description::{Inertial, Joint, JointType, Link, Model, Origin, RootJoint};

use crate::description_cmd::load_robot;
use crate::format;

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
    #[command(flatten)]
    common: crate::tracking::LoopArgs,
    /// Scales every link's mass and inertia of the plant by 1 + F (the controller keeps the
    /// nominal model): 0.2 is a plant 20 % heavier than the model.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    mass_error: f64,
    /// A point mass (kg) on the plant at the origin of the last moving joint's link (the
    /// controller does not know it).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    payload: f64,
}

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

pub(crate) fn control(args: &ControlArgs, out: &mut dyn Write) -> Result<()> {
    crate::tracking::check_rates(args.common.rate, args.common.omega, args.common.zeta)?;
    if !(args.payload.is_finite() && args.payload >= 0.0) {
        bail!("--payload must be ≥ 0 and finite, got {}", args.payload);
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
    let plant = DynamicsSystem::new(plant_model(&model, 1.0 + args.mass_error, args.payload)?)?;
    let (joints, continuous) = crate::tracking::moving_joints(&model);
    let (reference, ticks) = args.common.reference_for(model.name(), &joints)?;
    let period = 1.0 / args.common.rate;
    // The hardware: sensors and actuators around the plant when asked.
    let mut system =
        crate::tracking::instrument(plant, &joints, args.common.encoder_bits, args.common.delay)?;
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
    // Start on the reference's initial state.
    let start = reference.sample(0.0);
    system.inner_mut().set_state(start.position.as_slice(), start.velocity.as_slice())?;
    let mut hw = Hardware::new(system)?;
    hw.configure()?;
    hw.activate()?;
    let mut manager = ControllerManager::new(hw, args.common.rate)?;
    let controller = args.common.controller(&model, reference)?;
    let id = manager.load(Box::new(controller), 1)?;
    manager.activate(id)?;
    let reference = crate::traj_cmd::load_reference(&args.common.reference)?;
    let handle = |name: String| manager.hardware().states().handle(&name);
    let efforts = joints
        .iter()
        .map(|j| handle(interface_name(j, "effort")))
        .collect::<Result<Vec<_>, _>>()?;
    let mut tracking = crate::tracking::Tracking::new(continuous, ticks, args.common.svg.is_some());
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
        let states = manager.hardware().states();
        tracking.record(
            k,
            t,
            r.position.as_slice(),
            |j| truth[truth_index[j]],
            |j| states.get(efforts[j]),
        );
    }
    let output = crate::tracking::Summary::new(
        &tracking,
        model.name(),
        &args.common,
        ticks as f64 * period,
        &joints,
        (manager.ticks(), manager.overruns()),
    );
    output.plot(&tracking, &args.common, None, &crate::tracking::effort_limits(&model, &joints))?;
    if args.common.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&output)?)?;
        return Ok(());
    }
    output.write_text(out, None)?;
    if let Some(path) = &args.common.svg {
        writeln!(out, "plot written to {}", path.display())?;
    }
    Ok(())
}
