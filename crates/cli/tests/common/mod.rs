//! Helpers of the CLI's integration tests: run the binary, write an input file, read JSON output.
// Each test binary uses some of these.
#![allow(dead_code)]

use std::process::{Command, Output};

use serde_json::Value;

/// Runs the `linkwork` binary with `args`.
pub(crate) fn linkwork(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_linkwork")).args(args).output().unwrap()
}

/// Runs the `linkwork` binary with `args`, which must fail with exit code 1 and a one-line error
/// that contains `what`.
pub(crate) fn fails_with(args: &[&str], what: &str) {
    let out = linkwork(args);
    assert_eq!(out.status.code(), Some(1), "{args:?}");
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(e.lines().count(), 1, "{args:?}: {e}");
    assert!(e.contains(what), "{args:?}: {e}");
}

/// Runs the `linkwork` binary with `args` in the directory `dir` (the current one if `None`) with
/// the environment variables `env` set.
pub(crate) fn linkwork_with(
    args: &[&str],
    dir: Option<&std::path::Path>,
    env: &[(&str, &str)],
) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_linkwork"));
    if let Some(dir) = dir {
        command.current_dir(dir);
    }
    command.args(args).envs(env.iter().copied()).output().unwrap()
}

/// Writes `text` to `name` in a directory of this test binary and process; returns the path.
pub(crate) fn temp_file(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!(
        "linkwork-cli-{}-{}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

/// The JSON a successful run printed.
pub(crate) fn json(out: &Output) -> Value {
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}
