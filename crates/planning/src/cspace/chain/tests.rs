use super::super::grid::{JointAxis, MAX_AXES};
use super::*;
use linkwork_geometry::random::Rng;

fn poly(xy: &[(f64, f64)]) -> ConvexPolygon {
    ConvexPolygon::hull(&xy.iter().map(|&(x, y)| Point2::new(x, y)).collect::<Vec<_>>()).unwrap()
}

/// Three obstacles round a chain based at the origin.
fn obstacles() -> PolygonWorld {
    PolygonWorld::new()
        .with_obstacle("block", poly(&[(0.9, 0.4), (1.5, 0.4), (1.5, 1.0), (0.9, 1.0)]))
        .unwrap()
        .with_obstacle("post", poly(&[(-1.3, -1.0), (-0.9, -1.1), (-1.0, -0.6)]))
        .unwrap()
        .with_obstacle("shelf", poly(&[(-1.6, 1.1), (0.2, 1.1), (0.2, 1.3), (-1.6, 1.3)]))
        .unwrap()
}

fn two_link() -> ChainWorld {
    ChainWorld::new(PlanarChain::new(Point2::origin(), vec![1.0, 0.8], 0.08).unwrap(), obstacles())
}

fn three_link() -> ChainWorld {
    ChainWorld::new(
        PlanarChain::new(Point2::origin(), vec![0.7, 0.6, 0.5], 0.06).unwrap(),
        obstacles(),
    )
}

fn grid(cells: &[usize]) -> JointGrid {
    JointGrid::new(cells.iter().map(|&n| JointAxis::revolute(n)).collect()).unwrap()
}

#[test]
fn the_map_agrees_cell_by_cell_with_a_direct_serial_check() {
    for (world, g) in [(two_link(), grid(&[120, 90])), (three_link(), grid(&[20, 18, 16]))] {
        let d = g.dimension();
        for test in [CellTest::Centre, CellTest::Conservative] {
            let map = world.map(&g, test).unwrap();
            let (mut centre, mut half) = ([0.0; MAX_AXES], [0.0; MAX_AXES]);
            for (h, a) in half.iter_mut().zip(g.axes()) {
                *h = 0.5 * a.width();
            }
            let mut occupied = 0;
            for flat in 0..g.len() {
                g.centre(flat, &mut centre[..d]);
                let direct = match test {
                    CellTest::Conservative => {
                        world.cell_contact(&centre[..d], &half[..d]).is_some()
                    }
                    _ => world.collision(&centre[..d]).unwrap().is_some(),
                };
                assert_eq!(map.is_occupied(flat), direct, "{test:?} cell {flat}");
                occupied += usize::from(direct);
            }
            assert_eq!(map.occupied_count(), occupied);
            assert!(
                map.free_count() > g.len() / 10 && occupied > g.len() / 20,
                "{test:?}: {occupied}"
            );
        }
    }
}

#[test]
fn parallel_maps_equal_serial_ones_bitwise_for_any_thread_count() {
    for (world, g) in [(two_link(), grid(&[180, 150])), (three_link(), grid(&[24, 22, 20]))] {
        for test in [CellTest::Centre, CellTest::Conservative] {
            let serial = world.map_serial(&g, test).unwrap();
            let default = world.map(&g, test).unwrap();
            assert_eq!(default, serial);
            for threads in [1, 3] {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
                let pooled = pool.install(|| world.map(&g, test)).unwrap();
                assert_eq!(pooled.bits(), serial.bits(), "{threads} threads, {test:?}");
            }
            // Determinism: the same map again.
            assert_eq!(world.map(&g, test).unwrap(), default);
        }
    }
}

/// β_max: the largest angle between link 2's direction and the direction from the elbow to
/// the disc's centre at which the link (a segment of length `l2` from the elbow, at distance
/// `d` from the centre) meets the closed disc of radius `rho`; `None` when it never does. The
/// distance along the link to the nearest point grows with the angle, so the hit angles are
/// `[0, β_max]`: the tangent angle asin(ρ/d) when the tangent point is within reach, else the
/// angle at which the link's end touches the disc.
fn beta_max(d: f64, l2: f64, rho: f64) -> Option<f64> {
    if d <= rho {
        return Some(core::f64::consts::PI);
    }
    if (d * d - rho * rho).sqrt() <= l2 {
        return Some((rho / d).asin());
    }
    let c = (d * d + l2 * l2 - rho * rho) / (2.0 * d * l2);
    (c <= 1.0).then(|| c.acos())
}

