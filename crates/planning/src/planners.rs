//! The planners by name, on one problem type: what `linkwork plan` runs. A box world (a point
//! robot among closed axis-aligned boxes) is planned by the visibility graph, the exact
//! trapezoidal or cylindrical decomposition or the Voronoi retraction (in the plane), a uniform
//! grid or a 2ᵈ-tree of cells, a potential field, or the sampling planners; every planner
//! returns a [`Plan`] whose path passed the problem's dense re-check, or no path.

use linkwork_geometry::nalgebra::Point2;

use crate::cells::{Decomposition, Occupancy};
use crate::error::{Error, Result};
use crate::graph::Graph;
use crate::polygon::ConvexPolygon;
use crate::potential::{DescentOptions, Escape, PotentialField, RandomWalk, plan_potential};
use crate::prm::{PrmOptions, Sampler, lazy_prm, prm};
use crate::rrt::{Plan, PlanOptions, rrt_connect};
use crate::rrt_star::{RrtOptions, rrt, rrt_star};
use crate::space::{BoxWorld, Problem, StateValidity};
use crate::trapezoid::ExactDecomposition;
use crate::visibility::PolygonWorld;
use crate::voronoi::VoronoiRoadmap;

/// A planner of [`plan_box_world`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlannerKind {
    /// The visibility graph (tangent graph) and A*: the exact shortest path, in the plane.
    Visibility,
    /// A uniform grid of cells and A* through the EMPTY ones.
    Grid,
    /// A quadtree (octree, 2ᵈ-tree) of cells and A* through the EMPTY ones.
    Quadtree,
    /// The exact trapezoidal (vertical) decomposition and A* on its connectivity graph, in the
    /// plane.
    Trapezoidal,
    /// The exact cylindrical decomposition and A* on its connectivity graph, in the plane.
    Cylindrical,
    /// The Voronoi retraction: A* along the generalised Voronoi diagram, in the plane.
    Voronoi,
    /// The potential field, escaping local minima by a navigation function (up to 3
    /// dimensions) or random walks (more).
    Potential,
    /// A probabilistic roadmap (PRM*, levels coarse to fine) of uniform samples.
    Prm,
    /// A probabilistic roadmap whose edges are checked only when a path uses them.
    LazyPrm,
    /// A probabilistic roadmap of Gaussian (obstacle-aware) samples.
    PrmGaussian,
    /// A probabilistic roadmap of bridge-test samples (narrow passages).
    PrmBridge,
    /// RRT: one tree with goal bias.
    Rrt,
    /// RRT*: the tree rewired towards the shortest path.
    RrtStar,
    /// RRT-Connect with shortcutting.
    RrtConnect,
}

/// The planners by their names in `linkwork plan --planner`.
pub const PLANNERS: [(&str, PlannerKind); 14] = [
    ("visibility", PlannerKind::Visibility),
    ("grid", PlannerKind::Grid),
    ("quadtree", PlannerKind::Quadtree),
    ("trapezoidal", PlannerKind::Trapezoidal),
    ("cylindrical", PlannerKind::Cylindrical),
    ("voronoi", PlannerKind::Voronoi),
    ("potential", PlannerKind::Potential),
    ("prm", PlannerKind::Prm),
    ("lazy-prm", PlannerKind::LazyPrm),
    ("prm-gaussian", PlannerKind::PrmGaussian),
    ("prm-bridge", PlannerKind::PrmBridge),
    ("rrt", PlannerKind::Rrt),
    ("rrt-star", PlannerKind::RrtStar),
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

    /// Whether it is a sampling planner (PRM, RRT and their kin), which plans any
    /// [`StateValidity`] ([`plan_sampling`]); the others plan box worlds.
    pub fn is_sampling(self) -> bool {
        matches!(
            self,
            PlannerKind::Prm
                | PlannerKind::LazyPrm
                | PlannerKind::PrmGaussian
                | PlannerKind::PrmBridge
                | PlannerKind::Rrt
                | PlannerKind::RrtStar
                | PlannerKind::RrtConnect
        )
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
    /// RRT's and RRT*'s goal bias, near radius and improvement budget.
    pub rrt: RrtOptions,
    /// The Gaussian and bridge samplers' σ, as a fraction of the bounds' diagonal.
    pub sigma: f64,
    /// Cells per axis of the uniform grid.
    pub grid_cells: usize,
    /// Depth of the 2ᵈ-tree.
    pub tree_depth: u32,
    /// The notes' smoothness weight `w_f` of A* on graphs (cost per radian of turning).
    pub smoothness: f64,
    /// The Voronoi retraction's spacing of boundary samples, as a fraction of the bounds'
    /// diagonal (a passage narrower than about ten spacings may be missed).
    pub voronoi_spacing: f64,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            sampling: PlanOptions::default(),
            rrt: RrtOptions::default(),
            sigma: 0.01,
            grid_cells: 128,
            tree_depth: 10,
            smoothness: 0.0,
            voronoi_spacing: 0.002,
        }
    }
}

