//! Rigid-body dynamics: RNEA, CRBA, ABA, M⁻¹, gravity, non-linear effects, Coriolis, the centre
//! of mass, energies and centroidal momentum — Pinocchio's functions and argument order — and
//! batched versions that run over many states without the GIL, on all cores.

use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;

use linkwork::description::Model;
use linkwork::dynamics::{self, Data};
use linkwork::geometry::{Force, Vector3};

use crate::arrays::{mat_out, matrix, rows_out, stack_out, vec_out};
use crate::errors::{OrRaise, dimension};
use crate::model::{PyData, PyModel};

pub(crate) fn external_forces(model: &PyModel, f_ext: &Bound<'_, PyAny>) -> PyResult<Vec<Force>> {
    let n = model.model.njoints();
    let f = matrix(f_ext, "f_ext", Some((6, &|| "[fx, fy, fz, tx, ty, tz] per joint".to_owned())))?;
    if f.rows != n {
        return Err(dimension(format!(
            "f_ext has {} rows, expected njoints = {n} of \"{}\" (row 0, the universe, is unused)",
            f.rows,
            model.model.name()
        )));
    }
    Ok((0..n)
        .map(|i| {
            let r = f.row(i);
            Force {
                linear: Vector3::new(r[0], r[1], r[2]),
                angular: Vector3::new(r[3], r[4], r[5]),
            }
        })
        .collect())
}

/// With external wrenches: `rnea_with_external_forces` or `aba_with_external_forces`.
type ForcedKernel = for<'d> fn(
    &Model,
    &'d mut Data,
    &[f64],
    &[f64],
    &[f64],
    &[Force],
) -> dynamics::Result<&'d linkwork::geometry::nalgebra::DVector<f64>>;

/// One `(q, v, x) -> y` call (`x` named `x_name`), through `forced` when `f_ext` is given.
#[allow(clippy::too_many_arguments)]
fn state_call<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    [q, v, x]: [&Bound<'py, PyAny>; 3],
    x_name: &str,
    f_ext: Option<&Bound<'py, PyAny>>,
    plain: StateKernel,
    forced: ForcedKernel,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    model.check(data)?;
    let (q, v, x) = (model.q(q)?, model.v(v, "v")?, model.v(x, x_name)?);
    let (m, d) = (&model.model, &mut data.dynamics);
    let (q, v, x) = (q.as_slice(), v.as_slice(), x.as_slice());
    let y = match f_ext {
        None => plain(m, d, q, v, x),
        Some(f) => forced(m, d, q, v, x, &external_forces(model, f)?),
    }
    .or_raise()?;
    Ok(vec_out(py, y.as_slice()))
}

/// `τ = M(q) a + C(q, v) v + g(q)` (N·m or N, len nv) for `q` (len nq), `v` and `a` (len nv).
/// `f_ext` (optional, shape `(njoints, 6)`, row 0 unused): the wrench `[f; τ]` the environment
/// applies to each body, in its joint frame, as in Pinocchio. Also in `data.tau`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, a, f_ext = None))]
pub(crate) fn rnea<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    f_ext: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (plain, forced) = (dynamics::rnea, dynamics::rnea_with_external_forces);
    state_call(py, model, data, [q, v, a], "a", f_ext, plain, forced)
}

/// `q̈ = M(q)⁻¹ (τ − C(q, v) v − g(q))` (len nv) by the articulated-body algorithm, for `q` (len
/// nq), `v` and `tau` (len nv), with external wrenches `f_ext` as in `rnea`. Also in
/// `data.ddq`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, tau, f_ext = None))]
pub(crate) fn aba<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    f_ext: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (plain, forced) = (dynamics::aba, dynamics::aba_with_external_forces);
    state_call(py, model, data, [q, v, tau], "tau", f_ext, plain, forced)
}

/// The same `q̈` as `aba`, by CRBA and the sparse factorisation of `M` (faster when `M` is
/// needed too; leaves `data.M` and `data.nle`).
#[pyfunction]
pub(crate) fn forward_dynamics<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    model.check(data)?;
    let (q, v, tau) = (model.q(q)?, model.v(v, "v")?, model.v(tau, "tau")?);
    let ddq = dynamics::forward_dynamics(
        &model.model,
        &mut data.dynamics,
        q.as_slice(),
        v.as_slice(),
        tau.as_slice(),
    )
    .or_raise()?;
    Ok(vec_out(py, ddq.as_slice()))
}

