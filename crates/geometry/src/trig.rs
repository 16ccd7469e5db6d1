//! A fast `sin_cos` for joint angles: one argument reduction and two short polynomials, inlined,
//! about three times faster than the C library's `sincos` call, which is the largest single cost
//! of forward kinematics (one per revolute joint).
//!
//! The angle is reduced to `r ∈ [−π/4, π/4]` by `r = x − n·π/2` with π/2 split into a 33-bit head
//! (so that `n·head` is exact for `|n| < 2²⁰`) and a tail, then `sin r` and `cos r` come from the
//! classic minimax polynomials of degree 13 and 14 on that interval (the coefficients of Sun's
//! fdlibm kernels), and the quadrant `n mod 4` swaps and negates them. The error is below one unit
//! in the last place for `|x| < 10⁵` rad; larger, infinite and NaN arguments fall back to
//! [`f64::sin_cos`].

// The coefficients are quoted to the digits they were published with; the nearest f64 is meant.
#![allow(clippy::excessive_precision)]

/// π/2 to 33 bits: `n · PIO2_HI` is exact for `|n| < 2²⁰`.
const PIO2_HI: f64 = 1.570_796_326_734_125_614_17;
/// `π/2 − PIO2_HI`.
const PIO2_LO: f64 = 6.077_100_506_506_192_249_32e-11;
/// 1.5 · 2⁵²: adding and subtracting it rounds to the nearest integer (ties to even).
const ROUND: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `sin r` for `|r| ≤ π/4`.
#[inline(always)]
fn sin_kernel(r: f64) -> f64 {
    let z = r * r;
    let w = z * z;
    let p = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    r + z * r * (S1 + z * p)
}

/// `cos r` for `|r| ≤ π/4`, with `1 − r²/2` summed so that its rounding error is recovered.
#[inline(always)]
fn cos_kernel(r: f64) -> f64 {
    let z = r * r;
    let w = z * z;
    let p = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let half = 0.5 * z;
    let head = 1.0 - half;
    head + (((1.0 - head) - half) + z * p)
}

/// `(sin x, cos x)` for an angle `x` in rad, to within one unit in the last place for
/// `|x| < 10⁵` (else exactly [`f64::sin_cos`]).
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= 1.0e5 || x == 0.0 {
        // ±0 returns itself as the sine (the polynomial would turn −0 into +0).
        return x.sin_cos();
    }
    let n = (x * core::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = (x - n * PIO2_HI) - n * PIO2_LO;
    quadrant(n, sin_kernel(r), cos_kernel(r))
}

/// `(sin x, cos x)` from the kernels' `s = sin r`, `c = cos r` for `x = r + n·π/2`: quadrant
/// `n mod 4` without branches (quadrants are unpredictable along a chain): odd quadrants swap sine
/// and cosine, and the sign bits flip for quadrants 2, 3 (sine) and 1, 2 (cosine).
#[inline(always)]
fn quadrant(n: f64, s: f64, c: f64) -> (f64, f64) {
    let q = n as i64 as u64;
    let odd = q & 1 == 1;
    let (a, b) = if odd { (c, s) } else { (s, c) };
    let sin_sign = (q & 2) << 62;
    let cos_sign = (q.wrapping_add(1) & 2) << 62;
    (f64::from_bits(a.to_bits() ^ sin_sign), f64::from_bits(b.to_bits() ^ cos_sign))
}

/// [`sin_cos`] of two angles at once, `[(sin x₀, cos x₀), (sin x₁, cos x₁)]`, with the same
/// results bit for bit: the reduction and both polynomials are written lane by lane so that the
/// compiler can evaluate the two angles in one SIMD register (SSE2 holds two `f64`). Joint loops
/// that need one `sin_cos` per joint take them in pairs.
#[inline(always)]
pub fn sin_cos_pair(x: [f64; 2]) -> [(f64, f64); 2] {
    if x.iter().any(|v| v.is_nan() || v.abs() >= 1.0e5 || *v == 0.0) {
        return [sin_cos(x[0]), sin_cos(x[1])];
    }
    let n = x.map(|v| (v * core::f64::consts::FRAC_2_PI + ROUND) - ROUND);
    let r = [(x[0] - n[0] * PIO2_HI) - n[0] * PIO2_LO, (x[1] - n[1] * PIO2_HI) - n[1] * PIO2_LO];
    let s = [sin_kernel(r[0]), sin_kernel(r[1])];
    let c = [cos_kernel(r[0]), cos_kernel(r[1])];
    [quadrant(n[0], s[0], c[0]), quadrant(n[1], s[1], c[1])]
}

