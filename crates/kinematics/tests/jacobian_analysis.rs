//! Manipulability against the Robotics Toolbox, singularities, pseudo-inverses, the analytical
//! Jacobian against finite differences of angles, and differential motion.
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::random::Rng;
use linkwork_geometry::{EulerSequence, Rpy, quaternion};
use linkwork_kinematics::jacobian_analysis::*;
use linkwork_kinematics::*;
use linkwork_testkit::{MaxAbs, array, fixture, floats};
use nalgebra::{DMatrix, DVector, Matrix6xX};
use serde_json::Value;

fn jacobian_at(name: &str, q: &[f64], reference: Reference) -> Matrix6xX<f64> {
    let model = robots::load(name, &UrdfOptions::default()).unwrap().model;
    let mut data = Data::new(&model);
    let mut j = Matrix6xX::zeros(model.nv());
    compute_frame_jacobian(
        &model,
        &mut data,
        q,
        model.frame_index("tool").unwrap(),
        reference,
        &mut j,
    );
    j
}

#[test]
fn manipulability_and_singular_values_agree_with_the_robotics_toolbox() {
    let reference = fixture("description", "rtb_puma560_dh.json");
    let mut samples: Vec<&Value> = array(&reference["samples"], 20).iter().collect();
    samples.extend(array(&reference["special_configurations"], 1));
    for s in samples {
        let j = jacobian_at("puma560", &floats(&s["q"]), Reference::LocalWorldAligned);
        let m = manipulability(&j);
        let want = s["manipulability"].as_f64().unwrap();
        // At singular configurations the Toolbox's sqrt(det(J·Jᵀ)) is round-off (≈ 1e-9); the
        // product of the singular values used here is exact to 1e-17 there. Both say "zero".
        let singular = m.min_singular_value < 1e-12;
        assert!(
            (m.yoshikawa - want).abs() < 1e-12 || (singular && want < 1e-8),
            "{} vs {want}",
            m.yoshikawa
        );
        for (a, b) in m.singular_values.iter().zip(floats(&s["jacob0_singular_values"])) {
            assert!((a - b).abs() < 1e-12);
        }
        assert!(m.inverse_condition >= 0.0 && m.inverse_condition <= 1.0);
    }
}

#[test]
fn the_wrist_singularity_is_found_with_its_joints() {
    // θ5 = 0: axes 4 and 6 line up.
    let q = [0.3, 0.8, -0.5, 0.4, 0.0, 0.2];
    let j = jacobian_at("puma560", &q, Reference::LocalWorldAligned);
    let s = singularity(&j, 1e-9);
    assert_eq!(s.rank, 5);
    assert!(s.is_singular(6));
    assert_eq!(s.dependent, [3, 5], "{s:?}");
    // The lost direction is one no joint can produce: orthogonal to every column.
    let lost = nalgebra::Vector6::from_row_slice(&s.lost_directions[0]);
    assert!((lost.transpose() * &j).max_abs() < 1e-12);
    let model = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
    let mut data = Data::new(&model);
    forward_kinematics_frames(&model, &mut data, &q);
    let p = data.frame_in_world[model.frame_index("tool").unwrap()].translation;
    assert_eq!(
        classify_singularity(&s, 6, &data.joint_in_world[1].translation, &p),
        SingularityKind::Internal
    );
    // Away from it: full rank, and not singular.
    let regular = singularity(
        &jacobian_at("puma560", &[0.3, 0.8, -0.5, 0.4, 0.6, 0.2], Reference::LocalWorldAligned),
        1e-9,
    );
    assert_eq!(regular.rank, 6);
    assert!(regular.dependent.is_empty());
    assert_eq!(
        classify_singularity(&regular, 6, &data.joint_in_world[1].translation, &p),
        SingularityKind::None
    );
}

