//! Helpers shared by the integration tests (fixture reading and comparisons are
//! `linkwork_testkit`'s).
#![allow(dead_code, clippy::unwrap_used)]

use linkwork_description::Model;
use linkwork_geometry::Pose;

/// World pose of every frame at `q` by the plain tree recursion
/// `X_0i = X_0,parent · placement_i · X_J(q_i)`: a test oracle independent of the kinematics crate.
pub(crate) fn frame_poses(model: &Model, q: &[f64]) -> Vec<Pose> {
    let mut joint_world = vec![Pose::identity(); model.njoints()];
    for (i, j) in model.joints().iter().enumerate().skip(1) {
        let qj = &q[j.idx_q..j.idx_q + j.nq()];
        joint_world[i] = joint_world[j.parent] * j.placement * j.kind.transform(qj);
    }
    model.frames().iter().map(|fr| joint_world[fr.parent_joint] * fr.placement).collect()
}
