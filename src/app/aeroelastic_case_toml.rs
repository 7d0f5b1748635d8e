//! The serde mirror of the aeroelastic case file (TOML): field names are the keys, unknown keys are rejected.
//! Values are checked and converted to SI in `aeroelastic_case` (format: `bdf-examples/flight/README.md`).

use crate::app::aero_case_toml::RawGust;
use serde::Deserialize;
use std::path::PathBuf;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCase {
    pub(crate) title: Option<String>,
    pub(crate) rom: PathBuf,
    /// The lattice case file, or `"deck"` (also when absent): the lattice of the deck's CAERO1 panels.
    #[serde(default)]
    pub(crate) aero: Option<PathBuf>,
    #[serde(default)]
    pub(crate) symmetry_plane: Option<bool>,
    /// How the lattice rides the structure: `"rigid"` (default) or `"spline"` (the deck's splines).
    #[serde(default)]
    pub(crate) coupling: Option<RawCoupling>,
    #[serde(default)]
    pub(crate) stiffness_form: Option<RawForm>,
    pub(crate) flight: RawFlight,
    #[serde(default)]
    pub(crate) ride: Vec<RawRide>,
    #[serde(default)]
    pub(crate) motor: Vec<RawMotor>,
    #[serde(default)]
    pub(crate) damping: RawDamping,
    pub(crate) trim: Option<RawTrim>,
    pub(crate) time: Option<RawTime>,
    #[serde(default)]
    pub(crate) control: Vec<RawControl>,
    #[serde(default)]
    pub(crate) gust: Vec<RawGust>,
    #[serde(default)]
    pub(crate) tips: Vec<u32>,
    #[serde(default)]
    pub(crate) structure: Option<RawStructure>,
    #[serde(default)]
    pub(crate) deck: Vec<PathBuf>,
    #[serde(default)]
    pub(crate) spc_set: Option<u32>,
    #[serde(default)]
    pub(crate) monitor: Vec<RawMonitor>,
    /// With `aero = "deck"`: camber lines and polars of deck surfaces.
    #[serde(default)]
    pub(crate) deck_surface: Vec<RawDeckSurface>,
}

/// `[[deck_surface]]`: what CAERO1 cannot say about some deck surfaces (`caero<EID>`), files relative to the case.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDeckSurface {
    pub(crate) surfaces: Vec<String>,
    pub(crate) camber_file: Option<PathBuf>,
    pub(crate) polar_file: Option<PathBuf>,
    #[serde(default)]
    pub(crate) join: bool,
}

