//! The workspace of a frame by sampling (lecture 3): the cloud of positions its origin reaches
//! over random configurations within the limits, the voxels it occupies at a chosen resolution,
//! its reach, and the dexterous workspace estimated by inverse kinematics (the fraction of
//! orientations the frame can take at a point). Exported as CSV or JSON text (the caller writes
//! the file).

use linkwork_description::Model;
use linkwork_geometry::random::Rng;
use linkwork_geometry::{Pose, Vector3};

use crate::data::Data;
use crate::error::{Error, Result};
use crate::fk::{forward_kinematics, frame_pose};
use crate::ik::IkSolver;

/// Positions reached by a frame's origin, in the world frame (m).
#[derive(Clone, Debug, PartialEq)]
pub struct PointCloud {
    /// `p_WF` for each sampled configuration.
    pub points: Vec<Vector3<f64>>,
}

/// Distances of the reached positions from a centre (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reach {
    /// The farthest reached point's distance: the reach.
    pub max: f64,
    /// The nearest reached point's distance (a hollow core when > 0).
    pub min: f64,
}

/// A sphere that holds every position a frame's origin can take (world frame, m): the origin
/// stays within `radius` of `centre`, the world position of the first joint that moves it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachBound {
    /// The origin of the topmost moving joint of the frame's chain (m, world), which no joint
    /// moves (a revolute joint turns about it, a prismatic one's travel is in the radius).
    pub centre: Vector3<f64>,
    /// The sum of the chain's link offsets below it and the prismatic travels (m).
    pub radius: f64,
}

/// The [`ReachBound`] of frame `frame` (an index into `model.frames()`): an upper bound of its
/// reach computed from the model's placements, exact for a chain whose links can all line up.
/// `None` when no bound exists: a planar or free-flyer joint, or a prismatic joint without
/// finite limits, in the chain; or a frame that no joint moves (it has one position).
///
/// # Panics
/// If `frame` is out of range.
pub fn reach_bound(model: &Model, frame: usize) -> Option<ReachBound> {
    use linkwork_description::JointKind;
    let f = model.frame(frame);
    // From the frame up to the root (allocation-free: the IK solver calls this per solve). Each
    // joint's placement is a link offset, except the topmost joint's, which is the centre.
    let mut radius = f.placement.translation.norm();
    let mut j = f.parent_joint;
    if j == 0 {
        return None;
    }
    loop {
        let joint = model.joint(j);
        match joint.kind {
            JointKind::Revolute(_) | JointKind::Continuous(_) | JointKind::Universe => {}
            JointKind::Prismatic(_) => {
                let (lo, hi) =
                    (model.lower_limits()[joint.idx_q], model.upper_limits()[joint.idx_q]);
                let travel = lo.abs().max(hi.abs());
                if !travel.is_finite() {
                    return None;
                }
                radius += travel;
            }
            JointKind::Planar { .. } | JointKind::FreeFlyer => return None,
        }
        if joint.parent == 0 {
            // The placements above the topmost joint are fixed: its origin is the centre.
            return Some(ReachBound { centre: joint.placement.translation, radius });
        }
        radius += joint.placement.translation.norm();
        j = joint.parent;
    }
}

/// Samples `samples` configurations uniformly within the limits (`rng`) and records where frame
/// `frame`'s origin is.
///
/// # Errors
/// [`Error::InvalidOptions`] for zero samples.
pub fn sample_reachable(
    model: &Model,
    data: &mut Data,
    frame: usize,
    samples: usize,
    rng: &mut Rng,
) -> Result<PointCloud> {
    if samples == 0 {
        return Err(Error::InvalidOptions {
            reason: "the workspace needs at least one sample".into(),
        });
    }
    let points = (0..samples)
        .map(|_| {
            forward_kinematics(model, data, &model.random_configuration(rng));
            frame_pose(model, data, frame).translation
        })
        .collect();
    Ok(PointCloud { points })
}

impl PointCloud {
    /// The smallest axis-aligned box holding every point: `(min, max)` corners (m).
    pub fn bounds(&self) -> (Vector3<f64>, Vector3<f64>) {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for p in &self.points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        (lo, hi)
    }

    /// The largest and smallest distance of a point from `centre` (m, world frame; the shoulder
    /// or the base origin).
    pub fn reach(&self, centre: &Vector3<f64>) -> Reach {
        self.points.iter().fold(Reach { max: 0.0, min: f64::INFINITY }, |r, p| {
            let d = (p - centre).norm();
            Reach { max: r.max.max(d), min: r.min.min(d) }
        })
    }

