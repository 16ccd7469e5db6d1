//! Numerical inverse kinematics: find `q` within the joint limits whose frame pose matches a
//! target, for any [`Model`] (trees, prismatic joints, floating bases), by iterating on the
//! frame's world-aligned Jacobian (lecture 5 of the notes).
//!
//! The task error is world-aligned, linear first: `e = [p* − p ; log(R* Rᵀ)]` (m, rad), with
//! `p`, `R` the frame's current position and orientation in the world and `p*`, `R*` the
//! target's. An [`IkOptions::mask`] keeps any subset of its six axes (position only, position and
//! yaw, …) and [`IkOptions::tolerance`] bounds each kept axis. Each attempt iterates
//!
//! ```text
//! dq = J_m⁺ e + N z,   q ← q ⊕ dq,   q ← limits(q)
//! ```
//!
//! with the step `J_m⁺ e` from one of three [`IkMethod`]s, a secondary objective `z` projected
//! onto the task's null space `N` ([`NullSpace`]), and `limits` wrapping revolute angles by 2π or
//! clamping into the limits. An attempt that stalls is restarted from a random configuration
//! within the limits, up to an attempt or time budget; [`Search`] says whether to stop at the first
//! solution, collect distinct ones, or return the one nearest the seed.
//!
//! ```
//! use linkwork_description::{robots, urdf::UrdfOptions};
//! use linkwork_kinematics::{Data, forward_kinematics, frame_pose, ik::{IkOptions, IkSolver}};
//!
//! let model = robots::load("ur5", &UrdfOptions::default())?.model;
//! let tool = model.link_frame("tool")?;
//! let mut data = Data::new(&model);
//! forward_kinematics(&model, &mut data, &[0.3, -1.2, 1.4, -0.9, 1.1, 0.2]);
//! let target = frame_pose(&model, &data, tool);
//!
//! let mut solver = IkSolver::new(&model, IkOptions::default())?;
//! let report = solver.solve(&model, tool, &target, &model.neutral())?;
//! assert!(report.converged && report.position_error < 1e-9 && report.orientation_error < 1e-9);
//! assert!(model.within_limits(solver.solution()));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod qp;
mod step;

use std::time::{Duration, Instant};

use linkwork_description::{JointKind, Model};
use linkwork_geometry::random::Rng;
use linkwork_geometry::{Pose, so3};
use nalgebra::{Matrix6xX, Vector6};

use crate::configuration::{difference, integrate};
use crate::data::Data;
use crate::error::{Error, Result, ensure_finite};
use crate::fk::{forward_kinematics, frame_pose};
use crate::hessian::{frame_jacobian_hessian, manipulability_gradient};
use crate::jacobian::{Reference, frame_jacobian_from_placements};
use step::{Damped, Pseudo};

/// How each iteration turns the task error into a joint step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IkMethod {
    /// Newton-Raphson with the SVD-truncated pseudo-inverse, `dq = J⁺ e` (singular values below
    /// 1e-8·σ_max dropped); fast near a solution, erratic near singularities.
    NewtonRaphson,
    /// Levenberg-Marquardt / damped least squares with Sugihara-style adaptive damping,
    /// `dq = J_mᵀ (J_m J_mᵀ + λ I)⁻¹ e` with `λ = c · ½‖e‖² + λ̄` ([`IkOptions::error_damping`],
    /// [`IkOptions::damping`]): damped far from the target, Gauss-Newton close to it. Joints whose
    /// step would cross a limit are stopped at it and the task re-solved by the others. The
    /// default.
    LevenbergMarquardt,
    /// The damped least-squares step as a QP with the joint limits as inequality constraints
    /// (clarabel); exact at the limits, slower, and allocating.
    Qp,
}

