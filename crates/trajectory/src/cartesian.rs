//! Cartesian motion (lectures 6–7): straight lines in SE(3) — linear in position, slerp in
//! orientation — and circular arcs, timed along their path parameter by a trapezoidal or
//! jerk-limited profile under linear and angular limits; and the notes' `Bounded_Deviation`
//! algorithm, which turns a Cartesian line into joint-space knots whose straight joint-space
//! segments stay within `ε` of the line.

use linkwork_description::Model;
use linkwork_geometry::quaternion::slerp;
use linkwork_geometry::{Motion, Pose, Rotation3, Unit, UnitQuaternion, Vector3};
use linkwork_kinematics::ik::IkSolver;
use linkwork_kinematics::jacobian_analysis::manipulability;
use linkwork_kinematics::{
    Data, Reference, compute_frame_jacobian, forward_kinematics, frame_pose,
};
use nalgebra::Matrix6xX;

use crate::error::{Error, Result, ensure_finite, ensure_positive};
use crate::jerk::{JerkLimited, JerkLimits};
use crate::trajectory::{Sample, Trajectory};
use crate::trapezoid::{Synchronization, Trapezoid};

/// A timed motion of a tool pose: what a Cartesian controller follows (lines, arcs, via paths,
/// a held pose).
pub trait CartesianTrajectory {
    /// Duration (s); after it the pose is held.
    fn duration(&self) -> f64;
    /// The pose `X_W,tool` at time `t` (s, clamped to `[0, duration]`) and the tool's spatial
    /// velocity `[v; ω]` (m/s, rad/s; world axes, linear first: the velocity of the tool point).
    fn pose_at(&self, t: f64) -> (Pose, Motion);
}

/// A pose held forever (duration 0, zero velocity): a set point for a Cartesian controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HoldPose {
    pose: Pose,
}

impl HoldPose {
    /// Holds `pose` (`X_W,tool`).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a NaN or infinite entry.
    pub fn new(pose: &Pose) -> Result<Self> {
        ensure_finite("pose translation", pose.translation.as_slice())?;
        ensure_finite("pose rotation", pose.rotation.matrix().as_slice())?;
        Ok(HoldPose { pose: *pose })
    }
}

impl CartesianTrajectory for HoldPose {
    fn duration(&self) -> f64 {
        0.0
    }
    fn pose_at(&self, _t: f64) -> (Pose, Motion) {
        (self.pose, Motion::zero())
    }
}

impl CartesianTrajectory for CartesianLine {
    fn duration(&self) -> f64 {
        CartesianLine::duration(self)
    }
    fn pose_at(&self, t: f64) -> (Pose, Motion) {
        CartesianLine::pose_at(self, t)
    }
}

impl CartesianTrajectory for CartesianArc {
    fn duration(&self) -> f64 {
        CartesianArc::duration(self)
    }
    fn pose_at(&self, t: f64) -> (Pose, Motion) {
        CartesianArc::pose_at(self, t)
    }
}

impl CartesianTrajectory for crate::via::CartesianViaPath {
    fn duration(&self) -> f64 {
        crate::via::CartesianViaPath::duration(self)
    }
    fn pose_at(&self, t: f64) -> (Pose, Motion) {
        crate::via::CartesianViaPath::pose_at(self, t)
    }
}

/// Limits of a Cartesian motion: the tool's linear speed (m/s) and acceleration (m/s²), its
/// angular speed (rad/s) and acceleration (rad/s²), and optionally the jerks (per s³) for a
/// jerk-limited timing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartesianLimits {
    /// Maximum linear speed (m/s).
    pub linear_velocity: f64,
    /// Maximum linear acceleration (m/s²).
    pub linear_acceleration: f64,
    /// Maximum angular speed (rad/s).
    pub angular_velocity: f64,
    /// Maximum angular acceleration (rad/s²).
    pub angular_acceleration: f64,
    /// Maximum linear and angular jerk, for a jerk-limited timing (`None`: trapezoidal).
    pub jerk: Option<(f64, f64)>,
}

/// The timing of a path parameter `s: 0 → 1`.
#[derive(Debug)]
enum Timing {
    Trapezoid(Trapezoid),
    Jerk(JerkLimited),
}

