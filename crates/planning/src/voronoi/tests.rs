use super::*;
use crate::space::StateValidity;
use linkwork_geometry::random::Rng;

fn pt(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn rect(b: [f64; 4]) -> ConvexPolygon {
    ConvexPolygon::rectangle(pt(b[0], b[1]), pt(b[2], b[3])).unwrap()
}

fn box_world(boxes: &[[f64; 4]]) -> PolygonWorld {
    let mut w = PolygonWorld::new().within(pt(0.0, 0.0), pt(10.0, 10.0));
    for (k, b) in boxes.iter().enumerate() {
        w = w.with_obstacle(format!("o{k}"), rect(*b)).unwrap();
    }
    w
}

/// A corridor y ∈ [c − h, c + h] between two blocks over x ∈ [2, 8].
fn corridor(c: f64, h: f64) -> PolygonWorld {
    box_world(&[[2.0, -1.0, 8.0, c - h], [2.0, c + h, 8.0, 11.0]])
}

#[test]
fn a_symmetric_corridor_gives_its_mid_line_and_the_most_clearance() {
    let world = corridor(5.0, 1.0);
    let spacing = 0.05;
    let roadmap = VoronoiRoadmap::new(&world, spacing).unwrap();
    assert!(roadmap.sample_count() > 1000 && roadmap.graph().len() > 100);
    let plan = roadmap.plan(&pt(0.5, 2.0), &pt(9.5, 8.0), 0.0).unwrap();
    assert!(plan.plan.solved, "{}", plan.plan.reason);
    // Inside the corridor the path runs on its mid-line y = 5.
    let inside: Vec<&Vec<f64>> =
        plan.plan.path.iter().filter(|q| q[0] > 2.5 && q[0] < 7.5).collect();
    assert!(inside.len() > 10);
    for q in inside {
        assert!((q[1] - 5.0).abs() < 1e-3, "{q:?}");
    }
    // Its clearance on the diagram is the corridor's half-width, less the sampling error.
    assert!(plan.roadmap_clearance > 1.0 - spacing && plan.roadmap_clearance <= 1.0 + 1e-9);
    // Every node's clearance is exact: the distance to the nearer of the two blocks or a wall.
    for i in 0..roadmap.graph().len() {
        let s = roadmap.graph().state(i);
        let (x, y) = (s[0], s[1]);
        let d_box = |b: [f64; 4]| {
            let dx = (b[0] - x).max(x - b[2]).max(0.0);
            let dy = (b[1] - y).max(y - b[3]).max(0.0);
            dx.hypot(dy)
        };
        let exact = d_box([2.0, -1.0, 8.0, 4.0])
            .min(d_box([2.0, 6.0, 8.0, 11.0]))
            .min(x.min(10.0 - x))
            .min(y.min(10.0 - y));
        assert!((roadmap.clearance()[i] - exact).abs() < 1e-12, "node {i}");
        assert!(exact > 0.0);
    }
    // Every roadmap edge is free.
    for [a, b] in roadmap.graph_edges() {
        let (p, q) = (roadmap.graph().state(a), roadmap.graph().state(b));
        assert!(world.sees(&pt(p[0], p[1]), &pt(q[0], q[1])));
    }
}

#[test]
fn clearance_beats_the_visibility_path_on_corridor_worlds() {
    let mut rng = Rng::seed_from_u64(8);
    for case in 0..12 {
        let (c, h) = (rng.uniform_range(3.5, 6.5), rng.uniform_range(0.3, 1.5));
        let world = corridor(c, h);
        let roadmap = VoronoiRoadmap::new(&world, 0.05).unwrap();
        // Below the corridor on the left, above it on the right: the straight line is blocked
        // and the shortest path hugs the blocks' corners.
        let (s, g) = (
            pt(rng.uniform_range(0.2, 1.8), rng.uniform_range(0.2, c - h - 0.5)),
            pt(rng.uniform_range(8.2, 9.8), rng.uniform_range(c + h + 0.5, 9.8)),
        );
        assert!(!world.sees(&s, &g));
        let (path, _) = world.shortest_path(&s, &g).unwrap().unwrap();
        let visibility = path_clearance(&world, &path);
        assert!(visibility < 1e-9, "case {case}: {visibility}");
        let voronoi = roadmap.plan(&s, &g, 0.0).unwrap();
        assert!(voronoi.plan.solved, "case {case}");
        assert!(
            voronoi.clearance >= visibility - 1e-12,
            "case {case}: {} < {visibility}",
            voronoi.clearance
        );
        // The bottleneck is the corridor or the 2 m between the left wall and the blocks, or
        // where the ends join the diagram (on a branch into a corner, whose clearance grows
        // toward the trunk).
        let joined = |q: &Point2<f64>| roadmap.clearance()[roadmap.retract(q).unwrap()];
        let bottleneck = h.min(1.0).min(joined(&s)).min(joined(&g));
        assert!(
            voronoi.roadmap_clearance >= bottleneck - 0.05,
            "case {case}: {} vs {bottleneck}",
            voronoi.roadmap_clearance
        );
        // The smoothness term turns less and is deterministic.
        let smooth = roadmap.plan(&s, &g, 1.0).unwrap();
        assert!(smooth.plan.solved && smooth == roadmap.plan(&s, &g, 1.0).unwrap());
    }
}

/// Boxes with corners on the integer grid, away from the walls (or through them), never only
/// touching each other: each pair overlaps with area or is at least 1 apart.
fn spaced_boxes(rng: &mut Rng, n: usize) -> Vec<[f64; 4]> {
    let coords: [f64; 11] = [-1.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 11.0];
    let pick = |rng: &mut Rng| coords[(rng.next_u64() % coords.len() as u64) as usize];
    let mut boxes: Vec<[f64; 4]> = Vec::new();
    let mut tries = 0;
    while boxes.len() < n && tries < 10_000 {
        tries += 1;
        let (x0, x1, y0, y1) = (pick(rng), pick(rng), pick(rng), pick(rng));
        let b = [x0.min(x1), y0.min(y1), x0.max(x1), y0.max(y1)];
        if b[0] == b[2] || b[1] == b[3] || (b[2] - b[0]) * (b[3] - b[1]) > 30.0 {
            continue;
        }
        let touches = boxes.iter().any(|o| {
            let ox = b[2].min(o[2]) - b[0].max(o[0]);
            let oy = b[3].min(o[3]) - b[1].max(o[1]);
            ox >= 0.0 && oy >= 0.0 && (ox == 0.0 || oy == 0.0)
        });
        if !touches {
            boxes.push(b);
        }
    }
    boxes
}

#[test]
fn connectivity_agrees_with_the_visibility_graph_where_gaps_exceed_the_spacing() {
    let mut rng = Rng::seed_from_u64(12);
    let (mut solved, mut unsolved) = (0, 0);
    for case in 0..40 {
        let n = 2 + (rng.next_u64() % 6) as usize;
        let boxes = spaced_boxes(&mut rng, n);
        let world = box_world(&boxes);
        let roadmap = VoronoiRoadmap::new(&world, 0.1).unwrap();
        for _ in 0..4 {
            let mut q = || loop {
                let p = pt(rng.uniform_range(0.05, 9.95), rng.uniform_range(0.05, 9.95));
                if world.is_valid(&[p.x, p.y]) {
                    return p;
                }
            };
            let (s, g) = (q(), q());
            let optimum = world.shortest_path(&s, &g).unwrap();
            let plan = roadmap.plan(&s, &g, 0.0).unwrap();
            assert_eq!(
                plan.plan.solved,
                optimum.is_some(),
                "case {case}: {s} → {g} in {boxes:?}: {}",
                plan.plan.reason
            );
            if let Some((path, route)) = optimum {
                assert!(plan.plan.length >= route.length - 1e-9);
                let _ = path;
                assert!(
                    plan.plan
                        .path
                        .windows(2)
                        .all(|w| world.sees(&pt(w[0][0], w[0][1]), &pt(w[1][0], w[1][1])))
                );
                solved += 1;
            } else {
                assert!(plan.plan.path.is_empty());
                unsolved += 1;
            }
        }
    }
    assert!(solved >= 50 && unsolved >= 10, "{solved} solved, {unsolved} unsolved");
}

#[test]
fn hostile_inputs_are_typed_errors() {
    let world = corridor(5.0, 1.0);
    for spacing in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e-9] {
        assert!(
            matches!(VoronoiRoadmap::new(&world, spacing), Err(Error::Invalid { .. })),
            "{spacing}"
        );
    }
    let unbounded = PolygonWorld::new();
    assert!(matches!(VoronoiRoadmap::new(&unbounded, 0.1), Err(Error::Invalid { .. })));
    let nan = PolygonWorld::new().within(pt(0.0, 0.0), pt(f64::NAN, 1.0));
    assert!(matches!(VoronoiRoadmap::new(&nan, 0.1), Err(Error::NotFinite { .. })));
    let roadmap = VoronoiRoadmap::new(&world, 0.1).unwrap();
    assert!(matches!(
        roadmap.plan(&pt(5.0, 1.0), &pt(1.0, 1.0), 0.0),
        Err(Error::InvalidEndpoint { which: "start", .. })
    ));
    assert!(matches!(
        roadmap.plan(&pt(1.0, f64::NAN), &pt(1.0, 1.0), 0.0),
        Err(Error::NotFinite { .. })
    ));
    assert!(matches!(roadmap.plan(&pt(1.0, 1.0), &pt(1.0, 2.0), -2.0), Err(Error::Invalid { .. })));
    // No obstacles: the walls' diagram (the rectangle's medial axis) still plans.
    let empty = box_world(&[]);
    let roadmap = VoronoiRoadmap::new(&empty, 0.25).unwrap();
    let plan = roadmap.plan(&pt(1.0, 1.0), &pt(9.0, 8.0), 0.0).unwrap();
    assert!(plan.plan.solved && plan.clearance > 0.9, "{plan:?}");
    // A world closed by a wall across: not solved, no path.
    let split = box_world(&[[4.0, -1.0, 5.0, 11.0]]);
    let roadmap = VoronoiRoadmap::new(&split, 0.1).unwrap();
    let plan = roadmap.plan(&pt(1.0, 1.0), &pt(9.0, 8.0), 0.0).unwrap();
    assert!(!plan.plan.solved && plan.plan.path.is_empty() && plan.clearance == 0.0);
    assert_eq!(path_clearance(&split, &[]), 0.0);
    assert_eq!(clearance_at(&split, &pt(4.5, 5.0)), 0.0);
}
