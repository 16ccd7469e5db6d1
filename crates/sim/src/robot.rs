//! A linkwork `Model` as a rapier multibody (reduced coordinates): one rigid body per model
//! body (fixed joints already merged), the joint frames, limits, damping, friction, armature
//! and mimic couplings of the model, and the URDF's collision shapes.

use linkwork_description::{FrameKind, Geometry, JointKind, Model, RootJoint};
use linkwork_geometry::{Pose, Rotation3, Vector3, rotation};
use rapier3d_f64::prelude::{
    GenericJointBuilder, Group, InteractionGroups, InteractionTestMode, JointAxesMask, JointAxis,
    MassProperties, MultibodyDofCoupling, MultibodyIndex, RigidBodyBuilder, RigidBodyHandle,
};

use crate::convert::{pose_to_glam, to_glam};
use crate::error::{Error, Result};
use crate::physics::{Physics, collider};
use crate::scene::{Shape, Surface};

/// One moving joint of the robot in rapier.
#[derive(Debug, Clone)]
pub(crate) struct SimJoint {
    pub(crate) name: String,
    /// Index in the model's joints.
    pub(crate) model_joint: usize,
    /// The child body (the joint's body) and the body it hangs from.
    pub(crate) body: RigidBodyHandle,
    pub(crate) parent_body: RigidBodyHandle,
    /// Multibody link id of the child body.
    pub(crate) link: usize,
    /// Index of the joint's coordinate in the multibody's generalised velocities.
    pub(crate) dof: usize,
    pub(crate) prismatic: bool,
    /// A continuous joint (no limits; its angle is reported wrapped).
    pub(crate) continuous: bool,
    /// rapier's free axis: `AngX` or `LinX` of the joint frame.
    pub(crate) axis: JointAxis,
    /// The joint axis in the child body's frame (unit).
    pub(crate) axis_in_body: Vector3<f64>,
    /// The effort limit (N·m or N; infinite for none).
    pub(crate) effort_limit: f64,
}

/// One rigid body of the robot: the body a model joint moves (index = model joint index; 0 is
/// the world-fixed base).
#[derive(Debug, Clone)]
pub(crate) struct SimBody {
    /// The link name of the body (the link its joint moves; `world` for a floating model's 0).
    pub(crate) name: String,
    pub(crate) handle: RigidBodyHandle,
}

/// The robot in a rapier world.
pub(crate) struct Robot {
    pub(crate) joints: Vec<SimJoint>,
    pub(crate) bodies: Vec<SimBody>,
    pub(crate) multibody: Option<MultibodyIndex>,
    /// The free-flyer body, if the root floats.
    pub(crate) floating: Option<RigidBodyHandle>,
    /// Collision shapes of meshes that were left out (no file, or unreadable), by link.
    pub(crate) skipped_meshes: Vec<String>,
}

/// `R` with `R · x = axis` (a rotation about the axis' perpendicular, or a half turn about z
/// for `−x`).
fn x_to(axis: &Vector3<f64>) -> Rotation3<f64> {
    Rotation3::rotation_between(&Vector3::x(), axis)
        .unwrap_or_else(|| rotation::rot_z(core::f64::consts::PI))
}

/// What the builder needs beyond the model.
pub(crate) struct RobotOptions<'a> {
    pub(crate) base_pose: Pose,
    pub(crate) collisions: bool,
    pub(crate) limits: bool,
    pub(crate) surface: Surface,
    /// Convex-hull points of resolved mesh files, by file path (read by the caller).
    pub(crate) meshes: &'a crate::builder::MeshLoader,
}

/// Collider user data of robot link `body` (model joint index): the high bit marks the robot.
pub(crate) const ROBOT_TAG: u128 = 1 << 64;

/// The name of body 0: the root link of a fixed-base model, `world` for a floating one.
fn base_name(model: &Model) -> String {
    if model.root() == RootJoint::FreeFlyer {
        return "world".to_owned();
    }
    model
        .frames()
        .iter()
        .find(|f| f.parent_joint == 0 && f.kind == FrameKind::Body)
        .map_or_else(|| "world".to_owned(), |f| f.name.clone())
}

