//! Newton's method for the steady aeroelastic problems (static aeroelastic solve, trim): residual r(x) = 0 with a
//! forward-difference Jacobian (one residual evaluation per unknown; each is a steady lattice solve on the
//! moved geometry, cheap after the first because the lattice re-solves by GMRES with its old factorization) and
//! a backtracking line search on the sum of squares of the scaled residuals r_i / scale_i. Converged when the
//! largest scaled residual is below the tolerance; otherwise a typed error naming the residual that failed.

use crate::aeroelastic::AeroelasticError;
use crate::progress::Progress;
use faer::Mat;
use faer::linalg::solvers::Solve;

/// An unknown of the Newton solve.
#[derive(Debug, Clone)]
pub struct Unknown {
    /// Name (for reports).
    pub name: String,
    /// Forward-difference step, in the unknown's units.
    pub step: f64,
}

/// A residual of the Newton solve.
#[derive(Debug, Clone)]
pub struct Residual {
    /// Name (for errors), e.g. "pitching moment My".
    pub name: String,
    /// Scale: the residual is converged when |r| < tolerance * scale.
    pub scale: f64,
}

/// Options of the Newton solve. The default tolerance, 1e-9 of each residual's scale, sits two decades above the
/// rounding floor of the lattice loads on a deformed geometry (trims of the X-HALE converge to 1e-10 and stall
/// below): a tighter trim keeps, for example, a mirror-symmetric aircraft's left and right deflections equal to
/// 1e-10 instead of to the tolerance.
#[derive(Debug, Clone, Copy)]
pub struct NewtonOptions {
    /// Largest scaled residual accepted.
    pub tolerance: f64,
    /// Newton iterations allowed.
    pub max_iterations: usize,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            max_iterations: 20,
        }
    }
}

/// The converged solution.
#[derive(Debug, Clone)]
pub struct NewtonReport {
    /// The unknowns.
    pub x: Vec<f64>,
    /// The residuals at `x`.
    pub residual: Vec<f64>,
    /// Newton iterations (Jacobians) taken.
    pub iterations: usize,
    /// Residual evaluations, Jacobian columns included.
    pub evaluations: usize,
    /// Largest scaled residual at the start of each iteration, then at the solution.
    pub history: Vec<f64>,
}

/// Sum of squares of the scaled residuals: the merit function of the line search.
fn merit(r: &[f64], res: &[Residual]) -> f64 {
    r.iter().zip(res).map(|(v, s)| (v / s.scale).powi(2)).sum()
}

fn worst(r: &[f64], res: &[Residual]) -> (usize, f64) {
    r.iter()
        .zip(res)
        .enumerate()
        .map(|(i, (v, s))| (i, (v / s.scale).abs()))
        .fold(
            (0, 0.0),
            |a, b| if b.1 > a.1 || b.1.is_nan() { b } else { a },
        )
}

/// Solve `f(x) = 0` from `x0` (see the module docs). `f` returns one residual per entry of `residuals`;
/// `progress` advances by one per iteration.
pub fn solve(
    problem: &'static str,
    x0: Vec<f64>,
    unknowns: &[Unknown],
    residuals: &[Residual],
    options: NewtonOptions,
    f: &mut dyn FnMut(&[f64]) -> Result<Vec<f64>, AeroelasticError>,
    progress: &dyn Progress,
) -> Result<NewtonReport, AeroelasticError> {
    let n = x0.len();
    if unknowns.len() != n || residuals.len() != n {
        return Err(AeroelasticError::Input(format!(
            "{problem}: {} unknowns, {} names and {} residuals",
            n,
            unknowns.len(),
            residuals.len()
        )));
    }
    progress.set_length(options.max_iterations as u64);
    let mut x = x0;
    let mut r = f(&x)?;
    let mut evaluations = 1;
    let mut history = Vec::new();
    for it in 0..=options.max_iterations {
        let (wi, wv) = worst(&r, residuals);
        history.push(wv);
        if wv < options.tolerance {
            return Ok(NewtonReport {
                x,
                residual: r,
                iterations: it,
                evaluations,
                history,
            });
        }
        if it == options.max_iterations || !wv.is_finite() {
            return Err(AeroelasticError::DidNotConverge {
                problem,
                iterations: it,
                worst: residuals[wi].name.clone(),
                residual: wv,
                tolerance: options.tolerance,
            });
        }
        progress.inc(1);
        // scaled Jacobian by forward differences
        let mut jac = Mat::<f64>::zeros(n, n);
        for j in 0..n {
            let mut xp = x.clone();
            xp[j] += unknowns[j].step;
            let rp = f(&xp)?;
            evaluations += 1;
            for i in 0..n {
                jac[(i, j)] = (rp[i] - r[i]) / unknowns[j].step / residuals[i].scale;
            }
        }
        let rhs = faer::Col::<f64>::from_fn(n, |i| -r[i] / residuals[i].scale);
        let dx = jac.partial_piv_lu().solve(&rhs);
        if (0..n).any(|i| !dx[i].is_finite()) {
            return Err(AeroelasticError::Singular {
                problem,
                iteration: it,
            });
        }
        // backtracking (Armijo) on the sum of squares of the scaled residuals
        let f0 = merit(&r, residuals);
        let mut lambda = 1.0;
        loop {
            let xt: Vec<f64> = (0..n).map(|i| x[i] + lambda * dx[i]).collect();
            let rt = f(&xt)?;
            evaluations += 1;
            let ft = merit(&rt, residuals);
            if ft <= (1.0 - 1e-4 * lambda) * f0 || lambda < 1.0 / 64.0 {
                x = xt;
                r = rt;
                break;
            }
            lambda *= 0.5;
        }
    }
    unreachable!("the loop returns at its last iteration")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_nonlinear_system_and_names_a_failing_residual() {
        let unknowns = vec![
            Unknown {
                name: "a".into(),
                step: 1e-7,
            },
            Unknown {
                name: "b".into(),
                step: 1e-7,
            },
        ];
        let residuals = vec![
            Residual {
                name: "circle".into(),
                scale: 1.0,
            },
            Residual {
                name: "line".into(),
                scale: 1.0,
            },
        ];
        let mut f = |x: &[f64]| Ok(vec![x[0] * x[0] + x[1] * x[1] - 4.0, x[0] - 2.0 * x[1]]);
        let rep = solve(
            "test",
            vec![1.0, 1.0],
            &unknowns,
            &residuals,
            NewtonOptions::default(),
            &mut f,
            &crate::progress::Silent,
        )
        .unwrap();
        let b = (4.0f64 / 5.0).sqrt();
        assert!((rep.x[0] - 2.0 * b).abs() < 1e-7 && (rep.x[1] - b).abs() < 1e-7);
        assert!(rep.iterations <= 6, "{}", rep.iterations);
        let mut g = |x: &[f64]| Ok(vec![x[0] * x[0] + 1.0, x[1]]);
        let e = solve(
            "test",
            vec![1.0, 1.0],
            &unknowns,
            &residuals,
            NewtonOptions {
                max_iterations: 5,
                ..Default::default()
            },
            &mut g,
            &crate::progress::Silent,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("circle"), "{e}");
    }
}
