//! The classic DH table of a serial model, derived from its joint axes: what lets a closed-form
//! solver written for DH tables run on a URDF that was never given as one.
//!
//! At `q = 0` every joint axis is a line in the world. Frame `k` (k = 1 … n−1) follows the
//! classic rules: `z_k` along joint `k+1`'s axis, `x_k` along the common normal from joint `k`'s
//! axis to joint `k+1`'s, its origin where that normal meets joint `k+1`'s axis. Special cases:
//! parallel axes take the normal through the previous origin (`d = 0`); intersecting axes take
//! `x_k = ±z_(k−1) × z_k` with the sign nearer `x_(k−1)`; coincident axes keep `x_(k−1)`. Frame 0
//! sits on joint 1's axis at the point nearest the world origin with `x_0 = x_1` (so `θ₁` has no
//! offset); frame n is frame n−1 moved along the last axis to the point nearest the tip frame's
//! origin. The `base` and `tool` transforms take what is left. The table is checked against the
//! model's own forward kinematics before it is returned.

use linkwork_geometry::{Matrix4, Pose, Rotation3, Vector3};

use super::{DhConvention, DhJoint, DhLink, DhTable, TransformSpec};
use crate::error::{Error, Result};
use crate::joint::JointKind;
use crate::model::{Model, RootJoint};

/// Lengths below this (m) and direction components below it count as zero.
const EPS: f64 = 1e-12;

fn not_dh(reason: String) -> Error {
    Error::NotDh(reason)
}

/// Snaps rounding-level values to 0 and angles to the nearest multiple of π/2 within `EPS`, so
/// that exact checks on the derived table (`a = 0`, `α = ±π/2`) see what the geometry is.
fn snap(v: f64) -> f64 {
    let quarter = core::f64::consts::FRAC_PI_2;
    let k = (v / quarter).round();
    if (v - k * quarter).abs() < EPS {
        k * quarter
    } else if v.abs() < EPS {
        0.0
    } else {
        v
    }
}

fn snap_length(v: f64) -> f64 {
    if v.abs() < EPS { 0.0 } else { v }
}

/// The signed angle from `a` to `b` about the unit `axis` (both orthogonal to it).
fn angle_about(a: &Vector3<f64>, b: &Vector3<f64>, axis: &Vector3<f64>) -> f64 {
    a.cross(b).dot(axis).atan2(a.dot(b))
}

/// A frame from its origin, x and z axes (orthonormal).
fn frame_from_axes(origin: Vector3<f64>, x: Vector3<f64>, z: Vector3<f64>) -> Pose {
    let y = z.cross(&x);
    Pose::new(Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[x, y, z])), origin)
}

fn spec(p: &Pose) -> TransformSpec {
    let m: Matrix4<f64> = p.to_matrix4();
    TransformSpec {
        matrix: Some(core::array::from_fn(|r| core::array::from_fn(|c| m[(r, c)]))),
        ..TransformSpec::default()
    }
}

