//! Batched dynamics: RNEA, ABA, CRBA and forward kinematics over many states of one model at
//! once, vectorised across the states.
//!
//! # Layout
//! Inputs and outputs are *structure of arrays*: for a batch of `B` states, coordinate `k` of
//! state `b` is at `k·B + b`, so `q` has `nq·B` entries (all states' first coordinate, then all
//! states' second, …), `v`, `a`, `tau` and the results `nv·B`; entry `(r, c)` of state `b`'s mass
//! matrix is at `(r + nv·c)·B + b`. [`to_lanes`] and [`from_lanes`] convert from and to one
//! vector per state.
//!
//! # How
//! The states are taken in chunks of 8 (a last chunk of at most 4 in a chunk of 4; ABA, whose
//! lane state is twice RNEA's, always in chunks of 4), and every quantity of the scalar
//! recursions becomes one `f64` per state of the chunk; the model's structure (joint kinds,
//! placements, inertias) is the same for all states, so the recursions run once per chunk with
//! each operation applied to all its lanes. The kernels are compiled for the
//! machine's SIMD at run time by `pulp`'s dispatch (AVX2 with FMA or AVX-512 on x86-64, NEON on
//! aarch64, SSE2 otherwise): one binary runs everywhere. The results equal the scalar
//! algorithms' ([`rnea`](crate::rnea), [`aba`](crate::aba), [`crba`](crate::crba),
//! [`forward_kinematics`](linkwork_kinematics::forward_kinematics)) to rounding (a test holds
//! them to 1e-12 relative).
//!
//! For very large batches, [`par_rnea_batch`] and [`par_aba_batch`] split the states over all
//! cores (rayon), each thread with its own [`BatchData`].

use core::ops::Range;

use linkwork_description::Model;
use linkwork_geometry::check_len;
use pulp::{Arch, Simd, WithSimd};

use crate::error::{Error, Result, check_inputs};
use crate::inertia::BodyInertia;
use crate::joint::Subspace;

mod joint;
mod kernels;
mod lanes;

use kernels::Scratch;

/// States per chunk.
const WIDE: usize = 8;
/// The chunk of a short remainder.
const NARROW: usize = 4;

/// The model constants the kernels read.
#[derive(Clone, Debug)]
pub(crate) struct Consts {
    pub(crate) subspace: Vec<Subspace>,
    pub(crate) body: Vec<BodyInertia>,
}

/// Buffers of the batched algorithms for one model and a batch of `B` states
/// (`BatchData::new(&model, B)`), sized once: the algorithms allocate nothing. Results are in
/// the structure-of-arrays layout of the [module docs](self).
#[derive(Clone, Debug)]
pub struct BatchData {
    batch: usize,
    sizes: (usize, usize, usize),
    consts: Consts,
    arch: Arch,
    wide: Scratch<WIDE>,
    narrow: Scratch<NARROW>,
    /// Joint torques (N·m, N), nv·B, after [`rnea_batch`].
    pub tau: Vec<f64>,
    /// Joint accelerations (rad/s², m/s²), nv·B, after [`aba_batch`].
    pub ddq: Vec<f64>,
    /// Mass matrices (both triangles, armature included), nv·nv·B: entry `(r, c)` of state `b`
    /// at `(r + nv·c)·B + b`, after [`crba_batch`].
    pub mass_matrix: Vec<f64>,
    /// Joint placements in the world, 12·njoints·B: for joint `i` the rotation's nine entries
    /// (column-major) then the translation (m), entry `e` of state `b` at `(12·i + e)·B + b`,
    /// after [`forward_kinematics_batch`]. Joint 0 (the universe) is the identity.
    pub joint_in_world: Vec<f64>,
}

