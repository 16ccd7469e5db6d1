//! Spatial algebra on lanes: each scalar of the scalar kernels becomes `[f64; N]`, one value per
//! state of a chunk, and every operation runs lane by lane in plain loops that the compiler
//! vectorises for the instruction set `pulp` dispatched to (AVX2: 4 lanes per register, AVX-512:
//! 8, NEON: 2). The model's constants (placements, inertias, subspaces) stay scalars and are
//! broadcast. No operation is fused, so each lane computes what the scalar kernel computes, in
//! the same order where the scalar kernel is written out.

use linkwork_geometry::{Matrix3, Motion, Pose, Vector3};

use crate::inertia::BodyInertia;

/// One `f64` per state of a chunk.
pub(crate) type Lane<const N: usize> = [f64; N];

/// `[f(0), …, f(N − 1)]` by a plain loop (unrolled and vectorised; `std::array::from_fn`'s
/// closures were seen not to be inlined in a SIMD context, `planning/src/robot/lanes.rs`).
macro_rules! lanes {
    (|$i:ident| $e:expr) => {{
        let mut out = [0.0f64; N];
        #[allow(clippy::needless_range_loop)]
        for $i in 0..N {
            out[$i] = $e;
        }
        out
    }};
}
pub(crate) use lanes;

#[inline(always)]
pub(crate) fn splat<const N: usize>(x: f64) -> Lane<N> {
    [x; N]
}
#[inline(always)]
pub(crate) fn add<const N: usize>(a: Lane<N>, b: Lane<N>) -> Lane<N> {
    lanes!(|i| a[i] + b[i])
}
#[inline(always)]
pub(crate) fn sub<const N: usize>(a: Lane<N>, b: Lane<N>) -> Lane<N> {
    lanes!(|i| a[i] - b[i])
}
#[inline(always)]
pub(crate) fn mul<const N: usize>(a: Lane<N>, b: Lane<N>) -> Lane<N> {
    lanes!(|i| a[i] * b[i])
}
/// `c · a` for a constant `c`.
#[inline(always)]
pub(crate) fn scale<const N: usize>(c: f64, a: Lane<N>) -> Lane<N> {
    lanes!(|i| c * a[i])
}

/// A 3-vector on lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct V3<const N: usize>(pub(crate) [Lane<N>; 3]);

impl<const N: usize> V3<N> {
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        V3([[0.0; N]; 3])
    }
    #[inline(always)]
    pub(crate) fn splat(v: &Vector3<f64>) -> Self {
        V3([splat(v[0]), splat(v[1]), splat(v[2])])
    }
    #[inline(always)]
    pub(crate) fn add(&self, o: &Self) -> Self {
        V3([add(self.0[0], o.0[0]), add(self.0[1], o.0[1]), add(self.0[2], o.0[2])])
    }
    #[inline(always)]
    pub(crate) fn sub(&self, o: &Self) -> Self {
        V3([sub(self.0[0], o.0[0]), sub(self.0[1], o.0[1]), sub(self.0[2], o.0[2])])
    }
    /// `self · s` per lane.
    #[inline(always)]
    pub(crate) fn mul_lane(&self, s: Lane<N>) -> Self {
        V3([mul(self.0[0], s), mul(self.0[1], s), mul(self.0[2], s)])
    }
    /// `self × o`.
    #[inline(always)]
    pub(crate) fn cross(&self, o: &Self) -> Self {
        let (a, b) = (&self.0, &o.0);
        V3([
            lanes!(|i| a[1][i] * b[2][i] - a[2][i] * b[1][i]),
            lanes!(|i| a[2][i] * b[0][i] - a[0][i] * b[2][i]),
            lanes!(|i| a[0][i] * b[1][i] - a[1][i] * b[0][i]),
        ])
    }
    /// `c × self` for a constant `c`.
    #[inline(always)]
    pub(crate) fn const_cross(c: &Vector3<f64>, b: &Self) -> Self {
        let b = &b.0;
        V3([
            lanes!(|i| c[1] * b[2][i] - c[2] * b[1][i]),
            lanes!(|i| c[2] * b[0][i] - c[0] * b[2][i]),
            lanes!(|i| c[0] * b[1][i] - c[1] * b[0][i]),
        ])
    }
    #[inline(always)]
    pub(crate) fn dot(&self, o: &Self) -> Lane<N> {
        let (a, b) = (&self.0, &o.0);
        lanes!(|i| a[0][i] * b[0][i] + a[1][i] * b[1][i] + a[2][i] * b[2][i])
    }
    /// `m · self` for a constant matrix.
    #[inline(always)]
    pub(crate) fn const_mul(m: &Matrix3<f64>, v: &Self) -> Self {
        let v = &v.0;
        let row =
            |r: usize| lanes!(|i| m[(r, 0)] * v[0][i] + m[(r, 1)] * v[1][i] + m[(r, 2)] * v[2][i]);
        V3([row(0), row(1), row(2)])
    }
}

