//! Second-order kinematics: how a frame's Jacobian changes with the configuration (the
//! kinematic Hessian), and the gradient of the manipulability built on it.
//!
//! The derivative along velocity coordinate `k` is the right-perturbation `q ⊕ ε e_k`. With the
//! spatial (world) columns `S_i = [v_i; ω_i]`, moving joint `k` turns every column it carries by
//! the motion cross product: `∂S_i/∂q_k = S_k ×ₘ S_i` when `k`'s joint is `i`'s or one of its
//! ancestors, else `0`. The frame's origin moves with `∂p/∂q_k = J_k^lin` (its world-aligned
//! Jacobian), which gives for the [`Reference::LocalWorldAligned`](crate::Reference) columns
//! `J_i = [v_i + ω_i × p; ω_i]`
//!
//! ```text
//! ∂J_i/∂q_k = [ω_k × v_i + v_k × ω_i + (ω_k × ω_i) × p + ω_i × J_k^lin ;  ω_k × ω_i]   (k carries i)
//!           = [ω_i × J_k^lin ; 0]                                                   (otherwise)
//! ```

use linkwork_description::Model;
use linkwork_geometry::Vector3;
use nalgebra::{Matrix6, Matrix6xX};

use crate::data::Data;

/// The kinematic Hessian of `frame` in [`Reference::LocalWorldAligned`](crate::Reference):
/// `out[k] = ∂J/∂q_k` (each 6 × nv, linear rows first; m/rad per rad and 1/rad), for `j_lwa`
/// the frame's world-aligned Jacobian at the configuration whose placements are in `data`
/// (as left by [`compute_frame_jacobian`](crate::compute_frame_jacobian)). Entries for joints
/// outside the frame's support are zero. Allocates nothing.
///
/// # Panics
/// If `out` does not hold nv matrices of 6 × nv or `j_lwa` is not 6 × nv.
pub fn frame_jacobian_hessian(
    model: &Model,
    data: &Data,
    frame: usize,
    j_lwa: &Matrix6xX<f64>,
    out: &mut [Matrix6xX<f64>],
) {
    let nv = model.nv();
    assert_eq!(out.len(), nv, "the Hessian needs nv = {nv} matrices");
    assert_eq!(j_lwa.ncols(), nv, "the Jacobian must have nv = {nv} columns");
    for m in out.iter_mut() {
        assert_eq!(m.ncols(), nv, "each Hessian matrix must be 6 × nv = 6 × {nv}");
        m.fill(0.0);
    }
    let f = model.frame(frame);
    let p = (&data.joint_in_world[f.parent_joint] * &f.placement).translation;
    let lin = |c: usize| Vector3::new(j_lwa[(0, c)], j_lwa[(1, c)], j_lwa[(2, c)]);
    let ang = |c: usize| Vector3::new(j_lwa[(3, c)], j_lwa[(4, c)], j_lwa[(5, c)]);
    let chain = crate::data::support_of(model, f.parent_joint);
    for jk in chain.clone() {
        let joint_k = model.joint(jk);
        for k in joint_k.idx_v..joint_k.idx_v + joint_k.nv() {
            let (lin_k, w_k) = (lin(k), ang(k));
            let v_k = lin_k - w_k.cross(&p);
            let d = &mut out[k];
            for ji in chain.clone() {
                let joint_i = model.joint(ji);
                for i in joint_i.idx_v..joint_i.idx_v + joint_i.nv() {
                    let w_i = ang(i);
                    let mut dl = w_i.cross(&lin_k);
                    // Joints are numbered parents first: `jk ≤ ji` means k's joint carries i's.
                    if jk <= ji {
                        let v_i = lin(i) - w_i.cross(&p);
                        let dw = w_k.cross(&w_i);
                        dl += w_k.cross(&v_i) + v_k.cross(&w_i) + dw.cross(&p);
                        d[(3, i)] = dw.x;
                        d[(4, i)] = dw.y;
                        d[(5, i)] = dw.z;
                    }
                    d[(0, i)] = dl.x;
                    d[(1, i)] = dl.y;
                    d[(2, i)] = dl.z;
                }
            }
        }
    }
}

