//! `linkwork.Trajectory`: every joint-space generator of linkwork-trajectory behind one class —
//! made by a static constructor per generator, sampled at one time (`sample`) or at many
//! (`sample_many`, without the GIL).

use std::sync::Arc;

use numpy::PyArray2;
use pyo3::prelude::*;

use linkwork::trajectory::{
    BSpline, CubicSpline, JerkLimited, JerkLimits, PolynomialSegment, Sample, State,
    Synchronization, TimeOptimal, TimeOptimalOptions, TorqueLimits, Trajectory, TrapezoidMove,
    WaypointVelocities,
};

use crate::arrays::{Floats, floats, matrix, rows_out, vec_out, vector};
use crate::errors::{Kind, OrRaise, dimension, error};
use crate::model::PyModel;

/// A joint-space motion of `dim` coordinates over `[0, duration]` (s). Times outside are clamped:
/// a motion that ends at rest holds its end.
#[pyclass(module = "linkwork", name = "Trajectory", frozen)]
pub(crate) struct PyTrajectory {
    inner: Arc<dyn Trajectory + Send + Sync>,
    kind: &'static str,
    notes: Vec<String>,
}

/// A per-joint limit: a sequence of `n` positive values, or one number for every joint.
fn limits(obj: &Bound<'_, PyAny>, what: &str, n: usize) -> PyResult<Vec<f64>> {
    let values = match obj.extract::<f64>() {
        Ok(x) => vec![x; n],
        Err(_) => vector(obj, what, n, || "one per joint".to_owned())?.as_slice().to_vec(),
    };
    for (k, &x) in values.iter().enumerate() {
        if !x.is_finite() {
            return Err(error(Kind::NonFinite, format!("{what}[{k}] is not finite: {x}")));
        }
        if x <= 0.0 {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "{what}[{k}] = {x} must be positive"
            )));
        }
    }
    Ok(values)
}

/// An optional boundary vector of len `n` (zeros when absent).
fn boundary(obj: Option<&Bound<'_, PyAny>>, what: &str, n: usize) -> PyResult<Vec<f64>> {
    match obj {
        None => Ok(vec![0.0; n]),
        Some(o) => {
            Ok(vector(o, what, n, || "one per joint, as q0".to_owned())?.as_slice().to_vec())
        }
    }
}

fn sync(name: &str) -> PyResult<Synchronization> {
    match name {
        "time" => Ok(Synchronization::Time),
        "phase" => Ok(Synchronization::Phase),
        "none" => Ok(Synchronization::None),
        other => Err(pyo3::exceptions::PyValueError::new_err(format!(
            "unknown sync \"{other}\" (time, phase or none)"
        ))),
    }
}

fn start_and_end<'py>(
    q0: &Bound<'py, PyAny>,
    q1: &Bound<'py, PyAny>,
    names: [&str; 2],
) -> PyResult<(Floats<'py>, Floats<'py>)> {
    let a = floats(q0, names[0])?;
    let n = a.as_slice().len();
    let b = vector(q1, names[1], n, || format!("as {}", names[0]))?;
    Ok((a, b))
}

fn finite_time(what: &str, t: f64) -> PyResult<f64> {
    if t.is_finite() {
        Ok(t)
    } else {
        Err(error(Kind::NonFinite, format!("{what} is not finite: {t}")))
    }
}

impl PyTrajectory {
    fn new(inner: Box<dyn Trajectory + Send + Sync>, kind: &'static str) -> Self {
        PyTrajectory { inner: Arc::from(inner), kind, notes: Vec::new() }
    }

    /// The motion, shared (controllers keep it).
    pub(crate) fn shared(&self) -> Arc<dyn Trajectory + Send + Sync> {
        Arc::clone(&self.inner)
    }
}

