//! A small SVG line plotter (no fonts or system libraries): stacked panels sharing the time axis,
//! one polyline per series, with round-number ticks and a light grid on both axes, axis labels
//! with units, a legend with line swatches, and limits drawn as dashed lines.

use std::fmt::Write as _;
use std::path::Path;
use std::sync::{Arc, OnceLock};

use anyhow::{Context, Result};

/// A limit to draw in a panel: `±value` as dashed lines in the colour of series `series`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Limit {
    pub(crate) value: f64,
    pub(crate) series: usize,
}

/// One panel: a title, a unit, one series of values per line (each as long as `times`) and the
/// limits that hold for it (velocity, acceleration, torque; none for positions).
pub(crate) struct Panel<'a> {
    pub(crate) title: &'a str,
    pub(crate) unit: &'a str,
    pub(crate) lines: Vec<Vec<f64>>,
    pub(crate) limits: Vec<Limit>,
}

impl<'a> Panel<'a> {
    /// A panel without limits.
    pub(crate) fn new(title: &'a str, unit: &'a str, lines: Vec<Vec<f64>>) -> Self {
        Panel { title, unit, lines, limits: Vec::new() }
    }

    /// `±limits[k]` for series `k` (one per series; infinite ones are not drawn).
    pub(crate) fn with_limits(mut self, limits: &[f64]) -> Self {
        self.limits = limits
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_finite() && **v > 0.0)
            .map(|(series, &value)| Limit { value, series })
            .collect();
        self
    }
}

const COLORS: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// Round-number ticks covering `[lo, hi]`: steps of 1, 2 or 5 × 10ᵏ, about `count` of them.
/// Returns the ticks and the step.
pub(crate) fn ticks(lo: f64, hi: f64, count: usize) -> (Vec<f64>, f64) {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return (vec![lo], 1.0);
    }
    let raw = span / count.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * magnitude);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let ticks = (first..=last).map(|i| i as f64 * step).collect();
    (ticks, step)
}

/// A tick label with as many decimals as the step needs (and no "-0").
fn tick_label(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 { 0 } else { (-step.log10()).ceil() as usize };
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.replace('-', "")
    } else {
        s
    }
}

