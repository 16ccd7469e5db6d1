//! numpy arrays in and out. Inputs are borrowed without a copy when they are contiguous float64
//! arrays (the fast path of every call); anything else numpy can turn into floats (lists, int
//! arrays, strided views) is converted once. Every input is checked for its shape and for NaN
//! and infinities, and the exception names the argument and the entry.

use numpy::ndarray::{Array2, Array3, ShapeBuilder};
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;

use linkwork::geometry::{Matrix4, Num, Pose};

use crate::errors::{Kind, dimension, error};

/// A 1-D float input: borrowed from a contiguous float64 array, or converted.
pub(crate) enum Floats<'py> {
    /// A contiguous float64 numpy array, read in place.
    Array(PyReadonlyArray1<'py, f64>),
    /// Converted from something else.
    Owned(Vec<f64>),
}

impl Floats<'_> {
    /// The values.
    pub(crate) fn as_slice(&self) -> &[f64] {
        match self {
            // Only contiguous arrays are kept as `Array` (see `floats`).
            Floats::Array(a) => a.as_slice().unwrap_or(&[]),
            Floats::Owned(v) => v,
        }
    }
}

/// The argument as a float64 numpy array of any shape, converted by numpy when it is not one.
fn as_float_array<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return aligned(a.clone());
    }
    let py = obj.py();
    // pinocchio.SE3 (`homogeneous`) and spatialmath's SE3 (`A`) as 4x4 matrices.
    let obj = match (obj.getattr("homogeneous"), obj.getattr("A")) {
        (Ok(h), _) if !obj.is_instance_of::<pyo3::types::PyList>() => h,
        (_, Ok(a)) if a.is_instance_of::<numpy::PyUntypedArray>() => a,
        _ => obj.clone(),
    };
    let numpy = py.import("numpy")?;
    let not_numbers = |e: PyErr| {
        pyo3::exceptions::PyTypeError::new_err(format!("{what} must be an array of numbers: {e}"))
    };
    let array = numpy.call_method1("asarray", (&obj,)).map_err(not_numbers)?;
    // Integers and floats convert exactly enough; complex numbers, strings, booleans and
    // objects are refused rather than cast (numpy would drop an imaginary part with a warning).
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let dtype = array.getattr("dtype")?.str()?.to_string();
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "{what} must be an array of real numbers, got dtype {dtype}"
        )));
    }
    let converted = array.call_method1("astype", ("float64",)).map_err(not_numbers)?;
    aligned(converted.cast_into::<PyArrayDyn<f64>>()?)
}

/// `a`, or an aligned copy of it: a float64 array whose data is not 8-byte aligned (a view into
/// a byte buffer, as dask and other serialisers make) cannot be read in place.
fn aligned(a: Bound<'_, PyArrayDyn<f64>>) -> PyResult<Bound<'_, PyArrayDyn<f64>>> {
    if a.is_aligned() {
        return Ok(a);
    }
    let copy = a.py().import("numpy")?.call_method1("array", (&a, "float64"))?;
    Ok(copy.cast_into::<PyArrayDyn<f64>>()?)
}

fn check_finite(what: &str, values: &[f64], shape: &[usize]) -> PyResult<()> {
    if let Some(k) = values.iter().position(|x| !x.is_finite()) {
        let index = match shape {
            [_, cols] if *cols > 0 => format!("[{}, {}]", k / cols, k % cols),
            [_, m, n] if *m > 0 && *n > 0 => {
                format!("[{}, {}, {}]", k / (m * n), (k / n) % m, k % n)
            }
            _ => format!("[{k}]"),
        };
        return Err(error(Kind::NonFinite, format!("{what}{index} is not finite: {}", values[k])));
    }
    Ok(())
}

/// A 1-D float input of any length, every entry finite.
pub(crate) fn floats<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<Floats<'py>> {
    let values = match obj.cast::<PyArray1<f64>>() {
        // The fast path: read in place.
        Ok(a) if a.is_aligned() && a.is_contiguous() => Floats::Array(a.readonly()),
        _ => {
            let a = as_float_array(obj, what)?;
            if a.ndim() != 1 {
                return Err(dimension(format!(
                    "{what} must be a 1-D array, got shape {:?}",
                    a.shape()
                )));
            }
            Floats::Owned(a.readonly().as_array().iter().copied().collect())
        }
    };
    check_finite(what, values.as_slice(), &[])?;
    Ok(values)
}

