//! The chunk kernels: RNEA, CRBA, ABA and forward kinematics over `N` states at once, each the
//! scalar recursion of its module (`rnea.rs`, `crba.rs`, `aba.rs`) with every quantity on lanes.

use super::Consts;
use super::joint::{add_motion, column_dot, cross, transform, world_column};
use super::lanes::{Lane, M6, Sym6, V3, X3, add, body_force, lanes, mul, sub};
use crate::inertia::BodyInertia;
use linkwork_description::Model;

/// Per-chunk buffers (per joint unless said otherwise).
#[derive(Clone, Debug)]
pub(crate) struct Scratch<const N: usize> {
    /// The chunk's inputs: q (nq lanes), v, a or τ (nv lanes each).
    pub(crate) q: Vec<Lane<N>>,
    pub(crate) v: Vec<Lane<N>>,
    pub(crate) a: Vec<Lane<N>>,
    /// Results per velocity index (τ or q̈).
    pub(crate) out: Vec<Lane<N>>,
    /// `X_parent_J(q)` and, for forward kinematics, `X_WJ(q)`.
    pub(crate) x: Vec<X3<N>>,
    pub(crate) world: Vec<X3<N>>,
    pub(crate) vel: Vec<M6<N>>,
    pub(crate) acc: Vec<M6<N>>,
    pub(crate) force: Vec<M6<N>>,
    /// ABA (world frame): articulated inertias; `c = v × S q̇`; per velocity index the world
    /// column `S`, `U = I^A S` and `u = τ − Sᵀ p^A`; per joint `D⁻¹` (row-major, the joint's
    /// nv × nv corner).
    pub(crate) articulated: Vec<Sym6<N>>,
    pub(crate) cols: Vec<M6<N>>,
    pub(crate) product: Vec<M6<N>>,
    pub(crate) u: Vec<M6<N>>,
    pub(crate) bias_torque: Vec<Lane<N>>,
    pub(crate) d_inv: Vec<[Lane<N>; 36]>,
    /// CRBA: composite inertias `(m, h, I_O)` per joint.
    pub(crate) composite: Vec<Composite<N>>,
}

impl<const N: usize> Scratch<N> {
    pub(crate) fn new(model: &Model) -> Self {
        let (n, nq, nv) = (model.njoints(), model.nq(), model.nv());
        Scratch {
            q: vec![[0.0; N]; nq],
            v: vec![[0.0; N]; nv],
            a: vec![[0.0; N]; nv],
            out: vec![[0.0; N]; nv],
            x: vec![X3::identity(); n],
            world: vec![X3::identity(); n],
            vel: vec![M6::zero(); n],
            acc: vec![M6::zero(); n],
            force: vec![M6::zero(); n],
            articulated: vec![Sym6::zero(); n],
            cols: vec![M6::zero(); nv],
            product: vec![M6::zero(); n],
            u: vec![M6::zero(); nv],
            bias_torque: vec![[0.0; N]; nv],
            d_inv: vec![[[0.0; N]; 36]; n],
            composite: vec![Composite::zero(); n],
        }
    }
}

/// A rigid-body inertia on lanes, `(m, h, I_O)` as in `inertia.rs`, `I_O` row-major.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Composite<const N: usize> {
    pub(crate) mass: Lane<N>,
    pub(crate) h: V3<N>,
    pub(crate) rot: [Lane<N>; 9],
}

impl<const N: usize> Composite<N> {
    #[inline(always)]
    fn zero() -> Self {
        Composite { mass: [0.0; N], h: V3::zero(), rot: [[0.0; N]; 9] }
    }

    #[inline(always)]
    fn splat(b: &BodyInertia) -> Self {
        let mut rot = [[0.0; N]; 9];
        for r in 0..3 {
            for c in 0..3 {
                rot[3 * r + c] = [b.rot[(r, c)]; N];
            }
        }
        Composite { mass: [b.mass; N], h: V3::splat(&b.h), rot }
    }

