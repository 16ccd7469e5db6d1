//! Concatenation of trajectories end to end, with the continuity at every join checked.

use crate::error::{Error, Result};
use crate::trajectory::{Continuity, Sample, Trajectory};

/// Trajectories played one after the other: piece `k` runs from the sum of the earlier
/// durations. Built by [`Concatenation::new`], which checks that each piece starts where the previous
/// one ends and finds the continuity class of the whole.
pub struct Concatenation {
    pieces: Vec<Box<dyn Trajectory + Send + Sync>>,
    /// Start time (s) of each piece, and the total duration last.
    starts: Vec<f64>,
    continuity: Continuity,
}

impl core::fmt::Debug for Concatenation {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Concatenation")
            .field("pieces", &self.pieces.len())
            .field("starts", &self.starts)
            .field("continuity", &self.continuity)
            .finish()
    }
}

impl Concatenation {
    /// Joins `pieces` (at least one, all of the same dimension). At each join the position must
    /// agree within `tolerance` (absolute, per coordinate); the velocity, acceleration and jerk
    /// are compared with the same tolerance to find the continuity class: the whole is `C(k)`
    /// for the lowest `k` at which a join or a piece breaks.
    ///
    /// # Errors
    /// [`Error::Sequence`] for no pieces or a negative tolerance, [`Error::Dimension`] naming the
    /// piece of the wrong dimension, [`Error::Discontinuous`] naming the pieces and the joint
    /// whose position jumps.
    pub fn new(pieces: Vec<Box<dyn Trajectory + Send + Sync>>, tolerance: f64) -> Result<Self> {
        let Some(first) = pieces.first() else {
            return Err(Error::Sequence { what: "pieces".into(), reason: "none given".into() });
        };
        if tolerance.is_nan() || tolerance < 0.0 {
            return Err(Error::Sequence {
                what: "tolerance".into(),
                reason: format!("must be non-negative, got {tolerance}"),
            });
        }
        let dim = first.dim();
        let mut continuity = first.continuity();
        let mut starts = vec![0.0];
        let (mut end, mut start) = (Sample::zeros(dim), Sample::zeros(dim));
        for (k, piece) in pieces.iter().enumerate() {
            if piece.dim() != dim {
                return Err(Error::Dimension {
                    what: format!("piece {k}"),
                    expected: dim,
                    found: piece.dim(),
                });
            }
            continuity = continuity.min(piece.continuity());
            if k > 0 {
                let previous = &pieces[k - 1];
                previous.sample_into(previous.duration(), &mut end);
                piece.sample_into(0.0, &mut start);
                let jumps = |a: &nalgebra::DVector<f64>, b: &nalgebra::DVector<f64>| {
                    (0..dim).find(|&j| (a[j] - b[j]).abs() > tolerance)
                };
                if let Some(joint) = jumps(&end.position, &start.position) {
                    return Err(Error::Discontinuous {
                        previous: k - 1,
                        segment: k,
                        joint,
                        quantity: "position",
                        gap: start.position[joint] - end.position[joint],
                    });
                }
                let broken = [
                    (&end.velocity, &start.velocity),
                    (&end.acceleration, &start.acceleration),
                    (&end.jerk, &start.jerk),
                ]
                .iter()
                .position(|(a, b)| jumps(a, b).is_some());
                if let Some(order) = broken {
                    continuity = continuity.min(Continuity::C(order as u8));
                }
            }
            let last = *starts.last().unwrap_or(&0.0);
            starts.push(last + piece.duration());
        }
        Ok(Concatenation { pieces, starts, continuity })
    }

    /// The number of pieces.
    pub fn len(&self) -> usize {
        self.pieces.len()
    }

    /// Always false: a `Concatenation` has at least one piece.
    pub fn is_empty(&self) -> bool {
        self.pieces.is_empty()
    }

    /// The start time (s) of piece `k`.
    ///
    /// # Panics
    /// If `k` is out of range.
    pub fn start(&self, k: usize) -> f64 {
        self.starts[k]
    }
}

/// The piece playing at `t` for pieces starting at `starts` (one entry per piece and the total
/// duration last): the last whose start is at or before `t` (a join belongs to the later piece).
pub(crate) fn piece_at(starts: &[f64], t: f64) -> usize {
    starts[1..starts.len() - 1].partition_point(|&s| s <= t)
}

impl Trajectory for Concatenation {
    fn dim(&self) -> usize {
        self.pieces[0].dim()
    }

    fn duration(&self) -> f64 {
        self.starts[self.pieces.len()]
    }

    fn continuity(&self) -> Continuity {
        self.continuity
    }

    fn sample_into(&self, t: f64, out: &mut Sample) {
        let k = piece_at(&self.starts, t);
        self.pieces[k].sample_into(t - self.starts[k], out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polynomial::PolynomialSegment;
    use crate::trapezoid::{Synchronization, TrapezoidMove};

    #[test]
    fn joins_are_checked_and_classified() {
        let a = PolynomialSegment::cubic(&[0.0], &[1.0], &[0.0], &[0.5], 1.0).unwrap();
        let b = PolynomialSegment::cubic(&[1.0], &[2.0], &[0.5], &[0.0], 2.0).unwrap();
        let whole = Concatenation::new(vec![Box::new(a.clone()), Box::new(b)], 1e-12).unwrap();
        // Velocities match; accelerations of two cubics generally do not: C1.
        assert_eq!(whole.continuity(), Continuity::C(1));
        assert!((whole.duration() - 3.0).abs() < 1e-15);
        assert!((whole.sample(1.0).position[0] - 1.0).abs() < 1e-14);
        assert!((whole.sample(3.0).position[0] - 2.0).abs() < 1e-14);
        let gap = PolynomialSegment::cubic(&[1.1], &[2.0], &[0.5], &[0.0], 2.0).unwrap();
        let err = Concatenation::new(vec![Box::new(a.clone()), Box::new(gap)], 1e-9).unwrap_err();
        assert!(matches!(err, Error::Discontinuous { previous: 0, segment: 1, joint: 0, .. }));
        let wrong = TrapezoidMove::rest_to_rest(
            &[0.0, 0.0],
            &[1.0, 1.0],
            &[1.0; 2],
            &[1.0; 2],
            Synchronization::Time,
        )
        .unwrap();
        let err = Concatenation::new(vec![Box::new(a), Box::new(wrong)], 1e-9).unwrap_err();
        assert!(matches!(err, Error::Dimension { expected: 1, found: 2, .. }));
        assert!(Concatenation::new(vec![], 0.0).is_err());
    }
}
