//! `SimBuilder`: what a simulation is made of — the robot and where it stands, the scene, the
//! step, the drives' gains and the sensors — checked once, then built into a [`RapierSystem`].

use std::path::Path;

use linkwork_description::Model;
use linkwork_geometry::{Pose, Vector3};

use crate::error::{Error, Result};
use crate::scene::{Ground, SceneObject, Surface};
use crate::system::RapierSystem;

/// Reads a mesh file into the points of its convex hull (m, in the mesh frame, `scale` applied);
/// `None` when it cannot.
pub type MeshLoader = dyn Fn(&Path, Option<[f64; 3]>) -> Option<Vec<Vector3<f64>>>;

/// The most velocity coordinates a simulated robot may have: rapier's multibody factors a dense
/// `nv × nv` matrix per solver iteration (cost ∝ nv³, memory ∝ nv²), so a 10 000-link chain
/// would never finish a step.
pub const MAX_SIM_DOFS: usize = 256;

/// The gains of a joint's position and velocity drives (rapier's force-based joint motor:
/// `τ = kp (q_c − q) + kd (q̇_c − q̇)`, integrated implicitly, clamped to the effort limit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveGains {
    /// Stiffness (N·m/rad or N/m), used by position commands.
    pub kp: f64,
    /// Damping (N·m·s/rad or N·s/m), used by position and velocity commands.
    pub kd: f64,
}

impl Default for DriveGains {
    /// kp = 2000, kd = 100: stiff for the arms in robots/.
    fn default() -> Self {
        DriveGains { kp: 2000.0, kd: 100.0 }
    }
}

/// An inertial measurement unit on a link.
#[derive(Debug, Clone, PartialEq)]
pub struct ImuSpec {
    /// Its name: the prefix of its state interfaces.
    pub name: String,
    /// The link it is fixed to; it measures at the link frame's origin, in its axes.
    pub link: String,
}

/// Everything a [`RapierSystem`] is built from.
pub struct SimBuilder {
    pub(crate) model: Model,
    pub(crate) substeps: usize,
    pub(crate) solver_iterations: usize,
    pub(crate) base_pose: Pose,
    pub(crate) ground: Option<Ground>,
    pub(crate) objects: Vec<SceneObject>,
    pub(crate) robot_collisions: bool,
    pub(crate) joint_limits: bool,
    pub(crate) robot_surface: Surface,
    pub(crate) gains: DriveGains,
    pub(crate) joint_gains: Vec<(String, DriveGains)>,
    pub(crate) contact_sensors: Vec<String>,
    pub(crate) imus: Vec<ImuSpec>,
    pub(crate) force_torque: Vec<(String, String)>,
    pub(crate) meshes: Option<Box<MeshLoader>>,
}

impl SimBuilder {
    /// `model` with its base at the world origin, one physics step per control period, rapier's
    /// 4 solver iterations, no ground, no objects, the URDF's collision shapes (μ = 0.8), the
    /// default drive gains and no sensors beyond the joints'.
    pub fn new(model: Model) -> Self {
        SimBuilder {
            model,
            substeps: 1,
            solver_iterations: 4,
            base_pose: Pose::identity(),
            ground: None,
            objects: Vec::new(),
            robot_collisions: true,
            joint_limits: true,
            robot_surface: Surface::default(),
            gains: DriveGains::default(),
            joint_gains: Vec::new(),
            contact_sensors: Vec::new(),
            imus: Vec::new(),
            force_torque: Vec::new(),
            meshes: None,
        }
    }

    /// Physics steps per control period (≥ 1): each `write` advances exactly `substeps` steps of
    /// `period / substeps`.
    pub fn substeps(mut self, substeps: usize) -> Self {
        self.substeps = substeps;
        self
    }

    /// rapier's solver iterations per physics step (its substeps of the soft-TGS solver; ≥ 1).
    pub fn solver_iterations(mut self, iterations: usize) -> Self {
        self.solver_iterations = iterations;
        self
    }

    /// `X_W_base`: where the robot's base (a floating model: its free-flyer body at `q` =
    /// neutral) stands in the world.
    pub fn base_pose(mut self, pose: Pose) -> Self {
        self.base_pose = pose;
        self
    }

    /// Adds the ground.
    pub fn ground(mut self, ground: Ground) -> Self {
        self.ground = Some(ground);
        self
    }

    /// Adds a scene object.
    pub fn object(mut self, object: SceneObject) -> Self {
        self.objects.push(object);
        self
    }

    /// Whether the robot's links collide (with the ground and the objects; never with each
    /// other), with `surface`.
    pub fn robot_collisions(mut self, enabled: bool, surface: Surface) -> Self {
        self.robot_collisions = enabled;
        self.robot_surface = surface;
        self
    }

