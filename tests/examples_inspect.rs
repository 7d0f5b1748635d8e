//! End-to-end checks of the decks in `bdf-examples/`: every deck inspects (exit 0) with the card
//! counts and mass properties stated in its header; `formats.bdf` is the same model as its plain
//! twin; every deck in `bad/` fails with exit 1 (never a panic) and a message naming the file,
//! the line and, where it applies, the card and field; the unsupported-card deck succeeds and
//! lists the card. Expected numbers come from the deck headers (hand calculations and an
//! independent script), not from flexrom.

use flexrom::bdf::parse_files;
use flexrom::model::{GridId, Model};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("bdf-examples")
}

struct Run {
    status: Option<i32>,
    stdout: String,
    stderr: String,
}

fn inspect(paths: &[PathBuf], json: bool) -> Run {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_flexrom"));
    cmd.arg("inspect").args(paths);
    if json {
        cmd.arg("--json");
    }
    let out = cmd.output().expect("flexrom runs");
    Run {
        status: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn inspect_json(paths: &[PathBuf]) -> serde_json::Value {
    let run = inspect(paths, true);
    assert_eq!(
        run.status,
        Some(0),
        "flexrom inspect {paths:?} failed:\n{}",
        run.stderr
    );
    serde_json::from_str(&run.stdout).unwrap_or_else(|e| {
        panic!(
            "inspect --json of {paths:?} is not one JSON document ({e}):\n{}",
            run.stdout
        )
    })
}

/// Expected content of one example deck (from its header comment).
struct Expect {
    files: &'static [&'static str],
    cards: &'static [(&'static str, usize)],
    mass_kg: f64,
    cg_m: [f64; 3],
    /// Inertia tensor about the CG (basic frame, off-diagonal = -sum m x y), when the header
    /// states it for flexrom's mass model (continuous beam mass, no section rotary inertia).
    inertia: Option<[[f64; 3]; 3]>,
    subcases: &'static [(u32, Option<u32>, Option<u32>)],
}

