//! Walking by the divergent component of motion (lecture 8, "Capture Step", as Englsberger,
//! Ott & Albu-Schäffer 2015 control it): the DCM `ξ = x + ẋ/ω` obeys `ξ̇ = ω (ξ − p)` — it
//! runs away from the ZMP `p` — while the centre of mass follows it stably,
//! `ẋ = −ω (x − ξ)`. Plan `ξ` backwards from the end of a walk, and feed the error back
//! through the ZMP, limited to the feet on the ground.
//!
//! The reference: for a ZMP reference `p(t)` linear over each phase (as a [`FootstepPlan`]
//! gives it), `ξ_p = p + ṗ/ω` solves `ξ̇ = ω(ξ − p)` and every solution is
//! `ξ(t) = ξ_p(t) + (ξ(T) − ξ_p(T)) e^{ω(t − T)}`; starting from the last phase's end, where
//! the robot stands over its ZMP, each phase's end value is the next phase's start — the
//! divergent part never grows, so the plan is the one bounded solution.
//!
//! The feedback: `p = ξ − ξ̇_ref/ω + (k/ω)(ξ − ξ_ref)` makes the error decay as
//! `ξ̇ − ξ̇_ref = −k (ξ − ξ_ref)` as long as `p` is on the feet; it is clamped to the support
//! polygon, the most an ankle can push. Lengths in m, times in s.

use linkwork_geometry::nalgebra::{Point2, Vector2};

use crate::error::{Result, check_finite, check_positive, check_result};
use crate::footsteps::FootstepPlan;
use crate::lipm::Lipm;
use crate::support::SupportPolygon;

/// The DCM reference of a footstep plan: `ξ` at the end of each of its phases.
#[derive(Debug, Clone, PartialEq)]
pub struct DcmReference {
    lipm: Lipm,
    plan: FootstepPlan,
    end: Vec<Point2<f64>>,
}

/// The references at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcmSample {
    /// The DCM reference `ξ_ref`, m.
    pub xi: Point2<f64>,
    /// Its rate `ξ̇_ref`, m/s.
    pub xi_rate: Vector2<f64>,
    /// The ZMP reference `p_ref = ξ_ref − ξ̇_ref/ω`, m.
    pub zmp: Point2<f64>,
}

impl DcmReference {
    /// The bounded DCM of `plan`'s ZMP reference for the pendulum `lipm`.
    pub fn new(plan: FootstepPlan, lipm: Lipm) -> Self {
        let omega = lipm.omega();
        let phases = plan.phases();
        let mut end = vec![Point2::origin(); phases.len()];
        let mut next = phases.last().map_or(Point2::origin(), |p| p.zmp[1]);
        for (i, phase) in phases.iter().enumerate().rev() {
            end[i] = next;
            // ξ at this phase's start: ξ_p(0) + (ξ(T) − ξ_p(T)) e^{−ωT}.
            let rate = (phase.zmp[1] - phase.zmp[0]) / phase.duration;
            let particular = |p: Point2<f64>| p + rate / omega;
            next = particular(phase.zmp[0])
                + (next - particular(phase.zmp[1])) * (-omega * phase.duration).exp();
        }
        DcmReference { lipm, plan, end }
    }

    /// The plan.
    pub fn plan(&self) -> &FootstepPlan {
        &self.plan
    }

    /// The pendulum.
    pub fn lipm(&self) -> &Lipm {
        &self.lipm
    }

    /// The references at time `t` (s; clamped to the plan). Allocates nothing.
    pub fn at(&self, t: f64) -> DcmSample {
        let omega = self.lipm.omega();
        let i = self.plan.phase_index(t);
        let phase = &self.plan.phases()[i];
        let tau = (t - phase.start).clamp(0.0, phase.duration);
        let tau = if tau.is_nan() { 0.0 } else { tau };
        let rate = (phase.zmp[1] - phase.zmp[0]) / phase.duration;
        let zmp = phase.zmp[0] + rate * tau;
        let decay =
            (self.end[i] - (phase.zmp[1] + rate / omega)) * (omega * (tau - phase.duration)).exp();
        let xi = zmp + rate / omega + decay;
        DcmSample { xi, xi_rate: rate + decay * omega, zmp }
    }

    /// The DCM at the start of the plan: where the robot must begin for the plan to hold, m.
    pub fn start(&self) -> Point2<f64> {
        self.at(0.0).xi
    }
}

/// DCM feedback through the ZMP, limited to the support polygon, for a controller that holds
/// its ZMP command over each period `dt`.
///
/// Held over `[t, t + dt]`, a ZMP `p` takes the DCM to `p + (ξ − p) e^{ω dt}` exactly. The
/// command asks for the reference one period on plus the error decayed by `e^{−k dt}`:
/// `p = (ξ_des − e^{ω dt} ξ) / (1 − e^{ω dt})`, `ξ_des = ξ_ref(t + dt) + e^{−k dt}(ξ − ξ_ref(t))`
/// — the sampled form of `p = ξ − ξ̇_ref/ω + (k/ω)(ξ − ξ_ref)`, without the continuous law's
/// lag of a few millimetres on the double-support ramps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcmFeedback {
    growth: f64,
    decay: f64,
    gain: f64,
    dt: f64,
}

