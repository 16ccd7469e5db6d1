//! A kd-tree for the nearest-neighbour queries of sampling planners: points are inserted one at
//! a time (a tree grows as it samples), queried for the nearest one, the `k` nearest or those
//! within a radius. Insertion follows the splitting planes down to a leaf (no rebalancing:
//! random samples arrive in random order, so the expected depth is logarithmic); every walk is
//! iterative, so even a degenerate tree cannot overflow the stack.

/// No child.
const NONE: u32 = u32::MAX;

#[derive(Debug, Clone, Copy)]
struct Node {
    left: u32,
    right: u32,
}

/// Points of dimension `dim` (flat, point `i` at `i·dim..(i+1)·dim`), indexed by insertion
/// order, and the tree over them. Queries reuse an internal stack: after the first few, they
/// allocate nothing.
#[derive(Debug, Clone)]
pub struct KdTree {
    dim: usize,
    points: Vec<f64>,
    nodes: Vec<Node>,
    /// The search's pending nodes: (node, depth, squared distance to its region).
    stack: Vec<(u32, u32, f64)>,
    /// Per pending node, the offsets (per axis) from the query to its region: `dim` each.
    offsets: Vec<f64>,
}

fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

impl KdTree {
    /// An empty tree of points with `dim` coordinates (≥ 1).
    pub fn new(dim: usize) -> Self {
        KdTree {
            dim: dim.max(1),
            points: Vec::new(),
            nodes: Vec::new(),
            stack: Vec::new(),
            offsets: Vec::new(),
        }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Point `i` (in insertion order).
    pub fn point(&self, i: usize) -> &[f64] {
        &self.points[i * self.dim..(i + 1) * self.dim]
    }

    /// Inserts `p` (len `dim`) and returns its index.
    pub fn insert(&mut self, p: &[f64]) -> usize {
        assert_eq!(p.len(), self.dim, "a point of the kd-tree has {} coordinates", self.dim);
        let index = self.nodes.len();
        self.points.extend_from_slice(p);
        self.nodes.push(Node { left: NONE, right: NONE });
        if index == 0 {
            return 0;
        }
        let mut node = 0usize;
        let mut axis = 0usize;
        loop {
            let split = self.points[node * self.dim + axis];
            let child = if p[axis] < split {
                &mut self.nodes[node].left
            } else {
                &mut self.nodes[node].right
            };
            if *child == NONE {
                *child = index as u32;
                return index;
            }
            node = *child as usize;
            axis = (axis + 1) % self.dim;
        }
    }

    /// The nearest point to `q` and its squared distance, `None` when empty; ties go to the
    /// earliest inserted.
    pub fn nearest(&mut self, q: &[f64]) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        self.search(q, |i, d2| {
            if best.is_none_or(|(b, bd)| d2 < bd || (d2 == bd && i < b)) {
                best = Some((i, d2));
            }
            best.map_or(f64::INFINITY, |(_, bd)| bd)
        });
        best
    }

    /// The indices of the points within distance `radius` of `q` (boundary included), in
    /// increasing index order, into `out` (cleared first).
    pub fn within(&mut self, q: &[f64], radius: f64, out: &mut Vec<usize>) {
        out.clear();
        let r2 = radius * radius;
        self.search(q, |i, d2| {
            if d2 <= r2 {
                out.push(i);
            }
            r2
        });
        out.sort_unstable();
    }

    /// The `k` nearest points to `q` as `(index, squared distance)`, nearest first (ties by
    /// index), into `out` (cleared first).
    pub fn k_nearest(&mut self, q: &[f64], k: usize, out: &mut Vec<(usize, f64)>) {
        out.clear();
        if k == 0 {
            return;
        }
        self.search(q, |i, d2| {
            let worse = |a: &(usize, f64), b: &(usize, f64)| a.1 > b.1 || (a.1 == b.1 && a.0 > b.0);
            if out.len() < k || worse(&out[out.len() - 1], &(i, d2)) {
                let at = out.partition_point(|e| !worse(e, &(i, d2)));
                out.insert(at, (i, d2));
                out.truncate(k);
            }
            if out.len() < k { f64::INFINITY } else { out[out.len() - 1].1 }
        });
    }

