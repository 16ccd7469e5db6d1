//! The trajectory part of `linkwork demo` (lectures 6–7): the PUMA 560 moves between two
//! configurations by a phase-synchronised trapezoid and by a jerk-limited S-curve under the
//! same velocity and acceleration limits; both are checked exactly against the limits, their
//! torques computed by RNEA, and each is drawn as an SVG file the demo names. Then a spline path
//! through waypoints is timed optimally, first under velocity and acceleration limits, then with
//! joint torque limits too, and drawn with its torque profile.

use std::io::Write;

use anyhow::{Result, ensure};
use linkwork::description::robots;
use linkwork::description::urdf::UrdfOptions;
use linkwork::dynamics::{Data, rnea};
use linkwork::trajectory::limits::{Limits, first_violation, max_abs_derivative};
use linkwork::trajectory::torque::torques;
use linkwork::trajectory::{
    CubicSpline, JerkLimited, JerkLimits, Synchronization, TimeOptimal, TimeOptimalOptions,
    TimeSeries, TorqueLimits, Trajectory, TrapezoidMove, WaypointVelocities, sample_series,
};

use super::report::{Pictures, section};
use crate::plot::{Panel, svg};

/// The columns of `m` (one per joint) as lines of a plot.
fn columns(m: &linkwork::geometry::nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.ncols()).map(|k| m.column(k).iter().copied().collect()).collect()
}

/// Position, velocity, acceleration and `last` (jerk unless given) of `series` as an SVG file,
/// the velocity, acceleration and jerk `limits` (per joint; empty: none) dashed.
fn draw_with(
    series: &TimeSeries,
    title: &str,
    limits: [&[f64]; 3],
    last: Option<Panel<'_>>,
) -> String {
    let jerk = Panel::new("jerk", "rad/s³", columns(&series.jerk)).with_limits(limits[2]);
    let panels = [
        Panel::new("position", "rad", columns(&series.position)),
        Panel::new("velocity", "rad/s", columns(&series.velocity)).with_limits(limits[0]),
        Panel::new("acceleration", "rad/s²", columns(&series.acceleration)).with_limits(limits[1]),
        last.unwrap_or(jerk),
    ];
    let names: Vec<String> = (1..=series.position.ncols()).map(|k| format!("joint {k}")).collect();
    svg(title, &series.times, &panels, &names)
}

fn draw(series: &TimeSeries, title: &str, limits: [&[f64]; 3]) -> String {
    draw_with(series, title, limits, None)
}

pub(super) fn profiles(out: &mut dyn Write, pictures: &mut Pictures) -> Result<()> {
    section(out, "10. Trajectories of the PUMA 560 (lectures 6–7): trapezoid vs jerk-limited")?;
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let q0 = [0.0, -0.8, 0.5, 0.0, 0.4, 0.0];
    let q1 = [1.2, 0.2, -0.4, 1.5, -0.3, 2.0];
    let vmax = [1.0, 1.0, 1.2, 2.5, 2.5, 2.5];
    let amax = [2.0, 2.0, 2.5, 6.0, 6.0, 6.0];
    let jmax = [15.0, 15.0, 20.0, 60.0, 60.0, 60.0];
    let trapezoid = TrapezoidMove::rest_to_rest(&q0, &q1, &vmax, &amax, Synchronization::Phase)?;
    let jerk =
        JerkLimits { velocity: vmax.to_vec(), acceleration: amax.to_vec(), jerk: jmax.to_vec() };
    let s_curve = JerkLimited::rest_to_rest(&q0, &q1, &jerk, Synchronization::Phase)?;
    let limits =
        Limits { velocity: Some(vmax.to_vec()), acceleration: Some(amax.to_vec()), jerk: None };
    ensure!(first_violation(&trapezoid, &limits, 1e-9)?.is_none(), "the trapezoid breaks a limit");
    let with_jerk = Limits { jerk: Some(jmax.to_vec()), ..limits };
    ensure!(first_violation(&s_curve, &with_jerk, 1e-9)?.is_none(), "the S-curve breaks a limit");
    writeln!(out, "From Θ = {q0:?} to {q1:?} (rad), |Θ̇| ≤ {vmax:?}, |Θ̈| ≤ {amax:?}:")?;
    let t_trap = trapezoid.duration();
    let t_jerk = s_curve.duration();
    writeln!(
        out,
        "  phase-synchronised trapezoid: {t_trap:.3} s, velocity continuous, acceleration jumps (C1)"
    )?;
    let peak_jerk = max_abs_derivative(&s_curve, 3);
    writeln!(
        out,
        "  jerk-limited S-curve (|jerk| ≤ {jmax:?}): {t_jerk:.3} s (+{:.1} %), acceleration continuous (C2), peak jerk of joint 1 {:.2} rad/s³",
        100.0 * (t_jerk / t_trap - 1.0),
        peak_jerk[0].value.abs()
    )?;
    ensure!(t_jerk >= t_trap - 1e-9, "limiting the jerk cannot make the move faster");
    let no_limit = [f64::INFINITY; 6];
    let tau_trap = torques(&model, &trapezoid, &no_limit, 2000)?;
    let tau_jerk = torques(&model, &s_curve, &no_limit, 2000)?;
    writeln!(
        out,
        "  peak |τ| (N·m), joints 1–3:   trapezoid {:.2?}   S-curve {:.2?}",
        &tau_trap.max[..3],
        &tau_jerk.max[..3]
    )?;
    let trapezoid_series = sample_series(&trapezoid, 0.002)?;
    let s_curve_series = sample_series(&s_curve, 0.002)?;
    pictures.add(
        "puma_trapezoid.svg",
        "PUMA 560: the phase-synchronised trapezoid, its limits dashed (section 10)",
        || {
            Ok(draw(
                &trapezoid_series,
                &format!("PUMA 560, phase-synchronised trapezoid, {t_trap:.3} s"),
                [&vmax, &amax, &[]],
            ))
        },
    )?;
    pictures.add(
        "puma_jerk_limited.svg",
        "PUMA 560: the jerk-limited S-curve, its limits dashed (section 10)",
        || {
            Ok(draw(
                &s_curve_series,
                &format!("PUMA 560, jerk-limited S-curve, {t_jerk:.3} s"),
                [&vmax, &amax, &jmax],
            ))
        },
    )?;
    writeln!(out, "  plots: puma_trapezoid.svg, puma_jerk_limited.svg")?;
    writeln!(out)?;
    Ok(())
}

