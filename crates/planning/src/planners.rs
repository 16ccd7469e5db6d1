//! The planners by name, on one problem type: what `linkwork plan` runs. A box world (a point
//! robot among closed axis-aligned boxes) is planned by the visibility graph (in the plane),
//! a uniform grid or a 2ᵈ-tree of cells, or RRT-Connect; every planner returns a [`Plan`] whose
//! path passed the problem's dense re-check, or no path.

use linkwork_geometry::nalgebra::Point2;

use crate::cells::Decomposition;
use crate::error::{Error, Result};
use crate::polygon::ConvexPolygon;
use crate::rrt::{Plan, PlanOptions, rrt_connect};
use crate::space::{BoxWorld, Problem};
use crate::visibility::PolygonWorld;

/// A planner of [`plan_box_world`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlannerKind {
    /// The visibility graph (tangent graph) and A*: the exact shortest path, in the plane.
    Visibility,
    /// A uniform grid of cells and A* through the EMPTY ones.
    Grid,
    /// A quadtree (octree, 2ᵈ-tree) of cells and A* through the EMPTY ones.
    Quadtree,
    /// RRT-Connect with shortcutting.
    RrtConnect,
}

/// The planners by their names in `linkwork plan --planner`.
pub const PLANNERS: [(&str, PlannerKind); 4] = [
    ("visibility", PlannerKind::Visibility),
    ("grid", PlannerKind::Grid),
    ("quadtree", PlannerKind::Quadtree),
    ("rrt-connect", PlannerKind::RrtConnect),
];

impl PlannerKind {
    /// The planner named `name` (see [`PLANNERS`]).
    ///
    /// # Errors
    /// [`Error::Invalid`] for an unknown name, listing the known ones.
    pub fn from_name(name: &str) -> Result<Self> {
        PLANNERS.iter().find(|(n, _)| *n == name).map(|(_, k)| *k).ok_or_else(|| {
            let known: Vec<&str> = PLANNERS.iter().map(|(n, _)| *n).collect();
            Error::Invalid {
                what: "planner".into(),
                reason: format!("unknown planner \"{name}\"; known: {}", known.join(", ")),
            }
        })
    }

    /// The planner's name.
    pub fn name(self) -> &'static str {
        PLANNERS.iter().find(|(_, k)| *k == self).map_or("?", |(n, _)| n)
    }
}

/// The settings of the named planners.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerSettings {
    /// The sampling planners' options (seed, range, limits, shortcutting).
    pub sampling: PlanOptions,
    /// Cells per axis of the uniform grid.
    pub grid_cells: usize,
    /// Depth of the 2ᵈ-tree.
    pub tree_depth: u32,
    /// The notes' smoothness weight `w_f` of A* on graphs (cost per radian of turning).
    pub smoothness: f64,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            sampling: PlanOptions::default(),
            grid_cells: 128,
            tree_depth: 10,
            smoothness: 0.0,
        }
    }
}

