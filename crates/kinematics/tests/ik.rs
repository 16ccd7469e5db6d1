//! Numerical inverse kinematics: FK(IK(FK(q))) round trips for arms, a prismatic arm and a
//! floating-base biped, masks and per-axis tolerances, joint limits, null-space objectives, the
//! search modes against the closed-form PUMA solutions, budgets, bad input and unreachable
//! targets, and no allocation in a solve.
#![allow(missing_docs, clippy::unwrap_used)]

use std::time::Duration;

use linkwork_description::urdf::UrdfOptions;
use linkwork_description::{Model, robots};
use linkwork_geometry::random::Rng;
use linkwork_geometry::testing::{CountingAllocator, allocations_during};
use linkwork_geometry::{Pose, Vector3};
use linkwork_kinematics::analytic::SphericalWristArm;
use linkwork_kinematics::ik::{IkMethod, IkOptions, IkSolver, NullSpace, Search};
use linkwork_kinematics::{
    Data, Error, Reference, compute_frame_jacobian, forward_kinematics, frame_pose,
};
use nalgebra::Matrix6xX;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

fn load(name: &str) -> Model {
    robots::load(name, &UrdfOptions::default()).unwrap().model
}

fn pose_of(model: &Model, data: &mut Data, q: &[f64], frame: usize) -> Pose {
    forward_kinematics(model, data, q);
    frame_pose(model, data, frame)
}

/// Solves `n` random reachable targets from random seeds and checks every reported solution.
fn round_trip(model: &Model, frame: usize, options: IkOptions, n: usize, seed: u64) -> usize {
    let mut rng = Rng::seed_from_u64(seed);
    let mut data = Data::new(model);
    let mut solver = IkSolver::new(model, options).unwrap();
    let mut solved = 0;
    for _ in 0..n {
        let q = model.random_configuration(&mut rng);
        let target = pose_of(model, &mut data, &q, frame);
        let start = model.random_configuration(&mut rng);
        let report = solver.solve(model, frame, &target, &start).unwrap();
        let reached = pose_of(model, &mut data, solver.solution(), frame);
        let (dp, dr) = reached.distance(&target);
        assert!(report.position_error.is_finite() && report.orientation_error.is_finite());
        if report.converged {
            solved += 1;
            assert!(
                dp <= 1e-9 && dr <= 1e-9,
                "{}: converged with {dp:e} m, {dr:e} rad",
                model.name()
            );
            assert!((dp - report.position_error).abs() < 1e-12);
            if options.respect_limits {
                assert!(
                    model.within_limits(solver.solution()),
                    "{}: outside the limits",
                    model.name()
                );
            }
        }
    }
    solved
}

#[test]
fn arms_round_trip_within_limits() {
    for name in ["panda", "ur5", "puma560", "lwr4", "pa10_7c", "stanford", "scara"] {
        let model = load(name);
        let tool = model.link_frame("tool").unwrap();
        let options = if name == "scara" {
            // Four joints: position and yaw only.
            IkOptions { mask: [true, true, true, false, false, true], ..IkOptions::default() }
        } else {
            IkOptions::default()
        };
        let solved = round_trip(&model, tool, options, 300, 11);
        assert!(solved >= 299, "{name}: {solved}/300");
    }
}

#[test]
fn newton_raphson_and_qp_converge() {
    let model = load("ur5");
    let tool = model.link_frame("tool").unwrap();
    let nr = IkOptions { method: IkMethod::NewtonRaphson, ..IkOptions::default() };
    assert!(round_trip(&model, tool, nr, 100, 12) >= 99);
    let model = load("panda");
    let tool = model.link_frame("tool").unwrap();
    let qp = IkOptions { method: IkMethod::Qp, ..IkOptions::default() };
    assert_eq!(round_trip(&model, tool, qp, 10, 13), 10);
}

#[test]
fn floating_base_biped_reaches_foot_targets() {
    // The pelvis floats (free flyer) and both legs are free: the sole can reach any pose near
    // the body, so both the base and the leg joints move.
    let model = robots::load("biped", &UrdfOptions::floating()).unwrap().model;
    let sole = model.link_frame("l_sole").unwrap();
    assert_eq!(round_trip(&model, sole, IkOptions::default(), 50, 14), 50);
}

