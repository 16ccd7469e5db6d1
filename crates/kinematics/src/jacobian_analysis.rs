//! What a Jacobian says about a configuration (lecture 5): manipulability, velocity and force
//! ellipsoids, singularities and the joints involved, the notes' workarounds (task rows,
//! pseudo-inverses, damped least squares), the analytical Jacobian for angle and quaternion
//! rates, and differential motion.
//!
//! These work on a Jacobian the caller computed (6 × n, linear rows first, in the reference the
//! caller chose) and use dense SVDs: they allocate and are meant for analysis, not inner loops.

use linkwork_geometry::{EulerKind, EulerSequence, Matrix3, Pose, Rpy, UnitQuaternion, Vector3};
use nalgebra::{DMatrix, Matrix6xX, SVD};

use crate::error::{Error, Result};

fn dense(j: &Matrix6xX<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(6, j.ncols(), |r, c| j[(r, c)])
}

fn singular_values(m: &DMatrix<f64>) -> Vec<f64> {
    let mut s: Vec<f64> =
        SVD::new(m.clone(), false, false).singular_values.iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

fn yoshikawa(m: &DMatrix<f64>) -> f64 {
    // sqrt(det(J Jᵀ)) = product of the singular values (zero when J has fewer columns than rows).
    let s = singular_values(m);
    if m.ncols() < m.nrows() { 0.0 } else { s.iter().product() }
}

/// Manipulability measures of a Jacobian.
#[derive(Clone, Debug, PartialEq)]
pub struct Manipulability {
    /// Yoshikawa's `w = sqrt(det(J·Jᵀ))` of the whole 6-row Jacobian (0 at a singularity or when
    /// there are fewer than 6 joints).
    pub yoshikawa: f64,
    /// `σ_min / σ_max`, in `[0, 1]`: 1 is isotropic, 0 singular.
    pub inverse_condition: f64,
    /// The smallest of the 6 singular values (of `min(6, n)`); distance to the nearest singularity.
    pub min_singular_value: f64,
    /// Yoshikawa's measure of the 3 translational rows alone.
    pub translational: f64,
    /// Yoshikawa's measure of the 3 rotational rows alone.
    pub rotational: f64,
    /// Singular values, largest first.
    pub singular_values: Vec<f64>,
}

/// The manipulability measures of `j` (6 × n).
pub fn manipulability(j: &Matrix6xX<f64>) -> Manipulability {
    let m = dense(j);
    let s = singular_values(&m);
    let (max, min) = (s.first().copied().unwrap_or(0.0), s.last().copied().unwrap_or(0.0));
    let min = if m.ncols() < 6 { 0.0 } else { min };
    Manipulability {
        yoshikawa: yoshikawa(&m),
        inverse_condition: if max > 0.0 { min / max } else { 0.0 },
        min_singular_value: min,
        translational: yoshikawa(&m.rows(0, 3).into_owned()),
        rotational: yoshikawa(&m.rows(3, 3).into_owned()),
        singular_values: s,
    }
}

/// An ellipsoid: unit principal axes (columns) and radii along them, largest first.
#[derive(Clone, Debug, PartialEq)]
pub struct Ellipsoid {
    /// Principal axes as the columns of a rotation-like matrix.
    pub axes: Matrix3<f64>,
    /// Radii along the axes.
    pub radii: Vector3<f64>,
}

fn ellipsoid(block: &DMatrix<f64>, force: bool) -> Ellipsoid {
    let jjt = block * block.transpose();
    let a = Matrix3::from_fn(|r, c| jjt[(r, c)]);
    let eig = a.symmetric_eigen();
    let mut order = [0usize, 1, 2];
    order.sort_by(|&x, &y| eig.eigenvalues[y].total_cmp(&eig.eigenvalues[x]));
    if force {
        order.reverse();
    }
    let axes = Matrix3::from_columns(&order.map(|k| eig.eigenvectors.column(k).into_owned()));
    let radii = Vector3::from(order.map(|k| {
        let l = eig.eigenvalues[k].max(0.0);
        if force { if l > 0.0 { 1.0 / l.sqrt() } else { f64::INFINITY } } else { l.sqrt() }
    }));
    Ellipsoid { axes, radii }
}

/// Which rows of a Jacobian an ellipsoid describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// Linear velocity (rows 0–2) / force.
    Translational,
    /// Angular velocity (rows 3–5) / torque.
    Rotational,
}

