//! Cell decompositions of lectures 10 and 11 on a room with a wall and a 0.05-wide gap: a
//! uniform grid and a quadtree, their EMPTY / MIXED / FULL cells, and paths through the EMPTY
//! cells by A* on the connectivity graph (with the notes' smoothness weight).
//!
//! Checks: the coarse grid cannot pass the gap (not solved, no path); the quadtree, refined only
//! along the walls, passes it with far fewer cells than a grid as fine; every path is valid.
#![allow(clippy::print_stdout)]

use linkwork_planning::{AxisBox, BoxWorld, DEFAULT_RESOLUTION, Decomposition, Problem};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let b = |lo: [f64; 2], hi: [f64; 2]| AxisBox::new("box", lo.to_vec(), hi.to_vec());
    let world = BoxWorld::new(2)
        .with_obstacle("lower wall", b([4.9, 0.0], [5.1, 5.0])?)?
        .with_obstacle("upper wall", b([4.9, 5.05], [5.1, 10.0])?)?
        .with_obstacle("crate", b([2.0, 6.0], [3.5, 8.5])?)?;
    let bounds = b([0.0, 0.0], [10.0, 10.0])?;
    let problem = Problem::new(
        bounds.clone(),
        world.clone(),
        vec![1.0, 9.0],
        vec![9.0, 1.0],
        DEFAULT_RESOLUTION,
    )?;
    for (name, d) in [
        ("grid 20 × 20", Decomposition::grid(&bounds, &world, 20)?),
        ("quadtree, depth 10", Decomposition::tree(&bounds, &world, 10)?),
    ] {
        let [empty, mixed, full] = d.counts();
        println!(
            "{name}: {} cells — {empty} EMPTY, {mixed} MIXED, {full} FULL; graph {} edges",
            d.cells().len(),
            d.graph().edge_count()
        );
        for smoothness in [0.0, 1.0] {
            let plan = d.plan(&problem, smoothness);
            if plan.solved {
                assert!(problem.path_valid(&plan.path));
                println!(
                    "  w_f = {smoothness}: path of {} states, length {:.4}",
                    plan.path.len(),
                    plan.length
                );
            } else {
                assert!(plan.path.is_empty());
                println!("  w_f = {smoothness}: not solved ({})", plan.reason);
            }
        }
    }
    let coarse = Decomposition::grid(&bounds, &world, 20)?.plan(&problem, 0.0);
    assert!(!coarse.solved, "a 0.5 grid cannot fit a 0.05 gap");
    let tree = Decomposition::tree(&bounds, &world, 10)?;
    let plan = tree.plan(&problem, 0.0);
    assert!(plan.solved && plan.length > (8.0f64 * 8.0 * 2.0).sqrt());
    assert!(
        tree.cells().len() < 1024 * 1024 / 50,
        "the quadtree is not sparse: {}",
        tree.cells().len()
    );
    Ok(())
}
