//! The batched kernels against the scalar ones, state by state, to 1e-12 relative: RNEA, ABA,
//! CRBA and forward kinematics on seeded random models (every joint kind) and on the vendor
//! robots of the benchmarks (UR5, Panda, Talos with a free flyer), for batch sizes around the
//! chunk widths; the rayon front ends; and the errors.

use crate::common::{random_models, random_state, structured_models};
use linkwork_description::Model;
use linkwork_description::urdf::{UrdfOptions, read_urdf_file};
use linkwork_dynamics::batch::{
    BatchData, aba_batch, crba_batch, forward_kinematics_batch, from_lanes, par_aba_batch,
    par_rnea_batch, rnea_batch, to_lanes,
};
use linkwork_dynamics::{Data, Error, aba, crba, rnea};
use linkwork_geometry::random::Rng;
use linkwork_testkit::{MaxAbs, fixture_path, max_diff};

fn vendor_robots() -> Vec<Model> {
    let load = |file: &str, options: &UrdfOptions| {
        read_urdf_file(&fixture_path("description", file), options).unwrap().model
    };
    vec![
        load("erd/ur_description/urdf/ur5_robot.urdf", &UrdfOptions::default()),
        load("erd/panda_description/urdf/panda.urdf", &UrdfOptions::default()),
        load("erd/talos_data/robots/talos_reduced.urdf", &UrdfOptions::floating()),
    ]
}

fn models() -> Vec<Model> {
    let mut models = random_models();
    models.extend(structured_models());
    models.extend(vendor_robots());
    models
}

/// `|got − want| ≤ 1e-12 · (1 + |want|_max)`, NaN-aware; returns the relative difference.
fn relative(got: &[f64], want: &[f64]) -> f64 {
    max_diff(got, want) / (1.0 + want.max_abs())
}

/// Random states of `model`: (q, v, a, tau) per state.
fn states(model: &Model, batch: usize, rng: &mut Rng) -> Vec<[Vec<f64>; 4]> {
    (0..batch)
        .map(|_| {
            let (q, v, a) = random_state(model, rng);
            let tau = (0..model.nv()).map(|_| rng.uniform_range(-10.0, 10.0)).collect();
            [q, v, a, tau]
        })
        .collect()
}

#[test]
fn batched_kernels_equal_the_scalar_ones() {
    let mut rng = Rng::seed_from_u64(31);
    let (mut compared, mut worst) = (0, 0.0f64);
    for model in models() {
        let mut data = Data::new(&model);
        let mut kin = linkwork_kinematics::Data::new(&model);
        for batch in [1, 3, 4, 5, 8, 13] {
            let s = states(&model, batch, &mut rng);
            let lanes = |k: usize| to_lanes(&s.iter().map(|x| x[k].clone()).collect::<Vec<_>>());
            let (q, v, a, tau) = (lanes(0), lanes(1), lanes(2), lanes(3));
            let mut bd = BatchData::new(&model, batch);
            let t = rnea_batch(&model, &mut bd, &q, &v, &a).unwrap().to_vec();
            let dd = aba_batch(&model, &mut bd, &q, &v, &tau).unwrap().to_vec();
            let m = crba_batch(&model, &mut bd, &q).unwrap().to_vec();
            let x = forward_kinematics_batch(&model, &mut bd, &q).unwrap().to_vec();
            for (b, [qb, vb, ab, taub]) in s.iter().enumerate() {
                let name = format!("{} B = {batch} state {b}", model.name());
                let e = [
                    relative(
                        &from_lanes(&t, batch, b),
                        rnea(&model, &mut data, qb, vb, ab).unwrap().as_slice(),
                    ),
                    relative(
                        &from_lanes(&dd, batch, b),
                        aba(&model, &mut data, qb, vb, taub).unwrap().as_slice(),
                    ),
                    relative(
                        &from_lanes(&m, batch, b),
                        crba(&model, &mut data, qb).unwrap().as_slice(),
                    ),
                ];
                linkwork_kinematics::forward_kinematics(&model, &mut kin, qb);
                let want: Vec<f64> = kin
                    .joint_in_world
                    .iter()
                    .flat_map(|p| {
                        let r = p.rotation.matrix();
                        r.iter().copied().chain(p.translation.iter().copied()).collect::<Vec<_>>()
                    })
                    .collect();
                let e_fk = relative(&from_lanes(&x, batch, b), &want);
                assert!(
                    e.iter().chain([&e_fk]).all(|e| *e <= 1e-12),
                    "{name}: relative differences of τ, q̈, M, X_WJ {e:?} {e_fk}"
                );
                worst = e.iter().fold(worst.max(e_fk), |w, x| w.max(*x));
                compared += 1;
            }
        }
    }
    println!("{compared} states, worst relative difference {worst:e}");
    assert!(compared >= 30 * 34, "{compared} states");
}

