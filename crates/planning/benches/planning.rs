//! RRT-Connect on the box problems that `cargo xtask bench-compare planning` also gives OMPL's
//! RRTConnect: each solve timed alone with `Instant` (the acceptance figure is a median
//! over seeds, which a per-call criterion mean cannot give), seeds 1 … N.
//!
//! | problem | what |
//! | --- | --- |
//! | `narrow_passage` | the 10 × 10 world split at x = 5 by a wall 0.2 thick with a gap of 0.05 (as `tests/sampling.rs`) |
//! | `hypercube_7d` | the unit 7-cube split at x₀ = 0.5 by a wall 0.1 thick, open through the window \|xᵢ − 0.5\| < 0.15 (as `tests/sampling.rs`) |
//! | `lattice_3d` | a 10 × 10 × 10 room cluttered with 27 cubes of side 2.2 on a 3 × 3 × 3 lattice, corner to corner |
//!
//! Each problem is solved four ways: motions checked state by state every 0.002 × the bounds'
//! diagonal ([`Discretized`], exactly as OMPL's discrete motion validator with
//! `setStateValidityCheckingResolution(0.002)`), or by the box world's exact segment test; each
//! without and with shortcutting. Range 0.2 × the diagonal on both sides (OMPL's default).
//!
//! `cargo bench -p linkwork-planning --bench planning -- [--seeds N] [--problems FILE]
//! [--out FILE] [--logs DIR]`: prints the medians; `--problems` writes the problems as JSON (the
//! input of `xtask/compare/ompl_planning.py`), `--out` every solve as JSON, `--logs` one OMPL
//! benchmark log per problem (`linkwork_<problem>.log`, see `linkwork_planning::benchmark`).
#![allow(missing_docs, clippy::unwrap_used, clippy::print_stdout)]

use std::fmt::Write as _;
use std::time::{Duration, Instant, SystemTime};

use linkwork_planning::benchmark::{Experiment, PlannerRuns, Run};
use linkwork_planning::{
    AxisBox, BoxWorld, DEFAULT_RESOLUTION, Discretized, Plan, PlanOptions, Problem, StateValidity,
    rrt_connect,
};

/// The time limit of one solve, s (the same on the OMPL side).
const TIME_LIMIT: f64 = 10.0;

struct Setup {
    name: &'static str,
    what: &'static str,
    bounds: AxisBox,
    world: BoxWorld,
    start: Vec<f64>,
    goal: Vec<f64>,
}

fn b(lo: Vec<f64>, hi: Vec<f64>) -> AxisBox {
    AxisBox::new("box", lo, hi).unwrap()
}

fn narrow_passage() -> Setup {
    let gap = 0.05;
    let world = BoxWorld::new(2)
        .with_obstacle("lower", b(vec![4.9, 0.0], vec![5.1, 5.0]))
        .unwrap()
        .with_obstacle("upper", b(vec![4.9, 5.0 + gap], vec![5.1, 10.0]))
        .unwrap();
    Setup {
        name: "narrow_passage",
        what: "2-D, a 10 x 10 world split at x = 5 by a wall 0.2 thick with a gap of 0.05",
        bounds: b(vec![0.0, 0.0], vec![10.0, 10.0]),
        world,
        start: vec![1.0, 5.0],
        goal: vec![9.0, 5.0],
    }
}

fn hypercube_7d() -> Setup {
    let half = 0.15;
    let mut world = BoxWorld::new(7);
    for i in 1..7 {
        for side in 0..2 {
            let mut lo = vec![0.0; 7];
            let mut hi = vec![1.0; 7];
            (lo[0], hi[0]) = (0.45, 0.55);
            if side == 0 {
                hi[i] = 0.5 - half;
            } else {
                lo[i] = 0.5 + half;
            }
            world = world.with_obstacle(format!("wall{i}{}", ["-", "+"][side]), b(lo, hi)).unwrap();
        }
    }
    let mut start = vec![0.5; 7];
    let mut goal = vec![0.5; 7];
    (start[0], goal[0]) = (0.1, 0.9);
    (start[3], goal[5]) = (0.9, 0.1);
    Setup {
        name: "hypercube_7d",
        what: "7-D, the unit cube split at x0 = 0.5 by a wall 0.1 thick with a window of 0.3",
        bounds: b(vec![0.0; 7], vec![1.0; 7]),
        world,
        start,
        goal,
    }
}

