//! Closed-form inverse kinematics (lecture 3): the reusable pieces (the trigonometric equation
//! `a·cos θ + b·sin θ = c`, the notes' Euler/RPY orientation solve), planar 2R and 3R arms, 6-DoF
//! arms with a spherical wrist (PUMA 560, PA10-6C, Stanford arm) and UR-type arms.

mod closed_form;
mod planar;
mod spherical;
mod ur;

pub use closed_form::ClosedForm;
pub use planar::{Planar2R, Planar3R, PlanarSolution};
pub use spherical::{ArmConfiguration, Solutions, SphericalWristArm, WristSolution};
pub use ur::{UrArm, WRIST_SINGULAR_TOLERANCE};

use linkwork_geometry::trig::{atan2, sin_cos};
use linkwork_geometry::{Pose, Rotation3, Rpy};

use crate::error::{Error, Result};

/// `base · A₁(q₁) ⋯ A₆(q₆) · tool` for a six-row DH chain.
pub(crate) fn dh_chain(
    base: &Pose,
    links: &[linkwork_description::dh::DhLink; 6],
    tool: &Pose,
    q: &[f64; 6],
) -> Pose {
    let mut x = *base;
    for (l, &qi) in links.iter().zip(q) {
        x = x * spherical::a_matrix(l, qi);
    }
    x * *tool
}

/// A closed-form solver's target must be finite: the error names the first entry that is not.
pub(crate) fn check_target(target: &Pose) -> Result<()> {
    match target.rotation.matrix().iter().chain(target.translation.iter()).find(|v| !v.is_finite())
    {
        Some(&v) => Err(Error::NotFinite { what: "target".into(), value: v }),
        None => Ok(()),
    }
}

/// `x` wrapped into `(−π, π]` (without a division for `|x| ≤ 3π`, the common case).
pub(crate) fn wrap(x: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    if x > -PI && x <= PI {
        x
    } else if x > PI && x <= 3.0 * PI {
        x - TAU
    } else if x > -3.0 * PI && x <= -PI {
        x + TAU
    } else {
        let y = (x + PI).rem_euclid(TAU) - PI;
        if y <= -PI { y + TAU } else { y }
    }
}

/// How far a closed-form solution's pose may be from the target and still be a solution: 1e-6 m
/// per metre of the arm's size (at least 1 m) and 1e-6 rad. An exact branch is off by ~1e-15; a
/// branch further off came from rounding at the workspace's edge or from overflow, and is
/// dropped (so that no "solution" is ever returned that does not reach the target).
pub const RESIDUAL_TOLERANCE: f64 = 1e-6;

/// An arm's size (m): the lengths of its DH rows, base and tool added up — a bound on its reach,
/// the scale of [`keep_reaching`]'s position tolerance.
pub(crate) fn arm_size(
    links: &[linkwork_description::dh::DhLink; 6],
    base: &Pose,
    tool: &Pose,
) -> f64 {
    let rows: f64 = links.iter().map(|l| l.a.abs() + l.d.abs()).sum();
    rows + base.translation.norm() + tool.translation.norm()
}

/// Keeps the solutions whose pose by `forward` is within [`RESIDUAL_TOLERANCE`] of `target`
/// (`size`: the arm's size, m); [`Error::Unreachable`] with the best residual when none is.
pub(crate) fn keep_reaching(
    solutions: Solutions,
    target: &Pose,
    size: f64,
    forward: impl Fn(&[f64; 6]) -> Pose,
) -> Result<Solutions> {
    let position_tolerance = RESIDUAL_TOLERANCE * size.max(1.0);
    let mut kept = Solutions::empty();
    let mut best = (f64::INFINITY, f64::INFINITY);
    for s in solutions.as_slice() {
        let (dp, dr) = forward(&s.q).distance(target);
        if dp <= position_tolerance && dr <= RESIDUAL_TOLERANCE {
            kept.push(*s);
        } else if dp.is_finite() && dp + dr < best.0 + best.1 {
            best = (dp, dr);
        }
    }
    if kept.is_empty() {
        return Err(Error::Unreachable {
            reason: if best.0.is_finite() {
                format!(
                    "no branch reaches the target: the closest is off by {:.3e} m and {:.3e} rad",
                    best.0, best.1
                )
            } else {
                "the target is out of the arm's reach".into()
            },
        });
    }
    Ok(kept)
}

/// Shifts revolute values by ±2π into `limits` where possible; `true` if every value is then
/// within its limits, compared with [`LIMIT_TOLERANCE`](linkwork_description::LIMIT_TOLERANCE)
/// (a value past a limit by no more than that is set to the limit).
pub(crate) fn shift_into_limits(
    mut q: [f64; 6],
    limits: &[[f64; 2]; 6],
    revolute: [bool; 6],
) -> ([f64; 6], bool) {
    let two_pi = 2.0 * core::f64::consts::PI;
    let mut ok = true;
    let tol = linkwork_description::LIMIT_TOLERANCE;
    for i in 0..6 {
        let [lo, hi] = limits[i];
        if q[i] >= lo && q[i] <= hi {
            continue;
        }
        if q[i] >= lo - tol && q[i] <= hi + tol {
            q[i] = q[i].clamp(lo, hi);
            continue;
        }
        match [q[i] - two_pi, q[i] + two_pi]
            .into_iter()
            .find(|v| revolute[i] && *v >= lo - tol && *v <= hi + tol)
        {
            Some(v) => q[i] = v.clamp(lo, hi),
            None => ok = false,
        }
    }
    (q, ok)
}

