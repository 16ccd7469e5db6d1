//! Closed-form inverse kinematics: FK(IK(FK(q))) round trips for the PUMA 560, PA10-6C, Stanford
//! arm and UR5, the PUMA's eight solutions against the Robotics Toolbox's `ikine_a`, the
//! singular and unreachable cases, flags, limits and the nearest solution.
#![allow(missing_docs, clippy::unwrap_used)]

use std::f64::consts::PI;

use linkwork_description::robots;
use linkwork_description::urdf::UrdfOptions;
use linkwork_geometry::random::Rng;
use linkwork_geometry::{Matrix4, Pose};
use linkwork_kinematics::Error;
use linkwork_kinematics::analytic::{ArmConfiguration, SphericalWristArm, UrArm};
use linkwork_testkit::{array, fixture, floats};

fn angle_diff(a: f64, b: f64) -> f64 {
    ((a - b + PI).rem_euclid(2.0 * PI) - PI).abs()
}

fn same_configuration(a: &[f64; 6], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| angle_diff(*x, *y) < 1e-9)
}

fn pose_error(a: &Pose, b: &Pose) -> f64 {
    let (t, r) = a.distance(b);
    t.max(r)
}

fn random_q(rng: &mut Rng, table: &linkwork_description::dh::DhTable) -> [f64; 6] {
    core::array::from_fn(|i| {
        let [lo, hi] = table.links[i].qlim.unwrap_or([-PI, PI]);
        rng.uniform_range(lo.max(-PI), hi.min(PI))
    })
}

#[test]
fn spherical_wrist_arms_round_trip() {
    let mut rng = Rng::seed_from_u64(31);
    for name in ["puma560", "pa10_6c", "stanford"] {
        let table = robots::dh_table(name).unwrap().unwrap();
        let arm = SphericalWristArm::from_dh(&table).unwrap();
        for _ in 0..2000 {
            let q = random_q(&mut rng, &table);
            let target = arm.forward(&q);
            assert!(pose_error(&target, &table.forward(&q)) < 1e-14);
            let sols = arm.solve(&target).unwrap();
            assert!(sols.len() >= 2, "{name}: {} solutions", sols.len());
            for s in sols.as_slice() {
                let e = pose_error(&arm.forward(&s.q), &target);
                assert!(e < 1e-9, "{name}: {e:e} for {s:?}");
            }
            let found = sols.as_slice().iter().any(|s| {
                (0..6).all(|i| {
                    if name == "stanford" && i == 2 {
                        (s.q[i] - q[i]).abs() < 1e-9
                    } else {
                        angle_diff(s.q[i], q[i]) < 1e-7
                    }
                })
            });
            assert!(
                found,
                "{name}: the generating configuration {q:?} is not among {:?}",
                sols.as_slice().iter().map(|s| s.q).collect::<Vec<_>>()
            );
        }
    }
}

#[test]
fn puma_gives_eight_distinct_configurations_with_distinct_flags() {
    let table = robots::dh_table("puma560").unwrap().unwrap();
    let arm = SphericalWristArm::from_dh(&table).unwrap();
    let mut rng = Rng::seed_from_u64(32);
    for _ in 0..500 {
        let target = arm.forward(&random_q(&mut rng, &table));
        let sols = arm.solve(&target).unwrap();
        if sols.len() < 8 {
            continue; // a branch out of reach (the elbow cannot stretch that far)
        }
        let mut flags: Vec<ArmConfiguration> = sols.as_slice().iter().map(|s| s.config).collect();
        flags.sort_by_key(|c| (c.arm, c.elbow, c.wrist));
        flags.dedup();
        assert_eq!(flags.len(), 8);
        for s in sols.as_slice() {
            let again = arm.solve_configuration(&target, s.config).unwrap();
            assert_eq!(again.q, s.q);
            // The wrist flip (θ4 + π, −θ5, θ6 + π) is a solution too.
            let flip = [s.q[0], s.q[1], s.q[2], s.q[3] + PI, -s.q[4], s.q[5] + PI];
            assert!(sols.as_slice().iter().any(|o| same_configuration(&o.q, &flip)));
        }
    }
}

