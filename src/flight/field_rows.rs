//! Selected rows of the reduced-order model's displacement field u(q) = Phi q + Phi_a q^a, evaluated with their
//! Jacobian du/dq and its rate along qdot: the one evaluation the inertia of the mass points and the
//! aerodynamic coupling points both use. Rows as in [`ReducedModel`] (grid translations [m] and rotation vectors
//! [rad], mass-point translations; basic frame `b`).

use crate::math::simd::{Kernel, dispatch, madd};
use crate::rom::model::{Matrix, ReducedModel};
use crate::rom::monomials::{MAX_DEGREE, MonomialDerivatives, Monomials};
use faer::Mat;

/// A subset of the field rows, in the caller's order.
#[derive(Debug, Clone)]
pub struct FieldRows {
    m: usize,
    rows: usize,
    /// Linear mode shapes of the rows (rows x m).
    phi: Mat<f64>,
    /// Higher-order mode components of the rows in blocks of [`LANES`] rows: block b holds, for every monomial a,
    /// the block's `LANES` entries at `(b * monomials + a) * LANES` (rows past the end are zero).
    phi_higher: Vec<f64>,
    monomials: Monomials,
    /// The monomials that depend on each modal coordinate, by chunk of [`CHUNK`] monomials: those of q_p in
    /// chunk c are `pair_monomial[pair_start[c * m + p]..pair_start[c * m + p + 1]]` (ascending), so column p of
    /// the Jacobian sums only over them (a monomial has at most `MAX_DEGREE` distinct factors of the m).
    pair_start: Vec<usize>,
    pair_monomial: Vec<u32>,
    /// For monomial a and factor position i, the pair (a, `terms[a][i]`) that the partial of that position adds to.
    pair_of: Vec<[u32; MAX_DEGREE]>,
}

/// The rows evaluated at one (q, qdot): `value[r]`, `jacobian[(r, p)] = du_r/dq_p`, and
/// `jacobian_rate[r] = sum_p (d/dt du_r/dq_p) qdot_p = sum_pj d2u_r/dq_p dq_j qdot_p qdot_j`.
#[derive(Debug, Clone)]
pub struct FieldValues {
    pub value: Vec<f64>,
    pub jacobian: Mat<f64>,
    pub jacobian_rate: Vec<f64>,
}

/// Rows per block: one 256-bit vector of f64.
const LANES: usize = 4;
/// Row blocks per parallel task (fewer rows run on the calling thread).
const BLOCKS_PER_TASK: usize = 16;

/// Monomials per chunk: a block's components of one chunk (8 KB) stay in the L1 cache while the value, the rate
/// and every partial sum over them.
const CHUNK: usize = 256;

/// One block of `LANES` rows: into `out` (`(m + 2) x LANES`, column-major by column) the higher-order parts of
/// the value (column 0), of the m partials (columns 1..=m, each summed over the pairs of its coordinate only)
/// and of the rate along qdot (column m + 1), chunk by chunk of monomials.
struct BlockColumns<'a> {
    m: usize,
    /// The block's `monomials x LANES` entries.
    phi: &'a [f64],
    /// Value and rate of every monomial, interleaved (`2 * monomials`, padded with zeros to a multiple of 4).
    dense: &'a [f64],
    /// See [`FieldRows::pair_start`].
    pair_start: &'a [usize],
    pair_monomial: &'a [u32],
    /// Partial of each pair's monomial by the pair's coordinate.
    pair_partial: &'a [f64],
    out: &'a mut [f64],
}

impl Kernel for BlockColumns<'_> {
    type Output = ();
    #[inline(always)]
    fn run<const FMA: bool>(self) {
        let Self {
            m,
            phi,
            dense,
            pair_start,
            pair_monomial,
            pair_partial,
            out,
        } = self;
        let lanes = |a: usize| -> &[f64; LANES] {
            phi[a * LANES..(a + 1) * LANES]
                .try_into()
                .expect("a block row")
        };
        let nh = phi.len() / LANES;
        out.fill(0.0);
        // value and rate over every monomial, two at a time (four chains)
        let mut sum = [[0.0; LANES]; 4];
        for (c, a0) in (0..nh).step_by(CHUNK).enumerate() {
            let a1 = (a0 + CHUNK).min(nh);
            let even = a0 + (a1 - a0) / 2 * 2;
            for (x, r) in phi[a0 * LANES..even * LANES]
                .chunks_exact(2 * LANES)
                .zip(dense[2 * a0..2 * even].chunks_exact(4))
            {
                let x: &[f64; 2 * LANES] = x.try_into().expect("two block rows");
                let r: &[f64; 4] = r.try_into().expect("two monomials' columns");
                for c in 0..4 {
                    for l in 0..LANES {
                        sum[c][l] = madd::<FMA>(x[(c / 2) * LANES + l], r[c], sum[c][l]);
                    }
                }
            }
            if even < a1 {
                let x = lanes(even);
                for c in 0..2 {
                    for l in 0..LANES {
                        sum[c][l] = madd::<FMA>(x[l], dense[2 * even + c], sum[c][l]);
                    }
                }
            }
            // the partials over the chunk's monomials, coordinate by coordinate (four chains)
            for p in 0..m {
                let (k0, k1) = (pair_start[c * m + p], pair_start[c * m + p + 1]);
                let mut acc = [[0.0; LANES]; 4];
                let mut k = k0;
                while k + 4 <= k1 {
                    for h in 0..4 {
                        let x = lanes(pair_monomial[k + h] as usize);
                        let d = pair_partial[k + h];
                        for l in 0..LANES {
                            acc[h][l] = madd::<FMA>(x[l], d, acc[h][l]);
                        }
                    }
                    k += 4;
                }
                while k < k1 {
                    let x = lanes(pair_monomial[k] as usize);
                    let d = pair_partial[k];
                    for l in 0..LANES {
                        acc[0][l] = madd::<FMA>(x[l], d, acc[0][l]);
                    }
                    k += 1;
                }
                for l in 0..LANES {
                    out[(1 + p) * LANES + l] += (acc[0][l] + acc[1][l]) + (acc[2][l] + acc[3][l]);
                }
            }
        }
        for l in 0..LANES {
            out[l] = sum[0][l] + sum[2][l];
            out[(m + 1) * LANES + l] = sum[1][l] + sum[3][l];
        }
    }
}

