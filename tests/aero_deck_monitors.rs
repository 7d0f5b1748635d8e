//! MONPNT1 monitor points from a deck (`bdf-examples/aero_deck/patil_monitor_deck.bdf`: the Patil wing's CAERO1 of
//! 12 x 12 boxes with ROOT, the whole wing about the root, and OUTB, the outboard spanwise strips 7-12 about the
//! elastic axis at mid-span, Fz, Mx and My only) in the static aeroelastic solution and its time response
//! (`app::deck_monitors`).
//!
//! Checks:
//! 1. ROOT's forces equal the solution's total inviscid force of the real surfaces and its moments their moment
//!    about the body origin (`AeroLoads::force_inviscid_b`, `moment_b`: the same panels summed by the lattice's
//!    own bookkeeping), to 1e-12 of their size;
//! 2. OUTB equals the sum written out here over the lattice panels of spanwise strips 7-12 (every chordwise row;
//!    a box map that swapped the chordwise and spanwise indices would sum chordwise rows 7-12 instead), about
//!    (0, 8, 0), to 1e-12, and its components outside AXES 345 are zero;
//! 3. the time response's history carries the `mp_` columns, and, flown undisturbed from the static solution for
//!    0.05 s, ROOT's Fz stays within 1 % of the static value (the steady start's unsteady lattice reproduces the
//!    steady loads to its tolerance).

use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{clamped, history_csv, static_report, time_run};
use flexrom::math::Vec3;
use flexrom::progress::Silent;
use std::path::PathBuf;

mod rom_common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn monitor_points_of_the_deck_in_the_static_solution_and_the_history() {
    let rom = rom_common::patil_wing();
    let case = AeroelasticCase::from_file(
        &root().join("bdf-examples/aero_deck/patil_monitor_deck.toml"),
        None,
    )
    .unwrap();
    assert_eq!(case.deck_monitors.len(), 2);
    let ac = case.aircraft(&rom).unwrap();
    let (sol, solver) = clamped(&case, &ac, &Silent).unwrap();
    let rep = static_report(&case, &ac, &sol);
    let names: Vec<&str> = rep.monitor_points.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["ROOT", "OUTB"]);
    let (rootm, outb) = (&rep.monitor_points[0].loads, &rep.monitor_points[1].loads);
    let l = &sol.point.loads;
    let (f, m) = (l.force_inviscid_b, l.moment_b);
    println!("ROOT {rootm:.6?}; total force {f:.6?}, moment {m:.6?}");
    for k in 0..3 {
        assert!((rootm[k] - f[k]).abs() <= 1e-12 * f.norm(), "force {k}");
        assert!(
            (rootm[3 + k] - m[k]).abs() <= 1e-12 * m.norm(),
            "moment {k}"
        );
    }
    // OUTB by hand: lattice panel i * 12 + j of the wing (the first surface), strips j = 6..11
    let p = &l.panel;
    let point = Vec3::new(0.0, 8.0, 0.0);
    let (mut fo, mut mo) = (Vec3::zeros(), Vec3::zeros());
    for i in 0..12 {
        for j in 6..12 {
            let k = i * 12 + j;
            fo += p.force[k];
            mo += (p.centroid[k] - point).cross(&p.force[k]) + p.moment[k];
        }
    }
    println!(
        "OUTB {outb:.6?}; by hand Fz {:.6}, Mx {:.6}, My {:.6}",
        fo.z, mo.x, mo.y
    );
    assert_eq!([outb[0], outb[1], outb[5]], [0.0; 3]);
    assert!((outb[2] - fo.z).abs() <= 1e-12 * fo.norm());
    assert!((outb[3] - mo.x).abs() <= 1e-12 * mo.norm());
    assert!((outb[4] - mo.y).abs() <= 1e-12 * mo.norm());
    // half the wing's lift, outboard: less than the whole, more than nothing
    assert!(outb[2] > 0.2 * rootm[2] && outb[2] < 0.8 * rootm[2]);
    // the time response
    let rec = time_run(&case, &ac, solver, sol.point, &Silent).unwrap();
    let csv = history_csv(&case, &rec.rows, &[]);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for c in ["mp_ROOT_Fx_N", "mp_ROOT_Mz_Nm", "mp_OUTB_Fz_N"] {
        assert!(header.contains(&c), "{c} in {header:?}");
    }
    let last = rec.rows.last().unwrap();
    let fz = last.monitor_points[0][2];
    println!(
        "ROOT Fz: static {:.6} N, after {:.3} s {fz:.6} N",
        rootm[2], last.t_s
    );
    assert!((fz / rootm[2] - 1.0).abs() < 0.01);
}
