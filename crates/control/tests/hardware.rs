//! The hardware interface on the mock and on the forward-dynamics plant: lifecycle, interface
//! names, command mode switches, bad commands, and the plant's physics against
//! linkwork-dynamics.
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_control::*;
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_dynamics::{Data, gravity, kinetic_energy, potential_energy};

fn two_link() -> linkwork_description::Model {
    robots::load("two_link", &UrdfOptions::default()).unwrap().model
}

/// A system whose callbacks fail on request, to see the lifecycle's error path.
struct Flaky {
    fail_activate: bool,
    recover: bool,
}

impl System for Flaky {
    fn name(&self) -> &str {
        "flaky"
    }
    fn state_interface_names(&self) -> Vec<String> {
        vec!["j/position".into()]
    }
    fn command_interface_names(&self) -> Vec<String> {
        vec!["j/position".into(), "j/velocity".into(), "j/effort".into()]
    }
    fn on_activate(&mut self) -> Result<()> {
        if self.fail_activate {
            return Err(Error::Invalid { what: "drive".into(), reason: "no power".into() });
        }
        Ok(())
    }
    fn on_error(&mut self) -> Result<()> {
        if self.recover {
            Ok(())
        } else {
            Err(Error::Invalid { what: "x".into(), reason: "y".into() })
        }
    }
    fn read(&mut self, _: f64, _: f64, state: &mut [f64]) -> Result<()> {
        state[0] = 1.0;
        Ok(())
    }
    fn write(&mut self, _: f64, _: f64, _: &[f64], _: &[bool]) -> Result<()> {
        Ok(())
    }
}

#[test]
fn the_lifecycle_refuses_illegal_transitions_and_recovers_through_on_error() {
    let mut hw = Hardware::new(Flaky { fail_activate: false, recover: true }).unwrap();
    assert_eq!(hw.lifecycle_state(), LifecycleState::Unconfigured);
    let e = hw.activate().unwrap_err();
    assert_eq!(e.to_string(), "flaky: cannot activate from the unconfigured state");
    // Reading before configuration is refused; writing needs Active.
    assert!(hw.read(0.0, 1e-3).unwrap_err().to_string().contains("the component is unconfigured"));
    hw.configure().unwrap();
    hw.read(0.0, 1e-3).unwrap();
    assert_eq!(hw.states().values(), &[1.0]);
    assert!(hw.write(0.0, 1e-3).unwrap_err().to_string().contains("the component is inactive"));
    hw.activate().unwrap();
    hw.write(0.0, 1e-3).unwrap();
    hw.deactivate().unwrap();
    hw.cleanup().unwrap();
    hw.shutdown().unwrap();
    assert_eq!(hw.lifecycle_state(), LifecycleState::Finalized);
    assert!(matches!(hw.configure().unwrap_err(), Error::IllegalTransition { .. }));
    // A failing callback goes through on_error: recovered → Unconfigured, else Finalized.
    for (recover, after) in
        [(true, LifecycleState::Unconfigured), (false, LifecycleState::Finalized)]
    {
        let mut hw = Hardware::new(Flaky { fail_activate: true, recover }).unwrap();
        hw.configure().unwrap();
        let e = hw.activate().unwrap_err().to_string();
        assert_eq!(e, "flaky: on_activate failed: invalid drive: no power");
        assert_eq!(hw.lifecycle_state(), after);
    }
}

#[test]
fn command_modes_are_checked_per_joint_and_nan_commands_are_refused() {
    let mut hw = Hardware::new(Flaky { fail_activate: false, recover: true }).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let e = hw.switch_command_modes(&["j/torque"], &[]).unwrap_err().to_string();
    assert_eq!(
        e,
        "flaky has no command interface \"j/torque\" (it has: j/position, j/velocity, j/effort)"
    );
    hw.switch_command_modes(&["j/position", "j/velocity"], &[]).unwrap();
    let e = hw.switch_command_modes(&["j/effort"], &[]).unwrap_err().to_string();
    assert!(e.contains("joint \"j\" cannot take"), "{e}");
    assert!(e.contains("an effort or current command excludes the others"), "{e}");
    let e = hw.switch_command_modes(&["j/position"], &[]).unwrap_err().to_string();
    assert!(e.contains("\"j/position\" is already active"), "{e}");
    let e = hw.switch_command_modes(&[], &["j/effort"]).unwrap_err().to_string();
    assert!(e.contains("\"j/effort\" is not active"), "{e}");
    // A refused switch changed nothing; a stop-and-start in one switch works.
    let p = hw.commands().handle("j/position").unwrap();
    assert!(hw.is_active(p));
    hw.switch_command_modes(&["j/effort"], &["j/position", "j/velocity"]).unwrap();
    assert!(!hw.is_active(p));
    // NaN in an inactive command is ignored; in an active one it is named.
    hw.commands_mut().set(p, f64::NAN);
    hw.write(0.0, 1e-3).unwrap();
    let e = hw.commands().handle("j/effort").unwrap();
    hw.commands_mut().set(e, f64::INFINITY);
    assert_eq!(
        hw.write(0.0, 1e-3).unwrap_err().to_string(),
        "flaky command j/effort is not finite: inf"
    );
}

