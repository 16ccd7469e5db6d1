//! The Panda among a table and a shelf (the `panda_table` example's problem): one RRT-Connect
//! plan, one state check and one batched motion check, with the sphere model and with the
//! links' capsules (parry). `cargo bench -p linkwork-planning --bench robot`.
#![allow(missing_docs, clippy::unwrap_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use linkwork_description::urdf::{UrdfOptions, read_urdf_str};
use linkwork_planning::robot::{CollisionModel, RobotWorld};
use linkwork_planning::{DEFAULT_RESOLUTION, PlanOptions, Problem, StateValidity, rrt_connect};

#[path = "common/panda_table.rs"]
mod panda_table;
use panda_table::{GOAL, PANDA, START, options, scene};

fn world(model: CollisionModel) -> RobotWorld {
    let panda =
        read_urdf_str(PANDA, "panda_collision.urdf", &UrdfOptions::default()).unwrap().model;
    let options = options(model);
    RobotWorld::new(panda, scene().unwrap(), options).unwrap()
}

fn bench(c: &mut Criterion) {
    for (name, model) in [("spheres", CollisionModel::Spheres), ("shapes", CollisionModel::Shapes)]
    {
        let w = world(model);
        let problem = Problem::new(
            w.bounds().unwrap(),
            w.clone(),
            START.to_vec(),
            GOAL.to_vec(),
            DEFAULT_RESOLUTION,
        )
        .unwrap();
        c.bench_function(&format!("robot/{name}/state check"), |b| {
            b.iter(|| black_box(w.is_valid(black_box(&START))))
        });
        let mut scratch = vec![0.0; 7];
        let mid: Vec<f64> = START.iter().zip(&GOAL).map(|(a, b)| a + 0.3 * (b - a)).collect();
        c.bench_function(&format!("robot/{name}/motion check"), |b| {
            b.iter(|| {
                let mut checks = 0;
                black_box(problem.motion_valid(&START, &mid, &mut scratch, &mut checks))
            })
        });
        let mut seed = 0;
        c.bench_function(&format!("robot/{name}/rrt-connect plan"), |b| {
            b.iter(|| {
                seed += 1;
                black_box(rrt_connect(&problem, &PlanOptions { seed, ..PlanOptions::default() }))
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
