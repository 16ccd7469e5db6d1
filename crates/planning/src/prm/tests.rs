use super::*;
use crate::space::{AxisBox, BoxWorld, DEFAULT_RESOLUTION};

fn b(lo: [f64; 2], hi: [f64; 2]) -> AxisBox {
    AxisBox::new("box", lo.to_vec(), hi.to_vec()).unwrap()
}

/// The 10 × 10 world split at x = 5 by a wall 0.2 thick with a gap of `gap` at y = 5.
fn wall(gap: f64) -> BoxWorld {
    BoxWorld::new(2)
        .with_obstacle("lower", b([4.9, 0.0], [5.1, 5.0]))
        .unwrap()
        .with_obstacle("upper", b([4.9, 5.0 + gap], [5.1, 10.0]))
        .unwrap()
}

fn problem(world: BoxWorld, start: [f64; 2], goal: [f64; 2]) -> Problem<BoxWorld> {
    let bounds = b([0.0, 0.0], [10.0, 10.0]);
    Problem::new(bounds, world, start.to_vec(), goal.to_vec(), DEFAULT_RESOLUTION).unwrap()
}

#[test]
fn prm_star_k_follows_the_formula() {
    assert_eq!(prm_star_k(0, 2), 1);
    assert_eq!(prm_star_k(1, 2), 1);
    // e · 1.5 · ln 100 = 18.78; e · (8/7) · ln 1000 = 21.46.
    assert_eq!(prm_star_k(100, 2), 19);
    assert_eq!(prm_star_k(1000, 7), 22);
}

#[test]
fn a_roadmap_is_built_once_and_queried_many_times() {
    let p = problem(wall(0.5), [1.0, 5.0], [9.0, 5.0]);
    let mut roadmap = Roadmap::new(&p, &PrmOptions::default(), 4);
    assert_eq!(roadmap.grow(&p, 3000, usize::MAX, None), "");
    let built = roadmap.stats();
    assert_eq!(built.samples, 3000);
    // Every edge was checked and is valid (the exact segment test as the reference).
    assert_eq!(built.edges_checked, built.edges + built.edges_invalid);
    assert!(built.edges_invalid > 0 && built.edges > 1000, "{built:?}");
    for [a, c] in roadmap.edges() {
        assert!(
            p.validity().motion_exact(roadmap.milestone(a), roadmap.milestone(c)) == Some(true)
        );
    }
    let queries = [([1.0, 1.0], [9.0, 9.0]), ([0.5, 9.5], [9.5, 0.5]), ([2.0, 5.0], [8.0, 5.2])];
    for (s, g) in queries {
        let q = problem(wall(0.5), s, g);
        let plan = roadmap.query(&q, &PlanOptions::default()).unwrap();
        assert!(plan.solved && q.path_valid(&plan.path), "{s:?} → {g:?}: {plan:?}");
        assert!(plan.checks > 0 && plan.samples == 3000);
    }
    // Queries draw no samples and add no milestones.
    assert_eq!(roadmap.stats().samples, built.samples);
    assert_eq!(roadmap.len(), built.milestones);
    let wrong = Problem::new(
        AxisBox::new("b", vec![0.0; 3], vec![1.0; 3]).unwrap(),
        BoxWorld::new(3),
        vec![0.1; 3],
        vec![0.9; 3],
        DEFAULT_RESOLUTION,
    )
    .unwrap();
    assert!(
        roadmap
            .query(&wrong, &PlanOptions::default())
            .unwrap_err()
            .to_string()
            .contains("expected 2")
    );
}

#[test]
fn lazy_checks_fewer_motions_on_the_same_roadmap() {
    let p = problem(wall(0.3), [1.0, 5.0], [9.0, 5.0]);
    let (mut eager, mut lazy) = (
        Roadmap::new(&p, &PrmOptions::default(), 11),
        Roadmap::new(&p, &PrmOptions { lazy: true, ..PrmOptions::default() }, 11),
    );
    eager.grow(&p, 4000, usize::MAX, None);
    lazy.grow(&p, 4000, usize::MAX, None);
    assert_eq!(eager.len(), lazy.len());
    assert!((0..eager.len()).all(|i| eager.milestone(i) == lazy.milestone(i)));
    let (e, l) = (
        eager.query(&p, &PlanOptions::default()).unwrap(),
        lazy.query(&p, &PlanOptions::default()).unwrap(),
    );
    assert!(e.solved && l.solved && p.path_valid(&l.path), "{e:?} {l:?}");
    let (es, ls) = (eager.stats(), lazy.stats());
    // The lazy roadmap holds every candidate edge; it checked few and found some invalid.
    assert_eq!(ls.edges, es.edges + es.edges_invalid);
    assert!(ls.edges_invalid > 0 && ls.edges_checked < es.edges_checked / 10, "{ls:?} {es:?}");
    assert!(ls.motion_checks * 10 < es.motion_checks && ls.checks < es.checks);
    // The eager roadmap's shortest route is no longer than the lazy one's (whose edges are a
    // superset with the invalid ones removed: the same valid graph, so the same raw length).
    assert!((e.raw_length - l.raw_length).abs() < 1e-9, "{} {}", e.raw_length, l.raw_length);
}

