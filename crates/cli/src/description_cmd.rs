//! `linkwork info` and `linkwork urdf …`: robot descriptions from the shell.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use linkwork::description::dh::DhTable;
use linkwork::description::urdf::{self, Loaded, UrdfOptions};
use linkwork::description::{JointKind, Model, Problem, RootJoint, Warning, WarningKind, robots};
use serde::Serialize;

/// How a robot file is read: strictness and where meshes are searched.
#[derive(Args, Debug, Default)]
pub(crate) struct ReadArgs {
    /// Warnings are errors: refuse a file with any warning, naming its line and element.
    #[arg(long)]
    strict: bool,
    /// A directory searched for `package://PKG/...` meshes: DIR/PKG/... or, when DIR is named
    /// PKG, DIR/... (repeatable; ROS_PACKAGE_PATH and AMENT_PREFIX_PATH are searched too, then
    /// the URDF's directory and its ancestors).
    #[arg(long = "package-path", value_name = "DIR")]
    package_paths: Vec<PathBuf>,
}

impl ReadArgs {
    /// The URDF options for `root`: these roots first, then the ROS environment's.
    fn options(&self, root: RootJoint) -> Result<UrdfOptions> {
        let mut package_roots = self.package_paths.clone();
        let split = |var: &str| {
            std::env::var_os(var)
                .map(|v| std::env::split_paths(&v).collect::<Vec<_>>())
                .unwrap_or_default()
        };
        package_roots.extend(split("ROS_PACKAGE_PATH"));
        package_roots.extend(split("AMENT_PREFIX_PATH").into_iter().map(|p| p.join("share")));
        Ok(UrdfOptions {
            root,
            package_roots,
            strict: self.strict,
            max_file_bytes: Some(crate::input::max_input_bytes()?),
        })
    }
}

#[derive(Args, Debug)]
pub(crate) struct InfoArgs {
    /// A URDF file, a DH table (.json), or a built-in robot name (see `linkwork info --list`).
    #[arg(required_unless_present = "list")]
    robot: Option<String>,
    /// Attach the root through a free-flyer joint (nq + 7, nv + 6).
    #[arg(long)]
    floating: bool,
    /// List the built-in robots.
    #[arg(long)]
    list: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    read: ReadArgs,
}

#[derive(Subcommand, Debug)]
pub(crate) enum UrdfCommand {
    /// Validate a URDF file and report every problem and warning (exit code 1 if any problem;
    /// with --strict, if any warning).
    Check {
        /// The URDF file.
        file: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        read: ReadArgs,
    },
    /// Write the URDF of a DH table (JSON, see docs/cli.md).
    FromDh {
        /// The DH table.
        table: PathBuf,
        /// Write to this file instead of standard output.
        #[arg(long, short)]
        output: Option<PathBuf>,
    },
}

/// Loads a robot given as a file or a built-in name, with the default options.
pub(crate) fn load_robot(spec: &str, root: RootJoint) -> Result<Loaded> {
    Ok(load_spec(spec, root)?.loaded)
}

/// [`load_robot`], with the robot's DH table when it has one.
pub(crate) fn load_spec(spec: &str, root: RootJoint) -> Result<robots::LoadedSpec> {
    Ok(robots::load_spec(spec, &ReadArgs::default().options(root)?)?)
}

/// Loads a robot given as a file or a built-in name, and the name its messages use.
fn load_robot_with(spec: &str, options: &UrdfOptions) -> Result<(Loaded, String)> {
    let loaded = robots::load_spec(spec, options)?;
    Ok((loaded.loaded, loaded.source))
}

/// `FILE:LINE: ELEMENT: MESSAGE` (or `FILE: …` without a line).
fn located(file: &str, line: Option<usize>, element: &str, message: &str) -> String {
    match line {
        Some(line) => format!("{file}:{line}: {element}: {message}"),
        None => format!("{file}: {element}: {message}"),
    }
}

/// One line per warning: where, what, and why it matters.
fn warning_line(file: &str, w: &Warning) -> String {
    let what = format!("{} — {}", w.message, w.consequence());
    located(file, w.line, &w.element, &what)
}

