//! `linkwork demo`: the guided tour on built-in defaults.
//!
//! Seventeen sections from lecture 1's rotations to the pick-and-place finale; every printed claim
//! is checked as it is printed, and a failed check is an error (exit code 1), so the tour doubles
//! as a smoke test. `--list` lists the sections, `--section N` runs one, `--out DIR` says where
//! the pictures and report.html go.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Result, ensure};
use linkwork::geometry::{
    FrameGraph, Motion, Point3, Pose, Rpy, TransformEquation, Vector3, differential, quaternion,
    rotation, so3,
};

use crate::format;
use report::{Pictures, Progress, Tee, section, write_html};

mod architectures;
mod control;
mod dynamics;
mod finale;
mod kinematics;
mod planning;
mod report;
mod trajectory;
mod walking;
use linkwork::description::robots;
use linkwork::description::urdf::UrdfOptions;

const DEG: f64 = core::f64::consts::PI / 180.0;

/// A section of the tour: its number, a short name for `--list`, what runs it, and about how
/// long it takes in a release build on a 2-core machine (s; for the progress bar).
type Section = (usize, &'static str, fn(&mut dyn Write, &mut Pictures) -> Result<()>, f64);

/// The sections in order.
const SECTIONS: &[Section] = &[
    (1, "orientation: RPY, matrices, quaternions, axis–angle", rotations, 0.5),
    (2, "homogeneous transforms and their inverse", transforms, 0.5),
    (3, "the grasp equation Z·T6·E = B·G", grasp, 0.5),
    (4, "differential motion", differential_motion, 0.5),
    (5, "robot description: DH tables and URDF", description, 0.5),
    (6, "forward kinematics and the Jacobian of the PUMA 560", kinematics::forward, 0.5),
    (7, "inverse kinematics: the PUMA's eight solutions", kinematics::inverse, 0.5),
    (8, "singularities and manipulability", kinematics::singularities, 0.5),
    (9, "dynamics of the PUMA 560 along a motion", dynamics::torques, 0.5),
    (10, "trajectories: trapezoid vs jerk-limited", trajectory::profiles, 0.5),
    (11, "time-optimal path parameterisation with torque limits", trajectory::time_optimal, 0.5),
    (12, "walking: ZMP preview control and the biped on rapier", walking::walk, 5.0),
    (
        13,
        "control: PD, PD + gravity, computed torque; the PUMA's two rates",
        control::control_loops,
        0.5,
    ),
    (14, "simulated hardware: the same controller on rapier", control::simulated, 0.5),
    (15, "planning: C-space, visibility graph, RRT-Connect for the PUMA", planning::planning, 2.0),
    (
        16,
        "architectures: CMAC, subsumption, fuzzy behaviour fusion",
        architectures::architectures,
        1.0,
    ),
    (17, "finale: the PUMA picks a box and places it on a shelf", finale::pick_and_place, 2.0),
];

/// `linkwork demo [--list | --section N]`.
#[derive(clap::Args, Debug)]
pub(crate) struct DemoArgs {
    /// List the sections and exit.
    #[arg(long)]
    list: bool,
    /// Run only section N.
    #[arg(long)]
    section: Option<usize>,
    /// Write every picture (SVG) and report.html (the pictures with the printed text) into DIR
    /// (default: linkwork-demo in the system's temporary directory).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub(crate) fn run(args: &DemoArgs, out: &mut dyn Write) -> Result<()> {
    if args.list {
        for (n, name, _, _) in SECTIONS {
            writeln!(out, "{n:>2}  {name}")?;
        }
        return Ok(());
    }
    let sections: Vec<&Section> = match args.section {
        Some(n) => match SECTIONS.iter().find(|s| s.0 == n) {
            Some(s) => vec![s],
            None => anyhow::bail!("no section {n}: the demo has sections 1–{}", SECTIONS.len()),
        },
        None => SECTIONS.iter().collect(),
    };
    let dir = args.out.clone().unwrap_or_else(|| std::env::temp_dir().join("linkwork-demo"));
    let mut pictures = Pictures::into_dir(&dir)?;
    let mut tee = Tee { out, text: Vec::new() };
    if args.section.is_none() {
        writeln!(
            tee,
            "linkwork demo — a guided tour of the course: spatial maths, robot descriptions, kinematics, dynamics, trajectories, walking, control, simulated hardware, planning, the architectures, and a pick and place"
        )?;
        writeln!(
            tee,
            "Every number below is computed by linkwork and checked as it is printed.\n"
        )?;
    }
    for (_, name, section, typical) in sections {
        let _progress = Progress::start(name, *typical);
        section(&mut tee, &mut pictures)?;
    }
    let text = String::from_utf8_lossy(&tee.text).into_owned();
    let html = write_html(&dir, &text, &pictures)?;
    if args.section.is_none() || args.out.is_some() {
        let n = pictures.written.len();
        writeln!(tee.out, "{n} pictures and the report: {}", html.display())?;
    }
    if args.section.is_none() {
        writeln!(
            tee.out,
            "All checks passed. Try `linkwork run examples/programs/pick_place.json --backend rapier`, `linkwork info puma560`, `linkwork fk puma560 --q 0 0.5 -0.3 0 0.7 0 --frame tool --jacobian world`, `linkwork ik ur5 --frame tool --xyz-rpy 0.4 0.2 0.3 3.1 0 0 --all`, `linkwork traj examples/traj/jerk_limited.json --svg plot.svg` or `linkwork walk --backend sim --svg walk.svg` (docs/cli.md) next; `linkwork demo --list` lists the sections, `--section N` runs one."
        )?;
    }
    Ok(())
}

fn rotations(out: &mut dyn Write, _: &mut Pictures) -> Result<()> {
    section(out, "1. Orientation: roll, pitch, yaw → matrix → quaternion → axis–angle → back")?;
    let rpy = Rpy::new(10.0 * DEG, 20.0 * DEG, 30.0 * DEG)?;
    writeln!(out, "roll φ = 10°, pitch θ = 20°, yaw ψ = 30°;  R = Rz(ψ)·Ry(θ)·Rx(φ):")?;
    let r = rpy.to_rotation();
    writeln!(out, "{}", format::rows(&format::matrix3_rows(r.matrix()), 6, 4))?;
    let product = rotation::rot_z(rpy.yaw) * rotation::rot_y(rpy.pitch) * rotation::rot_x(rpy.roll);
    let diff = (product.matrix() - r.matrix()).abs().max();
    writeln!(out, "  the notes' expanded matrix equals the product of Rz, Ry, Rx to {diff:.1e}")?;
    ensure!(diff < 1e-15, "expanded RPY matrix differs from the product by {diff}");
    let [n, o, a] = rotation::nao(&r);
    writeln!(
        out,
        "  n = {}, o = {}, a = {}",
        format::vector(n.as_slice(), 4),
        format::vector(o.as_slice(), 4),
        format::vector(a.as_slice(), 4)
    )?;

    let q = quaternion::quaternion_from_rotation(&r);
    writeln!(
        out,
        "quaternion [x, y, z, w] = {}",
        format::vector(&quaternion::quaternion_to_xyzw(&q), 6)
    )?;
    let (axis, angle) = so3::to_axis_angle(&r);
    writeln!(
        out,
        "axis–angle: k = {}, θ = {:.6}° ",
        format::vector(axis.as_slice(), 6),
        angle / DEG
    )?;
    let from_axis = rotation::rot_axis(&axis, angle)?;
    let back = Rpy::from_rotation(&from_axis).angles;
    let back_deg = [back.roll / DEG, back.pitch / DEG, back.yaw / DEG];
    writeln!(out, "Rot(k, θ) (versine form) → rpy = {}°", format::vector(&back_deg, 9))?;
    let err =
        (back_deg[0] - 10.0).abs().max((back_deg[1] - 20.0).abs()).max((back_deg[2] - 30.0).abs());
    ensure!(err < 1e-12, "round trip lost {err}°");
    writeln!(out, "  round trip rpy → R → q → (k, θ) → R → rpy is exact to {err:.1e}°")?;

    let locked = Rpy::from_rotation(&Rpy::new(10.0 * DEG, 90.0 * DEG, 30.0 * DEG)?.to_rotation());
    let l = locked.angles;
    writeln!(
        out,
        "gimbal lock: rpy (10°, 90°, 30°) decomposes to ({:.3}°, {:.3}°, {:.3}°), gimbal_lock = {}",
        l.roll / DEG,
        l.pitch / DEG,
        l.yaw / DEG,
        locked.gimbal_lock
    )?;
    writeln!(
        out,
        "  (at pitch ±90° only roll − yaw is defined: linkwork sets yaw = 0 and says so)\n"
    )?;
    ensure!(
        locked.gimbal_lock && l.yaw == 0.0 && ((l.roll / DEG) + 20.0).abs() < 1e-9,
        "gimbal lock not handled"
    );
    Ok(())
}

fn transforms(out: &mut dyn Write, _: &mut Pictures) -> Result<()> {
    section(out, "2. Homogeneous transforms and their inverse")?;
    let t = Pose::translation_xyz(0.4, -0.1, 0.3)
        * Pose::from_rotation(rotation::rot_z(30.0 * DEG))
        * Pose::from_rotation(rotation::rot_x(90.0 * DEG));
    writeln!(out, "T = Trans(0.4, −0.1, 0.3)·Rz(30°)·Rx(90°):")?;
    writeln!(out, "{}", format::rows(&format::matrix4_rows(&t.to_matrix4()), 6, 4))?;
    let notes = t.inverse_from_columns();
    writeln!(out, "T⁻¹ by the notes' formula (rows rᵢᵀ, last column −pᵀ·rᵢ):")?;
    writeln!(out, "{}", format::rows(&format::matrix4_rows(&notes.to_matrix4()), 6, 4))?;
    let general = t.to_matrix4().try_inverse().unwrap_or_default();
    let d = (notes.to_matrix4() - general).abs().max();
    let id = (t * notes).distance(&Pose::identity());
    writeln!(
        out,
        "  equals the general 4×4 inverse to {d:.1e}; T·T⁻¹ = I to {:.1e} m, {:.1e} rad",
        id.0, id.1
    )?;
    ensure!(d < 1e-14 && id.0 < 1e-15, "inverse formula disagrees");
    let p = Point3::new(0.0, 0.0, 0.1);
    let p0 = t.transform_point(&p);
    writeln!(
        out,
        "a point 0.1 m along the moved frame's z lies at {} in the reference frame\n",
        format::vector(p0.coords.as_slice(), 6)
    )?;
    Ok(())
}

fn grasp(out: &mut dyn Write, _: &mut Pictures) -> Result<()> {
    section(out, "3. The grasp equation Z·T6·E = B·G")?;
    let z = Pose::translation_xyz(0.0, 0.0, 0.8); // world → manipulator base (on a table)
    let e = Pose::translation_xyz(0.0, 0.0, 0.12); // manipulator end → end effector (gripper)
    let b = Pose::new(rotation::rot_z(45.0 * DEG), Vector3::new(0.5, 0.3, 0.75)); // world → object
    let g = Pose::new(rotation::rot_x(180.0 * DEG), Vector3::new(0.0, 0.0, 0.05)); // object → grasp
    writeln!(
        out,
        "Z: world → base, E: end → effector, B: world → object, G: object → effector (grasp)"
    )?;
    let mut graph = FrameGraph::new();
    graph.add_transform("world", "base", z)?;
    graph.add_transform("end", "effector", e)?;
    graph.add_transform("world", "object", b)?;
    graph.add_transform("object", "effector", g)?;
    graph.add_unknown("base", "end")?;
    let s = graph.solve()?;
    writeln!(out, "T6 = Z⁻¹·B·G·E⁻¹ (solved through {}):", s.path.join(" → "))?;
    writeln!(out, "{}", format::rows(&format::matrix4_rows(&s.pose.to_matrix4()), 6, 4))?;
    let direct = z.inverse() * b * g * e.inverse();
    let d = s.pose.distance(&direct);
    writeln!(
        out,
        "  equals the closed form to {:.1e} m; loop residual {:.1e} m, {:.1e} rad",
        d.0, s.residual.translation, s.residual.rotation
    )?;
    ensure!(d.0 < 1e-14 && d.1 < 1e-14, "frame graph disagrees with the closed form");

    let mut eq = TransformEquation::new(&["Z", "T6", "E"], &["B", "G"])?;
    for (name, x) in [("Z", z), ("T6", s.pose), ("E", e), ("G", g)] {
        eq.set(name, x)?;
    }
    let (name, solved_b) = eq.solve()?;
    let (dt, dr) = solved_b.distance(&b);
    writeln!(
        out,
        "where is the object, seen by the robot? {name} = Z·T6·E·G⁻¹ at {} m",
        format::vector(solved_b.translation.as_slice(), 6)
    )?;
    writeln!(out, "  recovers the object pose to {dt:.1e} m, {dr:.1e} rad\n")?;
    ensure!(dt < 1e-14 && dr < 1e-14, "B not recovered");
    Ok(())
}

fn differential_motion(out: &mut dyn Write, _: &mut Pictures) -> Result<()> {
    section(out, "4. Differential motion (lecture 4): Δ, dH = Δ·H and dH = H·Δ")?;
    let d = Motion::new(Vector3::new(1e-3, 0.0, 2e-3), Vector3::new(0.0, 0.0, 1e-3));
    writeln!(out, "d = [1, 0, 2] mm, δ = [0, 0, 1] mrad;  Δ =")?;
    writeln!(
        out,
        "{}",
        format::rows(&format::matrix4_rows(&differential::delta_matrix(&d)), 6, 4)
    )?;
    let h = Pose::new(rotation::rot_y(90.0 * DEG), Vector3::new(0.5, 0.0, 0.2));
    let in_h = differential::to_frame(&d, &h);
    writeln!(
        out,
        "the same motion in frame H (Paul's ᵀd, ᵀδ): d = {} mm, δ = {} mrad",
        format::vector((in_h.linear * 1e3).as_slice(), 4),
        format::vector((in_h.angular * 1e3).as_slice(), 4)
    )?;
    let diff = (differential::dh_fixed(&d, &h) - differential::dh_object(&h, &in_h)).abs().max();
    writeln!(out, "  Δ·H (fixed frame) = H·ᵀΔ (object frame) to {diff:.1e}\n")?;
    ensure!(diff < 1e-15, "differential motion frames disagree");
    Ok(())
}

fn description(out: &mut dyn Write, _: &mut Pictures) -> Result<()> {
    section(out, "5. Robot description (lectures 2–3): DH tables and URDF")?;
    let puma =
        robots::dh_table("puma560")?.ok_or_else(|| anyhow::anyhow!("puma560 has no DH table"))?;
    writeln!(out, "PUMA 560, classic DH  A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i):")?;
    writeln!(out, "    joint      a (m)   α (°)      d (m)   limits (°)")?;
    for (i, l) in puma.links.iter().enumerate() {
        let [lo, hi] = l.qlim.unwrap_or([f64::NAN; 2]);
        writeln!(
            out,
            "    {:>5}  {:>9.4}  {:>6.1}  {:>9.5}   [{:.0}, {:.0}]",
            i + 1,
            l.a,
            l.alpha / DEG,
            l.d,
            lo / DEG,
            hi / DEG
        )?;
    }
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let chain: Vec<&str> = model.joints()[1..].iter().map(|j| j.name.as_str()).collect();
    writeln!(
        out,
        "its URDF (robots/puma560.urdf): {} links, {} joints ({} moving: {}), {} frames, {:.2} kg",
        model.description().links.len(),
        model.description().joints.len(),
        chain.len(),
        chain.join(" → "),
        model.frames().len(),
        model.total_mass()
    )?;
    let quick = robots::dh_table("quickshot")?
        .ok_or_else(|| anyhow::anyhow!("quickshot has no DH table"))?;
    let q = [30.0 * DEG, -45.0 * DEG, 60.0 * DEG, 10.0 * DEG];
    let t6 = quick.forward(&q);
    writeln!(out, "Quickshot T6 = A1·A2·A3·A4 at θ = (30°, −45°, 60°, 10°), lengths in m:")?;
    writeln!(out, "{}", format::rows(&format::matrix4_rows(&t6.to_matrix4()), 6, 4))?;
    let arm = robots::load("quickshot", &UrdfOptions::default())?.model;
    let mut full = arm.neutral();
    full[..4].copy_from_slice(&q);
    let from_urdf = arm.frame_pose_at(&full, arm.frame_index("tool")?);
    let (dt, dr) = from_urdf.distance(&t6);
    writeln!(
        out,
        "  the URDF model's tool frame gives the same pose to {dt:.1e} m, {dr:.1e} rad\n"
    )?;
    ensure!(dt < 1e-14 && dr < 1e-14, "the Quickshot URDF disagrees with its DH table");
    Ok(())
}
