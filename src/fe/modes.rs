//! Normal modes: the lowest N solutions of `K phi = omega^2 M phi` over the free DOFs,
//! mass-normalized (`phi^T M phi = I`), by shift-invert Lanczos (thick-restart Lanczos with full
//! reorthogonalization, `lanczos_largest`, on `C = L^-1 P M P^T L^-T` with
//! `K - sigma M = P^T L L^T P`, a simplicial sparse Cholesky; a dense eigensolution of `C` when the
//! model is too small for a Krylov basis). The largest eigenvalues `mu` of `C` are
//! `1 / (lambda - sigma)`. Clamped models use
//! `sigma = 0`; when `K` is singular (a free or partly free model) a negative shift is used, so
//! rigid-body modes come out as modes with frequencies near zero.

use super::assembly::SparseMatrix;
use super::components::{dof_components, submatrix};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::matmul::matmul;
use faer::matrix_free::LinOp;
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

/// Convergence of a Ritz pair of the shift-inverted operator: residual norm below this times
/// the Ritz value (eigenvalue errors are then of order its square).
const RITZ_TOLERANCE: f64 = 1e-10;
/// Restarts of the Lanczos iteration before giving up.
const MAX_RESTARTS: usize = 500;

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
    /// Shift used (rad^2/s^2); the lowest of the substructures' shifts when they were solved apart.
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

impl ShiftInvert<'_> {
    /// `out = C x` for one vector, with caller-owned work vectors `t`, `u` (n x 1): no
    /// allocation per application.
    fn apply_col(
        &self,
        x: ColRef<'_, f64>,
        mut out: ColMut<'_, f64>,
        t: &mut Mat<f64>,
        u: &mut Mat<f64>,
        par: Par,
    ) {
        let n = self.nrows();
        t.col_mut(0).copy_from(x);
        solve_lower_triangular_transpose_in_place(self.l, Conj::No, t.as_mut(), par);
        for i in 0..n {
            u[(i, 0)] = t[(self.inv[i], 0)];
        }
        sparse_dense_matmul(t.as_mut(), Accum::Replace, self.m, u.as_ref(), 1.0, par);
        for i in 0..n {
            out[i] = t[(self.fwd[i], 0)];
        }
        solve_lower_triangular_in_place(self.l, Conj::No, out.as_mat_mut(), par);
    }
}

