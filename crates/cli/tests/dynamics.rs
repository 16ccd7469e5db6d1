//! `linkwork dynamics` and `linkwork bench dynamics` as a user runs them: JSON against the
//! library, the caller's joint order, a floating base, and one-line errors for bad states.
#![allow(missing_docs, clippy::unwrap_used)]

mod common;

use common::{fails_with, json, linkwork, temp_file};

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

/// `--derivatives`: the library's matrices in the caller's joint order (rows and columns), ABA's
/// only for a case with tau, and the text output names each matrix.
#[test]
fn derivatives_are_the_library_matrices_in_the_callers_order() {
    use linkwork::dynamics::{aba_derivatives, gravity_derivatives, rnea_derivatives};
    let model = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
    let q = [0.1, -0.5, 0.3, 0.7, -0.2, 0.4];
    let v = [0.5, 0.2, -0.3, 0.1, 0.4, -0.6];
    let a = [1.0, -2.0, 0.5, 0.0, 3.0, -1.0];
    let tau = [1.0, 2.0, 3.0, 0.1, 0.2, 0.3];
    let rev = |x: &[f64]| x.iter().rev().copied().collect::<Vec<f64>>();
    let file = temp_file(
        "puma_derivatives.json",
        &serde_json::json!({
            "joint_names": ["joint6", "joint5", "joint4", "joint3", "joint2", "joint1"],
            "cases": [{"q": rev(&q), "v": rev(&v), "a": rev(&a), "tau": rev(&tau)},
                      {"q": rev(&q), "v": rev(&v), "a": rev(&a)}]
        })
        .to_string(),
    );
    let args = ["dynamics", "puma560", "--input", &file, "--json", "--derivatives"];
    let doc = json(&linkwork(&args));
    let r = &doc["results"][0];
    let mut data = Data::new(&model);
    let check = |field: &str, want: &linkwork::geometry::nalgebra::DMatrix<f64>| {
        let rows = r[field].as_array().unwrap_or_else(|| panic!("{field} missing"));
        assert_eq!(rows.len(), 6, "{field}");
        let mut compared = 0;
        for (i, row) in rows.iter().enumerate() {
            for (j, x) in floats(row).iter().enumerate() {
                let y = want[(5 - i, 5 - j)];
                assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{field}[{i}][{j}]: {x} vs {y}");
                compared += 1;
            }
        }
        assert_eq!(compared, 36, "{field}");
    };
    let d = rnea_derivatives(&model, &mut data, &q, &v, &a).unwrap();
    let (dq, dv) = (d.dtau_dq.clone(), d.dtau_dv.clone());
    check("dtau_dq", &dq);
    check("dtau_dv", &dv);
    check("dg_dq", &gravity_derivatives(&model, &mut data, &q).unwrap().clone());
    let d = aba_derivatives(&model, &mut data, &q, &v, &tau).unwrap();
    let (dq, dv, dtau) = (d.ddq_dq.clone(), d.ddq_dv.clone(), d.ddq_dtau.clone());
    check("ddq_dq", &dq);
    check("ddq_dv", &dv);
    check("ddq_dtau", &dtau);
    let second = &doc["results"][1];
    assert!(second.get("dtau_dq").is_some() && second.get("ddq_dq").is_none(), "no tau, no ABA");
    // Without the flag, no matrices.
    let plain = json(&linkwork(&args[..5]));
    assert!(plain["results"][0].get("dtau_dq").is_none());
    let text = linkwork(&args[..4].iter().chain(&["--derivatives"]).copied().collect::<Vec<_>>());
    let text = String::from_utf8(text.stdout).unwrap();
    for name in ["dtau/dq =", "dtau/dv =", "dg/dq =", "dddq/dq =", "dddq/dtau = M^-1 ="] {
        assert!(text.contains(name), "{name} not in the text output");
    }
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

/// `linkwork control`: the library's arm2 figures through the binary (1 s of the issue's
/// reference), the model error, encoders and delay, the SVG, and bad input.
#[test]
fn control_runs_the_joint_laws_on_the_plant_and_refuses_bad_input() {
    let sine = temp_file(
        "sine.json",
        r#"{"generator": "sinusoid", "center": [0.3, 0.6], "amplitude": [0.8, 0.6],
            "frequency": [3.141592653589793, 6.283185307179586], "duration": 1}"#,
    );
    let run = |extra: &[&str]| {
        let mut args = vec!["control", "arm2", "--reference", sine.as_str(), "--json"];
        args.extend_from_slice(extra);
        json(&linkwork(&args))
    };
    let rms = |doc: &serde_json::Value| -> Vec<f64> {
        doc["rms_error"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
    };
    let (pd, pdg, ctc) = (
        run(&["--controller", "pd"]),
        run(&["--controller", "pdg"]),
        run(&["--controller", "ctc"]),
    );
    assert_eq!(ctc["ticks"], 1000);
    assert_eq!(ctc["joints"], serde_json::json!(["joint1", "joint2"]));
    let (pd, pdg, ctc) = (rms(&pd), rms(&pdg), rms(&ctc));
    for j in 0..2 {
        assert!(ctc[j] < 1e-3 && ctc[j] < 0.1 * pdg[j] && pdg[j] < pd[j], "{pd:?} {pdg:?} {ctc:?}");
    }
    // A plant 20 % heavier: computed torque loses accuracy, the integral wins some back.
    let heavy = rms(&run(&["--controller", "ctc", "--mass-error", "0.2"]));
    let heavy_i = rms(&run(&["--controller", "ctc-i", "--mass-error", "0.2"]));
    assert!(heavy[0] > 10.0 * ctc[0] && heavy_i[0] < heavy[0], "{heavy:?} {heavy_i:?}");
    // Encoders of 12 bits (1.5 mrad) and 2 ticks of delay: worse than ideal, still tracking.
    let sensed = rms(&run(&["--controller", "ctc", "--encoder-bits", "12", "--delay", "2"]));
    assert!(sensed[0] > ctc[0] && sensed[0] < 0.05, "{sensed:?}");
    // 2 kg the controller does not know at the end of the arm.
    let payload = rms(&run(&["--controller", "ctc", "--payload", "2"]));
    assert!(payload[0] > 100.0 * ctc[0], "{payload:?}");
    // Text and the plot.
    let plot = std::env::temp_dir().join(format!("linkwork_control_{}.svg", std::process::id()));
    let plot = plot.to_str().unwrap();
    let out =
        linkwork(&["control", "arm2", "--reference", &sine, "--svg", plot, "--duration", "0.2"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("ctc on arm2 at 1000 Hz") && text.contains("joint2"), "{text}");
    let svg = std::fs::read_to_string(plot).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("torque") && !svg.contains("NaN"));
    let _ = std::fs::remove_file(plot);
    // Bad input, each named.
    let fails = |extra: &[&str], what: &str| {
        let mut args = vec!["control", "arm2", "--reference", sine.as_str()];
        args.extend_from_slice(extra);
        let out = linkwork(&args);
        assert_eq!(out.status.code(), Some(1), "{extra:?}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(e.contains(what), "{extra:?}: {e}");
    };
    fails(&["--mass-error", "-2"], "--mass-error");
    fails(&["--encoder-bits", "0"], "--encoder-bits");
    fails(&["--rate", "0"], "--rate");
    fails(&["--duration", "1e300"], "exceed the limit");
    fails(&["--duration", "1e-300"], "shorter than one period");
    // A tiny rate is refused in a short line: the numbers in exponent notation, not 300 digits.
    fails(&["--rate", "1e-300", "--duration", "1"], "the 1e-300 Hz loop (1e300 s)");
    let three = temp_file(
        "three.json",
        r#"{"generator": "sinusoid", "center": [0, 0, 0], "amplitude": [1, 1, 1],
            "frequency": [1, 1, 1], "duration": 1}"#,
    );
    let out = linkwork(&["control", "arm2", "--reference", &three]);
    assert_eq!(out.status.code(), Some(1));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("3 coordinates") && e.contains("joint1, joint2"), "{e}");
}

