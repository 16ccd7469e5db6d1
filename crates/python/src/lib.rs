#![doc = include_str!("../README.md")]
//!
//! The Rust side of the `linkwork` Python package: the extension module `linkwork._linkwork`,
//! which `python/linkwork/__init__.py` re-exports. Every function checks its arrays' shapes and
//! values and raises a `linkwork` exception rather than panicking.

mod arrays;
mod control;
mod derivatives;
mod dynamics;
mod errors;
mod kinematics;
mod model;
mod planning;
mod trajectory;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _linkwork(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<model::PyData>()?;
    m.add_function(wrap_pyfunction!(model::builtin_robots, m)?)?;
    m.add_function(wrap_pyfunction!(model::_rebuild_model, m)?)?;

    m.add_class::<kinematics::PyReference>()?;
    m.add("WORLD", kinematics::PyReference::WORLD)?;
    m.add("LOCAL", kinematics::PyReference::LOCAL)?;
    m.add("LOCAL_WORLD_ALIGNED", kinematics::PyReference::LOCAL_WORLD_ALIGNED)?;
    m.add_class::<kinematics::PyAnalyticIk>()?;
    m.add_class::<kinematics::PyIkSolver>()?;
    m.add_class::<kinematics::PyIkResult>()?;
    m.add_function(wrap_pyfunction!(kinematics::forward_kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::update_frame_placements, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::frames_forward_kinematics, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::frame_placement, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::compute_frame_placement, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::compute_frame_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::compute_joint_jacobians, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::get_frame_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::get_joint_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::frame_jacobian_time_variation, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::integrate, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::difference, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::frame_placements_batch, m)?)?;

    m.add_function(wrap_pyfunction!(dynamics::rnea, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::aba, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::forward_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::crba, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::compute_minverse, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::nonlinear_effects, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::compute_generalized_gravity, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::compute_coriolis_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::center_of_mass, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::center_of_mass_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::center_of_mass_acceleration, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::jacobian_center_of_mass, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::compute_kinetic_energy, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::compute_potential_energy, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::compute_centroidal_map, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::compute_centroidal_momentum, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::rnea_batch, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::aba_batch, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::crba_batch, m)?)?;
    m.add_function(wrap_pyfunction!(derivatives::compute_rnea_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(derivatives::compute_aba_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(derivatives::compute_generalized_gravity_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(derivatives::compute_forward_kinematics_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(derivatives::get_frame_velocity_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(derivatives::get_frame_acceleration_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(derivatives::center_of_mass_velocity_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(derivatives::compute_centroidal_dynamics_derivatives, m)?)?;

    m.add_class::<trajectory::PyTrajectory>()?;

    m.add_class::<planning::PyBoxWorld>()?;
    m.add_class::<planning::PyRobotWorld>()?;
    m.add_class::<planning::PyPlan>()?;
    m.add_function(wrap_pyfunction!(planning::plan, m)?)?;
    m.add_function(wrap_pyfunction!(planning::path_valid, m)?)?;

    m.add_class::<control::PyRun>()?;
    m.add_function(wrap_pyfunction!(control::track, m)?)?;
    m.add_function(wrap_pyfunction!(control::simulate, m)?)?;
    Ok(())
}
