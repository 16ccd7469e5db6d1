//! Transform equations as a graph of named frames joined by known transforms (RCCL's position
//! equations); the notes' product form `Z·T6·E = B·G` is
//! [`TransformEquation`](crate::TransformEquation).
//!
//! A [`FrameGraph`] holds frames as nodes and transforms `X_parent_child` as edges; edges can be
//! walked either way (the inverse is used backwards). It answers the pose between any two
//! connected frames, checks that every closed loop of known transforms closes, and solves a
//! closed chain for its one unknown transform. The graph allocates; it is a set-up tool, not a
//! hot-path one.
//!
//! The notes' grasp: world W, manipulator base M, manipulator end T, end effector E and object O,
//! with `Z = X_WM`, `T6 = X_MT`, `E = X_TE`, `B = X_WO`, `G = X_OE`. Both descriptions of the end
//! effector must agree, `Z·T6·E = B·G`, hence `T6 = Z⁻¹·B·G·E⁻¹` and `B = Z·T6·E·G⁻¹`:
//!
//! ```
//! use linkwork_geometry::{FrameGraph, Pose, rotation::rot_z};
//! # fn main() -> Result<(), linkwork_geometry::Error> {
//! let z = Pose::translation_xyz(0.0, 0.0, 0.5);
//! let e = Pose::translation_xyz(0.0, 0.0, 0.1);
//! let b = Pose::new(rot_z(0.3), [0.6, 0.2, 0.0].into());
//! let g = Pose::new(rot_z(3.0), [0.0, 0.0, 0.2].into());
//! let mut graph = FrameGraph::new();
//! graph.add_transform("world", "base", z)?;
//! graph.add_transform("end", "tool", e)?;
//! graph.add_transform("world", "object", b)?;
//! graph.add_transform("object", "tool", g)?;
//! graph.add_unknown("base", "end")?;
//! let t6 = graph.solve()?;
//! let expected = z.inverse() * b * g * e.inverse();
//! assert!(t6.pose.distance(&expected).0 < 1e-12);
//! # Ok(()) }
//! ```

use std::collections::{BTreeMap, VecDeque};

use crate::error::{Error, Result};
use crate::pose::Pose;

fn ensure_pose_finite(what: &str, pose: &Pose) -> Result<()> {
    let values = pose.rotation.matrix().iter().chain(pose.translation.iter());
    match values.copied().find(|v| !v.is_finite()) {
        Some(v) => Err(Error::NotFinite { what: what.to_owned(), value: v }),
        None => Ok(()),
    }
}

/// Allowed loop residual: a closed loop of transforms must return to its start within these
/// bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopTolerance {
    /// Translation, m.
    pub translation: f64,
    /// Rotation angle, rad.
    pub rotation: f64,
}

impl Default for LoopTolerance {
    /// 1 µm and 1 µrad: loose enough for transforms typed with six digits.
    fn default() -> Self {
        LoopTolerance { translation: 1e-6, rotation: 1e-6 }
    }
}

/// How far a loop of transforms is from closing: the pose of the loop's end in its start frame,
/// as a translation distance and a rotation angle.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Residual {
    /// Translation, m.
    pub translation: f64,
    /// Rotation angle, rad.
    pub rotation: f64,
}

impl Residual {
    /// The larger of two residuals, part by part; NaN wins (`f64::max` would drop it and report
    /// an overflowed loop as closed).
    fn max(self, other: Residual) -> Residual {
        let worst = |a: f64, b: f64| if a.is_nan() || b.is_nan() { f64::NAN } else { a.max(b) };
        Residual {
            translation: worst(self.translation, other.translation),
            rotation: worst(self.rotation, other.rotation),
        }
    }

    pub(crate) fn between(a: &Pose, b: &Pose) -> Residual {
        let (translation, rotation) = a.distance(b);
        Residual { translation, rotation }
    }

