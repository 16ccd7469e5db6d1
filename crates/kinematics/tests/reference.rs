//! Forward kinematics and Jacobians against Pinocchio (UR5) and the Robotics Toolbox (PUMA 560,
//! planar 3R), to 1e-12.
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_description::urdf::{UrdfOptions, read_urdf_file};
use linkwork_description::{Model, robots};
use linkwork_geometry::Matrix4;
use linkwork_kinematics::{
    Data, Reference, compute_joint_jacobians, frame_jacobian, joint_jacobian,
    update_frame_placements,
};
use linkwork_testkit::{MaxAbs, array, fixture, fixture_path, floats, matrix};
use nalgebra::{DMatrix, Matrix6xX};
use serde_json::Value;

/// The largest entry of `a − b` (NaN-aware), for matrices of the same shape.
fn matrix_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    assert_eq!(a.shape(), b.shape());
    (a - b).max_abs()
}

fn pose_matrix(m: &Matrix4<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(4, 4, |r, c| m[(r, c)])
}

fn jac(model: &Model) -> Matrix6xX<f64> {
    Matrix6xX::zeros(model.nv())
}

fn as_dmatrix(j: &Matrix6xX<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(6, j.ncols(), |r, c| j[(r, c)])
}

#[test]
fn ur5_agrees_with_pinocchio() {
    let reference = fixture("description", "ur5_ref.json");
    let path = fixture_path("description", "erd/ur_description/urdf/ur5_robot.urdf");
    let model = read_urdf_file(path.as_ref(), &UrdfOptions::default()).unwrap().model;
    let mut data = Data::new(&model);
    let last = model.joint_index("wrist_3_joint").unwrap();
    let ee = model.frame_index("tool0").unwrap();
    let mut j = jac(&model);
    for s in array(&reference["samples"], 20) {
        let q = floats(&s["q"]);
        compute_joint_jacobians(&model, &mut data, &q);
        update_frame_placements(&model, &mut data);
        assert!(
            matrix_diff(
                &pose_matrix(&data.joint_in_world[last].to_matrix4()),
                &matrix(&s["oMi_last_joint"])
            ) < 1e-12
        );
        assert!(
            matrix_diff(&pose_matrix(&data.frame_in_world[ee].to_matrix4()), &matrix(&s["oMf_ee"]))
                < 1e-12
        );
        joint_jacobian(&model, &data, last, Reference::World, &mut j);
        assert!(matrix_diff(&as_dmatrix(&j), &matrix(&s["J_last_joint_WORLD"])) < 1e-12);
        joint_jacobian(&model, &data, last, Reference::LocalWorldAligned, &mut j);
        assert!(
            matrix_diff(&as_dmatrix(&j), &matrix(&s["J_last_joint_LOCAL_WORLD_ALIGNED"])) < 1e-12
        );
        frame_jacobian(&model, &data, ee, Reference::LocalWorldAligned, &mut j);
        assert!(
            matrix_diff(&as_dmatrix(&j), &matrix(&s["J_ee_frame_LOCAL_WORLD_ALIGNED"])) < 1e-12
        );
    }
}

#[test]
fn puma560_and_planar3r_agree_with_the_robotics_toolbox() {
    for (robot, file) in [("puma560", "rtb_puma560_dh.json"), ("planar3r", "rtb_planar3_dh.json")] {
        let reference = fixture("description", file);
        let model = robots::load(robot, &UrdfOptions::default()).unwrap().model;
        let mut data = Data::new(&model);
        let tool = model.frame_index("tool").unwrap();
        let mut j = jac(&model);
        let mut samples: Vec<&Value> = array(&reference["samples"], 20).iter().collect();
        if let Some(special) = reference["special_configurations"].as_array() {
            samples.extend(special);
        }
        for s in samples {
            let q = floats(&s["q"]);
            compute_joint_jacobians(&model, &mut data, &q);
            update_frame_placements(&model, &mut data);
            assert!(
                matrix_diff(
                    &pose_matrix(&data.frame_in_world[tool].to_matrix4()),
                    &matrix(&s["T"])
                ) < 1e-12,
                "{robot} T"
            );
            frame_jacobian(&model, &data, tool, Reference::LocalWorldAligned, &mut j);
            assert!(matrix_diff(&as_dmatrix(&j), &matrix(&s["jacob0"])) < 1e-12, "{robot} jacob0");
            frame_jacobian(&model, &data, tool, Reference::Local, &mut j);
            assert!(matrix_diff(&as_dmatrix(&j), &matrix(&s["jacobe"])) < 1e-12, "{robot} jacobe");
        }
        // All link frames of one configuration (PUMA only).
        if let Some(all) = reference.get("fkine_all_example").filter(|v| v.is_object()) {
            let q = floats(&all["q"]);
            compute_joint_jacobians(&model, &mut data, &q);
            update_frame_placements(&model, &mut data);
            for (i, t) in array(&all["frames"], 7).iter().enumerate() {
                let f = model.frame_index(&format!("link{i}")).unwrap();
                assert!(
                    matrix_diff(&pose_matrix(&data.frame_in_world[f].to_matrix4()), &matrix(t))
                        < 1e-12,
                    "link{i}"
                );
            }
        }
    }
}
