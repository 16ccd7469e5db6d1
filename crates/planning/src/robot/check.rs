//! The checks: forward kinematics, a broad phase on each link's bounding sphere against each
//! obstacle's box and each other link's sphere, the exact narrow phase (spheres or parry), and
//! the clearance certificate of a motion.

use linkwork_description::JointKind;
use linkwork_geometry::Vector3;
use linkwork_kinematics::{Data, forward_kinematics};

use super::lanes::{Item, LaneModel, LaneWork};
pub(crate) use super::speed::{Speed, link_speed_here, pair_speed_here, set_speeds};
use super::{CollisionModel, Robot, RobotWorld};
use crate::space::StateValidity;

/// Subtracted from every clearance (m) before it certifies a motion: rounding can never turn a
/// touching pair into a free one.
pub(crate) const MARGIN: f64 = 1e-9;

/// What makes a state invalid (indices into the planned joints, links and obstacles).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Hit {
    Limit(usize),
    Obstacle(usize, usize),
    Pair(usize, usize),
}

/// The buffers of the checks.
#[derive(Debug)]
pub(crate) struct Work {
    pub(super) data: Data,
    q: Vec<f64>,
    /// Each link's bounding-sphere centre in the world.
    pub(super) bound: Vec<Vector3<f64>>,
    /// Each link's sphere centres in the world (valid when `stamp[link] == now`).
    spheres: Vec<Vec<Vector3<f64>>>,
    stamp: Vec<u64>,
    pub(super) now: u64,
    /// Per link and per pair, for the motion set by [`set_speeds`]: how fast its clearance can
    /// fall per unit of the motion's t anywhere (`v`), and the growth term `b` of the bound
    /// that also uses each state's own geometry (see [`Speed`]).
    pub(crate) link_speed: Vec<Speed>,
    pub(crate) pair_speed: Vec<Speed>,
    /// The motion's `|Δq|` (len: planned joints).
    pub(super) step: Vec<f64>,
    /// Per link and planned joint, at the state placed: `|Δq_i|` times the largest distance of
    /// the link's bounding sphere from joint i's axis (valid when `local_stamp[link] == now`).
    pub(super) local: Vec<f64>,
    pub(super) local_stamp: Vec<u64>,
    /// Per link and planned joint, for the motion: `|Δq_i|` times how fast link k's distance
    /// from joint i's axis can grow (`links × planned joints`, see [`set_speeds`]).
    pub(super) growth: Vec<f64>,
    /// Each planned revolute joint's axis in the world at the state placed (origin, unit
    /// direction), valid when `axes_stamp == now`.
    pub(super) axes: Vec<(Vector3<f64>, Vector3<f64>)>,
    pub(super) axes_stamp: u64,
    /// Whether the motion's speeds have their growth terms (see [`set_speeds`]).
    pub(super) grown: bool,
    pub(super) queue: Vec<[f64; 4]>,
    pub(super) state: Vec<f64>,
    /// The item (see [`evaluate`]) that hit or limited the clearance last.
    hint: usize,
    /// Sphere indices of a pair's narrow phase.
    near: Vec<usize>,
    /// The state last placed by [`place`], if any.
    state_placed: Vec<f64>,
    placed: bool,
    /// The batched checks' buffers (with a [`LaneModel`]), and the items a motion checks.
    pub(super) lanes: Option<LaneWork>,
    pub(super) items: Vec<Item>,
    /// Every item a batched motion checks, in the order they are tested: the one that touched
    /// last first (move to front).
    pub(super) order: Vec<Item>,
    /// The inverse clearance speeds (per m) of the batched motion's links, then of its pairs,
    /// and the speeds (0: not moving; NaN: not found yet), indexed by [`Item::speed`].
    pub(super) inv: Vec<[f32; 2]>,
}

