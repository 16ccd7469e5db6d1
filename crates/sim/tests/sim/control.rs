//! linkwork-control's controllers on the simulated hardware, unchanged: computed torque on
//! arm2 against the same law on linkwork-control's `DynamicsSystem`; the same seed gives the
//! same run, bit for bit.

use core::f64::consts::PI;

use linkwork_control::{
    ControllerManager, DynamicsSystem, Hardware, Instrumented, JointController, JointGains,
    JointLaw, SensorChain, System,
};
use linkwork_description::{Model, robots, urdf::UrdfOptions};
use linkwork_geometry::Pose;
use linkwork_sim::{Ground, RapierSystem, SceneObject, Shape};
use linkwork_trajectory::{Sinusoid, Trajectory};

fn arm2() -> Model {
    robots::load("arm2", &UrdfOptions::default()).unwrap().model
}

/// The control issue's reference: q1 = 0.3 + 0.8 sin πt, q2 = 0.6 + 0.6 sin 2πt.
fn reference() -> Sinusoid {
    Sinusoid::new(&[0.3, 0.6], &[0.8, 0.6], &[PI, 2.0 * PI], &[0.0, 0.0], 6.0).unwrap()
}

/// RMS tracking error per joint (rad) of computed torque at 1 kHz for `ticks` on `system`.
fn track<S: System>(system: S, ticks: usize) -> [f64; 2] {
    let mut hw = Hardware::new(system).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let mut m = ControllerManager::new(hw, 1000.0).unwrap();
    let gains = JointGains::natural(20.0, 1.0);
    let c =
        JointController::new("ctc", JointLaw::ComputedTorque, gains, arm2(), Box::new(reference()))
            .unwrap();
    let id = m.load(Box::new(c), 1).unwrap();
    m.activate(id).unwrap();
    let handles =
        ["joint1/position", "joint2/position"].map(|n| m.hardware().states().handle(n).unwrap());
    let r = reference();
    let mut sum = [0.0; 2];
    for k in 0..ticks {
        m.tick().unwrap();
        let want = r.sample(k as f64 * 1e-3);
        for j in 0..2 {
            let e = want.position[j] - m.hardware().states().get(handles[j]);
            assert!(e.is_finite());
            sum[j] += e * e;
        }
    }
    sum.map(|s| (s / ticks as f64).sqrt())
}

#[test]
fn computed_torque_tracks_on_rapier_as_on_the_dynamics_plant() {
    let start = reference().sample(0.0);
    let (q0, v0) = (start.position.as_slice(), start.velocity.as_slice());
    let mut plant = DynamicsSystem::new(arm2()).unwrap();
    plant.set_state(q0, v0).unwrap();
    let mut sim = RapierSystem::builder(arm2()).build().unwrap();
    sim.set_joint_state(q0, v0).unwrap();
    let ticks = 6000;
    let on_plant = track(plant, ticks);
    let on_sim = track(sim, ticks);
    println!("computed torque RMS (rad): DynamicsSystem {on_plant:?}, rapier {on_sim:?}");
    for j in 0..2 {
        assert!(on_sim[j] <= 2.0 * on_plant[j], "joint {j}: {} vs {}", on_sim[j], on_plant[j]);
    }
}

/// 10 000 ticks of a noisy-encoder PD servo on arm2 with a box falling beside it, twice: the
/// states, bit for bit.
#[test]
fn the_same_seed_gives_the_same_run_bit_for_bit() {
    let run = |seed: u64| {
        let sim = RapierSystem::builder(arm2())
            .ground(Ground { height: -1.5, ..Ground::default() })
            .object(SceneObject::free(
                "box",
                Shape::Box { size: [0.2, 0.2, 0.2] },
                Pose::translation_xyz(0.5, 0.3, 0.0),
                1.0,
            ))
            .build()
            .unwrap();
        let noisy = |s: u64| SensorChain::new(0, 0.0, 1e-4, s, 0.0).unwrap();
        let system = Instrumented::new(sim)
            .with_sensor("joint1", noisy(seed))
            .unwrap()
            .with_sensor("joint2", noisy(seed + 1))
            .unwrap();
        let mut hw = Hardware::new(system).unwrap();
        hw.configure().unwrap();
        hw.activate().unwrap();
        let mut m = ControllerManager::new(hw, 1000.0).unwrap();
        let c = JointController::new(
            "pd",
            JointLaw::PdGravity,
            JointGains::natural(20.0, 1.0),
            arm2(),
            Box::new(reference()),
        )
        .unwrap();
        let id = m.load(Box::new(c), 1).unwrap();
        m.activate(id).unwrap();
        let mut bits: Vec<u64> = Vec::new();
        for _ in 0..10_000 {
            m.tick().unwrap();
            bits.extend(m.hardware().states().values().iter().map(|x| x.to_bits()));
        }
        let sim = m.hardware().system().inner();
        let p = sim.object_pose("box").unwrap().translation;
        bits.extend(p.iter().map(|x| x.to_bits()));
        (bits, p)
    };
    let (a, pa) = run(7);
    let (b, _) = run(7);
    let (c, _) = run(8);
    assert_eq!(a.len(), 10_000 * 6 + 3);
    assert!(a == b, "two runs with seed 7 differ");
    assert!(a != c, "a different seed must change the run (the noise is live)");
    // The box fell onto the ground (its centre 0.1 m above z = −1.5).
    assert!((pa.z + 1.4).abs() < 5e-3, "{pa:?}");
}
