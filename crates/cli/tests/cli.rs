//! The `linkwork` binary as a user runs it: outputs, exit codes and one-line errors.
#![allow(missing_docs, clippy::unwrap_used)]

mod common;
#[path = "cli/hardening.rs"]
mod hardening;
#[path = "cli/programs.rs"]
mod programs;
#[path = "cli/view.rs"]
mod view;

use common::{fails_with, linkwork};

use linkwork_testkit::{floats, max_diff};
use serde_json::Value;

fn fixture(name: &str) -> String {
    linkwork_testkit::fixture_path("cli", name).display().to_string()
}

/// The acceptance check: `convert --rpy 0.1 0.2 0.3 --json` against scipy's
/// `Rotation.from_euler("xyz", [0.1, 0.2, 0.3])` (fixture written by `cargo xtask oracle`).
#[test]
fn convert_rpy_agrees_with_scipy_to_1e_12() {
    let out = linkwork(&["geometry", "convert", "--rpy", "0.1", "0.2", "0.3", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let got: Value = serde_json::from_slice(&out.stdout).unwrap();
    let want: Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("scipy_convert_rpy.json")).unwrap())
            .unwrap();

    let rows = |v: &Value| -> Vec<f64> { linkwork_testkit::rows(v).concat() };
    assert!(max_diff(&rows(&got["matrix"]), &rows(&want["matrix"])) < 1e-12);
    assert!(max_diff(&floats(&got["quaternion_xyzw"]), &floats(&want["quaternion_xyzw"])) < 1e-12);
    assert!(
        max_diff(&floats(&got["axis_angle"]["axis"]), &floats(&want["axis_angle"]["axis"])) < 1e-12
    );
    assert!(
        (got["axis_angle"]["angle"].as_f64().unwrap()
            - want["axis_angle"]["angle"].as_f64().unwrap())
        .abs()
            < 1e-12
    );
    assert!(max_diff(&floats(&got["rpy"]), &floats(&want["rpy_back"])) < 1e-12);
    assert_eq!(got["euler"]["sequence"], "ZYX");
    assert!(max_diff(&floats(&got["euler"]["angles"]), &floats(&want["euler_ZYX"])) < 1e-12);
    assert_eq!(got["gimbal_lock"], false);
    let mut keys: Vec<&str> = got.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["axis_angle", "euler", "gimbal_lock", "matrix", "quaternion_xyzw", "rpy"]);
}

