//! The X-HALE written as a Nastran aeroelastic deck (`bdf-examples/aero_deck/xhale_aero.bdf`: the structure of
//! `bdf-examples/xhale.bdf` with a CAERO1 for every surface of `bdf-examples/aero/xhale_steady.toml`, the wing one
//! CAERO1 per 1 m segment, splines on the grids of `bdf-examples/flight/xhale_trim.toml`'s `[[ride]]` tables and an
//! AESURF per all-moving tail) against the TOML lattice and trim case.
//!
//! Surface mapping (deck CAERO1 EID -> TOML surface): listed in [`MAPPING`]; the wing's three segments a side are
//! the three outline segments of the TOML's `wing_right` / `wing_left`, in station order.
//!
//! Checks:
//! 1. every pod, tail, centre-tail and fin surface built from the deck has the TOML surface's panel counts and
//!    corner points to 1e-12 m (both are the same arithmetic on the same decimals, the CAERO1 written in large
//!    field; the deck's AEFACT fractions carry 14 digits: about 1e-15 m);
//! 2. the wing: CAERO1's chords run along the aerodynamic x axis, so its boxes are the TOML wing without its 5 deg
//!    incidence and EMX-07 camber. Checked to 1e-12 m against the TOML wing's own outline with each station's
//!    trailing edge put 0.19924 m (its chord's x extent) behind its leading edge and no camber; the leading edges
//!    are the TOML's; joined as the trim case joins them, each side is one surface whose corners, cambered, are
//!    the TOML wing's with those trailing edges to 1e-12 m. The size of what the deck leaves out is printed (the incidence's 0.0174 m drop of the
//!    trailing edge and the camber): this is why the trim of the TOML case cannot be reproduced from CAERO1 cards;
//! 3. riding: each panel rides exactly the grids, in the same order, of the TOML `[[ride]]` table of its surface;
//! 4. elevators: the AESURF boxes are all the boxes of the eight half-tails the TOML trim deflects (`[trim]
//!    elevator`), and the hinge line (CID1's y axis) is the TOML hinge line x = 0.65 m, z = 0, along +y; so each
//!    half-tail is an all-moving lattice surface, and deflected by 0.1 rad its corners are the TOML tail's
//!    deflected by as much, to 1e-12 m (the other surfaces have no hinge);
//! 5. `flexrom aero --export-case` on the deck writes the lattice case, which reads back to the same corners, and
//!    `flexrom aero` on it writes the lattice VTK with all 710 panels;
//! 6. the free aircraft's trim at 16 m/s from the deck (`aero_deck/xhale_trim_deck.toml`: lattice, riding and
//!    elevators from the deck, each wing side's three CAERO1 joined into one surface and the camber and polars
//!    from its `[[deck_surface]]` tables) equals, to 1e-8 in alpha,
//!    elevator and thrust, the trim of the same case with the lattice from the exported lattice TOML (the camber
//!    and polar files added to its surfaces by hand) and the riding written as `[[ride]]` tables from
//!    `flight/xhale_trim.toml`'s (surfaces renamed by [`MAPPING`]) and the elevators' hinges from the exported
//!    `[surface.hinge]`: the deck route builds the same aircraft as the TOML route (6-mode ROM, both trims on it).
//!    Both solve the same equations on the same lattice from the same guess, so they agree to the round-off of
//!    identical iterations (1e-8 leaves room for summation order). It is not `xhale_trim.toml`'s trim: the deck's
//!    wing lacks the incidence (check 2);
//! 7. the same for a time response: 0.5 s of the 0.5 m/s DARPA gust of `flight/xhale_darpa_0p5.toml` from each
//!    route's trim, height, pitch, CL, tips and modal coordinates at every step to 1e-8 of each one's largest
//!    magnitude (seen: bit for bit);
//! 8. bad `[[deck_surface]]` tables are refused naming the key: a join with spline coupling, an unknown surface,
//!    a join of panels that are not consecutive cards, the tables with an aero case file.

