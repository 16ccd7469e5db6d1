//! `linkwork traj SPEC.json [--dt 0.001] [--json] [--svg FILE]`: one trajectory generator from a
//! JSON spec — its duration, continuity, the maxima of velocity, acceleration and jerk per
//! joint, and the series sampled every `dt` — and an SVG plot of position, velocity,
//! acceleration and jerk.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use linkwork::geometry::nalgebra::DMatrix;
use linkwork::trajectory::PiecewisePolynomial;
use linkwork::trajectory::limits::max_abs_derivative;
use linkwork::trajectory::{
    BSpline, Blend, CubicSpline, FormalTime, JerkLimited, JerkLimits, LinearInterpolation,
    PolynomialSegment, Sinusoid, State, Synchronization, TimeOptimal, TimeOptimalOptions,
    TimeSeries, TorqueLimits, Trajectory, TrapezoidMove, WaypointVelocities, sample_series,
};
use serde::{Deserialize, Serialize};

use crate::description_cmd::load_robot;
use crate::format;
use crate::input::read_json;
use crate::plot::{Panel, svg};
use linkwork::description::RootJoint;

#[derive(Args, Debug)]
pub(crate) struct TrajArgs {
    /// The generator and its inputs, a JSON file (schema in docs/cli.md).
    spec: PathBuf,
    /// Sampling period of the series (s).
    #[arg(long, default_value_t = 0.001, allow_negative_numbers = true)]
    dt: f64,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Also draw position, velocity, acceleration and jerk per joint into this SVG file.
    #[arg(long, visible_alias = "png")]
    svg: Option<PathBuf>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum SyncSpec {
    None,
    Time,
    Phase,
}

impl From<SyncSpec> for Synchronization {
    fn from(s: SyncSpec) -> Self {
        match s {
            SyncSpec::None => Synchronization::None,
            SyncSpec::Time => Synchronization::Time,
            SyncSpec::Phase => Synchronization::Phase,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StateSpec {
    position: Vec<f64>,
    velocity: Option<Vec<f64>>,
    acceleration: Option<Vec<f64>>,
}

impl StateSpec {
    fn state(&self) -> State {
        let zeros = || vec![0.0; self.position.len()];
        State {
            position: self.position.clone(),
            velocity: self.velocity.clone().unwrap_or_else(zeros),
            acceleration: self.acceleration.clone().unwrap_or_else(zeros),
        }
    }
}

#[derive(Deserialize)]
#[serde(untagged)]
enum VelocitiesSpec {
    Named(String),
    Given(Vec<Vec<f64>>),
}

#[derive(Deserialize)]
#[serde(tag = "generator", rename_all = "snake_case", deny_unknown_fields)]
enum Spec {
    Linear {
        a: Vec<f64>,
        b: Vec<f64>,
        max_velocity: Vec<f64>,
        period: f64,
    },
    Trapezoid {
        q0: Vec<f64>,
        q1: Vec<f64>,
        v0: Option<Vec<f64>>,
        v1: Option<Vec<f64>>,
        max_velocity: Vec<f64>,
        max_acceleration: Vec<f64>,
        sync: Option<SyncSpec>,
    },
    JerkLimited {
        start: StateSpec,
        target: StateSpec,
        max_velocity: Vec<f64>,
        max_acceleration: Vec<f64>,
        max_jerk: Vec<f64>,
        sync: Option<SyncSpec>,
    },
    Cubic {
        q0: Vec<f64>,
        qf: Vec<f64>,
        v0: Option<Vec<f64>>,
        vf: Option<Vec<f64>>,
        duration: f64,
    },
    Quintic {
        q0: Vec<f64>,
        qf: Vec<f64>,
        v0: Option<Vec<f64>>,
        vf: Option<Vec<f64>>,
        a0: Option<Vec<f64>>,
        af: Option<Vec<f64>>,
        duration: f64,
    },
    FormalTime {
        a: Vec<f64>,
        b: Vec<f64>,
        duration: f64,
        blend: Option<String>,
    },
    Spline {
        waypoints: Vec<Vec<f64>>,
        times: Vec<f64>,
        velocities: Option<VelocitiesSpec>,
    },
    Bspline {
        points: Vec<Vec<f64>>,
        times: Vec<f64>,
        order: Option<usize>,
    },
    TimeOptimal {
        waypoints: Vec<Vec<f64>>,
        knots: Option<Vec<f64>>,
        max_velocity: Vec<f64>,
        max_acceleration: Vec<f64>,
        robot: Option<String>,
        max_torque: Option<Vec<f64>>,
        start_speed: Option<f64>,
        end_speed: Option<f64>,
        intervals: Option<usize>,
    },
    Sinusoid {
        center: Vec<f64>,
        amplitude: Vec<f64>,
        frequency: Vec<f64>,
        phase: Option<Vec<f64>>,
        duration: f64,
    },
}

/// A built generator: polynomial pieces (exact maxima by their roots) or sinusoids (maxima in
/// closed form).
enum Built {
    Pieces(Box<dyn PiecewisePolynomial>),
    Sinusoid { motion: Sinusoid, amplitude: Vec<f64>, frequency: Vec<f64>, phase: Vec<f64> },
}

impl Built {
    fn trajectory(&self) -> &dyn Trajectory {
        match self {
            Built::Pieces(p) => p.as_ref(),
            Built::Sinusoid { motion, .. } => motion,
        }
    }

    /// The trajectory, owned.
    fn into_trajectory(self) -> Box<dyn Trajectory> {
        match self {
            Built::Pieces(p) => p,
            Built::Sinusoid { motion, .. } => Box::new(motion),
        }
    }

    /// Per coordinate, the largest |d^order q/dt^order| over the duration and when it occurs.
    fn maxima(&self, order: usize) -> Vec<Maximum> {
        match self {
            Built::Pieces(p) => max_abs_derivative(p.as_ref(), order)
                .into_iter()
                .map(|e| Maximum { value: e.value.abs(), time: e.time })
                .collect(),
            Built::Sinusoid { motion, amplitude, frequency, phase } => {
                let duration = motion.duration();
                (0..amplitude.len())
                    .map(|k| {
                        sinusoid_maximum(amplitude[k], frequency[k], phase[k], order, duration)
                    })
                    .collect()
            }
        }
    }
}

/// The trajectory of the spec file `path`, for commands that follow one (`linkwork control`).
pub(crate) fn load_reference(path: &std::path::Path) -> Result<Box<dyn Trajectory>> {
    let spec: Spec = read_json(path)?;
    Ok(build(&spec).with_context(|| format!("{}", path.display()))?.0.into_trajectory())
}

/// The largest |d^order/dt^order (A sin(ωt + φ))| on `[0, duration]`: `|A| |ω|^order` at the
/// first peak of `sin(ωt + φ + order·π/2)` when it falls within the duration, else the larger
/// end.
fn sinusoid_maximum(a: f64, w: f64, phi: f64, order: usize, duration: f64) -> Maximum {
    use core::f64::consts::{FRAC_PI_2, PI};
    let scale = a.abs() * w.abs().powi(order as i32);
    let theta = phi + order as f64 * FRAC_PI_2;
    if w != 0.0 && scale > 0.0 {
        // (+ 0.0 turns a −0 into 0.)
        let t = ((FRAC_PI_2 - theta) * w.signum()).rem_euclid(PI) / w.abs() + 0.0;
        if t <= duration {
            return Maximum { value: scale, time: t };
        }
    }
    let at = |t: f64| scale * (w * t + theta).sin().abs();
    let (start, end) = (at(0.0), at(duration));
    if end > start {
        Maximum { value: end, time: duration }
    } else {
        Maximum { value: start, time: 0.0 }
    }
}

fn or_zeros(v: &Option<Vec<f64>>, n: usize) -> Vec<f64> {
    v.clone().unwrap_or_else(|| vec![0.0; n])
}

/// The generator of `spec`, and notes on what it did differently from what was asked (phase
/// synchronisation that could not hold, a refined grid).
fn build(spec: &Spec) -> Result<(Built, Vec<String>)> {
    let mut notes = Vec::new();
    if let Spec::Sinusoid { center, amplitude, frequency, phase, duration } = spec {
        let phase = phase.clone().unwrap_or_else(|| vec![0.0; center.len()]);
        let motion = Sinusoid::new(center, amplitude, frequency, &phase, *duration)?;
        let built = Built::Sinusoid {
            motion,
            amplitude: amplitude.clone(),
            frequency: frequency.clone(),
            phase,
        };
        return Ok((built, notes));
    }
    let built: Box<dyn PiecewisePolynomial> = match spec {
        Spec::Sinusoid { .. } => unreachable!("built above"),
        Spec::Linear { a, b, max_velocity, period } => {
            Box::new(LinearInterpolation::new(a, b, max_velocity, *period)?)
        }
        Spec::Trapezoid { q0, q1, v0, v1, max_velocity, max_acceleration, sync } => {
            let n = q0.len();
            let sync = sync.map_or(Synchronization::Time, Into::into);
            Box::new(TrapezoidMove::new(
                (q0, &or_zeros(v0, n)),
                (q1, &or_zeros(v1, n)),
                max_velocity,
                max_acceleration,
                sync,
            )?)
        }
        Spec::JerkLimited { start, target, max_velocity, max_acceleration, max_jerk, sync } => {
            let limits = JerkLimits {
                velocity: max_velocity.clone(),
                acceleration: max_acceleration.clone(),
                jerk: max_jerk.clone(),
            };
            let sync = sync.map_or(Synchronization::Time, Into::into);
            let motion = JerkLimited::new(&start.state(), &target.state(), &limits, sync)?;
            if sync == Synchronization::Phase && motion.synchronization() != sync {
                notes.push(
                    "phase synchronisation is impossible for these states (they are not on one \
                     straight line in joint space); time synchronisation was used"
                        .to_owned(),
                );
            }
            Box::new(motion)
        }
        Spec::Cubic { q0, qf, v0, vf, duration } => {
            let n = q0.len();
            Box::new(PolynomialSegment::cubic(
                q0,
                qf,
                &or_zeros(v0, n),
                &or_zeros(vf, n),
                *duration,
            )?)
        }
        Spec::Quintic { q0, qf, v0, vf, a0, af, duration } => {
            let n = q0.len();
            Box::new(PolynomialSegment::quintic(
                (q0, &or_zeros(v0, n), &or_zeros(a0, n)),
                (qf, &or_zeros(vf, n), &or_zeros(af, n)),
                *duration,
            )?)
        }
        Spec::FormalTime { a, b, duration, blend } => {
            let blend = match blend.as_deref() {
                None | Some("quintic") => Blend::Quintic,
                Some("cubic") => Blend::Cubic,
                Some(other) => bail!("unknown blend \"{other}\" (cubic or quintic)"),
            };
            Box::new(FormalTime::new(a, b, *duration, blend)?)
        }
        Spec::Spline { waypoints, times, velocities } => {
            let n = waypoints.first().map_or(0, Vec::len);
            let v = match velocities {
                None => WaypointVelocities::continuous_at_rest(n),
                Some(VelocitiesSpec::Named(name)) => match name.as_str() {
                    "continuous" => WaypointVelocities::continuous_at_rest(n),
                    "heuristic" => WaypointVelocities::heuristic_at_rest(n),
                    other => {
                        bail!("unknown velocities \"{other}\" (continuous, heuristic or a list)")
                    }
                },
                Some(VelocitiesSpec::Given(v)) => WaypointVelocities::Given(v.clone()),
            };
            Box::new(CubicSpline::new(waypoints, times, v)?)
        }
        Spec::Bspline { points, times, order } => {
            // Cubic by default, or the highest order the points allow (2 points: linear).
            let order = order.unwrap_or_else(|| points.len().clamp(2, 4));
            Box::new(BSpline::interpolate(points, times, order)?)
        }
        Spec::TimeOptimal {
            waypoints,
            knots,
            max_velocity,
            max_acceleration,
            robot,
            max_torque,
            start_speed,
            end_speed,
            intervals,
        } => {
            let n = waypoints.first().map_or(0, Vec::len);
            let knots: Vec<f64> =
                knots.clone().unwrap_or_else(|| (0..waypoints.len()).map(|i| i as f64).collect());
            let path =
                CubicSpline::new(waypoints, &knots, WaypointVelocities::continuous_at_rest(n))?;
            let mut options =
                TimeOptimalOptions::new(max_velocity, max_acceleration, intervals.unwrap_or(1000));
            options.start_speed = start_speed.unwrap_or(0.0);
            options.end_speed = end_speed.unwrap_or(0.0);
            let model = match (robot, max_torque) {
                (Some(r), Some(_)) => Some(load_robot(r, RootJoint::Fixed)?.model),
                (None, Some(_)) => bail!("max_torque needs a robot (a built-in name or a URDF)"),
                (Some(_), None) => bail!("robot is only used with max_torque"),
                (None, None) => None,
            };
            if let (Some(model), Some(max_torque)) = (&model, max_torque) {
                options.torque = Some(TorqueLimits { model, max_torque });
            }
            let motion = TimeOptimal::with_options(&path, &options)?;
            if motion.grid_intervals() > options.intervals + waypoints.len() {
                notes.push(format!(
                    "the grid was refined from {} to {} intervals ({} per piece of the path at least)",
                    options.intervals,
                    motion.grid_intervals(),
                    linkwork::trajectory::MIN_INTERVALS_PER_PIECE
                ));
            }
            Box::new(motion)
        }
    };
    Ok((Built::Pieces(built), notes))
}

#[derive(Serialize)]
struct Maximum {
    value: f64,
    time: f64,
}

#[derive(Serialize)]
struct Output<'a> {
    duration: f64,
    dimension: usize,
    continuity: String,
    /// `exact` (roots on polynomial pieces) or `sampled` (at dt).
    maxima_method: &'static str,
    max_velocity: Vec<Maximum>,
    max_acceleration: Vec<Maximum>,
    max_jerk: Vec<Maximum>,
    dt: f64,
    /// What the generator did differently from what was asked.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    notes: Vec<String>,
    times: &'a [f64],
    position: Columns<'a>,
    velocity: Columns<'a>,
    acceleration: Columns<'a>,
    jerk: Columns<'a>,
}

/// A series matrix written per joint (column): one list of the samples of each, serialised from
/// the matrix without a copy.
struct Columns<'a>(&'a DMatrix<f64>);

impl Serialize for Columns<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeSeq;
        let m = self.0;
        let mut outer = serializer.serialize_seq(Some(m.ncols()))?;
        for k in 0..m.ncols() {
            outer.serialize_element(m.column(k).as_slice())?;
        }
        outer.end()
    }
}

