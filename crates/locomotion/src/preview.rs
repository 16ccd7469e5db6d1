//! Kajita's ZMP preview control (lecture 8, "Preview Control"; Kajita et al. 2003): the centre
//! of mass moves as a cart on a table of height `z_c`, its jerk is the input, and an LQ
//! controller with integral action that sees the ZMP reference `N` samples ahead makes the
//! cart-table's ZMP follow it.
//!
//! The discrete cart-table at period `T`, per horizontal axis, state `x = [x, ẋ, ẍ]` (m, m/s,
//! m/s²), input the jerk `u` (m/s³):
//!
//! `x(k+1) = A x(k) + B u(k)`, `A = [1 T T²/2; 0 1 T; 0 0 1]`, `B = [T³/6; T²/2; T]`,
//! `p(k) = C x(k)`, `C = [1 0 −z_c/g]` — the ZMP (m).
//!
//! With the error `e = p − p_ref` and the incremental state `[e(k); Δx(k)]` (Katayama's
//! augmented system `Ã = [1 CA; 0 A]`, `B̃ = [CB; B]`), the cost
//! `Σ Q_e e² + Δxᵀ Q_x Δx + R Δu²` is minimised by
//!
//! `u(k) = −G_i Σᵢ₌₀ᵏ e(i) − G_x x(k) − Σⱼ₌₁ᴺ G_p(j) p_ref(k+j)`
//!
//! with `P` the solution of the Riccati equation of `(Ã, B̃, Q̃, R)` ([`solve_dare`]),
//! `G_i = (R + B̃ᵀPB̃)⁻¹ B̃ᵀPĨ`, `G_x = (R + B̃ᵀPB̃)⁻¹ B̃ᵀP [CA; A]` and the preview gains
//! `G_p(j) = −(R + B̃ᵀPB̃)⁻¹ B̃ᵀ (Ã_cᵀ)^{j−1} P Ĩ`, `Ĩ = [1 0 0 0]ᵀ`, `Ã_c = Ã − B̃ [G_i G_x]`.

use linkwork_geometry::nalgebra::{
    DMatrix, Matrix3, Matrix4, Point2, RowVector3, RowVector4, Vector2, Vector3, Vector4,
};

use crate::error::{Error, Result, check_finite, check_positive};
use crate::riccati::{lq_gain, solve_dare};

/// The design parameters of a preview controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreviewParams {
    /// Sampling period `T`, s.
    pub dt: f64,
    /// Height of the centre of mass (the table), m.
    pub z_c: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// Weight of the squared ZMP error, 1/m².
    pub q_e: f64,
    /// Weights of the squared increments of position, velocity and acceleration (diagonal of
    /// `Q_x`); Kajita uses 0.
    pub q_x: [f64; 3],
    /// Weight of the squared jerk increment, s⁶/m².
    pub r: f64,
    /// How far ahead the controller sees the reference, s (rounded to whole samples).
    pub horizon: f64,
}

impl Default for PreviewParams {
    /// Kajita's parameters: `T` = 5 ms, `z_c` = 0.814 m, `g` = 9.81 m/s², `Q_e` = 1, `Q_x` = 0,
    /// `R` = 10⁻⁶, a 1.6 s preview.
    fn default() -> Self {
        PreviewParams {
            dt: 0.005,
            z_c: 0.814,
            g: 9.81,
            q_e: 1.0,
            q_x: [0.0; 3],
            r: 1e-6,
            horizon: 1.6,
        }
    }
}

/// The gains of a preview controller, computed once from its [`PreviewParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct PreviewGains {
    params: PreviewParams,
    a: Matrix3<f64>,
    b: Vector3<f64>,
    c: RowVector3<f64>,
    p: Matrix4<f64>,
    g_i: f64,
    g_x: RowVector3<f64>,
    g_p: Vec<f64>,
    closed_loop: Matrix4<f64>,
}

