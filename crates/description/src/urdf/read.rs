//! Reading URDF: well-formedness and element checks with locations (our element tree), values
//! through urdf-rs, then the semantic review of [`validate`](crate::validate), mesh resolution,
//! compilation and the dynamics warnings.

use std::path::{Path, PathBuf};

use super::resolve::{not_a_file, resolve_mesh};
use super::schema;
use super::xml::{self, Element};
use crate::description::{
    Calibration, Collision, Geometry, Inertial, Joint, JointDynamics, JointLimit, JointType, Link,
    Material, Mesh, Mimic, Origin, RobotDescription, SafetyController, Visual,
};
use crate::error::{Error, Problem, Result, Warning, WarningKind};
use crate::file::{DEFAULT_MAX_FILE_BYTES, read_text_file};
use crate::model::{Loaded, Model, RootJoint};
use crate::validate::{self, Findings, Kind, Locate};

/// How to read a URDF.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UrdfOptions {
    /// How the root link is attached (fixed base or free flyer).
    pub root: RootJoint,
    /// Directories searched for `package://PKG/…` meshes: `ROOT/PKG/…`, or `ROOT/…` when the
    /// directory itself is named `PKG`. The URDF's own directory and its ancestors are searched
    /// too (a package's `urdf/` and `meshes/` side by side); relative mesh paths are taken from
    /// the URDF's directory.
    pub package_roots: Vec<PathBuf>,
    /// Warnings are errors: a file with any warning is refused with [`Error::Invalid`] listing
    /// them, each with its line and element. For those who want their own files clean; off by
    /// default, so that what the ecosystem's loaders accept loads.
    pub strict: bool,
    /// The largest file read (bytes); `None` is [`DEFAULT_MAX_FILE_BYTES`] (256 MiB). Larger
    /// files, and paths that are not regular files, are refused before they are read.
    pub max_file_bytes: Option<u64>,
}

impl UrdfOptions {
    /// Options with a free-flyer root.
    pub fn floating() -> Self {
        UrdfOptions { root: RootJoint::FreeFlyer, ..UrdfOptions::default() }
    }

    /// The file size limit in force (bytes).
    pub fn file_limit(&self) -> u64 {
        self.max_file_bytes.unwrap_or(DEFAULT_MAX_FILE_BYTES)
    }
}

/// The outcome of checking a URDF without stopping at the first kind of problem.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Report {
    /// Errors: the file cannot be used while any remain (in strict mode, the warnings too).
    pub problems: Vec<Problem>,
    /// Warnings: the file works, but something looks wrong (empty in strict mode, where they are
    /// problems).
    pub warnings: Vec<Warning>,
    /// The model, when there are no problems.
    pub model: Option<Model>,
}

/// Reads and validates a URDF file.
///
/// # Errors
/// [`Error::Io`], [`Error::Xacro`], [`Error::Xml`] or [`Error::Invalid`] with every problem (in
/// strict mode, with every warning as well).
pub fn read_urdf_file(path: &Path, options: &UrdfOptions) -> Result<Loaded> {
    let text = read_text_file(path, options.file_limit())?;
    read_urdf_str_at(&text, &path.display().to_string(), path.parent(), options)
}

/// Reads and validates URDF text; `source` names it in messages. Relative mesh paths are not
/// resolved (there is no directory); use [`read_urdf_str_at`] to give one.
///
/// # Errors
/// As [`read_urdf_file`].
pub fn read_urdf_str(text: &str, source: &str, options: &UrdfOptions) -> Result<Loaded> {
    read_urdf_str_at(text, source, None, options)
}

/// Reads and validates URDF text whose relative mesh paths start from `base_dir`.
///
/// # Errors
/// As [`read_urdf_file`].
pub fn read_urdf_str_at(
    text: &str,
    source: &str,
    base_dir: Option<&Path>,
    options: &UrdfOptions,
) -> Result<Loaded> {
    let Read { model, found } = read_all(text, source, base_dir, options)?;
    match model {
        Some(model) if found.problems.is_empty() => Ok(Loaded { model, warnings: found.warnings }),
        _ => Err(invalid(source, found.problems)),
    }
}

/// Checks a URDF file and reports every problem and warning (for `linkwork urdf check`).
///
/// # Errors
/// [`Error::Io`] if the file cannot be read; everything else is in the report.
pub fn check_urdf_file(path: &Path, options: &UrdfOptions) -> Result<Report> {
    let text = read_text_file(path, options.file_limit())?;
    Ok(check_urdf_str(&text, &path.display().to_string(), path.parent(), options))
}

/// Checks URDF text and reports every problem and warning.
pub fn check_urdf_str(
    text: &str,
    source: &str,
    base_dir: Option<&Path>,
    options: &UrdfOptions,
) -> Report {
    match read_all(text, source, base_dir, options) {
        Err(e) => Report { problems: e.problems(), ..Report::default() },
        Ok(Read { model, found }) => {
            let model = if found.problems.is_empty() { model } else { None };
            Report { problems: found.problems, warnings: found.warnings, model }
        }
    }
}

