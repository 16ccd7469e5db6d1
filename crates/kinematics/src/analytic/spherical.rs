//! 6-DoF arms with a spherical wrist (Pieper's condition: axes 4, 5 and 6 meet in a point), in
//! closed form: the wrist centre fixes joints 1–3, the orientation joints 4–6. Covers the
//! elbow arms (PUMA 560, PA10-6C: joints 2 and 3 parallel) and the Stanford arm (prismatic
//! joint 3), from their classic DH tables.

use core::f64::consts::{FRAC_PI_2, PI};
use linkwork_geometry::trig::{atan2, sin_cos};

use linkwork_description::dh::{DhConvention, DhJoint, DhLink, DhTable};
use linkwork_geometry::{EulerSequence, Pose, Rotation3, Vector3, rotation};

use super::{check_target, dh_chain, solve_trig};
use crate::error::{Error, Result, metres};

/// The notes' arm configuration flags (lecture 3), each ±1.
///
/// linkwork defines them geometrically, so that they mean the same on any arm of the family:
/// - `arm`: +1 RIGHT when a positive rate of joint 2 raises the wrist centre (along the base z
///   axis), −1 LEFT otherwise;
/// - `elbow`: +1 ABOVE when the elbow (the origin of joint 3's axis) lies above the line from
///   the shoulder to the wrist centre, −1 BELOW;
/// - `wrist`: +1 DOWN when `θ₅ ≥ 0` (in the table's DH convention), −1 UP (the wrist flip
///   `(θ₄ + π, −θ₅, θ₆ + π)` changes it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ArmConfiguration {
    /// +1 RIGHT, −1 LEFT.
    pub arm: i8,
    /// +1 ABOVE, −1 BELOW.
    pub elbow: i8,
    /// +1 DOWN, −1 UP.
    pub wrist: i8,
}

/// One closed-form solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WristSolution {
    /// Joint values (rad, and m for a prismatic joint), each revolute one shifted by 2π into the
    /// joint limits when that is possible.
    pub q: [f64; 6],
    /// Its configuration flags.
    pub config: ArmConfiguration,
    /// `θ₅ = 0`: axes 4 and 6 line up and only `θ₄ + θ₆` is determined; this is one member of
    /// that family (`θ₆` at its zero).
    pub wrist_singular: bool,
    /// The wrist centre is on joint 1's axis: `θ₁` is free; this member has `θ₁` at its zero.
    pub shoulder_singular: bool,
    /// Every joint within its limits.
    pub within_limits: bool,
}

/// Up to eight solutions, without allocating.
#[derive(Clone, Copy, Debug)]
pub struct Solutions {
    items: [WristSolution; 8],
    len: usize,
}

impl Solutions {
    /// The solutions found.
    pub fn as_slice(&self) -> &[WristSolution] {
        &self.items[..self.len]
    }

    /// How many.
    pub fn len(&self) -> usize {
        self.len
    }

