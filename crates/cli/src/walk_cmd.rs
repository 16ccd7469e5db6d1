//! `linkwork walk [--steps N] [--step-length L] [--step-width W] [--single-support S]
//! [--double-support S] [--refine N] [--backend plan|sim] [--json] [--svg FILE]`: the 12-DoF
//! `biped` walks straight ahead — footsteps, Kajita's preview control, the dynamics filter and
//! whole-body IK — played back kinematically (`plan`: the multibody ZMP of the motion) or on
//! rapier's ground (`sim`: the measured centre of pressure).

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::{Args, ValueEnum};
use linkwork::description::{robots, urdf::UrdfOptions};
use linkwork::geometry::nalgebra::Point2;
use linkwork::locomotion::footsteps::{FootstepPlan, Side, Support};
use linkwork::locomotion::sim_walk::{SimWalkOptions, walk_in_sim};
use linkwork::locomotion::{BipedConfig, WalkingPattern, refine};
use serde::Serialize;

use crate::plot::{Panel, svg as time_plot};

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum WalkBackend {
    /// Kinematic play-back of the whole-body motion; the ZMP from its multibody dynamics.
    Plan,
    /// rapier's ground: position-driven joints, the centre of pressure of the contacts.
    Sim,
}

#[derive(Args, Debug)]
pub(crate) struct WalkArgs {
    /// Steps forward (then the trailing foot closes), at most 1000.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u16).range(0..=1000))]
    steps: u16,
    /// Step length, m (negative: backwards).
    #[arg(long, default_value_t = 0.05, allow_hyphen_values = true)]
    step_length: f64,
    /// Lateral distance between the feet, m (wider than the 0.08 m sole).
    #[arg(long, default_value_t = 0.1)]
    step_width: f64,
    /// Single-support time per step, s.
    #[arg(long, default_value_t = 0.4)]
    single_support: f64,
    /// Double-support time per step, s.
    #[arg(long, default_value_t = 0.1)]
    double_support: f64,
    /// Rounds of the dynamics filter (Kajita's second preview stage on the multibody ZMP).
    #[arg(long, default_value_t = 2)]
    refine: usize,
    /// Where the walk runs.
    #[arg(long, value_enum, default_value = "plan")]
    backend: WalkBackend,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Draw the walk: footprints, ZMP reference and actual, CoM, top view and x/y over time.
    #[arg(long, visible_alias = "png")]
    svg: Option<PathBuf>,
}

#[derive(Serialize)]
struct Tracking {
    /// RMS distance to the ZMP reference, m.
    rms: f64,
    /// Largest distance, m.
    max: f64,
}

#[derive(Serialize)]
struct Footstep {
    side: &'static str,
    x: f64,
    y: f64,
    yaw: f64,
}

#[derive(Serialize)]
struct WalkJson {
    robot: &'static str,
    backend: &'static str,
    steps: usize,
    duration: f64,
    footsteps: Vec<Footstep>,
    /// The cart-table's ZMP (preview control) against the reference.
    cart_table: Tracking,
    /// The largest multibody ZMP error of the pattern before each dynamics-filter round and
    /// after the last, m.
    dynamics_filter: Vec<f64>,
    /// The actual ZMP — the multibody ZMP (plan) or the measured CoP (sim) — against the
    /// reference.
    zmp_tracking: Tracking,
    /// The smallest margin of the actual ZMP to the support polygon, m (sim: outside the
    /// exchange windows).
    min_margin: f64,
    fell: bool,
    fell_at: Option<f64>,
    /// `[t, x, y, z]` of the centre of mass every 20 ms (s, m).
    com_path: Vec<[f64; 4]>,
    /// The largest whole-body IK error, m or rad.
    ik_error: f64,
}

/// One run's series for the report and the picture.
pub(crate) struct Series {
    pub(crate) t: Vec<f64>,
    pub(crate) reference: Vec<Point2<f64>>,
    pub(crate) actual: Vec<Option<Point2<f64>>>,
    pub(crate) com: Vec<[f64; 3]>,
    pub(crate) margin: f64,
    pub(crate) fell_at: Option<f64>,
    pub(crate) ik_error: f64,
}

