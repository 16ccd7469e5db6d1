//! `linkwork.Model` (a robot, built once) and `linkwork.Data` (the buffers every algorithm
//! writes, sized once for one model): Pinocchio's split, as in the Rust crates.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyTuple};

use linkwork::description::dh::DhTable;
use linkwork::description::urdf::{UrdfOptions, read_urdf_file, read_urdf_str, write_urdf};
use linkwork::description::{Loaded, Model, RootJoint, robots};
use linkwork::geometry::Vector3;
use linkwork::geometry::nalgebra::Matrix6xX;
use linkwork::geometry::random::Rng;
use linkwork::{dynamics, kinematics};

use crate::arrays::{Floats, pose_out, vec_out, vector};
use crate::errors::{Kind, OrRaise, dimension, error};

/// Where a model came from: what pickling stores to rebuild it.
#[derive(Clone, Debug)]
enum Source {
    /// A built-in robot.
    BuiltIn(String),
    /// URDF text, and the name messages use for it.
    Urdf { text: String, name: String },
    /// A DH table's JSON text.
    Dh { json: String, name: String },
}

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// A robot model: its joints, frames, limits and inertias. Built once (from a URDF file or text,
/// a DH table or a built-in robot) and never changed by an algorithm; `model.data()` makes the
/// buffers the algorithms write. Picklable (it is rebuilt from its URDF or DH text), so it can be
/// sent to other processes (multiprocessing, Ray, dask).
#[pyclass(module = "linkwork", name = "Model", frozen)]
pub(crate) struct PyModel {
    pub(crate) model: Arc<Model>,
    /// Identifies the model for the `Data` made from it.
    pub(crate) id: u64,
    pub(crate) dh: Option<DhTable>,
    source: Source,
    warnings: Vec<String>,
}

fn options(floating: bool, strict: bool) -> UrdfOptions {
    UrdfOptions {
        root: if floating { RootJoint::FreeFlyer } else { RootJoint::Fixed },
        strict,
        ..UrdfOptions::default()
    }
}

impl PyModel {
    fn new(loaded: Loaded, dh: Option<DhTable>, source: Source) -> Self {
        PyModel {
            model: Arc::new(loaded.model),
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            dh,
            source,
            warnings: loaded.warnings.iter().map(ToString::to_string).collect(),
        }
    }

    fn derived(&self, model: Model) -> Self {
        PyModel {
            model: Arc::new(model),
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            dh: self.dh.clone(),
            source: self.source.clone(),
            warnings: self.warnings.clone(),
        }
    }

    /// `"nq = 7 of \"panda\""`, for length errors.
    pub(crate) fn nq_of(&self) -> String {
        format!("nq = {} of \"{}\"", self.model.nq(), self.model.name())
    }

    /// `"nv = 7 of \"panda\""`, for length errors.
    pub(crate) fn nv_of(&self) -> String {
        format!("nv = {} of \"{}\"", self.model.nv(), self.model.name())
    }

