//! A biped walking a [`WalkingPattern`]: whole-body IK of each sample's targets, warm-started
//! from the last, into joint angles — and, played back without a simulator, the ZMP that the
//! multibody dynamics of that motion asks of the ground.

use linkwork_description::Model;
use linkwork_geometry::Pose;
use linkwork_geometry::nalgebra::{Point2, Vector3};

use crate::error::{Error, Result};
use crate::footsteps::GaitParams;
use crate::pattern::WalkingPattern;
use crate::preview::PreviewParams;
use crate::wbik::{WholeBodyIk, WholeBodyOptions, WholeBodyReport, WholeBodyTargets};

/// How a biped model is named and where its soles are.
#[derive(Debug, Clone, PartialEq)]
pub struct BipedConfig {
    /// Frames at the sole centres, on the sole's bottom (left, right).
    pub soles: [String; 2],
    /// The links of the feet, whose ground contacts make the support (left, right).
    pub feet: [String; 2],
    /// The torso's frame.
    pub torso: String,
    /// The sole's length and width, m.
    pub sole_size: [f64; 2],
    /// The crouch the walk starts from: joint names and angles (rad), for both legs.
    pub crouch: Vec<(String, f64)>,
}

impl Default for BipedConfig {
    /// The 12-DoF `biped` of robots/: soles `l_sole`, `r_sole` (0.127 × 0.080 m), feet
    /// `l_foot`, `r_foot`, torso `pelvis`; the crouch bends the hips −0.6, the knees 1.2 and the
    /// ankles −0.6 rad.
    fn default() -> Self {
        let both = |joint: &str, angle: f64| {
            [(format!("l_{joint}"), angle), (format!("r_{joint}"), angle)]
        };
        BipedConfig {
            soles: ["l_sole".into(), "r_sole".into()],
            feet: ["l_foot".into(), "r_foot".into()],
            torso: "pelvis".into(),
            sole_size: [0.127, 0.080],
            crouch: [both("hip_pitch", -0.6), both("knee", 1.2), both("ankle_pitch", -0.6)]
                .into_iter()
                .flatten()
                .collect(),
        }
    }
}

impl BipedConfig {
    /// The crouch (len nq) with the free-flyer base placed so that the soles' midpoint is at
    /// the world origin, on the ground.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming a joint or frame `model` does not have.
    pub fn crouched(&self, model: &Model) -> Result<Vec<f64>> {
        self.posed(model, &self.crouch)
    }

    /// The configuration (len nq) with the joints `angles` (name, rad; the others at zero)
    /// and the free-flyer base placed so that the soles' midpoint is at the world origin, on
    /// the ground — a pose to teach a keyframe from.
    ///
    /// # Errors
    /// As [`crouched`](Self::crouched).
    pub fn posed(&self, model: &Model, angles: &[(String, f64)]) -> Result<Vec<f64>> {
        let mut q = model.neutral();
        for (name, angle) in angles {
            let j = model.joint_index(name).map_err(|e| invalid("crouch", &e.to_string()))?;
            q[model.joint(j).idx_q] = *angle;
        }
        let [l, r] = self.sole_poses(model, &q)?;
        let middle = (l.translation + r.translation) / 2.0;
        q[0] -= middle.x;
        q[1] -= middle.y;
        q[2] -= middle.z;
        Ok(q)
    }

    /// A gait for this robot: the soles [`sole_size`](Self::sole_size) apart by 0.1 m, 0.4 s
    /// single and 0.1 s double support, a 3 cm lift, the other values
    /// [`GaitParams`]' defaults.
    pub fn gait(&self) -> GaitParams {
        GaitParams {
            step_width: 0.1,
            foot_size: self.sole_size,
            single_support: 0.4,
            double_support: 0.1,
            lift: 0.03,
            ..GaitParams::default()
        }
    }

    /// Kajita's preview parameters ([`PreviewParams::default`]) at the height of the crouch's
    /// centre of mass, under 9.81 m/s².
    ///
    /// # Errors
    /// As [`crouched`](Self::crouched).
    pub fn preview(&self, model: &Model) -> Result<PreviewParams> {
        let z_c = center_of_mass_at(model, &self.crouched(model)?)?.z;
        Ok(PreviewParams { z_c, ..PreviewParams::default() })
    }

