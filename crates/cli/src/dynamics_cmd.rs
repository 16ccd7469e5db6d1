//! `linkwork dynamics ROBOT --input FILE`: inverse and forward dynamics, the mass matrix,
//! gravity, nonlinear effects, centre of mass and energies for a batch of states.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use linkwork::description::{JointOrder, Model, RootJoint};
use linkwork::dynamics::{
    Data, aba, center_of_mass, crba, gravity, kinetic_energy, nonlinear_effects, potential_energy,
    rnea,
};
use serde::{Deserialize, Serialize};

use crate::description_cmd::load_robot;
use crate::format;
use crate::input::read_json;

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

fn one_case(
    model: &Model,
    data: &mut Data,
    order: &JointOrder,
    k: usize,
    case: &Case,
) -> Result<CaseOut> {
    let what = |field: &str| format!("cases[{k}].{field}");
    let q = order.q(model, &case.q, &what("q"))?;
    let v = order.v(model, &case.v, &what("v"))?;
    let a = order.v(model, &case.a, &what("a"))?;
    let tau_in = case.tau.as_ref().map(|t| order.v(model, t, &what("tau"))).transpose()?;
    let tau = order.velocity_values(rnea(model, data, &q, &v, &a).as_slice());
    let ddq = match tau_in {
        Some(t) => Some(
            order.velocity_values(
                aba(model, data, &q, &v, &t)
                    .map_err(|e| anyhow::anyhow!("{}: forward dynamics failed: {e}", what("tau")))?
                    .as_slice(),
            ),
        ),
        None => None,
    };
    let m = crba(model, data, &q);
    let idx = order.velocity_indices();
    let mass_matrix = idx.iter().map(|&r| idx.iter().map(|&c| m[(r, c)]).collect()).collect();
    let g = order.velocity_values(gravity(model, data, &q).as_slice());
    let nle = order.velocity_values(nonlinear_effects(model, data, &q, &v).as_slice());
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
    let order = JointOrder::new(&model, input.joint_names.as_deref())?;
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
            "names": order.velocity_names(),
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
        order.velocity_names().join(", ")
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
