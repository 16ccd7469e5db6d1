//! The 3-D convex hull, computed by parry's quickhull and kept in our own types.

use std::collections::BTreeMap;

use linkwork_geometry::nalgebra::{Point3, Vector3};

use super::check_points;
use crate::brep::BRep;
use crate::error::{Error, Result};

/// The convex hull of a point set (m, frame W) as a closed triangle mesh: its vertices (a
/// subset of the input points) and its triangles as vertex indices, counter-clockwise seen
/// from outside (outward normals by the right-hand rule).
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexHull3 {
    /// The hull's vertices (m).
    pub vertices: Vec<Point3<f64>>,
    /// The triangles: indices into `vertices`, counter-clockwise seen from outside.
    pub triangles: Vec<[usize; 3]>,
}

impl ConvexHull3 {
    /// The hull of `points` (any order, duplicates allowed), by parry's quickhull.
    ///
    /// # Errors
    /// [`Error::NotFinite`] naming `points[i]`; [`Error::Invalid`] for fewer than four
    /// points, points that span no volume (all on a plane), or a failure of the hull
    /// algorithm (named in the message).
    pub fn new(points: &[Point3<f64>]) -> Result<Self> {
        check_points(points)?;
        let invalid = |reason: String| Error::Invalid { what: "convex hull".into(), reason };
        if points.len() < 4 {
            return Err(invalid(format!("needs at least 4 points, got {}", points.len())));
        }
        // Coplanar input: parry would return a flat double-sided mesh; refuse it here.
        let scale = points.iter().map(|p| p.coords.amax()).fold(1.0, f64::max);
        if spanned_volume(points) <= 1e-12 * scale.powi(3) {
            return Err(invalid("the points span no volume (they lie on one plane)".into()));
        }
        // glam types only at this boundary.
        let glam: Vec<glamx::DVec3> = points.iter().map(|p| glamx::DVec3::from(p.coords)).collect();
        let (verts, tris) = parry3d_f64::transformation::try_convex_hull(&glam)
            .map_err(|e| invalid(format!("parry's quickhull failed: {e:?}")))?;
        let vertices: Vec<Point3<f64>> =
            verts.iter().map(|v| Point3::from(Vector3::<f64>::from(*v))).collect();
        let mut triangles = Vec::with_capacity(tris.len());
        for t in &tris {
            let t = [t[0] as usize, t[1] as usize, t[2] as usize];
            if t.iter().any(|&k| k >= vertices.len()) {
                return Err(invalid(format!("parry returned a triangle {t:?} out of range")));
            }
            triangles.push(t);
        }
        let mut hull = ConvexHull3 { vertices, triangles };
        // Orient outward: a negative signed volume means parry wound them inward.
        if hull.signed_volume() < 0.0 {
            for t in &mut hull.triangles {
                t.swap(1, 2);
            }
        }
        Ok(hull)
    }

    fn corners(&self, t: &[usize; 3]) -> [Point3<f64>; 3] {
        t.map(|k| self.vertices.get(k).copied().unwrap_or_else(Point3::origin))
    }

    /// The signed volume by the divergence theorem about the first vertex.
    fn signed_volume(&self) -> f64 {
        let Some(o) = self.vertices.first() else { return 0.0 };
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.corners(t);
                (a - o).dot(&(b - o).cross(&(c - o))) / 6.0
            })
            .sum()
    }

    /// The enclosed volume (m³).
    pub fn volume(&self) -> f64 {
        self.signed_volume().abs()
    }

    /// The surface area (m²).
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.corners(t);
                0.5 * (b - a).cross(&(c - a)).norm()
            })
            .sum()
    }

    /// Whether `p` (m) is inside or on the hull: on the inner side of every triangle's plane,
    /// to 1e-9 of the hull's size.
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        let scale = self.vertices.iter().map(|v| v.coords.amax()).fold(1.0, f64::max);
        let tol = 1e-9 * scale;
        self.triangles.iter().all(|t| {
            let [a, b, c] = self.corners(t);
            let n = (b - a).cross(&(c - a));
            let len = n.norm();
            len == 0.0 || n.dot(&(p - a)) <= tol * len
        })
    }

    /// The hull as a boundary representation: the vertex table, the edges of the triangles
    /// (each once, in order of first use) and one surface per triangle — so Euler's formula
    /// `V − E + F = 2` can be checked through [`BRep::euler_characteristic`].
    ///
    /// # Errors
    /// [`Error::Invalid`] (from [`BRep::new`]) when the triangles do not form a closed surface.
    pub fn brep(&self) -> Result<BRep> {
        let mut index: BTreeMap<[usize; 2], usize> = BTreeMap::new();
        let mut edges = Vec::new();
        let mut faces = Vec::with_capacity(self.triangles.len());
        for t in &self.triangles {
            let mut face = Vec::with_capacity(3);
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let key = [a.min(b), a.max(b)];
                let e = *index.entry(key).or_insert_with(|| {
                    edges.push(key);
                    edges.len() - 1
                });
                face.push(e);
            }
            faces.push(face);
        }
        BRep::new(self.vertices.clone(), edges, faces)
    }
}

