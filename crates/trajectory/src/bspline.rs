//! B-splines (lecture 7): the normalised basis `N_{i,k}` of order `k` (degree `k − 1`) by the
//! notes' Cox–de Boor recursion, curves `r(t) = Σ v_j N_{j,k}(t)` over de Boor points `v_j`,
//! their derivatives, interpolation of data points (solving the collocation system, banded and
//! totally positive, by elimination without pivoting) and least-squares approximation of noisy
//! data with a chosen number of control points and an optional bending-energy penalty.
//!
//! With knots `t_0 ≤ … ≤ t_{m+k}` for `m + 1` control points the curve is defined on
//! `[t_{k−1}, t_{m+1}]`; it is `C^{k−2}` where the knots are distinct, each control point acts
//! only on `[t_j, t_{j+k}]` (local support), and each span lies in the convex hull of its `k`
//! control points.

use nalgebra::{DMatrix, DVector};

use crate::error::{Error, Result, ensure_finite};
use crate::polynomial::Polynomial;
use crate::trajectory::representable;
use crate::trajectory::{Continuity, Sample, Trajectory, clamp_time};

/// The highest order (degree + 1) supported: evaluation works in fixed stack buffers.
pub const MAX_ORDER: usize = 16;

/// How the knot vector is laid out over a parameter range.
#[derive(Clone, Debug, PartialEq)]
pub enum Knots {
    /// Equally spaced, the notes' uniform B-splines: every basis function has the same shape,
    /// shifted (the curve does not reach the first and last control points).
    Uniform,
    /// Equally spaced inside, the end knots repeated `k` times: the curve starts at the first
    /// control point and ends at the last.
    Clamped,
    /// Given (non-decreasing, `m + k + 1` of them).
    Custom(Vec<f64>),
}

/// The B-spline basis of order `k` on a knot vector.
#[derive(Clone, Debug, PartialEq)]
pub struct BSplineBasis {
    order: usize,
    knots: Vec<f64>,
}

impl BSplineBasis {
    /// The basis of `order` (1 ≤ k ≤ [`MAX_ORDER`]) for `count` control points (≥ k) on the
    /// parameter `range = [start, end]` (s, when the curve is a trajectory: its time runs from 0
    /// at `start`) with the given knot layout.
    ///
    /// # Errors
    /// [`Error::Sequence`] for an order out of range, too few control points, a range that is
    /// empty, or custom knots that decrease, repeat more than k times or have the wrong count.
    pub fn new(order: usize, count: usize, (start, end): (f64, f64), knots: Knots) -> Result<Self> {
        if !(1..=MAX_ORDER).contains(&order) {
            return Err(sequence("order", format!("must be in 1..={MAX_ORDER}, got {order}")));
        }
        if count < order {
            return Err(sequence(
                "control points",
                format!("order {order} needs at least {order}, got {count}"),
            ));
        }
        ensure_finite("range", &[start, end])?;
        if end <= start {
            return Err(sequence("range", format!("[{start}, {end}] is empty")));
        }
        let total = count + order;
        let knots = match knots {
            Knots::Uniform => {
                // The domain [t_{k−1}, t_count] is the range.
                let h = (end - start) / (count + 1 - order) as f64;
                (0..total).map(|i| start + (i as f64 - (order - 1) as f64) * h).collect()
            }
            Knots::Clamped => {
                let inner = count - order; // interior knots
                let mut t = vec![start; order];
                t.extend(
                    (1..=inner).map(|i| start + (end - start) * i as f64 / (inner + 1) as f64),
                );
                t.extend(std::iter::repeat_n(end, order));
                t
            }
            Knots::Custom(t) => {
                if t.len() != total {
                    return Err(sequence(
                        "knots",
                        format!(
                            "{count} control points of order {order} need {total} knots, got {}",
                            t.len()
                        ),
                    ));
                }
                ensure_finite("knots", &t)?;
                if let Some(i) = (1..t.len()).find(|&i| t[i] < t[i - 1]) {
                    return Err(sequence(
                        "knots",
                        format!("must not decrease: knots[{i}] = {} after {}", t[i], t[i - 1]),
                    ));
                }
                if let Some(i) = (0..=t.len() - order - 1).find(|&i| t[i] == t[i + order]) {
                    return Err(sequence(
                        "knots",
                        format!("knot {} repeats more than {order} times from index {i}", t[i]),
                    ));
                }
                if t[order - 1] >= t[count] {
                    return Err(sequence("knots", "the domain [t_{k−1}, t_{m+1}] is empty".into()));
                }
                t
            }
        };
        Ok(BSplineBasis { order, knots })
    }

