//! The ROM validation driver: solve the held-out cases fully with the corotational solver (in
//! parallel, reporting progress per case), solve them with the ROM, and compare; the report keeps
//! both solutions per grid in the shape of `flexrom solve --json` (translations m, rotation
//! vectors rad, basic frame) with the error measures and timings, and says whether each is good:
//! a [`Verdict`] against the thresholds [`TIP_ERROR_BANDS`], and a [`ValidationSummary`] of the
//! cases and the free-flight check together.

use crate::app::free_flight_check::{FREE_FLIGHT_THRESHOLD, FreeFlight};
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

/// The accuracy a ROM is held to on the held-out cases: (largest tip deflection as a fraction of the
/// free length, largest relative tip error): 1 % up to 15 % of the free length, 2 % up to 40 % (the range
/// the default fit design covers, [`crate::rom::design::DesignOptions`]), 3 % beyond (extrapolation).
pub const TIP_ERROR_BANDS: [(f64, f64); 3] = [(0.15, 0.01), (0.40, 0.02), (f64::INFINITY, 0.03)];

/// The tip-error threshold of a case deflecting `fraction` of the free length ([`TIP_ERROR_BANDS`]).
pub fn tip_error_threshold(fraction: f64) -> f64 {
    TIP_ERROR_BANDS
        .iter()
        .find(|(upto, _)| fraction <= *upto)
        .map_or(TIP_ERROR_BANDS[TIP_ERROR_BANDS.len() - 1].1, |b| b.1)
}

/// The bands of [`TIP_ERROR_BANDS`] in words: "at most 1 % up to 15 % of the free length, 2 % up to 40 %, 3 %
/// beyond".
pub fn tip_error_bands_text() -> String {
    let mut parts = Vec::new();
    for (k, (upto, err)) in TIP_ERROR_BANDS.iter().enumerate() {
        let e = 100.0 * err;
        parts.push(if upto.is_infinite() {
            format!("{e:.0} % beyond")
        } else if k == 0 {
            format!(
                "at most {e:.0} % up to {:.0} % of the free length",
                100.0 * upto
            )
        } else {
            format!("{e:.0} % up to {:.0} %", 100.0 * upto)
        });
    }
    parts.join(", ")
}

/// Whether a compared quantity is good.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Within its threshold.
    Pass,
    /// Beyond its threshold: the ROM is less accurate here than it is held to be.
    Warn,
    /// A solution failed, so there is nothing to compare.
    Failed,
    /// A free-flight mode above the band of the retained clamped modes: the ROM cannot represent it,
    /// so its difference says nothing about the fit (not counted in the summary's verdict).
    NotRepresented,
}

impl Verdict {
    /// The word of the text report.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Pass => "pass",
            Verdict::Warn => "WARN",
            Verdict::Failed => "FAILED",
            Verdict::NotRepresented => "not represented",
        }
    }
}

/// The validation in one line: counts of the verdicts and the overall one (pass only when every case
/// and every represented free-flight mode passes).
#[derive(Debug, Clone, Serialize)]
pub struct ValidationSummary {
    pub verdict: Verdict,
    pub cases: usize,
    pub cases_pass: usize,
    pub cases_warn: usize,
    pub cases_failed: usize,
    pub free_flight_modes_pass: usize,
    pub free_flight_modes_warn: usize,
    pub free_flight_modes_not_represented: usize,
    /// The thresholds, in words.
    pub thresholds: String,
    /// The line the text report and the plot title print.
    pub text: String,
}

/// The summary of `cases` and the free-flight check `ff`.
pub fn summary(cases: &[CaseReport], ff: &FreeFlight) -> ValidationSummary {
    let count = |v: Verdict| cases.iter().filter(|c| c.verdict == v).count();
    let modes = |v: Verdict| ff.modes.iter().filter(|m| m.verdict == v).count();
    let (pass, warn, failed) = (
        count(Verdict::Pass),
        count(Verdict::Warn),
        count(Verdict::Failed),
    );
    let (mpass, mwarn, mnot) = (
        modes(Verdict::Pass),
        modes(Verdict::Warn),
        modes(Verdict::NotRepresented),
    );
    let verdict = if failed > 0 {
        Verdict::Failed
    } else if warn + mwarn > 0 {
        Verdict::Warn
    } else {
        Verdict::Pass
    };
    let thresholds = format!(
        "tip error {}; free-flight frequencies within {:.0} % of the full model",
        tip_error_bands_text(),
        100.0 * FREE_FLIGHT_THRESHOLD
    );
    let mut text = format!(
        "{}: {pass} of {} cases within the thresholds",
        verdict.label(),
        cases.len()
    );
    if warn > 0 {
        text += &format!(", {warn} beyond");
    }
    if failed > 0 {
        text += &format!(", {failed} failed");
    }
    if mpass + mwarn > 0 {
        text += &format!("; free flight: {mpass} of {} modes within", mpass + mwarn);
    } else if mnot > 0 {
        text += "; free flight: no mode within the retained band";
    }
    if mnot > 0 {
        text += &format!(", {mnot} above it (not represented, not judged)");
    }
    ValidationSummary {
        verdict,
        cases: cases.len(),
        cases_pass: pass,
        cases_warn: warn,
        cases_failed: failed,
        free_flight_modes_pass: mpass,
        free_flight_modes_warn: mwarn,
        free_flight_modes_not_represented: mnot,
        thresholds,
        text,
    }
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
    /// The series of the case in the plot (see [`ValidationCase::family`]).
    pub family: String,
    /// The largest relative tip error allowed at this deflection ([`tip_error_threshold`]).
    pub tip_error_threshold: f64,
    /// The tip error against the threshold.
    pub verdict: Verdict,
    /// Wall time of the full solve (s); printed as the speed-up, not written to the JSON (a rerun must not
    /// change the file).
    #[serde(skip)]
    pub full_seconds: f64,
    /// Wall time of the ROM solve (s), likewise.
    #[serde(skip)]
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
        family: case.family.clone(),
        tip_error_threshold: 0.0,
        verdict: Verdict::Failed,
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
    let error = error_measures(&full.translations, &rt, tip, rep.tip_deflection_m);
    rep.tip_error_threshold = tip_error_threshold(rep.tip_deflection_fraction);
    rep.verdict = if error.tip_relative <= rep.tip_error_threshold {
        Verdict::Pass
    } else {
        Verdict::Warn
    };
    rep.error = Some(error);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds_follow_the_deflection_bands() {
        assert_eq!(tip_error_threshold(0.1), 0.01);
        assert_eq!(tip_error_threshold(0.15), 0.01);
        assert_eq!(tip_error_threshold(0.3), 0.02);
        assert_eq!(tip_error_threshold(0.4), 0.02);
        assert_eq!(tip_error_threshold(0.45), 0.03);
        assert_eq!(
            tip_error_bands_text(),
            "at most 1 % up to 15 % of the free length, 2 % up to 40 %, 3 % beyond"
        );
    }
}
