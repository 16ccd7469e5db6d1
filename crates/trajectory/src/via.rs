//! Cartesian motion through via points with blends (lecture 6, "motion continuous via waypoints,
//! full velocity and acceleration"): straight segments between tool poses, each at constant
//! linear and angular velocity, joined by parabolic blends in which the velocity changes at
//! constant rate from one segment's to the next's. The tool passes near — not through — each
//! interior via point, by a distance the blend sets; it starts and stops at rest exactly at the
//! first and last poses.
//!
//! **Position.** In a blend of duration `t_b` centred on via point `p` (at time `t_c`), with
//! velocities `v_a` before and `v_b` after, the tool point moves as
//! `p + v_a f_a(τ) + v_b f_b(τ)`, `τ = t − t_c + t_b/2 ∈ [0, t_b]`, with
//! `f_a = −(t_b − τ)²/(2 t_b)` and `f_b = τ²/(2 t_b)`: position and velocity join the segments',
//! the acceleration is `(v_b − v_a)/t_b` throughout, and at the blend's middle the tool point is
//! `|v_b − v_a| t_b / 8` from `p` (the closest approach, if the two speeds are equal; a bound on
//! it otherwise).
//!
//! **Orientation.** The same weights on the group: `R(τ) = Exp(ω_b f_b) · Exp(ω_a f_a) · R_p`
//! with `ω_a`, `ω_b` the segments' (world) angular velocities. It joins the segments'
//! orientation and angular velocity at both ends, and its angular velocity
//! `ω = f_b′ ω_b + Exp(ω_b f_b) f_a′ ω_a` never exceeds the larger of `|ω_a|`, `|ω_b|`
//! (`f_a′ + f_b′ = 1`, both in `[0, 1]`). Its angular acceleration is at most
//! `|ω_b − ω_a|/t_b + ¾ |ω_a| |ω_b|` (the rotation `Exp(ω_b f_b)` turns `ω_a` by at most
//! `|ω_b| t_b/2`); the blend is made long enough to keep that within the limit.
//!
//! **Timing.** Each segment runs at the speed its linear or angular velocity limit allows, and
//! each blend takes the shortest time the acceleration limits allow. Where two blends would
//! overlap on a short segment, or a blend would pass farther from its via point than a
//! requested `max_deviation`, the neighbouring segments are slowed down until neither happens.

use linkwork_geometry::{Motion, Pose, Rotation3, Vector3, so3};

use crate::cartesian::CartesianLimits;
use crate::error::{Error, Result, ensure_finite, ensure_positive};

/// A Cartesian motion through via poses with parabolic blends, from rest to rest.
#[derive(Clone, Debug)]
pub struct CartesianViaPath {
    poses: Vec<Pose>,
    /// Per segment, the linear velocity (m/s) and angular velocity (rad/s, world).
    linear: Vec<Vector3<f64>>,
    angular: Vec<Vector3<f64>>,
    /// Per via point, the time the blend is centred on (s) and its duration (s).
    centres: Vec<f64>,
    blends: Vec<f64>,
}

/// The segment velocities and blend durations for speed factors `kappa` (one per segment).
struct Plan {
    linear: Vec<Vector3<f64>>,
    angular: Vec<Vector3<f64>>,
    /// Per segment, its duration between blend centres (s).
    durations: Vec<f64>,
    blends: Vec<f64>,
}

