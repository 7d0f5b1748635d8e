//! The trim of the free aircraft in steady level flight on the full-order structure: the deck's corotational
//! finite-element structure held at its reference grid (the SPC set the ROM's modes are clamped by, so the body
//! frame `b` is the same), the steady lattice riding on it, in the conventions of the ROM's trim
//! (`aeroelastic::trim`, `aeroelastic::steady`) so that the two compare term by term:
//!
//! * attitude R = R_y(alpha), flight-path angle zero (pitch = alpha), the body moving at V_b = R^T (-U, 0, 0) with
//!   no wind ([`crate::aeroelastic::trim::level_flight`]), so the air comes at U (cos alpha, 0, sin alpha) in `b`;
//! * gravity R^T (0, 0, -g) = g (sin alpha, 0, -cos alpha) in `b`, turning with alpha, a dead load on the lumped
//!   masses of the structure (each carrying grid's mass at its centre of mass, `statics::PreparedLoads`);
//! * thrust T share_k per motor, a follower force T share_k R_m d0 at x_m + u_m + R_m (p - x_m) on the grid m that
//!   carries the motor's grid (the motor's grid itself, or its RBE2 master): the ROM's `aeroelastic::thrust`;
//! * the elevator deflection added to the hinge deflection of its surfaces.
//!
//! Unknowns: the free DOFs u of the structure and p = (alpha, elevator, T). Residuals: the elastic equations
//! r = f_int(u) - lambda f_ext(u, p) on the free DOFs (f_ext = aerodynamic + gravity + thrust loads) and the three
//! reactions of the reference grid, c = the net external force Fx, Fz and pitching moment My about the body origin,
//! all loads at the deformed positions, unscaled (the ROM's body-force and pitching-moment residuals). At lambda =
//! 0 the structure stays undeformed and the trim is the rigid aircraft's; at lambda = 1 the flexible aircraft's.
//! [`full_trim`] solves the rigid trim first (lambda = 0, from the setup's guess) and starts the continuation
//! (`continuation::follow` with [`ContinuationOptions::trim`]: the target first, cut back toward the rigid trim
//! where Newton fails, as the ROM's trim does) from its alpha, elevator and thrust: on the X-HALE the difference
//! Jacobian at alpha = elevator = 0 is 200 times the one a step away (the lift), and the first flexible step from
//! there diverges.
//!
//! Newton: the bordered system
//!   [ A  B ] [du]     [r]       A = K_T - lambda F_q W^T (the clamped solve's Woodbury matrix, W = M Phi),
//!   [ C  D ] [dp] = - [c],      B = dr/dp, D = dc/dp (3 columns by forward differences of the residuals),
//!                               C = C_q W^T (C_q = dc/dq along the m modes, from the F_q difference solves),
//! solved with one sparse factorization of K_T on the columns [-r | F_q | B]: A^-1 v = z + Y S^-1 W^T z with
//! z = K_T^-1 v, Y = K_T^-1 lambda F_q, S = I - W^T Y; then the 3 x 3 Schur complement D - C A^-1 B gives dp and
//! du = A^-1 (-r) - A^-1 B dp. The aerodynamic stiffness and the reactions' dependence on u outside the modal basis
//! are left out of the Jacobian (they converge as a fixed point, as in the clamped solve: on the X-HALE at 16 m/s
//! by about 0.3 per iteration with 12 modes, 0.64 with 6, so give it 12 or more). Full steps, halved only
//! when a beam fails. Converged when |r| <= tolerance |f_ext| (or |r| stalls below the beams' rounding floor) and
//! every trim residual is below `trim_tolerance` of its scale (weight, weight x largest chord).
//! Frames: body `b` = the deck's basic frame; SI units, radians.

use super::aircraft::{FullOrderAircraft, FullPoint};
use crate::aero::UvlmSolver;
use crate::aeroelastic::AeroelasticError;
use crate::aeroelastic::Motor;
use crate::aeroelastic::air::{AircraftAir, BodyMotion};
use crate::aeroelastic::continuation::{
    Condition, ContinuationOptions, Divergence, Equilibrium, PathPoint, PathSummary, Solved,
    Stiffness, follow,
};
use crate::aeroelastic::newton::Residual;
use crate::aeroelastic::trim::{check_elevator, level_flight, trim_residuals, with_elevator};
use crate::math::Vec3;
use crate::math::rotation::rotvec_from_quat;
use crate::model::NodeIndex;
use crate::model::loads::LoadCase;
use crate::progress::Progress;
use crate::statics::{
    Evaluation, LoadBehaviour, PointLoad, PreparedLoads, State, System, TangentSolver,
};
use faer::Mat;
use faer::linalg::solvers::Solve;

