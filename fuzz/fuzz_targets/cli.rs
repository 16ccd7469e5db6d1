//! What every CLI fuzz target checks: the command runs on the fuzzed input file and
//! - exits with 0, 1 or 2 (a panic aborts the fuzzer: a crash);
//! - on failure, says so in one line starting `linkwork: error: `;
//! - on success, prints no JSON `null` outside strings (serde_json's NaN and infinity), except
//!   in `info`, which documents null for unbounded limits;
//! and libFuzzer's `-rss_limit_mb` and `-timeout` (set by `cargo xtask fuzz`) bound memory and time.

use std::io::Write;

/// A writer that keeps nothing of the output but notes a JSON `null` outside strings (serde_json
/// writes NaN and infinities as `null`): a small tokenizer that knows when it is inside a string
/// (names come from the fuzzed input and may spell anything).
struct Scan {
    in_string: bool,
    escape: bool,
    /// The last bytes outside strings.
    window: [u8; 4],
    nulls: usize,
}

impl Write for Scan {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        for &b in buf {
            if self.in_string {
                if self.escape {
                    self.escape = false;
                } else if b == b'\\' {
                    self.escape = true;
                } else if b == b'"' {
                    self.in_string = false;
                }
                continue;
            }
            if b == b'"' {
                self.in_string = true;
                self.window = [0; 4];
                continue;
            }
            self.window.rotate_left(1);
            self.window[3] = b;
            if &self.window == b"null" {
                self.nulls += 1;
            }
        }
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Runs `linkwork ARGS…` with `{}` in `args` replaced by a file holding `data`, and checks the
/// rules above. `extension` names the file (`.json`, `.urdf`).
pub fn check(data: &[u8], extension: &str, args: &[&str]) {
    let path = std::env::temp_dir()
        .join(format!("linkwork-fuzz-{}.{extension}", std::process::id()));
    std::fs::write(&path, data).expect("the fuzz input file can be written");
    let file = path.to_string_lossy().into_owned();
    let mut full = vec!["linkwork"];
    full.extend(args.iter().map(|a| if *a == "{}" { file.as_str() } else { a }));
    let mut out = Scan { in_string: false, escape: false, window: [0; 4], nulls: 0 };
    let mut err = Vec::new();
    let code = linkwork_cli::run(full.iter().copied(), &mut out, &mut err);
    let err = String::from_utf8_lossy(&err);
    assert!(matches!(code, 0..=2), "exit code {code}: {err}");
    if code == 0 {
        // JSON output is where numbers are; `info` documents null for what has no value (an
        // unbounded limit, a free flyer's axis), every other command's null is a NaN.
        if args.contains(&"--json") && args[0] != "info" {
            assert_eq!(out.nulls, 0, "the JSON output holds null (stderr: {err})");
        }
    } else {
        assert_eq!(err.lines().count(), 1, "the error is not one line: {err}");
        assert!(err.starts_with("linkwork: error: "), "{err}");
        assert!(!err.contains("internal error"), "{err}");
    }
}
