//! `linkwork plan PROBLEM.json --planner NAME [--seed S] [--time-limit S] [--json] [--svg FILE]`:
//! a point robot among boxes (docs/cli.md), planned by any of the planners of
//! `linkwork_planning::PLANNERS`; the path re-checked, its length and the time it took.

use std::io::Write;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use clap::Args;
use linkwork::planning::robot::{CollisionModel, RobotOptions, RobotWorld, Scene, Solid};
use linkwork::planning::{
    AxisBox, BoxWorld, DEFAULT_RESOLUTION, Occupancy, Plan, PlannerKind, PlannerSettings, Problem,
    Structure, plan_box_world, plan_sampling, planner_structure,
};
use serde::{Deserialize, Serialize};

use crate::scene::PoseSpec;
use linkwork::geometry::Pose;

#[derive(Args, Debug)]
pub(crate) struct PlanArgs {
    /// The problem (JSON, docs/cli.md): dimension, bounds, start, goal, obstacles, resolution.
    problem: PathBuf,
    /// visibility | grid | quadtree | trapezoidal | cylindrical | voronoi | potential | prm |
    /// lazy-prm | prm-gaussian | prm-bridge | rrt | rrt-star | rrt-connect.
    #[arg(long, default_value = "rrt-connect")]
    planner: String,
    /// The seed of the sampling planners (the same seed, the same path).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Give up after this many seconds (sampling planners): an unsolved result, not an error.
    #[arg(long)]
    time_limit: Option<f64>,
    /// Cells per axis of the grid planner.
    #[arg(long, default_value_t = 128)]
    cells: usize,
    /// Depth of the quadtree planner.
    #[arg(long, default_value_t = 10)]
    depth: u32,
    /// The notes' smoothness weight w_f of A* on the graph planners (per radian of turning).
    #[arg(long, default_value_t = 0.0)]
    smoothness: f64,
    /// The Voronoi planner's spacing of obstacle boundary samples (fraction of the bounds'
    /// diagonal).
    #[arg(long, default_value_t = 0.002)]
    spacing: f64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Draw a 2-D problem and its path to this SVG file.
    #[arg(long, visible_alias = "png")]
    svg: Option<PathBuf>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct BoundsSpec {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct ObstacleSpec {
    #[serde(default)]
    name: Option<String>,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct ProblemSpec {
    dimension: usize,
    bounds: BoundsSpec,
    start: Vec<f64>,
    goal: Vec<f64>,
    #[serde(default)]
    obstacles: Vec<ObstacleSpec>,
    #[serde(default)]
    resolution: Option<f64>,
}

/// An obstacle of a robot's scene: exactly one of the shapes, at a pose.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct SolidSpec {
    #[serde(default)]
    name: Option<String>,
    /// Edge lengths (m).
    #[serde(default, rename = "box")]
    cuboid: Option<[f64; 3]>,
    /// Radius (m).
    #[serde(default)]
    sphere: Option<f64>,
    /// `[radius, length]` (m), along the pose's z.
    #[serde(default)]
    cylinder: Option<[f64; 2]>,
    /// `[radius, length]` (m), along the pose's z.
    #[serde(default)]
    capsule: Option<[f64; 2]>,
    /// An STL or OBJ file (relative to the problem file), its convex hull.
    #[serde(default)]
    mesh: Option<PathBuf>,
    #[serde(default)]
    scale: Option<[f64; 3]>,
    #[serde(default)]
    pose: PoseSpec,
}

impl SolidSpec {
    /// The obstacle's name (`scene[i]` when it has none), solid and pose; mesh files relative
    /// to `dir`.
    pub(crate) fn solid(self, i: usize, dir: &std::path::Path) -> Result<(String, Solid, Pose)> {
        let name = self.name.clone().unwrap_or_else(|| format!("scene[{i}]"));
        let given = [
            self.cuboid.is_some(),
            self.sphere.is_some(),
            self.cylinder.is_some(),
            self.capsule.is_some(),
            self.mesh.is_some(),
        ];
        if given.iter().filter(|g| **g).count() != 1 {
            bail!(
                "obstacle \"{name}\": give exactly one of \"box\", \"sphere\", \"cylinder\", \"capsule\", \"mesh\""
            );
        }
        let solid = if let Some(size) = self.cuboid {
            Solid::Box { size }
        } else if let Some(radius) = self.sphere {
            Solid::Sphere { radius }
        } else if let Some([radius, length]) = self.cylinder {
            Solid::Cylinder { radius, length }
        } else if let Some([radius, length]) = self.capsule {
            Solid::Capsule { radius, length }
        } else {
            let file = dir.join(self.mesh.as_deref().unwrap_or(std::path::Path::new("")));
            let points = linkwork::description::read_mesh_vertices(&file, self.scale)
                .with_context(|| format!("obstacle \"{name}\""))?;
            Solid::Convex { points }
        };
        let pose = self.pose.pose(&format!("obstacle \"{name}\" pose"))?;
        Ok((name, solid, pose))
    }
}

/// A robot among obstacles: joint-space start and goal.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RobotSpec {
    /// A built-in robot's name or a URDF file (relative to the problem file).
    robot: String,
    /// The planned joints (default: every moving joint).
    #[serde(default)]
    joints: Option<Vec<String>>,
    /// Positions of joints not planned.
    #[serde(default)]
    fixed: std::collections::BTreeMap<String, f64>,
    #[serde(default)]
    scene: Vec<SolidSpec>,
    start: Vec<f64>,
    goal: Vec<f64>,
    #[serde(default)]
    resolution: Option<f64>,
    /// "spheres" (default) or "shapes".
    #[serde(default)]
    collision: Option<String>,
    #[serde(default = "yes")]
    self_collision: bool,
    /// Configurations whose touching link pairs are not checked (the home pose).
    #[serde(default)]
    allowed_states: Vec<Vec<f64>>,
}

fn yes() -> bool {
    true
}

#[derive(Serialize)]
struct PlanJson<'a> {
    solved: bool,
    path: &'a [Vec<f64>],
    length: f64,
    time_ms: f64,
    valid: bool,
    planner: &'static str,
    seed: u64,
    samples: usize,
    checks: u64,
    #[serde(skip_serializing_if = "str::is_empty")]
    reason: &'static str,
}

