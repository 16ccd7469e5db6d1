//! Rotations in 3-D (SO(3)): the notes' elementary rotations, rotation about an arbitrary axis,
//! the n, o, a columns, and the checked conversion of a 3×3 matrix into a rotation.
//!
//! A rotation `R_AB` maps directions expressed in frame B to the same directions expressed in A:
//! `u_A = R_AB · u_B`. Its columns are B's axes seen in A — the notes' n (normal, x), o
//! (orientation, y) and a (approach, z) vectors.
//!
//! The rotation type is nalgebra's [`Rotation3<f64>`]: a 3×3 matrix that is orthonormal with
//! determinant +1 by construction. Every function here that accepts a plain matrix or a user's
//! axis checks it and returns [`Error`] instead of silently repairing it.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use crate::error::{Error, Result, ensure_all_finite, ensure_finite, ensure_tolerance};

/// Default tolerance on `max |(RᵀR − I)ᵢⱼ|` when a plain matrix is accepted as a rotation.
///
/// It admits matrices typed with six significant digits; a matrix within the tolerance is
/// projected onto the nearest rotation before it is used.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// The largest tolerance [`rotation_from_matrix_with_tolerance`] accepts: beyond it "nearly
/// orthonormal" stops meaning anything and the projection would not be the nearest rotation.
pub const MAX_ROTATION_TOLERANCE: f64 = 1e-2;

/// Elementary rotation about x by `angle` (rad), the notes' R_{x,φ}:
///
/// ```text
/// ⎡1   0    0 ⎤
/// ⎢0  Cφ  −Sφ ⎥
/// ⎣0  Sφ   Cφ ⎦
/// ```
///
/// Positive angles turn y towards z (right-hand rule about +x).
#[inline]
pub fn rot_x(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c))
}

/// Elementary rotation about y by `angle` (rad), the notes' R_{y,θ}:
///
/// ```text
/// ⎡ Cθ  0  Sθ⎤
/// ⎢ 0   1  0 ⎥
/// ⎣−Sθ  0  Cθ⎦
/// ```
///
/// Positive angles turn z towards x.
#[inline]
pub fn rot_y(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c))
}

/// Elementary rotation about z by `angle` (rad), the notes' R_{z,ψ}:
///
/// ```text
/// ⎡Cψ  −Sψ  0⎤
/// ⎢Sψ   Cψ  0⎥
/// ⎣0    0   1⎦
/// ```
///
/// Positive angles turn x towards y.
#[inline]
pub fn rot_z(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0))
}

/// Checks a user's axis and normalises it.
///
/// # Errors
/// [`Error::NotFinite`] for a NaN or infinite component, [`Error::ZeroAxis`] for the zero vector.
/// Any other length is normalised exactly (an axis of length 1e-300 included): the vector is
/// scaled by its largest component before its norm is taken.
pub fn unit_axis(axis: &Vector3<f64>) -> Result<Unit<Vector3<f64>>> {
    ensure_all_finite("axis", axis.as_slice())?;
    // Scaling by the largest component first keeps the norm finite for huge axes and exact for
    // tiny ones.
    let largest = axis.amax();
    let scaled = if largest > 0.0 { axis / largest } else { *axis };
    let norm = scaled.norm() * largest;
    if largest == 0.0 || norm.is_nan() {
        return Err(Error::ZeroAxis { axis: [axis.x, axis.y, axis.z] });
    }
    Ok(Unit::new_normalize(scaled))
}

/// Rotation by `angle` (rad) about an arbitrary `axis` (any length, normalised here), Paul's
/// general rotation transformation Rot(k, θ) in the notes' versine form (eq. 38):
///
/// ```text
/// ⎡kx kx Vθ + Cθ     ky kx Vθ − kz Sθ  kz kx Vθ + ky Sθ⎤
/// ⎢kx ky Vθ + kz Sθ  ky ky Vθ + Cθ     kz ky Vθ − kx Sθ⎥
/// ⎣kx kz Vθ − ky Sθ  ky kz Vθ + kx Sθ  kz kz Vθ + Cθ   ⎦      Vθ = 1 − Cθ = 2 sin²(θ/2)
/// ```
///
/// # Errors
/// [`Error::NotFinite`] for a NaN or infinite angle or axis component, [`Error::ZeroAxis`] for a
/// zero axis.
pub fn rot_axis(axis: &Vector3<f64>, angle: f64) -> Result<Rotation3<f64>> {
    let k = unit_axis(axis)?;
    ensure_finite("angle", angle)?;
    Ok(rot_unit_axis(&k, angle))
}

