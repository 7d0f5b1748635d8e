//! Least squares by a blockwise QR and the truncated SVD of its triangular factor, with the
//! parallelism of every factorization and product given by the caller (the fit passes `Par::Seq`,
//! so it is bit-for-bit reproducible whatever the thread count, without touching faer's
//! process-wide setting).
//!
//! The rows of `[A | B]` are generated a block at a time by the caller and folded into the
//! triangular factor of a QR (`[R | Q^T B]` and the part of `B` outside the range of `A`), so only
//! a block of rows and the triangle are held: the strain-energy fit of a 12-mode model has about
//! 29,000 rows of 1,729 unknowns, 400 MB as one dense matrix. The SVD of `R` has the singular
//! values and right vectors of `A`'s: this is what a dense SVD of a tall matrix computes (QR
//! first), without forming `A` or its left vectors. Tall problems are factored in two halves in
//! parallel and their triangles merged (see [`lstsq_in_blocks`]); the split depends on the sizes
//! only, so the result does not depend on the thread count.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};

/// Singular values below this fraction of the largest are treated as zero: the combinations
/// of monomials they belong to are not identifiable from the cases (terms that vanish by a
/// symmetry of the structure, say) and get the minimum-norm value zero instead of noise.
pub(crate) const RANK_TOLERANCE: f64 = 1e-10;

/// Numbers (f64) of a block of new rows, 64 MB: a block is at least as tall as the triangle it is
/// stacked under, so the blockwise QR costs at most about twice one dense QR (a third more for the
/// strain-energy fit of a 12-mode model).
const BLOCK_NUMBERS: usize = 8 << 20;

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
    /// `|A X - B|^2` (squared Frobenius norm).
    pub residual_squared: f64,
    /// `|A X - B| / |B|` (Frobenius norms; 0 when B is zero).
    pub relative_residual: f64,
    /// Largest over smallest kept singular value.
    pub condition: f64,
    /// Number of singular values dropped.
    pub dropped: usize,
}

/// `a b` with parallelism `par`.
fn product(a: MatRef<'_, f64>, b: MatRef<'_, f64>, par: Par) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(a.nrows(), b.ncols());
    matmul(out.as_mut(), Accum::Replace, a, b, 1.0, par);
    out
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

/// QR of `a` in place (parallelism `par`): its upper triangle is then `R`.
fn qr_in_place(a: MatMut<'_, f64>, par: Par) {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::qr::no_pivoting::factor;
    let (m, n) = a.shape();
    let bs = factor::recommended_block_size::<f64>(m, n);
    let mut coeff = Mat::<f64>::zeros(bs, m.min(n));
    let mut buf = MemBuffer::new(factor::qr_in_place_scratch::<f64>(
        m,
        n,
        bs,
        par,
        Default::default(),
    ));
    factor::qr_in_place(
        a,
        coeff.as_mut(),
        par,
        MemStack::new(&mut buf),
        Default::default(),
    );
}

