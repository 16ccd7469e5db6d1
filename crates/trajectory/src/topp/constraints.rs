//! The stage constraints of [`TimeOptimal`](super::TimeOptimal): per grid interval, linear rows
//! in `(x_i, u_i)` that keep the velocity, acceleration and torque limits everywhere on it (see
//! the module docs of [`topp`](super)).

use linkwork_dynamics::{Data, gravity, rnea};

use super::TorqueLimits;
use crate::bezier::binomial;
use crate::error::{Error, Result};
use crate::polynomial::Polynomial;
use crate::trajectory::PolynomialPiece;

/// One linear constraint `α x + β u ≤ γ` of a stage.
#[derive(Clone, Copy, Debug)]
pub(super) struct Row {
    pub(super) alpha: f64,
    pub(super) beta: f64,
    pub(super) gamma: f64,
}

/// The path's pieces with their first derivatives.
pub(super) struct Geometry<'p> {
    pieces: &'p [PolynomialPiece],
    breaks: &'p [f64],
    /// Per piece and joint, `q′` (the rows shift it and derive `q″` from the shifted one).
    derivatives: Vec<Vec<Polynomial>>,
}

/// Scratch for the torque coefficients at one node: `q`, `q′`, `q″`, zeros, and `g(q)`,
/// `RNEA(q, 0, q′)`.
pub(super) struct Node {
    q: Vec<f64>,
    d1: Vec<f64>,
    d2: Vec<f64>,
    zero: Vec<f64>,
    c: Vec<f64>,
    a: Vec<f64>,
}

impl Node {
    pub(super) fn new(n: usize) -> Self {
        let zeros = || vec![0.0; n];
        Node { q: zeros(), d1: zeros(), d2: zeros(), zero: zeros(), c: zeros(), a: zeros() }
    }
}

impl<'p> Geometry<'p> {
    pub(super) fn new(pieces: &'p [PolynomialPiece], breaks: &'p [f64]) -> Self {
        let derivatives = pieces
            .iter()
            .map(|p| p.polynomials.iter().map(Polynomial::derivative).collect())
            .collect();
        Geometry { pieces, breaks, derivatives }
    }

    /// The piece holding `[s0, s1]` (a grid interval never straddles a join).
    pub(super) fn piece_for(&self, s0: f64, s1: f64) -> usize {
        crate::concatenation::piece_at(self.breaks, 0.5 * (s0 + s1))
    }

