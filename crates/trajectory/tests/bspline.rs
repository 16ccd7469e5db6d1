//! B-splines: the notes' properties of the basis, interpolation and approximation.

use linkwork_geometry::random::Rng;
use linkwork_testkit::{MaxAbs, max_diff};
use linkwork_trajectory::{BSpline, BSplineBasis, Continuity, Error, Knots, Trajectory};

#[test]
fn partition_of_unity_positivity_and_local_support() {
    let mut bases = Vec::new();
    for k in 1..=6 {
        for knots in [Knots::Uniform, Knots::Clamped] {
            bases.push(BSplineBasis::new(k, k + 5, (0.0, 2.0), knots).unwrap());
        }
    }
    let custom = vec![0.0, 0.0, 0.0, 0.3, 0.3, 1.0, 1.7, 2.0, 2.0, 2.0];
    bases.push(BSplineBasis::new(3, 7, (0.0, 2.0), Knots::Custom(custom)).unwrap());
    for b in bases {
        let (lo, hi) = b.domain();
        let t = b.knots().to_vec();
        for step in 0..=400 {
            let x = lo + (hi - lo) * step as f64 / 400.0;
            let values: Vec<f64> = (0..b.count()).map(|i| b.eval(i, x)).collect();
            let sum: f64 = values.iter().sum();
            assert!((sum - 1.0).abs() <= 1e-12, "order {}: Σ = {sum} at {x}", b.order());
            for (i, v) in values.iter().enumerate() {
                assert!(*v >= 0.0);
                if x < t[i] || x > t[i + b.order()] {
                    assert_eq!(*v, 0.0, "N_{i},{} is not zero at {x}", b.order());
                }
            }
        }
    }
}

#[test]
fn curves_are_c_k_minus_2_and_stay_in_the_convex_hull() {
    let mut rng = Rng::seed_from_u64(5);
    for k in 2..=5 {
        let basis = BSplineBasis::new(k, 9, (0.0, 3.0), Knots::Clamped).unwrap();
        let control: Vec<Vec<f64>> = (0..9)
            .map(|_| vec![rng.uniform_range(-1.0, 1.0), rng.uniform_range(-1.0, 1.0)])
            .collect();
        let curve = BSpline::new(basis.clone(), control.clone()).unwrap();
        assert_eq!(curve.continuity(), Continuity::C((k - 2) as u8));
        // At each inner knot the derivatives below k − 1 agree from both sides.
        let (lo, hi) = basis.domain();
        for &knot in basis.knots().iter().filter(|&&x| x > lo && x < hi) {
            let h = 1e-9;
            let (a, b) = (curve.sample(knot - lo - h), curve.sample(knot - lo + h));
            let sides = [
                (&a.position, &b.position),
                (&a.velocity, &b.velocity),
                (&a.acceleration, &b.acceleration),
            ];
            for (order, (l, r)) in sides.iter().enumerate().take(k - 1) {
                assert!(
                    (*l - *r).norm() < 1e-6 * 10f64.powi(order as i32),
                    "k = {k}, derivative {order} at {knot}"
                );
            }
        }
        // Each span lies in the bounding box of its k control points.
        let t = basis.knots();
        for r in k - 1..9 {
            if t[r + 1] <= t[r] {
                continue;
            }
            let pts = &control[r + 1 - k..=r];
            for step in 0..=20 {
                let u = t[r] + (t[r + 1] - t[r]) * step as f64 / 20.0;
                let mut p = [0.0; 2];
                curve.point(u, &mut p);
                for c in 0..2 {
                    let (mn, mx) =
                        pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
                            (a.min(q[c]), b.max(q[c]))
                        });
                    assert!(p[c] >= mn - 1e-12 && p[c] <= mx + 1e-12, "span {r}");
                }
            }
        }
        // Derivatives are those of the position (central differences inside a span).
        let u = 0.5 * (t[k] + t[k - 1]) - lo;
        let (a, b, x) = (curve.sample(u - 1e-6), curve.sample(u + 1e-6), curve.sample(u));
        assert!(((&b.position - &a.position) / 2e-6 - &x.velocity).norm() < 1e-6);
    }
}

#[test]
fn interpolation_passes_through_every_data_point() {
    let mut rng = Rng::seed_from_u64(6);
    for (m, k) in [(2, 2), (5, 3), (12, 4), (40, 4), (2000, 4), (30, 6)] {
        let mut times = vec![0.0];
        for _ in 1..m {
            let last = *times.last().unwrap();
            times.push(last + rng.uniform_range(0.05, 0.5));
        }
        let data: Vec<Vec<f64>> = times
            .iter()
            .map(|t| vec![t.sin(), (2.0 * t).cos(), rng.uniform_range(-0.1, 0.1)])
            .collect();
        let curve = BSpline::interpolate(&data, &times, k).unwrap();
        let mut p = [0.0; 3];
        let worst = times
            .iter()
            .zip(&data)
            .map(|(t, q)| {
                curve.point(*t, &mut p);
                max_diff(&p, &q[..3])
            })
            .collect::<Vec<f64>>()
            .max_abs();
        assert!(worst < 1e-9, "m = {m}, k = {k}: {worst}");
        assert!((curve.duration() - (times[m - 1] - times[0])).abs() < 1e-12);
    }
}

