//! What the robot shares the world with: a ground plane and rigid objects (boxes, spheres,
//! cylinders, capsules, convex hulls of meshes), each with friction and restitution.

use linkwork_geometry::{Pose, Vector3};

use crate::error::{Error, Result};

/// A shape, centred at its pose's origin (URDF conventions: cylinders and capsules along z).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A box of edge lengths `size` (m).
    Box {
        /// Edge lengths along x, y, z (m).
        size: [f64; 3],
    },
    /// A sphere (m).
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A cylinder along z (m).
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along z (m).
        length: f64,
    },
    /// A capsule along z: a cylinder of `length` capped by half-spheres (m).
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length of the cylindrical part (m).
        length: f64,
    },
    /// The convex hull of points (m, in the object's frame): how meshes enter the simulation.
    ConvexHull {
        /// At least four points not in one plane.
        points: Vec<Vector3<f64>>,
    },
}

impl Shape {
    /// Checks the dimensions: positive and finite, a hull of at least four finite points.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming `what` and the dimension.
    pub fn check(&self, what: &str) -> Result<()> {
        let positive = |name: &str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(Error::Invalid {
                    what: what.to_owned(),
                    reason: format!("{name} must be positive and finite (m), got {x}"),
                })
            }
        };
        match self {
            Shape::Box { size } => {
                for (axis, x) in ["size.x", "size.y", "size.z"].iter().zip(size) {
                    positive(axis, *x)?;
                }
            }
            Shape::Sphere { radius } => positive("radius", *radius)?,
            Shape::Cylinder { radius, length } => {
                positive("radius", *radius)?;
                positive("length", *length)?;
            }
            Shape::Capsule { radius, length } => {
                positive("radius", *radius)?;
                if !(length.is_finite() && *length >= 0.0) {
                    return Err(Error::Invalid {
                        what: what.to_owned(),
                        reason: format!("length must be ≥ 0 and finite (m), got {length}"),
                    });
                }
            }
            Shape::ConvexHull { points } => {
                if points.len() < 4 {
                    return Err(Error::Invalid {
                        what: what.to_owned(),
                        reason: format!(
                            "a convex hull needs at least 4 points, got {}",
                            points.len()
                        ),
                    });
                }
                if let Some(i) = points.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
                    return Err(Error::NotFinite {
                        what: format!("{what} point {i}"),
                        value: points[i].iter().copied().find(|x| !x.is_finite()).unwrap_or(0.0),
                    });
                }
            }
        }
        Ok(())
    }
}

/// The material of a surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// Coulomb friction coefficient μ (≥ 0); two surfaces in contact use the mean of theirs
    /// (rapier's default combine rule).
    pub friction: f64,
    /// Restitution (0 … 1): the ratio of the normal speeds after and before an impact.
    pub restitution: f64,
}

impl Default for Surface {
    /// μ = 0.8, no bounce.
    fn default() -> Self {
        Surface { friction: 0.8, restitution: 0.0 }
    }
}

impl Surface {
    pub(crate) fn check(&self, what: &str) -> Result<()> {
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(Error::Invalid {
                what: what.to_owned(),
                reason: format!("friction must be ≥ 0 and finite, got {}", self.friction),
            });
        }
        if !(0.0..=1.0).contains(&self.restitution) {
            return Err(Error::Invalid {
                what: what.to_owned(),
                reason: format!("restitution must be in [0, 1], got {}", self.restitution),
            });
        }
        Ok(())
    }
}

/// The ground: the half-space below the plane `z = height` (world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    /// Height of the plane (m, world z).
    pub height: f64,
    /// Its surface.
    pub surface: Surface,
}

impl Default for Ground {
    /// At `z = 0`, μ = 0.8, no bounce.
    fn default() -> Self {
        Ground { height: 0.0, surface: Surface::default() }
    }
}

/// A rigid object of the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneObject {
    /// Its name (unique in the scene, for contacts and records).
    pub name: String,
    /// Its shape.
    pub shape: Shape,
    /// `X_WO`: its pose in the world at the start.
    pub pose: Pose,
    /// Mass (kg), uniformly distributed over the shape; 0 makes it fixed (a table, a wall).
    pub mass: f64,
    /// Its surface.
    pub surface: Surface,
    /// Initial linear velocity (m/s, world).
    pub velocity: Vector3<f64>,
}

impl SceneObject {
    /// A fixed object (mass 0) of `shape` at `pose` with the default surface.
    pub fn fixed(name: impl Into<String>, shape: Shape, pose: Pose) -> Self {
        SceneObject {
            name: name.into(),
            shape,
            pose,
            mass: 0.0,
            surface: Surface::default(),
            velocity: Vector3::zeros(),
        }
    }

    /// A free object of `mass` (kg) and `shape` at `pose`, at rest, with the default surface.
    pub fn free(name: impl Into<String>, shape: Shape, pose: Pose, mass: f64) -> Self {
        SceneObject { mass, ..SceneObject::fixed(name, shape, pose) }
    }

    /// Checks the object: its shape, a finite pose and velocity, a mass ≥ 0, its surface.
    ///
    /// # Errors
    /// [`Error::Invalid`] or [`Error::NotFinite`] naming the object and the field.
    pub fn check(&self) -> Result<()> {
        let what = format!("object \"{}\"", self.name);
        if self.name.is_empty() {
            return Err(Error::Invalid { what, reason: "needs a name".into() });
        }
        self.shape.check(&what)?;
        let pose = self.pose.translation.iter().chain(self.pose.rotation.matrix().iter());
        if let Some(x) = pose.copied().find(|x| !x.is_finite()) {
            return Err(Error::NotFinite { what: format!("{what} pose"), value: x });
        }
        if let Some(x) = self.velocity.iter().copied().find(|x| !x.is_finite()) {
            return Err(Error::NotFinite { what: format!("{what} velocity"), value: x });
        }
        if !(self.mass.is_finite() && self.mass >= 0.0) {
            return Err(Error::Invalid {
                what,
                reason: format!("mass must be ≥ 0 and finite (kg; 0 = fixed), got {}", self.mass),
            });
        }
        self.surface.check(&what)
    }
}
