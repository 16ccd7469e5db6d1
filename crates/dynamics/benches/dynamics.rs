//! Per-call benchmarks of the dynamics kernel on the robots and random states of `inputs.json`
//! (written by `cargo xtask oracle dynamics` and read by the Pinocchio side of
//! `cargo xtask bench-compare dynamics`, which times the same calls as
//! `dynamics/<call>/<robot>/pinocchio`), and on synthetic chains of 6 … 100 revolute joints.
//! Each iteration takes the next of 16 states, so no result is reused. Run with
//! `cargo xtask bench dynamics`.
//!
//! | id | call | Pinocchio |
//! | --- | --- | --- |
//! | `rnea/R` | [`rnea`] | `rnea` |
//! | `nle/R` | [`nonlinear_effects`] | `nonLinearEffects` |
//! | `gravity/R` | [`gravity`] | `computeGeneralizedGravity` |
//! | `crba/R` | [`crba`] (both triangles) | `crba` (upper triangle) |
//! | `aba/R` | [`aba`] | `aba` |
//! | `minv/R` | [`inverse_mass_matrix`] (both triangles) | `computeMinverse` (upper triangle) |
//! | `fk/R` | `linkwork_kinematics::forward_kinematics` | `forwardKinematics` |
//! | `rnea_derivatives/R` | [`rnea_derivatives`] (`∂τ/∂q`, `∂τ/∂v`, `M`) | `computeRNEADerivatives` |
//! | `frame_derivatives/R` | [`forward_kinematics_derivatives`] and [`frame_derivatives`] (LOCAL, a frame on the last joint) | `computeForwardKinematicsDerivatives` + `getFrameAccelerationDerivatives` |
//! | `centroidal_derivatives/R` | [`centroidal_dynamics_derivatives`] | `computeCentroidalDynamicsDerivatives` |
//! | `aba_derivatives/R` | [`aba_derivatives`] (`∂q̈/∂q`, `∂q̈/∂v`, `M⁻¹`) | `computeABADerivatives` |
//! | `gravity_derivatives/R` | [`gravity_derivatives`] | `computeGeneralizedGravityDerivatives` |
//! | `batch/<call>/R/B` | `rnea_batch`, `aba_batch`, `crba_batch`, `forward_kinematics_batch` on `B` states (per call; divide by `B` for the time per state) | — |
//! | `chain/<call>/N` | rnea, crba, aba on a random chain of N joints | — |
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_testkit::floats;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use linkwork_description::urdf::{UrdfOptions, read_urdf_file};
use linkwork_description::{Model, RandomModel};
use linkwork_dynamics::{
    Data, FrameDerivatives, aba, aba_derivatives, centroidal_dynamics_derivatives, crba,
    forward_kinematics_derivatives, frame_derivatives, gravity, gravity_derivatives,
    inverse_mass_matrix, nonlinear_effects, rnea, rnea_derivatives,
};
use linkwork_geometry::random::Rng;
use linkwork_kinematics::Reference;

/// One state: q, v, a, tau.
type State = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// The robots of `inputs.json`: (name, model, states).
fn robots() -> Vec<(String, Model, Vec<State>)> {
    let doc: serde_json::Value = serde_json::from_str(include_str!("inputs.json")).unwrap();
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    doc["robots"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(name, r)| {
            let path = format!("{root}/{}", r["file"].as_str().unwrap());
            let options = if r["floating"].as_bool().unwrap() {
                UrdfOptions::floating()
            } else {
                UrdfOptions::default()
            };
            let model = read_urdf_file(path.as_ref(), &options).unwrap().model;
            let states = r["states"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| (floats(&s["q"]), floats(&s["v"]), floats(&s["a"]), floats(&s["tau_in"])))
                .collect();
            (name.clone(), model, states)
        })
        .collect()
}

fn random_states(model: &Model, seed: u64) -> Vec<State> {
    let mut rng = Rng::seed_from_u64(seed);
    let vector = |rng: &mut Rng, scale: f64| -> Vec<f64> {
        (0..model.nv()).map(|_| rng.uniform_range(-scale, scale)).collect()
    };
    (0..16)
        .map(|_| {
            let q = model.random_configuration(&mut rng);
            (q, vector(&mut rng, 2.0), vector(&mut rng, 5.0), vector(&mut rng, 10.0))
        })
        .collect()
}

/// Cycles through the states.
struct Cycle<'a> {
    states: &'a [State],
    next: usize,
}

impl<'a> Cycle<'a> {
    fn new(states: &'a [State]) -> Self {
        Cycle { states, next: 0 }
    }

    #[inline(always)]
    fn next(&mut self) -> &'a State {
        let s = &self.states[self.next];
        self.next = (self.next + 1) % self.states.len();
        s
    }
}

