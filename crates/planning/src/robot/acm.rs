//! Which link pairs are checked against each other (MoveIt's allowed-collision matrix): all
//! pairs, less those on one rigid body, those adjacent in the link tree (a link without
//! geometry passes its children on to its parent), those disabled by name, and — when asked —
//! those that collide in none or in all of a number of random configurations.

use std::collections::BTreeMap;
use std::sync::Arc;

use linkwork_geometry::random::Rng;

use super::{RobotOptions, RobotWorld, check, unknown};
use crate::error::Result;

/// How the link pairs were filtered.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct AcmReport {
    /// Pairs of links with collision geometry.
    pub pairs: usize,
    /// Skipped: both links on one rigid body (their distance never changes).
    pub rigid: usize,
    /// Skipped: parent and child in the link tree.
    pub adjacent: usize,
    /// Skipped: disabled by name.
    pub by_name: usize,
    /// Skipped: touching in one of the allowed states.
    pub default_state: usize,
    /// Random configurations sampled (0: no sampling).
    pub samples: usize,
    /// Skipped: in collision in none of the samples.
    pub never: usize,
    /// Skipped: in collision in every sample.
    pub always: usize,
    /// Checked.
    pub checked: usize,
}

/// Fills the world's pairs and their rates.
pub(super) fn build(world: &mut RobotWorld, options: &RobotOptions) -> Result<()> {
    let Some(robot) = Arc::get_mut(&mut world.robot) else { return Ok(()) };
    let description = robot.model.description();
    let names: Vec<String> = description.links.iter().map(|l| l.name.clone()).collect();
    let parent: BTreeMap<&str, &str> =
        description.joints.iter().map(|j| (j.child.as_str(), j.parent.as_str())).collect();
    let index: BTreeMap<&str, usize> =
        robot.links.iter().enumerate().map(|(i, l)| (l.name.as_str(), i)).collect();
    // The nearest ancestor with geometry of each link with geometry.
    let geometric_parent: Vec<Option<usize>> = robot
        .links
        .iter()
        .map(|l| {
            let mut at = l.name.as_str();
            while let Some(p) = parent.get(at) {
                if let Some(&i) = index.get(p) {
                    return Some(i);
                }
                at = p;
            }
            None
        })
        .collect();
    let mut disabled = Vec::new();
    for (a, b) in &options.disabled_pairs {
        for n in [a, b] {
            if !names.contains(n) {
                return Err(unknown("link", n, names.iter().cloned()));
            }
        }
        disabled.push((a.as_str(), b.as_str()));
    }
    let mut report = AcmReport::default();
    let mut pairs = Vec::new();
    let n = robot.links.len();
    for a in 0..n {
        for b in a + 1..n {
            report.pairs += 1;
            let (la, lb) = (&robot.links[a], &robot.links[b]);
            if la.body == lb.body {
                report.rigid += 1;
            } else if geometric_parent[a] == Some(b) || geometric_parent[b] == Some(a) {
                report.adjacent += 1;
            } else if disabled
                .iter()
                .any(|&(x, y)| (x == la.name && y == lb.name) || (x == lb.name && y == la.name))
            {
                report.by_name += 1;
            } else if options.self_collision {
                pairs.push((a, b));
            }
        }
    }
    robot.pairs = pairs;
    super::speed::rates(robot);
    world.work = std::cell::RefCell::new(check::Work::new(&world.robot, world.lanes.as_deref()));
    for (k, q) in options.allowed_states.iter().enumerate() {
        world.check_state(q).map_err(|e| crate::Error::Invalid {
            what: format!("allowed state {k}"),
            reason: e.to_string(),
        })?;
        let mut work = world.work.borrow_mut();
        if check::place(world, &mut work, q).is_err() {
            continue;
        }
        let pairs = world.robot.pairs.clone();
        let keep: Vec<_> = pairs
            .into_iter()
            .filter(|&(a, b)| check::pair_distance(world, &mut work, a, b, false) > 0.0)
            .collect();
        report.default_state += world.robot.pairs.len() - keep.len();
        drop(work);
        if let Some(robot) = Arc::get_mut(&mut world.robot) {
            robot.pairs = keep;
            super::speed::rates(robot);
        }
        world.work =
            std::cell::RefCell::new(check::Work::new(&world.robot, world.lanes.as_deref()));
    }
    if options.acm_samples > 0 && !world.robot.pairs.is_empty() {
        sample(world, options.acm_samples, options.acm_seed, &mut report)?;
    }
    report.checked = world.robot.pairs.len();
    if let Some(robot) = Arc::get_mut(&mut world.robot) {
        robot.acm = report;
    }
    Ok(())
}

/// Drops the pairs in collision in none or all of `samples` random configurations.
fn sample(world: &mut RobotWorld, samples: usize, seed: u64, report: &mut AcmReport) -> Result<()> {
    let bounds = world.bounds()?;
    let mut rng = Rng::seed_from_u64(seed);
    let pairs = world.robot.pairs.clone();
    let mut hits = vec![0usize; pairs.len()];
    let mut q = vec![0.0; world.dimension()];
    {
        let mut work = world.work.borrow_mut();
        for _ in 0..samples {
            for (x, (lo, hi)) in q.iter_mut().zip(bounds.lo().iter().zip(bounds.hi())) {
                *x = rng.uniform_range(*lo, *hi);
            }
            if check::place(world, &mut work, &q).is_err() {
                continue;
            }
            for (p, &(a, b)) in pairs.iter().enumerate() {
                if check::pair_distance(world, &mut work, a, b, false) <= 0.0 {
                    hits[p] += 1;
                }
            }
        }
    }
    let mut keep = Vec::new();
    for (pair, h) in pairs.iter().zip(&hits) {
        if *h == 0 {
            report.never += 1;
        } else if *h == samples {
            report.always += 1;
        } else {
            keep.push(*pair);
        }
    }
    report.samples = samples;
    if let Some(robot) = Arc::get_mut(&mut world.robot) {
        robot.pairs = keep;
        super::speed::rates(robot);
    }
    world.work = std::cell::RefCell::new(check::Work::new(&world.robot, world.lanes.as_deref()));
    Ok(())
}
