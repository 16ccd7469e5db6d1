//! `cargo xtask python`: the Python bindings built into a wheel, installed into
//! `target/python-venv` with the references they are tested against (Pinocchio, the Robotics
//! Toolbox, Ruckig — pinned in crates/python/requirements-test.txt), and their pytest suite run.
//! `cargo xtask ci` runs it; without python3 (≥ 3.9), or when pip cannot install the test
//! requirements (no PyPI), it says so and is skipped.
//!
//! `cargo xtask python` builds the wheel with maturin (the package's own build backend, as `pip
//! install ./crates/python` does), in the dev profile or with `--release` (for timing, as `cargo
//! xtask bench-compare python` does). CI instead packs the extension that its own workspace build
//! compiled (xtask/python/dev_wheel.py): maturin's `-p linkwork-python` build would compile the
//! dependency tree a second time with other features (2.3 minutes of a clean run).

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::run_command;

/// The test requirements, relative to the workspace root.
const REQUIREMENTS: &str = "crates/python/requirements-test.txt";

/// Where the test environment lives.
pub(crate) fn venv_dir(root: &Path) -> PathBuf {
    root.join("target/python-venv")
}

/// A python3 of at least 3.9, or why there is none.
fn system_python() -> std::result::Result<String, String> {
    let out = Command::new("python3")
        .args(["-c", "import sys; print(sys.version_info >= (3, 9), sys.version.split()[0])"])
        .output()
        .map_err(|e| format!("no python3 on PATH ({e})"))?;
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    match text.split_whitespace().collect::<Vec<_>>().as_slice() {
        ["True", _] => Ok("python3".to_owned()),
        [_, version] => Err(format!("python3 is {version}; the bindings need 3.9 or newer")),
        _ => Err(format!("python3 did not report its version: {}", text.trim())),
    }
}

/// The venv's Python with the test requirements installed, or why it cannot be made. pip runs
/// only when the requirements changed since the last install (a stamp in the venv).
fn test_python(root: &Path) -> std::result::Result<PathBuf, String> {
    let system = system_python()?;
    let venv = venv_dir(root);
    let python = venv.join("bin/python");
    if !python.is_file() {
        let status = Command::new(&system)
            .args(["-m", "venv", &venv.to_string_lossy()])
            .status()
            .map_err(|e| format!("cannot run {system} -m venv: {e}"))?;
        if !status.success() {
            return Err(format!("{system} -m venv failed (is the venv module installed?)"));
        }
    }
    let requirements = std::fs::read_to_string(root.join(REQUIREMENTS))
        .map_err(|e| format!("{REQUIREMENTS}: {e}"))?;
    let stamp = venv.join("linkwork-requirements.txt");
    if std::fs::read_to_string(&stamp).ok().as_deref() != Some(requirements.as_str()) {
        println!("installing {REQUIREMENTS} into {}", venv.display());
        let status = Command::new(&python)
            .args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-r"])
            .arg(root.join(REQUIREMENTS))
            .status()
            .map_err(|e| format!("cannot run pip: {e}"))?;
        if !status.success() {
            return Err(format!("pip could not install {REQUIREMENTS} (is PyPI reachable?)"));
        }
        std::fs::write(&stamp, &requirements).map_err(|e| format!("{}: {e}", stamp.display()))?;
    }
    Ok(python)
}

/// Removes the wheels of earlier builds from `out_dir` (the newest is looked up by listing it).
fn clear(out_dir: &Path) -> Result<()> {
    match std::fs::remove_dir_all(out_dir) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(e.into()),
        _ => Ok(()),
    }
}

