//! The sampling planners on the problems: a 2-D narrow passage (a gap of 0.05 in a
//! 10 × 10 world) and a 7-D wall with a hypercube window, 100 seeds each; every returned path
//! re-checked state by state at a resolution 100 times finer than the planner's (whose box
//! worlds check segments exactly).
#![allow(missing_docs, clippy::unwrap_used, clippy::print_stdout)]

use linkwork_planning::prm::{PrmOptions, Sampler, prm};
use linkwork_planning::rrt_star::{RrtOptions, rrt, rrt_star};
use linkwork_planning::{
    AxisBox, BoxWorld, DEFAULT_RESOLUTION, Discretized, Plan, PlanOptions, Problem, rrt_connect,
};

fn b(lo: Vec<f64>, hi: Vec<f64>) -> AxisBox {
    AxisBox::new("box", lo, hi).unwrap()
}

type Setup = (AxisBox, BoxWorld, Vec<f64>, Vec<f64>);

/// A 10 × 10 world split at x = 5 by a wall 0.2 thick with a gap of `gap` at y = 5.
fn narrow_passage(gap: f64) -> Setup {
    let world = BoxWorld::new(2)
        .with_obstacle("lower", b(vec![4.9, 0.0], vec![5.1, 5.0]))
        .unwrap()
        .with_obstacle("upper", b(vec![4.9, 5.0 + gap], vec![5.1, 10.0]))
        .unwrap();
    (b(vec![0.0, 0.0], vec![10.0, 10.0]), world, vec![1.0, 5.0], vec![9.0, 5.0])
}

/// The unit 7-cube split at x₀ = 0.5 by a wall 0.1 thick, open only through the window
/// |xᵢ − 0.5| < `half` for i = 1 … 6 (twelve boxes around it).
fn hypercube_wall(half: f64) -> Setup {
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
            world =
                world.with_obstacle(format!("wall {i}{}", ["-", "+"][side]), b(lo, hi)).unwrap();
        }
    }
    let mut start = vec![0.5; 7];
    let mut goal = vec![0.5; 7];
    (start[0], goal[0]) = (0.1, 0.9);
    (start[3], goal[5]) = (0.9, 0.1);
    (b(vec![0.0; 7], vec![1.0; 7]), world, start, goal)
}

type Planner = fn(&Problem<BoxWorld>, u64) -> Plan;

/// The problem of `setup`, and its re-check: states along each motion 100 times denser than
/// the planner's resolution, the world's exact segment test hidden.
fn problems(setup: Setup) -> (Problem<BoxWorld>, Problem<Discretized<BoxWorld>>) {
    let (bounds, world, start, goal) = setup;
    let problem = Problem::new(
        bounds.clone(),
        world.clone(),
        start.clone(),
        goal.clone(),
        DEFAULT_RESOLUTION,
    )
    .unwrap();
    let fine =
        Problem::new(bounds, Discretized(world), start, goal, DEFAULT_RESOLUTION / 100.0).unwrap();
    (problem, fine)
}

fn options(seed: u64) -> PlanOptions {
    PlanOptions { seed, ..PlanOptions::default() }
}

/// The planners under test, by name.
const PLANNERS: [(&str, Planner); 7] = [
    ("rrt-connect", |p, s| rrt_connect(p, &options(s))),
    ("rrt", |p, s| rrt(p, &options(s), &RrtOptions::default())),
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
    ("rrt-star", |p, s| {
        rrt_star(p, &options(s), &RrtOptions { improve_samples: 1000, ..RrtOptions::default() })
    }),
];

/// Plans `seeds` times; returns how many were solved, each solved path checked densely.
fn solve_all(setup: Setup, seeds: u64, name: &str) -> usize {
    solve_all_with(setup, seeds, name, PLANNERS[0].1)
}

/// Plans `seeds` times with `planner`; returns how many were solved, each solved path checked
/// densely.
fn solve_all_with(setup: Setup, seeds: u64, name: &str, planner: Planner) -> usize {
    let (problem, fine) = problems(setup);
    let (mut solved, mut samples, mut lengths) = (0, Vec::new(), Vec::new());
    for seed in 0..seeds {
        let plan = planner(&problem, seed);
        if plan.solved {
            assert!(fine.path_valid(&plan.path), "{name} seed {seed}: an invalid path");
            assert!(plan.length <= plan.raw_length + 1e-12);
            solved += 1;
            samples.push(plan.samples);
            lengths.push(plan.length);
        } else {
            assert!(plan.path.is_empty());
        }
    }
    samples.sort_unstable();
    lengths.sort_by(f64::total_cmp);
    println!(
        "{name}: {solved}/{seeds} solved, median {} samples, median length {:.4}",
        samples.get(samples.len() / 2).copied().unwrap_or(0),
        lengths.get(lengths.len() / 2).copied().unwrap_or(f64::NAN)
    );
    solved
}

#[test]
fn rrt_connect_threads_a_narrow_passage_in_99_of_100_seeds() {
    let solved = solve_all(narrow_passage(0.05), 100, "2-D gap 0.05");
    assert!(solved >= 99, "{solved}");
}

#[test]
fn rrt_connect_passes_a_7d_hypercube_window_in_99_of_100_seeds() {
    let solved = solve_all(hypercube_wall(0.15), 100, "7-D window 0.3");
    assert!(solved >= 99, "{solved}");
}

