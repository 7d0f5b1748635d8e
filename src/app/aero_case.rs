//! The TOML case file of `flexrom aero` (format and one example per feature: `bdf-examples/aero/README.md`).
//!
//! Parsing is strict: unknown keys and wrong types are errors that name the key and line; values are then
//! checked with errors naming the dotted key (`surface.wing.panels_chord`). Degrees only here (`_deg` keys);
//! everything is converted to SI radians on the way in. Relative file paths are relative to the case file.
// `!(x > 0.0)` is meant: NaN must fail these checks too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::aero::AeroError;
use crate::aero::airfoil::CamberLine;
use crate::aero::flow::{Gust, GustProfile, RigidMotion, SpanwiseShape};
use crate::aero::geometry::SurfaceSpec;
use crate::aero::lattice::{Lattice, SurfaceState};
use crate::aero::polar::Polar;
use crate::aero::solver::SolverSettings;
use crate::app::aero_case_hinge::{check_flap_axis, flap_row, hinge_from_raw};
use crate::app::aero_case_toml::{
    Counts, Mode, RawCase, RawFlow, RawGust, RawMotion, RawProfile, RawReference, RawRun,
    RawSurface,
};
use crate::math::Vec3;
use std::path::{Path, PathBuf};

/// Most bound panels a case may have: the dense influence matrix and its LU take 16 N^2 bytes (26 GB here).
const MAX_PANELS: usize = 40_000;

