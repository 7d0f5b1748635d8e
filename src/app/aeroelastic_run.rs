//! Drivers of the aeroelastic runs of a case (trim, speed sweep, clamped static solve, time runs) and their
//! reports: what `flexrom trim` and `flexrom fly` print and write.
//!
//! Coefficients: q = rho U^2 / 2 and the aero case's reference area S; wind axes from the body-frame air velocity
//! at the body origin, v = -(V + 0) (free flight) or the tunnel stream (clamped): drag along v / |v|, lift along
//! v x y normalized (up for air coming from the front along +x). Tips: the case's `tips` grids, else the riding
//! grids with the smallest and largest y; tip deflection = the z displacement in the body frame, also as a
//! percentage of the half span b / 2 (aero reference span); tip twist = the y component of the tip grid's
//! rotation vector [deg] (nose up positive for a wing along +y).

use crate::aeroelastic::allocation::trim_allocated;
use crate::aeroelastic::continuation::{ContinuationOptions, Divergence, PathPoint};
use crate::aeroelastic::flying::{FlyingStructure, RomFlight};
use crate::aeroelastic::newton::NewtonOptions;
use crate::aeroelastic::stall::{self, StallReport};
use crate::aeroelastic::steady::{
    ClampedSetup, ClampedSolution, SteadyPoint, TrimSetup, TrimSolution, clamped_static,
    new_solver, trim,
};
use crate::aeroelastic::time_loop::{CoupledLoop, CoupledOptions, Simulation};
use crate::aeroelastic::{AeroLoads, AeroelasticError, Aircraft};
use crate::app::aero_run::Snapshot;
use crate::app::aero_vtk::snapshot_vtk;
use crate::app::aeroelastic_case::{AeroelasticCase, TimeCase};
use crate::app::monitor_loads::{MonitorRow, RomMonitors, monitors_file, steady_rows};
use crate::flight::FlightState;
use crate::flight::field_rows::FieldRows;
use crate::math::Vec3;
use crate::progress::Progress;
use crate::rom::model::ReducedModel;
use serde::Serialize;
use std::fmt::Write as _;

/// One wing tip in a report.
#[derive(Debug, Clone, Serialize)]
pub struct TipReport {
    /// Grid id.
    pub grid: u32,
    /// "left" or "right".
    pub side: String,
    /// Displacement [m], body frame.
    pub displacement_m: [f64; 3],
    /// Vertical deflection [m] (z, body frame).
    pub deflection_m: f64,
    /// Deflection in % of the half span.
    pub deflection_percent_half_span: f64,
    /// Twist [deg] (y component of the rotation vector).
    pub twist_deg: f64,
}

/// Aerodynamic coefficients of a state.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Coefficients {
    /// Lift coefficient.
    pub cl: f64,
    /// Induced (inviscid) drag coefficient.
    pub cd_induced: f64,
    /// Viscous drag coefficient.
    pub cd_viscous: f64,
    /// Total drag coefficient.
    pub cd: f64,
    /// Lift over drag.
    pub l_over_d: f64,
}

/// The trim report (JSON `trim.json`).
#[derive(Debug, Clone, Serialize)]
pub struct TrimReport {
    /// Case title.
    pub title: String,
    /// Speed [m/s].
    pub speed_m_s: f64,
    /// Density [kg/m^3].
    pub density_kg_m3: f64,
    /// Mass [kg] of the ROM's mass points.
    pub mass_kg: f64,
    /// Angle of attack = pitch angle [deg].
    pub alpha_deg: f64,
    /// Elevator deflection [deg].
    pub elevator_deg: f64,
    /// Thrust per motor [N] (name, value).
    pub thrust_n: Vec<(String, f64)>,
    /// Tips.
    pub tips: Vec<TipReport>,
    /// Coefficients.
    pub coefficients: Coefficients,
    /// Lateral residuals the trim does not balance: Fy [N], Mx, Mz [N m].
    pub lateral_residuals: [f64; 3],
    /// Newton iterations (steps).
    pub iterations: usize,
    /// Forward-difference Jacobians among them (the other steps took Broyden's update).
    pub jacobians: usize,
    /// Steady lattice evaluations.
    pub evaluations: usize,
    /// Largest scaled residual per iteration (of the last continuation step).
    pub residual_history: Vec<f64>,
    /// The continuation path in the load factor on the elastic equations (the target last; one point when the
    /// flexible trim converged directly).
    pub path: Vec<PathPoint>,
    /// Continuation steps cut back.
    pub cutbacks: usize,
    /// The stall check of the trimmed loads (the lattice is linear: flagged, not modelled).
    pub stall: StallReport,
    /// The effectors' minimum-effort allocation (`[trim.allocation]`): each surface's deflection [rad] and each
    /// motor's thrust [N], their limits and which are active; absent when the case shares one elevator and one
    /// thrust.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allocation: Option<crate::aeroelastic::allocation::AllocationReport>,
    /// Loads at the monitor stations (`app::monitor_loads`), station axes [N, N m]: for the ROM the force
    /// summation of the external loads outboard of each cut, for the full order the corotational element
    /// forces of the solution.
    pub monitor_loads: Vec<MonitorRow>,
    /// The ROM's check of `monitor_loads`: the corotational element forces of the ROM's recovered field at each
    /// cut (the mode-displacement route; left out when empty, as for the full order).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub monitor_loads_element: Vec<MonitorRow>,
    /// The deck's MONPNT1 monitor points (`app::deck_monitors`): the integrated lattice loads of each point's
    /// AECOMP about the point in its CD axes [N, N m] (left out without them).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub monitor_points: Vec<crate::app::deck_monitors::MonitorPointLoads>,
    /// Wall time [s]: printed, not written to the JSON (a rerun must not change the file).
    #[serde(skip)]
    pub wall_time_s: f64,
}