/// Yoshikawa's manipulability `w = √det(J_r J_rᵀ)` of the rows `rows` (true = keep; world-aligned
/// `[x y z rx ry rz]`) of `j_lwa`, and its gradient `∂w/∂q_k = w · tr((J_r J_rᵀ)⁻¹ ∂J_r/∂q_k J_rᵀ)`
/// into `gradient` (len nv), from the Hessian `hessian` of [`frame_jacobian_hessian`].
/// At a singularity (`J_r J_rᵀ` not invertible) `w = 0` and the gradient is zero.
///
/// # Panics
/// If `gradient` or the Hessian do not have nv entries.
pub fn manipulability_gradient(
    j_lwa: &Matrix6xX<f64>,
    hessian: &[Matrix6xX<f64>],
    rows: [bool; 6],
    gradient: &mut [f64],
) -> f64 {
    let nv = j_lwa.ncols();
    assert_eq!(gradient.len(), nv, "the gradient must have length nv = {nv}");
    assert_eq!(hessian.len(), nv, "the Hessian must hold nv = {nv} matrices");
    gradient.fill(0.0);
    let mut a = Matrix6::<f64>::identity();
    for r in 0..6 {
        for c in 0..6 {
            if rows[r] && rows[c] {
                a[(r, c)] = (0..nv).map(|k| j_lwa[(r, k)] * j_lwa[(c, k)]).sum();
            }
        }
    }
    let Some(chol) = a.cholesky() else { return 0.0 };
    let w = chol.l_dirty().diagonal().product();
    if w <= 0.0 || !w.is_finite() {
        return 0.0;
    }
    let a_inv = chol.inverse();
    // B = Jᵀ A⁻¹ restricted to the kept rows (nv × 6), then ∂w/∂q_k = w Σ_rc (∂J_k)_rc B_cr.
    for k in 0..nv {
        let d = &hessian[k];
        let mut t = 0.0;
        for r in (0..6).filter(|&r| rows[r]) {
            for c in 0..nv {
                if d[(r, c)] == 0.0 {
                    continue;
                }
                let b_cr: f64 =
                    (0..6).filter(|&s| rows[s]).map(|s| j_lwa[(s, c)] * a_inv[(s, r)]).sum();
                t += d[(r, c)] * b_cr;
            }
        }
        gradient[k] = w * t;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Reference, compute_frame_jacobian, configuration::integrate};
    use linkwork_description::{robots, urdf::UrdfOptions};
    use linkwork_geometry::random::Rng;

    fn frame_jacobian(model: &Model, data: &mut Data, q: &[f64], frame: usize) -> Matrix6xX<f64> {
        let mut j = Matrix6xX::zeros(model.nv());
        compute_frame_jacobian(model, data, q, frame, Reference::LocalWorldAligned, &mut j);
        j
    }

    #[test]
    fn hessian_is_the_finite_difference_of_the_jacobian() {
        let mut rng = Rng::seed_from_u64(7);
        for (name, frame) in [("puma560", "link6"), ("panda", "tool"), ("biped", "l_sole")] {
            let model = robots::load(name, &UrdfOptions::floating()).unwrap().model;
            let f = model.link_frame(frame).unwrap();
            let mut data = Data::new(&model);
            let nv = model.nv();
            let mut h = vec![Matrix6xX::zeros(nv); nv];
            let (mut qp, mut qm) = (vec![0.0; model.nq()], vec![0.0; model.nq()]);
            for _ in 0..5 {
                let q = model.random_configuration(&mut rng);
                let j = frame_jacobian(&model, &mut data, &q, f);
                frame_jacobian_hessian(&model, &data, f, &j, &mut h);
                let eps = 1e-6;
                for k in 0..nv {
                    let mut dv = vec![0.0; nv];
                    dv[k] = eps;
                    integrate(&model, &q, &dv, &mut qp);
                    dv[k] = -eps;
                    integrate(&model, &q, &dv, &mut qm);
                    let fd = (frame_jacobian(&model, &mut data, &qp, f)
                        - frame_jacobian(&model, &mut data, &qm, f))
                        / (2.0 * eps);
                    let err = (&fd - &h[k]).abs().max();
                    assert!(err < 1e-7, "{name} k={k}: {err}\n{fd}\n{}", h[k]);
                }
            }
        }
    }

    #[test]
    fn manipulability_gradient_is_its_finite_difference() {
        let mut rng = Rng::seed_from_u64(8);
        let model = robots::load("panda", &UrdfOptions::default()).unwrap().model;
        let f = model.link_frame("tool").unwrap();
        let mut data = Data::new(&model);
        let nv = model.nv();
        let mut h = vec![Matrix6xX::zeros(nv); nv];
        let mut g = vec![0.0; nv];
        for rows in [[true; 6], [true, true, true, false, false, false]] {
            for _ in 0..5 {
                let q = model.random_configuration(&mut rng);
                let j = frame_jacobian(&model, &mut data, &q, f);
                frame_jacobian_hessian(&model, &data, f, &j, &mut h);
                let w = manipulability_gradient(&j, &h, rows, &mut g);
                let mut scratch = vec![0.0; nv];
                let mut w_at = |q: &[f64]| {
                    let j = frame_jacobian(&model, &mut data, q, f);
                    manipulability_gradient(&j, &h, rows, &mut scratch)
                };
                assert!((w - w_at(&q)).abs() < 1e-15);
                for k in 0..nv {
                    let (mut qp, mut qm) = (q.clone(), q.clone());
                    qp[k] += 1e-6;
                    qm[k] -= 1e-6;
                    let fd = (w_at(&qp) - w_at(&qm)) / 2e-6;
                    assert!((fd - g[k]).abs() < 1e-7 * (1.0 + fd.abs()), "k={k}: {fd} vs {}", g[k]);
                }
            }
        }
    }
}
