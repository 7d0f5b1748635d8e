//! Selected rows of the reduced-order model's displacement field u(q) = Phi q + Phi_a q^a, evaluated with their
//! Jacobian du/dq and its rate along qdot: the one evaluation the inertia of the mass points and the
//! aerodynamic coupling points both use. Rows as in [`ReducedModel`] (grid translations [m] and rotation vectors
//! [rad], mass-point translations; basic frame `b`).

use crate::rom::model::ReducedModel;
use crate::rom::monomials::Monomials;
use faer::Mat;

/// A subset of the field rows, in the caller's order.
#[derive(Debug, Clone)]
pub struct FieldRows {
    m: usize,
    /// Linear mode shapes of the rows (rows x m).
    phi: Mat<f64>,
    /// Higher-order mode components of the rows (rows x monomials).
    phi_higher: Mat<f64>,
    monomials: Monomials,
}

/// The rows evaluated at one (q, qdot): `value[r]`, `jacobian[(r, p)] = du_r/dq_p`, and
/// `jacobian_rate[r] = sum_p (d/dt du_r/dq_p) qdot_p = sum_pj d2u_r/dq_p dq_j qdot_p qdot_j`.
#[derive(Debug, Clone)]
pub struct FieldValues {
    pub value: Vec<f64>,
    pub jacobian: Mat<f64>,
    pub jacobian_rate: Vec<f64>,
}

impl FieldRows {
    /// The field rows `rows` of `rom` (each below `rom.rows()`).
    pub fn new(rom: &ReducedModel, rows: &[usize]) -> Self {
        FieldRows {
            m: rom.m(),
            phi: Mat::from_fn(rows.len(), rom.m(), |i, j| rom.phi.at(rows[i], j)),
            phi_higher: Mat::from_fn(rows.len(), rom.field_monomials.len(), |i, j| {
                rom.phi_higher.at(rows[i], j)
            }),
            monomials: rom.field_monomials.clone(),
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.phi.nrows()
    }

    /// True when no row is selected.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Values, Jacobian and Jacobian rate at (q, qdot).
    pub fn evaluate(&self, q: &[f64], qdot: &[f64]) -> FieldValues {
        let (m, nr, nh) = (self.m, self.len(), self.monomials.len());
        let mono = self.monomials.values(q);
        let jac = self.monomials.jacobian(q);
        let rate = self.monomials.directional_hessian(q, qdot);
        // [u | du/dq | d2u/dq dq . qdot] in one product
        let rhs = Mat::from_fn(nh, 1 + 2 * m, |a, c| match c {
            0 => mono[a],
            c if c <= m => jac[a * m + c - 1],
            c => rate[a * m + c - 1 - m],
        });
        let out = &self.phi_higher * &rhs;
        let mut value = vec![0.0; nr];
        let mut jacobian = Mat::<f64>::zeros(nr, m);
        let mut jacobian_rate = vec![0.0; nr];
        for r in 0..nr {
            value[r] = out[(r, 0)] + (0..m).map(|j| self.phi[(r, j)] * q[j]).sum::<f64>();
            for j in 0..m {
                jacobian[(r, j)] = self.phi[(r, j)] + out[(r, 1 + j)];
            }
            jacobian_rate[r] = (0..m).map(|j| out[(r, 1 + m + j)] * qdot[j]).sum();
        }
        FieldValues {
            value,
            jacobian,
            jacobian_rate,
        }
    }
}
