//! Exact cell decompositions of polygonal worlds (lecture 11: "Trapezoidal partitioning of the
//! configuration space", "Cylindrical partitioning and connectivity graph"), their
//! connectivity graphs, and A* through them with the notes' smoothness term.
//!
//! The world is a [`PolygonWorld`] with bounds ([`PolygonWorld::within`]): convex obstacles
//! whose interiors are forbidden, so the free space is closed — a path may run along an edge,
//! through a corner where two obstacles touch, along the bounds. Obstacles may overlap, stick
//! out of the bounds, share corners and edges, and have corners with equal abscissae
//! (axis-aligned boxes do): no general position is assumed.
//!
//! - **Trapezoidal** (vertical) decomposition: from every corner of the free space's boundary
//!   (an obstacle corner not inside another obstacle, a crossing of two obstacles' edges, a
//!   crossing of an edge with the bounds) vertical walls run up and down to the first obstacle
//!   edge or the bounds. The cells are trapezoids (or triangles) bounded by one edge below,
//!   one above and two vertical walls. For `n` disjoint convex obstacles with `V` corners in
//!   all, strictly inside the bounds and with distinct corner abscissae, there are exactly
//!   `V + n + 1` of them (the sweep opens one cell at the start, two at each obstacle's
//!   leftmost corner, one at each other corner but the rightmost, and one there: `1 + Σ (m_k +
//!   1)`; for segments, `m = 2`, the classic `3n + 1`). A box (two corners on each vertical
//!   edge) adds 3.
//! - **Cylindrical** decomposition: the vertical lines through every corner cut the whole
//!   bounds into slabs, and each slab into the cells between consecutive obstacle boundaries.
//!
//! How ties are kept exact: the sweep cuts the plane at every critical abscissa; between two
//! of them no edge begins, ends or crosses another, so the free stretches over the slab's
//! middle, bounded by the same two edges all across it, are the slab's cells. The trapezoidal
//! cells are these merged across every wall where both bounding edges continue — a rule that
//! needs no tie-breaking, whatever abscissae coincide. Free stretches of zero width (two
//! obstacles sharing an edge, a box lying on the bounds) are cells of zero area, so the
//! graph's connectivity is the free space's, exactly when the touching coordinates are equal
//! in floating point (as for boxes on a grid).
//!
//! The graph: a node at every cell's centroid and in the middle of every piece of wall shared
//! by a left and a right cell (the classic roadmap); sides that share no piece (zero-width
//! cells, cells tapering to a point on the wall) get a node in their middle; and the nodes of
//! one free stretch of a wall are joined along it. A query joins the start and the goal to
//! the centroids of the cells holding them (and, on a wall, to the nodes of their stretch),
//! runs A* ([`Graph::astar`]), and returns the path through [`Plan`]'s re-check.

mod build;
mod sweep;
#[cfg(test)]
mod tests;

use linkwork_geometry::nalgebra::Point2;

use crate::error::{Error, Result, check_finite};
use crate::graph::Graph;
use crate::rrt::Plan;
use crate::space::{AxisBox, DEFAULT_RESOLUTION, Problem, StateValidity};
use crate::visibility::PolygonWorld;

use build::{Built, build, tolerance};
use sweep::Sweep;

/// Which exact decomposition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Partition {
    /// Vertical walls from the corners up and down to the first obstacle (trapezoids).
    Trapezoidal,
    /// Vertical lines through the corners across the whole bounds (slabs of cells).
    Cylindrical,
}

/// A cell of an exact decomposition: the free region between two vertical walls at `x[0] <
/// x[1]`, above the straight lower boundary from `(x[0], bottom[0])` to `(x[1], bottom[1])` and
/// below the upper one from `(x[0], top[0])` to `(x[1], top[1])` (m, the world's frame). A
/// trapezoid; a triangle when `bottom[k] = top[k]` on one wall; of zero area when the two
/// boundaries coincide (a shared edge, which is free).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactCell {
    /// The walls' abscissae (m).
    pub x: [f64; 2],
    /// The lower boundary's ordinates at the two walls (m).
    pub bottom: [f64; 2],
    /// The upper boundary's ordinates at the two walls (m).
    pub top: [f64; 2],
}

