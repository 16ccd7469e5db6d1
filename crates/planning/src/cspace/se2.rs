//! Rotation slices (lecture 11, "C-obstacles for 2-D translation and 1-D rotation"): a convex
//! polygon robot that translates and rotates in the plane, its configuration `(x, y, θ)` the
//! position of its reference point (the origin of its frame) and its angle. For each of K
//! angles `θₖ = 2πk/K` the slice of the C-obstacle of every obstacle O,
//! `CO(θₖ) = O ⊕ (−R(θₖ)·robot)` ([`ConvexPolygon::c_obstacle`] of the rotated robot).
//!
//! Three tests of a configuration, from exact to conservative:
//! - [`Se2Slices::collides`]: exact at the configuration's own θ — the C-obstacle is formed at
//!   that angle, not taken from the nearest slice.
//! - [`Se2Slices::slice_collides`]: the stored slice k, exact only at `θ = θₖ`; between two
//!   slices the robot's true C-obstacle differs from it (by up to the robot's radius times the
//!   angle off), so a point can be free in the slice and collide at the actual angle.
//! - [`Se2Slices::interval_collides`]: conservative over the whole interval `[θₖ, θₖ₊₁]`: the
//!   C-obstacle of the robot's swept area, bounded by the convex hull of the robot at both ends
//!   grown by the sagitta `r·(1 − cos(Δθ/2))` of its farthest point's arc (r: the largest
//!   distance of a robot vertex from the reference point, Δθ = 2π/K; for K ≤ 2 the disc of
//!   radius r). A point it calls free is free at every angle of the interval — what a planner
//!   that moves across slices needs.

use linkwork_geometry::nalgebra::Point2;

use crate::error::{Error, Result, check_finite};
use crate::polygon::ConvexPolygon;
use crate::space::StateValidity;
use crate::visibility::PolygonWorld;

/// The most slices.
const MAX_SLICES: usize = 1 << 16;

/// Sides of the polygon circumscribing the sagitta's disc.
const DISC_SIDES: usize = 16;

/// The C-obstacle slices of a convex polygon robot among a polygon world's obstacles.
#[derive(Debug, Clone)]
pub struct Se2Slices {
    robot: ConvexPolygon,
    names: Vec<String>,
    obstacles: Vec<ConvexPolygon>,
    angles: Vec<f64>,
    /// `slices[k][o]`: obstacle o's C-obstacle at θₖ.
    slices: Vec<Vec<ConvexPolygon>>,
    /// `intervals[k][o]`: obstacle o's conservative C-obstacle over `[θₖ, θₖ₊₁]`.
    intervals: Vec<Vec<ConvexPolygon>>,
}

/// Whether `p` is strictly inside the convex polygon (beyond 1e-12 of its scale from every
/// edge): the reference point inside a C-obstacle's interior, a collision of interiors.
fn strictly_inside(polygon: &ConvexPolygon, p: &Point2<f64>) -> bool {
    let v = polygon.vertices();
    if v.len() < 3 {
        return false;
    }
    let scale = v.iter().chain([p]).map(|x| x.coords.amax()).fold(1.0, f64::max);
    let tol = 1e-12 * scale * scale;
    (0..v.len()).all(|i| (v[(i + 1) % v.len()] - v[i]).perp(&(p - v[i])) > tol)
}

impl Se2Slices {
    /// The `count` slices (K ≥ 1, at most 65 536) of `robot` (in its own frame, its reference
    /// point at the origin, m) among `world`'s obstacles.
    ///
    /// # Errors
    /// [`Error::Invalid`] for `count` 0 or above the limit.
    pub fn new(world: &PolygonWorld, robot: &ConvexPolygon, count: usize) -> Result<Self> {
        if count == 0 || count > MAX_SLICES {
            return Err(Error::Invalid {
                what: "rotation slices".into(),
                reason: format!("count must be 1 to {MAX_SLICES}, got {count}"),
            });
        }
        let step = core::f64::consts::TAU / count as f64;
        let angles: Vec<f64> = (0..count).map(|k| k as f64 * step).collect();
        let obstacles: Vec<ConvexPolygon> =
            world.obstacles().iter().map(|(_, o)| o.clone()).collect();
        let radius = robot.vertices().iter().map(|v| v.coords.norm()).fold(0.0, f64::max);
        let sagitta = radius * (1.0 - (0.5 * step).cos());
        let mut slices = Vec::with_capacity(count);
        let mut intervals = Vec::with_capacity(count);
        for &theta in &angles {
            let turned = robot.rotated(theta);
            slices.push(obstacles.iter().map(|o| o.c_obstacle(&turned)).collect());
            let swept = if count <= 2 {
                ConvexPolygon::hull(&[Point2::origin()])?.dilated(radius, DISC_SIDES)?
            } else {
                let mut ends = turned.vertices().to_vec();
                ends.extend_from_slice(robot.rotated(theta + step).vertices());
                ConvexPolygon::hull(&ends)?.dilated(sagitta, DISC_SIDES)?
            };
            intervals.push(obstacles.iter().map(|o| o.c_obstacle(&swept)).collect());
        }
        Ok(Se2Slices {
            robot: robot.clone(),
            names: world.obstacles().iter().map(|(n, _)| n.clone()).collect(),
            obstacles,
            angles,
            slices,
            intervals,
        })
    }

