//! Each fault on arm2 under computed torque, and what it did; a controller whose commands stop
//! arriving is caught by the manager's watchdog, which holds the arm.

use core::f64::consts::PI;

use linkwork_control::{
    ControllerManager, Hardware, JointController, JointGains, JointLaw, Watchdog,
};
use linkwork_description::{Model, robots, urdf::UrdfOptions};
use linkwork_sim::{Fault, FaultInjector, RapierSystem, Stalled, Window};
use linkwork_trajectory::{Sinusoid, Trajectory};

fn arm2() -> Model {
    robots::load("arm2", &UrdfOptions::default()).unwrap().model
}

fn reference() -> Sinusoid {
    Sinusoid::new(&[0.3, 0.6], &[0.8, 0.6], &[PI, 2.0 * PI], &[0.0, 0.0], 6.0).unwrap()
}

fn ctc() -> JointController {
    let g = JointGains::natural(20.0, 1.0);
    JointController::new("ctc", JointLaw::ComputedTorque, g, arm2(), Box::new(reference())).unwrap()
}

fn manager(
    faults: Vec<Fault>,
    stall_at: Option<u64>,
    watchdog: Option<Watchdog>,
) -> ControllerManager<FaultInjector<RapierSystem>> {
    let start = reference().sample(0.0);
    let mut sim = RapierSystem::builder(arm2()).build().unwrap();
    sim.set_joint_state(start.position.as_slice(), start.velocity.as_slice()).unwrap();
    let mut hw = Hardware::new(FaultInjector::new(sim, faults).unwrap()).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let mut m = ControllerManager::new(hw, 1000.0).unwrap();
    if let Some(w) = watchdog {
        m = m.with_watchdog(w).unwrap();
    }
    let id = match stall_at {
        Some(k) => m.load(Box::new(Stalled::new(ctc(), k)), 1).unwrap(),
        None => m.load(Box::new(ctc()), 1).unwrap(),
    };
    m.activate(id).unwrap();
    m
}

fn window(start: u64, ticks: u64) -> Window {
    Window { start, ticks }
}

#[test]
fn sensor_faults_change_what_the_controller_reads() {
    let faults = vec![
        Fault::Dropout { state: "joint2/position".into(), window: window(1000, 100) },
        Fault::Stuck { state: "joint1/position".into(), value: 0.25, window: window(2000, 50) },
        Fault::LatencySpike { ticks: 20, window: window(3000, 30) },
    ];
    let mut m = manager(faults, None, None);
    let mut seen: Vec<Vec<f64>> = Vec::new();
    for _ in 0..4000 {
        m.tick().unwrap();
        seen.push(m.hardware().states().values().to_vec());
    }
    // Tick k's read is seen[k]. The dropout holds joint 2's last position.
    assert!(seen[1000..1100].iter().all(|s| s[3] == seen[999][3]));
    assert!(seen[1100][3] != seen[999][3]);
    // The stuck encoder reads 0.25.
    assert!(seen[2000..2050].iter().all(|s| s[0] == 0.25));
    assert!(seen[1999][0] != 0.25 && seen[2050][0] != 0.25);
    // The latency spike: ticks 3000 … 3019 read what ticks 2980 … 2999 read (undelayed).
    for i in 0..20 {
        assert_eq!(seen[3000 + i], seen[2980 + i], "tick {}", 3000 + i);
    }
    assert!(seen[3030] != seen[3010]);
    let effects: Vec<_> = m.hardware().system().effects().map(|(f, e)| (f.kind(), e)).collect();
    println!("{effects:?}");
    assert_eq!(effects[0].1.active_ticks, 100);
    assert!(effects[0].1.changed >= 90 && effects[1].1.changed == 50 && effects[2].1.changed > 0);
}

#[test]
fn a_saturated_drive_delivers_no_more_than_its_limit() {
    let faults =
        vec![Fault::Saturation { joint: "joint1".into(), limit: 3.0, window: window(500, 200) }];
    let mut m = manager(faults, None, None);
    let mut max_in = 0.0f64;
    let mut max_out = 0.0f64;
    for k in 0..1000 {
        m.tick().unwrap();
        let tau = m.hardware().states().values()[2];
        // The effort state of tick k's read is what tick k − 1 applied.
        if (501..=700).contains(&k) {
            max_in = max_in.max(tau.abs());
        } else if k > 701 {
            max_out = max_out.max(tau.abs());
        }
    }
    let effect = m.hardware().system().effects().next().unwrap().1;
    println!("saturation: max |τ1| inside {max_in}, after {max_out}, {effect:?}");
    assert!(max_in <= 3.0 && max_in > 2.9, "{max_in}");
    assert!(max_out > 3.0, "{max_out}");
    assert_eq!(effect.active_ticks, 200);
    assert!(effect.changed > 0);
}

/// The controller stalls at its 2000th update (t = 2 s): the watchdog (10 ticks) holds the arm
/// where it was by its PD; without a watchdog the last torques stay applied and the arm runs
/// away.
#[test]
fn the_watchdog_holds_the_arm_when_commands_stop_arriving() {
    let w = Watchdog { stale_ticks: 10, kp: 400.0, kd: 40.0 };
    let run = |watchdog: Option<Watchdog>| {
        let mut m = manager(vec![], Some(2000), watchdog);
        let mut held = 0;
        let mut at_stall = [0.0; 2];
        for k in 0..4000 {
            let report = m.tick().unwrap();
            held += report.held;
            if k == 2000 {
                let s = m.hardware().states().values();
                at_stall = [s[0], s[3]];
            }
        }
        let s = m.hardware().states().values();
        (held, at_stall, [s[0] - at_stall[0], s[3] - at_stall[1]])
    };
    let (held, at, drift) = run(Some(w));
    let (none, _, runaway) = run(None);
    println!(
        "stalled at {at:?}: watchdog held {held} commands, drift after 2 s {drift:?}; without: {runaway:?}"
    );
    // Updates 1 … 2000 ran on ticks 0 … 1999; from tick 2010 the commands are more than 10
    // ticks old: two effort commands held on each of the ticks 2010 … 3999.
    assert_eq!(held, 2 * (4000 - 2010));
    assert_eq!(none, 0);
    // The hold's PD sags under gravity (g/kp ≈ 0.05 rad) but keeps the arm there.
    assert!(drift.iter().all(|d| d.abs() < 0.15), "{drift:?}");
    assert!(runaway.iter().any(|d| d.abs() > 0.5), "{runaway:?}");
}

#[test]
fn bad_faults_are_named() {
    let sim = || RapierSystem::builder(arm2()).build().unwrap();
    let e = FaultInjector::new(
        sim(),
        vec![Fault::Dropout { state: "joint9/position".into(), window: window(0, 1) }],
    );
    let msg = e.err().unwrap().to_string();
    assert!(msg.contains("joint9/position") && msg.contains("joint1/position"), "{msg}");
    let e = FaultInjector::new(sim(), vec![Fault::LatencySpike { ticks: 0, window: window(0, 1) }]);
    assert!(e.err().unwrap().to_string().contains("1 … 1000 ticks"));
    let e = FaultInjector::new(
        sim(),
        vec![Fault::Saturation { joint: "joint1".into(), limit: f64::NAN, window: window(0, 1) }],
    );
    assert!(e.err().unwrap().to_string().contains("limit"));
    let e = FaultInjector::new(
        sim(),
        vec![Fault::Stuck { state: "joint1/position".into(), value: 0.0, window: window(0, 0) }],
    );
    assert!(e.err().unwrap().to_string().contains("0 ticks"));
}
