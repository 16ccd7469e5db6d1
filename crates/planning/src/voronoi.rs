//! Voronoi retraction (lecture 11, "Voronoi Diagram"): the generalised Voronoi diagram of the
//! obstacles and the bounds' four walls as a roadmap of maximal clearance, the start and the
//! goal retracted onto it, and A* along it (with the notes' smoothness term).
//!
//! The diagram is approximated from points sampled on every obstacle's boundary (the parts
//! inside the bounds and outside every other obstacle) and on the walls, `spacing` apart: the
//! Delaunay triangulation of the samples ([`spade`]) has the circumcentres of its triangles as
//! Voronoi vertices, and a Voronoi edge joins the circumcentres of the two triangles beside a
//! Delaunay edge. The edges whose two samples belong to different sites (obstacles or walls)
//! approach the generalised diagram as the spacing shrinks (the others run between samples of
//! one boundary); of those, the ones with an end outside the free space or crossing an
//! obstacle are left out. Each node's clearance is its exact distance to the nearest obstacle
//! or wall. A gap narrower than about twice the spacing may not be crossed.

#[cfg(test)]
mod tests;

use linkwork_geometry::nalgebra::Point2;
use spade::{DelaunayTriangulation, HasPosition, Triangulation};

use crate::error::{Error, Result};
use crate::graph::Graph;
use crate::polygon::{ConvexPolygon, segment_distance};
use crate::rrt::Plan;
use crate::trapezoid::{check_smoothness, graph_edges, problem_in, world_bounds};
use crate::visibility::{PolygonWorld, crosses_interior};

/// The most boundary samples a diagram may have.
pub const MAX_SAMPLES: usize = 2_000_000;

/// A sample on a site's boundary.
#[derive(Debug, Clone, Copy)]
struct Sample {
    position: spade::Point2<f64>,
    site: u32,
}

impl HasPosition for Sample {
    type Scalar = f64;

    fn position(&self) -> spade::Point2<f64> {
        self.position
    }
}

/// The obstacles' bounding boxes, to skip far obstacles in point and segment tests.
#[derive(Debug, Clone)]
struct Boxes(Vec<(Point2<f64>, Point2<f64>)>);

impl Boxes {
    fn new(world: &PolygonWorld) -> Self {
        Boxes(
            world
                .obstacles()
                .iter()
                .map(|(_, o)| {
                    let v = o.vertices();
                    v.iter().fold((v[0], v[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)))
                })
                .collect(),
        )
    }

    /// The obstacles whose box meets the box of `p` and `q`.
    fn near<'w>(
        &'w self,
        world: &'w PolygonWorld,
        p: &Point2<f64>,
        q: &Point2<f64>,
    ) -> impl Iterator<Item = &'w ConvexPolygon> + 'w {
        let (lo, hi) = (p.inf(q), p.sup(q));
        self.0
            .iter()
            .zip(world.obstacles())
            .filter(move |((a, b), _)| a.x <= hi.x && lo.x <= b.x && a.y <= hi.y && lo.y <= b.y)
            .map(|(_, (_, o))| o)
    }

    /// Whether `p` is strictly inside an obstacle other than `skip` (as the world's test).
    fn inside(&self, world: &PolygonWorld, p: &Point2<f64>, skip: usize) -> bool {
        self.0
            .iter()
            .zip(world.obstacles())
            .enumerate()
            .filter(|(k, ((a, b), _))| {
                *k != skip && a.x <= p.x && p.x <= b.x && a.y <= p.y && p.y <= b.y
            })
            .any(|(_, (_, (_, o)))| strictly_inside(o, p))
    }

    /// Whether the segment `p q` crosses no obstacle's interior (as [`PolygonWorld::sees`]).
    fn sees(&self, world: &PolygonWorld, p: &Point2<f64>, q: &Point2<f64>) -> bool {
        !self.near(world, p, q).any(|o| crosses_interior(o, p, q))
    }
}

