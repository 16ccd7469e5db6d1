//! The sweep under both exact decompositions: the free space's boundary edges (every
//! non-vertical obstacle edge, and the bounds' bottom and top), the critical abscissae (every
//! corner, every crossing of two obstacles' edges, every crossing of an edge with the bottom or
//! the top, and the bounds' left and right), and the free stretches of a vertical line.
//!
//! Between two consecutive critical abscissae no edge begins, ends or crosses another, so the
//! order of the edges over the open slab is fixed: the free stretches found at its middle are
//! bounded by the same two edges all across it. Obstacles are open sets, so a vertical line
//! meets each in an open interval and the free part of the line is a union of closed
//! intervals — possibly single points, where two obstacles share an edge or touch.

use linkwork_geometry::nalgebra::Point2;

use crate::polygon::ConvexPolygon;

/// The edge id of the bounds' bottom.
pub(super) const BOTTOM: u32 = 0;
/// The edge id of the bounds' top.
pub(super) const TOP: u32 = 1;

/// A non-vertical boundary edge, its left end first (m).
#[derive(Debug, Clone, Copy)]
pub(super) struct Edge {
    pub(super) p: Point2<f64>,
    pub(super) q: Point2<f64>,
}

impl Edge {
    /// The edge's ordinate at abscissa `x` (m), `x` inside `[p.x, q.x]` (clamped to it). At
    /// the ends the corner's ordinate exactly, so obstacles sharing a corner or an edge agree
    /// bitwise.
    pub(super) fn y_at(&self, x: f64) -> f64 {
        if x <= self.p.x {
            self.p.y
        } else if x >= self.q.x {
            self.q.y
        } else {
            self.p.y + (self.q.y - self.p.y) * ((x - self.p.x) / (self.q.x - self.p.x))
        }
    }
}

/// An obstacle in the sweep: its bounding box and its lower and upper chains (edge ids, left
/// to right).
#[derive(Debug, Clone)]
pub(super) struct Body {
    pub(super) min: Point2<f64>,
    pub(super) max: Point2<f64>,
    lower: Vec<u32>,
    upper: Vec<u32>,
}

/// An open interval of a vertical line covered by an obstacle (or, for the sentinels, below
/// the bottom and above the top), with the edges at its ends; as a free stretch, the closed
/// interval between `lo` and `hi` with the edge below and the edge above.
#[derive(Debug, Clone, Copy)]
pub(super) struct Span {
    pub(super) lo: f64,
    pub(super) lo_edge: u32,
    pub(super) hi: f64,
    pub(super) hi_edge: u32,
}

impl Body {
    /// The chain edge over abscissa `x` (the left one at a corner).
    fn edge_at(chain: &[u32], edges: &[Edge], x: f64) -> u32 {
        let k = chain.partition_point(|&e| edges[e as usize].q.x < x);
        chain[k.min(chain.len() - 1)]
    }

    /// The open interval the obstacle covers on the vertical line at `x`, `min.x < x < max.x`.
    pub(super) fn span(&self, edges: &[Edge], x: f64) -> Span {
        let lo_edge = Self::edge_at(&self.lower, edges, x);
        let hi_edge = Self::edge_at(&self.upper, edges, x);
        Span {
            lo: edges[lo_edge as usize].y_at(x),
            lo_edge,
            hi: edges[hi_edge as usize].y_at(x),
            hi_edge,
        }
    }
}

/// The sweep's input: edges, obstacles (those meeting the bounds' interior) and the sorted
/// critical abscissae, from the bounds' left to their right.
#[derive(Debug, Clone)]
pub(super) struct Sweep {
    pub(super) edges: Vec<Edge>,
    pub(super) bodies: Vec<Body>,
    pub(super) xs: Vec<f64>,
    pub(super) lo: Point2<f64>,
    pub(super) hi: Point2<f64>,
}

