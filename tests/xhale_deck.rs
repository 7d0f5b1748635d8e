//! flexrom's own X-HALE deck (`bdf-examples/xhale.bdf`, written from the published properties)
//! against the published reference deck (`../shared/xhale/XHALE.bdf` + `SPC1.bdf`): same mass,
//! CG, inertia about the CG and an equivalent wing beam. Also: both published decks (and the
//! 16 m wing) parse with no unsupported card.
//!
//! `../shared` sits beside the repository. Without it the reference comparisons print a notice and are
//! skipped, or fail under `FLEXROM_REQUIRE_SHARED=1` (as `.ci/run` sets it).

use flexrom::bdf::parse_files;
use flexrom::model::{MassProperties, Model};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[path = "common/shared.rs"]
mod shared;

/// The shared folder (`None`: absent, the check is skipped; see `common/shared.rs`).
fn shared() -> Option<PathBuf> {
    shared::shared_dir(
        "the comparison with the published X-HALE deck",
        &["xhale/XHALE.bdf"],
    )
}

fn model(paths: &[PathBuf]) -> Model {
    let deck = parse_files(paths).unwrap_or_else(|e| panic!("{paths:?}: {e}"));
    assert!(
        deck.unsupported_counts.is_empty(),
        "{paths:?}: unsupported cards {:?}",
        deck.unsupported_counts
    );
    Model::from_deck(&deck).unwrap_or_else(|e| panic!("{paths:?}: {e}"))
}

fn ours() -> Model {
    model(&[repo().join("bdf-examples").join("xhale.bdf")])
}

fn reference(shared: &Path) -> Model {
    let x = shared.join("xhale");
    model(&[x.join("XHALE.bdf"), x.join("SPC1.bdf")])
}

/// Published-deck totals (shared/xhale/README.md section 3.1, and the independent check quoted
/// in xhale.bdf's header).
const REF_MASS_KG: f64 = 10.862;

#[test]
fn our_deck_alone_has_the_stated_mass_properties() {
    // Does not need ../shared: the numbers are in xhale.bdf's header.
    let mp = ours().mass_properties();
    assert!((mp.total_kg - 10.861_922).abs() < 1e-6, "{}", mp.total_kg);
    assert!((mp.total_kg - REF_MASS_KG).abs() / REF_MASS_KG < 1e-4);
    // CG 33.1 % chord from the leading edge (x = 0.0662 m aft of it; the origin is 0.05756 aft).
    let x_le = mp.cg_m[0] + 0.05756;
    assert!(
        (x_le / 0.2 - 0.331).abs() < 5e-4,
        "CG at {} chord",
        x_le / 0.2
    );
    let i = mp.inertia_cg_kgm2;
    assert!((i[0][0] - 25.01).abs() < 0.005, "Ixx {}", i[0][0]);
    assert!((i[1][1] - 0.594).abs() < 0.0005, "Iyy {}", i[1][1]);
    assert!((i[2][2] - 25.52).abs() < 0.005, "Izz {}", i[2][2]);
}

/// Tolerance reasoning. The two decks are written from the same published data, so they agree
/// far better than the 0.1 % asked for (the known differences are: the left outboard pod
/// assembly at y = -1.997862 instead of the rounded -1.9979, tail I11 = 7e-7 instead of 6.99e-7,
/// 6-7 digit dihedral coordinates; together 5e-6 relative on the inertia and 3.3e-6 m on the CG).
/// 0.1 % of each quantity's natural scale is used: the mass for the mass; the wing chord
/// (0.2 m) for the CG, since CG components near zero (y, z are ~1 mm) have no meaningful relative
/// error and the CG is judged in % of chord; and the largest principal inertia for every
/// entry of the inertia tensor, since the products of inertia are 1e-4 of the diagonal and
/// would again have no meaningful relative error.
fn assert_equivalent(a: &MassProperties, b: &MassProperties) {
    let tol = 1e-3;
    assert!(
        (a.total_kg - b.total_kg).abs() <= tol * b.total_kg,
        "mass {} vs {}",
        a.total_kg,
        b.total_kg
    );
    let chord = 0.2;
    for k in 0..3 {
        assert!(
            (a.cg_m[k] - b.cg_m[k]).abs() <= tol * chord,
            "CG {:?} vs {:?}",
            a.cg_m,
            b.cg_m
        );
    }
    let scale = (0..3)
        .map(|k| b.inertia_cg_kgm2[k][k])
        .fold(0.0_f64, f64::max);
    for r in 0..3 {
        for c in 0..3 {
            let (x, y) = (a.inertia_cg_kgm2[r][c], b.inertia_cg_kgm2[r][c]);
            assert!(
                (x - y).abs() <= tol * scale,
                "inertia[{r}][{c}] {x} vs {y} (tolerance {})",
                tol * scale
            );
        }
    }
    // The diagonal also to 0.1 % of itself (Iyy is 40 times smaller than Ixx and Izz).
    for k in 0..3 {
        let (x, y) = (a.inertia_cg_kgm2[k][k], b.inertia_cg_kgm2[k][k]);
        assert!((x - y).abs() <= tol * y, "I[{k}][{k}] {x} vs {y}");
    }
}

