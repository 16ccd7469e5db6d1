use super::*;
use crate::polygon::ConvexPolygon;
use crate::space::{AxisBox, BoxWorld, DEFAULT_RESOLUTION, Discretized};
use crate::visibility::PolygonWorld;
use linkwork_geometry::nalgebra::Point2;

fn b(lo: &[f64], hi: &[f64]) -> AxisBox {
    AxisBox::new("o", lo.to_vec(), hi.to_vec()).unwrap()
}

/// The U-shaped trap of three boxes, open toward the start, the goal behind its base.
fn trap_world() -> BoxWorld {
    BoxWorld::new(2)
        .with_obstacle("base", b(&[6.0, 3.0], &[6.5, 7.0]))
        .unwrap()
        .with_obstacle("lower arm", b(&[3.5, 2.5], &[6.5, 3.0]))
        .unwrap()
        .with_obstacle("upper arm", b(&[3.5, 7.0], &[6.5, 7.5]))
        .unwrap()
}

fn trap_from(start: [f64; 2]) -> Problem<BoxWorld> {
    let bounds = b(&[0.0, 0.0], &[10.0, 10.0]);
    Problem::new(bounds, trap_world(), start.to_vec(), vec![9.0, 5.0], DEFAULT_RESOLUTION).unwrap()
}

fn trap() -> Problem<BoxWorld> {
    trap_from([2.0, 5.0])
}

fn field() -> PotentialField {
    PotentialField::new(1.0, 1.0, 1.0).unwrap()
}

fn options(escape: Escape) -> DescentOptions {
    DescentOptions { escape, ..DescentOptions::default() }
}

/// The exact shortest path round the trap: the visibility graph of its boxes as polygons, the
/// base grown over the arms' ends (the same closed set) so that no seam between two polygons
/// is left open.
fn shortest_round_the_trap() -> f64 {
    let r = |lo: (f64, f64), hi: (f64, f64)| {
        ConvexPolygon::rectangle(Point2::new(lo.0, lo.1), Point2::new(hi.0, hi.1)).unwrap()
    };
    let polygons = PolygonWorld::new()
        .with_obstacle("base", r((6.0, 2.5), (6.5, 7.5)))
        .unwrap()
        .with_obstacle("lower arm", r((3.5, 2.5), (6.5, 3.0)))
        .unwrap()
        .with_obstacle("upper arm", r((3.5, 7.0), (6.5, 7.5)))
        .unwrap();
    let route = polygons.shortest_path(&Point2::new(2.0, 5.0), &Point2::new(9.0, 5.0));
    let length = route.unwrap().unwrap().1.length;
    // Round a corner of the cup's mouth and one of its base: (3.5, 2.5), (6.5, 2.5).
    let expected = 8.5f64.sqrt() + 3.0 + 12.5f64.sqrt();
    assert!((length - expected).abs() < 1e-12, "{length}");
    length
}

#[test]
fn plain_descent_stalls_in_the_trap_and_the_minimum_is_detected() {
    let p = trap();
    let (plan, report) = plan_potential(&p, &field(), &options(Escape::None)).unwrap();
    assert!(!plan.solved && plan.path.is_empty() && plan.reason == "local minimum", "{plan:?}");
    assert_eq!(report.first_stop, Stop::NoProgress);
    assert_eq!((report.minima, report.walks, report.escapes, report.navigation), (1, 0, 0, false));
    // Along y = 5 the arms are beyond ρ0 and pull equally: the descent stays on the axis and
    // stops in front of the base where κ (9 − x) = η (1/ρ − 1)/ρ², ρ = 6 − x ≈ 0.52 — at the
    // least potential its 0.05 steps from x = 2 meet, x = 5.5 (70 steps).
    let stall = report.stall.clone().unwrap();
    assert_eq!(stall[1], 5.0);
    assert!((stall[0] - 5.5).abs() < 1e-9, "{stall:?}");
    assert_eq!(report.descent.len(), 71);
    assert_eq!(report.descent.last(), Some(&stall));
    // The window's steps beyond the minimum were taken, then cut off the descent.
    assert_eq!(report.descent_steps, 70 + DescentOptions::default().window);
    // The stall is a local minimum of the potential along x and y (at the step's scale).
    let world = BoundedWorld { world: p.validity(), walls: Some(p.bounds()) };
    let u = |x: f64, y: f64| field().potential(&world, p.goal(), &[x, y]).unwrap();
    let here = u(stall[0], stall[1]);
    for (dx, dy) in [(0.05, 0.0), (-0.05, 0.0), (0.0, 0.05), (0.0, -0.05)] {
        assert!(u(stall[0] + dx, stall[1] + dy) > here, "({dx}, {dy})");
    }
}