/// A 1-D float input of length `len`; `expected` says where the length comes from (e.g.
/// `nq = 7 of "panda"`).
pub(crate) fn vector<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
    len: usize,
    expected: impl FnOnce() -> String,
) -> PyResult<Floats<'py>> {
    let values = floats(obj, what)?;
    let n = values.as_slice().len();
    if n != len {
        return Err(dimension(format!("{what} has {n} values, expected {len} ({})", expected())));
    }
    Ok(values)
}

/// A 2-D float input, row-major and contiguous: borrowed or converted.
pub(crate) enum Rows<'py> {
    /// A C-contiguous float64 numpy array, read in place.
    Array(PyReadonlyArray2<'py, f64>),
    /// Converted (row-major).
    Owned(Vec<f64>),
}

/// A 2-D input: its rows, each `cols` long.
pub(crate) struct Matrix<'py> {
    values: Rows<'py>,
    /// Rows.
    pub(crate) rows: usize,
    /// Columns.
    pub(crate) cols: usize,
}

impl Matrix<'_> {
    /// All values, row after row.
    pub(crate) fn as_slice(&self) -> &[f64] {
        match &self.values {
            Rows::Array(a) => a.as_slice().unwrap_or(&[]),
            Rows::Owned(v) => v,
        }
    }

    /// Row `i`.
    pub(crate) fn row(&self, i: usize) -> &[f64] {
        &self.as_slice()[i * self.cols..(i + 1) * self.cols]
    }

    /// The rows as vectors (for the library calls that take `&[Vec<f64>]`).
    pub(crate) fn to_vecs(&self) -> Vec<Vec<f64>> {
        (0..self.rows).map(|i| self.row(i).to_vec()).collect()
    }
}

/// A 2-D float input with `cols` columns when given (any number of rows), every entry finite.
/// A 1-D input is refused: a batch of one is `x[None, :]`.
pub(crate) fn matrix<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
    cols: Option<(usize, &dyn Fn() -> String)>,
) -> PyResult<Matrix<'py>> {
    let a = as_float_array(obj, what)?;
    if a.ndim() != 2 {
        return Err(dimension(format!(
            "{what} must be a 2-D array (one row per case), got shape {:?}",
            a.shape()
        )));
    }
    let (rows, n) = (a.shape()[0], a.shape()[1]);
    if let Some((want, expected)) = cols
        && n != want
    {
        return Err(dimension(format!(
            "{what} has rows of {n} values, expected {want} ({})",
            expected()
        )));
    }
    let a = a.cast_into::<PyArray2<f64>>()?;
    let ro = a.readonly();
    let values = if ro.as_slice().is_ok() && a.is_c_contiguous() {
        Rows::Array(ro)
    } else {
        Rows::Owned(ro.as_array().iter().copied().collect())
    };
    let m = Matrix { values, rows, cols: n };
    check_finite(what, m.as_slice(), &[rows, n])?;
    Ok(m)
}

