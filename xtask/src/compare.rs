//! `cargo xtask bench-compare [kinematics|dynamics|trajectory|sim] [--rounds N] [-- ARGS]`: times
//! the outside reference — Pinocchio (C++) for kinematics and dynamics, TOPP-RA and Ruckig (their
//! Python packages, `xtask/compare/trajectory_timer.py`) for trajectories, MuJoCo
//! (`xtask/compare/mujoco_timer.py`) for the simulator — next to linkwork's
//! criterion benchmarks in the same run and prints the ratio table of `cargo xtask bench`.
//! `planning` is a suite of its own ([`planning`]): OMPL's RRTConnect and linkwork's RRT-Connect,
//! each solve timed alone over seeds.
//!
//! Pinocchio comes from the `pin` wheel in `target/oracle-venv` (the environment of
//! `cargo xtask oracle`), completed with the headers of `xtask/compare/requirements.txt`.
//! `xtask/compare/pinocchio_<suite>.cpp` is compiled against it once into `target/compare/`
//! and prints `<suite>/<call>/<robot>/pinocchio <median ns>`, which `bench_summary` takes as
//! the reference of criterion's `<suite>/<call>/<robot>`. The kinematics timer reads the URDF
//! files with Pinocchio's parser library; the dynamics timer uses Pinocchio's headers only and
//! reads text archives that `xtask/compare/dynamics_models.py` writes from the same URDFs. Each round runs the C++ timer, then
//! criterion, then the C++ timer again, and takes the mean of the two C++ medians (the median of
//! two), so that a slow phase of a shared machine during the criterion run shows up on both sides
//! rather than on one. Needs `python3`, PyPI (the first time) and `g++`; `cargo xtask ci` never
//! runs it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::SystemTime;

use anyhow::{Context, Result, bail};
use serde_json::Value;

use crate::bench_summary;
use crate::{cargo, oracle, run_command};

mod planning;

/// The headers the wheels lack, installed on top of the oracle's packages.
const REQUIREMENTS: &str = "xtask/compare/requirements.txt";
/// The robots, tool frames and configurations both sides of the kinematics suite time.
const CONFIGURATIONS: &str = "crates/kinematics/benches/configurations.json";
/// The robots and states of the dynamics suite.
const DYNAMICS_INPUTS: &str = "crates/dynamics/benches/inputs.json";

/// What times the outside reference of a suite.
enum Timer {
    /// `xtask/compare/pinocchio_<suite>.cpp`, compiled against the `pin` wheel; `links_parsers`:
    /// whether it links Pinocchio's URDF parser library (and so must keep the Eigen layout of the
    /// prebuilt libraries).
    Pinocchio { links_parsers: bool },
    /// A Python script under `xtask/compare/`, run by the oracle environment's Python (TOPP-RA
    /// and Ruckig are timed through their Python packages).
    Python { script: &'static str },
}

/// One suite: the outside timer, the criterion benchmarks it faces, and its runs.
struct Suite {
    /// `kinematics`, `dynamics` or `trajectory`.
    name: &'static str,
    timer: Timer,
    package: &'static str,
    bench: &'static str,
    /// The criterion benchmarks that have a Pinocchio counterpart.
    filter: &'static str,
    /// One timer run per robot: its name and the timer's arguments.
    runs: Vec<(String, Vec<String>)>,
}

impl Suite {
    fn kinematics(root: &Path) -> Result<Suite> {
        let runs = configurations(root)?
            .into_iter()
            .map(|r| {
                let mut args =
                    vec![r.name.clone(), r.urdf.to_string_lossy().into_owned(), r.frame.clone()];
                args.extend(r.q.iter().map(|v| format!("{v:?}")));
                (r.name, args)
            })
            .collect();
        Ok(Suite {
            name: "kinematics",
            timer: Timer::Pinocchio { links_parsers: true },
            package: "linkwork-kinematics",
            bench: "kinematics",
            // The IK benchmarks of the same target have no counterpart and would only lengthen
            // the run.
            filter: "^kinematics/(fk|fk_frames|joint_jacobians|frame_jacobian)/",
            runs,
        })
    }