impl CartesianViaPath {
    /// Through `poses` (`X_W,tool`, at least 2) within `limits` (trapezoidal: `limits.jerk` must
    /// be `None`, blends are parabolic). With `max_deviation` (m), no interior via point is
    /// passed farther than that.
    ///
    /// # Errors
    /// Fewer than 2 poses, poses that are not finite, two consecutive equal poses, limits that
    /// are not positive or a jerk limit ([`Error::Sequence`] names the poses or the reason).
    pub fn new(
        poses: &[Pose],
        limits: &CartesianLimits,
        max_deviation: Option<f64>,
    ) -> Result<Self> {
        if poses.len() < 2 {
            return Err(Error::Sequence {
                what: "via poses".into(),
                reason: format!("need at least 2, got {}", poses.len()),
            });
        }
        let l = limits;
        ensure_positive(
            "Cartesian limits",
            &[l.linear_velocity, l.linear_acceleration, l.angular_velocity, l.angular_acceleration],
        )?;
        if l.jerk.is_some() {
            return Err(Error::Sequence {
                what: "Cartesian limits".into(),
                reason: "via-point blends are parabolic (constant acceleration): no jerk limit"
                    .into(),
            });
        }
        if let Some(e) = max_deviation {
            ensure_positive("max_deviation", &[e])?;
        }
        for (i, p) in poses.iter().enumerate() {
            ensure_finite(&format!("pose {i} translation"), p.translation.as_slice())?;
            ensure_finite(&format!("pose {i} rotation"), p.rotation.matrix().as_slice())?;
        }
        // Per segment: displacement, rotation vector, and the fastest duration.
        let segments: Vec<(Vector3<f64>, Vector3<f64>, f64)> = poses
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let d = w[1].translation - w[0].translation;
                let phi = so3::log(&(w[1].rotation * w[0].rotation.inverse()));
                let fastest = (d.norm() / l.linear_velocity).max(phi.norm() / l.angular_velocity);
                if fastest <= 1e-12 {
                    return Err(Error::Sequence {
                        what: "via poses".into(),
                        reason: format!("poses {i} and {} are equal", i + 1),
                    });
                }
                Ok((d, phi, fastest))
            })
            .collect::<Result<_>>()?;
        // Speed factors per segment, lowered until every blend fits: each round computes, per
        // segment, the factor its tightest constraint asks for and takes half of it (in log
        // space), so that no segment is slowed more than needed when its neighbours also slow.
        let mut kappa = vec![1.0; segments.len()];
        for _ in 0..500 {
            let plan = plan(&segments, &kappa, limits);
            let mut factor = vec![1.0f64; segments.len()];
            // Blends that overlap on a segment: its duration grows as 1/κ.
            for i in 0..segments.len() {
                let ratio = 0.5 * (plan.blends[i] + plan.blends[i + 1]) / plan.durations[i];
                if ratio > 1.0 {
                    factor[i] = factor[i].min(1.0 / ratio);
                }
            }
            for k in 1..segments.len() {
                // The angular-acceleration cross term must leave room for the blend; it and the
                // deviation grow as the square of the speeds around the blend.
                let cross = 0.75 * plan.angular[k - 1].norm() * plan.angular[k].norm();
                let mut wanted = if cross > 0.5 * l.angular_acceleration {
                    (0.5 * l.angular_acceleration / cross).sqrt()
                } else {
                    1.0
                };
                if let Some(e) = max_deviation {
                    let d = passing_distance(&plan.linear, &plan.blends, k);
                    if d > e {
                        wanted = wanted.min((e / d).sqrt());
                    }
                }
                factor[k - 1] = factor[k - 1].min(wanted);
                factor[k] = factor[k].min(wanted);
            }
            let changed = factor.iter().any(|f| *f < 1.0);
            for (k, f) in kappa.iter_mut().zip(&factor) {
                if *f < 1.0 {
                    *k *= f.sqrt() * (1.0 - 1e-9);
                }
            }
            if !changed {
                let mut centres = vec![0.5 * plan.blends[0]];
                for t in &plan.durations {
                    let last = centres[centres.len() - 1];
                    centres.push(last + t);
                }
                return Ok(CartesianViaPath {
                    poses: poses.to_vec(),
                    linear: plan.linear,
                    angular: plan.angular,
                    centres,
                    blends: plan.blends,
                });
            }
        }
        Err(Error::Sequence {
            what: "via poses".into(),
            reason: "the blends could not be fitted between the via points".into(),
        })
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.centres[self.centres.len() - 1] + 0.5 * self.blends[self.blends.len() - 1]
    }

    /// Per via point, the time (s) at which the motion passes it (the middle of its blend).
    pub fn via_times(&self) -> &[f64] {
        &self.centres
    }

    /// Per via point, the blend duration (s); zero where the velocity does not change.
    pub fn blend_durations(&self) -> &[f64] {
        &self.blends
    }

    /// Per via point, how far (m) the tool point is from it at its [via time](Self::via_times):
    /// `|v_b − v_a| t_b / 8`, a bound on the closest approach (equal to it when the speeds before
    /// and after are equal); zero at the first and last, which are reached exactly.
    pub fn deviations(&self) -> Vec<f64> {
        (0..self.poses.len())
            .map(|k| {
                if k == 0 || k + 1 == self.poses.len() {
                    0.0
                } else {
                    passing_distance(&self.linear, &self.blends, k)
                }
            })
            .collect()
    }

    /// The pose at time `t` (s, clamped to the duration) and the tool's spatial velocity
    /// `[v; ω]` (m/s, rad/s; world axes, linear first: the velocity of the tool point).
    pub fn pose_at(&self, t: f64) -> (Pose, Motion) {
        let t = t.clamp(0.0, self.duration());
        let k = self.centres.partition_point(|&c| c <= t).saturating_sub(1);
        // In via k's blend, or else on the segment after it (or before it, at the end).
        let (k, after) = if t - self.centres[k] < 0.5 * self.blends[k] {
            (k, None)
        } else if k + 1 < self.centres.len() && self.centres[k + 1] - t < 0.5 * self.blends[k + 1] {
            (k + 1, None)
        } else {
            (k, Some(t - self.centres[k]))
        };
        let via = &self.poses[k];
        if let Some(dt) = after.filter(|_| k < self.linear.len()) {
            let (v, w) = (self.linear[k], self.angular[k]);
            let pose = Pose::new(so3::exp(&(w * dt)) * via.rotation, via.translation + v * dt);
            return (pose, Motion::new(v, w));
        }
        let zero = Vector3::zeros();
        let (va, wa) =
            if k == 0 { (zero, zero) } else { (self.linear[k - 1], self.angular[k - 1]) };
        let (vb, wb) =
            if k < self.linear.len() { (self.linear[k], self.angular[k]) } else { (zero, zero) };
        let tb = self.blends[k];
        if tb <= 0.0 {
            return (*via, Motion::new(vb, wb));
        }
        let tau = (t - self.centres[k] + 0.5 * tb).clamp(0.0, tb);
        let (fa, fb) = (-(tb - tau).powi(2) / (2.0 * tb), tau * tau / (2.0 * tb));
        let (da, db) = ((tb - tau) / tb, tau / tb);
        let turn: Rotation3<f64> = so3::exp(&(wb * fb));
        let rotation = turn * so3::exp(&(wa * fa)) * via.rotation;
        let position = via.translation + va * fa + vb * fb;
        let velocity = va * da + vb * db;
        let omega = wb * db + turn * (wa * da);
        (Pose::new(rotation, position), Motion::new(velocity, omega))
    }
}

