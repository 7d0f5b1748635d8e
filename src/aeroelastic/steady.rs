//! Steady aeroelastic solutions: the static aeroelastic equilibrium of a clamped wing in a uniform stream, and
//! the trim of the free aircraft in steady level flight.
//!
//! Both evaluate, at a candidate state, the steady lattice on the deformed surfaces (`aero::UvlmSolver::
//! solve_steady_start`: the wake as the time-marching solver would have shed it with step dt, so a time run can
//! continue from the solution without a transient), the viscous strip drag, thrust and gravity on every mass
//! point, and the unbalanced generalized force of the flight equations (`flight::FreeFlexibleBody::
//! unbalanced_force`; at rest in the body frame the inertial terms vanish), and drive it to zero by Newton.
//!
//! Clamped wing: unknowns q (m), residuals the elastic equations Q_p(q) - K_p(q) = 0; the clamp reaction is minus
//! the rigid part of the unbalanced force (root force and moment about the body origin).
//! Trim in level flight at speed U along -x_g: attitude R = R_y(alpha) (nose up for alpha > 0, flight-path angle
//! zero, so the pitch angle equals alpha), V_b = R^T (-U, 0, 0), Omega = 0; unknowns alpha, the elevator deflection
//! delta_e of a named set of all-moving surfaces, the thrust T (every motor T times its share) and q; residuals the
//! body-frame force along x and z, the pitching moment about y and the elastic equations. The lateral residuals
//! (Fy, Mx, Mz) are not trim equations (a symmetric aircraft has none) and are reported.

use crate::aero::UvlmSolver;
use crate::aeroelastic::AeroelasticError;
use crate::aeroelastic::air::{AircraftAir, BodyMotion};
use crate::aeroelastic::model::{AeroLoads, Aircraft};
use crate::aeroelastic::newton::{NewtonOptions, NewtonReport, Residual, Unknown, solve};
use crate::aeroelastic::surfaces::LatticeState;
use crate::flight::FlightState;
use crate::math::{UnitQuaternion, Vec3};
use crate::progress::Progress;

/// A steady evaluation: the unbalanced force and the loads behind it.
#[derive(Debug, Clone)]
pub struct SteadyPoint {
    /// The flight state (at rest in the body frame).
    pub state: FlightState,
    /// Hinge deflection of every surface [rad].
    pub deflection: Vec<f64>,
    /// Thrust of every motor [N].
    pub thrust_n: Vec<f64>,
    /// Unbalanced generalized force on w = [V, Omega, qdot] (zero at equilibrium).
    pub unbalanced: Vec<f64>,
    /// Aerodynamic loads.
    pub loads: AeroLoads,
    /// The lattice.
    pub lattice: LatticeState,
    /// Thrust forces per motor [N], `b`.
    pub thrust_force_b: Vec<Vec3>,
}

/// One steady evaluation at `state` (at rest in the body frame) with hinge deflections `deflection` [rad], motor
/// thrusts `thrust_n` [N] and a uniform wind `wind_g` [m/s] in `g` (the tunnel flow of a clamped wing, zero in free
/// flight); the steady wake is laid for time step `dt` [s].
pub fn evaluate(
    ac: &Aircraft<'_>,
    solver: &mut UvlmSolver,
    state: FlightState,
    deflection: Vec<f64>,
    thrust_n: Vec<f64>,
    wind_g: Vec3,
    dt: f64,
) -> Result<SteadyPoint, AeroelasticError> {
    let m = ac.modes();
    let lattice = ac.surfaces.state(&state.q, &vec![0.0; m], &deflection, &[]);
    let motion = BodyMotion::of(&state);
    let air = AircraftAir {
        before: motion,
        after: motion,
        wind_g,
        gusts: &[],
    };
    let panel = solver.solve_steady_start(&lattice.surfaces, &air, dt)?;
    let loads = ac.aero_loads(solver.lattice(), &lattice, panel, &air, state.t_s);
    let (thrust_force_b, qt) = ac.motors.forces(&state.q, &thrust_n);
    let applied: Vec<f64> = loads
        .generalized
        .iter()
        .zip(&qt)
        .map(|(a, b)| a + b)
        .collect();
    let (unbalanced, _) = ac.body.unbalanced_force(&state, &applied)?;
    Ok(SteadyPoint {
        state,
        deflection,
        thrust_n,
        unbalanced,
        loads,
        lattice,
        thrust_force_b,
    })
}

