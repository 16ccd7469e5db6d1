//! Derivatives of forward kinematics (a frame's spatial velocity and acceleration with respect
//! to `q`, `v` and `a`), of the centre-of-mass velocity and of the centroidal momentum and its
//! rate, from the same world-coordinate pass as [`rnea_derivatives`](crate::rnea_derivatives)
//! (see the [crate docs](crate#derivatives)).
//!
//! # How
//! With `Ŝ_j` the world column of velocity index `j`, `v̂_i`, `â_i` the world spatial velocity and
//! acceleration of body `i` and the per-column terms `dV_j = v̂_λ × Ŝ_j`,
//! `dA_j = â_λ × Ŝ_j + v̂_λ × dV_j` (λ: the parent of `j`'s body), for `j` supporting `i`:
//! - `∂v̂_i/∂q_j = Ŝ_j × v̂_i + dV_j`, `∂v̂_i/∂v_j = Ŝ_j`;
//! - `∂â_i/∂q_j = Ŝ_j × â_i + dA_j + dV_j × v̂_i`, `∂â_i/∂v_j = v̂_j × Ŝ_j + dV_j + Ŝ_j × v̂_i`,
//!   `∂â_i/∂a_j = Ŝ_j` (gravity cancels from `∂â/∂q`: it is the same constant in every body).
//!
//! In a body frame `X_fW(q)` moves too: `∂(X_fW v̂)/∂q_j = X_fW (∂v̂/∂q_j − Ŝ_j × v̂)`, which
//! leaves `X_fW dV_j` for the velocity. The momentum of the subtree of `j`, `Ĥ_j = Σ Î_i v̂_i`,
//! and its rate `F̂_j = Σ (Î_i â_i + v̂_i ×* Î_i v̂_i)` change as `∂Ĥ/∂q_j = Ŝ_j ×* Ĥ_j + Ŷ_j dV_j`
//! and `∂F̂/∂q_j = Ŝ_j ×* F̂_j + Ŷ_j dA_j + Ẏ_j dV_j` (composite `Ŷ_j`, `Ẏ_j`), and the
//! centroidal quantities are these about the centre of mass `c`, whose own motion
//! `∂c/∂q_j = (Ŷ_j Ŝ_j)_linear / m` moves the point they are taken about.

use linkwork_description::Model;
use linkwork_geometry::{Force, Motion, Pose, Vector3, check_len};
use linkwork_kinematics::Reference;
use nalgebra::{Matrix3xX, Matrix6xX};

use crate::data::Data;
use crate::derivatives::forward;
use crate::error::{Error, Inputs, Result, check_inputs, check_output, overflow_of};

/// A frame's velocity and acceleration derivatives (each 6 × nv, linear rows first), written by
/// [`frame_derivatives`]. Columns of coordinates that do not move the frame are zero.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameDerivatives {
    /// `∂v/∂q` (m/s and rad/s per unit of the tangent coordinate).
    pub dv_dq: Matrix6xX<f64>,
    /// `∂v/∂v`: the frame Jacobian in the same reference.
    pub dv_dv: Matrix6xX<f64>,
    /// `∂a/∂q` (m/s², rad/s² per unit of the tangent coordinate) of the spatial acceleration
    /// (not the classical one; without gravity).
    pub da_dq: Matrix6xX<f64>,
    /// `∂a/∂v` (1/s).
    pub da_dv: Matrix6xX<f64>,
    /// `∂a/∂a`: the frame Jacobian again.
    pub da_da: Matrix6xX<f64>,
}

impl FrameDerivatives {
    /// Zeroed buffers (6 × nv each) for `model`.
    pub fn new(model: &Model) -> Self {
        let z = Matrix6xX::zeros(model.nv());
        Self { dv_dq: z.clone(), dv_dv: z.clone(), da_dq: z.clone(), da_dv: z.clone(), da_da: z }
    }
}

