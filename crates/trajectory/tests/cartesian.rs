//! Cartesian lines and arcs, and the notes' Bounded_Deviation on the PUMA 560.
#![allow(clippy::unwrap_used)]

use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::{Pose, Rotation3, Vector3};
use linkwork_kinematics::ik::{IkOptions, IkSolver};
use linkwork_kinematics::{Data, forward_kinematics, frame_pose};
use linkwork_trajectory::{
    CartesianArc, CartesianLimits, CartesianLine, DeviationOptions, Error, bounded_deviation,
};

fn limits(jerk: Option<(f64, f64)>) -> CartesianLimits {
    CartesianLimits {
        linear_velocity: 0.5,
        linear_acceleration: 1.0,
        angular_velocity: 1.0,
        angular_acceleration: 2.0,
        jerk,
    }
}

#[test]
fn lines_interpolate_position_and_orientation_within_the_limits() {
    let from = Pose::new(Rotation3::from_euler_angles(0.1, -0.2, 0.3), Vector3::new(0.4, 0.1, 0.3));
    let to = Pose::new(Rotation3::from_euler_angles(-0.5, 0.4, 1.2), Vector3::new(0.1, 0.5, 0.6));
    for jerk in [None, Some((5.0, 10.0))] {
        let line = CartesianLine::new(&from, &to, &limits(jerk)).unwrap();
        let t_end = line.duration();
        let (start, _) = line.pose_at(0.0);
        let (end, v_end) = line.pose_at(t_end);
        assert!((start.translation - from.translation).norm() < 1e-15);
        assert!((end.translation - to.translation).norm() < 1e-12);
        // (nalgebra's angle_to is acos-based: NaN within rounding of equal rotations.)
        let angle = linkwork_geometry::so3::log(&(end.rotation * to.rotation.inverse())).norm();
        assert!(angle < 1e-9, "{jerk:?}: {angle}");
        assert!(v_end.linear.norm() < 1e-9 && v_end.angular.norm() < 1e-9);
        let n = 2000;
        for i in 0..=n {
            let t = t_end * i as f64 / n as f64;
            let (pose, v) = line.pose_at(t);
            assert!(
                v.linear.norm() <= 0.5 + 1e-9 && v.angular.norm() <= 1.0 + 1e-9,
                "{jerk:?} at {t}"
            );
            // On the straight line between the positions.
            let d = to.translation - from.translation;
            let along = (pose.translation - from.translation).dot(&d) / d.norm_squared();
            let off = pose.translation - from.translation - d * along;
            assert!(off.norm() < 1e-12);
            // The velocity is the derivative of the pose.
            if i > 0 && i < n {
                let h = 1e-6;
                let (a, b) = (line.pose_at(t - h).0, line.pose_at(t + h).0);
                let fd = (b.translation - a.translation) / (2.0 * h);
                assert!((fd - v.linear).norm() < 1e-5);
                let w =
                    linkwork_geometry::so3::log(&(b.rotation * a.rotation.inverse())) / (2.0 * h);
                assert!((w - v.angular).norm() < 1e-4, "{w} vs {}", v.angular);
            }
        }
    }
    let err = CartesianLine::new(&from, &from, &limits(None)).unwrap_err();
    assert!(matches!(err, Error::Sequence { .. }));
}

