//! The static aeroelastic equilibrium of a clamped wing on the full-order structure:
//!   r(u) = f_int(u) - f_gravity(u) - f_aero(u) = 0
//! over the free DOFs of the deck's SPC set, the steady lattice solved on the deformed corners at every
//! evaluation (the same lattice, wake and viscous drag as the ROM's `aeroelastic::steady::clamped_static`).
//!
//! Newton with the aerodynamic stiffness in the basis of the structure's m lowest clamped modes Phi: at each
//! iterate the structural tangent K_T (corotational beams and the gravity load stiffness, `statics::System`) and
//! F_q = d f_aero / dq by forward differences of the lattice loads along the modes (m lattice solves, steps of
//! [`ModalBasis::steps`]), so that J ~ K_T - F_q Phi^T M. The step solves J du = -r exactly by the Woodbury
//! identity with one sparse factorization of K_T and the m x m reduced matrix S = I - Phi^T M K_T^-1 F_q:
//!   z = K_T^-1 (-r),  Y = K_T^-1 F_q,  S a = Phi^T M z,  du = z + Y a,
//! applied as the statics state's multiplicative update (spatial spins), as full steps: a backtracking line search
//! on |r| was tried and stalls on slender beams of large axial stiffness (the first step's second-order stretching
//! raises |r| before the quadratic convergence), so a step is halved only when a beam fails, and the solve stops
//! when |r| grew three times in a row. The aerodynamic stiffness outside the modal basis is left out of J: that part converges as a
//! fixed point, linearly and fast (the air's stiffness on the higher modes is small against theirs).
//! Converged when |r| <= tolerance |f_ext|, or when |r| stops halving below the
//! rounding floor of the beams' internal forces (`statics::System::residual_floor`) (|f_ext|^2 = |f_aero|^2 + |f_gravity|^2, free DOFs).
//!
//! Continuation ([`crate::aeroelastic::continuation::Equilibrium`]): lambda is the fraction of the target
//! dynamic pressure (speed sqrt(lambda) U, the wake laid for the time step that keeps its length); the
//! stiffness is S at the solution, the identity without air and singular exactly where K_T - F_q Phi^T M is
//! (det(K_T - F_q Phi^T M) = det K_T det S) while K_T stays positive definite: static divergence in the modal
//! basis. Frames: body `b` = basic; SI units.

use super::aircraft::{FullOrderAircraft, FullPoint};
use crate::aero::UvlmSolver;
use crate::aeroelastic::AeroelasticError;
use crate::aeroelastic::air::{AircraftAir, BodyMotion};
use crate::aeroelastic::continuation::{Condition, Equilibrium, PathSummary, Solved, Stiffness};
use crate::math::Vec3;
use crate::math::rotation::rotvec_from_quat;
use crate::model::loads::LoadCase;
use crate::progress::Progress;
use crate::statics::{Evaluation, LoadBehaviour, PreparedLoads, State, System, TangentSolver};
use faer::Mat;
use faer::linalg::solvers::Solve;

/// The clamped wing in a tunnel, full order.
#[derive(Debug, Clone)]
pub struct FullClampedSetup {
    /// Target stream speed U [m/s].
    pub speed_m_s: f64,
    /// Angle of attack [rad] of the stream: W = U (cos alpha, 0, sin alpha) in `b`.
    pub alpha_rad: f64,
    /// Hinge deflection of every surface [rad] (may be empty).
    pub deflection: Vec<f64>,
    /// Time step [s] the steady wake is laid for at the target speed (scaled by U / U(lambda) on the path).
    pub dt_s: f64,
    /// Converged when |r| <= tolerance |f_ext|, or when |r| stops halving below the
    /// rounding floor of the beams' internal forces (`statics::System::residual_floor`).
    pub tolerance: f64,
    /// Newton iterations allowed.
    pub max_iterations: usize,
    /// Grids (indices into the model's grids) whose deflection and twist the path reports.
    pub tips: Vec<usize>,
}

