//! The analysis requests of a Nastran aeroelastic deck (FLUTTER, FLFACT, MKAERO1, TRIM, AESTAT, GUST, TABLED1 and
//! the case control's FMETHOD/TRIM) run by flexrom's own analyses.
//!
//! Checks:
//! 1. each request card reads into its typed item (values as written; FLFACT's THRU form against Nastran's
//!    spacing formula by hand: F1 0.2, FNF 1.0, NF 5, FMID 0.4 give 0.2, 0.28, 0.4, 0.6, 1.0), and a bad field of
//!    each is an error naming the file, line, card and field;
//! 2. a Mach number above 0 (in MKAERO1 or in the FLUTTER's MACH list) is refused by `flexrom stability DECK` with
//!    the file, line, card and reason, before any ROM is read (exit status 1, no panic);
//! 3. `bdf-examples/aero_deck/patil_flutter_deck.bdf` (SOL 145, FLUTTER PK at density ratio 1 of 0.0889 kg/m^3,
//!    34/35/36 m/s, 6 x 12 boxes; its case TOML beside it gives the ROM and the 20-chord wake) against the TOML
//!    flutter case of `tests/stability_patil.rs` (`patil_flutter.toml` at 6 chordwise panels, wake 20 chords,
//!    U dt one panel) swept at the same speeds: every root and the flutter onset equal to 1e-8 relative (the same
//!    lattice corners, riding, wake, time step and sweep, so the same arithmetic: measured bit-identical; 1e-8
//!    leaves room for summation order); the onset itself (35.345 m/s, 21.141 rad/s measured) within 1 % of the
//!    time responses' 35.34 m/s and 21.17 rad/s (`tests/stability_patil.rs`: the same interpolation error bound);
//!    the command (`flexrom stability DECK --rom`) writes the library's summary;
//! 4. `bdf-examples/aero_deck/patil_trim_deck.bdf` (SOL 144, TRIM Q 27.78125 Pa, ANGLEA 2 deg, from the deck
//!    alone) equals `bdf-examples/flight/patil_static.toml` to 1e-8 relative in tip deflection, twist and lift
//!    (as `tests/aero_deck_patil.rs`: the same surface and equations; the speed sqrt(2 Q / rho) and the angle
//!    agree with the TOML's to about 1e-16; measured bit-identical), and `flexrom trim DECK --rom` reports the same
//!    lift;
//! 5. `flexrom fly DECK` refuses a GUST whose dynamic load is in no card, naming it (the flight of a deck's gust:
//!    `tests/aero_deck_gust.rs`), `flexrom trim DECK` without a ROM asks for
//!    `--rom`, `flexrom stability` on a trim deck says it has no flutter request, `inspect` lists the request.

use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::clamped;
use flexrom::app::deck_analysis::{
    deck_case, deck_trim_case, flutter_summary, run_deck_flutter, summary_row,
};
use flexrom::app::stability_run::stability;
use flexrom::bdf::parse_str;
use std::path::{Path, PathBuf};
use std::process::Command;

mod rom_common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn bulk(cards: &str) -> String {
    format!("BEGIN BULK\n{cards}ENDDATA\n")
}

