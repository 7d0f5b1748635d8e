//! Free flight of the X-HALE (`bdf-examples/flight/xhale_*.toml`: the project's deck, the flight lattice of
//! `aero/xhale_flight.toml`, five motors) on a 6-mode ROM fitted here (first bending, torsion and in-plane pairs;
//! `flexrom run` uses 12 modes), each run from the 16 m/s trim.
//!
//! Checks (the figures seen here are in the README's flight table):
//! 1. time-step convergence and energy bookkeeping, DARPA gust of 0.5 m/s over its first 2 s (the tip peak is at
//!    about 1.6 s): halving the case file's dt (the wake panel length with it, the wake kept 12 m long) changes the
//!    peak tip deflection by less than 2 % and the pitch history by less than 0.1 deg; over each run the change of kinetic,
//!    strain and gravitational energy equals the work of the aerodynamic loads, thrust and damping to 1 % of the
//!    aerodynamic work (seen: about 1e-10, rounding), the residual no larger at dt/2 (or at that rounding floor);
//! 2. against the reference study's gust histories (sec. 5.3): the dynamic tip deflection of the 0.5 m/s gust, about
//!    0.22 m, and the total tip deflection of the 2 m/s gust, about 30 % of the half span, each within 25 % (the
//!    study's numbers are read off its text and figures; its structural damping, DARPA sign and spanwise form are
//!    not stated: see the README);
//! 3. rigid-aircraft dynamics: the aircraft held rigid in its trimmed shape, a one-period 1 deg pulse of the four
//!    outer tails excites a phugoid and a short-period motion, both identified from the history (the phugoid by
//!    a damped oscillation with an offset fitted to the speed by least squares; the short period from the pitch
//!    rate less its running mean). The reference is the quasi-steady linear model of the same aircraft: the
//!    longitudinal state (u, w, q, pitch) perturbed one at a time, the steady lattice loads (with the pitch
//!    rate's flow), thrust and gravity giving the accelerations of the rigid-body equations; its eigenvalues.
//!    The identified period must be within 5 % of the model's, and the short period must be damped to a tenth
//!    within 2.5 s. The damping ratio, a small difference of large terms, also feels the lag of the circulation
//!    behind the speed changes (Theodorsen's phase, 0.025 rad at the phugoid's k = 0.0045 in 2-D), which the
//!    quasi-steady model leaves out: it must lie between the model's and the model's less half the 2-D lag.
//!    Lanchester's sqrt(2) pi U / g (7.25 s at 16 m/s) is printed beside them: it holds for a large static
//!    margin, and the X-HALE's small one (a pitch stiffness comparable to its pitch damping) lengthens the
//!    phugoid: the linear model with 100 times its pitch stiffness must come within 5 % of Lanchester's;
//! 4. symmetry, on `bdf-examples/xhale_mirrored.bdf` (its own 6-mode ROM) and a lattice without the off-centre
//!    centre fin: symmetric tails and gust against the asymmetric tail input (see the test for the limit).

use flexrom::aeroelastic::controls::Schedule;
use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{HistoryRow, TimeRecord, time_run, trim_at};
use flexrom::progress::Silent;
use flexrom::rom::model::ReducedModel;
use std::path::PathBuf;
use std::sync::OnceLock;

mod rom_common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The 6-mode X-HALE ROM, fitted once for the tests of this binary.
fn rom() -> &'static ReducedModel {
    static ROM: OnceLock<ReducedModel> = OnceLock::new();
    ROM.get_or_init(|| rom_common::xhale(6))
}

/// A bundled flight case, with its duration and time step (the wake kept 12 m long).
fn case(name: &str, duration_s: f64, dt_s: f64) -> AeroelasticCase {
    let mut c =
        AeroelasticCase::from_file(&root().join("bdf-examples/flight").join(name), None).unwrap();
    let t = c.time.as_mut().expect("a time table");
    t.duration_s = duration_s;
    t.dt_s = dt_s;
    t.dt_given = true;
    t.output_every = 1;
    t.vtk_every = 0;
    c.wake_rows = (12.0 / (c.speed_m_s * dt_s)).round() as usize;
    c
}