fn expectations() -> Vec<Expect> {
    vec![
        Expect {
            files: &["cantilever.bdf"],
            cards: &[
                ("CBEAM", 20),
                ("FORCE", 1),
                ("GRAV", 1),
                ("GRID", 21),
                ("LOAD", 1),
                ("MAT1", 1),
                ("MOMENT", 1),
                ("PBEAM", 1),
                ("SPC1", 1),
            ],
            mass_kg: 3.24,
            cg_m: [1.0, 0.0, 0.0],
            inertia: Some([[0.0, 0.0, 0.0], [0.0, 1.08, 0.0], [0.0, 0.0, 1.08]]),
            subcases: &[
                (1, Some(10), Some(1)),
                (2, Some(20), Some(1)),
                (3, Some(30), Some(1)),
            ],
        },
        Expect {
            files: &["cantilever_skew.bdf"],
            cards: &[
                ("CBEAM", 10),
                ("FORCE", 2),
                ("GRID", 11),
                ("MAT1", 1),
                ("PBEAM", 1),
                ("SPC1", 1),
            ],
            mass_kg: 23.55,
            cg_m: [0.5, 1.0, 1.0],
            inertia: Some(SKEW_INERTIA),
            subcases: &[(1, Some(1), Some(1)), (2, Some(2), Some(1))],
        },
        Expect {
            files: &["cantilever_skew_bar.bdf"],
            cards: &[
                ("CBAR", 10),
                ("FORCE", 2),
                ("GRID", 12),
                ("MAT1", 1),
                ("PBAR", 1),
                ("SPC1", 1),
            ],
            mass_kg: 23.55,
            cg_m: [0.5, 1.0, 1.0],
            inertia: Some(SKEW_INERTIA),
            subcases: &[(1, Some(1), Some(1)), (2, Some(2), Some(1))],
        },
        Expect {
            files: &["coords.bdf"],
            cards: &[
                ("CBEAM", 6),
                ("CONM2", 3),
                ("CORD1R", 1),
                ("CORD2R", 2),
                ("FORCE", 1),
                ("GRID", 7),
                ("MAT1", 1),
                ("PBEAM", 1),
                ("SPC1", 1),
            ],
            mass_kg: 3.5,
            cg_m: [6.0 / 7.0, 7.4 / 7.0, 13.0 / 7.0],
            inertia: Some([
                [6.297_142_857, 0.221_428_571, 4.321_428_571],
                [0.221_428_571, 10.677_142_857, -0.228_571_429],
                [4.321_428_571, -0.228_571_429, 4.417_142_857],
            ]),
            subcases: &[],
        },
        Expect {
            files: &["formats.bdf"],
            cards: FORMATS_CARDS,
            mass_kg: 25.45,
            cg_m: FORMATS_CG,
            inertia: Some(FORMATS_INERTIA),
            subcases: &[(1, Some(1), Some(1)), (2, Some(2), Some(1))],
        },
        Expect {
            files: &["formats_plain.bdf"],
            cards: FORMATS_CARDS,
            mass_kg: 25.45,
            cg_m: FORMATS_CG,
            inertia: Some(FORMATS_INERTIA),
            subcases: &[(1, Some(1), Some(1)), (2, Some(2), Some(1))],
        },
        Expect {
            files: &["rigid_masses.bdf"],
            cards: &[
                ("CONM2", 4),
                ("GRID", 5),
                ("RBAR", 1),
                ("RBAR1", 1),
                ("RBE2", 1),
                ("SPC1", 1),
            ],
            mass_kg: 5.0,
            cg_m: [0.3, 0.6, 0.18],
            inertia: Some([
                [6.398, 0.89, 0.27],
                [0.89, 4.108, -2.46],
                [0.27, -2.46, 6.36],
            ]),
            subcases: &[],
        },
        Expect {
            files: &["sections.bdf"],
            cards: &[
                ("CBAR", 8),
                ("CBEAM", 9),
                ("GRID", 19),
                ("MAT1", 1),
                ("PBARL", 8),
                ("PBEAM", 1),
                ("PBEAML", 8),
                ("SPC1", 1),
            ],
            mass_kg: 91.144_305_22,
            cg_m: [4.217_746_98, 0.477_782_48, 0.0],
            inertia: None,
            subcases: &[],
        },
        Expect {
            files: &["xhale.bdf"],
            cards: XHALE_CARDS,
            mass_kg: 10.861_922,
            cg_m: [0.008_650_885, -0.000_946_060_5, 0.001_180_824],
            inertia: Some([
                [25.012_299, 0.003_033_693, 0.001_265_294],
                [0.003_033_693, 0.594_145_34, 0.000_103_007_6],
                [0.001_265_294, 0.000_103_007_6, 25.515_769],
            ]),
            subcases: &[],
        },
        Expect {
            files: &["xhale_mirrored.bdf"],
            cards: XHALE_CARDS,
            mass_kg: 10.861_922,
            cg_m: [0.008_650_885, 0.0, 0.001_180_824],
            inertia: Some([
                [24.968_536, 0.0, 0.001_265_294],
                [0.0, 0.594_145_34, 0.0],
                [0.001_265_294, 0.0, 25.487_194],
            ]),
            subcases: &[],
        },
    ]
}

/// The card counts of `xhale.bdf` and of its mirror-symmetric variant.
const XHALE_CARDS: &[(&str, usize)] = &[
    ("CBEAM", 60),
    ("CONM2", 89),
    ("GRID", 185),
    ("MAT1", 1),
    ("PBEAM", 1),
    ("RBAR1", 64),
    ("RBE2", 10),
    ("SPC1", 1),
];
const SKEW_INERTIA: [[f64; 3]; 3] = [
    [15.7, -3.925, -3.925],
    [-3.925, 9.8125, -7.85],
    [-3.925, -7.85, 9.8125],
];
const FORMATS_CARDS: &[(&str, usize)] = &[
    ("CBEAM", 4),
    ("CONM2", 3),
    ("FORCE", 1),
    ("GRID", 5),
    ("MAT1", 1),
    ("MOMENT", 1),
    ("PBEAM", 1),
    ("SPC1", 1),
];
const FORMATS_CG: [f64; 3] = [3.482_809_430, 0.001_964_636_5, -0.003_929_273_1];
const FORMATS_INERTIA: [[f64; 3]; 3] = [
    [0.024_508_841, -0.175_659_528, 0.001_719_057],
    [-0.175_659_528, 98.584_544_53, -0.000_196_463_65],
    [0.001_719_057, -0.000_196_463_65, 98.595_839_23],
];

fn arr3(v: &serde_json::Value) -> [f64; 3] {
    let a = v.as_array().expect("array of 3");
    [0, 1, 2].map(|i| a[i].as_f64().expect("number"))
}

/// Deck headers give 7-9 significant digits: compare to 1e-7 of the quantity's scale.
fn close(found: f64, want: f64, scale: f64) -> bool {
    (found - want).abs() <= 1e-7 * scale.max(1e-12)
}

