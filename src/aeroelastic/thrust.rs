//! Thrust: one force per motor at a grid of the structure, along a direction fixed to that grid, so it follows
//! the grid's rotation (a follower force): F = T R_g(q) d0 at x_g + u_g(q) + R_g r (the motor point on a rigid bar
//! of the grid). Its generalized force is [F, x x F, (dx/dq)^T F] (`flight::CouplingPoints`). Frame `b`, N.

use crate::aeroelastic::AeroelasticError;
use crate::flight::CouplingPoints;
use crate::math::Vec3;
use crate::rom::model::ReducedModel;

/// One motor.
#[derive(Debug, Clone)]
pub struct Motor {
    /// Name (for reports).
    pub name: String,
    /// Index of the carrying grid among the ROM's grids.
    pub grid: usize,
    /// Point of application [m], `b`, undeformed (the grid's own position for a motor on the grid).
    pub point_m: Vec3,
    /// Unit thrust direction in the undeformed body frame (default: forward, -x).
    pub direction: Vec3,
}

/// The motors of an aircraft.
#[derive(Debug, Clone)]
pub struct Motors {
    motors: Vec<Motor>,
    points: CouplingPoints,
}

impl Motors {
    /// Attach `motors` to `rom`.
    pub fn new(rom: &ReducedModel, motors: Vec<Motor>) -> Result<Self, AeroelasticError> {
        for m in &motors {
            if !(m.direction.norm() > 0.0) {
                return Err(AeroelasticError::Input(format!(
                    "motor {}: zero thrust direction",
                    m.name
                )));
            }
        }
        let pts: Vec<Vec3> = motors.iter().map(|m| m.point_m).collect();
        let grids: Vec<usize> = motors.iter().map(|m| m.grid).collect();
        let points = CouplingPoints::attach(rom, &pts, &grids).map_err(|source| {
            AeroelasticError::Coupling {
                what: "the motors".into(),
                source,
            }
        })?;
        let motors = motors
            .into_iter()
            .map(|mut m| {
                m.direction = m.direction.normalize();
                m
            })
            .collect();
        Ok(Self { motors, points })
    }

    /// The motors.
    pub fn motors(&self) -> &[Motor] {
        &self.motors
    }

    /// Number of motors.
    pub fn len(&self) -> usize {
        self.motors.len()
    }

    /// True without motors.
    pub fn is_empty(&self) -> bool {
        self.motors.is_empty()
    }

    /// Points of application of the motors [m, `b`] at q (deformed).
    pub fn positions(&self, q: &[f64]) -> Vec<Vec3> {
        if self.motors.is_empty() {
            return Vec::new();
        }
        self.points.state(q, &vec![0.0; q.len()]).position
    }

    /// Motor forces [N, `b`] and their generalized force on w = [V, Omega, qdot] at q for thrust magnitudes
    /// `thrust_n` (one per motor).
    pub fn forces(&self, q: &[f64], thrust_n: &[f64]) -> (Vec<Vec3>, Vec<f64>) {
        let m = q.len();
        if self.motors.is_empty() {
            return (Vec::new(), vec![0.0; 6 + m]);
        }
        let s = self.points.state(q, &vec![0.0; m]);
        let f: Vec<Vec3> = self
            .motors
            .iter()
            .zip(&s.rotation)
            .zip(thrust_n)
            .map(|((mo, rot), t)| rot * mo.direction * *t)
            .collect();
        let g = self.points.generalized_force(&s, &f);
        (f, g)
    }
}