/// Section 11: a time-optimal traversal of a spline path, with and without torque limits.
pub(super) fn time_optimal(out: &mut dyn Write, pictures: &mut Pictures) -> Result<()> {
    section(out, "11. Time-optimal path parameterisation of the PUMA 560 with torque limits")?;
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let waypoints = vec![
        vec![0.0, -0.8, 0.5, 0.0, 0.4, 0.0],
        vec![0.5, -0.2, 0.1, 0.6, 0.1, 0.8],
        vec![0.9, 0.1, -0.3, 1.2, -0.2, 1.5],
        vec![1.2, 0.2, -0.4, 1.5, -0.3, 2.0],
    ];
    let path = CubicSpline::new(
        &waypoints,
        &[0.0, 1.0, 2.0, 3.0],
        WaypointVelocities::continuous_at_rest(6),
    )?;
    let vmax = [2.0, 2.0, 2.0, 4.0, 4.0, 4.0];
    let amax = [10.0, 10.0, 10.0, 20.0, 20.0, 20.0];
    let tmax = [15.0, 45.0, 10.0, 1.0, 1.0, 1.0];
    let intervals = 400;
    let free = TimeOptimal::new(&path, &vmax, &amax, intervals)?;
    let mut options = TimeOptimalOptions::new(&vmax, &amax, intervals);
    options.torque = Some(TorqueLimits { model: &model, max_torque: &tmax });
    let limited = TimeOptimal::with_options(&path, &options)?;
    let limits =
        Limits { velocity: Some(vmax.to_vec()), acceleration: Some(amax.to_vec()), jerk: None };
    for (name, motion) in [("kinematic", &free), ("torque-limited", &limited)] {
        ensure!(
            first_violation(motion, &limits, 1e-9)?.is_none(),
            "the {name} traversal breaks a velocity or acceleration limit"
        );
    }
    let no_limit = [f64::INFINITY; 6];
    let tau_free = torques(&model, &free, &no_limit, 4000)?;
    let loose: Vec<f64> = tmax.iter().map(|t| t * (1.0 + 1e-9)).collect();
    let tau_limited = torques(&model, &limited, &loose, 4000)?;
    ensure!(tau_limited.first_violation.is_none(), "the torque-limited traversal breaks a limit");
    ensure!(limited.duration() >= free.duration() - 1e-9, "torque limits cannot speed it up");
    writeln!(
        out,
        "A C² spline through {} waypoints (s ∈ [0, 3]), {intervals} grid intervals, |Θ̇| ≤ {vmax:?}, |Θ̈| ≤ {amax:?}:",
        waypoints.len()
    )?;
    writeln!(
        out,
        "  velocity and acceleration limits only: {:.3} s, peak |τ| (N·m) {:.2?}",
        free.duration(),
        tau_free.max
    )?;
    let share: Vec<f64> = tau_limited.max.iter().zip(&tmax).map(|(m, t)| m / t).collect();
    writeln!(
        out,
        "  with |τ| ≤ {tmax:?} N·m: {:.3} s (+{:.1} %), peak |τ|/limit {:.3?}",
        limited.duration(),
        100.0 * (limited.duration() / free.duration() - 1.0),
        share
    )?;
    writeln!(
        out,
        "  no limit exceeded anywhere: velocity and acceleration exactly (the polynomial pieces), torque on 4001 RNEA samples"
    )?;
    let series = sample_series(&limited, 0.002)?;
    let mut data = Data::new(&model);
    let mut torque = series.velocity.clone();
    for r in 0..series.times.len() {
        let row = |m: &linkwork::geometry::nalgebra::DMatrix<f64>| -> Vec<f64> {
            m.row(r).iter().copied().collect()
        };
        let tau = rnea(
            &model,
            &mut data,
            &row(&series.position),
            &row(&series.velocity),
            &row(&series.acceleration),
        )?;
        for k in 0..6 {
            torque[(r, k)] = tau[k];
        }
    }
    pictures.add(
        "puma_time_optimal.svg",
        "PUMA 560: time-optimal under torque limits, the limits dashed (section 11)",
        || {
            Ok(draw_with(
                &series,
                &format!("PUMA 560, time-optimal under torque limits, {:.3} s", limited.duration()),
                [&vmax, &amax, &[]],
                Some(Panel::new("torque", "N·m", columns(&torque)).with_limits(&tmax)),
            ))
        },
    )?;
    writeln!(out, "  plot: puma_time_optimal.svg")?;
    writeln!(out)?;
    Ok(())
}
