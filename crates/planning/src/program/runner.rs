//! The runner: a program's statements on a controller manager, the trajectory level at a
//! divisor of the servo rate, tolerances, grasps, records and reports.

use std::cell::RefCell;
use std::rc::Rc;
use std::time::Instant;

use linkwork_control::{
    Controller, ControllerId, ControllerManager, EFFORT, Handle, Hardware, JointController,
    JointGains, JointLaw, POSITION, System, Tolerances, TrajectoryController, interface_name,
};
use linkwork_description::Model;
use linkwork_geometry::Pose;
use linkwork_trajectory::{Continuity, Sample, Trajectory};

use super::motion::{Motion, Motions, Refusal};
use super::report::Stats;
use super::{
    Cell, ObjectReport, Program, ProgramReport, RecordSample, RunOptions, Servo, Statement,
    StatementReport,
};
use crate::error::{Error, Result};

/// The trajectory level's state, shared with the servo's reference.
struct Level {
    /// The set point: its time, position, velocity, acceleration.
    t: f64,
    position: Vec<f64>,
    velocity: Vec<f64>,
    acceleration: Vec<f64>,
    /// The motion running and its start time (manager clock), if any.
    segment: Option<(f64, Box<dyn Trajectory>)>,
    /// Where to hold without a motion.
    hold: Vec<f64>,
    sample: Sample,
    updates: u64,
}

impl Level {
    /// The set point at `t`: the motion's sample (clamped to its end), or the hold.
    fn refresh(&mut self, t: f64) {
        self.t = t;
        match &self.segment {
            Some((start, trajectory)) => {
                let local = (t - start).clamp(0.0, trajectory.duration());
                trajectory.sample_into(local, &mut self.sample);
                self.position.copy_from_slice(self.sample.position.as_slice());
                if t < *start {
                    self.velocity.fill(0.0);
                    self.acceleration.fill(0.0);
                } else {
                    self.velocity.copy_from_slice(self.sample.velocity.as_slice());
                    self.acceleration.copy_from_slice(self.sample.acceleration.as_slice());
                }
            }
            None => {
                self.position.copy_from_slice(&self.hold);
                self.velocity.fill(0.0);
                self.acceleration.fill(0.0);
            }
        }
        self.updates += 1;
    }
}

/// The trajectory level: refreshes the set point at its own period; commands nothing itself.
struct TrajectoryLevel(Rc<RefCell<Level>>);

impl Controller for TrajectoryLevel {
    fn name(&self) -> &str {
        "trajectory"
    }
    fn command_interfaces(&self) -> Vec<String> {
        Vec::new()
    }
    fn state_interfaces(&self) -> Vec<String> {
        Vec::new()
    }
    fn update(&mut self, t: f64, _: f64, _: &[f64], _: &mut [f64]) -> linkwork_control::Result<()> {
        self.0.borrow_mut().refresh(t);
        Ok(())
    }
}

/// The servo level's reference: the last set point held to second order.
struct HeldSetpoint(Rc<RefCell<Level>>, usize);

impl Trajectory for HeldSetpoint {
    fn dim(&self) -> usize {
        self.1
    }
    fn duration(&self) -> f64 {
        f64::INFINITY
    }
    fn continuity(&self) -> Continuity {
        Continuity::C(0)
    }
    fn sample_into(&self, t: f64, out: &mut Sample) {
        let s = self.0.borrow();
        let dt = t - s.t;
        for k in 0..self.1 {
            let (p, v, a) = (s.position[k], s.velocity[k], s.acceleration[k]);
            out.position[k] = p + v * dt + 0.5 * a * dt * dt;
            out.velocity[k] = v + a * dt;
            out.acceleration[k] = a;
            out.jerk[k] = 0.0;
        }
    }
}

/// An object: its pose (tracked or simulated) and, when held, `X_tool,O`.
struct Object {
    name: String,
    pose: Pose,
    simulated: bool,
    held: Option<Pose>,
}

/// Runs [`Program`]s on a system: see the [module documentation](super).
pub struct Runner<S: System> {
    /// The effort servo's controller, law and gains (None for a position servo).
    effort_servo: Option<(ControllerId, JointLaw, JointGains)>,
    /// The servo's model without a held object.
    nominal: Model,
    motions: Motions,
    manager: ControllerManager<S>,
    level: Rc<RefCell<Level>>,
    positions: Vec<Handle>,
    efforts: Vec<Handle>,
    /// Where the last motion's reference ended.
    q_plan: Vec<f64>,
    objects: Vec<Object>,
    reports: Vec<StatementReport>,
    records: Vec<RecordSample>,
    /// Over all statements: Σe², count, max.
    sum: f64,
    count: u64,
    max_error: f64,
    sample: Sample,
    q: Vec<f64>,
}

