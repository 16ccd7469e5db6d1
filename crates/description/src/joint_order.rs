//! Joint vectors by name: a caller's list of joint values, in the caller's order, mapped onto a
//! model's configuration `q` and velocity-like vectors `v` and back. What a command line, a
//! controller or a recorded trajectory needs to talk to a model without knowing its joint order
//! or its coordinates (a continuous joint is one angle for the caller, `cos θ, sin θ` in `q`).

use crate::error::{Error, Result};
use crate::joint::JointKind;
use crate::model::Model;

/// The names of a free-flyer root's velocity entries, as [`JointOrder::velocity_names`] gives
/// them: linear then angular, in the body frame.
const BASE_VELOCITY: [&str; 6] = ["x", "y", "z", "wx", "wy", "wz"];

/// A caller's order of a model's one-degree-of-freedom joints (revolute, prismatic, continuous),
/// with one value per joint, and a free-flyer root's coordinates first when the model has one:
/// 7 values of `q` (`x y z qx qy qz qw`) and 6 of `v` (`[v; ω]` in the body frame).
///
/// ```
/// use linkwork_description::{JointOrder, robots, urdf::UrdfOptions};
/// # fn main() -> Result<(), linkwork_description::Error> {
/// let model = robots::load("planar2r", &UrdfOptions::default())?.model;
/// let order = JointOrder::new(&model, Some(&["joint2".to_owned(), "joint1".to_owned()]))?;
/// let q = order.q(&model, &[0.5, -0.2], "q")?;
/// assert_eq!(q, [-0.2, 0.5]);
/// assert_eq!(order.values_of(&q), [0.5, -0.2]);
/// # Ok(()) }
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct JointOrder {
    /// The one-DoF joints in model order, with their offsets in `q` and `v`.
    names: Vec<String>,
    idx_q: Vec<usize>,
    idx_v: Vec<usize>,
    continuous: Vec<bool>,
    /// `perm[k]`: the joint (index into `names`) of the caller's value `k`.
    perm: Vec<usize>,
    /// The model has a free-flyer root, whose coordinates come first.
    floating: bool,
}

fn invalid(message: String) -> Error {
    Error::Configuration(message)
}

fn ensure_finite(values: &[f64], what: &str) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(invalid(format!("{what}[{i}] = {} is not finite", values[i]))),
        None => Ok(()),
    }
}

impl JointOrder {
    /// How far a free-flyer quaternion's norm may be from 1 in [`q`](Self::q): the algorithms
    /// normalise it, but a vector whose quaternion is off is more likely a mistake than a
    /// convention.
    pub const QUATERNION_TOLERANCE: f64 = 1e-6;

    /// The order `caller` gives (every one-DoF joint of `model` exactly once, by name), or the
    /// model's own order when `None`.
    ///
    /// # Errors
    /// [`Error::Configuration`] naming an unknown, repeated or missing joint, or a joint with
    /// more than one degree of freedom (other than a free-flyer root).
    pub fn new(model: &Model, caller: Option<&[String]>) -> Result<JointOrder> {
        let (mut names, mut idx_q, mut idx_v, mut continuous) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (i, j) in model.joints().iter().enumerate().skip(1) {
            match j.kind {
                JointKind::Revolute(_) | JointKind::Prismatic(_) | JointKind::Continuous(_) => {}
                // A free-flyer root is not a joint value: its coordinates come first.
                JointKind::FreeFlyer if i == 1 => continue,
                _ => {
                    return Err(invalid(format!(
                        "joint \"{}\" is {}: joint vectors by name take robots whose joints have one degree of freedom",
                        j.name,
                        j.kind.name()
                    )));
                }
            }
            names.push(j.name.clone());
            idx_q.push(j.idx_q);
            idx_v.push(j.idx_v);
            continuous.push(matches!(j.kind, JointKind::Continuous(_)));
        }
        let perm = match caller {
            None => (0..names.len()).collect(),
            Some(list) => {
                let mut taken = vec![false; names.len()];
                let mut perm = Vec::with_capacity(list.len());
                for n in list {
                    let Some(k) = names.iter().position(|m| m == n) else {
                        return Err(invalid(format!(
                            "joint_names: \"{n}\" is not a joint of {} (joints: {})",
                            model.name(),
                            names.join(", ")
                        )));
                    };
                    if std::mem::replace(&mut taken[k], true) {
                        return Err(invalid(format!("joint_names: \"{n}\" is listed twice")));
                    }
                    perm.push(k);
                }
                if perm.len() != names.len() {
                    let missing: Vec<&str> = (0..names.len())
                        .filter(|&k| !taken[k])
                        .map(|k| names[k].as_str())
                        .collect();
                    return Err(invalid(format!("joint_names: missing {}", missing.join(", "))));
                }
                perm
            }
        };
        // A free-flyer first joint: the root's, or a URDF's `floating` joint from the world link.
        let floating = model.joints().get(1).is_some_and(|j| j.kind == JointKind::FreeFlyer);
        Ok(JointOrder { names, idx_q, idx_v, continuous, perm, floating })
    }