pub(crate) fn square<'py>(
    py: Python<'py>,
    m: &linkwork::geometry::nalgebra::DMatrix<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    mat_out(py, m.nrows(), m.ncols(), m.as_slice())
}

/// The joint-space mass matrix `M(q)` (nv × nv, symmetric, both triangles) by the composite
/// rigid-body algorithm. Also in `data.M`.
#[pyfunction]
pub(crate) fn crba<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let q = model.q(q)?;
    square(py, dynamics::crba(&model.model, &mut data.dynamics, q.as_slice()).or_raise()?)
}

/// `M(q)⁻¹` (nv × nv) by the sparse factorisation. Also in `data.Minv`.
#[pyfunction]
pub(crate) fn compute_minverse<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let q = model.q(q)?;
    square(
        py,
        dynamics::inverse_mass_matrix(&model.model, &mut data.dynamics, q.as_slice()).or_raise()?,
    )
}

/// `C(q, v) v + g(q)` (len nv). Also in `data.nle`.
#[pyfunction]
pub(crate) fn nonlinear_effects<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    model.check(data)?;
    let (q, v) = (model.q(q)?, model.v(v, "v")?);
    let nle =
        dynamics::nonlinear_effects(&model.model, &mut data.dynamics, q.as_slice(), v.as_slice())
            .or_raise()?;
    Ok(vec_out(py, nle.as_slice()))
}

/// The gravity torques `g(q)` (len nv). Also in `data.g`.
#[pyfunction]
pub(crate) fn compute_generalized_gravity<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    model.check(data)?;
    let q = model.q(q)?;
    let g = dynamics::gravity(&model.model, &mut data.dynamics, q.as_slice()).or_raise()?;
    Ok(vec_out(py, g.as_slice()))
}

/// The Coriolis matrix `C(q, v)` (nv × nv) with `Ṁ − 2C` skew-symmetric (Pinocchio's choice).
#[pyfunction]
pub(crate) fn compute_coriolis_matrix<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let (q, v) = (model.q(q)?, model.v(v, "v")?);
    square(
        py,
        dynamics::coriolis_matrix(&model.model, &mut data.dynamics, q.as_slice(), v.as_slice())
            .or_raise()?,
    )
}

/// The centre of mass (m, world frame, len 3) at `q`; with `v` its velocity and with `a` its
/// acceleration are computed too (`data.com`; returned: the position).
#[pyfunction]
#[pyo3(signature = (model, data, q, v = None, a = None))]
pub(crate) fn center_of_mass<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    v: Option<&Bound<'py, PyAny>>,
    a: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    model.check(data)?;
    let q = model.q(q)?;
    let m = &model.model;
    let d = &mut data.dynamics;
    match (v, a) {
        (None, None) => {
            dynamics::center_of_mass(m, d, q.as_slice()).or_raise()?;
        }
        (Some(v), None) => {
            let v = model.v(v, "v")?;
            dynamics::center_of_mass_velocity(m, d, q.as_slice(), v.as_slice()).or_raise()?;
        }
        (Some(v), Some(a)) => {
            let (v, a) = (model.v(v, "v")?, model.v(a, "a")?);
            dynamics::center_of_mass_acceleration(m, d, q.as_slice(), v.as_slice(), a.as_slice())
                .or_raise()?;
        }
        (None, Some(_)) => {
            return Err(pyo3::exceptions::PyValueError::new_err("an acceleration needs v too"));
        }
    }
    Ok(vec_out(py, data.dynamics.com.as_slice()))
}

/// The velocity (m/s, world frame, len 3) of the centre of mass after `center_of_mass` with `v`.
#[pyfunction]
pub(crate) fn center_of_mass_velocity<'py>(
    py: Python<'py>,
    data: &PyData,
) -> Bound<'py, PyArray1<f64>> {
    vec_out(py, data.dynamics.com_velocity.as_slice())
}

/// The acceleration (m/s², world frame, len 3) of the centre of mass after `center_of_mass`
/// with `v` and `a`.
#[pyfunction]
pub(crate) fn center_of_mass_acceleration<'py>(
    py: Python<'py>,
    data: &PyData,
) -> Bound<'py, PyArray1<f64>> {
    vec_out(py, data.dynamics.com_acceleration.as_slice())
}

