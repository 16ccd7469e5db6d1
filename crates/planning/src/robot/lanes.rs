//! Batched checks of the sphere model: up to [`LANES`] states of one motion at once, in f32
//! lanes across the states, compiled for the machine's SIMD at run time (pulp's dispatch: AVX2
//! on x86-64 when present, else SSE2; NEON on aarch64), the same results on all of them (no
//! fused operations: every lane op is the IEEE one).
//!
//! A batch answers, per state, a clearance radius `ρ` (in the motion's parameter t) within
//! which the listed items — the link–obstacle and link–link pairs a motion's broad phase kept —
//! stay apart, from each item's distance `d` and its global clearance speed `v`:
//! `ρ = (d − M) / v`, where `M` bounds the rounding of f32 forward kinematics and distances
//! (plus the scalar check's margin). A state whose items come within `M` is *unsure* and goes
//! to the scalar f64 check: so a batch never calls a state free that the scalar check would
//! not, and every state it calls free is free by more than the f32 error.

// `!(x > y)` throughout: a NaN distance must count as near, never as apart.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use linkwork_description::JointKind;
use linkwork_geometry::Vector3;
use pulp::{Arch, Simd, WithSimd};

use super::geometry::Prepared;
use super::{Robot, Scene, Solid};

/// States per batch.
pub(crate) const LANES: usize = 8;
/// One f32 per state of a batch.
pub(crate) type Lane = [f32; LANES];

/// `[f(0), …, f(N − 1)]` by a plain loop, which the compiler unrolls and vectorises where
/// `std::array::from_fn`'s closure machinery was seen not to be inlined in the SIMD context.
macro_rules! build {
    ($n:expr, |$i:ident| $e:expr) => {{
        let mut out = [Default::default(); $n];
        #[allow(clippy::needless_range_loop)]
        for $i in 0..$n {
            out[$i] = $e;
        }
        out
    }};
}

mod distance;
use distance::{box_distance2, obstacle_distance, pair_distance};

/// Largest coordinate (m) the lanes accept: beyond it f32 rounding is too coarse to matter and
/// the scalar check does all the work.
const MAX_SCALE: f64 = 1e4;
/// Largest joint angle (rad) the lanes serve (reduced to `[−π, π]` in f64 first).
const MAX_ANGLE: f64 = 1e6;

/// `θ` reduced to `[−π, π]` (rad), in f64.
#[inline]
fn reduce(theta: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if (-PI..=PI).contains(&theta) { theta } else { theta - (theta / TAU).round() * TAU }
}

#[inline(always)]
fn splat(x: f32) -> Lane {
    [x; LANES]
}
#[inline(always)]
fn add(a: Lane, b: Lane) -> Lane {
    build!(LANES, |i| a[i] + b[i])
}
#[inline(always)]
fn sub(a: Lane, b: Lane) -> Lane {
    build!(LANES, |i| a[i] - b[i])
}
#[inline(always)]
fn mul(a: Lane, b: Lane) -> Lane {
    build!(LANES, |i| a[i] * b[i])
}
/// `a·x + c` for a constant `a` and `c` (two IEEE operations, not fused).
#[inline(always)]
fn affine(a: f32, x: Lane, c: f32) -> Lane {
    build!(LANES, |i| a * x[i] + c)
}
#[inline(always)]
fn max0(a: Lane) -> Lane {
    build!(LANES, |i| if a[i] > 0.0 { a[i] } else { 0.0 })
}
#[inline(always)]
fn min(a: Lane, b: Lane) -> Lane {
    // NaN in `b` (an item's distance) propagates: the state turns unsure.
    build!(LANES, |i| if a[i] < b[i] { a[i] } else { b[i] })
}
#[inline(always)]
fn sqrt(a: Lane) -> Lane {
    build!(LANES, |i| a[i].sqrt())
}
#[inline(always)]
fn abs(a: Lane) -> Lane {
    build!(LANES, |i| a[i].abs())
}
#[inline(always)]
fn norm3(x: Lane, y: Lane, z: Lane) -> Lane {
    sqrt(add(add(mul(x, x), mul(y, y)), mul(z, z)))
}

