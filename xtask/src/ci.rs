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

    step("clippy, all targets and features, warnings denied");
    run_command(
        root,
        &cargo,
        &["clippy", "--workspace", "--all-targets", "--all-features", "--", "-D", "warnings"],
        &[],
    )?;

    step("tests, all features (unit, integration and doc tests)");
    run_command(root, &cargo, &["test", "--workspace", "--all-features"], &[])?;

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
        run_command(
            root,
            &cargo,
            &["run", "-q", "--all-features", "-p", &package, "--example", &example],
            &[],
        )?;
    }

    step(
        "packages: every published crate packages and builds on its own (cargo package, verified)",
    );
    let mut args = vec!["package", "--workspace", "--allow-dirty"];
    let unpublished = tidy::unpublished_packages(root)?;
    for p in &unpublished {
        args.extend(["--exclude", p.as_str()]);
    }
    run_command(root, &cargo, &args, &[])?;

    step("docs, warnings and broken intra-doc links denied");
    run_command(
        root,
        &cargo,
        &["doc", "--workspace", "--no-deps", "--all-features"],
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