/// The velocity ellipsoid `{J·v : |v| ≤ 1}` of the translational or rotational rows: axes from
/// `J·Jᵀ`, radii `sqrt(λ)` (m/s or rad/s per unit joint speed).
pub fn velocity_ellipsoid(j: &Matrix6xX<f64>, part: Part) -> Ellipsoid {
    let m = dense(j);
    let rows = if part == Part::Translational { 0 } else { 3 };
    ellipsoid(&m.rows(rows, 3).into_owned(), false)
}

/// The force ellipsoid `{f : |Jᵀ·f| ≤ 1}`: the same axes, radii `1/sqrt(λ)` (∞ along a singular
/// direction), largest first.
pub fn force_ellipsoid(j: &Matrix6xX<f64>, part: Part) -> Ellipsoid {
    let m = dense(j);
    let rows = if part == Part::Translational { 0 } else { 3 };
    ellipsoid(&m.rows(rows, 3).into_owned(), true)
}

/// The rank analysis of a Jacobian.
#[derive(Clone, Debug, PartialEq)]
pub struct Singularity {
    /// Numerical rank: singular values above `tolerance`.
    pub rank: usize,
    /// The tolerance used on the singular values.
    pub tolerance: f64,
    /// Singular values, largest first.
    pub singular_values: Vec<f64>,
    /// Velocity coordinates (columns) taking part in the lost directions: those with a weight
    /// above 1e-6 in a null-space vector of `J` (they move without moving the frame) — the
    /// dependent columns.
    pub dependent: Vec<usize>,
    /// Task directions (6-vectors, linear first) the frame cannot move along.
    pub lost_directions: Vec<[f64; 6]>,
}

impl Singularity {
    /// `true` if the Jacobian has lost rank (rank below `min(6, n)`).
    pub fn is_singular(&self, columns: usize) -> bool {
        self.rank < columns.min(6)
    }
}

/// The rank of `j`, its dependent columns and lost task directions, with singular values below
/// `tolerance` counted as zero.
pub fn singularity(j: &Matrix6xX<f64>, tolerance: f64) -> Singularity {
    let m = dense(j);
    let n = m.ncols();
    let svd = SVD::new(m.clone(), true, true);
    let mut idx: Vec<usize> = (0..svd.singular_values.len()).collect();
    idx.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let s: Vec<f64> = idx.iter().map(|&k| svd.singular_values[k]).collect();
    let rank = s.iter().filter(|&&x| x > tolerance).count();
    let mut dependent = Vec::new();
    let mut lost = Vec::new();
    if let (Some(u), Some(v_t)) = (&svd.u, &svd.v_t) {
        for (&k, &sv) in idx.iter().zip(&s) {
            if sv <= tolerance {
                let row = v_t.row(k);
                for c in 0..n {
                    if row[c].abs() > 1e-6 && !dependent.contains(&c) {
                        dependent.push(c);
                    }
                }
                let col = u.column(k);
                lost.push(core::array::from_fn(|r| col[r]));
            }
        }
        // With fewer columns than rows, the directions beyond the columns are lost too (any
        // orthonormal completion of the left singular vectors); they are not listed.
    }
    dependent.sort_unstable();
    Singularity { rank, tolerance, singular_values: s, dependent, lost_directions: lost }
}

/// Where a singularity is, as far as the geometry says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SingularityKind {
    /// Not singular.
    None,
    /// At the workspace boundary: the lost direction is radial (the arm is stretched out or
    /// folded back and cannot move further out or in).
    Boundary,
    /// Inside the workspace (e.g. aligned wrist axes, the wrist centre on the first axis).
    Internal,
}

