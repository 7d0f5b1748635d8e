//! Newton-Raphson with load control: increments of the load factor towards a sequence of
//! targets, automatic cutback (halving) of an increment that does not converge or diverges, and
//! re-growth (doubling, up to the increment asked for) after converged increments. Each
//! increment starts from the secant extrapolation of the last one (translations linearly,
//! rotations along the geodesic), which saves the iterations that load control from the last
//! equilibrium spends on the spurious stretching of its linear predictor.
//!
//! Convergence of an increment: the relative residual `|r| / |lambda f_ext|` falls to the
//! tolerance, or the last correction is below the tolerance relative to the configuration
//! (`max(|u| / L, |psi|)`, `L` the size of the structure) while the residual is below the square
//! root of the tolerance, or the residual has stopped falling (less than halved by the last
//! iteration) below the estimate of its round-off floor ([`System::residual_floor`]). The last
//! two tests accept states whose residual sits at the round-off floor of stiff or finely meshed
//! structures (forces of order `eps EI / l0^2` per element); the guards keep them from accepting
//! an iteration that stalls above it.

use super::state::State;
use super::system::{Evaluation, System};
use super::{SolverOptions, StaticsError, StepRecord};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::lu::{LuSymbolicParams, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::{Conj, MatMut, Par};

/// Why one increment failed.
#[derive(Debug, Clone)]
struct Failure {
    iterations: usize,
    residual: f64,
    singular: bool,
}

/// Sparse LU of the tangent of a [`System`] with the symbolic analysis done once and the numeric storage reused
/// (also for the full-order aeroelastic Newton, which solves several right-hand sides per factorization).
pub struct Solver {
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    scratch: MemBuffer,
    par: Par,
}

impl Solver {
    /// The symbolic analysis of the tangent pattern of `system`.
    pub fn new(system: &System) -> Result<Self, StaticsError> {
        let symbolic =
            factorize_symbolic_lu(system.pattern().as_ref(), LuSymbolicParams::default())
                .map_err(|_| StaticsError::Singular { load_factor: 0.0 })?;
        // inside someone else's parallel loop (e.g. many solves at once) factor sequentially
        let par = if rayon::current_thread_index().is_some() {
            Par::Seq
        } else {
            Par::rayon(0)
        };
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_lu_scratch::<f64>(par, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, par),
        ]);
        Ok(Solver {
            symbolic,
            numeric: NumericLu::new(),
            scratch: MemBuffer::new(req),
            par,
        })
    }

    /// Solve `K dx = rhs` in place; false when the factorization fails or the result is not finite.
    fn solve(&mut self, system: &System, ev: &Evaluation, rhs: &mut [f64]) -> bool {
        self.solve_columns(system, ev, rhs, 1)
    }

    /// Solve `K X = B` in place for the `ncols` columns of `rhs` (column-major, `n_free` rows each) with the tangent
    /// of `ev` factored once; false when the factorization fails or the result is not finite.
    pub fn solve_columns(
        &mut self,
        system: &System,
        ev: &Evaluation,
        rhs: &mut [f64],
        ncols: usize,
    ) -> bool {
        if ncols > 1 {
            let req = StackReq::any_of(&[
                self.symbolic
                    .factorize_numeric_lu_scratch::<f64>(self.par, Default::default()),
                self.symbolic.solve_in_place_scratch::<f64>(ncols, self.par),
            ]);
            if req.size_bytes() > self.scratch.len() {
                self.scratch = MemBuffer::new(req);
            }
        }
        let stack = MemStack::new(&mut self.scratch);
        let lu = match self.symbolic.factorize_numeric_lu(
            &mut self.numeric,
            system.tangent(ev),
            self.par,
            stack,
            Default::default(),
        ) {
            Ok(lu) => lu,
            Err(_) => return false,
        };
        let n = rhs.len() / ncols.max(1);
        let stack = MemStack::new(&mut self.scratch);
        lu.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, ncols.max(1)),
            self.par,
            stack,
        );
        rhs.iter().all(|v| v.is_finite())
    }
}

