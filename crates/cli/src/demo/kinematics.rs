//! The kinematics part of `linkwork demo` (lectures 3–5): forward kinematics and the Jacobian of
//! the PUMA 560, its eight inverse-kinematics solutions, singularities and manipulability along a
//! motion. Every claim is checked as it is printed.

use std::io::Write;

use anyhow::{Result, anyhow, ensure};
use linkwork::description::urdf::UrdfOptions;
use linkwork::description::{JointKind, Model, robots};
use linkwork::geometry::Pose;
use linkwork::geometry::nalgebra::Matrix6xX;
use linkwork::kinematics::analytic::ClosedForm;
use linkwork::kinematics::ik::{IkOptions, IkSolver};
use linkwork::kinematics::jacobian_analysis::{
    SingularityKind, classify_singularity, manipulability, singularity,
};
use linkwork::kinematics::reachable::sample_reachable;
use linkwork::kinematics::{Data, Reference, compute_frame_jacobian, forward_kinematics_frames};

use super::report::{Pictures, section};
use crate::format;
use crate::plot::{self, Cloud, Panel};

const DEG: f64 = core::f64::consts::PI / 180.0;

fn puma() -> Result<(Model, usize)> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let tool = model.frame_index("tool")?;
    Ok((model, tool))
}

fn jacobian(model: &Model, data: &mut Data, q: &[f64], frame: usize) -> Matrix6xX<f64> {
    let mut j = Matrix6xX::zeros(model.nv());
    compute_frame_jacobian(model, data, q, frame, Reference::LocalWorldAligned, &mut j);
    j
}

pub(super) fn forward(out: &mut dyn Write, _: &mut Pictures) -> Result<()> {
    section(out, "6. Forward kinematics and the Jacobian of the PUMA 560 (lectures 3–4)")?;
    let (model, tool) = puma()?;
    let mut data = Data::new(&model);
    let q = [20.0 * DEG, -30.0 * DEG, 15.0 * DEG, 40.0 * DEG, 50.0 * DEG, -60.0 * DEG];
    forward_kinematics_frames(&model, &mut data, &q);
    let t6 = data.frame_in_world[tool];
    writeln!(out, "q = (20°, −30°, 15°, 40°, 50°, −60°): T6 =")?;
    writeln!(out, "{}", format::rows(&format::matrix4_rows(&t6.to_matrix4()), 6, 4))?;
    let table = robots::dh_table("puma560")?.ok_or_else(|| anyhow!("puma560 has no DH table"))?;
    let (dt, dr) = table.forward(&q).distance(&t6);
    writeln!(out, "  = A1·A2·…·A6 of the DH table to {dt:.1e} m, {dr:.1e} rad")?;
    ensure!(dt < 1e-14 && dr < 1e-14, "the URDF and DH PUMA disagree");
    // The notes' column formulas: J_i = [z_{i−1} × (o_n − o_{i−1}); z_{i−1}].
    let j = jacobian(&model, &mut data, &q, tool);
    let o_n = t6.translation;
    let mut worst = 0.0f64;
    for i in 1..=6 {
        let x = data.joint_in_world[i];
        let axis = match &model.joint(i).kind {
            JointKind::Revolute(a) => a.unit().into_inner(),
            _ => return Err(anyhow!("the PUMA's joints are revolute")),
        };
        let z = x.rotation * axis;
        let lin = z.cross(&(o_n - x.translation));
        for r in 0..3 {
            worst = worst.max((j[(r, i - 1)] - lin[r]).abs()).max((j[(r + 3, i - 1)] - z[r]).abs());
        }
    }
    writeln!(out, "the geometric Jacobian J (world axes at the tool, rows vx vy vz ωx ωy ωz):")?;
    let rows: Vec<Vec<f64>> = (0..6).map(|r| (0..6).map(|c| j[(r, c)]).collect()).collect();
    writeln!(out, "{}", format::rows(&rows, 4, 4))?;
    writeln!(
        out,
        "  equals the column formulas z_(i−1) × (o_n − o_(i−1)), z_(i−1) to {worst:.1e}"
    )?;
    ensure!(worst < 1e-14, "Jacobian columns differ from the notes' formulas by {worst}");
    // Lecture 4: a small joint change moves the tool by J·dq.
    let dq = [1e-6, -2e-6, 1.5e-6, 1e-6, -1e-6, 2e-6];
    let moved: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + b).collect();
    forward_kinematics_frames(&model, &mut data, &moved);
    let d = data.frame_in_world[tool].translation - o_n;
    let predicted =
        j.fixed_rows::<3>(0) * linkwork::geometry::nalgebra::DVector::from_column_slice(&dq);
    let err = (d - predicted).norm() / d.norm();
    writeln!(
        out,
        "  dq ~ 1e-6 rad moves the tool by d = J·dq to {:.1e} relative (second order)\n",
        err
    )?;
    ensure!(err < 1e-4, "J·dq does not predict the motion ({err})");
    Ok(())
}