    fn dynamics(root: &Path, python: &Path) -> Result<Suite> {
        let dir = root.join("target/compare/dynamics");
        let script = root.join("xtask/compare/dynamics_models.py");
        run_command(
            root,
            &python.to_string_lossy(),
            &[&script.to_string_lossy(), &root.to_string_lossy(), &dir.to_string_lossy()],
            &[],
        )?;
        let path = root.join(DYNAMICS_INPUTS);
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let value: Value = serde_json::from_str(&text)
            .with_context(|| format!("{} is not JSON", path.display()))?;
        let robots = value["robots"]
            .as_object()
            .with_context(|| format!("{}: no \"robots\" object", path.display()))?;
        let runs = robots
            .keys()
            .map(|name| {
                let file = |ext: &str| {
                    dir.join(format!("{name}.{ext}.txt")).to_string_lossy().into_owned()
                };
                (name.clone(), vec![name.clone(), file("model"), file("states")])
            })
            .collect();
        Ok(Suite {
            name: "dynamics",
            timer: Timer::Pinocchio { links_parsers: false },
            package: "linkwork-dynamics",
            bench: "dynamics",
            filter: "^dynamics/(rnea|nle|gravity|crba|aba|minv|fk|rnea_derivatives|aba_derivatives|gravity_derivatives|frame_derivatives|centroidal_derivatives|batch/(rnea|aba|crba|fk)/(ur5|panda7|talos_ff))/",
            runs,
        })
    }

    /// TOPP-RA and Ruckig on the fixtures the trajectory benchmarks read.
    fn trajectory(root: &Path) -> Suite {
        Suite {
            name: "trajectory",
            timer: Timer::Python { script: "trajectory_timer.py" },
            package: "linkwork-trajectory",
            bench: "trajectory",
            filter: "^trajectory/(time_optimal|time_optimal_torque|jerk_limited)/",
            runs: vec![("fixtures".to_owned(), vec![root.to_string_lossy().into_owned()])],
        }
    }

    /// MuJoCo on the Panda arm the simulator benchmarks step.
    fn sim(root: &Path) -> Suite {
        Suite {
            name: "sim",
            timer: Timer::Python { script: "mujoco_timer.py" },
            package: "linkwork-sim",
            bench: "sim",
            filter: "^sim/step/",
            runs: vec![("panda".to_owned(), vec![root.to_string_lossy().into_owned()])],
        }
    }

