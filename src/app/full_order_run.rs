//! Drivers of the full-order steady aeroelastic runs of a case (`flexrom trim CASE --structure full`): the
//! case's lattice, polars and air on the deck's corotational structure (`aeroelastic::full_order`), the
//! continuation of the clamped wing in the dynamic pressure, and the comparison of the ROM with the full order.
//! Tips, lift and root bending as in `app::aeroelastic_run` (the tips by [`tip_grids_in`]).

use crate::aeroelastic::continuation::{ContinuationOptions, Path, PathSummary, follow};
use crate::aeroelastic::full_order::{
    FullClamped, FullClampedSetup, FullOrderAircraft, FullSolution, FullTrimSetup,
    FullTrimSolution, ModalBasis, RidingLattice, full_trim,
};
use crate::aeroelastic::steady::{ClampedSolution, TrimSolution};
use crate::aeroelastic::{AeroelasticError, Aircraft, Motor};
use crate::app::aeroelastic_case::{AeroelasticCase, CaseError};
use crate::app::aeroelastic_run::{
    StaticReport, TipReport, TrimReport, coefficients, points_vtk, static_report, steady_dt,
    tip_grids_in,
};
use crate::fe::structure::{Structure, StructureOptions};
use crate::math::Vec3;
use crate::math::rotation::rotvec_from_quat;
use crate::model::{Model, NodeIndex};
use crate::progress::Progress;
use crate::rom::model::ReducedModel;
use crate::statics::State;
use std::fmt::Write as _;
use std::path::{Path as FsPath, PathBuf};

/// The full-order aircraft of `case` on the structure `s` (its SPC set clamps it) with the `modes` lowest
/// clamped modes as the basis of the aerodynamic stiffness. Surfaces ride on the case's grids (by id, looked up
/// in the deck).
pub fn full_order_aircraft<'s, 'm>(
    case: &AeroelasticCase,
    s: &'s Structure<'m>,
    modes: usize,
) -> Result<FullOrderAircraft<'s, 'm>, CaseError> {
    let err = |source| CaseError::Model {
        path: case.path.clone(),
        source,
    };
    let surfaces = case
        .carried_surfaces(|id| s.model.grids.iter().position(|g| g.id.0 == id), "deck")
        .map_err(err)?;
    let lattice = RidingLattice::new(s, surfaces, case.symmetry_plane).map_err(err)?;
    let basis = ModalBasis::lowest(s, modes).map_err(err)?;
    let settings = case.lattice_settings();
    let ac = FullOrderAircraft {
        structure: s,
        lattice,
        polars: case.aero.geometry.polars.clone(),
        air: case.air,
        settings,
        gravity_b: if case.gravity {
            Vec3::new(0.0, 0.0, -crate::flight::motion::STANDARD_GRAVITY)
        } else {
            Vec3::zeros()
        },
        basis,
    };
    ac.check().map_err(err)?;
    Ok(ac)
}

/// The names of the surfaces the lattice of `ac` carries, in its order.
fn surface_names<'a>(ac: &'a FullOrderAircraft<'_, '_>) -> Vec<&'a str> {
    ac.lattice
        .surfaces()
        .iter()
        .map(|c| c.spec.name.as_str())
        .collect()
}

/// The case's tip grids as indices into the deck's grids (see [`tip_grids_in`]).
pub fn full_tip_grids(case: &AeroelasticCase, s: &Structure) -> Vec<usize> {
    let grids: Vec<(u32, f64)> = s.model.grids.iter().map(|g| (g.id.0, g.x.y)).collect();
    tip_grids_in(case, &grids)
}

/// The decks of the full-order structure: the case's `deck` key, else the ROM's provenance (relative to the ROM
/// file).
pub fn deck_paths(
    case: &AeroelasticCase,
    rom: Option<&ReducedModel>,
) -> Result<Vec<PathBuf>, CaseError> {
    decks_of(&case.path, &case.decks, &case.rom_path, rom)
}

