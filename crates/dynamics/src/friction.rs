//! Joint friction from the model's URDF `<dynamics damping friction>` values: not part of the
//! rigid-body algorithms (Pinocchio leaves it out as well), added by the caller where wanted.

use linkwork_description::Model;

use linkwork_geometry::check_len;

use crate::error::{Error, Result, check_inputs, check_output};

/// The torque (N·m) or force (N) each joint's friction takes at velocity `v` (len nv):
/// `τ_f,k = damping_k · v_k + friction_k · σ(v_k / ε)` with `σ(x) = clamp(x, −1, 1)`, a
/// Coulomb term made continuous over `|v| < ε` (`velocity_epsilon` in rad/s or m/s; 0 gives the
/// discontinuous sign, with `σ(0) = 0`). It points along the motion: a motor must add it to the
/// [`rnea`](crate::rnea) torque, and a simulation subtracts it from the applied torque before
/// [`aba`](crate::aba). Written into `out` (len nv).
///
/// # Errors
/// [`Error::NotFinite`](crate::Error::NotFinite) naming the first NaN or infinite entry of `v`
/// (or `velocity_epsilon`), [`Error::Invalid`](crate::Error::Invalid) for a negative
/// `velocity_epsilon`, and [`Error::Overflow`](crate::Error::Overflow) for a friction torque
/// beyond f64's range.
///
/// # Panics
/// If `v` or `out` has the wrong length (a caller bug).
pub fn joint_friction(
    model: &Model,
    v: &[f64],
    velocity_epsilon: f64,
    out: &mut [f64],
) -> Result<()> {
    check_len("v", v.len(), model.nv());
    check_len("out", out.len(), model.nv());
    let inputs = [("v", v), ("velocity_epsilon", core::slice::from_ref(&velocity_epsilon))];
    check_inputs(&inputs)?;
    if velocity_epsilon < 0.0 {
        return Err(Error::Invalid {
            reason: format!("velocity_epsilon must be ≥ 0 (rad/s or m/s), got {velocity_epsilon}"),
        });
    }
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
    check_output("τ_f", out, 0, &inputs)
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
            .joint(joint.clone())
            .inertia("l", Inertia::solid_sphere(1.0, 0.1).unwrap())
            .build(RootJoint::Fixed)
            .unwrap();
        let mut out = [0.0];
        joint_friction(&model, &[2.0], 0.0, &mut out).unwrap();
        assert!((out[0] - (0.3 * 2.0 + 1.5)).abs() < 1e-15);
        joint_friction(&model, &[-0.05], 0.1, &mut out).unwrap();
        assert!((out[0] - (-0.3 * 0.05 - 1.5 * 0.5)).abs() < 1e-15);
        joint_friction(&model, &[0.0], 0.0, &mut out).unwrap();
        assert_eq!(out[0], 0.0);
        // Bad input is a typed error naming it, and a result beyond f64 is refused.
        let e = joint_friction(&model, &[f64::NAN], 0.0, &mut out).unwrap_err();
        assert_eq!(e.to_string(), "v[0] is not finite: NaN");
        let e = joint_friction(&model, &[1.0], -1.0, &mut out).unwrap_err();
        assert!(e.to_string().contains("velocity_epsilon must be ≥ 0"), "{e}");
        // 0.3 N·m·s/rad at the largest f64 velocity is finite; 30 at 1e307 is not.
        joint_friction(&model, &[f64::MAX], 0.0, &mut out).unwrap();
        assert!(out[0].is_finite());
        let stiff = ModelBuilder::new("stiff")
            .link("base")
            .joint(Joint {
                dynamics: Some(JointDynamics { damping: 30.0, friction: 0.0 }),
                ..joint
            })
            .inertia("l", Inertia::solid_sphere(1.0, 0.1).unwrap())
            .build(RootJoint::Fixed)
            .unwrap();
        let e = joint_friction(&stiff, &[1e307], 0.0, &mut out).unwrap_err();
        assert!(matches!(e, Error::Overflow { ref input, .. } if input == "v[0]"), "{e}");
    }
}
