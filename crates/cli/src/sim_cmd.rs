//! `linkwork sim ROBOT [--floating] --controller … --reference SPEC.json [--duration T]
//! [--backend rapier|dynamics] [--scene SCENE.json] [--fault SPEC]… [--record FILE] [--svg FILE]
//! [--json]`: a joint-space controller on simulated hardware — rapier (contacts, a scene) or the
//! contact-free forward-dynamics plant — with injected faults and the controller manager's
//! watchdog, a recording of every tick, tracking errors, torques, contacts and faults.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use linkwork::control::{
    ControllerManager, DynamicsSystem, Hardware, System, Watchdog, interface_name,
};
use linkwork::description::{RootJoint, read_mesh_vertices};
use linkwork::sim::{
    ContactPoint, Fault, FaultInjector, Owner, OwnerNames, RapierSystem, RecordFormat, Recorder,
    Stalled, Window,
};
use serde::Serialize;

use crate::description_cmd::load_robot;
use crate::format;
use crate::scene::{Scene, read_scene};

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BackendKind {
    /// rapier: a reduced-coordinate multibody with contacts, the ground and the scene.
    Rapier,
    /// linkwork-control's forward-dynamics plant (ABA, RK4): fixed base, no contacts.
    Dynamics,
}

#[derive(Args, Debug)]
pub(crate) struct SimArgs {
    /// A built-in robot name or a URDF file.
    robot: String,
    /// The robot stands on a free-flyer base (rapier backend): legged robots, humanoids.
    #[arg(long)]
    floating: bool,
    #[command(flatten)]
    common: crate::tracking::LoopArgs,
    /// Physics steps per control period.
    #[arg(long, default_value_t = 1)]
    substeps: usize,
    /// The simulator.
    #[arg(long, value_enum, default_value = "rapier")]
    backend: BackendKind,
    /// The scene (JSON, docs/cli.md): base pose, ground, objects. Default: nothing but the robot
    /// (and the ground at z = 0 under a floating robot).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// A fault (repeatable), times in s: `dropout:STATE@T+D`, `stuck:STATE=VALUE@T+D`,
    /// `latency:TICKS@T+D`, `saturation:JOINT=LIMIT@T+D`, `stall@T` (the controller's commands
    /// stop arriving); `+D` omitted: until the end.
    #[arg(long = "fault")]
    faults: Vec<String>,
    /// Ticks a command may be old before the watchdog holds the joint (0: no watchdog).
    #[arg(long, default_value_t = 10)]
    watchdog: u64,
    /// Record every tick (states, commands, contact forces) to this file: `.csv`, or `.jsonl`
    /// for JSON lines with the contact points.
    #[arg(long)]
    record: Option<PathBuf>,
    /// Log the run for the rerun viewer to this `.rrd` file: the collision geometry, every
    /// body's pose, the contacts and every recorded column over time (needs linkwork built
    /// with the `rerun` feature).
    #[arg(long)]
    rerun: Option<PathBuf>,
}

/// A parsed `--fault`: a hardware fault, or the controller's stall at a tick.
enum FaultSpec {
    Hardware(Fault),
    Stall(u64),
}

/// Parses `KIND[:ARGS]@T[+D]` at `rate` (Hz) into ticks.
fn parse_fault(spec: &str, rate: f64) -> Result<FaultSpec> {
    let bad = |why: &str| {
        anyhow::anyhow!(
            "--fault {spec:?}: {why}; expected dropout:STATE@T+D, stuck:STATE=VALUE@T+D, \
             latency:TICKS@T+D, saturation:JOINT=LIMIT@T+D or stall@T (times in s)"
        )
    };
    let (what, when) = spec.rsplit_once('@').ok_or_else(|| bad("no @TIME"))?;
    let (start, length) = match when.split_once('+') {
        Some((s, d)) => (s, Some(d)),
        None => (when, None),
    };
    let seconds = |x: &str, name: &str| -> Result<f64> {
        let v: f64 =
            x.trim().parse().map_err(|_| bad(&format!("{name} \"{x}\" is not a number")))?;
        if !(v.is_finite() && v >= 0.0) {
            return Err(bad(&format!("{name} must be ≥ 0 and finite (s), got {v}")));
        }
        Ok(v)
    };
    let start = (seconds(start, "the start")? * rate).round() as u64;
    let ticks = match length {
        Some(d) => ((seconds(d, "the duration")? * rate).round() as u64).max(1),
        None => u64::MAX,
    };
    let window = Window { start, ticks };
    let (kind, args) = what.split_once(':').unwrap_or((what, ""));
    let value = |x: &str, name: &str| -> Result<f64> {
        x.trim().parse().map_err(|_| bad(&format!("{name} \"{x}\" is not a number")))
    };
    Ok(FaultSpec::Hardware(match kind {
        "dropout" if !args.is_empty() => Fault::Dropout { state: args.to_owned(), window },
        "stuck" => {
            let (state, v) = args.split_once('=').ok_or_else(|| bad("stuck needs STATE=VALUE"))?;
            Fault::Stuck { state: state.to_owned(), value: value(v, "the value")?, window }
        }
        "latency" => {
            let n: usize = args.trim().parse().map_err(|_| bad("latency needs a tick count"))?;
            Fault::LatencySpike { ticks: n, window }
        }
        "saturation" => {
            let (joint, v) =
                args.split_once('=').ok_or_else(|| bad("saturation needs JOINT=LIMIT"))?;
            Fault::Saturation { joint: joint.to_owned(), limit: value(v, "the limit")?, window }
        }
        "stall" if args.is_empty() => return Ok(FaultSpec::Stall(start)),
        _ => return Err(bad(&format!("unknown fault \"{what}\""))),
    }))
}

