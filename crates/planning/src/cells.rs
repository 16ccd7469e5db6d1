//! Cell decompositions of the configuration space (lectures 10 and 11): a uniform grid and a
//! hierarchical 2ᵈ-tree (the quadtree in the plane, the octree in space) whose cells are
//! EMPTY, MIXED or FULL, and their connectivity graphs. The union of the EMPTY cells is part of
//! the free space, so a path through them — cell centre, the middle of the shared face, next
//! centre — is free by construction; the start and the goal join it by checked motions.

use std::collections::{HashMap, VecDeque};

use crate::error::{Error, Result};
use crate::graph::Graph;
use crate::polygon::ConvexPolygon;
use crate::rrt::Plan;
use crate::space::{AxisBox, BoxWorld, Problem, StateValidity, distance};
use crate::visibility::PolygonWorld;

/// How a cell meets the obstacles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Occupancy {
    /// It meets no obstacle: every state in it is free.
    Empty,
    /// It meets an obstacle but is not inside one.
    Mixed,
    /// It lies inside an obstacle.
    Full,
}

/// A world that can tell how an axis-aligned cell meets its obstacles. `Mixed` is always a
/// safe answer when unsure; `Empty` must be exact (the planners rely on it).
pub trait Classify {
    /// The occupancy of the closed cell `[lo, hi]`.
    fn classify(&self, lo: &[f64], hi: &[f64]) -> Occupancy;
}

impl Classify for BoxWorld {
    fn classify(&self, lo: &[f64], hi: &[f64]) -> Occupancy {
        let mut meets = false;
        for (_, o) in self.obstacles() {
            let overlap = (0..lo.len()).all(|i| lo[i] <= o.hi()[i] && o.lo()[i] <= hi[i]);
            if !overlap {
                continue;
            }
            if (0..lo.len()).all(|i| o.lo()[i] <= lo[i] && hi[i] <= o.hi()[i]) {
                return Occupancy::Full;
            }
            meets = true;
        }
        if meets { Occupancy::Mixed } else { Occupancy::Empty }
    }
}

impl Classify for PolygonWorld {
    /// Obstacle interiors are forbidden: a cell that only touches a polygon's boundary is
    /// EMPTY.
    fn classify(&self, lo: &[f64], hi: &[f64]) -> Occupancy {
        use linkwork_geometry::nalgebra::Point2;
        if lo.len() != 2 {
            return Occupancy::Mixed;
        }
        let Ok(cell) =
            ConvexPolygon::rectangle(Point2::new(lo[0], lo[1]), Point2::new(hi[0], hi[1]))
        else {
            return Occupancy::Mixed;
        };
        let mut meets = false;
        for (_, o) in self.obstacles() {
            // Overlapping interiors: the cell's interior and the polygon's share a point exactly
            // when some separating axis fails — the Minkowski difference holds the origin inside.
            if !interiors_overlap(&cell, o) {
                continue;
            }
            if cell.vertices().iter().all(|v| o.contains(v)) {
                return Occupancy::Full;
            }
            meets = true;
        }
        if meets { Occupancy::Mixed } else { Occupancy::Empty }
    }
}

/// Whether two convex polygons' interiors overlap: no edge normal of either separates them,
/// touching allowed.
fn interiors_overlap(a: &ConvexPolygon, b: &ConvexPolygon) -> bool {
    for poly in [a, b] {
        let v = poly.vertices();
        for i in 0..v.len() {
            let e = v[(i + 1) % v.len()] - v[i];
            let n = [e.y, -e.x];
            let span = |p: &ConvexPolygon| {
                p.vertices()
                    .iter()
                    .map(|q| q.x * n[0] + q.y * n[1])
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x), h.max(x)))
            };
            let ((a0, a1), (b0, b1)) = (span(a), span(b));
            let tol = 1e-12 * (a1 - a0).abs().max((b1 - b0).abs()).max(1.0);
            if a1 <= b0 + tol || b1 <= a0 + tol {
                return false;
            }
        }
    }
    true
}

/// A cell of a decomposition: its box and occupancy.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// The lower corner.
    pub lo: Vec<f64>,
    /// The upper corner.
    pub hi: Vec<f64>,
    /// How it meets the obstacles.
    pub occupancy: Occupancy,
    /// Its depth in the tree (0: the bounds; the grid's cells are all depth 0).
    pub depth: u32,
}

/// The most cells a decomposition may have.
pub const MAX_CELLS: usize = 4_000_000;

/// The cells of a decomposition and the connectivity graph of its EMPTY cells.
#[derive(Debug, Clone)]
pub struct Decomposition {
    cells: Vec<Cell>,
    /// Graph node of each EMPTY cell (`u32::MAX` for others).
    node_of: Vec<u32>,
    /// The connectivity graph: a node per EMPTY cell (its centre) and per shared face middle,
    /// joined centre – face – centre.
    graph: Graph,
    /// The cell of each graph node that is a cell centre.
    cell_of: Vec<u32>,
}

