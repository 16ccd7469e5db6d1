//! A kd-tree for the nearest-neighbour queries of sampling planners: points are inserted one at
//! a time (a tree grows as it samples), queried for the nearest one, the `k` nearest or those
//! within a radius. Points live in buckets of up to [`BUCKET`], their coordinates contiguous; a
//! full bucket splits at the median of its widest axis (so the tree stays balanced whatever the
//! insertion order), each bucket keeps the box of its points, and a query scans whole buckets
//! (the nearest one's with its best distance in a register). Against a tree of one point per
//! node (this module before) it made RRT-Connect on the narrow passage 1.6–2.3× faster; kiddo 5
//! (whose dimension is a compile-time constant, where a planner's is a run-time one, and which
//! panics on the 33rd copy of a point) is still 1.02–1.3× faster on the planners' pattern; the
//! `kdtree` crate, whose dimension is a run-time value as here, is 2.3–3.3× slower (`cargo
//! xtask bench-compare kdtree`, see docs/benchmarks.md). Every walk is iterative.

/// The most points of a leaf before it splits (a leaf of points equal on every axis grows on).
pub const BUCKET: usize = 32;

/// A leaf (`axis == LEAF`: `a` is its bucket) or a split at `split` along `axis` (`a`: the
/// points below it, `b`: the rest).
#[derive(Debug, Clone, Copy)]
struct Node {
    axis: u32,
    split: f64,
    a: u32,
    b: u32,
}

const LEAF: u32 = u32::MAX;

/// A pending step of a search (a depth-first walk, as recursion would take it).
#[derive(Debug, Clone, Copy)]
enum Step {
    /// Then the far side `node` of a split along `axis`, the query `offset` from it, its region
    /// at `region`, unless the bound has come below that.
    Far { node: u32, region: f64, axis: u32, offset: f64 },
    /// Then put back `axis`' offset as it was before a far side.
    Restore { axis: u32, offset: f64 },
}

