//! Support polygons (lecture 8, "Support Polygon"): the convex hull of the points where the
//! feet touch the ground, and how far a point — the centre of mass projected on the ground, the
//! ZMP, the centre of pressure — is inside it: the stability margin. Coordinates are on the
//! ground plane (m, the world's x and y).

use linkwork_geometry::nalgebra::{Point2, Vector2};
use linkwork_planning::polygon::convex_hull;

use crate::error::{Error, Result, check_finite, check_positive, check_result};

/// A rectangular sole on the ground: its centre, its heading (yaw about the world's z, rad) and
/// its size along and across it (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foot {
    /// The sole's centre, m.
    pub centre: Point2<f64>,
    /// Its heading, rad (0: along x).
    pub yaw: f64,
    /// Its length (along the heading) and width, m.
    pub size: [f64; 2],
}

impl Foot {
    /// The sole's four corners, counter-clockwise from the back right one (m).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a coordinate, yaw or size that is not finite;
    /// [`Error::Invalid`] for a size not above 0.
    pub fn corners(&self) -> Result<[Point2<f64>; 4]> {
        check_finite("foot centre", self.centre.coords.as_slice())?;
        check_finite("foot yaw", &[self.yaw])?;
        check_positive("foot length", self.size[0])?;
        check_positive("foot width", self.size[1])?;
        let (s, c) = self.yaw.sin_cos();
        let (along, across) = (Vector2::new(c, s), Vector2::new(-s, c));
        let (l, w) = (self.size[0] / 2.0, self.size[1] / 2.0);
        let corners =
            [(-l, -w), (l, -w), (l, w), (-l, w)].map(|(a, b)| self.centre + along * a + across * b);
        for c in &corners {
            check_result("foot corner", c.coords.as_slice())?;
        }
        Ok(corners)
    }
}

/// The support polygon: the convex hull of the contact points, counter-clockwise from its
/// lowest vertex (fewer than three vertices when the contacts are one point or on one line).
#[derive(Debug, Clone, PartialEq)]
pub struct SupportPolygon {
    vertices: Vec<Point2<f64>>,
}

impl SupportPolygon {
    /// The hull of `contacts` (m, on the ground).
    ///
    /// # Errors
    /// [`Error::NotFinite`] naming a contact that is not finite; [`Error::Invalid`] for no
    /// contact at all (a robot in the air has no support polygon).
    pub fn new(contacts: &[Point2<f64>]) -> Result<Self> {
        for (i, p) in contacts.iter().enumerate() {
            check_finite(&format!("contacts[{i}]"), p.coords.as_slice())?;
        }
        if contacts.is_empty() {
            return Err(Error::Invalid {
                what: "contacts".into(),
                reason: "there are none: no support polygon".into(),
            });
        }
        let vertices = convex_hull(contacts)
            .map_err(|e| Error::Invalid { what: "contacts".into(), reason: e.to_string() })?;
        Ok(SupportPolygon { vertices })
    }

    /// The polygon of the feet in contact (single support: one foot; double: both).
    ///
    /// # Errors
    /// As [`Foot::corners`]; [`Error::Invalid`] for no foot.
    pub fn of_feet(feet: &[Foot]) -> Result<Self> {
        let mut contacts = Vec::with_capacity(4 * feet.len());
        for foot in feet {
            contacts.extend(foot.corners()?);
        }
        Self::new(&contacts)
    }

    /// The vertices, counter-clockwise from the lowest (m).
    pub fn vertices(&self) -> &[Point2<f64>] {
        &self.vertices
    }

    /// The area (m²; 0 for a point or a segment).
    ///
    /// # Errors
    /// [`Error::Overflow`] for a polygon too large for its area to be an f64.
    pub fn area(&self) -> Result<f64> {
        let v = &self.vertices;
        let twice: f64 = (0..v.len())
            .map(|i| {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                a.x * b.y - a.y * b.x
            })
            .sum();
        let area = twice.abs() / 2.0;
        check_result("area", &[area])?;
        Ok(area)
    }

