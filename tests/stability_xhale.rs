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

/// The identified phugoid of the rigid aircraft's time response (`tests/flight_xhale.rs`): period [s] and damping
/// ratio, from a damped oscillation fitted to the speed from 3 s on (rms residual 2.7e-4 of the amplitude).
const PHUGOID_PERIOD_S: f64 = 8.705;
const PHUGOID_DAMPING: f64 = 0.00626;

fn print_roots(
    w: &flexrom::stability::Linearized,
) -> Vec<(flexrom::stability::roots::Root, Option<String>)> {
    let roots = roots_of(w);
    let modes = flight_modes(&roots, &w.coordinates);
    for (r, m) in roots.iter().zip(&modes) {
        let c = flexrom::stability::sweep::content(&r.shape, &w.coordinates);
        println!(
            "  s = {:+.5} {:+.5}i: {:.4} Hz, damping ratio {:+.5}, {} ({}, {} iterations): {}",
            r.s.re,
            r.s.im,
            r.frequency_hz(),
            r.damping_ratio(),
            m.clone().unwrap_or_else(|| "elastic".into()),
            if r.converged {
                "converged"
            } else {
                "quasi-steady"
            },
            r.iterations,
            flexrom::stability::sweep::describe(&c, &w.coordinates)
        );
    }
    roots.into_iter().zip(modes).collect()
}

/// The rigid aircraft (the flight test's case): the phugoid's period within 3 % of the identified one, its
/// damping ratio within 1e-3 of it (the identification: a small difference of large terms, its fit's residual
/// and the short-period transient it starts from give about that; the quasi-steady model differs by 3e-3), and
/// the other flight modes named; then the flexible aircraft (6 modes) with its elastic roots.
#[test]
fn xhale_flight_modes_at_16_m_s() {
    let rom = rom_common::xhale(6);
    let mut c = case();
    c.rigid = true;
    let t0 = std::time::Instant::now();
    let w = linearize_at(&c, &rom, 16.0).unwrap();
    println!(
        "rigid X-HALE at 16 m/s ({:.1} s):",
        t0.elapsed().as_secs_f64()
    );
    let roots = print_roots(&w);
    let ph: Vec<_> = roots
        .iter()
        .filter(|(_, m)| m.as_deref() == Some("phugoid"))
        .collect();
    assert_eq!(ph.len(), 1, "one phugoid");
    let (r, _) = ph[0];
    assert!(r.converged);
    let period = 2.0 * std::f64::consts::PI / r.s.im;
    println!(
        "phugoid: {period:.3} s ({:+.2} % of the identified {PHUGOID_PERIOD_S} s), damping {:.5} (identified {PHUGOID_DAMPING})",
        100.0 * (period / PHUGOID_PERIOD_S - 1.0),
        r.damping_ratio()
    );
    assert!((period / PHUGOID_PERIOD_S - 1.0).abs() < 0.03);
    assert!((r.damping_ratio() - PHUGOID_DAMPING).abs() < 1e-3);
    for name in ["short period", "Dutch roll", "roll", "spiral", "heading"] {
        assert!(
            roots.iter().any(|(_, m)| m.as_deref() == Some(name)),
            "no {name} among {:?}",
            roots.iter().map(|(_, m)| m.clone()).collect::<Vec<_>>()
        );
    }
    // the flexible aircraft
    let c = case();
    let t0 = std::time::Instant::now();
    let w = linearize_at(&c, &rom, 16.0).unwrap();
    println!(
        "flexible X-HALE at 16 m/s, 6 modes ({:.1} s):",
        t0.elapsed().as_secs_f64()
    );
    let roots = print_roots(&w);
    for name in ["phugoid", "short period", "Dutch roll", "roll", "spiral"] {
        assert!(
            roots.iter().any(|(_, m)| m.as_deref() == Some(name)),
            "the flexible aircraft has its {name}"
        );
    }
    // this deck at 16 m/s: every root damped (the heading neutral)
    assert!(
        roots
            .iter()
            .all(|(r, _)| r.s.re < 1e-9 * r.s.norm().max(1.0)),
        "an unstable root at 16 m/s"
    );
}
