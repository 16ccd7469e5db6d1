//! Non-periodic whole-body motions (lecture 8, "Stabilizing Full Body Motion"): keyframes —
//! taught in from configurations or written as Cartesian targets — joined by a C2 Cartesian
//! spline through the centre of mass, both soles and the torso, with which feet are on the
//! ground between them; slowed down until its ZMP keeps inside the support polygon. Standing up
//! from a squat, a kick.
//!
//! The spline runs through 18 coordinates per keyframe: the centre of mass (m), each sole's
//! position (m) and rotation vector, and the torso's rotation vector (rad) — rotations relative
//! to the first keyframe's, so keep them within a half turn of it. Its ZMP is the cart-table's
//! with vertical motion, `p = c − c_z c̈ / (g + c̈_z)` on each horizontal axis.

use linkwork_description::Model;
use linkwork_geometry::nalgebra::{Point2, Rotation3, Vector3};
use linkwork_geometry::{Pose, so3};
use linkwork_trajectory::{CubicSpline, WaypointVelocities};

use crate::error::{Error, Result, check_finite, check_positive};
use crate::support::{Foot, SupportPolygon};
use crate::walker::{BipedConfig, center_of_mass_at};
use crate::wbik::WholeBodyTargets;

/// One keyframe: when, where the tasks are, and which soles are on the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Keyframe {
    /// Time, s.
    pub time: f64,
    /// The centre of mass, soles and torso.
    pub targets: WholeBodyTargets,
    /// Whether the left and the right sole are on the ground at this keyframe.
    pub contact: [bool; 2],
}

impl Keyframe {
    /// Teach-in: the keyframe of the configuration `q` (len nq) at `time`, by forward
    /// kinematics — the soles' poses, the centre of mass, the torso's orientation.
    ///
    /// # Errors
    /// As [`BipedConfig::sole_poses`]; [`Error::Invalid`] for a frame `model` does not have or a
    /// `q` the dynamics refuses.
    pub fn teach(
        model: &Model,
        config: &BipedConfig,
        q: &[f64],
        time: f64,
        contact: [bool; 2],
    ) -> Result<Keyframe> {
        let feet = config.sole_poses(model, q)?;
        let torso = model
            .frame_index(&config.torso)
            .map_err(|e| Error::Invalid { what: "torso".into(), reason: e.to_string() })?;
        let com = center_of_mass_at(model, q)?;
        Ok(Keyframe {
            time,
            targets: WholeBodyTargets { com, feet, torso: model.frame_pose_at(q, torso).rotation },
            contact,
        })
    }
}

/// A keyframe motion: the keyframes and the spline through them.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyframeMotion {
    keys: Vec<Keyframe>,
    spline: CubicSpline,
    /// The first keyframe's sole and torso rotations, which the spline's rotation vectors are
    /// relative to.
    base: [Rotation3<f64>; 3],
    g: f64,
    sole_size: [f64; 2],
}

/// Spline coordinates per keyframe.
const COORDS: usize = 18;