#[test]
fn text_output_names_every_representation() {
    let out = linkwork(&[
        "geometry",
        "convert",
        "--euler",
        "zxz",
        "0.3",
        "-0.4",
        "1.0",
        "--euler-seq",
        "zxz",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "rotation matrix",
        "quaternion [x, y, z, w]",
        "axis-angle",
        "rpy [roll, pitch, yaw]",
        "euler zxz",
        "gimbal lock: no",
    ] {
        assert!(text.contains(needle), "{needle} missing from\n{text}");
    }
    // The Euler angles come back (−0.4 is outside zxz's middle range [0, π], so the equivalent
    // triple (0.3 + π, 0.4, 1.0 − π) is printed).
    assert!(
        text.contains("euler zxz:                [-2.841592654,  0.400000000, -2.141592654] rad"),
        "{text}"
    );
}

#[test]
fn user_errors_are_one_line_with_a_non_zero_exit_code() {
    let cases: &[(&[&str], i32, &str)] = &[
        (
            &["geometry", "convert", "--rpy", "nan", "0", "0"],
            1,
            "--rpy: roll angle is not finite: NaN",
        ),
        (&["geometry", "convert", "--rpy", "0", "inf", "0"], 1, "pitch angle is not finite: inf"),
        (
            &["geometry", "convert", "--euler", "XYX", "1", "nan", "0"],
            1,
            "angles[1] is not finite: NaN",
        ),
        (
            &["geometry", "convert", "--euler", "ABC", "1", "2", "3"],
            1,
            "unknown Euler sequence \"ABC\"",
        ),
        (
            &["geometry", "convert", "--euler", "xyz", "1", "two", "3"],
            1,
            "angle \"two\" is not a number",
        ),
        (
            &["geometry", "convert", "--rpy", "0", "0", "0", "--euler-seq", "xyzz"],
            1,
            "--euler-seq: unknown Euler sequence",
        ),
        (
            &["geometry", "convert", "--matrix", "1", "0", "0", "0", "1", "0", "0", "0", "-1"],
            1,
            "determinant is -1",
        ),
        (
            &["geometry", "convert", "--matrix", "1", "0", "0", "0", "1", "0", "0", "0", "2"],
            1,
            "not orthonormal",
        ),
        (&["geometry", "convert", "--axis-angle", "0", "0", "0", "1"], 1, "zero length"),
        (
            &["geometry", "convert", "--axis-angle", "nan", "0", "1", "1"],
            1,
            "axis[0] is not finite",
        ),
        (&["geometry", "convert", "--quaternion", "0", "0", "0", "0"], 1, "not a unit quaternion"),
        (&["geometry", "convert"], 2, "required arguments were not provided"),
        (
            &[
                "geometry", "convert", "--rpy", "0", "0", "0", "--matrix", "1", "0", "0", "0", "1",
                "0", "0", "0", "1",
            ],
            2,
            "cannot be used with",
        ),
        (&["geometry", "convert", "--rpy", "x", "0", "0"], 2, "invalid value 'x'"),
        (
            &["geometry", "convert", "--rpy", "0", "0", "0", "--rpy", "1", "1", "1"],
            2,
            "cannot be used multiple times",
        ),
        (
            &[
                "geometry", "convert", "--matrix", "1", "0", "0", "0", "1", "0", "0", "0", "1",
                "--matrix", "1", "0", "0", "0", "1", "0", "0", "0", "1",
            ],
            2,
            "cannot be used multiple times",
        ),
        (
            &["geometry", "convert", "--axis-angle", "1e200", "1e200", "1e200", "nan"],
            1,
            "angle is not finite",
        ),
        (
            &["geometry", "convert", "--axis-angle", "0", "0", "0", "1"],
            1,
            "rotation axis [0, 0, 0] has zero length",
        ),
        (
            &["geometry", "solve", "/definitely/not/here.json"],
            1,
            "/definitely/not/here.json: cannot be read",
        ),
        (&["geometry"], 2, "usage: linkwork geometry <COMMAND>"),
        (&["teleport"], 2, "unrecognized subcommand 'teleport'"),
    ];
    for (args, code, needle) in cases {
        let out = linkwork(args);
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(*code), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("linkwork: error: ") && err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked") && !err.contains("backtrace"), "{err}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn solve_files_in_both_forms() {
    let frames = linkwork(&["geometry", "solve", &fixture("grasp_frames.json"), "--json"]);
    assert!(frames.status.success(), "{}", String::from_utf8_lossy(&frames.stderr));
    let frames: Value = serde_json::from_slice(&frames.stdout).unwrap();
    assert_eq!(frames["parent"], "base");
    assert_eq!(frames["child"], "end");
    assert_eq!(frames["path"].as_array().unwrap().len(), 5);
    let equation = linkwork(&["geometry", "solve", &fixture("grasp_equation.json"), "--json"]);
    assert!(equation.status.success(), "{}", String::from_utf8_lossy(&equation.stderr));
    let equation: Value = serde_json::from_slice(&equation.stdout).unwrap();
    assert_eq!(equation["name"], "T6");
    // Both forms describe the same grasp and give the same T6.
    let rows = |v: &Value| -> Vec<f64> { linkwork_testkit::rows(v).concat() };
    assert!(max_diff(&rows(&frames["matrix"]), &rows(&equation["matrix"])) < 1e-12);
    assert!(max_diff(&floats(&frames["xyz"]), &[0.5, 0.3, 0.12]) < 1e-12);
    assert!(frames["residual"]["translation"].as_f64().unwrap() < 1e-12);

    let text = linkwork(&["geometry", "solve", &fixture("grasp_frames.json")]);
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(text.contains("through base → world → object → effector → end"), "{text}");
    assert!(text.contains("loop residual"), "{text}");
}

#[test]
fn malformed_solve_files_are_named_errors() {
    let dir = std::env::temp_dir().join(format!("linkwork-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("{", "EOF while parsing"),
        (
            r#"{"transforms": [], "unknown": {"parent": "a", "child": "b"}, "colour": 1}"#,
            "unknown field `colour`",
        ),
        (
            r#"{"transforms": [{"parent": "a", "child": "b"}], "unknown": {"parent": "b", "child": "c"}}"#,
            "transforms[0]: needs \"matrix\" or \"xyz\"/\"rpy\"",
        ),
        (
            r#"{"transforms": [{"parent": "a", "child": "b", "xyz": [0, 0, 0]}], "unknown": {"parent": "b", "child": "c"}}"#,
            "frames \"b\" and \"c\" are not connected",
        ),
        (
            r#"{"transforms": [{"parent": "a", "child": "b", "matrix": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}], "unknown": {"parent": "a", "child": "b"}}"#,
            "transforms[0]: matrix is not orthonormal",
        ),
        (
            r#"{"transforms": [{"parent": "a", "child": "b", "xyz": [0,0,0]}], "unknown": {"parent": "a", "child": "b"}}"#,
            "unknown: there is already a transform between \"a\" and \"b\"",
        ),
        (
            r#"{"frames": ["a"], "transforms": [{"parent": "a", "child": "b", "xyz": [0,0,0]}], "unknown": {"parent": "a", "child": "c"}}"#,
            "frame \"b\" is not in \"frames\"",
        ),
        (r#"{"transforms": []}"#, "needs \"unknown\" (frame form) or \"equation\""),
        (
            r#"{"equation": {"lhs": ["Z", "T6"], "rhs": ["B"]}, "transforms": [{"name": "Z", "xyz": [0,0,0]}]}"#,
            "2 unknown transforms (T6, B)",
        ),
        (
            r#"{"equation": {"lhs": ["Z"], "rhs": ["B"]}, "transforms": [{"name": "Q", "xyz": [0,0,0]}]}"#,
            "transforms[0]: invalid transform equation: the equation has no factor \"Q\"",
        ),
        (
            r#"{"transforms": [{"parent": "w", "child": "a", "xyz": [0,0,0]}, {"parent": "a", "child": "b", "xyz": [1,0,0]}, {"parent": "w", "child": "b", "xyz": [2,0,0]}, {"parent": "w", "child": "c", "xyz": [0,0,0]}], "unknown": {"parent": "c", "child": "b"}}"#,
            "does not close: residual 1e0 m",
        ),
    ];
    for (i, (body, needle)) in cases.iter().enumerate() {
        let path = dir.join(format!("case{i}.json"));
        std::fs::write(&path, body).unwrap();
        let out = linkwork(&["geometry", "solve", path.to_str().unwrap()]);
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(1), "case {i}: {err}");
        assert_eq!(err.lines().count(), 1, "case {i}: {err}");
        assert!(err.contains(needle), "case {i}: {err}");
        assert!(err.contains(&format!("case{i}.json")), "case {i} does not name the file: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_demo_runs_on_built_in_defaults_and_writes_its_report() {
    let dir = std::env::temp_dir().join(format!("linkwork-demo-test-{}", std::process::id()));
    let shown = dir.display().to_string();
    let out = linkwork(&["demo", "--out", &shown]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "Z·T6·E = B·G",
        "T6 = Z⁻¹·B·G·E⁻¹",
        "gimbal_lock = true",
        "12. Walking",
        "on rapier: no fall",
        "13. Control",
        "144 updates, 35.7 Hz",
        "14. Simulated hardware",
        "15. Path planning",
        "the straight joint motion collides",
        "16. Architectures",
        "17. Finale",
        "the box arrived",
        "All checks passed",
    ] {
        assert!(text.contains(needle), "{needle} missing from the demo");
    }
    // report.html shows every picture, each an SVG beside it, and the printed text.
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let pictures: Vec<&str> =
        html.split("<img src=\"").skip(1).filter_map(|s| s.split('"').next()).collect();
    assert_eq!(pictures.len(), 12, "{pictures:?}");
    for p in &pictures {
        let svg = std::fs::read_to_string(dir.join(p)).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("</svg>"), "{p}");
        let png = std::fs::read(dir.join(p).with_extension("png")).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{p}: no PNG beside it");
    }
    for file in [
        "cspace_map.svg",
        "pick_and_place.svg",
        "control_laws.svg",
        "puma_time_optimal.svg",
        "puma_workspace.svg",
        "puma_manipulability.svg",
        "room_rrt_connect.svg",
        "room_quadtree.svg",
        "biped_walk.svg",
    ] {
        assert!(pictures.contains(&file), "{file} missing");
    }
    // The finale's 3D view, linked from the report.
    assert!(html.contains("<a href=\"pick_and_place.html\">"));
    let view = std::fs::read_to_string(dir.join("pick_and_place.html")).unwrap();
    assert!(view.contains("linkwork-data"));
    assert!(html.contains("17. Finale") && html.contains("&lt;") == text.contains('<'));
    let report = dir.join("report.html");
    assert!(text.contains(&format!("12 pictures and the report: {}", report.display())));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_demo_lists_its_sections_and_runs_one() {
    let out = linkwork(&["demo", "--list"]);
    assert!(out.status.success());
    let list = String::from_utf8(out.stdout).unwrap();
    assert_eq!(list.lines().count(), 17, "{list}");
    assert!(list.contains("12  walking") && list.contains("17  finale"), "{list}");
    let out = linkwork(&["demo", "--section", "3"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("3. The grasp equation") && !text.contains("1. Orientation"), "{text}");
    fails_with(&["demo", "--section", "99"], "no section 99");
}

fn robots_dir() -> std::path::PathBuf {
    linkwork_testkit::robot_path("")
}

#[test]
fn info_describes_built_in_and_file_robots() {
    let out = linkwork(&["info", "puma560", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (v["name"].as_str(), v["nq"].as_u64(), v["nv"].as_u64()),
        (Some("puma560"), Some(6), Some(6))
    );
    let joints = v["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 6);
    assert_eq!(joints[0]["name"], "joint1");
    assert_eq!(joints[0]["type"], "revolute");
    assert!(joints[0]["limits"]["lower"][0].as_f64().unwrap() < 0.0);
    assert!((v["total_mass"].as_f64().unwrap() - 23.45).abs() < 1e-12);
    assert!(v["frames"].as_array().unwrap().iter().any(|f| f["name"] == "tool"));
    assert!(
        v["links"].as_array().unwrap().iter().any(|l| l["name"] == "link2" && l["mass"] == 17.4)
    );

    let path = robots_dir().join("biped.urdf");
    let out = linkwork(&["info", path.to_str().unwrap(), "--floating", "--json"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (v["nq"].as_u64(), v["nv"].as_u64(), v["floating"].as_bool()),
        (Some(19), Some(18), Some(true))
    );
    assert_eq!(v["joints"][0]["type"], "free-flyer");

    let table = robots_dir().join("ur5.dh.json");
    let out = linkwork(&["info", table.to_str().unwrap()]);
    assert!(String::from_utf8(out.stdout).unwrap().starts_with("ur5: 6 moving joints"));

    let out = linkwork(&["info", "r2d2"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1);
    assert!(err.contains("unknown robot \"r2d2\"") && err.contains("puma560"), "{err}");
}

#[test]
fn from_dh_reproduces_the_committed_robot_files() {
    for name in [
        "planar2r", "planar3r", "puma560", "stanford", "scara", "pa10_6c", "pa10_7c", "lwr4", "ur5",
    ] {
        let table = robots_dir().join(format!("{name}.dh.json"));
        let out = linkwork(&["urdf", "from-dh", table.to_str().unwrap()]);
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let committed = std::fs::read_to_string(robots_dir().join(format!("{name}.urdf"))).unwrap();
        assert_eq!(
            String::from_utf8(out.stdout).unwrap(),
            committed,
            "robots/{name}.urdf is not `linkwork urdf from-dh robots/{name}.dh.json`"
        );
    }
}

#[test]
fn urdf_check_reports_every_problem_and_never_panics() {
    let ok = linkwork(&["urdf", "check", robots_dir().join("ur5.urdf").to_str().unwrap()]);
    assert!(ok.status.success());
    assert!(
        String::from_utf8(ok.stdout)
            .unwrap()
            .contains("valid (15 links, 14 joints, nq = 6, nv = 6, 0 warning(s))")
    );

    let dir = std::env::temp_dir().join(format!("linkwork-urdf-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let limit = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;
    let cases: &[(&str, String, &str)] = &[
        ("broken.urdf", "<robot name=\"r\"><link name=\"a\"></robot>".into(), "malformed XML"),
        ("arm.xacro", "<robot/>".into(), "xacro"),
        ("child.urdf", format!("<robot name=\"r\"><link name=\"a\"/><joint name=\"elbow\" type=\"revolute\"><parent link=\"a\"/><child link=\"forearm\"/>{limit}</joint></robot>"), "joint \"elbow\" <child>: child link \"forearm\" does not exist"),
        ("type.urdf", "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"ball\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>".into(), "unknown joint type \"ball\""),
        ("nan.urdf", "<robot name=\"r\"><link name=\"a\"><inertial><mass value=\"nan\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link></robot>".into(), "`value` must be finite"),
        ("limit.urdf", "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>".into(), "needs <limit"),
        ("empty.urdf", String::new(), "malformed XML"),
    ];
    for (file, text, needle) in cases {
        let path = dir.join(file);
        std::fs::write(&path, text).unwrap();
        let out = linkwork(&["urdf", "check", path.to_str().unwrap()]);
        let (stdout, stderr) =
            (String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap());
        assert_eq!(out.status.code(), Some(1), "{file}: {stdout}{stderr}");
        assert!(stdout.contains(needle), "{file}: {stdout}");
        assert!(!stderr.contains("panicked") && stderr.lines().count() == 1, "{file}: {stderr}");
        let out = linkwork(&["urdf", "check", path.to_str().unwrap(), "--json"]);
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["valid"], false, "{file}");
        assert!(!v["problems"].as_array().unwrap().is_empty());
    }
    let missing = linkwork(&["urdf", "check", "/no/such/robot.urdf"]);
    assert_eq!(missing.status.code(), Some(1));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A URDF with one warning (a mount whose moments break the triangle inequality, line 3) and,
/// when `meshes` > 0, that many visuals with a mesh of package `mypkg`.
fn warned_urdf(meshes: usize) -> String {
    let visuals: String = (0..meshes)
        .map(|k| format!("<visual><geometry><mesh filename=\"package://mypkg/meshes/m{k}.stl\"/></geometry></visual>"))
        .collect();
    format!(
        "<robot name=\"w\">\n  <link name=\"base\">{visuals}</link>\n  <link name=\"mount\"><inertial><mass value=\"0.2\"/><inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n  <joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"mount\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>\n"
    )
}

#[test]
fn warnings_are_printed_with_file_line_element_and_why_and_strict_refuses_them() {
    let path = common::temp_file("warned.urdf", &warned_urdf(0));
    let located = format!(
        "{path}:3: link \"mount\" <inertial>: principal moments 0.001, 0.001, 0.01 kg·m² violate the triangle inequality"
    );
    let why = "no rigid body has these moments; they are used as written, as Pinocchio does";

    // urdf check: valid, with the warning on one line.
    let out = linkwork(&["urdf", "check", &path]);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    assert!(stdout.contains("valid (2 links, 1 joints, nq = 1, nv = 1, 1 warning(s))"), "{stdout}");
    let line = stdout.lines().find(|l| l.contains("warning:")).unwrap();
    assert!(
        line.trim_start().starts_with(&format!("warning: {located}")) && line.ends_with(why),
        "{line}"
    );
    // --strict: the warning is the error, with file, line and element.
    let out = linkwork(&["urdf", "check", &path, "--strict"]);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains(&located)
            && stdout.contains("(warning triangle_inequality: an error in strict mode)"),
        "{stdout}"
    );
    let v: Value =
        serde_json::from_slice(&linkwork(&["urdf", "check", &path, "--strict", "--json"]).stdout)
            .unwrap();
    assert_eq!((v["valid"].as_bool(), v["strict"].as_bool()), (Some(false), Some(true)));
    assert_eq!(v["problems"][0]["line"], 3);
    assert!(v["warnings"].as_array().unwrap().is_empty());

    // info: the same line after the tree; --json lists it; --strict refuses in one line.
    let out = linkwork(&["info", &path]);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(out.status.success());
    assert!(stdout.lines().last().unwrap().starts_with(&format!("warning: {located}")), "{stdout}");
    let v = common::json(&linkwork(&["info", &path, "--json"]));
    let w = &v["warnings"][0];
    assert_eq!((w["kind"].as_str(), w["line"].as_u64()), (Some("triangle_inequality"), Some(3)));
    assert_eq!(
        (w["element"].as_str(), w["consequence"].as_str()),
        (Some("link \"mount\" <inertial>"), Some(why))
    );
    let out = linkwork(&["info", &path, "--strict"]);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains(&path) && stderr.contains("line 3: link \"mount\" <inertial>"),
        "{stderr}"
    );
    // A built-in robot without inertias says so once; it is refused in strict mode.
    let out = linkwork(&["info", "panda"]);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("warning: robots/panda.urdf:2: robot \"panda\": has no mass or inertia anywhere it moves"), "{stdout}");
    assert_eq!(linkwork(&["info", "panda", "--strict"]).status.code(), Some(1));
    assert!(linkwork(&["info", "puma560", "--strict"]).status.success());
}

#[test]
fn meshes_are_found_through_package_paths_and_info_shortens_long_lists() {
    let path = common::temp_file("meshes.urdf", &warned_urdf(5));
    // `info` prints three of the five missing meshes and counts the rest; `urdf check` all five.
    let stdout = String::from_utf8(linkwork(&["info", &path]).stdout).unwrap();
    let missing = stdout.lines().filter(|l| l.contains("mesh \"package://mypkg/")).count();
    assert_eq!(missing, 3, "{stdout}");
    assert!(
        stdout.contains(&format!("warning: {path}: 2 more `mesh_not_found` warnings")),
        "{stdout}"
    );
    let stdout = String::from_utf8(linkwork(&["urdf", "check", &path]).stdout).unwrap();
    assert_eq!(stdout.lines().filter(|l| l.contains("not found")).count(), 5, "{stdout}");
    // With the package's parent directory as a search root, all five are found.
    let root = std::path::Path::new(&path).parent().unwrap().join("packages");
    std::fs::create_dir_all(root.join("mypkg/meshes")).unwrap();
    for k in 0..5 {
        std::fs::write(root.join(format!("mypkg/meshes/m{k}.stl")), "solid m").unwrap();
    }
    let root = root.to_str().unwrap();
    let stdout =
        String::from_utf8(linkwork(&["urdf", "check", &path, "--package-path", root]).stdout)
            .unwrap();
    assert!(stdout.contains("1 warning(s)") && !stdout.contains("not found"), "{stdout}");
    // And so does strict mode then refuse only the inertia.
    let out = linkwork(&["urdf", "check", &path, "--package-path", root, "--strict", "--json"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["problems"].as_array().unwrap().len(), 1, "{v}");
}
