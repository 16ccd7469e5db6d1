//! Every built-in robot loads cleanly, round-trips through the URDF writer, agrees with its DH
//! table, and the PUMA 560 and planar 3R agree with the Robotics Toolbox.
#![allow(missing_docs, clippy::unwrap_used)]

mod common;

use common::frame_poses;
use linkwork_description::robots::{self, ROBOTS};
use linkwork_description::urdf::{UrdfOptions, read_urdf_file, read_urdf_str, write_urdf};
use linkwork_description::{RandomModel, RootJoint, WarningKind};
use linkwork_geometry::random::Rng;
use linkwork_testkit::{MaxAbs, array, fixture, floats, matrix4, num, robot_path};

/// The built-in robots without inertial parameters (robots/README.md: "kinematics only").
const KINEMATIC_ONLY: [&str; 6] = ["stanford", "scara", "pa10_6c", "pa10_7c", "lwr4", "panda"];

#[test]
fn every_built_in_robot_loads_without_warnings_and_matches_its_file() {
    assert!(ROBOTS.len() >= 12);
    for r in ROBOTS {
        let loaded = robots::load(r.name, &UrdfOptions::default()).unwrap();
        // The robots robots/README.md calls "kinematics only" say so, once; the others are clean.
        if KINEMATIC_ONLY.contains(&r.name) {
            assert_eq!(loaded.warnings.len(), 1, "{}: {:?}", r.name, loaded.warnings);
            assert_eq!(loaded.warnings[0].kind, WarningKind::NoInertia);
            assert!(loaded.warnings[0].message.contains("kinematic-only"), "{}", r.name);
        } else {
            assert!(loaded.warnings.is_empty(), "{}: {:?}", r.name, loaded.warnings);
        }
        assert_eq!(loaded.model.name(), r.name);
        // The embedded text is the file in robots/.
        let from_file =
            read_urdf_file(&robot_path(&format!("{}.urdf", r.name)), &UrdfOptions::default())
                .unwrap();
        assert_eq!(from_file.model, loaded.model, "{}", r.name);
        // A free-flyer root works for every robot.
        let floating = robots::load(r.name, &UrdfOptions::floating()).unwrap().model;
        assert_eq!((floating.nq(), floating.nv()), (loaded.model.nq() + 7, loaded.model.nv() + 6));
    }
    assert!(matches!(robots::robot("nope"), Err(linkwork_description::Error::UnknownRobot { .. })));
}

#[test]
fn every_robot_round_trips_through_the_writer() {
    for r in ROBOTS {
        for root in [RootJoint::Fixed, RootJoint::FreeFlyer] {
            let options = UrdfOptions { root, ..UrdfOptions::default() };
            let model = robots::load(r.name, &options).unwrap().model;
            let written = write_urdf(&model);
            let back = read_urdf_str(&written, "written.urdf", &options).unwrap().model;
            assert_eq!(back, model, "{} does not round-trip", r.name);
            // And writing again gives the same text.
            assert_eq!(write_urdf(&back), written, "{}", r.name);
        }
    }
}

#[test]
fn random_models_round_trip_too() {
    for seed in 0..20 {
        let model = RandomModel::tree(25, seed).model();
        let back = read_urdf_str(&write_urdf(&model), "random.urdf", &UrdfOptions::default())
            .unwrap()
            .model;
        assert_eq!(back, model, "seed {seed}");
    }
}

#[test]
fn dh_robots_agree_with_their_tables() {
    let mut rng = Rng::seed_from_u64(7);
    for r in ROBOTS.iter().filter(|r| r.dh.is_some()) {
        let table = robots::dh_table(r.name).unwrap().unwrap();
        let model = robots::load(r.name, &UrdfOptions::default()).unwrap().model;
        let tool = model.frame_index("tool").unwrap();
        for _ in 0..100 {
            let q = model.random_configuration(&mut rng);
            // One DH variable per row: the angle of continuous joints from (cos, sin).
            let mut dh_q = Vec::new();
            for j in &model.joints()[1..=table.links.len()] {
                dh_q.push(match j.kind {
                    linkwork_description::JointKind::Continuous(_) => {
                        q[j.idx_q + 1].atan2(q[j.idx_q])
                    }
                    _ => q[j.idx_q],
                });
            }
            let got = frame_poses(&model, &q)[tool];
            let want = table.forward(&dh_q);
            let d = (got.to_matrix4() - want.to_matrix4()).max_abs();
            assert!(d < 1e-12, "{}: {d:e}", r.name);
            // Every DH frame is a frame of the model.
            for i in 0..=table.links.len() {
                let frame = model.frame_index(&format!("link{i}")).unwrap();
                let partial = (0..i).fold(
                    table.base.as_ref().map(|b| b.pose().unwrap()).unwrap_or_default(),
                    |acc, k| acc * table.a_matrix(k, dh_q[k]),
                );
                assert!(
                    (frame_poses(&model, &q)[frame].to_matrix4() - partial.to_matrix4())
                        .abs()
                        .max()
                        < 1e-12
                );
            }
        }
    }
}

