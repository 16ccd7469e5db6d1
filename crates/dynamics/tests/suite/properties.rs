//! Cross-checks of the algorithms against each other and against dense oracles on seeded random
//! models (chains and trees, fixed and floating base, revolute and prismatic joints).

use crate::common::{
    body_jacobians, dvec, mass_matrix_oracle, random_models, random_state, structured_models,
};
use linkwork_description::{Model, RandomModel};
use linkwork_dynamics::{
    Data, aba, aba_with_external_forces, center_of_mass, center_of_mass_acceleration,
    center_of_mass_jacobian, center_of_mass_velocity, centroidal_momentum,
    centroidal_momentum_matrix, coriolis_matrix, crba, forward_dynamics, gravity,
    inverse_mass_matrix, kinetic_energy, nonlinear_effects, potential_energy, rnea,
    rnea_with_external_forces, solve_mass_matrix,
};
use linkwork_geometry::random::Rng;
use linkwork_geometry::{Force, Vector3};
use linkwork_testkit::MaxAbs;
use nalgebra::{DMatrix, DVector};

/// Relative closeness: |a − b| < tol · (1 + |b|) (strict, so that a NaN — an infinite
/// difference against an infinite scale — never passes).
fn close(a: &DVector<f64>, b: &DVector<f64>, tol: f64) -> bool {
    (a - b).max_abs() < tol * (1.0 + b.max_abs())
}

#[test]
fn rnea_is_mass_matrix_times_acceleration_plus_nonlinear_effects() {
    let mut rng = Rng::seed_from_u64(1);
    for model in random_models() {
        let mut data = Data::new(&model);
        for _ in 0..5 {
            let (q, v, a) = random_state(&model, &mut rng);
            let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
            let nle = nonlinear_effects(&model, &mut data, &q, &v).unwrap().clone();
            let m = crba(&model, &mut data, &q).unwrap().clone();
            let want = &m * dvec(&a) + &nle;
            assert!(close(&tau, &want, 1e-10), "{}: {tau} vs {want}", model.name());
            let g = gravity(&model, &mut data, &q).unwrap().clone();
            let zero = vec![0.0; model.nv()];
            assert!(close(&g, &rnea(&model, &mut data, &q, &zero, &zero).unwrap().clone(), 1e-12));
        }
    }
}

#[test]
fn mass_matrix_is_the_kinetic_energy_form_and_positive_definite() {
    let mut rng = Rng::seed_from_u64(2);
    for model in random_models() {
        let mut data = Data::new(&model);
        for _ in 0..3 {
            let (q, v, _) = random_state(&model, &mut rng);
            let m = crba(&model, &mut data, &q).unwrap().clone();
            let oracle = mass_matrix_oracle(&model, &q);
            assert!(
                (&m - &oracle).max_abs() < 1e-10 * (1.0 + oracle.max_abs()),
                "{}",
                model.name()
            );
            assert_eq!(m, m.transpose(), "exactly symmetric");
            assert!(m.clone().cholesky().is_some(), "{}: M positive definite", model.name());
            let t = kinetic_energy(&model, &mut data, &q, &v).unwrap();
            let vv = dvec(&v);
            let want = 0.5 * vv.dot(&(&m * &vv));
            assert!((t - want).abs() < 1e-10 * (1.0 + want.abs()));
        }
    }
}

#[test]
fn mass_matrix_of_quarter_turn_and_same_axis_placements() {
    let mut rng = Rng::seed_from_u64(12);
    for model in structured_models() {
        let mut data = Data::new(&model);
        for _ in 0..3 {
            let (q, v, a) = random_state(&model, &mut rng);
            let m = crba(&model, &mut data, &q).unwrap().clone();
            let oracle = mass_matrix_oracle(&model, &q);
            assert!(
                (&m - &oracle).max_abs() < 1e-10 * (1.0 + oracle.max_abs()),
                "{}: crba vs oracle",
                model.name()
            );
            let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
            let nle = nonlinear_effects(&model, &mut data, &q, &v).unwrap().clone();
            assert!(close(&(&m * dvec(&a) + &nle), &tau, 1e-10), "{}", model.name());
            // The composite inertias come back in the joint frames: the subtree's bodies moved
            // there by the world placements.
            let composites: Vec<_> =
                (1..model.njoints()).map(|i| data.composite_inertia(i).matrix()).collect();
            center_of_mass(&model, &mut data, &q).unwrap();
            for i in 1..model.njoints() {
                let to_i = data.joint_in_world[i].inverse();
                let want = model.subtree(i).fold(nalgebra::Matrix6::zeros(), |acc, k| {
                    acc + (to_i * data.joint_in_world[k])
                        .act_inertia(&model.joint(k).inertia)
                        .matrix()
                });
                let got = &composites[i - 1];
                assert!((got - want).max_abs() < 1e-10, "{}: composite {i}", model.name());
            }
        }
    }
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let mut rng = Rng::seed_from_u64(3);
    for model in random_models() {
        let mut data = Data::new(&model);
        for _ in 0..5 {
            let (q, v, a) = random_state(&model, &mut rng);
            let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
            let ddq = aba(&model, &mut data, &q, &v, tau.as_slice()).unwrap().clone();
            assert!(close(&ddq, &dvec(&a), 1e-9), "{}: aba {ddq} vs {a:?}", model.name());
            let ddq2 = forward_dynamics(&model, &mut data, &q, &v, tau.as_slice()).unwrap().clone();
            assert!(close(&ddq2, &dvec(&a), 1e-9), "{}: crba + LTDL", model.name());
        }
    }
}