fn lattice_3d() -> Setup {
    let mut world = BoxWorld::new(3);
    let centres = [2.0, 5.0, 8.0];
    for (i, x) in centres.iter().enumerate() {
        for (j, y) in centres.iter().enumerate() {
            for (k, z) in centres.iter().enumerate() {
                let c = [*x, *y, *z];
                let lo = c.iter().map(|v| v - 1.1).collect();
                let hi = c.iter().map(|v| v + 1.1).collect();
                world = world.with_obstacle(format!("cube{i}{j}{k}"), b(lo, hi)).unwrap();
            }
        }
    }
    Setup {
        name: "lattice_3d",
        what: "3-D, a 10 x 10 x 10 room with 27 cubes of side 2.2 on a 3 x 3 x 3 lattice",
        bounds: b(vec![0.0; 3], vec![10.0; 3]),
        world,
        start: vec![0.4; 3],
        goal: vec![9.6; 3],
    }
}

/// A way of solving: its planner name in the logs, exact motion checks or not, shortcutting.
const VARIANTS: [(&str, bool, bool); 4] = [
    ("discretized", false, false),
    ("discretized_simplified", false, true),
    ("exact", true, false),
    ("exact_simplified", true, true),
];

/// One solve: the plan and its wall time, s.
type Solve = (Plan, f64);

fn solve<V: StateValidity>(problem: &Problem<V>, seed: u64, simplify: bool) -> Solve {
    let options = PlanOptions {
        seed,
        simplify,
        time_limit: Some(Duration::from_secs_f64(TIME_LIMIT)),
        ..PlanOptions::default()
    };
    let start = Instant::now();
    let plan = rrt_connect(problem, &options);
    let time = start.elapsed().as_secs_f64();
    (std::hint::black_box(plan), time)
}