/// A URDF geometry as a simulation shape (`Ok(None)`: a mesh left out, named in `skipped`).
fn shape_of(
    geometry: &Geometry,
    link: &str,
    options: &RobotOptions<'_>,
    skipped: &mut Vec<String>,
) -> Option<Shape> {
    Some(match geometry {
        Geometry::Box { size } => Shape::Box { size: *size },
        Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
        Geometry::Cylinder { radius, length } => {
            Shape::Cylinder { radius: *radius, length: *length }
        }
        Geometry::Capsule { radius, length } => Shape::Capsule { radius: *radius, length: *length },
        Geometry::Mesh(mesh) => {
            let points =
                mesh.resolved.as_deref().and_then(|path| (options.meshes)(path, mesh.scale));
            match points {
                Some(points) if points.len() >= 4 => Shape::ConvexHull { points },
                _ => {
                    skipped.push(format!("{link}: {}", mesh.filename));
                    return None;
                }
            }
        }
    })
}

/// The rigid body of model joint `i` at world pose `pose`.
fn body_of(model: &Model, i: usize, pose: &Pose) -> rapier3d_f64::prelude::RigidBody {
    let builder = if i == 0 {
        RigidBodyBuilder::fixed()
    } else {
        let inertia = &model.joint(i).inertia;
        let m = inertia.inertia_com();
        // Column-major, as glam stores matrices.
        let cols = [
            m[(0, 0)],
            m[(1, 0)],
            m[(2, 0)],
            m[(0, 1)],
            m[(1, 1)],
            m[(2, 1)],
            m[(0, 2)],
            m[(1, 2)],
            m[(2, 2)],
        ];
        let mprops = MassProperties::with_inertia_matrix(
            to_glam(inertia.com()),
            inertia.mass(),
            glamx::DMat3::from_cols_array(&cols),
        );
        RigidBodyBuilder::dynamic().additional_mass_properties(mprops)
    };
    builder.pose(pose_to_glam(pose)).can_sleep(false).user_data(i as u128).build()
}

/// Builds `model` into `physics`.
///
/// # Errors
/// [`Error::Unsupported`] for a planar joint.
pub(crate) fn build(
    physics: &mut Physics,
    model: &Model,
    options: &RobotOptions<'_>,
) -> Result<Robot> {
    let joints = model.joints();
    let links = &model.description().links;
    if let Some(j) = joints.iter().find(|j| matches!(j.kind, JointKind::Planar { .. })) {
        return Err(Error::Unsupported {
            reason: format!(
                "joint \"{}\" of {} is planar; rapier's multibody has no planar joint",
                j.name,
                model.name()
            ),
        });
    }
    // Bodies at the neutral configuration (every joint motion is the identity there).
    let mut world: Vec<Pose> = Vec::with_capacity(joints.len());
    let mut bodies: Vec<SimBody> = Vec::with_capacity(joints.len());
    for (i, j) in joints.iter().enumerate() {
        let pose = if i == 0 { options.base_pose } else { world[j.parent] * j.placement };
        let handle = physics.bodies.insert(body_of(model, i, &pose));
        let name = if i == 0 { base_name(model) } else { links[j.link].name.clone() };
        world.push(pose);
        bodies.push(SimBody { name, handle });
    }
    // Collision shapes, on the body that carries each link's frame.
    let mut skipped_meshes = Vec::new();
    if options.collisions {
        for link in links {
            let Ok(frame) = model.link_frame(&link.name) else { continue };
            let frame = model.frame(frame);
            for c in &link.collisions {
                let Some(shape) = shape_of(&c.geometry, &link.name, options, &mut skipped_meshes)
                else {
                    continue;
                };
                let pose = frame.placement * c.origin.pose();
                let body = frame.parent_joint;
                let tag = ROBOT_TAG | body as u128;
                let mut collider = collider(&shape, &pose, &options.surface, 0.0, tag);
                // Robot links touch the world, never each other (adjacent links' shapes overlap
                // at their joints by design).
                collider.set_collision_groups(InteractionGroups::new(
                    Group::GROUP_1,
                    Group::ALL & !Group::GROUP_1,
                    InteractionTestMode::And,
                ));
                physics.colliders.insert_with_parent(
                    collider,
                    bodies[body].handle,
                    &mut physics.bodies,
                );
            }
        }
    }
    // Joints.
    let mut sim_joints = Vec::new();
    for (i, j) in joints.iter().enumerate().skip(1) {
        let (axis_in_joint, prismatic) = match j.kind {
            JointKind::Revolute(a) | JointKind::Continuous(a) => (a.unit().into_inner(), false),
            JointKind::Prismatic(a) => (a.unit().into_inner(), true),
            _ => continue, // the free-flyer root: a dynamic root body, no joint
        };
        let r = Pose::from_rotation(x_to(&axis_in_joint));
        let (axis, free) = if prismatic {
            (JointAxis::LinX, JointAxesMask::LIN_X)
        } else {
            (JointAxis::AngX, JointAxesMask::ANG_X)
        };
        let mut builder = GenericJointBuilder::new(JointAxesMask::all() & !free)
            .local_frame1(pose_to_glam(&(j.placement * r)))
            .local_frame2(pose_to_glam(&r))
            .contacts_enabled(false);
        let v = j.idx_v;
        let limits = [model.lower_limits()[j.idx_q], model.upper_limits()[j.idx_q]];
        let bounded = options.limits
            && matches!(j.kind, JointKind::Revolute(_) | JointKind::Prismatic(_))
            && (limits[0].is_finite() || limits[1].is_finite());
        if bounded {
            builder = builder.limits(axis, [limits[0].max(-1e9), limits[1].min(1e9)]);
        }
        let parent_body = bodies[j.parent].handle;
        let body = bodies[i].handle;
        physics.multibody_joints.insert(parent_body, body, builder.build(), true).ok_or_else(
            || Error::Unsupported {
                reason: format!(
                    "rapier refused joint \"{}\" of {} (a loop?)",
                    j.name,
                    model.name()
                ),
            },
        )?;
        sim_joints.push(SimJoint {
            name: j.name.clone(),
            model_joint: i,
            body,
            parent_body,
            link: 0,
            dof: 0,
            prismatic,
            continuous: matches!(j.kind, JointKind::Continuous(_)),
            axis,
            axis_in_body: axis_in_joint,
            effort_limit: model.effort_limits()[v],
        });
    }
    let floating = (model.root() == RootJoint::FreeFlyer).then(|| bodies[1].handle);
    let mut robot = Robot { joints: sim_joints, bodies, multibody: None, floating, skipped_meshes };
    finish_multibody(physics, model, &mut robot)?;
    Ok(robot)
}