/// The spec's velocity, acceleration and jerk limits per joint (empty where it has none), drawn
/// dashed in the plot.
fn spec_limits(spec: &Spec) -> [&[f64]; 3] {
    match spec {
        Spec::Linear { max_velocity, .. } => [max_velocity, &[], &[]],
        Spec::Trapezoid { max_velocity, max_acceleration, .. }
        | Spec::TimeOptimal { max_velocity, max_acceleration, .. } => {
            [max_velocity, max_acceleration, &[]]
        }
        Spec::JerkLimited { max_velocity, max_acceleration, max_jerk, .. } => {
            [max_velocity, max_acceleration, max_jerk]
        }
        _ => [&[], &[], &[]],
    }
}

/// Per joint (column), the rows of a series matrix as one list.
fn columns(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.ncols()).map(|k| m.column(k).iter().copied().collect()).collect()
}

pub(crate) fn traj(args: &TrajArgs, out: &mut dyn Write) -> Result<()> {
    if !(args.dt.is_finite() && args.dt > 0.0) {
        bail!("--dt must be positive, got {}", args.dt);
    }
    let spec: Spec = read_json(&args.spec)?;
    let (built, notes) = build(&spec).with_context(|| format!("{}", args.spec.display()))?;
    let t: &dyn Trajectory = built.trajectory();
    let series: TimeSeries = sample_series(t, args.dt)?;
    // Exact for every generator: polynomial pieces by their roots, sinusoids in closed form.
    let (method, maxima) = ("exact", [built.maxima(1), built.maxima(2), built.maxima(3)]);
    let [max_velocity, max_acceleration, max_jerk] = maxima;
    let output = Output {
        duration: t.duration(),
        dimension: t.dim(),
        continuity: t.continuity().to_string(),
        maxima_method: method,
        max_velocity,
        max_acceleration,
        max_jerk,
        dt: args.dt,
        notes,
        position: Columns(&series.position),
        velocity: Columns(&series.velocity),
        acceleration: Columns(&series.acceleration),
        jerk: Columns(&series.jerk),
        times: &series.times,
    };
    if let Some(path) = &args.svg {
        let names: Vec<String> = (0..t.dim()).map(|k| format!("joint {k}")).collect();
        let [velocity, acceleration, jerk] = spec_limits(&spec);
        let panels = [
            Panel::new("position", "rad or m", columns(&series.position)),
            Panel::new("velocity", "per s", columns(&series.velocity)).with_limits(velocity),
            Panel::new("acceleration", "per s²", columns(&series.acceleration))
                .with_limits(acceleration),
            Panel::new("jerk", "per s³", columns(&series.jerk)).with_limits(jerk),
        ];
        let title =
            format!("{} — {:.4} s, {}", args.spec.display(), output.duration, output.continuity);
        crate::plot::write_picture(path, &svg(&title, output.times, &panels, &names))?;
    }
    if args.json {
        // Written as it is serialised; an io error (a closed pipe) stays an io error, which the
        // caller recognises.
        serde_json::to_writer(&mut *out, &output).map_err(|e| {
            if e.is_io() { anyhow::Error::from(std::io::Error::from(e)) } else { e.into() }
        })?;
        writeln!(out)?;
        return Ok(());
    }
    writeln!(
        out,
        "duration {} s, {} coordinates, continuity {}, {} samples every {} s",
        format::number(output.duration, 6),
        output.dimension,
        output.continuity,
        output.times.len(),
        args.dt
    )?;
    for note in &output.notes {
        writeln!(out, "note: {note}")?;
    }
    writeln!(out, "maxima ({}):", output.maxima_method)?;
    for k in 0..output.dimension {
        let n = |v: f64| format::number(v, 6);
        writeln!(
            out,
            "  joint {k}: |v| {} at {:.4} s, |a| {} at {:.4} s, |j| {} at {:.4} s",
            n(output.max_velocity[k].value),
            output.max_velocity[k].time,
            n(output.max_acceleration[k].value),
            output.max_acceleration[k].time,
            n(output.max_jerk[k].value),
            output.max_jerk[k].time
        )?;
    }
    if let Some(path) = &args.svg {
        writeln!(out, "plot written to {}", path.display())?;
    }
    Ok(())
}
