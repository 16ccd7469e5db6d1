//! Robots in a scene (lecture 12): collision checking of a URDF model against obstacles with
//! parry — its links' collision geometry ([`CollisionModel::Shapes`]) or spheres covering it
//! ([`CollisionModel::Spheres`], the fast path) —, self-collision with the adjacent-link filter,
//! and batched motion checks, so that every planner of the crate plans for a real arm.
//!
//! A [`RobotWorld`] is a [`StateValidity`](crate::StateValidity): its states are the positions
//! of the planned joints (rad or m, in the order of [`RobotWorld::joint_names`]), its bounds the
//! joints' limits ([`RobotWorld::bounds`]). A state is valid when it is within the limits, no
//! link touches an obstacle and no pair of links that may collide touches. Motions are checked
//! in one call ([`StateValidity::motion_valid_at`](crate::StateValidity::motion_valid_at)):
//! states at the problem's resolution, coarse to fine, except those a clearance certificate
//! proves free — the distance to the obstacles at a checked state, against a bound on how far
//! any point of a link can move along the motion from there (its distances to the joint axes at
//! that state, and how fast the joints in between can change them) — so a long free motion
//! costs a few checks, and the answer is always the dense check's. The sphere model checks a
//! motion's states 8 at a time in f32 lanes (SIMD chosen at run time), handing the few states
//! within the f32 error bound of contact to the scalar f64 check.

mod acm;
mod check;
mod geometry;
mod lanes;
mod motion;
mod speed;
#[cfg(test)]
mod tests;

use std::cell::RefCell;
use std::sync::Arc;

use glamx::DVec3;
use linkwork_description::{Geometry, JointKind, Model, RootJoint, read_mesh_vertices};
use linkwork_geometry::{Pose, Vector3};

pub use acm::AcmReport;
pub use geometry::Solid;

use crate::error::{Error, Result, check_finite};
use crate::space::AxisBox;
use geometry::{Prepared, to_parry};

/// Which geometry the collision checks use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CollisionModel {
    /// The links' collision geometry itself (parry's exact tests).
    Shapes,
    /// The spheres covering each link's geometry (never smaller: a state valid for the spheres
    /// is valid for the shapes), tested exactly against the obstacles: the fast path.
    #[default]
    Spheres,
}

/// An obstacle of a [`Scene`]: a named solid at a pose in the world.
#[derive(Debug, Clone)]
pub(crate) struct Obstacle {
    pub(crate) name: String,
    pub(crate) solid: Prepared,
    /// `X_OW`.
    pub(crate) inverse: Pose,
    /// `X_WO` (with parry's offset) for parry.
    pub(crate) parry_pose: glamx::DPose3,
    /// The world bounding box (lo, hi), m.
    pub(crate) lo: Vector3<f64>,
    pub(crate) hi: Vector3<f64>,
    /// The solid is a box with the world's axes: its distance to a point is the world box's.
    pub(crate) exact_box: bool,
}

/// A node of a scene's box tree: the box around its obstacles, and its two children or (a leaf)
/// its range of [`Scene::order`].
#[derive(Debug, Clone)]
pub(crate) struct Node {
    pub(crate) lo: Vector3<f64>,
    pub(crate) hi: Vector3<f64>,
    /// Leaf: `(start, end)` in `order`; inner: `(left, right)` node indices.
    pub(crate) span: (usize, usize),
    pub(crate) leaf: bool,
}

/// The obstacles around a robot, each a named [`Solid`] at a pose in the world frame.
#[derive(Debug, Clone, Default)]
pub struct Scene {
    pub(crate) obstacles: Vec<Obstacle>,
    /// A box tree over the obstacles (root first; empty without obstacles): the broad phase.
    pub(crate) tree: Vec<Node>,
    /// The obstacles' indices in the tree's leaf order.
    pub(crate) order: Vec<usize>,
}