    /// Who the reference is, for the table's footnote.
    fn reference(&self, root: &Path, python: &Path) -> String {
        match self.timer {
            Timer::Pinocchio { .. } => format!("Pinocchio {}", pinocchio_version(root)),
            Timer::Python { script } => {
                let version = |package: &str| {
                    Command::new(python)
                        .args(["-c", &format!("from importlib.metadata import version; print(version('{package}'))")])
                        .output()
                        .ok()
                        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
                        .filter(|v| !v.is_empty())
                        .unwrap_or_else(|| "(version unknown)".to_owned())
                };
                if script == "mujoco_timer.py" {
                    return format!("MuJoCo {} (mj_step, C loop)", version("mujoco"));
                }
                format!(
                    "toppra {} and ruckig {} through their Python packages",
                    version("toppra"),
                    version("ruckig")
                )
            }
        }
    }
}

/// How to start a suite's timer: the program and its first arguments.
struct TimerCommand {
    program: PathBuf,
    args: Vec<String>,
}

pub(crate) fn run(root: &Path, args: &[String]) -> Result<()> {
    let (rounds, rest) = crate::take_rounds(args)?;
    let (name, extra) = match rest.first() {
        Some(a) if *a != "--" => (*a, &rest[1..]),
        _ => ("kinematics", &rest[..]),
    };
    let mut extra: Vec<&str> = extra.iter().copied().filter(|a| *a != "--").collect();
    // `--only REGEX`: a subset of the suite's criterion benchmarks (the timer still times all).
    let only = match extra.iter().position(|a| *a == "--only") {
        Some(i) if i + 1 < extra.len() => {
            let regex = extra[i + 1];
            extra.drain(i..i + 2);
            Some(regex)
        }
        Some(_) => bail!("bench-compare: --only needs a regular expression"),
        None => None,
    };
    if name == "planning" {
        // Per-seed solves on both sides, not criterion: a suite of its own.
        return planning::run(root, rounds, &extra);
    }
    if name == "python" {
        // Python calls timed in one Python process: a suite of its own.
        return crate::python::bench_compare(root, rounds);
    }
    if name == "kdtree" {
        // kiddo and kdtree in a package of their own (not dependencies of the workspace).
        println!("load before: {}", load_average());
        let rounds = (rounds.max(1) * 11).to_string();
        let manifest = root.join("xtask/compare/kdtree/Cargo.toml");
        let manifest = manifest.to_string_lossy().into_owned();
        let target = root.join("target/compare/kdtree").to_string_lossy().into_owned();
        let args =
            ["run", "-q", "--release", "--manifest-path", &manifest, "--target-dir", &target, "--"];
        let mut args = args.to_vec();
        args.push(&rounds);
        crate::run_command(root, &crate::cargo(), &args, &[])?;
        println!("load after: {}", load_average());
        return Ok(());
    }

    println!("load before: {}", load_average());
    let python = oracle::python_with(root, &[oracle::ORACLE_REQUIREMENTS, REQUIREMENTS])?;
    let suite = match name {
        "kinematics" => Suite::kinematics(root)?,
        "dynamics" => Suite::dynamics(root, &python)?,
        "trajectory" => Suite::trajectory(root),
        "sim" => Suite::sim(root),
        other => bail!(
            "bench-compare: unknown suite \"{other}\"; known: kinematics, dynamics, trajectory, sim, planning, kdtree"
        ),
    };
    let timer = match suite.timer {
        Timer::Pinocchio { links_parsers } => TimerCommand {
            program: build_timer(root, suite.name, links_parsers)?,
            args: Vec::new(),
        },
        Timer::Python { script } => TimerCommand {
            program: python.clone(),
            args: vec![root.join("xtask/compare").join(script).to_string_lossy().into_owned()],
        },
    };
    // Compile the criterion target before the first round, so that no round's Pinocchio run sits
    // next to a compiler on the same two cores.
    let mut bench_args = vec!["bench", "-p", suite.package, "--bench", suite.bench, "--no-run"];
    run_command(root, &cargo(), &bench_args, &[])?;
    bench_args.pop();
    bench_args.extend(["--", only.unwrap_or(suite.filter)]);
    bench_args.extend(extra);

    let mut measured = Vec::new();
    for round in 1..=rounds {
        if rounds > 1 {
            println!("\n==> round {round} of {rounds}");
        }
        let before = time_reference(root, &timer, &suite)?;
        let started = SystemTime::now();
        run_command(root, &cargo(), &bench_args, &[])?;
        let mut merged = bench_summary::collect_since(&root.join("target/criterion"), started)?;
        let after = time_reference(root, &timer, &suite)?;
        for (id, first) in &before {
            let second = after
                .get(id)
                .with_context(|| format!("the second reference run did not report {id}"))?;
            merged.insert(id.clone(), 0.5 * (first + second));
        }
        measured.push(merged);
    }
    bench_summary::print(&measured);
    println!(
        "(reference = {}, the mean of its medians before and after criterion)",
        suite.reference(root, &python)
    );
    println!("load after: {}", load_average());
    Ok(())
}

/// One robot of `configurations.json`.
struct Robot {
    name: String,
    urdf: PathBuf,
    frame: String,
    q: Vec<f64>,
}

/// The robots of `configurations.json`, the file the criterion benchmark embeds.
fn configurations(root: &Path) -> Result<Vec<Robot>> {
    let path = root.join(CONFIGURATIONS);
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let value: Value =
        serde_json::from_str(&text).with_context(|| format!("{} is not JSON", path.display()))?;
    let object = value.as_object().with_context(|| format!("{}: not an object", path.display()))?;
    let mut robots = Vec::new();
    for (name, c) in object {
        let field = |key: &str| {
            c[key]
                .as_str()
                .with_context(|| format!("{}: {name}.{key} is not a string", path.display()))
        };
        let q = c["q"]
            .as_array()
            .with_context(|| format!("{}: {name}.q is not an array", path.display()))?
            .iter()
            .map(|v| {
                v.as_f64()
                    .with_context(|| format!("{}: {name}.q: {v} is not a number", path.display()))
            })
            .collect::<Result<Vec<f64>>>()?;
        robots.push(Robot {
            name: name.clone(),
            urdf: root.join(field("urdf")?),
            frame: field("frame")?.to_owned(),
            q,
        });
    }
    Ok(robots)
}

/// The `cmeel.prefix` directory of the virtual environment: where the cmeel wheels (Pinocchio,
/// Boost, urdfdom, Eigen) put their headers and libraries.
fn cmeel_prefix(root: &Path) -> Result<PathBuf> {
    let lib = oracle::venv_dir(root).join("lib");
    let entries =
        std::fs::read_dir(&lib).with_context(|| format!("cannot list {}", lib.display()))?;
    for entry in entries {
        let dir = entry?.path().join("site-packages/cmeel.prefix");
        if dir.is_dir() {
            return Ok(dir);
        }
    }
    bail!("no site-packages/cmeel.prefix under {}: is the `pin` wheel installed?", lib.display())
}

/// The compiler command line for `source` → `output` against the headers and libraries under
/// `prefix`.
fn compile_args(prefix: &Path, source: &Path, output: &Path, links_parsers: bool) -> Vec<String> {
    let include = prefix.join("include");
    let lib = prefix.join("lib");
    let mut args: Vec<String> = ["-O3", "-march=native", "-DNDEBUG", "-std=c++17"]
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
    if links_parsers {
        // The libraries of the wheels are built for baseline x86-64, where Eigen allocates with
        // plain malloc and aligns to 16 bytes. With -march=native (AVX, AVX-512) Eigen would
        // align to 32 or 64 bytes with its own allocator, and a model filled in by
        // libpinocchio_parsers would then be freed with the wrong one (a crash in ~Model). These
        // two keep Eigen's memory layout that of the libraries while the algorithms still use the
        // wider instructions. A timer that links no Pinocchio library does without them.
        args.push("-DEIGEN_MAX_ALIGN_BYTES=16".to_owned());
        args.push("-DEIGEN_MALLOC_ALREADY_ALIGNED=1".to_owned());
    }
    args.extend(
        [
            // The interface definitions of pinocchio::pinocchio_headers and pinocchio_parsers in
            // lib/cmake/pinocchio/pinocchioTargets.cmake: they size the variant of joint types, so
            // they must match what the libraries were compiled with.
            "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
            "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
            "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
            "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",
            "-DPINOCCHIO_WITH_URDFDOM",
            "-DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3",
            "-DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0",
            "-DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0",
        ]
        .iter()
        .map(|s| (*s).to_owned()),
    );
    // PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION is left out on purpose: the timed algorithms are
    // then instantiated from the headers in this program, with its flags, as in Pinocchio's own
    // benchmarks, instead of being called in the generic build inside libpinocchio_default.
    for dir in ["", "eigen3", "urdfdom_headers", "urdfdom"] {
        args.push("-isystem".to_owned());
        args.push(include.join(dir).to_string_lossy().into_owned());
    }
    args.push(source.to_string_lossy().into_owned());
    args.push("-o".to_owned());
    args.push(output.to_string_lossy().into_owned());
    args.push(format!("-L{}", lib.display()));
    // The rpath lets the program find the wheel's libraries without LD_LIBRARY_PATH.
    args.push(format!("-Wl,-rpath,{}", lib.display()));
    let libs: &[&str] = if links_parsers {
        &["-lpinocchio_parsers", "-lpinocchio_default", "-lurdfdom_model"]
    } else {
        // Text archives go through Boost.Serialization.
        &["-lboost_serialization"]
    };
    args.extend(libs.iter().map(|l| (*l).to_owned()));
    args
}

/// Installs what the timer needs and compiles it, unless the program in `target/compare/` is newer
/// than its source and was compiled with the same command line.
fn build_timer(root: &Path, suite: &str, links_parsers: bool) -> Result<PathBuf> {
    let prefix = cmeel_prefix(root)?;
    let program = format!("pinocchio_{suite}");
    let source = root.join(format!("xtask/compare/{program}.cpp"));
    let dir = root.join("target/compare");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let output = dir.join(&program);
    let stamp = dir.join(format!("{program}.cmd"));
    let compiler = std::env::var("CXX").unwrap_or_else(|_| "g++".to_owned());
    let args = compile_args(&prefix, &source, &output, links_parsers);
    let command = format!("{compiler} {}", args.join(" "));
    let header = root.join("xtask/compare/timer.hpp");
    if is_up_to_date(&output, &source, &stamp, &command)
        && is_up_to_date(&output, &header, &stamp, &command)
    {
        return Ok(output);
    }
    println!("$ {command}");
    println!("  (compiling Pinocchio's templates takes about a minute and 2.5 GB of memory)");
    let start = std::time::Instant::now();
    let out = Command::new(&compiler)
        .args(&args)
        .current_dir(root)
        .output()
        .with_context(|| format!("cannot run {compiler}"))?;
    let diagnostics = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        // Template errors run to thousands of lines; the first ones name the cause.
        let head: Vec<&str> =
            diagnostics.lines().filter(|l| l.contains("error")).take(20).collect();
        bail!("compiling {} failed ({}):\n{}", source.display(), out.status, head.join("\n"));
    }
    // Eigen's AVX-512 code makes GCC 12 warn about reads past small fixed-size matrices on paths
    // that are never taken; the count is enough to notice if something new appears.
    let warnings = diagnostics.lines().filter(|l| l.contains("warning:")).count();
    println!(
        "  ({:.1} s, {warnings} compiler warning(s) from the library headers not shown)",
        start.elapsed().as_secs_f64()
    );
    std::fs::write(&stamp, &command)
        .with_context(|| format!("cannot write {}", stamp.display()))?;
    Ok(output)
}

