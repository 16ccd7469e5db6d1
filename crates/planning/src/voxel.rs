//! Spatial occupancy enumeration (lecture 10, "grid model": a voxel-based volume model, made
//! from a CSG or B-rep description) and its hierarchical form (the octree, the 3-D quadtree)
//! with EMPTY / MIXED / FULL nodes.
//!
//! [`VoxelGrid`] stores one occupancy bit per cell of a uniform grid over a box (m, frame W);
//! it is filled from a [`Csg`] by cell centres (an estimate that converges to the volume) or
//! conservatively (every cell that may meet the solid, a superset). [`Octree`] splits the MIXED
//! cells of the same classification down to a depth; its FULL and FULL + MIXED volumes bracket
//! the solid's exact volume at every depth.

mod octree;

pub use octree::{LevelCounts, MAX_DEPTH, Octree, OctreeNode};

use linkwork_geometry::nalgebra::{Point3, Vector3};

use crate::bounding::Aabb;
use crate::cells::Occupancy;
use crate::csg::Csg;
use crate::error::{Error, Result};

/// The most cells a [`VoxelGrid`] may have (2²⁷: 16 MiB of bits).
pub const MAX_VOXELS: usize = 1 << 27;

/// How [`VoxelGrid::from_csg`] decides that a cell is occupied.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fill {
    /// The cell's centre is in the solid: the count × cell volume converges to the volume.
    Centre,
    /// The cell may meet the solid (its classification is not EMPTY): the cells cover it.
    Conservative,
}

/// Which cells are a cell's neighbours.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Connectivity {
    /// The 6 cells sharing a face.
    Face,
    /// The 26 cells sharing a face, an edge or a corner.
    Full,
}

/// A uniform grid of `resolution[i]` cells along axis `i` of `bounds` (m, frame W), one
/// occupancy bit per cell. Cells are addressed by `[i, j, k]`, `i` along x.
#[derive(Debug, Clone, PartialEq)]
pub struct VoxelGrid {
    bounds: Aabb,
    resolution: [usize; 3],
    bits: Vec<u64>,
}

/// The box of cell `index` of a grid of `n` cells per axis over `bounds` (shared with the
/// octree, so that both classify bitwise the same boxes).
pub(crate) fn cell_box(bounds: &Aabb, n: [usize; 3], index: [usize; 3]) -> Aabb {
    let ext = bounds.hi() - bounds.lo();
    let at = |k: usize, i: usize| bounds.lo()[k] + i as f64 * (ext[k] / n[k] as f64);
    let lo = Point3::new(at(0, index[0]), at(1, index[1]), at(2, index[2]));
    let hi = Point3::new(at(0, index[0] + 1), at(1, index[1] + 1), at(2, index[2] + 1));
    Aabb::new_unchecked(lo, hi)
}

/// `Err` unless `bounds` has a positive extent on every axis.
pub(crate) fn check_solid_bounds(bounds: &Aabb) -> Result<()> {
    let ext = bounds.hi() - bounds.lo();
    if let Some(i) = (0..3).find(|&i| ext[i] <= 0.0) {
        return Err(Error::Invalid {
            what: "voxel bounds".into(),
            reason: format!("extent along axis {i} is {}; it must be positive", ext[i]),
        });
    }
    Ok(())
}

impl VoxelGrid {
    /// An empty grid.
    ///
    /// # Errors
    /// [`Error::Invalid`] for bounds of zero extent on an axis, a zero resolution, or more
    /// than [`MAX_VOXELS`] cells.
    pub fn new(bounds: Aabb, resolution: [usize; 3]) -> Result<Self> {
        check_solid_bounds(&bounds)?;
        let total = resolution.iter().try_fold(1usize, |acc, &r| acc.checked_mul(r));
        match total {
            Some(t) if t > 0 && t <= MAX_VOXELS => {
                Ok(VoxelGrid { bounds, resolution, bits: vec![0; t.div_ceil(64)] })
            }
            _ => Err(Error::Invalid {
                what: "voxel resolution".into(),
                reason: format!("{resolution:?}: between 1 and {MAX_VOXELS} cells in all"),
            }),
        }
    }