/// A rigid transform given as a 4x4 homogeneous matrix (array-like, `pinocchio.SE3` or
/// spatialmath's `SE3`): the rotation orthonormal to 1e-6 and the bottom row `[0, 0, 0, 1]`.
pub(crate) fn pose(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Pose> {
    let a = as_float_array(obj, what)?;
    if a.shape() != [4, 4] {
        return Err(dimension(format!(
            "{what} must be a 4x4 homogeneous matrix, got shape {:?}",
            a.shape()
        )));
    }
    let ro = a.readonly();
    let view = ro.as_array();
    let values: Vec<f64> = view.iter().copied().collect();
    check_finite(what, &values, &[4, 4])?;
    let m = Matrix4::from_row_slice(&values);
    Pose::from_matrix4_with_tolerance(&m, 1e-6)
        .map_err(|e| error(Kind::Geometry, format!("{what}: {e}")))
}

/// A stack of 4x4 transforms, shape `(B, 4, 4)`.
pub(crate) fn poses(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Pose>> {
    let a = as_float_array(obj, what)?;
    if a.ndim() != 3 || a.shape()[1..] != [4, 4] {
        return Err(dimension(format!("{what} must have shape (B, 4, 4), got {:?}", a.shape())));
    }
    let ro = a.readonly();
    let values: Vec<f64> = ro.as_array().iter().copied().collect();
    check_finite(what, &values, &[a.shape()[0], 4, 4])?;
    values
        .chunks_exact(16)
        .enumerate()
        .map(|(i, c)| {
            Pose::from_matrix4_with_tolerance(&Matrix4::from_row_slice(c), 1e-6)
                .map_err(|e| error(Kind::Geometry, format!("{what}[{i}]: {e}")))
        })
        .collect()
}

/// A float64 1-D array holding a copy of `values`.
pub(crate) fn vec_out<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, values)
}

/// A `rows × cols` float64 array of column-major `values` (nalgebra's layout), Fortran-ordered:
/// one copy, no transposition.
pub(crate) fn mat_out<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    column_major: &[f64],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = Array2::from_shape_vec((rows, cols).f(), column_major.to_vec())
        .map_err(|e| dimension(format!("internal shape error: {e}")))?;
    Ok(PyArray2::from_owned_array(py, a))
}

/// A row-major `rows × cols` float64 array that takes over `values` (no copy).
pub(crate) fn rows_out(
    py: Python<'_>,
    rows: usize,
    cols: usize,
    values: Vec<f64>,
) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let a = Array2::from_shape_vec((rows, cols), values)
        .map_err(|e| dimension(format!("internal shape error: {e}")))?;
    Ok(PyArray2::from_owned_array(py, a))
}

/// A `(n, rows, cols)` float64 array that takes over row-major `values`.
pub(crate) fn stack_out(
    py: Python<'_>,
    shape: (usize, usize, usize),
    values: Vec<f64>,
) -> PyResult<Bound<'_, PyArray3<f64>>> {
    let a = Array3::from_shape_vec(shape, values)
        .map_err(|e| dimension(format!("internal shape error: {e}")))?;
    Ok(PyArray3::from_owned_array(py, a))
}

/// The 16 entries of `pose` as a homogeneous matrix, row after row.
pub(crate) fn pose_rows(pose: &Pose) -> [f64; 16] {
    let r = pose.rotation.matrix();
    let p = &pose.translation;
    [
        r[(0, 0)],
        r[(0, 1)],
        r[(0, 2)],
        p.x,
        r[(1, 0)],
        r[(1, 1)],
        r[(1, 2)],
        p.y,
        r[(2, 0)],
        r[(2, 1)],
        r[(2, 2)],
        p.z,
        0.0,
        0.0,
        0.0,
        1.0,
    ]
}

/// `pose` as a 4x4 homogeneous float64 array.
pub(crate) fn pose_out<'py>(py: Python<'py>, pose: &Pose) -> PyResult<Bound<'py, PyArray2<f64>>> {
    rows_out(py, 4, 4, pose_rows(pose).to_vec())
}

/// A message's number as the library prints them.
pub(crate) fn num(x: f64) -> String {
    Num(x).to_string()
}

/// A positive finite float argument.
pub(crate) fn positive(what: &str, value: f64) -> PyResult<f64> {
    if !value.is_finite() {
        return Err(error(Kind::NonFinite, format!("{what} is not finite: {value}")));
    }
    if value <= 0.0 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what} must be positive, got {}",
            num(value)
        )));
    }
    Ok(value)
}
