//! Each fault of linkwork-sim on arm2 under computed torque at 1 kHz (the control issue's
//! reference), one run per fault, and what it did: a dropout of joint 2's encoder, joint 1's
//! encoder stuck, a latency spike, joint 1's drive saturating, and the controller's commands
//! stopping — which the controller manager's watchdog catches by holding the arm.
//!
//! Checks: every fault raises the tracking error over the fault-free run; the watchdog holds
//! the arm within 0.15 rad of where the commands stopped, without it the arm runs away.
#![allow(clippy::print_stdout)]

use core::f64::consts::PI;

use linkwork_control::{
    ControllerManager, Hardware, JointController, JointGains, JointLaw, Watchdog,
};
use linkwork_description::{Model, robots, urdf::UrdfOptions};
use linkwork_sim::{Fault, FaultInjector, RapierSystem, Stalled, Window};
use linkwork_trajectory::{Sinusoid, Trajectory};

type Run = Result<(f64, u64, [f64; 2]), Box<dyn std::error::Error>>;

fn reference() -> Sinusoid {
    Sinusoid::new(&[0.3, 0.6], &[0.8, 0.6], &[PI, 2.0 * PI], &[0.0, 0.0], 3.0)
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Max tracking error over 3 s (rad, both joints), the watchdog's holds, and where the arm is
/// at the end relative to 2 s (rad).
fn run(model: &Model, faults: Vec<Fault>, stall: Option<u64>, watchdog: bool) -> Run {
    let start = reference().sample(0.0);
    let mut sim = RapierSystem::builder(model.clone()).build()?;
    sim.set_joint_state(start.position.as_slice(), start.velocity.as_slice())?;
    let mut hw = Hardware::new(FaultInjector::new(sim, faults)?)?;
    hw.configure()?;
    hw.activate()?;
    let mut m = ControllerManager::new(hw, 1000.0)?;
    if watchdog {
        m = m.with_watchdog(Watchdog { stale_ticks: 10, kp: 400.0, kd: 40.0 })?;
    }
    let g = JointGains::natural(20.0, 1.0);
    let c = JointController::new(
        "ctc",
        JointLaw::ComputedTorque,
        g,
        model.clone(),
        Box::new(reference()),
    )?;
    let id = match stall {
        Some(k) => m.load(Box::new(Stalled::new(c, k)), 1)?,
        None => m.load(Box::new(c), 1)?,
    };
    m.activate(id)?;
    let r = reference();
    let (mut worst, mut held, mut at_2s) = (0.0f64, 0u64, [0.0; 2]);
    for k in 0..3000 {
        held += m.tick()?.held as u64;
        let truth = m.hardware().system().true_state();
        let want = r.sample(k as f64 * 1e-3);
        if stall.is_none() {
            worst = worst
                .max((want.position[0] - truth[0]).abs())
                .max((want.position[1] - truth[3]).abs());
        }
        if k == 2000 {
            at_2s = [truth[0], truth[3]];
        }
    }
    let truth = m.hardware().system().true_state();
    Ok((worst, held, [truth[0] - at_2s[0], truth[3] - at_2s[1]]))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("arm2", &UrdfOptions::default())?.model;
    let w = |start, ticks| Window { start, ticks };
    let (clean, _, _) = run(&model, vec![], None, true)?;
    println!(
        "computed torque on arm2 (rapier), 3 s at 1 kHz; max tracking error without faults {clean:.2e} rad"
    );
    let cases = [
        (
            "joint2 encoder drops out for 50 ms at 1 s",
            Fault::Dropout { state: "joint2/position".into(), window: w(1000, 50) },
        ),
        (
            "joint1 encoder stuck at 0.2 rad for 20 ms",
            Fault::Stuck { state: "joint1/position".into(), value: 0.2, window: w(1000, 20) },
        ),
        (
            "every reading 15 ticks late for 100 ms",
            Fault::LatencySpike { ticks: 15, window: w(1000, 100) },
        ),
        (
            "joint1 drive saturates at 5 N·m for 200 ms",
            Fault::Saturation { joint: "joint1".into(), limit: 5.0, window: w(1000, 200) },
        ),
    ];
    for (what, fault) in cases {
        let (worst, _, _) = run(&model, vec![fault], None, true)?;
        println!(
            "  {what:<46} max error {worst:.2e} rad ({:.0}× the fault-free run)",
            worst / clean
        );
        assert!(worst > 2.0 * clean, "{what}");
    }
    let (_, held, drift) = run(&model, vec![], Some(1500), true)?;
    let (_, none, runaway) = run(&model, vec![], Some(1500), false)?;
    println!(
        "  commands stop at 1.5 s: the watchdog held {held} commands; the arm moved {:.3} / {:.3} rad over the last second",
        drift[0], drift[1]
    );
    println!(
        "  the same without a watchdog: {none} held, the arm moved {:.3} / {:.3} rad",
        runaway[0], runaway[1]
    );
    assert!(held == 2 * (3000 - 1510) && none == 0);
    assert!(drift.iter().all(|d| d.abs() < 0.15) && runaway.iter().any(|d| d.abs() > 0.5));
    Ok(())
}
