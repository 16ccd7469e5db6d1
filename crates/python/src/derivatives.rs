//! The analytical derivatives of the dynamics, with Pinocchio's names and results:
//! `compute_rnea_derivatives`, `compute_aba_derivatives` (both with optional external wrenches)
//! and `compute_generalized_gravity_derivatives`. Derivatives with respect to `q` are with
//! respect to the tangent space (`q ⊕ δ`), so every matrix is nv × nv.

use numpy::PyArray2;
use pyo3::prelude::*;

use linkwork::dynamics;

use crate::dynamics::{external_forces, square};
use crate::errors::OrRaise;
use crate::model::{PyData, PyModel};

/// Three nv × nv matrices.
type Partials<'py> =
    (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// `(∂τ/∂q, ∂τ/∂v, ∂τ/∂a = M)` of `rnea` at `q` (len nq), `v` and `a` (len nv), each nv × nv;
/// `∂τ/∂q` with respect to the tangent space (a free flyer's six body-twist columns). `f_ext`
/// (optional, shape `(njoints, 6)`, row 0 unused): wrenches on the bodies in their joint frames,
/// as in `rnea`. Also in `data.dtau_dq`, `data.dtau_dv`, `data.M`.
#[pyfunction]
#[pyo3(signature = (model, data, q, v, a, f_ext = None))]
pub(crate) fn compute_rnea_derivatives<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    f_ext: Option<&Bound<'py, PyAny>>,
) -> PyResult<Partials<'py>> {
    model.check(data)?;
    let (q, v, a) = (model.q(q)?, model.v(v, "v")?, model.v(a, "a")?);
    let f = f_ext.map(|f| external_forces(model, f)).transpose()?;
    let (m, d) = (&model.model, &mut data.dynamics);
    let (q, v, a) = (q.as_slice(), v.as_slice(), a.as_slice());
    let r = match &f {
        None => dynamics::rnea_derivatives(m, d, q, v, a),
        Some(f) => dynamics::rnea_derivatives_with_external_forces(m, d, q, v, a, f),
    }
    .or_raise()?;
    Ok((square(py, r.dtau_dq)?, square(py, r.dtau_dv)?, square(py, r.dtau_da)?))
}

/// `(∂q̈/∂q, ∂q̈/∂v, ∂q̈/∂τ = M⁻¹)` of forward dynamics (`aba`) at `q` (len nq), `v` and `tau`
/// (len nv), each nv × nv, `∂q̈/∂q` with respect to the tangent space; `f_ext` as in
/// `compute_rnea_derivatives`. Also in `data.ddq_dq`, `data.ddq_dv`, `data.Minv` (and `q̈` in
/// `data.ddq`).
#[pyfunction]
#[pyo3(signature = (model, data, q, v, tau, f_ext = None))]
pub(crate) fn compute_aba_derivatives<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    f_ext: Option<&Bound<'py, PyAny>>,
) -> PyResult<Partials<'py>> {
    model.check(data)?;
    let (q, v, tau) = (model.q(q)?, model.v(v, "v")?, model.v(tau, "tau")?);
    let f = f_ext.map(|f| external_forces(model, f)).transpose()?;
    let (m, d) = (&model.model, &mut data.dynamics);
    let (q, v, tau) = (q.as_slice(), v.as_slice(), tau.as_slice());
    let r = match &f {
        None => dynamics::aba_derivatives(m, d, q, v, tau),
        Some(f) => dynamics::aba_derivatives_with_external_forces(m, d, q, v, tau, f),
    }
    .or_raise()?;
    Ok((square(py, r.ddq_dq)?, square(py, r.ddq_dv)?, square(py, r.ddq_dtau)?))
}

/// `∂g/∂q` (nv × nv, tangent space) of the generalised gravity at `q` (len nq). Also in
/// `data.dg_dq`.
#[pyfunction]
pub(crate) fn compute_generalized_gravity_derivatives<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let q = model.q(q)?;
    let dg = dynamics::gravity_derivatives(&model.model, &mut data.dynamics, q.as_slice());
    square(py, dg.or_raise()?)
}