/// Builds the wheel with maturin (dev profile, or release) into target/wheels and installs it
/// into the venv of `python`, replacing an earlier one.
pub(crate) fn install_wheel(root: &Path, python: &Path, release: bool) -> Result<()> {
    let out_dir = root.join("target/wheels");
    clear(&out_dir)?;
    let maturin = python.parent().context("the venv's bin directory")?.join("maturin");
    let manifest = root.join("crates/python/Cargo.toml");
    let mut args = vec![
        "build".to_owned(),
        "--manifest-path".to_owned(),
        manifest.to_string_lossy().into_owned(),
        "--out".to_owned(),
        out_dir.to_string_lossy().into_owned(),
        "--interpreter".to_owned(),
        python.to_string_lossy().into_owned(),
    ];
    if release {
        args.push("--release".to_owned());
    } else {
        args.extend(["--profile".to_owned(), "dev".to_owned()]);
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    run_command(root, &maturin.to_string_lossy(), &args, &[])?;
    let wheel = std::fs::read_dir(&out_dir)?
        .flatten()
        .map(|e| e.path())
        .find(|p| p.extension().is_some_and(|e| e == "whl"))
        .context("maturin wrote no wheel")?;
    pip_install(root, python, &wheel)
}

/// Installs `wheel` into the venv of `python` without its dependencies (they are installed).
fn pip_install(root: &Path, python: &Path, wheel: &Path) -> Result<()> {
    run_command(
        root,
        &python.to_string_lossy(),
        &[
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
            "--force-reinstall",
            "--no-deps",
            &wheel.to_string_lossy(),
        ],
        &[],
    )
}

/// The test environment, or `None` (saying why) when it cannot be made here.
pub(crate) fn environment(root: &Path) -> Option<PathBuf> {
    match test_python(root) {
        Ok(python) => Some(python),
        Err(reason) => {
            println!("skipped: {reason}");
            None
        }
    }
}

/// `cargo xtask python`: the maturin wheel, install, pytest.
pub(crate) fn run(root: &Path, release: bool) -> Result<()> {
    let Some(python) = environment(root) else { return Ok(()) };
    install_wheel(root, &python, release)?;
    pytest(root, &python)
}

/// The CI step: the extension `cargo build --workspace --lib --tests` made
/// (target/debug/lib_linkwork.so) packed into a wheel by xtask/python/dev_wheel.py, installed,
/// and pytest.
pub(crate) fn run_ci(root: &Path) -> Result<()> {
    let Some(python) = environment(root) else { return Ok(()) };
    let extension = root.join("target/debug/lib_linkwork.so");
    if !extension.is_file() {
        bail!("{} is missing: the build before this step makes it", extension.display());
    }
    let out_dir = root.join("target/wheels");
    clear(&out_dir)?;
    let script = root.join("xtask/python/dev_wheel.py");
    let out = Command::new(&python)
        .arg(&script)
        .arg(root)
        .arg(&extension)
        .arg(&out_dir)
        .output()
        .context("cannot run dev_wheel.py")?;
    if !out.status.success() {
        bail!("dev_wheel.py failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let wheel = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    println!("wheel: {}", wheel.display());
    pip_install(root, &python, &wheel)?;
    pytest(root, &python)
}

fn pytest(root: &Path, python: &Path) -> Result<()> {
    let tests = root.join("crates/python/tests");
    let status = Command::new(python)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
        .arg(&tests)
        .current_dir(root)
        .status()
        .context("cannot run pytest")?;
    if !status.success() {
        bail!("the Python tests failed ({})", tests.display());
    }
    Ok(())
}

/// `cargo xtask bench-compare python`: the release wheel in the test environment, then
/// crates/python/bench/overhead.py — linkwork's and Pinocchio's Python calls timed side by side
/// in one process, rounds alternating.
pub(crate) fn bench_compare(root: &Path, rounds: usize) -> Result<()> {
    let Some(python) = environment(root) else {
        bail!("bench-compare python needs python3 (>= 3.9) and PyPI for its environment")
    };
    install_wheel(root, &python, true)?;
    println!("load before: {}", crate::compare::load_average());
    let script = root.join("crates/python/bench/overhead.py");
    let rounds = rounds.max(1) * 15;
    run_command(
        root,
        &python.to_string_lossy(),
        &[&script.to_string_lossy(), &root.to_string_lossy(), "--rounds", &rounds.to_string()],
        &[],
    )?;
    println!("load after: {}", crate::compare::load_average());
    Ok(())
}