    /// The voxels of edge `resolution` (m) that hold at least one point.
    ///
    /// # Errors
    /// [`Error::InvalidOptions`] for a resolution that is not finite and positive, or so fine that
    /// the grid would exceed 10⁸ cells.
    pub fn voxels(&self, resolution: f64) -> Result<VoxelGrid> {
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(Error::InvalidOptions {
                reason: format!("voxel resolution = {resolution} m must be finite and positive"),
            });
        }
        let (lo, hi) = self.bounds();
        let dims: [usize; 3] =
            core::array::from_fn(|k| (((hi[k] - lo[k]) / resolution).floor() as usize + 1).max(1));
        let cells = dims.iter().try_fold(1usize, |a, d| a.checked_mul(*d)).unwrap_or(usize::MAX);
        if cells > 100_000_000 {
            return Err(Error::InvalidOptions {
                reason: format!(
                    "a {resolution} m resolution gives {}×{}×{} voxels (more than 10⁸)",
                    dims[0], dims[1], dims[2]
                ),
            });
        }
        let mut grid = VoxelGrid { origin: lo, resolution, dims, counts: vec![0; cells] };
        for p in &self.points {
            if let Some(i) = grid.index(p) {
                grid.counts[i] = grid.counts[i].saturating_add(1);
            }
        }
        Ok(grid)
    }

    /// `x,y,z` per line (m) after a header line.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("x,y,z\n");
        for p in &self.points {
            s.push_str(&format!("{},{},{}\n", p.x, p.y, p.z));
        }
        s
    }

    /// `{"points": [[x, y, z], …]}` (m).
    pub fn to_json(&self) -> String {
        let rows: Vec<String> =
            self.points.iter().map(|p| format!("[{},{},{}]", p.x, p.y, p.z)).collect();
        format!("{{\"points\":[{}]}}", rows.join(","))
    }
}

/// Voxel occupancy: an axis-aligned grid of cubes of edge `resolution`, counting the points in
/// each.
#[derive(Clone, Debug, PartialEq)]
pub struct VoxelGrid {
    /// The grid's minimum corner in the world frame (m).
    pub origin: Vector3<f64>,
    /// Edge of one voxel (m).
    pub resolution: f64,
    /// Voxels along x, y and z.
    pub dims: [usize; 3],
    /// Points per voxel, x fastest (len `dims[0]·dims[1]·dims[2]`).
    pub counts: Vec<u32>,
}

impl VoxelGrid {
    /// The index into [`counts`](Self::counts) of the voxel holding `p` (m, world), if inside.
    pub fn index(&self, p: &Vector3<f64>) -> Option<usize> {
        let mut idx = [0usize; 3];
        for k in 0..3 {
            let c = ((p[k] - self.origin[k]) / self.resolution).floor();
            if !(c >= 0.0 && c < self.dims[k] as f64) {
                return None;
            }
            idx[k] = c as usize;
        }
        Some(idx[0] + self.dims[0] * (idx[1] + self.dims[1] * idx[2]))
    }

    /// Whether the voxel holding `p` was reached.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        self.index(p).is_some_and(|i| self.counts[i] > 0)
    }

    /// Number of reached voxels.
    pub fn occupied(&self) -> usize {
        self.counts.iter().filter(|c| **c > 0).count()
    }

    /// The reached volume estimate: occupied voxels × resolution³ (m³).
    pub fn volume(&self) -> f64 {
        self.occupied() as f64 * self.resolution.powi(3)
    }

    /// The centre (m, world) of each reached voxel with its count.
    pub fn occupied_centres(&self) -> impl Iterator<Item = (Vector3<f64>, u32)> + '_ {
        let [nx, ny, _] = self.dims;
        self.counts.iter().enumerate().filter(|(_, c)| **c > 0).map(move |(i, c)| {
            let (x, y, z) = (i % nx, (i / nx) % ny, i / (nx * ny));
            let offset = Vector3::new(x as f64 + 0.5, y as f64 + 0.5, z as f64 + 0.5);
            (self.origin + offset * self.resolution, *c)
        })
    }

    /// `x,y,z,count` per reached voxel centre after a header line.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("x,y,z,count\n");
        for (p, c) in self.occupied_centres() {
            s.push_str(&format!("{},{},{},{c}\n", p.x, p.y, p.z));
        }
        s
    }

    /// `{"resolution": r, "origin": [x, y, z], "dims": [nx, ny, nz], "occupied": [[x, y, z,
    /// count], …]}` (m).
    pub fn to_json(&self) -> String {
        let rows: Vec<String> = self
            .occupied_centres()
            .map(|(p, c)| format!("[{},{},{},{c}]", p.x, p.y, p.z))
            .collect();
        format!(
            "{{\"resolution\":{},\"origin\":[{},{},{}],\"dims\":[{},{},{}],\"occupied\":[{}]}}",
            self.resolution,
            self.origin.x,
            self.origin.y,
            self.origin.z,
            self.dims[0],
            self.dims[1],
            self.dims[2],
            rows.join(",")
        )
    }
}

