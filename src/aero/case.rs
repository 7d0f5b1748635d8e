//! The TOML case file of `flexrom aero` (format and one example per feature: `bdf-examples/aero/README.md`).
//!
//! Parsing is strict: unknown keys and wrong types are errors that name the key and line; values are then
//! checked with errors naming the dotted key (`surface.wing.panels_chord`). Degrees only here (`_deg` keys);
//! everything is converted to SI radians on the way in. Relative file paths are relative to the case file.
// `!(x > 0.0)` is meant: NaN must fail these checks too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::aero::AeroError;
use crate::aero::airfoil::CamberLine;
use crate::aero::case_toml::{Counts, Mode, RawCase, RawGust, RawProfile};
use crate::aero::flow::{Gust, GustProfile, RigidMotion, SpanwiseShape};
use crate::aero::geometry::{Hinge, SurfaceSpec};
use crate::aero::lattice::{Lattice, SurfaceState};
use crate::aero::polar::Polar;
use crate::aero::solver::WakeModel;
use crate::math::Vec3;
use std::path::{Path, PathBuf};

/// Most bound panels a case may have: the dense influence matrix and its LU take 16 N^2 bytes (26 GB here).
const MAX_PANELS: usize = 40_000;

/// A hinge deflection schedule [rad] over time [s]: constant, or linear between samples (held at the ends).
#[derive(Debug, Clone)]
pub struct DeflectionSchedule {
    t_s: Vec<f64>,
    rad: Vec<f64>,
}

impl DeflectionSchedule {
    /// A constant deflection [rad].
    pub fn constant(rad: f64) -> Self {
        Self {
            t_s: vec![0.0],
            rad: vec![rad],
        }
    }
    /// Deflection [rad] at `t` [s].
    pub fn at(&self, t: f64) -> f64 {
        let n = self.t_s.len();
        if n == 1 || t <= self.t_s[0] {
            return self.rad[0];
        }
        if t >= self.t_s[n - 1] {
            return self.rad[n - 1];
        }
        let k = self.t_s.partition_point(|&x| x < t).clamp(1, n - 1);
        let f = (t - self.t_s[k - 1]) / (self.t_s[k] - self.t_s[k - 1]);
        self.rad[k - 1] + f * (self.rad[k] - self.rad[k - 1])
    }
    /// True when the deflection changes in time.
    pub fn varies(&self) -> bool {
        self.rad.iter().any(|&r| r != self.rad[0])
    }
}

/// Steady or time-marching run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunMode {
    /// Steady solve(s), one per angle of attack.
    Steady,
    /// Time marching from an impulsive start.
    Unsteady,
}

/// Reference quantities for coefficients.
#[derive(Debug, Clone, Copy)]
pub struct Reference {
    /// Reference area S [m^2].
    pub area_m2: f64,
    /// Reference chord c [m] (pitching moment).
    pub chord_m: f64,
    /// Reference span b [m] (aspect ratio b^2 / S for the span efficiency).
    pub span_m: f64,
    /// Moment reference point [m], body frame.
    pub point_m: Vec3,
}

/// A validated case, ready to run.
#[derive(Debug, Clone)]
pub struct AeroCase {
    /// Title (defaults to the file stem).
    pub title: String,
    /// Surfaces.
    pub surfaces: Vec<SurfaceSpec>,
    /// Hinge deflection schedule per surface (`None` without a hinge).
    pub deflections: Vec<Option<DeflectionSchedule>>,
    /// Polar per surface (no viscous drag without one).
    pub polars: Vec<Option<Polar>>,
    /// Air density [kg/m^3].
    pub density_kg_m3: f64,
    /// Dynamic viscosity [Pa s].
    pub viscosity_pa_s: f64,
    /// Rigid motion (steady flight when no `[motion]` table).
    pub motion: RigidMotion,
    /// Gusts.
    pub gusts: Vec<Gust>,
    /// Reference quantities.
    pub reference: Reference,
    /// Run mode.
    pub mode: RunMode,
    /// Time step [s] (unsteady).
    pub dt_s: f64,
    /// Steps (unsteady).
    pub steps: usize,
    /// Wake model.
    pub wake: WakeModel,
    /// Ring rows kept per surface.
    pub max_wake_rows: usize,
    /// See [`crate::aero::SolverSettings::shed_fraction`].
    pub shed_fraction: f64,
    /// Free-wake core radius [m].
    pub wake_core_radius_m: f64,
    /// Far-field opening angle of the ring blocks (see `far_field`; 0: exact sums).
    pub far_field_theta: f64,
    /// Length [m] of the steady wake.
    pub steady_wake_length_m: f64,
    /// Angles of attack [rad] of a steady sweep (the flow angle alone when empty).
    pub alpha_sweep_rad: Vec<f64>,
    /// Steps at which VTK files are written (unsteady).
    pub vtk_steps: Vec<usize>,
}

