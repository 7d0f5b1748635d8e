//! The serde mirror of the `flexrom aero` case file (TOML): field names are the keys, unknown keys are rejected.
//! Values are checked and converted to SI in `aero_case` (see `bdf-examples/aero/README.md` for the format).

use crate::aero::flow::SpanwiseShape;
use crate::aero::geometry::Spacing;
use crate::aero::solver::WakeModel;
use serde::Deserialize;
use std::path::PathBuf;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCase {
    pub(crate) title: Option<String>,
    pub(crate) flow: RawFlow,
    pub(crate) reference: RawReference,
    pub(crate) run: RawRun,
    pub(crate) motion: Option<RawMotion>,
    #[serde(default)]
    pub(crate) gust: Vec<RawGust>,
    pub(crate) surface: Vec<RawSurface>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFlow {
    pub(crate) speed_m_s: f64,
    pub(crate) density_kg_m3: f64,
    #[serde(default = "default_mu")]
    pub(crate) viscosity_pa_s: f64,
    #[serde(default)]
    pub(crate) alpha_deg: f64,
}
fn default_mu() -> f64 {
    1.81e-5
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawReference {
    pub(crate) area_m2: f64,
    pub(crate) chord_m: f64,
    pub(crate) span_m: f64,
    #[serde(default)]
    pub(crate) point_m: [f64; 3],
}

#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Mode {
    Steady,
    Unsteady,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRun {
    pub(crate) mode: Mode,
    pub(crate) dt_s: Option<f64>,
    pub(crate) steps: Option<usize>,
    #[serde(default = "default_wake")]
    pub(crate) wake: WakeModel,
    #[serde(default = "default_rows")]
    pub(crate) max_wake_rows: usize,
    #[serde(default = "default_shed")]
    pub(crate) shed_fraction: f64,
    #[serde(default = "default_core")]
    pub(crate) wake_core_radius_m: f64,
    pub(crate) wake_on_surface_core_radius_m: Option<f64>,
    #[serde(default = "default_theta")]
    pub(crate) far_field_theta: f64,
    pub(crate) steady_wake_length_m: Option<f64>,
    #[serde(default)]
    pub(crate) alpha_sweep_deg: Vec<f64>,
    #[serde(default)]
    pub(crate) vtk_steps: Vec<usize>,
}
fn default_wake() -> WakeModel {
    WakeModel::Prescribed
}
fn default_rows() -> usize {
    400
}
fn default_shed() -> f64 {
    0.0
}
fn default_core() -> f64 {
    1e-3
}
fn default_theta() -> f64 {
    0.25
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMotion {
    #[serde(default)]
    pub(crate) pitch_amplitude_deg: f64,
    #[serde(default)]
    pub(crate) pitch_phase_deg: f64,
    #[serde(default)]
    pub(crate) plunge_amplitude_m: f64,
    pub(crate) frequency_hz: f64,
    #[serde(default)]
    pub(crate) axis_point_m: [f64; 3],
}

#[derive(Debug, Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
pub(crate) enum RawProfile {
    SharpEdged,
    OneMinusCosine,
    Darpa,
    Tabulated,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGust {
    pub(crate) profile: RawProfile,
    pub(crate) amplitude_m_s: f64,
    #[serde(default)]
    pub(crate) length_m: f64,
    #[serde(default)]
    pub(crate) front_x_m: f64,
    #[serde(default = "default_dir")]
    pub(crate) direction: [f64; 3],
    pub(crate) spanwise: Option<SpanwiseShape>,
    #[serde(default = "default_semi")]
    pub(crate) semi_span_m: f64,
    #[serde(default = "default_sign")]
    pub(crate) sign: f64,
    /// `profile = "tabulated"`: the (xi [m], factor) points.
    #[serde(default)]
    pub(crate) points: Vec<[f64; 2]>,
}
fn default_dir() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}
fn default_semi() -> f64 {
    1.0
}
fn default_sign() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(crate) enum Counts {
    One(usize),
    Many(Vec<usize>),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSurface {
    pub(crate) name: String,
    pub(crate) leading_edge_m: Vec<[f64; 3]>,
    pub(crate) trailing_edge_m: Vec<[f64; 3]>,
    pub(crate) panels_span: Counts,
    pub(crate) panels_chord: usize,
    #[serde(default = "default_uniform")]
    pub(crate) spacing_span: Spacing,
    #[serde(default = "default_uniform")]
    pub(crate) spacing_chord: Spacing,
    pub(crate) camber_file: Option<PathBuf>,
    pub(crate) polar_file: Option<PathBuf>,
    pub(crate) hinge: Option<RawHinge>,
}
fn default_uniform() -> Spacing {
    Spacing::Uniform
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawHinge {
    pub(crate) axis_a_m: [f64; 3],
    pub(crate) axis_b_m: [f64; 3],
    #[serde(default)]
    pub(crate) deflection_deg: f64,
    #[serde(default)]
    pub(crate) history_t_s: Vec<f64>,
    #[serde(default)]
    pub(crate) history_deflection_deg: Vec<f64>,
    /// A trailing-edge flap: the aft fraction of the chord that turns (the hinge row must be a chordwise panel
    /// edge and the axis must lie on it); absent: the whole surface turns.
    pub(crate) flap_chord_fraction: Option<f64>,
}
