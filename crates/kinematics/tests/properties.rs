//! Jacobians against central finite differences of forward kinematics, the notes' column
//! formulas, the time derivative against differences of J, the references related by the adjoint,
//! velocity and acceleration passes against differentiated placements, and no allocation.
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_description::{JointKind, Model, RandomModel, RootJoint, robots, urdf::UrdfOptions};
use linkwork_geometry::random::Rng;
use linkwork_geometry::testing::{CountingAllocator, allocations_during};
use linkwork_geometry::{Motion, Pose, Vector3, se3};
use linkwork_kinematics::*;
use linkwork_testkit::MaxAbs;
use nalgebra::Matrix6xX;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// `q ⊕ v·t`: a configuration moved along the velocity `v` for time `t`, exactly (joint by joint
/// through each kind's exponential), so that finite differences need no integrator.
fn advance(model: &Model, q: &[f64], v: &[f64], t: f64) -> Vec<f64> {
    let mut out = q.to_vec();
    for j in model.joints() {
        let (iq, iv) = (j.idx_q, j.idx_v);
        match j.kind {
            JointKind::Universe => {}
            JointKind::Revolute(_) | JointKind::Prismatic(_) => out[iq] = q[iq] + v[iv] * t,
            JointKind::Continuous(_) => {
                let a = q[iq + 1].atan2(q[iq]) + v[iv] * t;
                out[iq] = a.cos();
                out[iq + 1] = a.sin();
            }
            JointKind::Planar { .. } => {
                // Body-frame velocity [vx, vy, ω]: integrate the planar screw.
                let theta = q[iq + 3].atan2(q[iq + 2]);
                let twist = Motion::new(
                    Vector3::new(v[iv] * t, v[iv + 1] * t, 0.0),
                    Vector3::new(0.0, 0.0, v[iv + 2] * t),
                );
                let x0 = Pose::new(
                    linkwork_geometry::rotation::rot_z(theta),
                    Vector3::new(q[iq], q[iq + 1], 0.0),
                );
                let x1 = x0 * se3::exp(&twist);
                let a = linkwork_geometry::so3::log(&x1.rotation).z;
                out[iq..iq + 4].copy_from_slice(&[
                    x1.translation.x,
                    x1.translation.y,
                    a.cos(),
                    a.sin(),
                ]);
            }
            JointKind::FreeFlyer => {
                let x0 = j.kind.transform(&q[iq..iq + 7]);
                let twist = Motion::new(
                    Vector3::new(v[iv], v[iv + 1], v[iv + 2]) * t,
                    Vector3::new(v[iv + 3], v[iv + 4], v[iv + 5]) * t,
                );
                let x1 = x0 * se3::exp(&twist);
                let quat = linkwork_geometry::quaternion::quaternion_from_rotation(&x1.rotation);
                out[iq..iq + 7].copy_from_slice(&[
                    x1.translation.x,
                    x1.translation.y,
                    x1.translation.z,
                    quat.i,
                    quat.j,
                    quat.k,
                    quat.w,
                ]);
            }
        }
    }
    out
}

fn models() -> Vec<Model> {
    let mut v: Vec<Model> =
        ["puma560", "ur5", "lwr4", "stanford", "scara", "quickshot", "two_link"]
            .iter()
            .map(|n| robots::load(n, &UrdfOptions::default()).unwrap().model)
            .collect();
    v.push(robots::load("biped", &UrdfOptions::floating()).unwrap().model);
    v.push(RandomModel::tree(20, 3).model());
    // Planar and continuous joints, on a free-flyer root.
    let planar = linkwork_description::ModelBuilder::new("planar")
        .link("base")
        .joint(linkwork_description::Joint {
            axis: [0.3, 1.0, 0.2],
            ..linkwork_description::Joint::new(
                "slide",
                linkwork_description::JointType::Planar,
                "base",
                "cart",
            )
        })
        .joint(linkwork_description::Joint {
            axis: [1.0, 0.0, 0.0],
            origin: linkwork_description::Origin { xyz: [0.1, 0.2, 0.3], rpy: [0.1, 0.2, 0.3] },
            ..linkwork_description::Joint::new(
                "wheel",
                linkwork_description::JointType::Continuous,
                "cart",
                "rim",
            )
        })
        .build(RootJoint::FreeFlyer)
        .unwrap();
    v.push(planar);
    v
}

