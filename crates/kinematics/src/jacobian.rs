//! Geometric Jacobians: all joint Jacobians at once, and the Jacobian of a frame or of a point,
//! in three references, and their time derivative.
//!
//! A Jacobian `J` (6 × nv, linear rows first) maps the velocity `v` to a spatial velocity
//! `[v; ω] = J·v`. The [`Reference`] says which:
//!
//! | reference | linear rows | angular rows | also known as |
//! | --- | --- | --- | --- |
//! | [`Reference::LocalWorldAligned`] | velocity of the frame origin, world axes | world axes | RTB `jacob0`, Pinocchio `LOCAL_WORLD_ALIGNED`, the notes' `J` |
//! | [`Reference::Local`] | velocity of the frame origin, frame axes | frame axes | RTB `jacobe`, Pinocchio `LOCAL` (body Jacobian) |
//! | [`Reference::World`] | velocity of the point at the world origin, world axes | world axes | Pinocchio `WORLD` (spatial Jacobian) |

use linkwork_description::Model;
use linkwork_geometry::{Motion, Pose, Vector3};
use nalgebra::Matrix6xX;

use crate::data::Data;
use crate::fk::{forward_kinematics, forward_kinematics_velocity};
use crate::joint;

/// In which frame and at which point a Jacobian is expressed (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Reference {
    /// At the world origin, world axes (spatial velocity).
    World,
    /// At the frame origin, frame axes (body velocity).
    Local,
    /// At the frame origin, world axes (the classic geometric Jacobian).
    LocalWorldAligned,
}

fn set_column(out: &mut Matrix6xX<f64>, c: usize, m: &Motion) {
    let mut col = out.column_mut(c);
    col[0] = m.linear.x;
    col[1] = m.linear.y;
    col[2] = m.linear.z;
    col[3] = m.angular.x;
    col[4] = m.angular.y;
    col[5] = m.angular.z;
}

fn column(j: &Matrix6xX<f64>, c: usize) -> Motion {
    let col = j.column(c);
    Motion::new([col[0], col[1], col[2]].into(), [col[3], col[4], col[5]].into())
}

fn check_out(out: &Matrix6xX<f64>, model: &Model) {
    assert_eq!(
        out.ncols(),
        model.nv(),
        "the Jacobian buffer has {} columns, the model needs nv = {}",
        out.ncols(),
        model.nv()
    );
}

/// Checks `out`'s width and returns frame `frame`'s parent joint and world pose `X_WF` from the
/// placements in `data`.
fn checked_frame_in_world(
    model: &Model,
    data: &Data,
    frame: usize,
    out: &Matrix6xX<f64>,
) -> (usize, Pose) {
    check_out(out, model);
    let f = model.frame(frame);
    (f.parent_joint, &data.joint_in_world[f.parent_joint] * &f.placement)
}

/// Placements (as [`forward_kinematics`]) and every joint's Jacobian columns in the world frame
/// into `data.jacobian` (6 × nv, [`Reference::World`]): column `k` is the spatial velocity of
/// the body of the joint owning velocity coordinate `k` for a unit `v_k`.
pub fn compute_joint_jacobians(model: &Model, data: &mut Data, q: &[f64]) {
    forward_kinematics(model, data, q);
    let origin = Vector3::zeros();
    for (i, j) in model.joints().iter().enumerate().skip(1) {
        let x = &data.joint_in_world[i];
        for k in 0..j.nv() {
            let col = joint::column_at(&j.kind, x, k, &origin);
            set_column(&mut data.jacobian, j.idx_v + k, &col);
        }
    }
}

/// Expresses the world-frame columns of `data.jacobian` for the joints moving joint `joint`'s
/// body at the frame `X_WF` in `reference` into `out` (zero elsewhere).
fn express(
    model: &Model,
    data: &Data,
    joint_index: usize,
    x_wf: &Pose,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) {
    check_out(out, model);
    out.fill(0.0);
    let p = x_wf.translation;
    let rt = x_wf.rotation.inverse();
    for k in crate::data::support_of(model, joint_index) {
        let jm = model.joint(k);
        for c in jm.idx_v..jm.idx_v + jm.nv() {
            let w = column(&data.jacobian, c);
            let m = match reference {
                Reference::World => w,
                // v_p = v_O + ω × p.
                Reference::LocalWorldAligned => {
                    Motion::new(w.linear + w.angular.cross(&p), w.angular)
                }
                Reference::Local => {
                    Motion::new(rt * (w.linear + w.angular.cross(&p)), rt * w.angular)
                }
            };
            set_column(out, c, &m);
        }
    }
}

/// The Jacobian of frame `frame` in `reference` into `out` (6 × nv), from the last
/// [`compute_joint_jacobians`] call. Columns of joints that do not move the frame are zero.
///
/// # Panics
/// If `out` does not have nv columns or `frame` is out of range.
pub fn frame_jacobian(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) {
    let f = model.frame(frame);
    let x_wf = &data.joint_in_world[f.parent_joint] * &f.placement;
    express(model, data, f.parent_joint, &x_wf, reference, out);
}

