//! Flutter of the clamped Patil-Hodges-Cesnik wing (`bdf-examples/flight/patil_flutter.toml`: no gravity, alpha
//! 0, no structural damping, a small disturbance of the modal rates `initial_qdot`) from the time response, the
//! 5-mode ROM of `tests/aeroelastic_patil.rs` against the deck's full-order corotational structure
//! (`app::full_flight_run`), on the same lattice (6 chordwise panels, the wake 20 chords, one panel per step).
//!
//! Checks:
//! 1. The modal disturbance on the full-order structure (`aeroelastic::full_order::modal_field`): each ROM mode
//!    shape, turned into the structure's free DOFs, is a mass-normalized eigenvector of the deck's clamped
//!    stiffness and mass (`x^T M x = 1`, `|K x - omega^2 M x| <= 1e-6 omega^2 |M x|`, the eigensolver's
//!    accuracy; a wrong row, frame or grid breaks both by order one).
//! 2. A full-order flight with a modal disturbance and no ROM to give the mode shapes is refused by the key, and
//!    so are a disturbance with more values than the ROM has modes (by the ROM's flight too) and a ROM whose
//!    modes another SPC set clamps.
//! 3. Both structures start from the same physical disturbance: after the first step the tip deflection and
//!    twist agree within 2 % (seen: 1.1 % and 1.6 %; a wrong sign, scale or mode would be off by order one).
//!    Over that step both move by Phi qdot dt; they differ by the response to the step's loads, which the
//!    full order spreads over all its modes and the ROM over five, and by the integrators' O(dt^2) terms.
//! 4. The flutter speed and frequency from the time responses at 33 and 36 m/s (either side of flutter), the
//!    growth rate and frequency of the tip twist after 0.6 s measured with one function
//!    (`time_response::record_rate`) and their zero interpolated (`time_response::zero_crossing`) for both
//!    structures: the speeds agree within 1 % and the frequencies within 2 %. Justification: the ROM is built on
//!    the deck's own clamped modes and at zero angle of attack without gravity the equilibrium is the undeformed
//!    wing, so the two differ only by the ROM's truncation to 5 modes (its nonlinear stiffness plays no part at
//!    these amplitudes) and by the integrators (RK4 against generalized-alpha with rho_inf = 0.9, whose
//!    numerical damping at omega dt = 0.1 is below 1e-4 of critical and whose period error (omega dt)^2 / 12 is
//!    1e-3); the growth rate changes by about 0.37 1/s per m/s there, so 1 % of the speed is 0.13 1/s, far above
//!    what the integrators shift. The frequency-domain onset of `flexrom stability` on the same case (its roots
//!    at the same two speeds, the zero interpolated alike) is printed as a third value.

use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{TimeRecord, clamped, time_run};
use flexrom::app::full_flight_run::full_time_run;
use flexrom::app::stability_run::stability;
use flexrom::dynamics::DynamicsOptions;
use flexrom::model::Model;
use flexrom::progress::Silent;
use flexrom::rom::model::ReducedModel;
use std::path::PathBuf;

mod rom_common;
mod time_response;

/// Chordwise panels of the lattice (the coarse lattice of the ROM's time-domain check).
const NC: usize = 6;
/// Speeds either side of flutter [m/s] (those of `tests/aeroelastic_patil.rs`).
const SPEEDS: [f64; 2] = [33.0, 36.0];
/// The growth rate is measured after this time [s], when the other branches have decayed.
const T_START: f64 = 0.6;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn model() -> Model {
    let deck =
        flexrom::bdf::parse_files(&[root().join("bdf-examples/flight/patil_wing.bdf")]).unwrap();
    Model::from_deck(&deck).unwrap()
}

/// The flutter case at `speed` [m/s]: `NC` chordwise panels, the wake 20 chords, one panel (the chord is 1 m)
/// per step.
fn case(speed: f64) -> AeroelasticCase {
    let mut c =
        AeroelasticCase::from_file(&root().join("bdf-examples/flight/patil_flutter.toml"), None)
            .unwrap();
    c.aero.geometry.surfaces[0].panels_chord = NC;
    c.wake_rows = 20 * NC;
    c.set_speed(speed);
    let t = c.time.as_mut().unwrap();
    t.dt_s = 1.0 / (NC as f64 * speed);
    t.dt_given = true;
    c
}