/// Plans `problem` with `kind`.
///
/// The visibility graph needs a plane (dimension 2). Its corners are the boxes' corners moved
/// out by 1e-9 of the bounds' diagonal, because the boxes are closed (a path through a corner
/// would touch the box); corners outside the bounds are left out. Its path is the exact
/// shortest one to within that margin.
///
/// # Errors
/// [`Error::Invalid`] for the visibility graph on a problem that is not planar, or a grid or a
/// tree with too many cells.
pub fn plan_box_world(
    problem: &Problem<BoxWorld>,
    kind: PlannerKind,
    settings: &PlannerSettings,
) -> Result<Plan> {
    let bounds = problem.bounds();
    match kind {
        PlannerKind::RrtConnect => Ok(rrt_connect(problem, &settings.sampling)),
        PlannerKind::Grid => {
            Ok(Decomposition::grid(bounds, problem.validity(), settings.grid_cells)?
                .plan(problem, settings.smoothness))
        }
        PlannerKind::Quadtree => {
            Ok(Decomposition::tree(bounds, problem.validity(), settings.tree_depth)?
                .plan(problem, settings.smoothness))
        }
        PlannerKind::Visibility => {
            if problem.dimension() != 2 {
                return Err(Error::Invalid {
                    what: "planner visibility".into(),
                    reason: format!(
                        "the visibility graph plans in the plane; this problem has {} dimensions",
                        problem.dimension()
                    ),
                });
            }
            let margin = 1e-9 * bounds.diagonal();
            let mut world = PolygonWorld::new().within(
                Point2::new(bounds.lo()[0], bounds.lo()[1]),
                Point2::new(bounds.hi()[0], bounds.hi()[1]),
            );
            for (name, o) in problem.validity().obstacles() {
                let rect = ConvexPolygon::rectangle(
                    Point2::new(o.lo()[0] - margin, o.lo()[1] - margin),
                    Point2::new(o.hi()[0] + margin, o.hi()[1] + margin),
                )?;
                world = world.with_obstacle(name.clone(), rect)?;
            }
            let (s, g) = (problem.start(), problem.goal());
            // An endpoint within the margin of a box is inside its inflated rectangle: not solved.
            Ok(match world.shortest_path(&Point2::new(s[0], s[1]), &Point2::new(g[0], g[1])) {
                Ok(Some((path, _))) => Plan::unsolved("")
                    .checked(problem, path.iter().map(|p| vec![p.x, p.y]).collect()),
                Ok(None) => Plan::unsolved("the goal cannot be reached"),
                Err(_) => {
                    Plan::unsolved("the start or the goal is within 1e-9 of the diagonal of a box")
                }
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::{AxisBox, DEFAULT_RESOLUTION};

    fn room() -> Problem<BoxWorld> {
        let b = |lo: [f64; 2], hi: [f64; 2]| AxisBox::new("box", lo.to_vec(), hi.to_vec()).unwrap();
        let world = BoxWorld::new(2)
            .with_obstacle("lower", b([4.9, 0.0], [5.1, 5.0]))
            .unwrap()
            .with_obstacle("upper", b([4.9, 5.5], [5.1, 10.0]))
            .unwrap()
            .with_obstacle("crate", b([2.0, 6.0], [3.5, 8.5]))
            .unwrap();
        Problem::new(
            b([0.0, 0.0], [10.0, 10.0]),
            world,
            vec![1.0, 9.0],
            vec![9.0, 1.0],
            DEFAULT_RESOLUTION,
        )
        .unwrap()
    }

    #[test]
    fn every_planner_solves_the_room_and_the_visibility_graph_is_shortest() {
        let p = room();
        let settings = PlannerSettings::default();
        let mut lengths = Vec::new();
        for (name, kind) in PLANNERS {
            assert_eq!(PlannerKind::from_name(name).unwrap(), kind);
            assert_eq!(kind.name(), name);
            let plan = plan_box_world(&p, kind, &settings).unwrap();
            assert!(plan.solved && p.path_valid(&plan.path), "{name}: {plan:?}");
            lengths.push((name, plan.length));
        }
        // The exact optimum among the boxes as polygons (no margin): the visibility planner is
        // within the margin of it, and no planner is shorter.
        let mut polygons = PolygonWorld::new();
        for (name, o) in p.validity().obstacles() {
            let r = ConvexPolygon::rectangle(
                Point2::new(o.lo()[0], o.lo()[1]),
                Point2::new(o.hi()[0], o.hi()[1]),
            )
            .unwrap();
            polygons = polygons.with_obstacle(name.clone(), r).unwrap();
        }
        let exact = polygons
            .shortest_path(&Point2::new(1.0, 9.0), &Point2::new(9.0, 1.0))
            .unwrap()
            .unwrap()
            .1
            .length;
        let visibility = lengths[0].1;
        assert!((visibility - exact).abs() < 1e-6, "{visibility} vs {exact}");
        for (name, l) in &lengths {
            assert!(*l >= visibility - 1e-9, "{name} {l} shorter than the optimum {visibility}");
        }
        assert!(
            PlannerKind::from_name("rrt-star")
                .unwrap_err()
                .to_string()
                .contains("known: visibility, grid")
        );
    }
}