/// A secondary objective pursued in the task's null space (redundant robots or masked tasks).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NullSpace {
    /// None.
    None,
    /// Move towards the middle of each joint's range, `z_k = −gain · (q_k − mid_k) / range_k²`
    /// (bounded revolute and prismatic coordinates only).
    JointLimits {
        /// Step gain (dimensionless, 0.1 is gentle).
        gain: f64,
    },
    /// Stay near the seed configuration, `z = gain · (seed ⊖ q)`.
    NearSeed {
        /// Step gain (dimensionless, in (0, 1]).
        gain: f64,
    },
    /// Climb Yoshikawa's manipulability of the kept task rows, `z = gain · ∇w`
    /// (see [`crate::hessian::manipulability_gradient`]).
    Manipulability {
        /// Step gain (rad per unit of manipulability gradient).
        gain: f64,
    },
}

/// When to stop restarting and which solution to return.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Search {
    /// Stop at the first converged attempt (the seed's own, when it converges).
    First,
    /// Use the whole budget and return the solution nearest to the seed (continuity mode: the
    /// smallest `‖seed ⊖ q‖`).
    Nearest,
    /// Collect up to this many distinct solutions within the budget; the first is returned.
    All {
        /// Stop once this many distinct solutions are found.
        max_solutions: usize,
    },
}

/// Settings of an [`IkSolver`]. `IkOptions::default()` suits 6- and 7-DoF arms: full pose,
/// 1e-10 m and rad per axis, Levenberg-Marquardt with `λ = 0.03 · ½‖e‖² + 1e-10`, attempts
/// abandoned after 4 iterations without halving the error, 100 iterations per attempt and 100
/// attempts. These values were tuned on 10,000 random targets each for the Panda, UR5, PUMA 560,
/// LWR4, PA10 and Stanford arms (`docs/benchmarks.md`): Sugihara's full weight (`c = 1`) needs
/// about twice the iterations, and a damping floor above 1e-8 stalls on targets near a wrist
/// singularity before reaching 1e-10.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkOptions {
    /// The step rule.
    pub method: IkMethod,
    /// Task axes kept, world-aligned `[x, y, z, rx, ry, rz]`; at least one.
    pub mask: [bool; 6],
    /// Largest error accepted per kept axis (m for the first three, rad for the last three). The
    /// position tolerances are per metre of the chain's reach when it reaches farther than 1 m
    /// (the rounding of a long chain's forward kinematics grows with its length).
    pub tolerance: [f64; 6],
    /// Iterations per attempt (≥ 1).
    pub max_iterations: usize,
    /// An attempt is abandoned (and restarted) after this many iterations without halving its
    /// error: a local minimum or a joint limit in the way (≥ 1).
    pub stall_iterations: usize,
    /// Attempts in all: the seed, then random restarts (≥ 1).
    pub max_attempts: usize,
    /// Wall-clock budget for one [`IkSolver::solve`], checked before each restart.
    pub time_budget: Option<Duration>,
    /// λ̄, the damping floor of [`IkMethod::LevenbergMarquardt`] and [`IkMethod::Qp`] (m², ≥ 0).
    pub damping: f64,
    /// The weight `c` of the error in the damping, `λ = c · ½‖e‖² + λ̄` (1 is Sugihara's rule,
    /// 0 a constant damping; ≥ 0).
    pub error_damping: f64,
    /// Largest change of one coordinate in one iteration (rad or m, > 0).
    pub max_step: f64,
    /// Keep every iterate within the joint limits (a solution outside them is never reported as
    /// converged). With `false` the limits only bound the random restarts.
    pub respect_limits: bool,
    /// The secondary objective.
    pub null_space: NullSpace,
    /// When to stop and what to return.
    pub search: Search,
    /// Two solutions are distinct when `‖q₁ ⊖ q₀‖∞` exceeds this (rad or m).
    pub distinct_tolerance: f64,
    /// Seed of the random restarts (runs are reproducible).
    pub random_seed: u64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            method: IkMethod::LevenbergMarquardt,
            mask: [true; 6],
            tolerance: [1e-10; 6],
            max_iterations: 100,
            max_attempts: 100,
            stall_iterations: 4,
            time_budget: None,
            damping: 1e-10,
            error_damping: 0.03,
            max_step: 1.0,
            respect_limits: true,
            null_space: NullSpace::None,
            search: Search::First,
            distinct_tolerance: 1e-4,
            random_seed: 2026,
        }
    }
}

