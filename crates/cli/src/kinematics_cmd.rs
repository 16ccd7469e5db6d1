//! `linkwork fk` and `linkwork ik`: forward and inverse kinematics from the shell, one
//! configuration or target on the command line or many from a JSON file.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::{ArgGroup, Args, ValueEnum};
use linkwork::description::{JointOrder, Model, RootJoint};
use linkwork::geometry::nalgebra::Matrix6xX;
use linkwork::geometry::{Matrix4, Pose, Rpy, quaternion};
use linkwork::kinematics::analytic::ClosedForm;
use linkwork::kinematics::ik::{IkOptions, IkSolver, Search};
use linkwork::kinematics::{Data, Reference, compute_frame_jacobian, forward_kinematics_frames};
use serde::{Deserialize, Serialize};

use crate::description_cmd::{load_robot, load_spec};
use crate::format;
use crate::input::read_json;
use crate::stream::JsonList;

/// Which Jacobian `linkwork fk --jacobian` prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum JacobianRef {
    /// At the frame origin, world axes (RTB `jacob0`, Pinocchio `LOCAL_WORLD_ALIGNED`).
    World,
    /// At the frame origin, frame axes (RTB `jacobe`, Pinocchio `LOCAL`).
    Local,
    /// At the world origin, world axes (Pinocchio `WORLD`).
    Spatial,
}

impl JacobianRef {
    fn reference(self) -> Reference {
        match self {
            JacobianRef::World => Reference::LocalWorldAligned,
            JacobianRef::Local => Reference::Local,
            JacobianRef::Spatial => Reference::World,
        }
    }

    fn name(self) -> &'static str {
        match self {
            JacobianRef::World => "world",
            JacobianRef::Local => "local",
            JacobianRef::Spatial => "spatial",
        }
    }
}

#[derive(Args, Debug)]
pub(crate) struct FkArgs {
    /// A URDF file, a DH table (.json), or a built-in robot name.
    robot: String,
    /// Joint values (rad, m), one per joint in the model's order (see `linkwork info ROBOT`).
    #[arg(long, num_args = 1.., allow_negative_numbers = true, required_unless_present = "input", conflicts_with = "input")]
    q: Option<Vec<f64>>,
    /// Report this frame only (default: every frame).
    #[arg(long)]
    frame: Option<String>,
    /// Also print the frame's Jacobian in this reference (needs --frame).
    #[arg(long, value_enum, requires = "frame")]
    jacobian: Option<JacobianRef>,
    /// Many configurations from a JSON file (schema in docs/cli.md).
    #[arg(long)]
    input: Option<PathBuf>,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// Which inverse-kinematics solver `linkwork ik` uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum SolverChoice {
    /// The closed form where the robot has one, else the numerical solver.
    Auto,
    /// The closed form (spherical-wrist and UR-type arms with a DH table).
    Analytic,
    /// Levenberg-Marquardt with random restarts.
    Numeric,
}

