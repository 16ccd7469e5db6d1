//! A small SVG line plotter (no fonts or system libraries): stacked panels sharing the time axis,
//! one polyline per series, with the value range and a legend written as text elements.

use std::fmt::Write as _;

/// One panel: a title, a unit, and one series of values per line (each as long as `times`).
pub(crate) struct Panel<'a> {
    pub(crate) title: &'a str,
    pub(crate) unit: &'a str,
    pub(crate) lines: Vec<Vec<f64>>,
}

const COLORS: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// The panels stacked (each 760 × 170 px of plot), the time axis (s) at the bottom, lines named
/// `names` in the legend.
pub(crate) fn svg(title: &str, times: &[f64], panels: &[Panel<'_>], names: &[String]) -> String {
    let (width, height, left, top, gap) = (900.0, 170.0, 90.0, 40.0, 40.0);
    let plot_w = width - left - 30.0;
    let total_h = top + panels.len() as f64 * (height + gap) + 30.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{total_h}" viewBox="0 0 {width} {total_h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(s, r#"<text x="{left}" y="22" font-size="15">{}</text>"#, escape(title));
    let (t0, t1) = (times.first().copied().unwrap_or(0.0), times.last().copied().unwrap_or(1.0));
    let span_t = if t1 > t0 { t1 - t0 } else { 1.0 };
    for (p, panel) in panels.iter().enumerate() {
        let y0 = top + p as f64 * (height + gap);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for line in &panel.lines {
            for v in line.iter().filter(|v| v.is_finite()) {
                lo = lo.min(*v);
                hi = hi.max(*v);
            }
        }
        if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
            (lo, hi) = (lo.min(0.0) - 1.0, hi.max(0.0) + 1.0);
        }
        let pad = 0.05 * (hi - lo);
        let (lo, hi) = (lo - pad, hi + pad);
        let x = |t: f64| left + (t - t0) / span_t * plot_w;
        let y = |v: f64| y0 + (hi - v) / (hi - lo) * height;
        let _ = writeln!(
            s,
            r##"<rect x="{left}" y="{y0}" width="{plot_w}" height="{height}" fill="none" stroke="#444"/>"##
        );
        if lo < 0.0 && hi > 0.0 {
            let yz = y(0.0);
            let _ = writeln!(
                s,
                r##"<line x1="{left}" y1="{yz:.2}" x2="{:.2}" y2="{yz:.2}" stroke="#bbb" stroke-dasharray="4 3"/>"##,
                left + plot_w
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{left}" y="{:.1}">{} ({})</text>"#,
            y0 - 6.0,
            escape(panel.title),
            escape(panel.unit)
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{:.4}</text>"#,
            left - 6.0,
            y0 + 12.0,
            hi
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{:.4}</text>"#,
            left - 6.0,
            y0 + height,
            lo
        );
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
                if v.is_finite() {
                    let _ = write!(points, "{:.2},{:.2} ", x(*t), y(*v));
                } else {
                    flush(&mut points, &mut s);
                }
            }
            flush(&mut points, &mut s);
        }
    }
    let bottom = top + panels.len() as f64 * (height + gap) - gap + 16.0;
    let _ = writeln!(s, r#"<text x="{left}" y="{bottom:.1}">{t0:.3} s</text>"#);
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{bottom:.1}" text-anchor="end">{t1:.3} s</text>"#,
        left + plot_w
    );
    let mut lx = left + 150.0;
    for (k, name) in names.iter().enumerate() {
        let _ = writeln!(
            s,
            r#"<text x="{lx:.1}" y="{bottom:.1}" fill="{}">{}</text>"#,
            COLORS[k % COLORS.len()],
            escape(name)
        );
        // About 7 px a character at 12 px: the next name after this one and a gap.
        lx += 7.0 * name.chars().count() as f64 + 20.0;
    }
    s.push_str("</svg>\n");
    s
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}