impl Timing {
    /// For a path whose linear length is `length` (m) and whose rotation is `angle` (rad) per
    /// unit of `s`: the tightest scaled limits on `s`.
    fn new(length: f64, angle: f64, limits: &CartesianLimits) -> Result<Self> {
        let l = limits;
        ensure_positive(
            "Cartesian limits",
            &[l.linear_velocity, l.linear_acceleration, l.angular_velocity, l.angular_acceleration],
        )?;
        // Below 1e-12 m or rad a path does not move in that part (rounding of equal poses).
        let scale = |linear: f64, angular: f64| {
            let a = if length > 1e-12 { linear / length } else { f64::INFINITY };
            let b = if angle > 1e-12 { angular / angle } else { f64::INFINITY };
            a.min(b)
        };
        let v = scale(l.linear_velocity, l.angular_velocity);
        let a = scale(l.linear_acceleration, l.angular_acceleration);
        if !v.is_finite() {
            return Err(Error::Sequence {
                what: "path".into(),
                reason: "from and to are the same pose".into(),
            });
        }
        match l.jerk {
            None => Ok(Timing::Trapezoid(Trapezoid::new(0.0, 1.0, 0.0, 0.0, v, a)?)),
            Some((jl, ja)) => {
                ensure_positive("Cartesian jerk limits", &[jl, ja])?;
                let jerk = JerkLimits {
                    velocity: vec![v],
                    acceleration: vec![a],
                    jerk: vec![scale(jl, ja)],
                };
                Ok(Timing::Jerk(JerkLimited::rest_to_rest(
                    &[0.0],
                    &[1.0],
                    &jerk,
                    Synchronization::Time,
                )?))
            }
        }
    }

    fn duration(&self) -> f64 {
        match self {
            Timing::Trapezoid(t) => t.duration(),
            Timing::Jerk(j) => j.duration(),
        }
    }

    /// `(s, ṡ, s̈)` at `t`.
    fn eval(&self, t: f64) -> [f64; 3] {
        match self {
            Timing::Trapezoid(p) => {
                let e = p.eval(t);
                [e[0], e[1], e[2]]
            }
            Timing::Jerk(j) => {
                let mut s = Sample::zeros(1);
                j.sample_into(t, &mut s);
                [s.position[0], s.velocity[0], s.acceleration[0]]
            }
        }
    }
}

/// A straight line from one tool pose to another: `p(s) = p₀ + s (p₁ − p₀)`,
/// `R(s) = slerp(R₀, R₁, s)`, timed from rest to rest.
#[derive(Debug)]
pub struct CartesianLine {
    from: Pose,
    to: Pose,
    q0: UnitQuaternion<f64>,
    q1: UnitQuaternion<f64>,
    /// The rotation axis (world) and angle from `from` to `to`.
    axis: Vector3<f64>,
    angle: f64,
    timing: Timing,
}

impl CartesianLine {
    /// From `from` to `to` (`X_W,tool` poses) within `limits`.
    ///
    /// # Errors
    /// Poses that are not finite, limits that are not positive, or equal poses
    /// ([`Error::Sequence`]).
    pub fn new(from: &Pose, to: &Pose, limits: &CartesianLimits) -> Result<Self> {
        for (what, p) in [("from", from), ("to", to)] {
            ensure_finite(&format!("{what} translation"), p.translation.as_slice())?;
            ensure_finite(&format!("{what} rotation"), p.rotation.matrix().as_slice())?;
        }
        let q0 = UnitQuaternion::from_rotation_matrix(&from.rotation);
        let mut q1 = UnitQuaternion::from_rotation_matrix(&to.rotation);
        if q0.coords.dot(&q1.coords) < 0.0 {
            // The shorter way round.
            q1 = UnitQuaternion::new_unchecked(-q1.into_inner());
        }
        let relative = q1 * q0.inverse();
        let (axis, angle) =
            relative.axis_angle().map_or((Vector3::x(), 0.0), |(a, t)| (a.into_inner(), t));
        let length = (to.translation - from.translation).norm();
        let timing = Timing::new(length, angle, limits)?;
        Ok(CartesianLine { from: *from, to: *to, q0, q1, axis, angle, timing })
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.timing.duration()
    }

    /// The pose at path parameter `s ∈ [0, 1]`.
    pub fn pose_at_parameter(&self, s: f64) -> Pose {
        let p = self.from.translation + (self.to.translation - self.from.translation) * s;
        Pose::new(slerp(&self.q0, &self.q1, s).to_rotation_matrix(), p)
    }

    /// The pose at time `t` (s, clamped to the duration) and the tool's spatial velocity
    /// `[v; ω]` (m/s, rad/s; world axes, linear first: the velocity of the tool point).
    pub fn pose_at(&self, t: f64) -> (Pose, Motion) {
        let [s, sd, _] = self.timing.eval(t);
        let v = (self.to.translation - self.from.translation) * sd;
        let w = self.axis * (self.angle * sd);
        (self.pose_at_parameter(s), Motion::new(v, w))
    }
}

/// A circular arc of the tool point about `center` around `axis` (world) by `angle` rad, the
/// orientation turning with it, timed from rest to rest.
#[derive(Debug)]
pub struct CartesianArc {
    start: Pose,
    center: Vector3<f64>,
    axis: Unit<Vector3<f64>>,
    angle: f64,
    timing: Timing,
}