#[test]
fn position_only_and_per_axis_tolerances() {
    let model = load("puma560");
    let tool = model.link_frame("tool").unwrap();
    let mut data = Data::new(&model);
    let target = Pose::from_translation(Vector3::new(0.4, 0.2, 0.3));
    let mut solver = IkSolver::new(&model, IkOptions::default().position_only()).unwrap();
    let report = solver.solve(&model, tool, &target, &model.neutral()).unwrap();
    assert!(report.converged, "{report:?}");
    assert_eq!(report.orientation_error, 0.0, "masked axes are not reported");
    let reached = pose_of(&model, &mut data, solver.solution(), tool);
    assert!((reached.translation - target.translation).norm() < 1e-9);

    // A loose tolerance on z only: the result is within it on z and tight elsewhere.
    let mut tolerance = [1e-10; 6];
    tolerance[2] = 1e-3;
    let q = [0.3, -0.5, 0.4, 0.2, 0.6, -0.3];
    let goal = pose_of(&model, &mut data, &q, tool);
    let mut solver =
        IkSolver::new(&model, IkOptions { tolerance, ..IkOptions::default() }).unwrap();
    let report = solver.solve(&model, tool, &goal, &model.neutral()).unwrap();
    assert!(report.converged);
    let reached = pose_of(&model, &mut data, solver.solution(), tool);
    let d = reached.translation - goal.translation;
    assert!(d.x.abs() < 1e-10 && d.y.abs() < 1e-10 && d.z.abs() <= 1e-3);
}

#[test]
fn joint_limits_are_respected_or_ignored_on_request() {
    let model = load("panda");
    let tool = model.link_frame("tool").unwrap();
    let mut data = Data::new(&model);
    // A seed far outside the limits is brought inside before the first iteration.
    let seed = [5.0, -3.0, 4.0, 1.0, -6.0, 6.0, 9.0];
    let q = [0.1, 0.3, -0.2, -1.5, 0.2, 1.8, 0.5];
    let target = pose_of(&model, &mut data, &q, tool);
    let mut solver = IkSolver::new(&model, IkOptions::default()).unwrap();
    let report = solver.solve(&model, tool, &target, &seed).unwrap();
    assert!(report.converged && model.within_limits(solver.solution()));
    // Without limits the solver may leave them (joint 4's range is [−3.07, −0.07] rad).
    let mut free =
        IkSolver::new(&model, IkOptions { respect_limits: false, ..IkOptions::default() }).unwrap();
    let mut outside = 0;
    let mut rng = Rng::seed_from_u64(15);
    for _ in 0..50 {
        let q = model.random_configuration(&mut rng);
        let target = pose_of(&model, &mut data, &q, tool);
        let report = free.solve(&model, tool, &target, &model.neutral()).unwrap();
        assert!(report.converged);
        outside += usize::from(!model.within_limits(free.solution()));
    }
    assert!(outside > 0, "with limits ignored some solutions should leave them");
}

#[test]
fn null_space_objectives_do_their_job() {
    let model = load("panda");
    let tool = model.link_frame("tool").unwrap();
    let mut data = Data::new(&model);
    let mut rng = Rng::seed_from_u64(16);
    let (lo, hi) = (model.lower_limits().to_vec(), model.upper_limits().to_vec());
    let centred = |q: &[f64]| -> f64 {
        (0..7).map(|k| ((q[k] - 0.5 * (lo[k] + hi[k])) / (hi[k] - lo[k])).powi(2)).sum()
    };
    let manipulability = |data: &mut Data, q: &[f64]| -> f64 {
        let mut j = Matrix6xX::zeros(7);
        compute_frame_jacobian(&model, data, q, tool, Reference::LocalWorldAligned, &mut j);
        linkwork_kinematics::jacobian_analysis::manipulability(&j).translational
    };
    let base = IkOptions { max_iterations: 300, ..IkOptions::default().position_only() };
    let mut plain = IkSolver::new(&model, base).unwrap();
    let mut near =
        IkSolver::new(&model, IkOptions { null_space: NullSpace::NearSeed { gain: 0.5 }, ..base })
            .unwrap();
    let mut mid = IkSolver::new(
        &model,
        IkOptions { null_space: NullSpace::JointLimits { gain: 0.5 }, ..base },
    )
    .unwrap();
    let mut manip = IkSolver::new(
        &model,
        IkOptions { null_space: NullSpace::Manipulability { gain: 2.0 }, ..base },
    )
    .unwrap();
    let (mut closer, mut more_centred, mut more_manipulable) = (0, 0, 0);
    let n = 40;
    for _ in 0..n {
        let q = model.random_configuration(&mut rng);
        let target = pose_of(&model, &mut data, &q, tool);
        let seed = model.random_configuration(&mut rng);
        let dist = |s: &[f64]| s.iter().zip(&seed).map(|(a, b)| (a - b).powi(2)).sum::<f64>();
        for solver in [&mut plain, &mut near, &mut mid, &mut manip] {
            let report = solver.solve(&model, tool, &target, &seed).unwrap();
            assert!(report.converged, "{:?}: {report:?}", solver.options().null_space);
        }
        closer += usize::from(dist(near.solution()) < dist(plain.solution()));
        more_centred += usize::from(centred(mid.solution()) < centred(plain.solution()));
        more_manipulable += usize::from(
            manipulability(&mut data, manip.solution())
                > manipulability(&mut data, plain.solution()),
        );
    }
    assert!(closer >= n * 3 / 4, "near-seed closer in {closer}/{n}");
    assert!(more_centred >= n * 3 / 4, "limit avoidance more centred in {more_centred}/{n}");
    assert!(more_manipulable >= n * 3 / 4, "manipulability higher in {more_manipulable}/{n}");
}

