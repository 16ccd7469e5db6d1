//! Joint transforms and motion subspaces on lanes: the batched counterparts of
//! `linkwork_kinematics::joint::transform` and of `crate::joint::Subspace`'s products.

use linkwork_description::{JointAxis, JointKind};
use linkwork_geometry::trig::sin_cos_lanes;
use linkwork_geometry::{Pose, Vector3};

use super::lanes::{Lane, M6, V3, X3, add, lanes, mul};
use crate::joint::{Shape, Subspace};

/// `X_parent_J(q)` per lane, for a joint whose coordinates are `q` (one lane each). Revolute,
/// continuous and prismatic joints about the frame's axes are computed on lanes; a general axis,
/// a planar or a free-flyer joint lane by lane by the scalar transform (one such joint per
/// robot, usually the root).
#[inline(always)]
pub(crate) fn transform<const N: usize>(
    kind: &JointKind,
    placement: &Pose,
    q: &[Lane<N>],
) -> X3<N> {
    match kind {
        JointKind::Revolute(axis @ (JointAxis::X | JointAxis::Y | JointAxis::Z)) => {
            let (mut s, mut c) = ([0.0; N], [0.0; N]);
            sin_cos_lanes(&q[0], &mut s, &mut c);
            rotate(placement, axis, s, c)
        }
        JointKind::Continuous(axis @ (JointAxis::X | JointAxis::Y | JointAxis::Z)) => {
            let (c, s) = (q[0], q[1]);
            let n: Lane<N> = lanes!(|i| (c[i] * c[i] + s[i] * s[i]).sqrt());
            rotate(placement, axis, lanes!(|i| s[i] / n[i]), lanes!(|i| c[i] / n[i]))
        }
        JointKind::Prismatic(axis) => {
            let r = placement.rotation.matrix();
            let dir: Vector3<f64> = match axis {
                JointAxis::X => r.column(0).into_owned(),
                JointAxis::Y => r.column(1).into_owned(),
                JointAxis::Z => r.column(2).into_owned(),
                JointAxis::Other(a) => r * a.into_inner(),
            };
            let mut x = X3::splat(placement);
            for k in 0..3 {
                x.p.0[k] = lanes!(|i| placement.translation[k] + dir[k] * q[0][i]);
            }
            x
        }
        _ => {
            let mut x = X3::identity();
            let mut coords = [0.0; 7];
            let nq = kind.nq();
            for lane in 0..N {
                for k in 0..nq {
                    coords[k] = q[k][lane];
                }
                x.set_lane(
                    lane,
                    &linkwork_kinematics::joint::transform(kind, placement, &coords[..nq]),
                );
            }
            x
        }
    }
}

/// `R_placement · R_axis(θ)` from `(sin θ, cos θ)` lanes, the columns as the scalar `rotate`
/// forms them.
#[inline(always)]
fn rotate<const N: usize>(placement: &Pose, axis: &JointAxis, s: Lane<N>, c: Lane<N>) -> X3<N> {
    let r = placement.rotation.matrix();
    // Columns a·c + b·s and b·c − a·s for the placement's constant columns a, b (written out:
    // closures were not inlined in the SIMD context).
    let (ia, ib) = match axis {
        JointAxis::X => (1, 2),
        JointAxis::Y => (2, 0),
        _ => (0, 1),
    };
    let (a, b) = (r.column(ia).into_owned(), r.column(ib).into_owned());
    let mut x = X3::splat(placement);
    for k in 0..3 {
        for i in 0..N {
            x.r.0[3 * ia + k][i] = a[k] * c[i] + b[k] * s[i];
            x.r.0[3 * ib + k][i] = b[k] * c[i] - a[k] * s[i];
        }
    }
    x
}
/// `x × (e_a s)` for unit axis `a` and a lane `s`.
#[inline(always)]
fn cross_axis<const N: usize>(x: &V3<N>, a: usize, s: Lane<N>) -> V3<N> {
    let x = &x.0;
    let z = [0.0; N];
    match a {
        0 => V3([z, mul(x[2], s), lanes!(|i| -(x[1][i] * s[i]))]),
        1 => V3([lanes!(|i| -(x[2][i] * s[i])), z, mul(x[0], s)]),
        _ => V3([mul(x[1], s), lanes!(|i| -(x[0][i] * s[i])), z]),
    }
}

/// `m += S · v` (`v`: the joint's lanes, one per column).
#[inline(always)]
pub(crate) fn add_motion<const N: usize>(s: &Subspace, m: &mut M6<N>, v: &[Lane<N>]) {
    match s.shape {
        Shape::Empty => {}
        Shape::Unit => {
            let x = m.get_mut(s.unit);
            *x = add(*x, v[0]);
        }
        Shape::Free => {
            for k in 0..6 {
                let x = m.get_mut(k);
                *x = add(*x, v[k]);
            }
        }
        _ => {
            for (k, vk) in v.iter().enumerate() {
                m.add_const_scaled(&s.column(k), *vk);
            }
        }
    }
}

/// `vel × (S · v)`.
#[inline(always)]
pub(crate) fn cross<const N: usize>(s: &Subspace, vel: &M6<N>, v: &[Lane<N>]) -> M6<N> {
    match s.shape {
        Shape::Empty => M6::zero(),
        Shape::Unit if s.unit >= 3 => M6 {
            lin: cross_axis(&vel.lin, s.unit - 3, v[0]),
            ang: cross_axis(&vel.ang, s.unit - 3, v[0]),
        },
        Shape::Unit => M6 { lin: cross_axis(&vel.ang, s.unit, v[0]), ang: V3::zero() },
        _ => {
            let mut m = M6::zero();
            add_motion(s, &mut m, v);
            vel.cross(&m)
        }
    }
}

/// `Sᵀ f` for column `k`.
#[inline(always)]
pub(crate) fn column_dot<const N: usize>(s: &Subspace, k: usize, f: &M6<N>) -> Lane<N> {
    match s.shape {
        Shape::Empty => [0.0; N],
        Shape::Unit => f.get(s.unit),
        Shape::Free => f.get(k),
        _ => f.dot_const(&s.column(k)),
    }
}

/// Column `k` of the joint's `S` in the world, `X_WJ · S_k` for the joint frame's world
/// placement `x`: a rotation about axis `a` is `[p × r_a; r_a]` and a translation `[r_a; 0]`
/// (`r_a` the rotation's column).
#[inline(always)]
pub(crate) fn world_column<const N: usize>(s: &Subspace, k: usize, x: &X3<N>) -> M6<N> {
    let r = &x.r.0;
    match s.shape {
        Shape::Unit | Shape::Free => {
            let unit = if s.shape == Shape::Unit { s.unit } else { k };
            let a = unit % 3;
            let col = V3([r[3 * a], r[3 * a + 1], r[3 * a + 2]]);
            if unit >= 3 {
                M6 { lin: x.p.cross(&col), ang: col }
            } else {
                M6 { lin: col, ang: V3::zero() }
            }
        }
        _ => {
            let c = s.column(k);
            let ang = x.r.mul(&V3::splat(&c.angular));
            M6 { lin: x.r.mul(&V3::splat(&c.linear)).add(&x.p.cross(&ang)), ang }
        }
    }
}