use flexrom::aero::geometry::SurfaceSpec;
use flexrom::app::aero_case::AeroCase;
use flexrom::app::aero_case_deck::{
    DeckAirfoil, DeckFlow, aero_case_from_deck, deck_rides, lattice_case_toml_with, read_deck_aero,
};
use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{time_run, trim_at};
use flexrom::math::Vec3;
use std::path::PathBuf;

mod rom_common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn deck() -> PathBuf {
    root().join("bdf-examples/aero_deck/xhale_aero.bdf")
}

/// TOML surface -> the CAERO1 EIDs that make it (outline segments in station order).
const MAPPING: &[(&str, &[u32])] = &[
    ("wing_right", &[10001, 10101, 10201]),
    ("wing_left", &[20001, 20101, 20201]),
    ("pod_centre", &[30001]),
    ("pod_right_inboard", &[30101]),
    ("pod_right_outboard", &[30201]),
    ("pod_left_inboard", &[30301]),
    ("pod_left_outboard", &[30401]),
    ("tail_right_inboard", &[40001]),
    ("tail_right_outboard", &[40101]),
    ("tail_right2_inboard", &[40201]),
    ("tail_right2_outboard", &[40301]),
    ("tail_left_inboard", &[40401]),
    ("tail_left_outboard", &[40501]),
    ("tail_left2_inboard", &[40601]),
    ("tail_left2_outboard", &[40701]),
    ("centre_tail_lower", &[50001]),
    ("centre_tail_upper", &[50101]),
    ("fin_centre", &[60001]),
    ("fin_right", &[60101]),
    ("fin_left", &[60201]),
];

/// The TOML surface of CAERO1 `eid`.
fn toml_name(eid: u32) -> &'static str {
    MAPPING
        .iter()
        .find(|(_, ids)| ids.contains(&eid))
        .map(|(n, _)| *n)
        .unwrap_or_else(|| panic!("CAERO1 {eid} in no mapping"))
}

/// The `[[deck_surface]]` joins of `aero_deck/xhale_trim_deck.toml`: each wing side's three CAERO1 one surface,
/// with the camber line `camber` (absolute path) when given.
fn wing_joins(camber: Option<PathBuf>) -> Vec<DeckAirfoil> {
    [[10001, 10101, 10201], [20001, 20101, 20201]]
        .iter()
        .map(|ids| DeckAirfoil {
            surfaces: ids.iter().map(|e| format!("caero{e}")).collect(),
            camber_file: camber.clone(),
            polar_file: None,
            join: true,
        })
        .collect()
}

fn deck_case() -> AeroCase {
    let (aero, _) = read_deck_aero(&[deck()]).unwrap();
    let flow = DeckFlow {
        speed_m_s: 16.0,
        density_kg_m3: 1.22161,
        alpha_deg: 0.0,
    };
    aero_case_from_deck(&aero, &flow, "deck", &root()).unwrap()
}

fn toml_case() -> AeroCase {
    AeroCase::from_file(&root().join("bdf-examples/aero/xhale_steady.toml")).unwrap()
}

/// The corner points of the deck surfaces `eids` joined along the span (a shared station once), as
/// (chordwise rows, spanwise panels, corners in the lattice's layout `i * (n_span + 1) + j`).
fn joined(case: &AeroCase, eids: &[u32]) -> (usize, usize, Vec<Vec3>) {
    let grids: Vec<_> = eids
        .iter()
        .map(|e| {
            let name = format!("caero{e}");
            let k = case
                .geometry
                .surfaces
                .iter()
                .position(|s| s.name == name)
                .unwrap_or_else(|| panic!("{name}"));
            case.geometry.surfaces[k].grid(0.0)
        })
        .collect();
    let nc = grids[0].n_chord;
    assert!(grids.iter().all(|g| g.n_chord == nc));
    let ns: usize = grids.iter().map(|g| g.n_span).sum();
    let mut out = Vec::with_capacity((nc + 1) * (ns + 1));
    for i in 0..=nc {
        for (k, g) in grids.iter().enumerate() {
            let from = if k == 0 { 0 } else { 1 };
            for j in from..=g.n_span {
                out.push(g.corners[i * (g.n_span + 1) + j]);
            }
        }
    }
    (nc, ns, out)
}

