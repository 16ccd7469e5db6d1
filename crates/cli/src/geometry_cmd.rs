//! `linkwork geometry …`: rotation conversion and transform equations.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Subcommand};
use linkwork::geometry::{
    EulerSequence, FrameGraph, LoopTolerance, Matrix3, Matrix4, Pose, Rotation3, Rpy,
    TransformEquation, Vector3, quaternion, rotation, so3,
};
use serde::{Deserialize, Serialize};

use crate::format;
use crate::input::read_json;

#[derive(Subcommand, Debug)]
pub(crate) enum GeometryCommand {
    /// Convert a rotation between representations: give exactly one input, get them all.
    Convert(ConvertArgs),
    /// Solve a transform equation (a JSON file, see docs/cli.md) for its unknown transform.
    Solve(SolveArgs),
}

#[derive(Args, Debug)]
#[command(group(
    clap::ArgGroup::new("input")
        .required(true)
        .multiple(false)
        .args(["rpy", "euler", "quaternion", "axis_angle", "matrix"])
))]
pub(crate) struct ConvertArgs {
    /// Roll, pitch, yaw as in URDF: R = Rz(yaw)·Ry(pitch)·Rx(roll).
    #[arg(long, num_args = 3, value_names = ["ROLL", "PITCH", "YAW"], allow_hyphen_values = true, action = clap::ArgAction::Set)]
    rpy: Option<Vec<f64>>,
    /// Euler angles of sequence SEQ (upper case intrinsic "ZYX", lower case extrinsic "xyz").
    #[arg(long, num_args = 4, value_names = ["SEQ", "A", "B", "C"], allow_hyphen_values = true, action = clap::ArgAction::Set)]
    euler: Option<Vec<String>>,
    /// Unit quaternion, scalar last as in URDF and ROS.
    #[arg(long, num_args = 4, value_names = ["X", "Y", "Z", "W"], allow_hyphen_values = true, action = clap::ArgAction::Set)]
    quaternion: Option<Vec<f64>>,
    /// Rotation by THETA about the axis (KX, KY, KZ) (normalised).
    #[arg(long, num_args = 4, value_names = ["KX", "KY", "KZ", "THETA"], allow_hyphen_values = true, action = clap::ArgAction::Set)]
    axis_angle: Option<Vec<f64>>,
    /// Rotation matrix, 9 numbers row by row.
    #[arg(long, num_args = 9, value_name = "M", allow_hyphen_values = true, action = clap::ArgAction::Set)]
    matrix: Option<Vec<f64>>,
    /// The Euler sequence to print.
    #[arg(long, value_name = "SEQ", default_value = "ZYX")]
    euler_seq: String,
    /// Input and printed angles in degrees (JSON output stays in radians).
    #[arg(long)]
    degrees: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
pub(crate) struct SolveArgs {
    /// The transform-equation file (JSON).
    file: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

pub(crate) fn run(command: &GeometryCommand, out: &mut dyn Write) -> Result<()> {
    match command {
        GeometryCommand::Convert(args) => convert(args, out),
        GeometryCommand::Solve(args) => solve(args, out),
    }
}

/// The JSON of `geometry convert --json` (documented in docs/cli.md).
#[derive(Serialize, Debug)]
struct Conversion {
    matrix: [[f64; 3]; 3],
    quaternion_xyzw: [f64; 4],
    axis_angle: AxisAngle,
    rpy: [f64; 3],
    euler: EulerOut,
    gimbal_lock: bool,
}

#[derive(Serialize, Debug)]
struct AxisAngle {
    axis: [f64; 3],
    angle: f64,
}

#[derive(Serialize, Debug)]
struct EulerOut {
    sequence: String,
    angles: [f64; 3],
}

fn input_rotation(args: &ConvertArgs) -> Result<Rotation3<f64>> {
    let unit = if args.degrees { core::f64::consts::PI / 180.0 } else { 1.0 };
    if let Some(v) = &args.rpy {
        let rpy = Rpy::new(v[0] * unit, v[1] * unit, v[2] * unit).context("--rpy")?;
        return Ok(rpy.to_rotation());
    }
    if let Some(v) = &args.euler {
        let seq: EulerSequence = v[0].parse().context("--euler")?;
        let mut angles = [0.0; 3];
        for (a, text) in angles.iter_mut().zip(&v[1..]) {
            let value: f64 =
                text.parse().map_err(|_| anyhow!("--euler: angle \"{text}\" is not a number"))?;
            *a = value * unit;
        }
        return seq.to_rotation(angles).context("--euler");
    }
    if let Some(v) = &args.quaternion {
        let q =
            quaternion::quaternion_from_xyzw([v[0], v[1], v[2], v[3]]).context("--quaternion")?;
        return Ok(q.to_rotation_matrix());
    }
    if let Some(v) = &args.axis_angle {
        let axis = Vector3::new(v[0], v[1], v[2]);
        return rotation::rot_axis(&axis, v[3] * unit).context("--axis-angle");
    }
    if let Some(v) = &args.matrix {
        // clap guarantees nine values; the check keeps a future change from turning into a panic.
        let m: [f64; 9] =
            v.as_slice().try_into().map_err(|_| anyhow!("--matrix needs 9 numbers"))?;
        return rotation::rotation_from_matrix(&Matrix3::from_row_slice(&m)).context("--matrix");
    }
    bail!("give one of --rpy, --euler, --quaternion, --axis-angle, --matrix")
}

fn convert(args: &ConvertArgs, out: &mut dyn Write) -> Result<()> {
    let sequence: EulerSequence = args.euler_seq.parse().context("--euler-seq")?;
    let r = input_rotation(args)?;
    let q = quaternion::quaternion_from_rotation(&r);
    let (axis, angle) = so3::to_axis_angle(&r);
    let rpy = Rpy::from_rotation(&r);
    let euler = sequence.from_rotation(&r);
    let m = r.matrix();
    let result = Conversion {
        matrix: core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)])),
        quaternion_xyzw: quaternion::quaternion_to_xyzw(&q),
        axis_angle: AxisAngle { axis: axis.into_inner().into(), angle },
        rpy: rpy.angles.to_array(),
        euler: EulerOut { sequence: sequence.name(), angles: euler.angles },
        gimbal_lock: rpy.gimbal_lock || euler.gimbal_lock,
    };
    if args.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&result)?)?;
        return Ok(());
    }
    let (scale, unit) =
        if args.degrees { (180.0 / core::f64::consts::PI, "deg") } else { (1.0, "rad") };
    let deg = |a: &[f64]| a.iter().map(|x| x * scale).collect::<Vec<_>>();
    writeln!(out, "rotation matrix (rows):")?;
    writeln!(out, "{}", format::rows(&format::matrix3_rows(m), 9, 2))?;
    writeln!(out, "quaternion [x, y, z, w]:  {}", format::vector(&result.quaternion_xyzw, 9))?;
    writeln!(
        out,
        "axis-angle:               axis {}, angle {:.9} {unit}",
        format::vector(&result.axis_angle.axis, 9),
        angle * scale
    )?;
    writeln!(out, "rpy [roll, pitch, yaw]:   {} {unit}", format::vector(&deg(&result.rpy), 9))?;
    writeln!(
        out,
        "euler {}:                {} {unit}",
        sequence,
        format::vector(&deg(&euler.angles), 9)
    )?;
    if result.gimbal_lock {
        writeln!(
            out,
            "gimbal lock: the middle angle is at its singular value; the third angle is set to 0"
        )?;
    } else {
        writeln!(out, "gimbal lock: no")?;
    }
    Ok(())
}

