//! The full-order reference flight of a case (`flexrom fly CASE --structure full`): the deck's corotational
//! structure in the coupled time loop (`aeroelastic::full_order::flight`), started from the full-order static
//! solution (a clamped wing) or trim (a free aircraft), recorded like the ROM's flight (`app::aeroelastic_run`):
//! the same history columns (no modal coordinates), plots and ParaView series. The body frame is carried by the
//! reference grid: the grid the SPC set clamps (the ROM's clamp grid).

use crate::aeroelastic::AeroelasticError;
use crate::aeroelastic::air::{AircraftAir, BodyMotion};
use crate::aeroelastic::full_order::{
    FullClamped, FullFlight, FullFlightState, FullOrderAircraft, modal_field,
};
use crate::aeroelastic::stall;
use crate::aeroelastic::time_loop::CoupledLoop;
use crate::aeroelastic::trim::level_flight;
use crate::app::aeroelastic_case::{AeroelasticCase, CaseError, TimeCase};
use crate::app::aeroelastic_run::{
    RecordHooks, TimeRecord, TipReport, coupled_options, record_run, steady_dt,
};
use crate::app::full_order_run::{
    clamped_setup, full_motors, full_order_aircraft, full_tips, full_trim_at, reference_grids,
};
use crate::dynamics::DynamicsOptions;
use crate::fe::structure::{Structure, StructureOptions};
use crate::flight::FlightState;
use crate::flight::motion::STANDARD_GRAVITY;
use crate::math::Vec3;
use crate::model::Model;
use crate::progress::Progress;
use crate::rom::model::ReducedModel;
use crate::statics::State;

/// What a full-order flight records beside the time record.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FullFlightInfo {
    /// Id of the reference grid carrying the body frame.
    pub reference_grid: u32,
    /// Free DOFs of the flying structure.
    pub free_dofs: usize,
    /// Tip deflections [m, body z] of the starting solution (static or trim), the case's tip order.
    pub start_tip_m: Vec<f64>,
    /// The trim's alpha, elevator [rad] and thrust unknown [N] (free flight), or zeros.
    pub trim: [f64; 3],
}

/// The tips of the flying structure `st` at the state `s`, in the body frame (the case's tip order).
pub fn body_tips(case: &AeroelasticCase, st: &Structure, s: &FullFlightState) -> Vec<TipReport> {
    let q = &s.dynamic.configuration;
    let f = s.frame;
    let at = f.rot.transpose();
    let rot_b = crate::math::UnitQuaternion::from_matrix(&at);
    let mut body = q.clone();
    for (g, n) in body.nodes.iter_mut().enumerate() {
        let x0 = st.model.grids[g].x;
        n.translation = at * (x0 + n.translation - f.origin) - x0;
        n.rotation = rot_b * n.rotation;
    }
    full_tips(case, st, &body)
}

/// The structure's options for the flight: the SPC set for a clamped wing, none in free flight.
fn structure_of<'m>(
    case: &AeroelasticCase,
    model: &'m Model,
    spc: Option<u32>,
) -> Result<Structure<'m>, CaseError> {
    Structure::new(
        model,
        StructureOptions {
            spc_set: spc,
            ..Default::default()
        },
    )
    .map_err(|e| CaseError::Deck {
        path: case.path.clone(),
        message: format!("the flying structure: {e}"),
    })
}

/// An initial disturbance over the free DOFs of the flying structure (DOF frames).
struct Disturbance {
    /// Translations [m] and spatial rotation vectors [rad].
    displacement: Vec<f64>,
    /// Translational [m/s] and angular [rad/s] velocities.
    velocity: Vec<f64>,
}