/// `(a − o) × (b − o)`: positive when `o → a → b` turns left.
fn orient(o: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

impl Sweep {
    /// The sweep of `obstacles` inside the rectangle `[lo, hi]` (`lo < hi` in both coordinates,
    /// all finite).
    pub(super) fn new<'a>(
        obstacles: impl IntoIterator<Item = &'a ConvexPolygon>,
        lo: Point2<f64>,
        hi: Point2<f64>,
    ) -> Self {
        let mut edges = vec![
            Edge { p: lo, q: Point2::new(hi.x, lo.y) },
            Edge { p: Point2::new(lo.x, hi.y), q: hi },
        ];
        let mut bodies = Vec::new();
        for polygon in obstacles {
            let v = polygon.vertices();
            if v.len() < 3 {
                continue;
            }
            let (mut min, mut max) = (v[0], v[0]);
            for p in v {
                min = min.inf(p);
                max = max.sup(p);
            }
            // Obstacles that miss the bounds' interior bound no free cell.
            if max.x <= lo.x || min.x >= hi.x || max.y <= lo.y || min.y >= hi.y {
                continue;
            }
            let (mut lower, mut upper) = (Vec::new(), Vec::new());
            // Counter-clockwise: the lower chain runs rightwards, the upper one leftwards.
            for i in 0..v.len() {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                if a.x < b.x {
                    lower.push(edges.len() as u32);
                    edges.push(Edge { p: a, q: b });
                } else if a.x > b.x {
                    upper.push(edges.len() as u32);
                    edges.push(Edge { p: b, q: a });
                }
            }
            if lower.is_empty() || upper.is_empty() {
                continue;
            }
            lower.sort_by(|&a, &b| edges[a as usize].p.x.total_cmp(&edges[b as usize].p.x));
            upper.sort_by(|&a, &b| edges[a as usize].p.x.total_cmp(&edges[b as usize].p.x));
            bodies.push(Body { min, max, lower, upper });
        }
        let xs = critical_xs(&edges, &bodies, lo, hi);
        Sweep { edges, bodies, xs, lo, hi }
    }

    /// The two sentinels: everything below the bottom, everything above the top.
    pub(super) fn sentinels(&self) -> [Span; 2] {
        [
            Span { lo: f64::NEG_INFINITY, lo_edge: u32::MAX, hi: self.lo.y, hi_edge: BOTTOM },
            Span { lo: self.hi.y, lo_edge: TOP, hi: f64::INFINITY, hi_edge: u32::MAX },
        ]
    }
}

/// The sorted, distinct critical abscissae inside `[lo.x, hi.x]`, both ends included.
fn critical_xs(edges: &[Edge], bodies: &[Body], lo: Point2<f64>, hi: Point2<f64>) -> Vec<f64> {
    let mut xs = vec![lo.x, hi.x];
    let inside = |x: f64| lo.x < x && x < hi.x;
    for e in &edges[2..] {
        for p in [e.p, e.q] {
            if inside(p.x) {
                xs.push(p.x);
            }
        }
        // Crossings of the bottom and the top (the cell's lower boundary switches there).
        for c in [lo.y, hi.y] {
            if (e.p.y - c) * (e.q.y - c) < 0.0 {
                let x = e.p.x + (e.q.x - e.p.x) * ((c - e.p.y) / (e.q.y - e.p.y));
                if inside(x) {
                    xs.push(x);
                }
            }
        }
    }
    // Proper crossings of two obstacles' edges (overlapping obstacles), pairs found by a sweep
    // over the obstacles' boxes.
    let mut order: Vec<usize> = (0..bodies.len()).collect();
    order.sort_by(|&a, &b| bodies[a].min.x.total_cmp(&bodies[b].min.x));
    for (k, &a) in order.iter().enumerate() {
        let ba = &bodies[a];
        for &b in &order[k + 1..] {
            let bb = &bodies[b];
            if bb.min.x >= ba.max.x {
                break;
            }
            if bb.min.y >= ba.max.y || ba.min.y >= bb.max.y {
                continue;
            }
            for &ea in ba.lower.iter().chain(&ba.upper) {
                for &eb in bb.lower.iter().chain(&bb.upper) {
                    if let Some(x) = crossing(&edges[ea as usize], &edges[eb as usize])
                        && inside(x)
                    {
                        xs.push(x);
                    }
                }
            }
        }
    }
    for x in &mut xs {
        *x += 0.0; // −0 as +0, so equal abscissae compare equal bitwise
    }
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs
}