/// Builds the tree node over `order[start..end]` (split at the median of the longer axis of
/// the box of the obstacles' centres), appending it and its children; returns its index.
fn build(obstacles: &[Obstacle], order: &mut [usize], start: usize, tree: &mut Vec<Node>) -> usize {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for &o in order.iter() {
        lo = lo.inf(&obstacles[o].lo);
        hi = hi.sup(&obstacles[o].hi);
    }
    let index = tree.len();
    tree.push(Node { lo, hi, span: (start, start + order.len()), leaf: true });
    if order.len() <= 2 {
        return index;
    }
    let centre = |o: usize| (obstacles[o].lo + obstacles[o].hi) / 2.0;
    let (mut clo, mut chi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    for &o in order.iter() {
        clo = clo.inf(&centre(o));
        chi = chi.sup(&centre(o));
    }
    let axis = (chi - clo).imax();
    order.sort_by(|&a, &b| centre(a)[axis].total_cmp(&centre(b)[axis]).then(a.cmp(&b)));
    let half = order.len() / 2;
    let (left_part, right_part) = order.split_at_mut(half);
    let left = build(obstacles, left_part, start, tree);
    let right = build(obstacles, right_part, start + half, tree);
    tree[index].span = (left, right);
    tree[index].leaf = false;
    index
}

impl Scene {
    /// An empty scene.
    pub fn new() -> Self {
        Scene::default()
    }

    /// Adds `solid` named `name` at `pose` (`X_WO`: the solid's frame in the world, m).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a size that is not positive and finite, a hull with no volume or a
    /// name already used; [`Error::NotFinite`] for a non-finite pose or hull point.
    pub fn with_obstacle(
        mut self,
        name: impl Into<String>,
        solid: Solid,
        pose: Pose,
    ) -> Result<Self> {
        let name = name.into();
        let what = format!("obstacle \"{name}\"");
        if self.obstacles.iter().any(|o| o.name == name) {
            return Err(Error::Invalid { what, reason: "the name is used twice".into() });
        }
        check_finite(&format!("{what} translation"), pose.translation.as_slice())?;
        check_finite(&format!("{what} rotation"), pose.rotation.matrix().as_slice())?;
        let solid = solid.prepare(&what)?;
        let parry_pose = to_parry(&pose) * solid.parry_offset;
        // The world box: the solid's support points along the world axes.
        let extreme = |dir: DVec3| {
            use parry3d_f64::shape::SupportMap;
            let local = parry_pose.rotation.inverse() * dir;
            (parry_pose * solid.shape.local_support_point(local)).dot(dir)
        };
        let lo = Vector3::new(-extreme(-DVec3::X), -extreme(-DVec3::Y), -extreme(-DVec3::Z));
        let hi = Vector3::new(extreme(DVec3::X), extreme(DVec3::Y), extreme(DVec3::Z));
        let exact_box = matches!(solid.solid, Solid::Box { .. })
            && pose.rotation.matrix() == &linkwork_geometry::Matrix3::identity();
        self.obstacles.push(Obstacle {
            name,
            solid,
            inverse: pose.inverse(),
            parry_pose,
            lo,
            hi,
            exact_box,
        });
        self.order = (0..self.obstacles.len()).collect();
        self.tree.clear();
        build(&self.obstacles, &mut self.order, 0, &mut self.tree);
        Ok(self)
    }

    /// Adds an axis-aligned box of edge lengths `size` (m) centred at `centre` (m, world).
    ///
    /// # Errors
    /// As [`with_obstacle`](Self::with_obstacle).
    pub fn with_box(
        self,
        name: impl Into<String>,
        size: [f64; 3],
        centre: [f64; 3],
    ) -> Result<Self> {
        self.with_obstacle(name, Solid::Box { size }, Pose::from_translation(Vector3::from(centre)))
    }

    /// The obstacles' names, in the order they were added.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.obstacles.iter().map(|o| o.name.as_str())
    }

    /// The number of obstacles.
    pub fn len(&self) -> usize {
        self.obstacles.len()
    }

    /// Whether there is no obstacle.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }
}

