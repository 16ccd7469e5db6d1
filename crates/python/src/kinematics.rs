//! Forward kinematics, frame placements, Jacobians (every reference frame) and inverse
//! kinematics (closed-form all-solutions and numerical), with Pinocchio's argument order
//! `f(model, data, q, …)`.

use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;

use linkwork::geometry::Pose;
use linkwork::kinematics::analytic::ClosedForm;
use linkwork::kinematics::ik::{IkMethod, IkOptions, IkSolver, NullSpace, Search};
use linkwork::kinematics::{self, Reference};

use crate::arrays::{Floats, mat_out, pose, pose_out, poses, rows_out, stack_out, vec_out};
use crate::errors::{OrRaise, dimension};
use crate::model::{PyData, PyModel};

/// Where a Jacobian's (or a velocity's) columns are taken and in which axes, as Pinocchio's
/// `ReferenceFrame`. Rows are linear first, `[v; ω]`.
#[pyclass(module = "linkwork", name = "ReferenceFrame", eq, eq_int, frozen)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(non_camel_case_types, clippy::upper_case_acronyms)]
pub(crate) enum PyReference {
    /// At the world origin, world axes (the spatial velocity).
    WORLD = 0,
    /// At the frame origin, the frame's axes (the body velocity).
    LOCAL = 1,
    /// At the frame origin, world axes (the classic geometric Jacobian, the Robotics Toolbox's
    /// `jacob0`).
    LOCAL_WORLD_ALIGNED = 2,
}

/// A reference given as a `ReferenceFrame` or one of the strings `"world"`, `"local"`,
/// `"local_world_aligned"`.
pub(crate) fn reference(obj: &Bound<'_, PyAny>) -> PyResult<Reference> {
    if let Ok(r) = obj.cast::<PyReference>() {
        return Ok(match r.get() {
            PyReference::WORLD => Reference::World,
            PyReference::LOCAL => Reference::Local,
            PyReference::LOCAL_WORLD_ALIGNED => Reference::LocalWorldAligned,
        });
    }
    match obj.extract::<String>().as_deref() {
        Ok("world" | "WORLD") => Ok(Reference::World),
        Ok("local" | "LOCAL") => Ok(Reference::Local),
        Ok("local_world_aligned" | "LOCAL_WORLD_ALIGNED") => Ok(Reference::LocalWorldAligned),
        _ => Err(pyo3::exceptions::PyValueError::new_err(format!(
            "reference must be linkwork.WORLD, LOCAL or LOCAL_WORLD_ALIGNED (or \"world\", \
             \"local\", \"local_world_aligned\"), got {obj}"
        ))),
    }
}

/// An optional reference argument; Pinocchio's default, `LOCAL`, when absent.
fn reference_or_local(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Reference> {
    Ok(obj.map(reference).transpose()?.unwrap_or(Reference::Local))
}

fn checked_q<'py>(model: &PyModel, q: &Bound<'py, PyAny>) -> PyResult<Floats<'py>> {
    let q = model.q(q)?;
    kinematics::check_configuration(&model.model, q.as_slice()).or_raise()?;
    Ok(q)
}

/// Joint placements for `q` (len nq) into `data.oMi`; with `v` (len nv) the body velocities and
/// with `a` (len nv) the accelerations too.
#[pyfunction]
#[pyo3(signature = (model, data, q, v = None, a = None))]
pub(crate) fn forward_kinematics(
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'_, PyAny>,
    v: Option<&Bound<'_, PyAny>>,
    a: Option<&Bound<'_, PyAny>>,
) -> PyResult<()> {
    model.check(data)?;
    let q = checked_q(model, q)?;
    let m = &model.model;
    match (v, a) {
        (None, None) => kinematics::forward_kinematics(m, &mut data.kin, q.as_slice()),
        (Some(v), None) => {
            let v = model.v(v, "v")?;
            kinematics::forward_kinematics_velocity(m, &mut data.kin, q.as_slice(), v.as_slice());
        }
        (Some(v), Some(a)) => {
            let (v, a) = (model.v(v, "v")?, model.v(a, "a")?);
            kinematics::forward_kinematics_acceleration(
                m,
                &mut data.kin,
                q.as_slice(),
                v.as_slice(),
                a.as_slice(),
            );
        }
        (None, Some(_)) => {
            return Err(pyo3::exceptions::PyValueError::new_err("an acceleration needs v too"));
        }
    }
    Ok(())
}

