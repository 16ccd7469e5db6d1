//! A small SVG line plotter (no fonts or system libraries): stacked panels sharing the time axis,
//! one polyline per series, with round-number ticks and a light grid on both axes, axis labels
//! with units, a legend with line swatches, and limits drawn as dashed lines.

use std::fmt::Write as _;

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
}
