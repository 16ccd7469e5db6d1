//! The two-variable stage problems of [`TimeOptimal`](super::TimeOptimal): the admissible path
//! acceleration `u` at a squared path speed `x`, and the interval of `x` from which a stage can
//! reach the next gridpoint's controllable set.

use super::constraints::Row;

/// The admissible set of `x = ṡ²` at a gridpoint, `[lo, hi]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Interval {
    pub(super) lo: f64,
    pub(super) hi: f64,
}

/// `u ≤ intercept + slope · x` (an upper line) or `u ≥ …` (a lower one): a [`Row`] with `β ≠ 0`
/// divided through.
#[derive(Clone, Copy, Debug)]
struct Line {
    slope: f64,
    intercept: f64,
}

/// Every stage's constraints, as lines bounding `u` and an interval of `x` (rows without `u`).
#[derive(Default)]
pub(super) struct Constraints {
    upper: Vec<Line>,
    lower: Vec<Line>,
    /// Per stage, the end of its upper and lower lines, and `[bottom, top]` of `x` (`bottom >
    /// top` when empty).
    stages: Vec<(usize, usize, f64, f64)>,
}

/// One stage of [`Constraints`].
#[derive(Clone, Copy)]
pub(super) struct StageView<'c> {
    upper: &'c [Line],
    lower: &'c [Line],
    bottom: f64,
    top: f64,
}

impl Constraints {
    pub(super) fn push(&mut self, rows: &[Row]) {
        let (mut bottom, mut top) = (0.0f64, f64::INFINITY);
        for r in rows {
            if r.beta != 0.0 {
                let line = Line { slope: -r.alpha / r.beta, intercept: r.gamma / r.beta };
                if r.beta > 0.0 { &mut self.upper } else { &mut self.lower }.push(line);
            } else if r.alpha > 0.0 {
                top = top.min(r.gamma / r.alpha);
            } else if r.alpha < 0.0 {
                bottom = bottom.max(r.gamma / r.alpha);
            } else if r.gamma < 0.0 {
                top = -1.0;
            }
        }
        // Without rows on x alone (a path at rest) a large cap.
        if top == f64::INFINITY {
            top = 1e12;
        }
        self.stages.push((self.upper.len(), self.lower.len(), bottom, top));
    }

    pub(super) fn stage(&self, i: usize) -> StageView<'_> {
        let (u0, l0) = if i == 0 { (0, 0) } else { (self.stages[i - 1].0, self.stages[i - 1].1) };
        let (u1, l1, bottom, top) = self.stages[i];
        StageView { upper: &self.upper[u0..u1], lower: &self.lower[l0..l1], bottom, top }
    }
}

/// The admissible `u` at `x` for a stage of length `delta` whose end must be controllable
/// (`next.lo ≤ x + 2Δu ≤ next.hi`), as the active lower and upper bounds with their slopes in
/// `x`: `((lo, lo′), (hi, hi′))`, empty when `lo > hi`; `None` when `x` is outside the stage's
/// `[bottom, top]`.
type Bounds = ((f64, f64), (f64, f64));

fn u_bounds(stage: StageView<'_>, delta: f64, x: f64, next: Interval) -> Option<Bounds> {
    if x > stage.top || x < stage.bottom {
        return None;
    }
    let mut lo = ((next.lo - x) / (2.0 * delta), -1.0 / (2.0 * delta));
    let mut hi = ((next.hi - x) / (2.0 * delta), -1.0 / (2.0 * delta));
    for l in stage.upper {
        let v = l.intercept + l.slope * x;
        if v < hi.0 {
            hi = (v, l.slope);
        }
    }
    for l in stage.lower {
        let v = l.intercept + l.slope * x;
        if v > lo.0 {
            lo = (v, l.slope);
        }
    }
    Some((lo, hi))
}

