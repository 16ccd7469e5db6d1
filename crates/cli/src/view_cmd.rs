//! `linkwork view ROBOT [--q Q…] [--trajectory SPEC.json | --record FILE] [--frames] [--fps F]
//! [-o robot.html]`: one self-contained HTML file (no network, no external script) that draws
//! the robot's visual geometry (primitives, STL and OBJ meshes) in 3D with our own canvas
//! renderer — an orbit camera, frames as axes on request, a time slider and a play button for a
//! trajectory or a recorded run, the joint values shown.

use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;
use linkwork::description::{Geometry, JointOrder, Model, RootJoint};
use linkwork::geometry::{Pose, Vector3};
use linkwork::kinematics::{Data, forward_kinematics, frame_pose};

use crate::description_cmd::load_robot;

/// The renderer, embedded in every page.
const SCRIPT: &str = include_str!("view/view.js");

/// The most triangles drawn of one mesh (beyond it every k-th is kept: a preview, not a CAD view).
pub(crate) const MAX_MESH_TRIANGLES: usize = 20_000;

#[derive(Args, Debug)]
pub(crate) struct ViewArgs {
    /// A built-in robot name, a URDF file or a DH table.
    robot: String,
    /// Joint values (rad, m), one per joint in the model's order; default: the zero pose
    /// clamped into the limits.
    #[arg(long, num_args = 1.., allow_negative_numbers = true)]
    q: Option<Vec<f64>>,
    /// Animate a `linkwork traj` spec (one coordinate per moving joint).
    #[arg(long, conflicts_with_all = ["q", "record"])]
    trajectory: Option<PathBuf>,
    /// Animate a recording of `linkwork run --record` (its joints and objects).
    #[arg(long, conflicts_with = "q")]
    record: Option<PathBuf>,
    /// Draw the obstacles of this program's cell (`linkwork run` format) too.
    #[arg(long)]
    program: Option<PathBuf>,
    /// Show every link's frame as axes (x red, y green, z blue) from the start.
    #[arg(long)]
    frames: bool,
    /// Samples per second of an animation.
    #[arg(long, default_value_t = 30.0)]
    fps: f64,
    /// The HTML file to write.
    #[arg(short = 'o', long, default_value = "robot.html")]
    output: PathBuf,
}

/// A shape to draw: triangles (m, 9 numbers each) in the frame of link `link` (an index into
/// the drawn links) or of object `object` (from 1), and its colour.
struct Shape {
    link: usize,
    object: usize,
    tris: Vec<f32>,
    color: [f64; 3],
}

/// A box of the scene: its edge lengths, its pose per sample (one pose: it stands still) and
/// its colour.
pub(crate) struct ObjectTrack {
    pub(crate) size: [f64; 3],
    pub(crate) poses: Vec<Pose>,
    pub(crate) color: [f64; 3],
}

/// The colour of an object the robot may grasp.
pub(crate) const OBJECT_COLOR: [f64; 3] = [0.45, 0.33, 0.22];
/// The colour of an obstacle.
pub(crate) const OBSTACLE_COLOR: [f64; 3] = [0.62, 0.64, 0.66];

/// The cell's obstacles as still boxes (a sphere, cylinder or capsule by its bounding box, a
/// mesh by its points' bounding box).
pub(crate) fn obstacle_boxes(cell: &linkwork::planning::program::Cell) -> Vec<ObjectTrack> {
    use linkwork::planning::robot::Solid;
    cell.obstacles
        .iter()
        .map(|(_, solid, pose)| {
            let (size, centre) = match solid {
                Solid::Box { size } => (*size, Vector3::zeros()),
                Solid::Sphere { radius } => ([2.0 * radius; 3], Vector3::zeros()),
                Solid::Cylinder { radius, length } | Solid::Capsule { radius, length } => {
                    let cap =
                        if matches!(solid, Solid::Capsule { .. }) { 2.0 * radius } else { 0.0 };
                    ([2.0 * radius, 2.0 * radius, length + cap], Vector3::zeros())
                }
                Solid::Convex { points } => {
                    let lo = points.iter().fold(Vector3::repeat(f64::INFINITY), |a, p| a.inf(p));
                    let hi =
                        points.iter().fold(Vector3::repeat(f64::NEG_INFINITY), |a, p| a.sup(p));
                    ([hi.x - lo.x, hi.y - lo.y, hi.z - lo.z], (lo + hi) / 2.0)
                }
            };
            let at = *pose * Pose::translation_xyz(centre.x, centre.y, centre.z);
            ObjectTrack { size, poses: vec![at], color: OBSTACLE_COLOR }
        })
        .collect()
}

