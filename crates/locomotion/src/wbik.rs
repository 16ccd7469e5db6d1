//! Whole-body inverse kinematics for a legged robot on a free-flyer root (lecture 8, "Walking
//! Pattern": the pattern's centre of mass and feet become joint angles): the centre of mass,
//! both soles and the torso's orientation as tasks — hard constraints or weighted objectives —
//! solved as a QP with the joint limits as bounds (clarabel), warm-started from the last
//! configuration.
//!
//! Each Gauss–Newton iteration linearises the tasks at `q` and solves
//!
//! `min ½ Σ_soft wᵢ ‖Jᵢ δ − eᵢ‖² + ½ λ ‖δ‖²  s.t.  J_h δ = e_h (hard tasks),  q_lo − q ≤ δ ≤ q_hi − q`
//!
//! for the step `δ` (len nv; a free flyer's part is its body-frame twist, as
//! [`integrate`](linkwork_kinematics::integrate) applies it), with `e` the task errors: a sole's
//! `[p* − p; log(R* Rᵀ)]` (world axes; the Jacobian is the sole's, at its origin, in world
//! axes), the centre of mass's `c* − c`, the torso's `log(R* Rᵀ)`. The QP keeps its sparsity
//! pattern from call to call, so clarabel's workspace — its symbolic factorisation, every
//! buffer — is built once and only refilled (`update_P`, `update_q`, `update_A`, `update_b`).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
    SupportedConeT, ZeroConeT,
};
use linkwork_description::{Model, RootJoint};
use linkwork_geometry::nalgebra::{DMatrix, DVector, Matrix3xX, Matrix6xX, Rotation3, Vector3};
use linkwork_geometry::{Pose, so3};
use linkwork_kinematics::jacobian::{Reference, compute_joint_jacobians, frame_jacobian};

use crate::error::{Error, Result, check_finite, check_positive};

/// How a task enters the QP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Priority {
    /// An equality constraint: met exactly whenever it can be.
    Hard,
    /// A weighted objective (weight above 0; per m² or rad² of error).
    Weight(f64),
}

/// The tasks' priorities and the solver's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WholeBodyOptions {
    /// Both soles (6 rows each).
    pub feet: Priority,
    /// The centre of mass (3 rows).
    pub com: Priority,
    /// The torso's orientation (3 rows).
    pub torso: Priority,
    /// Damping `λ` of the step, per rad² (keeps the QP strictly convex).
    pub damping: f64,
    /// Gauss–Newton iterations per solve, at most.
    pub max_iterations: usize,
    /// Largest change of one coordinate per iteration (rad or m; the free flyer's twist
    /// included): a trust region that keeps each step where the linearisation holds.
    pub max_step: f64,
    /// Largest task error (m or rad) at which a solve stops early.
    pub tolerance: f64,
}

impl Default for WholeBodyOptions {
    /// Feet hard; the centre of mass weighted 1, the torso 0.1; `λ` = 10⁻⁸; 4 iterations of at
    /// most 0.1 rad or m per coordinate; 10⁻⁹.
    fn default() -> Self {
        WholeBodyOptions {
            feet: Priority::Hard,
            com: Priority::Weight(1.0),
            torso: Priority::Weight(0.1),
            damping: 1e-8,
            max_iterations: 4,
            max_step: 0.1,
            tolerance: 1e-9,
        }
    }
}

/// Where the tasks should be, in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WholeBodyTargets {
    /// `p_W_com`: the centre of mass, m.
    pub com: Vector3<f64>,
    /// `X_W_sole` of the left and the right sole.
    pub feet: [Pose; 2],
    /// `R_W_torso`: the torso's orientation.
    pub torso: Rotation3<f64>,
}

/// What a solve reached: the largest remaining errors and the iterations it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WholeBodyReport {
    /// Gauss–Newton iterations (QP solves).
    pub iterations: usize,
    /// Largest remaining sole error: position (m) and orientation (rad).
    pub feet: [f64; 2],
    /// Remaining centre-of-mass error, m.
    pub com: f64,
    /// Remaining torso orientation error, rad.
    pub torso: f64,
}

impl WholeBodyReport {
    /// The largest of the errors (m or rad).
    pub fn max_error(&self) -> f64 {
        self.feet[0].max(self.feet[1]).max(self.com).max(self.torso)
    }
}