/// `(sin θ, cos θ)` per lane for `|θ| ≤ π` (the angles are reduced in f64 before they become
/// lanes): the half angle's Taylor polynomials (degree 11 and 12: error below 6e-8 on
/// `[−π/2, π/2]`) and the double angle.
#[inline(always)]
fn sin_cos(theta: Lane) -> (Lane, Lane) {
    let h: Lane = build!(LANES, |i| 0.5 * theta[i]);
    let h2 = mul(h, h);
    // sin h = h (1 − h²/3! + h⁴/5! − …), cos h = 1 − h²/2! + …
    let mut s = splat(-1.0 / 39_916_800.0);
    for c in [1.0 / 362_880.0, -1.0 / 5_040.0, 1.0 / 120.0, -1.0 / 6.0, 1.0] {
        s = build!(LANES, |i| s[i] * h2[i] + c);
    }
    let s = mul(s, h);
    let mut c = splat(1.0 / 479_001_600.0);
    for k in [-1.0 / 3_628_800.0, 1.0 / 40_320.0, -1.0 / 720.0, 1.0 / 24.0, -0.5, 1.0] {
        c = build!(LANES, |i| c[i] * h2[i] + k);
    }
    (build!(LANES, |i| 2.0 * s[i] * c[i]), build!(LANES, |i| 1.0 - 2.0 * s[i] * s[i]))
}

/// A model joint for the lanes: `X_parent_J(θ) = (P0 + cos θ P1 + sin θ P2, t)` for a revolute
/// joint about unit `u` (`P0 = R uuᵀ`, `P1 = R (I − uuᵀ)`, `P2 = R [u]×`, `R`, `t`: the
/// placement), `(R, t + x R u)` for a prismatic one.
#[derive(Debug, Clone)]
struct Joint {
    parent: usize,
    /// The planned joint (index into the state) whose value it takes, or none: `fixed`.
    source: Option<usize>,
    fixed: f32,
    revolute: bool,
    p: [[f32; 9]; 3],
    t: [f32; 3],
    /// `R u` (prismatic).
    ru: [f32; 3],
}

/// An obstacle for the lanes: the point `p` (world) maps to `R p + t` in its frame.
#[derive(Debug, Clone)]
struct Obstacle {
    r: [f32; 9],
    t: [f32; 3],
    shape: Shape,
    /// The world box (m).
    lo: [f32; 3],
    hi: [f32; 3],
}

#[derive(Debug, Clone, Copy)]
enum Shape {
    /// Half edge lengths.
    Box([f32; 3]),
    Ball(f32),
    /// Radius and half length, along z.
    Cylinder(f32, f32),
    Capsule(f32, f32),
    /// Only its world box: the distance for a box with the world's axes, a lower bound of it
    /// for a convex hull.
    WorldBox,
}

/// A link: its body (model joint), its spheres (centre in the joint frame, radius) and their
/// bounding sphere.
#[derive(Debug, Clone)]
struct Link {
    body: usize,
    centres: Vec<[f32; 3]>,
    radii: Vec<f32>,
    bound: [f32; 3],
    bound_radius: f32,
}

/// The robot and scene in f32 for the batched checks; `None` from [`LaneModel::new`] when
/// the lanes cannot serve them.
#[derive(Debug, Clone)]
pub(crate) struct LaneModel {
    joints: Vec<Joint>,
    /// Per planned joint: whether it turns (its angle is reduced before it becomes a lane).
    turns: Vec<bool>,
    links: Vec<Link>,
    obstacles: Vec<Obstacle>,
    /// The error bound `M` (m) of a lane distance.
    pub(crate) margin: f32,
    arch: Arch,
}

fn f32s<const N: usize>(x: &[f64]) -> [f32; N] {
    std::array::from_fn(|i| x.get(i).copied().unwrap_or(0.0) as f32)
}

