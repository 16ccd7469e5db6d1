//! The sample program: the PUMA 560's pick and place of examples/programs/pick_place.json, as
//! Rust values (the docs' example, the tests and the demo use the same cell and statements).

use linkwork_geometry::{Pose, rotation::rot_x};

use super::{Cell, CellObject, FrameValue, Program, Statement, Target};
use crate::robot::Solid;

/// A pose with the tool's z pointing down (about x by π) at `(x, y, z)` (m).
fn down(x: f64, y: f64, z: f64) -> Pose {
    Pose::new(rot_x(core::f64::consts::PI), [x, y, z].into())
}

fn names(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| (*s).to_owned()).collect()
}

/// The PUMA 560's pick and place, from the zero pose (the arm upright): a 5 cm, 0.5 kg box on a
/// table at (0.5, 0.25) goes onto a shelf at (0.35, −0.5) behind a pillar. `G` is the grasp on
/// the box (the tool's z down onto its top face), `place` where the box's centre should end.
/// The statements: frames above the box and the place, `plan_to` above the box, `movej` to the
/// position equation `Z·T6·E = box·G`, `grasp`, `movel` up (Bounded_Deviation, 1 mm),
/// `plan_to` above the place with the box, `movel` down onto `place · G`, `release`, `wait`
/// 0.5 s, `movel` up, `expect` the box within 5 mm of `place`, `movej` home.
pub fn pick_and_place() -> (Cell, Program) {
    let mut cell = Cell::new("tool");
    cell.objects.push(CellObject {
        name: "box".into(),
        size: [0.05; 3],
        pose: Pose::translation_xyz(0.5, 0.25, 0.345),
        mass: 0.5,
    });
    let solid = |size: [f64; 3]| Solid::Box { size };
    cell.obstacles = vec![
        ("table".into(), solid([0.4, 0.4, 0.04]), Pose::translation_xyz(0.5, 0.25, 0.3)),
        ("shelf".into(), solid([0.3, 0.3, 0.02]), Pose::translation_xyz(0.35, -0.5, 0.5)),
        ("pillar".into(), solid([0.08, 0.08, 0.8]), Pose::translation_xyz(0.58, -0.12, 0.4)),
    ];
    cell.frames = vec![
        ("G".into(), down(0.0, 0.0, 0.025)),
        ("place".into(), Pose::translation_xyz(0.35, -0.5, 0.536)),
    ];
    let above = |of: &str| Statement::SetFrame {
        name: format!("above_{of}"),
        value: FrameValue::Pose { relative_to: of.into(), pose: down(0.0, 0.0, 0.15) },
    };
    let program = Program {
        statements: vec![
            above("box"),
            Statement::PlanTo { target: Target::Frame("above_box".into()) },
            Statement::MoveJ {
                target: Target::Equation {
                    lhs: names(&["Z", "T6", "E"]),
                    rhs: names(&["box", "G"]),
                },
            },
            Statement::Grasp { object: "box".into() },
            Statement::MoveL { to: "above_box".into(), deviation: Some(1e-3) },
            above("place"),
            Statement::PlanTo { target: Target::Frame("above_place".into()) },
            Statement::SetFrame {
                name: "place_tool".into(),
                value: FrameValue::Equation {
                    lhs: names(&["place_tool"]),
                    rhs: names(&["place", "G"]),
                },
            },
            Statement::MoveL { to: "place_tool".into(), deviation: None },
            Statement::Release,
            Statement::Wait { seconds: 0.5 },
            Statement::MoveL { to: "above_place".into(), deviation: None },
            Statement::Expect { object: "box".into(), at: "place".into(), tolerance: 0.005 },
            Statement::MoveJ { target: Target::Joints(vec![0.0; 6]) },
        ],
    };
    (cell, program)
}