impl IkOptions {
    /// Position only (the three linear axes), other settings as `self`.
    pub fn position_only(mut self) -> Self {
        self.mask = [true, true, true, false, false, false];
        self
    }

    /// Checks every setting, naming the one that is wrong.
    pub fn validate(&self) -> Result<()> {
        let bad = |reason: String| Err(Error::InvalidOptions { reason });
        if !self.mask.iter().any(|&m| m) {
            return bad("the mask keeps no task axis".into());
        }
        for (k, t) in self.tolerance.iter().enumerate() {
            if !(t.is_finite() && *t > 0.0) {
                return bad(format!("tolerance[{k}] = {t} must be finite and positive"));
            }
        }
        if self.max_iterations == 0 || self.max_attempts == 0 || self.stall_iterations == 0 {
            return bad(
                "max_iterations, max_attempts and stall_iterations must be at least 1".into()
            );
        }
        if !(self.damping.is_finite() && self.damping >= 0.0) {
            return bad(format!("damping = {} must be finite and ≥ 0", self.damping));
        }
        if !(self.error_damping.is_finite() && self.error_damping >= 0.0) {
            return bad(format!("error_damping = {} must be finite and ≥ 0", self.error_damping));
        }
        if !(self.max_step.is_finite() && self.max_step > 0.0) {
            return bad(format!("max_step = {} must be finite and positive", self.max_step));
        }
        if !(self.distinct_tolerance.is_finite() && self.distinct_tolerance > 0.0) {
            return bad(format!(
                "distinct_tolerance = {} must be positive",
                self.distinct_tolerance
            ));
        }
        let gain = match self.null_space {
            NullSpace::None => 0.0,
            NullSpace::JointLimits { gain }
            | NullSpace::NearSeed { gain }
            | NullSpace::Manipulability { gain } => gain,
        };
        if !gain.is_finite() {
            return bad(format!("null-space gain = {gain} is not finite"));
        }
        if let Search::All { max_solutions: 0 } = self.search {
            return bad("Search::All needs max_solutions ≥ 1".into());
        }
        Ok(())
    }
}

/// What one [`IkSolver::solve`] found. The configuration is [`IkSolver::solution`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkReport {
    /// Every kept axis is within its tolerance (and the solution within the limits when
    /// [`IkOptions::respect_limits`]).
    pub converged: bool,
    /// Norm of the kept linear error axes at the returned configuration (m).
    pub position_error: f64,
    /// Norm of the kept angular error axes at the returned configuration (rad; the rotation
    /// angle between frame and target when all three are kept).
    pub orientation_error: f64,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Random restarts used (attempts − 1).
    pub restarts: usize,
    /// Distinct solutions found ([`IkSolver::solutions`]).
    pub solutions: usize,
}

/// Reusable workspace of numerical IK for one [`Model`]: build once, call
/// [`solve`](Self::solve) many times. Apart from [`IkMethod::Qp`] and a growing solution list, a
/// solve allocates nothing.
#[derive(Clone, Debug)]
pub struct IkSolver {
    options: IkOptions,
    data: Data,
    jacobian: Matrix6xX<f64>,
    j_free: Matrix6xX<f64>,
    fixed: Vec<Option<f64>>,
    z_free: Vec<f64>,
    hessian: Vec<Matrix6xX<f64>>,
    q: Vec<f64>,
    q_next: Vec<f64>,
    best: Vec<f64>,
    seed: Vec<f64>,
    solution: Vec<f64>,
    dq: Vec<f64>,
    z: Vec<f64>,
    scratch: Vec<f64>,
    bounds: Vec<(f64, f64)>,
    found: Vec<f64>,
    /// The position tolerances' scale for the current solve: the chain's reach (m) when above
    /// 1 m, so that a chain 1 000 m long is not asked for 1e-10 m where its rounding is 1e-10.
    length_scale: f64,
    rng: Rng,
}