impl LaneModel {
    /// The lanes' copy of `robot` in `scene`; `None` when some coordinate is beyond
    /// [`MAX_SCALE`] or not finite.
    pub(crate) fn new(robot: &Robot, scene: &Scene, check_margin: f64) -> Option<LaneModel> {
        let model = &robot.model;
        let (lower, upper) = (model.lower_limits(), model.upper_limits());
        let mut joints = Vec::with_capacity(model.njoints());
        // How far from the world origin a point of the robot can be (m), and the depth of the
        // tree: the rounding of the forward kinematics grows with both.
        let mut extent = vec![0.0f64; model.njoints()];
        let mut depth = vec![0usize; model.njoints()];
        for (i, j) in model.joints().iter().enumerate() {
            let r = j.placement.rotation.matrix();
            let rm: [f64; 9] = std::array::from_fn(|k| r[(k / 3, k % 3)]);
            let t = j.placement.translation;
            let source = robot.active.iter().position(|a| a.joint == i);
            let q = &robot.base_q[j.idx_q.min(robot.base_q.len())..];
            let (axis, revolute, fixed) = match &j.kind {
                JointKind::Universe => (Vector3::z(), true, 0.0),
                JointKind::Revolute(a) => (a.unit().into_inner(), true, q.first().copied()?),
                JointKind::Continuous(a) => {
                    let (c, s) = (q.first().copied()?, q.get(1).copied()?);
                    (a.unit().into_inner(), true, s.atan2(c))
                }
                JointKind::Prismatic(a) => (a.unit().into_inner(), false, q.first().copied()?),
                _ => return None,
            };
            let (u, uu) = (axis, axis * axis.transpose());
            let cross = linkwork_geometry::Matrix3::new(
                0.0, -u.z, u.y, //
                u.z, 0.0, -u.x, //
                -u.y, u.x, 0.0,
            );
            let pick = |m: linkwork_geometry::Matrix3<f64>| -> [f32; 9] {
                let m = r * m;
                std::array::from_fn(|k| m[(k / 3, k % 3)] as f32)
            };
            let (p, fixed) = if matches!(j.kind, JointKind::Universe) {
                (
                    [f32s::<9>(&[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]), [0.0; 9], [0.0; 9]],
                    0.0,
                )
            } else if revolute {
                let id = linkwork_geometry::Matrix3::identity();
                ([pick(uu), pick(id - uu), pick(cross)], fixed)
            } else {
                ([f32s::<9>(&rm), [0.0; 9], [0.0; 9]], fixed)
            };
            let ru = r * u;
            let stroke = if revolute {
                0.0
            } else {
                lower
                    .get(j.idx_q)
                    .map_or(0.0, |l| l.abs())
                    .max(upper.get(j.idx_q).map_or(0.0, |u| u.abs()))
            };
            let parent = if i == 0 { 0 } else { j.parent };
            if i > 0 {
                extent[i] = extent[parent] + t.norm() + stroke + fixed.abs() * f64::from(!revolute);
                depth[i] = depth[parent] + 1;
            }
            joints.push(Joint {
                parent,
                source,
                fixed: if revolute { reduce(fixed) as f32 } else { fixed as f32 },
                revolute,
                p,
                t: f32s(t.as_slice()),
                ru: f32s(ru.as_slice()),
            });
        }
        let mut scale = 0.0f64;
        let mut deepest = 0usize;
        let links = robot
            .links
            .iter()
            .map(|l| {
                let reach = l.spheres.iter().map(|(c, r)| c.norm() + r).fold(0.0, f64::max);
                scale = scale.max(extent.get(l.body).copied().unwrap_or(f64::INFINITY) + reach);
                deepest = deepest.max(depth.get(l.body).copied().unwrap_or(usize::MAX / 2));
                Link {
                    body: l.body,
                    centres: l.spheres.iter().map(|(c, _)| f32s(c.as_slice())).collect(),
                    radii: l.spheres.iter().map(|(_, r)| *r as f32).collect(),
                    bound: f32s(l.bound.0.as_slice()),
                    bound_radius: l.bound.1 as f32,
                }
            })
            .collect();
        let obstacles = scene
            .obstacles
            .iter()
            .map(|o| {
                for x in o.lo.iter().chain(o.hi.iter()) {
                    scale = scale.max(x.abs());
                }
                let r = o.inverse.rotation.matrix();
                Obstacle {
                    r: std::array::from_fn(|k| r[(k / 3, k % 3)] as f32),
                    t: f32s(o.inverse.translation.as_slice()),
                    // A box with the world's axes: its world box's distance, no change of frame.
                    shape: if o.exact_box { Shape::WorldBox } else { shape_of(&o.solid) },
                    lo: f32s(o.lo.as_slice()),
                    hi: f32s(o.hi.as_slice()),
                }
            })
            .collect();
        // Angles beyond `MAX_ANGLE` lose too much in their reduction.
        let angle = robot
            .active
            .iter()
            .filter(|a| !matches!(a.kind, JointKind::Prismatic(_)))
            .map(|a| a.lower.abs().max(a.upper.abs()))
            .chain(joints.iter().filter(|j| j.revolute).map(|j| f64::from(j.fixed.abs())))
            .fold(0.0, f64::max);
        if !(scale.is_finite() && scale <= MAX_SCALE && angle <= MAX_ANGLE) {
            return None;
        }
        // Each of the `depth` products of 3×3 rotations and the sine and cosine adds a few
        // units of f32 rounding to every entry; a position sums `depth` such rotated offsets,
        // and a distance a few operations more: a generous `8 (depth + 4)²` units of `scale`.
        let units = 8.0 * ((deepest + 4) * (deepest + 4)) as f64;
        // An angle rounded to f32 is off by up to `π ε`: each moves the points beyond it by
        // that times `scale`.
        let eps = f64::from(f32::EPSILON);
        let rounding = std::f64::consts::PI * eps * scale.max(1.0) * (deepest + 1) as f64;
        let margin = check_margin + 1e-6 + units * eps * scale.max(1.0) + rounding;
        let turns =
            robot.active.iter().map(|a| !matches!(a.kind, JointKind::Prismatic(_))).collect();

        Some(LaneModel {
            joints,
            turns,
            links,
            obstacles,
            margin: margin as f32,
            arch: Arch::new(),
        })
    }
}