    /// The grid of `csg` over `bounds`, filled by `fill`.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn from_csg(csg: &Csg, bounds: &Aabb, resolution: [usize; 3], fill: Fill) -> Result<Self> {
        let mut grid = VoxelGrid::new(*bounds, resolution)?;
        let mut eval = csg.evaluator();
        let [nx, ny, nz] = resolution;
        let mut linear = 0;
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let cell = cell_box(bounds, resolution, [i, j, k]);
                    let on = match fill {
                        Fill::Centre => eval.contains(&cell.centre()),
                        Fill::Conservative => eval.classify(&cell) != Occupancy::Empty,
                    };
                    if on {
                        grid.bits[linear / 64] |= 1 << (linear % 64);
                    }
                    linear += 1;
                }
            }
        }
        Ok(grid)
    }

    /// The box the grid covers (m).
    pub fn bounds(&self) -> &Aabb {
        &self.bounds
    }

    /// Cells along x, y and z.
    pub fn resolution(&self) -> [usize; 3] {
        self.resolution
    }

    /// The edge lengths of a cell (m).
    pub fn cell_size(&self) -> Vector3<f64> {
        let ext = self.bounds.hi() - self.bounds.lo();
        Vector3::from_fn(|k, _| ext[k] / self.resolution[k] as f64)
    }

    /// The volume of one cell (m³).
    pub fn cell_volume(&self) -> f64 {
        let s = self.cell_size();
        s.x * s.y * s.z
    }

    /// The number of cells.
    pub fn len(&self) -> usize {
        self.resolution.iter().product()
    }

    /// Whether the grid has no cells (never: a grid has at least one).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn linear(&self, cell: [usize; 3]) -> Option<usize> {
        let [nx, ny, nz] = self.resolution;
        let [i, j, k] = cell;
        (i < nx && j < ny && k < nz).then_some(i + nx * (j + ny * k))
    }

    /// Whether `cell` is occupied (`false` outside the grid).
    pub fn get(&self, cell: [usize; 3]) -> bool {
        self.linear(cell)
            .and_then(|l| self.bits.get(l / 64).map(|w| w >> (l % 64) & 1 == 1))
            .unwrap_or(false)
    }

    /// Marks `cell` occupied or free.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the cell when it is outside the grid.
    pub fn set(&mut self, cell: [usize; 3], occupied: bool) -> Result<()> {
        let word = self.linear(cell).and_then(|l| self.bits.get_mut(l / 64).map(|w| (w, l % 64)));
        match word {
            Some((w, bit)) => {
                if occupied {
                    *w |= 1 << bit;
                } else {
                    *w &= !(1 << bit);
                }
                Ok(())
            }
            None => Err(Error::Invalid {
                what: format!("voxel {cell:?}"),
                reason: format!("outside the grid of {:?} cells", self.resolution),
            }),
        }
    }

    /// The number of occupied cells.
    pub fn count(&self) -> usize {
        self.bits.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// The occupied volume: count × cell volume (m³).
    pub fn volume(&self) -> f64 {
        self.count() as f64 * self.cell_volume()
    }

    /// The box of `cell` (m), `None` outside the grid.
    pub fn cell_box(&self, cell: [usize; 3]) -> Option<Aabb> {
        self.linear(cell).map(|_| cell_box(&self.bounds, self.resolution, cell))
    }

    /// The cell holding `p` (m, frame W; a point on the upper bound belongs to the last
    /// cell), `None` outside the bounds or for a non-finite point.
    pub fn cell_of(&self, p: &Point3<f64>) -> Option<[usize; 3]> {
        if !self.bounds.contains(p) {
            return None;
        }
        let s = self.cell_size();
        let idx = |k: usize| {
            let f = ((p[k] - self.bounds.lo()[k]) / s[k]).floor();
            (f.max(0.0) as usize).min(self.resolution[k] - 1)
        };
        Some([idx(0), idx(1), idx(2)])
    }

    /// The in-grid neighbours of `cell` (occupied or not), in a fixed order (z slowest, then
    /// y, then x); none for a cell outside the grid.
    pub fn neighbours(
        &self,
        cell: [usize; 3],
        connectivity: Connectivity,
    ) -> impl Iterator<Item = [usize; 3]> + '_ {
        let inside = self.linear(cell).is_some();
        (0..27).filter_map(move |m: i64| {
            let d = [m % 3 - 1, m / 3 % 3 - 1, m / 9 - 1];
            let manhattan: i64 = d.iter().map(|x| x.abs()).sum();
            if !inside || manhattan == 0 || (connectivity == Connectivity::Face && manhattan > 1) {
                return None;
            }
            let mut out = [0usize; 3];
            for k in 0..3 {
                let v = cell[k] as i64 + d[k];
                if v < 0 || v >= self.resolution[k] as i64 {
                    return None;
                }
                out[k] = v as usize;
            }
            Some(out)
        })
    }

    /// How many neighbours of `cell` are occupied.
    pub fn occupied_neighbours(&self, cell: [usize; 3], connectivity: Connectivity) -> usize {
        self.neighbours(cell, connectivity).filter(|&c| self.get(c)).count()
    }
}

#[cfg(test)]
#[path = "voxel/tests.rs"]
mod tests;