#[test]
fn each_stop_reason_has_its_positive_control() {
    let p = trap();
    // The force falls below ε: from x = 2 the goal pulls with 9 − x, below 5 past x = 4 (40
    // steps), 5 from the goal.
    let small = DescentOptions { min_force: 5.0, ..options(Escape::None) };
    let (plan, report) = plan_potential(&p, &field(), &small).unwrap();
    assert_eq!(report.first_stop, Stop::SmallForce);
    let stall = report.stall.unwrap();
    assert!((stall[0] - 4.0).abs() < 0.05 + 1e-9 && stall[1] == 5.0, "{stall:?}");
    assert_eq!(report.descent_steps, 41);
    assert!(!plan.solved);
    // Blocked: without repulsion (η = 0) the descent runs into the base; at the base every
    // step along the force, halved 8 times, enters it.
    let bare = PotentialField::new(1.0, 0.0, 1.0).unwrap();
    let (plan, report) = plan_potential(&p, &bare, &options(Escape::None)).unwrap();
    assert_eq!(report.first_stop, Stop::Blocked);
    let stall = report.stall.unwrap();
    assert!(stall[0] < 6.0 && stall[0] > 6.0 - 0.05 / 256.0 - 1e-12, "{stall:?}");
    assert!(!plan.solved && plan.reason == "local minimum");
    // The step budget.
    let short = DescentOptions { max_steps: 10, ..options(Escape::None) };
    let (plan, report) = plan_potential(&p, &field(), &short).unwrap();
    assert_eq!(
        (report.first_stop, report.stall.is_none(), report.minima),
        (Stop::StepLimit, true, 0)
    );
    assert!(!plan.solved && plan.reason == "step limit" && report.descent_steps == 10);
    assert!(Stop::NoProgress.is_minimum() && !Stop::Goal.is_minimum());
}

#[test]
fn random_walks_escape_the_trap_for_at_least_95_of_100_seeds() {
    let p = trap();
    let (mut solved, mut walks, mut minima) = (0, 0, 0);
    for seed in 0..100 {
        let (plan, report) =
            plan_potential(&p, &field(), &DescentOptions { seed, ..DescentOptions::default() })
                .unwrap();
        assert_eq!(report.first_stop, Stop::NoProgress);
        walks += report.walks;
        minima += report.minima;
        if plan.solved {
            solved += 1;
            assert!(p.path_valid(&plan.path), "seed {seed}");
            assert!(report.escapes >= 1 && report.walk_steps > 0, "seed {seed}: {report:?}");
            assert_eq!(plan.length, plan.raw_length);
        } else {
            assert!(plan.path.is_empty() && plan.reason == "the random walks ran out");
        }
    }
    assert!(solved >= 95, "{solved} of 100 seeds escaped");
    // A walk is tried at every minimum met but the last one; every walk ends at a minimum or
    // at the goal.
    assert!(walks >= 100 && minima >= walks, "{walks} walks, {minima} minima");
    // Shortcut, the escaped path is no shorter than the exact optimum round the trap.
    let exact = shortest_round_the_trap();
    for seed in 0..5 {
        let o = DescentOptions { seed, simplify: true, ..DescentOptions::default() };
        let (plan, _) = plan_potential(&p, &field(), &o).unwrap();
        assert!(plan.solved && p.path_valid(&plan.path));
        assert!(
            plan.length >= exact - 1e-9 && plan.length < 1.1 * exact,
            "{} {exact}",
            plan.length
        );
        assert!(plan.length < plan.raw_length);
    }
}

