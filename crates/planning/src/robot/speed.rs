//! The clearance speeds of a motion: how fast the distance of each link to an obstacle, and of
//! each checked pair of links, can fall per unit of the motion's parameter — from rates that
//! hold in every configuration and from each checked state's own geometry.

use linkwork_description::JointKind;
use linkwork_geometry::Vector3;

use super::check::Work;
use super::{Robot, RobotWorld};

/// How fast an item's clearance (m) can fall along a motion, per unit of its parameter t: within
/// `|τ|` of a checked state it falls at most `min(v·|τ|, a·|τ| + b·τ²/2)`. `v` holds anywhere
/// (the links' largest distances from the joint axes over all configurations); `a` is the same
/// sum with the distances at the checked state, and `b` bounds how fast these distances grow as
/// the joints between the axis and the link move.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Speed {
    pub(crate) v: f64,
    pub(crate) a: f64,
    pub(crate) b: f64,
}

impl Speed {
    /// Not moving at all (a state alone).
    pub(crate) const STILL: Speed = Speed { v: 0.0, a: 0.0, b: 0.0 };

    /// The global speed `v` alone, no growth term yet (see `set_global_speeds`).
    pub(crate) fn linear_only(v: f64) -> Speed {
        Speed { v, a: 0.0, b: 0.0 }
    }

    /// The global bound alone: `v·|τ|`.
    pub(crate) fn linear(v: f64) -> Speed {
        Speed { v, a: v, b: 0.0 }
    }

    /// The largest fall of the clearance within `|τ| ≤ t` (m).
    #[inline]
    pub(crate) fn fall(&self, t: f64) -> f64 {
        (self.v * t).min(self.a * t + 0.5 * self.b * t * t)
    }

    /// The largest `t` with `fall(t) ≤ x` (`x ≥ 0`; ∞ when it never falls).
    #[inline]
    pub(crate) fn radius(&self, x: f64) -> f64 {
        let linear = if self.v > 0.0 { x / self.v } else { f64::INFINITY };
        let root = self.a + (self.a * self.a + 2.0 * self.b * x).sqrt();
        let local = if root > 0.0 { 2.0 * x / root } else { f64::INFINITY };
        linear.max(local)
    }

    pub(crate) fn moving(&self) -> bool {
        self.v > 0.0
    }
}

/// The joints from `body` up to the root (model indices, `body` first).
fn support(robot: &Robot, body: usize) -> Vec<usize> {
    let mut out = Vec::new();
    let mut j = body;
    while j != 0 {
        out.push(j);
        j = robot.model.joint(j).parent;
    }
    out
}

