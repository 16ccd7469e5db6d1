//! Recordings: CSV and JSON lines hold every tick's numbers exactly; a run that dies keeps what
//! it recorded; an unstable simulation stops with a typed error naming the tick and the body.

use std::io::Write;
use std::sync::{Arc, Mutex};

use linkwork_control::{Hardware, System};
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::Pose;
use linkwork_sim::{Error, Ground, RapierSystem, RecordFormat, Recorder, SceneObject, Shape};

/// A writer whose bytes stay readable after the recorder (and its thread) are gone.
#[derive(Clone, Default)]
pub(crate) struct Shared(pub(crate) Arc<Mutex<Vec<u8>>>);

impl Write for Shared {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.lock().unwrap().extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Shared {
    fn text(&self) -> String {
        String::from_utf8(self.0.lock().unwrap().clone()).unwrap()
    }
}

/// arm2 hanging 1.2 m above the ground, a 1 kg box falling beside it.
pub(crate) fn scene() -> RapierSystem {
    let model = robots::load("arm2", &UrdfOptions::default()).unwrap().model;
    RapierSystem::builder(model)
        .ground(Ground { height: -1.2, ..Ground::default() })
        .object(SceneObject::free(
            "box",
            Shape::Box { size: [0.2, 0.2, 0.2] },
            Pose::translation_xyz(0.6, 0.0, -1.0),
            1.0,
        ))
        .build()
        .unwrap()
}

/// Runs `sim` for `ticks` with efforts `tau`, recording t, the states, the commands and the
/// contact forces, and returns the rows recorded.
fn run(
    sim: RapierSystem,
    ticks: usize,
    tau: f64,
    recorder: &mut Recorder<Shared>,
) -> Result<Vec<Vec<f64>>, linkwork_control::Error> {
    let mut hw = Hardware::new(sim).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    hw.switch_command_modes(&["joint1/effort", "joint2/effort"], &[]).unwrap();
    for n in ["joint1/effort", "joint2/effort"] {
        let h = hw.commands().handle(n).unwrap();
        hw.commands_mut().set(h, tau);
    }
    let width = 3 * (3 + 1);
    let mut forces = vec![0.0; width];
    let mut rows = Vec::new();
    for k in 0..ticks {
        let t = k as f64 * 1e-3;
        hw.read(t, 1e-3)?;
        hw.system().contact_forces(&mut forces);
        let mut row = vec![t];
        row.extend_from_slice(hw.states().values());
        row.extend_from_slice(hw.commands().values());
        row.extend_from_slice(&forces);
        recorder.record(&row, hw.system().contacts()).unwrap();
        rows.push(row);
        hw.write(t, 1e-3)?;
    }
    Ok(rows)
}

fn columns(sim: &RapierSystem) -> Vec<String> {
    let mut c = vec!["t".to_owned()];
    c.extend(sim.state_interface_names());
    c.extend(sim.command_interface_names());
    c.extend(sim.contact_force_columns());
    c
}

#[test]
fn csv_holds_every_tick_exactly() {
    let sim = scene();
    let cols = columns(&sim);
    assert_eq!(cols.len(), 1 + 6 + 6 + 12);
    let out = Shared::default();
    let mut rec =
        Recorder::new(out.clone(), RecordFormat::Csv, &cols, sim.owner_names(), 64).unwrap();
    let rows = run(sim, 700, 0.0, &mut rec).unwrap();
    let done = rec.finish().unwrap();
    assert_eq!(done.rows, 700);
    let text = out.text();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), cols.join(","));
    let parsed: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(parsed.len(), 700);
    for (a, b) in parsed.iter().zip(&rows) {
        assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()), "{a:?} {b:?}");
    }
    // The box lands (0.2 m fall: about 0.2 s) and its weight shows in its contact force column.
    let box_z = cols.iter().position(|c| c == "contact/box/force.z").unwrap();
    assert!((parsed[699][box_z] - 9.81).abs() < 0.2, "{}", parsed[699][box_z]);
}

