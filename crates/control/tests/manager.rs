//! The controller manager on the mock and on the plant: claims, rates, the watchdog's hold,
//! overruns, and no allocation per tick.
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_control::*;
use linkwork_description::{robots, urdf::UrdfOptions};

/// Commands `value` (or a ramp `value · t`) to its interfaces, reading one state.
struct Constant {
    name: &'static str,
    commands: Vec<String>,
    ramp: bool,
    value: f64,
    updates: usize,
    last_period: f64,
}

impl Constant {
    fn boxed(name: &'static str, commands: &[&str], value: f64) -> Box<Self> {
        Box::new(Constant {
            name,
            commands: commands.iter().map(|c| (*c).to_owned()).collect(),
            ramp: false,
            value,
            updates: 0,
            last_period: 0.0,
        })
    }
}

impl Controller for Constant {
    fn name(&self) -> &str {
        self.name
    }
    fn command_interfaces(&self) -> Vec<String> {
        self.commands.clone()
    }
    fn state_interfaces(&self) -> Vec<String> {
        let joint = self.commands[0].split_once('/').unwrap().0;
        vec![format!("{joint}/position")]
    }
    fn update(&mut self, t: f64, period: f64, _state: &[f64], command: &mut [f64]) -> Result<()> {
        self.updates += 1;
        self.last_period = period;
        command.fill(if self.ramp { self.value * t } else { self.value });
        Ok(())
    }
}

fn mock() -> Hardware<MockSystem> {
    let mut hw = Hardware::new(MockSystem::new("mock", &["a", "b"]).unwrap()).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    hw
}

#[test]
fn two_controllers_cannot_claim_one_interface_and_unknown_names_are_named() {
    let mut m = ControllerManager::new(mock(), 1000.0).unwrap();
    let first = m.load(Constant::boxed("first", &["a/position"], 1.0), 1).unwrap();
    let second = m.load(Constant::boxed("second", &["a/position", "b/position"], 2.0), 1).unwrap();
    m.activate(first).unwrap();
    let e = m.activate(second).unwrap_err().to_string();
    assert_eq!(e, "the command interface \"a/position\" is already claimed by \"first\"");
    // After the first lets go, the second may claim.
    m.deactivate(first).unwrap();
    m.activate(second).unwrap();
    let e = m.load(Constant::boxed("bad", &["c/position"], 0.0), 1).err().unwrap().to_string();
    assert!(e.starts_with("mock has no state interface \"c/position\""), "{e}");
    assert!(m.load(Constant::boxed("zero", &["a/effort"], 0.0), 0).is_err());
    assert!(ControllerManager::new(mock(), 0.0).is_err());
}

/// The notes' PUMA: servo at 1143 Hz, the trajectory level every 32nd tick (35.7 Hz), each
/// with its own period; 10 s are 11 430 ticks, and the slow controller ran on ticks 0, 32, …
#[test]
fn controllers_run_at_integer_divisors_of_the_base_rate() {
    let mut m = ControllerManager::new(mock(), 1143.0).unwrap();
    let fast = m.load(Constant::boxed("servo", &["a/position"], 0.1), 1).unwrap();
    let slow = m.load(Constant::boxed("trajectory", &["b/velocity"], 0.2), 32).unwrap();
    m.activate(fast).unwrap();
    m.activate(slow).unwrap();
    let mut updates = 0;
    for _ in 0..11_430 {
        updates += m.tick().unwrap().updates;
    }
    assert_eq!(m.ticks(), 11_430);
    // 11 430 servo updates and ⌈11 430 / 32⌉ = 358 trajectory updates (tick 0 included).
    assert_eq!(updates, 11_430 + 358);
    let s = m.hardware().states();
    assert!((s.get(s.handle("a/position").unwrap()) - 0.1).abs() < 1e-15);
    // b/velocity 0.2 rad/s integrated by the mock: the states read at the last tick follow
    // 11 429 writes.
    assert!((s.get(s.handle("b/position").unwrap()) - 0.2 * 11_429.0 / 1143.0).abs() < 1e-9);
}

