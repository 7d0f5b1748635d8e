//! The stall check of steady aeroelastic solutions (`aeroelastic::stall`) on the X-HALE
//! (`bdf-examples/flight/xhale_trim.toml`, its EMX-07 wing polar) with a 6-mode ROM fitted here, once for both
//! checks:
//! 1. the trim sweep from 8 to 20 m/s (`app::aeroelastic_run::trim_sweep`, what `flexrom trim` runs): the trims
//!    at 8, 9 and 10 m/s carry wing sections past the polar's cl_max (about 1.17 at their Reynolds numbers), none
//!    from 14 m/s up does, and the sweep's lowest speed without stall is the lowest unflagged speed; 12 m/s is
//!    printed strip by strip (it is near cl_max);
//! 2. the clamped wing in the tunnel at an angle where its root sections pass cl_max: the static report's JSON
//!    (`stall`) names them.
//!
//! The flags are a comparison of a strip's lattice cl with the polar's cl_max at its Reynolds number, so they need
//! no tolerance of their own; the checks on them hold with a margin stated at each.

use flexrom::aeroelastic::stall::StallReport;
use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{clamped, static_report, trim_at, trim_sweep};
use flexrom::rom::model::ReducedModel;
use std::path::PathBuf;
use std::sync::OnceLock;

mod rom_common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The 6-mode X-HALE ROM, fitted once for the checks of this file.
fn rom() -> &'static ReducedModel {
    static ROM: OnceLock<ReducedModel> = OnceLock::new();
    ROM.get_or_init(|| rom_common::xhale(6))
}

fn case() -> AeroelasticCase {
    AeroelasticCase::from_file(&root().join("bdf-examples/flight/xhale_trim.toml"), None).unwrap()
}

/// Every strip of the report, one line each.
fn print_strips(what: &str, r: &StallReport) {
    println!(
        "{what}: {} of {} strips stalled, largest cl / cl_max {:.4}",
        r.stalled_sections(),
        r.strips_checked,
        r.max_cl_over_cl_max
    );
    for s in &r.stalled {
        println!(
            "  {} strip {:2} y {:+.3} m: cl {:.4}, cl_max {:.4} (ratio {:.4}), alpha_eff {:.2} deg (stall {:.2}), Re {:.0}",
            s.surface,
            s.strip,
            s.y_m,
            s.cl,
            s.cl_max,
            s.ratio,
            s.alpha_eff_deg,
            s.alpha_stall_deg,
            s.reynolds
        );
    }
    if let Some(c) = &r.closest {
        println!(
            "  closest: {} strip {} y {:+.3} m, cl {:.4}, cl_max {:.4}",
            c.surface, c.strip, c.y_m, c.cl, c.cl_max
        );
    }
}