    /// The order `k` (degree `k − 1`).
    pub fn order(&self) -> usize {
        self.order
    }

    /// The knots.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The number of basis functions (control points).
    pub fn count(&self) -> usize {
        self.knots.len() - self.order
    }

    /// The domain `[t_{k−1}, t_{m+1}]`.
    pub fn domain(&self) -> (f64, f64) {
        (self.knots[self.order - 1], self.knots[self.count()])
    }

    /// `N_{i,k}(t)` by the notes' recursion (`N_{i,1}` the indicator of `[t_i, t_{i+1})`, with the
    /// last non-empty span closed at the domain's end; a term with a zero denominator is zero).
    ///
    /// # Panics
    /// If `i ≥ count()`.
    pub fn eval(&self, i: usize, t: f64) -> f64 {
        assert!(i < self.count(), "basis function {i} of {}", self.count());
        self.cox_de_boor(i, self.order, t)
    }

    fn cox_de_boor(&self, i: usize, k: usize, t: f64) -> f64 {
        let u = &self.knots;
        if k == 1 {
            // Spans are [t_i, t_{i+1}), except at the domain's end, which belongs to the span
            // that ends there (the limit from the left).
            let inside = if t == self.domain().1 {
                u[i] < t && t <= u[i + 1]
            } else {
                u[i] <= t && t < u[i + 1]
            };
            return if inside { 1.0 } else { 0.0 };
        }
        let left = if u[i + k - 1] > u[i] {
            (t - u[i]) / (u[i + k - 1] - u[i]) * self.cox_de_boor(i, k - 1, t)
        } else {
            0.0
        };
        let right = if u[i + k] > u[i + 1] {
            (u[i + k] - t) / (u[i + k] - u[i + 1]) * self.cox_de_boor(i + 1, k - 1, t)
        } else {
            0.0
        };
        left + right
    }

    /// The span `r` with `t_r ≤ t < t_{r+1}` inside the domain (the last one at its end): the
    /// basis functions `r − k + 1 … r` are the ones not zero at `t`.
    fn span(&self, t: f64) -> usize {
        let (k, n) = (self.order, self.count());
        let t = t.clamp(self.domain().0, self.domain().1);
        // Largest r in [k−1, n−1] with knots[r] ≤ t.
        let r = self.knots[k..n].partition_point(|&x| x <= t) + k - 1;
        r.min(n - 1)
    }

    /// The `k` non-zero basis values at `t` into `out[..k]` (for functions `span − k + 1 …`),
    /// by the triangular scheme (no recursion); returns the span.
    fn nonzero(&self, t: f64, out: &mut [f64; MAX_ORDER]) -> usize {
        let (k, u) = (self.order, &self.knots);
        let r = self.span(t);
        let t = t.clamp(self.domain().0, self.domain().1);
        out[0] = 1.0;
        let (mut left, mut right) = ([0.0; MAX_ORDER], [0.0; MAX_ORDER]);
        for j in 1..k {
            left[j] = t - u[r + 1 - j];
            right[j] = u[r + j] - t;
            let mut saved = 0.0;
            for s in 0..j {
                let denominator = right[s + 1] + left[j - s];
                let temp = if denominator > 0.0 { out[s] / denominator } else { 0.0 };
                out[s] = saved + right[s + 1] * temp;
                saved = left[j - s] * temp;
            }
            out[j] = saved;
        }
        r
    }
}