#[test]
fn json_lines_name_the_contacts() {
    let sim = scene();
    let cols = columns(&sim);
    let out = Shared::default();
    let mut rec =
        Recorder::new(out.clone(), RecordFormat::JsonLines, &cols, sim.owner_names(), 100).unwrap();
    run(sim, 600, 0.0, &mut rec).unwrap();
    rec.finish().unwrap();
    let text = out.text();
    let lines: Vec<serde_json::Value> =
        text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 601);
    assert_eq!(lines[0]["columns"].as_array().unwrap().len(), cols.len());
    let last = &lines[600];
    assert_eq!(last["values"].as_array().unwrap().len(), cols.len());
    let contacts = last["contacts"].as_array().unwrap();
    assert!(!contacts.is_empty());
    assert!(contacts.iter().any(|c| c["on"] == "box" && c["by"] == "ground"));
    let up: f64 =
        contacts.iter().filter(|c| c["on"] == "box").map(|c| c["force"][2].as_f64().unwrap()).sum();
    assert!((up - 9.81).abs() < 0.2, "{up}");
}

/// A loop that panics mid-run: the recorder, dropped while unwinding, hands over its last chunk,
/// so the file holds every row recorded before the panic.
#[test]
fn a_run_that_dies_keeps_what_it_recorded() {
    let out = Shared::default();
    let cols = vec!["k".to_owned(), "x".to_owned()];
    let sink = out.clone();
    let result = std::panic::catch_unwind(move || {
        let mut rec =
            Recorder::new(sink, RecordFormat::Csv, &cols, Default::default(), 50).unwrap();
        for k in 0..1234 {
            rec.record(&[f64::from(k), 0.5 * f64::from(k)], &[]).unwrap();
        }
        panic!("the controller crashed");
    });
    assert!(result.is_err());
    let text = out.text();
    assert_eq!(text.lines().count(), 1 + 1234);
    assert_eq!(text.lines().last().unwrap(), "1233,616.5");
}

/// Torques of 1e300 N·m on a joint without an effort limit overflow the velocities: the write
/// fails naming the tick and the body, and the record keeps every tick before.
#[test]
fn an_unstable_simulation_stops_naming_the_tick_and_body() {
    let text = robots::robot("arm2").unwrap().urdf.replace(r#"effort="100""#, r#"effort="1e308""#);
    let model =
        linkwork_description::urdf::read_urdf_str(&text, "arm2.urdf", &UrdfOptions::default())
            .unwrap()
            .model;
    let sim = RapierSystem::builder(model)
        .object(SceneObject::fixed(
            "floor",
            Shape::Box { size: [1.0; 3] },
            Pose::translation_xyz(0.0, 0.0, -3.0),
        ))
        .build()
        .unwrap();
    let cols = columns(&sim);
    let out = Shared::default();
    let mut rec =
        Recorder::new(out.clone(), RecordFormat::Csv, &cols, sim.owner_names(), 1000).unwrap();
    let e = run(sim, 100, 1e300, &mut rec).unwrap_err();
    let rows = rec.rows();
    rec.finish().unwrap();
    let msg = e.to_string();
    println!("{msg} (after {rows} rows)");
    assert!(
        msg.contains("unstable at tick") && (msg.contains("link1") || msg.contains("link2")),
        "{msg}"
    );
    assert_eq!(out.text().lines().count() as u64, 1 + rows);
    // The typed error, from the simulator itself.
    let model = robots::load("arm2", &UrdfOptions::default()).unwrap().model;
    let mut sim = RapierSystem::builder(model).build().unwrap();
    let e = sim.set_joint_state(&[f64::NAN, 0.0], &[0.0, 0.0]).unwrap_err();
    assert!(matches!(e, Error::NotFinite { .. }), "{e}");
    // A 10 000-link chain is refused at once, not stepped for hours.
    let chain = linkwork_testkit::large_urdf(10_000, false);
    let model =
        linkwork_description::urdf::read_urdf_str(&chain, "chain.urdf", &UrdfOptions::default())
            .unwrap()
            .model;
    let e = RapierSystem::builder(model).build().err().unwrap();
    assert!(matches!(e, Error::Unsupported { .. }) && e.to_string().contains("nv = 10000"), "{e}");
}
