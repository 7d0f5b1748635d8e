//! Normal modes: the lowest N solutions of `K phi = omega^2 M phi` over the free DOFs,
//! mass-normalized (`phi^T M phi = I`), by shift-invert Lanczos (faer's restarted Krylov-Schur
//! eigensolver on `C = L^-1 P M P^T L^-T` with `K - sigma M = P^T L L^T P`, a simplicial sparse
//! Cholesky). The largest eigenvalues `mu` of `C` are `1 / (lambda - sigma)`. Clamped models use
//! `sigma = 0`; when `K` is singular (a free or partly free model) a negative shift is used, so
//! rigid-body modes come out as modes with frequencies near zero.

use super::assembly::SparseMatrix;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::matrix_free::LinOp;
use faer::matrix_free::eigen::{
    PartialEigenParams, partial_self_adjoint_eigen, partial_self_adjoint_eigen_scratch,
};
use faer::prelude::*;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, SymbolicCholeskyRaw, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_lower_triangular_transpose_in_place,
};
use faer::sparse::{SparseColMat, SparseColMatRef, Triplet};
use faer::{Accum, Conj, Mat, Par, Side};

/// Smallest Krylov basis faer's partial eigensolver uses (twice its minimum dimension 32).
const KRYLOV_MIN_BASIS: usize = 64;

/// Errors of the eigenvalue solution.
#[derive(Debug, thiserror::Error)]
pub enum ModesError {
    #[error("asked for {asked} modes but the model has only {ndof} free DOFs")]
    TooManyModes { asked: usize, ndof: usize },
    #[error(
        "K - sigma M is not positive definite (sigma = {sigma:e}): is the mass matrix zero on a mechanism?"
    )]
    NotPositiveDefinite { sigma: f64 },
    #[error("the eigensolver converged {converged} of {asked} modes")]
    NotConverged { converged: usize, asked: usize },
}

/// Mass-normalized modes over the free DOFs.
#[derive(Debug, Clone)]
pub struct Modes {
    /// Eigenvalues omega^2 (rad^2/s^2), ascending.
    pub eigenvalues: Vec<f64>,
    /// Columns: mode shapes over the free DOFs, `phi^T M phi = I`.
    pub shapes: Mat<f64>,
    /// Shift used (rad^2/s^2).
    pub shift: f64,
}

impl Modes {
    /// Natural frequencies in Hz (negative round-off eigenvalues give 0).
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.eigenvalues
            .iter()
            .map(|l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
            .collect()
    }
}

#[derive(Debug)]
struct ShiftInvert<'a> {
    l: SparseColMatRef<'a, usize, f64>,
    fwd: &'a [usize],
    inv: &'a [usize],
    m: SparseColMatRef<'a, usize, f64>,
}

impl LinOp<f64> for ShiftInvert<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.m.nrows()
    }
    fn ncols(&self) -> usize {
        self.m.ncols()
    }
    fn apply(
        &self,
        mut out: MatMut<'_, f64>,
        rhs: MatRef<'_, f64>,
        par: Par,
        _stack: &mut MemStack,
    ) {
        let n = self.nrows();
        let mut t = rhs.to_owned();
        solve_lower_triangular_transpose_in_place(self.l, Conj::No, t.as_mut(), par);
        let u = Mat::<f64>::from_fn(n, t.ncols(), |i, j| t[(self.inv[i], j)]);
        let mut w = Mat::<f64>::zeros(n, t.ncols());
        sparse_dense_matmul(w.as_mut(), Accum::Replace, self.m, u.as_ref(), 1.0, par);
        for j in 0..w.ncols() {
            for i in 0..n {
                out[(i, j)] = w[(self.fwd[i], j)];
            }
        }
        solve_lower_triangular_in_place(self.l, Conj::No, out.rb_mut(), par);
    }
    fn conj_apply(
        &self,
        out: MatMut<'_, f64>,
        rhs: MatRef<'_, f64>,
        par: Par,
        stack: &mut MemStack,
    ) {
        self.apply(out, rhs, par, stack)
    }
}

/// `K - sigma M`.
fn shifted(k: &SparseMatrix, m: &SparseMatrix, sigma: f64) -> SparseMatrix {
    if sigma == 0.0 {
        return k.clone();
    }
    let mut t: Vec<Triplet<usize, usize, f64>> =
        Vec::with_capacity(k.compute_nnz() + m.compute_nnz());
    for (mat, s) in [(k, 1.0), (m, -sigma)] {
        let r = mat.as_ref();
        for j in 0..r.ncols() {
            for (i, v) in r.row_idx_of_col(j).zip(r.val_of_col(j)) {
                t.push(Triplet::new(i, j, s * v));
            }
        }
    }
    SparseColMat::try_new_from_triplets(k.nrows(), k.ncols(), &t).expect("same shape")
}