fn positive(key: &str, v: f64) -> Result<f64, AeroError> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(AeroError::config(
            key,
            format!("must be positive and finite, got {v}"),
        ))
    }
}

fn vec3(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// A gust table of a case file (`key`: its dotted key, e.g. `gust[0]`) checked and converted: the DARPA profile is
/// the 1-cos profile with the cos(pi Y / b) spanwise form unless `spanwise` says otherwise.
pub(crate) fn gust_from_raw(key: &str, g: &RawGust) -> Result<Gust, AeroError> {
    let key = |f: &str| format!("{key}.{f}");
    let (profile, default_shape) = match g.profile {
        RawProfile::SharpEdged => (GustProfile::SharpEdged, SpanwiseShape::Uniform),
        RawProfile::OneMinusCosine => (GustProfile::OneMinusCosine, SpanwiseShape::Uniform),
        RawProfile::Darpa => (GustProfile::OneMinusCosine, SpanwiseShape::CosPiYOverB),
    };
    if profile == GustProfile::OneMinusCosine {
        positive(&key("length_m"), g.length_m)?;
    }
    if g.sign != 1.0 && g.sign != -1.0 {
        return Err(AeroError::config(key("sign"), "must be 1 or -1"));
    }
    let d = vec3(g.direction);
    if !(d.norm() > 0.0) {
        return Err(AeroError::config(
            key("direction"),
            "must be a non-zero vector",
        ));
    }
    Ok(Gust {
        profile,
        amplitude_m_s: g.sign * g.amplitude_m_s,
        length_m: g.length_m,
        front_x_m: g.front_x_m,
        direction: d.normalize(),
        spanwise: g.spanwise.unwrap_or(default_shape),
        semi_span_m: positive(&key("semi_span_m"), g.semi_span_m)?,
    })
}

impl AeroCase {
    /// Read and validate a case file.
    pub fn from_file(path: &Path) -> Result<Self, AeroError> {
        let text = std::fs::read_to_string(path).map_err(|source| AeroError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "aero".into());
        Self::from_toml(&text, dir, &stem).map_err(|e| match e {
            AeroError::Toml { message, .. } => AeroError::Toml {
                path: path.to_path_buf(),
                message,
            },
            AeroError::Config { key, message } => AeroError::FileConfig {
                path: path.to_path_buf(),
                key,
                message,
            },
            other => other,
        })
    }

    /// Parse and validate TOML text; relative paths are taken from `dir`.
    pub fn from_toml(text: &str, dir: &Path, default_title: &str) -> Result<Self, AeroError> {
        let raw: RawCase = toml::from_str(text).map_err(|e| AeroError::Toml {
            path: PathBuf::from("<case>"),
            message: e.to_string(),
        })?;
        let speed = positive("flow.speed_m_s", raw.flow.speed_m_s)?;
        let density = positive("flow.density_kg_m3", raw.flow.density_kg_m3)?;
        let mu = positive("flow.viscosity_pa_s", raw.flow.viscosity_pa_s)?;
        let reference = Reference {
            area_m2: positive("reference.area_m2", raw.reference.area_m2)?,
            chord_m: positive("reference.chord_m", raw.reference.chord_m)?,
            span_m: positive("reference.span_m", raw.reference.span_m)?,
            point_m: vec3(raw.reference.point_m),
        };
        let mut motion = RigidMotion::steady(speed, raw.flow.alpha_deg.to_radians());
        if let Some(m) = &raw.motion {
            motion.pitch_amplitude_rad = m.pitch_amplitude_deg.to_radians();
            motion.pitch_phase_rad = m.pitch_phase_deg.to_radians();
            motion.plunge_amplitude_m = m.plunge_amplitude_m;
            motion.omega_rad_s =
                2.0 * std::f64::consts::PI * positive("motion.frequency_hz", m.frequency_hz)?;
            motion.axis_point_m = vec3(m.axis_point_m);
        }
        let gusts = raw
            .gust
            .iter()
            .enumerate()
            .map(|(k, g)| gust_from_raw(&format!("gust[{k}]"), g))
            .collect::<Result<Vec<_>, _>>()?;
        if raw.surface.is_empty() {
            return Err(AeroError::config(
                "surface",
                "at least one [[surface]] is needed",
            ));
        }
        let mut surfaces = Vec::new();
        let mut deflections = Vec::new();
        let mut polars = Vec::new();
        let mut total_panels = 0usize;
        for s in &raw.surface {
            let key = |f: &str| format!("surface.{}.{f}", s.name);
            let n = s.leading_edge_m.len();
            if n < 2 {
                return Err(AeroError::config(
                    key("leading_edge_m"),
                    "needs at least two points",
                ));
            }
            if s.trailing_edge_m.len() != n {
                return Err(AeroError::config(
                    key("trailing_edge_m"),
                    format!("needs {n} points like leading_edge_m"),
                ));
            }
            let panels_span = match &s.panels_span {
                Counts::One(c) if n == 2 => vec![*c],
                Counts::One(_) => {
                    return Err(AeroError::config(
                        key("panels_span"),
                        format!("give one count per segment ({})", n - 1),
                    ));
                }
                Counts::Many(v) if v.len() == n - 1 => v.clone(),
                Counts::Many(v) => {
                    return Err(AeroError::config(
                        key("panels_span"),
                        format!("{} counts for {} segments", v.len(), n - 1),
                    ));
                }
            };
            if panels_span.contains(&0) {
                return Err(AeroError::config(
                    key("panels_span"),
                    "counts must be positive",
                ));
            }
            if s.panels_chord == 0 {
                return Err(AeroError::config(key("panels_chord"), "must be positive"));
            }
            let panels: usize = panels_span
                .iter()
                .sum::<usize>()
                .saturating_mul(s.panels_chord);
            total_panels = total_panels.saturating_add(panels);
            if total_panels > MAX_PANELS {
                return Err(AeroError::config(
                    key("panels_span"),
                    format!(
                        "{total_panels} panels so far: the dense influence matrix of more than {MAX_PANELS} \
                         panels would not fit in memory ({:.0} GB at {MAX_PANELS})",
                        16.0 * (MAX_PANELS as f64).powi(2) / 1e9
                    ),
                ));
            }
            for k in 0..n {
                let chord = vec3(s.trailing_edge_m[k]) - vec3(s.leading_edge_m[k]);
                if !(chord.norm() > 0.0) {
                    return Err(AeroError::config(
                        key("trailing_edge_m"),
                        format!("point {k} coincides with leading-edge point {k} (zero chord)"),
                    ));
                }
                if k + 1 < n {
                    let le = vec3(s.leading_edge_m[k + 1]) - vec3(s.leading_edge_m[k]);
                    let te = vec3(s.trailing_edge_m[k + 1]) - vec3(s.trailing_edge_m[k]);
                    if !(le.norm() > 0.0 && te.norm() > 0.0) {
                        return Err(AeroError::config(
                            key("leading_edge_m"),
                            format!("segment {k} (points {k} and {}) has zero span", k + 1),
                        ));
                    }
                }
            }
            let camber = match &s.camber_file {
                Some(p) => Some(
                    CamberLine::from_selig_file(&dir.join(p))
                        .map_err(|e| AeroError::config(key("camber_file"), e.to_string()))?,
                ),
                None => None,
            };
            let polar = match &s.polar_file {
                Some(p) => Some(
                    Polar::from_csv_file(&dir.join(p))
                        .map_err(|e| AeroError::config(key("polar_file"), e.to_string()))?,
                ),
                None => None,
            };
            let (hinge, sched) = match &s.hinge {
                Some(h) => {
                    let (a, b) = (vec3(h.axis_a_m), vec3(h.axis_b_m));
                    if !((b - a).norm() > 0.0) {
                        return Err(AeroError::config(
                            key("hinge.axis_b_m"),
                            "must differ from axis_a_m",
                        ));
                    }
                    let sched = if h.history_t_s.is_empty() && h.history_deflection_deg.is_empty() {
                        DeflectionSchedule {
                            t_s: vec![0.0],
                            rad: vec![h.deflection_deg.to_radians()],
                        }
                    } else {
                        if h.history_t_s.len() != h.history_deflection_deg.len()
                            || h.history_t_s.is_empty()
                        {
                            return Err(AeroError::config(
                                key("hinge.history_deflection_deg"),
                                "needs one value per history_t_s entry",
                            ));
                        }
                        if h.history_t_s.windows(2).any(|w| !(w[1] > w[0])) {
                            return Err(AeroError::config(
                                key("hinge.history_t_s"),
                                "times must increase",
                            ));
                        }
                        DeflectionSchedule {
                            t_s: h.history_t_s.clone(),
                            rad: h
                                .history_deflection_deg
                                .iter()
                                .map(|d| d.to_radians())
                                .collect(),
                        }
                    };
                    (Some(Hinge { a, b }), Some(sched))
                }
                None => (None, None),
            };
            let spec = SurfaceSpec {
                name: s.name.clone(),
                leading_edge: s.leading_edge_m.iter().map(|p| vec3(*p)).collect(),
                trailing_edge: s.trailing_edge_m.iter().map(|p| vec3(*p)).collect(),
                panels_span,
                panels_chord: s.panels_chord,
                spacing_span: s.spacing_span,
                spacing_chord: s.spacing_chord,
                camber,
                hinge,
            };
            if !(spec.area() > 0.0) {
                return Err(AeroError::config(
                    key("leading_edge_m"),
                    "the surface has zero area",
                ));
            }
            // the panels themselves (camber and spacing applied) must be proper quadrilaterals
            Lattice::new(&SurfaceState {
                surfaces: vec![spec.grid(0.0)],
            })
            .map_err(|e| AeroError::config(key("leading_edge_m"), e.to_string()))?;
            surfaces.push(spec);
            deflections.push(sched);
            polars.push(polar);
        }
        let mode = match raw.run.mode {
            Mode::Steady => RunMode::Steady,
            Mode::Unsteady => RunMode::Unsteady,
        };
        let (dt_s, steps) = match mode {
            RunMode::Unsteady => (
                positive(
                    "run.dt_s",
                    raw.run.dt_s.ok_or_else(|| {
                        AeroError::config("run.dt_s", "required for mode = \"unsteady\"")
                    })?,
                )?,
                raw.run.steps.filter(|&s| s > 0).ok_or_else(|| {
                    AeroError::config(
                        "run.steps",
                        "a positive step count is required for mode = \"unsteady\"",
                    )
                })?,
            ),
            RunMode::Steady => (0.0, 0),
        };
        if raw.run.max_wake_rows == 0 {
            return Err(AeroError::config("run.max_wake_rows", "must be positive"));
        }
        if !(raw.run.shed_fraction >= 0.0 && raw.run.shed_fraction <= 1.0) {
            return Err(AeroError::config("run.shed_fraction", "must be in [0, 1]"));
        }
        let steady_wake_length_m = match raw.run.steady_wake_length_m {
            Some(l) => positive("run.steady_wake_length_m", l)?,
            None => 1000.0 * reference.span_m,
        };
        Ok(Self {
            title: raw.title.unwrap_or_else(|| default_title.to_string()),
            surfaces,
            deflections,
            polars,
            density_kg_m3: density,
            viscosity_pa_s: mu,
            motion,
            gusts,
            reference,
            mode,
            dt_s,
            steps,
            wake: raw.run.wake,
            max_wake_rows: raw.run.max_wake_rows,
            shed_fraction: raw.run.shed_fraction,
            wake_core_radius_m: positive("run.wake_core_radius_m", raw.run.wake_core_radius_m)?,
            far_field_theta: {
                let th = raw.run.far_field_theta;
                if !(0.0..=0.5).contains(&th) {
                    return Err(AeroError::config(
                        "run.far_field_theta",
                        "must be in [0, 0.5]",
                    ));
                }
                th
            },
            steady_wake_length_m,
            alpha_sweep_rad: raw
                .run
                .alpha_sweep_deg
                .iter()
                .map(|a| a.to_radians())
                .collect(),
            vtk_steps: raw.run.vtk_steps,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = r#"
[flow]
speed_m_s = 10.0
density_kg_m3 = 1.225
[reference]
area_m2 = 4.0
chord_m = 1.0
span_m = 4.0
[run]
mode = "steady"
[[surface]]
name = "wing"
leading_edge_m = [[0.0, -2.0, 0.0], [0.0, 2.0, 0.0]]
trailing_edge_m = [[1.0, -2.0, 0.0], [1.0, 2.0, 0.0]]
panels_span = 8
panels_chord = 2
"#;

    #[test]
    fn minimal_case_parses() {
        let c = AeroCase::from_toml(BASE, Path::new("."), "t").unwrap();
        assert_eq!(c.surfaces[0].n_span(), 8);
        assert_eq!(c.mode, RunMode::Steady);
    }

    #[test]
    fn unknown_key_is_named() {
        let e = AeroCase::from_toml(
            &BASE.replace("panels_chord = 2", "panels_chord = 2\npanel_chord = 3"),
            Path::new("."),
            "t",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("panel_chord"), "{e}");
    }

    #[test]
    fn bad_value_is_named() {
        let e = AeroCase::from_toml(
            &BASE.replace("panels_chord = 2", "panels_chord = 0"),
            Path::new("."),
            "t",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("surface.wing.panels_chord"), "{e}");
        let e = AeroCase::from_toml(
            &BASE.replace("speed_m_s = 10.0", "speed_m_s = -1.0"),
            Path::new("."),
            "t",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("flow.speed_m_s"), "{e}");
        let e = AeroCase::from_toml(
            &BASE.replace("mode = \"steady\"", "mode = \"unsteady\""),
            Path::new("."),
            "t",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("run.dt_s"), "{e}");
    }
}