/// The centre-of-mass Jacobian (3 × nv, world frame): `ċ = J_c v`.
#[pyfunction]
pub(crate) fn jacobian_center_of_mass<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let q = model.q(q)?;
    let j = dynamics::center_of_mass_jacobian(&model.model, &mut data.dynamics, q.as_slice())
        .or_raise()?;
    mat_out(py, 3, j.ncols(), j.as_slice())
}

/// The kinetic energy `½ vᵀ M(q) v` (J).
#[pyfunction]
pub(crate) fn compute_kinetic_energy(
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    model.check(data)?;
    let (q, v) = (model.q(q)?, model.v(v, "v")?);
    dynamics::kinetic_energy(&model.model, &mut data.dynamics, q.as_slice(), v.as_slice())
        .or_raise()
}

/// The potential energy in the model's gravity (J, zero at the world origin's height).
#[pyfunction]
pub(crate) fn compute_potential_energy(
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    model.check(data)?;
    let q = model.q(q)?;
    dynamics::potential_energy(&model.model, &mut data.dynamics, q.as_slice()).or_raise()
}

/// The centroidal momentum matrix `A_g(q)` (6 × nv, rows `[linear; angular]` about the centre of
/// mass, world axes): `h_g = A_g v`.
#[pyfunction]
pub(crate) fn compute_centroidal_map<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let q = model.q(q)?;
    let a = dynamics::centroidal_momentum_matrix(&model.model, &mut data.dynamics, q.as_slice())
        .or_raise()?;
    mat_out(py, 6, a.ncols(), a.as_slice())
}

/// The centroidal momentum `h_g` (len 6: linear momentum kg·m/s, then angular momentum about the
/// centre of mass kg·m²/s, world axes).
#[pyfunction]
pub(crate) fn compute_centroidal_momentum<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    model.check(data)?;
    let (q, v) = (model.q(q)?, model.v(v, "v")?);
    let h =
        dynamics::centroidal_momentum(&model.model, &mut data.dynamics, q.as_slice(), v.as_slice())
            .or_raise()?;
    let (l, k) = (h.linear, h.angular);
    Ok(vec_out(py, &[l.x, l.y, l.z, k.x, k.y, k.z]))
}

/// The rows of a batch: `(B, len)` checked, copied (the GIL is released while they are read).
fn batch_rows(
    obj: &Bound<'_, PyAny>,
    what: &str,
    len: usize,
    expected: &dyn Fn() -> String,
) -> PyResult<(usize, Vec<f64>)> {
    let m = matrix(obj, what, Some((len, expected)))?;
    Ok((m.rows, m.as_slice().to_vec()))
}

/// Runs `kernel(data, b)` for b in 0..rows over `threads` threads (each with its own Data),
/// results of `width` values per case, in order.
fn over_batch<F>(
    model: &PyModel,
    rows: usize,
    width: usize,
    threads: usize,
    kernel: F,
) -> dynamics::Result<Vec<f64>>
where
    F: Fn(&mut Data, usize, &mut [f64]) -> dynamics::Result<()> + Sync,
{
    let mut out = vec![0.0; rows * width];
    if rows == 0 || width == 0 {
        return Ok(out);
    }
    // At most one thread per case, and no more than 256 (a thread costs its stack).
    let threads = threads.clamp(1, rows.min(256));
    let per = rows.div_ceil(threads);
    let m = &model.model;
    std::thread::scope(|s| {
        let handles: Vec<_> = out
            .chunks_mut(per * width)
            .enumerate()
            .map(|(k, chunk)| {
                let kernel = &kernel;
                s.spawn(move || -> dynamics::Result<()> {
                    let mut data = Data::new(m);
                    for (i, case) in chunk.chunks_mut(width).enumerate() {
                        kernel(&mut data, k * per + i, case)?;
                    }
                    Ok(())
                })
            })
            .collect();
        handles.into_iter().try_for_each(|h| {
            h.join().unwrap_or_else(|_| {
                Err(dynamics::Error::Invalid { reason: "a worker thread panicked".into() })
            })
        })
    })?;
    Ok(out)
}

/// Row `i` of a row-major batch with rows of `n`.
fn row(x: &[f64], i: usize, n: usize) -> &[f64] {
    &x[i * n..(i + 1) * n]
}