/// Frame placements (`data.oMf`) from the joint placements of the last `forward_kinematics`.
#[pyfunction]
pub(crate) fn update_frame_placements(model: &PyModel, data: &mut PyData) -> PyResult<()> {
    model.check(data)?;
    kinematics::update_frame_placements(&model.model, &mut data.kin);
    Ok(())
}

/// `forward_kinematics` then `update_frame_placements`: every frame's placement for `q`.
#[pyfunction]
pub(crate) fn frames_forward_kinematics(
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'_, PyAny>,
) -> PyResult<()> {
    model.check(data)?;
    let q = checked_q(model, q)?;
    kinematics::forward_kinematics_frames(&model.model, &mut data.kin, q.as_slice());
    Ok(())
}

/// The world placement (4x4) of frame `frame` (index or name) from the joint placements of the
/// last `forward_kinematics`.
#[pyfunction]
pub(crate) fn frame_placement<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &PyData,
    frame: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let frame = model.frame(frame)?;
    pose_out(py, &kinematics::frame_pose(&model.model, &data.kin, frame))
}

/// `forward_kinematics` for `q` (len nq), then the world placement (4x4) of frame `frame`.
#[pyfunction]
pub(crate) fn compute_frame_placement<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let frame = model.frame(frame)?;
    let q = checked_q(model, q)?;
    kinematics::forward_kinematics(&model.model, &mut data.kin, q.as_slice());
    pose_out(py, &kinematics::frame_pose(&model.model, &data.kin, frame))
}

fn jacobian_out<'py>(py: Python<'py>, data: &PyData) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let j = &data.jacobian;
    mat_out(py, 6, j.ncols(), j.as_slice())
}

/// The Jacobian (6 × nv, rows `[v; ω]`) of frame `frame` at `q` in `reference` (default
/// `LOCAL`, as Pinocchio): one call of forward kinematics and the frame's columns.
#[pyfunction]
#[pyo3(signature = (model, data, q, frame, reference = None))]
pub(crate) fn compute_frame_jacobian<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
    reference: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let frame = model.frame(frame)?;
    let r = reference_or_local(reference)?;
    let q = checked_q(model, q)?;
    let d = &mut *data;
    kinematics::compute_frame_jacobian(
        &model.model,
        &mut d.kin,
        q.as_slice(),
        frame,
        r,
        &mut d.jacobian,
    );
    jacobian_out(py, data)
}

/// Every joint's Jacobian columns at `q` (world frame), for `get_frame_jacobian` and
/// `get_joint_jacobian`.
#[pyfunction]
pub(crate) fn compute_joint_jacobians(
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'_, PyAny>,
) -> PyResult<()> {
    model.check(data)?;
    let q = checked_q(model, q)?;
    kinematics::compute_joint_jacobians(&model.model, &mut data.kin, q.as_slice());
    Ok(())
}

/// The Jacobian (6 × nv) of frame `frame` in `reference` (default `LOCAL`) from the last
/// `compute_joint_jacobians`.
#[pyfunction]
#[pyo3(signature = (model, data, frame, reference = None))]
pub(crate) fn get_frame_jacobian<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    frame: &Bound<'py, PyAny>,
    reference: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let frame = model.frame(frame)?;
    let r = reference_or_local(reference)?;
    let d = &mut *data;
    kinematics::frame_jacobian(&model.model, &d.kin, frame, r, &mut d.jacobian);
    jacobian_out(py, data)
}

/// The Jacobian (6 × nv) of joint `joint` (index or name) in `reference` (default `LOCAL`) from
/// the last `compute_joint_jacobians`.
#[pyfunction]
#[pyo3(signature = (model, data, joint, reference = None))]
pub(crate) fn get_joint_jacobian<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    joint: &Bound<'py, PyAny>,
    reference: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let joint = model.joint(joint)?;
    let r = reference_or_local(reference)?;
    let d = &mut *data;
    kinematics::joint_jacobian(&model.model, &d.kin, joint, r, &mut d.jacobian);
    jacobian_out(py, data)
}

