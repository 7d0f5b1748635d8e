//! The enhanced-modal ROM of a uniform cantilever against the exact elastica (reference A1,
//! `../shared/reference/README.md`: computed exactly, so these values are written here) and
//! against the full corotational solution; the quadratic mode components against the
//! foreshortening u/L = k^2/15; bit-for-bit reproducibility of the fit across thread counts; the ROM files
//! (header and tensor file) read back exactly, and a whole-model JSON file of schema version 1 is still read.
//!
//! Beam: L = 1 m along x, flap bending EI = 1 N m^2 about the element y axis (tip load along
//! +z), chordwise, torsion and axial stiffness 10^5 times larger and shear-rigid, so the four
//! lowest modes are the first four flap bending modes and the beam is, to 1e-5, the
//! inextensible elastica. 20 elements.

use flexrom::app::rom_file::{read_rom, tensor_path, write_rom};
use flexrom::fe::structure::{Structure, StructureOptions};
use flexrom::math::Vec3;
use flexrom::model::loads::{LoadCase, NodalLoad};
use flexrom::model::{GridId, Model};
use flexrom::rom::fit::rom_load;
use flexrom::rom::model::{Provenance, ReducedModel, StiffnessForm};
use flexrom::rom::solve::{RomSolveOptions, solve_static};
use flexrom::statics::SolverOptions;

mod rom_common;

fn cantilever_deck() -> String {
    let n = 20;
    let mut s = String::from("$ uniform cantilever, EI_flap = 1\n");
    for i in 0..=n {
        s.push_str(&format!(
            "GRID,{},,{:.6},0.,0.\n",
            i + 1,
            i as f64 / n as f64
        ));
    }
    for i in 0..n {
        s.push_str(&format!("CBEAM,{},1,{},{},0.,1.,0.\n", i + 1, i + 1, i + 2));
    }
    // E = 1e4, I2 (flap, about element y for orientation +y) = 1e-4 -> EI = 1; I1 = 10 (chord
    // EI = 1e5). A = 10 -> EA = 1e5 (EA L^2 / EI = 1e5); J = 10, G = 1e4 -> GJ = 1e5.
    // K1 = K2 = 0: shear-rigid. Lowest chord, axial and torsion modes are above 25 Hz, the
    // fourth flap mode at 6 Hz.
    s.push_str("PBEAM,1,1,10.,10.,1.E-4,,10.,,+P\n+P,,,,,,,,,+Q\n+Q,0.,0.\n");
    s.push_str("MAT1,1,1.E4,1.E4,,1.\n");
    s.push_str("SPC1,1,123456,1\n");
    s
}

struct Fixture {
    model: Model,
}

fn fixture() -> Fixture {
    let deck = flexrom::bdf::parse_str(&cantilever_deck(), "cantilever.bdf").unwrap();
    Fixture {
        model: Model::from_deck(&deck).unwrap(),
    }
}

fn fit_rom(model: &Model, nmodes: usize) -> ReducedModel {
    let c = rom_common::clamped(model, 1, nmodes);
    let prov = Provenance::new(vec!["cantilever".into()], Some(1), 1.0, 21);
    let (rom, summary) = rom_common::fit(&c, prov, StiffnessForm::Tensors);
    assert!(summary.failures.is_empty(), "{:?}", summary.failures);
    rom
}

fn tip_load(model: &Model, p: f64) -> LoadCase {
    let tip = model.node(GridId(21)).unwrap();
    LoadCase {
        nodal: vec![NodalLoad {
            node: tip,
            force: Vec3::new(0.0, 0.0, p),
            moment: Vec3::zeros(),
        }],
        gravity: Vec3::zeros(),
    }
}