/// The problem of `spec`, its obstacles named (`obstacles[i]` when unnamed).
fn problem(spec: ProblemSpec) -> Result<Problem<BoxWorld>> {
    let d = spec.dimension;
    if d == 0 {
        bail!("dimension must be at least 1");
    }
    for (what, v) in [("bounds.lo", &spec.bounds.lo), ("bounds.hi", &spec.bounds.hi)] {
        if v.len() != d {
            bail!("{what} has {} values, expected dimension = {d}", v.len());
        }
    }
    let bounds = AxisBox::new("bounds", spec.bounds.lo, spec.bounds.hi)?;
    let mut world = BoxWorld::new(d);
    for (i, o) in spec.obstacles.into_iter().enumerate() {
        let name = o.name.unwrap_or_else(|| format!("obstacles[{i}]"));
        let what = format!("obstacle \"{name}\"");
        for (key, v) in [("lo", &o.lo), ("hi", &o.hi)] {
            if v.len() != d {
                bail!("{what}: {key} has {} values, expected dimension = {d}", v.len());
            }
        }
        world = world.with_obstacle(name, AxisBox::new(&what, o.lo, o.hi)?)?;
    }
    let resolution = spec.resolution.unwrap_or(DEFAULT_RESOLUTION);
    Ok(Problem::new(bounds, world, spec.start, spec.goal, resolution)?)
}

/// The robot problem of `spec`; paths in it are relative to `dir`.
fn robot_problem(spec: RobotSpec, dir: &std::path::Path) -> Result<Problem<RobotWorld>> {
    let robot = if dir.join(&spec.robot).is_file() {
        dir.join(&spec.robot).display().to_string()
    } else {
        spec.robot.clone()
    };
    let loaded =
        crate::description_cmd::load_robot(&robot, linkwork::description::RootJoint::Fixed)
            .with_context(|| format!("robot \"{}\"", spec.robot))?;
    let mut scene = Scene::new();
    for (i, o) in spec.scene.into_iter().enumerate() {
        let (name, solid, pose) = o.solid(i, dir)?;
        scene = scene.with_obstacle(name, solid, pose)?;
    }
    let collision_model = match spec.collision.as_deref() {
        None | Some("spheres") => CollisionModel::Spheres,
        Some("shapes") => CollisionModel::Shapes,
        Some(other) => bail!("collision must be \"spheres\" or \"shapes\", got \"{other}\""),
    };
    let options = RobotOptions {
        joints: spec.joints,
        fixed: spec.fixed.into_iter().collect(),
        collision_model,
        self_collision: spec.self_collision,
        allowed_states: spec.allowed_states,
        ..RobotOptions::default()
    };
    let world = RobotWorld::new(loaded.model, scene, options)?;
    if world.dimension() == 0 {
        bail!("robot \"{}\" has no moving joints to plan", spec.robot);
    }
    let bounds = world.bounds()?;
    let resolution = spec.resolution.unwrap_or(DEFAULT_RESOLUTION);
    Ok(Problem::new(bounds, world, spec.start, spec.goal, resolution)?)
}

