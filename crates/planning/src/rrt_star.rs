//! Single-tree rapidly-exploring random trees (lecture 12): RRT with goal bias (LaValle 1998)
//! and RRT* (Karaman and Frazzoli 2011), which chooses each new node's cheapest parent among
//! its neighbours within a shrinking radius and rewires those neighbours through it when that
//! is cheaper — its path converges to the optimum as samples grow. (RRT-Connect is
//! [`rrt_connect`](crate::rrt_connect).)
//!
//! RRT* is an anytime planner: after its first path it keeps improving for
//! [`RrtOptions::improve_samples`] more samples (within `max_samples` and the time limit).

use std::time::Instant;

use linkwork_geometry::random::Rng;

use crate::kdtree::KdTree;
use crate::rrt::{Plan, PlanOptions, finish};
use crate::space::{Problem, StateValidity, distance};

/// The options of [`rrt`] and [`rrt_star`], beside the [`PlanOptions`].
#[derive(Debug, Clone, PartialEq)]
pub struct RrtOptions {
    /// The probability of sampling the goal instead of a uniform state (OMPL's default 0.05).
    pub goal_bias: f64,
    /// RRT*'s near radius is `gamma_factor · γ* · (ln n / n)^(1/d)` (at most the range), with
    /// Karaman and Frazzoli's bound γ* = (2 (1 + 1/d))^(1/d) (μ / ζ_d)^(1/d) — μ the bounds'
    /// volume (an upper bound of the free space's), ζ_d the unit d-ball's; asymptotic
    /// optimality needs a factor above 1 (OMPL's rewire factor 1.1).
    pub gamma_factor: f64,
    /// RRT* only: the samples it keeps improving for after its first path (within
    /// `max_samples` and the time limit); `usize::MAX`: until `max_samples`.
    pub improve_samples: usize,
}

impl Default for RrtOptions {
    fn default() -> Self {
        RrtOptions { goal_bias: 0.05, gamma_factor: 1.1, improve_samples: 2000 }
    }
}

/// The volume of the unit ball in `d` dimensions.
fn unit_ball_volume(d: usize) -> f64 {
    // ζ_0 = 1, ζ_1 = 2, ζ_k = ζ_(k−2) · 2π / k.
    let (mut two_back, mut one_back) = (1.0, 2.0);
    if d == 0 {
        return two_back;
    }
    for k in 2..=d {
        let v = two_back * 2.0 * std::f64::consts::PI / k as f64;
        (two_back, one_back) = (one_back, v);
    }
    one_back
}

/// RRT*'s near radius constant γ = `factor` · γ* for `problem`'s bounds (see
/// [`RrtOptions::gamma_factor`]).
pub fn gamma<V: StateValidity>(problem: &Problem<V>, factor: f64) -> f64 {
    let b = problem.bounds();
    let d = problem.dimension() as f64;
    let volume: f64 = b.lo().iter().zip(b.hi()).map(|(l, h)| h - l).product();
    let inv = 1.0 / d;
    factor
        * (2.0 * (1.0 + inv)).powf(inv)
        * (volume / unit_ball_volume(problem.dimension())).powf(inv)
}

/// A tree: states in a kd-tree (index = node), parents, costs from the root, children.
struct Tree {
    nodes: KdTree,
    parent: Vec<u32>,
    cost: Vec<f64>,
    children: Vec<Vec<u32>>,
}

impl Tree {
    fn new(root: &[f64]) -> Self {
        let mut nodes = KdTree::new(root.len());
        nodes.insert(root);
        Tree { nodes, parent: vec![u32::MAX], cost: vec![0.0], children: vec![Vec::new()] }
    }

    fn add(&mut self, q: &[f64], parent: usize, cost: f64) -> usize {
        let i = self.nodes.insert(q);
        self.parent.push(parent as u32);
        self.cost.push(cost);
        self.children.push(Vec::new());
        self.children[parent].push(i as u32);
        i
    }

    fn path_to(&self, node: usize) -> Vec<Vec<f64>> {
        crate::rrt::path_to(&self.nodes, &self.parent, node)
    }

    fn record(&self, plan: &mut Plan) {
        for i in 0..self.nodes.len() {
            plan.graph_states.push(self.nodes.point(i).to_vec());
            if self.parent[i] != u32::MAX {
                plan.graph.push([self.parent[i] as usize, i]);
            }
        }
    }

