//! A closed-form solver bound to a frame of a [`Model`]: the DH arm's solution mapped through
//! the constant pose of the frame in the table's tool frame, so that targets are the frame's world
//! poses, as for the numerical solver.

use linkwork_description::Model;
use linkwork_description::dh::DhTable;
use linkwork_geometry::Pose;

use super::{Solutions, SphericalWristArm, UrArm};
use crate::data::Data;
use crate::error::{Error, Result};
use crate::fk::{forward_kinematics, frame_pose};

#[derive(Clone, Debug, PartialEq)]
enum Arm {
    Spherical(SphericalWristArm),
    Ur(UrArm),
}

/// The closed-form inverse kinematics of frame `frame` of a 6-joint model whose chain is the DH
/// table's (as the built-in `puma560`, `stanford`, `pa10_6c` and `ur5`, or a model built with
/// [`DhTable::to_model`]): `X_WF(q) = base · A₁ ⋯ A₆ · tool · X_tool,F` with a constant
/// `X_tool,F`.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosedForm {
    arm: Arm,
    /// `X_tool,F`: the frame in the table's tool frame.
    frame_in_tool: Pose,
}

impl ClosedForm {
    /// Picks the solver that covers `table` (a spherical wrist, else a UR-type arm) and checks
    /// that `model`'s frame `frame` moves with the table's tool frame (compared at three
    /// configurations to 1e-9 m and rad).
    ///
    /// # Errors
    /// [`Error::Unsupported`] when no closed form covers the table (both solvers' reasons), the
    /// model does not have the table's six joints, or the frame does not follow the tool frame.
    pub fn new(model: &Model, table: &DhTable, frame: usize) -> Result<Self> {
        let arm = match SphericalWristArm::from_dh(table) {
            Ok(a) => Arm::Spherical(a),
            Err(spherical) => match UrArm::from_dh(table) {
                Ok(a) => Arm::Ur(a),
                Err(ur) => {
                    let reason = |e: Error| match e {
                        Error::Unsupported { reason } => reason,
                        other => other.to_string(),
                    };
                    return Err(Error::Unsupported {
                        reason: format!(
                            "no closed form (spherical wrist: {}; UR: {})",
                            reason(spherical),
                            reason(ur)
                        ),
                    });
                }
            },
        };
        let unsupported = |reason: String| Err(Error::Unsupported { reason });
        if model.nq() != 6 || model.nv() != 6 || model.joints().len() != 7 {
            return unsupported(format!(
                "the model \"{}\" has nq = {}, the DH arm six one-degree-of-freedom joints",
                model.name(),
                model.nq()
            ));
        }
        let mut solver = ClosedForm { arm, frame_in_tool: Pose::identity() };
        let mut data = Data::new(model);
        let configurations =
            [[0.1, -0.2, 0.3, -0.4, 0.5, -0.6], [0.7, 0.3, -0.5, 1.1, -0.9, 0.2], [0.0; 6]];
        for (k, q) in configurations.iter().enumerate() {
            forward_kinematics(model, &mut data, q);
            let x_wf = frame_pose(model, &data, frame);
            let offset = solver.forward(q).inverse_mul(&x_wf);
            if k == 0 {
                solver.frame_in_tool = offset;
            } else {
                let (dt, dr) = offset.distance(&solver.frame_in_tool);
                if dt > 1e-9 || dr > 1e-9 {
                    return unsupported(format!(
                        "frame \"{}\" of \"{}\" does not follow the DH table's tool frame (off by {dt:.1e} m, {dr:.1e} rad)",
                        model.frame(frame).name,
                        model.name()
                    ));
                }
            }
        }
        Ok(solver)
    }

    /// The closed form of frame `frame` of a serial six-joint model given without a DH table (any
    /// URDF): the table is derived from the joint axes ([`DhTable::from_model`]) and the arm
    /// detected from it — a spherical wrist (axes 4, 5 and 6 meet in a point: Pieper's condition)
    /// or a UR-type arm.
    ///
    /// # Errors
    /// [`Error::Model`] when the model is not a serial chain of revolute and prismatic joints to
    /// the frame; [`Error::Unsupported`] as [`ClosedForm::new`].
    pub fn from_model(model: &Model, frame: usize) -> Result<Self> {
        let table = DhTable::from_model(model, frame)?;
        ClosedForm::new(model, &table, frame)
    }

    /// The closed form of frame `frame` of `model` found the way a user would look for one: from
    /// the robot's own DH table when it has one (a built-in robot's, the table a model was built
    /// from) and that table covers the frame, else from the joint axes
    /// ([`from_model`](Self::from_model)).
    ///
    /// # Errors
    /// As [`from_model`](Self::from_model), when neither way finds one.
    pub fn find(model: &Model, table: Option<&DhTable>, frame: usize) -> Result<Self> {
        match table {
            Some(t) => {
                ClosedForm::new(model, t, frame).or_else(|_| ClosedForm::from_model(model, frame))
            }
            None => ClosedForm::from_model(model, frame),
        }
    }

