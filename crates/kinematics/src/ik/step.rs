//! One iteration's joint step from the task error: the damped least-squares (Levenberg-Marquardt)
//! step, the Newton-Raphson pseudo-inverse step, and the null-space projection of a secondary
//! objective, all on the fixed 6 × 6 task-space matrix `J_m J_mᵀ` (no allocation).
//!
//! Masked-out task rows are dropped by zeroing them: their row and column of `J_m J_mᵀ` are zero
//! and their diagonal entry is set to 1 for the damped step (so the system stays positive
//! definite) while the pseudo-inverse drops their zero eigenvalues.

use nalgebra::{Matrix6, Matrix6xX, SymmetricEigen, Vector6};

/// `J_m J_mᵀ` over the kept rows (zero rows and columns elsewhere).
pub(super) fn task_gram(j: &Matrix6xX<f64>, mask: &[bool; 6]) -> Matrix6<f64> {
    // The upper triangle as a sum of rank-one updates over the (contiguous) columns.
    let mut u = [[0.0; 6]; 6];
    for col in j.as_slice().chunks_exact(6) {
        for r in 0..6 {
            for c in r..6 {
                u[r][c] += col[r] * col[c];
            }
        }
    }
    let mut a = Matrix6::zeros();
    for r in 0..6 {
        for c in r..6 {
            if mask[r] && mask[c] {
                a[(r, c)] = u[r][c];
                a[(c, r)] = u[r][c];
            }
        }
    }
    a
}

/// `out = Jᵀ y` (len nv).
pub(super) fn jt_mul(j: &Matrix6xX<f64>, y: &Vector6<f64>, out: &mut [f64]) {
    for (c, o) in out.iter_mut().enumerate() {
        *o = j.column(c).dot(y);
    }
}

/// `J z` over the kept rows.
pub(super) fn j_mul(j: &Matrix6xX<f64>, mask: &[bool; 6], z: &[f64]) -> Vector6<f64> {
    let mut out = Vector6::zeros();
    for (c, zc) in z.iter().enumerate() {
        if *zc != 0.0 {
            out += j.column(c) * *zc;
        }
    }
    for r in 0..6 {
        if !mask[r] {
            out[r] = 0.0;
        }
    }
    out
}

/// Solves `(J_m J_mᵀ + λ I) y = b` for the damped least-squares step `dq = J_mᵀ y`, by a
/// Cholesky factorisation `L Lᵀ` written out for 6 × 6 (a third of the time of the generic one).
pub(super) struct Damped {
    /// Lower triangle of `L`, row-major; the diagonal holds `1 / L_ii`.
    l: [[f64; 6]; 6],
}

impl Damped {
    /// Factorises `gram + λ I` (masked-out diagonal entries set to 1); `None` if that is not
    /// positive definite (only for λ = 0 at a singularity).
    pub(super) fn new(gram: &Matrix6<f64>, mask: &[bool; 6], lambda: f64) -> Option<Self> {
        let mut l = [[0.0; 6]; 6];
        for i in 0..6 {
            for k in 0..=i {
                let mut s = gram[(i, k)];
                if i == k {
                    s += if mask[i] { lambda } else { 1.0 };
                }
                for m in 0..k {
                    s -= l[i][m] * l[k][m];
                }
                if i == k {
                    if s.is_nan() || s <= 0.0 {
                        return None;
                    }
                    l[i][i] = 1.0 / s.sqrt();
                } else {
                    l[i][k] = s * l[k][k];
                }
            }
        }
        Some(Damped { l })
    }

    pub(super) fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let l = &self.l;
        let mut y = [0.0; 6];
        for i in 0..6 {
            let mut s = b[i];
            for m in 0..i {
                s -= l[i][m] * y[m];
            }
            y[i] = s * l[i][i];
        }
        for i in (0..6).rev() {
            let mut s = y[i];
            for m in i + 1..6 {
                s -= l[m][i] * y[m];
            }
            y[i] = s * l[i][i];
        }
        Vector6::from(y)
    }
}

/// The truncated pseudo-inverse of `J_m J_mᵀ`: `J⁺ b = J_mᵀ (J_m J_mᵀ)⁺ b` holds for wide and
/// tall `J` alike; singular values below `tolerance · σ_max` are dropped.
pub(super) struct Pseudo {
    eigen: SymmetricEigen<f64, nalgebra::U6>,
    cutoff: f64,
}

impl Pseudo {
    pub(super) fn new(gram: &Matrix6<f64>, tolerance: f64) -> Self {
        let eigen = SymmetricEigen::new(*gram);
        let max = eigen.eigenvalues.max().max(0.0);
        // Eigenvalues of J Jᵀ are squared singular values.
        Pseudo { eigen, cutoff: max * tolerance * tolerance }
    }

    pub(super) fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let mut y = Vector6::zeros();
        for i in 0..6 {
            let l = self.eigen.eigenvalues[i];
            if l > self.cutoff && l > 0.0 {
                let u = self.eigen.eigenvectors.column(i);
                y += u * (u.dot(b) / l);
            }
        }
        y
    }
}