impl Work {
    pub(crate) fn new(robot: &Robot, lanes: Option<&LaneModel>) -> Self {
        Work {
            data: Data::new(&robot.model),
            q: robot.base_q.clone(),
            bound: vec![Vector3::zeros(); robot.links.len()],
            spheres: robot.links.iter().map(|l| vec![Vector3::zeros(); l.spheres.len()]).collect(),
            stamp: vec![0; robot.links.len()],
            now: 0,
            link_speed: vec![Speed::default(); robot.links.len()],
            pair_speed: vec![Speed::default(); robot.pairs.len()],
            step: vec![0.0; robot.active.len()],
            local: vec![0.0; robot.links.len() * robot.active.len()],
            local_stamp: vec![0; robot.links.len()],
            growth: vec![0.0; robot.links.len() * robot.active.len()],
            axes: vec![(Vector3::zeros(), Vector3::zeros()); robot.active.len()],
            axes_stamp: 0,
            grown: false,
            queue: Vec::new(),
            state: vec![0.0; robot.active.len()],
            hint: usize::MAX,
            state_placed: vec![0.0; robot.active.len()],
            near: Vec::with_capacity(
                robot.links.iter().map(|l| l.spheres.len()).max().unwrap_or(0),
            ),
            placed: false,
            lanes: lanes.map(|l| LaneWork::new(l, robot.active.len())),
            items: Vec::new(),
            order: Vec::new(),
            inv: Vec::new(),
        }
    }
}

impl Work {
    /// The world pose of model joint `body` at the state placed.
    #[cfg(test)]
    pub(crate) fn data_pose(&self, body: usize) -> linkwork_geometry::Pose {
        self.data.joint_in_world[body]
    }

    /// Tests the items in their order at the next check.
    pub(crate) fn forget_hint(&mut self) {
        self.hint = usize::MAX;
    }
}

/// Writes the position `x` of a joint of `kind` into its part of `q`.
pub(crate) fn write_joint(kind: &JointKind, q: &mut [f64], x: f64) {
    match kind {
        JointKind::Continuous(_) => {
            if let [c, s, ..] = q {
                (*c, *s) = (x.cos(), x.sin());
            }
        }
        _ => {
            if let Some(v) = q.first_mut() {
                *v = x;
            }
        }
    }
}

/// The squared distance from `p` to the box `[lo, hi]` (0 inside).
#[inline]
fn box_distance2(p: &Vector3<f64>, lo: &Vector3<f64>, hi: &Vector3<f64>) -> f64 {
    let dx = (lo.x - p.x).max(p.x - hi.x).max(0.0);
    let dy = (lo.y - p.y).max(p.y - hi.y).max(0.0);
    let dz = (lo.z - p.z).max(p.z - hi.z).max(0.0);
    dx * dx + dy * dy + dz * dz
}

/// Whether the lower bound `sqrt(d2) − r` exceeds `limit` (`limit ≥ 0`), without the root.
#[inline]
fn beyond(d2: f64, r: f64, limit: f64) -> bool {
    let reach = r + limit;
    d2 > reach * reach
}

