//! The checks every description passes before it becomes a [`Model`](crate::Model), sorted into
//! errors — the description cannot be a robot: tree structure, names, limits, axes, masses,
//! mimic targets, non-finite numbers — and warnings — it can, but something is dubious:
//! non-physical inertias, reversed limits, unusable shapes and colours, ignored mimics. Every
//! finding is collected, so a file with several mistakes reports them all at once. What a
//! warning drops (a shape, a colour, a `<mimic>`) is removed from the description here.

use std::collections::{BTreeMap, BTreeSet};

use linkwork_geometry::spatial::{InertiaDefect, inertia_defect};

use crate::description::{Geometry, JointType, Origin, RobotDescription};
use crate::error::{Problem, Warning, WarningKind};

/// Errors and warnings, each with its element and line.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Findings {
    pub(crate) problems: Vec<Problem>,
    pub(crate) warnings: Vec<Warning>,
}

impl Findings {
    pub(crate) fn extend(&mut self, other: Findings) {
        self.problems.extend(other.problems);
        self.warnings.extend(other.warnings);
    }

    /// Both lists in line order (stable, so findings of one element keep their order).
    pub(crate) fn sort(&mut self) {
        self.problems.sort_by_key(|p| p.line.unwrap_or(usize::MAX));
        self.warnings.sort_by_key(|w| w.line.unwrap_or(usize::MAX));
    }
}

/// Where an element of a description was written, for messages. Descriptions built in code have
/// no locations.
pub(crate) trait Locate {
    /// Line of the `<robot>` element.
    fn robot_line(&self) -> Option<usize>;
    /// Line of link or joint `i` (document order).
    fn line(&self, kind: Kind, i: usize) -> Option<usize>;
    /// Line of the `n`-th child element `part` (e.g. "visual", "limit") of link or joint `i`.
    fn part_line(&self, kind: Kind, i: usize, part: &str, n: usize) -> Option<usize>;
}

/// A link or a joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    Link,
    Joint,
}

/// No locations (descriptions built in code or from DH tables).
pub(crate) struct Nowhere;

impl Locate for Nowhere {
    fn robot_line(&self) -> Option<usize> {
        None
    }
    fn line(&self, _: Kind, _: usize) -> Option<usize> {
        None
    }
    fn part_line(&self, _: Kind, _: usize, _: &str, _: usize) -> Option<usize> {
        None
    }
}

/// A place in the description: link or joint `i` named `name`, optionally its `n`-th `part`.
#[derive(Clone, Copy)]
pub(crate) struct At<'a> {
    kind: Kind,
    i: usize,
    name: &'a str,
    part: Option<(&'a str, usize)>,
}

impl<'a> At<'a> {
    pub(crate) fn link(i: usize, name: &'a str) -> Self {
        At { kind: Kind::Link, i, name, part: None }
    }
    pub(crate) fn joint(i: usize, name: &'a str) -> Self {
        At { kind: Kind::Joint, i, name, part: None }
    }
    /// The first `part` of this link or joint.
    pub(crate) fn part(self, part: &'a str) -> Self {
        self.nth(part, 0)
    }
    /// The `n`-th `part` of this link or joint.
    pub(crate) fn nth(self, part: &'a str, n: usize) -> Self {
        At { part: Some((part, n)), ..self }
    }

    /// The element's name for messages and its line.
    pub(crate) fn locate(&self, at: &dyn Locate) -> (String, Option<usize>) {
        let what = match self.kind {
            Kind::Link => "link",
            Kind::Joint => "joint",
        };
        let line = self
            .part
            .and_then(|(p, n)| at.part_line(self.kind, self.i, p, n))
            .or_else(|| at.line(self.kind, self.i));
        let element = match self.part {
            Some((p, _)) => format!("{what} \"{}\" <{p}>", self.name),
            None => format!("{what} \"{}\"", self.name),
        };
        (element, line)
    }
}

pub(crate) struct Checker<'a> {
    pub(crate) at: &'a dyn Locate,
    pub(crate) found: Findings,
}

