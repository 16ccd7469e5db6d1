//! What the motions share: the held object's model, a motion that stays, the path helpers
//! (an arc through three points, a line's time at a path parameter) and the checks of poses,
//! names and durations.

use linkwork_description::Model;
use linkwork_geometry::{Pose, Vector3};
use linkwork_trajectory::{CartesianLine, Sample, Trajectory};

use super::motion::Refusal;
use super::{BUILT_IN_FRAMES, Cell};

/// `model` with `object` (a solid box: its inertia, collision and visual box) rigidly on link
/// `flange` at `X_flange,O`.
pub(crate) fn with_object(
    model: &Model,
    flange: &str,
    object: &super::CellObject,
    x_flange_o: &Pose,
) -> std::result::Result<Model, Refusal> {
    use linkwork_description::{
        Collision, Geometry, Inertial, Joint, JointType, Link, Origin, Visual,
    };
    let mut description = model.description().clone();
    let mut name = format!("held_{}", object.name);
    while description.links.iter().any(|l| l.name == name) {
        name.push('_');
    }
    let [a, b, c] = object.size;
    let m = object.mass;
    let r = linkwork_geometry::euler::Rpy::from_rotation(&x_flange_o.rotation).angles;
    let t = x_flange_o.translation;
    let origin = Origin { xyz: [t.x, t.y, t.z], rpy: [r.roll, r.pitch, r.yaw] };
    let mut link = Link::new(name.clone());
    link.collisions.push(Collision {
        name: None,
        origin,
        geometry: Geometry::Box { size: object.size },
    });
    link.visuals.push(Visual {
        name: None,
        origin,
        geometry: Geometry::Box { size: object.size },
        material: None,
    });
    link.inertial = Some(Inertial {
        origin,
        mass: m,
        inertia: [
            m * (b * b + c * c) / 12.0,
            0.0,
            0.0,
            m * (a * a + c * c) / 12.0,
            0.0,
            m * (a * a + b * b) / 12.0,
        ],
    });
    description.links.push(link);
    description.joints.push(Joint::new(
        format!("{name}_joint"),
        JointType::Fixed,
        flange.to_owned(),
        name,
    ));
    Model::new(description, model.root())
        .map_err(|e| format!("the model with the object held: {e}"))
}

/// A motion that stays at `q`.
pub(crate) struct Still {
    pub(crate) q: Vec<f64>,
}

impl Trajectory for Still {
    fn dim(&self) -> usize {
        self.q.len()
    }
    fn duration(&self) -> f64 {
        0.0
    }
    fn continuity(&self) -> linkwork_trajectory::Continuity {
        linkwork_trajectory::Continuity::Smooth
    }
    fn sample_into(&self, _: f64, out: &mut Sample) {
        for (k, q) in self.q.iter().enumerate() {
            out.position[k] = *q;
            out.velocity[k] = 0.0;
            out.acceleration[k] = 0.0;
            out.jerk[k] = 0.0;
        }
    }
}

