//! The notes' three methods of control in Cartesian space, and operational-space control, on
//! the PUMA 560 (lecture 9): each brings the tool from one pose to another on the
//! forward-dynamics plant at 1 kHz.
//!
//! - Method I: the Cartesian reference through inverse kinematics into joint space, then
//!   computed torque.
//! - Method II: the error in Cartesian space by forward kinematics, joint rates by the
//!   (singularity-damped) inverse Jacobian inside the cycle, then computed torque.
//! - Method III: a Cartesian spring and damper through the transposed Jacobian (impedance).
//! - Operational space: `Jᵀ Λ (ẍ_d + K_d ė + K_p e − J̇ q̇) + n(q, q̇)`.
//!
//! Checks: all four reach the same pose within 1e-6 m (and rad).
#![allow(clippy::print_stdout)]

use linkwork_control::{
    CartesianController, CartesianMethod, ControllerManager, Damping, DynamicsSystem, Hardware,
    Integrator, JointGains, JointOutput,
};
use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::Pose;
use linkwork_kinematics::ik::task_error;
use linkwork_trajectory::HoldPose;

const START: [f64; 6] = [0.1, 0.2, -0.4, 0.4, 0.6, -0.3];
const GOAL: [f64; 6] = [0.4, 0.45, -0.7, 0.15, 0.9, 0.1];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let tool = model.frame_index("tool")?;
    let goal = model.frame_pose_at(&GOAL, tool);
    let start = model.frame_pose_at(&START, tool);
    println!(
        "PUMA 560 tool from {:.3?} to {:.3?} m ({:.3} m away)",
        start.translation.as_slice(),
        goal.translation.as_slice(),
        (goal.translation - start.translation).norm()
    );
    let mut reached: Vec<Pose> = Vec::new();
    for (label, method, seconds) in [
        ("I   inverse kinematics ", CartesianMethod::InverseKinematics, 1.5),
        (
            "II  resolved rate      ",
            CartesianMethod::ResolvedRate { gain: 10.0, damping: Damping::default() },
            2.5,
        ),
        (
            "III Jacobian transpose ",
            // The wrist's inertias are small (4e-5 kg·m² about joint 6): its rotational damping
            // must stay near 0.02 N·m·s/rad for a 1 kHz loop.
            CartesianMethod::JacobianTranspose {
                stiffness: [4000.0, 4000.0, 4000.0, 2.0, 2.0, 2.0],
                damping: [400.0, 400.0, 400.0, 0.018, 0.018, 0.018],
                joint_damping: 0.005,
            },
            5.0,
        ),
        ("    operational space  ", CartesianMethod::operational_space(20.0, 1.0, 1.0), 1.5),
    ] {
        // Semi-implicit Euler (one ABA per tick) keeps the example quick.
        let mut plant = DynamicsSystem::new(model.clone())?
            .with_integrator(Integrator::SemiImplicitEuler, 1)?;
        plant.set_state(&START, &[0.0; 6])?;
        let mut hw = Hardware::new(plant)?;
        hw.configure()?;
        hw.activate()?;
        let mut m = ControllerManager::new(hw, 1000.0)?;
        let output = JointOutput::Effort(JointGains::natural(20.0, 1.0));
        let c = CartesianController::new(
            "c",
            model.clone(),
            "tool",
            method,
            output,
            Box::new(HoldPose::new(&goal)?),
        )?;
        let id = m.load(Box::new(c), 1)?;
        m.activate(id)?;
        for _ in 0..(seconds * 1000.0) as usize {
            m.tick()?;
        }
        let names: Vec<String> = (1..=6).map(|k| format!("joint{k}/position")).collect();
        let mut q = [0.0; 6];
        for (x, n) in q.iter_mut().zip(&names) {
            *x = m.hardware().states().get(m.hardware().states().handle(n)?);
        }
        let pose = model.frame_pose_at(&q, tool);
        let e = task_error(&pose, &goal, &[true; 6]);
        println!(
            "  method {label}: {:.2e} m, {:.2e} rad from the goal after {seconds} s",
            e.fixed_rows::<3>(0).norm(),
            e.fixed_rows::<3>(3).norm()
        );
        assert!(e.fixed_rows::<3>(0).norm() < 1e-6 && e.fixed_rows::<3>(3).norm() < 1e-6);
        reached.push(pose);
    }
    let spread = reached
        .iter()
        .flat_map(|a| reached.iter().map(move |b| (a.translation - b.translation).norm()))
        .fold(0.0, f64::max);
    println!("largest distance between the four end poses: {spread:.2e} m");
    assert!(spread < 1e-6);
    Ok(())
}