/// Finds each joint's multibody link and coordinate, and sets the model's damping (rapier's
/// default of 0.1 on angular coordinates zeroed), armature, dry friction and mimic couplings.
fn finish_multibody(physics: &mut Physics, model: &Model, robot: &mut Robot) -> Result<()> {
    let Some(first) = robot.joints.first() else { return Ok(()) };
    let Some(id) = physics.multibody_joints.rigid_body_link(first.body).copied() else {
        return Ok(());
    };
    robot.multibody = Some(id.multibody);
    for joint in &mut robot.joints {
        let link = physics.multibody_joints.rigid_body_link(joint.body).copied();
        let Some(link) = link.filter(|l| l.multibody == id.multibody) else {
            return Err(Error::Unsupported {
                reason: format!(
                    "joint \"{}\" of {} is not in the robot's multibody (a disconnected tree?)",
                    joint.name,
                    model.name()
                ),
            });
        };
        joint.link = link.id;
    }
    let Some(mb) = physics.multibody_joints.get_multibody_mut(id.multibody) else {
        return Ok(());
    };
    mb.forward_kinematics(&physics.bodies, true);
    for joint in &mut robot.joints {
        joint.dof = mb.link(joint.link).map_or(0, |l| l.assembly_id());
    }
    mb.damping_mut().fill(0.0);
    for joint in &robot.joints {
        let v = model.joint(joint.model_joint).idx_v;
        mb.damping_mut()[joint.dof] = model.damping()[v];
        mb.armature_mut()[joint.dof] = model.armature()[v];
        mb.frictions_mut()[joint.dof] = model.friction()[v];
    }
    for mimic in model.mimics() {
        let find = |m: usize| robot.joints.iter().find(|j| j.model_joint == m);
        let (Some(follower), Some(leader)) = (find(mimic.joint), find(mimic.target)) else {
            continue;
        };
        let axis_index = |j: &SimJoint| j.axis as usize;
        mb.add_dof_coupling(MultibodyDofCoupling {
            link1: leader.link,
            dof1: 0,
            axis1: axis_index(leader),
            link2: follower.link,
            dof2: 0,
            axis2: axis_index(follower),
            coeff: mimic.multiplier,
            offset: mimic.offset,
        });
    }
    mb.update_rigid_bodies(&mut physics.bodies, true);
    Ok(())
}
