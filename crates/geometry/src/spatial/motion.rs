//! Motion vectors (twists).

use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};

use super::Force;
use crate::error::{Error, Result, ensure_tolerance};
use crate::pose::Pose;
use crate::so3::hat;

/// A motion vector (twist) `[v; ω]`, linear part first: a spatial velocity (m/s, rad/s), a
/// spatial acceleration (m/s², rad/s²) or a differential motion `(d, δ)` (m, rad).
///
/// See the [`spatial`](crate::spatial) module for the frame in which it is expressed.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Motion {
    /// `v`: linear part (velocity of the point at the frame origin), m/s.
    pub linear: Vector3<f64>,
    /// `ω`: angular part, rad/s.
    pub angular: Vector3<f64>,
}

spatial_vector!(Motion, "[v; ω]");

impl Motion {
    /// The `k`-th unit motion, linear first: a unit velocity along axis `k` for `k < 3`, a unit
    /// rotation about axis `k − 3` otherwise (the columns of the free-flyer subspace `S = 𝟙₆`).
    ///
    /// # Panics
    /// If `k ≥ 6`.
    #[inline]
    pub fn unit(k: usize) -> Motion {
        let mut m = Motion::zero();
        if k < 3 {
            m.linear[k] = 1.0;
        } else {
            m.angular[k - 3] = 1.0;
        }
        m
    }

    /// The motion cross product `self × m` (spatial "crm"):
    /// `[v₁; ω₁] × [v₂; ω₂] = [ω₁ × v₂ + v₁ × ω₂;  ω₁ × ω₂]`. It is the derivative of a motion
    /// vector `m` carried along by a frame moving with `self`.
    #[inline]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// The dual cross product `self ×* f` (spatial "crf"):
    /// `[v; ω] ×* [f; τ] = [ω × f;  ω × τ + v × f]`. It is the derivative of a force vector `f`
    /// carried along by a frame moving with `self`, e.g. the gyroscopic term `v ×* (I v)`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }

    /// The power `v·f + ω·τ` of a force along this motion (W when velocity and force).
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }

    /// The 6×6 matrix of the motion cross product, `self.cross(m) = self.cross_matrix() · m`:
    /// linear-first blocks `[[ω]×  [v]×; 0  [ω]×]`. The dual product's matrix is minus its
    /// transpose.
    pub fn cross_matrix(&self) -> Matrix6<f64> {
        let (w, v) = (hat(&self.angular), hat(&self.linear));
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&v);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        m
    }

    /// The 4×4 matrix of the twist in se(3), `[[ω]×  v; 0 0 0 0]`: the notes' differential
    /// transformation Δ with `d = v` and `δ = ω`.
    #[inline]
    pub fn to_matrix4(&self) -> Matrix4<f64> {
        let mut m = Matrix4::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&hat(&self.angular));
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.linear);
        m
    }

    /// The twist of a 4×4 se(3) matrix (inverse of [`to_matrix4`](Self::to_matrix4)).
    ///
    /// The matrix must be `[[δ]×  d; 0 0 0 0]`: finite, last row zero and the 3×3 block
    /// skew-symmetric, both within `tolerance · max(1, largest |entry|)` (absolute for small
    /// matrices, relative for large ones).
    ///
    /// # Errors
    /// [`Error::NotFinite`] naming `matrix[row][col]`, [`Error::NotDifferential`] saying which
    /// structure is violated and by how much, [`Error::InvalidTolerance`] for a tolerance that is
    /// not in `[0, 1]`.
    pub fn from_matrix4(m: &Matrix4<f64>, tolerance: f64) -> Result<Motion> {
        ensure_tolerance("twist tolerance", tolerance, 1.0)?;
        for r in 0..4 {
            for c in 0..4 {
                if !m[(r, c)].is_finite() {
                    return Err(Error::not_finite(format!("matrix[{r}][{c}]"), m[(r, c)]));
                }
            }
        }
        let scale = m.abs().max().max(1.0);
        let bottom = m.row(3).abs().max();
        if bottom > tolerance * scale {
            return Err(Error::NotDifferential {
                reason: format!("its last row is not zero (largest entry {bottom:e})"),
            });
        }
        let w = m.fixed_view::<3, 3>(0, 0);
        let asym = (w + w.transpose()).abs().max();
        if asym > 2.0 * tolerance * scale {
            return Err(Error::NotDifferential {
                reason: format!(
                    "its upper-left 3×3 block is not skew-symmetric (largest entry of W + Wᵀ is {asym:e})"
                ),
            });
        }
        Ok(Motion {
            linear: m.fixed_view::<3, 1>(0, 3).into_owned(),
            angular: crate::so3::vee(&w.into_owned()),
        })
    }
}

