//! The potential of lecture 12: the goal's attraction and the obstacles' repulsion, their sum
//! and its negative gradient, the force the robot follows.

use super::distance::ObstacleDistance;
use crate::error::{Error, Result, check_finite};

/// The gains of a potential field (the notes' symbols), in the C-space's units (a length unit
/// `L`: m for positions, rad for angles) and an arbitrary potential unit `P`:
///
/// - attraction `U_goal(x) = ½ κ_ρ |x − x_goal|²`, `F_goal(x) = −κ_ρ (x − x_goal)`;
///   with [`conic_beyond`](Self::conic_beyond) `= Some(d*)`, beyond `d*` from the goal the
///   conic `U_goal = κ_ρ d* |x − x_goal| − ½ κ_ρ d*²`, `F_goal = −κ_ρ d* (x − x_goal) /
///   |x − x_goal|` (a force of constant size `κ_ρ d*`, so a far goal does not swamp the
///   obstacles; value and gradient are continuous at `d*`);
/// - repulsion of each obstacle `U(x) = ½ η (1/ρ(x) − 1/ρ0)²` if `ρ(x) ≤ ρ0`, else 0, and
///   `F(x) = η (1/ρ(x) − 1/ρ0) (1/ρ(x)²) dρ/dx` if `ρ(x) ≤ ρ0`, else 0 — which is `−∇U`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PotentialField {
    /// `κ_ρ` (P / L²), > 0.
    pub attraction: f64,
    /// `η` (P · L²), ≥ 0.
    pub repulsion: f64,
    /// `ρ0`, the distance within which an obstacle repels (L), > 0.
    pub influence: f64,
    /// `d*` (L, > 0): the attraction is conic beyond this distance from the goal; `None` (the
    /// notes' field): quadratic everywhere.
    pub conic_beyond: Option<f64>,
}

impl PotentialField {
    /// The notes' field with gains `κ_ρ = attraction`, `η = repulsion` and influence distance
    /// `ρ0 = influence` (units in [`PotentialField`]).
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn new(attraction: f64, repulsion: f64, influence: f64) -> Result<Self> {
        let field = PotentialField { attraction, repulsion, influence, conic_beyond: None };
        field.validate()?;
        Ok(field)
    }

