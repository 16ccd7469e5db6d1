//! A planar serial chain of thick links among convex obstacles: its exact collision test, a
//! conservative test of a whole grid cell, its C-space map and planning on the map.

use linkwork_geometry::nalgebra::{Point2, Vector2};

use super::geom::{boundary_distance, meets_interior};
use super::grid::{CSpaceMap, CellTest, JointGrid};
use crate::error::{Error, Result, check_finite};
use crate::polygon::ConvexPolygon;
use crate::space::StateValidity;
use crate::visibility::PolygonWorld;

/// A planar serial chain of revolute joints: joint 1 at `base`, link `k` of length
/// `lengths[k]` (m) from joint `k` to joint `k + 1` (the last link ends at the tip). Joint
/// angles are relative (rad, counter-clockwise): link `k` points along `φₖ = q₁ + … + qₖ` from
/// the x axis. A link of `width` w > 0 is the rectangle round its segment with w/2 on every side
/// (past both joints too, so it holds the capsule of radius w/2 and the joints are covered);
/// width 0 makes the links segments. The links do not collide with each other (no
/// self-collision), only with obstacles.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarChain {
    base: Point2<f64>,
    lengths: Vec<f64>,
    width: f64,
}

/// The corners of a link: 4 (a rectangle) or 2 (a segment); `count` of `points` are used.
struct Corners {
    points: [Point2<f64>; 4],
    count: usize,
}

impl PlanarChain {
    /// The chain of `lengths` (m, joint 1's link first) with joint 1 at `base` (m) and links
    /// `width` (m) thick.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a base, length or width that is NaN or infinite;
    /// [`Error::Invalid`] for no links, a length that is not positive, a negative width, or a
    /// reach that overflows.
    pub fn new(base: Point2<f64>, lengths: Vec<f64>, width: f64) -> Result<Self> {
        check_finite("chain base", base.coords.as_slice())?;
        check_finite("link lengths", &lengths)?;
        check_finite("link width", &[width])?;
        if lengths.is_empty() {
            return Err(Error::Invalid {
                what: "planar chain".into(),
                reason: "has no links; needs at least 1".into(),
            });
        }
        if let Some(i) = lengths.iter().position(|&l| l <= 0.0) {
            return Err(Error::Invalid {
                what: format!("link lengths[{i}]"),
                reason: format!("must be positive (m), got {}", lengths[i]),
            });
        }
        if width < 0.0 {
            return Err(Error::Invalid {
                what: "link width".into(),
                reason: format!("must be ≥ 0 (m), got {width}"),
            });
        }
        let chain = PlanarChain { base, lengths, width };
        let far = chain.reach() + base.coords.amax();
        if !far.is_finite() {
            return Err(Error::Invalid {
                what: "planar chain".into(),
                reason: "its reach overflows (lengths too large)".into(),
            });
        }
        Ok(chain)
    }

    /// The number of links (= joints).
    pub fn links(&self) -> usize {
        self.lengths.len()
    }

    /// The link lengths (m).
    pub fn lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// Joint 1's position (m).
    pub fn base(&self) -> Point2<f64> {
        self.base
    }

    /// The links' width (m).
    pub fn width(&self) -> f64 {
        self.width
    }

    /// The radius (m) of a disc about the base that holds the chain in every configuration:
    /// `Σ lengths + (w/2)·√2`.
    pub fn reach(&self) -> f64 {
        self.lengths.iter().sum::<f64>() + 0.5 * self.width * core::f64::consts::SQRT_2
    }

    /// The farthest distance (m) of link `k`'s corners from its joint.
    fn corner_radius(&self, k: usize) -> f64 {
        let h = 0.5 * self.width;
        (self.lengths[k] + h).hypot(h)
    }

    /// The corners of the link of `length` from `joint` along the angle `phi` (rad).
    fn corners(&self, joint: Point2<f64>, phi: f64, length: f64) -> Corners {
        let (s, c) = phi.sin_cos();
        let u = Vector2::new(c, s);
        let tip = joint + u * length;
        let h = 0.5 * self.width;
        if h == 0.0 {
            return Corners { points: [joint, tip, tip, tip], count: 2 };
        }
        let n = Vector2::new(-s, c) * h;
        let (back, front) = (joint - u * h, tip + u * h);
        Corners { points: [back - n, front - n, front + n, back + n], count: 4 }
    }

    /// Calls `visit(k, corners, φₖ)` for each link at the configuration `q` until it returns
    /// true; whether one did.
    fn any_link(
        &self,
        q: &[f64],
        mut visit: impl FnMut(usize, &[Point2<f64>], f64) -> bool,
    ) -> bool {
        let (mut joint, mut phi) = (self.base, 0.0);
        for (k, (&angle, &length)) in q.iter().zip(&self.lengths).enumerate() {
            phi += angle;
            let c = self.corners(joint, phi, length);
            if visit(k, &c.points[..c.count], phi) {
                return true;
            }
            joint += Vector2::new(phi.cos(), phi.sin()) * length;
        }
        false
    }