/// What the loop needs from a simulator beyond [`System`]: its contacts.
pub(crate) trait Backend: System {
    /// The contact points of the last step.
    fn contacts(&self) -> &[ContactPoint] {
        &[]
    }
    /// The names of contacts' bodies.
    fn names(&self) -> OwnerNames {
        OwnerNames::default()
    }
    /// Contact-force columns and their values (see `RapierSystem::contact_forces`).
    fn force_columns(&self) -> Vec<String> {
        Vec::new()
    }
    fn forces(&self, out: &mut [f64]) {
        let _ = out;
    }
    /// The rapier world, for the rerun log.
    fn rapier(&self) -> Option<&RapierSystem> {
        None
    }
}

impl Backend for DynamicsSystem {}

impl Backend for RapierSystem {
    fn contacts(&self) -> &[ContactPoint] {
        RapierSystem::contacts(self)
    }
    fn names(&self) -> OwnerNames {
        self.owner_names()
    }
    fn force_columns(&self) -> Vec<String> {
        self.contact_force_columns()
    }
    fn forces(&self, out: &mut [f64]) {
        self.contact_forces(out);
    }
    fn rapier(&self) -> Option<&RapierSystem> {
        Some(self)
    }
}

#[derive(Serialize, Default)]
struct ContactSummary {
    on: String,
    by: String,
    /// Ticks with at least one contact point of the pair.
    ticks: u64,
    /// The largest force of one point (N).
    max_force: f64,
    #[serde(skip)]
    last: Option<u64>,
}

#[derive(Serialize)]
struct FaultSummary {
    kind: &'static str,
    target: String,
    start_tick: u64,
    active_ticks: u64,
    changed: u64,
}

#[derive(Serialize)]
struct Output {
    #[serde(flatten)]
    run: crate::tracking::Summary,
    backend: &'static str,
    contacts: Vec<ContactSummary>,
    faults: Vec<FaultSummary>,
    watchdog_held: u64,
    stalled_at: Option<u64>,
    record: Option<String>,
}

/// An output file written as `FILE.partial` and renamed to `FILE` when the run ends (also when
/// it ends in an error: the file keeps every tick before it).
struct PartialFile {
    path: PathBuf,
    partial: PathBuf,
}

impl PartialFile {
    fn create(path: &Path) -> Result<(PartialFile, std::io::BufWriter<std::fs::File>)> {
        let mut partial = path.as_os_str().to_owned();
        partial.push(".partial");
        let partial = PathBuf::from(partial);
        let file = std::fs::File::create(&partial)
            .with_context(|| format!("cannot create {}", partial.display()))?;
        Ok((PartialFile { path: path.to_owned(), partial }, std::io::BufWriter::new(file)))
    }

    /// Syncs `writer`'s file and renames it into place.
    fn commit(self, writer: std::io::BufWriter<std::fs::File>) -> Result<()> {
        let file = writer.into_inner().map_err(|e| anyhow::anyhow!("{}", e.error()))?;
        file.sync_all().ok();
        std::fs::rename(&self.partial, &self.path)
            .with_context(|| format!("cannot rename {} into place", self.partial.display()))
    }
}

/// The recording file (`--record`).
struct RecordFile {
    file: PartialFile,
    recorder: Recorder<std::io::BufWriter<std::fs::File>>,
}