/// A controller updated every 100th tick leaves its command stale for 99 ticks: with a
/// watchdog of 10 ticks the manager holds the joint from the 11th tick on, and the fresh update
/// takes over again.
#[test]
fn the_watchdog_holds_stale_commands() {
    let w = Watchdog { stale_ticks: 10, kp: 400.0, kd: 40.0 };
    let (_, mut m) = setup(Some(w));
    let bad = ControllerManager::new(mock(), 1e3).unwrap();
    assert!(bad.with_watchdog(Watchdog { stale_ticks: 0, ..w }).is_err());
    let mut held_ticks = Vec::new();
    for k in 0..300 {
        if m.tick().unwrap().held > 0 {
            held_ticks.push(k);
        }
    }
    // Held on ticks 11..=99, 111..=199, 211..=299.
    assert_eq!(held_ticks.len(), 3 * 89);
    assert_eq!((held_ticks[0], held_ticks[88], held_ticks[89]), (11, 99, 111));
    // Zero torque for 11 ticks lets the arm sag a little; the PD hold keeps it near there,
    // where without the watchdog it falls.
    let (q, _) = m.hardware().system().configuration();
    let held = (q[0] - 0.2).abs().max((q[1] - 0.1).abs());
    // Positive control: without the watchdog the zero torques let the arm fall far.
    let (_, mut free) = setup(None);
    for _ in 0..300 {
        assert_eq!(free.tick().unwrap().held, 0);
    }
    let (q, _) = free.hardware().system().configuration();
    let fell = (q[0] - 0.2).abs().max((q[1] - 0.1).abs());
    assert!(held < 0.3 * fell, "held {held} rad, fell {fell} rad");
}

fn setup(w: Option<Watchdog>) -> (ControllerId, ControllerManager<DynamicsSystem>) {
    let model = robots::load("two_link", &UrdfOptions::default()).unwrap().model;
    let mut hw = Hardware::new(DynamicsSystem::new(model).unwrap()).unwrap();
    hw.system_mut().set_state(&[0.2, 0.1], &[0.0, 0.0]).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let names: Vec<String> = hw.commands().names().to_vec();
    let mut m = ControllerManager::new(hw, 1000.0).unwrap();
    if let Some(w) = w {
        m = m.with_watchdog(w).unwrap();
    }
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let slow = m.load(Constant::boxed("slow", &refs, 0.0), 100).unwrap();
    m.activate(slow).unwrap();
    (slow, m)
}

#[test]
fn overruns_count_the_periods_the_callers_clock_is_behind() {
    let mut m = ControllerManager::new(mock(), 100.0).unwrap();
    m.tick_at(0.0).unwrap();
    m.tick_at(0.0105).unwrap(); // scheduled 0.01: half a period late, not an overrun
    m.tick_at(0.0451).unwrap(); // scheduled 0.02: 2.5 periods late
    assert_eq!(m.overruns(), 2);
    assert!(m.tick_at(f64::NAN).is_err());
}

/// The joint trajectory controller on the mock: follows a quintic with position and velocity
/// commands; an offset beyond the path tolerance aborts during the motion, one beyond the goal
/// tolerance after `goal_time`, naming the joint, the time and the error.
#[test]
fn the_trajectory_controller_follows_and_aborts_with_a_typed_reason() {
    use linkwork_trajectory::PolynomialSegment;
    let run = |offset: f64, tolerances: Tolerances| {
        let hw = MockSystem::new("mock", &["a", "b"]).unwrap().with_position_offset(offset);
        let mut hw = Hardware::new(hw).unwrap();
        hw.configure().unwrap();
        hw.activate().unwrap();
        let mut m = ControllerManager::new(hw, 100.0).unwrap();
        let z = [0.0, 0.0];
        let quintic =
            PolynomialSegment::quintic((&z, &z, &z), (&[1.0, -0.5], &z, &z), 1.0).unwrap();
        let c =
            TrajectoryController::new("jtc", &["a", "b"], Box::new(quintic), tolerances).unwrap();
        let id = m.load(Box::new(c), 1).unwrap();
        m.activate(id).unwrap();
        let mut result = Ok(());
        for _ in 0..150 {
            if let Err(e) = m.tick() {
                result = Err(e);
                break;
            }
        }
        let s = m.hardware().states();
        (result, [s.get(s.handle("a/position").unwrap()), s.get(s.handle("b/position").unwrap())])
    };
    let (ok, end) =
        run(0.0, Tolerances { path: vec![1e-9; 2], goal: vec![1e-9; 2], goal_time: 0.1 });
    ok.unwrap();
    assert!((end[0] - 1.0).abs() < 1e-12 && (end[1] + 0.5).abs() < 1e-12, "{end:?}");
    let (path, _) = run(0.01, Tolerances { path: vec![0.005; 2], ..Tolerances::none(2) });
    let e = path.unwrap_err();
    assert!(matches!(e, Error::Tolerance { phase: "path", ref joint, .. } if joint == "a"), "{e}");
    let text = e.to_string();
    assert!(text.starts_with("jtc: joint \"a\" is"), "{text}");
    let goal = Tolerances { goal: vec![0.005; 2], goal_time: 0.2, ..Tolerances::none(2) };
    let (late, _) = run(0.01, goal);
    match late.unwrap_err() {
        Error::Tolerance { phase: "goal", time, .. } => assert!(time >= 1.2 - 1e-9, "{time}"),
        e => panic!("{e}"),
    }
    assert!(Tolerances { path: vec![-1.0; 2], ..Tolerances::none(2) }.check(2).is_err());
    assert!(Tolerances::none(3).check(2).is_err());
}
