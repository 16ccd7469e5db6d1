//! The capture point (lecture 8, "Capture Step"): where the pendulum's foot must be for the
//! mass to come to rest over it, `ξ = x + ẋ/ω` — the divergent component of motion. With the
//! ZMP held at `p`, `ξ` runs away from it, `ξ(t) = p + (ξ₀ − p) e^{ωt}`, while the convergent
//! part dies out; stepping onto `ξ` stops the robot. Lengths in m, times in s.

use linkwork_geometry::nalgebra::Point2;

use crate::error::{Result, check_finite, check_positive, check_result};
use crate::lipm::{Lipm, State2};
use crate::support::Foot;

impl Lipm {
    /// The capture point of `s` (m): `x + ẋ/ω` on each axis.
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) for a state that is not finite;
    /// [`Error::Overflow`](crate::Error::Overflow) for a capture point beyond f64.
    pub fn capture_point(&self, s: &State2) -> Result<Point2<f64>> {
        check_finite("state", &[s.x.x, s.x.y, s.v.x, s.v.y])?;
        let xi = s.x + s.v / self.omega();
        check_result("capture point", xi.coords.as_slice())?;
        Ok(xi)
    }

    /// The capture point `t` seconds on, the ZMP held at `p`: `p + (ξ₀ − p) e^{ωt}` (m).
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) for a value that is not finite;
    /// [`Error::Overflow`](crate::Error::Overflow) for a capture point beyond f64 (it runs
    /// away as `e^{ωt}`).
    pub fn capture_point_after(
        &self,
        xi: &Point2<f64>,
        p: &Point2<f64>,
        t: f64,
    ) -> Result<Point2<f64>> {
        check_finite("capture point", xi.coords.as_slice())?;
        check_finite("zmp", p.coords.as_slice())?;
        check_finite("t", &[t])?;
        let then = p + (xi - p) * (self.omega() * t).exp();
        check_result("capture point", then.coords.as_slice())?;
        Ok(then)
    }

    /// Whether one step captures the state `s` standing on `stance` (the ZMP there): the
    /// capture point after the quickest step (`min_step_time`, s) within `max_step` (m) of the
    /// stance foot. Then stepping onto it stops the mass; where the capture point is then, is
    /// returned (`None`: not capturable in one step — more steps, or a fall).
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) for a value that is not finite;
    /// [`Error::Invalid`](crate::Error::Invalid) for a step time below 0 or a reach not above 0;
    /// [`Error::Overflow`](crate::Error::Overflow) as [`capture_point_after`](Self::capture_point_after).
    pub fn one_step_capture(
        &self,
        s: &State2,
        stance: &Point2<f64>,
        min_step_time: f64,
        max_step: f64,
    ) -> Result<Option<Point2<f64>>> {
        check_finite("min_step_time", &[min_step_time])?;
        if min_step_time < 0.0 {
            return Err(crate::Error::Invalid {
                what: "min_step_time".into(),
                reason: format!("{min_step_time} is below 0"),
            });
        }
        check_positive("max_step", max_step)?;
        let xi = self.capture_point(s)?;
        let then = self.capture_point_after(&xi, stance, min_step_time)?;
        let reach = (then - stance).norm();
        check_result("step length", &[reach])?;
        Ok((reach <= max_step).then_some(then))
    }
}

/// The one-step capture region: the capture points one step can reach — the segment of the
/// ray the capture point runs along, from where it is after the quickest step to the reach —
/// and the footholds whose sole covers one of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaptureRegion {
    /// The capture point after the quickest step, m.
    pub nearest: Point2<f64>,
    /// The farthest capture point within reach, m (equal to `nearest` for a robot at rest).
    pub farthest: Point2<f64>,
}

impl CaptureRegion {
    /// Whether a step onto `foot` captures: its sole covers a point of the region's segment,
    /// so the ZMP can be put on the capture point of some touchdown time.
    ///
    /// # Errors
    /// As [`Foot::corners`].
    pub fn captured_by(&self, foot: &Foot) -> Result<bool> {
        let corners = foot.corners()?;
        // Clip the segment against the sole's four edges (counter-clockwise; inside on the left).
        let (a, d) = (self.nearest, self.farthest - self.nearest);
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for i in 0..4 {
            let (p, q) = (corners[i], corners[(i + 1) % 4]);
            let e = q - p;
            // side(t) = e × (a + d t − p) ≥ 0.
            let at0 = e.x * (a.y - p.y) - e.y * (a.x - p.x);
            let slope = e.x * d.y - e.y * d.x;
            check_result("capture region", &[at0, slope])?;
            if slope == 0.0 {
                if at0 < 0.0 {
                    return Ok(false);
                }
            } else if slope > 0.0 {
                lo = lo.max(-at0 / slope);
            } else {
                hi = hi.min(-at0 / slope);
            }
        }
        Ok(lo <= hi)
    }
}