/// Whether the 2-link arm of segments (l1, l2 from the origin) at `q` meets the disc (`p`,
/// `rho`), link 1 being too short to reach it: analytically, by the angle test above.
fn analytic_hit(q: &[f64], l1: f64, l2: f64, p: Point2<f64>, rho: f64) -> bool {
    let elbow = Point2::new(l1 * q[0].cos(), l1 * q[0].sin());
    let to_p = p - elbow;
    let Some(beta) = beta_max(to_p.norm(), l2, rho) else { return false };
    let off = (q[0] + q[1] - to_p.y.atan2(to_p.x) + core::f64::consts::PI)
        .rem_euclid(core::f64::consts::TAU)
        - core::f64::consts::PI;
    off.abs() <= beta
}

#[test]
fn a_two_link_arm_and_a_disc_obstacle_match_the_analytic_c_obstacle() {
    let (l1, l2, p, rho) = (1.0, 1.0, Point2::new(1.5, 0.3), 0.25);
    assert!(p.coords.norm() - rho > l1, "link 1 must not reach the disc");
    // The disc as a regular 128-gon through its boundary: between the inscribed disc (radius
    // ρ cos(π/128)) and the disc itself.
    let sides = 128;
    let corners: Vec<(f64, f64)> = (0..sides)
        .map(|k| {
            let a = core::f64::consts::TAU * k as f64 / sides as f64;
            (p.x + rho * a.cos(), p.y + rho * a.sin())
        })
        .collect();
    let inner = rho * (core::f64::consts::PI / sides as f64).cos();
    let world = ChainWorld::new(
        PlanarChain::new(Point2::origin(), vec![l1, l2], 0.0).unwrap(),
        PolygonWorld::new().with_obstacle("disc", poly(&corners)).unwrap(),
    );
    let g = grid(&[240, 240]);
    let map = world.map(&g, CellTest::Centre).unwrap();
    let mut c = [0.0; 2];
    let (mut sure_hits, mut sure_misses) = (0, 0);
    for flat in 0..g.len() {
        g.centre(flat, &mut c);
        if analytic_hit(&c, l1, l2, p, inner * (1.0 - 1e-9)) {
            assert!(map.is_occupied(flat), "{c:?} hits the inscribed disc");
            sure_hits += 1;
        }
        if !analytic_hit(&c, l1, l2, p, rho * (1.0 + 1e-9)) {
            assert!(!map.is_occupied(flat), "{c:?} misses the disc");
            sure_misses += 1;
        }
    }
    assert!(sure_hits > 1000 && sure_misses > 40_000, "{sure_hits} {sure_misses}");
    // The occupied fraction: ∫ 2 β_max(d(θ₁)) dθ₁ / (2π)², by the midpoint rule on 100 000
    // angles.
    let n = 100_000;
    let integral: f64 = (0..n)
        .map(|i| {
            let t = -core::f64::consts::PI + core::f64::consts::TAU * (i as f64 + 0.5) / n as f64;
            let d = (p - Point2::new(l1 * t.cos(), l1 * t.sin())).norm();
            2.0 * beta_max(d, l2, rho).unwrap_or(0.0)
        })
        .sum::<f64>()
        * (core::f64::consts::TAU / n as f64);
    let analytic = integral / (core::f64::consts::TAU * core::f64::consts::TAU);
    let measured = 1.0 - map.free_fraction();
    assert!((measured - analytic).abs() < 0.002, "map {measured} vs analytic {analytic}");
    assert!(analytic > 0.03, "{analytic}");
}

