//! Section 15 of the demo: path planning (lectures 10–12) — the C-space of a 2-DoF arm with
//! its picture, the visibility graph's exact optimum, and RRT-Connect for the PUMA 560 around
//! an obstacle, timed to a motion.

use std::io::Write;
use std::time::Instant;

use anyhow::{Result, ensure};
use linkwork::description::{RootJoint, robots, urdf::UrdfOptions};
use linkwork::geometry::Pose;
use linkwork::geometry::nalgebra::Point2;
use linkwork::planning::cspace::svg::{map_svg, workspace_svg};
use linkwork::planning::cspace::{
    CellTest, ChainWorld, JointAxis, JointGrid, MapPlanOptions, PlanarChain,
};
use linkwork::planning::robot::{RobotOptions, RobotWorld, Scene, Solid};
use linkwork::planning::{
    AxisBox, BoxWorld, ConvexPolygon, DEFAULT_RESOLUTION, PlanOptions, PlannerKind,
    PlannerSettings, PolygonWorld, Problem, TimingOptions, plan_box_world, planner_structure,
    rrt_connect, time_parameterize,
};
use linkwork::trajectory::Trajectory;

use super::report::{Pictures, section};

fn polygon(xy: &[(f64, f64)]) -> Result<ConvexPolygon> {
    Ok(ConvexPolygon::hull(&xy.iter().map(|&(x, y)| Point2::new(x, y)).collect::<Vec<_>>())?)
}

