//! The notes' two worked examples of lecture 8 in closed form, as teaching material and as
//! cross-checks of the recursive algorithms.
//!
//! [`TwoLinkArm`]: the Lagrangian two-joint manipulator — point masses `m₁`, `m₂` at distances
//! `d₁`, `d₂`, hanging down at θ = 0 (`x₂ = d₁ sin θ₁ + d₂ sin(θ₁+θ₂)`,
//! `y₂ = −d₁ cos θ₁ − d₂ cos(θ₁+θ₂)`), `L = K − P`, and the torques in the notes' form
//! `τ_i = Σ_j D_ij θ̈_j + Σ_jk D_ijk θ̇_j θ̇_k + D_i`. `robots/two_link.urdf` is this arm.
//!
//! [`NewtonEulerTwoLink`]: the notes' Newton–Euler two-DoF example — two uniform rods of lengths
//! `l₁`, `l₂` and radius `R` turning about parallel axes, with `F_i = m_i r̈_i` at the centres of
//! mass `r₁ = ½ l₁ (cos θ₁, sin θ₁)`, `r₂ = 2 r₁ + ½ l₂ (cos(θ₁+θ₂), sin(θ₁+θ₂))`, Euler's
//! `τ_i = I_i ω̇_i` with `I_i = m_i l_i²/12 + m_i R²/4`, and the force and torque balance that gives
//! the joint torques.

use linkwork_geometry::Vector3;

/// The coefficients of the two-link Lagrange equations at one configuration (SI units):
/// `τ₁ = D₁₁ θ̈₁ + D₁₂ θ̈₂ + D₁₁₁ θ̇₁² + D₁₂₂ θ̇₂² + D₁₁₂ θ̇₁θ̇₂ + D₁₂₁ θ̇₂θ̇₁ + D₁` and
/// `τ₂ = D₂₁ θ̈₁ + D₂₂ θ̈₂ + D₂₁₁ θ̇₁² + D₂₂₂ θ̇₂² + D₂₁₂ θ̇₁θ̇₂ + D₂₂₁ θ̇₂θ̇₁ + D₂`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(missing_docs)] // The fields are the notes' symbols, documented on the struct.
pub struct LagrangeCoefficients {
    pub d11: f64,
    pub d12: f64,
    pub d21: f64,
    pub d22: f64,
    pub d111: f64,
    pub d122: f64,
    pub d112: f64,
    pub d121: f64,
    pub d211: f64,
    pub d222: f64,
    pub d212: f64,
    pub d221: f64,
    pub d1: f64,
    pub d2: f64,
}

impl LagrangeCoefficients {
    /// `M(θ) = [[D₁₁ D₁₂]; [D₂₁ D₂₂]]`.
    pub fn mass_matrix(&self) -> [[f64; 2]; 2] {
        [[self.d11, self.d12], [self.d21, self.d22]]
    }

    /// `V(θ, θ̇)`: the centripetal and Coriolis terms.
    pub fn velocity_terms(&self, theta_dot: [f64; 2]) -> [f64; 2] {
        let [w1, w2] = theta_dot;
        [
            self.d111 * w1 * w1 + self.d122 * w2 * w2 + (self.d112 + self.d121) * w1 * w2,
            self.d211 * w1 * w1 + self.d222 * w2 * w2 + (self.d212 + self.d221) * w1 * w2,
        ]
    }

    /// `G(θ) = [D₁; D₂]`.
    pub fn gravity(&self) -> [f64; 2] {
        [self.d1, self.d2]
    }
}

/// The notes' Lagrangian two-link arm: point masses `m1`, `m2` (kg) at distances `d1`, `d2` (m),
/// gravity `g` (m/s², a magnitude: the arm hangs along −g at θ = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoLinkArm {
    /// Mass at the end of link 1, kg.
    pub m1: f64,
    /// Mass at the end of link 2, kg.
    pub m2: f64,
    /// Distance from joint 1 to mass 1 (and joint 2), m.
    pub d1: f64,
    /// Distance from joint 2 to mass 2, m.
    pub d2: f64,
    /// Gravitational acceleration, m/s² (positive).
    pub g: f64,
}

