//! Spatial vector algebra for rigid-body kinematics and dynamics (Featherstone's notation,
//! Pinocchio's layout).
//!
//! * [`Motion`] — a twist: spatial velocity or acceleration, or a differential motion (d, δ).
//! * [`Force`] — a wrench: force and torque, or momentum.
//! * [`Inertia`] — a rigid body's spatial inertia.
//!
//! Every spatial vector is stored **linear part first**: `[v; ω]` for a motion, `[f; τ]` for a
//! force, as Pinocchio and the Robotics Toolbox do. A spatial vector is *expressed in* a frame and
//! *taken at* that frame's origin: the linear part of a motion of body B in frame A is the velocity
//! of the point of B that coincides with A's origin, its angular part B's angular velocity, both
//! in A's axes. [`Pose`](crate::Pose) changes the frame: with `X_AB`,
//! `V_A = X_AB.act_motion(&V_B)` and `F_A = X_AB.act_force(&F_B)`.

/// The parts `Motion` and `Force` share: constructors, the 6-vector layout (linear first),
/// vector-space arithmetic and `approx` comparison. One definition, so the two cannot drift.
macro_rules! spatial_vector {
    ($t:ident, $six:literal) => {
        impl $t {
            /// From the linear and the angular part.
            #[inline]
            pub const fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
                $t { linear, angular }
            }

            /// The zero vector.
            #[inline]
            pub fn zero() -> Self {
                $t { linear: Vector3::zeros(), angular: Vector3::zeros() }
            }

            #[doc = concat!("From `", $six, "` (6 numbers, linear part first).")]
            #[inline]
            pub fn from_vector6(v: &Vector6<f64>) -> Self {
                $t {
                    linear: v.fixed_rows::<3>(0).into_owned(),
                    angular: v.fixed_rows::<3>(3).into_owned(),
                }
            }

            #[doc = concat!("`", $six, "` (6 numbers, linear part first).")]
            #[inline]
            pub fn to_vector6(&self) -> Vector6<f64> {
                let (l, a) = (&self.linear, &self.angular);
                Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
            }
        }

        impl core::ops::Add for $t {
            type Output = $t;
            #[inline]
            fn add(self, rhs: $t) -> $t {
                $t { linear: self.linear + rhs.linear, angular: self.angular + rhs.angular }
            }
        }

        impl core::ops::Sub for $t {
            type Output = $t;
            #[inline]
            fn sub(self, rhs: $t) -> $t {
                $t { linear: self.linear - rhs.linear, angular: self.angular - rhs.angular }
            }
        }

        impl core::ops::AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, rhs: $t) {
                self.linear += rhs.linear;
                self.angular += rhs.angular;
            }
        }

        impl core::ops::SubAssign for $t {
            #[inline]
            fn sub_assign(&mut self, rhs: $t) {
                self.linear -= rhs.linear;
                self.angular -= rhs.angular;
            }
        }

        impl core::ops::Neg for $t {
            type Output = $t;
            #[inline]
            fn neg(self) -> $t {
                $t { linear: -self.linear, angular: -self.angular }
            }
        }

        impl core::ops::Mul<f64> for $t {
            type Output = $t;
            #[inline]
            fn mul(self, s: f64) -> $t {
                $t { linear: self.linear * s, angular: self.angular * s }
            }
        }

        impl approx::AbsDiffEq for $t {
            type Epsilon = f64;
            fn default_epsilon() -> f64 {
                f64::EPSILON
            }
            fn abs_diff_eq(&self, other: &Self, epsilon: f64) -> bool {
                self.linear.abs_diff_eq(&other.linear, epsilon)
                    && self.angular.abs_diff_eq(&other.angular, epsilon)
            }
        }
    };
}

mod force;
mod inertia;
mod motion;

pub use force::Force;
pub use inertia::{INERTIA_TOLERANCE, Inertia, InertiaDefect, inertia_defect, parallel_axis};
pub use motion::Motion;
