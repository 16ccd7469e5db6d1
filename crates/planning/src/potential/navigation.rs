//! A numerical navigation function (Latombe's wavefront, by Dijkstra): the cost to the goal
//! along a grid over the free cells of the bounds, in 2-D and 3-D. Every reached cell has a
//! neighbour of lower value (the one its value came through), so descending it has no local
//! minimum but the goal.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::cells::MAX_CELLS;
use crate::error::{Error, Result};
use crate::space::{Problem, StateValidity, distance};

/// `next` of a cell that joins the goal itself by a straight motion.
const TO_GOAL: u32 = u32::MAX;
/// `next` of a cell not reached.
const NONE: u32 = u32::MAX - 1;

/// A wavefront entry: a min-heap on the value, ties to the lower cell index.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Front {
    value: f64,
    cell: u32,
}

impl Eq for Front {}

impl Ord for Front {
    fn cmp(&self, other: &Self) -> Ordering {
        other.value.total_cmp(&self.value).then(other.cell.cmp(&self.cell))
    }
}

impl PartialOrd for Front {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The navigation function of a problem's goal on a uniform grid of `n` cells per axis over
/// its bounds: a cell is a node when its centre is a valid state, two neighbouring cells (the
/// `3^d − 1` around a cell, diagonals included) are joined when the straight motion between
/// their centres passes the problem's check, and the goal joins the cells around it that reach
/// it by a checked motion. A cell's value is the length (L) of the shortest such route to the
/// goal.
#[derive(Debug, Clone)]
pub struct NavigationGrid {
    per_axis: usize,
    lo: Vec<f64>,
    size: Vec<f64>,
    goal: Vec<f64>,
    value: Vec<f64>,
    next: Vec<u32>,
    free: usize,
    reached: usize,
    checks: u64,
}

/// Checks that a grid of `per_axis` cells per axis in `dimension` coordinates can be built.
pub(crate) fn check_grid(dimension: usize, per_axis: usize) -> Result<()> {
    if !(2..=3).contains(&dimension) {
        return Err(Error::Invalid {
            what: "navigation function".into(),
            reason: format!("is built in 2-D and 3-D; this problem has {dimension} dimensions"),
        });
    }
    let total = (per_axis as f64).powi(dimension as i32);
    if per_axis < 2 || total > MAX_CELLS as f64 {
        return Err(Error::Invalid {
            what: "navigation function cells_per_axis".into(),
            reason: format!(
                "must be at least 2 and give at most {MAX_CELLS} cells, got {per_axis} per axis \
                 ({total} cells)"
            ),
        });
    }
    Ok(())
}

impl NavigationGrid {
    /// The navigation function of `problem`'s goal on `cells_per_axis` cells along each axis.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a problem that is not 2-D or 3-D, fewer than 2 cells per axis or
    /// more than [`MAX_CELLS`] cells.
    pub fn new<V: StateValidity>(problem: &Problem<V>, cells_per_axis: usize) -> Result<Self> {
        let d = problem.dimension();
        check_grid(d, cells_per_axis)?;
        let n = cells_per_axis;
        let bounds = problem.bounds();
        let lo = bounds.lo().to_vec();
        let size: Vec<f64> =
            bounds.lo().iter().zip(bounds.hi()).map(|(l, h)| (h - l) / n as f64).collect();
        let cells = n.pow(d as u32);
        let mut grid = NavigationGrid {
            per_axis: n,
            lo,
            size,
            goal: problem.goal().to_vec(),
            value: vec![f64::INFINITY; cells],
            next: vec![NONE; cells],
            free: 0,
            reached: 0,
            checks: 0,
        };
        let mut centre = vec![0.0; d];
        let mut valid = vec![false; cells];
        for (c, v) in valid.iter_mut().enumerate() {
            grid.centre_into(c, &mut centre);
            *v = problem.state_valid(&centre);
        }
        grid.free = valid.iter().filter(|v| **v).count();
        let (mut scratch, mut other) = (vec![0.0; d], vec![0.0; d]);
        let mut front = BinaryHeap::new();
        // The cells around the goal that reach it.
        let near_goal: Vec<usize> = grid.around(problem.goal(), 1).collect();
        for c in near_goal {
            if !valid[c] {
                continue;
            }
            grid.centre_into(c, &mut centre);
            if problem.motion_valid(&centre, problem.goal(), &mut scratch, &mut grid.checks) {
                grid.value[c] = distance(&centre, problem.goal());
                grid.next[c] = TO_GOAL;
                front.push(Front { value: grid.value[c], cell: c as u32 });
            }
        }
        let offsets = grid.offsets(1);
        while let Some(Front { value, cell }) = front.pop() {
            let c = cell as usize;
            if value > grid.value[c] {
                continue;
            }
            grid.reached += 1;
            grid.centre_into(c, &mut centre);
            for offset in &offsets {
                let Some(m) = grid.shifted(c, offset) else { continue };
                if !valid[m] {
                    continue;
                }
                grid.centre_into(m, &mut other);
                let candidate = value + distance(&centre, &other);
                // The motion a route takes: from the neighbour to this cell.
                if candidate < grid.value[m]
                    && problem.motion_valid(&other, &centre, &mut scratch, &mut grid.checks)
                {
                    grid.value[m] = candidate;
                    grid.next[m] = cell;
                    front.push(Front { value: candidate, cell: m as u32 });
                }
            }
        }
        Ok(grid)
    }

