//! The compiled robot [`Model`]: an immutable kinematic tree of joints with their placements,
//! body inertias and limits, plus every link and joint as a named frame.

use std::collections::BTreeMap;

use linkwork_geometry::random::Rng;
use linkwork_geometry::{Inertia, Pose, Vector3};

use crate::description::RobotDescription;
use crate::error::{Error, Result, Warning};
use crate::joint::JointKind;

/// How far (rad or m) a joint value may be past a position limit and still count as within it,
/// in [`Model::within_limits`] and the closed-form solvers' limit checks: a value computed at a
/// limit (an IK solution for a pose generated there) lands within a few ulps of it, on either side.
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// A model with the warnings found while building it (e.g. meshes that are not there, an
/// inertia that no rigid body has); see [`WarningKind`](crate::WarningKind) for what each kind means.
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded {
    /// The model.
    pub model: Model,
    /// Warnings, each naming its element (and line, for files), in document order.
    pub warnings: Vec<Warning>,
}

impl Loaded {
    /// The loaded model if there are no warnings; otherwise [`Error::Invalid`] for `source` with
    /// every warning as a problem — strict mode, for those who want their files clean.
    ///
    /// # Errors
    /// [`Error::Invalid`] when there is any warning.
    pub fn deny_warnings(self, source: &str) -> Result<Loaded> {
        if self.warnings.is_empty() {
            return Ok(self);
        }
        Err(Error::Invalid {
            file: source.to_owned(),
            problems: self.warnings.iter().map(Warning::to_problem).collect(),
        })
    }
}

/// How the root link is attached to the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RootJoint {
    /// Rigidly: the root link is the world-fixed base (its inertia plays no part in dynamics).
    #[default]
    Fixed,
    /// Through a six-DoF free-flyer joint named `root_joint` (nq = 7, nv = 6), for legged robots
    /// and humanoids.
    FreeFlyer,
}

/// What a frame marks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FrameKind {
    /// A link (URDF `<link>`), placed at the link frame.
    Body,
    /// A moving joint, placed at the joint frame (identity in its own joint).
    Joint,
    /// A fixed joint (and frame 0, the universe).
    FixedJoint,
}

/// A named frame rigidly attached to a joint's moving body.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The link or joint name (frame 0 is `"universe"`).
    pub name: String,
    /// What the frame marks.
    pub kind: FrameKind,
    /// Index of the joint whose body carries the frame.
    pub parent_joint: usize,
    /// Index of the frame it hangs from in the description tree (0 for the universe itself).
    pub parent_frame: usize,
    /// `X_J_F`: pose of the frame in the joint frame of `parent_joint`.
    pub placement: Pose,
}

/// A joint of the compiled tree. Joint 0 is the universe; joints are numbered depth-first, so a
/// joint's parent always has a smaller index and its subtree is a contiguous range.
#[derive(Clone, Debug, PartialEq)]
pub struct JointModel {
    /// Name (URDF joint name; `"universe"` for joint 0, `"root_joint"` for a free-flyer root).
    pub name: String,
    /// What it does.
    pub kind: JointKind,
    /// Index of the parent joint (0 for the universe and its children).
    pub parent: usize,
    /// `X_parent_J`: pose of this joint's frame in the parent joint's frame at `q = neutral`.
    pub placement: Pose,
    /// The inertia of the body this joint moves, expressed in the joint frame, with the bodies
    /// attached to it by fixed joints merged in.
    pub inertia: Inertia,
    /// First index of this joint in `q`.
    pub idx_q: usize,
    /// First index of this joint in `v`.
    pub idx_v: usize,
    /// Index (in the description) of the link this joint moves.
    pub link: usize,
    /// Index of this joint in the description's joints (`None` for the universe and a
    /// free-flyer root).
    pub urdf_joint: Option<usize>,
}