/// Newton's record of one full-order solve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FullNewtonReport {
    /// Newton iterations (steps).
    pub iterations: usize,
    /// Lattice solves, the difference columns and the line search included.
    pub evaluations: usize,
    /// |r| / |f_ext| at the start of each iteration, then at the solution.
    pub history: Vec<f64>,
}

/// A converged full-order equilibrium.
#[derive(Debug, Clone)]
pub struct FullSolution {
    /// The structural state.
    pub state: State,
    /// The lattice and its loads there.
    pub point: FullPoint,
    /// Root force [N] the clamp supplies, `b`: minus the sum of the aerodynamic and gravity loads.
    pub root_force_b: Vec3,
    /// Root moment [N m] about the body origin the clamp supplies, `b`.
    pub root_moment_b: Vec3,
    /// The reduced stiffness S = I - Phi^T M K_T^-1 F_q at the solution (m x m).
    pub stiffness: Mat<f64>,
    /// Newton's record.
    pub newton: FullNewtonReport,
    /// What a path reports.
    pub summary: PathSummary,
    /// Wall time [s].
    pub seconds: f64,
}

/// The full-order clamped wing as a problem of the continuation (see the module docs); also solves at one
/// lambda directly ([`FullClamped::solve_at`]).
pub struct FullClamped<'a, 's, 'm> {
    ac: &'a FullOrderAircraft<'s, 'm>,
    setup: FullClampedSetup,
    system: System<'s, 'm>,
    tangent: TangentSolver,
    ev: Evaluation,
    uvlm: UvlmSolver,
}

/// Largest step halvings of the line search.
const LINE_SEARCH_HALVINGS: usize = 6;

impl<'a, 's, 'm> FullClamped<'a, 's, 'm> {
    /// The problem of `setup` on `ac`.
    pub fn new(
        ac: &'a FullOrderAircraft<'s, 'm>,
        setup: FullClampedSetup,
    ) -> Result<Self, AeroelasticError> {
        ac.check()?;
        if !(setup.speed_m_s > 0.0 && setup.dt_s > 0.0 && setup.tolerance > 0.0) {
            return Err(AeroelasticError::Input(format!(
                "full-order clamped solve: speed {} m/s, time step {} s and tolerance {} must be positive",
                setup.speed_m_s, setup.dt_s, setup.tolerance
            )));
        }
        let s = ac.structure;
        let gravity = LoadCase {
            nodal: vec![],
            gravity: ac.gravity_b,
        };
        let system =
            System::new(s, PreparedLoads::new(s, &gravity, LoadBehaviour::Dead)).map_err(|e| {
                AeroelasticError::Structure {
                    what: "tangent".into(),
                    message: e.to_string(),
                }
            })?;
        let tangent = TangentSolver::new(&system).map_err(|e| AeroelasticError::Structure {
            what: "tangent".into(),
            message: e.to_string(),
        })?;
        let uvlm = ac.new_solver()?;
        Ok(Self {
            ac,
            setup,
            system,
            tangent,
            ev: Evaluation::default(),
            uvlm,
        })
    }

    /// The setup.
    pub fn setup(&self) -> &FullClampedSetup {
        &self.setup
    }

    /// The structural system (gravity loads, tangent).
    pub fn system(&self) -> &System<'s, 'm> {
        &self.system
    }

    /// Stream speed [m/s] at lambda.
    fn speed(&self, lambda: f64) -> f64 {
        lambda.max(0.0).sqrt() * self.setup.speed_m_s
    }

