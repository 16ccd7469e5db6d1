//! B-splines (lecture 7): interpolation of a few data points versus approximation of many noisy
//! ones, with and without the bending-energy penalty.
//!
//! `cargo run -p linkwork-trajectory --example bspline_fit`
#![allow(clippy::print_stdout)]

// The NaN-aware largest |x| of the workspace's test support (a NaN must fail the check).
use linkwork_geometry::random::Rng;
use linkwork_testkit::MaxAbs;
use linkwork_trajectory::measures::{arc_length, bending_energy};
use linkwork_trajectory::{BSpline, Trajectory};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Interpolation: the curve passes through every point; its control points do not.
    let times = [0.0, 0.5, 1.2, 2.0, 2.6, 3.0];
    let points: Vec<Vec<f64>> = times.iter().map(|&t: &f64| vec![t.cos(), t.sin()]).collect();
    let curve = BSpline::interpolate(&points, &times, 4)?;
    let mut p = [0.0; 2];
    let worst = times
        .iter()
        .zip(&points)
        .map(|(t, q)| {
            curve.point(*t, &mut p);
            (p[0] - q[0]).hypot(p[1] - q[1])
        })
        .collect::<Vec<f64>>()
        .max_abs();
    println!(
        "interpolating cubic B-spline through {} points: worst miss {worst:.1e}, arc length {:.6} (the arc is 3.0)",
        points.len(),
        arc_length(&curve)
    );
    assert!(worst < 1e-12);
    // Approximation: 300 noisy samples of a sine, as the planar curve (x, sin 2x + noise) so
    // that its curvature and bending energy mean what the notes say.
    let mut rng = Rng::seed_from_u64(1);
    let t: Vec<f64> = (0..300).map(|i| i as f64 * 0.01).collect();
    let noisy: Vec<Vec<f64>> =
        t.iter().map(|&x| vec![x, (2.0 * x).sin() + rng.uniform_range(-0.1, 0.1)]).collect();
    let error = |c: &BSpline| {
        t.iter()
            .map(|&x| {
                let mut p = [0.0; 2];
                c.point(x, &mut p);
                p[1] - (2.0 * p[0]).sin()
            })
            .collect::<Vec<f64>>()
            .max_abs()
    };
    println!("approximating 300 noisy samples (noise ±0.1):");
    for (count, smoothing) in [(6, 0.0), (12, 0.0), (60, 0.0), (60, 1e-3)] {
        let fit = BSpline::fit(&noisy, &t, count, 4, smoothing)?;
        println!(
            "  {count:3} control points, λ = {smoothing:.0e}: max error to the clean sine {:.4}, bending energy {:.3}, duration {:.2} s",
            error(&fit),
            bending_energy(&fit),
            fit.duration()
        );
    }
    let overfit = BSpline::fit(&noisy, &t, 60, 4, 0.0)?;
    let smoothed = BSpline::fit(&noisy, &t, 60, 4, 1e-3)?;
    assert!(bending_energy(&smoothed) < bending_energy(&overfit));
    assert!(error(&BSpline::fit(&noisy, &t, 12, 4, 0.0)?) < 0.06);
    Ok(())
}
