//! Shared by the flutter tests: the growth rate and frequency of a clamped wing's time response, measured from
//! its peaks (one column of a flight's history, whichever structure flew it).
#![allow(dead_code)]

use flexrom::app::aeroelastic_case::AeroelasticCase;
use flexrom::app::aeroelastic_run::{HistoryRow, TimeRecord, clamped, time_run};
use flexrom::rom::model::ReducedModel;

/// Growth rate sigma [1/s] and angular frequency [rad/s] of the oscillation `x(t)` after `t_start` [s]: a
/// least-squares line through the log of its peaks (parabolic peak interpolation) and the mean peak spacing.
pub fn damping(t: &[f64], x: &[f64], t_start: f64) -> (f64, f64) {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let mut peaks = Vec::new();
    for k in 1..x.len() - 1 {
        let (a, b, c) = (x[k - 1] - mean, x[k] - mean, x[k + 1] - mean);
        if t[k] >= t_start && b.abs() > a.abs() && b.abs() >= c.abs() && a * b > 0.0 && b * c > 0.0
        {
            let den = a - 2.0 * b + c;
            let off = if den != 0.0 { 0.5 * (a - c) / den } else { 0.0 };
            let dt = t[k + 1] - t[k];
            peaks.push((t[k] + off * dt, (b - 0.25 * (a - c) * off).abs()));
        }
    }
    assert!(peaks.len() >= 6, "too few peaks: {peaks:?}");
    let n = peaks.len() as f64;
    let (st, sy) = peaks
        .iter()
        .fold((0.0, 0.0), |s, p| (s.0 + p.0, s.1 + p.1.ln()));
    let (mt, my) = (st / n, sy / n);
    let (num, den) = peaks.iter().fold((0.0, 0.0), |s, p| {
        (s.0 + (p.0 - mt) * (p.1.ln() - my), s.1 + (p.0 - mt).powi(2))
    });
    let half = (peaks[peaks.len() - 1].0 - peaks[0].0) / (n - 1.0);
    (num / den, std::f64::consts::PI / half)
}

/// Growth rate [1/s] and angular frequency [rad/s] of the history column `column` of the flight `rec` after
/// `t_start` [s] ([`damping`]); the flight must have run its whole duration.
pub fn record_rate(
    rec: &TimeRecord,
    column: impl Fn(&HistoryRow) -> f64,
    t_start: f64,
) -> (f64, f64) {
    assert!(rec.stopped.is_none(), "{:?}", rec.stopped);
    let t: Vec<f64> = rec.rows.iter().map(|r| r.t_s).collect();
    let x: Vec<f64> = rec.rows.iter().map(column).collect();
    damping(&t, &x, t_start)
}

/// The time response of the clamped case `c` with `rom` from its static equilibrium: the growth rate and
/// frequency of modal coordinate `coordinate` after `t_start` [s], with the steps taken and the wall time [s].
pub fn response_rate(
    c: &AeroelasticCase,
    rom: &ReducedModel,
    coordinate: usize,
    t_start: f64,
) -> (f64, f64, usize, f64) {
    let ac = c.aircraft(rom).unwrap();
    let (sol, solver) = clamped(c, &ac, &flexrom::progress::Silent).unwrap();
    let rec = time_run(c, &ac, solver, sol.point, &flexrom::progress::Silent).unwrap();
    let (sigma, omega) = record_rate(&rec, |r| r.q[coordinate], t_start);
    (sigma, omega, rec.steps, rec.wall_time_s)
}

/// The zero of the growth rate along the speeds of `rates` ((speed [m/s], growth rate [1/s], frequency [rad/s]),
/// by increasing speed), interpolated linearly between the two speeds around the first change of sign, with the
/// frequency there [rad/s]. The first speed must decay and the last grow.
pub fn zero_crossing(rates: &[(f64, f64, f64)]) -> (f64, f64) {
    assert!(
        rates[0].1 < 0.0,
        "decays below the flutter speed: {rates:?}"
    );
    assert!(rates[rates.len() - 1].1 > 0.0, "grows above it: {rates:?}");
    let k = rates
        .windows(2)
        .position(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
        .unwrap();
    let (a, b) = (rates[k], rates[k + 1]);
    let f = -a.1 / (b.1 - a.1);
    (a.0 + f * (b.0 - a.0), a.2 + f * (b.2 - a.2))
}