/// The workspace of the whole-body IK of one model: kinematic and dynamic buffers, the QP's
/// matrices and clarabel's solver, all sized once.
pub struct WholeBodyIk {
    options: WholeBodyOptions,
    /// Frames of the left sole, the right sole and the torso.
    frames: [usize; 3],
    kinematics: linkwork_kinematics::Data,
    dynamics: linkwork_dynamics::Data,
    jacobian: Matrix6xX<f64>,
    /// The task rows (18 × nv) and their errors, in the order left sole, right sole, centre of
    /// mass, torso; `hard[r]` for rows that are constraints, `weight[r]` for the others.
    rows: DMatrix<f64>,
    errors: DVector<f64>,
    weight: Vec<f64>,
    hard: Vec<usize>,
    /// Per velocity coordinate, the position coordinate whose limits bound it, if any.
    limited: Vec<Option<usize>>,
    p_values: Vec<f64>,
    q_values: Vec<f64>,
    a_values: Vec<f64>,
    b_values: Vec<f64>,
    a_shape: (Vec<usize>, Vec<usize>),
    solver: Option<DefaultSolver<f64>>,
    step: Vec<f64>,
    next: Vec<f64>,
}

impl core::fmt::Debug for WholeBodyIk {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("WholeBodyIk")
            .field("options", &self.options)
            .field("frames", &self.frames)
            .finish_non_exhaustive()
    }
}

/// Task rows: two soles of 6, the centre of mass 3, the torso 3.
const ROWS: usize = 18;

impl WholeBodyIk {
    /// The workspace for `model` (with a free-flyer root) with the soles at frames `l_sole` and
    /// `r_sole` and the torso at frame `torso`.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the model for a root that is not a free flyer, a frame that
    /// does not exist, or options out of range (a weight or the damping not above 0, no
    /// iterations, a tolerance not above 0).
    pub fn new(
        model: &Model,
        l_sole: &str,
        r_sole: &str,
        torso: &str,
        options: WholeBodyOptions,
    ) -> Result<Self> {
        if model.root() != RootJoint::FreeFlyer {
            return Err(Error::Invalid {
                what: "model".into(),
                reason: format!("{} needs a free-flyer root for whole-body IK", model.name()),
            });
        }
        let frame = |name: &str| {
            model.frame_index(name).map_err(|e| Error::Invalid {
                what: "frame".into(),
                reason: format!("{name}: {e}"),
            })
        };
        let frames = [frame(l_sole)?, frame(r_sole)?, frame(torso)?];
        for (what, p) in [("feet", options.feet), ("com", options.com), ("torso", options.torso)] {
            if let Priority::Weight(w) = p {
                check_positive(&format!("{what} weight"), w)?;
            }
        }
        check_positive("damping", options.damping)?;
        check_positive("tolerance", options.tolerance)?;
        check_positive("max_step", options.max_step)?;
        if options.max_iterations == 0 {
            return Err(Error::Invalid {
                what: "max_iterations".into(),
                reason: "at least one iteration is needed".into(),
            });
        }
        let nv = model.nv();
        let mut weight = vec![0.0; ROWS];
        let mut hard = Vec::new();
        for (range, p) in [(0..12, options.feet), (12..15, options.com), (15..18, options.torso)] {
            for r in range {
                match p {
                    Priority::Hard => hard.push(r),
                    Priority::Weight(w) => weight[r] = w,
                }
            }
        }
        let mut limited = vec![None; nv];
        for j in model.joints().iter().skip(1) {
            if j.nq() == 1 && j.nv() == 1 {
                let (lo, hi) = (model.lower_limits()[j.idx_q], model.upper_limits()[j.idx_q]);
                if lo.is_finite() && hi.is_finite() {
                    limited[j.idx_v] = Some(j.idx_q);
                }
            }
        }
        // A: the hard rows (dense over every column), then δ ≤ upper and −δ ≤ −lower, the
        // trust region cut by the joint limits.
        let h = hard.len();
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        for c in 0..nv {
            rowval.extend(0..h);
            rowval.extend([h + c, h + nv + c]);
            colptr.push(rowval.len());
        }
        let a_values = vec![0.0; rowval.len()];
        Ok(WholeBodyIk {
            options,
            frames,
            kinematics: linkwork_kinematics::Data::new(model),
            dynamics: linkwork_dynamics::Data::new(model),
            jacobian: Matrix6xX::zeros(nv),
            rows: DMatrix::zeros(ROWS, nv),
            errors: DVector::zeros(ROWS),
            weight,
            hard,
            limited,
            p_values: vec![0.0; nv * (nv + 1) / 2],
            q_values: vec![0.0; nv],
            a_values,
            b_values: vec![0.0; h + 2 * nv],
            a_shape: (colptr, rowval),
            solver: None,
            step: vec![0.0; nv],
            next: vec![0.0; model.nq()],
        })
    }

    /// The options.
    pub fn options(&self) -> &WholeBodyOptions {
        &self.options
    }

