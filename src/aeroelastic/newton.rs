//! Newton's method for the steady aeroelastic problems (static aeroelastic solve, trim): residual r(x) = 0 with a
//! forward-difference Jacobian (one residual evaluation per unknown; each is a steady lattice solve on the
//! moved geometry, cheap after the first because the lattice re-solves by GMRES with its old factorization) and
//! a backtracking line search on the sum of squares of the scaled residuals r_i / scale_i. Converged when the
//! largest scaled residual is below the tolerance; otherwise a typed error naming the residual that failed. A
//! line search that finds no descent along a fresh Newton direction ends the solve with that error instead of
//! taking a step that does not reduce the residual (which made Newton wander and stagnate at large deflection);
//! the continuation of `continuation` answers it with a smaller load step.
//!
//! Between forward-difference Jacobians the Jacobian is carried along by Broyden's rank-one update (Dennis &
//! Schnabel 1996, sec. 8.1), in the unknowns scaled by their difference steps: a step costs one residual
//! evaluation instead of n + 1. A Broyden step is kept only when it takes the full step and at least halves the
//! largest scaled residual; otherwise it is undone and the iteration is repeated with a fresh forward-difference
//! Jacobian, so the method is never worse than Newton's by more than the rejected evaluation.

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
    /// Iterations (steps) taken.
    pub iterations: usize,
    /// Forward-difference Jacobians computed (the other steps used Broyden's update).
    pub jacobians: usize,
    /// Residual evaluations, Jacobian columns included.
    pub evaluations: usize,
    /// Largest scaled residual at the start of each iteration, then at the solution.
    pub history: Vec<f64>,
}

/// The residuals as a function of the unknowns (one per [`Residual`]).
pub type Residuals<'a> = dyn FnMut(&[f64]) -> Result<Vec<f64>, AeroelasticError> + 'a;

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
    f: &mut Residuals<'_>,
    progress: &dyn Progress,
) -> Result<NewtonReport, AeroelasticError> {
    solve_from(problem, x0, unknowns, residuals, options, None, f, progress)
}

/// The forward-difference Jacobian dr_i / dx_j (physical units) at `x`, where the residuals are `r`: one
/// evaluation per unknown, with the unknowns' steps.
pub fn jacobian(
    x: &[f64],
    r: &[f64],
    unknowns: &[Unknown],
    f: &mut Residuals<'_>,
) -> Result<Mat<f64>, AeroelasticError> {
    let n = x.len();
    let mut jac = Mat::<f64>::zeros(r.len(), n);
    for j in 0..n {
        let mut xp = x.to_vec();
        xp[j] += unknowns[j].step;
        let rp = f(&xp)?;
        for i in 0..r.len() {
            jac[(i, j)] = (rp[i] - r[i]) / unknowns[j].step;
        }
    }
    Ok(jac)
}

