//! Regression tests of issue 14 (hardening): each repro of the issue, named after it, run through
//! the binary; failures must be one line with exit code 1, successes free of NaN and null.

use std::process::Output;

use crate::common::{json, linkwork, linkwork_with, temp_file};

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A one-line error with exit code 1 that contains `needle`.
fn fails_with(args: &[&str], needle: &str) {
    let out = linkwork(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    assert!(err.starts_with("linkwork: error: ") && err.contains(needle), "{args:?}: {err}");
    assert!(!err.contains("internal error"), "{err}");
}

#[test]
fn input_files_above_the_limit_devices_and_directories_are_refused() {
    let file =
        temp_file("limit.json", r#"{"generator": "cubic", "q0": [0], "qf": [1], "duration": 1}"#);
    let out = linkwork_with(&["traj", &file], None, &[("LINKWORK_MAX_INPUT_BYTES", "10")]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("exceed the input limit of 10 bytes"), "{err}");
    assert!(err.contains("LINKWORK_MAX_INPUT_BYTES"), "{err}");
    // Positive control: the same file within the default limit.
    assert!(linkwork(&["traj", &file]).status.success());
    fails_with(&["geometry", "solve", "/dev/zero"], "is a character device, not a regular file");
    fails_with(&["traj", "/dev/urandom"], "not a regular file");
    fails_with(&["fk", "/tmp", "--q", "0"], "is a directory");
    let out = linkwork_with(&["traj", &file], None, &[("LINKWORK_MAX_INPUT_BYTES", "lots")]);
    assert!(stderr(&out).contains("must be a positive whole number of bytes"), "{}", stderr(&out));
}

#[test]
fn a_json_file_with_a_byte_order_mark_is_read() {
    let file = temp_file(
        "bom.json",
        "\u{feff}{\"generator\": \"cubic\", \"q0\": [0], \"qf\": [1], \"duration\": 1}",
    );
    let out = linkwork(&["traj", &file, "--json"]);
    assert_eq!(json(&out)["duration"], 1.0);
}

#[test]
fn a_top_level_array_and_too_long_arrays_are_named() {
    let file = temp_file("array.json", r#"[[], [{"name": "A", "xyz": [0, 0, 0]}]]"#);
    fails_with(&["geometry", "solve", &file], "must be one JSON object");
    let file = temp_file(
        "long.json",
        r#"{"transforms": [{"parent": "a", "child": "b", "xyz": [1, 2, 3, 4]}], "unknown": {"parent": "a", "child": "b"}}"#,
    );
    fails_with(&["geometry", "solve", &file], "transforms[0].xyz must have 3 numbers, got 4");
}

#[test]
fn geometry_solve_tolerance_keys_are_each_optional_and_names_are_unique() {
    let frames = r#"{"frames": ["a", "b", "c"], "transforms": [{"parent": "a", "child": "b", "xyz": [1, 0, 0]},
        {"parent": "a", "child": "c", "xyz": [0, 1, 0]}],
        "unknown": {"parent": "b", "child": "c"}, "tolerance": {"rotation": 1e-3}}"#;
    let out = linkwork(&["geometry", "solve", &temp_file("tol.json", frames), "--json"]);
    assert_eq!(json(&out)["xyz"][0], -1.0);
    let twice = r#"{"equation": {"lhs": ["A", "X"], "rhs": ["B"]},
        "transforms": [{"name": "A", "xyz": [1, 0, 0]}, {"name": "B", "xyz": [0, 1, 0]}, {"name": "A", "xyz": [2, 0, 0]}]}"#;
    fails_with(
        &["geometry", "solve", &temp_file("twice.json", twice)],
        "transforms[2]: transform \"A\" is already given by transforms[0]",
    );
}

