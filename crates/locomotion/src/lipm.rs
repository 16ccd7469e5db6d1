//! The linear inverted pendulum (lecture 8, "Inverted Pendulum", case (d)): a point mass kept
//! at a constant height `z_c` above level ground on a massless telescopic leg whose foot — the
//! ZMP `p` — is where the ground pushes. Along each horizontal axis `ẍ = ω² (x − p)`,
//! `ω = √(g / z_c)`: solved exactly with `cosh` and `sinh`, no integration. Lengths in m, times
//! in s; the axes are independent, so a state is one axis (`x`, `ẋ`) or two (see [`State2`]).

use linkwork_geometry::nalgebra::{Point2, Vector2};

use crate::error::{Result, check_finite, check_positive, check_result};

/// Standard gravity, m/s².
pub const G: f64 = 9.80665;

/// A pendulum of constant height `z_c` (m) under gravity `g` (m/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lipm {
    z_c: f64,
    g: f64,
    omega: f64,
}

/// One axis of the pendulum's state: position and velocity of the mass (m, m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Position, m.
    pub x: f64,
    /// Velocity, m/s.
    pub v: f64,
}

/// Both horizontal axes: the mass's ground projection and its velocity (m, m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State2 {
    /// Position on the ground plane, m.
    pub x: Point2<f64>,
    /// Velocity, m/s.
    pub v: Vector2<f64>,
}

