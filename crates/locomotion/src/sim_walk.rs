//! A biped walking a [`WalkingPattern`] on linkwork-sim's rapier ground (feature `sim`): the
//! walker's joint angles at each sample go to the simulated joints' position drives, the
//! simulator's contact points give the measured centre of pressure, and the feet touching the
//! ground the measured support polygon.

use linkwork_control::System;
use linkwork_description::Model;
use linkwork_geometry::Pose;
use linkwork_geometry::nalgebra::{Point2, Point3, Quaternion, Rotation3, UnitQuaternion, Vector3};
use linkwork_sim::{BASE_INTERFACES, DriveGains, Ground, Owner, RapierSystem};

use crate::cop::center_of_pressure;
use crate::error::{Error, Result};
use crate::footsteps::Support;
use crate::pattern::WalkingPattern;
use crate::support::{Foot, SupportPolygon};
use crate::walker::{Anchor, BipedConfig, Walker, center_of_mass_at};

/// How the simulation runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimWalkOptions {
    /// Physics steps per pattern sample.
    pub substeps: usize,
    /// rapier's solver iterations per physics step.
    pub solver_iterations: usize,
    /// The joints' position-drive gains.
    pub gains: DriveGains,
    /// Half-width of the windows around the support exchanges (lift-off and touchdown) in
    /// which the centre of pressure is not held to the support polygon, s.
    pub exchange_window: f64,
    /// Extra time simulated after the pattern's end, standing, s.
    pub hold: f64,
    /// Attitude feedback `[k_p, k_d]` (rad per rad, rad per rad/s): the soles' targets turn by
    /// the pelvis's measured roll and pitch (and their rates) times these, so that the ankles
    /// push the body back upright and the swing sole lands flat.
    pub attitude: [f64; 2],
    /// Whether each touchdown re-anchors the pattern on where the foot landed (blended over
    /// the double support that follows), so that slips and short steps do not add up.
    pub anchor: bool,
}

impl Default for SimWalkOptions {
    /// 5 physics steps per 5 ms sample (1 kHz), 8 solver iterations, drive gains kp = 1000
    /// N·m/rad and kd = 50 N·m·s/rad (clamped at the servos' 4.1 N·m), 20 ms exchange windows,
    /// 1 s of standing after the walk, re-anchoring on, attitude feedback `k_p` = 0.5.
    fn default() -> Self {
        SimWalkOptions {
            substeps: 5,
            solver_iterations: 8,
            gains: DriveGains { kp: 1000.0, kd: 50.0 },
            exchange_window: 0.02,
            hold: 1.0,
            anchor: true,
            attitude: [0.5, 0.0],
        }
    }
}

/// One sample of the simulated walk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimSample {
    /// Time, s.
    pub t: f64,
    /// The measured centre of mass (m, world).
    pub com: Vector3<f64>,
    /// The measured centre of pressure of the ground contacts (m), if any contact pushes.
    pub cop: Option<Point2<f64>>,
    /// Its margin to the support polygon of the feet touching the ground (m).
    pub cop_margin: Option<f64>,
    /// The pattern's ZMP reference, moved by the anchor into the robot's world (m).
    pub zmp_reference: Point2<f64>,
    /// The total normal force of the ground (N).
    pub normal_force: f64,
    /// Whether the time is within an exchange window.
    pub exchange: bool,
}

/// What the simulated walk did.
#[derive(Debug, Clone, PartialEq)]
pub struct SimWalkReport {
    /// Every sample, the pattern's and the hold's.
    pub samples: Vec<SimSample>,
    /// The measured configuration at each sample (len nq each; the free flyer's part from
    /// the simulated base).
    pub q: Vec<Vec<f64>>,
    /// When the robot fell (the pelvis below half its start height or tilted beyond 0.5 rad), s.
    pub fell: Option<f64>,
    /// The largest whole-body IK error of the walk (m or rad).
    pub ik_error: f64,
    /// Where the centre of mass started and ended (m, world).
    pub com_path: [Vector3<f64>; 2],
    /// The centre of mass's speed at the end, m/s.
    pub final_speed: f64,
    /// Where the soles (left, right) are at the end, m, and their headings, rad.
    pub final_feet: [Foot; 2],
}