/// The clamped static report (JSON `static.json`).
#[derive(Debug, Clone, Serialize)]
pub struct StaticReport {
    /// Case title.
    pub title: String,
    /// Stream speed [m/s].
    pub speed_m_s: f64,
    /// Angle of attack [deg].
    pub alpha_deg: f64,
    /// Tips.
    pub tips: Vec<TipReport>,
    /// Coefficients (half model with a symmetry plane).
    pub coefficients: Coefficients,
    /// Root force [N], body frame (what the clamp supplies).
    pub root_force_n: [f64; 3],
    /// Root moment about the body origin [N m], body frame.
    pub root_moment_nm: [f64; 3],
    /// Modal coordinates.
    pub q: Vec<f64>,
    /// Newton iterations (of the last continuation step).
    pub iterations: usize,
    /// The continuation path in dynamic pressure (the target last): speed, tips, twist, lift, root bending,
    /// Newton iterations and the lowest aeroelastic stiffness ratio of every converged point.
    pub path: Vec<PathPoint>,
    /// Continuation steps cut back.
    pub cutbacks: usize,
    /// Set when the equilibrium lies past static divergence (only when asked for: it is unstable).
    pub unstable: Option<Divergence>,
    /// The stall check of the loads (the lattice is linear: flagged, not modelled).
    pub stall: StallReport,
    /// Loads at the monitor stations (`app::monitor_loads`), station axes [N, N m]: for the ROM the force
    /// summation of the external loads outboard of each cut, for the full order the corotational element
    /// forces of the solution.
    pub monitor_loads: Vec<MonitorRow>,
    /// The ROM's check of `monitor_loads`: the corotational element forces of the ROM's recovered field at each
    /// cut (the mode-displacement route; left out when empty, as for the full order).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub monitor_loads_element: Vec<MonitorRow>,
    /// The deck's MONPNT1 monitor points (`app::deck_monitors`): the integrated lattice loads of each point's
    /// AECOMP about the point in its CD axes [N, N m] (left out without them).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub monitor_points: Vec<crate::app::deck_monitors::MonitorPointLoads>,
    /// Wall time [s]: printed, not written to the JSON (a rerun must not change the file).
    #[serde(skip)]
    pub wall_time_s: f64,
}

/// The tip grids of a case (ROM grid indices): `tips`, else the riding grids with the smallest and largest y.
pub fn tip_grids(case: &AeroelasticCase, rom: &ReducedModel) -> Vec<usize> {
    let grids: Vec<(u32, f64)> = rom.grids.iter().map(|g| (g.id, g.x[1])).collect();
    tip_grids_in(case, &grids)
}

/// The rule of [`tip_grids`] on any grid list (id, undeformed y [m]) — the ROM's or the deck's: indices into
/// `grids` of the case's `tips`, else of the riding grids with the smallest and largest y.
pub fn tip_grids_in(case: &AeroelasticCase, grids: &[(u32, f64)]) -> Vec<usize> {
    let by_id = |id: u32| grids.iter().position(|g| g.0 == id);
    if !case.tips.is_empty() {
        return case.tips.iter().filter_map(|&id| by_id(id)).collect();
    }
    let ride: Vec<usize> = case
        .rides
        .iter()
        .flat_map(|(_, ids)| ids.iter().filter_map(|&id| by_id(id)))
        .collect();
    let y = |g: usize| grids[g].1;
    let lo = ride.iter().copied().min_by(|&a, &b| y(a).total_cmp(&y(b)));
    let hi = ride.iter().copied().max_by(|&a, &b| y(a).total_cmp(&y(b)));
    match (lo, hi) {
        (Some(a), Some(b)) if a != b => vec![a, b],
        (Some(a), _) => vec![a],
        _ => vec![],
    }
}

/// The field rows of the tip grids (6 per tip), for histories.
pub fn tip_rows(rom: &ReducedModel, tips: &[usize]) -> FieldRows {
    let rows: Vec<usize> = tips.iter().flat_map(|&g| 6 * g..6 * g + 6).collect();
    FieldRows::new(rom, &rows)
}

/// Tip reports at q.
pub fn tips_at(
    rom: &ReducedModel,
    tips: &[usize],
    rows: &FieldRows,
    q: &[f64],
    half_span: f64,
) -> Vec<TipReport> {
    let v = rows.evaluate(q, &vec![0.0; q.len()]).value;
    tips.iter()
        .enumerate()
        .map(|(k, &g)| {
            let u = [v[6 * k], v[6 * k + 1], v[6 * k + 2]];
            TipReport {
                grid: rom.grids[g].id,
                side: if rom.grids[g].x[1] < 0.0 {
                    "left"
                } else {
                    "right"
                }
                .into(),
                displacement_m: u,
                deflection_m: u[2],
                deflection_percent_half_span: 100.0 * u[2] / half_span,
                twist_deg: v[6 * k + 4].to_degrees(),
            }
        })
        .collect()
}