pub(crate) fn walk(args: &WalkArgs, out: &mut dyn Write) -> Result<()> {
    let model = robots::load("biped", &UrdfOptions::floating())?.model;
    let config = BipedConfig::default();
    let gait = linkwork::locomotion::footsteps::GaitParams {
        step_width: args.step_width,
        single_support: args.single_support,
        double_support: args.double_support,
        ..config.gait()
    };
    let plan = FootstepPlan::straight(usize::from(args.steps), args.step_length, gait)?;
    let pattern = WalkingPattern::new(plan, config.preview(&model)?)?;
    let (cart_rms, cart_max) =
        distances((0..pattern.len()).map(|k| (pattern.cart(k).zmp, pattern.zmp_reference(k))));
    let (pattern, playback, filter) = refine(&model, &config, pattern, args.refine)?;
    let series = match args.backend {
        WalkBackend::Plan => {
            let mut margin = f64::INFINITY;
            let mut com = Vec::with_capacity(pattern.len());
            let mut data = linkwork::dynamics::Data::new(&model);
            for (k, q) in playback.q.iter().enumerate() {
                let support = pattern.plan().support_at(pattern.time(k))?;
                margin = margin.min(support.margin(&playback.zmp[k])?);
                com.push((*linkwork::dynamics::center_of_mass(&model, &mut data, q)?).into());
            }
            Series {
                t: (0..pattern.len()).map(|k| pattern.time(k)).collect(),
                reference: (0..pattern.len()).map(|k| pattern.zmp_reference(k)).collect(),
                actual: playback.zmp.iter().map(|p| Some(*p)).collect(),
                com,
                margin,
                fell_at: None,
                ik_error: playback.ik_error,
            }
        }
        WalkBackend::Sim => {
            let report = walk_in_sim(&model, &config, &pattern, &SimWalkOptions::default())?;
            Series {
                t: report.samples.iter().map(|s| s.t).collect(),
                reference: report.samples.iter().map(|s| s.zmp_reference).collect(),
                actual: report.samples.iter().map(|s| s.cop).collect(),
                com: report.samples.iter().map(|s| s.com.into()).collect(),
                margin: report.cop_margin().0,
                fell_at: report.fell,
                ik_error: report.ik_error,
            }
        }
    };
    let (rms, max) = distances(
        series.actual.iter().zip(&series.reference).filter_map(|(a, r)| a.map(|a| (a, *r))),
    );
    if let Some(path) = &args.svg {
        crate::plot::write_picture(path, &picture(&pattern, &series))?;
    }
    let backend = match args.backend {
        WalkBackend::Plan => "plan",
        WalkBackend::Sim => "sim",
    };
    if args.json {
        let stride = (0.02 / pattern.dt()).round().max(1.0) as usize;
        let json = WalkJson {
            robot: "biped",
            backend,
            steps: usize::from(args.steps),
            duration: pattern.plan().duration(),
            footsteps: pattern
                .plan()
                .steps()
                .iter()
                .map(|s| Footstep {
                    side: if s.side == Side::Left { "left" } else { "right" },
                    x: s.foot.centre.x,
                    y: s.foot.centre.y,
                    yaw: s.foot.yaw,
                })
                .collect(),
            cart_table: Tracking { rms: cart_rms, max: cart_max },
            dynamics_filter: filter,
            zmp_tracking: Tracking { rms, max },
            min_margin: series.margin,
            fell: series.fell_at.is_some(),
            fell_at: series.fell_at,
            com_path: series
                .t
                .iter()
                .zip(&series.com)
                .step_by(stride)
                .map(|(t, c)| [*t, c[0], c[1], c[2]])
                .collect(),
            ik_error: series.ik_error,
        };
        serde_json::to_writer(&mut *out, &json)?;
        writeln!(out)?;
        return Ok(());
    }
    let what = match args.backend {
        WalkBackend::Plan => "multibody ZMP",
        WalkBackend::Sim => "measured CoP",
    };
    writeln!(
        out,
        "biped, {} steps of {} m ({} m wide, {} s + {} s), {:.2} s, backend {backend}",
        args.steps,
        args.step_length,
        args.step_width,
        args.single_support,
        args.double_support,
        pattern.plan().duration()
    )?;
    writeln!(
        out,
        "cart-table ZMP vs reference: RMS {:.2} mm, max {:.2} mm",
        cart_rms * 1e3,
        cart_max * 1e3
    )?;
    let filter_mm: Vec<String> = filter.iter().map(|e| format!("{:.2}", e * 1e3)).collect();
    writeln!(
        out,
        "dynamics filter, largest multibody ZMP error per round: {} mm",
        filter_mm.join(" → ")
    )?;
    writeln!(
        out,
        "{what} vs reference: RMS {:.2} mm, max {:.2} mm; smallest margin to the support polygon {:.2} mm",
        rms * 1e3,
        max * 1e3,
        series.margin * 1e3
    )?;
    let (start, end) = (series.com.first(), series.com.last());
    if let (Some(a), Some(b)) = (start, end) {
        writeln!(
            out,
            "centre of mass: ({:.3}, {:.3}, {:.3}) → ({:.3}, {:.3}, {:.3}) m",
            a[0], a[1], a[2], b[0], b[1], b[2]
        )?;
    }
    match series.fell_at {
        Some(t) => writeln!(out, "fell at {t:.3} s")?,
        None => writeln!(out, "did not fall")?,
    }
    Ok(())
}