/// Plans `problem` with `kind`.
///
/// The visibility graph, the exact decompositions and the Voronoi retraction need a plane
/// (dimension 2). They see the boxes as rectangles moved out by 1e-9 of the bounds' diagonal,
/// because the boxes are closed (a path through a corner would touch the box); the visibility
/// graph's path is the exact shortest one to within that margin. The potential field's gains
/// scale with the bounds' diagonal `D`: attraction κ = 1, influence ρ0 = 0.05·D, repulsion
/// η = D·ρ0³/8 (the repulsion at ρ0/2 balances the attraction from D/2 away), steps of 0.005·D.
///
/// # Errors
/// [`Error::Invalid`] for a planar planner on a problem that is not planar, a grid or a tree
/// with too many cells, a Voronoi spacing outside (0, 1] or one too fine for the world.
pub fn plan_box_world(
    problem: &Problem<BoxWorld>,
    kind: PlannerKind,
    settings: &PlannerSettings,
) -> Result<Plan> {
    let bounds = problem.bounds();
    // The obstacle-aware samplers draw a quarter of their candidates uniformly (a hybrid: a
    // pure bridge test leaves the open space around the start and the goal empty).
    if kind.is_sampling() {
        return plan_sampling(problem, kind, settings);
    }
    match kind {
        PlannerKind::Grid => {
            Ok(Decomposition::grid(bounds, problem.validity(), settings.grid_cells)?
                .plan(problem, settings.smoothness))
        }
        PlannerKind::Quadtree => {
            Ok(Decomposition::tree(bounds, problem.validity(), settings.tree_depth)?
                .plan(problem, settings.smoothness))
        }
        PlannerKind::Visibility => {
            let world = polygon_world(problem, "visibility")?;
            let (s, g) = (problem.start(), problem.goal());
            // An endpoint within the margin of a box is inside its inflated rectangle: not solved.
            Ok(match world.shortest_path(&Point2::new(s[0], s[1]), &Point2::new(g[0], g[1])) {
                Ok(Some((path, _))) => Plan::unsolved("")
                    .checked(problem, path.iter().map(|p| vec![p.x, p.y]).collect()),
                Ok(None) => Plan::unsolved("the goal cannot be reached"),
                Err(_) => Plan::unsolved(NEAR_A_BOX),
            })
        }
        PlannerKind::Trapezoidal | PlannerKind::Cylindrical => {
            let world = polygon_world(problem, kind.name())?;
            let cells = if kind == PlannerKind::Trapezoidal {
                ExactDecomposition::trapezoidal(&world)?
            } else {
                ExactDecomposition::cylindrical(&world)?
            };
            Ok(cells.plan_problem(problem, settings.smoothness).unwrap_or_else(|e| match e {
                Error::InvalidEndpoint { .. } => Plan::unsolved(NEAR_A_BOX),
                _ => Plan::unsolved("the decomposition failed"),
            }))
        }
        PlannerKind::Voronoi => {
            let world = polygon_world(problem, "voronoi")?;
            let spacing = settings.voronoi_spacing;
            if !(spacing > 0.0 && spacing <= 1.0) {
                return Err(Error::Invalid {
                    what: "voronoi spacing".into(),
                    reason: format!("must be in (0, 1] (of the diagonal), got {spacing}"),
                });
            }
            let roadmap = VoronoiRoadmap::new(&world, spacing * bounds.diagonal())?;
            let (s, g) = (problem.start(), problem.goal());
            Ok(
                match roadmap.plan(
                    &Point2::new(s[0], s[1]),
                    &Point2::new(g[0], g[1]),
                    settings.smoothness,
                ) {
                    Ok(v) if v.plan.solved => Plan::unsolved("").checked(problem, v.plan.path),
                    Ok(v) => v.plan,
                    Err(Error::InvalidEndpoint { .. }) => Plan::unsolved(NEAR_A_BOX),
                    Err(e) => return Err(e),
                },
            )
        }
        PlannerKind::Potential => {
            let d = bounds.diagonal();
            let influence = 0.05 * d;
            // Repulsion balancing the attraction from half the diagonal away at half the
            // influence distance: η·4/ρ0³ = κ·D/2.
            let field = PotentialField::new(1.0, d * influence.powi(3) / 8.0, influence)?;
            let escape = if problem.dimension() <= 3 {
                Escape::NavigationFunction { cells_per_axis: settings.grid_cells }
            } else {
                Escape::RandomWalk(RandomWalk { step: 0.02 * d, ..RandomWalk::default() })
            };
            let options = DescentOptions {
                step: 0.005 * d,
                goal_tolerance: 0.01 * d,
                escape,
                seed: settings.sampling.seed,
                simplify: settings.sampling.simplify,
                ..DescentOptions::default()
            };
            Ok(plan_potential(problem, &field, &options)?.0)
        }
        _ => plan_sampling(problem, kind, settings),
    }
}

