use super::*;
use linkwork_geometry::nalgebra::Vector2;
use linkwork_geometry::random::Rng;

fn pts(xy: &[(f64, f64)]) -> Vec<Point2<f64>> {
    xy.iter().map(|&(x, y)| Point2::new(x, y)).collect()
}

fn poly(xy: &[(f64, f64)]) -> ConvexPolygon {
    ConvexPolygon::hull(&pts(xy)).unwrap()
}

fn robot() -> ConvexPolygon {
    poly(&[(-0.3, -0.2), (0.9, -0.1), (0.7, 0.3), (-0.2, 0.4)])
}

fn world() -> PolygonWorld {
    PolygonWorld::new()
        .with_obstacle("box", poly(&[(1.0, 1.0), (2.0, 1.0), (2.0, 2.5), (1.0, 2.5)]))
        .unwrap()
        .with_obstacle("wedge", poly(&[(-2.0, -1.0), (0.0, -1.5), (-1.0, 0.5)]))
        .unwrap()
        .with_obstacle("bar", poly(&[(2.5, -2.0), (2.8, -2.0), (2.8, 0.5), (2.5, 0.5)]))
        .unwrap()
}

/// The penetration depth (m) of the robot placed at `(x, y, θ)` into `obstacle` by brute
/// force: the least overlap of their projections over the edge normals of both (negative when
/// a normal separates them).
fn depth(robot: &ConvexPolygon, obstacle: &ConvexPolygon, x: f64, y: f64, theta: f64) -> f64 {
    let (s, c) = theta.sin_cos();
    let placed: Vec<Point2<f64>> = robot
        .vertices()
        .iter()
        .map(|v| Point2::new(x + c * v.x - s * v.y, y + s * v.x + c * v.y))
        .collect();
    let mut least = f64::INFINITY;
    for poly in [&placed[..], obstacle.vertices()] {
        for i in 0..poly.len() {
            let e = poly[(i + 1) % poly.len()] - poly[i];
            let n = Vector2::new(e.y, -e.x).normalize();
            let span = |p: &[Point2<f64>]| {
                p.iter()
                    .map(|q| q.coords.dot(&n))
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)))
            };
            let ((a0, a1), (b0, b1)) = (span(&placed), span(obstacle.vertices()));
            least = least.min((a1 - b0).min(b1 - a0));
        }
    }
    least
}

#[test]
fn slice_zero_is_the_notes_minkowski_example_and_slice_pi_the_sum() {
    // Obstacle A (the square) and robot B (the triangle) of the notes.
    let a = poly(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]);
    let b = poly(&[(-1.0, 1.0), (-3.0, 2.0), (-3.0, 1.0)]);
    let world = PolygonWorld::new().with_obstacle("A", a.clone()).unwrap();
    let slices = Se2Slices::new(&world, &b, 8).unwrap();
    let zero = &slices.slice(0).unwrap()[0];
    assert_eq!(zero, &a.c_obstacle(&b));
    // conv{A ⊖ B} = {(1,−1), (3,−2), (5,−2), (5,1), (1,1)}, from the lowest vertex.
    assert_eq!(
        zero.vertices(),
        pts(&[(3.0, -2.0), (5.0, -2.0), (5.0, 1.0), (1.0, 1.0), (1.0, -1.0)])
    );
    // At θ = π the robot is −B, so the slice is A ⊕ B = {(−3,1), (1,1), (1,3), (−1,4), (−3,4)}.
    assert_eq!(slices.angles()[4], core::f64::consts::PI);
    let pi = &slices.slice(4).unwrap()[0];
    let sum = pts(&[(-3.0, 1.0), (1.0, 1.0), (1.0, 3.0), (-1.0, 4.0), (-3.0, 4.0)]);
    // Rounding in R(π) leaves near-collinear extra vertices on the edges: every vertex of the
    // notes' hull is a vertex of the slice, every vertex of the slice lies on the notes' hull's
    // boundary, and the areas agree.
    let sum_polygon = ConvexPolygon::hull(&sum).unwrap();
    let on_boundary = |p: &Point2<f64>| {
        (0..5).any(|i| crate::polygon::segment_distance(p, &sum[i], &sum[(i + 1) % 5]) < 1e-12)
    };
    assert!(sum.iter().all(|q| pi.vertices().iter().any(|p| (p - q).norm() < 1e-12)));
    assert!(pi.vertices().iter().all(on_boundary), "{:?}", pi.vertices());
    assert!((pi.area() - sum_polygon.area()).abs() < 1e-12);
    assert_eq!(slices.c_obstacle(0, 0.0).as_ref(), Some(zero));
    assert!(slices.slice(8).is_none() && slices.c_obstacle(1, 0.0).is_none());
}