impl RecordFile {
    fn create(path: &Path, columns: &[String], names: OwnerNames) -> Result<RecordFile> {
        let format = match path.extension().and_then(|e| e.to_str()) {
            Some("csv") => RecordFormat::Csv,
            Some("jsonl" | "ndjson") => RecordFormat::JsonLines,
            _ => bail!("--record {}: give a .csv or .jsonl file", path.display()),
        };
        let (file, writer) = PartialFile::create(path)?;
        let recorder = Recorder::new(writer, format, columns, names, 500)?;
        Ok(RecordFile { file, recorder })
    }

    /// Writes what is pending and renames the file into place; returns the rows.
    fn finish(self) -> Result<u64> {
        let done = self.recorder.finish()?;
        self.file.commit(done.writer)?;
        Ok(done.rows)
    }
}

/// The rerun log (`--rerun`, with the `rerun` feature).
#[cfg(feature = "rerun")]
struct RerunFile {
    file: PartialFile,
    log: linkwork::sim::RerunLog<std::io::BufWriter<std::fs::File>>,
}

#[cfg(feature = "rerun")]
impl RerunFile {
    fn create(path: &Path, sim: Option<&RapierSystem>, columns: &[String]) -> Result<RerunFile> {
        let Some(sim) = sim else { bail!("--rerun logs rapier runs: use --backend rapier") };
        let (file, writer) = PartialFile::create(path)?;
        Ok(RerunFile { file, log: linkwork::sim::RerunLog::new(writer, sim, columns, 500)? })
    }

    fn log(&mut self, sim: Option<&RapierSystem>, row: &[f64]) -> Result<()> {
        match sim {
            Some(sim) => Ok(self.log.log(sim, row)?),
            None => Ok(()),
        }
    }

    fn finish(self) -> Result<u64> {
        let done = self.log.finish()?;
        self.file.commit(done.writer)?;
        Ok(done.rows)
    }
}

/// Without the `rerun` feature, `--rerun` says how to get it.
#[cfg(not(feature = "rerun"))]
struct RerunFile;

#[cfg(not(feature = "rerun"))]
impl RerunFile {
    fn create(_: &Path, _: Option<&RapierSystem>, _: &[String]) -> Result<RerunFile> {
        bail!(
            "--rerun needs linkwork built with the rerun feature (a few hundred more crates): \
             cargo run --release --features rerun -- sim …"
        )
    }

    fn log(&mut self, _: Option<&RapierSystem>, _: &[f64]) -> Result<()> {
        Ok(())
    }

    fn finish(self) -> Result<u64> {
        Ok(0)
    }
}

pub(crate) fn sim(args: &SimArgs, out: &mut dyn Write) -> Result<()> {
    crate::tracking::check_rates(args.common.rate, args.common.omega, args.common.zeta)?;
    if args.substeps == 0 {
        bail!("--substeps must be at least 1 physics step per control period, got 0");
    }
    let root = if args.floating { RootJoint::FreeFlyer } else { RootJoint::Fixed };
    let loaded = load_robot(&args.robot, root)?;
    let model = loaded.model;
    // The controller's model: the fixed-base robot (a floating robot's joints, base held).
    let controller_model = if args.floating {
        load_robot(&args.robot, RootJoint::Fixed)?.model
    } else {
        model.clone()
    };
    if crate::tracking::moving_joints(&controller_model).0.is_empty() {
        bail!("{} has no moving joints to control", controller_model.name());
    }
    let reference = crate::traj_cmd::load_reference(&args.common.reference)?;
    let start = reference.sample(0.0);
    let specs =
        args.faults.iter().map(|f| parse_fault(f, args.common.rate)).collect::<Result<Vec<_>>>()?;
    match args.backend {
        BackendKind::Rapier => {
            let scene = match &args.scene {
                Some(path) => read_scene(path)?,
                None => Scene::default_scene(args.floating),
            };
            let mut builder = RapierSystem::builder(model.clone())
                .substeps(args.substeps)
                .base_pose(scene.base)
                .mesh_loader(Box::new(|p, s| read_mesh_vertices(p, s).ok()));
            if let Some(g) = scene.ground {
                builder = builder.ground(g);
            }
            for o in scene.objects {
                builder = builder.object(o);
            }
            let mut sim = builder.build()?;
            sim.set_joint_state(start.position.as_slice(), start.velocity.as_slice())
                .with_context(|| {
                    format!("{}: the reference's start", args.common.reference.display())
                })?;
            run(args, &controller_model, sim, specs, out)
        }
        BackendKind::Dynamics => {
            if args.floating {
                bail!(
                    "--backend dynamics simulates fixed-base arms; use --backend rapier for --floating"
                );
            }
            if args.scene.is_some() {
                bail!("a --scene needs contacts: use --backend rapier");
            }
            let mut plant = DynamicsSystem::new(model.clone())?
                .with_integrator(linkwork::control::Integrator::Rk4, args.substeps)?;
            plant.set_state(start.position.as_slice(), start.velocity.as_slice()).with_context(
                || format!("{}: the reference's start", args.common.reference.display()),
            )?;
            run(args, &controller_model, plant, specs, out)
        }
    }
}

