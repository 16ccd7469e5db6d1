//! The runner on linkwork-control's mock and forward-dynamics plant: the PUMA's pick and
//! place, an arc through its via point, a position equation, the refusals and the hold after a
//! tolerance stop.

use linkwork_control::{DynamicsSystem, Integrator, JointGains, JointLaw, MockSystem};
use linkwork_description::{Model, robots, urdf::UrdfOptions};
use linkwork_geometry::{Pose, rotation::rot_x};

use core::f64::consts::FRAC_1_SQRT_2;

use super::motion::Motions;
use super::*;
use crate::error::Error;

fn puma() -> Model {
    robots::load("puma560", &UrdfOptions::default()).unwrap().model
}

fn down(x: f64, y: f64, z: f64) -> Pose {
    Pose::new(rot_x(core::f64::consts::PI), [x, y, z].into())
}

fn cell() -> Cell {
    pick_and_place().0
}

fn above(of: &str) -> Statement {
    Statement::SetFrame {
        name: format!("above_{of}"),
        value: FrameValue::Pose { relative_to: of.into(), pose: down(0.0, 0.0, 0.15) },
    }
}

fn equation(lhs: &[&str], rhs: &[&str]) -> (Vec<String>, Vec<String>) {
    (lhs.iter().map(|s| (*s).to_owned()).collect(), rhs.iter().map(|s| (*s).to_owned()).collect())
}

fn mock(model: &Model, q: &[f64]) -> MockSystem {
    let mut m = MockSystem::for_model(model).unwrap();
    for (k, x) in q.iter().enumerate() {
        m.set_joint(k, *x, 0.0).unwrap();
    }
    m
}

fn plant(model: &Model, q: &[f64]) -> DynamicsSystem {
    let mut p = DynamicsSystem::new(model.clone())
        .unwrap()
        .with_integrator(Integrator::SemiImplicitEuler, 1)
        .unwrap();
    p.set_state(q, &vec![0.0; q.len()]).unwrap();
    p
}

fn check_pick_and_place(report: &ProgramReport) {
    assert_eq!(report.statements.len(), 14);
    let ops: Vec<&str> = report.statements.iter().map(|s| s.op).collect();
    assert_eq!(ops[..5], ["set_frame", "plan_to", "movej", "grasp", "movel"]);
    // The trajectory level ran on ticks 0, 32, 64, …
    assert_eq!(report.trajectory_updates, report.ticks.div_ceil(32));
    assert!(report.max_error > 0.0 && report.max_error < 5e-3, "{}", report.max_error);
    let b = &report.objects[0];
    assert!(!b.held && !b.simulated);
    let off = (b.pose.translation - Pose::translation_xyz(0.35, -0.5, 0.536).translation).norm();
    assert!(off < 1e-3, "the box is {off} m from its place");
    // Bounded_Deviation kept the lift within its ε.
    let lift = &report.statements[4];
    assert!(lift.deviation > 0.0 && lift.deviation <= 1e-3, "{}", lift.deviation);
    assert!(report.statements[1].planned.is_some());
    assert!(report.motion_time > 10.0 && report.duration >= report.motion_time);
}

#[test]
fn pick_and_place_on_the_mock_and_on_the_plant() {
    let model = puma();
    let q0 = [0.0; 6];
    let mut runner = Runner::new(
        model.clone(),
        mock(&model, &q0),
        cell(),
        RunOptions { servo: Servo::Position, ..RunOptions::new(6) },
    )
    .unwrap();
    let on_mock = runner.run(&pick_and_place().1).unwrap();
    check_pick_and_place(&on_mock);
    assert!(on_mock.peak_effort.iter().all(|t| *t == 0.0));
    let mut runner =
        Runner::new(model.clone(), plant(&model, &q0), cell(), RunOptions::new(6)).unwrap();
    let on_plant = runner.run(&pick_and_place().1).unwrap();
    check_pick_and_place(&on_plant);
    assert!(on_plant.peak_effort[1] > 10.0, "{:?}", on_plant.peak_effort);
    // The same motions: the statements start and end on the same ticks.
    for (a, b) in on_mock.statements.iter().zip(&on_plant.statements) {
        assert_eq!((a.op, a.motion_time), (b.op, b.motion_time));
    }
}

