//! The oriented bounding box: principal-axis fit and the separating-axis overlap test.

use linkwork_geometry::nalgebra::{Matrix3, Point3, Rotation3, SymmetricEigen, Vector3};

use super::{Aabb, ConvexHull3, check_points};
use crate::error::{Error, Result, check_finite};

/// A closed box of any orientation (m, frame W): `centre`, the rotation `R_WO` whose columns are
/// the box's axes expressed in W, and the half extents along those axes (each ≥ 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obb {
    centre: Point3<f64>,
    rotation: Rotation3<f64>,
    half_extents: Vector3<f64>,
}

impl Obb {
    /// The box of `centre`, axes `rotation` (columns in W) and `half_extents` (m).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite value; [`Error::Invalid`] for a negative half
    /// extent or a rotation that is not proper (to 1e-9).
    pub fn new(
        centre: Point3<f64>,
        rotation: Rotation3<f64>,
        half_extents: Vector3<f64>,
    ) -> Result<Self> {
        check_finite("obb.centre", centre.coords.as_slice())?;
        check_finite("obb.half_extents", half_extents.as_slice())?;
        super::check_pose("obb", &linkwork_geometry::Pose::new(rotation, centre.coords))?;
        if let Some(i) = (0..3).find(|&i| half_extents[i] < 0.0) {
            return Err(Error::Invalid {
                what: "obb".into(),
                reason: format!("half_extents[{i}] = {} is negative", half_extents[i]),
            });
        }
        Ok(Obb { centre, rotation, half_extents })
    }

    /// An axis-aligned box as an [`Obb`].
    pub fn from_aabb(aabb: &Aabb) -> Self {
        Obb {
            centre: aabb.centre(),
            rotation: Rotation3::identity(),
            half_extents: aabb.half_extents(),
        }
    }

    /// The box fitted to `points` (m, frame W): its axes are the principal axes of the
    /// vertices of the points' convex hull (eigenvectors of their covariance, by decreasing
    /// variance; the points themselves when they span no volume), its extents the tightest
    /// along those axes, so every point is inside. The box of a box's points is that box when
    /// its three extents differ.
    ///
    /// # Errors
    /// [`Error::NotFinite`] naming `points[i]`; [`Error::Invalid`] for no points.
    pub fn from_points(points: &[Point3<f64>]) -> Result<Self> {
        check_points(points)?;
        if points.is_empty() {
            return Err(Error::Invalid { what: "points".into(), reason: "none given".into() });
        }
        let hull = ConvexHull3::new(points).ok();
        let basis: &[Point3<f64>] = hull.as_ref().map_or(points, |h| h.vertices.as_slice());
        let n = basis.len() as f64;
        let mean = basis.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / n;
        let mut cov = Matrix3::zeros();
        for p in basis {
            let d = p.coords - mean;
            cov += d * d.transpose();
        }
        let eigen = SymmetricEigen::new(cov / n);
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
        let e0 = eigen.eigenvectors.column(order[0]).normalize();
        let e1 = (eigen.eigenvectors.column(order[1])
            - e0 * e0.dot(&eigen.eigenvectors.column(order[1])))
        .normalize();
        let e2 = e0.cross(&e1);
        let axes = Matrix3::from_columns(&[e0, e1, e2]);
        // A degenerate covariance (one point) has no useful axes: fall back to W's.
        let rotation = if axes.iter().all(|x| x.is_finite()) {
            Rotation3::from_matrix_unchecked(axes)
        } else {
            Rotation3::identity()
        };
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for p in points {
            let q = rotation.inverse() * p.coords;
            lo = lo.inf(&q);
            hi = hi.sup(&q);
        }
        let centre = Point3::from(rotation * ((lo + hi) * 0.5));
        Ok(Obb { centre, rotation, half_extents: (hi - lo) * 0.5 })
    }

    /// The centre (m, frame W).
    pub fn centre(&self) -> &Point3<f64> {
        &self.centre
    }

    /// `R_WO`: the box's axes (columns) expressed in W.
    pub fn rotation(&self) -> &Rotation3<f64> {
        &self.rotation
    }

    /// The half extents along the box's axes (m).
    pub fn half_extents(&self) -> &Vector3<f64> {
        &self.half_extents
    }

