//! The very flexible tunnel wing `bdf-examples/flight/flexwing.bdf` (0.55 m semispan, 0.1 m chord, plate spar,
//! first bending 4.37 Hz, first torsion 64.9 Hz) in the lattice `bdf-examples/aero/flexwing.toml` at 5 deg
//! (`flexwing_static.toml`, stiffness tensors), followed by continuation in the dynamic pressure to 52 m/s, where
//! the tip bends to 35 % of the semispan, with the ROM and with the full-order corotational structure.
//!
//! Checks:
//! 1. the ROM continuation reaches the target without stopping, with 12 modes and with 8;
//! 2. the 12-mode ROM against the full order at the same speeds: tip deflection within 1 % and tip twist within
//!    0.1 deg where the full order's tip is below 30 % of the semispan, within 2 % up to 35 % (the ROM's held-out
//!    static cases hold 2 % to 40 % of the free length; the lattice and coupling are the same, so the differences
//!    are the structure's). The 8-mode ROM's differences are printed: it drifts beyond a quarter of the span (check 4
//!    says why);
//! 3. the 8-mode ROM fitted with the cases' tangents (`tangent_weight` 0.01, `flexrom fit --tangent-weight`):
//!    within the 1 % of the full order's tip up to 27 % of the span and 0.1 deg of its twist up to 20 %,
//!    and at every speed up to 27 % at most half the forces-only 8-mode fit's tip error. Measured: -0.13 %,
//!    -0.44 %, +0.74 % at 9, 18, 27 % (forces only: -0.57, -1.91, -9.45 %), twist -0.005, -0.014, +0.144 deg;
//!    at 36 % it is -17 % (forces only -21 %): 8 modes still do not hold there;
//! 4. why: at every point of each path the full order's own aerodynamic loads on its grids (at its equilibrium)
//!    are applied as a dead load to the ROM, and the ROM's field is evaluated at the full solution's projected
//!    coordinates `q = Phi^T M u`, which splits the structure's part of the difference from the coupling's and
//!    the fit's from the truncation's:
//!    - the field at the projected q reproduces the full order's tip within 0.01 % for every model at every
//!      speed (measured at most 0.0025 %, 8 modes at 36 %): the 8 lowest modes and their fitted components
//!      reach the deformed shape, so truncation is not what fails. Their field's tip twist there is within
//!      0.05 deg to 27 % (0.037 deg) and 0.21 deg off at 36 % (12 modes: 0.009 deg): the field's cross terms
//!      of the large first bending with the torsion and chordwise modes are extrapolated there, since the
//!      equilibrium projects on the 8 modes at 0.94, 0.48, 0.31, 0.18, 0.19, 0.18, 0.03, 0.04 of the cases'
//!      largest |q_p| while the pairs reach each mode only to 0.71 and the triples to 0.46 (the linear twist of
//!      the truncated modes 9-16 at 36 % is 0.017 deg);
//!    - under the exact load the tangent-fitted 8-mode model's tip holds within 1 % up to 36 % (measured
//!      -0.08, -0.25, -0.25, +0.66 % at 9, 18, 27, 36 %), and the forces-only model's within 0.5 % up to 27 %
//!      (-0.06, -0.26, -0.09 %). Their tip twist does not: +0.13 and +0.43 deg at 27 and 36 % with the
//!      tangents, -1.21 deg at 27 % with forces only (12 modes: +0.013 and -0.116 deg). At the projected q the
//!      equations of the torsion modes 3 and 7 are off by 0.85 and 3.1 times the mode's own |q| (forces only:
//!      3.1 and 25): the fitted torsion stiffness at large bending is what fails, not the lattice or the load
//!      projection (the ROM lattice's generalized force at the projected q equals that of the full order's
//!      loads to 0.2 % in the first mode). The lift follows the twist, so in the loop that error
//!      grows: the tangent-fitted model's aeroelastic stiffness ratio falls to 0.02 at 45 m/s (12 modes: 0.91)
//!      and the path ends with 0.2 deg of tip twist instead of 1.57 and the tip 17 % low, where under the same
//!      loads as the full order its tip is within 0.7 %. Cases with one mode at its full amplitude and another
//!      at half of its (unequal pairs) took the field's twist at 36 % to 0.026 deg and the first torsion mode's
//!      residual to 0.09 of its q, but not the second's (2.1) nor the loop (-3.2 % at 27 %, -14 % at 36 %).
//!      Other designs and modes, measured the same way: fitted to 60 % of the span (tangents 0.01) the loop
//!      is -1.5 % at 27 % and -10 % at 36 %; without the chordwise mode 5 (modes 1-4, 6-9) the stiffness
//!      residual is 4.7e-2 and the model diverges spuriously at 40 m/s; the lowest 9 (torsion 9 added) take
//!      the field's twist at 36 % to 0.021 deg and the stiffness residual from 1.0e-2 to 4.8e-3, yet the loop
//!      overshoots (+22 % at 36 %, stiffness ratio 0.025 at 45 m/s); the lowest 10 end within 0.3 % at 36 %
//!      (+1.1 % at 27 %), but at a stiffness ratio of 0.03: near a divergence the structure does not have.
//!      Fitted with the full order's own aerodynamic loads at nine points of its path (20 to 55 m/s, 5 to 40 %)
//!      added to the design as dead-load cases, the 8-mode loop holds within 0.4 % to 22 % (forces only) and
//!      0.42 % to 27 % (tangents 0.01), and then stops at a spurious divergence, 41 and 46 m/s, of the in-plane
//!      mode 5: the cases near the path move the failure from the torsion to the in-plane bending, whose
//!      condensed stiffness at large bending the 8 modes' polynomial does not follow either (not kept).