/// [`sin_cos`] of `N` angles at once (`s[i], c[i] = sin x[i], cos x[i]`), with the same results
/// bit for bit, written lane by lane without integer conversions (the quadrant is
/// `n − 4⌊n/4⌋` in floating point) so that the loop vectorises: batched kernels evaluate one
/// angle per state of a chunk in one pass. A chunk with an angle of magnitude ≥ 10⁵ rad or a NaN
/// takes [`sin_cos`] lane by lane.
#[inline(always)]
pub fn sin_cos_lanes<const N: usize>(x: &[f64; N], s: &mut [f64; N], c: &mut [f64; N]) {
    let mut special = false;
    for v in x {
        special |= v.is_nan() | (v.abs() >= 1.0e5);
    }
    if special {
        for i in 0..N {
            (s[i], c[i]) = sin_cos(x[i]);
        }
        return;
    }
    for i in 0..N {
        let n = (x[i] * core::f64::consts::FRAC_2_PI + ROUND) - ROUND;
        let r = (x[i] - n * PIO2_HI) - n * PIO2_LO;
        let (sk, ck) = (sin_kernel(r), cos_kernel(r));
        let q = n - 4.0 * (n * 0.25).floor();
        let odd = (q == 1.0) | (q == 3.0);
        let (a, b) = if odd { (ck, sk) } else { (sk, ck) };
        let a = if q >= 2.0 { -a } else { a };
        // ±0 keeps its sign as the sine, as in `sin_cos`.
        s[i] = if x[i] == 0.0 { x[i] } else { a };
        c[i] = if (q == 1.0) | (q == 2.0) { -b } else { b };
    }
}

/// `atan(t)` for `t ≥ 0` in four pieces (fdlibm's reduction by `atan(½)`, `atan(1)`, `atan(3/2)`,
/// `atan(∞)` with their tails) and an odd polynomial of degree 23 on `|t| < 7/16`.
#[inline(always)]
fn atan_nonnegative(t: f64) -> f64 {
    const HI: [f64; 4] = [
        4.636_476_090_008_060_935_15e-1,
        core::f64::consts::FRAC_PI_4,
        9.827_937_232_473_290_540_82e-1,
        core::f64::consts::FRAC_PI_2,
    ];
    const LO: [f64; 4] = [
        2.269_877_745_296_168_709_24e-17,
        3.061_616_997_868_383_017_93e-17,
        1.390_331_103_123_099_845_16e-17,
        6.123_233_995_736_766_035_87e-17,
    ];
    const T: [f64; 11] = [
        3.333_333_333_333_293_180_27e-1,
        -1.999_999_999_987_648_324_76e-1,
        1.428_571_427_250_346_637_11e-1,
        -1.111_111_040_546_235_578_80e-1,
        9.090_887_133_436_506_561_96e-2,
        -7.691_876_205_044_829_994_95e-2,
        6.661_073_137_387_531_206_69e-2,
        -5.833_570_133_790_573_486_45e-2,
        4.976_877_994_615_932_360_17e-2,
        -3.653_157_274_421_691_552_70e-2,
        1.628_582_011_536_578_236_23e-2,
    ];
    let (id, x) = if t < 0.4375 {
        if t < 3.725_290_298_461_914e-9 {
            return t;
        }
        (usize::MAX, t)
    } else if t < 0.6875 {
        (0, (2.0 * t - 1.0) / (2.0 + t))
    } else if t < 1.1875 {
        (1, (t - 1.0) / (t + 1.0))
    } else if t < 2.4375 {
        (2, (t - 1.5) / (1.0 + 1.5 * t))
    } else {
        (3, -1.0 / t)
    };
    let z = x * x;
    let w = z * z;
    let s1 = z * (T[0] + w * (T[2] + w * (T[4] + w * (T[6] + w * (T[8] + w * T[10])))));
    let s2 = w * (T[1] + w * (T[3] + w * (T[5] + w * (T[7] + w * T[9]))));
    if id == usize::MAX { x - x * (s1 + s2) } else { HI[id] - ((x * (s1 + s2) - LO[id]) - x) }
}

