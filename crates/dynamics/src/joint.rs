//! Joint motion subspaces `S` in the joint (child) frame, specialised so that the recursions
//! touch only the entries that are not zero.
//!
//! A revolute joint about the joint frame's x, y or z axis has `S = e_{3+a}` and a prismatic one
//! `S = e_a` (linear first): `S·q̇` sets one component, `Sᵀ·f` reads one, `I·S` is a column of the
//! inertia. These are the joints of nearly every URDF (Pinocchio's `JointModelRX/RY/RZ/PX/PY/PZ`).
//! Other axes keep one general column; planar and free-flyer joints keep all their columns.

use linkwork_description::{JointAxis, JointKind};
use linkwork_geometry::{Force, Matrix3, Motion, Vector3};

use crate::inertia::cross_unit;

/// What a joint's motion subspace looks like.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Shape {
    /// The universe: no motion.
    Empty,
    /// `S = e_k` (k < 3: translation along axis k; else rotation about axis k − 3).
    Unit,
    /// One general column `[v; ω]`.
    Column,
    /// A planar joint: `[[u w 0]; [0 0 n]]` for the plane basis columns `u, w, n`.
    Planar,
    /// A free flyer: `S = 𝟙₆` (the body twist).
    Free,
}

/// The motion subspace of one joint.
///
/// A plain struct rather than an enum with payloads: every field holds valid numbers for every
/// shape (the unit column of a `Unit` joint is in `first`, the basis is the identity unless
/// planar). With an enum the optimiser evaluated the `Column` arm's arithmetic on the bits of a
/// `Unit` index — subnormal floats — and the ABA spent half its time in microcode assists.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Subspace {
    pub(crate) shape: Shape,
    /// `k` of a `Unit` joint (0 otherwise).
    pub(crate) unit: usize,
    /// The first column of `S` (zero for the universe).
    pub(crate) first: Motion,
    /// The plane basis of a planar joint (identity otherwise).
    pub(crate) basis: Matrix3<f64>,
}

#[inline(always)]
pub(crate) fn force_component(f: &Force, k: usize) -> f64 {
    if k < 3 { f.linear[k] } else { f.angular[k - 3] }
}

impl Subspace {
    pub(crate) fn of(kind: &JointKind) -> Subspace {
        let unit = |a: &JointAxis, offset: usize| match a {
            JointAxis::X => Some(offset),
            JointAxis::Y => Some(offset + 1),
            JointAxis::Z => Some(offset + 2),
            JointAxis::Other(_) => None,
        };
        let z = Vector3::zeros();
        let make = |shape, unit, first| Subspace { shape, unit, first, basis: Matrix3::identity() };
        match kind {
            JointKind::Universe => make(Shape::Empty, 0, Motion::zero()),
            JointKind::Revolute(a) | JointKind::Continuous(a) => match unit(a, 3) {
                Some(k) => make(Shape::Unit, k, Motion::unit(k)),
                None => make(Shape::Column, 0, Motion::new(z, a.unit().into_inner())),
            },
            JointKind::Prismatic(a) => match unit(a, 0) {
                Some(k) => make(Shape::Unit, k, Motion::unit(k)),
                None => make(Shape::Column, 0, Motion::new(a.unit().into_inner(), z)),
            },
            JointKind::Planar { basis } => {
                let b = *basis.matrix();
                Subspace {
                    shape: Shape::Planar,
                    unit: 0,
                    first: Motion::new(b.column(0).into(), z),
                    basis: b,
                }
            }
            JointKind::FreeFlyer => make(Shape::Free, 0, Motion::unit(0)),
        }
    }

    /// `Some(k)` if `S = e_k`.
    #[inline(always)]
    pub(crate) fn unit_index(&self) -> Option<usize> {
        (self.shape == Shape::Unit).then_some(self.unit)
    }

    /// Column `k` of `S`.
    #[inline(always)]
    pub(crate) fn column(&self, k: usize) -> Motion {
        match self.shape {
            Shape::Empty | Shape::Unit | Shape::Column => self.first,
            Shape::Planar if k < 2 => Motion::new(self.basis.column(k).into(), Vector3::zeros()),
            Shape::Planar => Motion::new(Vector3::zeros(), self.basis.column(2).into()),
            Shape::Free => Motion::unit(k),
        }
    }