impl ExactCell {
    /// The corners, counter-clockwise from the lower left, repeated corners left out (4 for a
    /// trapezoid, 3 for a triangle, 2 for a cell of zero area).
    pub fn polygon(&self) -> Vec<Point2<f64>> {
        let mut v = vec![
            Point2::new(self.x[0], self.bottom[0]),
            Point2::new(self.x[1], self.bottom[1]),
            Point2::new(self.x[1], self.top[1]),
            Point2::new(self.x[0], self.top[0]),
        ];
        v.dedup();
        if v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        v
    }

    /// The area (m²).
    pub fn area(&self) -> f64 {
        0.5 * (self.x[1] - self.x[0])
            * ((self.top[0] - self.bottom[0]) + (self.top[1] - self.bottom[1]))
    }

    /// The centroid (m); the middle of the corners for a cell of zero area.
    pub fn centroid(&self) -> Point2<f64> {
        let v = self.polygon();
        let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
        for i in 0..v.len() {
            let (p, q) = (v[i], v[(i + 1) % v.len()]);
            let w = p.x * q.y - q.x * p.y;
            a += w;
            cx += (p.x + q.x) * w;
            cy += (p.y + q.y) * w;
        }
        let width = self.x[1] - self.x[0];
        let height = (self.top[0] - self.bottom[0]).max(self.top[1] - self.bottom[1]);
        // Below this the corners' rounding decides the sign: the middle of the corners is inside.
        if a.abs() > 1e-9 * width * height.max(f64::MIN_POSITIVE) && a.abs() > 0.0 {
            let centroid = Point2::new(cx / (3.0 * a), cy / (3.0 * a));
            if centroid.x.is_finite() && centroid.y.is_finite() {
                return centroid;
            }
        }
        let n = v.len().max(1) as f64;
        Point2::new(v.iter().map(|p| p.x).sum::<f64>() / n, v.iter().map(|p| p.y).sum::<f64>() / n)
    }

    /// The lower and upper boundary's ordinates at abscissa `x` (m), `x` between the walls.
    pub fn span_at(&self, x: f64) -> [f64; 2] {
        let at = |y: [f64; 2]| {
            if x <= self.x[0] {
                y[0]
            } else if x >= self.x[1] {
                y[1]
            } else {
                y[0] + (y[1] - y[0]) * ((x - self.x[0]) / (self.x[1] - self.x[0]))
            }
        };
        [at(self.bottom), at(self.top)]
    }
}

/// The validity of a borrowed polygon world (exact segment test), for the re-check.
pub(crate) struct Exact<'a>(pub(crate) &'a PolygonWorld);

impl StateValidity for Exact<'_> {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.0.is_valid(q)
    }

    fn why_invalid(&self, q: &[f64]) -> String {
        self.0.why_invalid(q)
    }

    fn motion_exact(&self, a: &[f64], b: &[f64]) -> Option<bool> {
        self.0.motion_exact(a, b)
    }
}

/// The world's bounds, checked: set, finite, and of positive extent in both coordinates.
///
/// # Errors
/// [`Error::Invalid`] for a world without bounds or with empty ones, [`Error::NotFinite`] for
/// a non-finite bound.
pub(crate) fn world_bounds(world: &PolygonWorld) -> Result<(Point2<f64>, Point2<f64>)> {
    let Some((lo, hi)) = world.bounds() else {
        return Err(Error::Invalid {
            what: "polygon world".into(),
            reason: "has no bounds; give them with PolygonWorld::within(lo, hi)".into(),
        });
    };
    check_finite("bounds.lo", &[lo.x, lo.y])?;
    check_finite("bounds.hi", &[hi.x, hi.y])?;
    if !(lo.x < hi.x && lo.y < hi.y) {
        return Err(Error::Invalid {
            what: "bounds".into(),
            reason: format!("lo {lo:?} must be below hi {hi:?} in both coordinates"),
        });
    }
    Ok((lo, hi))
}

/// The problem of going from `start` to `goal` in `world` inside `[lo, hi]`: the endpoints
/// checked (finite, inside, not in an obstacle).
pub(crate) fn problem_in<'a>(
    world: &'a PolygonWorld,
    lo: Point2<f64>,
    hi: Point2<f64>,
    start: &Point2<f64>,
    goal: &Point2<f64>,
) -> Result<Problem<Exact<'a>>> {
    let bounds = AxisBox::new("bounds", vec![lo.x, lo.y], vec![hi.x, hi.y])?;
    Problem::new(
        bounds,
        Exact(world),
        vec![start.x, start.y],
        vec![goal.x, goal.y],
        DEFAULT_RESOLUTION,
    )
}