#[test]
fn an_arc_passes_its_via_point_and_an_equation_solves_for_t6() {
    let model = puma();
    let mut cell = Cell::new("tool");
    cell.frames = vec![
        ("start".into(), down(0.5, 0.0, 0.6)),
        // A quarter circle of radius 0.1 m about (0.5, 0.1, 0.6), through its middle.
        ("via".into(), down(0.5 + 0.1 * FRAC_1_SQRT_2, 0.1 - 0.1 * FRAC_1_SQRT_2, 0.6)),
        ("end".into(), down(0.6, 0.1, 0.6)),
        ("B".into(), Pose::translation_xyz(0.45, -0.1, 0.4)),
        ("G".into(), down(0.0, 0.0, 0.1)),
    ];
    let (lhs, rhs) = equation(&["Z", "T6", "E"], &["B", "G"]);
    let program = Program {
        statements: vec![
            Statement::MoveJ { target: Target::Frame("start".into()) },
            Statement::MoveC { via: "via".into(), to: "end".into() },
            Statement::MoveJ { target: Target::Equation { lhs, rhs } },
        ],
    };
    let options = RunOptions { servo: Servo::Position, record_every: 1, ..RunOptions::new(6) };
    let mut runner = Runner::new(model.clone(), mock(&model, &[0.0; 6]), cell, options).unwrap();
    let report = runner.run(&program).unwrap();
    // The commanded end is B·G to IK's precision.
    let tool = runner.frame("tool").unwrap();
    let want = runner.frame("B").unwrap() * runner.frame("G").unwrap();
    let (dp, dr) = tool.distance(&want);
    assert!(dp < 1e-9 && dr < 1e-9, "{dp} {dr}");
    // The arc: its reference passes within 0.1 mm of the via point.
    let arc = &report.statements[1];
    assert!(arc.deviation < 1e-4, "{}", arc.deviation);
    let mut m = Motions::new(model.clone(), Cell::new("tool"), RunOptions::new(6)).unwrap();
    let via = Pose::translation_xyz(0.5 + 0.1 * FRAC_1_SQRT_2, 0.1 - 0.1 * FRAC_1_SQRT_2, 0.6)
        .translation;
    let nearest = report
        .records
        .iter()
        .filter(|r| r.statement == 1)
        .map(|r| (m.tool_pose(&r.reference).translation - via).norm())
        .fold(f64::INFINITY, f64::min);
    assert!(nearest < 1e-4, "{nearest}");
    let quarter = report.records.iter().filter(|r| r.statement == 1).count();
    assert!(quarter > 100, "{quarter} records on the arc");
}

#[test]
fn refusals_name_the_statement_and_the_robot_does_not_move() {
    let model = puma();
    let run = |statements: Vec<Statement>| {
        let mut runner = Runner::new(
            model.clone(),
            mock(&model, &[0.0; 6]),
            cell(),
            RunOptions { servo: Servo::Position, ..RunOptions::new(6) },
        )
        .unwrap();
        let e = runner.run(&Program { statements }).unwrap_err();
        (e, runner.report())
    };
    let (e, report) =
        run(vec![above("box"), Statement::MoveJ { target: Target::Frame("above_place".into()) }]);
    assert!(
        matches!(&e, Error::Statement { index: 1, op: "movej", reason } if reason.contains("no frame \"above_place\"")),
        "{e}"
    );
    assert_eq!(report.ticks, 0, "refused before any tick");
    let (e, _) = run(vec![
        above("place"),
        above("box"),
        Statement::PlanTo { target: Target::Frame("above_box".into()) },
        Statement::MoveJ { target: Target::Frame("above_place".into()) },
    ]);
    assert!(
        matches!(&e, Error::Statement { index: 3, reason, .. } if reason.contains("collides") && reason.contains("pillar")),
        "{e}"
    );
    let (e, _) = run(vec![Statement::Grasp { object: "box".into() }]);
    assert!(e.to_string().contains("statement 0 (grasp): \"box\" is"), "{e}");
    let (e, _) = run(vec![Statement::Release]);
    assert!(e.to_string().contains("holds nothing"), "{e}");
    let (e, _) = run(vec![Statement::SetFrame {
        name: "tool".into(),
        value: FrameValue::Pose { relative_to: "world".into(), pose: Pose::identity() },
    }]);
    assert!(e.to_string().contains("built-in"), "{e}");
    let (e, _) =
        run(vec![Statement::MoveJ { target: Target::Joints(vec![0.0, 0.0, 0.0, 0.0, 0.0, 9.0]) }]);
    assert!(e.to_string().contains("outside its limits"), "{e}");
    let (e, _) = run(vec![Statement::MoveC { via: "G".into(), to: "G".into() }]);
    assert!(matches!(e, Error::Statement { index: 0, op: "movec", .. }), "{e}");
}

#[test]
fn a_tolerance_stop_names_the_joint_and_the_robot_holds() {
    let model = puma();
    let weak = Servo::Effort(JointLaw::PdGravity, JointGains::natural(3.0, 1.0));
    let options = RunOptions { servo: weak, ..RunOptions::new(6) };
    let mut runner = Runner::new(model.clone(), plant(&model, &[0.0; 6]), cell(), options).unwrap();
    let program = Program {
        statements: vec![Statement::MoveJ {
            target: Target::Joints(vec![0.8, 0.3, -0.5, 0.0, 0.4, 0.0]),
        }],
    };
    let e = runner.run(&program).unwrap_err();
    let Error::Tolerance { index: 0, op: "movej", phase: "path", joint, error, tolerance, .. } = &e
    else {
        panic!("{e}")
    };
    assert!(error.abs() > *tolerance && !joint.is_empty(), "{e}");
    // Held: the joints settle where the stop left them (the velocity at the stop decays).
    runner.hold(4.0).unwrap();
    let q = |r: &Runner<DynamicsSystem>| r.manager().hardware().system().configuration().0.to_vec();
    let before = q(&runner);
    runner.hold(1.0).unwrap();
    let after = q(&runner);
    let drift = before.iter().zip(&after).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(drift < 1e-3, "the held arm moved {drift} rad in 1 s");
    // The positive control: the arm was moving when it stopped — it is far from both ends.
    assert!(after[0] > 0.01 && after[0] < 0.79, "{after:?}");
}
