//! From statements to joint motions, computed whole before the robot moves: targets through the
//! cell's frames and position equations, inverse kinematics of Cartesian paths at the
//! trajectory rate, planned motions, and the checks (limits, configuration changes,
//! collisions) that refuse a statement before it runs.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use linkwork_description::{JointKind, Model};
use linkwork_geometry::{Pose, TransformEquation};
use linkwork_kinematics::ik::{IkOptions, IkSolver};
use linkwork_kinematics::{Data, forward_kinematics, frame_pose};
use linkwork_trajectory::{
    CartesianArc, CartesianLine, CartesianTrajectory, CartesianViaPath, CubicSpline, Sample,
    Synchronization, Trajectory, TrapezoidMove, WaypointVelocities,
};

use super::support::{
    Still, check_duration, check_name, check_pose, circle, short, time_of_parameter,
};
use super::{BUILT_IN_FRAMES, Cell, FrameValue, RunOptions, Target};
use crate::robot::{RobotOptions, RobotWorld, Scene};
use crate::rrt::{PlanOptions, rrt_connect};
use crate::space::{DEFAULT_RESOLUTION, Problem};
use crate::timing::{TimingOptions, time_parameterize};

/// A statement's failure, before it is given its index and name.
pub(crate) type Refusal = String;

/// A joint motion ready to run, and what planning it measured.
pub(crate) struct Motion {
    pub(crate) trajectory: Box<dyn Trajectory>,
    /// The largest distance (m) of the tool centre point from the Cartesian path, sampled
    /// between the set points (0 for joint motions).
    pub(crate) deviation: f64,
    /// Planner samples and the path's length in joint space (planned motions).
    pub(crate) planned: Option<(usize, f64)>,
}

/// What the motions need: the model, the cell's poses, IK, the obstacles.
pub(crate) struct Motions {
    pub(crate) model: Model,
    pub(crate) cell: Cell,
    pub(crate) options: RunOptions,
    pub(crate) data: Data,
    pub(crate) flange: usize,
    pub(crate) joints: Vec<String>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Per joint: revolute (else prismatic).
    revolute: Vec<bool>,
    ik: IkSolver,
    world: Option<RobotWorld>,
    /// The world with the held object on the flange, while one is held.
    held_world: Option<RobotWorld>,
    /// The obstacles and options the world is built from (rebuilt with a held object).
    scene: Option<(Scene, RobotOptions)>,
    /// Frames set by statements (`X_W,F` or transforms).
    pub(crate) values: BTreeMap<String, Pose>,
}

