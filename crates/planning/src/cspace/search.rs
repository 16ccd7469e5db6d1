//! A* over the free cells of a map: 3ᵈ − 1 neighbours (8 in 2-D, 26 in 3-D), wrapping round on
//! the axes of continuous revolute joints.

use std::collections::BinaryHeap;

use super::grid::{CSpaceMap, JointGrid, MAX_AXES, occupied_bit};
use crate::graph::Open;

/// A route of cells found by [`CSpaceMap::search`].
#[derive(Debug, Clone, PartialEq)]
pub struct CellRoute {
    /// The cells (flat indices) from the start's to the goal's; consecutive cells are
    /// neighbours (each index differs by at most one, modulo the cell count on a wrapping
    /// axis).
    pub cells: Vec<usize>,
    /// The length of the route through the cell centres (in the joints' units, rad), each
    /// step between neighbours measured straight across the seam of a wrapping axis.
    pub cost: f64,
    /// Cells taken off the open list.
    pub expanded: usize,
}

/// The steps to the 3ᵈ − 1 neighbours, with their lengths, in a fixed order.
fn steps(grid: &JointGrid) -> Vec<([i8; MAX_AXES], f64)> {
    let d = grid.dimension();
    let mut out = Vec::with_capacity(3usize.pow(d as u32));
    for code in 0..3usize.pow(d as u32) {
        let mut step = [0i8; MAX_AXES];
        let mut rest = code;
        for s in step.iter_mut().take(d) {
            *s = (rest % 3) as i8 - 1;
            rest /= 3;
        }
        if step.iter().all(|&s| s == 0) {
            continue;
        }
        let length = grid
            .axes()
            .iter()
            .zip(&step)
            .map(|(a, &s)| (f64::from(s) * a.width()).powi(2))
            .sum::<f64>()
            .sqrt();
        out.push((step, length));
    }
    out
}

/// The straight distance between the centres of cells `a` and `b` (multi-indices), across the
/// seam where that is shorter: a lower bound of every route's cost.
fn heuristic(grid: &JointGrid, a: &[usize], b: &[usize]) -> f64 {
    grid.axes()
        .iter()
        .zip(a.iter().zip(b))
        .map(|(axis, (&i, &j))| {
            let mut di = i.abs_diff(j);
            if axis.wrap {
                di = di.min(axis.cells - di);
            }
            (di as f64 * axis.width()).powi(2)
        })
        .sum::<f64>()
        .sqrt()
}

/// A* from cell `start` to cell `goal` through cells whose bit in `blocked` is clear (the start
/// and the goal are entered whatever their bits); `None` when the goal cannot be reached or a
/// cell is out of range.
pub(crate) fn astar(
    grid: &JointGrid,
    blocked: &[u64],
    start: usize,
    goal: usize,
) -> Option<CellRoute> {
    let (n, d) = (grid.len(), grid.dimension());
    if start >= n || goal >= n {
        return None;
    }
    let steps = steps(grid);
    let (mut here, mut there, mut target) = ([0usize; MAX_AXES], [0usize; MAX_AXES], [0; MAX_AXES]);
    grid.multi_index(goal, &mut target[..d]);
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![u32::MAX; n];
    let mut closed = vec![0u64; n.div_ceil(64)];
    let mut open = BinaryHeap::new();
    grid.multi_index(start, &mut here[..d]);
    g[start] = 0.0;
    open.push(Open { f: heuristic(grid, &here[..d], &target[..d]), g: 0.0, key: start as u32 });
    let mut expanded = 0;
    while let Some(Open { g: gq, key: cell, .. }) = open.pop() {
        let q = cell as usize;
        if occupied_bit(&closed, q) {
            continue;
        }
        closed[q / 64] |= 1 << (q % 64);
        expanded += 1;
        if q == goal {
            let mut cells = vec![goal];
            while let Some(&last) = cells.last() {
                match parent[last] {
                    u32::MAX => break,
                    p => cells.push(p as usize),
                }
            }
            cells.reverse();
            return Some(CellRoute { cells, cost: gq, expanded });
        }
        grid.multi_index(q, &mut here[..d]);
        'step: for (step, length) in &steps {
            for (k, axis) in grid.axes().iter().enumerate() {
                let i = here[k] as isize + step[k] as isize;
                there[k] = if i >= 0 && (i as usize) < axis.cells {
                    i as usize
                } else if axis.wrap {
                    i.rem_euclid(axis.cells as isize) as usize
                } else {
                    continue 'step;
                };
            }
            let Some(r) = grid.index(&there[..d]) else { continue };
            if r == q || occupied_bit(&closed, r) || (r != goal && occupied_bit(blocked, r)) {
                continue;
            }
            let gr = gq + length;
            if gr < g[r] {
                g[r] = gr;
                parent[r] = q as u32;
                let f = gr + heuristic(grid, &there[..d], &target[..d]);
                open.push(Open { f, g: gr, key: r as u32 });
            }
        }
    }
    None
}

impl CSpaceMap {
    /// The shortest route of neighbouring cells (3ᵈ − 1 of them: 8 in 2-D, 26 in 3-D; across the
    /// seam of a wrapping axis) from cell `start` to cell `goal` through free cells, by A* with
    /// the straight distance between centres as heuristic. The start and goal cells are entered
    /// even when occupied (the caller checks its endpoints exactly). `None` when the goal cannot
    /// be reached or a cell index is out of range.
    pub fn search(&self, start: usize, goal: usize) -> Option<CellRoute> {
        astar(self.grid(), self.bits(), start, goal)
    }
}