/// `Err` unless the smoothness weight is finite and ≥ 0.
pub(crate) fn check_smoothness(smoothness: f64) -> Result<()> {
    check_finite("smoothness", &[smoothness])?;
    if smoothness < 0.0 {
        return Err(Error::Invalid {
            what: "smoothness".into(),
            reason: format!("the weight of turning must be ≥ 0, got {smoothness}"),
        });
    }
    Ok(())
}

/// An exact decomposition of a polygon world's free space, with its connectivity graph.
#[derive(Debug, Clone)]
pub struct ExactDecomposition {
    partition: Partition,
    world: PolygonWorld,
    lo: Point2<f64>,
    hi: Point2<f64>,
    xs: Vec<f64>,
    built: Built,
}

impl ExactDecomposition {
    /// The `partition` decomposition of `world`'s free space inside its bounds.
    ///
    /// # Errors
    /// As [`trapezoidal`](Self::trapezoidal).
    pub fn new(world: &PolygonWorld, partition: Partition) -> Result<Self> {
        let (lo, hi) = world_bounds(world)?;
        let sweep = Sweep::new(world.obstacles().iter().map(|(_, o)| o), lo, hi);
        let built = build(&sweep, partition)?;
        Ok(ExactDecomposition { partition, world: world.clone(), lo, hi, xs: sweep.xs, built })
    }

    /// The trapezoidal (vertical) decomposition of `world`'s free space inside its bounds.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a world without bounds ([`PolygonWorld::within`]) or with empty
    /// ones, or more than [`MAX_CELLS`](crate::cells::MAX_CELLS) cells;
    /// [`Error::NotFinite`] for a non-finite bound.
    pub fn trapezoidal(world: &PolygonWorld) -> Result<Self> {
        Self::new(world, Partition::Trapezoidal)
    }

    /// The cylindrical decomposition of `world`'s free space inside its bounds.
    ///
    /// # Errors
    /// As [`trapezoidal`](Self::trapezoidal).
    pub fn cylindrical(world: &PolygonWorld) -> Result<Self> {
        Self::new(world, Partition::Cylindrical)
    }

    /// Which decomposition this is.
    pub fn partition(&self) -> Partition {
        self.partition
    }

    /// The world decomposed.
    pub fn world(&self) -> &PolygonWorld {
        &self.world
    }

    /// The cells (graph node `i` is cell `i`'s centroid).
    pub fn cells(&self) -> &[ExactCell] {
        &self.built.cells
    }

    /// The critical abscissae (m), left to right: the bounds' sides and every corner and
    /// crossing between; the cylindrical decomposition's slab walls.
    pub fn critical_abscissae(&self) -> &[f64] {
        &self.xs
    }

    /// The connectivity graph: nodes 0 … [`cells`](Self::cells)`.len()` are the cells'
    /// centroids, the rest are on the walls (m).
    pub fn graph(&self) -> &Graph {
        &self.built.graph
    }

    /// The graph's edges as node pairs `[a, b]`, `a < b`, sorted (for pictures).
    pub fn graph_edges(&self) -> Vec<[usize; 2]> {
        graph_edges(&self.built.graph)
    }

    /// The sum of the cells' areas (m²): the free area inside the bounds.
    pub fn free_area(&self) -> f64 {
        self.built.cells.iter().map(ExactCell::area).sum()
    }