impl Checker<'_> {
    pub(crate) fn problem(&mut self, place: At<'_>, message: String) {
        let (element, line) = place.locate(self.at);
        self.found.problems.push(Problem::new(element, line, message));
    }

    pub(crate) fn warn(&mut self, kind: WarningKind, place: At<'_>, message: String) {
        let (element, line) = place.locate(self.at);
        self.found.warnings.push(Warning::new(kind, element, line, message));
    }

    fn robot_problem(&mut self, d: &RobotDescription, message: String) {
        let element = format!("robot \"{}\"", d.name);
        self.found.problems.push(Problem::new(element, self.at.robot_line(), message));
    }
}

fn non_finite(values: &[f64]) -> Option<f64> {
    values.iter().copied().find(|v| !v.is_finite())
}

fn origin_problem(o: &Origin) -> Option<String> {
    non_finite(&o.xyz)
        .map(|v| format!("origin xyz is not finite ({v})"))
        .or_else(|| non_finite(&o.rpy).map(|v| format!("origin rpy is not finite ({v})")))
}

/// A non-finite number of a shape (an error, as everywhere).
fn geometry_non_finite(g: &Geometry) -> Option<f64> {
    match g {
        Geometry::Box { size } => non_finite(size),
        Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
            non_finite(&[*radius, *length])
        }
        Geometry::Sphere { radius } => non_finite(&[*radius]),
        Geometry::Mesh(m) => m.scale.and_then(|s| non_finite(&s)),
    }
}

/// Why a shape with finite numbers cannot be used, if it cannot: a zero or negative size, an
/// empty mesh file name, a zero mesh scale. (Kinematics and dynamics do not need shapes, so the
/// reader drops such a shape with a warning.)
pub(crate) fn geometry_problem(g: &Geometry) -> Option<String> {
    let positive =
        |what: &str, v: f64| (v <= 0.0).then(|| format!("{what} must be positive, got {v}"));
    match g {
        Geometry::Box { size } => size.iter().find_map(|&s| positive("box size", s)),
        Geometry::Cylinder { radius, length } => {
            positive("cylinder radius", *radius).or_else(|| positive("cylinder length", *length))
        }
        Geometry::Capsule { radius, length } => {
            positive("capsule radius", *radius).or_else(|| positive("capsule length", *length))
        }
        Geometry::Sphere { radius } => positive("sphere radius", *radius),
        Geometry::Mesh(m) => {
            if m.filename.trim().is_empty() {
                Some("mesh filename is empty".to_owned())
            } else {
                m.scale.and_then(|s| {
                    s.contains(&0.0).then(|| format!("mesh scale {s:?} has a zero component"))
                })
            }
        }
    }
}

/// Why a colour cannot be used: a component outside `[0, 1]`.
pub(crate) fn color_problem(rgba: &[f64]) -> Option<String> {
    rgba.iter()
        .any(|x| !(0.0..=1.0).contains(x))
        .then(|| format!("colour {rgba:?} is outside [0, 1]"))
}

/// `true` for the joint types whose one coordinate a `<mimic>` can follow or set.
fn one_dof(t: JointType) -> bool {
    matches!(t, JointType::Revolute | JointType::Continuous | JointType::Prismatic)
}

/// Every finding of `d`, with what the warnings drop removed from it; no problems means valid.
pub(crate) fn review(d: &mut RobotDescription, at: &dyn Locate) -> Findings {
    let mut c = Checker { at, found: Findings::default() };
    if d.links.is_empty() {
        c.robot_problem(d, "has no links".into());
        return c.found;
    }
    check_names(d, &mut c);
    check_links(d, &mut c);
    check_joints(d, &mut c);
    check_tree(d, &mut c);
    check_mimics(d, &mut c);
    c.found.sort();
    c.found
}

fn check_names(d: &RobotDescription, c: &mut Checker<'_>) {
    let mut seen = BTreeSet::new();
    for (i, l) in d.links.iter().enumerate() {
        if l.name.is_empty() {
            c.problem(At::link(i, ""), "has an empty name".into());
        } else if !seen.insert(l.name.as_str()) {
            c.problem(At::link(i, &l.name), "is defined twice (link names must be unique)".into());
        }
    }
    let mut seen = BTreeSet::new();
    for (i, j) in d.joints.iter().enumerate() {
        if j.name.is_empty() {
            c.problem(At::joint(i, ""), "has an empty name".into());
        } else if !seen.insert(j.name.as_str()) {
            c.problem(
                At::joint(i, &j.name),
                "is defined twice (joint names must be unique)".into(),
            );
        }
    }
}