/// [`deck_paths`] of a case file `case_path` with the `deck` key's paths `decks` (resolved) and the ROM at
/// `rom_path` (for a case still being read).
pub fn decks_of(
    case_path: &FsPath,
    decks: &[PathBuf],
    rom_path: &FsPath,
    rom: Option<&ReducedModel>,
) -> Result<Vec<PathBuf>, CaseError> {
    if !decks.is_empty() {
        return Ok(decks.to_vec());
    }
    let dir = rom_path.parent().unwrap_or(FsPath::new("."));
    match rom {
        Some(r) if !r.provenance.decks.is_empty() => Ok(r
            .provenance
            .decks
            .iter()
            .map(|d| {
                let p = PathBuf::from(d);
                if p.is_absolute() || p.is_file() {
                    p
                } else {
                    dir.join(p)
                }
            })
            .collect()),
        _ => Err(CaseError::Config {
            path: case_path.to_path_buf(),
            key: "deck".into(),
            message: "the full-order structure needs its decks: give `deck` (no ROM provenance to take them from)"
                .into(),
        }),
    }
}

/// The SPC set of the full-order structure: the case's `spc_set`, else the ROM's provenance.
pub fn spc_of(case: &AeroelasticCase, rom: Option<&ReducedModel>) -> Result<u32, CaseError> {
    case.spc_set
        .or_else(|| rom.and_then(|r| r.provenance.spc_set))
        .ok_or_else(|| CaseError::Config {
            path: case.path.clone(),
            key: "spc_set".into(),
            message: "the full-order structure needs the SPC set that clamps it (none in the ROM's provenance)".into(),
        })
}

/// The model of the decks `paths` (errors name the case, the deck and the card).
pub fn load_model(case: &AeroelasticCase, paths: &[PathBuf]) -> Result<Model, CaseError> {
    let err = |message: String| CaseError::Deck {
        path: case.path.clone(),
        message,
    };
    let deck = crate::bdf::parse_files(paths).map_err(|e| err(e.to_string()))?;
    Model::from_deck(&deck).map_err(|e| err(e.to_string()))
}

/// The structure of `model` clamped by SPC set `spc`.
pub fn clamped_structure<'m>(
    case: &AeroelasticCase,
    model: &'m Model,
    spc: u32,
) -> Result<Structure<'m>, CaseError> {
    Structure::new(
        model,
        StructureOptions {
            spc_set: Some(spc),
            ..Default::default()
        },
    )
    .map_err(|e| CaseError::Deck {
        path: case.path.clone(),
        message: format!("SPC set {spc}: {e}"),
    })
}

/// The full-order clamped setup of `case` at its speed: tolerance 1e-8 of the load norm (two decades above the
/// rounding of the lattice loads on deformed geometry seen on the Patil wing), 30 iterations.
pub fn clamped_setup(case: &AeroelasticCase, s: &Structure) -> FullClampedSetup {
    FullClampedSetup {
        speed_m_s: case.speed_m_s,
        alpha_rad: case.alpha_rad,
        deflection: vec![],
        dt_s: steady_dt(case, case.speed_m_s),
        tolerance: 1e-8,
        max_iterations: 30,
        tips: full_tip_grids(case, s),
    }
}

/// The tips of a full-order state as the ROM's reports give them.
pub fn full_tips(case: &AeroelasticCase, s: &Structure, state: &State) -> Vec<TipReport> {
    let sol = state.solution(s);
    let half_span = 0.5 * case.aero.reference.span_m;
    full_tip_grids(case, s)
        .into_iter()
        .map(|g| {
            let u = sol.translations[g];
            let x = s.model.grids[g].x;
            TipReport {
                grid: s.model.grids[g].id.0,
                side: if x.y < 0.0 { "left" } else { "right" }.into(),
                displacement_m: u.into(),
                deflection_m: u.z,
                deflection_percent_half_span: 100.0 * u.z / half_span,
                twist_deg: rotvec_from_quat(&sol.rotations[g]).y.to_degrees(),
            }
        })
        .collect()
}