use flexrom::aeroelastic::full_order::FullSolution;
use flexrom::aeroelastic::full_order::{FullClamped, FullClampedSetup};
use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{clamped, steady_dt};
use flexrom::app::full_order_run::{full_order_aircraft, full_tip_grids};
use flexrom::app::rom_build::build;
use flexrom::fe::assembly::assemble;
use flexrom::fe::modes::lowest_modes;
use flexrom::fe::structure::{Structure, StructureOptions};
use flexrom::model::Model;
use flexrom::rom::design::{Deflection, DesignOptions, load_from_free_vector};
use flexrom::rom::fit::{project, rom_load};
use flexrom::rom::model::{Provenance, ReducedModel, StiffnessForm};
use flexrom::rom::retained::RetainedModes;
use flexrom::rom::solve::{RomSolveOptions, solve_static};
use flexrom::statics::{SolverOptions, State};
use std::path::PathBuf;

const SEMISPAN: f64 = 0.55;
const TARGET: f64 = 52.0;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn model() -> Model {
    let deck =
        flexrom::bdf::parse_files(&[root().join("bdf-examples/flight/flexwing.bdf")]).unwrap();
    Model::from_deck(&deck).unwrap()
}

fn structure(model: &Model) -> Structure<'_> {
    Structure::new(
        model,
        StructureOptions {
            spc_set: Some(1),
            ..Default::default()
        },
    )
    .unwrap()
}

/// The ROM of `m` modes fitted to 45 % of the span (as the case file's comment says), with the cases' tangents
/// weighted by `tangent_weight` (0: forces only).
fn rom(s: &Structure, m: usize, tangent_weight: f64) -> ReducedModel {
    let sys = assemble(s).unwrap();
    let modes = lowest_modes(&sys.stiffness, &sys.mass, m).unwrap();
    let retained = RetainedModes {
        modes: &modes,
        columns: (0..m).collect(),
    };
    let design = DesignOptions {
        max_deflection: Deflection::Fraction(0.45),
        tangent_weight,
        ..Default::default()
    };
    let prov = Provenance::new(vec!["flexwing.bdf".into()], Some(1), SEMISPAN, 23);
    let (rom, summary) = build(
        s,
        &sys,
        &retained,
        &design,
        &SolverOptions::default(),
        prov,
        StiffnessForm::Tensors,
        &flexrom::progress::Silent,
    )
    .unwrap();
    assert!(summary.failures.is_empty(), "{:?}", summary.failures);
    rom
}

/// The ROM of the full-order equilibrium `full` (check 4): under the full order's aerodynamic loads there as a
/// dead load, and its field at the full solution's projected coordinates.
struct ExactLoad {
    /// The ROM's tip deflection under the exact load against the full order's (%), `None` where its static
    /// solve does not converge.
    tip_pct: Option<f64>,
    /// Its tip twist (the rotation vector's y component) less the full order's (deg).
    twist_deg: Option<f64>,
    /// The field's tip deflection at the projected q against the full order's (%).
    field_tip_pct: f64,
    /// The field's tip twist at the projected q less the full order's (deg).
    field_twist_deg: f64,
    /// The residual of each elastic equation at the projected q over omega_p^2 |q_p|.
    residual: Vec<f64>,
}