    /// The number of joint values (a free-flyer root's coordinates not counted).
    pub fn len(&self) -> usize {
        self.perm.len()
    }

    /// `true` when the model has no one-DoF joint.
    pub fn is_empty(&self) -> bool {
        self.perm.is_empty()
    }

    /// `true` when the model has a free-flyer root, whose coordinates come first.
    pub fn floating(&self) -> bool {
        self.floating
    }

    /// The joint names in the caller's order (len [`len`](Self::len)).
    pub fn joint_names(&self) -> Vec<String> {
        self.perm.iter().map(|&k| self.names[k].clone()).collect()
    }

    /// The names of the entries of [`v`](Self::v)'s input and [`velocity_values`](Self::velocity_values)'s
    /// output: `root_joint.x … root_joint.wz` first for a free-flyer root, then the joints.
    pub fn velocity_names(&self) -> Vec<String> {
        let base = if self.floating { &BASE_VELOCITY[..] } else { &[] };
        base.iter().map(|c| format!("root_joint.{c}")).chain(self.joint_names()).collect()
    }

    /// The model's velocity index of the caller's joint value `k`.
    ///
    /// # Panics
    /// If `k ≥ len()`.
    pub fn v_index(&self, k: usize) -> usize {
        self.idx_v[self.perm[k]]
    }

