//! Path shortcutting that never returns an invalid path: every new segment (the shortcut and
//! the two pieces of the segments it cuts) is checked at the problem's resolution before it
//! replaces the stretch it shortcuts, and the caller re-checks the whole result (OMPL's simplifier was seen returning a path through an obstacle).

use linkwork_geometry::random::Rng;

use crate::space::{Problem, StateValidity, distance};

/// The point at arclength `s` along `path` (with cumulative lengths `at`): the segment index
/// and the point.
fn point_at(path: &[Vec<f64>], at: &[f64], s: f64, out: &mut [f64]) -> usize {
    let i = at.partition_point(|&x| x <= s).saturating_sub(1).min(path.len() - 2);
    let len = at[i + 1] - at[i];
    let t = if len > 0.0 { ((s - at[i]) / len).clamp(0.0, 1.0) } else { 0.0 };
    for ((o, a), b) in out.iter_mut().zip(&path[i]).zip(&path[i + 1]) {
        *o = a + t * (b - a);
    }
    i
}

fn cumulative(path: &[Vec<f64>]) -> Vec<f64> {
    let mut at = Vec::with_capacity(path.len());
    let mut s = 0.0;
    at.push(0.0);
    for w in path.windows(2) {
        s += distance(&w[0], &w[1]);
        at.push(s);
    }
    at
}

/// `path` shortened: each vertex joined to the farthest later one it reaches in a valid
/// straight motion; then random shortcuts between two points along it, kept when their motion
/// is valid and shortens the path (until 50 in a row fail, at most 1000 tries); then the vertex
/// pass again; repeated states dropped. Counts the states checked in `checks`.
pub(crate) fn simplify<V: StateValidity>(
    problem: &Problem<V>,
    mut path: Vec<Vec<f64>>,
    rng: &mut Rng,
    checks: &mut u64,
) -> Vec<Vec<f64>> {
    let dim = problem.dimension();
    let mut scratch = vec![0.0; dim];
    let (mut p1, mut p2) = (vec![0.0; dim], vec![0.0; dim]);
    path.dedup();
    path = reduce_vertices(problem, path, &mut scratch, checks);
    let mut failures = 0;
    for _ in 0..1000 {
        if path.len() < 3 || failures >= 50 {
            break;
        }
        let at = cumulative(&path);
        let total = at[at.len() - 1];
        let (mut s1, mut s2) = (rng.uniform_range(0.0, total), rng.uniform_range(0.0, total));
        if s1 > s2 {
            std::mem::swap(&mut s1, &mut s2);
        }
        let i1 = point_at(&path, &at, s1, &mut p1);
        let i2 = point_at(&path, &at, s2, &mut p2);
        // Only a shortcut across a vertex that makes the path shorter is worth a check. The
        // pieces of the two segments it cuts, kept, are checked too: a state-by-state check
        // samples a piece at its own grid, which may meet an obstacle corner the whole
        // segment's grid stepped over (the re-check of the result would then refuse it).
        let gain = (s2 - s1) - distance(&p1, &p2);
        if i1 == i2
            || gain <= 1e-9 * total
            || !problem.motion_valid(&p1, &p2, &mut scratch, checks)
            || !problem.motion_valid(&path[i1], &p1, &mut scratch, checks)
            || !problem.motion_valid(&p2, &path[i2 + 1], &mut scratch, checks)
        {
            failures += 1;
            continue;
        }
        failures = 0;
        let mut next = Vec::with_capacity(path.len() + 2);
        next.extend_from_slice(&path[..=i1]);
        next.push(p1.clone());
        next.push(p2.clone());
        next.extend_from_slice(&path[i2 + 1..]);
        next.dedup();
        path = next;
    }
    reduce_vertices(problem, path, &mut scratch, checks)
}

/// Each vertex joined to the farthest later vertex it reaches in a valid straight motion.
fn reduce_vertices<V: StateValidity>(
    problem: &Problem<V>,
    path: Vec<Vec<f64>>,
    scratch: &mut [f64],
    checks: &mut u64,
) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(path.len());
    let mut i = 0;
    while i + 1 < path.len() {
        out.push(path[i].clone());
        let mut j = path.len() - 1;
        while j > i + 1 && !problem.motion_valid(&path[i], &path[j], scratch, checks) {
            j -= 1;
        }
        i = j;
    }
    if let Some(last) = path.last() {
        out.push(last.clone());
    }
    out.dedup();
    out
}
