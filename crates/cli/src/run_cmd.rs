//! `linkwork run PROGRAM.json [--backend mock|dynamics|rapier] [--json] [--record FILE]`: a
//! robot program (docs/cli.md) — joint, Cartesian and planned moves, grasps, waits and position
//! equations on named frames — run by linkwork-planning's runner through the controller
//! manager on the mock, the forward-dynamics plant or rapier.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use linkwork::control::{DynamicsSystem, Integrator, JointGains, MockSystem, System};
use linkwork::description::{Model, RootJoint};
use linkwork::planning::program::{
    Cell, CellObject, FrameValue, Program, ProgramReport, RunOptions, Runner, Servo, Statement,
    Target,
};
use linkwork::planning::robot::Solid;
use linkwork::sim::{RapierSystem, SceneObject, Shape, Surface};
use serde::{Deserialize, Serialize};

use crate::control_cmd::Law;

mod output;
use crate::plan_cmd::SolidSpec;
use crate::scene::PoseSpec;
use output::{PoseJson, pose_json, write_record};

/// Where the program runs.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Backend {
    /// linkwork-control's mock: commands mirrored to states (a position servo).
    Mock,
    /// The forward-dynamics plant (ABA, RK4) under effort commands.
    Dynamics,
    /// rapier: the arm, its objects and obstacles simulated with contacts.
    Rapier,
}

impl Backend {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Backend::Mock => "mock",
            Backend::Dynamics => "dynamics",
            Backend::Rapier => "rapier",
        }
    }
}