/// Trim of the free aircraft in steady level flight, full order.
#[derive(Debug, Clone)]
pub struct FullTrimSetup {
    /// Flight speed U [m/s].
    pub speed_m_s: f64,
    /// Surfaces (indices into the lattice's surfaces) turned together by the elevator deflection.
    pub elevator: Vec<usize>,
    /// Fixed hinge deflection of every surface [rad] (may be empty), added to the elevator.
    pub deflection: Vec<f64>,
    /// The motors; [`Motor::grid`] indexes the structure model's grids (`model.grids`).
    pub motors: Vec<Motor>,
    /// Share of the thrust unknown per motor (T_k = share_k T); one entry per motor.
    pub thrust_share: Vec<f64>,
    /// Initial guesses: alpha [rad], elevator [rad], thrust [N].
    pub guess: [f64; 3],
    /// Time step [s] the steady wake is laid for.
    pub dt_s: f64,
    /// Elastic equations converged when |r| <= tolerance |f_ext| (free DOFs).
    pub tolerance: f64,
    /// Trim residuals converged when each is below this fraction of its scale (weight; weight x largest chord).
    pub trim_tolerance: f64,
    /// Newton iterations allowed per continuation step.
    pub max_iterations: usize,
    /// The continuation in the load factor on the elastic equations, from the rigid aircraft to the flexible.
    pub continuation: ContinuationOptions,
    /// Tip grids (indices into the model's grids) reported along the path.
    pub tips: Vec<usize>,
}

/// The unknowns of the full-order trim: the structural state and (alpha [rad], elevator [rad], thrust [N]).
#[derive(Debug, Clone)]
pub struct FullTrimState {
    /// The structural state (relative to the reference grid, `b`).
    pub structure: State,
    /// alpha [rad], elevator [rad], thrust unknown T [N].
    pub trim: [f64; 3],
}

/// Newton's record of one full-order trim solve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FullTrimNewtonReport {
    /// Newton iterations (steps).
    pub iterations: usize,
    /// Lattice solves, the difference columns included.
    pub evaluations: usize,
    /// |r| / |f_ext| of the elastic equations at the start of each iteration, then at the solution.
    pub elastic_history: Vec<f64>,
    /// Largest scaled trim residual at the start of each iteration, then at the solution.
    pub trim_history: Vec<f64>,
}

/// The trimmed aircraft, full order.
#[derive(Debug, Clone)]
pub struct FullTrimSolution {
    /// Angle of attack (= pitch angle) [rad].
    pub alpha_rad: f64,
    /// Elevator deflection [rad].
    pub elevator_rad: f64,
    /// Thrust unknown T [N] (motor k gives share_k T).
    pub thrust_n: f64,
    /// Thrust of every motor [N].
    pub motor_thrust_n: Vec<f64>,
    /// The structural state.
    pub state: State,
    /// The lattice and its loads there.
    pub point: FullPoint,
    /// The trim residuals left: Fx, Fz [N], My [N m] about the body origin, `b`.
    pub residual: [f64; 3],
    /// The lateral residuals the trim does not balance: Fy [N], Mx, Mz [N m] about the body origin, `b`.
    pub lateral: [f64; 3],
    /// Total mass of the structure [kg].
    pub mass_kg: f64,
    /// What the path reports at the solution.
    pub summary: PathSummary,
    /// Newton's record of the last continuation step.
    pub newton: FullTrimNewtonReport,
    /// The continuation path, the target last.
    pub path: Vec<PathPoint>,
    /// Continuation steps cut back.
    pub cutbacks: usize,
    /// Set when the trim lies past the elastic static divergence (returned only when asked for).
    pub unstable: Option<Divergence>,
    /// Wall time [s].
    pub seconds: f64,
}