#[test]
fn the_rayon_front_ends_equal_the_single_thread_batch() {
    let mut rng = Rng::seed_from_u64(32);
    let model = vendor_robots().pop().unwrap();
    for batch in [1, 7, 100, 333] {
        let s = states(&model, batch, &mut rng);
        let lanes = |k: usize| to_lanes(&s.iter().map(|x| x[k].clone()).collect::<Vec<_>>());
        let (q, v, a, tau) = (lanes(0), lanes(1), lanes(2), lanes(3));
        let mut bd = BatchData::new(&model, batch);
        let want = rnea_batch(&model, &mut bd, &q, &v, &a).unwrap().to_vec();
        let mut got = vec![f64::NAN; want.len()];
        par_rnea_batch(&model, batch, &q, &v, &a, &mut got).unwrap();
        assert_eq!(got, want, "B = {batch}");
        let want = aba_batch(&model, &mut bd, &q, &v, &tau).unwrap().to_vec();
        let mut got = vec![f64::NAN; want.len()];
        par_aba_batch(&model, batch, &q, &v, &tau, &mut got).unwrap();
        assert_eq!(got, want, "B = {batch}");
    }
}

#[test]
fn bad_batches_are_errors_that_name_the_entry() {
    let model = vendor_robots().remove(0);
    let batch = 10;
    let mut rng = Rng::seed_from_u64(33);
    let s = states(&model, batch, &mut rng);
    let lanes = |k: usize| to_lanes(&s.iter().map(|x| x[k].clone()).collect::<Vec<_>>());
    let (q, mut v, a) = (lanes(0), lanes(1), lanes(2));
    let mut bd = BatchData::new(&model, batch);
    // v of state 3, coordinate 2: index 2·B + 3.
    v[2 * batch + 3] = f64::NAN;
    let e = rnea_batch(&model, &mut bd, &q, &v, &a).unwrap_err().to_string();
    assert!(e.contains("v[23]"), "{e}");
    v[2 * batch + 3] = 1e200;
    let e = rnea_batch(&model, &mut bd, &q, &v, &a).unwrap_err();
    assert!(matches!(&e, Error::Overflow { output, .. } if output.ends_with("of state 3")), "{e}");
    // A Data of another model.
    let other = vendor_robots().remove(1);
    let mut wrong = BatchData::new(&other, batch);
    let e = rnea_batch(&model, &mut wrong, &q, &lanes(1), &a).unwrap_err().to_string();
    assert!(e.contains("made for a model"), "{e}");
    // A joint that moves no inertia: ABA fails naming it and the state.
    let massless = linkwork_description::ModelBuilder::new("massless")
        .link("base")
        .joint(linkwork_description::Joint::new(
            "j",
            linkwork_description::JointType::Continuous,
            "base",
            "tip",
        ))
        .build(linkwork_description::RootJoint::Fixed)
        .unwrap();
    let mut bd = BatchData::new(&massless, 2);
    let q = to_lanes(&[vec![1.0, 0.0], vec![0.0, 1.0]]);
    let e = aba_batch(&massless, &mut bd, &q, &[0.0; 2], &[1.0; 2]).unwrap_err().to_string();
    assert!(e.contains("joint \"j\" of state 0"), "{e}");
}