const PALETTE: [[f64; 3]; 6] = [
    [0.93, 0.55, 0.20],
    [0.35, 0.55, 0.80],
    [0.55, 0.70, 0.35],
    [0.80, 0.40, 0.45],
    [0.60, 0.50, 0.75],
    [0.85, 0.75, 0.35],
];

fn push_tri(out: &mut Vec<f32>, pose: &Pose, a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) {
    for p in [a, b, c] {
        let w = pose.rotation * p + pose.translation;
        out.extend([w.x as f32, w.y as f32, w.z as f32]);
    }
}

fn box_tris(out: &mut Vec<f32>, pose: &Pose, size: [f64; 3]) {
    let h = Vector3::from(size) / 2.0;
    let v = |x: f64, y: f64, z: f64| Vector3::new(x * h.x, y * h.y, z * h.z);
    let faces = [
        [v(1., -1., -1.), v(1., 1., -1.), v(1., 1., 1.), v(1., -1., 1.)],
        [v(-1., -1., -1.), v(-1., -1., 1.), v(-1., 1., 1.), v(-1., 1., -1.)],
        [v(-1., 1., -1.), v(-1., 1., 1.), v(1., 1., 1.), v(1., 1., -1.)],
        [v(-1., -1., -1.), v(1., -1., -1.), v(1., -1., 1.), v(-1., -1., 1.)],
        [v(-1., -1., 1.), v(1., -1., 1.), v(1., 1., 1.), v(-1., 1., 1.)],
        [v(-1., -1., -1.), v(-1., 1., -1.), v(1., 1., -1.), v(1., -1., -1.)],
    ];
    for [a, b, c, d] in faces {
        push_tri(out, pose, a, b, c);
        push_tri(out, pose, a, c, d);
    }
}

fn cylinder_tris(out: &mut Vec<f32>, pose: &Pose, radius: f64, length: f64) {
    let n = 24;
    let z = length / 2.0;
    let rim = |k: usize, z: f64| {
        let a = core::f64::consts::TAU * k as f64 / n as f64;
        Vector3::new(radius * a.cos(), radius * a.sin(), z)
    };
    for k in 0..n {
        let (a0, a1, b0, b1) = (rim(k, -z), rim(k + 1, -z), rim(k, z), rim(k + 1, z));
        push_tri(out, pose, a0, a1, b1);
        push_tri(out, pose, a0, b1, b0);
        push_tri(out, pose, Vector3::new(0.0, 0.0, z), b0, b1);
        push_tri(out, pose, Vector3::new(0.0, 0.0, -z), a1, a0);
    }
}

fn sphere_tris(out: &mut Vec<f32>, pose: &Pose, radius: f64, centre: Vector3<f64>) {
    let (lat, lon) = (10, 20);
    let p = |i: usize, j: usize| {
        let t = core::f64::consts::PI * i as f64 / lat as f64;
        let f = core::f64::consts::TAU * j as f64 / lon as f64;
        centre + radius * Vector3::new(t.sin() * f.cos(), t.sin() * f.sin(), t.cos())
    };
    for i in 0..lat {
        for j in 0..lon {
            push_tri(out, pose, p(i, j), p(i + 1, j), p(i + 1, j + 1));
            push_tri(out, pose, p(i, j), p(i + 1, j + 1), p(i, j + 1));
        }
    }
}

/// The triangles of the OBJ text: `v` lines and `f` lines (fans; `a/b/c` and negative indices).
fn obj_triangles(text: &str, path: &Path) -> Result<Vec<[Vector3<f64>; 3]>> {
    let mut vertices: Vec<Vector3<f64>> = Vec::new();
    let mut tris = Vec::new();
    for (line_no, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let xyz: Vec<f64> = words.take(3).filter_map(|w| w.parse().ok()).collect();
                if xyz.len() != 3 {
                    bail!("{}: line {}: a vertex needs three numbers", path.display(), line_no + 1);
                }
                vertices.push(Vector3::new(xyz[0], xyz[1], xyz[2]));
            }
            Some("f") => {
                let mut idx = Vec::new();
                for w in words {
                    let first = w.split('/').next().unwrap_or("");
                    let i: i64 = first.parse().with_context(|| {
                        format!("{}: line {}: face index \"{w}\"", path.display(), line_no + 1)
                    })?;
                    let k = if i < 0 { vertices.len() as i64 + i } else { i - 1 };
                    if k < 0 || k as usize >= vertices.len() {
                        bail!(
                            "{}: line {}: face index {i} out of range",
                            path.display(),
                            line_no + 1
                        );
                    }
                    idx.push(k as usize);
                }
                for j in 1..idx.len().saturating_sub(1) {
                    tris.push([vertices[idx[0]], vertices[idx[j]], vertices[idx[j + 1]]]);
                }
            }
            _ => {}
        }
    }
    Ok(tris)
}

