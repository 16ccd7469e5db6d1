//! The analytical derivatives of the dynamics, with Pinocchio's names and results:
//! `compute_rnea_derivatives`, `compute_aba_derivatives` (both with optional external wrenches)
//! and `compute_generalized_gravity_derivatives`. Derivatives with respect to `q` are with
//! respect to the tangent space (`q ⊕ δ`), so every matrix is nv × nv.

use numpy::PyArray2;
use pyo3::prelude::*;

use linkwork::dynamics;

use crate::arrays::mat_out;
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

/// The pass of the forward-kinematics derivatives at `q` (len nq), `v` and `a` (len nv), kept in
/// `data` for `get_frame_velocity_derivatives` and `get_frame_acceleration_derivatives` (any
/// number of frames, until another dynamics call on `data`).
#[pyfunction]
pub(crate) fn compute_forward_kinematics_derivatives(
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    a: &Bound<'_, PyAny>,
) -> PyResult<()> {
    model.check(data)?;
    let (q, v, a) = (model.q(q)?, model.v(v, "v")?, model.v(a, "a")?);
    let (m, d) = (&model.model, &mut data.dynamics);
    dynamics::forward_kinematics_derivatives(m, d, q.as_slice(), v.as_slice(), a.as_slice())
        .or_raise()
}

/// Frame `frame`'s derivatives in `reference` from the last pass.
fn frame_partials(
    model: &PyModel,
    data: &PyData,
    frame: &Bound<'_, PyAny>,
    reference: &Bound<'_, PyAny>,
) -> PyResult<dynamics::FrameDerivatives> {
    model.check(data)?;
    let frame = model.frame(frame)?;
    let reference = crate::kinematics::reference(reference)?;
    let mut out = dynamics::FrameDerivatives::new(&model.model);
    dynamics::frame_derivatives(&model.model, &data.dynamics, frame, reference, &mut out)
        .or_raise()?;
    Ok(out)
}

/// A 6 × nv matrix out.
fn six<'py>(
    py: Python<'py>,
    m: &linkwork::geometry::nalgebra::Matrix6xX<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    mat_out(py, 6, m.ncols(), m.as_slice())
}

/// `(∂v/∂q, ∂v/∂v)` (each 6 × nv, rows `[v; ω]`) of frame `frame` (index or name) in `reference`
/// (`ReferenceFrame` or `"local"`, `"world"`, `"local_world_aligned"`), after
/// `compute_forward_kinematics_derivatives`; `∂v/∂q` with respect to the tangent space. LOCAL
/// and WORLD are the exact derivatives; LOCAL_WORLD_ALIGNED is, as Pinocchio's, the world
/// derivative moved to the frame's origin held fixed.
#[pyfunction]
pub(crate) fn get_frame_velocity_derivatives<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &PyData,
    frame: &Bound<'py, PyAny>,
    reference: &Bound<'py, PyAny>,
) -> PyResult<Partials2<'py>> {
    let d = frame_partials(model, data, frame, reference)?;
    Ok((six(py, &d.dv_dq)?, six(py, &d.dv_dv)?))
}

/// `(∂v/∂q, ∂a/∂q, ∂a/∂v, ∂a/∂a)` (each 6 × nv) of frame `frame`'s spatial velocity and
/// acceleration (without gravity) in `reference`, after `compute_forward_kinematics_derivatives`,
/// as Pinocchio's `getFrameAccelerationDerivatives`.
#[pyfunction]
pub(crate) fn get_frame_acceleration_derivatives<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &PyData,
    frame: &Bound<'py, PyAny>,
    reference: &Bound<'py, PyAny>,
) -> PyResult<Partials4<'py>> {
    let d = frame_partials(model, data, frame, reference)?;
    Ok((six(py, &d.dv_dq)?, six(py, &d.da_dq)?, six(py, &d.da_dv)?, six(py, &d.da_da)?))
}

/// Two 6 × nv matrices.
type Partials2<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// Four 6 × nv matrices.
type Partials4<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
);

/// `∂ċ/∂q` (3 × nv, world axes, tangent space) of the centre-of-mass velocity at `q` (len nq)
/// and `v` (len nv); `∂ċ/∂v` is `jacobian_center_of_mass`. (Pinocchio's
/// `getCenterOfMassVelocityDerivatives(model, data)` reads the state of a previous
/// `centerOfMass(model, data, q, v)`; here the state is passed.) Also in `data.dvcom_dq`.
#[pyfunction]
pub(crate) fn center_of_mass_velocity_derivatives<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let (q, v) = (model.q(q)?, model.v(v, "v")?);
    let d = dynamics::center_of_mass_velocity_derivatives(
        &model.model,
        &mut data.dynamics,
        q.as_slice(),
        v.as_slice(),
    )
    .or_raise()?;
    mat_out(py, 3, d.ncols(), d.as_slice())
}

/// `(∂h_G/∂q, ∂ḣ_G/∂q, ∂ḣ_G/∂v, ∂ḣ_G/∂a)` (each 6 × nv, linear rows first, about the centre of
/// mass in world axes; `ḣ_G` without gravity) at `q` (len nq), `v` and `a` (len nv), as
/// Pinocchio's `computeCentroidalDynamicsDerivatives`; `∂ḣ_G/∂a = ∂h_G/∂v = A_G`.
#[pyfunction]
pub(crate) fn compute_centroidal_dynamics_derivatives<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
) -> PyResult<Partials4<'py>> {
    model.check(data)?;
    let (q, v, a) = (model.q(q)?, model.v(v, "v")?, model.v(a, "a")?);
    let (m, d) = (&model.model, &mut data.dynamics);
    let r =
        dynamics::centroidal_dynamics_derivatives(m, d, q.as_slice(), v.as_slice(), a.as_slice())
            .or_raise()?;
    Ok((six(py, r.dh_dq)?, six(py, r.dhdot_dq)?, six(py, r.dhdot_dv)?, six(py, r.dhdot_da)?))
}
