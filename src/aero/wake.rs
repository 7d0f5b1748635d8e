//! The wake of one surface: vortex rings shed from its trailing edge, one row per time step.
//!
//! Points are stored row-major, `rows x (n_span + 1)`; row 0 sits on the trailing-edge ring vertices (a quarter
//! panel behind the trailing edge), row k+1 was shed one step before row k. Ring k (between point rows k and k+1)
//! has circulation `gamma[k * n_span + j]` [m^2/s] and the orientation of the bound rings. Ring row 0 carries the
//! trailing-edge circulation of the current step (the Kutta condition, solved with the bound rings); older rows
//! keep the circulation they were shed with (Kelvin). Points move as fluid particles (Katz & Plotkin 2001,
//! sec. 13.8): with the undisturbed air velocity (prescribed wake) or with the local velocity (free wake).

use crate::aero::biot_savart::Segments;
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
    /// Shed a new ring row: a new point row `te` becomes row 0, the new rings get circulation 0 until solved.
    /// Rows beyond `max_ring_rows` (the oldest) are dropped.
    pub fn shed(&mut self, te: &[Vec3], max_ring_rows: usize) {
        let w = self.n_span + 1;
        let mut points = Vec::with_capacity(self.points.len() + w);
        points.extend_from_slice(te);
        points.extend_from_slice(&self.points);
        let mut gamma = vec![0.0; self.n_span];
        gamma.extend_from_slice(&self.gamma);
        let rows = (points.len() / w - 1).min(max_ring_rows.max(1));
        points.truncate((rows + 1) * w);
        gamma.truncate(rows * self.n_span);
        self.points = points;
        self.gamma = gamma;
    }
    /// Set the circulation of ring row 0 (the Kutta condition).
    pub fn set_first_row(&mut self, gamma_te: &[f64]) {
        self.gamma[..self.n_span].copy_from_slice(gamma_te);
    }
    /// Append to `segs` the unique segments, with net circulation, of ring rows `first_row..`.
    pub fn push_segments(&self, first_row: usize, segs: &mut Segments) {
        push_ring_lattice(&self.points, self.n_span, &self.gamma, first_row, segs);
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

/// Push the unique segments of a structured ring lattice: points `rows x (n_span + 1)`, ring circulations
/// `(rows - 1) x n_span`, rings before `first_row` treated as zero. Ring (k, j) circulates
/// (k, j) -> (k, j+1) -> (k+1, j+1) -> (k+1, j) -> (k, j); a segment shared by two rings carries the difference.
pub fn push_ring_lattice(
    points: &[Vec3],
    n_span: usize,
    gamma: &[f64],
    first_row: usize,
    segs: &mut Segments,
) {
    let w = n_span + 1;
    let rings = gamma.len() / n_span.max(1);
    if rings <= first_row {
        return;
    }
    let g = |k: usize, j: usize| {
        if k >= first_row && k < rings {
            gamma[k * n_span + j]
        } else {
            0.0
        }
    };
    for r in first_row..=rings {
        for j in 0..n_span {
            let net = g(r, j) - if r > 0 { g(r - 1, j) } else { 0.0 };
            segs.push(&points[r * w + j], &points[r * w + j + 1], net);
        }
    }
    for r in first_row..rings {
        for j in 0..=n_span {
            let left = if j > 0 { g(r, j - 1) } else { 0.0 };
            let right = if j < n_span { g(r, j) } else { 0.0 };
            segs.push(&points[r * w + j], &points[(r + 1) * w + j], left - right);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::biot_savart::{add_induced_velocities, ring_velocity};
    use approx::assert_relative_eq;

    #[test]
    fn lattice_segments_equal_sum_of_rings() {
        let te: Vec<Vec3> = (0..4)
            .map(|j| Vec3::new(0.0, j as f64 * 0.5, 0.0))
            .collect();
        let mut w = SurfaceWake::new(&te);
        for step in 0..5 {
            let v = vec![Vec3::new(0.3, 0.0, 0.02 * step as f64); w.points.len()];
            w.convect(&v, 1.0);
            w.shed(&te, 4);
            let g: Vec<f64> = (0..3).map(|j| 1.0 + j as f64 + step as f64).collect();
            w.set_first_row(&g);
        }
        assert_eq!(w.ring_rows(), 4, "truncated to 4 rows");
        let p = Vec3::new(0.4, 0.6, 0.3);
        let mut segs = Segments::new();
        w.push_segments(1, &mut segs);
        let mut out = vec![Vec3::zeros()];
        add_induced_velocities(&[p], &[&segs], 0.0, &mut out);
        let mut want = Vec3::zeros();
        for k in 1..w.ring_rows() {
            for j in 0..3 {
                want += ring_velocity(&p, &w.ring(k, j), w.gamma[k * 3 + j], 0.0);
            }
        }
        assert_relative_eq!(out[0], want, epsilon = 1e-13);
    }
}
