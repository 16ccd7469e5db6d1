//! The element-level pass over a URDF file, on the located element tree. It reports what makes
//! the file unusable — a missing required element or attribute, a number that does not parse or
//! is not finite, an unknown joint type — as errors, and what urdfdom tolerates as warnings, and
//! it *cleans* the tree of the latter so that urdf-rs reads exactly what was accepted: a repeated
//! element keeps its first instance (as urdfdom does), a `<visual>` or `<collision>` whose shape
//! cannot be used is dropped, a colour or texture that cannot be used is removed, an unnamed
//! material gets an empty name, a second top-level material of the same name is dropped.

use super::xml::Element;
use crate::description::{Geometry, JointType, Mesh};
use crate::error::{Problem, Warning, WarningKind};
use crate::validate::{self, Findings};

/// URDF version of `<robot version>` (1.0 when absent or malformed, like urdfdom).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Version(pub(crate) u32, pub(crate) u32);

impl Version {
    pub(crate) fn of(robot: &Element) -> Version {
        robot
            .attr("version")
            .and_then(|v| {
                let (a, b) = v.trim().split_once('.')?;
                Some(Version(a.parse().ok()?, b.parse().ok()?))
            })
            .unwrap_or(Version(1, 0))
    }
}

/// Why an attribute's numbers cannot be used.
enum Bad {
    Missing,
    /// Not `count` numbers.
    Malformed,
    /// Numbers, but one is NaN or infinite.
    NonFinite,
}

/// The `count` numbers of attribute `attr` of `e`.
fn parse_numbers(e: &Element, attr: &str, count: usize) -> Result<Vec<f64>, Bad> {
    let text = e.attr(attr).ok_or(Bad::Missing)?;
    let parsed: Vec<f64> = text
        .split_whitespace()
        .map(str::parse::<f64>)
        .collect::<Result<_, _>>()
        .map_err(|_| Bad::Malformed)?;
    if parsed.len() != count {
        return Err(Bad::Malformed);
    }
    if parsed.iter().any(|x| !x.is_finite()) {
        return Err(Bad::NonFinite);
    }
    Ok(parsed)
}

fn what(count: usize) -> String {
    if count == 1 { "a number".to_owned() } else { format!("{count} numbers") }
}

/// `true` for a missing or blank attribute.
fn blank(e: &Element, attr: &str) -> bool {
    e.attr(attr).is_none_or(|v| v.trim().is_empty())
}

struct Schema {
    version: Version,
    found: Findings,
}

/// The name of `e` for messages: the owner itself (`joint "elbow"`) or a sub-element of it
/// (`joint "elbow" <limit>`).
fn element_name(owner: &str, e: &Element) -> String {
    let tag = format!("<{}>", e.name);
    let is_owner = owner.ends_with(&tag)
        || (!owner.contains('<') && owner.split(' ').next() == Some(e.name.as_str()));
    if is_owner { owner.to_owned() } else { format!("{owner} {tag}") }
}

impl Schema {
    fn problem(&mut self, owner: &str, e: &Element, message: String) {
        self.found.problems.push(Problem::new(element_name(owner, e), Some(e.line), message));
    }

    fn warn(&mut self, kind: WarningKind, owner: &str, e: &Element, message: String) {
        self.found.warnings.push(Warning::new(kind, element_name(owner, e), Some(e.line), message));
    }

    /// An attribute of `count` finite numbers (`None` if absent and not required); anything
    /// else is an error.
    fn numbers(
        &mut self,
        owner: &str,
        e: &Element,
        attr: &str,
        count: usize,
        required: bool,
    ) -> Option<Vec<f64>> {
        let text = e.attr(attr).unwrap_or_default();
        match parse_numbers(e, attr, count) {
            Ok(v) => Some(v),
            Err(Bad::Missing) => {
                if required {
                    self.problem(owner, e, format!("attribute `{attr}` is missing"));
                }
                None
            }
            Err(Bad::NonFinite) => {
                self.problem(
                    owner,
                    e,
                    format!("attribute `{attr}` must be finite, got \"{text}\""),
                );
                None
            }
            Err(Bad::Malformed) => {
                let message = format!("attribute `{attr}` must be {}, got \"{text}\"", what(count));
                self.problem(owner, e, message);
                None
            }
        }
    }