/// The outcome of one attempt.
struct Attempt {
    converged: bool,
    iterations: usize,
    /// `½‖e‖²` over the kept axes at the attempt's final iterate (in `q`).
    cost: f64,
}

impl IkSolver {
    /// A solver for `model` with `options` (checked by [`IkOptions::validate`]).
    pub fn new(model: &Model, options: IkOptions) -> Result<Self> {
        options.validate()?;
        if model.nv() == 0 {
            return Err(Error::Unsupported {
                reason: format!(
                    "\"{}\" has no moving joints: inverse kinematics has nothing to solve for",
                    model.name()
                ),
            });
        }
        let (nq, nv) = (model.nq(), model.nv());
        let hessian = match options.null_space {
            NullSpace::Manipulability { .. } => vec![Matrix6xX::zeros(nv); nv],
            _ => Vec::new(),
        };
        let capacity = match options.search {
            Search::All { max_solutions } => max_solutions.min(64) * nq,
            _ => 8 * nq,
        };
        Ok(IkSolver {
            rng: Rng::seed_from_u64(options.random_seed),
            options,
            data: Data::new(model),
            jacobian: Matrix6xX::zeros(nv),
            j_free: Matrix6xX::zeros(nv),
            fixed: vec![None; nv],
            z_free: vec![0.0; nv],
            hessian,
            q: vec![0.0; nq],
            q_next: vec![0.0; nq],
            best: vec![0.0; nq],
            seed: vec![0.0; nq],
            solution: vec![0.0; nq],
            dq: vec![0.0; nv],
            z: vec![0.0; nv],
            scratch: vec![0.0; nv],
            bounds: vec![(0.0, 0.0); nv],
            found: Vec::with_capacity(capacity),
            length_scale: 1.0,
        })
    }

    /// The settings.
    pub fn options(&self) -> &IkOptions {
        &self.options
    }

    /// Solves for frame `frame` to reach `target` (`X_W,target`, the desired pose of the frame in
    /// the world), starting from `seed` (len nq). The returned configuration is
    /// [`solution`](Self::solution): the solution (per [`Search`]) if one converged, else the
    /// best iterate found, which the report's errors describe. The random restarts continue the
    /// solver's own random sequence, so repeated solves differ unless the solver is rebuilt.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a NaN or infinite target or seed entry; [`Error::Dimension`] for
    /// a seed whose length is not nq, or a `model` whose nq or nv differ from the solver's;
    /// [`Error::Index`] for a frame out of range; [`Error::Unsupported`] for a frame no joint
    /// moves; [`Error::Unreachable`] for a target farther (over the kept axes) from the chain's
    /// first joint than the chain's [`reach_bound`](crate::reachable::reach_bound).
    pub fn solve(
        &mut self,
        model: &Model,
        frame: usize,
        target: &Pose,
        seed: &[f64],
    ) -> Result<IkReport> {
        let dimension = |what: &str, expected: usize, found: usize| {
            Err(Error::Dimension { what: what.to_owned(), expected, found })
        };
        if model.nq() != self.q.len() {
            return dimension(
                "the model's q (the solver was built for another)",
                self.q.len(),
                model.nq(),
            );
        }
        if model.nv() != self.dq.len() {
            return dimension(
                "the model's v (the solver was built for another)",
                self.dq.len(),
                model.nv(),
            );
        }
        if seed.len() != self.q.len() {
            return dimension("seed", self.q.len(), seed.len());
        }
        if frame >= model.frames().len() {
            return Err(Error::Index { what: "frame", index: frame, len: model.frames().len() });
        }
        ensure_finite("seed", seed)?;
        ensure_finite("target translation", target.translation.as_slice())?;
        ensure_finite("target rotation", target.rotation.matrix().as_slice())?;
        if model.frame(frame).parent_joint == 0 {
            return Err(Error::Unsupported {
                reason: format!(
                    "frame \"{}\" is fixed to the world: no joint moves it",
                    model.frame(frame).name
                ),
            });
        }
        self.length_scale = self.check_reach(model, frame, target)?.max(1.0);
        let start = Instant::now();
        self.seed.copy_from_slice(seed);
        self.found.clear();
        let (mut iterations, mut attempts, mut best_cost) = (0, 0, f64::INFINITY);
        while attempts < self.options.max_attempts {
            if attempts == 0 {
                self.q.copy_from_slice(seed);
                if self.options.respect_limits {
                    project_into_limits(model, &mut self.q);
                }
            } else {
                if self.options.time_budget.is_some_and(|b| start.elapsed() >= b) {
                    break;
                }
                self.random_configuration(model);
            }
            // Mimic joints follow their leaders in every iterate, so in every solution.
            model.apply_mimics(&mut self.q);
            attempts += 1;
            let attempt = self.descend(model, frame, target);
            iterations += attempt.iterations;
            if attempt.converged {
                if self.record_solution(model) && self.done() {
                    break;
                }
            } else if attempt.cost < best_cost && self.found.is_empty() {
                best_cost = attempt.cost;
                self.best.copy_from_slice(&self.q);
            }
        }
        let solutions = self.found.len() / self.q.len().max(1);
        if solutions > 0 {
            self.choose_solution(model);
        } else {
            self.solution.copy_from_slice(&self.best);
        }
        let (position_error, orientation_error) = self.errors_at_solution(model, frame, target);
        Ok(IkReport {
            converged: solutions > 0,
            position_error,
            orientation_error,
            iterations,
            restarts: attempts - 1,
            solutions,
        })
    }

