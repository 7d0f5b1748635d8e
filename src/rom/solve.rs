//! Static solution of the reduced-order model: Newton-Raphson on the modal coordinates with
//! load increments and cutback, `omega^2 q + G(q) = lambda Q(q)`, then the field `u(q)`.

use super::model::{ReducedModel, RomLoad, StiffnessForm};
use faer::Mat;
use faer::linalg::solvers::Solve;

/// Options of the ROM static solve.
#[derive(Debug, Clone, Copy)]
pub struct RomSolveOptions {
    pub steps: usize,
    pub max_iterations: usize,
    pub tolerance: f64,
    pub max_cutbacks: usize,
    pub form: StiffnessForm,
}

impl RomSolveOptions {
    /// Defaults with the model's own stiffness form.
    pub fn for_model(rom: &ReducedModel) -> Self {
        RomSolveOptions {
            steps: 1,
            max_iterations: 40,
            tolerance: 1e-10,
            max_cutbacks: 10,
            form: rom.stiffness_form,
        }
    }
}

/// A ROM static solution.
#[derive(Debug, Clone)]
pub struct RomSolution {
    pub q: Vec<f64>,
    /// Field rows (see [`ReducedModel`]).
    pub field: Vec<f64>,
    pub iterations: usize,
}

/// Why a ROM solve stopped.
#[derive(Debug, thiserror::Error)]
pub enum RomSolveError {
    #[error(
        "ROM static solve did not converge at load factor {load_factor:.4} after {iterations} iterations (residual {residual:.3e})"
    )]
    DidNotConverge {
        load_factor: f64,
        iterations: usize,
        residual: f64,
    },
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Solve `omega^2 q + G(q) = Q(q)` for the dead load `load` and reconstruct the field of every
/// grid and mass point.
pub fn solve_static(
    rom: &ReducedModel,
    load: &RomLoad,
    opt: &RomSolveOptions,
) -> Result<RomSolution, RomSolveError> {
    let (q, iterations) = solve_modal(rom, load, opt)?;
    let field = rom.displacement(&q);
    Ok(RomSolution {
        q,
        field,
        iterations,
    })
}

/// The modal part of [`solve_static`]: the coordinates `q` and the Newton iterations used.
pub fn solve_modal(
    rom: &ReducedModel,
    load: &RomLoad,
    opt: &RomSolveOptions,
) -> Result<(Vec<f64>, usize), RomSolveError> {
    let m = rom.m();
    let prepared = rom.prepare_load(load);
    let mut q = vec![0.0; m];
    let mut lambda = 0.0;
    let mut dl = 1.0 / opt.steps.max(1) as f64;
    let mut cutbacks = 0;
    let mut total_iter = 0;
    let (q0, _) = rom.generalized_force(&prepared, &q);
    let qref = norm(&q0).max(1e-300);
    // Linear response to the whole load: the predictor of the first increment.
    let q_linear: Vec<f64> = (0..m).map(|p| q0[p] / rom.modes[p].omega2).collect();
    while lambda < 1.0 {
        let target = (lambda + dl).min(1.0);
        // Predictor: the converged state, or the linear response for the first increment.
        let mut trial: Vec<f64> = if lambda == 0.0 {
            q_linear.iter().map(|v| v * target).collect()
        } else {
            q.clone()
        };
        let mut converged = false;
        let mut last_res = f64::INFINITY;
        for _ in 0..opt.max_iterations {
            let (k, kj) = rom.elastic_force(&trial, opt.form);
            let (qf, qj) = rom.generalized_force(&prepared, &trial);
            let r: Vec<f64> = (0..m).map(|p| k[p] - target * qf[p]).collect();
            let res = norm(&r) / qref;
            let jac = Mat::<f64>::from_fn(m, m, |i, j| kj[i * m + j] - target * qj[i * m + j]);
            let rhs = Mat::<f64>::from_fn(m, 1, |i, _| -r[i]);
            let dq = jac.partial_piv_lu().solve(&rhs);
            let mut dn = 0.0;
            for p in 0..m {
                if !dq[(p, 0)].is_finite() {
                    dn = f64::INFINITY;
                    break;
                }
                trial[p] += dq[(p, 0)];
                dn += dq[(p, 0)] * dq[(p, 0)];
            }
            total_iter += 1;
            last_res = res;
            if !dn.is_finite() || res > 1e6 {
                break;
            }
            if dn.sqrt() <= opt.tolerance * (1.0 + norm(&trial)) && res <= 1e-8 {
                converged = true;
                break;
            }
        }
        if converged {
            q = trial;
            lambda = target;
            cutbacks = 0;
            dl = (dl * 1.5).min(1.0);
        } else {
            cutbacks += 1;
            if cutbacks > opt.max_cutbacks {
                return Err(RomSolveError::DidNotConverge {
                    load_factor: target,
                    iterations: total_iter,
                    residual: last_res,
                });
            }
            dl *= 0.5;
        }
    }
    Ok((q, total_iter))
}
