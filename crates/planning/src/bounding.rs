//! Bounding volumes and hulls (lecture 10, "approximating methods"): the axis-aligned bounding
//! box [`Aabb`], the oriented bounding box [`Obb`] (fitted by principal axes, overlap by the
//! separating-axis test), the 2-D minimum-area enclosing rectangle of a convex polygon by
//! rotating calipers ([`min_area_rectangle`]) and the 3-D convex hull [`ConvexHull3`]
//! (computed by parry, checked through the crate's [`BRep`](crate::BRep)).
//!
//! All coordinates are in metres, in the frame the caller gives the points in (called W below);
//! poses are [`Pose`] `X_WB` (the body frame B seen from W).

mod hull;
mod obb;
mod rectangle;

pub use hull::ConvexHull3;
pub use obb::Obb;
pub use rectangle::{Rectangle, min_area_rectangle};

use linkwork_geometry::Pose;
use linkwork_geometry::nalgebra::{Point3, Vector3};

use crate::error::{Error, Result, check_finite};

/// A closed axis-aligned box `[lo, hi]` in 3-D (m, frame W), `lo ≤ hi` on every axis (a flat
/// or point box is allowed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    lo: Point3<f64>,
    hi: Point3<f64>,
}

impl Aabb {
    /// The box `[lo, hi]`.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite corner coordinate; [`Error::Invalid`] when
    /// `lo[i] > hi[i]` (naming the axis).
    pub fn new(lo: Point3<f64>, hi: Point3<f64>) -> Result<Self> {
        check_finite("aabb.lo", lo.coords.as_slice())?;
        check_finite("aabb.hi", hi.coords.as_slice())?;
        if let Some(i) = (0..3).find(|&i| lo[i] > hi[i]) {
            return Err(Error::Invalid {
                what: "aabb".into(),
                reason: format!("lo[{i}] = {} is above hi[{i}] = {}", lo[i], hi[i]),
            });
        }
        Ok(Aabb { lo, hi })
    }

    /// The box `[lo, hi]` of corners the caller knows to be finite and ordered.
    pub(crate) fn new_unchecked(lo: Point3<f64>, hi: Point3<f64>) -> Self {
        Aabb { lo, hi }
    }

    /// The smallest box holding every point of `points` (m, any order).
    ///
    /// # Errors
    /// [`Error::NotFinite`] naming `points[i]` for a non-finite coordinate;
    /// [`Error::Invalid`] for no points.
    pub fn from_points(points: &[Point3<f64>]) -> Result<Self> {
        check_points(points)?;
        let mut lo = Point3::from([f64::INFINITY; 3]);
        let mut hi = Point3::from([f64::NEG_INFINITY; 3]);
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if points.is_empty() {
            return Err(Error::Invalid { what: "points".into(), reason: "none given".into() });
        }
        Ok(Aabb { lo, hi })
    }

    /// The lower corner (m).
    pub fn lo(&self) -> &Point3<f64> {
        &self.lo
    }

    /// The upper corner (m).
    pub fn hi(&self) -> &Point3<f64> {
        &self.hi
    }

    /// The centre `(lo + hi) / 2` (m).
    pub fn centre(&self) -> Point3<f64> {
        Point3::from((self.lo.coords + self.hi.coords) * 0.5)
    }

    /// The half extents `(hi − lo) / 2` (m, each ≥ 0).
    pub fn half_extents(&self) -> Vector3<f64> {
        (self.hi - self.lo) * 0.5
    }

    /// The eight corners; corner `k` takes `hi` on axis `i` where bit `i` of `k` is set.
    pub fn corners(&self) -> [Point3<f64>; 8] {
        core::array::from_fn(|k| {
            Point3::from(core::array::from_fn::<f64, 3, _>(|i| {
                if k >> i & 1 == 1 { self.hi[i] } else { self.lo[i] }
            }))
        })
    }

    /// The smallest box holding both.
    pub fn union(&self, other: &Aabb) -> Aabb {
        Aabb { lo: self.lo.inf(&other.lo), hi: self.hi.sup(&other.hi) }
    }

    /// The common part, `None` when the boxes are apart (touching boxes give a flat box).
    pub fn intersection(&self, other: &Aabb) -> Option<Aabb> {
        let (lo, hi) = (self.lo.sup(&other.lo), self.hi.inf(&other.hi));
        (0..3).all(|i| lo[i] <= hi[i]).then_some(Aabb { lo, hi })
    }

    /// Whether `p` (m, frame W) is inside or on the boundary.
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        (0..3).all(|i| self.lo[i] <= p[i] && p[i] <= self.hi[i])
    }

    /// Whether the two closed boxes share a point (touching counts).
    pub fn intersects(&self, other: &Aabb) -> bool {
        (0..3).all(|i| self.lo[i] <= other.hi[i] && other.lo[i] <= self.hi[i])
    }

    /// The volume (m³).
    pub fn volume(&self) -> f64 {
        let d = self.hi - self.lo;
        d.x * d.y * d.z
    }

    /// The length of the diagonal (m).
    pub fn diagonal(&self) -> f64 {
        (self.hi - self.lo).norm()
    }

    /// The smallest axis-aligned box in A holding this box (given in B) moved by `pose_ab` (`X_AB`)
    /// (Arvo's rule: the centre is transformed, the half extents multiplied by `|R_AB|`
    /// element-wise). Exact: the result's faces touch corners of the moved box.
    pub fn transformed(&self, pose_ab: &Pose) -> Aabb {
        let c = pose_ab.transform_point(&self.centre());
        let h = pose_ab.rotation.matrix().abs() * self.half_extents();
        Aabb { lo: c - h, hi: c + h }
    }

    /// The box grown by `margin` (m, ≥ 0) on every side; a negative or NaN margin leaves it.
    pub fn inflated(&self, margin: f64) -> Aabb {
        let m = if margin > 0.0 { margin } else { 0.0 };
        let m = Vector3::repeat(m);
        Aabb { lo: self.lo - m, hi: self.hi + m }
    }
}

