//! Motion checks: the states of a straight motion at the problem's resolution, coarse to fine,
//! certified by the clearance radii of the states checked — one state at a time with the
//! scalar check, or [`LANES`] at a time with the batched sphere check after a broad phase over
//! the whole motion.

use super::RobotWorld;
use super::check::{Hit, Work, evaluate, set_speeds};
use super::lanes::Speeds;
use super::lanes::{Item, LANES, LaneModel};
use crate::space::StateValidity;

/// The motion from `a` to `b` as the dense check at `step` sees it: the states
/// `a + i/n (b − a)`, `n = ⌈|b − a| / step⌉`, are checked coarse to fine, and a checked state
/// certifies the states within its free radius. The sphere model checks [`LANES`] states at a
/// time ([`raked`]: both ends and the grid points between, spread evenly, then the gaps the
/// radii leave), the shapes model one at a time ([`bisected`]: `b`, `a`, then midpoints).
/// Stricter than the dense check in two cases: an `a` in collision is refused (unless only a
/// link that no planned joint moves touches: then every state does, and no problem with a valid
/// start has such a link in collision), and so is a
/// motion whose certificates leave a gap shorter than an eighth of a step between two checked
/// states (it grazes an obstacle) — every accepted motion is certified free as a whole.
pub(crate) fn motion(
    world: &RobotWorld,
    a: &[f64],
    b: &[f64],
    step: f64,
    checks: &mut u64,
) -> bool {
    let robot = &*world.robot;
    let dim = robot.active.len();
    if a.len() != dim || b.len() != dim {
        return false;
    }
    let length = crate::space::distance(a, b);
    let segments = (length / step).ceil();
    if !segments.is_finite() {
        return false;
    }
    if segments < 2.0 {
        // No state between the ends; `b` is left to the problem unless the batch takes it.
        if world.batched() {
            *checks += 1;
            return world.is_valid(b);
        }
        return true;
    }
    if segments > u32::MAX as f64 {
        return false;
    }
    let n = segments as u64;
    let mut work = world.work.borrow_mut();
    let work = &mut *work;
    let nf = n as f64;
    work.queue.clear();
    // `a` is taken as valid by the dense check; a shortcut may start between the checked
    // states of an earlier motion, in collision: refuse it rather than add it to a path.
    if let Some(lanes) = world.lanes.as_deref()
        && world.batched()
        && work.lanes.is_some()
    {
        // Both ends within the limits (so is the motion), and checked in the first batch.
        if !within_limits(world, a) || !within_limits(world, b) {
            return false;
        }
        // The speeds as the batch needs them; the scalar check's only if a state goes to it
        // (see `state_at`).
        work.step.clear();
        work.step.extend(a.iter().zip(b).map(|(x, y)| (y - x).abs()));
        work.grown = false;
        motion_items(world, work);
        work.queue.push([0.0, -1.0, 1.0, -1.0]);
        return raked(Segment { world, a, b, nf }, lanes, work, checks);
    }
    set_speeds(robot, work, a, b);
    // `b` first: the problem has just placed it.
    *checks += 1;
    let Ok(rb) = evaluate(world, work, b, true, 1.0) else { return false };
    if rb >= 1.0 {
        return true;
    }
    let Ok(ra) = evaluate(world, work, a, true, 1.0 - rb) else { return false };
    work.queue.push([0.0, ra, 1.0, rb]);
    bisected(Segment { world, a, b, nf }, work, checks)
}

/// The motion being checked: its world, its ends (len: the planned joints) and its number of
/// steps `n` (as f64).
#[derive(Clone, Copy)]
struct Segment<'m> {
    world: &'m RobotWorld,
    a: &'m [f64],
    b: &'m [f64],
    nf: f64,
}

/// The grid points of the motion (`n = nf` steps) not yet certified in the interval
/// `[t0, r0, t1, r1]` (its ends and their free radii): `Ok(Some(first, last))`, `Ok(None)` when
/// there are none, `Err(t)` for the one state between them to check when the certificates
/// leave a gap of more than an eighth of a step without a grid point; `Err(NaN)`: refuse the
/// motion (a shorter gap: it grazes an obstacle).
fn uncovered(&[t0, r0, t1, r1]: &[f64; 4], nf: f64) -> Result<Option<(u64, u64)>, f64> {
    let (lo, hi) = (t0 + r0, t1 - r1);
    if lo >= hi {
        return Ok(None);
    }
    // The grid points strictly inside (lo, hi) are not yet certified.
    let first = ((lo * nf).floor() as u64 + 1).max(1);
    let last = ((hi * nf).ceil() as u64).saturating_sub(1).min(nf as u64 - 1);
    // Every grid point is checked or certified; between them the motion is certified too,
    // down to an eighth of a step: a motion that grazes an obstacle closer than that is
    // refused (stricter than the dense check), so that any part of an accepted motion — a
    // shortcut's piece — passes the dense check as well.
    if first <= last {
        Ok(Some((first, last)))
    } else if (t1 - t0) * nf > 0.125 {
        Err((lo + hi) / 2.0)
    } else {
        Err(f64::NAN)
    }
}

