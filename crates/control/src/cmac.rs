//! Learning function approximators of the notes' last part: the CMAC (Albus' Cerebellar Model
//! Articulation Controller) and the B-spline network, its "ideal implementation".
//!
//! Both map an input `x` (a box of `ℝ^d`) to outputs `y ∈ ℝ^m` as a weighted sum over a few
//! *active* cells or basis functions near `x`, so that training on one sample changes the map
//! only near it (local generalisation), and both learn by the LMS rule online, one sample at a
//! time, without allocation.
//!
//! - [`Cmac`]: the two mappings `f: S → A` (the input quantised into `ρ` overlapping tilings,
//!   one active cell per tiling) and `g: A → P` (the output as the sum of the active cells'
//!   weights). Cells live in a dense table or, for large input spaces, are hashed into a fixed
//!   memory. The output is piecewise constant on the quantisation grid.
//! - [`BSplineNetwork`]: tensor-product B-splines of order `k` on a uniform grid; the output is
//!   `Σ w_i N_i(x)`, a `C^{k−2}` spline, with `k^d` active basis functions summing to one.
//!
//! Outside their input box both output 0 and do not learn: they know nothing there.

use crate::error::{Error, Result};

/// Where a [`Cmac`] keeps its weights.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CmacMemory {
    /// One weight per cell of every tiling (exact; its size grows as the resolution to the
    /// power of the input dimension).
    Dense,
    /// Cells hashed into this many weights (collisions share a weight, as in Albus' design).
    Hashed(usize),
}

/// The largest table a [`Cmac`] or [`BSplineNetwork`] allocates (weights × outputs).
pub const MAX_WEIGHTS: usize = 1 << 26;

/// A CMAC with `d` inputs and `m` outputs (see the [module docs](self)).
#[derive(Debug, Clone)]
pub struct Cmac {
    lower: Vec<f64>,
    upper: Vec<f64>,
    resolution: usize,
    tilings: usize,
    memory: CmacMemory,
    /// Cells per tiling along each input (dense memory).
    cells: Vec<usize>,
    /// Cells per tiling in all (dense memory).
    per_tiling: usize,
    outputs: usize,
    learning_rate: f64,
    weights: Vec<f64>,
    /// The active weight addresses of the last lookup, one per tiling, each with weight 1.
    active: Vec<(usize, f64)>,
    quantised: Vec<usize>,
}

fn check_box(lower: &[f64], upper: &[f64]) -> Result<()> {
    if lower.is_empty() || lower.len() != upper.len() {
        return Err(Error::Dimension {
            what: "upper bounds".into(),
            expected: lower.len().max(1),
            found: upper.len(),
        });
    }
    for (i, (l, u)) in lower.iter().zip(upper).enumerate() {
        if !(l.is_finite() && u.is_finite() && l < u) {
            return Err(Error::Invalid {
                what: format!("input box [{i}]"),
                reason: format!("needs finite lower < upper, got [{l}, {u}]"),
            });
        }
    }
    Ok(())
}

fn check_rate(rate: f64) -> Result<()> {
    if !(rate.is_finite() && rate > 0.0 && rate <= 1.0) {
        return Err(Error::Invalid {
            what: "learning rate".into(),
            reason: format!("must be in (0, 1], got {rate}"),
        });
    }
    Ok(())
}

fn check_vector(what: &str, x: &[f64], expected: usize) -> Result<()> {
    if x.len() != expected {
        return Err(Error::Dimension { what: what.into(), expected, found: x.len() });
    }
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(Error::NotFinite { what: format!("{what}[{i}]"), value: x[i] });
    }
    Ok(())
}

/// The checks of a lookup: `x` of `inputs` finite values, `y` of `outputs` values.
fn check_output(what: &str, y: &[f64], inputs: usize, x: &[f64], outputs: usize) -> Result<()> {
    check_vector("x", x, inputs)?;
    if y.len() != outputs {
        return Err(Error::Dimension { what: what.into(), expected: outputs, found: y.len() });
    }
    Ok(())
}