fn shape_of(solid: &Prepared) -> Shape {
    match solid.solid {
        Solid::Box { size } => Shape::Box(f32s::<3>(&size).map(|x| x / 2.0)),
        Solid::Sphere { radius } => Shape::Ball(radius as f32),
        Solid::Cylinder { radius, length } => Shape::Cylinder(radius as f32, (length / 2.0) as f32),
        Solid::Capsule { radius, length } => Shape::Capsule(radius as f32, (length / 2.0) as f32),
        Solid::Convex { .. } => Shape::WorldBox,
    }
}

/// An item a motion checks: link `link` against obstacle `other` (`pair` false) or link
/// `other`, and the index of its clearance speed's inverse (per m) in the motion's table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Item {
    pub(crate) link: u32,
    pub(crate) other: u32,
    pub(crate) pair: bool,
    pub(crate) speed: u32,
}

/// A batched motion's clearance speeds: per row (the links, then the pairs, as [`Item::speed`]
/// indexes them) `inv`, `[1 / v, v]` (per m, m; `[0, 0]`: the row does not move; NaN: not
/// found yet, then found from the row of `rates` — the links', the pairs' — times `step`,
/// `|Δq|`: the rows of the items a blocked motion never reaches are never found).
#[derive(Debug)]
pub(crate) struct Speeds<'a> {
    pub(crate) inv: &'a mut [[f32; 2]],
    pub(crate) rates: [&'a [f64]; 2],
    pub(crate) step: &'a [f64],
}

impl Speeds<'_> {
    /// Row `row`'s `[1 / v, v]` (found now if not yet); `None` for a row beyond the table or
    /// a speed that is not a number.
    #[inline(always)]
    fn inverse(&mut self, row: usize) -> Option<[f32; 2]> {
        let w = *self.inv.get(row)?;
        if !w[0].is_nan() {
            return Some(w);
        }
        let links = self.rates[0].len() / self.step.len().max(1);
        let v = if row < links {
            super::speed::row_speed(self.rates[0], row, self.step)
        } else {
            super::speed::row_speed(self.rates[1], row - links, self.step)
        };
        if !(v >= 0.0) {
            return None;
        }
        let w = if v > 0.0 { [(1.0 / v) as f32, v as f32] } else { [0.0; 2] };
        self.inv[row] = w;
        Some(w)
    }
}