    fn check_q(&self, what: &str, q: &[f64]) -> Result<()> {
        if q.len() != self.links() {
            return Err(Error::Dimension {
                what: what.into(),
                expected: self.links(),
                found: q.len(),
            });
        }
        check_finite(what, q)
    }

    /// The joint positions at `q` (rad, len [`links`](Self::links)): joint 1 (the base), …, the
    /// tip — `links + 1` points (m).
    ///
    /// # Errors
    /// [`Error::Dimension`] / [`Error::NotFinite`] for a `q` of the wrong length or not finite.
    pub fn joint_positions(&self, q: &[f64]) -> Result<Vec<Point2<f64>>> {
        self.check_q("q", q)?;
        let mut out = Vec::with_capacity(self.links() + 1);
        out.push(self.base);
        let (mut joint, mut phi) = (self.base, 0.0);
        for (&angle, &length) in q.iter().zip(&self.lengths) {
            phi += angle;
            joint += Vector2::new(phi.cos(), phi.sin()) * length;
            out.push(joint);
        }
        Ok(out)
    }

    /// The links at `q` (rad, len [`links`](Self::links)) as convex polygons (m).
    ///
    /// # Errors
    /// As [`joint_positions`](Self::joint_positions).
    pub fn link_polygons(&self, q: &[f64]) -> Result<Vec<ConvexPolygon>> {
        self.check_q("q", q)?;
        let mut out = Vec::with_capacity(self.links());
        let mut failed = None;
        self.any_link(q, |_, corners, _| match ConvexPolygon::hull(corners) {
            Ok(p) => {
                out.push(p);
                false
            }
            Err(e) => {
                failed = Some(e);
                true
            }
        });
        match failed {
            Some(e) => Err(e),
            None => Ok(out),
        }
    }
}

/// Which link meets which obstacle (indices into the chain's links and the world's obstacles).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Contact {
    /// The link (0 = joint 1's).
    pub link: usize,
    /// The obstacle, an index into [`PolygonWorld::obstacles`].
    pub obstacle: usize,
}

/// A [`PlanarChain`] among the obstacles of a [`PolygonWorld`]: a configuration collides when a
/// link meets an obstacle's interior (touching is free, as for a point in a polygon world).
#[derive(Debug, Clone)]
pub struct ChainWorld {
    chain: PlanarChain,
    world: PolygonWorld,
    /// Each obstacle's bounding circle (centre, radius grown by 1e-9 of the scale): a link
    /// whose own circle is farther away cannot meet it (a cheap test first).
    circles: Vec<(Point2<f64>, f64)>,
}

/// A circle round `points` (their mean, the largest distance to it); the radius grown by
/// `1e-9` of the coordinates' scale so rounding cannot make it miss a point.
fn bounding_circle(points: &[Point2<f64>]) -> (Point2<f64>, f64) {
    let n = points.len().max(1) as f64;
    let centre = Point2::from(points.iter().fold(Vector2::zeros(), |acc, p| acc + p.coords) / n);
    let scale = points.iter().map(|p| p.coords.amax()).fold(1.0, f64::max);
    let radius = points.iter().map(|p| (p - centre).norm()).fold(0.0, f64::max);
    (centre, radius + 1e-9 * scale)
}

/// Options of [`ChainWorld::plan_on_map`].
#[derive(Debug, Clone, PartialEq)]
pub struct MapPlanOptions {
    /// The dense re-check's step (rad): states along each segment at most this far apart in
    /// every joint are checked exactly. Default 1e-3.
    pub resolution: f64,
    /// How many cells a failed re-check may take out of the map before the planner gives up
    /// (with a [`CellTest::Centre`] map a route can pass cells free only at their centres).
    /// Default 100.
    pub max_repairs: usize,
}

impl Default for MapPlanOptions {
    fn default() -> Self {
        MapPlanOptions { resolution: 1e-3, max_repairs: 100 }
    }
}

/// A path planned on a map: never a path that failed its re-check.
#[derive(Debug, Clone, PartialEq)]
pub struct MapPlan {
    /// Whether a path was found.
    pub solved: bool,
    /// The joint path (rad, each of the chain's length): the start, the centres of the route's
    /// cells, the goal. On a wrapping axis the angles are unwrapped (continuous), so a step
    /// across the seam stays one cell long; the last state is the goal plus a whole number of
    /// turns on such an axis (exactly the goal when the route does not wind round). Every
    /// segment passed the dense re-check. Empty when not solved.
    pub path: Vec<Vec<f64>>,
    /// The route's cells (flat indices), the start's first.
    pub cells: Vec<usize>,
    /// The path's length (rad, sum of Euclidean segment lengths in joint space).
    pub length: f64,
    /// Cells expanded by the searches, all repairs included.
    pub expanded: usize,
    /// Cells found to hold a collision by the re-check and taken out before searching again.
    pub repairs: usize,
    /// Whether the path is free throughout, not only at the re-checked states: every cell of
    /// the route passes the conservative cell test, and each segment stays in its two cells.
    pub certified: bool,
    /// States checked by the dense re-check.
    pub checks: u64,
    /// Why not solved; empty when solved.
    pub reason: String,
}