fn invalid(what: &str) -> impl Fn(Refusal) -> Error + '_ {
    move |reason| Error::Invalid { what: what.to_owned(), reason }
}

impl<S: System> Runner<S> {
    /// A runner of programs in `cell` for `model` on `system` (its joints where the system has
    /// them: the runner starts from the positions it reads), with `options`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a model the runner cannot drive (a floating base, continuous or
    /// multi-coordinate joints), an unknown flange, limits of the wrong size, an obstacle that
    /// is not valid, and the hardware's refusals (lifecycle, interfaces, command modes).
    pub fn new(model: Model, system: S, cell: Cell, options: RunOptions) -> Result<Self> {
        let hw_err = invalid("hardware");
        let motions = Motions::new(model.clone(), cell, options).map_err(invalid("cell"))?;
        let n = motions.joints.len();
        let options = &motions.options;
        if !(1.0..=1e5).contains(&options.servo_rate) {
            return Err(Error::Invalid {
                what: "servo_rate".into(),
                reason: format!(
                    "must be in [1, 1e5] Hz, got {}",
                    super::support::short(options.servo_rate)
                ),
            });
        }
        if options.trajectory_divisor == 0 {
            return Err(Error::Invalid {
                what: "trajectory_divisor".into(),
                reason: "must be at least 1".into(),
            });
        }
        for (what, x) in [
            ("path_tolerance", options.path_tolerance),
            ("goal_tolerance", options.goal_tolerance),
            ("goal_time", options.goal_time),
            ("grasp_distance", options.grasp_distance),
            ("max_joint_step", options.max_joint_step),
        ] {
            if x.is_nan() || x <= 0.0 {
                return Err(Error::Invalid {
                    what: what.into(),
                    reason: format!("must be positive, got {x}"),
                });
            }
        }
        let mut hardware = Hardware::new(system).map_err(|e| hw_err(e.to_string()))?;
        hardware.configure().map_err(|e| hw_err(e.to_string()))?;
        hardware.activate().map_err(|e| hw_err(e.to_string()))?;
        let period = 1.0 / options.servo_rate;
        hardware.read(0.0, period).map_err(|e| hw_err(e.to_string()))?;
        let mut positions = Vec::with_capacity(n);
        for j in &motions.joints {
            positions.push(
                hardware
                    .states()
                    .handle(&interface_name(j, POSITION))
                    .map_err(|e| hw_err(e.to_string()))?,
            );
        }
        let q0: Vec<f64> = positions.iter().map(|h| hardware.states().get(*h)).collect();
        let level = Rc::new(RefCell::new(Level {
            t: 0.0,
            position: q0.clone(),
            velocity: vec![0.0; n],
            acceleration: vec![0.0; n],
            segment: None,
            hold: q0.clone(),
            sample: Sample::zeros(n),
            updates: 0,
        }));
        let reference = Box::new(HeldSetpoint(level.clone(), n));
        let names: Vec<&str> = motions.joints.iter().map(String::as_str).collect();
        let (servo, efforts): (Box<dyn Controller>, Vec<Handle>) = match options.servo {
            Servo::Position => (
                Box::new(
                    TrajectoryController::new("servo", &names, reference, Tolerances::none(n))
                        .map_err(|e| hw_err(e.to_string()))?,
                ),
                Vec::new(),
            ),
            Servo::Effort(law, gains) => {
                let mut efforts = Vec::with_capacity(n);
                for j in &names {
                    efforts.push(
                        hardware
                            .commands()
                            .handle(&interface_name(j, EFFORT))
                            .map_err(|e| hw_err(e.to_string()))?,
                    );
                }
                (
                    Box::new(
                        JointController::new("servo", law, gains, model.clone(), reference)
                            .map_err(|e| hw_err(e.to_string()))?,
                    ),
                    efforts,
                )
            }
        };
        let divisor = options.trajectory_divisor;
        let mut manager = ControllerManager::new(hardware, options.servo_rate)
            .map_err(|e| hw_err(e.to_string()))?;
        // The trajectory level first, so that a set point due on a tick reaches the servo on it.
        let trajectory = manager
            .load(Box::new(TrajectoryLevel(level.clone())), divisor)
            .map_err(|e| hw_err(e.to_string()))?;
        let servo = manager.load(servo, 1).map_err(|e| hw_err(e.to_string()))?;
        manager.activate(trajectory).map_err(|e| hw_err(e.to_string()))?;
        manager.activate(servo).map_err(|e| hw_err(e.to_string()))?;
        let effort_servo = match options.servo {
            Servo::Position => None,
            Servo::Effort(law, gains) => Some((servo, law, gains)),
        };
        let system = manager.hardware().system();
        let objects = motions
            .cell
            .objects
            .iter()
            .map(|o| {
                let simulated = system.object_pose(&o.name);
                Object {
                    name: o.name.clone(),
                    pose: simulated.unwrap_or(o.pose),
                    simulated: simulated.is_some(),
                    held: None,
                }
            })
            .collect();
        Ok(Runner {
            effort_servo,
            nominal: model,
            motions,
            manager,
            level,
            positions,
            efforts,
            q_plan: q0.clone(),
            objects,
            reports: Vec::new(),
            records: Vec::new(),
            sum: 0.0,
            count: 0,
            max_error: 0.0,
            sample: Sample::zeros(n),
            q: q0,
        })
    }