/// The static report (the ROM's fields) of a full-order clamped solution; `q` holds the modal coordinates
/// Phi^T M u of the deflection in the Newton's basis.
pub fn full_static_report(
    case: &AeroelasticCase,
    ac: &FullOrderAircraft,
    sol: &FullSolution,
) -> StaticReport {
    let s = ac.structure;
    let x = sol.state.solution(s).free_dof_vector(s);
    let ms = &ac.basis.mass_shapes;
    let q = (0..ac.basis.len())
        .map(|j| (0..x.len()).map(|i| ms[(i, j)] * x[i]).sum())
        .collect();
    let a = case.alpha_rad;
    let air_b = Vec3::new(a.cos(), 0.0, a.sin()) * case.speed_m_s;
    StaticReport {
        title: case.title.clone(),
        speed_m_s: case.speed_m_s,
        alpha_deg: a.to_degrees(),
        tips: full_tips(case, s, &sol.state),
        coefficients: coefficients(
            case,
            air_b,
            sol.point.force_inviscid_b,
            sol.point.force_viscous_b,
        ),
        root_force_n: sol.root_force_b.into(),
        root_moment_nm: sol.root_moment_b.into(),
        q,
        iterations: sol.newton.iterations,
        path: Vec::new(),
        cutbacks: 0,
        unstable: None,
        stall: crate::aeroelastic::stall::check(&surface_names(ac), &ac.polars, &sol.point.drag),
        monitor_loads: crate::app::monitor_loads::full_rows(case, s, &sol.state),
        monitor_loads_element: Vec::new(),
        monitor_points: crate::app::deck_monitors::monitor_point_loads(
            &case.deck_monitors,
            &sol.point.panel,
        ),
        wall_time_s: sol.seconds,
    }
}

/// The full-order clamped wing of `case` followed in the dynamic pressure to the case's speed, and the
/// solution there.
pub fn full_clamped_path(
    ac: &FullOrderAircraft,
    setup: FullClampedSetup,
    progress: &dyn Progress,
) -> Result<(Path<State>, FullSolution), AeroelasticError> {
    let mut p = FullClamped::new(ac, setup)?;
    let path = follow(&mut p, ContinuationOptions::clamped(), progress)?;
    let sol = p.solve_at(1.0, &path.last.state, &crate::progress::Silent)?;
    Ok((path, sol))
}

/// What the path reports of a ROM clamped solution (the same quantities as the full order's).
pub fn rom_summary(
    case: &AeroelasticCase,
    ac: &Aircraft<'_>,
    sol: &ClampedSolution,
) -> PathSummary {
    let rep = static_report(case, ac, sol);
    let a = case.alpha_rad;
    let d = Vec3::new(a.cos(), 0.0, a.sin());
    let lift_dir = d.cross(&Vec3::y()).normalize();
    PathSummary {
        tip_deflection_m: rep.tips.iter().map(|t| t.deflection_m).collect(),
        tip_twist_deg: rep.tips.iter().map(|t| t.twist_deg).collect(),
        lift_n: (sol.point.loads.force_inviscid_b + sol.point.loads.force_viscous_b).dot(&lift_dir),
        root_bending_n_m: sol.root_moment_b.dot(&d),
    }
}

