//! `linkwork dynamics ROBOT --input FILE [--derivatives]`: inverse and forward dynamics, the mass
//! matrix, gravity, nonlinear effects, centre of mass and energies for a batch of states, and
//! with `--derivatives` the analytical derivatives of RNEA, ABA and gravity.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use linkwork::description::{JointOrder, Model, RootJoint};
use linkwork::dynamics::{
    self, Data, aba, aba_derivatives, center_of_mass, crba, gravity, gravity_derivatives,
    kinetic_energy, nonlinear_effects, potential_energy, rnea, rnea_derivatives,
};
use linkwork::geometry::nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::description_cmd::load_robot;
use crate::format;
use crate::input::read_json;
use crate::stream::JsonList;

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
    /// Add the analytical derivatives: ∂τ/∂q and ∂τ/∂v of RNEA at (q, v, a), ∂g/∂q, and for a
    /// case with tau ∂q̈/∂q, ∂q̈/∂v and ∂q̈/∂τ = M⁻¹ of forward dynamics (q-derivatives with
    /// respect to the tangent space; a free flyer's six columns are its body-frame twist).
    #[arg(long)]
    derivatives: bool,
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
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    derivatives: Option<DerivativesOut>,
}

/// The `--derivatives` matrices of one case (rows and columns in the output's velocity order).
#[derive(Serialize)]
struct DerivativesOut {
    dtau_dq: Vec<Vec<f64>>,
    dtau_dv: Vec<Vec<f64>>,
    dg_dq: Vec<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ddq_dq: Option<Vec<Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ddq_dv: Option<Vec<Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ddq_dtau: Option<Vec<Vec<f64>>>,
}

/// An nv × nv matrix in the output's velocity order, as rows.
fn reordered(order: &JointOrder, m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    let idx = order.velocity_indices();
    idx.iter().map(|&r| idx.iter().map(|&c| m[(r, c)]).collect()).collect()
}

fn one_case(
    model: &Model,
    data: &mut Data,
    order: &JointOrder,
    k: usize,
    case: &Case,
    with_derivatives: bool,
) -> Result<CaseOut> {
    let CaseIn { q, v, a, tau: tau_in } = case_inputs(model, order, k, case)?;
    let fail = |what: &str, e: dynamics::Error| failure(k, case, what, e);
    let tau =
        order.velocity_values(rnea(model, data, &q, &v, &a).map_err(|e| fail("", e))?.as_slice());
    let ddq = match &tau_in {
        Some(t) => Some(
            order.velocity_values(
                aba(model, data, &q, &v, t)
                    .map_err(|e| fail("forward dynamics failed: ", e))?
                    .as_slice(),
            ),
        ),
        None => None,
    };
    let mass_matrix = reordered(order, crba(model, data, &q).map_err(|e| fail("", e))?);
    let g = order.velocity_values(gravity(model, data, &q).map_err(|e| fail("", e))?.as_slice());
    let nle = order.velocity_values(
        nonlinear_effects(model, data, &q, &v).map_err(|e| fail("", e))?.as_slice(),
    );
    let c = *center_of_mass(model, data, &q).map_err(|e| fail("", e))?;
    let derivatives = if with_derivatives {
        let d = rnea_derivatives(model, data, &q, &v, &a).map_err(|e| fail("", e))?;
        let (dtau_dq, dtau_dv) = (reordered(order, d.dtau_dq), reordered(order, d.dtau_dv));
        let dg_dq =
            reordered(order, gravity_derivatives(model, data, &q).map_err(|e| fail("", e))?);
        let (mut ddq_dq, mut ddq_dv, mut ddq_dtau) = (None, None, None);
        if let Some(t) = &tau_in {
            let d = aba_derivatives(model, data, &q, &v, t)
                .map_err(|e| fail("forward dynamics failed: ", e))?;
            ddq_dq = Some(reordered(order, d.ddq_dq));
            ddq_dv = Some(reordered(order, d.ddq_dv));
            ddq_dtau = Some(reordered(order, d.ddq_dtau));
        }
        Some(DerivativesOut { dtau_dq, dtau_dv, dg_dq, ddq_dq, ddq_dv, ddq_dtau })
    } else {
        None
    };
    Ok(CaseOut {
        tau,
        ddq,
        mass_matrix,
        g,
        nle,
        com: [c.x, c.y, c.z],
        kinetic_energy: kinetic_energy(model, data, &q, &v).map_err(|e| fail("", e))?,
        potential_energy: potential_energy(model, data, &q).map_err(|e| fail("", e))?,
        derivatives,
    })
}