    fn within(&self, tol: &LoopTolerance) -> bool {
        self.translation <= tol.translation && self.rotation <= tol.rotation
    }
}

/// The solved unknown of a [`FrameGraph`].
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Parent frame of the unknown transform.
    pub parent: String,
    /// Child frame of the unknown transform.
    pub child: String,
    /// `X_parent_child`.
    pub pose: Pose,
    /// The frames of the chain of known transforms used, from parent to child.
    pub path: Vec<String>,
    /// The worst residual over every closed loop of the graph, the solved one included (there it
    /// measures round-off).
    pub residual: Residual,
}

#[derive(Clone, Debug)]
struct Edge {
    parent: usize,
    child: usize,
    pose: Option<Pose>,
}

/// A graph of named frames and the transforms between them. See the [module docs](self).
#[derive(Clone, Debug, Default)]
pub struct FrameGraph {
    names: Vec<String>,
    index: BTreeMap<String, usize>,
    edges: Vec<Edge>,
}

/// A spanning forest of the known transforms, with every frame's pose in its tree's root.
struct Forest {
    root: Vec<usize>,
    /// `(parent frame, edge)` towards the root; `None` for roots.
    up: Vec<Option<(usize, usize)>>,
    depth: Vec<usize>,
    pose_in_root: Vec<Pose>,
}

impl FrameGraph {
    /// An empty graph.
    pub fn new() -> Self {
        FrameGraph::default()
    }

    /// Adds a frame with no transform yet (frames are also added by the transforms that name
    /// them). Adding a known frame does nothing.
    pub fn add_frame(&mut self, name: &str) {
        self.frame_index(name);
    }

    fn frame_index(&mut self, name: &str) -> usize {
        if let Some(&i) = self.index.get(name) {
            return i;
        }
        self.names.push(name.to_owned());
        self.index.insert(name.to_owned(), self.names.len() - 1);
        self.names.len() - 1
    }

    fn add_edge(&mut self, parent: &str, child: &str, pose: Option<Pose>) -> Result<()> {
        if parent == child {
            return Err(Error::SelfTransform(parent.to_owned()));
        }
        let (p, c) = (self.frame_index(parent), self.frame_index(child));
        let duplicate = self
            .edges
            .iter()
            .any(|e| (e.parent == p && e.child == c) || (e.parent == c && e.child == p));
        if duplicate {
            return Err(Error::DuplicateTransform {
                parent: parent.to_owned(),
                child: child.to_owned(),
            });
        }
        self.edges.push(Edge { parent: p, child: c, pose });
        Ok(())
    }

    /// Adds the known transform `X_parent_child` (the pose of `child` in `parent`).
    ///
    /// # Errors
    /// [`Error::SelfTransform`] if both names are equal, [`Error::DuplicateTransform`] if a
    /// transform between the two frames (either way) exists already, [`Error::NotFinite`] for a
    /// pose with a NaN or infinite entry.
    pub fn add_transform(&mut self, parent: &str, child: &str, x_parent_child: Pose) -> Result<()> {
        ensure_pose_finite(&format!("transform {parent}→{child}"), &x_parent_child)?;
        self.add_edge(parent, child, Some(x_parent_child))
    }

    /// Adds the unknown transform `X_parent_child` that [`solve`](Self::solve) will determine.
    ///
    /// # Errors
    /// As [`add_transform`](Self::add_transform).
    pub fn add_unknown(&mut self, parent: &str, child: &str) -> Result<()> {
        self.add_edge(parent, child, None)
    }

    /// The frame names, in the order they were first mentioned.
    pub fn frames(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(String::as_str)
    }

    fn lookup(&self, name: &str) -> Result<usize> {
        self.index.get(name).copied().ok_or_else(|| Error::UnknownFrame(name.to_owned()))
    }

