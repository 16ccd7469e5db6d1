//! Identification of the inertial parameters (lecture 9's model-based control needs them):
//! `τ = Y(q, q̇, q̈) π` is linear in the ten parameters per body (the regressor of
//! [`linkwork_dynamics::joint_torque_regressor`]), so measured torques along an exciting motion
//! determine `π` by least squares — but only the *base parameters*, the combinations of `π`
//! that affect the torques at all (a body's mass about a joint axis it cannot feel, the
//! parameters of the first link about anything but its axis, … are invisible).
//!
//! [`BaseParameters`] finds them numerically, as in Gautier's method: the regressor stacked
//! over random states is factored by QR with column pivoting, `W P = Q R`; its rank `r` counts
//! the base parameters, the first `r` pivoted columns carry them, and the others are linear
//! combinations: `β = π_B + R₁₁⁻¹ R₁₂ π_D`, so that `τ = Y_B β`. [`Identification`] collects
//! samples `(q, q̇, q̈, τ)` and solves the tall least-squares problem `min ‖W_B β − τ‖` (faer's
//! column-pivoted QR), optionally with each joint's armature and viscous and Coulomb friction
//! as extra parameters.

use faer::Mat;
use faer::linalg::solvers::{ColPivQr, SolveLstsq};
use linkwork_description::Model;
use linkwork_dynamics::{Data, joint_torque_regressor, model_parameters};
use linkwork_geometry::nalgebra::{DMatrix, DVector};
use linkwork_geometry::random::Rng;

use crate::error::{Error, Result};

/// Which per-joint terms besides the body parameters are identified: each adds one column per
/// velocity coordinate (`q̈_k` for the armature, `q̇_k` for viscous friction, `sign q̇_k` for
/// Coulomb friction).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct JointTerms {
    /// The armature (reflected rotor inertia), kg·m² or kg.
    pub armature: bool,
    /// Viscous friction, N·m·s/rad or N·s/m.
    pub viscous: bool,
    /// Coulomb friction, N·m or N.
    pub coulomb: bool,
}

impl JointTerms {
    fn count(&self) -> usize {
        usize::from(self.armature) + usize::from(self.viscous) + usize::from(self.coulomb)
    }
}

/// The relative size of a pivot of `R` below which a column is a combination of the earlier
/// ones (the numerical rank of the stacked regressor).
const RANK_TOLERANCE: f64 = 1e-10;

/// The base parameters of a model: which parameters carry them and how the others fold in.
#[derive(Debug, Clone)]
pub struct BaseParameters {
    pub(crate) terms: JointTerms,
    /// The full parameter count: 10 per body plus the joint terms.
    pub(crate) full: usize,
    /// Indices (into the full parameter vector) of the base columns, in pivot order.
    columns: Vec<usize>,
    /// `β = C π` (r × full).
    combination: DMatrix<f64>,
}

/// The full regressor row block for one state: the body columns, then the joint terms' columns
/// (per velocity coordinate: armature, viscous, Coulomb, as enabled), into `out` (nv × full).
pub(crate) fn full_regressor(
    model: &Model,
    data: &mut Data,
    terms: JointTerms,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    out: &mut DMatrix<f64>,
) -> Result<()> {
    let y = joint_torque_regressor(model, data, q, v, a)?;
    let (nv, body) = (model.nv(), y.ncols());
    out.view_mut((0, 0), (nv, body)).copy_from(y);
    let mut c = body;
    for (enabled, column) in [(terms.armature, 0usize), (terms.viscous, 1), (terms.coulomb, 2)] {
        if !enabled {
            continue;
        }
        for k in 0..nv {
            for r in 0..nv {
                out[(r, c + k)] = 0.0;
            }
            out[(k, c + k)] = match column {
                0 => a[k],
                1 => v[k],
                _ => v[k].signum() * f64::from(u8::from(v[k] != 0.0)),
            };
        }
        c += nv;
    }
    Ok(())
}

