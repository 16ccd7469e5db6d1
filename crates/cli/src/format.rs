//! Plain-text formatting of numbers, vectors and matrices for the terminal.

use linkwork::geometry::{Matrix3, Matrix4};

/// `[ a,  b,  c]` with `decimals` digits after the point and signs aligned; entries of 1e9 or
/// more in size in scientific notation (see [`number`]).
pub(crate) fn vector(values: &[f64], decimals: usize) -> String {
    let width = decimals + 3;
    let parts: Vec<String> =
        values.iter().map(|v| format!("{:>width$}", number(*v, decimals))).collect();
    format!("[{}]", parts.join(", "))
}

/// The rows of a matrix, one per line, each indented by `indent` spaces.
pub(crate) fn rows(rows: &[Vec<f64>], decimals: usize, indent: usize) -> String {
    rows.iter()
        .map(|r| format!("{:indent$}{}", "", vector(r, decimals)))
        .collect::<Vec<_>>()
        .join("\n")
}

pub(crate) fn matrix3_rows(m: &Matrix3<f64>) -> Vec<Vec<f64>> {
    (0..3).map(|r| (0..3).map(|c| m[(r, c)]).collect()).collect()
}

pub(crate) fn matrix4_rows(m: &Matrix4<f64>) -> Vec<Vec<f64>> {
    (0..4).map(|r| (0..4).map(|c| m[(r, c)]).collect()).collect()
}

/// `v` with `decimals` digits after the point, or in scientific notation (with as many
/// significant digits) when it is 1e9 or more in size, so that 1e300 is not printed as 301 digits.
pub(crate) fn number(v: f64, decimals: usize) -> String {
    if v.is_finite() && v.abs() >= 1e9 {
        format!("{v:.decimals$e}")
    } else {
        format!("{:.decimals$}", clean(v, decimals))
    }
}

/// `v` in at most six significant digits, trailing zeros dropped: as a decimal between 1e-4 and
/// 1e7, in exponent notation outside (a rate of 1e-300 Hz is not printed as 300 digits, its
/// period not as 9.999999999999999e299).
pub(crate) fn short(v: f64) -> String {
    let trim = |m: &str| -> String {
        if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            m.to_owned()
        }
    };
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if (1e-4..1e7).contains(&v.abs()) {
        let digits = usize::try_from(5 - v.abs().log10().floor() as i64).unwrap_or(0);
        return trim(&format!("{v:.digits$}"));
    }
    let e = format!("{v:.5e}");
    match e.split_once('e') {
        Some((m, x)) => format!("{}e{x}", trim(m)),
        None => e,
    }
}

/// Values that print as zero print as "0.000…", never "-0.000…".
fn clean(v: f64, decimals: usize) -> f64 {
    let half_unit = 0.5 * 10f64.powi(-i32::try_from(decimals).unwrap_or(i32::MAX));
    if v.abs() < half_unit { 0.0 } else { v }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers_keep_six_digits() {
        assert_eq!(short(1.0 / 1e-300), "1e300");
        assert_eq!(short(1e-300), "1e-300");
        assert_eq!(short(1000.0), "1000");
        assert_eq!(short(0.001), "0.001");
        assert_eq!(short(1.0 / 3.0), "0.333333");
        assert_eq!(short(-2.5e-7), "-2.5e-7");
        assert_eq!(short(123456789.0), "1.23457e8");
        assert_eq!(short(0.0), "0");
        assert_eq!(short(f64::NAN), "NaN");
    }

    #[test]
    fn vectors_align_and_drop_negative_zero() {
        assert_eq!(vector(&[1.0, -0.5, -0.0], 3), "[ 1.000, -0.500,  0.000]");
        assert_eq!(vector(&[-1e-9], 3), "[ 0.000]");
        assert_eq!(rows(&[vec![1.0], vec![2.0]], 1, 2), "  [ 1.0]\n  [ 2.0]");
        // Huge entries (a prismatic joint at 1e308 m) are not printed as 300 digits.
        assert_eq!(vector(&[-1.2246e292, 0.5], 2), "[-1.22e292,  0.50]");
    }
}