/// A rotation on lanes, `r[row + 3·col]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct R3<const N: usize>(pub(crate) [Lane<N>; 9]);

impl<const N: usize> R3<N> {
    #[inline(always)]
    pub(crate) fn splat(m: &Matrix3<f64>) -> Self {
        let mut out = [[0.0; N]; 9];
        for c in 0..3 {
            for r in 0..3 {
                out[r + 3 * c] = splat(m[(r, c)]);
            }
        }
        R3(out)
    }
    #[inline(always)]
    pub(crate) fn identity() -> Self {
        Self::splat(&Matrix3::identity())
    }
    /// `R v`.
    #[inline(always)]
    pub(crate) fn mul(&self, v: &V3<N>) -> V3<N> {
        let (m, v) = (&self.0, &v.0);
        let row = |r: usize| {
            lanes!(|i| m[r][i] * v[0][i] + m[r + 3][i] * v[1][i] + m[r + 6][i] * v[2][i])
        };
        V3([row(0), row(1), row(2)])
    }
    /// `Rᵀ v`.
    #[inline(always)]
    pub(crate) fn tr_mul(&self, v: &V3<N>) -> V3<N> {
        let (m, v) = (&self.0, &v.0);
        let col = |c: usize| {
            lanes!(|i| m[3 * c][i] * v[0][i]
                + m[3 * c + 1][i] * v[1][i]
                + m[3 * c + 2][i] * v[2][i])
        };
        V3([col(0), col(1), col(2)])
    }
    /// `self · other`.
    #[inline(always)]
    pub(crate) fn mul_rot(&self, o: &Self) -> Self {
        let mut out = [[0.0; N]; 9];
        for c in 0..3 {
            let col = self.mul(&V3([o.0[3 * c], o.0[3 * c + 1], o.0[3 * c + 2]]));
            out[3 * c..3 * c + 3].copy_from_slice(&col.0);
        }
        R3(out)
    }
}

/// A pose `X_parent_child` on lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct X3<const N: usize> {
    pub(crate) r: R3<N>,
    pub(crate) p: V3<N>,
}

impl<const N: usize> X3<N> {
    #[inline(always)]
    pub(crate) fn identity() -> Self {
        X3 { r: R3::identity(), p: V3::zero() }
    }
    #[inline(always)]
    pub(crate) fn splat(x: &Pose) -> Self {
        X3 { r: R3::splat(x.rotation.matrix()), p: V3::splat(&x.translation) }
    }
    /// Lane `k` becomes `x`.
    #[inline(always)]
    pub(crate) fn set_lane(&mut self, k: usize, x: &Pose) {
        let m = x.rotation.matrix();
        for c in 0..3 {
            for r in 0..3 {
                self.r.0[r + 3 * c][k] = m[(r, c)];
            }
            self.p.0[c][k] = x.translation[c];
        }
    }
    /// `self · o`.
    #[inline(always)]
    pub(crate) fn mul(&self, o: &Self) -> Self {
        X3 { r: self.r.mul_rot(&o.r), p: self.p.add(&self.r.mul(&o.p)) }
    }
    /// `X⁻¹ m` for a motion in the parent frame: `[Rᵀ (v − p × ω); Rᵀ ω]`.
    #[inline(always)]
    pub(crate) fn inv_act_motion(&self, m: &M6<N>) -> M6<N> {
        M6 { lin: self.r.tr_mul(&m.lin.sub(&self.p.cross(&m.ang))), ang: self.r.tr_mul(&m.ang) }
    }
    /// `X* f` for a force in the child frame: `[R f; R τ + p × R f]`.
    #[inline(always)]
    pub(crate) fn act_force(&self, f: &M6<N>) -> M6<N> {
        let lin = self.r.mul(&f.lin);
        M6 { ang: self.r.mul(&f.ang).add(&self.p.cross(&lin)), lin }
    }
}