/// How a [`RobotWorld`] is built from a model.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotOptions {
    /// The planned joints, by name, in the order of the state vector; `None`: every revolute,
    /// continuous and prismatic joint in the model's order.
    pub joints: Option<Vec<String>>,
    /// Positions (rad or m) of joints that are not planned, by name; the others not planned
    /// stay at 0 clamped into their limits.
    pub fixed: Vec<(String, f64)>,
    /// The geometry the checks use.
    pub collision_model: CollisionModel,
    /// Check pairs of links against each other.
    pub self_collision: bool,
    /// Link pairs never checked against each other, by name.
    pub disabled_pairs: Vec<(String, String)>,
    /// Random configurations sampled (seeded by `acm_seed`) to disable the pairs that collide
    /// in none of them or in all of them (MoveIt's collision-matrix generator); 0: only the
    /// adjacent and rigidly joined pairs are skipped.
    pub acm_samples: usize,
    /// The seed of those samples.
    pub acm_seed: u64,
    /// States (len: the planned joints) whose touching link pairs are not checked (MoveIt's
    /// "default" rule: links that overlap in the robot's home pose are meant to).
    pub allowed_states: Vec<Vec<f64>>,
    /// How far the sphere model's spheres may stick out of a link's cylinders and capsules, as
    /// a fraction of their radius, in `(0, 1]` (default [`DEFAULT_SPHERE_BULGE`]: 4.5 mm on the
    /// Panda's 9 cm links). Smaller is closer to the shapes and slower: more spheres.
    pub sphere_bulge: f64,
}

/// The default [`RobotOptions::sphere_bulge`]: 5 % of a cylinder's radius (slices of 0.64
/// radii). At 1.4 % (slices of a third of the radius) the Panda has 93 spheres and its plans
/// around the table and shelf take 17 % more instructions; at 5 % it has 67.
pub const DEFAULT_SPHERE_BULGE: f64 = 0.05;

impl Default for RobotOptions {
    fn default() -> Self {
        RobotOptions {
            joints: None,
            fixed: Vec::new(),
            collision_model: CollisionModel::Spheres,
            self_collision: true,
            disabled_pairs: Vec::new(),
            acm_samples: 0,
            acm_seed: 0,
            allowed_states: Vec::new(),
            sphere_bulge: DEFAULT_SPHERE_BULGE,
        }
    }
}

/// Why a state is not valid.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// A planned joint is outside its limits (or not finite).
    Limits {
        /// The joint.
        joint: String,
        /// Its index in the state.
        index: usize,
        /// Its value.
        value: f64,
        /// The lower limit.
        lower: f64,
        /// The upper limit.
        upper: f64,
    },
    /// A link touches an obstacle.
    Obstacle {
        /// The link.
        link: String,
        /// The obstacle.
        obstacle: String,
    },
    /// Two links touch.
    SelfCollision {
        /// One link.
        link_a: String,
        /// The other.
        link_b: String,
    },
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Violation::Limits { joint, index, value, lower, upper } => write!(
                f,
                "joint \"{joint}\" (q[{index}] = {value}) is outside its limits [{lower}, {upper}]"
            ),
            Violation::Obstacle { link, obstacle } => {
                write!(f, "link \"{link}\" touches obstacle \"{obstacle}\"")
            }
            Violation::SelfCollision { link_a, link_b } => {
                write!(f, "links \"{link_a}\" and \"{link_b}\" touch")
            }
        }
    }
}

/// A link with collision geometry, in the frame of the joint that moves it.
#[derive(Debug, Clone)]
pub(crate) struct Link {
    pub(crate) name: String,
    /// The model joint whose body carries the link.
    pub(crate) body: usize,
    /// Solids with `X_JS` (in the joint frame) and the same as parry's pose.
    pub(crate) solids: Vec<(Prepared, Pose, glamx::DPose3)>,
    /// Spheres (centre in the joint frame, radius), m.
    pub(crate) spheres: Vec<(Vector3<f64>, f64)>,
    /// The sphere around all of them (centre in the joint frame, radius).
    pub(crate) bound: (Vector3<f64>, f64),
}

/// A planned joint.
#[derive(Debug, Clone)]
pub(crate) struct Active {
    pub(crate) name: String,
    pub(crate) joint: usize,
    pub(crate) idx_q: usize,
    pub(crate) kind: JointKind,
    pub(crate) lower: f64,
    pub(crate) upper: f64,
}

/// What is shared between the clones of a [`RobotWorld`].
#[derive(Debug)]
pub(crate) struct Robot {
    pub(crate) model: Model,
    pub(crate) links: Vec<Link>,
    pub(crate) active: Vec<Active>,
    /// The full configuration (len nq) with the fixed joints set.
    pub(crate) base_q: Vec<f64>,
    /// Link pairs checked against each other.
    pub(crate) pairs: Vec<(usize, usize)>,
    /// Per pair, the sum of its links' bounding radii, m.
    pub(crate) pair_reach: Vec<f64>,
    /// For each link, per planned joint: how fast (m per unit of that joint) any point of the
    /// link can move, `links × active`.
    pub(crate) link_rate: Vec<f64>,
    /// The same for the distance of each checked pair, `pairs × active`.
    pub(crate) pair_rate: Vec<f64>,
    /// For each link, the planned joints that move it (indices into `active`), root first.
    pub(crate) link_chain: Vec<Vec<usize>>,
    /// Each planned joint's axis in its joint frame (unit; zero for a prismatic joint).
    pub(crate) axes: Vec<Vector3<f64>>,
    pub(crate) acm: AcmReport,
    pub(crate) warnings: Vec<String>,
}