#[test]
fn a_conservative_cell_holds_no_colliding_configuration() {
    let mut rng = Rng::seed_from_u64(31);
    for (world, g) in [(two_link(), grid(&[40, 36])), (three_link(), grid(&[14, 12, 10]))] {
        let d = g.dimension();
        let conservative = world.map(&g, CellTest::Conservative).unwrap();
        let centre = world.map(&g, CellTest::Centre).unwrap();
        let (mut lo, mut q) = ([0.0; MAX_AXES], [0.0; MAX_AXES]);
        let (mut sampled, mut extra) = (0, 0);
        for flat in 0..g.len() {
            // Occupied at the centre ⇒ occupied conservatively.
            if centre.is_occupied(flat) {
                assert!(conservative.is_occupied(flat), "cell {flat}");
            } else if conservative.is_occupied(flat) {
                extra += 1;
            }
            if conservative.is_occupied(flat) {
                continue;
            }
            g.centre(flat, &mut lo[..d]);
            for _ in 0..25 {
                for k in 0..d {
                    let w = g.axes()[k].width();
                    q[k] = lo[k] + w * rng.uniform_range(-0.5, 0.5);
                }
                assert_eq!(world.collision(&q[..d]).unwrap(), None, "cell {flat} at {:?}", &q[..d]);
                sampled += 1;
            }
        }
        assert!(sampled > 1000 && extra > 10, "{sampled} samples, {extra} cells only conservative");
    }
}

#[test]
fn plans_on_conservative_maps_are_valid_certified_and_deterministic() {
    for (world, g, start, goal) in [
        (two_link(), grid(&[180, 180]), vec![-0.3, 0.2], vec![2.4, 0.6]),
        (three_link(), grid(&[40, 40, 40]), vec![-0.3, 0.2, 0.1], vec![2.4, 0.6, 0.3]),
    ] {
        let map = world.map(&g, CellTest::Conservative).unwrap();
        let options = MapPlanOptions::default();
        let plan = world.plan_on_map(&map, &start, &goal, &options).unwrap();
        assert!(plan.solved && plan.certified, "{:?}", plan.reason);
        assert_eq!(plan.path.first(), Some(&start));
        // The last state is the goal up to whole turns (the route may wind round joint 1).
        let last = plan.path.last().unwrap();
        for (x, g) in last.iter().zip(&goal) {
            let turns = (x - g) / core::f64::consts::TAU;
            assert!((turns - turns.round()).abs() < 1e-12, "{last:?} vs {goal:?}");
        }
        assert_eq!(plan.repairs, 0);
        // Re-checked here too, 10× denser, segment by segment.
        for w in plan.path.windows(2) {
            assert_eq!(world.motion_collision(&w[0], &w[1], 1e-4).unwrap(), None);
        }
        // The straight motion collides (the planner had to detour).
        assert!(world.motion_collision(&start, &goal, 1e-3).unwrap().is_some());
        assert_eq!(world.plan_on_map(&map, &start, &goal, &options).unwrap(), plan);
        assert!(plan.length >= crate::space::distance(&start, &goal));
    }
}

#[test]
fn a_route_through_cells_free_only_at_their_centres_is_repaired_or_refused() {
    // A small square at (0.3, 0) within link 1's reach: its C-obstacle holds the band of
    // joint-1 angles |θ₁| ≲ 0.034 rad, far thinner than a cell of a 24 × 24 map (0.26 rad),
    // whose centres are at θ₁ = ±0.13: the centre map sees nothing of the band.
    let speck = poly(&[(0.29, -0.01), (0.31, -0.01), (0.31, 0.01), (0.29, 0.01)]);
    let world = ChainWorld::new(
        PlanarChain::new(Point2::origin(), vec![0.5, 0.5], 0.0).unwrap(),
        PolygonWorld::new().with_obstacle("speck", speck).unwrap(),
    );
    let g = grid(&[24, 24]);
    let (start, goal) = (vec![-0.5, 0.0], vec![0.5, 0.0]);
    let centre = world.map(&g, CellTest::Centre).unwrap();
    let plan = world.plan_on_map(&centre, &start, &goal, &MapPlanOptions::default()).unwrap();
    assert!(plan.repairs > 0, "the centre map's route should need repairs: {plan:?}");
    if plan.solved {
        for w in plan.path.windows(2) {
            assert_eq!(world.motion_collision(&w[0], &w[1], 1e-4).unwrap(), None);
        }
    } else {
        assert!(plan.path.is_empty() && !plan.reason.is_empty());
    }
    // The conservative map plans round the band without a repair.
    let safe = world.map(&g, CellTest::Conservative).unwrap();
    let plan = world.plan_on_map(&safe, &start, &goal, &MapPlanOptions::default()).unwrap();
    assert!(plan.solved && plan.certified && plan.repairs == 0, "{plan:?}");
    // With no repairs allowed, the centre map's route is refused, not returned.
    let none = MapPlanOptions { max_repairs: 0, ..MapPlanOptions::default() };
    let refused = world.plan_on_map(&centre, &start, &goal, &none).unwrap();
    assert!(!refused.solved && refused.path.is_empty() && refused.reason.contains("limit"));
}

