//! The full-order static aeroelastic solve (`aeroelastic::full_order`): the lattice riding on the corotational
//! finite-element structure of the deck, on the Patil-Hodges-Cesnik wing (`bdf-examples/flight/patil_wing.bdf`,
//! the case `bdf-examples/flight/patil_static.toml`: flat plate, 6 x 16 panels, symmetry plane at the root).
//!
//! Checks:
//! 1. riding: the nodal loads are the work-conjugate of the corner forces, and a rigid motion of the whole
//!    structure moves the corners rigidly;
//! 2. at small dynamic pressure the full-order deflection is the linear static aeroelastic answer (K - A) u = f
//!    (A by differences of the lattice loads along every free DOF);
//! 3. the equilibrium does not depend on the modal basis of the Newton's aerodynamic stiffness (only the
//!    iteration count does);
//! 4. the continuation in the dynamic pressure, ROM (5 modes fitted here, range 40 % of the span) against full
//!    order at 2 and 4 deg up to large deflection.

use flexrom::aeroelastic::continuation::{ContinuationOptions, follow};
use flexrom::aeroelastic::full_order::{FullClamped, FullClampedSetup, FullOrderAircraft};
use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::steady_dt;
use flexrom::app::full_order_run::{full_order_aircraft, full_tip_grids};
use flexrom::fe::structure::{Structure, StructureOptions};
use flexrom::math::Vec3;
use flexrom::model::{Model, NodeIndex};
use flexrom::statics::State;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn model() -> Model {
    let deck =
        flexrom::bdf::parse_files(&[root().join("bdf-examples/flight/patil_wing.bdf")]).unwrap();
    Model::from_deck(&deck).unwrap()
}

fn structure(model: &Model, spc: Option<u32>) -> Structure<'_> {
    Structure::new(
        model,
        StructureOptions {
            spc_set: spc,
            ..Default::default()
        },
    )
    .unwrap()
}

fn case() -> AeroelasticCase {
    AeroelasticCase::from_file(&root().join("bdf-examples/flight/patil_static.toml"), None).unwrap()
}