/// [`rot_axis`] for an axis that is already a unit vector: no checks, no allocation.
#[inline]
pub fn rot_unit_axis(axis: &Unit<Vector3<f64>>, angle: f64) -> Rotation3<f64> {
    let (kx, ky, kz) = (axis.x, axis.y, axis.z);
    let (s, c) = angle.sin_cos();
    // The half-angle form of the versine keeps full precision for small angles.
    let half = (0.5 * angle).sin();
    let v = 2.0 * half * half;
    Rotation3::from_matrix_unchecked(Matrix3::new(
        kx * kx * v + c,
        ky * kx * v - kz * s,
        kz * kx * v + ky * s,
        kx * ky * v + kz * s,
        ky * ky * v + c,
        kz * ky * v - kx * s,
        kx * kz * v - ky * s,
        ky * kz * v + kx * s,
        kz * kz * v + c,
    ))
}

/// The largest entry of `|MᵀM − I|`: zero for an exactly orthonormal matrix.
pub fn orthonormal_deviation(m: &Matrix3<f64>) -> f64 {
    (m.transpose() * m - Matrix3::identity()).abs().max()
}

/// Accepts a plain 3×3 matrix as a rotation if it is one within [`ROTATION_TOLERANCE`].
///
/// # Errors
/// See [`rotation_from_matrix_with_tolerance`].
pub fn rotation_from_matrix(m: &Matrix3<f64>) -> Result<Rotation3<f64>> {
    rotation_from_matrix_with_tolerance(m, ROTATION_TOLERANCE)
}

/// Accepts a plain 3×3 matrix as a rotation: every entry finite, `max |MᵀM − I| ≤ tolerance`
/// and `det M > 0`. The accepted matrix is projected onto the nearest rotation (in the Frobenius
/// norm) so that the result is orthonormal to machine precision.
///
/// # Errors
/// [`Error::NotFinite`] naming `matrix[row][col]`, [`Error::NotOrthonormal`] with the deviation,
/// [`Error::NotProperRotation`] with the determinant (a reflection), [`Error::InvalidTolerance`]
/// for a tolerance outside `[0, MAX_ROTATION_TOLERANCE]`.
pub fn rotation_from_matrix_with_tolerance(
    m: &Matrix3<f64>,
    tolerance: f64,
) -> Result<Rotation3<f64>> {
    ensure_tolerance("rotation tolerance", tolerance, MAX_ROTATION_TOLERANCE)?;
    for r in 0..3 {
        for c in 0..3 {
            let v = m[(r, c)];
            if !v.is_finite() {
                return Err(Error::not_finite(format!("matrix[{r}][{c}]"), v));
            }
        }
    }
    let deviation = orthonormal_deviation(m);
    if deviation.is_nan() || deviation > tolerance {
        return Err(Error::NotOrthonormal { deviation, tolerance });
    }
    let determinant = m.determinant();
    if determinant <= 0.0 {
        return Err(Error::NotProperRotation { determinant });
    }
    Ok(Rotation3::from_matrix_unchecked(orthonormalize(m)))
}

/// Projects a nearly orthonormal matrix onto the nearest orthonormal one by Newton–Schulz steps
/// `X ← X (3I − XᵀX) / 2`, which converge quadratically when `X` starts close.
fn orthonormalize(m: &Matrix3<f64>) -> Matrix3<f64> {
    let mut x = *m;
    for _ in 0..6 {
        let e = x.transpose() * x;
        if (e - Matrix3::identity()).abs().max() <= 4.0 * f64::EPSILON {
            break;
        }
        x = x * (Matrix3::identity() * 3.0 - e) * 0.5;
    }
    x
}

/// The notes' n, o, a vectors of `rotation`: its columns, i.e. the rotated frame's x (normal),
/// y (orientation) and z (approach) axes expressed in the reference frame.
#[inline]
pub fn nao(rotation: &Rotation3<f64>) -> [Vector3<f64>; 3] {
    let m = rotation.matrix();
    [m.column(0).into_owned(), m.column(1).into_owned(), m.column(2).into_owned()]
}

