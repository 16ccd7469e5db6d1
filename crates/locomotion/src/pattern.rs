//! A walking pattern (lecture 8, "Walking Pattern"): a footstep plan, the cart-table's centre of
//! mass that Kajita's preview control makes follow its ZMP reference, and per sample the
//! whole-body targets — the centre of mass at the table's height, the soles on their paths, the
//! torso upright heading between the feet — that make a robot walk it.

use linkwork_geometry::Pose;
use linkwork_geometry::nalgebra::{Point2, Rotation3, Vector3};

use crate::error::{Error, Result};
use crate::footsteps::FootstepPlan;
use crate::preview::{CartTableState, PreviewController, PreviewGains, PreviewParams};
use crate::wbik::WholeBodyTargets;

/// The pattern of one walk, sampled at the preview controller's period.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkingPattern {
    plan: FootstepPlan,
    params: PreviewParams,
    zmp: Vec<Point2<f64>>,
    cart: Vec<CartTableState>,
}

impl WalkingPattern {
    /// Runs the preview controller of `params` over `plan`'s ZMP reference, from the cart at
    /// rest over its start: `cart(k)` is the cart-table at `k · dt`.
    ///
    /// # Errors
    /// As [`PreviewGains::new`] and [`FootstepPlan::sample_zmp`].
    pub fn new(plan: FootstepPlan, params: PreviewParams) -> Result<Self> {
        let zmp = plan.sample_zmp(params.dt)?;
        let gains = PreviewGains::new(params)?;
        let Some(first) = zmp.first() else {
            return Err(Error::Invalid { what: "plan".into(), reason: "no sample".into() });
        };
        let mut controller = PreviewController::new(gains, *first)?;
        let mut cart = Vec::with_capacity(zmp.len());
        cart.push(controller.state());
        for k in 0..zmp.len() - 1 {
            cart.push(controller.step(&zmp[k..])?);
        }
        Ok(WalkingPattern { plan, params, zmp, cart })
    }

    /// Kajita's second preview stage (the "dynamics filter"): the cart-table ignores how the
    /// legs' own masses move, so the multibody ZMP `p_mb` of the motion the pattern makes
    /// misses the reference. The error `p_mb − p_ref` is the reference of a second preview
    /// controller started at rest at 0, and its cart's motion is subtracted from the centre of
    /// mass. `zmp` gives the multibody ZMP of the current pattern at every sample (len
    /// [`len`](Self::len)), e.g. from [`play_back`](crate::play_back).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a `zmp` of the wrong length; as [`PreviewController::step`].
    pub fn corrected(&self, zmp: &[Point2<f64>]) -> Result<WalkingPattern> {
        if zmp.len() != self.zmp.len() {
            return Err(Error::Invalid {
                what: "zmp".into(),
                reason: format!("{} samples for a pattern of {}", zmp.len(), self.zmp.len()),
            });
        }
        let error: Vec<Point2<f64>> =
            zmp.iter().zip(&self.zmp).map(|(m, r)| Point2::from(m - r)).collect();
        let gains = PreviewGains::new(self.params)?;
        let mut second = PreviewController::new(gains, Point2::origin())?;
        let mut cart = self.cart.clone();
        for k in 1..cart.len() {
            let d = second.step(&error[k - 1..])?;
            let c = &mut cart[k];
            c.com -= d.com.coords;
            c.com_velocity -= d.com_velocity;
            c.com_acceleration -= d.com_acceleration;
            c.zmp -= d.zmp.coords;
        }
        Ok(WalkingPattern {
            plan: self.plan.clone(),
            params: self.params,
            zmp: self.zmp.clone(),
            cart,
        })
    }

    /// The footstep plan.
    pub fn plan(&self) -> &FootstepPlan {
        &self.plan
    }

    /// The preview controller's parameters (its period is the pattern's).
    pub fn params(&self) -> &PreviewParams {
        &self.params
    }

    /// The sampling period, s.
    pub fn dt(&self) -> f64 {
        self.params.dt
    }

    /// The number of samples (the last at the plan's end).
    pub fn len(&self) -> usize {
        self.zmp.len()
    }

    /// Whether the pattern has no sample (never, for a pattern built by [`new`](Self::new)).
    pub fn is_empty(&self) -> bool {
        self.zmp.is_empty()
    }

    /// The time of sample `k`, s.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.params.dt
    }

    /// The ZMP reference at sample `k` (m; clamped to the last sample).
    pub fn zmp_reference(&self, k: usize) -> Point2<f64> {
        self.zmp[k.min(self.zmp.len() - 1)]
    }

    /// The cart-table at sample `k` (clamped to the last sample).
    pub fn cart(&self, k: usize) -> &CartTableState {
        &self.cart[k.min(self.cart.len() - 1)]
    }

    /// The whole-body targets at sample `k` (clamped to the last): the cart's centre of mass at
    /// the table's height `z_c`, each sole where the plan has it (on the ground or on its swing
    /// path, heading with its yaw), and the torso upright with the soles' mean heading.
    /// Allocates nothing.
    pub fn targets(&self, k: usize) -> WholeBodyTargets {
        let t = self.time(k.min(self.zmp.len() - 1));
        let feet = self.plan.feet_at(t);
        let pose = |i: usize| {
            let f = &feet[i];
            Pose::new(
                Rotation3::from_axis_angle(&Vector3::z_axis(), f.yaw),
                Vector3::new(f.position[0], f.position[1], f.position[2]),
            )
        };
        let (l, r) = (feet[0].yaw, feet[1].yaw);
        let heading = l + 0.5 * (r - l + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU)
            - 0.5 * core::f64::consts::PI;
        let c = self.cart(k).com;
        WholeBodyTargets {
            com: Vector3::new(c.x, c.y, self.params.z_c),
            feet: [pose(0), pose(1)],
            torso: Rotation3::from_axis_angle(&Vector3::z_axis(), heading),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::footsteps::GaitParams;

    #[test]
    fn targets_follow_the_cart_and_the_plan() {
        let plan = FootstepPlan::curved(3, 0.1, 0.2, GaitParams::default()).unwrap();
        let pattern = WalkingPattern::new(plan, PreviewParams::default()).unwrap();
        assert_eq!(pattern.len(), (pattern.plan().duration() / 0.005).floor() as usize + 1);
        let k = pattern.len() / 2;
        let t = pattern.targets(k);
        assert!((t.com.xy() - pattern.cart(k).com.coords).norm() < 1e-15);
        assert_eq!(t.com.z, 0.814);
        let feet = pattern.plan().feet_at(pattern.time(k));
        for (target, foot) in t.feet.iter().zip(&feet) {
            assert!((target.translation.x - foot.position[0]).abs() < 1e-15);
        }
        // At the end the torso heads as both feet do.
        let end = pattern.targets(usize::MAX);
        let yaw = pattern.plan().end()[0].yaw;
        assert!((end.torso.angle() - yaw).abs() < 1e-12, "{} vs {yaw}", end.torso.angle());
    }
}