#[test]
fn the_navigation_function_always_escapes() {
    let nav = options(Escape::NavigationFunction { cells_per_axis: 100 });
    let exact = shortest_round_the_trap();
    let mut trapped = 0;
    for sx in [1.0, 2.0, 3.0, 4.0, 5.0] {
        for sy in [4.0, 4.5, 5.0, 5.5, 6.0] {
            let p = trap_from([sx, sy]);
            let (plan, report) = plan_potential(&p, &field(), &nav).unwrap();
            assert!(plan.solved && p.path_valid(&plan.path), "start ({sx}, {sy}): {plan:?}");
            if report.first_stop == Stop::Goal {
                assert!(!report.navigation);
                continue;
            }
            trapped += 1;
            assert!(report.navigation && report.escapes == 1 && report.navigation_cells > 9000);
            if (sx, sy) == (2.0, 5.0) {
                // Descent to the stall (3.5), then the grid's route round the trap.
                assert!(
                    plan.length > exact && plan.length < 3.5 + 1.2 * exact,
                    "{} {exact}",
                    plan.length
                );
            }
        }
    }
    assert!(trapped >= 20, "{trapped} of 25 starts were trapped");
}

#[test]
fn a_three_dimensional_cup_is_escaped_by_both() {
    // A cup open toward −x, its base at x = 6: four walls round a square mouth and a base.
    let cup = BoxWorld::new(3)
        .with_obstacle("base", b(&[6.0, 3.0, 3.0], &[6.5, 7.0, 7.0]))
        .unwrap()
        .with_obstacle("y<", b(&[3.5, 2.5, 2.5], &[6.5, 3.0, 7.5]))
        .unwrap()
        .with_obstacle("y>", b(&[3.5, 7.0, 2.5], &[6.5, 7.5, 7.5]))
        .unwrap()
        .with_obstacle("z<", b(&[3.5, 2.5, 2.5], &[6.5, 7.5, 3.0]))
        .unwrap()
        .with_obstacle("z>", b(&[3.5, 2.5, 7.0], &[6.5, 7.5, 7.5]))
        .unwrap();
    let p = Problem::new(
        b(&[0.0; 3], &[10.0; 3]),
        cup,
        vec![2.0, 5.0, 5.0],
        vec![9.0, 5.0, 5.0],
        DEFAULT_RESOLUTION,
    )
    .unwrap();
    let (plan, report) = plan_potential(&p, &field(), &options(Escape::None)).unwrap();
    assert!(!plan.solved && report.first_stop == Stop::NoProgress);
    let nav = options(Escape::NavigationFunction { cells_per_axis: 30 });
    let (plan, report) = plan_potential(&p, &field(), &nav).unwrap();
    assert!(plan.solved && p.path_valid(&plan.path) && report.navigation);
    let solved = (0..10)
        .filter(|&seed| {
            let (plan, _) =
                plan_potential(&p, &field(), &DescentOptions { seed, ..DescentOptions::default() })
                    .unwrap();
            assert!(!plan.solved || p.path_valid(&plan.path));
            plan.solved
        })
        .count();
    assert!(solved >= 8, "{solved} of 10");
}