    /// The lattice loads at `state` and stream speed `u` [m/s].
    pub fn point(&mut self, state: &State, u: f64) -> Result<FullPoint, AeroelasticError> {
        let a = self.setup.alpha_rad;
        let rest = BodyMotion {
            t_s: 0.0,
            position_g: Vec3::zeros(),
            rot_g_from_b: crate::math::Mat3::identity(),
            velocity_b: Vec3::zeros(),
            omega_b: Vec3::zeros(),
        };
        let air = AircraftAir {
            before: rest,
            after: rest,
            wind_g: Vec3::new(a.cos(), 0.0, a.sin()) * u,
            gusts: &[],
        };
        // the wake keeps the target's length at every speed
        let dt = self.setup.dt_s * self.setup.speed_m_s / u.max(1e-300);
        if u > 0.0 {
            self.ac
                .evaluate(&mut self.uvlm, state, &self.setup.deflection, &air, dt)
        } else {
            // no air: no lattice solve (the lattice has no load and would be singular with no stream)
            let lattice = self.ac.lattice.state(state, &self.setup.deflection);
            let nc: usize = lattice
                .surfaces
                .surfaces
                .iter()
                .map(|g| g.corners.len())
                .sum();
            Ok(FullPoint {
                lattice,
                panel: crate::aero::PanelLoads {
                    t_s: 0.0,
                    force: vec![],
                    moment: vec![],
                    centroid: vec![],
                    gamma: vec![],
                    dgamma_dt: vec![],
                    force_unsteady: vec![],
                    corner_force: vec![Vec3::zeros(); nc],
                },
                drag: vec![],
                corner_force: vec![Vec3::zeros(); nc],
                nodal: vec![0.0; self.ac.structure.n_free()],
                force_inviscid_b: Vec3::zeros(),
                force_viscous_b: Vec3::zeros(),
                moment_b: Vec3::zeros(),
            })
        }
    }

    /// The structural residual f_int - f_gravity and tangent at `state` into `self.ev`.
    fn structure_at(&mut self, state: &State) -> Result<(), AeroelasticError> {
        self.system
            .evaluate(state, 1.0, &mut self.ev)
            .map_err(|e| AeroelasticError::Structure {
                what: "corotational beams".into(),
                message: e.to_string(),
            })
    }

    /// The residual r and |f_ext| at `state` with the aerodynamic loads of `p` (structure evaluated into ev).
    fn residual(&self, p: &FullPoint) -> (Vec<f64>, f64) {
        let r: Vec<f64> = self
            .ev
            .residual
            .iter()
            .zip(&p.nodal)
            .map(|(a, b)| a - b)
            .collect();
        let fa2: f64 = p.nodal.iter().map(|v| v * v).sum();
        (r, (fa2 + self.ev.load_norm.powi(2)).sqrt())
    }

    /// Solve at `to` from `state`, the solution at `from`, through midpoints in lambda where Newton fails (at most
    /// `depth` halvings deep): the continuation's cut-back between two given points of a path.
    pub fn solve_between(
        &mut self,
        from: f64,
        to: f64,
        state: &State,
        depth: usize,
        progress: &dyn Progress,
    ) -> Result<FullSolution, AeroelasticError> {
        match self.solve_at(to, state, progress) {
            Ok(f) => Ok(f),
            Err(e) if depth == 0 || !matches!(e, AeroelasticError::DidNotConverge { .. }) => Err(e),
            Err(_) => {
                let mid = 0.5 * (from + to);
                let half = self.solve_between(from, mid, state, depth - 1, progress)?;
                self.solve_between(mid, to, &half.state, depth - 1, progress)
            }
        }
    }