#[test]
fn the_mock_mirrors_commands_with_an_offset_and_integrates_velocity() {
    let mut hw =
        Hardware::new(MockSystem::new("mock", &["a", "b"]).unwrap().with_position_offset(0.01))
            .unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    hw.switch_command_modes(&["a/position", "b/velocity", "b/effort"], &[]).unwrap_err();
    hw.switch_command_modes(&["a/position", "b/velocity"], &[]).unwrap();
    let (ap, bv) =
        (hw.commands().handle("a/position").unwrap(), hw.commands().handle("b/velocity").unwrap());
    hw.commands_mut().set(ap, 0.5);
    hw.commands_mut().set(bv, 2.0);
    for tick in 0..10 {
        hw.write(tick as f64 * 0.01, 0.01).unwrap();
    }
    hw.read(0.1, 0.01).unwrap();
    let s = |name: &str| hw.states().get(hw.states().handle(name).unwrap());
    assert_eq!(s("a/position"), 0.51);
    assert_eq!(s("a/velocity"), 0.0); // unchanged since the first tick
    assert!((s("b/position") - 0.2).abs() < 1e-12);
    assert_eq!(s("b/velocity"), 2.0);
    assert!(MockSystem::new("m", &["x/y"]).is_err());
}

/// Holding the gravity torque `g(q)` keeps the arm still; zero torque lets it fall with the
/// energy (T + U) conserved by RK4 to 1e-9 J over 2 s, and by semi-implicit Euler to a bounded
/// oscillation; the first tick's velocity is `h·q̈` of ABA.
#[test]
fn the_plant_holds_under_gravity_compensation_and_conserves_energy_falling() {
    let model = two_link();
    let q0 = [0.3, -0.4];
    let g = gravity(&model, &mut Data::new(&model), &q0).unwrap().clone();
    let plant = DynamicsSystem::new(model.clone()).unwrap().with_friction_epsilon(0.0).unwrap();
    let mut hw = Hardware::new(plant).unwrap();
    hw.system_mut().set_state(&q0, &[0.0, 0.0]).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let names: Vec<String> = hw.commands().names().to_vec();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    hw.switch_command_modes(&refs, &[]).unwrap();
    let period = 1e-3;
    for tick in 0..1000 {
        hw.commands_mut().values_mut().copy_from_slice(g.as_slice());
        hw.write(tick as f64 * period, period).unwrap();
    }
    let (q, v) = hw.system().configuration();
    assert!((q[0] - q0[0]).abs() < 1e-9 && (q[1] - q0[1]).abs() < 1e-9, "{q:?}");
    assert!(v.iter().all(|x| x.abs() < 1e-9), "{v:?}");
    // Falling with zero torque, both integrators.
    for (integrator, substeps, tolerance) in
        [(Integrator::Rk4, 1, 1e-9), (Integrator::SemiImplicitEuler, 4, 2e-2)]
    {
        let plant = DynamicsSystem::new(model.clone())
            .unwrap()
            .with_integrator(integrator, substeps)
            .unwrap();
        let mut hw = Hardware::new(plant).unwrap();
        hw.system_mut().set_state(&q0, &[0.0, 0.0]).unwrap();
        hw.configure().unwrap();
        hw.activate().unwrap();
        let mut data = Data::new(&model);
        let energy = |q: &[f64], v: &[f64], data: &mut Data| {
            kinetic_energy(&model, data, q, v).unwrap() + potential_energy(&model, data, q).unwrap()
        };
        let e0 = energy(&q0, &[0.0, 0.0], &mut data);
        let mut worst = 0.0f64;
        for tick in 0..2000 {
            hw.write(tick as f64 * period, period).unwrap();
            let (q, v) = hw.system().configuration();
            worst = worst.max((energy(q, v, &mut data) - e0).abs());
        }
        let (_, v) = hw.system().configuration();
        assert!(v.iter().any(|x| x.abs() > 0.5), "{integrator:?}: the arm should swing: {v:?}");
        assert!(worst < tolerance, "{integrator:?}: energy drift {worst}");
    }
}