fn rom_flight(c: &AeroelasticCase, rom: &ReducedModel) -> TimeRecord {
    let ac = c.aircraft(rom).unwrap();
    let (sol, solver) = clamped(c, &ac, &Silent).unwrap();
    time_run(c, &ac, solver, sol.point, &Silent).unwrap()
}

fn full_flight(
    c: &AeroelasticCase,
    model: &Model,
    rom: &ReducedModel,
    options: DynamicsOptions,
) -> TimeRecord {
    full_time_run(c, model, 1, rom.m(), Some(rom), options, &Silent)
        .unwrap()
        .0
}

#[test]
fn rom_mode_shapes_on_the_full_order_structure_are_the_deck_s_modes() {
    use faer::Col;
    let model = model();
    let rom = rom_common::patil_wing();
    let c = rom_common::clamped(&model, 1, rom.m());
    let n = c.s.n_free();
    for (j, mode) in rom.modes.iter().enumerate() {
        let mut q = vec![0.0; rom.m()];
        q[j] = 1.0;
        let x = flexrom::aeroelastic::full_order::modal_field(&c.s, &rom, &q).unwrap();
        let xc = Col::<f64>::from_fn(n, |i| x[i]);
        let kx = &c.sys.stiffness * xc.as_ref();
        let mx = &c.sys.mass * xc.as_ref();
        let mass: f64 = (0..n).map(|i| x[i] * mx[i]).sum();
        let residual = (0..n)
            .map(|i| (kx[i] - mode.omega2 * mx[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        let scale = mode.omega2 * (0..n).map(|i| mx[i] * mx[i]).sum::<f64>().sqrt();
        println!(
            "mode {} ({:.4} rad/s): x^T M x = {mass:.12}, |K x - omega^2 M x| = {:.3e} of omega^2 |M x|",
            mode.number,
            mode.omega2.sqrt(),
            residual / scale
        );
        assert!((mass - 1.0).abs() < 1e-9, "mode {j}: {mass}");
        assert!(residual <= 1e-6 * scale, "mode {j}: {residual} of {scale}");
    }
}

#[test]
fn a_modal_disturbance_needs_the_rom_and_fits_its_modes() {
    let model = model();
    let rom = rom_common::patil_wing();
    let c = case(SPEEDS[0]);
    let err = full_time_run(&c, &model, 1, 5, None, DynamicsOptions::default(), &Silent)
        .unwrap_err()
        .to_string();
    println!("{err}");
    assert!(
        err.contains("time.initial_qdot") && err.contains("mode shapes"),
        "{err}"
    );
    let mut c = case(SPEEDS[0]);
    c.time.as_mut().unwrap().initial_q = vec![0.0, 0.0, 0.0, 0.0, 0.0, 0.01];
    let err = full_time_run(
        &c,
        &model,
        1,
        5,
        Some(&rom),
        DynamicsOptions::default(),
        &Silent,
    )
    .unwrap_err()
    .to_string();
    println!("{err}");
    assert!(
        err.contains("time.initial_q`") && err.contains("6 values for the ROM's 5 modes"),
        "{err}"
    );
    // the ROM's own flight refuses the extra value too, before it starts
    let ac = c.aircraft(&rom).unwrap();
    let (sol, solver) = clamped(&c, &ac, &Silent).unwrap();
    let err = time_run(&c, &ac, solver, sol.point, &Silent)
        .unwrap_err()
        .to_string();
    println!("{err}");
    assert!(
        err.contains("time.initial_q`") && err.contains("6 values for the ROM's 5 modes"),
        "{err}"
    );
    // modes of another clamp are not this structure's
    let mut other = rom.clone();
    other.provenance.spc_set = Some(2);
    let err = full_time_run(
        &case(SPEEDS[0]),
        &model,
        1,
        5,
        Some(&other),
        DynamicsOptions::default(),
        &Silent,
    )
    .unwrap_err()
    .to_string();
    println!("{err}");
    assert!(
        err.contains("time.initial_qdot`") && err.contains("SPC set 2"),
        "{err}"
    );
}

#[test]
fn flutter_speed_rom_against_full_order_from_the_time_response() {
    let t0 = std::time::Instant::now();
    let model = model();
    let rom = rom_common::patil_wing();
    let options = DynamicsOptions::default();
    // the four flights are independent (and mostly serial inside): one thread each
    let runs: Vec<(bool, f64, TimeRecord)> = std::thread::scope(|scope| {
        let handles: Vec<_> = [false, true]
            .into_iter()
            .flat_map(|full| SPEEDS.map(|u| (full, u)))
            .map(|(full, u)| {
                let (model, rom) = (&model, &rom);
                scope.spawn(move || {
                    let c = case(u);
                    let rec = if full {
                        full_flight(&c, model, rom, options)
                    } else {
                        rom_flight(&c, rom)
                    };
                    (full, u, rec)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    // the same physical start: after the first step (1/(6 U)) both have moved by the disturbance's velocity over
    // it, Phi qdot dt, identical by construction; what differs is the response to the step's own loads
    for u in SPEEDS {
        let first = |full: bool| {
            let r = &runs
                .iter()
                .find(|r| r.0 == full && r.1 == u)
                .unwrap()
                .2
                .rows[1];
            (r.tip_m[0], r.tip_twist_deg[0])
        };
        let (a, b) = (first(false), first(true));
        println!(
            "U = {u:4.1} m/s, first step: tip {:.6e} m (ROM) {:.6e} m (full), twist {:.6e} deg (ROM) {:.6e} deg \
             (full)",
            a.0, b.0, a.1, b.1
        );
        assert!(
            b.0.abs() > 0.0 && b.1.abs() > 0.0,
            "the disturbance moves the full order"
        );
        assert!((a.0 / b.0 - 1.0).abs() < 0.02 && (a.1 / b.1 - 1.0).abs() < 0.02);
    }
    let mut rates = [Vec::new(), Vec::new()];
    for (full, u, rec) in &runs {
        let (sigma, omega) = time_response::record_rate(rec, |r| r.tip_twist_deg[0], T_START);
        println!(
            "{}, U = {u:4.1} m/s: tip twist growth rate {sigma:+.4} 1/s, frequency {omega:.3} rad/s, {} steps, \
             {:.1} s",
            if *full { "full order" } else { "ROM" },
            rec.steps,
            rec.wall_time_s
        );
        rates[usize::from(*full)].push((*u, sigma, omega));
    }
    let (u_rom, w_rom) = time_response::zero_crossing(&rates[0]);
    let (u_full, w_full) = time_response::zero_crossing(&rates[1]);
    // the frequency domain on the same lattice: its roots at the same two speeds (one panel per step there too)
    let mut cs = case(SPEEDS[0]);
    cs.time.as_mut().unwrap().dt_given = false;
    let report = stability(&cs, &rom, &SPEEDS).unwrap();
    let onset = report
        .onsets
        .iter()
        .find(|o| o.kind == "flutter")
        .map(|o| (o.speed_m_s, o.frequency_rad_s));
    println!(
        "flutter from the time response: ROM {u_rom:.3} m/s, {w_rom:.3} rad/s; full order {u_full:.3} m/s, \
         {w_full:.3} rad/s (ROM {:+.2} %, {:+.2} %); `flexrom stability` onset {onset:?}; {:.1} s",
        100.0 * (u_rom / u_full - 1.0),
        100.0 * (w_rom / w_full - 1.0),
        t0.elapsed().as_secs_f64()
    );
    assert!(onset.is_some(), "{:?}", report.onsets);
    assert!(
        (u_rom / u_full - 1.0).abs() < 0.01,
        "{u_rom} against {u_full}"
    );
    assert!(
        (w_rom / w_full - 1.0).abs() < 0.02,
        "{w_rom} against {w_full}"
    );
}

/// The column `name` of a history CSV, by its header.
fn history_column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name}: {header:?}"));
    lines
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap())
        .collect()
}

/// `flexrom trim CASE --structure full` on a clamped case with a `[time]` table flies its time response on the
/// full-order structure after the static solve, as the ROM's `trim` does, and `flexrom fly CASE --structure full`
/// flies the same history: the flutter case (shortened to 0.1 s)
/// with the ROM's disturbance through `--rom`. The full-order history equals the library's `full_time_run` of
/// the same case to the CSV's digits (1e-8 of the twist's range); both CLI histories have the same times, and
/// the full order's tip twist follows the ROM's within 5 % of its range over those 0.1 s (seen 2.8 %: 1.6 %
/// after the first step, check 3, then the two structures' truncation and integrators; a disturbance left out
/// would leave the full order at rest, 100 % off).
#[test]
fn trim_structure_full_flies_the_clamped_time_response() {
    use std::process::Command;
    let dir = std::env::temp_dir().join(format!("flexrom_flutter_cli_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bin = env!("CARGO_BIN_EXE_flexrom");
    let rom = dir.join("patil.rom.json");
    let st = Command::new(bin)
        .args(["fit", "--modes", "5", "--out"])
        .arg(&rom)
        .arg(root().join("bdf-examples/flight/patil_wing.bdf"))
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let text =
        std::fs::read_to_string(root().join("bdf-examples/flight/patil_flutter.toml")).unwrap();
    let aero = root().join("bdf-examples/aero/patil_wing.toml");
    let text = text
        .replace(
            "aero = \"../aero/patil_wing.toml\"",
            &format!("aero = {:?}", aero.display().to_string()),
        )
        .replace("duration_s = 1.8", "duration_s = 0.1");
    assert!(text.contains("duration_s = 0.1") && text.contains(&aero.display().to_string()));
    let case = dir.join("flutter.toml");
    std::fs::write(&case, text).unwrap();
    let run = |structure: &str| {
        let out = dir.join(structure);
        let st = Command::new(bin)
            .args(["trim", "--speed", "36", "--structure", structure, "--rom"])
            .arg(&rom)
            .arg("--out")
            .arg(&out)
            .arg(&case)
            .output()
            .unwrap();
        assert!(
            st.status.success(),
            "{structure}: {}",
            String::from_utf8_lossy(&st.stderr)
        );
        std::fs::read_to_string(out.join("history.csv")).unwrap()
    };
    let (rom_csv, full_csv) = (run("rom"), run("full"));
    // `flexrom fly CASE --structure full` flies the same clamped time response
    let out = dir.join("fly_full");
    let st = Command::new(bin)
        .args(["fly", "--speed", "36", "--structure", "full", "--rom"])
        .arg(&rom)
        .arg("--out")
        .arg(&out)
        .arg(&case)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "fly --structure full: {}",
        String::from_utf8_lossy(&st.stderr)
    );
    let fly_csv = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert_eq!(
        fly_csv, full_csv,
        "fly and trim --structure full fly the same history"
    );
    let (tr, tf) = (
        history_column(&rom_csv, "t_s"),
        history_column(&full_csv, "t_s"),
    );
    assert_eq!(tr.len(), tf.len());
    assert!(tr.iter().zip(&tf).all(|(a, b)| (a - b).abs() < 1e-9));
    assert!(*tf.last().unwrap() > 0.099, "{:?}", tf.last());
    let tw = |csv: &str| history_column(csv, "tip1_tip_twist_deg");
    let (wr, wf) = (tw(&rom_csv), tw(&full_csv));
    let range = wr.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
        - wr.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    assert!(range > 0.0, "the disturbance moves the tip: {wr:?}");
    let worst = wr
        .iter()
        .zip(&wf)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "tip twist over 0.1 s: range {range:.4e} deg, largest ROM - full difference {worst:.4e} deg"
    );
    assert!(worst < 0.05 * range, "{worst} against the range {range}");
    // the CLI's full-order history is the library's
    let rom_model = flexrom::app::rom_file::read_rom(&rom).unwrap();
    let mut c = AeroelasticCase::from_file(&case, Some(&rom)).unwrap();
    c.set_speed(36.0);
    let lib = full_flight(&c, &model(), &rom_model, DynamicsOptions::default());
    assert_eq!(lib.rows.len(), wf.len());
    for (r, v) in lib.rows.iter().zip(&wf) {
        assert!(
            (r.tip_twist_deg[0] - v).abs() < 1e-8 * range,
            "{} {v}",
            r.tip_twist_deg[0]
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