/// Coefficients of aerodynamic force `inviscid` + `viscous` [N] in the body-frame air velocity `air_b`.
pub fn coefficients(
    case: &AeroelasticCase,
    air_b: Vec3,
    inviscid: Vec3,
    viscous: Vec3,
) -> Coefficients {
    let u = air_b.norm();
    let q = 0.5 * case.air.density_kg_m3 * u * u * case.aero.reference.area_m2;
    let d = air_b / u;
    let l = d.cross(&Vec3::y()).normalize();
    let f = inviscid + viscous;
    let (cl, cdi, cdv) = (f.dot(&l) / q, inviscid.dot(&d) / q, viscous.dot(&d) / q);
    Coefficients {
        cl,
        cd_induced: cdi,
        cd_viscous: cdv,
        cd: cdi + cdv,
        l_over_d: cl / (cdi + cdv),
    }
}

/// The body-frame air velocity at the body origin of a state: the case's wind seen from the body, minus the
/// body's own velocity.
fn air_at_origin(case: &AeroelasticCase, s: &crate::flight::FlightState) -> Vec3 {
    s.rot_g_from_b.inverse() * case.wind_g() - s.velocity_b
}

/// The tips and the aerodynamic coefficients of a steady point.
fn tips_and_coefficients(
    case: &AeroelasticCase,
    ac: &Aircraft<'_>,
    p: &SteadyPoint,
) -> (Vec<TipReport>, Coefficients) {
    let tips = tip_grids(case, ac.rom);
    let rows = tip_rows(ac.rom, &tips);
    (
        tips_at(
            ac.rom,
            &tips,
            &rows,
            &p.state.q,
            0.5 * case.aero.reference.span_m,
        ),
        coefficients(
            case,
            air_at_origin(case, &p.state),
            p.loads.force_inviscid_b,
            p.loads.force_viscous_b,
        ),
    )
}

/// Newton options of a case.
fn newton(case: &AeroelasticCase) -> NewtonOptions {
    case.trim
        .as_ref()
        .map_or(NewtonOptions::default(), |t| NewtonOptions {
            tolerance: t.tolerance,
            max_iterations: t.max_iterations,
        })
}

/// Length of the steady wake without a time run, in reference spans.
pub const STEADY_WAKE_SPANS: f64 = 100.0;

/// The time step the steady wake is laid for: the time run's (at `speed`), or without one a step that makes the
/// wake rows reach [`STEADY_WAKE_SPANS`] spans (a steady wake, exact: equal rings in a row are one long ring).
pub fn steady_dt(case: &AeroelasticCase, speed: f64) -> f64 {
    match &case.time {
        Some(t) => t.dt_s * case.speed_m_s / speed,
        None => {
            STEADY_WAKE_SPANS * case.aero.reference.span_m
                / ((case.wake_rows.max(2) - 1) as f64 * speed)
        }
    }
}

/// Trim the aircraft of `case` at `speed` [m/s] from `guess` (alpha, elevator, thrust).
pub fn trim_at(
    case: &AeroelasticCase,
    ac: &Aircraft<'_>,
    speed: f64,
    guess: [f64; 3],
    progress: &dyn Progress,
) -> Result<(TrimSolution, crate::aero::UvlmSolver), AeroelasticError> {
    let t = case
        .trim
        .as_ref()
        .ok_or_else(|| AeroelasticError::Input("the case has no [trim] table".into()))?;
    let mut solver = new_solver(ac, 0.0)?;
    let setup = TrimSetup {
        speed_m_s: speed,
        elevator: t.elevator.clone(),
        deflection: vec![],
        thrust_share: case.thrust_shares(),
        thrust_base_n: vec![],
        guess,
        dt_s: steady_dt(case, speed),
        newton: newton(case),
        continuation: ContinuationOptions {
            allow_unstable: case.allow_unstable,
            ..ContinuationOptions::trim()
        },
        tips: tip_grids(case, ac.rom),
    };
    let sol = match &t.allocation {
        Some(a) => {
            let weight = ac.body.inertia().total_mass() * ac.body.gravity_g.norm();
            trim_allocated(ac, &mut solver, &setup, &a.setup(weight), progress)?
        }
        None => trim(ac, &mut solver, &setup, progress)?,
    };
    Ok((sol, solver))
}

/// The report of a trim solution.
pub fn trim_report(
    case: &AeroelasticCase,
    ac: &Aircraft<'_>,
    sol: &TrimSolution,
    speed: f64,
) -> TrimReport {
    let p = &sol.point;
    let (tips, coefficients) = tips_and_coefficients(case, ac, p);
    let (monitor_loads, monitor_loads_element) = steady_rows(case, ac, p);
    TrimReport {
        title: case.title.clone(),
        speed_m_s: speed,
        density_kg_m3: case.air.density_kg_m3,
        mass_kg: ac.body.inertia().total_mass(),
        alpha_deg: sol.alpha_rad.to_degrees(),
        elevator_deg: elevator_of(case, sol).to_degrees(),
        thrust_n: ac
            .motors
            .motors()
            .iter()
            .zip(&p.thrust_n)
            .map(|(m, t)| (m.name.clone(), *t))
            .collect(),
        tips,
        coefficients,
        lateral_residuals: sol.lateral,
        iterations: sol.newton.iterations,
        jacobians: sol.newton.jacobians,
        evaluations: sol.newton.evaluations,
        residual_history: sol.newton.history.clone(),
        path: sol.path.clone(),
        cutbacks: sol.cutbacks,
        stall: stall::of_loads(ac, &p.loads),
        monitor_loads,
        monitor_loads_element,
        monitor_points: crate::app::deck_monitors::monitor_point_loads(
            &case.deck_monitors,
            &p.loads.panel,
        ),
        wall_time_s: sol.seconds,
        allocation: sol.allocation.clone(),
    }
}