/// Velocities, segment durations and blend durations for the speed factors `kappa`.
fn plan(
    segments: &[(Vector3<f64>, Vector3<f64>, f64)],
    kappa: &[f64],
    l: &CartesianLimits,
) -> Plan {
    let durations: Vec<f64> = segments.iter().zip(kappa).map(|(s, k)| s.2 / k).collect();
    let linear: Vec<Vector3<f64>> =
        segments.iter().zip(&durations).map(|(s, t)| s.0 / *t).collect();
    let angular: Vec<Vector3<f64>> =
        segments.iter().zip(&durations).map(|(s, t)| s.1 / *t).collect();
    let zero = Vector3::zeros();
    let blends = (0..=segments.len())
        .map(|k| {
            let (va, wa) = if k == 0 { (zero, zero) } else { (linear[k - 1], angular[k - 1]) };
            let (vb, wb) = if k < segments.len() { (linear[k], angular[k]) } else { (zero, zero) };
            let room = l.angular_acceleration - 0.75 * wa.norm() * wb.norm();
            let angular_time = if room > 0.0 {
                (wb - wa).norm() / room
            } else {
                // Not fitted yet: the caller slows the segments down.
                f64::INFINITY
            };
            ((vb - va).norm() / l.linear_acceleration).max(angular_time)
        })
        .collect();
    Plan { linear, angular, durations, blends }
}