/// Checks `q` (len = planned joints); `Ok(ρ)`: valid, and free for every t within `ρ` (≤ `cap`)
/// of this state along a motion whose clearance speeds are in `work` (when `moving`; else
/// `ρ = cap` and the speeds are not read); `Err`: what it hits.
///
/// The items — each link against each obstacle, then each checked pair — are tested on their
/// bounding spheres first and exactly only when these come within `v·ρ + MARGIN` (`v`: the
/// item's clearance speed, 0 for a state alone): an item farther away neither touches nor
/// lowers `ρ`. The item that hit or limited `ρ` last is tested first, so the next state of a
/// motion (or the next colliding sample) settles early.
pub(crate) fn evaluate(
    world: &RobotWorld,
    work: &mut Work,
    q: &[f64],
    moving: bool,
    cap: f64,
) -> Result<f64, Hit> {
    place(world, work, q)?;
    let robot = &*world.robot;
    let obstacles = &world.scene.obstacles;
    let nobs = obstacles.len();
    let nlo = robot.links.len() * nobs;
    let mut rho = cap;
    let mut limiter = usize::MAX;
    // The item that hit or limited last, first.
    let hint = work.hint;
    if hint < nlo + robot.pairs.len() {
        let (v, d) = if hint < nlo {
            let k = hint / nobs;
            let v = if moving { link_speed_here(world, work, k) } else { Speed::STILL };
            let limit = v.fall(rho) + MARGIN;
            (v, obstacle_distance(world, work, k, hint % nobs, limit, v.moving()))
        } else {
            let (a, b) = robot.pairs[hint - nlo];
            let v = if moving { pair_speed_here(world, work, hint - nlo) } else { Speed::STILL };
            (v, pair_within(world, work, a, b, v.fall(rho) + MARGIN, v.moving()))
        };
        if d <= 0.0 {
            return Err(hit_of(robot, nobs, hint));
        }
        if v.moving() && d.is_finite() {
            rho = rho.min(v.radius((d - MARGIN).max(0.0)));
            limiter = hint;
        }
    }
    let (tree, order) = (&world.scene.tree, &world.scene.order);
    // The tree is balanced: 2 entries per level, 2^24 obstacles at most.
    let mut stack = [0usize; 48];
    for k in 0..robot.links.len() {
        // The global bound culls first; the state's own, tighter, for what it lets through.
        let mut v = if moving { Speed::linear(work.link_speed[k].v) } else { Speed::STILL };
        let mut local = !moving;
        let (centre, radius) = (work.bound[k], robot.links[k].bound.1);
        // The obstacles' box tree, depth first.
        stack[0] = 0;
        let mut top = usize::from(!tree.is_empty());
        while top > 0 {
            top -= 1;
            let Some(node) = tree.get(stack[top]) else { continue };
            if beyond(box_distance2(&centre, &node.lo, &node.hi), radius, v.fall(rho) + MARGIN) {
                continue;
            }
            if !node.leaf {
                if top + 2 <= stack.len() {
                    stack[top] = node.span.1;
                    stack[top + 1] = node.span.0;
                    top += 2;
                }
                continue;
            }
            for &o in order.get(node.span.0..node.span.1).unwrap_or(&[]) {
                let Some(obstacle) = obstacles.get(o) else { continue };
                let limit = v.fall(rho) + MARGIN;
                // The broad phase inline; the narrow one only for what comes within the limit.
                let d2 = box_distance2(&centre, &obstacle.lo, &obstacle.hi);
                if beyond(d2, radius, limit) || k * nobs + o == hint {
                    continue;
                }
                if !local {
                    v = link_speed_here(world, work, k);
                    local = true;
                    if beyond(d2, radius, v.fall(rho) + MARGIN) {
                        continue;
                    }
                }
                let limit = v.fall(rho) + MARGIN;
                let d = obstacle_distance(world, work, k, o, limit, v.moving());
                if d <= 0.0 {
                    work.hint = k * nobs + o;
                    return Err(Hit::Obstacle(k, o));
                }
                if v.moving() && d.is_finite() {
                    let r = v.radius((d - MARGIN).max(0.0));
                    if r < rho {
                        rho = r;
                        limiter = k * nobs + o;
                    }
                }
            }
        }
    }
    for (p, (&(a, b), &reach)) in robot.pairs.iter().zip(&robot.pair_reach).enumerate() {
        let global = if moving { work.pair_speed[p].v } else { 0.0 };
        let (Some(ca), Some(cb)) = (work.bound.get(a), work.bound.get(b)) else { continue };
        let gap2 = (ca - cb).norm_squared();
        if beyond(gap2, reach, global * rho + MARGIN) || nlo + p == hint {
            continue;
        }
        let v = if moving { pair_speed_here(world, work, p) } else { Speed::STILL };
        let limit = v.fall(rho) + MARGIN;
        if beyond(gap2, reach, limit) {
            continue;
        }
        let d = pair_within(world, work, a, b, limit, v.moving());
        if d <= 0.0 {
            work.hint = nlo + p;
            return Err(Hit::Pair(a, b));
        }
        if v.moving() && d.is_finite() {
            let r = v.radius((d - MARGIN).max(0.0));
            if r < rho {
                rho = r;
                limiter = nlo + p;
            }
        }
    }
    if limiter != usize::MAX {
        work.hint = limiter;
    }
    Ok(rho.max(0.0) * (1.0 - 1e-12))
}

