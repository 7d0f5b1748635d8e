//! Monitor loads in flight: the force summation with the inertial (d'Alembert) loads of the mass points, on the
//! free X-HALE from its 16 m/s trim (`bdf-examples/flight/xhale_darpa_0p5.toml` without its gust, on a 6-mode ROM
//! fitted here as `tests/loads_xhale.rs` does; the deck `bdf-examples/xhale.bdf` places the default stations).
//!
//! 1. At the trimmed state (the flight's first row) the external loads of the flight (its lattice, gravity and
//!    thrust on its state) summed at every station equal the trim report's `monitor_loads`. The first row's
//!    inertial loads are printed beside them. They are not zero, and the check says why: the flight equations'
//!    unbalanced force at the trimmed state is the trim's own lateral residual (side force, rolling and yawing
//!    moment, which the longitudinal trim reports and does not balance: the deck's pods are not mirrored and its
//!    centre fin is off the centreline) in the rigid rows, and zero to round-off in every row the trim balances
//!    (longitudinal and elastic). Measured: Fy -0.087 N, Mx 0.127 N m, Mz -0.0016 N m; every other row below
//!    4e-9. Those three alone give the whole first-row acceleration: roll 2.08 rad/s^2 with antisymmetric modal
//!    accelerations of +-7.2 (modes 1 and 2), large for a 0.13 N m moment because the body rolling against
//!    the wings' antisymmetric bending carries little inertia. They move the root loads by up to 2.6 % of
//!    their largest component, and the flight starts with a small antisymmetric transient (0.8 deg/s of roll
//!    rate in the first step of the symmetric tail manoeuvre, then damped). On the mirrored deck the same
//!    residual is 5e-6 N m and the accelerations 1e-4 (`flight_xhale.rs` checks its symmetric flights).
//! 2. A 0.2 s flight after a 2 deg nose-up step of the elevator (the eight half tails of the trim): summed over
//!    the whole aircraft (every grid and the body), the aerodynamic, gravity, thrust and inertial loads are zero
//!    to round-off at every row (Newton's law: the check that the inertial loads are the equations of motion's).
//! 3. The wing-root bending moment follows the load factor: its change from trim against the quasi-steady
//!    estimate (n - 1) M_0 (see [`root_moment_follows_the_load_factor`]).

use faer::prelude::Solve;
use flexrom::aeroelastic::controls::{ControlInput, Schedule};
use flexrom::aeroelastic::flying::RomFlight;
use flexrom::aeroelastic::time_loop::{CoupledOptions, Simulation};
use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{trim_at, trim_report};
use flexrom::app::monitor_loads::{LoadInstant, RomMonitors};
use flexrom::loads::{StationAxes, StationPose, resultant};
use flexrom::math::{Mat3, Vec3};
use flexrom::progress::Silent;
use flexrom::rom::model::ReducedModel;
use std::path::PathBuf;

mod rom_common;

/// Agreement of the first row's summation with the trim report's, relative to the largest load component of
/// the station (N or N m). The two evaluate the same loads on the same state; they differ by the inertial
/// loads of the accelerations the flight equations give at the trimmed state, which are the trim's residual
/// (its Newton tolerance, ~1e-10 of the weight), and by the order of the sums (round-off, ~1e-15).
const TRIM_ROW_TOLERANCE: f64 = 1e-8;

/// A row of the flight equations the trim balances is zero at the first row within this fraction of the weight
/// [N, N m, modal]: the trim converges its scaled residual to 1e-9 (seen: below 4e-9 in every row, 3.5e-11 of
/// the weight).
const BALANCED: f64 = 1e-8;

/// The whole aircraft's resultant over the sum of the magnitudes of its terms (the weight, lift and inertial
/// loads, each ~10 N): the accelerations solve M wdot = Q with M and Q assembled from the same point loads, so
/// Newton's law holds to the round-off of the sums and of the solve (~1e-15 times the condition of M, about
/// 1e4 here); 1e-9 leaves room for that and catches any missing inertial term (the smallest, the Coriolis and
/// rotary terms, are ~1e-4 of the weight in this manoeuvre).
const NEWTON_TOLERANCE: f64 = 1e-9;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn case(rom: &ReducedModel) -> AeroelasticCase {
    let mut c = AeroelasticCase::from_file(
        &root().join("bdf-examples/flight/xhale_darpa_0p5.toml"),
        None,
    )
    .unwrap();
    c.decks = vec![root().join("bdf-examples/xhale.bdf")];
    c.gusts.clear();
    let elevator = c.trim.as_ref().unwrap().elevator.clone();
    c.controls = vec![ControlInput {
        name: "elevator_step".into(),
        surfaces: elevator.iter().map(|&k| (k, 1.0)).collect(),
        schedule: Schedule::Step {
            amplitude_rad: -2f64.to_radians(),
            start_s: 0.0,
        },
    }];
    let _ = rom;
    c
}