/// Every seed of one variant.
fn runs(setup: &Setup, exact: bool, simplify: bool, seeds: u64) -> Vec<Solve> {
    let (bounds, start, goal) = (setup.bounds.clone(), setup.start.clone(), setup.goal.clone());
    if exact {
        let p = Problem::new(bounds, setup.world.clone(), start, goal, DEFAULT_RESOLUTION).unwrap();
        solve(&p, 0, simplify); // warm-up
        (1..=seeds).map(|s| solve(&p, s, simplify)).collect()
    } else {
        let world = Discretized(setup.world.clone());
        let p = Problem::new(bounds, world, start, goal, DEFAULT_RESOLUTION).unwrap();
        solve(&p, 0, simplify);
        (1..=seeds).map(|s| solve(&p, s, simplify)).collect()
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

fn floats(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// The problems in the JSON of `linkwork plan` (plus their names), for the OMPL side.
fn problems_json(setups: &[Setup]) -> String {
    let mut out = String::from("[\n");
    for (i, s) in setups.iter().enumerate() {
        let obstacles: Vec<String> = s
            .world
            .obstacles()
            .iter()
            .map(|(name, o)| {
                format!(
                    "{{\"name\": \"{name}\", \"lo\": {}, \"hi\": {}}}",
                    floats(o.lo()),
                    floats(o.hi())
                )
            })
            .collect();
        let _ = write!(
            out,
            "  {{\"name\": \"{}\", \"dimension\": {}, \"bounds\": {{\"lo\": {}, \"hi\": {}}}, \
             \"start\": {}, \"goal\": {}, \"resolution\": {:?}, \"range\": {:?}, \
             \"time_limit\": {TIME_LIMIT:?},\n   \"obstacles\": [\n    {}]}}{}\n",
            s.name,
            s.bounds.dimension(),
            floats(s.bounds.lo()),
            floats(s.bounds.hi()),
            floats(&s.start),
            floats(&s.goal),
            DEFAULT_RESOLUTION,
            PlanOptions::default().range,
            obstacles.join(",\n    "),
            if i + 1 < setups.len() { "," } else { "" }
        );
    }
    out.push_str("]\n");
    out
}

/// UTC `YYYY-MM-DD hh:mm:ss` of `t` (days to a civil date after Howard Hinnant's algorithm).
fn utc(t: SystemTime) -> String {
    let secs = t.duration_since(SystemTime::UNIX_EPOCH).map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02}", rem / 3600, rem / 60 % 60, rem % 60)
}

fn main() {
    // Cargo passes `--bench`; criterion's options (from `cargo xtask bench`) are ignored.
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1));
    let seeds: u64 = value("--seeds").and_then(|s| s.parse().ok()).unwrap_or(50);
    let setups = [narrow_passage(), hypercube_7d(), lattice_3d()];
    if let Some(path) = value("--problems") {
        std::fs::write(path, problems_json(&setups)).unwrap();
    }
    let host = std::fs::read_to_string("/etc/hostname")
        .ok()
        .map(|h| h.trim().replace(char::is_whitespace, "_"))
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "UNKNOWN".into());
    let mut records = Vec::new();
    println!("\nplanning: RRT-Connect, seeds 1..={seeds}, each solve timed alone (ms)");
    println!(
        "{:<16} {:<24} {:>7} {:>10} {:>9} {:>10} {:>10}",
        "problem", "variant", "solved", "median ms", "p90 ms", "checks", "length"
    );
    for setup in &setups {
        let started = SystemTime::now();
        let clock = Instant::now();
        let mut planners = Vec::new();
        for (variant, exact, simplify) in VARIANTS {
            let results = runs(setup, exact, simplify, seeds);
            let solved = results.iter().filter(|(p, _)| p.solved).count();
            let times: Vec<f64> = results.iter().map(|(_, t)| t * 1e3).collect();
            let mut sorted = times.clone();
            sorted.sort_by(f64::total_cmp);
            let p90 = sorted[((sorted.len() - 1) as f64 * 0.9).round() as usize];
            let checks = median(results.iter().map(|(p, _)| p.checks as f64).collect());
            let length =
                median(results.iter().filter(|(p, _)| p.solved).map(|(p, _)| p.length).collect());
            println!(
                "{:<16} {:<24} {:>3}/{:<3} {:>10.3} {:>9.3} {:>10.0} {:>10.4}",
                setup.name,
                variant,
                solved,
                seeds,
                median(times),
                p90,
                checks,
                length
            );
            for (seed, (plan, time)) in (1..).zip(&results) {
                records.push(format!(
                    "{{\"problem\": \"{}\", \"variant\": \"{variant}\", \"seed\": {seed}, \
                     \"solved\": {}, \"time_s\": {time:?}, \"length\": {:?}, \"raw_length\": {:?}, \
                     \"samples\": {}, \"checks\": {}, \"states\": {}}}",
                    setup.name,
                    plan.solved,
                    plan.length,
                    plan.raw_length,
                    plan.samples,
                    plan.checks,
                    plan.path.len()
                ));
            }
            let range = PlanOptions::default().range * setup.bounds.diagonal();
            planners.push(PlannerRuns {
                name: format!("linkwork_RRTConnect_{variant}"),
                settings: vec![
                    ("range".into(), format!("{range}")),
                    ("resolution".into(), format!("{DEFAULT_RESOLUTION}")),
                    ("exact_motions".into(), u8::from(exact).to_string()),
                    ("simplify".into(), u8::from(simplify).to_string()),
                ],
                runs: results.iter().map(|(p, t)| Run::from_plan(p, *t, simplify)).collect(),
            });
        }
        if let Some(dir) = value("--logs") {
            let experiment = Experiment {
                name: setup.name.into(),
                library: ("linkwork".into(), env!("CARGO_PKG_VERSION").into()),
                properties: vec![(
                    "dimension INTEGER".into(),
                    setup.bounds.dimension().to_string(),
                )],
                host: host.clone(),
                started_at: utc(started),
                setup: format!(
                    "{}\nstart {:?}\ngoal {:?}\n{} boxes\n",
                    setup.what,
                    setup.start,
                    setup.goal,
                    setup.world.obstacles().len()
                ),
                cpu_info: String::new(),
                seed: 1,
                time_limit: TIME_LIMIT,
                memory_limit: 0.0,
                run_count: seeds as usize,
                total_time: clock.elapsed().as_secs_f64(),
                planners,
            };
            let path = std::path::Path::new(dir).join(format!("linkwork_{}.log", setup.name));
            std::fs::write(path, experiment.to_log().unwrap()).unwrap();
        }
    }
    if let Some(path) = value("--out") {
        std::fs::write(path, format!("[\n{}\n]\n", records.join(",\n"))).unwrap();
    }
}
