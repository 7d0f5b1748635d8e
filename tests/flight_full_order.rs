//! The full-order reference flight (`app::full_flight_run`): the clamped wing of Patil, Hodges and Cesnik
//! (`bdf-examples/flight/patil_wing.bdf`, lattice `bdf-examples/aero/patil_wing.toml`, 6 x 16 panels, symmetry
//! plane at the root) in the coupled time loop with its corotational finite-element structure, against the
//! same loop with the 5-mode ROM fitted here, on the same lattice. Both start from their own static solution
//! at 2 deg; a 1-cos gust of 1 m/s over 4 m (uniform along the span) passes.
//!
//! Checks:
//! 1. ROM against full order at 15 m/s, 0.8 s (the tip's first rise and its peak at about 0.61 s), 6 steps per
//!    chord transit, the wake 10 chords: the peak tip deflection within the ROM's measured static error at the
//!    start plus 0.5 % (the structures differ only by the ROM's representation of the stiffness and inertia,
//!    whose static part is measured here; 0.5 % covers the two integrators, RK4 against generalized-alpha with
//!    rho_inf = 0.9, whose period error (omega h)^2 / 12 is 5e-5 on the first flap mode), and the gust's tip
//!    increment (peak less start) within 3 %. Seen: static tip 0.88773 m (ROM) against 0.90349 m (full),
//!    -1.75 %; peak 1.05948 against 1.07696 m, -1.62 %; increment 0.17175 against 0.17347 m, -1.0 %. The tip
//!    twist is the ROM's weakest field (start 0.369 against 0.405 deg, -9 %; its changes differ by up to 0.20
//!    deg): printed, not checked. About 12 s each flight in the test profile. The energy balance of each
//!    flight closes: the change of kinetic and strain energy against the aerodynamic work, within 1e-4 of the
//!    work for the ROM (Runge-Kutta weights of the stage powers, the quadrature consistent with the step; seen
//!    3.1e-6) and 1e-3 for the full order (generalized-alpha's numerical dissipation; seen 1.3e-4).
//! 2. Energy bookkeeping of the full-order flight at 25 m/s (tip 3.29 m, 21 % of the span), 0.3 s: the change of
//!    kinetic and strain energy equals the work of the aerodynamic loads (trapezoidal rule of Q . v at the steps'
//!    ends) within 1 % of that work, and the residual shrinks when the step is halved. Seen: -1.09e-4 of the work
//!    at 6 steps per chord, -2.46e-5 at 12 (second order).

use flexrom::aero::flow::{Gust, GustProfile, SpanwiseShape};
use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{TimeRecord, clamped, time_run};
use flexrom::app::full_flight_run::full_time_run;
use flexrom::dynamics::DynamicsOptions;
use flexrom::math::Vec3;
use flexrom::model::Model;
use flexrom::progress::Silent;
use std::path::PathBuf;

mod rom_common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn model() -> Model {
    let deck =
        flexrom::bdf::parse_files(&[root().join("bdf-examples/flight/patil_wing.bdf")]).unwrap();
    Model::from_deck(&deck).unwrap()
}

/// The clamped wing at `speed` [m/s] and 2 deg, a 1-cos gust of `gust` [m/s] over 4 m, `duration` [s] of
/// response at `steps_per_chord` steps per chord transit, the wake kept `wake_chords` chords long.
fn case(
    speed: f64,
    gust: f64,
    duration: f64,
    steps_per_chord: usize,
    wake_chords: usize,
) -> AeroelasticCase {
    let mut c =
        AeroelasticCase::from_file(&root().join("bdf-examples/flight/patil_flutter.toml"), None)
            .unwrap();
    c.set_speed(speed);
    c.alpha_rad = 2f64.to_radians();
    let t = c.time.as_mut().unwrap();
    t.dt_s = 1.0 / (steps_per_chord as f64 * speed);
    t.dt_given = true;
    t.duration_s = duration;
    t.initial_qdot = vec![];
    t.output_every = 1;
    t.vtk_every = 0;
    c.wake_rows = wake_chords * steps_per_chord;
    c.gusts = vec![Gust {
        profile: GustProfile::OneMinusCosine,
        amplitude_m_s: gust,
        length_m: 4.0,
        front_x_m: -1.0,
        direction: Vec3::z(),
        spanwise: SpanwiseShape::Uniform,
        semi_span_m: 16.0,
    }];
    c
}

