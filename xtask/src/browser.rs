//! `cargo xtask browser-check`: `linkwork view`'s page in a real browser. Headless Chromium (the
//! Debian package `chromium`) opens the page of the PUMA 560 following
//! examples/traj/time_optimal.json three times — at t = 0, at the end, and at t = 0 with the
//! robot hidden (`#norobot`, the positive control of the pixel count) — and takes screenshots;
//! the robot must be drawn (at least 2 000 pixels in the middle of the view far from the
//! background and the grid's greys, fewer than 50 without it) and the slider must move it (the
//! two screenshots differ in at least 500 pixels). Without Chromium it says so and is skipped.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail, ensure};

use crate::{cargo, run_command};

/// Where Chromium is, if it is installed.
pub(crate) fn chromium() -> Option<PathBuf> {
    ["/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.is_file())
}

/// An RGB screenshot: width, height, pixels.
struct Shot {
    width: usize,
    height: usize,
    rgb: Vec<[u8; 3]>,
}

fn screenshot(browser: &Path, page: &Path, fragment: &str, out: &Path) -> Result<Shot> {
    let url = format!("file://{}#{fragment}", page.display());
    let status = Command::new(browser)
        .args([
            "--headless=new",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--window-size=800,600",
            &format!("--screenshot={}", out.display()),
            &url,
        ])
        .output()
        .with_context(|| format!("cannot run {}", browser.display()))?;
    ensure!(
        status.status.success(),
        "chromium failed on {url}: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(out).with_context(|| format!("no screenshot {}", out.display()))?,
    ));
    let mut reader = decoder.read_info()?;
    let mut buf = vec![0; reader.output_buffer_size().context("screenshot too large")?];
    let info = reader.next_frame(&mut buf)?;
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => bail!("unexpected screenshot colour type {other:?}"),
    };
    ensure!(info.bit_depth == png::BitDepth::Eight, "unexpected bit depth {:?}", info.bit_depth);
    let rgb =
        buf[..info.buffer_size()].chunks_exact(channels).map(|p| [p[0], p[1], p[2]]).collect();
    Ok(Shot { width: info.width as usize, height: info.height as usize, rgb })
}

/// Pixels in the middle half of the view (above the control bar) that are neither the
/// background nor a grey of the grid: saturated, or dark.
fn robot_pixels(shot: &Shot) -> usize {
    let (w, h) = (shot.width, shot.height);
    let mut count = 0;
    for y in h / 8..(h * 7) / 8 - 48.min(h / 8) {
        for x in w / 4..(w * 3) / 4 {
            let [r, g, b] = shot.rgb[y * w + x];
            let (hi, lo) = (r.max(g).max(b), r.min(g).min(b));
            if hi - lo > 40 || hi < 150 {
                count += 1;
            }
        }
    }
    count
}

pub(crate) fn run(root: &Path) -> Result<()> {
    run_with(root, None)
}

/// [`run`] with `linkwork`, the CLI binary to make the page with: CI passes the one its test
/// build made (`target/debug/linkwork`, every feature of the workspace build), which `cargo run
/// -p linkwork-cli` would compile again with the CLI's own features.
pub(crate) fn run_with(root: &Path, linkwork: Option<&Path>) -> Result<()> {
    let Some(browser) = chromium() else {
        println!(
            "browser check skipped: Chromium is not installed (`apt install chromium` installs it)"
        );
        return Ok(());
    };
    let dir = root.join("target/browser-check");
    std::fs::create_dir_all(&dir)?;
    let page = dir.join("puma560.html");
    let spec = root.join("examples/traj/time_optimal.json");
    let (spec, page_arg) = (spec.display().to_string(), page.display().to_string());
    let view = ["view", "puma560", "--trajectory", &spec, "-o", &page_arg];
    match linkwork {
        Some(binary) => run_command(root, &binary.to_string_lossy(), &view, &[])?,
        None => {
            let mut args = vec!["run", "-q", "-p", "linkwork-cli", "--"];
            args.extend(view);
            run_command(root, &cargo(), &args, &[])?;
        }
    }
    let start = screenshot(&browser, &page, "t=0", &dir.join("start.png"))?;
    let end = screenshot(&browser, &page, "t=1000", &dir.join("end.png"))?;
    let empty = screenshot(&browser, &page, "t=0&norobot", &dir.join("norobot.png"))?;
    let (a, b, none) = (robot_pixels(&start), robot_pixels(&end), robot_pixels(&empty));
    let moved = start.rgb.iter().zip(&end.rgb).filter(|(p, q)| p != q).count();
    println!(
        "browser check ({}): robot pixels {a} at t = 0, {b} at the end, {none} with the robot hidden; {moved} pixels differ between the two times",
        browser.display()
    );
    ensure!(
        start.width == 800 && start.height == 600,
        "screenshot is {}×{}",
        start.width,
        start.height
    );
    ensure!(none < 50, "the pixel count sees a robot where none is drawn ({none})");
    ensure!(a >= 2000 && b >= 2000, "the robot is not drawn ({a}, {b} pixels)");
    ensure!(moved >= 500, "the slider did not move the robot ({moved} pixels differ)");
    println!("browser check passed: screenshots in {}", dir.display());
    Ok(())
}
