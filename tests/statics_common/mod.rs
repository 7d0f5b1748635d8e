//! Decks and shared functions of the statics tests.
#![allow(dead_code)]

use flexrom::fe::structure::{Structure, StructureOptions};
use flexrom::math::Vec3;
use flexrom::model::Model;
use flexrom::model::loads::{LoadCase, NodalLoad};
use std::path::PathBuf;

/// Cantilever length, m.
pub const LENGTH: f64 = 2.0;
/// Young's modulus, Pa.
pub const E: f64 = 7.0e10;
/// Bending inertia, m^4 (both planes).
pub const I: f64 = 1.0e-8;
/// Bending stiffness EI, N m^2.
pub const EI: f64 = E * I;
/// Axial stiffness ratio EA L^2 / EI: the axial strain at k = 10 is 10 / ratio = 1e-6, far below
/// the 1e-3 tolerance of the elastica comparisons (the elastica is inextensible).
pub const AXIAL_RATIO: f64 = 1.0e7;

/// A straight cantilever along basic x, `n` CBAR elements (PBAR, K1/K2 blank: shear-rigid),
/// grid 1 at the origin clamped by SPC1 set 1, grids 1..=n+1, plus `extra` bulk cards.
pub fn cantilever_deck(n: usize, extra: &str) -> String {
    let a = AXIAL_RATIO * I / (LENGTH * LENGTH);
    let mut d = String::from("SOL 101\nCEND\nSUBCASE 1\n  SPC = 1\nBEGIN BULK\n");
    for k in 0..=n {
        d += &format!(
            "GRID,{},,{:.17e},0.,0.\n",
            k + 1,
            LENGTH * k as f64 / n as f64
        );
    }
    for k in 0..n {
        d += &format!("CBAR,{},1,{},{},0.,1.,0.\n", k + 1, k + 1, k + 2);
    }
    d += &format!("PBAR,1,1,{a:.17e},{I:.17e},{I:.17e},{:.17e}\n", 2.0 * I);
    d += &format!("MAT1,1,{E:.17e},{:.17e},,0.\n", 0.4 * E);
    d += "SPC1,1,123456,1\n";
    d += extra;
    d += "ENDDATA\n";
    d
}

/// Parse a deck from text.
pub fn model(text: &str) -> Model {
    let deck = flexrom::bdf::parse_str(text, "test.bdf").expect("deck parses");
    Model::from_deck(&deck).expect("model builds")
}

/// The structure with SPC set 1.
pub fn structure(m: &Model) -> Structure<'_> {
    Structure::new(
        m,
        StructureOptions {
            spc_set: Some(1),
            ..Default::default()
        },
    )
    .expect("structure builds")
}

/// A single nodal load at grid `id`.
pub fn point_load(m: &Model, id: u32, force: Vec3, moment: Vec3) -> LoadCase {
    let node = m.node(flexrom::model::GridId(id)).expect("grid exists");
    LoadCase {
        nodal: vec![NodalLoad {
            node,
            force,
            moment,
        }],
        gravity: Vec3::zeros(),
    }
}

/// Index of grid `id`.
pub fn idx(m: &Model, id: u32) -> usize {
    m.node(flexrom::model::GridId(id)).expect("grid exists").0
}

#[path = "../common/shared.rs"]
mod shared;

/// The shared reference data folder with both reference decks (`None` when absent: see `common/shared.rs`).
pub fn shared_dir(test: &str) -> Option<PathBuf> {
    shared::shared_dir(test, &["xhale/XHALE.bdf", "wing16m/16MBEAM.bdf"])
}

/// Largest relative difference between two solutions' translations, relative to the largest
/// translation, and the largest rotation angle between them (rad).
pub fn difference(
    a: &flexrom::statics::StaticSolution,
    b: &flexrom::statics::StaticSolution,
) -> (f64, f64) {
    let scale = a.translations.iter().map(|t| t.norm()).fold(0.0, f64::max);
    let du = a
        .translations
        .iter()
        .zip(&b.translations)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max);
    let dr = a
        .rotations
        .iter()
        .zip(&b.rotations)
        .map(|(x, y)| x.angle_to(y))
        .fold(0.0, f64::max);
    (du / scale, dr)
}
