//! The grid over the joint ranges and the bitmap of its occupied cells, computed in parallel.

use rayon::prelude::*;

use crate::error::{Error, Result};

/// The most joints a map has (the notes: "massive-parallel computing: up to 6-DOF C-space").
pub const MAX_AXES: usize = 6;

/// The most cells a map has (2²⁴ = 256³: a 2 MB bitmap; A* on it needs about 12 bytes a cell).
pub const MAX_CELLS: usize = 1 << 24;

/// One joint's range `[lo, hi]` (rad for a revolute joint, m for a prismatic one) cut into
/// `cells` equal cells; cell `i` is `[lo + i·w, lo + (i + 1)·w]`, `w = (hi − lo) / cells`, its
/// centre `lo + (i + ½)·w`.
#[derive(Debug, Clone, PartialEq)]
pub struct JointAxis {
    /// The lower end of the range.
    pub lo: f64,
    /// The upper end of the range.
    pub hi: f64,
    /// The number of cells (≥ 1).
    pub cells: usize,
    /// Whether the axis wraps round: a continuous revolute joint whose range spans 2π, so
    /// `lo` and `hi` are the same angle and cell `cells − 1` neighbours cell 0.
    pub wrap: bool,
}

impl JointAxis {
    /// A continuous revolute joint: `[−π, π]` in `cells` cells, wrapping round.
    pub fn revolute(cells: usize) -> Self {
        JointAxis { lo: -core::f64::consts::PI, hi: core::f64::consts::PI, cells, wrap: true }
    }

    /// A joint limited to `[lo, hi]` in `cells` cells (no wrap).
    pub fn limited(lo: f64, hi: f64, cells: usize) -> Self {
        JointAxis { lo, hi, cells, wrap: false }
    }

    /// The width of a cell, `(hi − lo) / cells`.
    pub fn width(&self) -> f64 {
        (self.hi - self.lo) / self.cells as f64
    }

    /// The centre of cell `i`, `lo + (i + ½)·width` (the one formula every map uses).
    pub fn centre(&self, i: usize) -> f64 {
        self.lo + (i as f64 + 0.5) * self.width()
    }
}

/// A uniform grid over 1 to [`MAX_AXES`] joint ranges. Cells are numbered row-major with the
/// last axis fastest: `index = Σₐ iₐ · strideₐ`, `stride_{d−1} = 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct JointGrid {
    axes: Vec<JointAxis>,
    strides: Vec<usize>,
    len: usize,
}

impl JointGrid {
    /// The grid of `axes` (joint 1 first).
    ///
    /// # Errors
    /// [`Error::Invalid`] for no axes or more than [`MAX_AXES`], an axis with no cells, a range
    /// with `lo ≥ hi`, a wrapping axis whose range is not 2π (to 1e-9), or more than
    /// [`MAX_CELLS`] cells in all; [`Error::NotFinite`] for a bound that is NaN or infinite.
    pub fn new(axes: Vec<JointAxis>) -> Result<Self> {
        if axes.is_empty() || axes.len() > MAX_AXES {
            return Err(Error::Invalid {
                what: "C-space grid".into(),
                reason: format!("has {} axes; a map has 1 to {MAX_AXES}", axes.len()),
            });
        }
        let mut len = 1usize;
        for (i, a) in axes.iter().enumerate() {
            crate::error::check_finite(&format!("axes[{i}] range"), &[a.lo, a.hi])?;
            let what = || format!("C-space grid axes[{i}]");
            let reason = if a.cells == 0 {
                Some("has 0 cells; needs at least 1".to_string())
            } else if a.lo >= a.hi || !(a.hi - a.lo).is_finite() {
                Some(format!("range [{}, {}] must have lo < hi and a finite width", a.lo, a.hi))
            } else if a.wrap && (a.hi - a.lo - core::f64::consts::TAU).abs() > 1e-9 {
                Some(format!("wraps round but spans {} rad, not 2π", a.hi - a.lo))
            } else {
                None
            };
            if let Some(reason) = reason {
                return Err(Error::Invalid { what: what(), reason });
            }
            len = match len.checked_mul(a.cells) {
                Some(n) if n <= MAX_CELLS => n,
                _ => {
                    return Err(Error::Invalid {
                        what: "C-space grid".into(),
                        reason: format!("has more than {MAX_CELLS} cells (axes[{i}] exceeds it)"),
                    });
                }
            };
        }
        let mut strides = vec![1usize; axes.len()];
        for a in (0..axes.len().saturating_sub(1)).rev() {
            strides[a] = strides[a + 1] * axes[a + 1].cells;
        }
        Ok(JointGrid { axes, strides, len })
    }