fn run<B: Backend>(
    args: &SimArgs,
    model: &linkwork::description::Model,
    backend: B,
    specs: Vec<FaultSpec>,
    out: &mut dyn Write,
) -> Result<()> {
    let (joints, continuous) = crate::tracking::moving_joints(model);
    let (reference, ticks) = args.common.reference_for(model.name(), &joints)?;
    let period = 1.0 / args.common.rate;
    let mut faults = Vec::new();
    let mut stall = None;
    for s in specs {
        match s {
            FaultSpec::Hardware(f) => faults.push(f),
            FaultSpec::Stall(k) => stall = Some(k),
        }
    }
    // Sensors and actuators around the simulator when asked, faults around them.
    let instrumented =
        crate::tracking::instrument(backend, &joints, args.common.encoder_bits, args.common.delay)?;
    let system = FaultInjector::new(instrumented, faults)?;
    let state_names = system.state_interface_names();
    let command_names = system.command_interface_names();
    let index = |names: &[String], j: &str, q: &str| {
        let want = interface_name(j, q);
        names
            .iter()
            .position(|n| *n == want)
            .with_context(|| format!("the simulator has no {want}"))
    };
    let truth_index =
        joints.iter().map(|j| index(&state_names, j, "position")).collect::<Result<Vec<_>>>()?;
    let effort_index =
        joints.iter().map(|j| index(&state_names, j, "effort")).collect::<Result<Vec<_>>>()?;
    let mut hw = Hardware::new(system)?;
    hw.configure()?;
    hw.activate()?;
    let mut manager = ControllerManager::new(hw, args.common.rate)?;
    if args.watchdog > 0 {
        manager =
            manager.with_watchdog(Watchdog { stale_ticks: args.watchdog, kp: 400.0, kd: 40.0 })?;
    }
    let controller = args.common.controller(model, reference)?;
    let id = match stall {
        Some(k) => manager.load(Box::new(Stalled::new(controller, k)), 1)?,
        None => manager.load(Box::new(controller), 1)?,
    };
    manager.activate(id)?;
    let reference = crate::traj_cmd::load_reference(&args.common.reference)?;
    // The recording.
    let force_columns = manager.hardware().system().inner().inner().force_columns();
    let mut columns = vec!["t".to_owned()];
    columns.extend(state_names.iter().cloned());
    columns.extend(command_names.iter().map(|c| format!("command/{c}")));
    columns.extend(force_columns.iter().cloned());
    let mut record = match &args.record {
        Some(path) => Some(RecordFile::create(
            path,
            &columns,
            manager.hardware().system().inner().inner().names(),
        )?),
        None => None,
    };
    let mut rerun = match &args.rerun {
        Some(path) => Some(RerunFile::create(
            path,
            manager.hardware().system().inner().inner().rapier(),
            &columns,
        )?),
        None => None,
    };
    let mut row = vec![0.0; columns.len()];
    let names = manager.hardware().system().inner().inner().names();
    // The loop.
    let mut tracking = crate::tracking::Tracking::new(continuous, ticks, args.common.svg.is_some());
    let mut contacts: BTreeMap<(String, String), ContactSummary> = BTreeMap::new();
    let mut held = 0u64;
    let started = Instant::now();
    let mut bar: Option<indicatif::ProgressBar> = None;
    let mut previous = 0.0;
    let mut failure = None;
    let mut done = 0;
    for k in 0..ticks {
        if bar.is_none() && k % 256 == 0 && started.elapsed().as_secs_f64() > 1.0 {
            let b = indicatif::ProgressBar::new(ticks);
            b.set_position(k);
            bar = Some(b);
        }
        let tick_started = Instant::now();
        let t = k as f64 * period;
        match manager.tick_at(t + previous) {
            Ok(report) => held += report.held as u64,
            Err(e) => {
                failure = Some(
                    anyhow::Error::new(e)
                        .context(format!("at t = {} s (tick {k})", format::number(t, 6))),
                );
                break;
            }
        }
        previous = tick_started.elapsed().as_secs_f64();
        done = k + 1;
        let r = reference.sample(t);
        let system = manager.hardware().system();
        let truth = system.inner().true_state();
        tracking.record(
            k,
            t,
            r.position.as_slice(),
            |j| truth[truth_index[j]],
            |j| truth[effort_index[j]],
        );
        let backend = system.inner().inner();
        for c in backend.contacts() {
            if matches!(c.on, Owner::Ground) {
                continue;
            }
            let key = (owner(&names, c.on), owner(&names, c.by));
            let s = contacts.entry(key.clone()).or_default();
            (s.on, s.by) = key;
            if s.last != Some(k) {
                s.ticks += 1;
                s.last = Some(k);
            }
            s.max_force = s.max_force.max(c.force.norm());
        }
        if record.is_some() || rerun.is_some() {
            row[0] = t;
            let (s, rest) = row[1..].split_at_mut(state_names.len());
            s.copy_from_slice(manager.hardware().states().values());
            let (c, f) = rest.split_at_mut(command_names.len());
            c.copy_from_slice(manager.hardware().commands().values());
            backend.forces(f);
        }
        if let Some(rec) = &mut record {
            rec.recorder.record(&row, backend.contacts())?;
        }
        if let Some(log) = &mut rerun {
            log.log(backend.rapier(), &row)?;
        }
        if let Some(b) = &bar
            && k % 64 == 0
        {
            b.set_position(k);
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let recorded = match record {
        Some(rec) => {
            let path = rec.file.path.display().to_string();
            let rows = rec.finish()?;
            Some((path, rows))
        }
        None => None,
    };
    if let Some(log) = rerun {
        log.finish()?;
    }
    if let Some(e) = failure {
        return Err(match &recorded {
            Some((path, rows)) => e.context(format!("{rows} ticks recorded in {path}")),
            None => e,
        });
    }
    let system = manager.hardware().system();
    let faults = system
        .effects()
        .map(|(f, e)| FaultSummary {
            kind: f.kind(),
            target: match f {
                Fault::Dropout { state, .. } | Fault::Stuck { state, .. } => state.clone(),
                Fault::Saturation { joint, .. } => joint.clone(),
                _ => String::new(),
            },
            start_tick: f.window().start,
            active_ticks: e.active_ticks,
            changed: e.changed,
        })
        .collect();
    let run = crate::tracking::Summary::new(
        &tracking,
        model.name(),
        &args.common,
        done as f64 * period,
        &joints,
        (manager.ticks(), manager.overruns()),
    );
    let output = Output {
        run,
        backend: match args.backend {
            BackendKind::Rapier => "rapier",
            BackendKind::Dynamics => "dynamics",
        },
        contacts: contacts.into_values().collect(),
        faults,
        watchdog_held: held,
        stalled_at: stall,
        record: recorded.as_ref().map(|(p, _)| p.clone()),
    };
    let limits = crate::tracking::effort_limits(model, &joints);
    output.run.plot(&tracking, &args.common, Some(output.backend), &limits)?;
    if args.common.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&output)?)?;
        return Ok(());
    }
    output.run.write_text(out, Some(output.backend))?;
    for c in &output.contacts {
        writeln!(
            out,
            "  contact {} ← {}: {} ticks, max {:.3} N",
            c.on, c.by, c.ticks, c.max_force
        )?;
    }
    for f in &output.faults {
        writeln!(
            out,
            "  fault {} {} from tick {}: active {} ticks, {} values changed",
            f.kind, f.target, f.start_tick, f.active_ticks, f.changed
        )?;
    }
    if let Some(k) = output.stalled_at {
        writeln!(
            out,
            "  commands stopped at tick {k}: the watchdog held {} commands",
            output.watchdog_held
        )?;
    }
    if let Some((path, rows)) = &recorded {
        writeln!(out, "recorded {rows} ticks to {path}")?;
    }
    if let Some(path) = &args.common.svg {
        writeln!(out, "plot written to {}", path.display())?;
    }
    Ok(())
}

fn owner(names: &OwnerNames, o: Owner) -> String {
    match o {
        Owner::Robot(i) => names.robot.get(i).cloned().unwrap_or_default(),
        Owner::Object(i) => names.objects.get(i).cloned().unwrap_or_default(),
        Owner::Ground => "ground".to_owned(),
    }
}
