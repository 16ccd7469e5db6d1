//! The potential field planner: gradient descent in steps of fixed length, local-minimum
//! detection and the two escapes (random walks, a navigation function).

use linkwork_geometry::random::Rng;

use super::distance::{BoundedWorld, ObstacleDistance};
use super::field::PotentialField;
use super::navigation::{NavigationGrid, check_grid};
use crate::error::{Error, Result};
use crate::rrt::Plan;
use crate::simplify::simplify;
use crate::space::{Problem, StateValidity, distance, path_length};

/// Mixed into the seed of the shortcuts' random numbers, so they are not the walks' ones.
const SHORTCUT_STREAM: u64 = 0x5eed_c0de_0000_0001;

/// Barraquand and Latombe's escape from a local minimum: a random walk of a few steps (each
/// `step` long, in a uniformly random direction, its motion checked), then descent again. A walk is kept when the descent after it reaches the goal or a lower minimum
/// elsewhere (more than two steps away); otherwise the robot goes back to the minimum and the
/// next walk is `growth` times longer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomWalk {
    /// The most walks tried in one plan.
    pub walks: usize,
    /// Steps of the first walk from a minimum (≥ 1).
    pub first_length: usize,
    /// The factor by which the next walk from the same minimum is longer (≥ 1).
    pub growth: f64,
    /// The length of a walk step (L, > 0); a walk of `n` steps wanders about `step · √n`.
    pub step: f64,
}

impl Default for RandomWalk {
    fn default() -> Self {
        RandomWalk { walks: 40, first_length: 40, growth: 1.5, step: 0.2 }
    }
}

/// How [`plan_potential`] leaves a local minimum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Escape {
    /// It does not: the plan stops, not solved.
    None,
    /// Random walks, then descent again.
    RandomWalk(RandomWalk),
    /// Descend a numerical navigation function ([`NavigationGrid`]) from the minimum to the
    /// goal instead; `cells_per_axis` cells along each axis of the bounds (2-D and 3-D).
    NavigationFunction {
        /// Cells along each axis.
        cells_per_axis: usize,
    },
}

/// Options of [`plan_potential`]; lengths in the C-space's units (L, as the bounds).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DescentOptions {
    /// The length of a descent step (L, > 0): the state moves by `step · F / |F|`. A step the
    /// motion check refuses is halved, up to 8 times.
    pub step: f64,
    /// Within this distance of the goal (L, ≥ 0), or within a step, the robot goes straight
    /// to the goal when that motion is free.
    pub goal_tolerance: f64,
    /// A local minimum: the force is below this size (P / L, ≥ 0) away from the goal.
    pub min_force: f64,
    /// A local minimum too: the least potential met has not fallen (by more than 1e-9 of its
    /// size) for this many steps (≥ 1) — the descent circles a minimum its steps cannot
    /// settle into.
    pub window: usize,
    /// The most steps (descent and random walk) of one plan.
    pub max_steps: usize,
    /// The walls of the bounds repel as obstacles ([`BoundedWorld`]).
    pub walls: bool,
    /// What to do at a local minimum.
    pub escape: Escape,
    /// The seed of the random walks and the shortcuts: the same seed, the same path
    /// (bitwise).
    pub seed: u64,
    /// Shortcut the path found (every shortcut checked; [`Plan::raw_length`] keeps the
    /// descent's length).
    pub simplify: bool,
}

impl Default for DescentOptions {
    fn default() -> Self {
        DescentOptions {
            step: 0.05,
            goal_tolerance: 0.1,
            min_force: 1e-6,
            window: 20,
            max_steps: 200_000,
            walls: true,
            escape: Escape::RandomWalk(RandomWalk::default()),
            seed: 0,
            simplify: false,
        }
    }
}

/// Why a descent stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// It reached the goal.
    Goal,
    /// A local minimum: the force fell below [`DescentOptions::min_force`].
    SmallForce,
    /// A local minimum: no new least potential for [`DescentOptions::window`] steps.
    NoProgress,
    /// Every step along the force (halved 8 times) was refused by the motion check.
    Blocked,
    /// [`DescentOptions::max_steps`] ran out.
    StepLimit,
}

impl Stop {
    /// Whether this is a local minimum (or a blocked descent) that an escape may leave.
    pub fn is_minimum(self) -> bool {
        matches!(self, Stop::SmallForce | Stop::NoProgress | Stop::Blocked)
    }
}