#[test]
fn a_stretched_planar_arm_is_a_boundary_singularity() {
    let model = robots::load("planar2r", &UrdfOptions::default()).unwrap().model;
    let mut data = Data::new(&model);
    let tool = model.frame_index("tool").unwrap();
    let mut j = Matrix6xX::zeros(2);
    compute_frame_jacobian(
        &model,
        &mut data,
        &[0.7, 0.0],
        tool,
        Reference::LocalWorldAligned,
        &mut j,
    );
    // The notes' first workaround: keep the x, y rows.
    let jxy = task_rows(&j, &[0, 1]);
    assert_eq!(jxy.shape(), (2, 2));
    assert!(jxy.determinant().abs() < 1e-15);
    let mut jv = Matrix6xX::zeros(2);
    for r in 0..2 {
        for c in 0..2 {
            jv[(r, c)] = jxy[(r, c)];
        }
    }
    let s = singularity(&jv, 1e-9);
    forward_kinematics_frames(&model, &mut data, &[0.7, 0.0]);
    let p = data.frame_in_world[tool].translation;
    assert_eq!(
        classify_singularity(&s, 2, &data.joint_in_world[1].translation, &p),
        SingularityKind::Boundary
    );
}

#[test]
fn pseudo_inverses_agree_where_they_should_and_dls_stays_bounded() {
    let mut rng = Rng::seed_from_u64(21);
    let model = robots::load("lwr4", &UrdfOptions::default()).unwrap().model;
    let mut data = Data::new(&model);
    let mut j = Matrix6xX::zeros(7);
    for _ in 0..200 {
        let q = model.random_configuration(&mut rng);
        compute_frame_jacobian(
            &model,
            &mut data,
            &q,
            model.frame_index("tool").unwrap(),
            Reference::LocalWorldAligned,
            &mut j,
        );
        let a = DMatrix::from_fn(6, 7, |r, c| j[(r, c)]);
        if manipulability(&j).inverse_condition < 1e-3 {
            continue;
        }
        let svd = pseudo_inverse(&a, 1e-12);
        assert!((&a * &svd * &a - &a).max_abs() < 1e-12);
        // Wide, full-row-rank J: eq. 69 equals the SVD pseudo-inverse.
        let rows = pseudo_inverse_rows(&a).unwrap();
        assert!((&rows - &svd).max_abs() < 1e-9 * svd.max_abs().max(1.0));
        // Tall Jᵀ: eq. 68 equals it too.
        let cols = pseudo_inverse_columns(&a.transpose()).unwrap();
        assert!((&cols - svd.transpose()).max_abs() < 1e-9 * svd.max_abs().max(1.0));
        let dls = damped_least_squares(&a, 0.1);
        assert!(SVDNorm::norm2(&dls) <= 1.0 / (2.0 * 0.1) + 1e-9);
    }
    // At a singularity eq. 69 refuses, the SVD form and DLS still answer.
    let singular =
        jacobian_at("puma560", &[0.3, 0.8, -0.5, 0.4, 0.0, 0.2], Reference::LocalWorldAligned);
    let a = DMatrix::from_fn(6, 6, |r, c| singular[(r, c)]);
    assert!(pseudo_inverse_rows(&a).is_err());
    assert!(pseudo_inverse(&a, 1e-9).iter().all(|x| x.is_finite()));
    assert!(damped_least_squares(&a, 1e-3).iter().all(|x| x.is_finite()));
}

trait SVDNorm {
    fn norm2(&self) -> f64;
}

impl SVDNorm for DMatrix<f64> {
    fn norm2(&self) -> f64 {
        nalgebra::SVD::new(self.clone(), false, false).singular_values.max()
    }
}

