//! The C-space map of lecture 11 ("C-obstacles of a 2-DOF chain of poles", "resulting bitmap of
//! configuration space"): a 2-link planar arm among three polygon obstacles, its 360 × 360 map
//! over both joints' full turns (computed in parallel, each cell occupied when some
//! configuration in it may collide), a path planned on the map by A* and re-checked densely,
//! and two pictures: the map with the path and the workspace with the arm along it.
//!
//! Usage: `cspace_2dof [MAP.svg [WORKSPACE.svg]] [--timing]` (default
//! `target/cspace_2dof.svg`, `target/cspace_2dof_workspace.svg`). `--timing` also measures the
//! map serial against parallel at 360² and a 3-link arm's 90³ map (run it with `--release`).
//!
//! Checks: the free fraction is between 0.2 and 0.95, the path is solved, certified (every
//! cell passes the conservative test) and free on a re-check 10× denser than the planner's;
//! the parallel map equals the serial one bitwise.
#![allow(clippy::print_stdout)]

use std::path::PathBuf;
use std::time::Instant;

use linkwork_geometry::nalgebra::Point2;
use linkwork_planning::cspace::svg::{map_svg, workspace_svg};
use linkwork_planning::cspace::{
    CellTest, ChainWorld, JointAxis, JointGrid, MapPlanOptions, PlanarChain,
};
use linkwork_planning::{ConvexPolygon, PolygonWorld};

fn polygon(xy: &[(f64, f64)]) -> Result<ConvexPolygon, linkwork_planning::Error> {
    ConvexPolygon::hull(&xy.iter().map(|&(x, y)| Point2::new(x, y)).collect::<Vec<_>>())
}

fn obstacles() -> Result<PolygonWorld, linkwork_planning::Error> {
    PolygonWorld::new()
        .with_obstacle("block", polygon(&[(0.9, 0.4), (1.5, 0.4), (1.5, 1.0), (0.9, 1.0)])?)?
        .with_obstacle("post", polygon(&[(-1.3, -1.0), (-0.9, -1.1), (-1.0, -0.6)])?)?
        .with_obstacle("shelf", polygon(&[(-1.6, 1.1), (0.2, 1.1), (0.2, 1.3), (-1.6, 1.3)])?)
}

/// Seconds taken by `f` and its result.
fn timed<T>(f: impl FnOnce() -> T) -> (f64, T) {
    let t = Instant::now();
    let out = f();
    (t.elapsed().as_secs_f64(), out)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let timing = args.iter().any(|a| a == "--timing");
    let paths: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
    let map_path =
        paths.first().map_or_else(|| PathBuf::from("target/cspace_2dof.svg"), PathBuf::from);
    let work_path = paths
        .get(1)
        .map_or_else(|| PathBuf::from("target/cspace_2dof_workspace.svg"), PathBuf::from);

    let world =
        ChainWorld::new(PlanarChain::new(Point2::origin(), vec![1.0, 0.8], 0.08)?, obstacles()?);
    let grid = JointGrid::new(vec![JointAxis::revolute(360), JointAxis::revolute(360)])?;
    let (seconds, map) = timed(|| world.map(&grid, CellTest::Conservative));
    let map = map?;
    println!(
        "2-link arm (1.0 m, 0.8 m, 8 cm wide) among {} obstacles: {} × {} map in {:.1} ms on {} threads",
        world.world().obstacles().len(),
        grid.axes()[0].cells,
        grid.axes()[1].cells,
        1e3 * seconds,
        rayon::current_num_threads()
    );
    println!(
        "  free fraction {:.4} ({} of {} cells free, conservative cells)",
        map.free_fraction(),
        map.free_count(),
        map.len()
    );
    assert!(map.free_fraction() > 0.2 && map.free_fraction() < 0.95, "{}", map.free_fraction());

    let (start, goal) = (vec![-0.3, 0.2], vec![2.4, 0.6]);
    let options = MapPlanOptions::default();
    let plan = world.plan_on_map(&map, &start, &goal, &options)?;
    println!(
        "  plan {start:?} → {goal:?}: solved {}, {} cells, length {:.3} rad, {} cells expanded, \
         {} states re-checked, certified {}",
        plan.solved,
        plan.cells.len(),
        plan.length,
        plan.expanded,
        plan.checks,
        plan.certified
    );
    assert!(plan.solved && plan.certified, "{}", plan.reason);
    for w in plan.path.windows(2) {
        let hit = world.motion_collision(&w[0], &w[1], options.resolution / 10.0)?;
        assert!(hit.is_none(), "segment {:?} → {:?} collides: {hit:?}", w[0], w[1]);
    }
    println!("  the path is free on a re-check every {} rad", options.resolution / 10.0);

    for path in [&map_path, &work_path] {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)?;
        }
    }
    std::fs::write(&map_path, map_svg(&map, &plan.path)?)?;
    let step = (plan.path.len() / 6).max(1);
    let mut poses: Vec<Vec<f64>> = plan.path.iter().step_by(step).cloned().collect();
    if poses.last() != plan.path.last() {
        poses.extend(plan.path.last().cloned());
    }
    std::fs::write(&work_path, workspace_svg(&world, &poses)?)?;
    println!(
        "  wrote {} and {} ({} arm poses)",
        map_path.display(),
        work_path.display(),
        poses.len()
    );

    if timing {
        measure(&world, &grid)?;
    }
    Ok(())
}

