//! The reference decks of ../shared: the X-HALE (clamped at its centre grid 5001) under gravity
//! plus a distributed upward load, and the 16 m wing (clamped root) under a tip load, both to a
//! tip deflection near 30 % of the (half) span: the solver converges and the final state does
//! not depend on the load stepping. Without ../shared they print a notice and are skipped, or fail
//! under `FLEXROM_REQUIRE_SHARED=1` (as `.ci/run` sets it).

mod statics_common;

use flexrom::fe::structure::{Structure, StructureOptions};
use flexrom::math::Vec3;
use flexrom::model::loads::{LoadCase, NodalLoad};
use flexrom::model::{Model, NodeIndex};
use flexrom::statics::{SolverOptions, StaticSolution, solve, solve_path};
use statics_common::*;
use std::path::Path;

fn load(dir: &Path, files: &[&str]) -> Model {
    let paths: Vec<_> = files.iter().map(|f| dir.join(f)).collect();
    let deck = flexrom::bdf::parse_files(&paths).expect("reference deck parses");
    Model::from_deck(&deck).expect("reference model builds")
}

/// Grids carrying beams, sorted.
fn beam_nodes(s: &Structure) -> Vec<usize> {
    let mut v: Vec<usize> = s
        .beams
        .iter()
        .flat_map(|b| [b.nodes[0].0, b.nodes[1].0])
        .collect();
    v.sort();
    v.dedup();
    v
}

fn iterations(sol: &StaticSolution) -> usize {
    sol.steps.iter().map(|s| s.iterations).sum()
}

/// Solve with 10 equal steps, 3 equal steps and an uneven path; the three must agree to 1e-8
/// (translations relative to the largest, rotations in rad): the equilibrium is unique and each
/// is converged to a 1e-9 relative residual. Returns the 10-step solution.
fn solve_three_ways(name: &str, s: &Structure, lc: &LoadCase) -> StaticSolution {
    let t = std::time::Instant::now();
    let a = solve(
        s,
        lc,
        &SolverOptions {
            steps: 10,
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("{name}, 10 steps: {e}"));
    let elapsed = t.elapsed();
    let b = solve(
        s,
        lc,
        &SolverOptions {
            steps: 3,
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("{name}, 3 steps: {e}"));
    let c = solve_path(s, lc, &SolverOptions::default(), &[0.05, 0.6, 0.65, 1.0])
        .unwrap_or_else(|e| panic!("{name}, uneven: {e}"));
    eprintln!(
        "{name}: 10 steps -> {} increments, {} iterations ({elapsed:.1?}); 3 steps -> {} increments, {} iterations; uneven -> {} increments, {} iterations",
        a.steps.len(),
        iterations(&a),
        b.steps.len(),
        iterations(&b),
        c.steps.len(),
        iterations(&c)
    );
    for (what, other) in [("3 steps", &b), ("uneven", &c)] {
        let (dt, dr) = difference(&a, other);
        eprintln!(
            "{name}: 10 steps vs {what}: translations {dt:.1e} relative, rotations {dr:.1e} rad"
        );
        assert!(
            dt < 1e-8 && dr < 1e-8,
            "{name}: path dependence {dt:e} {dr:e} ({what})"
        );
    }
    a
}

#[test]
fn xhale_under_gravity_and_a_distributed_upward_load() {
    let Some(dir) = shared_dir("xhale_under_gravity_and_a_distributed_upward_load") else {
        return;
    };
    let m = load(&dir, &["xhale/XHALE.bdf", "xhale/SPC1.bdf"]);
    let s = Structure::new(
        &m,
        StructureOptions {
            spc_set: Some(1001),
            ..Default::default()
        },
    )
    .expect("structure");
    let nodes = beam_nodes(&s);
    let tip = idx(&m, 15020);
    // 2.55 N upward at each of the 61 beam grids (156 N) against the 106.6 N weight: net lift
    let per_node = 2.55;
    let lc = LoadCase {
        nodal: nodes
            .iter()
            .map(|&g| NodalLoad {
                node: NodeIndex(g),
                force: Vec3::new(0.0, 0.0, per_node),
                moment: Vec3::zeros(),
            })
            .collect(),
        gravity: Vec3::new(0.0, 0.0, -9.81),
    };
    let sol = solve_three_ways("X-HALE", &s, &lc);
    let w = sol.translations[tip].z;
    let half_span = 3.0;
    eprintln!(
        "X-HALE: tip (grid 15020) deflection {w:.4} m = {:.1} % of the half span; tip translation {:.4?}",
        100.0 * w / half_span,
        sol.translations[tip]
    );
    assert!(
        (0.25..0.35).contains(&(w / half_span)),
        "tip deflection {w}"
    );
    // the left tip nearly mirrors the right one: the deck's masses are not exactly symmetric
    // (CG at y = -0.95 mm, measured 0.3 % difference in the tip deflections), so within 1 %
    let left = *nodes
        .iter()
        .min_by(|a, b| m.grids[**a].x.y.total_cmp(&m.grids[**b].x.y))
        .expect("beam grids");
    assert!(
        (m.grids[left].x.y + m.grids[tip].x.y).abs() < 1e-9,
        "left tip grid"
    );
    let tl = sol.translations[left];
    eprintln!("X-HALE: left tip translation {tl:.4?}");
    assert!((tl.z - w).abs() < 1e-2 * w.abs(), "left tip {tl:?}");
}

#[test]
fn wing16m_under_a_tip_load() {
    let Some(dir) = shared_dir("wing16m_under_a_tip_load") else {
        return;
    };
    let m = load(&dir, &["wing16m/16MBEAM.bdf", "wing16m/SPC1.bdf"]);
    let s = Structure::new(
        &m,
        StructureOptions {
            spc_set: Some(1001),
            ..Default::default()
        },
    )
    .expect("structure");
    let tip = idx(&m, 33);
    let lc = point_load(&m, 33, Vec3::new(0.0, 0.0, 3800.0), Vec3::zeros());
    let sol = solve_three_ways("16 m wing", &s, &lc);
    let w = sol.translations[tip].z;
    eprintln!(
        "16 m wing: tip (grid 33) deflection {w:.4} m = {:.1} % of the span; tip translation {:.4?}",
        100.0 * w / 16.0,
        sol.translations[tip]
    );
    assert!((0.27..0.33).contains(&(w / 16.0)), "tip deflection {w}");
}
