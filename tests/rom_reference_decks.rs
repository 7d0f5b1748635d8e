//! ROM validation on the reference decks of `../shared/` (the 16 m wing and the X-HALE, both
//! clamped): held-out load cases (other amplitudes and mode combinations, tip force, uniform
//! and elliptic loads at 10 to 40 % of the free length, gravity) solved with the corotational solver and
//! the ROM. Required: the ROM report's tip-error bands (`tip_error_threshold`): 1 % up to 15 % of the free
//! length, 2 % up to 40 % ([`REQUIRED_UP_TO`]), which covers every case here (the single-mode cases at 0.9
//! of their design amplitude deflect 33 to 34 %, gravity on the X-HALE 39 %). Cases beyond 40 % would be held
//! only to [`BEYOND_REQUIRED`], a guard against a breakdown. With the cubic stiffness tensors the X-HALE's
//! single-mode cases bent up at 0.9 were off by 3.1 and 3.3 % (bent down 0.8 and 0.9 %); the quartic tensors
//! (`rom::fit`) bring them to 0.27 and 0.22 %. The largest error left is the 16 m wing's tip force at 40 %
//! (34 % deflection): 1.7 %, with the fit design reaching 40 % (rotation limit 0.8 rad; at 0.6 rad the wing's
//! first mode stopped short and this case, extrapolated, was 2.1 %). The fitted ROM's mass points, flying free, must also reproduce the
//! first two free-free frequencies of the full model from above (Rayleigh-Ritz), within bounds that are the
//! figures quoted with a margin of 2 to 3:
//! * X-HALE: the README's first mode, 0.95919 Hz against 0.95918 Hz, is a relative excess of at most 2.1e-5 in
//!   its five digits (8e-6 here; the second mode 5e-6): bound 5e-5 for both;
//! * 16 m wing (no README figure): 3.0e-4 and 1.9e-3 here, bounds 1e-3 and 5e-3.

use flexrom::app::rom_validation::{tip_error_threshold, validate};
use flexrom::fe::assembly::assemble;
use flexrom::fe::modes::lowest_modes;
use flexrom::fe::structure::{Structure, StructureOptions};
use flexrom::model::Model;
use flexrom::rom::model::{Provenance, StiffnessForm};
use flexrom::rom::retained::RetainedModesOwned;
use flexrom::rom::validate::held_out_cases;
use flexrom::statics::SolverOptions;
use std::path::PathBuf;

mod rom_common;

/// The largest deflection, as a fraction of the free length, that the accuracy requirement covers.
const REQUIRED_UP_TO: f64 = 0.40;
/// Tip-error bound of the cases beyond [`REQUIRED_UP_TO`].
const BEYOND_REQUIRED: f64 = 0.05;

#[path = "common/shared.rs"]
mod shared;

fn shared(parts: &[&str]) -> Option<Vec<PathBuf>> {
    shared::shared_files("ROM reference-deck test", parts)
}

/// `free_flight_bounds`: largest relative excess of the first two free-flight elastic frequencies.
fn check_deck(files: &[PathBuf], nmodes: usize, form: StiffnessForm, free_flight_bounds: [f64; 2]) {
    let deck = flexrom::bdf::parse_files(files).unwrap();
    let model = Model::from_deck(&deck).unwrap();
    let spc = *model.loads.spc_sets.keys().next().unwrap();
    let c = rom_common::clamped(&model, spc, nmodes);
    let (s, sys, modes) = (&c.s, &c.sys, &c.modes);
    let (rom, summary) = rom_common::fit(&c, Provenance::new(vec![], Some(spc), 0.0, 0), form);
    assert!(
        summary.failures.len() * 10 <= summary.cases_designed,
        "{} of {} fit cases failed",
        summary.failures.len(),
        summary.cases_designed
    );
    let owned = RetainedModesOwned {
        modes: modes.clone(),
        columns: (0..nmodes).collect(),
    };
    let held = held_out_cases(s, sys, &owned, &[0.1, 0.2, 0.3, 0.4]).unwrap();
    let reports = validate(
        s,
        &rom,
        &held,
        &SolverOptions::default(),
        &flexrom::progress::Silent,
    )
    .unwrap();
    let mut bad = Vec::new();
    println!(
        "{} modes, {} fit cases, residuals: mode components {:.2e}, stiffness {:.2e}, strain energy {:.2e}",
        nmodes,
        rom.provenance.load_cases_used,
        rom.fit.displacement_residual_relative,
        rom.fit.stiffness_residual_relative,
        rom.fit.energy_residual_relative
    );
    for r in &reports {
        let e = r
            .error
            .as_ref()
            .unwrap_or_else(|| panic!("{}: {:?}", r.name, r.failure));
        let bound = if r.tip_deflection_fraction <= REQUIRED_UP_TO {
            tip_error_threshold(r.tip_deflection_fraction)
        } else {
            BEYOND_REQUIRED
        };
        println!(
            "{:<45} tip {:6.2} % of L, tip error {:.3} % (bound {} %), field rms {:.3} %",
            r.name,
            100.0 * r.tip_deflection_fraction,
            100.0 * e.tip_relative,
            100.0 * bound,
            100.0 * e.field_rms_relative
        );
        if e.tip_relative >= bound {
            bad.push(format!("{}: {:.3} %", r.name, 100.0 * e.tip_relative));
        }
    }
    assert!(bad.is_empty(), "cases over the bound: {bad:?}");

    // the same ROM flying free: its linearized rigid + elastic vibration must give the free-free frequencies of
    // the full finite-element model (no SPC, lumped mass like the ROM's mass points); Rayleigh-Ritz upper bounds
    let body = flexrom::flight::FreeFlexibleBody::new(&rom);
    let f_rom = body.free_vibration_frequencies_hz().unwrap();
    let free = Structure::new(
        &model,
        StructureOptions {
            spc_set: None,
            mass: flexrom::fe::beam::MassKind::Lumped,
        },
    )
    .unwrap();
    let fsys = assemble(&free).unwrap();
    let f_fe = lowest_modes(&fsys.stiffness, &fsys.mass, 8)
        .unwrap()
        .frequencies_hz();
    for (i, bound) in (6..8).zip(free_flight_bounds) {
        let e = f_rom[i] / f_fe[i] - 1.0;
        println!(
            "free-flight elastic mode {}: ROM {:.5} Hz, FE free-free {:.5} Hz ({:+.4} %, bound {bound:.0e})",
            i - 5,
            f_rom[i],
            f_fe[i],
            100.0 * e
        );
        assert!(
            e > -1e-5 && e < bound,
            "free-flight mode {}: {:+.4} %",
            i - 5,
            100.0 * e
        );
    }
}

#[test]
fn wing16m_rom_validates() {
    let Some(files) = shared(&["wing16m/16MBEAM.bdf", "wing16m/SPC1.bdf"]) else {
        return;
    };
    check_deck(&files, 6, StiffnessForm::Tensors, [1e-3, 5e-3]);
}

#[test]
fn xhale_rom_validates() {
    let Some(files) = shared(&["xhale/XHALE.bdf", "xhale/SPC1.bdf"]) else {
        return;
    };
    // 12 modes: first and second bending, torsion, in-plane bending, second torsion and third
    // bending of each wing (left and right pairs). With 10 the concentrated tip force misses the
    // third bending pair: a linear truncation error of 1.9 % at any load level.
    check_deck(&files, 12, StiffnessForm::Tensors, [5e-5, 5e-5]);
}