/// The derivatives of the centroidal dynamics, from [`centroidal_dynamics_derivatives`] (views
/// into [`Data`]; each 6 × nv, linear rows first, about the centre of mass in world axes).
#[derive(Clone, Copy, Debug)]
pub struct CentroidalDerivatives<'a> {
    /// `∂h_G/∂q` (kg·m/s, kg·m²/s per unit of the tangent coordinate). [`Data::dh_dq`].
    pub dh_dq: &'a Matrix6xX<f64>,
    /// `∂ḣ_G/∂q` (N, N·m per unit). [`Data::dhdot_dq`].
    pub dhdot_dq: &'a Matrix6xX<f64>,
    /// `∂ḣ_G/∂v` (N·s, N·m·s). [`Data::dhdot_dv`].
    pub dhdot_dv: &'a Matrix6xX<f64>,
    /// `∂ḣ_G/∂a = ∂h_G/∂v = A_G`, the centroidal momentum matrix. [`Data::dhdot_da`].
    pub dhdot_da: &'a Matrix6xX<f64>,
}

/// The pass of the forward-kinematics derivatives at `q` (len nq), `v` and `a` (len nv): world
/// placements, velocities, accelerations and the per-column terms, kept in `data` for
/// [`frame_derivatives`] (any number of frames, until another algorithm runs on `data`). Also
/// leaves `data.joint_in_world`.
///
/// # Errors
/// [`Error::NotFinite`] naming the first NaN or infinite input entry and [`Error::Overflow`]
/// naming an intermediate that overflowed from finite inputs.
///
/// # Panics
/// If a vector has the wrong length (a caller bug).
pub fn forward_kinematics_derivatives(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<()> {
    check_len("q", q.len(), model.nq());
    check_len("v", v.len(), model.nv());
    check_len("a", a.len(), model.nv());
    let inputs = [("q", q), ("v", v), ("a", a)];
    check_inputs(&inputs)?;
    forward::<true, false>(model, data, q, v, Some(a), None);
    check_motions("v̂", &data.world_velocity, &inputs)?;
    check_motions("â", &data.world_acceleration, &inputs)?;
    check_motions("dA", &data.deriv_da_dq, &inputs)?;
    check_motions("∂â/∂v", &data.deriv_da_dv, &inputs)?;
    data.kinematics_placements.copy_from_slice(&data.joint_in_world);
    data.kinematics_pass = Some(largest(&inputs));
    Ok(())
}

/// The derivatives of frame `frame`'s spatial velocity and acceleration in `reference` into
/// `out`, from the last [`forward_kinematics_derivatives`] on `data`. `∂/∂q` is with respect to
/// the tangent space (`q ⊕ δ`). [`Reference::World`] and [`Reference::Local`] give the exact
/// derivatives of the world (at the world origin) and body velocities;
/// [`Reference::LocalWorldAligned`] gives, as Pinocchio does, the world derivatives moved to the
/// frame's origin with the origin held fixed (the derivative of the world-aligned velocity of
/// the moving origin adds `[ω]× J_linear` to the linear rows of `∂v/∂q`).
///
/// # Errors
/// [`Error::Invalid`] if `frame` is out of range or `data` holds no forward-kinematics pass
/// (another algorithm ran since), [`Error::Overflow`] naming the entry that overflowed.
///
/// # Panics
/// If a matrix of `out` does not have nv columns.
pub fn frame_derivatives(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: Reference,
    out: &mut FrameDerivatives,
) -> Result<()> {
    let Some(input) = data.kinematics_pass else {
        return Err(Error::Invalid {
            reason: "frame_derivatives reads the pass of forward_kinematics_derivatives, which \
                     has not run on this Data since another algorithm did"
                .into(),
        });
    };
    if frame >= model.frames().len() {
        return Err(Error::Invalid {
            reason: format!(
                "frame {frame} is out of range (the model has {} frames)",
                model.frames().len()
            ),
        });
    }
    let nv = model.nv();
    for m in [&out.dv_dq, &out.dv_dv, &out.da_dq, &out.da_dv, &out.da_da] {
        check_len("frame derivative columns", m.ncols(), nv);
    }
    for m in [&mut out.dv_dq, &mut out.dv_dv, &mut out.da_dq, &mut out.da_dv, &mut out.da_da] {
        m.as_mut_slice().fill(0.0);
    }
    let f = model.frame(frame);
    let i = f.parent_joint;
    if i == 0 {
        return Ok(());
    }
    let x_wf = &data.kinematics_placements[i] * &f.placement;
    let (vi, ai) = (data.world_velocity[i], data.world_acceleration[i]);
    let gravity = Motion::new(-model.gravity(), Vector3::zeros());
    // The columns supporting the joint: its strict ancestors, then its own.
    let j = model.joint(i);
    let above = if j.nv() > 0 {
        &data.dof_ancestors
            [data.dof_ancestors_start[j.idx_v]..data.dof_ancestors_start[j.idx_v + 1] - 1]
    } else {
        // A fixed joint's body moves with its nearest moving ancestor's coordinates.
        let mut k = j.parent;
        while k != 0 && model.joint(k).nv() == 0 {
            k = model.joint(k).parent;
        }
        if k == 0 {
            return Ok(());
        }
        let last = model.joint(k).idx_v + model.joint(k).nv() - 1;
        &data.dof_ancestors[data.dof_ancestors_start[last]..data.dof_ancestors_start[last + 1]]
    };
    let own = j.idx_v..j.idx_v + j.nv();
    let at_origin = Pose::from_translation(x_wf.translation);
    for c in above.iter().copied().chain(own) {
        let (s, dv) = (data.world_columns[c], data.deriv_dv[c]);
        let (da, da_dv) = (data.deriv_da_dq[c], data.deriv_da_dv[c]);
        let cols = match reference {
            Reference::Local => [
                x_wf.inv_act_motion(&dv),
                x_wf.inv_act_motion(&s),
                x_wf.inv_act_motion(&(da + dv.cross(&vi) + s.cross(&gravity))),
                x_wf.inv_act_motion(&(da_dv + s.cross(&vi))),
            ],
            Reference::World | Reference::LocalWorldAligned => {
                let world =
                    [s.cross(&vi) + dv, s, s.cross(&ai) + da + dv.cross(&vi), da_dv + s.cross(&vi)];
                if reference == Reference::World {
                    world
                } else {
                    world.map(|m| at_origin.inv_act_motion(&m))
                }
            }
        };
        put(&mut out.dv_dq, c, &cols[0]);
        put(&mut out.dv_dv, c, &cols[1]);
        put(&mut out.da_dq, c, &cols[2]);
        put(&mut out.da_dv, c, &cols[3]);
        put(&mut out.da_da, c, &cols[1]);
    }
    let named = [
        ("∂v/∂q", &out.dv_dq),
        ("∂a/∂q", &out.da_dq),
        ("∂a/∂v", &out.da_dv),
        ("∂v/∂v", &out.dv_dv),
    ];
    for (what, m) in named {
        if linkwork_geometry::all_finite(m.as_slice()) {
            continue;
        }
        if let Some(k) = m.iter().position(|x| !x.is_finite()) {
            let (name, index, value) = input;
            return Err(Error::Overflow {
                output: format!("{what}[{}][{}]", k % 6, k / 6),
                value: m[k],
                input: format!("{name}[{index}]"),
                input_value: value,
            });
        }
    }
    Ok(())
}

/// The derivative of the centre-of-mass velocity with respect to `q`, `∂ċ/∂q` (3 × nv, world
/// axes; m/s per unit of the tangent coordinate), into `data.dvcom_dq`, at `q` (len nq) and `v`
/// (len nv); `∂ċ/∂v` is [`center_of_mass_jacobian`](crate::center_of_mass_jacobian). Also
/// leaves `data.com` and `data.com_velocity`. A model without mass gives zeros.
///
/// # Errors
/// [`Error::NotFinite`] naming the first NaN or infinite input entry and [`Error::Overflow`]
/// naming the entry that overflowed from finite inputs.
///
/// # Panics
/// If a vector has the wrong length.
pub fn center_of_mass_velocity_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a Matrix3xX<f64>> {
    check_len("q", q.len(), model.nq());
    check_len("v", v.len(), model.nv());
    let inputs = [("q", q), ("v", v)];
    check_inputs(&inputs)?;
    forward::<true, true>(model, data, q, v, None, None);
    let totals = subtree_sums(model, data);
    let inv_mass = if totals.mass > 0.0 { totals.mass.recip() } else { 0.0 };
    for c in 0..model.nv() {
        let k = data.dof_joint[c];
        let (s, h) = (data.world_columns[c], data.bias[k]);
        let d = s.cross_force(&h) + data.world_inertia[k].mul_motion(&data.deriv_dv[c]);
        let col = d.linear * inv_mass;
        data.dvcom_dq.as_mut_slice()[3 * c..3 * c + 3].copy_from_slice(col.as_slice());
    }
    data.com = totals.moment * inv_mass;
    data.com_velocity = totals.momentum.linear * inv_mass;
    check_output("c", data.com.as_slice(), 0, &inputs)?;
    check_output("ċ", data.com_velocity.as_slice(), 0, &inputs)?;
    check_output("∂ċ/∂q", data.dvcom_dq.as_slice(), 3, &inputs)?;
    Ok(&data.dvcom_dq)
}

/// The derivatives of the centroidal momentum `h_G` and of its rate `ḣ_G` (both about the
/// centre of mass, world axes, linear first; the rate without gravity, as Pinocchio's `dhg`) at
/// `q` (len nq), `v` and `a` (len nv): `∂h_G/∂q` into `data.dh_dq`, `∂ḣ_G/∂q`, `∂ḣ_G/∂v`,
/// `∂ḣ_G/∂a = A_G` into `data.dhdot_dq`, `data.dhdot_dv`, `data.dhdot_da` (6 × nv each; `∂h_G/∂v`
/// is `A_G` too). Also leaves `data.com`, `data.centroidal_momentum` (`h_G`) and
/// `data.centroidal_momentum_rate` (`ḣ_G`). With respect to the tangent space.
///
/// # Errors
/// [`Error::NotFinite`] naming the first NaN or infinite input entry and [`Error::Overflow`]
/// naming the entry that overflowed from finite inputs.
///
/// # Panics
/// If a vector has the wrong length.
pub fn centroidal_dynamics_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<CentroidalDerivatives<'a>> {
    check_len("q", q.len(), model.nq());
    check_len("v", v.len(), model.nv());
    check_len("a", a.len(), model.nv());
    let inputs = [("q", q), ("v", v), ("a", a)];
    check_inputs(&inputs)?;
    forward::<true, true>(model, data, q, v, Some(a), None);
    let totals = subtree_sums(model, data);
    let inv_mass = if totals.mass > 0.0 { totals.mass.recip() } else { 0.0 };
    let com = totals.moment * inv_mass;
    let gravity = Motion::new(-model.gravity(), Vector3::zeros());
    let (h, rate) = (totals.momentum, totals.force);
    let shift = |f: &Force| Force { linear: f.linear, angular: f.angular - com.cross(&f.linear) };
    for c in 0..model.nv() {
        let k = data.dof_joint[c];
        let (s, dv) = (data.world_columns[c], data.deriv_dv[c]);
        let y = &data.world_inertia[k];
        let ys = y.mul_motion(&s);
        let dcom = ys.linear * inv_mass;
        // About the world origin, then moved to the (moving) centre of mass.
        let dh = s.cross_force(&data.bias[k]) + y.mul_motion(&dv);
        // Gravity's share of the subtree force, `Ŷ a_g`, is taken out with its derivative.
        let dg = s.cross_force(&y.mul_motion(&gravity)) - y.mul_motion(&s.cross(&gravity));
        let df = s.cross_force(&data.world_force[k])
            + y.mul_motion(&data.deriv_da_dq[c])
            + crate::derivatives::inertia_rate_mul(
                &data.deriv_momentum[k],
                &data.deriv_rate[k],
                &dv.angular,
            )
            - dg;
        let df_dv = y.mul_motion(&data.deriv_da_dv[c])
            + crate::derivatives::inertia_rate_mul(
                &data.deriv_momentum[k],
                &data.deriv_rate[k],
                &s.angular,
            );
        let moved = |d: &Force, of: &Force| Force {
            linear: d.linear,
            angular: d.angular - dcom.cross(&of.linear) - com.cross(&d.linear),
        };
        put(&mut data.dh_dq, c, &moved(&dh, &h));
        put(&mut data.dhdot_dq, c, &moved(&df, &rate));
        put(&mut data.dhdot_dv, c, &shift(&df_dv));
        put(&mut data.dhdot_da, c, &shift(&ys));
    }
    data.com = com;
    data.centroidal_momentum = shift(&h);
    data.centroidal_momentum_rate = shift(&rate);
    check_output("c", data.com.as_slice(), 0, &inputs)?;
    check_output("h_G", data.centroidal_momentum.to_vector6().as_slice(), 0, &inputs)?;
    check_output("ḣ_G", data.centroidal_momentum_rate.to_vector6().as_slice(), 0, &inputs)?;
    for (what, m) in [
        ("∂h_G/∂q", &data.dh_dq),
        ("∂ḣ_G/∂q", &data.dhdot_dq),
        ("∂ḣ_G/∂v", &data.dhdot_dv),
        ("∂ḣ_G/∂a", &data.dhdot_da),
    ] {
        check_output(what, m.as_slice(), 6, &inputs)?;
    }
    Ok(CentroidalDerivatives {
        dh_dq: &data.dh_dq,
        dhdot_dq: &data.dhdot_dq,
        dhdot_dv: &data.dhdot_dv,
        dhdot_da: &data.dhdot_da,
    })
}