    /// Cells along each axis.
    pub fn cells_per_axis(&self) -> usize {
        self.per_axis
    }

    /// Cells whose centre is a valid state.
    pub fn free_cells(&self) -> usize {
        self.free
    }

    /// Cells the wavefront reached (those with a finite value).
    pub fn reached_cells(&self) -> usize {
        self.reached
    }

    /// States checked while building (motions included).
    pub fn checks(&self) -> u64 {
        self.checks
    }

    /// The value (L) of the cell of grid index `index` (len the dimension, each entry below
    /// [`cells_per_axis`](Self::cells_per_axis)); `None` for a cell not reached or an index
    /// off the grid.
    pub fn value(&self, index: &[usize]) -> Option<f64> {
        let c = self.linear(index)?;
        self.value.get(c).copied().filter(|v| v.is_finite())
    }

    /// The centre of the cell of grid index `index` (L, len the dimension); `None` off the
    /// grid.
    pub fn centre(&self, index: &[usize]) -> Option<Vec<f64>> {
        let c = self.linear(index)?;
        let mut out = vec![0.0; self.lo.len()];
        self.centre_into(c, &mut out);
        Some(out)
    }

    /// Whether every reached cell has a neighbour of strictly lower value or joins the goal —
    /// the property that leaves no local minimum (checked by the tests).
    pub fn has_no_local_minimum(&self) -> bool {
        (0..self.value.len()).all(|c| match self.next[c] {
            NONE | TO_GOAL => true,
            n => self.value.get(n as usize).is_some_and(|v| *v < self.value[c]),
        })
    }

    /// The route from `x` (a valid state, len the dimension) to the goal by descending the
    /// navigation function: `x`, the centre of the cell (within two cells of `x`) that `x`
    /// reaches by a checked motion with the least `|x − c| + value(c)` (or the goal straight
    /// away, if nearer so), each cell's lower neighbour in turn, the goal. `None` when no
    /// reached cell is within reach. Counts the states checked in `checks`.
    pub fn route<V: StateValidity>(
        &self,
        problem: &Problem<V>,
        x: &[f64],
        checks: &mut u64,
    ) -> Option<Vec<Vec<f64>>> {
        if x.len() != self.lo.len() {
            return None;
        }
        let mut scratch = vec![0.0; x.len()];
        let mut centre = vec![0.0; x.len()];
        let direct = problem.motion_valid(x, &self.goal, &mut scratch, checks);
        let direct_cost = if direct { distance(x, &self.goal) } else { f64::INFINITY };
        for radius in 1..=2 {
            let mut candidates: Vec<(f64, usize)> = self
                .around(x, radius)
                .filter(|&c| self.value[c].is_finite())
                .map(|c| {
                    self.centre_into(c, &mut centre);
                    (distance(x, &centre) + self.value[c], c)
                })
                .collect();
            candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let mut entry = None;
            for (cost, c) in candidates {
                if cost >= direct_cost {
                    break;
                }
                self.centre_into(c, &mut centre);
                if problem.motion_valid(x, &centre, &mut scratch, checks) {
                    entry = Some(c);
                    break;
                }
            }
            let mut path = vec![x.to_vec()];
            match entry {
                None if direct => {}
                None => continue,
                Some(mut c) => {
                    // Values strictly fall along `next`, so this ends within the cell count.
                    for _ in 0..self.value.len() {
                        self.centre_into(c, &mut centre);
                        path.push(centre.clone());
                        match self.next[c] {
                            TO_GOAL => break,
                            NONE => return None,
                            n => c = n as usize,
                        }
                    }
                }
            }
            path.push(self.goal.clone());
            return Some(path);
        }
        direct.then(|| vec![x.to_vec(), self.goal.clone()])
    }

    fn linear(&self, index: &[usize]) -> Option<usize> {
        if index.len() != self.lo.len() || index.iter().any(|&i| i >= self.per_axis) {
            return None;
        }
        Some(index.iter().rev().fold(0, |acc, &i| acc * self.per_axis + i))
    }

    fn centre_into(&self, c: usize, out: &mut [f64]) {
        let mut rest = c;
        for ((o, lo), size) in out.iter_mut().zip(&self.lo).zip(&self.size) {
            let i = rest % self.per_axis;
            rest /= self.per_axis;
            *o = lo + (i as f64 + 0.5) * size;
        }
    }

    /// Every offset in `[−r, r]^d` but zero.
    fn offsets(&self, r: i64) -> Vec<Vec<i64>> {
        let d = self.lo.len();
        let side = (2 * r + 1) as usize;
        (0..side.pow(d as u32))
            .map(|k| {
                let mut rest = k;
                (0..d)
                    .map(|_| {
                        let o = (rest % side) as i64 - r;
                        rest /= side;
                        o
                    })
                    .collect::<Vec<i64>>()
            })
            .filter(|o| o.iter().any(|&v| v != 0))
            .collect()
    }