/// The CPU time (user + system, s) of this process so far, from `/proc/self/stat` (Linux; clock
/// ticks of 1/100 s); `None` elsewhere.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the command name (which is in parentheses and may hold spaces).
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i).and_then(|f| f.parse::<f64>().ok());
    Some((ticks(11)? + ticks(12)?) / 100.0)
}

/// The least of three wall-clock times of `f` (s), and its last result.
fn best_of_3<T>(f: impl Fn() -> T) -> (f64, T) {
    let (mut best, mut out) = timed(&f);
    for _ in 0..2 {
        let (s, o) = timed(&f);
        best = best.min(s);
        out = o;
    }
    (best, out)
}

/// Serial against parallel, 2-D at 360² and 3-D at 90³, both cell tests (best of 3 runs each).
fn measure(world: &ChainWorld, grid: &JointGrid) -> Result<(), Box<dyn std::error::Error>> {
    let arm3 = ChainWorld::new(
        PlanarChain::new(Point2::origin(), vec![0.7, 0.6, 0.5], 0.06)?,
        obstacles()?,
    );
    let grid3 = JointGrid::new(vec![JointAxis::revolute(90); 3])?;
    for (name, w, g) in [("2-link 360²", world, grid), ("3-link 90³", &arm3, &grid3)] {
        for test in [CellTest::Centre, CellTest::Conservative] {
            let cpu0 = cpu_seconds();
            let (serial_s, serial) = best_of_3(|| w.map_serial(g, test));
            let cpu1 = cpu_seconds();
            let (parallel_s, parallel) = best_of_3(|| w.map(g, test));
            let cpu2 = cpu_seconds();
            let (serial, parallel) = (serial?, parallel?);
            if let (Some(a), Some(b), Some(c)) = (cpu0, cpu1, cpu2) {
                println!(
                    "  {name} {test:?}: CPU time per map serial {:.1} ms, parallel {:.1} ms",
                    1e3 * (b - a) / 3.0,
                    1e3 * (c - b) / 3.0
                );
            }
            assert_eq!(serial, parallel, "parallel and serial maps differ");
            let cells = g.len() as f64;
            println!(
                "  {name} {test:?}: serial {:.1} ms ({:.2} M cells/s), parallel {:.1} ms ({:.2} M cells/s), \
                 ×{:.2}, free {:.4}",
                1e3 * serial_s,
                cells / serial_s / 1e6,
                1e3 * parallel_s,
                cells / parallel_s / 1e6,
                serial_s / parallel_s,
                parallel.free_fraction()
            );
        }
    }
    let start = [-0.3, 0.2, 0.1];
    let goal = [2.4, 0.6, 0.3];
    let map3 = arm3.map(&grid3, CellTest::Conservative)?;
    let (s, plan) = timed(|| arm3.plan_on_map(&map3, &start, &goal, &MapPlanOptions::default()));
    let plan = plan?;
    println!(
        "  3-link plan on the 90³ map: solved {}, certified {}, {} cells, {} expanded, {:.1} ms",
        plan.solved,
        plan.certified,
        plan.cells.len(),
        plan.expanded,
        1e3 * s
    );
    assert!(plan.solved);
    Ok(())
}
