//! Property tests over 10⁴ seeded cases: every way of making a rotation or a pose yields an
//! orthonormal rotation with determinant +1, and the round trips between representations close.
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_geometry::random::Rng;
use linkwork_geometry::rotation::{self, orthonormal_deviation};
use linkwork_geometry::{
    EulerSequence, Matrix3, Matrix4, Motion, Pose, Rotation3, Rpy, quaternion, se3, so3,
};
use linkwork_testkit::MaxAbs;

const CASES: usize = 10_000;

fn assert_rotation(r: &Rotation3<f64>, what: &str) {
    let m = r.matrix();
    let dev = orthonormal_deviation(m);
    let det = m.determinant();
    assert!(dev < 1e-14, "{what}: R·Rᵀ − I = {dev:e}");
    assert!((det - 1.0).abs() < 1e-14, "{what}: det R = {det}");
    assert!((m * m.transpose() - Matrix3::identity()).max_abs() < 1e-14, "{what}");
}

#[test]
fn every_rotation_constructor_gives_r_rt_identity_and_unit_determinant() {
    let mut rng = Rng::seed_from_u64(2026);
    let sequences = EulerSequence::all();
    for i in 0..CASES {
        let a = rng.uniform_range(-20.0, 20.0);
        assert_rotation(&rotation::rot_x(a), "rot_x");
        assert_rotation(&rotation::rot_y(a), "rot_y");
        assert_rotation(&rotation::rot_z(a), "rot_z");
        let axis = rng.vector3(-2.0, 2.0);
        assert_rotation(&rotation::rot_axis(&axis, a).unwrap(), "rot_axis");
        assert_rotation(&so3::exp(&(axis * a)), "so3::exp");
        let rpy = Rpy::new(rng.angle(), rng.angle(), rng.angle()).unwrap();
        assert_rotation(&rpy.to_rotation(), "Rpy::to_rotation");
        let seq = sequences[i % sequences.len()];
        let angles = [rng.angle(), rng.angle(), rng.angle()];
        assert_rotation(&seq.to_rotation(angles).unwrap(), "EulerSequence::to_rotation");
        let q = rng.quaternion();
        let x = q.into_inner();
        let xyzw = quaternion::quaternion_from_xyzw([x.i, x.j, x.k, x.w]).unwrap();
        assert_rotation(&quaternion::rotation_from_quaternion(&xyzw), "quaternion");
        let q2 = rng.quaternion();
        assert_rotation(&quaternion::slerp(&q, &q2, rng.uniform()).to_rotation_matrix(), "slerp");
        let noisy =
            rng.rotation().into_inner() + Matrix3::from_fn(|_, _| rng.uniform_range(-1e-7, 1e-7));
        assert_rotation(&rotation::rotation_from_matrix(&noisy).unwrap(), "rotation_from_matrix");
        let [n, o, aa] = rotation::nao(&rng.rotation());
        assert_rotation(&rotation::from_nao(&n, &o, &aa).unwrap(), "from_nao");
        let pose = Pose::from_xyz_rpy(rng.vector3(-1.0, 1.0).into(), rpy.to_array()).unwrap();
        assert_rotation(&pose.rotation, "Pose::from_xyz_rpy");
        let mut m4: Matrix4<f64> = rng.pose(2.0).to_matrix4();
        m4[(0, 1)] += 1e-7;
        assert_rotation(&Pose::from_matrix4(&m4).unwrap().rotation, "Pose::from_matrix4");
        let twist = rng.motion(3.0);
        assert_rotation(&se3::exp(&twist).rotation, "se3::exp");
        let (p1, p2) = (rng.pose(1.0), rng.pose(1.0));
        assert_rotation(&(p1 * p2).rotation, "Pose * Pose");
        assert_rotation(&p1.inverse().rotation, "Pose::inverse");
        assert_rotation(&Pose::from_isometry(&p1.to_isometry()).rotation, "Pose::from_isometry");
    }
}

#[test]
fn representations_round_trip_through_each_other() {
    let mut rng = Rng::seed_from_u64(2027);
    for _ in 0..CASES {
        let r = rng.rotation();
        // matrix → quaternion → matrix
        let q = quaternion::quaternion_from_rotation(&r);
        assert!(rotation::angle_between(&quaternion::rotation_from_quaternion(&q), &r) < 1e-14);
        // matrix → axis–angle → matrix (the notes' versine form)
        let (axis, angle) = so3::to_axis_angle(&r);
        assert!(rotation::angle_between(&rotation::rot_unit_axis(&axis, angle), &r) < 1e-14);
        // matrix → rpy → matrix
        let rpy = Rpy::from_rotation(&r).angles;
        assert!(rotation::angle_between(&rpy.to_rotation(), &r) < 1e-14);
        // pose → twist → pose
        let x = Pose::new(r, rng.vector3(-3.0, 3.0));
        let back = se3::exp(&se3::log(&x));
        assert!(back.distance(&x).0 < 1e-12 && back.distance(&x).1 < 1e-13);
        // twist → matrix → twist
        let m = Motion::from_matrix4(&se3::log(&x).to_matrix4(), 1e-12).unwrap();
        assert!((m.to_vector6() - se3::log(&x).to_vector6()).norm() == 0.0);
    }
}
