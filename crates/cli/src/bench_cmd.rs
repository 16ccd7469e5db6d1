//! `linkwork bench kinematics ROBOT` and `linkwork bench dynamics ROBOT`: a quick timing of the
//! kinematics or dynamics calls on this machine,
//! without criterion (for the statistics and the side-by-side references use
//! `cargo xtask bench` and `cargo xtask bench-compare`).

use std::hint::black_box;
use std::io::Write;
use std::time::Instant;

use anyhow::Result;
use clap::{Args, Subcommand};
use linkwork::description::RootJoint;
use linkwork::geometry::Pose;
use linkwork::geometry::nalgebra::Matrix6xX;
use linkwork::geometry::random::Rng;
use linkwork::kinematics::analytic::ClosedForm;
use linkwork::kinematics::ik::{IkOptions, IkSolver};
use linkwork::kinematics::{
    Data, Reference, compute_frame_jacobian, compute_joint_jacobians, forward_kinematics,
    forward_kinematics_frames, frame_pose,
};
use serde::Serialize;

use crate::description_cmd::load_robot;

#[derive(Subcommand, Debug)]
pub(crate) enum BenchCommand {
    /// Medians (ns per call) of forward kinematics, all joint Jacobians, one frame Jacobian, and
    /// closed-form and numerical inverse kinematics.
    Kinematics(KinematicsArgs),
    /// Medians (ns per call) of RNEA, nonlinear effects, gravity, CRBA, ABA, M⁻¹ and forward
    /// kinematics, cycling through 16 random states.
    Dynamics(DynamicsArgs),
    /// Medians (ns per call) of building trajectories — jerk-limited 7-DoF state-to-state
    /// motions, synchronised trapezoids, a cubic spline, a B-spline, a time-optimal traversal of
    /// a spline path — and of sampling one.
    Trajectory(TrajectoryArgs),
    /// Medians (ns per call) of the joint-space controllers' updates (PD, PD + gravity, computed
    /// torque) and of a controller-manager tick on the forward-dynamics plant.
    Control(ControlArgs),
}