/// The whole robot's sums, about the world origin.
struct Totals {
    mass: f64,
    /// `Σ m c` (kg·m).
    moment: Vector3<f64>,
    /// `Σ Î v̂`.
    momentum: Force,
    /// `Σ Î â + v̂ ×* Î v̂` without gravity.
    force: Force,
}

/// After the forward pass: each subtree's composite inertia (`world_inertia`), momentum
/// (`bias`), force with gravity (`world_force`) and inertia-rate blocks, summed in place, and
/// the totals over the root's children.
fn subtree_sums(model: &Model, data: &mut Data) -> Totals {
    let joints = model.joints();
    for i in 1..joints.len() {
        data.bias[i] = data.world_body[i].mul_motion(&data.world_velocity[i]);
    }
    let mut root = (crate::inertia::BodyInertia::zero(), Force::zero(), Force::zero());
    for i in (1..joints.len()).rev() {
        let (y, h, f) = (data.world_inertia[i], data.bias[i], data.world_force[i]);
        let p = joints[i].parent;
        if p == 0 {
            root.0.add_assign(&y);
            root.1 += h;
            root.2 += f;
        } else {
            data.world_inertia[p].add_assign(&y);
            data.bias[p] += h;
            data.world_force[p] += f;
            let (m, r) = (data.deriv_momentum[i], data.deriv_rate[i]);
            data.deriv_momentum[p] += m;
            data.deriv_rate[p] += r;
        }
    }
    let gravity = Motion::new(-model.gravity(), Vector3::zeros());
    Totals {
        mass: root.0.mass,
        moment: root.0.h,
        momentum: root.1,
        force: root.2 - root.0.mul_motion(&gravity),
    }
}