/// Writes `warnings` one per line after `prefix`; with `per_kind`, at most that many of each
/// kind, then one line counting the rest.
fn write_warnings(
    out: &mut dyn Write,
    prefix: &str,
    file: &str,
    warnings: &[Warning],
    per_kind: Option<usize>,
) -> Result<()> {
    let mut shown: std::collections::BTreeMap<WarningKind, usize> = Default::default();
    for w in warnings {
        let n = shown.entry(w.kind).or_default();
        *n += 1;
        if per_kind.is_none_or(|k| *n <= k) {
            writeln!(out, "{prefix}warning: {}", warning_line(file, w))?;
        }
    }
    if let Some(k) = per_kind {
        for (kind, n) in shown.into_iter().filter(|(_, n)| *n > k) {
            writeln!(
                out,
                "{prefix}warning: {file}: {} more `{kind}` warnings (`linkwork urdf check {file}` lists them all)",
                n - k
            )?;
        }
    }
    Ok(())
}

#[derive(Serialize)]
struct WarningOut<'a> {
    kind: &'static str,
    element: &'a str,
    line: Option<usize>,
    message: &'a str,
    consequence: &'static str,
}

fn warnings_out(list: &[Warning]) -> Vec<WarningOut<'_>> {
    list.iter()
        .map(|w| WarningOut {
            kind: w.kind.name(),
            element: &w.element,
            line: w.line,
            message: &w.message,
            consequence: w.consequence(),
        })
        .collect()
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

#[derive(Serialize)]
struct Limits {
    lower: Vec<Option<f64>>,
    upper: Vec<Option<f64>>,
    velocity: Vec<Option<f64>>,
    effort: Vec<Option<f64>>,
}

#[derive(Serialize)]
struct JointInfo {
    name: String,
    #[serde(rename = "type")]
    kind: &'static str,
    parent: String,
    child: String,
    axis: Option<[f64; 3]>,
    idx_q: usize,
    nq: usize,
    idx_v: usize,
    nv: usize,
    limits: Limits,
}

#[derive(Serialize)]
struct LinkInfo {
    name: String,
    mass: f64,
}

#[derive(Serialize)]
struct FrameInfo {
    name: String,
    #[serde(rename = "type")]
    kind: &'static str,
    joint: String,
}

#[derive(Serialize)]
struct Info<'a> {
    name: String,
    nq: usize,
    nv: usize,
    floating: bool,
    joints: Vec<JointInfo>,
    links: Vec<LinkInfo>,
    frames: Vec<FrameInfo>,
    total_mass: f64,
    warnings: Vec<WarningOut<'a>>,
}

fn axis_of(kind: &JointKind) -> Option<[f64; 3]> {
    match kind {
        JointKind::Revolute(a) | JointKind::Continuous(a) | JointKind::Prismatic(a) => {
            Some(a.unit().into_inner().into())
        }
        JointKind::Planar { basis } => {
            Some((basis.matrix() * linkwork::geometry::Vector3::z()).into())
        }
        JointKind::Universe | JointKind::FreeFlyer => None,
    }
}

