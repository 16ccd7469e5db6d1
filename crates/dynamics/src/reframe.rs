//! CRBA's model in body frames of its own, built once by [`Data::new`](crate::Data::new): the
//! re-framing that the recursion of `crba.rs` reads (see that module's docs for why). It
//! depends on the model and the body inertias only, not on the `Data` it is stored in.

use linkwork_description::{JointAxis, JointKind, Model};
use linkwork_geometry::{Matrix3, Pose, Rotation3, Vector3};

use crate::inertia::BodyInertia;

/// Marks a [`FramedJoint`] on the general path.
pub(crate) const GENERAL: u8 = 3;

/// One joint of CRBA's re-framed model (see the module docs), with the indices the recursion
/// reads, packed so that the backward pass touches this record and no [`Model`] joint.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FramedJoint {
    /// 0, 1, 2: the transform to the parent is a plane rotation about this axis and a
    /// translation; [`GENERAL`] otherwise.
    pub(crate) axis: u8,
    pub(crate) prismatic: bool,
    /// A revolute joint on the plane-rotation path whose q is the angle (not a continuous
    /// joint's `(cos, sin)`), not a root.
    pub(crate) angle: bool,
    /// The joint axis is `sign · e_axis` in the joint's CRBA frame.
    pub(crate) sign: f64,
    /// `(cos α, sin α)` of a constant rotation about the same axis that precedes the joint's.
    pub(crate) offset: (f64, f64),
    /// The placement's translation in the parent's CRBA frame.
    pub(crate) translation: Vector3<f64>,
    pub(crate) parent: usize,
    pub(crate) idx_q: usize,
    pub(crate) nq: usize,
    pub(crate) idx_v: usize,
    pub(crate) nv: usize,
    /// One past the last velocity index of the joint's subtree.
    pub(crate) end: usize,
}

/// CRBA's re-framed model, built once by [`Data::new`].
#[derive(Clone, Debug)]
pub(crate) struct FramedModel {
    /// Per joint, index 0 the universe.
    pub(crate) joints: Vec<FramedJoint>,
    /// The placements in CRBA frames (used on the general path).
    pub(crate) placements: Vec<Pose>,
    /// `C_i`: each CRBA frame's axes in its joint frame (identity on the general path).
    pub(crate) frames: Vec<Matrix3<f64>>,
    /// The body inertias in CRBA frames.
    pub(crate) bodies: Vec<BodyInertia>,
}

impl FramedJoint {
    /// The transform of a plane-rotation revolute joint at the angle of sine and cosine `(s, c)`.
    #[inline(always)]
    pub(crate) fn turned(&self, (s, c): (f64, f64)) -> FramedTransform {
        let s = self.sign * s;
        let (oc, os) = self.offset;
        FramedTransform { cs: (oc * c - os * s, os * c + oc * s), translation: self.translation }
    }
}

/// A plane-rotation joint's transform to its parent in CRBA frames: `(cos, sin)` of the rotation
/// and the translation (general joints keep a [`Pose`] in `Data::crba_pose`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct FramedTransform {
    pub(crate) cs: (f64, f64),
    pub(crate) translation: Vector3<f64>,
}

impl FramedTransform {
    pub(crate) fn identity() -> Self {
        FramedTransform { cs: (1.0, 0.0), translation: Vector3::zeros() }
    }
}

/// `Some(P)` with the exact signed permutation `P` if every entry of `r` is within 1e-15 of 0
/// or ±1 (and the ±1 form a permutation).
fn signed_permutation(r: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let snapped = r.map(|x| {
        if x.abs() <= 1e-15 {
            Some(0.0)
        } else if (x.abs() - 1.0).abs() <= 1e-15 {
            Some(x.signum())
        } else {
            None
        }
    });
    let mut p = Matrix3::zeros();
    for (k, x) in snapped.iter().enumerate() {
        p[k] = (*x)?;
    }
    let ones = |v: nalgebra::MatrixView3x1<'_, f64>| v.iter().filter(|x| x.abs() == 1.0).count();
    (0..3).all(|k| ones(p.column(k)) == 1 && ones(p.row(k).transpose().as_view()) == 1).then_some(p)
}

