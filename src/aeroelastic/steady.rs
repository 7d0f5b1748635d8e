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
//! (Fy, Mx, Mz) are not trim equations (a symmetric aircraft has none) and are reported. The trim's solver is in
//! `aeroelastic::trim` (re-exported here); the clamped wing's continuation in the dynamic pressure is below.

use crate::aero::UvlmSolver;
use crate::aeroelastic::AeroelasticError;
use crate::aeroelastic::air::{AircraftAir, BodyMotion};
use crate::aeroelastic::continuation::{
    Condition, ContinuationOptions, Divergence, Equilibrium, PathPoint, PathSummary, Solved,
    Stiffness, follow,
};
use crate::aeroelastic::mode_labels::mode_labels;
use crate::aeroelastic::model::{AeroLoads, Aircraft};
use crate::aeroelastic::newton::{
    NewtonOptions, NewtonReport, Residual, Unknown, jacobian, solve_from,
};
use crate::aeroelastic::surfaces::LatticeState;
use crate::flight::FlightState;
use crate::math::Vec3;
use crate::progress::Progress;
use faer::Mat;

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

/// The tunnel stream [m/s] in `g` (= `b` of the clamped wing) of speed `speed` [m/s] at angle of attack `alpha`
/// [rad]: U (cos alpha, 0, sin alpha).
pub fn tunnel_wind(alpha_rad: f64, speed: f64) -> Vec3 {
    Vec3::new(alpha_rad.cos(), 0.0, alpha_rad.sin()) * speed
}

/// The clamped wing in a tunnel.
#[derive(Debug, Clone)]
pub struct ClampedSetup {
    /// Stream speed [m/s] of the target.
    pub speed_m_s: f64,
    /// Angle of attack [rad] of the stream: W = U (cos alpha, 0, sin alpha) in `b`.
    pub alpha_rad: f64,
    /// Hinge deflection of every surface [rad] (may be empty).
    pub deflection: Vec<f64>,
    /// Time step [s] the steady wake is laid for at the target speed (at a lower speed of the path the step grows
    /// in proportion, so the wake keeps its geometry).
    pub dt_s: f64,
    /// Newton options (per continuation step).
    pub newton: NewtonOptions,
    /// The continuation in dynamic pressure from zero to the target.
    pub continuation: ContinuationOptions,
    /// Tip grids (indices into the ROM's grids) reported along the path.
    pub tips: Vec<usize>,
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
    /// Newton's record of the last continuation step.
    pub newton: NewtonReport,
    /// The continuation path, the target last.
    pub path: Vec<PathPoint>,
    /// Continuation steps cut back.
    pub cutbacks: usize,
    /// Set when the solution lies past static divergence (returned only when asked for, labelled so).
    pub unstable: Option<Divergence>,
    /// Wall time [s].
    pub seconds: f64,
}

