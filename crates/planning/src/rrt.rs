//! Rapidly-exploring random trees (lecture 12's sampling planners): RRT-Connect (Kuffner and
//! LaValle 2000) — a tree from the start and one from the goal, each extension of one followed
//! by a greedy connection of the other — seeded and deterministic, its path shortcut and
//! re-checked before it is returned.

use std::time::{Duration, Instant};

use linkwork_geometry::random::Rng;

use crate::kdtree::KdTree;
use crate::simplify::{Validated, checks_pieces, simplify_with};
use crate::space::{Problem, StateValidity, distance, path_length};

/// Options of a sampling planner.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOptions {
    /// The seed of the planner's random numbers: the same seed, the same path (bitwise), unless
    /// the time limit cuts a run short.
    pub seed: u64,
    /// The longest extension of a tree in one step, as a fraction of the bounds' diagonal
    /// (OMPL's default range is 0.2 of the space's extent).
    pub range: f64,
    /// The most samples drawn before giving up.
    pub max_samples: usize,
    /// Wall-clock time after which the planner gives up (checked every 64 samples); `None`:
    /// only `max_samples` limits it.
    pub time_limit: Option<Duration>,
    /// Shortcut the path found (every shortcut re-checked at the problem's resolution).
    pub simplify: bool,
    /// Return the explored graph (trees or roadmap) in [`Plan::graph`] and
    /// [`Plan::graph_states`], for pictures; off by default (then nothing is recorded or
    /// allocated).
    pub record_graph: bool,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            seed: 0,
            range: 0.2,
            max_samples: 1_000_000,
            time_limit: None,
            simplify: true,
            record_graph: false,
        }
    }
}

/// What a planner returns: a path, or why there is none — never a partial or invalid path.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Whether a path was found.
    pub solved: bool,
    /// The path from the start to the goal (states, each of the problem's dimension); empty
    /// when not solved. Every motion between consecutive states passed the problem's check.
    pub path: Vec<Vec<f64>>,
    /// The path's length (sum of Euclidean segment lengths; 0 when not solved).
    pub length: f64,
    /// The length before shortcutting.
    pub raw_length: f64,
    /// Samples drawn.
    pub samples: usize,
    /// States checked for validity (motions included).
    pub checks: u64,
    /// Why not solved: `"sample limit"` or `"time limit"`; empty when solved.
    pub reason: &'static str,
    /// With [`PlanOptions::record_graph`]: the explored graph's edges, as pairs of indices into
    /// [`graph_states`](Self::graph_states) (a tree's edges run parent → child; RRT-Connect's
    /// two trees are both in it, the start's first). Empty otherwise.
    pub graph: Vec<[usize; 2]>,
    /// With [`PlanOptions::record_graph`]: the explored graph's states (each of the problem's
    /// dimension). Empty otherwise.
    pub graph_states: Vec<Vec<f64>>,
}

impl Plan {
    /// No path, for `reason`.
    pub(crate) fn unsolved(reason: &'static str) -> Self {
        Plan {
            solved: false,
            path: Vec::new(),
            length: 0.0,
            raw_length: 0.0,
            samples: 0,
            checks: 0,
            reason,
            graph: Vec::new(),
            graph_states: Vec::new(),
        }
    }

    /// `path` made this plan's if it passes the problem's dense re-check (its length filled
    /// in, and the raw length too if unset); otherwise no path, and the reason says so.
    pub(crate) fn checked<V: StateValidity>(
        self,
        problem: &Problem<V>,
        path: Vec<Vec<f64>>,
    ) -> Self {
        self.checked_but(problem, path, &Validated::default())
    }

    /// [`checked`](Self::checked), but the motions in `validated` (checked whole already, at
    /// the problem's resolution) are not checked a second time.
    pub(crate) fn checked_but<V: StateValidity>(
        mut self,
        problem: &Problem<V>,
        mut path: Vec<Vec<f64>>,
        validated: &Validated,
    ) -> Self {
        path.dedup();
        if problem.path_valid_but(&path, |a, b| validated.contains(a, b)) {
            self.length = path_length(&path);
            if self.raw_length == 0.0 {
                self.raw_length = self.length;
            }
            self.path = path;
            self.solved = true;
            self.reason = "";
        } else {
            self.path.clear();
            self.solved = false;
            self.reason = "the path failed its re-check";
        }
        self
    }
}

/// One tree: its states in a kd-tree (index = node) and each node's parent.
struct Tree {
    nodes: KdTree,
    parent: Vec<u32>,
}

