//! The aeroelastic case file (TOML) of `flexrom trim` and `flexrom fly`: which ROM, which vortex-lattice
//! surfaces (an `aero` case file), which surfaces ride on which grids, motors, damping, the flight condition, the
//! trim variables, the time run, control inputs and gusts. Format and examples: `bdf-examples/flight/README.md`.
//! With `aero = "deck"` (or no `aero` key) the surfaces, their riding and the symmetry plane come from the
//! CAERO1 panels of the case's deck (`app::aero_case_deck`); `coupling = "spline"` then carries each panel's
//! corners through the deck's spline maps (SPLINE1/SPLINE4/SPLINE2) instead of rigid bars (the default,
//! `coupling = "rigid"`).
//!
//! Parsing is strict (unknown keys are errors naming the key and line); values are checked with errors naming the
//! file and the dotted key. Degrees only in `_deg` keys; relative paths are relative to the case file.
// `!(x > 0.0)` is meant: NaN must fail these checks too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::aero::flow::Gust;
use crate::aero::viscous::ViscousAir;
use crate::aero::{AeroError, WakeModel};
use crate::aeroelastic::controls::ControlInput;
use crate::aeroelastic::{
    AeroSurfaces, AeroelasticError, Aircraft, CarriedSurface, Carrier, Motor, Motors, SurfaceSpline,
};
use crate::app::aero_case::AeroCase;
use crate::app::aeroelastic_case_checks::Checks;
use crate::app::aeroelastic_case_toml::{RawCase, RawCoupling, RawForm, RawStructure};
use crate::app::rom_file::{RomFileError, read_rom};
use crate::flight::FreeFlexibleBody;
use crate::math::Vec3;
use crate::rom::model::{ReducedModel, StiffnessForm};
use std::path::{Path, PathBuf};

/// The length [m] of a chordwise panel of the first surface of `aero` (its mean chord over its panels): U dt of
/// the default time step.
pub fn chordwise_panel_m(aero: &crate::app::aero_case::AeroCase) -> f64 {
    let s = &aero.geometry.surfaces[0];
    let c: f64 = s
        .leading_edge
        .iter()
        .zip(&s.trailing_edge)
        .map(|(a, b)| (b - a).norm())
        .sum::<f64>()
        / s.leading_edge.len() as f64;
    c / s.panels_chord as f64
}

