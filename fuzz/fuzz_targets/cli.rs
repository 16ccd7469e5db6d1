//! What every CLI fuzz target checks: the command runs on the fuzzed input file and
//! - exits with 0, 1 or 2 (a panic aborts the fuzzer: a crash);
//! - on failure, says so in one line starting `linkwork: error: `;
//! - on success, prints no NaN, `inf` or JSON `null` (no documented number is ever one);
//! and libFuzzer's `-rss_limit_mb` and `-timeout` (set by `cargo xtask fuzz`) bound memory and time.

use std::io::Write;

/// A writer that keeps nothing but the last bytes, and notes any forbidden word written.
struct Scan {
    tail: Vec<u8>,
    bytes: usize,
    found: Option<&'static str>,
}

const FORBIDDEN: [&str; 3] = ["null", "NaN", "inf"];

impl Write for Scan {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.tail.extend_from_slice(buf);
        for word in FORBIDDEN {
            if self.found.is_none()
                && self.tail.windows(word.len()).any(|w| w == word.as_bytes())
            {
                self.found = Some(word);
            }
        }
        let keep = self.tail.len().min(8);
        self.tail.drain(..self.tail.len() - keep);
        self.bytes += buf.len();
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
    let mut out = Scan { tail: Vec::new(), bytes: 0, found: None };
    let mut err = Vec::new();
    let code = linkwork_cli::run(full.iter().copied(), &mut out, &mut err);
    let err = String::from_utf8_lossy(&err);
    assert!(matches!(code, 0..=2), "exit code {code}: {err}");
    if code == 0 {
        // Text output names joints and frames from the input; JSON output is where numbers are.
        if args.contains(&"--json") {
            assert!(out.found.is_none(), "the output holds {:?} (stderr: {err})", out.found);
        }
    } else {
        assert_eq!(err.lines().count(), 1, "the error is not one line: {err}");
        assert!(err.starts_with("linkwork: error: "), "{err}");
        assert!(!err.contains("internal error"), "{err}");
    }
}