impl BatchData {
    /// Buffers for `batch` states of `model`.
    pub fn new(model: &Model, batch: usize) -> Self {
        let (n, nq, nv) = (model.njoints(), model.nq(), model.nv());
        let mut joint_in_world = vec![0.0; 12 * n * batch];
        for e in [0, 4, 8] {
            joint_in_world[e * batch..(e + 1) * batch].fill(1.0);
        }
        BatchData {
            batch,
            sizes: (nq, nv, n),
            consts: Consts {
                subspace: model.joints().iter().map(|j| Subspace::of(&j.kind)).collect(),
                body: model
                    .joints()
                    .iter()
                    .map(|j| BodyInertia::from_inertia(&j.inertia))
                    .collect(),
            },
            arch: Arch::new(),
            wide: Scratch::new(model),
            narrow: Scratch::new(model),
            tau: vec![0.0; nv * batch],
            ddq: vec![0.0; nv * batch],
            mass_matrix: vec![0.0; nv * nv * batch],
            joint_in_world,
        }
    }

    /// The number of states `B`.
    pub fn batch(&self) -> usize {
        self.batch
    }

    fn check_model(&self, model: &Model) -> Result<()> {
        let sizes = (model.nq(), model.nv(), model.njoints());
        if sizes == self.sizes {
            return Ok(());
        }
        Err(Error::Invalid {
            reason: format!(
                "this BatchData was made for a model of (nq, nv, njoints) = {:?}, not {sizes:?}",
                self.sizes
            ),
        })
    }
}

/// One vector per state → the structure-of-arrays layout (`states[b][k]` at `k·B + b`).
///
/// # Panics
/// If the states have different lengths.
pub fn to_lanes<S: AsRef<[f64]>>(states: &[S]) -> Vec<f64> {
    let batch = states.len();
    let len = states.first().map_or(0, |s| s.as_ref().len());
    let mut out = vec![0.0; len * batch];
    for (b, s) in states.iter().enumerate() {
        let s = s.as_ref();
        assert_eq!(s.len(), len, "state {b} has {} values, state 0 has {len}", s.len());
        for (k, x) in s.iter().enumerate() {
            out[k * batch + b] = *x;
        }
    }
    out
}

/// State `b`'s vector from a structure-of-arrays buffer of `batch` states.
///
/// # Panics
/// If `b ≥ batch` or the buffer's length is not a multiple of `batch`.
pub fn from_lanes(values: &[f64], batch: usize, b: usize) -> Vec<f64> {
    assert!(
        b < batch && values.len().is_multiple_of(batch),
        "state {b} of {batch}, {} values",
        values.len()
    );
    values.iter().skip(b).step_by(batch).copied().collect()
}

/// Which kernel a run calls.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Algorithm {
    Rnea,
    Aba,
    Crba,
    Kinematics,
}

/// `τ = M(q) q̈ + C(q, v) v + g(q)` for every state: [`rnea`](crate::rnea) over the batch,
/// into `data.tau` (nv·B). `q` is nq·B, `v` and `a` nv·B, in the [layout](self) of the module.
///
/// # Errors
/// [`Error::NotFinite`] naming the first NaN or infinite input entry (`v[13]`: the layout's
/// index), [`Error::Overflow`] naming the state and torque that overflowed, and
/// [`Error::Invalid`] if `data` was made for another model.
///
/// # Panics
/// If a slice has the wrong length (a caller bug).
pub fn rnea_batch<'a>(
    model: &Model,
    data: &'a mut BatchData,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a [f64]> {
    run(model, data, Algorithm::Rnea, [q, v, a], data_stride(data), 0..data.batch)?;
    Ok(&data.tau)
}

/// `q̈ = M(q)⁻¹ (τ − C(q, v) v − g(q))` for every state: [`aba`](crate::aba) over the batch,
/// into `data.ddq` (nv·B).
///
/// # Errors
/// As [`rnea_batch`], and [`Error::Singular`] naming the state and joint whose articulated
/// inertia along its motion is not positive definite.
///
/// # Panics
/// If a slice has the wrong length.
pub fn aba_batch<'a>(
    model: &Model,
    data: &'a mut BatchData,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'a [f64]> {
    run(model, data, Algorithm::Aba, [q, v, tau], data_stride(data), 0..data.batch)?;
    Ok(&data.ddq)
}