    fn required_attr(&mut self, owner: &str, e: &Element, attr: &str) {
        if blank(e, attr) {
            self.problem(owner, e, format!("attribute `{attr}` is missing"));
        }
    }

    /// Keeps the first child named `name` of `parent`; later ones are removed with a warning.
    fn single(&mut self, owner: &str, parent: &mut Element, name: &str) {
        let lines: Vec<usize> = parent.children_named(name).map(|c| c.line).collect();
        if lines.len() < 2 {
            return;
        }
        let message = format!(
            "has {} <{name}> elements where one is allowed (lines {})",
            lines.len(),
            lines.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")
        );
        self.warn(WarningKind::RepeatedElement, owner, parent, message);
        let mut seen = false;
        parent.children.retain(|c| c.name != name || !std::mem::replace(&mut seen, true));
    }

    /// [`single`](Self::single), and an error when there is none.
    fn required(&mut self, owner: &str, parent: &mut Element, name: &str) -> bool {
        self.single(owner, parent, name);
        let found = parent.child(name).is_some();
        if !found {
            self.problem(owner, parent, format!("has no <{name}> element"));
        }
        found
    }

    fn origin(&mut self, owner: &str, parent: &mut Element) {
        self.single(owner, parent, "origin");
        let Some(o) = parent.child("origin") else { return };
        self.numbers(owner, o, "xyz", 3, false);
        self.numbers(owner, o, "rpy", 3, false);
        if o.attr("quat_xyzw").is_some() && self.version >= Version(1, 1) {
            if o.attr("rpy").is_some() {
                self.problem(owner, o, "gives both `rpy` and `quat_xyzw`; use one".into());
            }
            if let Some(q) = self.numbers(owner, o, "quat_xyzw", 4, false)
                && q.iter().map(|x| x * x).sum::<f64>() < 1e-12
            {
                self.problem(owner, o, "`quat_xyzw` is the zero quaternion".into());
            }
        }
    }

    /// Numbers of a shape attribute: `Err(reason)` drops the shape; a non-finite number is an
    /// error (reported here) and keeps it.
    fn shape_numbers<const N: usize>(
        &mut self,
        owner: &str,
        shape: &Element,
        attr: &str,
    ) -> Result<Option<[f64; N]>, String> {
        match parse_numbers(shape, attr, N) {
            Ok(v) => Ok(v.try_into().ok()),
            Err(Bad::NonFinite) => {
                self.numbers(owner, shape, attr, N, true);
                Ok(None)
            }
            Err(Bad::Missing) => Err(format!("<{}> has no `{attr}`", shape.name)),
            Err(Bad::Malformed) => Err(format!(
                "<{}> `{attr}` must be {}, got \"{}\"",
                shape.name,
                what(N),
                shape.attr(attr).unwrap_or_default()
            )),
        }
    }

