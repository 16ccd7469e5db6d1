//! Free motion (no contacts, no damping) against linkwork-dynamics' ABA integrated by RK4 at the
//! same step.

use linkwork_control::{DynamicsSystem, EFFORT, Hardware, Integrator, System};
use linkwork_description::{Model, robots, urdf::UrdfOptions};
use linkwork_dynamics::{Data, kinetic_energy, potential_energy};
use linkwork_sim::RapierSystem;

fn load(name: &str) -> Model {
    robots::load(name, &UrdfOptions::default()).unwrap().model
}

/// Runs `system` for `ticks` at `dt` from its state with zero torque and returns the joint
/// positions and velocities per tick.
fn run<S: System>(system: S, ticks: usize, dt: f64) -> Vec<Vec<f64>> {
    let mut hw = Hardware::new(system).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let names: Vec<String> =
        hw.commands().names().iter().filter(|n| n.ends_with(EFFORT)).cloned().collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    hw.switch_command_modes(&refs, &[]).unwrap();
    let mut out = Vec::new();
    for k in 0..=ticks {
        let t = k as f64 * dt;
        hw.read(t, dt).unwrap();
        out.push(hw.states().values().to_vec());
        if k < ticks {
            hw.write(t, dt).unwrap();
        }
    }
    out
}

fn compare(name: &str, q0: &[f64], iterations: usize) -> (f64, f64) {
    let model = load(name);
    let n = q0.len();
    let zeros = vec![0.0; n];
    // linkwork-dynamics knows no position limits: off in rapier too (the PUMA would reach its
    // own within the second).
    let mut sim = RapierSystem::builder(model.clone())
        .joint_limits(false)
        .solver_iterations(iterations)
        .build()
        .unwrap();
    sim.set_joint_state(q0, &zeros).unwrap();
    let mut plant =
        DynamicsSystem::new(model.clone()).unwrap().with_integrator(Integrator::Rk4, 1).unwrap();
    plant.set_state(q0, &zeros).unwrap();
    let (ticks, dt) = (1000, 1e-3);
    let a = run(sim, ticks, dt);
    let b = run(plant, ticks, dt);
    let mut worst = 0.0f64;
    for k in 0..n {
        let (qa, qb) = (a[ticks][3 * k], b[ticks][3 * k]);
        assert!(qa.is_finite() && qb.is_finite());
        worst = worst.max((qa - qb).abs());
    }
    // Energy of the rapier run, start and end.
    let mut data = Data::new(&model);
    let energy = |s: &[f64], data: &mut Data| {
        let q: Vec<f64> = (0..n).map(|k| s[3 * k]).collect();
        let v: Vec<f64> = (0..n).map(|k| s[3 * k + 1]).collect();
        kinetic_energy(&model, data, &q, &v).unwrap() + potential_energy(&model, data, &q).unwrap()
    };
    let drift = energy(&a[ticks], &mut data) - energy(&a[0], &mut data);
    println!(
        "{name}: max |q_rapier − q_aba| after 1 s = {worst:.3e} rad, energy drift {drift:.3e} J"
    );
    (worst, drift)
}

/// rapier's multibody integrates semi-implicitly, first order in its solver substep
/// (`period / (substeps · solver_iterations)`); measured max |Δq| after 1 s from these starts
/// (sub × it = 1 × 4 / 1 × 16 / 4 × 4): arm2 1.0e-4 / 2.6e-5 / 2.6e-5 rad, the PUMA 3.2e-3 /
/// 7.9e-4 / 7.9e-4 rad; RK4 at 1 kHz is exact by comparison.
#[test]
fn arm2_swings_as_aba_says() {
    let (worst, drift) = compare("arm2", &[-1.2, 0.3], 4);
    assert!(worst < 1e-3, "{worst}");
    assert!(drift.abs() < 1e-2, "{drift}");
}

#[test]
fn puma560_falls_as_aba_says() {
    let (worst, drift) = compare("puma560", &[0.1, 0.6, -2.5, 0.2, 0.4, -0.3], 16);
    assert!(worst < 1e-3, "{worst}");
    assert!(drift.abs() < 0.1, "{drift}");
}

/// Rapier gives every angular multibody coordinate a damping of 0.1 N·m·s/rad unless told
/// otherwise; the simulator zeroes it and sets the URDF's. With `damping="0.1"` in arm2's URDF
/// the energy lost over the second is the damping's work `∫ Σ d q̇² dt` — what rapier's default
/// would have taken from every undamped robot.
#[test]
fn urdf_damping_is_applied_and_rapier_default_is_not() {
    let text = robots::robot("arm2")
        .unwrap()
        .urdf
        .replace(r#"<axis xyz="0 -1 0"/>"#, r#"<axis xyz="0 -1 0"/><dynamics damping="0.1"/>"#);
    let damped =
        linkwork_description::urdf::read_urdf_str(&text, "arm2.urdf", &UrdfOptions::default())
            .unwrap()
            .model;
    assert_eq!(damped.damping(), &[0.1, 0.1]);
    let dt = 1e-3;
    let energy_loss = |model: Model| {
        let mut sim = RapierSystem::builder(model.clone()).solver_iterations(16).build().unwrap();
        sim.set_joint_state(&[-1.2, 0.3], &[0.0, 0.0]).unwrap();
        let states = run(sim, 1000, dt);
        let mut data = Data::new(&model);
        let mut energy = |s: &[f64]| {
            let (q, v) = ([s[0], s[3]], [s[1], s[4]]);
            kinetic_energy(&model, &mut data, &q, &v).unwrap()
                + potential_energy(&model, &mut data, &q).unwrap()
        };
        let loss = energy(&states[0]) - energy(&states[1000]);
        let work: f64 = states
            .windows(2)
            .map(|w| {
                let p = |s: &[f64]| 0.1 * (s[1] * s[1] + s[4] * s[4]);
                0.5 * (p(&w[0]) + p(&w[1])) * dt
            })
            .sum();
        (loss, work)
    };
    let (loss, work) = energy_loss(damped);
    let (undamped_loss, _) = energy_loss(load("arm2"));
    println!(
        "arm2 1 s: energy lost with damping 0.1 = {loss:.4} J (damping work {work:.4} J); \
         without = {undamped_loss:.2e} J"
    );
    assert!(work > 0.1, "{work}");
    assert!((loss - work).abs() < 0.02 * work, "{loss} {work}");
    assert!(undamped_loss.abs() < 0.01 * work, "{undamped_loss}");
}