#[test]
fn puma_solutions_equal_the_robotics_toolbox_ones() {
    let reference = fixture("kinematics", "rtb_puma560_ikine_a.json");
    let table = robots::dh_table("puma560").unwrap().unwrap();
    let arm = SphericalWristArm::from_dh(&table).unwrap();
    for t in array(&reference["targets"], 5) {
        let rows = linkwork_testkit::rows(&t["T"]);
        let target = Pose::from_matrix4(&Matrix4::from_fn(|r, c| rows[r][c])).unwrap();
        let ours = arm.solve(&target).unwrap();
        let theirs: Vec<Vec<f64>> = t["solutions"]
            .as_object()
            .unwrap()
            .values()
            .filter(|s| s["success"].as_bool() == Some(true))
            .map(|s| floats(&s["q"]))
            .collect();
        assert_eq!(ours.len(), theirs.len());
        for q in &theirs {
            assert!(
                ours.as_slice().iter().any(|s| same_configuration(&s.q, q)),
                "RTB's {q:?} not found"
            );
        }
    }
}

#[test]
fn ur5_round_trips_with_eight_solutions() {
    let table = robots::dh_table("ur5").unwrap().unwrap();
    let arm = UrArm::from_dh(&table).unwrap();
    let mut rng = Rng::seed_from_u64(33);
    let mut eights = 0;
    for _ in 0..2000 {
        let q = random_q(&mut rng, &table);
        let target = arm.forward(&q);
        let sols = arm.solve(&target).unwrap();
        eights += usize::from(sols.len() == 8);
        for s in sols.as_slice() {
            assert!(pose_error(&arm.forward(&s.q), &target) < 1e-9, "{s:?}");
        }
        assert!(sols.as_slice().iter().any(|s| same_configuration(&s.q, &q)), "{q:?}");
        let nearest = arm.nearest(&target, &q, true).unwrap();
        assert!(same_configuration(&nearest.q, &q));
    }
    assert!(eights > 1500, "{eights}");
}

#[test]
fn singular_unreachable_and_unsupported_cases() {
    let table = robots::dh_table("puma560").unwrap().unwrap();
    let arm = SphericalWristArm::from_dh(&table).unwrap();
    // θ5 = 0: the wrist family; one member per branch, flagged, still reaching the pose.
    let q = [0.3, 0.8, -0.5, 0.4, 0.0, 0.2];
    let target = arm.forward(&q);
    let sols = arm.solve(&target).unwrap();
    assert!(sols.as_slice().iter().any(|s| s.wrist_singular));
    for s in sols.as_slice() {
        assert!(pose_error(&arm.forward(&s.q), &target) < 1e-9);
        assert!(s.q.iter().all(|x| x.is_finite()));
    }
    // Out of reach.
    let far = Pose::translation_xyz(3.0, 0.0, 0.5);
    assert!(matches!(arm.solve(&far), Err(Error::Unreachable { .. })));
    assert!(matches!(
        arm.solve(&Pose::translation_xyz(f64::NAN, 0.0, 0.0)),
        Err(Error::NotFinite { .. })
    ));
    // Solvers refuse the arms they do not cover, saying why.
    for name in ["lwr4", "planar3r", "scara"] {
        let t = robots::dh_table(name).unwrap().unwrap();
        assert!(matches!(SphericalWristArm::from_dh(&t), Err(Error::Unsupported { .. })), "{name}");
    }
    assert!(matches!(UrArm::from_dh(&table), Err(Error::Unsupported { .. })));
    // Limits: a solution outside them is flagged, and `nearest` skips it.
    let mut rng = Rng::seed_from_u64(34);
    for _ in 0..200 {
        let q = random_q(&mut rng, &table);
        let target = arm.forward(&q);
        let near = arm.nearest(&target, &q, true).unwrap();
        assert!(near.within_limits);
        assert!(same_configuration(&near.q, &q));
        for s in arm.solve(&target).unwrap().as_slice().iter().filter(|s| s.within_limits) {
            for (i, l) in table.links.iter().enumerate() {
                let [lo, hi] = l.qlim.unwrap();
                assert!(s.q[i] >= lo && s.q[i] <= hi);
            }
        }
    }
    let _ = robots::load("puma560", &UrdfOptions::default()).unwrap();
}