/// The queue of [`motion`] one state at a time, the middle grid point of each interval first.
fn bisected(segment: Segment<'_>, work: &mut Work, checks: &mut u64) -> bool {
    let nf = segment.nf;
    let mut head = 0;
    while head < work.queue.len() {
        let interval = work.queue[head];
        head += 1;
        let t = match uncovered(&interval, nf) {
            Ok(None) => continue,
            Ok(Some((first, last))) => (first + (last - first) / 2) as f64 / nf,
            Err(t) if t.is_nan() => return false,
            Err(t) => t,
        };
        let [t0, r0, t1, r1] = interval;
        match state_at(segment, work, t, (t - t0).max(t1 - t), checks) {
            Err(_) => return false,
            Ok(r) => {
                work.queue.push([t0, r0, t, r]);
                work.queue.push([t, r, t1, r1]);
            }
        }
    }
    true
}

/// Checks the state at `t` of the motion with the scalar check (free radius at most `cap`).
fn state_at(
    Segment { world, a, b, .. }: Segment<'_>,
    work: &mut Work,
    t: f64,
    cap: f64,
    checks: &mut u64,
) -> Result<f64, Hit> {
    if !work.grown {
        set_speeds(&world.robot, work, a, b);
    }
    let mut state = std::mem::take(&mut work.state);
    for ((s, x), y) in state.iter_mut().zip(a).zip(b) {
        *s = x + t * (y - x);
    }
    *checks += 1;
    let result = evaluate(world, work, &state, true, cap);
    work.state = state;
    result
}

/// Whether every planned joint of `q` is within its limits (NaN is not).
fn within_limits(world: &RobotWorld, q: &[f64]) -> bool {
    world.robot.active.iter().zip(q).all(|(a, x)| a.lower <= *x && *x <= a.upper)
}

/// The items of a batched motion in `work.order` (built once: every link–obstacle item and
/// checked pair; the links no planned joint moves are left out: they are as at `a` in every
/// state), and the inverses of their clearance speeds along the motion in `work.inv` marked
/// not found (the batch finds those it needs; 0 for an item that does not move: its clearance
/// is the same all along). The first batch of [`raked`] keeps those that come near.
fn motion_items(world: &RobotWorld, work: &mut Work) {
    let robot = &*world.robot;
    let Work { order, inv, .. } = work;
    let nobs = world.scene.len() as u32;
    let nl = robot.links.len();
    let moving = |k: usize| robot.link_chain.get(k).is_some_and(|c| !c.is_empty());
    let count = (0..nl).filter(|&k| moving(k)).count() * nobs as usize;
    if order.len() != count + robot.pairs.len() {
        // The links farthest from the root first (they sweep the most), the pairs last.
        order.clear();
        for k in (0..nl).rev().filter(|&k| moving(k)) {
            let (link, speed) = (k as u32, k as u32);
            order.extend((0..nobs).map(|other| Item { link, other, pair: false, speed }));
        }
        for (p, &(x, y)) in robot.pairs.iter().enumerate() {
            let (link, other, speed) = (x as u32, y as u32, (nl + p) as u32);
            order.push(Item { link, other, pair: true, speed });
        }
    }
    inv.clear();
    inv.resize(nl + robot.pairs.len(), [f32::NAN; 2]);
}