    /// This field with a conic attraction beyond `d*` = `radius` (L) from the goal.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn with_conic(self, radius: f64) -> Result<Self> {
        let field = PotentialField { conic_beyond: Some(radius), ..self };
        field.validate()?;
        Ok(field)
    }

    /// Checks the gains.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a NaN or infinite gain, [`Error::Invalid`] for `κ_ρ ≤ 0`,
    /// `η < 0`, `ρ0 ≤ 0` or `d* ≤ 0`.
    pub fn validate(&self) -> Result<()> {
        let gains = [
            ("attraction", self.attraction, 0.0, false),
            ("repulsion", self.repulsion, 0.0, true),
            ("influence", self.influence, 0.0, false),
        ];
        let conic = self.conic_beyond.map(|d| ("conic_beyond", d, 0.0, false));
        for (what, value, floor, zero_ok) in gains.into_iter().chain(conic) {
            if !value.is_finite() {
                return Err(Error::NotFinite { what: format!("potential field {what}"), value });
            }
            if value < floor || (value == floor && !zero_ok) {
                let bound = if zero_ok { "≥ 0" } else { "> 0" };
                return Err(Error::Invalid {
                    what: format!("potential field {what}"),
                    reason: format!("must be {bound}, got {value}"),
                });
            }
        }
        Ok(())
    }

    /// The attractive potential at `x` (P) with its force written to `force` (P / L; all
    /// slices of one length, unchecked: extra entries are ignored).
    pub fn attractive(&self, x: &[f64], goal: &[f64], force: &mut [f64]) -> f64 {
        let k = self.attraction;
        let d2: f64 = x.iter().zip(goal).map(|(a, b)| (a - b) * (a - b)).sum();
        let d = d2.sqrt();
        match self.conic_beyond {
            Some(r) if d > r => {
                let s = k * r / d;
                for ((f, a), b) in force.iter_mut().zip(x).zip(goal) {
                    *f = -s * (a - b);
                }
                k * r * d - 0.5 * k * r * r
            }
            _ => {
                for ((f, a), b) in force.iter_mut().zip(x).zip(goal) {
                    *f = -k * (a - b);
                }
                0.5 * k * d2
            }
        }
    }

    /// One obstacle's repulsive term at distance `rho` (L, > 0): `(U, m)` with `U` the
    /// potential (P) and `m = η (1/ρ − 1/ρ0) / ρ²` (P / L) the size of the force along
    /// `dρ/dx`; `(0, 0)` beyond `ρ0`. At `ρ = 0` both are infinite.
    pub fn repulsive(&self, rho: f64) -> (f64, f64) {
        if rho > self.influence {
            return (0.0, 0.0);
        }
        let excess = 1.0 / rho - 1.0 / self.influence;
        (0.5 * self.repulsion * excess * excess, self.repulsion * excess / (rho * rho))
    }

    /// The total potential at `x` (P) — the attraction of `goal` plus the repulsion of every
    /// obstacle of `world` — with the force `F = −∇U` (P / L) written to `force`; `gradient`
    /// is scratch. All four slices have the world's dimension.
    ///
    /// # Errors
    /// [`Error::Dimension`] for slices of different lengths, [`Error::NotFinite`] for a
    /// non-finite `x` or `goal`, [`Error::Invalid`] when `x` touches or is inside an obstacle
    /// (`ρ = 0`, where the potential is infinite) or is so near one that it overflows.
    pub fn evaluate<W: ObstacleDistance + ?Sized>(
        &self,
        world: &W,
        goal: &[f64],
        x: &[f64],
        force: &mut [f64],
        gradient: &mut [f64],
    ) -> Result<f64> {
        for (what, len) in
            [("goal", goal.len()), ("force", force.len()), ("gradient", gradient.len())]
        {
            if len != x.len() {
                return Err(Error::Dimension { what: what.into(), expected: x.len(), found: len });
            }
        }
        check_finite("x", x)?;
        check_finite("goal", goal)?;
        let mut u = self.attractive(x, goal, force);
        let mut nearest = (f64::INFINITY, 0usize);
        for k in 0..world.obstacle_count() {
            let rho = world.obstacle_distance(k, x, gradient);
            if rho < nearest.0 {
                nearest = (rho, k);
            }
            if rho > self.influence {
                continue;
            }
            let (uk, m) = self.repulsive(rho);
            u += uk;
            for (f, g) in force.iter_mut().zip(gradient.iter()) {
                *f += m * g;
            }
        }
        if !(u.is_finite() && force.iter().all(|f| f.is_finite())) {
            let (rho, k) = nearest;
            let name = world.obstacle_name(k);
            return Err(Error::Invalid {
                what: format!("state {x:?}"),
                reason: if rho == 0.0 {
                    format!("touches obstacle {name} (ρ = 0): the repulsive potential is infinite")
                } else {
                    format!("is {rho:e} from obstacle {name}: the repulsive potential overflows")
                },
            });
        }
        Ok(u)
    }

    /// The total potential at `x` (P); see [`evaluate`](Self::evaluate).
    ///
    /// # Errors
    /// As [`evaluate`](Self::evaluate).
    pub fn potential<W: ObstacleDistance + ?Sized>(
        &self,
        world: &W,
        goal: &[f64],
        x: &[f64],
    ) -> Result<f64> {
        let mut scratch = vec![0.0; 2 * x.len()];
        let (force, gradient) = scratch.split_at_mut(x.len());
        self.evaluate(world, goal, x, force, gradient)
    }

    /// The force at `x`, `F = −∇U` (P / L, len `x.len()`); see [`evaluate`](Self::evaluate).
    ///
    /// # Errors
    /// As [`evaluate`](Self::evaluate).
    pub fn force<W: ObstacleDistance + ?Sized>(
        &self,
        world: &W,
        goal: &[f64],
        x: &[f64],
    ) -> Result<Vec<f64>> {
        let (mut force, mut gradient) = (vec![0.0; x.len()], vec![0.0; x.len()]);
        self.evaluate(world, goal, x, &mut force, &mut gradient)?;
        Ok(force)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::ConvexPolygon;
    use crate::potential::BoundedWorld;
    use crate::space::{AxisBox, BoxWorld};
    use crate::visibility::PolygonWorld;
    use linkwork_geometry::nalgebra::Point2;
    use linkwork_geometry::random::Rng;

    fn unit_box() -> BoxWorld {
        let b = AxisBox::new("b", vec![0.0, 0.0], vec![1.0, 1.0]).unwrap();
        BoxWorld::new(2).with_obstacle("unit", b).unwrap()
    }

    #[test]
    fn the_notes_formulas_at_hand_computed_points() {
        // κ = 0.5, η = 2, ρ0 = 1; the unit square; goal (3, 0.5).
        let field = PotentialField::new(0.5, 2.0, 1.0).unwrap();
        let world = unit_box();
        let goal = [3.0, 0.5];
        // x = (1.5, 0.5): ρ = 0.5, dρ/dx = (1, 0); U_rep = ½·2·(2 − 1)² = 1,
        // F_rep = 2·(2 − 1)·(1/0.25)·(1, 0) = (8, 0); U_goal = ½·0.5·1.5² = 0.5625,
        // F_goal = −0.5·(1.5 − 3, 0) = (0.75, 0).
        let x = [1.5, 0.5];
        assert_eq!(field.potential(&world, &goal, &x).unwrap(), 1.5625);
        assert_eq!(field.force(&world, &goal, &x).unwrap(), vec![8.75, 0.0]);
        // x = (1.3, 1.4): the corner (1, 1) is nearest, ρ = 0.5, dρ/dx = (0.6, 0.8); U_rep = 1,
        // F_rep = 8·(0.6, 0.8) = (4.8, 6.4); U_goal = ¼·(1.7² + 0.9²) = 0.925,
        // F_goal = (0.85, −0.45).
        let x = [1.3, 1.4];
        let u = field.potential(&world, &goal, &x).unwrap();
        assert!((u - 1.925).abs() < 1e-14, "{u}");
        let f = field.force(&world, &goal, &x).unwrap();
        assert!((f[0] - 5.65).abs() < 1e-13 && (f[1] - 5.95).abs() < 1e-13, "{f:?}");
        // Beyond ρ0 only the goal pulls: x = (2.5, 0.5), ρ = 1.5.
        assert_eq!(field.potential(&world, &goal, &[2.5, 0.5]).unwrap(), 0.0625);
        assert_eq!(field.force(&world, &goal, &[2.5, 0.5]).unwrap(), vec![0.25, 0.0]);
        // At ρ = ρ0 exactly the repulsion is zero (and so is its force).
        assert_eq!(field.repulsive(1.0), (0.0, 0.0));
        assert_eq!(field.repulsive(0.25), (0.5 * 2.0 * 9.0, 2.0 * 3.0 * 16.0));
        // The conic variant, d* = 1: at distance 2 from the goal, U = κ d* |x − g| − ½ κ d*²
        // = 0.5·2 − 0.25 = 0.75 and F has size κ d* = 0.5, toward the goal.
        let conic = field.with_conic(1.0).unwrap();
        let mut f = [0.0; 2];
        assert_eq!(conic.attractive(&[3.0, 2.5], &goal, &mut f), 0.75);
        assert_eq!(f, [0.0, -0.5]);
        // Inside d* it is the notes' quadratic.
        assert_eq!(conic.attractive(&[3.0, 1.0], &goal, &mut f), 0.0625);
        assert_eq!(f, [0.0, -0.25]);
    }

    /// `(U(x + h e_i) − U(x − h e_i)) / 2h` against `−F_i`, relative 1e-6 of `|F|`.
    fn check_gradient<W: ObstacleDistance>(
        field: &PotentialField,
        world: &W,
        goal: &[f64],
        x: &[f64],
    ) {
        let f = field.force(world, goal, x).unwrap();
        let norm = f.iter().map(|v| v * v).sum::<f64>().sqrt();
        let h = 1e-6;
        for i in 0..x.len() {
            let (mut a, mut b) = (x.to_vec(), x.to_vec());
            a[i] += h;
            b[i] -= h;
            let ua = field.potential(world, goal, &a).unwrap();
            let ub = field.potential(world, goal, &b).unwrap();
            let fd = -(ua - ub) / (2.0 * h);
            assert!(
                (fd - f[i]).abs() <= 1e-6 * norm.max(1.0),
                "x {x:?} axis {i}: {fd} vs {}",
                f[i]
            );
        }
    }

    #[test]
    fn the_force_is_minus_the_gradient_of_the_potential() {
        let mut rng = Rng::seed_from_u64(11);
        // Boxes in 2-D and 3-D with the walls of the bounds, and polygons; the notes' quadratic
        // and the conic attraction.
        let b = |lo: Vec<f64>, hi: Vec<f64>| AxisBox::new("o", lo, hi).unwrap();
        let boxes2 = BoxWorld::new(2)
            .with_obstacle("a", b(vec![2.0, 2.0], vec![4.0, 3.0]))
            .unwrap()
            .with_obstacle("b", b(vec![6.0, 5.0], vec![7.0, 8.0]))
            .unwrap();
        let bounds2 = b(vec![0.0, 0.0], vec![10.0, 10.0]);
        let boxes3 = BoxWorld::new(3)
            .with_obstacle("a", b(vec![1.0, 1.0, 1.0], vec![2.0, 3.0, 2.0]))
            .unwrap()
            .with_obstacle("b", b(vec![3.0, 0.5, 2.5], vec![4.0, 1.5, 3.5]))
            .unwrap();
        let bounds3 = b(vec![0.0; 3], vec![5.0; 3]);
        let p = |xy: &[(f64, f64)]| {
            ConvexPolygon::hull(&xy.iter().map(|&(x, y)| Point2::new(x, y)).collect::<Vec<_>>())
                .unwrap()
        };
        let polygons = PolygonWorld::new()
            .with_obstacle("tri", p(&[(2.0, 2.0), (5.0, 3.0), (3.0, 6.0)]))
            .unwrap()
            .with_obstacle("quad", p(&[(6.0, 1.0), (8.0, 1.5), (8.5, 4.0), (6.5, 3.0)]))
            .unwrap();
        let field = PotentialField::new(0.7, 1.3, 1.5).unwrap();
        let conic = field.with_conic(2.0).unwrap();
        let mut checked = [0usize; 3];
        while checked.iter().sum::<usize>() < 900 {
            let which = rng.next_u64() % 3;
            let f = if rng.uniform() < 0.5 { &field } else { &conic };
            // Points at least 0.05 from every obstacle (the field is smooth there, up to ρ0
            // where it is C¹).
            let far = |w: &dyn ObstacleDistance, x: &[f64]| {
                let mut g = vec![0.0; x.len()];
                (0..w.obstacle_count()).all(|k| w.obstacle_distance(k, x, &mut g) > 0.05)
            };
            match which {
                0 => {
                    let w = BoundedWorld { world: &boxes2, walls: Some(&bounds2) };
                    let x: Vec<f64> = (0..2).map(|_| rng.uniform_range(0.0, 10.0)).collect();
                    let g: Vec<f64> = (0..2).map(|_| rng.uniform_range(0.0, 10.0)).collect();
                    if far(&w, &x) {
                        check_gradient(f, &w, &g, &x);
                        checked[0] += 1;
                    }
                }
                1 => {
                    let w = BoundedWorld { world: &boxes3, walls: Some(&bounds3) };
                    let x: Vec<f64> = (0..3).map(|_| rng.uniform_range(0.0, 5.0)).collect();
                    let g: Vec<f64> = (0..3).map(|_| rng.uniform_range(0.0, 5.0)).collect();
                    if far(&w, &x) {
                        check_gradient(f, &w, &g, &x);
                        checked[1] += 1;
                    }
                }
                _ => {
                    let x: Vec<f64> = (0..2).map(|_| rng.uniform_range(0.0, 10.0)).collect();
                    let g: Vec<f64> = (0..2).map(|_| rng.uniform_range(0.0, 10.0)).collect();
                    if far(&polygons, &x) {
                        check_gradient(f, &polygons, &g, &x);
                        checked[2] += 1;
                    }
                }
            }
        }
        assert!(checked.iter().all(|&c| c > 200), "{checked:?}");
    }

    #[test]
    fn bad_gains_and_states_are_typed_errors() {
        let err = |r: Result<PotentialField>| r.unwrap_err().to_string();
        assert_eq!(
            err(PotentialField::new(1.0, 1.0, 0.0)),
            "invalid potential field influence: must be > 0, got 0"
        );
        assert!(err(PotentialField::new(1.0, 1.0, -2.0)).contains("influence: must be > 0"));
        assert_eq!(
            err(PotentialField::new(f64::NAN, 1.0, 1.0)),
            "potential field attraction is not finite: NaN"
        );
        assert!(
            err(PotentialField::new(1.0, f64::INFINITY, 1.0))
                .contains("potential field repulsion is not finite")
        );
        assert!(
            err(PotentialField::new(1.0, -1.0, 1.0)).contains("repulsion: must be ≥ 0, got -1")
        );
        assert!(err(PotentialField::new(0.0, 1.0, 1.0)).contains("attraction: must be > 0"));
        let field = PotentialField::new(1.0, 1.0, 1.0).unwrap();
        assert!(err(field.with_conic(0.0)).contains("conic_beyond: must be > 0"));
        assert!(PotentialField::new(1.0, 0.0, 1.0).is_ok());
        let world = unit_box();
        let on = field.potential(&world, &[3.0, 3.0], &[1.0, 0.5]).unwrap_err().to_string();
        assert!(on.contains("touches obstacle \"unit\" (ρ = 0)"), "{on}");
        let corner = AxisBox::new("c", vec![-1.0, -1.0], vec![0.0, 0.0]).unwrap();
        let world = BoxWorld::new(2).with_obstacle("corner", corner).unwrap();
        let near = field.potential(&world, &[3.0, 3.0], &[1e-160, -0.5]).unwrap_err();
        assert!(near.to_string().contains("overflows"), "{near}");
        assert!(
            field
                .potential(&world, &[3.0], &[2.0, 0.5])
                .unwrap_err()
                .to_string()
                .contains("goal has 1")
        );
        assert!(field.force(&world, &[3.0, 3.0], &[f64::NAN, 0.5]).is_err());
    }
}