impl BaseParameters {
    /// The base parameters of `model` (with `terms`), from the regressor stacked over
    /// `samples` random states (configurations within the limits, velocities and accelerations
    /// uniform in ±2 rad/s and ±5 rad/s²) drawn from `seed`.
    ///
    /// # Errors
    /// [`Error::Invalid`] for fewer samples than needed to see every parameter (at least
    /// `full / nv + 1`), or a model without moving joints; the dynamics' errors.
    pub fn of_model(model: &Model, terms: JointTerms, samples: usize, seed: u64) -> Result<Self> {
        let nv = model.nv();
        if nv == 0 {
            return Err(Error::Invalid {
                what: "model".into(),
                reason: format!("{} has no moving joints: nothing to identify", model.name()),
            });
        }
        let full = 10 * (model.njoints() - 1) + terms.count() * nv;
        if samples * nv < full {
            return Err(Error::Invalid {
                what: "samples".into(),
                reason: format!(
                    "{samples} states give {} rows for {full} parameters; use at least {}",
                    samples * nv,
                    full.div_ceil(nv)
                ),
            });
        }
        let mut rng = Rng::seed_from_u64(seed);
        let mut data = Data::new(model);
        let mut block = DMatrix::zeros(nv, full);
        let mut w = Mat::<f64>::zeros(samples * nv, full);
        for s in 0..samples {
            let q = model.random_configuration(&mut rng);
            let v: Vec<f64> = (0..nv).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
            let a: Vec<f64> = (0..nv).map(|_| rng.uniform_range(-5.0, 5.0)).collect();
            full_regressor(model, &mut data, terms, &q, &v, &a, &mut block)?;
            for r in 0..nv {
                for c in 0..full {
                    w[(s * nv + r, c)] = block[(r, c)];
                }
            }
        }
        let qr = ColPivQr::new(w.as_ref());
        let r_factor = qr.R();
        let size = full.min(samples * nv);
        let largest = (0..size).map(|i| r_factor[(i, i)].abs()).fold(0.0, f64::max);
        let rank =
            (0..size).take_while(|&i| r_factor[(i, i)].abs() > RANK_TOLERANCE * largest).count();
        let (forward, _) = qr.P().arrays();
        let order: Vec<usize> = forward.to_vec();
        // R₁₁⁻¹ R₁₂ by back substitution.
        let r11 = DMatrix::from_fn(rank, rank, |i, j| r_factor[(i, j)]);
        let r12 = DMatrix::from_fn(rank, full - rank, |i, j| r_factor[(i, rank + j)]);
        let k = r11.solve_upper_triangular(&r12).ok_or_else(|| Error::Invalid {
            what: "base parameters".into(),
            reason: "the pivoted R₁₁ is singular".into(),
        })?;
        let mut combination = DMatrix::zeros(rank, full);
        for i in 0..rank {
            combination[(i, order[i])] = 1.0;
            for j in 0..full - rank {
                combination[(i, order[rank + j])] = k[(i, j)];
            }
        }
        Ok(BaseParameters { terms, full, columns: order[..rank].to_vec(), combination })
    }

    /// The number of base parameters.
    pub fn len(&self) -> usize {
        self.columns.len()
    }

    /// Whether there are none (never for a model with a moving, massive body).
    pub fn is_empty(&self) -> bool {
        self.columns.is_empty()
    }

    /// The full parameter count (10 per body, plus the joint terms).
    pub fn full_len(&self) -> usize {
        self.full
    }

    /// The indices of the base columns in the full parameter vector (body `j`'s ten parameters
    /// at `10 (j − 1)…`, then the joint terms).
    pub fn columns(&self) -> &[usize] {
        &self.columns
    }

    /// `β = C π` for full parameters `pi` (len [`full_len`](Self::full_len)).
    ///
    /// # Errors
    /// [`Error::Dimension`] for a wrong length.
    pub fn base_values(&self, pi: &DVector<f64>) -> Result<DVector<f64>> {
        if pi.len() != self.full {
            return Err(Error::Dimension {
                what: "parameters".into(),
                expected: self.full,
                found: pi.len(),
            });
        }
        Ok(&self.combination * pi)
    }