/// Points of dimension `dim` (flat, point `i` at `i·dim..(i+1)·dim`), indexed by insertion
/// order, and the tree over them. Queries reuse an internal stack: after the first few, they
/// allocate nothing.
#[derive(Debug, Clone)]
pub struct KdTree {
    dim: usize,
    points: Vec<f64>,
    /// The root first.
    nodes: Vec<Node>,
    /// Each leaf's points: indices (increasing) and their coordinates, contiguous (`dim` each).
    buckets: Vec<(Vec<u32>, Vec<f64>)>,
    /// Each leaf's box of its points (`dim` lows, then `dim` highs): a query skips a leaf
    /// whose box is beyond its bound even where the leaf's region is not.
    boxes: Vec<f64>,
    /// The search's pending steps.
    stack: Vec<Step>,
    /// The offsets (per axis) from the query to the region of the node being searched.
    offsets: Vec<f64>,
    /// A splitting leaf's coordinates along its axis.
    scratch: Vec<f64>,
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
            buckets: Vec::new(),
            boxes: Vec::new(),
            stack: Vec::new(),
            offsets: Vec::new(),
            scratch: Vec::new(),
        }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.points.len() / self.dim
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Point `i` (in insertion order).
    pub fn point(&self, i: usize) -> &[f64] {
        &self.points[i * self.dim..(i + 1) * self.dim]
    }

    /// Inserts `p` (len `dim`) and returns its index.
    pub fn insert(&mut self, p: &[f64]) -> usize {
        assert_eq!(p.len(), self.dim, "a point of the kd-tree has {} coordinates", self.dim);
        let index = self.len();
        self.points.extend_from_slice(p);
        if self.nodes.is_empty() {
            let mut coords = Vec::with_capacity((BUCKET + 1) * self.dim);
            coords.extend_from_slice(p);
            let mut items = Vec::with_capacity(BUCKET + 1);
            items.push(index as u32);
            self.buckets.push((items, coords));
            self.boxes.extend_from_slice(p);
            self.boxes.extend_from_slice(p);
            self.nodes.push(Node { axis: LEAF, split: 0.0, a: 0, b: 0 });
            return index;
        }
        let mut node = 0usize;
        while self.nodes[node].axis != LEAF {
            let n = self.nodes[node];
            node = if p[n.axis as usize] < n.split { n.a } else { n.b } as usize;
        }
        let bucket = self.nodes[node].a as usize;
        let (items, coords) = &mut self.buckets[bucket];
        items.push(index as u32);
        coords.extend_from_slice(p);
        let (lo, hi) =
            self.boxes[2 * bucket * self.dim..2 * (bucket + 1) * self.dim].split_at_mut(self.dim);
        for ((l, h), x) in lo.iter_mut().zip(hi.iter_mut()).zip(p) {
            *l = l.min(*x);
            *h = h.max(*x);
        }
        // A bucket past its size holds copies of one point (it could not split): only a point
        // that differs from them can split it now.
        if items.len() == BUCKET + 1 || (items.len() > BUCKET + 1 && coords[..self.dim] != *p) {
            self.split(node);
        }
        index
    }

    /// Splits leaf `node` at the median of its points' widest axis, when they differ at all.
    fn split(&mut self, node: usize) {
        let dim = self.dim;
        let bucket = self.nodes[node].a as usize;
        let (items, coords) = &mut self.buckets[bucket];
        let mut widest = (0usize, 0.0f64);
        for axis in 0..dim {
            let (lo, hi) = coords
                .iter()
                .skip(axis)
                .step_by(dim)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| (l.min(x), h.max(x)));
            if hi - lo > widest.1 {
                widest = (axis, hi - lo);
            }
        }
        // Equal on every axis (or NaN): the leaf grows on.
        if widest.1 <= 0.0 {
            return;
        }
        let axis = widest.0;
        let scratch = &mut self.scratch;
        scratch.clear();
        scratch.extend(coords.iter().skip(axis).step_by(dim));
        // The median, or the first value above the lowest when that many equal it: both sides
        // get points.
        let middle = scratch.len() / 2;
        let lowest = scratch.iter().copied().fold(f64::INFINITY, f64::min);
        let mut split = *scratch.select_nth_unstable_by(middle, f64::total_cmp).1;
        if split <= lowest {
            split = scratch.iter().copied().filter(|&x| x > lowest).fold(f64::INFINITY, f64::min);
        }
        // The points at or above the split move to a new leaf; the others close up in place,
        // both in increasing index order.
        let mut high = (Vec::with_capacity(BUCKET + 1), Vec::with_capacity((BUCKET + 1) * dim));
        let mut kept = 0;
        for k in 0..items.len() {
            if coords[k * dim + axis] < split {
                items[kept] = items[k];
                coords.copy_within(k * dim..(k + 1) * dim, kept * dim);
                kept += 1;
            } else {
                high.0.push(items[k]);
                high.1.extend_from_slice(&coords[k * dim..(k + 1) * dim]);
            }
        }
        items.truncate(kept);
        coords.truncate(kept * dim);
        let kept_box = bounding_box(coords, dim);
        self.boxes[2 * bucket * dim..2 * (bucket + 1) * dim].copy_from_slice(&kept_box);
        self.boxes.extend(bounding_box(&high.1, dim));
        self.buckets.push(high);
        let (left, right) = (self.nodes.len() as u32, self.nodes.len() as u32 + 1);
        self.nodes.push(Node { axis: LEAF, split: 0.0, a: bucket as u32, b: 0 });
        self.nodes.push(Node { axis: LEAF, split: 0.0, a: self.buckets.len() as u32 - 1, b: 0 });
        self.nodes[node] = Node { axis: axis as u32, split, a: left, b: right };
    }

    /// The nearest point to `q` and its squared distance, `None` when empty; ties go to the
    /// earliest inserted.
    pub fn nearest(&mut self, q: &[f64]) -> Option<(usize, f64)> {
        assert_eq!(q.len(), self.dim, "a query of the kd-tree has {} coordinates", self.dim);
        match self.dim {
            1 => self.nearest_in::<1>(q),
            2 => self.nearest_in::<2>(q),
            3 => self.nearest_in::<3>(q),
            4 => self.nearest_in::<4>(q),
            6 => self.nearest_in::<6>(q),
            7 => self.nearest_in::<7>(q),
            _ => self.nearest_in::<0>(q),
        }
    }

    /// [`nearest`](Self::nearest) in `D` dimensions (0: any): a bucket's nearest point found
    /// with the best distance in a register, then merged (a bucket's points are in index order:
    /// its first nearest is its earliest).
    fn nearest_in<const D: usize>(&mut self, q: &[f64]) -> Option<(usize, f64)> {
        let dim = if D == 0 { self.dim } else { D };
        let mut best = (usize::MAX, f64::INFINITY);
        self.search_in::<D>(q, |items, coords, _| {
            let (mut near, mut at) = (f64::INFINITY, usize::MAX);
            for (k, p) in coords.chunks_exact(dim).enumerate() {
                let d2 = distance2::<D>(p, q);
                if d2 < near {
                    (near, at) = (d2, k);
                }
            }
            // Every distance overflowed to ∞ (or NaN): the first ∞ one still counts, NaN never.
            if at == usize::MAX {
                let mut all = coords.chunks_exact(dim);
                at = all.position(|p| distance2::<D>(p, q) == near).unwrap_or(usize::MAX);
            }
            if let Some(&i) = items.get(at) {
                let i = i as usize;
                if near < best.1 || (near == best.1 && i < best.0) {
                    best = (i, near);
                }
            }
            best.1
        });
        (best.0 != usize::MAX).then_some(best)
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
    fn search(&mut self, q: &[f64], visit: impl FnMut(usize, f64) -> f64) {
        assert_eq!(q.len(), self.dim, "a query of the kd-tree has {} coordinates", self.dim);
        // The planners' usual dimensions compiled with their length known (unrolled distances).
        match self.dim {
            1 => self.search_points::<1>(q, visit),
            2 => self.search_points::<2>(q, visit),
            3 => self.search_points::<3>(q, visit),
            4 => self.search_points::<4>(q, visit),
            6 => self.search_points::<6>(q, visit),
            7 => self.search_points::<7>(q, visit),
            _ => self.search_points::<0>(q, visit),
        }
    }

    /// [`search`](Self::search) in `D` dimensions (0: any), a point at a time.
    fn search_points<const D: usize>(
        &mut self,
        q: &[f64],
        mut visit: impl FnMut(usize, f64) -> f64,
    ) {
        let dim = if D == 0 { self.dim } else { D };
        self.search_in::<D>(q, |items, coords, mut bound| {
            for (&i, p) in items.iter().zip(coords.chunks_exact(dim)) {
                bound = visit(i as usize, distance2::<D>(p, q));
            }
            bound
        });
    }

    /// The walk of [`search`](Self::search) in `D` dimensions (0: any, `self.dim`): `visit`
    /// gets each bucket that may hold points within the bound (its indices, its coordinates,
    /// the bound so far) and returns the new bound.
    fn search_in<const D: usize>(
        &mut self,
        q: &[f64],
        mut visit: impl FnMut(&[u32], &[f64], f64) -> f64,
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let dim = if D == 0 { self.dim } else { D };
        let mut bound = f64::INFINITY;
        let mut stack = std::mem::take(&mut self.stack);
        let mut offsets = std::mem::take(&mut self.offsets);
        stack.clear();
        offsets.clear();
        // The region's offsets from q per axis (Arya and Mount's incremental distance: crossing
        // a split replaces one axis' offset), changed in place and put back after a far side.
        offsets.resize(dim, 0.0);
        // Down from the root to a leaf, the far sides left on the stack; then the next far side
        // still within the bound, down from it.
        let mut next = Some((0u32, 0.0f64));
        loop {
            if let Some((mut node, region)) = next.take() {
                loop {
                    let n = self.nodes[node as usize];
                    if n.axis == LEAF {
                        let b = n.a as usize;
                        let (lo, hi) = self.boxes[2 * b * dim..2 * (b + 1) * dim].split_at(dim);
                        if box_distance2::<D>(lo, hi, q) <= bound {
                            let (items, coords) = &self.buckets[b];
                            bound = visit(items, coords, bound);
                        }
                        break;
                    }
                    let axis = n.axis as usize;
                    let diff = q[axis] - n.split;
                    let (near, far) = if diff < 0.0 { (n.a, n.b) } else { (n.b, n.a) };
                    // The far side's region differs from this one along the axis only.
                    let old = offsets[axis];
                    let far_region = region - old * old + diff * diff;
                    if far_region <= bound {
                        let (axis, offset) = (n.axis, diff);
                        stack.push(Step::Far { node: far, region: far_region, axis, offset });
                    }
                    node = near;
                }
            }
            match stack.pop() {
                None => break,
                Some(Step::Far { node, region, axis, offset }) => {
                    if region > bound {
                        continue;
                    }
                    let slot = &mut offsets[axis as usize];
                    stack.push(Step::Restore { axis, offset: *slot });
                    *slot = offset;
                    next = Some((node, region));
                }
                Some(Step::Restore { axis, offset }) => offsets[axis as usize] = offset,
            }
        }
        self.offsets = offsets;
        self.stack = stack;
    }
}