impl TwoLinkArm {
    /// `D_ij`, `D_ijk`, `D_i` at `theta` (rad):
    /// `D₁₁ = (m₁+m₂) d₁² + m₂ d₂² + 2 m₂ d₁ d₂ cos θ₂`, `D₁₂ = D₂₁ = m₂ d₂² + m₂ d₁ d₂ cos θ₂`,
    /// `D₂₂ = m₂ d₂²`; `D₁₂₂ = D₁₁₂ = D₁₂₁ = −m₂ d₁ d₂ sin θ₂`, `D₂₁₁ = m₂ d₁ d₂ sin θ₂`, the others
    /// zero; `D₁ = (m₁+m₂) g d₁ sin θ₁ + m₂ g d₂ sin(θ₁+θ₂)`, `D₂ = m₂ g d₂ sin(θ₁+θ₂)`.
    pub fn coefficients(&self, theta: [f64; 2]) -> LagrangeCoefficients {
        let TwoLinkArm { m1, m2, d1, d2, g } = *self;
        let (s2, c2) = theta[1].sin_cos();
        let s1 = theta[0].sin();
        let s12 = (theta[0] + theta[1]).sin();
        let coupling = m2 * d1 * d2;
        LagrangeCoefficients {
            d11: (m1 + m2) * d1 * d1 + m2 * d2 * d2 + 2.0 * coupling * c2,
            d12: m2 * d2 * d2 + coupling * c2,
            d21: m2 * d2 * d2 + coupling * c2,
            d22: m2 * d2 * d2,
            d111: 0.0,
            d122: -coupling * s2,
            d112: -coupling * s2,
            d121: -coupling * s2,
            d211: coupling * s2,
            d222: 0.0,
            d212: 0.0,
            d221: 0.0,
            d1: (m1 + m2) * g * d1 * s1 + m2 * g * d2 * s12,
            d2: m2 * g * d2 * s12,
        }
    }

    /// `τ = M(θ) θ̈ + V(θ, θ̇) + G(θ)` (N·m).
    pub fn torques(&self, theta: [f64; 2], theta_dot: [f64; 2], theta_ddot: [f64; 2]) -> [f64; 2] {
        let c = self.coefficients(theta);
        let m = c.mass_matrix();
        let v = c.velocity_terms(theta_dot);
        let g = c.gravity();
        [
            m[0][0] * theta_ddot[0] + m[0][1] * theta_ddot[1] + v[0] + g[0],
            m[1][0] * theta_ddot[0] + m[1][1] * theta_ddot[1] + v[1] + g[1],
        ]
    }

    /// Kinetic energy `K₁ + K₂` (J): `K₁ = ½ m₁ d₁² θ̇₁²`, `K₂ = ½ m₂ v₂²`.
    pub fn kinetic_energy(&self, theta: [f64; 2], theta_dot: [f64; 2]) -> f64 {
        let TwoLinkArm { m1, m2, d1, d2, .. } = *self;
        let (w1, w12) = (theta_dot[0], theta_dot[0] + theta_dot[1]);
        let (x_dot, y_dot) = (
            d1 * theta[0].cos() * w1 + d2 * (theta[0] + theta[1]).cos() * w12,
            d1 * theta[0].sin() * w1 + d2 * (theta[0] + theta[1]).sin() * w12,
        );
        0.5 * m1 * d1 * d1 * w1 * w1 + 0.5 * m2 * (x_dot * x_dot + y_dot * y_dot)
    }

    /// Potential energy `P₁ + P₂` (J): `−m₁ g d₁ cos θ₁ − m₂ g (d₁ cos θ₁ + d₂ cos(θ₁+θ₂))`.
    pub fn potential_energy(&self, theta: [f64; 2]) -> f64 {
        let TwoLinkArm { m1, m2, d1, d2, g } = *self;
        let (c1, c12) = (theta[0].cos(), (theta[0] + theta[1]).cos());
        -m1 * g * d1 * c1 - m2 * g * (d1 * c1 + d2 * c12)
    }
}