/// CRBA's re-framed model of `model`, whose body inertias are `body`, with `subtree_v_end`
/// per joint (one past the last velocity index of its subtree).
pub(crate) fn frame_model(
    model: &Model,
    body: &[BodyInertia],
    subtree_v_end: &[usize],
) -> FramedModel {
    let identity = Matrix3::identity();
    let n = model.njoints();
    let mut out = FramedModel {
        joints: Vec::with_capacity(n),
        placements: Vec::with_capacity(n),
        frames: Vec::with_capacity(n),
        bodies: Vec::with_capacity(n),
    };
    for (i, j) in model.joints().iter().enumerate() {
        let parent_frame = if i == 0 { identity } else { out.frames[j.parent] };
        let g = parent_frame.transpose() * j.placement.rotation.matrix();
        let t = parent_frame.transpose() * j.placement.translation;
        let axis = match &j.kind {
            JointKind::Revolute(a) | JointKind::Continuous(a) => coordinate(a),
            JointKind::Prismatic(a) => coordinate(a),
            _ => None,
        };
        let mut framed = FramedJoint {
            axis: GENERAL,
            prismatic: matches!(j.kind, JointKind::Prismatic(_)),
            angle: false,
            sign: 1.0,
            offset: (1.0, 0.0),
            translation: t,
            parent: j.parent,
            idx_q: j.idx_q,
            nq: j.nq(),
            idx_v: j.idx_v,
            nv: j.nv(),
            end: subtree_v_end[i],
        };
        let mut frame = identity;
        match axis {
            // C_i = gᵀ makes the placement rotation the identity; the axis becomes g e_k.
            Some(k)
                if i > 0
                    && let Some(p) = signed_permutation(&g) =>
            {
                let column = p.column(k);
                let along = (0..3).find(|&r| column[r] != 0.0).unwrap_or(k);
                (framed.axis, framed.sign) = (along as u8, column[along]);
                frame = p.transpose();
            }
            // A rotation about the joint's own axis: an angle offset.
            Some(k) if i > 0 && fixes_axis(&g, k) => {
                let (a, b) = ((k + 1) % 3, (k + 2) % 3);
                (framed.axis, framed.offset) = (k as u8, (g[(a, a)], g[(b, a)]));
            }
            _ => {}
        }
        framed.angle =
            framed.axis != GENERAL && !framed.prismatic && framed.nq == 1 && framed.parent != 0;
        out.joints.push(framed);
        out.placements.push(Pose::new(Rotation3::from_matrix_unchecked(g), t));
        out.frames.push(frame);
        // The inertia in frame i' = frame i turned by C_i: X_i'i = (C_iᵀ, 0).
        out.bodies.push(body[i].expressed_in_parent(&Pose::from_rotation(
            Rotation3::from_matrix_unchecked(frame.transpose()),
        )));
    }
    out
}

fn coordinate(a: &JointAxis) -> Option<usize> {
    match a {
        JointAxis::X => Some(0),
        JointAxis::Y => Some(1),
        JointAxis::Z => Some(2),
        JointAxis::Other(_) => None,
    }
}

/// Row and column `k` of `r` are exactly `e_k`.
fn fixes_axis(r: &Matrix3<f64>, k: usize) -> bool {
    (0..3).all(|i| {
        let want = if i == k { 1.0 } else { 0.0 };
        r[(i, k)] == want && r[(k, i)] == want
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Data;
    use linkwork_description::urdf::{UrdfOptions, read_urdf_file};

    /// `(owner, file)`: a fixture of crate directory `owner`.
    fn plane_joints((owner, file): (&str, &str), options: &UrdfOptions) -> (usize, usize) {
        let path = linkwork_testkit::fixture_path(owner, file);
        let model = read_urdf_file(&path, options).unwrap().model;
        let data = Data::new(&model);
        let joints = &data.crba.joints[1..];
        (joints.iter().filter(|j| j.axis != GENERAL).count(), joints.len())
    }

    #[test]
    fn dh_style_and_same_axis_placements_take_the_plane_path() {
        // The Panda's ±90° placements are signed permutations; the UR5's are rotations about
        // the joint axis; Talos's are identities except at the right gripper (a half turn about z,
        // from two rounded quarter turns, before an x axis; the left one's turns cancel) and the
        // free flyer.
        let erd = |file| ("description", file);
        let arm = ("dynamics", "panda_arm.urdf");
        assert_eq!(plane_joints(arm, &UrdfOptions::default()), (7, 7));
        // The fingers slide along y under the hand's −45° turn about z.
        let panda = erd("erd/panda_description/urdf/panda.urdf");
        assert_eq!(plane_joints(panda, &UrdfOptions::default()), (7, 9));
        let ur5 = erd("erd/ur_description/urdf/ur5_robot.urdf");
        assert_eq!(plane_joints(ur5, &UrdfOptions::default()), (6, 6));
        let talos = erd("erd/talos_data/robots/talos_reduced.urdf");
        assert_eq!(plane_joints(talos, &UrdfOptions::floating()), (31, 33));
    }
}
