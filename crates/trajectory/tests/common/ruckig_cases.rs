//! The Ruckig fixture (`tests/fixtures/ruckig.json`, written by `cargo xtask oracle trajectory`)
//! as linkwork types, shared by `tests/ruckig.rs` and `benches/trajectory.rs`. The fixture's
//! shape is fixed by its generator: a malformed file is a failure.

use linkwork_testkit::{array, floats};
use linkwork_trajectory::{JerkLimits, State};
use serde_json::Value;

/// One problem: start, target, limits and Ruckig's duration (s).
pub(crate) struct Case {
    pub(crate) start: State,
    pub(crate) target: State,
    pub(crate) limits: JerkLimits,
    pub(crate) duration: f64,
}

fn state(v: &Value) -> State {
    State {
        position: floats(&v["position"]),
        velocity: floats(&v["velocity"]),
        acceleration: floats(&v["acceleration"]),
    }
}

/// Every problem of the fixture.
pub(crate) fn cases() -> Vec<Case> {
    let doc: Value = serde_json::from_str(include_str!("../fixtures/ruckig.json")).unwrap();
    array(&doc["cases"], 300)
        .iter()
        .map(|c| {
            let l = &c["limits"];
            Case {
                start: state(&c["start"]),
                target: state(&c["target"]),
                limits: JerkLimits {
                    velocity: floats(&l["velocity"]),
                    acceleration: floats(&l["acceleration"]),
                    jerk: floats(&l["jerk"]),
                },
                duration: c["duration"].as_f64().unwrap(),
            }
        })
        .collect()
}