/// The located elements of a URDF tree, for messages.
struct Located<'a> {
    robot: usize,
    links: Vec<&'a Element>,
    joints: Vec<&'a Element>,
}

impl Located<'_> {
    fn element(&self, kind: Kind, i: usize) -> Option<&Element> {
        match kind {
            Kind::Link => self.links.get(i).copied(),
            Kind::Joint => self.joints.get(i).copied(),
        }
    }
}

impl Locate for Located<'_> {
    fn robot_line(&self) -> Option<usize> {
        Some(self.robot)
    }
    fn line(&self, kind: Kind, i: usize) -> Option<usize> {
        self.element(kind, i).map(|e| e.line)
    }
    fn part_line(&self, kind: Kind, i: usize, part: &str, n: usize) -> Option<usize> {
        self.element(kind, i)?.children_named(part).nth(n).map(|c| c.line)
    }
}

fn invalid(source: &str, problems: Vec<Problem>) -> Error {
    Error::Invalid { file: source.to_owned(), problems }
}

/// What reading found: the model, when the file has no problems, and every problem and warning.
struct Read {
    model: Option<Model>,
    found: Findings,
}

/// Reads `text` as far as it goes (see [`read_found`]); in strict mode the warnings are moved
/// among the problems.
fn read_all(
    text: &str,
    source: &str,
    base_dir: Option<&Path>,
    options: &UrdfOptions,
) -> Result<Read> {
    let mut read = read_found(text, source, base_dir, options)?;
    if options.strict && !read.found.warnings.is_empty() {
        let warnings = std::mem::take(&mut read.found.warnings);
        read.found.problems.extend(warnings.iter().map(Warning::to_problem));
        read.found.sort();
    }
    Ok(read)
}

/// Reads `text` as far as it goes: the element pass, urdf-rs on the cleaned elements, the
/// semantic review, mesh resolution, compilation and the dynamics warnings. What stops
/// everything (not XML, xacro) is `Err`; the rest is in the findings.
fn read_found(
    text: &str,
    source: &str,
    base_dir: Option<&Path>,
    options: &UrdfOptions,
) -> Result<Read> {
    if source.ends_with(".xacro") {
        return Err(Error::Xacro { file: source.to_owned() });
    }
    let mut root = xml::parse(text).map_err(|e| Error::Xml {
        file: source.to_owned(),
        line: e.line,
        column: e.column,
        message: e.message,
    })?;
    if root.uses_xacro() {
        return Err(Error::Xacro { file: source.to_owned() });
    }
    let mut found = schema::check(&mut root);
    if !found.problems.is_empty() {
        found.sort();
        return Ok(Read { model: None, found });
    }
    // urdf-rs reads the cleaned elements, so that it sees exactly what the element pass
    // accepted (and none of the <gazebo> or <transmission> blocks it does not use).
    let mut cleaned = String::with_capacity(text.len());
    root.write_xml_of(&mut cleaned, &["link", "joint", "material"]);
    let robot = match urdf_rs::read_from_string(&cleaned) {
        Ok(robot) => robot,
        Err(e) => {
            let message = format!("urdf-rs could not read it: {e}");
            found.problems.push(Problem::new("robot", Some(root.line), message));
            return Ok(Read { model: None, found });
        }
    };
    let located = Located {
        robot: root.line,
        links: root.children_named("link").collect(),
        joints: root.children_named("joint").collect(),
    };
    let mut description = match convert(&robot, &root, &located) {
        Ok(d) => d,
        Err(problem) => {
            found.problems.push(problem);
            return Ok(Read { model: None, found });
        }
    };
    found.extend(validate::review(&mut description, &located));
    if found.problems.is_empty() {
        let roots = &options.package_roots;
        found.warnings.extend(resolve_meshes(&mut description, &located, base_dir, roots));
        let model = crate::compile::compile(description, options.root);
        found.warnings.extend(crate::compile::inertia_warnings(&model, &located));
        found.sort();
        return Ok(Read { model: Some(model), found });
    }
    found.sort();
    Ok(Read { model: None, found })
}

fn origin(p: &urdf_rs::Pose) -> Origin {
    Origin { xyz: *p.xyz, rpy: *p.rpy }
}

fn geometry(g: &urdf_rs::Geometry) -> Geometry {
    match g {
        urdf_rs::Geometry::Box { size } => Geometry::Box { size: **size },
        urdf_rs::Geometry::Cylinder { radius, length } => {
            Geometry::Cylinder { radius: *radius, length: *length }
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            Geometry::Capsule { radius: *radius, length: *length }
        }
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => Geometry::Mesh(Mesh {
            filename: filename.clone(),
            scale: scale.map(|s| *s),
            resolved: None,
        }),
    }
}