impl MapPlan {
    fn unsolved(reason: String, expanded: usize, repairs: usize, checks: u64) -> Self {
        MapPlan {
            solved: false,
            path: Vec::new(),
            cells: Vec::new(),
            length: 0.0,
            expanded,
            repairs,
            certified: false,
            checks,
            reason,
        }
    }
}

/// The longest chord of the unit circle between angles at most `w` (rad) apart.
fn chord(w: f64) -> f64 {
    2.0 * (0.5 * w.min(core::f64::consts::PI)).sin()
}

impl ChainWorld {
    /// The chain among the world's obstacles.
    pub fn new(chain: PlanarChain, world: PolygonWorld) -> Self {
        let circles =
            world.obstacles().iter().map(|(_, o)| bounding_circle(o.vertices())).collect();
        ChainWorld { chain, world, circles }
    }

    /// The first obstacle that `test(obstacle vertices)` finds among those whose bounding
    /// circles come within `reach` (m) of the link's.
    fn first_near(
        &self,
        corners: &[Point2<f64>],
        reach: f64,
        test: impl Fn(&[Point2<f64>]) -> bool,
    ) -> Option<usize> {
        let (c, r) = bounding_circle(corners);
        self.world
            .obstacles()
            .iter()
            .zip(&self.circles)
            .position(|((_, o), (oc, or))| (c - oc).norm() <= r + or + reach && test(o.vertices()))
    }

    /// The chain.
    pub fn chain(&self) -> &PlanarChain {
        &self.chain
    }

    /// The obstacles.
    pub fn world(&self) -> &PolygonWorld {
        &self.world
    }

    /// The first link and obstacle that meet at `q` (no checks of `q`).
    fn contact(&self, q: &[f64]) -> Option<Contact> {
        let mut found = None;
        self.chain.any_link(q, |link, corners, _| {
            let hit = self.first_near(corners, 0.0, |o| meets_interior(corners, o));
            found = hit.map(|obstacle| Contact { link, obstacle });
            found.is_some()
        });
        found
    }

    /// The exact test at `q` (rad, len = the chain's links): the first link (from joint 1)
    /// that meets an obstacle's interior, and the first such obstacle; `None` when free.
    ///
    /// # Errors
    /// [`Error::Dimension`] / [`Error::NotFinite`] for a `q` of the wrong length or not finite.
    pub fn collision(&self, q: &[f64]) -> Result<Option<Contact>> {
        self.chain.check_q("q", q)?;
        Ok(self.contact(q))
    }

    /// The conservative test of the cell `centre ± half` (rad, both len = the chain's links):
    /// `Some` when some configuration in the cell may collide. Every point of link k moves at
    /// most `δₖ = Σ_{j<k} Lⱼ·c(Wⱼ) + rₖ·c(Wₖ)` from where it is at the centre, with
    /// `Wⱼ = half₁ + … + halfⱼ` the half-range of `φⱼ`, `rₖ` the farthest corner of link k from
    /// its joint and `c(W) = 2 sin(min(W, π)/2)` the longest chord of a turn by at most W; so
    /// the cell is occupied when a link at the centre comes within δₖ of an obstacle.
    pub fn cell_contact(&self, centre: &[f64], half: &[f64]) -> Option<Contact> {
        let (mut shift, mut range) = (0.0, 0.0);
        let mut found = None;
        self.chain.any_link(centre, |link, corners, _| {
            range += half.get(link).copied().unwrap_or(0.0);
            let delta = shift + self.chain.corner_radius(link) * chord(range);
            let scale = corners.iter().map(|p| p.coords.amax()).fold(1.0, f64::max);
            let delta = delta * (1.0 + 1e-9) + 1e-12 * scale;
            let hit = self.first_near(corners, delta, |o| {
                meets_interior(corners, o) || boundary_distance(corners, o) <= delta
            });
            shift += self.chain.lengths[link] * chord(range);
            found = hit.map(|obstacle| Contact { link, obstacle });
            found.is_some()
        });
        found
    }

