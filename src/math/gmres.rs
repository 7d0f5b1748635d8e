//! GMRES (Saad & Schultz 1986) for a dense system A x = b, right-preconditioned by the LU factorization of a
//! nearby matrix: the vortex-lattice system of a surface that has moved a little since its influence matrix was
//! last factored. Each iteration costs one product with A and one LU solve, O(n^2), against O(n^3) for a new
//! factorization. Modified Gram-Schmidt with Givens rotations (Saad 2003, Algorithm 6.9 with right
//! preconditioning, sec. 9.3.2); no restart: when `max_iter` iterations do not converge the caller re-factors.

use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{Col, Mat};

/// The result of a converged GMRES solve.
#[derive(Debug, Clone)]
pub struct GmresSolution {
    /// The solution x.
    pub x: Col<f64>,
    /// Iterations taken (products with A).
    pub iterations: usize,
    /// Final relative residual |b - A x| / |b| (2-norms), as recomputed from x.
    pub relative_residual: f64,
}

fn dot(a: &Col<f64>, b: &Col<f64>) -> f64 {
    (0..a.nrows()).map(|i| a[i] * b[i]).sum()
}

/// Solve `a x = b` to the relative residual `tol` (2-norm) with GMRES preconditioned on the right by `lu`
/// (the factorization of a matrix close to `a`), starting from x0 = lu^-1 b. Returns `None` when `max_iter`
/// iterations do not reach `tol`.
pub fn gmres_lu(
    a: &Mat<f64>,
    lu: &PartialPivLu<f64>,
    b: &Col<f64>,
    tol: f64,
    max_iter: usize,
) -> Option<GmresSolution> {
    let n = b.nrows();
    let bnorm = b.norm_l2();
    if bnorm == 0.0 {
        return Some(GmresSolution {
            x: Col::zeros(n),
            iterations: 0,
            relative_residual: 0.0,
        });
    }
    let x0 = lu.solve(b);
    let r0 = b - a * &x0;
    let beta = r0.norm_l2();
    if beta <= tol * bnorm {
        return Some(GmresSolution {
            x: x0,
            iterations: 0,
            relative_residual: beta / bnorm,
        });
    }
    let m = max_iter.min(n).max(1);
    let mut v: Vec<Col<f64>> = Vec::with_capacity(m + 1);
    v.push(&r0 * faer::Scale(1.0 / beta));
    // Hessenberg columns (j + 2 entries each), Givens rotations, rotated right-hand side g
    let mut h: Vec<Vec<f64>> = Vec::with_capacity(m);
    let (mut cs, mut sn): (Vec<f64>, Vec<f64>) = (Vec::with_capacity(m), Vec::with_capacity(m));
    let mut g = vec![0.0; m + 1];
    g[0] = beta;
    let mut k = 0;
    let mut converged = false;
    while k < m {
        let z = lu.solve(&v[k]);
        let mut w = a * &z;
        let mut hk = vec![0.0; k + 2];
        for (i, vi) in v.iter().enumerate() {
            hk[i] = dot(&w, vi);
            w -= vi * faer::Scale(hk[i]);
        }
        hk[k + 1] = w.norm_l2();
        // apply the previous rotations, then make the new one
        for i in 0..k {
            let t = cs[i] * hk[i] + sn[i] * hk[i + 1];
            hk[i + 1] = -sn[i] * hk[i] + cs[i] * hk[i + 1];
            hk[i] = t;
        }
        let d = hk[k].hypot(hk[k + 1]);
        let (c, s) = if d == 0.0 {
            (1.0, 0.0)
        } else {
            (hk[k] / d, hk[k + 1] / d)
        };
        cs.push(c);
        sn.push(s);
        let hnext = hk[k + 1];
        hk[k] = d;
        hk[k + 1] = 0.0;
        g[k + 1] = -s * g[k];
        g[k] *= c;
        h.push(hk);
        k += 1;
        if g[k].abs() <= tol * bnorm {
            converged = true;
            break;
        }
        if hnext == 0.0 {
            // lucky breakdown: the Krylov space holds the solution
            converged = true;
            break;
        }
        v.push(&w * faer::Scale(1.0 / hnext));
    }
    // back substitution H y = g, then x = x0 + lu^-1 (V y)
    let mut y = vec![0.0; k];
    for i in (0..k).rev() {
        let s: f64 = (i + 1..k).map(|j| h[j][i] * y[j]).sum();
        y[i] = (g[i] - s) / h[i][i];
    }
    let mut vy = Col::<f64>::zeros(n);
    for (vi, yi) in v.iter().zip(&y) {
        vy += vi * faer::Scale(*yi);
    }
    let x = &x0 + lu.solve(&vy);
    let res = (b - a * &x).norm_l2() / bnorm;
    // the recurrence's residual can be optimistic in rounding; trust only the recomputed one
    if !converged || !res.is_finite() || res > 10.0 * tol {
        return None;
    }
    Some(GmresSolution {
        x,
        iterations: k,
        relative_residual: res,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A diagonally dominant matrix and a perturbation of it (like a lattice that moved): GMRES preconditioned
    /// with the old factorization converges in a few iterations to the new system's solution.
    #[test]
    fn converges_on_a_perturbed_system() {
        let n = 60;
        let a0 = Mat::<f64>::from_fn(n, n, |i, j| {
            if i == j {
                4.0 + (i % 5) as f64
            } else {
                1.0 / (1.0 + (i as f64 - j as f64).abs())
            }
        });
        let a1 = Mat::<f64>::from_fn(n, n, |i, j| {
            a0[(i, j)] * (1.0 + 0.05 * ((i * 7 + j * 3) as f64).sin())
        });
        let b = Col::<f64>::from_fn(n, |i| (i as f64 * 0.37).cos());
        let lu = a0.partial_piv_lu();
        let sol = gmres_lu(&a1, &lu, &b, 1e-12, 30).expect("converges");
        let exact = a1.partial_piv_lu().solve(&b);
        assert!((&sol.x - &exact).norm_max() < 1e-10 * exact.norm_max());
        assert!(
            sol.iterations > 0 && sol.iterations < 15,
            "{} iterations",
            sol.iterations
        );
        assert!(sol.relative_residual <= 1e-11);
    }

    /// An exact preconditioner converges at once; a useless budget reports failure instead of a wrong x.
    #[test]
    fn exact_preconditioner_and_failure() {
        let n = 20;
        let a = Mat::<f64>::from_fn(n, n, |i, j| {
            if i == j {
                3.0
            } else {
                0.1 * ((i + 2 * j) % 7) as f64
            }
        });
        let b = Col::<f64>::from_fn(n, |i| 1.0 + i as f64);
        let sol = gmres_lu(&a, &a.partial_piv_lu(), &b, 1e-12, 5).unwrap();
        assert!(sol.iterations <= 1);
        let far = Mat::<f64>::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 });
        assert!(gmres_lu(&a, &far.partial_piv_lu(), &b, 1e-14, 2).is_none());
    }
}
