//! `linkwork dynamics ROBOT --input FILE`: inverse and forward dynamics, the mass matrix,
//! gravity, nonlinear effects, centre of mass and energies for a batch of states.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;
use linkwork::description::{Model, RootJoint};
use linkwork::dynamics::{
    Data, aba, center_of_mass, crba, gravity, kinetic_energy, nonlinear_effects, potential_energy,
    rnea,
};
use serde::{Deserialize, Serialize};

use crate::description_cmd::load_robot;
use crate::format;
use crate::kinematics_cmd::{JointOrder, read_json};

/// The robot of the dynamics commands, with or without a floating base.
#[derive(Args, Debug)]
pub(crate) struct RobotArg {
    /// A URDF file, a DH table (.json), or a built-in robot name.
    robot: String,
    /// Attach the root link to the world by a free-flyer joint: each case's q then starts with
    /// the base position and unit quaternion `[x, y, z, qx, qy, qz, qw]`, and v, a, tau with the
    /// base's six body-frame components `[vx, vy, vz, ωx, ωy, ωz]`.
    #[arg(long)]
    pub(crate) floating: bool,
}

impl RobotArg {
    pub(crate) fn load(&self) -> Result<Model> {
        let root = if self.floating { RootJoint::FreeFlyer } else { RootJoint::Fixed };
        Ok(load_robot(&self.robot, root)?.model)
    }
}

#[derive(Args, Debug)]
pub(crate) struct DynamicsArgs {
    #[command(flatten)]
    robot: RobotArg,
    /// The states, from a JSON file (schema in docs/cli.md).
    #[arg(long)]
    input: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Input {
    joint_names: Option<Vec<String>>,
    cases: Vec<Case>,
}

#[derive(Serialize)]
struct CaseOut {
    tau: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ddq: Option<Vec<f64>>,
    #[serde(rename = "M")]
    mass_matrix: Vec<Vec<f64>>,
    g: Vec<f64>,
    nle: Vec<f64>,
    com: [f64; 3],
    kinetic_energy: f64,
    potential_energy: f64,
}

/// The caller's order of the velocity-like vectors: the base's six entries first (if floating),
/// then the joints in `joint_names` order.
struct StateOrder {
    joints: JointOrder,
    /// `v_index[k]`: the model's velocity index of the caller's entry `k`.
    v_index: Vec<usize>,
    floating: bool,
}

/// How far a free-flyer quaternion's norm may be from 1 (the library normalises; a state file
/// with a non-unit quaternion is more likely a mistake than a convention).
const QUATERNION_TOLERANCE: f64 = 1e-6;

impl StateOrder {
    fn new(model: &Model, names: Option<&[String]>, floating: bool) -> Result<Self> {
        let joints = JointOrder::new(model, names)?;
        let base = if floating { 0..6 } else { 0..0 };
        let v_index = base.chain((0..joints.len()).map(|k| joints.v_index(k))).collect();
        Ok(StateOrder { joints, v_index, floating })
    }

    fn base(&self, count: usize) -> usize {
        if self.floating { count } else { 0 }
    }