    /// `I · v` for a motion on lanes: `[m v − h × ω; h × v + I ω]`.
    #[inline(always)]
    fn mul(&self, v: &M6<N>) -> M6<N> {
        let r = &self.rot;
        let w = &v.ang.0;
        let rot_w = V3([
            lanes!(|i| r[0][i] * w[0][i] + r[1][i] * w[1][i] + r[2][i] * w[2][i]),
            lanes!(|i| r[3][i] * w[0][i] + r[4][i] * w[1][i] + r[5][i] * w[2][i]),
            lanes!(|i| r[6][i] * w[0][i] + r[7][i] * w[1][i] + r[8][i] * w[2][i]),
        ]);
        M6 {
            lin: v.lin.mul_lane(self.mass).sub(&self.h.cross(&v.ang)),
            ang: self.h.cross(&v.lin).add(&rot_w),
        }
    }

    /// The body's inertia about the world origin in world axes, for its joint's world
    /// placement `x`.
    #[inline(always)]
    fn world(body: &BodyInertia, x: &X3<N>) -> Self {
        let mut out = Self::zero();
        Self::splat(body).add_to_parent(x, &mut out);
        out
    }

    /// `I · S_k` for a constant motion column.
    #[inline(always)]
    fn mul_column(&self, m: &linkwork_geometry::Motion) -> M6<N> {
        let (l, a) = (&m.linear, &m.angular);
        let h = &self.h;
        // m v − h × ω
        let lin = V3([
            lanes!(|i| self.mass[i] * l[0] - (h.0[1][i] * a[2] - h.0[2][i] * a[1])),
            lanes!(|i| self.mass[i] * l[1] - (h.0[2][i] * a[0] - h.0[0][i] * a[2])),
            lanes!(|i| self.mass[i] * l[2] - (h.0[0][i] * a[1] - h.0[1][i] * a[0])),
        ]);
        // h × v + I ω
        let r = &self.rot;
        let ang = V3([
            lanes!(|i| (h.0[1][i] * l[2] - h.0[2][i] * l[1])
                + (r[0][i] * a[0] + r[1][i] * a[1] + r[2][i] * a[2])),
            lanes!(|i| (h.0[2][i] * l[0] - h.0[0][i] * l[2])
                + (r[3][i] * a[0] + r[4][i] * a[1] + r[5][i] * a[2])),
            lanes!(|i| (h.0[0][i] * l[1] - h.0[1][i] * l[0])
                + (r[6][i] * a[0] + r[7][i] * a[1] + r[8][i] * a[2])),
        ]);
        M6 { lin, ang }
    }

    /// `out += ` this inertia expressed in the parent frame of `x = X_parent_child`:
    /// `h' = R h + m p`, `I_O' = R I_O Rᵀ + (u·p + w·p) 𝟙 − (p wᵀ + u pᵀ)` with `u = R h`,
    /// `w = u + m p` (as `BodyInertia::add_expressed_in_parent`).
    #[inline(always)]
    fn add_to_parent(&self, x: &X3<N>, out: &mut Self) {
        let r = &x.r.0;
        let p = &x.p;
        let u = x.r.mul(&self.h);
        let w = u.add(&p.mul_lane(self.mass));
        let s = &self.rot;
        // t = R S (row-major t[3i + j]), then R S Rᵀ.
        let mut t = [[0.0; N]; 9];
        for i in 0..3 {
            for j in 0..3 {
                t[3 * i + j] = lanes!(|l| r[i][l] * s[j][l]
                    + r[i + 3][l] * s[3 + j][l]
                    + r[i + 6][l] * s[6 + j][l]);
            }
        }
        let diag = add(u.dot(p), w.dot(p));
        for i in 0..3 {
            for j in 0..3 {
                let e = lanes!(|l| t[3 * i][l] * r[j][l]
                    + t[3 * i + 1][l] * r[j + 3][l]
                    + t[3 * i + 2][l] * r[j + 6][l]
                    - (p.0[i][l] * w.0[j][l] + u.0[i][l] * p.0[j][l]));
                let e = if i == j { add(e, diag) } else { e };
                out.rot[3 * i + j] = add(out.rot[3 * i + j], e);
            }
        }
        out.h = out.h.add(&w);
        out.mass = add(out.mass, self.mass);
    }
}