fn largest_difference(a: &[Vec3], b: &[Vec3]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}

#[test]
fn deck_lattice_is_the_toml_lattice() {
    let from_deck = deck_case();
    let toml = toml_case();
    let nd: usize = MAPPING.iter().map(|(_, ids)| ids.len()).sum();
    assert_eq!(from_deck.geometry.surfaces.len(), nd);
    assert_eq!(toml.geometry.surfaces.len(), MAPPING.len());
    let mut boxes = [0usize; 2];
    let mut hinged = 0;
    for (name, eids) in MAPPING {
        let spec: &SurfaceSpec = toml
            .geometry
            .surfaces
            .iter()
            .find(|s| s.name == *name)
            .unwrap();
        let want = spec.grid(0.0);
        let (nc, ns, got) = joined(&from_deck, eids);
        assert_eq!((nc, ns), (want.n_chord, want.n_span), "{name}");
        boxes[0] += nc * ns;
        boxes[1] += want.n_chord * want.n_span;
        if name.starts_with("wing") {
            // The TOML wing's outline with every chord along x (its x extent) and no camber: CAERO1's wing.
            let mut flat = spec.clone();
            flat.camber = None;
            for (te, le) in flat.trailing_edge.iter_mut().zip(&spec.leading_edge) {
                *te = le + Vec3::new(0.19924, 0.0, 0.0);
            }
            let worst = largest_difference(&got, &flat.grid(0.0).corners);
            println!(
                "{name}: against the TOML outline without incidence and camber {worst:e} m; against the TOML \
                 wing {:.4} m (incidence and camber: not in CAERO1)",
                largest_difference(&got, &want.corners)
            );
            assert!(worst <= 1e-12, "{name}: {worst}");
            // the leading edges are the TOML's
            let le = largest_difference(&got[..=ns], &want.corners[..=ns]);
            assert!(le <= 1e-12, "{name} leading edge: {le}");
        } else {
            let worst = largest_difference(&got, &want.corners);
            assert!(worst <= 1e-12, "{name}: {worst}");
        }
        // an all-moving tail (a CAERO1 all of whose boxes are one AESURF's) turns about the TOML's hinge line:
        // deflected by 0.1 rad its corners are the TOML tail's deflected by as much
        if let Some(h) = spec.hinge {
            let e = format!("caero{}", eids[0]);
            let k = from_deck
                .geometry
                .surfaces
                .iter()
                .position(|s| s.name == e)
                .unwrap();
            let s = &from_deck.geometry.surfaces[k];
            let hd = s
                .hinge
                .unwrap_or_else(|| panic!("{name}: the AESURF gives the hinge"));
            assert!(from_deck.geometry.deflections[k].is_some());
            let worst = largest_difference(&s.grid(0.1).corners, &spec.grid(0.1).corners);
            println!(
                "{name}: hinge {:?} -> {:?} (TOML {:?} -> {:?}); 0.1 rad: {worst:e} m",
                hd.a, hd.b, h.a, h.b
            );
            assert!(worst <= 1e-12, "{name} deflected: {worst}");
            hinged += 1;
        } else {
            assert!(
                eids.iter().all(|e| {
                    let n = format!("caero{e}");
                    from_deck
                        .geometry
                        .surfaces
                        .iter()
                        .find(|s| s.name == n)
                        .unwrap()
                        .hinge
                        .is_none()
                }),
                "{name} has no hinge"
            );
        }
    }
    assert_eq!(boxes, [710, 710]);
    // joined and cambered (the deck trim case's [[deck_surface]] tables): each wing side is one surface, the TOML
    // wing's stations shared at the kinks and its camber laid on them as there, the chords along x
    let (aero, _) = read_deck_aero(&[deck()]).unwrap();
    let flow = DeckFlow {
        speed_m_s: 16.0,
        density_kg_m3: 1.22161,
        alpha_deg: 0.0,
    };
    let camber = root().join("bdf-examples/aero/xhale/emx07.dat");
    let text = lattice_case_toml_with(&aero, &flow, "deck", &wing_joins(Some(camber))).unwrap();
    let joined_case = AeroCase::from_toml(&text, &root(), "deck").unwrap();
    assert_eq!(joined_case.geometry.surfaces.len(), nd - 4);
    for (name, eid) in [("wing_right", 10001), ("wing_left", 20001)] {
        let spec = toml
            .geometry
            .surfaces
            .iter()
            .find(|s| s.name == name)
            .unwrap();
        let mut flat = spec.clone();
        for (te, le) in flat.trailing_edge.iter_mut().zip(&spec.leading_edge) {
            *te = le + Vec3::new(0.19924, 0.0, 0.0);
        }
        let e = format!("caero{eid}");
        let got = joined_case
            .geometry
            .surfaces
            .iter()
            .find(|s| s.name == e)
            .unwrap()
            .grid(0.0);
        let want = flat.grid(0.0);
        assert_eq!((got.n_chord, got.n_span), (want.n_chord, want.n_span));
        let worst = largest_difference(&got.corners, &want.corners);
        println!("{name} joined, cambered: against the TOML wing without incidence {worst:e} m");
        assert!(worst <= 1e-12, "{name}: {worst}");
    }
    assert_eq!(hinged, 8, "the eight half-tails are all-moving");
    let (r, t) = (from_deck.reference, toml.reference);
    assert_eq!(
        (r.area_m2, r.chord_m, r.span_m),
        (t.area_m2, t.chord_m, t.span_m)
    );
    assert_eq!(from_deck.flow.density_kg_m3, 1.22161);
}