impl JointModel {
    /// Length of this joint's part of `q`.
    pub fn nq(&self) -> usize {
        self.kind.nq()
    }

    /// Length of this joint's part of `v`.
    pub fn nv(&self) -> usize {
        self.kind.nv()
    }
}

/// A mimic relation `q[joint] = multiplier · q[target] + offset`, kept as metadata: mimic joints
/// keep their own coordinates (as in Pinocchio's default), see [`Model::apply_mimics`].
#[derive(Clone, Debug, PartialEq)]
pub struct MimicJoint {
    /// The joint that follows (model index).
    pub joint: usize,
    /// The joint it follows (model index).
    pub target: usize,
    /// Multiplier.
    pub multiplier: f64,
    /// Offset, rad or m.
    pub offset: f64,
}

/// A robot model: built once (from URDF, a DH table or code), never changed by an algorithm, and
/// cheap to share between threads (`&Model` is all the algorithms take).
///
/// The joint order is Pinocchio's: depth-first from the root, the child joints of a link taken in
/// the byte order of their names (as urdfdom stores them), so that `q`, `v` and Jacobian columns
/// line up with Pinocchio's and its reference data.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub(crate) description: RobotDescription,
    pub(crate) root: RootJoint,
    pub(crate) joints: Vec<JointModel>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) nq: usize,
    pub(crate) nv: usize,
    pub(crate) lower: Vec<f64>,
    pub(crate) upper: Vec<f64>,
    pub(crate) velocity_limit: Vec<f64>,
    pub(crate) effort_limit: Vec<f64>,
    pub(crate) damping: Vec<f64>,
    pub(crate) friction: Vec<f64>,
    pub(crate) armature: Vec<f64>,
    pub(crate) gravity: Vector3<f64>,
    pub(crate) mimics: Vec<MimicJoint>,
    pub(crate) subtree_end: Vec<usize>,
    pub(crate) joint_index: BTreeMap<String, usize>,
    pub(crate) link_frames: Vec<usize>,
}

impl Model {
    /// Validates `description` and compiles it, with the root attached as `root` says. Warnings
    /// (see [`WarningKind`](crate::WarningKind)) do not stop it and are not returned: use
    /// [`Model::with_warnings`] to see them or to refuse them.
    ///
    /// # Errors
    /// [`Error::Invalid`] listing every problem of the description.
    pub fn new(description: RobotDescription, root: RootJoint) -> Result<Model> {
        Model::with_warnings(description, root).map(|loaded| loaded.model)
    }

    /// [`Model::new`], with the warnings: what is dubious but loadable (a non-physical inertia, a
    /// joint that moves no mass, reversed limits, an unusable shape, an ignored mimic), each
    /// naming its element. What a warning drops (a shape, a colour, a `<mimic>`) is not in the
    /// model's description.
    ///
    /// # Errors
    /// [`Error::Invalid`] listing every problem of the description.
    pub fn with_warnings(mut description: RobotDescription, root: RootJoint) -> Result<Loaded> {
        let at = crate::validate::Nowhere;
        let found = crate::validate::review(&mut description, &at);
        if !found.problems.is_empty() {
            return Err(Error::Invalid {
                file: format!("robot \"{}\"", description.name),
                problems: found.problems,
            });
        }
        let mut warnings = found.warnings;
        let model = crate::compile::compile(description, root);
        warnings.extend(crate::compile::inertia_warnings(&model, &at));
        Ok(Loaded { model, warnings })
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.description.name
    }

    /// The description the model was compiled from (links, joints, materials as given).
    pub fn description(&self) -> &RobotDescription {
        &self.description
    }

    /// How the root is attached.
    pub fn root(&self) -> RootJoint {
        self.root
    }

    /// Length of configuration vectors `q`.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Length of velocity, acceleration and effort vectors (`v`, `a`, `τ`).
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Number of joints including the universe (joint 0).
    pub fn njoints(&self) -> usize {
        self.joints.len()
    }