    /// The robot (its own frame).
    pub fn robot(&self) -> &ConvexPolygon {
        &self.robot
    }

    /// The obstacles' names, in the world's order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The slice angles `θₖ = 2πk/K` (rad), k = 0 … K − 1.
    pub fn angles(&self) -> &[f64] {
        &self.angles
    }

    /// The number of slices K.
    pub fn len(&self) -> usize {
        self.angles.len()
    }

    /// Whether there are no slices (never).
    pub fn is_empty(&self) -> bool {
        self.angles.is_empty()
    }

    /// Slice `k`: every obstacle's C-obstacle at `θₖ` (m), in the world's order.
    pub fn slice(&self, k: usize) -> Option<&[ConvexPolygon]> {
        self.slices.get(k).map(Vec::as_slice)
    }

    /// Interval `k`'s conservative C-obstacles over `[θₖ, θₖ₊₁]` (m), in the world's order.
    pub fn interval_obstacles(&self, k: usize) -> Option<&[ConvexPolygon]> {
        self.intervals.get(k).map(Vec::as_slice)
    }

    /// The interval `k` with `θ` (rad, any value: taken modulo 2π) in `[θₖ, θₖ₊₁)`; `None` for
    /// a θ that is not finite.
    pub fn interval_of(&self, theta: f64) -> Option<usize> {
        if !theta.is_finite() {
            return None;
        }
        let step = core::f64::consts::TAU / self.len() as f64;
        let k = (theta.rem_euclid(core::f64::consts::TAU) / step).floor() as usize;
        Some(k.min(self.len() - 1))
    }

    /// Obstacle `obstacle`'s C-obstacle at the angle `theta` (rad) itself.
    pub fn c_obstacle(&self, obstacle: usize, theta: f64) -> Option<ConvexPolygon> {
        self.obstacles.get(obstacle).map(|o| o.c_obstacle(&self.robot.rotated(theta)))
    }

    /// The exact test at `(x, y, θ)` (m, m, rad): the first obstacle whose interior the robot
    /// meets, found as the reference point strictly inside that obstacle's C-obstacle formed at
    /// θ itself (touching is free); `None` when free. It forms the robot's rotation and a
    /// Minkowski difference per obstacle (a few small allocations), so it is the reference test,
    /// not a hot-loop one; the stored slices answer at their own angles without that.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a coordinate that is not finite.
    pub fn collides(&self, x: f64, y: f64, theta: f64) -> Result<Option<usize>> {
        check_finite("(x, y, θ)", &[x, y, theta])?;
        let turned = self.robot.rotated(theta);
        let p = Point2::new(x, y);
        Ok(self.obstacles.iter().position(|o| strictly_inside(&o.c_obstacle(&turned), &p)))
    }

    /// The test at `(x, y)` (m) in slice `k` (the robot at `θₖ`): the first obstacle whose
    /// slice holds the point in its interior. Exact only at `θₖ`; `None` for free or a `k` out
    /// of range.
    pub fn slice_collides(&self, k: usize, x: f64, y: f64) -> Option<usize> {
        let p = Point2::new(x, y);
        self.slices.get(k)?.iter().position(|c| strictly_inside(c, &p))
    }

    /// The conservative test at `(x, y)` (m) over the interval `[θₖ, θₖ₊₁]`: the first obstacle
    /// whose interval C-obstacle holds the point (boundary included). `None` means free at every
    /// angle of the interval; `Some` may be a false alarm. `Some(usize::MAX)` for a `k` out of
    /// range (nothing is claimed free there).
    pub fn interval_collides(&self, k: usize, x: f64, y: f64) -> Option<usize> {
        let p = Point2::new(x, y);
        match self.intervals.get(k) {
            Some(cs) => cs.iter().position(|c| c.contains(&p)),
            None => Some(usize::MAX),
        }
    }
}

impl StateValidity for Se2Slices {
    /// `q = [x, y, θ]` (m, m, rad), the exact test.
    fn is_valid(&self, q: &[f64]) -> bool {
        matches!(q, [x, y, t] if matches!(self.collides(*x, *y, *t), Ok(None)))
    }

    fn why_invalid(&self, q: &[f64]) -> String {
        match q {
            [x, y, t] => match self.collides(*x, *y, *t) {
                Ok(Some(o)) => format!(
                    "the robot meets obstacle \"{}\"",
                    self.names.get(o).map_or("?", String::as_str)
                ),
                Ok(None) => "valid".into(),
                Err(e) => e.to_string(),
            },
            _ => format!("an SE(2) state has 3 coordinates (x, y, θ), not {}", q.len()),
        }
    }
}

#[cfg(test)]
mod tests;
