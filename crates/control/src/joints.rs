//! The joints a plant exposes: every moving joint of a fixed-base model with one coordinate of
//! motion (revolute, continuous, prismatic), with its interface names.

use linkwork_description::{JointKind, Model, RootJoint};

use crate::error::{Error, Result};
use crate::interface::{EFFORT, POSITION, VELOCITY, interface_name};

/// One exposed joint: its name and its slots in the model's `q` and `v`.
#[derive(Debug, Clone)]
pub(crate) struct PlantJoint {
    pub(crate) name: String,
    pub(crate) idx_q: usize,
    pub(crate) idx_v: usize,
    /// `q = (cos θ, sin θ)`.
    pub(crate) continuous: bool,
}

/// The exposed joints of `model`, in its velocity order.
///
/// # Errors
/// [`Error::Unsupported`] for a floating base or a planar joint (a contact-free plant of an arm
/// has neither), and for a model without moving joints.
pub(crate) fn plant_joints(model: &Model) -> Result<Vec<PlantJoint>> {
    if model.root() != RootJoint::Fixed {
        return Err(Error::Unsupported {
            reason: format!(
                "{} has a floating base; the contact-free plant simulates fixed-base arms (the \
                 simulator of linkwork-sim adds contacts)",
                model.name()
            ),
        });
    }
    let mut out = Vec::new();
    for j in model.joints().iter().skip(1) {
        let continuous = match j.kind {
            JointKind::Revolute(_) | JointKind::Prismatic(_) => false,
            JointKind::Continuous(_) => true,
            JointKind::Universe => continue,
            _ => {
                return Err(Error::Unsupported {
                    reason: format!("joint \"{}\" of {} is planar or free", j.name, model.name()),
                });
            }
        };
        out.push(PlantJoint { name: j.name.clone(), idx_q: j.idx_q, idx_v: j.idx_v, continuous });
    }
    if out.is_empty() {
        return Err(Error::Unsupported {
            reason: format!("{} has no moving joints to command", model.name()),
        });
    }
    Ok(out)
}

/// `name/position`, `name/velocity`, `name/effort` per joint.
pub(crate) fn joint_interfaces<'a>(names: impl Iterator<Item = &'a str>) -> Vec<String> {
    names.flat_map(|n| [POSITION, VELOCITY, EFFORT].map(|q| interface_name(n, q))).collect()
}

/// Loads the `[position, velocity]` pairs of `state` (one pair per joint, a continuous joint's
/// position as an angle) into the model's `q` (as `(cos θ, sin θ)` for continuous joints) and
/// `v`.
pub(crate) fn load_joint_state(joints: &[PlantJoint], state: &[f64], q: &mut [f64], v: &mut [f64]) {
    for (k, j) in joints.iter().enumerate() {
        let (p, w) = (state[2 * k], state[2 * k + 1]);
        if j.continuous {
            q[j.idx_q] = p.cos();
            q[j.idx_q + 1] = p.sin();
        } else {
            q[j.idx_q] = p;
        }
        v[j.idx_v] = w;
    }
}

/// `name/position`, `name/velocity` per joint: the state interfaces of a joint controller.
pub(crate) fn position_velocity_interfaces(joints: &[PlantJoint]) -> Vec<String> {
    joints
        .iter()
        .flat_map(|j| [interface_name(&j.name, POSITION), interface_name(&j.name, VELOCITY)])
        .collect()
}
