//! Caller bugs assert with a message that names the vector and both lengths; a free-flyer
//! quaternion that is not unit is normalised (as by forward kinematics); a massless joint makes
//! `forward_dynamics` and `inverse_mass_matrix` fail with a typed error naming it.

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
    rnea(&model, &mut data, &[0.0; 5], &[0.0; 6], &[0.0; 6]).unwrap();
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
    crba(&model, &mut data, &[]).unwrap();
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
    let scaled = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
    let want = rnea(&model, &mut data, &unit, &v, &a).unwrap().clone();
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
    assert!(rnea(&bad.model, &mut data, &q, &v, &[0.0; 2]).unwrap().iter().all(|x| x.is_finite()));
    assert!(crba(&bad.model, &mut data, &q).unwrap().iter().all(|x| x.is_finite()));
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

/// Issue 14: "dynamics with v = 1e200: τ NaN with exit 0". Every algorithm refuses a NaN or
/// infinite input naming the entry, returns [`Error::Overflow`] naming the result and the
/// largest input where finite inputs overflow f64, and never returns a non-finite result — on
/// a revolute arm (velocities overflow) and on an arm whose prismatic joint makes the
/// position-only algorithms overflow too (`M ∝ d²`).
#[test]
fn dynamics_with_huge_or_non_finite_inputs_is_a_typed_error_never_nan() {
    use linkwork_dynamics::*;
    type Outcome = core::result::Result<Vec<f64>, Error>;
    // Every public algorithm, its result flattened.
    fn all(
        model: &linkwork_description::Model,
        q: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Vec<(&'static str, Outcome)> {
        let d = &mut Data::new(model);
        let f_ext = vec![linkwork_geometry::Force::zero(); model.njoints()];
        let vec3 = |x: &linkwork_geometry::Vector3<f64>| x.as_slice().to_vec();
        let mut b = a.to_vec();
        let mut friction = vec![0.0; model.nv()];
        vec![
            ("rnea", rnea(model, d, q, v, a).map(|x| x.as_slice().to_vec())),
            (
                "rnea_ext",
                rnea_with_external_forces(model, d, q, v, a, &f_ext).map(|x| x.as_slice().to_vec()),
            ),
            ("nle", nonlinear_effects(model, d, q, v).map(|x| x.as_slice().to_vec())),
            ("gravity", gravity(model, d, q).map(|x| x.as_slice().to_vec())),
            ("crba", crba(model, d, q).map(|x| x.as_slice().to_vec())),
            ("aba", aba(model, d, q, v, a).map(|x| x.as_slice().to_vec())),
            (
                "aba_ext",
                aba_with_external_forces(model, d, q, v, a, &f_ext).map(|x| x.as_slice().to_vec()),
            ),
            (
                "forward_dynamics",
                forward_dynamics(model, d, q, v, a).map(|x| x.as_slice().to_vec()),
            ),
            (
                "inverse_mass_matrix",
                inverse_mass_matrix(model, d, q).map(|x| x.as_slice().to_vec()),
            ),
            ("solve_mass_matrix", solve_mass_matrix(model, d, &mut b).map(|()| b.clone())),
            ("com", center_of_mass(model, d, q).map(vec3)),
            ("com_velocity", center_of_mass_velocity(model, d, q, v).map(vec3)),
            ("com_acceleration", center_of_mass_acceleration(model, d, q, v, a).map(vec3)),
            ("com_jacobian", center_of_mass_jacobian(model, d, q).map(|x| x.as_slice().to_vec())),
            ("kinetic_energy", kinetic_energy(model, d, q, v).map(|x| vec![x])),
            ("potential_energy", potential_energy(model, d, q).map(|x| vec![x])),
            ("coriolis", coriolis_matrix(model, d, q, v).map(|x| x.as_slice().to_vec())),
            (
                "centroidal_matrix",
                centroidal_momentum_matrix(model, d, q).map(|x| x.as_slice().to_vec()),
            ),
            (
                "centroidal_momentum",
                centroidal_momentum(model, d, q, v).map(|x| x.to_vector6().as_slice().to_vec()),
            ),
            ("friction", joint_friction(model, v, 0.0, &mut friction).map(|()| friction.clone())),
            (
                "rnea_derivatives",
                rnea_derivatives(model, d, q, v, a)
                    .map(|x| [x.dtau_dq.as_slice(), x.dtau_dv.as_slice()].concat()),
            ),
            (
                "aba_derivatives",
                aba_derivatives(model, d, q, v, a)
                    .map(|x| [x.ddq_dq.as_slice(), x.ddq_dv.as_slice()].concat()),
            ),
            (
                "gravity_derivatives",
                gravity_derivatives(model, d, q).map(|x| x.as_slice().to_vec()),
            ),
            ("frame_derivatives", frame_derivatives_of(model, d, q, v, a)),
            (
                "com_velocity_derivatives",
                center_of_mass_velocity_derivatives(model, d, q, v).map(|x| x.as_slice().to_vec()),
            ),
            (
                "centroidal_derivatives",
                centroidal_dynamics_derivatives(model, d, q, v, a).map(|x| {
                    [x.dh_dq.as_slice(), x.dhdot_dq.as_slice(), x.dhdot_dv.as_slice()].concat()
                }),
            ),
        ]
    }
    /// The pass and the last frame's derivatives in the three references, flattened.
    fn frame_derivatives_of(
        model: &linkwork_description::Model,
        d: &mut Data,
        q: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Outcome {
        use linkwork_kinematics::Reference;
        forward_kinematics_derivatives(model, d, q, v, a)?;
        let mut out = FrameDerivatives::new(model);
        let mut all = Vec::new();
        for reference in [Reference::Local, Reference::World, Reference::LocalWorldAligned] {
            frame_derivatives(model, d, model.frames().len() - 1, reference, &mut out)?;
            for m in [&out.dv_dq, &out.dv_dv, &out.da_dq, &out.da_dv] {
                all.extend_from_slice(m.as_slice());
            }
        }
        Ok(all)
    }
    const COUNT: usize = 26;
    // Solving with a Data that holds no factor is refused, not a division by zero.
    let model = puma();
    let e = solve_mass_matrix(&model, &Data::new(&model), &mut [1.0; 6]).unwrap_err();
    assert!(matches!(e, Error::Invalid { .. }), "{e}");
    // A revolute–prismatic–revolute arm with mass on every link (the built-in Stanford and SCARA
    // arms have massless tool links, where ABA is singular for any input).
    let sphere = || Inertia::solid_sphere(2.0, 0.1).unwrap();
    let rpr = ModelBuilder::new("rpr")
        .link("base")
        .revolute("j1", "base", "l1", Pose::identity(), Vector3::z(), -3.0, 3.0)
        .inertia("l1", sphere())
        .prismatic("j2", "l1", "l2", Pose::translation_xyz(0.0, 0.0, 0.3), Vector3::x(), -1.0, 1.0)
        .inertia("l2", sphere())
        .revolute("j3", "l2", "l3", Pose::translation_xyz(0.2, 0.0, 0.0), Vector3::y(), -3.0, 3.0)
        .inertia("l3", sphere())
        .build(RootJoint::Fixed)
        .unwrap();
    for (name, model) in [("puma560", puma()), ("rpr", rpr)] {
        let n = model.nv();
        let (q, v, a) = (vec![0.3; n], vec![0.5; n], vec![-0.2; n]);
        // Positive control: ordinary inputs give finite results from every algorithm.
        let ok = all(&model, &q, &v, &a);
        assert_eq!(ok.len(), COUNT);
        for (what, r) in &ok {
            let r = r.as_ref().unwrap_or_else(|e| panic!("{name} {what}: {e}"));
            assert!(!r.is_empty() && r.iter().all(|x| x.is_finite()), "{name} {what}");
        }
        // A NaN or an infinity in an input is named.
        for (field, bad) in [("q", f64::NAN), ("v", f64::INFINITY), ("a", f64::NEG_INFINITY)] {
            let (mut q, mut v, mut a) = (q.clone(), v.clone(), a.clone());
            match field {
                "q" => q[2] = bad,
                "v" => v[2] = bad,
                _ => a[2] = bad,
            }
            let mut refused = 0;
            for (what, r) in all(&model, &q, &v, &a) {
                match r {
                    Ok(r) => assert!(r.iter().all(|x| x.is_finite()), "{name} {what} {field}"),
                    Err(Error::NotFinite { what: entry, .. }) => {
                        assert!(entry.ends_with("[2]"), "{name} {what}: {entry}");
                        refused += 1;
                    }
                    // The factor it solves with was refused with q.
                    Err(Error::Invalid { .. }) if what == "solve_mass_matrix" && field == "q" => {}
                    Err(e) => panic!("{name} {what} with {field}[2] = {bad}: {e}"),
                }
            }
            // Each algorithm that reads the field refuses it (q: all but friction).
            let readers = match field {
                "q" => COUNT - 2,
                "v" => 17,
                _ => 11,
            };
            assert_eq!(refused, readers, "{name} {field}");
        }
        // Finite but huge: never a non-finite result; the velocity algorithms overflow.
        for scale in [1e100, 1e160, 1e200, 1e300, f64::MAX] {
            let big = |x: &Vec<f64>| x.iter().map(|x| x * scale / 0.5).collect::<Vec<_>>();
            let (qb, vb, ab) = (big(&q), big(&v), big(&a));
            let mut overflowed = Vec::new();
            for (what, r) in all(&model, &qb, &vb, &ab) {
                match r {
                    Ok(r) => assert!(r.iter().all(|x| x.is_finite()), "{name} {what} at {scale:e}"),
                    Err(Error::Overflow { output, value, input, input_value }) => {
                        assert!(!value.is_finite() && input_value.is_finite(), "{output} {input}");
                        assert!(
                            input_value.abs() >= 0.3 * scale,
                            "{name} {what}: {input} = {input_value}"
                        );
                        overflowed.push(what);
                    }
                    // The factor it solves with overflowed.
                    Err(Error::Invalid { .. })
                        if what == "solve_mass_matrix"
                            && overflowed.contains(&"inverse_mass_matrix") => {}
                    Err(e) => panic!("{name} {what} at {scale:e}: {e}"),
                }
            }
            if scale >= 1e200 {
                for what in
                    ["rnea", "nle", "aba", "forward_dynamics", "kinetic_energy", "com_acceleration"]
                {
                    assert!(
                        overflowed.contains(&what),
                        "{name} {what} at {scale:e}: {overflowed:?}"
                    );
                }
            }
            if name == "rpr" && scale >= 1e200 {
                for what in ["crba", "inverse_mass_matrix", "centroidal_matrix"] {
                    assert!(
                        overflowed.contains(&what),
                        "{name} {what} at {scale:e}: {overflowed:?}"
                    );
                }
            }
        }
    }
}

/// CRBA and the Coriolis matrix skip their result check when the model's values and the inputs
/// are within 1e30 (an entry of `M` is then far below f64's range): at that bound the results
/// are finite, and a model beyond it (a placement of 1e200 m) takes the checked path, where the
/// overflow is a typed error.
#[test]
fn the_mass_matrix_check_is_skipped_only_where_it_cannot_overflow() {
    let arm = |length: f64, mass: f64| {
        let sphere = || Inertia::solid_sphere(mass, 1.0).unwrap();
        ModelBuilder::new("far")
            .link("base")
            .revolute("j1", "base", "l1", Pose::identity(), Vector3::z(), -3.0, 3.0)
            .inertia("l1", sphere())
            .prismatic(
                "j2",
                "l1",
                "l2",
                Pose::translation_xyz(0.0, 0.0, length),
                Vector3::x(),
                -1.0,
                1.0,
            )
            .inertia("l2", sphere())
            .revolute(
                "j3",
                "l2",
                "l3",
                Pose::translation_xyz(length, 0.0, 0.0),
                Vector3::y(),
                -3.0,
                3.0,
            )
            .inertia("l3", sphere())
            .build(RootJoint::Fixed)
            .unwrap()
    };
    let at_bound = arm(1e30, 1e29);
    let mut data = Data::new(&at_bound);
    let q = [1e30, -1e30, 1e30];
    let m = crba(&at_bound, &mut data, &q).unwrap();
    assert!(m.iter().all(|x| x.is_finite()) && m[(0, 0)] > 1e80, "{m}");
    let c = linkwork_dynamics::coriolis_matrix(&at_bound, &mut data, &q, &[1e30; 3]).unwrap();
    assert!(c.iter().all(|x| x.is_finite()));
    let far = arm(1e200, 1.0);
    let mut data = Data::new(&far);
    let e = crba(&far, &mut data, &[0.1, 0.2, 0.3]).unwrap_err();
    assert!(matches!(e, Error::Overflow { ref output, .. } if output.starts_with("M[")), "{e}");
}

/// `frame_derivatives` refuses a frame out of range and a `Data` whose pass another algorithm
/// overwrote (or that never had one), naming what is wrong.
#[test]
fn frame_derivatives_refuse_a_bad_frame_and_a_stale_pass() {
    use linkwork_dynamics::{
        Error, FrameDerivatives, forward_kinematics_derivatives, frame_derivatives, rnea,
    };
    use linkwork_kinematics::Reference;
    let model = puma();
    let mut data = Data::new(&model);
    let mut out = FrameDerivatives::new(&model);
    let z = vec![0.1; model.nv()];
    let last = model.frames().len() - 1;
    let stale = |e: Error| matches!(&e, Error::Invalid { reason } if reason.contains("forward_kinematics_derivatives"));
    assert!(stale(frame_derivatives(&model, &data, last, Reference::Local, &mut out).unwrap_err()));
    forward_kinematics_derivatives(&model, &mut data, &z, &z, &z).unwrap();
    frame_derivatives(&model, &data, last, Reference::Local, &mut out).unwrap();
    assert!(out.dv_dv.iter().any(|x| *x != 0.0), "positive control: the Jacobian is written");
    let e = frame_derivatives(&model, &data, last + 1, Reference::Local, &mut out).unwrap_err();
    assert!(e.to_string().contains(&format!("frame {}", last + 1)), "{e}");
    rnea(&model, &mut data, &z, &z, &z).unwrap();
    frame_derivatives(&model, &data, last, Reference::World, &mut out).unwrap();
    linkwork_dynamics::rnea_derivatives(&model, &mut data, &z, &z, &z).unwrap();
    assert!(stale(frame_derivatives(&model, &data, last, Reference::World, &mut out).unwrap_err()));
}

/// A robot with no moving joint: every derivative is an empty matrix, not an error or a panic.
#[test]
fn derivatives_of_a_robot_without_moving_joints_are_empty() {
    use linkwork_dynamics::{
        FrameDerivatives, aba_derivatives, center_of_mass_velocity_derivatives,
        centroidal_dynamics_derivatives, forward_kinematics_derivatives, frame_derivatives,
        gravity_derivatives, rnea_derivatives,
    };
    use linkwork_kinematics::Reference;
    let model = ModelBuilder::new("statue")
        .link("base")
        .fixed("bolt", "base", "head", Pose::translation_xyz(0.0, 0.0, 1.0))
        .inertia("head", Inertia::solid_sphere(2.0, 0.1).unwrap())
        .build(RootJoint::Fixed)
        .unwrap();
    assert_eq!(model.nv(), 0);
    let mut data = Data::new(&model);
    assert!(rnea_derivatives(&model, &mut data, &[], &[], &[]).unwrap().dtau_dq.is_empty());
    assert!(aba_derivatives(&model, &mut data, &[], &[], &[]).unwrap().ddq_dq.is_empty());
    assert!(gravity_derivatives(&model, &mut data, &[]).unwrap().is_empty());
    forward_kinematics_derivatives(&model, &mut data, &[], &[], &[]).unwrap();
    let mut out = FrameDerivatives::new(&model);
    for frame in 0..model.frames().len() {
        frame_derivatives(&model, &data, frame, Reference::Local, &mut out).unwrap();
        assert!(out.dv_dq.is_empty());
    }
    assert!(center_of_mass_velocity_derivatives(&model, &mut data, &[], &[]).unwrap().is_empty());
    assert!(
        centroidal_dynamics_derivatives(&model, &mut data, &[], &[], &[]).unwrap().dh_dq.is_empty()
    );
    // Nothing moves, so there is no moving mass: zeros, as the centre-of-mass functions give.
    assert!(
        data.com.iter().all(|x| *x == 0.0) && data.centroidal_momentum_rate.linear.norm() == 0.0
    );
}
