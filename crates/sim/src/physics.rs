//! The rapier world: its sets and pipeline, the colliders of shapes, and the step.

use glamx::DVec3;
use rapier3d_f64::prelude::{
    BroadPhaseBvh, CCDSolver, Collider, ColliderBuilder, ColliderSet, FrictionModel,
    ImpulseJointSet, IntegrationParameters, IslandManager, MultibodyJointSet, NarrowPhase,
    PhysicsPipeline, RigidBodySet, SoftBodySet,
};

use crate::convert::{pose_to_glam, to_glam};
use crate::scene::{Shape, Surface};
use linkwork_geometry::{Pose, Vector3, rotation};

/// Every set of a rapier world and the pipeline that steps it.
pub(crate) struct Physics {
    pub(crate) gravity: DVec3,
    pub(crate) params: IntegrationParameters,
    pub(crate) pipeline: PhysicsPipeline,
    pub(crate) islands: IslandManager,
    pub(crate) broad_phase: BroadPhaseBvh,
    pub(crate) narrow_phase: NarrowPhase,
    pub(crate) bodies: RigidBodySet,
    pub(crate) colliders: ColliderSet,
    pub(crate) impulse_joints: ImpulseJointSet,
    pub(crate) multibody_joints: MultibodyJointSet,
    pub(crate) soft_bodies: SoftBodySet,
    pub(crate) ccd: CCDSolver,
}

impl Physics {
    /// An empty world with `gravity` (m/s², world) and `solver_iterations` solver substeps.
    pub(crate) fn new(gravity: &Vector3<f64>, solver_iterations: usize) -> Self {
        let params = IntegrationParameters {
            num_solver_iterations: solver_iterations,
            // Contact clusters would hold the applied impulses in place of the manifolds; the
            // per-link contact wrenches read the manifolds, and robot contacts are few.
            contact_clustering: false,
            // A recycled contact keeps stale points: contact wrenches and CoPs need fresh ones.
            contact_recycling: false,
            // One Coulomb friction cone per contact point (rapier's default solves one per
            // manifold plus a twist): the contact forces of each point, for wrenches and CoPs.
            friction_model: FrictionModel::Coulomb,
            ..IntegrationParameters::default()
        };
        Physics {
            gravity: to_glam(gravity),
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        }
    }

    /// One physics step of `dt` (s).
    pub(crate) fn step(&mut self, dt: f64) {
        self.params.dt = dt;
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }
}

/// A collider of `shape` placed at `pose` in its body (or the world), with `surface`, massless
/// unless `mass` (kg) > 0 (robot bodies get their mass properties explicitly; a scene object
/// spreads `mass` uniformly), `user_data` naming its owner. A degenerate
/// hull (all points in a plane) becomes the box that bounds its points.
pub(crate) fn collider(
    shape: &Shape,
    pose: &Pose,
    surface: &Surface,
    mass: f64,
    user_data: u128,
) -> Collider {
    // rapier's cylinders run along y; URDF's along z.
    let z_to_y = Pose::from_rotation(rotation::rot_x(core::f64::consts::FRAC_PI_2));
    let (builder, placed) = match shape {
        Shape::Box { size } => {
            (ColliderBuilder::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0), *pose)
        }
        Shape::Sphere { radius } => (ColliderBuilder::ball(*radius), *pose),
        Shape::Cylinder { radius, length } => {
            (ColliderBuilder::cylinder(length / 2.0, *radius), *pose * z_to_y)
        }
        Shape::Capsule { radius, length } => {
            (ColliderBuilder::capsule_z(length / 2.0, *radius), *pose)
        }
        Shape::ConvexHull { points } => {
            let glam: Vec<DVec3> = points.iter().map(to_glam).collect();
            match ColliderBuilder::convex_hull(&glam) {
                Some(hull) => (hull, *pose),
                None => {
                    let (lo, hi) = points.iter().fold(
                        (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)),
                        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
                    );
                    let half = ((hi - lo) / 2.0).map(|x| x.max(1e-4));
                    let centre = Pose::from_translation((hi + lo) / 2.0);
                    (ColliderBuilder::cuboid(half.x, half.y, half.z), *pose * centre)
                }
            }
        }
    };
    let builder = builder.position(pose_to_glam(&placed));
    let builder = if mass > 0.0 { builder.mass(mass) } else { builder.density(0.0) };
    builder.friction(surface.friction).restitution(surface.restitution).user_data(user_data).build()
}
