//! Robot programs (the notes' task-level programming: RCCL's position equations and moves in
//! lecture 3, MoveIt's pick and place in lecture 12): a [`Program`] is a sequence of
//! [`Statement`]s on named frames of a work [`Cell`] — joint moves, Cartesian lines, arcs and
//! via paths, planned collision-free motions, grasps, waits and position equations — and a
//! [`Runner`] executes it on any linkwork-control [`System`](linkwork_control::System) (the
//! mock, the forward-dynamics plant, the rapier simulator, a real robot) through a
//! [`ControllerManager`](linkwork_control::ControllerManager).
//!
//! **Two loop rates, as on the PUMA.** The trajectory level runs every
//! [`RunOptions::trajectory_divisor`]-th servo tick (32: 35.7 Hz at the default 1143 Hz) and
//! hands its set point (position, velocity, acceleration) to the servo level, which holds it to
//! second order between updates and runs the joint law ([`Servo`]: computed torque by default,
//! a position servo for systems that take position commands).
//!
//! **A statement is checked before the robot moves.** Its motion is computed whole first: the
//! inverse kinematics of every Cartesian set point (at the trajectory rate, each seeded by the
//! last, a joint jump larger than [`RunOptions::max_joint_step`] refused as a configuration
//! change), the joint limits, and — when the cell has obstacles — a collision check of the
//! reference at the planner's resolution. A statement that cannot be done is refused with an
//! [`Error::Statement`](crate::Error::Statement) naming it, and the robot has not moved.
//!
//! **While it moves, tolerances stop it.** A joint farther than [`RunOptions::path_tolerance`]
//! from the reference, or not within [`RunOptions::goal_tolerance`] of the goal
//! [`RunOptions::goal_time`] after the motion's end, stops the program with
//! [`Error::Tolerance`](crate::Error::Tolerance) (the statement, the joint, the error); the runner then holds the robot
//! where it is ([`Runner::hold`]).
//!
//! **Grasped objects move with the tool.** A system that simulates the cell's objects (rapier)
//! holds the object by a fixed joint ([`System::attach_object`](linkwork_control::System::attach_object));
//! for the others the runner carries the object's pose with the tool.

mod motion;
mod report;
mod runner;
mod sample;
mod support;

use linkwork_control::{JointGains, JointLaw};
use linkwork_geometry::Pose;
use linkwork_trajectory::CartesianLimits;

use crate::robot::Solid;

pub use report::{ObjectReport, ProgramReport, RecordSample, StatementReport};
pub use runner::Runner;
pub use sample::pick_and_place;

/// What a move goes to.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A joint configuration (rad or m, one per moving joint in the model's order).
    Joints(Vec<f64>),
    /// The pose of the tool centre point `X_W,tool` given by a named frame of the cell (or one
    /// a [`Statement::SetFrame`] made).
    Frame(String),
    /// A position equation `lhs = rhs` in named factors with `T6` (the flange in the base,
    /// `X_B,flange`) the one unknown, e.g. `Z·T6·E = B·G`: see [`Cell`] for the names.
    Equation {
        /// The left side's factors, in order.
        lhs: Vec<String>,
        /// The right side's factors, in order.
        rhs: Vec<String>,
    },
}

/// How [`Statement::SetFrame`] defines a frame.
#[derive(Debug, Clone, PartialEq)]
pub enum FrameValue {
    /// `X_W,F = X_W,relative_to · pose`.
    Pose {
        /// A frame of the cell (`world`, `base`, `tool`, `flange`, an object, a named frame).
        relative_to: String,
        /// `X_relative_to,F`.
        pose: Pose,
    },
    /// The one unknown factor of the position equation `lhs = rhs`, which must be the frame's
    /// own name.
    Equation {
        /// The left side's factors, in order.
        lhs: Vec<String>,
        /// The right side's factors, in order.
        rhs: Vec<String>,
    },
}

