//! Sweeps (lecture 10, "sweep representation": a 2-D shape moved along an extrusion path): the
//! simple polygon [`Profile`] that is swept, its exact signed distance in the plane, its area and
//! the first moment that Pappus' rule turns into the volume of a solid of revolution.

use linkwork_geometry::nalgebra::{Point2, Vector2};

use crate::error::{Error, Result, check_finite};
use crate::polygon::ConvexPolygon;

/// The most vertices a [`Profile`] may have (its simplicity check is quadratic).
pub const MAX_PROFILE_VERTICES: usize = 4096;

/// A simple polygon in the plane (m): at least three vertices, counter-clockwise (a clockwise
/// input is reversed), no two edges meeting except neighbours at their shared vertex, a
/// non-zero area. A closed set: its boundary belongs to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    vertices: Vec<Point2<f64>>,
}

fn invalid(reason: String) -> Error {
    Error::Invalid { what: "profile".into(), reason }
}

/// `(a − o) × (b − o)`.
fn turn(o: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>) -> f64 {
    let (u, v) = (a - o, b - o);
    u.x * v.y - u.y * v.x
}

/// Whether the closed segments `a b` and `c d` share a point (exact orientation signs).
fn segments_meet(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>, d: &Point2<f64>) -> bool {
    let on = |p: &Point2<f64>, q: &Point2<f64>, r: &Point2<f64>| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    let (d1, d2, d3, d4) = (turn(c, d, a), turn(c, d, b), turn(a, b, c), turn(a, b, d));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on(c, d, a))
        || (d2 == 0.0 && on(c, d, b))
        || (d3 == 0.0 && on(a, b, c))
        || (d4 == 0.0 && on(a, b, d))
}

impl Profile {
    /// The polygon of `vertices` (m, in order round it, either sense; not closed by a repeat).
    ///
    /// # Errors
    /// [`Error::NotFinite`] naming `profile[i]`; [`Error::Invalid`] for fewer than 3 or more
    /// than [`MAX_PROFILE_VERTICES`] vertices, a zero-length edge, two edges that cross or
    /// touch (naming them), or a zero area.
    pub fn new(mut vertices: Vec<Point2<f64>>) -> Result<Self> {
        for (i, p) in vertices.iter().enumerate() {
            check_finite(&format!("profile[{i}]"), p.coords.as_slice())?;
        }
        let n = vertices.len();
        if !(3..=MAX_PROFILE_VERTICES).contains(&n) {
            return Err(invalid(format!(
                "has {n} vertices; between 3 and {MAX_PROFILE_VERTICES} are needed"
            )));
        }
        let v = &vertices;
        if let Some(i) = (0..n).find(|&i| v[i] == v[(i + 1) % n]) {
            return Err(invalid(format!("edge {i} has zero length (vertex {i} repeated)")));
        }
        for i in 0..n {
            let (a, b) = (v[i], v[(i + 1) % n]);
            // The next edge must not fold back onto this one.
            let c = v[(i + 2) % n];
            if turn(&a, &b, &c) == 0.0 && (b - a).dot(&(c - b)) < 0.0 {
                return Err(invalid(format!(
                    "edges {i} and {} fold back on each other",
                    (i + 1) % n
                )));
            }
            for j in i + 2..n {
                if i == 0 && j == n - 1 {
                    continue;
                }
                if segments_meet(&a, &b, &v[j], &v[(j + 1) % n]) {
                    return Err(invalid(format!("edges {i} and {j} meet: not a simple polygon")));
                }
            }
        }
        let twice_area: f64 = (0..n).map(|i| turn(&Point2::origin(), &v[i], &v[(i + 1) % n])).sum();
        if twice_area == 0.0 {
            return Err(invalid("has zero area".into()));
        }
        if twice_area < 0.0 {
            vertices.reverse();
        }
        Ok(Profile { vertices })
    }

    /// A convex polygon as a profile.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a degenerate polygon (a segment or a point).
    pub fn from_convex(polygon: &ConvexPolygon) -> Result<Self> {
        Profile::new(polygon.vertices().to_vec())
    }

    /// The vertices, counter-clockwise (m).
    pub fn vertices(&self) -> &[Point2<f64>] {
        &self.vertices
    }

    /// The area (m², > 0).
    pub fn area(&self) -> f64 {
        let v = &self.vertices;
        let n = v.len();
        (0..n).map(|i| turn(&Point2::origin(), &v[i], &v[(i + 1) % n])).sum::<f64>() / 2.0
    }

    /// `∫∫ x dA` over the polygon (m³): the area times the centroid's x.
    pub fn first_moment_x(&self) -> f64 {
        let v = &self.vertices;
        let n = v.len();
        (0..n)
            .map(|i| {
                let (p, q) = (v[i], v[(i + 1) % n]);
                (p.x + q.x) * (p.x * q.y - q.x * p.y)
            })
            .sum::<f64>()
            / 6.0
    }

