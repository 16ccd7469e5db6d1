//! Caller bugs assert with a message that names the vector and both lengths; a free-flyer
//! quaternion that is not unit is normalised (as by forward kinematics); a massless joint makes
//! `forward_dynamics` and `inverse_mass_matrix` fail with a typed error naming it.
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_description::urdf::UrdfOptions;
use linkwork_description::{ModelBuilder, RootJoint, robots};
use linkwork_dynamics::{Data, Error, aba, crba, forward_dynamics, inverse_mass_matrix, rnea};
use linkwork_geometry::{Inertia, Pose, Vector3};
use linkwork_testkit::MaxAbs;

fn puma() -> linkwork_description::Model {
    robots::load("puma560", &UrdfOptions::default()).unwrap().model
}

#[test]
#[should_panic(expected = "q has length 5, the model needs 6")]
fn rnea_rejects_a_short_q() {
    let model = puma();
    let mut data = Data::new(&model);
    rnea(&model, &mut data, &[0.0; 5], &[0.0; 6], &[0.0; 6]);
}

#[test]
#[should_panic(expected = "tau has length 7, the model needs 6")]
fn aba_rejects_a_long_tau() {
    let model = puma();
    let mut data = Data::new(&model);
    let _ = aba(&model, &mut data, &[0.0; 6], &[0.0; 6], &[0.0; 7]);
}

#[test]
#[should_panic(expected = "q has length 0, the model needs 6")]
fn crba_rejects_an_empty_q() {
    let model = puma();
    let mut data = Data::new(&model);
    crba(&model, &mut data, &[]);
}

#[test]
fn a_non_unit_base_quaternion_is_normalised() {
    let model = robots::load("biped", &UrdfOptions::floating()).unwrap().model;
    let mut data = Data::new(&model);
    let mut q = model.neutral();
    q[3..7].copy_from_slice(&[0.1, -0.2, 0.3, 0.9]);
    let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut unit = q.clone();
    for x in &mut unit[3..7] {
        *x /= norm;
    }
    let v = vec![0.2; model.nv()];
    let a = vec![-0.3; model.nv()];
    let scaled = rnea(&model, &mut data, &q, &v, &a).clone();
    let want = rnea(&model, &mut data, &unit, &v, &a).clone();
    assert!((scaled - want).max_abs() < 1e-12);
}

#[test]
fn a_joint_that_moves_no_inertia_is_a_typed_error() {
    let model = ModelBuilder::new("massless-tip")
        .link("base")
        .revolute("j1", "base", "l1", Pose::identity(), Vector3::z(), -1.0, 1.0)
        .inertia("l1", Inertia::solid_sphere(1.0, 0.1).unwrap())
        .revolute("j2", "l1", "l2", Pose::translation_xyz(0.3, 0.0, 0.0), Vector3::z(), -1.0, 1.0)
        .build(RootJoint::Fixed)
        .unwrap();
    let mut data = Data::new(&model);
    let err = forward_dynamics(&model, &mut data, &[0.1, 0.2], &[0.0; 2], &[0.0; 2]).unwrap_err();
    assert!(matches!(err, Error::Singular { .. }));
    assert!(err.to_string().contains("joint \"j2\""), "{err}");
    assert!(inverse_mass_matrix(&model, &mut data, &[0.1, 0.2]).is_err());
    // ABA reports the same joint instead of returning a NaN.
    let err = aba(&model, &mut data, &[0.1, 0.2], &[0.0; 2], &[0.0, 1.0]).unwrap_err();
    assert!(matches!(err, Error::Singular { .. }), "{err}");
    assert!(err.to_string().contains("joint \"j2\""), "{err}");
}

/// A URDF whose leaf body inertia is indefinite (the description warns and keeps it, as
/// Pinocchio does): RNEA and CRBA give finite numbers, and forward dynamics either works or
/// names the joint — never NaN. Here the body's inertia about the joint axis is negative, so
/// both forward-dynamics paths refuse; about another axis it is positive, and both work and
/// agree.
#[test]
fn an_indefinite_body_inertia_never_gives_nan() {
    let urdf = |axis: &str| {
        format!(
            r#"<robot name="r"><link name="base"/>
              <link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
              <link name="antenna"><inertial><mass value="0.01"/><inertia ixx="-3.5e-4" ixy="0" ixz="0" iyy="3.5e-4" iyz="0" izz="9e-4"/></inertial></link>
              <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
              <joint name="j2" type="revolute"><parent link="arm"/><child link="antenna"/><axis xyz="{axis}"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
            </robot>"#
        )
    };
    let read = |axis: &str| {
        linkwork_description::urdf::read_urdf_str(&urdf(axis), "r.urdf", &UrdfOptions::default())
            .unwrap()
    };
    let (q, v, tau) = ([0.3, -0.2], [0.5, 1.0], [0.1, 0.2]);
    let bad = read("1 0 0");
    assert!(
        bad.warnings.iter().any(|w| w.kind == linkwork_description::WarningKind::IndefiniteInertia)
    );
    let mut data = Data::new(&bad.model);
    assert!(rnea(&bad.model, &mut data, &q, &v, &[0.0; 2]).iter().all(|x| x.is_finite()));
    assert!(crba(&bad.model, &mut data, &q).iter().all(|x| x.is_finite()));
    for err in [
        aba(&bad.model, &mut data, &q, &v, &tau).unwrap_err(),
        forward_dynamics(&bad.model, &mut data, &q, &v, &tau).unwrap_err(),
    ] {
        assert!(
            matches!(err, Error::Singular { .. }) && err.to_string().contains("joint \"j2\""),
            "{err}"
        );
    }
    let fine = read("0 0 1");
    let mut data = Data::new(&fine.model);
    let by_aba = aba(&fine.model, &mut data, &q, &v, &tau).unwrap().clone();
    let by_crba = forward_dynamics(&fine.model, &mut data, &q, &v, &tau).unwrap().clone();
    assert!(by_aba.iter().all(|x| x.is_finite()));
    assert!((by_aba - by_crba).max_abs() < 1e-9);
}