#[test]
fn analytical_jacobians_match_differences_of_angles() {
    let mut rng = Rng::seed_from_u64(22);
    let model = robots::load("ur5", &UrdfOptions::default()).unwrap().model;
    let tool = model.frame_index("tool").unwrap();
    let mut data = Data::new(&model);
    let mut j = Matrix6xX::zeros(6);
    for _ in 0..100 {
        let q = model.random_configuration(&mut rng);
        let dq: Vec<f64> = (0..6).map(|_| rng.uniform_range(-1.0, 1.0)).collect();
        compute_frame_jacobian(&model, &mut data, &q, tool, Reference::LocalWorldAligned, &mut j);
        let pose = |t: f64| {
            let qt: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + b * t).collect();
            let mut d = Data::new(&model);
            forward_kinematics_frames(&model, &mut d, &qt);
            d.frame_in_world[tool]
        };
        let h = 1e-6;
        for seq in ["ZYX", "xyz", "ZXZ", "yzy"] {
            let seq: EulerSequence = seq.parse().unwrap();
            let angles = seq.from_rotation(&pose(0.0).rotation).angles;
            let Ok(ja) = analytical_jacobian_euler(&j, seq, &angles) else { continue };
            let rate = &ja * DVector::from_column_slice(&dq);
            let (a_plus, a_minus) = (
                seq.from_rotation(&pose(h).rotation).angles,
                seq.from_rotation(&pose(-h).rotation).angles,
            );
            for k in 0..3 {
                let mut d = a_plus[k] - a_minus[k];
                d -= (d / (2.0 * std::f64::consts::PI)).round() * 2.0 * std::f64::consts::PI;
                assert!((rate[3 + k] - d / (2.0 * h)).abs() < 1e-5, "{seq} angle {k}");
            }
        }
        let rpy = Rpy::from_rotation(&pose(0.0).rotation).angles;
        let ja = analytical_jacobian_rpy(&j, &rpy).unwrap();
        let direct = analytical_jacobian_euler(&j, EulerSequence::RPY, &rpy.to_array()).unwrap();
        assert_eq!(ja, direct);
        let quat = quaternion::quaternion_from_rotation(&pose(0.0).rotation);
        let jq = analytical_jacobian_quaternion(&j, &quat);
        let rate = &jq * DVector::from_column_slice(&dq);
        let (qp, qm) = (
            quaternion::quaternion_from_rotation(&pose(h).rotation),
            quaternion::quaternion_from_rotation(&pose(-h).rotation),
        );
        let fd = [qp.i - qm.i, qp.j - qm.j, qp.k - qm.k, qp.w - qm.w].map(|x| x / (2.0 * h));
        for k in 0..4 {
            assert!((rate[3 + k] - fd[k]).abs() < 1e-6);
        }
    }
    // Gimbal lock is an error, not a NaN.
    let locked = Rpy { roll: 0.1, pitch: std::f64::consts::FRAC_PI_2, yaw: 0.2 };
    assert!(analytical_jacobian_rpy(&j, &locked).is_err());
}

#[test]
fn ellipsoids_and_differential_motion() {
    let j = jacobian_at("puma560", &[0.1, 0.5, -0.3, 0.2, 0.4, -0.6], Reference::LocalWorldAligned);
    let v = velocity_ellipsoid(&j, Part::Translational);
    let f = force_ellipsoid(&j, Part::Translational);
    assert!(v.radii[0] >= v.radii[1] && v.radii[1] >= v.radii[2]);
    for k in 0..3 {
        assert!((v.radii[k] * f.radii[2 - k] - 1.0).abs() < 1e-12);
    }
    assert!(
        (v.axes.transpose() * v.axes - linkwork_geometry::Matrix3::identity()).max_abs() < 1e-12
    );
    // A small joint change moves T6 by J·dq, to first order.
    let model = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
    let tool = model.frame_index("tool").unwrap();
    let q = [0.1, 0.5, -0.3, 0.2, 0.4, -0.6];
    let dq = [1e-7, -2e-7, 3e-7, 1e-7, -1e-7, 2e-7];
    let m = differential_motion(&j, &dq);
    let mut d = Data::new(&model);
    forward_kinematics_frames(&model, &mut d, &q);
    let x0 = d.frame_in_world[tool];
    let q1: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + b).collect();
    forward_kinematics_frames(&model, &mut d, &q1);
    let x1 = d.frame_in_world[tool];
    assert!((x1.translation - x0.translation - m.linear).norm() < 1e-12);
    let local = to_frame_axes(&m, &x0);
    let jl = jacobian_at("puma560", &q, Reference::Local);
    let ml = differential_motion(&jl, &dq);
    assert!(
        (local.linear - ml.linear).norm() < 1e-15 && (local.angular - ml.angular).norm() < 1e-15
    );
}