/// The queue of [`motion`] [`LANES`] states at a time: the uncovered grid points of the
/// pending intervals spread evenly over each, checked together by the batched check (a state
/// it is unsure of, by the scalar one), each interval then split at its checked states.
fn raked(segment: Segment<'_>, lanes: &LaneModel, work: &mut Work, checks: &mut u64) -> bool {
    let Segment { a, b, nf, .. } = segment;
    let mut head = 0;
    let mut first = true;
    let mut ts = [0.0f64; LANES];
    let mut caps = [0.0f64; LANES];
    // The intervals of a batch: the interval, its first lane, its number of lanes.
    let mut parts: [([f64; 4], usize, usize); LANES] = [([0.0; 4], 0, 0); LANES];
    while head < work.queue.len() {
        let (mut count, mut nparts) = (0usize, 0usize);
        while head < work.queue.len() && count < LANES {
            let interval = work.queue[head];
            head += 1;
            let [t0, r0, t1, r1] = interval;
            let start = count;
            // `r0 < 0`: the start itself is not checked yet (the motion's `a`).
            let open = r0 < 0.0;
            // (Only the motion's first interval has unchecked ends, and it comes alone; an
            // interval whose ends would not fit waits for the next batch.)
            if count + usize::from(open) + usize::from(r1 < 0.0) > LANES {
                head -= 1;
                break;
            }
            if open {
                ts[count] = t0;
                count += 1;
            }
            // `r1 < 0`: nor the end (the motion's `b`), which takes the batch's last lane.
            let closing = r1 < 0.0;
            let room = LANES - usize::from(closing);
            match uncovered(&[t0, r0.max(0.0), t1, r1.max(0.0)], nf) {
                Ok(None) if !open && !closing => continue,
                Err(t) if t.is_nan() && !open && !closing => return false,
                Err(t) if !open && !closing => {
                    ts[count] = t;
                    count += 1;
                }
                Ok(Some((first, last))) if count < room => {
                    let grid = last - first + 1;
                    let m = grid.min((room - count) as u64).min(needed(&interval));
                    for j in 0..m {
                        ts[count] = (first + (2 * j + 1) * grid / (2 * m)) as f64 / nf;
                        count += 1;
                    }
                }
                // The ends alone: what lies between is decided with their radii.
                _ => {}
            }
            if closing {
                ts[count] = t1;
                count += 1;
            }
            // A state's radius need not reach past its neighbours.
            for j in start..count {
                let before = if j > start { ts[j - 1] } else { t0 };
                let after = if j + 1 < count { ts[j + 1] } else { t1 };
                caps[j] = (ts[j] - before).max(after - ts[j]);
            }
            parts[nparts] = (interval, start, count - start);
            nparts += 1;
        }
        if count == 0 {
            continue;
        }
        *checks += count as u64;

        let mut stop = true;
        let radius = loop {
            let Some(lane_work) = work.lanes.as_mut() else { return false };
            let ts = &ts[..count];
            // The first batch tests every item, the later ones those it kept.
            let items = if first { &work.order } else { &work.items };
            let robot = &segment.world.robot;
            let rates = [robot.link_rate.as_slice(), robot.pair_rate.as_slice()];
            let mut speeds = Speeds { inv: &mut work.inv, rates, step: &work.step };
            super::lanes::check(
                lanes,
                lane_work,
                items,
                &mut speeds,
                a,
                b,
                ts,
                &caps[..count],
                stop,
            );
            if lane_work.hit.is_some() {
                // The next motion tests this item first (a blocked extension of a tree tends to
                // meet the same obstacle again).
                let i = if first {
                    Some(lane_work.hit_item)
                } else {
                    let item = work.items.get(lane_work.hit_item);
                    work.order.iter().position(|o| Some(o) == item)
                };
                if let Some(i) = i.filter(|&i| i < work.order.len()) {
                    work.order[..=i].rotate_right(1);
                }
                return false;
            }
            let (lane_radius, unsure, aborted) =
                (lane_work.radius, lane_work.unsure, lane_work.aborted);
            if let Some(j) = aborted {
                // The state an item came within the error bound of: it most likely touches.
                *checks -= 1;
                if state_at(segment, work, ts[j], caps[j], checks).is_err() {
                    return false;
                }
                *checks += 1;
                stop = false;
                continue;
            }
            if first {
                // The first batch's caps cover the motion: the items apart within every cap
                // are apart all along it.
                let Work { order, items, lanes: lane_work, .. } = &mut *work;
                let far = lane_work.as_ref().map_or(&[][..], |l| l.far.as_slice());
                items.clear();
                let near = order.iter().zip(far).filter(|(_, far)| !**far);
                items.extend(near.map(|(item, _)| *item));
                first = false;
            }
            let mut radius = [0.0f64; LANES];
            for j in 0..count {
                radius[j] = f64::from(lane_radius[j]) * (1.0 - 1e-6);
                if unsure[j] {
                    // The scalar check decides (counted once: the batch's count has it).
                    *checks -= 1;
                    match state_at(segment, work, ts[j], caps[j], checks) {
                        Ok(r) => radius[j] = r,
                        Err(_) => return false,
                    }
                }
            }
            break radius;
        };
        for &([t0, r0, t1, r1], start, m) in &parts[..nparts] {
            let (mut tp, mut rp, from) =
                if r0 < 0.0 { (ts[start], radius[start], start + 1) } else { (t0, r0, start) };
            for j in from..start + m {
                work.queue.push([tp, rp, ts[j], radius[j]]);
                (tp, rp) = (ts[j], radius[j]);
            }
            if r1 >= 0.0 {
                work.queue.push([tp, rp, t1, r1]);
            }
        }
    }
    true
}

/// How many states the uncovered grid points of `interval` (`[t0, r0, t1, r1]`, both ends
/// checked) likely need: its gap over the diameter its ends' radii suggest (a clearance changes
/// little between neighbours, ×1.5: a state there tends to certify a little more than the
/// smaller of them) — `u64::MAX` when an end has no radius. Spreading the batch's lanes over
/// the gaps by need rather than filling them into the first one took 12 % fewer states and
/// 9 % fewer instructions on the Panda's plans (factors from 1.15 to 2 gave the same).
fn needed(&[t0, r0, t1, r1]: &[f64; 4]) -> u64 {
    if !(r0 > 0.0 && r1 > 0.0) {
        return u64::MAX;
    }
    let n = (((t1 - r1) - (t0 + r0)) / (3.0 * r0.min(r1))).ceil();
    if n.is_finite() && n >= 1.0 { n as u64 } else { u64::MAX }
}