/// `linkwork sim`: computed torque on rapier as on the dynamics plant (within 2×), a scene with
/// objects on the ground, faults and the watchdog, the recording, and bad input.
#[test]
fn sim_runs_the_controllers_on_rapier_with_a_scene_faults_and_a_record() {
    let sine = temp_file(
        "sim_sine.json",
        r#"{"generator": "sinusoid", "center": [0.3, 0.6], "amplitude": [0.8, 0.6],
            "frequency": [3.141592653589793, 6.283185307179586], "duration": 2}"#,
    );
    let scene = temp_file(
        "scene.json",
        r#"{"base": {"xyz": [0, 0, 1.2]}, "ground": {"friction": 0.7},
            "objects": [{"name": "crate", "shape": {"box": [0.2, 0.2, 0.2]}, "xyz": [0.6, 0, 0.5], "mass": 1}]}"#,
    );
    let run = |extra: &[&str]| {
        let mut args = vec!["sim", "arm2", "--reference", sine.as_str(), "--json"];
        args.extend_from_slice(extra);
        json(&linkwork(&args))
    };
    let rms = |doc: &serde_json::Value| -> Vec<f64> {
        doc["rms_error"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
    };
    let rapier = run(&["--scene", &scene]);
    let dynamics = run(&["--backend", "dynamics"]);
    assert_eq!(rapier["backend"], "rapier");
    assert_eq!(rapier["ticks"], 2000);
    let (a, b) = (rms(&rapier), rms(&dynamics));
    assert!(a.iter().zip(&b).all(|(a, b)| *a <= 2.0 * b && *a < 1e-3), "{a:?} {b:?}");
    let contacts = rapier["contacts"].as_array().unwrap();
    assert!(contacts.iter().any(|c| c["on"] == "crate" && c["by"] == "ground"), "{contacts:?}");
    // Encoders of 12 bits and 2 ticks of delay: worse than ideal, still tracking.
    let sensed = rms(&run(&["--encoder-bits", "12", "--delay", "2"]));
    assert!(sensed.iter().zip(&a).all(|(s, a)| *s > *a && *s < 0.05), "{sensed:?}");
    // The controller's commands stop at 1 s: the watchdog holds two commands a tick after 10.
    let stalled = run(&["--fault", "stall@1", "--fault", "stuck:joint1/position=0.3@0.5+0.01"]);
    assert_eq!(stalled["stalled_at"], 1000);
    assert_eq!(stalled["watchdog_held"], 2 * (2000 - 1010));
    assert_eq!(stalled["faults"][0]["kind"], "stuck");
    assert_eq!(stalled["faults"][0]["active_ticks"], 10);
    // A record of every tick.
    let record = std::env::temp_dir().join(format!("linkwork_sim_{}.csv", std::process::id()));
    let record = record.to_str().unwrap();
    let doc = run(&["--scene", &scene, "--record", record, "--duration", "0.5"]);
    assert_eq!(doc["record"], record);
    let text = std::fs::read_to_string(record).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "t");
    assert!(header.contains(&"contact/crate/force.z") && header.contains(&"command/joint1/effort"));
    assert_eq!(lines.count(), 500);
    assert!(!std::path::Path::new(&format!("{record}.partial")).exists());
    let _ = std::fs::remove_file(record);
    // Bad input, each one line naming what is wrong.
    let fails = |extra: &[&str], what: &str| {
        let mut args = vec!["sim", "arm2", "--reference", sine.as_str()];
        args.extend_from_slice(extra);
        fails_with(&args, what);
    };
    let unknown_key = temp_file("bad_scene.json", r#"{"ground": {"frction": 1}}"#);
    let huge =
        temp_file("huge_scene.json", r#"{"objects": [{"name": "a", "shape": {"sphere": 1e999}}]}"#);
    let negative = temp_file(
        "neg_scene.json",
        r#"{"objects": [{"name": "a", "shape": {"box": [1, 1, -1]}}]}"#,
    );
    fails(&["--scene", &unknown_key], "unknown field `frction`");
    fails(&["--scene", &huge], "huge_scene.json");
    fails(&["--scene", &negative], "size.z must be positive");
    fails(&["--substeps", "0"], "--substeps");
    fails(&["--fault", "dropout:joint9/position@1"], "joint9/position");
    fails(&["--fault", "melt@1"], "unknown fault");
    fails(&["--backend", "dynamics", "--scene", &scene], "needs contacts");
    fails(&["--floating", "--backend", "dynamics"], "fixed-base");
    fails(&["--encoder-bits", "60"], "--encoder-bits");
    // Without the rerun feature (CI's build), --rerun says how to build it.
    if !cfg!(feature = "rerun") {
        fails(&["--rerun", "run.rrd"], "--features rerun");
    }
    let fixed = temp_file(
        "sim_fixed_only.urdf",
        r#"<robot name="f"><link name="a"/><link name="b"/><joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#,
    );
    let out = linkwork(&["sim", &fixed, "--reference", &sine]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("has no moving joints"));
}

/// `linkwork walk`: the biped's 10 steps played back (the multibody ZMP within millimetres of
/// its reference and inside the feet), a shorter walk on rapier's ground, the picture, and bad
/// gaits as one-line errors.
#[test]
fn walk_plays_back_and_simulates_the_biped_and_refuses_bad_gaits() {
    let v = json(&linkwork(&["walk", "--json"]));
    assert_eq!(v["backend"], "plan");
    assert_eq!(v["fell"], false);
    assert_eq!(v["footsteps"].as_array().unwrap().len(), 11);
    assert!(v["zmp_tracking"]["max"].as_f64().unwrap() < 0.01, "{v}");
    assert!(v["cart_table"]["rms"].as_f64().unwrap() < 0.002, "{v}");
    assert!(v["min_margin"].as_f64().unwrap() > 0.02, "{v}");
    let filter = floats(&v["dynamics_filter"]);
    assert_eq!(filter.len(), 3);
    assert!(filter[2] < filter[0], "{filter:?}");
    let path = v["com_path"].as_array().unwrap();
    let end = floats(&path[path.len() - 1]);
    assert!((end[1] - 0.5).abs() < 1e-3 && end[2].abs() < 1e-3, "{end:?}");
    let svg_path = std::env::temp_dir().join(format!("linkwork_walk_{}.svg", std::process::id()));
    let svg_path = svg_path.to_str().unwrap();
    let out = linkwork(&["walk", "--steps", "4", "--backend", "sim", "--json", "--svg", svg_path]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    assert_eq!(v["backend"], "sim");
    assert_eq!(v["fell"], false, "{v}");
    assert!(v["min_margin"].as_f64().unwrap() >= 0.0, "{v}");
    let path = v["com_path"].as_array().unwrap();
    let end = floats(&path[path.len() - 1]);
    assert!((end[1] - 0.2).abs() < 0.02, "{end:?}");
    let svg = std::fs::read_to_string(svg_path).unwrap();
    assert!(svg.starts_with("<svg") && svg.matches("<polygon").count() == 7, "{svg}");
    assert!(!svg.contains("NaN"), "no NaN in the picture");
    let _ = std::fs::remove_file(svg_path);
    fails_with(&["walk", "--step-width", "0.05"], "step_width");
    fails_with(&["walk", "--single-support", "0"], "single_support");
    fails_with(&["walk", "--step-length", "nan"], "commands[0]");
    fails_with(&["walk", "--step-length", "0.3"], "beyond the legs' reach");
    fails_with(&["walk", "--single-support", "1e300"], "at most 10⁸");
    let out = linkwork(&["walk", "--steps", "-1"]);
    assert_eq!(out.status.code(), Some(2));
}