impl PreviewGains {
    /// Solves the Riccati equation and computes the gains.
    ///
    /// # Errors
    /// [`Error::NotFinite`] or [`Error::Invalid`] naming the parameter for a period, height,
    /// gravity, `Q_e`, `R` or horizon that is not finite and above 0, or a weight of `Q_x` below
    /// 0; [`Error::Invalid`] for a horizon of more than 10⁶ samples, or when the Riccati
    /// equation has no stabilising solution (a sampling period so long that f64 cannot hold
    /// the model).
    pub fn new(params: PreviewParams) -> Result<Self> {
        let PreviewParams { dt, z_c, g, q_e, q_x, r, horizon } = params;
        for (what, value) in
            [("dt", dt), ("z_c", z_c), ("g", g), ("q_e", q_e), ("r", r), ("horizon", horizon)]
        {
            check_positive(what, value)?;
        }
        check_finite("q_x", &q_x)?;
        if let Some(i) = q_x.iter().position(|w| *w < 0.0) {
            return Err(Error::Invalid {
                what: format!("q_x[{i}]"),
                reason: format!("{} must not be below 0", q_x[i]),
            });
        }
        let samples = (horizon / dt).round();
        if !(1.0..=1e6).contains(&samples) {
            return Err(Error::Invalid {
                what: "horizon".into(),
                reason: format!("{horizon} s is {samples} samples of {dt} s; 1 to 10⁶ are allowed"),
            });
        }
        let samples = samples as usize;
        let a = Matrix3::new(1.0, dt, dt * dt / 2.0, 0.0, 1.0, dt, 0.0, 0.0, 1.0);
        let b = Vector3::new(dt.powi(3) / 6.0, dt * dt / 2.0, dt);
        let c = RowVector3::new(1.0, 0.0, -z_c / g);
        check_finite("cart-table model", a.as_slice())?;
        check_finite("cart-table model", b.as_slice())?;
        check_finite("cart-table model", c.as_slice())?;

        let ca = c * a;
        let mut aa = Matrix4::zeros();
        aa[(0, 0)] = 1.0;
        aa.fixed_view_mut::<1, 3>(0, 1).copy_from(&ca);
        aa.fixed_view_mut::<3, 3>(1, 1).copy_from(&a);
        let mut bb = Vector4::zeros();
        bb[0] = (c * b)[0];
        bb.fixed_rows_mut::<3>(1).copy_from(&b);
        let qq = Matrix4::from_diagonal(&Vector4::new(q_e, q_x[0], q_x[1], q_x[2]));
        let dynamic = |m: &[f64], rows: usize| DMatrix::from_column_slice(rows, m.len() / rows, m);
        let (aa_d, bb_d, rr) =
            (dynamic(aa.as_slice(), 4), dynamic(bb.as_slice(), 4), DMatrix::from_element(1, 1, r));
        let p_d = solve_dare(&aa_d, &bb_d, &dynamic(qq.as_slice(), 4), &rr)?;
        let k_d = lq_gain(&aa_d, &bb_d, &rr, &p_d)?;
        let p = Matrix4::from_column_slice(p_d.as_slice());
        let k = RowVector4::from_column_slice(k_d.as_slice());
        let g_i = k[0];
        let g_x = RowVector3::new(k[1], k[2], k[3]);
        let closed_loop = aa - bb * k;
        let scale = 1.0 / (r + (bb.transpose() * p * bb)[0]);
        let mut x = p.column(0).into_owned();
        let mut g_p = Vec::with_capacity(samples);
        for _ in 0..samples {
            g_p.push(-scale * bb.dot(&x));
            x = closed_loop.transpose() * x;
        }
        check_finite("preview gains", &g_p)?;
        Ok(PreviewGains { params, a, b, c, p, g_i, g_x, g_p, closed_loop })
    }

    /// The parameters the gains were computed for.
    pub fn params(&self) -> &PreviewParams {
        &self.params
    }

    /// The integral gain `G_i` (m/s³ per m·sample of summed ZMP error).
    pub fn g_i(&self) -> f64 {
        self.g_i
    }

    /// The state gain `G_x` (len 3: per m, m/s and m/s² of the cart's state).
    pub fn g_x(&self) -> [f64; 3] {
        [self.g_x[0], self.g_x[1], self.g_x[2]]
    }

    /// The preview gains `G_p(1) … G_p(N)` (len `N` = horizon / T; index `j − 1` holds `G_p(j)`).
    pub fn g_p(&self) -> &[f64] {
        &self.g_p
    }

    /// The number of samples `N` the controller looks ahead.
    pub fn horizon_samples(&self) -> usize {
        self.g_p.len()
    }

    /// The solution `P` of the Riccati equation of the augmented system (4 × 4, symmetric).
    pub fn riccati(&self) -> &Matrix4<f64> {
        &self.p
    }

    /// The augmented closed-loop matrix `Ã − B̃ [G_i G_x]` (4 × 4).
    pub fn closed_loop(&self) -> &Matrix4<f64> {
        &self.closed_loop
    }

    /// The spectral radius of the augmented closed loop: the largest modulus of its
    /// eigenvalues, below 1 for a stable loop.
    pub fn spectral_radius(&self) -> f64 {
        self.closed_loop.complex_eigenvalues().iter().map(|l| l.norm()).fold(0.0, f64::max)
    }

    /// The discrete cart-table `(A, B, C)` at this period and height.
    pub fn cart_table(&self) -> (Matrix3<f64>, Vector3<f64>, RowVector3<f64>) {
        (self.a, self.b, self.c)
    }
}

/// The cart-table's state on both horizontal axes at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartTableState {
    /// The centre of mass's ground projection, m.
    pub com: Point2<f64>,
    /// Its velocity, m/s.
    pub com_velocity: Vector2<f64>,
    /// Its acceleration, m/s².
    pub com_acceleration: Vector2<f64>,
    /// The cart-table's ZMP `C x`, m.
    pub zmp: Point2<f64>,
}

/// A running preview controller: the gains and, per axis, the cart's state and the summed ZMP
/// error. [`step`](Self::step) allocates nothing.
#[derive(Debug, Clone)]
pub struct PreviewController {
    gains: PreviewGains,
    x: [Vector3<f64>; 2],
    error_sum: [f64; 2],
}