/// Why a case could not be read or built.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// A file could not be read.
    #[error("cannot read {path}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Malformed TOML, an unknown or mistyped key.
    #[error("{path}: {message}")]
    Toml {
        /// The case file.
        path: PathBuf,
        /// The parser's message (names the key and line).
        message: String,
    },
    /// A value out of range or inconsistent.
    #[error("{path}: key `{key}`: {message}")]
    Config {
        /// The case file.
        path: PathBuf,
        /// Dotted key.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// The ROM file is unreadable or inconsistent (the error names it).
    #[error(transparent)]
    Rom(#[from] RomFileError),
    /// The aero case named by the case failed.
    #[error("{path}: in its aero case")]
    Aero {
        /// The aeroelastic case file.
        path: PathBuf,
        /// The aero error (names its own file and key).
        source: AeroError,
    },
    /// The deck of the full-order structure could not be read or modelled.
    #[error("{path}: the full-order structure: {message}")]
    Deck {
        /// The case file.
        path: PathBuf,
        /// What failed (names the deck file and card).
        message: String,
    },
    /// The deck's aerodynamic lattice (its CAERO/AERO cards and splines) could not be read or built.
    #[error("{path}: the deck's aerodynamic lattice: {message}")]
    DeckLattice {
        /// The case file.
        path: PathBuf,
        /// What failed (names the deck file and card).
        message: String,
    },
    /// The model could not be built.
    #[error("{path}")]
    Model {
        /// The case file.
        path: PathBuf,
        /// Why.
        source: AeroelasticError,
    },
}

/// The trim part of a case.
#[derive(Debug, Clone)]
pub struct TrimCase {
    /// Elevator surfaces (indices).
    pub elevator: Vec<usize>,
    /// Guesses: alpha [rad], elevator [rad], thrust [N].
    pub guess: [f64; 3],
    /// Newton tolerance (largest scaled residual).
    pub tolerance: f64,
    /// Newton iterations allowed.
    pub max_iterations: usize,
    /// Speeds [m/s] of a trim sweep (none: the case speed only).
    pub sweep_speeds_m_s: Vec<f64>,
    /// `[trim.allocation]`: every elevator surface and motor its own effector, allocated by minimum effort within
    /// their limits (none: the surfaces turn together, the motors share one thrust).
    pub allocation: Option<crate::app::trim_allocation::AllocationCase>,
}

/// The time-run part of a case.
#[derive(Debug, Clone)]
pub struct TimeCase {
    /// Duration [s].
    pub duration_s: f64,
    /// Time step [s] (default: the mean chordwise panel length of the first surface / U).
    pub dt_s: f64,
    /// Sub-iterations allowed per step.
    pub max_subiterations: usize,
    /// Relative tolerance of the loads per step.
    pub tolerance: f64,
    /// Initial perturbation of q and qdot.
    pub initial_q: Vec<f64>,
    /// Initial perturbation of qdot [1/s].
    pub initial_qdot: Vec<f64>,
    /// Write a history row every this many steps.
    pub output_every: usize,
    /// Write a VTK snapshot every this many steps (0: none).
    pub vtk_every: usize,
    /// Stop when a modal coordinate passes this multiple of the ROM's fitted range.
    pub range_factor: f64,
    /// True when `dt_s` was given (else it follows the speed).
    pub dt_given: bool,
    /// Take steps whose sub-iterations do not converge (counted) instead of stopping.
    pub accept_unconverged: bool,
}

impl TimeCase {
    /// The modal disturbance's key (`time.initial_q` or `time.initial_qdot`) that has more values than the
    /// `modes` of the ROM it is given in, with what is wrong; `None` when both fit (missing values are zero).
    pub fn excess_disturbance(&self, modes: usize) -> Option<(&'static str, String)> {
        [
            ("time.initial_q", &self.initial_q),
            ("time.initial_qdot", &self.initial_qdot),
        ]
        .into_iter()
        .find(|(_, v)| v.len() > modes)
        .map(|(key, v)| {
            (
                key,
                format!("{} values for the ROM's {modes} modes", v.len()),
            )
        })
    }

    /// Whether the case disturbs the steady start (a nonzero value in `initial_q` or `initial_qdot`).
    pub fn is_disturbed(&self) -> bool {
        self.initial_q
            .iter()
            .chain(&self.initial_qdot)
            .any(|v| *v != 0.0)
    }
}

/// Surfaces riding on grids: (surface names, grid ids).
pub type Ride = (Vec<String>, Vec<u32>);
/// A motor as the case file gives it: (name, grid id, thrust point [m] or the grid's, thrust direction, share).
pub type MotorSpec = (String, u32, Option<Vec3>, Vec3, f64);

/// How the carried surfaces ride the structure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CouplingKind {
    /// Every corner on the nearest riding grid through a rigid bar (`flight::coupling`).
    Rigid,
    /// The deck's spline maps of the CAERO1 panels (`aero_case_deck::deck_splines`); surfaces without a spline
    /// keep their rigid bars.
    Spline,
}

/// Which structure the steady solves use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StructureKind {
    /// The reduced-order model (`rom` key).
    Rom,
    /// The deck's corotational finite-element structure (`deck` key, else the ROM's provenance).
    Full,
}

