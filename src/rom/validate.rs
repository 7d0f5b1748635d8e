//! Validation of a reduced-order model against full nonlinear solutions of load cases it was
//! not fitted on: single modes at other amplitudes, a combination of four modes, a tip force,
//! uniform and elliptic distributed forces (vertical, +z basic) at several deflection levels,
//! and gravity. Errors are measured on the translations of every grid (m, basic frame). The
//! driver that solves the cases and writes the report is the application layer's
//! (`app::rom_validation`).

use super::design::{
    free_lengths, load_from_free_vector, modal_load, mode_amplitudes, reference_length,
};
use super::retained::RetainedModesOwned;
use crate::fe::assembly::{LinearSystem, expand_linear, load_vector};
use crate::fe::structure::Structure;
use crate::math::Vec3;
use crate::model::NodeIndex;
use crate::model::loads::LoadCase;
use crate::statics::StaticSolution;
use faer::linalg::solvers::Solve;
use serde::Serialize;

/// Why the validation cases cannot be formed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ValidateError {
    /// Nothing is constrained, so there is no clamp, free length or tip.
    #[error("the structure has no constraint: the ROM needs a clamped model")]
    Unclamped,
    /// The clamped stiffness has no Cholesky factorization.
    #[error("the stiffness matrix is not positive definite")]
    NotPositiveDefinite,
}

/// A validation case.
#[derive(Debug, Clone)]
pub struct ValidationCase {
    pub name: String,
    pub kind: &'static str,
    /// The series the case belongs to: cases of one family differ only in amplitude (e.g. "mode 1, +q",
    /// "tip force").
    pub family: String,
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

/// Linear tip deflection of a load (m) at `tip`.
fn linear_tip(
    s: &Structure,
    llt: &faer::sparse::linalg::solvers::Llt<usize, f64>,
    lc: &LoadCase,
    tip: NodeIndex,
) -> f64 {
    let f = load_vector(s, lc);
    let b = faer::Col::<f64>::from_fn(s.n_free(), |i| f[i]);
    let x = llt.solve(&b);
    let xv: Vec<f64> = (0..s.n_free()).map(|i| x[i]).collect();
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
    let mut f = vec![0.0; s.n_free()];
    for g in 0..ng {
        if trib[g] == 0.0 {
            continue;
        }
        let d = free[g];
        let w = weight((d / length).min(1.0)) * trib[g];
        s.dofs().scatter(
            NodeIndex(g),
            [Vec3::new(0.0, 0.0, w), Vec3::zeros()],
            &mut f,
        );
    }
    load_from_free_vector(s, &f)
}

/// The rotation limit (rad) of the reference amplitudes of the held-out single-mode cases (with 40 % of the free
/// length): "mode 1 at 0.9" is 0.9 of the amplitude [`mode_amplitudes`] gives with it. Kept at 0.6 rad, the fit
/// design's earlier default, so the held-out cases stay the same whatever the fit's own limit is.
pub const HELD_OUT_ROTATION_RAD: f64 = 0.6;

/// The held-out cases for a model with the given retained modes.
pub fn held_out_cases(
    s: &Structure,
    sys: &LinearSystem,
    retained: &RetainedModesOwned,
    levels: &[f64],
) -> Result<Vec<ValidationCase>, ValidateError> {
    let (length, tip) = reference_length(s).ok_or(ValidateError::Unclamped)?;
    let llt = sys
        .stiffness
        .sp_cholesky(faer::Side::Lower)
        .map_err(|_| ValidateError::NotPositiveDefinite)?;
    let r = retained.as_ref();
    let m = r.columns.len();
    let mut out = Vec::new();
    let amp = mode_amplitudes(s, &r, 0.4 * length, HELD_OUT_ROTATION_RAD);
    // both signs: the response to a mode-shaped load is not odd in the load (a wing bent up is not the mirror
    // image of one bent down once its pods, dihedral and offsets count)
    for p in 0..m.min(2) {
        for sign in [1.0, -1.0] {
            for lev in [0.6, 0.9] {
                let mut c = vec![0.0; m];
                c[p] = sign * lev * amp[p];
                let mode = r.columns[p] + 1;
                let signed = if sign > 0.0 { "+" } else { "-" };
                out.push(ValidationCase {
                    name: format!("mode {mode} at {signed}{lev}"),
                    kind: "mode amplitude",
                    family: format!("mode {mode}, {signed}q"),
                    load: modal_load(s, sys, &r, &c),
                });
            }
        }
    }
    if m >= 4 {
        let c: Vec<f64> = (0..m)
            .map(|p| if p < 4 { 0.35 * amp[p] } else { 0.0 })
            .collect();
        out.push(ValidationCase {
            name: "modes 1-4 together".into(),
            kind: "mode combination",
            family: "modes 1-4 together".into(),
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
                family: name.to_string(),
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
        family: "gravity".into(),
        load: LoadCase {
            nodal: vec![],
            gravity: Vec3::new(0.0, 0.0, -9.80665),
        },
    });
    Ok(out)
}

/// The tip of a full solution: the candidate of `tips` that moves most (grid 0 without
/// candidates).
pub fn moving_tip(full: &StaticSolution, tips: &[NodeIndex]) -> NodeIndex {
    tips.iter()
        .copied()
        .max_by(|a, b| {
            full.translations[a.0]
                .norm()
                .total_cmp(&full.translations[b.0].norm())
        })
        .unwrap_or(NodeIndex(0))
}

/// Errors of the ROM's grid translations `rom` against the full solution's `full` (m, basic):
/// at `tip` relative to the full tip deflection `tip_deflection_m`, and the RMS and largest over the
/// grids relative to the largest full grid displacement.
pub fn error_measures(
    full: &[Vec3],
    rom: &[Vec3],
    tip: NodeIndex,
    tip_deflection_m: f64,
) -> ErrorMeasures {
    let ng = full.len();
    let umax = full
        .iter()
        .map(|u| u.norm())
        .fold(0.0, f64::max)
        .max(1e-300);
    let diffs: Vec<f64> = (0..ng).map(|g| (rom[g] - full[g]).norm()).collect();
    let rms = (diffs.iter().map(|d| d * d).sum::<f64>() / ng as f64).sqrt();
    ErrorMeasures {
        tip_relative: diffs[tip.0] / tip_deflection_m.max(1e-300),
        field_rms_relative: rms / umax,
        field_max_relative: diffs.iter().copied().fold(0.0, f64::max) / umax,
    }
}
