//! States, validity and motions (lecture 11's configuration space, lecture 12's sampling): the
//! bounds of a space, a point robot among boxes, and a [`Problem`] — start, goal and the
//! resolution at which a motion between two states is checked.

use crate::error::{Error, Result, check_finite};

/// A closed axis-aligned box `[lo, hi]` of a space of any dimension (each coordinate in its
/// unit: m for positions, rad for angles).
#[derive(Debug, Clone, PartialEq)]
pub struct AxisBox {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl AxisBox {
    /// The box `[lo, hi]`; `what` names it in errors (`bounds`, `obstacle "wall"`).
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite bound, [`Error::Dimension`] for `lo` and `hi` of
    /// different lengths, [`Error::Invalid`] for no coordinates or `lo[i] > hi[i]`.
    pub fn new(what: &str, lo: Vec<f64>, hi: Vec<f64>) -> Result<Self> {
        check_finite(&format!("{what}.lo"), &lo)?;
        check_finite(&format!("{what}.hi"), &hi)?;
        if hi.len() != lo.len() {
            return Err(Error::Dimension {
                what: format!("{what}.hi"),
                expected: lo.len(),
                found: hi.len(),
            });
        }
        if lo.is_empty() {
            return Err(Error::Invalid { what: what.into(), reason: "has no coordinates".into() });
        }
        if let Some(i) = (0..lo.len()).find(|&i| lo[i] > hi[i]) {
            return Err(Error::Invalid {
                what: what.into(),
                reason: format!("lo[{i}] = {} is above hi[{i}] = {}", lo[i], hi[i]),
            });
        }
        Ok(AxisBox { lo, hi })
    }

    /// The number of coordinates.
    pub fn dimension(&self) -> usize {
        self.lo.len()
    }

    /// The lower corner.
    pub fn lo(&self) -> &[f64] {
        &self.lo
    }

    /// The upper corner.
    pub fn hi(&self) -> &[f64] {
        &self.hi
    }

    /// Whether `q` (len [`dimension`](Self::dimension)) is inside or on the boundary.
    pub fn contains(&self, q: &[f64]) -> bool {
        q.iter().zip(&self.lo).zip(&self.hi).all(|((x, lo), hi)| *lo <= *x && *x <= *hi)
    }

    /// The first coordinate of `q` outside, as `(index, value)`.
    pub fn outside(&self, q: &[f64]) -> Option<(usize, f64)> {
        (0..q.len().min(self.lo.len()))
            .find(|&i| !(self.lo[i] <= q[i] && q[i] <= self.hi[i]))
            .map(|i| (i, q[i]))
    }

    /// The length of the diagonal, `|hi − lo|`.
    pub fn diagonal(&self) -> f64 {
        self.lo.iter().zip(&self.hi).map(|(a, b)| (b - a) * (b - a)).sum::<f64>().sqrt()
    }
}

/// Whether a state is valid: what a planner asks of the world. Implementations must be
/// deterministic (the same state, the same answer).
pub trait StateValidity {
    /// Whether `q` (len = the space's dimension) is free. Being inside the bounds is checked
    /// by the [`Problem`], not here.
    fn is_valid(&self, q: &[f64]) -> bool;

    /// Why `q` is not valid (e.g. the obstacle it is in), for error messages.
    fn why_invalid(&self, q: &[f64]) -> String {
        let _ = q;
        "in collision".into()
    }

    /// Whether the straight motion from the valid state `a` to `b` is free, when this world can
    /// tell exactly (`Some`); `None` (the default) lets the [`Problem`] check states along it at
    /// its resolution.
    fn motion_exact(&self, a: &[f64], b: &[f64]) -> Option<bool> {
        let _ = (a, b);
        None
    }

    /// The batched motion check: whether the straight motion from the valid state `a` to `b`
    /// (already checked by the [`Problem`]) is free, for a world that checks a whole segment in
    /// one call. `Some(true)` only if every state `a + i/n·(b − a)`, `0 < i < n`,
    /// `n = ⌈|b − a| / step⌉`, is valid — never accepting a motion the dense check at `step`
    /// rejects; counts the states it checks in `checks`. `None` lets the [`Problem`] check them
    /// one by one. The default is [`motion_exact`](Self::motion_exact).
    fn motion_valid_at(&self, a: &[f64], b: &[f64], step: f64, checks: &mut u64) -> Option<bool> {
        let _ = (step, checks);
        self.motion_exact(a, b)
    }