#[test]
fn inverse_mass_matrix_and_solve() {
    let mut rng = Rng::seed_from_u64(4);
    for model in random_models() {
        let mut data = Data::new(&model);
        let (q, _, a) = random_state(&model, &mut rng);
        let inv = inverse_mass_matrix(&model, &mut data, &q).unwrap().clone();
        let m = data.mass_matrix().clone();
        let n = model.nv();
        assert!((&m * &inv - DMatrix::identity(n, n)).max_abs() < 1e-9, "{}", model.name());
        assert!((&inv - inv.transpose()).max_abs() < 1e-9 * (1.0 + inv.max_abs()));
        let mut x = (&m * dvec(&a)).as_slice().to_vec();
        solve_mass_matrix(&model, &data, &mut x).unwrap();
        assert!(close(&dvec(&x), &dvec(&a), 1e-9));
    }
}

#[test]
fn external_forces_enter_through_the_body_jacobians() {
    let mut rng = Rng::seed_from_u64(5);
    for model in random_models() {
        let mut data = Data::new(&model);
        let (q, v, a) = random_state(&model, &mut rng);
        let f_ext: Vec<Force> = (0..model.njoints()).map(|_| rng.force(3.0)).collect();
        let plain = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
        let with =
            rnea_with_external_forces(&model, &mut data, &q, &v, &a, &f_ext).unwrap().clone();
        let mut want = plain.clone();
        for (i, jac) in body_jacobians(&model, &q).iter().enumerate().skip(1) {
            want -= jac.transpose() * f_ext[i].to_vector6();
        }
        assert!(close(&with, &want, 1e-10), "{}", model.name());
        let ddq =
            aba_with_external_forces(&model, &mut data, &q, &v, with.as_slice(), &f_ext).unwrap();
        assert!(close(ddq, &dvec(&a), 1e-9), "{}", model.name());
    }
}

/// Revolute and prismatic chains and trees only: their q is a vector space, so finite
/// differences of q are plain differences.
fn vector_space_models() -> Vec<Model> {
    (0..4)
        .flat_map(|s| {
            [
                RandomModel::chain(4 + s, 40 + s as u64).model(),
                RandomModel::tree(6 + s, 50 + s as u64).model(),
            ]
        })
        .collect()
}

#[test]
fn gravity_is_the_gradient_of_the_potential_energy() {
    let mut rng = Rng::seed_from_u64(6);
    for model in vector_space_models() {
        let mut data = Data::new(&model);
        let (q, _, _) = random_state(&model, &mut rng);
        let g = gravity(&model, &mut data, &q).unwrap().clone();
        let h = 1e-6;
        for k in 0..model.nv() {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[k] += h;
            qm[k] -= h;
            let d = (potential_energy(&model, &mut data, &qp).unwrap()
                - potential_energy(&model, &mut data, &qm).unwrap())
                / (2.0 * h);
            assert!(
                (d - g[k]).abs() < 1e-6 * (1.0 + g[k].abs()),
                "{} k={k}: {d} vs {}",
                model.name(),
                g[k]
            );
        }
    }
}

