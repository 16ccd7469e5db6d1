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

/// Values that print as zero print as "0.000…", never "-0.000…".
fn clean(v: f64, decimals: usize) -> f64 {
    let half_unit = 0.5 * 10f64.powi(-i32::try_from(decimals).unwrap_or(i32::MAX));
    if v.abs() < half_unit { 0.0 } else { v }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vectors_align_and_drop_negative_zero() {
        assert_eq!(vector(&[1.0, -0.5, -0.0], 3), "[ 1.000, -0.500,  0.000]");
        assert_eq!(vector(&[-1e-9], 3), "[ 0.000]");
        assert_eq!(rows(&[vec![1.0], vec![2.0]], 1, 2), "  [ 1.0]\n  [ 2.0]");
        // Huge entries (a prismatic joint at 1e308 m) are not printed as 300 digits.
        assert_eq!(vector(&[-1.2246e292, 0.5], 2), "[-1.22e292,  0.50]");
    }
}
