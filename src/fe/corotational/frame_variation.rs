//! Variations of the corotated frame of a beam element (Battini & Pacoste 2002, with the
//! frame built from the chord and the mean nodal y-axis).
//!
//! Frame `Rr = [r1 r2 r3]`: `r1` along the chord of length `l`, `r3 = r1 × q / |r1 × q|`,
//! `q = (q_A + q_B) / 2` with `q_i = R_i R0 e_y`. All quantities here are components in `Rr`
//! ("local components"). A variation of the grid variables `dp = [du_A, dw_A, du_B, dw_B]` (basic,
//! spatial spins) enters through its local components `E^T dp`, `E = diag(Rr, Rr, Rr, Rr)`.
//! The frame's own local spin is `omega = G^T E^T dp`, with, for `eta = q1 / q2`,
//! `eta_ij = q_ij / q2`:
//! `omega_1 = eta (du_A3 - du_B3) / l + sum_i (eta_i2 dw_i1 - eta_i1 dw_i2) / 2`,
//! `omega_2 = (du_A3 - du_B3) / l`, `omega_3 = (du_B2 - du_A2) / l`.
//! A component of a rotating vector varies as `d(r_j . q_i) = (dw_i - omega) . (q_i × e_j)`.

use crate::fe::Mat12;
use crate::math::{Mat3, Vec3};
use nalgebra::{RowSVector, SMatrix};

type Row12 = RowSVector<f64, 12>;

/// Quantities of the corotated frame in its own components: `q_i` (the nodal y-axes), `q`
/// (their mean), the chord length; and the variations that the tangent needs. The local
/// components of a grid variation `dp` are `E^T dp` (12).
pub(crate) struct FrameVariation {
    l: f64,
    q: Vec3,
    qn: [Vec3; 2],
}

impl FrameVariation {
    pub(crate) fn new(l: f64, rr: &Mat3, qn: &[Vec3; 2]) -> Self {
        let qn = [rr.transpose() * qn[0], rr.transpose() * qn[1]];
        FrameVariation {
            l,
            q: (qn[0] + qn[1]) * 0.5,
            qn,
        }
    }

    /// `G^T` (3x12): local spin of the corotated frame `omega = G^T E^T dp`.
    pub(crate) fn g_transpose(&self) -> SMatrix<f64, 3, 12> {
        let (l, q2) = (self.l, self.q.y);
        let eta = self.q.x / q2;
        let mut gt = SMatrix::<f64, 3, 12>::zeros();
        gt[(0, 2)] = eta / l;
        gt[(0, 8)] = -eta / l;
        for (i, qi) in self.qn.iter().enumerate() {
            gt[(0, 3 + 6 * i)] = 0.5 * qi.y / q2;
            gt[(0, 4 + 6 * i)] = -0.5 * qi.x / q2;
        }
        gt[(1, 2)] = 1.0 / l;
        gt[(1, 8)] = -1.0 / l;
        gt[(2, 1)] = -1.0 / l;
        gt[(2, 7)] = 1.0 / l;
        gt
    }

    /// Gradient (local components) of the component `j` of the local nodal y-axis of grid
    /// `node`: `d(r_j . q_i) = (w_i - omega) . (q_i × e_j)`.
    fn grad_component(&self, gt: &SMatrix<f64, 3, 12>, node: usize, j: usize) -> Row12 {
        let a = self.qn[node].cross(&Vec3::ith(j, 1.0));
        let mut row = -(a.transpose() * gt);
        for c in 0..3 {
            row[3 + 6 * node + c] += a[c];
        }
        row
    }

    /// The 12x12 matrix `M` with `d(G m) = M E^T dp` at fixed `m` (local components).
    pub(crate) fn g_times_m_variation(&self, m: &Vec3) -> Mat12 {
        let gt = self.g_transpose();
        let (l, q2) = (self.l, self.q.y);
        let eta = self.q.x / q2;
        let mut grad_l = Row12::zeros();
        grad_l[0] = -1.0;
        grad_l[6] = 1.0;
        let grad_inv_l = grad_l * (-1.0 / (l * l));
        let mean = |j| (self.grad_component(&gt, 0, j) + self.grad_component(&gt, 1, j)) * 0.5;
        let grad_q2 = mean(1);
        let grad_eta = (mean(0) - grad_q2 * eta) / q2;
        let grad_eta_over_l = grad_eta / l + grad_inv_l * eta;
        let mut out = Mat12::zeros();
        let mut add = |row: usize, grad: Row12, coef: f64| {
            let mut r = out.row_mut(row);
            r += grad * coef;
        };
        add(2, grad_eta_over_l, m.x);
        add(8, grad_eta_over_l, -m.x);
        for i in 0..2 {
            let grad_eta_i =
                |j: usize| (self.grad_component(&gt, i, j) - grad_q2 * (self.qn[i][j] / q2)) / q2;
            add(3 + 6 * i, grad_eta_i(1), 0.5 * m.x);
            add(4 + 6 * i, grad_eta_i(0), -0.5 * m.x);
        }
        add(2, grad_inv_l, m.y);
        add(8, grad_inv_l, -m.y);
        add(1, grad_inv_l, -m.z);
        add(7, grad_inv_l, m.z);
        out
    }
}