    /// The axes, joint 1 first.
    pub fn axes(&self) -> &[JointAxis] {
        &self.axes
    }

    /// The number of axes (joints).
    pub fn dimension(&self) -> usize {
        self.axes.len()
    }

    /// The number of cells.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the grid has no cells (never: every axis has at least one).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The flat index of the cell whose per-axis indices are `multi` (len
    /// [`dimension`](Self::dimension)); `None` for a wrong length or an index out of range.
    pub fn index(&self, multi: &[usize]) -> Option<usize> {
        if multi.len() != self.axes.len() {
            return None;
        }
        let mut flat = 0;
        for ((i, a), s) in multi.iter().zip(&self.axes).zip(&self.strides) {
            if *i >= a.cells {
                return None;
            }
            flat += i * s;
        }
        Some(flat)
    }

    /// The per-axis indices of cell `flat` into `out` (its first
    /// [`dimension`](Self::dimension) entries).
    pub fn multi_index(&self, flat: usize, out: &mut [usize]) {
        let mut rest = flat;
        for ((o, a), s) in out.iter_mut().zip(&self.axes).zip(&self.strides) {
            *o = (rest / s).min(a.cells - 1);
            rest %= s;
        }
    }

    /// The centre of cell `flat` into `out` (its first [`dimension`](Self::dimension) entries).
    pub fn centre(&self, flat: usize, out: &mut [f64]) {
        let mut rest = flat;
        for ((o, a), s) in out.iter_mut().zip(&self.axes).zip(&self.strides) {
            *o = a.centre((rest / s).min(a.cells - 1));
            rest %= s;
        }
    }

    /// The cell holding the configuration `q` (len [`dimension`](Self::dimension)): on a
    /// wrapping axis the angle is first taken modulo 2π into the range; on another, a value
    /// outside `[lo, hi]` gives `None` (`hi` itself is in the last cell). `None` as well for a
    /// wrong length or a value that is not finite.
    pub fn cell_of(&self, q: &[f64]) -> Option<usize> {
        if q.len() != self.axes.len() {
            return None;
        }
        let mut flat = 0;
        for ((x, a), s) in q.iter().zip(&self.axes).zip(&self.strides) {
            if !x.is_finite() {
                return None;
            }
            let mut v = *x;
            if a.wrap {
                v = a.lo + (v - a.lo).rem_euclid(a.hi - a.lo);
            } else if v < a.lo || v > a.hi {
                return None;
            }
            let i = (((v - a.lo) / a.width()).floor().max(0.0) as usize).min(a.cells - 1);
            flat += i * s;
        }
        Some(flat)
    }
}

/// What a map's bit means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellTest {
    /// The cell is occupied when its centre configuration collides: fast, but a cell free at
    /// its centre may hold colliding configurations (a path through it must be re-checked).
    Centre,
    /// The cell is occupied when some configuration in it may collide (a conservative test): a
    /// free cell is free throughout.
    Conservative,
    /// A caller's function of the cell ([`CSpaceMap::compute`]); nothing is assumed.
    Custom,
}

/// The C-space bitmap over a [`JointGrid`]: one bit per cell, set when the cell is occupied.
/// Two maps are equal when their grids, tests and bits are.
#[derive(Debug, Clone, PartialEq)]
pub struct CSpaceMap {
    grid: JointGrid,
    test: CellTest,
    /// Bit `b` of word `w` is cell `64·w + b`; bits past the last cell are 0.
    occupied: Vec<u64>,
    free: usize,
}

/// Cells per parallel work item (64 words of 64 cells).
const WORDS_PER_TASK: usize = 64;