/// A dynamics error of case `k` as one line. The library names vector entries in the model's
/// order; an overflow is restated with the largest value as the user gave it
/// (`cases[k].v[1]`), in the input's own order.
fn failure(k: usize, case: &Case, context: &str, e: dynamics::Error) -> anyhow::Error {
    match e {
        dynamics::Error::Overflow { output, value, .. } => {
            let quantity = output.split('[').next().unwrap_or(&output);
            let fields = [
                ("q", case.q.as_slice()),
                ("v", &case.v),
                ("a", &case.a),
                ("tau", case.tau.as_deref().unwrap_or(&[])),
            ];
            let largest = fields
                .iter()
                .flat_map(|&(f, x)| x.iter().enumerate().map(move |(i, x)| (f, i, *x)))
                .max_by(|a, b| a.2.abs().total_cmp(&b.2.abs()));
            let (field, i, x) = largest.unwrap_or(("q", 0, 0.0));
            anyhow::anyhow!(
                "cases[{k}]: {context}{quantity} overflows f64 (to {}; the largest input is \
                 cases[{k}].{field}[{i}] = {}): the equations of motion multiply inputs \
                 together (velocities squared, inertias times accelerations); give values below \
                 about 1e150",
                linkwork::geometry::Num(value),
                linkwork::geometry::Num(x)
            )
        }
        e => anyhow::anyhow!("cases[{k}]: {context}{e}"),
    }
}

/// The largest nv `linkwork dynamics` takes: each case prints the nv × nv mass matrix, 10⁶ values
/// (≈ 20 MB of JSON) at this size; 10⁸ for a 10 000-joint chain would not fit memory.
pub(crate) const MAX_NV: usize = 1000;

pub(crate) fn dynamics(args: &DynamicsArgs, out: &mut dyn Write) -> Result<()> {
    let model = args.robot.load()?;
    if model.nv() > MAX_NV {
        let (name, nv) = (model.name(), model.nv());
        anyhow::bail!(
            "{name} has nv = {nv}: each case prints the {nv}×{nv} mass matrix, and this command \
             takes robots up to nv = {MAX_NV}; use the linkwork-dynamics library for larger ones"
        );
    }
    let floating = args.robot.floating;
    let input: Input = read_json(&args.input)?;
    let order = JointOrder::new(&model, input.joint_names.as_deref())?;
    // Every case is checked before anything is written; the results are then written one at a
    // time (memory of one result).
    for (k, case) in input.cases.iter().enumerate() {
        case_inputs(&model, &order, k, case)?;
    }
    let mut data = Data::new(&model);
    if args.json {
        let head = vec![
            ("robot", model.name().into()),
            ("floating", floating.into()),
            ("names", serde_json::to_value(order.velocity_names())?),
        ];
        let mut list = JsonList::begin(out, head, "results")?;
        for (k, case) in input.cases.iter().enumerate() {
            list.push(&one_case(&model, &mut data, &order, k, case, args.derivatives)?)?;
        }
        return list.finish();
    }
    writeln!(
        out,
        "{}: {} case(s); vectors in the order {}",
        model.name(),
        input.cases.len(),
        order.velocity_names().join(", ")
    )?;
    for (k, case) in input.cases.iter().enumerate() {
        let r = one_case(&model, &mut data, &order, k, case, args.derivatives)?;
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
        if let Some(d) = &r.derivatives {
            let matrices = [
                ("dtau/dq", Some(&d.dtau_dq)),
                ("dtau/dv", Some(&d.dtau_dv)),
                ("dg/dq", Some(&d.dg_dq)),
                ("dddq/dq", d.ddq_dq.as_ref()),
                ("dddq/dv", d.ddq_dv.as_ref()),
                ("dddq/dtau = M^-1", d.ddq_dtau.as_ref()),
            ];
            for (name, m) in matrices {
                if let Some(m) = m {
                    writeln!(out, "  {name} =\n{}", format::rows(m, 4, 4))?;
                }
            }
        }
    }
    Ok(())
}

/// A case's vectors in the model's order (q len nq; v, a, tau len nv).
struct CaseIn {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Option<Vec<f64>>,
}

/// Case `k`'s vectors, checked (count, finite, base quaternion) and in the model's order; errors
/// name `cases[k].FIELD`.
fn case_inputs(model: &Model, order: &JointOrder, k: usize, case: &Case) -> Result<CaseIn> {
    let what = |field: &str| format!("cases[{k}].{field}");
    Ok(CaseIn {
        q: order.q(model, &case.q, &what("q"))?,
        v: order.v(model, &case.v, &what("v"))?,
        a: order.v(model, &case.a, &what("a"))?,
        tau: case.tau.as_ref().map(|t| order.v(model, t, &what("tau"))).transpose()?,
    })
}
