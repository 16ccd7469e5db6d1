//! The samplers of milestones: uniform, and the notes' obstacle-aware strategies.

use linkwork_geometry::random::Rng;

use crate::space::{Problem, StateValidity};

/// How a roadmap's milestones are drawn. `sigma` is a fraction of the bounds' diagonal (as
/// [`PlanOptions::range`](crate::PlanOptions::range)): the distances between the states of a
/// pair are Gaussian with that standard deviation, in a uniformly random direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sampler {
    /// Uniform in the bounds; a free state is a milestone.
    Uniform,
    /// Gaussian sampling (obstacle-aware): a uniform state and a partner a Gaussian distance
    /// away; when exactly one of them is free (and the partner inside the bounds), the free
    /// one is a milestone — so milestones lie within about `sigma` of an obstacle's surface.
    Gaussian {
        /// The standard deviation of the pair's distance, as a fraction of the diagonal.
        sigma: f64,
    },
    /// The bridge test: a uniform state that collides and a partner a Gaussian distance away
    /// that collides too (inside the bounds); their midpoint, when free, is a milestone — a
    /// short bridge between two obstacles spans a narrow passage.
    Bridge {
        /// The standard deviation of the bridge's length, as a fraction of the diagonal.
        sigma: f64,
    },
}

impl Sampler {
    /// Draws one candidate into `out` (`partner`: scratch; both len = the problem's
    /// dimension): whether it is a milestone, the states drawn, and the states checked.
    pub(crate) fn draw<V: StateValidity>(
        self,
        problem: &Problem<V>,
        rng: &mut Rng,
        out: &mut [f64],
        partner: &mut [f64],
    ) -> (bool, usize, u64) {
        let (lo, hi) = (problem.bounds().lo(), problem.bounds().hi());
        for (s, (l, h)) in out.iter_mut().zip(lo.iter().zip(hi)) {
            *s = rng.uniform_range(*l, *h);
        }
        let sigma = match self {
            Sampler::Uniform => return (problem.state_valid(out), 1, 1),
            Sampler::Gaussian { sigma } | Sampler::Bridge { sigma } => {
                sigma * problem.bounds().diagonal()
            }
        };
        let first_free = problem.state_valid(out);
        if matches!(self, Sampler::Bridge { .. }) && first_free {
            return (false, 1, 1);
        }
        // The partner: a random direction (a normalised Gaussian vector), a Gaussian length.
        let mut norm2 = 0.0;
        for p in partner.iter_mut() {
            *p = rng.normal();
            norm2 += *p * *p;
        }
        let length = sigma * rng.normal();
        let scale = if norm2 > 0.0 { length / norm2.sqrt() } else { 0.0 };
        for (p, x) in partner.iter_mut().zip(out.iter()) {
            *p = x + scale * *p;
        }
        if !problem.bounds().contains(partner) {
            return (false, 2, 1);
        }
        let second_free = problem.validity().is_valid(partner);
        match self {
            Sampler::Gaussian { .. } => {
                if first_free == second_free {
                    return (false, 2, 2);
                }
                if second_free {
                    out.copy_from_slice(partner);
                }
                (true, 2, 2)
            }
            _ => {
                if second_free {
                    return (false, 2, 2);
                }
                for (x, p) in out.iter_mut().zip(partner.iter()) {
                    *x = 0.5 * (*x + p);
                }
                (problem.state_valid(out), 3, 3)
            }
        }
    }
}