/// The `want` largest eigenpairs of the symmetric positive semi-definite operator `op` by
/// thick-restart Lanczos (Wu and Simon) with a basis of `m` vectors and full
/// reorthogonalization (classical Gram-Schmidt applied twice, as matrix-vector products).
/// The projected matrix `H = V^T C V` is formed from the projections themselves, so it stays
/// exact after restarts. Converged when the first `count` Ritz pairs have residuals below
/// [`RITZ_TOLERANCE`] times their values. Returns the values (descending) and vectors.
fn lanczos_largest(
    op: &ShiftInvert,
    want: usize,
    count: usize,
    m: usize,
    par: Par,
) -> Result<(Vec<f64>, Mat<f64>), ModesError> {
    let n = op.nrows();
    let mut v = Mat::<f64>::zeros(n, m + 1);
    let mut h = nalgebra::DMatrix::<f64>::zeros(m, m);
    let (mut t, mut u) = (Mat::<f64>::zeros(n, 1), Mat::<f64>::zeros(n, 1));
    let mut w = Mat::<f64>::zeros(n, 1);
    // Deterministic start (and replacement after a breakdown), not orthogonal to any mode.
    let start = |i: usize, seed: usize| 1.0 + (((i + seed) * 7919) % 101) as f64 * 1e-2;
    for i in 0..n {
        v[(i, 0)] = start(i, 0);
    }
    let nrm = v.col(0).norm_l2();
    for i in 0..n {
        v[(i, 0)] /= nrm;
    }
    // Norm of a vector of O(1) entries: a plain sum of squares (no scaling needed).
    let norm = |w: &Mat<f64>| w.col(0).iter().map(|x| x * x).sum::<f64>().sqrt();
    // Classical Gram-Schmidt against `basis`, repeated when the first pass cancelled more than
    // half of the norm (Daniel, Gragg, Kaufman and Stewart): returns the remaining norm.
    let orthogonalize =
        |w: &mut Mat<f64>, basis: MatRef<'_, f64>, coef: &mut [f64], before: f64| -> f64 {
            let mut c = Mat::<f64>::zeros(basis.ncols(), 1);
            let mut prev = before;
            loop {
                matmul(
                    c.as_mut(),
                    Accum::Replace,
                    basis.transpose(),
                    w.as_ref(),
                    1.0,
                    par,
                );
                matmul(w.as_mut(), Accum::Add, basis, c.as_ref(), -1.0, par);
                for (k, x) in coef.iter_mut().enumerate() {
                    *x += c[(k, 0)];
                }
                let now = norm(w);
                if now > std::f64::consts::FRAC_1_SQRT_2 * prev || now == 0.0 {
                    return now;
                }
                prev = now;
            }
        };
    let mut kept = 0;
    let mut last_beta = 0.0;
    for restart in 0..MAX_RESTARTS {
        for j in kept..m {
            op.apply_col(v.col(j), w.col_mut(0), &mut t, &mut u, par);
            let before = norm(&w);
            let mut coef = vec![0.0; j + 1];
            let mut beta = orthogonalize(&mut w, v.get(.., 0..j + 1), &mut coef, before);
            for (i, c) in coef.iter().enumerate() {
                h[(i, j)] = *c;
                h[(j, i)] = *c;
            }
            let mut nw = beta;
            if beta <= 1e-12 * before {
                // Invariant subspace: continue with a fresh direction orthogonal to it.
                for i in 0..n {
                    w[(i, 0)] = start(i, 31 * (j + 1) + restart);
                }
                let mut scratch = vec![0.0; j + 1];
                let fresh = norm(&w);
                nw = orthogonalize(&mut w, v.get(.., 0..j + 1), &mut scratch, fresh);
                beta = 0.0;
            }
            last_beta = beta;
            for i in 0..n {
                v[(i, j + 1)] = w[(i, 0)] / nw;
            }
        }
        let eig = nalgebra::SymmetricEigen::new(h.clone());
        let mut idx: Vec<usize> = (0..m).collect();
        idx.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let resid = |c: usize| (last_beta * eig.eigenvectors[(m - 1, c)]).abs();
        let converged = idx[..count]
            .iter()
            .all(|&c| resid(c) <= RITZ_TOLERANCE * eig.eigenvalues[c].abs());
        // Keep the wanted Ritz vectors and more (thick restart), or the wanted ones when done.
        let keep = if converged {
            want
        } else {
            ((m + count) / 2).max(want).min(m - 1)
        };
        let y = Mat::<f64>::from_fn(m, keep, |i, c| eig.eigenvectors[(i, idx[c])]);
        // V[:, 0..keep] = V[:, 0..m] Y in row blocks, in place.
        const BLOCK: usize = 4096;
        let mut tmp = Mat::<f64>::zeros(BLOCK.min(n), keep);
        let mut r0 = 0;
        while r0 < n {
            let rows = BLOCK.min(n - r0);
            matmul(
                tmp.get_mut(0..rows, ..),
                Accum::Replace,
                v.get(r0..r0 + rows, 0..m),
                y.as_ref(),
                1.0,
                Par::Seq,
            );
            v.get_mut(r0..r0 + rows, 0..keep)
                .copy_from(tmp.get(0..rows, ..));
            r0 += rows;
        }
        if converged {
            let values = idx[..want].iter().map(|&c| eig.eigenvalues[c]).collect();
            return Ok((values, v.get(.., 0..want).to_owned()));
        }
        // The last Lanczos vector continues the basis; H restarts as diag(theta), its
        // coupling to the continuation vector is recomputed by the next projection.
        let cont = v.col(m).to_owned();
        v.col_mut(keep).copy_from(&cont);
        h.fill(0.0);
        for c in 0..keep {
            h[(c, c)] = eig.eigenvalues[idx[c]];
        }
        kept = keep;
    }
    Err(ModesError::NotConverged {
        converged: 0,
        asked: count,
    })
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

