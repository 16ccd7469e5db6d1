//! [`Data`]: the per-thread workspace of the dynamics algorithms.

use linkwork_description::Model;
use linkwork_geometry::{Force, Inertia, Matrix3, Motion, Pose, Rotation3, Vector3};
use nalgebra::{DMatrix, DVector, Matrix3xX, Matrix6, Matrix6xX};

use crate::error::{SAFE_BODIES, SAFE_MAGNITUDE, within};
use crate::inertia::BodyInertia;
use crate::joint::Subspace;
use crate::reframe::{FramedModel, FramedTransform, frame_model};

/// Which derivative buffers [`Data::size_derivatives`] sizes.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Derivatives {
    Rnea,
    Gravity,
    Aba,
}

/// Marks "no parent degree of freedom" in [`Data::dof_parent`].
pub(crate) const NO_DOF: usize = usize::MAX;

/// Buffers sized once for a [`Model`] (`Data::new(&model)`), written by the algorithms and read
/// by the caller: `algo(&model, &mut data, inputs…)`. One `Data` per thread; the algorithms
/// allocate nothing.
///
/// Joint-indexed vectors have length [`Model::njoints`] (index 0 is the universe). Spatial
/// vectors are linear first (`[v; ω]`, `[f; τ]`) and expressed in each body's joint frame.
#[derive(Clone, Debug)]
pub struct Data {
    /// `X_parent_J(q)`: each joint frame in its parent joint's frame, motion included, from the
    /// last algorithm that took `q`.
    pub joint_in_parent: Vec<Pose>,
    /// `X_WJ(q)`: each joint frame in the world, after the algorithms that need world positions
    /// ([`center_of_mass`](crate::center_of_mass), [`potential_energy`](crate::potential_energy),
    /// [`center_of_mass_jacobian`](crate::center_of_mass_jacobian)).
    pub joint_in_world: Vec<Pose>,
    /// Body spatial velocities in their joint frames (m/s, rad/s), after [`rnea`](crate::rnea),
    /// [`nonlinear_effects`](crate::nonlinear_effects) or [`aba`](crate::aba).
    pub velocity: Vec<Motion>,
    /// Body spatial accelerations in their joint frames **with gravity**: `a_i − X_iW·g`
    /// (m/s², rad/s²), after [`rnea`](crate::rnea) or [`aba`](crate::aba). Gravity enters as
    /// the acceleration `−g` of the base (the usual trick), so these are what an accelerometer
    /// on the body would read.
    pub acceleration: Vec<Motion>,
    /// After [`rnea`](crate::rnea): the spatial force each body's joint transmits to it from
    /// its parent (N, N·m), in the joint frame.
    pub force: Vec<Force>,
    /// Joint torques (N·m) or forces (N), len nv: the output of [`rnea`](crate::rnea),
    /// [`gravity`](crate::gravity) writes [`gravity_torque`](Self::gravity_torque) instead.
    pub tau: DVector<f64>,
    /// `C(q, v)·v + g(q)` (len nv), after [`nonlinear_effects`](crate::nonlinear_effects).
    pub nle: DVector<f64>,
    /// `g(q)` (len nv), after [`gravity`](crate::gravity).
    pub gravity_torque: DVector<f64>,
    /// `M(q)`, read through [`mass_matrix`](Self::mass_matrix): [`crba`](crate::crba) writes
    /// only the entries of the tree's sparsity pattern, the structural zeros stay as `new` left
    /// them, so nothing outside this crate may write here.
    pub(crate) mass_matrix: DMatrix<f64>,
    /// `M(q)⁻¹` (nv × nv, symmetric, both triangles), after
    /// [`inverse_mass_matrix`](crate::inverse_mass_matrix).
    pub mass_matrix_inverse: DMatrix<f64>,
    /// Joint accelerations (len nv), after [`aba`](crate::aba) or
    /// [`forward_dynamics`](crate::forward_dynamics).
    pub ddq: DVector<f64>,
    /// Centre of mass of the whole robot in the world (m), after
    /// [`center_of_mass`](crate::center_of_mass).
    pub com: Vector3<f64>,
    /// Its velocity (m/s) and acceleration (m/s², without gravity), after
    /// [`center_of_mass_velocity`](crate::center_of_mass_velocity) and
    /// [`center_of_mass_acceleration`](crate::center_of_mass_acceleration).
    pub com_velocity: Vector3<f64>,
    /// See [`com_velocity`](Self::com_velocity).
    pub com_acceleration: Vector3<f64>,
    /// The centre-of-mass Jacobian (3 × nv, world axes): `ċ = J_com · v`, after
    /// [`center_of_mass_jacobian`](crate::center_of_mass_jacobian).
    pub com_jacobian: Matrix3xX<f64>,
    /// Mass (kg) of each joint's subtree (the body and everything it carries), after the
    /// centre-of-mass functions; entry 0 is the mass of all moving bodies.
    pub subtree_mass: Vec<f64>,
    /// The Coriolis matrix `C(q, v)` (nv × nv, `Ṁ − 2C` skew-symmetric), after
    /// [`coriolis_matrix`](crate::coriolis_matrix).
    pub coriolis: DMatrix<f64>,
    /// The joint-torque regressor `Y(q, v, a)` (nv × 10·(njoints − 1): ten columns per body in
    /// joint order, Pinocchio's), after
    /// [`joint_torque_regressor`](crate::joint_torque_regressor). Empty until the first call
    /// sizes it (it is the largest buffer here, and most users never need it).
    pub torque_regressor: DMatrix<f64>,
    /// The centroidal momentum matrix `A_G` (6 × nv, linear rows first, about the centre of mass
    /// in world axes), after [`centroidal_momentum_matrix`](crate::centroidal_momentum_matrix).
    pub centroidal_matrix: Matrix6xX<f64>,
    /// The centroidal momentum `h_G = [m ċ; L_G]` (kg·m/s, kg·m²/s; world axes, about the centre
    /// of mass), after [`centroidal_momentum`](crate::centroidal_momentum).
    pub centroidal_momentum: Force,
    /// `∂τ/∂q` (nv × nv, with respect to the tangent space: column `j` is the change per unit of
    /// `δ_j` in `q ⊕ δ`), after [`rnea_derivatives`](crate::rnea_derivatives). Like the other
    /// derivative matrices here it is empty (0 × 0) until the first call that writes it sizes it
    /// (together they are some 11·nv² numbers, which a large model's `Data` need not hold
    /// unless derivatives are asked for); entries off the tree's pattern are written once, so
    /// treat it as read-only.
    pub dtau_dq: DMatrix<f64>,
    /// `∂τ/∂v` (nv × nv), after [`rnea_derivatives`](crate::rnea_derivatives).
    pub dtau_dv: DMatrix<f64>,
    /// `∂q̈/∂q` (nv × nv, tangent space), after [`aba_derivatives`](crate::aba_derivatives).
    pub ddq_dq: DMatrix<f64>,
    /// `∂q̈/∂v` (nv × nv), after [`aba_derivatives`](crate::aba_derivatives).
    pub ddq_dv: DMatrix<f64>,
    /// `∂g/∂q` (nv × nv, tangent space), after
    /// [`gravity_derivatives`](crate::gravity_derivatives).
    pub dg_dq: DMatrix<f64>,
    /// `∂ċ/∂q` (3 × nv, world axes, tangent space), after
    /// [`center_of_mass_velocity_derivatives`](crate::center_of_mass_velocity_derivatives).
    pub dvcom_dq: Matrix3xX<f64>,
    /// `∂h_G/∂q` (6 × nv, linear rows first, about the centre of mass), after
    /// [`centroidal_dynamics_derivatives`](crate::centroidal_dynamics_derivatives).
    pub dh_dq: Matrix6xX<f64>,
    /// `∂ḣ_G/∂q` (6 × nv), after
    /// [`centroidal_dynamics_derivatives`](crate::centroidal_dynamics_derivatives).
    pub dhdot_dq: Matrix6xX<f64>,
    /// `∂ḣ_G/∂v` (6 × nv), after
    /// [`centroidal_dynamics_derivatives`](crate::centroidal_dynamics_derivatives).
    pub dhdot_dv: Matrix6xX<f64>,
    /// `∂ḣ_G/∂a = A_G` (6 × nv), after
    /// [`centroidal_dynamics_derivatives`](crate::centroidal_dynamics_derivatives).
    pub dhdot_da: Matrix6xX<f64>,
    /// The rate of the centroidal momentum `ḣ_G` (N, N·m; world axes, about the centre of mass,
    /// without gravity), after
    /// [`centroidal_dynamics_derivatives`](crate::centroidal_dynamics_derivatives).
    pub centroidal_momentum_rate: Force,
    /// Kinetic energy (J), after [`kinetic_energy`](crate::kinetic_energy).
    pub kinetic_energy: f64,
    /// Potential energy in the model's gravity field (J), after
    /// [`potential_energy`](crate::potential_energy).
    pub potential_energy: f64,

