//! `cargo xtask fuzz TARGET [--seconds N]`: runs a cargo-fuzz target of `fuzz/` for N seconds
//! (default 60) with its seed corpus (`robots/` for the URDF targets, `fuzz/seeds/TARGET/` for the
//! commands' JSON inputs), 3 GB of memory and 30 s per input at most (beyond either is a
//! failure, as a panic is). `all` runs every target in turn. The corpus grows in
//! `target/fuzz-corpus/TARGET`, crashes land in `fuzz/artifacts/TARGET` (each becomes a
//! regression test), and the executions are summed up at the end. Outside the default CI: it
//! needs cargo-fuzz (installed here with `cargo install cargo-fuzz` when missing) and builds with
//! sanitizers, which the stable toolchain allows through `RUSTC_BOOTSTRAP=1`.

use std::path::Path;
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::{cargo, run_command};

/// The fuzz targets and their seed directories: the library's URDF reader, then one per CLI
/// command that reads a file (`fuzz/fuzz_targets/cli.rs` says what each checks).
const TARGETS: &[(&str, &str)] = &[
    ("urdf", "robots"),
    ("urdf_cli", "robots"),
    ("traj", "fuzz/seeds/traj"),
    ("geometry_solve", "fuzz/seeds/geometry_solve"),
    ("fk", "fuzz/seeds/fk"),
    ("ik", "fuzz/seeds/ik"),
    ("dynamics", "fuzz/seeds/dynamics"),
    ("dh_table", "fuzz/seeds/dh_table"),
];

pub(crate) fn run(root: &Path, args: &[String]) -> Result<()> {
    let Some(target) = args.first() else {
        bail!("usage: cargo xtask fuzz TARGET [--seconds N]; targets: {}", names());
    };
    let mut seconds = 60u64;
    let mut it = args[1..].iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--seconds" => {
                let v = it.next().context("--seconds needs a number")?;
                seconds =
                    v.parse().with_context(|| format!("--seconds: \"{v}\" is not a number"))?;
            }
            other => bail!("unknown option \"{other}\""),
        }
    }
    let targets: Vec<&(&str, &str)> = if target == "all" {
        TARGETS.iter().collect()
    } else {
        match TARGETS.iter().find(|(t, _)| t == target) {
            Some(t) => vec![t],
            None => bail!("unknown fuzz target \"{target}\"; targets: {}, all", names()),
        }
    };
    let has_fuzz = Command::new(cargo())
        .args(["fuzz", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_fuzz {
        run_command(root, &cargo(), &["install", "cargo-fuzz", "--locked"], &[])?;
    }
    let mut summary = Vec::new();
    for (target, seeds) in targets {
        let executions = run_target(root, target, seeds, seconds)?;
        summary.push(format!("{target}: {executions} executions in {seconds} s, no failure"));
    }
    for line in summary {
        println!("fuzz {line}");
    }
    Ok(())
}

/// Runs one target; the executions it made.
fn run_target(root: &Path, target: &str, seeds: &str, seconds: u64) -> Result<u64> {
    let corpus = root.join("target/fuzz-corpus").join(target);
    std::fs::create_dir_all(&corpus)
        .with_context(|| format!("cannot create {}", corpus.display()))?;
    for entry in std::fs::read_dir(root.join(seeds))? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "urdf" || e == "json") {
            let name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
            std::fs::copy(&path, corpus.join(name))?;
        }
    }
    let corpus_arg = corpus.to_string_lossy().into_owned();
    let time = format!("-max_total_time={seconds}");
    let output = Command::new(cargo())
        .current_dir(root.join("fuzz"))
        .args(["fuzz", "run", target, &corpus_arg, "--", &time, "-print_final_stats=1"])
        .args(["-rss_limit_mb=3072", "-malloc_limit_mb=3072", "-timeout=30", "-max_len=65536"])
        .env("RUSTC_BOOTSTRAP", "1")
        .stderr(std::process::Stdio::piped())
        .output()
        .context("cannot run cargo fuzz")?;
    let log = String::from_utf8_lossy(&output.stderr);
    let log_path = root.join("target/fuzz-logs").join(format!("{target}.log"));
    if let Some(dir) = log_path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&log_path, log.as_bytes())?;
    if !output.status.success() {
        let tail: Vec<&str> = log.lines().rev().take(30).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        bail!("fuzz target {target} failed (log: {}):\n{}", log_path.display(), tail.join("\n"));
    }
    let executions = log
        .lines()
        .find_map(|l| l.strip_prefix("stat::number_of_executed_units:"))
        .and_then(|v| v.trim().parse().ok())
        .context("the fuzzer's final statistics are missing")?;
    Ok(executions)
}

fn names() -> String {
    TARGETS.iter().map(|(t, _)| *t).collect::<Vec<_>>().join(", ")
}
