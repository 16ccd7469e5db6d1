//! The exact combinatorial planners of lectures 10–11 on a world of three convex obstacles:
//! the trapezoidal and the cylindrical decomposition with their connectivity graphs, and the
//! Voronoi retraction, next to the visibility graph's exact optimum.
//!
//! Checks: the decompositions' cell areas add up to the free area (the bounds less the
//! obstacles); the trapezoidal one has `V + n + 1` cells (`V` corners of `n` obstacles in
//! general position); every path is valid and no shorter than the optimum; the Voronoi path
//! keeps more clearance than the optimum (which touches corners); the smoothness term turns
//! less.
#![allow(clippy::print_stdout)]

use linkwork_geometry::nalgebra::Point2;
use linkwork_planning::trapezoid::{ExactDecomposition, Partition};
use linkwork_planning::voronoi::{VoronoiRoadmap, path_clearance};
use linkwork_planning::{ConvexPolygon, PolygonWorld};

fn turning(path: &[Vec<f64>]) -> f64 {
    path.windows(3)
        .map(|w| {
            let (u, v) =
                ([w[1][0] - w[0][0], w[1][1] - w[0][1]], [w[2][0] - w[1][0], w[2][1] - w[1][1]]);
            let c = (u[0] * v[0] + u[1] * v[1]) / (u[0].hypot(u[1]) * v[0].hypot(v[1]));
            c.clamp(-1.0, 1.0).acos()
        })
        .sum()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = |x: f64, y: f64| Point2::new(x, y);
    let obstacles = [
        ("block", ConvexPolygon::hull(&[p(2.0, 1.0), p(4.0, 1.2), p(4.1, 6.0), p(1.9, 6.1)])?),
        ("wedge", ConvexPolygon::hull(&[p(5.0, 3.0), p(8.0, 2.0), p(7.0, 7.0)])?),
        ("post", ConvexPolygon::hull(&[p(5.5, 8.0), p(6.5, 8.1), p(6.6, 9.0), p(5.4, 9.2)])?),
    ];
    let mut world = PolygonWorld::new().within(p(0.0, 0.0), p(10.0, 10.0));
    for (name, o) in &obstacles {
        world = world.with_obstacle(*name, o.clone())?;
    }
    let (start, goal) = (p(0.5, 4.0), p(9.5, 5.0));
    let (optimal_path, optimum) = world.shortest_path(&start, &goal)?.ok_or("no path")?;
    let optimal_clearance = path_clearance(&world, &optimal_path);
    println!(
        "visibility graph: optimum {:.6} m through {} corners, clearance {optimal_clearance:.3} m",
        optimum.length,
        optimal_path.len() - 2
    );
    let free = 100.0 - obstacles.iter().map(|(_, o)| o.area()).sum::<f64>();
    let corners: usize = obstacles.iter().map(|(_, o)| o.vertices().len()).sum();
    for partition in [Partition::Trapezoidal, Partition::Cylindrical] {
        let d = ExactDecomposition::new(&world, partition)?;
        let plan = d.plan(&start, &goal, 0.0)?;
        let smooth = d.plan(&start, &goal, 2.0)?;
        println!(
            "{partition:?}: {} cells (free area {:.9} of {free:.9} m²), graph {} nodes / {} edges; \
             path {:.6} m ({:.3} rad of turning), with w_f = 2: {:.6} m ({:.3} rad)",
            d.cells().len(),
            d.free_area(),
            d.graph().len(),
            d.graph().edge_count(),
            plan.length,
            turning(&plan.path),
            smooth.length,
            turning(&smooth.path)
        );
        assert!((d.free_area() - free).abs() <= 1e-9 * free);
        if partition == Partition::Trapezoidal {
            assert_eq!(d.cells().len(), corners + obstacles.len() + 1);
        }
        assert!(plan.solved && smooth.solved);
        assert!(plan.length >= optimum.length - 1e-9);
        assert!(turning(&smooth.path) <= turning(&plan.path) + 1e-9);
        for w in plan.path.windows(2) {
            assert!(world.sees(&p(w[0][0], w[0][1]), &p(w[1][0], w[1][1])));
        }
    }
    let spacing = 0.05;
    let roadmap = VoronoiRoadmap::new(&world, spacing)?;
    let voronoi = roadmap.plan(&start, &goal, 0.0)?;
    println!(
        "Voronoi (spacing {spacing} m): {} samples, roadmap {} nodes / {} edges; path {:.6} m, \
         clearance {:.3} m ({:.3} m on the diagram)",
        roadmap.sample_count(),
        roadmap.graph().len(),
        roadmap.graph().edge_count(),
        voronoi.plan.length,
        voronoi.clearance,
        voronoi.roadmap_clearance
    );
    assert!(voronoi.plan.solved && voronoi.plan.length >= optimum.length - 1e-9);
    assert!(voronoi.clearance >= optimal_clearance && voronoi.clearance > 0.1);
    Ok(())
}