fn centre(c: &Cell) -> Vec<f64> {
    c.lo.iter().zip(&c.hi).map(|(a, b)| 0.5 * (a + b)).collect()
}

impl Decomposition {
    /// A uniform grid of `per_axis` cells along each axis of `bounds`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for 0 cells per axis or more than [`MAX_CELLS`] in all.
    pub fn grid(bounds: &AxisBox, world: &impl Classify, per_axis: usize) -> Result<Self> {
        let d = bounds.dimension();
        let total = (per_axis as f64).powi(d as i32);
        if per_axis == 0 || total > MAX_CELLS as f64 {
            return Err(Error::Invalid {
                what: "grid".into(),
                reason: format!(
                    "{per_axis} cells per axis in {d} dimensions: between 1 and {MAX_CELLS} cells in all"
                ),
            });
        }
        let mut cells = Vec::with_capacity(total as usize);
        let mut index = vec![0usize; d];
        'cells: loop {
            let lo: Vec<f64> = (0..d).map(|i| lerp(bounds, i, index[i], per_axis)).collect();
            let hi: Vec<f64> = (0..d).map(|i| lerp(bounds, i, index[i] + 1, per_axis)).collect();
            let occupancy = world.classify(&lo, &hi);
            cells.push(Cell { lo, hi, occupancy, depth: 0 });
            for k in &mut index {
                *k += 1;
                if *k < per_axis {
                    continue 'cells;
                }
                *k = 0;
            }
            break;
        }
        Ok(Self::connect(cells))
    }

    /// A 2ᵈ-tree over `bounds` (a quadtree in 2-D, an octree in 3-D): MIXED cells split in
    /// halves along every axis, down to `max_depth`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for more than [`MAX_CELLS`] cells, or a dimension above 16.
    pub fn tree(bounds: &AxisBox, world: &impl Classify, max_depth: u32) -> Result<Self> {
        let d = bounds.dimension();
        if d > 16 {
            return Err(Error::Invalid {
                what: "tree".into(),
                reason: format!("a 2^d-tree in {d} dimensions has too many children"),
            });
        }
        let mut leaves = Vec::new();
        let mut queue = VecDeque::new();
        let root = Cell {
            lo: bounds.lo().to_vec(),
            hi: bounds.hi().to_vec(),
            occupancy: world.classify(bounds.lo(), bounds.hi()),
            depth: 0,
        };
        queue.push_back(root);
        while let Some(cell) = queue.pop_front() {
            if cell.occupancy != Occupancy::Mixed || cell.depth >= max_depth {
                leaves.push(cell);
                continue;
            }
            // Checked before the children exist, so a tree that would explode (2ᵈ children per
            // MIXED cell) stops early; in high dimensions the budget is 8 million corner
            // coordinates.
            let budget = MAX_CELLS.min(8_000_000 / d.max(1));
            if leaves.len() + queue.len() + (1usize << d) > budget {
                return Err(Error::Invalid {
                    what: "tree".into(),
                    reason: format!(
                        "more than {budget} cells in {d} dimensions at depth {max_depth}: lower the depth"
                    ),
                });
            }
            let mid = centre(&cell);
            for child in 0..(1usize << d) {
                let lo: Vec<f64> =
                    (0..d).map(|i| if child >> i & 1 == 0 { cell.lo[i] } else { mid[i] }).collect();
                let hi: Vec<f64> =
                    (0..d).map(|i| if child >> i & 1 == 0 { mid[i] } else { cell.hi[i] }).collect();
                let occupancy = world.classify(&lo, &hi);
                queue.push_back(Cell { lo, hi, occupancy, depth: cell.depth + 1 });
            }
        }
        Ok(Self::connect(leaves))
    }

    /// The connectivity graph of the EMPTY cells: two are neighbours when they share a face of
    /// positive measure.
    fn connect(cells: Vec<Cell>) -> Self {
        let d = cells.first().map_or(0, |c| c.lo.len());
        let mut graph = Graph::new(d);
        let mut node_of = vec![u32::MAX; cells.len()];
        let mut cell_of = Vec::new();
        let empty: Vec<usize> =
            (0..cells.len()).filter(|&i| cells[i].occupancy == Occupancy::Empty).collect();
        for &i in &empty {
            node_of[i] = graph.add_node(&centre(&cells[i])) as u32;
            cell_of.push(i as u32);
        }
        // Neighbours across axis a: the cells whose lo[a] is this cell's hi[a] (grouped by that
        // coordinate, which the grid and the tree compute bitwise alike on both sides of a
        // face), among them — sorted along a second axis b0 — those overlapping this cell along
        // b0, then checked along every other axis.
        for a in 0..d {
            let b0 = (a + 1) % d;
            let key = |x: f64| (x + 0.0).to_bits();
            let mut groups: HashMap<u64, (Vec<usize>, f64)> = HashMap::new();
            for &j in &empty {
                let g = groups.entry(key(cells[j].lo[a])).or_insert_with(|| (Vec::new(), 0.0));
                g.0.push(j);
                g.1 = g.1.max(cells[j].hi[b0] - cells[j].lo[b0]);
            }
            for g in groups.values_mut() {
                g.0.sort_by(|&x, &y| cells[x].lo[b0].total_cmp(&cells[y].lo[b0]));
            }
            for &i in &empty {
                let ci = &cells[i];
                let Some((group, widest)) = groups.get(&key(ci.hi[a])) else { continue };
                // (In one dimension b0 is a itself and every cell of the group is a neighbour.)
                let from = if d > 1 {
                    group.partition_point(|&j| cells[j].lo[b0] < ci.lo[b0] - widest)
                } else {
                    0
                };
                let window =
                    group[from..].iter().take_while(|&&j| d == 1 || cells[j].lo[b0] < ci.hi[b0]);
                for &j in window {
                    let cj = &cells[j];
                    let overlap = |b: usize| (ci.lo[b].max(cj.lo[b]), ci.hi[b].min(cj.hi[b]));
                    if !(0..d).filter(|&b| b != a).all(|b| overlap(b).0 < overlap(b).1) {
                        continue;
                    }
                    let middle: Vec<f64> = (0..d)
                        .map(
                            |b| if b == a { ci.hi[a] } else { 0.5 * (overlap(b).0 + overlap(b).1) },
                        )
                        .collect();
                    let m = graph.add_node(&middle);
                    graph.connect(node_of[i] as usize, m);
                    graph.connect(m, node_of[j] as usize);
                }
            }
        }
        Decomposition { cells, node_of, graph, cell_of }
    }

    /// The cells.
    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// The connectivity graph (cell centres and face middles).
    pub fn graph(&self) -> &Graph {
        &self.graph
    }

    /// The graph node at the centre of cell `i`, if the cell is EMPTY.
    pub fn node_of_cell(&self, i: usize) -> Option<usize> {
        self.node_of.get(i).filter(|&&n| n != u32::MAX).map(|&n| n as usize)
    }

    /// How many cells are EMPTY, MIXED and FULL.
    pub fn counts(&self) -> [usize; 3] {
        let mut n = [0; 3];
        for c in &self.cells {
            n[c.occupancy as usize] += 1;
        }
        n
    }

    /// A path from the problem's start to its goal through the EMPTY cells: A* on the
    /// connectivity graph (with the notes' smoothness weight `smoothness`), the start and the
    /// goal joined to the nearest EMPTY cell centres they reach in a checked straight motion
    /// (up to 16 tried each). Not solved when the EMPTY cells do not connect them.
    pub fn plan<V: StateValidity>(&self, problem: &Problem<V>, smoothness: f64) -> Plan {
        let mut plan = Plan::unsolved("no connection through the empty cells");
        let mut scratch = vec![0.0; problem.dimension()];
        let mut graph = self.graph.clone();
        let mut ends = [0usize; 2];
        for (k, q) in [problem.start(), problem.goal()].into_iter().enumerate() {
            let node = graph.add_node(q);
            ends[k] = node;
            let mut order: Vec<usize> = (0..self.cell_of.len()).collect();
            order.sort_by(|&a, &b| {
                distance(graph.state(a), q).total_cmp(&distance(graph.state(b), q))
            });
            for &n in order.iter().take(16) {
                let target = graph.state(n).to_vec();
                if problem.motion_valid(q, &target, &mut scratch, &mut plan.checks) {
                    graph.connect(node, n);
                }
            }
        }
        if problem.motion_valid(problem.start(), problem.goal(), &mut scratch, &mut plan.checks) {
            graph.connect(ends[0], ends[1]);
        }
        let Some(route) = graph.astar(ends[0], ends[1], smoothness, true) else { return plan };
        let path = route.nodes.iter().map(|&n| graph.state(n).to_vec()).collect();
        plan.checked(problem, path)
    }
}