/// Whether `output` is newer than `source` and `stamp` records `command` as what built it: a new
/// flag or a new venv path must rebuild as surely as an edit of the source.
fn is_up_to_date(output: &Path, source: &Path, stamp: &Path, command: &str) -> bool {
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let newer = match (modified(output), modified(source)) {
        (Some(built), Some(edited)) => built >= edited,
        _ => false,
    };
    newer && std::fs::read_to_string(stamp).is_ok_and(|s| s == command)
}

/// Runs the timer on every robot of the suite and returns its medians by benchmark id.
fn time_reference(
    root: &Path,
    timer: &TimerCommand,
    suite: &Suite,
) -> Result<BTreeMap<String, f64>> {
    let mut medians = BTreeMap::new();
    let program = &timer.program;
    let shown = std::iter::once(
        program.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
    )
    .chain(timer.args.iter().map(|a| {
        Path::new(a).file_name().map_or_else(|| a.clone(), |n| n.to_string_lossy().into_owned())
    }))
    .collect::<Vec<_>>()
    .join(" ");
    for (robot, args) in &suite.runs {
        println!("$ {shown} {}", args.join(" "));
        // The timer's standard error (what it computed, for a reader to compare) goes straight
        // to the terminal; its standard output is the measurement.
        let out = Command::new(program)
            .args(&timer.args)
            .args(args)
            .current_dir(root)
            .stderr(Stdio::inherit())
            .output()
            .with_context(|| format!("cannot run {shown}"))?;
        if !out.status.success() {
            bail!("{shown} failed on {robot} ({})", out.status);
        }
        let text = String::from_utf8_lossy(&out.stdout);
        let found = parse_timer_output(&text).with_context(|| format!("{shown} on {robot}"))?;
        for (id, ns) in &found {
            println!("  {id:<50} {ns:>11.2} ns");
        }
        medians.extend(found);
    }
    Ok(medians)
}

