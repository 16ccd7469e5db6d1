//! Footstep plans (lecture 8, "Walking Pattern"): where the feet go, when, and the ZMP reference
//! that walks over them — straight, curved and omnidirectional sequences with single and double
//! support, and the swing foot's path with a lift height.
//!
//! A plan follows a body path: the body frame (between the feet, heading with them) starts at a
//! pose and moves by one [`StepCommand`] per step; the swing foot lands half a step width beside
//! the new body pose. Sideways and turning motion opens with the outer foot and closes with the
//! inner one — the body moves twice the command's `left` and `turn` when the foot on that side
//! swings and not at all when the other does — so the feet never cross. After the last step the
//! trailing foot closes beside the leading one, and the robot stands.
//!
//! The time line: the ZMP waits between the feet for [`GaitParams::settle`], shifts onto the
//! first stance foot in [`GaitParams::shift`], then each step is a single support (the ZMP on the
//! stance sole's centre) and a double support (the ZMP ramps to the foot that just landed);
//! after the closing step the ZMP shifts back between the feet and waits again. Lengths in m,
//! angles in rad, times in s, on the ground plane.

use linkwork_geometry::nalgebra::{Point2, Vector2};
use linkwork_trajectory::{Polynomial, PolynomialSegment};

use crate::error::{Error, Result, check_finite, check_positive};
use crate::support::{Foot, SupportPolygon};

/// Which foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// The left foot (+y of the body).
    Left,
    /// The right foot (−y of the body).
    Right,
}

impl Side {
    /// The other foot.
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// The index of this foot in `[left, right]` pairs.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// A pose on the ground: position (m) and heading (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose2 {
    /// Position, m.
    pub position: Point2<f64>,
    /// Heading about the world's z, rad.
    pub yaw: f64,
}

impl Pose2 {
    /// The pose moved by `(forward, left)` in its own frame, then turned by `turn`.
    fn moved(&self, forward: f64, left: f64, turn: f64) -> Pose2 {
        let (s, c) = self.yaw.sin_cos();
        Pose2 {
            position: self.position + Vector2::new(c * forward - s * left, s * forward + c * left),
            yaw: self.yaw + turn,
        }
    }
}

/// How far the body moves per step, in its own frame before the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepCommand {
    /// Ahead, m.
    pub forward: f64,
    /// To the left, m (negative: right).
    pub left: f64,
    /// Counter-clockwise, rad.
    pub turn: f64,
}

/// The gait's dimensions and timing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitParams {
    /// Lateral distance between the feet's centres, m.
    pub step_width: f64,
    /// Sole length and width, m.
    pub foot_size: [f64; 2],
    /// Single-support time per step, s.
    pub single_support: f64,
    /// Double-support time per step (the ZMP ramps from foot to foot), s.
    pub double_support: f64,
    /// How long the ZMP waits between the feet before the first shift and after the last, s.
    pub settle: f64,
    /// How long the first shift onto a foot and the last one back between the feet take, s.
    pub shift: f64,
    /// Peak height of the swing foot above the ground, m, reached at 60 % of the swing.
    pub lift: f64,
}

impl Default for GaitParams {
    /// 0.2 m wide, 0.24 × 0.14 m soles, 0.7 s single and 0.1 s double support, 1.6 s to settle
    /// (a preview controller's horizon: it then starts from rest seeing a constant reference,
    /// without a start-up transient), 0.6 s for the first and last shift, 5 cm lift.
    fn default() -> Self {
        GaitParams {
            step_width: 0.2,
            foot_size: [0.24, 0.14],
            single_support: 0.7,
            double_support: 0.1,
            settle: 1.6,
            shift: 0.6,
            lift: 0.05,
        }
    }
}

/// One step: which foot moves and where it lands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footstep {
    /// The swing foot.
    pub side: Side,
    /// Where it lands.
    pub foot: Foot,
}