#[test]
fn our_deck_matches_the_published_mass_properties() {
    let Some(shared) = shared() else { return };
    let r = reference(&shared).mass_properties();
    assert!(
        (r.total_kg - REF_MASS_KG).abs() < 5e-4,
        "published deck total {} kg",
        r.total_kg
    );
    let o = ours().mass_properties();
    assert_equivalent(&o, &r);
}

#[test]
fn our_wing_beam_is_equivalent_to_the_published_one() {
    let Some(shared) = shared() else { return };
    let (o, r) = (ours(), reference(&shared));
    assert_eq!(o.beams.len(), 60);
    assert_eq!(r.beams.len(), 60);
    // Same beam-axis node layout: the sets of element end points coincide.
    let ends = |m: &Model| {
        let mut pts: Vec<[f64; 3]> = m
            .beams
            .iter()
            .flat_map(|b| {
                let (a, bb) = m.beam_ends(b);
                [[a.x, a.y, a.z], [bb.x, bb.y, bb.z]]
            })
            .collect();
        pts.sort_by(|p, q| p.partial_cmp(q).unwrap());
        pts.dedup_by(|p, q| (0..3).all(|k| (p[k] - q[k]).abs() < 1e-9));
        pts
    };
    let (po, pr) = (ends(&o), ends(&r));
    assert_eq!(po.len(), 61);
    assert_eq!(pr.len(), 61);
    for (p, q) in po.iter().zip(&pr) {
        // The published coordinates have 5-6 digits (2.09848, 0.017365).
        for k in 0..3 {
            assert!((p[k] - q[k]).abs() < 1e-5, "wing node {p:?} vs {q:?}");
        }
    }
    // Same stiffness: one section, same moduli, element y forward on every element.
    for m in [&o, &r] {
        for b in &m.beams {
            let p = &m.beam_properties[b.property];
            let s = p.section_at(0.0);
            assert!(!p.is_tapered());
            assert_eq!(
                (s.a, s.i1, s.i2, s.i12, s.j),
                (5.0e-4, 1.4833e-6, 2.6158e-8, -1.082e-8, 3.4666e-8)
            );
            assert_eq!((p.material.e, p.material.g), (4.317e9, 1.71e9));
            assert_eq!((p.k1, p.k2), (Some(900.0), Some(900.0)));
            let (xa, xb) = m.beam_ends(b);
            let ex = (xb - xa).normalize();
            assert!(ex.y > 0.98, "element {} runs along +y: {ex:?}", b.id);
            let v = b.orientation - ex * ex.dot(&b.orientation);
            assert!(
                (v.normalize() - flexrom::math::Vec3::new(-1.0, 0.0, 0.0)).norm() < 1e-12,
                "element {} y axis {v:?}",
                b.id
            );
        }
    }
    // The clamp fixes all six components of the centre wing node (set 1 here, 1001 there).
    for (m, sid) in [(&o, 1), (&r, 1001)] {
        let spc = m.loads.spc_set(sid).expect("SPC set");
        assert_eq!(spc.len(), 1);
        let x = m.grids[spc[0].node.0].x;
        assert!(x.norm() < 1e-12, "clamped node at {x:?}");
        assert_eq!(spc[0].components, flexrom::bdf::Components::ALL);
    }
}

#[test]
fn published_decks_parse_without_unsupported_cards() {
    let Some(shared) = shared() else { return };
    let r = reference(&shared);
    assert_eq!(r.grids.len(), 185);
    let w = shared.join("wing16m");
    let wing = model(&[w.join("16MBEAM.bdf"), w.join("SPC1.bdf")]);
    assert_eq!(wing.beams.len(), 32);
    assert!(wing.beam_properties.iter().all(|p| p.is_tapered()));
}