    /// Solve at `lambda` from `guess` (see the module docs).
    pub fn solve_at(
        &mut self,
        lambda: f64,
        guess: &State,
        progress: &dyn Progress,
    ) -> Result<FullSolution, AeroelasticError> {
        let t0 = std::time::Instant::now();
        let s = self.ac.structure;
        let n = s.n_free();
        let m = self.ac.basis.len();
        let u = self.speed(lambda);
        let tol = self.setup.tolerance;
        let length = self.system.length;
        progress.set_length(self.setup.max_iterations as u64);
        let mut state = guess.clone();
        let mut p = self.point(&state, u)?;
        let mut evaluations = usize::from(u > 0.0);
        self.structure_at(&state)?;
        let (mut r, mut scale) = self.residual(&p);
        let mut history = Vec::new();
        let mut it = 0;
        loop {
            let norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
            let rel = if scale > 0.0 { norm / scale } else { norm };
            history.push(rel);
            // F_q by differences along the modes, at the current iterate (also the stiffness at the solution)
            let mut fq = vec![0.0; n * m];
            if u > 0.0 {
                for j in 0..m {
                    let h = self.ac.basis.steps[j];
                    let mut sj = state.clone();
                    sj.apply_increment(s, &self.ac.basis.mode(j, h), length);
                    let pj = self.point(&sj, u)?;
                    evaluations += 1;
                    for i in 0..n {
                        fq[j * n + i] = (pj.nodal[i] - p.nodal[i]) / h;
                    }
                }
            }
            // K_T^-1 [-r | F_q], one factorization
            let mut rhs = Vec::with_capacity(n * (m + 1));
            rhs.extend(r.iter().map(|v| -v));
            rhs.extend_from_slice(&fq);
            if !self
                .tangent
                .solve_columns(&self.system, &self.ev, &mut rhs, m + 1)
            {
                return Err(AeroelasticError::Singular {
                    problem: "full-order static aeroelastic solve",
                    iteration: it,
                });
            }
            let (z, y) = rhs.split_at(n);
            let ms = &self.ac.basis.mass_shapes;
            let mut sm = Mat::<f64>::identity(m, m);
            for a in 0..m {
                for b in 0..m {
                    sm[(a, b)] -= (0..n).map(|i| ms[(i, a)] * y[b * n + i]).sum::<f64>();
                }
            }
            // converged, or stalled at the rounding floor of the beams' internal forces (as the statics Newton)
            let stalled = history.len() >= 2 && rel > 0.5 * history[history.len() - 2];
            if rel <= tol || (stalled && norm <= self.system.residual_floor) {
                let (root_force_b, root_moment_b) = self.reaction(&state, &p);
                let summary = self.summary(&state, &p, root_moment_b);
                return Ok(FullSolution {
                    state,
                    point: p,
                    root_force_b,
                    root_moment_b,
                    stiffness: sm,
                    newton: FullNewtonReport {
                        iterations: it,
                        evaluations,
                        history,
                    },
                    summary,
                    seconds: t0.elapsed().as_secs_f64(),
                });
            }
            if it == self.setup.max_iterations || !rel.is_finite() {
                return Err(AeroelasticError::DidNotConverge {
                    problem: "full-order static aeroelastic solve",
                    iterations: it,
                    worst: "equilibrium of the free DOFs |r| / |f_ext|".into(),
                    residual: rel,
                    tolerance: tol,
                });
            }
            let pz = faer::Col::<f64>::from_fn(m, |a| (0..n).map(|i| ms[(i, a)] * z[i]).sum());
            let a = sm.partial_piv_lu().solve(&pz);
            let du: Vec<f64> = (0..n)
                .map(|i| z[i] + (0..m).map(|b| y[b * n + i] * a[b]).sum::<f64>())
                .collect();
            if du.iter().any(|v| !v.is_finite()) {
                return Err(AeroelasticError::Singular {
                    problem: "full-order static aeroelastic solve",
                    iteration: it,
                });
            }
            // full Newton steps, halved only when a beam fails or the residual is not finite: a line search on
            // |r| rejects the steps that the stiff axial response of a slender beam first overshoots (second-order
            // stretching, EA/l (dw^2 / 2 l)), and stalls the quadratic convergence that follows them
            let mut step = 1.0;
            let mut halvings = 0;
            loop {
                let mut trial = state.clone();
                let dx: Vec<f64> = du.iter().map(|v| v * step).collect();
                trial.apply_increment(s, &dx, length);
                let pt = self.point(&trial, u)?;
                evaluations += usize::from(u > 0.0);
                let fine = self.structure_at(&trial).is_ok();
                let (rt, st) = self.residual(&pt);
                let nt = rt.iter().map(|v| v * v).sum::<f64>().sqrt();
                if fine && nt.is_finite() {
                    state = trial;
                    p = pt;
                    r = rt;
                    scale = st;
                    break;
                }
                if halvings == LINE_SEARCH_HALVINGS {
                    return Err(AeroelasticError::DidNotConverge {
                        problem: "full-order static aeroelastic solve",
                        iterations: it,
                        worst: "equilibrium of the free DOFs |r| / |f_ext| (a beam failed along the step)"
                            .into(),
                        residual: rel,
                        tolerance: tol,
                    });
                }
                step *= 0.5;
                halvings += 1;
            }
            // diverging: the residual grew three times in a row
            let grown =
                history.len() >= 3 && history[history.len() - 3..].windows(2).all(|w| w[1] > w[0]);
            if grown && norm < r.iter().map(|v| v * v).sum::<f64>().sqrt() {
                return Err(AeroelasticError::DidNotConverge {
                    problem: "full-order static aeroelastic solve",
                    iterations: it,
                    worst: "equilibrium of the free DOFs |r| / |f_ext| (diverging)".into(),
                    residual: rel,
                    tolerance: tol,
                });
            }
            it += 1;
            progress.inc(1);
        }
    }

