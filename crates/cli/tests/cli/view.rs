//! `linkwork view`: one self-contained page per robot, trajectory or recording; the browser
//! check itself is `cargo xtask browser-check`.

use serde_json::Value;

use crate::common::{fails_with, linkwork, temp_file};

/// The page's embedded data.
fn data(html: &str) -> Value {
    let start = html.find("<script id=\"linkwork-data\" type=\"application/json\">").unwrap();
    let rest = &html[start..];
    let body = &rest[rest.find('>').unwrap() + 1..rest.find("</script>").unwrap()];
    serde_json::from_str(&body.replace("<\\/", "</")).unwrap()
}

#[test]
fn a_page_is_self_contained_and_carries_every_sample() {
    let out = temp_file("puma.html", "");
    let spec = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/traj/time_optimal.json");
    let run = linkwork(&["view", "puma560", "--trajectory", spec, "--fps", "20", "-o", &out]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let html = std::fs::read_to_string(&out).unwrap();
    // No network: no external script, stylesheet, font or image.
    for needle in ["http://", "https://", "<script src", "<link ", "@import"] {
        assert!(!html.contains(needle), "{needle} in the page");
    }
    let d = data(&html);
    let times = d["times"].as_array().unwrap();
    let poses = d["poses"].as_array().unwrap();
    assert!(times.len() > 10, "{}", times.len());
    assert_eq!(poses.len(), times.len());
    assert_eq!(d["q"].as_array().unwrap().len(), times.len());
    assert_eq!(d["joints"].as_array().unwrap().len(), 6);
    // Every shape has whole triangles; the PUMA's cylinders give hundreds of them.
    let shapes = d["shapes"].as_array().unwrap();
    let floats: usize = shapes.iter().map(|s| s["tris"].as_array().unwrap().len()).sum();
    assert!(floats.is_multiple_of(9) && floats / 9 > 200, "{floats}");
    // Each pose is 3 × 4, the last joint values those of the trajectory's end.
    assert!(
        poses.iter().all(|p| p
            .as_array()
            .unwrap()
            .iter()
            .all(|l| l.as_array().unwrap().len() == 12))
    );
    let last: Vec<f64> =
        d["q"][times.len() - 1].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!((last[0] - 1.2).abs() < 1e-4, "{last:?}");
}

#[test]
fn a_recorded_run_shows_its_objects_and_obstacles() {
    let record = temp_file("view-record.jsonl", "");
    let program = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/programs/pick_place.json");
    let run = linkwork(&["run", program, "--backend", "mock", "--record", &record]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let out = temp_file("view-record.html", "");
    let run = linkwork(&["view", "puma560", "--record", &record, "--program", program, "-o", &out]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let d = data(&std::fs::read_to_string(&out).unwrap());
    let objects = d["objects"].as_array().unwrap();
    // The box moves with the samples; the table, shelf and pillar stand still.
    assert_eq!(objects.len(), 4);
    assert_eq!(objects[0].as_array().unwrap().len(), d["times"].as_array().unwrap().len());
    assert!(objects[1..].iter().all(|o| o.as_array().unwrap().len() == 1));
}

#[test]
fn bad_views_are_refused() {
    fails_with(&["view", "puma560", "--fps", "0"], "--fps must be in (0, 1000]");
    fails_with(&["view", "puma560", "--q", "0", "0"], "--q");
    let spec = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/traj/cubic.json");
    fails_with(&["view", "puma560", "--trajectory", spec], "the trajectory has 2 coordinates");
    let bad = temp_file("bad-record.jsonl", "{\"t\": 0, \"q\": [0, 0]}\n");
    fails_with(&["view", "puma560", "--record", &bad], "line 1: \"q\" must have 6 finite values");
    let empty = temp_file("empty-record.jsonl", "\n");
    fails_with(&["view", "puma560", "--record", &empty], "the recording has no samples");
}
