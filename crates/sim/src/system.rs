//! `RapierSystem`: the robot as a rapier multibody in a world with ground and objects, behind
//! linkwork-control's [`System`] interface.

use linkwork_description::Model;
use linkwork_geometry::{Pose, Vector3};
use rapier3d_f64::prelude::{ColliderHandle, RigidBodyBuilder, RigidBodyHandle};

use crate::builder::{DriveGains, SimBuilder};
use crate::contacts::{ContactPoint, GROUND_TAG, OBJECT_TAG, Owner};
use crate::convert::{from_glam, pose_from_glam, pose_to_glam, to_glam};
use crate::error::{Error, Result};
use crate::physics::{Physics, collider};
use crate::robot::{Robot, RobotOptions, SimJoint, build};

/// Positions beyond this (m) count as a body that left the world: an unstable simulation.
pub(crate) const WORLD_BOUND: f64 = 1e6;

/// The state interfaces of a floating base, after `root_joint/`.
pub const BASE_INTERFACES: [&str; 13] = [
    "position.x",
    "position.y",
    "position.z",
    "orientation.x",
    "orientation.y",
    "orientation.z",
    "orientation.w",
    "linear_velocity.x",
    "linear_velocity.y",
    "linear_velocity.z",
    "angular_velocity.x",
    "angular_velocity.y",
    "angular_velocity.z",
];

/// The state interfaces of an IMU, after `<name>/`.
pub const IMU_INTERFACES: [&str; 10] = [
    "orientation.x",
    "orientation.y",
    "orientation.z",
    "orientation.w",
    "angular_velocity.x",
    "angular_velocity.y",
    "angular_velocity.z",
    "linear_acceleration.x",
    "linear_acceleration.y",
    "linear_acceleration.z",
];

/// A contact wrench sensor: the contact forces on one robot body about a link frame.
pub(crate) struct ContactSensor {
    pub(crate) link: String,
    /// Model joint (body) index.
    pub(crate) body: usize,
    /// `X_J_L`: the link frame in the body's joint frame.
    pub(crate) placement: Pose,
    /// Sum over the period's steps of the force (N, world) and torque about the body frame's
    /// origin (N·m, world), and the number of steps summed.
    pub(crate) force: Vector3<f64>,
    pub(crate) torque: Vector3<f64>,
    pub(crate) steps: usize,
}

pub(crate) struct Imu {
    pub(crate) name: String,
    pub(crate) body: usize,
    pub(crate) placement: Pose,
    /// World velocity of the IMU's origin at the last read (m/s), and the time of that read.
    pub(crate) last_velocity: Option<(Vector3<f64>, f64)>,
    pub(crate) acceleration: Vector3<f64>,
}

/// A robot (and its scene) simulated by rapier, with per joint the state interfaces
/// `position` (rad or m; a continuous joint's angle in (−π, π]), `velocity`, `effort` (the
/// effort applied: the clamped command in effort mode, the drive's in position and velocity
/// modes) and the command interfaces `position`, `velocity` (rapier's force-based joint motor
/// with the [`DriveGains`], clamped to the joint's effort limit) and `effort` (N·m or N:
/// equal and opposite torques — forces for a prismatic joint — on the joint's two bodies,
/// clamped to the effort limit); a floating base's [`BASE_INTERFACES`] (`root_joint/…`: the
/// base frame's position and orientation in the world, its origin's linear and its angular
/// velocity in the world); each contact sensor's six [`WRENCH_INTERFACES`](linkwork_control::WRENCH_INTERFACES) and each IMU's
/// [`IMU_INTERFACES`].
///
/// Each `write` advances the world by exactly `substeps` physics steps of `period / substeps`:
/// simulated time only, no wall clock, so a run is a function of its inputs (bitwise).
pub struct RapierSystem {
    pub(crate) name: String,
    pub(crate) model: Model,
    pub(crate) physics: Physics,
    pub(crate) robot: Robot,
    pub(crate) substeps: usize,
    pub(crate) gains: Vec<DriveGains>,
    /// Per joint: position, velocity, effort command active.
    pub(crate) modes: Vec<[bool; 3]>,
    /// Per joint: the effort applied in effort mode (clamped), N·m or N.
    pub(crate) effort: Vec<f64>,
    /// Per joint: the drive's position and velocity targets of this tick.
    pub(crate) targets: Vec<[f64; 2]>,
    /// Whether a drive was on (the multibody's motors set) at the last tick.
    pub(crate) drives_on: bool,
    /// Whether efforts were applied at the last physics step.
    pub(crate) forces_on: bool,
    pub(crate) objects: Vec<(String, RigidBodyHandle)>,
    /// Grasps: the objects held, their colliders on a robot body.
    pub(crate) attached: Vec<Held>,
    pub(crate) sensors: Vec<ContactSensor>,
    pub(crate) imus: Vec<Imu>,
    /// Joint force–torque sensors, if any.
    pub(crate) ft: Option<crate::ft::JointSensors>,
    pub(crate) contacts: Vec<ContactPoint>,
    pub(crate) tick: u64,
    pub(crate) time: f64,
    /// The last physics step length (s).
    pub(crate) step_dt: f64,
    // Scratch, sized once.
    pub(crate) displacement: Vec<f64>,
}