/// The time step [s] of a bundled flight case's file.
fn case_dt(name: &str) -> f64 {
    AeroelasticCase::from_file(&root().join("bdf-examples/flight").join(name), None)
        .unwrap()
        .time
        .expect("a time table")
        .dt_s
}

fn fly(case: &AeroelasticCase) -> TimeRecord {
    fly_on(case, rom())
}

/// [`fly`] with another ROM.
fn fly_on(case: &AeroelasticCase, rom: &ReducedModel) -> TimeRecord {
    let ac = case.aircraft(rom).unwrap();
    let guess = case.trim.as_ref().unwrap().guess;
    let (sol, solver) = trim_at(case, &ac, case.speed_m_s, guess, &Silent).unwrap();
    let rec = time_run(case, &ac, solver, sol.point, &Silent).unwrap();
    assert!(rec.stopped.is_none(), "{:?}", rec.stopped);
    rec
}

fn peak_tip(rows: &[HistoryRow]) -> f64 {
    rows.iter()
        .flat_map(|r| r.tip_m.iter().copied())
        .fold(f64::NEG_INFINITY, f64::max)
}

fn energy_check(label: &str, rec: &TimeRecord) -> f64 {
    let rel = rec.energy_residual_j().abs() / rec.work_j[0].abs();
    println!(
        "{label}: energy {:.6e} -> {:.6e} J, work aero {:.6e} thrust {:.6e} damping {:.6e} J, residual {:.3e} J \
         ({rel:.2e} of the aerodynamic work)",
        rec.energy_j[0],
        rec.energy_j[1],
        rec.work_j[0],
        rec.work_j[1],
        rec.work_j[2],
        rec.energy_residual_j()
    );
    assert!(
        rel < 0.01,
        "{label}: energy residual {rel:.3e} of the aerodynamic work"
    );
    rel
}

/// The largest excursion of a tip from its trim deflection [m].
fn dynamic_tip(rows: &[HistoryRow]) -> f64 {
    let trim = &rows[0].tip_m;
    rows.iter()
        .flat_map(|r| r.tip_m.iter().zip(trim).map(|(a, b)| a - b))
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn gust_response_converges_in_the_time_step_and_matches_the_reference_study() {
    // the case file's own time step (and shed fraction), against half of it
    let dt = case_dt("xhale_darpa_0p5.toml");
    let coarse = fly(&case("xhale_darpa_0p5.toml", 2.0, dt));
    let fine = fly(&case("xhale_darpa_0p5.toml", 2.0, 0.5 * dt));
    let (p1, p2) = (peak_tip(&coarse.rows), peak_tip(&fine.rows));
    let change = (p1 - p2).abs() / p2;
    // pitch at the coarse run's times (every other fine row)
    let mut pitch = 0.0f64;
    for r in &coarse.rows {
        let f = fine
            .rows
            .iter()
            .min_by(|a, b| (a.t_s - r.t_s).abs().total_cmp(&(b.t_s - r.t_s).abs()))
            .unwrap();
        assert!((f.t_s - r.t_s).abs() < 1e-9, "common times");
        pitch = pitch.max((f.euler_deg[1] - r.euler_deg[1]).abs());
    }
    println!(
        "DARPA 0.5 m/s, 2 s: peak tip {p1:.5} m (dt {dt}) vs {p2:.5} m (dt/2): {:.3} %; pitch histories within \
         {pitch:.4} deg",
        100.0 * change
    );
    assert!(
        change < 0.02,
        "peak tip changes {:.3} % when dt is halved",
        100.0 * change
    );
    assert!(pitch < 0.1, "pitch histories differ by {pitch:.4} deg");
    let r1 = energy_check("dt", &coarse);
    let r2 = energy_check("dt/2", &fine);
    assert!(
        r2 <= r1 || r2 < 1e-8,
        "the energy residual grows when dt is halved: {r1:.3e} -> {r2:.3e}"
    );
    let dynamic = dynamic_tip(&fine.rows);
    println!(
        "DARPA 0.5 m/s: trim tips {:?} m, dynamic tip deflection {dynamic:.4} m (reference study: about 0.22 m), total {:.1} % \
         of the half span (reference study: 12 %)",
        fine.rows[0].tip_m,
        100.0 * p2 / 3.0
    );
    assert!(
        (dynamic / 0.22 - 1.0).abs() < 0.25,
        "dynamic tip deflection {dynamic:.4} m"
    );
}

#[test]
fn two_metre_per_second_gust_against_the_reference_study() {
    let rec = fly(&case("xhale_darpa_2.toml", 2.0, 0.00625));
    let total = peak_tip(&rec.rows) / 3.0;
    println!(
        "DARPA 2 m/s: total tip deflection {:.2} % of the half span (reference study: about 30 %: {:+.1} %), dynamic \
         {:.4} m",
        100.0 * total,
        100.0 * (total / 0.30 - 1.0),
        dynamic_tip(&rec.rows)
    );
    assert!(
        (total / 0.30 - 1.0).abs() < 0.25,
        "total tip deflection {:.1} %",
        100.0 * total
    );
    energy_check("DARPA 2 m/s", &rec);
}

/// Times [s] where `y` crosses zero (linear interpolation), after `t_min`.
fn zero_crossings(t: &[f64], y: &[f64], t_min: f64) -> Vec<f64> {
    (1..t.len())
        .filter(|&i| t[i - 1] >= t_min && y[i - 1] * y[i] < 0.0)
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]))
        .collect()
}

