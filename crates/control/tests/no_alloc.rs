//! `read` and `write` allocate nothing, on the mock and on the plant (counting allocator, with a
//! positive control).
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_control::*;
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::testing::{CountingAllocator, allocations_during};

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn run<S: System>(hw: &mut Hardware<S>, start: &[&str]) -> usize {
    hw.configure().unwrap();
    hw.activate().unwrap();
    hw.switch_command_modes(start, &[]).unwrap();
    let h = hw.commands().handle(start[0]).unwrap();
    allocations_during(|| {
        for tick in 0..100 {
            let t = tick as f64 * 1e-3;
            hw.read(t, 1e-3).unwrap();
            hw.commands_mut().set(h, 0.1);
            hw.write(t, 1e-3).unwrap();
        }
    })
}

#[test]
fn read_and_write_allocate_nothing() {
    let model = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
    let mut mock = Hardware::new(MockSystem::for_model(&model).unwrap()).unwrap();
    assert_eq!(run(&mut mock, &["joint1/position", "joint2/velocity"]), 0);
    for integrator in [Integrator::Rk4, Integrator::SemiImplicitEuler] {
        let plant =
            DynamicsSystem::new(model.clone()).unwrap().with_integrator(integrator, 3).unwrap();
        let mut plant = Hardware::new(plant).unwrap();
        assert_eq!(run(&mut plant, &["joint1/effort", "joint2/effort"]), 0);
    }
    // The manager's tick: read, a controller's update, the watchdog, write.
    let mut hw = Hardware::new(MockSystem::for_model(&model).unwrap()).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let w = Watchdog { stale_ticks: 3, kp: 10.0, kd: 1.0 };
    let mut m = ControllerManager::new(hw, 1000.0).unwrap().with_watchdog(w).unwrap();
    let id = m.load(Box::new(Hold(vec![0.0; 2])), 5).unwrap();
    m.activate(id).unwrap();
    let count = allocations_during(|| {
        for _ in 0..100 {
            m.tick().unwrap();
        }
    });
    assert_eq!(count, 0);
    assert!(m.ticks() == 100);
    // Every joint-space law in the loop on the plant.
    let arm2 = robots::load("arm2", &UrdfOptions::default()).unwrap().model;
    for law in [
        JointLaw::Pd,
        JointLaw::PdGravity,
        JointLaw::PidGravity,
        JointLaw::ComputedTorque,
        JointLaw::ComputedTorqueIntegral,
    ] {
        let mut hw = Hardware::new(DynamicsSystem::new(arm2.clone()).unwrap()).unwrap();
        hw.configure().unwrap();
        hw.activate().unwrap();
        let mut m = ControllerManager::new(hw, 1000.0).unwrap();
        let reference = linkwork_trajectory::Sinusoid::new(
            &[0.3, 0.6],
            &[0.8, 0.6],
            &[3.0, 6.0],
            &[0.0; 2],
            1.0,
        )
        .unwrap();
        let gains = JointGains::natural_with_integral(20.0);
        let c = JointController::new("c", law, gains, arm2.clone(), Box::new(reference)).unwrap();
        let id = m.load(Box::new(c), 1).unwrap();
        m.activate(id).unwrap();
        let count = allocations_during(|| {
            for _ in 0..50 {
                m.tick().unwrap();
            }
        });
        assert_eq!(count, 0, "{law:?}");
    }
    // The sensor and actuator models.
    let mut chain = SensorChain::new(5, 1e-3, 1e-3, 3, 0.01).unwrap();
    let mut encoder = IncrementalEncoder::new(1000, true, 10.0, 16).unwrap();
    let servo = Drive::PdServo { kp: 100.0, kd: 10.0 };
    let mut actuator = ActuatorChain::new(4, servo, 50.0, 0.1, 0.2).unwrap();
    let count = allocations_during(|| {
        for k in 0..100 {
            let x = 0.01 * k as f64;
            std::hint::black_box(chain.measure(x, 1e-3));
            std::hint::black_box(encoder.decode(encoder.counter(x)));
            std::hint::black_box(actuator.torque(0.3, x, 0.1, 1e-3));
        }
    });
    assert_eq!(count, 0);
    // Positive control: the counter sees an allocation.
    assert!(allocations_during(|| drop(std::hint::black_box(vec![1u8; 8]))) > 0);
}

/// Commands its two joints to the positions it read at activation.
struct Hold(Vec<f64>);

impl Controller for Hold {
    fn name(&self) -> &str {
        "hold"
    }
    fn command_interfaces(&self) -> Vec<String> {
        vec!["joint1/position".into(), "joint2/position".into()]
    }
    fn state_interfaces(&self) -> Vec<String> {
        self.command_interfaces()
    }
    fn on_activate(&mut self, state: &[f64]) -> Result<()> {
        self.0.copy_from_slice(state);
        Ok(())
    }
    fn update(&mut self, _: f64, _: f64, _: &[f64], command: &mut [f64]) -> Result<()> {
        command.copy_from_slice(&self.0);
        Ok(())
    }
}