/// The hit of item `item` (see [`evaluate`]).
fn hit_of(robot: &Robot, nobs: usize, item: usize) -> Hit {
    let nlo = robot.links.len() * nobs;
    match robot.pairs.get(item.wrapping_sub(nlo)) {
        Some(&(a, b)) if item >= nlo => Hit::Pair(a, b),
        _ => Hit::Obstacle(item / nobs.max(1), item % nobs.max(1)),
    }
}

/// The distance from link `k` to obstacle `o` (≤ 0: touching) when it is at most `limit`
/// (m, > 0); else a lower bound of it greater than `limit` or ∞. `exact`: for the shapes
/// model, the distance (else 0 or ∞).
fn obstacle_distance(
    world: &RobotWorld,
    work: &mut Work,
    k: usize,
    o: usize,
    limit: f64,
    exact: bool,
) -> f64 {
    let link = &world.robot.links[k];
    let Some(obstacle) = world.scene.obstacles.get(o) else { return f64::INFINITY };
    if beyond(box_distance2(&work.bound[k], &obstacle.lo, &obstacle.hi), link.bound.1, limit) {
        return f64::INFINITY;
    }
    if world.model == CollisionModel::Shapes {
        return shapes_distance(world, work, k, None, Some(o), exact);
    }
    let centres = world_spheres(world, work, k);
    let mut d = f64::INFINITY;
    for (c, (_, r)) in centres.iter().zip(&link.spheres) {
        let d2 = box_distance2(c, &obstacle.lo, &obstacle.hi);
        if beyond(d2, *r, limit.min(d.max(0.0))) {
            continue;
        }
        let this = if obstacle.exact_box {
            d2.sqrt() - r
        } else {
            let local = obstacle.inverse.rotation * c + obstacle.inverse.translation;
            obstacle.solid.point_distance(&local) - r
        };
        d = d.min(this);
        if d <= 0.0 {
            return d;
        }
    }
    // A sphere skipped as farther than `limit` may be nearer than `d`.
    d.min(limit)
}

/// Checks the limits of `q`, writes it into the full configuration and places the links.
pub(crate) fn place(world: &RobotWorld, work: &mut Work, q: &[f64]) -> Result<(), Hit> {
    let robot = &*world.robot;
    if q.len() != robot.active.len() {
        return Err(Hit::Limit(q.len().min(robot.active.len().saturating_sub(1))));
    }
    for (i, (a, x)) in robot.active.iter().zip(q).enumerate() {
        // NaN fails both comparisons.
        if !(a.lower <= *x && *x <= a.upper) {
            return Err(Hit::Limit(i));
        }
    }
    // The same state as the last one placed (a motion's end, checked alone first): as placed.
    if work.placed && work.state_placed.iter().zip(q).all(|(a, b)| a.to_bits() == b.to_bits()) {
        return Ok(());
    }
    for (a, x) in robot.active.iter().zip(q) {
        write_joint(&a.kind, &mut work.q[a.idx_q..], *x);
    }
    work.state_placed.copy_from_slice(q);
    work.placed = true;
    forward_kinematics(&robot.model, &mut work.data, &work.q);
    work.now += 1;
    for (k, link) in robot.links.iter().enumerate() {
        let x = &work.data.joint_in_world[link.body];
        work.bound[k] = x.rotation * link.bound.0 + x.translation;
    }
    Ok(())
}

