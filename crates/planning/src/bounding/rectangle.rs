//! The minimum-area enclosing rectangle of a convex polygon, by rotating calipers.

use linkwork_geometry::nalgebra::{Point2, Vector2};

use crate::polygon::ConvexPolygon;

/// A closed rectangle in the plane (m): its centre, the direction `angle` (rad, from the x
/// axis, counter-clockwise) of its first side and its half extents along that side and the
/// side perpendicular to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rectangle {
    /// The centre (m).
    pub centre: Point2<f64>,
    /// The direction of the first side (rad).
    pub angle: f64,
    /// Half the lengths of the first and the second side (m).
    pub half_extents: Vector2<f64>,
}

impl Rectangle {
    /// The area (m²).
    pub fn area(&self) -> f64 {
        4.0 * self.half_extents.x * self.half_extents.y
    }

    /// The unit vectors along the first and the second side.
    pub fn axes(&self) -> (Vector2<f64>, Vector2<f64>) {
        let (s, c) = self.angle.sin_cos();
        (Vector2::new(c, s), Vector2::new(-s, c))
    }

    /// The four corners, counter-clockwise.
    pub fn corners(&self) -> [Point2<f64>; 4] {
        let (u, w) = self.axes();
        let (a, b) = (u * self.half_extents.x, w * self.half_extents.y);
        [self.centre - a - b, self.centre + a - b, self.centre + a + b, self.centre - a + b]
    }

    /// Whether `p` is inside or on the boundary, to 1e-12 of the rectangle's size.
    pub fn contains(&self, p: &Point2<f64>) -> bool {
        let (u, w) = self.axes();
        let d = p - self.centre;
        let tol = 1e-12 * (1.0 + self.half_extents.amax() + self.centre.coords.amax());
        d.dot(&u).abs() <= self.half_extents.x + tol && d.dot(&w).abs() <= self.half_extents.y + tol
    }
}