#[test]
fn straight_descent_in_an_empty_world_takes_a_predictable_number_of_steps() {
    use linkwork_geometry::random::Rng;
    let bounds = b(&[0.0, 0.0], &[10.0, 10.0]);
    // Exactly: 8 / 0.25 = 32 steps along y = 5, each a quarter (exact in binary).
    let p = Problem::new(bounds.clone(), BoxWorld::new(2), vec![1.0, 5.0], vec![9.0, 5.0], 0.002)
        .unwrap();
    let o = DescentOptions { step: 0.25, walls: false, ..DescentOptions::default() };
    let (plan, report) = plan_potential(&p, &field(), &o).unwrap();
    assert_eq!((report.first_stop, report.descent_steps, plan.path.len()), (Stop::Goal, 32, 33));
    assert_eq!(plan.length, 8.0);
    assert!(plan.path.iter().enumerate().all(|(k, q)| q == &vec![1.0 + 0.25 * k as f64, 5.0]));
    // Anywhere: a step of α until within max(α, tolerance), then one to the goal —
    // ⌈(d − max(α, tol)) / α⌉ + 1 steps, all on the straight line; with walls far away too,
    // and for the conic attraction (its force points the same way).
    let mut rng = Rng::seed_from_u64(8);
    let mut cases = 0;
    while cases < 200 {
        let s: Vec<f64> = (0..2).map(|_| rng.uniform_range(2.0, 8.0)).collect();
        let g: Vec<f64> = (0..2).map(|_| rng.uniform_range(2.0, 8.0)).collect();
        let (step, tol) = (rng.uniform_range(0.02, 0.3), rng.uniform_range(0.0, 0.4));
        let d = distance(&s, &g);
        let reach = step.max(tol);
        let ratio = (d - reach) / step;
        if d <= reach || (ratio - ratio.round()).abs() < 1e-6 {
            continue;
        }
        cases += 1;
        let p =
            Problem::new(bounds.clone(), BoxWorld::new(2), s.clone(), g.clone(), 0.002).unwrap();
        let f = if cases % 2 == 0 { field() } else { field().with_conic(1.0).unwrap() };
        let o = DescentOptions {
            step,
            goal_tolerance: tol,
            walls: cases % 3 == 0,
            ..DescentOptions::default()
        };
        let (plan, report) = plan_potential(&p, &f, &o).unwrap();
        // Walls at least 2 away repel beyond ρ0 = 1: nothing.
        assert_eq!(report.descent_steps, ratio.ceil() as usize + 1, "case {cases}");
        assert!(plan.solved && p.path_valid(&plan.path));
        assert!((plan.length - d).abs() < 1e-9 * d.max(1.0), "{} vs {d}", plan.length);
    }
}

#[test]
fn every_returned_path_passes_the_dense_recheck_in_other_worlds() {
    // The trap checked state by state (no exact motion check).
    let t = trap();
    let dense = Problem::new(
        t.bounds().clone(),
        Discretized(trap_world()),
        t.start().to_vec(),
        t.goal().to_vec(),
        DEFAULT_RESOLUTION,
    )
    .unwrap();
    for seed in 0..5 {
        let (plan, _) =
            plan_potential(&dense, &field(), &DescentOptions { seed, ..DescentOptions::default() })
                .unwrap();
        assert!(
            plan.solved && dense.path_valid(&plan.path) && t.path_valid(&plan.path),
            "seed {seed}"
        );
    }
    // A polygon trap: a wedge of two slanted bars and a base.
    let p = |xy: &[(f64, f64)]| {
        ConvexPolygon::hull(&xy.iter().map(|&(x, y)| Point2::new(x, y)).collect::<Vec<_>>())
            .unwrap()
    };
    let world = PolygonWorld::new()
        .with_obstacle("base", p(&[(6.0, 3.0), (6.5, 3.0), (6.5, 7.0), (6.0, 7.0)]))
        .unwrap()
        .with_obstacle("lower", p(&[(3.5, 2.0), (4.0, 2.0), (6.5, 3.0), (6.0, 3.5)]))
        .unwrap()
        .with_obstacle("upper", p(&[(3.5, 8.0), (6.0, 6.5), (6.5, 7.0), (4.0, 8.0)]))
        .unwrap();
    let problem = Problem::new(
        b(&[0.0, 0.0], &[10.0, 10.0]),
        world,
        vec![2.0, 5.0],
        vec![9.0, 5.0],
        DEFAULT_RESOLUTION,
    )
    .unwrap();
    let (plan, report) = plan_potential(&problem, &field(), &options(Escape::None)).unwrap();
    assert!(!plan.solved && report.first_stop.is_minimum(), "{report:?}");
    let nav = options(Escape::NavigationFunction { cells_per_axis: 80 });
    let (plan, _) = plan_potential(&problem, &field(), &nav).unwrap();
    assert!(plan.solved && problem.path_valid(&plan.path));
    let solved = (0..20)
        .filter(|&seed| {
            let (plan, _) = plan_potential(
                &problem,
                &field(),
                &DescentOptions { seed, ..DescentOptions::default() },
            )
            .unwrap();
            assert!(!plan.solved || problem.path_valid(&plan.path));
            plan.solved
        })
        .count();
    assert!(solved >= 18, "{solved} of 20");
}