/// `atan2(y, x)` in rad, `(−π, π]`, to within about one unit in the last place of the C
/// library's; zeros, infinities and NaN take [`f64::atan2`] (for its sign conventions).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    if !(x.is_finite() && y.is_finite()) || x == 0.0 || y == 0.0 {
        return y.atan2(x);
    }
    use core::f64::consts::PI;
    const PI_LO: f64 = 1.224_646_799_147_353_177_2e-16;
    let a = atan_nonnegative((y / x).abs());
    let a = if x < 0.0 { PI - (a - PI_LO) } else { a };
    a.copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;

    /// Distance in units of the last place of the larger magnitude (at least of 2⁻¹⁰²²).
    fn ulps(a: f64, b: f64) -> f64 {
        let scale = a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        (a - b).abs() / (scale * f64::EPSILON)
    }

    #[test]
    fn agrees_with_the_c_library_to_an_ulp() {
        let mut rng = Rng::seed_from_u64(3);
        let mut worst = 0.0f64;
        for range in [1.0, 4.0, 10.0, 1e3, 9e4] {
            for _ in 0..200_000 {
                let x = rng.uniform_range(-range, range);
                let (s, c) = sin_cos(x);
                let (s0, c0) = x.sin_cos();
                // Near a zero of sin or cos the result is tiny and its ulp meaningless; compare
                // absolutely there (the argument itself is only known to an ulp of x).
                let tol =
                    |v: f64| if v.abs() < 1e-3 { f64::EPSILON * x.abs().max(1.0) } else { 0.0 };
                let es = if (s - s0).abs() <= tol(s0) { 0.0 } else { ulps(s, s0) };
                let ec = if (c - c0).abs() <= tol(c0) { 0.0 } else { ulps(c, c0) };
                worst = worst.max(es).max(ec);
            }
        }
        assert!(worst <= 1.0, "worst difference {worst} ulp");
    }

    #[test]
    fn pairs_equal_single_calls_bit_for_bit() {
        let mut rng = Rng::seed_from_u64(5);
        let special = [0.0, -0.0, f64::NAN, 2e5, -1e6, f64::INFINITY, 1e-300];
        for k in 0..100_000 {
            let mut x = [rng.uniform_range(-10.0, 10.0), rng.uniform_range(-1e4, 1e4)];
            if k < special.len() * 2 {
                x[k % 2] = special[k / 2];
            }
            let got = sin_cos_pair(x);
            for l in 0..2 {
                let want = sin_cos(x[l]);
                assert_eq!(got[l].0.to_bits(), want.0.to_bits(), "sin {}", x[l]);
                assert_eq!(got[l].1.to_bits(), want.1.to_bits(), "cos {}", x[l]);
            }
        }
    }

    #[test]
    fn lanes_equal_single_calls_bit_for_bit() {
        let mut rng = Rng::seed_from_u64(6);
        let special = [0.0, -0.0, f64::NAN, 2e5, -1e6, f64::INFINITY, 1e-300, -1e-300];
        let (mut fallbacks, mut compared) = (0, 0);
        for k in 0..20_000 {
            let mut x: [f64; 8] = core::array::from_fn(|i| {
                rng.uniform_range(-10.0, 10.0) * if i % 2 == 0 { 1.0 } else { 1e3 }
            });
            // Exact quadrant boundaries and the special values, one per chunk.
            x[k % 8] = match k % 3 {
                0 => special[(k / 3) % special.len()],
                1 => (k % 17) as f64 * core::f64::consts::FRAC_PI_2 - 8.0,
                _ => x[k % 8],
            };
            let (mut s, mut c) = ([0.0; 8], [0.0; 8]);
            sin_cos_lanes(&x, &mut s, &mut c);
            fallbacks += usize::from(x.iter().any(|v| v.is_nan() || v.abs() >= 1e5));
            for l in 0..8 {
                let want = sin_cos(x[l]);
                assert_eq!(s[l].to_bits(), want.0.to_bits(), "sin {}", x[l]);
                assert_eq!(c[l].to_bits(), want.1.to_bits(), "cos {}", x[l]);
                compared += 1;
            }
        }
        // Both paths ran.
        assert!(fallbacks > 1000 && compared - 8 * fallbacks > 100_000, "{fallbacks} {compared}");
    }

    #[test]
    fn atan2_agrees_with_the_c_library() {
        let mut rng = Rng::seed_from_u64(4);
        let mut worst = 0.0f64;
        for scale in [1e-8, 1.0, 1e3, 1e12] {
            for _ in 0..300_000 {
                let (y, x) = (rng.uniform_range(-scale, scale), rng.uniform_range(-1.0, 1.0));
                for (y, x) in [(y, x), (x, y), (y * 1e-9, x), (y, x * 1e-9)] {
                    worst = worst.max(ulps(atan2(y, x), y.atan2(x)));
                }
            }
        }
        assert!(worst <= 2.0, "worst difference {worst} ulp");
        for (y, x) in [
            (0.0, -1.0),
            (-0.0, -1.0),
            (1.0, 0.0),
            (f64::INFINITY, 1.0),
            (f64::NAN, 1.0),
            (1.0, -1e-300),
        ] {
            let (a, b) = (atan2(y, x), y.atan2(x));
            assert!(
                a.to_bits() == b.to_bits() || (a - b).abs() <= 4.0 * f64::EPSILON,
                "{y} {x}: {a} {b}"
            );
        }
    }

    #[test]
    fn special_points_and_fallbacks() {
        use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(-0.0).0.to_bits(), (-0.0f64).to_bits());
        for x in [FRAC_PI_4, FRAC_PI_2, PI, -PI, 2.5 * PI, 1e-300, 5e-324] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(
                (s - s0).abs() <= 2.0 * f64::EPSILON && (c - c0).abs() <= 2.0 * f64::EPSILON,
                "{x}"
            );
        }
        for x in [1e6, -3e7, f64::INFINITY, f64::NAN] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(s.to_bits() == s0.to_bits() || (s.is_nan() && s0.is_nan()));
            assert!(c.to_bits() == c0.to_bits() || (c.is_nan() && c0.is_nan()));
        }
    }
}