/// `Err` for a non-finite coordinate of `points[i]`.
pub(crate) fn check_points(points: &[Point3<f64>]) -> Result<()> {
    for (i, p) in points.iter().enumerate() {
        check_finite(&format!("points[{i}]"), p.coords.as_slice())?;
    }
    Ok(())
}

/// `Err` for a pose with a non-finite entry or a rotation that is not orthonormal with
/// determinant +1 (to 1e-9): distances are only preserved by a proper rigid motion.
pub(crate) fn check_pose(what: &str, pose: &Pose) -> Result<()> {
    check_finite(&format!("{what}.rotation"), pose.rotation.matrix().as_slice())?;
    check_finite(&format!("{what}.translation"), pose.translation.as_slice())?;
    let r = pose.rotation.matrix();
    let off = (r.transpose() * r - linkwork_geometry::Matrix3::identity()).amax();
    if off > 1e-9 || r.determinant() <= 0.0 {
        return Err(Error::Invalid {
            what: what.into(),
            reason: format!(
                "the rotation is not a proper rotation (|RᵀR − I| = {off:e}, det = {})",
                r.determinant()
            ),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    #[test]
    fn boxes_of_points_unions_and_overlaps() {
        let pts = [Point3::new(1.0, -2.0, 0.5), Point3::new(-1.0, 3.0, 0.0)];
        let b = Aabb::from_points(&pts).unwrap();
        assert_eq!((*b.lo(), *b.hi()), (Point3::new(-1.0, -2.0, 0.0), Point3::new(1.0, 3.0, 0.5)));
        assert_eq!(b.volume(), 2.0 * 5.0 * 0.5);
        assert!(pts.iter().all(|p| b.contains(p)));
        assert!(!b.contains(&Point3::new(0.0, 0.0, 0.6)));
        let c = Aabb::new(Point3::new(1.0, 0.0, 0.0), Point3::new(2.0, 1.0, 1.0)).unwrap();
        // Touching on the face x = 1 counts; the intersection is flat.
        assert!(b.intersects(&c) && c.intersects(&b));
        assert_eq!(b.intersection(&c).unwrap().volume(), 0.0);
        let far = Aabb::new(Point3::new(1.5, 0.0, 0.0), Point3::new(2.0, 1.0, 1.0)).unwrap();
        assert!(!b.intersects(&far) && b.intersection(&far).is_none());
        let u = b.union(&far);
        assert_eq!((*u.lo(), *u.hi()), (Point3::new(-1.0, -2.0, 0.0), Point3::new(2.0, 3.0, 1.0)));
        // Bad input.
        assert!(Aabb::from_points(&[]).is_err());
        let nan = Aabb::from_points(&[Point3::new(0.0, f64::NAN, 0.0)]).unwrap_err();
        assert!(nan.to_string().contains("points[0][1]"), "{nan}");
        let flipped = Aabb::new(Point3::new(0.0, 1.0, 0.0), Point3::new(1.0, 0.0, 1.0));
        assert!(flipped.unwrap_err().to_string().contains("lo[1]"));
    }

    #[test]
    fn a_transformed_box_holds_every_transformed_corner_and_is_tight() {
        let mut rng = Rng::seed_from_u64(5);
        for case in 0..500 {
            let lo = Point3::from(rng.vector3(-2.0, 1.0));
            let hi = lo + rng.vector3(0.0, 2.0);
            let b = Aabb::new(lo, hi).unwrap();
            let x = rng.pose(3.0);
            let t = b.transformed(&x);
            let moved: Vec<Point3<f64>> =
                b.corners().iter().map(|p| x.transform_point(p)).collect();
            let tol = 1e-12 * (1.0 + t.diagonal());
            for p in &moved {
                assert!(t.inflated(tol).contains(p), "case {case}: {p} outside");
            }
            // Tight: the box of the moved corners is the same box.
            let exact = Aabb::from_points(&moved).unwrap();
            assert!((exact.lo() - t.lo()).amax() < tol && (exact.hi() - t.hi()).amax() < tol);
        }
    }

    #[test]
    fn improper_poses_are_refused() {
        use linkwork_geometry::nalgebra::Rotation3;
        assert!(check_pose("pose", &Pose::identity()).is_ok());
        let mirror = Rotation3::from_matrix_unchecked(linkwork_geometry::Matrix3::from_diagonal(
            &Vector3::new(1.0, 1.0, -1.0),
        ));
        let e = check_pose("pose", &Pose::new(mirror, Vector3::zeros())).unwrap_err();
        assert!(e.to_string().contains("det = -1"), "{e}");
        let mut p = Pose::identity();
        p.translation.y = f64::INFINITY;
        assert!(check_pose("pose", &p).unwrap_err().to_string().contains("translation[1]"));
    }
}