/// Classifies a singularity of a frame's `LocalWorldAligned` Jacobian: boundary when a lost
/// direction is a translation within 10° of the radial direction from `base_point` (m, world;
/// usually a point on the first joint axis) to the frame origin `p`, internal otherwise.
pub fn classify_singularity(
    report: &Singularity,
    columns: usize,
    base_point: &Vector3<f64>,
    p: &Vector3<f64>,
) -> SingularityKind {
    if !report.is_singular(columns) {
        return SingularityKind::None;
    }
    let radial = p - base_point;
    let radial =
        if radial.norm() > 1e-12 { radial.normalize() } else { return SingularityKind::Internal };
    for d in &report.lost_directions {
        let lin = Vector3::new(d[0], d[1], d[2]);
        let ang = Vector3::new(d[3], d[4], d[5]);
        if lin.norm() > 0.9 * (lin.norm_squared() + ang.norm_squared()).sqrt()
            && lin.normalize().dot(&radial).abs() > 10f64.to_radians().cos()
        {
            return SingularityKind::Boundary;
        }
    }
    SingularityKind::Internal
}

/// The Moore–Penrose pseudo-inverse through the SVD, singular values below `tolerance` dropped
/// (n × 6 for a 6 × n `j`). Works for wide, tall and rank-deficient Jacobians alike.
pub fn pseudo_inverse(j: &DMatrix<f64>, tolerance: f64) -> DMatrix<f64> {
    let svd = SVD::new(j.clone(), true, true);
    svd.pseudo_inverse(tolerance).unwrap_or_else(|_| DMatrix::zeros(j.ncols(), j.nrows()))
}

/// The inverse of a Gram matrix `G = AᵀA` or `AAᵀ` by Cholesky, refused as singular when a pivot
/// is at rounding level (`L_ii² ≤ 1e-12 · max G_jj`): an exactly dependent set of columns computed
/// in floating point rarely gives an exactly zero pivot.
fn invert_gram(g: DMatrix<f64>, what: &str) -> Result<DMatrix<f64>> {
    let scale = g.diagonal().max();
    let singular = || Error::Singular { what: what.into() };
    let c = g.cholesky().ok_or_else(singular)?;
    if c.l_dirty().diagonal().iter().any(|l| l * l <= 1e-12 * scale) {
        return Err(singular());
    }
    Ok(c.inverse())
}

/// The notes' eq. 68, `A⁺ = (Aᵀ·A)⁻¹·Aᵀ`, for a tall `A` with linearly independent columns.
///
/// # Errors
/// [`Error::Singular`] if `AᵀA` is not invertible (dependent columns).
pub fn pseudo_inverse_columns(a: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let inv = invert_gram(a.transpose() * a, "AᵀA (the columns are dependent)")?;
    Ok(inv * a.transpose())
}

/// The notes' eq. 69, `A⁺ = Aᵀ·(A·Aᵀ)⁻¹`, for a wide `A` with linearly independent rows
/// (redundant arms).
///
/// # Errors
/// [`Error::Singular`] if `AAᵀ` is not invertible (dependent rows: a singular configuration).
pub fn pseudo_inverse_rows(a: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let inv = invert_gram(a * a.transpose(), "AAᵀ (the rows are dependent)")?;
    Ok(a.transpose() * inv)
}

/// Damped least squares `Jᵀ·(J·Jᵀ + λ²·𝟙)⁻¹`: a pseudo-inverse that stays bounded (by `1/(2λ)`)
/// at singularities, at the price of a tracking error there.
pub fn damped_least_squares(j: &DMatrix<f64>, lambda: f64) -> DMatrix<f64> {
    let m = j.nrows();
    let a = j * j.transpose() + DMatrix::identity(m, m) * (lambda * lambda);
    let inv = a.cholesky().map(|c| c.inverse()).unwrap_or_else(|| DMatrix::zeros(m, m));
    j.transpose() * inv
}

/// The notes' first workaround for arms with fewer than 6 joints: keep only the task rows that
/// matter (e.g. `[0, 1]` for a planar 2R's x and y), giving a square (or smaller) Jacobian.
///
/// # Panics
/// If a row index is not below 6.
pub fn task_rows(j: &Matrix6xX<f64>, rows: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), j.ncols(), |r, c| j[(rows[r], c)])
}