impl KeyframeMotion {
    /// The motion through `keys` (at least two, times increasing), at rest at both ends, with
    /// soles of `sole_size` (m) under gravity `g` (m/s²).
    ///
    /// # Errors
    /// [`Error::NotFinite`] naming a value that is not finite; [`Error::Invalid`] for fewer
    /// than two keyframes, times that do not increase, a keyframe with no sole on the ground,
    /// or a sole on the ground at two keyframes in a row that moves between them (it would
    /// slide).
    pub fn new(keys: Vec<Keyframe>, sole_size: [f64; 2], g: f64) -> Result<Self> {
        check_positive("g", g)?;
        check_positive("sole_size[0]", sole_size[0])?;
        check_positive("sole_size[1]", sole_size[1])?;
        if keys.len() < 2 {
            return Err(invalid(
                "keys",
                format!("{} keyframes; at least two are needed", keys.len()),
            ));
        }
        for (i, k) in keys.iter().enumerate() {
            check_finite(&format!("keys[{i}].time"), &[k.time])?;
            check_finite(&format!("keys[{i}].com"), k.targets.com.as_slice())?;
            for f in &k.targets.feet {
                check_finite(&format!("keys[{i}].feet"), f.translation.as_slice())?;
                check_finite(&format!("keys[{i}].feet"), f.rotation.matrix().as_slice())?;
            }
            check_finite(&format!("keys[{i}].torso"), k.targets.torso.matrix().as_slice())?;
            if !k.contact.iter().any(|c| *c) {
                return Err(invalid(&format!("keys[{i}].contact"), "no sole on the ground".into()));
            }
            if i > 0 {
                let before = &keys[i - 1];
                if k.time <= before.time {
                    return Err(invalid(
                        &format!("keys[{i}].time"),
                        format!("{} s is not after {} s", k.time, before.time),
                    ));
                }
                for side in 0..2 {
                    let (a, b) = (&before.targets.feet[side], &k.targets.feet[side]);
                    let moved = (a.translation - b.translation).norm()
                        + (a.rotation.inverse() * b.rotation).angle();
                    if before.contact[side] && k.contact[side] && moved > 1e-9 {
                        return Err(invalid(
                            &format!("keys[{i}].feet[{side}]"),
                            format!(
                                "on the ground at keyframes {} and {i} but moved {moved:.3e} between them",
                                i - 1
                            ),
                        ));
                    }
                }
            }
        }
        let first = &keys[0].targets;
        let base = [first.feet[0].rotation, first.feet[1].rotation, first.torso];
        let waypoints: Vec<Vec<f64>> =
            keys.iter().map(|k| coordinates(&k.targets, &base)).collect();
        let times: Vec<f64> = keys.iter().map(|k| k.time).collect();
        let spline =
            CubicSpline::new(&waypoints, &times, WaypointVelocities::continuous_at_rest(COORDS))
                .map_err(|e| invalid("keys", e.to_string()))?;
        Ok(KeyframeMotion { keys, spline, base, g, sole_size })
    }

    /// The keyframes.
    pub fn keys(&self) -> &[Keyframe] {
        &self.keys
    }

    /// The duration from the first keyframe to the last, s.
    pub fn duration(&self) -> f64 {
        self.keys[self.keys.len() - 1].time - self.keys[0].time
    }