/// The box (`dim` lows, then `dim` highs) of the points `coords` (`dim` each).
fn bounding_box(coords: &[f64], dim: usize) -> Vec<f64> {
    let mut out = vec![f64::INFINITY; dim];
    out.resize(2 * dim, f64::NEG_INFINITY);
    for p in coords.chunks_exact(dim) {
        for (k, x) in p.iter().enumerate() {
            out[k] = out[k].min(*x);
            out[dim + k] = out[dim + k].max(*x);
        }
    }
    out
}

/// The squared distance from `q` to the box `[lo, hi]` (0 inside), the length `D` known (0:
/// any).
#[inline(always)]
fn box_distance2<const D: usize>(lo: &[f64], hi: &[f64], q: &[f64]) -> f64 {
    let n = if D == 0 { q.len() } else { D };
    let mut sum = 0.0;
    for k in 0..n.min(lo.len()).min(hi.len()).min(q.len()) {
        let d = (lo[k] - q[k]).max(q[k] - hi[k]).max(0.0);
        sum += d * d;
    }
    sum
}

/// The squared distance of `p` and `q`, their length `D` known (0: any).
#[inline(always)]
fn distance2<const D: usize>(p: &[f64], q: &[f64]) -> f64 {
    match (<&[f64; D]>::try_from(p), <&[f64; D]>::try_from(q)) {
        (Ok(p), Ok(q)) if D > 0 => {
            let mut sum = 0.0;
            for k in 0..D {
                let d = p[k] - q[k];
                sum += d * d;
            }
            sum
        }
        _ => squared_distance(p, q),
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
    fn equal_points_share_a_leaf_and_ties_go_to_the_earliest() {
        // 200 copies of one point among others: the leaf of the copies cannot split and grows.
        let mut tree = KdTree::new(2);
        for i in 0..400 {
            let p = if i % 2 == 0 { [0.25, 0.75] } else { [f64::from(i) / 400.0, 0.5] };
            tree.insert(&p);
        }
        assert_eq!(tree.len(), 400);
        assert_eq!(tree.nearest(&[0.25, 0.75]), Some((0, 0.0)));
        let mut near = Vec::new();
        tree.within(&[0.25, 0.75], 0.0, &mut near);
        assert_eq!(near, (0..400).step_by(2).collect::<Vec<_>>());
        let mut knn = Vec::new();
        tree.k_nearest(&[0.25, 0.76], 3, &mut knn);
        assert_eq!(knn.iter().map(|e| e.0).collect::<Vec<_>>(), vec![0, 2, 4]);
    }

    #[test]
    fn huge_and_tiny_coordinates_give_an_answer_not_a_panic() {
        // Squared distances of 1e300 overflow to ∞: the earliest such point is still nearest.
        let mut tree = KdTree::new(2);
        for i in 0..100 {
            let x = if i % 2 == 0 { 1e300 } else { -1e300 };
            tree.insert(&[x * f64::from(i + 1), 1e-300 * f64::from(i)]);
        }
        assert_eq!(tree.nearest(&[0.0, 0.0]).map(|(i, _)| i), Some(0));
        let mut near = Vec::new();
        tree.within(&[1e300, 0.0], 1.0, &mut near);
        assert_eq!(near, vec![0]);
        let mut knn = Vec::new();
        tree.k_nearest(&[-2e300, 1e-300], 2, &mut knn);
        assert_eq!(knn.first().map(|e| e.0), Some(1));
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
