//! Path planning: the sampling planners (RRT-Connect, RRT, RRT*, PRM and its samplers) on any
//! validity — a Python callable, boxes in configuration space, or a robot among obstacles
//! (the native collision checker) — and the combinatorial planners of the notes on box worlds.

use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use linkwork::planning::robot::{RobotOptions, RobotWorld, Scene};
use linkwork::planning::{
    AxisBox, BoxWorld, DEFAULT_RESOLUTION, Plan, PlannerKind, PlannerSettings, Problem,
    StateValidity, plan_box_world, plan_sampling,
};

use crate::arrays::{floats, matrix, rows_out, vec_out, vector};
use crate::errors::{OrRaise, dimension};
use crate::model::PyModel;

/// Axis-aligned boxes in configuration space (or in the plane, for the notes' planners): a state
/// is valid outside every box.
#[pyclass(module = "linkwork", name = "BoxWorld", frozen)]
#[derive(Clone)]
pub(crate) struct PyBoxWorld {
    world: BoxWorld,
    dimension: usize,
}

#[pymethods]
impl PyBoxWorld {
    /// `boxes`: `(lower, upper)` corner pairs, each len `dimension`.
    #[new]
    #[pyo3(signature = (dimension, boxes = Vec::new()))]
    fn new(dimension: usize, boxes: Vec<(Bound<'_, PyAny>, Bound<'_, PyAny>)>) -> PyResult<Self> {
        let mut world = BoxWorld::new(dimension);
        for (k, (lo, hi)) in boxes.iter().enumerate() {
            let what = format!("box {k}");
            let lo = vector(lo, &format!("{what} lower"), dimension, || "the dimension".into())?;
            let hi = vector(hi, &format!("{what} upper"), dimension, || "the dimension".into())?;
            let b =
                AxisBox::new(&what, lo.as_slice().to_vec(), hi.as_slice().to_vec()).or_raise()?;
            world = world.with_obstacle(what, b).or_raise()?;
        }
        Ok(PyBoxWorld { world, dimension })
    }

    /// Whether `q` is outside every box.
    fn is_valid(&self, q: &Bound<'_, PyAny>) -> PyResult<bool> {
        let n = self.dimension;
        let q = vector(q, "q", n, || "the world's dimension".into())?;
        Ok(self.world.is_valid(q.as_slice()))
    }
}

/// A robot among obstacles, checked by linkwork's own collision checker (sphere covers of the
/// links' collision geometry against exact obstacle shapes, self-collision with a MoveIt-style
/// allowed-collision matrix). States are the planned joints' positions.
#[pyclass(module = "linkwork", name = "RobotWorld", frozen)]
pub(crate) struct PyRobotWorld {
    // RobotWorld keeps a scratch workspace in a RefCell: a Mutex makes the Python object
    // shareable between threads (planning works on a clone).
    world: Mutex<RobotWorld>,
}

impl PyRobotWorld {
    fn world(&self) -> std::sync::MutexGuard<'_, RobotWorld> {
        self.world.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

#[pymethods]
impl PyRobotWorld {
    /// `model` (fixed base) among `boxes`: `(name, size, centre)` triples (m, world frame,
    /// axis-aligned). `joints`: the planned joints by name (default every revolute and
    /// prismatic one); `self_collision` checks link pairs too.
    #[new]
    #[pyo3(signature = (model, boxes = Vec::new(), joints = None, self_collision = true))]
    fn new(
        py: Python<'_>,
        model: &PyModel,
        boxes: Vec<(String, [f64; 3], [f64; 3])>,
        joints: Option<Vec<String>>,
        self_collision: bool,
    ) -> PyResult<Self> {
        let mut scene = Scene::new();
        for (name, size, centre) in boxes {
            scene = scene.with_box(name, size, centre).or_raise()?;
        }
        let options = RobotOptions { joints, self_collision, ..RobotOptions::default() };
        let m = (*model.model).clone();
        let world = py.detach(|| RobotWorld::new(m, scene, options)).or_raise()?;
        Ok(PyRobotWorld { world: Mutex::new(world) })
    }

    /// Number of planned joints.
    #[getter]
    fn dimension(&self) -> usize {
        self.world().dimension()
    }

    /// The planned joints.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.world().joint_names().into_iter().map(str::to_owned).collect()
    }

    /// The planned joints' limits: `(lower, upper)`.
    fn bounds<'py>(&self, py: Python<'py>) -> PyResult<[Bound<'py, PyArray1<f64>>; 2]> {
        let b = self.world().bounds().or_raise()?;
        Ok([vec_out(py, b.lo()), vec_out(py, b.hi())])
    }

    /// Whether the robot at `q` (the planned joints) touches nothing.
    fn is_valid(&self, q: &Bound<'_, PyAny>) -> PyResult<bool> {
        let q = vector(q, "q", self.world().dimension(), || "the planned joints".into())?;
        Ok(self.world().is_valid(q.as_slice()))
    }

    /// What the robot at `q` touches (`None` when nothing).
    fn why_invalid(&self, q: &Bound<'_, PyAny>) -> PyResult<Option<String>> {
        let q = vector(q, "q", self.world().dimension(), || "the planned joints".into())?;
        let world = self.world();
        Ok((!world.is_valid(q.as_slice())).then(|| world.why_invalid(q.as_slice())))
    }

    /// Warnings of building it (collision shapes it could not use).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.world().warnings().to_vec()
    }
}

