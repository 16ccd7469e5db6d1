#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

use std::ffi::OsString;
use std::io::Write;

use clap::{Parser, Subcommand};

mod bench_cmd;
mod control_cmd;
mod demo;
mod description_cmd;
mod dynamics_cmd;
mod format;
mod geometry_cmd;
mod input;
mod kinematics_cmd;
mod plan_cmd;
mod plot;
mod run_cmd;
mod scene;
mod sim_cmd;
mod stream;
mod tracking;
mod traj_cmd;
mod view_cmd;
mod walk_cmd;

/// Exit code of a successful run.
pub const EXIT_OK: i32 = 0;
/// Exit code when the command ran but its input was wrong (a value, a file) or it failed.
pub const EXIT_FAILURE: i32 = 1;
/// Exit code when the command line itself is wrong (unknown option, missing argument).
pub const EXIT_USAGE: i32 = 2;

#[derive(Parser, Debug)]
#[command(
    name = "linkwork",
    version,
    about = "Robotics computations: spatial maths, kinematics, dynamics, trajectories and planning",
    long_about = None,
    propagate_version = true
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The guided tour of linkwork, on built-in defaults (lectures 1–8: rotations, transforms,
    /// robot descriptions, forward and inverse kinematics, Jacobians and singularities,
    /// dynamics, trajectories, walking); `--list` its sections, `--section N` one of them.
    Demo(demo::DemoArgs),
    /// Spatial maths: convert between rotation representations, solve transform equations.
    Geometry {
        #[command(subcommand)]
        command: geometry_cmd::GeometryCommand,
    },
    /// A robot's tree, degrees of freedom, masses, limits and frames (URDF, DH table or built-in).
    Info(description_cmd::InfoArgs),
    /// URDF files: validate them, write them from DH tables.
    Urdf {
        #[command(subcommand)]
        command: description_cmd::UrdfCommand,
    },
    /// Forward kinematics: the pose of every frame (or one) and a frame's Jacobian.
    Fk(kinematics_cmd::FkArgs),
    /// Inverse kinematics: joint values that place a frame at a target pose (closed form or
    /// numerical).
    Ik(kinematics_cmd::IkArgs),
    /// Rigid-body dynamics for a batch of states: inverse dynamics (RNEA), forward dynamics
    /// (ABA), the mass matrix, gravity and nonlinear effects, centre of mass and energies.
    Dynamics(dynamics_cmd::DynamicsArgs),
    /// A trajectory from a JSON spec (trapezoid, jerk-limited, polynomials, splines, …): its
    /// duration, maxima and sampled series, optionally plotted as SVG.
    Traj(traj_cmd::TrajArgs),
    /// A joint-space controller (PD, PD + gravity, PID, computed torque) following a trajectory
    /// spec on the robot's forward-dynamics plant, with optional model error, payload, encoders
    /// and delay: tracking errors and torques per joint.
    Control(control_cmd::ControlArgs),
    /// The same controllers on simulated hardware: rapier (contacts, a scene of objects, a
    /// floating base) or the forward-dynamics plant, with injected faults, the watchdog and a
    /// recording of every tick.
    Sim(sim_cmd::SimArgs),
    /// A collision-free path for a point robot among boxes (visibility graph, grid, quadtree,
    /// RRT-Connect): the path, re-checked, its length and the time it took.
    Plan(plan_cmd::PlanArgs),
    /// The 12-DoF biped walks straight ahead: footsteps, ZMP preview control, whole-body IK,
    /// played back (the multibody ZMP) or on rapier's ground (the measured centre of pressure).
    Walk(walk_cmd::WalkArgs),
    /// A robot program (JSON): joint, Cartesian and planned moves, grasps and position
    /// equations on named frames, run through the controller manager on the mock, the
    /// forward-dynamics plant or rapier, with a report per statement.
    Run(run_cmd::RunArgs),
    /// A 3D view of a robot in one self-contained HTML file: its visual geometry, an orbit
    /// camera, frames as axes, a time slider for a trajectory or a recorded run.
    View(view_cmd::ViewArgs),
    /// Time linkwork's computations on this machine.
    Bench {
        #[command(subcommand)]
        command: bench_cmd::BenchCommand,
    },
}