impl SimWalkReport {
    /// The smallest CoP margin outside the exchange windows (m), and how many such samples
    /// had the CoP outside the polygon.
    pub fn cop_margin(&self) -> (f64, usize) {
        let mut min = f64::INFINITY;
        let mut outside = 0;
        for s in self.samples.iter().filter(|s| !s.exchange) {
            if let Some(m) = s.cop_margin {
                min = min.min(m);
                outside += usize::from(m < 0.0);
            }
        }
        (min, outside)
    }

    /// RMS and largest distance of the measured CoP from the ZMP reference (m).
    pub fn cop_tracking(&self) -> (f64, f64) {
        let (mut sum, mut max, mut n) = (0.0, 0.0f64, 0usize);
        for s in &self.samples {
            if let Some(c) = s.cop {
                let e = (c - s.zmp_reference).norm();
                sum += e * e;
                max = max.max(e);
                n += 1;
            }
        }
        ((sum / n.max(1) as f64).sqrt(), max)
    }
}

/// Walks `pattern` with `model` (a free-flyer biped named by `config`) on the simulated ground.
///
/// # Errors
/// As [`Walker::new`] and [`Walker::step`]; [`Error::Simulation`] for what the simulator
/// refuses or when it becomes unstable.
pub fn walk_in_sim(
    model: &Model,
    config: &BipedConfig,
    pattern: &WalkingPattern,
    options: &SimWalkOptions,
) -> Result<SimWalkReport> {
    let mut walker = Walker::new(model, config, pattern)?;
    let q0 = walker.q().to_vec();
    let base = Pose::new(
        UnitQuaternion::from_quaternion(Quaternion::new(q0[6], q0[3], q0[4], q0[5]))
            .to_rotation_matrix(),
        Vector3::new(q0[0], q0[1], q0[2]),
    );
    let mut sim = RapierSystem::builder(model.clone())
        .base_pose(base)
        .ground(Ground::default())
        .substeps(options.substeps)
        .solver_iterations(options.solver_iterations)
        .drive_gains(options.gains)
        .build()
        .map_err(sim_error)?;
    let joints: Vec<usize> = sim
        .joint_names()
        .map(|n| model.joint_index(n).map(|j| model.joint(j).idx_q))
        .collect::<core::result::Result<_, _>>()
        .map_err(|e| Error::Simulation { reason: e.to_string() })?;
    let start: Vec<f64> = joints.iter().map(|&i| q0[i]).collect();
    sim.set_joint_state(&start, &vec![0.0; joints.len()]).map_err(sim_error)?;
    let commands = sim.command_interface_names();
    // Position and velocity targets together: the drive's damping then acts on the velocity
    // error, not against the motion itself.
    let active: Vec<bool> =
        commands.iter().map(|n| n.ends_with("/position") || n.ends_with("/velocity")).collect();
    let position_slots: Vec<usize> = commands
        .iter()
        .enumerate()
        .filter(|(_, n)| n.ends_with("/position"))
        .map(|(i, _)| i)
        .collect();
    let velocity_slots: Vec<usize> = commands
        .iter()
        .enumerate()
        .filter(|(_, n)| n.ends_with("/velocity"))
        .map(|(i, _)| i)
        .collect();
    sim.command_modes_changed(&active).map_err(|e| Error::Simulation { reason: e.to_string() })?;
    let states = sim.state_interface_names();
    let mut values = vec![0.0; states.len()];
    let base_at = |n: &str| states.iter().position(|s| s == &format!("root_joint/{n}"));
    // The base's position and orientation (x, y, z, w): the model's free-flyer `q[..7]`.
    let base_slots: Vec<usize> = BASE_INTERFACES[..7]
        .iter()
        .map(|n| {
            base_at(n).ok_or_else(|| Error::Simulation { reason: format!("no root_joint/{n}") })
        })
        .collect::<Result<_>>()?;
    let joint_slots: Vec<usize> = sim
        .joint_names()
        .map(|n| states.iter().position(|s| *s == format!("{n}/position")).unwrap_or(0))
        .collect();
    let feet: Vec<Owner> = config
        .feet
        .iter()
        .map(|f| {
            (0..model.njoints())
                .map(Owner::Robot)
                .find(|o| sim.owner_name(*o) == f.as_str())
                .ok_or_else(|| Error::Simulation { reason: format!("no foot link {f}") })
        })
        .collect::<Result<_>>()?;
    let sole_in_foot: Vec<Pose> = config
        .soles
        .iter()
        .map(|s| model.frame_index(s).map(|f| model.frame(f).placement))
        .collect::<core::result::Result<_, _>>()
        .map_err(|e| Error::Simulation { reason: e.to_string() })?;

    let dt = pattern.dt();
    let exchanges: Vec<f64> = pattern.plan().phases().iter().map(|p| p.start).collect();
    let mut command = vec![0.0; commands.len()];
    let mut q = q0.clone();
    let start_height = q0[2];
    let com0 = center_of_mass_at(model, &q0)?;
    let mut dynamics = linkwork_dynamics::Data::new(model);
    let hold = (options.hold / dt).round() as usize;
    let mut samples = Vec::with_capacity(pattern.len() + hold);
    let mut measured = Vec::with_capacity(pattern.len() + hold);
    let mut fell = None;
    let mut contacts = Vec::new();
    let mut previous_com = com0;
    let mut final_speed = 0.0;
    let mut anchor = Anchor::default();
    let (mut blend_from, mut blend_to, mut blend) = (anchor, anchor, None);
    let mut current_phase = 0;
    let (mut tilt, mut tilt_rate) = ([0.0f64; 2], [0.0f64; 2]);
    let sole_at = |sim: &RapierSystem, i: usize| -> Result<Foot> {
        let x = sim.link_pose(&config.feet[i]).map_err(sim_error)? * sole_in_foot[i];
        let heading = x.rotation * Vector3::x();
        Ok(Foot {
            centre: Point2::new(x.translation.x, x.translation.y),
            yaw: heading.y.atan2(heading.x),
            size: config.sole_size,
        })
    };
    for k in 0..pattern.len() + hold {
        let t = k as f64 * dt;
        if options.anchor {
            let phase_index = pattern.plan().phase_index(t);
            let phase = &pattern.plan().phases()[phase_index];
            if phase_index != current_phase {
                current_phase = phase_index;
                // A touchdown: a double support right after a single support.
                let previous =
                    phase_index.checked_sub(1).map(|i| pattern.plan().phases()[i].support);
                if let (Support::Double, Some(Support::Single(stance))) = (phase.support, previous)
                {
                    let landed = stance.other().index();
                    let planned = &phase.feet[landed];
                    let actual = sole_at(&sim, landed)?;
                    blend_from = anchor;
                    blend_to = anchor
                        .corrected((planned.centre, planned.yaw), (actual.centre, actual.yaw));
                    blend = Some((phase.start, phase.duration));
                }
            }
            if let Some((start, duration)) = blend {
                let s = ((t - start) / duration).clamp(0.0, 1.0);
                anchor = blend_from.towards(&blend_to, s);
            }
        }
        if k > 0 && k < pattern.len() {
            let mut targets = anchor.apply(&pattern.targets(k));
            if options.attitude != [0.0, 0.0] {
                let [kp, kd] = options.attitude;
                let correction = Rotation3::from_euler_angles(
                    kp * tilt[0] + kd * tilt_rate[0],
                    kp * tilt[1] + kd * tilt_rate[1],
                    0.0,
                );
                for f in &mut targets.feet {
                    f.rotation = correction * f.rotation;
                }
            }
            walker.step_to(model, &targets)?;
        }
        for ((p, v), &iq) in position_slots.iter().zip(&velocity_slots).zip(&joints) {
            command[*v] = (walker.q()[iq] - command[*p]) / dt * f64::from(u8::from(k > 0));
            command[*p] = walker.q()[iq];
        }
        sim.write(t, dt, &command, &active)
            .map_err(|e| Error::Simulation { reason: e.to_string() })?;
        sim.read(t + dt, dt, &mut values)
            .map_err(|e| Error::Simulation { reason: e.to_string() })?;
        for (i, &s) in base_slots.iter().enumerate() {
            q[i] = values[s];
        }
        for (&iq, &s) in joints.iter().zip(&joint_slots) {
            q[iq] = values[s];
        }
        let com = *linkwork_dynamics::center_of_mass(model, &mut dynamics, &q)
            .map_err(|e| Error::Simulation { reason: e.to_string() })?;
        final_speed = (com - previous_com).norm() / dt;
        previous_com = com;
        // The ground's push on the feet: the CoP of its contact points, and the soles in touch.
        contacts.clear();
        let mut touching = [false; 2];
        for c in sim.contacts().iter().filter(|c| c.by == Owner::Ground) {
            if let Some(i) = feet.iter().position(|f| *f == c.on) {
                touching[i] = true;
            }
            // The points sit a fraction of a millimetre into the ground: the CoP is on its plane.
            contacts.push((Point3::new(c.point.x, c.point.y, 0.0), c.force));
        }
        let normal: f64 = contacts.iter().map(|(_, f)| f.z).sum();
        let cop = if normal > 1e-6 { center_of_pressure(&contacts).ok() } else { None };
        let mut soles = Vec::with_capacity(2);
        for (i, touching) in touching.iter().enumerate() {
            if *touching {
                soles.push(sole_at(&sim, i)?);
            }
        }
        let cop_margin = match (&cop, soles.is_empty()) {
            (Some(c), false) => Some(SupportPolygon::of_feet(&soles)?.margin(c)?),
            _ => None,
        };
        let exchange = exchanges.iter().any(|e| (t + dt - e).abs() <= options.exchange_window);
        measured.push(q.clone());
        samples.push(SimSample {
            t: t + dt,
            com,
            cop,
            cop_margin,
            zmp_reference: {
                let r = pattern.zmp_reference(k + 1);
                let p = anchor.pose().rotation * Vector3::new(r.x, r.y, 0.0);
                Point2::new(p.x + anchor.x, p.y + anchor.y)
            },
            normal_force: normal,
            exchange,
        });
        let torso = sim.link_pose(&config.torso).map_err(sim_error)?.rotation;
        // Roll and pitch of the pelvis, seen in its heading's frame.
        let heading = torso * Vector3::x();
        let level = Rotation3::from_axis_angle(&Vector3::z_axis(), heading.y.atan2(heading.x));
        let (roll, pitch, _) = (level.inverse() * torso).euler_angles();
        tilt_rate = [(roll - tilt[0]) / dt, (pitch - tilt[1]) / dt];
        tilt = [roll, pitch];
        let tilt = (torso * Vector3::z()).z.acos();
        if q[2] < 0.5 * start_height || tilt.is_nan() || tilt >= 0.5 {
            fell = Some(t + dt);
            break;
        }
    }
    let final_feet = [sole_at(&sim, 0)?, sole_at(&sim, 1)?];
    Ok(SimWalkReport {
        final_feet,
        samples,
        q: measured,
        fell,
        ik_error: walker.worst_error(),
        com_path: [com0, previous_com],
        final_speed,
    })
}

fn sim_error(e: linkwork_sim::Error) -> Error {
    Error::Simulation { reason: e.to_string() }
}