#[test]
fn ur5_at_its_singular_wrist_gives_the_flagged_family_exactly() {
    // Regression (issue 14): UR5 IK at its wrist singularity returned 4 branches with 5e-10 m
    // error and `wrist_singular` false.
    let table = robots::dh_table("ur5").unwrap().unwrap();
    let arm = UrArm::from_dh(&table).unwrap();
    let mut rng = Rng::seed_from_u64(41);
    for _ in 0..200 {
        let mut q = random_q(&mut rng, &table);
        // θ₅ = q₅ + offset₅ at 0 or π: axes 4 and 6 aligned.
        let theta5 = if rng.uniform() < 0.5 { 0.0 } else { PI };
        q[4] = theta5 - table.links[4].offset;
        let target = arm.forward(&q);
        let sols = arm.solve(&target).unwrap();
        // The shoulder branch of q has the singular wrist (one member per elbow); the other
        // shoulder branch need not.
        for s in sols.as_slice() {
            assert!(pose_error(&arm.forward(&s.q), &target) < 1e-12, "{s:?}");
        }
        let flagged = sols.as_slice().iter().filter(|s| s.wrist_singular).count();
        assert!((1..=4).contains(&flagged), "{flagged} of {}", sols.len());
    }
    // Positive control: away from the singularity no solution is flagged.
    let q = [0.3, -1.0, 1.2, -0.5, 0.7, 0.4];
    let sols = arm.solve(&arm.forward(&q)).unwrap();
    assert_eq!(sols.len(), 8);
    assert!(sols.as_slice().iter().all(|s| !s.wrist_singular));
}

#[test]
fn closed_forms_never_return_a_solution_that_misses_the_target() {
    // Regression (issue 14): `ik puma560 --xyz-rpy 1e100 0 0 0 0 0` gave a "solution" 1e100 m
    // off (the trigonometric equation compared infinities).
    let puma = SphericalWristArm::from_dh(&robots::dh_table("puma560").unwrap().unwrap()).unwrap();
    let ur5 = UrArm::from_dh(&robots::dh_table("ur5").unwrap().unwrap()).unwrap();
    for x in [1e100, 1e154, 1e200, 1e300, -1e300, 1e10] {
        let far = Pose::translation_xyz(x, 0.0, 0.0);
        let err = puma.solve(&far).unwrap_err();
        assert!(matches!(err, Error::Unreachable { .. }), "{x}: {err}");
        assert!(!err.to_string().contains("0000000000"), "{err}");
        let err = ur5.solve(&far).unwrap_err();
        assert!(matches!(err, Error::Unreachable { .. }), "{x}: {err}");
    }
    assert!(linkwork_kinematics::analytic::solve_trig(1.0, 0.0, 1e200).is_none());
    assert!(linkwork_kinematics::analytic::solve_trig(1e200, 0.0, 1e200).is_some());
    assert!(linkwork_kinematics::analytic::solve_trig(f64::NAN, 0.0, 0.0).is_none());
}

#[test]
fn a_pose_generated_at_a_joint_limit_is_within_the_limits() {
    // Regression (issue 14): IK at a pose exactly at the joint limits marked the matching branch
    // `within_limits: false` (q5 = 1.7453292519943298 against 1.7453292519943295).
    let table = robots::dh_table("puma560").unwrap().unwrap();
    let arm = SphericalWristArm::from_dh(&table).unwrap();
    let limits: Vec<[f64; 2]> = table.links.iter().map(|l| l.qlim.unwrap()).collect();
    let mut hits = 0;
    for (k, range) in limits.iter().enumerate() {
        for &limit in range {
            let mut q = [0.3, -0.4, 0.5, 0.2, 0.6, -0.3];
            q[k] = limit;
            let target = arm.forward(&q);
            let sols = arm.solve(&target).unwrap();
            let same = sols.as_slice().iter().find(|s| same_configuration(&s.q, &q));
            if let Some(s) = same {
                hits += 1;
                assert!(s.within_limits, "joint {k} at {limit}: {s:?}");
            }
        }
    }
    assert!(hits >= 10, "{hits} of 12 limit poses found their branch");
}