/// Six times the largest tetrahedron volume found from the two farthest points along an axis,
/// the farthest from their line and the farthest from their plane: 0 for coplanar points.
fn spanned_volume(points: &[Point3<f64>]) -> f64 {
    let Some(&p0) = points.first() else { return 0.0 };
    let far = |key: &dyn Fn(&Point3<f64>) -> f64| {
        points.iter().copied().fold(p0, |b, p| if key(&p) > key(&b) { p } else { b })
    };
    let a = far(&|p| (p - p0).norm_squared());
    let b = far(&|p| (p - a).norm_squared());
    let ab = b - a;
    let c = far(&|p| (p - a).cross(&ab).norm_squared());
    let n = ab.cross(&(c - a));
    let d = far(&|p| n.dot(&(p - a)).abs());
    n.dot(&(d - a)).abs()
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    #[test]
    fn a_cube_and_a_tetrahedron_have_their_exact_volumes() {
        let cube: Vec<Point3<f64>> = (0..8)
            .map(|i| Point3::new(f64::from(i & 1), f64::from(i >> 1 & 1), f64::from(i >> 2 & 1)))
            .collect();
        // Interior and face points are dropped.
        let mut with_inner = cube.clone();
        with_inner.extend([Point3::new(0.5, 0.5, 0.5), Point3::new(0.5, 0.5, 1.0)]);
        let h = ConvexHull3::new(&with_inner).unwrap();
        assert!((h.volume() - 1.0).abs() < 1e-12, "{}", h.volume());
        assert!((h.area() - 6.0).abs() < 1e-12, "{}", h.area());
        let b = h.brep().unwrap();
        assert_eq!(b.euler_characteristic(), 2);
        assert!((b.volume() - 1.0).abs() < 1e-12);
        // The notes' tetrahedron (lecture 10's B-rep example): volume 128 / 6.
        let tet = BRep::notes_tetrahedron().unwrap();
        let h = ConvexHull3::new(tet.vertices()).unwrap();
        assert_eq!((h.vertices.len(), h.triangles.len()), (4, 4));
        assert!((h.volume() - 128.0 / 6.0).abs() < 1e-12);
        assert_eq!(h.brep().unwrap().euler_characteristic(), 2);
    }

    #[test]
    fn the_hull_of_random_points_holds_them_and_keeps_eulers_formula() {
        let mut rng = Rng::seed_from_u64(4);
        for case in 0..60 {
            let n = 4 + (rng.next_u64() % 300) as usize;
            let pts: Vec<Point3<f64>> =
                (0..n).map(|_| Point3::from(rng.vector3(-1.0, 2.0))).collect();
            let h = ConvexHull3::new(&pts).unwrap();
            assert!(pts.iter().all(|p| h.contains(p)), "case {case}");
            assert_eq!(h.brep().unwrap().euler_characteristic(), 2, "case {case}");
            // A closed triangulated sphere: E = 3F/2, so V = F/2 + 2.
            assert_eq!(h.vertices.len() * 2, h.triangles.len() + 4, "case {case}");
            // Outward: every vertex is on the inner side of every face (convexity).
            assert!(h.vertices.iter().all(|v| h.contains(v)));
            // Positive control: a point beyond the farthest vertex is outside.
            let far = h.vertices.iter().fold(0.0f64, |m, v| m.max(v.coords.norm()));
            assert!(!h.contains(&Point3::new(far + 0.1, 0.0, 0.0)));
            // The volume matches the B-rep's and is inside the bounding box's.
            let b = h.brep().unwrap();
            assert!((b.volume() - h.volume()).abs() < 1e-9 * h.volume(), "case {case}");
            let aabb = super::super::Aabb::from_points(&pts).unwrap();
            assert!(h.volume() <= aabb.volume() + 1e-12);
        }
    }

    #[test]
    fn degenerate_and_bad_point_sets_are_refused() {
        let flat = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(1.0, 1.0, 0.0),
        ];
        let e = ConvexHull3::new(&flat).unwrap_err().to_string();
        assert!(e.contains("span no volume"), "{e}");
        assert!(ConvexHull3::new(&flat[..3]).unwrap_err().to_string().contains("at least 4"));
        let mut nan = flat.to_vec();
        nan[2].z = f64::NAN;
        assert!(ConvexHull3::new(&nan).unwrap_err().to_string().contains("points[2][2]"));
    }
}
