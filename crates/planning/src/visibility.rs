//! Polygon worlds and the visibility graph (lecture 10): obstacles are convex polygons whose
//! interiors are forbidden (a path may run along their edges and through their corners), and
//! the shortest path between two points among them runs from corner to corner of the
//! obstacles — so the visibility graph (start, goal and every corner, joined where they see
//! each other) holds it, and A* on it finds the exact optimum. The tangent graph keeps only the
//! edges that touch each end's polygon without entering it, and still holds the optimum.

use linkwork_geometry::nalgebra::Point2;

use crate::error::{Error, Result};
use crate::graph::{Graph, Route};
use crate::polygon::ConvexPolygon;
use crate::space::StateValidity;

/// Obstacles as convex polygons (m); a point is free unless strictly inside one.
#[derive(Debug, Clone, Default)]
pub struct PolygonWorld {
    obstacles: Vec<(String, ConvexPolygon)>,
    /// Each obstacle's bounding box `[min x, min y, max x, max y]` (m): a segment apart from it
    /// cannot cross the obstacle; and its tolerances' scale ([`scale_of`]).
    boxes: Vec<([f64; 4], f64)>,
    /// Corners outside these bounds (lower, upper corner) are not nodes of the graph.
    bounds: Option<(Point2<f64>, Point2<f64>)>,
}

/// A node of the visibility graph: its point, and the obstacle and corner it is (if any).
type Corner = (Point2<f64>, Option<(usize, usize)>);

