//! The corpus (`bdf-examples/corpus/`): 70 small decks of varied origin and style (shells with a
//! beam stiffener, solids, aero and flutter cards, superelement grids and part sections,
//! DEQATN, every PBARL type and every PBEAML type, the four field formats, INCLUDE trees, case
//! control styles, stray assignment lines). Every one reads, its card counts match
//! `expected.json` exactly and its mass and CG match to 1e-9. The expectations come from the
//! generator `generate.py` (counts of the cards it writes, mass from the card values with the
//! library's area formulas), not from flexrom; for 67 decks pyNastran 1.4.1 gave the same
//! counts (recorded per deck).

use flexrom::bdf::parse_files;
use flexrom::model::Model;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("bdf-examples")
        .join("corpus")
}

#[test]
fn every_corpus_deck_reads_with_its_expected_counts_and_mass() {
    let text = std::fs::read_to_string(corpus().join("expected.json")).expect("expected.json");
    let exp: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let decks = exp["decks"].as_object().expect("decks");
    let mut on_disk: Vec<String> = std::fs::read_dir(corpus())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter_map(|n| n.strip_suffix(".bdf").map(str::to_string))
        .collect();
    on_disk.sort();
    let listed: Vec<String> = decks.keys().cloned().collect();
    assert_eq!(on_disk, listed, "every corpus deck needs an expectation");
    assert!(decks.len() >= 60, "{} decks", decks.len());
    for (name, e) in decks {
        let path = corpus().join(format!("{name}.bdf"));
        let deck = parse_files(&[&path]).unwrap_or_else(|err| panic!("{name}: {err}"));
        let model = Model::from_deck(&deck).unwrap_or_else(|err| panic!("{name}: {err}"));
        let want: BTreeMap<String, usize> =
            serde_json::from_value(e["cards"].clone()).expect("cards");
        assert_eq!(deck.card_counts, want, "{name}: card counts");
        let mp = model.mass_properties();
        let m = e["mass_kg"].as_f64().unwrap();
        assert!(
            (mp.total_kg - m).abs() <= 1e-9 * m.max(1e-12),
            "{name}: mass {} kg, expected {m}",
            mp.total_kg
        );
        for k in 0..3 {
            let c = e["cg_m"][k].as_f64().unwrap();
            assert!(
                (mp.cg_m[k] - c).abs() <= 1e-9 * c.abs().max(1.0),
                "{name}: CG {:?}, expected {}",
                mp.cg_m,
                e["cg_m"]
            );
        }
    }
}