    fn forest(&self) -> Forest {
        let n = self.names.len();
        let mut adjacent = vec![Vec::new(); n];
        for (k, e) in self.edges.iter().enumerate() {
            if e.pose.is_some() {
                adjacent[e.parent].push((e.child, k));
                adjacent[e.child].push((e.parent, k));
            }
        }
        let mut forest = Forest {
            root: vec![usize::MAX; n],
            up: vec![None; n],
            depth: vec![0; n],
            pose_in_root: vec![Pose::identity(); n],
        };
        let mut queue = VecDeque::new();
        for start in 0..n {
            if forest.root[start] != usize::MAX {
                continue;
            }
            forest.root[start] = start;
            queue.push_back(start);
            while let Some(f) = queue.pop_front() {
                for &(g, k) in &adjacent[f] {
                    if forest.root[g] != usize::MAX {
                        continue;
                    }
                    let e = &self.edges[k];
                    let x = e.pose.unwrap_or_default();
                    // Walking f → g along the edge, forwards or backwards.
                    let x_fg = if e.parent == f { x } else { x.inverse() };
                    forest.root[g] = forest.root[start];
                    forest.up[g] = Some((f, k));
                    forest.depth[g] = forest.depth[f] + 1;
                    forest.pose_in_root[g] = forest.pose_in_root[f] * x_fg;
                    queue.push_back(g);
                }
            }
        }
        forest
    }

    /// Frames on the tree path from `a` to `b` (both included).
    fn tree_path(&self, forest: &Forest, a: usize, b: usize) -> Vec<usize> {
        let (mut x, mut y) = (a, b);
        let (mut from_a, mut from_b) = (vec![a], vec![b]);
        while forest.depth[x] > forest.depth[y] {
            x = forest.up[x].map_or(x, |u| u.0);
            from_a.push(x);
        }
        while forest.depth[y] > forest.depth[x] {
            y = forest.up[y].map_or(y, |u| u.0);
            from_b.push(y);
        }
        while x != y {
            x = forest.up[x].map_or(x, |u| u.0);
            y = forest.up[y].map_or(y, |u| u.0);
            from_a.push(x);
            from_b.push(y);
        }
        from_b.pop();
        from_a.extend(from_b.into_iter().rev());
        from_a
    }

    fn names_of(&self, frames: &[usize]) -> Vec<String> {
        frames.iter().map(|&i| self.names[i].clone()).collect()
    }

    /// `X_from_to`: the pose of frame `to` in frame `from`, composed along known transforms.
    ///
    /// If several chains join the frames, one is used; [`check_loops`](Self::check_loops) tells
    /// whether they agree.
    ///
    /// # Errors
    /// [`Error::UnknownFrame`], or [`Error::Disconnected`] if no chain of known transforms joins
    /// the two frames.
    pub fn pose(&self, from: &str, to: &str) -> Result<Pose> {
        let (a, b) = (self.lookup(from)?, self.lookup(to)?);
        if a == b {
            return Ok(Pose::identity());
        }
        let forest = self.forest();
        if forest.root[a] != forest.root[b] {
            return Err(Error::Disconnected { from: from.to_owned(), to: to.to_owned() });
        }
        Ok(forest.pose_in_root[a].inverse_mul(&forest.pose_in_root[b]))
    }

    fn loop_residuals(&self, forest: &Forest, tol: &LoopTolerance) -> Result<Residual> {
        let mut worst = Residual::default();
        for (k, e) in self.edges.iter().enumerate() {
            let Some(x) = e.pose else { continue };
            let in_tree = forest.up[e.child].is_some_and(|u| u.1 == k)
                || forest.up[e.parent].is_some_and(|u| u.1 == k);
            if in_tree {
                continue;
            }
            let predicted =
                forest.pose_in_root[e.parent].inverse_mul(&forest.pose_in_root[e.child]);
            let r = Residual::between(&predicted, &x);
            if !r.within(tol) {
                let mut frames = self.names_of(&self.tree_path(forest, e.child, e.parent));
                frames.push(self.names[e.child].clone());
                return Err(Error::InconsistentLoop {
                    frames,
                    translation: r.translation,
                    rotation: r.rotation,
                    translation_tolerance: tol.translation,
                    rotation_tolerance: tol.rotation,
                });
            }
            worst = worst.max(r);
        }
        Ok(worst)
    }

