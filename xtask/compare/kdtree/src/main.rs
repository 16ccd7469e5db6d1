//! Times linkwork-planning's `KdTree` against kiddo's `KdTree` (dimension a compile-time
//! constant) and the `kdtree` crate's (dimension a run-time value, as a planner's) on what a
//! tree-growing sampling planner asks of it: for each of `n` uniform random samples in the unit cube, the nearest
//! point already in the tree, then the sample inserted. Dimensions 2, 3 and 7 (the box
//! problems and the Panda), `n` = 1 000 and 10 000; each case `ROUNDS` times, the median per
//! query + insert printed with the ratio. Both trees must give the same nearest distance for
//! every query (to 1e-12 relative, NaN failing; a disagreement aborts). First it checks whether
//! each tree takes 33 copies of one point (kiddo's default bucket holds 32).
//!
//! `cargo run --release --manifest-path xtask/compare/kdtree/Cargo.toml [-- ROUNDS]`.

use std::time::Instant;

use kiddo::{KdTree, SquaredEuclidean};
use linkwork_geometry::random::Rng;

fn case<const K: usize>(n: usize, rounds: usize) -> (f64, f64, f64) {
    let mut rng = Rng::seed_from_u64(K as u64 * 1000 + n as u64);
    let samples: Vec<[f64; K]> =
        (0..n).map(|_| std::array::from_fn(|_| rng.uniform_range(0.0, 1.0))).collect();
    let (mut ours, mut theirs, mut classic) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..rounds {
        let mut tree = linkwork_planning::kdtree::KdTree::new(K);
        let mut found = Vec::with_capacity(n);
        let t = Instant::now();
        tree.insert(&[0.5; K]);
        for s in &samples {
            let (_, d2) = tree.nearest(s).expect("the tree has its root");
            found.push(d2);
            tree.insert(s);
        }
        ours.push(t.elapsed().as_secs_f64() * 1e9 / n as f64);

        let mut kd: KdTree<f64, K> = KdTree::new();
        let mut check = Vec::with_capacity(n);
        let t = Instant::now();
        kd.add(&[0.5; K], 0);
        for (i, s) in samples.iter().enumerate() {
            check.push(kd.nearest_one::<SquaredEuclidean>(s).distance);
            kd.add(s, i as u64 + 1);
        }
        theirs.push(t.elapsed().as_secs_f64() * 1e9 / n as f64);
        same_distances(&found, &check, n, "kiddo");

        let mut kt = kdtree::KdTree::new(K);
        let mut again = Vec::with_capacity(n);
        let t = Instant::now();
        kt.add([0.5; K], 0usize).expect("a finite point");
        for (i, s) in samples.iter().enumerate() {
            let near = kt.nearest(s, 1, &kdtree::distance::squared_euclidean).expect("finite");
            again.push(near.first().map_or(f64::NAN, |(d, _)| *d));
            kt.add(*s, i + 1).expect("a finite point");
        }
        classic.push(t.elapsed().as_secs_f64() * 1e9 / n as f64);
        same_distances(&found, &again, n, "kdtree");
    }
    (median(ours), median(theirs), median(classic))
}

/// Aborts unless `theirs` has `n` nearest distances, each `ours` to rounding (the sums may run in
/// another order; NaN fails).
fn same_distances(ours: &[f64], theirs: &[f64], n: usize, who: &str) {
    let differ = ours
        .iter()
        .zip(theirs)
        .filter(|(a, b)| !((*a - *b).abs() <= 1e-12 * a.abs().max(1e-300)))
        .count();
    assert!(
        differ == 0 && ours.len() == n && theirs.len() == n,
        "{differ} of {n} nearest distances of {who} differ"
    );
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Whether kiddo, the kdtree crate and linkwork take 33 copies of one point (one more than
/// kiddo's default bucket): a planner's samples can repeat (states clamped to their bounds, a
/// goal sampled twice).
fn equal_points() -> (bool, bool, bool) {
    let p = [0.5, 0.25];
    // kiddo's panic, caught, is not printed.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let kiddo = std::panic::catch_unwind(|| {
        let mut kd: KdTree<f64, 2> = KdTree::new();
        for i in 0..33 {
            kd.add(&p, i);
        }
        kd.nearest_one::<SquaredEuclidean>(&p).distance == 0.0
    })
    .unwrap_or(false);
    let classic = std::panic::catch_unwind(|| {
        let mut kt = kdtree::KdTree::new(2);
        for i in 0..1000usize {
            kt.add(p, i).expect("a finite point");
        }
        kt.nearest(&p, 1, &kdtree::distance::squared_euclidean).is_ok_and(|v| v.len() == 1)
    })
    .unwrap_or(false);
    std::panic::set_hook(hook);
    let mut tree = linkwork_planning::kdtree::KdTree::new(2);
    for _ in 0..1000 {
        tree.insert(&p);
    }
    (kiddo, classic, tree.nearest(&p) == Some((0, 0.0)))
}

fn main() {
    let rounds: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(11);
    let (kiddo, classic, ours) = equal_points();
    println!(
        "copies of one point: kiddo {} 33, kdtree {} 1000, linkwork {} 1000",
        if kiddo { "takes" } else { "panics on" },
        if classic { "takes" } else { "fails on" },
        if ours { "takes" } else { "fails on" }
    );
    println!("kd-tree, nearest then insert, per sample (median of {rounds} rounds)");
    println!(
        "| dim | n | linkwork | kiddo 5 | linkwork / kiddo | kdtree 0.8 | linkwork / kdtree |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    for n in [1_000, 10_000] {
        for (dim, (a, b, c)) in
            [(2, case::<2>(n, rounds)), (3, case::<3>(n, rounds)), (7, case::<7>(n, rounds))]
        {
            println!(
                "| {dim} | {n} | {a:.0} ns | {b:.0} ns | {:.2} | {c:.0} ns | {:.2} |",
                a / b,
                a / c
            );
        }
    }
}
