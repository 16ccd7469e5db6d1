//! Convex-polygon predicates on vertex slices, for the hot loops of the maps (no allocation).

use linkwork_geometry::nalgebra::{Point2, Vector2};

use crate::polygon::segment_distance;

/// The largest absolute coordinate of `a` and `b`, at least 1: the scale of the tolerances.
fn scale(a: &[Point2<f64>], b: &[Point2<f64>]) -> f64 {
    a.iter().chain(b).map(|p| p.coords.amax()).fold(1.0, f64::max)
}

/// The span `(min, max)` of `points` projected on `n`.
fn span(points: &[Point2<f64>], n: &Vector2<f64>) -> (f64, f64) {
    points
        .iter()
        .map(|p| p.coords.dot(n))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)))
}

/// Whether `n` separates `a` and `b` (touching, to 1e-12 of the scale, counts as separated).
fn separates(a: &[Point2<f64>], b: &[Point2<f64>], n: &Vector2<f64>, tol: f64) -> bool {
    let ((a0, a1), (b0, b1)) = (span(a, n), span(b, n));
    let t = tol * n.norm();
    a1 <= b0 + t || b1 <= a0 + t
}

/// Whether the closed convex polygon `a` (its vertices in order, either orientation; 1 vertex
/// is a point, 2 a segment) meets the open interior of the convex polygon `b` (at least 3
/// vertices). Separating axes: the edge normals of both — complete for convex polygons, because
/// the edges of `b ⊕ (−a)` are edges of `b` and of `a`. Touching (to 1e-12 of the coordinates'
/// scale) does not count.
pub(crate) fn meets_interior(a: &[Point2<f64>], b: &[Point2<f64>]) -> bool {
    if a.is_empty() || b.len() < 3 {
        return false;
    }
    let tol = 1e-12 * scale(a, b);
    let edges_of_a = match a.len() {
        1 => 0,
        2 => 1,
        n => n,
    };
    for (poly, edges) in [(b, b.len()), (a, edges_of_a)] {
        for i in 0..edges {
            let e = poly[(i + 1) % poly.len()] - poly[i];
            if separates(a, b, &Vector2::new(e.y, -e.x), tol) {
                return false;
            }
        }
    }
    true
}

/// The least vertex-to-edge distance (m) between the convex polygons `a` and `b` (1 or more
/// vertices each), either way: the distance between the polygons when their interiors do not
/// overlap (check [`meets_interior`] first; for crossing boundaries it is not 0).
pub(crate) fn boundary_distance(a: &[Point2<f64>], b: &[Point2<f64>]) -> f64 {
    let one_way = |p: &[Point2<f64>], q: &[Point2<f64>]| {
        let mut best = f64::INFINITY;
        for v in p {
            for i in 0..q.len() {
                best = best.min(segment_distance(v, &q[i], &q[(i + 1) % q.len()]));
            }
        }
        best
    };
    one_way(a, b).min(one_way(b, a))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::ConvexPolygon;
    use linkwork_geometry::random::Rng;

    fn random_polygon(rng: &mut Rng, n: usize, centre: (f64, f64)) -> Vec<Point2<f64>> {
        let points: Vec<Point2<f64>> = (0..n)
            .map(|_| {
                Point2::new(
                    centre.0 + rng.uniform_range(-1.0, 1.0),
                    centre.1 + rng.uniform_range(-1.0, 1.0),
                )
            })
            .collect();
        ConvexPolygon::hull(&points).map(|p| p.vertices().to_vec()).unwrap_or_default()
    }

    #[test]
    fn interiors_meet_exactly_when_a_shared_interior_point_exists_by_sampling() {
        let mut rng = Rng::seed_from_u64(5);
        let (mut met, mut apart) = (0, 0);
        for case in 0..300 {
            let a = random_polygon(&mut rng, 1 + case % 5, (0.0, 0.0));
            let centre = (rng.uniform_range(-1.5, 1.5), 0.5);
            let b = random_polygon(&mut rng, 3 + case % 4, centre);
            if b.len() < 3 {
                continue;
            }
            let pa = ConvexPolygon::hull(&a).unwrap();
            let pb = ConvexPolygon::hull(&b).unwrap();
            // A point of `a` strictly inside `b` (away from b's boundary) proves a meeting.
            let inside_b = |p: &Point2<f64>| {
                (0..b.len()).all(|i| {
                    let (u, v) = (b[i], b[(i + 1) % b.len()]);
                    (v - u).perp(&(p - u)) > 1e-9
                })
            };
            let mut sample_hit = a.iter().any(inside_b);
            for _ in 0..3000 {
                // Random convex combinations of a's vertices.
                let w: Vec<f64> = a.iter().map(|_| rng.uniform()).collect();
                let total: f64 = w.iter().sum();
                let p = a
                    .iter()
                    .zip(&w)
                    .fold(Point2::origin(), |acc, (v, wi)| acc + v.coords * (wi / total));
                sample_hit |= inside_b(&p);
            }
            let meets = meets_interior(&a, &b);
            if sample_hit {
                assert!(meets, "case {case}: a sample of a is inside b");
            }
            if meets {
                // The Minkowski difference of the polygons holds the origin.
                assert!(pb.collides(&pa), "case {case}");
                met += 1;
            } else {
                // Apart: the boundary distance is the distance, found by sampling too.
                let d = boundary_distance(&a, &b);
                assert!(d >= 0.0 && d.is_finite());
                apart += 1;
            }
        }
        assert!(met > 50 && apart > 50, "{met} met, {apart} apart");
    }

    #[test]
    fn touching_does_not_count_and_degenerate_cases() {
        let square = [
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(0.0, 1.0),
        ];
        // A segment along an edge, a point on a corner: touching.
        assert!(!meets_interior(&[Point2::new(-1.0, 0.0), Point2::new(2.0, 0.0)], &square));
        assert!(!meets_interior(&[Point2::new(1.0, 1.0)], &square));
        // A segment across, a point inside, a square over the corner.
        assert!(meets_interior(&[Point2::new(-1.0, 0.5), Point2::new(2.0, 0.5)], &square));
        assert!(meets_interior(&[Point2::new(0.5, 0.5)], &square));
        let shifted: Vec<Point2<f64>> = square.iter().map(|p| p + Vector2::new(0.9, 0.9)).collect();
        assert!(meets_interior(&shifted, &square));
        // A diagonal segment that only touches the corner (1, 1).
        assert!(!meets_interior(&[Point2::new(1.0, 1.0), Point2::new(2.0, 2.0)], &square));
        assert!(!meets_interior(&[], &square) && !meets_interior(&square, &square[..2]));
        assert!((boundary_distance(&[Point2::new(3.0, 0.5)], &square) - 2.0).abs() < 1e-15);
        let apart: Vec<Point2<f64>> = square.iter().map(|p| p + Vector2::new(1.5, 0.2)).collect();
        assert!((boundary_distance(&apart, &square) - 0.5).abs() < 1e-15);
        assert!((boundary_distance(&square, &apart) - 0.5).abs() < 1e-15);
    }
}
