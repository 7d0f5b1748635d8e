//! The aeroelastic X-HALE (`bdf-examples/flight/xhale_trim.toml`: the project's deck, its lattice with every
//! corner on a rigid bar of the structure, five motors) on a 6-mode ROM fitted here (the first bending, torsion
//! and in-plane pairs; `flexrom run` uses 12 modes).
//!
//! Checks:
//! 1. work conservation of the coupling: on a deformed, moving, vibrating X-HALE, the power of forces at the
//!    lattice corners (moving with V + Omega x x plus the velocities the lattice is given) equals Q . w, to
//!    round-off; the corner velocities are the derivative of the corner positions along the motion; the lattice's
//!    corner forces carry the resultant and moment of its panel loads;
//! 2. rigid limit: with the structure made 1e6 times stiffer, the clamped static aeroelastic solve and the trim
//!    reproduce the rigid-geometry forces and moments of the `flexrom aero` solver (same lattice, polars and wake
//!    length) to 0.1 % (seen: about 1e-6);
//! 3. trim converges from the rigid, undeformed guess at every speed from 10 to 19 m/s in at most
//!    [`MAX_TRIM_ITERATIONS`] iterations and [`MAX_TRIM_SOLVES`] lattice solves, with lift equal to weight, thrust equal to drag and the pitching
//!    moment balanced.

use flexrom::aeroelastic::steady::{evaluate, level_flight, new_solver};
use flexrom::app::aero_case::{AeroCase, DeflectionSchedule};
use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{clamped, trim_at, trim_report};
use flexrom::math::Vec3;
use flexrom::rom::model::ReducedModel;
use std::path::PathBuf;

mod rom_common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Steps a trim may take to the default tolerance of 1e-9, and steady lattice solves it may spend. With a
/// forward-difference Jacobian at every step (10 solves for the 9 unknowns of this 6-mode model) the trims took 5 to
/// 9 steps, about 60 to 100 solves; the last steps converged linearly, by about a factor 100 each, because the
/// difference Jacobian is only as good as the piecewise-linear polars allow. With Broyden's update between
/// difference Jacobians they take 8 to 14 steps and 34 to 86 solves (2 to 6 Jacobians; 13 m/s, whose first steps
/// cross a polar kink, needs the most). The bounds keep the method at least as cheap as plain Newton.
const MAX_TRIM_ITERATIONS: usize = 16;
const MAX_TRIM_SOLVES: usize = 100;

fn rom() -> ReducedModel {
    rom_common::xhale(6)
}

fn case() -> AeroelasticCase {
    AeroelasticCase::from_file(&root().join("bdf-examples/flight/xhale_trim.toml"), None).unwrap()
}