    /// `q`: len nq, finite.
    pub(crate) fn q<'py>(&self, obj: &Bound<'py, PyAny>) -> PyResult<Floats<'py>> {
        vector(obj, "q", self.model.nq(), || self.nq_of())
    }

    /// A velocity-like vector `what`: len nv, finite.
    pub(crate) fn v<'py>(&self, obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Floats<'py>> {
        vector(obj, what, self.model.nv(), || self.nv_of())
    }

    /// A frame given by index or name.
    pub(crate) fn frame(&self, obj: &Bound<'_, PyAny>) -> PyResult<usize> {
        if let Ok(name) = obj.extract::<String>() {
            return self.model.frame_index(&name).or_raise();
        }
        let index: i64 = obj.extract().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err("a frame is an index (int) or a name (str)")
        })?;
        let n = self.model.frames().len();
        usize::try_from(index).ok().filter(|&i| i < n).ok_or_else(|| {
            error(
                Kind::UnknownName,
                format!("frame index {index} is out of range (the model has {n})"),
            )
        })
    }

    /// A joint given by index (0 is the universe) or name.
    pub(crate) fn joint(&self, obj: &Bound<'_, PyAny>) -> PyResult<usize> {
        if let Ok(name) = obj.extract::<String>() {
            return self.model.joint_index(&name).or_raise();
        }
        let index: i64 = obj.extract().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err("a joint is an index (int) or a name (str)")
        })?;
        let n = self.model.njoints();
        usize::try_from(index).ok().filter(|&i| i < n).ok_or_else(|| {
            error(
                Kind::UnknownName,
                format!("joint index {index} is out of range (the model has {n})"),
            )
        })
    }

    /// Checks that `data` was made for this model.
    pub(crate) fn check(&self, data: &PyData) -> PyResult<()> {
        if data.model_id != self.id {
            return Err(dimension(format!(
                "this Data was made for another Model (\"{}\"): make one with model.data()",
                data.model_name
            )));
        }
        Ok(())
    }

    fn rebuild(kind: &str, text: &str, name: &str, floating: bool) -> PyResult<Self> {
        match kind {
            "builtin" => PyModel::builtin(name, floating),
            "urdf" => PyModel::from_urdf_string(text, floating, false, name),
            "dh" => PyModel::from_dh_json(text, name),
            other => Err(pyo3::exceptions::PyValueError::new_err(format!(
                "unknown model source \"{other}\""
            ))),
        }
    }

    fn from_dh_json(json: &str, name: &str) -> PyResult<Self> {
        let table = DhTable::from_json(json, name).or_raise()?;
        let loaded = Model::with_warnings(table.to_description(), RootJoint::Fixed).or_raise()?;
        Ok(PyModel::new(
            loaded,
            Some(table),
            Source::Dh { json: json.to_owned(), name: name.to_owned() },
        ))
    }
}

#[pymethods]
impl PyModel {
    /// The built-in robot `name` (see `linkwork.builtin_robots()`), with a free-flyer root when
    /// `floating`.
    #[staticmethod]
    #[pyo3(signature = (name, floating = false))]
    fn builtin(name: &str, floating: bool) -> PyResult<Self> {
        let loaded = robots::load(name, &options(floating, false)).or_raise()?;
        let dh = if floating { None } else { robots::dh_table(name).or_raise()? };
        Ok(PyModel::new(loaded, dh, Source::BuiltIn(name.to_owned())))
    }

    /// The robot of the URDF file `path`. `floating`: a free-flyer root (nq += 7, nv += 6);
    /// `strict`: warnings are errors. Meshes are looked for but not needed.
    #[staticmethod]
    #[pyo3(signature = (path, floating = false, strict = false))]
    fn from_urdf(path: std::path::PathBuf, floating: bool, strict: bool) -> PyResult<Self> {
        let options = options(floating, strict);
        let loaded = read_urdf_file(&path, &options).or_raise()?;
        // The text, for pickling (the file was just read; it is read again, bounded the same).
        let text = linkwork::description::read_text_file(&path, options.file_limit()).or_raise()?;
        let name = path.display().to_string();
        Ok(PyModel::new(loaded, None, Source::Urdf { text, name }))
    }

    /// The robot of URDF `text`; `name` is what messages call it.
    #[staticmethod]
    #[pyo3(signature = (text, floating = false, strict = false, name = "<string>"))]
    fn from_urdf_string(text: &str, floating: bool, strict: bool, name: &str) -> PyResult<Self> {
        let loaded = read_urdf_str(text, name, &options(floating, strict)).or_raise()?;
        Ok(PyModel::new(
            loaded,
            None,
            Source::Urdf { text: text.to_owned(), name: name.to_owned() },
        ))
    }

    /// The robot of a DH table: its JSON text, or a dict in the same format (see docs/cli.md,
    /// `linkwork dh`). Fixed base.
    #[staticmethod]
    fn from_dh(py: Python<'_>, table: &Bound<'_, PyAny>) -> PyResult<Self> {
        let json: String = match table.extract::<String>() {
            Ok(text) => text,
            Err(_) => py.import("json")?.call_method1("dumps", (table,))?.extract()?,
        };
        PyModel::from_dh_json(&json, "<dh table>")
    }