    /// `X_W_sole` of both soles at `q`.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming a frame `model` does not have.
    pub fn sole_poses(&self, model: &Model, q: &[f64]) -> Result<[Pose; 2]> {
        let pose = |name: &str| {
            model
                .frame_index(name)
                .map(|f| model.frame_pose_at(q, f))
                .map_err(|e| invalid("soles", &e.to_string()))
        };
        Ok([pose(&self.soles[0])?, pose(&self.soles[1])?])
    }
}

/// The centre of mass of `model` at `q` (m, world).
///
/// # Errors
/// [`Error::Invalid`] for a `q` the dynamics refuses (not finite).
pub fn center_of_mass_at(model: &Model, q: &[f64]) -> Result<Vector3<f64>> {
    let mut data = linkwork_dynamics::Data::new(model);
    linkwork_dynamics::center_of_mass(model, &mut data, q)
        .copied()
        .map_err(|e| invalid("q", &e.to_string()))
}

/// A rigid motion of the ground plane, `p ↦ R(yaw) p + (x, y)`: where a pattern's world lies in
/// the robot's, once the feet have landed off their plan (slipped, short, turned).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Anchor {
    /// Translation along x, m.
    pub x: f64,
    /// Translation along y, m.
    pub y: f64,
    /// Rotation about z, rad.
    pub yaw: f64,
}

impl Anchor {
    /// The anchor as a pose of the pattern's world in the robot's (about the vertical).
    pub fn pose(&self) -> Pose {
        Pose::new(
            linkwork_geometry::nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), self.yaw),
            Vector3::new(self.x, self.y, 0.0),
        )
    }

    /// The anchor that maps the planned pose `planned` (position m, heading rad) of a foot —
    /// seen through `self` — onto where it is, `actual`: `self` corrected by the difference.
    pub fn corrected(&self, planned: (Point2<f64>, f64), actual: (Point2<f64>, f64)) -> Anchor {
        let turn = actual.1 - (planned.1 + self.yaw);
        let yaw = self.yaw + turn;
        let (s, c) = yaw.sin_cos();
        let p = planned.0;
        Anchor { x: actual.0.x - (c * p.x - s * p.y), y: actual.0.y - (s * p.x + c * p.y), yaw }
    }

    /// `targets` moved from the pattern's world into the robot's. Allocates nothing.
    pub fn apply(&self, targets: &WholeBodyTargets) -> WholeBodyTargets {
        if *self == Anchor::default() {
            return *targets;
        }
        let x = self.pose();
        WholeBodyTargets {
            com: x.rotation * targets.com + x.translation,
            feet: [x * targets.feet[0], x * targets.feet[1]],
            torso: x.rotation * targets.torso,
        }
    }

    /// The anchor a fraction `s` (0 to 1) of the way from `self` to `to`.
    pub fn towards(&self, to: &Anchor, s: f64) -> Anchor {
        Anchor {
            x: self.x + (to.x - self.x) * s,
            y: self.y + (to.y - self.y) * s,
            yaw: self.yaw + (to.yaw - self.yaw) * s,
        }
    }
}

/// The largest task error (m or rad) a walker's step accepts: a tenth of a millimetre.
pub const MAX_TRACKING_ERROR: f64 = 1e-4;

/// The joint angles of a walk, one whole-body IK solve per sample.
#[derive(Debug)]
pub struct Walker {
    ik: WholeBodyIk,
    q: Vec<f64>,
    worst: f64,
}

impl Walker {
    /// The walker of `model` for `config`, standing at `pattern`'s first sample: the IK of its
    /// targets solved from the crouch to convergence.
    ///
    /// # Errors
    /// As [`WholeBodyIk::new`] and [`BipedConfig::crouched`]; [`Error::Unsolved`] when the
    /// first sample's targets cannot be reached (the crouch's legs too short for the pattern's
    /// height, or too long).
    pub fn new(model: &Model, config: &BipedConfig, pattern: &WalkingPattern) -> Result<Self> {
        Self::at(model, config, &pattern.targets(0))
    }