fn rom_flight(c: &AeroelasticCase) -> TimeRecord {
    let rom = rom_common::patil_wing();
    let ac = c.aircraft(&rom).unwrap();
    let (sol, solver) = clamped(c, &ac, &Silent).unwrap();
    time_run(c, &ac, solver, sol.point, &Silent).unwrap()
}

fn full_flight(c: &AeroelasticCase, model: &Model) -> TimeRecord {
    let (rec, info) =
        full_time_run(c, model, 1, 5, None, DynamicsOptions::default(), &Silent).unwrap();
    println!(
        "full order: reference grid {}, {} free DOFs, start tip {:?}",
        info.reference_grid, info.free_dofs, info.start_tip_m
    );
    rec
}

fn peak(r: &TimeRecord) -> (f64, f64) {
    r.rows
        .iter()
        .map(|row| (row.t_s, row.tip_m[0]))
        .fold(
            (0.0, f64::NEG_INFINITY),
            |a, b| if b.1 > a.1 { b } else { a },
        )
}

#[test]
fn rom_against_full_order_gust_response_of_the_clamped_wing() {
    let t0 = std::time::Instant::now();
    let model = model();
    let c = case(15.0, 1.0, 0.8, 6, 10);
    let full = full_flight(&c, &model);
    println!(
        "full: {:.1} s wall, timing {:?}, stopped {:?}",
        full.wall_time_s, full.timing_s, full.stopped
    );
    let rom = rom_flight(&c);
    println!(
        "rom: {:.1} s wall, timing {:?}",
        rom.wall_time_s, rom.timing_s
    );
    for (a, b) in rom.rows.iter().zip(&full.rows).step_by(10) {
        println!(
            "t {:.3}: tip rom {:.5} full {:.5}; twist rom {:.4} full {:.4}",
            a.t_s, a.tip_m[0], b.tip_m[0], a.tip_twist_deg[0], b.tip_twist_deg[0]
        );
    }
    println!("peak rom {:?} full {:?}", peak(&rom), peak(&full));
    let (r0, f0) = (&rom.rows[0], &full.rows[0]);
    println!(
        "start: tip rom {:.5} full {:.5} ({:.3} %), twist rom {:.4} full {:.4}",
        r0.tip_m[0],
        f0.tip_m[0],
        100.0 * (r0.tip_m[0] / f0.tip_m[0] - 1.0),
        r0.tip_twist_deg[0],
        f0.tip_twist_deg[0]
    );
    let dtw = rom
        .rows
        .iter()
        .zip(&full.rows)
        .map(|(a, b)| {
            ((a.tip_twist_deg[0] - r0.tip_twist_deg[0])
                - (b.tip_twist_deg[0] - f0.tip_twist_deg[0]))
                .abs()
        })
        .fold(0.0, f64::max);
    let dtip = rom
        .rows
        .iter()
        .zip(&full.rows)
        .map(|(a, b)| (a.tip_m[0] - b.tip_m[0]).abs())
        .fold(0.0, f64::max);
    println!(
        "largest twist-change difference {dtw:.4} deg, largest tip difference {dtip:.5} m; peak increments rom {:.5} full {:.5}",
        peak(&rom).1 - r0.tip_m[0],
        peak(&full).1 - f0.tip_m[0]
    );
    println!(
        "energy full: {:?} work {:?} residual {:.3e}",
        full.energy_j,
        full.work_j,
        full.energy_residual_j()
    );
    println!(
        "energy rom: {:?} work {:?} residual {:.3e}",
        rom.energy_j,
        rom.work_j,
        rom.energy_residual_j()
    );
    println!("{:.1} s", t0.elapsed().as_secs_f64());
    assert!(full.stopped.is_none() && rom.stopped.is_none());
    assert_eq!(rom.rows.len(), full.rows.len());
    let static_error = (r0.tip_m[0] / f0.tip_m[0] - 1.0).abs();
    let peak_error = (peak(&rom).1 / peak(&full).1 - 1.0).abs();
    assert!(
        peak_error <= static_error + 0.005,
        "peak {peak_error} against static {static_error}"
    );
    let inc = |r: &TimeRecord| peak(r).1 - r.rows[0].tip_m[0];
    let inc_error = (inc(&rom) / inc(&full) - 1.0).abs();
    assert!(inc_error < 0.03, "increment {inc_error}");
    // both energy balances close: every step here takes more than one sub-iteration, so the ROM's work counts
    // the first Runge-Kutta stage of a retried step (which reuses that stage's rates); without it the work was
    // 1/6 short (residual 0.434 J of 2.60 J)
    for (name, r, bound) in [("rom", &rom, 1e-4), ("full", &full, 1e-3)] {
        let rel = (r.energy_residual_j() / r.work_j[0]).abs();
        assert!(
            rel < bound,
            "{name}: energy residual {rel:.3e} of the aerodynamic work"
        );
    }
}