/// The quasi-steady longitudinal model of the rigid aircraft about its trim (see the module docs): the system
/// matrix of x = [V_x, V_z, Omega_y, pitch angle] (body frame `b`, SI units).
fn quasi_steady_longitudinal(c: &AeroelasticCase) -> nalgebra::Matrix4<f64> {
    use flexrom::aeroelastic::steady::evaluate;
    use flexrom::math::{UnitQuaternion, Vec3};
    let rom = rom();
    let ac = c.aircraft(rom).unwrap();
    let guess = c.trim.as_ref().unwrap().guess;
    let (sol, mut solver) = trim_at(c, &ac, c.speed_m_s, guess, &Silent).unwrap();
    let p0 = sol.point.clone();
    let dt = flexrom::app::aeroelastic_run::steady_dt(c, c.speed_m_s);
    // x = [V_x, V_z, Omega_y, pitch angle about g's y]
    let mut rates = |x: [f64; 4]| -> [f64; 4] {
        let mut s = p0.state.clone();
        s.velocity_b.x = x[0];
        s.velocity_b.z = x[1];
        s.omega_b = Vec3::new(0.0, x[2], 0.0);
        s.rot_g_from_b = UnitQuaternion::from_axis_angle(&Vec3::y_axis(), x[3]);
        let pt = evaluate(
            &ac,
            &mut solver,
            s.clone(),
            p0.deflection.clone(),
            p0.thrust_n.clone(),
            Vec3::zeros(),
            dt,
        )
        .unwrap();
        let (_, qt) = ac.motors.forces(&s.q, &p0.thrust_n);
        let applied: Vec<f64> = pt
            .loads
            .generalized
            .iter()
            .zip(&qt)
            .map(|(a, b)| a + b)
            .collect();
        let wdot = ac.body.accelerations(&s, &applied).unwrap();
        [wdot[0], wdot[2], wdot[4], x[2]]
    };
    let s0 = p0.state.clone();
    let x0 = [s0.velocity_b.x, s0.velocity_b.z, 0.0, sol.alpha_rad];
    let h = [1e-2, 1e-2, 1e-3, 1e-3];
    let mut a = nalgebra::Matrix4::<f64>::zeros();
    for j in 0..4 {
        let (mut xp, mut xm) = (x0, x0);
        xp[j] += h[j];
        xm[j] -= h[j];
        let (fp, fm) = (rates(xp), rates(xm));
        for i in 0..4 {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h[j]);
        }
    }
    a
}

