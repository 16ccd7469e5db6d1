//! The analytical derivatives of RNEA, ABA and gravity against central finite differences on
//! seeded random models (chains, trees, free-flyer bases, planar and general-axis joints, the
//! quarter-turn placements of humanoid URDFs), and against each other.

use crate::common::{random_models, random_state, structured_models};
use core::ops::AddAssign;
use linkwork_description::Model;
use linkwork_dynamics::{
    Data, aba, aba_derivatives, aba_derivatives_with_external_forces, aba_with_external_forces,
    crba, gravity, gravity_derivatives, inverse_mass_matrix, rnea, rnea_derivatives,
    rnea_derivatives_with_external_forces, rnea_with_external_forces,
};
use linkwork_dynamics::{
    FrameDerivatives, center_of_mass_jacobian, center_of_mass_velocity,
    center_of_mass_velocity_derivatives, centroidal_dynamics_derivatives, centroidal_momentum,
    centroidal_momentum_matrix, forward_kinematics_derivatives, frame_derivatives,
};
use linkwork_geometry::Force;
use linkwork_geometry::random::Rng;
use linkwork_geometry::{Pose, Vector3};
use linkwork_kinematics::{Reference, integrate};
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

/// Central differences of `f(q, v, x)` (any length m) with respect to one argument: m × nv.
fn numeric(
    model: &Model,
    (q, v, x): (&[f64], &[f64], &[f64]),
    wrt: Wrt,
    mut f: impl FnMut(&[f64], &[f64], &[f64]) -> Vec<f64>,
) -> DMatrix<f64> {
    let nv = model.nv();
    let mut out = DMatrix::zeros(f(q, v, x).len(), nv);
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
        for r in 0..out.nrows() {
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

/// Spatial velocity and acceleration of `frame` (body velocity, `[v; ω]`; acceleration without
/// gravity) from the kinematics crate's recursion, in `reference` (LWA: world axes at the
/// frame's origin), as 12 numbers.
fn frame_motion(
    model: &Model,
    data: &mut linkwork_kinematics::Data,
    frame: usize,
    reference: Reference,
    (q, v, a): (&[f64], &[f64], &[f64]),
) -> Vec<f64> {
    linkwork_kinematics::forward_kinematics_acceleration(model, data, q, v, a);
    let f = model.frame(frame);
    let x_wf = data.joint_in_world[f.parent_joint] * f.placement;
    let local = [
        f.placement.inv_act_motion(&data.velocity[f.parent_joint]),
        f.placement.inv_act_motion(&data.acceleration[f.parent_joint]),
    ];
    let turn = Pose::from_rotation(x_wf.rotation);
    local
        .iter()
        .flat_map(|m| {
            let m = match reference {
                Reference::Local => *m,
                Reference::World => x_wf.act_motion(m),
                Reference::LocalWorldAligned => turn.act_motion(m),
            };
            m.to_vector6().as_slice().to_vec()
        })
        .collect()
}

/// The frame derivatives against central differences of the kinematics crate's frame velocity
/// and acceleration: exact in LOCAL and WORLD; in LOCAL_WORLD_ALIGNED (Pinocchio's convention,
/// the world derivatives moved to the frame's origin held fixed) adding `[ω]× J_linear` and
/// `[α]× J_linear` to the linear rows of `∂v/∂q` and `∂a/∂q` gives the differences of the
/// aligned motion of the moving origin. Frames: the last of each model and one in the middle.
#[test]
fn frame_derivatives_are_the_finite_differences_of_the_frame_motion() {
    let mut rng = Rng::seed_from_u64(25);
    let mut compared = 0;
    for model in models() {
        let mut data = Data::new(&model);
        let mut kin = linkwork_kinematics::Data::new(&model);
        let mut out = FrameDerivatives::new(&model);
        let (q, v, a) = random_state(&model, &mut rng);
        let state = (q.as_slice(), v.as_slice(), a.as_slice());
        forward_kinematics_derivatives(&model, &mut data, &q, &v, &a).unwrap();
        let nframes = model.frames().len();
        for frame in [nframes - 1, nframes / 2] {
            for reference in [Reference::Local, Reference::World, Reference::LocalWorldAligned] {
                frame_derivatives(&model, &data, frame, reference, &mut out).unwrap();
                let mut call = |q: &[f64], v: &[f64], a: &[f64]| {
                    frame_motion(&model, &mut kin, frame, reference, (q, v, a))
                };
                let [dq, dv, da] =
                    [Wrt::Q, Wrt::V, Wrt::X].map(|w| numeric(&model, state, w, &mut call));
                let top = |m: &DMatrix<f64>| m.rows(0, 6).clone_owned();
                let bottom = |m: &DMatrix<f64>| m.rows(6, 6).clone_owned();
                let mut dv_dq = DMatrix::from_column_slice(6, model.nv(), out.dv_dq.as_slice());
                let mut da_dq = DMatrix::from_column_slice(6, model.nv(), out.da_dq.as_slice());
                if reference == Reference::LocalWorldAligned {
                    // The origin moves with q: ∂(ω × p)/∂q adds ω × ∂p/∂q (∂p/∂q = J_linear).
                    let m = frame_motion(&model, &mut kin, frame, reference, state);
                    let (w, dw) =
                        (Vector3::new(m[3], m[4], m[5]), Vector3::new(m[9], m[10], m[11]));
                    for c in 0..model.nv() {
                        let jl = out.dv_dv.fixed_view::<3, 1>(0, c).into_owned();
                        dv_dq.fixed_view_mut::<3, 1>(0, c).add_assign(&w.cross(&jl));
                        da_dq.fixed_view_mut::<3, 1>(0, c).add_assign(&dw.cross(&jl));
                    }
                }
                let got = |m: &nalgebra::Matrix6xX<f64>| {
                    DMatrix::from_column_slice(6, model.nv(), m.as_slice())
                };
                let errors = [
                    relative(&dv_dq, &top(&dq)),
                    relative(&da_dq, &bottom(&dq)),
                    relative(&got(&out.dv_dv), &top(&dv)),
                    relative(&got(&out.da_dv), &bottom(&dv)),
                    relative(&got(&out.da_da), &bottom(&da)),
                    relative(&DMatrix::zeros(6, model.nv()), &top(&da)),
                ];
                assert!(
                    errors.iter().all(|e| *e <= 1e-6),
                    "{} frame {frame} {reference:?}: ∂v/∂q, ∂a/∂q, ∂v/∂v, ∂a/∂v, ∂a/∂a, ∂v/∂a \
                     {errors:?}",
                    model.name()
                );
                compared += 1;
            }
        }
    }
    assert!(compared >= 120, "{compared} frames");
}

/// `∂ċ/∂q` and the centroidal derivatives against central differences: `ċ` of
/// `center_of_mass_velocity`, `h_G` of `centroidal_momentum`, and `ḣ_G` (checked first against
/// the time difference of `h_G` along `q ⊕ t v`, `v + t a`), with `∂ḣ/∂a` and `∂ċ/∂v` also equal
/// to `A_G` and `J_com`.
#[test]
fn centroidal_derivatives_are_the_finite_differences_of_the_momentum() {
    let mut rng = Rng::seed_from_u64(26);
    let mut compared = 0;
    for model in models() {
        let (mut data, mut fd) = (Data::new(&model), Data::new(&model));
        let (q, v, a) = random_state(&model, &mut rng);
        let state = (q.as_slice(), v.as_slice(), a.as_slice());
        let to =
            |m: &nalgebra::Matrix6xX<f64>| DMatrix::from_column_slice(6, model.nv(), m.as_slice());
        let dvcom = center_of_mass_velocity_derivatives(&model, &mut data, &q, &v).unwrap();
        let dvcom = DMatrix::from_column_slice(3, model.nv(), dvcom.as_slice());
        let mut vcom = |q: &[f64], v: &[f64], _: &[f64]| {
            center_of_mass_velocity(&model, &mut fd, q, v).unwrap().as_slice().to_vec()
        };
        let e = relative(&dvcom, &numeric(&model, state, Wrt::Q, &mut vcom));
        assert!(e <= 1e-6, "{}: ∂ċ/∂q {e}", model.name());
        let dvcom_dv = numeric(&model, state, Wrt::V, &mut vcom);
        let jcom = center_of_mass_jacobian(&model, &mut fd, &q).unwrap();
        let jcom = DMatrix::from_column_slice(3, model.nv(), jcom.as_slice());
        assert!(relative(&jcom, &dvcom_dv) <= 1e-6, "{}: J_com", model.name());

        let d = centroidal_dynamics_derivatives(&model, &mut data, &q, &v, &a).unwrap();
        let [dh_dq, dhdot_dq, dhdot_dv, dhdot_da] =
            [d.dh_dq, d.dhdot_dq, d.dhdot_dv, d.dhdot_da].map(to);
        let hdot = data.centroidal_momentum_rate.to_vector6();
        // ḣ_G against the time difference of h_G (a larger step: h_G is smooth in t).
        let dt = 1e-5;
        let mut along = |t: f64| {
            let dq: Vec<f64> = v.iter().map(|x| x * t).collect();
            let mut qt = q.clone();
            integrate(&model, &q, &dq, &mut qt);
            let vt: Vec<f64> = v.iter().zip(&a).map(|(x, y)| x + y * t).collect();
            centroidal_momentum(&model, &mut fd, &qt, &vt).unwrap().to_vector6()
        };
        let rate = (along(dt) - along(-dt)) / (2.0 * dt);
        let e = (hdot - rate).amax() / rate.amax().max(1.0);
        assert!(e <= 1e-6, "{}: ḣ_G against d/dt h_G {e}", model.name());
        let mut h = |q: &[f64], v: &[f64], _: &[f64]| {
            centroidal_momentum(&model, &mut fd, q, v).unwrap().to_vector6().as_slice().to_vec()
        };
        let dh_dq_fd = numeric(&model, state, Wrt::Q, &mut h);
        let dh_dv_fd = numeric(&model, state, Wrt::V, &mut h);
        let mut rate_of = |q: &[f64], v: &[f64], a: &[f64]| {
            centroidal_dynamics_derivatives(&model, &mut fd, q, v, a).unwrap();
            fd.centroidal_momentum_rate.to_vector6().as_slice().to_vec()
        };
        let [ddq, ddv, dda] =
            [Wrt::Q, Wrt::V, Wrt::X].map(|w| numeric(&model, state, w, &mut rate_of));
        let ag = to(centroidal_momentum_matrix(&model, &mut fd, &q).unwrap());
        let errors = [
            relative(&dh_dq, &dh_dq_fd),
            relative(&dhdot_da, &dh_dv_fd),
            relative(&dhdot_dq, &ddq),
            relative(&dhdot_dv, &ddv),
            relative(&dhdot_da, &dda),
            relative(&dhdot_da, &ag) * 1e3,
        ];
        assert!(
            errors.iter().all(|e| *e <= 1e-6),
            "{}: ∂h/∂q, ∂h/∂v, ∂ḣ/∂q, ∂ḣ/∂v, ∂ḣ/∂a (FD), A_G (×1e3) {errors:?}",
            model.name()
        );
        compared += 1;
    }
    assert!(compared >= 20, "{compared} models");
}