/// The solution nearest to `seed` (revolute distances modulo 2π), within the limits when asked.
pub(crate) fn nearest_of(
    solutions: &[WristSolution],
    seed: &[f64; 6],
    revolute: [bool; 6],
    within_limits: bool,
) -> Result<WristSolution> {
    let dist = |s: &WristSolution| -> f64 {
        (0..6)
            .map(|i| if revolute[i] { wrap(s.q[i] - seed[i]) } else { s.q[i] - seed[i] })
            .map(|d| d * d)
            .sum()
    };
    solutions
        .iter()
        .filter(|s| !within_limits || s.within_limits)
        .min_by(|a, b| dist(a).total_cmp(&dist(b)))
        .copied()
        .ok_or_else(|| Error::Unreachable {
            reason: "every closed-form solution violates a joint limit".into(),
        })
}

/// The solutions θ ∈ (−π, π] of `a·cos θ + b·sin θ = c`, by the tangent half-angle
/// substitution `t = tan(θ/2)`: `(c + a)·t² − 2b·t + (c − a) = 0`, written as
/// `θ = 2·atan2(b ± sqrt(a² + b² − c²), a + c)` so that `a + c = 0` (θ = π) needs no special case.
/// Two solutions (equal when tangent), or none when `|c| > sqrt(a² + b²)` by more than `1e-12`
/// relative (a value just past it, from rounding, is clamped).
///
/// Inputs whose squares overflow (|c| ≈ 1e200 from a target far out of reach) or that are not
/// finite have no solution: the comparison is made on `|c|` against `sqrt(a² + b²)`, never on
/// differences of infinities.
pub fn solve_trig(a: f64, b: f64, c: f64) -> Option<[f64; 2]> {
    let r = a.hypot(b);
    if !(r > 0.0 && r.is_finite() && c.abs() <= r * (1.0 + 1e-12)) {
        return None;
    }
    let r2 = r * r;
    // a² + b² − c² as (r − |c|)(r + |c|): no overflow, no cancellation of two large squares.
    let disc = (r - c.abs()) * (r + c.abs());
    let root = disc.max(0.0).sqrt();
    if (a + c).abs() <= 1e-15 * r2.sqrt() {
        // The quadratic in t degenerates: t = ∞ (θ = π) and the root of −2b·t + (c − a) = 0.
        let other =
            if b == 0.0 { core::f64::consts::PI } else { 2.0 * ((c - a) / (2.0 * b)).atan() };
        return Some([core::f64::consts::PI, wrap(other)]);
    }
    Some([wrap(2.0 * atan2(b + root, a + c)), wrap(2.0 * atan2(b - root, a + c))])
}

/// The notes' orientation solve `R = Rz(φ)·Ry(θ)·Rx(ψ)` (roll ψ, pitch θ, yaw φ), both
/// branches: `φ = atan2(n_y, n_x)` and `φ + π`, then θ and ψ from the remaining entries. The
/// first solution is the one with |pitch| ≤ π/2 (what [`Rpy::from_rotation`] gives).
pub fn rpy_solutions(r: &Rotation3<f64>) -> [Rpy; 2] {
    let m = r.matrix();
    let (nx, ny, nz) = (m[(0, 0)], m[(1, 0)], m[(2, 0)]);
    let (ox, oy) = (m[(0, 1)], m[(1, 1)]);
    let (ax, ay) = (m[(0, 2)], m[(1, 2)]);
    let first = Rpy::from_rotation(r).angles;
    let phi = first.yaw + core::f64::consts::PI;
    let (s, c) = sin_cos(phi);
    let theta = atan2(-nz, c * nx + s * ny);
    let psi = atan2(s * ax - c * ay, -s * ox + c * oy);
    [first, Rpy { roll: psi, pitch: theta, yaw: wrap(phi) }]
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;
    use linkwork_geometry::rotation::angle_between;

    #[test]
    fn trig_equation_solutions_satisfy_it() {
        let mut rng = Rng::seed_from_u64(1);
        for _ in 0..10_000 {
            let (a, b) = (rng.uniform_range(-2.0, 2.0), rng.uniform_range(-2.0, 2.0));
            let theta = rng.angle();
            let c = a * theta.cos() + b * theta.sin();
            let sols = solve_trig(a, b, c).unwrap();
            for s in sols {
                assert!((a * s.cos() + b * s.sin() - c).abs() < 1e-12);
            }
            assert!(sols.iter().any(|s| {
                ((s - theta + 3.0 * core::f64::consts::PI).rem_euclid(2.0 * core::f64::consts::PI)
                    - core::f64::consts::PI)
                    .abs()
                    < 1e-6
            }));
        }
        assert_eq!(solve_trig(1.0, 0.0, 2.0), None);
        assert_eq!(solve_trig(0.0, 0.0, 0.0), None);
        // a + c = 0: θ = π is a solution.
        let s = solve_trig(1.0, 0.0, -1.0).unwrap();
        assert!(s.iter().all(|x| (x.abs() - core::f64::consts::PI).abs() < 1e-12));
    }

    #[test]
    fn both_rpy_branches_give_the_rotation() {
        let mut rng = Rng::seed_from_u64(2);
        for _ in 0..10_000 {
            let r = rng.rotation();
            for s in rpy_solutions(&r) {
                assert!(angle_between(&s.to_rotation(), &r) < 1e-12);
            }
        }
    }
}
