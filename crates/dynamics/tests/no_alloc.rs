//! The hot paths allocate nothing (counting global allocator), on a floating-base biped and on
//! a fixed-base tree with prismatic joints.
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_description::urdf::UrdfOptions;
use linkwork_description::{RandomModel, robots};
use linkwork_dynamics::*;
use linkwork_geometry::Force;
use linkwork_geometry::random::Rng;
use linkwork_geometry::testing::{CountingAllocator, allocations_during};
use linkwork_kinematics::Reference;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn dynamics_algorithms_allocate_nothing() {
    let models = [
        robots::load("biped", &UrdfOptions::floating()).unwrap().model,
        RandomModel::tree(12, 3).model(),
    ];
    for model in &models {
        let mut data = Data::new(model);
        let q = model.random_configuration(&mut Rng::seed_from_u64(1));
        let v = vec![0.3; model.nv()];
        let a = vec![-0.2; model.nv()];
        let f_ext = vec![Force::zero(); model.njoints()];
        let mut b = vec![1.0; model.nv()];
        let mut frame = FrameDerivatives::new(model);
        // The derivative matrices are sized by their first call: that one allocates (a
        // positive control of the counter), the rest must not.
        let first = allocations_during(|| {
            rnea_derivatives(model, &mut data, &q, &v, &a).unwrap();
            gravity_derivatives(model, &mut data, &q).unwrap();
            aba_derivatives(model, &mut data, &q, &v, &a).unwrap();
        });
        assert!(first >= 6, "{}: the first derivative calls allocated {first} times", model.name());
        let count = allocations_during(|| {
            for _ in 0..10 {
                rnea(model, &mut data, &q, &v, &a).unwrap();
                rnea_with_external_forces(model, &mut data, &q, &v, &a, &f_ext).unwrap();
                nonlinear_effects(model, &mut data, &q, &v).unwrap();
                gravity(model, &mut data, &q).unwrap();
                crba(model, &mut data, &q).unwrap();
                aba(model, &mut data, &q, &v, &a).unwrap();
                aba_with_external_forces(model, &mut data, &q, &v, &a, &f_ext).unwrap();
                forward_dynamics(model, &mut data, &q, &v, &a).unwrap();
                inverse_mass_matrix(model, &mut data, &q).unwrap();
                solve_mass_matrix(model, &data, &mut b).unwrap();
                center_of_mass_acceleration(model, &mut data, &q, &v, &a).unwrap();
                center_of_mass_jacobian(model, &mut data, &q).unwrap();
                coriolis_matrix(model, &mut data, &q, &v).unwrap();
                centroidal_momentum_matrix(model, &mut data, &q).unwrap();
                centroidal_momentum(model, &mut data, &q, &v).unwrap();
                kinetic_energy(model, &mut data, &q, &v).unwrap();
                potential_energy(model, &mut data, &q).unwrap();
                rnea_derivatives(model, &mut data, &q, &v, &a).unwrap();
                rnea_derivatives_with_external_forces(model, &mut data, &q, &v, &a, &f_ext)
                    .unwrap();
                gravity_derivatives(model, &mut data, &q).unwrap();
                aba_derivatives(model, &mut data, &q, &v, &a).unwrap();
                aba_derivatives_with_external_forces(model, &mut data, &q, &v, &a, &f_ext).unwrap();
                forward_kinematics_derivatives(model, &mut data, &q, &v, &a).unwrap();
                for reference in [Reference::Local, Reference::World, Reference::LocalWorldAligned]
                {
                    frame_derivatives(
                        model,
                        &data,
                        model.frames().len() - 1,
                        reference,
                        &mut frame,
                    )
                    .unwrap();
                }
                center_of_mass_velocity_derivatives(model, &mut data, &q, &v).unwrap();
                centroidal_dynamics_derivatives(model, &mut data, &q, &v, &a).unwrap();
            }
        });
        assert_eq!(count, 0, "{}", model.name());
    }
}

/// The batched kernels allocate nothing after `BatchData::new` (batches of a whole chunk, a
/// short rest and both).
#[test]
fn batched_algorithms_allocate_nothing() {
    use linkwork_dynamics::batch::*;
    let model = robots::load("biped", &UrdfOptions::floating()).unwrap().model;
    let mut rng = Rng::seed_from_u64(2);
    for batch in [3, 8, 13] {
        let states: Vec<Vec<f64>> =
            (0..batch).map(|_| model.random_configuration(&mut rng)).collect();
        let q = to_lanes(&states);
        let v = vec![0.3; model.nv() * batch];
        let a = vec![-0.2; model.nv() * batch];
        let mut data = BatchData::new(&model, batch);
        let count = allocations_during(|| {
            rnea_batch(&model, &mut data, &q, &v, &a).unwrap();
            aba_batch(&model, &mut data, &q, &v, &a).unwrap();
            crba_batch(&model, &mut data, &q).unwrap();
            forward_kinematics_batch(&model, &mut data, &q).unwrap();
        });
        assert_eq!(count, 0, "B = {batch}");
    }
}
