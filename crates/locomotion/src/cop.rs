//! The centre of pressure (lecture 8, "Center of Pressure (CoP)"): where the resultant of the
//! ground's reaction acts, the point of the ground plane (z = 0) about which its moment has no
//! horizontal part — on level ground the ZMP. From contact forces at points on the ground, or
//! from the total reaction wrench as a force-torque sensor measures it. Metres and newtons in
//! the world frame (z up).

use linkwork_geometry::nalgebra::{Point2, Point3, Vector3};

use crate::error::{Error, Result, check_finite, check_result};

/// The centre of pressure of contact forces `(point, force)` at points on the ground plane
/// (m, N): `Σ f_z,i (x_i, y_i) / Σ f_z,i`. Horizontal force components (friction) do not move
/// it.
///
/// # Errors
/// [`Error::NotFinite`] naming a contact value that is not finite; [`Error::Invalid`] for a
/// point off the ground plane (|z| over 1 µm), or a total normal force not above 0 (no
/// support: the ground only pushes); [`Error::Overflow`] for sums or a point beyond f64.
pub fn center_of_pressure(contacts: &[(Point3<f64>, Vector3<f64>)]) -> Result<Point2<f64>> {
    let (mut weighted, mut total) = (Point2::origin().coords, 0.0);
    for (i, (p, f)) in contacts.iter().enumerate() {
        check_finite(&format!("contacts[{i}] point"), p.coords.as_slice())?;
        check_finite(&format!("contacts[{i}] force"), f.as_slice())?;
        if p.z.abs() > 1e-6 {
            return Err(Error::Invalid {
                what: format!("contacts[{i}] point"),
                reason: format!("z = {} m: not on the ground plane", p.z),
            });
        }
        weighted += p.xy().coords * f.z;
        total += f.z;
    }
    check_result("centre of pressure", &[weighted.x, weighted.y, total])?;
    normal_force(total)?;
    let cop = Point2::from(weighted / total);
    check_result("centre of pressure", cop.coords.as_slice())?;
    Ok(cop)
}

/// The centre of pressure of the total ground reaction wrench — force `f` (N) and moment `n`
/// about the world's origin (N·m): the point `p` of the ground plane where the moment
/// `n − p × f` has no horizontal part, `p = (−n_y / f_z, n_x / f_z)`.
///
/// # Errors
/// [`Error::NotFinite`] for a value that is not finite; [`Error::Invalid`] for a normal force
/// `f_z` not above 0; [`Error::Overflow`] for a point beyond f64 (a tiny normal force).
pub fn center_of_pressure_of_wrench(f: &Vector3<f64>, n: &Vector3<f64>) -> Result<Point2<f64>> {
    check_finite("force", f.as_slice())?;
    check_finite("moment", n.as_slice())?;
    normal_force(f.z)?;
    let cop = Point2::new(-n.y / f.z, n.x / f.z);
    check_result("centre of pressure", cop.coords.as_slice())?;
    Ok(cop)
}

fn normal_force(total: f64) -> Result<()> {
    if total > 0.0 {
        Ok(())
    } else {
        Err(Error::Invalid {
            what: "normal force".into(),
            reason: format!("{total} N is not above 0: the ground only pushes"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    #[test]
    fn an_even_load_presses_at_the_middle_and_a_biased_one_towards_the_load() {
        let corners = [(-0.1, -0.05), (0.1, -0.05), (0.1, 0.05), (-0.1, 0.05)]
            .map(|(x, y)| Point3::new(x, y, 0.0));
        let even: Vec<_> = corners.iter().map(|p| (*p, Vector3::new(3.0, -1.0, 100.0))).collect();
        let cop = center_of_pressure(&even).unwrap();
        assert!(cop.coords.norm() < 1e-15, "{cop}");
        // The load on the toes (x = 0.1): the CoP moves to them, friction does not move it.
        let toes: Vec<_> = corners
            .iter()
            .map(|p| (*p, Vector3::new(50.0, 0.0, if p.x > 0.0 { 300.0 } else { 100.0 })))
            .collect();
        let cop = center_of_pressure(&toes).unwrap();
        assert!((cop.x - 0.05).abs() < 1e-15 && cop.y.abs() < 1e-15, "{cop}");
    }

    #[test]
    fn the_wrench_form_agrees_with_the_point_forces() {
        let mut rng = Rng::seed_from_u64(8);
        for _ in 0..100 {
            let contacts: Vec<(Point3<f64>, Vector3<f64>)> = (0..6)
                .map(|_| {
                    let p = Point3::new(
                        rng.uniform_range(-0.2, 0.3),
                        rng.uniform_range(-0.2, 0.2),
                        0.0,
                    );
                    let f = Vector3::new(
                        rng.uniform_range(-20.0, 20.0),
                        rng.uniform_range(-20.0, 20.0),
                        rng.uniform_range(1.0, 200.0),
                    );
                    (p, f)
                })
                .collect();
            let (force, moment) =
                contacts.iter().fold((Vector3::zeros(), Vector3::zeros()), |(f, n), (p, fi)| {
                    (f + fi, n + p.coords.cross(fi))
                });
            let a = center_of_pressure(&contacts).unwrap();
            let b = center_of_pressure_of_wrench(&force, &moment).unwrap();
            assert!((a - b).norm() < 1e-12, "{a} vs {b}");
        }
    }

    #[test]
    fn no_support_and_bad_values_are_named() {
        let up = [(Point3::new(0.0, 0.0, 0.0), Vector3::new(0.0, 0.0, -5.0))];
        assert!(center_of_pressure(&up).unwrap_err().to_string().contains("not above 0"));
        assert!(center_of_pressure(&[]).is_err());
        let high = [(Point3::new(0.0, 0.0, 0.1), Vector3::new(0.0, 0.0, 5.0))];
        assert!(center_of_pressure(&high).unwrap_err().to_string().contains("ground plane"));
        let nan = [(Point3::new(0.0, f64::NAN, 0.0), Vector3::new(0.0, 0.0, 5.0))];
        assert!(center_of_pressure(&nan).unwrap_err().to_string().contains("contacts[0] point"));
        let n = Vector3::new(0.0, 0.0, 0.0);
        assert!(center_of_pressure_of_wrench(&Vector3::new(0.0, 0.0, 0.0), &n).is_err());
        assert!(center_of_pressure_of_wrench(&Vector3::new(0.0, f64::INFINITY, 1.0), &n).is_err());
        // Finite inputs, answers beyond f64: named overflows.
        let big = (Point3::new(1e300, 0.0, 0.0), Vector3::new(0.0, 0.0, 1e300));
        let err = center_of_pressure(&[big, big]).unwrap_err().to_string();
        assert!(err.contains("centre of pressure") && err.contains("overflows"), "{err}");
        let tiny = Vector3::new(0.0, 0.0, 1e-300);
        assert!(center_of_pressure_of_wrench(&tiny, &Vector3::new(1e300, 0.0, 0.0)).is_err());
    }
}