    /// [`Error::Unreachable`] when the target's position (over the kept axes) is farther from
    /// the chain's first joint than the chain can reach.
    /// Returns the reach bound's radius (m; 1 when the chain has no bound).
    fn check_reach(&self, model: &Model, frame: usize, target: &Pose) -> Result<f64> {
        let Some(bound) = crate::reachable::reach_bound(model, frame) else { return Ok(1.0) };
        let d = target.translation - bound.centre;
        let kept: f64 = (0..3).filter(|&k| self.options.mask[k]).map(|k| d[k] * d[k]).sum();
        let distance = kept.sqrt();
        // A margin for rounding: a target exactly at full stretch stays reachable.
        if distance > bound.radius * (1.0 + 1e-9) + 1e-9 {
            return Err(Error::Unreachable {
                reason: format!(
                    "the target is {} m from the first joint of frame \"{}\"'s chain, which reaches at most {} m",
                    crate::error::metres(distance),
                    model.frame(frame).name,
                    crate::error::metres(bound.radius)
                ),
            });
        }
        Ok(bound.radius)
    }

    /// Every kept axis within its tolerance: [`IkOptions::tolerance`], the position axes' times
    /// the chain's length scale (its reach when above 1 m).
    fn within_tolerance(&self, e: &Vector6<f64>) -> bool {
        let t = &self.options.tolerance;
        (0..6).all(|k| e[k].abs() <= if k < 3 { t[k] * self.length_scale } else { t[k] })
    }

    /// The configuration of the last [`solve`](Self::solve) (len nq).
    pub fn solution(&self) -> &[f64] {
        &self.solution
    }

    /// The distinct solutions of the last [`solve`](Self::solve), in the order found (each len
    /// nq).
    pub fn solutions(&self) -> impl Iterator<Item = &[f64]> {
        self.found.chunks_exact(self.q.len().max(1))
    }

    fn done(&self) -> bool {
        match self.options.search {
            Search::First => true,
            Search::Nearest => false,
            Search::All { max_solutions } => self.found.len() >= max_solutions * self.q.len(),
        }
    }