pub(super) fn inverse(out: &mut dyn Write, _: &mut Pictures) -> Result<()> {
    section(out, "7. Inverse kinematics: the PUMA's eight solutions (lecture 3)")?;
    let (model, tool) = puma()?;
    let mut data = Data::new(&model);
    let q0 = [2.11, 0.93, -0.32, -0.91, 0.53, 1.9];
    forward_kinematics_frames(&model, &mut data, &q0);
    let target: Pose = data.frame_in_world[tool];
    let table = robots::dh_table("puma560")?.ok_or_else(|| anyhow!("puma560 has no DH table"))?;
    let closed = ClosedForm::new(&model, &table, tool)?;
    let solutions = closed.solve(&target)?;
    writeln!(out, "target: the tool pose at q = {} rad", format::vector(&q0, 2))?;
    writeln!(out, "    ARM    ELBOW  WRIST  limits   θ1 … θ6 (°)")?;
    let mut worst = 0.0f64;
    for s in solutions.as_slice() {
        let deg: Vec<f64> = s.q.iter().map(|v| v / DEG).collect();
        writeln!(
            out,
            "    {:<6} {:<6} {:<6} {:<8} {}",
            if s.config.arm > 0 { "RIGHT" } else { "LEFT" },
            if s.config.elbow > 0 { "ABOVE" } else { "BELOW" },
            if s.config.wrist > 0 { "DOWN" } else { "UP" },
            if s.within_limits { "ok" } else { "outside" },
            format::vector(&deg, 1)
        )?;
        forward_kinematics_frames(&model, &mut data, &s.q);
        let (dt, dr) = data.frame_in_world[tool].distance(&target);
        worst = worst.max(dt).max(dr);
    }
    ensure!(solutions.len() == 8, "expected 8 solutions, got {}", solutions.len());
    writeln!(out, "  each reproduces the target to {worst:.1e} (m, rad)")?;
    ensure!(worst < 1e-9, "a closed-form solution misses the target by {worst}");
    // The wrist flip pairs: (θ4 + π, −θ5, θ6 + π).
    let wrap = |a: f64| {
        (a + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU) - core::f64::consts::PI
    };
    let all = solutions.as_slice();
    let flips = all
        .iter()
        .filter(|a| {
            all.iter().any(|b| {
                a.config.arm == b.config.arm
                    && a.config.elbow == b.config.elbow
                    && a.config.wrist != b.config.wrist
                    && wrap(b.q[3] - a.q[3] - core::f64::consts::PI).abs() < 1e-9
                    && (b.q[4] + a.q[4]).abs() < 1e-9
                    && wrap(b.q[5] - a.q[5] - core::f64::consts::PI).abs() < 1e-9
            })
        })
        .count();
    writeln!(out, "  the WRIST pairs are the flip (θ4 + π, −θ5, θ6 + π): {flips} of 8")?;
    ensure!(flips == 8, "only {flips} solutions have a flipped partner");
    let mut solver = IkSolver::new(&model, IkOptions::default())?;
    let report = solver.solve(&model, tool, &target, &model.neutral())?;
    let q = solver.solution();
    let same = all.iter().any(|s| s.q.iter().zip(q).all(|(a, b)| wrap(a - b).abs() < 1e-6));
    writeln!(
        out,
        "numerical IK from q = 0: {} in {} iterations ({} restarts), error {:.1e} m, {:.1e} rad — one of the eight: {same}\n",
        if report.converged { "converged" } else { "failed" },
        report.iterations,
        report.restarts,
        report.position_error,
        report.orientation_error
    )?;
    ensure!(report.converged && same, "numerical IK did not land on a closed-form solution");
    Ok(())
}

