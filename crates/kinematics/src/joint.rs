//! Joint motions specialised by kind: the pose `placement · X_J(q)`, the motion subspace `S`
//! (constant in the joint's own frame for every kind), and `S · q̇`. The kernels that
//! `linkwork-dynamics` shares are public; they do no checks (a slice of the wrong length panics
//! on indexing).
//!
//! Velocities are expressed in the joint (child) frame, linear part first, as in Pinocchio:
//! revolute `S = [0; a]`, prismatic `S = [a; 0]`, planar `S = [[u w 0]; [0 0 n]]` (body-frame
//! in-plane velocity and rate about the normal), free flyer `S = 𝟙` (body twist).

use linkwork_description::{JointAxis, JointKind};
use linkwork_geometry::trig::sin_cos;
use linkwork_geometry::{Motion, Pose, Rotation3, Vector3};
use nalgebra::Matrix3;

/// `placement · X_J(q)` for a joint's slice `q` (len `kind.nq()`), with the coordinate axes
/// done as column combinations (12 multiplications instead of a matrix product).
#[inline(always)]
pub fn transform(kind: &JointKind, placement: &Pose, q: &[f64]) -> Pose {
    match kind {
        JointKind::Universe => *placement,
        JointKind::Revolute(axis) => rotate(placement, axis, sin_cos(q[0])),
        JointKind::Continuous(axis) => {
            let (c, s) = (q[0], q[1]);
            let n = (c * c + s * s).sqrt();
            rotate(placement, axis, (s / n, c / n))
        }
        JointKind::Prismatic(axis) => {
            let r = placement.rotation.matrix();
            let shift = match axis {
                JointAxis::X => r.column(0) * q[0],
                JointAxis::Y => r.column(1) * q[0],
                JointAxis::Z => r.column(2) * q[0],
                JointAxis::Other(a) => r * (a.into_inner() * q[0]),
            };
            Pose { rotation: placement.rotation, translation: placement.translation + shift }
        }
        _ => placement * &kind.transform(q),
    }
}

#[inline(always)]
fn rotate(placement: &Pose, axis: &JointAxis, (s, c): (f64, f64)) -> Pose {
    let r = placement.rotation.matrix();
    let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
    let m = match axis {
        JointAxis::X => Matrix3::from_columns(&[c0.into_owned(), c1 * c + c2 * s, c2 * c - c1 * s]),
        JointAxis::Y => Matrix3::from_columns(&[c0 * c - c2 * s, c1.into_owned(), c0 * s + c2 * c]),
        JointAxis::Z => Matrix3::from_columns(&[c0 * c + c1 * s, c1 * c - c0 * s, c2.into_owned()]),
        JointAxis::Other(a) => {
            let angle = s.atan2(c);
            return Pose {
                rotation: placement.rotation * linkwork_geometry::rotation::rot_unit_axis(a, angle),
                translation: placement.translation,
            };
        }
    };
    Pose { rotation: Rotation3::from_matrix_unchecked(m), translation: placement.translation }
}

/// Column `k` (`k <` `kind.nv()`) of the joint's motion subspace `S` (in the joint frame,
/// linear first).
#[inline(always)]
pub fn subspace(kind: &JointKind, k: usize) -> Motion {
    let z = Vector3::zeros();
    match kind {
        JointKind::Universe => Motion::zero(),
        JointKind::Revolute(a) | JointKind::Continuous(a) => Motion::new(z, a.unit().into_inner()),
        JointKind::Prismatic(a) => Motion::new(a.unit().into_inner(), z),
        JointKind::Planar { basis } => {
            let b = basis.matrix();
            match k {
                0 => Motion::new(b.column(0).into_owned(), z),
                1 => Motion::new(b.column(1).into_owned(), z),
                _ => Motion::new(z, b.column(2).into_owned()),
            }
        }
        JointKind::FreeFlyer => Motion::unit(k),
    }
}

/// `S · q̇` for the joint's slice `v` of the velocity (len `kind.nv()`): the joint's spatial
/// velocity in its own frame, linear first.
#[inline(always)]
pub fn motion(kind: &JointKind, v: &[f64]) -> Motion {
    match kind {
        JointKind::Universe => Motion::zero(),
        JointKind::Revolute(a) | JointKind::Continuous(a) => {
            Motion::new(Vector3::zeros(), a.unit().into_inner() * v[0])
        }
        JointKind::Prismatic(a) => Motion::new(a.unit().into_inner() * v[0], Vector3::zeros()),
        JointKind::Planar { basis } => {
            let b = basis.matrix();
            Motion::new(b.column(0) * v[0] + b.column(1) * v[1], b.column(2) * v[2])
        }
        JointKind::FreeFlyer => {
            Motion::new(Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]))
        }
    }
}