/// One evaluation of the trim's residuals.
struct TrimEval {
    point: FullPoint,
    /// r = f_int - lambda f_ext over the free DOFs.
    r: Vec<f64>,
    /// |lambda f_ext| over the free DOFs.
    scale: f64,
    /// Net external force [N] and moment about the body origin [N m], `b` (full loads, not scaled by lambda).
    force: Vec3,
    moment: Vec3,
}

impl TrimEval {
    /// The trim residuals Fx, Fz, My.
    fn c(&self) -> [f64; 3] {
        [self.force.x, self.force.z, self.moment.y]
    }
}

/// The full-order trim as a problem of the continuation (see the module docs).
pub struct FullTrim<'a, 's, 'm> {
    ac: &'a FullOrderAircraft<'s, 'm>,
    setup: FullTrimSetup,
    system: System<'s, 'm>,
    tangent: TangentSolver,
    ev: Evaluation,
    /// Scratch of the difference evaluations (keeps `ev`'s tangent).
    aux: Evaluation,
    uvlm: UvlmSolver,
    /// Gravity loads: the first `masses.len()` of the system's loads, mass [kg] of each.
    masses: Vec<f64>,
    /// Unit thrust direction of each motor in the undeformed body frame (its loads follow the gravity loads).
    directions: Vec<Vec3>,
    /// |g| [m/s^2].
    g: f64,
    weight: f64,
    residuals: Vec<Residual>,
    last: Option<FullTrimSolve>,
}

/// One converged solve at a lambda.
struct FullTrimSolve {
    state: FullTrimState,
    point: FullPoint,
    force: Vec3,
    moment: Vec3,
    stiffness: Mat<f64>,
    newton: FullTrimNewtonReport,
    summary: PathSummary,
}

/// Largest step halvings when a beam fails along a step.
const HALVINGS: usize = 6;

impl<'a, 's, 'm> FullTrim<'a, 's, 'm> {
    /// The trim of `setup` on `ac` (the structure clamped at its reference grid; `ac.gravity_b` gives |g|, its
    /// direction turns with alpha).
    pub fn new(
        ac: &'a FullOrderAircraft<'s, 'm>,
        setup: FullTrimSetup,
    ) -> Result<Self, AeroelasticError> {
        ac.check()?;
        let input = |m: String| Err(AeroelasticError::Input(m));
        if !(setup.speed_m_s > 0.0
            && setup.dt_s > 0.0
            && setup.tolerance > 0.0
            && setup.trim_tolerance > 0.0)
        {
            return input(format!(
                "full-order trim: speed {} m/s, time step {} s and tolerances {}, {} must be positive",
                setup.speed_m_s, setup.dt_s, setup.tolerance, setup.trim_tolerance
            ));
        }
        check_elevator(ac.lattice.surfaces(), &setup.elevator)?;
        if setup.motors.is_empty() || setup.thrust_share.len() != setup.motors.len() {
            return input(format!(
                "trim needs motors and one thrust share per motor ({} motors, {} shares)",
                setup.motors.len(),
                setup.thrust_share.len()
            ));
        }
        let s = ac.structure;
        let structure = |m: String| AeroelasticError::Structure {
            what: "full-order trim".into(),
            message: m,
        };
        // the lumped masses under unit gravity along -z: force = -mass z
        let unit = LoadCase {
            nodal: vec![],
            gravity: Vec3::new(0.0, 0.0, -1.0),
        };
        let mut loads = PreparedLoads::new(s, &unit, LoadBehaviour::Dead);
        let masses: Vec<f64> = loads.loads.iter().map(|l| -l.force.z).collect();
        let mut directions = Vec::with_capacity(setup.motors.len());
        for mo in &setup.motors {
            if mo.grid >= s.model.grids.len() {
                return input(format!(
                    "motor {}: grid index {} is not in the model",
                    mo.name, mo.grid
                ));
            }
            if !(mo.direction.norm() > 0.0) {
                return input(format!("motor {}: zero thrust direction", mo.name));
            }
            let (c, _) = s.carried(NodeIndex(mo.grid));
            loads.loads.push(PointLoad {
                node: c.0,
                arm: mo.point_m - s.model.grids[c.0].x,
                force: Vec3::zeros(),
                moment: Vec3::zeros(),
                follower: true,
            });
            directions.push(mo.direction.normalize());
        }
        let g = ac.gravity_b.norm();
        let weight = masses.iter().sum::<f64>() * g;
        if !(weight > 0.0) {
            return input("trim needs mass and gravity".into());
        }
        let chord = ac
            .lattice
            .surfaces()
            .iter()
            .map(|c| (c.spec.trailing_edge[0] - c.spec.leading_edge[0]).norm())
            .fold(0.0_f64, f64::max);
        let system = System::new(s, loads).map_err(|e| structure(e.to_string()))?;
        let tangent = TangentSolver::new(&system).map_err(|e| structure(e.to_string()))?;
        let uvlm = ac.new_solver()?;
        Ok(Self {
            ac,
            setup,
            system,
            tangent,
            ev: Evaluation::default(),
            aux: Evaluation::default(),
            uvlm,
            masses,
            directions,
            g,
            weight,
            residuals: trim_residuals(weight, chord),
            last: None,
        })
    }

