//! The ZMP of a multibody motion (lecture 8, "Zero Moment Point (ZMP)"): the ground reaction a
//! free-floating robot needs for the motion `(q, q̇, q̈)` is the wrench inverse dynamics asks of
//! its free-flyer root; the ZMP is that wrench's centre of pressure on the ground plane. On a
//! robot at rest it is the centre of mass's projection; in motion it moves against the
//! acceleration: `x_c − z_c ẍ_c / g − L̇_y / (m g)` on level ground.

use linkwork_description::{JointKind, Model};
use linkwork_dynamics::{Data, center_of_mass, rnea};
use linkwork_geometry::nalgebra::{Point2, Vector3};

use crate::cop::center_of_pressure_of_wrench;
use crate::error::{Error, Result};

/// The ZMP (m, on the ground plane z = 0 of the world) of the free-floating `model`'s motion
/// `q` (len nq), `v` (len nv), `a` (len nv), with `data` sized for it; the ground reaction
/// wrench (force N, moment N·m about the world's origin) into the returned pair too.
///
/// # Errors
/// [`Error::Invalid`] for a model whose root is not a free flyer (the ground reaction is the
/// root's wrench), a vector of the wrong length, a motion that inverse dynamics refuses (it
/// names the value) or a motion that needs the ground to pull (its normal force not above 0).
pub fn zmp(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<(Point2<f64>, [Vector3<f64>; 2])> {
    if model.njoints() < 2 || !matches!(model.joint(1).kind, JointKind::FreeFlyer) {
        return Err(Error::Invalid {
            what: "model".into(),
            reason: "its root is not a free flyer: the ZMP needs the ground reaction at it".into(),
        });
    }
    for (what, x, n) in [("q", q, model.nq()), ("v", v, model.nv()), ("a", a, model.nv())] {
        if x.len() != n {
            return Err(Error::Invalid {
                what: what.into(),
                reason: format!("it has {} values, the model needs {n}", x.len()),
            });
        }
    }
    let refused = |e: linkwork_dynamics::Error| Error::Invalid {
        what: "motion".into(),
        reason: e.to_string(),
    };
    let tau = rnea(model, data, q, v, a).map_err(refused)?;
    // The root's wrench, in its frame (linear first), to the world about the origin; the
    // root's placement from the centre-of-mass pass (inverse dynamics keeps only the relative
    // ones).
    let (f, n) = (Vector3::new(tau[0], tau[1], tau[2]), Vector3::new(tau[3], tau[4], tau[5]));
    center_of_mass(model, data, q).map_err(refused)?;
    let root = &data.joint_in_world[1];
    let f_world = root.rotation * f;
    let n_world = root.rotation * n + root.translation.cross(&f_world);
    let p = center_of_pressure_of_wrench(&f_world, &n_world)?;
    Ok((p, [f_world, n_world]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_description::robots;
    use linkwork_description::urdf::UrdfOptions;
    use linkwork_geometry::random::Rng;

    fn biped() -> Model {
        robots::load("biped", &UrdfOptions::floating()).unwrap().model
    }

    #[test]
    fn at_rest_the_zmp_is_the_centre_of_mass_projection() {
        let model = biped();
        let mut data = Data::new(&model);
        let mut rng = Rng::seed_from_u64(4);
        for _ in 0..20 {
            let mut q = model.neutral();
            // Somewhere on the ground, turned about z, the legs bent at random.
            q[0] = rng.uniform_range(-1.0, 1.0);
            q[1] = rng.uniform_range(-1.0, 1.0);
            q[2] = 0.8;
            let yaw: f64 = rng.uniform_range(-3.0, 3.0);
            (q[5], q[6]) = ((yaw / 2.0).sin(), (yaw / 2.0).cos());
            for x in q.iter_mut().skip(7) {
                *x = rng.uniform_range(-0.3, 0.3);
            }
            let zero = vec![0.0; model.nv()];
            let (p, [f, _]) = zmp(&model, &mut data, &q, &zero, &zero).unwrap();
            let c = *center_of_mass(&model, &mut data, &q).unwrap();
            assert!((p.coords - c.xy()).norm() < 1e-12, "{p} vs {c}");
            // The ground carries the weight.
            let weight = model.total_mass() * model.gravity().norm();
            assert!((f.z - weight).abs() < 1e-9 * weight && f.xy().norm() < 1e-9 * weight);
        }
    }

    #[test]
    fn accelerating_the_whole_robot_moves_the_zmp_back_by_height_over_g() {
        // All joints still, the root (level, not turning) accelerated along x: no change of
        // angular momentum, so the ZMP is the LIPM's x_c − z_c ẍ / g exactly.
        let model = biped();
        let mut data = Data::new(&model);
        let mut q = model.neutral();
        q[2] = 0.8;
        let v = vec![0.0; model.nv()];
        let mut a = vec![0.0; model.nv()];
        a[0] = 1.5;
        let (p, [f, _]) = zmp(&model, &mut data, &q, &v, &a).unwrap();
        let c = *center_of_mass(&model, &mut data, &q).unwrap();
        let g = model.gravity().norm();
        assert!((p.x - (c.x - c.z * 1.5 / g)).abs() < 1e-12, "{p} vs {c}");
        assert!((p.y - c.y).abs() < 1e-12);
        assert!((f.x - model.total_mass() * 1.5).abs() < 1e-9);
    }

    #[test]
    fn a_fixed_base_a_short_vector_and_a_falling_robot_are_refused() {
        let fixed = robots::load("biped", &UrdfOptions::default()).unwrap().model;
        let mut data = Data::new(&fixed);
        let (q, v) = (fixed.neutral(), vec![0.0; fixed.nv()]);
        let err = zmp(&fixed, &mut data, &q, &v, &v).unwrap_err().to_string();
        assert!(err.contains("free flyer"), "{err}");
        let model = biped();
        let mut data = Data::new(&model);
        let q = model.neutral();
        let v = vec![0.0; model.nv()];
        assert!(zmp(&model, &mut data, &q[..5], &v, &v).unwrap_err().to_string().contains("q"));
        // Falling freely (the root accelerated down at g): no ground reaction at all.
        let mut a = vec![0.0; model.nv()];
        a[2] = -model.gravity().norm();
        assert!(
            zmp(&model, &mut data, &q, &v, &a).unwrap_err().to_string().contains("not above 0")
        );
        let mut nan = q.clone();
        nan[8] = f64::NAN;
        assert!(zmp(&model, &mut data, &nan, &v, &v).is_err());
    }
}
