//! linkwork's exceptions: one class per kind of failure, each a subclass of `LinkworkError`,
//! and the conversions from every crate's `Error` (the Rust message becomes the exception's).
//!
//! The classes are made with Python's `type()` at import time so that they can have two bases:
//! `DimensionError` is a `LinkworkError` *and* a `ValueError`, so code that catches the usual
//! `ValueError` for a wrong shape still catches it.

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

use linkwork::{control, description, dynamics, kinematics, planning, trajectory};

/// The kinds of failure, one exception class each.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// A URDF (or DH table) file or text that cannot be read or is invalid.
    Urdf,
    /// Any other robot-description failure.
    Description,
    /// A robot, joint, frame or link name that does not exist.
    UnknownName,
    /// An array of the wrong length, shape or dtype.
    Dimension,
    /// A NaN or an infinity where a finite number is needed.
    NonFinite,
    /// A pose, rotation or inertia that is not one (a matrix that is not orthonormal, …).
    Geometry,
    /// Kinematics: unreachable targets, unsupported closed forms, singular matrices.
    Kinematics,
    /// Dynamics: singular mass matrices, overflow, invalid inputs.
    Dynamics,
    /// Trajectory generation: infeasible limits, bad waypoints.
    Trajectory,
    /// Planning: invalid problems, no path found.
    Planning,
    /// Control and hardware interfaces.
    Control,
}

/// `(kind, class name, extra builtin base, docstring)`.
const CLASSES: &[(Kind, &str, Option<&str>, &str)] = &[
    (
        Kind::Description,
        "DescriptionError",
        Some("ValueError"),
        "A robot description (a model built in code, a DH table) that is not valid.",
    ),
    (
        Kind::Urdf,
        "UrdfError",
        None,
        "A URDF file or text that cannot be read or is invalid: the message names the file, the \
         line and the element.",
    ),
    (
        Kind::UnknownName,
        "UnknownNameError",
        Some("LookupError"),
        "A robot, joint, frame or link name that does not exist (the message lists the known \
         names where there are few).",
    ),
    (
        Kind::Dimension,
        "DimensionError",
        Some("ValueError"),
        "An array of the wrong length, shape or dtype, or a Data made for another Model.",
    ),
    (
        Kind::NonFinite,
        "NonFiniteError",
        Some("ValueError"),
        "A NaN or an infinity where a finite number is needed (the message names the entry).",
    ),
    (
        Kind::Geometry,
        "GeometryError",
        Some("ValueError"),
        "A pose, rotation or inertia that is not one: a 4x4 matrix whose rotation is not \
         orthonormal or whose bottom row is not [0, 0, 0, 1], a zero axis, a bad inertia.",
    ),
    (
        Kind::Kinematics,
        "KinematicsError",
        None,
        "Kinematics failed: an unreachable target, a robot no closed form covers, a singular \
         matrix, invalid solver options.",
    ),
    (
        Kind::Dynamics,
        "DynamicsError",
        None,
        "Dynamics failed: a singular mass matrix, an overflow, an invalid input.",
    ),
    (
        Kind::Trajectory,
        "TrajectoryError",
        None,
        "A trajectory that cannot be made: infeasible limits or boundary states, bad waypoints \
         or times, a path the limits do not let traverse.",
    ),
    (
        Kind::Planning,
        "PlanningError",
        None,
        "A planning problem that is invalid (a start in collision, bounds that are empty), or a \
         planner that found no path within its budget.",
    ),
    (
        Kind::Control,
        "ControlError",
        None,
        "A control loop or hardware interface failure: an interface that does not exist, a \
         lifecycle transition that is not allowed, a controller that cannot be configured.",
    ),
];

struct Classes {
    base: Py<PyType>,
    classes: Vec<(Kind, Py<PyType>)>,
}

static CLASSES_MADE: PyOnceLock<Classes> = PyOnceLock::new();

fn make_class<'py>(
    py: Python<'py>,
    name: &str,
    bases: Bound<'py, PyTuple>,
    doc: &str,
) -> PyResult<Py<PyType>> {
    let namespace = PyDict::new(py);
    namespace.set_item("__module__", "linkwork")?;
    namespace.set_item("__doc__", doc)?;
    let builtins = py.import("builtins")?;
    let made = builtins.getattr("type")?.call1((name, bases, namespace))?;
    Ok(made.cast_into::<PyType>()?.unbind())
}

