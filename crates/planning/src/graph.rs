//! Graphs of states and the notes' heuristic search (lecture 10): A* from a start node to a goal
//! node, with the notes' smoothness term — `g = e(s, q) + w_f·c_f(s, q)`, `h = e(q, z) +
//! w_f·c_f*(q, z)` — where `e` is the Euclidean length and `c_f` the sum of the direction
//! changes (rad) along the route; Dijkstra is A* with `h = 0`.
//!
//! Without smoothness the search runs over nodes; with it, over directed edges (the cost of a
//! turn depends on the edge a route arrives by). `h` is the straight distance to the goal (and
//! `c_f* = 0`): it never over-estimates, so the route found is a least-cost one.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::space::distance;

/// An undirected graph whose nodes are states (each of `dim` coordinates) and whose edges
/// cost their Euclidean length (or more: a cost below the length would break A*'s guarantee,
/// and is raised to it).
#[derive(Debug, Clone, Default)]
pub struct Graph {
    dim: usize,
    states: Vec<f64>,
    adjacency: Vec<Vec<(u32, f64)>>,
}

/// A route found by [`Graph::astar`].
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    /// The nodes from the start to the goal.
    pub nodes: Vec<usize>,
    /// The sum of the edge costs.
    pub length: f64,
    /// The sum of the direction changes at the route's inner nodes (rad).
    pub turning: f64,
    /// `length + smoothness · turning`: what the search minimised.
    pub cost: f64,
    /// Search states taken off the open list.
    pub expanded: usize,
}

/// An entry of an A* open list (here, the C-space maps' and the roadmaps' searches): popped
/// least `f` first, ties to the larger `g` (deeper first), then the smaller key — a total
/// order, so every search is deterministic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Open {
    /// `g + h`.
    pub(crate) f: f64,
    /// The cost so far.
    pub(crate) g: f64,
    /// What is searched: a node, a directed edge, a cell.
    pub(crate) key: u32,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // A min-heap on f, ties to the larger g (deeper first), then the key, so the order is
        // total and the search deterministic.
        other.f.total_cmp(&self.f).then(self.g.total_cmp(&other.g)).then(other.key.cmp(&self.key))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The angle (rad, in [0, π]) between the directions `a → b` and `b → c`.
fn turn_angle(a: &[f64], b: &[f64], c: &[f64]) -> f64 {
    let (mut dot, mut n1, mut n2) = (0.0, 0.0, 0.0);
    for i in 0..a.len() {
        let (u, v) = (b[i] - a[i], c[i] - b[i]);
        dot += u * v;
        n1 += u * u;
        n2 += v * v;
    }
    if n1 == 0.0 || n2 == 0.0 {
        return 0.0;
    }
    (dot / (n1 * n2).sqrt()).clamp(-1.0, 1.0).acos()
}

impl Graph {
    /// An empty graph of states with `dim` coordinates.
    pub fn new(dim: usize) -> Self {
        Graph { dim, states: Vec::new(), adjacency: Vec::new() }
    }

    /// Adds a node at `state` (len `dim`) and returns its index.
    pub fn add_node(&mut self, state: &[f64]) -> usize {
        assert_eq!(state.len(), self.dim, "a node of this graph has {} coordinates", self.dim);
        self.states.extend_from_slice(state);
        self.adjacency.push(Vec::new());
        self.adjacency.len() - 1
    }

    /// Joins `a` and `b` by an edge of cost `cost` (raised to their distance if below it).
    pub fn add_edge(&mut self, a: usize, b: usize, cost: f64) {
        let cost = cost.max(distance(self.state(a), self.state(b)));
        self.adjacency[a].push((b as u32, cost));
        self.adjacency[b].push((a as u32, cost));
    }