    /// Makes `new` the parent of `node` at cost `cost`, and moves its descendants' costs by as
    /// much (an explicit stack: a deep tree cannot overflow the call stack).
    fn rewire(&mut self, node: usize, new: usize, cost: f64, stack: &mut Vec<u32>) {
        let old = self.parent[node] as usize;
        if let Some(k) = self.children[old].iter().position(|&c| c as usize == node) {
            self.children[old].swap_remove(k);
        }
        self.children[new].push(node as u32);
        self.parent[node] = new as u32;
        let delta = cost - self.cost[node];
        self.cost[node] = cost;
        stack.clear();
        stack.extend_from_slice(&self.children[node]);
        while let Some(c) = stack.pop() {
            self.cost[c as usize] += delta;
            stack.extend_from_slice(&self.children[c as usize]);
        }
    }
}

/// Draws the next target: the goal with probability `bias`, else uniform in the bounds.
fn target<V: StateValidity>(problem: &Problem<V>, rng: &mut Rng, bias: f64, out: &mut [f64]) {
    if rng.uniform() < bias {
        out.copy_from_slice(problem.goal());
        return;
    }
    let (lo, hi) = (problem.bounds().lo(), problem.bounds().hi());
    for (s, (l, h)) in out.iter_mut().zip(lo.iter().zip(hi)) {
        *s = rng.uniform_range(*l, *h);
    }
}

/// `from` moved toward `to` by at most `range`, into `out`.
fn steer(from: &[f64], to: &[f64], range: f64, out: &mut [f64]) {
    let d = distance(from, to);
    if d <= range {
        out.copy_from_slice(to);
        return;
    }
    let s = range / d;
    for ((o, a), b) in out.iter_mut().zip(from).zip(to) {
        *o = a + s * (b - a);
    }
}

/// Plans with RRT: one tree from the start, grown toward uniform samples (the goal with
/// probability `rrt.goal_bias`) by at most `options.range` × the diagonal; a new node within
/// the range of the goal is joined to it when that motion is valid. The path is shortcut (when
/// `options.simplify`) and re-checked.
pub fn rrt<V: StateValidity>(
    problem: &Problem<V>,
    options: &PlanOptions,
    rrt: &RrtOptions,
) -> Plan {
    let started = Instant::now();
    let dim = problem.dimension();
    let mut rng = Rng::seed_from_u64(options.seed);
    let range = options.range.clamp(1e-9, 1.0) * problem.bounds().diagonal();
    let (mut sample, mut new, mut scratch) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
    let mut plan = Plan::unsolved("sample limit");
    let mut checks = 0;
    let (start, goal) = (problem.start(), problem.goal());
    if problem.motion_valid(start, goal, &mut scratch, &mut checks) {
        plan.path = vec![start.to_vec(), goal.to_vec()];
        return finish(problem, plan, checks, &mut rng, options);
    }
    let mut tree = Tree::new(start);
    while plan.samples < options.max_samples {
        if plan.samples % 64 == 63 && options.time_limit.is_some_and(|t| started.elapsed() >= t) {
            plan.reason = "time limit";
            break;
        }
        plan.samples += 1;
        target(problem, &mut rng, rrt.goal_bias, &mut sample);
        let Some((near, _)) = tree.nodes.nearest(&sample) else { break };
        steer(tree.nodes.point(near), &sample, range, &mut new);
        if !problem.motion_valid(tree.nodes.point(near), &new, &mut scratch, &mut checks) {
            continue;
        }
        let cost = tree.cost[near] + distance(tree.nodes.point(near), &new);
        let added = tree.add(&new, near, cost);
        if distance(&new, goal) <= range
            && (new.as_slice() == goal
                || problem.motion_valid(&new, goal, &mut scratch, &mut checks))
        {
            let mut path = tree.path_to(added);
            path.push(goal.to_vec());
            plan.path = path;
            if options.record_graph {
                tree.record(&mut plan);
            }
            return finish(problem, plan, checks, &mut rng, options);
        }
    }
    plan.checks = checks;
    if options.record_graph {
        tree.record(&mut plan);
    }
    plan
}

