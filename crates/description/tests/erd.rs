//! The example-robot-data sweep: every URDF and xacro file of the example-robot-data wheel (the
//! robots Pinocchio's users load every day), committed under `tests/fixtures/erd/` without their
//! meshes, is read by linkwork with a fixed base and with a free-flyer root and compared with
//! what Pinocchio 4.1 made of it (`tests/fixtures/erd_pinocchio.json`, written by
//! `cargo xtask oracle description`): every file Pinocchio loads, linkwork loads, with the same
//! joint order, nq and nv, and the same merged body inertias; every file Pinocchio refuses,
//! linkwork refuses. In strict mode every file with warnings is refused, naming each warning's
//! file, line and element.
#![allow(missing_docs, clippy::unwrap_used)]

use std::path::PathBuf;

use linkwork_description::urdf::{UrdfOptions, read_urdf_file, read_urdf_str, write_urdf};
use linkwork_description::{Error, RootJoint, WarningKind};
use linkwork_testkit::{fixture, fixture_path, num};
use serde_json::Value;

/// The files of the wheel committed here (example-robot-data 6.0.0: 71 files, of which the three
/// of `alex_description` are not redistributable and are measured but not copied).
const FILES: usize = 68;
/// Of those, the ones Pinocchio loads (the other three are xacro sources or a xacro wrapper).
const PINOCCHIO_LOADS: usize = 65;

fn path_of(file: &str) -> PathBuf {
    fixture_path("description", &format!("erd/{file}"))
}

fn options(root: RootJoint) -> UrdfOptions {
    UrdfOptions { root, ..UrdfOptions::default() }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

fn entries() -> Vec<Value> {
    let data = fixture("description", "erd_pinocchio.json");
    let files = data["files"].as_array().unwrap().clone();
    assert_eq!(files.len(), FILES, "files in the fixture");
    files
}

#[test]
fn every_file_pinocchio_loads_loads_with_its_joint_order_nv_and_merged_inertias() {
    let mut compared = 0;
    let mut bodies = 0;
    for entry in entries() {
        let file = entry["file"].as_str().unwrap();
        for (root, key) in [(RootJoint::Fixed, "fixed"), (RootJoint::FreeFlyer, "floating")] {
            let pin = &entry[key];
            let result = read_urdf_file(&path_of(file), &options(root));
            if !pin["loads"].as_bool().unwrap() {
                let err = result.err().unwrap_or_else(|| panic!("{file} ({key}) loads"));
                assert!(
                    matches!(err, Error::Xacro { .. } | Error::Invalid { .. }),
                    "{file}: {err}"
                );
                continue;
            }
            let loaded = result.unwrap_or_else(|e| panic!("{file} ({key}): {e}"));
            let model = loaded.model;
            let what = format!("{file} ({key})");
            // What linkwork writes of a vendor's robot reads back to the same model.
            let written = write_urdf(&model);
            let again = read_urdf_str(&written, "written.urdf", &options(root)).unwrap();
            assert!(again.model == model, "{what}: the written URDF reads to another model");
            assert_eq!(model.nq(), pin["nq"].as_u64().unwrap() as usize, "{what}: nq");
            assert_eq!(model.nv(), pin["nv"].as_u64().unwrap() as usize, "{what}: nv");
            let names: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
            let want: Vec<&str> =
                pin["joints"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
            assert_eq!(names, want, "{what}: joint order");
            let inertias = pin["inertias"].as_array().unwrap();
            assert_eq!(inertias.len(), model.njoints(), "{what}");
            for (k, (j, y)) in model.joints().iter().zip(inertias).enumerate() {
                // Joint 0 of a free-flyer model is the empty universe in both.
                let y: Vec<f64> = y.as_array().unwrap().iter().map(num).collect();
                let i = &j.inertia;
                assert!(
                    close(i.mass(), y[0]),
                    "{what}: joint {k} {} mass {} vs {}",
                    j.name,
                    i.mass(),
                    y[0]
                );
                if y[0] > 0.0 {
                    for (a, b) in i.com().iter().zip(&y[1..4]) {
                        assert!(
                            close(*a, *b),
                            "{what}: joint {} centre of mass {:?} vs {:?}",
                            j.name,
                            i.com(),
                            &y[1..4]
                        );
                    }
                }
                let c = i.inertia_com();
                let ours = [c[(0, 0)], c[(0, 1)], c[(0, 2)], c[(1, 1)], c[(1, 2)], c[(2, 2)]];
                for (a, b) in ours.iter().zip(&y[4..10]) {
                    assert!(
                        close(*a, *b),
                        "{what}: joint {} inertia {ours:?} vs {:?}",
                        j.name,
                        &y[4..10]
                    );
                }
                bodies += 1;
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 2 * PINOCCHIO_LOADS, "models compared (fixed and free flyer)");
    eprintln!("{bodies} bodies compared in {compared} models");
    assert!(bodies > 2000, "{bodies} bodies compared");
}

#[test]
fn warnings_name_their_element_and_line_and_strict_mode_refuses_every_one() {
    let mut with_warnings = 0;
    let mut kinds = std::collections::BTreeSet::new();
    for entry in entries() {
        let file = entry["file"].as_str().unwrap();
        if !entry["fixed"]["loads"].as_bool().unwrap() {
            // Refused in both modes (the first test checks the default).
            let strict = UrdfOptions { strict: true, ..UrdfOptions::default() };
            assert!(read_urdf_file(&path_of(file), &strict).is_err(), "{file}");
            continue;
        }
        let path = path_of(file);
        let loaded = read_urdf_file(&path, &UrdfOptions::default()).unwrap();
        for w in &loaded.warnings {
            assert!(w.line.is_some(), "{file}: {w}");
            assert!(
                w.element.starts_with("link \"")
                    || w.element.starts_with("joint \"")
                    || w.element.starts_with("robot")
                    || w.element.starts_with("material"),
                "{file}: {w}"
            );
            kinds.insert(w.kind);
        }
        let strict = UrdfOptions { strict: true, ..UrdfOptions::default() };
        match read_urdf_file(&path, &strict) {
            Ok(_) => {
                assert!(loaded.warnings.is_empty(), "{file} loads in strict mode with warnings")
            }
            Err(Error::Invalid { file: named, problems }) => {
                with_warnings += 1;
                assert_eq!(named, path.display().to_string());
                assert_eq!(problems.len(), loaded.warnings.len(), "{file}");
                for (p, w) in problems.iter().zip(&loaded.warnings) {
                    assert_eq!((&p.element, p.line), (&w.element, w.line), "{file}");
                    assert!(p.message.starts_with(&w.message), "{file}: {p}");
                    assert!(p.message.contains("an error in strict mode"), "{file}: {p}");
                }
            }
            Err(e) => panic!("{file}: strict mode gave {e}"),
        }
    }
    assert!(with_warnings > 0);
    // The kinds the issue was opened for are among them (counts are printed by the sweep of
    // `linkwork urdf check`; here the kinds must be found at all).
    for kind in [
        WarningKind::TriangleInequality,
        WarningKind::IndefiniteInertia,
        WarningKind::UnnamedMaterial,
        WarningKind::TextureWithoutFile,
        WarningKind::MeshNotFound,
        WarningKind::MimicIgnored,
    ] {
        assert!(kinds.contains(&kind), "no {kind} warning in the sweep: {kinds:?}");
    }
}