#[test]
fn jacobians_are_finite_differences_of_forward_kinematics() {
    let mut rng = Rng::seed_from_u64(11);
    for model in models() {
        let mut data = Data::new(&model);
        let mut j = Matrix6xX::zeros(model.nv());
        for _ in 0..20 {
            let q = model.random_configuration(&mut rng);
            compute_joint_jacobians(&model, &mut data, &q);
            update_frame_placements(&model, &mut data);
            let frames: Vec<usize> = (0..model.frames().len()).step_by(3).collect();
            for &f in &frames {
                frame_jacobian(&model, &data, f, Reference::LocalWorldAligned, &mut j);
                let x0 = data.frame_in_world[f];
                for k in 0..model.nv() {
                    let mut e = vec![0.0; model.nv()];
                    e[k] = 1.0;
                    let h = 1e-6;
                    let mut d2 = Data::new(&model);
                    forward_kinematics_frames(&model, &mut d2, &advance(&model, &q, &e, h));
                    let xp = d2.frame_in_world[f];
                    forward_kinematics_frames(&model, &mut d2, &advance(&model, &q, &e, -h));
                    let xm = d2.frame_in_world[f];
                    let lin = (xp.translation - xm.translation) / (2.0 * h);
                    // ω from R(+h)·R(−h)ᵀ ≈ exp(2h[ω]×).
                    let omega = linkwork_geometry::so3::log(&(xp.rotation * xm.rotation.inverse()))
                        / (2.0 * h);
                    let col = j.column(k);
                    let err = (Vector3::new(col[0], col[1], col[2]) - lin)
                        .abs()
                        .max()
                        .max((Vector3::new(col[3], col[4], col[5]) - omega).max_abs());
                    assert!(
                        err < 1e-7,
                        "{} frame {} column {k}: {err:e}",
                        model.name(),
                        model.frame(f).name
                    );
                    let _ = x0;
                }
            }
        }
    }
}

#[test]
fn the_notes_column_formulas_hold() {
    // J_v,i = z_{i−1} × (o_n − o_{i−1}) for revolute joints, z_{i−1} for prismatic ones;
    // J_ω,i = z_{i−1} or 0.
    let mut rng = Rng::seed_from_u64(12);
    for name in ["puma560", "stanford", "scara", "pa10_7c"] {
        let model = robots::load(name, &UrdfOptions::default()).unwrap().model;
        let mut data = Data::new(&model);
        let tool = model.frame_index("tool").unwrap();
        let mut j = Matrix6xX::zeros(model.nv());
        for _ in 0..100 {
            let q = model.random_configuration(&mut rng);
            compute_joint_jacobians(&model, &mut data, &q);
            update_frame_placements(&model, &mut data);
            frame_jacobian(&model, &data, tool, Reference::LocalWorldAligned, &mut j);
            let o_n = data.frame_in_world[tool].translation;
            for (i, jm) in model.joints().iter().enumerate().skip(1) {
                let x = data.joint_in_world[i];
                let z = x.rotation.matrix().column(2).into_owned();
                let (lin, ang) = match jm.kind {
                    JointKind::Prismatic(_) => (z, Vector3::zeros()),
                    _ => (z.cross(&(o_n - x.translation)), z),
                };
                let col = j.column(jm.idx_v);
                assert!(
                    (Vector3::new(col[0], col[1], col[2]) - lin).norm() < 1e-13,
                    "{name} joint {i}"
                );
                assert!(
                    (Vector3::new(col[3], col[4], col[5]) - ang).norm() < 1e-13,
                    "{name} joint {i}"
                );
            }
        }
    }
}

#[test]
fn references_are_related_by_the_adjoint_and_the_fast_path_agrees() {
    let mut rng = Rng::seed_from_u64(13);
    for model in models() {
        let mut data = Data::new(&model);
        let (mut w, mut l, mut a, mut fast) = (
            Matrix6xX::zeros(model.nv()),
            Matrix6xX::zeros(model.nv()),
            Matrix6xX::zeros(model.nv()),
            Matrix6xX::zeros(model.nv()),
        );
        for _ in 0..20 {
            let q = model.random_configuration(&mut rng);
            compute_joint_jacobians(&model, &mut data, &q);
            update_frame_placements(&model, &mut data);
            for f in 0..model.frames().len() {
                frame_jacobian(&model, &data, f, Reference::World, &mut w);
                frame_jacobian(&model, &data, f, Reference::Local, &mut l);
                frame_jacobian(&model, &data, f, Reference::LocalWorldAligned, &mut a);
                let x = data.frame_in_world[f];
                // World = Ad_X · Local; LocalWorldAligned = Ad_{[R 0]}-shifted.
                let ad = x.adjoint_matrix();
                assert!((ad * &l - &w).max_abs() < 1e-12, "{}", model.name());
                let aligned = Pose::from_rotation(x.rotation).adjoint_matrix();
                assert!((aligned * &l - &a).max_abs() < 1e-12, "{}", model.name());
                for reference in [Reference::World, Reference::Local, Reference::LocalWorldAligned]
                {
                    let mut d2 = Data::new(&model);
                    compute_frame_jacobian(&model, &mut d2, &q, f, reference, &mut fast);
                    frame_jacobian(&model, &data, f, reference, &mut w);
                    assert!((&fast - &w).max_abs() < 1e-14);
                }
            }
        }
    }
}