/// The triangles of a mesh file (STL: its triangles; OBJ: its faces), scaled; `None` with a
/// reason for a mesh that cannot be drawn (not found, another format).
fn mesh_tris(
    out: &mut Vec<f32>,
    pose: &Pose,
    mesh: &linkwork::description::Mesh,
) -> std::result::Result<(), String> {
    let Some(path) = &mesh.resolved else {
        return Err(format!("mesh \"{}\" not found", mesh.filename));
    };
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let s = Vector3::from(mesh.scale.unwrap_or([1.0; 3]));
    let tris: Vec<[Vector3<f64>; 3]> = match ext.as_str() {
        "stl" => {
            let v =
                linkwork::description::read_mesh_vertices(path, None).map_err(|e| e.to_string())?;
            v.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect()
        }
        "obj" => {
            let text = crate::input::read_text(path).map_err(|e| e.to_string())?;
            obj_triangles(&text, path).map_err(|e| e.to_string())?
        }
        other => {
            return Err(format!("mesh \"{}\": .{other} is not drawn (STL, OBJ)", mesh.filename));
        }
    };
    let stride = tris.len().div_ceil(MAX_MESH_TRIANGLES).max(1);
    for t in tris.iter().step_by(stride) {
        push_tri(out, pose, t[0].component_mul(&s), t[1].component_mul(&s), t[2].component_mul(&s));
    }
    Ok(())
}

fn geometry_tris(
    out: &mut Vec<f32>,
    pose: &Pose,
    geometry: &Geometry,
) -> std::result::Result<(), String> {
    match geometry {
        Geometry::Box { size } => box_tris(out, pose, *size),
        Geometry::Cylinder { radius, length } => cylinder_tris(out, pose, *radius, *length),
        Geometry::Sphere { radius } => sphere_tris(out, pose, *radius, Vector3::zeros()),
        Geometry::Capsule { radius, length } => {
            cylinder_tris(out, pose, *radius, *length);
            for z in [-length / 2.0, length / 2.0] {
                sphere_tris(out, pose, *radius, Vector3::new(0.0, 0.0, z));
            }
        }
        Geometry::Mesh(mesh) => mesh_tris(out, pose, mesh)?,
        #[allow(unreachable_patterns)]
        _ => return Err("a geometry the viewer does not draw".into()),
    }
    Ok(())
}

/// The page's data: shapes, link poses per sample, joint values per sample.
pub(crate) struct Scene<'a> {
    pub(crate) model: &'a Model,
    /// `(t, q)` per sample (q of len nq).
    pub(crate) samples: Vec<(f64, Vec<f64>)>,
    /// Joint values shown (per sample, one per joint of `joint_names`).
    pub(crate) shown: Vec<Vec<f64>>,
    pub(crate) joint_names: Vec<String>,
    pub(crate) units: Vec<&'static str>,
    pub(crate) objects: Vec<ObjectTrack>,
    pub(crate) frames: bool,
    pub(crate) base: Pose,
}

fn number(s: &mut String, x: f64) {
    if x.is_finite() {
        let _ = write!(s, "{}", (x * 1e5).round() / 1e5);
    } else {
        s.push('0');
    }
}

fn pose12(s: &mut String, p: &Pose) {
    s.push('[');
    for r in 0..3 {
        for c in 0..3 {
            number(s, p.rotation[(r, c)]);
            s.push(',');
        }
        number(s, p.translation[r]);
        if r < 2 {
            s.push(',');
        }
    }
    s.push(']');
}

