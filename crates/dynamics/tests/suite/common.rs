//! Shared helpers of the dynamics tests: random models and states, and dense oracles built
//! from the kinematics crate's body Jacobians.
#![allow(dead_code)]

use linkwork_description::{
    Inertial, Joint, JointLimit, JointType, Model, ModelBuilder, Origin, RandomModel, RootJoint,
};
use linkwork_geometry::random::Rng;
use linkwork_geometry::{Inertia, Matrix3, Vector3};
use linkwork_kinematics::{Reference, compute_joint_jacobians, joint_jacobian};
use nalgebra::{DMatrix, DVector, Matrix6xX};

/// Random models: chains and trees, fixed and floating base, revolute and prismatic joints
/// (axis-aligned and general), fixed joints merged.
pub(crate) fn random_models() -> Vec<Model> {
    let mut models = Vec::new();
    for seed in 0..6 {
        models.push(RandomModel::chain(3 + seed as usize, seed).model());
        let tree = RandomModel::tree(4 + 2 * seed as usize, 100 + seed);
        models.push(tree.model());
        // A floating base needs mass of its own: with a massless base, turning the base one way
        // and a base joint the other leaves every body still (a singular M).
        let mut floating = tree.description();
        assert_eq!(floating.links[0].name, "base");
        floating.links[0].inertial = Some(Inertial {
            origin: Origin { xyz: [0.01, -0.02, 0.03], rpy: [0.1, 0.2, 0.3] },
            mass: 3.0,
            inertia: [0.02, 0.001, -0.002, 0.03, 0.0015, 0.025],
        });
        models.push(Model::new(floating, RootJoint::FreeFlyer).unwrap());
    }
    models.push(planar_continuous());
    models
}

/// Random trees and chains whose joint placements are turned into the rotations DH-style and
/// humanoid URDFs use: the identity, quarter and half turns about one or two axes (signed
/// permutations, written as URDF `rpy` so that `cos(π/2)` is the 6e-17 of floating point), and
/// rotations about the joint's own axis; a third of the revolute joints made continuous. CRBA
/// re-frames these joints (`crba.rs`), so they exercise its fast path against the oracle.
pub(crate) fn structured_models() -> Vec<Model> {
    use std::f64::consts::{FRAC_PI_2, PI};
    let mut rng = linkwork_geometry::random::Rng::seed_from_u64(77);
    let mut models = Vec::new();
    for seed in 0..8 {
        let mut d = if seed % 2 == 0 {
            RandomModel::tree(6 + seed as usize, 300 + seed).description()
        } else {
            RandomModel::chain(4 + seed as usize, 300 + seed).description()
        };
        let turns = [0.0, FRAC_PI_2, -FRAC_PI_2, PI];
        for j in &mut d.joints {
            let pick = |rng: &mut linkwork_geometry::random::Rng| {
                turns[(rng.uniform() * 4.0) as usize % 4]
            };
            j.origin.rpy = match (rng.uniform() * 3.0) as usize {
                0 => [pick(&mut rng), pick(&mut rng), pick(&mut rng)],
                1 => {
                    let angle = rng.uniform_range(-3.0, 3.0);
                    j.axis.map(|a| if a.abs() == 1.0 { a * angle } else { 0.0 })
                }
                _ => [0.0; 3],
            };
            if j.joint_type == JointType::Revolute && rng.uniform() < 0.33 {
                j.joint_type = JointType::Continuous;
                j.limit = None;
            }
        }
        let model = Model::new(d.clone(), RootJoint::Fixed).unwrap();
        models.push(model);
        if seed % 4 == 0 {
            d.links[0].inertial = Some(Inertial {
                origin: Origin { xyz: [0.01, -0.02, 0.03], rpy: [0.0, FRAC_PI_2, 0.0] },
                mass: 2.0,
                inertia: [0.02, 0.001, -0.002, 0.03, 0.0015, 0.025],
            });
            models.push(Model::new(d, RootJoint::FreeFlyer).unwrap());
        }
    }
    models
}

/// A planar base joint (normal along a tilted axis), a continuous joint about x, a floating-ish
/// general-axis revolute and a prismatic one: the joint kinds random models do not make.
pub(crate) fn planar_continuous() -> Model {
    let joint = |name: &str, t: JointType, parent: &str, child: &str, axis: [f64; 3]| Joint {
        axis,
        origin: Origin { xyz: [0.1, -0.05, 0.2], rpy: [0.3, -0.2, 0.1] },
        limit: matches!(t, JointType::Revolute | JointType::Prismatic).then_some(JointLimit {
            lower: -1.0,
            upper: 1.0,
            ..JointLimit::UNLIMITED
        }),
        ..Joint::new(name, t, parent, child)
    };
    let mut b = ModelBuilder::new("planar-continuous").link("base");
    b = b.joint(joint("p", JointType::Planar, "base", "l1", [0.2, 0.1, 1.0]));
    b = b.joint(joint("c", JointType::Continuous, "l1", "l2", [1.0, 0.0, 0.0]));
    b = b.joint(joint("r", JointType::Revolute, "l2", "l3", [0.3, -0.4, 0.5]));
    b = b.joint(joint("s", JointType::Prismatic, "l1", "l4", [0.0, 1.0, 0.0]));
    for (k, l) in ["l1", "l2", "l3", "l4"].iter().enumerate() {
        let inertia = Inertia::new(
            1.0 + k as f64,
            Vector3::new(0.05, 0.02 * k as f64, -0.03),
            Matrix3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.025),
        )
        .unwrap();
        b = b.inertia(l, inertia);
    }
    b.build(RootJoint::Fixed).unwrap()
}

/// A random state: q within limits, v ~ U[-2, 2], a ~ U[-5, 5].
pub(crate) fn random_state(model: &Model, rng: &mut Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q = model.random_configuration(rng);
    let v = (0..model.nv()).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
    let a = (0..model.nv()).map(|_| rng.uniform_range(-5.0, 5.0)).collect();
    (q, v, a)
}

/// Each moving body's Jacobian in its joint frame (Pinocchio's LOCAL), `v_i = J_i · v`.
pub(crate) fn body_jacobians(model: &Model, q: &[f64]) -> Vec<DMatrix<f64>> {
    let mut kin = linkwork_kinematics::Data::new(model);
    compute_joint_jacobians(model, &mut kin, q);
    let mut out = Matrix6xX::zeros(model.nv());
    (0..model.njoints())
        .map(|i| {
            if i == 0 {
                return DMatrix::zeros(6, model.nv());
            }
            joint_jacobian(model, &kin, i, Reference::Local, &mut out);
            DMatrix::from_fn(6, model.nv(), |r, c| out[(r, c)])
        })
        .collect()
}

/// `M = Σ J_iᵀ I_i J_i`: the mass matrix as the kinetic-energy quadratic form.
pub(crate) fn mass_matrix_oracle(model: &Model, q: &[f64]) -> DMatrix<f64> {
    let jac = body_jacobians(model, q);
    let mut m = DMatrix::zeros(model.nv(), model.nv());
    for (i, j) in model.joints().iter().enumerate().skip(1) {
        let inertia = j.inertia.matrix();
        let inertia = DMatrix::from_fn(6, 6, |r, c| inertia[(r, c)]);
        m += jac[i].transpose() * inertia * &jac[i];
    }
    m
}

pub(crate) fn dvec(x: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(x)
}