#[derive(Args, Debug)]
#[command(group(ArgGroup::new("target").required(true).args(["pose", "xyz_rpy", "input"])))]
pub(crate) struct IkArgs {
    /// A URDF file, a DH table (.json), or a built-in robot name.
    robot: String,
    /// The frame to place.
    #[arg(long)]
    frame: String,
    /// Target pose of the frame in the world: the 4×4 matrix row by row (m).
    #[arg(long, num_args = 16, value_name = "M", allow_negative_numbers = true)]
    pose: Option<Vec<f64>>,
    /// Target position (m) and roll, pitch, yaw (rad, URDF convention).
    #[arg(long = "xyz-rpy", num_args = 6, value_names = ["X", "Y", "Z", "R", "P", "YAW"], allow_negative_numbers = true)]
    xyz_rpy: Option<Vec<f64>>,
    /// Start of the numerical solver and reference of "nearest" (default: the neutral
    /// configuration brought into the limits).
    #[arg(long, num_args = 1.., allow_negative_numbers = true)]
    seed: Option<Vec<f64>>,
    /// Every solution: the 8 closed-form branches, or the distinct solutions found.
    #[arg(long)]
    all: bool,
    /// The solver.
    #[arg(long, value_enum, default_value_t = SolverChoice::Auto)]
    solver: SolverChoice,
    /// Reach the position only (numerical solver).
    #[arg(long)]
    position_only: bool,
    /// Many targets from a JSON file (schema in docs/cli.md).
    #[arg(long)]
    input: Option<PathBuf>,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct FramePose {
    name: String,
    matrix: Vec<Vec<f64>>,
    xyz: [f64; 3],
    rpy: [f64; 3],
    quaternion_xyzw: [f64; 4],
}

fn frame_pose_out(name: &str, x: &Pose) -> FramePose {
    let rpy = Rpy::from_rotation(&x.rotation).angles;
    FramePose {
        name: name.to_owned(),
        matrix: format::matrix4_rows(&x.to_matrix4()),
        xyz: [x.translation.x, x.translation.y, x.translation.z],
        rpy: [rpy.roll, rpy.pitch, rpy.yaw],
        quaternion_xyzw: quaternion::quaternion_to_xyzw(&quaternion::quaternion_from_rotation(
            &x.rotation,
        )),
    }
}

#[derive(Serialize)]
struct JacobianOut {
    frame: String,
    reference: &'static str,
    rows: Vec<Vec<f64>>,
}

#[derive(Serialize)]
struct FkResult {
    q: Vec<f64>,
    frames: Vec<FramePose>,
    #[serde(skip_serializing_if = "Option::is_none")]
    jacobian: Option<JacobianOut>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FkInput {
    joint_names: Option<Vec<String>>,
    configurations: Vec<Vec<f64>>,
}

fn fk_one(
    model: &Model,
    data: &mut Data,
    order: &JointOrder,
    args: &FkArgs,
    q: Vec<f64>,
) -> Result<FkResult> {
    forward_kinematics_frames(model, data, &q);
    let frames = match &args.frame {
        Some(name) => {
            let f = model.frame_index(name)?;
            vec![frame_pose_out(name, &data.frame_in_world[f])]
        }
        None => model
            .frames()
            .iter()
            .zip(&data.frame_in_world)
            .map(|(f, x)| frame_pose_out(&f.name, x))
            .collect(),
    };
    let jacobian = match (args.jacobian, &args.frame) {
        (Some(reference), Some(name)) => {
            let f = model.frame_index(name)?;
            let mut j = Matrix6xX::zeros(model.nv());
            compute_frame_jacobian(model, data, &q, f, reference.reference(), &mut j);
            // Columns in the caller's joint order.
            let rows = (0..6)
                .map(|r| (0..order.len()).map(|k| j[(r, order.v_index(k))]).collect())
                .collect();
            Some(JacobianOut { frame: name.clone(), reference: reference.name(), rows })
        }
        _ => None,
    };
    Ok(FkResult { q: order.values_of(&q), frames, jacobian })
}

pub(crate) fn fk(args: &FkArgs, out: &mut dyn Write) -> Result<()> {
    let model = load_robot(&args.robot, RootJoint::Fixed)?.model;
    let mut data = Data::new(&model);
    if let Some(name) = &args.frame {
        model.frame_index(name)?;
    }
    let Some(path) = &args.input else {
        let Some(values) = &args.q else { bail!("give --q or --input") };
        let order = JointOrder::new(&model, None)?;
        let q = order.q(&model, values, "--q")?;
        let r = fk_one(&model, &mut data, &order, args, q)?;
        if args.json {
            let mut v = serde_json::to_value(&r)?;
            v["robot"] = model.name().into();
            v["joint_names"] = serde_json::to_value(order.joint_names())?;
            writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
            return Ok(());
        }
        return write_fk_text(out, &model, &order, args, &r);
    };
    let input: FkInput = read_json(path)?;
    let order = JointOrder::new(&model, input.joint_names.as_deref())?;
    let what = |k: usize| format!("configurations[{k}]");
    // Every configuration is checked before anything is written, so that a bad one leaves no
    // partial output; the results are then written one at a time (memory of one result).
    for (k, values) in input.configurations.iter().enumerate() {
        order.q(&model, values, &what(k))?;
    }
    if args.json {
        let head = vec![
            ("robot", model.name().into()),
            ("joint_names", serde_json::to_value(order.joint_names())?),
        ];
        let mut list = JsonList::begin(out, head, "results")?;
        for (k, values) in input.configurations.iter().enumerate() {
            let q = order.q(&model, values, &what(k))?;
            list.push(&fk_one(&model, &mut data, &order, args, q)?)?;
        }
        return list.finish();
    }
    for (k, values) in input.configurations.iter().enumerate() {
        let q = order.q(&model, values, &what(k))?;
        let r = fk_one(&model, &mut data, &order, args, q)?;
        write_fk_text(out, &model, &order, args, &r)?;
    }
    Ok(())
}

fn write_fk_text(
    out: &mut dyn Write,
    model: &Model,
    order: &JointOrder,
    args: &FkArgs,
    r: &FkResult,
) -> Result<()> {
    writeln!(
        out,
        "{} at q = {} (rad, m; joints {})",
        model.name(),
        format::vector(&r.q, 4),
        order.joint_names().join(", ")
    )?;
    let width = r.frames.iter().map(|f| f.name.len()).max().unwrap_or(5).max(5);
    writeln!(out, "  {:<width$}  {:<30}  rpy (rad)", "frame", "xyz (m)")?;
    for f in &r.frames {
        writeln!(
            out,
            "  {:<width$}  {:<30}  {}",
            f.name,
            format::vector(&f.xyz, 4),
            format::vector(&f.rpy, 4)
        )?;
    }
    if r.frames.len() == 1 {
        writeln!(out, "  T =\n{}", format::rows(&r.frames[0].matrix, 6, 4))?;
    }
    if let Some(j) = &r.jacobian {
        writeln!(
            out,
            "  Jacobian of {} ({}), rows vx vy vz ωx ωy ωz:",
            j.frame,
            describe(args.jacobian)
        )?;
        writeln!(out, "{}", format::rows(&j.rows, 6, 4))?;
    }
    Ok(())
}

fn describe(r: Option<JacobianRef>) -> &'static str {
    match r {
        Some(JacobianRef::World) => "at the frame origin, world axes",
        Some(JacobianRef::Local) => "at the frame origin, frame axes",
        Some(JacobianRef::Spatial) => "at the world origin, world axes",
        None => "",
    }
}

/// A target pose from 16 row-major numbers or xyz + rpy.
fn target_of(pose: Option<&[f64]>, xyz_rpy: Option<&[f64]>, what: &str) -> Result<Pose> {
    match (pose, xyz_rpy) {
        (Some(m), None) => {
            if m.len() != 16 {
                bail!("{what}: a pose has 16 numbers (4×4 row by row), got {}", m.len());
            }
            let m = Matrix4::from_row_slice(m);
            Ok(Pose::from_matrix4(&m)
                .with_context(|| format!("{what}: not a homogeneous transform"))?)
        }
        (None, Some(v)) => {
            if v.len() != 6 {
                bail!("{what}: xyz_rpy has 6 numbers, got {}", v.len());
            }
            Ok(Pose::from_xyz_rpy([v[0], v[1], v[2]], [v[3], v[4], v[5]])
                .with_context(|| what.to_owned())?)
        }
        _ => bail!("{what}: give exactly one of a pose and xyz_rpy"),
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct IkTargetIn {
    pose: Option<Vec<Vec<f64>>>,
    xyz_rpy: Option<Vec<f64>>,
    seed: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct IkInput {
    joint_names: Option<Vec<String>>,
    targets: Vec<IkTargetIn>,
}

#[derive(Serialize)]
struct SolutionOut {
    q: Vec<f64>,
    position_error: f64,
    orientation_error: f64,
    within_limits: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    configuration: Option<FlagsOut>,
}

#[derive(Serialize)]
struct FlagsOut {
    arm: &'static str,
    elbow: &'static str,
    wrist: &'static str,
    wrist_singular: bool,
    shoulder_singular: bool,
}

#[derive(Serialize)]
struct IkResult {
    status: &'static str,
    solver: &'static str,
    solutions: Vec<SolutionOut>,
    #[serde(skip_serializing_if = "Option::is_none")]
    iterations: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    restarts: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    message: Option<String>,
}

struct Solvers {
    closed_form: Option<ClosedForm>,
    numeric: IkSolver,
    data: Data,
}

fn errors(model: &Model, data: &mut Data, frame: usize, q: &[f64], target: &Pose) -> (f64, f64) {
    forward_kinematics_frames(model, data, q);
    data.frame_in_world[frame].distance(target)
}

fn solve_target(
    model: &Model,
    order: &JointOrder,
    solvers: &mut Solvers,
    args: &IkArgs,
    frame: usize,
    target: &Pose,
    seed: &[f64],
) -> Result<IkResult> {
    if let Some(cf) = &solvers.closed_form {
        let sols = match cf.solve(target) {
            Ok(s) => s,
            Err(e) => {
                return Ok(IkResult {
                    status: "unreachable",
                    solver: "analytic",
                    solutions: Vec::new(),
                    iterations: None,
                    restarts: None,
                    message: Some(e.to_string()),
                });
            }
        };
        let seed6: [f64; 6] = core::array::from_fn(|i| seed[i]);
        let list: Vec<_> = if args.all {
            sols.as_slice().to_vec()
        } else {
            // The solution nearest to the seed among those within the limits (none if none is).
            cf.nearest(target, &seed6, true).into_iter().collect()
        };
        let side = |v: i8, pos: &'static str, neg: &'static str| if v > 0 { pos } else { neg };
        let solutions: Vec<SolutionOut> = list
            .iter()
            .map(|s| {
                let (position_error, orientation_error) =
                    errors(model, &mut solvers.data, frame, &s.q, target);
                SolutionOut {
                    q: order.values_of(&s.q),
                    position_error,
                    orientation_error,
                    within_limits: s.within_limits,
                    configuration: Some(FlagsOut {
                        arm: side(s.config.arm, "right", "left"),
                        elbow: side(s.config.elbow, "above", "below"),
                        wrist: side(s.config.wrist, "down", "up"),
                        wrist_singular: s.wrist_singular,
                        shoulder_singular: s.shoulder_singular,
                    }),
                }
            })
            .collect();
        let solved = solutions.iter().any(|s| s.within_limits);
        let message =
            (!solved).then(|| "every closed-form solution violates a joint limit".to_owned());
        return Ok(IkResult {
            status: if solved { "solved" } else { "unreachable" },
            solver: "analytic",
            solutions,
            iterations: None,
            restarts: None,
            message,
        });
    }
    let report = match solvers.numeric.solve(model, frame, target, seed) {
        Ok(report) => report,
        Err(linkwork::kinematics::Error::Unreachable { reason }) => {
            return Ok(IkResult {
                status: "unreachable",
                solver: "numeric",
                solutions: Vec::new(),
                iterations: Some(0),
                restarts: Some(0),
                message: Some(format!("unreachable: {reason}")),
            });
        }
        Err(e) => return Err(e.into()),
    };
    let mut solutions = Vec::new();
    let found: Vec<Vec<f64>> = if report.converged && args.all {
        solvers.numeric.solutions().map(<[f64]>::to_vec).collect()
    } else {
        vec![solvers.numeric.solution().to_vec()]
    };
    for q in found {
        let (position_error, orientation_error) = (report.position_error, report.orientation_error);
        let (position_error, orientation_error) = if args.all {
            let (p, o) = errors(model, &mut solvers.data, frame, &q, target);
            if args.position_only { (p, 0.0) } else { (p, o) }
        } else {
            (position_error, orientation_error)
        };
        solutions.push(SolutionOut {
            within_limits: model.within_limits(&q),
            q: order.values_of(&q),
            position_error,
            orientation_error,
            configuration: None,
        });
    }
    let message = (!report.converged).then(|| {
        format!(
            "not converged: best position error {:.3e} m, orientation error {:.3e} rad",
            report.position_error, report.orientation_error
        )
    });
    Ok(IkResult {
        status: if report.converged { "solved" } else { "not_converged" },
        solver: "numeric",
        solutions,
        iterations: Some(report.iterations),
        restarts: Some(report.restarts),
        message,
    })
}

/// `Ok(false)` when some target has no solution (the results are printed all the same).
pub(crate) fn ik(args: &IkArgs, out: &mut dyn Write) -> Result<bool> {
    let spec = load_spec(&args.robot, RootJoint::Fixed)?;
    let model = spec.loaded.model;
    let frame = model.frame_index(&args.frame)?;
    let input: Option<IkInput> = args.input.as_deref().map(read_json).transpose()?;
    let order = JointOrder::new(&model, input.as_ref().and_then(|i| i.joint_names.as_deref()))?;
    let closed_form = match args.solver {
        SolverChoice::Numeric => None,
        _ if args.position_only => {
            if args.solver == SolverChoice::Analytic {
                bail!("--position-only needs the numerical solver");
            }
            None
        }
        choice => {
            let found = ClosedForm::find(&model, spec.dh_table.as_ref(), frame)
                .map_err(anyhow::Error::from);
            match (found, choice) {
                (Ok(cf), _) => Some(cf),
                (Err(e), SolverChoice::Analytic) => return Err(e.context("--solver analytic")),
                (Err(_), _) => None,
            }
        }
    };
    let mut options = IkOptions::default();
    if args.position_only {
        options = options.position_only();
    }
    if args.all {
        options.search = Search::All { max_solutions: 16 };
        options.max_attempts = 200;
    }
    let mut solvers =
        Solvers { closed_form, numeric: IkSolver::new(&model, options)?, data: Data::new(&model) };
    let default_seed = || {
        let mut q = model.neutral();
        linkwork::kinematics::ik::project_into_limits(&model, &mut q);
        q
    };
    let seed_of = |values: Option<&Vec<f64>>, what: &str| -> Result<Vec<f64>> {
        match values {
            Some(v) => Ok(order.q(&model, v, what)?),
            None => Ok(default_seed()),
        }
    };
    let Some(input) = &input else {
        let target = target_of(args.pose.as_deref(), args.xyz_rpy.as_deref(), "the target")?;
        let seed = seed_of(args.seed.as_ref(), "--seed")?;
        let r = solve_target(&model, &order, &mut solvers, args, frame, &target, &seed)?;
        if args.json {
            let mut v = serde_json::to_value(&r)?;
            v["robot"] = model.name().into();
            v["frame"] = args.frame.clone().into();
            v["joint_names"] = serde_json::to_value(order.joint_names())?;
            writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
        } else {
            write_ik_text(out, &order, None, &r)?;
        }
        return Ok(r.status == "solved");
    };
    // Every target and seed is checked before anything is written; the results are then written
    // one at a time (memory of one result).
    let mut problems: Vec<(Pose, Vec<f64>)> = Vec::with_capacity(input.targets.len());
    for (k, t) in input.targets.iter().enumerate() {
        let what = format!("targets[{k}]");
        if t.pose.as_ref().is_some_and(|rows| rows.len() != 4 || rows.iter().any(|r| r.len() != 4))
        {
            bail!("{what}.pose must be 4 rows of 4 numbers");
        }
        let flat: Option<Vec<f64>> =
            t.pose.as_ref().map(|rows| rows.iter().flatten().copied().collect());
        let target = target_of(flat.as_deref(), t.xyz_rpy.as_deref(), &what)?;
        let seed = seed_of(t.seed.as_ref().or(args.seed.as_ref()), &format!("{what}.seed"))?;
        problems.push((target, seed));
    }
    let mut all_solved = true;
    if args.json {
        let head = vec![
            ("robot", model.name().into()),
            ("frame", args.frame.clone().into()),
            ("joint_names", serde_json::to_value(order.joint_names())?),
        ];
        let mut list = JsonList::begin(out, head, "results")?;
        for (target, seed) in &problems {
            let r = solve_target(&model, &order, &mut solvers, args, frame, target, seed)?;
            all_solved &= r.status == "solved";
            list.push(&r)?;
        }
        list.finish()?;
        return Ok(all_solved);
    }
    let numbered = problems.len() > 1;
    for (k, (target, seed)) in problems.iter().enumerate() {
        let r = solve_target(&model, &order, &mut solvers, args, frame, target, seed)?;
        all_solved &= r.status == "solved";
        write_ik_text(out, &order, numbered.then_some(k), &r)?;
    }
    Ok(all_solved)
}

/// One target's result as text; `k` numbers it in a batch of several.
fn write_ik_text(
    out: &mut dyn Write,
    order: &JointOrder,
    k: Option<usize>,
    r: &IkResult,
) -> Result<()> {
    let head = k.map_or(String::new(), |k| format!("target {k}: "));
    let how = match (r.solver, r.iterations, r.restarts) {
        ("numeric", Some(i), Some(n)) => format!("numeric, {i} iterations, {n} restarts"),
        _ => "closed form".to_owned(),
    };
    writeln!(
        out,
        "{head}{} ({how}) — {} solution(s); joints {}",
        r.status.replace('_', " "),
        r.solutions.len(),
        order.joint_names().join(", ")
    )?;
    for s in &r.solutions {
        let flags = s
            .configuration
            .as_ref()
            .map_or(String::new(), |c| format!("{:<5} {:<5} {:<4} ", c.arm, c.elbow, c.wrist));
        writeln!(
            out,
            "  {flags}q = {}  errors {:.1e} m, {:.1e} rad{}",
            format::vector(&s.q, 4),
            s.position_error,
            s.orientation_error,
            if s.within_limits { "" } else { "  (outside the limits)" }
        )?;
    }
    if let Some(m) = &r.message {
        writeln!(out, "  {m}")?;
    }
    Ok(())
}