/// The buffers of the batched checks.
#[derive(Debug, Clone)]
pub(crate) struct LaneWork {
    /// The planned joints' values, per lane.
    q: Vec<Lane>,
    /// Per model joint: `R` (row-major) and `t` of `X_WJ`.
    rot: Vec<[Lane; 9]>,
    trans: Vec<[Lane; 3]>,
    /// Per link: its sphere centres in the world (valid when `fresh[link]`), and its bounding
    /// sphere's centre.
    centres: Vec<Vec<[Lane; 3]>>,
    fresh: Vec<bool>,
    bound: Vec<[Lane; 3]>,
    /// Out: per lane, the clearance radius, and whether the state is unsure.
    pub(crate) radius: Lane,
    pub(crate) unsure: [bool; LANES],
    /// Out, when asked to stop at the first unsure state: that state (the other lanes'
    /// results are then incomplete).
    pub(crate) aborted: Option<usize>,
    /// Out: the first state found to touch for certain (an item's distance below `−M`); the
    /// batch stops there.
    pub(crate) hit: Option<usize>,
    /// Out, with `hit`: the index of the item that touches.
    pub(crate) hit_item: usize,
    /// Out, per item: whether it is apart within every state's cap (so, when the caps cover
    /// the motion, all along it).
    pub(crate) far: Vec<bool>,
    /// Sphere indices of a pair's narrow phase.
    near_a: Vec<usize>,
    near_b: Vec<usize>,
}

impl LaneWork {
    pub(crate) fn new(lanes: &LaneModel, dim: usize) -> LaneWork {
        let most = lanes.links.iter().map(|l| l.centres.len()).max().unwrap_or(0);
        LaneWork {
            q: vec![splat(0.0); dim],
            rot: vec![[splat(0.0); 9]; lanes.joints.len()],
            trans: vec![[splat(0.0); 3]; lanes.joints.len()],
            centres: lanes.links.iter().map(|l| vec![[splat(0.0); 3]; l.centres.len()]).collect(),
            fresh: vec![false; lanes.links.len()],
            bound: vec![[splat(0.0); 3]; lanes.links.len()],
            radius: splat(0.0),
            unsure: [false; LANES],
            aborted: None,
            hit: None,
            hit_item: 0,
            far: Vec::new(),
            near_a: Vec::with_capacity(most),
            near_b: Vec::with_capacity(most),
        }
    }
}

/// Checks the states `a + t_j (b − a)` (`t_j = ts[j]`, `j < ts.len() ≤ LANES`; `a`, `b`: len
/// of the planned joints) against `items` (at the clearance speeds `speeds`): into
/// `work.radius[j]` the clearance radius (at
/// most `caps[j]`), `work.unsure[j]` when the state needs the scalar check; with `stop`, at
/// the first item that makes a state unsure, that state into `work.aborted`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn check(
    lanes: &LaneModel,
    work: &mut LaneWork,
    items: &[Item],
    speeds: &mut Speeds<'_>,
    a: &[f64],
    b: &[f64],
    ts: &[f64],
    caps: &[f64],
    stop: bool,
) {
    let n = ts.len().min(LANES);
    work.aborted = None;
    work.hit = None;
    if n == 0 || a.len() != work.q.len() || b.len() != work.q.len() {
        work.unsure = [true; LANES];
        return;
    }
    // The unused lanes repeat the last state.
    let t: [f64; LANES] = build!(LANES, |j| ts[j.min(n - 1)]);
    for ((lane, (x, y)), turns) in work.q.iter_mut().zip(a.iter().zip(b)).zip(&lanes.turns) {
        *lane = build!(LANES, |j| {
            let v = x + t[j] * (y - x);
            (if *turns { reduce(v) } else { v }) as f32
        });
    }
    let cap: Lane = build!(LANES, |j| caps.get(j.min(n - 1)).copied().unwrap_or(0.0) as f32);
    lanes.arch.dispatch(Batch { lanes, work, items, speeds, cap, stop: stop.then_some(n) });
}