#[test]
fn the_seam_of_a_revolute_joint_is_used_and_the_path_unwrapped() {
    // A block in front of the arm at angle 0 … : from joint 1 at −2.8 to 2.8 the short way
    // is across ±π.
    let world = ChainWorld::new(
        PlanarChain::new(Point2::origin(), vec![1.0, 0.5], 0.05).unwrap(),
        PolygonWorld::new()
            .with_obstacle("front", poly(&[(0.5, -0.3), (2.0, -0.3), (2.0, 0.3), (0.5, 0.3)]))
            .unwrap(),
    );
    let g = grid(&[90, 90]);
    let map = world.map(&g, CellTest::Conservative).unwrap();
    let plan =
        world.plan_on_map(&map, &[-2.8, 0.0], &[2.8, 0.0], &MapPlanOptions::default()).unwrap();
    assert!(plan.solved && plan.certified, "{plan:?}");
    // Across the seam: about 2π − 5.6 = 0.68 rad, the last state 2.8 − 2π.
    assert!(plan.length < 0.8, "{}", plan.length);
    let last = plan.path.last().unwrap();
    assert!((last[0] - (2.8 - core::f64::consts::TAU)).abs() < 1e-12 && last[1] == 0.0);
    assert!(plan.path.windows(2).all(|w| (w[1][0] - w[0][0]).abs() <= g.axes()[0].width() + 1e-12));
}

