//! The primitives of a CSG tree, each in its own frame S, with its exact signed distance, its
//! bounding box and its exact volume.

use core::f64::consts::PI;

use linkwork_geometry::nalgebra::{Point2, Point3, Vector2, Vector3};

use super::sweep::Profile;
use crate::bounding::Aabb;
use crate::error::{Error, Result, check_finite};

/// A solid primitive in its own frame S (m). Built by the checked constructors below.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    kind: Kind,
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Sphere { radius: f64 },
    Cuboid { half_extents: Vector3<f64> },
    Cylinder { radius: f64, half_height: f64 },
    Extrusion { profile: Profile, length: f64 },
    Revolution { profile: Profile },
}

fn check_size(what: &str, value: f64) -> Result<()> {
    check_finite(what, &[value])?;
    if value < 0.0 {
        return Err(Error::Invalid { what: what.into(), reason: format!("{value} is negative") });
    }
    Ok(())
}

/// The exact signed distance of the intersection of two slabs-like conditions `w ≤ 0` whose
/// own distances are the components of `w` along orthogonal directions (a box in 2-D).
fn box_distance(w: Vector2<f64>) -> f64 {
    w.x.max(w.y).min(0.0) + w.sup(&Vector2::zeros()).norm()
}

impl Shape {
    /// A ball of `radius` (m, ≥ 0) about S's origin.
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::Invalid`] (a negative radius), naming `sphere.radius`.
    pub fn sphere(radius: f64) -> Result<Self> {
        check_size("sphere.radius", radius)?;
        Ok(Shape { kind: Kind::Sphere { radius } })
    }

    /// The box `[−h, h]` of half extents `h` (m, each ≥ 0) along S's axes.
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::Invalid`] naming `cuboid.half_extents[i]`.
    pub fn cuboid(half_extents: Vector3<f64>) -> Result<Self> {
        for i in 0..3 {
            check_size(&format!("cuboid.half_extents[{i}]"), half_extents[i])?;
        }
        Ok(Shape { kind: Kind::Cuboid { half_extents } })
    }

    /// A circular cylinder about S's z axis: `radius` (m) and `|z| ≤ half_height` (m).
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::Invalid`] naming `cylinder.radius` or
    /// `cylinder.half_height`.
    pub fn cylinder(radius: f64, half_height: f64) -> Result<Self> {
        check_size("cylinder.radius", radius)?;
        check_size("cylinder.half_height", half_height)?;
        Ok(Shape { kind: Kind::Cylinder { radius, half_height } })
    }

    /// The sweep of `profile` (in S's xy plane) along the straight extrusion path from z = 0
    /// to z = `length` (m): a right prism. Volume: area × length.
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::Invalid`] naming `extrusion.length`.
    pub fn extrusion(profile: Profile, length: f64) -> Result<Self> {
        check_size("extrusion.length", length)?;
        Ok(Shape { kind: Kind::Extrusion { profile, length } })
    }

    /// The rotational sweep of `profile`, given in the half plane (x = distance from the axis
    /// ≥ 0, y = height along the axis), one full turn about S's z axis: a solid of revolution.
    /// Volume by Pappus' rule: 2π · (the centroid's distance from the axis) · area.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a vertex with x < 0 (the profile must not cross the axis; it may
    /// touch it).
    pub fn revolution(profile: Profile) -> Result<Self> {
        if let Some(i) = profile.vertices().iter().position(|p| p.x < 0.0) {
            return Err(Error::Invalid {
                what: "revolution profile".into(),
                reason: format!(
                    "vertex {i} has x = {} < 0; the profile must lie on one side of the axis",
                    profile.vertices()[i].x
                ),
            });
        }
        Ok(Shape { kind: Kind::Revolution { profile } })
    }

    /// A right circular cone: base disc of `radius` (m) at z = 0, apex at z = `height` (m) on
    /// S's z axis — the revolution of the triangle (0, 0), (r, 0), (0, h).
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::Invalid`] naming `cone.radius` or `cone.height` (also
    /// for a zero one: the triangle would be flat).
    pub fn cone(radius: f64, height: f64) -> Result<Self> {
        check_size("cone.radius", radius)?;
        check_size("cone.height", height)?;
        let profile = Profile::new(vec![
            Point2::new(0.0, 0.0),
            Point2::new(radius, 0.0),
            Point2::new(0.0, height),
        ])?;
        Shape::revolution(profile)
    }

    /// The exact signed distance (m) from `p` (m, frame S) to the surface: negative inside,
    /// zero on it, positive outside. 1-Lipschitz.
    pub fn signed_distance(&self, p: &Point3<f64>) -> f64 {
        match &self.kind {
            Kind::Sphere { radius } => p.coords.norm() - radius,
            Kind::Cuboid { half_extents } => {
                let q = p.coords.abs() - half_extents;
                q.sup(&Vector3::zeros()).norm() + q.max().min(0.0)
            }
            Kind::Cylinder { radius, half_height } => {
                let rho = p.x.hypot(p.y);
                box_distance(Vector2::new(rho - radius, p.z.abs() - half_height))
            }
            Kind::Extrusion { profile, length } => {
                let d = profile.signed_distance(&Point2::new(p.x, p.y));
                let half = 0.5 * length;
                box_distance(Vector2::new(d, (p.z - half).abs() - half))
            }
            Kind::Revolution { profile } => {
                profile.signed_distance_off_axis(&Point2::new(p.x.hypot(p.y), p.z))
            }
        }
    }

    /// Whether `p` (m, frame S) is inside or on the surface.
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        self.signed_distance(p) <= 0.0
    }

    /// The exact volume (m³).
    pub fn volume(&self) -> f64 {
        match &self.kind {
            Kind::Sphere { radius } => 4.0 / 3.0 * PI * radius.powi(3),
            Kind::Cuboid { half_extents } => 8.0 * half_extents.x * half_extents.y * half_extents.z,
            Kind::Cylinder { radius, half_height } => PI * radius * radius * 2.0 * half_height,
            Kind::Extrusion { profile, length } => profile.area() * length,
            Kind::Revolution { profile } => 2.0 * PI * profile.first_moment_x(),
        }
    }

    /// The smallest axis-aligned box in S holding the shape.
    pub fn local_aabb(&self) -> Aabb {
        let (lo, hi) = match &self.kind {
            Kind::Sphere { radius } => (Vector3::repeat(-radius), Vector3::repeat(*radius)),
            Kind::Cuboid { half_extents } => (-half_extents, *half_extents),
            Kind::Cylinder { radius, half_height } => {
                let h = Vector3::new(*radius, *radius, *half_height);
                (-h, h)
            }
            Kind::Extrusion { profile, length } => {
                let (lo, hi) = profile.bounds();
                (Vector3::new(lo.x, lo.y, 0.0), Vector3::new(hi.x, hi.y, *length))
            }
            Kind::Revolution { profile } => {
                let (lo, hi) = profile.bounds();
                (Vector3::new(-hi.x, -hi.x, lo.y), Vector3::new(hi.x, hi.x, hi.y))
            }
        };
        // The constructors keep every size finite and ≥ 0, so lo ≤ hi.
        Aabb::new_unchecked(Point3::from(lo), Point3::from(hi))
    }

    /// The radius when the shape is a ball (used for its exact distance bounds over a box).
    pub(crate) fn ball_radius(&self) -> Option<f64> {
        match self.kind {
            Kind::Sphere { radius } => Some(radius),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    #[test]
    fn sweeps_equal_the_primitives_they_draw() {
        // A square extruded is a box; a rectangle revolved is a cylinder.
        let square = Profile::new(vec![
            Point2::new(-1.0, -0.5),
            Point2::new(1.0, -0.5),
            Point2::new(1.0, 0.5),
            Point2::new(-1.0, 0.5),
        ])
        .unwrap();
        let prism = Shape::extrusion(square, 3.0).unwrap();
        let cuboid = Shape::cuboid(Vector3::new(1.0, 0.5, 1.5)).unwrap();
        let rect = Profile::new(vec![
            Point2::new(0.0, -0.7),
            Point2::new(0.8, -0.7),
            Point2::new(0.8, 0.7),
            Point2::new(0.0, 0.7),
        ])
        .unwrap();
        let turned = Shape::revolution(rect).unwrap();
        let cylinder = Shape::cylinder(0.8, 0.7).unwrap();
        let mut rng = Rng::seed_from_u64(2);
        for _ in 0..5000 {
            let p = Point3::from(rng.vector3(-3.0, 3.0));
            let q = p + Vector3::new(0.0, 0.0, 1.5);
            assert!((prism.signed_distance(&q) - cuboid.signed_distance(&p)).abs() < 1e-12, "{p}");
            assert!((turned.signed_distance(&p) - cylinder.signed_distance(&p)).abs() < 1e-12);
        }
        assert!((prism.volume() - cuboid.volume()).abs() < 1e-12);
        assert!((turned.volume() - cylinder.volume()).abs() < 1e-12);
    }

    #[test]
    fn pappus_volumes_and_exact_distances() {
        // Cone: πr²h/3. A tube (washer section revolved): π(R² − r²)h.
        let cone = Shape::cone(1.5, 2.0).unwrap();
        assert!((cone.volume() - PI * 1.5 * 1.5 * 2.0 / 3.0).abs() < 1e-12);
        let washer = Profile::new(vec![
            Point2::new(1.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(2.0, 0.5),
            Point2::new(1.0, 0.5),
        ])
        .unwrap();
        let tube = Shape::revolution(washer).unwrap();
        assert!((tube.volume() - PI * 3.0 * 0.5).abs() < 1e-12);
        assert!(
            !tube.contains(&Point3::new(0.0, 0.0, 0.25))
                && tube.contains(&Point3::new(0.0, -1.5, 0.25))
        );
        // Distances against closed forms: cone apex above, cylinder rim diagonal, box corner.
        assert!((cone.signed_distance(&Point3::new(0.0, 0.0, 3.0)) - 1.0).abs() < 1e-15);
        let c = Shape::cylinder(1.0, 1.0).unwrap();
        assert!((c.signed_distance(&Point3::new(0.0, 2.0, 2.0)) - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(c.signed_distance(&Point3::new(0.0, 0.0, 0.5)), -0.5);
        let b = Shape::cuboid(Vector3::new(1.0, 2.0, 3.0)).unwrap();
        assert!((b.signed_distance(&Point3::new(2.0, 3.0, 4.0)) - 3f64.sqrt()).abs() < 1e-15);
        assert_eq!(b.signed_distance(&Point3::origin()), -1.0);
        // Every distance is 1-Lipschitz and its sign is membership of the local box.
        let mut rng = Rng::seed_from_u64(9);
        for shape in [cone, tube, c, b] {
            let bb = shape.local_aabb();
            for _ in 0..3000 {
                let (p, q) =
                    (Point3::from(rng.vector3(-3.0, 3.0)), Point3::from(rng.vector3(-3.0, 3.0)));
                let (dp, dq) = (shape.signed_distance(&p), shape.signed_distance(&q));
                assert!((dp - dq).abs() <= (p - q).norm() + 1e-12);
                if dp <= 0.0 {
                    assert!(bb.contains(&p));
                }
            }
        }
    }

    #[test]
    fn hostile_sizes_are_refused() {
        let e = Shape::sphere(-1.0).unwrap_err().to_string();
        assert!(e.contains("sphere.radius") && e.contains("negative"), "{e}");
        assert!(Shape::sphere(f64::NAN).unwrap_err().to_string().contains("sphere.radius"));
        let e = Shape::cuboid(Vector3::new(1.0, f64::INFINITY, 1.0)).unwrap_err().to_string();
        assert!(e.contains("cuboid.half_extents[1]"), "{e}");
        assert!(Shape::cylinder(1.0, -0.1).unwrap_err().to_string().contains("half_height"));
        assert!(Shape::cone(0.0, 1.0).is_err());
        let across = Profile::new(vec![
            Point2::new(-1.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(0.0, 1.0),
        ])
        .unwrap();
        assert!(Shape::revolution(across.clone()).unwrap_err().to_string().contains("vertex 0"));
        assert!(Shape::extrusion(across, f64::NAN).is_err());
    }
}
