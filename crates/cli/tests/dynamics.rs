//! `linkwork dynamics` and `linkwork bench dynamics` as a user runs them: JSON against the
//! library, the caller's joint order, a floating base, and one-line errors for bad states.
#![allow(missing_docs, clippy::unwrap_used)]

mod common;

use common::{json, linkwork, temp_file};

use linkwork::description::robots;
use linkwork::description::urdf::UrdfOptions;
use linkwork::dynamics::{Data, aba, crba, gravity, kinetic_energy, nonlinear_effects, rnea};
use linkwork_testkit::floats;

#[test]
fn dynamics_json_is_the_library_result_in_the_callers_order() {
    let model = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
    let q = [0.1, -0.5, 0.3, 0.7, -0.2, 0.4];
    let v = [0.5, 0.2, -0.3, 0.1, 0.4, -0.6];
    let a = [1.0, -2.0, 0.5, 0.0, 3.0, -1.0];
    let tau = [1.0, 2.0, 3.0, 0.1, 0.2, 0.3];
    let rev = |x: &[f64]| x.iter().rev().copied().collect::<Vec<f64>>();
    // The caller lists the joints backwards.
    let file = temp_file(
        "puma.json",
        &serde_json::json!({
            "joint_names": ["joint6", "joint5", "joint4", "joint3", "joint2", "joint1"],
            "cases": [{"q": rev(&q), "v": rev(&v), "a": rev(&a), "tau": rev(&tau)},
                      {"q": rev(&q), "v": rev(&v), "a": rev(&a)}]
        })
        .to_string(),
    );
    let doc = json(&linkwork(&["dynamics", "puma560", "--input", &file, "--json"]));
    assert_eq!(doc["names"][0], "joint6");
    let r = &doc["results"][0];
    let mut data = Data::new(&model);
    let close = |got: &[f64], want: &[f64]| {
        got.len() == want.len()
            && got.iter().zip(want).all(|(x, y)| (x - y).abs() <= 1e-12 * (1.0 + y.abs()))
    };
    assert!(close(
        &floats(&r["tau"]),
        &rev(rnea(&model, &mut data, &q, &v, &a).unwrap().as_slice())
    ));
    assert!(close(
        &floats(&r["ddq"]),
        &rev(aba(&model, &mut data, &q, &v, &tau).unwrap().as_slice())
    ));
    assert!(close(&floats(&r["g"]), &rev(gravity(&model, &mut data, &q).unwrap().as_slice())));
    assert!(close(
        &floats(&r["nle"]),
        &rev(nonlinear_effects(&model, &mut data, &q, &v).unwrap().as_slice())
    ));
    let m = crba(&model, &mut data, &q).unwrap().clone();
    for (i, row) in r["M"].as_array().unwrap().iter().enumerate() {
        for (j, x) in floats(row).iter().enumerate() {
            assert!((x - m[(5 - i, 5 - j)]).abs() < 1e-12, "M[{i}][{j}]");
        }
    }
    let t = kinetic_energy(&model, &mut data, &q, &v).unwrap();
    assert!((r["kinetic_energy"].as_f64().unwrap() - t).abs() < 1e-12);
    assert!(doc["results"][1].get("ddq").is_none(), "no tau, no ddq");
}

#[test]
fn a_floating_base_takes_position_quaternion_and_body_twist_first() {
    let model = robots::load("biped", &UrdfOptions::floating()).unwrap().model;
    let mut q = model.neutral();
    q[2] = 0.3;
    q[3..7].copy_from_slice(&[0.0, 0.0, 0.6, 0.8]);
    let v: Vec<f64> = (0..model.nv()).map(|k| 0.1 * k as f64 - 0.4).collect();
    let a: Vec<f64> = (0..model.nv()).map(|k| 0.2 - 0.05 * k as f64).collect();
    let file = temp_file(
        "biped.json",
        &serde_json::json!({"cases": [{"q": q, "v": v, "a": a}]}).to_string(),
    );
    let doc = json(&linkwork(&["dynamics", "biped", "--floating", "--input", &file, "--json"]));
    assert_eq!(doc["names"][0], "root_joint.x");
    let mut data = Data::new(&model);
    let want = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
    let got = floats(&doc["results"][0]["tau"]);
    assert_eq!(got.len(), model.nv());
    assert!(got.iter().zip(want.iter()).all(|(x, y)| (x - y).abs() < 1e-12));
}

#[test]
fn bad_states_are_one_line_errors() {
    let six = "[0, 0, 0, 0, 0, 0]";
    let cases = [
        (format!(r#"{{"cases": [{{"q": [0, 0], "v": {six}, "a": {six}}}]}}"#), "puma560", false, "cases[0].q has 2 values"),
        (format!(r#"{{"cases": [{{"q": {six}, "v": [0, 0, 0, 0, 0, NaN], "a": {six}}}]}}"#), "puma560", false, "schema"),
        (format!(r#"{{"cases": [{{"q": {six}, "v": {six}, "a": {six}, "w": 1}}]}}"#), "puma560", false, "schema"),
        (r#"{"cases": [{"q": [0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], "v": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], "a": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}]}"#.to_owned(), "biped", true, "quaternion has norm 2"),
        (format!(r#"{{"joint_names": ["joint1"], "cases": [{{"q": {six}, "v": {six}, "a": {six}}}]}}"#), "puma560", false, "joint_names: missing"),
    ];
    for (k, (text, robot, floating, needle)) in cases.iter().enumerate() {
        let file = temp_file(&format!("bad{k}.json"), text);
        let mut args = vec!["dynamics", robot, "--input", &file];
        if *floating {
            args.push("--floating");
        }
        let out = linkwork(&args);
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert_eq!(out.status.code(), Some(1), "{text}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{needle:?} not in {err}");
    }
}

#[test]
fn bench_dynamics_reports_every_call() {
    let doc = json(&linkwork(&["bench", "dynamics", "biped", "--floating", "--json"]));
    let names: Vec<&str> =
        doc["results"].as_array().unwrap().iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["rnea", "nle", "gravity", "crba", "aba", "minv", "fk"]);
    assert!(
        doc["results"].as_array().unwrap().iter().all(|r| r["median_ns"].as_f64().unwrap() > 0.0)
    );
    assert_eq!(doc["nv"], 18);
}

#[test]
fn bench_control_reports_every_update_and_names_a_robot_it_cannot_drive() {
    let doc = json(&linkwork(&["bench", "control", "arm2", "--json"]));
    let names: Vec<&str> =
        doc["results"].as_array().unwrap().iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["pd_update", "pd_gravity_update", "computed_torque_update", "manager_tick_rk4"]
    );
    assert!(
        doc["results"].as_array().unwrap().iter().all(|r| r["median_ns"].as_f64().unwrap() > 0.0)
    );
    assert_eq!(doc["nv"], 2);
    // The built-in Panda has no inertias: its last joint moves none.
    let out = linkwork(&["bench", "control", "panda"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("joint7"));
    // No moving joints: the plant says so (not a reference of zero joints).
    let urdf = temp_file(
        "fixed_only.urdf",
        r#"<robot name="f"><link name="a"/><link name="b"/><joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#,
    );
    let out = linkwork(&["bench", "control", &urdf]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("has no moving joints"));
}