pub(super) fn singularities(out: &mut dyn Write, pictures: &mut Pictures) -> Result<()> {
    section(out, "8. Singularities and manipulability (lecture 4)")?;
    let (model, tool) = puma()?;
    let mut data = Data::new(&model);
    let q = [0.3, -0.5, 0.2, 0.4, 0.0, 0.2];
    let j = jacobian(&model, &mut data, &q, tool);
    let s = singularity(&j, 1e-9);
    let p = data.joint_in_world[6].translation;
    let kind = classify_singularity(&s, 6, &data.joint_in_world[1].translation, &p);
    let joints: Vec<String> = s.dependent.iter().map(|c| format!("θ{}", c + 1)).collect();
    writeln!(
        out,
        "PUMA with θ5 = 0: rank {} of 6 (σ_min = {:.1e}); the dependent joints are {} (axes 4 and 6 line up); {:?} singularity",
        s.rank,
        s.singular_values.last().copied().unwrap_or(0.0),
        joints.join(" and "),
        kind
    )?;
    ensure!(
        s.rank == 5 && s.dependent == [3, 5] && kind == SingularityKind::Internal,
        "wrist singularity not found: {s:?}"
    );
    let arm = robots::load("planar2r", &UrdfOptions::default())?.model;
    let tip = arm.frame_index("tool")?;
    let mut arm_data = Data::new(&arm);
    let j2 = jacobian(&arm, &mut arm_data, &[0.7, 0.0], tip);
    // The task is the tip's position in the plane: keep the rows vx and vy.
    let mut jxy = Matrix6xX::zeros(2);
    for r in 0..2 {
        for c in 0..2 {
            jxy[(r, c)] = j2[(r, c)];
        }
    }
    let s2 = singularity(&jxy, 1e-9);
    let p2 = linkwork::kinematics::frame_pose(&arm, &arm_data, tip).translation;
    let kind2 = classify_singularity(&s2, 2, &arm_data.joint_in_world[1].translation, &p2);
    writeln!(
        out,
        "planar 2R stretched out (θ2 = 0): rank {} of 2, {:?} singularity (the tip cannot move outwards)",
        s2.rank, kind2
    )?;
    ensure!(
        s2.rank == 1 && kind2 == SingularityKind::Boundary,
        "stretched 2R arm not a boundary singularity"
    );
    writeln!(
        out,
        "manipulability as the PUMA's wrist closes (θ5 → 0), q = (0.3, −0.5, 0.2, 0.4, θ5, 0.2):"
    )?;
    writeln!(out, "    θ5 (°)   Yoshikawa w   σ_min      1/cond")?;
    let mut last = f64::INFINITY;
    for deg in [60.0, 40.0, 20.0, 10.0, 5.0, 1.0, 0.0] {
        let mut qk = q;
        qk[4] = deg * DEG;
        let m = manipulability(&jacobian(&model, &mut data, &qk, tool));
        writeln!(
            out,
            "    {deg:>6.1}   {:>11.3e}   {:>8.2e}   {:>8.2e}",
            m.yoshikawa, m.min_singular_value, m.inverse_condition
        )?;
        ensure!(m.yoshikawa < last, "manipulability did not fall as the wrist closed");
        last = m.yoshikawa;
    }
    writeln!(out, "  w falls to {last:.1e} at θ5 = 0: the Jacobian cannot be inverted there")?;
    ensure!(last < 1e-15, "manipulability at the singularity is {last}");
    // The manipulability along a path through the singularity (θ5 from 60° to −30° in 3 s), and
    // the reachable workspace of the tool, seen from the top and the side.
    let (times, (w, inverse)): (Vec<f64>, (Vec<f64>, Vec<f64>)) = (0..=300)
        .map(|k| {
            let t = k as f64 * 0.01;
            let mut qk = q;
            qk[4] = (60.0 - 30.0 * t) * DEG;
            let m = manipulability(&jacobian(&model, &mut data, &qk, tool));
            (t, (m.yoshikawa, m.inverse_condition))
        })
        .unzip();
    pictures.add("puma_manipulability.svg", "The PUMA's manipulability along a path through the wrist singularity at t = 2 s (section 8)", || {
        let panels = [
            Panel::new("Yoshikawa w", "m³", vec![w.clone()]),
            Panel::new("σ_min / σ_max", "1", vec![inverse.clone()]),
        ];
        Ok(plot::svg("PUMA 560: θ5 from 60° to −30°", &times, &panels, &["manipulability".to_owned()]))
    })?;
    let mut rng = linkwork::geometry::random::Rng::seed_from_u64(8);
    let cloud = sample_reachable(&model, &mut data, tool, 4000, &mut rng)?;
    let reach = cloud.points.iter().map(|p| p.x.hypot(p.y)).fold(0.0, f64::max);
    writeln!(
        out,
        "the tool's reachable workspace, 4000 random configurations: it reaches {reach:.3} m out from the base's axis\n"
    )?;
    ensure!(reach > 0.8 && reach < 1.2, "implausible PUMA reach {reach}");
    pictures.add(
        "puma_workspace.svg",
        "The PUMA's reachable workspace: 4000 tool positions from the top and the side (section 8)",
        || {
            let views = [
                Cloud {
                    title: "top (x–y)",
                    x: "x (m)",
                    y: "y (m)",
                    points: cloud.points.iter().map(|p| [p.x, p.y]).collect(),
                },
                Cloud {
                    title: "side (x–z)",
                    x: "x (m)",
                    y: "z (m)",
                    points: cloud.points.iter().map(|p| [p.x, p.z]).collect(),
                },
            ];
            Ok(plot::scatter("PUMA 560: where the tool reaches", &views))
        },
    )?;
    Ok(())
}
