//! Dense least squares by the truncated thin SVD, with the parallelism of every factorization and
//! product given by the caller (the fit passes `Par::Seq`, so it is bit-for-bit reproducible
//! whatever the thread count, without touching faer's process-wide setting).

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

/// Singular values below this fraction of the largest are treated as zero: the combinations
/// of monomials they belong to are not identifiable from the cases (terms that vanish by a
/// symmetry of the structure, say) and get the minimum-norm value zero instead of noise.
pub(crate) const RANK_TOLERANCE: f64 = 1e-10;

/// Why a least-squares problem has no solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LstsqError {
    /// Fewer rows (equations) than columns (unknowns).
    Underdetermined { rows: usize, cols: usize },
    /// The SVD failed or the matrix is zero.
    Singular,
}

/// A least-squares solution with its diagnostics.
pub(crate) struct Lstsq {
    pub x: Mat<f64>,
    /// `|A X - B| / |B|` (Frobenius norms; 0 when B is zero).
    pub relative_residual: f64,
    /// Largest over smallest kept singular value.
    pub condition: f64,
    /// Number of singular values dropped.
    pub dropped: usize,
}

/// `a b` with parallelism `par`.
pub(crate) fn product(a: MatRef<'_, f64>, b: MatRef<'_, f64>, par: Par) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(a.nrows(), b.ncols());
    matmul(out.as_mut(), Accum::Replace, a, b, 1.0, par);
    out
}

/// `a b - c` with parallelism `par`.
pub(crate) fn residual(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    par: Par,
) -> Mat<f64> {
    let ab = product(a, b, par);
    Mat::<f64>::from_fn(c.nrows(), c.ncols(), |i, j| ab[(i, j)] - c[(i, j)])
}

/// A thin SVD `A = U S V^T`: U, the singular values (descending), V.
type ThinSvd = (Mat<f64>, Vec<f64>, Mat<f64>);

/// The thin SVD of `a` with parallelism `par`.
fn thin_svd(a: MatRef<'_, f64>, par: Par) -> Result<ThinSvd, LstsqError> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::svd::{ComputeSvdVectors, svd, svd_scratch};
    let (m, n) = a.shape();
    let k = m.min(n);
    let mut u = Mat::<f64>::zeros(m, k);
    let mut v = Mat::<f64>::zeros(n, k);
    let mut s = faer::diag::Diag::<f64>::zeros(k);
    let thin = ComputeSvdVectors::Thin;
    let mut buf = MemBuffer::new(svd_scratch::<f64>(
        m,
        n,
        thin,
        thin,
        par,
        Default::default(),
    ));
    svd(
        a,
        s.as_mut(),
        Some(u.as_mut()),
        Some(v.as_mut()),
        par,
        MemStack::new(&mut buf),
        Default::default(),
    )
    .map_err(|_| LstsqError::Singular)?;
    let sv = s.column_vector();
    Ok((u, (0..k).map(|i| sv[i]).collect(), v))
}

/// Least squares `min |A X - B|` by the thin SVD, truncated at [`RANK_TOLERANCE`]
/// (minimum-norm solution when A is rank deficient).
pub(crate) fn lstsq(a: &Mat<f64>, b: &Mat<f64>, par: Par) -> Result<Lstsq, LstsqError> {
    if a.nrows() < a.ncols() {
        return Err(LstsqError::Underdetermined {
            rows: a.nrows(),
            cols: a.ncols(),
        });
    }
    let (u, s, v) = thin_svd(a.as_ref(), par)?;
    let k = s.len();
    let smax = if k > 0 { s[0] } else { 0.0 };
    if !(smax > 0.0) {
        return Err(LstsqError::Singular);
    }
    let kept: Vec<usize> = (0..k).filter(|&i| s[i] > RANK_TOLERANCE * smax).collect();
    let smin = kept.iter().map(|&i| s[i]).fold(f64::INFINITY, f64::min);
    // X = V S^+ U^T B over the kept singular values.
    let utb = product(u.transpose(), b.as_ref(), par);
    let mut scaled = Mat::<f64>::zeros(k, b.ncols());
    for &i in &kept {
        for j in 0..b.ncols() {
            scaled[(i, j)] = utb[(i, j)] / s[i];
        }
    }
    let x = product(v.as_ref(), scaled.as_ref(), par);
    let r = residual(a.as_ref(), x.as_ref(), b.as_ref(), par);
    let bn = b.norm_l2();
    Ok(Lstsq {
        relative_residual: if bn > 0.0 { r.norm_l2() / bn } else { 0.0 },
        condition: smax / smin,
        dropped: k - kept.len(),
        x,
    })
}