/// `y += Σ b_i w_i` over the active `(address, b_i)` pairs (each address the first of `y.len()`
/// consecutive weights).
fn weighted_output(weights: &[f64], active: &[(usize, f64)], y: &mut [f64]) {
    let m = y.len();
    for &(a, b) in active {
        for (o, w) in y.iter_mut().zip(&weights[a..a + m]) {
            *o += b * w;
        }
    }
}

/// One normalised LMS step towards `target` over the active `(address, b_i)` pairs:
/// `w_i += β e b_i / Σ b_j²` per output, which removes the fraction β of the error at this
/// input. Returns the largest |error| before the step.
fn normalised_lms(weights: &mut [f64], active: &[(usize, f64)], target: &[f64], rate: f64) -> f64 {
    let norm: f64 = active.iter().map(|(_, b)| b * b).sum();
    let mut largest = 0.0f64;
    for (o, t) in target.iter().enumerate() {
        let y: f64 = active.iter().map(|&(a, b)| b * weights[a + o]).sum();
        let e = t - y;
        largest = largest.max(e.abs());
        let step = rate * e / norm;
        for &(a, b) in active {
            weights[a + o] += step * b;
        }
    }
    largest
}

/// The mix of splitmix64: a well-spread 64-bit hash step.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl Cmac {
    /// A CMAC over the input box `[lower, upper]` (one pair per input), each input quantised
    /// into `resolution` intervals, `tilings` (the generalisation `ρ`) overlapping tilings of
    /// cells `ρ` intervals wide, `outputs` outputs, the LMS rate `learning_rate` ∈ (0, 1] (the
    /// fraction of a sample's error corrected by one training step), weights starting at 0.
    ///
    /// Tiling `k` is displaced along input `i` by `k·(2i + 1) mod ρ` intervals (the
    /// displacement that spreads the tilings' cell corners evenly in several dimensions).
    ///
    /// # Errors
    /// [`Error::Invalid`] for an empty or inverted box, a resolution or tiling count of zero
    /// (or more tilings than intervals), no outputs, a learning rate outside (0, 1], or a
    /// table above [`MAX_WEIGHTS`] (use [`CmacMemory::Hashed`]).
    pub fn new(
        lower: &[f64],
        upper: &[f64],
        resolution: usize,
        tilings: usize,
        outputs: usize,
        memory: CmacMemory,
        learning_rate: f64,
    ) -> Result<Self> {
        check_box(lower, upper)?;
        check_rate(learning_rate)?;
        let invalid =
            |what: &str, reason: String| Err(Error::Invalid { what: what.into(), reason });
        if resolution == 0 {
            return invalid("resolution", "needs at least 1 interval per input".into());
        }
        if tilings == 0 || tilings > resolution {
            return invalid(
                "tilings",
                format!("needs 1 ≤ ρ ≤ resolution = {resolution}, got {tilings}"),
            );
        }
        if outputs == 0 {
            return invalid("outputs", "needs at least one output".into());
        }
        let d = lower.len();
        // A tiling displaced by up to ρ − 1 intervals needs one cell more than ⌈resolution/ρ⌉.
        let per_input = resolution / tilings + 2;
        let cells = vec![per_input; d];
        let per_tiling = cells.iter().try_fold(1usize, |a, &c| a.checked_mul(c));
        let size = match memory {
            CmacMemory::Dense => per_tiling.and_then(|p| p.checked_mul(tilings)),
            CmacMemory::Hashed(0) => {
                return invalid("hashed memory", "needs at least 1 weight".into());
            }
            CmacMemory::Hashed(n) => Some(n),
        };
        let total = size.and_then(|s| s.checked_mul(outputs)).filter(|&t| t <= MAX_WEIGHTS);
        let Some(total) = total else {
            return invalid(
                "memory",
                format!(
                    "a dense table of {d} inputs at {resolution} intervals and {tilings} tilings \
                     exceeds {MAX_WEIGHTS} weights; use CmacMemory::Hashed"
                ),
            );
        };
        Ok(Cmac {
            lower: lower.to_vec(),
            upper: upper.to_vec(),
            resolution,
            tilings,
            memory,
            per_tiling: per_tiling.unwrap_or(0),
            cells,
            outputs,
            learning_rate,
            weights: vec![0.0; total],
            active: vec![(0, 1.0); tilings],
            quantised: vec![0; d],
        })
    }

    /// The number of weights (cells × outputs).
    pub fn weights(&self) -> usize {
        self.weights.len()
    }

    /// Finds the active cells of `x`; false outside the input box.
    fn activate(&mut self, x: &[f64]) -> bool {
        for (i, ((xi, l), u)) in x.iter().zip(&self.lower).zip(&self.upper).enumerate() {
            if xi < l || xi > u {
                return false;
            }
            let s = ((xi - l) / (u - l) * self.resolution as f64) as usize;
            self.quantised[i] = s.min(self.resolution - 1);
        }
        let rho = self.tilings;
        for k in 0..rho {
            let address = match self.memory {
                CmacMemory::Dense => {
                    let mut a = 0;
                    for (i, (&s, &n)) in self.quantised.iter().zip(&self.cells).enumerate() {
                        let shift = (k * (2 * i + 1)) % rho;
                        a = a * n + (s + shift) / rho;
                    }
                    k * self.per_tiling + a
                }
                CmacMemory::Hashed(size) => {
                    let mut h = mix(k as u64 ^ 0x9e37_79b9_7f4a_7c15);
                    for (i, &s) in self.quantised.iter().enumerate() {
                        let shift = (k * (2 * i + 1)) % rho;
                        h = mix(h ^ ((s + shift) / rho) as u64);
                    }
                    (h % size as u64) as usize
                }
            };
            self.active[k] = (address * self.outputs, 1.0);
        }
        true
    }

    /// The outputs at `x` into `y` (len m): the sum of the active cells' weights; 0 outside the
    /// input box.
    ///
    /// # Errors
    /// [`Error::Dimension`] for wrong lengths, [`Error::NotFinite`] naming a NaN or infinite
    /// input.
    pub fn predict(&mut self, x: &[f64], y: &mut [f64]) -> Result<()> {
        check_output("y", y, self.lower.len(), x, self.outputs)?;
        y.fill(0.0);
        if self.activate(x) {
            weighted_output(&self.weights, &self.active, y);
        }
        Ok(())
    }

    /// One LMS step towards `target` (len m) at `x`: each active weight moves by
    /// `β (target − y) / ρ`. Returns the largest |error| before the step (0 outside the box,
    /// where nothing is learnt).
    ///
    /// # Errors
    /// As [`predict`](Self::predict), and for a NaN or infinite target.
    pub fn train(&mut self, x: &[f64], target: &[f64]) -> Result<f64> {
        check_vector("target", target, self.outputs)?;
        check_vector("x", x, self.lower.len())?;
        if !self.activate(x) {
            return Ok(0.0);
        }
        // With every active weight 1, the normalised step β e / Σ 1² is β e / ρ.
        Ok(normalised_lms(&mut self.weights, &self.active, target, self.learning_rate))
    }
}