/// What [`plan_potential`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct PotentialReport {
    /// Why the first descent from the start stopped.
    pub first_stop: Stop,
    /// Where it stopped, if not at the goal (the least potential it met).
    pub stall: Option<Vec<f64>>,
    /// The first descent's states, from the start to where it stopped, each motion checked
    /// (for pictures; when it did not reach the goal it is no solution).
    pub descent: Vec<Vec<f64>>,
    /// Descent steps taken.
    pub descent_steps: usize,
    /// Random-walk steps taken.
    pub walk_steps: usize,
    /// Local minima met (the first one and every one after a walk).
    pub minima: usize,
    /// Random walks tried.
    pub walks: usize,
    /// Escapes that succeeded: walks kept, or the navigation function's route.
    pub escapes: usize,
    /// Whether the navigation function was used.
    pub navigation: bool,
    /// Cells its wavefront reached.
    pub navigation_cells: usize,
}

/// The planner's state: the field, the world its obstacles come from, buffers and counters.
struct Descender<'a, V> {
    problem: &'a Problem<V>,
    field: &'a PotentialField,
    world: BoundedWorld<'a, V>,
    options: &'a DescentOptions,
    force: Vec<f64>,
    next_force: Vec<f64>,
    gradient: Vec<f64>,
    next: Vec<f64>,
    scratch: Vec<f64>,
    checks: u64,
    steps: usize,
    descent_steps: usize,
    walk_steps: usize,
}

/// The end of one descent: why, and the least potential met (the path ends there).
struct Descent {
    stop: Stop,
    potential: f64,
}

impl<V: StateValidity + ObstacleDistance> Descender<'_, V> {
    /// The potential at `x`, the force into `self.force`.
    fn evaluate(&mut self, x: &[f64]) -> Result<f64> {
        let goal = self.problem.goal();
        self.field.evaluate(&self.world, goal, x, &mut self.force, &mut self.gradient)
    }

    /// The potential at `self.next` (its force into `self.next_force`) when the field is
    /// defined there and the motion to it from `x` is valid.
    fn accept_next(&mut self, x: &[f64]) -> Option<f64> {
        let goal = self.problem.goal();
        let u = self
            .field
            .evaluate(&self.world, goal, &self.next, &mut self.next_force, &mut self.gradient)
            .ok()?;
        self.problem.motion_valid(x, &self.next, &mut self.scratch, &mut self.checks).then_some(u)
    }

    /// Descends from the last state of `path`, appending the states it moves through; on a
    /// minimum, the path is cut back to the least potential met.
    fn descend(&mut self, path: &mut Vec<Vec<f64>>) -> Result<Descent> {
        let goal = self.problem.goal();
        let opts = self.options;
        let mut x = path.last().cloned().unwrap_or_else(|| self.problem.start().to_vec());
        let u = self.evaluate(&x)?;
        let (mut best, mut best_at, mut since) = (u, path.len(), 0usize);
        loop {
            if self.steps >= opts.max_steps {
                path.truncate(best_at);
                return Ok(Descent { stop: Stop::StepLimit, potential: best });
            }
            let to_goal = distance(&x, goal);
            if to_goal <= opts.step.max(opts.goal_tolerance)
                && self.problem.motion_valid(&x, goal, &mut self.scratch, &mut self.checks)
            {
                self.steps += 1;
                self.descent_steps += 1;
                path.push(goal.to_vec());
                return Ok(Descent { stop: Stop::Goal, potential: 0.0 });
            }
            let norm = self.force.iter().map(|f| f * f).sum::<f64>().sqrt();
            if norm < opts.min_force || norm == 0.0 {
                path.truncate(best_at);
                return Ok(Descent { stop: Stop::SmallForce, potential: best });
            }
            let mut length = opts.step;
            let mut moved = None;
            for _ in 0..9 {
                let s = length / norm;
                for ((n, xi), f) in self.next.iter_mut().zip(&x).zip(&self.force) {
                    *n = xi + s * f;
                }
                moved = self.accept_next(&x);
                if moved.is_some() {
                    break;
                }
                length *= 0.5;
            }
            let Some(next_potential) = moved else {
                path.truncate(best_at);
                return Ok(Descent { stop: Stop::Blocked, potential: best });
            };
            self.steps += 1;
            self.descent_steps += 1;
            x.copy_from_slice(&self.next);
            std::mem::swap(&mut self.force, &mut self.next_force);
            path.push(x.clone());
            let u = next_potential;
            if u < best - 1e-9 * best.abs().max(1.0) {
                (best, best_at, since) = (u, path.len(), 0);
            } else {
                if u < best {
                    (best, best_at) = (u, path.len());
                }
                since += 1;
                if since >= opts.window {
                    path.truncate(best_at);
                    return Ok(Descent { stop: Stop::NoProgress, potential: best });
                }
            }
        }
    }

    /// A random walk of `length` steps from the last state of `path`, appended to it; a step
    /// whose motion is refused is drawn again (16 tries), after which the walk ends.
    fn walk(&mut self, path: &mut Vec<Vec<f64>>, length: usize, step: f64, rng: &mut Rng) {
        let Some(mut x) = path.last().cloned() else { return };
        'steps: for _ in 0..length {
            if self.steps >= self.options.max_steps {
                return;
            }
            for _ in 0..16 {
                let mut norm = 0.0;
                for n in self.next.iter_mut() {
                    *n = rng.normal();
                    norm += *n * *n;
                }
                let s = step / norm.sqrt();
                if !s.is_finite() {
                    continue;
                }
                for (n, xi) in self.next.iter_mut().zip(&x) {
                    *n = xi + s * *n;
                }
                if self.accept_next(&x).is_some() {
                    self.steps += 1;
                    self.walk_steps += 1;
                    x.copy_from_slice(&self.next);
                    path.push(x.clone());
                    continue 'steps;
                }
            }
            return;
        }
    }
}