    /// Iterates from `self.q` until converged, stalled or out of iterations.
    fn descend(&mut self, model: &Model, frame: usize, target: &Pose) -> Attempt {
        let o = self.options;
        let mask = o.mask;
        let mut best_cost = f64::INFINITY;
        let mut since_best = 0;
        for it in 0..o.max_iterations {
            forward_kinematics(model, &mut self.data, &self.q);
            let e = task_error(&frame_pose(model, &self.data, frame), target, &mask);
            let cost = 0.5 * e.norm_squared();
            if self.within_tolerance(&e) {
                return Attempt { converged: true, iterations: it, cost };
            }
            // Stalled: no halving of the error in many iterations (a local minimum or a limit).
            if cost < 0.25 * best_cost {
                best_cost = cost;
                since_best = 0;
            } else {
                since_best += 1;
                if since_best > o.stall_iterations {
                    return Attempt { converged: false, iterations: it, cost };
                }
            }
            frame_jacobian_from_placements(
                model,
                &self.data,
                frame,
                Reference::LocalWorldAligned,
                &mut self.jacobian,
            );
            step::fold_mimic_columns(model, &mut self.jacobian);
            self.secondary_step(model, frame);
            // The secondary step fades with the error, so that moving along the null space (which
            // leaves the task only to first order) does not keep the error from converging.
            let fade = (e.norm() / NULL_SPACE_FADE).min(1.0);
            if fade < 1.0 {
                self.z.iter_mut().for_each(|z| *z *= fade);
            }
            if o.method == IkMethod::Qp {
                self.qp_bounds(model);
            }
            let lambda = o.error_damping * cost + o.damping;
            if o.method == IkMethod::Qp {
                let j = &self.jacobian;
                if !qp::qp_step(j, &mask, &e, lambda, &self.z, &self.bounds, &mut self.dq) {
                    return Attempt { converged: false, iterations: it, cost };
                }
            } else {
                if !least_squares_step(&o, &self.jacobian, &e, lambda, &self.z, &mut self.dq) {
                    return Attempt { converged: false, iterations: it, cost };
                }
                if o.respect_limits {
                    self.respect_limits_in_step(model, &e, lambda);
                }
            }
            step::limit_step(&mut self.dq, o.max_step);
            integrate(model, &self.q, &self.dq, &mut self.q_next);
            if o.respect_limits {
                project_into_limits(model, &mut self.q_next);
            }
            model.apply_mimics(&mut self.q_next);
            core::mem::swap(&mut self.q, &mut self.q_next);
        }
        forward_kinematics(model, &mut self.data, &self.q);
        let e = task_error(&frame_pose(model, &self.data, frame), target, &mask);
        let converged = self.within_tolerance(&e);
        Attempt { converged, iterations: o.max_iterations, cost: 0.5 * e.norm_squared() }
    }

    /// Joint clamping inside the step: a coordinate whose step would cross its limit moves only
    /// up to the limit, and the rest of the task is solved again by the other joints (twice at
    /// most). Without it the clamp after the step throws away the progress of redundant arms.
    fn respect_limits_in_step(&mut self, model: &Model, e: &Vector6<f64>, lambda: f64) {
        let (lo, hi) = (model.lower_limits(), model.upper_limits());
        self.fixed.fill(None);
        for _pass in 0..2 {
            let mut newly_fixed = false;
            for j in model.joints() {
                let (i, k) = (j.idx_q, j.idx_v);
                let bounded = match j.kind {
                    // An angle with a full turn of range is wrapped instead.
                    JointKind::Revolute(_) => hi[i] - lo[i] < core::f64::consts::TAU,
                    JointKind::Prismatic(_) => true,
                    _ => false,
                };
                if !bounded || self.fixed[k].is_some() {
                    continue;
                }
                let reached = self.q[i] + self.dq[k];
                if reached > hi[i] || reached < lo[i] {
                    self.fixed[k] = Some(reached.clamp(lo[i], hi[i]) - self.q[i]);
                    newly_fixed = true;
                }
            }
            if !newly_fixed {
                return;
            }
            // The remaining error after the fixed joints' moves, for the free columns.
            let mut rest = *e;
            self.j_free.copy_from(&self.jacobian);
            for (k, f) in self.fixed.iter().enumerate() {
                if let Some(d) = f {
                    rest -= self.jacobian.column(k) * *d;
                    self.j_free.column_mut(k).fill(0.0);
                    self.z_free[k] = 0.0;
                } else {
                    self.z_free[k] = self.z[k];
                }
            }
            for r in 0..6 {
                if !self.options.mask[r] {
                    rest[r] = 0.0;
                }
            }
            let o = self.options;
            if !least_squares_step(&o, &self.j_free, &rest, lambda, &self.z_free, &mut self.dq) {
                return;
            }
            for (k, f) in self.fixed.iter().enumerate() {
                if let Some(d) = f {
                    self.dq[k] = *d;
                }
            }
        }
    }