    /// The controller manager (its hardware, clock and counters).
    pub fn manager(&self) -> &ControllerManager<S> {
        &self.manager
    }

    /// The moving joints, in the model's order.
    pub fn joints(&self) -> &[String] {
        &self.motions.joints
    }

    /// `X_W,F` of frame `name` now (any name a program may use).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a name the cell does not have.
    pub fn frame(&mut self, name: &str) -> Result<Pose> {
        let objects = self.object_poses();
        self.motions.value(name, &self.q_plan, &objects).map_err(invalid("frame"))
    }

    /// Runs every statement of `program` in order. On the first failure the robot is held
    /// where it is and the error names the statement; [`report`](Self::report) still has what
    /// ran before it.
    ///
    /// # Errors
    /// [`Error::Statement`] for a statement that cannot be done (refused before moving, or a
    /// failure of the system), [`Error::Tolerance`] for a joint that left its tolerance.
    pub fn run(&mut self, program: &Program) -> Result<ProgramReport> {
        for (index, statement) in program.statements.iter().enumerate() {
            if let Err(e) = self.execute(index, statement) {
                self.stop_here();
                return Err(e);
            }
        }
        Ok(self.report())
    }

    /// What the run did so far.
    pub fn report(&self) -> ProgramReport {
        let n = self.motions.joints.len();
        let mut peak = vec![0.0f64; n];
        for r in &self.reports {
            for (p, x) in peak.iter_mut().zip(&r.peak_effort) {
                *p = p.max(*x);
            }
        }
        ProgramReport {
            joints: self.motions.joints.clone(),
            statements: self.reports.clone(),
            ticks: self.manager.ticks(),
            trajectory_updates: self.level.borrow().updates,
            duration: self.manager.ticks() as f64 * self.manager.period(),
            // (+ 0.0: an empty sum is −0.0)
            motion_time: self.reports.iter().map(|r| r.motion_time).sum::<f64>() + 0.0,
            planning_time: self.reports.iter().map(|r| r.planning_time).sum::<f64>() + 0.0,
            rms_error: (self.sum / self.count.max(1) as f64).sqrt(),
            max_error: self.max_error,
            peak_effort: peak,
            objects: self
                .objects
                .iter()
                .map(|o| ObjectReport {
                    name: o.name.clone(),
                    pose: o.pose,
                    held: o.held.is_some(),
                    simulated: o.simulated,
                })
                .collect(),
            records: self.records.clone(),
        }
    }

    /// Holds the robot where the last motion ended for `seconds` (s).
    ///
    /// # Errors
    /// A failure of the system while holding.
    pub fn hold(&mut self, seconds: f64) -> Result<()> {
        let index = self.reports.len();
        let ticks = (seconds.max(0.0) * self.motions.options.servo_rate).round() as u64;
        for _ in 0..ticks {
            self.tick(index, "hold", None)?;
        }
        Ok(())
    }