/// The admissible `u` at `x` (see [`u_bounds`]): `(lo, hi)`, empty when `lo > hi`.
pub(super) fn u_range(stage: StageView<'_>, delta: f64, x: f64, next: Interval) -> (f64, f64) {
    u_bounds(stage, delta, x, next).map_or((1.0, 0.0), |(lo, hi)| (lo.0, hi.0))
}

/// Where Newton's method on the margin ended.
enum Search {
    /// At an admissible `x`.
    Found(f64),
    /// No admissible `x` on the searched side.
    Empty,
    /// Rounding stalled it at this inadmissible `x`.
    Stalled(f64),
}

/// The stage's admissible `x` (with an admissible `u` reaching `next`): `[lo, hi]`, or `None`.
///
/// The margin `g(x) = hi(x) − lo(x)` of [`u_bounds`] is concave and piecewise linear (the
/// feasible set of a 2-variable LP is convex), so the admissible `x` are an interval. Newton steps
/// from an inadmissible end move monotonically onto its nearest root, one linear piece per step;
/// a slope pointing away proves that side empty (concavity). Bisection finishes if rounding
/// stalls the steps.
pub(super) fn controllable(stage: StageView<'_>, delta: f64, next: Interval) -> Option<Interval> {
    let tolerance = |hi: f64| 1e-12 * (1.0 + hi.abs());
    let margin =
        |x: f64| u_bounds(stage, delta, x, next).map(|(lo, hi)| (hi.0 - lo.0, hi.1 - lo.1));
    let feasible = |x: f64| margin(x).is_some_and(|(g, _)| g >= -tolerance(x));
    let (bottom, top) = (stage.bottom, stage.top);
    if bottom > top {
        return None;
    }
    let newton = |start: f64, rightwards: bool| {
        let mut x = start;
        for _ in 0..64 {
            let Some((g, slope)) = margin(x) else { return Search::Stalled(x) };
            if g >= -tolerance(x) {
                return Search::Found(x);
            }
            if (rightwards && slope <= 0.0) || (!rightwards && slope >= 0.0) {
                return Search::Empty;
            }
            let step = x - g / slope;
            if (rightwards && step > top) || (!rightwards && step < bottom) {
                return Search::Empty;
            }
            if (rightwards && step <= x) || (!rightwards && step >= x) {
                return Search::Stalled(x);
            }
            x = step;
        }
        Search::Stalled(x)
    };
    let bisect = |mut good: f64, mut bad: f64| {
        for _ in 0..200 {
            let mid = 0.5 * (good + bad);
            if mid == good || mid == bad {
                break;
            }
            if feasible(mid) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        good
    };
    // Each end of the interval: the bound itself if admissible, else Newton's root from it.
    let end = |start: f64, rightwards: bool, stalled: &dyn Fn(f64) -> Option<f64>| {
        if feasible(start) {
            return Some(start);
        }
        match newton(start, rightwards) {
            Search::Found(x) => Some(x),
            Search::Empty => None,
            Search::Stalled(x) => stalled(x),
        }
    };
    let hi = end(top, false, &|x| Some(bisect(best_point(&margin, bottom, x)?, x)))?;
    let lo = end(bottom, true, &|x| Some(bisect(hi, x)))?;
    Some(Interval { lo, hi })
}

/// An admissible `x` in `[a, b]` by ternary search on the concave margin, if any.
fn best_point(margin: &dyn Fn(f64) -> Option<(f64, f64)>, mut a: f64, mut b: f64) -> Option<f64> {
    let value = |x: f64| margin(x).map_or(f64::NEG_INFINITY, |(g, _)| g);
    for _ in 0..200 {
        let (m1, m2) = (a + (b - a) / 3.0, b - (b - a) / 3.0);
        if value(m1) < value(m2) {
            a = m1;
        } else {
            b = m2;
        }
        if b - a <= 1e-15 * b.abs().max(1.0) {
            break;
        }
    }
    let x = 0.5 * (a + b);
    (value(x) >= -1e-12 * (1.0 + x.abs())).then_some(x)
}