fn dynamics(c: &mut Criterion) {
    let mut g = c.benchmark_group("dynamics");
    for (name, model, states) in robots() {
        let mut data = Data::new(&model);
        let mut kin = linkwork_kinematics::Data::new(&model);
        let mut s = Cycle::new(&states);
        g.bench_function(format!("rnea/{name}"), |b| {
            b.iter(|| {
                let (q, v, a, _) = s.next();
                black_box(rnea(&model, &mut data, q, v, a).unwrap());
            })
        });
        g.bench_function(format!("nle/{name}"), |b| {
            b.iter(|| {
                let (q, v, _, _) = s.next();
                black_box(nonlinear_effects(&model, &mut data, q, v).unwrap());
            })
        });
        g.bench_function(format!("gravity/{name}"), |b| {
            b.iter(|| {
                let (q, _, _, _) = s.next();
                black_box(gravity(&model, &mut data, q).unwrap());
            })
        });
        g.bench_function(format!("crba/{name}"), |b| {
            b.iter(|| {
                let (q, _, _, _) = s.next();
                black_box(crba(&model, &mut data, q).unwrap());
            })
        });
        g.bench_function(format!("aba/{name}"), |b| {
            b.iter(|| {
                let (q, v, _, tau) = s.next();
                black_box(aba(&model, &mut data, q, v, tau).unwrap());
            })
        });
        g.bench_function(format!("minv/{name}"), |b| {
            b.iter(|| {
                let (q, _, _, _) = s.next();
                black_box(inverse_mass_matrix(&model, &mut data, q).unwrap());
            })
        });
        g.bench_function(format!("fk/{name}"), |b| {
            b.iter(|| {
                let (q, _, _, _) = s.next();
                linkwork_kinematics::forward_kinematics(&model, &mut kin, q);
                black_box(&kin.joint_in_world);
            })
        });
        g.bench_function(format!("rnea_derivatives/{name}"), |b| {
            b.iter(|| {
                let (q, v, a, _) = s.next();
                black_box(rnea_derivatives(&model, &mut data, q, v, a).unwrap());
            })
        });
        g.bench_function(format!("aba_derivatives/{name}"), |b| {
            b.iter(|| {
                let (q, v, _, tau) = s.next();
                black_box(aba_derivatives(&model, &mut data, q, v, tau).unwrap());
            })
        });
        g.bench_function(format!("gravity_derivatives/{name}"), |b| {
            b.iter(|| {
                let (q, _, _, _) = s.next();
                black_box(gravity_derivatives(&model, &mut data, q).unwrap());
            })
        });
        // A frame on the last joint, as the Pinocchio timer takes.
        let last = model.njoints() - 1;
        let frame = model.frames().iter().position(|f| f.parent_joint == last).unwrap();
        let mut out = FrameDerivatives::new(&model);
        g.bench_function(format!("frame_derivatives/{name}"), |b| {
            b.iter(|| {
                let (q, v, a, _) = s.next();
                forward_kinematics_derivatives(&model, &mut data, q, v, a).unwrap();
                frame_derivatives(&model, &data, frame, Reference::Local, &mut out).unwrap();
                black_box(&out);
            })
        });
        g.bench_function(format!("centroidal_derivatives/{name}"), |b| {
            b.iter(|| {
                let (q, v, a, _) = s.next();
                black_box(centroidal_dynamics_derivatives(&model, &mut data, q, v, a).unwrap());
            })
        });
    }
    batches(&mut g);
    for n in [6, 12, 25, 50, 100] {
        let model = RandomModel::chain(n, 600 + n as u64).model();
        let states = random_states(&model, n as u64);
        let mut data = Data::new(&model);
        let mut s = Cycle::new(&states);
        g.bench_function(format!("chain/rnea/{n}"), |b| {
            b.iter(|| {
                let (q, v, a, _) = s.next();
                black_box(rnea(&model, &mut data, q, v, a).unwrap());
            })
        });
        g.bench_function(format!("chain/crba/{n}"), |b| {
            b.iter(|| {
                let (q, _, _, _) = s.next();
                black_box(crba(&model, &mut data, q).unwrap());
            })
        });
        g.bench_function(format!("chain/aba/{n}"), |b| {
            b.iter(|| {
                let (q, v, _, tau) = s.next();
                black_box(aba(&model, &mut data, q, v, tau).unwrap());
            })
        });
    }
    g.finish();
}

/// The batched kernels on UR5, Panda (7 DoF) and Talos with a free flyer at B = 4, 8, 64, 1024
/// states (the 16 states of `inputs.json`, cycled), against the scalar calls of the same robots
/// (`rnea/R`, …: one state per call).
fn batches(g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>) {
    use linkwork_dynamics::batch::{
        BatchData, aba_batch, crba_batch, forward_kinematics_batch, rnea_batch, to_lanes,
    };
    for (name, model, states) in robots() {
        if !["ur5", "panda7", "talos_ff"].contains(&name.as_str()) {
            continue;
        }
        for batch in [4, 8, 64, 1024] {
            let pick = |k: usize| -> Vec<f64> {
                let rows: Vec<&Vec<f64>> = (0..batch)
                    .map(|b| {
                        let s = &states[b % states.len()];
                        [&s.0, &s.1, &s.2, &s.3][k]
                    })
                    .collect();
                to_lanes(&rows)
            };
            let (q, v, a, tau) = (pick(0), pick(1), pick(2), pick(3));
            let mut data = BatchData::new(&model, batch);
            g.throughput(criterion::Throughput::Elements(batch as u64));
            g.bench_function(format!("batch/rnea/{name}/{batch}"), |b| {
                b.iter(|| black_box(rnea_batch(&model, &mut data, &q, &v, &a).unwrap()[0]))
            });
            g.bench_function(format!("batch/aba/{name}/{batch}"), |b| {
                b.iter(|| black_box(aba_batch(&model, &mut data, &q, &v, &tau).unwrap()[0]))
            });
            g.bench_function(format!("batch/crba/{name}/{batch}"), |b| {
                b.iter(|| black_box(crba_batch(&model, &mut data, &q).unwrap()[0]))
            });
            g.bench_function(format!("batch/fk/{name}/{batch}"), |b| {
                b.iter(|| black_box(forward_kinematics_batch(&model, &mut data, &q).unwrap()[0]))
            });
        }
    }
    g.throughput(criterion::Throughput::Elements(1));
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