/// The trim's elevator [rad]: the mean deflection of the case's elevator surfaces (the common deflection when they
/// turn together).
fn elevator_of(case: &AeroelasticCase, sol: &TrimSolution) -> f64 {
    let elevator = case.trim.as_ref().map_or(&[][..], |t| &t.elevator[..]);
    sol.square_guess(elevator, &case.thrust_shares())[1]
}

/// The guess of the case's own trim (alpha, elevator, thrust per unit share) that a solution gives, allocated or
/// not.
pub fn next_guess(case: &AeroelasticCase, sol: &TrimSolution) -> [f64; 3] {
    let elevator = case.trim.as_ref().map_or(&[][..], |t| &t.elevator[..]);
    sol.square_guess(elevator, &case.thrust_shares())
}

/// A trim sweep (JSON `trim_sweep.json`): the trim at every speed and the lowest speed that trims without stall.
#[derive(Debug, Clone, Serialize)]
pub struct SweepReport {
    /// The trims, in the order of the speeds.
    pub sweep: Vec<TrimReport>,
    /// The lowest speed [m/s] of the sweep whose trim has no stalled strip ([`lowest_speed_without_stall`]).
    pub lowest_speed_without_stall_m_s: Option<f64>,
}

/// A trim of a sweep that failed, with its speed.
#[derive(Debug, thiserror::Error)]
#[error("trim at {speed_m_s} m/s")]
pub struct SweepError {
    /// The speed [m/s].
    pub speed_m_s: f64,
    /// Why.
    #[source]
    pub source: AeroelasticError,
}

/// The lowest speed [m/s] of the trims `sweep` without a stalled strip, `None` when every trim stalls (or the
/// sweep is empty). Only the speeds of the sweep count: the true limit lies between it and the next lower speed
/// of the sweep when that one stalls.
pub fn lowest_speed_without_stall(sweep: &[TrimReport]) -> Option<f64> {
    sweep
        .iter()
        .filter(|r| r.stall.stalled.is_empty())
        .map(|r| r.speed_m_s)
        .min_by(f64::total_cmp)
}

/// Trim the aircraft of `case` at every speed of `speeds` [m/s] in turn, each from the previous solution
/// (the first from `guess`: alpha, elevator [rad], thrust per unit share [N]); `progress` counts the speeds.
pub fn trim_sweep(
    case: &AeroelasticCase,
    ac: &Aircraft<'_>,
    speeds: &[f64],
    guess: [f64; 3],
    progress: &dyn Progress,
) -> Result<SweepReport, SweepError> {
    progress.set_length(speeds.len() as u64);
    let mut guess = guess;
    let mut sweep = Vec::with_capacity(speeds.len());
    for &u in speeds {
        let (s, _) =
            trim_at(case, ac, u, guess, &crate::progress::Silent).map_err(|source| SweepError {
                speed_m_s: u,
                source,
            })?;
        guess = next_guess(case, &s);
        sweep.push(trim_report(case, ac, &s, u));
        progress.inc(1);
    }
    Ok(SweepReport {
        lowest_speed_without_stall_m_s: lowest_speed_without_stall(&sweep),
        sweep,
    })
}

/// The clamped static solve of `case`.
pub fn clamped(
    case: &AeroelasticCase,
    ac: &Aircraft<'_>,
    progress: &dyn Progress,
) -> Result<(ClampedSolution, crate::aero::UvlmSolver), AeroelasticError> {
    let mut solver = new_solver(ac, 0.0)?;
    let setup = ClampedSetup {
        speed_m_s: case.speed_m_s,
        alpha_rad: case.alpha_rad,
        deflection: vec![],
        dt_s: steady_dt(case, case.speed_m_s),
        newton: newton(case),
        continuation: ContinuationOptions {
            allow_unstable: case.allow_unstable,
            ..ContinuationOptions::clamped()
        },
        tips: tip_grids(case, ac.rom),
    };
    let sol = clamped_static(ac, &mut solver, &setup, progress)?;
    Ok((sol, solver))
}

/// The report of a clamped static solution.
pub fn static_report(
    case: &AeroelasticCase,
    ac: &Aircraft<'_>,
    sol: &ClampedSolution,
) -> StaticReport {
    let p = &sol.point;
    let (tips, coefficients) = tips_and_coefficients(case, ac, p);
    let (monitor_loads, monitor_loads_element) = steady_rows(case, ac, p);
    StaticReport {
        title: case.title.clone(),
        speed_m_s: case.speed_m_s,
        alpha_deg: case.alpha_rad.to_degrees(),
        tips,
        coefficients,
        root_force_n: sol.root_force_b.into(),
        root_moment_nm: sol.root_moment_b.into(),
        q: p.state.q.clone(),
        iterations: sol.newton.iterations,
        path: sol.path.clone(),
        cutbacks: sol.cutbacks,
        unstable: sol.unstable.clone(),
        stall: stall::of_loads(ac, &p.loads),
        monitor_loads,
        monitor_loads_element,
        monitor_points: crate::app::deck_monitors::monitor_point_loads(
            &case.deck_monitors,
            &p.loads.panel,
        ),
        wall_time_s: sol.seconds,
    }
}