/// A robot and its scene: the validity of the robot's joint positions, for a
/// [`Problem`](crate::Problem). Cloning is cheap (the geometry is shared); each clone has its
/// own buffers, so use one per thread.
#[derive(Debug)]
pub struct RobotWorld {
    pub(crate) robot: Arc<Robot>,
    pub(crate) scene: Arc<Scene>,
    pub(crate) model: CollisionModel,
    /// The robot and scene for the batched sphere checks (none when f32 cannot serve them).
    pub(crate) lanes: Option<Arc<lanes::LaneModel>>,
    pub(crate) work: RefCell<check::Work>,
}

impl Clone for RobotWorld {
    fn clone(&self) -> Self {
        RobotWorld {
            robot: self.robot.clone(),
            scene: self.scene.clone(),
            model: self.model,
            lanes: self.lanes.clone(),
            work: RefCell::new(check::Work::new(&self.robot, self.lanes.as_deref())),
        }
    }
}

/// The solid of a URDF geometry; `Ok(None)` with a warning for a mesh that cannot be used.
fn solid_of(geometry: &Geometry, what: &str, warnings: &mut Vec<String>) -> Option<Solid> {
    Some(match geometry {
        Geometry::Box { size } => Solid::Box { size: *size },
        Geometry::Sphere { radius } => Solid::Sphere { radius: *radius },
        Geometry::Cylinder { radius, length } => {
            Solid::Cylinder { radius: *radius, length: *length }
        }
        Geometry::Capsule { radius, length } => Solid::Capsule { radius: *radius, length: *length },
        Geometry::Mesh(mesh) => {
            let lower = mesh.filename.to_ascii_lowercase();
            if !(lower.ends_with(".stl") || lower.ends_with(".obj")) {
                warnings.push(format!(
                    "{what}: mesh \"{}\" skipped: unsupported format, use STL/OBJ",
                    mesh.filename
                ));
                return None;
            }
            let Some(path) = mesh.resolved.as_deref() else {
                warnings.push(format!("{what}: mesh \"{}\" skipped: not found", mesh.filename));
                return None;
            };
            match read_mesh_vertices(path, mesh.scale) {
                Ok(points) => Solid::Convex { points },
                Err(e) => {
                    warnings.push(format!("{what}: mesh skipped: {e}"));
                    return None;
                }
            }
        }
    })
}

/// The sphere around spheres `(centre, radius)`: centred on their box's middle.
fn bound_of(spheres: &[(Vector3<f64>, f64)]) -> (Vector3<f64>, f64) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for (c, r) in spheres {
        lo = lo.inf(&(c - Vector3::repeat(*r)));
        hi = hi.sup(&(c + Vector3::repeat(*r)));
    }
    let centre = (lo + hi) / 2.0;
    let radius = spheres.iter().map(|(c, r)| (c - centre).norm() + r).fold(0.0, f64::max);
    (centre, radius)
}

/// Drops the spheres inside another sphere of the same cover (the union is unchanged).
fn prune(spheres: &mut Vec<(Vector3<f64>, f64)>) {
    let mut keep = vec![true; spheres.len()];
    for i in 0..spheres.len() {
        for j in 0..spheres.len() {
            let (ci, ri) = spheres[i];
            let (cj, rj) = spheres[j];
            let inside = (ci - cj).norm() + ri <= rj;
            // Of two equal spheres only the later is dropped.
            if i != j && keep[j] && inside && (ri < rj || (ci - cj).norm() > 0.0 || j < i) {
                keep[i] = false;
                break;
            }
        }
    }
    let mut k = keep.iter();
    spheres.retain(|_| k.next().copied().unwrap_or(true));
}

