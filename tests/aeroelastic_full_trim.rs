//! The free aircraft's trim on the full-order structure (`aeroelastic::full_order::trim`) against the ROM's trim
//! (`aeroelastic::trim`), on the X-HALE of `bdf-examples/flight/xhale_trim.toml` (the project's deck
//! `bdf-examples/xhale.bdf` held at grid 1100 by SPC 1, where the ROM's modes are clamped; a 6-mode ROM fitted here
//! as in `tests/aeroelastic_xhale.rs`).
//!
//! Checks:
//! 1. rigid limit: at load factor 0 the full-order trim keeps the structure undeformed and is the rigid aircraft's
//!    trim, which the ROM's trim on a structure 1e6 times stiffer reproduces;
//! 2. at 16 m/s the ROM's trim against the full order's: tip deflection within 1 %, alpha and elevator within
//!    0.05 deg.

use flexrom::aeroelastic::full_order::{FullOrderAircraft, FullTrim, FullTrimState, full_trim};
use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{tip_grids, trim_at};
use flexrom::app::full_order_run::{
    clamped_structure, full_order_aircraft, load_model, reference_grids, rom_trim_summary,
    trim_setup,
};
use flexrom::model::Model;
use flexrom::rom::model::ReducedModel;
use flexrom::statics::State;
use std::path::PathBuf;

mod rom_common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn case() -> AeroelasticCase {
    AeroelasticCase::from_file(&root().join("bdf-examples/flight/xhale_trim.toml"), None).unwrap()
}

fn model(case: &AeroelasticCase) -> Model {
    load_model(case, &[root().join("bdf-examples/xhale.bdf")]).unwrap()
}

/// The ROM with its stiffness (modal frequencies squared, cubic and energy terms) times `factor`.
fn stiffened(rom: &ReducedModel, factor: f64) -> ReducedModel {
    let mut r = rom.clone();
    for md in &mut r.modes {
        md.omega2 *= factor;
    }
    r.stiffness.data.iter_mut().for_each(|v| *v *= factor);
    r.energy.iter_mut().for_each(|v| *v *= factor);
    r
}

#[test]
fn load_factor_zero_is_the_rigid_trim() {
    let case = case();
    let model = model(&case);
    let s = clamped_structure(&case, &model, 1).unwrap();
    assert_eq!(reference_grids(&s), vec![1100]);
    let ac: FullOrderAircraft = full_order_aircraft(&case, &s, 6).unwrap();
    let t = case.trim.clone().unwrap();
    let setup = trim_setup(&case, &s, 16.0, t.guess).unwrap();
    let mut ft = FullTrim::new(&ac, setup).unwrap();
    let guess = FullTrimState {
        structure: State::reference(&s),
        trim: t.guess,
    };
    let t0 = std::time::Instant::now();
    let full = ft
        .solve_at(0.0, &guess, &flexrom::progress::Silent)
        .unwrap();
    println!(
        "full order, lambda 0: alpha {:.6} deg, elevator {:.6} deg, thrust {:.6} N, mass {:.6} kg, {} iterations, {:.1} s",
        full.alpha_rad.to_degrees(),
        full.elevator_rad.to_degrees(),
        full.thrust_n,
        full.mass_kg,
        full.newton.iterations,
        t0.elapsed().as_secs_f64()
    );
    let sol = full.state.solution(&s);
    let moved = sol
        .translations
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max);
    assert_eq!(moved, 0.0, "the structure stays undeformed at lambda 0");
    let rom = stiffened(&rom_common::xhale(6), 1e6);
    let rac = case.aircraft(&rom).unwrap();
    let (r, _) = trim_at(&case, &rac, 16.0, t.guess, &flexrom::progress::Silent).unwrap();
    let mass = rac.body.inertia().total_mass();
    println!(
        "ROM 1e6 stiffer: alpha {:.6} deg, elevator {:.6} deg, thrust {:.6} N, mass {:.6} kg",
        r.alpha_rad.to_degrees(),
        r.elevator_rad.to_degrees(),
        r.thrust_n,
        mass
    );
    let da = (r.alpha_rad - full.alpha_rad).to_degrees();
    let de = (r.elevator_rad - full.elevator_rad).to_degrees();
    let dt = (r.thrust_n - full.thrust_n) / full.thrust_n;
    println!("differences: alpha {da:.2e} deg, elevator {de:.2e} deg, thrust {dt:.2e}");
    assert!(da.abs() < 1e-3 && de.abs() < 1e-3 && dt.abs() < 1e-4);
}

#[test]
fn rom_against_full_order_trim_at_16_m_s() {
    let case = case();
    let model = model(&case);
    let s = clamped_structure(&case, &model, 1).unwrap();
    let ac: FullOrderAircraft = full_order_aircraft(&case, &s, 6).unwrap();
    let t = case.trim.clone().unwrap();
    let t0 = std::time::Instant::now();
    let setup = trim_setup(&case, &s, 16.0, t.guess).unwrap();
    let full = full_trim(&ac, setup, &flexrom::progress::Silent).unwrap();
    let tf = t0.elapsed().as_secs_f64();
    println!(
        "full order: alpha {:.5} deg, elevator {:.5} deg, thrust {:.5} N, tips {:?} m, twist {:?} deg, lift {:.4} N, bending {:.4} N m; {} iterations, {} solves, path {} points, {:.1} s; history {:?} {:?}",
        full.alpha_rad.to_degrees(),
        full.elevator_rad.to_degrees(),
        full.thrust_n,
        full.summary.tip_deflection_m,
        full.summary.tip_twist_deg,
        full.summary.lift_n,
        full.summary.root_bending_n_m,
        full.newton.iterations,
        full.newton.evaluations,
        full.path.len(),
        tf,
        full.newton.elastic_history,
        full.newton.trim_history,
    );
    let t1 = std::time::Instant::now();
    let rom = rom_common::xhale(6);
    let rac = case.aircraft(&rom).unwrap();
    let (r, _) = trim_at(&case, &rac, 16.0, t.guess, &flexrom::progress::Silent).unwrap();
    let rs = rom_trim_summary(&rac, &r, &tip_grids(&case, &rom));
    println!(
        "ROM: alpha {:.5} deg, elevator {:.5} deg, thrust {:.5} N, tips {:?} m, twist {:?} deg, lift {:.4} N, bending {:.4} N m; {:.1} s",
        r.alpha_rad.to_degrees(),
        r.elevator_rad.to_degrees(),
        r.thrust_n,
        rs.tip_deflection_m,
        rs.tip_twist_deg,
        rs.lift_n,
        rs.root_bending_n_m,
        t1.elapsed().as_secs_f64()
    );
    let da = (r.alpha_rad - full.alpha_rad).to_degrees();
    let de = (r.elevator_rad - full.elevator_rad).to_degrees();
    println!("differences ROM - full: alpha {da:.4} deg, elevator {de:.4} deg");
    for (k, f) in full.summary.tip_deflection_m.iter().enumerate() {
        let d = 100.0 * (rs.tip_deflection_m[k] - f) / f.abs();
        println!("  tip {k}: {d:.3} %");
        assert!(d.abs() < 1.0, "tip {k}: {d:.3} %");
    }
    assert!(da.abs() < 0.05, "alpha {da}");
    assert!(de.abs() < 0.05, "elevator {de}");
}
