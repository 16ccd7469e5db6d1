use super::*;
use crate::polygon::ConvexPolygon;
use linkwork_geometry::random::Rng;

fn pt(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

fn poly(xy: &[(f64, f64)]) -> ConvexPolygon {
    ConvexPolygon::hull(&xy.iter().map(|&(x, y)| pt(x, y)).collect::<Vec<_>>()).unwrap()
}

fn world_of(lo: (f64, f64), hi: (f64, f64), obstacles: &[ConvexPolygon]) -> PolygonWorld {
    let mut w = PolygonWorld::new().within(pt(lo.0, lo.1), pt(hi.0, hi.1));
    for (k, o) in obstacles.iter().enumerate() {
        w = w.with_obstacle(format!("o{k}"), o.clone()).unwrap();
    }
    w
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> ConvexPolygon {
    ConvexPolygon::rectangle(pt(x0, y0), pt(x1, y1)).unwrap()
}

/// The part of convex `a` inside convex `b` (Sutherland–Hodgman; both counter-clockwise).
pub(crate) fn clip(a: &[Point2<f64>], b: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut out = a.to_vec();
    for i in 0..b.len() {
        let (p, q) = (b[i], b[(i + 1) % b.len()]);
        let side = |x: &Point2<f64>| (q.x - p.x) * (x.y - p.y) - (q.y - p.y) * (x.x - p.x);
        let input = std::mem::take(&mut out);
        for j in 0..input.len() {
            let (c, d) = (input[j], input[(j + 1) % input.len()]);
            let (sc, sd) = (side(&c), side(&d));
            if sc >= 0.0 {
                out.push(c);
            }
            if (sc >= 0.0) != (sd >= 0.0) {
                out.push(c + (d - c) * (sc / (sc - sd)));
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

pub(crate) fn area(v: &[Point2<f64>]) -> f64 {
    (0..v.len())
        .map(|i| {
            let (p, q) = (v[i], v[(i + 1) % v.len()]);
            p.x * q.y - q.x * p.y
        })
        .sum::<f64>()
        / 2.0
}

/// The free area by inclusion–exclusion over the obstacles clipped to the bounds.
fn free_area_reference(lo: (f64, f64), hi: (f64, f64), obstacles: &[ConvexPolygon]) -> f64 {
    let bounds = [pt(lo.0, lo.1), pt(hi.0, lo.1), pt(hi.0, hi.1), pt(lo.0, hi.1)];
    let n = obstacles.len();
    let mut union = 0.0;
    for mask in 1u32..(1 << n) {
        let mut part = bounds.to_vec();
        for (k, o) in obstacles.iter().enumerate() {
            if mask >> k & 1 == 1 {
                part = clip(&part, o.vertices());
            }
        }
        let sign = if mask.count_ones() % 2 == 1 { 1.0 } else { -1.0 };
        union += sign * area(&part);
    }
    (hi.0 - lo.0) * (hi.1 - lo.1) - union
}

/// The free area of boxes by coordinate compression.
fn box_free_area(lo: (f64, f64), hi: (f64, f64), boxes: &[[f64; 4]]) -> f64 {
    let mut xs = vec![lo.0, hi.0];
    let mut ys = vec![lo.1, hi.1];
    for b in boxes {
        xs.extend([b[0].clamp(lo.0, hi.0), b[2].clamp(lo.0, hi.0)]);
        ys.extend([b[1].clamp(lo.1, hi.1), b[3].clamp(lo.1, hi.1)]);
    }
    xs.sort_by(f64::total_cmp);
    ys.sort_by(f64::total_cmp);
    xs.dedup();
    ys.dedup();
    let mut free = 0.0;
    for i in 0..xs.len() - 1 {
        for j in 0..ys.len() - 1 {
            let (cx, cy) = (0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1]));
            if !boxes.iter().any(|b| b[0] < cx && cx < b[2] && b[1] < cy && cy < b[3]) {
                free += (xs[i + 1] - xs[i]) * (ys[j + 1] - ys[j]);
            }
        }
    }
    free
}

/// `n` random boxes with integer corners in [−1, 11]² (so they share abscissae, touch, overlap
/// and stick out of the bounds [0, 10]²); some are pairs of walls across the world leaving a
/// gap of 0 to 2.
fn grid_boxes(rng: &mut Rng, n: usize) -> Vec<[f64; 4]> {
    let int = |rng: &mut Rng, lo: i64, hi: i64| lo + (rng.next_u64() % (hi - lo + 1) as u64) as i64;
    let mut boxes = Vec::new();
    while boxes.len() < n {
        let (x0, y0) = (int(rng, -1, 9), int(rng, -1, 9));
        match rng.next_u64() % 4 {
            0 => {
                // A wall across at x0 with a gap [y0, y0 + g].
                let g = int(rng, 0, 2);
                boxes.push([x0 as f64, -1.0, (x0 + 1) as f64, y0 as f64]);
                boxes.push([x0 as f64, (y0 + g) as f64, (x0 + 1) as f64, 11.0]);
            }
            1 => {
                let g = int(rng, 0, 2);
                boxes.push([-1.0, y0 as f64, x0 as f64, (y0 + 1) as f64]);
                boxes.push([(x0 + g) as f64, y0 as f64, 11.0, (y0 + 1) as f64]);
            }
            _ => {
                let (w, h) = (int(rng, 1, 4), int(rng, 1, 4));
                boxes.push([x0 as f64, y0 as f64, (x0 + w) as f64, (y0 + h) as f64]);
            }
        }
    }
    boxes.retain(|b| b[0] < b[2] && b[1] < b[3]);
    boxes
}

fn box_world(boxes: &[[f64; 4]]) -> PolygonWorld {
    let polys: Vec<ConvexPolygon> = boxes.iter().map(|b| rect(b[0], b[1], b[2], b[3])).collect();
    world_of((0.0, 0.0), (10.0, 10.0), &polys)
}

/// A random free point: on the integer grid or on a half-integer grid line half the time.
fn free_point(rng: &mut Rng, world: &PolygonWorld) -> Point2<f64> {
    loop {
        let mut p = pt(rng.uniform_range(0.0, 10.0), rng.uniform_range(0.0, 10.0));
        match rng.next_u64() % 3 {
            0 => p = pt(p.x.round(), p.y.round()),
            1 => p.x = p.x.round(),
            _ => {}
        }
        if world.is_valid(&[p.x, p.y]) {
            return p;
        }
    }
}

/// Every cell's interior is free and no two cells' interiors overlap (pairwise, when `pairs`).
fn check_cells(d: &ExactDecomposition, rng: &mut Rng, pairs: bool) {
    let world = d.world();
    for (i, c) in d.cells().iter().enumerate() {
        assert!(c.x[0] < c.x[1], "cell {i}: {c:?}");
        for _ in 0..6 {
            let x = c.x[0] + (c.x[1] - c.x[0]) * rng.uniform_range(0.01, 0.99);
            let [lo, hi] = c.span_at(x);
            if hi - lo > 1e-9 {
                let y = lo + (hi - lo) * rng.uniform_range(0.01, 0.99);
                assert!(world.is_valid(&[x, y]), "cell {i} {c:?}: ({x}, {y}) in an obstacle");
            }
        }
        // The corners are inside the bounds and the cell is convex (counter-clockwise).
        let v = c.polygon();
        assert!(
            v.iter().all(|p| p.x >= 0.0 && p.x <= 10.0 && p.y >= -1e-12 && p.y <= 10.0 + 1e-12)
        );
        assert!(c.area() >= -1e-12, "cell {i}: {c:?}");
    }
    if pairs {
        let cells = d.cells();
        for i in 0..cells.len() {
            for j in i + 1..cells.len() {
                let (a, b) = (cells[i].polygon(), cells[j].polygon());
                if a.len() < 3 || b.len() < 3 {
                    continue;
                }
                let shared = area(&clip(&a, &b));
                assert!(shared < 1e-9, "cells {i} and {j} overlap by {shared}");
            }
        }
    }
}

/// Every graph edge is a free segment inside the bounds.
fn check_graph(d: &ExactDecomposition) {
    let g = d.graph();
    for [a, b] in d.graph_edges() {
        let (p, q) = (g.state(a), g.state(b));
        let (p, q) = (pt(p[0], p[1]), pt(q[0], q[1]));
        assert!(d.world().sees(&p, &q), "edge {a}–{b}: {p} {q}");
        for r in [p, q] {
            assert!(r.x >= 0.0 && r.x <= 10.0 && r.y >= -1e-12 && r.y <= 10.0 + 1e-12, "{r}");
        }
    }
}

#[test]
fn counts_for_disjoint_obstacles_in_general_position() {
    let mut rng = Rng::seed_from_u64(17);
    let mut worlds = 0;
    while worlds < 40 {
        let n = 1 + (rng.next_u64() % 6) as usize;
        let mut obstacles: Vec<ConvexPolygon> = Vec::new();
        while obstacles.len() < n {
            let (cx, cy) = (rng.uniform_range(1.5, 8.5), rng.uniform_range(1.5, 8.5));
            let m = 3 + (rng.next_u64() % 5) as usize;
            let pts: Vec<(f64, f64)> = (0..m)
                .map(|_| (cx + rng.uniform_range(-1.2, 1.2), cy + rng.uniform_range(-1.2, 1.2)))
                .collect();
            let p = poly(&pts);
            if p.vertices().len() >= 3 && obstacles.iter().all(|o| !o.collides(&p)) {
                obstacles.push(p);
            }
        }
        worlds += 1;
        let world = world_of((0.0, 0.0), (10.0, 10.0), &obstacles);
        let corners: usize = obstacles.iter().map(|o| o.vertices().len()).sum();
        let trap = ExactDecomposition::trapezoidal(&world).unwrap();
        assert_eq!(trap.cells().len(), corners + n + 1, "world {worlds}");
        // Cylindrical: each slab between consecutive corner abscissae has one cell more than
        // the obstacles over it.
        let mut xs: Vec<f64> =
            obstacles.iter().flat_map(|o| o.vertices().iter().map(|p| p.x)).collect();
        xs.extend([0.0, 10.0]);
        xs.sort_by(f64::total_cmp);
        let expected: usize = xs
            .windows(2)
            .map(|w| {
                let xm = 0.5 * (w[0] + w[1]);
                1 + obstacles
                    .iter()
                    .filter(|o| {
                        let v = o.vertices();
                        v.iter().any(|p| p.x < xm) && v.iter().any(|p| p.x > xm)
                    })
                    .count()
            })
            .sum();
        let cyl = ExactDecomposition::cylindrical(&world).unwrap();
        assert_eq!(cyl.cells().len(), expected, "world {worlds}");
        assert_eq!(cyl.critical_abscissae().len(), corners + 2);
        // Free area: the bounds less the obstacles, to 1e-9 relative.
        let free = 100.0 - obstacles.iter().map(ConvexPolygon::area).sum::<f64>();
        for d in [&trap, &cyl] {
            assert!((d.free_area() - free).abs() <= 1e-9 * free, "{} vs {free}", d.free_area());
            check_cells(d, &mut rng, true);
            check_graph(d);
        }
        // Every trapezoid's walls touch a corner (or the bounds): the trapezoidal cells are
        // unions of cylindrical ones, never fewer than them.
        assert!(trap.cells().len() <= cyl.cells().len());
    }
    // Boxes with distinct abscissae across boxes: 3 cells each, plus one (3n + 1).
    let boxes = [rect(1.0, 1.0, 2.0, 3.0), rect(2.5, 5.0, 4.0, 9.0), rect(5.0, 0.5, 7.5, 4.0)];
    let world = world_of((0.0, 0.0), (10.0, 10.0), &boxes);
    let trap = ExactDecomposition::trapezoidal(&world).unwrap();
    assert_eq!(trap.cells().len(), 3 * 3 + 1);
    // Cylindrical: 7 slabs; the obstacles over them 0, 1, 0, 1, 0, 1, 0.
    assert_eq!(ExactDecomposition::cylindrical(&world).unwrap().cells().len(), 7 + 3);
}

#[test]
fn areas_are_exact_for_overlapping_and_protruding_obstacles() {
    let mut rng = Rng::seed_from_u64(5);
    for case in 0..60 {
        let n = 1 + (rng.next_u64() % 5) as usize;
        let obstacles: Vec<ConvexPolygon> = (0..n)
            .filter_map(|_| {
                let (cx, cy) = (rng.uniform_range(-1.0, 11.0), rng.uniform_range(-1.0, 11.0));
                let pts: Vec<(f64, f64)> = (0..4)
                    .map(|_| (cx + rng.uniform_range(-3.0, 3.0), cy + rng.uniform_range(-3.0, 3.0)))
                    .collect();
                let p = poly(&pts);
                (p.vertices().len() >= 3).then_some(p)
            })
            .collect();
        let world = world_of((0.0, 0.0), (10.0, 10.0), &obstacles);
        let reference = free_area_reference((0.0, 0.0), (10.0, 10.0), &obstacles);
        for d in [
            ExactDecomposition::trapezoidal(&world).unwrap(),
            ExactDecomposition::cylindrical(&world).unwrap(),
        ] {
            let got = d.free_area();
            assert!((got - reference).abs() <= 1e-9 * 100.0, "case {case}: {got} vs {reference}");
            check_cells(&d, &mut rng, case < 20);
            check_graph(&d);
        }
    }
}

#[test]
fn box_worlds_with_ties_have_exact_areas_and_free_disjoint_cells() {
    let mut rng = Rng::seed_from_u64(9);
    for case in 0..80 {
        let n = 1 + (rng.next_u64() % 9) as usize;
        let boxes = grid_boxes(&mut rng, n);
        let world = box_world(&boxes);
        let reference = box_free_area((0.0, 0.0), (10.0, 10.0), &boxes);
        for d in [
            ExactDecomposition::trapezoidal(&world).unwrap(),
            ExactDecomposition::cylindrical(&world).unwrap(),
        ] {
            let got = d.free_area();
            assert!((got - reference).abs() <= 1e-12 * 100.0, "case {case}: {got} vs {reference}");
            check_cells(&d, &mut rng, case < 30);
            check_graph(&d);
        }
    }
}

#[test]
fn connectivity_agrees_with_the_visibility_graph_on_box_worlds() {
    let mut rng = Rng::seed_from_u64(31);
    let (mut solved, mut unsolved) = (0, 0);
    for case in 0..200 {
        let n = 2 + (rng.next_u64() % 8) as usize;
        let boxes = grid_boxes(&mut rng, n);
        let world = box_world(&boxes);
        let trap = ExactDecomposition::trapezoidal(&world).unwrap();
        let cyl = ExactDecomposition::cylindrical(&world).unwrap();
        for _ in 0..3 {
            let (s, g) = (free_point(&mut rng, &world), free_point(&mut rng, &world));
            if s == g {
                // (The visibility graph leaves out the edge between equal points.)
                continue;
            }
            let optimum = world.shortest_path(&s, &g).unwrap();
            for d in [&trap, &cyl] {
                let plan = d.plan(&s, &g, 0.0).unwrap();
                assert_eq!(
                    plan.solved,
                    optimum.is_some(),
                    "case {case} {:?}: {s} → {g}, {boxes:?}: {}",
                    d.partition(),
                    plan.reason
                );
                if let Some((_, route)) = &optimum {
                    assert!(
                        plan.path
                            .windows(2)
                            .all(|w| { world.sees(&pt(w[0][0], w[0][1]), &pt(w[1][0], w[1][1])) })
                    );
                    assert!(
                        plan.length >= route.length - 1e-9,
                        "{} < {}",
                        plan.length,
                        route.length
                    );
                } else {
                    assert!(plan.path.is_empty() && !plan.reason.is_empty());
                }
            }
            if optimum.is_some() { solved += 1 } else { unsolved += 1 }
        }
    }
    // Both outcomes occur often (the agreement is not vacuous).
    assert!(solved >= 100 && unsolved >= 50, "{solved} solved, {unsolved} unsolved");
}

#[test]
fn pinches_shared_edges_and_walls_along_the_bounds_are_passable() {
    // Two boxes touching at the corner (5, 5): the two halves meet only there.
    let world = box_world(&[[4.0, -1.0, 5.0, 5.0], [5.0, 5.0, 6.0, 11.0]]);
    let (s, g) = (pt(1.0, 8.0), pt(9.0, 1.0));
    assert!(world.shortest_path(&s, &g).unwrap().is_some() && !world.sees(&s, &g));
    for p in [Partition::Trapezoidal, Partition::Cylindrical] {
        let d = ExactDecomposition::new(&world, p).unwrap();
        let plan = d.plan(&s, &g, 0.0).unwrap();
        assert!(plan.solved, "{p:?}");
        // Through the line x = 5, free from top to bottom (both boxes' boundary).
        assert!(plan.path.iter().any(|q| q[0] == 5.0), "{p:?}: {:?}", plan.path);
    }
    // Overlapping by a sliver instead: sealed.
    let sealed = box_world(&[[4.0, -1.0, 5.0, 5.0], [4.9, 4.9, 6.0, 11.0]]);
    for p in [Partition::Trapezoidal, Partition::Cylindrical] {
        let plan = ExactDecomposition::new(&sealed, p).unwrap().plan(&s, &g, 0.0).unwrap();
        assert!(!plan.solved && plan.path.is_empty(), "{p:?}");
    }
    // A box on the left wall from y = 2 to 8 and one from x = 0 to 10 at y ∈ [8, 9]: the
    // free edge x = 0, y ∈ [2, 8] (the box's boundary) is the only way from (1, 1) up
    // to … nowhere: above the second box the world is closed; but a start on the wall itself
    // at (0, 5) reaches (1, 1) along it.
    let world = box_world(&[[0.0, 2.0, 4.0, 8.0], [-1.0, 8.0, 11.0, 9.0]]);
    for p in [Partition::Trapezoidal, Partition::Cylindrical] {
        let d = ExactDecomposition::new(&world, p).unwrap();
        assert!(d.cells_at(&pt(0.0, 5.0)).is_empty());
        let plan = d.plan(&pt(0.0, 5.0), &pt(1.0, 1.0), 0.0).unwrap();
        assert!(plan.solved, "{p:?}");
        let up = d.plan(&pt(0.0, 5.0), &pt(1.0, 9.5), 0.0).unwrap();
        assert!(!up.solved, "{p:?}");
    }
    // Two boxes sharing an edge y = 5 over x ∈ [3, 6] and sealing the world but for it: the
    // shared edge is a zero-area cell that joins (3, 5) and (6, 5).
    let world = box_world(&[[-1.0, 0.0, 6.0, 5.0], [3.0, 5.0, 11.0, 10.0]]);
    let (s, g) = (pt(1.0, 7.0), pt(8.0, 3.0));
    assert!(world.shortest_path(&s, &g).unwrap().is_some());
    for p in [Partition::Trapezoidal, Partition::Cylindrical] {
        let d = ExactDecomposition::new(&world, p).unwrap();
        assert!(d.cells().iter().any(|c| c.area() == 0.0), "{p:?}");
        let plan = d.plan(&s, &g, 0.0).unwrap();
        assert!(plan.solved, "{p:?}");
    }
}

#[test]
fn the_smoothness_term_turns_less_and_paths_respect_the_optimum() {
    let world = box_world(&[[2.0, 0.0, 3.0, 6.0], [5.0, 4.0, 6.0, 10.0], [7.0, 1.0, 9.0, 3.0]]);
    let (s, g) = (pt(0.5, 0.5), pt(9.5, 9.5));
    let (_, optimum) = world.shortest_path(&s, &g).unwrap().unwrap();
    let turning = |path: &[Vec<f64>]| -> f64 {
        path.windows(3)
            .map(|w| {
                let (u, v) = (
                    (w[1][0] - w[0][0], w[1][1] - w[0][1]),
                    (w[2][0] - w[1][0], w[2][1] - w[1][1]),
                );
                let c = (u.0 * v.0 + u.1 * v.1) / ((u.0.hypot(u.1)) * (v.0.hypot(v.1)));
                c.clamp(-1.0, 1.0).acos()
            })
            .sum()
    };
    for p in [Partition::Trapezoidal, Partition::Cylindrical] {
        let d = ExactDecomposition::new(&world, p).unwrap();
        let plain = d.plan(&s, &g, 0.0).unwrap();
        let smooth = d.plan(&s, &g, 3.0).unwrap();
        assert!(plain.solved && smooth.solved);
        assert!(plain.length >= optimum.length - 1e-9);
        assert!(smooth.length >= plain.length - 1e-9);
        assert!(turning(&smooth.path) <= turning(&plain.path) + 1e-9, "{p:?}");
        // A smoothness weight trades: the smooth path's cost is no more than the plain one's.
        let cost = |plan: &Plan| plan.length + 3.0 * turning(&plan.path);
        assert!(cost(&smooth) <= cost(&plain) + 1e-9);
        // Same input, same result, bitwise.
        assert_eq!(d.plan(&s, &g, 3.0).unwrap(), smooth);
    }
}

#[test]
fn hostile_inputs_are_typed_errors() {
    let boxed = world_of((0.0, 0.0), (10.0, 10.0), &[rect(4.0, 4.0, 6.0, 6.0)]);
    let unbounded = PolygonWorld::new().with_obstacle("o", rect(4.0, 4.0, 6.0, 6.0)).unwrap();
    assert!(matches!(ExactDecomposition::trapezoidal(&unbounded), Err(Error::Invalid { .. })));
    let nan = PolygonWorld::new().within(pt(f64::NAN, 0.0), pt(1.0, 1.0));
    assert!(matches!(
        ExactDecomposition::cylindrical(&nan),
        Err(Error::NotFinite { ref what, .. }) if what == "bounds.lo[0]"
    ));
    let flat = PolygonWorld::new().within(pt(0.0, 0.0), pt(1.0, 0.0));
    assert!(matches!(ExactDecomposition::trapezoidal(&flat), Err(Error::Invalid { .. })));
    // A degenerate box (no interior) is refused by the world itself.
    let segment = ConvexPolygon::hull(&[pt(1.0, 1.0), pt(1.0, 3.0)]).unwrap();
    assert!(PolygonWorld::new().with_obstacle("flat", segment).is_err());
    let d = ExactDecomposition::trapezoidal(&boxed).unwrap();
    assert!(matches!(
        d.plan(&pt(5.0, 5.0), &pt(1.0, 1.0), 0.0),
        Err(Error::InvalidEndpoint { which: "start", .. })
    ));
    assert!(matches!(
        d.plan(&pt(1.0, 1.0), &pt(11.0, 1.0), 0.0),
        Err(Error::InvalidEndpoint { which: "goal", .. })
    ));
    assert!(matches!(d.plan(&pt(f64::NAN, 1.0), &pt(1.0, 1.0), 0.0), Err(Error::NotFinite { .. })));
    assert!(matches!(d.plan(&pt(1.0, 1.0), &pt(2.0, 1.0), f64::NAN), Err(Error::NotFinite { .. })));
    assert!(matches!(d.plan(&pt(1.0, 1.0), &pt(2.0, 1.0), -1.0), Err(Error::Invalid { .. })));
    assert!(d.cells_at(&pt(f64::NAN, 1.0)).is_empty() && d.cells_at(&pt(5.0, 5.0)).is_empty());
    // An empty world: one cell, the bounds; the straight path.
    let empty = world_of((0.0, 0.0), (10.0, 10.0), &[]);
    for p in [Partition::Trapezoidal, Partition::Cylindrical] {
        let d = ExactDecomposition::new(&empty, p).unwrap();
        assert_eq!(d.cells().len(), 1);
        assert_eq!(d.free_area(), 100.0);
        let plan = d.plan(&pt(1.0, 1.0), &pt(9.0, 9.0), 0.0).unwrap();
        assert!(plan.solved && plan.path.len() == 2);
    }
    // A world filled by one obstacle: no cells, every endpoint invalid.
    let full = world_of((0.0, 0.0), (10.0, 10.0), &[rect(-1.0, -1.0, 11.0, 11.0)]);
    let d = ExactDecomposition::cylindrical(&full).unwrap();
    assert!(d.cells().is_empty() && d.free_area() == 0.0 && d.graph().is_empty());
    assert!(d.plan(&pt(1.0, 1.0), &pt(2.0, 2.0), 0.0).is_err());
    // Slivers and huge coordinates: no panic. A sliver thinner than the world's tolerance is
    // crossed (its segment test lets the straight line through), one thicker blocks.
    for (width, blocks) in [(1e-12, false), (1e-6, true)] {
        let sliver = world_of((0.0, 0.0), (10.0, 10.0), &[rect(5.0, -1.0, 5.0 + width, 11.0)]);
        let d = ExactDecomposition::trapezoidal(&sliver).unwrap();
        assert_eq!(d.plan(&pt(1.0, 1.0), &pt(9.0, 1.0), 0.0).unwrap().solved, !blocks);
        assert_eq!(sliver.shortest_path(&pt(1.0, 1.0), &pt(9.0, 1.0)).unwrap().is_some(), !blocks);
    }
    let huge = world_of((-1e300, -1e300), (1e300, 1e300), &[rect(-1e299, -1e299, 1e299, 1e299)]);
    if let Ok(d) = ExactDecomposition::trapezoidal(&huge) {
        let _ = d.plan(&pt(-9e299, 0.0), &pt(9e299, 0.0), 0.0);
    }
    // A problem in 3-D is refused.
    let cube = AxisBox::new("b", vec![0.0; 3], vec![1.0; 3]).unwrap();
    let p3 = Problem::new(cube, crate::BoxWorld::new(3), vec![0.1; 3], vec![0.9; 3], 0.01).unwrap();
    let d = ExactDecomposition::trapezoidal(&boxed).unwrap();
    assert!(matches!(d.plan_problem(&p3, 0.0), Err(Error::Invalid { .. })));
}