/// The `k` non-zero uniform B-splines of order `k` at local coordinate `u ∈ [0, 1)` of an
/// interval, first the one that started `k − 1` intervals earlier: Cox–de Boor on unit knots,
/// `b_r^(m) = ((u + m − 1 − r) b_{r−1}^(m−1) + (r + 1 − u) b_r^(m−1)) / (m − 1)`.
fn uniform_basis(u: f64, out: &mut [f64]) {
    let k = out.len();
    out.fill(0.0);
    out[0] = 1.0;
    for m in 2..=k {
        let inv = 1.0 / (m - 1) as f64;
        for r in (0..m).rev() {
            let left = if r > 0 { (u + (m - 1 - r) as f64) * out[r - 1] } else { 0.0 };
            let right = if r < m - 1 { (r as f64 + 1.0 - u) * out[r] } else { 0.0 };
            out[r] = (left + right) * inv;
        }
    }
}

/// A B-spline network: tensor-product uniform B-splines of order `k` (degree `k − 1`) on a grid
/// over the input box, `m` outputs (see the [module docs](self)).
#[derive(Debug, Clone)]
pub struct BSplineNetwork {
    lower: Vec<f64>,
    upper: Vec<f64>,
    intervals: Vec<usize>,
    order: usize,
    outputs: usize,
    learning_rate: f64,
    weights: Vec<f64>,
    /// Basis functions per input (intervals + order − 1).
    functions: Vec<usize>,
    /// Per input: the first active function and the `order` basis values.
    first: Vec<usize>,
    basis: Vec<f64>,
    /// The active tensor-product weights' addresses and values.
    active: Vec<(usize, f64)>,
}