/// The Jacobian of joint `joint`'s frame in `reference` into `out`, from the last
/// [`compute_joint_jacobians`] call.
pub fn joint_jacobian(
    model: &Model,
    data: &Data,
    joint_index: usize,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) {
    let x = data.joint_in_world[joint_index];
    express(model, data, joint_index, &x, reference, out);
}

/// The Jacobian of a point fixed to joint `joint`'s body, at `point_in_joint` (m, joint-frame
/// coordinates), with axes per `reference` (`Local`: the joint frame's axes moved to the point),
/// from the last [`compute_joint_jacobians`] call.
pub fn point_jacobian(
    model: &Model,
    data: &Data,
    joint_index: usize,
    point_in_joint: &linkwork_geometry::Vector3<f64>,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) {
    let x = &data.joint_in_world[joint_index] * &Pose::from_translation(*point_in_joint);
    express(model, data, joint_index, &x, reference, out);
}

/// One frame's Jacobian straight from `q`: the placements of the joints, then only the columns of
/// the frame's supporting joints (cheaper than [`compute_joint_jacobians`] plus
/// [`frame_jacobian`] when a single frame is needed, as in inverse kinematics). Leaves
/// `data.joint_in_world` updated.
pub fn compute_frame_jacobian(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) {
    forward_kinematics(model, data, q);
    frame_jacobian_from_placements(model, data, frame, reference, out);
}

/// One frame's Jacobian in `reference` into `out` (6 × nv) from the joint placements already in
/// `data` (after [`forward_kinematics`]): only the columns of the frame's supporting joints are
/// computed, the others are zero.
///
/// # Panics
/// If `out` does not have nv columns or `frame` is out of range.
pub fn frame_jacobian_from_placements(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) {
    let (parent, x_wf) = checked_frame_in_world(model, data, frame, out);
    let p = x_wf.translation;
    let rt = x_wf.rotation.inverse();
    out.fill(0.0);
    let at = if reference == Reference::World { Vector3::zeros() } else { p };
    for k in crate::data::support_of(model, parent) {
        let jm = model.joint(k);
        let x = &data.joint_in_world[k];
        for c in 0..jm.nv() {
            let m = joint::column_at(&jm.kind, x, c, &at);
            let m = match reference {
                Reference::World | Reference::LocalWorldAligned => m,
                Reference::Local => Motion::new(rt * m.linear, rt * m.angular),
            };
            set_column(out, jm.idx_v + c, &m);
        }
    }
}

/// Placements, velocities, `data.jacobian` and its time derivative `data.jacobian_dot`
/// (world frame, 6 × nv) for `q` (len nq) and `v` (len nv): each column's rate is
/// `V_i × J_k` with `V_i` the world-frame spatial velocity of the column's body.
pub fn compute_joint_jacobians_time_variation(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
) {
    forward_kinematics_velocity(model, data, q, v);
    for (i, j) in model.joints().iter().enumerate().skip(1) {
        let x = data.joint_in_world[i];
        let vi = x.act_motion(&data.velocity[i]);
        for k in 0..j.nv() {
            let col = x.act_motion(&joint::subspace(&j.kind, k));
            set_column(&mut data.jacobian, j.idx_v + k, &col);
            set_column(&mut data.jacobian_dot, j.idx_v + k, &vi.cross(&col));
        }
    }
}

/// The time derivative of frame `frame`'s Jacobian in `reference` into `out`, from the last
/// [`compute_joint_jacobians_time_variation`] call.
///
/// For `World` it is `data.jacobian_dot` restricted to the frame's joints. For the frame-origin
/// references the moving point adds `ω × ṗ` terms: `LocalWorldAligned` rows are
/// `[J̇_v + J̇_ω × p + J_ω × ṗ; J̇_ω]` with `ṗ` the frame origin's velocity.
pub fn frame_jacobian_time_variation(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: Reference,
    out: &mut Matrix6xX<f64>,
) {
    let (parent, x_wf) = checked_frame_in_world(model, data, frame, out);
    let p = x_wf.translation;
    // Velocity of the frame origin and angular velocity of the frame, world axes.
    let v_body = data.joint_in_world[parent].act_motion(&data.velocity[parent]);
    let p_dot = v_body.linear + v_body.angular.cross(&p);
    let omega = v_body.angular;
    let r = x_wf.rotation;
    out.fill(0.0);
    for k in crate::data::support_of(model, parent) {
        let jm = model.joint(k);
        for c in jm.idx_v..jm.idx_v + jm.nv() {
            let (w, dw) = (column(&data.jacobian, c), column(&data.jacobian_dot, c));
            let m = match reference {
                Reference::World => dw,
                Reference::LocalWorldAligned => Motion::new(
                    dw.linear + dw.angular.cross(&p) + w.angular.cross(&p_dot),
                    dw.angular,
                ),
                Reference::Local => {
                    // d/dt (Rᵀ x) = Rᵀ (ẋ − ω × x).
                    let lin = w.linear + w.angular.cross(&p);
                    let dlin = dw.linear + dw.angular.cross(&p) + w.angular.cross(&p_dot);
                    let rt = r.inverse();
                    Motion::new(
                        rt * (dlin - omega.cross(&lin)),
                        rt * (dw.angular - omega.cross(&w.angular)),
                    )
                }
            };
            set_column(out, c, &m);
        }
    }
}
