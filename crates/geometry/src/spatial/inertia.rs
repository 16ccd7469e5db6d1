//! Spatial inertia of a rigid body.

use core::ops::{Add, Mul};

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::{Force, Motion};
use crate::error::{Error, Num, Result, ensure_all_finite, ensure_finite};
use crate::pose::Pose;
use crate::so3::hat;

/// Relative tolerance of the inertia checks: asymmetry, negative eigenvalues and triangle
/// inequality violations up to this fraction of the largest moment are accepted (URDF files carry
/// rounded numbers).
pub const INERTIA_TOLERANCE: f64 = 1e-9;

/// The spatial inertia of a rigid body, expressed in some frame F: mass `m` (kg), centre of mass
/// `c` (m, F's coordinates) and rotational inertia `I_c` about the centre of mass, in F's axes
/// (kg·m²), the same parametrisation as Pinocchio.
///
/// Constructed through [`Inertia::new`] (or the solid primitives), which checks the physical
/// conditions: `m ≥ 0`, `I_c` symmetric and positive semi-definite, and its principal moments
/// obeying the triangle inequality (`I₁ + I₂ ≥ I₃`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    mass: f64,
    com: Vector3<f64>,
    inertia_com: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Inertia::zero()
    }
}

/// The parallel-axis (Huygens–Steiner) theorem: the rotational inertia about a point at offset
/// `d` (m) from the centre of mass, `I = I_c + m (|d|² 𝟙 − d dᵀ)` (kg·m²).
#[inline]
pub fn parallel_axis(inertia_com: &Matrix3<f64>, mass: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    inertia_com + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * mass
}

impl Inertia {
    /// The zero inertia (a massless body).
    #[inline]
    pub fn zero() -> Self {
        Inertia { mass: 0.0, com: Vector3::zeros(), inertia_com: Matrix3::zeros() }
    }

