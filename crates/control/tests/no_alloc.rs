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
    // Every Cartesian method on the PUMA plant, following a line.
    let puma = model;
    let tool = puma.frame_index("tool").unwrap();
    let start = [0.1, 0.2, -0.4, 0.4, 0.6, -0.3];
    let from = puma.frame_pose_at(&start, tool);
    let to = linkwork_geometry::Pose::new(
        from.rotation,
        from.translation + linkwork_geometry::Vector3::new(-0.1, 0.12, -0.05),
    );
    let limits = linkwork_trajectory::CartesianLimits {
        linear_velocity: 0.5,
        linear_acceleration: 2.0,
        angular_velocity: 1.0,
        angular_acceleration: 4.0,
        jerk: None,
    };
    let effort = JointOutput::Effort(JointGains::natural(20.0, 1.0));
    for (method, output) in [
        (CartesianMethod::InverseKinematics, effort),
        (CartesianMethod::ResolvedRate { gain: 10.0, damping: Damping::default() }, effort),
        (
            CartesianMethod::JacobianTranspose {
                stiffness: [4000.0, 4000.0, 4000.0, 2.0, 2.0, 2.0],
                damping: [400.0, 400.0, 400.0, 0.018, 0.018, 0.018],
                joint_damping: 0.005,
            },
            effort,
        ),
        (CartesianMethod::operational_space(20.0, 1.0, 0.1), effort),
    ] {
        let mut plant = DynamicsSystem::new(puma.clone()).unwrap();
        plant.set_state(&start, &[0.0; 6]).unwrap();
        let mut hw = Hardware::new(plant).unwrap();
        hw.configure().unwrap();
        hw.activate().unwrap();
        let mut m = ControllerManager::new(hw, 1000.0).unwrap();
        let line = linkwork_trajectory::CartesianLine::new(&from, &to, &limits).unwrap();
        let c = CartesianController::new("c", puma.clone(), "tool", method, output, Box::new(line))
            .unwrap();
        let id = m.load(Box::new(c), 1).unwrap();
        m.activate(id).unwrap();
        let count = allocations_during(|| {
            for _ in 0..50 {
                m.tick().unwrap();
            }
        });
        assert_eq!(count, 0, "{method:?} → {output:?}");
    }
    // Hybrid force/position control on the plant with a contact.
    let plane = ContactPlane {
        frame: "tool".into(),
        point: from.translation - linkwork_geometry::Vector3::new(0.0, 0.0, 0.001),
        normal: linkwork_geometry::Vector3::z(),
        stiffness: 2e4,
        damping: 100.0,
        friction: 0.3,
        slip_velocity: 1e-3,
    };
    let mut plant = DynamicsSystem::new(puma.clone()).unwrap().with_contact(plane).unwrap();
    plant.set_state(&start, &[0.0; 6]).unwrap();
    let mut hw = Hardware::new(plant).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let mut m = ControllerManager::new(hw, 1000.0).unwrap();
    let gains = HybridGains {
        stiffness: [4000.0, 4000.0, 0.0, 2.0, 2.0, 2.0],
        damping: [400.0, 400.0, 0.0, 0.018, 0.018, 0.018],
        force_p: 0.5,
        force_i: 20.0,
        force_damping: [0.0, 0.0, 200.0, 0.0, 0.0, 0.0],
        joint_damping: 0.005,
    };
    let line = linkwork_trajectory::CartesianLine::new(&from, &to, &limits).unwrap();
    let c = HybridController::new(
        "hybrid",
        puma.clone(),
        "tool",
        "tool",
        linkwork_geometry::Rotation3::identity(),
        [true, true, false, true, true, true],
        gains,
        [0.0, 0.0, -20.0, 0.0, 0.0, 0.0],
        Box::new(line),
    )
    .unwrap();
    let id = m.load(Box::new(c), 1).unwrap();
    m.activate(id).unwrap();
    let fz = m.hardware().states().handle("tool/force.z").unwrap();
    let count = allocations_during(|| {
        for _ in 0..200 {
            m.tick().unwrap();
        }
    });
    assert_eq!(count, 0, "hybrid");
    assert!(m.hardware().states().get(fz) != 0.0, "the tool never touched the plane");
    // Position and velocity outputs on the mock.
    for output in [JointOutput::Position, JointOutput::Velocity { gain: 5.0 }] {
        let mut mock = MockSystem::for_model(&puma).unwrap();
        for (k, q) in start.iter().enumerate() {
            mock.set_joint(k, *q, 0.0).unwrap();
        }
        let mut hw = Hardware::new(mock).unwrap();
        hw.configure().unwrap();
        hw.activate().unwrap();
        let mut m = ControllerManager::new(hw, 1000.0).unwrap();
        let line = linkwork_trajectory::CartesianLine::new(&from, &to, &limits).unwrap();
        let method = CartesianMethod::ResolvedRate { gain: 10.0, damping: Damping::default() };
        let c = CartesianController::new("c", puma.clone(), "tool", method, output, Box::new(line))
            .unwrap();
        let id = m.load(Box::new(c), 1).unwrap();
        m.activate(id).unwrap();
        let count = allocations_during(|| {
            for _ in 0..50 {
                m.tick().unwrap();
            }
        });
        assert_eq!(count, 0, "{output:?}");
    }
    // The self-tuning controller (its first update sizes the regressor buffer: warm up).
    let mut hw = Hardware::new(DynamicsSystem::new(arm2.clone()).unwrap()).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let mut m = ControllerManager::new(hw, 1000.0).unwrap();
    let reference =
        linkwork_trajectory::Sinusoid::new(&[0.3, 0.6], &[0.8, 0.6], &[3.0, 6.0], &[0.0; 2], 1.0)
            .unwrap();
    let base = BaseParameters::of_model(&arm2, JointTerms::default(), 50, 1).unwrap();
    let c = AdaptiveController::new(
        "adaptive",
        JointGains::natural(20.0, 1.0),
        arm2.clone(),
        base,
        Box::new(reference),
        Adaptation::default(),
    )
    .unwrap();
    let id = m.load(Box::new(c), 1).unwrap();
    m.activate(id).unwrap();
    for _ in 0..3 {
        m.tick().unwrap();
    }
    let count = allocations_during(|| {
        for _ in 0..50 {
            m.tick().unwrap();
        }
    });
    assert_eq!(count, 0, "the adaptive controller");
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
    // The architectures of the notes' last part: CMAC and B-spline network (train, predict),
    // a fuzzy rule base, a subsumption step.
    use linkwork_control::cmac::{BSplineNetwork, Cmac, CmacMemory};
    use linkwork_control::fuzzy::{Membership, RuleBase, Variable};
    use linkwork_control::subsumption::{Behaviour, Link, Subsumption};
    let mut dense = Cmac::new(&[0.0, 0.0], &[1.0, 1.0], 32, 4, 2, CmacMemory::Dense, 0.5).unwrap();
    let mut hashed =
        Cmac::new(&[0.0, 0.0], &[1.0, 1.0], 32, 4, 2, CmacMemory::Hashed(512), 0.5).unwrap();
    let mut net = BSplineNetwork::new(&[0.0, 0.0], &[1.0, 1.0], &[8, 8], 3, 2, 0.5).unwrap();
    let near = Variable::new("Front", 0.0, 2.0)
        .unwrap()
        .term("NEAR", Membership::Trapezoid(0.0, 0.0, 0.3, 0.8))
        .unwrap();
    let speed = Variable::new("Speed", 0.0, 1.0)
        .unwrap()
        .term("LOW", Membership::Triangle(0.0, 0.0, 0.5))
        .unwrap()
        .term("HIGH", Membership::Triangle(0.5, 1.0, 1.0))
        .unwrap();
    let mut rules = RuleBase::new("r", vec![near], vec![speed])
        .unwrap()
        .rule("IF Front IS NEAR THEN Speed IS LOW")
        .unwrap()
        .rule("IF Front IS NOT NEAR THEN Speed IS HIGH")
        .unwrap();
    struct Always(f64);
    impl Behaviour<f64, f64> for Always {
        fn name(&self) -> &str {
            "always"
        }
        fn act(&mut self, _: f64, x: &f64) -> Option<f64> {
            (*x > self.0).then_some(*x)
        }
    }
    let mut layers = Subsumption::new(0.0)
        .layer(Box::new(Always(-1.0)), Link::Suppress, 0.0)
        .unwrap()
        .layer(Box::new(Always(0.5)), Link::Suppress, 0.1)
        .unwrap();
    let (mut y, mut speed) = ([0.0; 2], [0.0]);
    let count = allocations_during(|| {
        for k in 0..100 {
            let x = [0.01 * k as f64, 0.5];
            for c in [&mut dense, &mut hashed] {
                c.train(&x, &[1.0, 2.0]).unwrap();
                c.predict(&x, &mut y).unwrap();
            }
            net.train(&x, &[1.0, 2.0]).unwrap();
            net.predict(&x, &mut y).unwrap();
            rules.evaluate(&[x[0] * 2.0], &mut speed).unwrap();
            std::hint::black_box(layers.step(x[0], &x[0]));
        }
    });
    assert_eq!(count, 0, "the architectures");
    struct Halve;
    impl linkwork_control::rcs::Level<f64> for Halve {
        fn name(&self) -> &str {
            "halve"
        }
        fn sense(&mut self, t: f64, world: &mut f64) {
            *world = t;
        }
        fn plan(&mut self, _: f64, _: f64, goal: &[f64], w: &f64, sub: &mut [f64]) -> Result<()> {
            sub[0] = 0.5 * goal[0] + w;
            Ok(())
        }
    }
    let mut rcs = linkwork_control::rcs::Hierarchy::new(0.0, 1e-3, 1)
        .unwrap()
        .level(Box::new(Halve), 10, 1)
        .unwrap()
        .level(Box::new(Halve), 1, 1)
        .unwrap();
    let count = allocations_during(|| {
        for _ in 0..100 {
            std::hint::black_box(rcs.step(&[1.0]).unwrap());
        }
    });
    assert_eq!(count, 0, "the RCS hierarchy");
    assert_eq!(rcs.runs(0), Some(10));
    assert!(y[0] != 0.0 && speed[0] != 0.0);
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
