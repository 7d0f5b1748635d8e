//! The clamped wing of Patil, Hodges and Cesnik (J. Aircraft 38(1), 2001), `bdf-examples/flight/patil_wing.bdf`,
//! with the vortex lattice `bdf-examples/aero/patil_wing.toml` (flat plate, 6 x 16 panels, symmetry plane at the
//! root: the wing acts as half of a 32 m wing) and a 5-mode ROM (flap 1-3, torsion 1, chordwise 1) fitted here.
//!
//! Checks:
//! 1. static aeroelastic deflection at 2 deg grows monotonically with the dynamic pressure, and at small loads it
//!    is the linear static aeroelastic answer (the ROM's linear stiffness with the lattice's generalized-force
//!    derivative at the undeformed shape, one linear system) within 0.5 %;
//! 2. flutter in the time domain: after a small disturbance the torsion coordinate decays below the flutter speed
//!    and grows above it; the zero of the measured damping (log decrement of its peaks) is within 6 % of the
//!    published 32.2 m/s (strip theory) and its frequency within 10 % of 22.6 rad/s.

use flexrom::aeroelastic::steady::{evaluate, new_solver};
use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::clamped;
use flexrom::flight::FlightState;
use flexrom::math::Vec3;
use flexrom::rom::model::ReducedModel;
use std::path::PathBuf;

mod rom_common;
mod time_response;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rom() -> ReducedModel {
    rom_common::patil_wing()
}

fn case(name: &str) -> AeroelasticCase {
    AeroelasticCase::from_file(&root().join("bdf-examples/flight").join(name), None).unwrap()
}

/// Tip (grid 33) vertical deflection [m] at q.
fn tip_z(rom: &ReducedModel, q: &[f64]) -> f64 {
    let g = rom.grids.iter().position(|g| g.id == 33).unwrap();
    rom.displacement(q)[6 * g + 2]
}

#[test]
fn static_deflection_grows_with_dynamic_pressure_and_matches_the_linear_answer() {
    let rom = rom();
    let mut base = case("patil_static.toml");
    let mut tips = Vec::new();
    for u in [5.0, 10.0, 15.0, 20.0, 25.0] {
        base.set_speed(u);
        let ac = base.aircraft(&rom).unwrap();
        let (sol, _) = clamped(&base, &ac, &flexrom::progress::Silent).unwrap();
        let z = tip_z(&rom, &sol.point.state.q);
        println!(
            "U = {u:5.1} m/s: tip {z:.5} m, q {:?}, root force z {:.3} N, {} iterations, residuals {:?}",
            sol.point
                .state
                .q
                .iter()
                .map(|v| format!("{v:.3e}"))
                .collect::<Vec<_>>(),
            sol.root_force_b.z,
            sol.newton.iterations,
            sol.newton.history
        );
        tips.push((u, z));
    }
    for w in tips.windows(2) {
        assert!(
            w[1].1 > w[0].1,
            "tip deflection must grow with speed: {tips:?}"
        );
    }
    // linear static aeroelastic answer at 10 m/s: (Omega^2 - dQ/dq) q = Q(0)
    base.set_speed(10.0);
    let ac = base.aircraft(&rom).unwrap();
    let m = rom.m();
    let mut solver = new_solver(&ac, 0.0).unwrap();
    let wind = Vec3::new(base.alpha_rad.cos(), 0.0, base.alpha_rad.sin()) * 10.0;
    let dt = flexrom::app::aeroelastic_run::steady_dt(&base, 10.0);
    let mut q_force = |q: &[f64]| {
        let mut s = FlightState::at_rest(m);
        s.q = q.to_vec();
        evaluate(&ac, &mut solver, s, vec![], vec![], wind, dt)
            .unwrap()
            .loads
            .generalized[6..]
            .to_vec()
    };
    let q0 = q_force(&vec![0.0; m]);
    let h = 1e-3;
    let mut a = faer::Mat::<f64>::zeros(m, m);
    for j in 0..m {
        let mut qj = vec![0.0; m];
        qj[j] = h;
        let qf = q_force(&qj);
        for i in 0..m {
            a[(i, j)] = -(qf[i] - q0[i]) / h;
        }
        a[(j, j)] += rom.modes[j].omega2;
    }
    use faer::linalg::solvers::Solve;
    let rhs = faer::Col::<f64>::from_fn(m, |i| q0[i]);
    let ql = a.partial_piv_lu().solve(&rhs);
    let ql: Vec<f64> = (0..m).map(|i| ql[i]).collect();
    let g = rom.grids.iter().position(|g| g.id == 33).unwrap();
    let lin_tip: f64 = (0..m).map(|p| rom.phi.at(6 * g + 2, p) * ql[p]).sum();
    let nonlin = tips[1].1;
    let rel = (nonlin - lin_tip).abs() / lin_tip.abs();
    println!(
        "10 m/s: nonlinear tip {nonlin:.6} m, linear {lin_tip:.6} m, difference {:.3} %",
        100.0 * rel
    );
    assert!(rel < 0.005, "{rel}");
}