    /// `m += S · v` (`v`: the joint's slice, len nv).
    #[inline(always)]
    pub(crate) fn add_motion(&self, m: &mut Motion, v: &[f64]) {
        let k = self.unit;
        match self.shape {
            Shape::Empty => {}
            Shape::Unit => {
                if k < 3 {
                    m.linear[k] += v[0];
                } else {
                    m.angular[k - 3] += v[0];
                }
            }
            Shape::Column => {
                m.linear += self.first.linear * v[0];
                m.angular += self.first.angular * v[0];
            }
            Shape::Planar => {
                let b = &self.basis;
                m.linear += b.column(0) * v[0] + b.column(1) * v[1];
                m.angular += b.column(2) * v[2];
            }
            Shape::Free => {
                m.linear += Vector3::new(v[0], v[1], v[2]);
                m.angular += Vector3::new(v[3], v[4], v[5]);
            }
        }
    }

    /// `vel × (S · v)`: the velocity-product acceleration of the joint.
    #[inline(always)]
    pub(crate) fn cross(&self, vel: &Motion, v: &[f64]) -> Motion {
        let k = self.unit;
        match self.shape {
            Shape::Empty => Motion::zero(),
            Shape::Unit if k >= 3 => Motion {
                linear: cross_unit(&vel.linear, k - 3, v[0]),
                angular: cross_unit(&vel.angular, k - 3, v[0]),
            },
            Shape::Unit => {
                Motion { linear: cross_unit(&vel.angular, k, v[0]), angular: Vector3::zeros() }
            }
            _ => {
                let mut m = Motion::zero();
                self.add_motion(&mut m, v);
                vel.cross(&m)
            }
        }
    }

    /// `out = Sᵀ · f` (`out`: len nv).
    #[inline(always)]
    pub(crate) fn transpose_force(&self, f: &Force, out: &mut [f64]) {
        match self.shape {
            Shape::Empty => {}
            Shape::Unit => out[0] = force_component(f, self.unit),
            Shape::Column => out[0] = self.first.dot(f),
            Shape::Planar => {
                let b = &self.basis;
                out[0] = b.column(0).dot(&f.linear);
                out[1] = b.column(1).dot(&f.linear);
                out[2] = b.column(2).dot(&f.angular);
            }
            Shape::Free => {
                out[..3].copy_from_slice(f.linear.as_slice());
                out[3..6].copy_from_slice(f.angular.as_slice());
            }
        }
    }

    /// `S_kᵀ · f` for one column.
    #[inline(always)]
    pub(crate) fn column_dot(&self, k: usize, f: &Force) -> f64 {
        match self.shape {
            Shape::Empty => 0.0,
            Shape::Unit => force_component(f, self.unit),
            Shape::Column => self.first.dot(f),
            Shape::Planar => self.column(k).dot(f),
            Shape::Free => force_component(f, k),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    #[test]
    fn specialised_products_equal_the_dense_ones() {
        let mut rng = Rng::seed_from_u64(3);
        let kinds = [
            JointKind::Revolute(JointAxis::X),
            JointKind::Revolute(JointAxis::Y),
            JointKind::Revolute(JointAxis::Z),
            JointKind::Revolute(JointAxis::Other(rng.unit_vector3())),
            JointKind::Prismatic(JointAxis::X),
            JointKind::Prismatic(JointAxis::Y),
            JointKind::Prismatic(JointAxis::Z),
            JointKind::Prismatic(JointAxis::Other(rng.unit_vector3())),
            JointKind::FreeFlyer,
            JointKind::Planar { basis: rng.rotation() },
        ];
        for kind in &kinds {
            let s = Subspace::of(kind);
            let nv = kind.nv();
            let v: Vec<f64> = (0..nv).map(|_| rng.uniform() - 0.5).collect();
            let dense = linkwork_kinematics::joint::motion(kind, &v);
            let mut m = Motion::zero();
            s.add_motion(&mut m, &v);
            assert_eq!(m, dense, "{kind:?}");
            let vel = rng.motion(1.0);
            let d = (s.cross(&vel, &v) - vel.cross(&dense)).to_vector6().abs().max();
            assert!(d < 1e-15, "{kind:?}");
            let f = rng.force(1.0);
            let mut out = [0.0; 6];
            s.transpose_force(&f, &mut out[..nv]);
            for k in 0..nv {
                let col = linkwork_kinematics::joint::subspace(kind, k);
                assert_eq!(s.column(k), col);
                assert!((out[k] - col.dot(&f)).abs() < 1e-15);
                assert!((s.column_dot(k, &f) - col.dot(&f)).abs() < 1e-15);
            }
        }
    }
}