#[test]
fn a_built_in_name_is_not_replaced_by_a_file_of_that_name() {
    let dir = std::env::temp_dir().join(format!("linkwork-shadow-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("planar2r"), "<robot name=\"impostor\"><link name=\"a\"/></robot>")
        .unwrap();
    let out = linkwork_with(&["info", "planar2r", "--json"], Some(&dir), &[]);
    assert_eq!(json(&out)["name"], "planar2r");
    let out = linkwork_with(&["info", "./planar2r", "--json"], Some(&dir), &[]);
    assert_eq!(json(&out)["name"], "impostor");
}

#[test]
fn ik_on_a_robot_without_moving_joints_is_an_error_not_a_panic() {
    let urdf = temp_file(
        "fixed.urdf",
        r#"<robot name="fixedbot"><link name="base"/><link name="tool"/><joint name="j" type="fixed"><parent link="base"/><child link="tool"/></joint></robot>"#,
    );
    for frame in ["base", "tool"] {
        fails_with(
            &["ik", &urdf, "--frame", frame, "--xyz-rpy", "0", "0", "0", "0", "0", "0"],
            "no moving joints",
        );
    }
}

#[test]
fn ik_at_1e100_is_unreachable_for_every_solver() {
    for solver in ["auto", "analytic", "numeric"] {
        for x in ["1e100", "1e200", "1e300"] {
            let args = [
                "ik",
                "puma560",
                "--frame",
                "tool",
                "--xyz-rpy",
                x,
                "0",
                "0",
                "0",
                "0",
                "0",
                "--solver",
                solver,
                "--json",
            ];
            let out = linkwork(&args);
            assert_eq!(out.status.code(), Some(1), "{args:?}");
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            assert_eq!(v["status"], "unreachable", "{args:?}: {v}");
            assert!(!String::from_utf8_lossy(&out.stdout).contains("null"), "{v}");
        }
    }
}

#[test]
fn traj_with_tiny_durations_or_huge_values_is_an_error_not_nan() {
    for (spec, needle) in [
        (
            r#"{"generator": "cubic", "q0": [0], "qf": [1], "duration": 1e-160}"#,
            "the cubic: joint 0",
        ),
        (r#"{"generator": "cubic", "q0": [0], "qf": [1], "duration": 1e-300}"#, "overflows"),
        (r#"{"generator": "quintic", "q0": [0], "qf": [1e308], "duration": 1}"#, "the quintic"),
        (
            r#"{"generator": "spline", "waypoints": [[0], [1e308], [-1e308]], "times": [0, 1, 2]}"#,
            "the spline",
        ),
    ] {
        fails_with(&["traj", &temp_file("huge.json", spec), "--svg", "/dev/null"], needle);
    }
    // Positive control: huge but representable values print in scientific notation, not 300
    // digits, and JSON has no null.
    let spec = r#"{"generator": "quintic", "q0": [0], "qf": [1e300], "duration": 1}"#;
    let out = linkwork(&["traj", &temp_file("big.json", spec)]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("e300") && !text.contains("0000000000"), "{text}");
    let out = linkwork(&["traj", &temp_file("big.json", spec), "--json"]);
    assert!(!String::from_utf8_lossy(&out.stdout).contains("null"));
}

#[test]
fn dynamics_at_v_1e200_is_an_error_not_nan() {
    let input = temp_file(
        "big_v.json",
        r#"{"cases": [{"q": [0, 0, 0, 0, 0, 0], "v": [1e200, 0, 0, 0, 0, 0], "a": [0, 0, 0, 0, 0, 0]}]}"#,
    );
    fails_with(&["dynamics", "puma560", "--input", &input, "--json"], "overflows f64");
    // The error names the input as the user gave it, and a positive control succeeds.
    fails_with(&["dynamics", "puma560", "--input", &input], "cases[0].v[0] = 1e200");
    let fine = temp_file(
        "fine_v.json",
        r#"{"cases": [{"q": [0, 0, 0, 0, 0, 0], "v": [1e3, 0, 0, 0, 0, 0], "a": [0, 0, 0, 0, 0, 0], "tau": [0, 0, 0, 0, 0, 0]}]}"#,
    );
    let out = linkwork(&["dynamics", "puma560", "--input", &fine, "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(!String::from_utf8_lossy(&out.stdout).contains("null"));
    // Torques beyond f64 in forward dynamics: the acceleration overflows.
    let tau = temp_file(
        "big_tau.json",
        r#"{"cases": [{"q": [0, 0, 0, 0, 0, 0], "v": [0, 0, 0, 0, 0, 0], "a": [0, 0, 0, 0, 0, 0], "tau": [0, 1e308, 1e308, 0, 0, 0]}]}"#,
    );
    fails_with(&["dynamics", "puma560", "--input", &tau], "forward dynamics failed: q̈ overflows");
}

/// Two collinear prismatic joints at 1e308 m each: the frame positions would be infinite (the
/// text printed `inf` with exit 0). Refused, naming the joint; 1e200 m works, in scientific
/// notation.
#[test]
fn fk_with_prismatic_coordinates_beyond_f64_is_refused() {
    let urdf = temp_file(
        "pp.urdf",
        r#"<robot name="pp"><link name="base"/><link name="a"/><link name="b"/>
<joint name="j1" type="prismatic"><parent link="base"/><child link="a"/><axis xyz="1 0 0"/><limit lower="-1e308" upper="1e308" effort="1" velocity="1"/></joint>
<joint name="j2" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/><limit lower="-1e308" upper="1e308" effort="1" velocity="1"/></joint>
</robot>"#,
    );
    fails_with(&["fk", &urdf, "--q", "1e308", "1e308"], "joint \"j1\" at 1e308 m");
    let out = linkwork(&["fk", &urdf, "--q", "1e200", "1e200"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && text.contains("2.0000e200") && !text.contains("inf"), "{text}");
}

#[test]
fn sample_caps_say_how_many_and_which_dt_fits() {
    let spec =
        temp_file("long.json", r#"{"generator": "cubic", "q0": [0], "qf": [1], "duration": 101}"#);
    fails_with(&["traj", &spec, "--dt", "0.000001"], "use dt ≥ 4.04");
    fails_with(&["traj", &spec, "--dt", "1e-300"], "1.01e302 samples");
    fails_with(&["traj", &spec, "--dt", "-1"], "--dt must be positive, got -1");
}

#[test]
fn jerk_limited_phase_sync_says_when_it_fell_back_and_time_optimal_refines_its_grid() {
    let spec = r#"{"generator": "jerk_limited", "start": {"position": [0, 0, 0]},
        "target": {"position": [1, 2, 0.5], "velocity": [0.1, 0, 0]},
        "max_velocity": [1, 1, 1], "max_acceleration": [1, 1, 1], "max_jerk": [1, 1, 1], "sync": "phase"}"#;
    let out = linkwork(&["traj", &temp_file("phase.json", spec), "--json"]);
    assert!(json(&out)["notes"][0].as_str().unwrap().contains("time synchronisation was used"));
    // Positive control: collinear states at rest stay phase synchronised, with no note.
    let spec = spec.replace(r#", "velocity": [0.1, 0, 0]"#, "");
    let out = linkwork(&["traj", &temp_file("phase_ok.json", &spec), "--json"]);
    assert!(json(&out).get("notes").is_none());
    let waypoints: Vec<String> =
        (0..300).map(|i| format!("[{}]", (f64::from(i) * 0.05).sin())).collect();
    let spec = format!(
        r#"{{"generator": "time_optimal", "waypoints": [{}], "max_velocity": [1], "max_acceleration": [1], "intervals": 100}}"#,
        waypoints.join(", ")
    );
    let out = linkwork(&["traj", &temp_file("topp.json", &spec), "--json"]);
    assert!(json(&out)["notes"][0].as_str().unwrap().contains("refined from 100 to"));
}

#[test]
fn a_bspline_of_three_points_defaults_to_their_order() {
    let spec = r#"{"generator": "bspline", "points": [[0], [1], [2]], "times": [0, 1, 2]}"#;
    let out = linkwork(&["traj", &temp_file("b3.json", spec), "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let spec =
        r#"{"generator": "bspline", "points": [[0], [1], [2]], "times": [0, 1, 2], "order": 4}"#;
    fails_with(
        &["traj", &temp_file("b4.json", spec)],
        "4 (degree 3) needs at least 4 data points and 3 are given",
    );
}

#[test]
fn time_optimal_torque_limits_on_a_continuous_joint_name_it() {
    let urdf = temp_file(
        "wheel.urdf",
        r#"<robot name="wheel"><link name="base"/><link name="w"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
        <joint name="spin" type="continuous"><parent link="base"/><child link="w"/><axis xyz="0 0 1"/></joint></robot>"#,
    );
    let spec = format!(
        r#"{{"generator": "time_optimal", "waypoints": [[0], [1]], "max_velocity": [1], "max_acceleration": [1], "robot": "{urdf}", "max_torque": [5]}}"#
    );
    fails_with(
        &["traj", &temp_file("wheel.json", &spec)],
        "joint \"spin\" has 2 position coordinates for 1 velocities",
    );
}

#[test]
fn joint_counts_name_the_floating_base() {
    let input = temp_file(
        "d18.json",
        &format!(
            r#"{{"cases": [{{"q": {0:?}, "v": {1:?}, "a": {1:?}}}]}}"#,
            vec![0.0; 18],
            vec![0.0; 18]
        ),
    );
    fails_with(
        &["dynamics", "biped", "--floating", "--input", &input],
        "has 18 values; biped needs 19: 7 for its floating base (x, y, z, qx, qy, qz, qw), then 12 joint values",
    );
}

#[test]
fn streamed_batch_outputs_are_valid_json_with_one_result_per_case() {
    let configurations: Vec<String> =
        (0..500).map(|i| format!("[{}, 0.5]", f64::from(i) * 0.01)).collect();
    let input = temp_file(
        "many.json",
        &format!(r#"{{"configurations": [{}]}}"#, configurations.join(", ")),
    );
    let out = linkwork(&["fk", "planar2r", "--input", &input, "--json"]);
    let v = json(&out);
    assert_eq!(v["results"].as_array().unwrap().len(), 500);
    assert_eq!(v["robot"], "planar2r");
    // A bad case is found before anything is written.
    let input = temp_file("bad.json", r#"{"configurations": [[0, 0], [0, 0], [0]]}"#);
    let out = linkwork(&["fk", "planar2r", "--input", &input, "--json"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    assert!(stderr(&out).contains("configurations[2]"));
}

#[test]
fn a_mesh_on_a_device_is_named_as_such() {
    let urdf = temp_file(
        "dev_mesh.urdf",
        r#"<robot name="r"><link name="a"><visual><geometry><mesh filename="/dev/zero"/></geometry></visual></link></robot>"#,
    );
    let out = linkwork(&["urdf", "check", &urdf]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("is a character device, not a regular file"), "{text}");
}

/// Runs `args` and checks the rules of every command: exit 0 or 1, a one-line error on failure,
/// no NaN, infinity or null in JSON output, never an internal error. `true` on success.
fn behaves(args: &[&str]) -> bool {
    let out = linkwork(args);
    let err = stderr(&out);
    assert!(matches!(out.status.code(), Some(0 | 1)), "{args:?}: {err}");
    assert!(!err.contains("internal error"), "{args:?}: {err}");
    if out.status.success() {
        if args.contains(&"--json") {
            let text = String::from_utf8_lossy(&out.stdout);
            // `info` documents null for what has no value (an unbounded limit, a free flyer's
            // axis); everywhere else a null would be a number that is not one.
            let words: &[&str] =
                if args[0] == "info" { &["NaN", "inf"] } else { &["null", "NaN", "inf"] };
            for word in words {
                assert!(!text.contains(word), "{args:?} printed {word}");
            }
        }
        true
    } else {
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        false
    }
}

#[test]
fn every_command_on_degenerate_robots_gives_a_typed_error_or_a_correct_result() {
    let fixed = temp_file(
        "deg_fixed.urdf",
        r#"<robot name="fixedbot"><link name="base"/><link name="tool"/><joint name="j" type="fixed"><parent link="base"/><child link="tool"/><origin xyz="0 0 1"/></joint></robot>"#,
    );
    let slider = temp_file(
        "deg_slider.urdf",
        r#"<robot name="slider"><link name="base"/><link name="tool"><inertial><mass value="2"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
        <joint name="s" type="prismatic"><parent link="base"/><child link="tool"/><axis xyz="0 0 1"/><limit lower="0" upper="0.5" effort="10" velocity="1"/></joint></robot>"#,
    );
    let floating = temp_file(
        "deg_floating.urdf",
        r#"<robot name="flyer"><link name="world"/><link name="tool"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
        <joint name="free" type="floating"><parent link="world"/><child link="tool"/></joint></robot>"#,
    );
    let chain = temp_file("deg_chain.urdf", &linkwork_testkit::large_urdf(10_000, false));
    let cases = |q: usize, v: usize| {
        temp_file(
            "deg_cases.json",
            &format!(
                r#"{{"cases": [{{"q": {:?}, "v": {:?}, "a": {:?}, "tau": {:?}}}]}}"#,
                vec![0.0; q],
                vec![0.0; v],
                vec![0.0; v],
                vec![0.0; v]
            ),
        )
    };
    // (robot, its frame to place, its q count, its v count, a reachable tool pose x y z)
    let robots: [(&str, &str, usize, usize, [&str; 3]); 4] = [
        (&fixed, "tool", 0, 0, ["0", "0", "1"]),
        (&slider, "tool", 1, 1, ["0", "0", "0.25"]),
        (&floating, "tool", 7, 6, ["0.5", "0", "0"]),
        (&chain, "l10000", 10_000, 10_000, ["0", "0", "1000"]),
    ];
    let mut successes = 0;
    for (robot, frame, nq, nv, [x, y, z]) in robots {
        let mut q = vec![0.0; nq];
        if nq == 7 {
            q[6] = 1.0;
        }
        let configurations =
            temp_file("deg_configurations.json", &format!(r#"{{"configurations": [{q:?}]}}"#));
        for args in [
            vec!["info", robot, "--json"],
            vec!["urdf", "check", robot],
            vec![
                "fk",
                robot,
                "--input",
                &configurations,
                "--frame",
                frame,
                "--jacobian",
                "world",
                "--json",
            ],
            vec!["ik", robot, "--frame", frame, "--xyz-rpy", x, y, z, "0", "0", "0", "--json"],
            vec!["ik", robot, "--frame", frame, "--xyz-rpy", "1e300", "0", "0", "0", "0", "0"],
        ] {
            successes += usize::from(behaves(&args));
        }
        let input = cases(nq, nv);
        successes += usize::from(behaves(&["dynamics", robot, "--input", &input, "--json"]));
    }
    // Positive control: the commands that must work on these robots did (info and check on all
    // four, fk on the slider, the flyer and the chain, IK at a reachable pose of the slider and
    // the chain, dynamics on the slider).
    assert!(successes >= 14, "{successes} successes");
}
