//! Probabilistic roadmaps (lecture 12, "Probabilistic Roadmaps" and "Strategies of Taking
//! Samples"): free milestones sampled in the space, joined by checked straight motions to their
//! nearest neighbours, searched with A* — built once, queried many times (the notes'
//! multi-query strategy).
//!
//! The notes' sampling strategies, all here:
//! - **uniform**: [`Sampler::Uniform`];
//! - **obstacle-aware** (a colliding sample shifted to free space): [`Sampler::Gaussian`] (Boor,
//!   Overmars and van der Stappen 1999: a pair of states a Gaussian distance apart, the free one
//!   kept when its partner collides) and [`Sampler::Bridge`] (Hsu et al. 2003: the midpoint of
//!   two colliding states close together, kept when it is free — it lands in narrow passages);
//! - **multi-level (coarse to fine)**: [`prm`] builds the roadmap in levels, each with twice
//!   the samples of the one before ([`PrmOptions::first_level`], then 2×, 4×, …), and
//!   queries it after each: an easy problem is answered on a coarse roadmap with few collision
//!   checks, a finer level is built only when the coarser one does not connect start and goal,
//!   and it keeps every milestone and edge of the coarser ones (each new milestone is joined to
//!   the PRM* number of nearest milestones, k = ⌈e(1 + 1/d)·ln n⌉, so the levels knit together);
//! - **lazy collision checks**: [`PrmOptions::lazy`] (Bohlin and Kavraki 2000): edges are not
//!   checked when they are added; A* finds a path on the roadmap, its unchecked edges are
//!   checked in order, an invalid one is removed from the roadmap (marked, never searched
//!   again) and A* runs again, until a path is entirely checked or none is left — or, after
//!   [`LAZY_ROUNDS`] searches, every edge still unchecked is checked (a wall crossed by
//!   thousands of edges would otherwise cost a search per few of them: 24 s per 7-D plan)
//!   and A* runs once more. Milestones are always checked (the samplers need their validity),
//!   so only edges are lazy.
//!
//! Every path returned goes through the dense re-check of [`Plan`] (after shortcutting, when
//! asked); the samplers and the roadmap are seeded: the same seed, the same path, bitwise.

mod sampler;

use std::collections::BinaryHeap;
use std::time::Instant;

use linkwork_geometry::random::Rng;

use crate::error::{Error, Result};
use crate::graph::Open;
use crate::kdtree::KdTree;
use crate::rrt::{Plan, PlanOptions, finish};
use crate::space::{Problem, StateValidity, distance};

pub use sampler::Sampler;

/// The searches a lazy query runs, each finding invalid edges on its route, before it checks
/// every edge left unchecked (as an eager roadmap would have) and searches once more.
pub const LAZY_ROUNDS: usize = 64;

/// The options of a roadmap, beside the [`PlanOptions`] (seed, limits, shortcutting).
#[derive(Debug, Clone, PartialEq)]
pub struct PrmOptions {
    /// How milestones are sampled.
    pub sampler: Sampler,
    /// Lazy collision checks: edges checked only when a path found on the roadmap uses them.
    pub lazy: bool,
    /// The states drawn for the first (coarsest) level of [`prm`]; every further level draws
    /// as many as all before (the roadmap doubles). `usize::MAX` (or at least `max_samples`):
    /// a single level, grown to the sample limit, queried once.
    pub first_level: usize,
    /// The share of candidates drawn uniformly instead of by `sampler` (0 to 1; the hybrid of
    /// Hsu et al.'s bridge test: the obstacle-aware samplers fill narrow passages and the
    /// surfaces, uniform ones the open space around the start and the goal). 0: only `sampler`.
    pub uniform_share: f64,
}

impl Default for PrmOptions {
    fn default() -> Self {
        PrmOptions { sampler: Sampler::Uniform, lazy: false, first_level: 256, uniform_share: 0.0 }
    }
}

/// What a roadmap has done: its size and the checks it spent (every figure cumulative over
/// its life: building and queries).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RoadmapStats {
    /// Milestones (free states) in the roadmap.
    pub milestones: usize,
    /// Edges added (checked or, lazily, not yet).
    pub edges: usize,
    /// Edges whose motion was checked (eagerly when added, lazily when a path used them).
    pub edges_checked: usize,
    /// Edges found invalid (not added eagerly; removed lazily).
    pub edges_invalid: usize,
    /// States drawn by the sampler (a Gaussian pair is two, a bridge two or three).
    pub samples: usize,
    /// Motions checked (edges, and the links of queries' starts and goals).
    pub motion_checks: u64,
    /// States checked for validity: samples, and states along motions.
    pub checks: u64,
}