#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
pub(crate) enum RawCoupling {
    Rigid,
    Spline,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMonitor {
    pub(crate) name: String,
    pub(crate) grid: Option<u32>,
    #[serde(alias = "beam")]
    pub(crate) element: Option<u32>,
    pub(crate) position: Option<f64>,
    #[serde(default)]
    pub(crate) axes: Option<RawAxes>,
}

#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
pub(crate) enum RawAxes {
    Beam,
    Body,
    Basic,
}

#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
pub(crate) enum RawStructure {
    Rom,
    Full,
}

#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
pub(crate) enum RawForm {
    Energy,
    Tensors,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFlight {
    pub(crate) speed_m_s: f64,
    pub(crate) density_kg_m3: f64,
    #[serde(default = "default_mu")]
    pub(crate) viscosity_pa_s: f64,
    #[serde(default = "yes")]
    pub(crate) gravity: bool,
    #[serde(default)]
    pub(crate) clamped: bool,
    #[serde(default)]
    pub(crate) rigid: bool,
    #[serde(default)]
    pub(crate) alpha_deg: f64,
}
fn default_mu() -> f64 {
    1.81e-5
}
fn yes() -> bool {
    true
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRide {
    pub(crate) surfaces: Vec<String>,
    #[serde(default)]
    pub(crate) grids: Vec<u32>,
    #[serde(default)]
    pub(crate) grid_range: Option<[u32; 2]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMotor {
    pub(crate) name: String,
    pub(crate) grid: u32,
    pub(crate) point_m: Option<[f64; 3]>,
    #[serde(default = "forward")]
    pub(crate) direction: [f64; 3],
    #[serde(default = "one")]
    pub(crate) share: f64,
}
fn forward() -> [f64; 3] {
    [-1.0, 0.0, 0.0]
}
fn one() -> f64 {
    1.0
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDamping {
    pub(crate) ratio: Option<f64>,
    #[serde(default)]
    pub(crate) ratios: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTrim {
    pub(crate) elevator: Vec<String>,
    #[serde(default)]
    pub(crate) alpha_guess_deg: f64,
    #[serde(default)]
    pub(crate) elevator_guess_deg: f64,
    #[serde(default)]
    pub(crate) thrust_guess_n: f64,
    #[serde(default = "trim_tol")]
    pub(crate) tolerance: f64,
    #[serde(default = "trim_iter")]
    pub(crate) max_iterations: usize,
    #[serde(default)]
    pub(crate) sweep_speeds_m_s: Vec<f64>,
    pub(crate) allocation: Option<RawAllocation>,
}

/// `[trim.allocation]`: limits and effort units of the effectors (degrees for surfaces, newtons for motors).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawAllocation {
    pub(crate) surface_limits_deg: Option<[f64; 2]>,
    pub(crate) surface_scale_deg: Option<f64>,
    pub(crate) thrust_limits_n: Option<[f64; 2]>,
    pub(crate) thrust_scale_n: Option<f64>,
    #[serde(default)]
    pub(crate) effector: Vec<RawEffector>,
    pub(crate) max_iterations: Option<usize>,
    pub(crate) tolerance: Option<f64>,
}

/// `[[trim.allocation.effector]]`: one surface's or motor's own limits and effort unit.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawEffector {
    pub(crate) name: String,
    #[serde(default)]
    pub(crate) surfaces: Vec<String>,
    pub(crate) limits: Option<[f64; 2]>,
    pub(crate) scale: Option<f64>,
}
fn trim_tol() -> f64 {
    crate::aeroelastic::newton::NewtonOptions::default().tolerance
}
fn trim_iter() -> usize {
    20
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTime {
    pub(crate) duration_s: f64,
    pub(crate) dt_s: Option<f64>,
    #[serde(default = "wake_rows")]
    pub(crate) wake_rows: usize,
    #[serde(default)]
    pub(crate) shed_fraction: f64,
    #[serde(default = "sub_iter")]
    pub(crate) max_subiterations: usize,
    #[serde(default = "sub_tol")]
    pub(crate) tolerance: f64,
    #[serde(default)]
    pub(crate) initial_q: Vec<f64>,
    #[serde(default)]
    pub(crate) initial_qdot: Vec<f64>,
    #[serde(default = "every")]
    pub(crate) output_every: usize,
    #[serde(default)]
    pub(crate) vtk_every: usize,
    #[serde(default = "range")]
    pub(crate) range_factor: f64,
    #[serde(default)]
    pub(crate) accept_unconverged: bool,
}
fn wake_rows() -> usize {
    200
}
fn sub_iter() -> usize {
    20
}
fn sub_tol() -> f64 {
    1e-5
}
fn every() -> usize {
    1
}
fn range() -> f64 {
    3.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawControl {
    pub(crate) name: String,
    pub(crate) surfaces: Vec<String>,
    #[serde(default)]
    pub(crate) gains: Vec<f64>,
    pub(crate) schedule: RawSchedule,
    #[serde(default)]
    pub(crate) amplitude_deg: f64,
    #[serde(default)]
    pub(crate) frequency_hz: f64,
    #[serde(default)]
    pub(crate) start_s: f64,
    #[serde(default = "one")]
    pub(crate) periods: f64,
    #[serde(default)]
    pub(crate) duration_s: f64,
    #[serde(default)]
    pub(crate) t_s: Vec<f64>,
    #[serde(default)]
    pub(crate) deflection_deg: Vec<f64>,
}

#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
pub(crate) enum RawSchedule {
    Sinusoid,
    Ramp,
    Step,
    Table,
}
