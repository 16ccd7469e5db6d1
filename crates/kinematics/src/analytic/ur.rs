//! UR-type arms in closed form: three parallel axes (joints 2, 3, 4) between a shoulder and a
//! wrist whose axes do not meet (Universal Robots' UR3/5/10/e-series geometry).
//!
//! With classic DH `α = (π/2, 0, 0, π/2, −π/2, 0)`, `a = (0, a₂, a₃, 0, 0, 0)`: the wrist point
//! `o₅ = o₆ − d₆·z₆` must lie at the lateral offset `d₂ + d₃ + d₄` along `z₁`, which gives `θ₁`
//! (two ways); the flange axis then gives `cos θ₅ = z₆ · z₁` (two ways); the rotation
//! `R₁₆ = Rz(θ₂₃₄)·Ry(−θ₅)·Rz(θ₆)` gives `θ₆` and `θ₂ + θ₃ + θ₄`; and the planar 2R problem of
//! links `a₂`, `a₃` gives `θ₂`, `θ₃` (two ways) — eight solutions.

use core::f64::consts::FRAC_PI_2;
use linkwork_geometry::trig::{atan2, sin_cos};

use linkwork_description::dh::{DhConvention, DhJoint, DhLink, DhTable};
use linkwork_geometry::Pose;

use super::spherical::{Solutions, WristSolution, a_matrix};
use super::{check_target, dh_chain, solve_trig};
use crate::analytic::ArmConfiguration;
use crate::error::{Error, Result, metres};

/// A UR-type arm, solved in closed form. Build it with [`UrArm::from_dh`].
#[derive(Clone, Debug, PartialEq)]
pub struct UrArm {
    links: [DhLink; 6],
    base: Pose,
    tool: Pose,
    limits: [[f64; 2]; 6],
}

/// A UR wrist is singular when `|sin θ₅|` is below this (axes 4 and 6 within 1e-9 rad of
/// parallel).
pub const WRIST_SINGULAR_TOLERANCE: f64 = 1e-9;