impl BSplineNetwork {
    /// A network over `[lower, upper]` with `intervals[i]` uniform intervals along input `i`,
    /// B-splines of order `order` (2: piecewise linear, 4: cubic), `outputs` outputs and the
    /// normalised LMS rate `learning_rate` ∈ (0, 1]; weights start at 0.
    ///
    /// # Errors
    /// [`Error::Invalid`] for an empty or inverted box, zero intervals, an order of 0 or above
    /// 8, no outputs, a learning rate outside (0, 1], or more than [`MAX_WEIGHTS`] weights;
    /// [`Error::Dimension`] when `intervals` does not have one entry per input.
    pub fn new(
        lower: &[f64],
        upper: &[f64],
        intervals: &[usize],
        order: usize,
        outputs: usize,
        learning_rate: f64,
    ) -> Result<Self> {
        check_box(lower, upper)?;
        check_rate(learning_rate)?;
        let d = lower.len();
        if intervals.len() != d {
            return Err(Error::Dimension {
                what: "intervals".into(),
                expected: d,
                found: intervals.len(),
            });
        }
        let invalid =
            |what: &str, reason: String| Err(Error::Invalid { what: what.into(), reason });
        if let Some(i) = intervals.iter().position(|&n| n == 0) {
            return invalid(&format!("intervals[{i}]"), "needs at least 1 interval".into());
        }
        if !(1..=8).contains(&order) {
            return invalid("order", format!("must be in 1..=8 (degree order − 1), got {order}"));
        }
        if outputs == 0 {
            return invalid("outputs", "needs at least one output".into());
        }
        let functions: Vec<usize> = intervals.iter().map(|n| n + order - 1).collect();
        let active = order.checked_pow(d as u32).filter(|&a| a <= MAX_WEIGHTS);
        let total = functions
            .iter()
            .try_fold(outputs, |a, &f| a.checked_mul(f))
            .filter(|&t| t <= MAX_WEIGHTS);
        let (Some(total), Some(active)) = (total, active) else {
            return invalid("size", format!("more than {MAX_WEIGHTS} weights"));
        };
        Ok(BSplineNetwork {
            lower: lower.to_vec(),
            upper: upper.to_vec(),
            intervals: intervals.to_vec(),
            order,
            outputs,
            learning_rate,
            weights: vec![0.0; total],
            functions,
            first: vec![0; d],
            basis: vec![0.0; d * order],
            active: vec![(0, 0.0); active],
        })
    }

    /// The number of weights (basis functions × outputs).
    pub fn weights(&self) -> usize {
        self.weights.len()
    }

    /// Fills the active functions of `x`; false outside the box.
    fn activate(&mut self, x: &[f64]) -> bool {
        let k = self.order;
        for (i, xi) in x.iter().enumerate() {
            let (l, u, n) = (self.lower[i], self.upper[i], self.intervals[i]);
            if *xi < l || *xi > u {
                return false;
            }
            let s = (xi - l) / (u - l) * n as f64;
            let j = (s as usize).min(n - 1);
            self.first[i] = j;
            uniform_basis(s - j as f64, &mut self.basis[i * k..(i + 1) * k]);
        }
        // The tensor product: counter over k^d combinations.
        let d = x.len();
        for (c, slot) in self.active.iter_mut().enumerate() {
            let (mut rest, mut address, mut value) = (c, 0usize, 1.0);
            for i in 0..d {
                let r = rest % k;
                rest /= k;
                address = address * self.functions[i] + self.first[i] + r;
                value *= self.basis[i * k + r];
            }
            *slot = (address * self.outputs, value);
        }
        true
    }