/// Who carries the robot during a phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Support {
    /// Both feet.
    Double,
    /// One foot, the stance foot; the other swings.
    Single(Side),
}

/// One phase of the time line, during which the ZMP reference moves linearly.
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    /// Start time, s.
    pub start: f64,
    /// Duration, s.
    pub duration: f64,
    /// Which feet are on the ground.
    pub support: Support,
    /// The ZMP reference at the start and at the end, m.
    pub zmp: [Point2<f64>; 2],
    /// The feet `[left, right]` on the ground at the phase's start (the swing foot where it
    /// lifted off).
    pub feet: [Foot; 2],
    /// In single support: the swing foot's path `[x, y, z, yaw]` over the phase (m, rad; time
    /// from the phase's start).
    pub swing: Option<PolynomialSegment>,
}

/// Where a foot is at one time: position (m, z above the ground) and heading (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootState {
    /// The sole's centre, m.
    pub position: [f64; 3],
    /// Its heading, rad.
    pub yaw: f64,
    /// Whether it is on the ground.
    pub contact: bool,
}

/// A footstep plan with its time line.
#[derive(Debug, Clone, PartialEq)]
pub struct FootstepPlan {
    params: GaitParams,
    start: [Foot; 2],
    steps: Vec<Footstep>,
    phases: Vec<Phase>,
}