    /// The full parameters of `model` with its joint terms: the bodies' (as
    /// [`model_parameters`]), then the armature (the model's), viscous (its URDF damping) and
    /// Coulomb (its URDF friction) terms as enabled.
    pub fn model_values(&self, model: &Model) -> DVector<f64> {
        let body = model_parameters(model);
        let mut pi = DVector::zeros(self.full);
        pi.rows_mut(0, body.len()).copy_from(&body);
        let nv = model.nv();
        let mut c = body.len();
        let joint_values = |which: usize| -> &[f64] {
            match which {
                0 => model.armature(),
                1 => model.damping(),
                _ => model.friction(),
            }
        };
        for (enabled, which) in
            [(self.terms.armature, 0), (self.terms.viscous, 1), (self.terms.coulomb, 2)]
        {
            if enabled {
                pi.rows_mut(c, nv).copy_from_slice(joint_values(which));
                c += nv;
            }
        }
        pi
    }
}

/// What [`Identification::solve`] found.
#[derive(Debug, Clone)]
pub struct Identified {
    /// The base parameters `β̂` (len [`BaseParameters::len`]).
    pub base: DVector<f64>,
    /// RMS of the residual `W_B β̂ − τ` over all rows (N·m or N).
    pub residual_rms: f64,
    /// The ratio of the largest to the smallest pivot of the stacked base regressor: how well
    /// the samples excite the base parameters (large: poorly).
    pub condition: f64,
    /// Samples used.
    pub samples: usize,
}

/// Least-squares identification of a model's base parameters from measured samples.
pub struct Identification {
    model: Model,
    base: BaseParameters,
    data: Data,
    block: DMatrix<f64>,
    /// Stacked base-regressor rows (row-major, len rows × r) and torques.
    rows: Vec<f64>,
    torques: Vec<f64>,
    samples: usize,
}

impl Identification {
    /// Identification of `base` for `model` (the model gives the structure: joints, frames;
    /// its inertias are not used).
    pub fn new(model: Model, base: BaseParameters) -> Self {
        let block = DMatrix::zeros(model.nv(), base.full);
        Identification {
            data: Data::new(&model),
            model,
            base,
            block,
            rows: Vec::new(),
            torques: Vec::new(),
            samples: 0,
        }
    }

    /// The base parameters identified.
    pub fn base_parameters(&self) -> &BaseParameters {
        &self.base
    }

    /// Adds a sample: the state `q` (len nq), `v`, `a` (len nv) and the measured joint torques
    /// `tau` (len nv).
    ///
    /// # Errors
    /// [`Error::Dimension`] for a wrong length, [`Error::NotFinite`] naming a NaN torque; the
    /// dynamics' errors for NaN states.
    pub fn add_sample(&mut self, q: &[f64], v: &[f64], a: &[f64], tau: &[f64]) -> Result<()> {
        let nv = self.model.nv();
        for (what, x, n) in
            [("q", q, self.model.nq()), ("v", v, nv), ("a", a, nv), ("tau", tau, nv)]
        {
            if x.len() != n {
                return Err(Error::Dimension { what: what.into(), expected: n, found: x.len() });
            }
        }
        if let Some(i) = tau.iter().position(|t| !t.is_finite()) {
            return Err(Error::NotFinite {
                what: format!("tau[{i}] of sample {}", self.samples),
                value: tau[i],
            });
        }
        full_regressor(&self.model, &mut self.data, self.base.terms, q, v, a, &mut self.block)?;
        for (r, t) in tau.iter().enumerate() {
            for &c in &self.base.columns {
                self.rows.push(self.block[(r, c)]);
            }
            self.torques.push(*t);
        }
        self.samples += 1;
        Ok(())
    }