/// A vortex-lattice solver laid out for the surfaces of `ac` (undeformed).
pub fn new_solver(ac: &Aircraft<'_>, t0: f64) -> Result<UvlmSolver, AeroelasticError> {
    let m = ac.modes();
    let ls = ac.surfaces.state(&vec![0.0; m], &vec![0.0; m], &[], &[]);
    Ok(UvlmSolver::new(&ls.surfaces, ac.lattice_settings(), t0)?)
}

/// The clamped wing in a tunnel.
#[derive(Debug, Clone)]
pub struct ClampedSetup {
    /// Stream speed [m/s].
    pub speed_m_s: f64,
    /// Angle of attack [rad] of the stream: W = U (cos alpha, 0, sin alpha) in `b`.
    pub alpha_rad: f64,
    /// Hinge deflection of every surface [rad] (may be empty).
    pub deflection: Vec<f64>,
    /// Time step [s] the steady wake is laid for.
    pub dt_s: f64,
    /// Newton options.
    pub newton: NewtonOptions,
}

/// The static aeroelastic solution of a clamped wing.
#[derive(Debug, Clone)]
pub struct ClampedSolution {
    /// The equilibrium.
    pub point: SteadyPoint,
    /// Root force [N] and moment about the body origin [N m] the clamp supplies, `b`.
    pub root_force_b: Vec3,
    /// Root moment [N m], `b`.
    pub root_moment_b: Vec3,
    /// Newton's record.
    pub newton: NewtonReport,
    /// Wall time [s].
    pub seconds: f64,
}

/// The modal unknowns, with difference steps of 1e-4 of each mode's fitted range: the loads of a lattice on
/// deformed geometry carry rounding noise of about 1e-7 of their size (the bound-segment velocities through the
/// 1e-6 m core), so a step much smaller than that would difference noise; 1e-4 keeps both the noise and the
/// truncation error of the Jacobian near 1e-4 relative, enough for Newton's fast convergence.
fn modal_unknowns(rom: &crate::rom::model::ReducedModel) -> Vec<Unknown> {
    (0..rom.m())
        .map(|p| Unknown {
            name: format!("q{}", p + 1),
            step: 1e-4
                * rom
                    .fit
                    .q_scale
                    .get(p)
                    .copied()
                    .filter(|v| *v > 0.0)
                    .unwrap_or(1.0),
        })
        .collect()
}

/// Scales of the elastic residuals: the elastic generalized forces of the first evaluation (at least a
/// millionth of the largest), so that the tolerance is relative to the loads that deform the structure.
fn elastic_scales(first: &[f64], m: usize) -> Vec<Residual> {
    let big = first[6..6 + m].iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    (0..m)
        .map(|p| Residual {
            name: format!("elastic equation of mode {}", p + 1),
            scale: big.max(1e-300),
        })
        .collect()
}

