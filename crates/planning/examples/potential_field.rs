//! The potential field method of lecture 12 on a U-shaped trap: a cup of three boxes open
//! toward the start, the goal behind its base. Plain descent of the notes' field
//! (`F_goal = −κ_ρ (x − x_goal)`, `U = ½ η (1/ρ − 1/ρ0)²` within `ρ0` of each obstacle) stalls
//! in the cup; random walks (Barraquand–Latombe) and a numerical navigation function escape.
//!
//! Writes an SVG picture — the potential as a coloured grid, the obstacles, the stalled descent
//! and the escaped paths — to the first argument, default `target/potential_field.svg`.
//!
//! Checks: the descent stalls at (5.5, 5) by "no progress"; random walks escape for ≥ 95 of 100
//! seeds, the navigation function always; every path passes the dense re-check; a shortcut
//! escaped path is no shorter than the exact optimum round the cup.
#![allow(clippy::print_stdout)]

use std::fmt::Write as _;
use std::time::Instant;

use linkwork_planning::potential::{
    BoundedWorld, DescentOptions, Escape, PotentialField, Stop, plan_potential,
};
use linkwork_planning::space::path_length;
use linkwork_planning::{AxisBox, BoxWorld, DEFAULT_RESOLUTION, Problem};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let b = |lo: [f64; 2], hi: [f64; 2]| AxisBox::new("box", lo.to_vec(), hi.to_vec());
    let world = BoxWorld::new(2)
        .with_obstacle("base", b([6.0, 3.0], [6.5, 7.0])?)?
        .with_obstacle("lower arm", b([3.5, 2.5], [6.5, 3.0])?)?
        .with_obstacle("upper arm", b([3.5, 7.0], [6.5, 7.5])?)?;
    let problem = Problem::new(
        b([0.0, 0.0], [10.0, 10.0])?,
        world,
        vec![2.0, 5.0],
        vec![9.0, 5.0],
        DEFAULT_RESOLUTION,
    )?;
    let field = PotentialField::new(1.0, 1.0, 1.0)?;
    println!("field: κ_ρ = 1, η = 1, ρ0 = 1; step 0.05; walls of the bounds repel too");

    // Plain descent: it stalls in front of the base.
    let plain = DescentOptions { escape: Escape::None, ..DescentOptions::default() };
    let (plan, report) = plan_potential(&problem, &field, &plain)?;
    let stall = report.stall.clone().ok_or("the plain descent did not stall")?;
    assert!(!plan.solved && plan.path.is_empty() && report.first_stop == Stop::NoProgress);
    assert!((stall[0] - 5.5).abs() < 1e-9 && stall[1] == 5.0, "{stall:?}");
    let u = field.potential(
        &BoundedWorld { world: problem.validity(), walls: Some(problem.bounds()) },
        problem.goal(),
        &stall,
    )?;
    println!(
        "plain descent: stalled at ({:.3}, {:.3}) after {} steps ({:?}), potential {u:.4}; not solved ({})",
        stall[0],
        stall[1],
        report.descent.len() - 1,
        report.first_stop,
        plan.reason
    );

    // Random walks, 100 seeds.
    let mut lengths = Vec::new();
    let mut times = Vec::new();
    let mut walks = 0;
    let mut escaped = None;
    for seed in 0..100 {
        let options = DescentOptions { seed, ..DescentOptions::default() };
        let t = Instant::now();
        let (plan, report) = plan_potential(&problem, &field, &options)?;
        times.push(t.elapsed().as_secs_f64());
        walks += report.walks;
        if plan.solved {
            assert!(problem.path_valid(&plan.path), "seed {seed}");
            lengths.push(plan.length);
            if escaped.is_none() {
                escaped = Some((seed, plan.path.clone(), report));
            }
        }
    }
    let solved = lengths.len();
    assert!(solved >= 95, "random walks escaped for {solved} of 100 seeds");
    lengths.sort_by(f64::total_cmp);
    let (seed, walk_path, walk_report) = escaped.ok_or("no seed escaped")?;
    println!(
        "random walks: escaped for {solved} of 100 seeds ({walks} walks in all); median path length {:.2} (raw, walks included)",
        lengths[solved / 2]
    );
    println!(
        "  seed {seed}: {} walks ({} steps), {} descent steps, {} minima met, {} escapes",
        walk_report.walks,
        walk_report.walk_steps,
        walk_report.descent_steps,
        walk_report.minima,
        walk_report.escapes
    );
    let shortcut = DescentOptions { seed, simplify: true, ..DescentOptions::default() };
    let (short, _) = plan_potential(&problem, &field, &shortcut)?;
    // The exact optimum round the cup: round (3.5, 2.5) and (6.5, 2.5).
    let optimum = 8.5f64.sqrt() + 3.0 + 12.5f64.sqrt();
    assert!(short.solved && problem.path_valid(&short.path));
    assert!(short.length >= optimum - 1e-9 && short.length < 1.05 * optimum, "{}", short.length);
    println!(
        "  shortcut: length {:.4} (the exact optimum round the cup is {optimum:.4})",
        short.length
    );

    // The navigation function.
    let nav = DescentOptions {
        escape: Escape::NavigationFunction { cells_per_axis: 100 },
        ..DescentOptions::default()
    };
    let t = Instant::now();
    let (nav_plan, nav_report) = plan_potential(&problem, &field, &nav)?;
    let nav_time = t.elapsed().as_secs_f64();
    assert!(nav_plan.solved && problem.path_valid(&nav_plan.path) && nav_report.navigation);
    assert!(nav_plan.length > optimum && nav_plan.length < 3.5 + 1.2 * optimum);
    println!(
        "navigation function: solved from the stall, {} cells reached, path length {:.4} ({} states)",
        nav_report.navigation_cells,
        nav_plan.length,
        nav_plan.path.len()
    );

    // Speed: the plain descent repeated, per step; plans per seed.
    let runs = 200;
    let t = Instant::now();
    let mut steps = 0;
    for _ in 0..runs {
        steps += plan_potential(&problem, &field, &plain)?.1.descent_steps;
    }
    let per_step = t.elapsed().as_secs_f64() / steps as f64;
    times.sort_by(f64::total_cmp);
    println!(
        "time: {:.0} ns per descent step (force, motion check, potential); random-walk plan median {:.2} ms (max {:.2} ms); navigation plan {:.2} ms",
        per_step * 1e9,
        times[times.len() / 2] * 1e3,
        times[times.len() - 1] * 1e3,
        nav_time * 1e3
    );

    let svg = picture(&problem, &field, &report.descent, &walk_path, &nav_plan.path)?;
    assert_eq!(svg.matches("<polyline").count(), 3);
    let out = std::env::args().nth(1).unwrap_or_else(|| "target/potential_field.svg".into());
    let out = std::path::Path::new(&out);
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(out, &svg)?;
    println!("picture: {} ({} bytes)", out.display(), svg.len());
    assert!(path_length(&walk_path) > 0.0);
    Ok(())
}