    /// The model's `q` (len nq) from the caller's values: a free-flyer root's 7 coordinates
    /// first if the model has one, then one value per joint (rad or m; an angle for a
    /// continuous joint); `what` names the vector in errors. The root of a fixed-base model
    /// is at the neutral configuration.
    ///
    /// # Errors
    /// [`Error::Configuration`] for a wrong number of values, a NaN or infinity (naming
    /// `what[i]`), a root quaternion whose norm is not 1 within
    /// [`QUATERNION_TOLERANCE`](Self::QUATERNION_TOLERANCE), a mimic value that contradicts its
    /// leader, or translational coordinates beyond [`Model::check_extent`].
    pub fn q(&self, model: &Model, values: &[f64], what: &str) -> Result<Vec<f64>> {
        let joints = self.split(model, values, 7, what)?;
        let mut q = model.neutral();
        for (k, &m) in self.perm.iter().enumerate() {
            let i = self.idx_q[m];
            if self.continuous[m] {
                q[i] = joints[k].cos();
                q[i + 1] = joints[k].sin();
            } else {
                q[i] = joints[k];
            }
        }
        if self.floating {
            ensure_finite(&values[..7], what)?;
            let norm = values[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
            if (norm - 1.0).abs() > Self::QUATERNION_TOLERANCE {
                return Err(invalid(format!(
                    "{what}[3..7]: the base quaternion has norm {norm}, not 1 (within {:e})",
                    Self::QUATERNION_TOLERANCE
                )));
            }
            q[..7].copy_from_slice(&values[..7]);
        }
        self.check_mimics(model, &q, joints, what)?;
        model.check_extent(&q, what)?;
        Ok(q)
    }

    /// How far (rad or m) a mimic joint's given value may be from `multiplier · leader + offset`.
    pub const MIMIC_TOLERANCE: f64 = 1e-9;

    /// Each mimic joint's value follows its leader's (within [`MIMIC_TOLERANCE`](Self::MIMIC_TOLERANCE)):
    /// a caller's vector that contradicts a mimic relation is refused, naming both joints.
    fn check_mimics(&self, model: &Model, q: &[f64], joints: &[f64], what: &str) -> Result<()> {
        if model.mimics().is_empty() {
            return Ok(());
        }
        let mut follows = q.to_vec();
        model.apply_mimics(&mut follows);
        // The caller's index of a model joint.
        let caller_index = |joint: usize| {
            let name = &model.joint(joint).name;
            let m = self.names.iter().position(|n| n == name)?;
            self.perm.iter().position(|&p| p == m)
        };
        for mimic in model.mimics() {
            let jm = model.joint(mimic.joint);
            let r = jm.idx_q..jm.idx_q + jm.nq();
            let off = q[r.clone()]
                .iter()
                .zip(&follows[r])
                .any(|(a, b)| (a - b).abs() > Self::MIMIC_TOLERANCE * (1.0 + b.abs()));
            if !off {
                continue;
            }
            let (Some(k), Some(kt)) = (caller_index(mimic.joint), caller_index(mimic.target))
            else {
                continue;
            };
            let want = mimic.multiplier * joints[kt] + mimic.offset;
            return Err(invalid(format!(
                "{what}[{k}] = {} for mimic joint \"{}\" contradicts its leader \"{}\" ({what}[{kt}] = {}): a mimic joint follows its leader, here {want} (= {} · {} + {})",
                joints[k],
                jm.name,
                model.joint(mimic.target).name,
                joints[kt],
                mimic.multiplier,
                joints[kt],
                mimic.offset
            )));
        }
        Ok(())
    }

    /// A velocity-like vector of the model (len nv: velocity, acceleration, effort) from the
    /// caller's values: a free-flyer root's 6 entries first if the model has one, then one
    /// value per joint.
    ///
    /// # Errors
    /// [`Error::Configuration`] for a wrong number of values or a NaN or infinity.
    pub fn v(&self, model: &Model, values: &[f64], what: &str) -> Result<Vec<f64>> {
        let joints = self.split(model, values, 6, what)?;
        let nb = values.len() - joints.len();
        ensure_finite(&values[..nb], what)?;
        let mut v = vec![0.0; model.nv()];
        v[..nb].copy_from_slice(&values[..nb]);
        for (k, &m) in self.perm.iter().enumerate() {
            v[self.idx_v[m]] = joints[k];
        }
        Ok(v)
    }

    /// The caller's joint values from the model's `q` (len nq): one per joint, an angle
    /// (`atan2(sin, cos)`) for a continuous joint; a free-flyer root's coordinates are left out.
    pub fn values_of(&self, q: &[f64]) -> Vec<f64> {
        self.perm
            .iter()
            .map(|&m| {
                let i = self.idx_q[m];
                if self.continuous[m] { q[i + 1].atan2(q[i]) } else { q[i] }
            })
            .collect()
    }

    /// The model's velocity index of each entry of the caller's velocity-like vectors: a
    /// free-flyer root's `0..6` first if the model has one, then the joints' (see
    /// [`velocity_names`](Self::velocity_names)).
    pub fn velocity_indices(&self) -> Vec<usize> {
        let nb = if self.floating { 6 } else { 0 };
        (0..nb).chain(self.perm.iter().map(|&m| self.idx_v[m])).collect()
    }

    /// A velocity-like vector of the model (len nv) in the caller's order: a free-flyer root's
    /// 6 entries first if the model has one, then the joints (see
    /// [`velocity_names`](Self::velocity_names)).
    pub fn velocity_values(&self, v: &[f64]) -> Vec<f64> {
        self.velocity_indices().into_iter().map(|i| v[i]).collect()
    }

    /// The joint values of `values`, after a free-flyer root's `base` entries if the model has
    /// one; checked for their number and that they are finite.
    fn split<'v>(
        &self,
        model: &Model,
        values: &'v [f64],
        base: usize,
        what: &str,
    ) -> Result<&'v [f64]> {
        let nb = if self.floating { base } else { 0 };
        let expected = nb + self.perm.len();
        if values.len() != expected {
            let joints = match self.perm.len() {
                0 => "no joint values".to_owned(),
                n => format!("{n} joint values ({})", self.joint_names().join(", ")),
            };
            let base_part = if self.floating {
                let coordinates =
                    if base == 7 { "x, y, z, qx, qy, qz, qw" } else { "vx, vy, vz, ωx, ωy, ωz" };
                format!("{base} for its floating base ({coordinates}), then ")
            } else {
                String::new()
            };
            return Err(invalid(format!(
                "{what} has {} values; {} needs {expected}: {base_part}{joints}",
                values.len(),
                model.name(),
            )));
        }
        let joints = &values[nb..];
        self.check(model, joints, what)?;
        Ok(joints)
    }

    /// The joint values: their number, and that they are finite.
    fn check(&self, model: &Model, values: &[f64], what: &str) -> Result<()> {
        if values.len() != self.perm.len() {
            return Err(invalid(format!(
                "{what} has {} values, {} has {} joints ({})",
                values.len(),
                model.name(),
                self.perm.len(),
                self.joint_names().join(", ")
            )));
        }
        ensure_finite(values, what)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robots;
    use crate::urdf::UrdfOptions;

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn a_callers_order_maps_both_ways_with_continuous_joints_as_angles() {
        let urdf = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
            <joint name="wheel" type="continuous"><parent link="a"/><child link="b"/></joint>
            <joint name="slide" type="prismatic"><parent link="b"/><child link="c"/>
              <limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>"#;
        let model = crate::urdf::read_urdf_str(urdf, "r.urdf", &UrdfOptions::default()).unwrap();
        let model = model.model;
        assert_eq!((model.nq(), model.nv()), (3, 2));
        let order = JointOrder::new(&model, Some(&names(&["slide", "wheel"]))).unwrap();
        let q = order.q(&model, &[0.3, 2.0], "q").unwrap();
        assert_eq!(q, [2.0_f64.cos(), 2.0_f64.sin(), 0.3]);
        assert!((order.values_of(&q)[1] - 2.0).abs() < 1e-15);
        assert_eq!(order.v(&model, &[0.5, -1.0], "v").unwrap(), [-1.0, 0.5]);
        assert_eq!(order.velocity_values(&[-1.0, 0.5]), [0.5, -1.0]);
        assert_eq!((order.v_index(0), order.v_index(1)), (1, 0));
        assert_eq!(order.joint_names(), ["slide", "wheel"]);
    }

    #[test]
    fn a_free_flyer_root_comes_first() {
        let model = robots::load("biped", &UrdfOptions::floating()).unwrap().model;
        let order = JointOrder::new(&model, None).unwrap();
        assert!(order.floating());
        assert_eq!((order.len(), order.velocity_names().len()), (12, 18));
        assert_eq!(order.velocity_names()[5], "root_joint.wz");
        let mut values = vec![0.1, 0.2, 0.3, 0.0, 0.0, 0.0, 1.0];
        values.extend([0.05; 12]);
        let q = order.q(&model, &values, "q").unwrap();
        assert_eq!(&q[..7], &values[..7]);
        let off = [0.1, 0.2, 0.3, 0.0, 0.0, 0.0, 2.0];
        let err = order.q(&model, &[&off[..], &[0.0; 12]].concat(), "q").unwrap_err();
        assert!(err.to_string().contains("q[3..7]: the base quaternion has norm 2"), "{err}");
        let v: Vec<f64> = (0..18).map(f64::from).collect();
        assert_eq!(order.velocity_values(&order.v(&model, &v, "v").unwrap()), v);
        let err = order.v(&model, &[0.0; 3], "v").unwrap_err();
        assert!(err.to_string().starts_with("v has 3 values; biped needs 18: 6 for its floating base (vx, vy, vz, ωx, ωy, ωz), then 12 joint values"), "{err}");
    }

    #[test]
    fn a_mimic_value_that_contradicts_its_leader_is_refused_naming_both() {
        // Regression (issue 14): `fk quickshot --q 0 0 0 0 0.01 0.5` accepted a mimic value that
        // contradicts its leader.
        let model = robots::load("quickshot", &UrdfOptions::default()).unwrap().model;
        let order = JointOrder::new(&model, None).unwrap();
        let e = order.q(&model, &[0.0, 0.0, 0.0, 0.0, 0.01, 0.5], "--q").unwrap_err().to_string();
        assert!(e.contains("--q[5] = 0.5 for mimic joint \"gripper_mimic\" contradicts its leader \"gripper\" (--q[4] = 0.01)"), "{e}");
        // Positive control: the mimic value that follows.
        assert!(order.q(&model, &[0.0, 0.0, 0.0, 0.0, 0.01, 0.01], "--q").is_ok());
    }

    #[test]
    fn wrong_names_counts_and_numbers_are_errors_that_name_them() {
        let model = robots::load("planar2r", &UrdfOptions::default()).unwrap().model;
        let err =
            |list: &[&str]| JointOrder::new(&model, Some(&names(list))).unwrap_err().to_string();
        assert!(err(&["joint1", "elbow"]).contains("\"elbow\" is not a joint of planar2r"));
        assert_eq!(err(&["joint1", "joint1"]), "joint_names: \"joint1\" is listed twice");
        assert_eq!(err(&["joint2"]), "joint_names: missing joint1");
        let order = JointOrder::new(&model, None).unwrap();
        let e = order.q(&model, &[0.0], "--q").unwrap_err().to_string();
        assert_eq!(e, "--q has 1 values; planar2r needs 2: 2 joint values (joint1, joint2)");
        let e = order.v(&model, &[0.0, f64::NAN], "v").unwrap_err().to_string();
        assert_eq!(e, "v[1] = NaN is not finite");
    }
}