#[test]
fn the_exact_test_agrees_with_brute_force_polygon_intersection_at_random_states() {
    let (world, robot) = (world(), robot());
    let slices = Se2Slices::new(&world, &robot, 36).unwrap();
    let mut rng = Rng::seed_from_u64(17);
    let (mut hits, mut misses, mut slice_misses) = (0, 0, 0);
    let mut states = 0;
    while states < 3000 {
        let (x, y, t) = (rng.uniform_range(-3.0, 3.5), rng.uniform_range(-3.0, 3.5), rng.angle());
        let depths: Vec<f64> =
            world.obstacles().iter().map(|(_, o)| depth(&robot, o, x, y, t)).collect();
        // Skip states within 1e-9 of touching (where the tolerance decides).
        if depths.iter().any(|d| d.abs() < 1e-9) {
            continue;
        }
        states += 1;
        let brute = depths.iter().position(|&d| d > 0.0);
        assert_eq!(slices.collides(x, y, t).unwrap(), brute, "({x}, {y}, {t})");
        assert_eq!(slices.is_valid(&[x, y, t]), brute.is_none());
        if brute.is_some() {
            hits += 1
        } else {
            misses += 1
        }
        // The slice at the interval's start is exact only there: it misses some collisions.
        let k = slices.interval_of(t).unwrap();
        if brute.is_some() && slices.slice_collides(k, x, y).is_none() {
            slice_misses += 1;
        }
        // At the slice angle itself the stored slice is the exact test.
        let tk = slices.angles()[k];
        let at_k: Vec<f64> =
            world.obstacles().iter().map(|(_, o)| depth(&robot, o, x, y, tk)).collect();
        if at_k.iter().all(|d| d.abs() >= 1e-9) {
            assert_eq!(slices.slice_collides(k, x, y), at_k.iter().position(|&d| d > 0.0));
        }
    }
    assert!(hits > 300 && misses > 300, "{hits} colliding, {misses} free");
    assert!(slice_misses > 0, "the slice approximation should miss some collisions");
}

#[test]
fn the_interval_test_never_calls_free_a_point_that_collides_in_the_interval() {
    let (world, robot) = (world(), robot());
    let mut rng = Rng::seed_from_u64(23);
    for count in [1usize, 2, 3, 12, 72] {
        let slices = Se2Slices::new(&world, &robot, count).unwrap();
        let step = core::f64::consts::TAU / count as f64;
        let (mut free, mut alarms, mut caught) = (0, 0, 0);
        // Angles across [θₖ, θₖ₊₁] (both ends included) at most 0.005 rad apart.
        let samples = (step / 0.005).ceil() as usize;
        for _ in 0..800 {
            let (x, y) = (rng.uniform_range(-3.0, 3.5), rng.uniform_range(-3.0, 3.5));
            let k = (rng.next_u64() % count as u64) as usize;
            // A collision by brute force at some sampled angle of the interval.
            let collides_somewhere = (0..=samples).any(|i| {
                let t = slices.angles()[k] + step * i as f64 / samples as f64;
                world.obstacles().iter().any(|(_, o)| depth(&robot, o, x, y, t) > 0.0)
            });
            match slices.interval_collides(k, x, y) {
                None => {
                    assert!(
                        !collides_somewhere,
                        "K = {count}, interval {k}: ({x}, {y}) called free"
                    );
                    free += 1;
                }
                Some(_) if collides_somewhere => caught += 1,
                Some(_) => alarms += 1,
            }
        }
        // Not vacuous: points are called free, collisions are caught; for few slices the bound
        // is loose somewhere (false alarms).
        assert!(free > 50 && caught > 50, "K = {count}: {free} free, {caught} caught");
        println!("K = {count}: {free} free, {caught} caught, {alarms} false alarms");
        assert!(count > 12 || alarms > 0, "K = {count}: no false alarm at all");
    }
    assert_eq!(
        Se2Slices::new(&world, &robot, 12).unwrap().interval_collides(12, 0.0, 0.0),
        Some(usize::MAX)
    );
}

#[test]
fn intervals_shrink_towards_the_slices_as_the_count_grows() {
    let (world, robot) = (world(), robot());
    let area = |count: usize| {
        let s = Se2Slices::new(&world, &robot, count).unwrap();
        (s.interval_obstacles(0).unwrap()[0].area(), s.slice(0).unwrap()[0].area())
    };
    let (coarse, slice) = area(6);
    let (fine, same_slice) = area(360);
    assert_eq!(slice, same_slice);
    assert!(coarse > fine && fine > slice && fine < slice * 1.02, "{coarse} {fine} {slice}");
}

#[test]
fn bad_inputs_and_determinism() {
    let (world, robot) = (world(), robot());
    assert!(
        Se2Slices::new(&world, &robot, 0).unwrap_err().to_string().contains("count must be 1 to")
    );
    assert!(Se2Slices::new(&world, &robot, 1 << 17).is_err());
    let s = Se2Slices::new(&world, &robot, 5).unwrap();
    assert!(s.collides(f64::NAN, 0.0, 0.0).unwrap_err().to_string().contains("(x, y, θ)[0]"));
    assert!(s.collides(0.0, 0.0, f64::INFINITY).is_err());
    assert_eq!(s.interval_of(f64::NAN), None);
    assert_eq!(s.interval_of(-0.1), Some(4));
    assert_eq!(s.interval_of(core::f64::consts::TAU), Some(0));
    assert!(!s.is_valid(&[0.0, 0.0]) && !s.is_valid(&[f64::NAN, 0.0, 0.0]));
    assert!(s.why_invalid(&[1.5, 1.5, 0.0]).contains("\"box\""));
    let again = Se2Slices::new(&world, &robot, 5).unwrap();
    for k in 0..5 {
        assert_eq!(s.slice(k), again.slice(k));
        assert_eq!(s.interval_obstacles(k), again.interval_obstacles(k));
    }
    assert_eq!(s.names(), ["box", "wedge", "bar"]);
}