    /// The walker standing at `targets`: the IK solved from the crouch to convergence.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn at(model: &Model, config: &BipedConfig, targets: &WholeBodyTargets) -> Result<Self> {
        let options = WholeBodyOptions::default();
        let mut ik =
            WholeBodyIk::new(model, &config.soles[0], &config.soles[1], &config.torso, options)?;
        let mut q = config.crouched(model)?;
        let targets = *targets;
        let mut report = ik.solve(model, &mut q, &targets)?;
        for _ in 0..50 {
            if report.max_error() < 1e-9 {
                break;
            }
            report = ik.solve(model, &mut q, &targets)?;
        }
        if report.max_error() > 1e-6 {
            return Err(Error::Unsolved {
                what: "the walk's start".into(),
                reason: format!(
                    "whole-body IK stops {:.3e} from it: {report:?}",
                    report.max_error()
                ),
            });
        }
        Ok(Walker { ik, q, worst: 0.0 })
    }

    /// The current configuration (len nq).
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The largest task error of any step so far (m or rad).
    pub fn worst_error(&self) -> f64 {
        self.worst
    }

    /// Solves sample `k` of `pattern`, warm-started from the last configuration: the new
    /// configuration (len nq) and what the solve reached. Allocates nothing but clarabel's
    /// own block per QP step.
    ///
    /// # Errors
    /// As [`WholeBodyIk::solve`].
    pub fn step(
        &mut self,
        model: &Model,
        pattern: &WalkingPattern,
        k: usize,
    ) -> Result<WholeBodyReport> {
        self.step_anchored(model, pattern, k, &Anchor::default())
    }

    /// As [`step`](Self::step), the pattern's targets moved by `anchor` into the robot's world.
    ///
    /// # Errors
    /// As [`WholeBodyIk::solve`].
    pub fn step_anchored(
        &mut self,
        model: &Model,
        pattern: &WalkingPattern,
        k: usize,
        anchor: &Anchor,
    ) -> Result<WholeBodyReport> {
        let targets = anchor.apply(&pattern.targets(k));
        self.step_to(model, &targets)
    }

    /// One warm-started solve towards `targets`, whatever made them (a pattern corrected by a
    /// stabiliser, a keyframe).
    ///
    /// # Errors
    /// As [`WholeBodyIk::solve`]; [`Error::Unsolved`] when the solve stops more than
    /// [`MAX_TRACKING_ERROR`] from its targets — footsteps or a centre of mass beyond the legs'
    /// reach, which the walk cannot follow.
    pub fn step_to(
        &mut self,
        model: &Model,
        targets: &WholeBodyTargets,
    ) -> Result<WholeBodyReport> {
        let report = self.ik.solve(model, &mut self.q, targets)?;
        self.worst = self.worst.max(report.max_error());
        if report.max_error() > MAX_TRACKING_ERROR {
            return Err(Error::Unsolved {
                what: "whole-body IK".into(),
                reason: format!(
                    "it stops {:.3e} (m or rad) from the targets: the footsteps or the centre of mass are beyond the legs' reach ({report:?})",
                    report.max_error()
                ),
            });
        }
        Ok(report)
    }
}

/// A pattern played back through the whole-body IK, without a simulator.
#[derive(Debug, Clone, PartialEq)]
pub struct Playback {
    /// The configuration at each sample (len nq each).
    pub q: Vec<Vec<f64>>,
    /// The ZMP of the multibody motion at each sample (m; central differences of `q` for the
    /// velocity and acceleration; the first and last sample at rest).
    pub zmp: Vec<Point2<f64>>,
    /// The largest whole-body IK error of any sample (m or rad).
    pub ik_error: f64,
}

/// Plays `pattern` back through a [`Walker`] and computes the multibody ZMP of the motion —
/// what the real robot's ground reaction would have to be, swing legs and all, where the
/// cart-table model sees only its point mass.
///
/// # Errors
/// As [`Walker::new`] and [`Walker::step`]; [`Error::Invalid`] when the dynamics refuses a
/// configuration.
pub fn play_back(
    model: &Model,
    config: &BipedConfig,
    pattern: &WalkingPattern,
) -> Result<Playback> {
    play_back_targets(model, config, pattern.len(), pattern.dt(), |k| pattern.targets(k))
}