#[test]
fn hostile_parameters_are_typed_errors() {
    let p = trap();
    let err =
        |f: PotentialField, o: DescentOptions| plan_potential(&p, &f, &o).unwrap_err().to_string();
    let d = DescentOptions::default();
    let f = field();
    assert!(
        err(PotentialField { influence: 0.0, ..f }, d).contains("influence: must be > 0, got 0")
    );
    assert!(err(PotentialField { influence: -1.0, ..f }, d).contains("influence: must be > 0"));
    assert!(
        err(PotentialField { attraction: f64::NAN, ..f }, d)
            .contains("attraction is not finite: NaN")
    );
    assert!(
        err(PotentialField { repulsion: f64::NAN, ..f }, d).contains("repulsion is not finite")
    );
    assert!(
        err(f, DescentOptions { step: 0.0, ..d })
            .contains("potential planner step: must be > 0, got 0")
    );
    assert!(err(f, DescentOptions { step: f64::NAN, ..d }).contains("step is not finite"));
    assert!(
        err(f, DescentOptions { goal_tolerance: -1.0, ..d })
            .contains("goal_tolerance: must be ≥ 0")
    );
    assert!(
        err(f, DescentOptions { min_force: f64::INFINITY, ..d })
            .contains("min_force is not finite")
    );
    assert!(err(f, DescentOptions { window: 0, ..d }).contains("window"));
    let walk = RandomWalk::default();
    let with = |w: RandomWalk| DescentOptions { escape: Escape::RandomWalk(w), ..d };
    assert!(
        err(f, with(RandomWalk { growth: 0.5, ..walk })).contains("growth: must be finite and ≥ 1")
    );
    assert!(err(f, with(RandomWalk { step: 0.0, ..walk })).contains("random walk step"));
    assert!(err(f, with(RandomWalk { first_length: 0, ..walk })).contains("first_length"));
    let nav =
        |n: usize| DescentOptions { escape: Escape::NavigationFunction { cells_per_axis: n }, ..d };
    assert!(err(f, nav(1)).contains("cells_per_axis: must be at least 2"));
    assert!(err(f, nav(100_000)).contains("cells_per_axis"));
    let p4 =
        Problem::new(b(&[0.0; 4], &[1.0; 4]), BoxWorld::new(4), vec![0.2; 4], vec![0.8; 4], 0.002)
            .unwrap();
    let e = plan_potential(&p4, &f, &nav(10)).unwrap_err().to_string();
    assert!(e.contains("2-D and 3-D; this problem has 4"), "{e}");
    // A start on a wall of the bounds: the potential is infinite there.
    let on_wall = trap_from([0.0, 5.0]);
    let e = plan_potential(&on_wall, &f, &d).unwrap_err().to_string();
    assert!(
        e.contains("the start [0.0, 5.0] is not valid") && e.contains("lower wall x0 = 0"),
        "{e}"
    );
    // Without walls it is a fine start.
    assert!(plan_potential(&on_wall, &f, &DescentOptions { walls: false, ..d }).is_ok());
}

#[test]
fn the_same_seed_gives_the_same_path_bitwise() {
    let p = trap();
    for simplify in [false, true] {
        let o = DescentOptions { seed: 17, simplify, ..DescentOptions::default() };
        let (a, ra) = plan_potential(&p, &field(), &o).unwrap();
        let (b, rb) = plan_potential(&p, &field(), &o).unwrap();
        assert!(a.solved);
        assert_eq!((&a, &ra), (&b, &rb));
        let bits =
            |plan: &Plan| -> Vec<u64> { plan.path.iter().flatten().map(|x| x.to_bits()).collect() };
        assert_eq!(bits(&a), bits(&b));
        let (c, _) = plan_potential(&p, &field(), &DescentOptions { seed: 18, ..o }).unwrap();
        assert!(c.solved && c.path != a.path);
    }
}