#[test]
fn velocities_accelerations_and_jacobian_rates_are_derivatives() {
    let mut rng = Rng::seed_from_u64(14);
    for model in models() {
        let mut data = Data::new(&model);
        let (mut dj, mut j_plus, mut j_minus) = (
            Matrix6xX::zeros(model.nv()),
            Matrix6xX::zeros(model.nv()),
            Matrix6xX::zeros(model.nv()),
        );
        for _ in 0..10 {
            let q = model.random_configuration(&mut rng);
            let v: Vec<f64> = (0..model.nv()).map(|_| rng.uniform_range(-1.0, 1.0)).collect();
            let a: Vec<f64> = (0..model.nv()).map(|_| rng.uniform_range(-1.0, 1.0)).collect();
            forward_kinematics_acceleration(&model, &mut data, &q, &v, &a);
            // v_i = J_i(local) · v for every body.
            let mut jl = Matrix6xX::zeros(model.nv());
            let mut d2 = Data::new(&model);
            compute_joint_jacobians(&model, &mut d2, &q);
            for i in 1..model.njoints() {
                joint_jacobian(&model, &d2, i, Reference::Local, &mut jl);
                let jv = &jl * nalgebra::DVector::from_column_slice(&v);
                assert!((jv - data.velocity[i].to_vector6()).max_abs() < 1e-12, "{}", model.name());
            }
            // J̇ (every reference) against the central difference of J along v.
            compute_joint_jacobians_time_variation(&model, &mut data, &q, &v);
            let h = 1e-6;
            for f in (0..model.frames().len()).step_by(4) {
                for reference in [Reference::World, Reference::Local, Reference::LocalWorldAligned]
                {
                    frame_jacobian_time_variation(&model, &data, f, reference, &mut dj);
                    compute_frame_jacobian(
                        &model,
                        &mut d2,
                        &advance(&model, &q, &v, h),
                        f,
                        reference,
                        &mut j_plus,
                    );
                    compute_frame_jacobian(
                        &model,
                        &mut d2,
                        &advance(&model, &q, &v, -h),
                        f,
                        reference,
                        &mut j_minus,
                    );
                    let fd = (&j_plus - &j_minus) / (2.0 * h);
                    let err = (&dj - fd).max_abs();
                    assert!(
                        err < 1e-6,
                        "{} frame {} {reference:?}: {err:e}",
                        model.name(),
                        model.frame(f).name
                    );
                }
            }
            // The acceleration pass: a_i = J_i·a + J̇_i·v in the body frame (J̇ checked above).
            forward_kinematics_acceleration(&model, &mut data, &q, &v, &a);
            let accelerations = data.acceleration.clone();
            compute_joint_jacobians_time_variation(&model, &mut data, &q, &v);
            for (i, acc) in accelerations.iter().enumerate().skip(1) {
                let f = model
                    .frames()
                    .iter()
                    .position(|fr| {
                        fr.parent_joint == i && fr.kind == linkwork_description::FrameKind::Joint
                    })
                    .unwrap();
                frame_jacobian(&model, &data, f, Reference::Local, &mut jl);
                frame_jacobian_time_variation(&model, &data, f, Reference::Local, &mut dj);
                let want = &jl * nalgebra::DVector::from_column_slice(&a)
                    + &dj * nalgebra::DVector::from_column_slice(&v);
                assert!((want - acc.to_vector6()).max_abs() < 1e-12, "{} joint {i}", model.name());
            }
        }
    }
}

#[test]
fn forward_kinematics_and_jacobians_allocate_nothing() {
    let model = robots::load("biped", &UrdfOptions::floating()).unwrap().model;
    let mut data = Data::new(&model);
    let q = model.random_configuration(&mut Rng::seed_from_u64(1));
    let v = vec![0.3; model.nv()];
    let mut j = Matrix6xX::zeros(model.nv());
    let sole = model.frame_index("l_sole").unwrap();
    let count = allocations_during(|| {
        for _ in 0..10 {
            forward_kinematics_frames(&model, &mut data, &q);
            forward_kinematics_acceleration(&model, &mut data, &q, &v, &v);
            compute_joint_jacobians(&model, &mut data, &q);
            frame_jacobian(&model, &data, sole, Reference::Local, &mut j);
            compute_frame_jacobian(
                &model,
                &mut data,
                &q,
                sole,
                Reference::LocalWorldAligned,
                &mut j,
            );
            compute_joint_jacobians_time_variation(&model, &mut data, &q, &v);
            frame_jacobian_time_variation(&model, &data, sole, Reference::World, &mut j);
            std::hint::black_box(frame_pose(&model, &data, sole));
        }
    });
    assert_eq!(count, 0);
}