/// Whether `p` is strictly inside `polygon`, beyond 1e-12 of its scale (the world's rule).
fn strictly_inside(polygon: &ConvexPolygon, p: &Point2<f64>) -> bool {
    let v = polygon.vertices();
    let scale = v.iter().chain([p]).map(|x| x.coords.amax()).fold(1.0, f64::max);
    let tol = 1e-12 * scale * scale;
    v.len() >= 3
        && (0..v.len()).all(|i| {
            let (a, b) = (&v[i], &v[(i + 1) % v.len()]);
            (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) > tol
        })
}

/// The distance (m) from `p` to the nearest obstacle of `world` (0 inside one) and, if the
/// world has bounds, to their walls.
pub fn clearance_at(world: &PolygonWorld, p: &Point2<f64>) -> f64 {
    segment_clearance(world, p, p, f64::INFINITY)
}

/// The least distance (m) from the segment `a b` to an obstacle of `world` (0 when it meets
/// one) or, if the world has bounds, a wall (the segment taken inside them).
fn segment_clearance(world: &PolygonWorld, a: &Point2<f64>, b: &Point2<f64>, bound: f64) -> f64 {
    // `bound` is known to be at least the answer: obstacles farther are skipped.
    let mut best = bound;
    if let Some((lo, hi)) = world.bounds() {
        for p in [a, b] {
            best = best.min((p.x - lo.x).min(hi.x - p.x).min(p.y - lo.y).min(hi.y - p.y).max(0.0));
        }
    }
    for (_, o) in world.obstacles() {
        let v = o.vertices();
        // A lower bound first: the distance between the boxes.
        let (lo, hi) = v.iter().fold((v[0], v[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let gap_x = (lo.x - a.x.max(b.x)).max(a.x.min(b.x) - hi.x).max(0.0);
        let gap_y = (lo.y - a.y.max(b.y)).max(a.y.min(b.y) - hi.y).max(0.0);
        if gap_x.hypot(gap_y) >= best {
            continue;
        }
        if strictly_inside(o, a) || (a != b && crosses_interior(o, a, b)) {
            return 0.0;
        }
        for i in 0..v.len() {
            best = best.min(segment_segment_distance(a, b, &v[i], &v[(i + 1) % v.len()]));
        }
    }
    if best.is_finite() { best } else { 0.0 }
}

/// The distance between the segments `a b` and `c d` (0 when they meet).
fn segment_segment_distance(
    a: &Point2<f64>,
    b: &Point2<f64>,
    c: &Point2<f64>,
    d: &Point2<f64>,
) -> f64 {
    let orient = |o: &Point2<f64>, p: &Point2<f64>, q: &Point2<f64>| {
        (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x)
    };
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return 0.0;
    }
    segment_distance(a, c, d)
        .min(segment_distance(b, c, d))
        .min(segment_distance(c, a, b))
        .min(segment_distance(d, a, b))
}

/// The least clearance (m) along the polyline `path` ([`clearance_at`] of its closest point);
/// 0 for an empty path.
pub fn path_clearance(world: &PolygonWorld, path: &[Point2<f64>]) -> f64 {
    match path {
        [] => 0.0,
        [p] => clearance_at(world, p),
        _ => path
            .windows(2)
            .map(|w| segment_clearance(world, &w[0], &w[1], f64::INFINITY))
            .fold(f64::INFINITY, f64::min),
    }
}

/// A path along the Voronoi roadmap and its clearances.
#[derive(Debug, Clone, PartialEq)]
pub struct VoronoiPlan {
    /// The path: start, its retraction onto the diagram, the diagram's nodes, the goal's
    /// retraction, goal (re-checked with the world's exact segment test).
    pub plan: Plan,
    /// The least clearance along the whole path (m; 0 when not solved).
    pub clearance: f64,
    /// The least clearance along the part on the diagram (m; 0 when not solved).
    pub roadmap_clearance: f64,
}

/// The generalised Voronoi diagram of a polygon world as a roadmap.
#[derive(Debug, Clone)]
pub struct VoronoiRoadmap {
    world: PolygonWorld,
    boxes: Boxes,
    lo: Point2<f64>,
    hi: Point2<f64>,
    spacing: f64,
    samples: usize,
    graph: Graph,
    clearance: Vec<f64>,
}

impl VoronoiRoadmap {
    /// The diagram of `world`'s obstacles and the walls of its bounds, from boundary samples
    /// `spacing` (m) apart.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a world without bounds or with empty ones, a spacing that is not
    /// positive and finite, or more than [`MAX_SAMPLES`] samples (a spacing too fine);
    /// [`Error::NotFinite`] for a non-finite bound.
    pub fn new(world: &PolygonWorld, spacing: f64) -> Result<Self> {
        let (lo, hi) = world_bounds(world)?;
        if !(spacing > 0.0 && spacing.is_finite()) {
            return Err(Error::Invalid {
                what: "spacing".into(),
                reason: format!("the samples' spacing must be positive and finite, got {spacing}"),
            });
        }
        let perimeter: f64 = 2.0 * ((hi.x - lo.x) + (hi.y - lo.y))
            + world
                .obstacles()
                .iter()
                .map(|(_, o)| {
                    let v = o.vertices();
                    (0..v.len()).map(|i| (v[(i + 1) % v.len()] - v[i]).norm()).sum::<f64>()
                })
                .sum::<f64>();
        let estimate = perimeter / spacing + 4.0 * (world.obstacles().len() as f64 + 1.0) * 4.0;
        if estimate.is_nan() || estimate > MAX_SAMPLES as f64 {
            return Err(Error::Invalid {
                what: "spacing".into(),
                reason: format!(
                    "{spacing} m gives about {estimate:.0} samples, more than {MAX_SAMPLES}"
                ),
            });
        }
        let boxes = Boxes::new(world);
        let samples = sample(world, &boxes, lo, hi, spacing);
        let count = samples.len();
        let triangulation =
            DelaunayTriangulation::<Sample>::bulk_load_stable(samples).map_err(|e| {
                Error::Invalid { what: "voronoi samples".into(), reason: format!("{e:?}") }
            })?;
        let mut graph = Graph::new(2);
        let mut node_of = vec![u32::MAX; triangulation.num_all_faces()];
        // Each node's circumradius: its distance to a sample, so at least its clearance (a
        // bound that lets the exact clearance skip far obstacles).
        let mut radius: Vec<f64> = Vec::new();
        let free = |p: &Point2<f64>| {
            p.x >= lo.x
                && p.x <= hi.x
                && p.y >= lo.y
                && p.y <= hi.y
                && !boxes.inside(world, p, usize::MAX)
        };
        for edge in triangulation.undirected_edges() {
            let [a, b] = edge.vertices();
            if a.data().site == b.data().site {
                continue;
            }
            let d = edge.as_directed();
            let (Some(f1), Some(f2)) = (d.face().as_inner(), d.rev().face().as_inner()) else {
                continue;
            };
            let (c1, c2) = (f1.circumcenter(), f2.circumcenter());
            let (p, q) = (Point2::new(c1.x, c1.y), Point2::new(c2.x, c2.y));
            if !(free(&p) && free(&q) && boxes.sees(world, &p, &q)) {
                continue;
            }
            let mut node = |face: usize, at: &Point2<f64>, corner: spade::Point2<f64>| {
                if node_of[face] == u32::MAX {
                    node_of[face] = graph.add_node(&[at.x, at.y]) as u32;
                    radius.push((corner.x - at.x).hypot(corner.y - at.y) * (1.0 + 1e-9));
                }
                node_of[face] as usize
            };
            let n1 = node(f1.fix().index(), &p, f1.positions()[0]);
            let n2 = node(f2.fix().index(), &q, f2.positions()[0]);
            graph.connect(n1, n2);
        }
        let clearance = (0..graph.len())
            .map(|i| {
                let p = Point2::new(graph.state(i)[0], graph.state(i)[1]);
                segment_clearance(world, &p, &p, radius[i])
            })
            .collect();
        Ok(VoronoiRoadmap {
            world: world.clone(),
            boxes,
            lo,
            hi,
            spacing,
            samples: count,
            graph,
            clearance,
        })
    }

    /// The roadmap: the Voronoi vertices kept (m) joined by the Voronoi edges kept.
    pub fn graph(&self) -> &Graph {
        &self.graph
    }

    /// The roadmap's edges as node pairs `[a, b]`, `a < b`, sorted (for pictures).
    pub fn graph_edges(&self) -> Vec<[usize; 2]> {
        graph_edges(&self.graph)
    }

    /// Each node's clearance (m): its exact distance to the nearest obstacle or wall; len
    /// [`graph`](Self::graph)`.len()`.
    pub fn clearance(&self) -> &[f64] {
        &self.clearance
    }

    /// The number of boundary samples the diagram was built from.
    pub fn sample_count(&self) -> usize {
        self.samples
    }

    /// The samples' spacing (m).
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// The nearest roadmap node that `q` sees (a free straight segment), if any.
    pub fn retract(&self, q: &Point2<f64>) -> Option<usize> {
        let mut order: Vec<(f64, u32)> = (0..self.graph.len())
            .map(|i| {
                let s = self.graph.state(i);
                ((s[0] - q.x).hypot(s[1] - q.y), i as u32)
            })
            .collect();
        let cmp = |a: &(f64, u32), b: &(f64, u32)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
        // The nearest few first (usually enough), then the rest in order.
        let k = order.len().min(64);
        if k > 0 {
            order.select_nth_unstable_by(k - 1, cmp);
            order[..k].sort_unstable_by(cmp);
        }
        let seen = |&(_, i): &(f64, u32)| {
            let s = self.graph.state(i as usize);
            self.boxes.sees(&self.world, q, &Point2::new(s[0], s[1]))
        };
        if let Some(&(_, i)) = order[..k].iter().find(|c| seen(c)) {
            return Some(i as usize);
        }
        order[k..].sort_unstable_by(cmp);
        order[k..].iter().find(|c| seen(c)).map(|&(_, i)| i as usize)
    }

    /// A path from `start` to `goal` (m) along the diagram: each retracted onto the nearest
    /// node it sees, A* between those with the notes' smoothness weight `smoothness` (`w_f`,
    /// per radian of turning, ≥ 0), the path re-checked with the world's exact segment test.
    /// Not solved when either cannot be retracted or the diagram does not join them.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite coordinate or smoothness,
    /// [`Error::InvalidEndpoint`] for a start or goal outside the bounds or inside an obstacle,
    /// [`Error::Invalid`] for a negative smoothness.
    pub fn plan(
        &self,
        start: &Point2<f64>,
        goal: &Point2<f64>,
        smoothness: f64,
    ) -> Result<VoronoiPlan> {
        check_smoothness(smoothness)?;
        let problem = problem_in(&self.world, self.lo, self.hi, start, goal)?;
        let unsolved = |reason| VoronoiPlan {
            plan: Plan::unsolved(reason),
            clearance: 0.0,
            roadmap_clearance: 0.0,
        };
        let (Some(ns), Some(ng)) = (self.retract(start), self.retract(goal)) else {
            return Ok(unsolved("the start or the goal sees no node of the diagram"));
        };
        let Some(route) = self.graph.astar(ns, ng, smoothness, true) else {
            return Ok(unsolved("the diagram does not join the start and the goal"));
        };
        let at = |n: usize| Point2::new(self.graph.state(n)[0], self.graph.state(n)[1]);
        let on_diagram: Vec<Point2<f64>> = route.nodes.iter().map(|&n| at(n)).collect();
        let mut path = vec![vec![start.x, start.y]];
        path.extend(on_diagram.iter().map(|p| vec![p.x, p.y]));
        path.push(vec![goal.x, goal.y]);
        let plan = Plan::unsolved("").checked(&problem, path);
        if !plan.solved {
            return Ok(VoronoiPlan { plan, clearance: 0.0, roadmap_clearance: 0.0 });
        }
        // A segment's clearance is at most its ends': the nodes' exact clearances bound it.
        let w = &self.world;
        let mut roadmap_clearance = self.clearance[route.nodes[0]];
        for pair in route.nodes.windows(2) {
            let bound = self.clearance[pair[0]].min(self.clearance[pair[1]]);
            roadmap_clearance =
                roadmap_clearance.min(segment_clearance(w, &at(pair[0]), &at(pair[1]), bound));
        }
        let legs = segment_clearance(w, start, &at(ns), self.clearance[ns]).min(segment_clearance(
            w,
            &at(ng),
            goal,
            self.clearance[ng],
        ));
        Ok(VoronoiPlan { clearance: roadmap_clearance.min(legs), roadmap_clearance, plan })
    }
}

/// The boundary samples: every obstacle edge's part inside the bounds, and the four walls,
/// `spacing` apart; those strictly inside another obstacle left out.
fn sample(
    world: &PolygonWorld,
    boxes: &Boxes,
    lo: Point2<f64>,
    hi: Point2<f64>,
    spacing: f64,
) -> Vec<Sample> {
    let mut out = Vec::new();
    // Spade refuses coordinates below 2^-142 in magnitude (other than 0).
    let flush = |x: f64| if x.abs() < 1e-30 { 0.0 } else { x };
    let mut push = |p: Point2<f64>, site: u32, skip: usize| {
        if !boxes.inside(world, &p, skip) {
            out.push(Sample { position: spade::Point2::new(flush(p.x), flush(p.y)), site });
        }
    };
    let n_obstacles = world.obstacles().len();
    for (k, (_, o)) in world.obstacles().iter().enumerate() {
        let v = o.vertices();
        for i in 0..v.len() {
            let (a, b) = (v[i], v[(i + 1) % v.len()]);
            let Some((t0, t1)) = clip_to(lo, hi, &a, &b) else { continue };
            let length = (b - a).norm() * (t1 - t0);
            let n = (length / spacing).ceil().max(1.0) as usize;
            for j in 0..n {
                push(a + (b - a) * (t0 + (t1 - t0) * j as f64 / n as f64), k as u32, k);
            }
            if t1 < 1.0 {
                push(a + (b - a) * t1, k as u32, k);
            }
        }
    }
    let corners = [lo, Point2::new(hi.x, lo.y), hi, Point2::new(lo.x, hi.y)];
    for w in 0..4 {
        let (a, b) = (corners[w], corners[(w + 1) % 4]);
        let n = ((b - a).norm() / spacing).ceil().max(1.0) as usize;
        for j in 0..n {
            push(a + (b - a) * (j as f64 / n as f64), (n_obstacles + w) as u32, usize::MAX);
        }
    }
    out
}

/// The parameter range `[t0, t1]` of the segment `a + t (b − a)` inside the rectangle `[lo,
/// hi]` (Liang–Barsky), if it meets it.
fn clip_to(
    lo: Point2<f64>,
    hi: Point2<f64>,
    a: &Point2<f64>,
    b: &Point2<f64>,
) -> Option<(f64, f64)> {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let d = b - a;
    for (p, q) in [(-d.x, a.x - lo.x), (d.x, hi.x - a.x), (-d.y, a.y - lo.y), (d.y, hi.y - a.y)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((t0, t1))
}