#[test]
fn the_plant_refuses_what_it_cannot_simulate() {
    let floating = robots::load("biped", &UrdfOptions::floating()).unwrap().model;
    let e = DynamicsSystem::new(floating).err().unwrap().to_string();
    assert!(e.contains("floating base"), "{e}");
    let plant = DynamicsSystem::new(two_link()).unwrap();
    assert!(plant.with_integrator(Integrator::Rk4, 0).is_err());
    let mut plant = DynamicsSystem::new(two_link()).unwrap();
    let e = plant.set_state(&[0.0], &[0.0, 0.0]).unwrap_err().to_string();
    assert_eq!(e, "positions has 1 values, expected 2");
    let e = plant.set_state(&[0.0, f64::NAN], &[0.0, 0.0]).unwrap_err().to_string();
    assert_eq!(e, "positions[1] is not finite: NaN");
    // A torque beyond f64's reach is the dynamics' typed overflow, not a NaN state.
    let mut hw = Hardware::new(DynamicsSystem::new(two_link()).unwrap()).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let names: Vec<String> = hw.commands().names().to_vec();
    hw.switch_command_modes(&[&names[0]], &[]).unwrap();
    hw.commands_mut().values_mut()[0] = 1e308;
    let e = hw.write(0.0, 1e-3).unwrap_err();
    assert!(matches!(e, Error::Dynamics(_)), "{e}");
}

/// `Instrumented`: positions quantised by the sensor chain (velocity by its estimate), torque
/// commands delayed by the actuator chain, the true state kept; unknown joints named.
#[test]
fn instrumented_systems_measure_through_sensors_and_act_through_actuators() {
    let model = robots::load("arm2", &UrdfOptions::default()).unwrap().model;
    let mut plant = DynamicsSystem::new(model).unwrap();
    plant.set_state(&[0.123_456, 0.5], &[0.0, 0.0]).unwrap();
    let system = Instrumented::new(plant)
        .with_sensor("joint1", SensorChain::new(0, 0.01, 0.0, 1, 0.0).unwrap())
        .unwrap()
        .with_actuator(
            "joint2",
            ActuatorChain::new(3, Drive::Torque, f64::INFINITY, 0.0, 0.0).unwrap(),
        )
        .unwrap();
    let mut hw = Hardware::new(system).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    hw.switch_command_modes(&["joint1/effort", "joint2/effort"], &[]).unwrap();
    let (p1, e2) = (
        hw.states().handle("joint1/position").unwrap(),
        hw.states().handle("joint2/effort").unwrap(),
    );
    let c2 = hw.commands().handle("joint2/effort").unwrap();
    let mut delivered = Vec::new();
    for tick in 0..6 {
        let t = tick as f64 * 1e-3;
        hw.read(t, 1e-3).unwrap();
        let q1 = hw.states().get(p1);
        assert!((q1 / 0.01 - (q1 / 0.01).round()).abs() < 1e-9, "{q1} is not a multiple of 0.01");
        delivered.push(hw.states().get(e2));
        hw.commands_mut().set(c2, 5.0);
        hw.write(t, 1e-3).unwrap();
    }
    // The true position is not quantised; the measured one is within half a step of it.
    let truth = hw.system().true_state()[0];
    assert!((truth - 0.123_456).abs() < 1e-3 && truth != hw.states().get(p1));
    assert!((truth - hw.states().get(p1)).abs() <= 0.005 + 1e-12);
    // The 5 N·m command of tick 0 reaches the plant 3 ticks later (read after tick 3's write).
    assert_eq!(delivered[..4], [0.0, 0.0, 0.0, 0.0], "{delivered:?}");
    assert_eq!(delivered[4], 5.0, "{delivered:?}");
    let plant =
        DynamicsSystem::new(robots::load("arm2", &UrdfOptions::default()).unwrap().model).unwrap();
    let e = Instrumented::new(plant)
        .with_sensor("elbow", SensorChain::new(0, 0.0, 0.0, 1, 0.0).unwrap())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("elbow/position"), "{e}");
}
