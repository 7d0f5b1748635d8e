//! The wake of one surface: vortex rings shed from its trailing edge, one row per time step.
//!
//! Points are stored row-major, `rows x (n_span + 1)`; row 0 sits on the trailing-edge ring vertices (a quarter
//! panel behind the trailing edge), row k+1 was shed one step before row k. Ring k (between point rows k and k+1)
//! has circulation `gamma[k * n_span + j]` [m^2/s] and the orientation of the bound rings. Ring row 0 carries the
//! trailing-edge circulation of the current step (the Kutta condition, solved with the bound rings); older rows
//! keep the circulation they were shed with (Kelvin). Points move as fluid particles (Katz & Plotkin 2001,
//! sec. 13.8): with the undisturbed air velocity (prescribed wake) or with the local velocity (free wake).

use crate::aero::patches::RingLattice;
use crate::math::Vec3;

/// The shed vortex rings of one surface.
#[derive(Debug, Clone)]
pub struct SurfaceWake {
    /// Spanwise ring count (that of the surface).
    pub n_span: usize,
    /// Wake points [m], row-major `rows x (n_span + 1)`.
    pub points: Vec<Vec3>,
    /// Ring circulations [m^2/s], row-major `(rows - 1) x n_span`.
    pub gamma: Vec<f64>,
}

impl SurfaceWake {
    /// A wake with no rings, its one point row on the trailing-edge ring vertices `te`.
    pub fn new(te: &[Vec3]) -> Self {
        Self {
            n_span: te.len() - 1,
            points: te.to_vec(),
            gamma: Vec::new(),
        }
    }
    /// Number of point rows.
    pub fn point_rows(&self) -> usize {
        self.points.len() / (self.n_span + 1)
    }
    /// Number of ring rows.
    pub fn ring_rows(&self) -> usize {
        self.point_rows() - 1
    }
    /// Number of rings.
    pub fn len(&self) -> usize {
        self.gamma.len()
    }
    /// True when no ring has been shed yet.
    pub fn is_empty(&self) -> bool {
        self.gamma.is_empty()
    }
    /// Move every point by `velocity[k] * dt`.
    pub fn convect(&mut self, velocity: &[Vec3], dt: f64) {
        for (p, v) in self.points.iter_mut().zip(velocity) {
            *p += v * dt;
        }
    }
    /// Ring rows after the next [`SurfaceWake::shed`] with at most `max_ring_rows` kept.
    pub fn ring_rows_after_shed(&self, max_ring_rows: usize) -> usize {
        (self.ring_rows() + 1).min(max_ring_rows.max(1))
    }
    /// The rings of this wake that the next [`SurfaceWake::shed`] keeps (it drops the oldest row when the wake is
    /// full), as a lattice: after the shed they are ring rows 1.., unchanged.
    pub fn rings_kept_by_shed(&self, max_ring_rows: usize) -> RingLattice<'_> {
        let rows = self.ring_rows_after_shed(max_ring_rows) - 1;
        RingLattice {
            points: &self.points[..(rows + 1) * (self.n_span + 1)],
            n_span: self.n_span,
            gamma: &self.gamma[..rows * self.n_span],
            first_row: 0,
        }
    }
    /// Shed a new ring row: a new point row `te` becomes row 0, the new rings get circulation 0 until solved.
    /// Rows beyond `max_ring_rows` (the oldest) are dropped.
    pub fn shed(&mut self, te: &[Vec3], max_ring_rows: usize) {
        let w = self.n_span + 1;
        let mut points = Vec::with_capacity(self.points.len() + w);
        points.extend_from_slice(te);
        points.extend_from_slice(&self.points);
        let mut gamma = vec![0.0; self.n_span];
        gamma.extend_from_slice(&self.gamma);
        let rows = self.ring_rows_after_shed(max_ring_rows);
        points.truncate((rows + 1) * w);
        gamma.truncate(rows * self.n_span);
        self.points = points;
        self.gamma = gamma;
    }
    /// Set the circulation of ring row 0 (the Kutta condition).
    pub fn set_first_row(&mut self, gamma_te: &[f64]) {
        self.gamma[..self.n_span].copy_from_slice(gamma_te);
    }
    /// Corner points of ring `(k, j)` in circulation order.
    pub fn ring(&self, k: usize, j: usize) -> [Vec3; 4] {
        let w = self.n_span + 1;
        let p = &self.points;
        [
            p[k * w + j],
            p[k * w + j + 1],
            p[(k + 1) * w + j + 1],
            p[(k + 1) * w + j],
        ]
    }
}