#[test]
fn energy_bookkeeping_of_the_full_order_flight() {
    let model = model();
    let mut residuals = Vec::new();
    for spc in [6, 12] {
        let c = case(25.0, 1.0, 0.3, spc, 10);
        let r = full_flight(&c, &model);
        let rel = r.energy_residual_j() / r.work_j[0].abs();
        println!(
            "{spc} steps per chord: energy {:?} J, work {:?} J, residual {:.3e} J ({rel:.3e} of the aerodynamic \
             work), {:.1} s",
            r.energy_j,
            r.work_j,
            r.energy_residual_j(),
            r.wall_time_s
        );
        assert!(r.stopped.is_none(), "{:?}", r.stopped);
        assert!(
            r.work_j[0].abs() > 1.0,
            "the gust does work: {:?}",
            r.work_j
        );
        assert!(rel.abs() < 0.01, "{rel}");
        residuals.push(rel.abs());
    }
    assert!(residuals[1] < residuals[0], "{residuals:?}");
}

/// `flexrom fly --structure full` on the X-HALE's symmetric tail maneuver (`bdf-examples/flight/
/// xhale_tails_symmetric.toml`, its first 0.5 s; the deck and SPC set given by the case's `deck` and `spc_set`
/// keys): the free aircraft on its corotational structure in absolute coordinates from the full-order trim
/// writes the ROM flight's history columns (without modal coordinates), the response figure and
/// `full_flight.json` naming the reference grid (the SPC set's grid 1100), and its energy balance closes within
/// 1 % of the aerodynamic work. Seen: alpha 0.5056 deg, 366 free DOFs, residual -2.6e-4 of the work (5.7e-5
/// over 2 s, where the pitch history is within 0.04 deg of a 12-mode ROM's and the peak tip 3.3 % below it, the
/// ROM's trimmed tip being 3.4 % high); about 7 s.
#[test]
fn fly_structure_full_flies_the_free_xhale_from_its_full_order_trim() {
    let dir = std::env::temp_dir().join(format!("flexrom_fly_full_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src =
        std::fs::read_to_string(root().join("bdf-examples/flight/xhale_tails_symmetric.toml"))
            .unwrap();
    let deck = root().join("bdf-examples/xhale.bdf");
    let aero = root().join("bdf-examples/aero/xhale_flight.toml");
    let text: String = src
        .lines()
        .map(|l| {
            if l.starts_with("rom =") {
                // no ROM file: the structure comes from the `deck` and `spc_set` keys
                format!("rom = \"none.rom.json\"\ndeck = [{deck:?}]\nspc_set = 1")
            } else if l.starts_with("aero =") {
                format!("aero = {aero:?}")
            } else if l.starts_with("duration_s =") {
                "duration_s = 0.5".into()
            } else if l.starts_with("vtk_every =") {
                "vtk_every = 20".into()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let case = dir.join("xhale_full.toml");
    std::fs::write(&case, text).unwrap();
    let out = dir.join("out");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args([
            "fly",
            case.to_str().unwrap(),
            "--structure",
            "full",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    println!("{stdout}{}", String::from_utf8_lossy(&run.stderr));
    assert!(run.status.success());
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let header = history.lines().next().unwrap();
    assert!(
        header.starts_with("t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg,u_m_s"),
        "{header}"
    );
    assert!(
        header.contains("left_tip_z_m") && header.contains(",CL,CD,tails_deg"),
        "{header}"
    );
    assert!(!header.contains(",q1,"), "{header}");
    assert_eq!(history.lines().count(), 1 + 41);
    for f in [
        "response.svg",
        "response.png",
        "lattice.pvd",
        "full_flight.json",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("full_flight.json")).unwrap())
            .unwrap();
    assert_eq!(info["reference_grid"], 1100);
    let ratio: f64 = stdout
        .split("J (")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .expect("the energy balance in the summary line");
    assert!(ratio.abs() < 0.01, "{ratio}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The free X-HALE through the DARPA 2 m/s gust (`bdf-examples/flight/xhale_darpa_2.toml`, its first 2.5 s: the
/// tip's rise to 36 % of the half span at 1.6 s and back), the 12-mode ROM (as `flexrom run` fits it) against the
/// full-order structure, each from its own trim, compared column by column with `flexrom compare`'s comparison
/// (`app::flight_compare`). The differences are the structures': the ROM's trimmed tip differs from the full
/// order's by its static error (the small difference of the lift's and the weight's deflections, truncated), so
/// the peak tip is bounded by that error plus 1 % (the gust's dynamic part, the two integrators); the pitch,
/// which the whole aircraft's lift sets, within 0.5 deg; the lift coefficient within 2 % of its peak. A 6-mode
/// ROM does not hold this: its trimmed tip happens to be within 0.02 % and its peak is 3.9 % high (the gust's
/// response reaches the fourth bending pair). Seen: trimmed tip 3.28 % high, peak 0.72 % low, pitch within
/// 0.31 deg, CL within 0.81 % of its peak; about 80 s (the 12-mode fit most of it). Over the whole 10 s (`flexrom run --full-reference`,
/// outputs/xhale/summary.md) the 12-mode ROM's peak is 0.7 % low, pitch within 0.31 deg, CL within 0.7 %.
#[test]
fn xhale_gust_rom_against_full_order() {
    let t0 = std::time::Instant::now();
    let dir = std::env::temp_dir().join(format!("flexrom_xhale_rom_full_{}", std::process::id()));
    let rom = rom_common::xhale(12);
    let mut c =
        AeroelasticCase::from_file(&root().join("bdf-examples/flight/xhale_darpa_2.toml"), None)
            .unwrap();
    c.decks = vec![root().join("bdf-examples/xhale.bdf")];
    let t = c.time.as_mut().unwrap();
    t.duration_s = 2.5;
    t.vtk_every = 0;
    let ac = c.aircraft(&rom).unwrap();
    let guess = c.trim.as_ref().unwrap().guess;
    let (sol, solver) =
        flexrom::app::aeroelastic_run::trim_at(&c, &ac, c.speed_m_s, guess, &Silent).unwrap();
    let rom_rec = time_run(&c, &ac, solver, sol.point, &Silent).unwrap();
    let deck = flexrom::bdf::parse_files(&c.decks).unwrap();
    let model = Model::from_deck(&deck).unwrap();
    let (full_rec, _) =
        full_time_run(&c, &model, 1, 12, None, DynamicsOptions::default(), &Silent).unwrap();
    assert!(rom_rec.stopped.is_none() && full_rec.stopped.is_none());
    let write = |name: &str, r: &TimeRecord| {
        let p = dir.join(name);
        std::fs::create_dir_all(&p).unwrap();
        let text = flexrom::app::aeroelastic_run::history_csv(&c, &r.rows, &[]);
        std::fs::write(p.join("history.csv"), text).unwrap();
        p.join("history.csv")
    };
    let (a, b) = (write("rom", &rom_rec), write("full", &full_rec));
    let cmp = flexrom::app::flight_compare::compare_histories(&a, &b, ["ROM", "full"]).unwrap();
    println!("{}", flexrom::app::flight_compare::markdown(&cmp));
    assert!(cmp.same_times);
    let static_error = (rom_rec.rows[0].tip_m[1] / full_rec.rows[0].tip_m[1] - 1.0).abs();
    let tip = cmp.column("right_tip_z_m").unwrap();
    let peak_error = (tip.a_range[1] / tip.b_range[1] - 1.0).abs();
    println!(
        "trimmed tip ROM {:.4} full {:.4} m ({:.2} %); peak {:.4} against {:.4} m ({:.2} %); {:.1} s",
        rom_rec.rows[0].tip_m[1],
        full_rec.rows[0].tip_m[1],
        100.0 * static_error,
        tip.a_range[1],
        tip.b_range[1],
        100.0 * peak_error,
        t0.elapsed().as_secs_f64()
    );
    assert!(
        tip.b_range[1] > 0.3 * 3.0,
        "the gust bends the wing: {tip:?}"
    );
    assert!(
        peak_error <= static_error + 0.01,
        "peak tip {peak_error} against the static error {static_error}"
    );
    let pitch = cmp.column("theta_deg").unwrap();
    assert!(pitch.max_difference < 0.5, "{pitch:?}");
    let cl = cmp.column("CL").unwrap();
    assert!(cl.relative_to_peak < 0.02, "{cl:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