/// Whether an edge's motion was checked, and what it gave.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Status {
    Unchecked,
    Valid,
    Invalid,
}

#[derive(Debug, Clone, Copy)]
struct Edge {
    a: u32,
    b: u32,
    length: f64,
    status: Status,
}

/// No node, no edge.
const NONE: u32 = u32::MAX;

/// A probabilistic roadmap of a space: milestones (free states) and the straight motions
/// between them. Built from a [`Problem`]'s bounds and validity, queried with problems of the
/// same bounds and validity and any start and goal.
#[derive(Debug, Clone)]
pub struct Roadmap {
    dim: usize,
    sampler: Sampler,
    uniform_share: f64,
    lazy: bool,
    rng: Rng,
    nodes: KdTree,
    /// Per milestone: (neighbour, edge index).
    adjacency: Vec<Vec<(u32, u32)>>,
    edges: Vec<Edge>,
    stats: RoadmapStats,
    /// Buffers: a sample and its partner, motion scratch, nearest neighbours.
    sample: Vec<f64>,
    partner: Vec<f64>,
    scratch: Vec<f64>,
    near: Vec<(usize, f64)>,
    search: Search,
}

/// A* buffers over the milestones and the query's start and goal (indices n and n + 1).
#[derive(Debug, Clone, Default)]
struct Search {
    g: Vec<f64>,
    parent: Vec<(u32, u32)>,
    closed: Vec<bool>,
    /// Per milestone: the edge to the query's goal, or NONE.
    goal_edge: Vec<u32>,
    open: BinaryHeap<Open>,
}

/// PRM*'s number of neighbours of a milestone among `n`, in `dim` dimensions:
/// k = ⌈e (1 + 1/d) ln n⌉ (Karaman and Frazzoli 2011), at least 1.
pub fn prm_star_k(n: usize, dim: usize) -> usize {
    if n < 2 {
        return 1;
    }
    let k = (std::f64::consts::E * (1.0 + 1.0 / dim.max(1) as f64) * (n as f64).ln()).ceil();
    (k as usize).max(1)
}

impl Roadmap {
    /// An empty roadmap of `problem`'s space, sampled by `options.sampler` from `seed`.
    pub fn new<V: StateValidity>(problem: &Problem<V>, options: &PrmOptions, seed: u64) -> Self {
        let dim = problem.dimension();
        Roadmap {
            dim,
            sampler: options.sampler,
            uniform_share: options.uniform_share,
            lazy: options.lazy,
            rng: Rng::seed_from_u64(seed),
            nodes: KdTree::new(dim),
            adjacency: Vec::new(),
            edges: Vec::new(),
            stats: RoadmapStats::default(),
            sample: vec![0.0; dim],
            partner: vec![0.0; dim],
            scratch: vec![0.0; dim],
            near: Vec::new(),
            search: Search::default(),
        }
    }

    /// The number of milestones.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether there are no milestones.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Milestone `i`'s state (len = the space's dimension), in the order they were added.
    ///
    /// # Panics
    /// For `i ≥ len()` (an index the caller did not get from this roadmap).
    pub fn milestone(&self, i: usize) -> &[f64] {
        self.nodes.point(i)
    }

    /// The figures so far.
    pub fn stats(&self) -> RoadmapStats {
        self.stats
    }

