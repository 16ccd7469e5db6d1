//! [`Data`]: the per-thread workspace of the kinematics algorithms.

use linkwork_description::Model;
use linkwork_geometry::{Motion, Pose};
use nalgebra::{Dyn, Matrix6xX, U6};

/// Buffers sized once for a [`Model`] (`Data::new(&model)`), written by the algorithms and read
/// by the caller: `algo(&model, &mut data, inputs…)`. One `Data` per thread; the algorithms
/// allocate nothing.
///
/// Joint-indexed vectors have length [`Model::njoints`] (index 0 is the universe),
/// frame-indexed ones [`Model::frames`]`.len()`. Poses follow the crate-wide notation: the
/// pose of a joint frame J in the world W is `X_WJ`.
#[derive(Clone, Debug)]
pub struct Data {
    /// `X_parent_J(q)`: each joint frame in its parent joint's frame, motion included
    /// (Pinocchio's `liMi`).
    pub joint_in_parent: Vec<Pose>,
    /// `X_WJ(q)`: each joint frame in the world (Pinocchio's `oMi`).
    pub joint_in_world: Vec<Pose>,
    /// `X_WF(q)`: each frame in the world (Pinocchio's `oMf`), after
    /// [`update_frame_placements`](crate::update_frame_placements).
    pub frame_in_world: Vec<Pose>,
    /// Spatial velocity of each joint's body, expressed in its joint frame, linear part first
    /// (`[v; ω]`, m/s and rad/s), after the velocity pass.
    pub velocity: Vec<Motion>,
    /// Spatial acceleration of each body, in its joint frame (`[a; α]`), after the acceleration
    /// pass; gravity is not included.
    pub acceleration: Vec<Motion>,
    /// The joint Jacobian in the world frame (Pinocchio's `WORLD`: the spatial velocity at the
    /// world origin, 6 × nv, linear rows first), after
    /// [`compute_joint_jacobians`](crate::compute_joint_jacobians).
    pub jacobian: Matrix6xX<f64>,
    /// Its time derivative `J̇(q, v)` (6 × nv), after
    /// [`compute_joint_jacobians_time_variation`](crate::compute_joint_jacobians_time_variation).
    pub jacobian_dot: Matrix6xX<f64>,
    /// `true` for frames whose placement in their joint frame is the identity (their world pose
    /// is the joint's, copied instead of multiplied).
    pub(crate) frame_is_joint: Vec<bool>,
    /// How each joint's placement rotation is applied in FK (joint-indexed).
    pub(crate) placement_rotation: Vec<crate::joint::PlacementRotation>,
}

impl Data {
    /// Buffers for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.njoints();
        let nf = model.frames().len();
        let frame_is_joint =
            model.frames().iter().map(|f| f.placement == Pose::identity()).collect();
        let placement_rotation = model
            .joints()
            .iter()
            .map(|j| crate::joint::PlacementRotation::of(&j.placement.rotation))
            .collect();
        Data {
            placement_rotation,
            joint_in_parent: vec![Pose::identity(); n],
            joint_in_world: vec![Pose::identity(); n],
            frame_in_world: vec![Pose::identity(); nf],
            velocity: vec![Motion::zero(); n],
            acceleration: vec![Motion::zero(); n],
            jacobian: Matrix6xX::zeros_generic(U6, Dyn(model.nv())),
            jacobian_dot: Matrix6xX::zeros_generic(U6, Dyn(model.nv())),
            frame_is_joint,
        }
    }
}

/// The joints that move joint `i`'s body, `i` first and up to the root (without the universe),
/// walked through the parents: no per-joint list is stored, which for a chain of n joints would
/// hold n²/2 entries (400 MB at 10 000 joints). Callers depend only on the set, not the order.
pub(crate) fn support_of(model: &Model, i: usize) -> impl Iterator<Item = usize> + Clone + '_ {
    core::iter::successors((i != 0).then_some(i), move |&j| {
        let parent = model.joint(j).parent;
        (parent != 0).then_some(parent)
    })
}
