//! Malformed URDFs beyond the one-fault catalogue (`tests/catalogue.rs`): several faults in one
//! file are all reported, and random corruptions of valid files never panic.
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_description::urdf::{UrdfOptions, read_urdf_str};

/// A valid two-link robot with `joint` replacing its joint and `extra` appended.
fn robot(links: &str, joints: &str) -> String {
    format!("<?xml version=\"1.0\"?>\n<robot name=\"r\">\n{links}\n{joints}\n</robot>\n")
}

fn revolute(name: &str, parent: &str, child: &str, body: &str) -> String {
    format!(
        "  <joint name=\"{name}\" type=\"revolute\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{child}\"/>\n    <axis xyz=\"0 0 1\"/>\n    {body}\n  </joint>"
    )
}

#[test]
fn all_problems_of_a_file_are_reported_at_once() {
    let text = robot(
        "  <link name=\"base\"/>\n  <link name=\"arm\"/>\n  <link name=\"arm\"/>",
        &format!(
            "{}\n{}",
            revolute(
                "a",
                "base",
                "ghost",
                r#"<limit lower="-1" upper="1" effort="1" velocity="-3"/>"#
            ),
            revolute("b", "nowhere", "arm", "")
        ),
    );
    let err = read_urdf_str(&text, "many.urdf", &UrdfOptions::default()).unwrap_err();
    let problems = err.problems();
    assert!(problems.len() >= 5, "{problems:#?}");
    let text = err.to_string();
    for fragment in [
        "defined twice",
        "\"ghost\" does not exist",
        "velocity limit is negative (-3)",
        "\"nowhere\" does not exist",
        "needs <limit",
    ] {
        assert!(text.contains(fragment), "{fragment}: {text}");
    }
    assert!(problems.iter().all(|p| p.line.is_some()), "{problems:#?}");
}

#[test]
fn random_mutations_of_valid_files_never_panic() {
    // Cheap in-process fuzzing (the cargo-fuzz target in fuzz/ goes further): cut, duplicate and
    // corrupt bytes of every built-in robot and check that reading returns, not panics.
    let mut rng = linkwork_geometry::random::Rng::seed_from_u64(99);
    for r in linkwork_description::robots::ROBOTS {
        let bytes = r.urdf.as_bytes();
        for _ in 0..150 {
            let mut m = bytes.to_vec();
            for _ in 0..1 + (rng.uniform() * 4.0) as usize {
                let i = (rng.uniform() * m.len() as f64) as usize % m.len().max(1);
                match (rng.uniform() * 4.0) as usize {
                    0 => m.truncate(i),
                    1 => {
                        let j = (i + (rng.uniform() * 40.0) as usize).min(m.len());
                        let chunk = m[i..j].to_vec();
                        m.splice(i..i, chunk);
                    }
                    2 => {
                        if i < m.len() {
                            m[i] = b"<>\"=/ 0-.enaix"[(rng.uniform() * 14.0) as usize % 14];
                        }
                    }
                    _ => {
                        let j = (i + (rng.uniform() * 40.0) as usize).min(m.len());
                        m.drain(i..j);
                    }
                }
            }
            let text = String::from_utf8_lossy(&m);
            let _ = read_urdf_str(&text, "mutant.urdf", &UrdfOptions::default());
        }
    }
}

#[test]
fn a_100_000_link_chain_and_star_load_without_deep_recursion() {
    // Regression (issue 14): `urdf check` on a serial chain of 10 000 links overflowed the stack
    // (recursive tree walks) and took quadratic time. Every walk is now iterative; this runs on
    // the test harness's own 2 MB thread stack.
    for star in [false, true] {
        let n = 100_000;
        let text = linkwork_testkit::large_urdf(n, star);
        let loaded = read_urdf_str(&text, "big.urdf", &UrdfOptions::default()).unwrap();
        let model = &loaded.model;
        assert_eq!((model.nq(), model.nv(), model.njoints()), (n, n, n + 1), "star {star}");
        // The last joint's parent: the one before it (chain) or the root's joint (star).
        let last = model.joint(n);
        assert_eq!(last.parent, if star { 0 } else { n - 1 }, "star {star}");
        let written = linkwork_description::urdf::write_urdf(model);
        assert!(written.len() > text.len() / 4);
    }
}