/// A hinge deflection schedule [rad] over time [s]: constant, or linear between samples (held at the ends).
#[derive(Debug, Clone)]
pub struct DeflectionSchedule {
    /// Sample times [s], increasing.
    pub(crate) t_s: Vec<f64>,
    /// Deflection at each sample [rad].
    pub(crate) rad: Vec<f64>,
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

/// A validated case, ready to run: one part per consumer.
#[derive(Debug, Clone)]
pub struct AeroCase {
    /// Title (defaults to the file stem).
    pub title: String,
    /// The lifting surfaces, their hinge schedules and polars (`[[surface]]`).
    pub geometry: CaseGeometry,
    /// Reference quantities of the coefficients (`[reference]`).
    pub reference: Reference,
    /// The air and the body's rigid motion through it (`[flow]`, `[motion]`, `[[gust]]`).
    pub flow: FlowCondition,
    /// What is solved and when (`[run]`: mode, time step, steps, angle sweep, steady wake length).
    pub schedule: RunSchedule,
    /// The solver's numerics (`[run]`: wake model and length, shed fraction, core radius, far field), used as
    /// they are; their `density_kg_m3` is the flow's (`flow.density_kg_m3` when the case runs).
    pub numerics: SolverSettings,
    /// Output files (`[run]`: VTK steps).
    pub output: OutputOptions,
}

/// The lifting surfaces of a case, one entry per surface in each list.
#[derive(Debug, Clone)]
pub struct CaseGeometry {
    /// Surfaces (body frame, m).
    pub surfaces: Vec<SurfaceSpec>,
    /// Hinge deflection schedule per surface (`None` without a hinge).
    pub deflections: Vec<Option<DeflectionSchedule>>,
    /// Polar per surface (no viscous drag without one).
    pub polars: Vec<Option<Polar>>,
}

/// The air and the rigid motion of the body through it (body frame `b`).
#[derive(Debug, Clone)]
pub struct FlowCondition {
    /// Air density [kg/m^3].
    pub density_kg_m3: f64,
    /// Dynamic viscosity [Pa s].
    pub viscosity_pa_s: f64,
    /// Rigid motion (steady flight when no `[motion]` table).
    pub motion: RigidMotion,
    /// Gusts.
    pub gusts: Vec<Gust>,
}

/// What a run solves: steady angles or time steps.
#[derive(Debug, Clone)]
pub struct RunSchedule {
    /// Run mode.
    pub mode: RunMode,
    /// Time step [s] (unsteady).
    pub dt_s: f64,
    /// Steps (unsteady).
    pub steps: usize,
    /// Angles of attack [rad] of a steady sweep (the flow angle alone when empty).
    pub alpha_sweep_rad: Vec<f64>,
    /// Length [m] of the steady wake.
    pub steady_wake_length_m: f64,
}

/// Output files of a run.
#[derive(Debug, Clone, Default)]
pub struct OutputOptions {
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

pub(crate) fn vec3(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// The points of a tabulated gust profile (`key`: its dotted key): at least two, finite, xi [m] not decreasing.
fn gust_table(key: &str, points: &[[f64; 2]]) -> Result<Vec<(f64, f64)>, AeroError> {
    if points.len() < 2 {
        return Err(AeroError::config(
            key,
            "a tabulated gust needs at least two [xi_m, factor] points",
        ));
    }
    for (k, p) in points.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(AeroError::config(key, format!("point {k} is not finite")));
        }
        if k > 0 && p[0] < points[k - 1][0] {
            return Err(AeroError::config(
                key,
                format!(
                    "point {k}: xi {} m is below the previous {} m",
                    p[0],
                    points[k - 1][0]
                ),
            ));
        }
    }
    Ok(points.iter().map(|p| (p[0], p[1])).collect())
}

/// A gust table of a case file (`key`: its dotted key, e.g. `gust[0]`) checked and converted: the DARPA profile is
/// the 1-cos profile with the cos(pi Y / b) spanwise form unless `spanwise` says otherwise.
pub(crate) fn gust_from_raw(key: &str, g: &RawGust) -> Result<Gust, AeroError> {
    let key = |f: &str| format!("{key}.{f}");
    let (profile, default_shape) = match g.profile {
        RawProfile::SharpEdged => (GustProfile::SharpEdged, SpanwiseShape::Uniform),
        RawProfile::OneMinusCosine => (GustProfile::OneMinusCosine, SpanwiseShape::Uniform),
        RawProfile::Darpa => (GustProfile::OneMinusCosine, SpanwiseShape::CosPiYOverB),
        RawProfile::Tabulated => (
            GustProfile::Tabulated(gust_table(&key("points"), &g.points)?),
            SpanwiseShape::Uniform,
        ),
    };
    if !g.points.is_empty() && g.profile != RawProfile::Tabulated {
        return Err(AeroError::config(
            key("points"),
            "a table of points belongs to profile = \"tabulated\" only",
        ));
    }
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
        let (speed, density_kg_m3, viscosity_pa_s) = air_from_raw(&raw.flow)?;
        let reference = reference_from_raw(&raw.reference)?;
        let flow = FlowCondition {
            density_kg_m3,
            viscosity_pa_s,
            motion: motion_from_raw(speed, raw.flow.alpha_deg, raw.motion.as_ref())?,
            gusts: raw
                .gust
                .iter()
                .enumerate()
                .map(|(k, g)| gust_from_raw(&format!("gust[{k}]"), g))
                .collect::<Result<Vec<_>, _>>()?,
        };
        let geometry = geometry_from_raw(&raw.surface, dir)?;
        let schedule = schedule_from_raw(&raw.run, &reference)?;
        let numerics = numerics_from_raw(&raw.run, &flow)?;
        Ok(Self {
            title: raw.title.unwrap_or_else(|| default_title.to_string()),
            geometry,
            reference,
            flow,
            schedule,
            numerics,
            output: OutputOptions {
                vtk_steps: raw.run.vtk_steps,
            },
        })
    }
}

/// `[flow]` checked: speed [m/s], density [kg/m^3] and viscosity [Pa s].
fn air_from_raw(f: &RawFlow) -> Result<(f64, f64, f64), AeroError> {
    Ok((
        positive("flow.speed_m_s", f.speed_m_s)?,
        positive("flow.density_kg_m3", f.density_kg_m3)?,
        positive("flow.viscosity_pa_s", f.viscosity_pa_s)?,
    ))
}

