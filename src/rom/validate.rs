//! Validation of a reduced-order model against full nonlinear solutions of load cases it was
//! not fitted on: single modes at other amplitudes, a combination of four modes, a tip force,
//! uniform and elliptic distributed forces (vertical, +z basic) at several deflection levels,
//! and gravity. Errors are measured on the translations of every grid.

use super::design::{
    RetainedModesOwned, free_lengths, load_from_free_vector, modal_load, mode_amplitudes,
    reference_length, tip_candidates,
};
use super::fit::rom_load;
use super::model::ReducedModel;
use super::solve::{RomSolveOptions, solve_static};
use crate::fe::assembly::{LinearSystem, expand_linear, load_vector};
use crate::fe::structure::Structure;
use crate::math::Vec3;
use crate::model::NodeIndex;
use crate::model::loads::LoadCase;
use crate::output::solution::{GridState, grid_states};
use crate::statics::{SolverOptions, StaticSolution};
use faer::linalg::solvers::Solve;
use serde::Serialize;
use std::collections::BTreeMap;

/// A validation case.
#[derive(Debug, Clone)]
pub struct ValidationCase {
    pub name: String,
    pub kind: &'static str,
    pub load: LoadCase,
}

/// Errors of the ROM against the full solution (relative to the full solution's tip
/// displacement or largest grid displacement).
#[derive(Debug, Clone, Serialize)]
pub struct ErrorMeasures {
    pub tip_relative: f64,
    pub field_rms_relative: f64,
    pub field_max_relative: f64,
}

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
    pub full_seconds: f64,
    pub rom_seconds: f64,
}

/// Linear tip deflection of a load (m) at `tip`.
fn linear_tip(
    s: &Structure,
    llt: &faer::sparse::linalg::solvers::Llt<usize, f64>,
    lc: &LoadCase,
    tip: NodeIndex,
) -> f64 {
    let f = load_vector(s, lc);
    let b = faer::Col::<f64>::from_fn(s.n_free, |i| f[i]);
    let x = llt.solve(&b);
    let xv: Vec<f64> = (0..s.n_free).map(|i| x[i]).collect();
    expand_linear(s, &xv)[tip.0][0].norm()
}

/// Vertical nodal forces proportional to `weight(distance from clamp / length)` times each
/// grid's tributary beam length.
fn distributed(s: &Structure, length: f64, weight: impl Fn(f64) -> f64) -> LoadCase {
    let ng = s.model.grids.len();
    let mut trib = vec![0.0; ng];
    for b in &s.beams {
        let l = b.element.length();
        trib[b.nodes[0].0] += 0.5 * l;
        trib[b.nodes[1].0] += 0.5 * l;
    }
    let Some(free) = free_lengths(s) else {
        return LoadCase::default();
    };
    let mut f = vec![0.0; s.n_free];
    for g in 0..ng {
        if trib[g] == 0.0 {
            continue;
        }
        let d = free[g];
        let w = weight((d / length).min(1.0)) * trib[g];
        let fz = s.frame[g].transpose() * Vec3::new(0.0, 0.0, w);
        for k in 0..3 {
            if let Some(i) = s.dof[g][k] {
                f[i] += fz[k];
            }
        }
    }
    load_from_free_vector(s, &f)
}

/// The held-out cases for a model with the given retained modes.
pub fn held_out_cases(
    s: &Structure,
    sys: &LinearSystem,
    retained: &RetainedModesOwned,
    levels: &[f64],
) -> Result<Vec<ValidationCase>, String> {
    let (length, tip) = reference_length(s)
        .ok_or("the structure has no constraint: the ROM needs a clamped model")?;
    let llt = sys
        .stiffness
        .sp_cholesky(faer::Side::Lower)
        .map_err(|_| "the stiffness matrix is not positive definite".to_string())?;
    let r = retained.as_ref();
    let m = r.columns.len();
    let mut out = Vec::new();
    let amp = mode_amplitudes(s, &r, 0.4 * length, 0.6);
    for p in 0..m.min(2) {
        for lev in [0.6, 0.9] {
            let mut c = vec![0.0; m];
            c[p] = lev * amp[p];
            out.push(ValidationCase {
                name: format!("mode {} at {lev}", r.columns[p] + 1),
                kind: "mode amplitude",
                load: modal_load(s, sys, &r, &c),
            });
        }
    }
    if m >= 4 {
        let c: Vec<f64> = (0..m)
            .map(|p| if p < 4 { 0.35 * amp[p] } else { 0.0 })
            .collect();
        out.push(ValidationCase {
            name: "modes 1-4 together".into(),
            kind: "mode combination",
            load: modal_load(s, sys, &r, &c),
        });
    }
    let mut scaled = |name: &str, kind: &'static str, base: LoadCase| {
        let lin = linear_tip(s, &llt, &base, tip);
        if lin <= 0.0 {
            return;
        }
        for &lev in levels {
            out.push(ValidationCase {
                name: format!("{name} at {lev} of the free length"),
                kind,
                load: base.scaled(lev * length / lin),
            });
        }
    };
    // A unit upward force at the tip grid (carried grids pass it to their master).
    let tip_load = LoadCase {
        nodal: vec![crate::model::loads::NodalLoad {
            node: tip,
            force: Vec3::new(0.0, 0.0, 1.0),
            moment: Vec3::zeros(),
        }],
        gravity: Vec3::zeros(),
    };
    scaled("tip force", "tip force", tip_load);
    scaled("uniform load", "uniform", distributed(s, length, |_| 1.0));
    scaled(
        "elliptic load",
        "elliptic",
        distributed(s, length, |x| (1.0 - x * x).max(0.0).sqrt()),
    );
    out.push(ValidationCase {
        name: "gravity 1 g".into(),
        kind: "gravity",
        load: LoadCase {
            nodal: vec![],
            gravity: Vec3::new(0.0, 0.0, -9.80665),
        },
    });
    Ok(out)
}

/// Compare the ROM with a full solution of one case. The tip is the tip candidate that moves
/// most in the full solution.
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
    let tip = tips
        .iter()
        .copied()
        .max_by(|a, b| {
            full.translations[a.0]
                .norm()
                .total_cmp(&full.translations[b.0].norm())
        })
        .unwrap_or(NodeIndex(0));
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
    let umax = full
        .translations
        .iter()
        .map(|u| u.norm())
        .fold(0.0, f64::max)
        .max(1e-300);
    let diffs: Vec<f64> = (0..ng)
        .map(|g| (rt[g] - full.translations[g]).norm())
        .collect();
    let rms = (diffs.iter().map(|d| d * d).sum::<f64>() / ng as f64).sqrt();
    rep.error = Some(ErrorMeasures {
        tip_relative: diffs[tip.0] / rep.tip_deflection_m.max(1e-300),
        field_rms_relative: rms / umax,
        field_max_relative: diffs.iter().copied().fold(0.0, f64::max) / umax,
    });
    rep
}

/// Solve the validation cases fully (in parallel) and compare each with the ROM.
pub fn validate(
    s: &Structure,
    rom: &ReducedModel,
    cases: &[ValidationCase],
    options: &SolverOptions,
    progress: &indicatif::ProgressBar,
) -> Result<Vec<CaseReport>, String> {
    use rayon::prelude::*;
    let (length, _) = reference_length(s).ok_or("the structure has no constraint")?;
    let tips = tip_candidates(s);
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