#[test]
fn every_example_deck_inspects_with_its_stated_counts_and_mass() {
    let exp = expectations();
    // Every top-level deck must be listed above (an included file or a bad deck is not one).
    let mut on_disk: Vec<String> = std::fs::read_dir(examples())
        .expect("bdf-examples/ exists")
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "bdf"))
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = exp.iter().map(|e| e.files[0].to_string()).collect();
    listed.sort();
    assert_eq!(
        on_disk, listed,
        "every deck in bdf-examples/ needs an entry here"
    );

    for e in &exp {
        let paths: Vec<PathBuf> = e.files.iter().map(|f| examples().join(f)).collect();
        let j = inspect_json(&paths);
        let name = e.files[0];
        let cards: BTreeMap<String, usize> =
            serde_json::from_value(j["cards"].clone()).expect("cards map");
        let want: BTreeMap<String, usize> =
            e.cards.iter().map(|(k, n)| (k.to_string(), *n)).collect();
        assert_eq!(cards, want, "{name}: card counts");
        let unsupported = j["unsupported"].as_object().expect("unsupported map");
        assert!(
            unsupported.is_empty(),
            "{name}: unexpected unsupported cards {unsupported:?}"
        );

        let m = &j["mass"];
        let total = m["total_kg"].as_f64().expect("total_kg");
        assert!(
            close(total, e.mass_kg, e.mass_kg),
            "{name}: mass {total} kg, expected {}",
            e.mass_kg
        );
        // CG to 1e-7 of the model's size (its largest coordinate, at least 1 m).
        let cg = arr3(&m["cg_m"]);
        for k in 0..3 {
            assert!(
                close(
                    cg[k],
                    e.cg_m[k],
                    1.0_f64.max(e.cg_m[0].abs().max(e.cg_m[1].abs()))
                ),
                "{name}: CG {cg:?}, expected {:?}",
                e.cg_m
            );
        }
        if let Some(want) = e.inertia {
            let rows = m["inertia_cg_kgm2"].as_array().expect("3x3");
            let scale = (0..3).map(|k| want[k][k]).fold(0.0_f64, f64::max);
            for r in 0..3 {
                let row = arr3(&rows[r]);
                for c in 0..3 {
                    assert!(
                        (row[c] - want[r][c]).abs() <= 1e-7 * scale + 1e-9,
                        "{name}: inertia[{r}][{c}] = {}, expected {}",
                        row[c],
                        want[r][c]
                    );
                }
            }
        }
        let subs: Vec<(u32, Option<u32>, Option<u32>)> = j["subcases"]
            .as_array()
            .expect("subcases")
            .iter()
            .map(|s| {
                (
                    s["id"].as_u64().unwrap() as u32,
                    s["load"].as_u64().map(|x| x as u32),
                    s["spc"].as_u64().map(|x| x as u32),
                )
            })
            .collect();
        assert_eq!(subs, e.subcases, "{name}: subcases (id, LOAD, SPC)");
    }
}

fn model_of(files: &[&str]) -> Model {
    let paths: Vec<PathBuf> = files.iter().map(|f| examples().join(f)).collect();
    let deck = parse_files(&paths).unwrap_or_else(|e| panic!("{files:?}: {e}"));
    Model::from_deck(&deck).unwrap_or_else(|e| panic!("{files:?}: {e}"))
}