/// The distance between links `a` and `b` placed by [`place`] (≤ 0: touching); `exact`: the
/// distance, else any positive value when apart.
pub(crate) fn pair_distance(
    world: &RobotWorld,
    work: &mut Work,
    a: usize,
    b: usize,
    exact: bool,
) -> f64 {
    pair_within(world, work, a, b, f64::INFINITY, exact)
}

/// The distance between links `a` and `b` (≤ 0: touching) when it is at most `limit`
/// (m, positive); else a lower bound of it greater than `limit` or ∞. `exact`: for the shapes model,
/// the distance (else 0 or ∞).
fn pair_within(
    world: &RobotWorld,
    work: &mut Work,
    a: usize,
    b: usize,
    limit: f64,
    exact: bool,
) -> f64 {
    let (la, lb) = (&world.robot.links[a], &world.robot.links[b]);
    let gap2 = (work.bound[a] - work.bound[b]).norm_squared();
    if beyond(gap2, la.bound.1 + lb.bound.1, limit) {
        return f64::INFINITY;
    }
    if world.model == CollisionModel::Shapes {
        return shapes_distance(world, work, a, Some(b), None, exact);
    }
    world_spheres(world, work, a);
    world_spheres(world, work, b);
    let Work { spheres, bound, near, .. } = work;
    let (centre_a, centre_b) = (bound[a], bound[b]);
    let (sa, sb) = (&spheres[a], &spheres[b]);
    // Link b's spheres that come within the limit of link a's bounding sphere.
    near.clear();
    for (j, (cb, (_, rb))) in sb.iter().zip(&lb.spheres).enumerate() {
        if !beyond((cb - centre_a).norm_squared(), rb + la.bound.1, limit) {
            near.push(j);
        }
    }
    let mut d = f64::INFINITY;
    if near.is_empty() {
        return d;
    }
    for (ca, (_, ra)) in sa.iter().zip(&la.spheres) {
        // The sphere against link b's bounding sphere first.
        if beyond((ca - centre_b).norm_squared(), ra + lb.bound.1, limit.min(d.max(0.0))) {
            continue;
        }
        for &j in near.iter() {
            let (Some(cb), Some((_, rb))) = (sb.get(j), lb.spheres.get(j)) else { continue };
            let d2 = (ca - cb).norm_squared();
            if beyond(d2, ra + rb, limit.min(d.max(0.0))) {
                continue;
            }
            d = d.min(d2.sqrt() - ra - rb);
            if d <= 0.0 {
                return d;
            }
        }
    }
    // A sphere skipped as farther than `limit` may be nearer than `d`.
    d.min(limit)
}

/// Link `k`'s sphere centres in the world for the current FK.
fn world_spheres<'w>(world: &RobotWorld, work: &'w mut Work, k: usize) -> &'w [Vector3<f64>] {
    if work.stamp[k] != work.now {
        let link = &world.robot.links[k];
        let x = &work.data.joint_in_world[link.body];
        for (out, (c, _)) in work.spheres[k].iter_mut().zip(&link.spheres) {
            *out = x.rotation * c + x.translation;
        }
        work.stamp[k] = work.now;
    }
    &work.spheres[k]
}

/// The distance (0 when touching) between link `k`'s solids and link `other`'s or obstacle
/// `obstacle`'s, by parry; `exact`: the distance, else only whether they touch (0 or ∞).
fn shapes_distance(
    world: &RobotWorld,
    work: &Work,
    k: usize,
    other: Option<usize>,
    obstacle: Option<usize>,
    exact: bool,
) -> f64 {
    use super::geometry::to_parry;
    let links = &world.robot.links;
    let pose_of = |l: usize| to_parry(&work.data.joint_in_world[links[l].body]);
    let xk = pose_of(k);
    let mut d = f64::INFINITY;
    let mut against = |pose: &glamx::DPose3, shape: &super::geometry::Support| {
        for (s, _, local) in &links[k].solids {
            let here = xk * *local;
            let this = if exact {
                super::geometry::distance(&here, &s.shape, pose, shape)
            } else if super::geometry::touching(&here, &s.shape, pose, shape) {
                0.0
            } else {
                f64::INFINITY
            };
            d = d.min(this);
            if d <= 0.0 {
                return true;
            }
        }
        false
    };
    if let Some(o) = obstacle {
        let ob = &world.scene.obstacles[o];
        if against(&ob.parry_pose, &ob.solid.shape) {
            return 0.0;
        }
    }
    if let Some(l) = other {
        let xl = pose_of(l);
        for (s, _, local) in &links[l].solids {
            if against(&(xl * *local), &s.shape) {
                return 0.0;
            }
        }
    }
    d
}

