//! The octree (lecture 10's hierarchical representation in 3-D): EMPTY / MIXED / FULL nodes,
//! MIXED ones split into eight octants down to a depth.

use super::{cell_box, check_solid_bounds};
use crate::bounding::Aabb;
use crate::cells::{MAX_CELLS, Occupancy};
use crate::csg::Csg;
use crate::error::{Error, Result};

/// The deepest octree [`Octree::from_csg`] builds (cell coordinates fit in 2²⁰).
pub const MAX_DEPTH: u32 = 20;

/// A node of an [`Octree`]: a cell of the grid of `2^depth` cells per axis over the bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OctreeNode {
    /// How the cell meets the solid.
    pub occupancy: Occupancy,
    /// Its depth (0: the bounds).
    pub depth: u32,
    /// Its cell index `[i, j, k]` in the grid of `2^depth` cells per axis.
    pub index: [u32; 3],
    /// The index of its first child in [`Octree::nodes`] (the eight octants follow, `i` the
    /// fastest), `None` for a leaf.
    pub children: Option<u32>,
}

/// The number of nodes of each occupancy at one depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LevelCounts {
    /// EMPTY nodes.
    pub empty: usize,
    /// MIXED nodes (split unless at the deepest level).
    pub mixed: usize,
    /// FULL nodes.
    pub full: usize,
}

/// An octree over a box (m, frame W), nodes stored level by level (breadth first), so the
/// same solid and bounds always give the same tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Octree {
    bounds: Aabb,
    max_depth: u32,
    nodes: Vec<OctreeNode>,
    /// Where each level's nodes start in `nodes` (len `max_depth + 2`, the last is the end).
    levels: Vec<usize>,
}

impl Octree {
    /// The octree of `csg` over `bounds` to `max_depth`: each node classified by
    /// [`Evaluator::classify`](crate::csg::Evaluator::classify); MIXED nodes above
    /// `max_depth` split into their eight octants. A FULL (EMPTY) node's octants would all be
    /// FULL (EMPTY): the classification's bounds only tighten on sub-boxes.
    ///
    /// # Errors
    /// [`Error::Invalid`] for bounds of zero extent on an axis, a depth above [`MAX_DEPTH`],
    /// or a tree that would exceed [`MAX_CELLS`] nodes (checked before a level is made).
    pub fn from_csg(csg: &Csg, bounds: &Aabb, max_depth: u32) -> Result<Self> {
        check_solid_bounds(bounds)?;
        if max_depth > MAX_DEPTH {
            return Err(Error::Invalid {
                what: "octree depth".into(),
                reason: format!("{max_depth} is above the most, {MAX_DEPTH}"),
            });
        }
        let mut eval = csg.evaluator();
        let root = OctreeNode {
            occupancy: eval.classify(bounds),
            depth: 0,
            index: [0; 3],
            children: None,
        };
        let mut nodes = vec![root];
        let mut levels = vec![0, 1];
        for depth in 1..=max_depth {
            let (start, end) = (levels[levels.len() - 2], levels[levels.len() - 1]);
            let mixed =
                nodes[start..end].iter().filter(|n| n.occupancy == Occupancy::Mixed).count();
            if nodes.len() + 8 * mixed > MAX_CELLS {
                return Err(Error::Invalid {
                    what: "octree".into(),
                    reason: format!(
                        "depth {depth} would bring it to {} nodes, above {MAX_CELLS}",
                        nodes.len() + 8 * mixed
                    ),
                });
            }
            let n = 1usize << depth;
            for p in start..end {
                if nodes[p].occupancy != Occupancy::Mixed {
                    continue;
                }
                nodes[p].children = Some(nodes.len() as u32);
                let [pi, pj, pk] = nodes[p].index;
                for octant in 0..8u32 {
                    let index =
                        [2 * pi + (octant & 1), 2 * pj + (octant >> 1 & 1), 2 * pk + (octant >> 2)];
                    let cell = cell_box(
                        bounds,
                        [n; 3],
                        [index[0] as usize, index[1] as usize, index[2] as usize],
                    );
                    nodes.push(OctreeNode {
                        occupancy: eval.classify(&cell),
                        depth,
                        index,
                        children: None,
                    });
                }
            }
            levels.push(nodes.len());
        }
        Ok(Octree { bounds: *bounds, max_depth, nodes, levels })
    }

    /// The box the tree covers (m).
    pub fn bounds(&self) -> &Aabb {
        &self.bounds
    }

    /// The depth it was built to.
    pub fn max_depth(&self) -> u32 {
        self.max_depth
    }

    /// All nodes, level by level (the root first).
    pub fn nodes(&self) -> &[OctreeNode] {
        &self.nodes
    }

    /// The nodes at `depth` (empty above [`max_depth`](Self::max_depth)).
    pub fn level(&self, depth: u32) -> &[OctreeNode] {
        let d = depth as usize;
        match (self.levels.get(d), self.levels.get(d + 1)) {
            (Some(&s), Some(&e)) => self.nodes.get(s..e).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// The box of `node` (m).
    pub fn node_box(&self, node: &OctreeNode) -> Aabb {
        let n = 1usize << node.depth.min(MAX_DEPTH);
        let [i, j, k] = node.index;
        cell_box(&self.bounds, [n; 3], [i as usize, j as usize, k as usize])
    }

    /// The node counts at `depth`.
    pub fn counts(&self, depth: u32) -> LevelCounts {
        let mut c = LevelCounts::default();
        for node in self.level(depth) {
            match node.occupancy {
                Occupancy::Empty => c.empty += 1,
                Occupancy::Mixed => c.mixed += 1,
                Occupancy::Full => c.full += 1,
            }
        }
        c
    }

    /// The volume of one cell at `depth` (m³).
    pub fn cell_volume(&self, depth: u32) -> f64 {
        self.bounds.volume() / 8f64.powi(depth as i32)
    }

    /// Bounds on the solid's volume (m³) from the tree cut at `depth` (at most
    /// [`max_depth`](Self::max_depth)): `[FULL volume, FULL + MIXED volume]`, the FULL nodes
    /// of every level down to `depth` and the MIXED ones at `depth`. The exact volume of the
    /// solid within the bounds lies in between.
    pub fn volume_bounds(&self, depth: u32) -> (f64, f64) {
        let depth = depth.min(self.max_depth);
        let full: f64 = (0..=depth).map(|d| self.counts(d).full as f64 * self.cell_volume(d)).sum();
        (full, full + self.counts(depth).mixed as f64 * self.cell_volume(depth))
    }

    /// The number of cells of the grid of `2^depth` cells per axis that the FULL and MIXED
    /// nodes down to `depth` cover: `Σ full(d) · 8^(depth − d) + mixed(depth)`.
    pub fn covered_cells(&self, depth: u32) -> u128 {
        let depth = depth.min(self.max_depth);
        let full: u128 =
            (0..=depth).map(|d| self.counts(d).full as u128 * 8u128.pow(depth - d)).sum();
        full + self.counts(depth).mixed as u128
    }
}