#[test]
fn hostile_inputs_are_typed_errors() {
    let o = Point2::origin();
    let msg = |r: Result<PlanarChain>| r.unwrap_err().to_string();
    assert!(msg(PlanarChain::new(o, vec![], 0.1)).contains("has no links"));
    assert!(
        msg(PlanarChain::new(o, vec![1.0, f64::NAN], 0.1))
            .contains("link lengths[1] is not finite")
    );
    assert!(msg(PlanarChain::new(o, vec![1.0, 0.0], 0.1)).contains("link lengths[1]"));
    assert!(msg(PlanarChain::new(o, vec![1.0], -0.1)).contains("link width"));
    assert!(msg(PlanarChain::new(o, vec![1.0], f64::INFINITY)).contains("not finite"));
    assert!(
        msg(PlanarChain::new(Point2::new(f64::NAN, 0.0), vec![1.0], 0.1)).contains("chain base[0]")
    );
    assert!(msg(PlanarChain::new(o, vec![f64::MAX, f64::MAX], 0.0)).contains("overflows"));
    let world = two_link();
    let err = |r: Result<CSpaceMap>| r.unwrap_err().to_string();
    assert!(err(world.map(&grid(&[10, 10, 10]), CellTest::Centre)).contains("expected 2"));
    assert!(err(world.map_serial(&grid(&[10]), CellTest::Centre)).contains("expected 2"));
    assert!(err(world.map(&grid(&[10, 10]), CellTest::Custom)).contains("Conservative"));
    let seven = PlanarChain::new(o, vec![0.1; 7], 0.0).unwrap();
    assert_eq!(seven.links(), 7);
    assert!(JointGrid::new(vec![JointAxis::revolute(4); 7]).is_err());
    let map = world.map(&grid(&[36, 36]), CellTest::Centre).unwrap();
    let plan = |s: &[f64], g: &[f64], r: f64| {
        world
            .plan_on_map(&map, s, g, &MapPlanOptions { resolution: r, ..MapPlanOptions::default() })
            .unwrap_err()
            .to_string()
    };
    assert!(plan(&[0.0], &[0.0, 0.0], 1e-3).contains("start has 1 values, expected 2"));
    assert!(plan(&[0.0, f64::NAN], &[0.0, 0.0], 1e-3).contains("start[1] is not finite"));
    assert!(plan(&[0.0, 0.0], &[0.0, 0.0], 0.0).contains("resolution"));
    assert!(plan(&[0.0, 0.0], &[0.0, 0.0], f64::NAN).contains("resolution"));
    // Joint 1 at 0.7 rad puts link 1 into the block.
    assert!(world.collision(&[0.7, 0.0]).unwrap().is_some());
    let e = plan(&[0.7, 0.0], &[0.0, 0.0], 1e-3);
    assert!(
        e.contains("the start [0.7, 0.0] is not valid: link 1 meets obstacle \"block\""),
        "{e}"
    );
    let limited =
        JointGrid::new(vec![JointAxis::limited(-1.0, 1.0, 10), JointAxis::revolute(10)]).unwrap();
    let lmap = world.map(&limited, CellTest::Centre).unwrap();
    let e = world.plan_on_map(&lmap, &[-0.3, 0.0], &[-1.5, 0.0], &MapPlanOptions::default());
    assert!(e.unwrap_err().to_string().contains("goal [-1.5, 0.0] is not valid: outside the map"));
    assert!(world.motion_collision(&[0.0, 0.0], &[1.0, 0.0], f64::NAN).is_err());
    assert!(world.motion_collision(&[0.0, 0.0], &[1e300, 0.0], 1e-3).is_err());
    assert!(world.collision(&[0.0, 0.0, 0.0]).is_err());
    assert!(
        !world.is_valid(&[0.0])
            && !world.is_valid(&[0.0, f64::NAN])
            && world.is_valid(&[-0.3, 0.2])
    );
    assert!(world.why_invalid(&[0.7, 0.0]).contains("\"block\""));
    assert!(
        world.chain().joint_positions(&[0.0]).is_err()
            && world.chain().link_polygons(&[0.0, f64::NAN]).is_err()
    );
    // An unreachable goal: a ring of occupied cells round it in a synthetic map.
    let g = grid(&[36, 36]);
    let ring = CSpaceMap::compute(
        g.clone(),
        CellTest::Custom,
        || (),
        |_, c, _| {
            let (a, b) = (c[0].abs(), c[1].abs());
            a.max(b) > 0.2 && a.max(b) < 0.5
        },
    );
    let far = world.plan_on_map(&ring, &[-2.0, -0.6], &[0.0, 0.0], &MapPlanOptions::default());
    let far = far.unwrap();
    assert!(!far.solved && far.reason.contains("no route"), "{far:?}");
}

#[test]
fn a_kinematics_model_maps_through_a_closure_like_the_chain_of_segments() {
    use linkwork_kinematics::{Data, forward_kinematics, frame_pose};
    let model = linkwork_description::robots::load("planar2r", &Default::default()).unwrap().model;
    let frames: Vec<usize> =
        ["link0", "link1", "link2"].iter().map(|n| model.link_frame(n).unwrap()).collect();
    let world = ChainWorld::new(
        PlanarChain::new(Point2::origin(), vec![1.0, 1.0], 0.0).unwrap(),
        obstacles(),
    );
    let g = grid(&[72, 72]);
    let polygons: Vec<ConvexPolygon> =
        world.world().obstacles().iter().map(|(_, o)| o.clone()).collect();
    let by_model = CSpaceMap::compute(
        g.clone(),
        CellTest::Custom,
        || Data::new(&model),
        |data, q, _| {
            forward_kinematics(&model, data, q);
            let p: Vec<Point2<f64>> = frames
                .iter()
                .map(|&f| {
                    let t = frame_pose(&model, data, f).translation;
                    Point2::new(t.x, t.y)
                })
                .collect();
            p.windows(2).any(|s| {
                polygons.iter().any(|o| crate::visibility::crosses_interior(o, &s[0], &s[1]))
            })
        },
    );
    let by_chain = world.map(&g, CellTest::Centre).unwrap();
    let differ =
        (0..g.len()).filter(|&c| by_model.is_occupied(c) != by_chain.is_occupied(c)).count();
    assert!(by_chain.occupied_count() > 500, "{}", by_chain.occupied_count());
    assert!(differ <= 5, "{differ} cells differ");
}