/// A spatial vector (motion or force) on lanes, linear first.
#[derive(Clone, Copy, Debug)]
pub(crate) struct M6<const N: usize> {
    pub(crate) lin: V3<N>,
    pub(crate) ang: V3<N>,
}

impl<const N: usize> M6<N> {
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        M6 { lin: V3::zero(), ang: V3::zero() }
    }
    #[inline(always)]
    pub(crate) fn splat_motion(m: &Motion) -> Self {
        M6 { lin: V3::splat(&m.linear), ang: V3::splat(&m.angular) }
    }
    #[inline(always)]
    pub(crate) fn add(&self, o: &Self) -> Self {
        M6 { lin: self.lin.add(&o.lin), ang: self.ang.add(&o.ang) }
    }
    /// Component `k` (linear first).
    #[inline(always)]
    pub(crate) fn get(&self, k: usize) -> Lane<N> {
        if k < 3 { self.lin.0[k] } else { self.ang.0[k - 3] }
    }
    #[inline(always)]
    pub(crate) fn get_mut(&mut self, k: usize) -> &mut Lane<N> {
        if k < 3 { &mut self.lin.0[k] } else { &mut self.ang.0[k - 3] }
    }
    /// The motion cross product `self × m`.
    #[inline(always)]
    pub(crate) fn cross(&self, m: &Self) -> Self {
        M6 { lin: self.ang.cross(&m.lin).add(&self.lin.cross(&m.ang)), ang: self.ang.cross(&m.ang) }
    }
    /// The dual cross product `self ×* f`.
    #[inline(always)]
    pub(crate) fn cross_force(&self, f: &Self) -> Self {
        M6 { lin: self.ang.cross(&f.lin), ang: self.ang.cross(&f.ang).add(&self.lin.cross(&f.lin)) }
    }
    /// `self · f`.
    #[inline(always)]
    pub(crate) fn dot(&self, f: &Self) -> Lane<N> {
        add(self.lin.dot(&f.lin), self.ang.dot(&f.ang))
    }
    /// `self + c · s` for a constant spatial vector `c` and a lane `s`.
    #[inline(always)]
    pub(crate) fn add_const_scaled(&mut self, c: &Motion, s: Lane<N>) {
        for k in 0..3 {
            self.lin.0[k] = lanes!(|i| self.lin.0[k][i] + c.linear[k] * s[i]);
            self.ang.0[k] = lanes!(|i| self.ang.0[k][i] + c.angular[k] * s[i]);
        }
    }
    /// `c · self` for a constant spatial vector `c` (of the dual kind).
    #[inline(always)]
    pub(crate) fn dot_const(&self, c: &Motion) -> Lane<N> {
        let (l, a) = (&self.lin.0, &self.ang.0);
        lanes!(|i| c.linear[0] * l[0][i]
            + c.linear[1] * l[1][i]
            + c.linear[2] * l[2][i]
            + (c.angular[0] * a[0][i] + c.angular[1] * a[1][i] + c.angular[2] * a[2][i]))
    }
}

/// `I · v` for a constant rigid-body inertia `(m, h, I_O)`: `[m v − h × ω; h × v + I_O ω]`.
#[inline(always)]
pub(crate) fn inertia_mul<const N: usize>(b: &BodyInertia, v: &M6<N>) -> M6<N> {
    let m = b.mass;
    M6 {
        lin: V3([scale(m, v.lin.0[0]), scale(m, v.lin.0[1]), scale(m, v.lin.0[2])])
            .sub(&V3::const_cross(&b.h, &v.ang)),
        ang: V3::const_cross(&b.h, &v.lin).add(&V3::const_mul(&b.rot, &v.ang)),
    }
}

