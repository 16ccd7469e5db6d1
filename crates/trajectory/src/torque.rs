//! Torque limits (lecture 6, eq. 85): the joint torques a trajectory needs, `τ(t) = RNEA(q(t),
//! q̇(t), q̈(t))`, checked against per-joint limits on a dense time grid.
//!
//! Torque is not a polynomial in time, so unlike [`limits`](crate::limits) the check samples.
//! Between two samples `h` apart the torque can rise above the sampled values by at most
//! `h/2 · max|τ̇|`; [`TorqueReport::bound`] adds half the largest change between neighbouring
//! samples to the sampled maximum as that margin (an estimate of `h/2 · max|τ̇|` that is exact
//! when `τ` is linear between samples and tightens quadratically as the grid is refined). That
//! margin assumes `τ` continuous: a trajectory whose acceleration jumps (a trapezoid) makes the
//! torque jump too, and a sample on a switch sees one side of it only.

use linkwork_description::Model;
use linkwork_dynamics::{Data, rnea};

use crate::error::{Error, Result, ensure_positive};
use crate::limits::{Quantity, Violation};
use crate::trajectory::{Sample, Trajectory};

/// What [`torques`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueReport {
    /// The sample times (s).
    pub times: Vec<f64>,
    /// Per joint, the largest sampled `|τ|` (N·m or N).
    pub max: Vec<f64>,
    /// Per joint, `max` plus half the largest change between neighbouring samples: the margin
    /// for what lies between them.
    pub bound: Vec<f64>,
    /// The first sample (in time) whose `|τ|` exceeds the limit, if any.
    pub first_violation: Option<Violation>,
}

/// The torques `model` needs to follow `trajectory` (its coordinates are `q`, len nq = nv:
/// revolute and prismatic joints), sampled `samples` + 1 times over the duration, against
/// `max_torque` (len nv; `f64::INFINITY` for no limit).
///
/// # Errors
/// [`Error::Dimension`] if the trajectory's dimension is not the model's nq or nv (free-flyer and
/// continuous joints are not trajectory coordinates), a limit that is not positive, or fewer than
/// two samples or more than 10⁷.
pub fn torques(
    model: &Model,
    trajectory: &dyn Trajectory,
    max_torque: &[f64],
    samples: usize,
) -> Result<TorqueReport> {
    let n = trajectory.dim();
    if model.nq() != n || model.nv() != n {
        return Err(Error::Dimension { what: "trajectory".into(), expected: model.nv(), found: n });
    }
    crate::error::ensure_len("max_torque", max_torque, n)?;
    if let Some(k) = max_torque.iter().position(|t| t.is_nan() || *t <= 0.0) {
        ensure_positive(&format!("max_torque[{k}] (NaN or ≤ 0)"), &[max_torque[k]])?;
    }
    if samples > 10_000_000 {
        return Err(Error::Sequence {
            what: "samples".into(),
            reason: format!("at most 10⁷, got {samples}"),
        });
    }
    if samples < 2 {
        return Err(Error::Sequence {
            what: "samples".into(),
            reason: format!("need at least 2, got {samples}"),
        });
    }
    let mut data = Data::new(model);
    let mut s = Sample::zeros(n);
    let duration = trajectory.duration();
    let times: Vec<f64> = (0..=samples).map(|i| duration * i as f64 / samples as f64).collect();
    let (mut max, mut step) = (vec![0.0f64; n], vec![0.0f64; n]);
    let mut previous: Option<Vec<f64>> = None;
    let mut first_violation = None;
    for &t in &times {
        trajectory.sample_into(t, &mut s);
        let tau = rnea(
            model,
            &mut data,
            s.position.as_slice(),
            s.velocity.as_slice(),
            s.acceleration.as_slice(),
        )
        .map_err(|source| Error::Dynamics { at: format!("t = {t} s"), source })?;
        for k in 0..n {
            max[k] = max[k].max(tau[k].abs());
            if first_violation.is_none() && tau[k].abs() > max_torque[k] {
                first_violation = Some(Violation {
                    joint: k,
                    quantity: Quantity::Torque,
                    time: t,
                    value: tau[k],
                    limit: max_torque[k],
                });
            }
            if let Some(p) = &previous {
                step[k] = step[k].max((tau[k] - p[k]).abs());
            }
        }
        previous = Some(tau.as_slice().to_vec());
    }
    let bound = max.iter().zip(&step).map(|(m, d)| m + 0.5 * d).collect();
    Ok(TorqueReport { times, max, bound, first_violation })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{JerkLimited, JerkLimits, Synchronization};
    use linkwork_description::{robots, urdf::UrdfOptions};

    #[test]
    fn puma_torques_converge_and_violations_are_found() {
        let model = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
        let q0 = [0.0, -0.8, 0.5, 0.0, 0.4, 0.0];
        let q1 = [1.0, 0.2, -0.4, 1.0, -0.3, 1.0];
        // Jerk-limited, so that q̈ and hence τ are continuous in time.
        let limits =
            JerkLimits { velocity: vec![1.0; 6], acceleration: vec![3.0; 6], jerk: vec![20.0; 6] };
        let m = JerkLimited::rest_to_rest(&q0, &q1, &limits, Synchronization::Time).unwrap();
        // 199 samples: not a subset of the 4001, so the coarse grid can miss the peaks.
        let coarse = torques(&model, &m, &[f64::INFINITY; 6], 199).unwrap();
        let fine = torques(&model, &m, &[f64::INFINITY; 6], 4000).unwrap();
        for k in 0..6 {
            // The fine maximum lies within the coarse bound, and the margin is not empty talk:
            // it is small next to the torque (the grid resolves the motion).
            assert!(fine.max[k] <= coarse.bound[k] + 1e-9, "joint {k}");
            assert!(coarse.bound[k] - coarse.max[k] <= 0.05 * fine.max[k] + 1e-9, "joint {k}");
        }
        assert!((0..6).any(|k| fine.max[k] > coarse.max[k]), "the coarse grid misses some peak");
        assert_eq!(coarse.first_violation, None);
        // A limit below the shoulder's gravity torque is broken at the very start.
        let mut limits = [f64::INFINITY; 6];
        limits[1] = 0.5 * fine.max[1];
        let r = torques(&model, &m, &limits, 500).unwrap();
        let v = r.first_violation.unwrap();
        assert_eq!((v.joint, v.quantity, v.time), (1, Quantity::Torque, 0.0));
        assert!(v.value.abs() > limits[1]);
        assert!(torques(&model, &m, &[1.0; 5], 10).is_err());
        assert!(torques(&model, &m, &[0.0; 6], 10).is_err());
    }
}
