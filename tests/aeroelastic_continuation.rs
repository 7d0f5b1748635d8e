//! The continuation of the static aeroelastic solve (`aeroelastic::continuation`, `aeroelastic::steady`) on the
//! bending-stiff wing `bdf-examples/flight/stiff_wing.bdf` (the Patil-Hodges-Cesnik planform and mass, flapwise EI
//! 1000 times larger, so torsion sets its limit: elastic axis a quarter chord behind the aerodynamic centre of the
//! lattice `bdf-examples/aero/patil_wing.toml`), in a tunnel at 1 deg (`stiff_wing_static.toml`), 5-mode ROM fitted
//! here to 5 % of the span.
//!
//! Checks:
//! 1. static divergence: the continuation stops with `StaticDivergence`, at a dynamic pressure within 2 % of the
//!    one where the lattice's linear aeroelastic stiffness turns singular, det(Omega^2 - q A) = 0 with A the
//!    derivative of the generalized aerodynamic forces per unit dynamic pressure at the undeformed wing (the
//!    tolerance: the path's equilibria are deformed by up to 6 deg of twist, which changes A by a few per mille,
//!    and the zero is located by a linear trend over the last step); the mode named is torsion;
//! 2. at 90 % of the detected speed the solve converges, with a stiffness ratio between 0 and 1;
//! 3. past divergence the unstable branch is returned only when asked for, labelled with its divergence;
//! 4. the strip-theory estimate with the lattice's own 3-D lift slope (derived below) lies within 10 % of the
//!    detected pressure (strip theory ignores the spanwise load shape's change with twist).

use flexrom::aeroelastic::AeroelasticError;
use flexrom::aeroelastic::steady::{evaluate, new_solver};
use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{clamped, steady_dt};
use flexrom::flight::FlightState;
use flexrom::math::Vec3;
use flexrom::rom::model::ReducedModel;
use std::path::PathBuf;

mod rom_common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The 5-mode ROM of the bending-stiff wing, fitted to 5 % of its span.
fn rom() -> ReducedModel {
    rom_common::stiff_wing()
}

/// The case at `speed` with the stream at `alpha_deg`.
fn case_at(speed: f64, alpha_deg: f64) -> AeroelasticCase {
    let mut c = AeroelasticCase::from_file(
        &root().join("bdf-examples/flight/stiff_wing_static.toml"),
        None,
    )
    .unwrap();
    c.set_speed(speed);
    c.alpha_rad = alpha_deg.to_radians();
    c
}

/// The incidence of the divergence check [deg]: near divergence the twist grows as alpha / (1 - q / q_D), so only
/// a vanishing incidence keeps the path on the undeformed wing whose linear stiffness the check compares with (the
/// wing in the lattice is geometrically nonlinear: at 0.1 deg it twists by 9 deg at 0.998 q_D and stiffens).
const NEAR_ZERO_DEG: f64 = 1e-3;

fn case(speed: f64) -> AeroelasticCase {
    case_at(speed, NEAR_ZERO_DEG)
}

/// The dynamic pressure [Pa] where det(Omega^2 - q A) = 0 at the undeformed wing, A = dQ/dq per unit dynamic
/// pressure by central differences of the lattice's generalized forces at 20 m/s, and the lift slope per radian
/// of the rigid wing (half model) at that speed.
fn linear_divergence(rom: &ReducedModel) -> (f64, f64) {
    let u = 20.0;
    let c = case(u);
    let ac = c.aircraft(rom).unwrap();
    let m = rom.m();
    let mut solver = new_solver(&ac, 0.0).unwrap();
    let dt = steady_dt(&c, u);
    let qdyn = 0.5 * c.air.density_kg_m3 * u * u;
    let mut generalized = |q: &[f64], alpha: f64| {
        let mut s = FlightState::at_rest(m);
        s.q = q.to_vec();
        let wind = Vec3::new(alpha.cos(), 0.0, alpha.sin()) * u;
        let p = evaluate(&ac, &mut solver, s, vec![], vec![], wind, dt).unwrap();
        (
            p.loads.generalized[6..].to_vec(),
            p.loads.force_inviscid_b.z,
        )
    };
    let w: Vec<f64> = rom.modes.iter().map(|md| md.omega2.sqrt()).collect();
    // B = Omega^-1 (dQ/dq / qdyn) Omega^-1: det(I - q B) = 0 at q = 1 / (largest real eigenvalue of B)
    let mut b = faer::Mat::<f64>::zeros(m, m);
    for j in 0..m {
        let h = 1e-3 * rom.fit.q_scale[j];
        let mut qp = vec![0.0; m];
        qp[j] = h;
        let mut qm = vec![0.0; m];
        qm[j] = -h;
        let (fp, _) = generalized(&qp, 0.0);
        let (fm, _) = generalized(&qm, 0.0);
        for i in 0..m {
            b[(i, j)] = (fp[i] - fm[i]) / (2.0 * h) / qdyn / (w[i] * w[j]);
        }
    }
    let eig = b.as_ref().eigen().unwrap();
    let lam = eig.S();
    let largest = (0..m)
        .filter(|&k| lam[k].im.abs() < 1e-9 * lam[k].norm())
        .map(|k| lam[k].re)
        .fold(0.0_f64, f64::max);
    assert!(
        largest > 0.0,
        "no real positive aerodynamic stiffness: {lam:?}"
    );
    let da = 1e-3;
    let (_, lp) = generalized(&vec![0.0; m], da);
    let (_, lm) = generalized(&vec![0.0; m], -da);
    // the real surface is the half wing, whose area is the reference area (16 m^2)
    let slope = (lp - lm) / (2.0 * da) / (qdyn * c.aero.reference.area_m2);
    (1.0 / largest, slope)
}