    /// The setup.
    pub fn setup(&self) -> &FullTrimSetup {
        &self.setup
    }

    /// Total mass of the structure [kg].
    pub fn mass_kg(&self) -> f64 {
        self.masses.iter().sum()
    }

    /// Weight [N].
    pub fn weight_n(&self) -> f64 {
        self.weight
    }

    /// Gravity [m/s^2] in `b` at angle of attack `alpha` [rad]: R_y(alpha)^T (0, 0, -g).
    pub fn gravity_b(&self, alpha: f64) -> Vec3 {
        Vec3::new(alpha.sin(), 0.0, -alpha.cos()) * self.g
    }

    /// Set the gravity and thrust loads of the system for the trim unknowns `p`.
    fn set_loads(&mut self, p: &[f64; 3]) {
        let gb = self.gravity_b(p[0]);
        let nm = self.masses.len();
        for (l, m) in self.system.loads.loads[..nm].iter_mut().zip(&self.masses) {
            l.force = gb * *m;
        }
        for ((l, d), sh) in self.system.loads.loads[nm..]
            .iter_mut()
            .zip(&self.directions)
            .zip(&self.setup.thrust_share)
        {
            l.force = d * (sh * p[2]);
        }
    }

    /// The steady lattice at `state` for the trim unknowns `p` (the ROM trim's air: the body in level flight).
    fn aero(&mut self, state: &State, p: &[f64; 3]) -> Result<FullPoint, AeroelasticError> {
        let u = self.setup.speed_m_s;
        let motion = BodyMotion::of(&level_flight(u, p[0], &[]));
        let air = AircraftAir {
            before: motion,
            after: motion,
            wind_g: Vec3::zeros(),
            gusts: &[],
        };
        let defl = with_elevator(
            self.ac.lattice.len(),
            &self.setup.deflection,
            &self.setup.elevator,
            p[1],
        );
        self.ac
            .evaluate(&mut self.uvlm, state, &defl, &air, self.setup.dt_s)
    }

    /// The net force and moment about the body origin [N, N m, `b`] of the system's loads (gravity, thrust) at
    /// `state`, full (load factor 1).
    fn structural_resultant(&self, state: &State) -> (Vec3, Vec3) {
        let s = self.ac.structure;
        let (mut f, mut mo) = (Vec3::zeros(), Vec3::zeros());
        for l in &self.system.loads.loads {
            let n = &state.nodes[l.node];
            let x = s.model.grids[l.node].x + n.translation + n.rotation * l.arm;
            let force = if l.follower {
                n.rotation * l.force
            } else {
                l.force
            };
            f += force;
            mo += x.cross(&force) + l.moment;
        }
        (f, mo)
    }