    /// The edges not known to be invalid, as milestone index pairs (lazily: unchecked ones
    /// too), in the order they were added.
    pub fn edges(&self) -> impl Iterator<Item = [usize; 2]> + '_ {
        self.edges
            .iter()
            .filter(|e| e.status != Status::Invalid)
            .map(|e| [e.a as usize, e.b as usize])
    }

    /// Grows the roadmap until `samples` states have been drawn over its life (at most
    /// `max_samples`), stopping at `deadline` (checked every 64 draws). Each new milestone is
    /// joined to its PRM* k nearest milestones (checked, unless lazy). Returns `""` when it
    /// drew `samples`, else `"sample limit"` (`max_samples` reached first), `"time limit"`, or
    /// `"dimension mismatch"` for a problem of another dimension.
    pub fn grow<V: StateValidity>(
        &mut self,
        problem: &Problem<V>,
        samples: usize,
        max_samples: usize,
        deadline: Option<Instant>,
    ) -> &'static str {
        if problem.dimension() != self.dim {
            return "dimension mismatch";
        }
        let mut draws = 0usize;
        while self.stats.samples < samples {
            if self.stats.samples >= max_samples {
                return "sample limit";
            }
            if draws % 64 == 63 && deadline.is_some_and(|d| Instant::now() >= d) {
                return "time limit";
            }
            draws += 1;
            // No random number is drawn for the choice when there is none to make: a pure
            // sampler's roadmap does not depend on the option.
            let sampler = if self.uniform_share > 0.0 && self.rng.uniform() < self.uniform_share {
                Sampler::Uniform
            } else {
                self.sampler
            };
            let (found, drawn, checked) =
                sampler.draw(problem, &mut self.rng, &mut self.sample, &mut self.partner);
            self.stats.samples += drawn;
            self.stats.checks += checked;
            if found {
                self.add_milestone(problem);
            }
        }
        ""
    }

    /// Adds `self.sample` as a milestone and joins it to its k nearest milestones.
    fn add_milestone<V: StateValidity>(&mut self, problem: &Problem<V>) {
        let n = self.nodes.len();
        let k = prm_star_k(n + 1, self.dim);
        let mut near = std::mem::take(&mut self.near);
        self.nodes.k_nearest(&self.sample, k, &mut near);
        let index = self.nodes.insert(&self.sample) as u32;
        self.adjacency.push(Vec::new());
        for &(m, d2) in &near {
            let status = if self.lazy {
                Status::Unchecked
            } else {
                self.stats.edges_checked += 1;
                if self.motion(problem, m, index as usize) {
                    Status::Valid
                } else {
                    self.stats.edges_invalid += 1;
                    continue;
                }
            };
            let e = self.edges.len() as u32;
            self.edges.push(Edge { a: m as u32, b: index, length: d2.sqrt(), status });
            self.adjacency[m].push((index, e));
            self.adjacency[index as usize].push((m as u32, e));
            self.stats.edges += 1;
        }
        self.near = near;
        self.stats.milestones = self.nodes.len();
    }

    /// Whether the motion from milestone `a` to `b` is valid (counted).
    fn motion<V: StateValidity>(&mut self, problem: &Problem<V>, a: usize, b: usize) -> bool {
        self.stats.motion_checks += 1;
        let (pa, pb) = (self.nodes.point(a), self.nodes.point(b));
        problem.motion_valid(pa, pb, &mut self.scratch, &mut self.stats.checks)
    }

    /// A path from `problem`'s start to its goal over the roadmap: the start and the goal are
    /// joined to their PRM* k nearest milestones (or to each other, when that motion is free),
    /// A* finds the shortest route (lazily: until every edge on it checked valid), and the
    /// path is shortcut (when `options.simplify`, from `options.seed`) and re-checked. The
    /// roadmap is not changed by a query, except that lazily checked edges keep their result.
    /// `Plan::checks` counts this query's checks only, `Plan::samples` the roadmap's.
    ///
    /// # Errors
    /// [`Error::Dimension`] for a problem of another dimension than the roadmap's.
    pub fn query<V: StateValidity>(
        &mut self,
        problem: &Problem<V>,
        options: &PlanOptions,
    ) -> Result<Plan> {
        if problem.dimension() != self.dim {
            return Err(Error::Dimension {
                what: "the problem of a roadmap query".into(),
                expected: self.dim,
                found: problem.dimension(),
            });
        }
        let before = self.stats.checks;
        let found = self.route(problem);
        let mut plan = Plan::unsolved("the roadmap does not connect the start and the goal");
        plan.samples = self.stats.samples;
        if options.record_graph {
            plan.graph_states = (0..self.len()).map(|i| self.milestone(i).to_vec()).collect();
            plan.graph = self.edges().collect();
        }
        let Some(path) = found else {
            plan.checks = self.stats.checks - before;
            return Ok(plan);
        };
        plan.path = path;
        let mut rng = Rng::seed_from_u64(options.seed ^ 0x5052_4d5f_5348_4f52);
        Ok(finish(problem, plan, self.stats.checks - before, &mut rng, options))
    }

    /// The route's states from the start to the goal, or `None`.
    fn route<V: StateValidity>(&mut self, problem: &Problem<V>) -> Option<Vec<Vec<f64>>> {
        let (start, goal) = (problem.start(), problem.goal());
        self.stats.motion_checks += 1;
        if problem.motion_valid(start, goal, &mut self.scratch, &mut self.stats.checks) {
            return Some(vec![start.to_vec(), goal.to_vec()]);
        }
        let n = self.len();
        if n == 0 {
            return None;
        }
        // The links of the start and the goal: edges appended after the roadmap's, dropped at
        // the end of the query. A link's `a` is the milestone.
        let base = self.edges.len();
        let k = prm_star_k(n + 1, self.dim);
        let (mut start_links, mut goal_links) = (Vec::new(), Vec::new());
        for (q, links) in [(start, &mut start_links), (goal, &mut goal_links)] {
            let mut near = std::mem::take(&mut self.near);
            self.nodes.k_nearest(q, k, &mut near);
            for &(m, d2) in &near {
                let status = if self.lazy {
                    Status::Unchecked
                } else {
                    self.stats.motion_checks += 1;
                    let p = self.nodes.point(m);
                    // From the endpoint (valid) to the milestone.
                    if !problem.motion_valid(q, p, &mut self.scratch, &mut self.stats.checks) {
                        continue;
                    }
                    Status::Valid
                };
                links.push((m as u32, self.edges.len() as u32));
                self.edges.push(Edge { a: m as u32, b: NONE, length: d2.sqrt(), status });
            }
            self.near = near;
        }
        let mut search = std::mem::take(&mut self.search);
        search.goal_edge.clear();
        search.goal_edge.resize(n, NONE);
        for &(m, e) in &goal_links {
            search.goal_edge[m as usize] = e;
        }
        let mut rounds = 0;
        let found = loop {
            rounds += 1;
            if rounds == LAZY_ROUNDS {
                self.check_all(problem, base, start_links.len(), start, goal);
            }
            let Some(route) = self.astar(&mut search, &start_links, goal) else { break None };
            // The route's unchecked edges (lazily), all of them: each invalid one is removed, and
            // A* runs again (checking all at once needs fewer searches than stopping at the
            // first invalid edge).
            let mut all_valid = true;
            for &(_, e) in &route {
                let from_start = (e as usize) < base + start_links.len();
                if !self.check_edge(problem, e as usize, from_start, start, goal) {
                    all_valid = false;
                }
            }
            if all_valid {
                let mut path = vec![start.to_vec()];
                for &(m, _) in &route {
                    if m != NONE {
                        path.push(self.nodes.point(m as usize).to_vec());
                    }
                }
                path.push(goal.to_vec());
                break Some(path);
            }
        };
        self.search = search;
        self.edges.truncate(base);
        found
    }

    /// Checks every edge not checked yet (the links from `base` on, the first `start_links`
    /// of them from the start, the others from the goal): lazy PRM's way out when searches
    /// keep finding invalid edges (a wall crossed by many of them), bounding a query's work
    /// by the eager roadmap's.
    fn check_all<V: StateValidity>(
        &mut self,
        problem: &Problem<V>,
        base: usize,
        start_links: usize,
        start: &[f64],
        goal: &[f64],
    ) {
        for e in 0..self.edges.len() {
            self.check_edge(problem, e, e < base + start_links, start, goal);
        }
    }

    /// Checks edge `e` if it is not checked yet and records the result; whether it is not
    /// invalid. A link (`b == NONE`) runs from the start (`from_start`) or the goal to its
    /// milestone.
    fn check_edge<V: StateValidity>(
        &mut self,
        problem: &Problem<V>,
        e: usize,
        from_start: bool,
        start: &[f64],
        goal: &[f64],
    ) -> bool {
        let edge = self.edges[e];
        if edge.status != Status::Unchecked {
            return edge.status != Status::Invalid;
        }
        self.stats.motion_checks += 1;
        self.stats.edges_checked += 1;
        let pa = self.nodes.point(edge.a as usize);
        let valid = if edge.b == NONE {
            let from = if from_start { start } else { goal };
            problem.motion_valid(from, pa, &mut self.scratch, &mut self.stats.checks)
        } else {
            let pb = self.nodes.point(edge.b as usize);
            problem.motion_valid(pa, pb, &mut self.scratch, &mut self.stats.checks)
        };
        self.edges[e].status = if valid { Status::Valid } else { Status::Invalid };
        self.stats.edges_invalid += usize::from(!valid);
        valid
    }

    /// A* from the start (node n) to the goal (node n + 1) over the edges not known invalid:
    /// the route as (node, edge into it) from the start's first milestone, the goal's link
    /// last (node NONE). `None` when none.
    fn astar(
        &self,
        s: &mut Search,
        start_links: &[(u32, u32)],
        goal: &[f64],
    ) -> Option<Vec<(u32, u32)>> {
        let n = self.len();
        let goal_node = n as u32 + 1;
        s.g.clear();
        s.g.resize(n + 2, f64::INFINITY);
        s.parent.clear();
        s.parent.resize(n + 2, (NONE, NONE));
        s.closed.clear();
        s.closed.resize(n + 2, false);
        s.open.clear();
        let h = |m: u32| {
            if m == goal_node { 0.0 } else { distance(self.nodes.point(m as usize), goal) }
        };
        let relax = |s: &mut Search, from: u32, to: u32, e: u32, g: f64| {
            let edge = &self.edges[e as usize];
            if edge.status == Status::Invalid || s.closed[to as usize] {
                return;
            }
            let gt = g + edge.length;
            if gt < s.g[to as usize] {
                s.g[to as usize] = gt;
                s.parent[to as usize] = (from, e);
                s.open.push(Open { f: gt + h(to), g: 0.0, key: to });
            }
        };
        for &(m, e) in start_links {
            relax(s, n as u32, m, e, 0.0);
        }
        while let Some(Open { key: node, .. }) = s.open.pop() {
            let v = node as usize;
            if s.closed[v] {
                continue;
            }
            s.closed[v] = true;
            if node == goal_node {
                let mut route = Vec::new();
                let mut at = node;
                while at != n as u32 {
                    let (p, e) = s.parent[at as usize];
                    route.push((if at == goal_node { NONE } else { at }, e));
                    at = p;
                }
                route.reverse();
                return Some(route);
            }
            let g = s.g[v];
            for &(m, e) in &self.adjacency[v] {
                relax(s, node, m, e, g);
            }
            let ge = s.goal_edge[v];
            if ge != NONE {
                relax(s, node, goal_node, ge, g);
            }
        }
        None
    }
}