/// A validated aeroelastic case.
#[derive(Debug, Clone)]
pub struct AeroelasticCase {
    /// The case file.
    pub path: PathBuf,
    /// Title.
    pub title: String,
    /// The ROM file.
    pub rom_path: PathBuf,
    /// The aero case (surfaces, polars, reference geometry).
    pub aero: AeroCase,
    /// Mirror image in y = 0.
    pub symmetry_plane: bool,
    /// Stiffness form of the elastic forces.
    pub form: StiffnessForm,
    /// Flight speed U [m/s].
    pub speed_m_s: f64,
    /// Air.
    pub air: ViscousAir,
    /// Gravity on.
    pub gravity: bool,
    /// Clamped wing (wind tunnel) instead of free flight.
    pub clamped: bool,
    /// Fly the aircraft rigid in its trim shape (the modal coordinates held; the trim still deforms it).
    pub rigid: bool,
    /// Tunnel angle of attack [rad] (clamped).
    pub alpha_rad: f64,
    /// Return an equilibrium past static divergence, labelled unstable, instead of the divergence error
    /// (`flexrom trim --allow-unstable`; never from the case file).
    pub allow_unstable: bool,
    /// (surface names, grid ids) of the riding surfaces.
    pub rides: Vec<Ride>,
    /// How the riding surfaces are carried (`coupling`, default rigid bars).
    pub coupling: CouplingKind,
    /// With [`CouplingKind::Spline`]: the deck's spline maps of its panels (empty otherwise).
    pub splines: Vec<crate::app::aero_case_deck::DeckSpline>,
    /// Motors: (name, grid id, point, direction, share).
    pub motors: Vec<MotorSpec>,
    /// Damping: one ratio for all modes, or one per mode.
    pub damping: (f64, Vec<f64>),
    /// Trim.
    pub trim: Option<TrimCase>,
    /// Time run.
    pub time: Option<TimeCase>,
    /// Control inputs.
    pub controls: Vec<ControlInput>,
    /// Gusts.
    pub gusts: Vec<Gust>,
    /// Tip grid ids for reports (empty: the riding grids at the smallest and largest y).
    pub tips: Vec<u32>,
    /// Wake rows kept in time runs.
    pub wake_rows: usize,
    /// The structure of the steady solves (`structure = "rom" | "full"`, default the ROM).
    pub structure: StructureKind,
    /// The decks of the full-order structure (`deck`, relative to the case; empty: the ROM's provenance).
    pub decks: Vec<PathBuf>,
    /// The SPC set clamping the full-order structure (`spc_set`; default: the ROM's provenance).
    pub spc_set: Option<u32>,
    /// Fraction of its first step's travel by which the newest wake row moves (see
    /// `aero::SolverSettings::shed_fraction`), in time runs.
    pub shed_fraction: f64,
    /// The monitor stations (`[[monitor]]`; empty: the default root and mid-span stations of every branch,
    /// `app::monitor_loads`).
    pub monitors: Vec<crate::loads::MonitorSpec>,
    /// The deck's MONPNT1 monitor points on its lattice (`aero = "deck"`; empty otherwise): their integrated
    /// aerodynamic loads go into every static, trim and flight result (`app::deck_monitors`).
    pub deck_monitors: Vec<crate::app::deck_monitors::DeckMonitor>,
}