    // Model-derived constants.
    pub(crate) subspace: Vec<Subspace>,

    pub(crate) body: Vec<BodyInertia>,
    /// Each velocity index's ancestors and itself, root first, packed (`dof_ancestors_start[k]`
    /// .. `[k + 1]`), and the rows of `L⁻¹` along them (M⁻¹).
    pub(crate) dof_ancestors_start: Vec<usize>,
    pub(crate) dof_ancestors: Vec<usize>,
    pub(crate) inverse_rows: Vec<f64>,
    /// One past the last velocity index that descends from each velocity index.
    pub(crate) dof_subtree_end: Vec<usize>,
    pub(crate) inverse_rows_scaled: Vec<f64>,
    /// Joint index owning each velocity index.
    pub(crate) dof_joint: Vec<usize>,

    // Scratch.
    pub(crate) composite: Vec<BodyInertia>,
    pub(crate) articulated: Vec<Matrix6<f64>>,
    pub(crate) bias: Vec<Force>,
    pub(crate) velocity_product: Vec<Motion>,
    /// ABA: `U = I^A S` column per velocity index.
    pub(crate) aba_u: Vec<Force>,
    /// ABA: `D⁻¹` per joint (only the joint's nv × nv corner is used).
    pub(crate) aba_d_inv: Vec<Matrix6<f64>>,
    /// ABA: `u = τ − Sᵀ p^A` per velocity index.
    pub(crate) aba_bias_torque: DVector<f64>,
    /// World spatial velocity of each body (Coriolis matrix, derivatives).
    pub(crate) world_velocity: Vec<Motion>,
    /// Derivatives: world spatial acceleration with gravity, world inertia (summed over the
    /// subtree in the backward pass) and world body force (summed likewise) of each body.
    pub(crate) world_acceleration: Vec<Motion>,
    pub(crate) world_inertia: Vec<BodyInertia>,
    /// Derivatives: each body's own world inertia (`world_inertia` is summed over the subtree).
    pub(crate) world_body: Vec<BodyInertia>,
    pub(crate) world_force: Vec<Force>,
    /// Derivatives: the two blocks of each body's inertia rate `Ẏ` (linear momentum and `D`,
    /// see `derivatives.rs`), summed over the subtree in the backward pass.
    pub(crate) deriv_momentum: Vec<Vector3<f64>>,
    pub(crate) deriv_rate: Vec<Matrix3<f64>>,
    /// Derivatives, per velocity index `j`: `dV_j`, `dA_j` and `∂â/∂v_j` (world).
    pub(crate) deriv_dv: Vec<Motion>,
    pub(crate) deriv_da_dq: Vec<Motion>,
    pub(crate) deriv_da_dv: Vec<Motion>,
    /// Whether the world pass above is the one of
    /// [`forward_kinematics_derivatives`](crate::forward_kinematics_derivatives) (with the input
    /// entry of largest magnitude, for overflow errors), and its joint placements.
    pub(crate) kinematics_pass: Option<(&'static str, usize, f64)>,
    pub(crate) kinematics_placements: Vec<Pose>,
    /// ABA derivatives: `[∂q̈/∂q | ∂q̈/∂v | M⁻¹]` row-major (nv × 3nv) while it is solved.
    pub(crate) deriv_rows: Vec<f64>,
    /// The row solve's terms of one row (capacity nv).
    pub(crate) deriv_terms: Vec<(f64, usize)>,
    /// World motion-subspace columns `S` and their rates `v × S`, per velocity index.
    pub(crate) world_columns: Vec<Motion>,
    pub(crate) world_columns_dot: Vec<Motion>,
    /// CRBA: the force columns `I^c S` of every velocity index, stored by component (6 rows of
    /// nv, row `r` at `r·nv ..`), so that transforming a subtree's columns runs along rows.
    pub(crate) crba_forces: Vec<f64>,
    /// CRBA's model in its own body frames (see `crba.rs`).
    pub(crate) crba: FramedModel,
    /// CRBA scratch: each joint's transform to its parent in those frames.
    pub(crate) crba_transform: Vec<FramedTransform>,
    /// CRBA scratch: the transforms of the joints on the general path.
    pub(crate) crba_pose: Vec<Pose>,
    /// First moment `Σ m c` (world) of each subtree.
    pub(crate) subtree_moment: Vec<Vector3<f64>>,
    /// The tree-sparse `Lᵀ D L` factor of `M`, rows packed along the ancestor lists (see
    /// `factorization.rs`).
    pub(crate) factor_rows: Vec<f64>,
    /// Whether `factor_rows` holds the factor of a positive-definite `M` (the last
    /// factorisation succeeded), for [`solve_mass_matrix`](crate::solve_mass_matrix).
    pub(crate) factored: bool,
    /// Whether the model's values are within [`SAFE_MAGNITUDE`](crate::error::SAFE_MAGNITUDE)
    /// (and its size within `SAFE_BODIES`), so that small inputs cannot overflow `M` or `C`.
    pub(crate) small_model: bool,
}

impl Data {
    /// Buffers for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.njoints();
        let nv = model.nv();
        let mut dof_parent = vec![NO_DOF; nv];
        let mut dof_joint = vec![0; nv];
        for (i, j) in model.joints().iter().enumerate().skip(1) {
            for k in 0..j.nv() {
                let dof = j.idx_v + k;
                dof_joint[dof] = i;
                dof_parent[dof] =
                    if k > 0 { dof - 1 } else { last_dof_at_or_above(model, j.parent) };
            }
        }
        let (mut dof_ancestors_start, mut dof_ancestors) = (Vec::with_capacity(nv + 1), Vec::new());
        for k in 0..nv {
            dof_ancestors_start.push(dof_ancestors.len());
            let mut chain = vec![k];
            while let Some(&p) = chain.last().map(|c| &dof_parent[*c]).filter(|p| **p != NO_DOF) {
                chain.push(p);
            }
            dof_ancestors.extend(chain.iter().rev());
        }
        dof_ancestors_start.push(dof_ancestors.len());
        let packed = dof_ancestors.len();
        let subtree_v_end: Vec<usize> = (0..n)
            .map(|i| {
                let end = model.subtree(i).end;
                if end < n { model.joint(end).idx_v } else { nv }
            })
            .collect();
        let body: Vec<BodyInertia> =
            model.joints().iter().map(|j| BodyInertia::from_inertia(&j.inertia)).collect();
        let crba = frame_model(model, &body, &subtree_v_end);
        let small_model = small_model(model, &body);
        Data {
            dof_subtree_end: dof_joint.iter().map(|&j| subtree_v_end[j]).collect(),
            dof_ancestors_start,
            dof_ancestors,
            inverse_rows: vec![0.0; packed],
            inverse_rows_scaled: vec![0.0; packed],
            joint_in_parent: vec![Pose::identity(); n],
            velocity: vec![Motion::zero(); n],
            acceleration: vec![Motion::zero(); n],
            force: vec![Force::zero(); n],
            tau: DVector::zeros(nv),
            nle: DVector::zeros(nv),
            gravity_torque: DVector::zeros(nv),
            mass_matrix: DMatrix::zeros(nv, nv),
            mass_matrix_inverse: DMatrix::zeros(nv, nv),
            ddq: DVector::zeros(nv),
            com: Vector3::zeros(),
            com_velocity: Vector3::zeros(),
            com_acceleration: Vector3::zeros(),
            com_jacobian: Matrix3xX::zeros(nv),
            subtree_mass: vec![0.0; n],
            subtree_moment: vec![Vector3::zeros(); n],
            coriolis: DMatrix::zeros(nv, nv),
            torque_regressor: DMatrix::zeros(0, 0),
            centroidal_matrix: Matrix6xX::zeros(nv),
            centroidal_momentum: Force::zero(),
            dtau_dq: DMatrix::zeros(0, 0),
            dtau_dv: DMatrix::zeros(0, 0),
            ddq_dq: DMatrix::zeros(0, 0),
            ddq_dv: DMatrix::zeros(0, 0),
            dg_dq: DMatrix::zeros(0, 0),
            dvcom_dq: Matrix3xX::zeros(nv),
            dh_dq: Matrix6xX::zeros(nv),
            dhdot_dq: Matrix6xX::zeros(nv),
            dhdot_dv: Matrix6xX::zeros(nv),
            dhdot_da: Matrix6xX::zeros(nv),
            centroidal_momentum_rate: Force::zero(),
            kinetic_energy: 0.0,
            potential_energy: 0.0,
            subspace: model.joints().iter().map(|j| Subspace::of(&j.kind)).collect(),

            body,
            dof_joint,
            joint_in_world: vec![Pose::identity(); n],
            composite: vec![BodyInertia::zero(); n],
            articulated: vec![Matrix6::zeros(); n],
            bias: vec![Force::zero(); n],
            velocity_product: vec![Motion::zero(); n],
            aba_u: vec![Force::zero(); nv],
            aba_d_inv: vec![Matrix6::zeros(); n],
            aba_bias_torque: DVector::zeros(nv),
            world_velocity: vec![Motion::zero(); n],
            world_acceleration: vec![Motion::zero(); n],
            world_inertia: vec![BodyInertia::zero(); n],
            world_body: vec![BodyInertia::zero(); n],
            world_force: vec![Force::zero(); n],
            deriv_momentum: vec![Vector3::zeros(); n],
            deriv_rate: vec![Matrix3::zeros(); n],
            deriv_dv: vec![Motion::zero(); nv],
            deriv_da_dq: vec![Motion::zero(); nv],
            deriv_da_dv: vec![Motion::zero(); nv],
            kinematics_pass: None,
            kinematics_placements: vec![Pose::identity(); n],
            deriv_rows: Vec::new(),
            deriv_terms: Vec::with_capacity(nv),
            crba_forces: vec![0.0; 6 * nv],
            crba,
            crba_transform: vec![FramedTransform::identity(); n],
            crba_pose: vec![Pose::identity(); n],
            world_columns: vec![Motion::zero(); nv],
            world_columns_dot: vec![Motion::zero(); nv],
            factor_rows: vec![0.0; packed],
            factored: false,
            small_model,
        }
    }
}