#[test]
fn request_cards_read_and_bad_fields_are_located() {
    let d = parse_str(
        &bulk(
            "FLUTTER,30,PKNL,1,2,3,,4,1.-4\nFLFACT,1,1.0,0.5\nFLFACT,5,0.2,THRU,1.0,5,0.4\n\
             MKAERO1,0.0,,,,,,,,+\n+,0.01,0.1\nAESTAT,501,ANGLEA\n\
             TRIM,1,0.0,27.5,ANGLEA,0.02,URDD3,0.0,,+\n+,ELEV,0.1\nGUST,7,8,0.01,-2.0,30.0\n\
             TABLED1,9,,,,,,,,+\n+,0.0,0.0,0.5,1.0,1.0,0.0,ENDT\n",
        ),
        "req.bdf",
    )
    .unwrap();
    let r = &d.aero.requests;
    let f = &r.flutter[0];
    assert_eq!(
        (
            f.id,
            f.method.name(),
            f.dens,
            f.mach,
            f.rfreq,
            f.nvalue,
            f.eps
        ),
        (30, "PKNL", 1, 2, 3, Some(4), 1e-4)
    );
    assert_eq!(r.flfact[0].values, vec![1.0, 0.5]);
    let want = [0.2, 0.28, 0.4, 0.6, 1.0];
    for (a, b) in r.flfact[1].values.iter().zip(want) {
        assert!((a - b).abs() < 1e-15, "{:?}", r.flfact[1].values);
    }
    assert_eq!(r.flfact[1].values.len(), 5);
    assert_eq!(
        (
            r.mkaero1[0].machs.clone(),
            r.mkaero1[0].reduced_frequencies.clone()
        ),
        (vec![0.0], vec![0.01, 0.1])
    );
    assert_eq!(r.aestat[0].label, "ANGLEA");
    let t = &r.trim[0];
    assert_eq!((t.id, t.q_pa, t.aeqr), (1, 27.5, 1.0));
    let fixed: Vec<(&str, f64)> = t
        .fixed
        .iter()
        .map(|v| (v.label.as_str(), v.value))
        .collect();
    assert_eq!(fixed, vec![("ANGLEA", 0.02), ("URDD3", 0.0), ("ELEV", 0.1)]);
    let g = &r.gust[0];
    assert_eq!(
        (g.id, g.dload, g.wg, g.x0_m, g.v_m_s),
        (7, 8, 0.01, -2.0, 30.0)
    );
    let tab = &r.tabled1[0];
    assert_eq!(tab.points, vec![(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)]);
    assert_eq!((tab.at(0.25), tab.at(0.75), tab.at(2.0)), (0.5, 0.5, 0.0));
    assert_eq!(t.loc.line, 8);

    // (card text, its line in the deck, the field's name, words of the message)
    for (card, field, words) in [
        ("FLUTTER,30,PQ,1,2,3\n", "METHOD", "PQ: K, KE, PK, PKNL"),
        ("FLFACT,5,0.2,THRU,1.0,5,1.5\n", "FMID", "must lie between"),
        ("MKAERO1,0.0,,,,,,,,+\n+,-0.1\n", "Ki", "must be >= 0"),
        ("TRIM,1,0.0,-3.0,ANGLEA,0.02\n", "Q", "must be positive"),
        ("TRIM,1,0.0,3.0,ANGLEA\n", "UXi", "ANGLEA has no value"),
        ("AESTAT,501\n", "LABEL", "blank"),
        ("GUST,7,8,0.01,0.0,0.0\n", "V", "must be positive"),
        (
            "TABLED1,9,LOG,,,,,,,+\n+,0.0,0.0,1.0,1.0,ENDT\n",
            "XAXIS",
            "LINEAR tables only",
        ),
        ("TABLED1,9,,,,,,,,+\n+,0.0,0.0,1.0,1.0\n", "ENDT", "blank"),
    ] {
        let name = card.split(',').next().unwrap();
        let text = bulk(&format!("PARAM,WTMASS,1.0\n{card}"));
        let e = parse_str(&text, "bad.bdf").unwrap_err().to_string();
        println!("{e}");
        assert!(e.contains("bad.bdf:3") || e.contains("bad.bdf:4"), "{e}");
        assert!(e.contains(&format!("card {name}")), "{e}");
        assert!(e.contains(&format!("({field})")), "{e}");
        assert!(e.contains(words), "{e}");
    }
}

/// The flutter deck with its structure written in place of the INCLUDE and `from` replaced by `to`, in a
/// temporary folder; the line of the first line starting with `at`.
fn flutter_variant(from: &str, to: &str, at: &str, tag: &str) -> (PathBuf, usize) {
    flutter_variant_of(&[(from, to)], at, tag)
}

