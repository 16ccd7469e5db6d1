//! The Model's queries, mimic handling, limits, warnings and the writer on every optional field.
#![allow(missing_docs, clippy::unwrap_used)]

mod common;

use linkwork_description::urdf::{
    UrdfOptions, read_urdf_str, read_urdf_str_at, write_urdf, write_urdf_description,
};
use linkwork_description::{
    Calibration, Collision, FrameKind, Geometry, Inertial, Joint, JointDynamics, JointKind,
    JointLimit, JointType, Link, Material, Mesh, Mimic, Model, ModelBuilder, Origin, RandomModel,
    RobotDescription, RootJoint, SafetyController, Visual, WarningKind, robots,
};
use linkwork_geometry::{Pose, Vector3};

#[test]
fn tree_queries_follow_the_depth_first_order() {
    let model = robots::load("biped", &UrdfOptions::floating()).unwrap().model;
    assert_eq!(model.joint(1).name, "root_joint");
    assert_eq!(model.joint(1).kind, JointKind::FreeFlyer);
    let l_hip = model.joint_index("l_hip_yaw").unwrap();
    let r_hip = model.joint_index("r_hip_yaw").unwrap();
    assert_eq!(model.subtree(l_hip), l_hip..l_hip + 6);
    assert_eq!(model.subtree(1), 1..model.njoints());
    let knee = model.joint_index("l_knee").unwrap();
    let support: Vec<&str> =
        model.support(knee).iter().map(|&j| model.joint(j).name.as_str()).collect();
    assert_eq!(support, ["root_joint", "l_hip_yaw", "l_hip_roll", "l_hip_pitch", "l_knee"]);
    assert_eq!(model.children(1).collect::<Vec<_>>(), [l_hip, r_hip]);
    for (i, j) in model.joints().iter().enumerate().skip(1) {
        assert!(j.parent < i);
    }
    // Frames: the sole frames sit on the feet's bodies through fixed joints.
    let sole = model.frame_index("l_sole").unwrap();
    assert_eq!(model.frame(sole).kind, FrameKind::Body);
    assert_eq!(model.frame(sole).parent_joint, model.joint_index("l_ankle_roll").unwrap());
    assert_eq!(model.frame_index_of_kind("l_sole_joint", FrameKind::FixedJoint).unwrap(), sole - 1);
    assert!(model.frame_index("nothing").is_err());
    assert_eq!(model.link_frame("pelvis").unwrap(), 2);
    assert!(model.link_frame("nowhere").is_err());
    assert!((model.total_mass() - 3.14747).abs() < 1e-12);
    assert_eq!(model.gravity(), &Vector3::new(0.0, 0.0, -9.81));
}

#[test]
fn mimic_joints_keep_their_coordinates_and_can_be_enforced() {
    let model = robots::load("quickshot", &UrdfOptions::default()).unwrap().model;
    assert_eq!(model.nq(), 6);
    let mimic = &model.mimics()[0];
    assert_eq!(model.joint(mimic.joint).name, "gripper_mimic");
    assert_eq!(model.joint(mimic.target).name, "gripper");
    let mut q = model.neutral();
    q[model.joint(mimic.target).idx_q] = 0.015;
    model.apply_mimics(&mut q);
    assert_eq!(q[model.joint(mimic.joint).idx_q], 0.015);
}

#[test]
fn armature_is_zero_by_default_and_checked_when_set() {
    let model = robots::load("puma560", &UrdfOptions::floating()).unwrap().model;
    assert_eq!(model.armature(), vec![0.0; 12].as_slice());
    // 2e-4 kg·m² rotor behind a 62.6:1 gear on joint 1 (v index 6 after the free flyer).
    let geared = model.clone().with_rotor_inertia("joint1", 2e-4, 62.6).unwrap();
    assert!((geared.armature()[6] - 2e-4 * 62.6 * 62.6).abs() < 1e-15);
    assert_eq!(geared.armature().iter().filter(|a| **a != 0.0).count(), 1);
    let err = model.clone().with_armature(&[0.1; 5]).unwrap_err().to_string();
    assert!(err.contains("armature has 5 values") && err.contains("nv = 12"), "{err}");
    let mut bad = vec![0.0; 12];
    bad[8] = -1.0;
    let err = model.clone().with_armature(&bad).unwrap_err().to_string();
    assert!(err.contains("armature[8]") && err.contains("joint3"), "{err}");
    bad[8] = f64::NAN;
    assert!(model.clone().with_armature(&bad).is_err());
    let err = model.clone().with_rotor_inertia("elbow", 1.0, 2.0).unwrap_err().to_string();
    assert!(err.contains("elbow"), "{err}");
    assert!(model.with_rotor_inertia("joint2", f64::INFINITY, 2.0).is_err());
}

