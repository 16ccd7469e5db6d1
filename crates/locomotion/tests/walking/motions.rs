//! Keyframe motions of the biped: standing up from a squat (taught in from two poses) and a
//! kick (Cartesian keyframes), slowed until their ZMP keeps inside the soles on the ground, and
//! played back through the whole-body IK with the multibody ZMP inside the support polygon.

use linkwork_description::{Model, robots, urdf::UrdfOptions};
use linkwork_geometry::nalgebra::Vector3;
use linkwork_locomotion::footsteps::FootstepPlan;
use linkwork_locomotion::keyframes::{Keyframe, KeyframeMotion};
use linkwork_locomotion::{BipedConfig, Walker, WalkingPattern, play_back_targets};

const G: f64 = 9.81;
const DT: f64 = 0.005;

fn biped() -> (Model, BipedConfig) {
    (robots::load("biped", &UrdfOptions::floating()).unwrap().model, BipedConfig::default())
}

fn pose(config: &BipedConfig, model: &Model, hip: f64, knee: f64, ankle: f64) -> Vec<f64> {
    let both = |j: &str, a: f64| [(format!("l_{j}"), a), (format!("r_{j}"), a)];
    let angles: Vec<(String, f64)> =
        [both("hip_pitch", hip), both("knee", knee), both("ankle_pitch", ankle)].concat();
    config.posed(model, &angles).unwrap()
}

/// Plays `motion` back; the smallest margin of the multibody ZMP to the support polygon.
fn multibody_margin(model: &Model, config: &BipedConfig, motion: &KeyframeMotion) -> f64 {
    let n = (motion.duration() / DT).floor() as usize + 1;
    let playback =
        play_back_targets(model, config, n, DT, |k| motion.targets(k as f64 * DT)).unwrap();
    assert!(playback.ik_error < 1e-6, "{}", playback.ik_error);
    (0..n)
        .map(|k| motion.support(k as f64 * DT).unwrap().margin(&playback.zmp[k]).unwrap())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn standing_up_from_a_squat_keeps_the_zmp_in_the_feet() {
    let (model, config) = biped();
    let squat = pose(&config, &model, -1.0, 2.0, -1.0);
    let stand = pose(&config, &model, -0.3, 0.6, -0.3);
    let keys = vec![
        Keyframe::teach(&model, &config, &squat, 0.0, [true, true]).unwrap(),
        Keyframe::teach(&model, &config, &stand, 0.4, [true, true]).unwrap(),
    ];
    let rise = keys[1].targets.com.z - keys[0].targets.com.z;
    assert!(rise > 0.05, "{rise}");
    let fast = KeyframeMotion::new(keys, config.sole_size, G).unwrap();
    let (motion, factor) = fast.slowed_to_fit(0.01, DT).unwrap();
    let (margin, _) = motion.zmp_margin(DT).unwrap();
    eprintln!(
        "squat → stand: {rise:.3} m up in {:.2} s (×{factor:.2}), ZMP margin {:.1} mm",
        motion.duration(),
        margin * 1e3
    );
    assert!(margin >= 0.01);
    // The motion ends where it was taught.
    let end = motion.targets(motion.duration());
    assert!((end.com - motion.keys()[1].targets.com).norm() < 1e-12);
    assert!(multibody_margin(&model, &config, &motion) > 0.0);
}

#[test]
fn a_kick_on_one_foot_keeps_the_zmp_in_the_stance_sole() {
    let (model, config) = biped();
    let stand = FootstepPlan::straight(0, 0.0, config.gait()).unwrap();
    let pattern = WalkingPattern::new(stand, config.preview(&model).unwrap()).unwrap();
    let start = pattern.targets(0);
    let _ = Walker::at(&model, &config, &start).unwrap();
    let key = |time: f64, com_y: f64, right: Vector3<f64>, contact: [bool; 2]| {
        let mut targets = start;
        targets.com.y = com_y;
        targets.com.z -= 0.01;
        targets.feet[1].translation += right;
        // Written four times too fast: the slowing finds the speed.
        Keyframe { time: time / 4.0, targets, contact }
    };
    let over_left = start.feet[0].translation.y;
    let keys = vec![
        key(0.0, 0.0, Vector3::zeros(), [true, true]),
        key(1.0, over_left, Vector3::zeros(), [true, true]),
        key(1.6, over_left, Vector3::new(0.0, 0.0, 0.03), [true, false]),
        key(1.9, over_left, Vector3::new(0.06, 0.0, 0.035), [true, false]),
        key(2.3, over_left, Vector3::new(0.0, 0.0, 0.03), [true, false]),
        key(2.9, over_left, Vector3::zeros(), [true, true]),
        key(3.9, 0.0, Vector3::zeros(), [true, true]),
    ];
    let fast = KeyframeMotion::new(keys, config.sole_size, G).unwrap();
    assert!(fast.zmp_margin(DT).unwrap().0 < 0.0, "too fast to stand on its feet");
    let (motion, factor) = fast.slowed_to_fit(0.015, DT).unwrap();
    assert!(factor > 1.0);
    let (margin, at) = motion.zmp_margin(DT).unwrap();
    eprintln!(
        "kick: {:.2} s (×{factor:.2}), ZMP margin {:.1} mm at {at:.2} s",
        motion.duration(),
        margin * 1e3
    );
    assert!(margin >= 0.015);
    // On the left sole alone while the right one kicks.
    let mid = motion.keys()[3].time;
    assert_eq!(motion.contact(mid), [true, false]);
    assert!(
        (motion.targets(mid).feet[1].translation.x - start.feet[1].translation.x - 0.06).abs()
            < 1e-12
    );
    let multibody = multibody_margin(&model, &config, &motion);
    eprintln!("kick: the multibody ZMP keeps {:.1} mm inside the support", multibody * 1e3);
    assert!(multibody > 0.0);
    // A keyframe with the stance foot sliding, or none on the ground, is refused.
    let mut sliding = motion.keys().to_vec();
    sliding[1].targets.feet[0].translation.x += 0.01;
    let err = KeyframeMotion::new(sliding, config.sole_size, G).unwrap_err();
    assert!(err.to_string().contains("keys[1].feet[0]"), "{err}");
    let mut flying = motion.keys().to_vec();
    flying[3].contact = [false, false];
    assert!(KeyframeMotion::new(flying, config.sole_size, G).is_err());
    // The centre of mass held beside the stance sole: no speed fits.
    let mut beside = motion.keys().to_vec();
    for k in &mut beside[1..6] {
        k.targets.com.y = over_left + 0.08;
    }
    let err = KeyframeMotion::new(beside, config.sole_size, G)
        .unwrap()
        .slowed_to_fit(0.0, DT)
        .unwrap_err();
    assert!(err.to_string().contains("16 times slower"), "{err}");
}
