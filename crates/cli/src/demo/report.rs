//! How the tour prints: a numbered section heading, shared by every part of the tour.

use std::io::Write;

use anyhow::Result;

/// A section heading: `── TITLE ──────…`, 72 characters wide.
pub(super) fn section(out: &mut dyn Write, title: &str) -> Result<()> {
    writeln!(out, "── {title} {}", "─".repeat(70usize.saturating_sub(title.chars().count())))?;
    Ok(())
}