/// `M(q)` for every state: [`crba`](crate::crba) over the batch, into `data.mass_matrix`
/// (nv·nv·B, both triangles).
///
/// # Errors
/// As [`rnea_batch`].
///
/// # Panics
/// If `q` has the wrong length.
pub fn crba_batch<'a>(model: &Model, data: &'a mut BatchData, q: &[f64]) -> Result<&'a [f64]> {
    run(model, data, Algorithm::Crba, [q, &[], &[]], data_stride(data), 0..data.batch)?;
    Ok(&data.mass_matrix)
}

/// `X_WJ(q)` of every joint for every state, into `data.joint_in_world` (12·njoints·B, see
/// [`BatchData::joint_in_world`]).
///
/// # Errors
/// [`Error::NotFinite`] naming a NaN or infinite entry of `q`, [`Error::Overflow`] if a
/// placement overflows, and [`Error::Invalid`] for a `data` of another model.
///
/// # Panics
/// If `q` has the wrong length.
pub fn forward_kinematics_batch<'a>(
    model: &Model,
    data: &'a mut BatchData,
    q: &[f64],
) -> Result<&'a [f64]> {
    run(model, data, Algorithm::Kinematics, [q, &[], &[]], data_stride(data), 0..data.batch)?;
    Ok(&data.joint_in_world)
}

fn data_stride(data: &BatchData) -> usize {
    data.batch
}

/// [`rnea_batch`] over all cores: the `batch` states (inputs in the module's layout) split into
/// one contiguous range per rayon thread, each run with its own [`BatchData`] (allocated per
/// call: this front end is for batches large enough that a few allocations per thread do not
/// matter, thousands of states). The torques go to `tau_out` (nv·batch).
///
/// # Errors
/// As [`rnea_batch`].
///
/// # Panics
/// If a slice has the wrong length.
pub fn par_rnea_batch(
    model: &Model,
    batch: usize,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    tau_out: &mut [f64],
) -> Result<()> {
    par_run(model, Algorithm::Rnea, batch, [q, v, a], tau_out)
}

/// [`aba_batch`] over all cores, as [`par_rnea_batch`]; the accelerations go to `ddq_out`
/// (nv·batch).
///
/// # Errors
/// As [`aba_batch`].
///
/// # Panics
/// If a slice has the wrong length.
pub fn par_aba_batch(
    model: &Model,
    batch: usize,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    ddq_out: &mut [f64],
) -> Result<()> {
    par_run(model, Algorithm::Aba, batch, [q, v, tau], ddq_out)
}

fn par_run(
    model: &Model,
    algorithm: Algorithm,
    batch: usize,
    inputs: [&[f64]; 3],
    out: &mut [f64],
) -> Result<()> {
    use rayon::prelude::*;
    let nv = model.nv();
    check_len("the output", out.len(), nv * batch);
    let threads = rayon::current_num_threads().max(1);
    // Ranges of whole chunks, one per thread.
    let per = batch.div_ceil(threads).next_multiple_of(WIDE).max(WIDE);
    let ranges: Vec<Range<usize>> =
        (0..batch).step_by(per).map(|s| s..(s + per).min(batch)).collect();
    let results: Vec<Result<(Range<usize>, BatchData)>> = ranges
        .into_par_iter()
        .map(|r| {
            let mut data = BatchData::new(model, r.len());
            run(model, &mut data, algorithm, inputs, batch, r.clone())?;
            Ok((r, data))
        })
        .collect();
    for result in results {
        let (r, data) = result?;
        let src = if algorithm == Algorithm::Aba { &data.ddq } else { &data.tau };
        for k in 0..nv {
            out[k * batch + r.start..k * batch + r.end]
                .copy_from_slice(&src[k * r.len()..(k + 1) * r.len()]);
        }
    }
    Ok(())
}