/// Static aeroelastic equilibrium of a clamped wing (see the module docs). The solver is left at the solution.
pub fn clamped_static(
    ac: &Aircraft<'_>,
    solver: &mut UvlmSolver,
    setup: &ClampedSetup,
    progress: &dyn Progress,
) -> Result<ClampedSolution, AeroelasticError> {
    let t0 = std::time::Instant::now();
    if !ac.body.clamped {
        return Err(AeroelasticError::Input(
            "the static aeroelastic solve is for a clamped wing (set the body clamped)".into(),
        ));
    }
    let m = ac.modes();
    let wind = Vec3::new(setup.alpha_rad.cos(), 0.0, setup.alpha_rad.sin()) * setup.speed_m_s;
    let at = |q: &[f64]| {
        let mut s = FlightState::at_rest(m);
        s.q = q.to_vec();
        s
    };
    let mut eval = |q: &[f64]| {
        evaluate(
            ac,
            solver,
            at(q),
            setup.deflection.clone(),
            vec![0.0; ac.motors.len()],
            wind,
            setup.dt_s,
        )
    };
    let first = eval(&vec![0.0; m])?;
    let residuals = elastic_scales(&first.unbalanced, m);
    let mut f = |q: &[f64]| Ok(eval(q)?.unbalanced[6..].to_vec());
    let newton = solve(
        "static aeroelastic solve",
        vec![0.0; m],
        &modal_unknowns(ac.rom),
        &residuals,
        setup.newton,
        &mut f,
        progress,
    )?;
    let point = eval(&newton.x)?;
    let u = &point.unbalanced;
    Ok(ClampedSolution {
        root_force_b: -Vec3::new(u[0], u[1], u[2]),
        root_moment_b: -Vec3::new(u[3], u[4], u[5]),
        point,
        newton,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Trim of the free aircraft in steady level flight.
#[derive(Debug, Clone)]
pub struct TrimSetup {
    /// Flight speed U [m/s].
    pub speed_m_s: f64,
    /// Surfaces (indices) turned together by the elevator deflection.
    pub elevator: Vec<usize>,
    /// Fixed hinge deflection of every surface [rad] (may be empty), added to the elevator.
    pub deflection: Vec<f64>,
    /// Share of the thrust unknown per motor (T_k = share_k T); one entry per motor.
    pub thrust_share: Vec<f64>,
    /// Initial guesses: alpha [rad], elevator [rad], thrust [N].
    pub guess: [f64; 3],
    /// Time step [s] the steady wake is laid for.
    pub dt_s: f64,
    /// Newton options.
    pub newton: NewtonOptions,
}

/// The trimmed aircraft.
#[derive(Debug, Clone)]
pub struct TrimSolution {
    /// Angle of attack (= pitch angle) [rad].
    pub alpha_rad: f64,
    /// Elevator deflection [rad].
    pub elevator_rad: f64,
    /// Thrust unknown T [N] (motor k gives share_k T).
    pub thrust_n: f64,
    /// The equilibrium.
    pub point: SteadyPoint,
    /// The lateral residuals the trim does not balance: side force Fy [N], rolling and yawing moments Mx, Mz [N m]
    /// about the body origin, `b`.
    pub lateral: [f64; 3],
    /// Newton's record.
    pub newton: NewtonReport,
    /// Wall time [s].
    pub seconds: f64,
}

/// The deflections of every surface for elevator `de` [rad].
fn with_elevator(n: usize, base: &[f64], elevator: &[usize], de: f64) -> Vec<f64> {
    let mut d: Vec<f64> = (0..n)
        .map(|k| base.get(k).copied().unwrap_or(0.0))
        .collect();
    for &k in elevator {
        d[k] += de;
    }
    d
}

/// The level-flight state at speed `u` and angle of attack `alpha` [rad] with modal coordinates `q`.
pub fn level_flight(u: f64, alpha: f64, q: &[f64]) -> FlightState {
    let rot = UnitQuaternion::from_axis_angle(&Vec3::y_axis(), alpha);
    let mut s = FlightState::at_rest(q.len());
    s.rot_g_from_b = rot;
    s.velocity_b = rot.inverse() * Vec3::new(-u, 0.0, 0.0);
    s.q = q.to_vec();
    s
}

/// Trim the free aircraft (see the module docs). The solver is left at the trimmed state.
pub fn trim(
    ac: &Aircraft<'_>,
    solver: &mut UvlmSolver,
    setup: &TrimSetup,
    progress: &dyn Progress,
) -> Result<TrimSolution, AeroelasticError> {
    let t0 = std::time::Instant::now();
    let m = ac.modes();
    let ns = ac.surfaces.len();
    if ac.body.clamped {
        return Err(AeroelasticError::Input(
            "trim needs a free body, not a clamped one".into(),
        ));
    }
    if setup.elevator.is_empty() || setup.elevator.iter().any(|&k| k >= ns) {
        return Err(AeroelasticError::Input(
            "trim needs an elevator: at least one surface, by a valid index".into(),
        ));
    }
    if let Some(&k) = setup
        .elevator
        .iter()
        .find(|&&k| ac.surfaces.surfaces()[k].spec.hinge.is_none())
    {
        return Err(AeroelasticError::Input(format!(
            "elevator surface {} has no hinge",
            ac.surfaces.surfaces()[k].spec.name
        )));
    }
    if ac.motors.is_empty() || setup.thrust_share.len() != ac.motors.len() {
        return Err(AeroelasticError::Input(format!(
            "trim needs motors and one thrust share per motor ({} motors, {} shares)",
            ac.motors.len(),
            setup.thrust_share.len()
        )));
    }
    let weight = ac.body.inertia().total_mass() * ac.body.gravity_g.norm();
    if !(weight > 0.0) {
        return Err(AeroelasticError::Input(
            "trim needs mass and gravity".into(),
        ));
    }
    let chord = ac
        .surfaces
        .surfaces()
        .iter()
        .map(|s| (s.spec.trailing_edge[0] - s.spec.leading_edge[0]).norm())
        .fold(0.0_f64, f64::max);
    let mut eval = |x: &[f64]| {
        let state = level_flight(setup.speed_m_s, x[0], &x[3..]);
        let defl = with_elevator(ns, &setup.deflection, &setup.elevator, x[1]);
        let thrust = setup.thrust_share.iter().map(|s| s * x[2]).collect();
        evaluate(ac, solver, state, defl, thrust, Vec3::zeros(), setup.dt_s)
    };
    let pick = |u: &[f64]| {
        let mut r = vec![u[0], u[2], u[4]];
        r.extend_from_slice(&u[6..]);
        r
    };
    let mut x0 = vec![setup.guess[0], setup.guess[1], setup.guess[2]];
    x0.extend(std::iter::repeat_n(0.0, m));
    let first = eval(&x0)?;
    let mut residuals = vec![
        Residual {
            name: "body force Fx (thrust and drag)".into(),
            scale: weight,
        },
        Residual {
            name: "body force Fz (lift and weight)".into(),
            scale: weight,
        },
        Residual {
            name: "pitching moment My".into(),
            scale: weight * chord.max(1e-3),
        },
    ];
    residuals.extend(elastic_scales(&first.unbalanced, m));
    let mut unknowns = vec![
        Unknown {
            name: "alpha".into(),
            step: 1e-5,
        },
        Unknown {
            name: "elevator".into(),
            step: 1e-5,
        },
        Unknown {
            name: "thrust".into(),
            step: 1e-3 * weight,
        },
    ];
    unknowns.extend(modal_unknowns(ac.rom));
    let mut f = |x: &[f64]| Ok(pick(&eval(x)?.unbalanced));
    let newton = solve(
        "trim",
        x0,
        &unknowns,
        &residuals,
        setup.newton,
        &mut f,
        progress,
    )?;
    let x = newton.x.clone();
    let point = eval(&x)?;
    let u = &point.unbalanced;
    Ok(TrimSolution {
        alpha_rad: x[0],
        elevator_rad: x[1],
        thrust_n: x[2],
        lateral: [u[1], u[3], u[5]],
        point,
        newton,
        seconds: t0.elapsed().as_secs_f64(),
    })
}