/// [`flutter_variant`] with several replacements.
fn flutter_variant_of(changes: &[(&str, &str)], at: &str, tag: &str) -> (PathBuf, usize) {
    let text =
        std::fs::read_to_string(root().join("bdf-examples/aero_deck/patil_flutter_deck.bdf"))
            .unwrap();
    let structure =
        std::fs::read_to_string(root().join("bdf-examples/flight/patil_wing.bdf")).unwrap();
    let mut text = text.replace("INCLUDE '../flight/patil_wing.bdf'\n", &structure);
    for (from, to) in changes {
        assert!(text.contains(from), "{from}");
        text = text.replace(from, to);
    }
    let line = 1 + text.lines().position(|l| l.starts_with(at)).unwrap();
    let dir = std::env::temp_dir().join(format!("flexrom_deck_requests_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("variant_{tag}.bdf"));
    std::fs::write(&path, text).unwrap();
    (path, line)
}

fn flexrom(args: &[&str], deck: &Path) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(args)
        .arg(deck)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn mach_above_zero_is_refused_with_file_line_and_card() {
    for (from, to, at, card, tag) in [
        (
            "MKAERO1      0.0",
            "MKAERO1      0.5",
            "MKAERO1",
            "MKAERO1",
            "mkaero",
        ),
        (
            "FLFACT         2     0.0",
            "FLFACT         2     0.5",
            "FLFACT         2",
            "FLFACT 2",
            "flfact",
        ),
    ] {
        let (path, line) = flutter_variant(from, to, at, tag);
        let (code, err) = flexrom(&["stability"], &path);
        println!("{err}");
        assert_eq!(code, Some(1), "{err}");
        let at = format!("{}:{line}", path.display());
        assert!(err.contains(&at), "{at}: {err}");
        assert!(err.contains(card) && err.contains("Mach 0 only"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
        let _ = std::fs::remove_file(&path);
    }
}

#[test]
fn deck_commands_refuse_by_name_what_they_do_not_run() {
    // a gust request whose DLOAD is in no card
    let (path, line) = flutter_variant_of(
        &[
            ("  FMETHOD = 30\n", "  FMETHOD = 30\n  GUST = 7\n"),
            (
                "FLUTTER       30",
                "GUST,7,8,0.01,0.0,30.0\nFLUTTER       30",
            ),
        ],
        "GUST,7",
        "gust",
    );
    let (code, err) = flexrom(&["fly"], &path);
    println!("{err}");
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains(&format!("{}:{line}: GUST 7", path.display())),
        "{err}"
    );
    assert!(
        err.contains("dynamic load 8 is in no TLOAD1") && !err.contains("panicked"),
        "{err}"
    );
    let _ = std::fs::remove_file(&path);
    // the trim deck: no ROM without a case beside it; no flutter request in it
    let deck = root().join("bdf-examples/aero_deck/patil_trim_deck.bdf");
    let (code, err) = flexrom(&["trim"], &deck);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("needs a ROM: give --rom"), "{err}");
    let (code, err) = flexrom(&["stability"], &deck);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("asks for no flutter analysis"), "{err}");
    // inspect names the subcase's request
    let out = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .arg("inspect")
        .arg(&deck)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("aeroelastic requests: TRIM = 1"), "{text}");
}

