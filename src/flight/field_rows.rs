//! Selected rows of the reduced-order model's displacement field u(q) = Phi q + Phi_a q^a, evaluated with their
//! Jacobian du/dq and its rate along qdot: the one evaluation the inertia of the mass points and the
//! aerodynamic coupling points both use. Rows as in [`ReducedModel`] (grid translations [m] and rotation vectors
//! [rad], mass-point translations; basic frame `b`).

use crate::math::simd::{Kernel, dispatch, madd};
use crate::rom::model::ReducedModel;
use crate::rom::monomials::{MonomialDerivatives, Monomials};
use faer::Mat;

/// A subset of the field rows, in the caller's order.
#[derive(Debug, Clone)]
pub struct FieldRows {
    m: usize,
    rows: usize,
    /// Linear mode shapes of the rows (rows x m).
    phi: Mat<f64>,
    /// Higher-order mode components of the rows in blocks of [`LANES`] rows: block b holds, for every monomial a,
    /// the block's `LANES` entries at `(b * monomials + a) * LANES` (rows past the end are zero). The evaluation
    /// streams through it once, in order.
    phi_higher: Vec<f64>,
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

/// Rows per block: one 256-bit vector of f64.
const LANES: usize = 4;
/// Right-hand-side columns per pass: value, 12 partials and the rate fit in 14 vector accumulators (of the 16
/// registers of AVX2); more modes take more passes.
const WIDTH: usize = 14;
/// Row blocks per parallel task (fewer rows run on the calling thread).
const BLOCKS_PER_TASK: usize = 16;

/// Adds `sum_a x_a rhs[a][c]` to `acc[c]` over one block: `phi` the block's `monomials x LANES` entries, `rhs`
/// row-major `monomials x WIDTH`.
struct BlockProduct<'a> {
    phi: &'a [f64],
    rhs: &'a [f64],
    acc: &'a mut [[f64; LANES]; WIDTH],
}

impl Kernel for BlockProduct<'_> {
    type Output = ();
    #[inline(always)]
    fn run<const FMA: bool>(self) {
        let Self { phi, rhs, acc } = self;
        let mut sum = *acc;
        for (x, r) in phi.chunks_exact(LANES).zip(rhs.chunks_exact(WIDTH)) {
            let x: &[f64; LANES] = x.try_into().expect("a block row");
            let r: &[f64; WIDTH] = r.try_into().expect("a right-hand-side row");
            for c in 0..WIDTH {
                for l in 0..LANES {
                    sum[c][l] = madd::<FMA>(x[l], r[c], sum[c][l]);
                }
            }
        }
        *acc = sum;
    }
}

impl FieldRows {
    /// The field rows `rows` of `rom` (each below `rom.rows()`).
    pub fn new(rom: &ReducedModel, rows: &[usize]) -> Self {
        let (nr, nh) = (rows.len(), rom.field_monomials.len());
        let blocks = nr.div_ceil(LANES);
        let mut phi_higher = vec![0.0; blocks * nh * LANES];
        for (i, &r) in rows.iter().enumerate() {
            let (b, l) = (i / LANES, i % LANES);
            for (a, v) in rom.phi_higher.row(r).iter().enumerate() {
                phi_higher[(b * nh + a) * LANES + l] = *v;
            }
        }
        FieldRows {
            m: rom.m(),
            rows: nr,
            phi: Mat::from_fn(nr, rom.m(), |i, j| rom.phi.at(rows[i], j)),
            phi_higher,
            monomials: rom.field_monomials.clone(),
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

    /// Values, Jacobian and Jacobian rate at (q, qdot): one pass over the higher-order components with the
    /// monomials' values, partials and second derivatives along qdot as the right-hand side (14 columns for 12
    /// modes), the row blocks in parallel when there are many.
    pub fn evaluate(&self, q: &[f64], qdot: &[f64]) -> FieldValues {
        use rayon::prelude::*;
        let (m, nr, nh) = (self.m, self.rows, self.monomials.len());
        let mut d = MonomialDerivatives::default();
        self.monomials.derivatives_along(q, qdot, &mut d);
        // columns: [u | du/dq | qdot^T d2u/dq2 qdot], in passes of WIDTH
        let cols = m + 2;
        let passes = cols.div_ceil(WIDTH);
        let mut rhs = vec![0.0; passes * nh * WIDTH];
        let mut put = |a: usize, c: usize, v: f64| {
            rhs[((c / WIDTH) * nh + a) * WIDTH + c % WIDTH] += v;
        };
        for a in 0..nh {
            put(a, 0, d.value[a]);
            put(a, m + 1, d.second[a]);
            for &(p, x) in &d.partials[a][..d.degree[a] as usize] {
                put(a, 1 + p as usize, x);
            }
        }
        let blocks = nr.div_ceil(LANES);
        let mut out = vec![0.0; blocks * LANES * passes * WIDTH];
        let block_len = nh * LANES;
        let run = |b: usize, o: &mut [f64]| {
            let phi = &self.phi_higher[b * block_len..(b + 1) * block_len];
            for k in 0..passes {
                let mut acc = [[0.0; LANES]; WIDTH];
                dispatch(BlockProduct {
                    phi,
                    rhs: &rhs[k * nh * WIDTH..(k + 1) * nh * WIDTH],
                    acc: &mut acc,
                });
                for (c, col) in acc.iter().enumerate() {
                    o[(k * WIDTH + c) * LANES..(k * WIDTH + c + 1) * LANES].copy_from_slice(col);
                }
            }
        };
        let per_block = LANES * passes * WIDTH;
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