/// The modal unknowns, with difference steps of 1e-4 of each mode's fitted range: the loads of a lattice on
/// deformed geometry carry rounding noise of about 1e-7 of their size (the bound-segment velocities through the
/// 1e-6 m core), so a step much smaller than that would difference noise; 1e-4 keeps both the noise and the
/// truncation error of the Jacobian near 1e-4 relative, enough for Newton's fast convergence.
pub(crate) fn modal_unknowns(rom: &crate::rom::model::ReducedModel) -> Vec<Unknown> {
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

/// Scales of the elastic residuals: the elastic generalized forces of an evaluation at q = 0 (at least a
/// millionth of the largest), so that the tolerance is relative to the loads that deform the structure; each
/// named by the physical motion of its mode.
pub(crate) fn elastic_scales(first: &[f64], labels: &[String]) -> Vec<Residual> {
    let m = labels.len();
    let big = first[6..6 + m].iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    labels
        .iter()
        .map(|l| Residual {
            name: format!("elastic equation of {l}"),
            scale: big.max(1e-300),
        })
        .collect()
}

/// The largest chord of the surfaces [m]: the length that weighs a rotation against a translation.
pub(crate) fn largest_chord(ac: &Aircraft<'_>) -> f64 {
    ac.surfaces
        .surfaces()
        .iter()
        .map(|s| (s.spec.trailing_edge[0] - s.spec.leading_edge[0]).norm())
        .fold(0.0_f64, f64::max)
}

/// The normalized aeroelastic stiffness N = L^-1 K_ae L^-T of the elastic coordinates, with K_ae = -dr/dq from the
/// Jacobian `jac` of the elastic residuals r = Q - K (rows `rows`, columns `cols`) and L L^T the symmetric part of
/// the structure's own tangent `structural` (normalized by omega, m x m): the identity without air at every
/// deformed state, singular exactly where K_ae is (static divergence). When the structure's tangent is not
/// positive definite (its own instability, reported apart) the modal stiffnesses omega^2 normalize instead.
pub(crate) fn normalized_stiffness(
    rom: &crate::rom::model::ReducedModel,
    jac: &Mat<f64>,
    rows: std::ops::Range<usize>,
    cols: std::ops::Range<usize>,
    structural: &Stiffness,
    labels: &[String],
) -> Stiffness {
    let m = rom.m();
    let kae = nalgebra::DMatrix::from_fn(m, m, |i, j| -jac[(rows.start + i, cols.start + j)]);
    let w: Vec<f64> = rom.modes.iter().map(|md| md.omega2.sqrt()).collect();
    let ks = nalgebra::DMatrix::from_fn(m, m, |i, j| {
        0.5 * (structural.matrix[(i, j)] + structural.matrix[(j, i)]) * w[i] * w[j]
    });
    let by_structure = ks.cholesky().and_then(|c| {
        let l = c.l();
        let x = l.solve_lower_triangular(&kae)?;
        let n = l.solve_lower_triangular(&x.transpose())?;
        Some(n.transpose())
    });
    let matrix = match by_structure {
        Some(n) => Mat::from_fn(m, m, |i, j| n[(i, j)]),
        None => Mat::from_fn(m, m, |i, j| kae[(i, j)] / (w[i] * w[j])),
    };
    Stiffness {
        matrix,
        coordinates: labels.to_vec(),
    }
}

/// The structure's own tangent Omega^-1 dK/dq Omega^-1 at q (the ROM's elastic force in the body's form): the
/// identity at q = 0.
pub(crate) fn structural_stiffness(ac: &Aircraft<'_>, q: &[f64], labels: &[String]) -> Stiffness {
    let m = q.len();
    let (_, k) = ac.rom.elastic_force(q, ac.body.form);
    let w: Vec<f64> = ac.rom.modes.iter().map(|md| md.omega2.sqrt()).collect();
    Stiffness {
        matrix: Mat::from_fn(m, m, |i, j| k[i * m + j] / (w[i] * w[j])),
        coordinates: labels.to_vec(),
    }
}

/// What a path reports at a steady point: the tips' vertical deflection and twist (y component of the rotation
/// vector) from the ROM field, the lift normal to the air velocity `air_b` at the origin (in the x-z plane), and
/// the bending moment about x of the loads on the side y > 0 (aerodynamic corner forces of the real surfaces,
/// gravity `gravity_b` on the mass points at their deformed positions, thrust) about the body origin: for a half
/// wing clamped at y = 0, minus the clamp's rolling moment.
pub(crate) fn path_summary(
    ac: &Aircraft<'_>,
    p: &SteadyPoint,
    tips: &[usize],
    air_b: Vec3,
    gravity_b: Vec3,
) -> PathSummary {
    let rom = ac.rom;
    let u = rom.displacement(&p.state.q);
    let mut tip_deflection_m = Vec::with_capacity(tips.len());
    let mut tip_twist_deg = Vec::with_capacity(tips.len());
    for &g in tips {
        let (t, r) = rom.grid_state(&u, g);
        tip_deflection_m.push(t.z);
        tip_twist_deg.push(r.y.to_degrees());
    }
    let d = air_b.normalize();
    let lift_dir = d.cross(&Vec3::y()).normalize();
    let force = p.loads.force_inviscid_b + p.loads.force_viscous_b;
    let mut bending = 0.0;
    let mut at = 0;
    for g in p.lattice.surfaces.surfaces.iter().take(ac.surfaces.len()) {
        for (x, f) in g.corners.iter().zip(&p.loads.corner_force[at..]) {
            if x.y > 0.0 {
                bending += x.cross(f).x;
            }
        }
        at += g.corners.len();
    }
    for (k, mp) in rom.mass_points.iter().enumerate() {
        let r = rom.mass_point_row(k);
        let x = Vec3::new(mp.x[0] + u[r], mp.x[1] + u[r + 1], mp.x[2] + u[r + 2]);
        if x.y > 0.0 {
            bending += x.cross(&(gravity_b * mp.mass)).x;
        }
    }
    for (x, f) in ac
        .motors
        .positions(&p.state.q)
        .iter()
        .zip(&p.thrust_force_b)
    {
        if x.y > 0.0 {
            bending += x.cross(f).x;
        }
    }
    PathSummary {
        tip_deflection_m,
        tip_twist_deg,
        lift_n: force.dot(&lift_dir),
        root_bending_n_m: bending,
    }
}

/// The secant predictor of unknowns in a vector: `newer + ratio (newer - older)`.
pub(crate) fn secant(older: &[f64], newer: &[f64], ratio: f64) -> Vec<f64> {
    newer
        .iter()
        .zip(older)
        .map(|(n, o)| n + ratio * (n - o))
        .collect()
}

/// The clamped wing along the dynamic pressure: lambda q_target, speed sqrt(lambda) U.
struct ClampedPath<'a, 'r> {
    ac: &'a Aircraft<'r>,
    solver: &'a mut UvlmSolver,
    setup: &'a ClampedSetup,
    unknowns: Vec<Unknown>,
    labels: Vec<String>,
    /// The Jacobian of the last converged point, the first estimate of the next step's Newton.
    jacobian: Option<Mat<f64>>,
    /// Newton's record and the steady point of the last converged step.
    last: Option<(NewtonReport, SteadyPoint)>,
}

impl ClampedPath<'_, '_> {
    fn speed(&self, lambda: f64) -> f64 {
        self.setup.speed_m_s * lambda.max(0.0).sqrt()
    }

    fn wind(&self, speed: f64) -> Vec3 {
        tunnel_wind(self.setup.alpha_rad, speed)
    }
}

impl Equilibrium for ClampedPath<'_, '_> {
    type State = Vec<f64>;

    fn condition(&self, lambda: f64) -> Condition {
        let u = self.speed(lambda);
        Condition {
            lambda,
            speed_m_s: u,
            dynamic_pressure_pa: 0.5 * self.ac.air.density_kg_m3 * u * u,
            load_factor: 1.0,
        }
    }

    fn unloaded(&self) -> Vec<f64> {
        vec![0.0; self.ac.modes()]
    }

    fn extrapolate(&self, older: &Vec<f64>, newer: &Vec<f64>, ratio: f64) -> Vec<f64> {
        secant(older, newer, ratio)
    }

    fn solve(
        &mut self,
        lambda: f64,
        guess: &Vec<f64>,
        progress: &dyn Progress,
    ) -> Result<Solved<Vec<f64>>, AeroelasticError> {
        let m = self.ac.modes();
        let speed = self.speed(lambda);
        let wind = self.wind(speed);
        let dt = self.setup.dt_s * self.setup.speed_m_s / speed;
        let (ac, setup) = (self.ac, self.setup);
        let solver = &mut *self.solver;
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
                dt,
            )
        };
        let first = eval(&vec![0.0; m])?;
        let residuals = elastic_scales(&first.unbalanced, &self.labels);
        let mut f = |q: &[f64]| Ok(eval(q)?.unbalanced[6..].to_vec());
        let newton = solve_from(
            "static aeroelastic solve",
            guess.clone(),
            &self.unknowns,
            &residuals,
            setup.newton,
            self.jacobian.as_ref(),
            &mut f,
            progress,
        )?;
        let jac = jacobian(&newton.x, &newton.residual, &self.unknowns, &mut f)?;
        let point = eval(&newton.x)?;
        let structural = structural_stiffness(ac, &newton.x, &self.labels);
        let stiffness = normalized_stiffness(ac.rom, &jac, 0..m, 0..m, &structural, &self.labels);
        let structural = Some(structural);
        let summary = path_summary(ac, &point, &setup.tips, wind, ac.body.gravity_g);
        let evaluations = newton.evaluations + m + 2;
        let iterations = newton.iterations;
        self.jacobian = Some(jac);
        let q = newton.x.clone();
        self.last = Some((newton, point));
        Ok(Solved {
            state: q,
            iterations,
            evaluations,
            stiffness,
            structural,
            summary,
        })
    }
}