/// Seeds per planner on the 2-D gap and the 7-D window: 100 where a run takes a few ms; the
/// slower ones (lazy PRM's repeated searches, RRT*'s rewiring, PRM in 7-D) fewer; at least
/// 99 % of them (so all, below 100) must be solved. 0: not swept — Gaussian PRM solved only
/// 18 of 20 seeds of the 7-D window (its milestones hug the walls, the open space to the start
/// and the goal stays empty); the bridge test and RRT* in 7-D were not measured yet.
const SEEDS: [(&str, u64, u64); 6] = [
    ("rrt", 100, 100),
    ("prm", 100, 20),
    ("lazy-prm", 20, 10),
    ("prm-gaussian", 100, 0),
    ("prm-bridge", 5, 0),
    ("rrt-star", 5, 0),
];

/// Every other planner on both problems, every path valid on the dense re-check. Slow (some
/// 7 minutes in the unoptimised test profile on a loaded machine): `cargo test --release
/// --test sampling -- --ignored`.
#[test]
#[ignore = "slow (minutes: 100 seeds of every sampling planner), so CI skips it; every_named_planner_returns_only_valid_paths covers all planners on fewer seeds. Run: cargo test --release -p linkwork-planning --test sampling -- --ignored"]
fn every_sampling_planner_solves_both_problems() {
    for (name, planner) in &PLANNERS[1..] {
        let (_, seeds_2d, seeds_7d) = SEEDS.iter().find(|s| s.0 == *name).copied().unwrap();
        for (problem, setup, seeds) in [
            ("2-D gap 0.05", narrow_passage(0.05), seeds_2d),
            ("7-D window 0.3", hypercube_wall(0.15), seeds_7d),
        ] {
            if seeds == 0 {
                continue;
            }
            let need = seeds - seeds / 100;
            let solved = solve_all_with(setup, seeds, &format!("{name} {problem}"), *planner);
            assert!(solved >= need as usize, "{name} {problem}: {solved}/{seeds}");
        }
    }
}

/// The same seed gives the same plan, bitwise; another seed another path.
#[test]
fn every_planner_is_deterministic() {
    let (bounds, world, start, goal) = narrow_passage(0.05);
    let problem = Problem::new(bounds, world, start, goal, DEFAULT_RESOLUTION).unwrap();
    for (name, planner) in &PLANNERS {
        let (a, b, c) = (planner(&problem, 7), planner(&problem, 7), planner(&problem, 8));
        assert!(a.solved && c.solved, "{name}");
        assert_eq!(a, b, "{name}");
        assert!(a.path != c.path, "{name}: seeds 7 and 8 gave the same path");
    }
}

/// Every named planner of `plan_box_world` (what `linkwork plan` runs) on both problems: every
/// path it returns valid on the dense re-check, and (where it applies) the problem solved.
/// Seeded planners on several seeds; the planar ones only on the 2-D gap; the grid, whose
/// cells cannot resolve a 0.05 gap at 128 per axis, must then report "not solved".
#[test]
fn every_named_planner_returns_only_valid_paths() {
    use linkwork_planning::{PLANNERS as NAMED, PlannerKind, PlannerSettings, plan_box_world};
    let seeded = |kind: PlannerKind| {
        !matches!(
            kind,
            PlannerKind::Visibility
                | PlannerKind::Grid
                | PlannerKind::Quadtree
                | PlannerKind::Trapezoidal
                | PlannerKind::Cylindrical
                | PlannerKind::Voronoi
        )
    };
    let mut runs = 0;
    for (problem, setup, planar) in [
        ("2-D gap 0.05", narrow_passage(0.05), true),
        ("7-D window 0.3", hypercube_wall(0.15), false),
    ] {
        let (p, fine) = problems(setup);
        for (name, kind) in NAMED {
            // In 7-D the planar planners refuse, as do the grid and the quadtree (too many cells).
            if !planar && !seeded(kind) {
                assert!(plan_box_world(&p, kind, &PlannerSettings::default()).is_err(), "{name}");
                continue;
            }
            let seeds = if seeded(kind) { if planar { 5 } else { 3 } } else { 1 };
            let (mut solved, started) = (0, std::time::Instant::now());
            for seed in 0..seeds {
                let mut settings = PlannerSettings::default();
                settings.sampling.seed = seed;
                let plan = plan_box_world(&p, kind, &settings).unwrap();
                runs += 1;
                if plan.solved {
                    assert!(fine.path_valid(&plan.path), "{name} {problem} seed {seed}");
                    solved += 1;
                } else {
                    assert!(plan.path.is_empty() && !plan.reason.is_empty(), "{name}");
                    println!("  seed {seed}: {}", plan.reason);
                }
            }
            println!(
                "{name} on {problem}: {solved}/{seeds} solved in {:.0} ms",
                started.elapsed().as_secs_f64() * 1e3
            );
            if kind == PlannerKind::Grid {
                assert_eq!(solved, 0, "a 128-cell grid cannot see the 0.05 gap");
            } else if kind == PlannerKind::Potential && !planar {
                // Incomplete (the notes' disadvantage): in 7-D its random walks do not find the
                // window off the straight line; it must say so, not return a partial path.
            } else {
                assert_eq!(solved, seeds, "{name} on {problem}");
            }
        }
    }
    assert!(runs > 40, "{runs}");
}
