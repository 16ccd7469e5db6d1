//! Joint friction from the model's URDF `<dynamics damping friction>` values: not part of the
//! rigid-body algorithms (Pinocchio leaves it out as well), added by the caller where wanted.

use linkwork_description::Model;

use linkwork_geometry::check_len;

/// The torque (N·m) or force (N) each joint's friction takes at velocity `v` (len nv):
/// `τ_f,k = damping_k · v_k + friction_k · σ(v_k / ε)` with `σ(x) = clamp(x, −1, 1)`, a
/// Coulomb term made continuous over `|v| < ε` (`velocity_epsilon` in rad/s or m/s; 0 gives the
/// discontinuous sign, with `σ(0) = 0`). It points along the motion: a motor must add it to the
/// [`rnea`](crate::rnea) torque, and a simulation subtracts it from the applied torque before
/// [`aba`](crate::aba). Written into `out` (len nv).
///
/// # Panics
/// If `v` or `out` has the wrong length (a caller bug).
pub fn joint_friction(model: &Model, v: &[f64], velocity_epsilon: f64, out: &mut [f64]) {
    check_len("v", v.len(), model.nv());
    check_len("out", out.len(), model.nv());
    let (damping, coulomb) = (model.damping(), model.friction());
    for k in 0..v.len() {
        let s = if velocity_epsilon > 0.0 {
            (v[k] / velocity_epsilon).clamp(-1.0, 1.0)
        } else if v[k] == 0.0 {
            0.0
        } else {
            v[k].signum()
        };
        out[k] = damping[k] * v[k] + coulomb[k] * s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_description::{
        Joint, JointDynamics, JointLimit, JointType, ModelBuilder, RootJoint,
    };
    use linkwork_geometry::Inertia;

    #[test]
    fn viscous_plus_coulomb_along_the_motion() {
        let joint = Joint {
            axis: [0.0, 0.0, 1.0],
            limit: Some(JointLimit { lower: -1.0, upper: 1.0, ..JointLimit::UNLIMITED }),
            dynamics: Some(JointDynamics { damping: 0.3, friction: 1.5 }),
            ..Joint::new("j", JointType::Revolute, "base", "l")
        };
        let model = ModelBuilder::new("one")
            .link("base")
            .joint(joint)
            .inertia("l", Inertia::solid_sphere(1.0, 0.1).unwrap())
            .build(RootJoint::Fixed)
            .unwrap();
        let mut out = [0.0];
        joint_friction(&model, &[2.0], 0.0, &mut out);
        assert!((out[0] - (0.3 * 2.0 + 1.5)).abs() < 1e-15);
        joint_friction(&model, &[-0.05], 0.1, &mut out);
        assert!((out[0] - (-0.3 * 0.05 - 1.5 * 0.5)).abs() < 1e-15);
        joint_friction(&model, &[0.0], 0.0, &mut out);
        assert_eq!(out[0], 0.0);
    }
}