fn check_links(d: &mut RobotDescription, c: &mut Checker<'_>) {
    for (i, l) in d.links.iter_mut().enumerate() {
        if let Some(inertial) = &l.inertial {
            let place = At::link(i, &l.name).part("inertial");
            if let Some(m) = origin_problem(&inertial.origin) {
                c.problem(place, m);
            }
            let mass = inertial.mass;
            if !mass.is_finite() {
                c.problem(place, format!("mass is not finite ({mass})"));
            } else if mass < 0.0 {
                c.problem(place, format!("mass is negative ({mass} kg)"));
            }
            match inertia_defect(&inertial.inertia_matrix()) {
                Err(e) => c.problem(place, e.to_string()),
                Ok(Some(defect @ InertiaDefect::Indefinite(_))) => {
                    c.warn(WarningKind::IndefiniteInertia, place, defect.to_string());
                }
                Ok(Some(defect @ InertiaDefect::TriangleInequality(_))) => {
                    c.warn(WarningKind::TriangleInequality, place, defect.to_string());
                }
                Ok(None) => {}
            }
        }
        let name = l.name.as_str();
        let mut n = 0;
        l.visuals.retain_mut(|v| {
            let place = At::link(i, name).nth("visual", n);
            n += 1;
            if !keep_shape(c, place, &v.origin, &v.geometry) {
                return false;
            }
            if let Some(m) = &mut v.material
                && let Some(rgba) = m.color
            {
                if let Some(x) = non_finite(&rgba) {
                    c.problem(place, format!("material colour is not finite ({x})"));
                } else if let Some(why) = color_problem(&rgba) {
                    c.warn(WarningKind::InvalidColor, place, why);
                    m.color = None;
                }
            }
            true
        });
        let mut n = 0;
        l.collisions.retain(|col| {
            n += 1;
            keep_shape(c, At::link(i, name).nth("collision", n - 1), &col.origin, &col.geometry)
        });
    }
}

/// Checks the origin and shape of a `<visual>` or `<collision>` at `place`: `false` when the
/// shape cannot be used and the element is dropped (a warning); non-finite numbers are errors.
fn keep_shape(c: &mut Checker<'_>, place: At<'_>, origin: &Origin, geometry: &Geometry) -> bool {
    if let Some(m) = origin_problem(origin) {
        c.problem(place, m);
    }
    if let Some(x) = geometry_non_finite(geometry) {
        c.problem(place, format!("a size of the geometry is not finite ({x})"));
    } else if let Some(why) = geometry_problem(geometry) {
        c.warn(WarningKind::GeometryDropped, place, why);
        return false;
    }
    true
}

