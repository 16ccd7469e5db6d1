//! How the tour prints and draws: a numbered section heading, the pictures of `--out DIR`, the
//! text kept for report.html, and the progress line of a long section.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};

/// A section heading: `── TITLE ──────…`, 72 characters wide.
pub(super) fn section(out: &mut dyn Write, title: &str) -> Result<()> {
    writeln!(out, "── {title} {}", "─".repeat(70usize.saturating_sub(title.chars().count())))?;
    Ok(())
}

/// The pictures a section draws: SVG files in the tour's directory, listed for report.html.
pub(super) struct Pictures {
    dir: PathBuf,
    /// The pictures written: file name, caption.
    pub(super) written: Vec<(String, String)>,
    /// The 3D views written (HTML pages of `linkwork view`): file name, caption.
    pub(super) views: Vec<(String, String)>,
}

impl Pictures {
    /// Pictures into `dir`, created if needed.
    pub(super) fn into_dir(dir: &Path) -> Result<Self> {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        Ok(Pictures { dir: dir.to_owned(), written: Vec::new(), views: Vec::new() })
    }

    /// Writes the SVG that `draw` makes as `file` (and as PNG beside it), with `caption`.
    pub(super) fn add(
        &mut self,
        file: &str,
        caption: &str,
        draw: impl FnOnce() -> Result<String>,
    ) -> Result<()> {
        let path = self.dir.join(file);
        let svg = draw()?;
        std::fs::write(&path, &svg).with_context(|| format!("cannot write {}", path.display()))?;
        // A PNG beside it (the same picture, text in the embedded font).
        crate::plot::write_picture(&path.with_extension("png"), &svg)?;
        self.written.push((file.to_owned(), caption.to_owned()));
        Ok(())
    }
}

impl Pictures {
    /// Writes the 3D view `html` as `file`, with `caption`.
    pub(super) fn add_view(&mut self, file: &str, caption: &str, html: &str) -> Result<()> {
        let path = self.dir.join(file);
        std::fs::write(&path, html).with_context(|| format!("cannot write {}", path.display()))?;
        self.views.push((file.to_owned(), caption.to_owned()));
        Ok(())
    }
}

/// A writer that passes everything on and keeps a copy (the text of report.html).
pub(super) struct Tee<'a> {
    pub(super) out: &'a mut dyn Write,
    pub(super) text: Vec<u8>,
}

impl Write for Tee<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.out.write(buf)?;
        self.text.extend_from_slice(&buf[..n]);
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

/// A progress line on standard error (a terminal only) for a section running longer than a
/// second: its name, a bar against the time it usually takes, the seconds so far. Cleared when
/// dropped.
pub(super) struct Progress {
    done: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Progress {
    pub(super) fn start(name: &str, typical: f64) -> Progress {
        let done = Arc::new(AtomicBool::new(false));
        let thread = std::io::stderr().is_terminal().then(|| {
            let (done, name) = (done.clone(), name.to_owned());
            std::thread::spawn(move || {
                let started = Instant::now();
                let mut drawn = false;
                while !done.load(Ordering::Relaxed) {
                    std::thread::sleep(Duration::from_millis(100));
                    let t = started.elapsed().as_secs_f64();
                    if t < 1.0 {
                        continue;
                    }
                    let filled = ((t / typical.max(1.0)).min(1.0) * 20.0) as usize;
                    let bar = format!("{}{}", "█".repeat(filled), "░".repeat(20 - filled));
                    let mut err = std::io::stderr();
                    let _ = write!(err, "\r  {name} {bar} {t:.1} s ");
                    let _ = err.flush();
                    drawn = true;
                }
                if drawn {
                    let _ = write!(std::io::stderr(), "\r{}\r", " ".repeat(100));
                }
            })
        });
        Progress { done, thread }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.done.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Escapes `text` for HTML.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// report.html in `dir`: the printed text, then every picture with its caption (the SVGs
/// beside it, referenced by name: the directory opens from disk, no network).
pub(super) fn write_html(dir: &Path, text: &str, pictures: &Pictures) -> Result<PathBuf> {
    let mut html = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>linkwork demo</title>\n\
         <style>body{font-family:sans-serif;margin:2em;max-width:1100px}pre{background:#f6f6f6;\
         padding:1em;overflow-x:auto;font-size:13px}figure{margin:2em 0}img{max-width:100%;\
         border:1px solid #ddd}figcaption{color:#444;margin-top:.4em}</style></head><body>\n\
         <h1>linkwork demo</h1>\n",
    );
    if !pictures.views.is_empty() {
        html += "<h2>3D views</h2>\n<ul>\n";
        for (file, caption) in &pictures.views {
            html += &format!("<li><a href=\"{}\">{}</a></li>\n", escape(file), escape(caption));
        }
        html += "</ul>\n";
    }
    html += &format!("<h2>Pictures ({})</h2>\n", pictures.written.len());
    for (file, caption) in &pictures.written {
        html += &format!(
            "<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n",
            escape(file),
            escape(caption),
            escape(caption)
        );
    }
    html += "<h2>What it printed</h2>\n<pre>";
    html += &escape(text);
    html += "</pre>\n</body></html>\n";
    let path = dir.join("report.html");
    std::fs::write(&path, html).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}