/// The lowest `count` modes with shift `sigma` (rad^2/s^2), or `None` when `K - sigma M` is
/// not positive definite.
fn modes_with_shift(
    k: &SparseMatrix,
    m: &SparseMatrix,
    count: usize,
    sigma: f64,
) -> Result<Option<Modes>, ModesError> {
    let n = k.nrows();
    let par = Par::rayon(0);
    let a = shifted(k, m, sigma);
    let params = CholeskySymbolicParams {
        supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SIMPLICIAL,
        ..Default::default()
    };
    let sym =
        factorize_symbolic_cholesky(a.symbolic(), Side::Lower, SymmetricOrdering::Amd, params)
            .expect("square matrix");
    let mut lval = vec![0.0f64; sym.len_val()];
    let mut mem = MemBuffer::new(sym.factorize_numeric_llt_scratch::<f64>(par, Default::default()));
    if sym
        .factorize_numeric_llt::<f64>(
            &mut lval,
            a.as_ref(),
            Side::Lower,
            Default::default(),
            par,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .is_err()
    {
        return Ok(None);
    }
    let SymbolicCholeskyRaw::Simplicial(s) = sym.raw() else {
        unreachable!("simplicial factorization was forced")
    };
    let l = SparseColMatRef::<usize, f64>::new(s.factor(), &lval);
    let (fwd, inv) = match sym.perm() {
        Some(p) => {
            let (f, i) = p.arrays();
            (f.to_vec(), i.to_vec())
        }
        None => ((0..n).collect(), (0..n).collect()),
    };
    let op = ShiftInvert {
        l,
        fwd: &fwd,
        inv: &inv,
        m: m.as_ref(),
    };
    // Ask for a few more than needed: the last converged ones are the least accurate.
    let want = (count + 4).min(n);
    let params = PartialEigenParams {
        max_dim: (2 * want + 20).max(40),
        max_restarts: 1000,
        ..Default::default()
    };
    let mut y = Mat::<f64>::zeros(n, want);
    let mut mu = vec![0.0f64; want];
    // faer's Krylov-Schur raises the basis to at least 64 vectors and needs it smaller than n
    // (it panics otherwise).
    if params.max_dim.max(KRYLOV_MIN_BASIS).max(2 * want) >= n {
        // The Krylov space would be the whole space (small models, or most of the modes asked
        // for): form C densely and take its largest eigenpairs.
        let mut c = Mat::<f64>::zeros(n, n);
        op.apply(
            c.as_mut(),
            Mat::<f64>::identity(n, n).as_ref(),
            par,
            MemStack::new(&mut MemBuffer::new(StackReq::EMPTY)),
        );
        let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
        let evd = c
            .self_adjoint_eigen(Side::Lower)
            .map_err(|_| ModesError::NotConverged {
                converged: 0,
                asked: count,
            })?;
        // Eigenvalues ascending: the wanted (largest) ones are the last `want`.
        for k in 0..want {
            let src = n - 1 - k;
            mu[k] = evd.S()[src];
            y.col_mut(k).copy_from(evd.U().col(src));
        }
    } else {
        let mut mem = MemBuffer::new(partial_self_adjoint_eigen_scratch::<f64>(
            &op, want, par, params,
        ));
        let v0 = Col::<f64>::from_fn(n, |i| 1.0 + ((i * 7919) % 101) as f64 * 1e-2);
        let info = partial_self_adjoint_eigen(
            y.as_mut(),
            &mut mu,
            &op,
            v0.as_ref(),
            1e-13,
            par,
            MemStack::new(&mut mem),
            params,
        );
        if info.n_converged_eigen < count {
            return Err(ModesError::NotConverged {
                converged: info.n_converged_eigen,
                asked: count,
            });
        }
    }
    solve_lower_triangular_transpose_in_place(l, Conj::No, y.as_mut(), par);
    // Order by lambda ascending (mu descending, mu > 0 for wanted modes).
    let mut order: Vec<usize> = (0..want).collect();
    order.sort_by(|&a, &b| mu[b].total_cmp(&mu[a]));
    let order = &order[..count];
    let mut shapes = Mat::<f64>::zeros(n, count);
    let mut eigenvalues = Vec::with_capacity(count);
    for (c, &j) in order.iter().enumerate() {
        // x = P^T L^-T y has x^T (K - sigma M) x = 1 and x^T M x = mu.
        let scale = 1.0 / mu[j].abs().sqrt();
        for i in 0..n {
            shapes[(i, c)] = y[(inv[i], j)] * scale;
        }
        eigenvalues.push(sigma + 1.0 / mu[j]);
    }
    Ok(Some(Modes {
        eigenvalues,
        shapes,
        shift: sigma,
    }))
}

/// The lowest `count` modes of `K phi = lambda M phi`.
pub fn lowest_modes(k: &SparseMatrix, m: &SparseMatrix, count: usize) -> Result<Modes, ModesError> {
    let n = k.nrows();
    if count > n || count == 0 {
        return Err(ModesError::TooManyModes {
            asked: count,
            ndof: n,
        });
    }
    if let Some(modes) = modes_with_shift(k, m, count, 0.0)? {
        return Ok(modes);
    }
    // Singular K: shift below zero, scaled to the structure (a small fraction of the typical
    // diagonal ratio), then once more to a fraction of the first elastic eigenvalue found.
    let mut ratios: Vec<f64> = (0..n)
        .filter_map(|i| {
            let kd = k.as_ref().get(i, i).copied().unwrap_or(0.0);
            let md = m.as_ref().get(i, i).copied().unwrap_or(0.0);
            (kd > 0.0 && md > 0.0).then_some(kd / md)
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    let typical = ratios.get(ratios.len() / 2).copied().unwrap_or(1.0);
    let mut sigma = -1e-6 * typical;
    for _ in 0..2 {
        match modes_with_shift(k, m, count, sigma)? {
            Some(modes) => {
                let elastic = modes
                    .eigenvalues
                    .iter()
                    .copied()
                    .find(|l| *l > 1e-6 * sigma.abs() * 1e3);
                match elastic {
                    Some(l) if sigma.abs() > 0.1 * l => sigma = -0.01 * l,
                    _ => return Ok(modes),
                }
            }
            None => return Err(ModesError::NotPositiveDefinite { sigma }),
        }
    }
    modes_with_shift(k, m, count, sigma)?.ok_or(ModesError::NotPositiveDefinite { sigma })
}
