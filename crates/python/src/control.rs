//! Control loops on simulated hardware: linkwork's joint controllers (PD, PD + gravity, PID,
//! computed torque) through the ros2_control-like controller manager, or a controller written in
//! Python, on the rigid-body dynamics plant or on rapier.

use std::sync::Arc;

use numpy::PyArray2;
use pyo3::prelude::*;

use linkwork::control::{
    Controller, ControllerManager, DynamicsSystem, EFFORT, Hardware, Integrator, JointController,
    JointGains, JointLaw, MockSystem, POSITION, System, Tolerances, TrajectoryController, VELOCITY,
    interface_name,
};
use linkwork::description::{JointKind, Model};
use linkwork::trajectory::{Continuity, Sample, Trajectory};

use crate::arrays::{positive, rows_out, vec_out, vector};
use crate::errors::{Kind, error};
use crate::model::PyModel;
use crate::trajectory::PyTrajectory;

/// A shared trajectory as the owned one a controller takes.
struct Shared(Arc<dyn Trajectory + Send + Sync>);

impl Trajectory for Shared {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn duration(&self) -> f64 {
        self.0.duration()
    }
    fn continuity(&self) -> Continuity {
        self.0.continuity()
    }
    fn sample_into(&self, t: f64, out: &mut Sample) {
        self.0.sample_into(t, out)
    }
}

/// The moving joints' names.
fn joints(model: &Model) -> Vec<String> {
    model
        .joints()
        .iter()
        .filter(|j| j.nv() > 0 && j.kind != JointKind::FreeFlyer)
        .map(|j| j.name.clone())
        .collect()
}

fn law(name: &str) -> PyResult<(JointLaw, bool)> {
    Ok(match name {
        "pd" => (JointLaw::Pd, false),
        "pd_gravity" => (JointLaw::PdGravity, false),
        "pid_gravity" => (JointLaw::PidGravity, true),
        "computed_torque" => (JointLaw::ComputedTorque, false),
        "computed_torque_integral" => (JointLaw::ComputedTorqueIntegral, true),
        other => {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "unknown controller \"{other}\" (pd, pd_gravity, pid_gravity, computed_torque, \
                 computed_torque_integral)"
            )));
        }
    })
}

/// What a control run recorded, one row per tick.
#[pyclass(module = "linkwork", name = "Run", frozen, get_all)]
pub(crate) struct PyRun {
    /// Tick times (s), len T.
    times: Py<numpy::PyArray1<f64>>,
    /// Measured joint positions, shape `(T, n)`.
    position: Py<PyArray2<f64>>,
    /// Measured joint velocities, shape `(T, n)`.
    velocity: Py<PyArray2<f64>>,
    /// Joint efforts applied, shape `(T, n)` (N·m or N).
    effort: Py<PyArray2<f64>>,
    /// The reference positions, shape `(T, n)` (empty for a Python controller).
    reference: Py<PyArray2<f64>>,
    /// The moving joints, in column order.
    joints: Vec<String>,
    /// `"dynamics"` or `"rapier"`.
    backend: &'static str,
}

struct Record {
    times: Vec<f64>,
    position: Vec<f64>,
    velocity: Vec<f64>,
    effort: Vec<f64>,
    reference: Vec<f64>,
}

impl Record {
    fn with_capacity(ticks: usize, n: usize) -> Self {
        // Grown as needed beyond a million ticks.
        let ticks = ticks.min(1 << 20);
        Record {
            times: Vec::with_capacity(ticks),
            position: Vec::with_capacity(ticks * n),
            velocity: Vec::with_capacity(ticks * n),
            effort: Vec::with_capacity(ticks * n),
            reference: Vec::new(),
        }
    }

    fn into_py(
        self,
        py: Python<'_>,
        joints: Vec<String>,
        backend: &'static str,
    ) -> PyResult<PyRun> {
        let (t, n) = (self.times.len(), joints.len());
        let r = if self.reference.is_empty() { 0 } else { t };
        Ok(PyRun {
            times: vec_out(py, &self.times).unbind(),
            position: rows_out(py, t, n, self.position)?.unbind(),
            velocity: rows_out(py, t, n, self.velocity)?.unbind(),
            effort: rows_out(py, t, n, self.effort)?.unbind(),
            reference: rows_out(py, r, n, self.reference)?.unbind(),
            joints,
            backend,
        })
    }
}