/// The case's initial disturbance (`time.initial_q`, `time.initial_qdot`: modal coordinates and rates of the
/// ROM) as the free-DOF displacement [m, rad] and velocity [m/s, rad/s] of the flying structure `s` through the
/// mode shapes of `rom` (`Phi q`, `Phi qdot`: the linear clamped modes of the same deck, so that both structures
/// start from the same physical disturbance); `None` without a disturbance. Refused by key without a ROM, with
/// more values than it has modes, with a ROM of another deck or whose modes another SPC set than `spc` clamps.
fn modal_disturbance(
    case: &AeroelasticCase,
    tc: &TimeCase,
    s: &Structure,
    spc: u32,
    rom: Option<&ReducedModel>,
) -> Result<Option<Disturbance>, CaseError> {
    if !tc.is_disturbed() {
        return Ok(None);
    }
    let key = if tc.initial_q.iter().any(|v| *v != 0.0) {
        "time.initial_q"
    } else {
        "time.initial_qdot"
    };
    let cfg = |key: &str, message: String| CaseError::Config {
        path: case.path.clone(),
        key: key.into(),
        message,
    };
    let rom = rom.ok_or_else(|| {
        cfg(
            key,
            "the disturbance is in the ROM's modal coordinates: the full-order flight needs the ROM's mode \
             shapes (the case's ROM file) to apply it"
                .into(),
        )
    })?;
    if let Some((key, message)) = tc.excess_disturbance(rom.m()) {
        return Err(cfg(key, message));
    }
    if let Some(set) = rom.provenance.spc_set.filter(|set| *set != spc) {
        return Err(cfg(
            key,
            format!(
                "the ROM's modes are clamped by SPC set {set}, the flight's structure by SPC set {spc}"
            ),
        ));
    }
    let field = |q: &[f64]| modal_field(s, rom, q).map_err(|e| cfg(key, e.to_string()));
    Ok(Some(Disturbance {
        displacement: field(&tc.initial_q)?,
        velocity: field(&tc.initial_qdot)?,
    }))
}

