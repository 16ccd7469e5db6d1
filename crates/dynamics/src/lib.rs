#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
// The recursions index several joint-indexed buffers by the same joint index, and multiply
// 96-byte poses by reference so that the hot loops do not copy them.
#![allow(clippy::needless_range_loop, clippy::op_ref)]

mod aba;
pub mod batch;
mod com;
mod coriolis;
mod crba;
mod data;
mod derivatives;
mod error;
mod factorization;
mod friction;
mod inertia;
mod joint;
mod kinematics_derivatives;
pub mod lagrange;
mod reframe;
mod regressor;
mod rnea;

pub use aba::{aba, aba_with_external_forces};
pub use com::{
    center_of_mass, center_of_mass_acceleration, center_of_mass_jacobian, center_of_mass_velocity,
    kinetic_energy, potential_energy,
};
pub use coriolis::{centroidal_momentum, centroidal_momentum_matrix, coriolis_matrix};
pub use crba::crba;
pub use data::Data;
pub use derivatives::{
    AbaDerivatives, RneaDerivatives, aba_derivatives, aba_derivatives_with_external_forces,
    gravity_derivatives, rnea_derivatives, rnea_derivatives_with_external_forces,
};
pub use error::{Error, Result, ensure_finite};
pub use factorization::{forward_dynamics, inverse_mass_matrix, solve_mass_matrix};
pub use friction::joint_friction;
pub use kinematics_derivatives::{
    CentroidalDerivatives, FrameDerivatives, center_of_mass_velocity_derivatives,
    centroidal_dynamics_derivatives, forward_kinematics_derivatives, frame_derivatives,
};
pub use regressor::{
    PARAMETERS_PER_BODY, dynamic_parameters, joint_torque_regressor, model_parameters,
};
pub use rnea::{gravity, nonlinear_effects, rnea, rnea_with_external_forces};