/// [`evaluate`] by brute force, for the tests: every item's exact distance (every sphere
/// against every obstacle by its solid's distance, every pair of spheres), no broad phase.
#[cfg(test)]
pub(crate) fn brute_force(
    world: &RobotWorld,
    work: &mut Work,
    q: &[f64],
    moving: bool,
    cap: f64,
) -> Result<f64, ()> {
    place(world, work, q).map_err(|_| ())?;
    let robot = &*world.robot;
    let mut rho = cap;
    let mut valid = true;
    for (k, link) in robot.links.iter().enumerate() {
        let x = work.data.joint_in_world[link.body];
        let centres: Vec<_> =
            link.spheres.iter().map(|(c, r)| (x.rotation * c + x.translation, *r)).collect();
        work.spheres[k] = centres.iter().map(|c| c.0).collect();
        let v = if moving { link_speed_here(world, work, k) } else { Speed::STILL };
        for obstacle in &world.scene.obstacles {
            let d = centres
                .iter()
                .map(|(c, r)| {
                    let local = obstacle.inverse.rotation * c + obstacle.inverse.translation;
                    obstacle.solid.point_distance(&local) - r
                })
                .fold(f64::INFINITY, f64::min);
            valid &= d > 0.0;
            if v.moving() {
                rho = rho.min(v.radius((d - MARGIN).max(0.0)));
            }
        }
    }
    for (p, &(a, b)) in robot.pairs.iter().enumerate() {
        let (la, lb) = (&robot.links[a], &robot.links[b]);
        let mut d = f64::INFINITY;
        for (ca, (_, ra)) in work.spheres[a].iter().zip(&la.spheres) {
            for (cb, (_, rb)) in work.spheres[b].iter().zip(&lb.spheres) {
                d = d.min((ca - cb).norm() - ra - rb);
            }
        }
        valid &= d > 0.0;
        let v = if moving { pair_speed_here(world, work, p) } else { Speed::STILL };
        if v.moving() {
            rho = rho.min(v.radius((d - MARGIN).max(0.0)));
        }
    }
    // The next `place` transforms the spheres again.
    work.placed = false;
    if valid { Ok(rho.max(0.0) * (1.0 - 1e-12)) } else { Err(()) }
}

impl StateValidity for RobotWorld {
    fn is_valid(&self, q: &[f64]) -> bool {
        if q.len() != self.dimension() {
            return false;
        }
        let mut work = self.work.borrow_mut();
        evaluate(self, &mut work, q, false, 1.0).is_ok()
    }

    fn why_invalid(&self, q: &[f64]) -> String {
        match self.violation(q) {
            Ok(Some(v)) => v.to_string(),
            Ok(None) => "valid".into(),
            Err(e) => e.to_string(),
        }
    }

    fn motion_valid_at(&self, a: &[f64], b: &[f64], step: f64, checks: &mut u64) -> Option<bool> {
        Some(super::motion::motion(self, a, b, step, checks))
    }

    /// The batched sphere check takes `b` in its first batch.
    fn motion_checks_end(&self) -> bool {
        self.batched()
    }
}

impl RobotWorld {
    /// Whether motions are checked by the batched sphere check (which checks both ends).
    pub(crate) fn batched(&self) -> bool {
        self.lanes.is_some() && self.model == CollisionModel::Spheres
    }
}