/// One speed of a ROM-against-full comparison.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CompareRow {
    /// Stream speed [m/s].
    pub speed_m_s: f64,
    /// The ROM's quantities (`None`: its Newton failed, with the reason in `rom_error`).
    pub rom: Option<PathSummary>,
    /// Why the ROM failed.
    pub rom_error: Option<String>,
    /// The full order's.
    pub full: PathSummary,
    /// ROM minus full: tip deflection [% of the full order's], per tip.
    pub tip_deflection_difference_percent: Vec<f64>,
    /// ROM minus full: tip twist [deg], per tip.
    pub tip_twist_difference_deg: Vec<f64>,
    /// ROM minus full: lift [% of the full order's].
    pub lift_difference_percent: f64,
    /// ROM minus full: root bending moment [% of the full order's].
    pub root_bending_difference_percent: f64,
    /// A trim's unknowns, the ROM's: alpha [deg], elevator [deg], total thrust [N] (`None`: not a trim, or the
    /// ROM failed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rom_trim: Option<[f64; 3]>,
    /// A trim's unknowns, the full order's: alpha [deg], elevator [deg], total thrust [N] (`None`: not a trim).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub full_trim: Option<[f64; 3]>,
    /// ROM minus full of a trim: alpha [deg], elevator [deg], total thrust [% of the full order's].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trim_difference: Option<[f64; 3]>,
}

impl CompareRow {
    /// The row with a trim's unknowns (alpha [deg], elevator [deg], total thrust [N]) of the ROM (`None`: it
    /// failed) and of the full order, and their differences.
    pub fn with_trim(mut self, rom: Option<[f64; 3]>, full: [f64; 3]) -> Self {
        self.trim_difference = Some(rom.map_or([f64::NAN; 3], |r| {
            [
                r[0] - full[0],
                r[1] - full[1],
                100.0 * (r[2] - full[2]) / full[2].abs().max(1e-300),
            ]
        }));
        self.rom_trim = rom;
        self.full_trim = Some(full);
        self
    }
}

/// The comparison row of the ROM's `rom` and the full order's `full` at `speed`.
pub fn compare_row(speed: f64, rom: Result<PathSummary, String>, full: PathSummary) -> CompareRow {
    let pct = |a: f64, b: f64| 100.0 * (a - b) / b.abs().max(1e-300);
    let (rom, rom_error) = match rom {
        Ok(r) => (Some(r), None),
        Err(e) => (None, Some(e)),
    };
    let nan = f64::NAN;
    CompareRow {
        speed_m_s: speed,
        tip_deflection_difference_percent: full
            .tip_deflection_m
            .iter()
            .enumerate()
            .map(|(k, f)| rom.as_ref().map_or(nan, |r| pct(r.tip_deflection_m[k], *f)))
            .collect(),
        tip_twist_difference_deg: full
            .tip_twist_deg
            .iter()
            .enumerate()
            .map(|(k, f)| rom.as_ref().map_or(nan, |r| r.tip_twist_deg[k] - f))
            .collect(),
        lift_difference_percent: rom.as_ref().map_or(nan, |r| pct(r.lift_n, full.lift_n)),
        root_bending_difference_percent: rom
            .as_ref()
            .map_or(nan, |r| pct(r.root_bending_n_m, full.root_bending_n_m)),
        rom,
        rom_error,
        full,
        rom_trim: None,
        full_trim: None,
        trim_difference: None,
    }
}