    /// Residuals at `state`, `p`, load factor `lambda`, with the lattice `point` there (the system's loads set for
    /// `p`); the structure evaluated into `ev` (`main`) or the scratch.
    fn residual(
        &mut self,
        state: &State,
        lambda: f64,
        point: FullPoint,
        main: bool,
    ) -> Result<TrimEval, AeroelasticError> {
        let ev = if main { &mut self.ev } else { &mut self.aux };
        self.system
            .evaluate(state, lambda, ev)
            .map_err(|e| AeroelasticError::Structure {
                what: "corotational beams".into(),
                message: e.to_string(),
            })?;
        let r: Vec<f64> = ev
            .residual
            .iter()
            .zip(&point.nodal)
            .map(|(a, b)| a - lambda * b)
            .collect();
        let fa2: f64 = point.nodal.iter().map(|v| (lambda * v).powi(2)).sum();
        let scale = (fa2 + ev.load_norm.powi(2)).sqrt();
        let (fs, ms) = self.structural_resultant(state);
        Ok(TrimEval {
            force: fs + point.force_inviscid_b + point.force_viscous_b,
            moment: ms + point.moment_b,
            point,
            r,
            scale,
        })
    }

    /// Lattice and residuals at (`state`, `p`) (see [`FullTrim::residual`]).
    fn eval(
        &mut self,
        state: &State,
        p: &[f64; 3],
        lambda: f64,
        main: bool,
    ) -> Result<TrimEval, AeroelasticError> {
        self.set_loads(p);
        let point = self.aero(state, p)?;
        self.residual(state, lambda, point, main)
    }

    /// The largest trim residual over its scale.
    fn trim_norm(&self, c: &[f64; 3]) -> f64 {
        c.iter()
            .zip(&self.residuals)
            .map(|(v, r)| (v / r.scale).abs())
            .fold(0.0, f64::max)
    }

    /// Solve at load factor `lambda` from `guess` (see the module docs).
    pub fn solve_at(
        &mut self,
        lambda: f64,
        guess: &FullTrimState,
        progress: &dyn Progress,
    ) -> Result<FullTrimSolution, AeroelasticError> {
        let t0 = std::time::Instant::now();
        let sol = self.newton(lambda, guess, progress)?;
        let (force, moment) = (sol.force, sol.moment);
        let p = sol.state.trim;
        let out = FullTrimSolution {
            alpha_rad: p[0],
            elevator_rad: p[1],
            thrust_n: p[2],
            motor_thrust_n: self.setup.thrust_share.iter().map(|s| s * p[2]).collect(),
            state: sol.state.structure.clone(),
            point: sol.point.clone(),
            residual: [force.x, force.z, moment.y],
            lateral: [force.y, moment.x, moment.z],
            mass_kg: self.mass_kg(),
            summary: sol.summary.clone(),
            newton: sol.newton.clone(),
            path: vec![],
            cutbacks: 0,
            unstable: None,
            seconds: t0.elapsed().as_secs_f64(),
        };
        self.last = Some(sol);
        Ok(out)
    }