    /// Checks the shape of `<visual>` / `<collision>` element `v`: `Err` says why it cannot be
    /// used (the element is dropped).
    fn shape(&mut self, owner: &str, v: &mut Element) -> Result<(), String> {
        self.single(owner, v, "geometry");
        let Some(g) = v.children.iter_mut().find(|c| c.name == "geometry") else {
            return Err("has no <geometry>".to_owned());
        };
        if g.children.is_empty() {
            return Err("its <geometry> is empty".to_owned());
        }
        if g.children.len() > 1 {
            let names: Vec<String> = g.children.iter().map(|c| format!("<{}>", c.name)).collect();
            let message = format!("holds the shapes {} where one is allowed", names.join(", "));
            let (owner, line) = (format!("{owner} <geometry>"), g.line);
            self.found.warnings.push(Warning::new(
                WarningKind::RepeatedElement,
                owner,
                Some(line),
                message,
            ));
            g.children.truncate(1);
        }
        let shape = &g.children[0];
        let geometry = match shape.name.as_str() {
            "box" => {
                self.shape_numbers::<3>(owner, shape, "size")?.map(|size| Geometry::Box { size })
            }
            "cylinder" | "capsule" => {
                let radius = self.shape_numbers::<1>(owner, shape, "radius")?;
                let length = self.shape_numbers::<1>(owner, shape, "length")?;
                radius.zip(length).map(|([radius], [length])| match shape.name.as_str() {
                    "cylinder" => Geometry::Cylinder { radius, length },
                    _ => Geometry::Capsule { radius, length },
                })
            }
            "sphere" => self
                .shape_numbers::<1>(owner, shape, "radius")?
                .map(|[radius]| Geometry::Sphere { radius }),
            "mesh" => {
                if blank(shape, "filename") {
                    return Err("<mesh> has no `filename`".to_owned());
                }
                let scale = if shape.attr("scale").is_some() {
                    match self.shape_numbers::<3>(owner, shape, "scale")? {
                        Some(s) => Some(s),
                        None => return Ok(()),
                    }
                } else {
                    None
                };
                let filename = shape.attr("filename").unwrap_or_default().to_owned();
                Some(Geometry::Mesh(Mesh { filename, scale, resolved: None }))
            }
            other => {
                return Err(format!(
                    "unknown geometry <{other}> (expected box, cylinder, sphere, capsule or mesh)"
                ));
            }
        };
        match geometry.as_ref().and_then(validate::geometry_problem) {
            Some(why) => Err(why),
            None => Ok(()),
        }
    }

    /// A `<material>` (inside a visual, or at top level): an unnamed one gets an empty name, an
    /// unusable colour or texture is removed.
    fn material(&mut self, owner: &str, m: &mut Element, top_level: bool) {
        if blank(m, "name") {
            let message = if top_level {
                "has no name, so nothing can refer to it; it is dropped".to_owned()
            } else {
                "has no name".to_owned()
            };
            self.warn(WarningKind::UnnamedMaterial, owner, m, message);
            if m.attr("name").is_none() {
                m.set_attr("name", "");
            }
        }
        self.single(owner, m, "color");
        self.single(owner, m, "texture");
        let mut keep_color = true;
        if let Some(c) = m.child("color") {
            match parse_numbers(c, "rgba", 4) {
                Ok(rgba) => {
                    if let Some(why) = validate::color_problem(&rgba) {
                        self.warn(WarningKind::InvalidColor, owner, c, why);
                        keep_color = false;
                    }
                }
                Err(Bad::NonFinite) => {
                    self.numbers(owner, c, "rgba", 4, true);
                }
                Err(_) => {
                    let got = c.attr("rgba").map_or("nothing".to_owned(), |t| format!("\"{t}\""));
                    let message = format!("`rgba` must be 4 numbers, got {got}");
                    self.warn(WarningKind::InvalidColor, owner, c, message);
                    keep_color = false;
                }
            }
        }
        if !keep_color {
            m.children.retain(|c| c.name != "color");
        }
        if let Some(t) = m.child("texture")
            && blank(t, "filename")
        {
            self.warn(WarningKind::TextureWithoutFile, owner, t, "has no `filename`".into());
            m.children.retain(|c| c.name != "texture");
        }
    }