/// A grasped object: its colliders moved onto a robot body.
pub(crate) struct Held {
    /// Index into `objects`.
    pub(crate) object: usize,
    /// The robot body carrying it.
    pub(crate) body: RigidBodyHandle,
    /// `X_B_O`: the object's frame in the body's.
    pub(crate) x_b_o: Pose,
    pub(crate) colliders: Vec<ColliderHandle>,
}

fn unknown(kind: &'static str, name: &str, owner: &str, known: &[String]) -> Error {
    Error::Unknown {
        kind,
        name: name.to_owned(),
        owner: owner.to_owned(),
        known: known.iter().take(8).cloned().collect::<Vec<_>>().join(", "),
    }
}

impl RapierSystem {
    /// A builder for `model`: see [`SimBuilder`].
    pub fn builder(model: Model) -> SimBuilder {
        SimBuilder::new(model)
    }

    pub(crate) fn from_builder(b: SimBuilder) -> Result<Self> {
        let model = b.model;
        let mut physics = Physics::new(model.gravity(), b.solver_iterations);
        let no_meshes = |_: &std::path::Path, _: Option<[f64; 3]>| None;
        let loader: &crate::builder::MeshLoader = match &b.meshes {
            Some(f) => f.as_ref(),
            None => &no_meshes,
        };
        let options = RobotOptions {
            base_pose: b.base_pose,
            collisions: b.robot_collisions,
            limits: b.joint_limits,
            surface: b.robot_surface,
            meshes: loader,
        };
        let robot = build(&mut physics, &model, &options)?;
        let joint_names: Vec<String> = robot.joints.iter().map(|j| j.name.clone()).collect();
        let mut gains = vec![b.gains; robot.joints.len()];
        for (joint, g) in &b.joint_gains {
            let k = joint_names
                .iter()
                .position(|n| n == joint)
                .ok_or_else(|| unknown("joint", joint, model.name(), &joint_names))?;
            gains[k] = *g;
        }
        if let Some(ground) = &b.ground {
            let plane = rapier3d_f64::prelude::ColliderBuilder::halfspace(
                linkwork_geometry::Unit::new_unchecked(glamx::DVec3::Z),
            )
            .translation(glamx::DVec3::new(0.0, 0.0, ground.height))
            .friction(ground.surface.friction)
            .restitution(ground.surface.restitution)
            .user_data(GROUND_TAG)
            .build();
            physics.colliders.insert(plane);
        }
        let mut objects = Vec::new();
        for (i, o) in b.objects.iter().enumerate() {
            let body = if o.mass > 0.0 {
                RigidBodyBuilder::dynamic().linvel(to_glam(&o.velocity))
            } else {
                RigidBodyBuilder::fixed()
            };
            let handle = physics.bodies.insert(body.pose(pose_to_glam(&o.pose)).build());
            let c =
                collider(&o.shape, &Pose::identity(), &o.surface, o.mass, OBJECT_TAG | i as u128);
            physics.colliders.insert_with_parent(c, handle, &mut physics.bodies);
            objects.push((o.name.clone(), handle));
        }
        let link_names: Vec<String> =
            model.description().links.iter().map(|l| l.name.clone()).collect();
        let link_placement = |link: &str| -> Result<(usize, Pose)> {
            let frame = model
                .link_frame(link)
                .map_err(|_| unknown("link", link, model.name(), &link_names))?;
            let f = model.frame(frame);
            Ok((f.parent_joint, f.placement))
        };
        let mut sensors = Vec::new();
        for link in &b.contact_sensors {
            let (body, placement) = link_placement(link)?;
            sensors.push(ContactSensor {
                link: link.clone(),
                body,
                placement,
                force: Vector3::zeros(),
                torque: Vector3::zeros(),
                steps: 0,
            });
        }
        let mut imus = Vec::new();
        for spec in &b.imus {
            let (body, placement) = link_placement(&spec.link)?;
            imus.push(Imu {
                name: spec.name.clone(),
                body,
                placement,
                last_velocity: None,
                acceleration: Vector3::zeros(),
            });
        }
        // rapier applies new bodies' mass properties (and colliders) at the next step: a step of
        // zero length does that without moving anything, so that the first tick's forces are
        // applied about the true centres of mass.
        physics.step(0.0);
        let mut ft_sensors = Vec::new();
        for (name, joint) in &b.force_torque {
            let sim_joints: Vec<String> = robot.joints.iter().map(|j| j.name.clone()).collect();
            let index = robot
                .joints
                .iter()
                .find(|j| j.name == *joint)
                .map(|j| j.model_joint)
                .ok_or_else(|| unknown("moving joint", joint, model.name(), &sim_joints))?;
            ft_sensors.push((name.clone(), index));
        }
        let ft = (!ft_sensors.is_empty()).then(|| crate::ft::JointSensors::new(&model, ft_sensors));
        let n = robot.joints.len();
        let ndofs = physics.multibody_joints.multibodies().map(|m| m.ndofs()).max().unwrap_or(0);
        Ok(RapierSystem {
            name: model.name().to_owned(),
            physics,
            robot,
            substeps: b.substeps,
            gains,
            modes: vec![[false; 3]; n],
            effort: vec![0.0; n],
            targets: vec![[0.0; 2]; n],
            drives_on: false,
            forces_on: false,
            objects,
            attached: Vec::new(),
            sensors,
            imus,
            ft,
            contacts: Vec::new(),
            tick: 0,
            time: 0.0,
            step_dt: 0.0,
            displacement: vec![0.0; ndofs],
            model,
        })
    }