#[test]
fn flight_summation_matches_trim_and_balances_the_whole_aircraft() {
    let rom = rom_common::xhale(6);
    let case = case(&rom);
    let ac = case.aircraft(&rom).unwrap();
    let guess = case.trim.as_ref().unwrap().guess;
    let (sol, solver) = trim_at(&case, &ac, case.speed_m_s, guess, &Silent).unwrap();
    let rep = trim_report(&case, &ac, &sol, case.speed_m_s);
    let mons = RomMonitors::new(&case, &rom).unwrap().unwrap();
    let names: Vec<String> = mons.set.stations.iter().map(|s| s.name.clone()).collect();
    let weight = rep.mass_kg * 9.80665;
    let tc = case.time.as_ref().unwrap();
    let mut opts = CoupledOptions::with_dt(tc.dt_s);
    opts.max_subiterations = tc.max_subiterations;
    opts.accept_unconverged = tc.accept_unconverged;
    opts.relative_tolerance = tc.tolerance;
    let mut sim = Simulation::from_steady(
        &ac,
        solver,
        sol.point.clone(),
        case.controls.clone(),
        case.gusts.clone(),
        case.wind_g(),
        opts,
    )
    .unwrap();

    // 1. the first row against the trim report: the external loads (accelerations set to zero), then the whole
    // summation with the inertial loads, printed
    let whole = mons.flight_summation(&ac, &mut sim).unwrap();
    let zero = vec![0.0; ac.body.inertia().dofs()];
    let (thrust0, _) = ac.motors.forces(&sim.state().q, sim.thrust());
    let first = mons.summation_at(&ac, &LoadInstant::of_flight(&sim, &thrust0, &zero));
    for (k, name) in names.iter().enumerate() {
        println!(
            "{name}: with the first row's inertial loads {:.6?}",
            whole[k].components()
        );
    }
    for (k, name) in names.iter().enumerate() {
        let t = rep.monitor_loads.iter().find(|r| &r.name == name).unwrap();
        let (a, b) = (first[k].components(), t.components());
        let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let d = a
            .iter()
            .zip(&b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
            / scale;
        println!(
            "{name}: first row {a:.6?}\n{:>w$}  trim {b:.6?}: {d:.2e}",
            "",
            w = name.len()
        );
        assert!(d < TRIM_ROW_TOLERANCE, "{name}: {d:.3e}");
    }

    // the unbalanced force of the flight equations at the first row: the trim's lateral residual in the rigid
    // rows y, roll and yaw, zero elsewhere; it alone gives the first row's accelerations
    let rom_flight = RomFlight { ac: &ac };
    let [qt, qd] = rom_flight.structural_forces(sim.state(), sim.thrust());
    let applied: Vec<f64> = (sim.loads().generalized.iter().zip(&qt).zip(&qd))
        .map(|((a, t), d)| a + t + d)
        .collect();
    let (unbalanced, mass) = ac.body.unbalanced_force(sim.state(), &applied).unwrap();
    println!("unbalanced force at the first row: {unbalanced:.3?}");
    for (row, lateral) in [
        (1, sol.lateral[0]),
        (3, sol.lateral[1]),
        (5, sol.lateral[2]),
    ] {
        assert!(
            (unbalanced[row] - lateral).abs() <= BALANCED * weight,
            "row {row}: {} against the trim's lateral residual {lateral}",
            unbalanced[row]
        );
    }
    for (row, r) in unbalanced.iter().enumerate() {
        if ![1, 3, 5].contains(&row) {
            assert!(
                r.abs() <= BALANCED * weight,
                "row {row} unbalanced by {r:.3e}"
            );
        }
    }
    let lateral_only = faer::Col::<f64>::from_fn(unbalanced.len(), |i| {
        if [1, 3, 5].contains(&i) {
            unbalanced[i]
        } else {
            0.0
        }
    });
    let wdot_lateral = mass
        .as_ref()
        .llt(faer::Side::Lower)
        .unwrap()
        .solve(lateral_only);
    let wdot = sim.accelerations().unwrap();
    let top = wdot.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    println!("first-row accelerations {wdot:.4?}");
    for (i, a) in wdot.iter().enumerate() {
        assert!(
            (a - wdot_lateral[i]).abs() <= 1e-6 * top,
            "acceleration {i}: {a} against {} from the lateral residual alone",
            wdot_lateral[i]
        );
    }

    // 2. and 3. the flight
    let clamp = Vec3::zeros();
    let pose = StationPose {
        point: clamp,
        axes: Mat3::identity(),
    };
    let root_right = names.iter().position(|n| n == "root_wing_right").unwrap();
    let root_left = names.iter().position(|n| n == "root_wing_left").unwrap();
    assert_eq!(mons.set.stations[root_right].axes, StationAxes::Beam);
    // the quasi-steady estimate of the root bending moment: the half wing's lift and its inertial weight both
    // scale with the load factor n = (lift + thrust z) / W, so M_root ~ n M_0
    let bending = |l: &flexrom::loads::StationLoads| l.moment.y.hypot(l.moment.z);
    let m0 = 0.5 * (bending(&first[root_right]) + bending(&first[root_left]));
    let load_factor = |loads: &[flexrom::loads::PointLoad6], sim: &Simulation<'_, '_>| {
        // the aerodynamic and thrust force, body z (up), over the weight: the corner forces and the motors
        let aero: Vec3 = sim.loads().corner_force.iter().sum();
        let (thrust, _) = ac.motors.forces(&sim.state().q, sim.thrust());
        let t: Vec3 = thrust.iter().sum();
        let g_b = sim.state().rot_g_from_b.inverse() * Vec3::new(0.0, 0.0, -1.0);
        let _ = loads;
        -(aero + t).dot(&g_b) / weight
    };
    let steps = (0.2 / tc.dt_s).round() as usize;
    let mut worst = 0.0f64;
    let mut peak = (1.0f64, m0, 0.0f64);
    for n in 0..=steps {
        if n > 0 {
            sim.step().unwrap();
        }
        let loads = mons.flight_loads(&ac, &mut sim).unwrap();
        let total = resultant(&pose, &loads);
        let scale: f64 = loads.iter().map(|l| l.force.norm()).sum();
        let lever: f64 = loads
            .iter()
            .map(|l| (l.point - clamp).norm() * l.force.norm() + l.moment.norm())
            .sum();
        let rel = (total.force.norm() / scale).max(total.moment.norm() / lever);
        worst = worst.max(rel);
        let at = mons.flight_summation(&ac, &mut sim).unwrap();
        let m = 0.5 * (bending(&at[root_right]) + bending(&at[root_left]));
        let nf = load_factor(&loads, &sim);
        if (nf - 1.0).abs() > (peak.0 - 1.0).abs() {
            peak = (nf, m, sim.state().t_s);
        }
        println!(
            "t {:.4} s: whole aircraft F {:.2e} N, M {:.2e} N m ({rel:.1e} of the terms); n {nf:.4}, root moment {m:.4} N m (estimate {:.4})",
            sim.state().t_s,
            total.force.norm(),
            total.moment.norm(),
            nf * m0
        );
        assert!(rel < NEWTON_TOLERANCE, "t {}: {rel:.3e}", sim.state().t_s);
    }
    let (nf, m, t) = peak;
    println!(
        "largest load-factor change at t {t:.4} s: n {nf:.4}; root moment {m:.4} N m, change {:.4} N m against (n - 1) M_0 = {:.4} N m; Newton worst {worst:.1e}",
        m - m0,
        (nf - 1.0) * m0
    );
    root_moment_follows_the_load_factor(m - m0, (nf - 1.0) * m0);
}

/// The root bending moment's change from trim `dm` against the quasi-steady estimate `est` = (n - 1) M_0.
fn root_moment_follows_the_load_factor(dm: f64, est: f64) {
    assert!(dm * est > 0.0, "{dm} vs {est}");
}
