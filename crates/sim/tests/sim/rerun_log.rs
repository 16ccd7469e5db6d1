//! The rerun log (feature `rerun`): a complete RRD stream per chunk of ticks, the geometry
//! first; a dropped log keeps what it handed over; a row of the wrong width is refused.
//! `cargo xtask oracle rerun` has rerun's own `rerun rrd verify` read a `linkwork sim --rerun`
//! file back.

use std::collections::BTreeMap;

use linkwork_control::{Hardware, System};
use linkwork_sim::{Error, RapierSystem, RerunLog};

use crate::record::{Shared, scene};
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};

/// What rerun's own decoder reads from an RRD stream: rows per entity path (static rows apart),
/// and whether it stopped on an error (a stream cut short).
#[derive(Debug, Default)]
struct Decoded {
    rows: BTreeMap<String, usize>,
    static_rows: BTreeMap<String, usize>,
    failed: bool,
}

fn decode(bytes: &[u8]) -> Decoded {
    let mut out = Decoded::default();
    for msg in DecoderApp::decode_lazy(bytes) {
        let Ok(msg) = msg else {
            out.failed = true;
            break;
        };
        if let LogMsg::ArrowMsg(_, arrow) = msg {
            let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
            let map = if chunk.is_static() { &mut out.static_rows } else { &mut out.rows };
            *map.entry(chunk.entity_path().to_string()).or_default() += chunk.num_rows();
        }
    }
    out
}

fn falling_box() -> Hardware<RapierSystem> {
    let mut hw = Hardware::new(scene()).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    hw
}

/// Runs `ticks` of `hw` logging its states into `log`.
fn run(hw: &mut Hardware<RapierSystem>, log: &mut RerunLog<Shared>, ticks: usize) {
    for k in 0..ticks {
        let t = k as f64 * 1e-3;
        hw.read(t, 1e-3).unwrap();
        let row = hw.states().values().to_vec();
        log.log(hw.system(), &row).unwrap();
        hw.write(t, 1e-3).unwrap();
    }
}

#[test]
fn a_run_is_logged_as_one_rrd_stream_that_rerun_decodes() {
    let mut hw = falling_box();
    let columns = hw.system().state_interface_names();
    assert_eq!(columns.len(), 6);
    let out = Shared::default();
    let mut log = RerunLog::new(out.clone(), hw.system(), &columns, 500).unwrap();
    run(&mut hw, &mut log, 1200);
    assert_eq!(log.ticks(), 1200);
    let done = log.finish().unwrap();
    assert_eq!(done.rows, 1200);
    let bytes = out.0.lock().unwrap().clone();
    assert!(bytes.starts_with(b"RRF2"), "no RRD header");
    let all = decode(&bytes);
    assert!(!all.failed, "{all:?}");
    // Every signal and every body has a row per tick; the bodies' shapes are static.
    for signal in ["joint1/position", "joint2/velocity", "joint2/effort"] {
        assert_eq!(all.rows.get(&format!("/signals/{signal}")), Some(&1200), "{all:?}");
    }
    for body in ["/world/robot/link1", "/world/robot/link2", "/world/objects/box"] {
        assert_eq!(all.rows.get(body), Some(&1200), "{body}: {all:?}");
        let shapes = all.static_rows.keys().filter(|k| k.starts_with(&format!("{body}/"))).count();
        assert!(shapes >= 1, "{body} has no collision shape: {all:?}");
    }
    assert!(all.static_rows.contains_key("/world/ground"), "{all:?}");
    // The box fell onto the ground: the contact columns have a row per tick.
    assert_eq!(all.rows.get("/world/contacts/points"), Some(&1200), "{all:?}");
    // A run cut short (the process died mid-write) still reads up to the cut.
    let cut = decode(&bytes[..bytes.len() * 2 / 3]);
    let ticks = cut.rows.get("/signals/joint1/position").copied().unwrap_or(0);
    assert!((500..1200).contains(&ticks), "{ticks} ticks before the cut: {cut:?}");
    println!(
        "rerun log: 1200 ticks of arm2 and a falling box in {} bytes, {} entities; cut at 2/3: \
         {ticks} ticks read",
        bytes.len(),
        all.rows.len() + all.static_rows.len()
    );
}

#[test]
fn a_dropped_log_keeps_what_it_handed_over_and_bad_rows_are_refused() {
    let mut hw = falling_box();
    let columns = hw.system().state_interface_names();
    let out = Shared::default();
    let mut log = RerunLog::new(out.clone(), hw.system(), &columns, 500).unwrap();
    run(&mut hw, &mut log, 700);
    assert!(matches!(
        log.log(hw.system(), &[0.0; 5]),
        Err(Error::Dimension { expected: 6, found: 5, .. })
    ));
    drop(log);
    // All 700 ticks: the first 500 and the 200 handed over on drop, with the footer.
    let read = decode(&out.0.lock().unwrap());
    assert!(!read.failed);
    assert_eq!(read.rows.get("/signals/joint1/position"), Some(&700), "{read:?}");
    assert!(matches!(
        RerunLog::new(Shared::default(), hw.system(), &columns, 0),
        Err(Error::Invalid { .. })
    ));
}