/// CSV text of a comparison (first tip; header with units); with trims (any row's `full_trim`), the trim
/// unknowns of both and their differences in nine more columns.
pub fn compare_csv(rows: &[CompareRow]) -> String {
    let trims = rows.iter().any(|r| r.full_trim.is_some());
    let mut s = String::from(
        "speed_m_s,rom_tip_z_m,full_tip_z_m,tip_z_diff_pct,rom_tip_twist_deg,full_tip_twist_deg,tip_twist_diff_deg,rom_lift_n,full_lift_n,lift_diff_pct,rom_root_bending_n_m,full_root_bending_n_m,root_bending_diff_pct",
    );
    if trims {
        s.push_str(",rom_alpha_deg,full_alpha_deg,alpha_diff_deg,rom_elevator_deg,full_elevator_deg,elevator_diff_deg,rom_thrust_n,full_thrust_n,thrust_diff_pct");
    }
    s.push('\n');
    for r in rows {
        let nan = f64::NAN;
        let rt = |f: &dyn Fn(&PathSummary) -> f64| r.rom.as_ref().map_or(nan, f);
        let first = |v: &[f64]| v.first().copied().unwrap_or(nan);
        let _ = writeln!(
            s,
            "{},{:.9e},{:.9e},{:.6},{:.9e},{:.9e},{:.6},{:.9e},{:.9e},{:.6},{:.9e},{:.9e},{:.6}",
            r.speed_m_s,
            rt(&|p| first(&p.tip_deflection_m)),
            first(&r.full.tip_deflection_m),
            first(&r.tip_deflection_difference_percent),
            rt(&|p| first(&p.tip_twist_deg)),
            first(&r.full.tip_twist_deg),
            first(&r.tip_twist_difference_deg),
            rt(&|p| p.lift_n),
            r.full.lift_n,
            r.lift_difference_percent,
            rt(&|p| p.root_bending_n_m),
            r.full.root_bending_n_m,
            r.root_bending_difference_percent
        );
        if trims {
            s.pop();
            let nan = [f64::NAN; 3];
            let (a, b, d) = (
                r.rom_trim.unwrap_or(nan),
                r.full_trim.unwrap_or(nan),
                r.trim_difference.unwrap_or(nan),
            );
            let _ = writeln!(
                s,
                ",{:.9e},{:.9e},{:.6e},{:.9e},{:.9e},{:.6e},{:.9e},{:.9e},{:.6}",
                a[0], b[0], d[0], a[1], b[1], d[1], a[2], b[2], d[2]
            );
        }
    }
    s
}

/// VTK text of the deformed structure of a full-order state (points with the displacement and the grid id).
pub fn full_structure_vtk(title: &str, s: &Structure, state: &State) -> String {
    let sol = state.solution(s);
    let x0: Vec<[f64; 3]> = s.model.grids.iter().map(|g| g.x.into()).collect();
    let u: Vec<[f64; 3]> = sol.translations.iter().map(|v| (*v).into()).collect();
    let ids: Vec<u32> = s.model.grids.iter().map(|g| g.id.0).collect();
    points_vtk(title, &ids, &x0, &u)
}

/// The grids the full-order structure is held at: those with all six components fixed by its SPC set (the
/// reference grid of the free aircraft's trim, where the ROM's modes are clamped), by id.
pub fn reference_grids(s: &Structure) -> Vec<u32> {
    (0..s.model.grids.len())
        .filter(|&g| s.dofs().node_dofs(NodeIndex(g)).iter().all(|d| d.is_none()))
        .filter(|&g| s.carried(NodeIndex(g)).0.0 == g)
        .map(|g| s.model.grids[g].id.0)
        .collect()
}

/// The case's motors on the deck's grids (grid ids looked up in the structure's model).
pub fn full_motors(case: &AeroelasticCase, s: &Structure) -> Result<Vec<Motor>, CaseError> {
    case.motors
        .iter()
        .enumerate()
        .map(|(k, (name, id, point, dir, _))| {
            let g = s
                .model
                .grids
                .iter()
                .position(|x| x.id.0 == *id)
                .ok_or_else(|| CaseError::Config {
                    path: case.path.clone(),
                    key: format!("motor[{k}].grid"),
                    message: format!("grid {id} is not in the deck"),
                })?;
            Ok(Motor {
                name: name.clone(),
                grid: g,
                point_m: point.unwrap_or(s.model.grids[g].x),
                direction: *dir,
            })
        })
        .collect()
}

/// The fewest modes of the full-order trim's Newton basis by default: the aerodynamic stiffness outside the basis
/// converges as a fixed point, on the X-HALE at 16 m/s by about 0.64 per iteration with 6 modes (30 iterations do
/// not reach 1e-8 and the continuation stalls at load factor 0.95) and 0.3 with 12 (19 iterations).
pub const TRIM_NEWTON_MODES: usize = 12;