#[test]
fn arcs_keep_their_radius() {
    let start = Pose::new(Rotation3::identity(), Vector3::new(0.5, 0.0, 0.2));
    let center = Vector3::new(0.3, 0.0, 0.2);
    let mut durations = Vec::new();
    for jerk in [None, Some((2.0, 4.0))] {
        let arc = CartesianArc::new(
            &start,
            &center,
            &Vector3::z(),
            std::f64::consts::FRAC_PI_2,
            &limits(jerk),
        )
        .unwrap();
        let n = 2000;
        let h = arc.duration() / n as f64;
        let mut previous = None;
        for i in 0..=n {
            let (pose, v) = arc.pose_at(h * i as f64);
            assert!(((pose.translation - center).norm() - 0.2).abs() < 1e-12);
            assert!(v.linear.dot(&(pose.translation - center)).abs() < 1e-12, "tangent");
            assert!(v.linear.norm() <= 0.5 + 1e-9 && v.angular.norm() <= 1.0 + 1e-9);
            if let Some(w) = previous {
                // Tangential acceleration within the linear limit, the jerk-limited one smooth.
                let dv: f64 = v.linear.norm() - w;
                assert!(dv.abs() / h <= 1.0 + 1e-6, "{jerk:?} at step {i}");
            }
            previous = Some(v.linear.norm());
        }
        let (end, _) = arc.pose_at(arc.duration());
        assert!((end.translation - Vector3::new(0.3, 0.2, 0.2)).norm() < 1e-12);
        assert!((end.rotation.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        durations.push(arc.duration());
    }
    assert!(durations[1] > durations[0], "limiting the jerk takes longer: {durations:?}");
    assert!(CartesianArc::new(&start, &center, &Vector3::zeros(), 1.0, &limits(None)).is_err());
}

#[test]
fn bounded_deviation_on_the_puma() {
    let model = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
    let tool = model.link_frame("tool").unwrap();
    let mut data = Data::new(&model);
    let (qa, qb) = ([0.2, -0.6, 0.4, 0.1, 0.8, 0.0], [0.9, -0.3, 0.1, -0.2, 0.5, 0.4]);
    forward_kinematics(&model, &mut data, &qa);
    let w0 = frame_pose(&model, &data, tool);
    forward_kinematics(&model, &mut data, &qb);
    let w1 = frame_pose(&model, &data, tool);
    let mut ik = IkSolver::new(&model, IkOptions::default()).unwrap();
    let mut counts = Vec::new();
    for epsilon in [1e-2, 1e-3, 1e-4] {
        let options = DeviationOptions { epsilon, ..DeviationOptions::default() };
        let b = bounded_deviation(&model, tool, (&w0, &w1), &qa, &mut ik, &options).unwrap();
        assert!(b.deviation < epsilon);
        assert!(b.parameters.windows(2).all(|w| w[0] < w[1]));
        assert_eq!((b.parameters[0], *b.parameters.last().unwrap()), (0.0, 1.0));
        for (q, pose) in b.configurations.iter().zip(&b.poses) {
            forward_kinematics(&model, &mut data, q);
            let w = frame_pose(&model, &data, tool);
            assert!((w.translation - pose.translation).norm() < 1e-8, "knots lie on the line");
        }
        // Every joint-space segment's midpoint is within ε of the line's midpoint.
        for k in 0..b.parameters.len() - 1 {
            let qm: Vec<f64> = b.configurations[k]
                .iter()
                .zip(&b.configurations[k + 1])
                .map(|(a, c)| 0.5 * (a + c))
                .collect();
            forward_kinematics(&model, &mut data, &qm);
            let mid = 0.5 * (b.poses[k].translation + b.poses[k + 1].translation);
            assert!((frame_pose(&model, &data, tool).translation - mid).norm() < epsilon);
        }
        counts.push(b.parameters.len());
    }
    assert!(counts[0] < counts[1] && counts[1] < counts[2], "smaller ε, more knots: {counts:?}");
    // A line that leaves the workspace.
    let far = Pose::new(w1.rotation, Vector3::new(3.0, 0.0, 0.5));
    let err =
        bounded_deviation(&model, tool, (&w0, &far), &qa, &mut ik, &DeviationOptions::default())
            .unwrap_err();
    assert!(matches!(err, Error::Unreachable { .. }), "{err}");
    // The notes' other difficulties. A start at the wrist singularity (θ5 = 0):
    let mut q_sing = qa;
    q_sing[4] = 0.0;
    forward_kinematics(&model, &mut data, &q_sing);
    let w_sing = frame_pose(&model, &data, tool);
    let err = bounded_deviation(
        &model,
        tool,
        (&w_sing, &w1),
        &q_sing,
        &mut ik,
        &DeviationOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(err, Error::Singular { parameter, .. } if parameter == 0.0), "{err}");
    // A knot whose IK solution lands away from its joint-space seed counts as a branch change
    // (made certain here by allowing no step at all).
    let strict =
        DeviationOptions { epsilon: 1e-6, max_joint_step: 1e-12, ..DeviationOptions::default() };
    let err = bounded_deviation(&model, tool, (&w0, &w1), &qa, &mut ik, &strict).unwrap_err();
    assert!(
        matches!(err, Error::ConfigurationChange { parameter, .. } if parameter == 0.5),
        "{err}"
    );
    // Bad input is an error, not a panic.
    let nan = DeviationOptions { singular_value: f64::NAN, ..DeviationOptions::default() };
    assert!(matches!(
        bounded_deviation(&model, tool, (&w0, &w1), &qa, &mut ik, &nan),
        Err(Error::NotPositive { .. })
    ));
    let options = DeviationOptions::default();
    assert!(matches!(
        bounded_deviation(&model, tool, (&w0, &w1), &qa[..5], &mut ik, &options),
        Err(Error::Dimension { .. })
    ));
    assert!(matches!(
        bounded_deviation(&model, 10_000, (&w0, &w1), &qa, &mut ik, &options),
        Err(Error::Dimension { .. })
    ));
}