impl UrArm {
    /// Checks the UR geometry (classic DH, six revolute joints, `α = (π/2, 0, 0, π/2, −π/2, 0)`,
    /// `a₁ = a₄ = a₅ = a₆ = 0`) and builds the solver.
    ///
    /// # Errors
    /// [`Error::Unsupported`] naming the condition that fails.
    pub fn from_dh(table: &DhTable) -> Result<Self> {
        let bad = |r: &str| Err(Error::Unsupported { reason: r.to_owned() });
        if table.convention != DhConvention::Classic {
            return bad("the UR solver works on classic (distal) DH tables");
        }
        let Ok(links): core::result::Result<[DhLink; 6], _> = table.links.clone().try_into() else {
            return bad("a UR-type arm has 6 joints");
        };
        let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
        let ok = links
            .iter()
            .zip(alpha)
            .all(|(l, a)| l.joint == DhJoint::Revolute && (l.alpha - a).abs() < 1e-12)
            && [0, 3, 4, 5].iter().all(|&i| links[i].a == 0.0);
        if !ok {
            return bad(
                "not a UR-type arm: it needs six revolute joints, α = (π/2, 0, 0, π/2, −π/2, 0) and a₁ = a₄ = a₅ = a₆ = 0",
            );
        }
        let pose = |t: &Option<linkwork_description::dh::TransformSpec>| {
            t.as_ref().and_then(|t| t.pose().ok()).unwrap_or_default()
        };
        let limits =
            core::array::from_fn(|i| links[i].qlim.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]));
        Ok(UrArm { base: pose(&table.base), tool: pose(&table.tool), limits, links })
    }

    /// `base · A₁ ⋯ A₆ · tool` for `q`.
    pub fn forward(&self, q: &[f64; 6]) -> Pose {
        dh_chain(&self.base, &self.links, &self.tool, q)
    }

    /// Every solution (up to 8) for the tool pose `target`. At a singular wrist (`|sin θ₅|` below
    /// [`WRIST_SINGULAR_TOLERANCE`]: axes 4 and 6 aligned) the solutions form a family in which
    /// θ₆ and θ₂₃₄ trade off (their sum or difference is fixed, and θ₂, θ₃ follow the wrist
    /// point); one member is returned per shoulder and elbow branch, flagged `wrist_singular`:
    /// θ₆ = 0 when that member is reachable, else the first reachable θ₂₃₄ on a 5° grid.
    /// `config.arm` is the shoulder branch, `config.wrist` the sign of `θ₅`, `config.elbow` the
    /// sign of `θ₃`.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a NaN target, [`Error::Unreachable`] when no branch reaches it.
    pub fn solve(&self, target: &Pose) -> Result<Solutions> {
        check_target(target)?;
        let l = &self.links;
        let x06 = self.base.inverse_mul(&(target * &self.tool.inverse()));
        let r06 = x06.rotation.matrix();
        let z6 = r06.column(2).into_owned();
        let p5 = x06.translation - z6 * l[5].d;
        let lateral = l[1].d + l[2].d + l[3].d;
        let shoulder = solve_trig(-p5.y, p5.x, lateral).ok_or_else(|| Error::Unreachable {
            reason: format!(
                "the wrist point ({}, {}) is closer to joint 1's axis than the offset {lateral:.6} m",
                metres(p5.x),
                metres(p5.y)
            ),
        })?;
        let mut out = Solutions::empty();
        for (k1, t1) in shoulder.into_iter().enumerate() {
            if k1 == 1 && (shoulder[0] - shoulder[1]).abs() < 1e-12 {
                break;
            }
            let x01 = a_matrix(&l[0], t1 - l[0].offset);
            let r16 = x01.rotation.inverse() * x06.rotation;
            let m = r16.matrix();
            // θ₅ from both its sine (the length of z6's component across z1) and cosine: acos
            // alone loses half the digits near the singular wrist (θ₅ = 0 or π).
            let c5 = m[(2, 2)].clamp(-1.0, 1.0);
            let s5_abs = m[(0, 2)].hypot(m[(1, 2)]);
            let t5_abs = atan2(s5_abs, c5);
            let singular = s5_abs < WRIST_SINGULAR_TOLERANCE;
            // The planar problem: o₃ = o₅ − d₅·z₄ in frame 1, z₄ set by θ₂₃₄.
            let p15 = x01.inverse_transform_point(&p5.into()).coords;
            let (a2, a3) = (l[1].a, l[2].a);
            let elbow_cosine = |t234: f64| {
                let (s234, c234) = sin_cos(t234);
                let (px, py) = (p15.x - l[4].d * s234, p15.y + l[4].d * c234);
                ((px * px + py * py - a2 * a2 - a3 * a3) / (2.0 * a2 * a3), px, py)
            };
            for sign5 in [1.0, -1.0] {
                if singular && sign5 < 0.0 {
                    // Both signs of θ₅ give the same family at the singular wrist.
                    break;
                }
                let t5 = sign5 * t5_abs;
                let s5 = t5.sin();
                let (t6, t234) = if singular {
                    // Axes 4 and 6 line up: R₁₆ = Rz(θ₂₃₄)·Ry(−θ₅)·Rz(θ₆) leaves only
                    // φ = θ₂₃₄ + θ₆ (θ₅ = 0) or θ₂₃₄ − θ₆ (θ₅ = π). The member with θ₆ = 0 is
                    // taken when its elbow reaches; else the first θ₂₃₄ on a 5° grid whose does
                    // (θ₂₃₄ moves the wrist point by d₅, so not every member is reachable).
                    let phi = if c5 > 0.0 {
                        atan2(m[(1, 0)], m[(0, 0)])
                    } else {
                        atan2(-m[(1, 0)], -m[(0, 0)])
                    };
                    let t234 = (0..72)
                        .map(|k| phi + f64::from(k) * core::f64::consts::TAU / 72.0)
                        .find(|&t| elbow_cosine(t).0.abs() <= 1.0)
                        .unwrap_or(phi);
                    let t6 = if c5 > 0.0 { phi - t234 } else { t234 - phi };
                    (super::wrap(t6), t234)
                } else {
                    (
                        atan2(-m[(2, 1)] / s5, m[(2, 0)] / s5),
                        atan2(-m[(1, 2)] / s5, -m[(0, 2)] / s5),
                    )
                };
                let (c3, px, py) = elbow_cosine(t234);
                if !(-1.0 - 1e-12..=1.0 + 1e-12).contains(&c3) {
                    continue;
                }
                let c3 = c3.clamp(-1.0, 1.0);
                for sign3 in [1.0, -1.0] {
                    let t3 = sign3 * c3.acos();
                    if sign3 < 0.0 && t3 == 0.0 {
                        continue;
                    }
                    let (s3, c3) = sin_cos(t3);
                    let t2 = atan2(py, px) - atan2(a3 * s3, a2 + a3 * c3);
                    let t4 = t234 - t2 - t3;
                    let theta = [t1, t2, t3, t4, t5, t6];
                    let mut q = [0.0; 6];
                    for i in 0..6 {
                        q[i] = super::wrap(theta[i] - l[i].offset);
                    }
                    let (q, within_limits) =
                        super::shift_into_limits(q, &self.limits, self.revolute());
                    let config = ArmConfiguration {
                        arm: if k1 == 0 { 1 } else { -1 },
                        elbow: if sign3 > 0.0 { 1 } else { -1 },
                        wrist: if sign5 > 0.0 { 1 } else { -1 },
                    };
                    out.push(WristSolution {
                        q,
                        config,
                        wrist_singular: singular,
                        shoulder_singular: false,
                        within_limits,
                    });
                }
            }
        }
        if out.is_empty() {
            return Err(Error::Unreachable {
                reason: "the target is out of the arm's reach".into(),
            });
        }
        let size = super::arm_size(&self.links, &self.base, &self.tool);
        super::keep_reaching(out, target, size, |q| self.forward(q))
    }

    fn revolute(&self) -> [bool; 6] {
        core::array::from_fn(|i| self.links[i].joint == DhJoint::Revolute)
    }

    /// The solution nearest to `seed` (revolute distances modulo 2π), within the limits when
    /// `within_limits` is set.
    ///
    /// # Errors
    /// As [`solve`](Self::solve), or [`Error::Unreachable`] if none is within the limits.
    pub fn nearest(
        &self,
        target: &Pose,
        seed: &[f64; 6],
        within_limits: bool,
    ) -> Result<WristSolution> {
        super::nearest_of(self.solve(target)?.as_slice(), seed, self.revolute(), within_limits)
    }
}
