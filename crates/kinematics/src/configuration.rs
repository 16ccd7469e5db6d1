//! Moving in configuration space: `q ⊕ v` (integrate) and `q₁ ⊖ q₀` (difference), joint by joint
//! through each kind's exponential, and clamping to the limits.

use linkwork_description::{JointKind, Model};
use linkwork_geometry::trig::sin_cos;
use linkwork_geometry::{Motion, Pose, Vector3, quaternion, rotation, se3};

/// `out = q ⊕ v`: the configuration reached from `q` (len nq) by moving with the constant
/// velocity `v` (len nv) for unit time. Revolute and prismatic coordinates add; continuous ones
/// turn on the circle; planar and free-flyer joints follow the screw of their body-frame twist,
/// and a free flyer's quaternion is given the sign that keeps it on the side of `q`'s
/// (Pinocchio's choice: the same numbers as its `integrate`).
///
/// # Panics
/// If a vector has the wrong length.
pub fn integrate(model: &Model, q: &[f64], v: &[f64], out: &mut [f64]) {
    assert_eq!(q.len(), model.nq(), "q must have length nq");
    assert_eq!(out.len(), model.nq(), "out must have length nq");
    assert_eq!(v.len(), model.nv(), "v must have length nv");
    for j in model.joints() {
        let (iq, iv) = (j.idx_q, j.idx_v);
        match j.kind {
            JointKind::Universe => {}
            JointKind::Revolute(_) | JointKind::Prismatic(_) => out[iq] = q[iq] + v[iv],
            JointKind::Continuous(_) => {
                let (s, c) = sin_cos(v[iv]);
                let (c0, s0) = (q[iq], q[iq + 1]);
                let n = (c0 * c0 + s0 * s0).sqrt();
                out[iq] = (c0 * c - s0 * s) / n;
                out[iq + 1] = (s0 * c + c0 * s) / n;
            }
            JointKind::Planar { .. } => {
                let theta = q[iq + 3].atan2(q[iq + 2]);
                let x0 = Pose::new(rotation::rot_z(theta), Vector3::new(q[iq], q[iq + 1], 0.0));
                let twist = Motion::new(
                    Vector3::new(v[iv], v[iv + 1], 0.0),
                    Vector3::new(0.0, 0.0, v[iv + 2]),
                );
                let x1 = x0 * se3::exp(&twist);
                let (s, c) = (x1.rotation.matrix()[(1, 0)], x1.rotation.matrix()[(0, 0)]);
                out[iq..iq + 4].copy_from_slice(&[x1.translation.x, x1.translation.y, c, s]);
            }
            JointKind::FreeFlyer => {
                let x0 = j.kind.transform(&q[iq..iq + 7]);
                let twist = Motion::new(
                    Vector3::new(v[iv], v[iv + 1], v[iv + 2]),
                    Vector3::new(v[iv + 3], v[iv + 4], v[iv + 5]),
                );
                let x1 = x0 * se3::exp(&twist);
                let r = quaternion::quaternion_from_rotation(&x1.rotation);
                // q and −q are the same rotation: keep the one on q₀'s side (as Pinocchio), so
                // that a configuration integrated in small steps changes continuously.
                let q0 = &q[iq + 3..iq + 7];
                let side = r.i * q0[0] + r.j * q0[1] + r.k * q0[2] + r.w * q0[3];
                let sign = if side < 0.0 { -1.0 } else { 1.0 };
                out[iq..iq + 7].copy_from_slice(&[
                    x1.translation.x,
                    x1.translation.y,
                    x1.translation.z,
                    sign * r.i,
                    sign * r.j,
                    sign * r.k,
                    sign * r.w,
                ]);
            }
        }
    }
}

/// `out = q₁ ⊖ q₀`: the velocity (len nv) that [`integrate`]s `q₀` into `q₁` in unit time
/// (angles of continuous joints by the shorter way round).
///
/// # Panics
/// If a vector has the wrong length.
pub fn difference(model: &Model, q0: &[f64], q1: &[f64], out: &mut [f64]) {
    assert_eq!(q0.len(), model.nq(), "q0 must have length nq");
    assert_eq!(q1.len(), model.nq(), "q1 must have length nq");
    assert_eq!(out.len(), model.nv(), "out must have length nv");
    for j in model.joints() {
        let (iq, iv) = (j.idx_q, j.idx_v);
        match j.kind {
            JointKind::Universe => {}
            JointKind::Revolute(_) | JointKind::Prismatic(_) => out[iv] = q1[iq] - q0[iq],
            JointKind::Continuous(_) => {
                // angle of (q1 relative to q0) on the circle.
                let (c0, s0, c1, s1) = (q0[iq], q0[iq + 1], q1[iq], q1[iq + 1]);
                out[iv] = (c0 * s1 - s0 * c1).atan2(c0 * c1 + s0 * s1);
            }
            JointKind::Planar { .. } => {
                let pose = |q: &[f64]| {
                    Pose::new(
                        rotation::rot_z(q[iq + 3].atan2(q[iq + 2])),
                        Vector3::new(q[iq], q[iq + 1], 0.0),
                    )
                };
                let twist = se3::log(&pose(q0).inverse_mul(&pose(q1)));
                out[iv..iv + 3].copy_from_slice(&[twist.linear.x, twist.linear.y, twist.angular.z]);
            }
            JointKind::FreeFlyer => {
                let (x0, x1) =
                    (j.kind.transform(&q0[iq..iq + 7]), j.kind.transform(&q1[iq..iq + 7]));
                let twist = se3::log(&x0.inverse_mul(&x1));
                out[iv..iv + 6].copy_from_slice(twist.to_vector6().as_slice());
            }
        }
    }
}

/// Clamps the bounded coordinates of `q` (len nq) into the model's limits (revolute and
/// prismatic joints; unit-norm parts are left to [`integrate`]).
pub fn clamp_to_limits(model: &Model, q: &mut [f64]) {
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    for j in model.joints() {
        if let JointKind::Revolute(_) | JointKind::Prismatic(_) = j.kind {
            q[j.idx_q] = q[j.idx_q].clamp(lo[j.idx_q], hi[j.idx_q]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_description::{robots, urdf::UrdfOptions};
    use linkwork_geometry::random::Rng;

    #[test]
    fn difference_inverts_integrate() {
        let mut rng = Rng::seed_from_u64(41);
        for name in ["biped", "two_link", "puma560"] {
            let model = robots::load(name, &UrdfOptions::floating()).unwrap().model;
            let (mut q1, mut d) = (vec![0.0; model.nq()], vec![0.0; model.nv()]);
            for _ in 0..200 {
                let q0 = model.random_configuration(&mut rng);
                let v: Vec<f64> = (0..model.nv()).map(|_| rng.uniform_range(-1.0, 1.0)).collect();
                integrate(&model, &q0, &v, &mut q1);
                difference(&model, &q0, &q1, &mut d);
                for (a, b) in d.iter().zip(&v) {
                    assert!((a - b).abs() < 1e-12, "{name}");
                }
            }
        }
    }
}
