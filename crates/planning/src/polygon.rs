//! Convex polygons in the plane (lectures 10 and 11): convex hulls, Minkowski sums and
//! differences, C-obstacles of a translating convex robot, and collision as "the Minkowski
//! difference contains the origin".
//!
//! Vertices are counter-clockwise, starting at the lowest vertex (smallest y, then smallest x),
//! without repeated or collinear vertices — the order in which the course notes list
//! `conv{A ⊕ B} = {(−3,1), (1,1), (1,3), (−1,4), (−3,4)}`. Every polygon is a closed set: its
//! boundary belongs to it.

use linkwork_geometry::nalgebra::{Point2, Vector2};

use crate::error::{Result, check_finite};

/// `(a − o) × (b − o)`: positive when `o → a → b` turns left.
fn turn(o: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>) -> f64 {
    cross(&(a - o), &(b - o))
}

/// The z component of `u × v`.
fn cross(u: &Vector2<f64>, v: &Vector2<f64>) -> f64 {
    u.x * v.y - u.y * v.x
}

/// The convex hull of `points` (any order, duplicates allowed): counter-clockwise from the
/// lowest vertex, collinear and repeated points dropped (Andrew's monotone chain,
/// O(n log n)). One point gives itself, collinear points their two extremes, none nothing.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) for a coordinate that is NaN or infinite.
pub fn convex_hull(points: &[Point2<f64>]) -> Result<Vec<Point2<f64>>> {
    for (i, p) in points.iter().enumerate() {
        check_finite(&format!("points[{i}]"), p.coords.as_slice())?;
    }
    let mut sorted: Vec<Point2<f64>> = points.to_vec();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    sorted.dedup();
    if sorted.len() < 3 {
        return Ok(start_at_lowest(sorted));
    }
    // Lower hull left to right, then upper hull right to left; a point that does not turn
    // strictly left is dropped (collinear points too).
    let mut hull: Vec<Point2<f64>> = Vec::with_capacity(2 * sorted.len());
    for pass in 0..2 {
        let floor = hull.len();
        let iter: Box<dyn Iterator<Item = &Point2<f64>>> =
            if pass == 0 { Box::new(sorted.iter()) } else { Box::new(sorted.iter().rev()) };
        for p in iter {
            while hull.len() >= floor + 2
                && turn(&hull[hull.len() - 2], &hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(*p);
        }
        // The last point of a chain is the first of the next.
        hull.pop();
    }
    Ok(start_at_lowest(hull))
}

/// `vertices` rotated to start at the lowest (then leftmost) one.
fn start_at_lowest(mut vertices: Vec<Point2<f64>>) -> Vec<Point2<f64>> {
    if let Some(k) = (0..vertices.len()).min_by(|&i, &j| {
        vertices[i].y.total_cmp(&vertices[j].y).then(vertices[i].x.total_cmp(&vertices[j].x))
    }) {
        vertices.rotate_left(k);
    }
    vertices
}

/// Every sum `a + b` of a vertex of `a` and one of `b`, in the order of the course notes
/// (`a` outer, `b` inner): the point set whose convex hull is the Minkowski sum.
pub fn pairwise_sums(a: &[Point2<f64>], b: &[Point2<f64>]) -> Vec<Point2<f64>> {
    a.iter().flat_map(|p| b.iter().map(move |q| p + q.coords)).collect()
}

/// A convex polygon (m, in the plane's frame): counter-clockwise vertices from the lowest one,
/// no collinear or repeated vertex. May be degenerate: a segment (2 vertices) or a point (1).
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPolygon {
    vertices: Vec<Point2<f64>>,
}

impl ConvexPolygon {
    /// The convex hull of `points` (see [`convex_hull`]).
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) for a non-finite coordinate;
    /// [`Error::Invalid`](crate::Error::Invalid) for no points.
    pub fn hull(points: &[Point2<f64>]) -> Result<Self> {
        let vertices = convex_hull(points)?;
        if vertices.is_empty() {
            return Err(crate::Error::Invalid {
                what: "polygon".into(),
                reason: "needs at least one point".into(),
            });
        }
        Ok(ConvexPolygon { vertices })
    }

    /// The axis-aligned rectangle `[lo, hi]` (m).
    ///
    /// # Errors
    /// As [`hull`](Self::hull).
    pub fn rectangle(lo: Point2<f64>, hi: Point2<f64>) -> Result<Self> {
        Self::hull(&[lo, Point2::new(hi.x, lo.y), hi, Point2::new(lo.x, hi.y)])
    }

    /// The vertices: counter-clockwise from the lowest.
    pub fn vertices(&self) -> &[Point2<f64>] {
        &self.vertices
    }

    /// The area (m²; 0 for a segment or a point).
    pub fn area(&self) -> f64 {
        let v = &self.vertices;
        (0..v.len()).map(|i| cross(&v[i].coords, &v[(i + 1) % v.len()].coords)).sum::<f64>() / 2.0
    }

    /// The polygon mirrored through the origin, `−P = {−p | p ∈ P}`.
    pub fn negated(&self) -> Self {
        let points: Vec<Point2<f64>> =
            self.vertices.iter().map(|p| Point2::from(-p.coords)).collect();
        ConvexPolygon { vertices: start_at_lowest(points) }
    }

    /// The polygon moved by `offset` (m).
    pub fn translated(&self, offset: &Vector2<f64>) -> Self {
        ConvexPolygon { vertices: self.vertices.iter().map(|p| p + offset).collect() }
    }

    /// The polygon turned by `angle` (rad, counter-clockwise) about the origin.
    pub fn rotated(&self, angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        let points: Vec<Point2<f64>> = self
            .vertices
            .iter()
            .map(|p| Point2::new(c * p.x - s * p.y, s * p.x + c * p.y))
            .collect();
        ConvexPolygon { vertices: start_at_lowest(points) }
    }

    /// Whether `p` is inside or on the boundary, to a tolerance of 1e-12 of the polygon's
    /// extent.
    pub fn contains(&self, p: &Point2<f64>) -> bool {
        let v = &self.vertices;
        let scale = v.iter().chain(std::iter::once(p)).map(|q| q.coords.amax()).fold(1.0, f64::max);
        let tol = 1e-12 * scale;
        match v.len() {
            0 => false,
            1 => (p - v[0]).norm() <= tol,
            2 => segment_distance(p, &v[0], &v[1]) <= tol,
            n => (0..n).all(|i| {
                let (a, b) = (&v[i], &v[(i + 1) % n]);
                // The signed distance of p to the edge's line, inside positive.
                turn(a, b, p) >= -tol * (b - a).norm()
            }),
        }
    }

    /// The Minkowski sum `A ⊕ B = {a + b | a ∈ A, b ∈ B}`: the edges of both merged by angle,
    /// O(n + m).
    pub fn minkowski_sum(&self, other: &ConvexPolygon) -> ConvexPolygon {
        let (a, b) = (&self.vertices, &other.vertices);
        let (n, m) = (a.len(), b.len());
        let mut out = Vec::with_capacity(n + m);
        let (mut i, mut j) = (0, 0);
        while i < n || j < m {
            out.push(a[i % n] + b[j % m].coords);
            let ea = a[(i + 1) % n] - a[i % n];
            let eb = b[(j + 1) % m] - b[j % m];
            let c = cross(&ea, &eb);
            if j >= m || (i < n && c > 0.0) {
                i += 1;
            } else if i >= n || c < 0.0 {
                j += 1;
            } else {
                i += 1;
                j += 1;
            }
        }
        // Parallel edges leave collinear vertices: the hull drops them (the points are finite).
        ConvexPolygon { vertices: convex_hull(&out).unwrap_or(out) }
    }

    /// The Minkowski difference as the notes define it, `A ⊖ B = {a − b | a ∈ A, b ∈ B} =
    /// A ⊕ (−B)`.
    pub fn minkowski_difference(&self, other: &ConvexPolygon) -> ConvexPolygon {
        self.minkowski_sum(&other.negated())
    }

    /// Whether `self` and `other` overlap (touching counts): their Minkowski difference
    /// contains the origin.
    pub fn collides(&self, other: &ConvexPolygon) -> bool {
        self.minkowski_difference(other).contains(&Point2::origin())
    }

    /// The C-obstacle of this obstacle for a disc robot of radius `radius` (m) whose reference
    /// point is its centre (lecture 11: the obstacle "expanded" by the radius): the Minkowski sum
    /// with a regular `sides`-gon circumscribing the disc (≥ 3 sides), so it contains the exact
    /// rounded dilation and exceeds it by at most `radius · (1/cos(π/sides) − 1)`.
    ///
    /// # Errors
    /// [`Error::Invalid`](crate::Error::Invalid) for a radius that is negative or not finite,
    /// or fewer than 3 sides.
    pub fn dilated(&self, radius: f64, sides: usize) -> Result<ConvexPolygon> {
        if !(radius.is_finite() && radius >= 0.0) || sides < 3 {
            return Err(crate::Error::Invalid {
                what: "dilation".into(),
                reason: format!(
                    "needs a finite radius ≥ 0 and at least 3 sides, got {radius} and {sides}"
                ),
            });
        }
        let n = sides as f64;
        let outer = radius / (core::f64::consts::PI / n).cos();
        let disc: Vec<Point2<f64>> = (0..sides)
            .map(|k| {
                let a = (2.0 * k as f64 + 1.0) * core::f64::consts::PI / n;
                Point2::new(outer * a.cos(), outer * a.sin())
            })
            .collect();
        Ok(self.minkowski_sum(&ConvexPolygon::hull(&disc)?))
    }

    /// The C-obstacle of this obstacle for a robot that translates, `robot` given at its
    /// reference configuration (its reference point at the origin): `C_O(H) = H ⊖ O`, the set of
    /// reference-point positions at which the robot touches the obstacle.
    pub fn c_obstacle(&self, robot: &ConvexPolygon) -> ConvexPolygon {
        self.minkowski_difference(robot)
    }
}