    /// A checked inertia from mass (kg), centre of mass (m) and rotational inertia about the
    /// centre of mass (kg·m²). A matrix that is symmetric within the tolerance is symmetrised.
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::InvalidInertia`] naming the violated condition and its
    /// numbers (eigenvalues, principal moments).
    pub fn new(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Result<Self> {
        ensure_finite("mass", mass)?;
        ensure_all_finite("centre of mass", com.as_slice())?;
        if mass < 0.0 {
            return Err(Error::InvalidInertia {
                reason: format!("mass is negative ({} kg)", Num(mass)),
            });
        }
        let inertia_com = check_rotational_inertia(&inertia_com)?;
        Ok(Inertia { mass, com, inertia_com })
    }

    /// Without checks, for values that are valid by construction (e.g. computed from valid
    /// inertias). Invalid values give physically meaningless dynamics, but no panic.
    #[inline]
    pub fn new_unchecked(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Self {
        Inertia { mass, com, inertia_com }
    }

    /// A point mass `mass` (kg) at `position` (m).
    ///
    /// # Errors
    /// As [`Inertia::new`].
    pub fn point_mass(mass: f64, position: Vector3<f64>) -> Result<Self> {
        Inertia::new(mass, position, Matrix3::zeros())
    }

    /// A solid box of `mass` (kg) and edge lengths `size` = (x, y, z) (m), centred at the origin
    /// and aligned with the axes: `I_xx = m (y² + z²)/12`, ….
    ///
    /// # Errors
    /// [`Error::NotPositive`] for a size that is not positive, or as [`Inertia::new`].
    pub fn solid_box(mass: f64, size: Vector3<f64>) -> Result<Self> {
        for (i, &s) in size.iter().enumerate() {
            positive(&format!("box size[{i}]"), s)?;
        }
        let (x2, y2, z2) = (size.x * size.x, size.y * size.y, size.z * size.z);
        let d = Vector3::new(y2 + z2, x2 + z2, x2 + y2) * (mass / 12.0);
        Inertia::new(mass, Vector3::zeros(), Matrix3::from_diagonal(&d))
    }

    /// A solid cylinder of `mass` (kg), `radius` and `length` (m), centred at the origin with its
    /// axis along z (as URDF's `<cylinder>`): `I_zz = m r²/2`, `I_xx = I_yy = m (3r² + l²)/12`.
    ///
    /// # Errors
    /// [`Error::NotPositive`] for a size that is not positive, or as [`Inertia::new`].
    pub fn solid_cylinder(mass: f64, radius: f64, length: f64) -> Result<Self> {
        positive("cylinder radius", radius)?;
        positive("cylinder length", length)?;
        let r2 = radius * radius;
        let side = mass * (3.0 * r2 + length * length) / 12.0;
        let d = Vector3::new(side, side, 0.5 * mass * r2);
        Inertia::new(mass, Vector3::zeros(), Matrix3::from_diagonal(&d))
    }

    /// A solid sphere of `mass` (kg) and `radius` (m) centred at the origin: `I = 2 m r²/5 · 𝟙`.
    ///
    /// # Errors
    /// [`Error::NotPositive`] for a radius that is not positive, or as [`Inertia::new`].
    pub fn solid_sphere(mass: f64, radius: f64) -> Result<Self> {
        positive("sphere radius", radius)?;
        Inertia::new(mass, Vector3::zeros(), Matrix3::identity() * (0.4 * mass * radius * radius))
    }

    /// Mass, kg.
    #[inline]
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Centre of mass in the expressing frame, m.
    #[inline]
    pub fn com(&self) -> &Vector3<f64> {
        &self.com
    }

    /// Rotational inertia about the centre of mass, in the expressing frame's axes, kg·m².
    #[inline]
    pub fn inertia_com(&self) -> &Matrix3<f64> {
        &self.inertia_com
    }

    /// Rotational inertia about the expressing frame's origin (parallel-axis theorem), kg·m².
    #[inline]
    pub fn inertia_origin(&self) -> Matrix3<f64> {
        parallel_axis(&self.inertia_com, self.mass, &self.com)
    }

    /// The 6×6 spatial inertia matrix, linear-first:
    /// `[[m𝟙  −m[c]×]; [m[c]×  I_c − m[c]×²]]`, so that `matrix() · [v; ω] = [f; τ]`.
    pub fn matrix(&self) -> Matrix6<f64> {
        let mc = hat(&self.com) * self.mass;
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-mc));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&mc);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.inertia_origin());
        m
    }

    /// The momentum `I·v = [m (v − c × ω);  I_c ω + c × h]` of the body moving with `v`
    /// (in the same frame).
    #[inline]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        let linear = (v.linear - self.com.cross(&v.angular)) * self.mass;
        Force { linear, angular: self.inertia_com * v.angular + self.com.cross(&linear) }
    }

    /// Kinetic energy `½ vᵀ I v` (J) of the body moving with `v`.
    #[inline]
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot(&self.mul_motion(v))
    }
}

impl Pose {
    /// The inertia of a body expressed in B, re-expressed in A (with `self = X_AB`):
    /// `c_A = R c_B + p`, `I_c,A = R I_c,B Rᵀ`. In matrix form `Ad*_X · I_B · Ad_X⁻¹`.
    #[inline]
    pub fn act_inertia(&self, inertia: &Inertia) -> Inertia {
        let r = self.rotation.matrix();
        Inertia {
            mass: inertia.mass,
            com: self.rotation * inertia.com + self.translation,
            inertia_com: r * inertia.inertia_com * r.transpose(),
        }
    }

    /// The inverse of [`act_inertia`](Self::act_inertia): an inertia expressed in A,
    /// re-expressed in B.
    #[inline]
    pub fn inv_act_inertia(&self, inertia: &Inertia) -> Inertia {
        let r = self.rotation.matrix();
        Inertia {
            mass: inertia.mass,
            com: self.rotation.inverse() * (inertia.com - self.translation),
            inertia_com: r.transpose() * inertia.inertia_com * r,
        }
    }
}

impl Add for Inertia {
    type Output = Inertia;
    /// The inertia of two bodies rigidly joined (both expressed in the same frame).
    fn add(self, rhs: Inertia) -> Inertia {
        let mass = self.mass + rhs.mass;
        if mass <= 0.0 {
            return Inertia {
                mass,
                com: Vector3::zeros(),
                inertia_com: self.inertia_com + rhs.inertia_com,
            };
        }
        let com = (self.com * self.mass + rhs.com * rhs.mass) / mass;
        let d = self.com - rhs.com;
        let transfer = parallel_axis(&Matrix3::zeros(), self.mass * rhs.mass / mass, &d);
        Inertia { mass, com, inertia_com: self.inertia_com + rhs.inertia_com + transfer }
    }
}

impl Mul<&Motion> for &Inertia {
    type Output = Force;
    #[inline]
    fn mul(self, v: &Motion) -> Force {
        self.mul_motion(v)
    }
}

impl approx::AbsDiffEq for Inertia {
    type Epsilon = f64;
    fn default_epsilon() -> f64 {
        f64::EPSILON
    }
    fn abs_diff_eq(&self, other: &Self, epsilon: f64) -> bool {
        self.mass.abs_diff_eq(&other.mass, epsilon)
            && self.com.abs_diff_eq(&other.com, epsilon)
            && self.inertia_com.abs_diff_eq(&other.inertia_com, epsilon)
    }
}

fn positive(what: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::NotPositive { what: what.to_owned(), value })
    }
}

/// What is physically wrong with a rotational inertia about the centre of mass (see
/// [`inertia_defect`]). Both are found in real robot files — a point mass written as
/// `0, 0, 3e-6`, a thin mount with moments `0.001, 0.001, 0.01` — and neither makes the dynamics
/// algorithms fail by itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InertiaDefect {
    /// A negative eigenvalue beyond the tolerance: the eigenvalues, ascending, kg·m².
    Indefinite([f64; 3]),
    /// Principal moments (ascending, kg·m²) with `I₁ + I₂ < I₃` beyond the tolerance: no mass
    /// distribution has them.
    TriangleInequality([f64; 3]),
}

impl core::fmt::Display for InertiaDefect {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            InertiaDefect::Indefinite(e) => write!(
                f,
                "rotational inertia is not positive semi-definite (eigenvalues {}, {}, {} kg·m²)",
                Num(e[0]),
                Num(e[1]),
                Num(e[2])
            ),
            InertiaDefect::TriangleInequality(e) => write!(
                f,
                "principal moments {}, {}, {} kg·m² violate the triangle inequality ({} + {} < {})",
                Num(e[0]),
                Num(e[1]),
                Num(e[2]),
                Num(e[0]),
                Num(e[1]),
                Num(e[2])
            ),
        }
    }
}

/// The physical defect of the rotational inertia `i` (kg·m², about the centre of mass), if any:
/// `Ok(None)` when it is symmetric, positive semi-definite and its principal moments obey the
/// triangle inequality, each within [`INERTIA_TOLERANCE`] of its largest entry.
///
/// # Errors
/// [`Error::NotFinite`] for a NaN or infinite entry, [`Error::InvalidInertia`] for a matrix that
/// is not symmetric or too large to analyse.
pub fn inertia_defect(i: &Matrix3<f64>) -> Result<Option<InertiaDefect>> {
    symmetric_defect(i).map(|(_, defect)| defect)
}

/// The symmetrised matrix and its defect.
fn symmetric_defect(i: &Matrix3<f64>) -> Result<(Matrix3<f64>, Option<InertiaDefect>)> {
    for r in 0..3 {
        for c in 0..3 {
            if !i[(r, c)].is_finite() {
                return Err(Error::not_finite(format!("rotational inertia[{r}][{c}]"), i[(r, c)]));
            }
        }
    }
    // Halves first: `i + iᵀ` could overflow for entries near f64::MAX.
    let sym = i * 0.5 + i.transpose() * 0.5;
    let scale = i.abs().max();
    let tol = INERTIA_TOLERANCE * scale;
    let asym = (i - i.transpose()).abs().max();
    if asym > tol {
        return Err(Error::InvalidInertia {
            reason: format!(
                "rotational inertia is not symmetric (largest |Iᵢⱼ − Iⱼᵢ| is {asym:e} kg·m²)"
            ),
        });
    }
    let mut e: [f64; 3] = sym.symmetric_eigenvalues().into();
    e.sort_by(f64::total_cmp);
    if e.iter().any(|x| !x.is_finite()) {
        return Err(Error::InvalidInertia {
            reason: format!(
                "rotational inertia is too large to analyse (eigenvalues {}, {}, {} kg·m²)",
                Num(e[0]),
                Num(e[1]),
                Num(e[2])
            ),
        });
    }
    let defect = if e[0] < -tol {
        Some(InertiaDefect::Indefinite(e))
    } else if e[0] + e[1] < e[2] - tol {
        Some(InertiaDefect::TriangleInequality(e))
    } else {
        None
    };
    Ok((sym, defect))
}

/// Checks a rotational inertia about the centre of mass and returns it symmetrised.
fn check_rotational_inertia(i: &Matrix3<f64>) -> Result<Matrix3<f64>> {
    match symmetric_defect(i)? {
        (sym, None) => Ok(sym),
        (_, Some(defect)) => Err(Error::InvalidInertia { reason: defect.to_string() }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;
    use approx::assert_abs_diff_eq;

    #[test]
    fn the_parallel_axis_theorem_matches_a_cloud_of_point_masses() {
        let mut rng = Rng::seed_from_u64(71);
        for _ in 0..10_000 {
            // Four point masses: inertia about the origin computed directly …
            let points: [(f64, Vector3<f64>); 4] =
                core::array::from_fn(|_| (rng.uniform_range(0.1, 2.0), rng.vector3(-1.0, 1.0)));
            let direct: Matrix3<f64> = points
                .iter()
                .map(|(m, p)| (Matrix3::identity() * p.norm_squared() - p * p.transpose()) * *m)
                .sum();
            // … and by summing the bodies and moving from the centre of mass.
            let total = points
                .iter()
                .map(|(m, p)| Inertia::point_mass(*m, *p).unwrap())
                .fold(Inertia::zero(), |a, b| a + b);
            assert_abs_diff_eq!(total.inertia_origin(), direct, epsilon = 1e-12);
            let back = parallel_axis(&total.inertia_origin(), -total.mass(), total.com());
            assert_abs_diff_eq!(back, *total.inertia_com(), epsilon = 1e-12);
        }
    }

    #[test]
    fn matrix_form_agrees_with_the_operations() {
        let mut rng = Rng::seed_from_u64(72);
        for _ in 0..10_000 {
            let inertia = rng.inertia();
            let (x, v) = (rng.pose(2.0), rng.motion(2.0));
            let m = inertia.matrix();
            assert_abs_diff_eq!(m, m.transpose(), epsilon = 1e-13);
            assert_abs_diff_eq!((&inertia * &v).to_vector6(), m * v.to_vector6(), epsilon = 1e-12);
            assert_abs_diff_eq!(
                inertia.kinetic_energy(&v),
                0.5 * v.to_vector6().dot(&(m * v.to_vector6())),
                epsilon = 1e-11
            );
            // Changing frames: I_A = Ad*_X · I_B · Ad_X⁻¹.
            let moved = x.act_inertia(&inertia).matrix();
            let expected = x.coadjoint_matrix() * m * x.inverse().adjoint_matrix();
            assert_abs_diff_eq!(moved, expected, epsilon = 1e-11);
            assert_abs_diff_eq!(
                x.inv_act_inertia(&x.act_inertia(&inertia)),
                inertia,
                epsilon = 1e-12
            );
            // Momentum transforms like a force.
            let h_a = x.act_inertia(&inertia).mul_motion(&x.act_motion(&v));
            assert_abs_diff_eq!(h_a, x.act_force(&inertia.mul_motion(&v)), epsilon = 1e-11);
        }
    }

    #[test]
    fn summed_inertias_add_their_matrices() {
        let mut rng = Rng::seed_from_u64(73);
        for _ in 0..1000 {
            let (a, b) = (rng.inertia(), rng.pose(1.0).act_inertia(&rng.inertia()));
            assert_abs_diff_eq!((a + b).matrix(), a.matrix() + b.matrix(), epsilon = 1e-12);
        }
        let z = Inertia::zero() + Inertia::zero();
        assert_eq!(z, Inertia::zero());
    }

    #[test]
    fn primitives_have_the_textbook_moments() {
        let b = Inertia::solid_box(12.0, Vector3::new(1.0, 2.0, 3.0)).unwrap();
        assert_eq!(b.inertia_com().diagonal(), Vector3::new(13.0, 10.0, 5.0));
        let c = Inertia::solid_cylinder(2.0, 0.5, 1.0).unwrap();
        assert_abs_diff_eq!(
            c.inertia_com().diagonal(),
            Vector3::new(0.291_666_666_666_666_7, 0.291_666_666_666_666_7, 0.25),
            epsilon = 1e-15
        );
        let s = Inertia::solid_sphere(5.0, 2.0).unwrap();
        assert_eq!(s.inertia_com().diagonal(), Vector3::new(8.0, 8.0, 8.0));
        assert_eq!(
            Inertia::solid_sphere(1.0, 0.0).unwrap_err().to_string(),
            "sphere radius must be positive and finite, got 0"
        );
        assert!(Inertia::solid_box(1.0, Vector3::new(1.0, -1.0, 1.0)).is_err());
    }

    #[test]
    fn invalid_inertias_are_errors_that_say_why() {
        let ok = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 1.0));
        let msg =
            |m: f64, i: Matrix3<f64>| Inertia::new(m, Vector3::zeros(), i).unwrap_err().to_string();
        assert_eq!(msg(-1.0, ok), "invalid inertia: mass is negative (-1 kg)");
        assert_eq!(msg(f64::NAN, ok), "mass is not finite: NaN");
        let mut asym = ok;
        asym[(0, 1)] = 0.1;
        assert!(msg(1.0, asym).contains("not symmetric"));
        let indefinite = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -0.5));
        assert!(
            msg(1.0, indefinite).contains("not positive semi-definite (eigenvalues -0.5, 1, 1")
        );
        let flat = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0));
        assert!(msg(1.0, flat).contains("violate the triangle inequality (1 + 1 < 3)"));
        // Rounded numbers within the tolerance pass and are symmetrised.
        let mut nearly = ok;
        nearly[(0, 1)] = 1e-12;
        let i = Inertia::new(1.0, Vector3::zeros(), nearly).unwrap();
        assert_eq!(i.inertia_com()[(1, 0)], i.inertia_com()[(0, 1)]);
        // Entries near f64::MAX neither overflow into acceptance nor panic.
        let huge = Matrix3::from_diagonal(&Vector3::new(1e308, 1e308, -1e308));
        assert!(Inertia::new(1.0, Vector3::zeros(), huge).is_err());
        // A thin rod (I₁ + I₂ = I₃ exactly) is valid.
        let rod = Matrix3::from_diagonal(&Vector3::new(0.0, 1.0, 1.0));
        assert!(Inertia::new(1.0, Vector3::zeros(), rod).is_ok());
    }
}