#[test]
fn least_squares_with_smoothing_trades_residual_for_bending() {
    // The planar curve (t, sin 1.5t + noise): its curvature is that of the graph.
    let mut rng = Rng::seed_from_u64(7);
    let times: Vec<f64> = (0..200).map(|i| i as f64 * 0.02).collect();
    let clean = |t: f64| (1.5 * t).sin();
    let data: Vec<Vec<f64>> =
        times.iter().map(|&t| vec![t, clean(t) + rng.uniform_range(-0.05, 0.05)]).collect();
    let residual = |c: &BSpline| {
        let mut p = [0.0; 2];
        times
            .iter()
            .zip(&data)
            .map(|(t, q)| {
                c.point(*t, &mut p);
                (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)
            })
            .sum::<f64>()
    };
    let error_to_clean = |c: &BSpline| {
        let mut p = [0.0; 2];
        times
            .iter()
            .map(|&t| {
                c.point(t, &mut p);
                p[1] - clean(p[0])
            })
            .collect::<Vec<f64>>()
            .max_abs()
    };
    let few = BSpline::fit(&data, &times, 8, 4, 0.0).unwrap();
    let many = BSpline::fit(&data, &times, 40, 4, 0.0).unwrap();
    let smooth = BSpline::fit(&data, &times, 40, 4, 1e-2).unwrap();
    assert!(residual(&many) < residual(&few), "more control points fit closer");
    assert!(residual(&smooth) > residual(&many), "the penalty costs residual");
    let bend = |c: &BSpline| linkwork_trajectory::measures::bending_energy(c);
    let (b_many, b_smooth, b_few) = (bend(&many), bend(&smooth), bend(&few));
    assert!(b_smooth < 0.5 * b_many, "and buys a straighter curve: {b_smooth} vs {b_many}");
    assert!(b_few > 0.1, "the sine itself bends: {b_few}");
    assert!(error_to_clean(&few) < 0.05, "8 points recover the signal under the noise");
    let err = BSpline::fit(&data[..5], &times[..5], 8, 4, 0.0).unwrap_err();
    assert!(matches!(err, Error::Sequence { .. }), "{err}");
}

#[test]
fn bad_knots_and_orders_are_typed_errors() {
    let err =
        BSplineBasis::new(3, 4, (0.0, 1.0), Knots::Custom(vec![0.0, 0.0, 0.0, 0.5, 0.4, 1.0, 1.0]))
            .unwrap_err();
    assert!(matches!(&err, Error::Sequence { reason, .. } if reason.contains("knots[4]")), "{err}");
    assert!(BSplineBasis::new(3, 4, (0.0, 1.0), Knots::Custom(vec![0.0; 3])).is_err());
    assert!(BSplineBasis::new(0, 4, (0.0, 1.0), Knots::Clamped).is_err());
    assert!(BSplineBasis::new(5, 4, (0.0, 1.0), Knots::Clamped).is_err());
    assert!(BSplineBasis::new(3, 4, (1.0, 1.0), Knots::Clamped).is_err());
    let err = BSpline::interpolate(&[vec![0.0], vec![1.0]], &[0.0, 0.0], 2).unwrap_err();
    assert!(matches!(err, Error::Sequence { .. }));
    let basis = BSplineBasis::new(1, 3, (0.0, 1.0), Knots::Clamped).unwrap();
    assert!(BSpline::new(basis, vec![vec![0.0]; 3]).is_err(), "order 1 is not a curve");
    // An interior knot repeated k = 3 times is a valid basis but a discontinuous curve; k − 1
    // times leaves it C⁰.
    let jump = vec![0.0, 0.0, 0.0, 0.5, 0.5, 0.5, 1.0, 1.0, 1.0];
    let basis = BSplineBasis::new(3, 6, (0.0, 1.0), Knots::Custom(jump)).unwrap();
    let err = BSpline::new(basis, vec![vec![0.0]; 6]).unwrap_err();
    assert!(matches!(&err, Error::Sequence { reason, .. } if reason.contains("jump")), "{err}");
    let kink = vec![0.0, 0.0, 0.0, 0.5, 0.5, 1.0, 1.0, 1.0];
    let basis = BSplineBasis::new(3, 5, (0.0, 1.0), Knots::Custom(kink)).unwrap();
    let curve = BSpline::new(basis, vec![vec![0.0], vec![1.0], vec![0.0], vec![1.0], vec![0.0]]);
    assert_eq!(curve.unwrap().continuity(), Continuity::C(0));
}