pub(crate) fn plan(args: &PlanArgs, out: &mut dyn Write) -> Result<()> {
    let kind =
        PlannerKind::from_name(&args.planner).map_err(|e| anyhow::anyhow!("--planner: {e}"))?;
    let time_limit = match args.time_limit {
        None => None,
        Some(t) if (0.0..1e9).contains(&t) => Some(Duration::from_secs_f64(t)),
        Some(t) => bail!("--time-limit must be between 0 and 1e9 s, got {t}"),
    };
    if !(args.smoothness.is_finite() && args.smoothness >= 0.0) {
        bail!("--smoothness must be ≥ 0 and finite, got {}", args.smoothness);
    }
    let value: serde_json::Value = crate::input::read_json(&args.problem)?;
    if value.get("robot").is_some() {
        let spec: RobotSpec =
            serde_json::from_value(value).with_context(|| args.problem.display().to_string())?;
        let dir = args.problem.parent().unwrap_or(std::path::Path::new("."));
        let problem =
            robot_problem(spec, dir).with_context(|| args.problem.display().to_string())?;
        if args.svg.is_some() {
            bail!("--svg draws planar problems; a robot's is its joint space");
        }
        if !kind.is_sampling() {
            bail!(
                "--planner {} plans box worlds only; a robot needs a sampling planner: prm, lazy-prm, prm-gaussian, prm-bridge, rrt, rrt-star, rrt-connect",
                kind.name()
            );
        }
        let settings = PlannerSettings {
            sampling: linkwork::planning::PlanOptions {
                seed: args.seed,
                time_limit,
                ..linkwork::planning::PlanOptions::default()
            },
            ..PlannerSettings::default()
        };
        let started = Instant::now();
        let result = plan_sampling(&problem, kind, &settings)?;
        let time_ms = started.elapsed().as_secs_f64() * 1e3;
        let valid = result.solved && problem.path_valid(&result.path);
        return report(args, kind, &result, time_ms, valid, out);
    }
    let spec: ProblemSpec =
        serde_json::from_value(value).with_context(|| args.problem.display().to_string())?;
    let problem = problem(spec).with_context(|| args.problem.display().to_string())?;
    let settings = PlannerSettings {
        sampling: linkwork::planning::PlanOptions {
            seed: args.seed,
            time_limit,
            // The roadmap or trees, for the picture.
            record_graph: args.svg.is_some() && problem.dimension() == 2,
            ..linkwork::planning::PlanOptions::default()
        },
        grid_cells: args.cells,
        tree_depth: args.depth,
        smoothness: args.smoothness,
        voronoi_spacing: args.spacing,
        ..PlannerSettings::default()
    };
    let started = Instant::now();
    let result = plan_box_world(&problem, kind, &settings)?;
    let time_ms = started.elapsed().as_secs_f64() * 1e3;
    let valid = result.solved && problem.path_valid(&result.path);
    if let Some(path) = &args.svg {
        if problem.dimension() != 2 {
            bail!("--svg draws planar problems; this one has {} dimensions", problem.dimension());
        }
        let structure = planner_structure(&problem, kind, &settings, &result)?;
        crate::plot::write_picture(path, &svg(&problem, &result, &structure)?)?;
    }
    report(args, kind, &result, time_ms, valid, out)
}