    /// Whether the model's position limits hold (rapier's unilateral limit constraints; on by
    /// default). Off, the joints move as the unconstrained dynamics of linkwork-dynamics does.
    pub fn joint_limits(mut self, enabled: bool) -> Self {
        self.joint_limits = enabled;
        self
    }

    /// The position and velocity drives' gains of every joint.
    pub fn drive_gains(mut self, gains: DriveGains) -> Self {
        self.gains = gains;
        self
    }

    /// The drive gains of one joint.
    pub fn joint_drive_gains(mut self, joint: &str, gains: DriveGains) -> Self {
        self.joint_gains.push((joint.to_owned(), gains));
        self
    }

    /// A contact wrench sensor on `link`: state interfaces `<link>/force.x` … `<link>/torque.z`,
    /// the sum of the contact forces on the link's body about the link frame's origin, in the
    /// link's axes (N, N·m), averaged over the control period.
    pub fn contact_sensor(mut self, link: &str) -> Self {
        self.contact_sensors.push(link.to_owned());
        self
    }

    /// An IMU: state interfaces `<name>/orientation.x|y|z|w` (the link's orientation in the
    /// world, a unit quaternion), `<name>/angular_velocity.x|y|z` (rad/s, link axes) and
    /// `<name>/linear_acceleration.x|y|z` (m/s², link axes: the proper acceleration of the
    /// link origin, `a − g`, over the last control period — `+9.81` up at rest).
    pub fn imu(mut self, name: &str, link: &str) -> Self {
        self.imus.push(ImuSpec { name: name.to_owned(), link: link.to_owned() });
        self
    }

    /// A six-axis force–torque sensor at moving joint `joint`: state interfaces
    /// `<name>/force.x` … `<name>/torque.z`, the wrench the joint transmits from its parent body
    /// to its child (the actuation about its axis included), at the joint frame's origin in its
    /// axes (N, N·m) — linkwork-dynamics' RNEA on the last physics step's motion with its contact
    /// forces.
    pub fn force_torque_sensor(mut self, name: &str, joint: &str) -> Self {
        self.force_torque.push((name.to_owned(), joint.to_owned()));
        self
    }

    /// Reads the URDF's mesh collision shapes with `loader` (their convex hulls). Without a
    /// loader — the library reads no files — mesh shapes are left out and listed by
    /// [`RapierSystem::skipped_meshes`].
    pub fn mesh_loader(mut self, loader: Box<MeshLoader>) -> Self {
        self.meshes = Some(loader);
        self
    }

    /// Builds the simulation.
    ///
    /// # Errors
    /// [`Error::Unsupported`] for more than [`MAX_SIM_DOFS`] velocity coordinates;
    /// [`Error::Invalid`] for 0 substeps or solver iterations, a non-finite base pose, a duplicate
    /// or invalid object, non-finite or negative gains; [`Error::Unknown`] for a sensor on a link
    /// or gains for a joint the model lacks; [`Error::Unsupported`] for a planar joint.
    pub fn build(self) -> Result<RapierSystem> {
        let invalid = |what: &str, reason: String| Error::Invalid { what: what.into(), reason };
        if self.model.nv() > MAX_SIM_DOFS {
            return Err(Error::Unsupported {
                reason: format!(
                    "{} has nv = {}: rapier's multibody solves a dense nv × nv system per solver \
                     iteration; linkwork-sim takes up to {MAX_SIM_DOFS}",
                    self.model.name(),
                    self.model.nv()
                ),
            });
        }
        if self.substeps == 0 {
            return Err(invalid(
                "substeps",
                "must be at least 1 physics step per period, got 0".into(),
            ));
        }
        if self.solver_iterations == 0 {
            return Err(invalid("solver_iterations", "must be at least 1, got 0".into()));
        }
        let p = &self.base_pose;
        if let Some(x) =
            p.translation.iter().chain(p.rotation.matrix().iter()).copied().find(|x| !x.is_finite())
        {
            return Err(Error::NotFinite { what: "base pose".into(), value: x });
        }
        if let Some(g) = &self.ground {
            if !g.height.is_finite() {
                return Err(Error::NotFinite { what: "ground height".into(), value: g.height });
            }
            g.surface.check("ground")?;
        }
        self.robot_surface.check("robot surface")?;
        for (i, o) in self.objects.iter().enumerate() {
            o.check()?;
            if self.objects[..i].iter().any(|other| other.name == o.name) {
                return Err(invalid(&format!("object \"{}\"", o.name), "named twice".into()));
            }
        }
        for (what, g) in std::iter::once(("drive gains", &self.gains))
            .chain(self.joint_gains.iter().map(|(j, g)| (j.as_str(), g)))
        {
            if !(g.kp.is_finite() && g.kp >= 0.0 && g.kd.is_finite() && g.kd >= 0.0) {
                return Err(invalid(what, format!("kp and kd must be ≥ 0 and finite, got {g:?}")));
            }
        }
        RapierSystem::from_builder(self)
    }
}