/// The abscissa where `a` and `b` cross properly (each strictly through the other's line).
fn crossing(a: &Edge, b: &Edge) -> Option<f64> {
    if a.q.x <= b.p.x || b.q.x <= a.p.x {
        return None;
    }
    let (d1, d2) = (orient(&b.p, &b.q, &a.p), orient(&b.p, &b.q, &a.q));
    let (d3, d4) = (orient(&a.p, &a.q, &b.p), orient(&a.p, &a.q, &b.q));
    if !(d1 * d2 < 0.0 && d3 * d4 < 0.0) {
        return None;
    }
    let x = a.p.x + (a.q.x - a.p.x) * (d1 / (d1 - d2));
    Some(x.clamp(a.p.x.max(b.p.x), a.q.x.min(b.q.x)))
}

/// The free stretches among `spans` (the sentinels included): the closed gaps between the
/// union of the open intervals, bottom to top, appended to `out` as (edge below, edge above).
/// A gap of zero length (two obstacles sharing an edge or touching) is a stretch too.
pub(super) fn free_stretches(spans: &mut [Span], out: &mut Vec<Span>) {
    spans.sort_by(|a, b| a.lo.total_cmp(&b.lo).then(a.hi.total_cmp(&b.hi)));
    let Some((first, rest)) = spans.split_first() else { return };
    let mut cur = *first;
    for s in rest {
        if s.lo < cur.hi {
            if s.hi > cur.hi {
                cur.hi = s.hi;
                cur.hi_edge = s.hi_edge;
            }
        } else {
            out.push(Span { lo: cur.hi, lo_edge: cur.hi_edge, hi: s.lo, hi_edge: s.lo_edge });
            cur = *s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stretches_between_open_intervals_keep_touching_points() {
        let s = |lo: f64, hi: f64, e: u32| Span { lo, lo_edge: e, hi, hi_edge: e + 100 };
        // Below 0 and above 10 are the sentinels; (1, 3) and (3, 5) touch at 3 (free point);
        // (4, 6) overlaps (3, 5); (8, 12) runs out of the top.
        let mut spans =
            vec![s(f64::NEG_INFINITY, 0.0, 0), s(10.0, f64::INFINITY, 1), s(3.0, 5.0, 3)];
        spans.extend([s(1.0, 3.0, 2), s(4.0, 6.0, 4), s(8.0, 12.0, 5)]);
        let mut out = Vec::new();
        free_stretches(&mut spans, &mut out);
        let got: Vec<(f64, u32, f64, u32)> =
            out.iter().map(|s| (s.lo, s.lo_edge, s.hi, s.hi_edge)).collect();
        assert_eq!(
            got,
            vec![(0.0, 100, 1.0, 2), (3.0, 102, 3.0, 3), (6.0, 104, 8.0, 5)],
            "{out:?}"
        );
    }

    #[test]
    fn crossings_are_found_and_touches_are_not() {
        let e = |a: (f64, f64), b: (f64, f64)| Edge {
            p: Point2::new(a.0, a.1),
            q: Point2::new(b.0, b.1),
        };
        let x = crossing(&e((0.0, 0.0), (4.0, 4.0)), &e((0.0, 4.0), (4.0, 0.0)));
        assert_eq!(x, Some(2.0));
        // Meeting at an end, collinear, or apart: no proper crossing.
        assert_eq!(crossing(&e((0.0, 0.0), (2.0, 2.0)), &e((2.0, 2.0), (4.0, 0.0))), None);
        assert_eq!(crossing(&e((0.0, 0.0), (2.0, 0.0)), &e((1.0, 0.0), (3.0, 0.0))), None);
        assert_eq!(crossing(&e((0.0, 0.0), (1.0, 0.0)), &e((2.0, 1.0), (3.0, -1.0))), None);
        assert_eq!(e((1.0, 2.0), (3.0, 6.0)).y_at(2.0), 4.0);
        assert_eq!(e((1.0, 2.0), (3.0, 6.0)).y_at(3.0), 6.0);
    }
}
