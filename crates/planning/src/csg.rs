//! Constructive solid geometry (lecture 10, "CSG representation": basic shapes combined by the
//! boolean operators union, difference and intersection), with the sweeps of the same lecture
//! (extrusion of a 2-D shape along a straight path, rotational sweep about an axis) among its
//! primitives.
//!
//! A [`Csg`] is a tree of posed primitives ([`Shape`] in its frame S, placed by `X_WS`) and
//! boolean nodes, stored flat with every child before its parent, so building, evaluating and
//! dropping a tree of any depth never recurses. Point membership is exact: a point is inside a
//! primitive when its exact signed distance is ≤ 0, and the booleans combine them (the
//! difference `A − B` keeps B's boundary, so every solid is closed). Cell classification is
//! conservative: each primitive bounds its signed distance over the cell (the distance at the
//! centre ± the half diagonal, as exact signed distances are 1-Lipschitz; exact bounds for a
//! ball), union takes the minimum of bounds, intersection the maximum, difference the maximum
//! with the negated subtrahend — EMPTY and FULL are certain, MIXED may be either.

mod primitive;
mod sweep;

pub use primitive::Shape;
pub use sweep::{MAX_PROFILE_VERTICES, Profile};

use linkwork_geometry::Pose;
use linkwork_geometry::nalgebra::{Point3, Vector3};

use crate::bounding::{Aabb, check_pose};
use crate::cells::{Classify, Occupancy};
use crate::error::{Result, check_finite};

/// A boolean operator of a CSG tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// `A ∪ B`.
    Union,
    /// `A ∩ B`.
    Intersection,
    /// `A − B` (A without B's interior).
    Difference,
}

#[derive(Debug, Clone, PartialEq)]
enum Node {
    /// A primitive in its frame S and its pose `X_WS`.
    Leaf { shape: Shape, pose: Pose },
    /// An operator on two earlier nodes.
    Op { op: Op, a: usize, b: usize },
}

/// A solid (m, frame W) built from posed primitives by union, intersection and difference.
#[derive(Debug, Clone, PartialEq)]
pub struct Csg {
    /// Children before parents; the last node is the root.
    nodes: Vec<Node>,
}

