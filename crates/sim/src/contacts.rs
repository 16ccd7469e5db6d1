//! Contact forces from rapier's solver impulses: per contact point, and summed per robot body
//! into a wrench about the body's origin.

use linkwork_geometry::Vector3;
use rapier3d_f64::prelude::{ColliderSet, NarrowPhase, PairContacts};

use crate::convert::from_glam;
use crate::robot::ROBOT_TAG;

/// Who a collider belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Owner {
    /// A robot body (index of the model joint that moves it; 0 the fixed base).
    Robot(usize),
    /// A scene object (its index in the scene).
    Object(usize),
    /// The ground.
    Ground,
}

/// Collider user data of scene object `i`.
pub(crate) const OBJECT_TAG: u128 = 1 << 65;
/// Collider user data of the ground.
pub(crate) const GROUND_TAG: u128 = 1 << 66;

pub(crate) fn owner(user_data: u128) -> Owner {
    if user_data & ROBOT_TAG != 0 {
        Owner::Robot((user_data & u128::from(u64::MAX)) as usize)
    } else if user_data & OBJECT_TAG != 0 {
        Owner::Object((user_data & u128::from(u64::MAX)) as usize)
    } else {
        Owner::Ground
    }
}

/// One contact point at the end of a physics step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPoint {
    /// The body the force acts on.
    pub on: Owner,
    /// The body that pushes.
    pub by: Owner,
    /// The contact point (m, world).
    pub point: Vector3<f64>,
    /// The force on `on` (N, world): normal and friction, the step's impulse over its length.
    pub force: Vector3<f64>,
}

/// Calls `each` with every contact point of the last step of length `dt`, once per body
/// of the pair (the second call with `on` and `by` swapped and the force reversed).
pub(crate) fn for_each_contact(
    narrow_phase: &NarrowPhase,
    colliders: &ColliderSet,
    dt: f64,
    mut each: impl FnMut(ContactPoint),
) {
    for pair in narrow_phase.contact_pairs() {
        let PairContacts::Rigid(rigid) = &pair.contacts else { continue };
        let (Some(c1), Some(c2)) = (colliders.get(pair.collider1), colliders.get(pair.collider2))
        else {
            continue;
        };
        let (o1, o2) = (owner(c1.user_data), owner(c2.user_data));
        for manifold in rigid.solver_manifolds() {
            let n = from_glam(manifold.data.normal);
            for p in &manifold.points {
                let d = &p.data;
                if d.impulse == 0.0 && d.tangent_impulse.norm() == 0.0 {
                    continue;
                }
                // The friction impulse of the whole step along the world direction of its last
                // solver substep (rapier keeps the direction only for warm starting).
                let last = d.warmstart_tangent_impulse.norm();
                let tangent = if last > 0.0 {
                    from_glam(d.warmstart_tangent_world) * (d.tangent_impulse.norm() / last)
                } else {
                    Vector3::zeros()
                };
                // The normal points from collider 1 to collider 2: the contact pushes 2 along
                // it and 1 against it; the friction impulse is the one on collider 1.
                let on_2 = (n * d.impulse - tangent) / dt;
                let point = from_glam(c1.position().transform_point(p.local_p1));
                each(ContactPoint { on: o2, by: o1, point, force: on_2 });
                each(ContactPoint { on: o1, by: o2, point, force: -on_2 });
            }
        }
    }
}