impl CartesianArc {
    /// From `start` (`X_W,tool`) around the line through `center` (m, world) along `axis`
    /// (world, need not be unit) by `angle` (rad, signed by the right-hand rule).
    ///
    /// # Errors
    /// Values that are not finite, a zero axis or angle, limits that are not positive.
    pub fn new(
        start: &Pose,
        center: &Vector3<f64>,
        axis: &Vector3<f64>,
        angle: f64,
        limits: &CartesianLimits,
    ) -> Result<Self> {
        ensure_finite("center", center.as_slice())?;
        ensure_finite("axis", axis.as_slice())?;
        ensure_finite("angle", &[angle])?;
        ensure_finite("start translation", start.translation.as_slice())?;
        ensure_finite("start rotation", start.rotation.matrix().as_slice())?;
        let Some(unit) = Unit::try_new(*axis, 1e-12) else {
            return Err(Error::NotPositive { what: "axis norm".into(), value: axis.norm() });
        };
        if angle == 0.0 {
            return Err(Error::NotPositive { what: "arc angle".into(), value: angle });
        }
        let r = start.translation - center;
        let radius = (r - unit.into_inner() * unit.dot(&r)).norm();
        let timing = Timing::new(radius * angle.abs(), angle.abs(), limits)?;
        Ok(CartesianArc { start: *start, center: *center, axis: unit, angle, timing })
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.timing.duration()
    }

    /// The pose at path parameter `s ∈ [0, 1]`: rotated by `s · angle` about the axis.
    pub fn pose_at_parameter(&self, s: f64) -> Pose {
        let turn = Rotation3::from_axis_angle(&self.axis, s * self.angle);
        let p = self.center + turn * (self.start.translation - self.center);
        Pose::new(turn * self.start.rotation, p)
    }

    /// The pose at time `t` (s, clamped) and the tool's spatial velocity `[v; ω]` (world axes).
    pub fn pose_at(&self, t: f64) -> (Pose, Motion) {
        let [s, sd, _] = self.timing.eval(t);
        let pose = self.pose_at_parameter(s);
        let w = self.axis.into_inner() * (self.angle * sd);
        (pose, Motion::new(w.cross(&(pose.translation - self.center)), w))
    }
}

/// The knots of [`bounded_deviation`]: path parameters, Cartesian poses and joint
/// configurations, in order, and the largest deviation left between knots.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundedDeviation {
    /// Path parameter of each knot, from 0 to 1.
    pub parameters: Vec<f64>,
    /// The Cartesian pose of each knot (on the line).
    pub poses: Vec<Pose>,
    /// The joint configuration of each knot (len nq each).
    pub configurations: Vec<Vec<f64>>,
    /// The largest distance (m) between the FK of a joint-space midpoint and the Cartesian
    /// midpoint over the final segments (below ε).
    pub deviation: f64,
}

/// Options of [`bounded_deviation`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeviationOptions {
    /// ε (m): the largest allowed distance between the tool point of a joint-space midpoint and
    /// the line's midpoint.
    pub epsilon: f64,
    /// The deepest recursion (each level halves a segment).
    pub max_depth: usize,
    /// A knot whose smallest Jacobian singular value is below this is singular.
    pub singular_value: f64,
    /// A knot's IK solution farther than this (rad or m, any joint) from the joint-space
    /// midpoint it was seeded with is a configuration change.
    pub max_joint_step: f64,
}

impl Default for DeviationOptions {
    fn default() -> Self {
        DeviationOptions { epsilon: 1e-3, max_depth: 16, singular_value: 1e-3, max_joint_step: 0.5 }
    }
}

