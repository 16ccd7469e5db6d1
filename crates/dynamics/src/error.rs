//! The crate's one error type.

/// Result alias of this crate.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// What can go wrong in dynamics, with the offending names and values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A value that must be finite is not.
    #[error("{what} is not finite: {value}")]
    NotFinite {
        /// Which value, e.g. `v[3]`.
        what: String,
        /// The value.
        value: f64,
    },
    /// A matrix that must be invertible (positive definite) is not.
    #[error("{what} is singular")]
    Singular {
        /// Which matrix, and where the factorisation failed.
        what: String,
    },
    /// An input that is out of range, e.g. a negative armature.
    #[error("invalid input: {reason}")]
    Invalid {
        /// What is wrong, with the value.
        reason: String,
    },
    /// A result overflowed although every input is finite: the inputs (or the model's values) are
    /// beyond what `f64` arithmetic carries through the algorithm.
    #[error(
        "{output} overflowed to {value} from finite inputs (the largest in magnitude is {input} = \
         {input_value:e}): inputs this large are beyond f64 arithmetic"
    )]
    Overflow {
        /// Which result entry, e.g. `τ[3]` or `M[0][2]`.
        output: String,
        /// Its value (infinite or NaN).
        value: f64,
        /// The input entry of largest magnitude, e.g. `v[1]`.
        input: String,
        /// Its value.
        input_value: f64,
    },
    /// A name lookup or model property failed (from `linkwork-description`).
    #[error(transparent)]
    Model(#[from] linkwork_description::Error),
}

/// Checks that every entry of `values` is finite; the error names `what[i]`.
pub fn ensure_finite(what: &str, values: &[f64]) -> Result<()> {
    linkwork_geometry::check_finite(what, values, |what, value| Error::NotFinite { what, value })
}

/// Values of at most this magnitude cannot overflow the mass matrix or the Coriolis matrix: on a
/// model of at most [`SAFE_BODIES`] bodies whose masses, first moments, inertias, placement
/// lengths, armatures and gravity are at most `B` = 1e30 in magnitude, with inputs at most `B`,
/// a body's distance from a joint is at most `2nB`, its rotational inertia about it
/// `B·(2nB)²`, a world velocity `nB` (angular) or `2n²B²` (linear), so an entry of `M` is at
/// most `4n³B³` ≈ 4e111 and of `C` about `4n⁴B⁴` ≈ 4e148 for `n` = 10⁷, far from f64's
/// 1.8e308. CRBA and the Coriolis matrix skip their O(nv²) result check there (one pass over
/// `q` and `v` decides it); elsewhere they check every entry.
pub(crate) const SAFE_MAGNITUDE: f64 = 1e30;

/// The body count up to which [`SAFE_MAGNITUDE`] holds.
pub(crate) const SAFE_BODIES: usize = 10_000_000;

/// Whether every entry of `values` is at most `limit` in magnitude (false for NaN); one
/// branch-free pass.
#[inline(always)]
pub(crate) fn within(values: &[f64], limit: f64) -> bool {
    values.iter().fold(true, |ok, x| ok & (x.abs() <= limit))
}

/// The named inputs of one call (`("q", q)`, `("v", v)`, …), for the errors of [`check_inputs`]
/// and [`check_output`].
pub(crate) type Inputs<'a> = &'a [(&'static str, &'a [f64])];

/// The boundary check of every algorithm: each input entry finite, else [`Error::NotFinite`]
/// naming it (`v[3]`). One branch-free pass per input.
#[inline(always)]
pub(crate) fn check_inputs(inputs: Inputs<'_>) -> Result<()> {
    for &(what, values) in inputs {
        if !linkwork_geometry::all_finite(values) {
            return Err(first_not_finite(what, values));
        }
    }
    Ok(())
}

/// The check of an algorithm's result: every entry finite, else [`Error::Overflow`] naming the
/// entry and the largest input. `rows` is the row count of a column-major matrix (entries named
/// `M[r][c]`), 0 for a vector (`τ[k]`).
#[inline(always)]
pub(crate) fn check_output(
    output: &'static str,
    values: &[f64],
    rows: usize,
    inputs: Inputs<'_>,
) -> Result<()> {
    if linkwork_geometry::all_finite(values) {
        Ok(())
    } else {
        Err(overflow(output, values, rows, inputs))
    }
}

#[cold]
#[inline(never)]
fn first_not_finite(what: &str, values: &[f64]) -> Error {
    match ensure_finite(what, values) {
        Err(e) => e,
        Ok(()) => Error::Invalid { reason: format!("{what} was reported not finite") },
    }
}

#[cold]
#[inline(never)]
fn overflow(output: &str, values: &[f64], rows: usize, inputs: Inputs<'_>) -> Error {
    let k = values.iter().position(|x| !x.is_finite()).unwrap_or(0);
    let entry = if rows == 0 {
        format!("{output}[{k}]")
    } else {
        format!("{output}[{}][{}]", k % rows, k / rows)
    };
    overflow_of(entry, values.get(k).copied().unwrap_or(f64::NAN), inputs)
}

/// [`Error::Overflow`] of the intermediate or result `entry` (already named), with the largest
/// of `inputs`.
#[cold]
#[inline(never)]
pub(crate) fn overflow_of(entry: String, value: f64, inputs: Inputs<'_>) -> Error {
    let largest = inputs
        .iter()
        .flat_map(|&(what, v)| v.iter().enumerate().map(move |(i, x)| (what, i, *x)))
        .max_by(|a, b| a.2.abs().total_cmp(&b.2.abs()));
    let (input, input_value) = match largest {
        Some((what, i, x)) => (format!("{what}[{i}]"), x),
        None => ("(no input)".to_string(), 0.0),
    };
    Error::Overflow { output: entry, value, input, input_value }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_name_the_first_non_finite_entry() {
        let q = [0.0, 1.0];
        let v = [2.0, f64::NAN, f64::INFINITY];
        assert_eq!(check_inputs(&[("q", &q)]), Ok(()));
        let e = check_inputs(&[("q", &q), ("v", &v)]).unwrap_err().to_string();
        assert_eq!(e, "v[1] is not finite: NaN");
    }

    #[test]
    fn an_overflowed_output_names_its_entry_and_the_largest_input() {
        let v = [3.0, -1e200];
        let q = [1e3];
        let tau = [1.0, f64::INFINITY];
        let e = check_output("τ", &tau, 0, &[("q", &q), ("v", &v)]).unwrap_err();
        assert_eq!(
            e,
            Error::Overflow {
                output: "τ[1]".into(),
                value: f64::INFINITY,
                input: "v[1]".into(),
                input_value: -1e200
            }
        );
        // Column-major matrix entries are named by row and column.
        let m = [1.0, 2.0, 3.0, f64::NEG_INFINITY];
        let e = check_output("M", &m, 2, &[("q", &q)]).unwrap_err().to_string();
        assert!(e.starts_with("M[1][1] overflowed to -inf from finite inputs (the largest in magnitude is q[0] = 1e3)"), "{e}");
        assert_eq!(check_output("M", &[0.0; 4], 2, &[("q", &q)]), Ok(()));
    }
}