/// The simplicial sparse Cholesky factorization `A = P^T L L^T P` (AMD ordering): the symbolic
/// structure and the values of `L`, or `None` when `A` is not positive definite.
fn simplicial_cholesky(
    a: &SparseMatrix,
    par: Par,
) -> Option<(
    faer::sparse::linalg::cholesky::SymbolicCholesky<usize>,
    Vec<f64>,
)> {
    let params = CholeskySymbolicParams {
        supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SIMPLICIAL,
        ..Default::default()
    };
    let sym =
        factorize_symbolic_cholesky(a.symbolic(), Side::Lower, SymmetricOrdering::Amd, params)
            .expect("square matrix");
    let mut lval = vec![0.0f64; sym.len_val()];
    let mut mem = MemBuffer::new(sym.factorize_numeric_llt_scratch::<f64>(par, Default::default()));
    sym.factorize_numeric_llt::<f64>(
        &mut lval,
        a.as_ref(),
        Side::Lower,
        Default::default(),
        par,
        MemStack::new(&mut mem),
        Default::default(),
    )
    .ok()?;
    Some((sym, lval))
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
    let Some((sym, lval)) = simplicial_cholesky(&a, par) else {
        return Ok(None);
    };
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
    let basis = (2 * want + 20).max(40);
    let mut y = Mat::<f64>::zeros(n, want);
    let mut mu = vec![0.0f64; want];
    if basis + 1 >= n {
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
        let (values, vectors) = lanczos_largest(&op, want, count, basis, par)?;
        mu = values;
        y = vectors;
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
///
/// Independent substructures (see [`super::components`]) are solved one at a time and their modes merged in
/// ascending order, each zero outside its substructure: mirror-image substructures then give mirror-image modes
/// rather than an arbitrary mix of the pair. Substructures without mass have no finite mode and are left out;
/// such a substructure must be stiff on its own (`K` positive definite on it), else it is a mechanism without
/// mass and the solution is refused ([`ModesError::NotPositiveDefinite`]).
///
/// Sign convention: each mode's component of largest magnitude is positive (the first of equal ones), so a
/// mode's sign depends on the structure alone, not on the solver's path to it.
pub fn lowest_modes(k: &SparseMatrix, m: &SparseMatrix, count: usize) -> Result<Modes, ModesError> {
    let n = k.nrows();
    if count > n || count == 0 {
        return Err(ModesError::TooManyModes {
            asked: count,
            ndof: n,
        });
    }
    let mut modes = lowest_modes_of_parts(k, m, count)?;
    orient(&mut modes.shapes);
    Ok(modes)
}

/// Flips each column so that its component of largest magnitude (the first of equal ones) is positive.
fn orient(shapes: &mut Mat<f64>) {
    for c in 0..shapes.ncols() {
        let mut largest = 0.0f64;
        for i in 0..shapes.nrows() {
            if shapes[(i, c)].abs() > largest.abs() {
                largest = shapes[(i, c)];
            }
        }
        if largest < 0.0 {
            for i in 0..shapes.nrows() {
                shapes[(i, c)] = -shapes[(i, c)];
            }
        }
    }
}

/// [`lowest_modes`] before the sign convention: each independent substructure solved apart.
fn lowest_modes_of_parts(
    k: &SparseMatrix,
    m: &SparseMatrix,
    count: usize,
) -> Result<Modes, ModesError> {
    let n = k.nrows();
    let parts = dof_components(&[k, m]);
    if parts.len() <= 1 {
        return lowest_modes_connected(k, m, count);
    }
    // (eigenvalue, part, column) of every part's lowest modes
    let mut found: Vec<(f64, usize, usize)> = Vec::new();
    let mut solved: Vec<Option<Modes>> = Vec::with_capacity(parts.len());
    for (p, dofs) in parts.iter().enumerate() {
        let mp = submatrix(m, dofs);
        let kp = submatrix(k, dofs);
        if mp.as_ref().val().iter().all(|v| *v == 0.0) {
            // no mass: no finite mode, but it must be stiff on its own
            if simplicial_cholesky(&kp, Par::Seq).is_none() {
                return Err(ModesError::NotPositiveDefinite { sigma: 0.0 });
            }
            solved.push(None);
            continue;
        }
        let modes = lowest_modes_connected(&kp, &mp, count.min(dofs.len()))?;
        found.extend(
            modes
                .eigenvalues
                .iter()
                .enumerate()
                .map(|(c, l)| (*l, p, c)),
        );
        solved.push(Some(modes));
    }
    found.sort_by(|a, b| a.0.total_cmp(&b.0));
    if found.len() < count {
        return Err(ModesError::TooManyModes {
            asked: count,
            ndof: found.len(),
        });
    }
    let mut shapes = Mat::<f64>::zeros(n, count);
    let mut eigenvalues = Vec::with_capacity(count);
    let mut shift = 0.0f64;
    for (c, &(lambda, p, col)) in found[..count].iter().enumerate() {
        let modes = solved[p].as_ref().expect("a part with modes");
        for (l, &g) in parts[p].iter().enumerate() {
            shapes[(g, c)] = modes.shapes[(l, col)];
        }
        eigenvalues.push(lambda);
        shift = shift.min(modes.shift);
    }
    Ok(Modes {
        eigenvalues,
        shapes,
        shift,
    })
}

/// [`lowest_modes`] of a pencil whose DOFs form one connected piece.
fn lowest_modes_connected(
    k: &SparseMatrix,
    m: &SparseMatrix,
    count: usize,
) -> Result<Modes, ModesError> {
    let n = k.nrows();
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

#[cfg(test)]
mod tests {
    use super::super::components::tests::matrix;
    use super::*;

    /// Two equal spring-mass chains (DOFs 0-1 and 2-3, grounded at one end) plus `extra`: each chain's
    /// `k = [[2, -1], [-1, 1]]`, unit masses.
    fn two_chains(
        extra_k: &[(usize, usize, f64)],
        extra_m: &[(usize, usize, f64)],
        n: usize,
    ) -> (SparseMatrix, SparseMatrix) {
        let mut k = vec![];
        let mut m = vec![];
        for o in [0, 2] {
            k.extend([
                (o, o, 2.0),
                (o, o + 1, -1.0),
                (o + 1, o, -1.0),
                (o + 1, o + 1, 1.0),
            ]);
            m.extend([(o, o, 1.0), (o + 1, o + 1, 1.0)]);
        }
        k.extend_from_slice(extra_k);
        m.extend_from_slice(extra_m);
        (matrix(n, &k), matrix(n, &m))
    }

    #[test]
    fn equal_pieces_give_one_mode_each_with_the_largest_component_positive() {
        let (k, m) = two_chains(&[], &[], 4);
        let modes = lowest_modes(&k, &m, 4).unwrap();
        // chain eigenvalues (3 -+ sqrt 5) / 2, each twice
        let lo = (3.0 - 5f64.sqrt()) / 2.0;
        let hi = (3.0 + 5f64.sqrt()) / 2.0;
        for (l, want) in modes.eigenvalues.iter().zip([lo, lo, hi, hi]) {
            assert!((l - want).abs() < 1e-12, "{l} against {want}");
        }
        for c in 0..4 {
            let on_first = modes.shapes[(0, c)].abs() + modes.shapes[(1, c)].abs();
            let on_second = modes.shapes[(2, c)].abs() + modes.shapes[(3, c)].abs();
            assert!(on_first.min(on_second) == 0.0, "mode {c} mixes the pieces");
            let largest = (0..4)
                .map(|i| modes.shapes[(i, c)])
                .fold(0.0f64, |a, v| if v.abs() > a.abs() { v } else { a });
            assert!(largest > 0.0, "mode {c}: largest component {largest}");
        }
    }

    #[test]
    fn a_massless_piece_is_accepted_when_stiff_and_refused_when_a_mechanism() {
        // DOF 4: a grounded spring without mass
        let (k, m) = two_chains(&[(4, 4, 5.0)], &[], 5);
        let modes = lowest_modes(&k, &m, 4).unwrap();
        assert!((0..4).all(|c| modes.shapes[(4, c)] == 0.0));
        // DOF 4: neither stiffness nor mass (a grid no element touches)
        let (k, m) = two_chains(&[], &[], 5);
        assert!(matches!(
            lowest_modes(&k, &m, 2),
            Err(ModesError::NotPositiveDefinite { .. })
        ));
    }
}