/// Flutter speed [m/s] and frequency [rad/s] of the ROM's time responses at `speeds` with `nc` chordwise panels.
fn flutter(rom: &ReducedModel, nc: usize, speeds: &[f64]) -> (f64, f64) {
    let mut base = case("patil_flutter.toml");
    base.aero.geometry.surfaces[0].panels_chord = nc;
    base.wake_rows = 20 * nc;
    // the runs are independent (and mostly serial inside): one thread each
    let rates: Vec<(f64, f64, f64)> = std::thread::scope(|scope| {
        let runs: Vec<_> = speeds
            .iter()
            .map(|&u| {
                let mut c = base.clone();
                scope.spawn(move || {
                    c.set_speed(u);
                    if let Some(t) = &mut c.time {
                        t.dt_s = 1.0 / nc as f64 / u;
                    }
                    let (sigma, omega, steps, wall) = time_response::response_rate(&c, rom, 2, 0.6);
                    println!(
                        "{nc} chordwise panels, U = {u:4.1} m/s: growth rate {sigma:+.4} 1/s, frequency {omega:.3} \
                         rad/s, {steps} steps, {wall:.1} s"
                    );
                    (u, sigma, omega)
                })
            })
            .collect();
        runs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    time_response::zero_crossing(&rates)
}

/// The lattice's flutter speed converges like 1 / n_chord (seen from 6 to 16 panels: 35.3, 34.7, 34.3, 34.0, 33.7
/// m/s at 6, 8, 10, 12, 16); Richardson's extrapolation of 6 and 12 panels gives the converged value, which must
/// be within 6 % of the strip-theory 32.2 m/s (above it: the three-dimensional lattice loses lift towards the
/// tip, where the flutter mode moves most), and the frequency within 10 % of 22.6 rad/s.
#[test]
fn flutter_speed_and_frequency_from_the_time_response() {
    let rom = rom();
    let (u6, w6) = flutter(&rom, 6, &[33.0, 36.0]);
    let (u12, w12) = flutter(&rom, 12, &[33.0, 36.0]);
    let (uf, wf) = (2.0 * u12 - u6, 2.0 * w12 - w6);
    println!(
        "flutter: {u6:.2} m/s, {w6:.2} rad/s (6 panels); {u12:.2} m/s, {w12:.2} rad/s (12 panels); extrapolated \
         {uf:.2} m/s ({:+.2} % of 32.2), {wf:.2} rad/s ({:+.2} % of 22.6)",
        100.0 * (uf / 32.2 - 1.0),
        100.0 * (wf / 22.6 - 1.0)
    );
    assert!(
        u6 > u12 && u12 > uf,
        "the lattice converges from above: {u6} {u12} {uf}"
    );
    assert!((uf / 32.2 - 1.0).abs() < 0.06, "{uf}");
    assert!((wf / 22.6 - 1.0).abs() < 0.10, "{wf}");
    assert!((w12 / 22.6 - 1.0).abs() < 0.10, "{w12}");
}
