//! What the commands read: JSON input files (checked against the schemas of docs/cli.md), with
//! the input size limit, and the command line's numbers.

use std::ffi::OsString;
use std::path::Path;

use anyhow::{Context, Result, bail};
use linkwork::description::{DEFAULT_MAX_FILE_BYTES, read_text_file};
use serde::Deserialize;

/// The environment variable that sets the largest input file read (bytes).
pub(crate) const MAX_INPUT_VAR: &str = "LINKWORK_MAX_INPUT_BYTES";

/// The largest input file read (bytes): `LINKWORK_MAX_INPUT_BYTES`, else 256 MiB.
pub(crate) fn max_input_bytes() -> Result<u64> {
    match std::env::var(MAX_INPUT_VAR) {
        Err(std::env::VarError::NotPresent) => Ok(DEFAULT_MAX_FILE_BYTES),
        Err(std::env::VarError::NotUnicode(v)) => {
            bail!("{MAX_INPUT_VAR} must be a number of bytes, got {v:?}")
        }
        Ok(v) => match v.trim().parse::<u64>() {
            Ok(n) if n > 0 => Ok(n),
            _ => bail!("{MAX_INPUT_VAR} must be a positive whole number of bytes, got \"{v}\""),
        },
    }
}

/// The text of the input file `path`, within the size limit (see [`max_input_bytes`]).
pub(crate) fn read_text(path: &Path) -> Result<String> {
    Ok(read_text_file(path, max_input_bytes()?)?)
}

/// The JSON file `path` as a `T`, which is a JSON object; errors name the file and what does
/// not match.
pub(crate) fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T> {
    let text = read_text(path)?;
    // serde reads a struct from an array too (its fields by position): the documented inputs are
    // objects, and a top-level array is a mistake worth naming.
    match text.trim_start().chars().next() {
        Some('{') | None => {}
        Some(c) => bail!(
            "{}: the input must be one JSON object {{ … }} (schema in docs/cli.md), but it starts with '{c}'",
            path.display()
        ),
    }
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