    /// Whether [`motion_valid_at`](Self::motion_valid_at) checks the end `b` itself whenever it
    /// answers (then the [`Problem`] checks only that `b` is within its bounds first, not `b`'s
    /// validity a second time). The default: no.
    fn motion_checks_end(&self) -> bool {
        false
    }
}

impl AxisBox {
    /// Whether the segment from `a` to `b` touches the box (slab test, boundary included).
    pub fn meets_segment(&self, a: &[f64], b: &[f64]) -> bool {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for i in 0..self.lo.len() {
            let d = b[i] - a[i];
            if d == 0.0 {
                if a[i] < self.lo[i] || a[i] > self.hi[i] {
                    return false;
                }
                continue;
            }
            let (mut lo, mut hi) = ((self.lo[i] - a[i]) / d, (self.hi[i] - a[i]) / d);
            if lo > hi {
                std::mem::swap(&mut lo, &mut hi);
            }
            t0 = t0.max(lo);
            t1 = t1.min(hi);
            if t0 > t1 {
                return false;
            }
        }
        true
    }
}

/// A point robot among closed axis-aligned boxes: a state is invalid inside (or on) a box.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxWorld {
    dimension: usize,
    obstacles: Vec<(String, AxisBox)>,
}

impl BoxWorld {
    /// An empty world of `dimension` coordinates.
    pub fn new(dimension: usize) -> Self {
        BoxWorld { dimension, obstacles: Vec::new() }
    }

    /// Adds the box `obstacle` named `name`.
    ///
    /// # Errors
    /// [`Error::Dimension`] for a box of another dimension.
    pub fn with_obstacle(mut self, name: impl Into<String>, obstacle: AxisBox) -> Result<Self> {
        let name = name.into();
        if obstacle.dimension() != self.dimension {
            return Err(Error::Dimension {
                what: format!("obstacle \"{name}\""),
                expected: self.dimension,
                found: obstacle.dimension(),
            });
        }
        self.obstacles.push((name, obstacle));
        Ok(self)
    }

    /// The obstacles, with their names.
    pub fn obstacles(&self) -> &[(String, AxisBox)] {
        &self.obstacles
    }
}

impl StateValidity for BoxWorld {
    fn is_valid(&self, q: &[f64]) -> bool {
        !self.obstacles.iter().any(|(_, b)| b.contains(q))
    }

    fn why_invalid(&self, q: &[f64]) -> String {
        match self.obstacles.iter().find(|(_, b)| b.contains(q)) {
            Some((name, _)) => format!("inside obstacle \"{name}\""),
            None => "valid".into(),
        }
    }

    /// Exact: a segment is free when it meets no box.
    fn motion_exact(&self, a: &[f64], b: &[f64]) -> Option<bool> {
        Some(!self.obstacles.iter().any(|(_, o)| o.meets_segment(a, b)))
    }
}

/// A world's validity with its exact motion check hidden: motions are checked state by state
/// at the problem's resolution, as OMPL's discrete motion validator does (for comparisons, and
/// to test an exact check against dense sampling).
#[derive(Debug, Clone)]
pub struct Discretized<V>(pub V);

impl<V: StateValidity> StateValidity for Discretized<V> {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.0.is_valid(q)
    }

    fn why_invalid(&self, q: &[f64]) -> String {
        self.0.why_invalid(q)
    }
}

/// The default motion resolution: a motion is checked every 0.002 × the bounds' diagonal.
pub const DEFAULT_RESOLUTION: f64 = 0.002;

/// A planning problem: the bounds, the validity, a start and a goal, and the step at which a
/// motion (the straight segment between two states) is checked.
pub struct Problem<V> {
    bounds: AxisBox,
    validity: V,
    start: Vec<f64>,
    goal: Vec<f64>,
    step: f64,
}

/// `x` as Rust prints it, or in exponent form when that is long (1e300, not 301 digits).
fn short(x: f64) -> String {
    if x.abs() < 1e15 { format!("{x}") } else { format!("{x:e}") }
}