impl DhTable {
    /// The classic DH table, base and tool of the serial chain of `model` ending at frame
    /// `frame`, such that `table.forward(q)` is that frame's world pose for every `q` (checked at
    /// four configurations to 1e-9 m and rad). Joint limits are copied.
    ///
    /// # Errors
    /// [`Error::NotDh`] when the model has a floating base, a joint that is not revolute or
    /// prismatic, joints off the chain to the frame, or the derived table does not reproduce the
    /// model.
    pub fn from_model(model: &Model, frame: usize) -> Result<DhTable> {
        if model.root() != RootJoint::Fixed {
            return Err(not_dh("the model has a floating base".into()));
        }
        let tip = model.frame(frame);
        let chain = model.support(tip.parent_joint);
        if chain.len() + 1 != model.njoints() || chain.is_empty() {
            return Err(not_dh(format!(
                "frame \"{}\" is moved by {} of the model's {} joints: not a serial chain to it",
                tip.name,
                chain.len(),
                model.njoints() - 1
            )));
        }
        // Each joint's axis line at q = 0 (every X_J(0) is the identity for these kinds).
        let mut lines = Vec::with_capacity(chain.len());
        let mut world = Vec::with_capacity(model.njoints());
        world.push(Pose::identity());
        for j in 1..model.njoints() {
            let jm = model.joint(j);
            let x = world[jm.parent] * jm.placement;
            world.push(x);
            let (axis, joint) = match &jm.kind {
                JointKind::Revolute(a) => (a.unit().into_inner(), DhJoint::Revolute),
                JointKind::Prismatic(a) => (a.unit().into_inner(), DhJoint::Prismatic),
                other => {
                    return Err(not_dh(format!("joint \"{}\" is {}", jm.name, other.name())));
                }
            };
            lines.push((x.translation, x.rotation * axis, joint));
        }
        let n = lines.len();
        let tip0 = world[tip.parent_joint] * tip.placement;

        // Frames 1 … n−1 from consecutive axes; frame n on the last axis.
        let mut frames: Vec<Pose> = Vec::with_capacity(n + 1);
        let mut x_prev: Option<Vector3<f64>> = None;
        let mut origin_prev = lines[0].0;
        for k in 1..n {
            let (p0, z0, _) = lines[k - 1];
            let (p1, z1, _) = lines[k];
            let c = z0.cross(&z1);
            let (origin, x) = if c.norm() > EPS {
                // Closest points of the two lines: p0 + t z0 and p1 + s z1.
                let w = p0 - p1;
                let (b, d, e) = (z0.dot(&z1), z0.dot(&w), z1.dot(&w));
                let den = 1.0 - b * b;
                let (t, s) = ((b * e - d) / den, (e - b * d) / den);
                let (foot0, foot1) = (p0 + z0 * t, p1 + z1 * s);
                let gap = foot1 - foot0;
                if gap.norm() > EPS {
                    (foot1, gap.normalize())
                } else {
                    let x = c.normalize();
                    let x = match x_prev {
                        Some(xp) if xp.dot(&x) < 0.0 => -x,
                        _ => x,
                    };
                    (foot1, x)
                }
            } else {
                // Parallel or coincident: the normal through the previous origin.
                let o = p1 + z1 * z1.dot(&(origin_prev - p1));
                let gap = o - origin_prev;
                let gap = gap - z0 * z0.dot(&gap);
                if gap.norm() > EPS {
                    (o, gap.normalize())
                } else {
                    let x = x_prev.unwrap_or_else(|| any_normal(&z0));
                    (o, x)
                }
            };
            frames.push(frame_from_axes(origin, x, z1));
            x_prev = Some(x);
            origin_prev = origin;
        }
        let (p_last, z_last, _) = lines[n - 1];
        let x_last = x_prev.unwrap_or_else(|| any_normal(&z_last));
        let o_last = p_last + z_last * z_last.dot(&(tip0.translation - p_last));
        frames.push(frame_from_axes(o_last, x_last, z_last));
        // Frame 0 on joint 1's axis, nearest the world origin, x along x_1.
        let (p1, z1, _) = lines[0];
        let o0 = p1 + z1 * z1.dot(&(-p1));
        let frame0 = frame_from_axes(o0, frames[0].rotation.matrix().column(0).into_owned(), z1);

        let mut links = Vec::with_capacity(n);
        for k in 0..n {
            let before = if k == 0 { &frame0 } else { &frames[k - 1] };
            let after = &frames[k];
            let (zb, xb) = (
                before.rotation.matrix().column(2).into_owned(),
                before.rotation.matrix().column(0).into_owned(),
            );
            let (za, xa) = (
                after.rotation.matrix().column(2).into_owned(),
                after.rotation.matrix().column(0).into_owned(),
            );
            let delta = after.translation - before.translation;
            let d = snap_length(delta.dot(&zb));
            let a = snap_length(delta.dot(&xa));
            let theta = snap(angle_about(&xb, &xa, &zb));
            let alpha = snap(angle_about(&zb, &za, &xa));
            let jm = model.joint(k + 1);
            let limits = model.lower_limits()[jm.idx_q]..=model.upper_limits()[jm.idx_q];
            let qlim = (limits.start().is_finite() && limits.end().is_finite())
                .then(|| [*limits.start(), *limits.end()]);
            let mut link = match lines[k].2 {
                DhJoint::Revolute => DhLink { offset: theta, ..DhLink::revolute(a, alpha, d) },
                DhJoint::Prismatic => DhLink { d, ..DhLink::prismatic(a, alpha, theta) },
            };
            link.qlim = qlim;
            links.push(link);
        }
        let mut table = DhTable::new(model.name(), DhConvention::Classic, links);
        table.base = Some(spec(&frame0));
        table.tool = Some(spec(&frames[n - 1].inverse_mul(&tip0)));

        // The derived table must be the model.
        let mut q = vec![0.0; n];
        for trial in 0..4 {
            for (i, v) in q.iter_mut().enumerate() {
                *v = if trial == 0 { 0.0 } else { (0.37 * (i + 1) as f64 * trial as f64).sin() };
            }
            let (dt, dr) = table.forward(&q).distance(&model.frame_pose_at(&q, frame));
            if dt > 1e-9 || dr > 1e-9 {
                return Err(not_dh(format!(
                    "the derived table misses the model by {dt:.1e} m, {dr:.1e} rad at q = {q:?}"
                )));
            }
        }
        Ok(table)
    }
}

/// A unit vector orthogonal to the unit `z`.
fn any_normal(z: &Vector3<f64>) -> Vector3<f64> {
    let helper = if z.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    z.cross(&helper).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robots;
    use crate::urdf::UrdfOptions;

    #[test]
    fn derived_tables_reproduce_every_serial_robot() {
        for name in ["puma560", "stanford", "ur5", "panda", "lwr4", "pa10_6c", "scara", "planar3r"]
        {
            let model = robots::load(name, &UrdfOptions::default()).unwrap().model;
            let tool = model.frame_index("tool").unwrap();
            let table = DhTable::from_model(&model, tool).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(table.links.len(), model.nq());
        }
    }

    #[test]
    fn the_puma_wrist_comes_out_spherical() {
        let model = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
        let table = DhTable::from_model(&model, model.frame_index("tool").unwrap()).unwrap();
        let (l4, l5) = (&table.links[3], &table.links[4]);
        assert_eq!((l4.a, l5.a, l5.d), (0.0, 0.0, 0.0));
        assert_eq!(l5.alpha, -l4.alpha);
        assert_eq!(table.links[0].a, 0.0);
    }

    #[test]
    fn trees_and_floating_bases_are_refused() {
        let biped = robots::load("biped", &UrdfOptions::floating()).unwrap().model;
        let err = DhTable::from_model(&biped, biped.frame_index("l_sole").unwrap()).unwrap_err();
        assert!(err.to_string().contains("floating base"), "{err}");
        let biped = robots::load("biped", &UrdfOptions::default()).unwrap().model;
        let err = DhTable::from_model(&biped, biped.frame_index("l_sole").unwrap()).unwrap_err();
        assert!(err.to_string().contains("not a serial chain"), "{err}");
    }
}