    /// The stability margin of `p` (m): its distance to the polygon's border, positive inside,
    /// negative outside, zero on the border. A polygon of one point or one segment has no
    /// inside: the margin is minus the distance to it.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a point that is not finite; [`Error::Overflow`] when a distance
    /// or a side test overflows (coordinates near 1e300).
    pub fn margin(&self, p: &Point2<f64>) -> Result<f64> {
        check_finite("point", p.coords.as_slice())?;
        let v = &self.vertices;
        let n = v.len();
        let edges = if n < 3 { n.saturating_sub(1).max(1) } else { n };
        let mut nearest = f64::INFINITY;
        let mut inside = n >= 3;
        for i in 0..edges {
            let (a, b) = (v[i], v[(i + 1) % n]);
            let ab = b - a;
            let len2 = ab.norm_squared();
            let t = if len2 > 0.0 { ((p - a).dot(&ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
            let gap = (p - (a + ab * t)).norm();
            // Counter-clockwise: inside is to the left of every edge.
            let side = ab.x * (p.y - a.y) - ab.y * (p.x - a.x);
            check_result("margin", &[gap, side])?;
            nearest = nearest.min(gap);
            if side < 0.0 {
                inside = false;
            }
        }
        Ok(if inside { nearest } else { -nearest })
    }

    /// The point of the polygon nearest to `p` (m): `p` itself when it is inside, else its
    /// projection on the border — where a ZMP command outside the feet is clamped to.
    /// Allocates nothing.
    ///
    /// # Errors
    /// As [`margin`](Self::margin).
    pub fn nearest(&self, p: &Point2<f64>) -> Result<Point2<f64>> {
        if self.margin(p)? >= 0.0 {
            return Ok(*p);
        }
        let v = &self.vertices;
        let n = v.len();
        let edges = if n < 3 { n.saturating_sub(1).max(1) } else { n };
        let mut best = (f64::INFINITY, v[0]);
        for i in 0..edges {
            let (a, b) = (v[i], v[(i + 1) % n]);
            let ab = b - a;
            let len2 = ab.norm_squared();
            let t = if len2 > 0.0 { ((p - a).dot(&ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
            let q = a + ab * t;
            let gap = (p - q).norm();
            if gap < best.0 {
                best = (gap, q);
            }
        }
        Ok(best.1)
    }

    /// Whether `p` is in the polygon, its border included.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a point that is not finite.
    pub fn contains(&self, p: &Point2<f64>) -> Result<bool> {
        Ok(self.margin(p)? >= 0.0)
    }
}

/// Static stability: the centre of mass's projection on the ground (`com`: its x and y, m) in
/// the support polygon; its margin (m, see [`SupportPolygon::margin`]).
///
/// # Errors
/// [`Error::NotFinite`] for a point that is not finite.
pub fn static_margin(support: &SupportPolygon, com: &Point2<f64>) -> Result<f64> {
    support.margin(com)
}

/// Dynamic stability: the ZMP in the support polygon; its margin (m). The ZMP of a robot whose
/// feet are flat on level ground is always in it (on the border the robot starts to tip about
/// that edge): a ZMP computed outside — from a planned motion — says the motion is not
/// feasible.
///
/// # Errors
/// [`Error::NotFinite`] for a point that is not finite.
pub fn zmp_margin(support: &SupportPolygon, zmp: &Point2<f64>) -> Result<f64> {
    support.margin(zmp)
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    #[test]
    fn nearest_clamps_outside_points_to_the_border() {
        let square = SupportPolygon::new(&[
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(0.0, 1.0),
        ])
        .unwrap();
        let inside = Point2::new(0.3, 0.6);
        assert_eq!(square.nearest(&inside).unwrap(), inside);
        assert_eq!(square.nearest(&Point2::new(2.0, 0.5)).unwrap(), Point2::new(1.0, 0.5));
        assert_eq!(square.nearest(&Point2::new(-1.0, -3.0)).unwrap(), Point2::new(0.0, 0.0));
        let point = SupportPolygon::new(&[Point2::new(0.5, 0.5)]).unwrap();
        assert_eq!(point.nearest(&Point2::new(3.0, 0.0)).unwrap(), Point2::new(0.5, 0.5));
        assert!(square.nearest(&Point2::new(f64::NAN, 0.0)).is_err());
    }

    fn feet(gap: f64) -> [Foot; 2] {
        let foot = |y: f64| Foot { centre: Point2::new(0.0, y), yaw: 0.0, size: [0.2, 0.1] };
        [foot(gap / 2.0 + 0.05), foot(-gap / 2.0 - 0.05)]
    }

    #[test]
    fn double_support_spans_both_feet_and_single_support_one() {
        let [left, right] = feet(0.1);
        let double = SupportPolygon::of_feet(&[left, right]).unwrap();
        // Two 0.2 × 0.1 soles 0.1 apart: a 0.2 × 0.3 rectangle.
        assert!((double.area().unwrap() - 0.06).abs() < 1e-12, "{}", double.area().unwrap());
        assert_eq!(double.vertices().len(), 4);
        let single = SupportPolygon::of_feet(&[left]).unwrap();
        assert!((single.area().unwrap() - 0.02).abs() < 1e-12);
        // The point between the feet: inside the double support by 0.1 (to the heel and toe),
        // outside the left foot by 0.05.
        let middle = Point2::new(0.0, 0.0);
        assert!((double.margin(&middle).unwrap() - 0.1).abs() < 1e-12);
        assert!((single.margin(&middle).unwrap() + 0.05).abs() < 1e-12);
        assert!(double.contains(&middle).unwrap() && !single.contains(&middle).unwrap());
        // On the border: margin 0, contained.
        let edge = Point2::new(0.1, 0.0);
        assert!(double.margin(&edge).unwrap().abs() < 1e-12 && double.contains(&edge).unwrap());
    }

    #[test]
    fn margins_agree_with_brute_force_distances_on_random_polygons() {
        let mut rng = Rng::seed_from_u64(3);
        let (mut inside, mut outside) = (0, 0);
        for _ in 0..200 {
            let n = 3 + (rng.uniform_range(0.0, 8.0) as usize);
            let points: Vec<Point2<f64>> = (0..n)
                .map(|_| Point2::new(rng.uniform_range(-1.0, 1.0), rng.uniform_range(-1.0, 1.0)))
                .collect();
            let poly = SupportPolygon::new(&points).unwrap();
            let q = Point2::new(rng.uniform_range(-1.0, 1.0), rng.uniform_range(-1.0, 1.0));
            let m = poly.margin(&q).unwrap();
            // The distance to the border, sampled densely along every edge.
            let v = poly.vertices();
            let mut border = f64::INFINITY;
            for i in 0..v.len() {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                for k in 0..=2000 {
                    let t = f64::from(k) / 2000.0;
                    border = border.min((q - (a + (b - a) * t)).norm());
                }
            }
            assert!((m.abs() - border).abs() < 2e-3, "{m} vs {border}");
            // Inside exactly when every other point of the hull's fan around it agrees.
            let winding = (0..v.len()).all(|i| {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                (b - a).perp(&(q - a)) >= 0.0
            });
            assert_eq!(m >= 0.0, winding);
            if m > 0.0 { inside += 1 } else { outside += 1 }
        }
        assert!(inside > 20 && outside > 20, "{inside} inside, {outside} outside");
    }

    #[test]
    fn degenerate_supports_have_no_inside_and_bad_input_is_named() {
        let point = SupportPolygon::new(&[Point2::new(1.0, 1.0); 3]).unwrap();
        assert_eq!(point.vertices().len(), 1);
        assert!((point.margin(&Point2::new(1.0, 2.0)).unwrap() + 1.0).abs() < 1e-12);
        assert_eq!(point.margin(&Point2::new(1.0, 1.0)).unwrap(), 0.0);
        let line = SupportPolygon::new(&[Point2::new(0.0, 0.0), Point2::new(2.0, 0.0)]).unwrap();
        assert!((line.margin(&Point2::new(1.0, 0.5)).unwrap() + 0.5).abs() < 1e-12);
        assert_eq!(line.area().unwrap(), 0.0);
        let err = SupportPolygon::new(&[Point2::new(0.0, f64::NAN)]).unwrap_err();
        assert!(err.to_string().contains("contacts[0]"), "{err}");
        assert!(SupportPolygon::new(&[]).unwrap_err().to_string().contains("none"));
        let bad = Foot { centre: Point2::new(0.0, 0.0), yaw: 0.0, size: [0.2, -0.1] };
        assert!(bad.corners().unwrap_err().to_string().contains("foot width"));
        assert!(point.margin(&Point2::new(f64::INFINITY, 0.0)).is_err());
        // Coordinates near the f64 limit: an overflow named, not an infinite margin.
        let huge =
            [(-1e300, -1e300), (1e300, -1e300), (0.0, 1e300)].map(|(x, y)| Point2::new(x, y));
        let huge = SupportPolygon::new(&huge).unwrap();
        let err = huge.margin(&Point2::new(0.0, 0.0)).unwrap_err();
        assert!(matches!(err, Error::Overflow { .. }) && err.to_string().contains("margin"));
        assert!(huge.area().is_err());
        let far = Foot { centre: Point2::new(1.7e308, 0.0), yaw: 0.0, size: [1e308, 1.0] };
        assert!(far.corners().unwrap_err().to_string().contains("foot corner"));
    }
}
