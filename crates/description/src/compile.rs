//! Compiling a validated [`RobotDescription`] into a [`Model`]: joint order, placements, merged
//! inertias, frames and limits.

use std::collections::BTreeMap;

use linkwork_geometry::{Inertia, Pose, Unit, Vector3};

use crate::description::{JointType, RobotDescription};
use crate::error::{Warning, WarningKind};
use crate::joint::{JointAxis, JointKind, planar_basis};
use crate::model::{Frame, FrameKind, JointModel, MimicJoint, Model, RootJoint};
use crate::validate::{At, Locate};

/// Standard gravity, m/s².
pub(crate) const STANDARD_GRAVITY: f64 = 9.81;

struct Builder<'a> {
    d: &'a RobotDescription,
    /// For each link, its child joints sorted by name (urdfdom's order, hence Pinocchio's).
    children: Vec<Vec<usize>>,
    link_index: BTreeMap<&'a str, usize>,
    joints: Vec<JointModel>,
    frames: Vec<Frame>,
    link_frames: Vec<usize>,
    /// Model joint index of each description joint (moving ones only).
    model_joint: Vec<Option<usize>>,
    nq: usize,
    nv: usize,
}

fn link_inertia(d: &RobotDescription, link: usize) -> Inertia {
    d.links[link].inertial.as_ref().map(|i| i.spatial()).unwrap_or_default()
}

fn kind_of(joint_type: JointType, axis: [f64; 3]) -> Option<JointKind> {
    let raw = Vector3::from(axis);
    // Scaled by the largest component first so that huge or tiny axes normalise exactly;
    // validation guarantees a non-zero, finite axis for the joint types that use one.
    let largest = raw.amax();
    let unit = if largest > 0.0 { Unit::new_normalize(raw / largest) } else { Vector3::x_axis() };
    let axis = JointAxis::from_unit(unit);
    Some(match joint_type {
        JointType::Fixed => return None,
        JointType::Revolute => JointKind::Revolute(axis),
        JointType::Continuous => JointKind::Continuous(axis),
        JointType::Prismatic => JointKind::Prismatic(axis),
        JointType::Planar => JointKind::Planar { basis: planar_basis(&unit) },
        JointType::Floating => JointKind::FreeFlyer,
    })
}

impl Builder<'_> {
    fn add_joint(
        &mut self,
        name: String,
        kind: JointKind,
        parent: usize,
        placement: Pose,
        link: usize,
        urdf_joint: Option<usize>,
    ) -> usize {
        let j = JointModel {
            name,
            kind,
            parent,
            placement,
            inertia: link_inertia(self.d, link),
            idx_q: self.nq,
            idx_v: self.nv,
            link,
            urdf_joint,
        };
        self.nq += kind.nq();
        self.nv += kind.nv();
        self.joints.push(j);
        self.joints.len() - 1
    }

    fn add_frame(
        &mut self,
        name: &str,
        kind: FrameKind,
        parent_joint: usize,
        parent_frame: usize,
        placement: Pose,
    ) -> usize {
        self.frames.push(Frame {
            name: name.to_owned(),
            kind,
            parent_joint,
            parent_frame,
            placement,
        });
        self.frames.len() - 1
    }

    /// Visits the subtree below `link`, whose frame is `x_j_link` in the frame of model joint `j`
    /// and whose body frame is `link_frame`: depth first, each link's child joints in the order
    /// of `children` (a child's whole subtree before its next sibling). Iterative, with an
    /// explicit stack, so that a chain of any length is compiled without deep recursion.
    fn visit(&mut self, link: usize, j: usize, x_j_link: Pose, link_frame: usize) {
        let d = self.d;
        // (link, its model joint, its pose in that joint's frame, its body frame, next child).
        let mut stack = vec![(link, j, x_j_link, link_frame, 0_usize)];
        while let Some(top) = stack.last_mut() {
            let (link, j, x_j_link, link_frame, next) = *top;
            let Some(&u) = self.children[link].get(next) else {
                stack.pop();
                continue;
            };
            top.4 += 1;
            let uj = &d.joints[u];
            let child = self.link_index[uj.child.as_str()];
            let x_j_joint = x_j_link * uj.origin.pose();
            match kind_of(uj.joint_type, uj.axis) {
                None => {
                    let f =
                        self.add_frame(&uj.name, FrameKind::FixedJoint, j, link_frame, x_j_joint);
                    let body = self.add_frame(&uj.child, FrameKind::Body, j, f, x_j_joint);
                    self.link_frames[child] = body;
                    // The child body is rigidly part of joint j's body: merge its inertia.
                    let merged =
                        self.joints[j].inertia + x_j_joint.act_inertia(&link_inertia(d, child));
                    self.joints[j].inertia = merged;
                    stack.push((child, j, x_j_joint, body, 0));
                }
                Some(kind) => {
                    let k = self.add_joint(uj.name.clone(), kind, j, x_j_joint, child, Some(u));
                    self.model_joint[u] = Some(k);
                    let f =
                        self.add_frame(&uj.name, FrameKind::Joint, k, link_frame, Pose::identity());
                    let body = self.add_frame(&uj.child, FrameKind::Body, k, f, Pose::identity());
                    self.link_frames[child] = body;
                    stack.push((child, k, Pose::identity(), body, 0));
                }
            }
        }
    }
}