#[test]
fn all_solutions_of_the_puma_are_its_closed_form_ones() {
    let model = load("puma560");
    let link6 = model.link_frame("link6").unwrap();
    let arm = SphericalWristArm::from_dh(&robots::dh_table("puma560").unwrap().unwrap()).unwrap();
    let mut data = Data::new(&model);
    let options = IkOptions {
        search: Search::All { max_solutions: 8 },
        max_attempts: 400,
        ..IkOptions::default()
    };
    let mut solver = IkSolver::new(&model, options).unwrap();
    let q = [0.4, -0.6, 0.3, 0.5, 0.8, -0.4];
    let target = pose_of(&model, &mut data, &q, link6);
    let (dp, dr) = arm.forward(&q).distance(&target);
    assert!(dp < 1e-12 && dr < 1e-12, "the DH and URDF PUMA agree");
    let report = solver.solve(&model, link6, &target, &model.neutral()).unwrap();
    let closed: Vec<[f64; 6]> = arm
        .solve(&target)
        .unwrap()
        .as_slice()
        .iter()
        .map(|s| s.q)
        .filter(|s| model.within_limits(s))
        .collect();
    assert_eq!(
        report.solutions,
        closed.len(),
        "found {} of {} closed-form solutions",
        report.solutions,
        closed.len()
    );
    for s in solver.solutions() {
        assert!(
            closed.iter().any(|c| c.iter().zip(s).all(|(a, b)| (a - b).abs() < 1e-7)),
            "{s:?} is not a closed-form solution"
        );
    }

    // Continuity: the nearest of the solutions to a seed next to one of them is that one.
    let nearest = IkOptions { search: Search::Nearest, max_attempts: 60, ..IkOptions::default() };
    let mut solver = IkSolver::new(&model, nearest).unwrap();
    let pick = closed[closed.len() - 1];
    let seed: Vec<f64> = pick.iter().map(|v| v + 0.05).collect();
    let report = solver.solve(&model, link6, &target, &seed).unwrap();
    assert!(report.converged && report.restarts == 59);
    assert!(solver.solution().iter().zip(&pick).all(|(a, b)| (a - b).abs() < 1e-7));
}

#[test]
fn budgets_bound_the_attempts() {
    let model = load("puma560");
    let tool = model.link_frame("tool").unwrap();
    // Within the reach bound (1.0 m from the shoulder, the arm reaches ≈ 0.86 m) but not
    // reachable: every attempt is tried, and the best iterate stretches towards the target.
    let far = Pose::from_translation(Vector3::new(1.0, 0.0, 0.0));
    let mut solver =
        IkSolver::new(&model, IkOptions { max_attempts: 7, ..IkOptions::default() }).unwrap();
    let report = solver.solve(&model, tool, &far, &model.neutral()).unwrap();
    assert!(!report.converged);
    assert_eq!(report.restarts, 6);
    assert!(report.position_error > 0.1 && report.position_error < 0.5, "{report:?}");
    assert!(solver.solution().iter().all(|v| v.is_finite()));
    let timed = IkOptions { time_budget: Some(Duration::ZERO), ..IkOptions::default() };
    let mut solver = IkSolver::new(&model, timed).unwrap();
    let report = solver.solve(&model, tool, &far, &model.neutral()).unwrap();
    assert_eq!(report.restarts, 0, "a spent time budget leaves only the seed's attempt");
}