/// RNEA over one chunk: `scratch.q`, `.v`, `.a` in, `.out = τ`.
#[inline(always)]
pub(crate) fn rnea<const N: usize>(model: &Model, consts: &Consts, s: &mut Scratch<N>) {
    let joints = model.joints();
    s.vel[0] = M6::zero();
    s.acc[0] = M6 { lin: V3::splat(&(-model.gravity())), ang: V3::zero() };
    for i in 1..joints.len() {
        let j = &joints[i];
        let (iq, iv, nvi) = (j.idx_q, j.idx_v, j.nv());
        // Computed in place: copies of these 0.4–0.8 kB lane structs were a tenth of the time.
        s.x[i] = transform(&j.kind, &j.placement, &s.q[iq..iq + j.nq()]);
        let x = &s.x[i];
        let sub_i = &consts.subspace[i];
        let (before, after) = s.acc.split_at_mut(i);
        let acc = &mut after[0];
        *acc = x.inv_act_motion(&before[j.parent]);
        add_motion(sub_i, acc, &s.a[iv..iv + nvi]);
        let (before, after) = s.vel.split_at_mut(i);
        let vel = &mut after[0];
        *vel = if j.parent == 0 { M6::zero() } else { x.inv_act_motion(&before[j.parent]) };
        add_motion(sub_i, vel, &s.v[iv..iv + nvi]);
        let c = cross(sub_i, vel, &s.v[iv..iv + nvi]);
        *acc = acc.add(&c);
        s.force[i] = body_force(&consts.body[i], acc, vel);
    }
    for i in (1..joints.len()).rev() {
        let j = &joints[i];
        let (before, after) = s.force.split_at_mut(i);
        let f = &after[0];
        for k in 0..j.nv() {
            s.out[j.idx_v + k] = column_dot(&consts.subspace[i], k, f);
        }
        if j.parent != 0 {
            let fp = s.x[i].act_force(f);
            before[j.parent] = before[j.parent].add(&fp);
        }
    }
    for (k, arm) in model.armature().iter().enumerate() {
        if *arm != 0.0 {
            let a = s.a[k];
            s.out[k] = lanes!(|l| s.out[k][l] + arm * a[l]);
        }
    }
}

/// Forward kinematics over one chunk: `scratch.world[i] = X_WJ(q)`.
#[inline(always)]
pub(crate) fn forward_kinematics<const N: usize>(model: &Model, s: &mut Scratch<N>) {
    let joints = model.joints();
    s.world[0] = X3::identity();
    for i in 1..joints.len() {
        let j = &joints[i];
        s.x[i] = transform(&j.kind, &j.placement, &s.q[j.idx_q..j.idx_q + j.nq()]);
        let (before, after) = s.world.split_at_mut(i);
        after[0] = if j.parent == 0 { s.x[i] } else { before[j.parent].mul(&s.x[i]) };
    }
}

/// CRBA over one chunk: calls `entry(r, c, M_rc)` for every entry of the tree's pattern with
/// `r ≤ c` in the ancestor order (the caller mirrors it).
#[inline(always)]
pub(crate) fn crba<const N: usize>(
    model: &Model,
    consts: &Consts,
    s: &mut Scratch<N>,
    mut entry: impl FnMut(usize, usize, &Lane<N>),
) {
    let joints = model.joints();
    for i in 1..joints.len() {
        let j = &joints[i];
        s.x[i] = transform(&j.kind, &j.placement, &s.q[j.idx_q..j.idx_q + j.nq()]);
        s.composite[i] = Composite::splat(&consts.body[i]);
    }
    let armature = model.armature();
    for i in (1..joints.len()).rev() {
        let j = &joints[i];
        let sub_i = &consts.subspace[i];
        for k in 0..j.nv() {
            let col = j.idx_v + k;
            let mut f = s.composite[i].mul_column(&sub_i.column(k));
            // Rows of the joint itself.
            for l in 0..j.nv() {
                let mut m = column_dot(sub_i, l, &f);
                if l == k && armature[col] != 0.0 {
                    m = lanes!(|x| m[x] + armature[col]);
                }
                entry(j.idx_v + l, col, &m);
            }
            // Up the ancestors: F ← X F, M_rc = S_rᵀ F.
            let mut a = i;
            while joints[a].parent != 0 {
                f = s.x[a].act_force(&f);
                a = joints[a].parent;
                let ja = &joints[a];
                for l in 0..ja.nv() {
                    entry(ja.idx_v + l, col, &column_dot(&consts.subspace[a], l, &f));
                }
            }
        }
        if j.parent != 0 {
            let (head, tail) = s.composite.split_at_mut(i);
            tail[0].add_to_parent(&s.x[i], &mut head[j.parent]);
        }
    }
}