fn exact_load(
    s: &Structure,
    sys: &flexrom::fe::assembly::LinearSystem,
    retained: &RetainedModes,
    rom: &ReducedModel,
    full: &FullSolution,
    tip: usize,
) -> ExactLoad {
    let sol = full.state.solution(s);
    let (fz, ft) = (
        full.summary.tip_deflection_m[0],
        full.summary.tip_twist_deg[0],
    );
    let load = rom_load(&load_from_free_vector(s, &full.point.nodal));
    let opt = RomSolveOptions {
        steps: 4,
        ..RomSolveOptions::for_model(rom)
    };
    let solved = solve_static(rom, &load, &opt).ok();
    let q = project(s, sys, retained, &sol);
    let u = rom.displacement(&q);
    let (k, _) = rom.elastic_force(&q, StiffnessForm::Tensors);
    let (f, _) = rom.generalized_force(&rom.prepare_load(&load), &q);
    ExactLoad {
        tip_pct: solved
            .as_ref()
            .map(|r| 100.0 * (r.field[6 * tip + 2] / fz - 1.0)),
        twist_deg: solved.map(|r| r.field[6 * tip + 4].to_degrees() - ft),
        field_tip_pct: 100.0 * (u[6 * tip + 2] / fz - 1.0),
        field_twist_deg: u[6 * tip + 4].to_degrees() - ft,
        residual: (0..rom.m())
            .map(|p| (k[p] - f[p]) / (rom.modes[p].omega2 * q[p].abs()))
            .collect(),
    }
}

fn case(speed: f64) -> AeroelasticCase {
    let mut c = AeroelasticCase::from_file(
        &root().join("bdf-examples/flight/flexwing_static.toml"),
        None,
    )
    .unwrap();
    c.set_speed(speed);
    c
}

