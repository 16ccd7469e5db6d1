//! What the commands read: JSON input files (checked against the schemas of docs/cli.md) and the
//! command line's numbers.

use std::ffi::OsString;
use std::path::Path;

use anyhow::{Context, Result};
use serde::Deserialize;

/// The JSON file `path` as a `T`; errors name the file and what does not match.
pub(crate) fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text)
        .with_context(|| format!("{} does not match the schema of docs/cli.md", path.display()))
}

/// clap takes a token starting with `-` as a value only when it looks like a plain number
/// (`-1.5`, `-2e3`), not `-9e-17`: such numbers are rewritten in positional notation
/// (`-0.00000000000000009`, the same f64) so that every negative value is accepted.
pub(crate) fn plain_number(arg: OsString) -> OsString {
    match arg.to_str() {
        Some(s) if s.starts_with('-') && s.contains(['e', 'E']) => match s.parse::<f64>() {
            Ok(v) if v.is_finite() => OsString::from(format!("{v}")),
            _ => arg,
        },
        _ => arg,
    }
}
