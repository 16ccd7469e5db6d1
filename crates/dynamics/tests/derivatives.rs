//! The analytical derivatives of RNEA, ABA and gravity against central finite differences on
//! seeded random models (chains, trees, free-flyer bases, planar and general-axis joints, the
//! quarter-turn placements of humanoid URDFs), and against each other.
#![allow(missing_docs, clippy::unwrap_used)]

mod common;

use common::{random_models, random_state, structured_models};
use linkwork_description::Model;
use linkwork_dynamics::{
    Data, aba, aba_derivatives, aba_derivatives_with_external_forces, aba_with_external_forces,
    crba, gravity, gravity_derivatives, inverse_mass_matrix, rnea, rnea_derivatives,
    rnea_derivatives_with_external_forces, rnea_with_external_forces,
};
use linkwork_geometry::Force;
use linkwork_geometry::random::Rng;
use linkwork_kinematics::integrate;
use linkwork_testkit::MaxAbs;
use nalgebra::DMatrix;

/// The finite-difference step of every quantity: central differences then err by about
/// `ε² |f'''| + 1e-16 |f| / ε`, some 1e-10 relative here.
const STEP: f64 = 1e-6;

/// `|a − b|_max ≤ tol · max(1, |b|_max)`, NaN-aware (a NaN anywhere fails).
fn relative(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    assert_eq!(a.shape(), b.shape());
    (a - b).max_abs() / b.max_abs().max(1.0)
}

/// Which argument of `f(q, v, x)` is differentiated.
#[derive(Clone, Copy)]
enum Wrt {
    /// The configuration, along the tangent space: `q ⊕ ε e_j`.
    Q,
    V,
    X,
}

/// Central differences of `f(q, v, x)` (len nv) with respect to one argument: nv × nv.
fn numeric(
    model: &Model,
    (q, v, x): (&[f64], &[f64], &[f64]),
    wrt: Wrt,
    mut f: impl FnMut(&[f64], &[f64], &[f64]) -> Vec<f64>,
) -> DMatrix<f64> {
    let nv = model.nv();
    let mut out = DMatrix::zeros(nv, nv);
    let mut shifted = q.to_vec();
    for j in 0..nv {
        let mut at = |sign: f64| -> Vec<f64> {
            let mut e = vec![0.0; nv];
            e[j] = sign * STEP;
            match wrt {
                Wrt::Q => {
                    integrate(model, q, &e, &mut shifted);
                    f(&shifted, v, x)
                }
                Wrt::V => {
                    let v: Vec<f64> = v.iter().zip(&e).map(|(a, b)| a + b).collect();
                    f(q, &v, x)
                }
                Wrt::X => {
                    let x: Vec<f64> = x.iter().zip(&e).map(|(a, b)| a + b).collect();
                    f(q, v, &x)
                }
            }
        };
        let (plus, minus) = (at(1.0), at(-1.0));
        for r in 0..nv {
            out[(r, j)] = (plus[r] - minus[r]) / (2.0 * STEP);
        }
    }
    out
}

fn models() -> Vec<Model> {
    let mut models = random_models();
    models.extend(structured_models());
    models
}

fn random_wrenches(model: &Model, rng: &mut Rng) -> Vec<Force> {
    (0..model.njoints()).map(|i| if i == 0 { Force::zero() } else { rng.force(3.0) }).collect()
}

#[test]
fn rnea_derivatives_are_the_finite_differences_of_rnea() {
    let mut rng = Rng::seed_from_u64(21);
    let mut compared = 0;
    for model in models() {
        let (mut data, mut fd) = (Data::new(&model), Data::new(&model));
        for with_forces in [false, true] {
            let (q, v, a) = random_state(&model, &mut rng);
            let f_ext = random_wrenches(&model, &mut rng);
            let d = if with_forces {
                rnea_derivatives_with_external_forces(&model, &mut data, &q, &v, &a, &f_ext)
            } else {
                rnea_derivatives(&model, &mut data, &q, &v, &a)
            }
            .unwrap();
            let (dq, dv, da) = (d.dtau_dq.clone(), d.dtau_dv.clone(), d.dtau_da.clone());
            let tau = data.tau.clone();
            let mut call = |q: &[f64], v: &[f64], a: &[f64]| -> Vec<f64> {
                let t = if with_forces {
                    rnea_with_external_forces(&model, &mut fd, q, v, a, &f_ext)
                } else {
                    rnea(&model, &mut fd, q, v, a)
                };
                t.unwrap().as_slice().to_vec()
            };
            let exact = call(&q, &v, &a);
            let t = (tau.as_slice(), exact.as_slice());
            assert!(linkwork_testkit::max_diff(t.0, t.1) < 1e-10 * (1.0 + exact.max_abs()));
            let state = (q.as_slice(), v.as_slice(), a.as_slice());
            let errors = [
                relative(&dq, &numeric(&model, state, Wrt::Q, &mut call)),
                relative(&dv, &numeric(&model, state, Wrt::V, &mut call)),
                relative(&da, &numeric(&model, state, Wrt::X, &mut call)),
                relative(&da, crba(&model, &mut fd, &q).unwrap()),
            ];
            assert!(
                errors.iter().all(|e| *e <= 1e-6),
                "{} (f_ext: {with_forces}): relative errors of ∂τ/∂q, ∂τ/∂v, ∂τ/∂a (FD), M (CRBA) \
                 {errors:?}",
                model.name()
            );
            compared += 1;
        }
    }
    assert!(compared >= 40, "{compared} states");
}

