//! Monomials of the modal coordinates: the unique products `q_i q_j (q_k (q_l))` with
//! `i <= j <= k <= l`, of degree 2 to 4, whose number of distinct indices is at most
//! `max_distinct` (3 by default: the load cases excite single modes, pairs and triples, so
//! products of four different modes are not identifiable from them).
//!
//! Evaluation gives the values, and contractions with a weight vector give gradients and
//! Hessians without storing per-monomial derivative tables.

use serde::{Deserialize, Serialize};

/// An ordered list of monomials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Monomials {
    /// Number of modal coordinates.
    pub m: usize,
    /// Index tuples (sorted ascending), e.g. `[0, 0, 2]` for `q0^2 q2`.
    pub terms: Vec<Vec<u16>>,
}

impl Monomials {
    /// All monomials of the given degrees with at most `max_distinct` distinct indices, in
    /// degree order then lexicographic order.
    pub fn new(m: usize, degrees: std::ops::RangeInclusive<usize>, max_distinct: usize) -> Self {
        fn build(
            m: usize,
            d: usize,
            start: usize,
            cur: &mut Vec<u16>,
            max_distinct: usize,
            out: &mut Vec<Vec<u16>>,
        ) {
            if cur.len() == d {
                let distinct = 1 + cur.windows(2).filter(|w| w[0] != w[1]).count();
                if d == 0 || distinct <= max_distinct {
                    out.push(cur.clone());
                }
                return;
            }
            for i in start..m {
                cur.push(i as u16);
                build(m, d, i, cur, max_distinct, out);
                cur.pop();
            }
        }
        let mut terms = Vec::new();
        for d in degrees {
            build(
                m,
                d,
                0,
                &mut Vec::with_capacity(d),
                max_distinct,
                &mut terms,
            );
        }
        Monomials { m, terms }
    }

    pub fn len(&self) -> usize {
        self.terms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Values of every monomial at `q`.
    pub fn values(&self, q: &[f64]) -> Vec<f64> {
        self.terms
            .iter()
            .map(|t| t.iter().map(|&i| q[i as usize]).product())
            .collect()
    }

    /// `sum_a w[a] * d(q^a)/dq_p` for every p.
    pub fn weighted_gradient(&self, q: &[f64], w: &[f64]) -> Vec<f64> {
        let mut g = vec![0.0; self.m];
        for (t, &wa) in self.terms.iter().zip(w) {
            if wa == 0.0 {
                continue;
            }
            for j in 0..t.len() {
                let mut prod = wa;
                for (k, &i) in t.iter().enumerate() {
                    if k != j {
                        prod *= q[i as usize];
                    }
                }
                g[t[j] as usize] += prod;
            }
        }
        g
    }

    /// `sum_a w[a] * d2(q^a)/dq_p dq_r` as a row-major m x m matrix.
    pub fn weighted_hessian(&self, q: &[f64], w: &[f64]) -> Vec<f64> {
        let m = self.m;
        let mut h = vec![0.0; m * m];
        for (t, &wa) in self.terms.iter().zip(w) {
            if wa == 0.0 {
                continue;
            }
            for j in 0..t.len() {
                for l in 0..t.len() {
                    if l == j {
                        continue;
                    }
                    let mut prod = wa;
                    for (k, &i) in t.iter().enumerate() {
                        if k != j && k != l {
                            prod *= q[i as usize];
                        }
                    }
                    h[t[j] as usize * m + t[l] as usize] += prod;
                }
            }
        }
        h
    }

    /// Jacobian of all monomials: row-major `len x m`, `d(q^a)/dq_p`.
    pub fn jacobian(&self, q: &[f64]) -> Vec<f64> {
        let m = self.m;
        let mut jac = vec![0.0; self.len() * m];
        for (a, t) in self.terms.iter().enumerate() {
            for j in 0..t.len() {
                let mut prod = 1.0;
                for (k, &i) in t.iter().enumerate() {
                    if k != j {
                        prod *= q[i as usize];
                    }
                }
                jac[a * m + t[j] as usize] += prod;
            }
        }
        jac
    }

    /// Degree of monomial `a`.
    pub fn degree(&self, a: usize) -> usize {
        self.terms[a].len()
    }

    /// `prod_k scale[i_k]` for each monomial: coefficients fitted in scaled coordinates
    /// `q / scale` are divided by this to give coefficients in `q`.
    pub fn scale_factors(&self, scale: &[f64]) -> Vec<f64> {
        self.terms
            .iter()
            .map(|t| t.iter().map(|&i| scale[i as usize]).product())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts() {
        let full = Monomials::new(4, 2..=4, 4);
        // C(m+d-1, d): 10 + 20 + 35
        assert_eq!(full.len(), 65);
        let three = Monomials::new(4, 2..=4, 3);
        assert_eq!(three.len(), 65 - 1); // only q0 q1 q2 q3 has four distinct indices
        let m10 = Monomials::new(10, 2..=4, 3);
        assert_eq!(m10.len(), 55 + 220 + (715 - 210));
        assert_eq!(Monomials::new(1, 2..=4, 3).len(), 3);
        assert_eq!(
            Monomials::new(3, 1..=1, 3).terms,
            vec![vec![0], vec![1], vec![2]]
        );
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let mono = Monomials::new(3, 2..=4, 3);
        let q = [0.3, -0.7, 1.1];
        let w: Vec<f64> = (0..mono.len())
            .map(|a| ((a * 37) % 11) as f64 - 5.0)
            .collect();
        let f = |q: &[f64]| -> f64 { mono.values(q).iter().zip(&w).map(|(v, w)| v * w).sum() };
        let g = mono.weighted_gradient(&q, &w);
        let h = mono.weighted_hessian(&q, &w);
        let jac = mono.jacobian(&q);
        let eps = 1e-6;
        for p in 0..3 {
            let mut qp = q;
            let mut qm = q;
            qp[p] += eps;
            qm[p] -= eps;
            let fd = (f(&qp) - f(&qm)) / (2.0 * eps);
            assert!(
                (fd - g[p]).abs() < 1e-6 * (1.0 + fd.abs()),
                "grad {p}: {fd} vs {}",
                g[p]
            );
            let gp = mono.weighted_gradient(&qp, &w);
            let gm = mono.weighted_gradient(&qm, &w);
            for r in 0..3 {
                let fd2 = (gp[r] - gm[r]) / (2.0 * eps);
                assert!((fd2 - h[r * 3 + p]).abs() < 1e-5 * (1.0 + fd2.abs()));
            }
            let gj: f64 = (0..mono.len()).map(|a| w[a] * jac[a * 3 + p]).sum();
            assert!((gj - g[p]).abs() < 1e-12 * (1.0 + g[p].abs()));
        }
    }
}
