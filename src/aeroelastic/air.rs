//! The air seen by the lattice in the body frame of a moving aircraft (or a wing in a wind tunnel), with gusts
//! fixed in the air.
//!
//! The body frame `b` moves with the body origin P (inertial frame `g`), attitude R = rot_g_from_b, body-frame
//! velocity V and rate Omega. The air moves with a uniform wind W (in `g`; zero in free flight, the tunnel flow
//! for a clamped wing) carrying frozen gusts w_gust(X - W t) (fixed in the air: fixed in `g` without wind). At a
//! body point x the undisturbed air velocity relative to `b`, in `b` components, is
//!   v(x) = R^T (W + w_gust(P + R x - W t)) - (V + Omega x x).
//! One vortex-lattice step moves the wake with the air at the step's start and solves at its end, so the field
//! holds the body motion at both instants and answers for the one nearer the asked time.

use crate::aero::AirField;
use crate::aero::flow::Gust;
use crate::math::{Mat3, Vec3};

/// The rigid motion of the body frame at one instant.
#[derive(Debug, Clone, Copy)]
pub struct BodyMotion {
    /// Time [s].
    pub t_s: f64,
    /// Body-origin position [m], `g`.
    pub position_g: Vec3,
    /// rot_g_from_b.
    pub rot_g_from_b: Mat3,
    /// Body-origin velocity [m/s], `b`.
    pub velocity_b: Vec3,
    /// Body rate [rad/s], `b`.
    pub omega_b: Vec3,
}

impl BodyMotion {
    /// The motion of a flight state.
    pub fn of(s: &crate::flight::FlightState) -> Self {
        Self {
            t_s: s.t_s,
            position_g: s.position_g,
            rot_g_from_b: s.rot_g_from_b.to_rotation_matrix().into_inner(),
            velocity_b: s.velocity_b,
            omega_b: s.omega_b,
        }
    }
}

/// The air field of one lattice step (or of a steady solve: both motions equal).
#[derive(Debug, Clone)]
pub struct AircraftAir<'g> {
    /// Body motion at the start of the step.
    pub before: BodyMotion,
    /// Body motion at the end of the step.
    pub after: BodyMotion,
    /// Uniform wind W [m/s], `g`.
    pub wind_g: Vec3,
    /// Gusts frozen in the air.
    pub gusts: &'g [Gust],
}

impl AircraftAir<'_> {
    /// Gust velocity [m/s], `g`, at the inertial point `x_g` and time `t`.
    pub fn gust_g(&self, x_g: &Vec3, t: f64) -> Vec3 {
        let xa = x_g - self.wind_g * t;
        self.gusts.iter().map(|g| g.velocity(&xa)).sum()
    }
}

impl AirField for AircraftAir<'_> {
    fn velocity(&self, x: &Vec3, t: f64) -> Vec3 {
        let k = if (t - self.before.t_s).abs() <= (t - self.after.t_s).abs() {
            &self.before
        } else {
            &self.after
        };
        let xg = k.position_g + k.rot_g_from_b * x;
        let w = self.wind_g + self.gust_g(&xg, t);
        k.rot_g_from_b.transpose() * w - (k.velocity_b + k.omega_b.cross(x))
    }
}
