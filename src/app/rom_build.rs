//! The ROM build driver: design the load cases of the fit, solve them with the corotational
//! solver in parallel (reporting progress per case), leave out the ones that fail, fit, and
//! complete the provenance. The computations are the library's ([`crate::rom::design`],
//! [`crate::rom::fit`]); this module orders them and keeps the record of the run. [`fit_solved`]
//! fits cases solved elsewhere (the tasks of a Slurm job array, `crate::app::rom_fit_tasks`).

use crate::fe::assembly::LinearSystem;
use crate::fe::structure::Structure;
use crate::progress::Progress;
use crate::rom::design::{
    DesignOptions, DesignedCase, SolvedCase, design, reference_length, solve_cases,
};
use crate::rom::fit::{FitCase, FitError, fit};
use crate::rom::model::{Provenance, ReducedModel, StiffnessForm};
use crate::rom::monomials::Monomials;
use crate::rom::retained::RetainedModes;
use crate::statics::SolverOptions;

/// What [`build`] did besides the fit.
#[derive(Debug, Clone)]
pub struct BuildSummary {
    pub cases_designed: usize,
    /// Cases that did not converge: (name, reason); they are left out of the fit.
    pub failures: Vec<(String, String)>,
    /// Largest displacement of the tip grid among the fitted cases (m).
    pub max_tip_deflection_m: f64,
    /// Wall time of the corotational solves (s).
    pub solve_seconds: f64,
    /// Wall time of the least-squares fit (s).
    pub fit_seconds: f64,
}

/// The load cases of the fit of `retained`: [`design`] with half as many cases again as the fit's monomials.
pub fn design_cases(
    s: &Structure,
    sys: &LinearSystem,
    retained: &RetainedModes,
    design_options: &DesignOptions,
) -> Vec<DesignedCase> {
    let m = retained.columns.len();
    let need = Monomials::new(m, 2..=4, 3).len();
    design(s, sys, retained, design_options, need + need / 2)
}

/// The whole fit: design the load cases, solve them with the corotational solver in parallel
/// (`progress` ticks per case), leave out the ones that fail, and fit. `provenance` is completed
/// with the case counts and the largest tip deflection.
#[allow(clippy::too_many_arguments)]
pub fn build(
    s: &Structure,
    sys: &LinearSystem,
    retained: &RetainedModes,
    design_options: &DesignOptions,
    solver: &SolverOptions,
    provenance: Provenance,
    form: StiffnessForm,
    progress: &dyn Progress,
) -> Result<(ReducedModel, BuildSummary), FitError> {
    let cases = design_cases(s, sys, retained, design_options);
    progress.set_length(cases.len() as u64);
    let t = std::time::Instant::now();
    let with_response = design_options.tangent_weight > 0.0;
    let sols = solve_cases(s, sys, retained, &cases, solver, with_response, progress)
        .into_iter()
        .map(|r| r.map_err(|e| e.to_string()))
        .collect();
    let solve_seconds = t.elapsed().as_secs_f64();
    fit_solved(
        s,
        sys,
        retained,
        design_options,
        &cases,
        sols,
        solve_seconds,
        provenance,
        form,
    )
}

/// The fit of the solved `cases` (`sols[k]` the solution of `cases[k]`, or why its solve failed: such cases are
/// left out), whichever way they were solved (in this process or as the tasks of a Slurm job array);
/// `solve_seconds` is the wall time of the solves. `provenance` is completed with the case counts and the
/// largest tip deflection.
#[allow(clippy::too_many_arguments)]
pub fn fit_solved(
    s: &Structure,
    sys: &LinearSystem,
    retained: &RetainedModes,
    design_options: &DesignOptions,
    cases: &[DesignedCase],
    sols: Vec<Result<SolvedCase, String>>,
    solve_seconds: f64,
    mut provenance: Provenance,
    form: StiffnessForm,
) -> Result<(ReducedModel, BuildSummary), FitError> {
    let tip = reference_length(s).map(|r| r.1);
    let mut fit_cases = Vec::with_capacity(cases.len());
    let mut failures = Vec::new();
    let mut max_tip: f64 = 0.0;
    for (c, r) in cases.iter().zip(sols) {
        match r {
            Ok((solution, modal_response)) => {
                if let Some(tip) = tip {
                    max_tip = max_tip.max(solution.translations[tip.0].norm());
                }
                fit_cases.push(FitCase {
                    load: c.load.clone(),
                    solution,
                    modal_response,
                });
            }
            Err(e) => failures.push((c.name.clone(), e)),
        }
    }
    provenance.load_cases_solved = cases.len();
    provenance.load_cases_used = fit_cases.len();
    provenance.max_tip_deflection_m = max_tip;
    let t = std::time::Instant::now();
    provenance.tangent_weight = design_options.tangent_weight;
    let mut rom = fit(
        s,
        sys,
        retained,
        &fit_cases,
        provenance,
        form,
        design_options.tangent_weight,
    )?;
    if !failures.is_empty() {
        rom.fit.notes.push(format!(
            "{} of {} load cases did not converge and were left out",
            failures.len(),
            cases.len()
        ));
    }
    let fit_seconds = t.elapsed().as_secs_f64();
    Ok((
        rom,
        BuildSummary {
            cases_designed: cases.len(),
            failures,
            max_tip_deflection_m: max_tip,
            solve_seconds,
            fit_seconds,
        },
    ))
}