    /// The robot held at its measured position: no motion, the hold there.
    fn stop_here(&mut self) {
        let mut level = self.level.borrow_mut();
        level.segment = None;
        level.hold.copy_from_slice(&self.q);
        let t = level.t;
        level.refresh(t);
        self.q_plan.copy_from_slice(&self.q);
    }

    fn object_poses(&self) -> Vec<(String, Pose)> {
        self.objects.iter().map(|o| (o.name.clone(), o.pose)).collect()
    }

    fn execute(&mut self, index: usize, statement: &Statement) -> Result<()> {
        let op = statement.op();
        let refuse = |reason: Refusal| Error::Statement { index, op, reason };
        let started = Instant::now();
        let objects = self.object_poses();
        let q0 = self.q_plan.clone();
        let m = &mut self.motions;
        let motion = match statement {
            Statement::MoveJ { target } => {
                let q1 = m.joint_target(target, &q0, &objects).map_err(refuse)?;
                Some(m.movej(&q0, &q1).map_err(refuse)?)
            }
            Statement::PlanTo { target } => {
                let q1 = m.joint_target(target, &q0, &objects).map_err(refuse)?;
                Some(m.plan_to(&q0, &q1).map_err(refuse)?)
            }
            Statement::MoveL { to, deviation } => {
                Some(m.movel(&q0, to, *deviation, &objects).map_err(refuse)?)
            }
            Statement::MoveC { via, to } => Some(m.movec(&q0, via, to, &objects).map_err(refuse)?),
            Statement::MoveVia { through, to, max_deviation } => {
                Some(m.move_via(&q0, through, to, *max_deviation, &objects).map_err(refuse)?)
            }
            Statement::SetFrame { name, value } => {
                m.set_frame(name, value, &q0, &objects).map_err(refuse)?;
                None
            }
            Statement::Grasp { object } => {
                self.grasp(object).map_err(refuse)?;
                None
            }
            Statement::Release => {
                self.release().map_err(refuse)?;
                None
            }
            Statement::Expect { object, at, tolerance } => {
                let pose = objects
                    .iter()
                    .find(|o| o.0 == *object)
                    .map(|o| o.1)
                    .ok_or_else(|| refuse(format!("no object \"{object}\"")))?;
                let want = m.value(at, &q0, &objects).map_err(refuse)?;
                let off = (pose.translation - want.translation).norm();
                if off.is_nan() || off > *tolerance {
                    return Err(refuse(format!(
                        "\"{object}\" is {off:.4} m from \"{at}\" (tolerance {tolerance} m)"
                    )));
                }
                None
            }
            Statement::Wait { seconds } => {
                if !(seconds.is_finite() && *seconds >= 0.0) {
                    return Err(refuse(format!("seconds must be ≥ 0 and finite, got {seconds}")));
                }
                None
            }
        };
        let planning_time = started.elapsed().as_secs_f64();
        let start = self.manager.ticks() as f64 * self.manager.period();
        let mut report = StatementReport {
            index,
            op,
            planning_time,
            start,
            end: start,
            motion_time: 0.0,
            rms_error: 0.0,
            max_error: 0.0,
            peak_effort: vec![0.0; self.motions.joints.len()],
            deviation: 0.0,
            planned: None,
        };
        if let Some(motion) = motion {
            self.run_motion(index, op, motion, &mut report)?;
        } else if let Statement::Wait { seconds } = statement {
            let ticks = (seconds * self.motions.options.servo_rate).round() as u64;
            let mut stats = Stats::new(self.motions.joints.len());
            for _ in 0..ticks {
                self.tick(index, op, Some(&mut stats))?;
            }
            stats.into_report(&mut report);
        }
        report.end = self.manager.ticks() as f64 * self.manager.period();
        self.reports.push(report);
        Ok(())
    }

