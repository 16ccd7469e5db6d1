//! `cargo xtask docs-pictures`: the README's picture, regenerated — the demo's finale (the PUMA
//! 560's pick and place on rapier) in `linkwork view`'s 3D page, screenshot by headless
//! Chromium into docs/demo.png.

use std::path::Path;
use std::process::Command;

use anyhow::{Context, Result, bail, ensure};

use crate::{browser, cargo, run_command};

pub(crate) fn run(root: &Path) -> Result<()> {
    let Some(chromium) = browser::chromium() else {
        bail!("docs-pictures needs Chromium (`apt install chromium`)");
    };
    let dir = root.join("target/docs-pictures");
    let shown = dir.display().to_string();
    run_command(
        root,
        &cargo(),
        &["run", "--release", "-q", "--", "demo", "--section", "17", "--out", &shown],
        &[],
    )?;
    let page = dir.join("pick_and_place.html");
    ensure!(page.is_file(), "the demo wrote no {}", page.display());
    let png = root.join("docs/demo.png");
    let out = Command::new(&chromium)
        .args([
            "--headless=new",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--window-size=960,540",
            &format!("--screenshot={}", png.display()),
            &format!("file://{}#t=7.6", page.display()),
        ])
        .output()
        .context("cannot run chromium")?;
    ensure!(out.status.success(), "chromium failed: {}", String::from_utf8_lossy(&out.stderr));
    println!("wrote {} (the finale's 3D view at t = 7.6 s)", png.display());
    Ok(())
}