/// One row of a time history.
#[derive(Debug, Clone, Serialize)]
pub struct HistoryRow {
    /// Time [s].
    pub t_s: f64,
    /// Body-origin position [m], inertial.
    pub position_m: [f64; 3],
    /// Euler angles phi, theta, psi [deg].
    pub euler_deg: [f64; 3],
    /// Body velocity [m/s], body frame.
    pub velocity_m_s: [f64; 3],
    /// Body rates [deg/s], body frame.
    pub rates_deg_s: [f64; 3],
    /// Angle of attack and sideslip [deg] at the body origin.
    pub alpha_beta_deg: [f64; 2],
    /// Tip z displacements [m] (tip order of the case).
    pub tip_m: Vec<f64>,
    /// The same in % of the half span.
    pub tip_percent: Vec<f64>,
    /// Tip twists [deg].
    pub tip_twist_deg: Vec<f64>,
    /// Modal coordinates.
    pub q: Vec<f64>,
    /// Lift and drag coefficients.
    pub cl_cd: [f64; 2],
    /// Deflection of every control input [deg] (schedule value).
    pub controls_deg: Vec<f64>,
    /// Gust velocity [m/s] at the nose (z in `g`).
    pub gust_nose_m_s: f64,
    /// Sub-iterations of the step.
    pub subiterations: usize,
    /// Strips past their polar's cl_max (or cl_min) at this instant (`aeroelastic::stall`).
    pub stalled_sections: usize,
    /// The largest cl / cl_max of the strips at this instant.
    pub max_cl_over_cl_max: f64,
    /// Loads at every monitor station `[Fx, Fy, Fz, Mx, My, Mz]` [N, N m], station axes (the order of
    /// [`TimeRecord::monitors`]).
    pub monitor: Vec<[f64; 6]>,
    /// The deck's MONPNT1 loads `[Fx, Fy, Fz, Mx, My, Mz]` [N, N m] about each point in its CD axes (the order of
    /// the case's `deck_monitors`; `app::deck_monitors`).
    pub monitor_points: Vec<[f64; 6]>,
}

/// A time run's record.
#[derive(Debug, Clone, Default)]
pub struct TimeRecord {
    /// History rows.
    pub rows: Vec<HistoryRow>,
    /// VTK snapshots: (step, text).
    pub vtk: Vec<(usize, String)>,
    /// Why the run stopped early, if it did.
    pub stopped: Option<String>,
    /// Wall time [s].
    pub wall_time_s: f64,
    /// Time by part [s]: lattice, structure, coupling.
    pub timing_s: [f64; 3],
    /// Steps taken.
    pub steps: usize,
    /// Work done by aerodynamic loads, thrust and damping [J].
    pub work_j: [f64; 3],
    /// The lattice's time by phase and its work counters.
    pub lattice: crate::aero::SolverStats,
    /// Mechanical energy (kinetic + strain + gravitational potential) [J] at the start and at the end.
    pub energy_j: [f64; 2],
    /// Steps taken with unconverged sub-iterations (`time.accept_unconverged`).
    pub unconverged_steps: usize,
    /// Steps (after the start) at whose end some strip was past its polar's cl_max or cl_min (every step counts,
    /// not only the history's rows).
    pub stalled_steps: usize,
    /// The largest cl / cl_max of any strip at the end of any step (the start included).
    pub max_cl_over_cl_max: f64,
    /// The monitor stations of the history's `mon_` columns (`monitors.json`; `None` without stations).
    pub monitors: Option<crate::app::monitor_loads::MonitorsFile>,
    /// Wall time [s] of the monitor loads' recovery, over every row of the history.
    pub monitor_s: f64,
    /// Rows for which the monitor loads were recovered.
    pub monitor_rows: usize,
}

impl TimeRecord {
    /// The energy balance: change of the mechanical energy minus the work of the aerodynamic loads, thrust and
    /// damping [J] (zero up to the integration error).
    pub fn energy_residual_j(&self) -> f64 {
        (self.energy_j[1] - self.energy_j[0]) - self.work_j.iter().sum::<f64>()
    }
}

/// Kinetic + strain + gravitational potential energy [J] of the aircraft in state `s`.
pub fn mechanical_energy(ac: &Aircraft<'_>, s: &FlightState) -> Result<f64, AeroelasticError> {
    RomFlight { ac }.energy(s)
}