fn sequence(what: &str, reason: String) -> Error {
    Error::Sequence { what: what.into(), reason }
}

/// A B-spline curve of dimension n over de Boor points, traversed with the parameter as time:
/// the trajectory's `t = 0` is the start of the basis' domain.
#[derive(Clone, Debug, PartialEq)]
pub struct BSpline {
    /// The curve and its first three derivatives, each a B-spline (orders k, k − 1, …).
    levels: Vec<(BSplineBasis, Vec<Vec<f64>>)>,
}

impl BSpline {
    /// The curve `Σ v_j N_{j,k}` for `control` points (len `basis.count()`, each len n).
    ///
    /// # Errors
    /// [`Error::Sequence`] for order 1, a count that is not the basis', or an interior knot
    /// repeated k times (the curve would be discontinuous); [`Error::Dimension`] or
    /// [`Error::NotFinite`] naming the control point.
    pub fn new(basis: BSplineBasis, control: Vec<Vec<f64>>) -> Result<Self> {
        if basis.order < 2 {
            return Err(sequence(
                "order",
                "a curve needs order ≥ 2 (order 1 is piecewise constant)".into(),
            ));
        }
        if control.len() != basis.count() {
            return Err(sequence(
                "control points",
                format!("the basis has {} functions, got {} points", basis.count(), control.len()),
            ));
        }
        // A knot repeated k times inside the domain makes the curve jump there.
        let (lo, hi) = basis.domain();
        let inner: Vec<f64> = basis.knots.iter().copied().filter(|&t| t > lo && t < hi).collect();
        if let Some(run) = inner.chunk_by(|a, b| a == b).find(|run| run.len() >= basis.order) {
            return Err(sequence(
                "knots",
                format!(
                    "knot {} repeats {} times inside the domain: a curve of order {} would jump there",
                    run[0],
                    run.len(),
                    basis.order
                ),
            ));
        }
        let n = control[0].len();
        for (i, p) in control.iter().enumerate() {
            crate::error::ensure_len(&format!("control[{i}]"), p, n)?;
            ensure_finite(&format!("control[{i}]"), p)?;
        }
        let mut levels = vec![(basis, control)];
        for _ in 0..3 {
            let (b, c) =
                levels.last().map(|(b, c)| derivative(b, c)).unwrap_or_else(|| unreachable!());
            levels.push((b, c));
        }
        representable(BSpline { levels }, "the B-spline")
    }

    /// Interpolates `data` (each len n) at parameters `times` (strictly increasing) with order
    /// `order` (≤ number of points): clamped knots by averaging the parameters (de Boor's
    /// choice, which keeps the collocation matrix non-singular), then the de Boor points from
    /// the banded system `Σ_j v_j N_{j,k}(t_i) = q_i`.
    ///
    /// # Errors
    /// [`Error::Sequence`] for mismatched counts, times that do not increase or an order out of
    /// range; [`Error::Dimension`], [`Error::NotFinite`] naming the point.
    pub fn interpolate(data: &[Vec<f64>], times: &[f64], order: usize) -> Result<Self> {
        check_data(data, times)?;
        let m = data.len();
        if order < 2 || order > m {
            return Err(sequence(
                "order",
                format!(
                    "{order} (degree {}) needs at least {order} data points and {m} are given; \
                     the order must be 2 to {m} (2 linear, 3 quadratic, 4 cubic)",
                    order.saturating_sub(1)
                ),
            ));
        }
        let mut knots = vec![times[0]; order];
        for j in 1..=m - order {
            knots.push(times[j..j + order - 1].iter().sum::<f64>() / (order - 1) as f64);
        }
        knots.extend(std::iter::repeat_n(times[m - 1], order));
        let basis = BSplineBasis::new(order, m, (times[0], times[m - 1]), Knots::Custom(knots))?;
        let n = data[0].len();
        // Banded collocation matrix: row i has the k functions of the span of t_i.
        let mut rows = vec![[0.0; MAX_ORDER]; m];
        let mut first = vec![0usize; m];
        for i in 0..m {
            let r = basis.nonzero(times[i], &mut rows[i]);
            first[i] = r + 1 - order;
        }
        let control = solve_banded(&rows, &first, order, data, n).ok_or_else(|| {
            sequence("times", "the collocation system is singular (repeated parameters?)".into())
        })?;
        BSpline::new(basis, control)
    }