/// ABA over one chunk, in world coordinates (Featherstone's algorithm with every quantity
/// about the world origin: articulated inertias and bias forces then add to the parent's
/// without a transform, and each joint's `S` is a world column): `scratch.q`, `.v`, `.a = τ`
/// in, `.out = q̈`. Returns the first joint (and lane) whose articulated inertia along its
/// motion is not positive, if any.
#[inline(always)]
pub(crate) fn aba<const N: usize>(
    model: &Model,
    consts: &Consts,
    s: &mut Scratch<N>,
) -> Option<(usize, usize, f64)> {
    let joints = model.joints();
    let n = joints.len();
    s.vel[0] = M6::zero();
    s.world[0] = X3::identity();
    for i in 1..n {
        let j = &joints[i];
        let (iv, nvi) = (j.idx_v, j.nv());
        // In place where the lane structs are large (see `rnea`).
        s.x[i] = transform(&j.kind, &j.placement, &s.q[j.idx_q..j.idx_q + j.nq()]);
        let (before, after) = s.world.split_at_mut(i);
        after[0] = if j.parent == 0 { s.x[i] } else { before[j.parent].mul(&s.x[i]) };
        let xw = &after[0];
        let sub_i = &consts.subspace[i];
        let mut joint_velocity = M6::zero();
        for k in 0..nvi {
            s.cols[iv + k] = world_column(sub_i, k, xw);
            joint_velocity.add_scaled(&s.cols[iv + k], s.v[iv + k]);
        }
        let (before, after) = s.vel.split_at_mut(i);
        let vel = &mut after[0];
        *vel = before[j.parent].add(&joint_velocity);
        s.product[i] = vel.cross(&joint_velocity);
        let inertia = Composite::world(&consts.body[i], xw);
        s.articulated[i] = Sym6::rigid(&inertia.mass, &inertia.h, &inertia.rot);
        s.force[i] = vel.cross_force(&inertia.mul(vel));
    }
    let armature = model.armature();
    let mut failed = None;
    for i in (1..n).rev() {
        let j = &joints[i];
        let (iv, nvi) = (j.idx_v, j.nv());
        for k in 0..nvi {
            s.u[iv + k] = s.articulated[i].mul(&s.cols[iv + k]);
            s.bias_torque[iv + k] = sub(s.a[iv + k], s.cols[iv + k].dot(&s.force[i]));
        }
        if nvi == 1 {
            // D = Sᵀ U + armature is one number per lane.
            let d = s.cols[iv].dot(&s.u[iv]);
            let arm = armature[iv];
            let d: Lane<N> = lanes!(|x| d[x] + arm);
            if let Some(lane) = (0..N).find(|&l| !(d[l] > 0.0 && d[l].is_finite())) {
                failed.get_or_insert((i, lane, d[lane]));
            }
            s.d_inv[i][0] = lanes!(|x| 1.0 / d[x]);
        } else {
            // D (nvi × nvi) inverted by Gauss-Jordan without pivoting (positive definite when
            // the model is physical; a pivot that is not positive fails).
            let mut d = [[0.0; N]; 36];
            for k in 0..nvi {
                for l in 0..nvi {
                    d[l * 6 + k] = s.cols[iv + l].dot(&s.u[iv + k]);
                }
                let arm = armature[iv + k];
                d[k * 6 + k] = lanes!(|x| d[k * 6 + k][x] + arm);
            }
            match invert_positive(&mut d, nvi) {
                Ok(d_inv) => s.d_inv[i] = d_inv,
                Err((lane, value)) => {
                    failed.get_or_insert((i, lane, value));
                    // Keep going with finite numbers; the caller reports the failure.
                    s.d_inv[i] = identity_corner(nvi);
                }
            }
        }
        if j.parent == 0 {
            continue;
        }
        // In place: I^a = I^A − U D⁻¹ Uᵀ, p^a = p^A + I^a c + U D⁻¹ u, then added to the
        // parent's as they are (world coordinates).
        for k in 0..nvi {
            // w = Σ_l U_l D⁻¹_lk, and (D⁻¹ u)_k.
            let mut w = M6::zero();
            let mut du = [0.0; N];
            for l in 0..nvi {
                w.add_scaled(&s.u[iv + l], s.d_inv[i][l * 6 + k]);
                du = add(du, mul(s.d_inv[i][k * 6 + l], s.bias_torque[iv + l]));
            }
            s.articulated[i].sub_outer(&w, &s.u[iv + k]);
            let u = s.u[iv + k];
            s.force[i].add_scaled(&u, du);
        }
        let c = s.articulated[i].mul(&s.product[i]);
        let (head, tail) = s.articulated.split_at_mut(i);
        head[j.parent].add_assign(&tail[0]);
        let (head, tail) = s.force.split_at_mut(i);
        let pa = tail[0].add(&c);
        head[j.parent] = head[j.parent].add(&pa);
    }
    s.acc[0] = M6 { lin: V3::splat(&(-model.gravity())), ang: V3::zero() };
    for i in 1..n {
        let j = &joints[i];
        let (iv, nvi) = (j.idx_v, j.nv());
        let mut acc = s.acc[j.parent].add(&s.product[i]);
        let mut rhs = [[0.0; N]; 6];
        for k in 0..nvi {
            rhs[k] = sub(s.bias_torque[iv + k], s.u[iv + k].dot(&acc));
        }
        let d_inv = &s.d_inv[i];
        for k in 0..nvi {
            let mut x = [0.0; N];
            for l in 0..nvi {
                x = add(x, mul(d_inv[k * 6 + l], rhs[l]));
            }
            s.out[iv + k] = x;
            acc.add_scaled(&s.cols[iv + k], x);
        }
        s.acc[i] = acc;
    }
    failed
}