/// Runs `algorithm` on the states `range` of inputs laid out with `stride` states per
/// coordinate; the results go to `data`'s buffers, state `b` at `b − range.start` (so
/// `data.batch == range.len()`).
fn run(
    model: &Model,
    data: &mut BatchData,
    algorithm: Algorithm,
    inputs: [&[f64]; 3],
    stride: usize,
    range: Range<usize>,
) -> Result<()> {
    data.check_model(model)?;
    assert_eq!(range.len(), data.batch, "the range must cover the BatchData's batch");
    let (nq, nv) = (model.nq(), model.nv());
    let names = match algorithm {
        Algorithm::Rnea => ["q", "v", "a"],
        Algorithm::Aba => ["q", "v", "tau"],
        Algorithm::Crba | Algorithm::Kinematics => ["q", "", ""],
    };
    let used = if matches!(algorithm, Algorithm::Crba | Algorithm::Kinematics) { 1 } else { 3 };
    for (k, (name, x)) in names.iter().zip(inputs).take(used).enumerate() {
        let len = if k == 0 { nq } else { nv };
        check_len(name, x.len(), len * stride);
    }
    let named: [(&'static str, &[f64]); 3] =
        [(names[0], inputs[0]), (names[1], inputs[1]), (names[2], inputs[2])];
    check_inputs(&named[..used])?;
    let arch = data.arch;
    let failure =
        arch.dispatch(RunChunks { model, data, algorithm, inputs, stride, range: range.clone() });
    if let Some((state, joint, value)) = failure {
        return Err(Error::Singular {
            what: format!(
                "the articulated inertia along joint \"{}\" of state {state} (D = {value:e}; no \
                 inertia moves with the joint, or a body inertia is not physical)",
                model.joint(joint).name
            ),
        });
    }
    let (what, out) = match algorithm {
        Algorithm::Rnea => ("τ", &data.tau),
        Algorithm::Aba => ("q̈", &data.ddq),
        Algorithm::Crba => ("M", &data.mass_matrix),
        Algorithm::Kinematics => ("X_WJ", &data.joint_in_world),
    };
    if !linkwork_geometry::all_finite(out) {
        let at = out.iter().position(|x| !x.is_finite()).unwrap_or(0);
        let (entry, b) = (at / data.batch, at % data.batch);
        return Err(crate::error::overflow_of(
            format!("{what}[{entry}] of state {}", range.start + b),
            out[at],
            &named[..used],
        ));
    }
    Ok(())
}

/// The result buffers of a run, state `b` of the run at column `b` (`batch` columns).
struct Outputs<'a> {
    batch: usize,
    nv: usize,
    tau: &'a mut [f64],
    ddq: &'a mut [f64],
    mass_matrix: &'a mut [f64],
    joint_in_world: &'a mut [f64],
}

/// A run as `pulp` dispatches it: `with_simd` is compiled once per instruction set with its
/// target features, and everything it calls is `#[inline(always)]` so that the kernels are
/// compiled there too (a closure given to `dispatch` was not inlined: no AVX2 instruction in the
/// kernels).
struct RunChunks<'a> {
    model: &'a Model,
    data: &'a mut BatchData,
    algorithm: Algorithm,
    inputs: [&'a [f64]; 3],
    stride: usize,
    range: Range<usize>,
}

impl WithSimd for RunChunks<'_> {
    type Output = Option<(usize, usize, f64)>;

    #[inline(always)]
    fn with_simd<S: Simd>(self, _simd: S) -> Self::Output {
        let RunChunks { model, data, algorithm, inputs, stride, range } = self;
        run_chunks(model, data, algorithm, inputs, stride, range)
    }
}