/// Plans with RRT* (see the [module docs](self)): each new node (steered by at most the range
/// toward a sample, the goal with probability `rrt.goal_bias`) takes the cheapest valid parent
/// among the nodes within the near radius r = min(γ (ln n / n)^(1/d), range) (see
/// [`gamma`]), then every such neighbour reached more cheaply through it is rewired to it,
/// the cost change carried to its descendants. Nodes within the range of the goal with a valid
/// motion to it are the goal's candidates; `rrt.improve_samples` samples after the first one
/// (or at `options.max_samples`, or the time limit once a path was found) the
/// cheapest is returned, shortcut when `options.simplify` (`Plan::raw_length`: RRT*'s own
/// length) and re-checked. The same seed with more samples never gives a longer raw path.
pub fn rrt_star<V: StateValidity>(
    problem: &Problem<V>,
    options: &PlanOptions,
    rrt: &RrtOptions,
) -> Plan {
    let mut rng = Rng::seed_from_u64(options.seed);
    let mut plan = Plan::unsolved("sample limit");
    let (start, goal) = (problem.start(), problem.goal());
    let mut checks = 0;
    let mut scratch = vec![0.0; problem.dimension()];
    if problem.motion_valid(start, goal, &mut scratch, &mut checks) {
        plan.path = vec![start.to_vec(), goal.to_vec()];
        return finish(problem, plan, checks, &mut rng, options);
    }
    let star = grow_star(problem, options, rrt, &mut rng);
    let tree = &star.tree;
    plan.samples = star.samples;
    plan.checks = checks + star.checks;
    if options.record_graph {
        tree.record(&mut plan);
    }
    let cost = |m: u32| tree.cost[m as usize] + distance(tree.nodes.point(m as usize), goal);
    let best = star
        .goal_links
        .iter()
        .copied()
        .min_by(|&a, &b| cost(a).total_cmp(&cost(b)).then(a.cmp(&b)));
    let Some(best) = best else {
        if star.timed_out {
            plan.reason = "time limit";
        }
        return plan;
    };
    let mut path = tree.path_to(best as usize);
    path.push(goal.to_vec());
    plan.path = path;
    let checks = plan.checks;
    finish(problem, plan, checks, &mut rng, options)
}

/// RRT*'s tree after its samples, and its figures.
struct Star {
    tree: Tree,
    /// The nodes joined to the goal by a valid motion.
    goal_links: Vec<u32>,
    samples: usize,
    checks: u64,
    timed_out: bool,
    /// Nodes given a cheaper parent after they were added.
    #[cfg_attr(not(test), allow(dead_code))]
    rewires: usize,
}

/// Grows RRT*'s tree from the start for `options.max_samples` samples (or the time limit).
fn grow_star<V: StateValidity>(
    problem: &Problem<V>,
    options: &PlanOptions,
    rrt: &RrtOptions,
    rng: &mut Rng,
) -> Star {
    let started = Instant::now();
    let dim = problem.dimension();
    let range = options.range.clamp(1e-9, 1.0) * problem.bounds().diagonal();
    let gamma = gamma(problem, rrt.gamma_factor.max(0.0));
    let (mut sample, mut new, mut scratch) = (vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]);
    let (mut near, mut order, mut stack) = (Vec::new(), Vec::new(), Vec::new());
    let (mut checks, mut samples, mut rewires) = (0, 0, 0);
    let goal = problem.goal();
    let mut tree = Tree::new(problem.start());
    let mut goal_links: Vec<u32> = Vec::new();
    let mut timed_out = false;
    let mut until = options.max_samples;
    while samples < until {
        if samples % 64 == 63 && options.time_limit.is_some_and(|t| started.elapsed() >= t) {
            timed_out = true;
            break;
        }
        samples += 1;
        target(problem, rng, rrt.goal_bias, &mut sample);
        let Some((nearest, _)) = tree.nodes.nearest(&sample) else { break };
        steer(tree.nodes.point(nearest), &sample, range, &mut new);
        if !problem.motion_valid(tree.nodes.point(nearest), &new, &mut scratch, &mut checks) {
            continue;
        }
        let n = (tree.nodes.len() + 1) as f64;
        let radius = (gamma * (n.ln() / n).powf(1.0 / dim as f64)).min(range);
        tree.nodes.within(&new, radius, &mut near);
        // Choose the parent: the candidates by the cost through them, the first valid one
        // cheaper than through the nearest node (whose motion is known valid).
        let mut parent = nearest;
        let mut best = tree.cost[nearest] + distance(tree.nodes.point(nearest), &new);
        order.clear();
        for &m in &near {
            let c = tree.cost[m] + distance(tree.nodes.point(m), &new);
            if m != nearest && c < best {
                order.push((c, m));
            }
        }
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(c, m) in &order {
            if problem.motion_valid(tree.nodes.point(m), &new, &mut scratch, &mut checks) {
                (parent, best) = (m, c);
                break;
            }
        }
        let added = tree.add(&new, parent, best);
        // Rewire the neighbours reached more cheaply through the new node.
        for &m in &near {
            if m == parent {
                continue;
            }
            let c = best + distance(&new, tree.nodes.point(m));
            if c < tree.cost[m]
                && problem.motion_valid(&new, tree.nodes.point(m), &mut scratch, &mut checks)
            {
                tree.rewire(m, added, c, &mut stack);
                rewires += 1;
            }
        }
        if distance(&new, goal) <= range
            && (new.as_slice() == goal
                || problem.motion_valid(&new, goal, &mut scratch, &mut checks))
        {
            if goal_links.is_empty() {
                until = until.min(samples.saturating_add(rrt.improve_samples));
            }
            goal_links.push(added as u32);
        }
    }
    Star { tree, goal_links, samples, checks, timed_out, rewires }
}

#[cfg(test)]
mod tests;