#[test]
fn singular_seeds_and_targets_give_no_nan() {
    let model = load("puma560");
    let tool = model.link_frame("tool").unwrap();
    let mut data = Data::new(&model);
    // q = 0 is a wrist singularity (θ5 = 0) and the arm is stretched at θ3 = π/2 − …; both as
    // seed and as target.
    let zero = model.neutral();
    let target = pose_of(&model, &mut data, &zero, tool);
    for method in [IkMethod::LevenbergMarquardt, IkMethod::NewtonRaphson] {
        let mut solver =
            IkSolver::new(&model, IkOptions { method, ..IkOptions::default() }).unwrap();
        let q = [0.2, -0.4, 0.3, 0.1, 0.5, 0.2];
        let goal = pose_of(&model, &mut data, &q, tool);
        let report = solver.solve(&model, tool, &goal, &zero).unwrap();
        assert!(report.converged, "{method:?} from a singular seed: {report:?}");
        let report = solver.solve(&model, tool, &target, &q).unwrap();
        assert!(report.converged, "{method:?} to a singular target: {report:?}");
        assert!(solver.solution().iter().all(|v| v.is_finite()));
    }
}

#[test]
fn bad_input_is_an_error() {
    let model = load("ur5");
    let tool = model.link_frame("tool").unwrap();
    let mut solver = IkSolver::new(&model, IkOptions::default()).unwrap();
    let mut target = Pose::identity();
    target.translation.y = f64::NAN;
    let err = solver.solve(&model, tool, &target, &model.neutral()).unwrap_err();
    assert!(
        matches!(&err, Error::NotFinite { what, .. } if what == "target translation[1]"),
        "{err}"
    );
    let mut seed = model.neutral();
    seed[4] = f64::INFINITY;
    let err = solver.solve(&model, tool, &Pose::identity(), &seed).unwrap_err();
    assert!(err.to_string().contains("seed[4]"), "{err}");
    for bad in [
        IkOptions { mask: [false; 6], ..IkOptions::default() },
        IkOptions { tolerance: [1e-9, 1e-9, 0.0, 1e-9, 1e-9, 1e-9], ..IkOptions::default() },
        IkOptions { damping: f64::NAN, ..IkOptions::default() },
        IkOptions { search: Search::All { max_solutions: 0 }, ..IkOptions::default() },
        IkOptions {
            null_space: NullSpace::NearSeed { gain: f64::INFINITY },
            ..IkOptions::default()
        },
    ] {
        let err = IkSolver::new(&model, bad).unwrap_err();
        assert!(matches!(err, Error::InvalidOptions { .. }), "{err}");
    }
    assert!(IkSolver::new(&model, IkOptions::default().position_only()).is_ok());
}

#[test]
fn a_wrong_seed_length_or_frame_index_is_a_typed_error() {
    let model = load("ur5");
    let tool = model.link_frame("tool").unwrap();
    let mut solver = IkSolver::new(&model, IkOptions::default()).unwrap();
    let err = solver.solve(&model, tool, &Pose::identity(), &[0.0; 5]).unwrap_err();
    assert!(matches!(err, Error::Dimension { expected: 6, found: 5, .. }), "{err}");
    let err = solver.solve(&model, 10_000, &Pose::identity(), &[0.0; 6]).unwrap_err();
    assert!(matches!(err, Error::Index { what: "frame", index: 10_000, .. }), "{err}");
    let panda = load("panda");
    let err = solver.solve(&panda, 0, &Pose::identity(), &[0.0; 7]).unwrap_err();
    assert!(matches!(err, Error::Dimension { .. }), "{err}");
}