/// A transform-equation file (documented in docs/cli.md).
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct SolveFile {
    #[serde(default)]
    frames: Option<Vec<String>>,
    #[serde(default)]
    transforms: Vec<TransformEntry>,
    #[serde(default)]
    unknown: Option<FramePair>,
    #[serde(default)]
    equation: Option<EquationSides>,
    #[serde(default)]
    tolerance: Option<ToleranceEntry>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct TransformEntry {
    parent: Option<String>,
    child: Option<String>,
    name: Option<String>,
    matrix: Option<Vec<Vec<f64>>>,
    xyz: Option<Vec<f64>>,
    rpy: Option<Vec<f64>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct FramePair {
    parent: String,
    child: String,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct EquationSides {
    lhs: Vec<String>,
    rhs: Vec<String>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct ToleranceEntry {
    translation: Option<f64>,
    rotation: Option<f64>,
}

#[derive(Serialize, Debug)]
struct SolveOutput {
    #[serde(skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    parent: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    child: Option<String>,
    matrix: [[f64; 4]; 4],
    xyz: [f64; 3],
    rpy: [f64; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    path: Option<Vec<String>>,
    residual: ResidualOut,
}

#[derive(Serialize, Debug)]
struct ResidualOut {
    translation: f64,
    rotation: f64,
}

impl TransformEntry {
    fn pose(&self, label: &str) -> Result<Pose> {
        match (&self.matrix, self.xyz.is_some() || self.rpy.is_some()) {
            (Some(_), true) => {
                bail!("{label}: give either \"matrix\" or \"xyz\"/\"rpy\", not both")
            }
            (Some(m), false) => {
                if m.len() != 4 || m.iter().any(|r| r.len() != 4) {
                    let shape: Vec<String> = m.iter().map(|r| r.len().to_string()).collect();
                    bail!(
                        "{label}.matrix must be 4 rows of 4 numbers, got {} rows of [{}]",
                        m.len(),
                        shape.join(", ")
                    );
                }
                let m = Matrix4::from_fn(|r, c| m[r][c]);
                Pose::from_matrix4(&m).with_context(|| label.to_owned())
            }
            (None, true) => {
                let three = |v: &Option<Vec<f64>>, what: &str| -> Result<[f64; 3]> {
                    match v.as_deref() {
                        None => Ok([0.0; 3]),
                        Some(&[a, b, c]) => Ok([a, b, c]),
                        Some(other) => {
                            bail!("{label}.{what} must have 3 numbers, got {}", other.len())
                        }
                    }
                };
                Pose::from_xyz_rpy(three(&self.xyz, "xyz")?, three(&self.rpy, "rpy")?)
                    .with_context(|| label.to_owned())
            }
            (None, false) => bail!("{label}: needs \"matrix\" or \"xyz\"/\"rpy\""),
        }
    }
}

fn solve(args: &SolveArgs, out: &mut dyn Write) -> Result<()> {
    let file: SolveFile = read_json(&args.file)?;
    let where_ = args.file.display().to_string();
    let output = match (&file.equation, &file.unknown) {
        (Some(_), Some(_)) => bail!("{where_}: give either \"equation\" or \"unknown\", not both"),
        (None, None) => {
            bail!("{where_}: needs \"unknown\" (frame form) or \"equation\" (product form)")
        }
        (Some(eq), None) => solve_equation(&file, eq).with_context(|| where_.clone())?,
        (None, Some(unknown)) => solve_graph(&file, unknown).with_context(|| where_.clone())?,
    };
    if args.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&output)?)?;
        return Ok(());
    }
    let what = match (&output.name, &output.parent, &output.child) {
        (Some(n), _, _) => n.clone(),
        (_, Some(p), Some(c)) => format!("X_{p}_{c} (pose of \"{c}\" in \"{p}\")"),
        _ => String::from("the unknown"),
    };
    writeln!(out, "solved {what}:")?;
    let rows: Vec<Vec<f64>> = output.matrix.iter().map(|r| r.to_vec()).collect();
    writeln!(out, "{}", format::rows(&rows, 9, 2))?;
    writeln!(
        out,
        "xyz {} m, rpy {} rad",
        format::vector(&output.xyz, 9),
        format::vector(&output.rpy, 9)
    )?;
    if let Some(path) = &output.path {
        writeln!(out, "through {}", path.join(" → "))?;
    }
    writeln!(
        out,
        "loop residual: {:.3e} m, {:.3e} rad",
        output.residual.translation, output.residual.rotation
    )?;
    Ok(())
}

fn solution_output(pose: &Pose) -> ([[f64; 4]; 4], [f64; 3], [f64; 3]) {
    let m = pose.to_matrix4();
    let matrix = core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]));
    (matrix, pose.translation.into(), Rpy::from_rotation(&pose.rotation).angles.to_array())
}

