//! The aerodynamic cards of a Nastran deck and the splines built from them.
//!
//! Checks:
//! 1. the corpus decks `aero_static_wing.bdf` and `aero_flutter.bdf` read (library and `flexrom inspect`) with
//!    every aero card counted and none of the modelled ones unsupported; their request cards (AESTAT, TRIM,
//!    MKAERO1, FLUTTER, FLFACT) are read, not read past: no finding names them and `--strict` accepts both;
//! 2. a CAERO1 referencing a missing PAERO1, AEFACT or CP, a spline over a missing SET1 or a SET1 naming a
//!    missing grid, and a box range outside its CAERO1 are errors naming the file, line and card;
//! 3. SPLINE1, SPLINE4 (plate) and SPLINE2 (beam) reproduce a rigid-body motion (translation and small rotation)
//!    and a linear field to 1e-12 m (displacements of order 0.1 m on a 10 m wing: the plate spline's LU solve
//!    on 20 grids loses a few digits of 1e-16, far below 1e-12), and conserve work (u_a . F_a = u_s . G^T F_a)
//!    to 1e-12 relative (one product in two orders of summation);
//! 4. a plate spline of 2,000 boxes (2,211 corners) over 500 grids is built and timed: 0.54 s measured in the test
//!    profile (opt-level 1); the bound is 5 s, for two cores shared with other builds.

use flexrom::aero::spline::plate_spline;
use flexrom::app::aero_case_deck::{PanelSpline, panel_splines, read_deck_aero};
use flexrom::math::Vec3;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn flexrom(args: &[&str], deck: &Path) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(args)
        .arg(deck)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn corpus_aero_decks_read_with_every_card_counted() {
    for (name, cards, requests) in [
        (
            "aero_static_wing.bdf",
            &[
                ("AERO", 1),
                ("AEROS", 1),
                ("CAERO1", 1),
                ("PAERO1", 1),
                ("SET1", 1),
                ("SPLINE1", 1),
            ][..],
            &["AESTAT", "TRIM"][..],
        ),
        (
            "aero_flutter.bdf",
            &[
                ("AEFACT", 1),
                ("AERO", 1),
                ("CAERO1", 1),
                ("PAERO1", 1),
                ("SET1", 1),
                ("SPLINE2", 1),
            ][..],
            &["MKAERO1", "FLUTTER", "FLFACT"][..],
        ),
    ] {
        let path = root().join("bdf-examples/corpus").join(name);
        let (aero, _) = read_deck_aero(std::slice::from_ref(&path)).unwrap();
        assert_eq!(aero.panels.len(), 1);
        assert_eq!(aero.splines.len(), 1);
        let (code, out, err) = flexrom(&["inspect", "--json"], &path);
        assert_eq!(code, Some(0), "{name}: {err}");
        let j: serde_json::Value = serde_json::from_str(&out).unwrap();
        for (card, n) in cards {
            assert_eq!(j["cards"][card], *n, "{name}: {card}");
            assert!(
                j["unsupported"].get(card).is_none(),
                "{name}: {card} unsupported"
            );
        }
        let warnings = j["warnings"].to_string();
        for card in requests {
            assert!(
                j["unsupported"].get(card).is_none() && j["cards"][card].as_u64() >= Some(1),
                "{name}: {card} read"
            );
            assert!(
                !warnings.contains(&format!("{card}: an aerodynamic card flexrom reads past")),
                "{name}: {warnings}"
            );
        }
        let (code, _, err) = flexrom(&["inspect", "--strict"], &path);
        assert_eq!(
            code,
            Some(0),
            "{name}: --strict reads the request cards: {err}"
        );
    }
    // the flutter deck's chordwise AEFACT (0, 0.25, 0.5, 1) gives 3 boxes of unequal chord
    let (aero, _) = read_deck_aero(&[root().join("bdf-examples/corpus/aero_flutter.bdf")]).unwrap();
    assert_eq!(aero.panels[0].chord_fractions, vec![0.0, 0.25, 0.5, 1.0]);
    assert_eq!(aero.panels[0].n_boxes(), 12);
}