/// A joint placement's rotation as FK applies it: the identity, a signed permutation of the axes
/// (the ±90° rotations of DH-derived and most hand-written URDFs, applied as column swaps), or a
/// general matrix product.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum PlacementRotation {
    Identity,
    /// Column `k` of the rotation is `sign · e_axis` for `[(axis, sign); 3]`.
    Signed([(usize, f64); 3]),
    General,
}

impl PlacementRotation {
    /// Classifies `r`; entries within 1e-15 of 0 or ±1 count as exact (`cos(π/2)` in floating
    /// point is 6e-17), so the fast path differs from the product by rounding only.
    pub(crate) fn of(r: &Rotation3<f64>) -> Self {
        let m = r.matrix();
        let mut cols = [(0usize, 0.0f64); 3];
        for (k, col) in cols.iter_mut().enumerate() {
            let c = m.column(k);
            let Some(axis) = (0..3).find(|&i| (c[i].abs() - 1.0).abs() <= 1e-15) else {
                return PlacementRotation::General;
            };
            if (0..3).any(|i| i != axis && c[i].abs() > 1e-15) {
                return PlacementRotation::General;
            }
            *col = (axis, c[axis].signum());
        }
        if cols == [(0, 1.0), (1, 1.0), (2, 1.0)] {
            PlacementRotation::Identity
        } else {
            PlacementRotation::Signed(cols)
        }
    }
}

/// `X_W,parent · placement` with the placement's rotation applied per its class.
#[inline(always)]
fn pre_compose(parent: &Pose, placement: &Pose, class: PlacementRotation) -> Pose {
    let translation = parent.translation + parent.rotation * placement.translation;
    let rotation = match class {
        PlacementRotation::Identity => parent.rotation,
        PlacementRotation::Signed(c) => {
            let m = parent.rotation.matrix();
            Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
                m.column(c[0].0) * c[0].1,
                m.column(c[1].0) * c[1].1,
                m.column(c[2].0) * c[2].1,
            ]))
        }
        PlacementRotation::General => parent.rotation * placement.rotation,
    };
    Pose { rotation, translation }
}

/// `(placement · X_J(q), X_W,parent · placement · X_J(q))`: the joint in its parent and in the
/// world, sharing the joint's sine and cosine and skipping the placement product where `class`
/// allows.
#[inline(always)]
pub(crate) fn transforms(
    kind: &JointKind,
    placement: &Pose,
    class: PlacementRotation,
    parent: &Pose,
    q: &[f64],
) -> (Pose, Pose) {
    match kind {
        JointKind::Revolute(axis) if !matches!(axis, JointAxis::Other(_)) => {
            let sc = sin_cos(q[0]);
            let pre = pre_compose(parent, placement, class);
            (rotate(placement, axis, sc), rotate(&pre, axis, sc))
        }
        _ => {
            let local = transform(kind, placement, q);
            let world = parent * &local;
            (local, world)
        }
    }
}

/// Column `k` of a joint's Jacobian as the velocity of the world point `at` (world axes), for the
/// joint frame at `x` (`X_WJ`): `[ω × (at − t); ω]` with `ω = R a` for a revolute axis `a`,
/// `[R a; 0]` for a prismatic one, and `Ad_X S_k` moved to `at` otherwise.
#[inline(always)]
pub(crate) fn column_at(kind: &JointKind, x: &Pose, k: usize, at: &Vector3<f64>) -> Motion {
    let r = x.rotation.matrix();
    let world_axis = |a: &JointAxis| match a {
        JointAxis::X => r.column(0).into_owned(),
        JointAxis::Y => r.column(1).into_owned(),
        JointAxis::Z => r.column(2).into_owned(),
        JointAxis::Other(u) => r * u.into_inner(),
    };
    match kind {
        JointKind::Revolute(a) | JointKind::Continuous(a) => {
            let w = world_axis(a);
            Motion::new(w.cross(&(at - x.translation)), w)
        }
        JointKind::Prismatic(a) => Motion::new(world_axis(a), Vector3::zeros()),
        _ => {
            let w = x.act_motion(&subspace(kind, k));
            Motion::new(w.linear + w.angular.cross(at), w.angular)
        }
    }
}