/// The Newton basis of the full-order solve of `case` by default: the ROM's mode count (6 without a ROM) for a
/// clamped wing, at least [`TRIM_NEWTON_MODES`] for a free aircraft's trim.
pub fn newton_modes(case: &AeroelasticCase, rom: Option<&ReducedModel>) -> usize {
    let m = rom.map_or(6, |r| r.m());
    if case.clamped {
        m
    } else {
        m.max(TRIM_NEWTON_MODES)
    }
}

/// The full-order trim setup of `case` at `speed` [m/s] from `guess` (alpha, elevator [rad], thrust [N]): the
/// case's elevator, motors and thrust shares, its trim tolerance on the trim residuals and 1e-8 of the load norm
/// on the elastic equations (as [`clamped_setup`]), 30 iterations per continuation step, the ROM trim's
/// continuation options.
pub fn trim_setup(
    case: &AeroelasticCase,
    s: &Structure,
    speed: f64,
    guess: [f64; 3],
) -> Result<FullTrimSetup, CaseError> {
    let t = case.trim.as_ref().ok_or_else(|| CaseError::Config {
        path: case.path.clone(),
        key: "trim".into(),
        message: "the free aircraft's trim needs a [trim] table".into(),
    })?;
    Ok(FullTrimSetup {
        speed_m_s: speed,
        elevator: t.elevator.clone(),
        deflection: vec![],
        motors: full_motors(case, s)?,
        thrust_share: case.thrust_shares(),
        guess,
        dt_s: steady_dt(case, speed),
        tolerance: 1e-8,
        trim_tolerance: t.tolerance,
        max_iterations: 30,
        continuation: ContinuationOptions {
            allow_unstable: case.allow_unstable,
            ..ContinuationOptions::trim()
        },
        tips: full_tip_grids(case, s),
    })
}

/// The report of a full-order trim: the ROM trim's fields ([`TrimReport`]) and the structure it was solved on.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FullTrimReport {
    /// The fields of the ROM's trim report (mass: the deck's lumped masses; iterations and lattice solves of the
    /// last continuation step; `jacobians`: every iteration builds its bordered Jacobian).
    #[serde(flatten)]
    pub trim: TrimReport,
    /// "full": the deck's corotational finite-element structure.
    pub structure: String,
    /// The grid(s) [id] the structure is held at (the SPC set's fully fixed grids): the body frame's reference.
    pub reference_grids: Vec<u32>,
    /// The SPC set that holds it.
    pub spc_set: u32,
    /// Free DOFs of the structure.
    pub free_dofs: usize,
    /// Modes of the Newton's aerodynamic stiffness.
    pub newton_modes: usize,
    /// |r| / |f_ext| of the elastic equations per iteration (of the last continuation step).
    pub elastic_residual_history: Vec<f64>,
}

/// The report of the full-order trim `sol` of `case` at `speed` on `ac` (held by SPC set `spc`).
pub fn full_trim_report(
    case: &AeroelasticCase,
    ac: &FullOrderAircraft,
    sol: &FullTrimSolution,
    speed: f64,
    spc: u32,
) -> FullTrimReport {
    let s = ac.structure;
    let air_b = -crate::aeroelastic::trim::level_flight(speed, sol.alpha_rad, &[]).velocity_b;
    let names = surface_names(ac);
    let trim = TrimReport {
        title: case.title.clone(),
        speed_m_s: speed,
        density_kg_m3: case.air.density_kg_m3,
        mass_kg: sol.mass_kg,
        alpha_deg: sol.alpha_rad.to_degrees(),
        elevator_deg: sol.elevator_rad.to_degrees(),
        thrust_n: case
            .motors
            .iter()
            .zip(&sol.motor_thrust_n)
            .map(|(m, t)| (m.0.clone(), *t))
            .collect(),
        tips: full_tips(case, s, &sol.state),
        coefficients: coefficients(
            case,
            air_b,
            sol.point.force_inviscid_b,
            sol.point.force_viscous_b,
        ),
        lateral_residuals: sol.lateral,
        iterations: sol.newton.iterations,
        jacobians: sol.newton.iterations,
        evaluations: sol.newton.evaluations,
        residual_history: sol.newton.trim_history.clone(),
        path: sol.path.clone(),
        cutbacks: sol.cutbacks,
        stall: crate::aeroelastic::stall::check(&names, &ac.polars, &sol.point.drag),
        monitor_loads: crate::app::monitor_loads::full_rows(case, s, &sol.state),
        monitor_loads_element: Vec::new(),
        monitor_points: crate::app::deck_monitors::monitor_point_loads(
            &case.deck_monitors,
            &sol.point.panel,
        ),
        wall_time_s: sol.seconds,
        allocation: None,
    };
    FullTrimReport {
        trim,
        structure: "full".into(),
        reference_grids: reference_grids(s),
        spc_set: spc,
        free_dofs: s.n_free(),
        newton_modes: ac.basis.len(),
        elastic_residual_history: sol.newton.elastic_history.clone(),
    }
}

