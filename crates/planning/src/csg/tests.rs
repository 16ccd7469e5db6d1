use super::*;
use core::f64::consts::PI;
use linkwork_geometry::nalgebra::Point2;
use linkwork_geometry::random::Rng;

fn random_point(rng: &mut Rng, r: f64) -> Point3<f64> {
    Point3::from(rng.vector3(-r, r))
}

/// A tree of every primitive kind and every operator, with turned poses, and the same solid
/// written as a plain boolean formula of textbook membership tests.
fn mixed_solid() -> (Csg, impl Fn(&Point3<f64>) -> bool) {
    let turn = Pose::from_xyz_rpy([0.2, -0.1, 0.0], [0.3, -0.4, 0.7]).unwrap();
    let tilt = Pose::from_xyz_rpy([0.0, 0.0, -0.5], [1.1, 0.2, 0.0]).unwrap();
    let l_shape = Profile::new(
        [(0.0, 0.0), (1.0, 0.0), (1.0, 0.4), (0.4, 0.4), (0.4, 1.0), (0.0, 1.0)]
            .iter()
            .map(|&(x, y)| Point2::new(x, y))
            .collect(),
    )
    .unwrap();
    let prism_pose = Pose::from_xyz_rpy([-0.9, -0.9, -0.9], [0.0, 0.0, 0.0]).unwrap();
    let cone_pose = Pose::translation_xyz(0.6, 0.6, 0.0);
    let csg = Csg::cuboid(Vector3::new(1.0, 0.8, 0.6), &turn)
        .unwrap()
        .union(Csg::sphere(0.7, Point3::new(0.9, 0.0, 0.3)).unwrap())
        .difference(Csg::cylinder(0.3, 2.0, &tilt).unwrap())
        .union(Csg::extrusion(l_shape.clone(), 0.5, &prism_pose).unwrap())
        .intersection(Csg::cuboid(Vector3::repeat(1.2), &Pose::identity()).unwrap())
        .union(Csg::cone(0.4, 0.9, &cone_pose).unwrap());
    let truth = move |p: &Point3<f64>| {
        let q = turn.inverse_transform_point(p);
        let in_box = q.x.abs() <= 1.0 && q.y.abs() <= 0.8 && q.z.abs() <= 0.6;
        let in_ball = (p - Point3::new(0.9, 0.0, 0.3)).norm() <= 0.7;
        let t = tilt.inverse_transform_point(p);
        let in_cyl_interior = t.x.hypot(t.y) < 0.3 && t.z.abs() < 2.0;
        let s = prism_pose.inverse_transform_point(p);
        let in_l = (0.0..=0.5).contains(&s.z)
            && (0.0..=1.0).contains(&s.x)
            && (0.0..=1.0).contains(&s.y)
            && (s.x <= 0.4 || s.y <= 0.4);
        let in_clip = p.x.abs() <= 1.2 && p.y.abs() <= 1.2 && p.z.abs() <= 1.2;
        let c = cone_pose.inverse_transform_point(p);
        let in_cone = (0.0..=0.9).contains(&c.z) && c.x.hypot(c.y) <= 0.4 * (1.0 - c.z / 0.9);
        ((((in_box || in_ball) && !in_cyl_interior) || in_l) && in_clip) || in_cone
    };
    (csg, truth)
}

#[test]
fn membership_agrees_with_the_boolean_formula_at_random_points() {
    let (csg, truth) = mixed_solid();
    assert_eq!((csg.primitive_count(), csg.node_count()), (6, 11));
    let mut rng = Rng::seed_from_u64(17);
    let mut eval = csg.evaluator();
    let (mut inside, mut outside) = (0, 0);
    for k in 0..50_000 {
        let p = random_point(&mut rng, 1.6);
        let ours = eval.contains(&p);
        assert_eq!(ours, truth(&p), "point {k}: {p}");
        if ours { inside += 1 } else { outside += 1 }
    }
    assert!(inside > 5000 && outside > 5000, "{inside} {outside}");
    assert_eq!(csg.contains(&Point3::new(0.0, 0.0, 0.0)), truth(&Point3::origin()));
}