#[test]
fn formats_deck_is_the_same_model_as_its_plain_twin() {
    let a = model_of(&["formats.bdf"]);
    let b = model_of(&["formats_plain.bdf"]);
    // The quirks must change nothing: every number is parsed to the same f64, so the resolved
    // model items compare equal exactly (Debug strings of plain data).
    let dbg = |m: &Model| {
        let mut masses: Vec<String> = m.masses.iter().map(|x| format!("{x:?}")).collect();
        masses.sort();
        let mut nodal: Vec<String> = m
            .loads
            .nodal_sets
            .iter()
            .map(|(k, v)| format!("{k}: {v:?}"))
            .collect();
        nodal.sort();
        let subcases: Vec<(u32, Option<u32>, Option<u32>)> =
            m.subcases.iter().map(|s| (s.id, s.load, s.spc)).collect();
        (
            format!("{:?}", m.grids),
            format!("{:?}", m.beams),
            format!("{:?}", m.beam_properties),
            masses,
            nodal,
            format!("{:?}", m.loads.spc_sets),
            subcases,
        )
    };
    let (da, db) = (dbg(&a), dbg(&b));
    assert_eq!(da.0, db.0, "grids differ");
    assert_eq!(da.1, db.1, "beams differ");
    assert_eq!(da.2, db.2, "beam properties differ");
    assert_eq!(da.3, db.3, "CONM2 masses differ");
    assert_eq!(da.4, db.4, "nodal loads differ");
    assert_eq!(da.5, db.5, "SPC sets differ");
    assert_eq!(da.6, db.6, "subcases differ");
    assert_eq!(a.mass_properties(), b.mass_properties());

    // A few values the quirks encode, checked directly.
    let p = &a.beam_properties[0];
    assert_eq!(p.material.rho, 1500.0, "RHO written as 1.5+3");
    assert_eq!(p.material.e, 7.0e10, "E written as 7.+10");
    assert!(
        (p.material.g - 7.0e10 / (2.0 * 1.33)).abs() < 1.0,
        "blank G = E/(2(1+NU)), found {}",
        p.material.g
    );
    let tip = a.node(GridId(5)).unwrap();
    assert_eq!(a.grids[tip.0].x.x, 7.0, "'7.'");
    let force = &a.loads.nodal_sets[&1];
    assert_eq!(force[0].force.z, -1000.0, "'1.E3'");
    let moment = &a.loads.nodal_sets[&2];
    assert_eq!(moment[0].moment.y, 1000.0, "'1.D3'");
}

#[test]
fn cantilever_load_combination_and_subcases() {
    let m = model_of(&["cantilever.bdf"]);
    let tip = m.node(GridId(21)).unwrap();
    let lc = m.loads.load_case(30).expect("LOAD 30");
    // LOAD 30 = 1.0 (2.0 x FORCE 10 + 0.5 x MOMENT 20 + 1.0 x GRAV 40)
    let f: f64 = lc
        .nodal
        .iter()
        .filter(|l| l.node == tip)
        .map(|l| l.force.z)
        .sum();
    let my: f64 = lc
        .nodal
        .iter()
        .filter(|l| l.node == tip)
        .map(|l| l.moment.y)
        .sum();
    assert!((f + 20.0).abs() < 1e-12, "force {f}");
    assert!((my - 2.5).abs() < 1e-12, "moment {my}");
    assert!(
        (lc.gravity.z + 9.80665).abs() < 1e-12,
        "gravity {:?}",
        lc.gravity
    );
    assert_eq!(m.subcases[2].title.as_deref(), Some("combined load case"));
    assert_eq!(m.subcases[0].label.as_deref(), Some("tip force 10 N in -z"));
}

#[test]
fn coordinate_systems_resolve_to_the_stated_basic_positions() {
    let m = model_of(&["coords.bdf"]);
    let s2 = std::f64::consts::SQRT_2;
    let want = [
        (1, [0.0, 0.0, 0.0]),
        (2, [1.0, 1.0, 0.0]),
        (3, [0.0, 1.0, 3.0]),
        (4, [2.0, 0.0, 0.0]),
        (5, [2.0, 0.0, 1.0]),
        (6, [3.0, 1.0, 0.0]),
        (7, [2.0, s2, 0.0]),
    ];
    for (id, x) in want {
        let g = &m.grids[m.node(GridId(id)).unwrap().0];
        for k in 0..3 {
            assert!(
                (g.x[k] - x[k]).abs() < 1e-12,
                "grid {id} at {:?}, expected {x:?}",
                g.x
            );
        }
    }
    // CBEAM 2: v = (0, 0, 1) in the CD frame (2) of GA = basic (0, 1, 0).
    let b2 = m.beams.iter().find(|b| b.id == 2).expect("CBEAM 2");
    let v = b2.orientation.normalize();
    assert!(
        (v - flexrom::math::Vec3::new(0.0, 1.0, 0.0)).norm() < 1e-12,
        "CBEAM 2 orientation {v:?}"
    );
    // FORCE set 1: 10 N along x of frame 3 = basic (1, 1, 0)/sqrt 2.
    let f = m.loads.nodal_sets[&1][0].force;
    assert!(
        (f - flexrom::math::Vec3::new(10.0 / s2, 10.0 / s2, 0.0)).norm() < 1e-12,
        "force {f:?}"
    );
}