/// The bits of word `w`: `collides(state, centre, half)` for each of its cells.
fn fill_word<S, F>(grid: &JointGrid, state: &mut S, collides: &F, w: usize, word: &mut u64)
where
    F: Fn(&mut S, &[f64], &[f64]) -> bool,
{
    let d = grid.dimension();
    let mut centre = [0.0; MAX_AXES];
    let mut half = [0.0; MAX_AXES];
    for (h, a) in half.iter_mut().zip(grid.axes()) {
        *h = 0.5 * a.width();
    }
    let mut bits = 0u64;
    for b in 0..64 {
        let flat = w * 64 + b;
        if flat >= grid.len() {
            break;
        }
        grid.centre(flat, &mut centre[..d]);
        if collides(state, &centre[..d], &half[..d]) {
            bits |= 1 << b;
        }
    }
    *word = bits;
}

impl CSpaceMap {
    /// The map of `grid` whose cell is occupied where `collides(state, centre, half)` is true
    /// — `centre`: the cell's centre, `half`: its half-widths per axis (both len
    /// [`JointGrid::dimension`]) — computed in parallel on rayon's current pool, one `state`
    /// made by `init` per work item (a kinematics `Data`, scratch buffers). Each bit depends on
    /// its cell alone, so the result is bitwise that of [`compute_serial`](Self::compute_serial)
    /// whatever the number of threads, as long as `collides` is deterministic.
    pub fn compute<S, I, F>(grid: JointGrid, test: CellTest, init: I, collides: F) -> Self
    where
        I: Fn() -> S + Sync + Send,
        F: Fn(&mut S, &[f64], &[f64]) -> bool + Sync + Send,
    {
        let mut occupied = vec![0u64; grid.len().div_ceil(64)];
        occupied.par_chunks_mut(WORDS_PER_TASK).enumerate().for_each_init(
            &init,
            |state, (task, words)| {
                for (k, word) in words.iter_mut().enumerate() {
                    fill_word(&grid, state, &collides, task * WORDS_PER_TASK + k, word);
                }
            },
        );
        Self::from_bits(grid, test, occupied)
    }

    /// As [`compute`](Self::compute), on the calling thread.
    pub fn compute_serial<S, I, F>(grid: JointGrid, test: CellTest, init: I, collides: F) -> Self
    where
        I: Fn() -> S,
        F: Fn(&mut S, &[f64], &[f64]) -> bool,
    {
        let mut occupied = vec![0u64; grid.len().div_ceil(64)];
        let mut state = init();
        for (w, word) in occupied.iter_mut().enumerate() {
            fill_word(&grid, &mut state, &collides, w, word);
        }
        Self::from_bits(grid, test, occupied)
    }

    fn from_bits(grid: JointGrid, test: CellTest, occupied: Vec<u64>) -> Self {
        let taken: usize = occupied.iter().map(|w| w.count_ones() as usize).sum();
        CSpaceMap { free: grid.len() - taken, grid, test, occupied }
    }

    /// The grid.
    pub fn grid(&self) -> &JointGrid {
        &self.grid
    }

    /// What a bit means.
    pub fn test(&self) -> CellTest {
        self.test
    }

    /// The bits: bit `b` of word `w` is set when cell `64·w + b` is occupied.
    pub fn bits(&self) -> &[u64] {
        &self.occupied
    }

    /// Whether cell `flat` is occupied (a cell past the last one counts as occupied).
    pub fn is_occupied(&self, flat: usize) -> bool {
        flat >= self.grid.len() || occupied_bit(&self.occupied, flat)
    }

    /// The number of cells.
    pub fn len(&self) -> usize {
        self.grid.len()
    }

    /// Whether the map has no cells (never).
    pub fn is_empty(&self) -> bool {
        self.grid.is_empty()
    }

    /// The number of free cells.
    pub fn free_count(&self) -> usize {
        self.free
    }

    /// The number of occupied cells.
    pub fn occupied_count(&self) -> usize {
        self.grid.len() - self.free
    }

    /// The free cells' share of all cells, in [0, 1].
    pub fn free_fraction(&self) -> f64 {
        self.free as f64 / self.grid.len() as f64
    }
}