#[test]
fn puma560_and_planar3r_agree_with_the_robotics_toolbox() {
    for (robot, fixture_name) in
        [("puma560", "rtb_puma560_dh.json"), ("planar3r", "rtb_planar3_dh.json")]
    {
        let reference = fixture("description", fixture_name);
        let model = robots::load(robot, &UrdfOptions::default()).unwrap().model;
        let tool = model.frame_index("tool").unwrap();
        let samples = reference["samples"].as_array().unwrap();
        assert!(samples.len() >= 20);
        for s in samples {
            let q = floats(&s["q"]);
            let d = (frame_poses(&model, &q)[tool].to_matrix4() - matrix4(&s["T"])).max_abs();
            assert!(d < 1e-12, "{robot}: T differs by {d:e}");
        }
        // The RTB table itself matches our DH table row by row.
        let table = robots::dh_table(robot).unwrap().unwrap();
        for (row, l) in table.links.iter().zip(array(&reference["links"], 1)) {
            assert_eq!(
                [row.a, row.alpha, row.d, row.offset],
                [num(&l["a"]), num(&l["alpha"]), num(&l["d"]), num(&l["offset"])]
            );
        }
    }
}

#[test]
fn random_configurations_are_within_limits_and_neutral_is_neutral() {
    let mut rng = Rng::seed_from_u64(9);
    for r in ROBOTS {
        let model = robots::load(r.name, &UrdfOptions::floating()).unwrap().model;
        // Neutral is zero displacement (as in Pinocchio), inside the limits unless a joint's range
        // excludes zero (the Stanford arm's boom).
        let violations = model.limit_violations(&model.neutral(), 0.0);
        assert!(
            violations.iter().all(|v| v.lower > 0.0 || v.upper < 0.0),
            "{}: {violations:?}",
            r.name
        );
        for _ in 0..200 {
            let q = model.random_configuration(&mut rng);
            assert!(model.within_limits(&q), "{}: {:?}", r.name, model.limit_violations(&q, 1e-12));
        }
    }
}

#[test]
fn a_robot_named_by_a_user_is_parsed_by_one_rule() {
    use linkwork_description::robots::{Spec, load_spec};
    use std::path::Path;
    assert_eq!(Spec::parse("puma560"), Spec::BuiltIn("puma560"));
    assert_eq!(Spec::parse("arm.urdf"), Spec::Urdf(Path::new("arm.urdf")));
    assert_eq!(Spec::parse("robots/arm"), Spec::Urdf(Path::new("robots/arm")));
    assert_eq!(Spec::parse("arm.urdf.xacro"), Spec::Urdf(Path::new("arm.urdf.xacro")));
    assert_eq!(Spec::parse("table.json"), Spec::DhTable(Path::new("table.json")));
    let options = UrdfOptions::default();
    let built_in = load_spec("puma560", &options).unwrap();
    assert_eq!(built_in.source, "robots/puma560.urdf");
    assert_eq!(built_in.dh_table, robots::dh_table("puma560").unwrap());
    let table = robot_path("ur5.dh.json");
    let from_table = load_spec(table.to_str().unwrap(), &options).unwrap();
    assert_eq!(from_table.loaded.model.nv(), 6);
    assert!(from_table.dh_table.is_some());
    let file = load_spec(robot_path("ur5.urdf").to_str().unwrap(), &options).unwrap();
    assert_eq!(file.dh_table, None);
    assert!(matches!(
        load_spec("r2d2", &options),
        Err(linkwork_description::Error::UnknownRobot { .. })
    ));
    assert!(matches!(
        load_spec("missing.json", &options),
        Err(linkwork_description::Error::Io { .. })
    ));
    // Strictness applies to DH tables too: a table without inertias is kinematic-only.
    let strict = UrdfOptions { strict: true, ..UrdfOptions::default() };
    let stanford = robot_path("stanford.dh.json");
    assert!(load_spec(stanford.to_str().unwrap(), &options).is_ok());
    assert!(load_spec(stanford.to_str().unwrap(), &strict).is_err());
}
