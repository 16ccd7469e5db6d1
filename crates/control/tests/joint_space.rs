//! Issue 15's acceptance runs of the joint-space laws on `arm2` at 1 kHz, ω_n = 20 rad/s, ζ = 1,
//! following q1 = 0.3 + 0.8 sin πt, q2 = 0.6 + 0.6 sin 2πt for 6 s on the forward-dynamics
//! plant (RK4), with the nominal model and with every plant mass 20 % heavier.
#![allow(missing_docs, clippy::unwrap_used)]

use core::f64::consts::PI;

use linkwork_control::*;
use linkwork_description::urdf::{UrdfOptions, read_urdf_str};
use linkwork_description::{Model, robots};
use linkwork_trajectory::{Sinusoid, Trajectory};

fn reference() -> Sinusoid {
    Sinusoid::new(&[0.3, 0.6], &[0.8, 0.6], &[PI, 2.0 * PI], &[0.0, 0.0], 6.0).unwrap()
}

/// arm2 with every link's mass and inertia scaled by `factor` (the plant of a model error).
fn arm2(factor: f64) -> Model {
    let text = robots::robot("arm2").unwrap().urdf;
    let scaled = text
        .replace(r#"<mass value="2"/>"#, &format!(r#"<mass value="{}"/>"#, 2.0 * factor))
        .replace(
            r#"ixx="0.0004" ixy="0" ixz="0" iyy="0.0418667" iyz="0" izz="0.0418667""#,
            &format!(
                r#"ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}""#,
                0.0004 * factor,
                0.0418667 * factor,
                0.0418667 * factor
            ),
        );
    assert_eq!(scaled.matches("<mass").count(), 2);
    read_urdf_str(&scaled, "arm2.urdf", &UrdfOptions::default()).unwrap().model
}

/// The manager running `controller` at 1 kHz on arm2 with masses × `factor`, started on the
/// reference's initial state.
fn manager(controller: JointController, factor: f64) -> ControllerManager<DynamicsSystem> {
    let start = reference().sample(0.0);
    let mut plant = DynamicsSystem::new(arm2(factor)).unwrap();
    plant.set_state(start.position.as_slice(), start.velocity.as_slice()).unwrap();
    let mut hw = Hardware::new(plant).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let mut m = ControllerManager::new(hw, 1000.0).unwrap();
    let id = m.load(Box::new(controller), 1).unwrap();
    m.activate(id).unwrap();
    m
}

/// RMS and maximum tracking error per joint (rad) of `law` on a plant of masses × `factor`.
fn track(law: JointLaw, gains: JointGains, factor: f64) -> ([f64; 2], [f64; 2]) {
    let r = reference();
    let c = JointController::new("c", law, gains, arm2(1.0), Box::new(reference())).unwrap();
    let mut m = manager(c, factor);
    let handles =
        ["joint1/position", "joint2/position"].map(|n| m.hardware().states().handle(n).unwrap());
    let (mut sum, mut max, mut count) = ([0.0; 2], [0.0f64; 2], 0);
    for k in 0..6000 {
        m.tick().unwrap();
        let want = r.sample(k as f64 * 1e-3);
        for j in 0..2 {
            let e = want.position[j] - m.hardware().states().get(handles[j]);
            sum[j] += e * e;
            max[j] = max[j].max(e.abs());
        }
        count += 1;
    }
    assert_eq!(count, 6000);
    ([(sum[0] / 6000.0).sqrt(), (sum[1] / 6000.0).sqrt()], max)
}

#[test]
fn computed_torque_tracks_within_a_milliradian_and_beats_pd_with_gravity() {
    let g = JointGains::natural(20.0, 1.0);
    let (pd, _) = track(JointLaw::Pd, g, 1.0);
    let (pdg, _) = track(JointLaw::PdGravity, g, 1.0);
    let (ctc, ctc_max) = track(JointLaw::ComputedTorque, g, 1.0);
    eprintln!("RMS (rad): PD {pd:?}, PD+G {pdg:?}, CTC {ctc:?} (max {ctc_max:?})");
    for j in 0..2 {
        assert!(ctc[j] < 1e-3, "CTC joint {j}: {}", ctc[j]);
        assert!(ctc[j] <= 0.1 * pdg[j], "CTC {} vs PD+G {} (joint {j})", ctc[j], pdg[j]);
        assert!(pdg[j] <= 0.6 * pd[j], "PD+G {} vs PD {} (joint {j})", pdg[j], pd[j]);
    }
}

#[test]
fn an_integral_term_recovers_most_of_a_twenty_percent_mass_error() {
    let g = JointGains::natural(20.0, 1.0);
    let (ctc, _) = track(JointLaw::ComputedTorque, g, 1.2);
    let (ctci, _) =
        track(JointLaw::ComputedTorqueIntegral, JointGains::natural_with_integral(20.0), 1.2);
    // The same K_p and K_v without the integral: what the integral itself adds.
    let stiff = JointGains { ki: 0.0, ..JointGains::natural_with_integral(20.0) };
    let (ctc_stiff, _) = track(JointLaw::ComputedTorque, stiff, 1.2);
    eprintln!(
        "RMS (rad) with +20 % mass: CTC {ctc:?}, CTC + I {ctci:?}, CTC with its K_p, K_v {ctc_stiff:?}"
    );
    for j in 0..2 {
        assert!(ctci[j] <= 0.25 * ctc[j], "CTC+I {} vs CTC {} (joint {j})", ctci[j], ctc[j]);
        assert!(ctci[j] <= 0.7 * ctc_stiff[j], "CTC+I {} vs {} (joint {j})", ctci[j], ctc_stiff[j]);
    }
}

/// Path tolerances on the effort-commanding controller: CTC on the nominal plant stays within
/// 1 mrad for the whole run; on the heavier plant it leaves 5 mrad and aborts, naming the joint.
#[test]
fn computed_torque_aborts_when_a_joint_leaves_its_path_tolerance() {
    let run = |factor: f64, tolerance: f64| {
        let tolerances = Tolerances { path: vec![tolerance; 2], ..Tolerances::none(2) };
        let gains = JointGains::natural(20.0, 1.0);
        let r = Box::new(reference());
        let c = JointController::new("ctc", JointLaw::ComputedTorque, gains, arm2(1.0), r)
            .unwrap()
            .with_tolerances(tolerances)
            .unwrap();
        let mut m = manager(c, factor);
        (0..6000).try_for_each(|_| m.tick().map(|_| ()))
    };
    run(1.0, 1e-3).unwrap();
    let e = run(1.2, 5e-3).unwrap_err();
    assert!(matches!(e, Error::Tolerance { phase: "path", .. }), "{e}");
    assert!(e.to_string().starts_with("ctc: joint \"joint"), "{e}");
}

#[test]
fn bad_references_and_gains_are_named() {
    let one = Sinusoid::new(&[0.0], &[1.0], &[1.0], &[0.0], 1.0).unwrap();
    let e = JointController::new(
        "c",
        JointLaw::Pd,
        JointGains::natural(1.0, 1.0),
        arm2(1.0),
        Box::new(one),
    );
    assert_eq!(e.err().unwrap().to_string(), "the reference has 1 values, expected 2");
    let bad = JointGains { kp: f64::NAN, kv: 1.0, ki: 0.0 };
    let e = JointController::new("c", JointLaw::Pd, bad, arm2(1.0), Box::new(reference()));
    assert!(e.err().unwrap().to_string().contains("gain kp"));
}

/// The self-tuning controller on arm2 carrying 1 kg at its tip that its model does not know:
/// plain computed torque stays off, the adaptive one converges; its estimate then predicts the
/// plant's torques.
#[test]
fn adaptive_control_learns_an_unknown_payload() {
    let payload = robots::robot("arm2").unwrap().urdf.replace(
        "</robot>",
        r#"<link name="payload"><inertial><origin xyz="0 0 0"/><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
           <joint name="payload_joint" type="fixed"><parent link="tool"/><child link="payload"/></joint></robot>"#,
    );
    let plant_model =
        read_urdf_str(&payload, "arm2_payload.urdf", &UrdfOptions::default()).unwrap().model;
    let nominal = arm2(1.0);
    let run = |controller: Box<dyn Controller>| -> [f64; 2] {
        let start = reference().sample(0.0);
        let mut plant = DynamicsSystem::new(plant_model.clone()).unwrap();
        plant.set_state(start.position.as_slice(), start.velocity.as_slice()).unwrap();
        let mut hw = Hardware::new(plant).unwrap();
        hw.configure().unwrap();
        hw.activate().unwrap();
        let mut m = ControllerManager::new(hw, 1000.0).unwrap();
        let id = m.load(controller, 1).unwrap();
        m.activate(id).unwrap();
        let handles = ["joint1/position", "joint2/position"]
            .map(|n| m.hardware().states().handle(n).unwrap());
        let (mut sum, mut count) = ([0.0; 2], 0);
        for k in 0..6000 {
            m.tick().unwrap();
            // The last 2 s.
            if k >= 4000 {
                let want = reference().sample(k as f64 * 1e-3);
                for j in 0..2 {
                    sum[j] += (want.position[j] - m.hardware().states().get(handles[j])).powi(2);
                }
                count += 1;
            }
        }
        assert_eq!(count, 2000);
        [(sum[0] / 2000.0).sqrt(), (sum[1] / 2000.0).sqrt()]
    };
    let gains = JointGains::natural(20.0, 1.0);
    let ctc = JointController::new(
        "ctc",
        JointLaw::ComputedTorque,
        gains,
        nominal.clone(),
        Box::new(reference()),
    )
    .unwrap();
    let plain = run(Box::new(ctc));
    let base = BaseParameters::of_model(&nominal, JointTerms::default(), 100, 7).unwrap();
    // The self-tuning controller, run by hand to read its estimate at the end.
    let truth = base.base_values(&base.model_values(&plant_model)).unwrap();
    let nominal_values = base.base_values(&base.model_values(&nominal)).unwrap();
    assert!((&truth - &nominal_values).amax() > 0.1, "the payload changes the base parameters");
    let mut c = AdaptiveController::new(
        "a",
        gains,
        nominal,
        base,
        Box::new(reference()),
        Adaptation::default(),
    )
    .unwrap();
    let start = reference().sample(0.0);
    let mut plant = DynamicsSystem::new(plant_model).unwrap();
    plant.set_state(start.position.as_slice(), start.velocity.as_slice()).unwrap();
    let mut hw = Hardware::new(plant).unwrap();
    hw.configure().unwrap();
    hw.activate().unwrap();
    let mut m = ControllerManager::new(hw, 1000.0).unwrap();
    let names = c.state_interfaces();
    let handles: Vec<Handle> =
        names.iter().map(|n| m.hardware().states().handle(n).unwrap()).collect();
    let effort =
        ["joint1/effort", "joint2/effort"].map(|n| m.hardware().commands().handle(n).unwrap());
    m.hardware_mut().switch_command_modes(&["joint1/effort", "joint2/effort"], &[]).unwrap();
    let mut state = vec![0.0; names.len()];
    let (mut command, mut sum) = ([0.0; 2], [0.0; 2]);
    for k in 0..6000 {
        let t = k as f64 * 1e-3;
        m.hardware_mut().read(t, 1e-3).unwrap();
        for (s, h) in state.iter_mut().zip(&handles) {
            *s = m.hardware().states().get(*h);
        }
        if k == 0 {
            c.on_activate(&state).unwrap();
        }
        c.update(t, 1e-3, &state, &mut command).unwrap();
        if k >= 4000 {
            let want = reference().sample(t);
            for j in 0..2 {
                sum[j] += (want.position[j] - state[2 * j]).powi(2);
            }
        }
        for (h, x) in effort.iter().zip(command) {
            m.hardware_mut().commands_mut().set(*h, x);
        }
        m.hardware_mut().write(t, 1e-3).unwrap();
    }
    let learnt = [(sum[0] / 2000.0).sqrt(), (sum[1] / 2000.0).sqrt()];
    eprintln!(
        "1 kg unknown payload, RMS over the last 2 s (rad): CTC {plain:?}, self-tuning {learnt:?}"
    );
    for j in 0..2 {
        assert!(learnt[j] < 0.1 * plain[j], "joint {j}: {learnt:?} vs {plain:?}");
    }
    let d = (c.estimate() - &truth).amax() / truth.amax();
    eprintln!(
        "estimate within {:.2} % of the plant's base parameters after {} updates",
        100.0 * d,
        c.updates()
    );
    assert!(d < 0.02, "{d}");
}