    /// The model simulated.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The exposed joints' names, in interface order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.robot.joints.iter().map(|j| j.name.as_str())
    }

    /// Control ticks simulated so far (`write` calls).
    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// Simulated time (s): the sum of the periods written.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The URDF mesh collision shapes left out (`link: filename`), for want of a mesh loader or
    /// of the file.
    pub fn skipped_meshes(&self) -> &[String] {
        &self.robot.skipped_meshes
    }

    /// The contact points of the last physics step (each point twice: once per body).
    pub fn contacts(&self) -> &[ContactPoint] {
        &self.contacts
    }

    /// The names of the bodies that contacts name, for a [`Recorder`](crate::Recorder).
    pub fn owner_names(&self) -> crate::OwnerNames {
        crate::OwnerNames {
            robot: self.robot.bodies.iter().map(|b| b.name.clone()).collect(),
            objects: self.objects.iter().map(|o| o.0.clone()).collect(),
        }
    }

    /// Column names of [`contact_forces`](Self::contact_forces): `contact/<body>/force.x|y|z`
    /// per robot body (model joint order; the base first) and per scene object.
    pub fn contact_force_columns(&self) -> Vec<String> {
        let bodies = self.robot.bodies.iter().map(|b| b.name.as_str());
        let objects = self.objects.iter().map(|o| o.0.as_str());
        bodies
            .chain(objects)
            .flat_map(|b| ["x", "y", "z"].map(|a| format!("contact/{b}/force.{a}")))
            .collect()
    }

    /// The total contact force on each robot body and scene object over the last physics step
    /// (N, world; 3 per body, in the order of
    /// [`contact_force_columns`](Self::contact_force_columns)) into `out`.
    ///
    /// # Panics
    /// If `out` has not 3 × (bodies + objects) entries.
    pub fn contact_forces(&self, out: &mut [f64]) {
        let robot = self.robot.bodies.len();
        assert_eq!(out.len(), 3 * (robot + self.objects.len()), "contact_forces: out's length");
        out.fill(0.0);
        for c in &self.contacts {
            let slot = match c.on {
                Owner::Robot(i) => i,
                Owner::Object(i) => robot + i,
                Owner::Ground => continue,
            };
            for (o, f) in out[3 * slot..3 * slot + 3].iter_mut().zip(c.force.iter()) {
                *o += f;
            }
        }
    }

    /// The name of a contact's body.
    pub fn owner_name(&self, owner: Owner) -> &str {
        match owner {
            Owner::Robot(i) => self.robot.bodies.get(i).map_or("?", |b| b.name.as_str()),
            Owner::Object(i) => self.objects.get(i).map_or("?", |o| o.0.as_str()),
            Owner::Ground => "ground",
        }
    }

    /// `X_W_O`: the pose of scene object `name` (held: where the link carries it).
    ///
    /// # Errors
    /// [`Error::Unknown`] for an object the scene lacks.
    pub fn object_pose(&self, name: &str) -> Result<Pose> {
        let handle = self.object(name)?;
        let index = self.objects.iter().position(|o| o.1 == handle).unwrap_or(0);
        if let Some(held) = self.attached.iter().find(|a| a.object == index) {
            return Ok(pose_from_glam(self.physics.bodies[held.body].position()) * held.x_b_o);
        }
        Ok(pose_from_glam(self.physics.bodies[handle].position()))
    }

    /// The linear velocity of scene object `name`'s centre of mass (m/s, world).
    ///
    /// # Errors
    /// [`Error::Unknown`] for an object the scene lacks.
    pub fn object_velocity(&self, name: &str) -> Result<Vector3<f64>> {
        let handle = self.object(name)?;
        Ok(from_glam(self.physics.bodies[handle].linvel()))
    }

    fn object(&self, name: &str) -> Result<RigidBodyHandle> {
        self.objects.iter().find(|o| o.0 == name).map(|o| o.1).ok_or_else(|| {
            let names: Vec<String> = self.objects.iter().map(|o| o.0.clone()).collect();
            unknown("object", name, "the scene", &names)
        })
    }

    /// A grasp: scene object `object` becomes part of link `link`'s body where they are now —
    /// its collider (with its mass and inertia) moves onto the link, so the multibody carries
    /// it exactly (no constraint to solve) — until [`release`](Self::release).
    ///
    /// # Errors
    /// [`Error::Unknown`] for an object or link the world lacks, [`Error::Invalid`] for an
    /// object already held or a fixed one (mass 0).
    pub fn grasp(&mut self, object: &str, link: &str) -> Result<()> {
        let handle = self.object(object)?;
        let index = self.objects.iter().position(|o| o.1 == handle).unwrap_or(0);
        let what = || format!("object \"{object}\"");
        if self.attached.iter().any(|a| a.object == index) {
            return Err(Error::Invalid { what: what(), reason: "is already held".into() });
        }
        if !self.physics.bodies[handle].is_dynamic() {
            return Err(Error::Invalid {
                what: what(),
                reason: "is fixed to the world (mass 0) and cannot be grasped".into(),
            });
        }
        // The link's name checked (an unknown one is named with the links there are).
        self.link_pose(link)?;
        let frame = self
            .model
            .link_frame(link)
            .map_err(|e| Error::Invalid { what: format!("link {link}"), reason: e.to_string() })?;
        let body = self.model.frame(frame).parent_joint;
        let body_handle = self.robot.bodies[body].handle;
        let x_b_o =
            self.body_pose(body).inverse() * pose_from_glam(self.physics.bodies[handle].position());
        let colliders: Vec<ColliderHandle> = self.physics.bodies[handle].colliders().to_vec();
        for c in &colliders {
            let Some(collider) = self.physics.colliders.get_mut(*c) else { continue };
            let x_o_c = collider.position_wrt_parent().map_or(Pose::identity(), pose_from_glam);
            collider.set_position_wrt_parent(pose_to_glam(&(x_b_o * x_o_c)));
            self.physics.colliders.set_parent(*c, Some(body_handle), &mut self.physics.bodies);
        }
        self.physics.bodies[handle].set_enabled(false);
        self.attached.push(Held { object: index, body: body_handle, x_b_o, colliders });
        Ok(())
    }

    /// Lets go of scene object `object` held by [`grasp`](Self::grasp): it is a free body
    /// again where it is, moving as the link's point there moved.
    ///
    /// # Errors
    /// [`Error::Unknown`] for an object the scene lacks, [`Error::Invalid`] for one not held.
    pub fn release(&mut self, object: &str) -> Result<()> {
        let handle = self.object(object)?;
        let index = self.objects.iter().position(|o| o.1 == handle).unwrap_or(0);
        let Some(k) = self.attached.iter().position(|a| a.object == index) else {
            return Err(Error::Invalid {
                what: format!("object \"{object}\""),
                reason: "is not held".into(),
            });
        };
        let held = self.attached.swap_remove(k);
        let link = &self.physics.bodies[held.body];
        let x_w_o = pose_from_glam(link.position()) * held.x_b_o;
        let linvel = link.velocity_at_point(to_glam(&x_w_o.translation));
        let angvel = link.angvel();
        let x_o_b = held.x_b_o.inverse();
        for c in &held.colliders {
            let Some(collider) = self.physics.colliders.get_mut(*c) else { continue };
            let x_b_c = collider.position_wrt_parent().map_or(Pose::identity(), pose_from_glam);
            collider.set_position_wrt_parent(pose_to_glam(&(x_o_b * x_b_c)));
            self.physics.colliders.set_parent(*c, Some(handle), &mut self.physics.bodies);
        }
        let rb = &mut self.physics.bodies[handle];
        rb.set_enabled(true);
        rb.set_position(pose_to_glam(&x_w_o), true);
        rb.set_linvel(linvel, true);
        rb.set_angvel(angvel, true);
        Ok(())
    }

    /// The names of the scene objects held by a grasp.
    pub fn held_objects(&self) -> impl Iterator<Item = &str> {
        self.attached.iter().map(|a| self.objects[a.object].0.as_str())
    }

    /// `X_W_L`: the pose of link `link`'s frame.
    ///
    /// # Errors
    /// [`Error::Unknown`] for a link the model lacks.
    pub fn link_pose(&self, link: &str) -> Result<Pose> {
        let frame = self.model.link_frame(link).map_err(|_| {
            let names: Vec<String> =
                self.model.description().links.iter().map(|l| l.name.clone()).collect();
            unknown("link", link, self.model.name(), &names)
        })?;
        let f = self.model.frame(frame);
        Ok(self.body_pose(f.parent_joint) * f.placement)
    }

    /// The world pose of robot body `i` (model joint index).
    fn body_pose(&self, i: usize) -> Pose {
        pose_from_glam(self.physics.bodies[self.robot.bodies[i].handle].position())
    }

    /// The sum of the contact forces on link `link`'s body over the last physics step: the force
    /// (N, world) and its torque about the link frame's origin (N·m, world).
    ///
    /// # Errors
    /// [`Error::Unknown`] for a link the model lacks.
    pub fn link_contact_wrench(&self, link: &str) -> Result<(Vector3<f64>, Vector3<f64>)> {
        let origin = self.link_pose(link)?.translation;
        let frame = self
            .model
            .link_frame(link)
            .map_err(|e| Error::Invalid { what: format!("link {link}"), reason: e.to_string() })?;
        let body = self.model.frame(frame).parent_joint;
        let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
        for c in self.contacts.iter().filter(|c| c.on == Owner::Robot(body)) {
            force += c.force;
            torque += (c.point - origin).cross(&c.force);
        }
        Ok((force, torque))
    }

    /// Sets the joint positions (rad or m, one per exposed joint in interface order) and
    /// velocities, and moves the bodies there.
    ///
    /// # Errors
    /// [`Error::Dimension`] for wrong lengths, [`Error::NotFinite`] naming the entry.
    pub fn set_joint_state(&mut self, positions: &[f64], velocities: &[f64]) -> Result<()> {
        let n = self.robot.joints.len();
        for (what, x) in [("positions", positions), ("velocities", velocities)] {
            if x.len() != n {
                return Err(Error::Dimension { what: what.into(), expected: n, found: x.len() });
            }
            if let Some(i) = x.iter().position(|x| !x.is_finite()) {
                return Err(Error::NotFinite { what: format!("{what}[{i}]"), value: x[i] });
            }
        }
        let Some(index) = self.robot.multibody else { return Ok(()) };
        let Some(mb) = self.physics.multibody_joints.get_multibody_mut(index) else {
            return Ok(());
        };
        self.displacement.fill(0.0);
        for (k, j) in self.robot.joints.iter().enumerate() {
            let current = mb.link(j.link).map_or(0.0, |l| l.joint().coords()[j.axis as usize]);
            self.displacement[j.dof] = positions[k] - current;
        }
        mb.apply_displacements(&self.displacement);
        for (k, j) in self.robot.joints.iter().enumerate() {
            mb.generalized_velocity_mut()[j.dof] = velocities[k];
        }
        mb.forward_kinematics(&self.physics.bodies, true);
        mb.update_rigid_bodies(&mut self.physics.bodies, true);
        for imu in &mut self.imus {
            imu.last_velocity = None;
        }
        Ok(())
    }

    /// The model's `q` (len nq) and `v` (len nv, a free flyer's in its body frame) of the
    /// simulated robot, into `q` and `v`.
    pub(crate) fn model_state(&self, q: &mut [f64], v: &mut [f64]) {
        for j in &self.robot.joints {
            let (x, w) = self.joint_state(j);
            let mj = self.model.joint(j.model_joint);
            if j.continuous {
                q[mj.idx_q] = x.cos();
                q[mj.idx_q + 1] = x.sin();
            } else {
                q[mj.idx_q] = x;
            }
            v[mj.idx_v] = w;
        }
        if let Some(base) = self.robot.floating {
            let rb = &self.physics.bodies[base];
            let pose = pose_from_glam(rb.position());
            let quat = linkwork_geometry::UnitQuaternion::from_rotation_matrix(&pose.rotation);
            let r = pose.rotation.inverse();
            let lin = r * from_glam(rb.velocity_at_point(to_glam(&pose.translation)));
            let ang = r * from_glam(rb.angvel());
            q[..7].copy_from_slice(&[
                pose.translation.x,
                pose.translation.y,
                pose.translation.z,
                quat.i,
                quat.j,
                quat.k,
                quat.w,
            ]);
            v[..3].copy_from_slice(lin.as_slice());
            v[3..6].copy_from_slice(ang.as_slice());
        }
    }

    /// One physics step of `dt` (s) and nothing else — no commands, sensors or contact
    /// bookkeeping: the raw cost of the world, for benchmarks and tools. Time and ticks do not
    /// advance.
    pub fn step_world(&mut self, dt: f64) {
        self.physics.step(dt);
    }

    /// Joint `k`'s position (rad or m; continuous joints wrapped to (−π, π]) and velocity.
    pub(crate) fn joint_state(&self, j: &SimJoint) -> (f64, f64) {
        let Some(mb) =
            self.robot.multibody.and_then(|i| self.physics.multibody_joints.get_multibody(i))
        else {
            return (0.0, 0.0);
        };
        let q = mb.link(j.link).map_or(0.0, |l| l.joint().coords()[j.axis as usize]);
        let q = if j.continuous { q.sin().atan2(q.cos()) } else { q };
        (q, mb.generalized_velocity()[j.dof])
    }
}