    /// What a user names: a built-in robot, a URDF file, or a DH table file (`.json`), as on the
    /// command line.
    #[staticmethod]
    #[pyo3(signature = (spec, floating = false))]
    fn load(spec: &str, floating: bool) -> PyResult<Self> {
        let path = std::path::Path::new(spec);
        match robots::Spec::parse(spec) {
            robots::Spec::BuiltIn(name) => PyModel::builtin(name, floating),
            robots::Spec::Urdf(_) => PyModel::from_urdf(path.to_path_buf(), floating, false),
            robots::Spec::DhTable(_) => {
                let json = linkwork::description::read_text_file(
                    path,
                    linkwork::description::DEFAULT_MAX_FILE_BYTES,
                )
                .or_raise()?;
                PyModel::from_dh_json(&json, spec)
            }
        }
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    /// Configuration size (len of `q`).
    #[getter]
    fn nq(&self) -> usize {
        self.model.nq()
    }

    /// Velocity size (len of `v`, `a`, `tau`).
    #[getter]
    fn nv(&self) -> usize {
        self.model.nv()
    }

    /// Joints, the universe (index 0) included, as Pinocchio counts them.
    #[getter]
    fn njoints(&self) -> usize {
        self.model.njoints()
    }

    /// Frames (joints, links, fixed joints, sensors).
    #[getter]
    fn nframes(&self) -> usize {
        self.model.frames().len()
    }

    /// Joint names, the universe (`"universe"`) first.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// Frame names, by index.
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.model.frames().iter().map(|f| f.name.clone()).collect()
    }

    /// First index in `q` of each joint (universe first), as Pinocchio's `idx_qs`.
    #[getter]
    fn idx_qs(&self) -> Vec<usize> {
        self.model.joints().iter().map(|j| j.idx_q).collect()
    }

    /// First index in `v` of each joint (universe first), as Pinocchio's `idx_vs`.
    #[getter]
    fn idx_vs(&self) -> Vec<usize> {
        self.model.joints().iter().map(|j| j.idx_v).collect()
    }

    /// Parent joint of each joint (the universe is its own parent, 0).
    #[getter]
    fn parents(&self) -> Vec<usize> {
        self.model.parents()
    }

    /// Lower position limits (rad or m, len nq; −inf where unbounded).
    #[getter]
    fn lower_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.model.lower_limits())
    }

    /// Upper position limits (rad or m, len nq; +inf where unbounded).
    #[getter]
    fn upper_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.model.upper_limits())
    }

    /// Velocity limits (rad/s or m/s, len nv; inf where none is given).
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.model.velocity_limits())
    }

    /// Effort limits (N·m or N, len nv; inf where none is given).
    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.model.effort_limits())
    }

    /// Rotor inertias added to the mass matrix's diagonal (kg·m² or kg, len nv).
    #[getter]
    fn armature<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.model.armature())
    }

    /// Gravity in the world frame (m/s², len 3; default `[0, 0, -9.81]`).
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.model.gravity().as_slice())
    }

    /// Total mass (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// True when the root is a free flyer.
    #[getter]
    fn floating(&self) -> bool {
        self.model.root() == RootJoint::FreeFlyer
    }

    /// What was dubious but loadable in the description, one line each (element and line).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// True when the model has a DH table (built-in arms and models made with `from_dh`): the
    /// closed-form IK of `linkwork.AnalyticIk` needs it.
    #[getter]
    fn has_dh_table(&self) -> bool {
        self.dh.is_some()
    }

    /// The index of frame `name`.
    fn frame_index(&self, name: &str) -> PyResult<usize> {
        self.model.frame_index(name).or_raise()
    }

    /// The index of joint `name` (0 is the universe).
    fn joint_index(&self, name: &str) -> PyResult<usize> {
        self.model.joint_index(name).or_raise()
    }

    /// The neutral configuration (len nq): zero angles, identity quaternions.
    fn neutral<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, &self.model.neutral())
    }

    /// A configuration drawn uniformly within the limits (len nq), reproducible for a `seed`.
    #[pyo3(signature = (seed = 0))]
    fn random_configuration<'py>(&self, py: Python<'py>, seed: u64) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, &self.model.random_configuration(&mut Rng::seed_from_u64(seed)))
    }

    /// True when `q` (len nq) is within the position limits (to 1e-9).
    fn within_limits(&self, q: &Bound<'_, PyAny>) -> PyResult<bool> {
        Ok(self.model.within_limits(self.q(q)?.as_slice()))
    }

    /// The placement (4x4) of frame `frame` (index or name) at `q` (len nq), in the world.
    fn frame_pose<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let frame = self.frame(frame)?;
        let q = self.q(q)?;
        kinematics::check_configuration(&self.model, q.as_slice()).or_raise()?;
        pose_out(py, &self.model.frame_pose_at(q.as_slice(), frame))
    }

    /// The model as URDF text.
    fn to_urdf(&self) -> String {
        write_urdf(&self.model)
    }

    /// A copy with gravity `g` (m/s², len 3, world frame).
    fn with_gravity(&self, g: &Bound<'_, PyAny>) -> PyResult<Self> {
        let g = vector(g, "gravity", 3, || "x, y, z".to_owned())?;
        let g = g.as_slice();
        Ok(self.derived((*self.model).clone().with_gravity(Vector3::new(g[0], g[1], g[2]))))
    }

    /// A copy with rotor inertias `armature` (kg·m² or kg, len nv, ≥ 0) on the mass matrix's
    /// diagonal.
    fn with_armature(&self, armature: &Bound<'_, PyAny>) -> PyResult<Self> {
        let a = self.v(armature, "armature")?;
        Ok(self.derived((*self.model).clone().with_armature(a.as_slice()).or_raise()?))
    }

    /// The buffers of every algorithm, sized for this model (one per thread).
    fn data(&self) -> PyData {
        PyData::for_model(self)
    }

    fn __repr__(&self) -> String {
        format!(
            "linkwork.Model(\"{}\", nq={}, nv={}, njoints={}, nframes={}{})",
            self.model.name(),
            self.model.nq(),
            self.model.nv(),
            self.model.njoints(),
            self.model.frames().len(),
            if self.floating() { ", floating" } else { "" }
        )
    }

    /// Pickling: the source text, the root, gravity and armature.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let (kind, text, name) = match &this.source {
            Source::BuiltIn(name) => ("builtin", String::new(), name.clone()),
            Source::Urdf { text, name } => ("urdf", text.clone(), name.clone()),
            Source::Dh { json, name } => ("dh", json.clone(), name.clone()),
        };
        let g = this.model.gravity();
        let state = (
            kind,
            PyBytes::new(py, text.as_bytes()),
            name,
            this.floating(),
            (g.x, g.y, g.z),
            this.model.armature().to_vec(),
        );
        let rebuild = py.import("linkwork._linkwork")?.getattr("_rebuild_model")?;
        PyTuple::new(py, [rebuild.into_any(), state.into_pyobject(py)?.into_any()])
    }
}