#[test]
fn the_distance_bound_is_lipschitz_and_its_ball_never_crosses_the_surface() {
    let (csg, truth) = mixed_solid();
    let mut rng = Rng::seed_from_u64(23);
    let mut eval = csg.evaluator();
    let mut checked = 0;
    for _ in 0..3000 {
        let p = random_point(&mut rng, 1.6);
        let q = random_point(&mut rng, 1.6);
        let (dp, dq) = (eval.distance_bound(&p), eval.distance_bound(&q));
        assert!((dp - dq).abs() <= (p - q).norm() + 1e-12);
        // Brute force: points inside the ball of radius |d| share p's membership.
        let r = 0.999 * dp.abs();
        if r > 1e-3 {
            checked += 1;
            for _ in 0..20 {
                let u = rng.unit_vector3().into_inner();
                let s = p + u * (r * rng.uniform().cbrt());
                assert_eq!(truth(&s), dp <= 0.0, "{p} ({dp}) vs {s}");
            }
        }
    }
    assert!(checked > 2000, "{checked}");
}

#[test]
fn cell_classification_is_certain_when_it_says_empty_or_full() {
    let (csg, truth) = mixed_solid();
    let mut rng = Rng::seed_from_u64(29);
    let mut eval = csg.evaluator();
    let mut counts = [0usize; 3];
    for case in 0..4000 {
        let lo = random_point(&mut rng, 1.6);
        let size = rng.uniform_range(0.01, 0.4);
        let cell = Aabb::new(lo, lo + Vector3::repeat(size)).unwrap();
        let occ = eval.classify(&cell);
        let samples: Vec<bool> =
            (0..40).map(|_| truth(&(lo + Vector3::from_fn(|_, _| rng.uniform() * size)))).collect();
        match occ {
            Occupancy::Empty => assert!(samples.iter().all(|s| !s), "case {case}"),
            Occupancy::Full => assert!(samples.iter().all(|s| *s), "case {case}"),
            Occupancy::Mixed => {}
        }
        counts[occ as usize] += 1;
        // Cells whose samples differ must be MIXED.
        if samples.iter().any(|s| *s) && samples.iter().any(|s| !s) {
            assert_eq!(occ, Occupancy::Mixed, "case {case}");
        }
    }
    assert!(counts.iter().all(|&c| c > 100), "{counts:?}");
    // Through the cells trait: 3-D only.
    let cell = [-0.05, -0.05, -0.05];
    assert_eq!(
        Classify::classify(&csg, &cell, &[0.05, 0.05, 0.05]),
        csg.classify(&Aabb::new(Point3::from(cell), Point3::new(0.05, 0.05, 0.05)).unwrap())
    );
    assert_eq!(Classify::classify(&csg, &[0.0, 0.0], &[1.0, 1.0]), Occupancy::Mixed);
    assert_eq!(Classify::classify(&csg, &[5.0, 5.0, 5.0], &[6.0, 6.0, 6.0]), Occupancy::Empty);
}

#[test]
fn bounding_boxes_hold_the_solid() {
    let (csg, truth) = mixed_solid();
    let b = csg.bounding_box().unwrap();
    let mut rng = Rng::seed_from_u64(31);
    let mut inside = 0;
    for _ in 0..20_000 {
        let p = random_point(&mut rng, 2.0);
        if truth(&p) {
            inside += 1;
            assert!(b.contains(&p), "{p}");
        }
    }
    assert!(inside > 1000);
    // A ball's box is exact; apart parts intersect to nothing.
    let ball = Csg::sphere(0.5, Point3::new(1.0, 2.0, 3.0)).unwrap();
    let bb = ball.bounding_box().unwrap();
    assert_eq!((*bb.lo(), *bb.hi()), (Point3::new(0.5, 1.5, 2.5), Point3::new(1.5, 2.5, 3.5)));
    let apart = ball.intersection(Csg::sphere(0.5, Point3::origin()).unwrap());
    assert!(apart.bounding_box().is_none());
}

