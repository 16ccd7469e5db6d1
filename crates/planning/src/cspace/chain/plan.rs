//! Planning a chain's motion on its C-space map, every path re-checked.

use super::super::grid::{CSpaceMap, JointGrid, MAX_AXES};
use super::super::search::astar;
use super::{ChainWorld, MapPlan, MapPlanOptions};
use crate::error::{Error, Result};
use crate::space::distance;

/// The states of a route: the start, the cells' centres unwrapped along the route (each
/// wrapping axis's angle shifted by whole turns so consecutive states are one cell apart, the
/// first centre next to the start), the goal shifted by whole turns to the last centre.
fn route_states(grid: &JointGrid, cells: &[usize], start: &[f64], goal: &[f64]) -> Vec<Vec<f64>> {
    let d = grid.dimension();
    let (mut here, mut prev) = ([0usize; MAX_AXES], [0usize; MAX_AXES]);
    let mut turns = [0.0f64; MAX_AXES];
    let mut centre = [0.0; MAX_AXES];
    let mut out = Vec::with_capacity(cells.len() + 2);
    out.push(start.to_vec());
    for (n, &cell) in cells.iter().enumerate() {
        grid.multi_index(cell, &mut here[..d]);
        grid.centre(cell, &mut centre[..d]);
        for (k, axis) in grid.axes().iter().enumerate() {
            if !axis.wrap {
                continue;
            }
            let span = axis.hi - axis.lo;
            if n == 0 {
                turns[k] = ((start[k] - centre[k]) / span).round();
            } else if prev[k] > here[k] + 1 {
                // From the last cell to the first: one turn up.
                turns[k] += 1.0;
            } else if prev[k] + 1 < here[k] {
                turns[k] -= 1.0;
            }
        }
        let state: Vec<f64> = (0..d)
            .map(|k| {
                let span = grid.axes()[k].hi - grid.axes()[k].lo;
                if turns[k] == 0.0 { centre[k] } else { centre[k] + turns[k] * span }
            })
            .collect();
        out.push(state);
        prev = here;
    }
    let last = out.last().cloned().unwrap_or_else(|| start.to_vec());
    let end: Vec<f64> = (0..d)
        .map(|k| {
            let axis = &grid.axes()[k];
            let span = axis.hi - axis.lo;
            let m = if axis.wrap { ((goal[k] - last[k]) / span).round() } else { 0.0 };
            if m == 0.0 { goal[k] } else { goal[k] - m * span }
        })
        .collect();
    out.push(end);
    out
}

impl ChainWorld {
    /// Plans from `start` to `goal` (rad, each len = the chain's links) on `map` (a map of this
    /// chain, e.g. from [`map`](Self::map)): A* over the map's free cells from the start's cell
    /// to the goal's (those two entered whatever their bits), the path through the cells'
    /// centres, and every segment re-checked densely with the exact test at
    /// `options.resolution`. A re-check that fails inside a cell takes that cell out and
    /// searches again (at most `options.max_repairs` times) — so a route through cells that are
    /// free only at their centres is repaired or refused, never returned. The plan says whether
    /// the path is also certified free throughout ([`MapPlan::certified`]): always, for a route
    /// through cells that pass the conservative test. Deterministic.
    ///
    /// # Errors
    /// [`Error::Dimension`] for a map or endpoint of the wrong dimension, [`Error::NotFinite`]
    /// for a non-finite endpoint, [`Error::InvalidEndpoint`] for one in collision (naming the
    /// link and the obstacle) or outside the map's ranges, [`Error::Invalid`] for a resolution
    /// that is not positive and finite.
    pub fn plan_on_map(
        &self,
        map: &CSpaceMap,
        start: &[f64],
        goal: &[f64],
        options: &MapPlanOptions,
    ) -> Result<MapPlan> {
        let grid = map.grid();
        self.check_grid(grid)?;
        if !(options.resolution > 0.0 && options.resolution.is_finite()) {
            return Err(Error::Invalid {
                what: "resolution".into(),
                reason: format!("must be positive and finite (rad), got {}", options.resolution),
            });
        }
        let mut endpoint_cells = [0usize; 2];
        for (slot, (which, q)) in endpoint_cells.iter_mut().zip([("start", start), ("goal", goal)])
        {
            self.chain.check_q(which, q)?;
            if let Some(c) = self.contact(q) {
                return Err(Error::InvalidEndpoint {
                    which,
                    state: q.to_vec(),
                    reason: format!(
                        "link {} meets obstacle \"{}\"",
                        c.link,
                        self.world.obstacles().get(c.obstacle).map_or("?", |(n, _)| n.as_str())
                    ),
                });
            }
            *slot = grid.cell_of(q).ok_or_else(|| Error::InvalidEndpoint {
                which,
                state: q.to_vec(),
                reason: "outside the map's joint ranges".into(),
            })?;
        }
        let [s, g] = endpoint_cells;
        let mut blocked = map.bits().to_vec();
        let (mut expanded, mut repairs, mut checks) = (0, 0, 0u64);
        let mut scratch = vec![0.0; start.len()];
        loop {
            let Some(route) = astar(grid, &blocked, s, g) else {
                let reason = if repairs == 0 {
                    "no route of free cells joins the start's cell and the goal's".to_string()
                } else {
                    format!("no route of free cells is left after {repairs} repairs")
                };
                return Ok(MapPlan::unsolved(reason, expanded, repairs, checks));
            };
            expanded += route.expanded;
            let mut path = route_states(grid, &route.cells, start, goal);
            // The cell each segment's first and second halves lie in: segment 0 (start → first
            // centre) in the first cell, segment i in cells i − 1 and i, the last in the last.
            let cell_of_half = |segment: usize, second: bool| {
                let i = if second { segment } else { segment.saturating_sub(1) };
                route.cells[i.min(route.cells.len() - 1)]
            };
            let mut failed = None;
            for (i, w) in path.windows(2).enumerate() {
                if let Some((t, _)) = self.segment_collision(
                    &w[0],
                    &w[1],
                    options.resolution,
                    &mut scratch,
                    &mut checks,
                )? {
                    failed = Some(cell_of_half(i, t >= 0.5 || i == 0));
                    break;
                }
            }
            let Some(bad) = failed else {
                path.dedup();
                let length = path.windows(2).map(|w| distance(&w[0], &w[1])).sum();
                let d = grid.dimension();
                let mut centre = [0.0; MAX_AXES];
                let mut half = [0.0; MAX_AXES];
                for (h, a) in half.iter_mut().zip(grid.axes()) {
                    *h = 0.5 * a.width();
                }
                let certified = route.cells.iter().all(|&c| {
                    grid.centre(c, &mut centre[..d]);
                    self.cell_contact(&centre[..d], &half[..d]).is_none()
                });
                return Ok(MapPlan {
                    solved: true,
                    path,
                    cells: route.cells,
                    length,
                    expanded,
                    repairs,
                    certified,
                    checks,
                    reason: String::new(),
                });
            };
            if bad == s || bad == g {
                let which = if bad == s { "start" } else { "goal" };
                return Ok(MapPlan::unsolved(
                    format!("the motion inside the {which}'s cell to its centre collides"),
                    expanded,
                    repairs,
                    checks,
                ));
            }
            if repairs >= options.max_repairs {
                return Ok(MapPlan::unsolved(
                    format!("the re-check still fails after {repairs} repairs (the limit)"),
                    expanded,
                    repairs,
                    checks,
                ));
            }
            blocked[bad / 64] |= 1 << (bad % 64);
            repairs += 1;
        }
    }
}