/// The potential as a grid of coloured cells (log scale), the boxes, the stalled descent (red),
/// a random-walk escape (blue) and the navigation function's path (green).
fn picture(
    problem: &Problem<BoxWorld>,
    field: &PotentialField,
    descent: &[Vec<f64>],
    walk: &[Vec<f64>],
    nav: &[Vec<f64>],
) -> Result<String, Box<dyn std::error::Error>> {
    let (size, n) = (500.0, 100usize);
    let scale = size / 10.0;
    let px = |q: &[f64]| (q[0] * scale, size - q[1] * scale);
    let world = BoundedWorld { world: problem.validity(), walls: Some(problem.bounds()) };
    let mut s = String::new();
    writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{size}" height="{size}" viewBox="0 0 {size} {size}">"#
    )?;
    let cell = 10.0 / n as f64;
    let top = (1.0f64 + 60.0).ln();
    for i in 0..n {
        for j in 0..n {
            let q = [(i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell];
            let Ok(u) = field.potential(&world, problem.goal(), &q) else { continue };
            let t = ((1.0 + u).ln() / top).clamp(0.0, 1.0);
            let (x, y) = px(&[i as f64 * cell, (j + 1) as f64 * cell]);
            writeln!(
                s,
                r#"<rect x="{x:.1}" y="{y:.1}" width="{w:.2}" height="{w:.2}" fill="{}"/>"#,
                colour(t),
                w = cell * scale + 0.05
            )?;
        }
    }
    for (_, o) in problem.validity().obstacles() {
        let (x, y) = px(&[o.lo()[0], o.hi()[1]]);
        writeln!(
            s,
            r##"<rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="#333"/>"##,
            (o.hi()[0] - o.lo()[0]) * scale,
            (o.hi()[1] - o.lo()[1]) * scale
        )?;
    }
    for (path, colour, width) in
        [(walk, "#1f5fd0", 1.0), (nav, "#20a040", 2.5), (descent, "#e02020", 2.5)]
    {
        let points: Vec<String> = path
            .iter()
            .map(|q| {
                let (x, y) = px(q);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="{width}"/>"#,
            points.join(" ")
        )?;
    }
    for (q, c) in [(problem.start(), "#e02020"), (problem.goal(), "#20a040")] {
        let (x, y) = px(q);
        writeln!(s, r#"<circle cx="{x:.1}" cy="{y:.1}" r="5" fill="{c}"/>"#)?;
    }
    if let Some(q) = descent.last() {
        let (x, y) = px(q);
        writeln!(s, r#"<circle cx="{x:.1}" cy="{y:.1}" r="4" fill="none" stroke="white"/>"#)?;
    }
    s.push_str("</svg>\n");
    Ok(s)
}

/// Dark blue (low) through teal to yellow (high), `t` in [0, 1].
fn colour(t: f64) -> String {
    let stops =
        [(0.0, [30.0, 30.0, 110.0]), (0.5, [40.0, 150.0, 140.0]), (1.0, [250.0, 230.0, 80.0])];
    let k = if t < 0.5 { 0 } else { 1 };
    let (t0, a) = stops[k];
    let (t1, b) = stops[k + 1];
    let f = (t - t0) / (t1 - t0);
    let c: Vec<u8> = (0..3).map(|i| (a[i] + f * (b[i] - a[i])).round() as u8).collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}