impl<V: StateValidity> Problem<V> {
    /// The problem of going from `start` to `goal` inside `bounds` through states `validity`
    /// accepts, motions checked every `resolution` × the bounds' diagonal
    /// ([`DEFAULT_RESOLUTION`] is 0.002).
    ///
    /// # Errors
    /// [`Error::Dimension`] / [`Error::NotFinite`] for a start or goal of the wrong length or
    /// with a non-finite entry, [`Error::InvalidEndpoint`] for one outside the bounds or not
    /// valid, [`Error::Invalid`] for a resolution outside (0, 1] or bounds of zero extent.
    pub fn new(
        bounds: AxisBox,
        validity: V,
        start: Vec<f64>,
        goal: Vec<f64>,
        resolution: f64,
    ) -> Result<Self> {
        if !(resolution > 0.0 && resolution <= 1.0) {
            return Err(Error::Invalid {
                what: "resolution".into(),
                reason: format!(
                    "must be in (0, 1] (a fraction of the bounds' diagonal), got {resolution}"
                ),
            });
        }
        let diagonal = bounds.diagonal();
        if !(diagonal > 0.0 && diagonal.is_finite()) {
            return Err(Error::Invalid {
                what: "bounds".into(),
                reason: format!("their diagonal must be positive and finite, got {diagonal}"),
            });
        }
        for (which, q) in [("start", &start), ("goal", &goal)] {
            if q.len() != bounds.dimension() {
                return Err(Error::Dimension {
                    what: which.into(),
                    expected: bounds.dimension(),
                    found: q.len(),
                });
            }
            check_finite(which, q)?;
            if let Some((i, x)) = bounds.outside(q) {
                return Err(Error::InvalidEndpoint {
                    which,
                    state: q.clone(),
                    reason: format!(
                        "coordinate {i} = {} is outside the bounds [{}, {}]",
                        short(x),
                        short(bounds.lo()[i]),
                        short(bounds.hi()[i])
                    ),
                });
            }
            if !validity.is_valid(q) {
                return Err(Error::InvalidEndpoint {
                    which,
                    state: q.clone(),
                    reason: validity.why_invalid(q),
                });
            }
        }
        Ok(Problem { step: resolution * diagonal, bounds, validity, start, goal })
    }

    /// The bounds.
    pub fn bounds(&self) -> &AxisBox {
        &self.bounds
    }

    /// The validity.
    pub fn validity(&self) -> &V {
        &self.validity
    }

    /// The start state.
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// The goal state.
    pub fn goal(&self) -> &[f64] {
        &self.goal
    }

    /// The number of coordinates.
    pub fn dimension(&self) -> usize {
        self.bounds.dimension()
    }

    /// The distance between checked states along a motion (in the space's units).
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Whether `q` is inside the bounds and valid.
    pub fn state_valid(&self, q: &[f64]) -> bool {
        self.bounds.contains(q) && self.validity.is_valid(q)
    }

    /// Whether the straight motion from `a` to `b` is valid: exactly when the validity can tell
    /// ([`StateValidity::motion_exact`], e.g. a [`BoxWorld`]) or in one batched call
    /// ([`StateValidity::motion_valid_at`], e.g. a [`RobotWorld`](crate::robot::RobotWorld)), else `b` and the states between
    /// them at most [`step`](Self::step) apart, checked coarse to fine (the midpoint first,
    /// then the quarters, …, as OMPL's discrete motion validator), so a blocked motion fails
    /// early — an obstacle a step thick across the motion is always found. `a` is taken as
    /// valid. `scratch`: len [`dimension`](Self::dimension). Counts each state
    /// checked in `checks`.
    pub fn motion_valid(
        &self,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        checks: &mut u64,
    ) -> bool {
        if self.validity.motion_checks_end() {
            if !self.bounds.contains(b) {
                return false;
            }
        } else {
            *checks += 1;
            if !self.state_valid(b) {
                return false;
            }
        }
        // Both ends inside the (convex) bounds: so is the segment; the world may know the rest.
        if let Some(free) = self.validity.motion_valid_at(a, b, self.step, checks) {
            return free;
        }
        let length = distance(a, b);
        let segments = (length / self.step).ceil();
        if !(segments.is_finite()) || segments < 2.0 {
            return segments.is_finite();
        }
        // A motion of more than 2^32 steps is not checked densely: refuse it.
        if segments > u32::MAX as f64 {
            return false;
        }
        let n = segments as u64;
        // Bisection order over the interior points i/n, 0 < i < n: the dyadic fractions j / 2^b
        // (2^b ≥ n) in van der Corput order — 1/2, 1/4, 3/4, 1/8, … — each mapped to the grid
        // point below it, i = ⌊j·n / 2^b⌋, and taken at its first j only, so every grid point is
        // checked exactly once and the midpoint first.
        let bits = 64 - (n - 1).leading_zeros();
        let grid = |j: u64| ((u128::from(j) * u128::from(n)) >> bits) as u64;
        for k in 1..(1u64 << bits) {
            let j = k.reverse_bits() >> (64 - bits);
            let i = grid(j);
            if i == 0 || grid(j - 1) == i {
                continue;
            }
            let t = i as f64 / n as f64;
            for ((s, x), y) in scratch.iter_mut().zip(a).zip(b) {
                *s = x + t * (y - x);
            }
            *checks += 1;
            if !self.state_valid(scratch) {
                return false;
            }
        }
        true
    }