    /// The secondary objective's step `z` (len nv) at `self.q`, from the placements and Jacobian
    /// of the current iteration.
    fn secondary_step(&mut self, model: &Model, frame: usize) {
        match self.options.null_space {
            NullSpace::None => {}
            NullSpace::JointLimits { gain } => {
                self.z.fill(0.0);
                let (lo, hi) = (model.lower_limits(), model.upper_limits());
                for j in model.joints() {
                    if let JointKind::Revolute(_) | JointKind::Prismatic(_) = j.kind {
                        let (l, h) = (lo[j.idx_q], hi[j.idx_q]);
                        if l.is_finite() && h.is_finite() && h > l {
                            let range = h - l;
                            self.z[j.idx_v] =
                                -gain * (self.q[j.idx_q] - 0.5 * (l + h)) / (range * range);
                        }
                    }
                }
            }
            NullSpace::NearSeed { gain } => {
                difference(model, &self.q, &self.seed, &mut self.z);
                self.z.iter_mut().for_each(|z| *z *= gain);
            }
            NullSpace::Manipulability { gain } => {
                frame_jacobian_hessian(model, &self.data, frame, &self.jacobian, &mut self.hessian);
                manipulability_gradient(
                    &self.jacobian,
                    &self.hessian,
                    self.options.mask,
                    &mut self.z,
                );
                self.z.iter_mut().for_each(|z| *z *= gain);
            }
        }
    }

    /// Step bounds of the QP: the distance to each limit, capped by `max_step`.
    fn qp_bounds(&mut self, model: &Model) {
        let m = self.options.max_step;
        self.bounds.fill((-m, m));
        if !self.options.respect_limits {
            return;
        }
        let (lo, hi) = (model.lower_limits(), model.upper_limits());
        for j in model.joints() {
            if let JointKind::Revolute(_) | JointKind::Prismatic(_) = j.kind {
                let q = self.q[j.idx_q];
                let l = (lo[j.idx_q] - q).clamp(-m, 0.0);
                let h = (hi[j.idx_q] - q).clamp(0.0, m);
                self.bounds[j.idx_v] = (l, h);
            }
        }
    }

    /// A uniformly random configuration within the limits into `self.q`.
    fn random_configuration(&mut self, model: &Model) {
        let (lo, hi) = (model.lower_limits(), model.upper_limits());
        for j in model.joints() {
            let r = j.idx_q..j.idx_q + j.nq();
            j.kind.random(&lo[r.clone()], &hi[r.clone()], &mut self.rng, &mut self.q[r]);
        }
    }

    /// Adds `self.q` to the solutions if it differs from each one found; `true` if added.
    fn record_solution(&mut self, model: &Model) -> bool {
        let nq = self.q.len();
        let tol = self.options.distinct_tolerance;
        for k in 0..self.found.len() / nq.max(1) {
            difference(model, &self.found[k * nq..(k + 1) * nq], &self.q, &mut self.scratch);
            if self.scratch.iter().all(|d| d.abs() <= tol) {
                return false;
            }
        }
        self.found.extend_from_slice(&self.q);
        true
    }

