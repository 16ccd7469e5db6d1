//! The notes' closed forms of lecture 8 against the recursive algorithms: the Lagrangian two-link
//! arm (`robots/two_link.urdf`) and the Newton–Euler two-DoF rods.

use linkwork_description::urdf::UrdfOptions;
use linkwork_description::{ModelBuilder, RootJoint, robots};
use linkwork_dynamics::lagrange::{NewtonEulerTwoLink, TwoLinkArm};
use linkwork_dynamics::{
    Data, crba, gravity, kinetic_energy, nonlinear_effects, potential_energy, rnea,
};
use linkwork_geometry::random::Rng;
use linkwork_geometry::{Inertia, Matrix3, Pose, Vector3};

#[test]
fn lagrange_coefficients_are_crba_nle_and_gravity_of_the_two_link_urdf() {
    let model = robots::load("two_link", &UrdfOptions::default()).unwrap().model;
    let g = -model.gravity().z;
    let arm = TwoLinkArm { m1: 2.0, m2: 1.0, d1: 0.6, d2: 0.4, g };
    let mut data = Data::new(&model);
    let mut rng = Rng::seed_from_u64(1);
    for _ in 0..50 {
        let q = [rng.uniform_range(-3.0, 3.0), rng.uniform_range(-3.0, 3.0)];
        let v = [rng.uniform_range(-2.0, 2.0), rng.uniform_range(-2.0, 2.0)];
        let a = [rng.uniform_range(-5.0, 5.0), rng.uniform_range(-5.0, 5.0)];
        let c = arm.coefficients(q);
        let m = crba(&model, &mut data, &q).unwrap().clone();
        let want = c.mass_matrix();
        for r in 0..2 {
            for k in 0..2 {
                assert!((m[(r, k)] - want[r][k]).abs() < 1e-13, "M[{r}][{k}]");
            }
        }
        let gq = gravity(&model, &mut data, &q).unwrap().clone();
        let nle = nonlinear_effects(&model, &mut data, &q, &v).unwrap().clone();
        let vt = c.velocity_terms(v);
        for k in 0..2 {
            assert!((gq[k] - c.gravity()[k]).abs() < 1e-12, "D_{}", k + 1);
            assert!((nle[k] - gq[k] - vt[k]).abs() < 1e-12, "V[{k}]");
        }
        let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
        let closed = arm.torques(q, v, a);
        assert!((tau[0] - closed[0]).abs() < 1e-12 && (tau[1] - closed[1]).abs() < 1e-12);
        assert!(
            (kinetic_energy(&model, &mut data, &q, &v).unwrap() - arm.kinetic_energy(q, v)).abs()
                < 1e-13
        );
        assert!(
            (potential_energy(&model, &mut data, &q).unwrap() - arm.potential_energy(q)).abs()
                < 1e-12
        );
    }
    // The notes' remarks: D₁₂ = D₂₁, and the zero coefficients.
    let c = arm.coefficients([0.3, 1.1]);
    assert_eq!(c.d12, c.d21);
    assert_eq!((c.d111, c.d222, c.d212, c.d221), (0.0, 0.0, 0.0, 0.0));
}

#[test]
fn newton_euler_rods_agree_with_rnea() {
    let ne = NewtonEulerTwoLink {
        m1: 3.0,
        m2: 2.0,
        l1: 0.5,
        l2: 0.35,
        radius: 0.03,
        gravity: [0.4, -9.81],
    };
    let [i1, i2] = ne.inertias();
    // Rods along x in the x-y plane, joints about z; a rod's inertia about its own axis (x) is
    // m R²/2, about the two others the notes' I_i.
    let rod = |m: f64, l: f64, i: f64| {
        Inertia::new(
            m,
            Vector3::new(l / 2.0, 0.0, 0.0),
            Matrix3::from_diagonal(&Vector3::new(m * ne.radius * ne.radius / 2.0, i, i)),
        )
        .unwrap()
    };
    let model = ModelBuilder::new("rods")
        .link("base")
        .revolute("j1", "base", "rod1", Pose::identity(), Vector3::z(), -4.0, 4.0)
        .inertia("rod1", rod(ne.m1, ne.l1, i1))
        .revolute(
            "j2",
            "rod1",
            "rod2",
            Pose::translation_xyz(ne.l1, 0.0, 0.0),
            Vector3::z(),
            -4.0,
            4.0,
        )
        .inertia("rod2", rod(ne.m2, ne.l2, i2))
        .build(RootJoint::Fixed)
        .unwrap()
        .with_gravity(Vector3::new(ne.gravity[0], ne.gravity[1], 0.0));
    let mut data = Data::new(&model);
    let mut rng = Rng::seed_from_u64(2);
    for _ in 0..50 {
        let q = [rng.uniform_range(-3.0, 3.0), rng.uniform_range(-3.0, 3.0)];
        let v = [rng.uniform_range(-2.0, 2.0), rng.uniform_range(-2.0, 2.0)];
        let a = [rng.uniform_range(-5.0, 5.0), rng.uniform_range(-5.0, 5.0)];
        let tau = rnea(&model, &mut data, &q, &v, &a).unwrap();
        let closed = ne.torques(q, v, a);
        assert!(
            (tau[0] - closed[0]).abs() < 1e-12 && (tau[1] - closed[1]).abs() < 1e-12,
            "{tau} vs {closed:?}"
        );
    }
    // The notes' simplification: without gravity and at rest, τ₂ = I₂ (θ̈₁ + θ̈₂) plus the
    // centre-of-mass force's moment, and a pure θ̈₂ on a resting arm needs τ₂ = (I₂ + m₂ l₂²/4) θ̈₂.
    let flat = NewtonEulerTwoLink { gravity: [0.0, 0.0], ..ne };
    let tau = flat.torques([0.2, 0.7], [0.0, 0.0], [0.0, 1.0]);
    assert!((tau[1] - (i2 + ne.m2 * ne.l2 * ne.l2 / 4.0)).abs() < 1e-15);
}