#[test]
fn a_robot_without_moving_joints_or_a_fixed_frame_is_a_typed_error() {
    // Regression (issue 14): `linkwork ik` on a URDF with only fixed joints panicked with an
    // index out of bounds in project_into_limits.
    let text = r#"<robot name="fixedbot"><link name="base"/><link name="tool"/>
        <joint name="j" type="fixed"><parent link="base"/><child link="tool"/></joint></robot>"#;
    let model = linkwork_description::urdf::read_urdf_str(text, "fixed.urdf", &Default::default())
        .unwrap()
        .model;
    let mut q = model.neutral();
    linkwork_kinematics::ik::project_into_limits(&model, &mut q);
    let err = IkSolver::new(&model, IkOptions::default()).unwrap_err();
    assert!(err.to_string().contains("no moving joints"), "{err}");
    let ur5 = load("ur5");
    let base = ur5.link_frame("base").unwrap();
    let mut solver = IkSolver::new(&ur5, IkOptions::default()).unwrap();
    let err = solver.solve(&ur5, base, &Pose::identity(), &ur5.neutral()).unwrap_err();
    assert!(err.to_string().contains("fixed to the world"), "{err}");
}

#[test]
fn a_target_beyond_the_reach_bound_is_unreachable_for_every_robot() {
    // Regression (issue 14): `ik puma560 --xyz-rpy 1e100 0 0 0 0 0` said "solved" with a
    // position error of 1e100.
    for name in ["puma560", "ur5", "panda", "stanford", "lwr4", "pa10_7c", "scara", "planar2r"] {
        let model = load(name);
        let tool = model.link_frame("tool").unwrap();
        let mut solver = IkSolver::new(&model, IkOptions::default()).unwrap();
        for x in [1e100, 1e200, 1e300, 50.0] {
            let far = Pose::from_translation(Vector3::new(x, 0.0, 0.0));
            let err = solver.solve(&model, tool, &far, &model.neutral()).unwrap_err();
            assert!(matches!(err, Error::Unreachable { .. }), "{name} {x}: {err}");
            assert!(!err.to_string().contains("0000000000"), "{err}");
        }
        // Positive control: a pose the robot reaches is not refused by the bound.
        let mut data = Data::new(&model);
        let q = model.random_configuration(&mut Rng::seed_from_u64(5));
        let target = pose_of(&model, &mut data, &q, tool);
        assert!(solver.solve(&model, tool, &target, &model.neutral()).is_ok(), "{name}");
    }
}

#[test]
fn a_solve_does_not_allocate() {
    let model = load("panda");
    let tool = model.link_frame("tool").unwrap();
    let mut data = Data::new(&model);
    let mut rng = Rng::seed_from_u64(17);
    let mut solver = IkSolver::new(&model, IkOptions::default()).unwrap();
    let targets: Vec<(Pose, Vec<f64>)> = (0..20)
        .map(|_| {
            let q = model.random_configuration(&mut rng);
            (pose_of(&model, &mut data, &q, tool), model.random_configuration(&mut rng))
        })
        .collect();
    let mut converged = 0;
    let count = allocations_during(|| {
        for (target, seed) in &targets {
            converged += usize::from(solver.solve(&model, tool, target, seed).unwrap().converged);
        }
    });
    assert_eq!(converged, targets.len());
    assert_eq!(count, 0, "IkSolver::solve allocated");
}

#[test]
fn mimic_joints_follow_their_leaders_in_every_solution() {
    // Regression (issue 14): IK returned mimic values that did not follow the leader.
    let text = r#"<robot name="mimicked">
        <link name="base"/><link name="l1"/><link name="l2"/><link name="tool"/>
        <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
          <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
        <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.5 0 0"/>
          <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
          <mimic joint="j1" multiplier="0.5" offset="0.1"/></joint>
        <joint name="t" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0.4 0 0"/></joint>
      </robot>"#;
    let model =
        linkwork_description::urdf::read_urdf_str(text, "mimic.urdf", &UrdfOptions::default())
            .unwrap()
            .model;
    let tool = model.link_frame("tool").unwrap();
    let mut data = Data::new(&model);
    let mut solver = IkSolver::new(&model, IkOptions::default().position_only()).unwrap();
    let mut rng = Rng::seed_from_u64(8);
    let mut solved = 0;
    for _ in 0..20 {
        let mut q = model.random_configuration(&mut rng);
        model.apply_mimics(&mut q);
        let target = pose_of(&model, &mut data, &q, tool);
        let report = solver.solve(&model, tool, &target, &model.neutral()).unwrap();
        let s = solver.solution();
        assert!((s[1] - (0.5 * s[0] + 0.1)).abs() < 1e-12, "{s:?}");
        solved += usize::from(report.converged);
    }
    // Positive control: the coupled arm still reaches its own poses.
    assert!(solved >= 18, "{solved} of 20");
}