/// Reads the moving joints' positions, velocities and efforts from `states`.
struct Handles {
    position: Vec<linkwork::control::Handle>,
    velocity: Vec<linkwork::control::Handle>,
    effort: Vec<linkwork::control::Handle>,
}

impl Handles {
    fn new<S: System>(hw: &Hardware<S>, joints: &[String]) -> linkwork::control::Result<Self> {
        let h = |q: &str| -> linkwork::control::Result<Vec<_>> {
            joints.iter().map(|j| hw.states().handle(&interface_name(j, q))).collect()
        };
        Ok(Handles { position: h(POSITION)?, velocity: h(VELOCITY)?, effort: h(EFFORT)? })
    }

    fn record<S: System>(&self, hw: &Hardware<S>, t: f64, out: &mut Record) {
        let s = hw.states();
        out.times.push(t);
        out.position.extend(self.position.iter().map(|&h| s.get(h)));
        out.velocity.extend(self.velocity.iter().map(|&h| s.get(h)));
        out.effort.extend(self.effort.iter().map(|&h| s.get(h)));
    }
}

/// The simulated hardware: the rigid-body plant, or rapier.
enum Plant {
    Dynamics(Box<DynamicsSystem>),
    Rapier(Box<linkwork::sim::RapierSystem>),
}

fn plant(model: &Model, backend: &str, q0: &[f64], v0: &[f64]) -> Result<Plant, String> {
    match backend {
        "dynamics" => {
            let mut p = DynamicsSystem::new(model.clone())
                .and_then(|p| p.with_integrator(Integrator::Rk4, 1))
                .map_err(|e| e.to_string())?;
            p.set_state(q0, v0).map_err(|e| e.to_string())?;
            Ok(Plant::Dynamics(Box::new(p)))
        }
        "rapier" => {
            let mut s = linkwork::sim::RapierSystem::builder(model.clone())
                .build()
                .map_err(|e| e.to_string())?;
            s.set_joint_state(q0, v0).map_err(|e| e.to_string())?;
            Ok(Plant::Rapier(Box::new(s)))
        }
        "mock" => Err("the mock mirrors commands and has no dynamics for torques to act on: \
                       use track(..., backend=\"mock\"), whose trajectory controller sends it \
                       positions"
            .to_owned()),
        other => Err(format!("unknown backend \"{other}\" (dynamics, rapier, or mock in track)")),
    }
}

fn ticks(duration: f64, rate: f64) -> PyResult<usize> {
    let n = (duration * rate).round();
    // Every tick is recorded (three rows of n floats): 1e7 ticks of a 7-joint arm are 1.7 GB.
    if !(1.0..=1e7).contains(&n) {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "duration × rate = {n} ticks: between 1 and 1e7"
        )));
    }
    Ok(n as usize + 1)
}

fn tracked<S: System>(
    system: S,
    controller: Box<dyn Controller>,
    joints: &[String],
    reference: &dyn Trajectory,
    rate: f64,
    count: usize,
) -> linkwork::control::Result<Record> {
    let mut hw = Hardware::new(system)?;
    hw.configure()?;
    hw.activate()?;
    let mut manager = ControllerManager::new(hw, rate)?;
    let id = manager.load(controller, 1)?;
    manager.activate(id)?;
    let handles = Handles::new(manager.hardware(), joints)?;
    let mut record = Record::with_capacity(count, joints.len());
    record.reference.reserve(count.min(1 << 20) * joints.len());
    let mut sample = Sample::zeros(reference.dim());
    for k in 0..count {
        let t = k as f64 / rate;
        manager.tick()?;
        handles.record(manager.hardware(), t, &mut record);
        reference.sample_into(t, &mut sample);
        record.reference.extend_from_slice(sample.position.as_slice());
    }
    Ok(record)
}