fn check_joints(d: &RobotDescription, c: &mut Checker<'_>) {
    let links: BTreeSet<&str> = d.links.iter().map(|l| l.name.as_str()).collect();
    for (i, j) in d.joints.iter().enumerate() {
        let at = At::joint(i, &j.name);
        for (role, link) in [("parent", &j.parent), ("child", &j.child)] {
            if !links.contains(link.as_str()) {
                c.problem(at.part(role), format!("{role} link \"{link}\" does not exist"));
            }
        }
        if j.parent == j.child {
            c.problem(at, format!("connects link \"{}\" to itself", j.parent));
        }
        if let Some(m) = origin_problem(&j.origin) {
            c.problem(at.part("origin"), m);
        }
        if let Some(v) = non_finite(&j.axis) {
            c.problem(at.part("axis"), format!("axis is not finite ({v})"));
        } else if j.joint_type != JointType::Fixed && j.joint_type != JointType::Floating {
            let largest = j.axis.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            if largest < 1e-12 {
                c.problem(at.part("axis"), "axis is zero; it must give a direction".into());
            }
        }
        let needs_limit = matches!(j.joint_type, JointType::Revolute | JointType::Prismatic);
        match (&j.limit, needs_limit) {
            (None, true) => c.problem(
                at,
                format!("a {} joint needs <limit lower upper effort velocity> (without it urdf-rs would silently use zeros)", j.joint_type.as_str()),
            ),
            (Some(l), _) => {
                let limit = at.part("limit");
                for (what, v) in [("lower", l.lower), ("upper", l.upper), ("effort", l.effort), ("velocity", l.velocity)] {
                    if v.is_nan() {
                        c.problem(limit, format!("{what} is NaN"));
                    }
                }
                if needs_limit && !(l.lower.is_finite() && l.upper.is_finite()) {
                    c.problem(limit, format!("a {} joint needs finite lower and upper limits (use a continuous joint for unlimited rotation)", j.joint_type.as_str()));
                }
                if needs_limit && l.lower > l.upper {
                    c.warn(WarningKind::ReversedLimits, limit, format!("lower limit {} is above upper limit {}", l.lower, l.upper));
                }
                if l.velocity < 0.0 {
                    c.problem(limit, format!("velocity limit is negative ({})", l.velocity));
                }
                if l.effort < 0.0 {
                    c.problem(limit, format!("effort limit is negative ({})", l.effort));
                }
            }
            (None, false) => {}
        }
        if let Some(dy) = &j.dynamics {
            for (what, v) in [("damping", dy.damping), ("friction", dy.friction)] {
                if !v.is_finite() {
                    c.problem(at.part("dynamics"), format!("{what} is not finite ({v})"));
                } else if v < 0.0 {
                    c.warn(
                        WarningKind::NegativeJointDynamics,
                        at.part("dynamics"),
                        format!("{what} is negative ({v})"),
                    );
                }
            }
        }
        if let Some(s) = &j.safety_controller
            && let Some(v) =
                non_finite(&[s.soft_lower_limit, s.soft_upper_limit, s.k_position, s.k_velocity])
        {
            c.problem(at.part("safety_controller"), format!("a value is not finite ({v})"));
        }
        if let Some(cal) = &j.calibration
            && let Some(v) = [cal.rising, cal.falling].iter().flatten().find(|v| !v.is_finite())
        {
            c.problem(at.part("calibration"), format!("a value is not finite ({v})"));
        }
    }
}

/// The cycles of a graph in which every node has at most one successor (`next`): each cycle
/// once, as the nodes met when following `next` from one of them. Iterative and linear in the
/// number of nodes.
fn cycles(n: usize, next: impl Fn(usize) -> Option<usize>) -> Vec<Vec<usize>> {
    // 0: not visited, 1: on the current walk, 2: done.
    let mut state = vec![0u8; n];
    let mut found = Vec::new();
    let mut walk = Vec::new();
    for start in 0..n {
        walk.clear();
        let mut k = start;
        let closed = loop {
            match state[k] {
                0 => {
                    state[k] = 1;
                    walk.push(k);
                    match next(k) {
                        Some(m) => k = m,
                        None => break false,
                    }
                }
                1 => break true,
                _ => break false,
            }
        };
        if closed && let Some(from) = walk.iter().position(|&w| w == k) {
            found.push(walk[from..].to_vec());
        }
        for &w in &walk {
            state[w] = 2;
        }
    }
    found
}