struct Batch<'a, 'b> {
    lanes: &'a LaneModel,
    work: &'a mut LaneWork,
    items: &'a [Item],
    speeds: &'a mut Speeds<'b>,
    cap: Lane,
    /// Stop at the first unsure state of the first `n` lanes.
    stop: Option<usize>,
}

impl WithSimd for Batch<'_, '_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) {
        let Batch { lanes, work, items, speeds, cap, stop } = self;
        kinematics(lanes, work);
        let m = lanes.margin;
        let mut radius = cap;
        let mut unsure = [false; LANES];
        work.far.clear();
        work.far.resize(items.len(), false);
        for (index, item) in items.iter().enumerate() {
            let (k, other) = (item.link as usize, item.other as usize);
            let (Some(link), Some(bk)) = (lanes.links.get(k), work.bound.get(k).copied()) else {
                unsure = [true; LANES];
                continue;
            };
            // Bounding spheres first: an item that cannot limit any lane's radius is skipped.
            // Squared: `(ℓ − M) w > ρ` with `ℓ = |c − x| − R` is `|c − x|² > (R + M + ρ v)²`.
            let (gap2, reach) = if item.pair {
                let (Some(l2), Some(b2)) = (lanes.links.get(other), work.bound.get(other)) else {
                    unsure = [true; LANES];
                    continue;
                };
                let (dx, dy, dz) = (sub(bk[0], b2[0]), sub(bk[1], b2[1]), sub(bk[2], b2[2]));
                let gap2 = add(add(mul(dx, dx), mul(dy, dy)), mul(dz, dz));
                (gap2, link.bound_radius + l2.bound_radius + m)
            } else {
                let Some(o) = lanes.obstacles.get(other) else {
                    unsure = [true; LANES];
                    continue;
                };
                (box_distance2(&bk, &o.lo, &o.hi), link.bound_radius + m)
            };
            let Some([w, v]) = speeds.inverse(item.speed as usize) else {
                unsure = [true; LANES];
                continue;
            };
            // `!(x > y)`: NaN is never beyond. No early exit: a branch-free reduction.
            let (mut near, mut far) = (false, true);
            if w > 0.0 {
                for j in 0..LANES {
                    let (to_radius, to_cap) = (reach + radius[j] * v, reach + cap[j] * v);
                    near |= !(gap2[j] > to_radius * to_radius);
                    far &= gap2[j] > to_cap * to_cap;
                }
            } else {
                // Not moving: as here all along the motion (no need to test it again).
                for g in gap2 {
                    near |= !(g > reach * reach);
                }
            }
            work.far[index] = far;
            if !near {
                continue;
            }
            // A sphere farther than `v·ρ` (and the error bound) cannot limit the radius.
            let limit: Lane = if w > 0.0 { build!(LANES, |j| radius[j] * v + m) } else { splat(m) };
            let d = if item.pair {
                place(lanes, work, k);
                place(lanes, work, other);
                pair_distance(lanes, work, k, other, limit)
            } else {
                place(lanes, work, k);
                obstacle_distance(lanes, work, k, other, limit)
            };
            let (mut close, mut touch) = (false, false);
            for j in 0..LANES {
                let here = !(d[j] > m);
                unsure[j] |= here;
                close |= here;
                touch |= d[j] < -m;
            }
            if close {
                let n = stop.unwrap_or(LANES);
                if touch && let Some(j) = d[..n].iter().position(|x| *x < -m) {
                    work.hit = Some(j);
                    work.hit_item = index;
                    break;
                }
                if stop.is_some()
                    && let Some(j) = unsure[..n].iter().position(|u| *u)
                {
                    work.aborted = Some(j);
                    break;
                }
            }
            if w > 0.0 {
                let r: Lane = build!(LANES, |j| (d[j] - m) * w);
                radius = min(radius, r);
            }
        }
        work.radius = radius;
        for (u, r) in unsure.iter_mut().zip(radius) {
            *u |= !(r >= 0.0);
        }
        work.unsure = unsure;
        work.fresh.iter_mut().for_each(|f| *f = false);
    }
}