/// Compiles a description that passed validation.
pub(crate) fn compile(description: RobotDescription, root: RootJoint) -> Model {
    let d = &description;
    let link_index: BTreeMap<&str, usize> =
        d.links.iter().enumerate().map(|(i, l)| (l.name.as_str(), i)).collect();
    let mut children = vec![Vec::new(); d.links.len()];
    let mut has_parent = vec![false; d.links.len()];
    for (u, j) in d.joints.iter().enumerate() {
        children[link_index[j.parent.as_str()]].push(u);
        has_parent[link_index[j.child.as_str()]] = true;
    }
    for c in &mut children {
        c.sort_by(|&a, &b| d.joints[a].name.as_bytes().cmp(d.joints[b].name.as_bytes()));
    }
    let root_link = has_parent.iter().position(|p| !p).unwrap_or(0);
    let mut b = Builder {
        d,
        children,
        link_index,
        joints: Vec::new(),
        frames: Vec::new(),
        link_frames: vec![0; d.links.len()],
        model_joint: vec![None; d.joints.len()],
        nq: 0,
        nv: 0,
    };
    // Joint 0, the universe, carries the fixed root's inertia (which dynamics ignores).
    let universe = JointModel {
        name: "universe".to_owned(),
        kind: JointKind::Universe,
        parent: 0,
        placement: Pose::identity(),
        inertia: Inertia::zero(),
        idx_q: 0,
        idx_v: 0,
        link: root_link,
        urdf_joint: None,
    };
    b.joints.push(universe);
    b.add_frame("universe", FrameKind::FixedJoint, 0, 0, Pose::identity());
    let root_name = d.links[root_link].name.clone();
    match root {
        RootJoint::Fixed => {
            b.joints[0].inertia = link_inertia(d, root_link);
            let body = b.add_frame(&root_name, FrameKind::Body, 0, 0, Pose::identity());
            b.link_frames[root_link] = body;
            b.visit(root_link, 0, Pose::identity(), body);
        }
        RootJoint::FreeFlyer => {
            let k = b.add_joint(
                "root_joint".to_owned(),
                JointKind::FreeFlyer,
                0,
                Pose::identity(),
                root_link,
                None,
            );
            let f = b.add_frame("root_joint", FrameKind::Joint, k, 0, Pose::identity());
            let body = b.add_frame(&root_name, FrameKind::Body, k, f, Pose::identity());
            b.link_frames[root_link] = body;
            b.visit(root_link, k, Pose::identity(), body);
        }
    }

    let (nq, nv) = (b.nq, b.nv);
    let mut lower = vec![0.0; nq];
    let mut upper = vec![0.0; nq];
    let mut velocity_limit = vec![f64::INFINITY; nv];
    let mut effort_limit = vec![f64::INFINITY; nv];
    let mut damping = vec![0.0; nv];
    let mut friction = vec![0.0; nv];
    for j in &b.joints {
        let urdf = j.urdf_joint.map(|u| &d.joints[u]);
        let limit = urdf.and_then(|u| u.limit);
        // `lower > upper` means "no limit" in Bullet's files (a warning of validation).
        let (lo, hi) = match limit {
            Some(l) if l.lower <= l.upper => (l.lower, l.upper),
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        };
        let (rq, rv) = (j.idx_q..j.idx_q + j.nq(), j.idx_v..j.idx_v + j.nv());
        j.kind.q_bounds(lo, hi, &mut lower[rq.clone()], &mut upper[rq]);
        if let (Some(l), 1) = (limit, j.nv()) {
            velocity_limit[j.idx_v] = l.velocity;
            effort_limit[j.idx_v] = l.effort;
        }
        if let Some(dy) = urdf.and_then(|u| u.dynamics) {
            // Negative values are a warning of validation; the model takes zero.
            for k in rv {
                damping[k] = dy.damping.max(0.0);
                friction[k] = dy.friction.max(0.0);
            }
        }
    }

    let joint_index: BTreeMap<String, usize> =
        b.joints.iter().enumerate().map(|(i, j)| (j.name.clone(), i)).collect();
    let description_index: BTreeMap<&str, usize> =
        d.joints.iter().enumerate().map(|(u, j)| (j.name.as_str(), u)).collect();
    let mimics = d
        .joints
        .iter()
        .enumerate()
        .filter_map(|(u, j)| {
            let m = j.mimic.as_ref()?;
            let target_u = *description_index.get(m.joint.as_str())?;
            Some(MimicJoint {
                joint: b.model_joint[u]?,
                target: b.model_joint[target_u]?,
                multiplier: m.multiplier,
                offset: m.offset,
            })
        })
        .collect();
    let mut subtree_end: Vec<usize> = (1..=b.joints.len()).collect();
    for i in (1..b.joints.len()).rev() {
        let p = b.joints[i].parent;
        subtree_end[p] = subtree_end[p].max(subtree_end[i]);
    }
    let (joints, frames, link_frames) = (b.joints, b.frames, b.link_frames);
    Model {
        root,
        joints,
        frames,
        nq,
        nv,
        lower,
        upper,
        velocity_limit,
        effort_limit,
        damping,
        friction,
        armature: vec![0.0; nv],
        gravity: Vector3::new(0.0, 0.0, -STANDARD_GRAVITY),
        mimics,
        subtree_end,
        joint_index,
        link_frames,
        description,
    }
}