/// Unpickling (see `Model.__reduce__`).
#[pyfunction]
pub(crate) fn _rebuild_model(
    kind: &str,
    text: &[u8],
    name: &str,
    floating: bool,
    gravity: (f64, f64, f64),
    armature: Vec<f64>,
) -> PyResult<PyModel> {
    let text = std::str::from_utf8(text)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("model text: {e}")))?;
    let base = PyModel::rebuild(kind, text, name, floating)?;
    let mut model =
        (*base.model).clone().with_gravity(Vector3::new(gravity.0, gravity.1, gravity.2));
    if armature.iter().any(|&a| a != 0.0) {
        model = model.with_armature(&armature).or_raise()?;
    }
    Ok(base.derived(model))
}

/// The built-in robots: `(name, summary)` pairs.
#[pyfunction]
pub(crate) fn builtin_robots() -> Vec<(&'static str, &'static str)> {
    robots::ROBOTS.iter().map(|r| (r.name, r.summary)).collect()
}

/// What every algorithm writes, sized once for one model: joint and frame placements, Jacobians,
/// torques, the mass matrix and its inverse, the centre of mass… Make it with `model.data()`
/// (or `Data(model)`), one per thread; the algorithms refuse a Data made for another model.
/// Its attributes are copies of the last results.
#[pyclass(module = "linkwork", name = "Data")]
pub(crate) struct PyData {
    pub(crate) model_id: u64,
    model_name: String,
    pub(crate) kin: kinematics::Data,
    pub(crate) dynamics: dynamics::Data,
    /// A 6 × nv Jacobian buffer.
    pub(crate) jacobian: Matrix6xX<f64>,
}

impl PyData {
    fn for_model(model: &PyModel) -> Self {
        PyData {
            model_id: model.id,
            model_name: model.model.name().to_owned(),
            kin: kinematics::Data::new(&model.model),
            dynamics: dynamics::Data::new(&model.model),
            jacobian: Matrix6xX::zeros(model.model.nv()),
        }
    }
}

#[pymethods]
impl PyData {
    #[new]
    fn py_new(model: &PyModel) -> Self {
        PyData::for_model(model)
    }