/// `X_WJ` of every model joint, and each link's bounding-sphere centre.
#[inline(always)]
fn kinematics(lanes: &LaneModel, work: &mut LaneWork) {
    let LaneWork { q, rot, trans, bound, .. } = work;
    for (i, j) in lanes.joints.iter().enumerate() {
        let x = match j.source {
            Some(s) => q.get(s).copied().unwrap_or(splat(j.fixed)),
            None => splat(j.fixed),
        };
        // The local rotation and translation.
        let (local, shift): ([Lane; 9], [Lane; 3]) = if j.revolute {
            let (s, c) = sin_cos(x);
            let [p0, p1, p2] = &j.p;
            (
                build!(9, |e| add(affine(p1[e], c, p0[e]), affine(p2[e], s, 0.0))),
                build!(3, |e| splat(j.t[e])),
            )
        } else {
            (build!(9, |e| splat(j.p[0][e])), build!(3, |e| affine(j.ru[e], x, j.t[e])))
        };
        if i == 0 || j.parent >= i {
            rot[i] = local;
            trans[i] = shift;
            continue;
        }
        let (done, rest) = rot.split_at_mut(i);
        let pr = &done[j.parent];
        let pt = trans[j.parent];
        // R = R_p · local, t = t_p + R_p · shift.
        rest[0] = build!(9, |e| {
            let (r, c) = (e / 3, e % 3);
            add(
                add(mul(pr[3 * r], local[c]), mul(pr[3 * r + 1], local[3 + c])),
                mul(pr[3 * r + 2], local[6 + c]),
            )
        });
        trans[i] = build!(3, |r| {
            add(
                pt[r],
                add(
                    add(mul(pr[3 * r], shift[0]), mul(pr[3 * r + 1], shift[1])),
                    mul(pr[3 * r + 2], shift[2]),
                ),
            )
        });
    }
    for (out, link) in bound.iter_mut().zip(&lanes.links) {
        *out = transform(
            &rot[link.body.min(rot.len() - 1)],
            &trans[link.body.min(trans.len() - 1)],
            &link.bound,
        );
    }
}

#[inline(always)]
fn transform(r: &[Lane; 9], t: &[Lane; 3], p: &[f32; 3]) -> [Lane; 3] {
    build!(3, |row| {
        build!(LANES, |j| r[3 * row][j] * p[0]
            + r[3 * row + 1][j] * p[1]
            + r[3 * row + 2][j] * p[2]
            + t[row][j])
    })
}

/// Link `k`'s sphere centres in the world, once per batch.
#[inline(always)]
fn place(lanes: &LaneModel, work: &mut LaneWork, k: usize) {
    if work.fresh[k] {
        return;
    }
    let link = &lanes.links[k];
    let (r, t) = (&work.rot[link.body], &work.trans[link.body]);
    for (out, c) in work.centres[k].iter_mut().zip(&link.centres) {
        *out = transform(r, t, c);
    }
    work.fresh[k] = true;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_sines_and_cosines_are_f32_accurate_over_the_angles_served() {
        let (mut largest, mut count) = (0.0f64, 0);
        let n = 20_000;
        for batch in 0..n / LANES {
            let theta: Lane = build!(LANES, |j| {
                let i = (batch * LANES + j) as f64 / n as f64;
                reduce((2.0 * i - 1.0) * 64.0 * std::f64::consts::PI) as f32
            });
            let (s, c) = sin_cos(theta);
            for j in 0..LANES {
                let x = f64::from(theta[j]);
                let error =
                    (f64::from(s[j]) - x.sin()).abs().max((f64::from(c[j]) - x.cos()).abs());
                largest = largest.max(error);
                count += 1;
            }
        }
        assert_eq!(count, n);
        // Off by some units of f32 rounding (a positive control), never more.
        assert!(largest > 1e-9 && largest < 1e-6, "largest error {largest}");
    }
}