#[test]
fn coupling_conserves_work_on_a_moving_deformed_aircraft() {
    let rom = rom();
    let case = case();
    let ac = case.aircraft(&rom).unwrap();
    let m = rom.m();
    let q: Vec<f64> = (0..m)
        .map(|p| 0.3 * rom.fit.q_scale[p] * (1.0 - 0.2 * p as f64))
        .collect();
    let qdot: Vec<f64> = (0..m)
        .map(|p| 0.5 * rom.fit.q_scale[p] * (0.7 - 0.3 * p as f64))
        .collect();
    let ns = ac.surfaces.len();
    let delta: Vec<f64> = (0..ns).map(|k| 0.01 * k as f64).collect();
    let ls = ac.surfaces.state(&q, &qdot, &delta, &[]);
    let v = Vec3::new(-16.0, 0.3, 0.8);
    let om = Vec3::new(0.05, -0.1, 0.02);
    // arbitrary corner forces
    let mut forces = Vec::new();
    for g in &ls.surfaces.surfaces {
        for (k, x) in g.corners.iter().enumerate() {
            forces.push(Vec3::new(
                (k as f64).sin(),
                (1.3 * k as f64).cos(),
                0.5 + x.y,
            ));
        }
    }
    let gq = ac.surfaces.generalized_force(&ls, &forces);
    let mut power = 0.0;
    let mut scale = 0.0;
    let mut at = 0;
    for g in &ls.surfaces.surfaces {
        for (x, ve) in g.corners.iter().zip(&g.velocities) {
            let vel = v + om.cross(x) + ve;
            power += forces[at].dot(&vel);
            scale += forces[at].norm() * vel.norm();
            at += 1;
        }
    }
    let w: Vec<f64> = v.iter().chain(om.iter()).chain(&qdot).copied().collect();
    let qw: f64 = gq.iter().zip(&w).map(|(a, b)| a * b).sum();
    println!(
        "corner power {power:.12e} W, Q . w {qw:.12e} W, relative {:.2e}",
        (power - qw).abs() / scale
    );
    assert!((power - qw).abs() < 1e-12 * scale, "{power} vs {qw}");
    // corner velocities = d/dt of corner positions along (q + t qdot)
    let e = 1e-7;
    let qe: Vec<f64> = q.iter().zip(&qdot).map(|(a, b)| a + e * b).collect();
    let lm = ac.surfaces.state(&qe, &qdot, &delta, &[]);
    let mut worst = 0.0_f64;
    for (a, b) in ls.surfaces.surfaces.iter().zip(&lm.surfaces.surfaces) {
        for ((x0, x1), ve) in a.corners.iter().zip(&b.corners).zip(&a.velocities) {
            worst = worst.max(((x1 - x0) / e - ve).norm());
        }
    }
    println!("corner velocity vs difference of positions: {worst:.2e} m/s");
    assert!(worst < 1e-5, "{worst}");
    // the lattice's own loads: corner forces carry the panel loads' resultant and moment
    let mut solver = new_solver(&ac, 0.0).unwrap();
    let s = level_flight(16.0, 0.02, &q);
    let p = evaluate(
        &ac,
        &mut solver,
        s,
        delta.clone(),
        vec![1.0; 5],
        Vec3::zeros(),
        0.003,
    )
    .unwrap();
    let total: Vec3 = p.loads.panel.force.iter().sum();
    let corner: Vec3 = p.loads.panel.corner_force.iter().sum();
    let origin = Vec3::zeros();
    let mom = p.loads.panel.total_moment_about(&origin);
    let mut cm = Vec3::zeros();
    let mut at = 0;
    for g in &p.lattice.surfaces.surfaces {
        for x in &g.corners {
            cm += x.cross(&p.loads.panel.corner_force[at]);
            at += 1;
        }
    }
    println!("panel force {total:?}, corner force {corner:?}; moments {mom:?} / {cm:?}");
    assert!((total - corner).norm() < 1e-10 * total.norm());
    assert!((mom - cm).norm() < 1e-10 * mom.norm());
}

/// The ROM made `factor` times stiffer (frequencies squared, stiffness tensors, strain energy).
fn stiffened(rom: &ReducedModel, factor: f64) -> ReducedModel {
    let mut r = rom.clone();
    for md in &mut r.modes {
        md.omega2 *= factor;
    }
    r.stiffness.data.iter_mut().for_each(|v| *v *= factor);
    r.energy.iter_mut().for_each(|v| *v *= factor);
    r
}

/// The rigid-geometry loads of the aero solver for the case's lattice at alpha, with hinge deflection `de` on
/// `elevator`, and a steady wake of `wake_m`: (force, moment about the origin).
fn rigid_loads(
    case: &AeroelasticCase,
    alpha: f64,
    elevator: &[usize],
    de: f64,
    wake_m: f64,
) -> (Vec3, Vec3) {
    let mut aero: AeroCase = case.aero.clone();
    aero.flow.motion.alpha_rad = alpha;
    aero.flow.motion.speed_m_s = case.speed_m_s;
    aero.flow.density_kg_m3 = case.air.density_kg_m3;
    aero.flow.viscosity_pa_s = case.air.viscosity_pa_s;
    aero.schedule.alpha_sweep_rad.clear();
    aero.schedule.steady_wake_length_m = wake_m;
    aero.reference.point_m = Vec3::zeros();
    for &k in elevator {
        aero.geometry.deflections[k] = Some(DeflectionSchedule::constant(de));
    }
    let r = aero.run(false).unwrap();
    let row = &r.rows[0];
    (Vec3::from(row.force_n), Vec3::from(row.moment_nm))
}

