//! `cargo xtask <command>`: linkwork's project automation.
//!
//! | command | what it does |
//! | --- | --- |
//! | `ci` | everything CI checks: fmt, clippy, tests, docs, tidy |
//! | `tidy` | the architecture and hygiene rules of ARCHITECTURE.md |
//! | `bench [CRATE] [-- ARGS]` | the criterion benchmarks of the workspace or of one crate, then a table of medians and of ratios to the side-by-side references |
//! | `bench-compare [kinematics|dynamics|trajectory|sim|planning|kdtree|python] [--rounds N] [-- [--only REGEX] ARGS]` | the outside reference timed before and after linkwork's criterion benchmarks, in the same table of medians and ratios: Pinocchio (C++, compiled against the `pin` wheel of `target/oracle-venv`) for kinematics and dynamics, TOPP-RA and Ruckig (their Python packages) for trajectories; `--only REGEX` runs a subset of the criterion benchmarks |
//! | `fuzz TARGET [--seconds N]` | a cargo-fuzz target of `fuzz/`, seeded from `robots/` |
//! | `oracle [NAME]` | regenerate reference fixtures with Python packages in `target/oracle-venv` |
//! | `rerun` | build and check linkwork-sim's `rerun` feature (CI leaves it out): its clippy, tests and docs, and a `linkwork sim --rerun` file read back by rerun's own `rerun rrd verify` |
//! | `python [--release]` | the Python bindings: a wheel built by maturin (dev profile, or release), installed into `target/python-venv` with Pinocchio, the Robotics Toolbox and Ruckig, and the pytest suite run against them in the same process (skipped, saying so, without python3 ≥ 3.9 or PyPI); `cargo xtask ci` runs it |
//! | `docs-pictures` | regenerate docs/demo.png (the README's picture): the demo's pick-and-place finale in `linkwork view`'s page, screenshot by headless Chromium |
//! | `browser-check` | `linkwork view`'s page in headless Chromium: screenshots at two times and with the robot hidden; the robot is drawn and moves (skipped, saying so, without Chromium) |
#![allow(clippy::print_stdout, clippy::print_stderr)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result, bail};

mod bench_summary;
mod browser;
mod ci;
mod compare;
mod fuzz;
mod oracle;
mod pictures;
mod python;
mod rerun;
mod tidy;

const USAGE: &str = "usage: cargo xtask <command>

commands:
  ci                    fmt check, clippy -D warnings, tests (all features and no default
                        features), doc tests, docs with warnings denied, tidy
  tidy                  check the architecture rules of ARCHITECTURE.md
  bench [--rounds N] [CRATE] [-- ARGS]
                        run the criterion benchmarks (of linkwork-CRATE) N times (default 1)
                        and print medians and ratios to the references; ARGS go to criterion
  bench-compare [kinematics|dynamics|trajectory|sim|planning|kdtree|python] [--rounds N] [-- [--only REGEX] ARGS]
                        time the outside reference before and after linkwork's criterion
                        benchmarks of the suite (default kinematics), N rounds, and print the
                        medians and linkwork/reference ratios: Pinocchio (C++, compiled once
                        into target/compare/ against the pin wheel of target/oracle-venv; needs
                        python3, PyPI and g++) for kinematics and dynamics, TOPP-RA and Ruckig
                        (their Python packages in target/oracle-venv) for trajectory;
                        planning: OMPL's RRTConnect (the ompl wheel) against linkwork's
                        RRT-Connect, per seed (-- --seeds N, default 50); kdtree: kiddo's
                        and the kdtree crate's kd-trees against linkwork-planning's (11 × N
                        rounds; first whether each takes 33 copies of one point); python: one
                        Python call of linkwork's rnea, aba, crba and frame Jacobian against
                        pin.rnea & co. in one process (the release wheel in target/python-venv)
  fuzz TARGET [--seconds N]
                        run a cargo-fuzz target (urdf) for N seconds with robots/ as seeds
  oracle [NAME]         regenerate the reference fixtures NAME (default: all) from scipy,
                        Pinocchio, Ruckig and TOPP-RA, installed into target/oracle-venv (needs
                        python3 and PyPI)
  rerun                 build and check the rerun feature of linkwork-sim, which CI leaves out:
                        clippy, its tests and docs, and a `linkwork sim --rerun` file verified by
                        rerun's own `rerun rrd verify` (rerun-sdk in target/oracle-venv)
  browser-check         open `linkwork view`'s page in headless Chromium, screenshot it at two
                        times and with the robot hidden, and check the robot is drawn and moves
                        (skipped, saying so, without Chromium; `cargo xtask ci` runs it)
  python [--release]    build the Python bindings' wheel with maturin (dev profile, or release),
                        install it into target/python-venv with the references of
                        crates/python/requirements-test.txt (Pinocchio, the Robotics Toolbox,
                        Ruckig) and run the pytest suite (skipped, saying so, without python3
                        >= 3.9 or PyPI; `cargo xtask ci` runs it)
  docs-pictures         regenerate docs/demo.png, the README's picture: the demo's finale in
                        `linkwork view`'s 3D page, screenshot by headless Chromium";

