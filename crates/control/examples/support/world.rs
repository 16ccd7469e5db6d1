//! A small 2-D world for the architecture examples: a square room with round obstacles, a
//! unicycle robot, and range sensors by ray casting. Shared by the examples through `#[path]`.
#![allow(dead_code)]

/// A disc obstacle: centre (m) and radius (m).
pub(crate) struct Disc {
    pub(crate) x: f64,
    pub(crate) y: f64,
    pub(crate) r: f64,
}

/// The room `[0, size]²` with disc obstacles.
pub(crate) struct World {
    pub(crate) size: f64,
    pub(crate) discs: Vec<Disc>,
}

/// A unicycle: position (m), heading (rad, from +x, counter-clockwise), radius (m).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Robot {
    pub(crate) x: f64,
    pub(crate) y: f64,
    pub(crate) heading: f64,
    pub(crate) radius: f64,
}

impl World {
    /// The distance (m) from `(x, y)` along direction `angle` to the first wall or disc, at most
    /// `range`.
    pub(crate) fn ray(&self, x: f64, y: f64, angle: f64, range: f64) -> f64 {
        let (dx, dy) = (angle.cos(), angle.sin());
        let mut best = range;
        // Walls.
        for (p, d, lo, hi) in [(x, dx, 0.0, self.size), (y, dy, 0.0, self.size)] {
            if d > 1e-12 {
                best = best.min((hi - p) / d);
            } else if d < -1e-12 {
                best = best.min((lo - p) / d);
            }
        }
        // Discs: |o + t d − c|² = r².
        for c in &self.discs {
            let (ox, oy) = (x - c.x, y - c.y);
            let b = ox * dx + oy * dy;
            let q = ox * ox + oy * oy - c.r * c.r;
            let disc = b * b - q;
            if disc >= 0.0 {
                let t = -b - disc.sqrt();
                if t >= 0.0 {
                    best = best.min(t);
                }
            }
        }
        best.max(0.0)
    }

    /// The clearance (m) between the robot's disc and the nearest wall or obstacle (negative:
    /// a collision).
    pub(crate) fn clearance(&self, robot: &Robot) -> f64 {
        let walls = [robot.x, robot.y, self.size - robot.x, self.size - robot.y];
        let mut best = walls.iter().copied().fold(f64::INFINITY, f64::min);
        for c in &self.discs {
            best = best.min(((robot.x - c.x).powi(2) + (robot.y - c.y).powi(2)).sqrt() - c.r);
        }
        best - robot.radius
    }
}

impl Robot {
    /// Moves with speed `v` (m/s) and turn rate `omega` (rad/s, counter-clockwise) for `dt` s.
    pub(crate) fn drive(&mut self, v: f64, omega: f64, dt: f64) {
        self.x += v * self.heading.cos() * dt;
        self.y += v * self.heading.sin() * dt;
        self.heading += omega * dt;
    }
}
