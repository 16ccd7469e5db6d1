//! Numerical IK on many random reachable targets: the success rate and the distribution of the
//! time per solve (the acceptance measure), which a per-call criterion mean cannot give.
//!
//! For each robot: `N` targets `FK(q)` with `q` uniform within the limits, each solved from
//! another uniform random seed with `IkOptions::default()`; a success is a converged solution with
//! position error ≤ 1e-9 m, orientation error ≤ 1e-9 rad and every joint within its limits,
//! checked by an independent forward kinematics. Each solve is timed alone with `Instant`
//! (≈ 25 ns of overhead on solves of several µs). Run with `cargo xtask bench kinematics` or
//! `cargo bench -p linkwork-kinematics --bench ik_targets -- [N] [ROBOT…]`.
#![allow(missing_docs, clippy::unwrap_used, clippy::print_stdout)]

use std::time::Instant;

use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::random::Rng;
use linkwork_kinematics::ik::{IkOptions, IkSolver};
use linkwork_kinematics::{Data, forward_kinematics, frame_pose};

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn main() {
    // Cargo passes `--bench`. Criterion options (`cargo xtask bench kinematics -- --warm-up-time
    // 1 …`) reach this harness too: with any of them the run uses the defaults.
    let raw: Vec<String> = std::env::args().skip(1).collect();
    let criterion_style = raw.iter().any(|a| a.starts_with("--") && a != "--bench");
    let args: Vec<String> = if criterion_style {
        Vec::new()
    } else {
        raw.into_iter().filter(|a| !a.starts_with("--")).collect()
    };
    let n: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(10_000);
    let named: Vec<&str> = args.iter().skip(1).map(String::as_str).collect();
    let robots = if named.is_empty() { vec!["panda", "ur5", "puma560"] } else { named };
    println!(
        "\nik_targets: {n} random reachable targets per robot, random seeds, IkOptions::default()"
    );
    println!(
        "{:<10} {:>9} {:>10} {:>8} {:>8} {:>8} {:>9} {:>9} {:>10}",
        "robot", "success", "median µs", "p90", "p99", "max", "mean µs", "restarts", "worst err"
    );
    for name in robots {
        let model = robots::load(name, &UrdfOptions::default()).unwrap().model;
        let tool = model.link_frame("tool").unwrap();
        let mut data = Data::new(&model);
        let mut rng = Rng::seed_from_u64(2026);
        let mut solver = IkSolver::new(&model, IkOptions::default()).unwrap();
        let (mut times, mut ok, mut restarts, mut worst) = (Vec::with_capacity(n), 0, 0, 0.0f64);
        for _ in 0..n {
            let q = model.random_configuration(&mut rng);
            forward_kinematics(&model, &mut data, &q);
            let target = frame_pose(&model, &data, tool);
            let seed = model.random_configuration(&mut rng);
            let start = Instant::now();
            let report = solver.solve(&model, tool, &target, &seed).unwrap();
            times.push(start.elapsed().as_secs_f64() * 1e6);
            forward_kinematics(&model, &mut data, solver.solution());
            let (dp, dr) = frame_pose(&model, &data, tool).distance(&target);
            if report.converged
                && dp <= 1e-9
                && dr <= 1e-9
                && model.within_limits(solver.solution())
            {
                ok += 1;
                worst = worst.max(dp.max(dr));
            }
            restarts += report.restarts;
        }
        let mean = times.iter().sum::<f64>() / n as f64;
        times.sort_by(f64::total_cmp);
        println!(
            "{name:<10} {:>8.2}% {:>10.2} {:>8.1} {:>8.1} {:>8.1} {:>9.2} {:>9.2} {:>10.1e}",
            100.0 * ok as f64 / n as f64,
            percentile(&times, 0.5),
            percentile(&times, 0.9),
            percentile(&times, 0.99),
            times[n - 1],
            mean,
            restarts as f64 / n as f64,
            worst
        );
    }
}