/// One step of a [`Program`].
#[derive(Debug, Clone, PartialEq)]
pub enum Statement {
    /// A joint-interpolated move (synchronised trapezoids, all joints arriving together) to the
    /// target.
    MoveJ {
        /// Where to.
        target: Target,
    },
    /// A straight line of the tool centre point (position linear, orientation by slerp) to a
    /// frame, timed by the Cartesian limits. With `deviation` (m) the notes' Bounded_Deviation
    /// chooses the knots and the joints interpolate between them; without it the line's inverse
    /// kinematics is solved at every trajectory set point.
    MoveL {
        /// The frame to go to.
        to: String,
        /// ε of Bounded_Deviation (m), if wanted.
        deviation: Option<f64>,
    },
    /// A circular arc of the tool centre point from where it is through `via` to `to` (the
    /// circle through the three points; the orientation turns with the arc).
    MoveC {
        /// A frame on the arc (its position is used).
        via: String,
        /// The frame the arc ends at (its position is used; the orientation is the start's
        /// turned by the arc).
        to: String,
    },
    /// A Cartesian path through via frames without stopping (parabolic blends), to `to`.
    MoveVia {
        /// The frames passed near, in order.
        through: Vec<String>,
        /// The last frame, reached at rest.
        to: String,
        /// The largest distance (m) a via frame may be passed at; `None`: as the limits allow.
        max_deviation: Option<f64>,
    },
    /// A collision-free joint motion to the target: RRT-Connect (shortcut) among the cell's
    /// obstacles, then time-optimal along the blended path.
    PlanTo {
        /// Where to.
        target: Target,
    },
    /// Grasps an object of the cell: it moves with the tool until [`Statement::Release`]. The
    /// object's origin must be within [`RunOptions::grasp_distance`] of the tool centre point.
    Grasp {
        /// The object's name.
        object: String,
    },
    /// Lets go of the object held.
    Release,
    /// Holds the robot still for `seconds`.
    Wait {
        /// How long (s, ≥ 0).
        seconds: f64,
    },
    /// Defines (or redefines) a named frame.
    SetFrame {
        /// The frame's name (not one of the built-in names).
        name: String,
        /// How.
        value: FrameValue,
    },
    /// Stops the program unless the object is within `tolerance` (m) of a frame: what a
    /// program checks it achieved.
    Expect {
        /// The object.
        object: String,
        /// The frame it should be at (its position is compared).
        at: String,
        /// The largest distance (m).
        tolerance: f64,
    },
}

impl Statement {
    /// The statement's name in the program format (`movej`, `movel`, …).
    pub fn op(&self) -> &'static str {
        match self {
            Statement::MoveJ { .. } => "movej",
            Statement::MoveL { .. } => "movel",
            Statement::MoveC { .. } => "movec",
            Statement::MoveVia { .. } => "move_via",
            Statement::PlanTo { .. } => "plan_to",
            Statement::Grasp { .. } => "grasp",
            Statement::Release => "release",
            Statement::Wait { .. } => "wait",
            Statement::SetFrame { .. } => "set_frame",
            Statement::Expect { .. } => "expect",
        }
    }
}

/// A robot program: statements run in order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Program {
    /// The statements.
    pub statements: Vec<Statement>,
}

/// An object of the cell that the robot can grasp: a box.
#[derive(Debug, Clone, PartialEq)]
pub struct CellObject {
    /// Its name.
    pub name: String,
    /// Edge lengths (m) along its frame's axes.
    pub size: [f64; 3],
    /// `X_W,O`: where it starts (its centre).
    pub pose: Pose,
    /// Its mass (kg, > 0).
    pub mass: f64,
}

/// The work cell a program's names refer to. Built-in names: `world` (identity), `base` and
/// `Z` (`X_W,B`, the robot's base), `E` (`X_flange,tool`, the tool centre point on the flange),
/// `T6` (`X_B,flange` now), `flange` (`X_W,flange` now), `tool` (`X_W,tool` now), and each
/// object's name (`X_W,O` now). Every other name is a frame of [`frames`](Self::frames) or one
/// set by [`Statement::SetFrame`].
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// `X_W,B`: the robot's base in the world.
    pub base: Pose,
    /// The model frame (a link) the tool is mounted on: the flange.
    pub flange: String,
    /// `X_flange,tool`: the tool centre point on the flange (the notes' `E`).
    pub tool: Pose,
    /// Named poses (`X_W,F` for frames, or any transform used as a factor of an equation).
    pub frames: Vec<(String, Pose)>,
    /// Obstacles `(name, solid, X_W,S)`: what [`Statement::PlanTo`] avoids and every motion is
    /// checked against.
    pub obstacles: Vec<(String, Solid, Pose)>,
    /// Objects the robot may grasp.
    pub objects: Vec<CellObject>,
}

