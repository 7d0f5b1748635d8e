//! Nonlinear statics of a straight cantilever under a tip dead load against the exact elastica
//! (reference table A1: inextensible, shear-rigid Euler-Bernoulli beam), its small-load
//! expansion, the linear solution, and the independence of the answer from the load stepping.

mod statics_common;

use flexrom::math::Vec3;
use flexrom::math::rotation::rotvec_from_quat;
use flexrom::statics::{SolverOptions, StaticSolution, solve, solve_linear, solve_path};
use statics_common::*;

/// Tip `(u/L, w/L, theta)` for a tip load along +z: shortening, deflection, rotation angle.
fn tip(sol: &StaticSolution, tip_index: usize) -> (f64, f64, f64) {
    let t = sol.translations[tip_index];
    (
        -t.x / LENGTH,
        t.z / LENGTH,
        rotvec_from_quat(&sol.rotations[tip_index]).norm(),
    )
}

fn tip_load_solution(n: usize, k: f64, options: &SolverOptions) -> (StaticSolution, usize) {
    let m = model(&cantilever_deck(n, ""));
    let s = structure(&m);
    let p = k * EI / (LENGTH * LENGTH);
    let load = point_load(&m, n as u32 + 1, Vec3::new(0.0, 0.0, p), Vec3::zeros());
    let sol = solve(&s, &load, options).expect("converges");
    (sol, idx(&m, n as u32 + 1))
}

#[test]
fn tip_dead_load_matches_the_elastica_within_0_1_percent() {
    // A1 table: k -> (u/L, w/L, theta_tip). With 20 straight elements the chord discretisation
    // error is about (1/20)^2 / 12 relative (measured 1e-5 .. 3e-4), the axial strain P / EA is
    // below 1e-6 and the table has six digits: 0.1 % relative leaves margin for all of them, and
    // the six-digit rounding (5e-7 absolute) is below 0.1 % of the smallest value (u/L = 0.056).
    let table = [
        (1.0, [0.056433, 0.301721, 0.461352]),
        (2.0, [0.160642, 0.493457, 0.781750]),
        (3.0, [0.254420, 0.603253, 0.986017]),
        (5.0, [0.387628, 0.713792, 1.215368]),
        (10.0, [0.554996, 0.810609, 1.430286]),
    ];
    for (k, exact) in table {
        let options = SolverOptions {
            steps: 10,
            ..Default::default()
        };
        let (sol, t) = tip_load_solution(20, k, &options);
        let (u, w, th) = tip(&sol, t);
        let got = [u, w, th];
        let iterations: usize = sol.steps.iter().map(|s| s.iterations).sum();
        for (name, (g, e)) in ["u/L", "w/L", "theta"].iter().zip(got.iter().zip(exact)) {
            let rel = (g - e) / e;
            eprintln!("k = {k:>4}: {name:>5} = {g:.6} (exact {e:.6}), relative error {rel:+.2e}");
            assert!(rel.abs() < 1e-3, "k = {k}: {name} = {g} vs {e}");
        }
        eprintln!(
            "k = {k:>4}: {} steps, {iterations} Newton iterations",
            sol.steps.len()
        );
    }
}

#[test]
fn small_loads_follow_the_elastica_expansion() {
    // A1: w/L = k/3 - 4k^3/105, u/L = k^2/15 - 4k^4/315, theta = k/2 - 11k^3/240 + O(k^5).
    // The shortening u is the sum of chord projections: n straight chords miss the arc by
    // O(1/n^2) of u (-5e-4 relative with 20 elements, measured, falling 4x per halving), so this
    // test uses 80 elements (3e-5). At k = 0.1 the omitted O(k^5, k^6) terms are ~1e-6 relative.
    // The k^3 term is 1.1e-3 of w and 9e-3 of theta, so a 1e-4 tolerance resolves it to 10 %
    // (w) and 1 % (theta); u's k^4 term (2e-3 of u) to 5 %.
    let k = 0.1;
    let mut previous = None;
    for n in [20, 40, 80] {
        let (sol, t) = tip_load_solution(
            n,
            k,
            &SolverOptions {
                steps: 1,
                ..Default::default()
            },
        );
        let got = tip(&sol, t);
        let expect = [
            k * k / 15.0 - 4.0 * k.powi(4) / 315.0,
            k / 3.0 - 4.0 * k.powi(3) / 105.0,
            k / 2.0 - 11.0 * k.powi(3) / 240.0,
        ];
        let rel = [
            (got.0 - expect[0]) / expect[0],
            (got.1 - expect[1]) / expect[1],
            (got.2 - expect[2]) / expect[2],
        ];
        eprintln!(
            "k = {k}, n = {n}: u/L {:.9} w/L {:.9} theta {:.9}; relative to the expansion {:+.2e} {:+.2e} {:+.2e}",
            got.0, got.1, got.2, rel[0], rel[1], rel[2]
        );
        if let Some(prev) = previous {
            // second-order convergence of the shortening with the mesh
            let ratio: f64 = prev / rel[0];
            assert!(
                (3.0..5.0).contains(&ratio),
                "u/L mesh convergence ratio {ratio}"
            );
        }
        previous = Some(rel[0]);
        if n == 80 {
            for (name, r) in ["u/L", "w/L", "theta"].iter().zip(rel) {
                assert!(r.abs() < 1e-4, "{name}: relative {r:e}");
            }
        }
    }
}

