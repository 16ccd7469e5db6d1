//! Solids of links and obstacles: primitives and convex hulls as parry shapes, signed distances
//! from a sphere to each (the sphere model's exact narrow phase), and sphere covers (every point
//! of a solid inside some sphere of its cover).

use glamx::{DMat3, DPose3, DQuat, DVec3};
use linkwork_geometry::{Pose, Vector3};
use parry3d_f64::query::details::{
    distance_support_map_support_map, intersection_test_support_map_support_map,
};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, SupportMap};

use crate::error::{Error, Result};

/// A solid in its own frame (m). Cylinders and capsules run along z, as in URDF.
#[derive(Debug, Clone, PartialEq)]
pub enum Solid {
    /// A box of edge lengths `size` (m), centred on the origin.
    Box {
        /// Edge lengths along x, y, z, m.
        size: [f64; 3],
    },
    /// A ball of `radius` (m) about the origin.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A cylinder of `radius` and `length` (m) along z, centred on the origin.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length along z, m.
        length: f64,
    },
    /// A capsule: the points within `radius` of the segment of `length` along z (m), centred.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Length of the segment (the cylindrical part) along z, m.
        length: f64,
    },
    /// The convex hull of `points` (m, at least 4 not coplanar).
    Convex {
        /// The points whose hull is the solid, m.
        points: Vec<Vector3<f64>>,
    },
}

/// A convex solid as parry's GJK sees it: its support function.
#[derive(Debug, Clone)]
pub(crate) enum Support {
    Cuboid(Cuboid),
    Ball(Ball),
    Cylinder(Cylinder),
    Capsule(Capsule),
    /// The points whose hull is the solid.
    Hull(Vec<DVec3>),
}

impl SupportMap for Support {
    fn local_support_point(&self, dir: DVec3) -> DVec3 {
        match self {
            Support::Cuboid(s) => s.local_support_point(dir),
            Support::Ball(s) => s.local_support_point(dir),
            Support::Cylinder(s) => s.local_support_point(dir),
            Support::Capsule(s) => s.local_support_point(dir),
            Support::Hull(points) => {
                let mut best = DVec3::ZERO;
                let mut top = f64::NEG_INFINITY;
                for p in points {
                    let d = p.dot(dir);
                    if d > top {
                        (top, best) = (d, *p);
                    }
                }
                best
            }
        }
    }
}

/// The distance between `a` at `pa` and `b` at `pb` (0 when they touch), by GJK.
pub(crate) fn distance(pa: &DPose3, a: &Support, pb: &DPose3, b: &Support) -> f64 {
    distance_support_map_support_map(&pa.inv_mul(pb), a, b)
}

/// Whether `a` at `pa` and `b` at `pb` touch, by GJK.
pub(crate) fn touching(pa: &DPose3, a: &Support, pb: &DPose3, b: &Support) -> bool {
    intersection_test_support_map_support_map(&pa.inv_mul(pb), a, b)
}

/// A solid ready for queries: the description, its support function and where that sits.
#[derive(Debug, Clone)]
pub(crate) struct Prepared {
    pub(crate) solid: Solid,
    pub(crate) shape: Support,
    /// Where parry's shape sits in the solid's frame (a rotation for cylinders, else identity).
    pub(crate) parry_offset: DPose3,
}

/// Whether `points` span a volume (four of them not coplanar, relative to their spread).
fn spans_volume(points: &[Vector3<f64>]) -> bool {
    let Some(a) = points.first() else { return false };
    let far = |f: &dyn Fn(&Vector3<f64>) -> f64| {
        points
            .iter()
            .copied()
            .fold((0.0, *a), |(m, q), p| if f(&p) > m { (f(&p), p) } else { (m, q) })
    };
    let (d1, b) = far(&|p| (p - a).norm());
    if d1 <= 0.0 {
        return false;
    }
    let u = (b - a) / d1;
    let (d2, c) = far(&|p| (p - a).cross(&u).norm());
    if d2 <= 1e-9 * d1 {
        return false;
    }
    let n = (b - a).cross(&(c - a)).normalize();
    let (d3, _) = far(&|p| (p - a).dot(&n).abs());
    d3 > 1e-9 * d1
}