    /// All joints, the universe first.
    pub fn joints(&self) -> &[JointModel] {
        &self.joints
    }

    /// Joint `i`.
    ///
    /// # Panics
    /// If `i >= njoints()` (a caller bug).
    pub fn joint(&self, i: usize) -> &JointModel {
        &self.joints[i]
    }

    /// The index of the joint named `name`.
    ///
    /// # Errors
    /// [`Error::UnknownJoint`].
    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joint_index.get(name).copied().ok_or_else(|| Error::UnknownJoint(name.to_owned()))
    }

    /// `parents()[i]`: the parent joint of joint `i` (len [`njoints`](Self::njoints)).
    pub fn parents(&self) -> Vec<usize> {
        self.joints.iter().map(|j| j.parent).collect()
    }

    /// The joints whose parent is `i`, in index order.
    pub fn children(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        (i + 1..self.joints.len()).filter(move |&k| self.joints[k].parent == i)
    }

    /// The subtree of joint `i` (itself and all its descendants): a contiguous index range.
    pub fn subtree(&self, i: usize) -> core::ops::Range<usize> {
        i..self.subtree_end[i]
    }

    /// The joints from the root down to `i` (the joints that move joint `i`'s body), without the
    /// universe.
    pub fn support(&self, i: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut j = i;
        while j != 0 {
            path.push(j);
            j = self.joints[j].parent;
        }
        path.reverse();
        path
    }

    /// All frames: the universe first, then for each link and joint in depth-first order.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Frame `i`.
    ///
    /// # Panics
    /// If `i` is out of range (a caller bug).
    pub fn frame(&self, i: usize) -> &Frame {
        &self.frames[i]
    }

    /// The index of the frame named `name`; a link's frame is preferred when a link and a joint
    /// share the name.
    ///
    /// # Errors
    /// [`Error::UnknownFrame`].
    pub fn frame_index(&self, name: &str) -> Result<usize> {
        self.frame_index_of_kind(name, FrameKind::Body).or_else(|_| {
            self.frames
                .iter()
                .position(|f| f.name == name)
                .ok_or_else(|| Error::UnknownFrame(name.to_owned()))
        })
    }

    /// The index of the frame named `name` of `kind`.
    ///
    /// # Errors
    /// [`Error::UnknownFrame`].
    pub fn frame_index_of_kind(&self, name: &str, kind: FrameKind) -> Result<usize> {
        self.frames
            .iter()
            .position(|f| f.name == name && f.kind == kind)
            .ok_or_else(|| Error::UnknownFrame(name.to_owned()))
    }

    /// The body frame of link `name`.
    ///
    /// # Errors
    /// [`Error::UnknownLink`].
    pub fn link_frame(&self, name: &str) -> Result<usize> {
        self.description
            .links
            .iter()
            .position(|l| l.name == name)
            .map(|i| self.link_frames[i])
            .ok_or_else(|| Error::UnknownLink(name.to_owned()))
    }

    /// Lower bounds of `q` (len [`nq`](Self::nq)): URDF lower limits for revolute and prismatic
    /// joints, −1 for cosine/sine/quaternion entries, −∞ where unbounded.
    pub fn lower_limits(&self) -> &[f64] {
        &self.lower
    }

    /// Upper bounds of `q` (len [`nq`](Self::nq)).
    pub fn upper_limits(&self) -> &[f64] {
        &self.upper
    }

    /// Velocity limits (len [`nv`](Self::nv)), rad/s or m/s; ∞ where none is given.
    pub fn velocity_limits(&self) -> &[f64] {
        &self.velocity_limit
    }

    /// Effort limits (len [`nv`](Self::nv)), N·m or N; ∞ where none is given.
    pub fn effort_limits(&self) -> &[f64] {
        &self.effort_limit
    }

    /// Viscous damping per velocity coordinate (len [`nv`](Self::nv)), from `<dynamics>`.
    pub fn damping(&self) -> &[f64] {
        &self.damping
    }

    /// Coulomb friction per velocity coordinate (len [`nv`](Self::nv)), from `<dynamics>`.
    pub fn friction(&self) -> &[f64] {
        &self.friction
    }

    /// Armature per velocity coordinate (len [`nv`](Self::nv), kg·m² or kg): inertia that moves
    /// with the joint coordinate alone, such as a motor rotor behind a gear, `I_m · η²` (the
    /// notes' motor model). Zero unless set by [`with_armature`](Self::with_armature) or
    /// [`with_rotor_inertia`](Self::with_rotor_inertia) — URDF has no element for it, and
    /// Pinocchio's default is zero too. The dynamics algorithms add it to `M`'s diagonal.
    pub fn armature(&self) -> &[f64] {
        &self.armature
    }

    /// The same model with armature `armature` (len [`nv`](Self::nv), kg·m² or kg).
    ///
    /// # Errors
    /// [`Error::Configuration`] for a wrong length or an entry that is negative or not finite,
    /// naming the coordinate's joint.
    pub fn with_armature(mut self, armature: &[f64]) -> Result<Model> {
        if armature.len() != self.nv {
            return Err(Error::Configuration(format!(
                "armature has {} values, the model \"{}\" needs nv = {}",
                armature.len(),
                self.name(),
                self.nv
            )));
        }
        for (k, a) in armature.iter().enumerate() {
            if !(a.is_finite() && *a >= 0.0) {
                let joint = self.joints.iter().find(|j| (j.idx_v..j.idx_v + j.nv()).contains(&k));
                return Err(Error::Configuration(format!(
                    "armature[{k}] (joint \"{}\") = {a} must be finite and ≥ 0",
                    joint.map_or("?", |j| j.name.as_str())
                )));
            }
        }
        self.armature.copy_from_slice(armature);
        Ok(self)
    }

    /// The same model with the rotor of joint `joint` reflected through its gear: armature
    /// `rotor_inertia · gear_ratio²` (kg·m²; `gear_ratio` = motor turns per joint turn) on each
    /// of the joint's velocity coordinates.
    ///
    /// # Errors
    /// [`Error::UnknownJoint`] for a missing joint, [`Error::Configuration`]
    /// for a negative or non-finite inertia or ratio.
    pub fn with_rotor_inertia(
        self,
        joint: &str,
        rotor_inertia: f64,
        gear_ratio: f64,
    ) -> Result<Model> {
        let i = self.joint_index(joint)?;
        if !(rotor_inertia.is_finite() && rotor_inertia >= 0.0 && gear_ratio.is_finite()) {
            return Err(Error::Configuration(format!(
                "joint \"{joint}\": rotor inertia {rotor_inertia} kg·m² and gear ratio {gear_ratio} must be finite, the inertia ≥ 0"
            )));
        }
        let mut armature = self.armature.clone();
        let j = &self.joints[i];
        for a in &mut armature[j.idx_v..j.idx_v + j.nv()] {
            *a = rotor_inertia * gear_ratio * gear_ratio;
        }
        self.with_armature(&armature)
    }

    /// Gravity in the world frame, m/s² (default `[0, 0, −9.81]`).
    pub fn gravity(&self) -> &Vector3<f64> {
        &self.gravity
    }

    /// The same model with another gravity vector (m/s², world frame).
    pub fn with_gravity(mut self, gravity: Vector3<f64>) -> Model {
        self.gravity = gravity;
        self
    }

    /// The mimic relations (metadata; mimic joints keep their own coordinates).
    pub fn mimics(&self) -> &[MimicJoint] {
        &self.mimics
    }

    /// Total mass, kg (the fixed root's own mass included).
    pub fn total_mass(&self) -> f64 {
        // A fold from +0 (an empty `sum` of floats is −0).
        self.description
            .links
            .iter()
            .filter_map(|l| l.inertial.as_ref())
            .fold(0.0, |total, i| total + i.mass)
    }

    /// The neutral configuration (len [`nq`](Self::nq)): zero angles and displacements, unit
    /// cosines, identity quaternions — as in Pinocchio, even where a joint's range excludes zero.
    pub fn neutral(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.nq];
        for j in &self.joints {
            j.kind.neutral(&mut q[j.idx_q..j.idx_q + j.nq()]);
        }
        q
    }

    /// The largest extent (m) a configuration may give the model: where the sum of every joint
    /// placement's length and every translational coordinate of `q` stays below it, every frame
    /// position, and every difference of two (a Jacobian column, a position error), is finite in
    /// f64 with room for products with unit vectors and velocities.
    pub const MAX_EXTENT: f64 = 1e300;

    /// Refuses a configuration whose translational coordinates (prismatic displacements, planar
    /// and free-flyer positions) would carry frame positions beyond [`MAX_EXTENT`](Self::MAX_EXTENT)
    /// m — the sum of the placements' lengths and the coordinates' magnitudes, a bound on any
    /// frame's distance from the world origin. `q`: len [`nq`](Self::nq), finite.
    ///
    /// # Errors
    /// [`Error::Configuration`] naming the joint with the largest translational coordinate.
    pub fn check_extent(&self, q: &[f64], what: &str) -> Result<()> {
        let mut extent = 0.0;
        let mut largest: Option<(&str, usize, f64)> = None;
        for j in &self.joints {
            extent += j.placement.translation.norm();
            let translational: &[usize] = match j.kind {
                JointKind::Prismatic(_) => &[0],
                JointKind::Planar { .. } => &[0, 1],
                JointKind::FreeFlyer => &[0, 1, 2],
                _ => &[],
            };
            for &k in translational {
                let i = j.idx_q + k;
                extent += q[i].abs();
                if largest.is_none_or(|(_, _, x)| q[i].abs() > x.abs()) {
                    largest = Some((&j.name, i, q[i]));
                }
            }
        }
        if extent <= Self::MAX_EXTENT {
            return Ok(());
        }
        let named = match largest {
            Some((name, i, x)) => format!("{what}: joint \"{name}\" at {x:e} m (q[{i}])"),
            None => what.to_owned(),
        };
        Err(Error::Configuration(format!(
            "{named}: the model's placements and translational coordinates sum to {extent:e} m, \
             beyond {:e} m, where frame positions would overflow f64",
            Self::MAX_EXTENT
        )))
    }

    /// A random configuration within the limits (len [`nq`](Self::nq)), reproducible from the
    /// generator's seed; see [`JointKind::random`] for unbounded joints.
    pub fn random_configuration(&self, rng: &mut Rng) -> Vec<f64> {
        let mut q = vec![0.0; self.nq];
        for j in &self.joints {
            let r = j.idx_q..j.idx_q + j.nq();
            j.kind.random(&self.lower[r.clone()], &self.upper[r.clone()], rng, &mut q[r]);
        }
        q
    }

    /// Sets each mimic joint's coordinate from its target: `q[m] = multiplier · q[t] + offset`
    /// (for continuous joints, on the angle). `q`: len [`nq`](Self::nq).
    pub fn apply_mimics(&self, q: &mut [f64]) {
        assert_eq!(q.len(), self.nq, "q must have length nq");
        for m in &self.mimics {
            let (t, j) = (&self.joints[m.target], &self.joints[m.joint]);
            let angle = |q: &[f64], jm: &JointModel| match jm.kind {
                JointKind::Continuous(_) => q[jm.idx_q + 1].atan2(q[jm.idx_q]),
                _ => q[jm.idx_q],
            };
            let value = m.multiplier * angle(q, t) + m.offset;
            match j.kind {
                JointKind::Continuous(_) => {
                    q[j.idx_q] = value.cos();
                    q[j.idx_q + 1] = value.sin();
                }
                _ => q[j.idx_q] = value,
            }
        }
    }

    /// The coordinates of `q` that are outside the limits (by more than `tolerance`), or that are
    /// not finite, and unit-norm violations of continuous, planar and free-flyer parts.
    pub fn limit_violations(&self, q: &[f64], tolerance: f64) -> Vec<LimitViolation> {
        assert_eq!(q.len(), self.nq, "q must have length nq");
        let mut out = Vec::new();
        for j in &self.joints {
            let range = j.idx_q..j.idx_q + j.nq();
            for (k, ((&v, &lo), &hi)) in range.clone().zip(
                q[range.clone()].iter().zip(&self.lower[range.clone()]).zip(&self.upper[range]),
            ) {
                if !v.is_finite() || v < lo - tolerance || v > hi + tolerance {
                    out.push(LimitViolation {
                        joint: j.name.clone(),
                        index: k,
                        value: v,
                        lower: lo,
                        upper: hi,
                    });
                }
            }
            let unit_part = match j.kind {
                JointKind::Continuous(_) => Some(j.idx_q..j.idx_q + 2),
                JointKind::Planar { .. } => Some(j.idx_q + 2..j.idx_q + 4),
                JointKind::FreeFlyer => Some(j.idx_q + 3..j.idx_q + 7),
                _ => None,
            };
            if let Some(r) = unit_part {
                let norm = q[r.clone()].iter().map(|x| x * x).sum::<f64>().sqrt();
                if (norm - 1.0).abs() > tolerance.max(1e-9) {
                    out.push(LimitViolation {
                        joint: j.name.clone(),
                        index: r.start,
                        value: norm,
                        lower: 1.0,
                        upper: 1.0,
                    });
                }
            }
        }
        out
    }

    /// `true` if `q` (len [`nq`](Self::nq)) is within every limit (see
    /// [`limit_violations`](Self::limit_violations), with [`LIMIT_TOLERANCE`]).
    pub fn within_limits(&self, q: &[f64]) -> bool {
        self.limit_violations(q, LIMIT_TOLERANCE).is_empty()
    }

    /// World pose `X_WF` of frame `frame` at `q` (len [`nq`](Self::nq)), composing
    /// `placement · X_J(q_j)` from the frame's joint up to the root.
    ///
    /// A reference formula for checks and one-off queries: it recomputes every supporting joint
    /// on each call. Loops that evaluate many frames or configurations use the kinematics
    /// crate's `forward_kinematics` with its reusable `Data`.
    ///
    /// # Panics
    /// If `frame` is out of range or `q` is shorter than [`nq`](Self::nq) (caller bugs).
    pub fn frame_pose_at(&self, q: &[f64], frame: usize) -> Pose {
        assert!(q.len() == self.nq, "q has length {}, the model needs nq = {}", q.len(), self.nq);
        let f = &self.frames[frame];
        let mut x = f.placement;
        let mut j = f.parent_joint;
        while j != 0 {
            let jm = &self.joints[j];
            x = jm.placement * jm.kind.transform(&q[jm.idx_q..jm.idx_q + jm.nq()]) * x;
            j = jm.parent;
        }
        x
    }
}

/// A coordinate of a configuration outside its bounds.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitViolation {
    /// The joint.
    pub joint: String,
    /// Index into `q`.
    pub index: usize,
    /// The value (for unit-norm parts: the norm found).
    pub value: f64,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

impl core::fmt::Display for LimitViolation {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.lower == self.upper {
            write!(
                f,
                "joint \"{}\": q[{}..] has norm {} (must be 1)",
                self.joint, self.index, self.value
            )
        } else {
            write!(
                f,
                "joint \"{}\": q[{}] = {} is outside [{}, {}]",
                self.joint, self.index, self.value, self.lower, self.upper
            )
        }
    }
}