/// The HTML page of `scene`, titled `title`; the warnings about shapes not drawn.
pub(crate) fn page(scene: &Scene<'_>, title: &str) -> Result<(String, Vec<String>)> {
    let model = scene.model;
    let mut warnings = Vec::new();
    // Links drawn: every link (frames for axes), with its visuals (or, without any, its
    // collision shapes).
    let links = &model.description().links;
    let mut frames = Vec::with_capacity(links.len());
    let mut shapes: Vec<Shape> = Vec::new();
    for (i, link) in links.iter().enumerate() {
        frames.push(model.link_frame(&link.name)?);
        let color_of = |m: Option<&linkwork::description::Material>| {
            m.and_then(|m| m.color).map_or(PALETTE[i % PALETTE.len()], |c| [c[0], c[1], c[2]])
        };
        let mut drawn = false;
        for v in &link.visuals {
            let pose = Pose::from_xyz_rpy(v.origin.xyz, v.origin.rpy)?;
            let mut tris = Vec::new();
            match geometry_tris(&mut tris, &pose, &v.geometry) {
                Ok(()) => {
                    shapes.push(Shape {
                        link: i,
                        object: 0,
                        tris,
                        color: color_of(v.material.as_ref()),
                    });
                    drawn = true;
                }
                Err(why) => warnings.push(format!("link \"{}\": {why}", link.name)),
            }
        }
        if !drawn {
            for c in &link.collisions {
                let pose = Pose::from_xyz_rpy(c.origin.xyz, c.origin.rpy)?;
                let mut tris = Vec::new();
                if geometry_tris(&mut tris, &pose, &c.geometry).is_ok() {
                    shapes.push(Shape { link: i, object: 0, tris, color: color_of(None) });
                }
            }
        }
    }
    for (k, o) in scene.objects.iter().enumerate() {
        let mut tris = Vec::new();
        box_tris(&mut tris, &Pose::identity(), o.size);
        shapes.push(Shape { link: 0, object: k + 1, tris, color: o.color });
    }
    if shapes.is_empty() {
        warnings.push(format!("\"{}\" has no visual or collision geometry to draw", model.name()));
    }
    // Link poses per sample, and the bounding box of the drawn points for the camera.
    let mut data = Data::new(model);
    let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    let mut poses = String::from("[");
    for (k, (_, q)) in scene.samples.iter().enumerate() {
        forward_kinematics(model, &mut data, q);
        if k > 0 {
            poses.push(',');
        }
        poses.push('[');
        for (i, f) in frames.iter().enumerate() {
            let p = scene.base * frame_pose(model, &data, *f);
            if i > 0 {
                poses.push(',');
            }
            pose12(&mut poses, &p);
            if k == 0 || k + 1 == scene.samples.len() {
                lo = lo.inf(&p.translation);
                hi = hi.sup(&p.translation);
            }
        }
        poses.push(']');
    }
    poses.push(']');
    for o in &scene.objects {
        for p in [o.poses.first(), o.poses.last()].into_iter().flatten() {
            lo = lo.inf(&p.translation);
            hi = hi.sup(&p.translation);
        }
    }
    if !lo.iter().all(|x| x.is_finite()) {
        lo = Vector3::zeros();
        hi = Vector3::zeros();
    }
    let centre = (lo + hi) / 2.0;
    let extent = (hi - lo).norm().max(0.5);
    let mut json = String::with_capacity(1 << 16);
    json.push_str("{\"shapes\":[");
    for (i, s) in shapes.iter().enumerate() {
        if i > 0 {
            json.push(',');
        }
        let _ = write!(json, "{{\"link\":{},\"object\":{},\"color\":[", s.link, s.object);
        for (c, x) in s.color.iter().enumerate() {
            if c > 0 {
                json.push(',');
            }
            number(&mut json, x.clamp(0.0, 1.0));
        }
        json.push_str("],\"tris\":[");
        for (t, x) in s.tris.iter().enumerate() {
            if t > 0 {
                json.push(',');
            }
            number(&mut json, f64::from(*x));
        }
        json.push_str("]}");
    }
    json.push_str("],\"poses\":");
    json.push_str(&poses);
    json.push_str(",\"objects\":[");
    for (i, o) in scene.objects.iter().enumerate() {
        if i > 0 {
            json.push(',');
        }
        json.push('[');
        for (k, p) in o.poses.iter().enumerate() {
            if k > 0 {
                json.push(',');
            }
            pose12(&mut json, p);
        }
        json.push(']');
    }
    json.push_str("],\"times\":[");
    for (k, (t, _)) in scene.samples.iter().enumerate() {
        if k > 0 {
            json.push(',');
        }
        number(&mut json, *t);
    }
    json.push_str("],\"q\":[");
    for (k, q) in scene.shown.iter().enumerate() {
        if k > 0 {
            json.push(',');
        }
        json.push('[');
        for (j, x) in q.iter().enumerate() {
            if j > 0 {
                json.push(',');
            }
            number(&mut json, *x);
        }
        json.push(']');
    }
    let _ = write!(
        json,
        "],\"joints\":{},\"units\":{},\"frames_default\":{},\"axis_length\":{},\
         \"camera\":{{\"azimuth\":0.6,\"elevation\":0.35,\"distance\":{},\"target\":[{},{},{}]}},\
         \"grid\":{{\"step\":{},\"cells\":10,\"center\":[{},{}]}}}}",
        serde_json::to_string(&scene.joint_names)?,
        serde_json::to_string(&scene.units)?,
        scene.frames,
        (extent * 0.08).max(0.02),
        extent * 2.2,
        centre.x,
        centre.y,
        centre.z,
        ((extent / 10.0) * 10.0).round().max(1.0) / 10.0,
        centre.x,
        centre.y,
    );
    let esc = |s: &str| s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    let html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title>\n\
<style>html,body{{margin:0;height:100%;font-family:sans-serif;background:#f4f6f8}}\
#view{{position:absolute;left:0;top:0;width:100%;height:calc(100% - 48px);cursor:grab}}\
#bar{{position:absolute;left:0;bottom:0;height:48px;width:100%;display:flex;align-items:center;gap:12px;padding:0 12px;box-sizing:border-box;background:#fff;border-top:1px solid #ddd}}\
#time{{flex:1}}#readout{{position:absolute;right:12px;top:12px;white-space:pre;font:12px monospace;background:rgba(255,255,255,.85);padding:8px;border:1px solid #ddd}}\
#title{{position:absolute;left:12px;top:10px;font-size:14px;color:#333}}</style></head><body>\n\
<canvas id=\"view\"></canvas><div id=\"title\">{title} — drag to orbit, shift-drag to pan, wheel to zoom</div><pre id=\"readout\"></pre>\n\
<div id=\"bar\"><button id=\"play\">▶ play</button><input id=\"time\" type=\"range\" min=\"0\" max=\"0\" value=\"0\">\
<label><input id=\"frames\" type=\"checkbox\"> frames</label></div>\n\
<script id=\"linkwork-data\" type=\"application/json\">{}</script>\n<script>{}</script>\n</body></html>\n",
        json.replace("</", "<\\/"),
        SCRIPT,
        title = esc(title),
    );
    Ok((html, warnings))
}

/// `(t, joint values)` per sample (s; rad or m, one per joint).
type Samples = Vec<(f64, Vec<f64>)>;

/// Joint values per sample of a `linkwork run --record` file, and its objects.
fn read_record(path: &Path, n: usize) -> Result<(Samples, Vec<ObjectTrack>)> {
    let text = crate::input::read_text(path)?;
    let mut samples = Vec::new();
    let mut names: Vec<String> = Vec::new();
    let mut objects: Vec<ObjectTrack> = Vec::new();
    for (i, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let what = || format!("{}: line {}", path.display(), i + 1);
        let v: serde_json::Value = serde_json::from_str(line).with_context(what)?;
        let t = v["t"].as_f64().with_context(|| format!("{}: no time \"t\"", what()))?;
        let q: Vec<f64> = v["q"]
            .as_array()
            .map(|a| a.iter().filter_map(serde_json::Value::as_f64).collect())
            .unwrap_or_default();
        if q.len() != n || !q.iter().all(|x| x.is_finite()) {
            bail!("{}: \"q\" must have {n} finite values", what());
        }
        if let Some(map) = v["objects"].as_object() {
            for (name, o) in map {
                let k = match names.iter().position(|m| m == name) {
                    Some(k) => k,
                    None => {
                        let size: Vec<f64> = o["size"]
                            .as_array()
                            .map(|a| a.iter().filter_map(serde_json::Value::as_f64).collect())
                            .unwrap_or_else(|| vec![0.05; 3]);
                        if size.len() != 3 {
                            bail!("{}: object \"{name}\" size must have 3 values", what());
                        }
                        names.push(name.clone());
                        objects.push(ObjectTrack {
                            size: [size[0], size[1], size[2]],
                            poses: Vec::new(),
                            color: OBJECT_COLOR,
                        });
                        names.len() - 1
                    }
                };
                let three = |key: &str| -> Result<[f64; 3]> {
                    let a: Vec<f64> = o["pose"][key]
                        .as_array()
                        .or_else(|| o[key].as_array())
                        .map(|a| a.iter().filter_map(serde_json::Value::as_f64).collect())
                        .unwrap_or_default();
                    if a.len() != 3 {
                        bail!("{}: object \"{name}\" needs \"{key}\"", what());
                    }
                    Ok([a[0], a[1], a[2]])
                };
                objects[k].poses.push(Pose::from_xyz_rpy(three("xyz")?, three("rpy")?)?);
            }
        }
        samples.push((t, q));
    }
    if samples.is_empty() {
        bail!("{}: the recording has no samples", path.display());
    }
    if let Some(o) = objects.iter().find(|o| o.poses.len() != samples.len()) {
        bail!(
            "{}: an object is missing from some lines ({} of {})",
            path.display(),
            o.poses.len(),
            samples.len()
        );
    }
    Ok((samples, objects))
}

pub(crate) fn view(args: &ViewArgs, out: &mut dyn Write) -> Result<()> {
    if !(args.fps.is_finite() && args.fps > 0.0 && args.fps <= 1000.0) {
        bail!("--fps must be in (0, 1000], got {}", args.fps);
    }
    let model = load_robot(&args.robot, RootJoint::Fixed)?.model;
    let order = JointOrder::new(&model, None)?;
    let names: Vec<String> = order.joint_names().iter().map(|s| s.to_string()).collect();
    let units: Vec<&'static str> = names
        .iter()
        .map(|n| {
            let prismatic = model.joint_index(n).is_ok_and(|j| {
                matches!(model.joint(j).kind, linkwork::description::JointKind::Prismatic(_))
            });
            if prismatic { "m" } else { "rad" }
        })
        .collect();
    let (values, objects): (Samples, Vec<ObjectTrack>) = if let Some(spec) = &args.trajectory {
        let reference = crate::traj_cmd::load_reference(spec)?;
        if reference.dim() != names.len() {
            bail!(
                "{}: the trajectory has {} coordinates, {} has {} joints",
                spec.display(),
                reference.dim(),
                model.name(),
                names.len()
            );
        }
        let duration = reference.duration();
        let count = ((duration * args.fps).ceil() as usize).clamp(1, 100_000);
        let samples = (0..=count)
            .map(|k| {
                let t = duration * k as f64 / count as f64;
                (t, reference.sample(t).position.iter().copied().collect())
            })
            .collect();
        (samples, Vec::new())
    } else if let Some(path) = &args.record {
        read_record(path, names.len())?
    } else {
        let values = match &args.q {
            Some(q) => q.clone(),
            None => {
                let mut q = vec![0.0; model.nq()];
                linkwork::kinematics::clamp_to_limits(&model, &mut q);
                order.values_of(&q)
            }
        };
        (vec![(0.0, values)], Vec::new())
    };
    let mut objects = objects;
    if let Some(path) = &args.program {
        objects.extend(obstacle_boxes(&crate::run_cmd::load(path)?.cell));
    }
    let mut samples = Vec::with_capacity(values.len());
    for (k, (t, v)) in values.iter().enumerate() {
        let what = if args.trajectory.is_none() && args.record.is_none() {
            "--q".to_owned()
        } else {
            format!("sample {k} (t = {t} s)")
        };
        samples.push((*t, order.q(&model, v, &what)?));
    }
    let scene = Scene {
        model: &model,
        samples,
        shown: values.iter().map(|(_, v)| v.clone()).collect(),
        joint_names: names,
        units,
        objects,
        frames: args.frames,
        base: Pose::identity(),
    };
    let (html, warnings) = page(&scene, &format!("linkwork view: {}", model.name()))?;
    std::fs::write(&args.output, &html)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    for w in &warnings {
        writeln!(out, "warning: {w}")?;
    }
    writeln!(
        out,
        "wrote {} ({} kB, {} samples): open it in a browser (no network needed)",
        args.output.display(),
        html.len() / 1024,
        values.len()
    )?;
    Ok(())
}
