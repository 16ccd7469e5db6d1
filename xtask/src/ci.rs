//! `cargo xtask ci`: the one command CI runs (through `.ci/run`).

use std::path::Path;
use std::time::Instant;

use anyhow::Result;

use crate::{cargo, run_command, tidy};

pub(crate) fn run(root: &Path) -> Result<()> {
    let start = Instant::now();
    let cargo = cargo();
    let step = |name: &str| println!("\n==> {name}");

    step("tidy: architecture rules");
    tidy::report(&tidy::check(root)?)?;

    step("rustfmt");
    run_command(root, &cargo, &["fmt", "--all", "--", "--check"], &[])?;

    // Every feature but the heavy ones CI leaves out (tidy::CI_SKIPPED_FEATURES).
    let features = tidy::ci_features(root, None)?;
    println!("features: {features}");

    step("clippy, all targets and features, warnings denied");
    run_command(
        root,
        &cargo,
        &[
            "clippy",
            "--workspace",
            "--all-targets",
            "--features",
            &features,
            "--",
            "-D",
            "warnings",
        ],
        &[],
    )?;

    step("tests, all features (unit, integration and doc tests)");
    run_command(root, &cargo, &["test", "--workspace", "--features", &features], &[])?;

    step("tests without default features, for crates that have features");
    for package in tidy::packages_with_features(root)? {
        run_command(
            root,
            &cargo,
            &["test", "-p", &package, "--no-default-features", "--lib", "--tests"],
            &[],
        )?;
    }

    step("examples, each run once (they check what they print)");
    for (package, example) in examples(root)? {
        let own = tidy::ci_features(root, Some(&package))?;
        let mut args = vec!["run", "-q", "-p", &package, "--example", &example];
        if !own.is_empty() {
            args.extend(["--features", &own]);
        }
        run_command(root, &cargo, &args, &[])?;
    }

    step(
        "packages: every published crate packages and builds on its own (cargo package, verified)",
    );
    remove_stale_packages(root)?;
    let mut args =
        vec!["package", "--workspace", "--allow-dirty", "--target-dir", PACKAGE_TARGET_DIR];
    let unpublished = tidy::unpublished_packages(root)?;
    for p in &unpublished {
        args.extend(["--exclude", p.as_str()]);
    }
    // A packaged crate is built as its own workspace, without the workspace's profiles: without
    // this its verification would write full debug info for every crate, ~4 GB of disk.
    run_command(root, &cargo, &args, &[("CARGO_PROFILE_DEV_DEBUG", "false")])?;

    step("the 3D view in a real browser (headless Chromium, when installed)");
    // The CLI binary of the test build above (the integration tests run it): every feature of
    // the workspace build, so nothing is compiled again.
    let linkwork = root.join("target/debug/linkwork");
    crate::browser::run_with(root, linkwork.is_file().then_some(linkwork.as_path()))?;

    step("the Python bindings: wheel, install, pytest against Pinocchio, RTB and Ruckig");
    // The extension built within the test build's feature set (`--lib --tests`: the same
    // resolution as `cargo test --workspace`), so that only it and pyo3 compile; maturin's own
    // build of `-p linkwork-python` would compile the dependency tree again with other features.
    run_command(
        root,
        &cargo,
        &["build", "--workspace", "--lib", "--tests", "--features", &features],
        &[],
    )?;
    crate::python::run_ci(root)?;

    step("docs, warnings and broken intra-doc links denied");
    run_command(
        root,
        &cargo,
        &["doc", "--workspace", "--no-deps", "--features", &features],
        &[("RUSTDOCFLAGS", "-D warnings")],
    )?;

    println!("\nxtask ci: all checks passed in {:.0} s", start.elapsed().as_secs_f64());
    Ok(())
}

/// `(package, example)` for every `crates/<dir>/examples/<name>.rs`, sorted.
fn examples(root: &Path) -> Result<Vec<(String, String)>> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(root.join("crates"))? {
        let dir = entry?.path();
        let Ok(files) = std::fs::read_dir(dir.join("examples")) else { continue };
        let package = format!(
            "linkwork-{}",
            dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
        );
        let package = if package == "linkwork-linkwork" { "linkwork".to_owned() } else { package };
        for file in files {
            let path = file?.path();
            if path.extension().is_some_and(|e| e == "rs")
                && let Some(stem) = path.file_stem()
            {
                found.push((package.clone(), stem.to_string_lossy().into_owned()));
            }
        }
    }
    found.sort();
    Ok(found)
}

/// Where the package verification builds: its own directory, because cargo takes a registry
/// crate's version as its identity, and the packaged `linkwork-geometry 0.1.0` of an earlier run
/// would otherwise be reused (compiled, in the shared target directory) instead of today's.
const PACKAGE_TARGET_DIR: &str = "target/package-check";

/// Cargo verifies each packaged crate against the others through a temporary local registry,
/// whose crates it unpacks under `target/package` and `$CARGO_HOME/registry/src/-HASH/`, and
/// compiles, once per version: an earlier run's `linkwork-geometry 0.1.0` would be built instead
/// of today's sources. Those copies, and their compiled artifacts in [`PACKAGE_TARGET_DIR`], are
/// removed first (the local registry's source directories are the ones whose name starts with
/// `-`; crates.io's is named after its host). The dependencies stay compiled.
fn remove_stale_packages(root: &Path) -> Result<()> {
    let remove = |dir: &Path| match std::fs::remove_dir_all(dir) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(e),
        _ => Ok(()),
    };
    remove(&root.join("target/package"))?;
    let built = root.join(PACKAGE_TARGET_DIR).join("debug");
    for dir in [built.join(".fingerprint"), built.join("deps")] {
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if name.starts_with("linkwork") || name.starts_with("liblinkwork") {
                let path = entry.path();
                if path.is_dir() { remove(&path)? } else { std::fs::remove_file(&path)? }
            }
        }
    }
    let cargo_home = std::env::var_os("CARGO_HOME")
        .map(std::path::PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| std::path::PathBuf::from(h).join(".cargo")));
    let Some(src) = cargo_home.map(|h| h.join("registry/src")) else { return Ok(()) };
    let Ok(registries) = std::fs::read_dir(&src) else { return Ok(()) };
    for registry in registries.flatten() {
        if !registry.file_name().to_string_lossy().starts_with('-') {
            continue;
        }
        for unpacked in std::fs::read_dir(registry.path())?.flatten() {
            if unpacked.file_name().to_string_lossy().starts_with("linkwork") {
                remove(&unpacked.path())?;
            }
        }
    }
    Ok(())
}