#[test]
fn skew_cantilever_and_its_cbar_twin_have_the_same_element_frames() {
    let beam = model_of(&["cantilever_skew.bdf"]);
    let bar = model_of(&["cantilever_skew_bar.bdf"]);
    let ey = flexrom::math::Vec3::new(-2.0, -4.0, 5.0) / 45.0_f64.sqrt();
    for m in [&beam, &bar] {
        assert_eq!(m.beams.len(), 10);
        for b in &m.beams {
            let (xa, xb) = m.beam_ends(b);
            let ex = (xb - xa).normalize();
            let v = b.orientation - ex * ex.dot(&b.orientation);
            assert!(
                (v.normalize() - ey).norm() < 1e-12,
                "element {} y axis {:?}",
                b.id,
                v.normalize()
            );
        }
    }
    let (pa, pb) = (&beam.beam_properties[0], &bar.beam_properties[0]);
    assert_eq!(pa.section_at(0.0).i1, 2.0e-7);
    assert_eq!(pa.section_at(0.0).i2, 4.0e-8);
    assert_eq!(pa.section_at(0.0), pb.section_at(0.0));
}

/// A, I1, I2, |I12|, J of PBEAML n / PBARL 10 + n from sections.bdf's header (MSC section
/// library; I1 = integral of y^2 dA with element y vertical in the library figures).
const SECTIONS: [(&str, [f64; 5]); 8] = [
    (
        "ROD",
        [1.256_637e-3, 1.256_637e-7, 1.256_637e-7, 0.0, 2.513_274e-7],
    ),
    (
        "TUBE",
        [8.639_380e-4, 3.293_764e-7, 3.293_764e-7, 0.0, 6.587_527e-7],
    ),
    (
        "BAR",
        [4.0e-3, 3.333_333e-6, 5.333_333e-7, 0.0, 1.596_880e-6],
    ),
    (
        "BOX",
        [1.984e-3, 3.558_741e-6, 2.185_301e-6, 0.0, 3.895_245e-6],
    ),
    (
        "I",
        [3.08e-3, 2.098_267e-5, 1.669_907e-6, 0.0, 8.034_667e-8],
    ),
    ("T", [1.88e-3, 2.580_773e-6, 8.380_267e-7, 0.0, 5.296e-8]),
    (
        "L",
        [
            1.192e-3,
            1.133_697e-6,
            7.487_279e-7,
            5.482_953e-7,
            2.005_333e-8,
        ],
    ),
    (
        "CHAN",
        [1.872e-3, 6.525_144e-6, 6.594_729e-7, 0.0, 3.785_4e-8],
    ),
];

fn rel(found: f64, want: f64, tol: f64) -> bool {
    (found - want).abs() <= tol * want.abs().max(1e-30)
}

#[test]
fn section_library_areas_torsion_and_tapered_pbeam() {
    let m = model_of(&["sections.bdf"]);
    for (n, (name, [a, i1, i2, i12, j])) in SECTIONS.iter().enumerate() {
        for pid in [n as u32 + 1, n as u32 + 11] {
            let p = m
                .beam_properties
                .iter()
                .find(|p| p.id == pid)
                .unwrap_or_else(|| panic!("property {pid}"));
            let s = p.section_at(0.0);
            assert!(rel(s.a, *a, 1e-6), "{name} (property {pid}): A {}", s.a);
            // The pair {I1, I2} does not depend on which figure axis is called y.
            let (lo, hi) = (s.i1.min(s.i2), s.i1.max(s.i2));
            assert!(
                rel(lo, i1.min(*i2), 1e-6) && rel(hi, i1.max(*i2), 1e-6),
                "{name} (property {pid}): I1 {} I2 {}",
                s.i1,
                s.i2
            );
            if *i12 == 0.0 {
                assert!(s.i12.abs() < 1e-12 * hi, "{name}: I12 {}", s.i12);
            } else {
                assert!(rel(s.i12.abs(), *i12, 1e-6), "{name}: I12 {}", s.i12);
            }
            // Torsion constants of open thin-walled shapes are approximations: 5 %.
            assert!(rel(s.j, *j, 0.05), "{name} (property {pid}): J {}", s.j);
        }
    }
    let tapered = m
        .beam_properties
        .iter()
        .find(|p| p.id == 9)
        .expect("PBEAM 9");
    assert!(tapered.is_tapered());
    assert!(rel(tapered.section_at(0.0).a, 2.0e-3, 1e-12));
    assert!(rel(tapered.section_at(1.0).a, 1.0e-3, 1e-12));
    assert!(rel(tapered.section_at(1.0).i1, 1.0e-6, 1e-12));
    assert!(rel(tapered.section_at(1.0).j, 5.0e-7, 1e-12));
    assert!(rel(tapered.section_at(0.5).a, 1.5e-3, 1e-12));
}

