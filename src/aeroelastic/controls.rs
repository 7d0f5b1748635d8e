//! Control inputs: time histories of the hinge deflection of named sets of all-moving surfaces.
//!
//! A schedule gives a deflection delta(t) [rad] and its rate [rad/s]: a sinusoid A sin(2 pi f (t - t0)) for
//! t0 <= t <= t0 + n / f (zero outside), a ramp from 0 at t0 to A at t0 + T (held after), a step A from t0 on,
//! or a table linear between samples (held at the ends). An input applies its schedule times a gain to each of
//! its surfaces (e.g. 2 on the right tails and 1 on the left for an asymmetric input), on top of their trim
//! deflections.

use std::f64::consts::PI;

/// The time history of one control input.
#[derive(Debug, Clone, PartialEq)]
pub enum Schedule {
    /// A sin(2 pi f (t - t0)) over `periods` periods from `start_s`.
    Sinusoid {
        /// Amplitude A [rad].
        amplitude_rad: f64,
        /// Frequency f [Hz].
        frequency_hz: f64,
        /// Start t0 [s].
        start_s: f64,
        /// Number of periods n.
        periods: f64,
    },
    /// Linear from 0 at `start_s` to A at `start_s + duration_s`, then held.
    Ramp {
        /// Final value A [rad].
        amplitude_rad: f64,
        /// Start [s].
        start_s: f64,
        /// Duration [s] (> 0).
        duration_s: f64,
    },
    /// A from `start_s` on.
    Step {
        /// Value A [rad].
        amplitude_rad: f64,
        /// Start [s].
        start_s: f64,
    },
    /// Linear between samples (times increasing), held at the ends.
    Table {
        /// Sample times [s].
        t_s: Vec<f64>,
        /// Deflections [rad].
        rad: Vec<f64>,
    },
}

impl Schedule {
    /// Deflection [rad] and rate [rad/s] at `t` [s].
    pub fn at(&self, t: f64) -> (f64, f64) {
        match self {
            Schedule::Sinusoid {
                amplitude_rad,
                frequency_hz,
                start_s,
                periods,
            } => {
                let tau = t - start_s;
                if tau < 0.0 || tau * frequency_hz > *periods {
                    (0.0, 0.0)
                } else {
                    let w = 2.0 * PI * frequency_hz;
                    (
                        amplitude_rad * (w * tau).sin(),
                        amplitude_rad * w * (w * tau).cos(),
                    )
                }
            }
            Schedule::Ramp {
                amplitude_rad,
                start_s,
                duration_s,
            } => {
                let f = (t - start_s) / duration_s;
                if f <= 0.0 {
                    (0.0, 0.0)
                } else if f >= 1.0 {
                    (*amplitude_rad, 0.0)
                } else {
                    (amplitude_rad * f, amplitude_rad / duration_s)
                }
            }
            Schedule::Step {
                amplitude_rad,
                start_s,
            } => {
                if t >= *start_s {
                    (*amplitude_rad, 0.0)
                } else {
                    (0.0, 0.0)
                }
            }
            Schedule::Table { t_s, rad } => {
                let n = t_s.len();
                if n == 0 {
                    return (0.0, 0.0);
                }
                if n == 1 || t <= t_s[0] {
                    return (rad[0], 0.0);
                }
                if t >= t_s[n - 1] {
                    return (rad[n - 1], 0.0);
                }
                let k = t_s.partition_point(|&x| x <= t).clamp(1, n - 1);
                let slope = (rad[k] - rad[k - 1]) / (t_s[k] - t_s[k - 1]);
                (rad[k - 1] + slope * (t - t_s[k - 1]), slope)
            }
        }
    }
}

/// One control input: a schedule applied, with a gain each, to a set of surfaces.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlInput {
    /// Name (for outputs).
    pub name: String,
    /// (surface index, gain) pairs.
    pub surfaces: Vec<(usize, f64)>,
    /// The time history.
    pub schedule: Schedule,
}

/// Deflections [rad] and rates [rad/s] of `n` surfaces at `t`: `base` plus every input.
pub fn deflections(
    n: usize,
    base: &[f64],
    inputs: &[ControlInput],
    t: f64,
) -> (Vec<f64>, Vec<f64>) {
    let mut d: Vec<f64> = (0..n)
        .map(|k| base.get(k).copied().unwrap_or(0.0))
        .collect();
    let mut r = vec![0.0; n];
    for inp in inputs {
        let (v, dv) = inp.schedule.at(t);
        for &(k, gain) in &inp.surfaces {
            if k < n {
                d[k] += gain * v;
                r[k] += gain * dv;
            }
        }
    }
    (d, r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedules_and_their_rates() {
        let s = Schedule::Sinusoid {
            amplitude_rad: 0.1,
            frequency_hz: 0.25,
            start_s: 1.0,
            periods: 1.0,
        };
        assert_eq!(s.at(0.5), (0.0, 0.0));
        let (v, r) = s.at(2.0);
        assert!((v - 0.1).abs() < 1e-12 && r.abs() < 1e-12);
        assert_eq!(s.at(5.5), (0.0, 0.0));
        let h = 1e-6;
        let fd = (s.at(1.7 + h).0 - s.at(1.7 - h).0) / (2.0 * h);
        assert!((fd - s.at(1.7).1).abs() < 1e-8);
        let t = Schedule::Table {
            t_s: vec![0.0, 1.0, 3.0],
            rad: vec![0.0, 0.2, -0.2],
        };
        let (v, r) = t.at(2.0);
        assert!((v - 0.0).abs() < 1e-12 && (r + 0.2).abs() < 1e-12);
        assert_eq!(t.at(9.0), (-0.2, 0.0));
        let ramp = Schedule::Ramp {
            amplitude_rad: 0.3,
            start_s: 1.0,
            duration_s: 2.0,
        };
        assert_eq!(ramp.at(2.0), (0.15, 0.15));
        let inputs = [ControlInput {
            name: "tails".into(),
            surfaces: vec![(0, 2.0), (2, 1.0)],
            schedule: Schedule::Step {
                amplitude_rad: 0.01,
                start_s: 0.0,
            },
        }];
        let (d, _) = deflections(3, &[0.5], &inputs, 1.0);
        assert_eq!(d, vec![0.52, 0.0, 0.01]);
    }
}