    /// Least-squares approximation of `data` at `times` with `count` control points of order
    /// `order` on clamped uniform knots over the data's range, minimising
    /// `Σ |r(t_i) − q_i|² + λ ∫ |r''(t)|² dt` (`smoothing` = λ ≥ 0, in s³ when the times are in
    /// s, so that both terms are in squared data units; 0 is plain least squares).
    ///
    /// # Errors
    /// As [`interpolate`](Self::interpolate), and [`Error::Sequence`] when the data cannot
    /// determine the control points (fewer data points than control points without smoothing).
    pub fn fit(
        data: &[Vec<f64>],
        times: &[f64],
        count: usize,
        order: usize,
        smoothing: f64,
    ) -> Result<Self> {
        check_data(data, times)?;
        if !(smoothing.is_finite() && smoothing >= 0.0) {
            return Err(Error::NotPositive { what: "smoothing".into(), value: smoothing });
        }
        let m = data.len();
        let range = (times[0], times[m - 1]);
        let basis = BSplineBasis::new(order, count, range, Knots::Clamped)?;
        let n = data[0].len();
        let mut normal = DMatrix::<f64>::zeros(count, count);
        let mut rhs = DMatrix::<f64>::zeros(count, n);
        let mut row = [0.0; MAX_ORDER];
        for (i, &t) in times.iter().enumerate() {
            let r = basis.nonzero(t, &mut row);
            let f = r + 1 - order;
            for a in 0..order {
                for b in 0..order {
                    normal[(f + a, f + b)] += row[a] * row[b];
                }
                for c in 0..n {
                    rhs[(f + a, c)] += row[a] * data[i][c];
                }
            }
        }
        if smoothing > 0.0 && order >= 3 {
            normal += bending_gram(&basis) * smoothing;
        }
        let control = normal.clone().cholesky().map(|ch| ch.solve(&rhs)).ok_or_else(|| {
            sequence(
                "data points",
                format!("{m} points cannot determine {count} control points of order {order}"),
            )
        })?;
        let control = (0..count).map(|j| control.row(j).iter().copied().collect()).collect();
        BSpline::new(basis, control)
    }

    /// The basis of the curve.
    pub fn basis(&self) -> &BSplineBasis {
        &self.levels[0].0
    }

    /// The de Boor points.
    pub fn control_points(&self) -> &[Vec<f64>] {
        &self.levels[0].1
    }

    /// The point at parameter `u` (clamped to the domain) into `out` (len n), by the non-zero
    /// basis functions of its span.
    pub fn point(&self, u: f64, out: &mut [f64]) {
        eval_level(&self.levels[0], u, out);
    }
}