/// Column `c` of a 6 × nv matrix (linear rows first).
#[inline(always)]
fn put<T: Spatial>(m: &mut Matrix6xX<f64>, c: usize, x: &T) {
    let (linear, angular) = x.parts();
    let col = &mut m.as_mut_slice()[6 * c..6 * c + 6];
    col[..3].copy_from_slice(linear.as_slice());
    col[3..].copy_from_slice(angular.as_slice());
}

/// A motion or a force, as its two 3-vectors.
trait Spatial {
    fn parts(&self) -> (&Vector3<f64>, &Vector3<f64>);
}

impl Spatial for Motion {
    fn parts(&self) -> (&Vector3<f64>, &Vector3<f64>) {
        (&self.linear, &self.angular)
    }
}

impl Spatial for Force {
    fn parts(&self) -> (&Vector3<f64>, &Vector3<f64>) {
        (&self.linear, &self.angular)
    }
}

/// The input entry of largest magnitude, for an overflow found after the pass.
fn largest(inputs: Inputs<'_>) -> (&'static str, usize, f64) {
    let mut best = ("q", 0, 0.0_f64);
    for &(what, values) in inputs {
        for (k, &x) in values.iter().enumerate() {
            if x.abs() > best.2.abs() {
                best = (what, k, x);
            }
        }
    }
    best
}

/// Every motion finite, else [`Error::Overflow`] naming the first entry (`v̂[3][1]`: body 3,
/// component 1).
fn check_motions(what: &'static str, motions: &[Motion], inputs: Inputs<'_>) -> Result<()> {
    let finite = motions.iter().fold(true, |ok, m| {
        ok & linkwork_geometry::all_finite(m.linear.as_slice())
            & linkwork_geometry::all_finite(m.angular.as_slice())
    });
    if finite {
        return Ok(());
    }
    for (k, m) in motions.iter().enumerate() {
        let v = m.to_vector6();
        if let Some(r) = v.iter().position(|x| !x.is_finite()) {
            return Err(overflow_of(format!("{what}[{k}][{r}]"), v[r], inputs));
        }
    }
    Ok(())
}