/// A reproducible pseudo-random number in [-1, 1).
fn rand(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

fn setup(case: &AeroelasticCase, s: &Structure, speed: f64, alpha_deg: f64) -> FullClampedSetup {
    FullClampedSetup {
        speed_m_s: speed,
        alpha_rad: alpha_deg.to_radians(),
        deflection: vec![],
        dt_s: steady_dt(case, speed),
        tolerance: 1e-8,
        max_iterations: 30,
        tips: full_tip_grids(case, s),
    }
}

/// A residual history as short text.
fn hist(h: &[f64]) -> String {
    h.iter()
        .map(|v| format!("{v:.2e}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The corner forces' virtual work equals the nodal loads' for random spin and translation increments, and the
/// corners follow a rigid motion of the whole (unclamped) structure rigidly.
#[test]
fn riding_lattice_is_work_conjugate_and_moves_rigidly() {
    let model = model();
    let s = structure(&model, None);
    let case = case();
    let ac: FullOrderAircraft = full_order_aircraft(&case, &s, 3).unwrap();
    let n = s.n_free();
    let mut seed = 7;
    // a deformed state: large random rotations and translations
    let mut state = State::reference(&s);
    let big: Vec<f64> = (0..n).map(|_| 0.3 * rand(&mut seed)).collect();
    state.apply_increment(&s, &big, 16.0);
    let ls = ac.lattice.state(&state, &[]);
    let nc: usize = ls.surfaces.surfaces.iter().map(|g| g.corners.len()).sum();
    let f: Vec<Vec3> = (0..nc)
        .map(|_| Vec3::new(rand(&mut seed), rand(&mut seed), rand(&mut seed)))
        .collect();
    let nodal = ac.lattice.nodal_loads(&s, &state, &ls, &f);
    let carriers = ac.lattice.carriers(0).unwrap();
    for trial in 0..5 {
        let v: Vec<f64> = (0..n).map(|_| rand(&mut seed)).collect();
        let w_nodal: f64 = nodal.iter().zip(&v).map(|(a, b)| a * b).sum();
        let mut w_corner = 0.0;
        let mut scale = 0.0;
        for (k, (x, fk)) in ls.surfaces.surfaces[0].corners.iter().zip(&f).enumerate() {
            let m = carriers[k];
            let [du, dw] = s.dofs().gather(NodeIndex(m), &v);
            let xm = model.grids[m].x + state.nodes[m].translation;
            let dx = du + dw.cross(&(x - xm));
            w_corner += fk.dot(&dx);
            scale += fk.norm() * dx.norm();
        }
        let rel = (w_nodal - w_corner).abs() / scale;
        println!(
            "trial {trial}: corner work {w_corner:.12e}, nodal work {w_nodal:.12e}, relative {rel:.2e}"
        );
        // one sum of products in a different order: rounding of a few hundred terms, far below 1e-12
        assert!(rel < 1e-12, "{rel}");
        // and the increment really moves the corners by dx (first order: the difference is O(eps^2))
        let eps = 1e-6;
        let mut moved = state.clone();
        let dx: Vec<f64> = v.iter().map(|a| a * eps).collect();
        moved.apply_increment(&s, &dx, 16.0);
        let lm = ac.lattice.state(&moved, &[]);
        let mut worst = 0.0f64;
        for (k, (x, y)) in ls.surfaces.surfaces[0]
            .corners
            .iter()
            .zip(&lm.surfaces.surfaces[0].corners)
            .enumerate()
        {
            let m = carriers[k];
            let [du, dw] = s.dofs().gather(NodeIndex(m), &v);
            let xm = model.grids[m].x + state.nodes[m].translation;
            let pred = (du + dw.cross(&(x - xm))) * eps;
            worst = worst.max((y - x - pred).norm() / pred.norm().max(1e-30));
        }
        // second-order remainder: |dw| eps ~ 1e-6 relative (arms up to the chord, spins of order 1)
        assert!(
            worst < 1e-4,
            "first-order motion of the corners off by {worst:.2e}"
        );
    }
    // rigid motion: every grid translated by t and turned by R about the origin
    let rot = nalgebra::UnitQuaternion::from_scaled_axis(Vec3::new(0.4, -0.7, 1.1));
    let t = Vec3::new(1.5, -2.0, 0.7);
    let mut rigid = State::reference(&s);
    for (g, node) in rigid.nodes.iter_mut().enumerate() {
        let x0 = model.grids[g].x;
        node.translation = rot * x0 + t - x0;
        node.rotation = rot;
    }
    let l0 = ac.lattice.state(&State::reference(&s), &[]);
    let l1 = ac.lattice.state(&rigid, &[]);
    let mut worst = 0.0f64;
    for (a, b) in l0
        .surfaces
        .surfaces
        .iter()
        .zip(&l1.surfaces.surfaces)
        .take(1)
    {
        for (x0, x1) in a.corners.iter().zip(&b.corners) {
            worst = worst.max((rot * x0 + t - x1).norm());
        }
    }
    println!("rigid motion: largest corner error {worst:.2e} m on a 16 m wing");
    // positions of order 16 m through one rotation and two sums: 1e-12 of the span
    assert!(worst < 1e-12 * 16.0, "{worst}");
}

/// At 10 m/s and 2 deg (tip deflection about 1 % of the span) the full-order equilibrium is the linear static
/// aeroelastic answer (K - A) u = f0: K the linear stiffness of the deck, A = d f_aero / du at the undeformed
/// wing by forward differences along every free DOF (step 1e-5 m or rad: truncation near 1e-5 / 0.035 rad of
/// the lift's own nonlinearity), f0 the loads of the undeformed wing.
#[test]
fn small_dynamic_pressure_matches_the_linear_static_aeroelastic_answer() {
    let t0 = std::time::Instant::now();
    let model = model();
    let s = structure(&model, Some(1));
    let case = case();
    let ac = full_order_aircraft(&case, &s, 5).unwrap();
    let u = 10.0;
    let mut p = FullClamped::new(&ac, setup(&case, &s, u, 2.0)).unwrap();
    let sol = p
        .solve_at(1.0, &State::reference(&s), &flexrom::progress::Silent)
        .unwrap();
    let tip = full_tip_grids(&case, &s)[0];
    let z_full = sol.summary.tip_deflection_m[0];
    println!(
        "full order at {u} m/s: tip {z_full:.6} m, twist {:.4} deg, {} iterations, {} lattice solves, residuals {}",
        sol.summary.tip_twist_deg[0],
        sol.newton.iterations,
        sol.newton.evaluations,
        hist(&sol.newton.history)
    );
    let n = s.n_free();
    let reference = State::reference(&s);
    let f0 = p.point(&reference, u).unwrap().nodal;
    let h = 1e-5;
    let sys = flexrom::fe::assembly::assemble(&s).unwrap();
    let mut k = sys.stiffness.to_dense();
    for j in 0..n {
        let mut sj = reference.clone();
        let mut e = vec![0.0; n];
        e[j] = h;
        sj.apply_increment(&s, &e, 16.0);
        let fj = p.point(&sj, u).unwrap().nodal;
        for i in 0..n {
            k[(i, j)] -= (fj[i] - f0[i]) / h;
        }
    }
    use faer::linalg::solvers::Solve;
    let rhs = faer::Col::<f64>::from_fn(n, |i| f0[i]);
    let x = k.partial_piv_lu().solve(&rhs);
    let xv: Vec<f64> = (0..n).map(|i| x[i]).collect();
    let z_lin = s.dofs().gather(NodeIndex(tip), &xv)[0].z;
    let rel = (z_full - z_lin).abs() / z_lin.abs();
    println!(
        "linear answer: tip {z_lin:.6} m; full order differs by {:.3} % ({:.1} s)",
        100.0 * rel,
        t0.elapsed().as_secs_f64()
    );
    assert!(rel < 0.005, "{rel}");
}

/// The equilibrium does not depend on the modal basis of the Newton's aerodynamic stiffness (it only shapes the
/// Jacobian): with 3, 5 and 8 modes (the torsion mode is the third) the tip deflection at 25 m/s agrees to 1e-6 (the residual tolerance 1e-8 of
/// the loads times the conditioning of a slender wing), and more modes take no more iterations.
#[test]
fn the_equilibrium_is_independent_of_the_modal_basis() {
    let model = model();
    let s = structure(&model, Some(1));
    let case = case();
    let mut out = Vec::new();
    for m in [3, 5, 8] {
        let t0 = std::time::Instant::now();
        let ac = full_order_aircraft(&case, &s, m).unwrap();
        println!("modes: {:?}", ac.basis.names);
        let mut p = FullClamped::new(&ac, setup(&case, &s, 25.0, 2.0)).unwrap();
        let sol = p
            .solve_at(1.0, &State::reference(&s), &flexrom::progress::Silent)
            .unwrap();
        println!(
            "{m} modes: tip {:.8} m, twist {:.5} deg, {} iterations, {} lattice solves, residuals {}, {:.2} s",
            sol.summary.tip_deflection_m[0],
            sol.summary.tip_twist_deg[0],
            sol.newton.iterations,
            sol.newton.evaluations,
            hist(&sol.newton.history),
            t0.elapsed().as_secs_f64()
        );
        out.push((m, sol.summary.tip_deflection_m[0], sol.newton.iterations));
    }
    for w in out.windows(2) {
        assert!((w[1].1 - w[0].1).abs() < 1e-6 * w[0].1.abs(), "{out:?}");
    }
    assert!(out[2].2 <= out[0].2, "{out:?}");
}

mod rom_common;

/// The 5-mode ROM of the wing (flap 1-3, torsion 1, chordwise 1) fitted over the default range (tip deflection
/// up to 40 % of the span).
fn rom(model: &Model) -> flexrom::rom::model::ReducedModel {
    use flexrom::rom::model::{Provenance, StiffnessForm};
    let c = rom_common::clamped(model, 1, 5);
    let prov = Provenance::new(vec!["patil_wing.bdf".into()], Some(1), 16.0, 33);
    let (rom, summary) = rom_common::fit(&c, prov, StiffnessForm::Energy);
    assert!(summary.failures.is_empty(), "{:?}", summary.failures);
    rom
}

/// The continuation of the full order in the dynamic pressure at 2 and 4 deg up to a tip deflection near 40 % of
/// the span, and the ROM at the path's speeds: the differences are printed (the ROM's accuracy at large deflection
/// is what this measures); the test checks the full order's path (deflection growing with the dynamic pressure,
/// the stiffness ratio falling from 1, Newton converging in few iterations).
#[test]
fn rom_against_full_order_along_the_dynamic_pressure() {
    let t0 = std::time::Instant::now();
    let model = model();
    let s = structure(&model, Some(1));
    let mut case = case();
    let ac = full_order_aircraft(&case, &s, 5).unwrap();
    let rom = rom(&model);
    println!("ROM fitted in {:.1} s", t0.elapsed().as_secs_f64());
    for (alpha, target) in [(2.0, 32.0), (4.0, 26.0)] {
        let t1 = std::time::Instant::now();
        let mut p = FullClamped::new(&ac, setup(&case, &s, target, alpha)).unwrap();
        let path = follow(
            &mut p,
            ContinuationOptions::clamped(),
            &flexrom::progress::Silent,
        )
        .unwrap_or_else(|e| panic!("{alpha} deg: {e}"));
        println!(
            "{alpha} deg: path of {} points ({} cutbacks) in {:.1} s",
            path.points.len(),
            path.cutbacks,
            t1.elapsed().as_secs_f64()
        );
        case.alpha_rad = alpha.to_radians();
        let mut last_tip = 0.0;
        let mut rom_failed = false;
        for pt in &path.points {
            let u = pt.condition.speed_m_s;
            case.set_speed(u);
            let rac = case.aircraft(&rom).unwrap();
            // the ROM from rest at each speed, until its Newton first fails (it does not recover at higher speeds)
            let (rz, rt) = if rom_failed {
                (f64::NAN, f64::NAN)
            } else {
                match flexrom::app::aeroelastic_run::clamped(
                    &case,
                    &rac,
                    &flexrom::progress::Silent,
                ) {
                    Ok((sol, _)) => {
                        let r = flexrom::app::full_order_run::rom_summary(&case, &rac, &sol);
                        (r.tip_deflection_m[0], r.tip_twist_deg[0])
                    }
                    Err(e) => {
                        println!("  ROM at {u:.2} m/s: {e}");
                        rom_failed = true;
                        (f64::NAN, f64::NAN)
                    }
                }
            };
            let fz = pt.summary.tip_deflection_m[0];
            let ft = pt.summary.tip_twist_deg[0];
            let mu = pt.lowest_stiffness.as_ref().map_or(f64::NAN, |l| l.ratio);
            println!(
                "  U {u:6.2} m/s: full tip {fz:8.4} m ({:5.1} % span), twist {ft:7.3} deg, lift {:8.2} N, root bending {:9.2} N m, mu {mu:.4}, {} it, {} solves; ROM tip {rz:8.4} m ({:+.2} %), twist {rt:7.3} deg ({:+.3} deg)",
                100.0 * fz / 16.0,
                pt.summary.lift_n,
                pt.summary.root_bending_n_m,
                pt.iterations,
                pt.evaluations,
                100.0 * (rz / fz - 1.0),
                rt - ft
            );
            assert!(
                fz > last_tip,
                "the deflection grows with the dynamic pressure"
            );
            last_tip = fz;
            // the stiffness ratio: 1 without air, falling toward divergence, positive on the stable path
            assert!(mu > 0.0 && mu < 1.0, "{mu}");
            // Newton with the modal aerodynamic stiffness: quadratic in the basis, the rest a fast fixed point; the
            // first step's axial overshoot of the slender beams (|r| up to 1e4 |f_ext|) costs a few more
            // (measured: 6 at 7 % of the span to 13 at 28 %)
            assert!(pt.iterations <= 20, "{} iterations", pt.iterations);
        }
    }
    println!("total {:.1} s", t0.elapsed().as_secs_f64());
}
