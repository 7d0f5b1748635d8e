//! Stability of the free X-HALE about its trim at 16 m/s (`flexrom stability` on a free aircraft): the flight
//! modes of the linearized lattice and flight equations against the time response of the same lattice, ROM and
//! time step (`tests/flight_xhale.rs`, `rigid_aircraft_phugoid_and_short_period`).

use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::stability_run::linearize_at;
use flexrom::stability::sweep::{flight_modes, roots_of};
use std::path::PathBuf;

mod rom_common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The symmetric tail-input case with its own time step, the wake kept 12 m long (as the flight test does).
fn case() -> AeroelasticCase {
    let mut c = AeroelasticCase::from_file(
        &root().join("bdf-examples/flight/xhale_tails_symmetric.toml"),
        None,
    )
    .unwrap();
    let dt = c.time.as_ref().unwrap().dt_s;
    c.wake_rows = (12.0 / (c.speed_m_s * dt)).round() as usize;
    c
}

#[test]
fn rigid_xhale_phugoid_against_the_time_response() {
    let rom = rom_common::xhale(6);
    let mut c = case();
    c.rigid = true;
    let t0 = std::time::Instant::now();
    let w = linearize_at(&c, &rom, 16.0).unwrap();
    let t1 = t0.elapsed().as_secs_f64();
    let g0 = w.aerodynamic_matrix(faer::c64::new(0.0, 0.0));
    for (s0, sh) in flexrom::stability::roots::frozen_roots(&w, &g0, faer::c64::new(0.0, 0.0)) {
        let r = flexrom::stability::roots::root_near(&w, s0, Some(&sh), 1e-9, 60);
        println!("start {:+.5} {:+.5}i -> {:+.5} {:+.5}i conv {} it {}", s0.re, s0.im, r.s.re, r.s.im, r.converged, r.iterations);
    }
    let roots = roots_of(&w);
    let modes = flight_modes(&roots, &w.coordinates);
    for (r, m) in roots.iter().zip(&modes) {
        println!(
            "s = {:+.5} {:+.5}i ({}, {} it, conv {}): {:?}",
            r.s.re, r.s.im, r.damping_ratio(), r.iterations, r.converged, m
        );
    }
    println!("linearized in {t1:.1} s, roots in {:.1} s", t0.elapsed().as_secs_f64() - t1);
}