/// The analytical Jacobian for roll–pitch–yaw rates: `[v; ṙpy] = [𝟙 0; 0 E⁻¹]·J·q̇`, with `J` a
/// `LocalWorldAligned` Jacobian and `E(rpy)` the map `ω = E·ṙpy`.
///
/// # Errors
/// [`Error::Singular`] at gimbal lock (pitch = ±π/2), where `E` is not invertible.
pub fn analytical_jacobian_rpy(j: &Matrix6xX<f64>, rpy: &Rpy) -> Result<DMatrix<f64>> {
    analytical_jacobian_euler(j, EulerSequence::RPY, &rpy.to_array())
}

/// The analytical Jacobian for the rates of Euler angles of `sequence` (rad/s), from a
/// `LocalWorldAligned` Jacobian.
///
/// # Errors
/// [`Error::Singular`] at gimbal lock.
pub fn analytical_jacobian_euler(
    j: &Matrix6xX<f64>,
    sequence: EulerSequence,
    angles: &[f64; 3],
) -> Result<DMatrix<f64>> {
    let axes = sequence.axes();
    let r: [linkwork_geometry::Rotation3<f64>; 3] =
        core::array::from_fn(|k| axes[k].rotation(angles[k]));
    let e = |k: usize| {
        let mut v = Vector3::zeros();
        v[axes[k].index()] = 1.0;
        v
    };
    // ω = Σ (rotation applied before axis k) · e_k · θ̇_k.
    let cols = match sequence.kind() {
        EulerKind::Intrinsic => [e(0), r[0] * e(1), r[0] * r[1] * e(2)],
        EulerKind::Extrinsic => [r[2] * r[1] * e(0), r[2] * e(1), e(2)],
    };
    let em = Matrix3::from_columns(&cols);
    let inv = em.try_inverse().filter(|_| em.determinant().abs() > 1e-12).ok_or_else(|| {
        Error::Singular { what: format!("the {sequence} angle-rate map (gimbal lock)") }
    })?;
    let mut out = dense(j);
    let ang = inv * out.rows(3, 3).into_owned().fixed_rows::<3>(0);
    out.rows_mut(3, 3).copy_from(&ang);
    Ok(out)
}

/// The analytical Jacobian for unit-quaternion rates `[v; q̇]` (7 × n, `q̇ = [ẋ, ẏ, ż, ẇ]`
/// scalar last) at orientation `q`, from a `LocalWorldAligned` Jacobian: `q̇ = ½·ω ⊗ q`.
pub fn analytical_jacobian_quaternion(j: &Matrix6xX<f64>, q: &UnitQuaternion<f64>) -> DMatrix<f64> {
    let (x, y, z, w) = (q.i, q.j, q.k, q.w);
    // d/dt [x y z w] = ½ · G · ω (world-frame ω).
    let g = nalgebra::Matrix4x3::new(w, z, -y, -z, w, x, y, -x, w, -x, -y, -z) * 0.5;
    let m = dense(j);
    let mut out = DMatrix::zeros(7, m.ncols());
    out.rows_mut(0, 3).copy_from(&m.rows(0, 3));
    out.rows_mut(3, 4).copy_from(&(g * m.rows(3, 3)));
    out
}

/// Lecture 4: the differential motion `(d, δ)` of a frame for a differential joint change `dq`
/// (len n): `[d; δ] = J·dq`, expressed as `J` is (e.g. `LocalWorldAligned` gives the base-frame
/// `d`, `δ` of the notes; `Local` gives `T6`'s own ᵀd, ᵀδ).
pub fn differential_motion(j: &Matrix6xX<f64>, dq: &[f64]) -> linkwork_geometry::Motion {
    let v = j * nalgebra::DVector::from_column_slice(dq);
    linkwork_geometry::Motion::new(Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]))
}

/// Expresses a differential motion of the frame at `x_wf` given with world-aligned axes at the
/// frame origin in the frame's own axes (the notes' change of frame for `d`, `δ`).
pub fn to_frame_axes(motion: &linkwork_geometry::Motion, x_wf: &Pose) -> linkwork_geometry::Motion {
    let rt = x_wf.rotation.inverse();
    linkwork_geometry::Motion::new(rt * motion.linear, rt * motion.angular)
}