fn positive(what: &str, name: &str, x: f64) -> Result<()> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(Error::Invalid {
            what: what.into(),
            reason: format!("its {name} must be positive and finite, got {x}"),
        })
    }
}

impl Solid {
    /// Checks the sizes and builds the parry shape; `what` names the solid in errors.
    pub(crate) fn prepare(self, what: &str) -> Result<Prepared> {
        let (shape, offset) = match &self {
            Solid::Box { size } => {
                for (axis, s) in ["x size", "y size", "z size"].iter().zip(size) {
                    positive(what, axis, *s)?;
                }
                let half = DVec3::new(size[0], size[1], size[2]) / 2.0;
                (Support::Cuboid(Cuboid::new(half)), DPose3::IDENTITY)
            }
            Solid::Sphere { radius } => {
                positive(what, "radius", *radius)?;
                (Support::Ball(Ball::new(*radius)), DPose3::IDENTITY)
            }
            Solid::Cylinder { radius, length } => {
                positive(what, "radius", *radius)?;
                positive(what, "length", *length)?;
                // parry's cylinders run along y: turn y onto z.
                let turn = DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2);
                let offset = DPose3::from_parts(DVec3::ZERO, turn);
                (Support::Cylinder(Cylinder::new(length / 2.0, *radius)), offset)
            }
            Solid::Capsule { radius, length } => {
                positive(what, "radius", *radius)?;
                if !(length.is_finite() && *length >= 0.0) {
                    return Err(Error::Invalid {
                        what: what.into(),
                        reason: format!("its length must be finite and ≥ 0, got {length}"),
                    });
                }
                (Support::Capsule(Capsule::new_z(length / 2.0, *radius)), DPose3::IDENTITY)
            }
            Solid::Convex { points } => {
                if let Some(i) = points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
                    return Err(Error::NotFinite {
                        what: format!("{what} point {i}"),
                        value: points[i].iter().copied().find(|x| !x.is_finite()).unwrap_or(0.0),
                    });
                }
                if !spans_volume(points) {
                    return Err(Error::Invalid {
                        what: what.into(),
                        reason: format!(
                            "the convex hull of its {} points has no volume (need 4 not coplanar)",
                            points.len()
                        ),
                    });
                }
                let glam = points.iter().map(|p| DVec3::new(p.x, p.y, p.z)).collect();
                (Support::Hull(glam), DPose3::IDENTITY)
            }
        };
        Ok(Prepared { solid: self, shape, parry_offset: offset })
    }
}

impl Prepared {
    /// Signed distance (m) from the point `p` (in the solid's frame) to the solid: negative
    /// inside (for a convex hull: 0 inside).
    pub(crate) fn point_distance(&self, p: &Vector3<f64>) -> f64 {
        match &self.solid {
            Solid::Box { size } => {
                let d = Vector3::new(
                    p.x.abs() - size[0] / 2.0,
                    p.y.abs() - size[1] / 2.0,
                    p.z.abs() - size[2] / 2.0,
                );
                let outside = d.sup(&Vector3::zeros()).norm();
                outside + d.max().min(0.0)
            }
            Solid::Sphere { radius } => p.norm() - radius,
            Solid::Cylinder { radius, length } => {
                let radial = (p.x * p.x + p.y * p.y).sqrt() - radius;
                let axial = p.z.abs() - length / 2.0;
                let outside = (radial.max(0.0).powi(2) + axial.max(0.0).powi(2)).sqrt();
                outside + radial.max(axial).min(0.0)
            }
            Solid::Capsule { radius, length } => {
                let z = p.z.clamp(-length / 2.0, length / 2.0);
                (p - Vector3::new(0.0, 0.0, z)).norm() - radius
            }
            Solid::Convex { .. } => {
                let at = DPose3::from_translation(DVec3::new(p.x, p.y, p.z));
                distance(&at, &Support::Ball(Ball::new(0.0)), &DPose3::IDENTITY, &self.shape)
            }
        }
    }

