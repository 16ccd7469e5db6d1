//! A 7-DoF Franka Panda beside a table with a shelf on it (lecture 12: sampling planners for a
//! real arm): the hand starts in the shelf's lower compartment and goes to the one above it,
//! around the board between them, with RRT-Connect over many seeds. Prints the solved count,
//! the median and longest time per plan, the samples and the collision checks; every path is
//! re-checked state by state at the problem's resolution.
//!
//! Then times single state checks on random states (the cost behind the counts).
//!
//! `cargo run -p linkwork-planning --release --example panda_table [SEEDS] [--shapes]
//! [--no-simplify]` (default: 100 seeds in a release build, 10 in a debug build; `--shapes`
//! checks the links' capsules with parry instead of the sphere model; `--no-simplify`: the
//! search alone, no shortcutting).
#![allow(clippy::print_stdout)]

use std::time::Instant;

use linkwork_description::urdf::{UrdfOptions, read_urdf_str};
use linkwork_planning::robot::{CollisionModel, RobotWorld};
use linkwork_planning::{DEFAULT_RESOLUTION, Discretized, PlanOptions, Problem, rrt_connect};

#[path = "../benches/common/panda_table.rs"]
mod panda_table;
use panda_table::{GOAL, PANDA, START, options, scene};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seeds: u64 = match args.iter().find(|a| !a.starts_with("--")) {
        Some(n) => n.parse()?,
        None if cfg!(debug_assertions) => 10,
        None => 100,
    };
    let model = if args.iter().any(|a| a == "--shapes") {
        CollisionModel::Shapes
    } else {
        CollisionModel::Spheres
    };
    let panda = read_urdf_str(PANDA, "panda_collision.urdf", &UrdfOptions::default())?.model;
    let options = options(model);
    let world = RobotWorld::new(panda, scene()?, options)?;
    println!(
        "Panda ({} links with geometry, {} spheres, {} of {} link pairs checked) among {} obstacles, {model:?}",
        world.link_names().len(),
        world.sphere_count(),
        world.acm().checked,
        world.acm().pairs,
        scene()?.len(),
    );
    let bounds = world.bounds()?;
    let problem = Problem::new(
        bounds.clone(),
        world.clone(),
        START.to_vec(),
        GOAL.to_vec(),
        DEFAULT_RESOLUTION,
    )?;
    let dense = Problem::new(
        bounds,
        Discretized(world.clone()),
        START.to_vec(),
        GOAL.to_vec(),
        DEFAULT_RESOLUTION,
    )?;
    // The straight motion is blocked by the board: the problem needs a plan.
    let (mut scratch, mut c) = (vec![0.0; 7], 0);
    assert!(
        !dense.motion_valid(&START, &GOAL, &mut scratch, &mut c),
        "the straight motion is free"
    );

    let (mut times, mut samples, mut checks, mut solved, mut length) = (Vec::new(), 0, 0, 0, 0.0);
    for seed in 0..seeds {
        let t = Instant::now();
        let simplify = !args.iter().any(|a| a == "--no-simplify");
        let plan = rrt_connect(&problem, &PlanOptions { seed, simplify, ..PlanOptions::default() });
        times.push(t.elapsed().as_secs_f64() * 1e3);
        samples += plan.samples;
        checks += plan.checks;
        if !plan.solved {
            println!("  seed {seed}: not solved ({})", plan.reason);
        }
        if plan.solved {
            solved += 1;
            length += plan.length;
            assert!(dense.path_valid(&plan.path), "seed {seed}: the path fails the dense re-check");
        }
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    let max = times[times.len() - 1];
    let n = seeds.max(1) as f64;
    println!("RRT-Connect, {seeds} seeds: solved {solved}/{seeds}");
    println!("  time per plan: median {median:.3} ms, max {max:.3} ms");
    println!(
        "  per plan: {:.0} samples, {:.0} collision checks, path length {:.2} rad",
        samples as f64 / n,
        checks as f64 / n,
        length / (solved.max(1) as f64)
    );
    println!("  every solved path passed the dense re-check");
    // Single state checks on random states of the joint box.
    use linkwork_planning::StateValidity;
    let mut rng = linkwork_geometry::random::Rng::seed_from_u64(7);
    let (lo, hi) = (problem.bounds().lo(), problem.bounds().hi());
    let n = if cfg!(debug_assertions) { 2_000 } else { 20_000 };
    let states: Vec<Vec<f64>> = (0..n)
        .map(|_| lo.iter().zip(hi).map(|(l, h)| rng.uniform_range(*l, *h)).collect())
        .collect();
    let t = Instant::now();
    let free = states.iter().filter(|q| world.is_valid(q)).count();
    let per = t.elapsed().as_secs_f64() * 1e9 / states.len() as f64;
    println!("  state check: {per:.0} ns on random states ({free} of {} free)", states.len());
    assert!(free > 0 && free < states.len(), "the random states are all free or all blocked");
    // A seed whose shortcut splices a piece of an earlier motion that its own check would
    // refuse (a motion grazing an obstacle) is reported unsolved by the re-check, never
    // returned invalid; most seeds are solved.
    assert!(solved as u64 * 10 >= seeds * 8, "only {solved} of {seeds} seeds were solved");
    Ok(())
}