impl AeroelasticCase {
    /// Read and validate a case file; `rom` overrides its `rom` key.
    pub fn from_file(path: &Path, rom: Option<&Path>) -> Result<Self, CaseError> {
        let text = std::fs::read_to_string(path).map_err(|source| CaseError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_text(path, &text, rom)
    }

    /// Read and validate the case text `text` as if it were the file `path` (relative paths are relative to its
    /// folder; messages name it); `rom` overrides its `rom` key.
    pub fn from_text(path: &Path, text: &str, rom: Option<&Path>) -> Result<Self, CaseError> {
        let raw: RawCase = toml::from_str(text).map_err(|e| CaseError::Toml {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let rom_path = match rom {
            Some(p) => p.to_path_buf(),
            None => dir.join(&raw.rom),
        };
        let decks: Vec<PathBuf> = raw.deck.iter().map(|d| dir.join(d)).collect();
        // `aero = "deck"` (or no `aero`): the lattice, its riding and symmetry from the deck's CAERO1 panels.
        let coupling = match raw.coupling {
            Some(RawCoupling::Spline) => CouplingKind::Spline,
            _ => CouplingKind::Rigid,
        };
        let spline = coupling == CouplingKind::Spline;
        let airfoils: Vec<crate::app::aero_case_deck::DeckAirfoil> = raw
            .deck_surface
            .iter()
            .map(|d| crate::app::aero_case_deck::DeckAirfoil {
                surfaces: d.surfaces.clone(),
                camber_file: d.camber_file.clone(),
                polar_file: d.polar_file.clone(),
                join: d.join,
            })
            .collect();
        let (aero, deck_rides, deck_symmetry, splines, deck_monitors) = match &raw.aero {
            Some(a) if a.as_os_str() != "deck" => {
                if !airfoils.is_empty() {
                    return Err(CaseError::Config {
                        path: path.to_path_buf(),
                        key: "deck_surface".into(),
                        message: format!(
                            "adds camber lines and polars to the surfaces of a deck's lattice: it needs aero = \
                             \"deck\"; the aero case {} gives them in its [[surface]] tables",
                            a.display()
                        ),
                    });
                }
                if spline {
                    return Err(CaseError::Config {
                        path: path.to_path_buf(),
                        key: "coupling".into(),
                        message: format!(
                            "\"spline\" uses the deck's splines: it needs aero = \"deck\" (the lattice of the \
                             deck's CAERO1 panels), not the aero case {}",
                            a.display()
                        ),
                    });
                }
                (
                    AeroCase::from_file(&dir.join(a)).map_err(|source| CaseError::Aero {
                        path: path.to_path_buf(),
                        source,
                    })?,
                    Vec::new(),
                    false,
                    Vec::new(),
                    Vec::new(),
                )
            }
            _ => crate::app::aero_case_deck::case_lattice(
                path,
                &decks,
                &rom_path,
                &raw.flight,
                &airfoils,
                spline,
            )?,
        };
        let check = Checks { path, aero: &aero };
        let f = &raw.flight;
        let speed = check.positive("flight.speed_m_s", f.speed_m_s)?;
        let air = ViscousAir {
            density_kg_m3: check.positive("flight.density_kg_m3", f.density_kg_m3)?,
            viscosity_pa_s: check.positive("flight.viscosity_pa_s", f.viscosity_pa_s)?,
        };
        let mut rides = check.rides(&raw.ride)?;
        if rides.is_empty() {
            rides = deck_rides;
        }
        let motors = check.motors(&raw.motor)?;
        let damping = check.damping(&raw.damping)?;
        let trim = raw
            .trim
            .as_ref()
            .map(|t| check.trim(t, &raw.motor))
            .transpose()?;
        let time = raw
            .time
            .as_ref()
            .map(|t| check.time(t, speed))
            .transpose()?;
        let wake_rows = raw.time.as_ref().map_or(200, |t| t.wake_rows);
        if wake_rows < 2 {
            return Err(check.cfg("time.wake_rows", "at least 2".into()));
        }
        let shed_fraction = raw.time.as_ref().map_or(0.0, |t| t.shed_fraction);
        if !(0.0..=1.0).contains(&shed_fraction) {
            return Err(check.cfg("time.shed_fraction", "must be in [0, 1]".into()));
        }
        let controls = check.controls(&raw.control)?;
        let gusts = check.gusts(&raw.gust)?;
        let monitors = check.monitors(&raw.monitor)?;
        Ok(Self {
            path: path.to_path_buf(),
            title: raw.title.clone().unwrap_or_else(|| {
                path.file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default()
            }),
            rom_path,
            symmetry_plane: raw.symmetry_plane.unwrap_or(deck_symmetry),
            form: match raw.stiffness_form {
                Some(RawForm::Tensors) => StiffnessForm::Tensors,
                _ => StiffnessForm::Energy,
            },
            speed_m_s: speed,
            air,
            gravity: f.gravity,
            clamped: f.clamped,
            rigid: f.rigid,
            alpha_rad: f.alpha_deg.to_radians(),
            allow_unstable: false,
            rides,
            coupling,
            splines,
            deck_monitors,
            motors,
            damping,
            trim,
            time,
            controls,
            gusts,
            tips: raw.tips.clone(),
            structure: match raw.structure {
                Some(RawStructure::Full) => StructureKind::Full,
                _ => StructureKind::Rom,
            },
            decks,
            spc_set: raw.spc_set,
            wake_rows,
            shed_fraction,
            monitors,
            aero,
        })
    }

    /// Read the case's ROM file (checked for consistency).
    pub fn read_rom(&self) -> Result<ReducedModel, CaseError> {
        Ok(read_rom(&self.rom_path)?)
    }

    /// The aero case's surfaces with where they ride: the grids of each `[[ride]]` by id, as indices from
    /// `index_of` into the structure that carries them (the ROM's grids or the deck's, named `holder` in the
    /// error when none of a ride's grids is there); surfaces in no ride ride on the body. With spline coupling a
    /// surface with a deck spline rides on its spline's grids through the map (every one of them must be in the
    /// `holder`).
    pub fn carried_surfaces(
        &self,
        index_of: impl Fn(u32) -> Option<usize>,
        holder: &str,
    ) -> Result<Vec<CarriedSurface>, AeroelasticError> {
        let specs = &self.aero.geometry.surfaces;
        let mut carriers = vec![Carrier::Body; specs.len()];
        for (names, ids) in &self.rides {
            let grids: Vec<usize> = ids.iter().filter_map(|&id| index_of(id)).collect();
            if grids.is_empty() {
                return Err(AeroelasticError::Input(format!(
                    "none of the grids {ids:?} for {names:?} is in the {holder}"
                )));
            }
            for n in names {
                if let Some(k) = specs.iter().position(|x| &x.name == n) {
                    carriers[k] = Carrier::Grids(grids.clone());
                }
            }
        }
        let mut maps: Vec<Option<SurfaceSpline>> = vec![None; specs.len()];
        for sp in &self.splines {
            let Some(k) = specs.iter().position(|x| x.name == sp.surface) else {
                continue;
            };
            let grids = sp
                .grid_ids
                .iter()
                .map(|&id| {
                    index_of(id).ok_or_else(|| {
                        AeroelasticError::Input(format!(
                            "surface {}: grid {id} of {} is not in the {holder}",
                            sp.surface,
                            sp.card_of(id)
                        ))
                    })
                })
                .collect::<Result<Vec<usize>, _>>()?;
            carriers[k] = Carrier::Grids(grids.clone());
            maps[k] = Some(SurfaceSpline {
                grids,
                g: sp.g.clone(),
            });
        }
        Ok(specs
            .iter()
            .zip(carriers)
            .zip(maps)
            .map(|((spec, carrier), spline)| CarriedSurface {
                spec: spec.clone(),
                carrier,
                spline,
            })
            .collect())
    }

    /// Build the aeroelastic model on `rom`.
    pub fn aircraft<'r>(&self, rom: &'r ReducedModel) -> Result<Aircraft<'r>, CaseError> {
        let err = |source| CaseError::Model {
            path: self.path.clone(),
            source,
        };
        let grid_index = |id: u32| {
            rom.grids.iter().position(|g| g.id == id).ok_or_else(|| {
                err(AeroelasticError::Input(format!(
                    "grid {id} is not in the ROM {}",
                    self.rom_path.display()
                )))
            })
        };
        let surfaces = self
            .carried_surfaces(|id| rom.grids.iter().position(|g| g.id == id), "ROM")
            .map_err(err)?;
        let surfaces = AeroSurfaces::new(rom, surfaces, self.symmetry_plane).map_err(err)?;
        let motors = self
            .motors
            .iter()
            .map(|(name, id, point, dir, _)| {
                let g = grid_index(*id)?;
                Ok(Motor {
                    name: name.clone(),
                    grid: g,
                    point_m: point.unwrap_or_else(|| Vec3::from(rom.grids[g].x)),
                    direction: *dir,
                })
            })
            .collect::<Result<Vec<_>, CaseError>>()?;
        let motors = Motors::new(rom, motors).map_err(err)?;
        let m = rom.m();
        let damping_ratio = if self.damping.1.is_empty() {
            vec![self.damping.0; m]
        } else if self.damping.1.len() == m {
            self.damping.1.clone()
        } else {
            return Err(CaseError::Config {
                path: self.path.clone(),
                key: "damping.ratios".into(),
                message: format!("{} ratios for the ROM's {m} modes", self.damping.1.len()),
            });
        };
        let mut body = FreeFlexibleBody::new(rom);
        body.form = self.form;
        body.clamped = self.clamped;
        body.rigid = self.rigid;
        if !self.gravity {
            body.gravity_g = Vec3::zeros();
        }
        let lattice = self.lattice_settings();
        let ac = Aircraft {
            rom,
            body,
            surfaces,
            polars: self.aero.geometry.polars.clone(),
            motors,
            damping_ratio,
            air: self.air,
            lattice,
        };
        ac.check().map_err(err)?;
        Ok(ac)
    }

    /// The vortex-lattice settings of the case (prescribed wake of `wake_rows` rows, the aero case's numerics, the
    /// case's density).
    pub fn lattice_settings(&self) -> crate::aero::SolverSettings {
        crate::aero::SolverSettings {
            density_kg_m3: self.air.density_kg_m3,
            wake: WakeModel::Prescribed,
            max_wake_rows: self.wake_rows,
            far_field_theta: self.aero.numerics.far_field_theta,
            wake_on_surface_core_radius_m: self.aero.numerics.wake_on_surface_core_radius_m,
            solve_tolerance: 1e-13,
            shed_fraction: self.shed_fraction,
            ..Default::default()
        }
    }

    /// Fly at `speed` [m/s] instead (a default time step follows: U dt stays the panel length).
    pub fn set_speed(&mut self, speed: f64) {
        if let Some(t) = &mut self.time
            && !t.dt_given
        {
            t.dt_s *= self.speed_m_s / speed;
        }
        self.speed_m_s = speed;
    }

    /// The uniform wind [m/s] in `g`: the tunnel stream U (cos alpha, 0, sin alpha) of a clamped wing, zero in
    /// free flight.
    pub fn wind_g(&self) -> Vec3 {
        if self.clamped {
            Vec3::new(self.alpha_rad.cos(), 0.0, self.alpha_rad.sin()) * self.speed_m_s
        } else {
            Vec3::zeros()
        }
    }

    /// Thrust shares per motor.
    pub fn thrust_shares(&self) -> Vec<f64> {
        self.motors.iter().map(|m| m.4).collect()
    }
}