/// Whether every value of the model that enters `M` and `C` (masses, first moments, inertias,
/// placement lengths, armatures, gravity) is within [`SAFE_MAGNITUDE`], for a model of at most
/// [`SAFE_BODIES`] bodies.
fn small_model(model: &Model, body: &[BodyInertia]) -> bool {
    let bodies = body.iter().all(|b| {
        within(&[b.mass], SAFE_MAGNITUDE)
            && within(b.h.as_slice(), SAFE_MAGNITUDE)
            && within(b.rot.as_slice(), SAFE_MAGNITUDE)
    });
    let placements =
        model.joints().iter().all(|j| within(j.placement.translation.as_slice(), SAFE_MAGNITUDE));
    body.len() <= SAFE_BODIES
        && bodies
        && placements
        && within(model.armature(), SAFE_MAGNITUDE)
        && within(model.gravity().as_slice(), SAFE_MAGNITUDE)
}

impl Data {
    /// Sizes the derivative buffers an algorithm is about to write, on its first call (see
    /// [`dtau_dq`](Self::dtau_dq)): `∂τ/∂q` and `∂τ/∂v` (`rnea`), `∂g/∂q` (`gravity`), or
    /// `∂q̈/∂q`, `∂q̈/∂v` and the row buffer of their solve (`aba`).
    pub(crate) fn size_derivatives(&mut self, nv: usize, which: Derivatives) {
        fn square(m: &mut DMatrix<f64>, nv: usize) {
            if m.shape() != (nv, nv) {
                *m = DMatrix::zeros(nv, nv);
            }
        }
        match which {
            Derivatives::Rnea => {
                square(&mut self.dtau_dq, nv);
                square(&mut self.dtau_dv, nv);
            }
            Derivatives::Gravity => square(&mut self.dg_dq, nv),
            Derivatives::Aba => {
                square(&mut self.ddq_dq, nv);
                square(&mut self.ddq_dv, nv);
                // Eight to spare, for a window that starts on a cache line.
                let len = nv * crate::derivatives::padded_width(nv) + 8;
                if self.deriv_rows.len() != len {
                    self.deriv_rows = vec![0.0; len];
                }
            }
        }
    }

    /// The joint-space mass matrix `M(q)` (nv × nv, kg·m² / kg, symmetric with both triangles
    /// filled), after [`crba`](crate::crba) (also run by
    /// [`forward_dynamics`](crate::forward_dynamics) and
    /// [`inverse_mass_matrix`](crate::inverse_mass_matrix)); zeros before the first call.
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.mass_matrix
    }

    /// The composite inertia of joint `i`'s subtree (the body and everything it carries),
    /// expressed in joint `i`'s frame, from the last [`crba`](crate::crba) call (Pinocchio's
    /// `Ycrb[i]`).
    ///
    /// # Panics
    /// If `i` is out of range.
    pub fn composite_inertia(&self, i: usize) -> Inertia {
        let back = Pose::from_rotation(Rotation3::from_matrix_unchecked(self.crba.frames[i]));
        self.composite[i].expressed_in_parent(&back).to_inertia()
    }
}

/// The last velocity index of joint `i` or of its nearest ancestor that has one.
fn last_dof_at_or_above(model: &Model, mut i: usize) -> usize {
    while i != 0 {
        let j = model.joint(i);
        if j.nv() > 0 {
            return j.idx_v + j.nv() - 1;
        }
        i = j.parent;
    }
    NO_DOF
}