impl FootstepPlan {
    /// `steps` steps straight ahead of `length` each, from standing with the body at the
    /// origin heading along x, the left foot first.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn straight(steps: usize, length: f64, params: GaitParams) -> Result<Self> {
        let command = StepCommand { forward: length, left: 0.0, turn: 0.0 };
        Self::new(origin(), &vec![command; steps], params)
    }

    /// `steps` steps of `length` along an arc that turns by `turn` (rad) per step: a circle of
    /// radius `length / turn` (to the left for a positive turn).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn curved(steps: usize, length: f64, turn: f64, params: GaitParams) -> Result<Self> {
        let command = StepCommand { forward: length, left: 0.0, turn };
        Self::new(origin(), &vec![command; steps], params)
    }

    /// `steps` steps of the same omnidirectional command.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn omni(steps: usize, command: StepCommand, params: GaitParams) -> Result<Self> {
        Self::new(origin(), &vec![command; steps], params)
    }

    /// The plan that walks the body from `start` by `commands`, one per step, then closes the
    /// feet. The first foot to swing is the outer one of the first command that moves sideways
    /// or turns (left for a left or counter-clockwise motion), the left one otherwise.
    ///
    /// # Errors
    /// [`Error::NotFinite`] naming a value that is not finite; [`Error::Invalid`] naming a
    /// parameter out of range (widths and sizes and the support times must be above 0, the
    /// settle and lift times at least 0), a step width not wider than the sole (the feet would
    /// overlap), or a command that would make the feet overlap or step more than 1 km.
    pub fn new(start: Pose2, commands: &[StepCommand], params: GaitParams) -> Result<Self> {
        check_params(&params)?;
        check_finite("start", &[start.position.x, start.position.y, start.yaw])?;
        for (i, c) in commands.iter().enumerate() {
            check_finite(&format!("commands[{i}]"), &[c.forward, c.left, c.turn])?;
            if c.forward.abs().max(c.left.abs()) > 1e3 || c.turn.abs() > core::f64::consts::PI {
                return Err(Error::Invalid {
                    what: format!("commands[{i}]"),
                    reason: "steps are at most 1 km and turn at most π".into(),
                });
            }
        }
        let place = |body: &Pose2, side: Side| {
            let half = params.step_width / 2.0;
            let offset = if side == Side::Left { half } else { -half };
            let p = body.moved(0.0, offset, 0.0);
            Foot { centre: p.position, yaw: body.yaw, size: params.foot_size }
        };
        let mut feet = [place(&start, Side::Left), place(&start, Side::Right)];
        let start_feet = feet;
        let first = commands
            .iter()
            .find_map(|c| {
                let sideways = if c.left != 0.0 { c.left } else { c.turn };
                (sideways != 0.0).then_some(if sideways > 0.0 { Side::Left } else { Side::Right })
            })
            .unwrap_or(Side::Left);
        let mut body = start;
        let mut side = first;
        let mut steps = Vec::with_capacity(commands.len() + 1);
        for (i, c) in commands.iter().enumerate() {
            // Sideways and turning motion: the outer foot opens by twice the command, the inner
            // one closes.
            let outer = |amount: f64| {
                if amount == 0.0 || (amount > 0.0) == (side == Side::Left) {
                    2.0 * amount
                } else {
                    0.0
                }
            };
            body = body.moved(c.forward, outer(c.left), outer(c.turn));
            let foot = place(&body, side);
            check_apart(&foot, &feet[side.other().index()], &params, i)?;
            feet[side.index()] = foot;
            steps.push(Footstep { side, foot });
            side = side.other();
        }
        // Close: the trailing foot beside the leading one, unless it is there already.
        let closing = place(&body, side);
        let trailing = &feet[side.index()];
        if (closing.centre - trailing.centre).norm() > 1e-9
            || (closing.yaw - trailing.yaw).abs() > 1e-9
        {
            steps.push(Footstep { side, foot: closing });
        }
        let phases = time_line(&start_feet, &steps, &params)?;
        Ok(FootstepPlan { params, start: start_feet, steps, phases })
    }

    /// The plan of explicit footsteps from the feet `start` (`[left, right]`) — a footstep
    /// planner's output, or a plan whose steps were moved. Sides may repeat (a foot that steps
    /// twice); the soles take `params.foot_size`.
    ///
    /// # Errors
    /// As [`new`](Self::new), naming `steps[i]` for a foot that is not finite or overlaps the
    /// other one.
    pub fn with_steps(start: [Foot; 2], steps: &[Footstep], params: GaitParams) -> Result<Self> {
        check_params(&params)?;
        let sized = |f: &Foot| Foot { size: params.foot_size, ..*f };
        let start = [sized(&start[0]), sized(&start[1])];
        for (i, f) in start.iter().enumerate() {
            check_finite(&format!("start[{i}]"), &[f.centre.x, f.centre.y, f.yaw])?;
        }
        let mut feet = start;
        let mut placed = Vec::with_capacity(steps.len());
        for (i, s) in steps.iter().enumerate() {
            let foot = sized(&s.foot);
            check_finite(&format!("steps[{i}]"), &[foot.centre.x, foot.centre.y, foot.yaw])?;
            check_apart(&foot, &feet[s.side.other().index()], &params, i)
                .map_err(|e| rename(e, &format!("steps[{i}]")))?;
            feet[s.side.index()] = foot;
            placed.push(Footstep { side: s.side, foot });
        }
        let phases = time_line(&start, &placed, &params)?;
        Ok(FootstepPlan { params, start, steps: placed, phases })
    }

    /// The gait parameters.
    pub fn params(&self) -> &GaitParams {
        &self.params
    }

    /// The feet `[left, right]` before the first step.
    pub fn start(&self) -> &[Foot; 2] {
        &self.start
    }

    /// The steps in order, the closing one last.
    pub fn steps(&self) -> &[Footstep] {
        &self.steps
    }

    /// The feet `[left, right]` after the last step.
    pub fn end(&self) -> [Foot; 2] {
        let mut feet = self.start;
        for s in &self.steps {
            feet[s.side.index()] = s.foot;
        }
        feet
    }

    /// The phases in time order.
    pub fn phases(&self) -> &[Phase] {
        &self.phases
    }

    /// The plan's duration, s.
    pub fn duration(&self) -> f64 {
        self.phases.last().map_or(0.0, |p| p.start + p.duration)
    }

    /// The index of the phase at time `t` (s; clamped to the plan). Allocates nothing.
    pub fn phase_index(&self, t: f64) -> usize {
        let t = if t.is_nan() { 0.0 } else { t };
        self.phases.partition_point(|p| p.start <= t).saturating_sub(1)
    }

    /// The ZMP reference at time `t` (s; clamped to the plan), m.
    pub fn zmp_reference(&self, t: f64) -> Point2<f64> {
        let phase = &self.phases[self.phase_index(t)];
        let s = ((t - phase.start) / phase.duration).clamp(0.0, 1.0);
        let s = if s.is_nan() { 0.0 } else { s };
        phase.zmp[0] + (phase.zmp[1] - phase.zmp[0]) * s
    }

    /// The ZMP reference sampled every `dt` s from 0 to the end (len ⌊duration / dt⌋ + 1).
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::Invalid`] for a period not above 0 or one giving more
    /// than 10⁸ samples.
    pub fn sample_zmp(&self, dt: f64) -> Result<Vec<Point2<f64>>> {
        let n = sample_count(self.duration(), dt)?;
        Ok((0..n).map(|k| self.zmp_reference(k as f64 * dt)).collect())
    }

    /// Both feet `[left, right]` at time `t` (s; clamped to the plan). Allocates nothing.
    pub fn feet_at(&self, t: f64) -> [FootState; 2] {
        let phase = &self.phases[self.phase_index(t)];
        let grounded = |f: &Foot| FootState {
            position: [f.centre.x, f.centre.y, 0.0],
            yaw: f.yaw,
            contact: true,
        };
        let mut out = [grounded(&phase.feet[0]), grounded(&phase.feet[1])];
        if let (Support::Single(stance), Some(swing)) = (phase.support, &phase.swing) {
            let tau = (t - phase.start).clamp(0.0, phase.duration);
            let at = |k: usize| swing.polynomial(k).eval(tau);
            out[stance.other().index()] =
                FootState { position: [at(0), at(1), at(2)], yaw: at(3), contact: false };
        }
        out
    }

    /// The support polygon at time `t` (s): the hull of the soles on the ground.
    ///
    /// # Errors
    /// None for a plan built by [`new`](Self::new); the type is that of [`SupportPolygon`].
    pub fn support_at(&self, t: f64) -> Result<SupportPolygon> {
        let phase = &self.phases[self.phase_index(t)];
        match phase.support {
            Support::Double => SupportPolygon::of_feet(&phase.feet),
            Support::Single(stance) => SupportPolygon::of_feet(&[phase.feet[stance.index()]]),
        }
    }
}

/// The body at the origin heading along x.
fn origin() -> Pose2 {
    Pose2 { position: Point2::origin(), yaw: 0.0 }
}

fn check_params(p: &GaitParams) -> Result<()> {
    for (what, v) in [
        ("step_width", p.step_width),
        ("foot_size[0]", p.foot_size[0]),
        ("foot_size[1]", p.foot_size[1]),
        ("single_support", p.single_support),
        ("double_support", p.double_support),
        ("shift", p.shift),
    ] {
        check_positive(what, v)?;
    }
    for (what, v) in [("settle", p.settle), ("lift", p.lift)] {
        check_finite(what, &[v])?;
        if v < 0.0 {
            return Err(Error::Invalid { what: what.into(), reason: format!("{v} is below 0") });
        }
    }
    if p.step_width <= p.foot_size[1] {
        return Err(Error::Invalid {
            what: "step_width".into(),
            reason: format!(
                "{} m is not wider than the sole ({} m): the feet would overlap",
                p.step_width, p.foot_size[1]
            ),
        });
    }
    Ok(())
}

/// `Err(Invalid)` naming step `i` when the landing foot overlaps the stance foot: checked
/// conservatively with the soles' circumscribed discs along the stance foot's lateral axis.
fn check_apart(landing: &Foot, stance: &Foot, p: &GaitParams, i: usize) -> Result<()> {
    let d = landing.centre - stance.centre;
    let (s, c) = stance.yaw.sin_cos();
    let lateral = (-s * d.x + c * d.y).abs();
    let along = (c * d.x + s * d.y).abs();
    let turned = (landing.yaw - stance.yaw).abs();
    // Side by side with a gap, or clear ahead or behind, with the turn's sweep of the corners.
    let sweep = 0.5 * p.foot_size[0] * turned.sin().abs();
    if lateral >= p.foot_size[1] + sweep || along >= p.foot_size[0] + sweep {
        return Ok(());
    }
    Err(Error::Invalid {
        what: format!("commands[{i}]"),
        reason: format!(
            "the foot would land {lateral:.3} m beside and {along:.3} m along the stance foot, \
             overlapping it"
        ),
    })
}

/// `e` with `what` replaced.
fn rename(e: Error, what: &str) -> Error {
    match e {
        Error::Invalid { reason, .. } => Error::Invalid { what: what.into(), reason },
        other => other,
    }
}

/// The phases of `steps` from `start` (feet `[left, right]`).
fn time_line(start: &[Foot; 2], steps: &[Footstep], p: &GaitParams) -> Result<Vec<Phase>> {
    let mut phases = Vec::with_capacity(2 * steps.len() + 4);
    let mut t = 0.0;
    let mut feet = *start;
    let between = |f: &[Foot; 2]| Point2::from((f[0].centre.coords + f[1].centre.coords) / 2.0);
    let mut push = |phases: &mut Vec<Phase>, duration: f64, support, zmp, feet, swing| {
        if duration > 0.0 {
            phases.push(Phase { start: t, duration, support, zmp, feet, swing });
            t += duration;
        }
    };
    let middle = between(&feet);
    push(&mut phases, p.settle, Support::Double, [middle; 2], feet, None);
    let Some(first) = steps.first() else {
        // No step: stand.
        if phases.is_empty() {
            push(&mut phases, p.shift, Support::Double, [middle; 2], feet, None);
        }
        return Ok(phases);
    };
    let mut zmp = feet[first.side.other().index()].centre;
    push(&mut phases, p.shift, Support::Double, [middle, zmp], feet, None);
    for (i, step) in steps.iter().enumerate() {
        let stance = step.side.other();
        let from = feet[step.side.index()];
        let swing = swing_path(&from, &step.foot, p)?;
        push(&mut phases, p.single_support, Support::Single(stance), [zmp; 2], feet, Some(swing));
        feet[step.side.index()] = step.foot;
        if i + 1 < steps.len() {
            let next = step.foot.centre;
            push(&mut phases, p.double_support, Support::Double, [zmp, next], feet, None);
            zmp = next;
        }
    }
    let middle = between(&feet);
    push(&mut phases, p.shift, Support::Double, [zmp, middle], feet, None);
    push(&mut phases, p.settle, Support::Double, [middle; 2], feet, None);
    Ok(phases)
}

/// The swing foot's path `[x, y, z, yaw]` from `from` to `to` over the single support: quintic
/// rest-to-rest in x, y and yaw (the shorter way round), and `z = h s³ (1 − s)² / (0.6³ 0.4²)`
/// in the normalised time `s`: at rest on the ground at both ends, `h` at `s = 0.6`. The apex
/// after the middle keeps the sole clear of the ground longer before it lands (9 mm of a 3 cm
/// lift at `s = 0.875`, where a symmetric `64 h s³(1 − s)³` is down to 2.5 mm): a stance leg that
/// sags a few millimetres then does not land the foot early, which in simulation threw the
/// centre of pressure 5 cm off for a tenth of a second at every step.
fn swing_path(from: &Foot, to: &Foot, p: &GaitParams) -> Result<PolynomialSegment> {
    let tf = p.single_support;
    let turn = (to.yaw - from.yaw + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU)
        - core::f64::consts::PI;
    let q0 = [from.centre.x, from.centre.y, from.yaw];
    let qf = [to.centre.x, to.centre.y, from.yaw + turn];
    let zero = [0.0; 3];
    let plane = PolynomialSegment::quintic((&q0, &zero, &zero), (&qf, &zero, &zero), tf)
        .map_err(|e| Error::Invalid { what: "swing path".into(), reason: e.to_string() })?;
    let h = p.lift;
    let lift = Polynomial::new(vec![
        0.0,
        0.0,
        0.0,
        LIFT_SCALE * h / tf.powi(3),
        -2.0 * LIFT_SCALE * h / tf.powi(4),
        LIFT_SCALE * h / tf.powi(5),
    ]);
    let polynomials = vec![
        plane.polynomial(0).clone(),
        plane.polynomial(1).clone(),
        lift,
        plane.polynomial(2).clone(),
    ];
    PolynomialSegment::new(polynomials, tf)
        .map_err(|e| Error::Invalid { what: "swing path".into(), reason: e.to_string() })
}

/// `1 / (0.6³ · 0.4²)`: scales `s³ (1 − s)²` to 1 at its apex, `s = 0.6`.
const LIFT_SCALE: f64 = 1.0 / (0.216 * 0.16);

/// `⌊duration / dt⌋ + 1` samples, refused beyond 10⁸.
pub(crate) fn sample_count(duration: f64, dt: f64) -> Result<usize> {
    check_positive("dt", dt)?;
    let n = (duration / dt).floor() + 1.0;
    if n.is_nan() || n > 1e8 {
        return Err(Error::Invalid {
            what: "dt".into(),
            reason: format!(
                "{dt} s gives {n:.3e} samples over {duration:.3e} s; at most 10⁸ are allowed"
            ),
        });
    }
    Ok(n as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(n: usize) -> FootstepPlan {
        FootstepPlan::straight(n, 0.3, GaitParams::default()).unwrap()
    }

    #[test]
    fn a_straight_walk_alternates_and_closes() {
        let p = plan(4);
        let steps = p.steps();
        assert_eq!(steps.len(), 5, "four steps and the closing one");
        for (i, s) in steps.iter().enumerate() {
            let side = if i % 2 == 0 { Side::Left } else { Side::Right };
            assert_eq!(s.side, side, "step {i}");
            let x = 0.3 * (i.min(3) + 1) as f64;
            let y = if side == Side::Left { 0.1 } else { -0.1 };
            assert!((s.foot.centre - Point2::new(x, y)).norm() < 1e-12, "step {i}: {s:?}");
        }
        let g = GaitParams::default();
        let want = 2.0 * (g.settle + g.shift) + 5.0 * g.single_support + 4.0 * g.double_support;
        assert!((p.duration() - want).abs() < 1e-12, "{} vs {want}", p.duration());
        let [l, r] = p.end();
        assert!((l.centre - Point2::new(1.2, 0.1)).norm() < 1e-12);
        assert!((r.centre - Point2::new(1.2, -0.1)).norm() < 1e-12);
    }

    #[test]
    fn the_zmp_reference_is_continuous_and_on_the_stance_foot_in_single_support() {
        let p = plan(3);
        let dt = 1e-4;
        let samples = p.sample_zmp(dt).unwrap();
        assert_eq!(samples.len(), (p.duration() / dt).floor() as usize + 1);
        // The steepest ramp: a stride of 0.6 m (and 0.2 m across) in one double support.
        let steepest = (0.6f64.hypot(0.2)) / GaitParams::default().double_support;
        for w in samples.windows(2) {
            assert!((w[1] - w[0]).norm() <= steepest * dt * (1.0 + 1e-9));
        }
        let mut single = 0;
        for phase in p.phases() {
            if let Support::Single(stance) = phase.support {
                single += 1;
                let centre = phase.feet[stance.index()].centre;
                let mid = p.zmp_reference(phase.start + phase.duration / 2.0);
                assert!((mid - centre).norm() < 1e-12);
            }
        }
        assert_eq!(single, 4);
        assert_eq!(p.zmp_reference(0.0), Point2::new(0.0, 0.0));
        assert!((p.zmp_reference(p.duration()) - Point2::new(0.9, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn the_swing_foot_lifts_off_rises_to_the_lift_height_and_lands_on_its_step() {
        let p = plan(2);
        let mut swings = 0;
        for phase in p.phases() {
            let Support::Single(stance) = phase.support else { continue };
            swings += 1;
            let swing = stance.other();
            let step = p.steps().iter().find(|s| {
                (s.foot.centre - phase.feet[swing.index()].centre).norm() > 1e-9 && s.side == swing
            });
            let lifted = p.feet_at(phase.start + 1e-9)[swing.index()];
            let apex = p.feet_at(phase.start + 0.6 * phase.duration)[swing.index()];
            let landed = p.feet_at(phase.start + phase.duration - 1e-12)[swing.index()];
            assert!(!apex.contact && p.feet_at(phase.start + 0.1)[stance.index()].contact);
            assert!(lifted.position[2].abs() < 1e-9);
            assert!((apex.position[2] - 0.05).abs() < 1e-12, "{apex:?}");
            let target = step.unwrap().foot.centre;
            assert!((landed.position[0] - target.x).abs() < 1e-9);
            assert!((landed.position[1] - target.y).abs() < 1e-9);
        }
        assert_eq!(swings, 3);
    }

    #[test]
    fn turning_and_sideways_walks_open_with_the_outer_foot_and_never_cross() {
        let g = GaitParams::default();
        let turn = 0.2;
        let curved = FootstepPlan::curved(6, 0.2, turn, g).unwrap();
        assert_eq!(curved.steps()[0].side, Side::Left);
        let [l, r] = curved.end();
        assert!((l.yaw - 6.0 * turn).abs() < 1e-12 && (r.yaw - 6.0 * turn).abs() < 1e-12);
        let sideways = StepCommand { forward: 0.0, left: -0.1, turn: 0.0 };
        let side = FootstepPlan::omni(4, sideways, g).unwrap();
        assert_eq!(side.steps()[0].side, Side::Right);
        assert_eq!(side.steps().len(), 4, "the last inner step closed the feet already");
        let [l, r] = side.end();
        assert!((l.centre - Point2::new(0.0, -0.3)).norm() < 1e-12, "{l:?}");
        assert!((r.centre - Point2::new(0.0, -0.5)).norm() < 1e-12, "{r:?}");
        for plan in [&curved, &side] {
            for phase in plan.phases() {
                let [l, r] = phase.feet;
                assert!((l.centre - r.centre).norm() >= g.step_width - 1e-12);
            }
        }
    }

    #[test]
    fn bad_plans_are_named() {
        let g = GaitParams::default();
        let err = |r: Result<FootstepPlan>| r.unwrap_err().to_string();
        assert!(err(FootstepPlan::straight(2, f64::NAN, g)).contains("commands[0]"));
        assert!(err(FootstepPlan::straight(2, 1e6, g)).contains("commands[0]"));
        let narrow = GaitParams { step_width: 0.1, ..g };
        assert!(err(FootstepPlan::straight(2, 0.3, narrow)).contains("step_width"));
        let no_time = GaitParams { single_support: 0.0, ..g };
        assert!(err(FootstepPlan::straight(2, 0.3, no_time)).contains("single_support"));
        let spin = StepCommand { forward: 0.0, left: 0.0, turn: 1.2 };
        assert!(err(FootstepPlan::omni(2, spin, g)).contains("overlapping"));
        assert!(plan(0).steps().is_empty() && plan(0).duration() > 0.0);
        assert!(plan(2).sample_zmp(0.0).is_err() && plan(2).sample_zmp(1e-300).is_err());
    }
}