/// `D⁻¹` of a symmetric positive-definite `n × n` corner (row-major, stride 6) by Gauss-Jordan
/// elimination; the first lane whose pivot is not positive is the error.
#[inline(always)]
fn invert_positive<const N: usize>(
    d: &mut [Lane<N>; 36],
    n: usize,
) -> Result<[Lane<N>; 36], (usize, f64)> {
    let mut inv = identity_corner::<N>(n);
    for p in 0..n {
        let pivot = d[p * 6 + p];
        for (lane, x) in pivot.iter().enumerate() {
            if !(*x > 0.0 && x.is_finite()) {
                return Err((lane, *x));
            }
        }
        let r: Lane<N> = lanes!(|m| 1.0 / pivot[m]);
        for c in 0..n {
            d[p * 6 + c] = mul(d[p * 6 + c], r);
            inv[p * 6 + c] = mul(inv[p * 6 + c], r);
        }
        for row in 0..n {
            if row == p {
                continue;
            }
            let f = d[row * 6 + p];
            for c in 0..n {
                d[row * 6 + c] = sub(d[row * 6 + c], mul(f, d[p * 6 + c]));
                inv[row * 6 + c] = sub(inv[row * 6 + c], mul(f, inv[p * 6 + c]));
            }
        }
    }
    Ok(inv)
}

fn identity_corner<const N: usize>(n: usize) -> [Lane<N>; 36] {
    let mut m = [[0.0; N]; 36];
    for k in 0..n {
        m[k * 6 + k] = [1.0; N];
    }
    m
}