/// The rigid motion at `speed` [m/s] and angle of attack `alpha_deg` [deg], oscillating as `[motion]` says.
fn motion_from_raw(
    speed: f64,
    alpha_deg: f64,
    m: Option<&RawMotion>,
) -> Result<RigidMotion, AeroError> {
    let mut motion = RigidMotion::steady(speed, alpha_deg.to_radians());
    if let Some(m) = m {
        motion.pitch_amplitude_rad = m.pitch_amplitude_deg.to_radians();
        motion.pitch_phase_rad = m.pitch_phase_deg.to_radians();
        motion.plunge_amplitude_m = m.plunge_amplitude_m;
        motion.omega_rad_s =
            2.0 * std::f64::consts::PI * positive("motion.frequency_hz", m.frequency_hz)?;
        motion.axis_point_m = vec3(m.axis_point_m);
    }
    Ok(motion)
}

/// `[reference]` checked.
fn reference_from_raw(r: &RawReference) -> Result<Reference, AeroError> {
    Ok(Reference {
        area_m2: positive("reference.area_m2", r.area_m2)?,
        chord_m: positive("reference.chord_m", r.chord_m)?,
        span_m: positive("reference.span_m", r.span_m)?,
        point_m: vec3(r.point_m),
    })
}

/// Every `[[surface]]` checked and built, within [`MAX_PANELS`] in all.
fn geometry_from_raw(raw: &[RawSurface], dir: &Path) -> Result<CaseGeometry, AeroError> {
    if raw.is_empty() {
        return Err(AeroError::config(
            "surface",
            "at least one [[surface]] is needed",
        ));
    }
    let mut geometry = CaseGeometry {
        surfaces: Vec::new(),
        deflections: Vec::new(),
        polars: Vec::new(),
    };
    let mut total_panels = 0usize;
    for s in raw {
        let key = |f: &str| format!("surface.{}.{f}", s.name);
        let panels_span = panels_span_of(s)?;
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
        check_outline(s)?;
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
                let (hinge, sched) = hinge_from_raw(&key, h)?;
                (Some(hinge), Some(sched))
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
        let mut spec = spec;
        if let (Some(h), Some(e)) = (
            spec.hinge.as_mut(),
            s.hinge.as_ref().and_then(|h| h.flap_chord_fraction),
        ) {
            h.first_row = flap_row(&key, s, e)?;
        }
        if let Some(h) = &spec.hinge {
            check_flap_axis(&key, &spec, h)?;
        }
        // the panels themselves (camber and spacing applied) must be proper quadrilaterals
        Lattice::new(&SurfaceState {
            surfaces: vec![spec.grid(0.0)],
        })
        .map_err(|e| AeroError::config(key("leading_edge_m"), e.to_string()))?;
        geometry.surfaces.push(spec);
        geometry.deflections.push(sched);
        geometry.polars.push(polar);
    }
    Ok(geometry)
}

/// The spanwise panel counts of a surface, one per outline segment (all positive).
fn panels_span_of(s: &RawSurface) -> Result<Vec<usize>, AeroError> {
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
    Ok(panels_span)
}

/// The outline of a surface has a chord at every point and a span in every segment.
fn check_outline(s: &RawSurface) -> Result<(), AeroError> {
    let key = |f: &str| format!("surface.{}.{f}", s.name);
    let n = s.leading_edge_m.len();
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
    Ok(())
}

/// The schedule keys of `[run]` checked (the steady wake defaults to 1000 reference spans).
fn schedule_from_raw(run: &RawRun, reference: &Reference) -> Result<RunSchedule, AeroError> {
    let mode = match run.mode {
        Mode::Steady => RunMode::Steady,
        Mode::Unsteady => RunMode::Unsteady,
    };
    let (dt_s, steps) = match mode {
        RunMode::Unsteady => (
            positive(
                "run.dt_s",
                run.dt_s.ok_or_else(|| {
                    AeroError::config("run.dt_s", "required for mode = \"unsteady\"")
                })?,
            )?,
            run.steps.filter(|&s| s > 0).ok_or_else(|| {
                AeroError::config(
                    "run.steps",
                    "a positive step count is required for mode = \"unsteady\"",
                )
            })?,
        ),
        RunMode::Steady => (0.0, 0),
    };
    let steady_wake_length_m = match run.steady_wake_length_m {
        Some(l) => positive("run.steady_wake_length_m", l)?,
        None => 1000.0 * reference.span_m,
    };
    Ok(RunSchedule {
        mode,
        dt_s,
        steps,
        alpha_sweep_rad: run.alpha_sweep_deg.iter().map(|a| a.to_radians()).collect(),
        steady_wake_length_m,
    })
}