    /// Visits every point that may be within the bound `visit` returns (a squared distance,
    /// updated as points are visited), pruning subtrees farther than it.
    fn search(&mut self, q: &[f64], mut visit: impl FnMut(usize, f64) -> f64) {
        assert_eq!(q.len(), self.dim, "a query of the kd-tree has {} coordinates", self.dim);
        if self.nodes.is_empty() {
            return;
        }
        let dim = self.dim;
        let mut bound = f64::INFINITY;
        let mut stack = std::mem::take(&mut self.stack);
        let mut offsets = std::mem::take(&mut self.offsets);
        stack.clear();
        offsets.clear();
        // (node, its depth — its splitting axis is depth mod dim —, the squared distance from
        // q to the node's region), and the region's offsets from q per axis (Arya and Mount's
        // incremental distance: crossing a split replaces one axis' offset).
        stack.push((0, 0, 0.0));
        offsets.resize(dim, 0.0);
        while let Some((node, depth, region)) = stack.pop() {
            let base = offsets.len() - dim;
            if region > bound {
                offsets.truncate(base);
                continue;
            }
            let i = node as usize;
            let p = &self.points[i * dim..(i + 1) * dim];
            bound = visit(i, squared_distance(p, q));
            let axis = depth as usize % dim;
            let diff = q[axis] - p[axis];
            let (near, far) = if diff < 0.0 {
                (self.nodes[i].left, self.nodes[i].right)
            } else {
                (self.nodes[i].right, self.nodes[i].left)
            };
            // Children reuse this entry's offsets; the far side's differ along the axis. It is
            // pushed first, so the near side is searched first.
            let old = offsets[base + axis];
            let far_region = region - old * old + diff * diff;
            let mut pushed = 0;
            if far != NONE && far_region <= bound {
                stack.push((far, depth + 1, far_region));
                pushed += 1;
            }
            if near != NONE {
                stack.push((near, depth + 1, region));
                pushed += 1;
            }
            // Lay out the offsets of what was pushed (far then near) in place of this entry's.
            match pushed {
                0 => offsets.truncate(base),
                1 if near != NONE => {}
                1 => offsets[base + axis] = diff,
                _ => {
                    offsets.extend_from_within(base..base + dim);
                    offsets[base + axis] = diff;
                }
            }
        }
        self.offsets = offsets;
        self.stack = stack;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    #[test]
    fn queries_equal_brute_force_on_random_points() {
        let mut rng = Rng::seed_from_u64(5);
        for dim in [1, 2, 3, 7] {
            let mut tree = KdTree::new(dim);
            let mut points = Vec::new();
            for _ in 0..600 {
                let p: Vec<f64> = (0..dim).map(|_| rng.uniform_range(-1.0, 1.0)).collect();
                assert_eq!(tree.insert(&p), points.len());
                points.push(p);
            }
            let (mut within, mut knn) = (Vec::new(), Vec::new());
            let mut counted = 0;
            for _ in 0..200 {
                let q: Vec<f64> = (0..dim).map(|_| rng.uniform_range(-1.2, 1.2)).collect();
                let d2: Vec<f64> = points.iter().map(|p| squared_distance(p, &q)).collect();
                let best = (0..d2.len()).min_by(|&a, &b| d2[a].total_cmp(&d2[b])).unwrap();
                assert_eq!(tree.nearest(&q), Some((best, d2[best])), "dim {dim}");
                // A ball that holds a few percent of the points in every dimension.
                let r = 0.4 * (dim as f64).sqrt();
                tree.within(&q, r, &mut within);
                let brute: Vec<usize> = (0..d2.len()).filter(|&i| d2[i] <= r * r).collect();
                assert_eq!(within, brute, "dim {dim}");
                counted += brute.len();
                tree.k_nearest(&q, 5, &mut knn);
                let mut order: Vec<usize> = (0..d2.len()).collect();
                order.sort_by(|&a, &b| d2[a].total_cmp(&d2[b]).then(a.cmp(&b)));
                let expected: Vec<(usize, f64)> = order[..5].iter().map(|&i| (i, d2[i])).collect();
                assert_eq!(knn, expected, "dim {dim}");
            }
            // The radius queries found points (the comparison is not of empty sets).
            assert!(counted > 100, "dim {dim}: {counted}");
        }
    }

    #[test]
    fn a_degenerate_chain_of_sorted_points_does_not_overflow_the_stack() {
        let mut tree = KdTree::new(1);
        // 30 000 deep: a recursive walk would need some 3 MB of stack (a test thread has 2).
        for i in 0..30_000 {
            tree.insert(&[f64::from(i)]);
        }
        let (i, d2) = tree.nearest(&[29_999.4]).unwrap();
        assert_eq!(i, 29_999);
        assert!((d2 - 0.16).abs() < 1e-9, "{d2}");
        assert!(KdTree::new(3).nearest(&[0.0, 0.0, 0.0]).is_none());
    }
}