/// Tracks `reference` (a Trajectory of the moving joints) with linkwork's joint controller on
/// simulated hardware, through the controller manager at `rate` Hz, for the reference's
/// duration (or `duration` s). `controller`: `"pd"`, `"pd_gravity"`, `"pid_gravity"`,
/// `"computed_torque"` (default) or `"computed_torque_integral"`, with gains from the natural
/// frequency `omega` (rad/s) and damping `zeta`; `backend`: `"dynamics"` (the RK4 rigid-body
/// plant), `"rapier"`, or `"mock"` (ros2_control's mock hardware, which mirrors position
/// commands: the trajectory controller forwards the reference to it and `controller` is not
/// used — for testing a pipeline without a plant). The plant is `plant` when given (the controller keeps `model`: a model
/// error), starting on the reference's initial state. Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (model, reference, controller = "computed_torque", backend = "dynamics",
    rate = 1000.0, omega = 20.0, zeta = 1.0, duration = None, plant = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn track(
    py: Python<'_>,
    model: &PyModel,
    reference: &PyTrajectory,
    controller: &str,
    backend: &str,
    rate: f64,
    omega: f64,
    zeta: f64,
    duration: Option<f64>,
    plant: Option<&PyModel>,
) -> PyResult<PyRun> {
    let rate = positive("rate", rate)?;
    let (law, integral) = law(controller)?;
    let gains = if integral {
        JointGains::natural_with_integral(positive("omega", omega)?)
    } else {
        JointGains::natural(positive("omega", omega)?, positive("zeta", zeta)?)
    };
    let reference = reference.shared();
    let count = ticks(duration.unwrap_or(reference.duration()), rate)?;
    let controller_model = (*model.model).clone();
    let plant_model = plant.map_or_else(|| controller_model.clone(), |p| (*p.model).clone());
    let joints = joints(&controller_model);
    let backend_name: &'static str = match backend {
        "rapier" => "rapier",
        "mock" => "mock",
        _ => "dynamics",
    };
    let backend = backend.to_owned();
    let names = joints.clone();
    let record = py.detach(move || -> Result<Record, String> {
        let shared = || Box::new(Shared(Arc::clone(&reference)));
        if backend == "mock" {
            // ros2_control's mock hardware: position commands become position states, so the
            // trajectory controller (positions and velocities forwarded) is what runs on it.
            let joint_names: Vec<&str> = names.iter().map(String::as_str).collect();
            let controller = TrajectoryController::new(
                "trajectory_controller",
                &joint_names,
                shared(),
                Tolerances::none(names.len()),
            )
            .map_err(|e| e.to_string())?;
            let mock = MockSystem::for_model(&plant_model).map_err(|e| e.to_string())?;
            return tracked(mock, Box::new(controller), &names, &*reference, rate, count)
                .map_err(|e| e.to_string());
        }
        let start = reference.sample(0.0);
        let hardware = self::plant(
            &plant_model,
            &backend,
            start.position.as_slice(),
            start.velocity.as_slice(),
        )?;
        let controller: Box<dyn Controller> = Box::new(
            JointController::new("joint_controller", law, gains, controller_model, shared())
                .map_err(|e| e.to_string())?,
        );
        let run = match hardware {
            Plant::Dynamics(p) => tracked(*p, controller, &names, &*reference, rate, count),
            Plant::Rapier(s) => tracked(*s, controller, &names, &*reference, rate, count),
        };
        run.map_err(|e| e.to_string())
    });
    record.map_err(|m| error(Kind::Control, m))?.into_py(py, joints, backend_name)
}

