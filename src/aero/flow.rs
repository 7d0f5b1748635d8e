//! Prescribed rigid-body kinematics and gusts: the air velocity seen in the body frame.
//!
//! The body frame `b` (x aft, y right, z up) moves through still air with gusts fixed in the inertial frame `g`.
//! The flight path is along -x_g at speed U; the body is pitched nose-up by alpha + theta(t) (rotation about +y,
//! R_gb = R_y(alpha + theta)) about the pitch axis point x_a (body frame), which plunges by h(t) along +z_g:
//!   X_a(t) = (-U t, 0, h(t)),  X(x) = X_a + R_gb (x - x_a),  v_point = dX_a/dt + theta_dot e_y x R_gb (x - x_a),
//!   v_air,b(x, t) = R_gb^T (w_gust(X, t) - v_point).
//! theta(t) = theta_0 sin(omega t + phase), h(t) = h_0 sin(omega t). At t = 0 with no motion the body origin is
//! at the origin of `g`. Gust penetration xi = X_front - X_g (the aircraft moves towards -x_g).

use crate::aero::AirField;
use crate::math::{Mat3, Vec3};

/// Spanwise shape of a gust.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpanwiseShape {
    /// Same everywhere.
    Uniform,
    /// cos(pi Y / b): +1 on the centreline, -1 at |Y| = b (DARPA form with b the semi-span).
    CosPiYOverB,
    /// cos(pi Y / (2 b)): zero at |Y| = b.
    CosPiYOver2B,
}

/// Longitudinal gust profile.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GustProfile {
    /// w = amplitude for xi >= 0.
    SharpEdged,
    /// w = (amplitude / 2) (1 - cos(2 pi xi / L)) for 0 <= xi <= L (`amplitude` is the peak; for the DARPA gust
    /// it is U_ds).
    OneMinusCosine,
    /// w = amplitude f(xi) for every xi (ahead of the front too) with f the table of (xi [m], f) points, linear
    /// between them and the end values held outside them ([`crate::math::table::held_linear`]; xi not decreasing).
    /// A Nastran GUST's time function T(t) at the flight speed V: the points (V t_i, T(t_i)).
    Tabulated(Vec<(f64, f64)>),
}

/// A gust field fixed in the inertial frame.
#[derive(Debug, Clone)]
pub struct Gust {
    /// Longitudinal profile.
    pub profile: GustProfile,
    /// Peak velocity [m/s] (signed: multiply by `sign` of the config).
    pub amplitude_m_s: f64,
    /// Gust length L [m] (1-cos profiles).
    pub length_m: f64,
    /// X_g of the gust front [m].
    pub front_x_m: f64,
    /// Unit direction of the gust velocity in `g` (usually +z).
    pub direction: Vec3,
    /// Spanwise shape.
    pub spanwise: SpanwiseShape,
    /// b [m] of the spanwise shape.
    pub semi_span_m: f64,
}

impl Gust {
    /// Gust velocity [m/s] in `g` at the inertial point `x` [m].
    pub fn velocity(&self, x: &Vec3) -> Vec3 {
        let xi = self.front_x_m - x.x;
        let long = match &self.profile {
            GustProfile::Tabulated(points) => crate::math::table::held_linear(points, xi),
            _ if xi < 0.0 => return Vec3::zeros(),
            GustProfile::SharpEdged => 1.0,
            GustProfile::OneMinusCosine if xi <= self.length_m => {
                0.5 * (1.0 - (2.0 * std::f64::consts::PI * xi / self.length_m).cos())
            }
            GustProfile::OneMinusCosine => 0.0,
        };
        let span = match self.spanwise {
            SpanwiseShape::Uniform => 1.0,
            SpanwiseShape::CosPiYOverB => (std::f64::consts::PI * x.y / self.semi_span_m).cos(),
            SpanwiseShape::CosPiYOver2B => {
                (std::f64::consts::PI * x.y / (2.0 * self.semi_span_m)).cos()
            }
        };
        self.direction * (self.amplitude_m_s * long * span)
    }
}

/// Prescribed rigid motion of the body frame (see the module docs).
#[derive(Debug, Clone, Copy)]
pub struct RigidMotion {
    /// Flight speed U [m/s].
    pub speed_m_s: f64,
    /// Mean angle of attack alpha [rad].
    pub alpha_rad: f64,
    /// Pitch amplitude theta_0 [rad].
    pub pitch_amplitude_rad: f64,
    /// Pitch phase lead over the plunge [rad].
    pub pitch_phase_rad: f64,
    /// Plunge amplitude h_0 [m] (positive up).
    pub plunge_amplitude_m: f64,
    /// Circular frequency omega [rad/s].
    pub omega_rad_s: f64,
    /// Pitch axis point x_a [m], body frame (the axis is parallel to y).
    pub axis_point_m: Vec3,
}