/// The sweep from 20 down to 8 m/s (each trim from the one before: the low speeds at large angles start from
/// their neighbour's solution). Flags: 8, 9 and 10 m/s stalled, nothing from 14 m/s up; the lowest speed without
/// stall is the lowest unflagged one and every speed above it is unflagged too.
#[test]
fn trim_sweep_flags_the_speeds_below_stall() {
    let rom = rom();
    let case = case();
    let ac = case.aircraft(rom).unwrap();
    let t = case.trim.clone().unwrap();
    let speeds = [20.0, 17.0, 14.0, 12.0, 10.0, 9.0, 8.0];
    let t0 = std::time::Instant::now();
    let rep = trim_sweep(&case, &ac, &speeds, t.guess, &flexrom::progress::Silent).unwrap();
    println!(
        "sweep of {} speeds in {:.1} s",
        speeds.len(),
        t0.elapsed().as_secs_f64()
    );
    for r in &rep.sweep {
        println!(
            "{:5.1} m/s: alpha {:7.3} deg, CL {:.4}, {} stalled sections, largest cl / cl_max {:.4}, {} iterations",
            r.speed_m_s,
            r.alpha_deg,
            r.coefficients.cl,
            r.stall.stalled_sections(),
            r.stall.max_cl_over_cl_max,
            r.iterations
        );
        for line in r.stall.lines() {
            println!("    {line}");
        }
    }
    for r in &rep.sweep {
        print_strips(&format!("{} m/s", r.speed_m_s), &r.stall);
    }
    println!(
        "lowest speed without stall: {:?} m/s",
        rep.lowest_speed_without_stall_m_s
    );
    for r in &rep.sweep {
        let u = r.speed_m_s;
        let flagged = !r.stall.stalled.is_empty();
        if u <= 10.0 {
            assert!(flagged, "{u} m/s: {:?}", r.stall.closest);
            // the wing is what stalls
            assert!(
                r.stall
                    .stalled
                    .iter()
                    .any(|s| s.surface.starts_with("wing")),
                "{u} m/s"
            );
        }
        if u >= 14.0 {
            assert!(!flagged, "{u} m/s: {:?}", r.stall.stalled);
        }
        // the largest ratio belongs to the strip reported closest, and a flag means a ratio above 1
        assert_eq!(flagged, r.stall.max_cl_over_cl_max > 1.0, "{u} m/s");
    }
    // 12 m/s, near cl_max: the ratio of every wing strip (the trim again from its own solution: one step)
    let r12 = rep.sweep.iter().find(|r| r.speed_m_s == 12.0).unwrap();
    let guess = [
        r12.alpha_deg.to_radians(),
        r12.elevator_deg.to_radians(),
        r12.thrust_n[0].1 / case.thrust_shares()[0],
    ];
    let (sol, _) = trim_at(&case, &ac, 12.0, guess, &flexrom::progress::Silent).unwrap();
    let mut near = 0;
    for d in &sol.point.loads.drag {
        let name = &ac.surfaces.surfaces()[d.surface].spec.name;
        let Some(polar) = &ac.polars[d.surface] else {
            continue;
        };
        if name.starts_with("wing") {
            let b = polar.rising_branch(d.reynolds);
            near += usize::from(d.cl / b.cl_max > 0.9);
            println!(
                "12 m/s {name} strip {:2} y {:+.3} m: cl {:.4}, cl_max {:.4}, ratio {:.4}",
                d.strip,
                d.point.y,
                d.cl,
                b.cl_max,
                d.cl / b.cl_max
            );
        }
    }
    println!("12 m/s: {near} wing strips above 0.9 cl_max");
    let lowest = rep
        .lowest_speed_without_stall_m_s
        .expect("some speed trims without stall");
    let unflagged: Vec<f64> = rep
        .sweep
        .iter()
        .filter(|r| r.stall.stalled.is_empty())
        .map(|r| r.speed_m_s)
        .collect();
    assert_eq!(Some(lowest), unflagged.iter().copied().reduce(f64::min));
    assert!(lowest > 10.0 && lowest <= 14.0, "{lowest}");
    for r in &rep.sweep {
        if r.speed_m_s >= lowest {
            assert!(r.stall.stalled.is_empty(), "{} m/s", r.speed_m_s);
        }
    }
}

/// The clamped wing at 8 m/s in the tunnel at 10 deg (15 deg at the root with the wing's 5 deg incidence), no
/// gravity: the root sections of both half wings pass cl_max, and the JSON of the static report says so.
#[test]
fn clamped_wing_past_stall_is_flagged_in_the_json() {
    let rom = rom();
    let mut cc = case();
    cc.clamped = true;
    cc.gravity = false;
    cc.set_speed(8.0);
    cc.alpha_rad = 10f64.to_radians();
    let ac = cc.aircraft(rom).unwrap();
    let (sol, _) = clamped(&cc, &ac, &flexrom::progress::Silent).unwrap();
    let rep = static_report(&cc, &ac, &sol);
    print_strips("clamped, 8 m/s, 10 deg", &rep.stall);
    let json = serde_json::to_value(&rep).unwrap();
    let stalled = json["stall"]["stalled"].as_array().unwrap();
    assert!(!stalled.is_empty());
    for side in ["wing_right", "wing_left"] {
        // the strip of the half wing nearest the root
        let strips: Vec<&serde_json::Value> =
            stalled.iter().filter(|s| s["surface"] == side).collect();
        let root_y = sol
            .point
            .loads
            .drag
            .iter()
            .filter(|d| ac.surfaces.surfaces()[d.surface].spec.name == side)
            .map(|d| d.point.y.abs())
            .fold(f64::INFINITY, f64::min);
        assert!(
            strips
                .iter()
                .any(|s| (s["y_m"].as_f64().unwrap().abs() - root_y).abs() < 1e-12),
            "{side}: root strip (|y| {root_y}) not flagged"
        );
        for s in &strips {
            assert!(s["cl"].as_f64().unwrap() > s["cl_max"].as_f64().unwrap());
        }
    }
    assert!(json["stall"]["max_cl_over_cl_max"].as_f64().unwrap() > 1.0);
}