    /// Copies the solution to return per [`Search`] into `self.solution`.
    fn choose_solution(&mut self, model: &Model) {
        let nq = self.q.len();
        let mut pick = 0;
        if self.options.search == Search::Nearest {
            let mut nearest = f64::INFINITY;
            for k in 0..self.found.len() / nq.max(1) {
                difference(model, &self.seed, &self.found[k * nq..(k + 1) * nq], &mut self.scratch);
                let d = self.scratch.iter().map(|d| d * d).sum::<f64>();
                if d < nearest {
                    nearest = d;
                    pick = k;
                }
            }
        }
        self.solution.copy_from_slice(&self.found[pick * nq..(pick + 1) * nq]);
    }

    fn errors_at_solution(&mut self, model: &Model, frame: usize, target: &Pose) -> (f64, f64) {
        forward_kinematics(model, &mut self.data, &self.solution);
        let e = task_error(&frame_pose(model, &self.data, frame), target, &self.options.mask);
        (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm())
    }
}

/// Task error (m, rad) below which the secondary step is scaled down in proportion.
const NULL_SPACE_FADE: f64 = 1e-2;
/// Relative singular-value cut-off of the Newton-Raphson pseudo-inverse.
const PINV_TOLERANCE: f64 = 1e-8;

/// The Newton-Raphson or damped least-squares step for the error `e` into `dq`, with the
/// secondary step `z` in the null space; `false` if the damped system is not positive definite.
fn least_squares_step(
    o: &IkOptions,
    j: &Matrix6xX<f64>,
    e: &Vector6<f64>,
    lambda: f64,
    z: &[f64],
    dq: &mut [f64],
) -> bool {
    let gram = step::task_gram(j, &o.mask);
    let has_z = !matches!(o.null_space, NullSpace::None);
    if o.method == IkMethod::NewtonRaphson {
        let p = Pseudo::new(&gram, PINV_TOLERANCE);
        step::jt_mul(j, &p.solve(e), dq);
        if has_z {
            step::add_null_space(j, &o.mask, z, |b| p.solve(b), dq);
        }
    } else {
        let Some(d) = Damped::new(&gram, &o.mask, lambda) else { return false };
        step::jt_mul(j, &d.solve(e), dq);
        if has_z {
            step::add_null_space(j, &o.mask, z, |b| d.solve(b), dq);
        }
    }
    true
}

/// `e = [p* − p ; log(R* Rᵀ)]` (world axes, m and rad) with masked-out axes set to zero.
pub fn task_error(x_wf: &Pose, target: &Pose, mask: &[bool; 6]) -> Vector6<f64> {
    let dp = target.translation - x_wf.translation;
    let dr = so3::log(&(target.rotation * x_wf.rotation.inverse()));
    let mut e = Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
    for k in 0..6 {
        if !mask[k] {
            e[k] = 0.0;
        }
    }
    e
}

/// Brings the revolute and prismatic coordinates of `q` (len nq) into the limits: a revolute
/// angle outside its range is first shifted by a multiple of 2π when that lands inside (the same
/// pose), otherwise it is clamped to the nearer limit.
pub fn project_into_limits(model: &Model, q: &mut [f64]) {
    use core::f64::consts::TAU;
    let (lo, hi) = (model.lower_limits(), model.upper_limits());
    for j in model.joints() {
        let i = j.idx_q;
        if !matches!(j.kind, JointKind::Revolute(_) | JointKind::Prismatic(_)) {
            continue;
        }
        let (l, h) = (lo[i], hi[i]);
        match j.kind {
            JointKind::Revolute(_) if q[i] < l || q[i] > h => {
                let shifted = if q[i] < l {
                    q[i] + TAU * ((l - q[i]) / TAU).ceil()
                } else {
                    q[i] - TAU * ((q[i] - h) / TAU).ceil()
                };
                q[i] = if shifted >= l && shifted <= h { shifted } else { q[i].clamp(l, h) };
            }
            JointKind::Prismatic(_) => q[i] = q[i].clamp(l, h),
            _ => {}
        }
    }
}