/// The rate bounds: a point of link k moves at most `Σ_i |Δq_i| · rate[k][i]` when the planned
/// joints move by `Δq` (revolute i: the distance from its axis to the link's farthest point,
/// bounded by the lengths of the joint placements between them plus the link's reach about its
/// joint; prismatic i: 1), and the distance of a pair changes at most by the rates of the joints
/// that move one link and not the other (common joints move both rigidly).
pub(crate) fn rates(robot: &mut Robot) {
    let n = robot.active.len();
    let model = &robot.model;
    let lower = model.lower_limits();
    let upper = model.upper_limits();
    let mut link_rate = vec![0.0; robot.links.len() * n];
    let supports: Vec<Vec<usize>> = robot.links.iter().map(|l| support(robot, l.body)).collect();
    let mut link_chain = vec![Vec::new(); robot.links.len()];
    for (k, link) in robot.links.iter().enumerate() {
        let reach = link.spheres.iter().map(|(c, r)| c.norm() + r).fold(0.0, f64::max);
        for (i, a) in robot.active.iter().enumerate() {
            let Some(pos) = supports[k].iter().position(|&j| j == a.joint) else { continue };
            link_chain[k].push((pos, i));
            link_rate[k * n + i] = match &a.kind {
                JointKind::Revolute(axis) | JointKind::Continuous(axis) => {
                    let axis = axis.unit().into_inner();
                    // The distance from the axis, in the joint's frame, of what it carries
                    // rigidly: the next joint's origin, or the link's spheres.
                    let off_axis = |p: &Vector3<f64>| (p - axis * axis.dot(p)).norm();
                    // The joints after `a` down to the body: their offsets and strokes, the
                    // first of them fixed in `a`'s frame (only its distance from the axis).
                    let chain: f64 = supports[k][..pos]
                        .iter()
                        .rev()
                        .enumerate()
                        .map(|(nth, &j)| {
                            let jm = model.joint(j);
                            let stroke = match jm.kind {
                                JointKind::Prismatic(_) => {
                                    lower[jm.idx_q].abs().max(upper[jm.idx_q].abs())
                                }
                                _ => 0.0,
                            };
                            let t = &jm.placement.translation;
                            let offset = if nth == 0 { off_axis(t) } else { t.norm() };
                            offset + stroke
                        })
                        .sum();
                    if pos == 0 {
                        link.spheres.iter().map(|(c, r)| off_axis(c) + r).fold(0.0, f64::max)
                    } else {
                        chain + reach
                    }
                }
                _ => 1.0,
            };
        }
        // Root first.
        link_chain[k].sort_by_key(|b| std::cmp::Reverse(b.0));
    }
    robot.axes = robot
        .active
        .iter()
        .map(|a| match &a.kind {
            JointKind::Revolute(axis) | JointKind::Continuous(axis) => axis.unit().into_inner(),
            _ => Vector3::zeros(),
        })
        .collect();
    robot.link_chain =
        link_chain.into_iter().map(|c| c.into_iter().map(|(_, i)| i).collect()).collect();
    let mut pair_rate = vec![0.0; robot.pairs.len() * n];
    for (p, &(a, b)) in robot.pairs.iter().enumerate() {
        for (i, act) in robot.active.iter().enumerate() {
            let in_a = supports[a].contains(&act.joint);
            let in_b = supports[b].contains(&act.joint);
            if in_a != in_b {
                pair_rate[p * n + i] = link_rate[a * n + i] + link_rate[b * n + i];
            }
        }
    }
    robot.link_rate = link_rate;
    robot.pair_rate = pair_rate;
    let links = &robot.links;
    robot.pair_reach =
        robot.pairs.iter().map(|&(a, b)| links[a].bound.1 + links[b].bound.1).collect();
}

/// The clearance speeds of the motion from `a` to `b` (len: the planned joints) into `work`:
/// the global `v` and the growth `b` of each link and pair (`a` is found at each state).
///
/// Link k's point p moves at `|ṗ| ≤ Σ_i |Δq_i| · dist(p, axis_i)` per unit of t, and
/// `dist(p, axis_i)` changes only with the joints between axis i and the link, at most by
/// `W_ki = Σ_{j after i} rate_kj |Δq_j|` per unit of t: hence `b_k = Σ_i |Δq_i| W_ki`.
pub(crate) fn set_speeds(robot: &Robot, work: &mut Work, a: &[f64], b: &[f64]) {
    set_global_speeds(robot, work, a, b);
    grow_speeds(robot, work);
}

/// The global speeds `v` alone (the batched check's), with `b = 0` until [`grow_speeds`]:
/// `work.grown` tells.
pub(crate) fn set_global_speeds(robot: &Robot, work: &mut Work, a: &[f64], b: &[f64]) {
    let dim = robot.active.len();
    let nl = robot.links.len();
    work.link_speed.resize(nl, Speed::default());
    work.pair_speed.resize(robot.pairs.len(), Speed::default());
    work.step.clear();
    work.step.extend(a.iter().zip(b).map(|(x, y)| (y - x).abs()));
    work.step.resize(dim, 0.0);
    work.local.resize(nl * dim, 0.0);
    work.local_stamp.iter_mut().for_each(|s| *s = 0);
    work.axes_stamp = 0;
    work.grown = false;
    let Work { step, link_speed, pair_speed, .. } = work;
    for (k, speed) in link_speed.iter_mut().enumerate() {
        *speed = Speed::linear_only(row_speed(&robot.link_rate, k, step));
    }
    for (p, speed) in pair_speed.iter_mut().enumerate() {
        *speed = Speed::linear_only(row_speed(&robot.pair_rate, p, step));
    }
}

/// Row `row` of the rates `rates` (rows of `step.len()`) times `step`: the row's speed `v`
/// (0 for a row beyond the table: nothing of it moves).
#[inline]
pub(crate) fn row_speed(rates: &[f64], row: usize, step: &[f64]) -> f64 {
    let dim = step.len();
    let r = rates.get(row * dim..(row + 1) * dim).unwrap_or(&[]);
    r.iter().zip(step).fold(0.0, |v, (r, d)| v + r * d)
}