impl Pose {
    /// The adjoint action `Ad_X · V`: a motion expressed in B, re-expressed in A (with `self =
    /// X_AB`): `ω_A = R ω_B`, `v_A = R v_B + p × ω_A`.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let angular = self.rotation * m.angular;
        Motion { linear: self.rotation * m.linear + self.translation.cross(&angular), angular }
    }

    /// The inverse action `Ad_X⁻¹ · V`: a motion expressed in A, re-expressed in B.
    #[inline]
    pub fn inv_act_motion(&self, m: &Motion) -> Motion {
        let rt = self.rotation.inverse();
        Motion {
            linear: rt * (m.linear - self.translation.cross(&m.angular)),
            angular: rt * m.angular,
        }
    }

    /// The 6×6 adjoint matrix of [`act_motion`](Self::act_motion), linear-first:
    /// `Ad_X = [[R  [p]×R]; [0  R]]`.
    pub fn adjoint_matrix(&self) -> Matrix6<f64> {
        let r = self.rotation.matrix();
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(hat(&self.translation) * r));
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(r);
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;
    use approx::assert_abs_diff_eq;

    #[test]
    fn the_adjoint_equals_x_v_xinv_in_matrix_form() {
        let mut rng = Rng::seed_from_u64(51);
        for _ in 0..10_000 {
            let x = rng.pose(3.0);
            let v = rng.motion(2.0);
            let conj = x.to_matrix4() * v.to_matrix4() * x.inverse().to_matrix4();
            let acted = x.act_motion(&v);
            assert_abs_diff_eq!(acted.to_matrix4(), conj, epsilon = 1e-12);
            assert_abs_diff_eq!(
                x.adjoint_matrix() * v.to_vector6(),
                acted.to_vector6(),
                epsilon = 1e-12
            );
            assert_abs_diff_eq!(x.inv_act_motion(&acted), v, epsilon = 1e-12);
        }
    }

    #[test]
    fn the_adjoint_is_a_group_homomorphism() {
        let mut rng = Rng::seed_from_u64(52);
        for _ in 0..1000 {
            let (a, b) = (rng.pose(2.0), rng.pose(2.0));
            assert_abs_diff_eq!(
                (a * b).adjoint_matrix(),
                a.adjoint_matrix() * b.adjoint_matrix(),
                epsilon = 1e-12
            );
        }
    }

    #[test]
    fn cross_products_match_their_matrices_and_the_lie_bracket() {
        let mut rng = Rng::seed_from_u64(53);
        for _ in 0..10_000 {
            let (a, b) = (rng.motion(2.0), rng.motion(2.0));
            let f = rng.force(2.0);
            assert_abs_diff_eq!(
                a.cross_matrix() * b.to_vector6(),
                a.cross(&b).to_vector6(),
                epsilon = 1e-13
            );
            // The motion cross product is the Lie bracket of se(3): [A, B] = AB − BA.
            let (ma, mb) = (a.to_matrix4(), b.to_matrix4());
            assert_abs_diff_eq!(a.cross(&b).to_matrix4(), ma * mb - mb * ma, epsilon = 1e-13);
            // crf = −crmᵀ.
            let crf = -a.cross_matrix().transpose() * f.to_vector6();
            assert_abs_diff_eq!(a.cross_force(&f).to_vector6(), crf, epsilon = 1e-13);
            // The duality behind crf = −crmᵀ: (a × b)·f = −b·(a ×* f).
            assert_abs_diff_eq!(a.cross(&b).dot(&f), -b.dot(&a.cross_force(&f)), epsilon = 1e-12);
        }
    }

    #[test]
    fn se3_matrix_round_trip_and_rejections() {
        let mut rng = Rng::seed_from_u64(54);
        for _ in 0..1000 {
            let v = rng.motion(3.0);
            assert_eq!(Motion::from_matrix4(&v.to_matrix4(), 1e-12).unwrap(), v);
        }
        let mut m = Motion::new(Vector3::x(), Vector3::z()).to_matrix4();
        m[(0, 0)] = 0.3;
        let err = Motion::from_matrix4(&m, 1e-9).unwrap_err();
        assert!(err.to_string().contains("not skew-symmetric"), "{err}");
        let mut m = Matrix4::zeros();
        m[(3, 3)] = 1.0;
        let err = Motion::from_matrix4(&m, 1e-9).unwrap_err();
        assert!(err.to_string().contains("last row is not zero"), "{err}");
        for bad in [f64::NAN, -1e-9, 2.0] {
            assert!(matches!(Motion::from_matrix4(&m, bad), Err(Error::InvalidTolerance { .. })));
        }
    }
}