    /// The solid's volume, m³ (for a hull: its box's).
    #[cfg(test)]
    pub(crate) fn volume(&self) -> f64 {
        use std::f64::consts::PI;
        match &self.solid {
            Solid::Box { size } => size[0] * size[1] * size[2],
            Solid::Sphere { radius } => 4.0 / 3.0 * PI * radius.powi(3),
            Solid::Cylinder { radius, length } => PI * radius * radius * length,
            Solid::Capsule { radius, length } => {
                PI * radius * radius * length + 4.0 / 3.0 * PI * radius.powi(3)
            }
            Solid::Convex { .. } => {
                let (lo, hi) = self.local_box();
                (hi - lo).product()
            }
        }
    }

    /// The corners of the solid's bounding box in its frame (lo, hi), m.
    pub(crate) fn local_box(&self) -> (Vector3<f64>, Vector3<f64>) {
        let r = self.parry_offset.rotation;
        let extreme = |dir: DVec3| {
            let p = r * self.shape.local_support_point(r.inverse() * dir);
            p.dot(dir)
        };
        (
            Vector3::new(-extreme(-DVec3::X), -extreme(-DVec3::Y), -extreme(-DVec3::Z)),
            Vector3::new(extreme(DVec3::X), extreme(DVec3::Y), extreme(DVec3::Z)),
        )
    }

    /// Spheres `(centre, radius)` in the solid's frame whose union contains the solid; those
    /// of a cylinder or capsule stick out of it by at most `bulge` times its radius.
    pub(crate) fn sphere_cover(&self, bulge: f64) -> Vec<(Vector3<f64>, f64)> {
        match &self.solid {
            Solid::Sphere { radius } => vec![(Vector3::zeros(), *radius)],
            Solid::Box { size } => box_cover(Vector3::from(*size) / 2.0),
            Solid::Cylinder { radius, length } => axis_cover(*radius, *length, false, bulge),
            Solid::Capsule { radius, length } => axis_cover(*radius, *length, true, bulge),
            Solid::Convex { .. } => self.hull_cover(),
        }
    }

    /// The greedy cover of a hull: the cells of a grid over its box that meet it (an exact
    /// parry test), then spheres chosen greedily, each taking the most still uncovered cells
    /// that lie wholly inside twice a cell's circumscribed radius of its centre.
    fn hull_cover(&self) -> Vec<(Vector3<f64>, f64)> {
        let (lo, hi) = self.local_box();
        let extent = hi - lo;
        let cell = (extent.max() / 4.0).max(1e-9);
        let n = extent.map(|e| ((e / cell).ceil() as usize).clamp(1, 64));
        let size = extent.component_div(&n.map(|k| k as f64));
        let half = size / 2.0;
        let probe = Support::Cuboid(Cuboid::new(DVec3::new(half.x, half.y, half.z)));
        let mut cells = Vec::new();
        for i in 0..n.x {
            for j in 0..n.y {
                for k in 0..n.z {
                    let c = lo
                        + Vector3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5)
                            .component_mul(&size);
                    let at = DPose3::from_translation(DVec3::new(c.x, c.y, c.z));
                    let meets = touching(&at, &probe, &self.parry_offset, &self.shape);
                    if meets {
                        cells.push(c);
                    }
                }
            }
        }
        let h = half.norm();
        let reach = 2.0 * h;
        let mut covered = vec![false; cells.len()];
        let mut out = Vec::new();
        while let Some(first) = covered.iter().position(|c| !c) {
            // The candidate centre covering the most uncovered cells (ties: the first).
            let mut best = (first, 0usize);
            for (ci, c) in cells.iter().enumerate() {
                let count = cells
                    .iter()
                    .zip(&covered)
                    .filter(|(d, done)| !**done && (*d - c).norm() + h <= reach)
                    .count();
                if count > best.1 {
                    best = (ci, count);
                }
            }
            let centre = cells[best.0];
            let mut radius = h;
            for (d, done) in cells.iter().zip(covered.iter_mut()) {
                if !*done && (d - centre).norm() + h <= reach {
                    *done = true;
                    radius = radius.max((d - centre).norm() + h);
                }
            }
            out.push((centre, radius));
        }
        out
    }
}