impl Lipm {
    /// The one-step capture region of `s` standing on `stance` (the ZMP held there until the
    /// step): the capture points after any step time from `min_step_time` (s) on that are
    /// within `max_step` (m) of the stance foot; `None` when even the quickest step cannot
    /// reach (more steps are needed, or the robot falls).
    ///
    /// # Errors
    /// As [`one_step_capture`](Self::one_step_capture).
    pub fn capture_region(
        &self,
        s: &State2,
        stance: &Point2<f64>,
        min_step_time: f64,
        max_step: f64,
    ) -> Result<Option<CaptureRegion>> {
        let Some(nearest) = self.one_step_capture(s, stance, min_step_time, max_step)? else {
            return Ok(None);
        };
        let away = nearest - stance;
        let distance = away.norm();
        let farthest = if distance > 0.0 { stance + away * (max_step / distance) } else { nearest };
        check_result("capture region", farthest.coords.as_slice())?;
        Ok(Some(CaptureRegion { nearest, farthest }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::nalgebra::Vector2;

    #[test]
    fn a_foot_on_the_capture_point_brings_the_mass_to_rest_over_it() {
        let lipm = Lipm::new(0.8).unwrap();
        let s = State2 { x: Point2::new(0.02, -0.01), v: Vector2::new(0.5, 0.2) };
        let xi = lipm.capture_point(&s).unwrap();
        // The ZMP on the capture point: the mass converges to it, its speed to 0 (after 5 s the
        // convergent part is down to e^{−17.5}; rounding of ξ grows as e^{17.5}, to 1e-9 m).
        let late = lipm.after2(s, &xi, 5.0).unwrap();
        assert!((late.x - xi).norm() < 1e-6 && late.v.norm() < 1e-6, "{late:?} vs {xi}");
        // Anywhere else the mass runs away (here 1 cm short of it).
        let short = xi - Vector2::new(0.01, 0.0);
        let away = lipm.after2(s, &short, 3.0).unwrap();
        assert!((away.x - short).norm() > 0.1, "{away:?}");
        // The capture point under a held ZMP moves as the closed form says.
        let t = 0.25;
        let moved = lipm.capture_point_after(&xi, &short, t).unwrap();
        let direct = lipm.capture_point(&lipm.after2(s, &short, t).unwrap()).unwrap();
        assert!((moved - direct).norm() < 1e-12);
    }

    #[test]
    fn the_capture_region_runs_from_the_quickest_step_to_the_reach() {
        let lipm = Lipm::new(0.8).unwrap();
        let stance = Point2::new(0.0, 0.0);
        let s = State2 { x: stance, v: Vector2::new(0.3, 0.1) };
        let region = lipm.capture_region(&s, &stance, 0.3, 0.4).unwrap().unwrap();
        let quickest = lipm.one_step_capture(&s, &stance, 0.3, 0.4).unwrap().unwrap();
        assert_eq!(region.nearest, quickest);
        assert!(((region.farthest - stance).norm() - 0.4).abs() < 1e-12);
        // Along the push: the farthest point is on the ray through the capture point.
        let (a, b) = (region.nearest - stance, region.farthest - stance);
        assert!((a.x * b.y - a.y * b.x).abs() < 1e-12 && a.dot(&b) > 0.0);
        let sole = |x: f64, y: f64| Foot { centre: Point2::new(x, y), yaw: 0.3, size: [0.2, 0.1] };
        let middle = region.nearest + (region.farthest - region.nearest) * 0.5;
        assert!(region.captured_by(&sole(middle.x, middle.y)).unwrap());
        // A sole beside the segment, or beyond its far end, does not capture.
        let normal = Vector2::new(-b.y, b.x).normalize();
        let beside = middle + normal * 0.2;
        assert!(!region.captured_by(&sole(beside.x, beside.y)).unwrap());
        let beyond = stance + b * 1.5;
        assert!(!region.captured_by(&sole(beyond.x, beyond.y)).unwrap());
        // Half a sole short of the nearest point still covers it.
        let short = region.nearest - b.normalize() * 0.09;
        assert!(region.captured_by(&sole(short.x, short.y)).unwrap());
        assert!(lipm.capture_region(&s, &stance, 0.3, 0.01).unwrap().is_none());
    }

    #[test]
    fn one_step_captures_a_gentle_push_and_not_a_hard_one() {
        let lipm = Lipm::new(0.8).unwrap();
        let stance = Point2::new(0.0, 0.0);
        let push = |v: f64| State2 { x: Point2::new(0.0, 0.0), v: Vector2::new(v, 0.0) };
        let gentle = lipm.one_step_capture(&push(0.3), &stance, 0.3, 0.4).unwrap();
        let step = gentle.expect("a 0.3 m/s push is caught in one step");
        // The step lands where the capture point has gone: ahead, along the push.
        assert!(step.x > 0.0 && step.x <= 0.4 && step.y.abs() < 1e-15, "{step:?}");
        assert_eq!(lipm.one_step_capture(&push(1.5), &stance, 0.3, 0.4).unwrap(), None);
        assert!(lipm.one_step_capture(&push(0.3), &stance, -0.1, 0.4).is_err());
        assert!(lipm.one_step_capture(&push(0.3), &stance, 0.3, 0.0).is_err());
        assert!(lipm.capture_point(&push(f64::NAN)).is_err());
        // Beyond f64: named overflows.
        let away = lipm.capture_point_after(&Point2::new(1.0, 0.0), &stance, 1e300);
        assert!(away.unwrap_err().to_string().contains("capture point"));
        assert!(lipm.one_step_capture(&push(0.3), &stance, 1e300, 0.4).is_err());
        let tiny = Lipm::new(1e-300).unwrap();
        assert!(tiny.capture_point(&push(1e300)).is_ok());
    }
}
