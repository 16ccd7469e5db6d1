//! `linkwork traj` as a user runs it: each generator from a JSON spec, the JSON output against
//! the library, the SVG file, and one-line errors for bad specs.
#![allow(missing_docs, clippy::unwrap_used)]

mod common;

use common::{fails_with, json, linkwork, temp_file};

use linkwork::trajectory::{Synchronization, Trajectory, TrapezoidMove};
use linkwork_testkit::floats;

#[test]
fn trapezoid_json_is_the_library_motion_and_the_svg_is_written() {
    let spec = temp_file(
        "trapezoid.json",
        r#"{"generator": "trapezoid", "q0": [0, 0.5, -1], "q1": [1.2, -0.3, 0.4],
            "max_velocity": [1, 2, 1.5], "max_acceleration": [2, 4, 3], "sync": "phase"}"#,
    );
    let svg = temp_file("trapezoid.svg", "");
    let out = json(&linkwork(&["traj", &spec, "--dt", "0.01", "--json", "--svg", &svg]));
    let m = TrapezoidMove::rest_to_rest(
        &[0.0, 0.5, -1.0],
        &[1.2, -0.3, 0.4],
        &[1.0, 2.0, 1.5],
        &[2.0, 4.0, 3.0],
        Synchronization::Phase,
    )
    .unwrap();
    assert!((out["duration"].as_f64().unwrap() - m.duration()).abs() < 1e-12);
    assert_eq!(out["continuity"], "C1");
    assert_eq!(out["maxima_method"], "exact");
    assert!((out["max_velocity"][0]["value"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    let times = out["times"].as_array().unwrap();
    assert_eq!(times.len(), 171);
    let x = m.sample(0.37);
    let i = 37;
    for k in 0..3 {
        let p = out["position"][k][i].as_f64().unwrap();
        assert!((p - x.position[k]).abs() < 1e-12);
    }
    let drawn = std::fs::read_to_string(&svg).unwrap();
    assert!(drawn.starts_with("<svg") && drawn.trim_end().ends_with("</svg>"));
    assert_eq!(drawn.matches("<polyline").count(), 12, "4 panels × 3 joints");
}

#[test]
fn every_generator_runs() {
    for (name, spec) in [
        (
            "linear",
            r#"{"generator": "linear", "a": [0, 0], "b": [1, 2], "max_velocity": [1, 1], "period": 0.01}"#,
        ),
        (
            "jerk",
            r#"{"generator": "jerk_limited", "start": {"position": [0, 0]}, "target": {"position": [1, -0.5], "velocity": [0.2, 0]}, "max_velocity": [1, 1], "max_acceleration": [2, 2], "max_jerk": [10, 10]}"#,
        ),
        ("cubic", r#"{"generator": "cubic", "q0": [0], "qf": [1], "vf": [0.5], "duration": 2}"#),
        ("quintic", r#"{"generator": "quintic", "q0": [0], "qf": [1], "duration": 2}"#),
        (
            "formal",
            r#"{"generator": "formal_time", "a": [0, 1], "b": [1, 0], "duration": 1, "blend": "cubic"}"#,
        ),
        (
            "spline",
            r#"{"generator": "spline", "waypoints": [[0], [1], [0.5]], "times": [0, 1, 2], "velocities": "heuristic"}"#,
        ),
        (
            "bspline",
            r#"{"generator": "bspline", "points": [[0, 0], [1, 2], [2, 1], [3, 3], [4, 0]], "times": [0, 1, 2, 3, 4]}"#,
        ),
        (
            "time_optimal",
            r#"{"generator": "time_optimal", "waypoints": [[0, 0], [0.5, 0.3], [1, 0]], "max_velocity": [1, 1], "max_acceleration": [2, 2], "intervals": 100}"#,
        ),
    ] {
        let path = temp_file(&format!("{name}.json"), spec);
        let out = linkwork(&["traj", &path, "--dt", "0.05"]);
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.starts_with("duration "), "{name}: {text}");
        // The JSON series: from 0 to the duration, one value per sample and joint, exact
        // maxima that bound the sampled values.
        let doc = json(&linkwork(&["traj", &path, "--dt", "0.05", "--json"]));
        let duration = doc["duration"].as_f64().unwrap();
        let times: Vec<f64> =
            doc["times"].as_array().unwrap().iter().map(|t| t.as_f64().unwrap()).collect();
        assert!(duration > 0.0 && times[0] == 0.0, "{name}");
        assert!((times[times.len() - 1] - duration).abs() < 1e-12, "{name}");
        assert_eq!(doc["maxima_method"], "exact", "{name}");
        for (series, maxima) in [("velocity", "max_velocity"), ("acceleration", "max_acceleration")]
        {
            for (joint, values) in doc[series].as_array().unwrap().iter().enumerate() {
                let values = values.as_array().unwrap();
                assert_eq!(values.len(), times.len(), "{name} {series}");
                let peak = doc[maxima][joint]["value"].as_f64().unwrap();
                for v in values {
                    assert!(
                        v.as_f64().unwrap().abs() <= peak * (1.0 + 1e-9) + 1e-12,
                        "{name} {series}"
                    );
                }
            }
        }
    }
}

#[test]
fn time_optimal_with_torque_limits_is_the_library_result() {
    use linkwork::description::{robots, urdf::UrdfOptions};
    use linkwork::trajectory::{
        CubicSpline, TimeOptimal, TimeOptimalOptions, TorqueLimits, WaypointVelocities,
    };
    let spec = temp_file(
        "time_optimal.json",
        r#"{"generator": "time_optimal", "waypoints": [[1.0, 0.3], [1.6, -0.5], [2.2, 0.4]],
            "knots": [0, 1, 2], "max_velocity": [3, 3], "max_acceleration": [20, 20],
            "robot": "two_link", "max_torque": [25, 8], "intervals": 300, "end_speed": 0}"#,
    );
    let out = json(&linkwork(&["traj", &spec, "--dt", "0.01", "--json"]));
    let model = robots::load("two_link", &UrdfOptions::default()).unwrap().model;
    let waypoints = vec![vec![1.0, 0.3], vec![1.6, -0.5], vec![2.2, 0.4]];
    let path =
        CubicSpline::new(&waypoints, &[0.0, 1.0, 2.0], WaypointVelocities::continuous_at_rest(2))
            .unwrap();
    let mut options = TimeOptimalOptions::new(&[3.0, 3.0], &[20.0, 20.0], 300);
    options.torque = Some(TorqueLimits { model: &model, max_torque: &[25.0, 8.0] });
    let motion = TimeOptimal::with_options(&path, &options).unwrap();
    assert_eq!(out["duration"].as_f64().unwrap(), motion.duration());
    assert_eq!(out["maxima_method"], "exact");
    assert_eq!(out["continuity"], "C1");
}

#[test]
fn bad_specs_are_one_line_errors() {
    for (name, spec, needle) in [
        ("unknown", r#"{"generator": "teleport"}"#, "unknown variant"),
        (
            "limit",
            r#"{"generator": "trapezoid", "q0": [0, 0], "q1": [1, 1], "max_velocity": [1, -1], "max_acceleration": [1, 1]}"#,
            "max_velocity[1]",
        ),
        ("nan", r#"{"generator": "cubic", "q0": [0], "qf": [1], "duration": 0}"#, "duration"),
        ("times", r#"{"generator": "spline", "waypoints": [[0], [1]], "times": [1, 0]}"#, "times"),
        (
            "field",
            r#"{"generator": "quintic", "q0": [0], "qf": [1], "duration": 1, "speed": 3}"#,
            "unknown field",
        ),
        (
            "torque",
            r#"{"generator": "time_optimal", "waypoints": [[0], [1]], "max_velocity": [1], "max_acceleration": [1], "max_torque": [1]}"#,
            "needs a robot",
        ),
        (
            "gravity",
            r#"{"generator": "time_optimal", "waypoints": [[0.3, 0.2], [1.0, 0.5]], "max_velocity": [1, 1], "max_acceleration": [2, 2], "robot": "two_link", "max_torque": [0.1, 0.1]}"#,
            "to hold still",
        ),
    ] {
        let path = temp_file(&format!("bad-{name}.json"), spec);
        let out = linkwork(&["traj", &path]);
        assert_eq!(out.status.code(), Some(1), "{name}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{name}: {err}");
        assert!(err.contains(needle), "{name}: {err}");
    }
}

#[test]
fn bench_trajectory_reports_every_generator() {
    let out = json(&linkwork(&["bench", "trajectory", "--json"]));
    let names: Vec<&str> =
        out["results"].as_array().unwrap().iter().map(|r| r["name"].as_str().unwrap()).collect();
    for name in ["jerk_limited_7dof", "bspline_interpolate_200", "time_optimal_7dof_100"] {
        assert!(names.contains(&name), "{name} missing: {names:?}");
    }
    for r in out["results"].as_array().unwrap() {
        assert!(r["median_ns"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn sinusoid_maxima_are_exact() {
    // q = 0.1 + 0.8 sin(πt + 0.3) for 1.2 s: |v| peaks at 0.8π where πt + 0.3 = π (t ≈ 0.9045),
    // |a| at 0.8π² where πt + 0.3 = π/2 (t ≈ 0.4045), |j| at 0.8π³ where πt + 0.3 = π.
    let spec = temp_file(
        "sine.json",
        r#"{"generator": "sinusoid", "center": [0.1], "amplitude": [0.8],
            "frequency": [3.141592653589793], "phase": [0.3], "duration": 1.2}"#,
    );
    let doc = json(&linkwork(&["traj", &spec, "--json"]));
    assert_eq!(doc["maxima_method"], "exact");
    let pi = std::f64::consts::PI;
    for (field, value, time) in [
        ("max_velocity", 0.8 * pi, (pi - 0.3) / pi),
        ("max_acceleration", 0.8 * pi * pi, (pi / 2.0 - 0.3) / pi),
        ("max_jerk", 0.8 * pi.powi(3), (pi - 0.3) / pi),
    ] {
        let m = &doc[field][0];
        assert!((m["value"].as_f64().unwrap() - value).abs() < 1e-12, "{field}: {m}");
        assert!((m["time"].as_f64().unwrap() - time).abs() < 1e-12, "{field}: {m}");
    }
    // A duration too short for the velocity's peak: the larger end.
    let short = temp_file(
        "short.json",
        r#"{"generator": "sinusoid", "center": [0], "amplitude": [1], "frequency": [1],
            "duration": 0.5}"#,
    );
    let doc = json(&linkwork(&["traj", &short, "--json"]));
    assert_eq!(doc["max_velocity"][0]["time"].as_f64(), Some(0.0));
    assert_eq!(doc["max_velocity"][0]["value"].as_f64(), Some(1.0));
    // Derivatives beyond f64: an error naming the joint and the quantity, not an infinite
    // maximum with exit 0.
    let huge = temp_file(
        "huge.json",
        r#"{"generator": "sinusoid", "center": [0, 0], "amplitude": [1, 1e300],
            "frequency": [1, 1e10], "duration": 1}"#,
    );
    let out = linkwork(&["traj", &huge]);
    assert_eq!(out.status.code(), Some(1));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("joint 1's velocity"), "{e}");
}

/// `linkwork plan`: every planner on a room with a gap, the same seed giving the same path, an
/// SVG, an unsolvable problem as an unsolved result, and bad input as one-line errors.
#[test]
fn plan_runs_every_planner_on_a_box_problem_and_refuses_bad_input() {
    let room = temp_file(
        "room.json",
        r#"{"dimension": 2, "bounds": {"lo": [0, 0], "hi": [10, 10]},
            "start": [1, 9], "goal": [9, 1],
            "obstacles": [{"name": "lower", "lo": [4.9, 0], "hi": [5.1, 5]},
                          {"name": "upper", "lo": [4.9, 5.5], "hi": [5.1, 10]},
                          {"name": "crate", "lo": [2, 6], "hi": [3.5, 8.5]}]}"#,
    );
    let run = |extra: &[&str]| {
        let mut args = vec!["plan", room.as_str(), "--json"];
        args.extend_from_slice(extra);
        json(&linkwork(&args))
    };
    let mut lengths = Vec::new();
    for planner in [
        "visibility",
        "grid",
        "quadtree",
        "trapezoidal",
        "cylindrical",
        "voronoi",
        "potential",
        "prm",
        "lazy-prm",
        "prm-gaussian",
        "prm-bridge",
        "rrt",
        "rrt-star",
        "rrt-connect",
    ] {
        let v = run(&["--planner", planner]);
        assert_eq!(v["solved"], true, "{planner}: {v}");
        assert_eq!(v["valid"], true, "{planner}: {v}");
        assert_eq!(v["planner"], planner);
        let path = v["path"].as_array().unwrap();
        assert_eq!(floats(&path[0]), [1.0, 9.0]);
        assert_eq!(floats(&path[path.len() - 1]), [9.0, 1.0]);
        lengths.push(v["length"].as_f64().unwrap());
    }
    // The visibility graph's path is the shortest.
    assert!(lengths.iter().all(|l| *l >= lengths[0] - 1e-9), "{lengths:?}");
    // The same seed, the same path; another seed, another path.
    let (a, b, c) = (run(&["--seed", "5"]), run(&["--seed", "5"]), run(&["--seed", "6"]));
    assert_eq!(a["path"], b["path"]);
    assert_ne!(a["path"], c["path"]);
    // A picture.
    let svg_path = std::env::temp_dir().join(format!("linkwork_plan_{}.svg", std::process::id()));
    let svg_path = svg_path.to_str().unwrap();
    let out = linkwork(&["plan", &room, "--svg", svg_path]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("rrt-connect on"));
    let svg = std::fs::read_to_string(svg_path).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("<polyline") && svg.contains("crate"));
    // The trees of RRT-Connect drawn; the cells of a decomposition, its graph.
    assert!(svg.matches("<line").count() > 10, "{svg}");
    let out = linkwork(&["plan", &room, "--planner", "trapezoidal", "--svg", svg_path]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let svg = std::fs::read_to_string(svg_path).unwrap();
    assert_eq!(svg.matches("<polygon").count(), 6, "the room's 6 trapezoids: {svg}");
    assert!(svg.matches("<line").count() >= 10, "{svg}");
    let _ = std::fs::remove_file(svg_path);
    // Walled off: not solved, exit 0, no path.
    let closed = temp_file(
        "closed.json",
        r#"{"dimension": 2, "bounds": {"lo": [0, 0], "hi": [10, 10]}, "start": [1, 5], "goal": [9, 5],
            "obstacles": [{"lo": [4.9, 0], "hi": [5.1, 10]}]}"#,
    );
    for planner in ["visibility", "quadtree", "rrt-connect"] {
        let v = json(&linkwork(&[
            "plan",
            &closed,
            "--planner",
            planner,
            "--time-limit",
            "0.2",
            "--json",
        ]));
        assert_eq!(v["solved"], false, "{planner}: {v}");
        assert!(v["path"].as_array().unwrap().is_empty());
    }
    // Bad input, one line each naming what is wrong.
    let fails = |file: &str, extra: &[&str], what: &str| {
        let mut args = vec!["plan", file];
        args.extend_from_slice(extra);
        fails_with(&args, what);
    };
    fails(&room, &["--planner", "teleport"], "unknown planner \"teleport\"; known: visibility");
    fails(&room, &["--time-limit=-1"], "--time-limit must be between 0 and 1e9 s");
    let write = |name: &str, text: &str| temp_file(name, text);
    let inside = write(
        "inside.json",
        r#"{"dimension": 2, "bounds": {"lo": [0, 0], "hi": [10, 10]}, "start": [5, 5], "goal": [9, 1], "obstacles": [{"name": "wall", "lo": [4, 0], "hi": [6, 9]}]}"#,
    );
    fails(&inside, &[], "the start [5.0, 5.0] is not valid: inside obstacle \"wall\"");
    let outside = write(
        "outside.json",
        r#"{"dimension": 2, "bounds": {"lo": [0, 0], "hi": [10, 10]}, "start": [1, 1], "goal": [11, 1]}"#,
    );
    fails(&outside, &[], "coordinate 0 = 11 is outside the bounds");
    let unknown = write(
        "unknown.json",
        r#"{"dimension": 2, "bounds": {"lo": [0, 0], "hi": [1, 1]}, "start": [0, 0], "goal": [1, 1], "obstacle": []}"#,
    );
    fails(&unknown, &[], "unknown field `obstacle`");
    let huge = write(
        "huge.json",
        r#"{"dimension": 2, "bounds": {"lo": [0, 0], "hi": [1e999, 1]}, "start": [0, 0], "goal": [1, 1]}"#,
    );
    fails(&huge, &[], "huge.json");
    let short = write(
        "short.json",
        r#"{"dimension": 3, "bounds": {"lo": [0, 0], "hi": [1, 1]}, "start": [0, 0], "goal": [1, 1]}"#,
    );
    fails(&short, &[], "bounds.lo has 2 values, expected dimension = 3");
    let cube = write(
        "cube.json",
        r#"{"dimension": 3, "bounds": {"lo": [0, 0, 0], "hi": [1, 1, 1]}, "start": [0, 0, 0], "goal": [1, 1, 1]}"#,
    );
    fails(&cube, &["--planner", "visibility"], "plans in the plane");
    fails(&cube, &["--svg", "x.svg"], "--svg draws planar problems");
}

/// A robot among obstacles: the UR5 swings past a pillar in joint space; bad robot problems
/// are one-line errors naming what is wrong.
#[test]
fn plan_moves_a_robot_around_a_pillar_and_refuses_bad_robot_problems() {
    let scene = r#"[{"name": "table", "box": [1.0, 1.0, 0.04], "pose": {"xyz": [0, 0, -0.3]}},
                   {"name": "pillar", "cylinder": [0.05, 2.0], "pose": {"xyz": [-0.4, 0, 0.5]}},
                   {"name": "ball", "sphere": 0.1, "pose": {"xyz": [0, 0.5, 0.6]}}]"#;
    let problem = |scene: &str, extra: &str| {
        format!(
            r#"{{"robot": "ur5", "scene": {scene}, "start": [0.6, -1.2, 1.0, 0, 0, 0],
                "goal": [-0.6, -1.2, 1.0, 0, 0, 0],
                "allowed_states": [[0, -1.5708, 0, -1.5708, 0, 0]]{extra}}}"#
        )
    };
    let file = temp_file("ur5_pillar.json", &problem(scene, ""));
    let v = json(&linkwork(&["plan", &file, "--json", "--seed", "3"]));
    assert_eq!((v["solved"].clone(), v["valid"].clone()), (true.into(), true.into()), "{v}");
    let path = v["path"].as_array().unwrap();
    // The straight swing hits the pillar: the path has to leave the line.
    assert!(path.len() > 2, "{v}");
    assert_eq!(floats(&path[0]), [0.6, -1.2, 1.0, 0.0, 0.0, 0.0]);
    assert!(v["length"].as_f64().unwrap() > 1.2, "{v}");
    let fails = |text: &str, extra: &[&str], what: &str| {
        let file = temp_file("ur5_bad.json", text);
        let mut args = vec!["plan", file.as_str()];
        args.extend_from_slice(extra);
        fails_with(&args, what);
    };
    fails(&problem(scene, ""), &["--planner", "grid"], "plans box worlds only");
    fails(&problem(scene, ""), &["--svg", "x.svg"], "--svg draws planar problems");
    fails(&problem(scene, r#", "speed": 2"#), &[], "unknown field `speed`");
    fails(&problem(scene, r#", "collision": "voxels""#), &[], "collision must be");
    fails(&problem(r#"[{"box": [1, 1, 1], "sphere": 1}]"#, ""), &[], "give exactly one of");
    fails(&problem(r#"[{"sphere": -1}]"#, ""), &[], "scene[0]");
    fails(&problem(r#"[{"mesh": "missing.stl"}]"#, ""), &[], "missing.stl");
    fails(
        &problem(r#"[{"name": "block", "box": [0.2, 0.2, 0.2], "pose": {"xyz": [0, 0, 0]}}]"#, ""),
        &[],
        "touches obstacle \"block\"",
    );
    let wrong = problem(scene, "").replace("[0.6, -1.2, 1.0, 0, 0, 0]", "[0.6, -1.2]");
    fails(&wrong, &[], "start");
    fails(r#"{"robot": "no_such_robot", "start": [0], "goal": [0]}"#, &[], "no_such_robot");
    let huge =
        problem(scene, "").replace("[0.6, -1.2, 1.0, 0, 0, 0]", "[1e300, -1.2, 1.0, 0, 0, 0]");
    fails(&huge, &[], "coordinate 0 = 1e300 is outside the bounds");
    let rock = temp_file(
        "rock.urdf",
        r#"<robot name="rock"><link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link></robot>"#,
    );
    let still = format!(r#"{{"robot": "{}", "start": [], "goal": []}}"#, rock.replace('\\', "/"));
    fails(&still, &[], "has no moving joints to plan");
}

/// The example inputs under `examples/` that docs/cli.md names, each run through its command: a
/// spec per trajectory generator, FK, IK and dynamics batches, frame equations, box and robot
/// planning problems, a control reference and a scene.
#[test]
fn every_example_input_runs() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    let mut specs: Vec<String> = std::fs::read_dir(format!("{root}/traj"))
        .unwrap()
        .map(|e| e.unwrap().path().to_string_lossy().into_owned())
        .filter(|p| p.ends_with(".json"))
        .collect();
    specs.sort();
    let generators: Vec<String> = specs
        .iter()
        .map(|p| json(&linkwork(&["traj", p, "--json", "--dt", "0.01"])))
        .map(|v| {
            assert!(v["duration"].as_f64().unwrap() > 0.0, "{v}");
            v["continuity"].as_str().unwrap().to_owned()
        })
        .collect();
    assert_eq!(specs.len(), 10, "one spec per generator: {specs:?}");
    assert_eq!(generators.len(), 10);
    let input = |name: &str| format!("{root}/inputs/{name}");
    let ok = |args: &[&str]| {
        let out = linkwork(args);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        out
    };
    let v = json(&ok(&["fk", "puma560", "--input", &input("fk_puma560.json"), "--json"]));
    assert_eq!(v["results"].as_array().unwrap().len(), 2);
    let v = json(&ok(&[
        "ik",
        "panda",
        "--frame",
        "tool",
        "--input",
        &input("ik_panda.json"),
        "--json",
    ]));
    assert!(v["results"].as_array().unwrap().iter().all(|r| r["status"] == "solved"), "{v}");
    let v =
        json(&ok(&["dynamics", "puma560", "--input", &input("dynamics_puma560.json"), "--json"]));
    assert_eq!(v["results"].as_array().unwrap().len(), 2);
    for plan in ["plan_room.json", "plan_ur5.json"] {
        let v = json(&ok(&["plan", &input(plan), "--json"]));
        assert_eq!(v["solved"], true, "{plan}: {v}");
    }
    for equation in ["grasp_frames.json", "grasp_equation.json"] {
        let out = ok(&["geometry", "solve", &input(equation)]);
        assert!(String::from_utf8_lossy(&out.stdout).contains("solved"));
    }
    let reference = input("arm2_reference.json");
    let v = json(&ok(&["control", "arm2", "--reference", &reference, "--json"]));
    assert_eq!(v["robot"], "arm2");
    let scene = input("scene_arm2.json");
    let v = json(&ok(&[
        "sim",
        "arm2",
        "--reference",
        &reference,
        "--scene",
        &scene,
        "--duration",
        "0.5",
        "--json",
    ]));
    assert_eq!(v["backend"], "rapier", "{v}");
    for table in ["puma560", "ur5", "panda"] {
        let dh =
            concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/").to_owned() + table + ".dh.json";
        let out = ok(&["urdf", "from-dh", &dh]);
        assert!(String::from_utf8_lossy(&out.stdout).contains("<robot"));
    }
}
