#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
#![allow(clippy::unwrap_used, clippy::panic)]

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, Dim, Matrix, Matrix3, Matrix4, RawStorage, Vector3};
use serde_json::Value;

/// The workspace root (the parent of `crates/`).
fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `crates/OWNER/tests/fixtures/NAME`, the one place a fixture is kept.
pub fn fixture_path(owner: &str, name: &str) -> PathBuf {
    workspace().join("crates").join(owner).join("tests/fixtures").join(name)
}

/// `robots/NAME`: the URDF files and DH tables shipped with the project.
pub fn robot_path(name: &str) -> PathBuf {
    workspace().join("robots").join(name)
}

/// The JSON fixture `NAME` of crate directory `OWNER` (e.g. `("dynamics",
/// "pinocchio_dynamics.json")`).
///
/// # Panics
/// If the file is missing or is not JSON, naming it.
pub fn fixture(owner: &str, name: &str) -> Value {
    let path = fixture_path(owner, name);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{} is not JSON: {e}", path.display()))
}

/// The elements of JSON array `v`, which must have at least `at_least` of them: a fixture test
/// asserts how much it compares, so that an empty or truncated fixture fails.
///
/// # Panics
/// If `v` is not an array or is shorter.
pub fn array(v: &Value, at_least: usize) -> &[Value] {
    let items = v.as_array().unwrap_or_else(|| panic!("not a JSON array: {v}"));
    assert!(
        items.len() >= at_least,
        "{} elements where at least {at_least} were expected",
        items.len()
    );
    items
}

/// A JSON number, or the strings `"inf"`, `"-inf"` and `"nan"` that the fixtures use for what
/// JSON cannot write.
///
/// # Panics
/// For anything else.
pub fn num(v: &Value) -> f64 {
    match v {
        Value::String(s) if s == "inf" => f64::INFINITY,
        Value::String(s) if s == "-inf" => f64::NEG_INFINITY,
        Value::String(s) if s == "nan" => f64::NAN,
        _ => v.as_f64().unwrap_or_else(|| panic!("not a number: {v}")),
    }
}

/// A JSON array of numbers.
pub fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap_or_else(|| panic!("not a JSON array: {v}")).iter().map(num).collect()
}

/// A JSON array of rows of numbers (row-major).
pub fn rows(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap_or_else(|| panic!("not a JSON array: {v}")).iter().map(floats).collect()
}

/// A row-major JSON matrix of any size.
///
/// # Panics
/// If its rows differ in length.
pub fn matrix(v: &Value) -> DMatrix<f64> {
    let rows = rows(v);
    let n = rows.first().map_or(0, Vec::len);
    assert!(rows.iter().all(|r| r.len() == n), "ragged matrix: {v}");
    DMatrix::from_fn(rows.len(), n, |r, c| rows[r][c])
}

/// A row-major 3 × 3 JSON matrix.
pub fn matrix3(v: &Value) -> Matrix3<f64> {
    let m = matrix(v);
    assert_eq!(m.shape(), (3, 3), "not 3 × 3: {v}");
    Matrix3::from_fn(|r, c| m[(r, c)])
}

/// A row-major 4 × 4 JSON matrix.
pub fn matrix4(v: &Value) -> Matrix4<f64> {
    let m = matrix(v);
    assert_eq!(m.shape(), (4, 4), "not 4 × 4: {v}");
    Matrix4::from_fn(|r, c| m[(r, c)])
}

/// A JSON array of three numbers.
pub fn vector3(v: &Value) -> Vector3<f64> {
    let x = floats(v);
    assert_eq!(x.len(), 3, "not 3 numbers: {v}");
    Vector3::from_column_slice(&x)
}

/// `|x|`, or infinity when `x` is NaN.
fn magnitude(x: f64) -> f64 {
    if x.is_nan() { f64::INFINITY } else { x.abs() }
}

/// The largest `|a[i] − b[i]|`, with NaN (or an infinite difference) counted as infinite, so a
/// comparison `max_diff(a, b) < tol` fails whenever either side has a NaN.
///
/// # Panics
/// If the lengths differ.
pub fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "compared vectors of different lengths");
    a.iter().zip(b).map(|(x, y)| magnitude(x - y)).fold(0.0, f64::max)
}

/// The largest absolute entry, NaN counted as infinite: the NaN-aware `.abs().max()`.
pub trait MaxAbs {
    /// The largest `|x|` over the entries (0 when there are none), infinite if any is NaN.
    fn max_abs(&self) -> f64;
}

impl MaxAbs for [f64] {
    fn max_abs(&self) -> f64 {
        self.iter().copied().map(magnitude).fold(0.0, f64::max)
    }
}

impl MaxAbs for Vec<f64> {
    fn max_abs(&self) -> f64 {
        self.as_slice().max_abs()
    }
}

impl<R: Dim, C: Dim, S: RawStorage<f64, R, C>> MaxAbs for Matrix<f64, R, C, S> {
    fn max_abs(&self) -> f64 {
        self.iter().copied().map(magnitude).fold(0.0, f64::max)
    }
}

/// A URDF of `n + 1` links and `n` revolute joints with inertias, for tests and benchmarks at
/// scale: a serial chain (each link the child of the one before, 0.1 m apart) or, with `star`,
/// every link a child of the root.
pub fn large_urdf(n: usize, star: bool) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(400 * (n + 1));
    s.push_str("<robot name=\"large\">\n");
    for i in 0..=n {
        let _ = writeln!(
            s,
            "<link name=\"l{i}\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
        );
    }
    for i in 0..n {
        let parent = if star { 0 } else { i };
        let _ = writeln!(
            s,
            "<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{parent}\"/><child link=\"l{}\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>",
            i + 1
        );
    }
    s.push_str("</robot>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_and_infinity_are_never_small() {
        assert_eq!(max_diff(&[], &[]), 0.0);
        assert_eq!(max_diff(&[f64::NAN], &[f64::NAN]), f64::INFINITY);
        assert_eq!(max_diff(&[f64::INFINITY], &[f64::INFINITY]), f64::INFINITY);
        assert_eq!(max_diff(&[0.0, 1.0, f64::NAN], &[0.0, 1.0, 0.0]), f64::INFINITY);
        assert_eq!(vec![1.0, f64::NAN, -2.0].max_abs(), f64::INFINITY);
        assert_eq!(DMatrix::from_row_slice(1, 3, &[1.0, -4.0, 2.0]).max_abs(), 4.0);
        assert_eq!(num(&serde_json::json!("-inf")), f64::NEG_INFINITY);
    }

    #[test]
    #[should_panic(expected = "0 elements where at least 1 were expected")]
    fn an_empty_fixture_array_fails() {
        array(&serde_json::json!([]), 1);
    }
}