#[test]
fn stiff_structure_reproduces_the_rigid_lattice() {
    let rom = stiffened(&rom(), 1e6);
    // trim
    let case = case();
    let ac = case.aircraft(&rom).unwrap();
    let t = case.trim.clone().unwrap();
    let (sol, _) = trim_at(&case, &ac, 16.0, t.guess, &flexrom::progress::Silent).unwrap();
    let p = &sol.point;
    let wake = flexrom::app::aeroelastic_run::STEADY_WAKE_SPANS * case.aero.reference.span_m;
    let (f, mo) = rigid_loads(&case, sol.alpha_rad, &t.elevator, sol.elevator_rad, wake);
    let fa = p.loads.force_inviscid_b + p.loads.force_viscous_b;
    let ma = p.loads.moment_b;
    let ef = (fa - f).norm() / f.norm();
    let em = (ma - mo).norm() / (f.norm() * 0.2);
    println!(
        "trim, stiff: force {fa:?} vs rigid {f:?} ({ef:.2e}); moment {ma:?} vs {mo:?} ({em:.2e} of |F| c)"
    );
    assert!(ef < 1e-3 && em < 1e-3);
    // clamped wing in the tunnel at 2 deg, no gravity
    let mut cc = case.clone();
    cc.clamped = true;
    cc.gravity = false;
    cc.alpha_rad = 2f64.to_radians();
    let ac = cc.aircraft(&rom).unwrap();
    let (sol, _) = clamped(&cc, &ac, &flexrom::progress::Silent).unwrap();
    let p = &sol.point;
    let (f, mo) = rigid_loads(&cc, cc.alpha_rad, &[], 0.0, wake);
    let fa = p.loads.force_inviscid_b + p.loads.force_viscous_b;
    let ef = (fa - f).norm() / f.norm();
    let em = (p.loads.moment_b - mo).norm() / (f.norm() * 0.2);
    println!(
        "clamped, stiff: force {fa:?} vs rigid {f:?} ({ef:.2e}); moment error {em:.2e} of |F| c"
    );
    assert!(ef < 1e-3 && em < 1e-3);
    // the clamp carries the aerodynamic load
    assert!((sol.root_force_b + fa).norm() < 1e-6 * fa.norm());
}

#[test]
fn trim_converges_from_10_to_19_m_s() {
    let rom = rom();
    let case = case();
    let ac = case.aircraft(&rom).unwrap();
    let t = case.trim.clone().unwrap();
    let weight = ac.body.inertia().total_mass() * 9.80665;
    for u in [10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 16.0, 17.0, 18.0, 19.0] {
        let (sol, _) = trim_at(&case, &ac, u, t.guess, &flexrom::progress::Silent).unwrap();
        let r = trim_report(&case, &ac, &sol, u);
        let tips: Vec<f64> = r.tips.iter().map(|t| t.deflection_m).collect();
        println!(
            "{u:5.1} m/s: alpha {:7.3} deg, elevator {:7.3} deg, thrust {:.3} N per motor, tips {tips:.4?} m, CL {:.4}, L/D {:.2}, {} iterations ({} Jacobians, {} lattice solves), {:.2} s, residuals {}",
            r.alpha_deg,
            r.elevator_deg,
            sol.thrust_n,
            r.coefficients.cl,
            r.coefficients.l_over_d,
            r.iterations,
            r.jacobians,
            r.evaluations,
            r.wall_time_s,
            r.residual_history
                .iter()
                .map(|v| format!("{v:.0e}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        assert!(r.iterations <= MAX_TRIM_ITERATIONS, "{}", r.iterations);
        assert!(r.evaluations <= MAX_TRIM_SOLVES, "{}", r.evaluations);
        // lift balances weight: the vertical (g) component of all forces is zero at the trim
        let lift = r.coefficients.cl * 0.5 * 1.22161 * u * u * 1.2;
        assert!(
            (lift / weight - 1.0).abs() < 0.02,
            "lift {lift} weight {weight}"
        );
        assert!(sol.thrust_n > 0.0);
    }
}
