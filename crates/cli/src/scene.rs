//! The scene file of `linkwork sim --scene SCENE.json` (docs/cli.md): where the robot stands,
//! the ground, and the objects — boxes, spheres, cylinders, capsules and meshes (STL or OBJ,
//! as convex hulls) with mass, friction and restitution. Unknown keys are errors.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use linkwork::description::read_mesh_vertices;
use linkwork::geometry::{Pose, Vector3};
use linkwork::sim::{Ground, SceneObject, Shape, Surface};
use serde::Deserialize;

/// A pose in a JSON file: translation `xyz` (m) and roll–pitch–yaw `rpy` (rad), as URDF
/// origins; both default to zero.
#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct PoseSpec {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

impl PoseSpec {
    /// The pose; an error naming `what` for a non-finite value.
    pub(crate) fn pose(&self, what: &str) -> Result<Pose> {
        for x in self.xyz.iter().chain(&self.rpy) {
            if !x.is_finite() {
                bail!("{what}: xyz and rpy must be finite, got {x}");
            }
        }
        Pose::from_xyz_rpy(self.xyz, self.rpy).with_context(|| what.to_owned())
    }
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct GroundSpec {
    #[serde(default)]
    height: f64,
    #[serde(default = "default_friction")]
    friction: f64,
    #[serde(default)]
    restitution: f64,
}

fn default_friction() -> f64 {
    Surface::default().friction
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum ShapeSpec {
    /// Edge lengths (m).
    Box([f64; 3]),
    /// Radius (m).
    Sphere(f64),
    Cylinder {
        radius: f64,
        length: f64,
    },
    Capsule {
        radius: f64,
        length: f64,
    },
    Mesh {
        file: PathBuf,
        #[serde(default)]
        scale: Option<[f64; 3]>,
    },
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct ObjectSpec {
    name: String,
    shape: ShapeSpec,
    #[serde(flatten)]
    pose: PoseSpec,
    /// kg; 0 or absent: fixed.
    #[serde(default)]
    mass: f64,
    #[serde(default = "default_friction")]
    friction: f64,
    #[serde(default)]
    restitution: f64,
    #[serde(default)]
    velocity: [f64; 3],
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct SceneSpec {
    #[serde(default)]
    base: PoseSpec,
    #[serde(default)]
    ground: Option<GroundSpec>,
    #[serde(default)]
    objects: Vec<ObjectSpec>,
}

/// A scene, checked.
pub(crate) struct Scene {
    /// `X_W_base`.
    pub(crate) base: Pose,
    pub(crate) ground: Option<Ground>,
    pub(crate) objects: Vec<SceneObject>,
}

impl Scene {
    /// The default scene: the robot at the origin, no objects, and the ground at z = 0 under a
    /// floating robot (a fixed-base arm is bolted to its base and may swing below it).
    pub(crate) fn default_scene(floating: bool) -> Scene {
        Scene {
            base: Pose::identity(),
            ground: floating.then(Ground::default),
            objects: Vec::new(),
        }
    }
}

/// Reads and checks the scene file `path`; mesh files are taken relative to its directory.
pub(crate) fn read_scene(path: &Path) -> Result<Scene> {
    let spec: SceneSpec = crate::input::read_json(path)?;
    let shown = path.display();
    let dir = path.parent().unwrap_or(Path::new("."));
    let base = spec.base.pose(&format!("{shown}: base"))?;
    let ground = match &spec.ground {
        None => None,
        Some(g) => {
            let ground = Ground {
                height: g.height,
                surface: Surface { friction: g.friction, restitution: g.restitution },
            };
            Some(ground)
        }
    };
    let mut objects = Vec::with_capacity(spec.objects.len());
    for (i, o) in spec.objects.iter().enumerate() {
        let what = format!("{shown}: objects[{i}] (\"{}\")", o.name);
        let shape = match &o.shape {
            ShapeSpec::Box(size) => Shape::Box { size: *size },
            ShapeSpec::Sphere(radius) => Shape::Sphere { radius: *radius },
            ShapeSpec::Cylinder { radius, length } => {
                Shape::Cylinder { radius: *radius, length: *length }
            }
            ShapeSpec::Capsule { radius, length } => {
                Shape::Capsule { radius: *radius, length: *length }
            }
            ShapeSpec::Mesh { file, scale } => {
                let points = read_mesh_vertices(&dir.join(file), *scale)
                    .with_context(|| format!("{what}: shape"))?;
                Shape::ConvexHull { points }
            }
        };
        let object = SceneObject {
            name: o.name.clone(),
            shape,
            pose: o.pose.pose(&what)?,
            mass: o.mass,
            surface: Surface { friction: o.friction, restitution: o.restitution },
            velocity: Vector3::from(o.velocity),
        };
        object.check().with_context(|| format!("{shown}: objects[{i}]"))?;
        objects.push(object);
    }
    if let Some(g) = &ground
        && !g.height.is_finite()
    {
        bail!("{shown}: ground.height must be finite, got {}", g.height);
    }
    Ok(Scene { base, ground, objects })
}