/// The notes' `Bounded_Deviation` on a line from `w0` to `w1` (tool poses of `frame`):
/// configurations `q0`, `q1` by IK (`q0` seeded with `seed`, `q1` with `q0`); the joint-space
/// midpoint `q_m`; if the tool point at `FK(q_m)` is `ε` or more from the Cartesian midpoint `w_M`,
/// `w_M` becomes a knot (IK seeded with `q_m`) and both halves are subdivided in turn.
///
/// # Errors
/// [`Error::Unreachable`] naming the path parameter where IK fails, [`Error::Singular`] where
/// the Jacobian is singular, [`Error::ConfigurationChange`] where a joint jumps (the notes'
/// "difficulties": unreachable waypoints, singular configurations, ambiguous solutions), and
/// [`Error::Sequence`] when the recursion would go deeper than `max_depth`.
///
/// A `seed` of the wrong length or a `frame` out of range is [`Error::Dimension`]; options that
/// are NaN, negative or (ε, the joint step) zero are [`Error::NotPositive`].
pub fn bounded_deviation(
    model: &Model,
    frame: usize,
    (w0, w1): (&Pose, &Pose),
    seed: &[f64],
    ik: &mut IkSolver,
    options: &DeviationOptions,
) -> Result<BoundedDeviation> {
    ensure_positive("epsilon", &[options.epsilon])?;
    ensure_positive("max_joint_step", &[options.max_joint_step])?;
    if !(options.singular_value.is_finite() && options.singular_value >= 0.0) {
        return Err(Error::NotPositive {
            what: "singular_value (≥ 0)".into(),
            value: options.singular_value,
        });
    }
    if seed.len() != model.nq() {
        return Err(Error::Dimension {
            what: "seed".into(),
            expected: model.nq(),
            found: seed.len(),
        });
    }
    ensure_finite("seed", seed)?;
    if frame >= model.frames().len() {
        return Err(Error::Dimension {
            what: format!("frame index {frame} (frames of the model)"),
            expected: model.frames().len(),
            found: frame + 1,
        });
    }
    let limits = CartesianLimits {
        linear_velocity: 1.0,
        linear_acceleration: 1.0,
        angular_velocity: 1.0,
        angular_acceleration: 1.0,
        jerk: None,
    };
    let line = CartesianLine::new(w0, w1, &limits)?;
    let mut data = Data::new(model);
    let mut jacobian = Matrix6xX::zeros(model.nv());
    let mut solve = |s: f64, seed: &[f64], data: &mut Data| -> Result<Vec<f64>> {
        let target = line.pose_at_parameter(s);
        let report = ik
            .solve(model, frame, &target, seed)
            .map_err(|e| Error::Unreachable { parameter: s, reason: e.to_string() })?;
        if !report.converged {
            return Err(Error::Unreachable {
                parameter: s,
                reason: format!(
                    "IK did not converge (position error {:.2e} m, orientation error {:.2e} rad)",
                    report.position_error, report.orientation_error
                ),
            });
        }
        let q = ik.solution().to_vec();
        compute_frame_jacobian(model, data, &q, frame, Reference::LocalWorldAligned, &mut jacobian);
        let sigma = manipulability(&jacobian).min_singular_value;
        if sigma < options.singular_value {
            return Err(Error::Singular { parameter: s, min_singular_value: sigma });
        }
        Ok(q)
    };
    let q0 = solve(0.0, seed, &mut data)?;
    let q1 = solve(1.0, &q0, &mut data)?;
    let mut knots = vec![(0.0, q0), (1.0, q1)];
    let mut deviation = 0.0f64;
    // Depth-first over segments, keeping `knots` sorted: segment (i, i + 1) at a depth.
    let mut stack = vec![(0usize, 0usize)];
    while let Some((i, depth)) = stack.pop() {
        let (s0, s1) = (knots[i].0, knots[i + 1].0);
        let (qa, qb) = (&knots[i].1, &knots[i + 1].1);
        let qm: Vec<f64> = qa.iter().zip(qb).map(|(a, b)| 0.5 * (a + b)).collect();
        forward_kinematics(model, &mut data, &qm);
        let wm = frame_pose(model, &data, frame);
        let sm = 0.5 * (s0 + s1);
        let w_mid = line.pose_at_parameter(sm);
        let d = (wm.translation - w_mid.translation).norm();
        if d < options.epsilon {
            deviation = deviation.max(d);
            continue;
        }
        if depth >= options.max_depth {
            return Err(Error::Sequence {
                what: "bounded deviation".into(),
                reason: format!(
                    "still {d:.3e} m from the line after {depth} halvings near s = {sm:.6}"
                ),
            });
        }
        let q = solve(sm, &qm, &mut data)?;
        // The knot's solution should be near the joint-space midpoint it was seeded with; far
        // from it, IK found another branch (elbow, wrist or shoulder flipped).
        if let Some(k) = (0..q.len()).find(|&k| (q[k] - qm[k]).abs() > options.max_joint_step) {
            return Err(Error::ConfigurationChange { parameter: sm, joint: k, step: q[k] - qm[k] });
        }
        knots.insert(i + 1, (sm, q));
        // Right half first on the stack so the left is handled next; indices right of i shift.
        stack.iter_mut().for_each(|(j, _)| {
            if *j > i {
                *j += 1;
            }
        });
        stack.push((i + 1, depth + 1));
        stack.push((i, depth + 1));
    }
    Ok(BoundedDeviation {
        poses: knots.iter().map(|(s, _)| line.pose_at_parameter(*s)).collect(),
        parameters: knots.iter().map(|(s, _)| *s).collect(),
        configurations: knots.into_iter().map(|(_, q)| q).collect(),
        deviation,
    })
}