/// RMS and largest distance of the pairs.
fn distances(pairs: impl Iterator<Item = (Point2<f64>, Point2<f64>)>) -> (f64, f64) {
    let (mut sum, mut max, mut n) = (0.0, 0.0f64, 0usize);
    for (a, b) in pairs {
        let e = (a - b).norm();
        sum += e * e;
        max = max.max(e);
        n += 1;
    }
    ((sum / n.max(1) as f64).sqrt(), max)
}

/// The top view (footprints, the ZMP reference and the actual, the CoM) above x and y over time.
pub(crate) fn picture(pattern: &WalkingPattern, series: &Series) -> String {
    use std::fmt::Write as _;
    let plan = pattern.plan();
    let mut feet = vec![plan.start()[0], plan.start()[1]];
    feet.extend(plan.steps().iter().map(|s| s.foot));
    let (mut lo, mut hi) = (
        Point2::new(f64::INFINITY, f64::INFINITY),
        Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for f in &feet {
        if let Ok(corners) = f.corners() {
            for c in corners {
                lo = lo.inf(&c);
                hi = hi.sup(&c);
            }
        }
    }
    let margin = 0.03;
    let (lo, hi) =
        (lo - Point2::new(margin, margin).coords, hi + Point2::new(margin, margin).coords);
    let width = 900.0;
    let scale = (width - 60.0) / (hi.x - lo.x).max(1e-9);
    let height = (hi.y - lo.y) * scale + 60.0;
    let px = |p: &Point2<f64>| (30.0 + (p.x - lo.x) * scale, 30.0 + (hi.y - p.y) * scale);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{:.0}" font-family="sans-serif" font-size="12">"#,
        height + 530.0
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(s, r#"<text x="30" y="20" font-size="15">biped walk, top view (m)</text>"#);
    for (i, f) in feet.iter().enumerate() {
        if let Ok(corners) = f.corners() {
            let points: Vec<String> = corners
                .iter()
                .map(|c| {
                    let (x, y) = px(c);
                    format!("{x:.1},{y:.1}")
                })
                .collect();
            let fill = if i < 2 { "#bbb" } else { "#9ec1e8" };
            let _ = writeln!(
                s,
                r##"<polygon points="{}" fill="{fill}" fill-opacity="0.25" stroke="#555" stroke-width="0.8"><title>footprint {i}</title></polygon>"##,
                points.join(" ")
            );
        }
    }
    let polyline = |s: &mut String,
                    points: &mut dyn Iterator<Item = Point2<f64>>,
                    colour: &str,
                    name: &str| {
        let p: Vec<String> = points
            .map(|p| {
                let (x, y) = px(&p);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="1.2" stroke-opacity="0.85"><title>{name}</title></polyline>"#,
            p.join(" ")
        );
    };
    // The colours of the time panels below (the plotter's first three).
    polyline(&mut s, &mut series.reference.iter().copied(), "#1f77b4", "ZMP reference");
    polyline(&mut s, &mut series.actual.iter().flatten().copied(), "#ff7f0e", "ZMP actual");
    polyline(
        &mut s,
        &mut series.com.iter().map(|c| Point2::new(c[0], c[1])),
        "#2ca02c",
        "centre of mass",
    );
    let legend =
        [("#1f77b4", "ZMP reference"), ("#ff7f0e", "ZMP actual"), ("#2ca02c", "centre of mass")];
    for (i, (colour, name)) in legend.iter().enumerate() {
        let x = 30.0 + 170.0 * i as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{x}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}" stroke-width="3"/><text x="{:.1}" y="{:.1}">{name}</text>"#,
            height - 8.0,
            x + 20.0,
            height - 8.0,
            x + 25.0,
            height - 4.0
        );
    }
    let actual = |axis: usize| {
        series.actual.iter().map(|p| p.map_or(f64::NAN, |p| p[axis])).collect::<Vec<f64>>()
    };
    let reference = |axis: usize| series.reference.iter().map(|p| p[axis]).collect::<Vec<f64>>();
    let com = |axis: usize| series.com.iter().map(|c| c[axis]).collect::<Vec<f64>>();
    let panels = [
        Panel::new("x", "m", vec![reference(0), actual(0), com(0)]),
        Panel::new("y", "m", vec![reference(1), actual(1), com(1)]),
    ];
    let names =
        vec!["ZMP reference".to_owned(), "ZMP actual".to_owned(), "centre of mass".to_owned()];
    let singles = plan.phases().iter().filter(|p| matches!(p.support, Support::Single(_))).count();
    let title = format!("over time: {singles} single supports");
    let below = time_plot(&title, &series.t, &panels, &names);
    let _ = writeln!(s, r#"<g transform="translate(0 {:.0})">"#, height + 10.0);
    s.push_str(&below);
    let _ = writeln!(s, "</g>");
    s.push_str("</svg>\n");
    s
}