#[test]
fn power_balance_along_a_motion() {
    // d/dt (T + U) = q̇ᵀ τ along the motion that τ produces, by central differences of the
    // trajectory q(t ± h) = q ± h q̇ + h²/2 q̈ (+ O(h³)), q̇(t ± h) = q̇ ± h q̈ (+ O(h²)).
    let mut rng = Rng::seed_from_u64(7);
    for model in vector_space_models() {
        let mut data = Data::new(&model);
        let (q, v, _) = random_state(&model, &mut rng);
        let tau: Vec<f64> = (0..model.nv()).map(|_| rng.uniform_range(-3.0, 3.0)).collect();
        let a = aba(&model, &mut data, &q, &v, &tau).unwrap().clone();
        let energy = |data: &mut Data, s: f64| {
            let qs: Vec<f64> = (0..q.len()).map(|k| q[k] + s * v[k] + 0.5 * s * s * a[k]).collect();
            let vs: Vec<f64> = (0..v.len()).map(|k| v[k] + s * a[k]).collect();
            kinetic_energy(&model, data, &qs, &vs).unwrap()
                + potential_energy(&model, data, &qs).unwrap()
        };
        let h = 1e-5;
        // The second-order terms of v(t) do not cancel in T: use a Richardson pair.
        let d1 = (energy(&mut data, h) - energy(&mut data, -h)) / (2.0 * h);
        let d2 = (energy(&mut data, 2.0 * h) - energy(&mut data, -2.0 * h)) / (4.0 * h);
        let rate = (4.0 * d1 - d2) / 3.0;
        let power: f64 = v.iter().zip(&tau).map(|(x, t)| x * t).sum();
        assert!(
            (rate - power).abs() < 1e-6 * (1.0 + power.abs()),
            "{}: {rate} vs {power}",
            model.name()
        );
    }
}

#[test]
fn centre_of_mass_velocity_acceleration_and_jacobian_agree() {
    let mut rng = Rng::seed_from_u64(8);
    for model in vector_space_models() {
        let mut data = Data::new(&model);
        let (q, v, a) = random_state(&model, &mut rng);
        let jac = center_of_mass_jacobian(&model, &mut data, &q).unwrap().clone();
        let c0 = data.com;
        let vc = *center_of_mass_velocity(&model, &mut data, &q, &v).unwrap();
        assert!((jac.clone() * dvec(&v) - vc).norm() < 1e-12 * (1.0 + vc.norm()));
        let ac = *center_of_mass_acceleration(&model, &mut data, &q, &v, &a).unwrap();
        assert!((data.com_velocity - vc).norm() < 1e-14 * (1.0 + vc.norm()));
        let h = 1e-6;
        let at = |data: &mut Data, s: f64| -> (Vector3<f64>, Vector3<f64>) {
            let qs: Vec<f64> = (0..q.len()).map(|k| q[k] + s * v[k] + 0.5 * s * s * a[k]).collect();
            let vs: Vec<f64> = (0..v.len()).map(|k| v[k] + s * a[k]).collect();
            let vc = *center_of_mass_velocity(&model, data, &qs, &vs).unwrap();
            (data.com, vc)
        };
        let ((cp, vp), (cm, vm)) = (at(&mut data, h), at(&mut data, -h));
        assert!(((cp - cm) / (2.0 * h) - vc).norm() < 1e-6 * (1.0 + vc.norm()));
        assert!(((vp - vm) / (2.0 * h) - ac).norm() < 1e-5 * (1.0 + ac.norm()), "{}", model.name());
        assert!((center_of_mass(&model, &mut data, &q).unwrap() - c0).norm() == 0.0);
    }
}

#[test]
fn armature_adds_reflected_rotor_inertia() {
    let mut rng = Rng::seed_from_u64(9);
    let base = RandomModel::tree(7, 77).model();
    // A rotor of 2e-4 kg·m² behind a 50:1 gear on every joint: I_m·η² = 0.5 kg·m².
    let armature = vec![2e-4 * 50.0 * 50.0; base.nv()];
    let model = base.clone().with_armature(&armature).unwrap();
    let (mut d0, mut d1) = (Data::new(&base), Data::new(&model));
    let (q, v, a) = random_state(&model, &mut rng);
    let tau0 = rnea(&base, &mut d0, &q, &v, &a).unwrap().clone();
    let tau1 = rnea(&model, &mut d1, &q, &v, &a).unwrap().clone();
    let want = &tau0 + DVector::from_iterator(a.len(), a.iter().zip(&armature).map(|(x, r)| x * r));
    assert!(close(&tau1, &want, 1e-12));
    let m0 = crba(&base, &mut d0, &q).unwrap().clone();
    let m1 = crba(&model, &mut d1, &q).unwrap().clone();
    assert!((m1 - m0 - DMatrix::from_diagonal(&dvec(&armature))).max_abs() < 1e-12);
    let ddq = aba(&model, &mut d1, &q, &v, tau1.as_slice()).unwrap();
    assert!(close(ddq, &dvec(&a), 1e-9));
}