/// The dexterity at a point: the fraction of `orientations` uniformly random orientations with
/// which frame `frame` can be placed at `point` (m, world), each tried by `solver` (whose
/// budget sets the cost: a few attempts are enough for an estimate). 1 means the point is in the
/// dexterous workspace, 0 that it is not reached at all (as far as the solver finds).
///
/// # Errors
/// [`Error::InvalidOptions`] for zero orientations; [`Error::NotFinite`] for a non-finite point.
pub fn dexterity(
    model: &Model,
    solver: &mut IkSolver,
    frame: usize,
    point: &Vector3<f64>,
    orientations: usize,
    rng: &mut Rng,
) -> Result<f64> {
    if orientations == 0 {
        return Err(Error::InvalidOptions {
            reason: "dexterity needs at least one orientation".into(),
        });
    }
    let mut seed = model.neutral();
    let mut reached = 0;
    for _ in 0..orientations {
        let target = Pose::new(rng.rotation(), *point);
        let report = match solver.solve(model, frame, &target, &seed) {
            Ok(report) => report,
            // Beyond the chain's reach: no orientation is reached there.
            Err(Error::Unreachable { .. }) => return Ok(0.0),
            Err(e) => return Err(e),
        };
        if report.converged {
            reached += 1;
            // The next orientation starts from this solution: neighbours in SO(3) are not, but a
            // reached configuration is a better seed than the neutral one.
            seed.copy_from_slice(solver.solution());
        }
    }
    Ok(reached as f64 / orientations as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ik::IkOptions;
    use linkwork_description::{robots, urdf::UrdfOptions};

    #[test]
    fn planar_two_link_workspace_is_an_annulus() {
        // The notes' 2R arm (l1 = l2 = 1 m): reach 2 m, and with the full range no hole.
        let model = robots::load("planar2r", &UrdfOptions::default()).unwrap().model;
        let tool = model.link_frame("tool").unwrap();
        let mut data = Data::new(&model);
        let mut rng = Rng::seed_from_u64(1);
        let cloud = sample_reachable(&model, &mut data, tool, 20_000, &mut rng).unwrap();
        let reach = cloud.reach(&Vector3::zeros());
        assert!(reach.max <= 2.0 + 1e-12 && reach.max > 1.98, "{reach:?}");
        assert!(cloud.points.iter().all(|p| p.z.abs() < 1e-12));
        let grid = cloud.voxels(0.1).unwrap();
        assert!(grid.contains(&Vector3::new(1.0, 1.0, 0.0)));
        assert!(!grid.contains(&Vector3::new(1.9, 1.9, 0.0)));
        // The disc of radius 2 m in one layer of 0.1 m voxels: about π·2²/0.01 cells.
        let expected = core::f64::consts::PI * 4.0 / 0.01;
        let occupied = grid.occupied() as f64;
        assert!((occupied - expected).abs() < 0.1 * expected, "{occupied} vs {expected}");
        assert!(grid.to_csv().lines().count() == grid.occupied() + 1);
        assert!(cloud.to_json().starts_with("{\"points\":[["));
    }

    #[test]
    fn dexterity_is_full_near_the_middle_and_zero_outside() {
        let model = robots::load("puma560", &UrdfOptions::default()).unwrap().model;
        let link6 = model.link_frame("link6").unwrap();
        let options = IkOptions { max_attempts: 20, ..IkOptions::default() };
        let mut solver = IkSolver::new(&model, options).unwrap();
        let mut rng = Rng::seed_from_u64(2);
        let outside =
            dexterity(&model, &mut solver, link6, &Vector3::new(2.0, 0.0, 0.0), 5, &mut rng);
        assert_eq!(outside.unwrap(), 0.0);
        // The wrist centre of the PUMA reaches every orientation where the wrist itself reaches
        // (link6 coincides with the wrist centre in the DH model, d6 = 0).
        let inner =
            dexterity(&model, &mut solver, link6, &Vector3::new(0.4, 0.1, 0.2), 20, &mut rng);
        assert!(inner.unwrap() > 0.6);
        assert!(matches!(
            dexterity(&model, &mut solver, link6, &Vector3::zeros(), 0, &mut rng),
            Err(Error::InvalidOptions { .. })
        ));
        let grid = PointCloud { points: vec![Vector3::zeros(), Vector3::new(1.0, 1.0, 1.0)] };
        assert!(
            grid.voxels(0.0).is_err()
                && grid.voxels(f64::NAN).is_err()
                && grid.voxels(1e-9).is_err()
        );
    }
}
