//! `linkwork run`: the pick-and-place program on the three backends, and the refusals of
//! malformed programs, each a one-line error naming the statement.

use serde_json::Value;

use crate::common::{fails_with, json, linkwork, temp_file};

fn example() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/programs/pick_place.json").to_owned()
}

/// The example program with statement `index` replaced by `statement` (JSON text).
fn with_statement(name: &str, index: usize, statement: &str) -> String {
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(example()).unwrap()).unwrap();
    v["program"][index] = serde_json::from_str(statement).unwrap();
    temp_file(name, &v.to_string())
}

#[test]
fn pick_and_place_runs_on_every_backend_with_the_same_statements() {
    let program = example();
    let mut ops: Vec<Vec<String>> = Vec::new();
    for backend in ["mock", "dynamics", "rapier"] {
        let v = json(&linkwork(&["run", &program, "--backend", backend, "--json"]));
        assert_eq!(v["completed"], Value::Bool(true), "{backend}: {v}");
        assert_eq!(v["backend"], backend);
        let statements = v["statements"].as_array().unwrap();
        assert_eq!(statements.len(), 14, "{backend}");
        ops.push(statements.iter().map(|s| s["op"].as_str().unwrap().to_owned()).collect());
        // The trajectory level ran every 32nd tick.
        let (ticks, updates) =
            (v["ticks"].as_u64().unwrap(), v["trajectory_updates"].as_u64().unwrap());
        assert_eq!(updates, ticks.div_ceil(32), "{backend}");
        let max = v["max_error"].as_f64().unwrap();
        assert!(max > 0.0 && max < 5e-3, "{backend}: tracking max {max}");
        // The box is on the shelf: within 2 mm of the place frame (rapier: resting on it).
        let b = &v["objects"][0];
        assert_eq!(b["name"], "box");
        assert_eq!(b["held"], Value::Bool(false));
        assert_eq!(b["simulated"], Value::Bool(backend == "rapier"));
        let xyz: Vec<f64> =
            b["pose"]["xyz"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let off =
            ((xyz[0] - 0.35).powi(2) + (xyz[1] + 0.5).powi(2) + (xyz[2] - 0.536).powi(2)).sqrt();
        assert!(off < 2e-3, "{backend}: the box is {off} m from its place");
        // Planned motions report their planner; efforts only under an effort servo.
        assert!(statements[1]["planner_samples"].as_u64().unwrap() >= 1);
        let peak = v["peak_effort"][1].as_f64().unwrap();
        assert_eq!(peak > 10.0, backend != "mock", "{backend}: shoulder peak {peak}");
    }
    assert!(ops.windows(2).all(|w| w[0] == w[1]));
    assert_eq!(ops[0][3], "grasp");
}

#[test]
fn a_recording_has_one_line_per_16_ticks() {
    let path = temp_file("record.jsonl", "");
    let out = linkwork(&["run", &example(), "--backend", "mock", "--record", &path]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert!(lines.len() > 1000, "{}", lines.len());
    assert_eq!(lines[0]["q"].as_array().unwrap().len(), 6);
    let last = &lines.last().unwrap()["objects"]["box"];
    assert!(last["pose"]["xyz"].is_array() && last["size"].as_array().unwrap().len() == 3);
    let dt = lines[1]["t"].as_f64().unwrap() - lines[0]["t"].as_f64().unwrap();
    assert!((dt - 16.0 / 1143.0).abs() < 1e-9, "{dt}");
}

#[test]
fn malformed_programs_are_refused_naming_the_statement() {
    let run = |path: &str| vec!["run".to_owned(), path.to_owned()];
    let check = |name: &str, index: usize, statement: &str, what: &str| {
        let path = with_statement(name, index, statement);
        let args = run(&path);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        fails_with(&args, what);
    };
    check(
        "op.json",
        3,
        r#"{"grab": {"object": "box"}}"#,
        "statement 3 (grab): unknown variant `grab`",
    );
    check(
        "field.json",
        4,
        r#"{"movel": {"too": "above_box"}}"#,
        "statement 4 (movel): unknown field `too`",
    );
    check("missing.json", 4, r#"{"movel": {}}"#, "statement 4 (movel): missing field `to`");
    check("type.json", 10, r#"{"wait": {"seconds": "long"}}"#, "statement 10 (wait): invalid type");
    check(
        "two.json",
        1,
        r#"{"plan_to": {"frame": "a", "q": [0,0,0,0,0,0]}}"#,
        "statement 1 (plan_to): give exactly one of",
    );
    check("shape.json", 2, r#"["movej"]"#, "statement 2: must be an object with one key");
    check(
        "wait.json",
        10,
        r#"{"wait": {"seconds": -1}}"#,
        "statement 10 (wait): seconds must be in [0, 3600]",
    );
    // Refused when it comes to run, before the robot moves: the frame, the reach, the
    // obstacle, the grasp distance.
    check(
        "frame.json",
        1,
        r#"{"plan_to": {"frame": "nowhere"}}"#,
        "statement 1 (plan_to): no frame \"nowhere\"",
    );
    check(
        "q.json",
        1,
        r#"{"movej": {"q": [0, 0, 0]}}"#,
        "statement 1 (movej): the target has 3 joint values",
    );
    check(
        "reach.json",
        1,
        r#"{"movej": {"frame": "far"}}"#,
        "statement 1 (movej): no frame \"far\"",
    );
    check(
        "collide.json",
        6,
        r#"{"movej": {"frame": "above_place"}}"#,
        "statement 6 (movej): the motion collides",
    );
    check(
        "grasp.json",
        2,
        r#"{"grasp": {"object": "box"}}"#,
        "statement 2 (grasp): \"box\" is 0.1",
    );
    check("release.json", 3, r#"{"release": {}}"#, "statement 3 (release): the tool holds nothing");
    check(
        "expect.json",
        4,
        r#"{"expect": {"object": "box", "at": "place", "tolerance": 0.01}}"#,
        "statement 4 (expect): \"box\" is",
    );
    let path = temp_file("empty.json", r#"{"robot": "puma560", "program": []}"#);
    fails_with(&["run", &path], "the program has no statements");
    let path = temp_file("key.json", r#"{"robot": "puma560", "program": [], "speed": 2}"#);
    fails_with(&["run", &path], "unknown field `speed`");
    let path = temp_file(
        "nan.json",
        r#"{"robot": "puma560", "options": {"goal_time": -1}, "program": [{"wait": {"seconds": 1}}]}"#,
    );
    fails_with(&["run", &path], "goal_time must be positive");
}

#[test]
fn a_servo_too_weak_stops_the_program_at_its_tolerance_and_holds() {
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(example()).unwrap()).unwrap();
    v["options"]["servo"] = "pd".into();
    v["options"]["omega"] = 2.0.into();
    let path = temp_file("weak.json", &v.to_string());
    let out = linkwork(&["run", &path, "--backend", "dynamics", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("statement 1 (plan_to): joint \"joint") && e.contains("path tolerance"),
        "{e}"
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["completed"], Value::Bool(false));
    assert!(v["stopped"].as_str().unwrap().contains("statement 1"));
    assert_eq!(v["statements"].as_array().unwrap().len(), 1, "only statement 0 completed");
    // The positive control: the same program with the default servo completes (first test).
}

#[test]
fn hostile_values_are_refused_in_short_numbers() {
    let run = |name: &str, text: &str, what: &str| {
        let path = temp_file(name, text);
        fails_with(&["run", &path], what);
    };
    run(
        "huge_q.json",
        r#"{"robot": "puma560", "program": [{"movej": {"q": [1e300, 0, 0, 0, 0, 0]}}]}"#,
        "joint \"joint1\" = 1e300 is outside its limits",
    );
    run(
        "slow.json",
        r#"{"robot": "puma560", "options": {"max_velocity": 1e-300}, "program": [{"movej": {"q": [0.1, 0, 0, 0, 0, 0]}}]}"#,
        "the motion would take 1e299 s",
    );
    run(
        "far.json",
        r#"{"robot": "puma560", "cell": {"frames": {"far": {"xyz": [1e300, 0, 0]}}}, "program": [{"movel": {"to": "far"}}]}"#,
        "frame \"far\" is 1e300 m from the world's origin",
    );
    run(
        "rate.json",
        r#"{"robot": "puma560", "options": {"servo_rate": 1e-300}, "program": [{"wait": {"seconds": 1}}]}"#,
        "servo_rate must be in [1, 1e5] Hz, got 1e-300",
    );
    run(
        "mass.json",
        r#"{"robot": "puma560", "cell": {"objects": [{"name": "b", "box": [0.1, 0.1, 0.1], "mass": 1e300}]}, "program": [{"wait": {"seconds": 0}}]}"#,
        "mass must be in (0, 1e5] kg, got 1e300",
    );
    // A move to where the tool already is: done, not refused.
    let here = temp_file(
        "here.json",
        r#"{"robot": "puma560", "cell": {"frames": {"f": {"xyz": [0.5, 0, 0.6], "rpy": [3.14159, 0, 0]}}}, "program": [{"movej": {"frame": "f"}}, {"movel": {"to": "f"}}]}"#,
    );
    let out = linkwork(&["run", &here, "--backend", "mock"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}
