//! Bad input to the kinematics API: a wrong vector length is a caller bug that panics with a
//! message saying what was expected; values that come from users go through the checked
//! boundary (`check_configuration`, frame lookups) and come back as typed errors; singular
//! configurations give finite numbers.
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_description::urdf::UrdfOptions;
use linkwork_description::{Model, robots};
use linkwork_kinematics::jacobian_analysis::{
    damped_least_squares, manipulability, pseudo_inverse,
};
use linkwork_kinematics::{
    Data, Error, Reference, check_configuration, compute_frame_jacobian, compute_joint_jacobians,
    forward_kinematics, forward_kinematics_velocity, frame_jacobian,
};
use nalgebra::{DMatrix, Matrix6xX};
use std::f64::consts::FRAC_PI_2;

fn puma() -> Model {
    robots::load("puma560", &UrdfOptions::default()).unwrap().model
}

#[test]
#[should_panic(expected = "q has length 5, the model needs 6")]
fn fk_with_a_short_q_panics_with_the_expected_length() {
    let model = puma();
    forward_kinematics(&model, &mut Data::new(&model), &[0.0; 5]);
}

#[test]
#[should_panic(expected = "v has length 7, the model needs 6")]
fn velocity_fk_with_a_long_v_panics() {
    let model = puma();
    forward_kinematics_velocity(&model, &mut Data::new(&model), &[0.0; 6], &[0.0; 7]);
}

#[test]
#[should_panic(expected = "the Jacobian buffer has 5 columns, the model needs nv = 6")]
fn a_jacobian_buffer_of_the_wrong_width_panics() {
    let model = puma();
    let mut data = Data::new(&model);
    compute_joint_jacobians(&model, &mut data, &[0.0; 6]);
    frame_jacobian(&model, &data, 1, Reference::World, &mut Matrix6xX::zeros(5));
}

#[test]
fn checked_boundary_names_the_bad_value() {
    let model = puma();
    let err = check_configuration(&model, &[0.0, 0.1, f64::NAN, 0.0, 0.0, 0.0]).unwrap_err();
    assert!(matches!(&err, Error::NotFinite { what, .. } if what == "q[2]"), "{err}");
    let err = check_configuration(&model, &[0.0; 4]).unwrap_err();
    assert!(
        err.to_string().contains("q has 4 values, the model \"puma560\" needs nq = 6"),
        "{err}"
    );
    assert!(check_configuration(&model, &[0.0; 6]).is_ok());
    let err = model.frame_index("gripper").unwrap_err();
    assert!(err.to_string().contains("gripper"), "{err}");
}

/// A prismatic coordinate that would carry frame positions beyond f64 is refused at the
/// boundary, naming the joint; revolute angles of any size are not (they only turn), and the
/// forward kinematics of an accepted configuration is finite.
#[test]
fn checked_boundary_refuses_positions_beyond_f64() {
    let scara = linkwork_description::robots::load("scara", &Default::default()).unwrap().model;
    let k = scara
        .joints()
        .iter()
        .position(|j| matches!(j.kind, linkwork_description::JointKind::Prismatic(_)))
        .unwrap();
    let idx = scara.joint(k).idx_q;
    let mut q = vec![0.0; scara.nq()];
    q[idx] = 1e301;
    let err = check_configuration(&scara, &q).unwrap_err();
    let name = &scara.joint(k).name;
    assert!(err.to_string().contains(&format!("joint \"{name}\" at 1e301 m")), "{err}");
    q[idx] = 1e299;
    q[0] = 1e300;
    check_configuration(&scara, &q).unwrap();
    let mut data = Data::new(&scara);
    linkwork_kinematics::forward_kinematics_frames(&scara, &mut data, &q);
    assert!(data.frame_in_world.iter().all(|x| x.translation.iter().all(|c| c.is_finite())));
}

#[test]
fn singular_configurations_give_finite_results() {
    let model = puma();
    let tool = model.frame_index("tool").unwrap();
    let mut data = Data::new(&model);
    let mut j = Matrix6xX::zeros(6);
    // θ5 = 0 (wrist) and the arm folded onto its shoulder axis.
    for q in
        [[0.0; 6], [0.0, FRAC_PI_2, -FRAC_PI_2, 0.0, 0.0, 0.0], [0.3, -0.5, 0.2, 0.4, 0.0, 0.2]]
    {
        for reference in [Reference::World, Reference::Local, Reference::LocalWorldAligned] {
            compute_frame_jacobian(&model, &mut data, &q, tool, reference, &mut j);
            assert!(j.iter().all(|v| v.is_finite()));
        }
        let m = manipulability(&j);
        assert!(
            m.yoshikawa.is_finite()
                && m.inverse_condition.is_finite()
                && m.min_singular_value >= 0.0
        );
        let dense = DMatrix::from_fn(6, 6, |r, c| j[(r, c)]);
        assert!(pseudo_inverse(&dense, 1e-9).iter().all(|v| v.is_finite()));
        assert!(damped_least_squares(&dense, 1e-3).iter().all(|v| v.is_finite()));
    }
}