#[derive(Args, Debug)]
pub(crate) struct RunArgs {
    /// The program (JSON, docs/cli.md), e.g. examples/programs/pick_place.json.
    program: PathBuf,
    /// The system the program runs on.
    #[arg(long, value_enum, default_value = "dynamics")]
    backend: Backend,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Write the run as JSON lines into FILE: one line per record (every 16 servo ticks) with
    /// the time, statement, joints, reference, efforts and object poses.
    #[arg(long)]
    record: Option<PathBuf>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct ProgramFile {
    /// A built-in robot's name or a URDF file (relative to the program file).
    robot: String,
    /// Joint positions at the start (default: zeros clamped into the limits).
    #[serde(default)]
    start: Option<Vec<f64>>,
    #[serde(default)]
    cell: CellSpec,
    #[serde(default)]
    options: OptionsSpec,
    /// The statements: objects with one key, the statement's name.
    program: Vec<serde_json::Value>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct CellSpec {
    #[serde(default)]
    base: PoseSpec,
    /// The link the tool is on (default: the model's last link).
    #[serde(default)]
    flange: Option<String>,
    #[serde(default)]
    tool: PoseSpec,
    #[serde(default)]
    frames: std::collections::BTreeMap<String, PoseSpec>,
    #[serde(default)]
    obstacles: Vec<SolidSpec>,
    #[serde(default)]
    objects: Vec<ObjectSpec>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct ObjectSpec {
    name: String,
    #[serde(rename = "box")]
    size: [f64; 3],
    #[serde(default)]
    pose: PoseSpec,
    mass: f64,
}

/// A scalar for every joint or one per joint.
#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
enum PerJoint {
    All(f64),
    Each(Vec<f64>),
}

impl PerJoint {
    fn values(&self, n: usize, what: &str) -> Result<Vec<f64>> {
        match self {
            PerJoint::All(x) => Ok(vec![*x; n]),
            PerJoint::Each(v) if v.len() == n => Ok(v.clone()),
            PerJoint::Each(v) => {
                bail!("options.{what} has {} values, the robot {n} joints", v.len())
            }
        }
    }
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct OptionsSpec {
    servo_rate: Option<f64>,
    trajectory_divisor: Option<u64>,
    /// `position`, `pd`, `pdg`, `pid`, `ctc`, `ctc-i`.
    servo: Option<String>,
    omega: Option<f64>,
    zeta: Option<f64>,
    max_velocity: Option<PerJoint>,
    max_acceleration: Option<PerJoint>,
    linear_velocity: Option<f64>,
    linear_acceleration: Option<f64>,
    angular_velocity: Option<f64>,
    angular_acceleration: Option<f64>,
    path_tolerance: Option<f64>,
    goal_tolerance: Option<f64>,
    goal_time: Option<f64>,
    max_joint_step: Option<f64>,
    grasp_distance: Option<f64>,
    plan_seed: Option<u64>,
    plan_time_limit: Option<f64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct TargetSpec {
    #[serde(default)]
    q: Option<Vec<f64>>,
    #[serde(default)]
    frame: Option<String>,
    #[serde(default)]
    equation: Option<EquationSpec>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct EquationSpec {
    lhs: Vec<String>,
    rhs: Vec<String>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct SetFrameSpec {
    name: String,
    #[serde(default)]
    relative_to: Option<String>,
    #[serde(default)]
    pose: Option<PoseSpec>,
    #[serde(default)]
    equation: Option<EquationSpec>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum StatementSpec {
    Movej(TargetSpec),
    PlanTo(TargetSpec),
    Movel {
        to: String,
        #[serde(default)]
        deviation: Option<f64>,
    },
    Movec {
        via: String,
        to: String,
    },
    MoveVia {
        through: Vec<String>,
        to: String,
        #[serde(default)]
        max_deviation: Option<f64>,
    },
    Grasp {
        object: String,
    },
    Release {},
    Wait {
        seconds: f64,
    },
    SetFrame(SetFrameSpec),
    Expect {
        object: String,
        at: String,
        tolerance: f64,
    },
}

/// The statement names, as the format spells them.
const OPS: &str = "movej, movel, movec, move_via, plan_to, grasp, release, wait, set_frame, expect";

fn target(spec: TargetSpec) -> Result<Target> {
    match (spec.q, spec.frame, spec.equation) {
        (Some(q), None, None) => {
            if let Some(i) = q.iter().position(|x| !x.is_finite()) {
                bail!("q[{i}] must be finite, got {}", q[i]);
            }
            Ok(Target::Joints(q))
        }
        (None, Some(f), None) => Ok(Target::Frame(f)),
        (None, None, Some(e)) => Ok(Target::Equation { lhs: e.lhs, rhs: e.rhs }),
        _ => bail!("give exactly one of \"q\", \"frame\", \"equation\""),
    }
}

fn check_finite(what: &str, x: f64) -> Result<()> {
    if !x.is_finite() {
        bail!("{what} must be finite, got {x}");
    }
    Ok(())
}

/// Statement `i` of the file, or a one-line error naming it and the field.
fn statement(i: usize, value: serde_json::Value) -> Result<Statement> {
    let op = match &value {
        serde_json::Value::Object(m) if m.len() == 1 => {
            m.keys().next().cloned().unwrap_or_default()
        }
        _ => bail!(
            "statement {i}: must be an object with one key, the statement's name ({OPS}), e.g. {{\"movel\": {{\"to\": \"place\"}}}}"
        ),
    };
    let spec: StatementSpec =
        serde_json::from_value(value).map_err(|e| anyhow::anyhow!("statement {i} ({op}): {e}"))?;
    let named = |r: Result<Statement>| r.with_context(|| format!("statement {i} ({op})"));
    named(match spec {
        StatementSpec::Movej(t) => target(t).map(|target| Statement::MoveJ { target }),
        StatementSpec::PlanTo(t) => target(t).map(|target| Statement::PlanTo { target }),
        StatementSpec::Movel { to, deviation } => {
            if let Some(d) = deviation
                && !(d.is_finite() && d > 0.0)
            {
                bail!("statement {i} (movel): deviation must be positive (m), got {d}");
            }
            Ok(Statement::MoveL { to, deviation })
        }
        StatementSpec::Movec { via, to } => Ok(Statement::MoveC { via, to }),
        StatementSpec::MoveVia { through, to, max_deviation } => {
            if let Some(d) = max_deviation {
                check_finite("max_deviation", d)
                    .with_context(|| format!("statement {i} ({op})"))?;
            }
            Ok(Statement::MoveVia { through, to, max_deviation })
        }
        StatementSpec::Grasp { object } => Ok(Statement::Grasp { object }),
        StatementSpec::Release {} => Ok(Statement::Release),
        StatementSpec::Wait { seconds } => {
            if !(seconds.is_finite() && (0.0..=3600.0).contains(&seconds)) {
                bail!("statement {i} (wait): seconds must be in [0, 3600], got {seconds}");
            }
            Ok(Statement::Wait { seconds })
        }
        StatementSpec::SetFrame(s) => {
            let value = match (s.pose, s.equation) {
                (Some(p), None) => Ok(FrameValue::Pose {
                    relative_to: s.relative_to.unwrap_or_else(|| "world".into()),
                    pose: p.pose("pose")?,
                }),
                (None, Some(e)) if s.relative_to.is_none() => {
                    Ok(FrameValue::Equation { lhs: e.lhs, rhs: e.rhs })
                }
                _ => Err(anyhow::anyhow!(
                    "give \"pose\" (with an optional \"relative_to\") or \"equation\""
                )),
            };
            value.map(|value| Statement::SetFrame { name: s.name, value })
        }
        StatementSpec::Expect { object, at, tolerance } => {
            if !(tolerance.is_finite() && tolerance > 0.0) {
                bail!("statement {i} (expect): tolerance must be positive (m), got {tolerance}");
            }
            Ok(Statement::Expect { object, at, tolerance })
        }
    })
}

/// A program file, read and checked: the robot, its start, the cell, the options, the program.
pub(crate) struct Loaded {
    pub(crate) model: Model,
    pub(crate) start: Vec<f64>,
    pub(crate) cell: Cell,
    pub(crate) options: RunOptions,
    pub(crate) program: Program,
}

/// Reads the program file `path`.
pub(crate) fn load(path: &Path) -> Result<Loaded> {
    let file: ProgramFile = crate::input::read_json(path)?;
    parse(file, &path.display().to_string(), path.parent().unwrap_or(Path::new(".")))
}

/// The program of `text` (the JSON of a program file), named `shown` in errors, files relative
/// to `dir`.
pub(crate) fn load_str(text: &str, shown: &str, dir: &Path) -> Result<Loaded> {
    let file: ProgramFile = serde_json::from_str(text)
        .with_context(|| format!("{shown} does not match the schema of docs/cli.md"))?;
    parse(file, shown, dir)
}

fn parse(file: ProgramFile, shown: &str, dir: &Path) -> Result<Loaded> {
    let shown = shown.to_owned();
    let robot = if dir.join(&file.robot).is_file() {
        dir.join(&file.robot).display().to_string()
    } else {
        file.robot.clone()
    };
    let model = crate::description_cmd::load_robot(&robot, RootJoint::Fixed)
        .with_context(|| format!("{shown}: robot \"{}\"", file.robot))?
        .model;
    let n = model.nv();
    let start = match file.start {
        Some(q) => {
            if q.len() != n {
                bail!("{shown}: start has {} values, {} has {n} joints", q.len(), model.name());
            }
            if let Some(i) = q.iter().position(|x| !x.is_finite()) {
                bail!("{shown}: start[{i}] must be finite, got {}", q[i]);
            }
            q
        }
        None => {
            let mut q = vec![0.0; model.nq()];
            linkwork::kinematics::clamp_to_limits(&model, &mut q);
            q
        }
    };
    let c = file.cell;
    let flange = match c.flange {
        Some(f) => f,
        None => model.description().links.last().map(|l| l.name.clone()).unwrap_or_default(),
    };
    let mut cell = Cell::new(&flange);
    cell.base = c.base.pose(&format!("{shown}: cell.base"))?;
    cell.tool = c.tool.pose(&format!("{shown}: cell.tool"))?;
    for (name, p) in &c.frames {
        cell.frames.push((name.clone(), p.pose(&format!("{shown}: cell.frames.{name}"))?));
    }
    for (i, o) in c.obstacles.into_iter().enumerate() {
        cell.obstacles
            .push(o.solid(i, dir).with_context(|| format!("{shown}: cell.obstacles[{i}]"))?);
    }
    for (i, o) in c.objects.into_iter().enumerate() {
        let what = format!("{shown}: cell.objects[{i}] (\"{}\")", o.name);
        if !(o.mass.is_finite() && o.mass > 0.0 && o.mass <= 1e5) {
            bail!("{what}: mass must be in (0, 1e5] kg, got {}", crate::format::short(o.mass));
        }
        if o.size.iter().any(|s| !(s.is_finite() && *s > 0.0 && *s <= 100.0)) {
            bail!("{what}: box edges must be in (0, 100] m, got {:?}", o.size);
        }
        if cell.objects.iter().any(|p: &CellObject| p.name == o.name) {
            bail!("{what}: a second object of that name");
        }
        cell.objects.push(CellObject {
            name: o.name,
            size: o.size,
            pose: o.pose.pose(&what)?,
            mass: o.mass,
        });
    }
    let options = run_options(&file.options, n).with_context(|| format!("{shown}: options"))?;
    if file.program.is_empty() {
        bail!("{shown}: the program has no statements");
    }
    let mut program = Program::default();
    for (i, v) in file.program.into_iter().enumerate() {
        program.statements.push(statement(i, v).with_context(|| shown.clone())?);
    }
    Ok(Loaded { model, start, cell, options, program })
}

fn run_options(o: &OptionsSpec, n: usize) -> Result<RunOptions> {
    let mut r = RunOptions::new(n);
    let positive = |what: &str, x: Option<f64>, into: &mut f64| -> Result<()> {
        if let Some(x) = x {
            if !(x.is_finite() && x > 0.0) {
                bail!("{what} must be positive and finite, got {x}");
            }
            *into = x;
        }
        Ok(())
    };
    positive("servo_rate", o.servo_rate, &mut r.servo_rate)?;
    if !(1.0..=1e5).contains(&r.servo_rate) {
        bail!("servo_rate must be in [1, 1e5] Hz, got {}", crate::format::short(r.servo_rate));
    }
    if let Some(d) = o.trajectory_divisor {
        if !(1..=10_000).contains(&d) {
            bail!("trajectory_divisor must be in 1 … 10000, got {d}");
        }
        r.trajectory_divisor = d;
    }
    positive("linear_velocity", o.linear_velocity, &mut r.cartesian.linear_velocity)?;
    positive("linear_acceleration", o.linear_acceleration, &mut r.cartesian.linear_acceleration)?;
    positive("angular_velocity", o.angular_velocity, &mut r.cartesian.angular_velocity)?;
    positive(
        "angular_acceleration",
        o.angular_acceleration,
        &mut r.cartesian.angular_acceleration,
    )?;
    positive("path_tolerance", o.path_tolerance, &mut r.path_tolerance)?;
    positive("goal_tolerance", o.goal_tolerance, &mut r.goal_tolerance)?;
    positive("goal_time", o.goal_time, &mut r.goal_time)?;
    positive("max_joint_step", o.max_joint_step, &mut r.max_joint_step)?;
    positive("grasp_distance", o.grasp_distance, &mut r.grasp_distance)?;
    positive("plan_time_limit", o.plan_time_limit, &mut r.plan_time_limit)?;
    if r.goal_time > 3600.0 || r.plan_time_limit > 3600.0 {
        bail!("goal_time and plan_time_limit must be at most 3600 s");
    }
    if let Some(s) = o.plan_seed {
        r.plan_seed = s;
    }
    for (what, spec, into) in [
        ("max_velocity", &o.max_velocity, &mut r.max_velocity),
        ("max_acceleration", &o.max_acceleration, &mut r.max_acceleration),
    ] {
        if let Some(spec) = spec {
            let v = spec.values(n, what)?;
            if let Some(i) = v.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
                bail!("{what}[{i}] must be positive and finite, got {}", v[i]);
            }
            *into = v;
        }
    }
    let (omega, zeta) = (o.omega.unwrap_or(30.0), o.zeta.unwrap_or(1.0));
    crate::tracking::check_rates(r.servo_rate, omega, zeta)?;
    r.servo = match o.servo.as_deref() {
        None | Some("ctc") => servo_law(Law::Ctc, omega, zeta),
        Some("position") => Servo::Position,
        Some("pd") => servo_law(Law::Pd, omega, zeta),
        Some("pdg") => servo_law(Law::Pdg, omega, zeta),
        Some("pid") => servo_law(Law::Pid, omega, zeta),
        Some("ctc-i") => servo_law(Law::CtcI, omega, zeta),
        Some(other) => {
            bail!("servo must be one of position, pd, pdg, pid, ctc, ctc-i; got \"{other}\"")
        }
    };
    Ok(r)
}

fn servo_law(law: Law, omega: f64, zeta: f64) -> Servo {
    let gains: JointGains = crate::tracking::gains(law, omega, zeta);
    Servo::Effort(law.law(), gains)
}

/// The rapier world of `cell`: obstacles fixed, objects free, no ground (the arm is bolted).
pub(crate) fn rapier_system(model: &Model, cell: &Cell, start: &[f64]) -> Result<RapierSystem> {
    let mut builder = RapierSystem::builder(model.clone())
        .base_pose(cell.base)
        .robot_collisions(false, Surface::default())
        .solver_iterations(16);
    for (name, solid, pose) in &cell.obstacles {
        let shape = match solid {
            Solid::Box { size } => Shape::Box { size: *size },
            Solid::Sphere { radius } => Shape::Sphere { radius: *radius },
            Solid::Cylinder { radius, length } => {
                Shape::Cylinder { radius: *radius, length: *length }
            }
            Solid::Capsule { radius, length } => {
                Shape::Capsule { radius: *radius, length: *length }
            }
            Solid::Convex { points } => Shape::ConvexHull { points: points.clone() },
        };
        builder = builder.object(SceneObject::fixed(name.clone(), shape, *pose));
    }
    for o in &cell.objects {
        let mut object =
            SceneObject::free(o.name.clone(), Shape::Box { size: o.size }, o.pose, o.mass);
        object.surface = Surface::default();
        builder = builder.object(object);
    }
    let mut sim = builder.build()?;
    sim.set_joint_state(start, &vec![0.0; start.len()])?;
    Ok(sim)
}

/// Runs `loaded` on `backend`, recording every `record_every` ticks (0: none). Returns the
/// report and the error that stopped the program, if one did.
pub(crate) fn execute(
    loaded: &Loaded,
    backend: Backend,
    record_every: u64,
) -> Result<(ProgramReport, Option<String>)> {
    let mut options = loaded.options.clone();
    options.record_every = record_every;
    let n = loaded.start.len();
    match backend {
        Backend::Mock => {
            // The mock mirrors position commands: whatever the program's servo, it runs the
            // position servo.
            options.servo = Servo::Position;
            let mut mock = MockSystem::for_model(&loaded.model)?;
            for (k, q) in loaded.start.iter().enumerate() {
                mock.set_joint(k, *q, 0.0)?;
            }
            go(loaded, mock, options)
        }
        Backend::Dynamics => {
            if options.servo == Servo::Position {
                bail!(
                    "the dynamics plant takes efforts: choose an effort servo (pd, pdg, pid, ctc, ctc-i)"
                );
            }
            let mut plant =
                DynamicsSystem::new(loaded.model.clone())?.with_integrator(Integrator::Rk4, 1)?;
            plant.set_state(&loaded.start, &vec![0.0; n])?;
            go(loaded, plant, options)
        }
        Backend::Rapier => {
            let sim = rapier_system(&loaded.model, &loaded.cell, &loaded.start)?;
            go(loaded, sim, options)
        }
    }
}

fn go<S: System>(
    loaded: &Loaded,
    system: S,
    options: RunOptions,
) -> Result<(ProgramReport, Option<String>)> {
    let mut runner = Runner::new(loaded.model.clone(), system, loaded.cell.clone(), options)?;
    match runner.run(&loaded.program) {
        Ok(report) => Ok((report, None)),
        Err(e) => {
            // The robot holds where it stopped: half a second of it, then the report.
            runner.hold(0.5).ok();
            Ok((runner.report(), Some(e.to_string())))
        }
    }
}

#[derive(Serialize)]
struct StatementJson {
    index: usize,
    op: &'static str,
    planning_time: f64,
    start: f64,
    end: f64,
    motion_time: f64,
    rms_error: f64,
    max_error: f64,
    peak_effort: Vec<f64>,
    deviation: f64,
    planner_samples: Option<usize>,
    path_length: Option<f64>,
}

#[derive(Serialize)]
struct ObjectJson {
    name: String,
    pose: PoseJson,
    held: bool,
    simulated: bool,
}

#[derive(Serialize)]
struct RunJson<'a> {
    robot: &'a str,
    backend: &'static str,
    joints: &'a [String],
    completed: bool,
    stopped: Option<&'a str>,
    statements: Vec<StatementJson>,
    ticks: u64,
    trajectory_updates: u64,
    duration: f64,
    motion_time: f64,
    planning_time: f64,
    rms_error: f64,
    max_error: f64,
    peak_effort: &'a [f64],
    objects: Vec<ObjectJson>,
}

pub(crate) fn run(args: &RunArgs, out: &mut dyn Write) -> Result<()> {
    let loaded = load(&args.program)?;
    let every = if args.record.is_some() { 16 } else { 0 };
    let (report, stopped) = execute(&loaded, args.backend, every)
        .with_context(|| args.program.display().to_string())?;
    if let Some(path) = &args.record {
        write_record(path, &report, &loaded.cell)?;
    }
    if args.json {
        let json = RunJson {
            robot: loaded.model.name(),
            backend: args.backend.name(),
            joints: &report.joints,
            completed: stopped.is_none(),
            stopped: stopped.as_deref(),
            statements: report
                .statements
                .iter()
                .map(|s| StatementJson {
                    index: s.index,
                    op: s.op,
                    planning_time: s.planning_time,
                    start: s.start,
                    end: s.end,
                    motion_time: s.motion_time,
                    rms_error: s.rms_error,
                    max_error: s.max_error,
                    peak_effort: s.peak_effort.clone(),
                    deviation: s.deviation,
                    planner_samples: s.planned.map(|p| p.0),
                    path_length: s.planned.map(|p| p.1),
                })
                .collect(),
            ticks: report.ticks,
            trajectory_updates: report.trajectory_updates,
            duration: report.duration,
            motion_time: report.motion_time,
            planning_time: report.planning_time,
            rms_error: report.rms_error,
            max_error: report.max_error,
            peak_effort: &report.peak_effort,
            objects: report
                .objects
                .iter()
                .map(|o| ObjectJson {
                    name: o.name.clone(),
                    pose: pose_json(&o.pose),
                    held: o.held,
                    simulated: o.simulated,
                })
                .collect(),
        };
        writeln!(out, "{}", serde_json::to_string_pretty(&json)?)?;
    } else {
        write_text(out, &loaded, args.backend, &report)?;
    }
    match stopped {
        Some(e) => bail!("{}: {e}", args.program.display()),
        None => Ok(()),
    }
}

/// The text report: a line per statement, the sums, the objects.
pub(crate) fn write_text(
    out: &mut dyn Write,
    loaded: &Loaded,
    backend: Backend,
    report: &ProgramReport,
) -> Result<()> {
    writeln!(
        out,
        "{} statements on {} ({}), servo {} Hz, trajectory level every {} ticks:",
        loaded.program.statements.len(),
        loaded.model.name(),
        backend.name(),
        loaded.options.servo_rate,
        loaded.options.trajectory_divisor
    )?;
    for s in &report.statements {
        let mut line = format!("  {:>2} {:<9} ends at {:>7.3} s", s.index, s.op, s.end);
        if s.motion_time > 0.0 {
            line += &format!(
                ", moves {:.3} s (computed in {:.1} ms), tracking RMS {:.2e} max {:.2e}",
                s.motion_time,
                1e3 * s.planning_time,
                s.rms_error,
                s.max_error
            );
        }
        if s.deviation > 0.0 {
            line += &format!(", ≤ {:.1e} m off the path", s.deviation);
        }
        if let Some((samples, length)) = s.planned {
            line += &format!(", planned: {samples} samples, length {length:.3}");
        }
        writeln!(out, "{line}")?;
    }
    let peak: Vec<String> = report.peak_effort.iter().map(|t| format!("{t:.1}")).collect();
    writeln!(
        out,
        "{:.3} s in all ({} ticks, {} trajectory updates), moving {:.3} s, computing {:.1} ms; tracking RMS {:.2e}, max {:.2e}; peak |τ| [{}]",
        report.duration,
        report.ticks,
        report.trajectory_updates,
        report.motion_time,
        1e3 * report.planning_time,
        report.rms_error,
        report.max_error,
        peak.join(", ")
    )?;
    for o in &report.objects {
        let p = o.pose.translation;
        writeln!(
            out,
            "  {} at [{:.4}, {:.4}, {:.4}]{}{}",
            o.name,
            p.x,
            p.y,
            p.z,
            if o.held { ", held" } else { "" },
            if o.simulated { " (simulated)" } else { " (carried by the runner)" }
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// examples/programs/pick_place.json is linkwork-planning's `pick_and_place()`: the same
    /// statements, frames, obstacles and object.
    #[test]
    fn the_example_program_is_the_libraries_sample() {
        let loaded = load(Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/programs/pick_place.json"
        )))
        .unwrap();
        let (cell, program) = linkwork::planning::program::pick_and_place();
        let ops = |p: &Program| p.statements.iter().map(Statement::op).collect::<Vec<_>>();
        assert_eq!(ops(&loaded.program), ops(&program));
        assert_eq!(loaded.program.statements.len(), 14);
        assert_eq!(loaded.cell.objects.len(), cell.objects.len());
        assert_eq!(loaded.cell.objects[0].size, cell.objects[0].size);
        assert_eq!(loaded.cell.objects[0].mass, cell.objects[0].mass);
        let names = |c: &Cell| c.obstacles.iter().map(|o| o.0.clone()).collect::<Vec<_>>();
        assert_eq!(names(&loaded.cell), names(&cell));
        for ((_, a, pa), (_, b, pb)) in loaded.cell.obstacles.iter().zip(&cell.obstacles) {
            assert_eq!(a, b);
            assert!(pa.distance(pb).0 < 1e-12);
        }
        for (name, pose) in &cell.frames {
            let (_, got) = loaded.cell.frames.iter().find(|f| &f.0 == name).unwrap();
            let (dp, dr) = got.distance(pose);
            assert!(dp < 1e-12 && dr < 1e-12, "frame {name}");
        }
        for (a, b) in loaded.program.statements.iter().zip(&program.statements) {
            if let (Statement::SetFrame { name: n, .. }, Statement::SetFrame { name: m, .. }) =
                (a, b)
            {
                assert_eq!(n, m);
            } else {
                assert_eq!(a, b);
            }
        }
    }
}
