//! `linkwork fk`, `linkwork ik` and `linkwork bench kinematics` as a user runs them: JSON against
//! the library, the caller's joint order, files with many inputs, and one-line errors.
#![allow(missing_docs, clippy::unwrap_used)]

mod common;

use common::{linkwork, temp_file};
use linkwork_testkit::{floats, max_diff, rows};
use std::process::Output;

use linkwork::description::robots;
use linkwork::description::urdf::UrdfOptions;
use linkwork::geometry::nalgebra::Matrix6xX;
use linkwork::kinematics::{Data, Reference, compute_frame_jacobian, forward_kinematics_frames};
use serde_json::Value;

fn json(out: &Output) -> Value {
    assert!(!out.stdout.is_empty(), "no output; stderr: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).unwrap()
}

/// `fk puma560` of the tool frame at q = [0.1, -0.5, 0.3, 0.7, -0.2, 0.4] with its Jacobian in
/// `reference`, as JSON.
fn puma_tool_fk(reference: &str) -> Vec<&str> {
    let q = ["0.1", "-0.5", "0.3", "0.7", "-0.2", "0.4"];
    let mut args = vec!["fk", "puma560", "--q"];
    args.extend(q);
    args.extend(["--frame", "tool", "--jacobian", reference, "--json"]);
    args
}

#[test]
fn fk_json_is_the_library_result_in_every_reference() {
    let model = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
    let tool = model.frame_index("tool").unwrap();
    let q = [0.1, -0.5, 0.3, 0.7, -0.2, 0.4];
    let mut data = Data::new(&model);
    forward_kinematics_frames(&model, &mut data, &q);
    let want = data.frame_in_world[tool].to_matrix4();
    for (name, reference) in [
        ("world", Reference::LocalWorldAligned),
        ("local", Reference::Local),
        ("spatial", Reference::World),
    ] {
        let out = linkwork(&puma_tool_fk(name));
        assert!(out.status.success(), "{}", stderr(&out));
        let v = json(&out);
        assert_eq!(v["robot"], "puma560");
        assert_eq!(v["frames"][0]["name"], "tool");
        let m = rows(&v["frames"][0]["matrix"]);
        for r in 0..4 {
            for c in 0..4 {
                assert!((m[r][c] - want[(r, c)]).abs() < 1e-15);
            }
        }
        let mut j = Matrix6xX::zeros(6);
        compute_frame_jacobian(&model, &mut data, &q, tool, reference, &mut j);
        assert_eq!(v["jacobian"]["reference"], name);
        let got = rows(&v["jacobian"]["rows"]);
        for r in 0..6 {
            for c in 0..6 {
                assert!((got[r][c] - j[(r, c)]).abs() < 1e-15, "{name} ({r}, {c})");
            }
        }
    }
    // Without --frame: every frame of the model.
    let v = json(&linkwork(&["fk", "puma560", "--q", "0", "0", "0", "0", "0", "0", "--json"]));
    assert_eq!(v["frames"].as_array().unwrap().len(), model.frames().len());
}

#[test]
fn joint_names_set_the_order_of_inputs_and_outputs() {
    let names: Vec<String> = (1..=6).rev().map(|k| format!("\"joint{k}\"")).collect();
    let file = temp_file(
        "fk.json",
        &format!(
            "{{\"joint_names\": [{}], \"configurations\": [[0.4, -0.2, 0.7, 0.3, -0.5, 0.1], [0, 0, 0, 0, 0, 0]]}}",
            names.join(", ")
        ),
    );
    let out = linkwork(&[
        "fk",
        "puma560",
        "--input",
        &file,
        "--frame",
        "tool",
        "--jacobian",
        "world",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v = json(&out);
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), 2);
    assert_eq!(v["joint_names"][0], "joint6");
    assert_eq!(floats(&results[0]["q"]), [0.4, -0.2, 0.7, 0.3, -0.5, 0.1]);
    // The same configuration in the model's order, from the command line.
    let direct = json(&linkwork(&puma_tool_fk("world")));
    assert_eq!(results[0]["frames"][0]["matrix"], direct["frames"][0]["matrix"]);
    // Jacobian columns follow the caller's order: column 0 is joint 6's.
    let (a, b) = (rows(&results[0]["jacobian"]["rows"]), rows(&direct["jacobian"]["rows"]));
    for r in 0..6 {
        for c in 0..6 {
            assert_eq!(a[r][c], b[r][5 - c]);
        }
    }
}

#[test]
fn ik_closed_form_gives_the_eight_puma_solutions() {
    let fk = json(&linkwork(&[
        "fk", "puma560", "--q", "2.11", "0.93", "-0.32", "-0.91", "0.53", "1.9", "--frame", "tool",
        "--json",
    ]));
    let pose: Vec<String> =
        rows(&fk["frames"][0]["matrix"]).concat().iter().map(|v| format!("{v:e}")).collect();
    let mut args = vec!["ik", "puma560", "--frame", "tool", "--all", "--json", "--pose"];
    args.extend(pose.iter().map(String::as_str));
    let out = linkwork(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    let v = json(&out);
    assert_eq!(v["status"], "solved");
    assert_eq!(v["solver"], "analytic");
    let solutions = v["solutions"].as_array().unwrap();
    assert_eq!(solutions.len(), 8);
    let flags: std::collections::BTreeSet<String> = solutions
        .iter()
        .map(|s| {
            let c = &s["configuration"];
            format!("{} {} {}", c["arm"], c["elbow"], c["wrist"])
        })
        .collect();
    assert_eq!(flags.len(), 8, "eight distinct ARM/ELBOW/WRIST flags");
    for s in solutions {
        assert!(
            s["position_error"].as_f64().unwrap() < 1e-9
                && s["orientation_error"].as_f64().unwrap() < 1e-9
        );
        let q: Vec<String> = floats(&s["q"]).iter().map(|v| format!("{v:e}")).collect();
        let mut fk_args = vec!["fk", "puma560", "--frame", "tool", "--json", "--q"];
        fk_args.extend(q.iter().map(String::as_str));
        let again = json(&linkwork(&fk_args));
        let (a, b) = (rows(&again["frames"][0]["matrix"]), rows(&fk["frames"][0]["matrix"]));
        let diff = max_diff(&a.concat(), &b.concat());
        assert!(diff < 1e-9, "{diff}");
    }
    // Without --all: one solution, the nearest to the seed.
    let mut one = args.clone();
    one.retain(|a| *a != "--all");
    one.extend(["--seed", "2.4", "2.1", "-2.7", "2.4", "-1.4", "-2.2"]);
    let v = json(&linkwork(&one));
    let s = &v["solutions"].as_array().unwrap()[0];
    assert_eq!(s["configuration"]["arm"], "left");
    assert_eq!(s["configuration"]["elbow"], "below");
}

#[test]
fn ik_closed_form_from_a_plain_urdf_without_dh_table() {
    // The Stanford arm's URDF given as a file: no DH table comes with it, the closed form is
    // derived from the joint axes (ClosedForm::from_model).
    let urdf = linkwork_testkit::robot_path("stanford.urdf");
    let urdf = urdf.to_str().unwrap();
    let q = ["0.4", "-0.7", "0.6", "0.5", "0.9", "-1.2"];
    let mut fk_args = vec!["fk", urdf, "--frame", "tool", "--json", "--q"];
    fk_args.extend(q);
    let fk = json(&linkwork(&fk_args));
    let pose: Vec<String> =
        rows(&fk["frames"][0]["matrix"]).concat().iter().map(|v| format!("{v:e}")).collect();
    let mut args = vec!["ik", urdf, "--frame", "tool", "--solver", "analytic", "--all", "--json"];
    args.push("--pose");
    args.extend(pose.iter().map(String::as_str));
    let out = linkwork(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    let v = json(&out);
    assert_eq!(v["status"], "solved", "{v}");
    assert_eq!(v["solver"], "analytic");
    let solutions = v["solutions"].as_array().unwrap();
    assert!(solutions.len() >= 2, "arm and wrist branches: {v}");
    let wanted: Vec<f64> = q.iter().map(|x| x.parse().unwrap()).collect();
    let mut nearest = f64::INFINITY;
    for s in solutions {
        assert!(s["position_error"].as_f64().unwrap() < 1e-9, "{s}");
        assert!(s["orientation_error"].as_f64().unwrap() < 1e-9, "{s}");
        let d = max_diff(&floats(&s["q"]), &wanted);
        nearest = nearest.min(d);
    }
    assert!(nearest < 1e-9, "the generating configuration is among the solutions: {nearest}");
}

#[test]
fn ik_numeric_solves_many_targets_from_a_file() {
    let file = temp_file(
        "ik.json",
        r#"{"joint_names": ["joint7", "joint6", "joint5", "joint4", "joint3", "joint2", "joint1"],
            "targets": [
              {"xyz_rpy": [0.4, 0.2, 0.5, 3.1, 0.0, 0.3]},
              {"pose": [[1, 0, 0, 0.3], [0, -1, 0, -0.2], [0, 0, -1, 0.4], [0, 0, 0, 1]], "seed": [0, 1.5, 0, -1.5, 0, 0.3, 0]},
              {"xyz_rpy": [3.0, 0.0, 0.0, 0.0, 0.0, 0.0]}
            ]}"#,
    );
    let out = linkwork(&["ik", "panda", "--frame", "tool", "--input", &file, "--json"]);
    assert_eq!(out.status.code(), Some(1), "the unreachable target fails the run");
    assert_eq!(stderr(&out).lines().count(), 1);
    let v = json(&out);
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), 3);
    assert_eq!(v["joint_names"][0], "joint7");
    for r in &results[..2] {
        assert_eq!(r["status"], "solved", "{r}");
        assert_eq!(r["solver"], "numeric");
        let s = &r["solutions"][0];
        assert!(s["position_error"].as_f64().unwrap() <= 1e-9);
        assert!(s["orientation_error"].as_f64().unwrap() <= 1e-9);
        assert_eq!(s["within_limits"], true);
    }
    // 3 m is beyond the Panda's reach bound (the sum of its link offsets): unreachable without a
    // search.
    assert_eq!(results[2]["status"], "unreachable");
    assert_eq!(results[2]["solutions"].as_array().unwrap().len(), 0);
    assert!(results[2]["message"].as_str().unwrap().contains("reaches at most"), "{}", results[2]);
}