/// The history row of the simulation's current state, with its tips `tips`, the modal coordinates `q` (empty
/// for the full-order structure) and the monitor loads `monitor`.
#[allow(clippy::too_many_arguments)]
fn row_of<S: FlyingStructure>(
    case: &AeroelasticCase,
    sim: &CoupledLoop<S>,
    tips: &[TipReport],
    q: Vec<f64>,
    subiterations: usize,
    nose_b: Vec3,
    stall: &StallReport,
) -> HistoryRow {
    let s = sim.state();
    let (phi, theta, psi) = s.euler_angles();
    let air = air_at_origin(case, s);
    let alpha = air.z.atan2(air.x);
    let beta = (air.y / air.norm()).clamp(-1.0, 1.0).asin();
    let c = coefficients(
        case,
        air,
        sim.loads().force_inviscid_b,
        sim.loads().force_viscous_b,
    );
    let a = sim.air();
    let nose_g = s.position_g + s.rot_g_from_b * nose_b;
    HistoryRow {
        t_s: s.t_s,
        position_m: s.position_g.into(),
        euler_deg: [phi.to_degrees(), theta.to_degrees(), psi.to_degrees()],
        velocity_m_s: s.velocity_b.into(),
        rates_deg_s: [
            s.omega_b.x.to_degrees(),
            s.omega_b.y.to_degrees(),
            s.omega_b.z.to_degrees(),
        ],
        alpha_beta_deg: [alpha.to_degrees(), beta.to_degrees()],
        tip_m: tips.iter().map(|x| x.deflection_m).collect(),
        tip_percent: tips
            .iter()
            .map(|x| x.deflection_percent_half_span)
            .collect(),
        tip_twist_deg: tips.iter().map(|x| x.twist_deg).collect(),
        q,
        cl_cd: [c.cl, c.cd],
        controls_deg: case
            .controls
            .iter()
            .map(|ci| ci.schedule.at(s.t_s).0.to_degrees())
            .collect(),
        gust_nose_m_s: a.gust_g(&nose_g, s.t_s).z,
        subiterations,
        stalled_sections: stall.stalled_sections(),
        max_cl_over_cl_max: stall.max_cl_over_cl_max,
        monitor: Vec::new(),
        monitor_points: case
            .deck_monitors
            .iter()
            .map(|m| crate::app::deck_monitors::monitor_loads(m, &sim.loads().panel))
            .collect(),
    }
}

/// The monitor loads of the history row `row` at the current state of `sim` by the hook `monitors` (`None`: no
/// stations, the row's `monitor` left empty), timed in `rec`.
fn monitor_row<S: FlyingStructure>(
    sim: &mut CoupledLoop<S>,
    monitors: Option<MonitorLoads<'_, S>>,
    row: &mut HistoryRow,
    rec: &mut TimeRecord,
) -> Result<(), AeroelasticError> {
    if let Some(m) = monitors {
        let t_mon = std::time::Instant::now();
        row.monitor = m(sim)?;
        rec.monitor_s += t_mon.elapsed().as_secs_f64();
        rec.monitor_rows += 1;
    }
    Ok(())
}

/// The VTK snapshot text of the simulation's lattice and wake.
fn vtk_of<S: FlyingStructure>(sim: &CoupledLoop<S>, title: &str) -> String {
    let snap = Snapshot {
        step: sim.steps(),
        surfaces: sim.structure().surfaces(sim.lattice()).surfaces.clone(),
        gamma: sim.loads().panel.gamma.clone(),
        wakes: sim.solver().wakes().to_vec(),
    };
    snapshot_vtk(&snap, title)
}

/// The coupled time loop's options of the case's `[time]` table.
pub fn coupled_options(tc: &TimeCase) -> CoupledOptions {
    let mut opts = CoupledOptions::with_dt(tc.dt_s);
    opts.max_subiterations = tc.max_subiterations;
    opts.accept_unconverged = tc.accept_unconverged;
    opts.relative_tolerance = tc.tolerance;
    opts.range_factor = tc.range_factor;
    opts
}

/// The monitor stations' loads `[Fx, Fy, Fz, Mx, My, Mz]` [N, N m, station axes] of a simulation at its current
/// state (mutable: the ROM's force summation solves the state's accelerations with the next step's prepared
/// first stage, [`Simulation::accelerations`]).
pub type MonitorLoads<'h, S> =
    &'h dyn Fn(&mut CoupledLoop<S>) -> Result<Vec<[f64; 6]>, AeroelasticError>;

/// What a time run records of a structure beside the loop's own quantities.
pub struct RecordHooks<'h, S: FlyingStructure> {
    /// The tips of a state (the case's tip order), body frame.
    pub tips: &'h dyn Fn(&S::State) -> Vec<TipReport>,
    /// The modal coordinates of a state for the history (empty for none).
    pub q: &'h dyn Fn(&S::State) -> Vec<f64>,
    /// The stall check of a state's loads.
    pub stall: &'h dyn Fn(&AeroLoads) -> StallReport,
    /// The monitor stations' loads at the simulation's current state (`None`: no stations).
    pub monitors: Option<MonitorLoads<'h, S>>,
    /// The monitor stations of the history's `mon_` columns.
    pub monitors_file: Option<crate::app::monitor_loads::MonitorsFile>,
}