/// The derivative of a B-spline of order k: order k − 1 on the inner knots, control points
/// `(k − 1)(v_{j+1} − v_j)/(t_{j+k} − t_{j+1})`; the zero curve below order 1.
fn derivative(basis: &BSplineBasis, control: &[Vec<f64>]) -> (BSplineBasis, Vec<Vec<f64>>) {
    let (k, u) = (basis.order, &basis.knots);
    let n = control[0].len();
    if k <= 1 {
        return (basis.clone(), vec![vec![0.0; n]; control.len()]);
    }
    let points = (0..control.len() - 1)
        .map(|j| {
            let span = u[j + k] - u[j + 1];
            (0..n)
                .map(|c| {
                    if span > 0.0 {
                        (k - 1) as f64 * (control[j + 1][c] - control[j][c]) / span
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    let knots = u[1..u.len() - 1].to_vec();
    (BSplineBasis { order: k - 1, knots }, points)
}

fn eval_level((basis, control): &(BSplineBasis, Vec<Vec<f64>>), u: f64, out: &mut [f64]) {
    let mut values = [0.0; MAX_ORDER];
    let r = basis.nonzero(u, &mut values);
    let first = r + 1 - basis.order;
    for (c, o) in out.iter_mut().enumerate() {
        *o = (0..basis.order).map(|a| values[a] * control[first + a][c]).sum();
    }
}

fn check_data(data: &[Vec<f64>], times: &[f64]) -> Result<()> {
    if data.len() < 2 || data.len() != times.len() {
        return Err(sequence(
            "data points",
            format!("{} points and {} times (need as many, at least two)", data.len(), times.len()),
        ));
    }
    ensure_finite("times", times)?;
    if let Some(i) = (1..times.len()).find(|&i| times[i] <= times[i - 1]) {
        return Err(sequence(
            "times",
            format!("must increase: times[{i}] = {} after {}", times[i], times[i - 1]),
        ));
    }
    let n = data[0].len();
    for (i, p) in data.iter().enumerate() {
        crate::error::ensure_len(&format!("data[{i}]"), p, n)?;
        ensure_finite(&format!("data[{i}]"), p)?;
    }
    Ok(())
}

/// Solves the banded system (row i: coefficients `rows[i][..k]` on columns `first[i]…`) for
/// every coordinate of `data` by Gaussian elimination without pivoting — safe for B-spline
/// collocation matrices, which are totally positive. `None` on a zero pivot.
fn solve_banded(
    rows: &[[f64; MAX_ORDER]],
    first: &[usize],
    k: usize,
    data: &[Vec<f64>],
    n: usize,
) -> Option<Vec<Vec<f64>>> {
    let m = rows.len();
    // Dense storage of the band: columns first[i] .. first[i] + 2k cover the fill-in.
    let width = 2 * k;
    let mut band = vec![0.0; m * width];
    let offset: Vec<usize> = first.to_vec();
    for i in 0..m {
        for a in 0..k {
            band[i * width + a] = rows[i][a];
        }
    }
    let at = |i: usize, col: usize| -> Option<usize> {
        (col >= offset[i] && col < offset[i] + width).then(|| i * width + col - offset[i])
    };
    let mut rhs: Vec<Vec<f64>> = data.to_vec();
    for p in 0..m {
        let pivot = band[at(p, p)?];
        if pivot.abs() < 1e-300 {
            return None;
        }
        for i in p + 1..(p + k + 1).min(m) {
            let Some(ip) = at(i, p) else { continue };
            let factor = band[ip] / pivot;
            if factor == 0.0 {
                continue;
            }
            for col in p..(p + width).min(m) {
                if let (Some(ic), Some(pc)) = (at(i, col), at(p, col)) {
                    band[ic] -= factor * band[pc];
                }
            }
            for c in 0..n {
                rhs[i][c] -= factor * rhs[p][c];
            }
        }
    }
    let mut x = vec![vec![0.0; n]; m];
    for p in (0..m).rev() {
        let pivot = band[at(p, p)?];
        for c in 0..n {
            let mut s = rhs[p][c];
            for col in p + 1..(p + width).min(m) {
                if let Some(pc) = at(p, col) {
                    s -= band[pc] * x[col][c];
                }
            }
            x[p][c] = s / pivot;
        }
    }
    Some(x)
}

/// `G_ij = ∫ N_i'' N_j''` over the domain, by Gauss–Legendre quadrature on each span (exact:
/// the integrand has degree 2k − 6).
fn bending_gram(basis: &BSplineBasis) -> DMatrix<f64> {
    let count = basis.count();
    let mut g = DMatrix::zeros(count, count);
    // Second derivatives of each basis function: a B-spline with a unit control point.
    let second: Vec<(BSplineBasis, Vec<Vec<f64>>)> = (0..count)
        .map(|j| {
            let unit: Vec<Vec<f64>> =
                (0..count).map(|i| vec![if i == j { 1.0 } else { 0.0 }]).collect();
            let (b1, c1) = derivative(basis, &unit);
            derivative(&b1, &c1)
        })
        .collect();
    // 8-point Gauss–Legendre nodes and weights on [−1, 1].
    const NODES: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const WEIGHTS: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let u = &basis.knots;
    let (lo, hi) = basis.domain();
    let mut value = [0.0];
    let mut column = DVector::zeros(count);
    for s in 0..u.len() - 1 {
        let (a, b) = (u[s].max(lo), u[s + 1].min(hi));
        if b <= a {
            continue;
        }
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        for (x, w) in NODES.iter().flat_map(|x| [-x, *x]).zip(WEIGHTS.iter().flat_map(|w| [*w, *w]))
        {
            let t = mid + half * x;
            for j in 0..count {
                eval_level(&second[j], t, &mut value);
                column[j] = value[0];
            }
            g += &column * column.transpose() * (w * half);
        }
    }
    g
}

impl crate::trajectory::PiecewisePolynomial for BSpline {
    /// One piece per knot span of the domain: coordinate c is `Σ_i x⁽ⁱ⁾(t_j) (t − t_j)^i / i!`,
    /// the span's Taylor expansion (degree k − 1), from the derivative curves.
    fn pieces(&self) -> Vec<crate::trajectory::PolynomialPiece> {
        let k = self.basis().order;
        // Derivative curves up to order k − 1 (four are kept; higher orders are built here).
        let mut levels: Vec<(BSplineBasis, Vec<Vec<f64>>)> = self.levels.clone();
        while levels.len() < k {
            let (b, c) = match levels.last() {
                Some((b, c)) => derivative(b, c),
                None => return Vec::new(),
            };
            levels.push((b, c));
        }
        let (lo, hi) = self.basis().domain();
        let mut breaks: Vec<f64> =
            self.basis().knots.iter().copied().filter(|&t| t >= lo && t <= hi).collect();
        breaks.dedup();
        let n = self.dim();
        let mut value = vec![0.0; n];
        breaks
            .windows(2)
            .map(|w| {
                let mut coefficients = vec![vec![0.0; k]; n];
                let mut factorial = 1.0;
                for (i, level) in levels.iter().take(k).enumerate() {
                    if i > 0 {
                        factorial *= i as f64;
                    }
                    eval_level(level, w[0], &mut value);
                    for c in 0..n {
                        coefficients[c][i] = value[c] / factorial;
                    }
                }
                crate::trajectory::PolynomialPiece {
                    start: w[0] - lo,
                    end: w[1] - lo,
                    polynomials: coefficients.into_iter().map(Polynomial::new).collect(),
                }
            })
            .collect()
    }
}

impl Trajectory for BSpline {
    fn dim(&self) -> usize {
        self.levels[0].1[0].len()
    }

    fn duration(&self) -> f64 {
        let (a, b) = self.basis().domain();
        b - a
    }

    fn continuity(&self) -> Continuity {
        // C^{k−1−μ} at a knot of multiplicity μ inside the domain; Smooth without inner knots.
        let (b, k) = (self.basis(), self.basis().order);
        let (lo, hi) = b.domain();
        let inner: Vec<f64> = b.knots.iter().copied().filter(|&t| t > lo && t < hi).collect();
        if inner.is_empty() {
            return Continuity::Smooth;
        }
        let most = inner.chunk_by(|a, b| a == b).map(<[f64]>::len).max().unwrap_or(1);
        Continuity::C((k - 1 - most.min(k - 1)) as u8)
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        let u = clamp_time(t, self.duration()) + self.basis().domain().0;
        eval_level(&self.levels[0], u, out.position.as_mut_slice());
        eval_level(&self.levels[1], u, out.velocity.as_mut_slice());
        eval_level(&self.levels[2], u, out.acceleration.as_mut_slice());
        eval_level(&self.levels[3], u, out.jerk.as_mut_slice());
    }
}