    /// Joint torques of the last `rnea` (N·m or N, len nv).
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.dynamics.tau.as_slice())
    }

    /// Accelerations of the last `aba` (rad/s² or m/s², len nv).
    #[getter]
    fn ddq<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.dynamics.ddq.as_slice())
    }

    /// `C(q, v) v + g(q)` of the last `nonlinear_effects` (len nv).
    #[getter]
    fn nle<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.dynamics.nle.as_slice())
    }

    /// `g(q)` of the last `compute_generalized_gravity` (len nv).
    #[getter]
    fn g<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.dynamics.gravity_torque.as_slice())
    }

    /// The mass matrix of the last `crba` (nv × nv, symmetric).
    #[getter(M)]
    fn mass_matrix<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let m = self.dynamics.mass_matrix();
        crate::arrays::mat_out(py, m.nrows(), m.ncols(), m.as_slice())
    }

    /// The inverse mass matrix of the last `compute_minverse` (nv × nv).
    #[getter(Minv)]
    fn minv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let m = &self.dynamics.mass_matrix_inverse;
        crate::arrays::mat_out(py, m.nrows(), m.ncols(), m.as_slice())
    }

    /// `∂τ/∂q` of the last `compute_rnea_derivatives` (nv × nv, tangent space).
    #[getter]
    fn dtau_dq<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        square_out(py, &self.dynamics.dtau_dq, self.dynamics.mass_matrix().nrows())
    }

    /// `∂τ/∂v` of the last `compute_rnea_derivatives` (nv × nv).
    #[getter]
    fn dtau_dv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        square_out(py, &self.dynamics.dtau_dv, self.dynamics.mass_matrix().nrows())
    }

    /// `∂q̈/∂q` of the last `compute_aba_derivatives` (nv × nv, tangent space).
    #[getter]
    fn ddq_dq<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        square_out(py, &self.dynamics.ddq_dq, self.dynamics.mass_matrix().nrows())
    }

    /// `∂q̈/∂v` of the last `compute_aba_derivatives` (nv × nv).
    #[getter]
    fn ddq_dv<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        square_out(py, &self.dynamics.ddq_dv, self.dynamics.mass_matrix().nrows())
    }

    /// `∂g/∂q` of the last `compute_generalized_gravity_derivatives` (nv × nv, tangent space).
    #[getter]
    fn dg_dq<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        square_out(py, &self.dynamics.dg_dq, self.dynamics.mass_matrix().nrows())
    }

    /// Centre of mass of the last `center_of_mass` (m, world frame, len 3).
    #[getter]
    fn com<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.dynamics.com.as_slice())
    }

    /// Kinetic energy of the last `compute_kinetic_energy` (J).
    #[getter]
    fn kinetic_energy(&self) -> f64 {
        self.dynamics.kinetic_energy
    }

    /// Potential energy of the last `compute_potential_energy` (J).
    #[getter]
    fn potential_energy(&self) -> f64 {
        self.dynamics.potential_energy
    }

    /// World placements of the joints after the last `forward_kinematics`, shape `(njoints, 4, 4)`.
    #[getter(oMi)]
    fn o_mi<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray3<f64>>> {
        let poses = &self.kin.joint_in_world;
        let values = poses.iter().flat_map(crate::arrays::pose_rows).collect();
        crate::arrays::stack_out(py, (poses.len(), 4, 4), values)
    }

    /// World placements of the frames after the last `update_frame_placements`, shape
    /// `(nframes, 4, 4)`.
    #[getter(oMf)]
    fn o_mf<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray3<f64>>> {
        let poses = &self.kin.frame_in_world;
        let values = poses.iter().flat_map(crate::arrays::pose_rows).collect();
        crate::arrays::stack_out(py, (poses.len(), 4, 4), values)
    }
}

/// A matrix of the dynamics `Data` as a NumPy array.
/// A derivative matrix out: nv × nv zeros before the first call sized it (as Pinocchio's `Data`
/// holds them), so that the shape never depends on what ran.
fn square_out<'py>(
    py: Python<'py>,
    m: &linkwork::geometry::nalgebra::DMatrix<f64>,
    nv: usize,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    if m.is_empty() {
        return crate::arrays::mat_out(py, nv, nv, &vec![0.0; nv * nv]);
    }
    crate::arrays::mat_out(py, m.nrows(), m.ncols(), m.as_slice())
}