#[test]
fn deck_rides_and_elevators_are_the_trim_case_s() {
    let (aero, _) = read_deck_aero(&[deck()]).unwrap();
    assert!(!aero.reference.symmetric_xz, "the whole aircraft");
    let trim =
        AeroelasticCase::from_file(&root().join("bdf-examples/flight/xhale_trim.toml"), None)
            .unwrap();
    // 3. riding
    let rides = deck_rides(&aero);
    assert_eq!(rides.len(), aero.panels.len(), "every panel rides");
    for (names, ids) in &rides {
        let eid: u32 = names[0].trim_start_matches("caero").parse().unwrap();
        let surface = toml_name(eid);
        let (_, want) = trim
            .rides
            .iter()
            .find(|(n, _)| n.iter().any(|x| x == surface))
            .unwrap_or_else(|| panic!("{surface} rides in the TOML case"));
        assert_eq!(ids, want, "CAERO1 {eid} ({surface})");
    }
    // 4. elevators: the AESURF boxes are all the boxes of the trim's elevator surfaces
    let elevator: Vec<&str> = trim
        .trim
        .as_ref()
        .unwrap()
        .elevator
        .iter()
        .map(|&k| trim.aero.geometry.surfaces[k].name.as_str())
        .collect();
    assert_eq!(elevator.len(), 8);
    let mut covered: Vec<&str> = Vec::new();
    assert_eq!(aero.control_surfaces.len(), 4);
    for cs in &aero.control_surfaces {
        let mut panels: Vec<usize> = cs.boxes.iter().map(|b| b.0).collect();
        panels.dedup();
        for &k in &panels {
            let p = &aero.panels[k];
            let n = cs.boxes.iter().filter(|b| b.0 == k).count();
            assert_eq!(
                n,
                p.n_boxes(),
                "AESURF {} takes all of CAERO1 {}",
                cs.label,
                p.id
            );
            covered.push(toml_name(p.id));
        }
        // CID1's y axis is the TOML hinge line (axis_a -> axis_b)
        let s = &cs.hinge_system;
        let y: Vec3 = s.axes.column(1).into();
        let name = toml_name(aero.panels[panels[0]].id);
        let tail = trim
            .aero
            .geometry
            .surfaces
            .iter()
            .find(|x| x.name == name)
            .unwrap();
        let h = tail.hinge.unwrap();
        let dir = (h.b - h.a).normalize();
        assert!((y - dir).norm() <= 1e-12, "{}: {y:?}", cs.label);
        let off = (h.a - s.origin) - y * (h.a - s.origin).dot(&y);
        assert!(
            off.norm() <= 1e-12,
            "{}: hinge point off by {off:?}",
            cs.label
        );
    }
    covered.sort_unstable();
    let mut want = elevator.clone();
    want.sort_unstable();
    assert_eq!(covered, want);
}