/// A Python callable `f(q) -> bool` as a validity. The first exception it raises stops the
/// planner (every later state is invalid) and is raised by `plan`.
struct Callback {
    function: Py<PyAny>,
    error: Arc<Mutex<Option<PyErr>>>,
}

impl Callback {
    /// The callable, and the slot where its first exception will be.
    fn new(function: &Bound<'_, PyAny>) -> (Self, Arc<Mutex<Option<PyErr>>>) {
        let error = Arc::new(Mutex::new(None));
        (Callback { function: function.clone().unbind(), error: Arc::clone(&error) }, error)
    }
}

/// The exception the callable raised, if it did.
fn raised(error: &Mutex<Option<PyErr>>) -> Option<PyErr> {
    error.lock().unwrap_or_else(PoisonError::into_inner).take()
}

impl StateValidity for Callback {
    fn is_valid(&self, q: &[f64]) -> bool {
        if self.error.lock().unwrap_or_else(PoisonError::into_inner).is_some() {
            return false;
        }
        Python::attach(|py| {
            let q = vec_out(py, q);
            match self.function.bind(py).call1((q,)).and_then(|r| r.is_truthy()) {
                Ok(valid) => valid,
                Err(e) => {
                    *self.error.lock().unwrap_or_else(PoisonError::into_inner) = Some(e);
                    false
                }
            }
        })
    }
}

/// What `plan` found.
#[pyclass(module = "linkwork", name = "PlanResult", frozen, get_all)]
pub(crate) struct PyPlan {
    /// Whether a path was found.
    solved: bool,
    /// The path, shape `(k, n)` from start to goal (empty when not solved).
    path: Py<PyArray2<f64>>,
    /// Its length (the sum of its segments' Euclidean lengths).
    length: f64,
    /// The length before shortcutting.
    raw_length: f64,
    /// Samples drawn.
    samples: usize,
    /// State validity checks made.
    checks: u64,
    /// Why there is no path (empty when solved).
    reason: &'static str,
    /// The planner used.
    planner: &'static str,
}

#[pymethods]
impl PyPlan {
    fn __repr__(&self) -> String {
        format!(
            "PlanResult(planner={}, solved={}, length={:.4}, samples={}, checks={}{})",
            self.planner,
            if self.solved { "True" } else { "False" },
            self.length,
            self.samples,
            self.checks,
            if self.reason.is_empty() {
                String::new()
            } else {
                format!(", reason={:?}", self.reason)
            }
        )
    }
}

fn result(py: Python<'_>, plan: Plan, planner: &'static str, n: usize) -> PyResult<PyPlan> {
    let rows = plan.path.len();
    let values = plan.path.into_iter().flatten().collect();
    Ok(PyPlan {
        solved: plan.solved,
        path: rows_out(py, rows, n, values)?.unbind(),
        length: plan.length,
        raw_length: plan.raw_length,
        samples: plan.samples,
        checks: plan.checks,
        reason: plan.reason,
        planner,
    })
}

/// The box `lower`..`upper` (len n each; `expected` says why), or a RobotWorld's joint limits.
fn bounds(
    lower: Option<&Bound<'_, PyAny>>,
    upper: Option<&Bound<'_, PyAny>>,
    validity: &Bound<'_, PyAny>,
    n: usize,
    expected: &str,
) -> PyResult<AxisBox> {
    match (lower, upper, validity.cast::<PyRobotWorld>()) {
        (Some(lo), Some(hi), _) => AxisBox::new(
            "bounds",
            vector(lo, "lower", n, || expected.into())?.as_slice().to_vec(),
            vector(hi, "upper", n, || expected.into())?.as_slice().to_vec(),
        )
        .or_raise(),
        (None, None, Ok(r)) => r.get().world().bounds().or_raise(),
        _ => Err(pyo3::exceptions::PyValueError::new_err(
            "give lower and upper bounds (len n each); only a RobotWorld has its own",
        )),
    }
}