/// `dJ/dt` (6 × nv) of frame `frame` at `(q, v)` in `reference` (default `LOCAL`).
#[pyfunction]
#[pyo3(signature = (model, data, q, v, frame, reference = None))]
pub(crate) fn frame_jacobian_time_variation<'py>(
    py: Python<'py>,
    model: &PyModel,
    data: &mut PyData,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
    reference: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    model.check(data)?;
    let frame = model.frame(frame)?;
    let r = reference_or_local(reference)?;
    let q = checked_q(model, q)?;
    let v = model.v(v, "v")?;
    let d = &mut *data;
    kinematics::compute_joint_jacobians_time_variation(
        &model.model,
        &mut d.kin,
        q.as_slice(),
        v.as_slice(),
    );
    kinematics::frame_jacobian_time_variation(&model.model, &d.kin, frame, r, &mut d.jacobian);
    jacobian_out(py, data)
}

/// `q ⊕ v`: the configuration reached from `q` (len nq) moving with `v` (len nv) for one second
/// (quaternions of free flyers stay unit).
#[pyfunction]
pub(crate) fn integrate<'py>(
    py: Python<'py>,
    model: &PyModel,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let q = checked_q(model, q)?;
    let v = model.v(v, "v")?;
    let mut out = vec![0.0; model.model.nq()];
    kinematics::integrate(&model.model, q.as_slice(), v.as_slice(), &mut out);
    Ok(vec_out(py, &out))
}

/// `q1 ⊖ q0`: the velocity (len nv) that moves `q0` to `q1` in one second.
#[pyfunction]
pub(crate) fn difference<'py>(
    py: Python<'py>,
    model: &PyModel,
    q0: &Bound<'py, PyAny>,
    q1: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let q0 = checked_q(model, q0)?;
    let q1 = checked_q(model, q1)?;
    let mut out = vec![0.0; model.model.nv()];
    kinematics::difference(&model.model, q0.as_slice(), q1.as_slice(), &mut out);
    Ok(vec_out(py, &out))
}

/// The world placements of frame `frame` for every row of `qs` (shape `(B, nq)`), shape
/// `(B, 4, 4)`. Runs without the GIL.
#[pyfunction]
pub(crate) fn frame_placements_batch<'py>(
    py: Python<'py>,
    model: &PyModel,
    qs: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let frame = model.frame(frame)?;
    let nq = model.model.nq();
    let qs = crate::arrays::matrix(qs, "qs", Some((nq, &|| model.nq_of())))?;
    let rows = qs.rows;
    // Copied so that no other thread can write the input while the GIL is released.
    let input = qs.as_slice().to_vec();
    let m = &model.model;
    let out = py.detach(|| -> Result<Vec<f64>, kinematics::Error> {
        let mut data = kinematics::Data::new(m);
        let mut out = Vec::with_capacity(rows * 16);
        for q in input.chunks_exact(nq.max(1)).take(rows) {
            kinematics::check_configuration(m, q)?;
            kinematics::forward_kinematics(m, &mut data, q);
            out.extend(crate::arrays::pose_rows(&kinematics::frame_pose(m, &data, frame)));
        }
        Ok(out)
    });
    stack_out(py, (rows, 4, 4), out.or_raise()?)
}

/// The closed-form inverse kinematics of a 6-joint arm with a DH table (the built-in `puma560`,
/// `stanford`, `pa10_6c`, `ur5`, or a model made with `Model.from_dh`): every solution, in the
/// model's joint order, for a target placement of `frame` (default: the last frame).
#[pyclass(module = "linkwork", name = "AnalyticIk", frozen)]
pub(crate) struct PyAnalyticIk {
    solver: ClosedForm,
    frame: usize,
}

#[pymethods]
impl PyAnalyticIk {
    #[new]
    #[pyo3(signature = (model, frame = None))]
    fn new(model: &PyModel, frame: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let frame = match frame {
            Some(f) => model.frame(f)?,
            None => model.model.frames().len().saturating_sub(1),
        };
        let solver = ClosedForm::find(&model.model, model.dh.as_ref(), frame).or_raise()?;
        Ok(PyAnalyticIk { solver, frame })
    }