/// Integrate the case's time run of the simulation `sim` (started at its steady point) for the case's duration,
/// recording the history, the VTK snapshots, the work, energies and timings. A divergence stops the run: the
/// record keeps the history so far and says why in `stopped`.
pub fn record_run<S: FlyingStructure>(
    case: &AeroelasticCase,
    sim: &mut CoupledLoop<S>,
    hooks: &RecordHooks<'_, S>,
    progress: &dyn Progress,
) -> Result<TimeRecord, AeroelasticError> {
    let t0 = std::time::Instant::now();
    let tc = case
        .time
        .as_ref()
        .ok_or_else(|| AeroelasticError::Input("the case has no [time] table".into()))?;
    let nose_b = case
        .aero
        .geometry
        .surfaces
        .iter()
        .flat_map(|s| s.leading_edge.iter().copied())
        .min_by(|a, b| a.x.total_cmp(&b.x))
        .unwrap_or_else(Vec3::zeros);
    let energy0 = sim.energy()?;
    let steps = (tc.duration_s / tc.dt_s).round() as usize;
    progress.set_length(steps as u64);
    let mut rec = TimeRecord {
        monitors: hooks.monitors_file.clone(),
        ..Default::default()
    };
    let st = (hooks.stall)(sim.loads());
    rec.max_cl_over_cl_max = st.max_cl_over_cl_max;
    let row = |sim: &CoupledLoop<S>, subiterations, st: &StallReport| {
        let s = sim.structure_state();
        row_of(
            case,
            sim,
            &(hooks.tips)(s),
            (hooks.q)(s),
            subiterations,
            nose_b,
            st,
        )
    };
    let mut row0 = row(sim, 0, &st);
    monitor_row(sim, hooks.monitors, &mut row0, &mut rec)?;
    rec.rows.push(row0);
    if tc.vtk_every > 0 {
        rec.vtk.push((0, vtk_of(sim, &case.title)));
    }
    for n in 1..=steps {
        match sim.step() {
            Ok(info) => {
                let st = (hooks.stall)(sim.loads());
                rec.stalled_steps += usize::from(!st.stalled.is_empty());
                rec.max_cl_over_cl_max = rec.max_cl_over_cl_max.max(st.max_cl_over_cl_max);
                if n % tc.output_every == 0 || n == steps {
                    let mut row = row(sim, info.subiterations, &st);
                    monitor_row(sim, hooks.monitors, &mut row, &mut rec)?;
                    rec.rows.push(row);
                }
                if tc.vtk_every > 0 && n % tc.vtk_every == 0 {
                    rec.vtk.push((n, vtk_of(sim, &case.title)));
                }
            }
            Err(e @ AeroelasticError::Diverged { .. }) => {
                rec.stopped = Some(e.to_string());
                break;
            }
            Err(e) => return Err(e),
        }
        progress.inc(1);
    }
    let tm = sim.timing();
    let w = sim.work();
    rec.timing_s = [tm.lattice_s, tm.structure_s, tm.coupling_s];
    rec.work_j = [w.aero_j, w.thrust_j, w.damping_j];
    rec.steps = sim.steps();
    rec.lattice = sim.solver().stats();
    rec.unconverged_steps = sim.unconverged_steps();
    rec.energy_j = [energy0, sim.energy()?];
    rec.wall_time_s = t0.elapsed().as_secs_f64();
    Ok(rec)
}