impl FieldRows {
    /// The field rows `rows` of `rom` (each below `rom.rows()`).
    pub fn new(rom: &ReducedModel, rows: &[usize]) -> Self {
        Self::from_components(&rom.phi, &rom.phi_higher, &rom.field_monomials, rows)
    }

    /// The rows `rows` of a field with linear components `phi` (field rows x m) and higher-order components
    /// `phi_higher` (field rows x monomials of `monomials`).
    pub fn from_components(
        phi: &Matrix,
        phi_higher: &Matrix,
        monomials: &Monomials,
        rows: &[usize],
    ) -> Self {
        let (nr, nh, m) = (rows.len(), monomials.len(), monomials.m);
        let blocks = nr.div_ceil(LANES);
        let mut blocked = vec![0.0; blocks * nh * LANES];
        for (i, &r) in rows.iter().enumerate() {
            let (b, l) = (i / LANES, i % LANES);
            for (a, v) in phi_higher.row(r).iter().enumerate() {
                blocked[(b * nh + a) * LANES + l] = *v;
            }
        }
        // the (monomial, coordinate) pairs with a nonzero partial, by chunk of monomials, then by coordinate
        let terms = &monomials.terms;
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); nh.div_ceil(CHUNK) * m];
        for (a, t) in terms.iter().enumerate() {
            for (i, &p) in t.iter().enumerate() {
                if !t[..i].contains(&p) {
                    lists[(a / CHUNK) * m + p as usize].push(a as u32);
                }
            }
        }
        let mut pair_start = vec![0];
        for list in &lists {
            pair_start.push(pair_start.last().copied().unwrap_or(0) + list.len());
        }
        let pair_of = terms
            .iter()
            .enumerate()
            .map(|(a, t)| {
                let mut slots = [0u32; MAX_DEGREE];
                for (slot, &p) in slots.iter_mut().zip(t) {
                    let list = (a / CHUNK) * m + p as usize;
                    let at = lists[list]
                        .binary_search(&(a as u32))
                        .expect("every factor of a monomial has its pair");
                    *slot = (pair_start[list] + at) as u32;
                }
                slots
            })
            .collect();
        FieldRows {
            m,
            rows: nr,
            phi: Mat::from_fn(nr, m, |i, j| phi.at(rows[i], j)),
            phi_higher: blocked,
            monomials: monomials.clone(),
            pair_start,
            pair_monomial: lists.concat(),
            pair_of,
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows
    }

    /// True when no row is selected.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Values, Jacobian and Jacobian rate at (q, qdot): one pass over each row block's higher-order components for
    /// the value and the rate, and for each partial a pass over the monomials that depend on its coordinate (a
    /// third of them or fewer), the row blocks in parallel when there are many.
    pub fn evaluate(&self, q: &[f64], qdot: &[f64]) -> FieldValues {
        use rayon::prelude::*;
        let (m, nr, nh) = (self.m, self.rows, self.monomials.len());
        let mut d = MonomialDerivatives::default();
        self.monomials.derivatives_along(q, qdot, &mut d);
        let mut pair_partial = vec![0.0; self.pair_monomial.len()];
        for a in 0..nh {
            for (slot, &(_, x)) in self.pair_of[a]
                .iter()
                .zip(&d.partials[a])
                .take(d.degree[a] as usize)
            {
                pair_partial[*slot as usize] += x;
            }
        }
        let mut dense = vec![0.0; 2 * nh.next_multiple_of(2)];
        for (a, vr) in dense.chunks_exact_mut(2).take(nh).enumerate() {
            vr[0] = d.value[a];
            vr[1] = d.second[a];
        }
        let cols = m + 2;
        let blocks = nr.div_ceil(LANES);
        let per_block = LANES * cols;
        let mut out = vec![0.0; blocks * per_block];
        let block_len = nh * LANES;
        let run = |b: usize, o: &mut [f64]| {
            dispatch(BlockColumns {
                m,
                phi: &self.phi_higher[b * block_len..(b + 1) * block_len],
                dense: &dense,
                pair_start: &self.pair_start,
                pair_monomial: &self.pair_monomial,
                pair_partial: &pair_partial,
                out: o,
            });
        };
        if blocks > BLOCKS_PER_TASK {
            out.par_chunks_mut(per_block * BLOCKS_PER_TASK)
                .enumerate()
                .for_each(|(t, chunk)| {
                    for (i, o) in chunk.chunks_mut(per_block).enumerate() {
                        run(t * BLOCKS_PER_TASK + i, o);
                    }
                });
        } else {
            for (b, o) in out.chunks_mut(per_block).enumerate() {
                run(b, o);
            }
        }
        let at = |r: usize, c: usize| out[(r / LANES) * per_block + c * LANES + r % LANES];
        let value = (0..nr)
            .map(|r| at(r, 0) + (0..m).map(|j| self.phi[(r, j)] * q[j]).sum::<f64>())
            .collect();
        let jacobian = Mat::from_fn(nr, m, |r, j| self.phi[(r, j)] + at(r, 1 + j));
        let jacobian_rate = (0..nr).map(|r| at(r, m + 1)).collect();
        FieldValues {
            value,
            jacobian,
            jacobian_rate,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Twelve coordinates and the quartic monomials of the fits (1,312, several chunks): the rows' value,
    /// Jacobian and rate equal the dense sums over every monomial, phi q + Phi_h m(q), phi + Phi_h dm/dq and
    /// Phi_h (d2m/dq2 [qdot, qdot]), to rounding (1e-13 of each quantity's largest entry; the summation order
    /// differs), for rows in a different order than the field's and a row count that is not a whole block.
    #[test]
    fn rows_equal_the_dense_sums_over_every_monomial() {
        let m = 12;
        let monomials = Monomials::new(m, 2..=4, 3);
        let nh = monomials.len();
        assert!(nh > 3 * CHUNK, "several chunks ({nh} monomials)");
        let field_rows = 23;
        let wave = |r: usize, c: usize, k: f64| (k * (r as f64 + 1.0) + 0.37 * c as f64).sin();
        let mut phi = Matrix::zeros(field_rows, m);
        let mut phi_higher = Matrix::zeros(field_rows, nh);
        for r in 0..field_rows {
            for c in 0..m {
                phi.set(r, c, wave(r, c, 0.9));
            }
            for a in 0..nh {
                phi_higher.set(r, a, wave(r, a, 1.3) / (1.0 + monomials.degree(a) as f64));
            }
        }
        let rows: Vec<usize> = (0..field_rows).rev().step_by(2).chain([4, 4]).collect();
        let fr = FieldRows::from_components(&phi, &phi_higher, &monomials, &rows);
        let q: Vec<f64> = (0..m).map(|p| 0.5 * (1.0 - 0.13 * p as f64)).collect();
        let qd: Vec<f64> = (0..m).map(|p| 0.8 * (0.4 - 0.09 * p as f64)).collect();
        let f = fr.evaluate(&q, &qd);
        let (x, dx, hx) = (
            monomials.values(&q),
            monomials.jacobian(&q),
            monomials.directional_hessian(&q, &qd),
        );
        let (mut value, mut jac, mut rate) = (
            vec![0.0; rows.len()],
            vec![0.0; rows.len() * m],
            vec![0.0; rows.len()],
        );
        for (i, &r) in rows.iter().enumerate() {
            for p in 0..m {
                value[i] += phi.at(r, p) * q[p];
                jac[i * m + p] = phi.at(r, p);
            }
            for a in 0..nh {
                let c = phi_higher.at(r, a);
                value[i] += c * x[a];
                for p in 0..m {
                    jac[i * m + p] += c * dx[a * m + p];
                    rate[i] += c * hx[a * m + p] * qd[p];
                }
            }
        }
        let largest = |v: &[f64]| v.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let (vmax, jmax, rmax) = (largest(&value), largest(&jac), largest(&rate));
        assert!(rmax > 0.0 && jmax > 0.0);
        for i in 0..rows.len() {
            assert!((f.value[i] - value[i]).abs() <= 1e-13 * vmax, "value {i}");
            assert!(
                (f.jacobian_rate[i] - rate[i]).abs() <= 1e-13 * rmax,
                "rate {i}"
            );
            for p in 0..m {
                assert!(
                    (f.jacobian[(i, p)] - jac[i * m + p]).abs() <= 1e-13 * jmax,
                    "jacobian {i} {p}"
                );
            }
        }
    }
}