    fn newton(
        &mut self,
        lambda: f64,
        guess: &FullTrimState,
        progress: &dyn Progress,
    ) -> Result<FullTrimSolve, AeroelasticError> {
        let s = self.ac.structure;
        let n = s.n_free();
        let m = self.ac.basis.len();
        let tol = self.setup.tolerance;
        let ttol = self.setup.trim_tolerance;
        let length = self.system.length;
        // difference steps of the trim unknowns: those of the ROM's trim
        let hp = [1e-5, 1e-5, 1e-3 * self.weight];
        progress.set_length(self.setup.max_iterations as u64);
        let mut state = guess.structure.clone();
        let mut p = guess.trim;
        let mut e = self.eval(&state, &p, lambda, true)?;
        let mut evaluations = 1;
        let (mut eh, mut th) = (Vec::new(), Vec::new());
        let mut it = 0;
        let fail = |it: usize, worst: String, residual: f64| AeroelasticError::DidNotConverge {
            problem: "full-order trim",
            iterations: it,
            worst,
            residual,
            tolerance: tol,
        };
        loop {
            let norm = e.r.iter().map(|v| v * v).sum::<f64>().sqrt();
            let rel = if e.scale > 0.0 { norm / e.scale } else { norm };
            let c = e.c();
            let trel = self.trim_norm(&c);
            eh.push(rel);
            th.push(trel);
            // the trim columns B, D: differences in p at the current state (the lattice only for alpha and elevator)
            let mut b = vec![0.0; 3 * n];
            let mut d = Mat::<f64>::zeros(3, 3);
            for k in 0..3 {
                let mut pk = p;
                pk[k] += hp[k];
                let ek = if k < 2 {
                    evaluations += 1;
                    self.eval(&state, &pk, lambda, false)?
                } else {
                    self.set_loads(&pk);
                    self.residual(&state, lambda, e.point.clone(), false)?
                };
                for i in 0..n {
                    b[k * n + i] = (ek.r[i] - e.r[i]) / hp[k];
                }
                let ck = ek.c();
                for a in 0..3 {
                    d[(a, k)] = (ck[a] - c[a]) / hp[k];
                }
            }
            self.set_loads(&p);
            // F_q and C_q by differences along the modes
            let mut fq = vec![0.0; n * m];
            let mut cq = Mat::<f64>::zeros(3, m);
            // (at lambda = 0 the structure carries no load: the columns do not enter the step)
            for j in (0..m).filter(|_| lambda > 0.0) {
                let h = self.ac.basis.steps[j];
                let mut sj = state.clone();
                sj.apply_increment(s, &self.ac.basis.mode(j, h), length);
                let pj = self.aero(&sj, &p)?;
                evaluations += 1;
                for i in 0..n {
                    fq[j * n + i] = lambda * (pj.nodal[i] - e.point.nodal[i]) / h;
                }
                let (fs, ms) = self.structural_resultant(&sj);
                let f = fs + pj.force_inviscid_b + pj.force_viscous_b;
                let mo = ms + pj.moment_b;
                let cj = [f.x, f.z, mo.y];
                for a in 0..3 {
                    cq[(a, j)] = (cj[a] - c[a]) / h;
                }
            }
            // K_T^-1 [-r | F_q | B], one factorization (ev holds the tangent at the iterate)
            let mut rhs = Vec::with_capacity(n * (m + 4));
            rhs.extend(e.r.iter().map(|v| -v));
            rhs.extend_from_slice(&fq);
            rhs.extend_from_slice(&b);
            if !self
                .tangent
                .solve_columns(&self.system, &self.ev, &mut rhs, m + 4)
            {
                return Err(AeroelasticError::Singular {
                    problem: "full-order trim",
                    iteration: it,
                });
            }
            let ms = &self.ac.basis.mass_shapes;
            let wt = |col: usize| -> faer::Col<f64> {
                faer::Col::from_fn(m, |a| {
                    (0..n).map(|i| ms[(i, a)] * rhs[col * n + i]).sum::<f64>()
                })
            };
            let mut sm = Mat::<f64>::identity(m, m);
            for bb in 0..m {
                let w = wt(1 + bb);
                for a in 0..m {
                    sm[(a, bb)] -= w[a];
                }
            }
            let stalled = eh.len() >= 2 && rel > 0.5 * eh[eh.len() - 2];
            let elastic_done = rel <= tol || (stalled && norm <= self.system.residual_floor);
            if elastic_done && trel <= ttol {
                let summary = self.summary(&state, &e.point, p[0]);
                return Ok(FullTrimSolve {
                    state: FullTrimState {
                        structure: state,
                        trim: p,
                    },
                    point: e.point,
                    force: e.force,
                    moment: e.moment,
                    stiffness: sm,
                    newton: FullTrimNewtonReport {
                        iterations: it,
                        evaluations,
                        elastic_history: eh,
                        trim_history: th,
                    },
                    summary,
                });
            }
            if it == self.setup.max_iterations || !(rel.is_finite() && trel.is_finite()) {
                return Err(fail(
                    it,
                    format!(
                        "elastic equations |r| / |f_ext| {rel:.3e}, trim residuals {trel:.3e} of their scales"
                    ),
                    rel.max(trel),
                ));
            }
            let lu = sm.partial_piv_lu();
            // A^-1 v for the K_T^-1 column `col`: z + Y S^-1 W^T z
            let a_inv = |col: usize| -> Vec<f64> {
                let a = lu.solve(&wt(col));
                (0..n)
                    .map(|i| {
                        rhs[col * n + i]
                            + (0..m).map(|bb| rhs[(1 + bb) * n + i] * a[bb]).sum::<f64>()
                    })
                    .collect()
            };
            let xr = a_inv(0);
            let xb: Vec<Vec<f64>> = (0..3).map(|k| a_inv(1 + m + k)).collect();
            // C v = C_q W^T v
            let cw = |v: &[f64]| -> [f64; 3] {
                let q: Vec<f64> = (0..m)
                    .map(|a| (0..n).map(|i| ms[(i, a)] * v[i]).sum())
                    .collect();
                let mut out = [0.0; 3];
                for (r, o) in out.iter_mut().enumerate() {
                    *o = (0..m).map(|a| cq[(r, a)] * q[a]).sum();
                }
                out
            };
            let cxr = cw(&xr);
            let mut schur = d.clone();
            for (k, x) in xb.iter().enumerate() {
                let cx = cw(x);
                for r in 0..3 {
                    schur[(r, k)] -= cx[r];
                }
            }
            let rhs3 = faer::Col::<f64>::from_fn(3, |r| -c[r] - cxr[r]);
            let dp = schur.partial_piv_lu().solve(&rhs3);
            let du: Vec<f64> = (0..n)
                .map(|i| xr[i] - (0..3).map(|k| xb[k][i] * dp[k]).sum::<f64>())
                .collect();
            if du.iter().any(|v| !v.is_finite()) || (0..3).any(|k| !dp[k].is_finite()) {
                return Err(AeroelasticError::Singular {
                    problem: "full-order trim",
                    iteration: it,
                });
            }
            // full steps, halved only when a beam fails (see the clamped solve)
            let mut step = 1.0;
            let mut halvings = 0;
            loop {
                let mut trial = state.clone();
                let dx: Vec<f64> = du.iter().map(|v| v * step).collect();
                trial.apply_increment(s, &dx, length);
                let pt = [
                    p[0] + step * dp[0],
                    p[1] + step * dp[1],
                    p[2] + step * dp[2],
                ];
                evaluations += 1;
                match self.eval(&trial, &pt, lambda, true) {
                    Ok(et) if et.r.iter().all(|v| v.is_finite()) => {
                        state = trial;
                        p = pt;
                        e = et;
                        break;
                    }
                    Ok(_) | Err(AeroelasticError::Structure { .. }) if halvings < HALVINGS => {
                        step *= 0.5;
                        halvings += 1;
                    }
                    Ok(_) | Err(AeroelasticError::Structure { .. }) => {
                        return Err(fail(
                            it,
                            "a beam failed along the step".into(),
                            rel.max(trel),
                        ));
                    }
                    Err(other) => return Err(other),
                }
            }
            let grown = eh.len() >= 3
                && eh[eh.len() - 3..].windows(2).all(|w| w[1] > w[0])
                && th[th.len() - 3..].windows(2).all(|w| w[1] > w[0]);
            if grown {
                return Err(fail(it, "diverging".into(), rel.max(trel)));
            }
            it += 1;
            progress.inc(1);
        }
    }

