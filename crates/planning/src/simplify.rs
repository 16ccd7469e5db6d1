//! Path shortcutting that never returns an invalid path: every new segment is checked at the
//! problem's resolution before it replaces the stretch it shortcuts (the pieces of the segments
//! it cuts too, for a world checked state by state), and the result is re-checked — every
//! segment the shortcutting did not check whole itself, the pieces of cut segments above all
//! (OMPL's simplifier was seen returning a path through an obstacle).

use linkwork_geometry::random::Rng;

use crate::space::{Problem, StateValidity, distance};

/// The motions the shortcutting found valid whole (their ends, bitwise): a re-check of the
/// result need not check them a second time (the same check at the same resolution); the
/// pieces of cut segments it did not check are checked there.
#[derive(Debug, Default)]
pub(crate) struct Validated(Vec<(Vec<f64>, Vec<f64>)>);

impl Validated {
    /// Whether the motion from `a` to `b` was found valid.
    pub(crate) fn contains(&self, a: &[f64], b: &[f64]) -> bool {
        let same = |x: &[f64], y: &[f64]| {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits())
        };
        self.0.iter().any(|(x, y)| same(x, a) && same(y, b))
    }

    /// `problem`'s check of the motion from `a` to `b`, recorded when it is valid.
    fn motion_valid<V: StateValidity>(
        &mut self,
        problem: &Problem<V>,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        checks: &mut u64,
    ) -> bool {
        let valid = problem.motion_valid(a, b, scratch, checks);
        if valid {
            self.0.push((a.to_vec(), b.to_vec()));
        }
        valid
    }
}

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
/// straight motion (found by doubling, then bisection: `O(log n)` motions per vertex kept); then
/// random shortcuts between two points along it, kept when their motion is valid and shortens
/// the path by more than 0.3 % (until `10 + 2·vertices` in a row fail, at most
/// `100 + 20·vertices` tries and 1000);
/// then the vertex pass again; repeated states dropped. Counts the states checked in `checks`.
///
/// When the world checks whole motions ([`StateValidity::motion_valid_at`] answers, e.g. a
/// [`RobotWorld`](crate::robot::RobotWorld)'s certified check or a [`BoxWorld`](crate::BoxWorld)'s
/// exact one), the pieces of the segments a shortcut cuts lie on motions already found free
/// and are not checked again; the result is then re-checked here and, should it fail, the
/// shortcutting is redone from `path` checking the pieces too (a state-by-state check samples a
/// piece at its own grid, which may meet an obstacle corner the whole segment's grid stepped
/// over).
pub(crate) fn simplify<V: StateValidity>(
    problem: &Problem<V>,
    path: Vec<Vec<f64>>,
    rng: &mut Rng,
    checks: &mut u64,
) -> Vec<Vec<f64>> {
    let pieces = checks_pieces(problem);
    let mut validated = Validated::default();
    if pieces {
        return simplify_with(problem, path, rng, checks, true, &mut validated);
    }
    let out = simplify_with(problem, path.clone(), rng, checks, false, &mut validated);
    if problem.path_valid(&out) {
        return out;
    }
    simplify_with(problem, path, rng, checks, true, &mut validated)
}

/// Whether the pieces of cut segments need a check of their own: the world checks motions
/// state by state (its batched check declines even a motion of no length).
pub(crate) fn checks_pieces<V: StateValidity>(problem: &Problem<V>) -> bool {
    let q = problem.start();
    problem.validity().motion_valid_at(q, q, problem.step(), &mut 0).is_none()
}