    /// Joins `a` and `b` by an edge costing their distance.
    pub fn connect(&mut self, a: usize, b: usize) {
        self.add_edge(a, b, 0.0);
    }

    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.adjacency.len()
    }

    /// Whether there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.adjacency.is_empty()
    }

    /// The number of (undirected) edges.
    pub fn edge_count(&self) -> usize {
        self.adjacency.iter().map(Vec::len).sum::<usize>() / 2
    }

    /// Node `i`'s state.
    pub fn state(&self, i: usize) -> &[f64] {
        &self.states[i * self.dim..(i + 1) * self.dim]
    }

    /// Node `i`'s neighbours and the costs of the edges to them.
    pub fn neighbours(&self, i: usize) -> &[(u32, f64)] {
        &self.adjacency[i]
    }

    /// The least-cost route from `start` to `goal` by A* (`heuristic`: the straight distance
    /// to the goal; `false`: Dijkstra), with `smoothness` = the notes' `w_f` (cost per radian
    /// of direction change, ≥ 0). `None` when the goal is not reachable.
    pub fn astar(
        &self,
        start: usize,
        goal: usize,
        smoothness: f64,
        heuristic: bool,
    ) -> Option<Route> {
        let w = smoothness.max(0.0);
        let h = |n: usize| if heuristic { distance(self.state(n), self.state(goal)) } else { 0.0 };
        if start == goal {
            return Some(Route {
                nodes: vec![start],
                length: 0.0,
                turning: 0.0,
                cost: 0.0,
                expanded: 0,
            });
        }
        if w == 0.0 {
            return self.search_nodes(start, goal, &h);
        }
        self.search_edges(start, goal, w, &h)
    }

    fn search_nodes(&self, start: usize, goal: usize, h: &dyn Fn(usize) -> f64) -> Option<Route> {
        let n = self.len();
        let mut g = vec![f64::INFINITY; n];
        let mut parent = vec![u32::MAX; n];
        let mut closed = vec![false; n];
        let mut open = BinaryHeap::new();
        g[start] = 0.0;
        open.push(Open { f: h(start), g: 0.0, key: start as u32 });
        let mut expanded = 0;
        while let Some(Open { g: gq, key, .. }) = open.pop() {
            let q = key as usize;
            if closed[q] {
                continue;
            }
            closed[q] = true;
            expanded += 1;
            if q == goal {
                let mut nodes = vec![goal];
                while let Some(&last) = nodes.last() {
                    if parent[last] == u32::MAX {
                        break;
                    }
                    nodes.push(parent[last] as usize);
                }
                nodes.reverse();
                let turning = self.turning(&nodes);
                return Some(Route { nodes, length: gq, turning, cost: gq, expanded });
            }
            for &(r, c) in &self.adjacency[q] {
                let r = r as usize;
                let gr = gq + c;
                if !closed[r] && gr < g[r] {
                    g[r] = gr;
                    parent[r] = q as u32;
                    open.push(Open { f: gr + h(r), g: gr, key: r as u32 });
                }
            }
        }
        None
    }

    /// A* over directed edges: the state is the edge a route arrived by, so a turn can be
    /// charged.
    fn search_edges(
        &self,
        start: usize,
        goal: usize,
        w: f64,
        h: &dyn Fn(usize) -> f64,
    ) -> Option<Route> {
        // Directed edge e = offset[u] + k is the k-th neighbour of u.
        let mut offset = Vec::with_capacity(self.len() + 1);
        offset.push(0u32);
        for a in &self.adjacency {
            offset.push(offset[offset.len() - 1] + a.len() as u32);
        }
        let edges = offset[self.len()] as usize;
        let mut from = vec![0u32; edges];
        for u in 0..self.len() {
            for k in 0..self.adjacency[u].len() {
                from[offset[u] as usize + k] = u as u32;
            }
        }
        let to = |e: usize| self.adjacency[from[e] as usize][e - offset[from[e] as usize] as usize];
        let mut g = vec![f64::INFINITY; edges];
        let mut parent = vec![u32::MAX; edges];
        let mut closed = vec![false; edges];
        let mut open = BinaryHeap::new();
        for k in 0..self.adjacency[start].len() {
            let e = offset[start] as usize + k;
            let (v, c) = self.adjacency[start][k];
            g[e] = c;
            open.push(Open { f: c + h(v as usize), g: c, key: e as u32 });
        }
        let mut expanded = 0;
        while let Some(Open { g: ge, key, .. }) = open.pop() {
            let e = key as usize;
            if closed[e] {
                continue;
            }
            closed[e] = true;
            expanded += 1;
            let (u, v) = (from[e] as usize, to(e).0 as usize);
            if v == goal {
                let mut chain = vec![e];
                while let Some(&last) = chain.last() {
                    if parent[last] == u32::MAX {
                        break;
                    }
                    chain.push(parent[last] as usize);
                }
                chain.reverse();
                let mut nodes: Vec<usize> = chain.iter().map(|&e| from[e] as usize).collect();
                nodes.push(goal);
                let length = chain.iter().map(|&e| to(e).1).sum();
                let turning = self.turning(&nodes);
                return Some(Route { nodes, length, turning, cost: ge, expanded });
            }
            for k in 0..self.adjacency[v].len() {
                let next = offset[v] as usize + k;
                let (x, c) = self.adjacency[v][k];
                let gn =
                    ge + c + w * turn_angle(self.state(u), self.state(v), self.state(x as usize));
                if !closed[next] && gn < g[next] {
                    g[next] = gn;
                    parent[next] = e as u32;
                    open.push(Open { f: gn + h(x as usize), g: gn, key: next as u32 });
                }
            }
        }
        None
    }

    /// The sum of the direction changes along `nodes` (rad).
    pub fn turning(&self, nodes: &[usize]) -> f64 {
        nodes
            .windows(3)
            .map(|w| turn_angle(self.state(w[0]), self.state(w[1]), self.state(w[2])))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    /// A grid graph of `n × n` nodes 1 apart, 8-connected.
    fn grid(n: usize) -> Graph {
        let mut g = Graph::new(2);
        for y in 0..n {
            for x in 0..n {
                g.add_node(&[x as f64, y as f64]);
            }
        }
        for y in 0..n {
            for x in 0..n {
                let i = y * n + x;
                if x + 1 < n {
                    g.connect(i, i + 1)
                }
                if y + 1 < n {
                    g.connect(i, i + n)
                }
                if x + 1 < n && y + 1 < n {
                    g.connect(i, i + n + 1)
                }
                if x > 0 && y + 1 < n {
                    g.connect(i, i + n - 1)
                }
            }
        }
        g
    }

    #[test]
    fn astar_equals_dijkstra_and_expands_less() {
        let mut rng = Rng::seed_from_u64(2);
        let g = grid(30);
        for _ in 0..50 {
            let (s, z) = ((rng.next_u64() % 900) as usize, (rng.next_u64() % 900) as usize);
            let a = g.astar(s, z, 0.0, true).unwrap();
            let d = g.astar(s, z, 0.0, false).unwrap();
            assert!((a.length - d.length).abs() < 1e-9, "{} {}", a.length, d.length);
            assert!(a.expanded <= d.expanded);
            // The 8-connected grid's exact distance: diagonal moves then straight ones.
            let (p, q) = (g.state(s), g.state(z));
            let (dx, dy) = ((p[0] - q[0]).abs(), (p[1] - q[1]).abs());
            let exact = dx.max(dy) - dx.min(dy) + dx.min(dy) * 2f64.sqrt();
            assert!((a.length - exact).abs() < 1e-9);
        }
    }

    #[test]
    fn the_smoothness_term_trades_length_for_fewer_turns() {
        // From (0, 0) to (9, 4): the shortest routes zig-zag freely; with w_f the route makes
        // one turn only (diagonal then straight, or the reverse).
        let g = grid(10);
        let (s, z) = (0, 4 * 10 + 9);
        let plain = g.astar(s, z, 0.0, true).unwrap();
        let smooth = g.astar(s, z, 2.0, true).unwrap();
        let exact = 5.0 + 4.0 * 2f64.sqrt();
        assert!((plain.length - exact).abs() < 1e-9 && (smooth.length - exact).abs() < 1e-9);
        assert!((smooth.turning - core::f64::consts::FRAC_PI_4).abs() < 1e-9, "{}", smooth.turning);
        assert!(smooth.cost <= plain.length + 2.0 * plain.turning + 1e-9);
        // Edge search without smoothness equals the node search's optimum.
        let edges = g.search_edges(s, z, 0.0, &|n| distance(g.state(n), g.state(z))).unwrap();
        assert!((edges.length - plain.length).abs() < 1e-9);
        // Unreachable: a node with no edges.
        let mut lonely = g.clone();
        let island = lonely.add_node(&[20.0, 20.0]);
        assert!(lonely.astar(0, island, 0.0, true).is_none());
        assert!(lonely.astar(0, island, 1.0, true).is_none());
    }
}