/// Coordinate `i` of grid line `k` of `n` over `bounds`.
fn lerp(bounds: &AxisBox, i: usize, k: usize, n: usize) -> f64 {
    if k == n {
        return bounds.hi()[i];
    }
    bounds.lo()[i] + (bounds.hi()[i] - bounds.lo()[i]) * k as f64 / n as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::DEFAULT_RESOLUTION;
    use linkwork_geometry::random::Rng;

    fn passage(gap: f64) -> (AxisBox, BoxWorld) {
        let b = |lo: [f64; 2], hi: [f64; 2]| AxisBox::new("o", lo.to_vec(), hi.to_vec()).unwrap();
        let world = BoxWorld::new(2)
            .with_obstacle("lower", b([4.9, 0.0], [5.1, 5.0]))
            .unwrap()
            .with_obstacle("upper", b([4.9, 5.0 + gap], [5.1, 10.0]))
            .unwrap();
        (b([0.0, 0.0], [10.0, 10.0]), world)
    }

    #[test]
    fn empty_cells_are_free_full_cells_are_not() {
        let (bounds, world) = passage(0.5);
        let mut rng = Rng::seed_from_u64(4);
        for d in [
            Decomposition::grid(&bounds, &world, 40).unwrap(),
            Decomposition::tree(&bounds, &world, 7).unwrap(),
        ] {
            let [e, m, f] = d.counts();
            assert!(e > 0 && m > 0, "{e} {m} {f}");
            for c in d.cells() {
                for _ in 0..8 {
                    let q: Vec<f64> = (0..2).map(|i| rng.uniform_range(c.lo[i], c.hi[i])).collect();
                    match c.occupancy {
                        Occupancy::Empty => assert!(world.is_valid(&q), "{c:?} {q:?}"),
                        Occupancy::Full => assert!(!world.is_valid(&q), "{c:?} {q:?}"),
                        Occupancy::Mixed => {}
                    }
                }
            }
            // The cells tile the bounds: their areas add up to 100.
            let area: f64 =
                d.cells().iter().map(|c| (c.hi[0] - c.lo[0]) * (c.hi[1] - c.lo[1])).sum();
            assert!((area - 100.0).abs() < 1e-9, "{area}");
        }
        // The quadtree refines only near obstacle boundaries: far fewer cells than the grid of
        // its finest size.
        let tree = Decomposition::tree(&bounds, &world, 7).unwrap();
        assert!(tree.cells().len() < 128 * 128 / 10, "{}", tree.cells().len());
    }

    #[test]
    fn cell_planners_pass_the_gap_and_their_paths_are_valid() {
        let (bounds, world) = passage(0.05);
        let problem = Problem::new(
            bounds.clone(),
            world.clone(),
            vec![1.0, 5.0],
            vec![9.0, 5.0],
            DEFAULT_RESOLUTION,
        )
        .unwrap();
        // A quadtree 10 levels deep has cells of 10/1024 < 0.05/2 that fit in the gap.
        let tree = Decomposition::tree(&bounds, &world, 10).unwrap();
        let plan = tree.plan(&problem, 0.0);
        assert!(plan.solved && problem.path_valid(&plan.path), "{plan:?}");
        assert!(plan.length >= 8.0 && plan.length < 9.0, "{}", plan.length);
        // A grid too coarse for the gap does not connect the two sides: not solved, no path.
        let coarse = Decomposition::grid(&bounds, &world, 20).unwrap();
        let plan = coarse.plan(&problem, 0.0);
        assert!(!plan.solved && plan.path.is_empty());
        // A fine one does: cells of 1/70 leave two EMPTY rows in the gap (the rows touching the
        // closed walls are MIXED).
        let fine = Decomposition::grid(&bounds, &world, 700).unwrap();
        let plan = fine.plan(&problem, 0.0);
        assert!(plan.solved && problem.path_valid(&plan.path), "{}", plan.reason);
        assert!(Decomposition::grid(&bounds, &world, 0).is_err());
        // One dimension: a line with a closed box on it; the grid connects around nothing, so
        // the two sides stay apart, and a free line is crossed.
        let line = AxisBox::new("bounds", vec![0.0], vec![1.0]).unwrap();
        let free =
            Problem::new(line.clone(), BoxWorld::new(1), vec![0.1], vec![0.9], DEFAULT_RESOLUTION)
                .unwrap();
        let grid = Decomposition::grid(&line, &BoxWorld::new(1), 10).unwrap();
        assert_eq!(grid.graph().edge_count(), 2 * 9);
        assert_eq!(grid.node_of_cell(3), Some(3));
        assert!(grid.plan(&free, 0.0).solved);
        assert!(Decomposition::grid(&bounds, &world, 3000).is_err());
        // A 12-D slab splits half of every level's 4096 children: refused before it explodes.
        let cube = AxisBox::new("bounds", vec![0.0; 12], vec![1.0; 12]).unwrap();
        let (mut lo, mut hi) = (vec![0.0; 12], vec![1.0; 12]);
        (lo[0], hi[0]) = (0.3, 0.7);
        let slab =
            BoxWorld::new(12).with_obstacle("slab", AxisBox::new("slab", lo, hi).unwrap()).unwrap();
        let e = Decomposition::tree(&cube, &slab, 10).unwrap_err().to_string();
        assert!(e.contains("cells in 12 dimensions"), "{e}");
    }
}