    fn link(&mut self, l: &mut Element) {
        let owner = match l.attr("name") {
            Some(n) => format!("link \"{n}\""),
            None => {
                self.found.problems.push(Problem::new(
                    "link",
                    Some(l.line),
                    "attribute `name` is missing",
                ));
                "link".to_owned()
            }
        };
        self.single(&owner, l, "inertial");
        if let Some(i) = l.children.iter_mut().find(|c| c.name == "inertial") {
            let o = format!("{owner} <inertial>");
            self.origin(&o, i);
            if self.required(&o, i, "mass")
                && let Some(m) = i.child("mass")
            {
                self.numbers(&o, m, "value", 1, true);
            }
            if self.required(&o, i, "inertia")
                && let Some(t) = i.child("inertia")
            {
                for a in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"] {
                    self.numbers(&o, t, a, 1, true);
                }
            }
        }
        for tag in ["visual", "collision"] {
            let o = format!("{owner} <{tag}>");
            let mut children = std::mem::take(&mut l.children);
            children.retain_mut(|v| {
                if v.name != tag {
                    return true;
                }
                self.origin(&o, v);
                if tag == "visual" {
                    self.single(&o, v, "material");
                    if let Some(m) = v.children.iter_mut().find(|c| c.name == "material") {
                        self.material(&o, m, false);
                    }
                }
                match self.shape(&o, v) {
                    Ok(_) => true,
                    Err(why) => {
                        self.warn(WarningKind::GeometryDropped, &o, v, why);
                        false
                    }
                }
            });
            l.children = children;
        }
    }

    fn joint(&mut self, j: &mut Element) {
        let owner = match j.attr("name") {
            Some(n) => format!("joint \"{n}\""),
            None => {
                self.found.problems.push(Problem::new(
                    "joint",
                    Some(j.line),
                    "attribute `name` is missing",
                ));
                "joint".to_owned()
            }
        };
        match j.attr("type") {
            None => self.problem(&owner, j, "attribute `type` is missing".into()),
            Some(t) if JointType::parse(t).is_none() => self.problem(
                &owner,
                j,
                format!("unknown joint type \"{t}\" (expected revolute, continuous, prismatic, fixed, floating or planar)"),
            ),
            Some(_) => {}
        }
        self.origin(&owner, j);
        for role in ["parent", "child"] {
            if self.required(&owner, j, role)
                && let Some(p) = j.child(role)
            {
                self.required_attr(&owner, p, "link");
            }
        }
        self.single(&owner, j, "axis");
        if let Some(a) = j.child("axis") {
            self.numbers(&owner, a, "xyz", 3, true);
        }
        self.single(&owner, j, "limit");
        if let Some(l) = j.child("limit") {
            let v12 = self.version >= Version(1, 2);
            for (attr, required) in
                [("lower", false), ("upper", false), ("effort", !v12), ("velocity", !v12)]
            {
                self.numbers(&owner, l, attr, 1, required);
            }
            if v12 {
                for attr in ["acceleration", "deceleration", "jerk"] {
                    self.numbers(&owner, l, attr, 1, false);
                }
            }
        }
        for (tag, attrs, required) in [
            ("dynamics", &["damping", "friction"][..], &[][..]),
            (
                "safety_controller",
                &["soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"],
                &["k_velocity"],
            ),
            ("calibration", &["rising", "falling"], &[]),
            ("mimic", &["multiplier", "offset"], &[]),
        ] {
            self.single(&owner, j, tag);
            if let Some(e) = j.child(tag) {
                for a in attrs {
                    self.numbers(&owner, e, a, 1, required.contains(a));
                }
            }
        }
        if let Some(m) = j.child("mimic") {
            self.required_attr(&owner, m, "joint");
        }
    }
}

/// Every element-level problem and warning of the URDF tree rooted at `robot`, which is cleaned
/// of what the warnings drop.
pub(crate) fn check(robot: &mut Element) -> Findings {
    let mut s = Schema { version: Version::of(robot), found: Findings::default() };
    if robot.name != "robot" {
        s.found.problems.push(Problem::new(
            format!("<{}>", robot.name),
            Some(robot.line),
            "the root element must be <robot>",
        ));
        return s.found;
    }
    if robot.attr("name").is_none() {
        s.warn(WarningKind::UnnamedRobot, "robot", robot, "has no name".into());
    }
    let mut materials: Vec<String> = Vec::new();
    let mut children = std::mem::take(&mut robot.children);
    children.retain_mut(|c| match c.name.as_str() {
        "link" => {
            s.link(c);
            true
        }
        "joint" => {
            s.joint(c);
            true
        }
        "material" => {
            let name = c.attr("name").unwrap_or_default().to_owned();
            let owner = format!("material \"{name}\"");
            s.material(&owner, c, true);
            if name.trim().is_empty() {
                return false;
            }
            if materials.contains(&name) {
                let message = "is defined a second time; the first definition is used".to_owned();
                s.warn(WarningKind::DuplicateMaterial, &owner, c, message);
                return false;
            }
            materials.push(name);
            true
        }
        _ => true,
    });
    robot.children = children;
    s.found
}