#[pymethods]
impl PyTrajectory {
    /// A trapezoidal-velocity move from `q0` (velocity `v0`, default rest) to `q1` (`v1`) under
    /// `max_velocity` and `max_acceleration` (each one value per joint, or one for all),
    /// synchronised per `sync`: `"time"` (all joints arrive together), `"phase"` (and stay on the
    /// straight line) or `"none"`.
    #[staticmethod]
    #[pyo3(signature = (q0, q1, max_velocity, max_acceleration, v0 = None, v1 = None, sync = "time"))]
    fn trapezoid(
        q0: &Bound<'_, PyAny>,
        q1: &Bound<'_, PyAny>,
        max_velocity: &Bound<'_, PyAny>,
        max_acceleration: &Bound<'_, PyAny>,
        v0: Option<&Bound<'_, PyAny>>,
        v1: Option<&Bound<'_, PyAny>>,
        sync: &str,
    ) -> PyResult<Self> {
        let (a, b) = start_and_end(q0, q1, ["q0", "q1"])?;
        let n = a.as_slice().len();
        let (v0, v1) = (boundary(v0, "v0", n)?, boundary(v1, "v1", n)?);
        let motion = TrapezoidMove::new(
            (a.as_slice(), &v0),
            (b.as_slice(), &v1),
            &limits(max_velocity, "max_velocity", n)?,
            &limits(max_acceleration, "max_acceleration", n)?,
            self::sync(sync)?,
        )
        .or_raise()?;
        Ok(PyTrajectory::new(Box::new(motion), "trapezoid"))
    }

