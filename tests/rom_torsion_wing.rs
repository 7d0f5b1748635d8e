//! The ROM of a wing whose second clamped mode is torsion (`bdf-examples/rom/torsion_wing.bdf`: a 0.55 m
//! plate-like cantilever of 0.1 m chord with a 0.1 kg tip mass 0.2 m ahead of its axis), fitted on its
//! three lowest modes (flap bending, torsion, second flap bending), against the corotational solution of the
//! held-out cases: the torsion-dominated single-mode cases at 0.9 of their design amplitude (tip twist
//! 0.235 rad) within 2 % in tip displacement, the bound of the ROM report up to 40 % of the free length, and
//! every other held-out case within the report's bands (`tip_error_threshold`), in both stiffness forms.

use flexrom::app::rom_validation::{tip_error_threshold, validate};
use flexrom::fe::assembly::expand_linear;
use flexrom::model::{GridId, Model};
use flexrom::rom::model::{Provenance, StiffnessForm};
use flexrom::rom::retained::RetainedModesOwned;
use flexrom::rom::validate::held_out_cases;
use flexrom::statics::SolverOptions;

mod rom_common;

/// Largest tip-displacement error of the torsion-dominated cases at 0.9: the report's band up to 40 %.
const TORSION_CASE_BOUND: f64 = 0.02;

#[test]
fn torsion_dominated_mode_at_large_twist_validates() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let deck =
        flexrom::bdf::parse_files(&[root.join("bdf-examples/rom/torsion_wing.bdf")]).unwrap();
    let model = Model::from_deck(&deck).unwrap();
    let nmodes = 3;
    let c = rom_common::clamped(&model, 1, nmodes);
    // the second mode is torsion-dominated: at the tip, the twist (about the span axis, basic y) moves the
    // tip mass on its 0.2 m arm more than the flap (basic z) moves the axis
    let tip = model.node(GridId(23)).unwrap();
    let shape: Vec<f64> = (0..c.s.n_free()).map(|i| c.modes.shapes[(i, 1)]).collect();
    let [t, r] = expand_linear(&c.s, &shape)[tip.0];
    assert!(
        (0.2 * r.y).abs() > t.z.abs(),
        "mode 2 is not torsion-dominated: tip twist {:.3e} rad, flap {:.3e} m per unit q",
        r.y,
        t.z
    );
    let prov = Provenance::new(vec!["torsion_wing.bdf".into()], Some(1), 0.55, 23);
    let (rom, summary) = rom_common::fit(&c, prov, StiffnessForm::Tensors);
    assert!(summary.failures.is_empty(), "{:?}", summary.failures);
    let owned = RetainedModesOwned {
        modes: c.modes.clone(),
        columns: (0..nmodes).collect(),
    };
    let held = held_out_cases(&c.s, &c.sys, &owned, &[0.1, 0.2, 0.3, 0.4]).unwrap();
    let mut bad = Vec::new();
    let mut torsion_cases = 0;
    for form in [StiffnessForm::Tensors, StiffnessForm::Energy] {
        let mut rom = rom.clone();
        rom.stiffness_form = form;
        let reports = validate(
            &c.s,
            &rom,
            &held,
            &SolverOptions::default(),
            &flexrom::progress::Silent,
        )
        .unwrap();
        for r in &reports {
            let e = r
                .error
                .as_ref()
                .unwrap_or_else(|| panic!("{}: {:?}", r.name, r.failure));
            let torsion = r.name.starts_with("mode 2 at") && r.name.ends_with("0.9");
            let bound = if torsion {
                torsion_cases += 1;
                TORSION_CASE_BOUND
            } else {
                tip_error_threshold(r.tip_deflection_fraction)
            };
            println!(
                "{form:?}: {:<40} tip {:6.2} % of L, tip error {:.3} % (bound {} %)",
                r.name,
                100.0 * r.tip_deflection_fraction,
                100.0 * e.tip_relative,
                100.0 * bound
            );
            if e.tip_relative > bound {
                bad.push(format!(
                    "{form:?} {}: {:.3} %",
                    r.name,
                    100.0 * e.tip_relative
                ));
            }
        }
    }
    assert_eq!(torsion_cases, 4, "mode 2 at +0.9 and -0.9 in both forms");
    assert!(bad.is_empty(), "cases over the bound: {bad:?}");
}