/// How far (m) the blend at interior via `k` passes from it, at its middle: `|v_b − v_a| t_b / 8`
/// for the segment velocities `linear` and the blend durations `blends`.
fn passing_distance(linear: &[Vector3<f64>], blends: &[f64], k: usize) -> f64 {
    (linear[k] - linear[k - 1]).norm() * blends[k] / 8.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> CartesianLimits {
        CartesianLimits {
            linear_velocity: 0.5,
            linear_acceleration: 2.0,
            angular_velocity: 1.0,
            angular_acceleration: 4.0,
            jerk: None,
        }
    }

    fn pose(x: f64, y: f64, z: f64, yaw: f64) -> Pose {
        Pose::new(Rotation3::from_euler_angles(0.0, 0.0, yaw), Vector3::new(x, y, z))
    }

    /// Dense samples: positions and reported velocities, checked against the limits and against
    /// finite differences.
    fn check(path: &CartesianViaPath, l: &CartesianLimits) {
        let n = 20_000;
        let h = path.duration() / n as f64;
        let (mut previous, mut previous_motion): (Option<Pose>, Option<Motion>) = (None, None);
        for i in 0..=n {
            let (p, m) = path.pose_at(i as f64 * h);
            assert!(m.linear.norm() <= l.linear_velocity * (1.0 + 1e-9), "{i}");
            assert!(m.angular.norm() <= l.angular_velocity * (1.0 + 1e-9), "{i}");
            if let (Some(q), Some(mq)) = (previous, previous_motion) {
                // The mean velocity over the step against the mean of the reported ones: equal
                // for a linear velocity, within h·a where a step straddles a blend's end (the
                // acceleration jumps there).
                let v = (p.translation - q.translation) / h;
                let tolerance = h * l.linear_acceleration + 1e-9;
                assert!((v - 0.5 * (m.linear + mq.linear)).norm() < tolerance, "{i}");
                let w = so3::log(&(p.rotation * q.rotation.inverse())) / h;
                let tolerance = 2.0 * h * l.angular_acceleration + 1e-9;
                assert!((w - 0.5 * (m.angular + mq.angular)).norm() < tolerance, "{i}");
                let a = (m.linear - mq.linear).norm() / h;
                assert!(a <= l.linear_acceleration * (1.0 + 1e-6), "{i}: {a}");
                let alpha = (m.angular - mq.angular).norm() / h;
                assert!(alpha <= l.angular_acceleration * (1.0 + 1e-6), "{i}: {alpha}");
            }
            previous = Some(p);
            previous_motion = Some(m);
        }
    }

    #[test]
    fn a_corner_is_rounded_by_the_blend_and_the_ends_are_exact() {
        let poses = [pose(0.0, 0.0, 0.0, 0.0), pose(0.4, 0.0, 0.0, 0.5), pose(0.4, 0.3, 0.1, 1.2)];
        let l = limits();
        let path = CartesianViaPath::new(&poses, &l, None).unwrap();
        check(&path, &l);
        let (start, m0) = path.pose_at(0.0);
        let (end, m1) = path.pose_at(path.duration());
        assert!((start.translation - poses[0].translation).norm() < 1e-15);
        assert!((end.translation - poses[2].translation).norm() < 1e-12);
        assert!((end.rotation.matrix() - poses[2].rotation.matrix()).norm() < 1e-12);
        assert!(m0.linear.norm() < 1e-15 && m1.linear.norm() < 1e-12 && m1.angular.norm() < 1e-12);
        // At the via time the corner is the reported deviation away; the closest approach is
        // no farther (the speeds before and after differ, so it comes a little earlier).
        let d = path.deviations()[1];
        let (at, _) = path.pose_at(path.via_times()[1]);
        assert!(((at.translation - poses[1].translation).norm() - d).abs() < 1e-12);
        let closest = (0..=20_000)
            .map(|i| {
                let (p, _) = path.pose_at(path.duration() * i as f64 / 20_000.0);
                (p.translation - poses[1].translation).norm()
            })
            .fold(f64::INFINITY, f64::min);
        assert!(closest <= d + 1e-12 && closest > 0.9 * d, "{closest} vs {d}");
        assert!(d > 1e-3);
    }

    #[test]
    fn collinear_vias_at_one_speed_are_passed_exactly_and_deviation_can_be_bounded() {
        let l = limits();
        let line = [pose(0.0, 0.0, 0.0, 0.0), pose(0.5, 0.0, 0.0, 0.0), pose(1.0, 0.0, 0.0, 0.0)];
        let path = CartesianViaPath::new(&line, &l, None).unwrap();
        assert_eq!(path.blend_durations()[1], 0.0);
        let (at, m) = path.pose_at(path.via_times()[1]);
        assert!((at.translation - line[1].translation).norm() < 1e-12);
        assert!((m.linear.norm() - 0.5).abs() < 1e-12);
        // Trapezoid: 1 m at 0.5 m/s with 2 m/s² ramps → 2 s + 0.25 s.
        assert!((path.duration() - 2.25).abs() < 1e-12, "{}", path.duration());
        // A zigzag within 2 mm of every via point.
        let zigzag: Vec<Pose> = (0..6)
            .map(|i| pose(0.1 * i as f64, if i % 2 == 0 { 0.0 } else { 0.08 }, 0.0, 0.0))
            .collect();
        let free = CartesianViaPath::new(&zigzag, &l, None).unwrap();
        let tight = CartesianViaPath::new(&zigzag, &l, Some(2e-3)).unwrap();
        check(&tight, &l);
        let worst = |p: &CartesianViaPath| p.deviations().into_iter().fold(0.0, f64::max);
        assert!(worst(&free) > 2e-3, "{}", worst(&free));
        assert!(worst(&tight) <= 2e-3 + 1e-12, "{}", worst(&tight));
        assert!(tight.duration() > free.duration());
        check(&free, &l);
        // A 5 mm segment between two long ones at an angle: its blends would overlap at full
        // speed, so it is slowed until they fit.
        let hook = [
            pose(0.0, 0.0, 0.0, 0.0),
            pose(0.5, 0.0, 0.0, 0.3),
            pose(0.5, 0.005, 0.0, 0.3),
            pose(0.0, 0.3, 0.2, -0.4),
        ];
        let path = CartesianViaPath::new(&hook, &l, None).unwrap();
        check(&path, &l);
        let (c, b) = (path.via_times(), path.blend_durations());
        assert!(c[2] - c[1] >= 0.5 * (b[1] + b[2]) - 1e-12);
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let l = limits();
        let p = pose(0.0, 0.0, 0.0, 0.0);
        let q = pose(0.1, 0.0, 0.0, 0.0);
        assert!(matches!(CartesianViaPath::new(&[p], &l, None), Err(Error::Sequence { .. })));
        let err = CartesianViaPath::new(&[p, q, q], &l, None).unwrap_err();
        assert!(matches!(&err, Error::Sequence { reason, .. } if reason.contains("poses 1 and 2")));
        let jerky = CartesianLimits { jerk: Some((1.0, 1.0)), ..l };
        assert!(CartesianViaPath::new(&[p, q], &jerky, None).is_err());
        let slow = CartesianLimits { linear_velocity: 0.0, ..l };
        assert!(matches!(
            CartesianViaPath::new(&[p, q], &slow, None),
            Err(Error::NotPositive { .. })
        ));
        let mut nan = q;
        nan.translation.x = f64::NAN;
        assert!(matches!(CartesianViaPath::new(&[p, nan], &l, None), Err(Error::NotFinite { .. })));
        assert!(CartesianViaPath::new(&[p, q], &l, Some(-1.0)).is_err());
    }
}