    /// Whether every motion of `path` is valid and its first state is the start and its last
    /// the goal: the dense re-check every returned path passes.
    pub fn path_valid(&self, path: &[Vec<f64>]) -> bool {
        self.path_valid_but(path, |_, _| false)
    }

    /// [`path_valid`](Self::path_valid) with the motions `checked` says were checked whole at
    /// this problem's resolution already (their ends valid too) left out.
    pub(crate) fn path_valid_but(
        &self,
        path: &[Vec<f64>],
        checked: impl Fn(&[f64], &[f64]) -> bool,
    ) -> bool {
        let mut scratch = vec![0.0; self.dimension()];
        let mut checks = 0;
        path.first().is_some_and(|s| s.as_slice() == self.start.as_slice())
            && path.last().is_some_and(|g| g.as_slice() == self.goal.as_slice())
            && path.iter().all(|q| q.len() == self.dimension())
            // The other states are checked as the ends of their motions.
            && self.state_valid(&path[0])
            && path.windows(2).all(|w| {
                checked(&w[0], &w[1]) || self.motion_valid(&w[0], &w[1], &mut scratch, &mut checks)
            })
    }
}

/// The Euclidean distance between `a` and `b`.
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// The length of `path`: the sum of its segments' Euclidean lengths.
pub fn path_length(path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| distance(&w[0], &w[1])).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world() -> Problem<Discretized<BoxWorld>> {
        let bounds = AxisBox::new("bounds", vec![0.0, 0.0], vec![10.0, 10.0]).unwrap();
        let wall = AxisBox::new("obstacle \"wall\"", vec![4.0, 0.0], vec![6.0, 9.0]).unwrap();
        let world = BoxWorld::new(2).with_obstacle("wall", wall).unwrap();
        Problem::new(bounds, Discretized(world), vec![1.0, 1.0], vec![9.0, 1.0], DEFAULT_RESOLUTION)
            .unwrap()
    }

    #[test]
    fn motions_are_checked_densely_coarse_to_fine() {
        let p = world();
        let mut scratch = vec![0.0; 2];
        let mut checks = 0;
        // Through the wall: refused, the midpoint (5, 1) is in it: 2 checks (end, midpoint).
        assert!(!p.motion_valid(&[1.0, 1.0], &[9.0, 1.0], &mut scratch, &mut checks));
        assert_eq!(checks, 2);
        // Over the wall: every step checked. 8 / 0.02828 → 283 segments: 283 states.
        checks = 0;
        assert!(p.motion_valid(&[1.0, 9.5], &[9.0, 9.5], &mut scratch, &mut checks));
        assert_eq!(checks, (8.0 / p.step()).ceil() as u64);
        // Checked states are at most a step apart, so an obstacle a step thick across the motion
        // is always found; a thinner one can fall between two of them.
        let sliver = |width: f64| {
            let thin = AxisBox::new("sliver", vec![5.0, 0.0], vec![5.0 + width, 10.0]).unwrap();
            let world = BoxWorld::new(2).with_obstacle("sliver", thin).unwrap();
            let q = Problem::new(
                p.bounds().clone(),
                Discretized(world),
                vec![1.0, 1.0],
                vec![9.0, 1.0],
                DEFAULT_RESOLUTION,
            )
            .unwrap();
            let mut scratch = vec![0.0; 2];
            (0..100)
                .filter(|&k| {
                    let y = 0.1 * f64::from(k);
                    let mut checks = 0;
                    !q.motion_valid(
                        &[1.0 + 0.001 * f64::from(k), y],
                        &[9.0, y],
                        &mut scratch,
                        &mut checks,
                    )
                })
                .count()
        };
        assert_eq!(sliver(p.step()), 100);
        assert!(sliver(0.3 * p.step()) < 100);
        // Paths: start to goal over the wall is valid; through it is not.
        let over = vec![vec![1.0, 1.0], vec![1.0, 9.5], vec![9.0, 9.5], vec![9.0, 1.0]];
        assert!(p.path_valid(&over));
        assert!(!p.path_valid(&[vec![1.0, 1.0], vec![9.0, 1.0]]));
        assert!(!p.path_valid(&over[1..]));
        assert!((path_length(&over) - 25.0).abs() < 1e-12);
    }

    #[test]
    fn exact_segment_checks_agree_with_dense_sampling() {
        use linkwork_geometry::random::Rng;
        let mut rng = Rng::seed_from_u64(9);
        let bounds = AxisBox::new("bounds", vec![0.0; 3], vec![1.0; 3]).unwrap();
        let (mut blocked, mut free) = (0, 0);
        for case in 0..400 {
            let lo: Vec<f64> = (0..3).map(|_| rng.uniform_range(0.2, 0.6)).collect();
            let hi: Vec<f64> = lo.iter().map(|l| l + rng.uniform_range(0.1, 0.4)).collect();
            let world =
                BoxWorld::new(3).with_obstacle("o", AxisBox::new("o", lo, hi).unwrap()).unwrap();
            let a: Vec<f64> = (0..3).map(|_| rng.uniform()).collect();
            let b: Vec<f64> = (0..3).map(|_| rng.uniform()).collect();
            if !world.is_valid(&a) || !world.is_valid(&b) {
                continue;
            }
            let exact =
                Problem::new(bounds.clone(), world.clone(), a.clone(), b.clone(), 0.002).unwrap();
            let dense =
                Problem::new(bounds.clone(), Discretized(world), a.clone(), b.clone(), 1e-5)
                    .unwrap();
            let (mut s, mut c) = (vec![0.0; 3], 0);
            let e = exact.motion_valid(&a, &b, &mut s, &mut c);
            let d = dense.motion_valid(&a, &b, &mut s, &mut c);
            // Sampling 1e-5 apart agrees with the slab test on every case here (it could only
            // miss a corner thinner than its step, never block a free motion).
            assert_eq!(e, d, "case {case}: exact says free = {e}, sampling {d}");
            if e {
                free += 1;
            } else {
                blocked += 1;
            }
        }
        assert!(blocked > 50 && free > 50, "{blocked} blocked, {free} free");
    }

    #[test]
    fn bad_problems_are_named() {
        let bounds = AxisBox::new("bounds", vec![0.0, 0.0], vec![10.0, 10.0]).unwrap();
        let wall = AxisBox::new("w", vec![4.0, 0.0], vec![6.0, 9.0]).unwrap();
        let world = BoxWorld::new(2).with_obstacle("wall", wall).unwrap();
        let new = |s: Vec<f64>, g: Vec<f64>, r: f64| {
            Problem::new(bounds.clone(), world.clone(), s, g, r).err().unwrap().to_string()
        };
        assert!(new(vec![5.0, 5.0], vec![9.0, 1.0], 0.002).contains("inside obstacle \"wall\""));
        assert!(
            new(vec![1.0, 1.0], vec![11.0, 1.0], 0.002)
                .contains("goal [11.0, 1.0] is not valid: coordinate 0 = 11 is outside")
        );
        assert!(new(vec![1.0], vec![9.0, 1.0], 0.002).contains("start has 1 values, expected 2"));
        assert!(new(vec![1.0, f64::NAN], vec![9.0, 1.0], 0.002).contains("start[1] is not finite"));
        assert!(new(vec![1.0, 1.0], vec![9.0, 1.0], 0.0).contains("resolution"));
        assert!(
            AxisBox::new("bounds", vec![0.0, 1.0], vec![1.0, 0.0])
                .unwrap_err()
                .to_string()
                .contains("lo[1] = 1 is above hi[1] = 0")
        );
        assert!(BoxWorld::new(3).with_obstacle("w", bounds.clone()).is_err());
    }
}