#[test]
fn export_case_writes_the_lattice_and_its_vtk() {
    let dir = std::env::temp_dir().join(format!("flexrom_xhale_deck_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let bin = env!("CARGO_BIN_EXE_flexrom");
    let out = std::process::Command::new(bin)
        .args(["aero", "--export-case"])
        .arg(deck())
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("24 panel(s), 710 box(es)"), "{stdout}");
    let file = dir.join("xhale_aero_lattice.toml");
    let exported = AeroCase::from_file(&file).unwrap();
    let built = deck_case();
    assert_eq!(exported.geometry.surfaces.len(), 24);
    for (a, b) in exported
        .geometry
        .surfaces
        .iter()
        .zip(&built.geometry.surfaces)
    {
        assert_eq!(a.name, b.name);
        let worst = largest_difference(&a.grid(0.0).corners, &b.grid(0.0).corners);
        assert!(worst <= 1e-12, "{}: {worst}", a.name);
    }
    // the exported case runs; its lattice file holds every box
    let run = dir.join("run");
    let out = std::process::Command::new(bin)
        .arg("aero")
        .arg(&file)
        .arg("--out")
        .arg(&run)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let vtk = std::fs::read_to_string(run.join("lattice_00000.vtk")).unwrap();
    assert!(vtk.contains("\nPOLYGONS 710 "), "the VTK has the 710 boxes");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The deck case `aero_deck/xhale_trim_deck.toml` with `extra` appended, and its twin on the exported lattice (the
/// deck case's camber and polar files added to the surfaces' tables by hand) riding `flight/xhale_trim.toml`'s
/// `[[ride]]` tables (surfaces renamed by [`MAPPING`]); the lattice file is written in `tmp`.
fn twin_cases(extra: &str, tmp: &std::path::Path) -> (AeroelasticCase, AeroelasticCase) {
    let dir = root().join("bdf-examples/aero_deck");
    let deck_path = dir.join("xhale_trim_deck.toml");
    let case_text = std::fs::read_to_string(&deck_path).unwrap();
    let from_deck =
        AeroelasticCase::from_text(&deck_path, &format!("{case_text}{extra}"), None).unwrap();
    std::fs::create_dir_all(tmp).unwrap();
    let (aero, _) = read_deck_aero(&[deck()]).unwrap();
    let flow = DeckFlow {
        speed_m_s: 16.0,
        density_kg_m3: 1.22161,
        alpha_deg: 0.0,
    };
    // the airfoils of the deck case's [[deck_surface]] tables, put into the exported surfaces' tables by hand
    let files = root().join("bdf-examples/aero/xhale");
    let mut exported = String::new();
    for line in lattice_case_toml_with(&aero, &flow, "xhale", &wing_joins(None))
        .unwrap()
        .lines()
    {
        exported.push_str(line);
        exported.push('\n');
        if let Some(name) = line.strip_prefix("name = \"caero") {
            let eid: u32 = name.trim_end_matches('"').parse().unwrap();
            let (camber, polar) = if eid < 30000 {
                (Some("emx07.dat"), "emx07_polar.csv")
            } else {
                (None, "naca0008_polar.csv")
            };
            if let Some(c) = camber {
                exported.push_str(&format!(
                    "camber_file = {:?}\n",
                    files.join(c).display().to_string()
                ));
            }
            exported.push_str(&format!(
                "polar_file = {:?}\n",
                files.join(polar).display().to_string()
            ));
        }
    }
    let lattice = tmp.join("lattice.toml");
    std::fs::write(&lattice, exported).unwrap();
    let trim =
        AeroelasticCase::from_file(&root().join("bdf-examples/flight/xhale_trim.toml"), None)
            .unwrap();
    let own = case_text
        .find("\n[[deck_surface]]")
        .expect("the deck case adds airfoils");
    let mut text = case_text[..own].replace(
        "aero = \"deck\"",
        &format!("aero = {:?}", lattice.display().to_string()),
    );
    for (names, ids) in &trim.rides {
        let surfaces: Vec<String> = names
            .iter()
            .flat_map(|n| {
                let (_, eids) = MAPPING.iter().find(|(m, _)| m == n).unwrap();
                // the joined wing is its first panel's surface
                let eids = if n.starts_with("wing") {
                    &eids[..1]
                } else {
                    eids
                };
                eids.iter().map(|e| format!("\"caero{e}\""))
            })
            .collect();
        text.push_str(&format!(
            "\n[[ride]]\nsurfaces = [{}]\ngrids = {ids:?}\n",
            surfaces.join(", ")
        ));
    }
    text.push_str(extra);
    let from_toml =
        AeroelasticCase::from_text(&dir.join("xhale_trim_export.toml"), &text, None).unwrap();
    assert_eq!(from_toml.rides.len(), trim.rides.len());
    (from_deck, from_toml)
}

#[test]
fn deck_trim_equals_the_trim_of_its_lattice_written_as_toml() {
    let rom = rom_common::xhale(6);
    let tmp = std::env::temp_dir().join(format!("flexrom_xhale_trim_deck_{}", std::process::id()));
    let (from_deck, from_toml) = twin_cases("", &tmp);
    let trim =
        AeroelasticCase::from_file(&root().join("bdf-examples/flight/xhale_trim.toml"), None)
            .unwrap();
    let solve = |case: &AeroelasticCase| {
        let ac = case.aircraft(&rom).unwrap();
        let guess = case.trim.as_ref().unwrap().guess;
        let (sol, _) = trim_at(case, &ac, 16.0, guess, &flexrom::progress::Silent).unwrap();
        [sol.alpha_rad, sol.elevator_rad, sol.thrust_n]
    };
    let want = solve(&from_toml);
    let got = solve(&from_deck);
    println!(
        "TOML route: alpha {:.9} deg, elevator {:.9} deg, thrust {:.9} N",
        want[0].to_degrees(),
        want[1].to_degrees(),
        want[2]
    );
    println!(
        "deck route: alpha {:.9} deg, elevator {:.9} deg, thrust {:.9} N",
        got[0].to_degrees(),
        got[1].to_degrees(),
        got[2]
    );
    for k in 0..3 {
        let rel = (got[k] - want[k]).abs() / want[k].abs();
        assert!(rel <= 1e-8, "{k}: {} vs {} ({rel:e})", got[k], want[k]);
    }
    // For the record, not compared: the TOML case's own trim on the same ROM (its wing has the 5 deg incidence).
    let own = solve(&trim);
    println!(
        "xhale_trim.toml: alpha {:.6} deg, elevator {:.6} deg, thrust {:.6} N",
        own[0].to_degrees(),
        own[1].to_degrees(),
        own[2]
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

/// A short gust response: 0.5 s (40 steps of the flight cases' 12.5 ms, 60 wake rows, half-step shedding) of the
/// 0.5 m/s DARPA gust of `flight/xhale_darpa_0p5.toml` flown from each route's trim.
const GUST: &str = "
[time]
duration_s = 0.5
dt_s = 0.0125
wake_rows = 60
shed_fraction = 0.5
tolerance = 1e-3
accept_unconverged = true
output_every = 1

[[gust]]
profile = \"darpa\"
amplitude_m_s = 0.5
length_m = 40.0
semi_span_m = 3.0
front_x_m = -1.0
sign = -1.0
";

#[test]
fn deck_gust_response_equals_that_of_its_lattice_written_as_toml() {
    let rom = rom_common::xhale(6);
    let tmp = std::env::temp_dir().join(format!("flexrom_xhale_gust_deck_{}", std::process::id()));
    let (from_deck, from_toml) = twin_cases(GUST, &tmp);
    let fly = |case: &AeroelasticCase| {
        let ac = case.aircraft(&rom).unwrap();
        let guess = case.trim.as_ref().unwrap().guess;
        let (sol, solver) = trim_at(case, &ac, 16.0, guess, &flexrom::progress::Silent).unwrap();
        let rec = time_run(case, &ac, solver, sol.point, &flexrom::progress::Silent).unwrap();
        assert!(rec.stopped.is_none(), "{:?}", rec.stopped);
        rec.rows
    };
    let want = fly(&from_toml);
    let got = fly(&from_deck);
    assert_eq!(got.len(), want.len());
    assert!(want.len() >= 40, "{} rows", want.len());
    // Channels: height, pitch, the tips, the modal coordinates; each compared to 1e-8 of its largest magnitude
    // over the run (the same arithmetic on the same lattice: agreement to round-off, 1e-8 leaves room for summation
    // order).
    let channels = |r: &flexrom::app::aeroelastic_run::HistoryRow| -> Vec<f64> {
        let mut v = vec![r.position_m[2], r.euler_deg[1], r.cl_cd[0]];
        v.extend(&r.tip_m);
        v.extend(&r.q);
        v
    };
    let n = channels(&want[0]).len();
    let mut worst = 0.0f64;
    for c in 0..n {
        let scale = want
            .iter()
            .map(|r| channels(r)[c].abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        let diff = got
            .iter()
            .zip(&want)
            .map(|(a, b)| (channels(a)[c] - channels(b)[c]).abs())
            .fold(0.0, f64::max);
        worst = worst.max(diff / scale);
    }
    let last = (want.last().unwrap(), got.last().unwrap());
    println!(
        "t = {:.3} s: pitch {:.9} / {:.9} deg, tips {:?} / {:?} m; largest relative difference {worst:e}",
        last.0.t_s, last.0.euler_deg[1], last.1.euler_deg[1], last.0.tip_m, last.1.tip_m
    );
    let excursion = want
        .iter()
        .map(|r| (r.euler_deg[1] - want[0].euler_deg[1]).abs())
        .fold(0.0, f64::max);
    assert!(
        excursion > 1e-4,
        "the gust moves the aircraft ({excursion} deg)"
    );
    assert!(worst <= 1e-8, "{worst}");
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn bad_deck_surface_tables_are_refused_by_key() {
    let path = root().join("bdf-examples/aero_deck/xhale_trim_deck.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let refused = |t: &str| match AeroelasticCase::from_text(&path, t, None) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    };
    // a join carries several CAERO1's corners as one surface: not through their own splines
    let e = refused(&text.replace(
        "\naero = \"deck\"",
        "\naero = \"deck\"\ncoupling = \"spline\"",
    ));
    assert!(
        e.contains("deck_surface") && e.contains("rigid bars only"),
        "{e}"
    );
    // a surface the deck does not have
    let e = refused(&text.replacen("\"caero10201\"]", "\"caero10202\"]", 1));
    assert!(
        e.contains("deck_surface[0].surfaces: \"caero10202\""),
        "{e}"
    );
    // a join of panels that do not meet
    let e = refused(&text.replacen(
        "\"caero10101\", \"caero10201\"]",
        "\"caero10201\", \"caero10101\"]",
        1,
    ));
    assert!(
        e.contains("deck_surface[0]: join: caero10201 is not the CAERO1 card after caero10001"),
        "{e}"
    );
    // with an aero case file the surfaces have their own tables
    let e = refused(&text.replace(
        "\naero = \"deck\"",
        "\naero = \"../aero/xhale_steady.toml\"",
    ));
    assert!(
        e.contains("deck_surface") && e.contains("[[surface]] tables"),
        "{e}"
    );
}
