//! The ROM validation driver: solve the held-out cases fully with the corotational solver (in
//! parallel, reporting progress per case), solve them with the ROM, and compare; the report keeps
//! both solutions per grid in the shape of `flexrom solve --json` (translations m, rotation
//! vectors rad, basic frame) with the error measures and timings.

use crate::fe::structure::Structure;
use crate::math::Vec3;
use crate::model::NodeIndex;
use crate::output::solution::{GridState, grid_states};
use crate::progress::Progress;
use crate::rom::design::{reference_length, tip_candidates};
use crate::rom::fit::rom_load;
use crate::rom::model::ReducedModel;
use crate::rom::solve::{RomSolveOptions, solve_static};
use crate::rom::validate::{
    ErrorMeasures, ValidateError, ValidationCase, error_measures, moving_tip,
};
use crate::statics::{SolverOptions, StaticSolution};
use serde::Serialize;
use std::collections::BTreeMap;

/// A solution in the shape of `flexrom solve --json`.
#[derive(Debug, Clone, Serialize)]
pub struct SolveOut {
    pub converged: bool,
    pub grids: BTreeMap<String, GridState>,
}

/// One compared case.
#[derive(Debug, Clone, Serialize)]
pub struct CaseReport {
    pub name: String,
    pub kind: &'static str,
    /// Tip displacement magnitude of the full solution (m).
    pub tip_deflection_m: f64,
    /// The same as a fraction of the free length.
    pub tip_deflection_fraction: f64,
    pub full: Option<SolveOut>,
    pub rom: Option<SolveOut>,
    pub error: Option<ErrorMeasures>,
    pub failure: Option<String>,
    /// Wall time of the full solve (s).
    pub full_seconds: f64,
    /// Wall time of the ROM solve (s).
    pub rom_seconds: f64,
}

/// Compare the ROM with a full solution of one case (`full` is the full solve's outcome, its
/// error as text). The tip is the tip candidate that moves most in the full solution; `length` is
/// the free length (m).
pub fn compare(
    s: &Structure,
    rom: &ReducedModel,
    case: &ValidationCase,
    full: Result<StaticSolution, String>,
    full_seconds: f64,
    length: f64,
    tips: &[NodeIndex],
) -> CaseReport {
    let t = std::time::Instant::now();
    let romsol = solve_static(rom, &rom_load(&case.load), &RomSolveOptions::for_model(rom));
    let rom_seconds = t.elapsed().as_secs_f64();
    let ng = s.model.grids.len();
    let mut rep = CaseReport {
        name: case.name.clone(),
        kind: case.kind,
        tip_deflection_m: 0.0,
        tip_deflection_fraction: 0.0,
        full: None,
        rom: None,
        error: None,
        failure: None,
        full_seconds,
        rom_seconds,
    };
    let full = match full {
        Ok(f) => f,
        Err(e) => {
            rep.failure = Some(format!("full solution: {e}"));
            return rep;
        }
    };
    let frot = full.rotation_vectors();
    let tip = moving_tip(&full, tips);
    rep.full = Some(SolveOut {
        converged: true,
        grids: grid_states(s.model, &full.translations, &frot),
    });
    rep.tip_deflection_m = full.translations[tip.0].norm();
    rep.tip_deflection_fraction = rep.tip_deflection_m / length;
    let romsol = match romsol {
        Ok(r) => r,
        Err(e) => {
            rep.failure = Some(format!("ROM solution: {e}"));
            return rep;
        }
    };
    let (rt, rr): (Vec<Vec3>, Vec<Vec3>) =
        (0..ng).map(|g| rom.grid_state(&romsol.field, g)).unzip();
    rep.rom = Some(SolveOut {
        converged: true,
        grids: grid_states(s.model, &rt, &rr),
    });
    rep.error = Some(error_measures(
        &full.translations,
        &rt,
        tip,
        rep.tip_deflection_m,
    ));
    rep
}

/// Solve the validation cases fully (in parallel, `progress` ticks per case) and compare each
/// with the ROM.
pub fn validate(
    s: &Structure,
    rom: &ReducedModel,
    cases: &[ValidationCase],
    options: &SolverOptions,
    progress: &dyn Progress,
) -> Result<Vec<CaseReport>, ValidateError> {
    use rayon::prelude::*;
    let (length, _) = reference_length(s).ok_or(ValidateError::Unclamped)?;
    let tips = tip_candidates(s);
    progress.set_length(cases.len() as u64);
    let fulls: Vec<(Result<StaticSolution, String>, f64)> = cases
        .par_iter()
        .map(|c| {
            let t = std::time::Instant::now();
            let r = crate::statics::solve(s, &c.load, options).map_err(|e| e.to_string());
            progress.inc(1);
            (r, t.elapsed().as_secs_f64())
        })
        .collect();
    Ok(cases
        .iter()
        .zip(fulls)
        .map(|(c, (f, t))| compare(s, rom, c, f, t, length, &tips))
        .collect())
}