/// Fly `case` with the full-order structure of `model` (clamped by SPC set `spc` for the static solve or trim,
/// and in flight for a clamped wing), its Newton basis of `modes` clamped modes, integrated with `options`
/// (their gravity replaced by the case's; without damping in them, the case's damping ratio of the first mode
/// becomes stiffness-proportional Rayleigh damping a1 = 2 zeta / omega_1 on the lowest clamped mode, which damps
/// no rigid-body motion and the higher modes more than the ROM's modal damping does). A clamped case starts from
/// its full-order static solution, a free one from its full-order trim (the case's `[trim]` guess), disturbed by
/// the case's `initial_q` / `initial_qdot` through the mode shapes of `rom` (see [`modal_disturbance`]; a case
/// with a disturbance needs it). A divergence stops the run (`stopped`).
pub fn full_time_run(
    case: &AeroelasticCase,
    model: &Model,
    spc: u32,
    modes: usize,
    rom: Option<&ReducedModel>,
    options: DynamicsOptions,
    progress: &dyn Progress,
) -> anyhow::Result<(TimeRecord, FullFlightInfo)> {
    let tc = case
        .time
        .as_ref()
        .ok_or_else(|| AeroelasticError::Input("the case has no [time] table".into()))?;
    let clamped_s = structure_of(case, model, Some(spc))?;
    let ac: FullOrderAircraft = full_order_aircraft(case, &clamped_s, modes)?;
    let reference_id = *reference_grids(&clamped_s).first().ok_or_else(|| {
        AeroelasticError::Input(format!(
            "SPC set {spc} clamps no grid fully: no reference grid for the body frame"
        ))
    })?;
    let reference = model
        .grids
        .iter()
        .position(|g| g.id.0 == reference_id)
        .unwrap_or(0);
    let zeta = case.damping.1.first().copied().unwrap_or(case.damping.0);
    let options = match (options.damping, ac.basis.omega2.first()) {
        (crate::dynamics::Damping::None, Some(&w2)) if zeta > 0.0 && w2 > 0.0 => DynamicsOptions {
            damping: crate::dynamics::Damping::Rayleigh {
                mass: 0.0,
                stiffness: 2.0 * zeta / w2.sqrt(),
            },
            ..options
        },
        _ => options,
    };
    let u = case.speed_m_s;
    let dt_steady = steady_dt(case, u);
    let rest = BodyMotion {
        t_s: 0.0,
        position_g: Vec3::zeros(),
        rot_g_from_b: crate::math::Mat3::identity(),
        velocity_b: Vec3::zeros(),
        omega_b: Vec3::zeros(),
    };
    let flying_s;
    let s: &Structure = if case.clamped {
        &clamped_s
    } else {
        flying_s = structure_of(case, model, None)?;
        &flying_s
    };
    // the disturbance first: a case that cannot have it fails before the solve
    let disturbance = modal_disturbance(case, tc, s, spc, rom)?;
    // the starting solution: structure state, hinge deflections, motors and thrusts, flight state
    let (state, deflection, motors, thrust, flight0, trim): (
        State,
        Vec<f64>,
        Vec<crate::aeroelastic::Motor>,
        Vec<f64>,
        FlightState,
        [f64; 3],
    ) = if case.clamped {
        let mut p = FullClamped::new(&ac, clamped_setup(case, &clamped_s))?;
        let sol = p.solve_between(0.0, 1.0, &State::reference(&clamped_s), 6, progress)?;
        (
            sol.state,
            vec![],
            vec![],
            vec![],
            FlightState::at_rest(0),
            [0.0; 3],
        )
    } else {
        let t = case.trim.as_ref().ok_or_else(|| {
            AeroelasticError::Input(
                "the case has no [trim] table: the flight starts from the trim".into(),
            )
        })?;
        let sol = full_trim_at(case, &ac, u, t.guess, progress)?;
        let setup = crate::app::full_order_run::trim_setup(case, &clamped_s, u, t.guess)?;
        let deflection = crate::aeroelastic::trim::with_elevator(
            ac.lattice.len(),
            &setup.deflection,
            &setup.elevator,
            sol.elevator_rad,
        );
        (
            sol.state,
            deflection,
            full_motors(case, &clamped_s)?,
            sol.motor_thrust_n.clone(),
            level_flight(u, sol.alpha_rad, &[]),
            [sol.alpha_rad, sol.elevator_rad, sol.thrust_n],
        )
    };
    let gravity_g = if case.gravity {
        Vec3::new(0.0, 0.0, -STANDARD_GRAVITY)
    } else {
        Vec3::zeros()
    };
    let mut flight = FullFlight::new(
        s,
        &ac.lattice,
        &ac.polars,
        ac.air,
        &motors,
        reference,
        state,
        &flight0,
        gravity_g,
        options,
    )?;
    // the steady lattice at the start, the solver left at it
    let mut solver = ac.new_solver()?;
    let m0 = BodyMotion::of(&flight0);
    let air = AircraftAir {
        before: if case.clamped { rest } else { m0 },
        after: if case.clamped { rest } else { m0 },
        wind_g: case.wind_g(),
        gusts: &[],
    };
    let s0 = flight.initial_state();
    let l0 = crate::aeroelastic::flying::FlyingStructure::lattice(&flight, &s0, &deflection, &[]);
    let panel = solver.solve_steady_start(&l0.surfaces, &air, dt_steady)?;
    let mut start = flight.start(solver.lattice(), panel, &air, deflection, thrust);
    if let Some(d) = &disturbance {
        flight.disturb(&mut start, &d.displacement, &d.velocity)?;
    }
    let start_tip_m = body_tips(case, s, &s0)
        .iter()
        .map(|t| t.deflection_m)
        .collect();
    let info = FullFlightInfo {
        reference_grid: reference_id,
        free_dofs: s.n_free(),
        start_tip_m,
        trim,
    };
    let names: Vec<&str> = ac
        .lattice
        .surfaces()
        .iter()
        .map(|c| c.spec.name.as_str())
        .collect();
    let polars = ac.polars.clone();
    let mut sim = CoupledLoop::start(
        flight,
        solver,
        start,
        case.controls.clone(),
        case.gusts.clone(),
        case.wind_g(),
        coupled_options(tc),
    )?;
    let stall_of = |l: &crate::aeroelastic::AeroLoads| stall::check(&names, &polars, &l.drag);
    let q_of = |_: &FullFlightState| Vec::new();
    let tips = |st: &FullFlightState| body_tips(case, s, st);
    let hooks = RecordHooks {
        tips: &tips,
        q: &q_of,
        stall: &stall_of,
        monitors: None,
        monitors_file: None,
    };
    let rec = record_run(case, &mut sim, &hooks, progress)?;
    Ok((rec, info))
}