    fn grasp(&mut self, name: &str) -> std::result::Result<(), Refusal> {
        if let Some(o) = self.objects.iter().find(|o| o.held.is_some()) {
            return Err(format!("the tool already holds \"{}\"", o.name));
        }
        let x_w_tool = self.motions.tool_pose(&self.q);
        let distance = self.motions.options.grasp_distance;
        let flange = self.motions.cell.flange.clone();
        let Some(k) = self.objects.iter().position(|o| o.name == name) else {
            let names: Vec<&str> = self.objects.iter().map(|o| o.name.as_str()).collect();
            return Err(format!("no object \"{name}\" (there are: {})", names.join(", ")));
        };
        let pose = self.objects[k].pose;
        let off = (pose.translation - x_w_tool.translation).norm();
        if off > distance {
            return Err(format!(
                "\"{name}\" is {off:.3} m from the tool, farther than the grasp distance {distance} m"
            ));
        }
        let simulated = self
            .manager
            .hardware_mut()
            .system_mut()
            .attach_object(name, &flange)
            .map_err(|e| e.to_string())?;
        let o = &mut self.objects[k];
        o.simulated = simulated;
        o.held = Some(x_w_tool.inverse() * pose);
        // The collision checks carry the object from now on, and — when the system simulates
        // it, so that the plant carries it too — the effort servo's model: X_flange,O =
        // E · X_tool,O.
        let x_flange_o = self.motions.cell.tool * x_w_tool.inverse() * pose;
        let object = self.motions.cell.objects[k].clone();
        let model = super::support::with_object(&self.nominal, &flange, &object, &x_flange_o)?;
        self.motions.hold_object(Some(&model))?;
        if simulated { self.swap_servo(model) } else { Ok(()) }
    }

    /// The effort servo replaced by one on `model` (a held object added or removed); nothing
    /// for a position servo.
    fn swap_servo(&mut self, model: Model) -> std::result::Result<(), Refusal> {
        let Some((old, law, gains)) = self.effort_servo else { return Ok(()) };
        let n = self.motions.joints.len();
        let reference = Box::new(HeldSetpoint(self.level.clone(), n));
        let servo = JointController::new("servo", law, gains, model, reference)
            .map_err(|e| e.to_string())?;
        let m = &mut self.manager;
        m.deactivate(old).map_err(|e| e.to_string())?;
        let id = m.load(Box::new(servo), 1).map_err(|e| e.to_string())?;
        m.activate(id).map_err(|e| e.to_string())?;
        self.effort_servo = Some((id, law, gains));
        Ok(())
    }

    fn release(&mut self) -> std::result::Result<(), Refusal> {
        let Some(k) = self.objects.iter().position(|o| o.held.is_some()) else {
            return Err("the tool holds nothing".into());
        };
        let name = self.objects[k].name.clone();
        self.manager.hardware_mut().system_mut().detach_object(&name).map_err(|e| e.to_string())?;
        let simulated = self.objects[k].simulated;
        self.objects[k].held = None;
        self.motions.hold_object(None)?;
        if simulated { self.swap_servo(self.nominal.clone()) } else { Ok(()) }
    }

    /// Runs `motion` from the next trajectory tick, then settles at its end.
    fn run_motion(
        &mut self,
        index: usize,
        op: &'static str,
        motion: Motion,
        report: &mut StatementReport,
    ) -> Result<()> {
        let options = &self.motions.options;
        let (divisor, period) = (options.trajectory_divisor, self.manager.period());
        let (path_tolerance, goal_tolerance, goal_time) =
            (options.path_tolerance, options.goal_tolerance, options.goal_time);
        let first = self.manager.ticks().div_ceil(divisor) * divisor;
        let start = first as f64 * period;
        let duration = motion.trajectory.duration();
        let n = self.motions.joints.len();
        let mut goal = Sample::zeros(n);
        motion.trajectory.sample_into(duration, &mut goal);
        let goal: Vec<f64> = goal.position.iter().copied().collect();
        report.motion_time = duration;
        report.deviation = motion.deviation;
        report.planned = motion.planned;
        self.level.borrow_mut().segment = Some((start, motion.trajectory));
        let mut stats = Stats::new(n);
        let max_ticks = ((duration + goal_time) / period).ceil() as u64 + divisor + 2;
        for _ in 0..max_ticks {
            let t = self.tick(index, op, Some(&mut stats))?;
            let (joint, error) = stats.last_worst;
            if t <= start + duration {
                if error > path_tolerance {
                    return Err(self.tolerance(index, op, "path", joint, t, path_tolerance));
                }
                continue;
            }
            let (worst, e) = goal
                .iter()
                .zip(&self.q)
                .map(|(g, q)| g - q)
                .enumerate()
                .fold((0, 0.0f64), |m, (j, e)| if e.abs() > m.1.abs() { (j, e) } else { m });
            if e.abs() <= goal_tolerance {
                break;
            }
            if t >= start + duration + goal_time {
                let name = self.motions.joints[worst].clone();
                return Err(Error::Tolerance {
                    index,
                    op,
                    phase: "goal",
                    joint: name,
                    time: t,
                    error: e,
                    tolerance: goal_tolerance,
                });
            }
        }
        let mut level = self.level.borrow_mut();
        level.segment = None;
        level.hold.copy_from_slice(&goal);
        drop(level);
        self.q_plan = goal;
        stats.into_report(report);
        Ok(())
    }