#[test]
fn aba_derivatives_are_the_finite_differences_of_aba() {
    let mut rng = Rng::seed_from_u64(22);
    let mut compared = 0;
    for model in models() {
        let (mut data, mut fd) = (Data::new(&model), Data::new(&model));
        for with_forces in [false, true] {
            let (q, v, _) = random_state(&model, &mut rng);
            let tau: Vec<f64> = (0..model.nv()).map(|_| rng.uniform_range(-10.0, 10.0)).collect();
            let f_ext = random_wrenches(&model, &mut rng);
            let d = if with_forces {
                aba_derivatives_with_external_forces(&model, &mut data, &q, &v, &tau, &f_ext)
            } else {
                aba_derivatives(&model, &mut data, &q, &v, &tau)
            }
            .unwrap();
            let (dq, dv, dtau) = (d.ddq_dq.clone(), d.ddq_dv.clone(), d.ddq_dtau.clone());
            let mut call = |q: &[f64], v: &[f64], tau: &[f64]| -> Vec<f64> {
                let a = if with_forces {
                    aba_with_external_forces(&model, &mut fd, q, v, tau, &f_ext)
                } else {
                    aba(&model, &mut fd, q, v, tau)
                };
                a.unwrap().as_slice().to_vec()
            };
            let ddq = call(&q, &v, &tau);
            let e = linkwork_testkit::max_diff(data.ddq.as_slice(), &ddq) / (1.0 + ddq.max_abs());
            assert!(e <= 1e-9, "{}: q̈ differs from ABA by {e}", model.name());
            let state = (q.as_slice(), v.as_slice(), tau.as_slice());
            let errors = [
                relative(&dq, &numeric(&model, state, Wrt::Q, &mut call)),
                relative(&dv, &numeric(&model, state, Wrt::V, &mut call)),
                relative(&dtau, &numeric(&model, state, Wrt::X, &mut call)),
                relative(&dtau, inverse_mass_matrix(&model, &mut fd, &q).unwrap()),
            ];
            assert!(
                errors.iter().all(|e| *e <= 1e-6),
                "{} (f_ext: {with_forces}): relative errors of ∂q̈/∂q, ∂q̈/∂v, ∂q̈/∂τ (FD), M⁻¹ \
                 {errors:?}",
                model.name()
            );
            compared += 1;
        }
    }
    assert!(compared >= 40, "{compared} states");
}

/// `∂q̈/∂q = −M⁻¹ ∂τ/∂q` at `q̈` (and the same for `v`), with RNEA's derivatives and `M⁻¹`
/// computed separately (another `Data`, `M⁻¹` by CRBA and the factorisation).
#[test]
fn forward_and_inverse_derivatives_agree() {
    let mut rng = Rng::seed_from_u64(23);
    let mut compared = 0;
    for model in models() {
        let (mut data, mut other) = (Data::new(&model), Data::new(&model));
        let (q, v, _) = random_state(&model, &mut rng);
        let tau: Vec<f64> = (0..model.nv()).map(|_| rng.uniform_range(-10.0, 10.0)).collect();
        let d = aba_derivatives(&model, &mut data, &q, &v, &tau).unwrap();
        let (dq, dv) = (d.ddq_dq.clone(), d.ddq_dv.clone());
        let ddq = aba(&model, &mut other, &q, &v, &tau).unwrap().as_slice().to_vec();
        let r = rnea_derivatives(&model, &mut other, &q, &v, &ddq).unwrap();
        let (tq, tv) = (r.dtau_dq.clone(), r.dtau_dv.clone());
        let minv = inverse_mass_matrix(&model, &mut other, &q).unwrap().clone();
        let errors = [relative(&dq, &(-&minv * tq)), relative(&dv, &(-&minv * tv))];
        assert!(errors.iter().all(|e| *e <= 1e-9), "{}: {errors:?}", model.name());
        compared += 1;
    }
    assert!(compared >= 20, "{compared} models");
}

#[test]
fn gravity_derivatives_are_the_finite_differences_of_gravity() {
    let mut rng = Rng::seed_from_u64(24);
    let mut compared = 0;
    for model in models() {
        let (mut data, mut fd) = (Data::new(&model), Data::new(&model));
        let (q, _, _) = random_state(&model, &mut rng);
        let dg = gravity_derivatives(&model, &mut data, &q).unwrap().clone();
        let g = gravity(&model, &mut fd, &q).unwrap().clone();
        assert!((&data.gravity_torque - &g).max_abs() <= 1e-12 * (1.0 + g.max_abs()));
        let zeros = vec![0.0; model.nv()];
        let mut call = |q: &[f64], _: &[f64], _: &[f64]| -> Vec<f64> {
            gravity(&model, &mut fd, q).unwrap().as_slice().to_vec()
        };
        let numeric = numeric(&model, (&q, &zeros, &zeros), Wrt::Q, &mut call);
        let e = relative(&dg, &numeric);
        assert!(e <= 1e-6, "{}: relative error of ∂g/∂q {e}", model.name());
        // The same as RNEA's ∂τ/∂q at v = a = 0.
        let r = rnea_derivatives(&model, &mut fd, &q, &zeros, &zeros).unwrap();
        let e = relative(&dg, r.dtau_dq);
        assert!(e <= 1e-12, "{}: ∂g/∂q vs ∂τ/∂q at rest {e}", model.name());
        compared += 1;
    }
    assert!(compared >= 20, "{compared} models");
}