#[cfg(test)]
mod tests {
    use super::super::grid::{CellTest, JointAxis};
    use super::*;

    fn map(axes: Vec<JointAxis>, wall: impl Fn(&[f64]) -> bool + Sync + Send) -> CSpaceMap {
        let grid = JointGrid::new(axes).unwrap();
        CSpaceMap::compute(grid, CellTest::Custom, || (), move |_, c, _| wall(c))
    }

    /// Dijkstra by brute force (Bellman–Ford relaxation until nothing changes).
    fn brute_cost(map: &CSpaceMap, start: usize, goal: usize) -> f64 {
        let grid = map.grid();
        let d = grid.dimension();
        let steps = steps(grid);
        let mut dist = vec![f64::INFINITY; grid.len()];
        dist[start] = 0.0;
        let mut changed = true;
        let (mut here, mut there) = ([0usize; MAX_AXES], [0usize; MAX_AXES]);
        while changed {
            changed = false;
            for q in 0..grid.len() {
                if !dist[q].is_finite() {
                    continue;
                }
                grid.multi_index(q, &mut here[..d]);
                for (step, length) in &steps {
                    let mut ok = true;
                    for (k, axis) in grid.axes().iter().enumerate() {
                        let i = here[k] as isize + step[k] as isize;
                        there[k] = if axis.wrap {
                            i.rem_euclid(axis.cells as isize) as usize
                        } else if i < 0 || i as usize >= axis.cells {
                            ok = false;
                            0
                        } else {
                            i as usize
                        };
                    }
                    let r = grid.index(&there[..d]).unwrap();
                    if ok
                        && r != q
                        && (r == goal || !map.is_occupied(r))
                        && dist[q] + length < dist[r]
                    {
                        dist[r] = dist[q] + length;
                        changed = true;
                    }
                }
            }
        }
        dist[goal]
    }

    #[test]
    fn astar_finds_the_least_cost_route_in_2d_and_3d() {
        // A wall across the middle with a hole, in 2-D (8 neighbours) and 3-D (26).
        let m2 =
            map(vec![JointAxis::limited(0.0, 1.0, 20), JointAxis::limited(0.0, 2.0, 30)], |c| {
                (c[0] - 0.5).abs() < 0.06 && (c[1] - 1.6).abs() > 0.1
            });
        let m3 = map(
            vec![
                JointAxis::limited(0.0, 1.0, 9),
                JointAxis::limited(0.0, 1.0, 8),
                JointAxis::limited(0.0, 1.0, 7),
            ],
            |c| (c[0] - 0.5).abs() < 0.1 && (c[1] - 0.8).abs() + (c[2] - 0.2).abs() > 0.15,
        );
        for m in [&m2, &m3] {
            let goal = m.len() - 1;
            let route = m.search(0, goal).unwrap();
            let exact = brute_cost(m, 0, goal);
            assert!((route.cost - exact).abs() < 1e-12, "{} vs {exact}", route.cost);
            assert!(route.cells.iter().all(|&c| !m.is_occupied(c)));
            assert_eq!((route.cells[0], route.cells.last().copied()), (0, Some(goal)));
            // The route is longer than the straight line: it detours through the hole.
            let mut a = [0.0; 3];
            let mut b = [0.0; 3];
            let d = m.grid().dimension();
            m.grid().centre(0, &mut a[..d]);
            m.grid().centre(goal, &mut b[..d]);
            assert!(route.cost > crate::space::distance(&a[..d], &b[..d]) + 0.05);
        }
    }

    #[test]
    fn the_seam_of_a_revolute_joint_is_crossed_and_walls_block() {
        // A band blocks the middle of the first (wrapping) axis: from −2.9 to 2.9 the route goes
        // across the seam at ±π, a few cells long.
        let m = map(vec![JointAxis::revolute(36), JointAxis::limited(0.0, 1.0, 4)], |c| {
            c[0].abs() < 2.5
        });
        let (s, g) =
            (m.grid().cell_of(&[-2.9, 0.5]).unwrap(), m.grid().cell_of(&[2.9, 0.5]).unwrap());
        let route = m.search(s, g).unwrap();
        assert!(route.cells.len() <= 4, "{:?}", route.cells);
        assert!((route.cost - brute_cost(&m, s, g)).abs() < 1e-12);
        // Without the wrap the band cuts the map in two.
        let cut =
            map(vec![JointAxis::limited(-3.2, 3.2, 36), JointAxis::limited(0.0, 1.0, 4)], |c| {
                c[0].abs() < 2.5
            });
        let (s, g) =
            (cut.grid().cell_of(&[-2.9, 0.5]).unwrap(), cut.grid().cell_of(&[2.9, 0.5]).unwrap());
        assert!(cut.search(s, g).is_none());
        assert!(brute_cost(&cut, s, g).is_infinite());
        assert!(cut.search(s, cut.len()).is_none());
        // Determinism: the same route twice.
        assert_eq!(m.search(3, 100), m.search(3, 100));
    }
}