/// Reads the timer's `id median_ns` lines.
fn parse_timer_output(text: &str) -> Result<Vec<(String, f64)>> {
    let mut found = Vec::new();
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let mut parts = line.split_whitespace();
        let (Some(id), Some(value), None) = (parts.next(), parts.next(), parts.next()) else {
            bail!("unexpected output line \"{line}\"");
        };
        let ns: f64 = value
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite() && *v > 0.0)
            .with_context(|| format!("\"{value}\" is not a positive time in \"{line}\""))?;
        found.push((id.to_owned(), ns));
    }
    if found.is_empty() {
        bail!("no measurement printed");
    }
    Ok(found)
}

/// `/proc/loadavg` as it is, for the record of what else the machine was doing.
pub(crate) fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map_or_else(|e| format!("unavailable ({e})"), |s| s.trim().to_owned())
}

/// The version of the `pin` wheel, as its metadata directory names it.
fn pinocchio_version(root: &Path) -> String {
    let site = cmeel_prefix(root).ok().and_then(|p| p.parent().map(Path::to_path_buf));
    let name = site.and_then(|s| {
        std::fs::read_dir(s)
            .ok()?
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .find(|n| n.starts_with("pin-") && n.ends_with(".dist-info"))
    });
    name.map_or_else(
        || "(version unknown)".to_owned(),
        |n| n.trim_start_matches("pin-").trim_end_matches(".dist-info").to_owned(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timer_output_is_read_and_checked() {
        let found = parse_timer_output(
            "kinematics/fk/ur5/pinocchio 101.5\n\nkinematics/fk_frames/ur5/pinocchio 2e2\n",
        )
        .unwrap();
        assert_eq!(
            found,
            vec![
                ("kinematics/fk/ur5/pinocchio".to_owned(), 101.5),
                ("kinematics/fk_frames/ur5/pinocchio".to_owned(), 200.0)
            ]
        );
        assert!(parse_timer_output("").is_err());
        assert!(parse_timer_output("kinematics/fk/ur5/pinocchio nan").is_err());
        assert!(parse_timer_output("kinematics/fk/ur5/pinocchio 1 2").is_err());
        assert!(parse_timer_output("kinematics/fk/ur5/pinocchio -3").is_err());
    }

    #[test]
    fn the_timer_is_rebuilt_after_an_edit_or_a_new_command_line() {
        let dir = std::env::temp_dir().join(format!("linkwork-compare-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (source, output, stamp) = (dir.join("t.cpp"), dir.join("t"), dir.join("t.cmd"));
        std::fs::write(&source, "int main() {}").unwrap();
        assert!(!is_up_to_date(&output, &source, &stamp, "g++ t.cpp"), "nothing built yet");
        std::fs::write(&output, "").unwrap();
        std::fs::write(&stamp, "g++ t.cpp").unwrap();
        assert!(is_up_to_date(&output, &source, &stamp, "g++ t.cpp"));
        assert!(!is_up_to_date(&output, &source, &stamp, "g++ -O3 t.cpp"), "new flags");
        let later = SystemTime::now() + std::time::Duration::from_secs(60);
        std::fs::File::options().write(true).open(&source).unwrap().set_modified(later).unwrap();
        assert!(!is_up_to_date(&output, &source, &stamp, "g++ t.cpp"), "edited source");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_dynamics_inputs_name_existing_robots() {
        let root = crate::workspace_root();
        let text = std::fs::read_to_string(root.join(DYNAMICS_INPUTS)).unwrap();
        let value: Value = serde_json::from_str(&text).unwrap();
        let robots = value["robots"].as_object().unwrap();
        assert!(robots.len() >= 5);
        for (name, r) in robots {
            assert!(root.join(r["file"].as_str().unwrap()).is_file(), "{name}");
            assert_eq!(r["states"].as_array().unwrap().len(), 16, "{name}");
        }
    }

    #[test]
    fn the_configurations_name_existing_robots() {
        let root = crate::workspace_root();
        let robots = configurations(&root).unwrap();
        assert!(!robots.is_empty());
        for r in &robots {
            assert!(r.urdf.is_file(), "{}: {} is missing", r.name, r.urdf.display());
            assert!(!r.q.is_empty());
        }
    }

    #[test]
    fn the_compile_line_keeps_eigen_layout_of_the_libraries() {
        let args = compile_args(Path::new("/p"), Path::new("a.cpp"), Path::new("a"), true);
        assert!(args.iter().any(|a| a == "-DEIGEN_MAX_ALIGN_BYTES=16"));
        assert!(args.iter().any(|a| a == "-Wl,-rpath,/p/lib"));
        assert!(args.iter().any(|a| a == "-lpinocchio_parsers"));
        assert!(!args.iter().any(|a| a.contains("PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION")));
        // Headers only: no parser library, so no layout constraint either.
        let args = compile_args(Path::new("/p"), Path::new("a.cpp"), Path::new("a"), false);
        assert!(!args.iter().any(|a| a.contains("EIGEN_MAX_ALIGN") || a.contains("pinocchio_")));
        assert!(args.iter().any(|a| a == "-lboost_serialization"));
    }
}