    /// The clamp's reaction at `state` with the aerodynamic loads of `p`: minus the sum of the aerodynamic loads on
    /// the real surfaces and the gravity loads, force [N] and moment about the body origin [N m], `b`.
    fn reaction(&self, state: &State, p: &FullPoint) -> (Vec3, Vec3) {
        let s = self.ac.structure;
        let mut f = p.force_inviscid_b + p.force_viscous_b;
        let mut mo = p.moment_b;
        for l in &self.system.loads.loads {
            let n = &state.nodes[l.node];
            let x = s.model.grids[l.node].x + n.translation + n.rotation * l.arm;
            f += l.force;
            mo += x.cross(&l.force) + l.moment;
        }
        (-f, -mo)
    }

    /// What the path reports at a solution (see [`PathSummary`]); `root_moment_b` is the clamp's moment.
    fn summary(&self, state: &State, p: &FullPoint, root_moment_b: Vec3) -> PathSummary {
        let a = self.setup.alpha_rad;
        let d = Vec3::new(a.cos(), 0.0, a.sin());
        let lift_dir = d.cross(&Vec3::y()).normalize();
        let sol = state.solution(self.ac.structure);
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
            root_bending_n_m: root_moment_b.dot(&d),
        }
    }
}

impl Equilibrium for FullClamped<'_, '_, '_> {
    type State = State;

    fn condition(&self, lambda: f64) -> Condition {
        let u = self.speed(lambda);
        Condition {
            lambda,
            speed_m_s: u,
            dynamic_pressure_pa: 0.5 * self.ac.air.density_kg_m3 * u * u,
            load_factor: 1.0,
        }
    }

    fn unloaded(&self) -> State {
        State::reference(self.ac.structure)
    }

    fn extrapolate(&self, older: &State, newer: &State, ratio: f64) -> State {
        newer.extrapolate(older, ratio)
    }

    fn solve(
        &mut self,
        lambda: f64,
        guess: &State,
        progress: &dyn Progress,
    ) -> Result<Solved<State>, AeroelasticError> {
        let sol = self.solve_at(lambda, guess, progress)?;
        Ok(Solved {
            iterations: sol.newton.iterations,
            evaluations: sol.newton.evaluations,
            stiffness: Stiffness {
                matrix: sol.stiffness,
                coordinates: self.ac.basis.names.clone(),
            },
            structural: None,
            summary: sol.summary,
            state: sol.state,
        })
    }
}