/// Plans `problem` (any [`StateValidity`]: a box world, a robot among obstacles, …) with one
/// of the sampling planners (see [`PlannerKind::is_sampling`]).
///
/// # Errors
/// [`Error::Invalid`] for a planner that is not a sampling one (it needs a box world:
/// [`plan_box_world`]), or a Gaussian or bridge σ outside (0, 1].
pub fn plan_sampling<V: StateValidity>(
    problem: &Problem<V>,
    kind: PlannerKind,
    settings: &PlannerSettings,
) -> Result<Plan> {
    let roadmap = |sampler: Sampler| PrmOptions {
        sampler,
        uniform_share: if sampler == Sampler::Uniform { 0.0 } else { 0.25 },
        ..PrmOptions::default()
    };
    let sigma = settings.sigma;
    if matches!(kind, PlannerKind::PrmGaussian | PlannerKind::PrmBridge)
        && !(sigma > 0.0 && sigma <= 1.0)
    {
        return Err(Error::Invalid {
            what: "sampler sigma".into(),
            reason: format!("must be in (0, 1] (of the diagonal), got {sigma}"),
        });
    }
    let options = &settings.sampling;
    match kind {
        PlannerKind::RrtConnect => Ok(rrt_connect(problem, options)),
        PlannerKind::Rrt => Ok(rrt(problem, options, &settings.rrt)),
        PlannerKind::RrtStar => Ok(rrt_star(problem, options, &settings.rrt)),
        PlannerKind::Prm => Ok(prm(problem, options, &roadmap(Sampler::Uniform))),
        PlannerKind::LazyPrm => Ok(lazy_prm(problem, options, &roadmap(Sampler::Uniform))),
        PlannerKind::PrmGaussian => {
            Ok(prm(problem, options, &roadmap(Sampler::Gaussian { sigma })))
        }
        PlannerKind::PrmBridge => Ok(prm(problem, options, &roadmap(Sampler::Bridge { sigma }))),
        _ => Err(Error::Invalid {
            what: format!("planner {}", kind.name()),
            reason: "plans box worlds only; the sampling planners plan any problem: prm, lazy-prm, prm-gaussian, prm-bridge, rrt, rrt-star, rrt-connect".into(),
        }),
    }
}

/// Why a planner that inflates the boxes found no path for an endpoint next to one.
const NEAR_A_BOX: &str = "the start or the goal is within 1e-9 of the diagonal of a box";

/// The problem's boxes as polygons, moved out by 1e-9 of the bounds' diagonal because the boxes
/// are closed (a path through a corner would touch the box), inside the bounds.
fn polygon_world(problem: &Problem<BoxWorld>, planner: &str) -> Result<PolygonWorld> {
    if problem.dimension() != 2 {
        return Err(Error::Invalid {
            what: format!("planner {planner}"),
            reason: format!(
                "this planner plans in the plane; this problem has {} dimensions",
                problem.dimension()
            ),
        });
    }
    let bounds = problem.bounds();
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
    Ok(world)
}