    /// `true` if there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub(crate) fn empty() -> Self {
        let none = WristSolution {
            q: [0.0; 6],
            config: ArmConfiguration { arm: 1, elbow: 1, wrist: 1 },
            wrist_singular: false,
            shoulder_singular: false,
            within_limits: false,
        };
        Solutions { items: [none; 8], len: 0 }
    }

    pub(crate) fn push(&mut self, s: WristSolution) {
        if self.len < 8 {
            self.items[self.len] = s;
            self.len += 1;
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Positioning {
    /// Joints 2 and 3 revolute and parallel (α₂ = 0).
    Elbow,
    /// Joint 3 prismatic, α₂ = ±π/2 (the Stanford arm).
    Boom,
}

/// A 6-DoF arm with a spherical wrist, solved in closed form. Build it from a classic DH table
/// with [`SphericalWristArm::from_dh`].
#[derive(Clone, Debug, PartialEq)]
pub struct SphericalWristArm {
    links: [DhLink; 6],
    base: Pose,
    tool: Pose,
    positioning: Positioning,
    limits: [[f64; 2]; 6],
    /// `(sin αᵢ, cos αᵢ)` of each row, for the A-matrices.
    alpha_sc: [(f64, f64); 6],
}

fn unsupported(reason: impl Into<String>) -> Error {
    Error::Unsupported { reason: reason.into() }
}

fn is_half_pi(a: f64) -> bool {
    (a.abs() - FRAC_PI_2).abs() < 1e-12
}

impl SphericalWristArm {
    /// Checks that `table` is a classic-DH 6-DoF arm this solver covers and builds it:
    /// joint 1 revolute with `a₁ = 0`, `α₁ = ±π/2`; joint 2 revolute; either joint 3 revolute
    /// with `α₂ = 0` (elbow arms) or joint 3 prismatic with `α₂ = ±π/2` (Stanford); a spherical
    /// wrist: joints 4–6 revolute, `a₄ = a₅ = d₅ = 0`, `α₄ = ±π/2`, `α₅ = −α₄`. `a₆`, `α₆` and
    /// `d₆` are free.
    ///
    /// # Errors
    /// [`Error::Unsupported`] naming the first condition that fails.
    pub fn from_dh(table: &DhTable) -> Result<Self> {
        if table.convention != DhConvention::Classic {
            return Err(unsupported("the closed-form solver works on classic (distal) DH tables"));
        }
        let links: [DhLink; 6] = table.links.clone().try_into().map_err(|v: Vec<DhLink>| {
            unsupported(format!("the arm has {} joints, not 6", v.len()))
        })?;
        let [l1, l2, l3, l4, l5, l6] = &links;
        let revolute = |l: &DhLink| l.joint == DhJoint::Revolute;
        if !(revolute(l1) && l1.a == 0.0 && is_half_pi(l1.alpha)) {
            return Err(unsupported("joint 1 must be revolute with a₁ = 0 and α₁ = ±π/2"));
        }
        if !revolute(l2) {
            return Err(unsupported("joint 2 must be revolute"));
        }
        let positioning = match (l3.joint, l2.alpha) {
            (DhJoint::Revolute, 0.0) => Positioning::Elbow,
            (DhJoint::Prismatic, a) if is_half_pi(a) => Positioning::Boom,
            _ => {
                return Err(unsupported(
                    "joints 2 and 3 must be parallel revolute joints (α₂ = 0), or joint 3 prismatic with α₂ = ±π/2",
                ));
            }
        };
        if !(revolute(l4) && revolute(l5) && revolute(l6)) {
            return Err(unsupported("wrist joints 4, 5 and 6 must be revolute"));
        }
        if !(l4.a == 0.0
            && l5.a == 0.0
            && l5.d == 0.0
            && is_half_pi(l4.alpha)
            && (l5.alpha + l4.alpha).abs() < 1e-12)
        {
            return Err(unsupported(
                "not a spherical wrist: it needs a₄ = a₅ = d₅ = 0, α₄ = ±π/2 and α₅ = −α₄",
            ));
        }
        let pose = |t: &Option<linkwork_description::dh::TransformSpec>| {
            t.as_ref().and_then(|t| t.pose().ok()).unwrap_or_default()
        };
        let limits =
            core::array::from_fn(|i| links[i].qlim.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]));
        Ok(SphericalWristArm {
            alpha_sc: core::array::from_fn(|i| sin_cos(links[i].alpha)),
            base: pose(&table.base),
            tool: pose(&table.tool),
            positioning,
            limits,
            links,
        })
    }

    /// `base · A₁ ⋯ A₆ · tool` for `q`.
    pub fn forward(&self, q: &[f64; 6]) -> Pose {
        dh_chain(&self.base, &self.links, &self.tool, q)
    }

    /// Every solution for the tool pose `target` (in the table's base frame): up to 8 — two
    /// shoulder, two elbow (or boom) and two wrist branches — each with its flags and a limit
    /// check. Solutions are not dropped for limits; see [`within_limits`](WristSolution::within_limits).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a NaN target; [`Error::Unreachable`] when no branch reaches the
    /// wrist centre.
    pub fn solve(&self, target: &Pose) -> Result<Solutions> {
        check_target(target)?;
        let [l1, l2, l3, l4, _, l6] = &self.links;
        // The flange (frame 6) in frame 0, and the wrist centre o5 from it.
        let x06 = self.base.inverse_mul(&(target * &self.tool.inverse()));
        let r06 = x06.rotation;
        let z5_in_6 = Vector3::new(0.0, l6.alpha.sin(), l6.alpha.cos());
        let w = x06.translation - r06 * (z5_in_6 * l6.d) - r06.matrix().column(0) * l6.a;
        let (x, y, z) = (w.x, w.y, w.z);
        let s_a1 = l1.alpha.signum();

        // The forearm (elbow) or boom geometry in frame 2, and the lateral offset along z1.
        let (lateral, forearm) = match self.positioning {
            Positioning::Elbow => {
                let f = Vector3::new(l3.a, -l4.d * l3.alpha.sin(), l3.d + l4.d * l3.alpha.cos());
                (l2.d + f.z, f)
            }
            Positioning::Boom => {
                let w0 = rotation::rot_z(l3.theta)
                    * Vector3::new(l3.a, -l4.d * l3.alpha.sin(), l4.d * l3.alpha.cos());
                let g = Vector3::new(l2.a, 0.0, l2.d) + rotation::rot_x(l2.alpha) * w0;
                (g.z, g)
            }
        };
        let mut out = Solutions::empty();
        let on_axis = x * x + y * y < 1e-18;
        let shoulder: [f64; 2] = if on_axis && lateral.abs() < 1e-9 {
            [0.0, PI]
        } else {
            solve_trig(-y, x, lateral * s_a1).ok_or_else(|| Error::Unreachable {
                reason: format!(
                    "the wrist centre ({}, {}, {}) is closer to joint 1's axis than the shoulder offset {:.6} m",
                    metres(x),
                    metres(y),
                    metres(z),
                    lateral.abs()
                ),
            })?
        };
        for (k1, theta1) in shoulder.into_iter().enumerate() {
            if k1 == 1 && (shoulder[0] - shoulder[1]).abs() < 1e-12 {
                break;
            }
            let (s1, c1) = sin_cos(theta1);
            let (u, v) = (x * c1 + y * s1, s_a1 * (z - l1.d));
            let rho2 = u * u + v * v;
            // Joints 2 and 3 (or the boom length) in the arm plane.
            let mut arm_solutions: [(f64, f64); 2] = [(f64::NAN, f64::NAN); 2];
            match self.positioning {
                Positioning::Elbow => {
                    let f = forearm;
                    let (a, b) = (2.0 * l2.a * f.x, -2.0 * l2.a * f.y);
                    let c = rho2 - l2.a * l2.a - f.x * f.x - f.y * f.y;
                    if let Some(t3) = solve_trig(a, b, c) {
                        for (slot, theta3) in arm_solutions.iter_mut().zip(t3) {
                            let (s3, c3) = sin_cos(theta3);
                            let g = (l2.a + f.x * c3 - f.y * s3, f.x * s3 + f.y * c3);
                            *slot = (atan2(v, u) - atan2(g.1, g.0), theta3);
                        }
                    }
                }
                Positioning::Boom => {
                    let g = forearm;
                    let s_a2 = l2.alpha.signum();
                    let disc = rho2 - g.x * g.x;
                    if disc >= -1e-12 {
                        let r = disc.max(0.0).sqrt();
                        for (slot, sign) in arm_solutions.iter_mut().zip([1.0, -1.0]) {
                            // |g_xy + D·h_xy| = ρ with h = (0, −sin α₂, 0).
                            let big_d = (g.y + sign * r) * s_a2;
                            let hy = g.y - s_a2 * big_d;
                            *slot = (atan2(v, u) - atan2(hy, g.x), big_d);
                        }
                    }
                }
            }
            let q0 = super::wrap(theta1 - l1.offset);
            let x01 = self.a(0, q0);
            for (k3, &(theta2, third)) in arm_solutions.iter().enumerate() {
                if theta2.is_nan() || (k3 == 1 && (arm_solutions[0].1 - third).abs() < 1e-12) {
                    continue;
                }
                let mut q = [0.0; 6];
                q[0] = q0;
                q[1] = super::wrap(theta2 - l2.offset);
                q[2] = match self.positioning {
                    Positioning::Elbow => super::wrap(third - l3.offset),
                    Positioning::Boom => third - l3.d - l3.offset,
                };
                let x02 = x01 * self.a(1, q[1]);
                let x03 = x02 * self.a(2, q[2]);
                let (arm, elbow) = arm_and_elbow(&x01, &x02, &w);
                let m36 = x03.rotation.inverse() * r06 * rotation::rot_x(-l6.alpha);
                let ([t4, beta, t6], wrist_singular) = wrist_angles(&m36);
                let s4 = l4.alpha.signum();
                for (a4, b, a6) in [(t4, beta, t6), (t4 + PI, -beta, t6 + PI)] {
                    let mut qi = q;
                    qi[3] = super::wrap(a4 - l4.offset);
                    qi[4] = super::wrap(-s4 * b - self.links[4].offset);
                    qi[5] = super::wrap(a6 - l6.offset);
                    let wrist = if qi[4] + self.links[4].offset >= 0.0 { 1 } else { -1 };
                    let (qi, within_limits) =
                        super::shift_into_limits(qi, &self.limits, self.revolute());
                    out.push(WristSolution {
                        q: qi,
                        config: ArmConfiguration { arm, elbow, wrist },
                        wrist_singular,
                        shoulder_singular: on_axis && lateral.abs() < 1e-9,
                        within_limits,
                    });
                }
            }
        }
        if out.is_empty() {
            return Err(Error::Unreachable {
                reason: format!(
                    "the wrist centre ({}, {}, {}) is out of the arm's reach",
                    metres(x),
                    metres(y),
                    metres(z)
                ),
            });
        }
        let size = super::arm_size(&self.links, &self.base, &self.tool);
        super::keep_reaching(out, target, size, |q| self.forward(q))
    }

    /// The solution with the given flags.
    ///
    /// # Errors
    /// As [`solve`](Self::solve), or [`Error::Unreachable`] if no solution has these flags.
    pub fn solve_configuration(
        &self,
        target: &Pose,
        config: ArmConfiguration,
    ) -> Result<WristSolution> {
        let all = self.solve(target)?;
        all.as_slice().iter().copied().find(|s| s.config == config).ok_or_else(|| {
            Error::Unreachable {
                reason: format!(
                    "no solution with ARM {}, ELBOW {}, WRIST {}",
                    config.arm, config.elbow, config.wrist
                ),
            }
        })
    }

    /// The solution nearest to `seed` (Euclidean distance in joint space, with revolute joints
    /// compared modulo 2π), among those within the limits when `within_limits` is set.
    ///
    /// # Errors
    /// As [`solve`](Self::solve), or [`Error::Unreachable`] if no solution is within the limits.
    pub fn nearest(
        &self,
        target: &Pose,
        seed: &[f64; 6],
        within_limits: bool,
    ) -> Result<WristSolution> {
        super::nearest_of(self.solve(target)?.as_slice(), seed, self.revolute(), within_limits)
    }

    /// Shifts revolute values by ±2π into the limits where possible.
    fn revolute(&self) -> [bool; 6] {
        core::array::from_fn(|i| self.links[i].joint == DhJoint::Revolute)
    }

    /// `A_i` of row `i` for the joint value `q`, with the cached `sin αᵢ`, `cos αᵢ`.
    fn a(&self, i: usize, q: f64) -> Pose {
        a_matrix_sc(&self.links[i], self.alpha_sc[i], q)
    }
}