/// The panels stacked (each 760 × 170 px of plot), the time axis (s) at the bottom, lines named
/// `names` in the legend.
pub(crate) fn svg(title: &str, times: &[f64], panels: &[Panel<'_>], names: &[String]) -> String {
    let (width, height, left, top, gap) = (900.0, 170.0, 90.0, 40.0, 46.0);
    let plot_w = width - left - 30.0;
    let total_h = top + panels.len() as f64 * (height + gap) + 40.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{total_h}" viewBox="0 0 {width} {total_h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(s, r#"<text x="{left}" y="22" font-size="15">{}</text>"#, escape(title));
    let finite_times: Vec<f64> = times.iter().copied().filter(|t| t.is_finite()).collect();
    let (t0, t1) =
        (finite_times.first().copied().unwrap_or(0.0), finite_times.last().copied().unwrap_or(1.0));
    let span_t = if t1 > t0 { t1 - t0 } else { 1.0 };
    let x = |t: f64| left + (t - t0) / span_t * plot_w;
    let (time_ticks, time_step) = ticks(t0, t0 + span_t, 8);
    for (p, panel) in panels.iter().enumerate() {
        let y0 = top + p as f64 * (height + gap);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in panel.lines.iter().flatten().filter(|v| v.is_finite()) {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
        for l in &panel.limits {
            lo = lo.min(-l.value);
            hi = hi.max(l.value);
        }
        if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
            let centre = if lo.is_finite() { lo } else { 0.0 };
            (lo, hi) = (centre - 1.0, centre + 1.0);
        }
        let pad = 0.05 * (hi - lo);
        let (lo, hi) = (lo - pad, hi + pad);
        let y = |v: f64| y0 + (hi - v) / (hi - lo) * height;
        // The grid and the ticks first, under the data.
        let (value_ticks, value_step) = ticks(lo, hi, 5);
        for v in &value_ticks {
            let yv = y(*v);
            let (colour, dash) =
                if *v == 0.0 { ("#999", r#" stroke-dasharray="4 3""#) } else { ("#e4e4e4", "") };
            let _ = writeln!(
                s,
                r#"<line x1="{left}" y1="{yv:.2}" x2="{:.2}" y2="{yv:.2}" stroke="{colour}"{dash}/>"#,
                left + plot_w
            );
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" text-anchor="end" fill="#444">{}</text>"##,
                left - 6.0,
                yv + 4.0,
                tick_label(*v, value_step)
            );
        }
        for t in &time_ticks {
            let xt = x(*t);
            let _ = writeln!(
                s,
                r##"<line x1="{xt:.2}" y1="{y0}" x2="{xt:.2}" y2="{:.2}" stroke="#e4e4e4"/>"##,
                y0 + height
            );
            let _ = writeln!(
                s,
                r##"<text x="{xt:.1}" y="{:.1}" text-anchor="middle" fill="#444">{}</text>"##,
                y0 + height + 14.0,
                tick_label(*t, time_step)
            );
        }
        let _ = writeln!(
            s,
            r##"<rect x="{left}" y="{y0}" width="{plot_w}" height="{height}" fill="none" stroke="#444"/>"##
        );
        let _ = writeln!(
            s,
            r#"<text x="{left}" y="{:.1}">{} ({})</text>"#,
            y0 - 6.0,
            escape(panel.title),
            escape(panel.unit)
        );
        for l in &panel.limits {
            for v in [l.value, -l.value] {
                let yl = y(v);
                let _ = writeln!(
                    s,
                    r#"<line x1="{left}" y1="{yl:.2}" x2="{:.2}" y2="{yl:.2}" stroke="{}" stroke-width="1.2" stroke-dasharray="7 4" stroke-opacity="0.8"><title>limit ±{}</title></line>"#,
                    left + plot_w,
                    COLORS[l.series % COLORS.len()],
                    l.value
                );
            }
        }
        for (k, line) in panel.lines.iter().enumerate() {
            // A value that is not finite (no measurement then) breaks the line: one polyline
            // per finite run, so that no NaN ever reaches the SVG.
            let mut points = String::new();
            let flush = |points: &mut String, s: &mut String| {
                if !points.is_empty() {
                    let _ = writeln!(
                        s,
                        r#"<polyline fill="none" stroke="{}" stroke-width="1.4" points="{}"/>"#,
                        COLORS[k % COLORS.len()],
                        points.trim_end()
                    );
                    points.clear();
                }
            };
            for (t, v) in times.iter().zip(line) {
                if v.is_finite() && t.is_finite() {
                    let _ = write!(points, "{:.2},{:.2} ", x(*t), y(*v));
                } else {
                    flush(&mut points, &mut s);
                }
            }
            flush(&mut points, &mut s);
        }
    }
    let bottom = top + panels.len() as f64 * (height + gap) - gap + 32.0;
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{bottom:.1}" text-anchor="middle">time (s)</text>"#,
        left + plot_w / 2.0
    );
    // The legend: a swatch and the name of each line, and the dashed limits if any.
    let mut lx = left;
    let ly = bottom + 16.0;
    let any_limit = panels.iter().any(|p| !p.limits.is_empty());
    let mut entries: Vec<(String, &str, &str)> =
        names.iter().enumerate().map(|(k, n)| (n.clone(), COLORS[k % COLORS.len()], "")).collect();
    if any_limit {
        entries.push(("limits (dashed)".to_owned(), "#444", r#" stroke-dasharray="7 4""#));
    }
    for (name, colour, dash) in &entries {
        let _ = writeln!(
            s,
            r#"<line x1="{lx:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}" stroke-width="2.5"{dash}/><text x="{:.1}" y="{ly:.1}">{}</text>"#,
            ly - 4.0,
            lx + 18.0,
            ly - 4.0,
            lx + 22.0,
            escape(name)
        );
        // About 7 px a character at 12 px: the next name after this one and a gap.
        lx += 7.0 * name.chars().count() as f64 + 40.0;
    }
    s.push_str("</svg>\n");
    s
}

/// One view of a point cloud: its title, axis names (with units) and points (x, y).
pub(crate) struct Cloud<'a> {
    pub(crate) title: &'a str,
    pub(crate) x: &'a str,
    pub(crate) y: &'a str,
    pub(crate) points: Vec<[f64; 2]>,
}

/// Point clouds side by side (each 400 × 400 px, equal scales on both axes, round ticks and a
/// grid): a workspace seen from the top and from the side.
pub(crate) fn scatter(title: &str, views: &[Cloud<'_>]) -> String {
    let (size, left, top, gap) = (400.0, 60.0, 44.0, 70.0);
    let width = left + views.len() as f64 * (size + gap);
    let height = top + size + 50.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(s, r#"<text x="{left}" y="20" font-size="15">{}</text>"#, escape(title));
    for (v, view) in views.iter().enumerate() {
        let x0 = left + v as f64 * (size + gap);
        let finite: Vec<&[f64; 2]> =
            view.points.iter().filter(|p| p[0].is_finite() && p[1].is_finite()).collect();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &finite {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if finite.is_empty() {
            (lo, hi) = ([0.0; 2], [1.0; 2]);
        }
        // Equal scales: the larger span on both axes, centred.
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9) * 1.05;
        let c = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
        let (ax, ay) = (c[0] - span / 2.0, c[1] - span / 2.0);
        let px = |x: f64| x0 + (x - ax) / span * size;
        let py = |y: f64| top + size - (y - ay) / span * size;
        let _ = writeln!(
            s,
            r##"<text x="{x0}" y="{}" font-size="13">{}</text>"##,
            top - 8.0,
            escape(view.title)
        );
        let _ = writeln!(
            s,
            r##"<rect x="{x0}" y="{top}" width="{size}" height="{size}" fill="none" stroke="#888"/>"##
        );
        let (tk, step) = ticks(ax, ax + span, 6);
        for t in &tk {
            let _ = writeln!(
                s,
                r##"<line x1="{0:.1}" y1="{top}" x2="{0:.1}" y2="{1}" stroke="#eee"/><text x="{0:.1}" y="{2}" text-anchor="middle">{3}</text>"##,
                px(*t),
                top + size,
                top + size + 16.0,
                tick_label(*t, step)
            );
        }
        let (tk, step) = ticks(ay, ay + span, 6);
        for t in &tk {
            let _ = writeln!(
                s,
                r##"<line x1="{x0}" y1="{0:.1}" x2="{1}" y2="{0:.1}" stroke="#eee"/><text x="{2}" y="{3:.1}" text-anchor="end">{4}</text>"##,
                py(*t),
                x0 + size,
                x0 - 6.0,
                py(*t) + 4.0,
                tick_label(*t, step)
            );
        }
        for p in finite {
            let _ = write!(
                s,
                r##"<circle cx="{:.1}" cy="{:.1}" r="1.3" fill="#1f77b4" fill-opacity="0.45"/>"##,
                px(p[0]),
                py(p[1])
            );
        }
        let _ = writeln!(
            s,
            r##"<text x="{}" y="{}" text-anchor="middle">{}</text><text x="{}" y="{}" transform="rotate(-90 {} {})" text-anchor="middle">{}</text>"##,
            x0 + size / 2.0,
            top + size + 36.0,
            escape(view.x),
            x0 - 44.0,
            top + size / 2.0,
            x0 - 44.0,
            top + size / 2.0,
            escape(view.y)
        );
    }
    s.push_str("</svg>\n");
    s
}

/// The font every PNG is drawn with: DejaVu Sans, embedded (no system fonts are read).
fn fonts() -> Arc<resvg::usvg::fontdb::Database> {
    static FONTS: OnceLock<Arc<resvg::usvg::fontdb::Database>> = OnceLock::new();
    FONTS
        .get_or_init(|| {
            let mut db = resvg::usvg::fontdb::Database::new();
            db.load_font_data(dejavu::sans::regular().to_vec());
            db.set_sans_serif_family("DejaVu Sans");
            db.set_serif_family("DejaVu Sans");
            Arc::new(db)
        })
        .clone()
}

/// The SVG `svg` rendered to PNG at its own size (text in the embedded DejaVu Sans).
///
/// # Errors
/// An SVG resvg cannot read, or of zero or enormous size.
pub(crate) fn png(svg: &str) -> Result<Vec<u8>> {
    let options = resvg::usvg::Options {
        fontdb: fonts(),
        font_family: "DejaVu Sans".to_owned(),
        ..resvg::usvg::Options::default()
    };
    let tree =
        resvg::usvg::Tree::from_str(svg, &options).context("the picture is not valid SVG")?;
    let size = tree.size().to_int_size();
    anyhow::ensure!(
        u64::from(size.width()) * u64::from(size.height()) <= 100_000_000,
        "a picture of {} × {} pixels is too large for PNG",
        size.width(),
        size.height()
    );
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .context("a picture of zero size")?;
    resvg::render(&tree, resvg::tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap.encode_png().context("cannot encode the PNG")
}

/// Writes the picture `svg` to `path`: rendered to PNG when `path` ends in `.png`, else as SVG.
///
/// # Errors
/// A file that cannot be written, a picture that cannot be rendered.
pub(crate) fn write_picture(path: &Path, svg: &str) -> Result<()> {
    let is_png = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let bytes = if is_png { png(svg)? } else { svg.as_bytes().to_vec() };
    std::fs::write(path, bytes).with_context(|| format!("cannot write {}", path.display()))
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let (t, step) = ticks(-0.37, 1.92, 5);
        assert_eq!(step, 0.5);
        assert_eq!(t, vec![0.0, 0.5, 1.0, 1.5]);
        let (t, step) = ticks(0.0, 9.8, 8);
        assert_eq!(step, 2.0);
        assert_eq!(t.len(), 5);
        let (t, step) = ticks(-2.3e-4, 1.1e-4, 5);
        assert!((step - 1e-4).abs() < 1e-18 && t.len() == 4, "{t:?} {step}");
        assert_eq!(tick_label(-0.0, 0.5), "0.0");
        assert_eq!(tick_label(2.0, 2.0), "2");
        assert_eq!(tick_label(0.25, 0.05), "0.25");
        // Degenerate ranges still give one tick.
        assert_eq!(ticks(1.0, 1.0, 5).0, vec![1.0]);
        assert_eq!(ticks(f64::NAN, 1.0, 5).0.len(), 1);
    }

    #[test]
    fn a_plot_has_ticks_a_grid_labels_a_legend_and_dashed_limits() {
        let times: Vec<f64> = (0..=100).map(|k| k as f64 * 0.02).collect();
        let v: Vec<f64> = times.iter().map(|t| (3.0 * t).sin()).collect();
        let gap: Vec<f64> =
            v.iter().enumerate().map(|(k, x)| if k == 50 { f64::NAN } else { *x }).collect();
        let panels = [
            Panel::new("position", "rad", vec![v.clone()]),
            Panel::new("velocity", "rad/s", vec![gap]).with_limits(&[1.5]),
        ];
        let svg = svg("test", &times, &panels, &["joint 0".to_owned()]);
        assert!(svg.contains("time (s)") && svg.contains("velocity (rad/s)"));
        assert!(svg.contains(">1.5<") || svg.contains(">1.0<"), "value ticks");
        assert!(svg.contains(">2.0<") || svg.contains(">2<"), "time ticks");
        assert_eq!(svg.matches("stroke-dasharray=\"7 4\"").count(), 3, "±limit and its legend");
        assert!(svg.contains("limits (dashed)") && svg.contains("joint 0"));
        assert_eq!(svg.matches("<polyline").count(), 3, "the NaN splits the second line");
        assert!(!svg.contains("NaN"));
    }

    #[test]
    fn a_scatter_has_one_circle_per_finite_point_in_each_view() {
        let points = vec![[0.0, 0.0], [1.0, 0.5], [f64::NAN, 1.0], [0.5, 2.0]];
        let views = [
            Cloud { title: "top", x: "x (m)", y: "y (m)", points: points.clone() },
            Cloud { title: "side", x: "x (m)", y: "z (m)", points },
        ];
        let svg = scatter("cloud", &views);
        assert_eq!(svg.matches("<circle").count(), 6);
        assert!(svg.contains("z (m)") && svg.contains(">top<") && !svg.contains("NaN"));
    }

    #[test]
    fn a_png_has_the_svg_size_and_its_text_drawn() {
        let times: Vec<f64> = (0..=50).map(|k| k as f64 * 0.02).collect();
        let panels = [Panel::new("position", "rad", vec![times.iter().map(|t| t.sin()).collect()])];
        let with_text = svg("a title with θ, ω and N·m", &times, &panels, &["joint 0".to_owned()]);
        let bytes = png(&with_text).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        // Width and height from the IHDR chunk.
        let w = u32::from_be_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]);
        assert_eq!(w, 900);
        // The text is drawn (with the embedded font): the same plot without its title renders
        // to a different image.
        let bare = with_text.replace("a title with θ, ω and N·m", "");
        assert_ne!(png(&bare).unwrap(), bytes);
        assert!(png("not svg").is_err());
    }
}
