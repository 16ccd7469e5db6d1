//! The compiled models agree with Pinocchio's URDF parser: joint order (Pinocchio's depth-first
//! order with children by name), parents, q/v offsets, joint placements, inertias with fixed
//! children merged, frames, limits, and the world pose of every frame at random configurations.
//! Fixture: `cargo xtask oracle description`.
#![allow(missing_docs, clippy::unwrap_used)]

mod common;

use common::frame_poses;
use linkwork_description::urdf::{UrdfOptions, read_urdf_file};
use linkwork_description::{FrameKind, RootJoint};
use linkwork_testkit::{
    MaxAbs, array, fixture, fixture_path, floats, matrix3, matrix4, num, vector3,
};
use std::path::Path;

#[test]
fn models_match_pinocchio() {
    let data = fixture("description", "pinocchio_models.json");
    let models = data["models"].as_array().unwrap();
    assert!(models.len() >= 8);
    for m in models {
        let name = m["name"].as_str().unwrap();
        let file =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(m["file"].as_str().unwrap());
        let root =
            if m["floating"].as_bool().unwrap() { RootJoint::FreeFlyer } else { RootJoint::Fixed };
        let model =
            read_urdf_file(&file, &UrdfOptions { root, ..UrdfOptions::default() }).unwrap().model;
        assert_eq!(model.nq(), m["nq"].as_u64().unwrap() as usize, "{name}");
        assert_eq!(model.nv(), m["nv"].as_u64().unwrap() as usize, "{name}");
        let joints = m["joints"].as_array().unwrap();
        assert_eq!(model.njoints(), joints.len(), "{name}");
        for (j, pj) in model.joints().iter().zip(joints) {
            let what = format!("{name} joint {}", j.name);
            assert_eq!(j.name, pj["name"].as_str().unwrap(), "{name}: joint order");
            assert_eq!(j.parent, pj["parent"].as_u64().unwrap() as usize, "{what}");
            if j.nq() > 0 {
                assert_eq!(
                    (j.idx_q, j.nq()),
                    (pj["idx_q"].as_u64().unwrap() as usize, pj["nq"].as_u64().unwrap() as usize),
                    "{what}"
                );
                assert_eq!(
                    (j.idx_v, j.nv()),
                    (pj["idx_v"].as_u64().unwrap() as usize, pj["nv"].as_u64().unwrap() as usize),
                    "{what}"
                );
            }
            let p = &pj["placement"];
            assert!(
                (j.placement.rotation.matrix() - matrix3(&p["rotation"])).max_abs() < 1e-12,
                "{what}"
            );
            assert!(
                (j.placement.translation - vector3(&p["translation"])).max_abs() < 1e-12,
                "{what}"
            );
            if j.nq() > 0 || !m["floating"].as_bool().unwrap() {
                let i = &pj["inertia"];
                assert!((j.inertia.mass() - num(&i["mass"])).abs() < 1e-12, "{what}: mass");
                if num(&i["mass"]) > 0.0 {
                    assert!(
                        (j.inertia.com() - vector3(&i["lever"])).max_abs() < 1e-12,
                        "{what}: com"
                    );
                }
                assert!(
                    (j.inertia.inertia_com() - matrix3(&i["inertia"])).max_abs() < 1e-12,
                    "{what}: inertia"
                );
            }
        }
        let frames = m["frames"].as_array().unwrap();
        assert_eq!(model.frames().len(), frames.len(), "{name}");
        for (fr, pf) in model.frames().iter().zip(frames) {
            let kind = match pf["type"].as_str().unwrap() {
                "BODY" => FrameKind::Body,
                "JOINT" => FrameKind::Joint,
                _ => FrameKind::FixedJoint,
            };
            assert_eq!(
                (fr.name.as_str(), fr.kind),
                (pf["name"].as_str().unwrap(), kind),
                "{name}: frame order"
            );
            assert_eq!(
                fr.parent_joint,
                pf["parent_joint"].as_u64().unwrap() as usize,
                "{name} frame {}",
                fr.name
            );
            let p = &pf["placement"];
            assert!(
                (fr.placement.rotation.matrix() - matrix3(&p["rotation"])).max_abs() < 1e-12,
                "{name} frame {}",
                fr.name
            );
            assert!(
                (fr.placement.translation - vector3(&p["translation"])).max_abs() < 1e-12,
                "{name} frame {}",
                fr.name
            );
        }
        for (got, want) in [
            (model.lower_limits(), floats(&m["lower"])),
            (model.upper_limits(), floats(&m["upper"])),
        ] {
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                // Pinocchio bounds cos/sin entries by ±1.01 where linkwork uses ±1, and leaves
                // free-flyer entries at ±f64::MAX where linkwork uses ±∞ (position) and ±1
                // (quaternion).
                let unbounded = w.abs() > 1e300 && (g.is_infinite() || g.abs() == 1.0);
                let close = g == w || (g - w).abs() <= 0.0101 || unbounded;
                assert!(close, "{name}: limit {k}: {g} vs {w}");
            }
        }
        for (got, want) in [
            (model.velocity_limits(), floats(&m["velocity"])),
            (model.effort_limits(), floats(&m["effort"])),
        ] {
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    g == w || (g.is_infinite() && w.abs() > 1e300),
                    "{name}: {got:?} vs {want:?}"
                );
            }
        }
        for s in array(&m["samples"], 5) {
            let q = floats(&s["q"]);
            let poses = frame_poses(&model, &q);
            for (k, (x, want)) in poses.iter().zip(array(&s["frames"], 1)).enumerate() {
                let d = (x.to_matrix4() - matrix4(want)).max_abs();
                assert!(d < 1e-12, "{name}: frame {} ({k}) differs by {d:e}", model.frame(k).name);
            }
        }
    }
}

#[test]
fn ur5_joint_order_equals_the_reference_data() {
    let reference = fixture("description", "ur5_ref.json");
    let model = read_urdf_file(
        &fixture_path("description", "erd/ur_description/urdf/ur5_robot.urdf"),
        &UrdfOptions::default(),
    )
    .unwrap()
    .model;
    let names: Vec<&str> = model.joints()[1..].iter().map(|j| j.name.as_str()).collect();
    let want: Vec<&str> = reference["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, want);
    // The reference's world pose of tool0 follows from our frames too.
    for s in array(&reference["samples"], 20) {
        let q = floats(&s["q"]);
        let poses = frame_poses(&model, &q);
        let tool0 = model.frame_index("tool0").unwrap();
        assert!((poses[tool0].to_matrix4() - matrix4(&s["oMf_ee"])).max_abs() < 1e-12);
    }
}
