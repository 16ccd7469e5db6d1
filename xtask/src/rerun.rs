//! `cargo xtask rerun`: builds and checks linkwork-sim's `rerun` feature, which CI leaves out
//! (tidy::CI_SKIPPED_FEATURES): clippy and the feature's tests (they decode the stream with
//! rerun's decoder), then a `linkwork sim --rerun` file of `arm2` pushing a crate, read back by
//! rerun's own `rerun rrd verify` and `rerun rrd stats` (the rerun-sdk wheel, installed into
//! `target/oracle-venv`). Needs python3 and PyPI, and builds rerun once (a few hundred crates).

use std::path::Path;

use anyhow::{Context, Result};

use crate::{cargo, oracle, run_command};

/// The requirements of the check, with the oracle's (one environment, resolved together).
const RERUN_REQUIREMENTS: &str = "xtask/oracle/rerun-requirements.txt";

pub(crate) fn run(root: &Path) -> Result<()> {
    let cargo = cargo();
    run_command(
        root,
        &cargo,
        &[
            "clippy",
            "-p",
            "linkwork-sim",
            "-p",
            "linkwork-cli",
            "--all-targets",
            "--features",
            "linkwork-sim/rerun,linkwork-cli/rerun",
            "--",
            "-D",
            "warnings",
        ],
        &[],
    )?;
    run_command(
        root,
        &cargo,
        &["test", "-p", "linkwork-sim", "--features", "rerun", "--test", "sim", "rerun_log"],
        &[],
    )?;
    run_command(
        root,
        &cargo,
        &["doc", "-p", "linkwork-sim", "--no-deps", "--features", "rerun"],
        &[("RUSTDOCFLAGS", "-D warnings")],
    )?;
    run_command(
        root,
        &cargo,
        &["build", "--release", "-p", "linkwork-cli", "--features", "rerun"],
        &[],
    )?;
    let dir = root.join("target/rerun-check");
    std::fs::create_dir_all(&dir)?;
    let reference = dir.join("sine.json");
    std::fs::write(
        &reference,
        r#"{"generator": "sinusoid", "center": [0.3, 0.6], "amplitude": [0.8, 0.6],
            "frequency": [3.141592653589793, 6.283185307179586], "duration": 2}"#,
    )?;
    let scene = dir.join("scene.json");
    std::fs::write(
        &scene,
        r#"{"base": {"xyz": [0, 0, 1.2]}, "ground": {"friction": 0.7},
            "objects": [{"name": "crate", "shape": {"box": [0.2, 0.2, 0.2]}, "xyz": [0.6, 0, 0.5], "mass": 1}]}"#,
    )?;
    let rrd = dir.join("arm2.rrd");
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| root.join("target"), std::path::PathBuf::from);
    let linkwork = target.join("release/linkwork");
    let path = |p: &Path| p.to_string_lossy().into_owned();
    run_command(
        root,
        &path(&linkwork),
        &[
            "sim",
            "arm2",
            "--reference",
            &path(&reference),
            "--scene",
            &path(&scene),
            "--rerun",
            &path(&rrd),
        ],
        &[],
    )?;
    let python = oracle::python_with(root, &[oracle::ORACLE_REQUIREMENTS, RERUN_REQUIREMENTS])?;
    let rerun = python.parent().context("the venv's bin directory")?.join("rerun");
    run_command(root, &path(&rerun), &["rrd", "verify", &path(&rrd)], &[])?;
    run_command(root, &path(&rerun), &["rrd", "stats", &path(&rrd)], &[])?;
    println!("rerun check: {} written by linkwork and verified by rerun", rrd.display());
    Ok(())
}
