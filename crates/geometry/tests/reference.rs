//! Checks against independent implementations: scipy's `Rotation` (Euler angles in all 24
//! conventions, quaternions, rotation vectors, slerp) and Pinocchio (SE(3) exp/log, adjoint
//! actions, spatial cross products, inertia). The fixtures are written by
//! `cargo xtask oracle geometry` (xtask/oracle/geometry.py).
#![allow(missing_docs, clippy::unwrap_used)]

use std::f64::consts::PI;

use linkwork_geometry::{
    EulerSequence, Force, Inertia, Matrix6, Motion, Pose, Rotation3, Vector6, quaternion, rotation,
    se3, so3,
};
use linkwork_testkit::{MaxAbs, array, fixture, floats, matrix, matrix3, max_diff, num, vector3};
use serde_json::Value;

fn load(name: &str) -> Value {
    fixture("geometry", name)
}

fn v6(v: &Value) -> Vector6<f64> {
    Vector6::from_column_slice(&floats(v))
}

fn m6(v: &Value) -> Matrix6<f64> {
    let m = matrix(v);
    Matrix6::from_fn(|r, c| m[(r, c)])
}

fn rot(v: &Value) -> Rotation3<f64> {
    rotation::rotation_from_matrix(&matrix3(v)).unwrap()
}

fn pose(v: &Value) -> Pose {
    Pose::new(rot(&v["rotation"]), vector3(&v["translation"]))
}

/// Angles equal up to a multiple of 2π.
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

#[test]
fn euler_angles_agree_with_scipy_in_all_24_conventions() {
    let data = load("scipy_rotations.json");
    let cases = array(&data["euler"], 24);
    for case in cases {
        let name = case["sequence"].as_str().unwrap();
        let seq: EulerSequence = name.parse().unwrap();
        // Angles → matrix.
        for s in array(&case["from_euler"], 40) {
            let angles = floats(&s["angles"]);
            let r = seq.to_rotation([angles[0], angles[1], angles[2]]).unwrap();
            let want = matrix3(&s["matrix"]);
            assert!((r.matrix() - want).max_abs() < 1e-14, "{name}: {r} vs {want}");
        }
        // Matrix → angles, the same branch as scipy.
        for s in array(&case["as_euler"], 40) {
            let d = seq.from_rotation(&rot(&s["matrix"]));
            let want = floats(&s["angles"]);
            assert!(!d.gimbal_lock);
            for (got, want) in d.angles.iter().zip(&want) {
                assert!(angle_diff(*got, *want) < 1e-12, "{name}: {:?} vs {want:?}", d.angles);
            }
        }
        // At gimbal lock: the same documented choice as scipy (third angle zero).
        for s in array(&case["gimbal_lock"], 10) {
            let r = rot(&s["matrix"]);
            let d = seq.from_rotation(&r);
            let want = floats(&s["angles"]);
            assert!(d.gimbal_lock, "{name}");
            for (got, want) in d.angles.iter().zip(&want) {
                assert!(
                    angle_diff(*got, *want) < 1e-12,
                    "{name}: {:?} vs scipy {want:?}",
                    d.angles
                );
            }
        }
    }
}

#[test]
fn quaternions_and_rotation_vectors_agree_with_scipy() {
    let data = load("scipy_rotations.json");
    for s in array(&data["quaternions"], 54) {
        let r = rot(&s["matrix"]);
        let q = quaternion::quaternion_from_rotation(&r);
        let want = floats(&s["quaternion_xyzw"]);
        let got = quaternion::quaternion_to_xyzw(&q);
        // Both canonical (w ≥ 0); at exactly π the sign of the vector part is a free choice.
        let same =
            max_diff(&got, &want).min(max_diff(&got, &want.iter().map(|x| -x).collect::<Vec<_>>()));
        assert!(same < 1e-15, "{got:?} vs {want:?}");
        let rotvec = so3::log(&r);
        let want = vector3(&s["rotvec"]);
        let flipped = (rotvec + want).norm();
        assert!((rotvec - want).norm().min(flipped) < 1e-12, "{rotvec} vs {want}");
        assert!(((so3::exp(&rotvec).matrix()) - r.matrix()).max_abs() < 1e-15);
    }
}

#[test]
fn slerp_agrees_with_scipy() {
    let data = load("scipy_rotations.json");
    for s in array(&data["slerp"], 20) {
        let q = |k: &str| {
            let x = floats(&s[k]);
            quaternion::quaternion_from_xyzw([x[0], x[1], x[2], x[3]]).unwrap()
        };
        let (q0, q1) = (q("q0_xyzw"), q("q1_xyzw"));
        let matrices = array(&s["matrices"], 1);
        assert_eq!(matrices.len(), floats(&s["t"]).len());
        for (t, m) in floats(&s["t"]).iter().zip(matrices) {
            let got = quaternion::slerp(&q0, &q1, *t).to_rotation_matrix();
            assert!((got.matrix() - matrix3(m)).max_abs() < 1e-14, "t = {t}");
        }
    }
}

#[test]
fn spatial_algebra_agrees_with_pinocchio() {
    let data = load("pinocchio_spatial.json");
    let samples = array(&data["samples"], 30);
    for s in samples {
        let x = pose(&s["pose"]);
        let v = Motion::from_vector6(&v6(&s["motion"]));
        let w = Motion::from_vector6(&v6(&s["motion2"]));
        let fo = Force::from_vector6(&v6(&s["force"]));
        let i = &s["inertia"];
        let inertia =
            Inertia::new(num(&i["mass"]), vector3(&i["com"]), matrix3(&i["inertia_com"])).unwrap();
        let close6 = |got: Vector6<f64>, key: &str| {
            let want = v6(&s[key]);
            assert!((got - want).max_abs() < 1e-13, "{key}: {got} vs {want}");
        };
        close6(x.act_motion(&v).to_vector6(), "act_motion");
        close6(x.inv_act_motion(&v).to_vector6(), "act_inv_motion");
        close6(x.act_force(&fo).to_vector6(), "act_force");
        close6(x.inv_act_force(&fo).to_vector6(), "act_inv_force");
        close6(v.cross(&w).to_vector6(), "motion_cross_motion");
        close6(v.cross_force(&fo).to_vector6(), "motion_cross_force");
        close6(inertia.mul_motion(&v).to_vector6(), "inertia_times_motion");
        close6(se3::log(&x).to_vector6(), "log6_of_pose");
        let close_m6 = |got: Matrix6<f64>, key: &str| {
            let want = m6(&s[key]);
            assert!((got - want).max_abs() < 1e-13, "{key}: {got} vs {want}");
        };
        close_m6(x.adjoint_matrix(), "adjoint");
        close_m6(inertia.matrix(), "inertia_matrix");
        close_m6(x.act_inertia(&inertia).matrix(), "act_inertia_matrix");
        let twist = Motion::from_vector6(&v6(&s["twist"]));
        let e = se3::exp(&twist);
        let want = pose(&s["exp6"]);
        assert!((e.to_matrix4() - want.to_matrix4()).max_abs() < 1e-13);
        assert!((so3::log(&x.rotation) - vector3(&s["log3_of_rotation"])).norm() < 1e-13);
    }
}