impl Cell {
    /// A cell with the robot's base at the world origin, the tool at the flange `flange`, no
    /// frames, obstacles or objects.
    pub fn new(flange: &str) -> Self {
        Cell {
            base: Pose::identity(),
            flange: flange.to_owned(),
            tool: Pose::identity(),
            frames: Vec::new(),
            obstacles: Vec::new(),
            objects: Vec::new(),
        }
    }
}

/// The built-in names of a [`Cell`], which frames may not take.
pub const BUILT_IN_FRAMES: [&str; 7] = ["world", "base", "Z", "E", "T6", "flange", "tool"];

/// The joint law of the servo level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Servo {
    /// Position and velocity commands (`joint/position`, `joint/velocity`): for systems with
    /// their own drives (the mock, a position-controlled robot, rapier's joint motors).
    Position,
    /// Effort commands by a joint-space law of linkwork-control with its gains.
    Effort(JointLaw, JointGains),
}

/// How a [`Runner`] runs a program.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// The servo rate (Hz): the controller manager's base rate. Default 1143 (the PUMA's).
    pub servo_rate: f64,
    /// The trajectory level runs every this many servo ticks (≥ 1). Default 32 (35.7 Hz).
    pub trajectory_divisor: u64,
    /// The servo law. Default computed torque, ω_n = 30 rad/s, ζ = 1.
    pub servo: Servo,
    /// Largest `|q̇_j|` of joint moves and planned motions (rad/s or m/s, one per moving joint).
    pub max_velocity: Vec<f64>,
    /// Largest `|q̈_j|` (rad/s² or m/s², one per moving joint).
    pub max_acceleration: Vec<f64>,
    /// Limits of the Cartesian moves.
    pub cartesian: CartesianLimits,
    /// Largest `|q_d(t) − q(t)|` of any joint while a motion runs (rad or m).
    pub path_tolerance: f64,
    /// Largest `|q_goal − q|` of any joint by `goal_time` after a motion's end (rad or m).
    pub goal_tolerance: f64,
    /// Time allowed after a motion's end to come within the goal tolerance (s).
    pub goal_time: f64,
    /// Largest joint change (rad or m) between two consecutive IK set points of a Cartesian
    /// move: a larger one is a configuration change, refused.
    pub max_joint_step: f64,
    /// Largest distance (m) from the tool centre point to an object's origin for a grasp.
    pub grasp_distance: f64,
    /// Seed of the planner (runs are reproducible).
    pub plan_seed: u64,
    /// Wall-clock limit of one planning query (s).
    pub plan_time_limit: f64,
    /// Record a [`RecordSample`] every this many servo ticks (0: none).
    pub record_every: u64,
}

impl RunOptions {
    /// The defaults for a robot with `joints` moving joints: the PUMA's rates, computed torque,
    /// 1 rad/s and 2 rad/s² per joint, 0.25 m/s and 1 m/s² (1 rad/s, 2 rad/s²) at the tool,
    /// path tolerance 0.05, goal tolerance 0.005 within 1 s, joint steps below 0.5, grasps
    /// within 0.1 m, planning seed 0 and 10 s.
    pub fn new(joints: usize) -> Self {
        RunOptions {
            servo_rate: 1143.0,
            trajectory_divisor: 32,
            servo: Servo::Effort(JointLaw::ComputedTorque, JointGains::natural(30.0, 1.0)),
            max_velocity: vec![1.0; joints],
            max_acceleration: vec![2.0; joints],
            cartesian: CartesianLimits {
                linear_velocity: 0.25,
                linear_acceleration: 1.0,
                angular_velocity: 1.0,
                angular_acceleration: 2.0,
                jerk: None,
            },
            path_tolerance: 0.05,
            goal_tolerance: 0.005,
            goal_time: 1.0,
            max_joint_step: 0.5,
            grasp_distance: 0.1,
            plan_seed: 0,
            plan_time_limit: 10.0,
            record_every: 0,
        }
    }
}

#[cfg(test)]
mod tests;