    /// The frame's world pose for `q` (the table's joint values, rad and m).
    pub fn forward(&self, q: &[f64; 6]) -> Pose {
        let tool = match &self.arm {
            Arm::Spherical(a) => a.forward(q),
            Arm::Ur(a) => a.forward(q),
        };
        tool * self.frame_in_tool
    }

    /// Every closed-form solution (up to 8, with flags and limit checks) that places the frame
    /// at `target` (`X_WF`).
    ///
    /// # Errors
    /// As [`SphericalWristArm::solve`] and [`UrArm::solve`].
    pub fn solve(&self, target: &Pose) -> Result<Solutions> {
        let tool_target = *target * self.frame_in_tool.inverse();
        match &self.arm {
            Arm::Spherical(a) => a.solve(&tool_target),
            Arm::Ur(a) => a.solve(&tool_target),
        }
    }

    /// The solution nearest to `seed` (the table's joint values), among those within the joint
    /// limits if `within_limits`: the smallest sum of squared differences, revolute joints
    /// compared modulo 2π and prismatic ones as they are (m).
    ///
    /// # Errors
    /// As [`solve`](Self::solve), or [`Error::Unreachable`] if no solution is within the limits.
    pub fn nearest(
        &self,
        target: &Pose,
        seed: &[f64; 6],
        within_limits: bool,
    ) -> Result<super::WristSolution> {
        let tool_target = *target * self.frame_in_tool.inverse();
        match &self.arm {
            Arm::Spherical(a) => a.nearest(&tool_target, seed, within_limits),
            Arm::Ur(a) => a.nearest(&tool_target, seed, within_limits),
        }
    }