    /// Moves `q` (len nq; its free-flyer part included) towards `targets`: up to
    /// [`max_iterations`](WholeBodyOptions::max_iterations) QP steps, stopping once every error
    /// is within the tolerance. Allocates nothing after the first call but what clarabel's
    /// solve does inside its reused workspace.
    ///
    /// # Errors
    /// [`Error::NotFinite`] naming a target or `q` entry that is not finite; [`Error::Unsolved`]
    /// when clarabel cannot solve a step (hard tasks out of reach within the joint limits),
    /// with its status; `q` then holds the last configuration reached.
    ///
    /// # Panics
    /// If `q` does not have len nq (a caller bug).
    pub fn solve(
        &mut self,
        model: &Model,
        q: &mut [f64],
        targets: &WholeBodyTargets,
    ) -> Result<WholeBodyReport> {
        assert_eq!(q.len(), model.nq(), "q must have len nq = {}", model.nq());
        check_finite("q", q)?;
        check_finite("targets.com", targets.com.as_slice())?;
        for (what, f) in ["targets.feet[0]", "targets.feet[1]"].iter().zip(&targets.feet) {
            check_finite(what, f.translation.as_slice())?;
            check_finite(what, f.rotation.matrix().as_slice())?;
        }
        check_finite("targets.torso", targets.torso.matrix().as_slice())?;
        let mut report = self.linearise(model, q, targets)?;
        let mut iterations = 0;
        while iterations < self.options.max_iterations
            && report.max_error() > self.options.tolerance
        {
            self.qp_step(model, q)?;
            iterations += 1;
            linkwork_kinematics::integrate(model, q, &self.step, &mut self.next);
            q.copy_from_slice(&self.next);
            report = self.linearise(model, q, targets)?;
        }
        report.iterations = iterations;
        Ok(report)
    }

    /// The task rows and errors at `q`, and the errors' sizes.
    fn linearise(
        &mut self,
        model: &Model,
        q: &[f64],
        targets: &WholeBodyTargets,
    ) -> Result<WholeBodyReport> {
        compute_joint_jacobians(model, &mut self.kinematics, q);
        let mut report = WholeBodyReport { iterations: 0, feet: [0.0; 2], com: 0.0, torso: 0.0 };
        for (k, target) in targets.feet.iter().enumerate() {
            let x = self.frame_pose(model, self.frames[k]);
            frame_jacobian(
                model,
                &self.kinematics,
                self.frames[k],
                Reference::LocalWorldAligned,
                &mut self.jacobian,
            );
            self.rows.rows_mut(6 * k, 6).copy_from(&self.jacobian);
            let dp = target.translation - x.translation;
            let dr = so3::log(&(target.rotation * x.rotation.inverse()));
            self.errors.rows_mut(6 * k, 3).copy_from(&dp);
            self.errors.rows_mut(6 * k + 3, 3).copy_from(&dr);
            report.feet[0] = report.feet[0].max(dp.norm());
            report.feet[1] = report.feet[1].max(dr.norm());
        }
        let x = self.frame_pose(model, self.frames[2]);
        frame_jacobian(
            model,
            &self.kinematics,
            self.frames[2],
            Reference::LocalWorldAligned,
            &mut self.jacobian,
        );
        self.rows.rows_mut(15, 3).copy_from(&self.jacobian.rows(3, 3));
        let dr = so3::log(&(targets.torso * x.rotation.inverse()));
        self.errors.rows_mut(15, 3).copy_from(&dr);
        report.torso = dr.norm();
        let j_com: &Matrix3xX<f64> =
            linkwork_dynamics::center_of_mass_jacobian(model, &mut self.dynamics, q)
                .map_err(|e| Error::Invalid { what: "q".into(), reason: e.to_string() })?;
        self.rows.rows_mut(12, 3).copy_from(j_com);
        let dc = targets.com - self.dynamics.com;
        self.errors.rows_mut(12, 3).copy_from(&dc);
        report.com = dc.norm();
        Ok(report)
    }

    fn frame_pose(&self, model: &Model, frame: usize) -> Pose {
        let f = model.frame(frame);
        self.kinematics.joint_in_world[f.parent_joint] * f.placement
    }