/// As [`solve`], starting from a Jacobian `initial` (dr_i / dx_j in physical units, e.g. the one at the previous
/// point of a continuation path) instead of forward differences; it is treated as a Broyden estimate: a step it
/// gives that does not halve the worst residual is repeated with forward differences.
#[allow(clippy::too_many_arguments)]
pub fn solve_from(
    problem: &'static str,
    x0: Vec<f64>,
    unknowns: &[Unknown],
    residuals: &[Residual],
    options: NewtonOptions,
    initial: Option<&Mat<f64>>,
    f: &mut Residuals<'_>,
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
    let mut jacobians = 0;
    let mut history = Vec::new();
    // the Jacobian of the scaled residuals in the unknowns scaled by their steps, and whether it is a
    // forward-difference one (else a Broyden update of one)
    let mut jac: Option<(Mat<f64>, bool)> = initial
        .filter(|j| j.nrows() == n && j.ncols() == n)
        .map(|j| {
            (
                Mat::from_fn(n, n, |i, k| {
                    j[(i, k)] * unknowns[k].step / residuals[i].scale
                }),
                false,
            )
        });
    let scaled_r = |r: &[f64]| -> Vec<f64> { (0..n).map(|i| r[i] / residuals[i].scale).collect() };
    let mut it = 0;
    loop {
        let (wi, wv) = worst(&r, residuals);
        if history.len() == it {
            history.push(wv);
        }
        if wv < options.tolerance {
            return Ok(NewtonReport {
                x,
                residual: r,
                iterations: it,
                jacobians,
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
        let rs = scaled_r(&r);
        let (j_now, fresh) = match jac.take() {
            Some(j) => j,
            None => {
                // forward differences: column j is d(r / scale) / d(x_j / step_j)
                let mut fd = Mat::<f64>::zeros(n, n);
                for j in 0..n {
                    let mut xp = x.clone();
                    xp[j] += unknowns[j].step;
                    let rp = f(&xp)?;
                    evaluations += 1;
                    for i in 0..n {
                        fd[(i, j)] = rp[i] / residuals[i].scale - rs[i];
                    }
                }
                jacobians += 1;
                (fd, true)
            }
        };
        let rhs = faer::Col::<f64>::from_fn(n, |i| -rs[i]);
        let dxh = j_now.partial_piv_lu().solve(&rhs);
        if (0..n).any(|i| !dxh[i].is_finite()) {
            if fresh {
                return Err(AeroelasticError::Singular {
                    problem,
                    iteration: it,
                });
            }
            continue; // a degenerate update: repeat with forward differences
        }
        let dx: Vec<f64> = (0..n).map(|i| dxh[i] * unknowns[i].step).collect();
        // backtracking (Armijo) on the sum of squares of the scaled residuals
        let f0 = merit(&r, residuals);
        let mut lambda = 1.0;
        let (xt, rt) = loop {
            let xt: Vec<f64> = (0..n).map(|i| x[i] + lambda * dx[i]).collect();
            let rt = f(&xt)?;
            evaluations += 1;
            let ft = merit(&rt, residuals);
            let accepted = ft <= (1.0 - 1e-4 * lambda) * f0;
            if !fresh {
                // a Broyden step must take the full step and halve the worst residual, else it is undone
                if accepted && worst(&rt, residuals).1 <= 0.5 * wv {
                    break (Some(xt), rt);
                }
                break (None, rt);
            }
            if accepted {
                break (Some(xt), rt);
            }
            if lambda < 1.0 / 64.0 {
                // no descent along a fresh Newton direction: the point is not reachable from here (a limit point,
                // a singular tangent or a guess too far away), which a continuation answers with a smaller step
                return Err(AeroelasticError::DidNotConverge {
                    problem,
                    iterations: it,
                    worst: format!("{}; the line search found no descent", residuals[wi].name),
                    residual: wv,
                    tolerance: options.tolerance,
                });
            }
            lambda *= 0.5;
        };
        let Some(xt) = xt else {
            continue; // repeat this iteration with a forward-difference Jacobian
        };
        // Broyden's update along the step taken: J += (dr - J dx) dx^T / (dx . dx)
        let mut j_next = j_now;
        let drs: Vec<f64> = scaled_r(&rt).iter().zip(&rs).map(|(a, b)| a - b).collect();
        let sh: Vec<f64> = (0..n).map(|i| lambda * dxh[i]).collect();
        let ss: f64 = sh.iter().map(|v| v * v).sum();
        if ss > 0.0 {
            for i in 0..n {
                let jdx: f64 = (0..n).map(|k| j_next[(i, k)] * sh[k]).sum();
                let c = (drs[i] - jdx) / ss;
                for k in 0..n {
                    j_next[(i, k)] += c * sh[k];
                }
            }
            jac = Some((j_next, false));
        }
        x = xt;
        r = rt;
        it += 1;
        progress.inc(1);
    }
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

    #[test]
    fn broyden_steps_save_residual_evaluations() {
        // a mildly nonlinear 4 x 4 system: Newton's quadratic convergence with difference Jacobians would
        // spend 5 evaluations per step
        let n = 4;
        let unknowns: Vec<Unknown> = (0..n)
            .map(|i| Unknown {
                name: format!("x{i}"),
                step: 1e-7,
            })
            .collect();
        let residuals: Vec<Residual> = (0..n)
            .map(|i| Residual {
                name: format!("r{i}"),
                scale: 1.0,
            })
            .collect();
        let mut f = |x: &[f64]| {
            Ok((0..n)
                .map(|i| {
                    let coupling: f64 = (0..n).filter(|&k| k != i).map(|k| 0.3 * x[k]).sum();
                    2.0 * x[i] + 0.2 * x[i].powi(3) + coupling - (i as f64 + 1.0)
                })
                .collect())
        };
        let rep = solve(
            "test",
            vec![0.0; n],
            &unknowns,
            &residuals,
            NewtonOptions::default(),
            &mut f,
            &crate::progress::Silent,
        )
        .unwrap();
        let r = f(&rep.x).unwrap();
        assert!(r.iter().all(|v| v.abs() < 1e-9), "{r:?}");
        assert!(
            rep.jacobians < rep.iterations,
            "{} {}",
            rep.jacobians,
            rep.iterations
        );
        assert!(
            rep.evaluations < rep.iterations * (n + 1),
            "{} evaluations in {} steps",
            rep.evaluations,
            rep.iterations
        );
    }
}