    /// The segment at time `t` (s from the first keyframe; clamped) and the time into it.
    fn segment(&self, t: f64) -> (usize, f64) {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, self.duration()) };
        let times = self.spline.times();
        let s = times.partition_point(|x| *x <= t).saturating_sub(1).min(times.len() - 2);
        (s, t - times[s])
    }

    /// `[position, velocity, acceleration]` of coordinate `k` at `t`.
    fn coordinate(&self, t: f64, k: usize) -> [f64; 3] {
        let (s, tau) = self.segment(t);
        let d = self.spline.polynomial(s, k).eval_derivatives(tau);
        [d[0], d[1], d[2]]
    }

    /// The targets at time `t` (s from the first keyframe; clamped). Allocates nothing.
    pub fn targets(&self, t: f64) -> WholeBodyTargets {
        let c = |k: usize| self.coordinate(t, k)[0];
        let v3 = |k: usize| Vector3::new(c(k), c(k + 1), c(k + 2));
        let pose = |k: usize, base: &Rotation3<f64>| Pose::new(so3::exp(&v3(k + 3)) * base, v3(k));
        WholeBodyTargets {
            com: v3(0),
            feet: [pose(3, &self.base[0]), pose(9, &self.base[1])],
            torso: so3::exp(&v3(15)) * self.base[2],
        }
    }

    /// The soles on the ground at `t`: those on it at both keyframes around `t` (a sole that
    /// lifts or lands during a segment does not carry in it).
    pub fn contact(&self, t: f64) -> [bool; 2] {
        let (s, _) = self.segment(t);
        let (a, b) = (&self.keys[s], &self.keys[s + 1]);
        [a.contact[0] && b.contact[0], a.contact[1] && b.contact[1]]
    }

    /// The support polygon at `t`: the hull of the soles on the ground there.
    ///
    /// # Errors
    /// [`Error::Invalid`] when no sole is on the ground throughout the segment (both change).
    pub fn support(&self, t: f64) -> Result<SupportPolygon> {
        let targets = self.targets(t);
        let feet: Vec<Foot> = (0..2)
            .filter(|&i| self.contact(t)[i])
            .map(|i| {
                let x = &targets.feet[i];
                let heading = x.rotation * Vector3::x();
                Foot {
                    centre: Point2::new(x.translation.x, x.translation.y),
                    yaw: heading.y.atan2(heading.x),
                    size: self.sole_size,
                }
            })
            .collect();
        if feet.is_empty() {
            return Err(invalid("contact", format!("no sole carries the robot at {t} s")));
        }
        SupportPolygon::of_feet(&feet)
    }

    /// The ZMP of the centre of mass's motion at `t` (m): `c − c_z c̈ / (g + c̈_z)`.
    pub fn zmp(&self, t: f64) -> Point2<f64> {
        let [x, y, z] = [0, 1, 2].map(|k| self.coordinate(t, k));
        let lift = self.g + z[2];
        Point2::new(x[0] - z[0] * x[2] / lift, y[0] - z[0] * y[2] / lift)
    }

    /// The smallest margin of the ZMP to the support polygon over the motion, sampled every
    /// `dt` s (m; negative: outside somewhere), and the time it happens.
    ///
    /// # Errors
    /// As [`support`](Self::support); [`Error::Invalid`] for a period not above 0 or more
    /// than 10⁸ samples.
    pub fn zmp_margin(&self, dt: f64) -> Result<(f64, f64)> {
        let n = crate::footsteps::sample_count(self.duration(), dt)?;
        let mut worst = (f64::INFINITY, 0.0);
        for k in 0..n {
            let t = k as f64 * dt;
            let m = self.support(t)?.margin(&self.zmp(t))?;
            if m < worst.0 {
                worst = (m, t);
            }
        }
        Ok(worst)
    }

    /// The motion slowed down uniformly — every keyframe time scaled by the same factor, up to
    /// 16 — until its ZMP keeps `margin` (m) inside the support polygon (sampled every `dt` s):
    /// accelerations shrink with the square of the factor, and the ZMP moves towards the
    /// centre of mass's projection. Returns the motion and the factor.
    ///
    /// # Errors
    /// [`Error::Unsolved`] when even 16 times slower misses the margin — the keyframes
    /// themselves put the centre of mass outside the soles, and no speed helps; as
    /// [`zmp_margin`](Self::zmp_margin).
    pub fn slowed_to_fit(&self, margin: f64, dt: f64) -> Result<(KeyframeMotion, f64)> {
        check_finite("margin", &[margin])?;
        let mut factor = 1.0;
        while factor <= 16.0 {
            let keys: Vec<Keyframe> = self
                .keys
                .iter()
                .map(|k| Keyframe {
                    time: self.keys[0].time + (k.time - self.keys[0].time) * factor,
                    ..*k
                })
                .collect();
            let motion = KeyframeMotion::new(keys, self.sole_size, self.g)?;
            if motion.zmp_margin(dt)?.0 >= margin {
                return Ok((motion, factor));
            }
            factor *= 1.25;
        }
        Err(Error::Unsolved {
            what: "keyframe motion".into(),
            reason: format!(
                "its ZMP misses a {margin} m margin even 16 times slower: the centre of mass leaves the soles at a keyframe"
            ),
        })
    }
}

/// The 18 spline coordinates of `targets`, rotations relative to `base`.
fn coordinates(targets: &WholeBodyTargets, base: &[Rotation3<f64>; 3]) -> Vec<f64> {
    let mut out = Vec::with_capacity(COORDS);
    out.extend_from_slice(targets.com.as_slice());
    for (f, b) in targets.feet.iter().zip(base) {
        out.extend_from_slice(f.translation.as_slice());
        out.extend_from_slice(so3::log(&(f.rotation * b.inverse())).as_slice());
    }
    out.extend_from_slice(so3::log(&(targets.torso * base[2].inverse())).as_slice());
    out
}

fn invalid(what: &str, reason: String) -> Error {
    Error::Invalid { what: what.into(), reason }
}