#[test]
fn continuation_to_35_percent_and_the_rom_against_the_full_order() {
    let model = model();
    let s = structure(&model);
    let base = case(TARGET);
    let ac_full = full_order_aircraft(&base, &s, 12).unwrap();
    let setup = FullClampedSetup {
        speed_m_s: TARGET,
        alpha_rad: base.alpha_rad,
        deflection: vec![],
        dt_s: steady_dt(&base, TARGET),
        tolerance: 1e-8,
        max_iterations: 30,
        tips: full_tip_grids(&base, &s),
    };
    // the forces-only 8-mode model's tip error (%) at each speed of its path
    let mut forces_only: Vec<(f64, f64)> = Vec::new();
    let sys = assemble(&s).unwrap();
    let modes = lowest_modes(&sys.stiffness, &sys.mass, 12).unwrap();
    let tip = setup.tips[0];
    for (m, tangent_weight) in [(12, 0.0), (8, 0.0), (8, 0.01)] {
        let t0 = std::time::Instant::now();
        let rom = rom(&s, m, tangent_weight);
        let retained = RetainedModes {
            modes: &modes,
            columns: (0..m).collect(),
        };
        let fit_s = t0.elapsed().as_secs_f64();
        let ac = base.aircraft(&rom).unwrap();
        let (sol, _) = clamped(&base, &ac, &flexrom::progress::Silent)
            .unwrap_or_else(|e| panic!("{m} modes: the continuation must reach {TARGET} m/s: {e}"));
        let last = sol.path.last().unwrap();
        assert!((last.condition.speed_m_s - TARGET).abs() < 1e-9);
        println!(
            "{m} modes, tangent weight {tangent_weight}: ROM fitted in {fit_s:.1} s; path of {} points to {TARGET} m/s, tip {:.4} m ({:.1} %)",
            sol.path.len(),
            last.summary.tip_deflection_m[0],
            100.0 * last.summary.tip_deflection_m[0] / SEMISPAN
        );
        // the full order at the ROM path's speeds, each from the previous solution
        let mut full = FullClamped::new(&ac_full, setup.clone()).unwrap();
        let mut guess = State::reference(&s);
        let mut from = 0.0;
        for p in &sol.path {
            let u = p.condition.speed_m_s;
            let to = (u / TARGET).powi(2);
            let f = full
                .solve_between(from, to, &guess, 4, &flexrom::progress::Silent)
                .unwrap_or_else(|e| panic!("full order at {u} m/s: {e}"));
            (guess, from) = (f.state.clone(), to);
            let (fz, ft) = (f.summary.tip_deflection_m[0], f.summary.tip_twist_deg[0]);
            let (rz, rt) = (p.summary.tip_deflection_m[0], p.summary.tip_twist_deg[0]);
            let dz = 100.0 * (rz / fz - 1.0);
            let span = 100.0 * fz / SEMISPAN;
            println!(
                "  U {u:6.2} m/s: full tip {fz:.5} m ({span:5.1} %), twist {ft:.4} deg; ROM {rz:.5} m ({dz:+.3} %), \
                 twist {rt:.4} deg ({:+.4} deg)",
                rt - ft
            );
            // check 4: the same model under the full order's loads, its field at the full solution's q
            let e = exact_load(&s, &sys, &retained, &rom, &f, tip);
            let fmt = |v: Option<f64>| v.map_or("no solution".to_string(), |v| format!("{v:+.3}"));
            println!(
                "      under the full order's loads: tip {} %, twist {} deg; field at its q: tip {:+.4} %, \
                 twist {:+.4} deg; residual / (omega^2 |q|) {:?}",
                fmt(e.tip_pct),
                fmt(e.twist_deg),
                e.field_tip_pct,
                e.field_twist_deg,
                e.residual
                    .iter()
                    .map(|v| format!("{v:+.2}"))
                    .collect::<Vec<_>>()
            );
            assert!(
                e.field_tip_pct.abs() < 0.01,
                "{m} modes at {span:.1} %: the field at the full solution's q: tip {:+.4} %",
                e.field_tip_pct
            );
            let exact_tip = e.tip_pct.unwrap_or(f64::INFINITY).abs();
            if m == 12 {
                assert!(e.field_twist_deg.abs() < 0.02, "at {span:.1} %");
                if span <= 30.0 {
                    assert!(exact_tip < 0.5, "at {span:.1} %: {:?}", e.tip_pct);
                    assert!(e.twist_deg.unwrap().abs() < 0.05, "at {span:.1} %");
                } else if span <= 35.5 {
                    assert!(exact_tip < 2.0, "at {span:.1} %: {:?}", e.tip_pct);
                    assert!(e.twist_deg.unwrap().abs() < 0.15, "at {span:.1} %");
                }
            } else if tangent_weight > 0.0 {
                // the bending holds under the full order's loads to 36 %; the twist to 27 % only
                assert!(exact_tip < 1.0, "at {span:.1} %: {:?}", e.tip_pct);
                if span <= 27.5 {
                    assert!(e.field_twist_deg.abs() < 0.05, "at {span:.1} %");
                    assert!(e.twist_deg.unwrap().abs() < 0.15, "at {span:.1} %");
                }
            } else if span <= 27.5 {
                assert!(
                    exact_tip < 0.5,
                    "forces only at {span:.1} %: {:?}",
                    e.tip_pct
                );
            }
            if m == 8 && tangent_weight == 0.0 {
                forces_only.push((u, dz));
            }
            if tangent_weight > 0.0 && span <= 27.5 {
                // the tangent-fitted 8-mode model: the 1 % band up to 27 % of the span, the twist band
                // (0.1 deg) up to 20 %, and at most half the forces-only fit's tip error at the same speed
                assert!(dz.abs() < 1.0, "tangent fit at {span:.1} % span: {dz:.3} %");
                if span <= 20.0 {
                    assert!((rt - ft).abs() < 0.1, "tangent fit at {span:.1} % span");
                }
                if let Some((_, dzf)) = forces_only.iter().find(|(uf, _)| (uf - u).abs() < 1e-9) {
                    assert!(
                        dz.abs() < 0.5 * dzf.abs(),
                        "tangent fit at {u} m/s: {dz:.3} % against the forces-only {dzf:.3} %"
                    );
                }
            }
            if m == 12 {
                if span <= 30.0 {
                    assert!(
                        dz.abs() < 1.0 && (rt - ft).abs() < 0.1,
                        "at {span:.1} % span"
                    );
                } else if span <= 35.5 {
                    assert!(dz.abs() < 2.0, "at {span:.1} % span: {dz:.3} %");
                }
            }
        }
        if m == 12 {
            let span = 100.0 * last.summary.tip_deflection_m[0] / SEMISPAN;
            assert!(
                span > 33.0,
                "the target bends the tip to {span:.1} % of the span"
            );
        }
    }
}
