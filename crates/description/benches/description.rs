//! Benchmarks of reading and building models: URDF text → validated Model for the PUMA 560, a
//! 30-joint random tree and PAL's Talos (example-robot-data's `talos_full_v2.urdf`, 110 kB, 44
//! moving joints), chains and stars of 10⁴ and 10⁵ links, a DH table → Model, and writing URDF.
//! Run with `cargo xtask bench description`.
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use linkwork_description::urdf::{UrdfOptions, read_urdf_str, write_urdf};
use linkwork_description::{Model, RandomModel, RootJoint, robots};

fn read(c: &mut Criterion) {
    let options = UrdfOptions::default();
    let puma = robots::robot("puma560").unwrap().urdf;
    let tree_model = RandomModel::tree(30, 7).model();
    let tree = write_urdf(&tree_model);
    let mut g = c.benchmark_group("urdf");
    g.bench_function("read_validate_build/puma560", |b| {
        b.iter(|| read_urdf_str(black_box(puma), "puma560.urdf", &options).unwrap())
    });
    g.bench_function("read_validate_build/tree30", |b| {
        b.iter(|| read_urdf_str(black_box(&tree), "tree30.urdf", &options).unwrap())
    });
    let talos = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/erd/talos_data/robots/talos_full_v2.urdf"
    ))
    .unwrap();
    g.bench_function("read_validate_build/talos_full_v2", |b| {
        b.iter(|| read_urdf_str(black_box(&talos), "talos_full_v2.urdf", &options).unwrap())
    });
    let puma_model = read_urdf_str(puma, "puma560.urdf", &options).unwrap().model;
    g.bench_function("write/puma560", |b| b.iter(|| write_urdf(black_box(&puma_model))));
    g.finish();

    // Loading scales as O(n) (issue 14: it was quadratic, and recursive): read, validate and
    // build chains and stars of 10⁴ and 10⁵ links.
    let mut g = c.benchmark_group("urdf_large");
    g.sample_size(10);
    for n in [10_000, 100_000] {
        for (shape, star) in [("chain", false), ("star", true)] {
            let text = linkwork_testkit::large_urdf(n, star);
            g.bench_function(format!("read_validate_build/{shape}_{n}"), |b| {
                b.iter(|| read_urdf_str(black_box(&text), "large.urdf", &options).unwrap())
            });
        }
    }
    g.finish();

    let mut g = c.benchmark_group("model");
    let table = robots::dh_table("puma560").unwrap().unwrap();
    g.bench_function("from_dh/puma560", |b| b.iter(|| table.to_model().unwrap()));
    let description = tree_model.description().clone();
    g.bench_function("validate_build/tree30", |b| {
        b.iter(|| Model::new(black_box(description.clone()), RootJoint::Fixed).unwrap())
    });
    g.finish();
}

criterion_group!(benches, read);
criterion_main!(benches);