fn solve_graph(file: &SolveFile, unknown: &FramePair) -> Result<SolveOutput> {
    let mut graph = FrameGraph::new();
    if let Some(frames) = &file.frames {
        for f in frames {
            graph.add_frame(f);
        }
    }
    let declared = |name: &str| file.frames.as_ref().is_none_or(|f| f.iter().any(|x| x == name));
    for (i, t) in file.transforms.iter().enumerate() {
        let label = format!("transforms[{i}]");
        if t.name.is_some() {
            bail!(
                "{label}: \"name\" belongs to the equation form; the frame form uses \"parent\" and \"child\""
            );
        }
        let (Some(parent), Some(child)) = (&t.parent, &t.child) else {
            bail!("{label}: needs \"parent\" and \"child\"");
        };
        for f in [parent, child] {
            if !declared(f) {
                bail!("{label}: frame \"{f}\" is not in \"frames\"");
            }
        }
        graph.add_transform(parent, child, t.pose(&label)?).with_context(|| label.clone())?;
    }
    for f in [&unknown.parent, &unknown.child] {
        if !declared(f) {
            bail!("unknown: frame \"{f}\" is not in \"frames\"");
        }
    }
    graph.add_unknown(&unknown.parent, &unknown.child).context("unknown")?;
    let tolerance = match &file.tolerance {
        Some(t) => {
            // Each key is optional: a missing one keeps its default.
            let default = LoopTolerance::default();
            let translation = t.translation.unwrap_or(default.translation);
            let rotation = t.rotation.unwrap_or(default.rotation);
            for (what, v) in
                [("tolerance.translation", translation), ("tolerance.rotation", rotation)]
            {
                if !(v.is_finite() && v >= 0.0) {
                    bail!("{what} must be a non-negative number, got {v}");
                }
            }
            LoopTolerance { translation, rotation }
        }
        None => LoopTolerance::default(),
    };
    let s = graph.solve_with_tolerance(&tolerance)?;
    let (matrix, xyz, rpy) = solution_output(&s.pose);
    Ok(SolveOutput {
        name: None,
        parent: Some(s.parent),
        child: Some(s.child),
        matrix,
        xyz,
        rpy,
        path: Some(s.path),
        residual: ResidualOut {
            translation: s.residual.translation,
            rotation: s.residual.rotation,
        },
    })
}