impl Lipm {
    /// The pendulum at height `z_c` (m) under standard gravity.
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) or [`Error::Invalid`](crate::Error::Invalid)
    /// for a height that is not finite and above 0.
    pub fn new(z_c: f64) -> Result<Self> {
        Self::with_gravity(z_c, G)
    }

    /// The pendulum at height `z_c` (m) under gravity `g` (m/s²).
    ///
    /// # Errors
    /// As [`new`](Self::new), and for a gravity not finite and above 0.
    pub fn with_gravity(z_c: f64, g: f64) -> Result<Self> {
        check_positive("z_c", z_c)?;
        check_positive("g", g)?;
        Ok(Lipm { z_c, g, omega: (g / z_c).sqrt() })
    }

    /// The height, m.
    pub fn z_c(&self) -> f64 {
        self.z_c
    }

    /// The gravity, m/s².
    pub fn g(&self) -> f64 {
        self.g
    }

    /// `ω = √(g / z_c)`, 1/s.
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The time constant `T_c = 1/ω = √(z_c / g)`, s.
    pub fn time_constant(&self) -> f64 {
        1.0 / self.omega
    }

    /// The state `t` seconds after `s`, the ZMP at `p` all along (m):
    /// `x(t) = p + (x₀ − p) cosh ωt + ẋ₀/ω sinh ωt`, `ẋ(t) = (x₀ − p) ω sinh ωt + ẋ₀ cosh ωt`.
    /// `t` may be negative (the state before).
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) for a state, ZMP or time that is not
    /// finite; [`Error::Overflow`](crate::Error::Overflow) when the state does not fit an f64
    /// (the pendulum diverges as `e^{ωt}`: a time of many `T_c` or huge values).
    pub fn after(&self, s: State, p: f64, t: f64) -> Result<State> {
        check_finite("state", &[s.x, s.v])?;
        check_finite("zmp", &[p])?;
        check_finite("t", &[t])?;
        let w = self.omega;
        let (c, sh) = ((w * t).cosh(), (w * t).sinh());
        let out = State { x: p + (s.x - p) * c + s.v / w * sh, v: (s.x - p) * w * sh + s.v * c };
        check_result("pendulum state", &[out.x, out.v])?;
        Ok(out)
    }

    /// [`after`](Self::after) on both axes, the ZMP at `p`.
    ///
    /// # Errors
    /// As [`after`](Self::after).
    pub fn after2(&self, s: State2, p: &Point2<f64>, t: f64) -> Result<State2> {
        let x = self.after(State { x: s.x.x, v: s.v.x }, p.x, t)?;
        let y = self.after(State { x: s.x.y, v: s.v.y }, p.y, t)?;
        Ok(State2 { x: Point2::new(x.x, y.x), v: Vector2::new(x.v, y.v) })
    }

    /// The orbital energy about the ZMP `p`, `ẋ²/2 − ω² (x − p)²/2` (m²/s²), constant while
    /// the ZMP stays: positive, the mass passes over `p`; negative, it turns back before;
    /// zero, it comes to rest over it (or leaves it forever).
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) for a value that is not finite;
    /// [`Error::Overflow`](crate::Error::Overflow) for an energy beyond f64.
    pub fn orbital_energy(&self, s: State, p: f64) -> Result<f64> {
        check_finite("state", &[s.x, s.v])?;
        check_finite("zmp", &[p])?;
        let d = s.x - p;
        let (kinetic, potential) = (0.5 * s.v * s.v, 0.5 * self.omega * self.omega * d * d);
        check_result("orbital energy", &[kinetic, potential])?;
        Ok(kinetic - potential)
    }

    /// The speed with which the mass passes over the ZMP `p` (m/s, its sign kept), `None` when
    /// it does not reach it (orbital energy below zero, or moving away from it).
    ///
    /// # Errors
    /// As [`orbital_energy`](Self::orbital_energy).
    pub fn speed_over(&self, s: State, p: f64) -> Result<Option<f64>> {
        let e = self.orbital_energy(s, p)?;
        let towards = (p - s.x) * s.v > 0.0 || s.x == p;
        Ok((e >= 0.0 && towards).then(|| (2.0 * e).sqrt().copysign(s.v)))
    }

    /// The support leg exchanged (lecture 8, "Support Leg Exchange"): the mass starts over the
    /// stance foot at `0` with speed `v0` (m/s), the next foot lands at `step` (m) ahead after
    /// `t_touch` seconds, and the mass passes over it with the returned speed (`None`: it
    /// never gets there, it falls back). A later touchdown speeds the walk up, an earlier one
    /// slows it down.
    ///
    /// # Errors
    /// [`Error::NotFinite`](crate::Error::NotFinite) for a value that is not finite.
    pub fn exchange(&self, v0: f64, step: f64, t_touch: f64) -> Result<Option<f64>> {
        let at = self.after(State { x: 0.0, v: v0 }, 0.0, t_touch)?;
        check_finite("step", &[step])?;
        self.speed_over(at, step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ẍ = ω² (x − p)` by classical Runge–Kutta, `n` steps.
    fn integrate(w: f64, s: State, p: f64, t: f64, n: usize) -> State {
        let h = t / n as f64;
        let f = |x: f64, v: f64| (v, w * w * (x - p));
        let (mut x, mut v) = (s.x, s.v);
        for _ in 0..n {
            let (k1x, k1v) = f(x, v);
            let (k2x, k2v) = f(x + h / 2.0 * k1x, v + h / 2.0 * k1v);
            let (k3x, k3v) = f(x + h / 2.0 * k2x, v + h / 2.0 * k2v);
            let (k4x, k4v) = f(x + h * k3x, v + h * k3v);
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        State { x, v }
    }

    #[test]
    fn the_exact_solution_agrees_with_integration_and_runs_backwards() {
        let lipm = Lipm::new(0.8).unwrap();
        assert!((lipm.time_constant() - (0.8f64 / G).sqrt()).abs() < 1e-15);
        let mut compared = 0;
        for (x, v, p, t) in [(0.1, 0.3, 0.0, 0.7), (-0.05, 0.5, 0.1, 0.4), (0.2, -0.4, -0.1, 1.0)] {
            let s = State { x, v };
            let exact = lipm.after(s, p, t).unwrap();
            let numeric = integrate(lipm.omega(), s, p, t, 20_000);
            assert!((exact.x - numeric.x).abs() < 1e-9 && (exact.v - numeric.v).abs() < 1e-9);
            // Backwards gives the start again; the orbital energy stays.
            let back = lipm.after(exact, p, -t).unwrap();
            assert!((back.x - x).abs() < 1e-12 && (back.v - v).abs() < 1e-12, "{back:?}");
            let (e0, e1) = (lipm.orbital_energy(s, p).unwrap(), lipm.orbital_energy(exact, p));
            assert!((e0 - e1.unwrap()).abs() < 1e-12);
            compared += 1;
        }
        assert_eq!(compared, 3);
    }

    #[test]
    fn a_later_touchdown_speeds_the_walk_up_an_earlier_one_slows_it_down() {
        let lipm = Lipm::new(0.8).unwrap();
        let speeds: Vec<f64> = [0.3, 0.35, 0.4, 0.45]
            .iter()
            .map(|&t| lipm.exchange(0.4, 0.3, t).unwrap().expect("passes over the next foot"))
            .collect();
        assert!(speeds.windows(2).all(|w| w[1] > w[0]), "{speeds:?}");
        // Too early a touchdown, too far ahead: the mass falls back before the next foot.
        assert_eq!(lipm.exchange(0.4, 0.6, 0.1).unwrap(), None);
        // At rest over the foot: speed 0 (a balanced state, orbital energy 0).
        assert_eq!(lipm.speed_over(State { x: 0.0, v: 0.0 }, 0.0).unwrap(), Some(0.0));
    }

    #[test]
    fn both_axes_at_once_and_bad_input_is_named() {
        let lipm = Lipm::new(0.8).unwrap();
        let s = State2 { x: Point2::new(0.1, -0.05), v: Vector2::new(0.4, 0.1) };
        let p = Point2::new(0.0, 0.05);
        let both = lipm.after2(s, &p, 0.3).unwrap();
        let x = lipm.after(State { x: 0.1, v: 0.4 }, 0.0, 0.3).unwrap();
        assert_eq!((both.x.x, both.v.x), (x.x, x.v));
        for (z, g) in [(0.0, G), (-1.0, G), (f64::NAN, G), (0.8, 0.0), (0.8, f64::INFINITY)] {
            let err = Lipm::with_gravity(z, g).unwrap_err().to_string();
            assert!(err.contains("z_c") || err.contains('g'), "{err}");
        }
        assert!(lipm.after(State { x: f64::NAN, v: 0.0 }, 0.0, 1.0).is_err());
        assert!(lipm.after(s2(0.0), 0.0, f64::INFINITY).is_err());
        // Finite inputs whose answer is beyond f64: an overflow named, never NaN or ∞.
        let err = lipm.after(s2(0.1), 0.0, 1e300).unwrap_err().to_string();
        assert!(err.contains("pendulum state") && err.contains("overflows"), "{err}");
        assert!(lipm.after(State { x: 1e300, v: -1e300 }, 0.0, 10.0).is_err());
        assert!(lipm.orbital_energy(State { x: 1e300, v: 1e300 }, 0.0).is_err());
        assert!(lipm.exchange(1e300, 1e300, 1.0).is_err());
    }

    fn s2(x: f64) -> State {
        State { x, v: 0.0 }
    }
}