fn info_of<'a>(model: &Model, warnings: &'a [Warning]) -> Info<'a> {
    let d = model.description();
    let joints = model.joints()[1..]
        .iter()
        .map(|j| {
            let parent =
                j.urdf_joint.map_or_else(|| "world".to_owned(), |u| d.joints[u].parent.clone());
            let (rq, rv) = (j.idx_q..j.idx_q + j.nq(), j.idx_v..j.idx_v + j.nv());
            JointInfo {
                name: j.name.clone(),
                kind: j.kind.name(),
                parent,
                child: d.links[j.link].name.clone(),
                axis: axis_of(&j.kind),
                idx_q: j.idx_q,
                nq: j.nq(),
                idx_v: j.idx_v,
                nv: j.nv(),
                limits: Limits {
                    lower: model.lower_limits()[rq.clone()].iter().map(|&v| finite(v)).collect(),
                    upper: model.upper_limits()[rq].iter().map(|&v| finite(v)).collect(),
                    velocity: model.velocity_limits()[rv.clone()]
                        .iter()
                        .map(|&v| finite(v))
                        .collect(),
                    effort: model.effort_limits()[rv].iter().map(|&v| finite(v)).collect(),
                },
            }
        })
        .collect();
    let links = d
        .links
        .iter()
        .map(|l| LinkInfo { name: l.name.clone(), mass: l.inertial.map_or(0.0, |i| i.mass) })
        .collect();
    let frames = model
        .frames()
        .iter()
        .map(|f| FrameInfo {
            name: f.name.clone(),
            kind: match f.kind {
                linkwork::description::FrameKind::Body => "body",
                linkwork::description::FrameKind::Joint => "joint",
                linkwork::description::FrameKind::FixedJoint => "fixed",
            },
            joint: model.joint(f.parent_joint).name.clone(),
        })
        .collect();
    Info {
        name: model.name().to_owned(),
        nq: model.nq(),
        nv: model.nv(),
        floating: model.root() == RootJoint::FreeFlyer,
        joints,
        links,
        frames,
        total_mass: model.total_mass(),
        warnings: warnings_out(warnings),
    }
}

fn range(lo: &[Option<f64>], hi: &[Option<f64>], unit: &str) -> String {
    match (lo, hi) {
        ([Some(l)], [Some(h)]) => format!("[{l:.4}, {h:.4}] {unit}"),
        _ => "unbounded".to_owned(),
    }
}

/// Levels of indentation in `linkwork info`'s tree before lines give their depth as a number.
const TREE_INDENT_LEVELS: usize = 24;

/// The description tree, root first, children in model order.
fn write_tree(out: &mut dyn Write, model: &Model) -> Result<()> {
    let d = model.description();
    let root = model.joint(0).link;
    let link_index: std::collections::BTreeMap<&str, usize> =
        d.links.iter().enumerate().map(|(i, l)| (l.name.as_str(), i)).collect();
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); d.links.len()];
    for (u, j) in d.joints.iter().enumerate() {
        if let Some(&p) = link_index.get(j.parent.as_str()) {
            children[p].push(u);
        }
    }
    for c in &mut children {
        c.sort_by(|&a, &b| d.joints[a].name.as_bytes().cmp(d.joints[b].name.as_bytes()));
    }
    let mass = |l: usize| d.links[l].inertial.map_or(0.0, |i| i.mass);
    writeln!(out, "{} ({:.3} kg)", d.links[root].name, mass(root))?;
    let mut stack: Vec<(usize, usize)> = children[root].iter().rev().map(|&u| (u, 0)).collect();
    while let Some((u, depth)) = stack.pop() {
        // Indentation grows to TREE_INDENT_LEVELS levels; deeper lines say their depth instead, so
        // that a long chain prints in linear size.
        let indent = if depth <= TREE_INDENT_LEVELS {
            "   ".repeat(depth)
        } else {
            format!("{}[depth {depth}] ", "   ".repeat(TREE_INDENT_LEVELS))
        };
        let j = &d.joints[u];
        let child = link_index.get(j.child.as_str()).copied().unwrap_or(0);
        let detail = match model.joint_index(&j.name).ok().map(|k| model.joint(k)) {
            Some(mj) => {
                let unit = if matches!(mj.kind, JointKind::Prismatic(_)) { "m" } else { "rad" };
                let r = mj.idx_q..mj.idx_q + mj.nq();
                let lo: Vec<Option<f64>> =
                    model.lower_limits()[r.clone()].iter().map(|&v| finite(v)).collect();
                let hi: Vec<Option<f64>> =
                    model.upper_limits()[r].iter().map(|&v| finite(v)).collect();
                let axis = axis_of(&mj.kind).map_or(String::new(), |a| {
                    format!(" about [{:.3}, {:.3}, {:.3}]", a[0], a[1], a[2])
                });
                format!("{}{axis}, {}", mj.kind.name(), range(&lo, &hi, unit))
            }
            None => "fixed".to_owned(),
        };
        writeln!(out, "{indent}└─ {} ({detail}) → {} ({:.3} kg)", j.name, j.child, mass(child))?;
        for &c in children[child].iter().rev() {
            stack.push((c, depth + 1));
        }
    }
    Ok(())
}