impl Csg {
    /// The primitive `shape` placed by `pose` (`X_WS`: the shape's frame S in W).
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) or [`Error::Invalid`](crate::Error::Invalid)
    /// for a pose with a non-finite entry or a rotation that is not proper.
    pub fn primitive(shape: Shape, pose: &Pose) -> Result<Self> {
        check_pose("pose", pose)?;
        Ok(Csg { nodes: vec![Node::Leaf { shape, pose: *pose }] })
    }

    /// A ball of `radius` (m) about `centre` (m, frame W).
    ///
    /// # Errors
    /// As [`Shape::sphere`]; [`Error::NotFinite`](crate::Error::NotFinite) for the centre.
    pub fn sphere(radius: f64, centre: Point3<f64>) -> Result<Self> {
        check_finite("sphere.centre", centre.coords.as_slice())?;
        Csg::primitive(Shape::sphere(radius)?, &Pose::from_translation(centre.coords))
    }

    /// A box of `half_extents` (m) along the axes of its frame, placed by `pose`.
    ///
    /// # Errors
    /// As [`Shape::cuboid`] and [`primitive`](Self::primitive).
    pub fn cuboid(half_extents: Vector3<f64>, pose: &Pose) -> Result<Self> {
        Csg::primitive(Shape::cuboid(half_extents)?, pose)
    }

    /// A cylinder about its frame's z axis (`radius`, `|z| ≤ half_height`, m), placed by
    /// `pose`.
    ///
    /// # Errors
    /// As [`Shape::cylinder`] and [`primitive`](Self::primitive).
    pub fn cylinder(radius: f64, half_height: f64, pose: &Pose) -> Result<Self> {
        Csg::primitive(Shape::cylinder(radius, half_height)?, pose)
    }

    /// A cone (base `radius` at z = 0, apex at z = `height`, m, in its frame), placed by `pose`.
    ///
    /// # Errors
    /// As [`Shape::cone`] and [`primitive`](Self::primitive).
    pub fn cone(radius: f64, height: f64, pose: &Pose) -> Result<Self> {
        Csg::primitive(Shape::cone(radius, height)?, pose)
    }

    /// `profile` (in its frame's xy plane) swept from z = 0 to z = `length` (m), placed by
    /// `pose`.
    ///
    /// # Errors
    /// As [`Shape::extrusion`] and [`primitive`](Self::primitive).
    pub fn extrusion(profile: Profile, length: f64, pose: &Pose) -> Result<Self> {
        Csg::primitive(Shape::extrusion(profile, length)?, pose)
    }

    /// `profile` (x = distance from the axis, y = height) turned once about its frame's z
    /// axis, placed by `pose`.
    ///
    /// # Errors
    /// As [`Shape::revolution`] and [`primitive`](Self::primitive).
    pub fn revolution(profile: Profile, pose: &Pose) -> Result<Self> {
        Csg::primitive(Shape::revolution(profile)?, pose)
    }

    /// The tree `self op other`: `other`'s nodes are appended after `self`'s (O(|other|)), so
    /// a long chain built left to right costs linear time.
    pub fn combine(mut self, op: Op, other: Csg) -> Csg {
        let a = self.nodes.len() - 1;
        let offset = self.nodes.len();
        self.nodes.extend(other.nodes.into_iter().map(|n| match n {
            Node::Op { op, a, b } => Node::Op { op, a: a + offset, b: b + offset },
            leaf => leaf,
        }));
        let b = self.nodes.len() - 1;
        self.nodes.push(Node::Op { op, a, b });
        self
    }

    /// `self ∪ other`.
    pub fn union(self, other: Csg) -> Csg {
        self.combine(Op::Union, other)
    }

    /// `self ∩ other`.
    pub fn intersection(self, other: Csg) -> Csg {
        self.combine(Op::Intersection, other)
    }

    /// `self − other`: the points of `self` not in `other`'s interior.
    pub fn difference(self, other: Csg) -> Csg {
        self.combine(Op::Difference, other)
    }

    /// The solid moved by `pose` (`X_WB`, the tree given in B): every primitive's pose becomes
    /// `X_WB · X_BS`.
    ///
    /// # Errors
    /// As [`primitive`](Self::primitive) for the pose.
    pub fn moved(mut self, pose: &Pose) -> Result<Csg> {
        check_pose("pose", pose)?;
        for n in &mut self.nodes {
            if let Node::Leaf { pose: leaf, .. } = n {
                *leaf = pose * &*leaf;
            }
        }
        Ok(self)
    }

    /// The number of nodes (primitives and operators).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The number of primitives.
    pub fn primitive_count(&self) -> usize {
        self.nodes.iter().filter(|n| matches!(n, Node::Leaf { .. })).count()
    }

    /// An evaluator holding the buffers that membership and classification need, so that many
    /// queries (a voxelisation, an octree) allocate once.
    pub fn evaluator(&self) -> Evaluator<'_> {
        Evaluator {
            csg: self,
            values: vec![0.0; self.nodes.len()],
            intervals: vec![(0.0, 0.0); self.nodes.len()],
        }
    }

    /// Whether `p` (m, frame W) is in the solid (boundary included).
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        self.evaluator().contains(p)
    }

    /// A conservative signed distance at `p` (m): see [`Evaluator::distance_bound`].
    pub fn distance_bound(&self, p: &Point3<f64>) -> f64 {
        self.evaluator().distance_bound(p)
    }

    /// How the closed box `cell` meets the solid: see [`Evaluator::classify`].
    pub fn classify(&self, cell: &Aabb) -> Occupancy {
        self.evaluator().classify(cell)
    }

    /// A box (m, frame W) holding the solid: a primitive's box moved by its pose (exact for
    /// a ball), the union of both for `∪`, the common part for `∩`, the first operand's for
    /// `−`. `None` when the boxes show the solid to be empty (an intersection of apart parts).
    pub fn bounding_box(&self) -> Option<Aabb> {
        let mut boxes: Vec<Option<Aabb>> = Vec::with_capacity(self.nodes.len());
        for n in &self.nodes {
            let b = match n {
                Node::Leaf { shape, pose } => Some(match shape.ball_radius() {
                    Some(r) => {
                        let c = Point3::from(pose.translation);
                        Aabb::new_unchecked(c - Vector3::repeat(r), c + Vector3::repeat(r))
                    }
                    None => shape.local_aabb().transformed(pose),
                }),
                Node::Op { op, a, b } => {
                    let (ba, bb) =
                        (boxes.get(*a).copied().flatten(), boxes.get(*b).copied().flatten());
                    match op {
                        Op::Union => match (ba, bb) {
                            (Some(x), Some(y)) => Some(x.union(&y)),
                            (x, y) => x.or(y),
                        },
                        Op::Intersection => ba.zip(bb).and_then(|(x, y)| x.intersection(&y)),
                        Op::Difference => ba,
                    }
                }
            };
            boxes.push(b);
        }
        boxes.pop().flatten()
    }
}