    /// Solves the QP of the current linearisation into `self.step`.
    fn qp_step(&mut self, model: &Model, q: &[f64]) -> Result<()> {
        let nv = model.nv();
        // The problem is homogeneous in (e, bounds): scaled to a unit error, the interior-point
        // tolerances are relative to the step, not to the metre.
        let scale = 1.0 / self.errors.amax().clamp(1e-12, self.options.max_step);
        // Levenberg–Marquardt damping that grows with the weighted error (Sugihara 2011):
        // steps stay short towards targets out of reach, where the stretched legs are singular,
        // and near a solution the damping vanishes and the iteration converges quadratically.
        let soft: f64 = (0..ROWS).map(|r| self.weight[r] * self.errors[r] * self.errors[r]).sum();
        let damping = self.options.damping + soft;
        let mut k = 0;
        for c in 0..nv {
            for r in 0..=c {
                let mut s = 0.0;
                for t in 0..ROWS {
                    s += self.weight[t] * self.rows[(t, r)] * self.rows[(t, c)];
                }
                if r == c {
                    s += damping;
                }
                self.p_values[k] = s;
                k += 1;
            }
            let mut g = 0.0;
            for t in 0..ROWS {
                g -= self.weight[t] * self.rows[(t, c)] * self.errors[t] * scale;
            }
            self.q_values[c] = g;
        }
        let h = self.hard.len();
        let mut k = 0;
        for c in 0..nv {
            for &r in &self.hard {
                self.a_values[k] = self.rows[(r, c)];
                k += 1;
            }
            self.a_values[k] = 1.0;
            self.a_values[k + 1] = -1.0;
            k += 2;
        }
        // A hard task asks at most the trust region's worth of motion per step.
        let hard_error = self.hard.iter().fold(0.0f64, |m, &r| m.max(self.errors[r].abs()));
        let shrink = if hard_error > self.options.max_step {
            self.options.max_step / hard_error
        } else {
            1.0
        };
        for (i, &r) in self.hard.iter().enumerate() {
            self.b_values[i] = self.errors[r] * shrink * scale;
        }
        let reach = self.options.max_step;
        for (c, limit) in self.limited.iter().enumerate() {
            // A limit already passed (rounding, or a start outside) gives a bound of 0 towards
            // it, not an infeasible box.
            let (up, down) = match limit {
                Some(iq) => {
                    let (lo, hi) = (model.lower_limits()[*iq], model.upper_limits()[*iq]);
                    ((hi - q[*iq]).clamp(0.0, reach), (q[*iq] - lo).clamp(0.0, reach))
                }
                None => (reach, reach),
            };
            self.b_values[h + c] = up * scale;
            self.b_values[h + nv + c] = down * scale;
        }
        let solver = match &mut self.solver {
            Some(solver) => {
                let updated = solver
                    .update_P(&self.p_values)
                    .and_then(|()| solver.update_q(&self.q_values))
                    .and_then(|()| solver.update_A(&self.a_values))
                    .and_then(|()| solver.update_b(&self.b_values));
                updated.map_err(|e| unsolved(&format!("updating the QP: {e}")))?;
                solver
            }
            None => {
                let p = self.p_matrix(nv);
                let a = CscMatrix::new(
                    h + 2 * nv,
                    nv,
                    self.a_shape.0.clone(),
                    self.a_shape.1.clone(),
                    self.a_values.clone(),
                );
                let mut cones: Vec<SupportedConeT<f64>> = Vec::new();
                if h > 0 {
                    cones.push(ZeroConeT(h));
                }
                cones.push(NonnegativeConeT(2 * nv));
                let settings = DefaultSettingsBuilder::default()
                    .verbose(false)
                    .presolve_enable(false)
                    .input_sparse_dropzeros(false)
                    .max_iter(100)
                    .build()
                    .map_err(|e| unsolved(&format!("settings: {e}")))?;
                let solver =
                    DefaultSolver::new(&p, &self.q_values, &a, &self.b_values, &cones, settings)
                        .map_err(|e| unsolved(&format!("setting up the QP: {e}")))?;
                self.solver.insert(solver)
            }
        };
        solver.solve();
        match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                for (d, x) in self.step.iter_mut().zip(&solver.solution.x) {
                    *d = x / scale;
                }
                if self.step.iter().all(|d| d.is_finite()) {
                    Ok(())
                } else {
                    Err(unsolved("the QP's step is not finite"))
                }
            }
            status => Err(unsolved(&format!("clarabel: {status:?}"))),
        }
    }

    /// `P`'s upper triangle by columns, dense.
    fn p_matrix(&self, nv: usize) -> CscMatrix<f64> {
        let mut colptr = vec![0];
        let mut rowval = Vec::with_capacity(self.p_values.len());
        for c in 0..nv {
            rowval.extend(0..=c);
            colptr.push(rowval.len());
        }
        CscMatrix::new(nv, nv, colptr, rowval, self.p_values.clone())
    }
}

fn unsolved(reason: &str) -> Error {
    Error::Unsolved { what: "whole-body IK".into(), reason: reason.into() }
}