    /// What the path reports (the ROM trim's `steady::path_summary`): the tips' z deflection and twist, the lift
    /// normal to the air U (cos alpha, 0, sin alpha) and the bending moment about x of the loads on the side y > 0
    /// (aerodynamic corner forces, gravity on every mass at its deformed position, thrust) about the body origin.
    fn summary(&self, state: &State, p: &FullPoint, alpha: f64) -> PathSummary {
        let s = self.ac.structure;
        let d = Vec3::new(alpha.cos(), 0.0, alpha.sin());
        let lift_dir = d.cross(&Vec3::y()).normalize();
        let sol = state.solution(s);
        let mut bending = 0.0;
        let mut at = 0;
        for g in p
            .lattice
            .surfaces
            .surfaces
            .iter()
            .take(self.ac.lattice.len())
        {
            for (x, f) in g.corners.iter().zip(&p.corner_force[at..]) {
                if x.y > 0.0 {
                    bending += x.cross(f).x;
                }
            }
            at += g.corners.len();
        }
        let gb = self.gravity_b(alpha);
        let at_node = |node: usize, offset: &Vec3| {
            let n = &state.nodes[node];
            s.model.grids[node].x + n.translation + n.rotation * offset
        };
        let masses = s
            .masses
            .iter()
            .map(|pm| (pm.node.0, pm.offset, pm.mass))
            .chain(
                s.beam_end_masses()
                    .into_iter()
                    .map(|e| (e.node.0, e.offset, e.mass)),
            );
        for (node, offset, mass) in masses {
            let x = at_node(node, &offset);
            if x.y > 0.0 {
                bending += x.cross(&(gb * mass)).x;
            }
        }
        let nm = self.masses.len();
        for l in &self.system.loads.loads[nm..] {
            let x = at_node(l.node, &l.arm);
            if x.y > 0.0 {
                bending += x.cross(&(state.nodes[l.node].rotation * l.force)).x;
            }
        }
        PathSummary {
            tip_deflection_m: self
                .setup
                .tips
                .iter()
                .map(|&g| sol.translations[g].z)
                .collect(),
            tip_twist_deg: self
                .setup
                .tips
                .iter()
                .map(|&g| rotvec_from_quat(&sol.rotations[g]).y.to_degrees())
                .collect(),
            lift_n: (p.force_inviscid_b + p.force_viscous_b).dot(&lift_dir),
            root_bending_n_m: bending,
        }
    }
}