    /// The lower and upper corners of the polygon's bounding rectangle (m).
    pub fn bounds(&self) -> (Point2<f64>, Point2<f64>) {
        let inf = Point2::new(f64::INFINITY, f64::INFINITY);
        self.vertices.iter().fold((inf, -inf), |(lo, hi), p| (lo.inf(p), hi.sup(p)))
    }

    /// The exact signed distance from `p` to the polygon's boundary (m): negative inside,
    /// positive outside (the nearest edge gives the magnitude, the even–odd rule the sign).
    pub fn signed_distance(&self, p: &Point2<f64>) -> f64 {
        self.distance_skipping(p, false)
    }

    /// As [`signed_distance`](Self::signed_distance), leaving out edges that lie on the axis
    /// x = 0: the distance in a meridian half plane of the profile's solid of revolution, whose
    /// axis is inside the solid, not on its surface.
    pub fn signed_distance_off_axis(&self, p: &Point2<f64>) -> f64 {
        self.distance_skipping(p, true)
    }

    fn distance_skipping(&self, p: &Point2<f64>, skip_axis: bool) -> f64 {
        let v = &self.vertices;
        let n = v.len();
        let mut d2 = f64::INFINITY;
        let mut inside = false;
        for i in 0..n {
            let (a, b) = (v[i], v[(i + 1) % n]);
            let ab: Vector2<f64> = b - a;
            if !(skip_axis && a.x == 0.0 && b.x == 0.0) {
                let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
                d2 = d2.min((p - (a + ab * t)).norm_squared());
            }
            // A crossing of the horizontal ray to the right of p.
            if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * ab.x {
                inside = !inside;
            }
        }
        let d = d2.sqrt();
        if inside { -d } else { d }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(xy: &[(f64, f64)]) -> Vec<Point2<f64>> {
        xy.iter().map(|&(x, y)| Point2::new(x, y)).collect()
    }

    #[test]
    fn an_l_shape_has_its_area_moment_and_distances() {
        // Clockwise input is turned round.
        let l = Profile::new(pts(&[
            (0.0, 0.0),
            (0.0, 2.0),
            (1.0, 2.0),
            (1.0, 1.0),
            (2.0, 1.0),
            (2.0, 0.0),
        ]))
        .unwrap();
        assert_eq!(l.area(), 3.0);
        // Moment: the 2 × 1 bar (x̄ = 1) and the 1 × 1 square on it (x̄ = 0.5): 2 + 0.5.
        assert!((l.first_moment_x() - 2.5).abs() < 1e-15);
        assert_eq!(l.signed_distance(&Point2::new(0.5, 0.5)), -0.5);
        // In the notch: half-way to both of its edges.
        assert_eq!(l.signed_distance(&Point2::new(1.5, 1.5)), 0.5);
        assert!((l.signed_distance(&Point2::new(1.5, 2.5)) - 0.5f64.sqrt()).abs() < 1e-15);
        // Edges on the axis x = 0 can be left out (a revolution's axis is no surface).
        assert_eq!(l.signed_distance(&Point2::new(0.1, 1.5)), -0.1);
        assert_eq!(l.signed_distance_off_axis(&Point2::new(0.1, 1.5)), -0.5);
        assert_eq!(l.signed_distance(&Point2::new(1.0, 0.5)), -0.5);
        assert_eq!(l.signed_distance(&Point2::new(3.0, 0.5)), 1.0);
        assert_eq!(l.signed_distance(&Point2::new(2.0, 0.5)), 0.0);
    }

    #[test]
    fn broken_polygons_are_refused() {
        let bow = Profile::new(pts(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]));
        assert!(bow.unwrap_err().to_string().contains("edges 0 and 2 meet"));
        let few = Profile::new(pts(&[(0.0, 0.0), (1.0, 1.0)]));
        assert!(few.unwrap_err().to_string().contains("has 2 vertices"));
        let flat = Profile::new(pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]));
        assert!(flat.is_err());
        let back = Profile::new(pts(&[(0.0, 0.0), (2.0, 0.0), (1.0, 0.0), (1.0, 1.0)]));
        assert!(back.unwrap_err().to_string().contains("fold back"));
        let nan = Profile::new(pts(&[(0.0, 0.0), (1.0, f64::NAN), (1.0, 1.0)]));
        assert!(nan.unwrap_err().to_string().contains("profile[1][1]"));
        let repeat = Profile::new(pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (0.0, 1.0)]));
        assert!(repeat.unwrap_err().to_string().contains("zero length"));
        // A pinch (two edges touching at a vertex) is not simple either.
        let pinch = Profile::new(pts(&[
            (0.0, 0.0),
            (2.0, 0.0),
            (1.0, 1.0),
            (2.0, 2.0),
            (0.0, 2.0),
            (1.0, 1.0),
        ]));
        assert!(pinch.is_err());
    }
}