/// The full-order trim of `case` at `speed` from `guess` (see [`trim_setup`]).
pub fn full_trim_at(
    case: &AeroelasticCase,
    ac: &FullOrderAircraft,
    speed: f64,
    guess: [f64; 3],
    progress: &dyn Progress,
) -> anyhow::Result<FullTrimSolution> {
    let setup = trim_setup(case, ac.structure, speed, guess)?;
    Ok(full_trim(ac, setup, progress)?)
}

/// What the path reports of a ROM trim at `speed` (the quantities of the full order's [`FullTrimSolution::summary`]).
pub fn rom_trim_summary(ac: &Aircraft<'_>, sol: &TrimSolution, tips: &[usize]) -> PathSummary {
    let s = &sol.point.state;
    let gravity_b = s.rot_g_from_b.inverse() * ac.body.gravity_g;
    crate::aeroelastic::steady::path_summary(ac, &sol.point, tips, -s.velocity_b, gravity_b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary(tip: f64, lift: f64) -> PathSummary {
        PathSummary {
            tip_deflection_m: vec![tip],
            tip_twist_deg: vec![-0.5],
            lift_n: lift,
            root_bending_n_m: 2.0,
        }
    }

    /// A trim's row carries both trims and their differences (thrust in % of the full order's), and its CSV the
    /// nine trim columns; a clamped comparison's CSV keeps the thirteen columns.
    #[test]
    fn trim_rows_carry_the_trim_unknowns() {
        let row = compare_row(16.0, Ok(summary(0.099, 101.0)), summary(0.1, 100.0))
            .with_trim(Some([0.7, 2.5, 4.04]), [0.72, 2.45, 4.0]);
        let d = row.trim_difference.unwrap();
        // differences of numbers of a few units: rounding near 1e-15
        assert!((d[0] + 0.02).abs() < 1e-12 && (d[1] - 0.05).abs() < 1e-12);
        assert!((d[2] - 1.0).abs() < 1e-12, "{}", d[2]);
        assert!((row.tip_deflection_difference_percent[0] + 1.0).abs() < 1e-9);
        let csv = compare_csv(std::slice::from_ref(&row));
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0].split(',').count(), 22);
        assert_eq!(lines[1].split(',').count(), 22);
        assert!(lines[0].ends_with("rom_thrust_n,full_thrust_n,thrust_diff_pct"));
        let failed = compare_row(16.0, Err("no".into()), summary(0.1, 100.0))
            .with_trim(None, [0.72, 2.45, 4.0]);
        assert!(failed.rom_trim.is_none() && failed.trim_difference.unwrap()[0].is_nan());
        let clamped = compare_row(16.0, Ok(summary(0.099, 101.0)), summary(0.1, 100.0));
        let csv = compare_csv(&[clamped]);
        assert!(csv.lines().all(|l| l.split(',').count() == 13));
    }
}
