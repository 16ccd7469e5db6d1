//! Forward kinematics: joint and frame placements, and body velocities and accelerations.

use linkwork_description::Model;
use linkwork_geometry::Pose;
use linkwork_geometry::check_len;

use crate::data::Data;
use crate::joint;

/// Checks a configuration from outside (a file, a command line) before it is used: length
/// [`Model::nq`], every entry finite, translational coordinates within
/// [`Model::check_extent`] (so that no frame position overflows f64). Inside the library a wrong length is a caller bug and
/// asserts; this is the checked boundary.
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming `q[i]`, or
/// [`Error::Model`](crate::Error::Model) for a wrong length or coordinates beyond
/// [`Model::MAX_EXTENT`].
pub fn check_configuration(model: &Model, q: &[f64]) -> crate::Result<()> {
    if q.len() != model.nq() {
        return Err(linkwork_description::Error::Configuration(format!(
            "q has {} values, the model \"{}\" needs nq = {}",
            q.len(),
            model.name(),
            model.nq()
        ))
        .into());
    }
    crate::error::ensure_finite("q", q)?;
    Ok(model.check_extent(q, "q")?)
}

/// The placement pass: `data.joint_in_parent` and `data.joint_in_world` for `q` (len
/// [`Model::nq`]). Frames are not updated; see [`update_frame_placements`] or
/// [`forward_kinematics_frames`].
///
/// # Panics
/// If `q` has the wrong length (a caller bug).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) {
    check_len("q", q.len(), model.nq());
    let joints = model.joints();
    for i in 1..joints.len() {
        let j = &joints[i];
        let qj = &q[j.idx_q..j.idx_q + j.nq()];
        if j.parent == 0 {
            let local = joint::transform(&j.kind, &j.placement, qj);
            data.joint_in_parent[i] = local;
            data.joint_in_world[i] = local;
        } else {
            let parent = data.joint_in_world[j.parent];
            let (local, world) =
                joint::transforms(&j.kind, &j.placement, data.placement_rotation[i], &parent, qj);
            data.joint_in_parent[i] = local;
            data.joint_in_world[i] = world;
        }
    }
}

/// The world pose of every frame, `X_WF = X_WJ · X_JF`, from the joint placements of the last
/// [`forward_kinematics`] call.
pub fn update_frame_placements(model: &Model, data: &mut Data) {
    for (k, f) in model.frames().iter().enumerate() {
        data.frame_in_world[k] = if data.frame_is_joint[k] {
            data.joint_in_world[f.parent_joint]
        } else {
            &data.joint_in_world[f.parent_joint] * &f.placement
        };
    }
}

/// [`forward_kinematics`] and [`update_frame_placements`]: every joint and frame placement.
pub fn forward_kinematics_frames(model: &Model, data: &mut Data, q: &[f64]) {
    forward_kinematics(model, data, q);
    update_frame_placements(model, data);
}

/// The world pose `X_WF` of frame `frame` from the joint placements of the last
/// [`forward_kinematics`] call (one product, without updating the other frames).
///
/// # Panics
/// If `frame` is out of range.
pub fn frame_pose(model: &Model, data: &Data, frame: usize) -> Pose {
    let f = model.frame(frame);
    &data.joint_in_world[f.parent_joint] * &f.placement
}

/// Placements and body velocities: `data.velocity[i]`, the spatial velocity of body `i` in its
/// joint frame (`[v; ω]`), for `q` (len nq) and `v` (len nv).
///
/// # Panics
/// If a vector has the wrong length.
pub fn forward_kinematics_velocity(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) {
    check_len("v", v.len(), model.nv());
    forward_kinematics(model, data, q);
    let joints = model.joints();
    for i in 1..joints.len() {
        let j = &joints[i];
        let vj = joint::motion(&j.kind, &v[j.idx_v..j.idx_v + j.nv()]);
        data.velocity[i] = data.joint_in_parent[i].inv_act_motion(&data.velocity[j.parent]) + vj;
    }
}

/// Placements, velocities and accelerations: `data.acceleration[i]`, the spatial acceleration
/// of body `i` in its joint frame (`[a; α]`, without gravity), for `q` (len nq), `v` and `a`
/// (len nv): `a_i = X_i,parent · a_parent + S_i·q̈_i + v_i × (S_i·q̇_i)`.
///
/// # Panics
/// If a vector has the wrong length.
pub fn forward_kinematics_acceleration(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) {
    check_len("a", a.len(), model.nv());
    forward_kinematics_velocity(model, data, q, v);
    let joints = model.joints();
    for i in 1..joints.len() {
        let j = &joints[i];
        let r = j.idx_v..j.idx_v + j.nv();
        let vj = joint::motion(&j.kind, &v[r.clone()]);
        let aj = joint::motion(&j.kind, &a[r]);
        data.acceleration[i] = data.joint_in_parent[i].inv_act_motion(&data.acceleration[j.parent])
            + aj
            + data.velocity[i].cross(&vj);
    }
}