pub(super) fn planning(out: &mut dyn Write, pictures: &mut Pictures) -> Result<()> {
    section(out, "15. Path planning (lectures 10–12): C-space, visibility graph, RRT-Connect")?;
    // The C-space of a 2-link arm among three polygons.
    let world = PolygonWorld::new()
        .with_obstacle("table", polygon(&[(0.8, -0.3), (1.6, -0.3), (1.6, 0.1), (0.8, 0.1)])?)?
        .with_obstacle("lamp", polygon(&[(-0.9, 0.7), (-0.5, 0.6), (-0.6, 1.1)])?)?
        .with_obstacle("shelf", polygon(&[(0.1, 1.2), (1.2, 1.2), (1.2, 1.35), (0.1, 1.35)])?)?;
    let arm = ChainWorld::new(PlanarChain::new(Point2::origin(), vec![1.0, 0.7], 0.06)?, world);
    let grid = JointGrid::new(vec![JointAxis::revolute(360), JointAxis::revolute(360)])?;
    let t = Instant::now();
    let map = arm.map(&grid, CellTest::Conservative)?;
    let map_ms = 1e3 * t.elapsed().as_secs_f64();
    let (start, goal) = (vec![-0.6, 0.4], vec![2.9, -0.6]);
    let plan = arm.plan_on_map(&map, &start, &goal, &MapPlanOptions::default())?;
    writeln!(
        out,
        "2-link arm (1.0 m and 0.7 m) among 3 polygons: its 360 × 360 C-space map in {map_ms:.0} ms, {:.1} % free; A* from {start:?} to {goal:?} rad through {} free cells, {:.3} rad long, certified {}",
        100.0 * map.free_fraction(),
        plan.cells.len(),
        plan.length,
        plan.certified
    )?;
    ensure!(plan.solved && plan.certified, "the C-space plan failed: {}", plan.reason);
    ensure!(map.free_fraction() > 0.2 && map.free_fraction() < 0.95, "implausible C-space");
    pictures.add(
        "cspace_map.svg",
        "The C-space of the 2-link arm: occupied cells dark, the A* path (section 15)",
        || Ok(map_svg(&map, &plan.path)?),
    )?;
    let step = (plan.path.len() / 6).max(1);
    let mut poses: Vec<Vec<f64>> = plan.path.iter().step_by(step).cloned().collect();
    poses.extend(plan.path.last().cloned());
    pictures.add(
        "cspace_workspace.svg",
        "The arm along the path in its workspace (section 15)",
        || Ok(workspace_svg(&arm, &poses)?),
    )?;

    // A room with a wall and a crate: RRT-Connect's two trees, and the quadtree's cells.
    let room = |lo: [f64; 2], hi: [f64; 2]| AxisBox::new("box", lo.to_vec(), hi.to_vec());
    let walls = BoxWorld::new(2)
        .with_obstacle("lower wall", room([4.9, 0.0], [5.1, 5.0])?)?
        .with_obstacle("upper wall", room([4.9, 5.5], [5.1, 10.0])?)?
        .with_obstacle("crate", room([2.0, 6.0], [3.5, 8.5])?)?;
    let problem2 = Problem::new(
        room([0.0, 0.0], [10.0, 10.0])?,
        walls,
        vec![1.0, 9.0],
        vec![9.0, 1.0],
        DEFAULT_RESOLUTION,
    )?;
    for (kind, file, caption) in [
        (
            PlannerKind::RrtConnect,
            "room_rrt_connect.svg",
            "RRT-Connect's two trees in a room with a wall and a crate, the shortcut path (section 15)",
        ),
        (
            PlannerKind::Quadtree,
            "room_quadtree.svg",
            "The quadtree decomposition of the room (EMPTY, MIXED, FULL cells) and its A* path (section 15)",
        ),
    ] {
        let settings = PlannerSettings {
            sampling: PlanOptions { seed: 3, record_graph: true, ..PlanOptions::default() },
            // Cells down to 10/128 m: the gap is six of them wide, the picture stays small.
            tree_depth: 7,
            ..PlannerSettings::default()
        };
        let result = plan_box_world(&problem2, kind, &settings)?;
        ensure!(
            result.solved && problem2.path_valid(&result.path),
            "{} failed in the room",
            kind.name()
        );
        let structure = planner_structure(&problem2, kind, &settings, &result)?;
        writeln!(
            out,
            "  in a 10 × 10 room through a 0.5 gap, {}: path length {:.3}, {} {}",
            kind.name(),
            result.length,
            if structure.cells.is_empty() { structure.edges.len() } else { structure.cells.len() },
            if structure.cells.is_empty() { "tree edges" } else { "cells" }
        )?;
        pictures.add(file, caption, || crate::plan_cmd::svg(&problem2, &result, &structure))?;
    }

    // The visibility graph: the exact shortest path among polygons.
    let p = Point2::new;
    let polygons = PolygonWorld::new()
        .with_obstacle("block", polygon(&[(2.0, 1.0), (4.0, 1.0), (4.0, 6.0), (2.0, 6.0)])?)?
        .with_obstacle("wedge", polygon(&[(5.0, 3.0), (8.0, 2.0), (7.0, 7.0)])?)?;
    let (a, b) = (p(0.5, 4.0), p(9.5, 5.0));
    let full = polygons.visibility_graph(&a, &b, false);
    let tangent = polygons.visibility_graph(&a, &b, true);
    let optimum = full.astar(0, 1, 0.0, true).ok_or_else(|| anyhow::anyhow!("no path"))?;
    let (path, route) =
        polygons.shortest_path(&a, &b)?.ok_or_else(|| anyhow::anyhow!("no shortest path"))?;
    writeln!(
        out,
        "Visibility graph of 2 polygons: {} nodes, {} edges ({} tangent); the shortest path from (0.5, 4) to (9.5, 5) has {} corners and length {:.6} — A* on the full graph finds the same {:.6}",
        full.len(),
        full.edge_count(),
        tangent.edge_count(),
        path.len().saturating_sub(2),
        route.length,
        optimum.length
    )?;
    ensure!((optimum.length - route.length).abs() < 1e-12, "the tangent graph missed the optimum");
    ensure!(path.windows(2).all(|w| polygons.sees(&w[0], &w[1])), "a segment crosses an obstacle");
    ensure!(!polygons.sees(&a, &b), "the straight line should be blocked");

    // RRT-Connect for the PUMA 560 around a box, then a time-optimal motion along the path.
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let _ = RootJoint::Fixed;
    let scene = Scene::new().with_obstacle(
        "box",
        Solid::Box { size: [0.3, 0.3, 1.2] },
        Pose::translation_xyz(0.6, 0.0, 0.6),
    )?;
    let robot = RobotWorld::new(model, scene, RobotOptions::default())?;
    let (q0, q1) = (vec![0.9, 0.6, -2.2, 0.0, 0.0, 0.0], vec![-0.9, 0.6, -2.2, 0.0, 0.0, 0.0]);
    let problem = Problem::new(robot.bounds()?, robot, q0.clone(), q1.clone(), DEFAULT_RESOLUTION)?;
    let mut scratch = vec![0.0; 6];
    let mut checks = 0;
    let direct = problem.motion_valid(&q0, &q1, &mut scratch, &mut checks);
    let t = Instant::now();
    let plan = rrt_connect(&problem, &PlanOptions { seed: 1, ..PlanOptions::default() });
    let plan_ms = 1e3 * t.elapsed().as_secs_f64();
    ensure!(plan.solved && problem.path_valid(&plan.path), "RRT-Connect failed: {}", plan.reason);
    let timed =
        time_parameterize(&problem, &plan.path, &TimingOptions::new(vec![1.0; 6], vec![2.0; 6]))?;
    writeln!(
        out,
        "RRT-Connect moves the PUMA 560 from one side of a 0.3 × 0.3 × 1.2 m pillar to the other (the straight joint motion {}): {} samples, {} checks, {:.1} ms; the shortcut path has {} states and length {:.3} rad, time-optimal at 1 rad/s and 2 rad/s² in {:.2} s ({} blends)",
        if direct { "is free" } else { "collides" },
        plan.samples,
        plan.checks,
        plan_ms,
        plan.path.len(),
        plan.length,
        timed.trajectory.duration(),
        timed.blends
    )?;
    ensure!(!direct, "the box should block the straight motion");
    writeln!(
        out,
        "  (`linkwork plan examples/inputs/plan_ur5.json` plans a UR5 among a pillar and a table)"
    )?;
    writeln!(out)?;
    Ok(())
}