/// Plans from `start` to `goal` (len n each) inside the box `lower`..`upper` through states
/// `validity` accepts: a `BoxWorld`, a `RobotWorld` (then the bounds default to its joint
/// limits), or a callable `f(q) -> bool`. `planner`: `"rrt-connect"` (default), `"rrt"`,
/// `"rrt-star"`, `"prm"`, `"lazy-prm"`, `"prm-gaussian"`, `"prm-bridge"`, and for a planar
/// `BoxWorld` also `"visibility"`, `"grid"`, `"quadtree"`, `"trapezoidal"`, `"cylindrical"`,
/// `"voronoi"`, `"potential"`. Motions are checked every `resolution` × the bounds' diagonal.
/// Native validities plan without the GIL; a callable is called with it.
#[pyfunction]
#[pyo3(signature = (start, goal, validity, lower = None, upper = None, planner = "rrt-connect",
    seed = 0, time_limit = None, max_samples = 1_000_000, range = 0.2, simplify = true,
    resolution = DEFAULT_RESOLUTION))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan(
    py: Python<'_>,
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    validity: &Bound<'_, PyAny>,
    lower: Option<&Bound<'_, PyAny>>,
    upper: Option<&Bound<'_, PyAny>>,
    planner: &str,
    seed: u64,
    time_limit: Option<f64>,
    max_samples: usize,
    range: f64,
    simplify: bool,
    resolution: f64,
) -> PyResult<PyPlan> {
    let kind = PlannerKind::from_name(planner).or_raise()?;
    let start = floats(start, "start")?.as_slice().to_vec();
    let n = start.len();
    let goal = vector(goal, "goal", n, || "as start".into())?.as_slice().to_vec();
    let mut settings = PlannerSettings::default();
    settings.sampling.seed = seed;
    settings.sampling.max_samples = max_samples;
    settings.sampling.range = crate::arrays::positive("range", range)?;
    settings.sampling.simplify = simplify;
    settings.sampling.time_limit = match time_limit {
        None => None,
        Some(t) => Some(Duration::from_secs_f64(crate::arrays::positive("time_limit", t)?)),
    };
    let robot = validity.cast::<PyRobotWorld>().ok();
    let bounds = bounds(lower, upper, validity, n, "as start")?;
    let name = kind.name();
    if let Some(r) = robot {
        let world = r.get().world().clone();
        let problem = Problem::new(bounds, world, start, goal, resolution).or_raise()?;
        // Moved in: the world's scratch space is not shareable, only sendable.
        let plan = py.detach(move || plan_sampling(&problem, kind, &settings)).or_raise()?;
        return result(py, plan, name, n);
    }
    if let Ok(b) = validity.cast::<PyBoxWorld>() {
        let (world, d) = (b.get().world.clone(), b.get().dimension);
        if d != n {
            return Err(dimension(format!("the BoxWorld has dimension {d}, start has {n} values")));
        }
        let problem = Problem::new(bounds, world, start, goal, resolution).or_raise()?;
        let plan = py
            .detach(|| {
                if kind.is_sampling() {
                    plan_sampling(&problem, kind, &settings)
                } else {
                    plan_box_world(&problem, kind, &settings)
                }
            })
            .or_raise()?;
        return result(py, plan, name, n);
    }
    if !validity.is_callable() {
        return Err(pyo3::exceptions::PyTypeError::new_err(
            "validity must be a BoxWorld, a RobotWorld or a callable f(q) -> bool",
        ));
    }
    let (callback, error) = Callback::new(validity);
    // The start and goal are checked by calling the callable: its exception comes first.
    let plan = Problem::new(bounds, callback, start, goal, resolution)
        .and_then(|problem| plan_sampling(&problem, kind, &settings));
    if let Some(e) = raised(&error) {
        return Err(e);
    }
    result(py, plan.or_raise()?, name, n)
}

/// `path` (shape `(k, n)`) checked densely against `validity` at `resolution` of the diagonal of
/// `lower`..`upper` (or the RobotWorld's limits): whether every state along it is valid.
#[pyfunction]
#[pyo3(signature = (path, validity, lower = None, upper = None, resolution = DEFAULT_RESOLUTION))]
pub(crate) fn path_valid(
    path: &Bound<'_, PyAny>,
    validity: &Bound<'_, PyAny>,
    lower: Option<&Bound<'_, PyAny>>,
    upper: Option<&Bound<'_, PyAny>>,
    resolution: f64,
) -> PyResult<bool> {
    let p = matrix(path, "path", None)?;
    if p.rows == 0 {
        return Err(dimension("path has no states"));
    }
    let (start, goal) = (p.row(0).to_vec(), p.row(p.rows - 1).to_vec());
    let n = p.cols;
    let bounds = bounds(lower, upper, validity, n, "as the path")?;
    let states = p.to_vecs();
    let check = |ok: Result<bool, linkwork::planning::Error>| match ok {
        Ok(v) => Ok(v),
        // An endpoint that is not valid: the path is not.
        Err(linkwork::planning::Error::InvalidEndpoint { .. }) => Ok(false),
        Err(e) => Err(e),
    };
    if let Ok(r) = validity.cast::<PyRobotWorld>() {
        let problem = Problem::new(bounds, r.get().world().clone(), start, goal, resolution);
        return check(problem.map(|p| p.path_valid(&states))).or_raise();
    }
    if let Ok(b) = validity.cast::<PyBoxWorld>() {
        let problem = Problem::new(bounds, b.get().world.clone(), start, goal, resolution);
        return check(problem.map(|p| p.path_valid(&states))).or_raise();
    }
    let (callback, error) = Callback::new(validity);
    let valid =
        Problem::new(bounds, callback, start, goal, resolution).map(|p| p.path_valid(&states));
    if let Some(e) = raised(&error) {
        return Err(e);
    }
    check(valid).or_raise()
}