/// Checks the options.
fn validate<V: StateValidity>(problem: &Problem<V>, options: &DescentOptions) -> Result<()> {
    let invalid = |what: &str, reason: String| {
        Err(Error::Invalid { what: format!("potential planner {what}"), reason })
    };
    for (what, value, positive) in [
        ("step", options.step, true),
        ("goal_tolerance", options.goal_tolerance, false),
        ("min_force", options.min_force, false),
    ] {
        if !value.is_finite() {
            return Err(Error::NotFinite { what: format!("potential planner {what}"), value });
        }
        if value < 0.0 || (positive && value == 0.0) {
            let bound = if positive { "> 0" } else { "≥ 0" };
            return invalid(what, format!("must be {bound}, got {value}"));
        }
    }
    if options.window == 0 {
        return invalid("window", "must be at least 1 step".into());
    }
    match options.escape {
        Escape::None => {}
        Escape::RandomWalk(w) => {
            if w.first_length == 0 {
                return invalid("random walk first_length", "must be at least 1 step".into());
            }
            if !(w.step > 0.0 && w.step.is_finite()) {
                return invalid(
                    "random walk step",
                    format!("must be finite and > 0, got {}", w.step),
                );
            }
            if !(w.growth >= 1.0 && w.growth.is_finite()) {
                return invalid(
                    "random walk growth",
                    format!("must be finite and ≥ 1, got {}", w.growth),
                );
            }
        }
        Escape::NavigationFunction { cells_per_axis } => {
            check_grid(problem.dimension(), cells_per_axis)?;
        }
    }
    Ok(())
}