/// The most graph edges [`planner_structure`] returns (a picture of more is a grey blur).
pub const MAX_PICTURE_EDGES: usize = 200_000;

/// What a planner built on a planar problem, for pictures: its cells and its graph.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Structure {
    /// Cells as corner lists (counter-clockwise, in the problem's units) with their occupancy
    /// (`None` for the exact decompositions' cells, which are all free).
    pub cells: Vec<(Vec<[f64; 2]>, Option<Occupancy>)>,
    /// The graph's edges as segments: the visibility graph, a connectivity graph, the Voronoi
    /// diagram, a roadmap or the trees (at most [`MAX_PICTURE_EDGES`]).
    pub edges: Vec<[[f64; 2]; 2]>,
}

/// The cells and graph `kind` builds on the planar `problem` (as [`plan_box_world`] does), or,
/// for the sampling planners, the graph `plan` recorded ([`PlanOptions::record_graph`]).
///
/// # Errors
/// As [`plan_box_world`]; [`Error::Invalid`] for a problem that is not planar.
pub fn planner_structure(
    problem: &Problem<BoxWorld>,
    kind: PlannerKind,
    settings: &PlannerSettings,
    plan: &Plan,
) -> Result<Structure> {
    let world = polygon_world(problem, "structure")?;
    let mut out = Structure::default();
    let xy = |q: &[f64]| [q.first().copied().unwrap_or(0.0), q.get(1).copied().unwrap_or(0.0)];
    let from_graph = |graph: &Graph, out: &mut Structure| {
        'all: for i in 0..graph.len() {
            for &(j, _) in graph.neighbours(i) {
                if (j as usize) > i {
                    if out.edges.len() >= MAX_PICTURE_EDGES {
                        break 'all;
                    }
                    out.edges.push([xy(graph.state(i)), xy(graph.state(j as usize))]);
                }
            }
        }
    };
    let bounds = problem.bounds();
    match kind {
        PlannerKind::Visibility => {
            let (s, g) = (problem.start(), problem.goal());
            let graph =
                world.visibility_graph(&Point2::new(s[0], s[1]), &Point2::new(g[0], g[1]), true);
            from_graph(&graph, &mut out);
        }
        PlannerKind::Grid | PlannerKind::Quadtree => {
            let cells = if kind == PlannerKind::Grid {
                Decomposition::grid(bounds, problem.validity(), settings.grid_cells)?
            } else {
                Decomposition::tree(bounds, problem.validity(), settings.tree_depth)?
            };
            for c in cells.cells() {
                let (lo, hi) = (xy(&c.lo), xy(&c.hi));
                let corners = vec![lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
                out.cells.push((corners, Some(c.occupancy)));
            }
            from_graph(cells.graph(), &mut out);
        }
        PlannerKind::Trapezoidal | PlannerKind::Cylindrical => {
            let cells = if kind == PlannerKind::Trapezoidal {
                ExactDecomposition::trapezoidal(&world)?
            } else {
                ExactDecomposition::cylindrical(&world)?
            };
            for c in cells.cells() {
                out.cells.push((c.polygon().iter().map(|p| [p.x, p.y]).collect(), None));
            }
            from_graph(cells.graph(), &mut out);
        }
        PlannerKind::Voronoi => {
            let roadmap =
                VoronoiRoadmap::new(&world, settings.voronoi_spacing * bounds.diagonal())?;
            from_graph(roadmap.graph(), &mut out);
        }
        _ => {
            for [a, b] in plan.graph.iter().take(MAX_PICTURE_EDGES) {
                if let (Some(p), Some(q)) = (plan.graph_states.get(*a), plan.graph_states.get(*b)) {
                    out.edges.push([xy(p), xy(q)]);
                }
            }
        }
    }
    Ok(out)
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
            PlannerKind::from_name("rrt-turbo")
                .unwrap_err()
                .to_string()
                .contains("known: visibility, grid")
        );
    }
}