/// One root, every link reached from it exactly once; a cycle or a closed loop names its joints
/// and links.
fn check_tree(d: &RobotDescription, c: &mut Checker<'_>) {
    // A name defined twice (an error of its own) stands for its first definition; the second
    // takes no part in the tree.
    let mut index: BTreeMap<&str, usize> = BTreeMap::new();
    for (i, l) in d.links.iter().enumerate() {
        index.entry(l.name.as_str()).or_insert(i);
    }
    let first = |i: usize| index.get(d.links[i].name.as_str()) == Some(&i);
    // The first joint that names each link as its child.
    let mut parent_joint: Vec<Option<usize>> = vec![None; d.links.len()];
    for (i, j) in d.joints.iter().enumerate() {
        let Some(&child) = index.get(j.child.as_str()) else { continue };
        if let Some(first) = parent_joint[child] {
            let message = format!(
                "closes a loop: link \"{}\" is already the child of joint \"{}\", and a link has one parent (closed kinematic loops are not supported)",
                j.child, d.joints[first].name
            );
            c.problem(At::joint(i, &j.name).part("child"), message);
        } else {
            parent_joint[child] = Some(i);
        }
    }
    let roots: Vec<usize> =
        (0..d.links.len()).filter(|&i| first(i) && parent_joint[i].is_none()).collect();
    if roots.len() > 1 {
        let names: Vec<&str> = roots.iter().map(|&i| d.links[i].name.as_str()).collect();
        c.robot_problem(
            d,
            format!(
                "has {} root links ({}); exactly one link may have no parent joint",
                roots.len(),
                quote_list(&names)
            ),
        );
    }
    // Links whose chain of parents never ends hang in a cycle (with no root at all, every link
    // does). A parent that does not exist ends the chain: that is reported on its joint.
    let parent_link =
        |l: usize| parent_joint[l].and_then(|j| index.get(d.joints[j].parent.as_str()).copied());
    for cycle in cycles(d.links.len(), parent_link) {
        // `cycle` goes from child to parent; the message goes down the tree, parent to child.
        let first = cycle[0];
        let mut path = format!("link \"{}\"", d.links[first].name);
        let mut joints = Vec::new();
        for &k in cycle.iter().rev() {
            let joint = parent_joint[k].map_or("", |j| d.joints[j].name.as_str());
            joints.push(joint);
            path.push_str(&format!(" → joint \"{joint}\" → link \"{}\"", d.links[k].name));
        }
        c.robot_problem(
            d,
            format!(
                "joints {} form a cycle, so its links cannot be reached from a root: {path}",
                quote_list(&joints)
            ),
        );
    }
}

fn check_mimics(d: &mut RobotDescription, c: &mut Checker<'_>) {
    let index: BTreeMap<String, usize> =
        d.joints.iter().enumerate().map(|(i, j)| (j.name.clone(), i)).collect();
    // First what is wrong or ignored in each <mimic> on its own.
    for i in 0..d.joints.len() {
        let j = &d.joints[i];
        let Some(m) = &j.mimic else { continue };
        let at = At::joint(i, &j.name).part("mimic");
        if !m.multiplier.is_finite() || !m.offset.is_finite() {
            c.problem(
                at,
                format!(
                    "multiplier and offset must be finite, got {} and {}",
                    m.multiplier, m.offset
                ),
            );
        }
        let ignored = match index.get(&m.joint) {
            _ if !one_dof(j.joint_type) => Some(format!(
                "a {} joint cannot follow \"{}\"; the <mimic> is ignored",
                j.joint_type.as_str(),
                m.joint
            )),
            None => {
                c.problem(at, format!("mimics joint \"{}\", which does not exist", m.joint));
                None
            }
            Some(&t) if t == i => {
                c.problem(at, "mimics itself".into());
                None
            }
            Some(&t) if !one_dof(d.joints[t].joint_type) => Some(format!(
                "mimics the {} joint \"{}\", which has no coordinate to follow; the <mimic> is ignored",
                d.joints[t].joint_type.as_str(),
                m.joint
            )),
            Some(_) => None,
        };
        if let Some(message) = ignored {
            c.warn(WarningKind::MimicIgnored, at, message);
            d.joints[i].mimic = None;
        }
    }
    // Then cycles among the mimics that remain (one joint mimicking itself is reported above).
    let target = |k: usize| d.joints[k].mimic.as_ref().and_then(|m| index.get(&m.joint)).copied();
    for cycle in cycles(d.joints.len(), target) {
        if cycle.len() < 2 {
            continue;
        }
        let first = cycle[0];
        let mut names: Vec<&str> = cycle.iter().map(|&k| d.joints[k].name.as_str()).collect();
        names.push(&d.joints[first].name);
        let message = format!("mimic relations form a cycle: {}", names.join(" → "));
        c.problem(At::joint(first, &d.joints[first].name).part("mimic"), message);
    }
}

fn quote_list(names: &[&str]) -> String {
    names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", ")
}