fn material(m: &urdf_rs::Material) -> Material {
    Material {
        name: m.name.clone(),
        color: m.color.as_ref().map(|c| *c.rgba),
        texture: m.texture.as_ref().map(|t| t.filename.clone()),
    }
}

/// urdf-rs's values, with what its defaults hide restored from the element tree: whether
/// `<inertial>` and `<limit>` were there at all.
fn convert(
    robot: &urdf_rs::Robot,
    root: &Element,
    at: &Located<'_>,
) -> Result<RobotDescription, Problem> {
    if robot.links.len() != at.links.len() || robot.joints.len() != at.joints.len() {
        return Err(Problem::new(
            "robot",
            Some(root.line),
            "urdf-rs read a different number of links or joints than the file has",
        ));
    }
    let links = robot
        .links
        .iter()
        .zip(&at.links)
        .map(|(l, e)| Link {
            name: l.name.clone(),
            inertial: e.child("inertial").map(|_| Inertial {
                origin: origin(&l.inertial.origin),
                mass: l.inertial.mass.value,
                inertia: {
                    let i = &l.inertial.inertia;
                    [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz]
                },
            }),
            visuals: l
                .visual
                .iter()
                .map(|v| Visual {
                    name: v.name.clone(),
                    origin: origin(&v.origin),
                    geometry: geometry(&v.geometry),
                    material: v.material.as_ref().map(material),
                })
                .collect(),
            collisions: l
                .collision
                .iter()
                .map(|c| Collision {
                    name: c.name.clone(),
                    origin: origin(&c.origin),
                    geometry: geometry(&c.geometry),
                })
                .collect(),
        })
        .collect();
    let joints = robot
        .joints
        .iter()
        .zip(&at.joints)
        .map(|(j, e)| {
            let joint_type = e.attr("type").and_then(JointType::parse).unwrap_or(JointType::Fixed);
            let limit = e.child("limit").map(|_| {
                let l = &j.limit;
                // Before URDF 1.2 lower and upper default to 0; from 1.2 on urdf-rs fills in ±∞.
                JointLimit {
                    lower: l.lower,
                    upper: l.upper,
                    effort: l.effort,
                    velocity: l.velocity,
                }
            });
            Joint {
                name: j.name.clone(),
                joint_type,
                origin: origin(&j.origin),
                parent: j.parent.link.clone(),
                child: j.child.link.clone(),
                axis: *j.axis.xyz,
                limit,
                dynamics: j
                    .dynamics
                    .as_ref()
                    .map(|d| JointDynamics { damping: d.damping, friction: d.friction }),
                mimic: j.mimic.as_ref().map(|m| Mimic {
                    joint: m.joint.clone(),
                    multiplier: m.multiplier.unwrap_or(1.0),
                    offset: m.offset.unwrap_or(0.0),
                }),
                safety_controller: j.safety_controller.as_ref().map(|s| SafetyController {
                    soft_lower_limit: s.soft_lower_limit,
                    soft_upper_limit: s.soft_upper_limit,
                    k_position: s.k_position,
                    k_velocity: s.k_velocity,
                }),
                calibration: j
                    .calibration
                    .as_ref()
                    .map(|c| Calibration { rising: c.rising, falling: c.falling }),
            }
        })
        .collect();
    Ok(RobotDescription {
        name: robot.name.clone(),
        links,
        joints,
        materials: robot.materials.iter().map(material).collect(),
    })
}

fn resolve_meshes(
    d: &mut RobotDescription,
    at: &Located<'_>,
    base_dir: Option<&Path>,
    roots: &[PathBuf],
) -> Vec<Warning> {
    let mut warnings = Vec::new();
    for (i, link) in d.links.iter_mut().enumerate() {
        let geometries =
            link.visuals.iter_mut().enumerate().map(|(n, v)| ("visual", n, &mut v.geometry)).chain(
                link.collisions
                    .iter_mut()
                    .enumerate()
                    .map(|(n, c)| ("collision", n, &mut c.geometry)),
            );
        for (tag, n, g) in geometries {
            let Geometry::Mesh(mesh) = g else { continue };
            mesh.resolved = resolve_mesh(&mesh.filename, base_dir, roots);
            if mesh.resolved.is_none() {
                warnings.push(Warning::new(
                    WarningKind::MeshNotFound,
                    format!("link \"{}\" <{tag}>", link.name),
                    at.part_line(Kind::Link, i, tag, n),
                    match not_a_file(&mesh.filename, base_dir) {
                        Some(kind) => {
                            format!("mesh \"{}\" is {kind}, not a regular file", mesh.filename)
                        }
                        None => format!("mesh \"{}\" not found", mesh.filename),
                    },
                ));
            }
        }
    }
    warnings
}