/// Whether bit `flat` of `bits` is set (false past the end).
pub(crate) fn occupied_bit(bits: &[u64], flat: usize) -> bool {
    bits.get(flat / 64).is_some_and(|w| w >> (flat % 64) & 1 == 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_centres_and_cells_round_trip() {
        let grid = JointGrid::new(vec![
            JointAxis::revolute(8),
            JointAxis::limited(0.0, 1.0, 5),
            JointAxis::limited(-2.0, 2.0, 3),
        ])
        .unwrap();
        assert_eq!(grid.len(), 120);
        let (mut multi, mut centre) = ([0usize; 3], [0.0; 3]);
        for flat in 0..grid.len() {
            grid.multi_index(flat, &mut multi);
            assert_eq!(grid.index(&multi), Some(flat));
            grid.centre(flat, &mut centre);
            assert_eq!(grid.cell_of(&centre), Some(flat));
            // The same angle a turn later is the same cell on the wrapping axis.
            let turned = [centre[0] + 4.0 * core::f64::consts::TAU, centre[1], centre[2]];
            assert_eq!(grid.cell_of(&turned), Some(flat));
        }
        // Last axis fastest.
        assert_eq!(grid.index(&[0, 0, 1]), Some(1));
        assert_eq!(grid.index(&[1, 0, 0]), Some(15));
        assert_eq!(grid.index(&[0, 5, 0]), None);
        assert_eq!(grid.cell_of(&[0.0, 1.0, 2.0]), grid.index(&[4, 4, 2]));
        assert_eq!(grid.cell_of(&[0.0, 1.1, 0.0]), None);
        assert_eq!(grid.cell_of(&[f64::NAN, 0.5, 0.0]), None);
        assert_eq!(grid.cell_of(&[0.0, 0.5]), None);
    }

    #[test]
    fn bad_grids_are_named() {
        let err = |axes: Vec<JointAxis>| JointGrid::new(axes).unwrap_err().to_string();
        assert!(err(vec![]).contains("has 0 axes"));
        assert!(err(vec![JointAxis::revolute(2); 7]).contains("has 7 axes; a map has 1 to 6"));
        assert!(err(vec![JointAxis::revolute(4), JointAxis::revolute(0)]).contains("axes[1]"));
        assert!(err(vec![JointAxis::limited(0.0, f64::NAN, 3)]).contains("axes[0] range[1]"));
        assert!(err(vec![JointAxis::limited(1.0, 1.0, 3)]).contains("lo < hi"));
        assert!(
            err(vec![JointAxis { wrap: true, ..JointAxis::limited(0.0, 3.0, 3) }])
                .contains("not 2π")
        );
        assert!(err(vec![JointAxis::revolute(4096); 3]).contains("more than 16777216 cells"));
        assert!(
            err(vec![JointAxis::revolute(usize::MAX), JointAxis::revolute(3)])
                .contains("more than")
        );
        assert!(err(vec![JointAxis::limited(-f64::MAX, f64::MAX, 3)]).contains("finite width"));
    }

    #[test]
    fn a_map_counts_its_cells_and_parallel_equals_serial() {
        // A disc of radius 1 in a 2-D box of 3 × 3: the occupied share is about π / 9.
        let grid = JointGrid::new(vec![
            JointAxis::limited(-1.5, 1.5, 301),
            JointAxis::limited(-1.5, 1.5, 299),
        ])
        .unwrap();
        let disc = |_: &mut (), c: &[f64], _: &[f64]| c[0] * c[0] + c[1] * c[1] <= 1.0;
        let parallel = CSpaceMap::compute(grid.clone(), CellTest::Custom, || (), disc);
        let serial = CSpaceMap::compute_serial(grid.clone(), CellTest::Custom, || (), disc);
        assert_eq!(parallel, serial);
        let occupied = 1.0 - parallel.free_fraction();
        assert!((occupied - core::f64::consts::PI / 9.0).abs() < 0.002, "{occupied}");
        // The bits agree with the function cell by cell; no bit past the end.
        let mut c = [0.0; 2];
        for flat in 0..grid.len() {
            grid.centre(flat, &mut c);
            assert_eq!(parallel.is_occupied(flat), disc(&mut (), &c, &[0.0; 2]));
        }
        assert!(parallel.is_occupied(grid.len()));
        let tail = grid.len() % 64;
        assert_eq!(parallel.bits().last().map(|w| w >> tail), Some(0));
        assert_eq!(parallel.free_count() + parallel.occupied_count(), 301 * 299);
    }
}
