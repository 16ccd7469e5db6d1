//! `cargo xtask oracle [NAME]`: regenerates the reference fixtures from outside implementations
//! (scipy, Pinocchio, …) installed with pip into `target/oracle-venv`. Needs `python3` and PyPI;
//! the default `cargo xtask ci` never runs this, it only reads the committed fixtures.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};

use crate::run_command;

/// The pinned packages of the fixture generators, relative to the workspace root.
pub(crate) const ORACLE_REQUIREMENTS: &str = "xtask/oracle/requirements.txt";

/// The fixture generators: name and scripts under `xtask/oracle/`.
const ORACLES: &[(&str, &[&str])] = &[
    ("geometry", &["geometry.py"]),
    // Pinocchio's models of the robots/ files; the example-robot-data sweep (every URDF of the
    // wheel, copied into the fixtures); Pinocchio's verdict on each case of the URDF catalogue.
    ("description", &["description.py", "erd_sweep.py", "urdf_catalogue.py"]),
    // Pinocchio's dynamics, then its joint-torque regressor (identification, adaptive control),
    // then its analytical derivatives.
    ("dynamics", &["dynamics.py", "regressor.py", "derivatives.py"]),
    // Ruckig's jerk-limited durations, then TOPP-RA's time-optimal ones.
    ("trajectory", &["trajectory.py", "topp.py"]),
    // scipy's Riccati solution and the preview-control gains of the cart-table.
    ("locomotion", &["locomotion.py"]),
];

pub(crate) fn run(root: &Path, which: Option<&str>) -> Result<()> {
    let selected: Vec<&(&str, &[&str])> = match which {
        None | Some("all") => ORACLES.iter().collect(),
        Some(name) => {
            let found: Vec<_> = ORACLES.iter().filter(|(n, _)| *n == name).collect();
            if found.is_empty() {
                let names: Vec<&str> = ORACLES.iter().map(|(n, _)| *n).collect();
                bail!("unknown oracle \"{name}\"; known: {}", names.join(", "));
            }
            found
        }
    };
    let python = python_with(root, &[ORACLE_REQUIREMENTS])?;
    for script in selected.iter().flat_map(|(_, scripts)| scripts.iter()) {
        let script = root.join("xtask/oracle").join(script);
        run_command(
            root,
            &python.to_string_lossy(),
            &[&script.to_string_lossy(), &root.to_string_lossy()],
            &[],
        )?;
    }
    Ok(())
}

/// The Python of `target/oracle-venv`, created on first use, with the pinned packages of every
/// requirements file in `requirements` (paths relative to `root`) installed. All of them go to one
/// pip run, so pip resolves them together and one file's pins cannot silently replace another's.
/// `cargo xtask oracle` and `cargo xtask bench-compare` share this one environment, so the
/// Pinocchio that is timed is the one the fixtures come from, and it is installed only once.
pub(crate) fn python_with(root: &Path, requirements: &[&str]) -> Result<PathBuf> {
    let venv = venv_dir(root);
    let python = venv.join("bin/python");
    if !python.is_file() {
        run_command(root, "python3", &["-m", "venv", &venv.to_string_lossy()], &[])?;
    }
    let files: Vec<String> =
        requirements.iter().map(|r| root.join(r).to_string_lossy().into_owned()).collect();
    let mut args = vec!["-m", "pip", "install", "--quiet"];
    for f in &files {
        args.extend(["-r", f.as_str()]);
    }
    run_command(root, &python.to_string_lossy(), &args, &[])?;
    Ok(python)
}

/// Where the virtual environment of the outside references lives.
pub(crate) fn venv_dir(root: &Path) -> PathBuf {
    root.join("target/oracle-venv")
}