#[test]
fn tiny_loads_reproduce_the_linear_solution() {
    // k = 1e-3 transverse tip load in y and z: the nonlinear corrections of the transverse
    // translations and the rotations are (4/35) k^2 ~ 1.1e-7 relative; the shortening (x) is the
    // first-order nonlinear effect u/L = k^2/15 that the linear solution lacks, compared apart.
    let n = 20;
    let m = model(&cantilever_deck(n, ""));
    let s = structure(&m);
    let k = 1e-3;
    let p = k * EI / (LENGTH * LENGTH);
    let load = point_load(
        &m,
        n as u32 + 1,
        Vec3::new(0.0, 0.6 * p, 0.8 * p),
        Vec3::zeros(),
    );
    let nl = solve(
        &s,
        &load,
        &SolverOptions {
            steps: 1,
            ..Default::default()
        },
    )
    .expect("converges");
    let lin = solve_linear(&s, &load).expect("linear solve");
    let scale = lin
        .translations
        .iter()
        .map(|t| t.norm())
        .fold(0.0, f64::max);
    let rot_scale = lin.rotations.iter().map(|q| q.angle()).fold(0.0, f64::max);
    let (mut dt, mut dr) = (0.0f64, 0.0f64);
    for g in 0..m.grids.len() {
        let (a, b) = (lin.translations[g], nl.translations[g]);
        dt = dt.max((a.y - b.y).abs().max((a.z - b.z).abs()) / scale);
        dr = dr.max(lin.rotations[g].angle_to(&nl.rotations[g]) / rot_scale);
    }
    eprintln!(
        "nonlinear vs linear at k = 1e-3: transverse translations {dt:.2e}, rotations {dr:.2e} relative"
    );
    assert!(dt < 1e-6 && dr < 1e-6);
    let t = idx(&m, n as u32 + 1);
    let short = -nl.translations[t].x / LENGTH;
    let expect = k * k / 15.0;
    eprintln!("shortening {short:.6e}, expansion {expect:.6e}");
    // 20 chords: -5e-4 relative discretisation error (see the expansion test)
    assert!((short - expect).abs() < 1e-3 * expect);
    // the linear tip deflection is P L^3 / 3 EI (cubic elements are exact for it)
    let w = lin.translations[t].z;
    assert!(
        (w - 0.8 * p * LENGTH.powi(3) / (3.0 * EI)).abs() < 1e-9 * w.abs(),
        "linear tip {w}"
    );
}

#[test]
fn final_state_does_not_depend_on_the_load_steps() {
    // Path independence: the elastic equilibrium at k = 5 is unique, so every stepping converged
    // to 1e-9 (residual) must reach the same state; 1e-8 relative leaves room for the conditioning
    // of the axially stiff beam (EA L^2 / EI = 1e7).
    let n = 20;
    let m = model(&cantilever_deck(n, ""));
    let s = structure(&m);
    let p = 5.0 * EI / (LENGTH * LENGTH);
    let load = point_load(&m, n as u32 + 1, Vec3::new(0.0, 0.0, p), Vec3::zeros());
    let base = SolverOptions::default();
    let a = solve(&s, &load, &SolverOptions { steps: 5, ..base }).expect("5 steps");
    let b = solve(&s, &load, &SolverOptions { steps: 37, ..base }).expect("37 steps");
    let c = solve_path(&s, &load, &base, &[0.02, 0.5, 0.51, 0.9, 1.0]).expect("uneven steps");
    // one increment: cutbacks must bring it home
    let d = solve(&s, &load, &SolverOptions { steps: 1, ..base }).expect("one step with cutbacks");
    for (name, other) in [("37 steps", &b), ("uneven", &c), ("1 step", &d)] {
        let (du, dr) = difference(&a, other);
        eprintln!(
            "5 steps vs {name}: translation {du:.2e} relative, rotation {dr:.2e} rad ({} increments)",
            other.steps.len()
        );
        assert!(du < 1e-8 && dr < 1e-8, "{name}: {du:e} {dr:e}");
    }
}

#[test]
fn newton_converges_quadratically() {
    // With the consistent tangent the error squares from one iteration to the next. Checked on
    // the corrections (relative to the configuration) of a cantilever with EA L^2 / EI = 1e3:
    // with the 1e7 of the elastica tests the condition number (~EA/EI n^2) puts the round-off
    // floor of the corrections near 1e-9 and the pre-asymptotic phase is long (the tangent
    // itself is checked against finite differences in statics_tangent.rs). Every correction
    // below 1e-3 must be followed by one below C = 1e3 times its square, or by the floor 1e-13
    // (C ~ |K^-1| |K''| grows with the slenderness; measured up to ~1e2 here, while linear
    // convergence would leave ratios near 1e-1 .. 1e-2 and fail the bound at once).
    let n = 20;
    let a_stiff = AXIAL_RATIO * I / (LENGTH * LENGTH);
    let a_soft = 1e3 * I / (LENGTH * LENGTH);
    let text = cantilever_deck(n, "").replace(
        &format!("PBAR,1,1,{a_stiff:.17e}"),
        &format!("PBAR,1,1,{a_soft:.17e}"),
    );
    let m = model(&text);
    let s = structure(&m);
    let p = 3.0 * EI / (LENGTH * LENGTH);
    let load = point_load(&m, n as u32 + 1, Vec3::new(0.0, 0.0, p), Vec3::zeros());
    let sol = solve(
        &s,
        &load,
        &SolverOptions {
            steps: 3,
            tolerance: 1e-12,
            ..Default::default()
        },
    )
    .expect("converges");
    for step in &sol.steps {
        let c = &step.corrections;
        eprintln!(
            "lambda {:.3}: corrections {}",
            step.load_factor,
            c.iter().map(|c| format!("{c:.1e} ")).collect::<String>()
        );
        assert!(step.iterations <= 15, "too many iterations: {c:?}");
        for w in c.windows(2) {
            if w[0] < 1e-3 {
                assert!(
                    w[1] < 1e3 * w[0] * w[0] || w[1] < 1e-13,
                    "not quadratic: {c:?}"
                );
            }
        }
    }
}