/// Plans from the problem's start to its goal by descending the potential `field` (its
/// obstacles those of the problem's world, and the walls of the bounds with
/// [`DescentOptions::walls`]), escaping local minima as [`DescentOptions::escape`] says.
///
/// Each step moves `step` (L) along the force `F = −∇U`; its motion passes the problem's check
/// (a refused step is halved). The descent stops at the goal, or at a local minimum: the force
/// below `min_force`, or no new least potential for `window` steps (it is then taken to be at
/// the least potential it met). The returned [`Plan`] went through the problem's dense
/// re-check; not solved (no path, never a partial one) when a minimum could not be escaped or
/// the steps ran out. The report says what happened.
///
/// # Errors
/// The field's [`PotentialField::validate`] errors; [`Error::NotFinite`] / [`Error::Invalid`]
/// for a step ≤ 0, a negative tolerance or force, a window of 0, a random walk of no steps or a
/// growth below 1, a navigation function of a bad grid (see [`NavigationGrid::new`]);
/// [`Error::InvalidEndpoint`] for a start at which the potential is infinite (on an obstacle's
/// boundary or a wall).
pub fn plan_potential<V: StateValidity + ObstacleDistance>(
    problem: &Problem<V>,
    field: &PotentialField,
    options: &DescentOptions,
) -> Result<(Plan, PotentialReport)> {
    field.validate()?;
    validate(problem, options)?;
    let d = problem.dimension();
    let walls = options.walls.then(|| problem.bounds());
    let mut work = Descender {
        problem,
        field,
        world: BoundedWorld { world: problem.validity(), walls },
        options,
        force: vec![0.0; d],
        next_force: vec![0.0; d],
        gradient: vec![0.0; d],
        next: vec![0.0; d],
        scratch: vec![0.0; d],
        checks: 0,
        steps: 0,
        descent_steps: 0,
        walk_steps: 0,
    };
    work.evaluate(problem.start()).map_err(|e| Error::InvalidEndpoint {
        which: "start",
        state: problem.start().to_vec(),
        reason: match e {
            Error::Invalid { reason, .. } => format!("the state {reason}"),
            other => other.to_string(),
        },
    })?;
    let mut path = vec![problem.start().to_vec()];
    let first = work.descend(&mut path)?;
    let mut report = PotentialReport {
        first_stop: first.stop,
        stall: first.stop.is_minimum().then(|| path.last().cloned()).flatten(),
        descent: path.clone(),
        descent_steps: 0,
        walk_steps: 0,
        minima: usize::from(first.stop.is_minimum()),
        walks: 0,
        escapes: 0,
        navigation: false,
        navigation_cells: 0,
    };
    let solved = match (first.stop, options.escape) {
        (Stop::Goal, _) => Ok(()),
        (Stop::StepLimit, _) => Err("step limit"),
        (_, Escape::None) => Err("local minimum"),
        (_, Escape::NavigationFunction { cells_per_axis }) => {
            report.navigation = true;
            let grid = NavigationGrid::new(problem, cells_per_axis)?;
            work.checks += grid.checks();
            report.navigation_cells = grid.reached_cells();
            let x = path.last().cloned().unwrap_or_else(|| problem.start().to_vec());
            match grid.route(problem, &x, &mut work.checks) {
                Some(route) => {
                    report.escapes += 1;
                    path.extend(route.into_iter().skip(1));
                    Ok(())
                }
                None => Err("the navigation function does not reach the goal"),
            }
        }
        (_, Escape::RandomWalk(w)) => {
            walk_out(&mut work, &mut path, &mut report, first.potential, w)?
        }
    };
    report.descent_steps = work.descent_steps;
    report.walk_steps = work.walk_steps;
    let mut plan = Plan::unsolved("");
    plan.checks = work.checks;
    plan.samples = report.walks;
    Ok(match solved {
        Ok(()) => {
            plan.raw_length = path_length(&path);
            if options.simplify {
                let mut rng = Rng::seed_from_u64(options.seed ^ SHORTCUT_STREAM);
                path = simplify(problem, path, &mut rng, &mut plan.checks);
            }
            plan.checked(problem, path)
        }
        Err(reason) => {
            plan.reason = reason;
            plan
        }
    })
    .map(|plan| (plan, report))
}

/// Random walks from the minimum at the end of `path` (of potential `potential`) until a
/// descent reaches the goal; `Ok(Err(reason))` when the walks or steps run out.
fn walk_out<V: StateValidity + ObstacleDistance>(
    work: &mut Descender<'_, V>,
    path: &mut Vec<Vec<f64>>,
    report: &mut PotentialReport,
    potential: f64,
    w: RandomWalk,
) -> Result<std::result::Result<(), &'static str>> {
    let mut rng = Rng::seed_from_u64(work.options.seed);
    let (mut base, mut base_potential) = (path.len(), potential);
    let mut length = w.first_length as f64;
    while report.walks < w.walks {
        report.walks += 1;
        work.walk(path, length as usize, w.step, &mut rng);
        let descent = work.descend(path)?;
        match descent.stop {
            Stop::Goal => {
                report.escapes += 1;
                return Ok(Ok(()));
            }
            Stop::StepLimit => return Ok(Err("step limit")),
            _ => {}
        }
        report.minima += 1;
        let (Some(here), Some(minimum)) = (path.last(), path.get(base - 1)) else {
            return Ok(Err("local minimum"));
        };
        let lower = descent.potential < base_potential - 1e-9 * base_potential.abs().max(1.0);
        if lower && distance(here, minimum) > 2.0 * work.options.step {
            report.escapes += 1;
            (base, base_potential) = (path.len(), descent.potential);
            length = w.first_length as f64;
        } else {
            path.truncate(base);
            length = (length * w.growth).min(work.options.max_steps as f64);
        }
    }
    Ok(Err("the random walks ran out"))
}

#[cfg(test)]
mod tests;