#[test]
fn coriolis_matrix_makes_mdot_minus_2c_skew_and_gives_the_velocity_terms() {
    let mut rng = Rng::seed_from_u64(10);
    for model in vector_space_models() {
        let mut data = Data::new(&model);
        let (q, v, _) = random_state(&model, &mut rng);
        let c = coriolis_matrix(&model, &mut data, &q, &v).unwrap().clone();
        let nle = nonlinear_effects(&model, &mut data, &q, &v).unwrap().clone();
        let g = gravity(&model, &mut data, &q).unwrap().clone();
        assert!(close(&(&c * dvec(&v)), &(nle - g), 1e-10), "{}", model.name());
        // Ṁ along q̇ = v by central differences.
        let h = 1e-6;
        let shifted = |data: &mut Data, s: f64| {
            let qs: Vec<f64> = q.iter().zip(&v).map(|(x, y)| x + s * y).collect();
            crba(&model, data, &qs).unwrap().clone()
        };
        let m_dot = (shifted(&mut data, h) - shifted(&mut data, -h)) / (2.0 * h);
        let n = &m_dot - &c * 2.0;
        let scale = 1.0 + m_dot.max_abs();
        assert!((&n + n.transpose()).max_abs() < 1e-6 * scale, "{}: Ṁ − 2C not skew", model.name());
    }
}

#[test]
fn centroidal_momentum_is_the_matrix_times_v_and_its_linear_part_is_m_cdot() {
    let mut rng = Rng::seed_from_u64(11);
    for model in random_models() {
        let mut data = Data::new(&model);
        let (q, v, _) = random_state(&model, &mut rng);
        let ag = centroidal_momentum_matrix(&model, &mut data, &q).unwrap().clone();
        let com = data.com;
        let h = centroidal_momentum(&model, &mut data, &q, &v).unwrap().to_vector6();
        assert!((data.com - com).norm() < 1e-14);
        let hv = &ag * dvec(&v);
        assert!(
            (hv - dvec(h.as_slice())).max_abs() < 1e-10 * (1.0 + h.max_abs()),
            "{}",
            model.name()
        );
        let vc = *center_of_mass_velocity(&model, &mut data, &q, &v).unwrap();
        let mass = data.subtree_mass[0];
        assert!((h.fixed_rows::<3>(0) - vc * mass).norm() < 1e-10 * (1.0 + h.norm()));
    }
}

#[test]
fn energy_balance_along_a_short_integration() {
    // Δ(T + U) = ∫ q̇ᵀτ dt along the motion that a constant τ produces, integrated with RK4 on
    // (q, q̇, work) over 0.2 s; the work integral is the fourth state.
    let mut rng = Rng::seed_from_u64(12);
    for model in vector_space_models() {
        let mut data = Data::new(&model);
        let n = model.nv();
        let (q0, v0, _) = random_state(&model, &mut rng);
        let tau: Vec<f64> = (0..n).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
        let energy = |data: &mut Data, q: &[f64], v: &[f64]| {
            kinetic_energy(&model, data, q, v).unwrap() + potential_energy(&model, data, q).unwrap()
        };
        let e0 = energy(&mut data, &q0, &v0);
        let (mut q, mut v, mut work) = (q0.clone(), v0.clone(), 0.0);
        let dt = 1e-3;
        let f = |data: &mut Data, q: &[f64], v: &[f64]| {
            let a = aba(&model, data, q, v, &tau).unwrap().as_slice().to_vec();
            let power: f64 = v.iter().zip(&tau).map(|(x, t)| x * t).sum();
            (a, power)
        };
        let step = |x: &[f64], k: &[f64], h: f64| -> Vec<f64> {
            x.iter().zip(k).map(|(a, b)| a + h * b).collect()
        };
        for _ in 0..200 {
            let (a1, p1) = f(&mut data, &q, &v);
            let (q2, v2) = (step(&q, &v, dt / 2.0), step(&v, &a1, dt / 2.0));
            let (a2, p2) = f(&mut data, &q2, &v2);
            let (q3, v3) = (step(&q, &v2, dt / 2.0), step(&v, &a2, dt / 2.0));
            let (a3, p3) = f(&mut data, &q3, &v3);
            let (q4, v4) = (step(&q, &v3, dt), step(&v, &a3, dt));
            let (a4, p4) = f(&mut data, &q4, &v4);
            for k in 0..n {
                q[k] += dt / 6.0 * (v[k] + 2.0 * v2[k] + 2.0 * v3[k] + v4[k]);
                v[k] += dt / 6.0 * (a1[k] + 2.0 * a2[k] + 2.0 * a3[k] + a4[k]);
            }
            work += dt / 6.0 * (p1 + 2.0 * p2 + 2.0 * p3 + p4);
        }
        let gained = energy(&mut data, &q, &v) - e0;
        assert!(
            (gained - work).abs() < 1e-7 * (1.0 + work.abs() + e0.abs()),
            "{}: ΔE = {gained}, work = {work}",
            model.name()
        );
    }
}