    /// `τ̂ = Y_B(q, v, a) β` (len nv) for identified base parameters `beta`.
    ///
    /// # Errors
    /// As [`add_sample`](Self::add_sample), and [`Error::Dimension`] for a wrong `beta`.
    pub fn predict(
        &mut self,
        beta: &DVector<f64>,
        q: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Result<DVector<f64>> {
        if beta.len() != self.base.len() {
            return Err(Error::Dimension {
                what: "base parameters".into(),
                expected: self.base.len(),
                found: beta.len(),
            });
        }
        full_regressor(&self.model, &mut self.data, self.base.terms, q, v, a, &mut self.block)?;
        let nv = self.model.nv();
        Ok(DVector::from_fn(nv, |r, _| {
            self.base.columns.iter().zip(beta.iter()).map(|(&c, b)| self.block[(r, c)] * b).sum()
        }))
    }

    /// The least-squares base parameters of the samples so far.
    ///
    /// # Errors
    /// [`Error::Invalid`] with fewer rows than base parameters, or when the samples do not
    /// excite every base parameter (a pivot below 1e-10 of the largest: say which).
    pub fn solve(&self) -> Result<Identified> {
        let r = self.base.len();
        let m = self.torques.len();
        if m < r {
            return Err(Error::Invalid {
                what: "identification".into(),
                reason: format!("{m} rows for {r} base parameters: add samples"),
            });
        }
        let w = Mat::<f64>::from_fn(m, r, |i, j| self.rows[i * r + j]);
        let qr = ColPivQr::new(w.as_ref());
        let pivots: Vec<f64> = (0..r).map(|i| qr.R()[(i, i)].abs()).collect();
        let largest = pivots.iter().copied().fold(0.0, f64::max);
        let smallest = pivots.iter().copied().fold(f64::INFINITY, f64::min);
        // (A NaN pivot counts as not excited.)
        if smallest.is_nan() || smallest <= RANK_TOLERANCE * largest {
            let (forward, _) = qr.P().arrays();
            let weak = pivots
                .iter()
                .position(|&p| p <= RANK_TOLERANCE * largest)
                .map_or(0, |i| forward[i]);
            return Err(Error::Invalid {
                what: "identification".into(),
                reason: format!(
                    "the samples do not excite base parameter {weak} (full index {}): move the \
                     joints through a richer motion",
                    self.base.columns[weak]
                ),
            });
        }
        let rhs = Mat::<f64>::from_fn(m, 1, |i, _| self.torques[i]);
        let x = qr.solve_lstsq(&rhs);
        let base = DVector::from_fn(r, |i, _| x[(i, 0)]);
        let mut sum = 0.0;
        for i in 0..m {
            let predicted: f64 = (0..r).map(|j| self.rows[i * r + j] * base[j]).sum();
            sum += (predicted - self.torques[i]).powi(2);
        }
        Ok(Identified {
            base,
            residual_rms: (sum / m as f64).sqrt(),
            condition: largest / smallest,
            samples: self.samples,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_description::{robots, urdf::UrdfOptions};
    use linkwork_dynamics::rnea;

    /// `samples` random states of `model` from `seed` with their RNEA torques (plus the joint
    /// terms of the model: its armature is in RNEA; viscous and Coulomb friction added here).
    fn measured(model: &Model, samples: usize, seed: u64, noise: f64) -> Vec<[Vec<f64>; 4]> {
        let mut rng = Rng::seed_from_u64(seed);
        let mut data = Data::new(model);
        (0..samples)
            .map(|_| {
                let q = model.random_configuration(&mut rng);
                let v: Vec<f64> = (0..model.nv()).map(|_| rng.uniform_range(-2.0, 2.0)).collect();
                let a: Vec<f64> = (0..model.nv()).map(|_| rng.uniform_range(-5.0, 5.0)).collect();
                let mut tau = rnea(model, &mut data, &q, &v, &a).unwrap().as_slice().to_vec();
                for k in 0..model.nv() {
                    tau[k] += model.damping()[k] * v[k] + model.friction()[k] * v[k].signum();
                    tau[k] += noise * rng.normal();
                }
                [q, v, a, tau]
            })
            .collect()
    }

    fn load(name: &str) -> Model {
        robots::load(name, &UrdfOptions::default()).unwrap().model
    }

    #[test]
    fn noise_free_samples_recover_the_models_torques_and_base_parameters() {
        for (name, terms, expected) in [
            ("arm2", JointTerms::default(), None),
            ("puma560", JointTerms::default(), None),
            (
                "two_link",
                JointTerms { armature: true, viscous: true, coulomb: true },
                None::<usize>,
            ),
        ] {
            let model = load(name);
            let base = BaseParameters::of_model(&model, terms, 200, 1).unwrap();
            if let Some(n) = expected {
                assert_eq!(base.len(), n, "{name}");
            }
            let truth = base.base_values(&base.model_values(&model)).unwrap();
            let mut id = Identification::new(model.clone(), base);
            for [q, v, a, tau] in measured(&model, 300, 2, 0.0) {
                id.add_sample(&q, &v, &a, &tau).unwrap();
            }
            let found = id.solve().unwrap();
            let scale = truth.amax().max(1.0);
            let d = (&found.base - &truth).amax();
            eprintln!(
                "{name}: {} base of {} parameters, β̂ − β = {d:.2e} (of {scale:.2e}), residual \
                 {:.2e} N·m, condition {:.1e}",
                found.base.len(),
                id.base_parameters().full_len(),
                found.residual_rms,
                found.condition
            );
            assert!(d <= 1e-9 * scale, "{name}: {d}");
            let mut worst = 0.0f64;
            let mut checked = 0;
            for [q, v, a, tau] in measured(&model, 50, 3, 0.0) {
                let predicted = id.predict(&found.base, &q, &v, &a).unwrap();
                let s = tau.iter().fold(1.0f64, |m, t| m.max(t.abs()));
                for (p, t) in predicted.iter().zip(&tau) {
                    worst = worst.max((p - t).abs() / s);
                }
                checked += 1;
            }
            assert_eq!(checked, 50);
            assert!(worst <= 1e-9, "{name}: predictions off by {worst} relative");
        }
    }

    #[test]
    fn noisy_torques_leave_a_residual_of_the_noise() {
        let model = load("puma560");
        let base = BaseParameters::of_model(&model, JointTerms::default(), 200, 1).unwrap();
        let mut id = Identification::new(model.clone(), base);
        for [q, v, a, tau] in measured(&model, 2000, 4, 0.05) {
            id.add_sample(&q, &v, &a, &tau).unwrap();
        }
        let found = id.solve().unwrap();
        eprintln!(
            "puma560 with 0.05 N·m noise: residual {:.4} N·m over {} samples",
            found.residual_rms, found.samples
        );
        assert!((found.residual_rms - 0.05).abs() < 0.005, "{}", found.residual_rms);
    }

    #[test]
    fn bad_input_is_named() {
        let model = load("arm2");
        let e =
            BaseParameters::of_model(&model, JointTerms::default(), 3, 1).unwrap_err().to_string();
        assert!(e.contains("use at least 10"), "{e}");
        let base = BaseParameters::of_model(&model, JointTerms::default(), 100, 1).unwrap();
        let mut id = Identification::new(model.clone(), base);
        let e = id.solve().unwrap_err().to_string();
        assert!(e.contains("add samples"), "{e}");
        let e =
            id.add_sample(&[0.0, 0.0], &[0.0, 0.0], &[0.0], &[0.0, 0.0]).unwrap_err().to_string();
        assert!(e.contains("a has 1 values"), "{e}");
        let e = id
            .add_sample(&[0.0; 2], &[0.0; 2], &[0.0; 2], &[0.0, f64::NAN])
            .unwrap_err()
            .to_string();
        assert!(e.contains("tau[1]"), "{e}");
        // Holding still in one pose shows only the gravity torques there: the inertias are not
        // excited.
        for _ in 0..50 {
            id.add_sample(&[0.3, 0.2], &[0.0; 2], &[0.0; 2], &[1.0, 0.5]).unwrap();
        }
        let e = id.solve().unwrap_err().to_string();
        assert!(e.contains("do not excite"), "{e}");
    }
}