/// Plans with a probabilistic roadmap built level by level (see the [module docs](self)):
/// milestones from `prm.sampler`, edges checked eagerly or lazily (`prm.lazy`), the roadmap
/// queried after each level until it connects the start and the goal, at most
/// `options.max_samples` states drawn and `options.time_limit` spent. `options.range` is not
/// used (PRM* edges are as long as the k nearest are far).
pub fn prm<V: StateValidity>(
    problem: &Problem<V>,
    options: &PlanOptions,
    prm: &PrmOptions,
) -> Plan {
    let started = Instant::now();
    let deadline = options.time_limit.map(|t| started + t);
    let mut roadmap = Roadmap::new(problem, prm, options.seed);
    let mut level = prm.first_level.max(1);
    loop {
        let reason = roadmap.grow(problem, level, options.max_samples, deadline);
        let plan = match roadmap.query(problem, options) {
            Ok(plan) => plan,
            Err(_) => return Plan::unsolved("dimension mismatch"),
        };
        let connected = plan.solved || !plan.reason.starts_with("the roadmap does not connect");
        if connected {
            // Solved, or a path that failed its re-check (returned without it).
            let mut plan = plan;
            plan.checks = roadmap.stats().checks;
            return plan;
        }
        if !reason.is_empty() {
            let mut plan = plan;
            plan.checks = roadmap.stats().checks;
            plan.reason = reason;
            return plan;
        }
        if deadline.is_some_and(|d| Instant::now() >= d) {
            let mut plan = Plan::unsolved("time limit");
            plan.samples = roadmap.stats().samples;
            plan.checks = roadmap.stats().checks;
            return plan;
        }
        level = level.saturating_mul(2);
    }
}

/// [`prm`] with lazy collision checks (`prm.lazy` set).
pub fn lazy_prm<V: StateValidity>(
    problem: &Problem<V>,
    options: &PlanOptions,
    prm_options: &PrmOptions,
) -> Plan {
    prm(problem, options, &PrmOptions { lazy: true, ..prm_options.clone() })
}

#[cfg(test)]
mod tests;