fn solve_equation(file: &SolveFile, sides: &EquationSides) -> Result<SolveOutput> {
    if file.frames.is_some() || file.tolerance.is_some() {
        bail!("\"frames\" and \"tolerance\" belong to the frame form, not to \"equation\"");
    }
    let lhs: Vec<&str> = sides.lhs.iter().map(String::as_str).collect();
    let rhs: Vec<&str> = sides.rhs.iter().map(String::as_str).collect();
    let mut eq = TransformEquation::new(&lhs, &rhs).context("equation")?;
    let mut given: std::collections::BTreeMap<&str, usize> = std::collections::BTreeMap::new();
    for (i, t) in file.transforms.iter().enumerate() {
        let label = format!("transforms[{i}]");
        if t.parent.is_some() || t.child.is_some() {
            bail!(
                "{label}: \"parent\"/\"child\" belong to the frame form; the equation form uses \"name\""
            );
        }
        let Some(name) = &t.name else { bail!("{label}: needs \"name\"") };
        if let Some(first) = given.insert(name, i) {
            bail!("{label}: transform \"{name}\" is already given by transforms[{first}]");
        }
        eq.set(name, t.pose(&label)?).with_context(|| label.clone())?;
    }
    let (name, pose) = eq.solve()?;
    eq.set(&name, pose)?;
    let residual = eq.residual()?;
    let (matrix, xyz, rpy) = solution_output(&pose);
    Ok(SolveOutput {
        name: Some(name),
        parent: None,
        child: None,
        matrix,
        xyz,
        rpy,
        path: None,
        residual: ResidualOut { translation: residual.translation, rotation: residual.rotation },
    })
}

#[cfg(test)]
mod tests {
    fn convert_json(args: &[&str]) -> serde_json::Value {
        let mut full = vec!["linkwork", "geometry", "convert"];
        full.extend_from_slice(args);
        full.push("--json");
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let code = crate::run(full, &mut out, &mut err);
        assert_eq!(code, 0, "{}", String::from_utf8_lossy(&err));
        serde_json::from_slice(&out).unwrap()
    }

    fn floats(v: &serde_json::Value) -> Vec<f64> {
        v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
    }

    #[test]
    fn every_input_gives_the_same_rotation() {
        let base = convert_json(&["--rpy", "0.1", "0.2", "0.3"]);
        let q = floats(&base["quaternion_xyzw"]);
        let aa = &base["axis_angle"];
        let axis = floats(&aa["axis"]);
        let angle = aa["angle"].as_f64().unwrap();
        let m: Vec<String> = base["matrix"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(floats)
            .map(|x| format!("{x:e}"))
            .collect();
        let zyx = floats(&base["euler"]["angles"]);
        let s = |v: f64| format!("{v:e}");
        let others = [
            convert_json(&["--quaternion", &s(q[0]), &s(q[1]), &s(q[2]), &s(q[3])]),
            convert_json(&["--axis-angle", &s(axis[0]), &s(axis[1]), &s(axis[2]), &s(angle)]),
            convert_json(&["--euler", "ZYX", &s(zyx[0]), &s(zyx[1]), &s(zyx[2])]),
            convert_json(
                &[&["--matrix"][..], &m.iter().map(String::as_str).collect::<Vec<_>>()].concat(),
            ),
            convert_json(&[
                "--rpy",
                "5.729577951308232",
                "11.459155902616464",
                "17.188733853924695",
                "--degrees",
            ]),
        ];
        for o in &others {
            for key in ["quaternion_xyzw", "rpy"] {
                for (a, b) in floats(&o[key]).iter().zip(floats(&base[key])) {
                    assert!((a - b).abs() < 1e-14, "{key}: {o}");
                }
            }
        }
        assert_eq!(base["euler"]["sequence"], "ZYX");
        assert_eq!(base["gimbal_lock"], false);
    }

    #[test]
    fn gimbal_lock_is_reported() {
        let v = convert_json(&["--rpy", "0.3", "90", "0.2", "--degrees"]);
        assert_eq!(v["gimbal_lock"], true);
        let v = convert_json(&["--rpy", "0.3", "1.0", "0.2", "--euler-seq", "zxz"]);
        assert_eq!(v["euler"]["sequence"], "zxz");
        assert_eq!(v["gimbal_lock"], false);
    }
}