/// [`simplify`] with the pieces of cut segments checked (`pieces`) or not, and no re-check; the
/// motions found valid into `validated`.
pub(crate) fn simplify_with<V: StateValidity>(
    problem: &Problem<V>,
    mut path: Vec<Vec<f64>>,
    rng: &mut Rng,
    checks: &mut u64,
    pieces: bool,
    validated: &mut Validated,
) -> Vec<Vec<f64>> {
    let dim = problem.dimension();
    let mut scratch = vec![0.0; dim];
    let (mut p1, mut p2) = (vec![0.0; dim], vec![0.0; dim]);
    path.dedup();
    path = reduce_vertices(problem, path, &mut scratch, checks, validated);
    let budget = (100 + 20 * path.len()).min(1000);
    let mut failures = 0;
    for _ in 0..budget {
        if path.len() < 3 || failures >= 10 + 2 * path.len() {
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
        // pieces of the two segments it cuts, kept, are checked too when the world checks
        // state by state (see `simplify`).
        let gain = (s2 - s1) - distance(&p1, &p2);
        // A shortcut that gains less than 0.3 % of the path costs no check (a whole motion's,
        // for what shortens the path by a few hundredths of a radian) and is not counted as
        // failed.
        if i1 == i2 || gain <= 3e-3 * total {
            continue;
        }
        if !validated.motion_valid(problem, &p1, &p2, &mut scratch, checks)
            || (pieces
                && (!validated.motion_valid(problem, &path[i1], &p1, &mut scratch, checks)
                    || !validated.motion_valid(problem, &p2, &path[i2 + 1], &mut scratch, checks)))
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
    reduce_vertices(problem, path, &mut scratch, checks, validated)
}

/// Each vertex joined to a far later vertex it reaches in a valid straight motion: the
/// farthest of `i + 2, i + 4, i + 8, …` (and the last) that it reaches, then bisection toward
/// the first of them it does not.
fn reduce_vertices<V: StateValidity>(
    problem: &Problem<V>,
    path: Vec<Vec<f64>>,
    scratch: &mut [f64],
    checks: &mut u64,
    validated: &mut Validated,
) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(path.len());
    let last = path.len().saturating_sub(1);
    let mut i = 0;
    while i < last {
        out.push(path[i].clone());
        // `good`: reached; `bad`: not reached (or past the end). The last vertex first.
        if i + 1 < last && validated.motion_valid(problem, &path[i], &path[last], scratch, checks) {
            out.push(path[last].clone());
            break;
        }
        let (mut good, mut bad) = (i + 1, last);
        let mut step = 2;
        while good + 1 < bad {
            let j = (i + step).min(bad - 1);
            if validated.motion_valid(problem, &path[i], &path[j], scratch, checks) {
                good = j;
                step *= 2;
            } else {
                bad = j;
                break;
            }
        }
        while bad - good > 1 {
            let j = good + (bad - good) / 2;
            if validated.motion_valid(problem, &path[i], &path[j], scratch, checks) {
                good = j;
            } else {
                bad = j;
            }
        }
        i = good;
    }
    if let Some(q) = path.last() {
        out.push(q.clone());
    }
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::AxisBox;

    /// Free outside the disk of radius `r` about the origin.
    struct Disk(f64);

    impl StateValidity for Disk {
        fn is_valid(&self, q: &[f64]) -> bool {
            q[0] * q[0] + q[1] * q[1] > self.0 * self.0
        }
    }

    fn problem(r: f64, path: &[Vec<f64>]) -> Problem<Disk> {
        let bounds = AxisBox::new("bounds", vec![-2.0, -2.0], vec![2.0, 2.0]).unwrap();
        let (start, goal) = (path[0].clone(), path[path.len() - 1].clone());
        Problem::new(bounds, Disk(r), start, goal, 0.001).unwrap()
    }

    #[test]
    fn vertex_reduction_is_proportionate_and_keeps_what_cannot_go() {
        // Half a regular 80-gon of radius 1 about a disk that every chord skipping a vertex
        // meets (its distance from the centre is cos(2π/80) < r < cos(π/80)): nothing goes.
        let n = 80.0;
        let arc: Vec<Vec<f64>> = (0..=40)
            .map(|i| {
                let a = std::f64::consts::TAU * f64::from(i) / n;
                vec![a.cos(), a.sin()]
            })
            .collect();
        let r = (std::f64::consts::PI / n).cos() - 1e-4;
        let p = problem(r, &arc);
        let mut scratch = vec![0.0; 2];
        let mut checks = 0;
        let out =
            reduce_vertices(&p, arc.clone(), &mut scratch, &mut checks, &mut Validated::default());
        assert_eq!(out, arc);
        // Refused motions to the last vertex (from vertices 0..=38) and to the next but one
        // (from 0..=37), 2 states each (the end, then the midpoint inside the disk). The
        // farthest-first search would refuse 39·40/2 motions.
        assert_eq!(checks, 2 * 39 + 2 * 38, "{checks} checks");
        // A free straight line of 65 vertices: one motion.
        let line: Vec<Vec<f64>> =
            (0..=64).map(|i| vec![-1.5, -1.5 + 3.0 * f64::from(i) / 64.0]).collect();
        let p = problem(0.5, &line);
        checks = 0;
        let out =
            reduce_vertices(&p, line.clone(), &mut scratch, &mut checks, &mut Validated::default());
        assert_eq!(out, vec![line[0].clone(), line[64].clone()]);
        assert!(p.path_valid(&out));
        // A hook around the disk: the first vertex reaches the middle ones, not the last.
        let hook =
            vec![vec![-1.0, 0.0], vec![-1.0, 1.0], vec![0.0, 1.0], vec![1.0, 1.0], vec![1.0, 0.0]];
        let p = problem(0.9, &hook);
        let out =
            reduce_vertices(&p, hook.clone(), &mut scratch, &mut checks, &mut Validated::default());
        assert!(p.path_valid(&out) && out.len() >= 3 && out.len() < hook.len(), "{out:?}");
    }
}