impl RigidMotion {
    /// Steady flight at speed `u` and angle of attack `alpha` [rad].
    pub fn steady(u: f64, alpha: f64) -> Self {
        Self {
            speed_m_s: u,
            alpha_rad: alpha,
            pitch_amplitude_rad: 0.0,
            pitch_phase_rad: 0.0,
            plunge_amplitude_m: 0.0,
            omega_rad_s: 0.0,
            axis_point_m: Vec3::zeros(),
        }
    }
    /// Pitch angle theta(t) [rad] and rate [rad/s].
    pub fn pitch(&self, t: f64) -> (f64, f64) {
        let ph = self.omega_rad_s * t + self.pitch_phase_rad;
        (
            self.pitch_amplitude_rad * ph.sin(),
            self.pitch_amplitude_rad * self.omega_rad_s * ph.cos(),
        )
    }
    /// Plunge h(t) [m] and rate [m/s].
    pub fn plunge(&self, t: f64) -> (f64, f64) {
        let ph = self.omega_rad_s * t;
        (
            self.plunge_amplitude_m * ph.sin(),
            self.plunge_amplitude_m * self.omega_rad_s * ph.cos(),
        )
    }
    /// Rotation R_gb at time t.
    pub fn rot_g_from_b(&self, t: f64) -> Mat3 {
        let a = self.alpha_rad + self.pitch(t).0;
        let (s, c) = a.sin_cos();
        Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
    }
    /// Inertial position [m] of the body point `x` at time t.
    pub fn position_g(&self, x: &Vec3, t: f64) -> Vec3 {
        let xa = Vec3::new(-self.speed_m_s * t, 0.0, self.plunge(t).0);
        xa + self.rot_g_from_b(t) * (x - self.axis_point_m)
    }
}

/// The air velocity field in the body frame for a rigid motion with gusts.
#[derive(Debug, Clone)]
pub struct BodyFrameAir {
    /// The prescribed motion.
    pub motion: RigidMotion,
    /// Gusts (summed).
    pub gusts: Vec<Gust>,
}

impl AirField for BodyFrameAir {
    fn velocity(&self, x: &Vec3, t: f64) -> Vec3 {
        let m = &self.motion;
        let r = m.rot_g_from_b(t);
        let arm = r * (x - m.axis_point_m);
        let (_, theta_dot) = m.pitch(t);
        let (_, h_dot) = m.plunge(t);
        let v_point =
            Vec3::new(-m.speed_m_s, 0.0, h_dot) + Vec3::new(0.0, theta_dot, 0.0).cross(&arm);
        let xg = Vec3::new(-m.speed_m_s * t, 0.0, m.plunge(t).0) + arm;
        let gust: Vec3 = self.gusts.iter().map(|g| g.velocity(&xg)).sum();
        r.transpose() * (gust - v_point)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn steady_flight_sees_air_from_below_at_positive_alpha() {
        let a = 0.1;
        let air = BodyFrameAir {
            motion: RigidMotion::steady(10.0, a),
            gusts: vec![],
        };
        assert_relative_eq!(
            air.velocity(&Vec3::new(0.3, 1.0, 0.0), 2.0),
            Vec3::new(10.0 * a.cos(), 0.0, 10.0 * a.sin()),
            epsilon = 1e-12
        );
    }

    #[test]
    fn pitch_rate_adds_rotation_velocity() {
        let mut m = RigidMotion::steady(10.0, 0.0);
        m.pitch_amplitude_rad = 0.01;
        m.omega_rad_s = 2.0;
        let air = BodyFrameAir {
            motion: m,
            gusts: vec![],
        };
        // at t = 0 theta = 0, theta_dot = 0.02; a point 1 m aft of the axis moves down (nose-up rotation)
        let v = air.velocity(&Vec3::new(1.0, 0.0, 0.0), 0.0);
        assert_relative_eq!(v, Vec3::new(10.0, 0.0, 0.02), epsilon = 1e-12);
    }

    #[test]
    fn darpa_gust_shape() {
        let g = Gust {
            profile: GustProfile::OneMinusCosine,
            amplitude_m_s: 2.0,
            length_m: 40.0,
            front_x_m: 0.0,
            direction: Vec3::z(),
            spanwise: SpanwiseShape::CosPiYOverB,
            semi_span_m: 3.0,
        };
        assert_relative_eq!(
            g.velocity(&Vec3::new(-20.0, 0.0, 0.0)).z,
            2.0,
            epsilon = 1e-12
        );
        assert_relative_eq!(
            g.velocity(&Vec3::new(-20.0, 3.0, 0.0)).z,
            -2.0,
            epsilon = 1e-12
        );
        assert_relative_eq!(
            g.velocity(&Vec3::new(-20.0, 1.5, 0.0)).z,
            0.0,
            epsilon = 1e-12
        );
        assert_eq!(g.velocity(&Vec3::new(1.0, 0.0, 0.0)).z, 0.0);
    }

    #[test]
    fn tabulated_gust_interpolates_its_table() {
        // the 1-cos gust of length 4 m on 5 points: exact at the points (0, 1/2, 1, 1/2, 0), linear between
        let l = 4.0;
        let pts: Vec<(f64, f64)> = (0..=4)
            .map(|k| {
                let xi = l * k as f64 / 4.0;
                (
                    xi,
                    0.5 * (1.0 - (2.0 * std::f64::consts::PI * xi / l).cos()),
                )
            })
            .collect();
        let g = Gust {
            profile: GustProfile::Tabulated(pts),
            amplitude_m_s: 2.0,
            length_m: 0.0,
            front_x_m: 1.0,
            direction: Vec3::z(),
            spanwise: SpanwiseShape::Uniform,
            semi_span_m: 1.0,
        };
        // xi = 1 - x
        assert_relative_eq!(
            g.velocity(&Vec3::new(-1.0, 0.0, 0.0)).z,
            2.0,
            epsilon = 1e-12
        );
        assert_relative_eq!(
            g.velocity(&Vec3::new(0.5, 0.0, 0.0)).z,
            0.5,
            epsilon = 1e-12
        );
        assert_eq!(g.velocity(&Vec3::new(3.0, 0.0, 0.0)).z, 0.0);
        assert_eq!(g.velocity(&Vec3::new(-9.0, 0.0, 0.0)).z, 0.0);
    }
}
