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
        let mut out = [[0.0; N]; 3];
        for r in 0..3 {
            let (a, b, c) = (m[(r, 0)], m[(r, 1)], m[(r, 2)]);
            for i in 0..N {
                out[r][i] = a * v[0][i] + b * v[1][i] + c * v[2][i];
            }
        }
        V3(out)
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
        let mut out = [[0.0; N]; 3];
        for r in 0..3 {
            for i in 0..N {
                out[r][i] = m[r][i] * v[0][i] + m[r + 3][i] * v[1][i] + m[r + 6][i] * v[2][i];
            }
        }
        V3(out)
    }
    /// `Rᵀ v`.
    #[inline(always)]
    pub(crate) fn tr_mul(&self, v: &V3<N>) -> V3<N> {
        let (m, v) = (&self.0, &v.0);
        let mut out = [[0.0; N]; 3];
        for c in 0..3 {
            for i in 0..N {
                out[c][i] =
                    m[3 * c][i] * v[0][i] + m[3 * c + 1][i] * v[1][i] + m[3 * c + 2][i] * v[2][i];
            }
        }
        V3(out)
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
    /// `self += m · s` for a lane `s`.
    #[inline(always)]
    pub(crate) fn add_scaled(&mut self, m: &Self, s: Lane<N>) {
        for k in 0..3 {
            self.lin.0[k] = lanes!(|i| self.lin.0[k][i] + m.lin.0[k][i] * s[i]);
            self.ang.0[k] = lanes!(|i| self.ang.0[k][i] + m.ang.0[k][i] * s[i]);
        }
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

/// Place of entry `(r, c)` (either order) of a symmetric 6 × 6 matrix in its packed upper
/// triangle (row by row).
const SYM: [[usize; 6]; 6] = {
    let mut t = [[0; 6]; 6];
    let mut at = 0;
    let mut r = 0;
    while r < 6 {
        let mut c = r;
        while c < 6 {
            t[r][c] = at;
            t[c][r] = at;
            at += 1;
            c += 1;
        }
        r += 1;
    }
    t
};

/// A symmetric 6 × 6 matrix on lanes (articulated inertias), its 21 distinct entries.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sym6<const N: usize>(pub(crate) [Lane<N>; 21]);

impl<const N: usize> Sym6<N> {
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        Sym6([[0.0; N]; 21])
    }
    /// The matrix `[[m 𝟙  −[h]×]; [[h]×  I]]` of a rigid-body inertia (`I` row-major).
    #[inline(always)]
    pub(crate) fn rigid(mass: &Lane<N>, h: &V3<N>, rot: &[Lane<N>; 9]) -> Self {
        let mut out = Self::zero();
        for k in 0..3 {
            out.0[SYM[k][k]] = *mass;
            for c in k..3 {
                out.0[SYM[3 + k][3 + c]] = rot[3 * k + c];
            }
        }
        // Block (0, 1) = −[h]×: (0, 4) = h_z, (0, 5) = −h_y, (1, 3) = −h_z, (1, 5) = h_x,
        // (2, 3) = h_y, (2, 4) = −h_x.
        let h = &h.0;
        out.0[SYM[0][4]] = h[2];
        out.0[SYM[0][5]] = lanes!(|i| -h[1][i]);
        out.0[SYM[1][3]] = lanes!(|i| -h[2][i]);
        out.0[SYM[1][5]] = h[0];
        out.0[SYM[2][3]] = h[1];
        out.0[SYM[2][4]] = lanes!(|i| -h[0][i]);
        out
    }
    /// `A m`.
    #[inline(always)]
    pub(crate) fn mul(&self, m: &M6<N>) -> M6<N> {
        let x = [m.lin.0[0], m.lin.0[1], m.lin.0[2], m.ang.0[0], m.ang.0[1], m.ang.0[2]];
        let a = &self.0;
        let mut out = [[0.0; N]; 6];
        for r in 0..6 {
            let e = &SYM[r];
            for i in 0..N {
                out[r][i] = (a[e[0]][i] * x[0][i] + a[e[1]][i] * x[1][i] + a[e[2]][i] * x[2][i])
                    + (a[e[3]][i] * x[3][i] + a[e[4]][i] * x[4][i] + a[e[5]][i] * x[5][i]);
            }
        }
        M6 { lin: V3([out[0], out[1], out[2]]), ang: V3([out[3], out[4], out[5]]) }
    }
    #[inline(always)]
    pub(crate) fn add_assign(&mut self, o: &Self) {
        for k in 0..21 {
            self.0[k] = add(self.0[k], o.0[k]);
        }
    }
    /// `self −= w uᵀ` where the product is known to be symmetric (its upper triangle).
    #[inline(always)]
    pub(crate) fn sub_outer(&mut self, w: &M6<N>, u: &M6<N>) {
        for r in 0..6 {
            let wr = w.get(r);
            for c in r..6 {
                let uc = u.get(c);
                let e = &mut self.0[SYM[r][c]];
                *e = lanes!(|i| e[i] - wr[i] * uc[i]);
            }
        }
    }
}