    fn tolerance(
        &self,
        index: usize,
        op: &'static str,
        phase: &'static str,
        joint: usize,
        time: f64,
        tolerance: f64,
    ) -> Error {
        let reference = self.reference_at(time);
        Error::Tolerance {
            index,
            op,
            phase,
            joint: self.motions.joints[joint].clone(),
            time,
            error: reference[joint] - self.q[joint],
            tolerance,
        }
    }

    /// The exact reference at `t` (not the held set point).
    fn reference_at(&self, t: f64) -> Vec<f64> {
        let level = self.level.borrow();
        match &level.segment {
            Some((start, trajectory)) => {
                let mut s = Sample::zeros(self.q.len());
                trajectory.sample_into((t - start).clamp(0.0, trajectory.duration()), &mut s);
                s.position.iter().copied().collect()
            }
            None => level.hold.clone(),
        }
    }

    /// One servo tick: measured positions into `q`, errors against the exact reference into
    /// `stats`, held objects moved, a record if due. Returns the tick's time.
    fn tick(&mut self, index: usize, op: &'static str, stats: Option<&mut Stats>) -> Result<f64> {
        let k = self.manager.ticks();
        let t = k as f64 * self.manager.period();
        self.manager.tick().map_err(|e| Error::Statement { index, op, reason: e.to_string() })?;
        let hw = self.manager.hardware();
        for (q, h) in self.q.iter_mut().zip(&self.positions) {
            *q = hw.states().get(*h);
        }
        {
            let level = self.level.borrow();
            match &level.segment {
                Some((start, trajectory)) => {
                    let local = (t - start).clamp(0.0, trajectory.duration());
                    trajectory.sample_into(local, &mut self.sample);
                }
                None => {
                    for (s, h) in self.sample.position.iter_mut().zip(&level.hold) {
                        *s = *h;
                    }
                }
            }
        }
        if let Some(stats) = stats {
            let mut worst = (0, 0.0f64);
            for (j, (want, q)) in self.sample.position.iter().zip(&self.q).enumerate() {
                let e = (want - q).abs();
                stats.sum += e * e;
                if e > worst.1 || e.is_nan() {
                    worst = (j, e);
                }
            }
            stats.count += self.q.len() as u64;
            stats.max = stats.max.max(worst.1);
            stats.last_worst = worst;
            for (p, h) in stats.peak.iter_mut().zip(&self.efforts) {
                *p = p.max(hw.commands().get(*h).abs());
            }
            self.sum += stats.sum_delta();
            self.count += self.q.len() as u64;
            self.max_error = self.max_error.max(worst.1);
            if worst.1.is_nan() {
                return Err(Error::Statement {
                    index,
                    op,
                    reason: "the measured joint positions are not finite".into(),
                });
            }
        }
        let every = self.motions.options.record_every;
        let record = every > 0 && k.is_multiple_of(every);
        self.update_objects();
        if record {
            let hw = self.manager.hardware();
            let effort = self.efforts.iter().map(|h| hw.commands().get(*h)).collect();
            let effort = if self.efforts.is_empty() { vec![0.0; self.q.len()] } else { effort };
            self.records.push(RecordSample {
                t,
                statement: index,
                q: self.q.clone(),
                reference: self.sample.position.iter().copied().collect(),
                effort,
                objects: self.objects.iter().map(|o| o.pose).collect(),
            });
        }
        Ok(t)
    }

    /// Simulated objects read back; held ones that are not simulated carried with the tool.
    fn update_objects(&mut self) {
        let system = self.manager.hardware().system();
        let carried = self.objects.iter().any(|o| o.held.is_some() && !o.simulated);
        // Disjoint fields: the measured joints are read while the kinematics buffers are
        // written, without a copy per tick.
        let x_w_tool = carried.then(|| self.motions.tool_pose(&self.q));
        for o in &mut self.objects {
            if o.simulated {
                if let Some(p) = system.object_pose(&o.name) {
                    o.pose = p;
                }
            } else if let (Some(x_tool_o), Some(x)) = (o.held, x_w_tool) {
                o.pose = x * x_tool_o;
            }
        }
    }
}