fn turn(o: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

/// Whether the open segment `p q` passes through the interior of `polygon` (Cyrus–Beck
/// clipping against its edges' half-planes; touching an edge or a corner does not count).
pub(crate) fn crosses_interior(polygon: &ConvexPolygon, p: &Point2<f64>, q: &Point2<f64>) -> bool {
    crosses_interior_scaled(polygon, scale_of(polygon), p, q)
}

/// The largest coordinate magnitude of `polygon`'s corners, at least 1 (the tolerances' scale).
fn scale_of(polygon: &ConvexPolygon) -> f64 {
    polygon.vertices().iter().map(|x| x.coords.amax()).fold(1.0, f64::max)
}

/// [`crosses_interior`] with the polygon's [`scale_of`] given.
fn crosses_interior_scaled(
    polygon: &ConvexPolygon,
    scale: f64,
    p: &Point2<f64>,
    q: &Point2<f64>,
) -> bool {
    let v = polygon.vertices();
    if v.len() < 3 {
        return false;
    }
    let scale = scale.max(p.coords.amax()).max(q.coords.amax());
    let tol = 1e-12 * scale * scale;
    // Each edge a → b (counter-clockwise): inside where turn(a, b, x) > 0; along the segment
    // turn(a, b, p + t (q − p)) = α + β t.
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for i in 0..v.len() {
        let (a, b) = (&v[i], &v[(i + 1) % v.len()]);
        let alpha = turn(a, b, p);
        let beta = turn(a, b, q) - alpha;
        if beta.abs() <= tol {
            // Parallel to the edge: inside this half-plane throughout, or never.
            if alpha <= tol {
                return false;
            }
            continue;
        }
        let t = (tol - alpha) / beta;
        if beta > 0.0 {
            t0 = t0.max(t);
        } else {
            t1 = t1.min(t);
        }
        if t0 >= t1 {
            return false;
        }
    }
    true
}

impl PolygonWorld {
    /// An empty world.
    pub fn new() -> Self {
        PolygonWorld::default()
    }

    /// The world with corners outside the rectangle `[lo, hi]` left out of its visibility
    /// graphs (a path then stays inside, when start and goal are).
    pub fn within(mut self, lo: Point2<f64>, hi: Point2<f64>) -> Self {
        self.bounds = Some((lo, hi));
        self
    }

    /// The rectangle set by [`within`](Self::within), as (lower, upper corner) (m), if any.
    pub fn bounds(&self) -> Option<(Point2<f64>, Point2<f64>)> {
        self.bounds
    }

    /// Adds the obstacle `polygon` named `name`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a degenerate polygon (fewer than three corners: it has no
    /// interior to forbid).
    pub fn with_obstacle(
        mut self,
        name: impl Into<String>,
        polygon: ConvexPolygon,
    ) -> Result<Self> {
        let name = name.into();
        if polygon.vertices().len() < 3 {
            return Err(Error::Invalid {
                what: format!("obstacle \"{name}\""),
                reason: format!(
                    "has {} corners; a polygon obstacle needs at least 3",
                    polygon.vertices().len()
                ),
            });
        }
        let v = polygon.vertices();
        let fold = |f: fn(f64, f64) -> f64, start: f64, pick: fn(&Point2<f64>) -> f64| {
            v.iter().map(pick).fold(start, f)
        };
        let bounding = [
            fold(f64::min, f64::INFINITY, |p| p.x),
            fold(f64::min, f64::INFINITY, |p| p.y),
            fold(f64::max, f64::NEG_INFINITY, |p| p.x),
            fold(f64::max, f64::NEG_INFINITY, |p| p.y),
        ];
        self.boxes.push((bounding, scale_of(&polygon)));
        self.obstacles.push((name, polygon));
        Ok(self)
    }

    /// The obstacles, with their names.
    pub fn obstacles(&self) -> &[(String, ConvexPolygon)] {
        &self.obstacles
    }

    /// Whether `p` is strictly inside an obstacle.
    fn inside(&self, p: &Point2<f64>) -> Option<&str> {
        self.obstacles.iter().find(|(_, o)| strictly_inside(o, p)).map(|(n, _)| n.as_str())
    }

    /// Whether the segment `p q` crosses no obstacle's interior.
    pub fn sees(&self, p: &Point2<f64>, q: &Point2<f64>) -> bool {
        let (lo_x, hi_x) = (p.x.min(q.x), p.x.max(q.x));
        let (lo_y, hi_y) = (p.y.min(q.y), p.y.max(q.y));
        !self.obstacles.iter().zip(&self.boxes).any(|((_, o), (b, scale))| {
            // Bounding boxes apart (or only touching): no interior crossed.
            !(hi_x <= b[0] || lo_x >= b[2] || hi_y <= b[1] || lo_y >= b[3])
                && crosses_interior_scaled(o, *scale, p, q)
        })
    }

    /// The visibility graph of `start` and `goal` (nodes 0 and 1), then every corner not
    /// strictly inside another obstacle, joined wherever they see each other; with `tangent`,
    /// only the edges that leave each corner without entering its polygon (the tangent graph).
    pub fn visibility_graph(
        &self,
        start: &Point2<f64>,
        goal: &Point2<f64>,
        tangent: bool,
    ) -> Graph {
        let mut graph = Graph::new(2);
        // (point, the polygon and corner it is, if any)
        let mut nodes: Vec<Corner> = vec![(*start, None), (*goal, None)];
        for (k, (_, o)) in self.obstacles.iter().enumerate() {
            for (c, v) in o.vertices().iter().enumerate() {
                let outside = self
                    .bounds
                    .is_some_and(|(lo, hi)| v.x < lo.x || v.y < lo.y || v.x > hi.x || v.y > hi.y);
                if !outside && self.inside(v).is_none() {
                    nodes.push((*v, Some((k, c))));
                }
            }
        }
        for (p, _) in &nodes {
            graph.add_node(&[p.x, p.y]);
        }
        for i in 0..nodes.len() {
            for j in i + 1..nodes.len() {
                let (p, q) = (&nodes[i].0, &nodes[j].0);
                // The tangent test first: it costs two turns, the sight one a test per obstacle.
                if p == q
                    || (tangent
                        && !(self.tangent_at(nodes[i].1, q) && self.tangent_at(nodes[j].1, p)))
                    || !self.sees(p, q)
                {
                    continue;
                }
                graph.connect(i, j);
            }
        }
        graph
    }

    /// Whether the line from `corner` toward `other` leaves the corner's polygon locally on one
    /// side (both neighbouring corners on the same side of it, or on it).
    fn tangent_at(&self, corner: Option<(usize, usize)>, other: &Point2<f64>) -> bool {
        let Some((k, c)) = corner else { return true };
        let v = self.obstacles[k].1.vertices();
        let n = v.len();
        let (prev, here, next) = (&v[(c + n - 1) % n], &v[c], &v[(c + 1) % n]);
        let (a, b) = (turn(here, other, prev), turn(here, other, next));
        a * b >= 0.0
    }

    /// The shortest path from `start` to `goal` among the obstacles (the exact optimum): A* on
    /// the tangent graph. `None` when the goal cannot be reached.
    ///
    /// # Errors
    /// [`Error::InvalidEndpoint`] for a start or goal strictly inside an obstacle.
    pub fn shortest_path(
        &self,
        start: &Point2<f64>,
        goal: &Point2<f64>,
    ) -> Result<Option<(Vec<Point2<f64>>, Route)>> {
        for (which, p) in [("start", start), ("goal", goal)] {
            if let Some(name) = self.inside(p) {
                return Err(Error::InvalidEndpoint {
                    which,
                    state: vec![p.x, p.y],
                    reason: format!("inside obstacle \"{name}\""),
                });
            }
        }
        // The start is the goal: no motion (the tangent graph joins no point to itself).
        if start == goal {
            let route =
                Route { nodes: vec![0, 1], length: 0.0, turning: 0.0, cost: 0.0, expanded: 0 };
            return Ok(Some((vec![*start, *goal], route)));
        }
        let graph = self.visibility_graph(start, goal, true);
        Ok(graph.astar(0, 1, 0.0, true).map(|route| {
            let points = route
                .nodes
                .iter()
                .map(|&i| Point2::new(graph.state(i)[0], graph.state(i)[1]))
                .collect();
            (points, route)
        }))
    }
}

/// Whether `p` is strictly inside the convex polygon (beyond 1e-12 of its scale from every
/// edge).
fn strictly_inside(polygon: &ConvexPolygon, p: &Point2<f64>) -> bool {
    let v = polygon.vertices();
    if v.len() < 3 {
        return false;
    }
    let scale = v.iter().chain([p]).map(|x| x.coords.amax()).fold(1.0, f64::max);
    let tol = 1e-12 * scale * scale;
    (0..v.len()).all(|i| turn(&v[i], &v[(i + 1) % v.len()], p) > tol)
}

impl StateValidity for PolygonWorld {
    fn is_valid(&self, q: &[f64]) -> bool {
        q.len() == 2 && self.inside(&Point2::new(q[0], q[1])).is_none()
    }

    fn why_invalid(&self, q: &[f64]) -> String {
        match q {
            [x, y] => match self.inside(&Point2::new(*x, *y)) {
                Some(name) => format!("inside obstacle \"{name}\""),
                None => "valid".into(),
            },
            _ => format!("a polygon world's states have 2 coordinates, not {}", q.len()),
        }
    }

    /// Exact: free when the segment crosses no obstacle's interior.
    fn motion_exact(&self, a: &[f64], b: &[f64]) -> Option<bool> {
        match (a, b) {
            ([ax, ay], [bx, by]) => Some(self.sees(&Point2::new(*ax, *ay), &Point2::new(*bx, *by))),
            _ => Some(false),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    fn poly(xy: &[(f64, f64)]) -> ConvexPolygon {
        ConvexPolygon::hull(&xy.iter().map(|&(x, y)| Point2::new(x, y)).collect::<Vec<_>>())
            .unwrap()
    }

    /// The shortest path by brute force: every sequence of distinct corners whose segments are
    /// free, the shortest.
    fn brute_force(world: &PolygonWorld, s: Point2<f64>, g: Point2<f64>) -> f64 {
        let corners: Vec<Point2<f64>> =
            world.obstacles().iter().flat_map(|(_, o)| o.vertices().to_vec()).collect();
        let mut best = f64::INFINITY;
        // Depth-first over sequences (at most 6 corners here).
        let mut stack: Vec<(Vec<usize>, f64)> = vec![(Vec::new(), 0.0)];
        while let Some((seq, len)) = stack.pop() {
            let last = seq.last().map_or(s, |&i| corners[i]);
            if len >= best {
                continue;
            }
            if world.sees(&last, &g) {
                best = best.min(len + (g - last).norm());
            }
            for (i, c) in corners.iter().enumerate() {
                if !seq.contains(&i) && world.sees(&last, c) {
                    let mut next = seq.clone();
                    next.push(i);
                    stack.push((next, len + (c - last).norm()));
                }
            }
        }
        best
    }

    #[test]
    fn the_visibility_graph_gives_the_exact_optimum_on_random_small_worlds() {
        let mut rng = Rng::seed_from_u64(21);
        let (mut detours, mut cases) = (0, 0);
        while cases < 60 {
            let mut world = PolygonWorld::new();
            for k in 0..2 {
                let cx = rng.uniform_range(2.0, 8.0);
                let cy = rng.uniform_range(2.0, 8.0);
                let pts: Vec<(f64, f64)> = (0..3)
                    .map(|_| (cx + rng.uniform_range(-2.0, 2.0), cy + rng.uniform_range(-2.0, 2.0)))
                    .collect();
                let p = poly(&pts);
                if p.vertices().len() == 3 {
                    world = world.with_obstacle(format!("o{k}"), p).unwrap();
                }
            }
            // From the left edge to the right edge, across the obstacles.
            let s = Point2::new(rng.uniform_range(0.0, 1.0), rng.uniform_range(0.0, 10.0));
            let g = Point2::new(rng.uniform_range(9.0, 10.0), rng.uniform_range(0.0, 10.0));
            if !world.is_valid(&[s.x, s.y]) || !world.is_valid(&[g.x, g.y]) {
                continue;
            }
            cases += 1;
            let exact = brute_force(&world, s, g);
            let (path, route) = world.shortest_path(&s, &g).unwrap().unwrap();
            assert!(
                (route.length - exact).abs() < 1e-9,
                "case {cases}: {} vs {exact}",
                route.length
            );
            // The full visibility graph gives the same; every segment of the path is free.
            let full = world.visibility_graph(&s, &g, false).astar(0, 1, 0.0, true).unwrap();
            assert!((full.length - exact).abs() < 1e-9);
            assert!(path.windows(2).all(|w| world.sees(&w[0], &w[1])));
            if exact > (g - s).norm() + 1e-9 {
                detours += 1;
            }
        }
        // Most cases needed a detour round an obstacle (the check is not of straight lines).
        println!("visibility graph: {detours} of 60 optimal paths detour round an obstacle");
        assert!(detours >= 15, "{detours} detours in 60 cases");
    }

    #[test]
    fn the_bounding_box_reject_never_changes_what_a_segment_sees() {
        let mut rng = Rng::seed_from_u64(8);
        let mut world = PolygonWorld::new();
        for k in 0..30 {
            let (cx, cy) = (rng.uniform_range(0.0, 10.0), rng.uniform_range(0.0, 10.0));
            let pts: Vec<(f64, f64)> = (0..4)
                .map(|_| (cx + rng.uniform_range(-1.0, 1.0), cy + rng.uniform_range(-1.0, 1.0)))
                .collect();
            world = world.with_obstacle(format!("o{k}"), poly(&pts)).unwrap();
        }
        // Random segments, and segments between corners (which touch boxes at their edges).
        let corners: Vec<Point2<f64>> =
            world.obstacles().iter().flat_map(|(_, o)| o.vertices().to_vec()).collect();
        let (mut blocked, mut free) = (0, 0);
        for i in 0..4000 {
            let (p, q) = if i % 2 == 0 {
                let mut r =
                    || Point2::new(rng.uniform_range(-1.0, 11.0), rng.uniform_range(-1.0, 11.0));
                (r(), r())
            } else {
                let mut c = || {
                    corners[(rng.uniform_range(0.0, 1.0) * corners.len() as f64) as usize
                        % corners.len()]
                };
                (c(), c())
            };
            let every = !world.obstacles().iter().any(|(_, o)| crosses_interior(o, &p, &q));
            assert_eq!(world.sees(&p, &q), every, "{p} → {q}");
            if every { free += 1 } else { blocked += 1 }
        }
        assert!(blocked > 500 && free > 500, "{blocked} blocked, {free} free");
    }

    #[test]
    fn segments_along_edges_and_through_corners_are_free_and_through_interiors_not() {
        let square = poly(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
        let world = PolygonWorld::new().with_obstacle("square", square).unwrap();
        let p = |x: f64, y: f64| Point2::new(x, y);
        assert!(world.sees(&p(-1.0, 0.0), &p(2.0, 0.0)));
        assert!(!world.sees(&p(-1.0, -1.0), &p(2.0, 2.0)));
        assert!(world.sees(&p(-1.0, 1.0), &p(1.0, -1.0)), "a line touching the corner (0, 0)… ");
        assert!(!world.sees(&p(0.0, 0.0), &p(1.0, 1.0)), "the diagonal");
        assert!(world.sees(&p(0.0, 0.0), &p(1.0, 0.0)));
        assert!(!world.is_valid(&[0.5, 0.5]) && world.is_valid(&[1.0, 0.5]));
        let around = world.shortest_path(&p(-1.0, 0.5), &p(2.0, 0.5)).unwrap().unwrap().1;
        assert!(
            (around.length - (2.0 * (1.0f64 + 0.25).sqrt() + 1.0)).abs() < 1e-12,
            "{}",
            around.length
        );
        assert!(world.shortest_path(&p(0.5, 0.5), &p(2.0, 0.5)).is_err());
        // The start is the goal, at a corner too: a path of no length, not a detour.
        for q in [p(2.0, 0.5), p(1.0, 1.0)] {
            let (path, route) = world.shortest_path(&q, &q).unwrap().unwrap();
            assert_eq!((path, route.length), (vec![q, q], 0.0));
        }
        assert!(PolygonWorld::new().with_obstacle("seg", poly(&[(0.0, 0.0), (1.0, 0.0)])).is_err());
    }
}