/// ARM and ELBOW (see [`ArmConfiguration`]) from the frames 1 and 2 and the wrist centre.
fn arm_and_elbow(x01: &Pose, x02: &Pose, wrist_centre: &Vector3<f64>) -> (i8, i8) {
    // ARM: the wrist centre's velocity along z0 for a unit rate of joint 2 (about z1).
    let z1 = x01.rotation.matrix().column(2).into_owned();
    let arm = if z1.cross(&(wrist_centre - x01.translation)).z >= 0.0 { 1 } else { -1 };
    // ELBOW: on which side of the shoulder–wrist line the elbow o2 lies, turning about joint 2's
    // axis; multiplied by ARM so that ABOVE means the same for both shoulders (for a horizontal
    // shoulder–wrist line, ABOVE is the elbow higher than the line).
    let (o1, o2) = (x01.translation, x02.translation);
    let side = (o2 - o1).cross(&(wrist_centre - o1)).dot(&z1);
    let elbow = if side * f64::from(arm) <= 0.0 { 1 } else { -1 };
    (arm, elbow)
}

/// The ZYZ angles `[θ4, β, θ6]` of the wrist rotation `m = Rz(θ4)·Ry(β)·Rz(θ6)` with `β ∈ [0, π]`,
/// and whether the wrist is singular (`β` within the gimbal-lock tolerance of 0 or π). Away from
/// the lock three `atan2` of the matrix entries are exact enough; within 1e-4 rad of it the
/// quaternion-based decomposition keeps full precision (and sets θ6 = 0 at the lock).
fn wrist_angles(m: &Rotation3<f64>) -> ([f64; 3], bool) {
    let r = m.matrix();
    // The entries of a rotation cannot overflow: a plain square root instead of `hypot`.
    let sin_beta = (r[(0, 2)] * r[(0, 2)] + r[(1, 2)] * r[(1, 2)]).sqrt();
    if sin_beta > 1e-4 {
        let angles =
            [atan2(r[(1, 2)], r[(0, 2)]), atan2(sin_beta, r[(2, 2)]), atan2(r[(2, 1)], -r[(2, 0)])];
        return (angles, false);
    }
    let d = EulerSequence::ZYZ.from_rotation(m);
    (d.angles, d.gimbal_lock)
}

/// `A_i` of a classic DH row for the joint value `q`.
pub(crate) fn a_matrix(l: &DhLink, q: f64) -> Pose {
    a_matrix_sc(l, sin_cos(l.alpha), q)
}

/// `A_i` with `(sin α, cos α)` given.
fn a_matrix_sc(l: &DhLink, (sa, ca): (f64, f64), q: f64) -> Pose {
    let (theta, d) = match l.joint {
        DhJoint::Revolute => (q + l.offset, l.d),
        DhJoint::Prismatic => (l.theta, l.d + q + l.offset),
    };
    let (st, ct) = sin_cos(theta);
    let r =
        linkwork_geometry::Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca);
    Pose::new(Rotation3::from_matrix_unchecked(r), Vector3::new(l.a * ct, l.a * st, d))
}