fn unknown(what: &str, name: &str, known: impl Iterator<Item = String>) -> Error {
    Error::Invalid {
        what: format!("{what} \"{name}\""),
        reason: format!("no such {what}; known: {}", known.collect::<Vec<_>>().join(", ")),
    }
}

impl RobotWorld {
    /// The robot `model` in `scene`. Each link's `<collision>` elements become solids (boxes,
    /// spheres, cylinders, capsules, and the convex hulls of STL/OBJ meshes; other mesh
    /// formats, meshes not found and unreadable meshes are skipped with a warning, see
    /// [`warnings`](Self::warnings)) and their sphere covers.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a floating or planar joint, an unknown joint or link name in
    /// `options`, a planned joint without limits, a collision size that is not positive;
    /// [`Error::NotFinite`] for a non-finite fixed position.
    pub fn new(model: Model, scene: Scene, options: RobotOptions) -> Result<Self> {
        if model.root() == RootJoint::FreeFlyer {
            return Err(Error::Invalid {
                what: format!("robot \"{}\"", model.name()),
                reason: "a floating base is not supported: load it with a fixed root".into(),
            });
        }
        let joint_names = || model.joints().iter().skip(1).map(|j| j.name.clone());
        let plannable = |k: &JointKind| {
            matches!(k, JointKind::Revolute(_) | JointKind::Continuous(_) | JointKind::Prismatic(_))
        };
        for j in model.joints().iter().skip(1) {
            if !plannable(&j.kind) {
                return Err(Error::Invalid {
                    what: format!("joint \"{}\"", j.name),
                    reason: "only revolute, continuous and prismatic joints are supported".into(),
                });
            }
        }
        let (lower, upper) = (model.lower_limits(), model.upper_limits());
        let limits = |i: usize| -> (f64, f64) {
            let j = model.joint(i);
            match j.kind {
                JointKind::Continuous(_) => (-std::f64::consts::PI, std::f64::consts::PI),
                _ => (lower[j.idx_q], upper[j.idx_q]),
            }
        };
        let planned: Vec<usize> = match &options.joints {
            None => (1..model.njoints()).collect(),
            Some(names) => names
                .iter()
                .map(|n| {
                    (1..model.njoints())
                        .find(|&i| model.joint(i).name == *n)
                        .ok_or_else(|| unknown("joint", n, joint_names()))
                })
                .collect::<Result<_>>()?,
        };
        let mut active = Vec::with_capacity(planned.len());
        for &i in &planned {
            let j = model.joint(i);
            let (lo, hi) = limits(i);
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(Error::Invalid {
                    what: format!("joint \"{}\"", j.name),
                    reason: format!("a planned joint needs finite limits, has [{lo}, {hi}]"),
                });
            }
            if active.iter().any(|a: &Active| a.joint == i) {
                return Err(Error::Invalid {
                    what: format!("joint \"{}\"", j.name),
                    reason: "planned twice".into(),
                });
            }
            active.push(Active {
                name: j.name.clone(),
                joint: i,
                idx_q: j.idx_q,
                kind: j.kind,
                lower: lo,
                upper: hi,
            });
        }
        // The joints not planned: 0 clamped into the limits, unless given.
        let mut base_q = vec![0.0; model.nq()];
        let mut fixed_values: Vec<(usize, f64)> = (1..model.njoints())
            .map(|i| {
                let (lo, hi) = limits(i);
                (i, 0.0f64.clamp(lo.min(hi), hi.max(lo)))
            })
            .collect();
        for (name, value) in &options.fixed {
            check_finite(&format!("fixed position of joint \"{name}\""), &[*value])?;
            let i = (1..model.njoints())
                .find(|&i| model.joint(i).name == *name)
                .ok_or_else(|| unknown("joint", name, joint_names()))?;
            fixed_values[i - 1].1 = *value;
        }
        for (i, v) in fixed_values {
            check::write_joint(&model.joint(i).kind, &mut base_q[model.joint(i).idx_q..], v);
        }
        let bulge = options.sphere_bulge;
        if !(bulge > 0.0 && bulge <= 1.0) {
            return Err(Error::Invalid {
                what: "sphere_bulge".into(),
                reason: format!("{bulge} is not in (0, 1]"),
            });
        }
        let mut warnings = Vec::new();
        let links = Self::links(&model, &mut warnings, bulge)?;
        let mut robot = Robot {
            link_rate: Vec::new(),
            pair_rate: Vec::new(),
            link_chain: Vec::new(),
            axes: Vec::new(),
            pairs: Vec::new(),
            pair_reach: Vec::new(),
            acm: AcmReport::default(),
            model,
            links,
            active,
            base_q,
            warnings,
        };
        speed::rates(&mut robot);
        let lanes = lanes::LaneModel::new(&robot, &scene, check::MARGIN).map(Arc::new);
        let mut world = RobotWorld {
            work: RefCell::new(check::Work::new(&robot, lanes.as_deref())),
            robot: Arc::new(robot),
            scene: Arc::new(scene),
            model: options.collision_model,
            lanes,
        };
        acm::build(&mut world, &options)?;
        Ok(world)
    }

    /// Every link with collision geometry, its solids placed in its joint's frame.
    fn links(model: &Model, warnings: &mut Vec<String>, bulge: f64) -> Result<Vec<Link>> {
        let mut out = Vec::new();
        for link in &model.description().links {
            if link.collisions.is_empty() {
                continue;
            }
            let frame = model.frame(model.link_frame(&link.name).map_err(|e| Error::Invalid {
                what: format!("link \"{}\"", link.name),
                reason: e.to_string(),
            })?);
            let mut solids = Vec::new();
            let mut spheres = Vec::new();
            for (k, c) in link.collisions.iter().enumerate() {
                let what = format!("link \"{}\" collision {k}", link.name);
                let Some(solid) = solid_of(&c.geometry, &what, warnings) else { continue };
                let prepared = solid.prepare(&what)?;
                let in_joint = frame.placement * c.origin.pose();
                for (centre, r) in prepared.sphere_cover(bulge) {
                    spheres.push((in_joint.rotation * centre + in_joint.translation, r));
                }
                let parry = to_parry(&in_joint) * prepared.parry_offset;
                solids.push((prepared, in_joint, parry));
            }
            if solids.is_empty() {
                continue;
            }
            prune(&mut spheres);
            let bound = bound_of(&spheres);
            out.push(Link {
                name: link.name.clone(),
                body: frame.parent_joint,
                solids,
                spheres,
                bound,
            });
        }
        Ok(out)
    }

    /// The same world checked with `model`'s geometry.
    pub fn with_collision_model(mut self, model: CollisionModel) -> Self {
        self.model = model;
        self
    }

    /// The geometry the checks use.
    pub fn collision_model(&self) -> CollisionModel {
        self.model
    }

    /// The number of planned joints: the length of a state.
    pub fn dimension(&self) -> usize {
        self.robot.active.len()
    }

    /// The planned joints' names, in state order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.robot.active.iter().map(|a| a.name.as_str()).collect()
    }

    /// The links with collision geometry.
    pub fn link_names(&self) -> Vec<&str> {
        self.robot.links.iter().map(|l| l.name.as_str()).collect()
    }

    /// The planned joints' limits (rad or m; `[−π, π]` for a continuous joint): the bounds of a
    /// [`Problem`](crate::Problem).
    ///
    /// # Errors
    /// [`Error::Invalid`] when no joint is planned.
    pub fn bounds(&self) -> Result<AxisBox> {
        AxisBox::new(
            "joint limits",
            self.robot.active.iter().map(|a| a.lower).collect(),
            self.robot.active.iter().map(|a| a.upper).collect(),
        )
    }

    /// Warnings of the build: the meshes skipped and why.
    pub fn warnings(&self) -> &[String] {
        &self.robot.warnings
    }

    /// Which link pairs are checked and why the others are not.
    pub fn acm(&self) -> &AcmReport {
        &self.robot.acm
    }

    /// The link pairs checked against each other.
    pub fn checked_pairs(&self) -> Vec<(&str, &str)> {
        let l = &self.robot.links;
        self.robot.pairs.iter().map(|&(a, b)| (l[a].name.as_str(), l[b].name.as_str())).collect()
    }

    /// The spheres of link `link`: `(centre, radius)`, the centre in the frame of the joint that
    /// moves the link, m.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a link that is unknown or has no collision geometry.
    pub fn spheres(&self, link: &str) -> Result<&[(Vector3<f64>, f64)]> {
        self.robot
            .links
            .iter()
            .find(|l| l.name == link)
            .map(|l| l.spheres.as_slice())
            .ok_or_else(|| unknown("link", link, self.robot.links.iter().map(|l| l.name.clone())))
    }

    /// The number of spheres of all links.
    pub fn sphere_count(&self) -> usize {
        self.robot.links.iter().map(|l| l.spheres.len()).sum()
    }

    /// The full model configuration (len `model.nq()`) of the state `q` (len
    /// [`dimension`](Self::dimension)), fixed joints included.
    ///
    /// # Errors
    /// [`Error::Dimension`] or [`Error::NotFinite`] for a bad `q`.
    pub fn configuration(&self, q: &[f64]) -> Result<Vec<f64>> {
        self.check_state(q)?;
        let mut full = self.robot.base_q.clone();
        for (a, x) in self.robot.active.iter().zip(q) {
            check::write_joint(&a.kind, &mut full[a.idx_q..], *x);
        }
        Ok(full)
    }

    fn check_state(&self, q: &[f64]) -> Result<()> {
        if q.len() != self.dimension() {
            return Err(Error::Dimension {
                what: "q".into(),
                expected: self.dimension(),
                found: q.len(),
            });
        }
        check_finite("q", q)
    }

    /// Why the state `q` (len [`dimension`](Self::dimension)) is not valid, or `None` when it
    /// is: the first joint outside its limits, else the first link touching an obstacle, else
    /// the first pair of links touching.
    ///
    /// # Errors
    /// [`Error::Dimension`] or [`Error::NotFinite`] for a bad `q`.
    pub fn violation(&self, q: &[f64]) -> Result<Option<Violation>> {
        self.check_state(q)?;
        let mut work = self.work.borrow_mut();
        // The first item in order, not the one that hit last.
        work.forget_hint();
        Ok(match check::evaluate(self, &mut work, q, false, 1.0) {
            Ok(_) => None,
            Err(hit) => Some(self.describe(hit, q)),
        })
    }

    fn describe(&self, hit: check::Hit, q: &[f64]) -> Violation {
        let links = &self.robot.links;
        match hit {
            check::Hit::Limit(i) => {
                let a = &self.robot.active[i];
                Violation::Limits {
                    joint: a.name.clone(),
                    index: i,
                    value: q.get(i).copied().unwrap_or(f64::NAN),
                    lower: a.lower,
                    upper: a.upper,
                }
            }
            check::Hit::Obstacle(l, o) => Violation::Obstacle {
                link: links[l].name.clone(),
                obstacle: self.scene.obstacles[o].name.clone(),
            },
            check::Hit::Pair(a, b) => Violation::SelfCollision {
                link_a: links[a].name.clone(),
                link_b: links[b].name.clone(),
            },
        }
    }

    /// Per link: its name, the number of its spheres, and the volume (m³) of its solids and of
    /// the union of its spheres, estimated by `samples` random points (seeded by `seed`) in the
    /// spheres' box — the excess volume is the difference.
    pub fn sphere_report(&self, samples: usize, seed: u64) -> Vec<(String, usize, f64, f64)> {
        let mut rng = linkwork_geometry::random::Rng::seed_from_u64(seed);
        self.robot
            .links
            .iter()
            .map(|l| {
                let mut lo = Vector3::repeat(f64::INFINITY);
                let mut hi = Vector3::repeat(f64::NEG_INFINITY);
                for (c, r) in &l.spheres {
                    lo = lo.inf(&(c - Vector3::repeat(*r)));
                    hi = hi.sup(&(c + Vector3::repeat(*r)));
                }
                let volume = (hi - lo).product();
                let (mut in_union, mut in_solid) = (0usize, 0usize);
                for _ in 0..samples {
                    let p = Vector3::new(
                        rng.uniform_range(lo.x, hi.x),
                        rng.uniform_range(lo.y, hi.y),
                        rng.uniform_range(lo.z, hi.z),
                    );
                    in_union += usize::from(l.spheres.iter().any(|(c, r)| (p - c).norm() <= *r));
                    in_solid += usize::from(l.solids.iter().any(|(s, pose, _)| {
                        let local = pose.rotation.inverse() * (p - pose.translation);
                        s.point_distance(&local) <= 0.0
                    }));
                }
                let n = samples.max(1) as f64;
                (
                    l.name.clone(),
                    l.spheres.len(),
                    volume * in_solid as f64 / n,
                    volume * in_union as f64 / n,
                )
            })
            .collect()
    }
}
