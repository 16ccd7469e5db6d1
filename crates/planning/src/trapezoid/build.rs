//! Building an exact decomposition from its sweep: the cells slab by slab (merged across the
//! walls where nothing changes, for the trapezoidal one), then the connectivity graph.

use linkwork_geometry::nalgebra::Point2;

use super::sweep::{Span, Sweep, free_stretches};
use super::{ExactCell, Partition};
use crate::cells::MAX_CELLS;
use crate::error::{Error, Result};
use crate::graph::Graph;

/// The free stretches of one critical vertical line and the graph nodes on each (ordinate,
/// node), bottom to top.
#[derive(Debug, Clone, Default)]
pub(super) struct Line {
    pub(super) stretches: Vec<[f64; 2]>,
    pub(super) portals: Vec<Vec<(f64, u32)>>,
}

impl Line {
    /// The stretch holding ordinate `y`, to within `tol`.
    pub(super) fn stretch_of(&self, y: f64, tol: f64) -> Option<usize> {
        let k = self.stretches.partition_point(|s| s[0] <= y);
        if k > 0 && y <= self.stretches[k - 1][1] + tol {
            return Some(k - 1);
        }
        (k < self.stretches.len() && self.stretches[k][0] - tol <= y).then_some(k)
    }
}

/// What a decomposition is made of.
#[derive(Debug, Clone)]
pub(super) struct Built {
    pub(super) cells: Vec<ExactCell>,
    /// The cells over slab `i`, bottom to top: `slab_cells[slab_start[i]..slab_start[i + 1]]`.
    pub(super) slab_start: Vec<usize>,
    pub(super) slab_cells: Vec<u32>,
    /// One per critical abscissa.
    pub(super) lines: Vec<Line>,
    pub(super) graph: Graph,
}

/// A cell while the sweep runs: its bounding edges and its first and last wall.
#[derive(Debug, Clone, Copy)]
struct Raw {
    lower: u32,
    upper: u32,
    first: u32,
    last: u32,
}

/// A cell id by its (lower, upper) bounding edges.
type Keyed = ((u32, u32), u32);

/// The decomposition of `sweep`'s free space.
///
/// # Errors
/// [`Error::Invalid`] for more than [`MAX_CELLS`] cells or a non-finite corner (coordinates so
/// large that the arithmetic overflows).
pub(super) fn build(sweep: &Sweep, partition: Partition) -> Result<Built> {
    let (edges, bodies, xs) = (&sweep.edges, &sweep.bodies, &sweep.xs);
    let slabs = xs.len().saturating_sub(1);
    let mut order: Vec<u32> = (0..bodies.len() as u32).collect();
    order.sort_by(|&a, &b| bodies[a as usize].min.x.total_cmp(&bodies[b as usize].min.x));
    let (mut next, mut active) = (0usize, Vec::<u32>::new());
    let (mut spans, mut stretches) = (Vec::new(), Vec::new());
    let mut raw: Vec<Raw> = Vec::new();
    // The previous and the current slab's cells by their bounding edges, sorted.
    let mut previous: Vec<Keyed> = Vec::new();
    let mut current: Vec<Keyed> = Vec::new();
    let mut slab_start = vec![0usize];
    let mut slab_cells: Vec<u32> = Vec::new();
    let mut lines: Vec<Line> = Vec::with_capacity(xs.len());
    // The free stretches of the line at `x` among the obstacles `bodies` whose interior it meets.
    let line_at = |x: f64, meeting: &mut dyn Iterator<Item = u32>| {
        let mut covered: Vec<Span> = sweep.sentinels().to_vec();
        covered.extend(meeting.map(|b| bodies[b as usize].span(edges, x)));
        let mut out = Vec::new();
        free_stretches(&mut covered, &mut out);
        let stretches: Vec<[f64; 2]> = out.iter().map(|s| [s.lo, s.hi]).collect();
        Line { portals: vec![Vec::new(); stretches.len()], stretches }
    };
    for i in 0..slabs {
        let (x0, x1) = (xs[i], xs[i + 1]);
        while next < order.len() && bodies[order[next] as usize].min.x <= x0 {
            active.push(order[next]);
            next += 1;
        }
        // Every obstacle's extreme abscissae are critical (or beyond the bounds), so the ones
        // left are those over the whole slab.
        active.retain(|&b| bodies[b as usize].max.x > x0);
        lines.push(line_at(
            x0,
            &mut active.iter().copied().filter(|&b| bodies[b as usize].min.x < x0),
        ));
        let xm = x0 + 0.5 * (x1 - x0);
        spans.clear();
        spans.extend(sweep.sentinels());
        spans.extend(active.iter().map(|&b| bodies[b as usize].span(edges, xm)));
        stretches.clear();
        free_stretches(&mut spans, &mut stretches);
        current.clear();
        for s in &stretches {
            let key = (s.lo_edge, s.hi_edge);
            let continued = match partition {
                Partition::Trapezoidal => {
                    previous.binary_search_by(|(k, _)| k.cmp(&key)).ok().map(|at| previous[at].1)
                }
                Partition::Cylindrical => None,
            };
            let id = match continued {
                Some(id) => {
                    raw[id as usize].last = i as u32 + 1;
                    id
                }
                None => {
                    raw.push(Raw {
                        lower: s.lo_edge,
                        upper: s.hi_edge,
                        first: i as u32,
                        last: i as u32 + 1,
                    });
                    raw.len() as u32 - 1
                }
            };
            slab_cells.push(id);
            current.push((key, id));
        }
        if raw.len() > MAX_CELLS || slab_cells.len() > 4 * MAX_CELLS {
            return Err(Error::Invalid {
                what: "exact decomposition".into(),
                reason: format!("more than {MAX_CELLS} cells: too many obstacles"),
            });
        }
        current.sort_unstable();
        std::mem::swap(&mut previous, &mut current);
        slab_start.push(slab_cells.len());
    }
    if let Some(&x) = xs.last() {
        lines.push(line_at(
            x,
            &mut active.iter().copied().filter(|&b| bodies[b as usize].max.x > x),
        ));
    }
    let mut cells = Vec::with_capacity(raw.len());
    for r in &raw {
        let x = [xs[r.first as usize], xs[r.last as usize]];
        let (lower, upper) = (&edges[r.lower as usize], &edges[r.upper as usize]);
        let cell = ExactCell {
            x,
            bottom: [lower.y_at(x[0]), lower.y_at(x[1])],
            top: [upper.y_at(x[0]), upper.y_at(x[1])],
        };
        if !cell.bottom.iter().chain(&cell.top).all(|y| y.is_finite()) {
            return Err(Error::Invalid {
                what: "exact decomposition".into(),
                reason: format!(
                    "a cell corner over x = {x:?} is not finite: coordinates too large"
                ),
            });
        }
        cells.push(cell);
    }
    let mut built = Built { cells, slab_start, slab_cells, lines, graph: Graph::new(2) };
    connect(&mut built, xs, tolerance(sweep.lo, sweep.hi));
    Ok(built)
}