/// Static aeroelastic equilibrium of a clamped wing (see the module docs), by continuation in the dynamic
/// pressure from zero to the target (`continuation`): a static divergence on the way is named
/// ([`AeroelasticError::StaticDivergence`]), never passed silently. The solver is left at the solution.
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
    if !(setup.speed_m_s > 0.0) {
        return Err(AeroelasticError::Input(format!(
            "the stream speed must be positive, not {}",
            setup.speed_m_s
        )));
    }
    let mut problem = ClampedPath {
        ac,
        solver,
        setup,
        unknowns: modal_unknowns(ac.rom),
        labels: mode_labels(ac.rom, largest_chord(ac)),
        jacobian: None,
        last: None,
    };
    let path = follow(&mut problem, setup.continuation, progress)?;
    let (newton, point) = problem
        .last
        .take()
        .ok_or_else(|| AeroelasticError::Input("the continuation took no step".into()))?;
    let u = &point.unbalanced;
    Ok(ClampedSolution {
        root_force_b: -Vec3::new(u[0], u[1], u[2]),
        root_moment_b: -Vec3::new(u[3], u[4], u[5]),
        point,
        newton,
        path: path.points,
        cutbacks: path.cutbacks,
        unstable: path.unstable,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

pub use crate::aeroelastic::trim::{TrimSetup, TrimSolution, level_flight, trim};
