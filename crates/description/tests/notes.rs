//! The course notes' DH examples (lectures 2 and 3), checked exactly.
#![allow(missing_docs, clippy::unwrap_used)]

mod common;

use common::frame_poses;
use linkwork_description::dh::{DhConvention, DhLink, DhTable};
use linkwork_description::robots;
use linkwork_description::urdf::UrdfOptions;
use linkwork_geometry::Matrix4;
use linkwork_geometry::random::Rng;
use linkwork_testkit::MaxAbs;
use std::f64::consts::FRAC_PI_2;

fn notes_matrix(rows: [[f64; 4]; 3]) -> Matrix4<f64> {
    Matrix4::new(
        rows[0][0], rows[0][1], rows[0][2], rows[0][3], rows[1][0], rows[1][1], rows[1][2],
        rows[1][3], rows[2][0], rows[2][1], rows[2][2], rows[2][3], 0.0, 0.0, 0.0, 1.0,
    )
}

/// The notes' Quickshot matrices A1…A4 (lengths in mm in the notes, m here).
fn quickshot_a(q: [f64; 4]) -> [Matrix4<f64>; 4] {
    let (s, c) = (q.map(f64::sin), q.map(f64::cos));
    [
        notes_matrix([
            [c[0], 0.0, -s[0], 0.020 * c[0]],
            [s[0], 0.0, c[0], 0.020 * s[0]],
            [0.0, -1.0, 0.0, 0.100],
        ]),
        notes_matrix([
            [c[1], -s[1], 0.0, 0.160 * c[1]],
            [s[1], c[1], 0.0, 0.160 * s[1]],
            [0.0, 0.0, 1.0, 0.0],
        ]),
        notes_matrix([[c[2], 0.0, s[2], 0.0], [s[2], 0.0, -c[2], 0.0], [0.0, 1.0, 0.0, 0.028]]),
        notes_matrix([[c[3], -s[3], 0.0, 0.0], [s[3], c[3], 0.0, 0.0], [0.0, 0.0, 1.0, 0.250]]),
    ]
}

#[test]
fn quickshot_t6_is_a1_a2_a3_a4_with_the_notes_numbers() {
    let table = robots::dh_table("quickshot").unwrap().unwrap();
    let model = robots::load("quickshot", &UrdfOptions::default()).unwrap().model;
    let tool = model.frame_index("tool").unwrap();
    let mut rng = Rng::seed_from_u64(1);
    for _ in 0..1000 {
        let q: [f64; 4] = core::array::from_fn(|_| rng.uniform_range(-3.0, 3.0));
        let a = quickshot_a(q);
        for (i, ai) in a.iter().enumerate() {
            assert!((table.a_matrix(i, q[i]).to_matrix4() - ai).max_abs() < 1e-15, "A{}", i + 1);
        }
        let t6 = a[0] * a[1] * a[2] * a[3];
        let mut full = model.neutral();
        full[..4].copy_from_slice(&q);
        let got = frame_poses(&model, &full)[tool].to_matrix4();
        assert!((got - t6).max_abs() < 1e-15);
        // The first column as the notes expand it. (The notes' n_y reads S1·C4·(S2C3 + C2S3); the
        // product of their matrices gives C23 = C2C3 − S2S3 there, which is what is checked.)
        let (s, c) = (q.map(f64::sin), q.map(f64::cos));
        let c23 = c[1] * c[2] - s[1] * s[2];
        let s23 = s[1] * c[2] + c[1] * s[2];
        assert!((got[(0, 0)] - (c[0] * c[3] * c23 - s[0] * s[3])).abs() < 1e-15);
        assert!((got[(1, 0)] - (s[0] * c[3] * c23 + c[0] * s[3])).abs() < 1e-15);
        assert!((got[(2, 0)] - (-c[3] * s23)).abs() < 1e-15);
    }
}