pub(crate) fn info(args: &InfoArgs, out: &mut dyn Write) -> Result<()> {
    if args.list {
        for r in robots::ROBOTS {
            writeln!(out, "{:<10} {}", r.name, r.summary)?;
        }
        return Ok(());
    }
    let Some(spec) = &args.robot else {
        bail!("give a robot (a URDF file, a DH table or a built-in name)")
    };
    let root = if args.floating { RootJoint::FreeFlyer } else { RootJoint::Fixed };
    let (loaded, source) = load_robot_with(spec, &args.read.options(root)?)?;
    let model = &loaded.model;
    if args.json {
        let info = info_of(model, &loaded.warnings);
        writeln!(out, "{}", serde_json::to_string_pretty(&info)?)?;
        return Ok(());
    }
    let base = if args.floating { "free-flyer root" } else { "fixed base" };
    writeln!(
        out,
        "{}: {} moving joints, nq = {}, nv = {}, total mass {:.3} kg, {base}",
        model.name(),
        model.njoints() - 1,
        model.nq(),
        model.nv(),
        model.total_mass()
    )?;
    write_tree(out, model)?;
    let names: Vec<&str> = model.frames().iter().map(|f| f.name.as_str()).collect();
    writeln!(out, "frames ({}): {}", names.len(), names.join(", "))?;
    write_warnings(out, "", &source, &loaded.warnings, Some(INFO_WARNINGS_PER_KIND))
}

/// `linkwork info` prints this many warnings of each kind (`urdf check` prints all).
const INFO_WARNINGS_PER_KIND: usize = 3;

#[derive(Serialize)]
struct ProblemOut<'a> {
    element: &'a str,
    line: Option<usize>,
    message: &'a str,
}

fn problems_out(list: &[Problem]) -> Vec<ProblemOut<'_>> {
    list.iter()
        .map(|p| ProblemOut { element: &p.element, line: p.line, message: &p.message })
        .collect()
}

/// `urdf check`: the report on `out`; `Ok(false)` when the file has problems.
pub(crate) fn urdf(command: &UrdfCommand, out: &mut dyn Write) -> Result<bool> {
    match command {
        UrdfCommand::Check { file, json, read } => {
            let report = urdf::check_urdf_file(file, &read.options(RootJoint::Fixed)?)?;
            let name = file.display().to_string();
            if *json {
                #[derive(Serialize)]
                struct Out<'a> {
                    file: &'a str,
                    valid: bool,
                    strict: bool,
                    problems: Vec<ProblemOut<'a>>,
                    warnings: Vec<WarningOut<'a>>,
                }
                let o = Out {
                    file: &name,
                    valid: report.problems.is_empty(),
                    strict: read.strict,
                    problems: problems_out(&report.problems),
                    warnings: warnings_out(&report.warnings),
                };
                writeln!(out, "{}", serde_json::to_string_pretty(&o)?)?;
            } else if let Some(model) = &report.model {
                writeln!(
                    out,
                    "{name}: valid ({} links, {} joints, nq = {}, nv = {}, {} warning(s))",
                    model.description().links.len(),
                    model.description().joints.len(),
                    model.nq(),
                    model.nv(),
                    report.warnings.len()
                )?;
                write_warnings(out, "  ", &name, &report.warnings, None)?;
            } else {
                writeln!(out, "{name}: {} problem(s)", report.problems.len())?;
                for p in &report.problems {
                    writeln!(out, "  {}", located(&name, p.line, &p.element, &p.message))?;
                }
                write_warnings(out, "  ", &name, &report.warnings, None)?;
            }
            Ok(report.problems.is_empty())
        }
        UrdfCommand::FromDh { table, output } => {
            let text = crate::input::read_text(table)?;
            let table = DhTable::from_json(&text, &table.display().to_string())?;
            let urdf = urdf::write_urdf(&table.to_model()?);
            match output {
                Some(path) => std::fs::write(path, urdf)
                    .with_context(|| format!("cannot write {}", path.display()))?,
                None => write!(out, "{urdf}")?,
            }
            Ok(true)
        }
    }
}