/// A box of half extents `half` in a grid of cells (at most 4 along an axis, cells about as
/// thick as the box's thinnest side), each covered by its circumscribed sphere.
fn box_cover(half: Vector3<f64>) -> Vec<(Vector3<f64>, f64)> {
    let cell = (2.0 * half.min()).max(2.0 * half.max() / 4.0);
    let n = half.map(|h| ((2.0 * h / cell).ceil() as usize).clamp(1, 4));
    let size = (2.0 * half).component_div(&n.map(|k| k as f64));
    let r = size.norm() / 2.0;
    let mut out = Vec::with_capacity(n.x * n.y * n.z);
    for i in 0..n.x {
        for j in 0..n.y {
            for k in 0..n.z {
                let c = -half
                    + Vector3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5)
                        .component_mul(&size);
                out.push((c, r));
            }
        }
    }
    out
}

/// A cylinder (or a capsule's cylindrical part, with its two end balls) of `radius` and
/// `length` along z, cut into slices each covered by the sphere through its rim,
/// `√(r² + (t/2)²)` for a slice `t` thick: no thicker than `2r √((1 + bulge)² − 1)`, so that
/// the spheres stick out by at most `bulge · r` (0.05: slices of 0.64 r; at most 64 slices).
fn axis_cover(radius: f64, length: f64, capsule: bool, bulge: f64) -> Vec<(Vector3<f64>, f64)> {
    let mut out = Vec::new();
    if capsule {
        out.push((Vector3::new(0.0, 0.0, -length / 2.0), radius));
        out.push((Vector3::new(0.0, 0.0, length / 2.0), radius));
    }
    if length > 0.0 {
        let thickest = 2.0 * radius * ((1.0 + bulge) * (1.0 + bulge) - 1.0).sqrt();
        let n = ((length / thickest).ceil() as usize).clamp(1, 64);
        let t = length / n as f64;
        let r = (radius * radius + t * t / 4.0).sqrt();
        for i in 0..n {
            out.push((Vector3::new(0.0, 0.0, -length / 2.0 + (i as f64 + 0.5) * t), r));
        }
    }
    out
}