/// The tolerance of ordinate comparisons on a wall: 1e-12 of the bounds' extent.
pub(super) fn tolerance(lo: Point2<f64>, hi: Point2<f64>) -> f64 {
    1e-12 * lo.coords.amax().max(hi.coords.amax()).max(1.0)
}

/// A cell's side on a wall: its ordinates and the cell.
#[derive(Debug, Clone, Copy)]
struct Side {
    lo: f64,
    hi: f64,
    cell: u32,
    joined: bool,
}

/// The connectivity graph: a node at every cell's centroid; on every wall a node in the middle
/// of each shared piece of a left and a right cell's sides, joined to both centroids (the
/// classic roadmap); a node in the middle of each side that shares no piece (a pinch point, a
/// shared edge, the end of a cell that tapers to a point), joined to its centroid; and the
/// nodes of one free stretch of the wall joined along it, bottom to top (the stretch is free,
/// so this carries paths through corners where obstacles touch and along the edges they share).
fn connect(built: &mut Built, xs: &[f64], tol: f64) {
    let graph = &mut built.graph;
    for c in &built.cells {
        let m = c.centroid();
        graph.add_node(&[m.x, m.y]);
    }
    let (mut left, mut right) = (Vec::<Side>::new(), Vec::<Side>::new());
    let slabs = xs.len().saturating_sub(1);
    for (i, &x) in xs.iter().enumerate() {
        left.clear();
        right.clear();
        if i > 0 {
            for &c in &built.slab_cells[built.slab_start[i - 1]..built.slab_start[i]] {
                let cell = &built.cells[c as usize];
                if cell.x[1] == x {
                    left.push(Side { lo: cell.bottom[1], hi: cell.top[1], cell: c, joined: false });
                }
            }
        }
        if i < slabs {
            for &c in &built.slab_cells[built.slab_start[i]..built.slab_start[i + 1]] {
                let cell = &built.cells[c as usize];
                if cell.x[0] == x {
                    right.push(Side {
                        lo: cell.bottom[0],
                        hi: cell.top[0],
                        cell: c,
                        joined: false,
                    });
                }
            }
        }
        let line = &mut built.lines[i];
        let (mut a, mut b) = (0, 0);
        while a < left.len() && b < right.len() {
            let (l, r) = (left[a], right[b]);
            let (lo, hi) = (l.lo.max(r.lo), l.hi.min(r.hi));
            if hi > lo {
                let y = lo + 0.5 * (hi - lo);
                let node = graph.add_node(&[x, y]);
                graph.connect(l.cell as usize, node);
                graph.connect(node, r.cell as usize);
                left[a].joined = true;
                right[b].joined = true;
                if let Some(s) = line.stretch_of(y, tol) {
                    line.portals[s].push((y, node as u32));
                }
            }
            if l.hi < r.hi {
                a += 1;
            } else {
                b += 1;
            }
        }
        for side in left.iter().chain(&right).filter(|s| !s.joined) {
            let y = side.lo + 0.5 * (side.hi - side.lo);
            if let Some(s) = line.stretch_of(y, tol) {
                let node = graph.add_node(&[x, y]);
                graph.connect(side.cell as usize, node);
                line.portals[s].push((y, node as u32));
            }
        }
        for portals in &mut line.portals {
            portals.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
            for w in portals.windows(2) {
                graph.connect(w[0].1 as usize, w[1].1 as usize);
            }
        }
    }
}