#[test]
fn puma560_position_expressions_of_the_notes() {
    // The notes' PUMA 560 in the modified (Craig) convention: α = 0, −90°, 0, −90°, 90°, −90°;
    // a = 0, 0, a2, a3, 0, 0; d = 0, 0, d3, d4, 0, 0.
    let (a2, a3, d3, d4) = (0.4318, 0.0203, 0.15005, 0.4318);
    let alpha = [0.0, -FRAC_PI_2, 0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2];
    let a = [0.0, 0.0, a2, a3, 0.0, 0.0];
    let d = [0.0, 0.0, d3, d4, 0.0, 0.0];
    let links = (0..6)
        .map(|i| DhLink { qlim: Some([-3.2, 3.2]), ..DhLink::revolute(a[i], alpha[i], d[i]) })
        .collect();
    let table = DhTable::new("puma560-craig", DhConvention::Modified, links);
    let model = table.to_model().unwrap();
    let tool = model.frame_index("tool").unwrap();
    let mut rng = Rng::seed_from_u64(2);
    for _ in 0..1000 {
        let q = model.random_configuration(&mut rng);
        let (s, c) = (
            q.iter().map(|x| x.sin()).collect::<Vec<_>>(),
            q.iter().map(|x| x.cos()).collect::<Vec<_>>(),
        );
        let c23 = c[1] * c[2] - s[1] * s[2];
        let s23 = c[1] * s[2] + s[1] * c[2];
        let px = c[0] * (a2 * c[1] + a3 * c23 - d4 * s23) - d3 * s[0];
        let py = s[0] * (a2 * c[1] + a3 * c23 - d4 * s23) + d3 * c[0];
        let pz = -a3 * s23 - a2 * s[1] - d4 * c23;
        let p = frame_poses(&model, &q)[tool].translation;
        assert!(
            (p.x - px).abs() < 1e-15 && (p.y - py).abs() < 1e-15 && (p.z - pz).abs() < 1e-15,
            "{p} vs [{px}, {py}, {pz}]"
        );
        // The notes' ⁰T₁ and ¹T₂.
        let t1 = table.a_matrix(0, q[0]).to_matrix4();
        assert!(
            (t1 - notes_matrix([
                [c[0], -s[0], 0.0, 0.0],
                [s[0], c[0], 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0]
            ]))
            .abs()
            .max()
                < 1e-15
        );
        let t2 = table.a_matrix(1, q[1]).to_matrix4();
        assert!(
            (t2 - notes_matrix([
                [c[1], -s[1], 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0],
                [-s[1], -c[1], 0.0, 0.0]
            ]))
            .abs()
            .max()
                < 1e-15
        );
    }
}

#[test]
fn planar_3dof_table_of_the_notes() {
    // α_{i−1} = 0; a_{i−1} = 0, l1, l2; d = 0 (modified convention).
    let (l1, l2) = (0.7, 0.4);
    let links = [0.0, l1, l2]
        .iter()
        .map(|&a| DhLink { qlim: Some([-3.2, 3.2]), ..DhLink::revolute(a, 0.0, 0.0) })
        .collect();
    let table = DhTable::new("planar3", DhConvention::Modified, links);
    let model = table.to_model().unwrap();
    let frame3 = model.frame_index("link3").unwrap();
    let mut rng = Rng::seed_from_u64(3);
    for _ in 0..1000 {
        let q = model.random_configuration(&mut rng);
        let (t1, t12, t123) = (q[0], q[0] + q[1], q[0] + q[1] + q[2]);
        let want = notes_matrix([
            [t123.cos(), -t123.sin(), 0.0, l1 * t1.cos() + l2 * t12.cos()],
            [t123.sin(), t123.cos(), 0.0, l1 * t1.sin() + l2 * t12.sin()],
            [0.0, 0.0, 1.0, 0.0],
        ]);
        assert!((frame_poses(&model, &q)[frame3].to_matrix4() - want).max_abs() < 1e-15);
    }
}