/// Eigenvalues of a system matrix sorted by frequency: (rate [1/s], angular frequency [rad/s]).
fn eigenvalues_by_frequency(a: &nalgebra::Matrix4<f64>) -> Vec<(f64, f64)> {
    let mut ev: Vec<(f64, f64)> = a
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im.abs()))
        .collect();
    ev.sort_by(|p, q| p.1.total_cmp(&q.1));
    ev
}

/// A damped oscillation with an offset, `y = offset + e^{-sigma (t - t0)} (a cos omega t + b sin omega t)`, fitted
/// by least squares to the samples with `t >= t0`.
struct DampedOscillation {
    /// Decay rate [1/s].
    sigma: f64,
    /// Angular frequency [rad/s].
    omega: f64,
    offset: f64,
    /// sqrt(a^2 + b^2) at t0.
    amplitude: f64,
    /// Root-mean-square residual.
    rms: f64,
}

impl DampedOscillation {
    fn zeta(&self) -> f64 {
        self.sigma / self.sigma.hypot(self.omega)
    }
}

/// [`DampedOscillation`] fitted to `(t, y)` from `t0`: for each (sigma, omega) the three linear coefficients by
/// least squares; (sigma, omega) by a grid about `omega0` (and sigma = 0), refined around the best point five times.
fn damped_oscillation(t: &[f64], y: &[f64], t0: f64, omega0: f64) -> DampedOscillation {
    let samples: Vec<(f64, f64)> = t
        .iter()
        .zip(y)
        .filter(|(ti, _)| **ti >= t0)
        .map(|(a, b)| (*a, *b))
        .collect();
    let solve = |sigma: f64, omega: f64| -> (f64, [f64; 3]) {
        let basis = |ti: f64| {
            let e = (-sigma * (ti - t0)).exp();
            [1.0, e * (omega * ti).cos(), e * (omega * ti).sin()]
        };
        let mut a = nalgebra::Matrix3::<f64>::zeros();
        let mut r = nalgebra::Vector3::<f64>::zeros();
        for &(ti, yi) in &samples {
            let f = nalgebra::Vector3::from(basis(ti));
            a += f * f.transpose();
            r += f * yi;
        }
        let c = a.lu().solve(&r).unwrap_or_else(nalgebra::Vector3::zeros);
        let sse: f64 = samples
            .iter()
            .map(|&(ti, yi)| {
                let f = basis(ti);
                (c[0] * f[0] + c[1] * f[1] + c[2] * f[2] - yi).powi(2)
            })
            .sum();
        (sse, [c[0], c[1], c[2]])
    };
    let (mut sigma, mut omega) = (0.0, omega0);
    let (mut ds, mut dw) = (0.05, 0.1 * omega0);
    for _ in 0..6 {
        let mut best = (f64::INFINITY, sigma, omega);
        for i in -10..=10 {
            for j in -10..=10 {
                let (s, w) = (sigma + ds * i as f64 / 10.0, omega + dw * j as f64 / 10.0);
                let e = solve(s, w).0;
                if e < best.0 {
                    best = (e, s, w);
                }
            }
        }
        (sigma, omega) = (best.1, best.2);
        ds *= 0.2;
        dw *= 0.2;
    }
    let (sse, c) = solve(sigma, omega);
    DampedOscillation {
        sigma,
        omega,
        offset: c[0],
        amplitude: c[1].hypot(c[2]),
        rms: (sse / samples.len() as f64).sqrt(),
    }
}

/// Phase lag [rad] of Theodorsen's function at a small reduced frequency `k`: with the small-argument forms of the
/// Hankel functions, `C(k) = 1 / (1 + pi k / 2 - i k (ln(k / 2) + gamma))` (Euler's gamma), within 2e-5 rad of the
/// exact phase for k <= 0.01 (0.046447 against 0.046436 rad at k = 0.01).
fn theodorsen_lag_small_k(k: f64) -> f64 {
    const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;
    (-k * ((k / 2.0).ln() + EULER_GAMMA)).atan2(1.0 + std::f64::consts::PI * k / 2.0)
}

