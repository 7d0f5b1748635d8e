//! `flexrom fly DECK`: a Nastran deck's gust request (SOL 146: GUST, TLOAD1, TABLED1) flown by the flight engine.
//!
//! `bdf-examples/aero_deck/patil_gust_deck.bdf` asks for the clamped Patil wing's response to a 1-cos gust of
//! 1 m/s peak over 4 m at 25 m/s written as a TABLED1 of T(t) = (1 - cos(2 pi t / tau)) / 2, tau = 0.16 s, at 101
//! points h = 1.6 ms apart; `patil_gust_1cos.toml` is the same flight with the TOML [[gust]] 1-cos.
//!
//! Checks:
//! 1. the request: WG 0.04 rad, X0 -1 m, V 25 m/s, the AERO density, one time function; the deck's case flies at
//!    V and that density;
//! 2. the deck's gust field against the 1-cos at every 1 mm of penetration over [-1, 5] m: within the linear
//!    interpolation bound h^2/8 max|T''| A with max|T''| = (2 pi / tau)^2 / 2 (eps = (h / tau)^2 pi^2 / 4 =
//!    2.47e-4 of the peak A = 1 m/s; 1e-12 added for round-off);
//! 3. the flight of the deck equals the flight of the TOML case with the same table written as a TOML tabulated
//!    gust (xi_i = V t_i [m]) to 1e-12 of the tip excursion (the same gust field to round-off through the same
//!    loop: expected bit-identical);
//! 4. the flight of the deck against the TOML 1-cos: the tip excursion histories within 10 eps of the largest
//!    excursion. Why 10: the interpolation error of a smooth T is, averaged over each interval, -(h^2/12) T''(t),
//!    and for the 1-cos -(h^2/12) T'' = c (T - 1/2) on [0, tau] with c = (4/3) eps: a 1-cos gust scaled by c plus
//!    a rectangular pulse of -c/2 over the gust's duration (whose response is at most about twice the 1-cos one's,
//!    its area being twice); the wing's response to the error is then about 2 c = 2.7 eps of the excursion (the
//!    response is linear in so small a gust), and the ripple within the intervals (zero mean, h = 1.6 ms against
//!    the 0.16-s period of the ROM's highest mode, 39.3 rad/s) is filtered further; 10 eps leaves a factor near 4
//!    (measured: 7.7e-6 of the excursion, the gust field's error 2.466e-4 m/s against its bound 2.467e-4);
//! 5. the command `flexrom fly DECK --rom` writes the same history (CSV at 10 significant digits: 1e-8 of the
//!    excursion), and a TLOAD1 whose TABLED1 is missing is refused naming the card and line.

use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{TimeRecord, clamped, time_run};
use flexrom::app::deck_gust::deck_gust_case;
use flexrom::math::Vec3;
use std::path::PathBuf;
use std::process::Command;

mod rom_common;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("bdf-examples/aero_deck")
}

fn fly(case: &AeroelasticCase, rom: &flexrom::rom::model::ReducedModel) -> TimeRecord {
    let ac = case.aircraft(rom).unwrap();
    let (sol, solver) = clamped(case, &ac, &flexrom::progress::Silent).unwrap();
    let rec = time_run(case, &ac, solver, sol.point, &flexrom::progress::Silent).unwrap();
    assert!(rec.stopped.is_none(), "{:?}", rec.stopped);
    rec
}

/// The tip excursion history (from the first row).
fn excursion(rec: &TimeRecord) -> Vec<f64> {
    let z0 = rec.rows[0].tip_m[0];
    rec.rows.iter().map(|r| r.tip_m[0] - z0).collect()
}

/// The largest difference of two histories and the largest |value| of the first.
fn compare(a: &[f64], b: &[f64]) -> (f64, f64) {
    assert_eq!(a.len(), b.len());
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    (d, a.iter().map(|x| x.abs()).fold(0.0, f64::max))
}

