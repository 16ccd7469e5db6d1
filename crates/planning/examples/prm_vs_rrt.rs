//! Lecture 12's sampling planners side by side: PRM (uniform, Gaussian, bridge test, lazy; all
//! built coarse to fine), RRT, RRT-Connect and RRT* on a 2-D narrow passage (a gap of 0.05 in
//! a 10 × 10 world) and a cluttered box world, over a few seeds: solved, samples, checks,
//! length and time (medians), beside the exact optimum of the visibility graph.
//!
//! Checks: every returned path is valid (re-checked here) and no shorter than the optimum.
#![allow(clippy::print_stdout)]

use std::time::Instant;

use linkwork_geometry::nalgebra::Point2;
use linkwork_planning::prm::{PrmOptions, Sampler, prm};
use linkwork_planning::rrt_star::{RrtOptions, rrt, rrt_star};
use linkwork_planning::{
    AxisBox, BoxWorld, ConvexPolygon, DEFAULT_RESOLUTION, Plan, PlanOptions, PolygonWorld, Problem,
    rrt_connect,
};

type Planner = fn(&Problem<BoxWorld>, u64) -> Plan;

fn options(seed: u64) -> PlanOptions {
    PlanOptions { seed, ..PlanOptions::default() }
}

const PLANNERS: [(&str, Planner); 7] = [
    ("rrt-connect", |p, s| rrt_connect(p, &options(s))),
    ("rrt", |p, s| rrt(p, &options(s), &RrtOptions::default())),
    ("rrt-star", |p, s| {
        rrt_star(p, &options(s), &RrtOptions { improve_samples: 1000, ..RrtOptions::default() })
    }),
    ("prm", |p, s| prm(p, &options(s), &PrmOptions::default())),
    ("lazy-prm", |p, s| prm(p, &options(s), &PrmOptions { lazy: true, ..PrmOptions::default() })),
    ("prm-gaussian", |p, s| {
        let sampler = Sampler::Gaussian { sigma: 0.01 };
        prm(p, &options(s), &PrmOptions { sampler, ..PrmOptions::default() })
    }),
    ("prm-bridge", |p, s| {
        let sampler = Sampler::Bridge { sigma: 0.01 };
        prm(p, &options(s), &PrmOptions { sampler, ..PrmOptions::default() })
    }),
];

fn world(boxes: &[([f64; 2], [f64; 2])]) -> Result<BoxWorld, Box<dyn std::error::Error>> {
    let mut w = BoxWorld::new(2);
    for (i, (lo, hi)) in boxes.iter().enumerate() {
        w = w.with_obstacle(format!("box {i}"), AxisBox::new("box", lo.to_vec(), hi.to_vec())?)?;
    }
    Ok(w)
}

/// The exact shortest path's length among the boxes as polygons (which a path may touch: the
/// closed boxes forbid more, so no valid path is shorter).
fn optimum(problem: &Problem<BoxWorld>) -> Result<f64, Box<dyn std::error::Error>> {
    let mut polygons = PolygonWorld::new();
    for (name, o) in problem.validity().obstacles() {
        let r = ConvexPolygon::rectangle(
            Point2::new(o.lo()[0], o.lo()[1]),
            Point2::new(o.hi()[0], o.hi()[1]),
        )?;
        polygons = polygons.with_obstacle(name.clone(), r)?;
    }
    let (s, g) = (problem.start(), problem.goal());
    let found = polygons.shortest_path(&Point2::new(s[0], s[1]), &Point2::new(g[0], g[1]))?;
    Ok(found.ok_or("the visibility graph finds no path")?.1.length)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let bounds = AxisBox::new("bounds", vec![0.0, 0.0], vec![10.0, 10.0])?;
    let gap = 0.05;
    let narrow = world(&[([4.9, 0.0], [5.1, 5.0]), ([4.9, 5.0 + gap], [5.1, 10.0])])?;
    let clutter = world(&[
        ([1.5, 1.0], [2.5, 6.0]),
        ([3.0, 7.0], [7.0, 8.0]),
        ([3.5, 2.0], [4.5, 5.5]),
        ([5.5, 0.5], [6.5, 4.0]),
        ([5.0, 5.0], [7.5, 6.0]),
        ([8.0, 2.0], [9.0, 8.5]),
    ])?;
    let problems = [
        (
            "2-D gap 0.05",
            Problem::new(
                bounds.clone(),
                narrow,
                vec![1.0, 5.0],
                vec![9.0, 5.0],
                DEFAULT_RESOLUTION,
            )?,
        ),
        (
            "cluttered",
            Problem::new(bounds, clutter, vec![0.5, 0.5], vec![9.5, 9.5], DEFAULT_RESOLUTION)?,
        ),
    ];
    let seeds = 5u64;
    for (name, problem) in &problems {
        let best = optimum(problem)?;
        println!("{name}: exact optimum (visibility graph) {best:.4}, {seeds} seeds, medians");
        println!(
            "  {:<13} {:>6} {:>9} {:>9} {:>8} {:>9}",
            "planner", "solved", "samples", "checks", "length", "time ms"
        );
        for (planner, plan_with) in PLANNERS {
            let (mut solved, mut samples, mut checks, mut lengths, mut times) =
                (0, Vec::new(), Vec::new(), Vec::new(), Vec::new());
            for seed in 0..seeds {
                let started = Instant::now();
                let plan = plan_with(problem, seed);
                times.push(started.elapsed().as_secs_f64() * 1e3);
                samples.push(plan.samples as f64);
                checks.push(plan.checks as f64);
                if plan.solved {
                    if !problem.path_valid(&plan.path) {
                        return Err(format!("{planner} seed {seed}: an invalid path").into());
                    }
                    if plan.length < best - 1e-9 {
                        return Err(format!(
                            "{planner} seed {seed}: length {} below the optimum {best}",
                            plan.length
                        )
                        .into());
                    }
                    solved += 1;
                    lengths.push(plan.length);
                } else if !plan.path.is_empty() {
                    return Err(format!("{planner} seed {seed}: unsolved with a path").into());
                }
            }
            println!(
                "  {planner:<13} {:>6} {:>9.0} {:>9.0} {:>8.4} {:>9.2}",
                format!("{solved}/{seeds}"),
                median(samples),
                median(checks),
                median(lengths),
                median(times)
            );
            // The bridge test needs two obstacles close together: the cluttered world has none
            // (its boxes are 0.5 apart or more), so it finds no milestone there.
            let bridge_in_the_open = planner == "prm-bridge" && *name == "cluttered";
            if solved == 0 && !bridge_in_the_open {
                return Err(format!("{planner} solved no seed of {name}").into());
            }
        }
    }
    Ok(())
}