impl DcmFeedback {
    /// Feedback for the pendulum `lipm`, the error decaying at `gain` (1/s), commands held for
    /// `dt` (s).
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) or [`Error::Invalid`](crate::Error::Invalid)
    /// for a gain or period not finite and above 0; [`Error::Overflow`](crate::Error::Overflow)
    /// for a period so long that `e^{ω dt}` is beyond f64.
    pub fn new(lipm: &Lipm, gain: f64, dt: f64) -> Result<Self> {
        check_positive("gain", gain)?;
        check_positive("dt", dt)?;
        let growth = (lipm.omega() * dt).exp();
        check_result("DCM growth per period", &[growth])?;
        if growth <= 1.0 {
            return Err(crate::Error::Invalid {
                what: "dt".into(),
                reason: format!("{dt} s is too short for the pendulum to move in f64"),
            });
        }
        Ok(DcmFeedback { growth, decay: (-gain * dt).exp(), gain, dt })
    }

    /// The decay rate of the error, 1/s.
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// The period the commands are held for, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The ZMP to hold for the next period (m), for the measured DCM `xi` (m), the reference
    /// now and one period on, clamped to `support`; and the unclamped one, to tell whether the
    /// ankle was saturated. Allocates nothing.
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) for a DCM or reference that is not finite;
    /// [`Error::Overflow`](crate::Error::Overflow) for a command beyond f64.
    pub fn zmp(
        &self,
        xi: &Point2<f64>,
        now: &DcmSample,
        next: &DcmSample,
        support: &SupportPolygon,
    ) -> Result<(Point2<f64>, Point2<f64>)> {
        check_finite("xi", xi.coords.as_slice())?;
        check_finite("reference", &[now.xi.x, now.xi.y, next.xi.x, next.xi.y])?;
        let wanted_xi = next.xi + (xi - now.xi) * self.decay;
        let wanted =
            Point2::from((wanted_xi.coords - xi.coords * self.growth) / (1.0 - self.growth));
        check_result("ZMP command", wanted.coords.as_slice())?;
        let clamped = support.nearest(&wanted)?;
        Ok((clamped, wanted))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::footsteps::GaitParams;
    use crate::lipm::State2;

    fn reference() -> DcmReference {
        let plan = FootstepPlan::straight(4, 0.25, GaitParams::default()).unwrap();
        DcmReference::new(plan, Lipm::new(0.8).unwrap())
    }

    #[test]
    fn the_reference_solves_the_dcm_equation_and_ends_at_rest() {
        let r = reference();
        let omega = r.lipm().omega();
        let end = r.plan().duration();
        let last = r.at(end);
        assert!((last.xi - last.zmp).norm() < 1e-12 && last.xi_rate.norm() < 1e-12);
        // ξ̇ = ω (ξ − p) everywhere; ξ continuous across phases (finite differences).
        let h = 1e-6;
        let mut t = 0.0;
        while t < end {
            let s = r.at(t);
            let lhs = s.xi_rate;
            assert!((lhs - (s.xi - s.zmp) * omega).norm() < 1e-9, "t = {t}");
            let (before, after) = (r.at(t - h), r.at(t + h));
            assert!((after.xi - before.xi).norm() < 2e-6, "t = {t}");
            t += 0.013;
        }
        // Standing still at the start: ξ between the feet where the ZMP waits.
        assert!((r.start() - Point2::new(0.0, 0.0)).norm() < 1e-3, "{}", r.start());
    }

    #[test]
    fn following_the_reference_walks_the_pendulum_along_the_plan() {
        let r = reference();
        let lipm = *r.lipm();
        let dt = 0.005;
        let feedback = DcmFeedback::new(&lipm, 3.0, dt).unwrap();
        let mut s = State2 { x: r.start(), v: Vector2::zeros() };
        let mut worst = 0.0f64;
        for k in 0..(r.plan().duration() / dt) as usize {
            let t = k as f64 * dt;
            let xi = lipm.capture_point(&s).unwrap();
            worst = worst.max((xi - r.at(t).xi).norm());
            let support = r.plan().support_at(t).unwrap();
            let (p, _) = feedback.zmp(&xi, &r.at(t), &r.at(t + dt), &support).unwrap();
            s = lipm.after2(s, &p, dt).unwrap();
        }
        // Sampled exactly: the DCM stays on its reference to rounding.
        assert!(worst < 1e-9, "{worst}");
        let end = r.plan().end();
        let middle = Point2::from((end[0].centre.coords + end[1].centre.coords) / 2.0);
        assert!((s.x - middle).norm() < 1e-3 && s.v.norm() < 1e-3, "{s:?}");
    }
}