/// Integrate the case's time run of the ROM from a steady point (the solver left at it). A divergence stops the
/// run: the record keeps the history so far and says why in `stopped`.
pub fn time_run(
    case: &AeroelasticCase,
    ac: &Aircraft<'_>,
    solver: crate::aero::UvlmSolver,
    point: SteadyPoint,
    progress: &dyn Progress,
) -> Result<TimeRecord, AeroelasticError> {
    let tc = case
        .time
        .as_ref()
        .ok_or_else(|| AeroelasticError::Input("the case has no [time] table".into()))?;
    let rom = ac.rom;
    if let Some((key, message)) = tc.excess_disturbance(rom.m()) {
        return Err(AeroelasticError::Input(format!("key `{key}`: {message}")));
    }
    let tips = tip_grids(case, rom);
    let rows = tip_rows(rom, &tips);
    let mut sim = Simulation::from_steady(
        ac,
        solver,
        point,
        case.controls.clone(),
        case.gusts.clone(),
        case.wind_g(),
        coupled_options(tc),
    )?;
    sim.perturb(&tc.initial_q, &tc.initial_qdot);
    let monitors =
        RomMonitors::new(case, rom).map_err(|e| AeroelasticError::Input(e.to_string()))?;
    let mons = monitors.as_ref();
    let half_span = 0.5 * case.aero.reference.span_m;
    let tips_of = |s: &FlightState| tips_at(rom, &tips, &rows, &s.q, half_span);
    let q_of = |s: &FlightState| s.q.clone();
    let stall_of = |l: &AeroLoads| stall::of_loads(ac, l);
    // the force summation of the aerodynamic, gravity, thrust and inertial loads outboard of each station
    let monitors_of = |sim: &mut Simulation<'_, '_>| -> Result<Vec<[f64; 6]>, AeroelasticError> {
        Ok(match mons {
            Some(m) => m
                .flight_summation(ac, sim)?
                .iter()
                .map(|l| l.components())
                .collect(),
            None => Vec::new(),
        })
    };
    let hooks = RecordHooks {
        tips: &tips_of,
        q: &q_of,
        stall: &stall_of,
        monitors: mons.map(|_| &monitors_of as MonitorLoads<'_, RomFlight<'_, '_>>),
        monitors_file: mons.map(|m| monitors_file(&m.set)),
    };
    record_run(case, &mut sim, &hooks, progress)
}

/// The suffixes of a monitor station's history columns `mon_<station>_<suffix>`: the loads in its axes.
pub const MONITOR_COLUMNS: [&str; 6] = ["Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"];

/// CSV text of a history (header with units); the columns of the monitor stations `monitor_names` (the order
/// of the rows' `monitor`) come after the others, `mon_<station>_<Fx|Fy|Fz|Mx|My|Mz>_<N|Nm>`, and the deck's
/// MONPNT1 loads last, `mp_<name>_<Fx|...>_<N|Nm>` (`app::deck_monitors`).
pub fn history_csv(
    case: &AeroelasticCase,
    rows: &[HistoryRow],
    monitor_names: &[String],
) -> String {
    let mut s = String::from(
        "t_s,x_m,y_m,z_m,phi_deg,theta_deg,psi_deg,u_m_s,v_m_s,w_m_s,p_deg_s,q_deg_s,r_deg_s,alpha_deg,beta_deg",
    );
    let n_tips = rows.first().map_or(0, |r| r.tip_m.len());
    let sides = |k: usize| match (n_tips, k) {
        (2, 0) => "left".to_string(),
        (2, 1) => "right".to_string(),
        _ => format!("tip{}", k + 1),
    };
    for k in 0..n_tips {
        let _ = write!(
            s,
            ",{0}_tip_z_m,{0}_tip_pct_half_span,{0}_tip_twist_deg",
            sides(k)
        );
    }
    let m = rows.first().map_or(0, |r| r.q.len());
    for p in 0..m {
        let _ = write!(s, ",q{}", p + 1);
    }
    s.push_str(",CL,CD");
    for c in &case.controls {
        let _ = write!(s, ",{}_deg", c.name.replace([',', ' '], "_"));
    }
    s.push_str(",gust_nose_m_s,subiterations,stalled_sections,max_cl_over_cl_max");
    for name in monitor_names {
        for c in MONITOR_COLUMNS {
            let _ = write!(s, ",mon_{name}_{c}");
        }
    }
    for c in crate::app::deck_monitors::history_columns(&case.deck_monitors) {
        let _ = write!(s, ",{c}");
    }
    s.push('\n');
    for r in rows {
        let _ = write!(s, "{:.6}", r.t_s);
        for v in r
            .position_m
            .iter()
            .chain(&r.euler_deg)
            .chain(&r.velocity_m_s)
            .chain(&r.rates_deg_s)
            .chain(&r.alpha_beta_deg)
        {
            let _ = write!(s, ",{v:.9e}");
        }
        for k in 0..r.tip_m.len() {
            let _ = write!(
                s,
                ",{:.9e},{:.9e},{:.9e}",
                r.tip_m[k], r.tip_percent[k], r.tip_twist_deg[k]
            );
        }
        for v in r.q.iter().chain(&r.cl_cd).chain(&r.controls_deg) {
            let _ = write!(s, ",{v:.9e}");
        }
        let _ = write!(
            s,
            ",{:.9e},{},{},{:.6}",
            r.gust_nose_m_s, r.subiterations, r.stalled_sections, r.max_cl_over_cl_max
        );
        for v in r.monitor.iter().chain(&r.monitor_points).flatten() {
            let _ = write!(s, ",{v:.9e}");
        }
        s.push('\n');
    }
    s
}

/// VTK text of a steady point: the lattice (with its circulations) and the deformed structure grids as points.
pub fn steady_vtk(title: &str, rom: &ReducedModel, p: &SteadyPoint) -> (String, String) {
    let snap = Snapshot {
        step: 0,
        surfaces: p.lattice.surfaces.surfaces.clone(),
        gamma: p.loads.panel.gamma.clone(),
        wakes: vec![],
    };
    (
        snapshot_vtk(&snap, title),
        structure_vtk(title, rom, &p.state.q),
    )
}

/// VTK text of the ROM's grids displaced by u(q) (points with the displacement and the grid id).
pub fn structure_vtk(title: &str, rom: &ReducedModel, q: &[f64]) -> String {
    let u = rom.displacement(q);
    let x0: Vec<[f64; 3]> = rom.grids.iter().map(|g| g.x).collect();
    let u: Vec<[f64; 3]> = (0..rom.grids.len())
        .map(|i| [u[6 * i], u[6 * i + 1], u[6 * i + 2]])
        .collect();
    let ids: Vec<u32> = rom.grids.iter().map(|g| g.id).collect();
    points_vtk(title, &ids, &x0, &u)
}

/// VTK text of grids `ids` at their undeformed positions `x0` [m] displaced by `u` [m] (points with the
/// displacement and the grid id): the ROM's and the full order's deformed structures.
pub fn points_vtk(title: &str, ids: &[u32], x0: &[[f64; 3]], u: &[[f64; 3]]) -> String {
    let n = ids.len();
    let mut s = format!(
        "# vtk DataFile Version 3.0\n{}\nASCII\nDATASET POLYDATA\nPOINTS {n} double\n",
        title.replace('\n', " ")
    );
    for (x, d) in x0.iter().zip(u) {
        let _ = writeln!(
            s,
            "{:.9e} {:.9e} {:.9e}",
            x[0] + d[0],
            x[1] + d[1],
            x[2] + d[2]
        );
    }
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
    let _ = writeln!(s, "POINT_DATA {n}\nVECTORS displacement double");
    for d in u {
        let _ = writeln!(s, "{:.9e} {:.9e} {:.9e}", d[0], d[1], d[2]);
    }
    let _ = writeln!(s, "SCALARS grid_id int 1\nLOOKUP_TABLE default");
    for id in ids {
        let _ = writeln!(s, "{id}");
    }
    s
}