impl Tree {
    /// Appends this tree's states and parent → child edges to `plan`'s graph.
    fn record(&self, plan: &mut Plan) {
        let base = plan.graph_states.len();
        for i in 0..self.nodes.len() {
            plan.graph_states.push(self.nodes.point(i).to_vec());
            let p = self.parent[i];
            if p != u32::MAX {
                plan.graph.push([base + p as usize, base + i]);
            }
        }
    }

    fn new(root: &[f64]) -> Self {
        let mut nodes = KdTree::new(root.len());
        nodes.insert(root);
        Tree { nodes, parent: vec![u32::MAX] }
    }

    /// The states from the root to `node`.
    fn path_to(&self, node: usize) -> Vec<Vec<f64>> {
        path_to(&self.nodes, &self.parent, node)
    }
}

/// The states of a tree (`nodes`, each node's `parent`, `u32::MAX` at the root) from the root
/// to `node`.
pub(crate) fn path_to(nodes: &KdTree, parent: &[u32], node: usize) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    let mut n = node as u32;
    while let Some(&up) = parent.get(n as usize) {
        out.push(nodes.point(n as usize).to_vec());
        n = up;
    }
    out.reverse();
    out
}

enum Extension {
    /// The target itself was added (its index).
    Reached(usize),
    /// A state toward the target was added (its index).
    Advanced(usize),
    /// The motion toward the target is blocked.
    Trapped,
}

/// The planner's buffers.
struct Work<'p, V> {
    problem: &'p Problem<V>,
    range: f64,
    near: Vec<f64>,
    new: Vec<f64>,
    scratch: Vec<f64>,
    checks: u64,
}

impl<V: StateValidity> Work<'_, V> {
    /// Grows `tree` from its nearest node toward `target` by at most `range`.
    fn extend(&mut self, tree: &mut Tree, target: &[f64]) -> Extension {
        let Some((near, _)) = tree.nodes.nearest(target) else { return Extension::Trapped };
        self.near.copy_from_slice(tree.nodes.point(near));
        let d = distance(&self.near, target);
        let reached = d <= self.range;
        if reached {
            self.new.copy_from_slice(target);
        } else {
            let s = self.range / d;
            for ((n, a), b) in self.new.iter_mut().zip(&self.near).zip(target) {
                *n = a + s * (b - a);
            }
        }
        if !self.problem.motion_valid(&self.near, &self.new, &mut self.scratch, &mut self.checks) {
            return Extension::Trapped;
        }
        let index = tree.nodes.insert(&self.new);
        tree.parent.push(near as u32);
        if reached { Extension::Reached(index) } else { Extension::Advanced(index) }
    }

    /// Extends `tree` toward `target` until it reaches it or is blocked.
    fn connect(&mut self, tree: &mut Tree, target: &[f64]) -> Extension {
        loop {
            match self.extend(tree, target) {
                Extension::Advanced(_) => {}
                other => return other,
            }
        }
    }
}

/// Plans from the problem's start to its goal with RRT-Connect.
pub fn rrt_connect<V: StateValidity>(problem: &Problem<V>, options: &PlanOptions) -> Plan {
    let started = Instant::now();
    let dim = problem.dimension();
    let mut rng = Rng::seed_from_u64(options.seed);
    let range = (options.range.clamp(1e-9, 1.0)) * problem.bounds().diagonal();
    let mut work = Work {
        problem,
        range,
        near: vec![0.0; dim],
        new: vec![0.0; dim],
        scratch: vec![0.0; dim],
        checks: 0,
    };
    let mut plan = Plan::unsolved("sample limit");
    // The straight motion may already be free.
    if problem.motion_valid(problem.start(), problem.goal(), &mut work.scratch, &mut work.checks) {
        plan.path = vec![problem.start().to_vec(), problem.goal().to_vec()];
        return finish(problem, plan, work.checks, &mut rng, options);
    }
    let mut trees = [Tree::new(problem.start()), Tree::new(problem.goal())];
    let mut sample = vec![0.0; dim];
    let (lo, hi) = (problem.bounds().lo(), problem.bounds().hi());
    // `a` is the tree extended this round (0: the start's, 1: the goal's).
    let mut a = 0usize;
    while plan.samples < options.max_samples {
        if plan.samples % 64 == 63 && options.time_limit.is_some_and(|t| started.elapsed() >= t) {
            plan.reason = "time limit";
            break;
        }
        plan.samples += 1;
        for (s, (l, h)) in sample.iter_mut().zip(lo.iter().zip(hi)) {
            *s = rng.uniform_range(*l, *h);
        }
        let (first, second) = trees.split_at_mut(1);
        let (ta, tb) =
            if a == 0 { (&mut first[0], &mut second[0]) } else { (&mut second[0], &mut first[0]) };
        let added = match work.extend(ta, &sample) {
            Extension::Reached(i) | Extension::Advanced(i) => i,
            Extension::Trapped => {
                a = 1 - a;
                continue;
            }
        };
        let target = ta.nodes.point(added).to_vec();
        if let Extension::Reached(met) = work.connect(tb, &target) {
            let (from_a, from_b) = (ta.path_to(added), tb.path_to(met));
            // Root of the start tree first; the meeting state appears once.
            let (mut path, mut rest) = if a == 0 { (from_a, from_b) } else { (from_b, from_a) };
            rest.pop();
            path.extend(rest.into_iter().rev());
            plan.path = path;
            if options.record_graph {
                trees.iter().for_each(|t| t.record(&mut plan));
            }
            return finish(problem, plan, work.checks, &mut rng, options);
        }
        a = 1 - a;
    }
    plan.checks = work.checks;
    if options.record_graph {
        trees.iter().for_each(|t| t.record(&mut plan));
    }
    plan
}