fn main() {
    if let Err(e) = real_main() {
        eprintln!("xtask: error: {e:#}");
        std::process::exit(1);
    }
}

fn real_main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = workspace_root();
    match args.first().map(String::as_str) {
        Some("ci") => ci::run(&root),
        Some("tidy") => {
            let problems = tidy::check(&root)?;
            tidy::report(&problems)
        }
        Some("bench") => bench(&root, &args[1..]),
        Some("bench-compare") => compare::run(&root, &args[1..]),
        Some("oracle") => oracle::run(&root, args.get(1).map(String::as_str)),
        Some("fuzz") => fuzz::run(&root, &args[1..]),
        Some("rerun") => rerun::run(&root),
        Some("browser-check") => browser::run(&root),
        Some("python") => python::run(&root, args.get(1).is_some_and(|a| a == "--release")),
        Some("docs-pictures") => pictures::run(&root),
        Some("help" | "--help" | "-h") | None => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => bail!("unknown command \"{other}\"\n{USAGE}"),
    }
}

/// The workspace root: the parent of this crate's directory.
pub(crate) fn workspace_root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().map(Path::to_path_buf).unwrap_or(manifest)
}

/// The cargo that runs this xtask.
pub(crate) fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned())
}

/// Runs a command in `dir`, echoing it, and fails if it fails.
pub(crate) fn run_command(
    dir: &Path,
    program: &str,
    args: &[&str],
    env: &[(&str, &str)],
) -> Result<()> {
    let shown = Path::new(program).file_name().and_then(|n| n.to_str()).unwrap_or(program);
    println!("$ {shown} {}", args.join(" "));
    let start = Instant::now();
    let mut cmd = Command::new(program);
    cmd.args(args).current_dir(dir);
    for (k, v) in env {
        cmd.env(k, v);
    }
    let status = cmd.status().with_context(|| format!("cannot run {program}"))?;
    if !status.success() {
        bail!("`{program} {}` failed ({status})", args.join(" "));
    }
    println!("  ({:.1} s)", start.elapsed().as_secs_f64());
    Ok(())
}

/// Takes `--rounds N` out of `args`: the number of rounds (1 without the flag) and the other
/// arguments in order.
pub(crate) fn take_rounds(args: &[String]) -> Result<(usize, Vec<&str>)> {
    let mut rounds = 1usize;
    let mut rest: Vec<&str> = Vec::new();
    let mut it = args.iter().map(String::as_str);
    while let Some(a) = it.next() {
        if a == "--rounds" {
            let n = it.next().context("--rounds needs a number")?;
            rounds = n
                .parse()
                .ok()
                .filter(|r| *r > 0)
                .with_context(|| format!("--rounds: \"{n}\" is not a positive number"))?;
        } else {
            rest.push(a);
        }
    }
    Ok((rounds, rest))
}

fn bench(root: &Path, args: &[String]) -> Result<()> {
    // `--rounds N` repeats the whole run N times and reports the median of the per-round medians
    // and of the per-round ratios: on a shared, noisy machine one round can be unlucky.
    let (rounds, rest) = take_rounds(args)?;
    let (krate, rest) = match rest.first() {
        Some(a) if *a != "--" => (Some(*a), &rest[1..]),
        _ => (None, &rest[..]),
    };
    let extra: Vec<&str> = rest.iter().copied().filter(|a| *a != "--").collect();
    let package;
    let mut cargo_args = vec!["bench"];
    match krate {
        Some(k) => {
            package =
                if k.starts_with("linkwork") { k.to_owned() } else { format!("linkwork-{k}") };
            cargo_args.extend(["-p", package.as_str()]);
        }
        None => cargo_args.push("--workspace"),
    }
    // Only the `[[bench]]` targets: the libraries' own test harness does not take criterion flags.
    cargo_args.extend(["--bench", "*"]);
    if !extra.is_empty() {
        cargo_args.push("--");
        cargo_args.extend(extra);
    }
    let mut measured = Vec::new();
    for round in 1..=rounds {
        if rounds > 1 {
            println!("\n==> round {round} of {rounds}");
        }
        let started = std::time::SystemTime::now();
        run_command(root, &cargo(), &cargo_args, &[])?;
        measured.push(bench_summary::collect_since(&root.join("target/criterion"), started)?);
    }
    bench_summary::print(&measured);
    Ok(())
}