#[test]
fn kinematics_input_errors_are_one_line() {
    let file = temp_file(
        "bad_names.json",
        r#"{"joint_names": ["joint1", "elbow"], "configurations": [[0, 0]]}"#,
    );
    let bad_names = format!("--input={}", file);
    let cases: &[(&str, i32, &str)] = &[
        ("fk puma560 --q 0 0 0", 1, "--q has 3 values; puma560 needs 6: 6 joint values"),
        ("fk puma560 --q 0 0 0 0 0 NaN", 1, "--q[5] = NaN is not finite"),
        ("fk puma560 --q 0 0 0 0 0 0 --frame hand", 1, "hand"),
        ("fk puma560 --q 0 0 0 0 0 0 --jacobian world", 2, "--frame"),
        ("fk puma560 {bad_names}", 1, "\"elbow\" is not a joint of puma560"),
        ("ik puma560 --frame tool", 2, "required"),
        ("ik puma560 --frame tool --xyz-rpy 0.3 0 NaN 0 0 0", 1, "not finite"),
        ("ik panda --frame tool --xyz-rpy 0.3 0 0.5 0 0 0 --solver analytic", 1, "no closed form"),
        ("ik puma560 --frame tool --xyz-rpy 0.3 0 0.5 0 0 0 --seed 1", 1, "--seed has 1 values"),
        (
            "ik puma560 --frame tool --pose 1 0 0 0 0 1 0 0 0 0 2 0 0 0 0 1",
            1,
            "not a homogeneous transform",
        ),
    ];
    for (line, code, needle) in cases {
        let line = line.replace("{bad_names}", &bad_names);
        let args: Vec<&str> = line.split_whitespace().collect();
        let out = linkwork(&args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(*code), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("linkwork: error: ") && err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn bench_kinematics_reports_every_call() {
    let out = linkwork(&["bench", "kinematics", "ur5", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v = json(&out);
    let names: Vec<&str> =
        v["results"].as_array().unwrap().iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["fk", "fk_frames", "joint_jacobians", "frame_jacobian", "ik_analytic_all", "ik_numeric"]
    );
    for r in v["results"].as_array().unwrap() {
        let t = r["median_ns"].as_f64().unwrap();
        assert!(t.is_finite() && t > 0.0);
    }
    assert_eq!(v["ik_numeric_success"], 1.0);
}