#[test]
fn deck_gust_flies_as_the_toml_gust() {
    let deck = dir().join("patil_gust_deck.bdf");
    let (case, req) = deck_gust_case(&deck, None).unwrap();
    // 1. the request and the case
    assert_eq!(
        (req.gust_id, req.dload, req.wg, req.x0_m, req.speed_m_s),
        (10, 20, 0.04, -1.0, 25.0)
    );
    assert_eq!(req.functions.len(), 1);
    assert_eq!(req.functions[0].points.len(), 101);
    assert_eq!((case.speed_m_s, case.air.density_kg_m3), (25.0, 0.0889));
    assert!(case.clamped && case.gusts.len() == 1);

    // 2. the gust field against the 1-cos
    let cos_text = std::fs::read_to_string(dir().join("patil_gust_1cos.toml")).unwrap();
    let cos_path = dir().join("patil_gust_1cos.toml");
    let cos = AeroelasticCase::from_text(&cos_path, &cos_text, None).unwrap();
    let (tau, h, a) = (0.16, 0.0016, 1.0);
    let eps = (h / tau) * (h / tau) * std::f64::consts::PI.powi(2) / 4.0;
    let mut worst = 0.0f64;
    for k in 0..=6000 {
        let x = -1.0 - (-1.0 + 1e-3 * k as f64); // xi = X0 - x from -1 m to 5 m
        let p = Vec3::new(x, 3.0, 0.0);
        let d = (case.gusts[0].velocity(&p) - cos.gusts[0].velocity(&p)).norm();
        worst = worst.max(d);
    }
    println!(
        "gust field: largest difference from the 1-cos {worst:.4e} m/s, bound {:.4e} m/s",
        eps * a
    );
    assert!(worst <= eps * a + 1e-12, "{worst} against {}", eps * a);

    // 3. the deck against the same table as a TOML tabulated gust
    let rom = rom_common::patil_wing();
    let table: Vec<String> = req.functions[0]
        .points
        .iter()
        .map(|&(t, y)| format!("[{:?}, {:?}]", 25.0 * t, y))
        .collect();
    let tab_text = cos_text.replace(
        "profile = \"one_minus_cosine\"\namplitude_m_s = 1.0\nlength_m = 4.0\n",
        &format!(
            "profile = \"tabulated\"\namplitude_m_s = 1.0\npoints = [{}]\n",
            table.join(", ")
        ),
    );
    assert_ne!(tab_text, cos_text);
    let tab = AeroelasticCase::from_text(&cos_path, &tab_text, None).unwrap();
    let t0 = std::time::Instant::now();
    let from_deck = fly(&case, &rom);
    println!(
        "deck flight: {} steps in {:.1} s",
        from_deck.steps,
        t0.elapsed().as_secs_f64()
    );
    let (ed, et, ec) = (
        excursion(&from_deck),
        excursion(&fly(&tab, &rom)),
        excursion(&fly(&cos, &rom)),
    );
    let (d, peak) = compare(&ed, &et);
    println!(
        "deck against the TOML table: largest tip difference {d:.3e} m, largest excursion {peak:.6e} m"
    );
    assert!(peak > 1e-3, "the gust moves the tip: {peak}");
    assert!(d <= 1e-12 * peak, "{d} against {peak}");

    // 4. the deck against the TOML 1-cos
    let (d, peak) = compare(&ed, &ec);
    println!(
        "deck against the TOML 1-cos: largest tip difference {d:.3e} m ({:.3e} of the excursion; eps {eps:.3e})",
        d / peak
    );
    assert!(d <= 10.0 * eps * peak, "{d} against {}", 10.0 * eps * peak);

    // 5. the command writes the same history
    let tmp = std::env::temp_dir().join(format!("flexrom_deck_gust_{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let rom_file = tmp.join("patil.rom.json");
    flexrom::app::rom_file::write_rom(&rom_file, &rom).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(["fly", "--rom", rom_file.to_str().unwrap(), "--out"])
        .arg(tmp.join("out"))
        .arg(&deck)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.contains("GUST 10 (subcase 1)"), "{err}");
    let csv = std::fs::read_to_string(tmp.join("out/history.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = head.iter().position(|h| *h == "tip1_tip_z_m").unwrap();
    let tips: Vec<f64> = lines
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    let z0 = from_deck.rows[0].tip_m[0];
    let (d, peak) = compare(&ed, &tips.iter().map(|z| z - z0).collect::<Vec<_>>());
    println!("flexrom fly DECK: history.csv's tip within {d:.3e} m of the library's");
    assert!(d <= 1e-8 * peak, "{d} against {peak}");
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn a_gust_without_its_table_is_refused_by_card_and_line() {
    let text = std::fs::read_to_string(dir().join("patil_gust_deck.bdf")).unwrap();
    let text = text.replace("TLOAD1,20,40,0.0,LOAD,30", "TLOAD1,20,40,0.0,LOAD,31");
    let line = 1 + text.lines().position(|l| l.starts_with("TLOAD1")).unwrap();
    let tmp = std::env::temp_dir().join(format!("flexrom_deck_gust_bad_{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let deck = tmp.join("no_table.bdf");
    std::fs::write(
        &deck,
        text.replace(
            "INCLUDE '../flight/patil_wing.bdf'",
            &format!(
                "INCLUDE '{}'",
                dir().join("../flight/patil_wing.bdf").display()
            ),
        ),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(["fly", "--rom", "unused.rom.json"])
        .arg(&deck)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    println!("{err}");
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains(&format!("{}:{line}: TLOAD1 20", deck.display()))
            && err.contains("no TABLED1 31")
            && !err.contains("panicked"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}