    /// The volume (m³).
    pub fn volume(&self) -> f64 {
        8.0 * self.half_extents.x * self.half_extents.y * self.half_extents.z
    }

    /// The eight corners (m, frame W); corner `k` takes `+half_extents[i]` along axis `i`
    /// where bit `i` of `k` is set.
    pub fn corners(&self) -> [Point3<f64>; 8] {
        core::array::from_fn(|k| {
            let local = Vector3::from_fn(|i, _| {
                if k >> i & 1 == 1 { self.half_extents[i] } else { -self.half_extents[i] }
            });
            self.centre + self.rotation * local
        })
    }

    /// Whether `p` (m, frame W) is inside or on the boundary, to 1e-12 of the box's size.
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        let q = self.rotation.inverse() * (p - self.centre);
        let tol = 1e-12 * (1.0 + self.half_extents.amax());
        (0..3).all(|i| q[i].abs() <= self.half_extents[i] + tol)
    }

    /// The axis-aligned box holding this one exactly.
    pub fn aabb(&self) -> Aabb {
        let h = self.rotation.matrix().abs() * self.half_extents;
        Aabb { lo: self.centre - h, hi: self.centre + h }
    }

    /// Whether the two closed boxes share a point, by the separating-axis test on the 15
    /// candidate axes (3 face normals of each and the 9 cross products of their edges;
    /// Gottschalk, Lin and Manocha 1996). Touching counts as overlap. Near-parallel edge
    /// pairs get a tolerance of 1e-12 so that their tiny cross products cannot claim a false
    /// separation.
    pub fn overlaps(&self, other: &Obb) -> bool {
        let a = &self.half_extents;
        let b = &other.half_extents;
        // B's axes and centre expressed in A's frame.
        let r = self.rotation.matrix().transpose() * other.rotation.matrix();
        let t = self.rotation.inverse() * (other.centre - self.centre);
        let eps = 1e-12;
        let abs_r = r.abs().add_scalar(eps);
        for i in 0..3 {
            let rb = b.dot(&abs_r.row(i).transpose());
            if t[i].abs() > a[i] + rb {
                return false;
            }
        }
        for j in 0..3 {
            let ra = a.dot(&abs_r.column(j));
            if (t.dot(&r.column(j))).abs() > ra + b[j] {
                return false;
            }
        }
        for i in 0..3 {
            let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
            for j in 0..3 {
                let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
                // The axis A_i × B_j.
                let ra = a[i1] * abs_r[(i2, j)] + a[i2] * abs_r[(i1, j)];
                let rb = b[j1] * abs_r[(i, j2)] + b[j2] * abs_r[(i, j1)];
                let tt = (t[i2] * r[(i1, j)] - t[i1] * r[(i2, j)]).abs();
                if tt > ra + rb {
                    return false;
                }
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    fn random_obb(rng: &mut Rng, spread: f64) -> Obb {
        Obb::new(
            Point3::from(rng.vector3(-spread, spread)),
            rng.rotation(),
            Vector3::new(
                rng.uniform_range(0.05, 1.0),
                rng.uniform_range(0.05, 1.0),
                rng.uniform_range(0.05, 1.0),
            ),
        )
        .unwrap()
    }

    #[test]
    fn the_box_of_a_rotated_boxs_points_is_that_box() {
        let mut rng = Rng::seed_from_u64(21);
        for case in 0..200 {
            // Distinct extents, so the principal axes are defined.
            let h = Vector3::new(1.5, 0.9, 0.4) * rng.uniform_range(0.5, 2.0);
            let truth = Obb::new(Point3::from(rng.vector3(-5.0, 5.0)), rng.rotation(), h).unwrap();
            // The corners and points inside (which the hull drops).
            let mut points = truth.corners().to_vec();
            for _ in 0..50 {
                let local = Vector3::from_fn(|i, _| rng.uniform_range(-h[i], h[i]));
                points.push(truth.centre + truth.rotation * local);
            }
            let fit = Obb::from_points(&points).unwrap();
            assert!((fit.half_extents - h).amax() < 1e-9, "case {case}: {}", fit.half_extents);
            assert!((fit.centre - truth.centre).amax() < 1e-9, "case {case}");
            // The same axes up to sign.
            for k in 0..3 {
                let d = fit.rotation.matrix().column(k).dot(&truth.rotation.matrix().column(k));
                assert!((d.abs() - 1.0).abs() < 1e-9, "case {case}: axis {k} {d}");
            }
            assert!(points.iter().all(|p| fit.contains(p)));
            assert!((fit.volume() - 8.0 * h.x * h.y * h.z).abs() < 1e-8);
        }
    }

    #[test]
    fn flat_and_single_point_sets_and_bad_input() {
        // Coplanar points: no 3-D hull, the points' own axes; the box is flat.
        let square = [
            Point3::new(0.0, 0.0, 1.0),
            Point3::new(2.0, 0.0, 1.0),
            Point3::new(2.0, 1.0, 1.0),
            Point3::new(0.0, 1.0, 1.0),
        ];
        let b = Obb::from_points(&square).unwrap();
        let mut h = *b.half_extents();
        h.as_mut_slice().sort_by(|x, y| y.total_cmp(x));
        assert!((h - Vector3::new(1.0, 0.5, 0.0)).amax() < 1e-12, "{h}");
        let one = Obb::from_points(&[Point3::new(1.0, 2.0, 3.0)]).unwrap();
        assert_eq!((one.volume(), *one.centre()), (0.0, Point3::new(1.0, 2.0, 3.0)));
        assert!(Obb::from_points(&[]).is_err());
        assert!(Obb::from_points(&[Point3::new(f64::NAN, 0.0, 0.0)]).is_err());
        let neg = Obb::new(Point3::origin(), Rotation3::identity(), Vector3::new(1.0, -1.0, 1.0));
        assert!(neg.unwrap_err().to_string().contains("half_extents[1]"));
    }

    #[test]
    fn separating_axes_agree_with_parry_and_with_sampling() {
        use parry3d_f64::query::intersection_test;
        use parry3d_f64::shape::Cuboid;
        let mut rng = Rng::seed_from_u64(8);
        let (mut hits, mut misses, mut sampled) = (0, 0, 0);
        let to_parry = |o: &Obb| {
            let iso = linkwork_geometry::Pose::new(o.rotation, o.centre.coords).to_isometry();
            (glamx::DPose3::from(iso), Cuboid::new(glamx::DVec3::from(o.half_extents)))
        };
        for case in 0..2000 {
            let (a, b) = (random_obb(&mut rng, 1.2), random_obb(&mut rng, 1.2));
            let ours = a.overlaps(&b);
            assert_eq!(ours, b.overlaps(&a), "case {case}: not symmetric");
            let ((pa, ca), (pb, cb)) = (to_parry(&a), to_parry(&b));
            let theirs = intersection_test(&pa, &ca, &pb, &cb).unwrap().intersecting;
            assert_eq!(ours, theirs, "case {case}");
            // A shared sample point proves overlap.
            let shared = (0..300).any(|_| {
                let local = Vector3::from_fn(|i, _| {
                    rng.uniform_range(-a.half_extents[i], a.half_extents[i])
                });
                b.contains(&(a.centre + a.rotation * local))
            });
            if shared {
                sampled += 1;
                assert!(ours, "case {case}: a shared point, but separated");
            }
            if ours { hits += 1 } else { misses += 1 }
        }
        assert!(hits > 300 && misses > 300 && sampled > 200, "{hits} {misses} {sampled}");
        // Edge–edge separation only: two boxes turned 45° about different axes, apart along
        // the diagonal, are separated by a cross-product axis alone.
        let turn = |axis: Vector3<f64>| {
            Rotation3::from_axis_angle(
                &linkwork_geometry::Unit::new_normalize(axis),
                core::f64::consts::FRAC_PI_4,
            )
        };
        let a = Obb::new(Point3::origin(), turn(Vector3::x()), Vector3::repeat(1.0)).unwrap();
        let near = |d: f64| {
            Obb::new(Point3::new(d, d, 0.0), turn(Vector3::y()), Vector3::repeat(1.0)).unwrap()
        };
        let (pa, ca) = to_parry(&a);
        for d in [1.5, 1.8, 2.0, 2.2, 2.5] {
            let (pb, cb) = to_parry(&near(d));
            assert_eq!(
                a.overlaps(&near(d)),
                intersection_test(&pa, &ca, &pb, &cb).unwrap().intersecting,
                "{d}"
            );
        }
        assert!(a.overlaps(&near(1.5)) && !a.overlaps(&near(2.5)));
    }
}