    /// The time-optimal jerk-limited (seven-phase S-curve, Ruckig's) motion from the state
    /// `(q0, v0, a0)` to `(q1, v1, a1)` (boundary velocities and accelerations default to
    /// zero) under per-joint limits; `sync` as for `trapezoid`.
    #[staticmethod]
    #[pyo3(signature = (q0, q1, max_velocity, max_acceleration, max_jerk, v0 = None, a0 = None,
        v1 = None, a1 = None, sync = "time"))]
    #[allow(clippy::too_many_arguments)]
    fn jerk_limited(
        q0: &Bound<'_, PyAny>,
        q1: &Bound<'_, PyAny>,
        max_velocity: &Bound<'_, PyAny>,
        max_acceleration: &Bound<'_, PyAny>,
        max_jerk: &Bound<'_, PyAny>,
        v0: Option<&Bound<'_, PyAny>>,
        a0: Option<&Bound<'_, PyAny>>,
        v1: Option<&Bound<'_, PyAny>>,
        a1: Option<&Bound<'_, PyAny>>,
        sync: &str,
    ) -> PyResult<Self> {
        let (a, b) = start_and_end(q0, q1, ["q0", "q1"])?;
        let n = a.as_slice().len();
        let start = State {
            position: a.as_slice().to_vec(),
            velocity: boundary(v0, "v0", n)?,
            acceleration: boundary(a0, "a0", n)?,
        };
        let target = State {
            position: b.as_slice().to_vec(),
            velocity: boundary(v1, "v1", n)?,
            acceleration: boundary(a1, "a1", n)?,
        };
        let jerk_limits = JerkLimits {
            velocity: limits(max_velocity, "max_velocity", n)?,
            acceleration: limits(max_acceleration, "max_acceleration", n)?,
            jerk: limits(max_jerk, "max_jerk", n)?,
        };
        let asked = self::sync(sync)?;
        let motion = JerkLimited::new(&start, &target, &jerk_limits, asked).or_raise()?;
        let mut t = PyTrajectory::new(Box::new(motion), "jerk_limited");
        if asked == Synchronization::Phase {
            t.notes.push(
                "phase synchronisation was asked for; where the states are not on one straight \
                 line Ruckig synchronises the arrival time only"
                    .to_owned(),
            );
        }
        Ok(t)
    }

    /// A cubic polynomial per joint from `(q0, v0)` to `(qf, vf)` in `duration` s.
    #[staticmethod]
    #[pyo3(signature = (q0, qf, duration, v0 = None, vf = None))]
    fn cubic(
        q0: &Bound<'_, PyAny>,
        qf: &Bound<'_, PyAny>,
        duration: f64,
        v0: Option<&Bound<'_, PyAny>>,
        vf: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (a, b) = start_and_end(q0, qf, ["q0", "qf"])?;
        let n = a.as_slice().len();
        let segment = PolynomialSegment::cubic(
            a.as_slice(),
            b.as_slice(),
            &boundary(v0, "v0", n)?,
            &boundary(vf, "vf", n)?,
            duration,
        )
        .or_raise()?;
        Ok(PyTrajectory::new(Box::new(segment), "cubic"))
    }

    /// A quintic polynomial per joint from `(q0, v0, a0)` to `(qf, vf, af)` in `duration` s.
    #[staticmethod]
    #[pyo3(signature = (q0, qf, duration, v0 = None, vf = None, a0 = None, af = None))]
    fn quintic(
        q0: &Bound<'_, PyAny>,
        qf: &Bound<'_, PyAny>,
        duration: f64,
        v0: Option<&Bound<'_, PyAny>>,
        vf: Option<&Bound<'_, PyAny>>,
        a0: Option<&Bound<'_, PyAny>>,
        af: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let (a, b) = start_and_end(q0, qf, ["q0", "qf"])?;
        let n = a.as_slice().len();
        let segment = PolynomialSegment::quintic(
            (a.as_slice(), &boundary(v0, "v0", n)?, &boundary(a0, "a0", n)?),
            (b.as_slice(), &boundary(vf, "vf", n)?, &boundary(af, "af", n)?),
            duration,
        )
        .or_raise()?;
        Ok(PyTrajectory::new(Box::new(segment), "quintic"))
    }

    /// A cubic spline through `waypoints` (shape `(k, n)`, k ≥ 2) at `times` (s, increasing):
    /// `velocities` `"continuous"` (C², from and to rest; default), `"heuristic"` (C¹, the
    /// notes' rule) or the waypoint velocities themselves (shape `(k, n)`).
    #[staticmethod]
    #[pyo3(signature = (waypoints, times, velocities = None))]
    fn cubic_spline(
        waypoints: &Bound<'_, PyAny>,
        times: &Bound<'_, PyAny>,
        velocities: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let w = matrix(waypoints, "waypoints", None)?;
        let n = w.cols;
        let times = vector(times, "times", w.rows, || "one per waypoint".to_owned())?;
        let v = match velocities {
            None => WaypointVelocities::continuous_at_rest(n),
            Some(obj) => match obj.extract::<String>().as_deref() {
                Ok("continuous") => WaypointVelocities::continuous_at_rest(n),
                Ok("heuristic") => WaypointVelocities::heuristic_at_rest(n),
                Ok(other) => {
                    return Err(pyo3::exceptions::PyValueError::new_err(format!(
                        "unknown velocities \"{other}\" (continuous, heuristic or an array)"
                    )));
                }
                Err(_) => {
                    let m =
                        matrix(obj, "velocities", Some((n, &|| "as the waypoints".to_owned())))?;
                    if m.rows != w.rows {
                        return Err(dimension(format!(
                            "velocities has {} rows, expected one per waypoint ({})",
                            m.rows, w.rows
                        )));
                    }
                    WaypointVelocities::Given(m.to_vecs())
                }
            },
        };
        let spline = CubicSpline::new(&w.to_vecs(), times.as_slice(), v).or_raise()?;
        Ok(PyTrajectory::new(Box::new(spline), "cubic_spline"))
    }

    /// The B-spline of `order` (default cubic, 4) that interpolates `points` (shape `(k, n)`) at
    /// `times`.
    #[staticmethod]
    #[pyo3(signature = (points, times, order = None))]
    fn bspline(
        points: &Bound<'_, PyAny>,
        times: &Bound<'_, PyAny>,
        order: Option<usize>,
    ) -> PyResult<Self> {
        let p = matrix(points, "points", None)?;
        let times = vector(times, "times", p.rows, || "one per point".to_owned())?;
        let order = order.unwrap_or_else(|| p.rows.clamp(2, 4));
        let spline = BSpline::interpolate(&p.to_vecs(), times.as_slice(), order).or_raise()?;
        Ok(PyTrajectory::new(Box::new(spline), "bspline"))
    }

    /// The time-optimal traversal (TOPP by reachability analysis, as TOPP-RA) of the C² cubic
    /// spline through `waypoints` (shape `(k, n)`) at path parameters `knots` (default 0, 1, …,
    /// k − 1) under per-joint velocity and acceleration limits, and the joint torque limits
    /// `max_torque` (len nv) of `model` when given; `intervals` grid steps (default 1000);
    /// path speeds `start_speed` and `end_speed` (default 0, rest to rest).
    #[staticmethod]
    #[pyo3(signature = (waypoints, max_velocity, max_acceleration, knots = None, intervals = 1000,
        start_speed = 0.0, end_speed = 0.0, model = None, max_torque = None))]
    #[allow(clippy::too_many_arguments)]
    fn time_optimal(
        py: Python<'_>,
        waypoints: &Bound<'_, PyAny>,
        max_velocity: &Bound<'_, PyAny>,
        max_acceleration: &Bound<'_, PyAny>,
        knots: Option<&Bound<'_, PyAny>>,
        intervals: usize,
        start_speed: f64,
        end_speed: f64,
        model: Option<&PyModel>,
        max_torque: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let w = matrix(waypoints, "waypoints", None)?;
        let n = w.cols;
        let knots: Vec<f64> = match knots {
            Some(k) => {
                vector(k, "knots", w.rows, || "one per waypoint".to_owned())?.as_slice().to_vec()
            }
            None => (0..w.rows).map(|i| i as f64).collect(),
        };
        let path =
            CubicSpline::new(&w.to_vecs(), &knots, WaypointVelocities::continuous_at_rest(n))
                .or_raise()?;
        let (vmax, amax) = (
            limits(max_velocity, "max_velocity", n)?,
            limits(max_acceleration, "max_acceleration", n)?,
        );
        let torque = match (model, max_torque) {
            (Some(m), Some(t)) => Some((m, limits(t, "max_torque", m.model.nv())?)),
            (None, None) => None,
            _ => {
                return Err(pyo3::exceptions::PyValueError::new_err(
                    "model and max_torque go together (torque limits need the robot's dynamics)",
                ));
            }
        };
        let start_speed = finite_time("start_speed", start_speed)?;
        let end_speed = finite_time("end_speed", end_speed)?;
        let motion = py.detach(|| {
            let mut options = TimeOptimalOptions::new(&vmax, &amax, intervals);
            options.start_speed = start_speed;
            options.end_speed = end_speed;
            if let Some((m, t)) = &torque {
                options.torque = Some(TorqueLimits { model: &m.model, max_torque: t });
            }
            TimeOptimal::with_options(&path, &options)
        });
        Ok(PyTrajectory::new(Box::new(motion.or_raise()?), "time_optimal"))
    }

    /// Number of coordinates.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    /// Duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// The generator: `"trapezoid"`, `"jerk_limited"`, `"cubic"`, …
    #[getter]
    fn kind(&self) -> &'static str {
        self.kind
    }

    /// Which derivatives never jump: `"C0"`, `"C1"`, `"C2"`, …
    #[getter]
    fn continuity(&self) -> String {
        self.inner.continuity().to_string()
    }

    /// What the generator changed or could not honour, one sentence each.
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.notes.clone()
    }

    /// The state at `t` (s, clamped to `[0, duration]`): `(position, velocity, acceleration)`,
    /// each len dim; with `jerk=True` the jerk as a fourth array.
    #[pyo3(signature = (t, jerk = false))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        jerk: bool,
    ) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let t = finite_time("t", t)?;
        let s = self.inner.sample(t);
        let mut items = vec![
            vec_out(py, s.position.as_slice()),
            vec_out(py, s.velocity.as_slice()),
            vec_out(py, s.acceleration.as_slice()),
        ];
        if jerk {
            items.push(vec_out(py, s.jerk.as_slice()));
        }
        pyo3::types::PyTuple::new(py, items)
    }

    /// The states at every time of `ts` (s, len T): `(positions, velocities, accelerations)`,
    /// each of shape `(T, dim)`; with `jerk=True` the jerks too. Runs without the GIL.
    #[pyo3(signature = (ts, jerk = false))]
    fn sample_many<'py>(
        &self,
        py: Python<'py>,
        ts: &Bound<'py, PyAny>,
        jerk: bool,
    ) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let ts = floats(ts, "ts")?.as_slice().to_vec();
        let n = self.inner.dim();
        let inner = &self.inner;
        let series = py.detach(|| {
            let mut out = [(); 4].map(|_| Vec::with_capacity(ts.len() * n));
            let mut s = Sample::zeros(n);
            for &t in &ts {
                inner.sample_into(t, &mut s);
                out[0].extend_from_slice(s.position.as_slice());
                out[1].extend_from_slice(s.velocity.as_slice());
                out[2].extend_from_slice(s.acceleration.as_slice());
                if jerk {
                    out[3].extend_from_slice(s.jerk.as_slice());
                }
            }
            out
        });
        let [p, v, a, j] = series;
        let t = ts.len();
        let mut items: Vec<Bound<'py, PyArray2<f64>>> =
            vec![rows_out(py, t, n, p)?, rows_out(py, t, n, v)?, rows_out(py, t, n, a)?];
        if jerk {
            items.push(rows_out(py, t, n, j)?);
        }
        pyo3::types::PyTuple::new(py, items)
    }

    fn __repr__(&self) -> String {
        format!(
            "linkwork.Trajectory({}, dim={}, duration={})",
            self.kind,
            self.inner.dim(),
            crate::arrays::num(self.inner.duration())
        )
    }
}