impl Equilibrium for FullTrim<'_, '_, '_> {
    type State = FullTrimState;

    fn condition(&self, lambda: f64) -> Condition {
        let u = self.setup.speed_m_s;
        Condition {
            lambda,
            speed_m_s: u,
            dynamic_pressure_pa: 0.5 * self.ac.air.density_kg_m3 * u * u,
            load_factor: lambda,
        }
    }

    fn unloaded(&self) -> FullTrimState {
        FullTrimState {
            structure: State::reference(self.ac.structure),
            trim: self.setup.guess,
        }
    }

    fn extrapolate(
        &self,
        older: &FullTrimState,
        newer: &FullTrimState,
        ratio: f64,
    ) -> FullTrimState {
        let t = |k: usize| newer.trim[k] + ratio * (newer.trim[k] - older.trim[k]);
        FullTrimState {
            structure: newer.structure.extrapolate(&older.structure, ratio),
            trim: [t(0), t(1), t(2)],
        }
    }

    fn solve(
        &mut self,
        lambda: f64,
        guess: &FullTrimState,
        progress: &dyn Progress,
    ) -> Result<Solved<FullTrimState>, AeroelasticError> {
        let sol = self.newton(lambda, guess, progress)?;
        let out = Solved {
            state: sol.state.clone(),
            iterations: sol.newton.iterations,
            evaluations: sol.newton.evaluations,
            stiffness: Stiffness {
                matrix: sol.stiffness.clone(),
                coordinates: self.ac.basis.names.clone(),
            },
            structural: None,
            summary: sol.summary.clone(),
        };
        self.last = Some(sol);
        Ok(out)
    }
}

/// Trim the free aircraft on the full-order structure (see the module docs) by continuation in the load factor on
/// the elastic equations (`setup.continuation`: by default the flexible aircraft directly, cut back toward the
/// rigid one when Newton fails).
pub fn full_trim(
    ac: &FullOrderAircraft<'_, '_>,
    setup: FullTrimSetup,
    progress: &dyn Progress,
) -> Result<FullTrimSolution, AeroelasticError> {
    let t0 = std::time::Instant::now();
    let options = setup.continuation;
    let mut problem = FullTrim::new(ac, setup)?;
    // the rigid trim first (lambda 0, the structure undeformed): the path's start, and the flexible trim's guess
    let rigid = problem.newton(0.0, &problem.unloaded(), progress)?;
    problem.setup.guess = rigid.state.trim;
    let path = follow(&mut problem, options, progress)?;
    let sol = problem
        .last
        .take()
        .ok_or_else(|| AeroelasticError::Input("the continuation took no step".into()))?;
    let p = sol.state.trim;
    let (force, moment) = (sol.force, sol.moment);
    Ok(FullTrimSolution {
        alpha_rad: p[0],
        elevator_rad: p[1],
        thrust_n: p[2],
        motor_thrust_n: problem
            .setup
            .thrust_share
            .iter()
            .map(|s| s * p[2])
            .collect(),
        state: sol.state.structure,
        point: sol.point,
        residual: [force.x, force.z, moment.y],
        lateral: [force.y, moment.x, moment.z],
        mass_kg: problem.mass_kg(),
        summary: sol.summary,
        newton: sol.newton,
        path: path.points,
        cutbacks: path.cutbacks,
        unstable: path.unstable,
        seconds: t0.elapsed().as_secs_f64(),
    })
}