/// The growth terms `b` of the motion whose global speeds are set (see [`set_speeds`]).
pub(crate) fn grow_speeds(robot: &Robot, work: &mut Work) {
    let dim = robot.active.len();
    let nl = robot.links.len();
    // `growth[k·dim + i] = |Δq_i| W_ki` (0 for the joints that do not move link k).
    let Work { step, growth, link_speed, pair_speed, .. } = work;
    growth.clear();
    growth.resize(nl * dim, 0.0);
    for (k, speed) in link_speed.iter_mut().enumerate().take(nl) {
        let rates = robot.link_rate.get(k * dim..(k + 1) * dim).unwrap_or(&[]);
        let chain = robot.link_chain.get(k).map_or(&[][..], Vec::as_slice);
        // From the link up to the root: the joints after each one are those already passed.
        let mut after = 0.0;
        for &i in chain.iter().rev() {
            let revolute = !matches!(robot.active[i].kind, JointKind::Prismatic(_));
            let (r, d) =
                (rates.get(i).copied().unwrap_or(0.0), step.get(i).copied().unwrap_or(0.0));
            growth[k * dim + i] = if revolute { d * after } else { 0.0 };
            after += r * d;
        }
        speed.b = growth[k * dim..(k + 1) * dim].iter().sum();
    }
    for (p, (&(la, lb), speed)) in robot.pairs.iter().zip(pair_speed.iter_mut()).enumerate() {
        let rates = robot.pair_rate.get(p * dim..(p + 1) * dim).unwrap_or(&[]);
        speed.b = 0.0;
        for (i, r) in rates.iter().enumerate() {
            if *r > 0.0 {
                speed.b += growth[la * dim + i] + growth[lb * dim + i];
            }
        }
    }
    work.grown = true;
}

/// Link `k`'s speed at the state placed: its motion's `v` and `b`, and `a` from the distances
/// of its bounding sphere to the planned joints' axes there (`work.local`'s row filled).
pub(crate) fn link_speed_here(world: &RobotWorld, work: &mut Work, k: usize) -> Speed {
    let robot = &*world.robot;
    let dim = robot.active.len();
    if work.local_stamp[k] != work.now {
        if work.axes_stamp != work.now {
            for (slot, (active, axis)) in
                work.axes.iter_mut().zip(robot.active.iter().zip(&robot.axes))
            {
                let x = &work.data.joint_in_world[active.joint];
                *slot = (x.translation, x.rotation * axis);
            }
            work.axes_stamp = work.now;
        }
        let (centre, radius) = (work.bound[k], robot.links[k].bound.1);
        let rates = robot.link_rate.get(k * dim..(k + 1) * dim).unwrap_or(&[]);
        let chain = robot.link_chain.get(k).map_or(&[][..], Vec::as_slice);
        let mut a = 0.0;
        for &i in chain {
            let (origin, axis) = &work.axes[i];
            // Prismatic joints: no axis (their points move at 1 m per m).
            let here = if axis.x == 0.0 && axis.y == 0.0 && axis.z == 0.0 {
                1.0
            } else {
                ((centre - origin).cross(axis).norm() + radius).min(rates[i])
            };
            let term = work.step[i] * here;
            work.local[k * dim + i] = term;
            a += term;
        }
        work.link_speed[k].a = a;
        work.local_stamp[k] = work.now;
    }
    work.link_speed[k]
}

/// Pair `p`'s speed at the state placed (see [`link_speed_here`]).
pub(crate) fn pair_speed_here(world: &RobotWorld, work: &mut Work, p: usize) -> Speed {
    let robot = &*world.robot;
    let dim = robot.active.len();
    let (la, lb) = robot.pairs[p];
    link_speed_here(world, work, la);
    link_speed_here(world, work, lb);
    let rates = robot.pair_rate.get(p * dim..(p + 1) * dim).unwrap_or(&[]);
    let mut a = 0.0;
    for (i, r) in rates.iter().enumerate() {
        if *r > 0.0 {
            a += work.local[la * dim + i] + work.local[lb * dim + i];
        }
    }
    Speed { a, ..work.pair_speed[p] }
}