/// The error of the Patil deck (its structure written in place of the INCLUDE) with one text replaced, and the
/// line of the card starting with `at` in that text.
fn error_of(from: &str, to: &str, at: &str) -> (String, usize) {
    let text =
        std::fs::read_to_string(root().join("bdf-examples/aero_deck/patil_wing_aero.bdf")).unwrap();
    let structure =
        std::fs::read_to_string(root().join("bdf-examples/flight/patil_wing.bdf")).unwrap();
    assert!(text.contains(from), "{from}");
    let text = text
        .replace("INCLUDE '../flight/patil_wing.bdf'\n", &structure)
        .replace(from, to);
    let line = 1 + text.lines().position(|l| l.starts_with(at)).unwrap();
    let dir = std::env::temp_dir().join(format!("flexrom_aero_deck_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("bad_{}.bdf", from.len() * 1000 + to.len()));
    std::fs::write(&path, text).unwrap();
    let e = read_deck_aero(std::slice::from_ref(&path))
        .unwrap_err()
        .to_string();
    let _ = std::fs::remove_file(&path);
    (e, line)
}

#[test]
fn missing_references_and_boxes_outside_the_panel_are_located_errors() {
    for (from, to, at, words) in [
        (
            "PAERO1      1000",
            "PAERO1      1009",
            "CAERO1",
            &["CAERO1 1001", "PAERO1 1000"][..],
        ),
        (
            "1000       0      12",
            "1000       7      12",
            "CAERO1",
            &["CAERO1 1001", "CP 7"][..],
        ),
        (
            "      12      12          ",
            "              12      55  ",
            "CAERO1",
            &["CAERO1 1001", "AEFACT (LSPAN) 55"][..],
        ),
        (
            "SET1          10",
            "SET1          11",
            "SPLINE2",
            &["SPLINE2 2001", "SET1 10"][..],
        ),
        (
            "THRU      33",
            "THRU      34",
            "SET1",
            &["SET1 10", "GRID 34"][..],
        ),
        (
            "1001    1144",
            "1001    1145",
            "SPLINE2",
            &["SPLINE2 2001", "box 1145", "1001..1144"][..],
        ),
    ] {
        let (e, line) = error_of(from, to, at);
        assert!(
            e.contains(&format!(".bdf:{line}")),
            "{from}: line {line}: {e}"
        );
        for w in words {
            assert!(e.contains(w), "{from}: '{w}': {e}");
        }
    }
}

/// A deck of a flat 10 m x 1 m wing (CAERO1 of 8 x 3 boxes) with plate or beam splines over its grids.
fn wing(splines: &str, grids: &str) -> (PanelSpline, Vec<Vec3>, Vec<Vec3>) {
    let text = format!(
        "{grids}PAERO1,1\nCAERO1,100,1,,8,3,,,1,+\n+,0.,0.,0.,1.,0.,10.,0.,1.\n{splines}AEROS,0,0,1.,20.,10.,1\n"
    );
    let dir = std::env::temp_dir().join(format!("flexrom_aero_spline_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("wing_{}.bdf", splines.len() + grids.len()));
    std::fs::write(&path, text).unwrap();
    let (aero, model) = read_deck_aero(std::slice::from_ref(&path)).unwrap();
    let _ = std::fs::remove_file(&path);
    let ps = panel_splines(&aero, &model).unwrap().remove(0);
    assert_eq!(ps.uncovered, 0);
    let gx = ps.grids.iter().map(|&g| model.grids[g].x).collect();
    (ps, gx, aero.panels[0].corner_grid())
}

/// 4 x 5 grids spread over the wing's plane (not on the box corners).
fn plate_grids() -> String {
    let mut s = String::new();
    for i in 0..4 {
        for j in 0..5 {
            let (x, y) = (0.1 + 0.27 * i as f64, 0.3 + 2.3 * j as f64 + 0.1 * i as f64);
            s += &format!("GRID,{},,{x:.3},{y:.3},0.\n", 1 + 5 * i + j);
        }
    }
    s
}

/// 11 grids on the line x = 0.4 (the elastic axis).
fn beam_grids() -> String {
    (0..11)
        .map(|k| format!("GRID,{},,0.4,{}.,0.\n", k + 1, k))
        .collect()
}

/// Max |G u_s - want(p)| over the corners, for grid motions `us(x)` (6 values).
fn worst(
    ps: &PanelSpline,
    gx: &[Vec3],
    corners: &[Vec3],
    us: impl Fn(&Vec3) -> [f64; 6],
    want: impl Fn(&Vec3) -> Vec3,
) -> f64 {
    let u: Vec<f64> = gx.iter().flat_map(us).collect();
    ps.g.displacements(&u)
        .iter()
        .zip(corners)
        .map(|(d, p)| (d - want(p)).norm())
        .fold(0.0, f64::max)
}

#[test]
fn splines_reproduce_rigid_motions_and_linear_fields_and_conserve_work() {
    let t = Vec3::new(0.03, -0.02, 0.1);
    let w = Vec3::new(0.01, -0.02, 0.005);
    let rigid_us = |x: &Vec3| {
        let u = t + w.cross(x);
        [u.x, u.y, u.z, w.x, w.y, w.z]
    };
    let rigid = |p: &Vec3| t + w.cross(p);
    let a = nalgebra::Matrix3::new(0.01, -0.003, 0.0, 0.002, 0.004, 0.0, -0.02, 0.012, 0.0);
    for (name, splines) in [
        (
            "SPLINE1",
            "SET1,7,1,THRU,20\nSPLINE1,200,100,100,123,7\n".to_string(),
        ),
        (
            "SPLINE4",
            "SET1,7,1,THRU,20\nAELIST,8,100,THRU,123\nSPLINE4,200,100,8,,7\n".to_string(),
        ),
        (
            "two SPLINE1",
            "SET1,7,1,THRU,20\nSPLINE1,200,100,100,111,7\nSPLINE1,201,100,112,123,7\n".to_string(),
        ),
    ] {
        let (ps, gx, corners) = wing(&splines, &plate_grids());
        let e_rigid = worst(&ps, &gx, &corners, rigid_us, rigid);
        // any linear field of the in-plane coordinates, each component
        let lin = |x: &Vec3| t + a * x;
        let e_lin = worst(
            &ps,
            &gx,
            &corners,
            |x| {
                let u = lin(x);
                [u.x, u.y, u.z, 0.0, 0.0, 0.0]
            },
            lin,
        );
        println!("{name}: rigid {e_rigid:.2e} m, linear {e_lin:.2e} m");
        assert!(
            e_rigid <= 1e-12 && e_lin <= 1e-12,
            "{name}: {e_rigid} {e_lin}"
        );
        work(&ps, &gx, name);
    }
    // SPLINE2: rigid motion, and a beam motion linear along the axis (translation and rotation)
    let (ps, gx, corners) = wing(
        "SET1,7,1,THRU,11\nSPLINE2,200,100,100,123,7,0.,1.,,+\n+,0.,0.\n",
        &beam_grids(),
    );
    let e_rigid = worst(&ps, &gx, &corners, rigid_us, rigid);
    let (u0, u1, th0, th1) = (
        Vec3::new(0.0, 0.0, 0.02),
        Vec3::new(0.001, 0.0, 0.01),
        Vec3::new(0.0, 0.01, 0.0),
        Vec3::new(0.002, 0.003, -0.001),
    );
    let beam_us = |x: &Vec3| {
        let (u, th) = (u0 + x.y * u1, th0 + x.y * th1);
        [u.x, u.y, u.z, th.x, th.y, th.z]
    };
    let beam = |p: &Vec3| {
        let (u, th) = (u0 + p.y * u1, th0 + p.y * th1);
        u + th.cross(&(p - Vec3::new(0.4, p.y, 0.0)))
    };
    let e_lin = worst(&ps, &gx, &corners, beam_us, beam);
    println!("SPLINE2: rigid {e_rigid:.2e} m, linear beam motion {e_lin:.2e} m");
    assert!(
        e_rigid <= 1e-12 && e_lin <= 1e-12,
        "SPLINE2: {e_rigid} {e_lin}"
    );
    work(&ps, &gx, "SPLINE2");
    // DTHY < 0: the twist is not carried chordwise
    let (ps, gx, corners) = wing(
        "SET1,7,1,THRU,11\nSPLINE2,200,100,100,123,7,0.,1.,,+\n+,0.,-1.\n",
        &beam_grids(),
    );
    let twist = worst(
        &ps,
        &gx,
        &corners,
        |_| [0.0, 0.0, 0.0, 0.0, 0.01, 0.0],
        |_| Vec3::zeros(),
    );
    assert!(twist <= 1e-15, "{twist}");
}

/// u_a . F_a = u_s . G^T F_a for an arbitrary motion and arbitrary corner loads.
fn work(ps: &PanelSpline, gx: &[Vec3], name: &str) {
    let us: Vec<f64> = (0..6 * gx.len())
        .map(|k| ((k * 7919) % 101) as f64 / 101.0 - 0.5)
        .collect();
    let ua = ps.g.displacements(&us);
    let fa: Vec<Vec3> = (0..ua.len())
        .map(|k| {
            Vec3::new(
                ((k * 31) % 17) as f64 - 8.0,
                ((k * 13) % 11) as f64 - 5.0,
                ((k * 7) % 5) as f64,
            )
        })
        .collect();
    let wa: f64 = ua.iter().zip(&fa).map(|(u, f)| u.dot(f)).sum();
    let fs = ps.g.loads(&fa);
    let ws: f64 = us.iter().zip(&fs).map(|(u, f)| u * f).sum();
    println!("{name}: work {wa:.6e} (lattice) vs {ws:.6e} (structure)");
    assert!(
        (wa - ws).abs() <= 1e-12 * wa.abs().max(1.0),
        "{name}: {wa} vs {ws}"
    );
}

#[test]
fn plate_spline_of_2000_boxes_and_500_grids_is_timed() {
    // 25 x 20 grids on a 20 m x 2 m wing; 200 x 10 boxes: 201 x 11 corners
    let grids: Vec<Vec3> = (0..500)
        .map(|k| {
            Vec3::new(
                0.05 + 0.09 * (k % 20) as f64 + 0.01 * (k / 20) as f64,
                0.4 * (k / 20) as f64 + 0.1,
                0.0,
            )
        })
        .collect();
    let corners: Vec<Vec3> = (0..11)
        .flat_map(|i| (0..201).map(move |j| Vec3::new(0.2 * i as f64, 0.1 * j as f64, 0.0)))
        .collect();
    let t0 = std::time::Instant::now();
    let g = plate_spline(
        &grids,
        &corners,
        &Vec3::zeros(),
        &nalgebra::Matrix3::identity(),
        0.0,
    )
    .unwrap();
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "plate spline, 2000 boxes ({} corners), 500 grids: {secs:.3} s (this profile)",
        corners.len()
    );
    assert_eq!((g.n_points(), g.n_grids()), (2211, 500));
    // constants are reproduced on every corner (the rigid-body terms)
    let us: Vec<f64> = (0..500)
        .flat_map(|_| [0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
        .collect();
    let e = g
        .displacements(&us)
        .iter()
        .map(|d| (d.z - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(e <= 1e-9, "{e}");
    assert!(secs < 5.0, "{secs}");
}

#[test]
fn export_case_writes_the_lattice_that_flexrom_aero_reads() {
    let deck = root().join("bdf-examples/aero_deck/patil_wing_aero.bdf");
    let dir = std::env::temp_dir().join(format!("flexrom_export_case_{}", std::process::id()));
    let (code, out, err) = flexrom(
        &["aero", "--export-case", "--out", dir.to_str().unwrap()],
        &deck,
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("1 panel(s), 144 box(es)"), "{out}");
    let path = dir.join("patil_wing_aero_lattice.toml");
    let case = flexrom::app::aero_case::AeroCase::from_file(&path).unwrap();
    let toml = flexrom::app::aero_case::AeroCase::from_file(
        &root().join("bdf-examples/aero/patil_wing.toml"),
    )
    .unwrap();
    let (a, b) = (
        case.geometry.surfaces[0].grid(0.0),
        toml.geometry.surfaces[0].grid(0.0),
    );
    assert!(
        a.corners
            .iter()
            .zip(&b.corners)
            .all(|(p, q)| (p - q).norm() <= 1e-12)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_aero_fields_name_the_card_field_and_line() {
    for (text, words) in [
        (
            "PAERO1,1\nCAERO1,100,1,,,4,,,1,+\n+,0.,0.,0.,1.,0.,10.,0.,1.\n",
            &["t.bdf:2", "CAERO1", "NSPAN", "AEFACT in LSPAN"][..],
        ),
        (
            "CAERO1,100,1,,8,3,,,1,+\n+,0.,0.,0.,0.,0.,10.,0.,0.\n",
            &["t.bdf:2", "CAERO1", "X12", "no chord"][..],
        ),
        (
            "SPLINE1,200,100,110,101,7\n",
            &["t.bdf:1", "SPLINE1", "BOX2", "below BOX1"][..],
        ),
        (
            "SPLINE1,200,100,100,101,7,,FPS\n",
            &["SPLINE1", "METH", "IPS"][..],
        ),
        ("SET1,7,5,THRU,2\n", &["SET1", "descending"][..]),
        (
            "AEROS,0,0,1.,-4.,2.,1\n",
            &["AEROS", "REFB", "positive"][..],
        ),
        (
            "AESURF,1,FLAP,0,20,,,,,+\n+,,,0.5,-0.5\n",
            &["t.bdf:2", "AESURF", "PULIM"][..],
        ),
    ] {
        let e = flexrom::bdf::parse_str(text, "t.bdf")
            .unwrap_err()
            .to_string();
        for w in words {
            assert!(e.contains(w), "{text}: '{w}': {e}");
        }
    }
}