    /// The first collision along the straight motion from `a` to `b` (rad) checked densely:
    /// the states `a + (i/n)(b − a)`, i = 0 … n, with n the least count that puts them at most
    /// `resolution` apart in every joint; the fraction `i/n` and the contact. A collision
    /// between two checked states can be missed (that is what [`cell_contact`] is for).
    ///
    /// [`cell_contact`]: Self::cell_contact
    ///
    /// # Errors
    /// [`Error::Dimension`] / [`Error::NotFinite`] for `a` or `b`; [`Error::Invalid`] for a
    /// resolution that is not positive and finite, or a motion of more than 2³² steps.
    pub fn motion_collision(
        &self,
        a: &[f64],
        b: &[f64],
        resolution: f64,
    ) -> Result<Option<(f64, Contact)>> {
        self.chain.check_q("a", a)?;
        self.chain.check_q("b", b)?;
        let mut checks = 0;
        let mut scratch = vec![0.0; a.len()];
        self.segment_collision(a, b, resolution, &mut scratch, &mut checks)
    }

    fn segment_collision(
        &self,
        a: &[f64],
        b: &[f64],
        resolution: f64,
        scratch: &mut [f64],
        checks: &mut u64,
    ) -> Result<Option<(f64, Contact)>> {
        if !(resolution > 0.0 && resolution.is_finite()) {
            return Err(Error::Invalid {
                what: "resolution".into(),
                reason: format!("must be positive and finite (rad), got {resolution}"),
            });
        }
        let widest = a.iter().zip(b).map(|(x, y)| (y - x).abs()).fold(0.0, f64::max);
        let steps = (widest / resolution).ceil().max(1.0);
        if steps > f64::from(u32::MAX) {
            return Err(Error::Invalid {
                what: "motion".into(),
                reason: format!("needs {steps} steps at resolution {resolution}; at most 2³²"),
            });
        }
        let n = steps as u32;
        for i in 0..=n {
            let t = f64::from(i) / f64::from(n);
            for ((s, x), y) in scratch.iter_mut().zip(a).zip(b) {
                *s = x + t * (y - x);
            }
            *checks += 1;
            if let Some(c) = self.contact(scratch) {
                return Ok(Some((t, c)));
            }
        }
        Ok(None)
    }

    fn check_grid(&self, grid: &JointGrid) -> Result<()> {
        if grid.dimension() != self.chain.links() {
            return Err(Error::Dimension {
                what: "C-space grid".into(),
                expected: self.chain.links(),
                found: grid.dimension(),
            });
        }
        Ok(())
    }

    /// The cell test of `test` as the map's function.
    fn cell_fn(
        &self,
        test: CellTest,
    ) -> Result<impl Fn(&mut (), &[f64], &[f64]) -> bool + Sync + Send + '_> {
        if test == CellTest::Custom {
            return Err(Error::Invalid {
                what: "cell test".into(),
                reason: "a chain's map is built with CellTest::Centre or CellTest::Conservative"
                    .into(),
            });
        }
        Ok(move |_: &mut (), centre: &[f64], half: &[f64]| match test {
            CellTest::Conservative => self.cell_contact(centre, half).is_some(),
            _ => self.contact(centre).is_some(),
        })
    }

    /// The C-space map of the chain over `grid` (one axis per joint), computed in parallel on
    /// rayon's current pool: bitwise the same as [`map_serial`](Self::map_serial).
    ///
    /// # Errors
    /// [`Error::Dimension`] for a grid with another number of axes than the chain has joints;
    /// [`Error::Invalid`] for [`CellTest::Custom`].
    pub fn map(&self, grid: &JointGrid, test: CellTest) -> Result<CSpaceMap> {
        self.check_grid(grid)?;
        let f = self.cell_fn(test)?;
        Ok(CSpaceMap::compute(grid.clone(), test, || (), f))
    }

    /// As [`map`](Self::map), on the calling thread.
    ///
    /// # Errors
    /// As [`map`](Self::map).
    pub fn map_serial(&self, grid: &JointGrid, test: CellTest) -> Result<CSpaceMap> {
        self.check_grid(grid)?;
        let f = self.cell_fn(test)?;
        Ok(CSpaceMap::compute_serial(grid.clone(), test, || (), f))
    }
}

mod plan;

impl StateValidity for ChainWorld {
    fn is_valid(&self, q: &[f64]) -> bool {
        q.len() == self.chain.links()
            && q.iter().all(|x| x.is_finite())
            && self.contact(q).is_none()
    }

    fn why_invalid(&self, q: &[f64]) -> String {
        match self.collision(q) {
            Ok(Some(c)) => format!(
                "link {} meets obstacle \"{}\"",
                c.link,
                self.world.obstacles().get(c.obstacle).map_or("?", |(n, _)| n.as_str())
            ),
            Ok(None) => "valid".into(),
            Err(e) => e.to_string(),
        }
    }
}

#[cfg(test)]
mod tests;