    /// `"spherical wrist"` or `"UR"`.
    #[getter]
    fn kind(&self) -> &'static str {
        self.solver.kind()
    }

    /// The frame the targets are for.
    #[getter]
    fn frame(&self) -> usize {
        self.frame
    }

    /// Every solution for `target` (4x4, the frame's world placement), shape `(k, 6)` with
    /// k ≤ 8, and per solution its configuration flags `(arm, elbow, wrist)` (+1 right / above /
    /// down, −1 left / below / up) and whether it is within the joint limits. Raises
    /// `KinematicsError` for an unreachable target.
    fn solve<'py>(
        &self,
        py: Python<'py>,
        target: &Bound<'py, PyAny>,
    ) -> PyResult<AnalyticSolutions<'py>> {
        let target = pose(target, "target")?;
        let solutions = self.solver.solve(&target).or_raise()?;
        let s = solutions.as_slice();
        let q = s.iter().flat_map(|w| w.q).collect();
        let flags = s.iter().map(|w| (w.config.arm, w.config.elbow, w.config.wrist)).collect();
        let within = s.iter().map(|w| w.within_limits).collect();
        Ok((rows_out(py, s.len(), 6, q)?, flags, within))
    }

    /// The solution nearest to `q` (len 6), among those within the limits when
    /// `within_limits`.
    #[pyo3(signature = (target, q, within_limits = true))]
    fn nearest<'py>(
        &self,
        py: Python<'py>,
        target: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
        within_limits: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let target = pose(target, "target")?;
        let q = crate::arrays::vector(q, "q", 6, || "the arm's six joints".to_owned())?;
        let seed: [f64; 6] = q.as_slice().try_into().map_err(|_| dimension("q needs 6 values"))?;
        let s = self.solver.nearest(&target, &seed, within_limits).or_raise()?;
        Ok(vec_out(py, &s.q))
    }
}

/// Closed-form solutions (k × 6), their `(arm, elbow, wrist)` flags, and whether each is
/// within the limits.
type AnalyticSolutions<'py> = (Bound<'py, PyArray2<f64>>, Vec<(i8, i8, i8)>, Vec<bool>);

/// What one numerical IK solve found.
#[pyclass(module = "linkwork", name = "IkResult", frozen, get_all)]
pub(crate) struct PyIkResult {
    /// The configuration (len nq): the solution, or the best iterate when not converged.
    q: Py<PyArray1<f64>>,
    /// Every kept axis within its tolerance (and within the limits when they are respected).
    converged: bool,
    /// Norm of the position error (m).
    position_error: f64,
    /// Rotation angle between the frame and the target (rad).
    orientation_error: f64,
    /// Iterations over all attempts.
    iterations: usize,
    /// Random restarts used.
    restarts: usize,
}

#[pymethods]
impl PyIkResult {
    fn __repr__(&self) -> String {
        format!(
            "IkResult(converged={}, position_error={:.3e}, orientation_error={:.3e}, \
             iterations={}, restarts={})",
            if self.converged { "True" } else { "False" },
            self.position_error,
            self.orientation_error,
            self.iterations,
            self.restarts
        )
    }
}

/// Numerical inverse kinematics of one frame: Levenberg-Marquardt with adaptive damping (the
/// default), Newton-Raphson or a QP with the joint limits, random restarts, an optional
/// null-space objective. Build once, `solve` many times; reproducible for a `seed`.
#[pyclass(module = "linkwork", name = "IkSolver")]
pub(crate) struct PyIkSolver {
    model: Py<PyModel>,
    solver: IkSolver,
    frame: usize,
}