/// The share of `count` milestones of `sampler` within `d` of an obstacle of the wall world (gap
/// 0.3), and the states drawn for them.
fn near_share(sampler: Sampler, d: f64, count: usize) -> (f64, usize) {
    let world = wall(0.3);
    let p = problem(world.clone(), [1.0, 5.0], [9.0, 5.0]);
    let mut rng = Rng::seed_from_u64(5);
    let (mut q, mut partner) = (vec![0.0; 2], vec![0.0; 2]);
    let (mut near, mut found, mut drawn) = (0, 0, 0);
    while found < count {
        let (ok, n, _) = sampler.draw(&p, &mut rng, &mut q, &mut partner);
        drawn += n;
        if !ok {
            continue;
        }
        assert!(p.state_valid(&q));
        found += 1;
        let close = world.obstacles().iter().any(|(_, o)| {
            let d2: f64 =
                (0..2).map(|k| (o.lo()[k] - q[k]).max(q[k] - o.hi()[k]).max(0.0).powi(2)).sum();
            d2.sqrt() <= d
        });
        near += usize::from(close);
    }
    (near as f64 / count as f64, drawn)
}

#[test]
fn obstacle_aware_samplers_put_milestones_near_obstacles() {
    let d = 0.3;
    let (uniform, n_uniform) = near_share(Sampler::Uniform, d, 1000);
    let (gaussian, n_gaussian) = near_share(Sampler::Gaussian { sigma: 0.01 }, d, 1000);
    let (bridge, n_bridge) = near_share(Sampler::Bridge { sigma: 0.01 }, d, 50);
    // Uniform: the band of width 0.3 around the wall is about 6.3 / 98 ≈ 6 % of the free area.
    // The obstacle-aware samplers pay for theirs in draws.
    assert!(n_uniform < 1100 && n_gaussian > 5 * n_uniform && n_bridge > n_gaussian);
    assert!((0.05..0.12).contains(&uniform), "{uniform}");
    assert!(
        gaussian > 0.6 && bridge > 0.95,
        "uniform {uniform}, Gaussian {gaussian}, bridge {bridge}"
    );
}

#[test]
fn limits_and_blocked_problems_give_no_path() {
    let blocked = problem(wall(0.0), [1.0, 5.0], [9.0, 5.0]);
    for lazy in [false, true] {
        let prm_options = PrmOptions { lazy, ..PrmOptions::default() };
        let plan = prm(
            &blocked,
            &PlanOptions { max_samples: 3000, ..PlanOptions::default() },
            &prm_options,
        );
        assert!(!plan.solved && plan.path.is_empty() && plan.reason == "sample limit", "{plan:?}");
        assert_eq!(plan.samples, 3000);
        let timed =
            PlanOptions { time_limit: Some(std::time::Duration::ZERO), ..PlanOptions::default() };
        let plan = prm(&blocked, &timed, &prm_options);
        assert!(!plan.solved && plan.path.is_empty() && plan.reason == "time limit", "{plan:?}");
    }
}

#[test]
fn the_roadmap_is_recorded_on_request_only() {
    let p = problem(wall(0.5), [1.0, 5.0], [9.0, 5.0]);
    let off = prm(&p, &PlanOptions::default(), &PrmOptions::default());
    assert!(off.solved && off.graph.is_empty() && off.graph_states.is_empty());
    let on = prm(
        &p,
        &PlanOptions { record_graph: true, ..PlanOptions::default() },
        &PrmOptions::default(),
    );
    assert_eq!(on.path, off.path);
    assert!(on.graph.len() > on.graph_states.len() && on.graph_states.len() > 100);
    assert!(on.graph.iter().all(|[a, c]| *a < on.graph_states.len() && *c < on.graph_states.len()));
}
