//! The TOPP-RA fixture (`tests/fixtures/toppra.json`, written by `cargo xtask oracle trajectory`)
//! as linkwork types, shared by `tests/toppra.rs` and `benches/trajectory.rs`. The fixture's
//! shape is fixed by its generator: a malformed file is a failure.

use linkwork_description::Model;
use linkwork_description::urdf::{UrdfOptions, read_urdf_file};
use linkwork_testkit::{array, fixture_path, floats, rows};
use linkwork_trajectory::{CubicSpline, WaypointVelocities};
use serde_json::Value;

/// One path: the spline, its limits and TOPP-RA's results.
pub(crate) struct Case {
    /// scipy's clamped cubic spline through the waypoints (zero end derivatives).
    pub(crate) path: CubicSpline,
    pub(crate) waypoints: Vec<Vec<f64>>,
    pub(crate) max_velocity: Vec<f64>,
    pub(crate) max_acceleration: Vec<f64>,
    /// Per joint `|τ|` limits of the Panda arm, for the torque cases.
    pub(crate) max_torque: Option<Vec<f64>>,
    /// TOPP-RA's duration (s) at 5000 gridpoints.
    pub(crate) toppra_5000: f64,
    /// TOPP-RA's duration (s) at 1000 gridpoints (which overshoot the limits in between).
    pub(crate) toppra_1000: f64,
    /// Where scipy evaluated the path, and its position, first and second derivative there.
    pub(crate) probe: (Vec<f64>, [Vec<Vec<f64>>; 3]),
}

/// Every path of the fixture.
pub(crate) fn cases() -> Vec<Case> {
    let doc: Value = serde_json::from_str(include_str!("../fixtures/toppra.json")).unwrap();
    array(&doc["cases"], 16)
        .iter()
        .map(|c| {
            let (knots, waypoints) = (floats(&c["knots"]), rows(&c["waypoints"]));
            let path = CubicSpline::new(
                &waypoints,
                &knots,
                WaypointVelocities::continuous_at_rest(waypoints[0].len()),
            )
            .unwrap();
            let p = &c["probe"];
            Case {
                path,
                waypoints,
                max_velocity: floats(&c["max_velocity"]),
                max_acceleration: floats(&c["max_acceleration"]),
                max_torque: c.get("max_torque").map(floats),
                toppra_5000: c["toppra_duration"]["5000"].as_f64().unwrap(),
                toppra_1000: c["toppra_duration"]["1000"].as_f64().unwrap(),
                probe: (
                    floats(&p["s"]),
                    [rows(&p["position"]), rows(&p["first"]), rows(&p["second"])],
                ),
            }
        })
        .collect()
}

/// The Panda arm of the torque cases (example-robot-data's, as in the dynamics fixtures).
pub(crate) fn panda() -> Model {
    let path = fixture_path("dynamics", "panda_arm.urdf");
    read_urdf_file(&path, &UrdfOptions::default()).unwrap().model
}