/// `I a + v ×* (I v)`: RNEA's body force.
#[inline(always)]
pub(crate) fn body_force<const N: usize>(b: &BodyInertia, a: &M6<N>, v: &M6<N>) -> M6<N> {
    let fa = inertia_mul(b, a);
    let hv = inertia_mul(b, v);
    fa.add(&v.cross_force(&hv))
}

/// A symmetric 6 × 6 matrix on lanes (articulated inertias), all 36 entries, `a[r + 6·c]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct S6<const N: usize>(pub(crate) [Lane<N>; 36]);

impl<const N: usize> S6<N> {
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        S6([[0.0; N]; 36])
    }
    /// The rigid-body inertia's matrix, broadcast.
    #[inline(always)]
    pub(crate) fn splat_inertia(b: &BodyInertia) -> Self {
        let m = b.matrix();
        let mut out = [[0.0; N]; 36];
        for c in 0..6 {
            for r in 0..6 {
                out[r + 6 * c] = splat(m[(r, c)]);
            }
        }
        S6(out)
    }
    /// Column `k` as a spatial force.
    #[inline(always)]
    pub(crate) fn column(&self, k: usize) -> M6<N> {
        let c = &self.0[6 * k..6 * k + 6];
        M6 { lin: V3([c[0], c[1], c[2]]), ang: V3([c[3], c[4], c[5]]) }
    }
    /// `A m`.
    #[inline(always)]
    pub(crate) fn mul(&self, m: &M6<N>) -> M6<N> {
        let x = [m.lin.0[0], m.lin.0[1], m.lin.0[2], m.ang.0[0], m.ang.0[1], m.ang.0[2]];
        let row = |r: usize| {
            let a = &self.0;
            lanes!(|i| (a[r][i] * x[0][i] + a[r + 6][i] * x[1][i] + a[r + 12][i] * x[2][i])
                + (a[r + 18][i] * x[3][i] + a[r + 24][i] * x[4][i] + a[r + 30][i] * x[5][i]))
        };
        M6 { lin: V3([row(0), row(1), row(2)]), ang: V3([row(3), row(4), row(5)]) }
    }
    /// `self −= u wᵀ` for two spatial vectors.
    #[inline(always)]
    pub(crate) fn sub_outer(&mut self, u: &M6<N>, w: &M6<N>) {
        for c in 0..6 {
            let wc = w.get(c);
            for r in 0..6 {
                let ur = u.get(r);
                self.0[r + 6 * c] = lanes!(|i| self.0[r + 6 * c][i] - ur[i] * wc[i]);
            }
        }
    }
    /// `out += X* A X⁻¹` for `x = X_parent_child` (the blocks of
    /// `inertia::add_articulated_to_parent`, computed in full).
    #[inline(always)]
    pub(crate) fn add_to_parent(&self, x: &X3<N>, out: &mut Self) {
        // Columns of X* A X⁻¹: for each unit motion e_c in the parent frame, m = X⁻¹ e_c, then
        // X* (A m). X⁻¹ e_c is column c of X⁻¹ = [[Rᵀ, −Rᵀ[p]×]; [0, Rᵀ]].
        let r = &x.r.0;
        for c in 0..6 {
            let m = if c < 3 {
                M6 { lin: V3([r[c], r[3 + c], r[6 + c]]), ang: V3::zero() }
            } else {
                let e = c - 3;
                let rt_row = V3([r[e], r[3 + e], r[6 + e]]);
                // Rᵀ e_e is row e of R; −Rᵀ [p]× e_e = −Rᵀ (p × e_e).
                let mut pe = V3::zero();
                let (a, b) = ((e + 1) % 3, (e + 2) % 3);
                // p × e_e: component a = p_b, component b = −p_a.
                pe.0[a] = x.p.0[b];
                pe.0[b] = lanes!(|i| -x.p.0[a][i]);
                M6 { lin: x.r.tr_mul(&pe).mul_lane(splat(-1.0)), ang: rt_row }
            };
            let f = x.act_force(&self.mul(&m));
            for k in 0..6 {
                let v = f.get(k);
                out.0[k + 6 * c] = lanes!(|i| out.0[k + 6 * c][i] + v[i]);
            }
        }
    }
}