#[pymethods]
impl PyIkSolver {
    /// `method`: `"lm"` (default), `"newton"` or `"qp"`; `tolerance` per axis (m, rad);
    /// `position_only` keeps the three linear axes; `null_space`: `None`, `"joint_limits"`,
    /// `"near_seed"` or `"manipulability"` with `null_space_gain`; `search`: `"first"` (stop at
    /// the first solution) or `"nearest"` (the solution nearest the seed within the budget).
    #[new]
    #[pyo3(signature = (model, frame, method = "lm", tolerance = 1e-10, max_iterations = 100,
        max_attempts = 100, respect_limits = true, position_only = false, null_space = None,
        null_space_gain = 0.1, search = "first", seed = 2026))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        model: Bound<'_, PyModel>,
        frame: &Bound<'_, PyAny>,
        method: &str,
        tolerance: f64,
        max_iterations: usize,
        max_attempts: usize,
        respect_limits: bool,
        position_only: bool,
        null_space: Option<&str>,
        null_space_gain: f64,
        search: &str,
        seed: u64,
    ) -> PyResult<Self> {
        let m = model.get();
        let frame = m.frame(frame)?;
        let bad = |what: &str, value: &str, known: &str| {
            pyo3::exceptions::PyValueError::new_err(format!(
                "unknown {what} \"{value}\" (known: {known})"
            ))
        };
        let method = match method {
            "lm" | "levenberg_marquardt" => IkMethod::LevenbergMarquardt,
            "newton" | "newton_raphson" => IkMethod::NewtonRaphson,
            "qp" => IkMethod::Qp,
            other => return Err(bad("method", other, "lm, newton, qp")),
        };
        let gain = null_space_gain;
        let null_space = match null_space {
            None => NullSpace::None,
            Some("joint_limits") => NullSpace::JointLimits { gain },
            Some("near_seed") => NullSpace::NearSeed { gain },
            Some("manipulability") => NullSpace::Manipulability { gain },
            Some(other) => {
                return Err(bad("null_space", other, "joint_limits, near_seed, manipulability"));
            }
        };
        let search = match search {
            "first" => Search::First,
            "nearest" => Search::Nearest,
            other => return Err(bad("search", other, "first, nearest")),
        };
        let mut options = IkOptions {
            method,
            tolerance: [tolerance; 6],
            max_iterations,
            max_attempts,
            respect_limits,
            null_space,
            search,
            random_seed: seed,
            ..IkOptions::default()
        };
        if position_only {
            options = options.position_only();
        }
        let solver = IkSolver::new(&m.model, options).or_raise()?;
        Ok(PyIkSolver { model: model.unbind(), solver, frame })
    }

    /// Solves for `target` (4x4, the frame's world placement) from `q0` (len nq; default the
    /// neutral configuration projected into the limits). Releases the GIL while it iterates.
    #[pyo3(signature = (target, q0 = None))]
    fn solve(
        &mut self,
        py: Python<'_>,
        target: &Bound<'_, PyAny>,
        q0: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyIkResult> {
        let model = self.model.bind(py).get();
        let target = pose(target, "target")?;
        let seed = match q0 {
            Some(q) => model.q(q)?.as_slice().to_vec(),
            None => default_seed(model),
        };
        let (solver, frame, m) = (&mut self.solver, self.frame, &model.model);
        let report = py.detach(|| solver.solve(m, frame, &target, &seed)).or_raise()?;
        Ok(PyIkResult {
            q: vec_out(py, self.solver.solution()).unbind(),
            converged: report.converged,
            position_error: report.position_error,
            orientation_error: report.orientation_error,
            iterations: report.iterations,
            restarts: report.restarts,
        })
    }

    /// Solves every target of `targets` (shape `(B, 4, 4)`) from `q0` (len nq), or each from the
    /// previous solution when `chain` (a path followed continuously). Returns the configurations
    /// (shape `(B, nq)`) and whether each converged (B booleans). Runs without the GIL.
    #[pyo3(signature = (targets, q0 = None, chain = false))]
    fn solve_many<'py>(
        &mut self,
        py: Python<'py>,
        targets: &Bound<'py, PyAny>,
        q0: Option<&Bound<'py, PyAny>>,
        chain: bool,
    ) -> PyResult<(Bound<'py, PyArray2<f64>>, Vec<bool>)> {
        let model = self.model.bind(py).get();
        let targets: Vec<Pose> = poses(targets, "targets")?;
        let seed = match q0 {
            Some(q) => model.q(q)?.as_slice().to_vec(),
            None => default_seed(model),
        };
        let (solver, frame, m) = (&mut self.solver, self.frame, &model.model);
        let nq = m.nq();
        let result = py.detach(|| -> Result<(Vec<f64>, Vec<bool>), kinematics::Error> {
            let mut q = Vec::with_capacity(targets.len() * nq);
            let mut converged = Vec::with_capacity(targets.len());
            let mut start = seed.clone();
            for target in &targets {
                let report = solver.solve(m, frame, target, &start)?;
                q.extend_from_slice(solver.solution());
                converged.push(report.converged);
                if chain && report.converged {
                    start.copy_from_slice(solver.solution());
                }
            }
            Ok((q, converged))
        });
        let (q, converged) = result.or_raise()?;
        Ok((rows_out(py, targets.len(), nq, q)?, converged))
    }
}

fn default_seed(model: &PyModel) -> Vec<f64> {
    let mut q = model.model.neutral();
    linkwork::kinematics::ik::project_into_limits(&model.model, &mut q);
    q
}
