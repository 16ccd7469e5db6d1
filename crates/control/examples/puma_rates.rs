//! The PUMA 560's two loop rates (lecture 9): the servo level at 1143 Hz and the trajectory
//! level at 35.7 Hz (every 32nd tick), as in the notes. The trajectory level samples a
//! time-synchronised trapezoidal move and hands each set point (position and velocity) to the
//! servo level, which extrapolates it over the next 32 ticks (a first-order hold) and runs
//! computed torque on the forward-dynamics plant. Compared with set points at the full rate.
//!
//! Checks: 11 430 servo and 358 trajectory updates in 10 s (ticks 0, 32, …, 11 424:
//! 10 s × 35.72 Hz); the arm ends at the move's target; the set points' hold costs accuracy.
#![allow(clippy::print_stdout)]

use std::cell::RefCell;
use std::rc::Rc;

use linkwork_control::{
    Controller, ControllerManager, DynamicsSystem, Hardware, Integrator, JointController,
    JointGains, JointLaw, Result,
};
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_trajectory::{Continuity, Sample, Synchronization, Trajectory, TrapezoidMove};

/// The last set point of the trajectory level: time, position, velocity.
#[derive(Default)]
struct Setpoint {
    t: f64,
    position: Vec<f64>,
    velocity: Vec<f64>,
}

/// The trajectory level: samples the move at its own period; commands nothing itself.
struct Planner {
    motion: TrapezoidMove,
    shared: Rc<RefCell<Setpoint>>,
    sample: Sample,
    updates: Rc<RefCell<u64>>,
}

impl Controller for Planner {
    fn name(&self) -> &str {
        "trajectory"
    }
    fn command_interfaces(&self) -> Vec<String> {
        Vec::new()
    }
    fn state_interfaces(&self) -> Vec<String> {
        Vec::new()
    }
    fn update(&mut self, t: f64, _: f64, _: &[f64], _: &mut [f64]) -> Result<()> {
        self.motion.sample_into(t, &mut self.sample);
        let mut s = self.shared.borrow_mut();
        s.t = t;
        s.position.clear();
        s.position.extend_from_slice(self.sample.position.as_slice());
        s.velocity.clear();
        s.velocity.extend_from_slice(self.sample.velocity.as_slice());
        *self.updates.borrow_mut() += 1;
        Ok(())
    }
}

/// The servo level's reference: the last set point held to first order.
struct Held {
    shared: Rc<RefCell<Setpoint>>,
    dim: usize,
    duration: f64,
}

impl Trajectory for Held {
    fn dim(&self) -> usize {
        self.dim
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn continuity(&self) -> Continuity {
        Continuity::C(0)
    }
    fn sample_into(&self, t: f64, out: &mut Sample) {
        let s = self.shared.borrow();
        for k in 0..self.dim {
            out.position[k] = s.position[k] + s.velocity[k] * (t - s.t);
            out.velocity[k] = s.velocity[k];
            out.acceleration[k] = 0.0;
            out.jerk[k] = 0.0;
        }
    }
}

/// Servo updates, trajectory updates, RMS and largest tracking error, final error.
type Outcome = std::result::Result<(u64, u64, f64, f64, f64), Box<dyn std::error::Error>>;

/// Runs `ticks` servo ticks with the trajectory level every `divisor` ticks; returns (servo
/// updates, trajectory updates, RMS and largest tracking error against the move, final error).
fn run(divisor: u64, ticks: usize) -> Outcome {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let (q0, q1) = ([0.0, 0.3, -0.5, 0.0, 0.4, 0.0], [0.8, -0.2, 0.3, 1.0, -0.5, 1.5]);
    let motion = || {
        TrapezoidMove::new(
            (&q0, &[0.0; 6]),
            (&q1, &[0.0; 6]),
            &[1.0; 6],
            &[2.0; 6],
            Synchronization::Time,
        )
    };
    let shared =
        Rc::new(RefCell::new(Setpoint { t: 0.0, position: q0.to_vec(), velocity: vec![0.0; 6] }));
    let updates = Rc::new(RefCell::new(0u64));
    // Semi-implicit Euler (one ABA per tick) keeps the example quick; at 1143 Hz it is close
    // to RK4 for this arm.
    let mut plant =
        DynamicsSystem::new(model.clone())?.with_integrator(Integrator::SemiImplicitEuler, 1)?;
    plant.set_state(&q0, &[0.0; 6])?;
    let mut hw = Hardware::new(plant)?;
    hw.configure()?;
    hw.activate()?;
    let mut m = ControllerManager::new(hw, 1143.0)?;
    let planner = Planner {
        motion: motion()?,
        shared: shared.clone(),
        sample: Sample::zeros(6),
        updates: updates.clone(),
    };
    let held = Held { shared, dim: 6, duration: 10.0 };
    let servo = JointController::new(
        "servo",
        JointLaw::ComputedTorque,
        JointGains::natural(30.0, 1.0),
        model,
        Box::new(held),
    )?;
    // The trajectory level first, so that a set point due on a tick reaches the servo on it.
    let trajectory = m.load(Box::new(planner), divisor)?;
    let servo = m.load(Box::new(servo), 1)?;
    m.activate(trajectory)?;
    m.activate(servo)?;
    let names: Vec<String> = (1..=6).map(|k| format!("joint{k}/position")).collect();
    let handles =
        names.iter().map(|n| m.hardware().states().handle(n)).collect::<Result<Vec<_>>>()?;
    let truth = motion()?;
    let (mut servo_updates, mut sum, mut worst) = (0u64, 0.0, 0.0f64);
    for k in 0..ticks {
        let report = m.tick()?;
        let want = truth.sample(k as f64 / 1143.0);
        for (j, h) in handles.iter().enumerate() {
            let e = want.position[j] - m.hardware().states().get(*h);
            sum += e * e;
            worst = worst.max(e.abs());
        }
        servo_updates += report.updates as u64;
    }
    let planner_updates = *updates.borrow();
    let last = truth.sample(ticks as f64 / 1143.0);
    let end = handles
        .iter()
        .enumerate()
        .map(|(j, h)| (last.position[j] - m.hardware().states().get(*h)).abs())
        .fold(0.0, f64::max);
    Ok((
        servo_updates - planner_updates,
        planner_updates,
        (sum / (6.0 * ticks as f64)).sqrt(),
        worst,
        end,
    ))
}

fn main() -> std::result::Result<(), Box<dyn std::error::Error>> {
    let (servo, trajectory, rms, worst, end) = run(32, 11_430)?;
    println!(
        "10 s at 1143 Hz: {servo} servo updates, {trajectory} trajectory updates (every 32nd tick, 35.7 Hz)"
    );
    println!(
        "  tracking the move: RMS {rms:.2e} rad, largest {worst:.2e} rad, {end:.2e} rad from the target at the end"
    );
    // The move itself (its first 3 s), with set points every 32nd tick and on every tick.
    let (_, _, rms_held, worst_held, _) = run(32, 3429)?;
    let (_, full, rms_full, worst_full, _) = run(1, 3429)?;
    println!(
        "the first 3 s: set points at 35.7 Hz RMS {rms_held:.2e} rad, largest {worst_held:.2e}; on every tick ({full} updates) RMS {rms_full:.2e} rad, largest {worst_full:.2e}"
    );
    assert_eq!((servo, trajectory), (11_430, 358));
    assert!(end < 1e-3, "{end}");
    assert!(rms_full < rms_held, "the full-rate set points were not better");
    Ok(())
}