/// Least squares `min |A X - B|` (A: `groups * group_rows` x `cols`, B: same rows x `rhs`) by the
/// truncated SVD at [`RANK_TOLERANCE`] (minimum-norm solution when A is rank deficient), the rows
/// given a group at a time: `fill(g, rows)` writes the `group_rows` rows of group `g` into `rows`
/// (`group_rows` x `cols + rhs`, zeros on entry: A's columns, then B's). Each group is asked for once.
pub(crate) fn lstsq_rows(
    groups: usize,
    group_rows: usize,
    cols: usize,
    rhs: usize,
    fill: impl Fn(usize, MatMut<'_, f64>) + Sync,
    par: Par,
) -> Result<Lstsq, LstsqError> {
    lstsq_in_blocks(groups, group_rows, (cols, rhs), fill, par, BLOCK_NUMBERS)
}

/// The triangular factor of the rows of groups `range` of `[A | B]` (width `width`, at most `width` rows)
/// and the squared norm of their B part, a block of about `block_numbers` numbers at a time.
fn triangle(
    range: std::ops::Range<usize>,
    group_rows: usize,
    (cols, width): (usize, usize),
    fill: &(impl Fn(usize, MatMut<'_, f64>) + Sync),
    par: Par,
    block_numbers: usize,
) -> (Mat<f64>, f64) {
    // Groups per block: a block at least as tall as the triangle and within block_numbers.
    let block_rows = (block_numbers / width).max(width);
    let per_block = (block_rows / group_rows.max(1)).max(1);
    let mut tri = Mat::<f64>::zeros(0, width);
    let mut b_squared = 0.0;
    let mut g = range.start;
    while g < range.end {
        let ng = per_block.min(range.end - g);
        let top = tri.nrows();
        let mut stack = Mat::<f64>::zeros(top + ng * group_rows, width);
        stack.as_mut().subrows_mut(0, top).copy_from(&tri);
        drop(tri);
        for i in 0..ng {
            fill(
                g + i,
                stack.as_mut().subrows_mut(top + i * group_rows, group_rows),
            );
        }
        let new_rows = stack.as_ref().subrows(top, ng * group_rows);
        b_squared += new_rows.subcols(cols, width - cols).squared_norm_l2();
        tri = upper_triangle(stack, par);
        g += ng;
    }
    (tri, b_squared)
}

/// The upper triangle (at most as many rows as columns) of the QR of `stack`.
fn upper_triangle(mut stack: Mat<f64>, par: Par) -> Mat<f64> {
    let width = stack.ncols();
    qr_in_place(stack.as_mut(), par);
    let kept = stack.nrows().min(width);
    Mat::<f64>::from_fn(kept, width, |i, j| if j >= i { stack[(i, j)] } else { 0.0 })
}

/// [`lstsq_rows`] with blocks of new rows of about `block_numbers` numbers.
///
/// A problem of at least four times as many rows as columns is factored in two halves side by side (rayon),
/// whose triangles are then stacked and factored once more: a two-leaf tree QR. The split depends only on the
/// sizes, never on the thread count, so the result is the same bit for bit on one thread or many; on two
/// cores the strain-energy fit of a 12-mode model takes about half the time.
fn lstsq_in_blocks(
    groups: usize,
    group_rows: usize,
    (cols, rhs): (usize, usize),
    fill: impl Fn(usize, MatMut<'_, f64>) + Sync,
    par: Par,
    block_numbers: usize,
) -> Result<Lstsq, LstsqError> {
    let rows = groups * group_rows;
    if rows < cols || cols == 0 {
        return Err(LstsqError::Underdetermined { rows, cols });
    }
    let width = cols + rhs;
    // The triangular factor of [A | B] (its rows below `width` are zero and not kept).
    let (tri, b_squared) = if rows >= 4 * width && groups >= 2 {
        let mid = groups / 2;
        let ((t1, b1), (t2, b2)) = rayon::join(
            || triangle(0..mid, group_rows, (cols, width), &fill, par, block_numbers),
            || {
                triangle(
                    mid..groups,
                    group_rows,
                    (cols, width),
                    &fill,
                    par,
                    block_numbers,
                )
            },
        );
        let mut stack = Mat::<f64>::zeros(t1.nrows() + t2.nrows(), width);
        stack.as_mut().subrows_mut(0, t1.nrows()).copy_from(&t1);
        stack
            .as_mut()
            .subrows_mut(t1.nrows(), t2.nrows())
            .copy_from(&t2);
        (upper_triangle(stack, par), b1 + b2)
    } else {
        triangle(
            0..groups,
            group_rows,
            (cols, width),
            &fill,
            par,
            block_numbers,
        )
    };
    // tri = [R  C; 0  E]: A = Q R, Q^T B = [C; E], |E| is the part of B no X reaches.
    let r = tri.as_ref().submatrix(0, 0, cols, cols);
    let c = tri.as_ref().submatrix(0, cols, cols, rhs);
    let e_squared = tri
        .as_ref()
        .submatrix(cols, cols, tri.nrows() - cols, rhs)
        .squared_norm_l2();
    let (u, s, v) = thin_svd(r, par)?;
    let k = s.len();
    let smax = if k > 0 { s[0] } else { 0.0 };
    if !(smax > 0.0) {
        return Err(LstsqError::Singular);
    }
    let kept: Vec<usize> = (0..k).filter(|&i| s[i] > RANK_TOLERANCE * smax).collect();
    let smin = kept.iter().map(|&i| s[i]).fold(f64::INFINITY, f64::min);
    // X = V S^+ U^T C over the kept singular values.
    let utc = product(u.transpose(), c, par);
    let mut scaled = Mat::<f64>::zeros(k, rhs);
    for &i in &kept {
        for j in 0..rhs {
            scaled[(i, j)] = utc[(i, j)] / s[i];
        }
    }
    let x = product(v.as_ref(), scaled.as_ref(), par);
    // |A X - B|^2 = |R X - C|^2 + |E|^2 (Q is orthogonal).
    let rx = product(r, x.as_ref(), par);
    let in_range: f64 = (0..cols)
        .flat_map(|i| (0..rhs).map(move |j| (i, j)))
        .map(|(i, j)| (rx[(i, j)] - c[(i, j)]).powi(2))
        .sum();
    let residual_squared = in_range + e_squared;
    Ok(Lstsq {
        residual_squared,
        relative_residual: if b_squared > 0.0 {
            (residual_squared / b_squared).sqrt()
        } else {
            0.0
        },
        condition: smax / smin,
        dropped: k - kept.len(),
        x,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic pseudo-random number in [-1, 1).
    fn noise(i: usize, j: usize) -> f64 {
        let h = (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ (j as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
        let h = h ^ (h >> 29);
        (h.wrapping_mul(0xBF58_476D_1CE4_E5B9) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    #[test]
    fn blockwise_matches_the_dense_svd_solution() {
        let (rows, cols, rhs) = (2996, 40, 3);
        let a = Mat::<f64>::from_fn(rows, cols, noise);
        let b = Mat::<f64>::from_fn(rows, rhs, |i, j| noise(i, 1000 + j));
        // Dense reference: X = V S^-1 U^T B from the SVD of A.
        let (u, s, v) = thin_svd(a.as_ref(), Par::Seq).unwrap();
        let utb = product(u.transpose(), b.as_ref(), Par::Seq);
        let scaled = Mat::<f64>::from_fn(cols, rhs, |i, j| utb[(i, j)] / s[i]);
        let x0 = product(v.as_ref(), scaled.as_ref(), Par::Seq);
        let ax = product(a.as_ref(), x0.as_ref(), Par::Seq);
        let r0: f64 = (0..rows)
            .flat_map(|i| (0..rhs).map(move |j| (i, j)))
            .map(|(i, j)| (ax[(i, j)] - b[(i, j)]).powi(2))
            .sum();
        // Single rows and groups of 7 (2996 = 7 * 428), in blocks of about 100 rows: 30 QRs of a
        // stacked triangle.
        for group_rows in [1, 7] {
            let groups = rows / group_rows;
            let ls = lstsq_in_blocks(
                groups,
                group_rows,
                (cols, rhs),
                |g, mut out| {
                    for i in 0..group_rows {
                        for j in 0..cols {
                            out[(i, j)] = a[(g * group_rows + i, j)];
                        }
                        for j in 0..rhs {
                            out[(i, cols + j)] = b[(g * group_rows + i, j)];
                        }
                    }
                },
                Par::Seq,
                100 * (cols + rhs),
            )
            .unwrap();
            for i in 0..cols {
                for j in 0..rhs {
                    assert!((ls.x[(i, j)] - x0[(i, j)]).abs() < 1e-12, "x[{i},{j}]");
                }
            }
            assert!((ls.residual_squared - r0).abs() < 1e-9 * r0);
            assert_eq!(ls.dropped, 0);
            assert!(ls.relative_residual > 0.5 && ls.relative_residual < 1.0);
        }
    }

    #[test]
    fn rank_deficient_columns_get_zero_and_are_counted() {
        // Column 2 repeats column 0: the minimum-norm solution splits their weight.
        let rows = 50;
        let col = |i: usize, j: usize| if j == 2 { noise(i, 0) } else { noise(i, j) };
        let ls = lstsq_rows(
            rows,
            1,
            3,
            1,
            |i, mut out| {
                for j in 0..3 {
                    out[(0, j)] = col(i, j);
                }
                out[(0, 3)] = 2.0 * col(i, 0) + col(i, 1);
            },
            Par::Seq,
        )
        .unwrap();
        assert_eq!(ls.dropped, 1);
        assert!((ls.x[(0, 0)] - 1.0).abs() < 1e-10 && (ls.x[(2, 0)] - 1.0).abs() < 1e-10);
        assert!((ls.x[(1, 0)] - 1.0).abs() < 1e-10);
        assert!(ls.relative_residual < 1e-10);
    }

    #[test]
    fn too_few_rows_is_underdetermined() {
        let r = lstsq_rows(2, 1, 3, 1, |_, _| {}, Par::Seq);
        assert!(matches!(
            r,
            Err(LstsqError::Underdetermined { rows: 2, cols: 3 })
        ));
    }
}