/// [`play_back`] of any source of targets: `targets(k)` for the samples `k = 0 … n − 1`, `dt`
/// apart (s) — a [`KeyframeMotion`](crate::keyframes::KeyframeMotion), a pattern a stabiliser
/// corrected.
///
/// # Errors
/// As [`play_back`]; [`Error::Invalid`] for no sample or a `dt` not above 0.
pub fn play_back_targets(
    model: &Model,
    config: &BipedConfig,
    n: usize,
    dt: f64,
    targets: impl Fn(usize) -> WholeBodyTargets,
) -> Result<Playback> {
    crate::error::check_positive("dt", dt)?;
    if n == 0 {
        return Err(invalid("samples", "no sample to play back"));
    }
    let mut walker = Walker::at(model, config, &targets(0))?;
    let mut q = Vec::with_capacity(n);
    q.push(walker.q().to_vec());
    for k in 1..n {
        walker.step_to(model, &targets(k))?;
        q.push(walker.q().to_vec());
    }
    let zmp = multibody_zmp(model, &q, dt)?;
    Ok(Playback { q, zmp, ik_error: walker.worst_error() })
}

/// The ZMP of the multibody motion through the configurations `q` (each len nq) sampled `dt`
/// s apart (m): velocity and acceleration by central differences in the tangent space (a free
/// flyer's body-frame twist), the first and last sample at rest.
///
/// # Errors
/// [`Error::Invalid`] naming the time of a sample whose motion the ground cannot carry (it
/// would have to pull), or a configuration the dynamics refuses.
///
/// # Panics
/// If a configuration does not have len nq (a caller bug).
pub fn multibody_zmp(model: &Model, q: &[Vec<f64>], dt: f64) -> Result<Vec<Point2<f64>>> {
    let nv = model.nv();
    let mut data = linkwork_dynamics::Data::new(model);
    let (mut back, mut ahead) = (vec![0.0; nv], vec![0.0; nv]);
    let (mut v, mut a) = (vec![0.0; nv], vec![0.0; nv]);
    let mut zmp = Vec::with_capacity(q.len());
    for k in 0..q.len() {
        if k == 0 || k + 1 == q.len() {
            v.fill(0.0);
            a.fill(0.0);
        } else {
            linkwork_kinematics::difference(model, &q[k - 1], &q[k], &mut back);
            linkwork_kinematics::difference(model, &q[k], &q[k + 1], &mut ahead);
            for i in 0..nv {
                v[i] = (back[i] + ahead[i]) / (2.0 * dt);
                a[i] = (ahead[i] - back[i]) / (dt * dt);
            }
        }
        let (p, _) =
            crate::zmp::zmp(model, &mut data, &q[k], &v, &a).map_err(|e| Error::Invalid {
                what: format!("the motion at {:.3} s", k as f64 * dt),
                reason: format!("it cannot stand on the ground there: {e}"),
            })?;
        zmp.push(p);
    }
    Ok(zmp)
}

/// `pattern` through `passes` rounds of the dynamics filter ([`WalkingPattern::corrected`]),
/// each on the multibody ZMP of the last round's play-back: the refined pattern, its
/// play-back, and the largest multibody ZMP error (m) of the pattern before each round and
/// after the last (len `passes + 1`).
///
/// # Errors
/// As [`play_back`] and [`WalkingPattern::corrected`].
pub fn refine(
    model: &Model,
    config: &BipedConfig,
    pattern: WalkingPattern,
    passes: usize,
) -> Result<(WalkingPattern, Playback, Vec<f64>)> {
    let mut pattern = pattern;
    let mut errors = Vec::with_capacity(passes + 1);
    let mut playback = play_back(model, config, &pattern)?;
    for pass in 0..=passes {
        let worst = (0..pattern.len())
            .map(|k| (playback.zmp[k] - pattern.zmp_reference(k)).norm())
            .fold(0.0, f64::max);
        errors.push(worst);
        if pass == passes {
            break;
        }
        pattern = pattern.corrected(&playback.zmp)?;
        playback = play_back(model, config, &pattern)?;
    }
    Ok((pattern, playback, errors))
}

fn invalid(what: &str, reason: &str) -> Error {
    Error::Invalid { what: what.into(), reason: reason.into() }
}