    /// `"spherical wrist"` or `"UR"`: which closed form this is.
    pub fn kind(&self) -> &'static str {
        match self.arm {
            Arm::Spherical(_) => "spherical wrist",
            Arm::Ur(_) => "UR",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_description::{robots, urdf::UrdfOptions};

    #[test]
    fn solves_for_model_frames_and_refuses_others() {
        for (name, kind) in
            [("puma560", "spherical wrist"), ("ur5", "UR"), ("stanford", "spherical wrist")]
        {
            let model = robots::load(name, &UrdfOptions::default()).unwrap().model;
            let table = robots::dh_table(name).unwrap().unwrap();
            let tool = model.link_frame("tool").unwrap();
            let solver = ClosedForm::new(&model, &table, tool).unwrap();
            assert_eq!(solver.kind(), kind);
            let mut data = Data::new(&model);
            let q = [0.3, -0.4, 0.5, 0.6, -0.7, 0.8];
            let q = if name == "stanford" {
                [0.3, -0.4, 0.5, 0.6, -0.7, 0.8].map(|v| v * 0.5)
            } else {
                q
            };
            forward_kinematics(&model, &mut data, &q);
            let target = frame_pose(&model, &data, tool);
            let solutions = solver.solve(&target).unwrap();
            assert!(!solutions.is_empty());
            for s in solutions.as_slice() {
                forward_kinematics(&model, &mut data, &s.q);
                let (dt, dr) = frame_pose(&model, &data, tool).distance(&target);
                assert!(dt < 1e-9 && dr < 1e-9, "{name}: {dt:e} {dr:e}");
            }
        }
        // A frame on link 3 does not follow the tool frame.
        let model = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
        let table = robots::dh_table("puma560").unwrap().unwrap();
        let err = ClosedForm::new(&model, &table, model.link_frame("link3").unwrap()).unwrap_err();
        assert!(err.to_string().contains("does not follow"), "{err}");
        let panda = robots::load("panda", &UrdfOptions::default()).unwrap().model;
        assert!(ClosedForm::new(&panda, &table, 0).is_err());
        let err = ClosedForm::from_model(&panda, panda.link_frame("tool").unwrap()).unwrap_err();
        assert!(err.to_string().contains("7 joints"), "{err}");
    }

    /// A spherical-wrist arm written directly in URDF, with placements that are not DH-like.
    const HAND_MADE: &str = r#"<robot name="hand_made">
      <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
      <link name="l5"/><link name="l6"/><link name="tool"/>
      <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
        <origin xyz="0 0 0.4"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
        <origin xyz="0 0 0.1" rpy="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
        <origin xyz="0.02 0.1 0.45"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
        <origin xyz="0.4 0 0.03" rpy="0.2 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
        <origin xyz="0 0 0"/><axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
        <origin xyz="0 0 0" rpy="0.5 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="flange" type="fixed"><parent link="l6"/><child link="tool"/>
        <origin xyz="0.1 0 0.02" rpy="0.3 0.2 0.1"/></joint>
    </robot>"#;

    #[test]
    fn a_spherical_wrist_is_detected_from_a_urdf_without_dh_table() {
        let options = UrdfOptions::default();
        let model =
            linkwork_description::urdf::read_urdf_str(HAND_MADE, "hand_made.urdf", &options)
                .unwrap()
                .model;
        let tool = model.link_frame("tool").unwrap();
        let solver = ClosedForm::from_model(&model, tool).unwrap();
        assert_eq!(solver.kind(), "spherical wrist");
        let mut data = Data::new(&model);
        let mut rng = linkwork_geometry::random::Rng::seed_from_u64(9);
        for _ in 0..200 {
            let q = model.random_configuration(&mut rng);
            forward_kinematics(&model, &mut data, &q);
            let target = frame_pose(&model, &data, tool);
            let solutions = solver.solve(&target).unwrap();
            let mut found = false;
            for s in solutions.as_slice() {
                forward_kinematics(&model, &mut data, &s.q);
                let (dt, dr) = frame_pose(&model, &data, tool).distance(&target);
                assert!(dt < 1e-9 && dr < 1e-9, "{dt:e} {dr:e}");
                found |= s.q.iter().zip(&q).all(|(a, b)| super::super::wrap(a - b).abs() < 1e-7);
            }
            assert!(found, "the configuration {q:?} is not among its solutions");
        }
    }

    #[test]
    fn the_nearest_solution_wraps_only_revolute_joints() {
        // The Stanford arm's joint 3 is prismatic: its solutions reach the wrist with d₃ = ±r
        // (and turned revolute joints). The seed lies halfway between a +r and a −r solution in
        // the revolute joints, with d₃ = −r + 2π m: modulo 2π it is right at −r, as a length
        // 2π − 2r from +r and 2π from −r. Only lengths are right for a prismatic joint.
        let model = robots::load("stanford", &UrdfOptions::default()).unwrap().model;
        let table = robots::dh_table("stanford").unwrap().unwrap();
        let tool = model.link_frame("tool").unwrap();
        let solver = ClosedForm::new(&model, &table, tool).unwrap();
        let q = [0.3, -0.4, 1.5, core::f64::consts::FRAC_PI_2, -0.7, 0.8];
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q);
        let target = frame_pose(&model, &data, tool);
        let all = solver.solve(&target).unwrap().as_slice().to_vec();
        let wrap = super::super::wrap;
        let plus = *all.iter().find(|s| wrap(s.q[0] - q[0]).abs() < 1e-9 && s.q[2] > 1.0).unwrap();
        let minus =
            *all.iter().find(|s| wrap(s.q[0] - q[0]).abs() < 1e-9 && s.q[2] < -1.0).unwrap();
        let mut seed: [f64; 6] =
            core::array::from_fn(|i| plus.q[i] + wrap(minus.q[i] - plus.q[i]) / 2.0);
        seed[2] = minus.q[2] + core::f64::consts::TAU;
        let distance = |s: &super::super::WristSolution, wrap_all: bool| -> f64 {
            (0..6)
                .map(|i| s.q[i] - seed[i])
                .enumerate()
                .map(|(i, d)| if i != 2 || wrap_all { wrap(d) } else { d })
                .map(|d| d * d)
                .sum()
        };
        let pick = |wrap_all: bool| {
            *all.iter()
                .min_by(|a, b| distance(a, wrap_all).total_cmp(&distance(b, wrap_all)))
                .unwrap()
        };
        let nearest = solver.nearest(&target, &seed, false).unwrap();
        assert_eq!(nearest, pick(false));
        assert_eq!(nearest.q, plus.q);
        // The control: wrapping every coordinate would have chosen the −r solution.
        assert_eq!(pick(true).q, minus.q);
    }

    #[test]
    fn find_takes_the_robots_table_first_and_else_the_joint_axes() {
        let puma = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
        let tool = puma.link_frame("tool").unwrap();
        let table = robots::dh_table("puma560").unwrap().unwrap();
        let with_table = ClosedForm::find(&puma, Some(&table), tool).unwrap();
        assert_eq!(with_table, ClosedForm::new(&puma, &table, tool).unwrap());
        assert_eq!(ClosedForm::find(&puma, None, tool).unwrap().kind(), "spherical wrist");
        // A table that does not describe the model falls back to the joint axes.
        let ur5 = robots::dh_table("ur5").unwrap().unwrap();
        assert_eq!(
            ClosedForm::find(&puma, Some(&ur5), tool).unwrap(),
            ClosedForm::find(&puma, None, tool).unwrap()
        );
        // Neither way: the planar 3R arm has three joints.
        let planar = robots::load("planar3r", &UrdfOptions::default()).unwrap().model;
        let tool = planar.link_frame("tool").unwrap();
        assert!(ClosedForm::find(&planar, None, tool).is_err());
    }
}
