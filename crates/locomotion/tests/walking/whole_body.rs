//! Whole-body IK of the 12-DoF biped: the tasks are met, the joint limits hold, targets out of
//! reach are named, and a warm-started solve allocates only inside clarabel.

use linkwork_description::{Model, robots, urdf::UrdfOptions};
use linkwork_geometry::Pose;
use linkwork_geometry::nalgebra::{Rotation3, Vector3};
use linkwork_geometry::testing::allocations_during;
use linkwork_locomotion::wbik::{
    Priority, WholeBodyIk, WholeBodyOptions, WholeBodyReport, WholeBodyTargets,
};

pub(crate) fn biped() -> Model {
    robots::load("biped", &UrdfOptions::floating()).unwrap().model
}

/// A crouched start: knees bent, hips and ankles pitched to keep the feet flat.
pub(crate) fn crouched(model: &Model) -> Vec<f64> {
    let mut q = model.neutral();
    for (joint, angle) in [("hip_pitch", -0.6), ("knee", 1.2), ("ankle_pitch", -0.6)] {
        for side in ["l", "r"] {
            let j = model.joint(model.joint_index(&format!("{side}_{joint}")).unwrap());
            q[j.idx_q] = angle;
        }
    }
    q
}

fn ik(model: &Model, options: WholeBodyOptions) -> WholeBodyIk {
    WholeBodyIk::new(model, "l_sole", "r_sole", "pelvis", options).unwrap()
}

fn targets_at(model: &Model, q: &[f64]) -> WholeBodyTargets {
    let pose = |name: &str| model.frame_pose_at(q, model.frame_index(name).unwrap());
    let com = {
        let mut data = linkwork_dynamics::Data::new(model);
        *linkwork_dynamics::center_of_mass(model, &mut data, q).unwrap()
    };
    WholeBodyTargets { com, feet: [pose("l_sole"), pose("r_sole")], torso: pose("pelvis").rotation }
}

fn within_limits(model: &Model, q: &[f64]) -> bool {
    model.limit_violations(q, 1e-9).is_empty()
}

#[test]
fn the_centre_of_mass_moves_over_a_foot_with_the_feet_and_torso_held() {
    let model = biped();
    let mut q = crouched(&model);
    let start = targets_at(&model, &q);
    let mut wbik = ik(&model, WholeBodyOptions::default());
    let mut targets = start;
    targets.com += Vector3::new(0.01, -0.03, -0.01);
    let mut report = wbik.solve(&model, &mut q, &targets).unwrap();
    for _ in 0..3 {
        report = wbik.solve(&model, &mut q, &targets).unwrap();
    }
    eprintln!("whole-body IK: {report:?}");
    assert!(report.max_error() < 1e-9, "{report:?}");
    // Checked independently of the solver: forward kinematics of the result.
    let reached = targets_at(&model, &q);
    for k in 0..2 {
        let (a, b) = (&reached.feet[k], &start.feet[k]);
        assert!((a.translation - b.translation).norm() < 1e-9);
        assert!((a.rotation.inverse() * b.rotation).angle() < 1e-9);
    }
    assert!((reached.com - targets.com).norm() < 1e-9);
    assert!((reached.torso.inverse() * start.torso).angle() < 1e-9);
    assert!(within_limits(&model, &q));
}

#[test]
fn targets_out_of_reach_leave_the_limits_held_or_are_named() {
    let model = biped();
    // The centre of mass 0.3 m up: the legs cannot stretch that far. Soft, it stops short with
    // the knees at their limit and the feet exact.
    let mut q = crouched(&model);
    let mut targets = targets_at(&model, &q);
    targets.com.z += 0.3;
    let mut wbik = ik(&model, WholeBodyOptions { max_iterations: 200, ..Default::default() });
    let report: WholeBodyReport = wbik.solve(&model, &mut q, &targets).unwrap();
    eprintln!("out of reach: {report:?}");
    assert!(report.com > 0.1, "{report:?}");
    assert!(report.feet[0] < 1e-6, "{report:?}");
    assert!(within_limits(&model, &q), "{:?}", model.limit_violations(&q, 1e-9));
    // Hard, the same target cannot be met within the limits: a named error.
    let hard = WholeBodyOptions { com: Priority::Hard, max_iterations: 30, ..Default::default() };
    let mut q = crouched(&model);
    let err = ik(&model, hard).solve(&model, &mut q, &targets).unwrap_err();
    assert!(err.to_string().contains("whole-body IK"), "{err}");
    // Bad input.
    let mut q = crouched(&model);
    let mut bad = targets;
    bad.com.x = f64::NAN;
    let err = ik(&model, WholeBodyOptions::default()).solve(&model, &mut q, &bad).unwrap_err();
    assert!(err.to_string().contains("targets.com"), "{err}");
    let fixed = robots::load("biped", &UrdfOptions::default()).unwrap().model;
    assert!(WholeBodyIk::new(&fixed, "l_sole", "r_sole", "pelvis", Default::default()).is_err());
    assert!(WholeBodyIk::new(&model, "l_sole", "nose", "pelvis", Default::default()).is_err());
}

#[test]
fn a_warm_started_solve_allocates_only_inside_clarabel() {
    let model = biped();
    let mut q = crouched(&model);
    let start = targets_at(&model, &q);
    let options = WholeBodyOptions { max_iterations: 1, ..Default::default() };
    let mut wbik = ik(&model, options);
    let mut targets = start;
    // Already there: no QP step, and then not a single allocation.
    let none = allocations_during(|| {
        wbik.solve(&model, &mut q, &targets).unwrap();
    });
    assert_eq!(none, 0);
    // One QP step per solve, the soles moving up 1 mm a tick: the first builds clarabel's
    // workspace, the later ones refill it and allocate only the few blocks clarabel's solve
    // makes on its own, the same number every tick.
    let mut counts = Vec::new();
    for k in 1..=6 {
        for foot in &mut targets.feet {
            foot.translation.z = start.feet[0].translation.z + 1e-3 * k as f64;
        }
        counts.push(allocations_during(|| {
            let report = wbik.solve(&model, &mut q, &targets).unwrap();
            assert_eq!(report.iterations, 1);
        }));
    }
    eprintln!("allocations per warm-started solve: {counts:?}");
    assert!(counts[0] > 5 * counts[1], "the first solve builds the workspace: {counts:?}");
    assert!(counts[2..].iter().all(|c| *c == counts[1]), "{counts:?}");
    assert!(counts[1] > 0, "clarabel's own allocations (a positive control of the counter)");
    let _ = Pose::new(Rotation3::identity(), Vector3::zeros());
}
