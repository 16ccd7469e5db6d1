//! The preview controller's gains: scipy's `solve_discrete_are` and the iterated Riccati
//! recursion, two methods independent of the doubling algorithm.

use linkwork_geometry::nalgebra::{Matrix4, Vector4};
use linkwork_locomotion::preview::{PreviewGains, PreviewParams};
use serde_json::Value;

fn fixture() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/preview_scipy.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn params(v: &Value) -> PreviewParams {
    let q_x = v["q_x"].as_array().unwrap();
    PreviewParams {
        dt: f(&v["dt"]),
        z_c: f(&v["z_c"]),
        g: f(&v["g"]),
        q_e: f(&v["q_e"]),
        q_x: [f(&q_x[0]), f(&q_x[1]), f(&q_x[2])],
        r: f(&v["r"]),
        horizon: f(&v["horizon"]),
    }
}

/// |a − b| ≤ tol·|b|, false for NaN.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs()
}

#[test]
fn gains_agree_with_scipy() {
    let doc = fixture();
    let cases = doc["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 5);
    for (i, case) in cases.iter().enumerate() {
        let gains = PreviewGains::new(params(&case["params"])).unwrap();
        let want = f(&case["g_i"]);
        assert!(close(gains.g_i(), want, 1e-6), "case {i}: G_i {} vs scipy {want}", gains.g_i());
        let g_x = case["g_x"].as_array().unwrap();
        for (k, (ours, want)) in gains.g_x().iter().zip(g_x).enumerate() {
            let want = f(want);
            assert!(close(*ours, want, 1e-6), "case {i}: G_x[{k}] {ours} vs {want}");
        }
        let g_p = case["g_p"].as_array().unwrap();
        assert_eq!(gains.g_p().len(), g_p.len(), "case {i}");
        assert!(g_p.len() >= 60);
        // The preview gains decay towards 0; compare against the largest.
        let largest = gains.g_p().iter().fold(0.0f64, |m, g| m.max(g.abs()));
        for (j, (ours, theirs)) in gains.g_p().iter().zip(g_p).enumerate() {
            let theirs = f(theirs);
            assert!(
                (ours - theirs).abs() <= 1e-6 * largest,
                "case {i}: G_p({}) {ours} vs {theirs}",
                j + 1
            );
        }
        let p = case["p"].as_array().unwrap();
        for (r, row) in p.iter().enumerate() {
            for (c, want) in row.as_array().unwrap().iter().enumerate() {
                let want = f(want);
                let ours = gains.riccati()[(r, c)];
                assert!(
                    (ours - want).abs() <= 1e-6 * gains.riccati().amax(),
                    "case {i}: P[{r}][{c}] {ours} vs {want}"
                );
            }
        }
        let radius = gains.spectral_radius();
        assert!(radius < 1.0, "case {i}: closed loop not stable ({radius})");
        assert!(close(radius, f(&case["spectral_radius"]), 1e-9), "case {i}: ρ {radius}");
    }
}

/// The Riccati recursion `P ← AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA + Q` from `P = Q`, iterated until it
/// stops changing, and the integral gain it gives.
fn iterated_integral_gain(params: PreviewParams) -> (f64, usize) {
    let gains = PreviewGains::new(params).unwrap();
    let (a, b, c) = gains.cart_table();
    let mut aa = Matrix4::zeros();
    aa[(0, 0)] = 1.0;
    aa.fixed_view_mut::<1, 3>(0, 1).copy_from(&(c * a));
    aa.fixed_view_mut::<3, 3>(1, 1).copy_from(&a);
    let mut bb = Vector4::zeros();
    bb[0] = (c * b)[0];
    bb.fixed_rows_mut::<3>(1).copy_from(&b);
    let q = Matrix4::from_diagonal(&Vector4::new(
        params.q_e,
        params.q_x[0],
        params.q_x[1],
        params.q_x[2],
    ));
    let r = params.r;
    let mut p = q;
    for i in 0..10_000_000 {
        let pb = p * bb;
        let s = 1.0 / (r + bb.dot(&pb));
        let next = aa.transpose() * (p - pb * pb.transpose() * s) * aa + q;
        let next = (next + next.transpose()) * 0.5;
        if (next - p).amax() <= 1e-14 * next.amax() {
            let pb = next * bb;
            let s = 1.0 / (r + bb.dot(&pb));
            // G_i = (R + B̃ᵀPB̃)⁻¹ B̃ᵀ P Ĩ.
            return (s * pb[0], i);
        }
        p = next;
    }
    panic!("the Riccati recursion did not converge");
}

#[test]
fn kajita_integral_gain_agrees_with_the_iterated_recursion() {
    let params = PreviewParams::default();
    assert_eq!(
        (params.dt, params.z_c, params.g, params.q_e, params.r, params.horizon),
        (0.005, 0.814, 9.81, 1.0, 1e-6, 1.6)
    );
    let gains = PreviewGains::new(params).unwrap();
    let (slow, iterations) = iterated_integral_gain(params);
    assert!(iterations > 1000, "the recursion is the slow method: {iterations} iterations");
    assert!(
        close(gains.g_i(), slow, 1e-3),
        "G_i {} vs the iterated recursion's {slow}",
        gains.g_i()
    );
    // In fact they agree far closer than the issue's 0.1 %.
    assert!(close(gains.g_i(), slow, 1e-7), "G_i {} vs {slow}", gains.g_i());
    assert_eq!(gains.horizon_samples(), 320);
    assert!(gains.spectral_radius() < 1.0);
}