/// The distance from `p` to the segment `a b` (m).
pub(crate) fn segment_distance(p: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 { ((p - a).dot(&ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + ab * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    fn pts(xy: &[(f64, f64)]) -> Vec<Point2<f64>> {
        xy.iter().map(|&(x, y)| Point2::new(x, y)).collect()
    }

    /// The course notes' example (lecture 11): A a square, B a triangle.
    fn notes_a_b() -> (Vec<Point2<f64>>, Vec<Point2<f64>>) {
        (
            pts(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]),
            pts(&[(-1.0, 1.0), (-3.0, 2.0), (-3.0, 1.0)]),
        )
    }

    #[test]
    fn the_notes_minkowski_sum_and_difference_exactly() {
        let (a, b) = notes_a_b();
        // The notes' 12 pairwise sums, in their order.
        let sums = pairwise_sums(&a, &b);
        let notes = pts(&[
            (-1.0, 1.0),
            (-3.0, 2.0),
            (-3.0, 1.0),
            (1.0, 1.0),
            (-1.0, 2.0),
            (-1.0, 1.0),
            (1.0, 3.0),
            (-1.0, 4.0),
            (-1.0, 3.0),
            (-1.0, 3.0),
            (-3.0, 4.0),
            (-3.0, 3.0),
        ]);
        assert_eq!(sums, notes);
        let expected = pts(&[(-3.0, 1.0), (1.0, 1.0), (1.0, 3.0), (-1.0, 4.0), (-3.0, 4.0)]);
        assert_eq!(convex_hull(&sums).unwrap(), expected);
        let (pa, pb) = (ConvexPolygon::hull(&a).unwrap(), ConvexPolygon::hull(&b).unwrap());
        assert_eq!(pa.minkowski_sum(&pb).vertices(), expected.as_slice());
        // A ⊖ B: the notes list {(1,−1), (3,−2), (5,−2), (5,1), (1,1)}, starting elsewhere.
        let difference = pa.minkowski_difference(&pb);
        let expected = pts(&[(3.0, -2.0), (5.0, -2.0), (5.0, 1.0), (1.0, 1.0), (1.0, -1.0)]);
        assert_eq!(difference.vertices(), expected.as_slice());
        // The square and the triangle are apart: the difference misses the origin.
        assert!(!pa.collides(&pb));
        assert!(!difference.contains(&Point2::origin()));
    }

    #[test]
    fn minkowski_sums_equal_the_hull_of_pairwise_sums_on_random_polygons() {
        let mut rng = Rng::seed_from_u64(11);
        for case in 0..200 {
            let n = 1 + (rng.next_u64() % 9) as usize;
            let m = 1 + (rng.next_u64() % 9) as usize;
            let a: Vec<Point2<f64>> = (0..n)
                .map(|_| Point2::new(rng.uniform_range(-3.0, 3.0), rng.uniform_range(-3.0, 3.0)))
                .collect();
            let b: Vec<Point2<f64>> = (0..m)
                .map(|_| Point2::new(rng.uniform_range(-2.0, 4.0), rng.uniform_range(-1.0, 1.0)))
                .collect();
            let (pa, pb) = (ConvexPolygon::hull(&a).unwrap(), ConvexPolygon::hull(&b).unwrap());
            let merged = pa.minkowski_sum(&pb);
            let brute = convex_hull(&pairwise_sums(pa.vertices(), pb.vertices())).unwrap();
            assert_eq!(merged.vertices().len(), brute.len(), "case {case}");
            for (p, q) in merged.vertices().iter().zip(&brute) {
                assert!((p - q).norm() < 1e-12, "case {case}: {p} vs {q}");
            }
            // Areas: |A ⊕ B| ≥ |A| + |B| (Brunn–Minkowski in the plane).
            assert!(merged.area() >= pa.area() + pb.area() - 1e-12, "case {case}");
        }
    }

    #[test]
    fn collision_is_the_origin_in_the_difference_and_agrees_with_sampling() {
        let mut rng = Rng::seed_from_u64(3);
        let (mut hits, mut misses) = (0, 0);
        for case in 0..300 {
            let a = ConvexPolygon::hull(
                &(0..5)
                    .map(|_| Point2::new(rng.uniform_range(0.0, 2.0), rng.uniform_range(0.0, 2.0)))
                    .collect::<Vec<_>>(),
            )
            .unwrap();
            let offset = Vector2::new(rng.uniform_range(-2.0, 2.0), rng.uniform_range(-2.0, 2.0));
            let b = ConvexPolygon::hull(
                &(0..4)
                    .map(|_| Point2::new(rng.uniform_range(0.0, 1.5), rng.uniform_range(0.0, 1.5)))
                    .collect::<Vec<_>>(),
            )
            .unwrap()
            .translated(&offset);
            // A shared point found by sampling proves a collision; the test says so too.
            let shared = (0..4000).any(|_| {
                let p = Point2::new(rng.uniform_range(-3.0, 4.0), rng.uniform_range(-3.0, 4.0));
                a.contains(&p) && b.contains(&p)
            });
            let collides = a.collides(&b);
            if shared {
                assert!(collides, "case {case}: a shared point, but no collision");
            }
            // Apart: a separating axis among the edge normals of either.
            let separated = [&a, &b].iter().any(|poly| {
                let v = poly.vertices();
                (0..v.len()).any(|i| {
                    let e = v[(i + 1) % v.len()] - v[i];
                    let normal = Vector2::new(e.y, -e.x);
                    let span = |p: &ConvexPolygon| {
                        p.vertices()
                            .iter()
                            .map(|q| q.coords.dot(&normal))
                            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                                (lo.min(x), hi.max(x))
                            })
                    };
                    let ((a0, a1), (b0, b1)) = (span(&a), span(&b));
                    a1 < b0 - 1e-9 || b1 < a0 - 1e-9
                })
            });
            assert_eq!(collides, !separated, "case {case}");
            if collides { hits += 1 } else { misses += 1 }
        }
        // Both outcomes occur (the comparison is not vacuous).
        assert!(hits > 30 && misses > 30, "{hits} hits, {misses} misses");
    }

    #[test]
    fn a_disc_robots_c_obstacle_is_the_dilation_within_its_bound() {
        let square =
            ConvexPolygon::rectangle(Point2::new(0.0, 0.0), Point2::new(2.0, 1.0)).unwrap();
        let (r, sides) = (0.5, 32);
        let c = square.dilated(r, sides).unwrap();
        let excess = r * (1.0 / (core::f64::consts::PI / sides as f64).cos() - 1.0);
        // Every corner of the C-obstacle is between r and r + excess from the square.
        let distance_to_square = |p: &Point2<f64>| {
            let v = square.vertices();
            (0..4)
                .map(|i| segment_distance(p, &v[i], &v[(i + 1) % 4]))
                .fold(f64::INFINITY, f64::min)
        };
        for p in c.vertices() {
            let d = distance_to_square(p);
            assert!(d >= r - 1e-12 && d <= r + excess + 1e-12, "{p}: {d}");
        }
        // The disc at a C-free point clears the square; inside the C-obstacle (by more than the
        // excess) it would touch it.
        assert!(
            !c.contains(&Point2::new(2.6, 0.5)) && distance_to_square(&Point2::new(2.6, 0.5)) > r
        );
        assert!(c.contains(&Point2::new(2.45, 0.5)));
        assert!((c.area() - (2.0 + 2.0 * r * 3.0 + core::f64::consts::PI * r * r)).abs() < 0.01);
        assert!(square.dilated(-1.0, 8).is_err() && square.dilated(1.0, 2).is_err());
    }

    #[test]
    fn degenerate_hulls_and_bad_points() {
        assert!(convex_hull(&[]).unwrap().is_empty());
        assert_eq!(convex_hull(&pts(&[(1.0, 2.0), (1.0, 2.0)])).unwrap(), pts(&[(1.0, 2.0)]));
        assert_eq!(
            convex_hull(&pts(&[(0.0, 0.0), (2.0, 2.0), (1.0, 1.0), (3.0, 3.0)])).unwrap(),
            pts(&[(0.0, 0.0), (3.0, 3.0)])
        );
        assert!(matches!(
            convex_hull(&pts(&[(0.0, 0.0), (f64::NAN, 1.0)])),
            Err(crate::Error::NotFinite { ref what, .. }) if what == "points[1][0]"
        ));
        assert!(ConvexPolygon::hull(&[]).is_err());
        // A disc robot's C-obstacle is the dilation: a point robot gives the obstacle back.
        let square =
            ConvexPolygon::rectangle(Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)).unwrap();
        let point = ConvexPolygon::hull(&pts(&[(0.0, 0.0)])).unwrap();
        assert_eq!(square.c_obstacle(&point), square);
        assert!((square.rotated(core::f64::consts::FRAC_PI_2).area() - 1.0).abs() < 1e-15);
    }
}