    /// The velocity and acceleration rows on `[s0, s1]` (see the module docs).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn kinematic_rows(
        &self,
        piece: usize,
        s0: f64,
        s1: f64,
        vmax: &[f64],
        amax: &[f64],
        scratch: &mut Scratch,
        rows: &mut Vec<Row>,
    ) {
        let local = s0 - self.pieces[piece].start;
        let delta = s1 - s0;
        let Scratch { d1, b, a, c, d, bernstein } = scratch;
        for (j, q1) in self.derivatives[piece].iter().enumerate() {
            // In σ = s − s0: q̈ = A(σ) u + B(σ) x_i, q̇² = C(σ) x_i + D(σ) u with
            // A = q′ + 2σ q″, B = q″, C = q′², D = 2σ q′².
            taylor_shift(q1.coefficients(), local, d1);
            b.clear();
            b.extend(d1.iter().enumerate().skip(1).map(|(k, x)| k as f64 * x));
            a.clear();
            a.extend_from_slice(d1);
            for (k, x) in b.iter().enumerate() {
                a[k + 1] += 2.0 * x;
            }
            c.clear();
            c.resize(2 * d1.len() - 1, 0.0);
            for (i, x) in d1.iter().enumerate() {
                for (k, y) in d1.iter().enumerate() {
                    c[i + k] += x * y;
                }
            }
            d.clear();
            d.push(0.0);
            d.extend(c.iter().map(|x| 2.0 * x));
            let v2 = vmax[j] * vmax[j];
            // The gridpoint's own velocity, exactly (it caps x directly).
            rows.push(Row { alpha: c[0], beta: 0.0, gamma: v2 });
            let velocity = hull(chord(c, delta, bernstein), chord(d, delta, bernstein));
            for (alpha, beta) in velocity {
                rows.push(Row { alpha, beta, gamma: v2 });
            }
            let acceleration = hull(chord(a, delta, bernstein), chord(b, delta, bernstein));
            for (beta, alpha) in acceleration {
                rows.push(Row { alpha, beta, gamma: amax[j] });
                rows.push(Row { alpha: -alpha, beta: -beta, gamma: amax[j] });
            }
        }
    }

    /// If some joint's gravity torque at `s` exceeds its limit (the robot cannot even hold still
    /// there), a reason naming it.
    pub(super) fn gravity_beyond(
        &self,
        piece: usize,
        s: f64,
        limits: &TorqueLimits<'_>,
        data: &mut Data,
        node: &mut Node,
    ) -> Option<String> {
        let local = s - self.pieces[piece].start;
        for (j, q) in self.pieces[piece].polynomials.iter().enumerate() {
            node.q[j] = q.eval(local);
        }
        let g = match gravity(limits.model, data, &node.q) {
            Ok(g) => g,
            Err(e) => return Some(format!("the gravity torque there cannot be computed: {e}")),
        };
        (0..g.len()).find(|&j| g[j].abs() > limits.max_torque[j]).map(|j| {
            format!(
                "joint {j} needs |τ| = {:.6} to hold still there (gravity), above its limit {}",
                g[j].abs(),
                limits.max_torque[j]
            )
        })
    }

    /// The torque rows on `[s0, s1]`: the torque's quadratic through both ends and the midpoint
    /// within the limits (see the module docs).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn torque_rows(
        &self,
        piece: usize,
        s0: f64,
        s1: f64,
        limits: &TorqueLimits<'_>,
        data: &mut Data,
        node: &mut Node,
        rows: &mut Vec<Row>,
    ) -> Result<()> {
        let n = node.q.len();
        let delta = s1 - s0;
        // The nodes in σ = s − s0: both ends, the midpoint, and a quarter point for the
        // third-difference estimate of the cubic remainder.
        let sigma = [0.0, 0.5 * delta, delta, 0.25 * delta];
        // τ_k = α x_i + β u + γ at each node, per joint.
        let mut tau = vec![[(0.0f64, 0.0f64, 0.0f64); 4]; n];
        for (k, &t) in sigma.iter().enumerate() {
            let local = s0 + t - self.pieces[piece].start;
            for j in 0..n {
                let [p, d1, d2, _] = self.pieces[piece].polynomials[j].eval_derivatives(local);
                node.q[j] = p;
                node.d1[j] = d1;
                node.d2[j] = d2;
            }
            let at = |source| Error::Dynamics { at: format!("s = {}", s0 + t), source };
            node.c.copy_from_slice(gravity(limits.model, data, &node.q).map_err(at)?.as_slice());
            node.a.copy_from_slice(
                rnea(limits.model, data, &node.q, &node.zero, &node.d1).map_err(at)?.as_slice(),
            );
            let b = rnea(limits.model, data, &node.q, &node.d1, &node.d2).map_err(at)?;
            for j in 0..n {
                let (aj, bj, cj) = (node.a[j] - node.c[j], b[j] - node.c[j], node.c[j]);
                // x at the node is x_i + 2σu.
                tau[j][k] = (bj, aj + bj * 2.0 * t, cj);
            }
        }
        // The third divided difference over the four nodes estimates τ‴/6; the quadratic
        // through the three constrained nodes (h = Δ/2 apart) is then off by at most
        // |τ‴| h³/(9√3) — taken four times over as the margin.
        let weights: Vec<f64> = (0..4)
            .map(|k| 1.0 / (0..4).filter(|&i| i != k).map(|i| sigma[k] - sigma[i]).product::<f64>())
            .collect();
        let h = 0.5 * delta;
        let scale = 4.0 * 6.0 * h.powi(3) / (9.0 * 3f64.sqrt());
        for j in 0..n {
            let limit = limits.max_torque[j];
            if !limit.is_finite() {
                continue;
            }
            let [t0, tm, t1, _] = tau[j];
            let combine = |w: [f64; 4]| {
                let mut out = (0.0, 0.0, 0.0);
                for (wk, t) in w.iter().zip(&tau[j]) {
                    out.0 += wk * t.0;
                    out.1 += wk * t.1;
                    out.2 += wk * t.2;
                }
                out
            };
            // The quadratic's excess over its nodes (|τ₀ − 2τ_m + τ₁|/8) and the remainder.
            let d2 = combine([0.125, -0.25, 0.125, 0.0]);
            let w =
                [weights[0] * scale, weights[1] * scale, weights[2] * scale, weights[3] * scale];
            let d3 = combine(w);
            for t in [t0, tm, t1] {
                for sign in [1.0, -1.0] {
                    for curve in [1.0, -1.0] {
                        for rest in [1.0, -1.0] {
                            rows.push(Row {
                                alpha: sign * t.0 + curve * d2.0 + rest * d3.0,
                                beta: sign * t.1 + curve * d2.1 + rest * d3.1,
                                gamma: limit - sign * t.2 - curve * d2.2 - rest * d3.2,
                            });
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// Reused buffers of [`Geometry::kinematic_rows`] (coefficients in σ, lowest first).
#[derive(Default)]
pub(super) struct Scratch {
    d1: Vec<f64>,
    b: Vec<f64>,
    a: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
    bernstein: Bernstein,
}

/// Buffers for [`chord`]: the coefficients, and per degree `n` the table `C(k, i)/C(n, i)`
/// (row k, column i) of the change to the Bernstein basis, filled on first use.
#[derive(Default)]
struct Bernstein {
    coefficients: Vec<f64>,
    tables: Vec<Vec<f64>>,
}

/// The coefficients of `p(t0 + σ)` in σ (`p` lowest first) into `out`.
fn taylor_shift(p: &[f64], t0: f64, out: &mut Vec<f64>) {
    out.clear();
    out.extend_from_slice(p);
    // Repeated synthetic division by (σ − (−t0)) … i.e. Horner's scheme, once per coefficient.
    let n = out.len();
    for i in 0..n {
        for k in (i..n - 1).rev() {
            out[k] += t0 * out[k + 1];
        }
    }
}

/// A polynomial on `[0, Δ]` as its chord and the deviation from it: `(p(0), p(Δ), lo, hi)` with
/// `lo ≤ p(σ) − chord(σ) ≤ hi` for every σ. The bounds are the extreme Bernstein coefficients of
/// the deviation (the convex-hull property): rigorous, without root finding, and within `O(Δ²)`
/// — as small as the deviation itself — of the exact range.
fn chord(p: &[f64], delta: f64, buffers: &mut Bernstein) -> (f64, f64, f64, f64) {
    // The zero polynomial (no coefficients: e.g. the second derivative of a line).
    let Some(n) = p.len().checked_sub(1) else {
        return (0.0, 0.0, 0.0, 0.0);
    };
    if buffers.tables.len() <= n {
        buffers.tables.resize(n + 1, Vec::new());
    }
    if buffers.tables[n].is_empty() {
        buffers.tables[n] =
            (0..=n).flat_map(|k| (0..=n).map(move |i| binomial(k, i) / binomial(n, i))).collect();
    }
    let (table, bernstein) = (&buffers.tables[n], &mut buffers.coefficients);
    // Power coefficients in t = σ/Δ, then b_k = Σ_{i ≤ k} C(k, i)/C(n, i) c_i.
    bernstein.clear();
    let mut scale = 1.0;
    for &x in p {
        bernstein.push(x * scale);
        scale *= delta;
    }
    let (first, last) = (bernstein[0], bernstein.iter().sum::<f64>());
    // In place from the top: b_k reads c_0 … c_k only, and overwrites c_k.
    for k in (1..n).rev() {
        let row = &table[k * (n + 1)..k * (n + 1) + k + 1];
        bernstein[k] = row.iter().zip(bernstein.iter()).map(|(r, c)| r * c).sum();
    }
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for k in 1..n {
        let e = bernstein[k] - (first + (last - first) * k as f64 / n as f64);
        lo = lo.min(e);
        hi = hi.max(e);
    }
    (first, last, lo, hi)
}

/// The corners of a polygon holding the curve `(f(σ), g(σ))`, `σ ∈ [0, Δ]`, given as the
/// [`chord`]s of `f` and `g`: the chord of the curve widened by the box of its deviation from it.
/// The box is second order in `Δ` (a bounding box of the curve itself would be first order), so
/// the constraints it gives lose only `O(Δ²)` of the admissible set. Up to 8 corners (fewer when a
/// deviation is zero).
fn hull(f: (f64, f64, f64, f64), g: (f64, f64, f64, f64)) -> impl Iterator<Item = (f64, f64)> {
    let offsets = |(_, _, lo, hi): (f64, f64, f64, f64)| ([lo, hi], if lo == hi { 1 } else { 2 });
    let ((fd, nf), (gd, ng)) = (offsets(f), offsets(g));
    let mut corners = [(0.0, 0.0); 8];
    let mut count = 0;
    for (fe, ge) in [(f.0, g.0), (f.1, g.1)] {
        for df in &fd[..nf] {
            for dg in &gd[..ng] {
                corners[count] = (fe + df, ge + dg);
                count += 1;
            }
        }
    }
    corners.into_iter().take(count)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn taylor_shift_and_chord_bounds_enclose_the_deviation() {
        let p = [0.3, -1.2, 0.7, 2.5, -0.4, 0.9];
        let poly = Polynomial::new(p.to_vec());
        let mut shifted = Vec::new();
        taylor_shift(&p, 0.37, &mut shifted);
        let moved = Polynomial::new(shifted.clone());
        for k in 0..20 {
            let x = -1.0 + 0.1 * k as f64;
            assert!((moved.eval(x) - poly.eval(0.37 + x)).abs() < 1e-12);
        }
        let mut scratch = Bernstein::default();
        for delta in [1.0, 0.1, 0.01] {
            let (p0, p1, lo, hi) = chord(&shifted, delta, &mut scratch);
            assert!((p0 - moved.eval(0.0)).abs() < 1e-14);
            assert!((p1 - moved.eval(delta)).abs() < 1e-12);
            let (mut seen_lo, mut seen_hi) = (0.0f64, 0.0f64);
            for k in 0..=1000 {
                let x = delta * k as f64 / 1000.0;
                let e = moved.eval(x) - (p0 + (p1 - p0) * x / delta);
                assert!(e >= lo - 1e-15 && e <= hi + 1e-15, "{delta} {x}");
                seen_lo = seen_lo.min(e);
                seen_hi = seen_hi.max(e);
            }
            // The enclosure is tight to a small factor (second order like the deviation).
            let (width, seen) = (hi - lo, seen_hi - seen_lo);
            assert!(width <= 4.0 * seen + 1e-15, "{delta}: {width} vs {seen}");
        }
    }
}