impl PreviewController {
    /// The controller with the cart at rest at `com` (m), its ZMP there.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a position that is not finite.
    pub fn new(gains: PreviewGains, com: Point2<f64>) -> Result<Self> {
        check_finite("com", com.coords.as_slice())?;
        Ok(PreviewController {
            gains,
            x: [Vector3::new(com.x, 0.0, 0.0), Vector3::new(com.y, 0.0, 0.0)],
            error_sum: [0.0; 2],
        })
    }

    /// The gains.
    pub fn gains(&self) -> &PreviewGains {
        &self.gains
    }

    /// The cart-table's current state.
    pub fn state(&self) -> CartTableState {
        let [x, y] = &self.x;
        let c = &self.gains.c;
        CartTableState {
            com: Point2::new(x[0], y[0]),
            com_velocity: Vector2::new(x[1], y[1]),
            com_acceleration: Vector2::new(x[2], y[2]),
            zmp: Point2::new((c * x)[0], (c * y)[0]),
        }
    }

    /// One sample: `window[0]` is the reference ZMP now (`p_ref(k)`, m), `window[j]` the one `j`
    /// samples ahead. The controller looks [`horizon_samples`](PreviewGains::horizon_samples)
    /// ahead; a shorter window is held at its last value (a reference that ends and stays).
    /// Applies the jerk and returns the state one sample on. Allocates nothing.
    ///
    /// # Errors
    /// [`Error::Invalid`] for an empty window; [`Error::NotFinite`] naming the first reference
    /// that is not finite (the state is then unchanged).
    pub fn step(&mut self, window: &[Point2<f64>]) -> Result<CartTableState> {
        let Some(last) = window.last() else {
            return Err(Error::Invalid {
                what: "window".into(),
                reason: "no reference ZMP given".into(),
            });
        };
        for (i, p) in window.iter().enumerate() {
            if !(p.x.is_finite() && p.y.is_finite()) {
                let value = if p.x.is_finite() { p.y } else { p.x };
                return Err(Error::NotFinite { what: format!("window[{i}]"), value });
            }
        }
        let gains = &self.gains;
        let mut preview = [0.0; 2];
        for (j, gp) in gains.g_p.iter().enumerate() {
            let p = window.get(j + 1).unwrap_or(last);
            preview[0] += gp * p.x;
            preview[1] += gp * p.y;
        }
        for axis in 0..2 {
            let x = &mut self.x[axis];
            let e = (gains.c * *x)[0] - window[0][axis];
            self.error_sum[axis] += e;
            let u = -gains.g_i * self.error_sum[axis] - (gains.g_x * *x)[0] - preview[axis];
            *x = gains.a * *x + gains.b * u;
        }
        Ok(self.state())
    }

    /// Runs the controller over a whole sampled reference (one point per period `T`), holding
    /// its last value beyond the end: the cart-table's state after each sample (len
    /// `reference.len()`).
    ///
    /// # Errors
    /// As [`step`](Self::step).
    pub fn run(&mut self, reference: &[Point2<f64>]) -> Result<Vec<CartTableState>> {
        (0..reference.len()).map(|k| self.step(&reference[k..])).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_parameters_are_named() {
        let with = |f: fn(&mut PreviewParams)| {
            let mut p = PreviewParams::default();
            f(&mut p);
            PreviewGains::new(p).unwrap_err().to_string()
        };
        assert!(with(|p| p.dt = 0.0).contains("dt"));
        assert!(with(|p| p.z_c = f64::NAN).contains("z_c"));
        assert!(with(|p| p.r = -1.0).contains("r"));
        assert!(with(|p| p.q_x[2] = -1.0).contains("q_x[2]"));
        assert!(with(|p| p.horizon = 1e300).contains("horizon"));
        assert!(with(|p| p.horizon = 1e-300).contains("horizon"));
    }

    #[test]
    fn a_bad_window_is_refused_and_leaves_the_state() {
        let gains =
            PreviewGains::new(PreviewParams { horizon: 0.1, ..Default::default() }).unwrap();
        let mut c = PreviewController::new(gains, Point2::origin()).unwrap();
        assert!(c.step(&[]).is_err());
        let before = c.state();
        let err = c.step(&[Point2::origin(), Point2::new(0.0, f64::INFINITY)]).unwrap_err();
        assert!(err.to_string().contains("window[1]"), "{err}");
        assert_eq!(c.state(), before);
    }

    #[test]
    fn a_held_reference_is_reached_and_kept() {
        let gains = PreviewGains::new(PreviewParams::default()).unwrap();
        let mut c = PreviewController::new(gains, Point2::origin()).unwrap();
        let target = Point2::new(0.1, -0.05);
        let window = [target; 1];
        let mut last = c.state();
        for _ in 0..2000 {
            last = c.step(&window).unwrap();
        }
        assert!((last.zmp - target).norm() < 1e-6, "{last:?}");
        assert!((last.com - target).norm() < 1e-6, "{last:?}");
    }
}