impl Motions {
    pub(crate) fn new(model: Model, cell: Cell, options: RunOptions) -> Result<Self, Refusal> {
        if model.root() != linkwork_description::RootJoint::Fixed {
            return Err(format!("robot \"{}\" must have a fixed base", model.name()));
        }
        let (mut joints, mut revolute) = (Vec::new(), Vec::new());
        for j in model.joints().iter().filter(|j| j.nv() > 0) {
            match j.kind {
                JointKind::Revolute(_) | JointKind::Prismatic(_) => {
                    joints.push(j.name.clone());
                    revolute.push(matches!(j.kind, JointKind::Revolute(_)));
                }
                _ => {
                    return Err(format!(
                        "joint \"{}\" of \"{}\" is {:?}: programs run on revolute and prismatic \
                         joints",
                        j.name,
                        model.name(),
                        j.kind
                    ));
                }
            }
        }
        if joints.is_empty() {
            return Err(format!("robot \"{}\" has no moving joints", model.name()));
        }
        let flange = model.link_frame(&cell.flange).map_err(|e| format!("flange: {e}"))?;
        let n = joints.len();
        for (what, v) in [
            ("max_velocity", &options.max_velocity),
            ("max_acceleration", &options.max_acceleration),
        ] {
            if v.len() != n {
                return Err(format!("{what} has {} values, the robot {n} joints", v.len()));
            }
            if let Some(i) = v.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
                return Err(format!("{what}[{i}] = {} must be positive and finite", v[i]));
            }
        }
        let mut values = BTreeMap::new();
        for (name, pose) in &cell.frames {
            check_name(name, &cell)?;
            check_pose(&format!("frame \"{name}\""), pose)?;
            values.insert(name.clone(), *pose);
        }
        check_pose("the base", &cell.base)?;
        check_pose("the tool", &cell.tool)?;
        for o in &cell.objects {
            check_pose(&format!("object \"{}\"", o.name), &o.pose)?;
            if !(o.mass.is_finite() && o.mass > 0.0 && o.mass <= 1e5) {
                return Err(format!(
                    "object \"{}\": mass must be in (0, 1e5] kg, got {}",
                    o.name,
                    short(o.mass)
                ));
            }
            if o.size.iter().any(|s| !(s.is_finite() && *s > 0.0 && *s <= 100.0)) {
                return Err(format!(
                    "object \"{}\": box edges must be in (0, 100] m, got {:?}",
                    o.name, o.size
                ));
            }
        }
        let scene = if cell.obstacles.is_empty() {
            None
        } else {
            let mut scene = Scene::new();
            let z_inv = cell.base.inverse();
            for (name, solid, pose) in &cell.obstacles {
                scene = scene
                    .with_obstacle(name.clone(), solid.clone(), z_inv * *pose)
                    .map_err(|e| format!("obstacle \"{name}\": {e}"))?;
            }
            let options =
                RobotOptions { allowed_states: vec![model.neutral()], ..RobotOptions::default() };
            Some((scene, options))
        };
        let world = match &scene {
            Some((scene, options)) => Some(
                RobotWorld::new(model.clone(), scene.clone(), options.clone())
                    .map_err(|e| e.to_string())?,
            ),
            None => None,
        };
        let ik_options = IkOptions { max_attempts: 20, ..IkOptions::default() };
        Ok(Motions {
            data: Data::new(&model),
            ik: IkSolver::new(&model, ik_options).map_err(|e| e.to_string())?,
            lower: model.lower_limits().to_vec(),
            upper: model.upper_limits().to_vec(),
            flange,
            joints,
            revolute,
            world,
            held_world: None,
            scene,
            values,
            model,
            cell,
            options,
        })
    }

    /// Joint and planned motions from now on checked with `held` (the model with a held
    /// object, see [`with_object`]) or, for `None`, the robot alone. Cartesian moves are always
    /// checked without the object: they are how it is put down onto (or lifted off) a surface.
    pub(crate) fn hold_object(&mut self, held: Option<&Model>) -> Result<(), Refusal> {
        self.held_world = match (&self.scene, held) {
            (Some((scene, options)), Some(model)) => Some(
                RobotWorld::new(model.clone(), scene.clone(), options.clone())
                    .map_err(|e| format!("the collision model with the object held: {e}"))?,
            ),
            _ => None,
        };
        Ok(())
    }

    /// `X_W,tool` at `q`.
    pub(crate) fn tool_pose(&mut self, q: &[f64]) -> Pose {
        forward_kinematics(&self.model, &mut self.data, q);
        self.cell.base * frame_pose(&self.model, &self.data, self.flange) * self.cell.tool
    }

    /// The value of factor or frame `name` with the robot at `q` and objects at `objects`.
    pub(crate) fn value(
        &mut self,
        name: &str,
        q: &[f64],
        objects: &[(String, Pose)],
    ) -> Result<Pose, Refusal> {
        forward_kinematics(&self.model, &mut self.data, q);
        let t6 = frame_pose(&self.model, &self.data, self.flange);
        Ok(match name {
            "world" => Pose::identity(),
            "base" | "Z" => self.cell.base,
            "E" => self.cell.tool,
            "T6" => t6,
            "flange" => self.cell.base * t6,
            "tool" => self.cell.base * t6 * self.cell.tool,
            _ => {
                if let Some((_, pose)) = objects.iter().find(|o| o.0 == name) {
                    *pose
                } else if let Some(pose) = self.values.get(name) {
                    *pose
                } else {
                    let mut known: Vec<&str> = BUILT_IN_FRAMES.to_vec();
                    known.extend(objects.iter().map(|o| o.0.as_str()));
                    known.extend(self.values.keys().map(String::as_str));
                    return Err(format!("no frame \"{name}\" (there are: {})", known.join(", ")));
                }
            }
        })
    }

    /// Solves the equation `lhs = rhs` for its one unknown factor `unknown`.
    fn equation(
        &mut self,
        lhs: &[String],
        rhs: &[String],
        unknown: &str,
        q: &[f64],
        objects: &[(String, Pose)],
    ) -> Result<Pose, Refusal> {
        let (l, r): (Vec<&str>, Vec<&str>) =
            (lhs.iter().map(String::as_str).collect(), rhs.iter().map(String::as_str).collect());
        let mut eq = TransformEquation::new(&l, &r).map_err(|e| e.to_string())?;
        let mut found = false;
        for name in lhs.iter().chain(rhs) {
            if name == unknown {
                found = true;
            } else {
                let v = self.value(name, q, objects)?;
                eq.set(name, v).map_err(|e| e.to_string())?;
            }
        }
        if !found {
            return Err(format!("the equation has no factor \"{unknown}\" to solve for"));
        }
        eq.solve().map(|(_, pose)| pose).map_err(|e| e.to_string())
    }

    /// Defines frame `name`.
    pub(crate) fn set_frame(
        &mut self,
        name: &str,
        value: &FrameValue,
        q: &[f64],
        objects: &[(String, Pose)],
    ) -> Result<Pose, Refusal> {
        check_name(name, &self.cell)?;
        if objects.iter().any(|o| o.0 == name) {
            return Err(format!("\"{name}\" is an object's name"));
        }
        let pose = match value {
            FrameValue::Pose { relative_to, pose } => self.value(relative_to, q, objects)? * *pose,
            FrameValue::Equation { lhs, rhs } => self.equation(lhs, rhs, name, q, objects)?,
        };
        check_pose(name, &pose)?;
        self.values.insert(name.to_owned(), pose);
        Ok(pose)
    }

    /// The joint configuration of `target`, by IK from `q` when it is a pose.
    pub(crate) fn joint_target(
        &mut self,
        target: &Target,
        q: &[f64],
        objects: &[(String, Pose)],
    ) -> Result<Vec<f64>, Refusal> {
        let q1 = match target {
            Target::Joints(q1) => {
                if q1.len() != q.len() {
                    return Err(format!(
                        "the target has {} joint values, the robot {} joints",
                        q1.len(),
                        q.len()
                    ));
                }
                q1.clone()
            }
            Target::Frame(name) => {
                let x = self.value(name, q, objects)?;
                self.solve_tool(&x, q).map_err(|e| format!("frame \"{name}\": {e}"))?
            }
            Target::Equation { lhs, rhs } => {
                let t6 = self.equation(lhs, rhs, "T6", q, objects)?;
                let x = self.cell.base * t6 * self.cell.tool;
                self.solve_tool(&x, q).map_err(|e| format!("the equation's T6: {e}"))?
            }
        };
        self.check_limits(&q1, "the target")?;
        Ok(q1)
    }

    /// IK of the tool centre point at `x_w_tool`, seeded with `seed`.
    fn solve_tool(&mut self, x_w_tool: &Pose, seed: &[f64]) -> Result<Vec<f64>, Refusal> {
        check_pose("the target", x_w_tool)?;
        let target = self.cell.base.inverse() * *x_w_tool * self.cell.tool.inverse();
        let report =
            self.ik.solve(&self.model, self.flange, &target, seed).map_err(|e| e.to_string())?;
        if !report.converged {
            return Err(format!(
                "unreachable: IK ends {:.2e} m and {:.2e} rad from it",
                report.position_error, report.orientation_error
            ));
        }
        // A revolute joint's angle and the same angle ± 2π are one pose: take the one nearest
        // the seed that is within the limits (the IK may land a turn away).
        let mut q = self.ik.solution().to_vec();
        for (k, x) in q.iter_mut().enumerate() {
            if !self.revolute[k] {
                continue;
            }
            let tau = core::f64::consts::TAU;
            let turns = ((seed[k] - *x) / tau).round();
            let nearest = *x + turns * tau;
            if nearest >= self.lower[k] - 1e-12 && nearest <= self.upper[k] + 1e-12 {
                *x = nearest;
            }
        }
        Ok(q)
    }

    fn check_limits(&self, q: &[f64], what: &str) -> Result<(), Refusal> {
        for (k, x) in q.iter().enumerate() {
            if !x.is_finite() || *x < self.lower[k] - 1e-9 || *x > self.upper[k] + 1e-9 {
                return Err(format!(
                    "{what}: joint \"{}\" = {} is outside its limits [{}, {}]",
                    self.joints[k],
                    short(*x),
                    short(self.lower[k]),
                    short(self.upper[k])
                ));
            }
        }
        Ok(())
    }

    /// A joint move from `q0` to `q1` at rest: synchronised trapezoids.
    pub(crate) fn movej(&mut self, q0: &[f64], q1: &[f64]) -> Result<Motion, Refusal> {
        let rest = vec![0.0; q0.len()];
        let trajectory: Box<dyn Trajectory> =
            if q0.iter().zip(q1).all(|(a, b)| (a - b).abs() < 1e-12) {
                Box::new(Still { q: q0.to_vec() })
            } else {
                Box::new(
                    TrapezoidMove::new(
                        (q0, &rest),
                        (q1, &rest),
                        &self.options.max_velocity,
                        &self.options.max_acceleration,
                        Synchronization::Time,
                    )
                    .map_err(|e| e.to_string())?,
                )
            };
        self.check_motion(trajectory.as_ref(), true)?;
        Ok(Motion { trajectory, deviation: 0.0, planned: None })
    }

    /// A straight line of the tool centre point from where it is at `q0` to frame `to`.
    pub(crate) fn movel(
        &mut self,
        q0: &[f64],
        to: &str,
        deviation: Option<f64>,
        objects: &[(String, Pose)],
    ) -> Result<Motion, Refusal> {
        let from = self.tool_pose(q0);
        let goal = self.value(to, q0, objects)?;
        check_pose(&format!("frame \"{to}\""), &goal)?;
        let (dp, dr) = from.distance(&goal);
        let still = || Motion {
            trajectory: Box::new(Still { q: q0.to_vec() }),
            deviation: 0.0,
            planned: None,
        };
        // Already there (to IK's precision; the angle between two rotations is resolved to
        // about 1e-8 rad): a motion of no length.
        if dp < 1e-9 && dr < 1e-6 {
            return Ok(still());
        }
        let line = match CartesianLine::new(&from, &goal, &self.options.cartesian) {
            Ok(line) => line,
            Err(linkwork_trajectory::Error::Sequence { reason, .. })
                if reason.contains("same pose") =>
            {
                return Ok(still());
            }
            Err(e) => return Err(e.to_string()),
        };
        match deviation {
            None => self.follow(q0, &line),
            Some(epsilon) => self.bounded(q0, &line, epsilon),
        }
    }

    /// An arc of the tool centre point from where it is through `via` to `to`.
    pub(crate) fn movec(
        &mut self,
        q0: &[f64],
        via: &str,
        to: &str,
        objects: &[(String, Pose)],
    ) -> Result<Motion, Refusal> {
        let start = self.tool_pose(q0);
        let p1 = self.value(via, q0, objects)?.translation;
        let p2 = self.value(to, q0, objects)?.translation;
        let (center, axis, angle) = circle(&start.translation, &p1, &p2)?;
        let arc = CartesianArc::new(&start, &center, &axis, angle, &self.options.cartesian)
            .map_err(|e| e.to_string())?;
        self.follow(q0, &arc)
    }

    /// Through via frames with blends.
    pub(crate) fn move_via(
        &mut self,
        q0: &[f64],
        through: &[String],
        to: &str,
        max_deviation: Option<f64>,
        objects: &[(String, Pose)],
    ) -> Result<Motion, Refusal> {
        let mut poses = vec![self.tool_pose(q0)];
        for name in through.iter().map(String::as_str).chain([to]) {
            poses.push(self.value(name, q0, objects)?);
        }
        let path = CartesianViaPath::new(&poses, &self.options.cartesian, max_deviation)
            .map_err(|e| e.to_string())?;
        self.follow(q0, &path)
    }

    /// A planned motion from `q0` to `q1`.
    pub(crate) fn plan_to(&mut self, q0: &[f64], q1: &[f64]) -> Result<Motion, Refusal> {
        let Some(world) = self.held_world.as_ref().or(self.world.as_ref()) else {
            // Nothing to avoid: the joint move is collision-free.
            return self.movej(q0, q1);
        };
        let bounds = world.bounds().map_err(|e| e.to_string())?;
        let problem =
            Problem::new(bounds, world.clone(), q0.to_vec(), q1.to_vec(), DEFAULT_RESOLUTION)
                .map_err(|e| e.to_string())?;
        let options = PlanOptions {
            seed: self.options.plan_seed,
            time_limit: Some(Duration::from_secs_f64(self.options.plan_time_limit.max(0.0))),
            ..PlanOptions::default()
        };
        let plan = rrt_connect(&problem, &options);
        if !plan.solved {
            return Err(format!("no collision-free path found ({})", plan.reason));
        }
        let timing = TimingOptions::new(
            self.options.max_velocity.clone(),
            self.options.max_acceleration.clone(),
        );
        let timed = time_parameterize(&problem, &plan.path, &timing).map_err(|e| e.to_string())?;
        let trajectory: Box<dyn Trajectory> = Box::new(timed.trajectory);
        self.check_motion(trajectory.as_ref(), true)?;
        Ok(Motion { trajectory, deviation: 0.0, planned: Some((plan.samples, plan.length)) })
    }

    /// The joints following `path` (tool centre point poses): IK at every trajectory set
    /// point, a C² spline through them.
    fn follow(&mut self, q0: &[f64], path: &dyn CartesianTrajectory) -> Result<Motion, Refusal> {
        let dt = self.options.trajectory_divisor as f64 / self.options.servo_rate;
        let duration = path.duration();
        let steps = ((duration / dt).ceil() as usize).max(1);
        let mut times = Vec::with_capacity(steps + 1);
        let mut waypoints: Vec<Vec<f64>> = Vec::with_capacity(steps + 1);
        for k in 0..=steps {
            let t = (k as f64 * dt).min(duration);
            if k == steps && times.last().is_some_and(|&last: &f64| duration - last < 1e-9) {
                break;
            }
            let seed = waypoints.last().map_or(q0.to_vec(), Clone::clone);
            let q = if k == 0 {
                q0.to_vec()
            } else {
                let (x, _) = path.pose_at(t);
                self.solve_tool(&x, &seed)
                    .map_err(|e| format!("at t = {t:.3} s on the path: {e}"))?
            };
            self.check_step(&seed, &q, t)?;
            self.check_limits(&q, &format!("at t = {t:.3} s on the path"))?;
            times.push(t);
            waypoints.push(q);
        }
        self.spline(path, waypoints, &times)
    }

    /// The notes' Bounded_Deviation on `line`: knots where the joint-space midpoint strays
    /// `epsilon` or more from the line, the joints interpolated between them.
    fn bounded(
        &mut self,
        q0: &[f64],
        line: &CartesianLine,
        epsilon: f64,
    ) -> Result<Motion, Refusal> {
        if !(epsilon.is_finite() && epsilon > 0.0) {
            return Err(format!("deviation must be positive (m), got {epsilon}"));
        }
        let goal = line.pose_at_parameter(1.0);
        let q1 = self.solve_tool(&goal, q0)?;
        self.check_step(q0, &q1, line.duration()).ok();
        let mut knots: Vec<(f64, Vec<f64>)> = vec![(0.0, q0.to_vec()), (1.0, q1)];
        let mut i = 0;
        while i + 1 < knots.len() {
            let (s0, s1) = (knots[i].0, knots[i + 1].0);
            let qm: Vec<f64> =
                knots[i].1.iter().zip(&knots[i + 1].1).map(|(a, b)| 0.5 * (a + b)).collect();
            let wm = line.pose_at_parameter(0.5 * (s0 + s1));
            let off = (self.tool_pose(&qm).translation - wm.translation).norm();
            if off < epsilon {
                i += 1;
                continue;
            }
            if s1 - s0 < 1e-6 {
                return Err(format!(
                    "Bounded_Deviation cannot reach ε = {epsilon} m near s = {s0:.6} (a \
                     singularity or a configuration change)"
                ));
            }
            let q = self
                .solve_tool(&wm, &qm)
                .map_err(|e| format!("at s = {:.4}: {e}", 0.5 * (s0 + s1)))?;
            self.check_step(&qm, &q, 0.5 * (s0 + s1))?;
            knots.insert(i + 1, (0.5 * (s0 + s1), q));
        }
        // The knots' times: the line's own timing, inverted by bisection on its progress.
        let times: Vec<f64> = knots.iter().map(|(s, _)| time_of_parameter(line, *s)).collect();
        let waypoints = knots.into_iter().map(|(_, q)| q).collect();
        self.spline(line, waypoints, &times)
    }

    fn spline(
        &mut self,
        path: &dyn CartesianTrajectory,
        waypoints: Vec<Vec<f64>>,
        times: &[f64],
    ) -> Result<Motion, Refusal> {
        let n = waypoints[0].len();
        let spline = CubicSpline::new(&waypoints, times, WaypointVelocities::continuous_at_rest(n))
            .map_err(|e| e.to_string())?;
        // The tool's distance from the path, at four points between set points.
        let mut deviation = 0.0f64;
        let mut sample = Sample::zeros(n);
        for w in times.windows(2) {
            for f in [0.2, 0.4, 0.6, 0.8] {
                let t = w[0] + f * (w[1] - w[0]);
                spline.sample_into(t, &mut sample);
                let q: Vec<f64> = sample.position.iter().copied().collect();
                let off = (self.tool_pose(&q).translation - path.pose_at(t).0.translation).norm();
                deviation = deviation.max(off);
            }
        }
        let trajectory: Box<dyn Trajectory> = Box::new(spline);
        self.check_motion(trajectory.as_ref(), false)?;
        Ok(Motion { trajectory, deviation, planned: None })
    }

    fn check_step(&self, a: &[f64], b: &[f64], t: f64) -> Result<(), Refusal> {
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            if (x - y).abs() > self.options.max_joint_step {
                let jump = (x - y).abs();
                let turn =
                    ((jump / core::f64::consts::TAU).round() - jump / core::f64::consts::TAU).abs()
                        < 0.05;
                return Err(format!(
                    "a configuration change at t = {t:.3} s: joint \"{}\" jumps {jump:.3} (more \
                     than {}){}",
                    self.joints[k],
                    self.options.max_joint_step,
                    if turn {
                        ": a whole turn, its continuous solution would leave its limits"
                    } else {
                        ""
                    }
                ));
            }
        }
        Ok(())
    }

    /// Limits along the motion and, with obstacles, collisions at the planner's resolution
    /// (with the held object when `held`).
    fn check_motion(&mut self, trajectory: &dyn Trajectory, held: bool) -> Result<(), Refusal> {
        check_duration(trajectory)?;
        let world = if held {
            self.held_world.as_ref().or(self.world.as_ref())
        } else {
            self.world.as_ref()
        };
        let n = trajectory.dim();
        let duration = trajectory.duration();
        let mut sample = Sample::zeros(n);
        let mut t = 0.0f64;
        let step = match world {
            Some(w) => w.bounds().map(|b| b.diagonal() * DEFAULT_RESOLUTION).unwrap_or(0.01),
            None => 0.05,
        };
        let started = Instant::now();
        loop {
            trajectory.sample_into(t, &mut sample);
            let q: Vec<f64> = sample.position.iter().copied().collect();
            self.check_limits(&q, &format!("at t = {t:.3} s of the motion"))?;
            if let Some(world) = world
                && let Some(v) = world.violation(&q).map_err(|e| e.to_string())?
            {
                return Err(format!(
                    "the motion collides at t = {t:.3} s: {v} (plan_to finds a way around)"
                ));
            }
            if t >= duration {
                break;
            }
            // The next time: no joint moves more than `step` (the velocity bound of the
            // sample), at least 1 µs later.
            let speed = sample.velocity.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let dt = if speed > 0.0 { (0.5 * step / speed).min(0.05) } else { 0.01 };
            t = (t + dt.max(1e-6)).min(duration);
            if started.elapsed() > Duration::from_secs(30) {
                return Err("checking the motion took more than 30 s".into());
            }
        }
        Ok(())
    }
}