/// The numerics keys of `[run]` checked, as the solver's settings (in the air of `flow`).
fn numerics_from_raw(run: &RawRun, flow: &FlowCondition) -> Result<SolverSettings, AeroError> {
    if run.max_wake_rows == 0 {
        return Err(AeroError::config("run.max_wake_rows", "must be positive"));
    }
    if !(run.shed_fraction >= 0.0 && run.shed_fraction <= 1.0) {
        return Err(AeroError::config("run.shed_fraction", "must be in [0, 1]"));
    }
    let wake_core_radius_m = positive("run.wake_core_radius_m", run.wake_core_radius_m)?;
    let wake_on_surface_core_radius_m = run
        .wake_on_surface_core_radius_m
        .map(|rc| positive("run.wake_on_surface_core_radius_m", rc))
        .transpose()?;
    if !(0.0..=0.5).contains(&run.far_field_theta) {
        return Err(AeroError::config(
            "run.far_field_theta",
            "must be in [0, 0.5]",
        ));
    }
    Ok(SolverSettings {
        density_kg_m3: flow.density_kg_m3,
        wake: run.wake,
        max_wake_rows: run.max_wake_rows,
        shed_fraction: run.shed_fraction,
        wake_core_radius_m,
        wake_on_surface_core_radius_m,
        far_field_theta: run.far_field_theta,
        ..SolverSettings::default()
    })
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
        assert_eq!(c.geometry.surfaces[0].n_span(), 8);
        assert_eq!(c.schedule.mode, RunMode::Steady);
    }

    /// The error message of `BASE` with `from` replaced by `to`.
    fn error_with(from: &str, to: &str) -> String {
        AeroCase::from_toml(&BASE.replace(from, to), Path::new("."), "t")
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn unknown_key_is_named() {
        let e = error_with("panels_chord = 2", "panels_chord = 2\npanel_chord = 3");
        assert!(e.contains("panel_chord"), "{e}");
    }

    #[test]
    fn bad_value_is_named() {
        let e = error_with("panels_chord = 2", "panels_chord = 0");
        assert!(e.contains("surface.wing.panels_chord"), "{e}");
        let e = error_with("speed_m_s = 10.0", "speed_m_s = -1.0");
        assert!(e.contains("flow.speed_m_s"), "{e}");
        let e = error_with("mode = \"steady\"", "mode = \"unsteady\"");
        assert!(e.contains("run.dt_s"), "{e}");
        let e = error_with(
            "mode = \"steady\"",
            "mode = \"steady\"\nwake_on_surface_core_radius_m = 0.0",
        );
        assert!(e.contains("run.wake_on_surface_core_radius_m"), "{e}");
    }

    #[test]
    fn wake_core_seen_from_the_surfaces_is_read() {
        let text = BASE.replace(
            "mode = \"steady\"",
            "mode = \"steady\"\nwake_on_surface_core_radius_m = 0.01",
        );
        let c = AeroCase::from_toml(&text, Path::new("."), "t").unwrap();
        assert_eq!(c.numerics.wake_on_surface_core(), 0.01);
        let d = AeroCase::from_toml(BASE, Path::new("."), "t").unwrap();
        assert_eq!(d.numerics.wake_on_surface_core_radius_m, None);
        assert_eq!(
            d.numerics.wake_on_surface_core(),
            d.numerics.bound_core_radius_m
        );
    }
}