/// The chunk loop (inlined into `pulp`'s SIMD context): loads each chunk's lanes, runs the
/// kernel, scatters the results. Returns the first singular ABA pivot as (state, joint, value).
#[inline(always)]
fn run_chunks(
    model: &Model,
    data: &mut BatchData,
    algorithm: Algorithm,
    inputs: [&[f64]; 3],
    stride: usize,
    range: Range<usize>,
) -> Option<(usize, usize, f64)> {
    let BatchData { consts, wide, narrow, tau, ddq, mass_matrix, joint_in_world, batch, .. } = data;
    let mut out = Outputs { batch: *batch, nv: model.nv(), tau, ddq, mass_matrix, joint_in_world };
    let mut failure = None;
    let mut start = range.start;
    // ABA's lane state (articulated inertias, bias forces, the per-joint solves) is twice
    // RNEA's: at 8 lanes it spills out of registers and L1 in the backward sweep, and two
    // chunks of 4 are faster per state (Panda, B = 8: 0.31 vs 0.39 × the scalar ABA).
    let narrow_only = matches!(algorithm, Algorithm::Aba);
    while start < range.end {
        let left = range.end - start;
        let chunk = Chunk { inputs, stride, start, base: range.start };
        let (used, f) = if left > NARROW && !narrow_only {
            let used = left.min(WIDE);
            (used, chunk.run(model, consts, wide, algorithm, used, &mut out))
        } else {
            let used = left.min(NARROW);
            (used, chunk.run(model, consts, narrow, algorithm, used, &mut out))
        };
        failure = failure.or(f);
        start += used;
    }
    failure
}

/// One chunk's place in the inputs: states `start ..` of inputs with `stride` states per
/// coordinate, the run starting at state `base`.
#[derive(Clone, Copy)]
struct Chunk<'a> {
    inputs: [&'a [f64]; 3],
    stride: usize,
    start: usize,
    base: usize,
}

impl Chunk<'_> {
    /// Lane `l` of coordinate `k` of input `which`; lanes past `used` repeat the last state.
    #[inline(always)]
    fn load<const N: usize>(&self, which: usize, rows: usize, used: usize, out: &mut [[f64; N]]) {
        let x = self.inputs[which];
        for (k, lane) in out.iter_mut().enumerate().take(rows) {
            let row = &x[k * self.stride + self.start..];
            for l in 0..N {
                lane[l] = row[l.min(used - 1)];
            }
        }
    }

    #[inline(always)]
    fn run<const N: usize>(
        &self,
        model: &Model,
        consts: &Consts,
        s: &mut Scratch<N>,
        algorithm: Algorithm,
        used: usize,
        out: &mut Outputs<'_>,
    ) -> Option<(usize, usize, f64)> {
        let (nq, nv, batch) = (model.nq(), out.nv, out.batch);
        let column = self.start - self.base;
        self.load(0, nq, used, &mut s.q);
        if matches!(algorithm, Algorithm::Rnea | Algorithm::Aba) {
            self.load(1, nv, used, &mut s.v);
            self.load(2, nv, used, &mut s.a);
        }
        let store = |lanes: &[[f64; N]], to: &mut [f64]| {
            for (k, lane) in lanes.iter().enumerate() {
                to[k * batch + column..k * batch + column + used].copy_from_slice(&lane[..used]);
            }
        };
        match algorithm {
            Algorithm::Rnea => {
                kernels::rnea(model, consts, s);
                store(&s.out, out.tau);
                None
            }
            Algorithm::Aba => {
                let failed = kernels::aba(model, consts, s);
                store(&s.out, out.ddq);
                failed.map(|(joint, lane, value)| (self.start + lane, joint, value))
            }
            Algorithm::Crba => {
                let m = &mut *out.mass_matrix;
                kernels::crba(model, consts, s, |r, c, value| {
                    for at in [r + nv * c, c + nv * r] {
                        m[at * batch + column..at * batch + column + used]
                            .copy_from_slice(&value[..used]);
                    }
                });
                None
            }
            Algorithm::Kinematics => {
                kernels::forward_kinematics(model, s);
                for (i, x) in s.world.iter().enumerate().skip(1) {
                    let entries = x.r.0.iter().chain(x.p.0.iter());
                    for (e, lane) in entries.enumerate() {
                        let at = (12 * i + e) * batch + column;
                        out.joint_in_world[at..at + used].copy_from_slice(&lane[..used]);
                    }
                }
                None
            }
        }
    }
}