/// Reusable buffers for evaluating one [`Csg`] (one per thread).
#[derive(Debug, Clone)]
pub struct Evaluator<'a> {
    csg: &'a Csg,
    values: Vec<f64>,
    intervals: Vec<(f64, f64)>,
}

impl Evaluator<'_> {
    /// A conservative signed distance at `p` (m, frame W): the primitives' exact signed
    /// distances combined by min (∪), max (∩) and `max(a, −b)` (−). It is ≤ 0 exactly on the
    /// solid, 1-Lipschitz, and its magnitude never exceeds the true distance to the surface,
    /// so the ball of that radius about `p` lies wholly inside or wholly outside.
    pub fn distance_bound(&mut self, p: &Point3<f64>) -> f64 {
        for (i, n) in self.csg.nodes.iter().enumerate() {
            let v = match n {
                Node::Leaf { shape, pose } => {
                    shape.signed_distance(&pose.inverse_transform_point(p))
                }
                Node::Op { op, a, b } => {
                    let (x, y) = (self.values[*a], self.values[*b]);
                    match op {
                        Op::Union => x.min(y),
                        Op::Intersection => x.max(y),
                        Op::Difference => x.max(-y),
                    }
                }
            };
            self.values[i] = v;
        }
        self.values.last().copied().unwrap_or(f64::INFINITY)
    }

    /// Whether `p` (m, frame W) is in the solid (boundary included).
    pub fn contains(&mut self, p: &Point3<f64>) -> bool {
        self.distance_bound(p) <= 0.0
    }

    /// How the closed box `cell` (m, frame W) meets the solid: [`Occupancy::Empty`] when no
    /// point of it is in the solid, [`Occupancy::Full`] when every point is, and
    /// [`Occupancy::Mixed`] otherwise or when the bounds cannot tell (EMPTY and FULL are
    /// certain, up to a margin of 1e-12 of the coordinates for rounding).
    pub fn classify(&mut self, cell: &Aabb) -> Occupancy {
        let (lo, hi) = self.bounds(cell);
        let c = cell.centre();
        let margin = 1e-12 * (1.0 + c.coords.amax() + cell.diagonal());
        if lo > margin {
            Occupancy::Empty
        } else if hi < -margin {
            Occupancy::Full
        } else {
            Occupancy::Mixed
        }
    }

    /// Lower and upper bounds of [`distance_bound`](Self::distance_bound) over `cell`.
    fn bounds(&mut self, cell: &Aabb) -> (f64, f64) {
        let c = cell.centre();
        let h = cell.half_extents().norm();
        for (i, n) in self.csg.nodes.iter().enumerate() {
            let v = match n {
                Node::Leaf { shape, pose } => match shape.ball_radius() {
                    // A ball: the nearest and farthest points of the box from its centre.
                    Some(r) => {
                        let o = Point3::from(pose.translation);
                        let near = o.coords.sup(&cell.lo().coords).inf(&cell.hi().coords);
                        let far = Vector3::from_fn(|k, _| {
                            if (o[k] - cell.lo()[k]).abs() > (o[k] - cell.hi()[k]).abs() {
                                cell.lo()[k]
                            } else {
                                cell.hi()[k]
                            }
                        });
                        ((o.coords - near).norm() - r, (o.coords - far).norm() - r)
                    }
                    None => {
                        let d = shape.signed_distance(&pose.inverse_transform_point(&c));
                        (d - h, d + h)
                    }
                },
                Node::Op { op, a, b } => {
                    let ((a0, a1), (b0, b1)) = (self.intervals[*a], self.intervals[*b]);
                    match op {
                        Op::Union => (a0.min(b0), a1.min(b1)),
                        Op::Intersection => (a0.max(b0), a1.max(b1)),
                        Op::Difference => (a0.max(-b1), a1.max(-b0)),
                    }
                }
            };
            self.intervals[i] = v;
        }
        self.intervals.last().copied().unwrap_or((f64::INFINITY, f64::INFINITY))
    }
}

impl Classify for Csg {
    /// The 3-D cell `[lo, hi]` as [`Csg::classify`]; any other dimension, or a non-finite or
    /// inverted cell, is MIXED (the safe answer).
    fn classify(&self, lo: &[f64], hi: &[f64]) -> Occupancy {
        let (Ok(lo), Ok(hi)) = (<[f64; 3]>::try_from(lo), <[f64; 3]>::try_from(hi)) else {
            return Occupancy::Mixed;
        };
        match Aabb::new(Point3::from(lo), Point3::from(hi)) {
            Ok(cell) => Csg::classify(self, &cell),
            Err(_) => Occupancy::Mixed,
        }
    }
}

#[cfg(test)]
#[path = "csg/tests.rs"]
mod tests;