#[test]
fn theodorsen_lag_at_small_reduced_frequency() {
    // ../shared reference table: k = 0.01 has phase -2.661 deg; SciPy's Hankel functions give 0.024657 rad at k = 0.0045
    assert!((theodorsen_lag_small_k(0.01) / 2.661f64.to_radians() - 1.0).abs() < 1e-3);
    assert!((theodorsen_lag_small_k(0.0045) - 0.024657).abs() < 1e-5);
}

#[test]
fn rigid_aircraft_phugoid_and_short_period() {
    // the case file's time step and shed fraction (at twice that step, 25 ms or two chords of travel, the shed
    // fraction of 0.5 makes the circulation lead: damping 0.0134 against the quasi-steady 0.0091)
    let dt = case_dt("xhale_tails_symmetric.toml");
    let mut c = case("xhale_tails_symmetric.toml", 16.0, dt);
    c.rigid = true;
    for ci in &mut c.controls {
        ci.schedule = Schedule::Sinusoid {
            amplitude_rad: 1f64.to_radians(),
            frequency_hz: 2.0,
            start_s: 0.1,
            periods: 1.0,
        };
    }
    let rec = fly(&c);
    let t: Vec<f64> = rec.rows.iter().map(|r| r.t_s).collect();
    let speed: Vec<f64> = rec
        .rows
        .iter()
        .map(|r| r.velocity_m_s.iter().map(|v| v * v).sum::<f64>().sqrt())
        .collect();
    let dv: Vec<f64> = speed.iter().map(|v| v - speed[0]).collect();
    let q0 = &rec.rows[0].q;
    assert!(
        rec.rows.iter().all(|r| r.q == *q0),
        "a rigid aircraft keeps its trim shape"
    );
    // phugoid: the speed oscillates about (nearly) the trim speed; a damped oscillation with an offset fitted to it
    // after the pulse's short-period transient (zero crossings give the start value of its frequency)
    let zc = zero_crossings(&t, &dv, 1.0);
    assert!(zc.len() >= 3, "speed zero crossings {zc:?}");
    let half: Vec<f64> = zc.windows(2).map(|w| w[1] - w[0]).collect();
    let omega0 = std::f64::consts::PI * half.len() as f64 / half.iter().sum::<f64>();
    let fit = damped_oscillation(&t, &dv, 3.0, omega0);
    let (period, zeta) = (2.0 * std::f64::consts::PI / fit.omega, fit.zeta());
    let u = c.speed_m_s;
    let lanchester = std::f64::consts::SQRT_2 * std::f64::consts::PI * u / 9.80665;
    let a = quasi_steady_longitudinal(&c);
    let ev = eigenvalues_by_frequency(&a);
    // Lanchester's phugoid assumes the pitch settles on every speed change at once: the same model with its pitch
    // stiffness (the pitching acceleration per unit V_z, that is per angle of attack) made 100 times larger must
    // come to within 5 % of Lanchester's period (the remaining difference: the lift's own slope and the drag)
    let mut stiff = a;
    stiff[(2, 1)] *= 100.0;
    let stiff_ev = eigenvalues_by_frequency(&stiff);
    let stiff_period = 2.0 * std::f64::consts::PI / stiff_ev.iter().find(|e| e.1 > 1e-6).unwrap().1;
    let osc: Vec<&(f64, f64)> = ev.iter().filter(|e| e.1 > 1e-6).collect();
    let (ph, model_sp) = (osc[0], osc.get(2).copied());
    let model_period = 2.0 * std::f64::consts::PI / ph.1;
    let model_zeta = -ph.0 / (ph.0 * ph.0 + ph.1 * ph.1).sqrt();
    println!(
        "phugoid: period {period:.3} s, damping ratio {zeta:.5} (fit from 3 s: offset {:.2e} m/s, amplitude {:.3e} m/s, \
         rms residual {:.1e} of the amplitude); quasi-steady model {model_period:.3} s, {model_zeta:.5}; Lanchester \
         {lanchester:.3} s ({:+.1} % from the identified); model eigenvalues {ev:?}",
        fit.offset,
        fit.amplitude,
        fit.rms / fit.amplitude,
        100.0 * (period / lanchester - 1.0)
    );
    if let Some(sp) = model_sp {
        println!(
            "quasi-steady short period: {:.3} s, damping ratio {:.3}",
            2.0 * std::f64::consts::PI / sp.1,
            -sp.0 / (sp.0 * sp.0 + sp.1 * sp.1).sqrt()
        );
    }
    assert!(
        (period / model_period - 1.0).abs() < 0.05,
        "phugoid period {period:.3} s against the quasi-steady model's {model_period:.3} s"
    );
    println!(
        "the model with 100 times its pitch stiffness: phugoid {stiff_period:.3} s ({:+.1} % from Lanchester's)",
        100.0 * (stiff_period / lanchester - 1.0)
    );
    assert!(
        (stiff_period / lanchester - 1.0).abs() < 0.05,
        "a stiff-in-pitch phugoid of {stiff_period:.3} s against Lanchester's {lanchester:.3} s"
    );
    // damping: the quasi-steady model leaves out the lag of the circulation behind the speed changes that carry the
    // phugoid. A restoring force lagging by phi turns omega^2 into omega^2 (1 - i phi), i.e. the damping ratio into
    // zeta - phi / 2. The two-dimensional lag (Theodorsen's C(k) at the phugoid's reduced frequency) bounds the
    // finite wing's, which is smaller: the identified ratio lies between the model's less phi / 2 and the model's,
    // within 2e-3 either side for the fit (the fit's rms residual is below 1 % of the amplitude).
    let k = fit.omega * c.aero.reference.chord_m / (2.0 * u);
    let phi = theodorsen_lag_small_k(k);
    println!(
        "phugoid damping: identified {zeta:.5}; quasi-steady {model_zeta:.5}; with the 2-D circulation lag at k = \
         {k:.4} (phase {phi:.4} rad) {:.5}",
        model_zeta - phi / 2.0
    );
    assert!(
        fit.rms < 0.01 * fit.amplitude,
        "the phugoid fit leaves {:.1e} of its amplitude",
        fit.rms / fit.amplitude
    );
    assert!(
        zeta > model_zeta - phi / 2.0 - 2e-3 && zeta < model_zeta + 2e-3,
        "phugoid damping ratio {zeta:.5} outside [{:.5}, {:.5}]",
        model_zeta - phi / 2.0 - 2e-3,
        model_zeta + 2e-3
    );
    // short period: the pitch rate less its 2-s running mean (the phugoid's part)
    let qrate: Vec<f64> = rec.rows.iter().map(|r| r.rates_deg_s[1]).collect();
    let w = (1.0 / dt).round() as usize;
    let hp: Vec<f64> = (0..qrate.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(w), (i + w).min(qrate.len() - 1));
            qrate[i] - qrate[a..=b].iter().sum::<f64>() / (b - a + 1) as f64
        })
        .collect();
    let band = |t0: f64, t1: f64| {
        t.iter()
            .zip(&hp)
            .filter(|(ti, _)| **ti >= t0 && **ti <= t1)
            .map(|(_, v)| v.abs())
            .fold(0.0, f64::max)
    };
    let (during, after) = (band(0.1, 1.5), band(2.6, 4.0));
    let sp = zero_crossings(&t, &hp, 0.3);
    let sp: Vec<f64> = sp.into_iter().filter(|x| *x < 2.6).collect();
    let sp_period = if sp.len() >= 3 {
        2.0 * (sp[sp.len() - 1] - sp[0]) / (sp.len() - 1) as f64
    } else {
        f64::NAN
    };
    println!(
        "short period: pitch-rate oscillation {during:.4} deg/s during the pulse, {after:.5} deg/s 2.5 s after it \
         (ratio {:.3}); period about {sp_period:.2} s",
        after / during
    );
    assert!(
        after < 0.1 * during,
        "the short-period motion is not damped"
    );
}