    /// The cells whose closure holds `p` (to 1e-12 of the bounds' extent), lowest index first;
    /// empty outside the bounds, in an obstacle, or on a free piece of wall between obstacles.
    pub fn cells_at(&self, p: &Point2<f64>) -> Vec<usize> {
        let mut out = Vec::new();
        if !(p.x.is_finite() && p.y.is_finite()) || p.x < self.lo.x || p.x > self.hi.x {
            return out;
        }
        let tol = tolerance(self.lo, self.hi);
        let k = self.xs.partition_point(|&x| x <= p.x);
        let slabs = self.xs.len() - 1;
        // Strictly inside slab k − 1, or on wall k − 1 between slabs k − 2 and k − 1.
        let on_wall = k > 0 && self.xs[k - 1] == p.x;
        let first = if on_wall { k.saturating_sub(2) } else { k.saturating_sub(1) };
        for slab in first..k.min(slabs) {
            let b = &self.built;
            for &c in &b.slab_cells[b.slab_start[slab]..b.slab_start[slab + 1]] {
                let [lo, hi] = b.cells[c as usize].span_at(p.x);
                if lo - tol <= p.y && p.y <= hi + tol {
                    out.push(c as usize);
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// A path from `start` to `goal` (m) through the cells: A* on the connectivity graph with
    /// the notes' smoothness weight `smoothness` (`w_f`, cost per radian of turning, ≥ 0), the
    /// path re-checked with the world's exact segment test before it is returned. Not solved
    /// (a [`Plan`] with `solved: false`, no path) when no free path joins them.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite coordinate or smoothness,
    /// [`Error::InvalidEndpoint`] for a start or goal outside the bounds or inside an obstacle,
    /// [`Error::Invalid`] for a negative smoothness.
    pub fn plan(&self, start: &Point2<f64>, goal: &Point2<f64>, smoothness: f64) -> Result<Plan> {
        check_smoothness(smoothness)?;
        let problem = problem_in(&self.world, self.lo, self.hi, start, goal)?;
        Ok(self.route(&problem, smoothness))
    }

    /// As [`plan`](Self::plan) for `problem`'s start and goal, the path re-checked by
    /// `problem` (e.g. a box world whose boxes this decomposition's polygons contain).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a problem that is not planar or a negative smoothness,
    /// [`Error::NotFinite`] for a non-finite smoothness.
    pub fn plan_problem<V: StateValidity>(
        &self,
        problem: &Problem<V>,
        smoothness: f64,
    ) -> Result<Plan> {
        check_smoothness(smoothness)?;
        if problem.dimension() != 2 {
            return Err(Error::Invalid {
                what: "problem".into(),
                reason: format!(
                    "an exact decomposition plans in the plane; this problem has {} dimensions",
                    problem.dimension()
                ),
            });
        }
        Ok(self.route(problem, smoothness))
    }

    /// Joins the problem's ends to the graph, searches, re-checks.
    fn route<V: StateValidity>(&self, problem: &Problem<V>, smoothness: f64) -> Plan {
        let mut plan = Plan::unsolved("no free path joins the start and the goal");
        let (s, g) = (problem.start(), problem.goal());
        let (s, g) = (Point2::new(s[0], s[1]), Point2::new(g[0], g[1]));
        let mut graph = self.built.graph.clone();
        let ends = [graph.add_node(&[s.x, s.y]), graph.add_node(&[g.x, g.y])];
        for (node, q) in [(ends[0], &s), (ends[1], &g)] {
            plan.checks += self.attach(&mut graph, node, q);
        }
        plan.checks += 1;
        if self.world.sees(&s, &g) {
            graph.connect(ends[0], ends[1]);
        }
        let Some(route) = graph.astar(ends[0], ends[1], smoothness, true) else { return plan };
        let path = route.nodes.iter().map(|&n| graph.state(n).to_vec()).collect();
        plan.checked(problem, path)
    }

    /// Joins node `node` at `q` to the centroids of the cells holding it and, when `q` is on a
    /// wall, to the nearest nodes of its free stretch below and above; each join checked.
    /// Returns the number of segment checks.
    fn attach(&self, graph: &mut Graph, node: usize, q: &Point2<f64>) -> u64 {
        let mut checks = 0;
        let mut join = |graph: &mut Graph, other: usize| {
            let o = graph.state(other);
            checks += 1;
            if self.world.sees(q, &Point2::new(o[0], o[1])) {
                graph.connect(node, other);
            }
        };
        for c in self.cells_at(q) {
            join(graph, c);
        }
        let k = self.xs.partition_point(|&x| x < q.x);
        if k < self.xs.len() && self.xs[k] == q.x {
            let line = &self.built.lines[k];
            if let Some(s) = line.stretch_of(q.y, tolerance(self.lo, self.hi)) {
                let portals = &line.portals[s];
                let above = portals.partition_point(|p| p.0 < q.y);
                if above > 0 {
                    join(graph, portals[above - 1].1 as usize);
                }
                if above < portals.len() {
                    join(graph, portals[above].1 as usize);
                }
            }
        }
        checks
    }
}

/// `graph`'s edges as node pairs `[a, b]`, `a < b`, sorted, each once.
pub(crate) fn graph_edges(graph: &Graph) -> Vec<[usize; 2]> {
    let mut out: Vec<[usize; 2]> = (0..graph.len())
        .flat_map(|a| {
            graph
                .neighbours(a)
                .iter()
                .filter(move |(b, _)| a < *b as usize)
                .map(move |(b, _)| [a, *b as usize])
        })
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}