/// Drive the solution through the load-factor `targets` (increasing, the last normally 1).
/// Returns the final configuration and one record per converged increment.
pub fn run(
    system: &System,
    options: &SolverOptions,
    targets: &[f64],
) -> Result<(State, Vec<StepRecord>), StaticsError> {
    let s = system.structure;
    let mut solver = Solver::new(system)?;
    let mut ev = Evaluation::default();
    let mut state = State::reference(s);
    let mut records: Vec<StepRecord> = Vec::new();
    let mut lambda = 0.0;
    // the converged state before the current one, for the secant predictor
    let mut previous: Option<(State, f64)> = None;
    for &target in targets {
        let full = target - lambda;
        if !(full > 0.0) {
            continue;
        }
        let mut dl = full;
        let mut cutbacks = 0;
        while lambda < target {
            let mut trial = lambda + dl;
            if trial > target || target - trial <= 1e-12 * full {
                trial = target;
            }
            // predictor: secant extrapolation of the last converged increment (not beyond twice
            // its length), else the last converged state
            let mut next = match &previous {
                Some((p, lp)) if lambda > *lp => {
                    state.extrapolate(p, ((trial - lambda) / (lambda - lp)).min(2.0))
                }
                _ => state.clone(),
            };
            match increment(system, &mut solver, &mut ev, &mut next, trial, options) {
                Ok(record) => {
                    let easy = record.iterations <= (options.max_iterations / 3).max(2);
                    records.push(record);
                    previous = Some((std::mem::replace(&mut state, next), lambda));
                    lambda = trial;
                    cutbacks = 0;
                    if easy && dl < full {
                        dl = (2.0 * dl).min(full);
                    }
                }
                Err(f) => {
                    if f.singular && records.is_empty() && f.iterations == 0 {
                        return Err(StaticsError::Singular {
                            load_factor: lambda,
                        });
                    }
                    cutbacks += 1;
                    if cutbacks > options.max_cutbacks {
                        return Err(StaticsError::DidNotConverge {
                            load_step: records.len() + 1,
                            load_factor: trial,
                            iterations: f.iterations,
                            residual: f.residual,
                        });
                    }
                    dl *= 0.5;
                }
            }
        }
    }
    Ok((state, records))
}

/// Newton iterations at the load factor `lambda` from `state` (updated in place).
fn increment(
    system: &System,
    solver: &mut Solver,
    ev: &mut Evaluation,
    state: &mut State,
    lambda: f64,
    options: &SolverOptions,
) -> Result<StepRecord, Failure> {
    let tol = options.tolerance;
    let mut residuals = Vec::new();
    let mut corrections = Vec::new();
    let mut last_correction = f64::INFINITY;
    let mut rises = 0;
    let mut rhs = Vec::new();
    for it in 0..=options.max_iterations {
        if system.evaluate(state, lambda, ev).is_err() {
            return Err(Failure {
                iterations: it,
                residual: f64::INFINITY,
                singular: false,
            });
        }
        let norm = ev.residual.iter().map(|v| v * v).sum::<f64>().sqrt();
        let res = if ev.load_norm > 0.0 {
            norm / ev.load_norm
        } else {
            norm
        };
        if !res.is_finite() {
            return Err(Failure {
                iterations: it,
                residual: res,
                singular: false,
            });
        }
        if let Some(&prev) = residuals.last() {
            rises = if res > prev { rises + 1 } else { 0 };
        }
        residuals.push(res);
        // at the round-off floor: the residual no longer halves and is below the floor estimate
        let stalled = residuals.len() >= 2 && res > 0.5 * residuals[residuals.len() - 2];
        let at_floor = stalled && norm <= system.residual_floor;
        if res <= tol || at_floor || (last_correction <= tol && res <= tol.sqrt()) {
            return Ok(StepRecord {
                load_factor: lambda,
                iterations: it,
                residuals,
                corrections,
            });
        }
        // diverging: the residual grew three times in a row, or far above where it started
        if it == options.max_iterations || rises >= 3 || res > 1e10 * residuals[0] {
            return Err(Failure {
                iterations: it,
                residual: res,
                singular: false,
            });
        }
        rhs.clear();
        rhs.extend(ev.residual.iter().map(|v| -v));
        if !solver.solve(system, ev, &mut rhs) {
            return Err(Failure {
                iterations: it,
                residual: res,
                singular: true,
            });
        }
        let step = state.apply_increment(system.structure, &rhs, system.length);
        let size = state.size(system.length);
        last_correction = if size > 0.0 { step / size } else { step };
        corrections.push(last_correction);
    }
    unreachable_failure(options)
}

fn unreachable_failure(options: &SolverOptions) -> Result<StepRecord, Failure> {
    // the loop above returns at `it == max_iterations` at the latest
    Err(Failure {
        iterations: options.max_iterations,
        residual: f64::INFINITY,
        singular: false,
    })
}