/// Adds the projection of the secondary step `z` (len nv) onto the task's (damped) null space,
/// `dq += z − J_mᵀ A⁻¹ J_m z` where `solve` applies `A⁻¹`.
pub(super) fn add_null_space(
    j: &Matrix6xX<f64>,
    mask: &[bool; 6],
    z: &[f64],
    solve: impl Fn(&Vector6<f64>) -> Vector6<f64>,
    dq: &mut [f64],
) {
    let w = solve(&j_mul(j, mask, z));
    for (c, (d, zc)) in dq.iter_mut().zip(z).enumerate() {
        *d += zc - j.column(c).dot(&w);
    }
}

/// Scales `dq` so that no coordinate moves more than `max` (rad or m) in one iteration.
pub(super) fn limit_step(dq: &mut [f64], max: f64) {
    let largest = dq.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
    if largest > max {
        let s = max / largest;
        dq.iter_mut().for_each(|d| *d *= s);
    }
}

/// A mimic joint moves with its leader (`q_m = multiplier · q_t + offset`): its Jacobian column
/// is added to the leader's, times the multiplier, and cleared, so that a step moves the leader
/// for both and leaves the mimic coordinate to [`Model::apply_mimics`](linkwork_description::Model::apply_mimics). One-degree-of-freedom
/// pairs only (the mimics a URDF can declare between moving joints).
pub(crate) fn fold_mimic_columns(
    model: &linkwork_description::Model,
    jacobian: &mut Matrix6xX<f64>,
) {
    for m in model.mimics() {
        let (jm, jt) = (model.joint(m.joint), model.joint(m.target));
        if jm.nv() != 1 || jt.nv() != 1 {
            continue;
        }
        let (cm, ct) = (jm.idx_v, jt.idx_v);
        for r in 0..6 {
            jacobian[(r, ct)] += m.multiplier * jacobian[(r, cm)];
            jacobian[(r, cm)] = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_jacobian(seed: u64, nv: usize) -> Matrix6xX<f64> {
        let mut rng = linkwork_geometry::random::Rng::seed_from_u64(seed);
        Matrix6xX::from_fn(nv, |_, _| rng.uniform_range(-1.0, 1.0))
    }

    #[test]
    fn damped_step_is_the_regularised_normal_equation() {
        // Jᵀ(JJᵀ + λI)⁻¹e = (JᵀJ + λI)⁻¹Jᵀe (push-through identity).
        let j = random_jacobian(1, 7);
        let e = Vector6::new(0.1, -0.2, 0.3, 0.05, 0.0, -0.1);
        let mask = [true; 6];
        let lambda = 0.01;
        let d = Damped::new(&task_gram(&j, &mask), &mask, lambda).unwrap();
        let mut dq = vec![0.0; 7];
        jt_mul(&j, &d.solve(&e), &mut dq);
        let normal = (j.transpose() * &j + nalgebra::DMatrix::identity(7, 7) * lambda)
            .lu()
            .solve(&(j.transpose() * e))
            .unwrap();
        for k in 0..7 {
            assert!((dq[k] - normal[k]).abs() < 1e-12);
        }
    }

    #[test]
    fn pseudo_inverse_step_solves_wide_and_tall_least_squares() {
        for nv in [7, 4] {
            let j = random_jacobian(2, nv);
            let e = Vector6::new(0.1, -0.2, 0.3, 0.05, 0.02, -0.1);
            let mask = [true; 6];
            let p = Pseudo::new(&task_gram(&j, &mask), 1e-10);
            let mut dq = vec![0.0; nv];
            jt_mul(&j, &p.solve(&e), &mut dq);
            let svd = nalgebra::DMatrix::from_column_slice(6, nv, j.as_slice()).svd(true, true);
            let reference = svd.solve(&nalgebra::DVector::from_column_slice(e.as_slice()), 1e-12);
            let reference = reference.unwrap();
            for k in 0..nv {
                assert!((dq[k] - reference[k]).abs() < 1e-10, "nv {nv}");
            }
        }
    }

    #[test]
    fn masked_rows_are_ignored_and_null_space_steps_keep_the_task() {
        let j = random_jacobian(3, 7);
        let mask = [true, true, true, false, false, false];
        let p = Pseudo::new(&task_gram(&j, &mask), 1e-10);
        let z = [0.3, -0.1, 0.2, 0.5, -0.4, 0.1, 0.2];
        let mut dq = vec![0.0; 7];
        add_null_space(&j, &mask, &z, |b| p.solve(b), &mut dq);
        let moved = j_mul(&j, &mask, &dq);
        assert!(moved.norm() < 1e-12, "{moved}");
        assert!(dq.iter().any(|d| d.abs() > 1e-3));
    }

    #[test]
    fn steps_are_capped() {
        let mut dq = vec![0.5, -4.0, 1.0];
        limit_step(&mut dq, 1.0);
        assert_eq!(dq, vec![0.125, -1.0, 0.25]);
    }
}