    /// Checks that every closed loop of known transforms closes within `tolerance` and returns
    /// the worst residual (zero when there is no loop).
    ///
    /// # Errors
    /// [`Error::InconsistentLoop`] naming the frames of the first loop that does not close.
    pub fn check_loops(&self, tolerance: &LoopTolerance) -> Result<Residual> {
        self.loop_residuals(&self.forest(), tolerance)
    }

    /// Solves for the one unknown transform with the default [`LoopTolerance`].
    ///
    /// # Errors
    /// See [`solve_with_tolerance`](Self::solve_with_tolerance).
    pub fn solve(&self) -> Result<Solution> {
        self.solve_with_tolerance(&LoopTolerance::default())
    }

    /// Solves for the one unknown transform `X_parent_child` through the known transforms.
    ///
    /// # Errors
    /// [`Error::NoUnknown`], [`Error::TooManyUnknowns`] (naming them), [`Error::InconsistentLoop`]
    /// if the known transforms over-determine a loop that does not close, and
    /// [`Error::Disconnected`] if the unknown's frames are not joined by known transforms.
    pub fn solve_with_tolerance(&self, tolerance: &LoopTolerance) -> Result<Solution> {
        let unknowns: Vec<&Edge> = self.edges.iter().filter(|e| e.pose.is_none()).collect();
        let edge = match unknowns.as_slice() {
            [] => return Err(Error::NoUnknown),
            [one] => *one,
            many => {
                let unknowns = many
                    .iter()
                    .map(|e| format!("{}→{}", self.names[e.parent], self.names[e.child]))
                    .collect();
                return Err(Error::TooManyUnknowns { unknowns });
            }
        };
        let forest = self.forest();
        let residual = self.loop_residuals(&forest, tolerance)?;
        let (p, c) = (edge.parent, edge.child);
        if forest.root[p] != forest.root[c] {
            return Err(Error::Disconnected {
                from: self.names[p].clone(),
                to: self.names[c].clone(),
            });
        }
        let pose = forest.pose_in_root[p].inverse_mul(&forest.pose_in_root[c]);
        // Finite inputs can still overflow when composed (translations near f64::MAX).
        ensure_pose_finite("solved transform", &pose)?;
        let path = self.tree_path(&forest, p, c);
        // Round-off closure of the solved loop: walk it edge by edge, back to the parent.
        let mut around = pose;
        for w in path.windows(2).rev() {
            let (from, to) = (w[1], w[0]);
            let e = self.edges.iter().find(|e| {
                e.pose.is_some()
                    && ((e.parent == from && e.child == to) || (e.parent == to && e.child == from))
            });
            if let Some(e) = e {
                let x = e.pose.unwrap_or_default();
                around = around * if e.parent == from { x } else { x.inverse() };
            }
        }
        let closure = Residual::between(&Pose::identity(), &around);
        Ok(Solution {
            parent: self.names[p].clone(),
            child: self.names[c].clone(),
            pose,
            path: self.names_of(&path),
            residual: residual.max(closure),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::Rng;
    use crate::transform_equation::TransformEquation;
    use approx::assert_abs_diff_eq;

    fn grasp(rng: &mut Rng) -> [Pose; 5] {
        // Z, T6, E, B, G with Z·T6·E = B·G: G is chosen to close the loop.
        let (z, t6, e, b) = (rng.pose(1.0), rng.pose(1.0), rng.pose(0.2), rng.pose(1.0));
        let g = b.inverse() * z * t6 * e;
        [z, t6, e, b, g]
    }

    #[test]
    fn the_grasp_equation_solved_for_t6_and_for_b() {
        let mut rng = Rng::seed_from_u64(101);
        for _ in 0..10_000 {
            // Random Z, E, B, G: T6 = Z⁻¹·B·G·E⁻¹ …
            let (z, e, b, g) = (rng.pose(1.0), rng.pose(0.2), rng.pose(1.0), rng.pose(0.3));
            let mut graph = FrameGraph::new();
            graph.add_transform("world", "base", z).unwrap();
            graph.add_unknown("base", "end").unwrap();
            graph.add_transform("end", "effector", e).unwrap();
            graph.add_transform("world", "object", b).unwrap();
            graph.add_transform("object", "effector", g).unwrap();
            let s = graph.solve().unwrap();
            let t6 = z.inverse() * b * g * e.inverse();
            assert_abs_diff_eq!(s.pose, t6, epsilon = 1e-12);
            assert_abs_diff_eq!(z * s.pose * e, b * g, epsilon = 1e-12);
            assert!(s.residual.translation < 1e-12 && s.residual.rotation < 1e-12);
            assert_eq!(s.path, ["base", "world", "object", "effector", "end"]);
            // … and back: B = Z·T6·E·G⁻¹ recovers the object, with the product form.
            let mut eq = TransformEquation::new(&["Z", "T6", "E"], &["B", "G"]).unwrap();
            for (n, x) in [("Z", z), ("T6", s.pose), ("E", e), ("G", g)] {
                eq.set(n, x).unwrap();
            }
            let (name, solved_b) = eq.solve().unwrap();
            assert_eq!(name, "B");
            assert_abs_diff_eq!(solved_b, z * s.pose * e * g.inverse(), epsilon = 1e-12);
            assert_abs_diff_eq!(solved_b, b, epsilon = 1e-11);
            eq.set("B", solved_b).unwrap();
            let r = eq.residual().unwrap();
            assert!(r.translation < 1e-12 && r.rotation < 1e-12);
            // The same T6 from the product form.
            let mut eq = TransformEquation::new(&["Z", "T6", "E"], &["B", "G"]).unwrap();
            for (n, x) in [("Z", z), ("E", e), ("B", b), ("G", g)] {
                eq.set(n, x).unwrap();
            }
            assert_abs_diff_eq!(eq.solve().unwrap().1, t6, epsilon = 1e-12);
        }
    }

    #[test]
    fn poses_between_connected_frames_walk_edges_both_ways() {
        let mut rng = Rng::seed_from_u64(102);
        let [z, t6, e, b, _] = grasp(&mut rng);
        let mut graph = FrameGraph::new();
        graph.add_transform("world", "base", z).unwrap();
        graph.add_transform("base", "end", t6).unwrap();
        graph.add_transform("end", "effector", e).unwrap();
        graph.add_transform("world", "object", b).unwrap();
        assert_abs_diff_eq!(
            graph.pose("object", "effector").unwrap(),
            b.inverse() * z * t6 * e,
            epsilon = 1e-12
        );
        assert_abs_diff_eq!(
            graph.pose("effector", "world").unwrap(),
            (z * t6 * e).inverse(),
            epsilon = 1e-12
        );
        assert_eq!(graph.pose("base", "base").unwrap(), Pose::identity());
        graph.add_frame("camera");
        assert_eq!(
            graph.pose("camera", "world").unwrap_err(),
            Error::Disconnected { from: "camera".into(), to: "world".into() }
        );
        assert_eq!(graph.pose("moon", "world").unwrap_err(), Error::UnknownFrame("moon".into()));
        assert_eq!(
            graph.frames().collect::<Vec<_>>(),
            ["world", "base", "end", "effector", "object", "camera"]
        );
    }

    #[test]
    fn an_over_determined_loop_must_close() {
        let mut rng = Rng::seed_from_u64(103);
        let [z, t6, e, b, g] = grasp(&mut rng);
        let build = |g: Pose| {
            let mut graph = FrameGraph::new();
            graph.add_transform("world", "base", z).unwrap();
            graph.add_transform("base", "end", t6).unwrap();
            graph.add_transform("end", "effector", e).unwrap();
            graph.add_transform("world", "object", b).unwrap();
            graph.add_transform("object", "effector", g).unwrap();
            graph.add_transform("world", "camera", Pose::identity()).unwrap();
            graph.add_unknown("camera", "object").unwrap();
            graph
        };
        // Consistent: solved, residual is round-off.
        let s = build(g).solve().unwrap();
        assert_abs_diff_eq!(s.pose, b, epsilon = 1e-12);
        assert!(s.residual.translation < 1e-12);
        // 1 mm off: the loop is named with its residual.
        let off = Pose::translation_xyz(0.001, 0.0, 0.0) * g;
        match build(off).solve().unwrap_err() {
            Error::InconsistentLoop { frames, translation, .. } => {
                assert_eq!(frames.first(), frames.last());
                assert_eq!(frames.len(), 6, "{frames:?}");
                assert!((translation - 0.001).abs() < 1e-12, "{translation}");
            }
            other => panic!("{other:?}"),
        }
        let loose = LoopTolerance { translation: 0.01, rotation: 0.01 };
        let s = build(off).solve_with_tolerance(&loose).unwrap();
        assert!(s.residual.translation > 1e-4);
        assert!(build(off).check_loops(&LoopTolerance::default()).is_err());
    }

    #[test]
    fn unknown_counts_and_structure_errors() {
        let mut graph = FrameGraph::new();
        graph.add_transform("a", "b", Pose::identity()).unwrap();
        assert_eq!(graph.solve().unwrap_err(), Error::NoUnknown);
        graph.add_unknown("b", "c").unwrap();
        assert_eq!(
            graph.solve().unwrap_err(),
            Error::Disconnected { from: "b".into(), to: "c".into() }
        );
        graph.add_unknown("c", "d").unwrap();
        let err = graph.solve().unwrap_err();
        assert_eq!(
            err.to_string(),
            "the transform equation has 2 unknown transforms (b→c, c→d); exactly one can be solved for"
        );
        assert_eq!(
            graph.add_transform("b", "a", Pose::identity()).unwrap_err(),
            Error::DuplicateTransform { parent: "b".into(), child: "a".into() }
        );
        assert_eq!(graph.add_unknown("x", "x").unwrap_err(), Error::SelfTransform("x".into()));
        let nan = Pose::translation_xyz(f64::NAN, 0.0, 0.0);
        let err = graph.add_transform("p", "q", nan).unwrap_err().to_string();
        assert_eq!(err, "transform p→q is not finite: NaN");
        // Composition that overflows is an error, not a NaN reported as a closed loop.
        let mut far = FrameGraph::new();
        far.add_transform("a", "b", Pose::translation_xyz(1e308, 0.0, 0.0)).unwrap();
        far.add_transform("b", "c", Pose::translation_xyz(1e308, 0.0, 0.0)).unwrap();
        far.add_unknown("a", "c").unwrap();
        assert!(matches!(far.solve(), Err(Error::NotFinite { .. })));
        let nan_residual =
            Residual { translation: f64::NAN, rotation: 0.0 }.max(Residual::default());
        assert!(nan_residual.translation.is_nan());
        let eq_err = |l: &[&str], r: &[&str]| TransformEquation::new(l, r).unwrap_err().to_string();
        assert_eq!(
            eq_err(&[], &["B"]),
            "invalid transform equation: each side needs at least one factor"
        );
        assert_eq!(
            eq_err(&["Z", "B"], &["B"]),
            "invalid transform equation: factor \"B\" appears twice"
        );
        let mut eq = TransformEquation::new(&["Z", "T6"], &["B"]).unwrap();
        assert!(eq.set("Q", Pose::identity()).is_err());
        assert!(matches!(eq.solve(), Err(Error::TooManyUnknowns { .. })));
        assert!(eq.residual().is_err());
    }
}
