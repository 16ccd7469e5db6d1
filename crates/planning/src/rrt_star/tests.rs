use super::*;
use crate::polygon::ConvexPolygon;
use crate::space::{AxisBox, DEFAULT_RESOLUTION};
use crate::visibility::PolygonWorld;
use linkwork_geometry::nalgebra::Point2;

/// A 10 × 10 world with one square obstacle [4, 6]² off the line from (1, 4) to (9, 5.5).
fn one_box() -> (Problem<PolygonWorld>, f64) {
    let p = Point2::new;
    let world = PolygonWorld::new()
        .with_obstacle("box", ConvexPolygon::rectangle(p(4.0, 3.0), p(6.0, 6.0)).unwrap())
        .unwrap();
    let (s, g) = (p(1.0, 4.0), p(9.0, 5.5));
    let exact = world.shortest_path(&s, &g).unwrap().unwrap().1.length;
    let bounds = AxisBox::new("bounds", vec![0.0, 0.0], vec![10.0, 10.0]).unwrap();
    let problem =
        Problem::new(bounds, world, vec![s.x, s.y], vec![g.x, g.y], DEFAULT_RESOLUTION).unwrap();
    (problem, exact)
}

#[test]
fn the_unit_ball_volumes_and_gamma() {
    let pi = std::f64::consts::PI;
    for (d, v) in
        [(1, 2.0), (2, pi), (3, 4.0 * pi / 3.0), (4, pi * pi / 2.0), (7, 16.0 * pi.powi(3) / 105.0)]
    {
        assert!((unit_ball_volume(d) - v).abs() < 1e-12, "d = {d}");
    }
    // 2-D, area 100: γ* = (2 · 1.5)^(1/2) (100 / π)^(1/2) = √3 · 5.6419.
    let (problem, _) = one_box();
    assert!((gamma(&problem, 1.0) - 3f64.sqrt() * (100.0 / pi).sqrt()).abs() < 1e-12);
}

#[test]
fn costs_are_consistent_after_rewiring() {
    let (problem, _) = one_box();
    let options = PlanOptions { seed: 3, max_samples: 1500, ..PlanOptions::default() };
    let star = grow_star(&problem, &options, &RrtOptions::default(), &mut Rng::seed_from_u64(3));
    let t = &star.tree;
    assert!(star.rewires > 50, "{} rewires", star.rewires);
    assert!(!star.goal_links.is_empty());
    let mut children = 0;
    for i in 1..t.nodes.len() {
        let p = t.parent[i] as usize;
        let expected = t.cost[p] + distance(t.nodes.point(p), t.nodes.point(i));
        assert!((t.cost[i] - expected).abs() < 1e-9, "node {i}: {} vs {expected}", t.cost[i]);
        assert_eq!(t.children[p].iter().filter(|&&c| c as usize == i).count(), 1);
        children += t.children[i].len();
    }
    assert_eq!(children + t.children[0].len(), t.nodes.len() - 1);
}

#[test]
fn rrt_star_approaches_the_exact_optimum_and_improves_with_samples() {
    let (problem, exact) = one_box();
    let (mut few, mut many) = (Vec::new(), Vec::new());
    for seed in 0..5 {
        let o = |n| PlanOptions { seed, max_samples: n, simplify: false, ..PlanOptions::default() };
        let star = RrtOptions { improve_samples: usize::MAX, ..RrtOptions::default() };
        let a = rrt_star(&problem, &o(500), &star);
        let b = rrt_star(&problem, &o(3000), &star);
        assert!(a.solved && b.solved, "seed {seed}");
        // Never below the optimum, never worse with more samples (same seed, same start).
        assert!(
            b.length >= exact - 1e-9 && b.length <= a.length + 1e-12,
            "{} {}",
            a.length,
            b.length
        );
        few.push(a.length / exact);
        many.push(b.length / exact);
    }
    few.sort_by(f64::total_cmp);
    many.sort_by(f64::total_cmp);
    let (f, m) = (few[2], many[2]);
    assert!(m < 1.03, "median ratio after 3000 samples {m}");
    assert!(m < f, "{m} {f}");
    // Plain RRT's raw path is farther from the optimum.
    let plain = rrt(
        &problem,
        &PlanOptions { simplify: false, ..PlanOptions::default() },
        &RrtOptions::default(),
    );
    assert!(plain.solved && plain.length > m * exact, "{}", plain.length);
}

#[test]
fn limits_give_no_path() {
    // A wall across the whole world: no path.
    let world = PolygonWorld::new()
        .with_obstacle(
            "wall",
            ConvexPolygon::rectangle(Point2::new(4.0, -1.0), Point2::new(6.0, 11.0)).unwrap(),
        )
        .unwrap();
    let bounds = AxisBox::new("bounds", vec![0.0, 0.0], vec![10.0, 10.0]).unwrap();
    let problem =
        Problem::new(bounds, world, vec![1.0, 4.0], vec![9.0, 5.5], DEFAULT_RESOLUTION).unwrap();
    let o = PlanOptions { max_samples: 0, ..PlanOptions::default() };
    for plan in
        [rrt(&problem, &o, &RrtOptions::default()), rrt_star(&problem, &o, &RrtOptions::default())]
    {
        assert!(!plan.solved && plan.path.is_empty() && plan.reason == "sample limit", "{plan:?}");
    }
    let o = PlanOptions { time_limit: Some(std::time::Duration::ZERO), ..PlanOptions::default() };
    for plan in
        [rrt(&problem, &o, &RrtOptions::default()), rrt_star(&problem, &o, &RrtOptions::default())]
    {
        assert!(!plan.solved && plan.reason == "time limit" && plan.samples == 63, "{plan:?}");
    }
}

#[test]
fn the_tree_is_recorded_on_request_only() {
    let (problem, _) = one_box();
    let o = PlanOptions { max_samples: 300, ..PlanOptions::default() };
    let off = rrt_star(&problem, &o, &RrtOptions::default());
    assert!(off.graph.is_empty() && off.graph_states.is_empty());
    let on = rrt_star(&problem, &PlanOptions { record_graph: true, ..o }, &RrtOptions::default());
    assert_eq!(on.graph.len() + 1, on.graph_states.len());
    assert!(on.graph.iter().all(|[a, b]| a < &on.graph_states.len() && b < &on.graph_states.len()));
    assert_eq!(on.path, off.path);
}
