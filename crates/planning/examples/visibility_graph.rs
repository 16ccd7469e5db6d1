//! The visibility graph of lecture 10: three convex obstacles, the graph of their mutually
//! visible corners with the start and the goal, its tangent subgraph, and the shortest path by
//! A* — the exact optimum among polygons.
//!
//! Checks: the tangent graph is a subgraph with the same optimum; the path's every segment is
//! free; it is no shorter than the (blocked) straight line and within 1.3 × its length.
#![allow(clippy::print_stdout)]

use linkwork_geometry::nalgebra::Point2;
use linkwork_planning::{ConvexPolygon, PolygonWorld};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = |x: f64, y: f64| Point2::new(x, y);
    let world = PolygonWorld::new()
        .with_obstacle(
            "block",
            ConvexPolygon::hull(&[p(2.0, 1.0), p(4.0, 1.0), p(4.0, 6.0), p(2.0, 6.0)])?,
        )?
        .with_obstacle("wedge", ConvexPolygon::hull(&[p(5.0, 3.0), p(8.0, 2.0), p(7.0, 7.0)])?)?
        .with_obstacle(
            "post",
            ConvexPolygon::hull(&[p(5.5, 8.0), p(6.5, 8.0), p(6.5, 9.0), p(5.5, 9.0)])?,
        )?;
    let (start, goal) = (p(0.5, 4.0), p(9.5, 5.0));
    let full = world.visibility_graph(&start, &goal, false);
    let tangent = world.visibility_graph(&start, &goal, true);
    println!(
        "visibility graph: {} nodes, {} edges; tangent graph: {} edges",
        full.len(),
        full.edge_count(),
        tangent.edge_count()
    );
    assert!(tangent.edge_count() < full.edge_count());
    let via_full = full.astar(0, 1, 0.0, true).ok_or("no path on the visibility graph")?;
    let (path, route) = world.shortest_path(&start, &goal)?.ok_or("no path")?;
    let names: Vec<String> = path.iter().map(|q| format!("({:.3}, {:.3})", q.x, q.y)).collect();
    println!("shortest path: {} — length {:.6}", names.join(" → "), route.length);
    println!(
        "A* expanded {} nodes on the tangent graph, {} on the full one",
        route.expanded, via_full.expanded
    );
    assert!((via_full.length - route.length).abs() < 1e-12);
    assert!(path.windows(2).all(|w| world.sees(&w[0], &w[1])));
    let straight = (goal - start).norm();
    assert!(route.length >= straight && route.length < 1.3 * straight);
    println!("straight line {straight:.6} (blocked: {})", !world.sees(&start, &goal));
    Ok(())
}