/// The rectangle of least area holding `polygon` (exact optimum): one of its sides lies along
/// an edge of the polygon (Freeman and Shapira 1975), and rotating calipers visit every edge
/// with the three extreme vertices (farthest along the edge, farthest from it, farthest back)
/// advancing monotonically round the polygon — O(n) in all. Of equal areas the first edge (from
/// the lowest vertex) wins. A segment gives a rectangle of width 0 along it, a point a point.
pub fn min_area_rectangle(polygon: &ConvexPolygon) -> Rectangle {
    let v = polygon.vertices();
    let n = v.len();
    let Some(&first) = v.first() else {
        return Rectangle { centre: Point2::origin(), angle: 0.0, half_extents: Vector2::zeros() };
    };
    if n < 3 {
        let last = v[n - 1];
        let d = last - first;
        let angle = if n == 2 { d.y.atan2(d.x) } else { 0.0 };
        return Rectangle {
            centre: Point2::from((first.coords + last.coords) * 0.5),
            angle,
            half_extents: Vector2::new(d.norm() * 0.5, 0.0),
        };
    }
    let dir = |i: usize| (v[(i + 1) % n] - v[i]).normalize();
    let perp = |u: &Vector2<f64>| Vector2::new(-u.y, u.x);
    // The extreme vertices of edge 0, by a full scan; later edges advance them.
    let u0 = dir(0);
    let arg = |key: &dyn Fn(&Point2<f64>) -> f64| {
        (0..n).fold(0, |best, k| if key(&v[k]) > key(&v[best]) { k } else { best })
    };
    let (mut far, mut top, mut back) = (
        arg(&|p| p.coords.dot(&u0)),
        arg(&|p| p.coords.dot(&perp(&u0))),
        arg(&|p| -p.coords.dot(&u0)),
    );
    let mut best: Option<(f64, Rectangle)> = None;
    for i in 0..n {
        let u = dir(i);
        let w = perp(&u);
        // Advance each caliper while the next vertex is farther in its direction.
        let advance = |mut k: usize, key: &dyn Fn(&Point2<f64>) -> f64| {
            for _ in 0..n {
                if key(&v[(k + 1) % n]) > key(&v[k]) {
                    k = (k + 1) % n;
                } else {
                    break;
                }
            }
            k
        };
        far = advance(far, &|p| p.coords.dot(&u));
        top = advance(top, &|p| p.coords.dot(&w));
        back = advance(back, &|p| -p.coords.dot(&u));
        let (u_hi, u_lo) = (v[far].coords.dot(&u), v[back].coords.dot(&u));
        let (w_lo, w_hi) = (v[i].coords.dot(&w), v[top].coords.dot(&w));
        let area = (u_hi - u_lo) * (w_hi - w_lo);
        if best.as_ref().is_none_or(|(a, _)| area < *a) {
            let centre = Point2::from(u * (0.5 * (u_hi + u_lo)) + w * (0.5 * (w_hi + w_lo)));
            let rect = Rectangle {
                centre,
                angle: u.y.atan2(u.x),
                half_extents: Vector2::new(0.5 * (u_hi - u_lo), 0.5 * (w_hi - w_lo)),
            };
            best = Some((area, rect));
        }
    }
    best.map_or(Rectangle { centre: first, angle: 0.0, half_extents: Vector2::zeros() }, |(_, r)| r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    /// The area of the polygon's bounding rectangle with first side at `angle`.
    fn area_at(p: &ConvexPolygon, angle: f64) -> f64 {
        let (s, c) = angle.sin_cos();
        let span = |d: Vector2<f64>| {
            p.vertices()
                .iter()
                .map(|q| q.coords.dot(&d))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x), h.max(x)))
        };
        let ((a0, a1), (b0, b1)) = (span(Vector2::new(c, s)), span(Vector2::new(-s, c)));
        (a1 - a0) * (b1 - b0)
    }

    #[test]
    fn calipers_match_a_brute_force_over_ten_thousand_angles() {
        let mut rng = Rng::seed_from_u64(13);
        let mut worst_gap: f64 = 0.0;
        for case in 0..100 {
            let k = 3 + (rng.next_u64() % 30) as usize;
            let pts: Vec<Point2<f64>> = (0..k)
                .map(|_| Point2::new(rng.uniform_range(-2.0, 3.0), rng.uniform_range(-1.0, 1.0)))
                .collect();
            let poly = ConvexPolygon::hull(&pts).unwrap();
            let rect = min_area_rectangle(&poly);
            assert!(poly.vertices().iter().all(|p| rect.contains(p)), "case {case}");
            assert!((rect.area() - area_at(&poly, rect.angle)).abs() < 1e-12);
            // Brute force: 10 000 angles over a quarter turn (a rectangle repeats after it).
            let steps = 10_000;
            let h = core::f64::consts::FRAC_PI_2 / steps as f64;
            let (mut best, mut at) = (f64::INFINITY, 0.0);
            for s in 0..steps {
                let a = area_at(&poly, s as f64 * h);
                if a < best {
                    (best, at) = (a, s as f64 * h);
                }
            }
            assert!(rect.area() <= best + 1e-12, "case {case}: {} > {best}", rect.area());
            // Refine the best grid angle (golden section on its bracket) to pin the optimum.
            let (mut lo, mut hi) = (at - h, at + h);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..80 {
                let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
                if area_at(&poly, x1) < area_at(&poly, x2) { hi = x2 } else { lo = x1 }
            }
            let refined = area_at(&poly, 0.5 * (lo + hi)).min(best);
            assert!(rect.area() <= refined + 1e-12, "case {case}");
            assert!(refined - rect.area() < 1e-6, "case {case}: {} vs {refined}", rect.area());
            worst_gap = worst_gap.max(best - rect.area());
        }
        // The grid alone is measurably worse somewhere (the optimum sits at a kink).
        assert!(worst_gap > 1e-9, "{worst_gap}");
    }

    #[test]
    fn known_rectangles_and_degenerate_polygons() {
        // A rhombus of diagonals 4 and 2 (area 4, side √5): the edge-aligned box is
        // (8/√5) · (4/√5) = 6.4, below the axis-aligned 4 · 2 = 8.
        let d = [(2.0, 0.0), (0.0, 1.0), (-2.0, 0.0), (0.0, -1.0)];
        let poly =
            ConvexPolygon::hull(&d.iter().map(|&(x, y)| Point2::new(x, y)).collect::<Vec<_>>())
                .unwrap();
        let r = min_area_rectangle(&poly);
        assert!((r.area() - 6.4).abs() < 1e-12, "{}", r.area());
        // A rotated rectangle comes back.
        let rect = ConvexPolygon::rectangle(Point2::new(0.0, 0.0), Point2::new(3.0, 1.0))
            .unwrap()
            .rotated(0.3);
        let r = min_area_rectangle(&rect);
        assert!((r.area() - 3.0).abs() < 1e-12);
        let mut h = [r.half_extents.x, r.half_extents.y];
        h.sort_by(f64::total_cmp);
        assert!((h[0] - 0.5).abs() < 1e-12 && (h[1] - 1.5).abs() < 1e-12);
        // A segment and a point.
        let seg = ConvexPolygon::hull(&[Point2::new(0.0, 0.0), Point2::new(3.0, 4.0)]).unwrap();
        let r = min_area_rectangle(&seg);
        assert_eq!((r.area(), r.half_extents.x), (0.0, 2.5));
        assert!(r.contains(&Point2::new(1.5, 2.0)) && r.contains(&Point2::new(3.0, 4.0)));
        let pt = ConvexPolygon::hull(&[Point2::new(1.0, 1.0)]).unwrap();
        assert_eq!(min_area_rectangle(&pt).centre, Point2::new(1.0, 1.0));
    }
}
