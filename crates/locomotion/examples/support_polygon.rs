//! Support polygons and the two stability measures of lecture 8: the biped's soles in double
//! and single support, the stability margin of the centre of mass (static stability) and of the
//! ZMP (dynamic stability), for a robot standing still and one whose whole body accelerates.
//!
//! Checks: the double-support polygon spans both soles; a point between the feet is statically
//! stable on both and unstable on one; at rest the ZMP is the centre of mass's projection; an
//! acceleration that puts the ZMP outside the soles is infeasible, and the margin says by how
//! much.
#![allow(clippy::print_stdout)]

use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::nalgebra::Point2;
use linkwork_locomotion::footsteps::FootstepPlan;
use linkwork_locomotion::{
    BipedConfig, Foot, SupportPolygon, Walker, WalkingPattern, static_margin, zmp, zmp_margin,
};

fn main() -> anyhow::Result<()> {
    let model = robots::load("biped", &UrdfOptions::floating())?.model;
    let config = BipedConfig::default();
    // Standing with the soles 0.1 m apart (the walk's start: whole-body IK from the crouch).
    let stand = FootstepPlan::straight(0, 0.0, config.gait())?;
    let pattern = WalkingPattern::new(stand, config.preview(&model)?)?;
    let q = Walker::new(&model, &config, &pattern)?.q().to_vec();
    let soles = config.sole_poses(&model, &q)?;
    let feet = soles.map(|x| Foot {
        centre: Point2::new(x.translation.x, x.translation.y),
        yaw: 0.0,
        size: config.sole_size,
    });
    let double = SupportPolygon::of_feet(&feet)?;
    let single = SupportPolygon::of_feet(&feet[..1])?;
    println!(
        "double support: {} vertices, {:.4} m²; single (left) {} vertices, {:.4} m²",
        double.vertices().len(),
        double.area()?,
        single.vertices().len(),
        single.area()?
    );
    assert!((single.area()? - config.sole_size[0] * config.sole_size[1]).abs() < 1e-12);
    assert!(double.area()? > 2.0 * single.area()? - 1e-12);

    // Static stability: the crouch's centre of mass over the middle of the feet.
    let mut data = linkwork_dynamics::Data::new(&model);
    let com = *linkwork_dynamics::center_of_mass(&model, &mut data, &q)?;
    let com = Point2::new(com.x, com.y);
    let (both, left) = (static_margin(&double, &com)?, static_margin(&single, &com)?);
    println!(
        "centre of mass ({:.4}, {:.4}) m: margin {:.1} mm on both feet, {:.1} mm on the left one",
        com.x,
        com.y,
        both * 1e3,
        left * 1e3
    );
    assert!(both > 0.03 && left < 0.0);

    // Dynamic stability: the ZMP of the multibody motion, at rest and accelerating.
    let nv = model.nv();
    let (v, mut a) = (vec![0.0; nv], vec![0.0; nv]);
    let (rest, _) = zmp(&model, &mut data, &q, &v, &a)?;
    println!(
        "at rest the ZMP is ({:.4}, {:.4}) m, {:.2e} m from the CoM projection",
        rest.x,
        rest.y,
        (rest - com).norm()
    );
    assert!((rest - com).norm() < 1e-12);
    for accel in [1.0, 5.0] {
        a[0] = accel; // the free flyer's linear acceleration along its x axis, m/s²
        let (p, _) = zmp(&model, &mut data, &q, &v, &a)?;
        let margin = zmp_margin(&double, &p)?;
        println!(
            "accelerating at {accel} m/s²: ZMP ({:.4}, {:.4}) m, margin {:.1} mm — {}",
            p.x,
            p.y,
            margin * 1e3,
            if margin >= 0.0 {
                "feasible"
            } else {
                "infeasible: the robot would tip over its heels"
            }
        );
        assert!(p.x < rest.x);
        assert_eq!(margin >= 0.0, accel < 2.0);
    }
    Ok(())
}
