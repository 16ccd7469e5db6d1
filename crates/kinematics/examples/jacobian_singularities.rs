//! Jacobians and singularities (lecture 4): the PUMA 560's Jacobian in the three references, its
//! rank and dependent joints at the wrist singularity, manipulability and the velocity ellipsoid
//! as the wrist closes, and the notes' workarounds (dropping task rows, the pseudo-inverse, damped
//! least squares).
//!
//! `cargo run -p linkwork-kinematics --example jacobian_singularities`
#![allow(clippy::print_stdout)]

use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_kinematics::jacobian_analysis::{
    Part, damped_least_squares, manipulability, pseudo_inverse, singularity, task_rows,
    velocity_ellipsoid,
};
use linkwork_kinematics::{Data, Reference, compute_frame_jacobian};
use nalgebra::{DMatrix, DVector, Matrix6xX};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let tool = model.frame_index("tool")?;
    let mut data = Data::new(&model);
    let mut j = Matrix6xX::zeros(6);
    let q = [0.3, -0.5, 0.2, 0.4, 0.6, 0.2];
    for reference in [Reference::LocalWorldAligned, Reference::Local, Reference::World] {
        compute_frame_jacobian(&model, &mut data, &q, tool, reference, &mut j);
        println!("{reference:?} Jacobian at q = {q:?}:{:.4}", j);
    }

    println!("closing the wrist (θ5 → 0):");
    for theta5 in [0.6, 0.2, 0.05, 0.0] {
        let mut qk = q;
        qk[4] = theta5;
        compute_frame_jacobian(&model, &mut data, &qk, tool, Reference::LocalWorldAligned, &mut j);
        let m = manipulability(&j);
        let e = velocity_ellipsoid(&j, Part::Rotational);
        let s = singularity(&j, 1e-9);
        println!(
            "  θ5 = {theta5:<4}  w = {:.3e}  σ_min = {:.3e}  rank {}  dependent joints {:?}  rotational ellipsoid radii {:.3?}",
            m.yoshikawa,
            m.min_singular_value,
            s.rank,
            s.dependent.iter().map(|c| c + 1).collect::<Vec<_>>(),
            e.radii
        );
    }
    // At θ5 = 0 joints 4 and 6 are dependent: the rank drops to 5.
    let s = singularity(&j, 1e-9);
    assert_eq!((s.rank, s.dependent.clone()), (5, vec![3, 5]));

    // Workarounds for a desired tool twist at the singular configuration.
    let twist = DVector::from_column_slice(&[0.01, 0.0, 0.02, 0.0, 0.1, 0.0]);
    let dense = DMatrix::from_fn(6, 6, |r, c| j[(r, c)]);
    let pinv = pseudo_inverse(&dense, 1e-9);
    let dls = damped_least_squares(&dense, 0.05);
    let (qd_pinv, qd_dls) = (&pinv * &twist, &dls * &twist);
    println!(
        "pseudo-inverse q̇ = {:.4}   (residual {:.2e})",
        qd_pinv.transpose(),
        (&dense * &qd_pinv - &twist).norm()
    );
    println!(
        "damped LS     q̇ = {:.4}   (residual {:.2e})",
        qd_dls.transpose(),
        (&dense * &qd_dls - &twist).norm()
    );
    // Dropping the task rows the arm cannot serve: position only is still full rank.
    let position = task_rows(&j, &[0, 1, 2]);
    let rank = position.clone().svd(false, false).rank(1e-9);
    println!("position rows only: rank {rank} of 3");
    assert_eq!(rank, 3);
    assert!(qd_dls.norm() <= qd_pinv.norm() + 1e-12);
    Ok(())
}