#[test]
fn sweeps_as_primitives_have_exact_volumes() {
    // Prism: area × length for a non-convex L; revolution: Pappus for a cone and a torus-like
    // ring of square section.
    let l = Profile::new(
        [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 3.0), (0.0, 3.0)]
            .iter()
            .map(|&(x, y)| Point2::new(x, y))
            .collect(),
    )
    .unwrap();
    assert_eq!(Shape::extrusion(l, 0.5).unwrap().volume(), 4.0 * 0.5);
    let square = Profile::new(
        [(2.0, -0.5), (3.0, -0.5), (3.0, 0.5), (2.0, 0.5)]
            .iter()
            .map(|&(x, y)| Point2::new(x, y))
            .collect(),
    )
    .unwrap();
    let ring = Shape::revolution(square).unwrap();
    assert!((ring.volume() - 2.0 * PI * 2.5 * 1.0).abs() < 1e-12);
    let pentagon = crate::polygon::ConvexPolygon::hull(
        &(0..5)
            .map(|k| {
                let a = 2.0 * PI * f64::from(k) / 5.0;
                Point2::new(a.cos(), a.sin())
            })
            .collect::<Vec<_>>(),
    )
    .unwrap();
    let prism = Shape::extrusion(Profile::from_convex(&pentagon).unwrap(), 2.0).unwrap();
    assert!((prism.volume() - 2.0 * pentagon.area()).abs() < 1e-12);
}

#[test]
fn hostile_input_gives_typed_errors() {
    use crate::Error;
    assert!(matches!(Csg::sphere(-1.0, Point3::origin()), Err(Error::Invalid { .. })));
    assert!(matches!(
        Csg::sphere(1.0, Point3::new(0.0, f64::NAN, 0.0)),
        Err(Error::NotFinite { ref what, .. }) if what == "sphere.centre[1]"
    ));
    let mut bad = Pose::identity();
    bad.translation.x = f64::NAN;
    assert!(Csg::cylinder(1.0, 1.0, &bad).is_err());
    let mirror = Pose::new(
        linkwork_geometry::Rotation3::from_matrix_unchecked(
            linkwork_geometry::Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, 1.0)),
        ),
        Vector3::zeros(),
    );
    let e = Csg::cuboid(Vector3::repeat(1.0), &mirror).unwrap_err().to_string();
    assert!(e.contains("not a proper rotation"), "{e}");
    assert!(Csg::cone(1.0, f64::INFINITY, &Pose::identity()).is_err());
    let ball = Csg::sphere(1.0, Point3::origin()).unwrap();
    assert!(ball.moved(&mirror).is_err());
}

#[test]
fn deep_trees_neither_recurse_nor_slow_down() {
    // A 100 000-primitive chain of small balls along x: built, queried and dropped without
    // recursion.
    let n = 100_000;
    let mut chain = Csg::sphere(0.4, Point3::origin()).unwrap();
    for k in 1..n {
        chain = chain.union(Csg::sphere(0.4, Point3::new(f64::from(k), 0.0, 0.0)).unwrap());
    }
    assert_eq!(chain.node_count(), 2 * n as usize - 1);
    assert!(chain.contains(&Point3::new(99_999.2, 0.0, 0.0)));
    assert!(!chain.contains(&Point3::new(500.5, 0.0, 0.0)));
    let b = chain.bounding_box().unwrap();
    assert!((b.hi().x - 99_999.4).abs() < 1e-9);
    // Moving the whole tree moves every primitive.
    let moved = chain.moved(&Pose::translation_xyz(0.0, 10.0, 0.0)).unwrap();
    assert!(
        moved.contains(&Point3::new(3.0, 10.0, 0.0))
            && !moved.contains(&Point3::new(3.0, 0.0, 0.0))
    );
}
