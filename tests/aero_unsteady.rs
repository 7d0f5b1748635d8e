//! Unsteady verification in the 2-D limit (span 10^4 chords, one spanwise panel, so tip effects are below
//! 0.1 %): Wagner (sudden start), Kussner (sharp-edged gust), Theodorsen (harmonic plunge). References: the exact
//! columns of `../shared/reference/README.md`, tables B1a and B1c (computed there from Theodorsen's function by exact
//! inverse transforms), copied here as constants. Grid: 16 chordwise panels, U dt = c/16 (wake panels as long
//! as the bound ones), the case files in bdf-examples/aero/; the Kussner case is also refined to 128 panels.

use flexrom::app::aero_case::{AeroCase, RunMode};
use flexrom::app::aero_run::Row;
use std::path::PathBuf;

fn case(name: &str) -> AeroCase {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("bdf-examples/aero")
        .join(name);
    AeroCase::from_file(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Reduced time s = U t / b for a row.
fn s_of(c: &AeroCase, r: &Row) -> f64 {
    c.flow.motion.speed_m_s * r.t_s / (0.5 * c.reference.chord_m)
}

/// (s, exact Wagner phi, exact Kussner psi), reference B1c.
const INDICIAL: [(f64, f64, f64); 13] = [
    (1.0, 0.6006, 0.4167),
    (1.5, 0.6378, 0.4929),
    (2.0, 0.6693, 0.5508),
    (3.0, 0.7196, 0.6352),
    (4.0, 0.7579, 0.6945),
    (5.0, 0.7882, 0.7388),
    (6.0, 0.8126, 0.7731),
    (8.0, 0.8491, 0.8226),
    (10.0, 0.8750, 0.8561),
    (15.0, 0.9148, 0.9053),
    (20.0, 0.9366, 0.9312),
    (30.0, 0.9592, 0.9568),
    (50.0, 0.9768, 0.9760),
];

fn at_s(c: &AeroCase, rows: &[Row], s: f64) -> Option<f64> {
    rows.iter()
        .find(|r| (s_of(c, r) - s).abs() < 1e-9)
        .map(|r| r.cl)
}

fn wagner_errors() -> Vec<(f64, f64)> {
    let mut c = case("wagner_2d.toml");
    let rows = c.run(false).unwrap().rows;
    c.schedule.mode = RunMode::Steady;
    let cl_steady = c.run(false).unwrap().rows[0].cl;
    // the 2-D limit of the discretised plate: 2 pi per radian to 0.1 %
    assert!(
        (cl_steady / c.flow.motion.alpha_rad / (2.0 * std::f64::consts::PI) - 1.0).abs() < 1e-3
    );
    INDICIAL
        .iter()
        .filter_map(|&(s, phi, _)| at_s(&c, &rows, s).map(|cl| (s, cl / cl_steady / phi - 1.0)))
        .inspect(|(s, e)| println!("Wagner s = {s:5.1}: relative error {:+.2} %", 100.0 * e))
        .collect()
}

/// Wagner: CL(s) / CL_steady within 2 % of the exact phi(s) for s >= 1 (the required tolerance). The early lift is
/// sensitive to where the newest shed vortex sits: with the default (a quarter panel behind the trailing edge,
/// Katz & Plotkin's 0.2-0.3 U dt) the error is below 1 % from s = 1; shedding it half a step further aft
/// (`shed_fraction = 0.25`) gives +7 % at s = 1 and +2.5 % at s = 4 on this grid.
#[test]
fn wagner_within_2_percent_from_s1() {
    for (s, e) in wagner_errors() {
        assert!(e.abs() < 0.02, "s = {s}: {:.2} %", 100.0 * e);
    }
}

/// Kussner CL(s) / (2 pi w0 / U) at the tabulated s <= `s_max` on the case file's plate refined to `n_chord`
/// chordwise panels (a multiple of its 16), U dt = c / n_chord (wake rows as long as the panels). Returns (s, ratio, exact psi).
fn kussner_ratios(n_chord: usize, s_max: f64) -> Vec<(f64, f64, f64)> {
    let mut c = refined("kussner_2d.toml", n_chord / 16);
    c.schedule.steps = (s_max * 0.5 * c.reference.chord_m
        / (c.flow.motion.speed_m_s * c.schedule.dt_s))
        .round() as usize;
    let rows = c.run(false).unwrap().rows;
    let w0 = c.flow.gusts[0].amplitude_m_s;
    let cl_qs = 2.0 * std::f64::consts::PI * w0 / c.flow.motion.speed_m_s;
    INDICIAL
        .iter()
        .filter(|&&(s, _, _)| s <= s_max)
        .filter_map(|&(s, _, psi)| at_s(&c, &rows, s).map(|cl| (s, cl / cl_qs, psi)))
        .collect()
}

/// Kussner on the case file's own grid (16 chordwise panels) over the long tail, s = 3 to 20: within 2 %.
/// (Earlier, the discrete gust front makes this grid's error first order in the panel size: see below.)
#[test]
fn kussner_within_2_percent_tail_16_panels() {
    for (s, r, psi) in kussner_ratios(16, 20.0) {
        let e = r / psi - 1.0;
        println!(
            "Kussner 16 panels s = {s:5.1}: relative error {:+.2} %",
            100.0 * e
        );
        if s >= 3.0 {
            assert!(e.abs() < 0.02, "s = {s}: {:.2} %", 100.0 * e);
        }
    }
}

/// Kussner on a converged grid sequence (16, 32, 64, 128 chordwise panels, U dt = one panel chord), s = 1 to 3.
/// The sharp gust front is sampled at the collocation points, one more point per step, so the error during and
/// just after the penetration (0 < s <= 2, worst at s = 2 where the front leaves the plate and psi has a kink)
/// is first order in the panel size: +9 %, +4.9 %, +2.6 %, +1.4 % at s = 2. Checks: (1) the observed order is
/// one (each halving of the panel divides the error by 1.6 to 2.4) at every s; (2) the 128-panel run is within
/// the required 2 % at every s >= 1; (3) the first-order Richardson extrapolation 2 r(128) - r(64) is within
/// 0.5 % (the reference's own accuracy is 1e-4), i.e. the lattice converges to Kussner's function itself.
#[test]
fn kussner_converges_to_exact_from_s1() {
    let grids = [16, 32, 64, 128];
    let runs: Vec<Vec<(f64, f64, f64)>> = grids.iter().map(|&n| kussner_ratios(n, 3.0)).collect();
    for (i, &(s, _, psi)) in runs[0].iter().enumerate() {
        if s < 1.0 {
            continue;
        }
        let e: Vec<f64> = runs.iter().map(|r| r[i].1 / psi - 1.0).collect();
        let extrapolated = (2.0 * runs[3][i].1 - runs[2][i].1) / psi - 1.0;
        println!(
            "Kussner s = {s:3.1}: errors {} ; extrapolated {:+.3} %",
            e.iter()
                .zip(grids)
                .map(|(e, n)| format!("{n}: {:+.2} %", 100.0 * e))
                .collect::<Vec<_>>()
                .join(", "),
            100.0 * extrapolated
        );
        for w in e.windows(2) {
            let order = w[0] / w[1];
            assert!(
                (1.6..2.4).contains(&order),
                "s = {s}: error ratio {order:.2}, not first order"
            );
        }
        assert!(
            e[3].abs() < 0.02,
            "s = {s}: {:.2} % on 128 panels",
            100.0 * e[3]
        );
        assert!(
            extrapolated.abs() < 0.005,
            "s = {s}: extrapolated {:.3} %",
            100.0 * extrapolated
        );
    }
}

/// The case refined `factor` times in chord and time: panels_chord, steps and wake rows times `factor`, dt divided
/// by it (U dt stays one panel chord, the simulated time stays the same).
fn refined(name: &str, factor: usize) -> AeroCase {
    let mut c = case(name);
    c.geometry.surfaces[0].panels_chord *= factor;
    c.schedule.dt_s /= factor as f64;
    c.schedule.steps *= factor;
    c.numerics.max_wake_rows *= factor;
    c.output.vtk_steps.clear();
    c
}

/// Least-squares fit of CL over the last period to a sin(wt) + b cos(wt): the complex amplitude a + i b of
/// CL = Im[(a + i b) e^{i w t}] for a motion Im[x0 e^{i w t}], and k = w b / U.
fn harmonic_cl(c: &AeroCase) -> ((f64, f64), f64) {
    let rows = c.run(false).unwrap().rows;
    let w = c.flow.motion.omega_rad_s;
    let period = 2.0 * std::f64::consts::PI / w;
    let t_end = rows.last().unwrap().t_s;
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for r in rows.iter().filter(|r| r.t_s > t_end - period + 1e-9) {
        let (s, co) = (w * r.t_s).sin_cos();
        ss += s * s;
        sc += s * co;
        cc += co * co;
        ys += r.cl * s;
        yc += r.cl * co;
    }
    let det = ss * cc - sc * sc;
    let a = (ys * cc - yc * sc) / det;
    let b = (yc * ss - ys * sc) / det;
    (
        (a, b),
        w * 0.5 * c.reference.chord_m / c.flow.motion.speed_m_s,
    )
}

/// Theodorsen's complex CL for the case's motion: plunge h = h0 sin(w t) (h up) gives
/// CL = pi (h0/b) [k^2 - 2 i k C]; pitch theta = theta0 sin(w t) (nose up) about the axis at x = a b from
/// mid-chord gives CL / theta0 = pi (i k + a k^2) + 2 pi C [1 + i k (1/2 - a)]. C = F + i G at the case's k.
fn theodorsen_cl(c: &AeroCase, k: f64, (f, g): (f64, f64)) -> (f64, f64) {
    let pi = std::f64::consts::PI;
    let half = 0.5 * c.reference.chord_m;
    let h_b = c.flow.motion.plunge_amplitude_m / half;
    let plunge = (pi * h_b * (k * k + 2.0 * k * g), -2.0 * pi * h_b * k * f);
    let a = (c.flow.motion.axis_point_m.x - half) / half;
    let th = c.flow.motion.pitch_amplitude_rad;
    let q = k * (0.5 - a);
    let pitch = (
        th * (pi * a * k * k + 2.0 * pi * (f - g * q)),
        th * (pi * k + 2.0 * pi * (g + f * q)),
    );
    (plunge.0 + pitch.0, plunge.1 + pitch.1)
}

/// |CL - CL_Theodorsen| / |CL_Theodorsen| for the case refined `factor` times, with amplitude and phase printed.
/// The complex error bounds both: below 3 % it means the amplitude within 3 % and the phase within 1.7 deg
/// (a relative phase error is meaningless here: the pitch phase at k = 0.1 is only -2.6 deg).
fn theodorsen_error(name: &str, factor: usize, c_k: (f64, f64)) -> f64 {
    let c = refined(name, factor);
    let ((a, b), k) = harmonic_cl(&c);
    let (tr, ti) = theodorsen_cl(&c, k, c_k);
    let (amp, amp_t) = (a.hypot(b), tr.hypot(ti));
    let err = (a - tr).hypot(b - ti) / amp_t;
    println!(
        "{name} x{factor} (k = {k:.3}): |CL| {amp:.5} vs {amp_t:.5} ({:+.2} %), phase {:.2} vs {:.2} deg, complex error {:.2} %",
        100.0 * (amp / amp_t - 1.0),
        b.atan2(a).to_degrees(),
        ti.atan2(tr).to_degrees(),
        100.0 * err
    );
    err
}

/// C(k) from B1a.
const C_K01: (f64, f64) = (0.83192, -0.17230);
const C_K05: (f64, f64) = (0.59794, -0.15071);

/// k = 0.1, plunge and pitch about the quarter chord, on the case files' grid (16 chordwise panels): within the
/// required 3 %. Four periods: the start-up transient decays like Wagner's tail (about 1 % after one period).
#[test]
fn theodorsen_k01_within_3_percent() {
    for name in ["theodorsen_plunge_k01.toml", "theodorsen_pitch_k01.toml"] {
        let e = theodorsen_error(name, 1, C_K01);
        assert!(e < 0.03, "{name}: {:.2} %", 100.0 * e);
    }
}

/// k = 0.5, plunge and pitch: within 3 % on 16 panels (2.8 % and 2.6 %: the lattice leads Theodorsen by about
/// a third of a time step, +1.1 deg), and the error is first order in the step: halving the panel and the step
/// divides it by 1.6 to 2.4.
#[test]
fn theodorsen_k05_within_3_percent_and_converging() {
    for name in ["theodorsen_plunge_k05.toml", "theodorsen_pitch_k05.toml"] {
        let e1 = theodorsen_error(name, 1, C_K05);
        let e2 = theodorsen_error(name, 2, C_K05);
        assert!(e1 < 0.03, "{name}: {:.2} %", 100.0 * e1);
        assert!(
            (1.6..2.4).contains(&(e1 / e2)),
            "{name}: error ratio {:.2}",
            e1 / e2
        );
    }
}