/// Prints the result as text or JSON.
fn report(
    args: &PlanArgs,
    kind: PlannerKind,
    result: &Plan,
    time_ms: f64,
    valid: bool,
    out: &mut dyn Write,
) -> Result<()> {
    if args.json {
        let json = PlanJson {
            solved: result.solved,
            path: &result.path,
            length: result.length,
            time_ms,
            valid,
            planner: kind.name(),
            seed: args.seed,
            samples: result.samples,
            checks: result.checks,
            reason: result.reason,
        };
        serde_json::to_writer(&mut *out, &json)?;
        writeln!(out)?;
        return Ok(());
    }
    let name = args.problem.display();
    if result.solved {
        writeln!(
            out,
            "{} on {name}: solved in {time_ms:.3} ms — {} states, length {:.6} (before shortcutting {:.6}), {} samples, {} checks, seed {}",
            kind.name(),
            result.path.len(),
            result.length,
            result.raw_length,
            result.samples,
            result.checks,
            args.seed
        )?;
        for q in &result.path {
            writeln!(out, "  {}", crate::format::vector(q, 6))?;
        }
    } else {
        writeln!(
            out,
            "{} on {name}: not solved ({}) after {time_ms:.3} ms, {} samples",
            kind.name(),
            result.reason,
            result.samples
        )?;
    }
    Ok(())
}

/// A picture of a planar problem: the bounds, the planner's cells and graph, the obstacles, the
/// start, the goal and the path.
pub(crate) fn svg(
    problem: &Problem<BoxWorld>,
    plan: &Plan,
    structure: &Structure,
) -> Result<String> {
    use std::fmt::Write as _;
    if problem.dimension() != 2 {
        bail!("--svg draws planar problems; this one has {} dimensions", problem.dimension());
    }
    let (lo, hi) = (problem.bounds().lo(), problem.bounds().hi());
    let size = 600.0;
    let scale = size / (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let x = |v: f64| (v - lo[0]) * scale + 10.0;
    let y = |v: f64| (hi[1] - v) * scale + 10.0;
    let (w, h) = ((hi[0] - lo[0]) * scale + 20.0, (hi[1] - lo[1]) * scale + 20.0);
    let mut s = String::new();
    writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.1} {h:.1}">"#
    )?;
    writeln!(
        s,
        r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="white" stroke="black"/>"#,
        x(lo[0]),
        y(hi[1]),
        (hi[0] - lo[0]) * scale,
        (hi[1] - lo[1]) * scale
    )?;
    for (corners, occupancy) in &structure.cells {
        let fill = match occupancy {
            Some(Occupancy::Empty) | None => "#e8f4e8",
            Some(Occupancy::Mixed) => "#f6e7b4",
            Some(Occupancy::Full) => "#d8d8d8",
        };
        let points: Vec<String> =
            corners.iter().map(|p| format!("{:.2},{:.2}", x(p[0]), y(p[1]))).collect();
        writeln!(
            s,
            r##"<polygon points="{}" fill="{fill}" stroke="#7a9a7a" stroke-width="0.5"/>"##,
            points.join(" ")
        )?;
    }
    if !structure.edges.is_empty() {
        s.push_str(r##"<g stroke="#9bb7d9" stroke-width="0.6">"##);
        for [a, b] in &structure.edges {
            write!(
                s,
                r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}"/>"#,
                x(a[0]),
                y(a[1]),
                x(b[0]),
                y(b[1])
            )?;
        }
        s.push_str("</g>\n");
    }
    for (name, o) in problem.validity().obstacles() {
        writeln!(
            s,
            r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#999"><title>{}</title></rect>"##,
            x(o.lo()[0]),
            y(o.hi()[1]),
            ((o.hi()[0] - o.lo()[0]) * scale).max(0.5),
            ((o.hi()[1] - o.lo()[1]) * scale).max(0.5),
            name.replace('&', "&amp;").replace('<', "&lt;")
        )?;
    }
    if !plan.path.is_empty() {
        let points: Vec<String> =
            plan.path.iter().map(|q| format!("{:.2},{:.2}", x(q[0]), y(q[1]))).collect();
        writeln!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#1f5fbf" stroke-width="2"/>"##,
            points.join(" ")
        )?;
    }
    for (q, colour) in [(problem.start(), "#2a9d3a"), (problem.goal(), "#c0392b")] {
        writeln!(s, r#"<circle cx="{:.2}" cy="{:.2}" r="5" fill="{colour}"/>"#, x(q[0]), y(q[1]))?;
    }
    s.push_str("</svg>\n");
    Ok(s)
}