/// Builds a rotation from its n, o, a columns, checked like [`rotation_from_matrix`].
///
/// # Errors
/// As [`rotation_from_matrix`]: the three vectors must be orthonormal and right-handed
/// (`n × o = a`).
pub fn from_nao(n: &Vector3<f64>, o: &Vector3<f64>, a: &Vector3<f64>) -> Result<Rotation3<f64>> {
    rotation_from_matrix(&Matrix3::from_columns(&[*n, *o, *a]))
}

/// The angle (rad, in `[0, π]`) of the rotation that takes `a` to `b`, i.e. of `aᵀ·b`: the
/// geodesic distance on SO(3). Accurate for small and for near-π angles.
#[inline]
pub fn angle_between(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    crate::so3::log(&(a.inverse() * b)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;
    use approx::assert_abs_diff_eq;

    fn is_rotation(r: &Rotation3<f64>) -> bool {
        orthonormal_deviation(r.matrix()) < 1e-14 && (r.matrix().determinant() - 1.0).abs() < 1e-14
    }

    #[test]
    fn elementary_rotations_follow_the_notes_sign_pattern() {
        // The notes' table: R = [+ − +; + + −; − + +] for positive small angles of the
        // composite, and the individual matrices' signs.
        let a = 0.3_f64;
        let (s, c) = a.sin_cos();
        assert_eq!(rot_x(a).matrix(), &Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c));
        assert_eq!(rot_y(a).matrix(), &Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c));
        assert_eq!(rot_z(a).matrix(), &Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0));
        // Right-hand rule: rotating x about z by +90° gives y, y about x gives z, z about y gives x.
        let q = core::f64::consts::FRAC_PI_2;
        assert_abs_diff_eq!(rot_z(q) * Vector3::x(), Vector3::y(), epsilon = 1e-15);
        assert_abs_diff_eq!(rot_x(q) * Vector3::y(), Vector3::z(), epsilon = 1e-15);
        assert_abs_diff_eq!(rot_y(q) * Vector3::z(), Vector3::x(), epsilon = 1e-15);
    }

    #[test]
    fn sign_pattern_table_of_the_elementary_rotations() {
        // The notes' table of signs, [+ − +; + + −; − + +]: for a positive angle below π/2 each
        // non-zero entry of Rx, Ry and Rz has the sign the table gives for its position.
        let table = [[1.0, -1.0, 1.0], [1.0, 1.0, -1.0], [-1.0, 1.0, 1.0]];
        let mut rng = Rng::seed_from_u64(7);
        for _ in 0..1000 {
            let a = rng.uniform_range(0.01, 1.5);
            for r in [rot_x(a), rot_y(a), rot_z(a)] {
                let m = r.into_inner();
                for (i, row) in table.iter().enumerate() {
                    for (j, sign) in row.iter().enumerate() {
                        if m[(i, j)] != 0.0 {
                            assert_eq!(m[(i, j)].signum(), *sign, "entry ({i},{j}) of {m}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn rot_axis_reduces_to_the_elementary_rotations() {
        for &a in &[-2.5, -0.1, 0.0, 1e-9, 0.7, 3.1] {
            assert_abs_diff_eq!(rot_axis(&Vector3::x(), a).unwrap(), rot_x(a), epsilon = 1e-15);
            assert_abs_diff_eq!(rot_axis(&Vector3::y(), a).unwrap(), rot_y(a), epsilon = 1e-15);
            assert_abs_diff_eq!(rot_axis(&Vector3::z(), a).unwrap(), rot_z(a), epsilon = 1e-15);
        }
    }

    #[test]
    fn every_constructor_gives_an_orthonormal_matrix_with_unit_determinant() {
        let mut rng = Rng::seed_from_u64(1);
        for _ in 0..10_000 {
            let a = rng.uniform_range(-10.0, 10.0);
            assert!(is_rotation(&rot_x(a)) && is_rotation(&rot_y(a)) && is_rotation(&rot_z(a)));
            let axis = rng.vector3(-3.0, 3.0);
            assert!(is_rotation(&rot_axis(&axis, a).unwrap()));
            let m = rng.rotation().into_inner()
                + Matrix3::from_fn(|_, _| rng.uniform_range(-1e-7, 1e-7));
            assert!(is_rotation(&rotation_from_matrix(&m).unwrap()));
        }
    }

    #[test]
    fn projection_is_the_nearest_rotation() {
        let mut rng = Rng::seed_from_u64(2);
        for _ in 0..1000 {
            let r = rng.rotation().into_inner();
            let noisy = r + Matrix3::from_fn(|_, _| rng.uniform_range(-1e-7, 1e-7));
            let fixed = rotation_from_matrix(&noisy).unwrap();
            // The nearest orthonormal matrix in the Frobenius norm is U·Vᵀ of the SVD.
            let svd = noisy.svd(true, true);
            let (u, v_t) = (svd.u.unwrap(), svd.v_t.unwrap());
            let gap = (fixed.matrix() - u * v_t).abs().max();
            assert!(gap < 1e-14, "{gap:e}");
            assert!((fixed.matrix() - r).abs().max() < 4e-7);
        }
        // The largest tolerance still converges to machine precision.
        let far = rng.rotation().into_inner() * 1.004;
        let fixed = rotation_from_matrix_with_tolerance(&far, MAX_ROTATION_TOLERANCE).unwrap();
        assert!(orthonormal_deviation(fixed.matrix()) < 1e-15);
        for bad in [f64::NAN, -1.0, 0.5] {
            assert!(matches!(
                rotation_from_matrix_with_tolerance(&far, bad),
                Err(Error::InvalidTolerance { .. })
            ));
        }
    }

    #[test]
    fn bad_matrices_are_errors_with_the_defect() {
        let scaled = Matrix3::identity() * 1.01;
        match rotation_from_matrix(&scaled) {
            Err(Error::NotOrthonormal { deviation, .. }) => {
                assert_abs_diff_eq!(deviation, 0.0201, epsilon = 1e-12)
            }
            other => panic!("{other:?}"),
        }
        let reflection = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        assert_eq!(
            rotation_from_matrix(&reflection),
            Err(Error::NotProperRotation { determinant: -1.0 })
        );
        let mut nan = Matrix3::identity();
        nan[(1, 2)] = f64::NAN;
        let err = rotation_from_matrix(&nan).unwrap_err();
        assert!(err.to_string().contains("matrix[1][2]"), "{err}");
        let err = rotation_from_matrix(&Matrix3::zeros()).unwrap_err();
        assert!(matches!(err, Error::NotOrthonormal { .. }), "{err}");
    }

    #[test]
    fn huge_and_tiny_axes_are_normalised_exactly() {
        // Regression (issue 14): an axis of length 1e-15 was refused as "zero length" although
        // the docs promise any non-zero length.
        for scale in [1e-300, 1e-15, 1e-11, 1e200, 1e307, f64::MAX, f64::MIN_POSITIVE * 1e-10] {
            let r = rot_axis(&(Vector3::new(1.0, 1.0, 1.0) * scale), 1.0).unwrap();
            let unit = rot_axis(&Vector3::new(1.0, 1.0, 1.0), 1.0).unwrap();
            assert!((r.matrix() - unit.matrix()).abs().max() < 1e-15, "{scale}");
        }
    }

    #[test]
    fn bad_axes_and_angles_are_errors() {
        assert_eq!(
            rot_axis(&Vector3::zeros(), 1.0),
            Err(Error::ZeroAxis { axis: [0.0, 0.0, 0.0] })
        );
        let err = rot_axis(&Vector3::new(f64::NAN, 0.0, 1.0), 1.0).unwrap_err();
        assert_eq!(err.to_string(), "axis[0] is not finite: NaN");
        let err = rot_axis(&Vector3::z(), f64::INFINITY).unwrap_err();
        assert_eq!(err.to_string(), "angle is not finite: inf");
    }

    #[test]
    fn nao_columns_round_trip_and_are_right_handed() {
        let mut rng = Rng::seed_from_u64(3);
        for _ in 0..1000 {
            let r = rng.rotation();
            let [n, o, a] = nao(&r);
            assert_abs_diff_eq!(n.cross(&o), a, epsilon = 1e-14);
            assert_abs_diff_eq!(from_nao(&n, &o, &a).unwrap(), r, epsilon = 1e-15);
            assert!(matches!(from_nao(&o, &n, &a), Err(Error::NotProperRotation { .. })));
        }
    }

    #[test]
    fn angle_between_is_accurate_near_zero_and_near_pi() {
        let axis = Unit::new_normalize(Vector3::new(1.0, 2.0, -0.5));
        for &a in &[0.0, 1e-12, 1e-6, 0.5, 3.0, core::f64::consts::PI - 1e-9] {
            let r = rot_unit_axis(&axis, a);
            assert_abs_diff_eq!(angle_between(&Rotation3::identity(), &r), a, epsilon = 1e-14);
        }
    }
}