fn classes(py: Python<'_>) -> PyResult<&Classes> {
    CLASSES_MADE.get_or_try_init(py, || {
        let builtins = py.import("builtins")?;
        let exception = builtins.getattr("Exception")?;
        let base = make_class(
            py,
            "LinkworkError",
            PyTuple::new(py, [exception])?,
            "Base class of every linkwork error.",
        )?;
        let mut made: Vec<(Kind, Py<PyType>)> = Vec::new();
        for &(kind, name, extra, doc) in CLASSES {
            // UrdfError derives from DescriptionError, which is made first.
            let parent = match kind {
                Kind::Urdf => made
                    .iter()
                    .find(|(k, _)| *k == Kind::Description)
                    .map(|(_, c)| c.clone_ref(py))
                    .unwrap_or_else(|| base.clone_ref(py)),
                _ => base.clone_ref(py),
            };
            let mut bases = vec![parent.into_bound(py).into_any()];
            if let Some(extra) = extra {
                bases.push(builtins.getattr(extra)?);
            }
            made.push((kind, make_class(py, name, PyTuple::new(py, bases)?, doc)?));
        }
        Ok(Classes { base, classes: made })
    })
}

/// Adds `LinkworkError` and every class of [`CLASSES`] to `module`.
pub(crate) fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    let made = classes(py)?;
    module.add("LinkworkError", made.base.clone_ref(py))?;
    for ((_, name, _, _), (_, class)) in CLASSES.iter().zip(&made.classes) {
        module.add(*name, class.clone_ref(py))?;
    }
    Ok(())
}

/// The exception of `kind` with `message`.
pub(crate) fn error(kind: Kind, message: impl Into<String>) -> PyErr {
    let message = message.into();
    Python::attach(|py| match classes(py) {
        Ok(made) => match made.classes.iter().find(|(k, _)| *k == kind) {
            Some((_, class)) => PyErr::from_type(class.bind(py).clone(), message),
            None => PyErr::from_type(made.base.bind(py).clone(), message),
        },
        Err(e) => e,
    })
}

/// A `DimensionError`.
pub(crate) fn dimension(message: impl Into<String>) -> PyErr {
    error(Kind::Dimension, message)
}

/// The Python exception of each crate's error, by what went wrong.
pub(crate) trait ToPyErr {
    /// The exception, with the Rust message.
    fn to_py(self) -> PyErr;
}

impl ToPyErr for description::Error {
    fn to_py(self) -> PyErr {
        use description::Error as E;
        let kind = match &self {
            E::Io { .. }
            | E::NotAFile { .. }
            | E::FileTooLarge { .. }
            | E::Mesh { .. }
            | E::Xacro { .. }
            | E::Xml { .. }
            | E::Invalid { .. } => Kind::Urdf,
            E::UnknownRobot { .. }
            | E::UnknownJoint(_)
            | E::UnknownFrame(_)
            | E::UnknownLink(_) => Kind::UnknownName,
            E::Geometry(_) => {
                if let E::Geometry(inner) = self {
                    return inner.to_py();
                }
                Kind::Geometry
            }
            _ => Kind::Description,
        };
        error(kind, self.to_string())
    }
}

impl ToPyErr for kinematics::Error {
    fn to_py(self) -> PyErr {
        use kinematics::Error as E;
        let kind = match &self {
            E::NotFinite { .. } => Kind::NonFinite,
            E::Dimension { .. } => Kind::Dimension,
            E::Index { .. } => Kind::UnknownName,
            E::Model(_) | E::Geometry(_) => {
                return match self {
                    E::Model(inner) => inner.to_py(),
                    E::Geometry(inner) => inner.to_py(),
                    other => error(Kind::Kinematics, other.to_string()),
                };
            }
            _ => Kind::Kinematics,
        };
        error(kind, self.to_string())
    }
}

impl ToPyErr for dynamics::Error {
    fn to_py(self) -> PyErr {
        use dynamics::Error as E;
        match self {
            E::NotFinite { .. } => error(Kind::NonFinite, self.to_string()),
            E::Model(inner) => inner.to_py(),
            other => error(Kind::Dynamics, other.to_string()),
        }
    }
}

impl ToPyErr for trajectory::Error {
    fn to_py(self) -> PyErr {
        use trajectory::Error as E;
        let kind = match &self {
            E::NotFinite { .. } => Kind::NonFinite,
            E::Dimension { .. } => Kind::Dimension,
            _ => Kind::Trajectory,
        };
        error(kind, self.to_string())
    }
}

impl ToPyErr for planning::Error {
    fn to_py(self) -> PyErr {
        error(Kind::Planning, self.to_string())
    }
}

impl ToPyErr for control::Error {
    fn to_py(self) -> PyErr {
        error(Kind::Control, self.to_string())
    }
}

impl ToPyErr for linkwork::geometry::Error {
    fn to_py(self) -> PyErr {
        let kind = match &self {
            linkwork::geometry::Error::NotFinite { .. } => Kind::NonFinite,
            _ => Kind::Geometry,
        };
        error(kind, self.to_string())
    }
}

/// `result.map_err(ToPyErr::to_py)`, shorter.
pub(crate) trait OrRaise<T> {
    /// The value, or the error as its Python exception.
    fn or_raise(self) -> PyResult<T>;
}

impl<T, E: ToPyErr> OrRaise<T> for Result<T, E> {
    fn or_raise(self) -> PyResult<T> {
        self.map_err(ToPyErr::to_py)
    }
}