#[test]
fn flutter_request_equals_the_toml_stability_case() {
    let rom = rom_common::patil_wing();
    let deck = root().join("bdf-examples/aero_deck/patil_flutter_deck.bdf");
    let case = deck_case(&deck, None).unwrap();
    let t0 = std::time::Instant::now();
    let runs = run_deck_flutter(&deck, &case, &rom).unwrap();
    println!("deck: {:.1} s", t0.elapsed().as_secs_f64());
    assert_eq!(runs.len(), 1);
    let f = &runs[0];
    assert_eq!(f.runs.len(), 1);
    assert_eq!(f.runs[0].density_kg_m3, 0.0889);
    print!("{}", flutter_summary(f));
    let from_deck = &f.runs[0].report;

    // the TOML case of tests/stability_patil.rs at 6 chordwise panels
    let mut c =
        AeroelasticCase::from_file(&root().join("bdf-examples/flight/patil_flutter.toml"), None)
            .unwrap();
    let nc = 6;
    c.aero.geometry.surfaces[0].panels_chord = nc;
    c.wake_rows = 20 * nc;
    let u = c.speed_m_s;
    if let Some(t) = &mut c.time {
        t.dt_s = 1.0 / nc as f64 / u;
    }
    let t0 = std::time::Instant::now();
    let toml = stability(&c, &rom, &[34.0, 35.0, 36.0]).unwrap();
    println!("TOML: {:.1} s", t0.elapsed().as_secs_f64());

    assert_eq!(from_deck.branches.len(), toml.branches.len());
    let mut worst = 0.0f64;
    for (a, b) in from_deck.branches.iter().zip(&toml.branches) {
        assert_eq!(a.points.len(), 3);
        for (p, q) in a.points.iter().zip(&b.points) {
            assert_eq!(p.speed_m_s, q.speed_m_s);
            let mag = q.growth_rate_1_s.hypot(q.frequency_rad_s);
            let d = (p.growth_rate_1_s - q.growth_rate_1_s)
                .hypot(p.frequency_rad_s - q.frequency_rad_s);
            worst = worst.max(d / mag);
        }
    }
    println!("largest relative root difference: {worst:e}");
    assert!(worst <= 1e-8, "{worst}");
    let onset = |r: &flexrom::stability::sweep::StabilityReport| {
        let fl: Vec<_> = r
            .onsets
            .iter()
            .filter(|o| o.kind == "flutter")
            .cloned()
            .collect();
        assert_eq!(fl.len(), 1, "{:?}", r.onsets);
        (fl[0].speed_m_s, fl[0].frequency_rad_s)
    };
    let (ud, wd) = onset(from_deck);
    let (ut, wt) = onset(&toml);
    println!("flutter: deck {ud:.9} m/s {wd:.9} rad/s, TOML {ut:.9} m/s {wt:.9} rad/s");
    assert!((ud / ut - 1.0).abs() <= 1e-8 && (wd / wt - 1.0).abs() <= 1e-8);
    assert!(
        (ud / 35.34 - 1.0).abs() < 0.01 && (wd / 21.17 - 1.0).abs() < 0.01,
        "{ud} {wd}"
    );

    // the summary's columns of the flutter branch at 36 m/s: k = omega c / (2 V), g = 2 Re s / Im s
    let br = from_deck
        .branches
        .iter()
        .min_by(|a, b| {
            (a.points[2].frequency_rad_s - wd)
                .abs()
                .total_cmp(&(b.points[2].frequency_rad_s - wd).abs())
        })
        .unwrap();
    let p = &br.points[2];
    let row = summary_row(
        p.growth_rate_1_s,
        p.frequency_rad_s,
        p.speed_m_s,
        f.request.reference_chord_m,
    );
    assert_eq!(row.velocity_m_s, 36.0);
    assert!((row.kfreq - p.frequency_rad_s * 0.5 / 36.0).abs() < 1e-15);
    assert!(row.damping > 0.0, "unstable above the onset: {row:?}");

    // the command writes the same summary
    let dir = std::env::temp_dir().join(format!("flexrom_deck_flutter_{}", std::process::id()));
    let rom_file = dir.join("patil.rom.json");
    std::fs::create_dir_all(&dir).unwrap();
    flexrom::app::rom_file::write_rom(&rom_file, &rom).unwrap();
    let out = dir.join("out");
    let (code, err) = flexrom(
        &[
            "stability",
            "--rom",
            rom_file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &deck,
    );
    assert_eq!(code, Some(0), "{err}");
    let written = std::fs::read_to_string(out.join("flutter_summary.txt")).unwrap();
    assert_eq!(written, flutter_summary(f));
    assert!(out.join("flutter30_density1/stability.json").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn trim_request_equals_the_toml_static_case() {
    let rom = rom_common::patil_wing();
    let deck = root().join("bdf-examples/aero_deck/patil_trim_deck.bdf");
    // the deck alone: no case TOML beside it (the ROM path is not read: the tests' ROM is in memory)
    assert!(!deck.with_extension("toml").exists());
    let (from_deck, req) = deck_trim_case(&deck, Some(Path::new("unused.rom.json"))).unwrap();
    let toml =
        AeroelasticCase::from_file(&root().join("bdf-examples/flight/patil_static.toml"), None)
            .unwrap();
    println!(
        "TRIM {}: {} m/s, alpha {} rad (TOML {} m/s, {} rad)",
        req.trim_id, from_deck.speed_m_s, from_deck.alpha_rad, toml.speed_m_s, toml.alpha_rad
    );
    assert!((from_deck.speed_m_s / toml.speed_m_s - 1.0).abs() < 1e-15);
    assert!((from_deck.alpha_rad / toml.alpha_rad - 1.0).abs() < 1e-15);
    assert_eq!(from_deck.air.density_kg_m3, toml.air.density_kg_m3);
    assert!(from_deck.clamped && !from_deck.gravity && from_deck.symmetry_plane);
    let answer = |case: &AeroelasticCase| {
        let ac = case.aircraft(&rom).unwrap();
        let (sol, _) = clamped(case, &ac, &flexrom::progress::Silent).unwrap();
        let u = rom.displacement(&sol.point.state.q);
        let g = rom.grids.iter().position(|g| g.id == 33).unwrap();
        [u[6 * g + 2], u[6 * g + 4], sol.root_force_b.z]
    };
    let (want, got) = (answer(&toml), answer(&from_deck));
    for k in 0..3 {
        let rel = (got[k] - want[k]).abs() / want[k].abs();
        println!(
            "quantity {k}: deck {:.12e}, TOML {:.12e}, relative difference {rel:e}",
            got[k], want[k]
        );
        assert!(rel <= 1e-8, "quantity {k}: {} vs {}", got[k], want[k]);
    }

    // the command: the same solution in its report
    let dir = std::env::temp_dir().join(format!("flexrom_deck_trim_{}", std::process::id()));
    let rom_file = dir.join("patil.rom.json");
    std::fs::create_dir_all(&dir).unwrap();
    flexrom::app::rom_file::write_rom(&rom_file, &rom).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args([
            "trim",
            "--json",
            "--rom",
            rom_file.to_str().unwrap(),
            "--out",
        ])
        .arg(dir.join("out"))
        .arg(&deck)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let lift = j["root_force_n"][2].as_f64().unwrap();
    println!("flexrom trim DECK: root force z {lift:.12e} N");
    assert!(
        (lift - got[2]).abs() <= 1e-12 * got[2].abs(),
        "{lift} vs {}",
        got[2]
    );
    let _ = std::fs::remove_dir_all(&dir);
}