/// A linkwork pose as parry's (glam) pose.
pub(crate) fn to_parry(p: &Pose) -> DPose3 {
    let m = p.rotation.matrix();
    let col = |k: usize| DVec3::new(m[(0, k)], m[(1, k)], m[(2, k)]);
    let rotation = DQuat::from_mat3(&DMat3::from_cols(col(0), col(1), col(2))).normalize();
    DPose3::from_parts(DVec3::new(p.translation.x, p.translation.y, p.translation.z), rotation)
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    fn solids() -> Vec<Solid> {
        let mut rng = Rng::seed_from_u64(5);
        let hull = (0..30).map(|_| rng.vector3(-0.1, 0.1)).collect::<Vec<_>>();
        vec![
            Solid::Box { size: [0.3, 0.1, 0.05] },
            Solid::Box { size: [0.02, 0.02, 0.02] },
            Solid::Sphere { radius: 0.07 },
            Solid::Cylinder { radius: 0.05, length: 0.3 },
            Solid::Cylinder { radius: 0.09, length: 0.03 },
            Solid::Capsule { radius: 0.04, length: 0.2 },
            Solid::Convex { points: hull },
        ]
    }

    #[test]
    fn sphere_covers_contain_every_sampled_point_of_their_solid() {
        let mut rng = Rng::seed_from_u64(11);
        for solid in solids() {
            let p = solid.clone().prepare("solid").unwrap();
            let cover = p.sphere_cover(crate::robot::DEFAULT_SPHERE_BULGE);
            let (lo, hi) = p.local_box();
            let (mut inside, mut boundary) = (0, 0);
            for _ in 0..20_000 {
                let x = Vector3::new(
                    rng.uniform_range(lo.x, hi.x),
                    rng.uniform_range(lo.y, hi.y),
                    rng.uniform_range(lo.z, hi.z),
                );
                let d = p.point_distance(&x);
                if d > 0.0 {
                    continue;
                }
                inside += 1;
                // Points near the surface too: push the point outward along a random direction
                // until it leaves the solid, then take the last point inside.
                let u = rng.unit_vector3().into_inner();
                let mut s = 0.0;
                while p.point_distance(&(x + u * (s + 1e-3))) <= 0.0 {
                    s += 1e-3;
                }
                let on = x + u * s;
                boundary += 1;
                for y in [x, on] {
                    assert!(
                        cover.iter().any(|(c, r)| (y - c).norm() <= r + 1e-12),
                        "{solid:?}: the point {y:?} is in no sphere of {cover:?}"
                    );
                }
            }
            assert!(inside > 500 && boundary == inside, "{solid:?}: {inside} samples inside");
            // Not absurdly many spheres, nor absurdly loose.
            let union: f64 =
                cover.iter().map(|(_, r)| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)).sum();
            assert!(cover.len() <= 64, "{solid:?}: {} spheres", cover.len());
            assert!(union < 12.0 * p.volume(), "{solid:?}: {union} vs {}", p.volume());
        }
    }

    #[test]
    fn cylinder_covers_stick_out_by_at_most_their_bulge_and_fewer_spheres_bulge_more() {
        let cylinder = Solid::Cylinder { radius: 0.09, length: 0.283 }.prepare("c").unwrap();
        let mut counts = Vec::new();
        for bulge in [0.01, 0.014, 0.05, 0.2] {
            let cover = cylinder.sphere_cover(bulge);
            let most = cover.iter().map(|(_, r)| r / 0.09 - 1.0).fold(0.0, f64::max);
            assert!(most > 0.0 && most <= bulge + 1e-12, "bulge {bulge}: {most}");
            counts.push(cover.len());
        }
        // The Panda's link 1: 10 slices at the old 1.4 %, 5 at 5 %.
        assert_eq!(counts, vec![12, 10, 5, 3]);
    }

    #[test]
    fn signed_distances_agree_with_parry() {
        let mut rng = Rng::seed_from_u64(3);
        for solid in solids() {
            let p = solid.clone().prepare("solid").unwrap();
            for _ in 0..500 {
                let x = rng.vector3(-0.3, 0.3);
                let ours = p.point_distance(&x);
                let at = DPose3::from_translation(DVec3::new(x.x, x.y, x.z));
                let theirs =
                    distance(&at, &Support::Ball(Ball::new(0.0)), &p.parry_offset, &p.shape);
                // parry gives 0 inside a solid; we give the depth (negative).
                assert!(
                    (ours.max(0.0) - theirs).abs() < 1e-4,
                    "{solid:?} at {x:?}: {ours} {theirs}"
                );
            }
        }
    }

    #[test]
    fn bad_sizes_are_named() {
        let e = Solid::Box { size: [0.1, -0.2, 0.1] }.prepare("obstacle \"t\"").unwrap_err();
        assert!(e.to_string().contains("obstacle \"t\": its y size must be positive"), "{e}");
        let e = Solid::Sphere { radius: f64::NAN }.prepare("s").unwrap_err();
        assert!(e.to_string().contains("radius"), "{e}");
        let e = Solid::Convex { points: vec![Vector3::zeros(); 5] }.prepare("m").unwrap_err();
        assert!(e.to_string().contains("no volume"), "{e}");
        let e = Solid::Capsule { radius: 0.1, length: -1.0 }.prepare("c").unwrap_err();
        assert!(e.to_string().contains("length"), "{e}");
    }
}