/// Runs a controller written in Python on simulated hardware: every tick at `rate` Hz,
/// `controller(t, q, v)` (s; positions and velocities of the moving joints, len n) returns the
/// joint efforts (N·m or N, len n), for `duration` s from `q0`, `v0` (default: the neutral
/// configuration at rest). `backend`: `"dynamics"` or `"rapier"` (the mock mirrors commands and
/// has no dynamics for torques to act on: use `track(..., backend="mock")`). The controller's
/// exception stops the run and is raised.
#[pyfunction]
#[pyo3(signature = (model, controller, duration, rate = 1000.0, backend = "dynamics", q0 = None, v0 = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn simulate(
    py: Python<'_>,
    model: &PyModel,
    controller: &Bound<'_, PyAny>,
    duration: f64,
    rate: f64,
    backend: &str,
    q0: Option<&Bound<'_, PyAny>>,
    v0: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyRun> {
    let rate = positive("rate", rate)?;
    let count = ticks(positive("duration", duration)?, rate)?;
    let m = &model.model;
    let joints = joints(m);
    let n = joints.len();
    let q0 = match q0 {
        Some(q) => vector(q, "q0", n, || "one per moving joint".into())?.as_slice().to_vec(),
        None => vec![0.0; n],
    };
    let v0 = match v0 {
        Some(v) => vector(v, "v0", n, || "one per moving joint".into())?.as_slice().to_vec(),
        None => vec![0.0; n],
    };
    let hardware = plant(m, backend, &q0, &v0).map_err(|e| error(Kind::Control, e))?;
    let record = match hardware {
        Plant::Dynamics(p) => python_loop(py, *p, controller, &joints, rate, count),
        Plant::Rapier(s) => python_loop(py, *s, controller, &joints, rate, count),
    }?;
    record.into_py(py, joints, if backend == "rapier" { "rapier" } else { "dynamics" })
}

fn python_loop<S: System>(
    py: Python<'_>,
    system: S,
    controller: &Bound<'_, PyAny>,
    joints: &[String],
    rate: f64,
    count: usize,
) -> PyResult<Record> {
    let n = joints.len();
    let control = |e: linkwork::control::Error| error(Kind::Control, e.to_string());
    let mut hw = Hardware::new(system).map_err(control)?;
    hw.configure().map_err(control)?;
    hw.activate().map_err(control)?;
    let efforts: Vec<String> = joints.iter().map(|j| interface_name(j, EFFORT)).collect();
    let names: Vec<&str> = efforts.iter().map(String::as_str).collect();
    hw.switch_command_modes(&names, &[]).map_err(control)?;
    let commands = names
        .iter()
        .map(|c| hw.commands().handle(c))
        .collect::<Result<Vec<_>, _>>()
        .map_err(control)?;
    let handles = Handles::new(&hw, joints).map_err(control)?;
    let period = 1.0 / rate;
    let mut record = Record::with_capacity(count, n);
    for k in 0..count {
        let t = k as f64 * period;
        hw.read(t, period).map_err(control)?;
        let s = hw.states();
        let q: Vec<f64> = handles.position.iter().map(|&h| s.get(h)).collect();
        let v: Vec<f64> = handles.velocity.iter().map(|&h| s.get(h)).collect();
        let tau = controller.call1((t, vec_out(py, &q), vec_out(py, &v)))?;
        let tau = vector(&tau, "the controller's efforts", n, || "one per moving joint".into())?;
        for (&h, &value) in commands.iter().zip(tau.as_slice()) {
            hw.commands_mut().set(h, value);
        }
        hw.write(t, period).map_err(control)?;
        handles.record(&hw, t, &mut record);
    }
    Ok(record)
}

#[pymethods]
impl PyRun {
    /// Root-mean-square tracking error per joint (rad or m; needs a reference).
    fn rms_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        use numpy::PyArrayMethods;
        let p = self.position.bind(py).readonly();
        let r = self.reference.bind(py).readonly();
        let (p, r) = (p.as_array(), r.as_array());
        if r.is_empty() {
            return Err(error(Kind::Control, "this run has no reference (a Python controller)"));
        }
        let rows = p.nrows().max(1) as f64;
        let rms: Vec<f64> = (0..p.ncols())
            .map(|j| ((&p.column(j) - &r.column(j)).mapv(|e| e * e).sum() / rows).sqrt())
            .collect();
        Ok(vec_out(py, &rms))
    }
}