fn threads_arg(threads: Option<usize>) -> usize {
    threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// The kernel of a `(q, v, x) -> y` batch: `rnea` (x = a) or `aba` (x = tau).
type StateKernel = for<'d> fn(
    &Model,
    &'d mut Data,
    &[f64],
    &[f64],
    &[f64],
) -> dynamics::Result<&'d linkwork::geometry::nalgebra::DVector<f64>>;

/// `kernel` for every row of `qs` (shape `(B, nq)`), `vs` and `xs` (shape `(B, nv)`, the
/// third argument named `x_name`): the results, shape `(B, nv)`, computed without the GIL on
/// `threads` threads.
fn state_batch<'py>(
    py: Python<'py>,
    model: &PyModel,
    [qs, vs, xs]: [&Bound<'py, PyAny>; 3],
    x_name: &str,
    threads: Option<usize>,
    kernel: StateKernel,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (nq, nv) = (model.model.nq(), model.model.nv());
    let (b, q) = batch_rows(qs, "qs", nq, &|| model.nq_of())?;
    let (bv, v) = batch_rows(vs, "vs", nv, &|| model.nv_of())?;
    let (bx, x) = batch_rows(xs, x_name, nv, &|| model.nv_of())?;
    same_rows(&[("qs", b), ("vs", bv), (x_name, bx)])?;
    let m = &model.model;
    let out = py.detach(|| {
        over_batch(model, b, nv, threads_arg(threads), |data, i, out| {
            let y = kernel(m, data, row(&q, i, nq), row(&v, i, nv), row(&x, i, nv))?;
            out.copy_from_slice(y.as_slice());
            Ok(())
        })
    });
    rows_out(py, b, nv, out.or_raise()?)
}

/// `rnea` for every row of `qs` (shape `(B, nq)`), `vs` and `as_` (shape `(B, nv)`): the
/// torques, shape `(B, nv)`. Runs without the GIL on `threads` threads (default: all cores).
#[pyfunction]
#[pyo3(signature = (model, qs, vs, as_, threads = None))]
pub(crate) fn rnea_batch<'py>(
    py: Python<'py>,
    model: &PyModel,
    qs: &Bound<'py, PyAny>,
    vs: &Bound<'py, PyAny>,
    as_: &Bound<'py, PyAny>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    state_batch(py, model, [qs, vs, as_], "as_", threads, dynamics::rnea)
}

/// `aba` for every row of `qs`, `vs` and `taus`: the accelerations, shape `(B, nv)`. Runs
/// without the GIL on `threads` threads (default: all cores).
#[pyfunction]
#[pyo3(signature = (model, qs, vs, taus, threads = None))]
pub(crate) fn aba_batch<'py>(
    py: Python<'py>,
    model: &PyModel,
    qs: &Bound<'py, PyAny>,
    vs: &Bound<'py, PyAny>,
    taus: &Bound<'py, PyAny>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    state_batch(py, model, [qs, vs, taus], "taus", threads, dynamics::aba)
}

/// `crba` for every row of `qs`: the mass matrices, shape `(B, nv, nv)`. Runs without the GIL
/// on `threads` threads (default: all cores).
#[pyfunction]
#[pyo3(signature = (model, qs, threads = None))]
pub(crate) fn crba_batch<'py>(
    py: Python<'py>,
    model: &PyModel,
    qs: &Bound<'py, PyAny>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let (nq, nv) = (model.model.nq(), model.model.nv());
    let (b, q) = batch_rows(qs, "qs", nq, &|| model.nq_of())?;
    let m = &model.model;
    let out = py.detach(|| {
        over_batch(model, b, nv * nv, threads_arg(threads), |data, i, out| {
            let mass = dynamics::crba(m, data, &q[i * nq..(i + 1) * nq])?;
            // Symmetric: column-major equals row-major.
            out.copy_from_slice(mass.as_slice());
            Ok(())
        })
    });
    stack_out(py, (b, nv, nv), out.or_raise()?)
}

fn same_rows(batches: &[(&str, usize)]) -> PyResult<()> {
    if let Some(&(first, n)) = batches.first()
        && let Some(&(other, m)) = batches.iter().find(|(_, m)| *m != n)
    {
        return Err(dimension(format!("{first} has {n} rows but {other} has {m}")));
    }
    Ok(())
}