    /// The outputs at `x` into `y` (len m); 0 outside the box.
    ///
    /// # Errors
    /// [`Error::Dimension`] for wrong lengths, [`Error::NotFinite`] naming a NaN or infinite
    /// input.
    pub fn predict(&mut self, x: &[f64], y: &mut [f64]) -> Result<()> {
        check_output("y", y, self.lower.len(), x, self.outputs)?;
        y.fill(0.0);
        if self.activate(x) {
            weighted_output(&self.weights, &self.active, y);
        }
        Ok(())
    }

    /// One normalised LMS step towards `target` at `x`: `w_i += β e N_i(x) / Σ N_j(x)²`, which
    /// removes the fraction β of the error at `x`. Returns the largest |error| before the step
    /// (0 outside the box).
    ///
    /// # Errors
    /// As [`predict`](Self::predict), and for a NaN or infinite target.
    pub fn train(&mut self, x: &[f64], target: &[f64]) -> Result<f64> {
        check_vector("target", target, self.outputs)?;
        check_vector("x", x, self.lower.len())?;
        if !self.activate(x) {
            return Ok(0.0);
        }
        Ok(normalised_lms(&mut self.weights, &self.active, target, self.learning_rate))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{PI, TAU};

    /// What the sine test needs of an approximator with one input and one output.
    trait Learner {
        fn learn(&mut self, x: f64, t: f64);
        fn at(&mut self, x: f64) -> f64;
    }

    impl Learner for Cmac {
        fn learn(&mut self, x: f64, t: f64) {
            self.train(&[x], &[t]).unwrap();
        }
        fn at(&mut self, x: f64) -> f64 {
            let mut y = [0.0];
            self.predict(&[x], &mut y).unwrap();
            y[0]
        }
    }

    impl Learner for BSplineNetwork {
        fn learn(&mut self, x: f64, t: f64) {
            self.train(&[x], &[t]).unwrap();
        }
        fn at(&mut self, x: f64) -> f64 {
            let mut y = [0.0];
            self.predict(&[x], &mut y).unwrap();
            y[0]
        }
    }

    /// Trains on 256 evenly spaced samples of sin on [0, 2π] in a scrambled order for `epochs`
    /// epochs; returns the RMS error on 1000 other points of [0, 2π].
    fn learn_sine(net: &mut impl Learner, epochs: usize) -> f64 {
        let n = 256;
        for _ in 0..epochs {
            // A fixed scramble: 97 is coprime with 256.
            for k in 0..n {
                let x = ((k * 97) % n) as f64 / (n - 1) as f64 * TAU;
                net.learn(x, x.sin());
            }
        }
        let m = 1000;
        let sum: f64 = (0..m)
            .map(|k| {
                let x = (k as f64 + 0.5) / m as f64 * TAU;
                (net.at(x) - x.sin()).powi(2)
            })
            .sum();
        (sum / m as f64).sqrt()
    }

    #[test]
    fn a_cmac_learns_sine_within_five_epochs_and_knows_nothing_outside() {
        let mut cmac = Cmac::new(&[-PI], &[3.0 * PI], 512, 16, 1, CmacMemory::Dense, 0.5).unwrap();
        let mut y = [0.0];
        let rms = learn_sine(&mut cmac, 5);
        eprintln!("CMAC (512 intervals, ρ = 16): RMS {rms:.4} after 5 epochs");
        assert!(rms < 0.02, "{rms}");
        // Untrained parts of the box, beyond the tilings' reach (ρ intervals of 4π/512), and
        // outside the box.
        for x in [-2.5, -1.0, 8.0, 9.0, -10.0, 20.0] {
            cmac.predict(&[x], &mut y).unwrap();
            assert_eq!(y[0], 0.0, "at {x}");
        }
        // The positive control: inside the support it is not 0.
        cmac.predict(&[PI / 2.0], &mut y).unwrap();
        assert!((y[0] - 1.0).abs() < 0.05, "{}", y[0]);
    }

    #[test]
    fn a_hashed_cmac_learns_a_two_input_map() {
        let f = |x: f64, y: f64| (x * y).sin() + 0.5 * x;
        // 64 intervals and ρ = 8 give 8 · 10² = 800 cells for 1 600 samples: more cells than
        // samples would leave the untrained cells between samples to chance (the minimum-norm
        // LMS solution), the CMAC's classic over-parameterisation.
        let mut cmac =
            Cmac::new(&[0.0, 0.0], &[2.0, 2.0], 64, 8, 1, CmacMemory::Hashed(16384), 0.5).unwrap();
        for _ in 0..20 {
            for i in 0..40 {
                for j in 0..40 {
                    let (x, y) = (((i * 7) % 40) as f64 / 20.0, ((j * 11) % 40) as f64 / 20.0);
                    cmac.train(&[x, y], &[f(x, y)]).unwrap();
                }
            }
        }
        let mut out = [0.0];
        let (mut sum, mut count) = (0.0, 0);
        for i in 0..30 {
            for j in 0..30 {
                let (x, y) = ((i as f64 + 0.5) / 15.0, (j as f64 + 0.5) / 15.0);
                cmac.predict(&[x, y], &mut out).unwrap();
                sum += (out[0] - f(x, y)).powi(2);
                count += 1;
            }
        }
        let rms = (sum / count as f64).sqrt();
        eprintln!("hashed 2-input CMAC (800 cells in 16 384 weights): RMS {rms:.4}");
        assert_eq!(count, 900);
        assert!(rms < 0.03, "{rms}");
    }

    #[test]
    fn uniform_b_splines_are_a_partition_of_unity_and_match_the_cubic_formula() {
        let mut b = [0.0; 4];
        for k in 0..=100 {
            let u = k as f64 / 100.0;
            uniform_basis(u, &mut b);
            let cubic = [
                (1.0 - u).powi(3) / 6.0,
                (3.0 * u.powi(3) - 6.0 * u * u + 4.0) / 6.0,
                (-3.0 * u.powi(3) + 3.0 * u * u + 3.0 * u + 1.0) / 6.0,
                u.powi(3) / 6.0,
            ];
            for r in 0..4 {
                assert!((b[r] - cubic[r]).abs() < 1e-15, "u = {u}, r = {r}");
            }
            assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn a_b_spline_network_learns_sine_smoothly() {
        let mut net = BSplineNetwork::new(&[-PI], &[3.0 * PI], &[64], 4, 1, 0.8).unwrap();
        let rms = learn_sine(&mut net, 5);
        eprintln!("B-spline network (64 cubic intervals): RMS {rms:.5} after 5 epochs");
        assert!(rms < 0.005, "{rms}");
        let mut y = [0.0];
        for x in [-2.5, 9.0, 20.0] {
            net.predict(&[x], &mut y).unwrap();
            assert_eq!(y[0], 0.0, "at {x}");
        }
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let err = |r: Result<Cmac>| r.err().unwrap().to_string();
        assert!(
            err(Cmac::new(&[0.0], &[0.0], 10, 2, 1, CmacMemory::Dense, 0.5))
                .contains("input box [0]")
        );
        assert!(
            err(Cmac::new(&[0.0], &[1.0], 10, 20, 1, CmacMemory::Dense, 0.5)).contains("tilings")
        );
        assert!(
            err(Cmac::new(&[0.0], &[1.0], 10, 2, 1, CmacMemory::Dense, 1.5))
                .contains("learning rate")
        );
        let huge = Cmac::new(&[0.0; 6], &[1.0; 6], 1000, 2, 1, CmacMemory::Dense, 0.5);
        assert!(err(huge).contains("CmacMemory::Hashed"));
        let mut c = Cmac::new(&[0.0], &[1.0], 10, 2, 1, CmacMemory::Dense, 0.5).unwrap();
        let e = c.train(&[f64::NAN], &[0.0]).unwrap_err().to_string();
        assert!(e.contains("x[0]"), "{e}");
        let e = c.predict(&[0.5, 0.5], &mut [0.0]).unwrap_err().to_string();
        assert!(e.contains("x has 2 values, expected 1"), "{e}");
        let e = BSplineNetwork::new(&[0.0], &[1.0], &[4], 9, 1, 0.5).unwrap_err().to_string();
        assert!(e.contains("order"), "{e}");
        let e =
            BSplineNetwork::new(&[0.0, 0.0], &[1.0, 1.0], &[4], 2, 1, 0.5).unwrap_err().to_string();
        assert!(e.contains("intervals"), "{e}");
    }
}