/// A flight that leaves the ROM's range stops at the step where it does, names the quantity, keeps the history so
/// far and exits 1 (`flexrom fly` on the 6-mode ROM with a range factor far below any motion).
/// The largest lateral excursions of a flight from its start: roll and yaw [deg], side position [m] and the
/// difference of the left and right tip deflections [m].
fn lateral(rec: &TimeRecord) -> [f64; 4] {
    let at = |r: &HistoryRow| {
        [
            r.euler_deg[0],
            r.euler_deg[2],
            r.position_m[1],
            r.tip_m[0] - r.tip_m[1],
        ]
    };
    let start = at(&rec.rows[0]);
    let mut out = [0.0f64; 4];
    for r in &rec.rows {
        for ((o, x), x0) in out.iter_mut().zip(at(r)).zip(start) {
            *o = o.max((x - x0).abs());
        }
    }
    out
}

fn sci(x: &[f64]) -> String {
    x.iter()
        .map(|v| format!("{v:.2e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The largest lateral excursion of a symmetric flight of the mirrored aircraft, as a fraction of the asymmetric
/// flight's. Seen: 6e-10 to 7e-9, rounding carried through the trim (converged to 1e-10)
/// and the time steps. With the wake's far-field tree (theta = 0.25) instead of exact sums it is 4e-5 to 2e-4: the
/// tree groups target points without regard to the mirror plane, so its approximation (of order theta^3 of the far
/// field) differs between mirror-image points; with the trim's default tolerance of 1e-6 (before the own-midpoint
/// rounding of the lattice loads was removed) it was 1e-4.
const SYMMETRY_LIMIT: f64 = 1e-6;

const LATERAL: [&str; 4] = [
    "roll [deg]",
    "yaw [deg]",
    "side position [m]",
    "tip difference [m]",
];

/// A bundled flight case on the mirror-symmetric aircraft: without the lattice's centre fin, which the published
/// geometry puts 1 cm right of the centreline (the other surfaces are mirror images already). On the centreline it
/// would lie in the plane of the centre pod's and of its own wake sheets, whose vortex lines then pass by the
/// collocation points of the fin and of the lower centre tail. The trim is converged to 1e-10, and with `exact`
/// the wake is summed exactly (no far-field tree) and kept 4.8 m long, which keeps the cost of exact sums down.
fn mirrored_case(name: &str, duration_s: f64, dt_s: f64, exact: bool) -> AeroelasticCase {
    let mut c = case(name, duration_s, dt_s);
    let i = c
        .aero
        .geometry
        .surfaces
        .iter()
        .position(|s| s.name == "fin_centre")
        .expect("the centre fin");
    c.aero.geometry.surfaces.remove(i);
    for list in [
        &mut c.aero.geometry.deflections as &mut dyn Removable,
        &mut c.aero.geometry.polars,
    ] {
        list.remove_at(i);
    }
    for (surfaces, _) in c.rides.iter_mut() {
        surfaces.retain(|s| s != "fin_centre");
    }
    c.trim.as_mut().expect("a trim table").tolerance = 1e-10;
    if exact {
        c.aero.numerics.far_field_theta = 0.0;
        c.wake_rows = (4.8 / (c.speed_m_s * dt_s)).round() as usize;
    }
    c
}

trait Removable {
    fn remove_at(&mut self, i: usize);
}
impl<T> Removable for Vec<T> {
    fn remove_at(&mut self, i: usize) {
        if i < self.len() {
            self.remove(i);
        }
    }
}

/// Symmetry: on the mirror-symmetric deck and lattice, a symmetric tail input or gust leaves roll, yaw, side
/// position and the left-right tip difference below [`SYMMETRY_LIMIT`] of their excursions under the asymmetric
/// tail input (the symmetric flights with exact wake sums, see [`mirrored_case`]); on the project's deck, whose pods are not mirrored and whose centre fin is off the centreline as
/// published, the same measure is printed and must be above 1e-3.
#[test]
fn symmetric_inputs_keep_a_mirror_symmetric_aircraft_level() {
    // bdf-examples/xhale_mirrored.bdf: the left half the mirror image of the right one; its ROM fitted here
    let mirrored = rom_common::xhale_deck("xhale_mirrored.bdf", 6);
    let (t, dt) = (0.5, 0.00625);
    let scale = lateral(&fly_on(
        &mirrored_case("xhale_tails_asymmetric.toml", t, dt, false),
        &mirrored,
    ));
    println!(
        "mirrored deck, asymmetric tails (2 deg right, 1 deg left), {t} s: {} ({})",
        sci(&scale),
        LATERAL.join(", ")
    );
    let ratios = |x: [f64; 4]| -> [f64; 4] { std::array::from_fn(|i| x[i] / scale[i]) };
    let worst = |r: &[f64; 4]| r.iter().fold(0.0f64, |a, b| a.max(*b));
    let mut mirrored_worst = 0.0f64;
    for name in ["xhale_tails_symmetric.toml", "xhale_darpa_0p5.toml"] {
        let r = ratios(lateral(&fly_on(
            &mirrored_case(name, t, dt, true),
            &mirrored,
        )));
        println!(
            "mirrored deck, {name}: lateral excursions / the asymmetric case's: {}",
            sci(&r)
        );
        mirrored_worst = mirrored_worst.max(worst(&r));
    }
    // the project's deck, whose pods are not mirrored (as published): the same measure sees its asymmetry
    let r = ratios(lateral(&fly(&case("xhale_tails_symmetric.toml", t, dt))));
    println!(
        "xhale.bdf, symmetric tails: lateral excursions / the mirrored deck's asymmetric case: {}",
        sci(&r)
    );
    assert!(
        mirrored_worst < SYMMETRY_LIMIT,
        "lateral excursions on the mirrored deck up to {mirrored_worst:.3e} of the asymmetric case's"
    );
    assert!(
        worst(&r) > 1e3 * SYMMETRY_LIMIT,
        "the real deck's asymmetry should show: {r:?}"
    );
}

#[test]
fn a_diverging_flight_stops_with_its_history() {
    let dir = std::env::temp_dir().join(format!("flexrom_fly_stop_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let flight = root().join("bdf-examples/flight");
    let text = std::fs::read_to_string(flight.join("xhale_darpa_2.toml")).unwrap();
    // the 6-mode ROM of these tests as a file (a fresh clone has no `flexrom run` ROM)
    let rom_file = dir.join("rom.json");
    flexrom::app::rom_file::write_rom(&rom_file, rom()).unwrap();
    let text = text
        .replace(
            "rom = \"../../outputs/xhale/rom.json\"",
            &format!("rom = {rom_file:?}"),
        )
        .replace(
            "aero = \"../aero/xhale_flight.toml\"",
            &format!(
                "aero = {:?}",
                root().join("bdf-examples/aero/xhale_flight.toml")
            ),
        )
        .replace(
            "duration_s = 10.0",
            "duration_s = 0.25\nrange_factor = 1e-3",
        );
    let case = dir.join("diverging.toml");
    std::fs::write(&case, text).unwrap();
    let out = dir.join("out");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args([
            "fly",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{err}");
    assert!(
        err.contains("modal coordinate q") && err.contains("step"),
        "{err}"
    );
    assert!(err.contains("history so far"), "{err}");
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert!(history.lines().count() >= 2, "the history so far is kept");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_shed_fraction_outside_0_to_1_is_refused_by_its_key() {
    let text =
        std::fs::read_to_string(root().join("bdf-examples/flight/xhale_darpa_0p5.toml")).unwrap();
    let aero = root().join("bdf-examples/aero/xhale_flight.toml");
    let dir = std::env::temp_dir().join(format!("flexrom-shed-fraction-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let relative = "aero = \"../aero/xhale_flight.toml\"";
    assert!(text.contains(relative) && text.contains("shed_fraction = 0.5"));
    for bad in ["1.5", "-0.1", "nan"] {
        let p = dir.join("case.toml");
        let t = text
            .replace(relative, &format!("aero = {:?}", aero.to_str().unwrap()))
            .replace("shed_fraction = 0.5", &format!("shed_fraction = {bad}"));
        std::fs::write(&p, t).unwrap();
        let err = AeroelasticCase::from_file(&p, None)
            .err()
            .unwrap_or_else(|| panic!("shed_fraction = {bad} was accepted"))
            .to_string();
        assert!(
            err.contains("time.shed_fraction"),
            "shed_fraction = {bad}: {err}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