#[test]
fn rom_tip_load_matches_elastica_and_full_solution() {
    let f = fixture();
    let nm: usize = std::env::var("ROM_MODES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4);
    let rom = fit_rom(&f.model, nm);
    let mut failures = Vec::new();
    for form in [StiffnessForm::Tensors, StiffnessForm::Energy] {
        // (k, w/L exact, u/L exact, tolerance on w): A1 at k = 0.4, 0.6, 1.0 (w/L ~ 0.13, 0.19,
        // 0.30), tolerances 0.5 %, 1 %, 2 % as required for w/L = 0.1, 0.2, 0.3. The shortening
        // u is second order in the load; its relative error is held to twice the same bound.
        for (k, w_exact, u_exact, tol) in [
            (0.4, 0.130975, 0.010354, 0.005),
            (0.6, 0.192350, 0.022488, 0.01),
            (1.0, 0.301721, 0.056433, 0.02),
        ] {
            let load = tip_load(&f.model, k);
            let mut opt = RomSolveOptions::for_model(&rom);
            opt.form = form;
            let sol = solve_static(&rom, &rom_load(&load), &opt).unwrap();
            let (u, _) = rom.grid_state(&sol.field, 20);
            let (w, short) = (u.z, -u.x);
            let (err_w, err_u) = (
                (w - w_exact).abs() / w_exact,
                (short - u_exact).abs() / u_exact,
            );
            println!(
                "{form:?} k = {k}: ROM w/L = {w:.6} (exact {w_exact}, error {:.3} %), u/L = {short:.6} (exact {u_exact}, error {:.3} %)",
                100.0 * err_w,
                100.0 * err_u
            );
            if err_w >= tol || err_u >= 2.0 * tol {
                failures.push(format!(
                    "{form:?} k = {k}: w error {:.3} %, u error {:.3} %",
                    100.0 * err_w,
                    100.0 * err_u
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
    // Against the full corotational solution at k = 1.
    let s = Structure::new(
        &f.model,
        StructureOptions {
            spc_set: Some(1),
            ..Default::default()
        },
    )
    .unwrap();
    let full =
        flexrom::statics::solve(&s, &tip_load(&f.model, 1.0), &SolverOptions::default()).unwrap();
    let sol = solve_static(
        &rom,
        &rom_load(&tip_load(&f.model, 1.0)),
        &RomSolveOptions::for_model(&rom),
    )
    .unwrap();
    let mut worst: f64 = 0.0;
    for g in 0..21 {
        let (u, _) = rom.grid_state(&sol.field, g);
        worst = worst.max((u - full.translations[g]).norm());
    }
    println!("largest grid difference ROM vs corotational at k = 1: {worst:.3e} m");
    assert!(worst < 0.02 * full.translations[20].norm());
}

#[test]
fn quadratic_components_give_the_foreshortening() {
    let f = fixture();
    let rom = fit_rom(&f.model, 4);
    // Small load: u/L = k^2/15 - 4 k^4/315; at k = 0.1 the quartic term is 0.2 % of the first.
    let k: f64 = 0.1;
    let sol = solve_static(
        &rom,
        &rom_load(&tip_load(&f.model, k)),
        &RomSolveOptions::for_model(&rom),
    )
    .unwrap();
    let (u, _) = rom.grid_state(&sol.field, 20);
    let exact = k * k / 15.0 - 4.0 * k.powi(4) / 315.0;
    println!(
        "foreshortening at k = 0.1: ROM {:.6e}, exact {exact:.6e}",
        -u.x
    );
    assert!((-u.x - exact).abs() / exact < 0.01);
    // And the pure quadratic part of mode 1 alone: u_x = Phi_11 q1^2 with the shape's own
    // foreshortening 1/2 ∫ w'^2 dx (negative x).
    let m1 = rom
        .field_monomials
        .terms
        .iter()
        .position(|t| t == &vec![0u16, 0u16])
        .unwrap();
    let row_tip_x = 6 * 20;
    assert!(
        rom.phi_higher.at(row_tip_x, m1) < 0.0,
        "q1^2 must shorten the beam"
    );
}

#[test]
fn fit_is_reproducible_across_thread_counts() {
    let f = fixture();
    let run = |threads: usize| -> String {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| serde_json::to_string(&fit_rom(&f.model, 3)).unwrap())
    };
    assert_eq!(run(1), run(2), "tensors differ between 1 and 2 threads");
}

/// A model read back from its JSON passes the consistency check; a file whose parts do not fit (a truncated
/// matrix, a monomial index beyond the modes) is rejected with a message naming the part, never a panic.
#[test]
fn rom_file_consistency_is_checked() {
    let f = fixture();
    let rom = fit_rom(&f.model, 3);
    let text = serde_json::to_string(&rom).unwrap();
    let back: ReducedModel = serde_json::from_str(&text).unwrap();
    assert_eq!(back, rom);
    back.check().unwrap();
    let mut bad = back.clone();
    bad.phi_higher.data.pop();
    assert!(bad.check().unwrap_err().to_string().contains("phi_higher"));
    let mut bad = back.clone();
    bad.modes.pop();
    assert!(bad.check().unwrap_err().to_string().contains("coordinates"));
    let corrupted = text.replacen("\"terms\":[[0,0]", "\"terms\":[[0,7]", 1);
    assert_ne!(
        corrupted, text,
        "the fixture's first field monomial is q0^2"
    );
    let e = serde_json::from_str::<ReducedModel>(&corrupted)
        .unwrap_err()
        .to_string();
    assert!(e.contains("monomial 0"), "{e}");
}

/// A model written as its JSON header and MessagePack tensor file reads back equal, every number exactly; a
/// schema-version-1 file (the whole model as one JSON document, what earlier versions wrote) reads back equal too;
/// a tensor file that is not the header's, or missing, is an error naming it.
#[test]
fn rom_files_round_trip_exactly_and_old_json_is_read() {
    let f = fixture();
    let rom = fit_rom(&f.model, 3);
    let dir = std::env::temp_dir().join(format!("flexrom-rom-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let header = dir.join("cantilever.rom.json");
    let tensors = write_rom(&header, &rom).unwrap();
    assert_eq!(tensors, tensor_path(&header));
    assert_eq!(tensors, dir.join("cantilever.rom.tensors.msgpack"));
    let back = read_rom(&header).unwrap();
    assert_eq!(back, rom);
    let bits = |m: &ReducedModel| -> Vec<u64> {
        let mats = [&m.phi, &m.phi_higher, &m.stiffness];
        mats.iter()
            .flat_map(|a| a.data.iter())
            .chain(&m.energy)
            .map(|v| v.to_bits())
            .collect()
    };
    assert_eq!(bits(&back), bits(&rom), "every number bit for bit");
    let text: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&header).unwrap()).unwrap();
    assert_eq!(text["schema_version"], 2);
    assert_eq!(text["tensors"]["file"], "cantilever.rom.tensors.msgpack");
    assert_eq!(text["sizes"]["modes"], 3);
    assert!(
        text.get("phi_higher").is_none(),
        "the header holds no tensors"
    );

    // the layout of schema version 1: the whole model in one JSON document
    let mut old = rom.clone();
    old.schema_version = 1;
    let old_path = dir.join("old.json");
    std::fs::write(&old_path, serde_json::to_string_pretty(&old).unwrap()).unwrap();
    let back = read_rom(&old_path).unwrap();
    assert_eq!(back, old);
    assert_eq!(bits(&back), bits(&rom));

    // a tensor file from elsewhere (one byte changed), then none
    let mut bytes = std::fs::read(&tensors).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 1;
    std::fs::write(&tensors, &bytes).unwrap();
    let e = read_rom(&header).unwrap_err().to_string();
    assert!(
        e.contains("cantilever.rom.tensors.msgpack") && e.contains("checksum"),
        "{e}"
    );
    std::fs::remove_file(&tensors).unwrap();
    let e = read_rom(&header).unwrap_err().to_string();
    assert!(e.contains("cantilever.rom.tensors.msgpack"), "{e}");
    // the tensor file given instead of the header
    write_rom(&header, &rom).unwrap();
    let e = read_rom(&tensors).unwrap_err().to_string();
    assert!(e.contains("not a JSON ROM file"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}