/// Shortcuts a found path (when asked), re-checks it, and fills in the figures.
pub(crate) fn finish<V: StateValidity>(
    problem: &Problem<V>,
    mut plan: Plan,
    checks: u64,
    rng: &mut Rng,
    options: &PlanOptions,
) -> Plan {
    plan.checks = checks;
    plan.raw_length = path_length(&plan.path);
    let mut path = std::mem::take(&mut plan.path);
    if options.simplify {
        // Shortcut without checking the pieces of the segments cut when the world checks
        // whole motions; should the result fail the re-check, again from the path found with
        // them checked (see `simplify`).
        let pieces = checks_pieces(problem);
        let raw = if pieces { Vec::new() } else { path.clone() };
        let mut validated = Validated::default();
        path = simplify_with(problem, path, rng, &mut plan.checks, pieces, &mut validated);
        if !pieces {
            let mut plan = plan.checked_but(problem, path, &validated);
            if plan.solved {
                return plan;
            }
            let mut validated = Validated::default();
            path = simplify_with(problem, raw, rng, &mut plan.checks, true, &mut validated);
            return plan.checked_but(problem, path, &validated);
        }
        return plan.checked_but(problem, path, &validated);
    }
    // The dense re-check every returned path passes; a path that fails it is not returned.
    plan.checked(problem, path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::{AxisBox, BoxWorld, DEFAULT_RESOLUTION};

    /// A 10 × 10 world split by a wall at x = 5 with a gap of `gap` at y = 5.
    pub(crate) fn narrow_passage(gap: f64) -> Problem<BoxWorld> {
        let b = |lo: [f64; 2], hi: [f64; 2]| {
            AxisBox::new("obstacle", lo.to_vec(), hi.to_vec()).unwrap()
        };
        let world = BoxWorld::new(2)
            .with_obstacle("lower", b([4.9, 0.0], [5.1, 5.0]))
            .unwrap()
            .with_obstacle("upper", b([4.9, 5.0 + gap], [5.1, 10.0]))
            .unwrap();
        let bounds = b([0.0, 0.0], [10.0, 10.0]);
        Problem::new(bounds, world, vec![1.0, 5.0], vec![9.0, 5.0], DEFAULT_RESOLUTION).unwrap()
    }

    #[test]
    fn the_same_seed_gives_the_same_path_bitwise() {
        let p = narrow_passage(0.5);
        let options = PlanOptions { seed: 42, ..PlanOptions::default() };
        let (a, b) = (rrt_connect(&p, &options), rrt_connect(&p, &options));
        assert!(a.solved && p.path_valid(&a.path));
        assert_eq!(a, b);
        let c = rrt_connect(&p, &PlanOptions { seed: 43, ..options });
        assert!(c.solved && c.path != a.path);
        // Shortcutting shortens; the path passes the gap (x = 5 between y = 5 and 5.5).
        assert!(a.length <= a.raw_length && a.length >= 8.0, "{} {}", a.length, a.raw_length);
    }

    #[test]
    fn a_blocked_problem_is_not_solved_and_returns_no_path() {
        let p = narrow_passage(0.0);
        let plan = rrt_connect(&p, &PlanOptions { max_samples: 3000, ..PlanOptions::default() });
        assert!(!plan.solved && plan.path.is_empty() && plan.reason == "sample limit", "{plan:?}");
        assert_eq!(plan.samples, 3000);
        let plan = rrt_connect(
            &p,
            &PlanOptions { time_limit: Some(Duration::ZERO), ..PlanOptions::default() },
        );
        assert!(!plan.solved && plan.reason == "time limit" && plan.samples == 63, "{plan:?}");
    }
}