#[test]
fn limit_violations_name_the_joint_and_coordinate() {
    let model = robots::load("puma560", &UrdfOptions::floating()).unwrap().model;
    let mut q = model.neutral();
    q[7] = 10.0;
    q[3] = 2.0; // quaternion no longer unit
    let v = model.limit_violations(&q, 1e-9);
    assert_eq!(v.len(), 3, "{v:?}"); // the entry 2.0 is out of bounds and breaks the unit norm
    assert!(v.iter().any(|x| x.joint == "joint1" && x.index == 7 && x.value == 10.0));
    assert!(v.iter().any(|x| x.joint == "root_joint" && x.to_string().contains("has norm")));
    assert!(!model.within_limits(&q));
    q[0] = f64::NAN;
    assert!(model.limit_violations(&q, 1e-9).iter().any(|x| x.index == 0));
}

#[test]
fn missing_meshes_are_warnings_and_found_ones_resolve() {
    let dir = std::env::temp_dir().join(format!("linkwork-mesh-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("pkg/meshes")).unwrap();
    std::fs::write(dir.join("pkg/meshes/a.stl"), b"solid").unwrap();
    let urdf = r#"<robot name="m"><link name="base">
        <visual><geometry><mesh filename="package://pkg/meshes/a.stl"/></geometry></visual>
        <collision><geometry><mesh filename="meshes/missing.stl" scale="2 2 2"/></geometry></collision>
        </link></robot>"#;
    let options = UrdfOptions { package_roots: vec![dir.clone()], ..UrdfOptions::default() };
    let loaded = read_urdf_str_at(urdf, "m.urdf", Some(&dir.join("pkg")), &options).unwrap();
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert!(
        loaded.warnings[0]
            .to_string()
            .contains("link \"base\" <collision>: mesh \"meshes/missing.stl\" not found")
    );
    let Geometry::Mesh(m) = &loaded.model.description().links[0].visuals[0].geometry else {
        panic!()
    };
    assert_eq!(m.resolved.as_deref(), Some(dir.join("pkg/meshes/a.stl").as_path()));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_mimic_on_a_fixed_joint_is_a_warning_when_read() {
    // As in PAL's Talos grippers: urdfdom keeps it, Pinocchio ignores it.
    let urdf = r#"<robot name="m"><link name="base"/><link name="a"/><link name="b"/>
        <joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
          <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        <joint name="f" type="fixed"><parent link="a"/><child link="b"/>
          <mimic joint="j" multiplier="2"/></joint>
        </robot>"#;
    let loaded = read_urdf_str(urdf, "m.urdf", &UrdfOptions::default()).unwrap();
    let kinds: Vec<WarningKind> = loaded.warnings.iter().map(|w| w.kind).collect();
    // The robot has no inertia at all: a kinematic-only description, said once.
    assert_eq!(kinds, [WarningKind::NoInertia, WarningKind::MimicIgnored], "{:?}", loaded.warnings);
    let w = loaded.warnings[1].to_string();
    assert!(w.contains("joint \"f\" <mimic>") && w.contains("the <mimic> is ignored"), "{w}");
    assert_eq!(loaded.warnings[1].line, Some(5));
    assert!(loaded.model.mimics().is_empty());
    // Built in code, the same description gets the same warning (one rule for both), without a
    // line, and the mimic is dropped from the model's description.
    let mut d = loaded.model.description().clone();
    d.joints[1].mimic = Some(Mimic { joint: "j".into(), multiplier: 2.0, offset: 0.0 });
    let built = Model::with_warnings(d, RootJoint::Fixed).unwrap();
    let w = built.warnings.iter().find(|w| w.kind == WarningKind::MimicIgnored).unwrap();
    assert_eq!((&w.element, w.line), (&loaded.warnings[1].element, None));
    assert_eq!(built.model, loaded.model);
}

#[test]
fn every_optional_field_round_trips_through_the_writer() {
    let material = Material {
        name: "steel".into(),
        color: Some([0.5, 0.5, 0.55, 1.0]),
        texture: Some("steel.png".into()),
    };
    let mut base = Link::new("base & <root>");
    base.inertial = Some(Inertial {
        origin: Origin { xyz: [0.1, -0.0, 1e-20], rpy: [0.3, -0.2, 3.0] },
        mass: 1.25,
        inertia: [0.1, 0.01, -0.02, 0.2, 0.003, 0.25],
    });
    base.visuals.push(Visual {
        name: Some("shell".into()),
        origin: Origin::IDENTITY,
        geometry: Geometry::Mesh(Mesh {
            filename: "package://p/a \"b\".dae".into(),
            scale: Some([0.001, 0.001, 0.001]),
            resolved: None,
        }),
        material: Some(material.clone()),
    });
    base.visuals.push(Visual {
        name: None,
        origin: Origin { xyz: [0.0, 0.0, 0.5], rpy: [0.0; 3] },
        geometry: Geometry::Capsule { radius: 0.1, length: 0.3 },
        material: Some(Material { name: "steel".into(), color: None, texture: None }),
    });
    base.collisions.push(Collision {
        name: Some("c".into()),
        origin: Origin::IDENTITY,
        geometry: Geometry::Box { size: [1.0, 2.0, 3.0] },
    });
    base.collisions.push(Collision {
        name: None,
        origin: Origin::IDENTITY,
        geometry: Geometry::Sphere { radius: 1e300 },
    });
    let arm = Link {
        collisions: vec![Collision {
            name: None,
            origin: Origin::IDENTITY,
            geometry: Geometry::Cylinder { radius: 0.05, length: 0.7 },
        }],
        ..Link::new("arm")
    };
    let joint = Joint {
        origin: Origin { xyz: [1.0 / 3.0, 0.0, 2.0], rpy: [0.0, 1.5, 0.0] },
        axis: [0.0, 2.0, 0.0],
        limit: Some(JointLimit { lower: -1.5, upper: 2.5, effort: 40.0, velocity: 3.0 }),
        dynamics: Some(JointDynamics { damping: 0.7, friction: 0.05 }),
        safety_controller: Some(SafetyController {
            soft_lower_limit: -1.4,
            soft_upper_limit: 2.4,
            k_position: 100.0,
            k_velocity: 10.0,
        }),
        calibration: Some(Calibration { rising: Some(0.1), falling: None }),
        ..Joint::new("shoulder", JointType::Revolute, "base & <root>", "arm")
    };
    let follower = Joint {
        mimic: Some(Mimic { joint: "shoulder".into(), multiplier: -2.0, offset: 0.125 }),
        limit: Some(JointLimit {
            lower: -5.0,
            upper: 5.0,
            effort: f64::INFINITY,
            velocity: f64::INFINITY,
        }),
        axis: [1.0, 0.0, 0.0],
        ..Joint::new("follower", JointType::Revolute, "arm", "hand")
    };
    let description = RobotDescription {
        name: "every \"field\"".into(),
        links: vec![base, arm, Link::new("hand")],
        joints: vec![joint, follower],
        materials: vec![material],
    };
    let model = Model::new(description.clone(), RootJoint::Fixed).unwrap();
    let text = write_urdf_description(&description);
    assert!(text.contains("version=\"1.2\""), "unlimited effort needs URDF 1.2");
    let back = read_urdf_str(&text, "every.urdf", &UrdfOptions::default()).unwrap().model;
    assert_eq!(back.description(), &description);
    assert_eq!(back, model);
    assert_eq!(write_urdf(&back), text);
    assert_eq!(back.damping()[0], 0.7);
    assert_eq!(back.friction()[0], 0.05);
    assert_eq!(back.mimics()[0].multiplier, -2.0);
}

#[test]
fn the_builder_and_random_models_are_valid() {
    let model = ModelBuilder::new("b")
        .link("base")
        .prismatic("slide", "base", "cart", Pose::identity(), Vector3::x(), -1.0, 1.0)
        .revolute(
            "pin",
            "cart",
            "pole",
            Pose::translation_xyz(0.0, 0.0, 0.1),
            Vector3::y(),
            -3.0,
            3.0,
        )
        .fixed("tip_joint", "pole", "tip", Pose::translation_xyz(0.0, 0.0, 0.5))
        .build(RootJoint::Fixed)
        .unwrap();
    assert_eq!(model.joint(1).kind, JointKind::Prismatic(linkwork_description::JointAxis::X));
    assert_eq!(model.nq(), 2);
    for seed in 0..50 {
        for spec in [RandomModel::chain(12, seed), RandomModel::tree(30, seed)] {
            let d = spec.description();
            let built = Model::new(d, RootJoint::Fixed).unwrap();
            assert_eq!(built, spec.model());
            assert_eq!(built.njoints(), spec.joints + 1);
        }
    }
    let err = ModelBuilder::new("bad")
        .revolute("j", "a", "b", Pose::identity(), Vector3::zeros(), 1.0, -1.0)
        .build(RootJoint::Fixed)
        .unwrap_err();
    let text = err.to_string();
    assert!(text.contains("joint \"j\" <axis>: axis is zero"), "{text}");
    // Reversed limits are a warning: the joint is unlimited.
    let d = ModelBuilder::new("reversed")
        .revolute("j", "a", "b", Pose::identity(), Vector3::z(), 1.0, -1.0)
        .description()
        .clone();
    let loaded = Model::with_warnings(d, RootJoint::Fixed).unwrap();
    assert!(loaded.warnings.iter().any(|w| w.kind == WarningKind::ReversedLimits
        && w.to_string().contains("lower limit 1 is above upper limit -1")));
    assert_eq!(loaded.model.lower_limits(), [f64::NEG_INFINITY]);
    assert_eq!(loaded.model.upper_limits(), [f64::INFINITY]);
}

#[test]
fn a_description_built_in_code_gets_the_same_errors_and_warnings_as_a_file() {
    let base = |geometry: Geometry| {
        let mut d = ModelBuilder::new("coded")
            .revolute("j", "a", "b", Pose::identity(), Vector3::z(), -1.0, 1.0)
            .description()
            .clone();
        let inertial =
            Inertial { mass: 1.0, inertia: [0.1, 0.0, 0.0, 0.1, 0.0, 0.1], ..Inertial::default() };
        d.links[1].inertial = Some(inertial);
        d.links[1].collisions.push(Collision { name: None, origin: Origin::IDENTITY, geometry });
        d
    };
    // An unusable shape is dropped with a warning …
    let loaded =
        Model::with_warnings(base(Geometry::Box { size: [1.0, -1.0, 1.0] }), RootJoint::Fixed)
            .unwrap();
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    assert_eq!(loaded.warnings[0].kind, WarningKind::GeometryDropped);
    assert_eq!(loaded.warnings[0].element, "link \"b\" <collision>");
    assert!(loaded.model.description().links[1].collisions.is_empty());
    // … a NaN in it is an error, and a valid one stays.
    let err =
        Model::new(base(Geometry::Sphere { radius: f64::NAN }), RootJoint::Fixed).unwrap_err();
    assert!(
        err.to_string()
            .contains("link \"b\" <collision>: a size of the geometry is not finite (NaN)"),
        "{err}"
    );
    let fine =
        Model::with_warnings(base(Geometry::Sphere { radius: 0.1 }), RootJoint::Fixed).unwrap();
    assert!(fine.warnings.is_empty(), "{:?}", fine.warnings);
    assert_eq!(fine.model.description().links[1].collisions.len(), 1);
    // Strict: the warning becomes the error.
    let loaded =
        Model::with_warnings(base(Geometry::Box { size: [1.0, -1.0, 1.0] }), RootJoint::Fixed)
            .unwrap();
    let err = loaded.deny_warnings("coded").unwrap_err().to_string();
    assert!(err.starts_with("coded: link \"b\" <collision>: box size must be positive"), "{err}");
}