    /// Cell `c` moved by `offset`; `None` off the grid.
    fn shifted(&self, c: usize, offset: &[i64]) -> Option<usize> {
        let n = self.per_axis as i64;
        let (mut rest, mut out, mut stride) = (c as i64, 0i64, 1i64);
        for o in offset {
            let i = rest % n + o;
            rest /= n;
            if !(0..n).contains(&i) {
                return None;
            }
            out += i * stride;
            stride *= n;
        }
        Some(out as usize)
    }

    /// The cell holding `x` (clamped onto the grid) and the cells within `r` of it, in index
    /// order.
    fn around(&self, x: &[f64], r: i64) -> impl Iterator<Item = usize> + '_ {
        let n = self.per_axis as i64;
        let home: Vec<i64> = x
            .iter()
            .zip(&self.lo)
            .zip(&self.size)
            .map(|((xi, lo), size)| (((xi - lo) / size).floor() as i64).clamp(0, n - 1))
            .collect();
        let home_cell = home.iter().rev().fold(0i64, |acc, &i| acc * n + i) as usize;
        let mut cells: Vec<usize> = std::iter::once(home_cell)
            .chain(self.offsets(r).into_iter().filter_map(move |o| self.shifted(home_cell, &o)))
            .collect();
        cells.sort_unstable();
        cells.into_iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::{AxisBox, BoxWorld, DEFAULT_RESOLUTION};

    #[test]
    fn the_wavefront_has_no_local_minimum_and_its_routes_are_valid() {
        let b = |lo: &[f64], hi: &[f64]| AxisBox::new("o", lo.to_vec(), hi.to_vec()).unwrap();
        // 2-D: a wall with a gap; 3-D: a slab with a hole.
        let plane = BoxWorld::new(2)
            .with_obstacle("lower", b(&[4.0, 0.0], &[5.0, 6.0]))
            .unwrap()
            .with_obstacle("upper", b(&[4.0, 7.0], &[5.0, 10.0]))
            .unwrap();
        let p2 = Problem::new(
            b(&[0.0, 0.0], &[10.0, 10.0]),
            plane,
            vec![1.0, 1.0],
            vec![9.0, 1.0],
            DEFAULT_RESOLUTION,
        )
        .unwrap();
        let slab = BoxWorld::new(3)
            .with_obstacle("x<", b(&[0.0, 2.0, 0.0], &[1.5, 2.5, 4.0]))
            .unwrap()
            .with_obstacle("x>", b(&[2.5, 2.0, 0.0], &[4.0, 2.5, 4.0]))
            .unwrap()
            .with_obstacle("z<", b(&[1.5, 2.0, 0.0], &[2.5, 2.5, 1.5]))
            .unwrap()
            .with_obstacle("z>", b(&[1.5, 2.0, 2.5], &[2.5, 2.5, 4.0]))
            .unwrap();
        let p3 = Problem::new(
            b(&[0.0; 3], &[4.0; 3]),
            slab,
            vec![0.5, 0.5, 0.5],
            vec![3.5, 3.5, 3.5],
            DEFAULT_RESOLUTION,
        )
        .unwrap();
        let g2 = NavigationGrid::new(&p2, 40).unwrap();
        assert!(g2.has_no_local_minimum());
        // Cells 0.25 wide: the centres of 4 columns × (24 + 12) rows are in the wall; every free
        // cell is reached (through the gap).
        assert_eq!(g2.free_cells(), 1600 - 144);
        assert_eq!(g2.reached_cells(), g2.free_cells());
        let mut checks = 0;
        let route = g2.route(&p2, p2.start(), &mut checks).unwrap();
        assert!(p2.path_valid(&route));
        // It passes the gap: no shorter than the exact shortest path round the gap's corners
        // (4, 6) and (5, 6), √34 + 1 + √41 = 13.234, and within the 8-neighbour grid's excess
        // (at most 1 / cos 22.5° = 1.082) of it plus a cell.
        let length = crate::space::path_length(&route);
        let exact = 34f64.sqrt() + 1.0 + 41f64.sqrt();
        assert!(length > exact && length < 1.083 * exact + 0.25, "{length}");
        let g3 = NavigationGrid::new(&p3, 16).unwrap();
        assert!(g3.has_no_local_minimum());
        assert_eq!(g3.reached_cells(), g3.free_cells());
        let route = g3.route(&p3, p3.start(), &mut checks).unwrap();
        assert!(p3.path_valid(&route));
        // Values rise away from the goal; a cell inside an obstacle has none.
        assert!(g2.value(&[39, 0]).unwrap() < g2.value(&[0, 0]).unwrap());
        assert_eq!(g2.value(&[17, 2]), None);
        assert_eq!(g2.value(&[40, 0]), None);
        assert_eq!(g2.centre(&[0, 39]).unwrap(), vec![0.125, 9.875]);
        // Bad grids.
        assert!(NavigationGrid::new(&p2, 1).unwrap_err().to_string().contains("at least 2"));
        assert!(NavigationGrid::new(&p2, 5000).is_err());
    }
}