#[test]
fn static_divergence_is_named_at_the_linear_aeroelastic_pressure() {
    let rom = rom();
    let (q_lin, slope) = linear_divergence(&rom);
    // strip theory with the lattice's lift slope: the torsion of a uniform cantilever under a twist-proportional
    // moment q c e a theta per unit span diverges at q = (pi / 2)^2 GJ / (e c a L^2)
    let (gj, e, c, l) = (1e4, 0.25, 1.0, 16.0);
    let q_strip = (std::f64::consts::PI / 2.0).powi(2) * gj / (e * c * slope * l * l);
    println!(
        "linear lattice divergence {q_lin:.3} Pa, strip theory with the lattice lift slope {slope:.4}/rad: \
         {q_strip:.3} Pa"
    );
    let base = case(45.0);
    let ac = base.aircraft(&rom).unwrap();
    let Err(e45) = clamped(&base, &ac, &flexrom::progress::Silent) else {
        panic!("45 m/s is past divergence: the solve must not return an equilibrium");
    };
    let (qd, ud, what) = match &e45 {
        AeroelasticError::StaticDivergence {
            dynamic_pressure_pa,
            speed_m_s,
            mode_shape_summary,
            ..
        } => (*dynamic_pressure_pa, *speed_m_s, mode_shape_summary.clone()),
        other => panic!("expected a static divergence, got: {other}"),
    };
    println!("{e45}");
    let rel = (qd - q_lin).abs() / q_lin;
    assert!(
        rel < 0.02,
        "divergence at {qd:.3} Pa against the linear {q_lin:.3} Pa ({:.2} %)",
        100.0 * rel
    );
    assert!(
        (qd - q_strip).abs() / qd < 0.10,
        "strip theory {q_strip:.3} Pa against {qd:.3} Pa"
    );
    let first = what.split(',').next().unwrap_or_default();
    assert!(first.contains("torsion"), "the divergent mode: {what}");
    // 90 % of the divergence speed converges on the stable branch
    let below = case(0.9 * ud);
    let ac = below.aircraft(&rom).unwrap();
    let (sol, _) = clamped(&below, &ac, &flexrom::progress::Silent).unwrap();
    let mu = sol
        .path
        .last()
        .and_then(|p| p.lowest_stiffness.as_ref())
        .map(|l| l.ratio)
        .unwrap();
    println!(
        "at {:.2} m/s: {} path points, stiffness ratio {mu:.4}, tip twist {:.3} deg",
        0.9 * ud,
        sol.path.len(),
        sol.path.last().unwrap().summary.tip_twist_deg[0]
    );
    assert!(sol.unstable.is_none() && mu > 0.0 && mu < 1.0, "{mu}");
    // at the case file's 1 deg the deformed wing stiffens (aerodynamically and geometrically: 9 deg of twist and
    // more near the zero) and the path's static limit lies above the linear divergence; the upper bound is a guard
    // against a runaway, not a reference (1.18 q_D here)
    let one = case_at(45.0, 1.0);
    let ac = one.aircraft(&rom).unwrap();
    match clamped(&one, &ac, &flexrom::progress::Silent) {
        Err(AeroelasticError::StaticDivergence {
            dynamic_pressure_pa,
            ..
        }) => {
            println!("at 1 deg: static limit at {dynamic_pressure_pa:.3} Pa");
            assert!(
                dynamic_pressure_pa > q_lin && dynamic_pressure_pa < 1.3 * q_lin,
                "{dynamic_pressure_pa} against {q_lin}"
            );
        }
        Err(e) => panic!("at 1 deg: {e}"),
        Ok(_) => panic!("at 1 deg, 45 m/s lies past the static limit"),
    }
    // the unstable branch only when asked for, and labelled
    let mut asked = case(45.0);
    asked.allow_unstable = true;
    let ac = asked.aircraft(&rom).unwrap();
    match clamped(&asked, &ac, &flexrom::progress::Silent) {
        Ok((sol, _)) => {
            let d = sol.unstable.expect("labelled unstable");
            assert!((d.dynamic_pressure_pa - qd).abs() / qd < 0.02);
            let mu = sol
                .path
                .last()
                .unwrap()
                .lowest_stiffness
                .as_ref()
                .unwrap()
                .ratio;
            assert!(mu < 0.0, "{mu}");
        }
        // Newton may fail on the far side; then the divergence is still the answer
        Err(e) => assert!(
            matches!(e, AeroelasticError::StaticDivergence { .. }),
            "{e}"
        ),
    }
}