/// The time at which `line` is at path parameter `s` (bisection on its progress).
pub(crate) fn time_of_parameter(line: &CartesianLine, s: f64) -> f64 {
    let (a, b) = (line.pose_at_parameter(0.0), line.pose_at_parameter(1.0));
    let (length, angle) = a.distance(&b);
    let progress = |p: &Pose| {
        let (l, r) = a.distance(p);
        if length > 1e-9 {
            l / length
        } else if angle > 1e-12 {
            r / angle
        } else {
            0.0
        }
    };
    let (mut lo, mut hi) = (0.0, line.duration());
    if s <= 0.0 {
        return 0.0;
    }
    if s >= 1.0 {
        return hi;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if progress(&line.pose_at(mid).0) < s {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The circle through `p0`, `p1`, `p2` (m): centre, axis (p0 → p1 → p2 turns positively about
/// it) and the angle from `p0` to `p2` through `p1` (rad, in (0, 2π)).
pub(crate) fn circle(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    p2: &Vector3<f64>,
) -> Result<(Vector3<f64>, Vector3<f64>, f64), Refusal> {
    let (a, b) = (p1 - p0, p2 - p0);
    let n = a.cross(&b);
    let nn = n.norm_squared();
    if nn < 1e-18 * a.norm_squared().max(1e-12) * b.norm_squared().max(1e-12) || nn < 1e-24 {
        return Err("the start, via and end points are on one line: no arc through them".into());
    }
    let center =
        p0 + (b.cross(&n) * a.norm_squared() + n.cross(&a) * b.norm_squared()) / (2.0 * nn);
    let axis = n / nn.sqrt();
    let (u, w) = (p0 - center, p2 - center);
    let mut angle = u.cross(&w).dot(&axis).atan2(u.dot(&w));
    if angle <= 0.0 {
        angle += core::f64::consts::TAU;
    }
    Ok((center, axis, angle))
}

pub(crate) fn check_name(name: &str, cell: &Cell) -> Result<(), Refusal> {
    if name.is_empty() {
        return Err("a frame needs a name".into());
    }
    if BUILT_IN_FRAMES.contains(&name) {
        return Err(format!("\"{name}\" is a built-in frame name and cannot be set"));
    }
    if cell.objects.iter().any(|o| o.name == name) {
        return Err(format!("\"{name}\" is an object's name"));
    }
    Ok(())
}

/// Farther than this from the world's origin (m) a frame or object is refused: no robot reaches
/// it, and the geometry's rounding would swamp every tolerance.
pub(crate) const MAX_DISTANCE: f64 = 1e6;

/// The longest motion one statement may make (s): a day.
pub(crate) const MAX_MOTION_TIME: f64 = 86_400.0;

/// `x` in the shortest plain form: exponent notation beyond 1e6 or below 1e-4.
pub(crate) fn short(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

pub(crate) fn check_pose(what: &str, pose: &Pose) -> Result<(), Refusal> {
    let entries = pose.translation.iter().chain(pose.rotation.matrix().iter());
    if entries.clone().any(|x| !x.is_finite()) {
        return Err(format!("{what} is not finite"));
    }
    // The largest coordinate (a norm of 1e300 would overflow).
    let d = pose.translation.amax();
    if d > MAX_DISTANCE {
        return Err(format!(
            "{what} is {} m from the world's origin (at most {MAX_DISTANCE:e})",
            short(d)
        ));
    }
    Ok(())
}

/// A motion of a duration a program can run: finite and at most [`MAX_MOTION_TIME`].
pub(crate) fn check_duration(trajectory: &dyn Trajectory) -> Result<(), Refusal> {
    let t = trajectory.duration();
    if !(t.is_finite() && t <= MAX_MOTION_TIME) {
        return Err(format!(
            "the motion would take {} s (at most {MAX_MOTION_TIME} s): are the limits too low?",
            short(t)
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_circle_through_three_points() {
        let (p0, p1, p2) = (
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(-1.0, 0.0, 0.0),
        );
        let (c, axis, angle) = circle(&p0, &p1, &p2).unwrap();
        assert!(c.norm() < 1e-12 && (axis - Vector3::z()).norm() < 1e-12);
        assert!((angle - core::f64::consts::PI).abs() < 1e-12);
        // Through (0, −1) instead: the other way round, the same half turn.
        let (_, axis, angle) = circle(&p0, &Vector3::new(0.0, -1.0, 0.0), &p2).unwrap();
        assert!(
            (axis + Vector3::z()).norm() < 1e-12 && (angle - core::f64::consts::PI).abs() < 1e-12
        );
        // Three quarters: from (1, 0) through (0, 1) and (−1, 0) to (0, −1).
        let (_, _, angle) =
            circle(&p0, &Vector3::new(-1.0, 0.0, 0.0), &Vector3::new(0.0, -1.0, 0.0)).unwrap();
        assert!((angle - 1.5 * core::f64::consts::PI).abs() < 1e-12, "{angle}");
        assert!(circle(&p0, &(2.0 * p0), &(3.0 * p0)).is_err());
    }
}