#[derive(Args, Debug)]
pub(crate) struct ControlArgs {
    /// A URDF file, a DH table (.json) or a built-in robot name (with inertias, fixed base).
    robot: String,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
pub(crate) struct TrajectoryArgs {
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
pub(crate) struct DynamicsArgs {
    #[command(flatten)]
    robot: crate::dynamics_cmd::RobotArg,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
pub(crate) struct KinematicsArgs {
    /// A URDF file, a DH table (.json), or a built-in robot name.
    robot: String,
    /// The frame of the Jacobian and IK (default: `tool` if the robot has one, else the last
    /// frame).
    #[arg(long)]
    frame: Option<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct Row {
    name: &'static str,
    median_ns: f64,
    samples: usize,
    calls_per_sample: usize,
}

/// The median over samples of the time per call of `f`, each sample a batch sized to take
/// about 2 ms (after 50 ms of warm-up).
fn time_per_call(mut f: impl FnMut()) -> (f64, usize, usize) {
    let warm = Instant::now();
    let mut calls = 0usize;
    while warm.elapsed().as_secs_f64() < 0.05 {
        f();
        calls += 1;
    }
    let per_call = 0.05 / calls.max(1) as f64;
    let batch = ((2e-3 / per_call) as usize).max(1);
    let samples = 31;
    let mut times: Vec<f64> = (0..samples)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..batch {
                f();
            }
            t.elapsed().as_secs_f64() * 1e9 / batch as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    (times[samples / 2], samples, batch)
}

pub(crate) fn run(command: &BenchCommand, out: &mut dyn Write) -> Result<()> {
    match command {
        BenchCommand::Kinematics(args) => kinematics(args, out),
        BenchCommand::Dynamics(args) => dynamics(args, out),
        BenchCommand::Trajectory(args) => trajectory(args, out),
        BenchCommand::Control(args) => control(args, out),
    }
}

fn control(args: &ControlArgs, out: &mut dyn Write) -> Result<()> {
    use linkwork::control::{
        Controller, ControllerManager, DynamicsSystem, Hardware, JointController, JointGains,
        JointLaw,
    };
    use linkwork::trajectory::Sinusoid;
    let model =
        crate::description_cmd::load_robot(&args.robot, linkwork::description::RootJoint::Fixed)?
            .model;
    let n = model.nv();
    // The size first (the dynamics buffers of the plant grow with nv²), then the plant, which
    // names what it cannot drive (no moving joints, a floating base).
    if n > crate::dynamics_cmd::MAX_NV {
        anyhow::bail!(
            "{} has nv = {n}: this benchmark takes robots up to nv = {} (the dynamics buffers \
             grow with nv²); use the linkwork-control library for larger ones",
            model.name(),
            crate::dynamics_cmd::MAX_NV
        );
    }
    let plant = DynamicsSystem::new(model.clone())?;
    let reference = || -> Result<Box<Sinusoid>> {
        let c: Vec<f64> = (0..n).map(|k| 0.1 * k as f64).collect();
        let w: Vec<f64> = (0..n).map(|k| 1.0 + 0.3 * k as f64).collect();
        Ok(Box::new(Sinusoid::new(&c, &vec![0.3; n], &w, &vec![0.0; n], 1e6)?))
    };
    let gains = JointGains::natural(20.0, 1.0);
    let state: Vec<f64> = (0..2 * n).map(|k| 0.05 * k as f64).collect();
    let mut command = vec![0.0; n];
    let mut rows = Vec::new();
    let mut failure: Option<String> = None;
    for (name, law) in [
        ("pd_update", JointLaw::Pd),
        ("pd_gravity_update", JointLaw::PdGravity),
        ("computed_torque_update", JointLaw::ComputedTorque),
    ] {
        let mut c = JointController::new("c", law, gains, model.clone(), reference()?)?;
        c.on_activate(&state)?;
        let mut t = 0.0;
        let (median_ns, samples, calls_per_sample) = time_per_call(|| {
            t += 1e-3;
            if let Err(e) = black_box(c.update(t, 1e-3, &state, &mut command)) {
                failure.get_or_insert_with(|| format!("{name}: {e}"));
            }
        });
        rows.push(Row { name, median_ns, samples, calls_per_sample });
    }
    let mut hw = Hardware::new(plant)?;
    hw.configure()?;
    hw.activate()?;
    let mut m = ControllerManager::new(hw, 1000.0)?;
    let c =
        JointController::new("ctc", JointLaw::ComputedTorque, gains, model.clone(), reference()?)?;
    let id = m.load(Box::new(c), 1)?;
    m.activate(id)?;
    let (median_ns, samples, calls_per_sample) = time_per_call(|| {
        if let Err(e) = black_box(m.tick()) {
            failure.get_or_insert_with(|| format!("tick: {e}"));
        }
    });
    rows.push(Row { name: "manager_tick_rk4", median_ns, samples, calls_per_sample });
    if let Some(why) = failure {
        anyhow::bail!("{}: on the benchmark's states, {why}", model.name());
    }
    if args.json {
        let doc = serde_json::json!({
            "robot": model.name(), "nv": n, "unit": "ns per call (median)", "results": rows
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        return Ok(());
    }
    writeln!(out, "{} (nv = {n}), control, median ns per call on this machine:", model.name())?;
    for r in &rows {
        writeln!(out, "  {:<24} {:>12.1}", r.name, r.median_ns)?;
    }
    Ok(())
}

fn trajectory(args: &TrajectoryArgs, out: &mut dyn Write) -> Result<()> {
    use linkwork::trajectory::{
        BSpline, CubicSpline, JerkLimited, JerkLimits, Sample, State, Synchronization, TimeOptimal,
        Trajectory, TrapezoidMove, WaypointVelocities,
    };
    let mut rng = Rng::seed_from_u64(2);
    let mut vector =
        |lo: f64, hi: f64| -> Vec<f64> { (0..7).map(|_| rng.uniform_range(lo, hi)).collect() };
    // 32 random problems between states whose velocities and accelerations are within reach of
    // the limits (half of each limit at most).
    let cases: Vec<(State, State, JerkLimits)> = (0..32)
        .map(|_| {
            let limits = JerkLimits {
                velocity: vector(0.5, 3.0),
                acceleration: vector(0.5, 6.0),
                jerk: vector(2.0, 40.0),
            };
            let scaled = |v: Vec<f64>, l: &[f64], f: f64| -> Vec<f64> {
                v.iter().zip(l).map(|(x, m)| x * m * f).collect()
            };
            let start = State {
                position: vector(-3.0, 3.0),
                velocity: scaled(vector(-1.0, 1.0), &limits.velocity, 0.5),
                acceleration: scaled(vector(-1.0, 1.0), &limits.acceleration, 0.2),
            };
            let target = State::at_rest(&vector(-3.0, 3.0));
            (start, target, limits)
        })
        .collect();
    let mut rows = Vec::new();
    let mut push = |name, (median_ns, samples, calls_per_sample)| {
        rows.push(Row { name, median_ns, samples, calls_per_sample })
    };
    let mut k = 0;
    let mut failed = 0usize;
    push(
        "jerk_limited_7dof",
        time_per_call(|| {
            let (s, t, l) = &cases[k];
            k = (k + 1) % cases.len();
            failed +=
                usize::from(black_box(JerkLimited::new(s, t, l, Synchronization::Time)).is_err());
        }),
    );
    if failed > 0 {
        anyhow::bail!("{failed} jerk-limited problems failed");
    }
    let (s, t, l) = &cases[0];
    let motion = JerkLimited::new(s, t, l, Synchronization::Time)?;
    let mut sample = Sample::zeros(7);
    let mut time = 0.0;
    push(
        "jerk_sample_7dof",
        time_per_call(|| {
            time = (time + 0.0137) % motion.duration();
            motion.sample_into(black_box(time), &mut sample);
            black_box(&sample);
        }),
    );
    let (q0, q1, vm, am) =
        (vector(-2.0, 2.0), vector(-2.0, 2.0), vector(0.5, 2.0), vector(1.0, 5.0));
    for (name, sync) in [
        ("trapezoid_phase_7dof", Synchronization::Phase),
        ("trapezoid_time_7dof", Synchronization::Time),
    ] {
        // Each timed call repeats one that has succeeded, so the timing is of real work.
        TrapezoidMove::rest_to_rest(&q0, &q1, &vm, &am, sync)?;
        push(
            name,
            time_per_call(|| {
                black_box(TrapezoidMove::rest_to_rest(&q0, &q1, &vm, &am, sync).is_ok());
            }),
        );
    }
    let waypoints: Vec<Vec<f64>> = (0..20).map(|_| vector(-2.0, 2.0)).collect();
    let times: Vec<f64> = (0..20).map(|i| i as f64 * 0.5).collect();
    CubicSpline::new(&waypoints, &times, WaypointVelocities::continuous_at_rest(7))?;
    push(
        "cubic_spline_7x20",
        time_per_call(|| {
            black_box(
                CubicSpline::new(&waypoints, &times, WaypointVelocities::continuous_at_rest(7))
                    .is_ok(),
            );
        }),
    );
    let points: Vec<Vec<f64>> = (0..200).map(|_| vector(-2.0, 2.0)).collect();
    let t200: Vec<f64> = (0..200).map(|i| i as f64 * 0.05).collect();
    BSpline::interpolate(&points, &t200, 4)?;
    push(
        "bspline_interpolate_200",
        time_per_call(|| {
            black_box(BSpline::interpolate(&points, &t200, 4).is_ok());
        }),
    );
    // A 7-joint spline through 8 waypoints at unit knot spacing, 100 grid intervals.
    let path_points: Vec<Vec<f64>> = (0..8).map(|_| vector(-1.5, 1.5)).collect();
    let knots: Vec<f64> = (0..8).map(f64::from).collect();
    let path = CubicSpline::new(&path_points, &knots, WaypointVelocities::continuous_at_rest(7))?;
    TimeOptimal::new(&path, &vm, &am, 100)?;
    push(
        "time_optimal_7dof_100",
        time_per_call(|| {
            black_box(TimeOptimal::new(&path, &vm, &am, 100).is_ok());
        }),
    );
    if args.json {
        let doc = serde_json::json!({ "unit": "ns per call (median)", "results": rows });
        writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        return Ok(());
    }
    writeln!(out, "trajectory generation, median ns per call on this machine:")?;
    for r in &rows {
        writeln!(out, "  {:<24} {:>12.1}", r.name, r.median_ns)?;
    }
    Ok(())
}

fn dynamics(args: &DynamicsArgs, out: &mut dyn Write) -> Result<()> {
    use linkwork::dynamics as dy;
    let model = args.robot.load()?;
    let mut data = dy::Data::new(&model);
    let mut kin = Data::new(&model);
    let mut rng = Rng::seed_from_u64(1);
    let vector = |scale: f64, rng: &mut Rng| -> Vec<f64> {
        (0..model.nv()).map(|_| rng.uniform_range(-scale, scale)).collect()
    };
    let states: Vec<[Vec<f64>; 4]> = (0..16)
        .map(|_| {
            let q = model.random_configuration(&mut rng);
            [q, vector(2.0, &mut rng), vector(5.0, &mut rng), vector(10.0, &mut rng)]
        })
        .collect();
    let mut k = 0;
    let mut next = || {
        k = (k + 1) % states.len();
        &states[k]
    };
    let mut rows = Vec::new();
    let mut push = |name, (median_ns, samples, calls_per_sample)| {
        rows.push(Row { name, median_ns, samples, calls_per_sample })
    };
    // The first failure of a kernel on the benchmark's states, reported as it is.
    let mut failure: Option<String> = None;
    push(
        "rnea",
        time_per_call(|| {
            let [q, v, a, _] = next();
            if let Err(e) = black_box(dy::rnea(&model, &mut data, q, v, a)) {
                failure.get_or_insert_with(|| format!("inverse dynamics (RNEA): {e}"));
            }
        }),
    );
    push(
        "nle",
        time_per_call(|| {
            let [q, v, _, _] = next();
            if let Err(e) = black_box(dy::nonlinear_effects(&model, &mut data, q, v)) {
                failure.get_or_insert_with(|| format!("the nonlinear effects: {e}"));
            }
        }),
    );
    push(
        "gravity",
        time_per_call(|| {
            let [q, _, _, _] = next();
            if let Err(e) = black_box(dy::gravity(&model, &mut data, q)) {
                failure.get_or_insert_with(|| format!("the gravity torque: {e}"));
            }
        }),
    );
    push(
        "crba",
        time_per_call(|| {
            let [q, _, _, _] = next();
            if let Err(e) = black_box(dy::crba(&model, &mut data, q)) {
                failure.get_or_insert_with(|| format!("the mass matrix (CRBA): {e}"));
            }
        }),
    );
    push(
        "aba",
        time_per_call(|| {
            let [q, v, _, tau] = next();
            if let Err(e) = black_box(dy::aba(&model, &mut data, q, v, tau)) {
                failure.get_or_insert_with(|| format!("forward dynamics (ABA): {e}"));
            }
        }),
    );
    push(
        "minv",
        time_per_call(|| {
            let [q, _, _, _] = next();
            if let Err(e) = black_box(dy::inverse_mass_matrix(&model, &mut data, q)) {
                failure.get_or_insert_with(|| format!("the inverse mass matrix: {e}"));
            }
        }),
    );
    push(
        "fk",
        time_per_call(|| {
            let [q, _, _, _] = next();
            forward_kinematics(&model, &mut kin, q);
            black_box(&kin.joint_in_world);
        }),
    );
    if let Some(e) = failure {
        anyhow::bail!("{}: on the benchmark's random states, {e}", model.name());
    }
    if args.json {
        let doc = serde_json::json!({
            "robot": model.name(),
            "floating": args.robot.floating,
            "nv": model.nv(),
            "unit": "ns per call (median)",
            "results": rows,
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        return Ok(());
    }
    writeln!(out, "{} (nv = {}), median ns per call on this machine:", model.name(), model.nv())?;
    for r in &rows {
        writeln!(out, "  {:<16} {:>12.1}", r.name, r.median_ns)?;
    }
    Ok(())
}

fn kinematics(args: &KinematicsArgs, out: &mut dyn Write) -> Result<()> {
    let model = load_robot(&args.robot, RootJoint::Fixed)?.model;
    let frame = match &args.frame {
        Some(name) => model.frame_index(name)?,
        None => model.frame_index("tool").unwrap_or(model.frames().len() - 1),
    };
    let mut data = Data::new(&model);
    let mut rng = Rng::seed_from_u64(1);
    let q = model.random_configuration(&mut rng);
    let mut j = Matrix6xX::zeros(model.nv());
    let mut rows = Vec::new();
    let mut push = |name, (median_ns, samples, calls_per_sample)| {
        rows.push(Row { name, median_ns, samples, calls_per_sample })
    };
    push("fk", time_per_call(|| forward_kinematics(&model, &mut data, black_box(&q))));
    push(
        "fk_frames",
        time_per_call(|| forward_kinematics_frames(&model, &mut data, black_box(&q))),
    );
    push(
        "joint_jacobians",
        time_per_call(|| compute_joint_jacobians(&model, &mut data, black_box(&q))),
    );
    push(
        "frame_jacobian",
        time_per_call(|| {
            compute_frame_jacobian(
                &model,
                &mut data,
                black_box(&q),
                frame,
                Reference::LocalWorldAligned,
                &mut j,
            )
        }),
    );
    // Targets reachable by construction, solved from random seeds.
    let cases: Vec<(Pose, Vec<f64>)> = (0..200)
        .map(|_| {
            forward_kinematics(&model, &mut data, &model.random_configuration(&mut rng));
            (frame_pose(&model, &data, frame), model.random_configuration(&mut rng))
        })
        .collect();
    let table = if args.robot.ends_with(".json") || args.robot.contains('/') {
        None
    } else {
        linkwork::description::robots::dh_table(&args.robot).ok().flatten()
    };
    if let Some(cf) = table.and_then(|t| ClosedForm::new(&model, &t, frame).ok()) {
        let mut k = 0;
        push(
            "ik_analytic_all",
            time_per_call(|| {
                let _ = black_box(cf.solve(&cases[k % cases.len()].0));
                k += 1;
            }),
        );
    }
    let mut solver = IkSolver::new(&model, IkOptions::default())?;
    let mut times = Vec::with_capacity(cases.len());
    let mut converged = 0;
    for (target, seed) in &cases {
        let t = Instant::now();
        let report = solver.solve(&model, frame, target, seed)?;
        times.push(t.elapsed().as_secs_f64() * 1e9);
        converged += usize::from(report.converged);
    }
    times.sort_by(f64::total_cmp);
    push("ik_numeric", (times[times.len() / 2], times.len(), 1));
    let frame_name = model.frame(frame).name.clone();
    if args.json {
        let doc = serde_json::json!({
            "robot": model.name(),
            "frame": frame_name,
            "unit": "ns per call (median)",
            "ik_numeric_success": converged as f64 / cases.len() as f64,
            "results": rows,
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        return Ok(());
    }
    writeln!(out, "{} (frame {frame_name}), median ns per call on this machine:", model.name())?;
    for r in &rows {
        writeln!(out, "  {:<16} {:>12.1}", r.name, r.median_ns)?;
    }
    writeln!(
        out,
        "  ik_numeric is the median over {} random reachable targets from random seeds ({} converged)",
        cases.len(),
        converged
    )?;
    Ok(())
}