/// Relative size below which the inertia a joint moves counts as none: a fraction of the largest
/// one in the model.
const NO_INERTIA: f64 = 1e-12;

/// The inertia each joint's degrees of freedom move, at the neutral configuration: the diagonal
/// of the mass matrix there, per joint (kg or kg·m²). A free flyer gives its mass and the
/// smallest principal moment of the whole robot about its centre of mass.
fn moved_inertia(model: &Model) -> Vec<Vec<f64>> {
    let joints = &model.joints;
    let mut composite: Vec<Inertia> = joints.iter().map(|j| j.inertia).collect();
    for i in (1..joints.len()).rev() {
        let moved = joints[i].placement.act_inertia(&composite[i]);
        let p = joints[i].parent;
        composite[p] = composite[p] + moved;
    }
    joints
        .iter()
        .zip(&composite)
        .map(|(j, c)| {
            let about_axis = |a: &Vector3<f64>| a.dot(&(c.inertia_origin() * a));
            match &j.kind {
                JointKind::Universe => Vec::new(),
                JointKind::Revolute(a) | JointKind::Continuous(a) => {
                    vec![about_axis(&a.unit().into_inner())]
                }
                JointKind::Prismatic(_) => vec![c.mass()],
                JointKind::Planar { basis } => {
                    vec![c.mass(), c.mass(), about_axis(&(basis.matrix() * Vector3::z()))]
                }
                JointKind::FreeFlyer => {
                    let smallest = c
                        .inertia_com()
                        .symmetric_eigenvalues()
                        .iter()
                        .fold(f64::INFINITY, |m, &x| m.min(x));
                    vec![c.mass(), smallest]
                }
            }
        })
        .collect()
}

/// Warnings about what the compiled tree means for dynamics: joints that move no mass or
/// inertia along their motion (a massless leaf link on a moving joint), which make the mass
/// matrix singular. A robot with no inertia at all (a kinematic-only description) gets one
/// warning instead of one per joint.
pub(crate) fn inertia_warnings(model: &Model, at: &dyn Locate) -> Vec<Warning> {
    if model.nv == 0 {
        return Vec::new();
    }
    let moved = moved_inertia(model);
    // Values that overflow (inertias near f64::MAX carried far) cannot be judged; they are left
    // out, here and below.
    let largest = moved.iter().flatten().filter(|x| x.is_finite()).fold(0.0_f64, |m, &x| m.max(x));
    if largest <= 0.0 && moved.iter().flatten().all(|x| x.is_finite()) {
        let element = format!("robot \"{}\"", model.name());
        let message = "has no mass or inertia anywhere it moves: it is a kinematic-only \
                       description, without dynamics"
            .to_owned();
        return vec![Warning::new(WarningKind::NoInertia, element, at.robot_line(), message)];
    }
    let d = &model.description;
    let mut warnings = Vec::new();
    for (j, m) in model.joints.iter().zip(&moved) {
        let Some((k, &least)) = m.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)) else {
            continue;
        };
        if least > NO_INERTIA * largest || !m.iter().all(|x| x.is_finite()) {
            continue;
        }
        let place = match j.urdf_joint {
            Some(u) => At::joint(u, &d.joints[u].name).locate(at),
            None => (format!("joint \"{}\"", j.name), at.robot_line()),
        };
        let message = match j.kind {
            JointKind::FreeFlyer => format!(
                "moves a robot with no mass or no rotational inertia (mass {:e} kg, smallest principal moment {:e} kg·m²)",
                m[0], m[1]
            ),
            _ => format!(
                "moves link \"{}\", which with everything attached to it has no mass or inertia along the joint's motion (M[{1}][{1}] = {least:e} at the neutral configuration)",
                d.links[j.link].name,
                j.idx_v + k
            ),
        };
        warnings.push(Warning::new(WarningKind::NoInertia, place.0, place.1, message));
    }
    warnings
}
