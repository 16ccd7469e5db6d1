//! Against Pinocchio 4.1.0: τ (RNEA), q̈ (ABA and CRBA + factorisation), M (CRBA), M⁻¹, g, nle,
//! centre of mass (position, velocity, acceleration, Jacobian) and energies, to 1e-9: the UR5
//! reference of `../shared/reference/pinocchio/` and the fixture of `cargo xtask oracle dynamics`
//! (example-robot-data's UR5, Panda arm and Panda with fingers, Talos fixed and floating; the
//! PUMA 560, floating biped, two-link and planar 3R of `robots/`; armature on one Panda).

use linkwork_description::Model;
use linkwork_description::urdf::{UrdfOptions, read_urdf_file};
use linkwork_dynamics::{
    Data, aba, center_of_mass_acceleration, center_of_mass_jacobian, centroidal_momentum,
    centroidal_momentum_matrix, coriolis_matrix, crba, forward_dynamics, gravity,
    inverse_mass_matrix, kinetic_energy, nonlinear_effects, potential_energy, rnea,
};
use linkwork_testkit::{MaxAbs, array, fixture, fixture_path, floats, matrix, max_diff};
use serde_json::Value;

#[test]
fn ur5_agrees_with_pinocchio() {
    let reference = fixture("description", "ur5_ref.json");
    let path = fixture_path("description", "erd/ur_description/urdf/ur5_robot.urdf");
    let model = read_urdf_file(&path, &UrdfOptions::default()).unwrap().model;
    let mut data = Data::new(&model);
    let mut worst = [0.0f64; 6];
    for s in array(&reference["samples"], 20) {
        let (q, v, a) = (floats(&s["q"]), floats(&s["v"]), floats(&s["a"]));
        let tau_in = floats(&s["tau_in"]);
        let d = [
            max_diff(
                rnea(&model, &mut data, &q, &v, &a).unwrap().as_slice(),
                &floats(&s["tau_rnea"]),
            ),
            max_diff(
                aba(&model, &mut data, &q, &v, &tau_in).unwrap().as_slice(),
                &floats(&s["ddq_aba"]),
            ),
            max_diff(
                forward_dynamics(&model, &mut data, &q, &v, &tau_in).unwrap().as_slice(),
                &floats(&s["ddq_aba"]),
            ),
            (crba(&model, &mut data, &q).unwrap() - matrix(&s["M"])).max_abs(),
            max_diff(gravity(&model, &mut data, &q).unwrap().as_slice(), &floats(&s["g"])),
            max_diff(
                nonlinear_effects(&model, &mut data, &q, &v).unwrap().as_slice(),
                &floats(&s["nle"]),
            ),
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
    let reference = fixture("dynamics", "pinocchio_dynamics.json");
    for entry in array(&reference["models"], 10) {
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
        // A NaN difference counts as infinite (f64::max would drop it).
        let mut record = |what: &'static str, d: f64| {
            let d = if d.is_nan() { f64::INFINITY } else { d };
            match worst.iter_mut().find(|w| w.0 == what) {
                Some(w) => w.1 = w.1.max(d),
                None => worst.push((what, d)),
            }
        };
        for s in array(&entry["samples"], 3) {
            let (q, v, a) = (floats(&s["q"]), floats(&s["v"]), floats(&s["a"]));
            let tau_in = floats(&s["tau_in"]);
            record(
                "tau",
                max_diff(
                    rnea(&model, &mut data, &q, &v, &a).unwrap().as_slice(),
                    &floats(&s["tau"]),
                ),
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
            record("M", (crba(&model, &mut data, &q).unwrap() - matrix(&s["M"])).max_abs());
            let minv = inverse_mass_matrix(&model, &mut data, &q).unwrap();
            // M⁻¹ of an ill-conditioned M (the PUMA's wrist: κ ≈ 1e5 and more) is compared relative to
            // its size; its products with torques (ddq above) are held to 1e-9 absolute.
            let minv_ref = matrix(&s["Minv"]);
            record("Minv (relative)", (minv - &minv_ref).max_abs() / minv_ref.max_abs().max(1.0));
            record(
                "g",
                max_diff(gravity(&model, &mut data, &q).unwrap().as_slice(), &floats(&s["g"])),
            );
            record(
                "nle",
                max_diff(
                    nonlinear_effects(&model, &mut data, &q, &v).unwrap().as_slice(),
                    &floats(&s["nle"]),
                ),
            );
            center_of_mass_acceleration(&model, &mut data, &q, &v, &a).unwrap();
            record("com", max_diff(data.com.as_slice(), &floats(&s["com"])));
            record("vcom", max_diff(data.com_velocity.as_slice(), &floats(&s["vcom"])));
            record("acom", max_diff(data.com_acceleration.as_slice(), &floats(&s["acom"])));
            let jcom = center_of_mass_jacobian(&model, &mut data, &q).unwrap();
            let jcom = nalgebra::DMatrix::from_fn(3, model.nv(), |r, c| jcom[(r, c)]);
            record("Jcom", (jcom - matrix(&s["Jcom"])).max_abs());
            let c = coriolis_matrix(&model, &mut data, &q, &v).unwrap();
            record("C", (c - matrix(&s["C"])).max_abs());
            let ag = centroidal_momentum_matrix(&model, &mut data, &q).unwrap();
            let ag = nalgebra::DMatrix::from_fn(6, model.nv(), |r, c| ag[(r, c)]);
            record("Ag", (ag - matrix(&s["Ag"])).max_abs());
            let hg = centroidal_momentum(&model, &mut data, &q, &v).unwrap().to_vector6();
            record("hg", max_diff(hg.as_slice(), &floats(&s["hg"])));
            let t = kinetic_energy(&model, &mut data, &q, &v).unwrap();
            record("kinetic", (t - s["kinetic_energy"].as_f64().unwrap()).abs());
            let u = potential_energy(&model, &mut data, &q).unwrap();
            record("potential", (u - s["potential_energy"].as_f64().unwrap()).abs());
        }
        println!("{name}: {worst:?}");
        assert!(worst.iter().all(|w| w.1 <= 1e-9), "{name}: worst differences {worst:?}");
    }
}

/// The joint-torque regressor and the body parameters against Pinocchio's
/// `computeJointTorqueRegressor` and `toDynamicParameters` (fixture `pinocchio_regressor.json`
/// of `cargo xtask oracle dynamics`), to 1e-9 relative to each matrix's largest entry; and
/// `Y π` is Pinocchio's τ.
#[test]
fn the_joint_torque_regressor_agrees_with_pinocchio() {
    use linkwork_dynamics::{joint_torque_regressor, model_parameters};
    let reference = fixture("dynamics", "pinocchio_regressor.json");
    let mut compared = 0;
    for entry in array(&reference["models"], 6) {
        let name = entry["name"].as_str().unwrap();
        let path =
            format!("{}/../../{}", env!("CARGO_MANIFEST_DIR"), entry["file"].as_str().unwrap());
        let options = if entry["floating"].as_bool().unwrap() {
            UrdfOptions::floating()
        } else {
            UrdfOptions::default()
        };
        let model = read_urdf_file(path.as_ref(), &options).unwrap().model;
        let pi = model_parameters(&model);
        let want_pi = floats(&entry["parameters"]);
        assert_eq!(pi.len(), want_pi.len(), "{name}: parameter count");
        let scale = want_pi.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let d = max_diff(pi.as_slice(), &want_pi);
        assert!(d <= 1e-9 * scale, "{name}: parameters differ by {d}");
        let mut data = Data::new(&model);
        for s in array(&entry["samples"], 1) {
            let (q, v, a) = (floats(&s["q"]), floats(&s["v"]), floats(&s["a"]));
            let y = joint_torque_regressor(&model, &mut data, &q, &v, &a).unwrap().clone();
            let want = matrix(&s["Y"]);
            assert_eq!((y.nrows(), y.ncols()), (want.nrows(), want.ncols()), "{name}");
            let scale = want.max_abs().max(1.0);
            let d = (&y - &want).max_abs();
            assert!(d <= 1e-9 * scale, "{name}: Y differs by {d} (largest entry {scale})");
            let tau = floats(&s["tau"]);
            let tau_scale = tau.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            let d = max_diff((&y * &pi).as_slice(), &tau);
            assert!(d <= 1e-9 * tau_scale, "{name}: Y π differs from τ by {d}");
            compared += 1;
        }
    }
    assert!(compared >= 10, "{compared} samples");
}

/// The derivatives of RNEA (with and without external forces), ABA (both) and gravity against
/// Pinocchio's `computeRNEADerivatives`, `computeABADerivatives` and
/// `computeGeneralizedGravityDerivatives` (fixture `pinocchio_derivatives.json` of
/// `cargo xtask oracle dynamics`), each matrix to 1e-9 relative to its largest entry (at least
/// 1), NaN-aware, on every fixture robot including Talos with a free flyer.
#[test]
fn derivatives_agree_with_pinocchio() {
    use linkwork_dynamics::{
        aba_derivatives, aba_derivatives_with_external_forces, gravity_derivatives,
        rnea_derivatives, rnea_derivatives_with_external_forces,
    };
    use nalgebra::DMatrix;
    let reference = fixture("dynamics", "pinocchio_derivatives.json");
    let mut compared = 0;
    for entry in array(&reference["models"], 10) {
        let name = entry["name"].as_str().unwrap();
        let model = load(entry);
        let mut data = Data::new(&model);
        let mut worst = Worst::default();
        let mut record =
            |what: &str, got: &DMatrix<f64>, want: &Value| worst.record(what, got.as_view(), want);
        for s in array(&entry["samples"], 2) {
            let (q, v, a) = (floats(&s["q"]), floats(&s["v"]), floats(&s["a"]));
            let tau = floats(&s["tau_in"]);
            let mut f_ext = vec![linkwork_geometry::Force::zero()];
            for f in array(&s["fext"], model.njoints() - 1) {
                f_ext.push(linkwork_geometry::Force::from_vector6(
                    &nalgebra::Vector6::from_column_slice(&floats(f)),
                ));
            }
            assert_eq!(f_ext.len(), model.njoints(), "{name}: wrenches");
            let d = rnea_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            record("dtau_dq", d.dtau_dq, &s["dtau_dq"]);
            record("dtau_dv", d.dtau_dv, &s["dtau_dv"]);
            record("dtau_da", d.dtau_da, &s["dtau_da"]);
            let d = rnea_derivatives_with_external_forces(&model, &mut data, &q, &v, &a, &f_ext)
                .unwrap();
            record("dtau_dq fext", d.dtau_dq, &s["dtau_dq_fext"]);
            record("dtau_dv fext", d.dtau_dv, &s["dtau_dv_fext"]);
            let d = aba_derivatives(&model, &mut data, &q, &v, &tau).unwrap();
            record("ddq_dq", d.ddq_dq, &s["ddq_dq"]);
            record("ddq_dv", d.ddq_dv, &s["ddq_dv"]);
            record("ddq_dtau", d.ddq_dtau, &s["ddq_dtau"]);
            let d = aba_derivatives_with_external_forces(&model, &mut data, &q, &v, &tau, &f_ext)
                .unwrap();
            record("ddq_dq fext", d.ddq_dq, &s["ddq_dq_fext"]);
            record("ddq_dv fext", d.ddq_dv, &s["ddq_dv_fext"]);
            record("dg_dq", gravity_derivatives(&model, &mut data, &q).unwrap(), &s["dg_dq"]);
            compared += 1;
        }
        let worst = worst.0;
        println!("{name}: {worst:?}");
        assert_eq!(worst.len(), 11, "{name}: every quantity compared");
        assert!(worst.iter().all(|w| w.1 <= 1e-9), "{name}: worst relative differences {worst:?}");
    }
    assert!(compared >= 20, "{compared} samples");
}

/// The worst relative difference (to the reference's largest entry, at least 1; NaN counts as
/// infinite) per quantity over a robot's samples.
#[derive(Default)]
struct Worst(Vec<(String, f64)>);

impl Worst {
    fn record(&mut self, what: &str, got: nalgebra::DMatrixView<'_, f64>, want: &Value) {
        let want = matrix(want);
        assert_eq!(got.shape(), want.shape(), "{what}");
        let d = (got - &want).max_abs() / want.max_abs().max(1.0);
        let d = if d.is_nan() { f64::INFINITY } else { d };
        match self.0.iter_mut().find(|w| w.0 == what) {
            Some(w) => w.1 = w.1.max(d),
            None => self.0.push((what.to_string(), d)),
        }
    }
}

/// Pinocchio's `computeForwardKinematicsDerivatives` with `getFrameVelocityDerivatives` and
/// `getFrameAccelerationDerivatives` in LOCAL, WORLD and LOCAL_WORLD_ALIGNED (the fixture's
/// frame of each robot), `getCenterOfMassVelocityDerivatives` and
/// `computeCentroidalDynamicsDerivatives`, to 1e-9 relative, on every fixture robot.
#[test]
fn kinematics_and_centroidal_derivatives_agree_with_pinocchio() {
    use linkwork_dynamics::{
        FrameDerivatives, center_of_mass_velocity_derivatives, centroidal_dynamics_derivatives,
        forward_kinematics_derivatives, frame_derivatives,
    };
    use linkwork_kinematics::Reference;
    let reference = fixture("dynamics", "pinocchio_derivatives.json");
    let mut compared = 0;
    for entry in array(&reference["models"], 10) {
        let name = entry["name"].as_str().unwrap();
        let model = load(entry);
        let frame = model.frame_index(entry["frame"].as_str().unwrap()).unwrap();
        let mut data = Data::new(&model);
        let mut out = FrameDerivatives::new(&model);
        let mut worst = Worst::default();
        for s in array(&entry["samples"], 2) {
            let (q, v, a) = (floats(&s["q"]), floats(&s["v"]), floats(&s["a"]));
            forward_kinematics_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            for (key, reference) in [
                ("local", Reference::Local),
                ("world", Reference::World),
                ("local_world_aligned", Reference::LocalWorldAligned),
            ] {
                frame_derivatives(&model, &data, frame, reference, &mut out).unwrap();
                let want = &s["frame"][key];
                for (what, got) in [
                    ("dv_dq", &out.dv_dq),
                    ("dv_dv", &out.dv_dv),
                    ("da_dq", &out.da_dq),
                    ("da_dv", &out.da_dv),
                    ("da_da", &out.da_da),
                ] {
                    worst.record(&format!("{key} {what}"), got.as_view(), &want[what]);
                }
            }
            let d = center_of_mass_velocity_derivatives(&model, &mut data, &q, &v).unwrap();
            worst.record("dvcom_dq", d.as_view(), &s["dvcom_dq"]);
            let d = centroidal_dynamics_derivatives(&model, &mut data, &q, &v, &a).unwrap();
            worst.record("dh_dq", d.dh_dq.as_view(), &s["dh_dq"]);
            worst.record("dhdot_dq", d.dhdot_dq.as_view(), &s["dhdot_dq"]);
            worst.record("dhdot_dv", d.dhdot_dv.as_view(), &s["dhdot_dv"]);
            worst.record("dhdot_da", d.dhdot_da.as_view(), &s["dhdot_da"]);
            compared += 1;
        }
        println!("{name}: {:?}", worst.0);
        assert_eq!(worst.0.len(), 20, "{name}: every quantity compared");
        assert!(
            worst.0.iter().all(|w| w.1 <= 1e-9),
            "{name}: worst relative differences {:?}",
            worst.0
        );
    }
    assert!(compared >= 20, "{compared} samples");
}
