//! The boundary between linkwork's nalgebra types and rapier's glam types: nothing of glam
//! leaves this crate.

use glamx::{DPose3, DQuat, DVec3};
use linkwork_geometry::{Pose, Rotation3, UnitQuaternion, Vector3};

/// A nalgebra vector as glam's.
pub(crate) fn to_glam(v: &Vector3<f64>) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// A glam vector as nalgebra's.
pub(crate) fn from_glam(v: DVec3) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// A rotation matrix as a glam quaternion.
pub(crate) fn rotation_to_glam(r: &Rotation3<f64>) -> DQuat {
    let q = UnitQuaternion::from_rotation_matrix(r);
    DQuat::from_xyzw(q.i, q.j, q.k, q.w)
}

/// A linkwork pose as rapier's.
pub(crate) fn pose_to_glam(p: &Pose) -> DPose3 {
    DPose3::from_parts(to_glam(&p.translation), rotation_to_glam(&p.rotation))
}

/// A rapier pose as linkwork's.
pub(crate) fn pose_from_glam(p: &DPose3) -> Pose {
    let q = p.rotation;
    let unit = UnitQuaternion::from_quaternion(linkwork_geometry::nalgebra::Quaternion::new(
        q.w, q.x, q.y, q.z,
    ));
    Pose::new(unit.to_rotation_matrix(), from_glam(p.translation))
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::Unit;
    use linkwork_geometry::rotation::rot_unit_axis;

    #[test]
    fn poses_round_trip_through_glam() {
        let axis = Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8));
        let p = Pose::new(rot_unit_axis(&axis, 2.1), Vector3::new(1.0, -2.0, 0.5));
        let back = pose_from_glam(&pose_to_glam(&p));
        assert!((back.rotation.matrix() - p.rotation.matrix()).amax() < 1e-15);
        assert_eq!(back.translation, p.translation);
        // A point maps the same way on both sides.
        let x = Vector3::new(0.2, 0.1, -0.7);
        let a = p.rotation * x + p.translation;
        let b = from_glam(pose_to_glam(&p).transform_point(to_glam(&x)));
        assert!((a - b).amax() < 1e-15, "{a} {b}");
    }
}