/// Which of the two inertias is I1: the MSC library figures draw element y vertical and z
/// horizontal, so for BAR (DIM1 width, DIM2 height) I1 = DIM1 DIM2^3 / 12.
#[test]
fn section_library_i1_is_about_the_horizontal_figure_axis() {
    let m = model_of(&["sections.bdf"]);
    for (n, (name, [_, i1, i2, _, _])) in SECTIONS.iter().enumerate() {
        let p = m
            .beam_properties
            .iter()
            .find(|p| p.id == n as u32 + 1)
            .unwrap();
        let s = p.section_at(0.0);
        assert!(
            rel(s.i1, *i1, 1e-6) && rel(s.i2, *i2, 1e-6),
            "{name}: I1 {} I2 {}, expected {i1} {i2}",
            s.i1,
            s.i2
        );
    }
}

/// Bad decks: (file, line, further words the message must contain).
const BAD: &[(&str, Option<u32>, &[&str])] = &[
    ("truncated_card.bdf", Some(13), &["CBEAM", "field 5", "GB"]),
    (
        "real_not_a_number.bdf",
        Some(5),
        &["GRID", "field 5", "X2", "1.2.3"],
    ),
    (
        "real_is_text.bdf",
        Some(4),
        &["MAT1", "field 3", "E", "abc"],
    ),
    ("integer_for_real.bdf", Some(6), &["GRID", "field 4", "X1"]),
    ("real_for_integer.bdf", Some(5), &["GRID", "field 2", "ID"]),
    ("missing_grid.bdf", Some(10), &["CBEAM 2", "99"]),
    ("missing_property.bdf", Some(8), &["CBEAM 1", "7"]),
    ("missing_material.bdf", Some(5), &["PBEAM 1", "5"]),
    ("missing_coord.bdf", Some(7), &["GRID 2", "9"]),
    ("duplicate_grid.bdf", Some(6), &["GRID 2"]),
    ("missing_include.bdf", Some(5), &["no_such_file.bdf"]),
    ("orphan_continuation.bdf", Some(5), &["continuation"]),
    // No line to name in these two: the file itself is the problem.
    ("empty.bdf", None, &["empty"]),
    ("binary_garbage.bdf", None, &["text"]),
];

#[test]
fn every_bad_deck_fails_with_a_located_message() {
    let bad = examples().join("bad");
    let mut on_disk: Vec<String> = std::fs::read_dir(&bad)
        .expect("bdf-examples/bad exists")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        // strict_*.bdf read with warnings and fail only with --strict: tests/strict_decks.rs.
        .filter(|n| {
            n.ends_with(".bdf") && n != "unsupported_cquad4.bdf" && !n.starts_with("strict_")
        })
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = BAD.iter().map(|b| b.0.to_string()).collect();
    listed.sort();
    assert_eq!(on_disk, listed, "every deck in bad/ needs an entry here");

    for (file, line, words) in BAD {
        let run = inspect(&[bad.join(file)], false);
        assert_eq!(
            run.status,
            Some(1),
            "{file}: exit status {:?} (1 expected; 101 is a panic)\nstderr: {}",
            run.status,
            run.stderr
        );
        let msg = &run.stderr;
        let at = match line {
            Some(l) => format!("{file}:{l}"),
            None => file.to_string(),
        };
        assert!(msg.contains(&at), "{file}: message lacks '{at}': {msg}");
        for w in *words {
            assert!(msg.contains(w), "{file}: message lacks '{w}': {msg}");
        }
        assert!(!msg.contains("panicked"), "{file}: {msg}");
    }
}

#[test]
fn unsupported_card_is_reported_not_fatal() {
    let j = inspect_json(&[examples().join("bad").join("unsupported_cquad4.bdf")]);
    assert_eq!(j["unsupported"]["CQUAD4"], 1, "{}", j["unsupported"]);
    assert_eq!(j["unsupported"]["PSHELL"], 1, "{}", j["unsupported"]);
    assert_eq!(j["cards"]["CQUAD4"], 1);
    let m = &j["mass"];
    assert!((m["total_kg"].as_f64().unwrap() - 3.0).abs() < 1e-12);
    assert!((arr3(&m["cg_m"])[0] - 0.55).abs() < 1e-12);
    let warnings = j["warnings"].as_array().expect("warnings");
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().is_some_and(|s| s.contains("CQUAD4"))),
        "no warning names CQUAD4: {warnings:?}"
    );
}
