//! Against Pinocchio 4.1.0: τ (RNEA), q̈ (ABA and CRBA + factorisation), M (CRBA), M⁻¹, g, nle,
//! centre of mass (position, velocity, acceleration, Jacobian) and energies, to 1e-9: the UR5
//! reference of `../shared/reference/pinocchio/` and the fixture of `cargo xtask oracle dynamics`
//! (example-robot-data's UR5, Panda arm and Panda with fingers, Talos fixed and floating; the
//! PUMA 560, floating biped, two-link and planar 3R of `robots/`; armature on one Panda).
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_description::Model;
use linkwork_description::urdf::{UrdfOptions, read_urdf_file};
use linkwork_dynamics::{
    Data, aba, center_of_mass_acceleration, center_of_mass_jacobian, centroidal_momentum,
    centroidal_momentum_matrix, coriolis_matrix, crba, forward_dynamics, gravity,
    inverse_mass_matrix, kinetic_energy, nonlinear_effects, potential_energy, rnea,
};
use nalgebra::DMatrix;
use serde_json::Value;

fn fixture(name: &str) -> Value {
    let path = format!("{}/tests/fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn matrix(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(floats).collect();
    DMatrix::from_fn(rows.len(), rows[0].len(), |r, c| rows[r][c])
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn ur5_agrees_with_pinocchio() {
    let reference = fixture("ur5_ref.json");
    let path = format!("{}/tests/fixtures/erd/ur5_robot.urdf", env!("CARGO_MANIFEST_DIR"));
    let model = read_urdf_file(path.as_ref(), &UrdfOptions::default()).unwrap().model;
    let mut data = Data::new(&model);
    let mut worst = [0.0f64; 6];
    for s in reference["samples"].as_array().unwrap() {
        let (q, v, a) = (floats(&s["q"]), floats(&s["v"]), floats(&s["a"]));
        let tau_in = floats(&s["tau_in"]);
        let d = [
            max_diff(rnea(&model, &mut data, &q, &v, &a).as_slice(), &floats(&s["tau_rnea"])),
            max_diff(
                aba(&model, &mut data, &q, &v, &tau_in).unwrap().as_slice(),
                &floats(&s["ddq_aba"]),
            ),
            max_diff(
                forward_dynamics(&model, &mut data, &q, &v, &tau_in).unwrap().as_slice(),
                &floats(&s["ddq_aba"]),
            ),
            (crba(&model, &mut data, &q) - matrix(&s["M"])).abs().max(),
            max_diff(gravity(&model, &mut data, &q).as_slice(), &floats(&s["g"])),
            max_diff(nonlinear_effects(&model, &mut data, &q, &v).as_slice(), &floats(&s["nle"])),
        ];
        for (w, x) in worst.iter_mut().zip(d) {
            *w = w.max(x);
        }
    }
    // tau, ddq (ABA), ddq (CRBA + LTDL), M, g, nle.
    assert!(worst.iter().all(|&w| w <= 1e-9), "worst differences {worst:?}");
}

fn load(entry: &Value) -> Model {
    let path = format!("{}/../../{}", env!("CARGO_MANIFEST_DIR"), entry["file"].as_str().unwrap());
    let options = if entry["floating"].as_bool().unwrap() {
        UrdfOptions::floating()
    } else {
        UrdfOptions::default()
    };
    let model = read_urdf_file(path.as_ref(), &options).unwrap().model;
    let armature = entry["armature"].as_f64().unwrap();
    model.clone().with_armature(&vec![armature; model.nv()]).unwrap()
}

#[test]
fn every_fixture_robot_agrees_with_pinocchio() {
    let reference = fixture("pinocchio_dynamics.json");
    for entry in reference["models"].as_array().unwrap() {
        let name = entry["name"].as_str().unwrap();
        let model = load(entry);
        assert_eq!(model.nv(), entry["nv"].as_u64().unwrap() as usize, "{name}");
        let names: Vec<&str> = model.joints()[1..]
            .iter()
            .map(|j| j.name.as_str())
            .filter(|n| *n != "root_joint")
            .collect();
        let want: Vec<&str> = entry["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j.as_str().unwrap())
            .filter(|n| *n != "root_joint")
            .collect();
        assert_eq!(names, want, "{name}: joint order");
        let mut data = Data::new(&model);
        let mut worst: Vec<(&str, f64)> = Vec::new();
        let mut record = |what: &'static str, d: f64| match worst.iter_mut().find(|w| w.0 == what) {
            Some(w) => w.1 = w.1.max(d),
            None => worst.push((what, d)),
        };
        for s in entry["samples"].as_array().unwrap() {
            let (q, v, a) = (floats(&s["q"]), floats(&s["v"]), floats(&s["a"]));
            let tau_in = floats(&s["tau_in"]);
            record(
                "tau",
                max_diff(rnea(&model, &mut data, &q, &v, &a).as_slice(), &floats(&s["tau"])),
            );
            record(
                "ddq aba",
                max_diff(
                    aba(&model, &mut data, &q, &v, &tau_in).unwrap().as_slice(),
                    &floats(&s["ddq"]),
                ),
            );
            let fd = forward_dynamics(&model, &mut data, &q, &v, &tau_in).unwrap();
            record("ddq crba", max_diff(fd.as_slice(), &floats(&s["ddq"])));
            record("M", (crba(&model, &mut data, &q) - matrix(&s["M"])).abs().max());
            let minv = inverse_mass_matrix(&model, &mut data, &q).unwrap();
            // M⁻¹ of an ill-conditioned M (the PUMA's wrist: κ ≈ 1e5 and more) is compared relative to
            // its size; its products with torques (ddq above) are held to 1e-9 absolute.
            let minv_ref = matrix(&s["Minv"]);
            record(
                "Minv (relative)",
                (minv - &minv_ref).abs().max() / minv_ref.abs().max().max(1.0),
            );
            record("g", max_diff(gravity(&model, &mut data, &q).as_slice(), &floats(&s["g"])));
            record(
                "nle",
                max_diff(
                    nonlinear_effects(&model, &mut data, &q, &v).as_slice(),
                    &floats(&s["nle"]),
                ),
            );
            center_of_mass_acceleration(&model, &mut data, &q, &v, &a);
            record("com", max_diff(data.com.as_slice(), &floats(&s["com"])));
            record("vcom", max_diff(data.com_velocity.as_slice(), &floats(&s["vcom"])));
            record("acom", max_diff(data.com_acceleration.as_slice(), &floats(&s["acom"])));
            let jcom = center_of_mass_jacobian(&model, &mut data, &q);
            let jcom = nalgebra::DMatrix::from_fn(3, model.nv(), |r, c| jcom[(r, c)]);
            record("Jcom", (jcom - matrix(&s["Jcom"])).abs().max());
            let c = coriolis_matrix(&model, &mut data, &q, &v);
            record("C", (c - matrix(&s["C"])).abs().max());
            let ag = centroidal_momentum_matrix(&model, &mut data, &q);
            let ag = nalgebra::DMatrix::from_fn(6, model.nv(), |r, c| ag[(r, c)]);
            record("Ag", (ag - matrix(&s["Ag"])).abs().max());
            let hg = centroidal_momentum(&model, &mut data, &q, &v).to_vector6();
            record("hg", max_diff(hg.as_slice(), &floats(&s["hg"])));
            let t = kinetic_energy(&model, &mut data, &q, &v);
            record("kinetic", (t - s["kinetic_energy"].as_f64().unwrap()).abs());
            let u = potential_energy(&model, &mut data, &q);
            record("potential", (u - s["potential_energy"].as_f64().unwrap()).abs());
        }
        println!("{name}: {worst:?}");
        assert!(worst.iter().all(|w| w.1 <= 1e-9), "{name}: worst differences {worst:?}");
    }
}