/// Runs the `linkwork` command line `args` (program name first), writing results to `out` and
/// error messages to `err`, and returns the process exit code ([`EXIT_OK`], [`EXIT_FAILURE`] or
/// [`EXIT_USAGE`]). Every error is reported as one line on `err`; nothing panics on user input.
pub fn run<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let args: Vec<OsString> = args.into_iter().map(|a| input::plain_number(a.into())).collect();
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => return report_clap_error(&e, out, err),
    };
    let result = match &cli.command {
        Command::Demo(args) => demo::run(args, out),
        Command::Geometry { command } => geometry_cmd::run(command, out),
        Command::Info(args) => description_cmd::info(args, out),
        Command::Fk(args) => kinematics_cmd::fk(args, out),
        Command::Ik(args) => match kinematics_cmd::ik(args, out) {
            Ok(true) => Ok(()),
            Ok(false) => {
                let _ = writeln!(err, "linkwork: error: a target has no solution (see above)");
                return EXIT_FAILURE;
            }
            Err(e) => Err(e),
        },
        Command::Dynamics(args) => dynamics_cmd::dynamics(args, out),
        Command::Traj(args) => traj_cmd::traj(args, out),
        Command::Control(args) => control_cmd::control(args, out),
        Command::Sim(args) => sim_cmd::sim(args, out),
        Command::Plan(args) => plan_cmd::plan(args, out),
        Command::Walk(args) => walk_cmd::walk(args, out),
        Command::Run(args) => run_cmd::run(args, out),
        Command::View(args) => view_cmd::view(args, out),
        Command::Bench { command } => bench_cmd::run(command, out),
        Command::Urdf { command } => match description_cmd::urdf(command, out) {
            Ok(true) => Ok(()),
            Ok(false) => {
                let _ = writeln!(err, "linkwork: error: the URDF has problems (listed above)");
                return EXIT_FAILURE;
            }
            Err(e) => Err(e),
        },
    };
    match result {
        Ok(()) => EXIT_OK,
        // A closed pipe (`linkwork … | head`) is the reader's choice, not an error.
        Err(e) if is_broken_pipe(&e) => EXIT_OK,
        Err(e) => {
            let mut message = format!("{e:#}").replace('\n', " ");
            if e.chain().any(|c| {
                matches!(
                    c.downcast_ref::<linkwork::description::Error>(),
                    Some(linkwork::description::Error::FileTooLarge { .. })
                )
            }) {
                message.push_str(&format!(
                    "; raise the limit with the environment variable {}=BYTES",
                    input::MAX_INPUT_VAR
                ));
            }
            let _ = writeln!(err, "linkwork: error: {message}");
            EXIT_FAILURE
        }
    }
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Help and version go to `out` with success; a usage error becomes one line on `err`.
fn report_clap_error(e: &clap::Error, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    use clap::error::ErrorKind;
    let text = e.render().to_string();
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        let _ = write!(out, "{text}");
        return EXIT_OK;
    }
    if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
        // clap would print the whole help here; one line with the usage is enough.
        let usage = text
            .lines()
            .find_map(|l| l.trim().strip_prefix("Usage: "))
            .unwrap_or("linkwork <COMMAND>");
        let _ = writeln!(
            err,
            "linkwork: error: a command is missing, usage: {usage} (see 'linkwork --help')"
        );
        return EXIT_USAGE;
    }
    // clap's message spans several lines (message, details, usage, tip): keep the message and
    // its details on one line.
    let message: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:"))
        .filter(|l| {
            !l.is_empty() && !l.starts_with("tip:") && !l.starts_with("For more information")
        })
        .collect();
    let message = message.join(" ");
    let message = message.strip_prefix("error: ").unwrap_or(&message);
    let _ = writeln!(err, "linkwork: error: {message} (see 'linkwork --help')");
    EXIT_USAGE
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_args(args: &[&str]) -> (i32, String, String) {
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let code = run(args.iter().copied(), &mut out, &mut err);
        (code, String::from_utf8(out).unwrap(), String::from_utf8(err).unwrap())
    }

    #[test]
    fn help_and_version_succeed() {
        let (code, out, _) = run_args(&["linkwork", "--help"]);
        assert_eq!(code, EXIT_OK);
        assert!(out.contains("demo") && out.contains("geometry"));
        let (code, out, _) = run_args(&["linkwork", "--version"]);
        assert_eq!(code, EXIT_OK);
        assert!(out.starts_with("linkwork "));
    }

    #[test]
    fn usage_errors_are_one_line_with_exit_code_2() {
        for args in [
            &["linkwork"][..],
            &["linkwork", "geometry"],
            &["linkwork", "frobnicate"],
            &["linkwork", "geometry", "convert"],
            &["linkwork", "geometry", "convert", "--rpy", "1", "2"],
            &["linkwork", "geometry", "convert", "--rpy", "a", "b", "c"],
            &[
                "linkwork",
                "geometry",
                "convert",
                "--rpy",
                "0",
                "0",
                "0",
                "--quaternion",
                "0",
                "0",
                "0",
                "1",
            ],
        ] {
            let (code, out, err) = run_args(args);
            assert_eq!(code, EXIT_USAGE, "{args:?}: {err}");
            assert!(out.is_empty());
            assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
            assert!(err.starts_with("linkwork: error: "), "{err}");
        }
    }
}