/// The notes' Newton–Euler two-DoF example: rods of mass `m1`, `m2` (kg), lengths `l1`, `l2` (m)
/// and radius `radius` (m) in a plane, joint axes normal to it, and an in-plane gravity vector
/// `gravity` (m/s², `[g_x, g_y]`; `[0, 0]` for the notes' horizontal arm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonEulerTwoLink {
    /// Mass of rod 1, kg.
    pub m1: f64,
    /// Mass of rod 2, kg.
    pub m2: f64,
    /// Length of rod 1, m (joint 2 sits at its end).
    pub l1: f64,
    /// Length of rod 2, m.
    pub l2: f64,
    /// Radius of both rods, m.
    pub radius: f64,
    /// In-plane gravitational acceleration `[g_x, g_y]`, m/s².
    pub gravity: [f64; 2],
}

impl NewtonEulerTwoLink {
    /// `I_i = m_i l_i²/12 + m_i R²/4` (kg·m²): each rod's inertia about its centre, normal to the
    /// plane.
    pub fn inertias(&self) -> [f64; 2] {
        let r2 = self.radius * self.radius;
        [
            self.m1 * self.l1 * self.l1 / 12.0 + self.m1 * r2 / 4.0,
            self.m2 * self.l2 * self.l2 / 12.0 + self.m2 * r2 / 4.0,
        ]
    }

    /// The joint torques (N·m) for `theta`, `theta_dot`, `theta_ddot` (rad, rad/s, rad/s²):
    /// Newton's `F_i = m_i (r̈_i − g)` at each centre of mass and Euler's `I_i ω̇_i` (the
    /// gyroscopic `ω × Iω` vanishes in the plane), balanced from the tip: joint 2 carries rod 2,
    /// `τ₂ = I₂ ω̇₂ + (r₂ − p₂) × F₂`, and joint 1 both rods,
    /// `τ₁ = τ₂ + I₁ ω̇₁ + r₁ × F₁ + p₂ × F₂` (`p₂ = 2 r₁` the position of joint 2).
    pub fn torques(&self, theta: [f64; 2], theta_dot: [f64; 2], theta_ddot: [f64; 2]) -> [f64; 2] {
        let [i1, i2] = self.inertias();
        let (w1, w12) = (theta_dot[0], theta_dot[0] + theta_dot[1]);
        let (a1, a12) = (theta_ddot[0], theta_ddot[0] + theta_ddot[1]);
        let (s1, c1) = theta[0].sin_cos();
        let (s12, c12) = (theta[0] + theta[1]).sin_cos();
        // A point at distance d along an angle φ: r = d (cos φ, sin φ),
        // r̈ = d (−sin φ φ̈ − cos φ φ̇², cos φ φ̈ − sin φ φ̇²).
        let along = |d: f64, (s, c): (f64, f64), w: f64, a: f64| {
            (
                Vector3::new(d * c, d * s, 0.0),
                Vector3::new(d * (-s * a - c * w * w), d * (c * a - s * w * w), 0.0),
            )
        };
        let (r1, r1_dd) = along(0.5 * self.l1, (s1, c1), w1, a1);
        let (p2, p2_dd) = along(self.l1, (s1, c1), w1, a1);
        let (half2, half2_dd) = along(0.5 * self.l2, (s12, c12), w12, a12);
        let (r2, r2_dd) = (p2 + half2, p2_dd + half2_dd);
        let g = Vector3::new(self.gravity[0], self.gravity[1], 0.0);
        let f1 = (r1_dd - g) * self.m1;
        let f2 = (r2_dd - g) * self.m2;
        let tau2 = i2 * a12 + (r2 - p2).cross(&f2).z;
        let tau1 = tau2 + i1 * a1 + r1.cross(&f1).z + p2.cross(&f2).z;
        [tau1, tau2]
    }
}