    fn q(&self, model: &Model, values: &[f64], what: &str) -> Result<Vec<f64>> {
        let nb = self.base(7);
        if values.len() < nb {
            bail!("{what} has {} values; a floating base needs 7 first", values.len());
        }
        let mut q = self.joints.to_q(model, &values[nb..], what)?;
        if self.floating {
            if let Some(i) = values[..7].iter().position(|x| !x.is_finite()) {
                bail!("{what}[{i}] = {} is not finite", values[i]);
            }
            let norm = values[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
            if (norm - 1.0).abs() > QUATERNION_TOLERANCE {
                bail!(
                    "{what}[3..7]: the base quaternion has norm {norm}, not 1 (within {QUATERNION_TOLERANCE:e})"
                );
            }
            q[..7].copy_from_slice(&values[..7]);
        }
        Ok(q)
    }

    fn v(&self, model: &Model, values: &[f64], what: &str) -> Result<Vec<f64>> {
        let nb = self.base(6);
        if values.len() < nb {
            bail!("{what} has {} values; a floating base needs 6 first", values.len());
        }
        let mut v = self.joints.to_v(model, &values[nb..], what)?;
        if let Some(i) = values[..nb].iter().position(|x| !x.is_finite()) {
            bail!("{what}[{i}] = {} is not finite", values[i]);
        }
        v[..nb].copy_from_slice(&values[..nb]);
        Ok(v)
    }

    fn out(&self, v: &[f64]) -> Vec<f64> {
        self.v_index.iter().map(|&i| v[i]).collect()
    }

    fn names(&self) -> Vec<String> {
        let base = ["x", "y", "z", "wx", "wy", "wz"].map(|c| format!("root_joint.{c}"));
        let base = if self.floating { base.to_vec() } else { Vec::new() };
        base.into_iter().chain(self.joints.names()).collect()
    }
}

fn one_case(
    model: &Model,
    data: &mut Data,
    order: &StateOrder,
    k: usize,
    case: &Case,
) -> Result<CaseOut> {
    let what = |field: &str| format!("cases[{k}].{field}");
    let q = order.q(model, &case.q, &what("q"))?;
    let v = order.v(model, &case.v, &what("v"))?;
    let a = order.v(model, &case.a, &what("a"))?;
    let tau_in = case.tau.as_ref().map(|t| order.v(model, t, &what("tau"))).transpose()?;
    let tau = order.out(rnea(model, data, &q, &v, &a).as_slice());
    let ddq = match tau_in {
        Some(t) => Some(
            order.out(
                aba(model, data, &q, &v, &t)
                    .map_err(|e| anyhow::anyhow!("{}: forward dynamics failed: {e}", what("tau")))?
                    .as_slice(),
            ),
        ),
        None => None,
    };
    let m = crba(model, data, &q);
    let mass_matrix =
        order.v_index.iter().map(|&r| order.v_index.iter().map(|&c| m[(r, c)]).collect()).collect();
    let g = order.out(gravity(model, data, &q).as_slice());
    let nle = order.out(nonlinear_effects(model, data, &q, &v).as_slice());
    let c = *center_of_mass(model, data, &q);
    Ok(CaseOut {
        tau,
        ddq,
        mass_matrix,
        g,
        nle,
        com: [c.x, c.y, c.z],
        kinetic_energy: kinetic_energy(model, data, &q, &v),
        potential_energy: potential_energy(model, data, &q),
    })
}

pub(crate) fn dynamics(args: &DynamicsArgs, out: &mut dyn Write) -> Result<()> {
    let model = args.robot.load()?;
    let floating = args.robot.floating;
    let input: Input = read_json(&args.input)?;
    let order = StateOrder::new(&model, input.joint_names.as_deref(), floating)?;
    let mut data = Data::new(&model);
    let results = input
        .cases
        .iter()
        .enumerate()
        .map(|(k, c)| one_case(&model, &mut data, &order, k, c))
        .collect::<Result<Vec<_>>>()?;
    if args.json {
        let doc = serde_json::json!({
            "robot": model.name(),
            "floating": floating,
            "names": order.names(),
            "results": results,
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        return Ok(());
    }
    writeln!(
        out,
        "{}: {} case(s); vectors in the order {}",
        model.name(),
        results.len(),
        order.names().join(", ")
    )?;
    for (k, r) in results.iter().enumerate() {
        writeln!(out, "case {k}")?;
        writeln!(out, "  tau (RNEA)   {}", format::vector(&r.tau, 4))?;
        if let Some(d) = &r.ddq {
            writeln!(out, "  ddq (ABA)    {}", format::vector(d, 4))?;
        }
        writeln!(out, "  g            {}", format::vector(&r.g, 4))?;
        writeln!(out, "  nle          {}", format::vector(&r.nle, 4))?;
        writeln!(out, "  com (m)      {}", format::vector(&r.com, 4))?;
        writeln!(
            out,
            "  energy (J)   kinetic {:.6}, potential {:.6}",
            r.kinetic_energy, r.potential_energy
        )?;
        writeln!(out, "  M =\n{}", format::rows(&r.mass_matrix, 4, 4))?;
    }
    Ok(())
}
