//! The unsteady vortex-lattice time step (Katz & Plotkin 2001, sec. 13.8-13.12); the steady solves are in `steady`.
//!
//! One step from t to t + dt: (1) move the wake points with the air velocity at t (free wake: plus the velocity
//! induced by every vortex); (2) take the new surface state; (3) shed a ring row from the trailing edge; (4) solve
//!   A Gamma = -n . (v_air(c) - v_surface(c) + v_wake(c))
//! for the ring circulations, the first wake row tied to the trailing edge (Kutta); (5) loads (see `loads`).
//! The LU factorization of A is kept while the geometry (surface and first wake row) is unchanged; when it has
//! moved, A is re-assembled in O(N^2) and solved by GMRES preconditioned with the old factorization (`math::gmres`),
//! re-factoring only when that needs many iterations. dGamma/dt: backward difference on the first two steps,
//! then second-order backward (BDF2). Frame: the caller's solver frame (see [`AirField`]); SI units.
// `!(x > 0.0)` is meant: NaN must fail these checks too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod steady;

use crate::aero::AeroError;
use crate::aero::far_field::{RingTree, add_velocities};
use crate::aero::influence::BoundTopology;
use crate::aero::lattice::{Lattice, SurfaceState};
use crate::aero::loads::{LoadInputs, PanelLoads, panel_loads};
pub use crate::aero::settings::{SolverSettings, WakeModel};
use crate::aero::wake::SurfaceWake;
use crate::math::Vec3;
use crate::math::gmres::gmres_lu;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{Col, Mat};
use rayon::prelude::*;
use std::sync::Arc;

/// The undisturbed air velocity field seen in the solver frame (free stream, frame motion, gusts).
pub trait AirField: Sync {
    /// Velocity [m/s] of the undisturbed air at `x` [m] (solver frame) and time `t` [s], in the solver frame.
    fn velocity(&self, x: &Vec3, t: f64) -> Vec3;
}

/// A uniform, steady stream [m/s].
#[derive(Debug, Clone, Copy)]
pub struct UniformFlow(pub Vec3);

impl AirField for UniformFlow {
    fn velocity(&self, _x: &Vec3, _t: f64) -> Vec3 {
        self.0
    }
}

/// Counters of the linear-algebra work, for diagnostics and benchmarks.
#[derive(Debug, Clone, Copy, Default)]
pub struct SolverStats {
    /// Steps taken.
    pub steps: usize,
    /// LU factorizations.
    pub factorizations: usize,
    /// Influence-matrix assemblies.
    pub assemblies: usize,
    /// GMRES iterations (on a re-assembled matrix, preconditioned with an older factorization).
    pub gmres_iterations: usize,
    /// Wall time [s] of the steps by phase: wake convection and shedding; the wake's velocities at the
    /// collocation points (right-hand side); influence matrix and solve; loads.
    pub phase_s: PhaseTimes,
}

/// Wall time [s] of the lattice steps by phase (see [`SolverStats::phase_s`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct PhaseTimes {
    pub wake_s: f64,
    pub rhs_s: f64,
    pub solve_s: f64,
    pub loads_s: f64,
}

/// GMRES iterations allowed before giving up on the old factorization and factoring the new matrix.
const GMRES_MAX_ITER: usize = 40;
/// Re-factor (with the new matrix, for the steps to come) once GMRES needs more than this many iterations: an
/// iteration costs one O(n^2) product and one LU solve, a factorization (2/3) n^3, so a factorization pays for
/// itself within a few steps once the iterations grow past about ten.
const REFACTOR_ITER: usize = 10;

/// The factorization in use and the last assembled matrix, each with the geometry it belongs to (they differ
/// after a GMRES solve that kept the older factorization as its preconditioner).
struct Factor {
    aic: Mat<f64>,
    aic_key: Vec<Vec3>,
    lu: PartialPivLu<f64>,
    lu_key: Vec<Vec3>,
}

fn check_dt(dt: f64) -> Result<(), AeroError> {
    if dt > 0.0 && dt.is_finite() {
        Ok(())
    } else {
        Err(AeroError::State(format!(
            "time step must be positive, got {dt}"
        )))
    }
}

fn same_geometry(a: &[Vec3], b: &[Vec3]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).amax() <= 1e-13 * (1.0 + x.amax()))
}

/// The time-dependent state of a [`UvlmSolver`] (wake, circulations and their history, time), to go back to:
/// a coupled time step tries a step, and tries it again with corrected surface motion until the loads converge.
#[derive(Clone)]
pub struct SolverCheckpoint {
    lattice: Lattice,
    wakes: Vec<SurfaceWake>,
    gamma: Vec<f64>,
    gamma_hist: [Vec<f64>; 2],
    bound_tree: Arc<RingTree>,
    wake_tree: Arc<RingTree>,
    time: f64,
    steps: usize,
    state_id: u64,
}

/// The start of a step that does not depend on the surfaces' new position: the wake convected with the air at
/// the step's start (before the new row is shed) and the tree of its rings. A step tried again from a restored
/// checkpoint (a coupled step's sub-iterations) reuses it.
struct ConvectedWake {
    /// The solver state it was computed from, the time step and the air velocity at three wake points (so a
    /// different air field at the step's start is not mistaken for the same one).
    state_id: u64,
    dt: f64,
    fingerprint: [Vec3; 3],
    wakes: Vec<SurfaceWake>,
    /// Ring rows 1.. after shedding (the old rows, as convected).
    tree: Arc<RingTree>,
}

/// The unsteady vortex-lattice solver: owns the wake and the circulation history.
pub struct UvlmSolver {
    settings: SolverSettings,
    topology: BoundTopology,
    lattice: Lattice,
    wakes: Vec<SurfaceWake>,
    gamma: Vec<f64>,
    gamma_hist: [Vec<f64>; 2],
    factor: Option<Factor>,
    /// The bound rings (with the tied wake row) of the last solution, for the free-wake convection.
    bound_tree: Arc<RingTree>,
    /// Ring rows 1.. of `wakes` as the last step left them (the Kutta row 0 is in `bound_tree`).
    wake_tree: Arc<RingTree>,
    time: f64,
    stats: SolverStats,
    /// Identifies the time-dependent state: new at every step, that of the checkpoint after a restore.
    state_id: u64,
    next_id: u64,
    convected: Option<ConvectedWake>,
}

impl UvlmSolver {
    /// A solver at time `t0` [s] with the surfaces in `initial` and no wake (an impulsive start from rest of the
    /// circulation). The layout (surface count and panel counts) is fixed from here on.
    pub fn new(
        initial: &SurfaceState,
        settings: SolverSettings,
        t0: f64,
    ) -> Result<Self, AeroError> {
        if !(settings.density_kg_m3 > 0.0) {
            return Err(AeroError::State("density must be positive".into()));
        }
        if !(0.0..=0.5).contains(&settings.far_field_theta) {
            return Err(AeroError::State(
                "far-field theta must be in [0, 0.5]".into(),
            ));
        }
        if !(settings.shed_fraction >= 0.0 && settings.shed_fraction <= 1.0) {
            return Err(AeroError::State("shed fraction must be in [0, 1]".into()));
        }
        for (what, rc) in [
            ("bound core radius", settings.bound_core_radius_m),
            ("wake core radius", settings.wake_core_radius_m),
            (
                "wake-on-surface core radius",
                settings.wake_on_surface_core(),
            ),
        ] {
            if !(rc > 0.0 && rc.is_finite()) {
                return Err(AeroError::State(format!(
                    "{what} must be positive, got {rc}"
                )));
            }
        }
        let lattice = Lattice::new(initial)?;
        let topology = BoundTopology::new(&lattice);
        let wakes = lattice
            .surfaces
            .iter()
            .map(|s| SurfaceWake::new(s.trailing_vertices()))
            .collect();
        let n = lattice.len();
        Ok(Self {
            settings,
            topology,
            lattice,
            wakes,
            gamma: vec![0.0; n],
            gamma_hist: [vec![0.0; n], vec![0.0; n]],
            factor: None,
            bound_tree: Arc::default(),
            wake_tree: Arc::default(),
            time: t0,
            stats: SolverStats::default(),
            state_id: 0,
            next_id: 1,
            convected: None,
        })
    }

    /// The current lattice (surfaces at the current time).
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }
    /// The wake of every surface.
    pub fn wakes(&self) -> &[SurfaceWake] {
        &self.wakes
    }
    /// Current ring circulations [m^2/s], global panel order.
    pub fn gamma(&self) -> &[f64] {
        &self.gamma
    }
    /// Current time [s].
    pub fn time(&self) -> f64 {
        self.time
    }
    /// The lattice linearized about the current solution with its wake frozen (see `frozen`): for a
    /// stability analysis about a steady state.
    pub fn frozen(&self) -> crate::aero::frozen::FrozenLattice {
        crate::aero::frozen::FrozenLattice::new(
            self.settings.clone(),
            self.topology.clone(),
            self.lattice.clone(),
            self.wakes.clone(),
            self.gamma.clone(),
            self.time,
        )
    }

    /// Work counters.
    pub fn stats(&self) -> SolverStats {
        self.stats
    }
    /// Settings in use.
    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }

    /// The time-dependent state, to return to with [`UvlmSolver::restore`].
    pub fn checkpoint(&self) -> SolverCheckpoint {
        SolverCheckpoint {
            lattice: self.lattice.clone(),
            wakes: self.wakes.clone(),
            gamma: self.gamma.clone(),
            gamma_hist: self.gamma_hist.clone(),
            bound_tree: self.bound_tree.clone(),
            wake_tree: self.wake_tree.clone(),
            time: self.time,
            steps: self.stats.steps,
            state_id: self.state_id,
        }
    }

    /// Go back to a checkpoint of this solver (the factorization cache and the work counters are kept).
    pub fn restore(&mut self, c: &SolverCheckpoint) {
        self.lattice = c.lattice.clone();
        self.wakes = c.wakes.clone();
        self.gamma = c.gamma.clone();
        self.gamma_hist = c.gamma_hist.clone();
        self.bound_tree = c.bound_tree.clone();
        self.wake_tree = c.wake_tree.clone();
        self.time = c.time;
        self.stats.steps = c.steps;
        self.state_id = c.state_id;
    }

    /// A new identity for the time-dependent state (after any change of it but a restore).
    fn new_state(&mut self) {
        self.state_id = self.next_id;
        self.next_id += 1;
    }

    /// The air velocity at the first, middle and last wake points at `t`.
    /// The panel loads of circulations `gamma` [m^2/s] and their rates `dgamma_dt` on the lattice whose extended
    /// vertices are `vertices` [m], with the bound-ring tree rebuilt for them; `wake` is the wake's ring tree and
    /// the far-field angle its sum uses (an empty tree for the steady start, whose wake is in the circulations).
    fn loads_of(
        &mut self,
        vertices: &[Vec3],
        gamma: &[f64],
        dgamma_dt: &[f64],
        (wake, theta): (&RingTree, f64),
        air: &dyn AirField,
        t: f64,
    ) -> PanelLoads {
        let seg_gamma = self.topology.segment_gamma(gamma);
        self.bound_tree = Arc::new(self.topology.ring_tree(&self.lattice, vertices, gamma));
        panel_loads(
            &self.lattice,
            &LoadInputs {
                topology: &self.topology,
                vertices,
                seg_gamma: &seg_gamma,
                bound: &self.bound_tree,
                wake,
                theta,
                gamma,
                dgamma_dt,
                rho: self.settings.density_kg_m3,
                rc: self.settings.bound_core_radius_m,
                rc_wake: self.settings.wake_on_surface_core(),
                t,
            },
            air,
        )
    }

    fn fingerprint(&self, air: &dyn AirField, t: f64) -> [Vec3; 3] {
        let n: usize = self.wakes.iter().map(|w| w.points.len()).sum();
        if n == 0 {
            return [Vec3::zeros(); 3];
        }
        let point = |k: usize| self.wakes.iter().flat_map(|w| w.points.iter()).nth(k);
        [point(0), point(n / 2), point(n - 1)]
            .map(|p| p.map_or(Vec3::zeros(), |p| air.velocity(p, t)))
    }

    /// The wake points moved over `dt` with the air velocity at `t_old` (plus the lattice's own in a free wake),
    /// the newest row by the shed fraction of it.
    fn convect(&self, air: &dyn AirField, t_old: f64, dt: f64) -> Vec<SurfaceWake> {
        let rc_w = self.settings.wake_core_radius_m;
        let theta = self.settings.far_field_theta;
        let all_points: Vec<Vec3> = self
            .wakes
            .iter()
            .flat_map(|w| w.points.iter().copied())
            .collect();
        let mut vel: Vec<Vec3> = all_points
            .par_iter()
            .with_min_len(1024)
            .map(|p| air.velocity(p, t_old))
            .collect();
        if self.settings.wake == WakeModel::Free && self.stats.steps > 0 {
            let sources = [&*self.bound_tree, &*self.wake_tree];
            add_velocities(&sources, &all_points, rc_w, theta, &mut vel);
        }
        let mut wakes = self.wakes.clone();
        let mut at = 0;
        let f = self.settings.shed_fraction;
        for w in &mut wakes {
            let m = w.points.len();
            for v in &mut vel[at..at + w.n_span + 1] {
                *v *= f;
            }
            w.convect(&vel[at..at + m], dt);
            at += m;
        }
        wakes
    }

    fn check_layout(&self, state: &SurfaceState) -> Result<(), AeroError> {
        if state.surfaces.len() != self.lattice.surfaces.len() {
            return Err(AeroError::State(format!(
                "{} surfaces given, the solver was built with {}",
                state.surfaces.len(),
                self.lattice.surfaces.len()
            )));
        }
        for (k, (g, s)) in state
            .surfaces
            .iter()
            .zip(&self.lattice.surfaces)
            .enumerate()
        {
            if g.n_chord != s.n_chord || g.n_span != s.n_span {
                return Err(AeroError::State(format!(
                    "surface {k}: panel counts changed"
                )));
            }
        }
        Ok(())
    }

    /// The part of the next [`UvlmSolver::step`] of `dt` [s] that does not depend on the surfaces' new position:
    /// the wake convected with `air` at the current time and the tree of its rings. A caller may run it beside
    /// other work (the structure's integration over the step); `step` then reuses it when it is called with the
    /// same `dt` and an air field equal at the current time, else computes it again.
    pub fn prepare_step(&mut self, air: &dyn AirField, dt: f64) {
        self.convected_wake(air, dt);
    }

    /// The convected wake of the next step (see [`UvlmSolver::prepare_step`]): kept from an earlier call for the
    /// same state, `dt` and air, else computed (its time counted in the wake phase).
    fn convected_wake(&mut self, air: &dyn AirField, dt: f64) -> &ConvectedWake {
        let t_old = self.time;
        let fingerprint = self.fingerprint(air, t_old);
        let cached = self
            .convected
            .take()
            .filter(|c| c.state_id == self.state_id && c.dt == dt && c.fingerprint == fingerprint);
        let convected = cached.unwrap_or_else(|| {
            let clock = std::time::Instant::now();
            let wakes = self.convect(air, t_old, dt);
            // the rings that stay after shedding: ring rows 1.. of the step's wake
            let max_rows = self.settings.max_wake_rows;
            let kept: Vec<_> = wakes
                .iter()
                .map(|w| w.rings_kept_by_shed(max_rows))
                .collect();
            let tree = Arc::new(RingTree::new(&kept));
            self.stats.phase_s.wake_s += clock.elapsed().as_secs_f64();
            ConvectedWake {
                state_id: self.state_id,
                dt,
                fingerprint,
                wakes,
                tree,
            }
        });
        self.convected.insert(convected)
    }

    /// Advance by `dt` [s] to the surface state `state` (positions and velocities at t + dt) and return the loads
    /// at t + dt. `air` gives the undisturbed air velocity in the solver frame.
    pub fn step(
        &mut self,
        state: &SurfaceState,
        air: &dyn AirField,
        dt: f64,
    ) -> Result<PanelLoads, AeroError> {
        check_dt(dt)?;
        self.check_layout(state)?;
        let t_old = self.time;
        let t = t_old + dt;
        let theta = self.settings.far_field_theta;
        // (1) wake convection with the velocities at t_old (or as the first try of this step, or
        // `prepare_step`, left it; it counts its own time)
        let prepared = self.convected_wake(air, dt);
        let (wakes, tree) = (prepared.wakes.clone(), prepared.tree.clone());
        let clock = std::time::Instant::now();
        self.wakes = wakes;
        self.wake_tree = tree;
        // (2) new geometry, (3) shed
        self.lattice = Lattice::new(state)?;
        for (w, s) in self.wakes.iter_mut().zip(&self.lattice.surfaces) {
            w.shed(s.trailing_vertices(), self.settings.max_wake_rows);
        }
        let row1: Vec<&[Vec3]> = self
            .wakes
            .iter()
            .map(|w| &w.points[w.n_span + 1..2 * (w.n_span + 1)])
            .collect();
        let vertices = self.topology.extended_vertices(&self.lattice, &row1);
        // (4) right-hand side and solve
        let lap = |phase: &mut f64, clock: &mut std::time::Instant| {
            *phase += clock.elapsed().as_secs_f64();
            *clock = std::time::Instant::now();
        };
        let mut clock = clock;
        lap(&mut self.stats.phase_s.wake_s, &mut clock);
        let colloc = self.lattice.collocation();
        let normals = self.lattice.normals();
        let rc_ws = self.settings.wake_on_surface_core();
        let mut vc: Vec<Vec3> = colloc.iter().map(|c| air.velocity(c, t)).collect();
        let mut at = 0;
        for s in &self.lattice.surfaces {
            for v in &s.collocation_velocities {
                vc[at] -= v;
                at += 1;
            }
        }
        add_velocities(&[&*self.wake_tree], &colloc, rc_ws, theta, &mut vc);
        let rhs: Vec<f64> = vc.iter().zip(&normals).map(|(v, n)| -v.dot(n)).collect();
        lap(&mut self.stats.phase_s.rhs_s, &mut clock);
        let gamma = self.solve(&vertices, &colloc, &normals, &rhs, t)?;
        self.apply_kutta(&gamma);
        lap(&mut self.stats.phase_s.solve_s, &mut clock);
        // (5) loads
        let k = self.stats.steps + 1;
        let dgdt: Vec<f64> = (0..gamma.len())
            .map(|u| {
                if k >= 3 {
                    (3.0 * gamma[u] - 4.0 * self.gamma[u] + self.gamma_hist[0][u]) / (2.0 * dt)
                } else {
                    (gamma[u] - self.gamma[u]) / dt
                }
            })
            .collect();
        let wake = self.wake_tree.clone();
        let loads = self.loads_of(&vertices, &gamma, &dgdt, (&wake, theta), air, t);
        self.gamma_hist = [
            std::mem::take(&mut self.gamma),
            std::mem::take(&mut self.gamma_hist[0]),
        ];
        self.gamma = gamma;
        self.time = t;
        self.stats.steps += 1;
        self.new_state();
        lap(&mut self.stats.phase_s.loads_s, &mut clock);
        Ok(loads)
    }

    /// Kutta condition: the first wake row of each surface carries its trailing-edge ring circulations.
    fn apply_kutta(&mut self, gamma: &[f64]) {
        for ((w, s), off) in self
            .wakes
            .iter_mut()
            .zip(&self.lattice.surfaces)
            .zip(&self.lattice.offsets)
        {
            let te = off + (s.n_chord - 1) * s.n_span;
            w.set_first_row(&gamma[te..te + s.n_span]);
        }
    }

    /// Solve A gamma = rhs for the geometry `vertices`/`colloc`/`normals`, reusing or refreshing the factorization.
    fn solve(
        &mut self,
        vertices: &[Vec3],
        colloc: &[Vec3],
        normals: &[Vec3],
        rhs: &[f64],
        t: f64,
    ) -> Result<Vec<f64>, AeroError> {
        let n = rhs.len();
        let b = Col::<f64>::from_fn(n, |i| rhs[i]);
        let key: Vec<Vec3> = vertices
            .iter()
            .chain(colloc)
            .chain(normals)
            .copied()
            .collect();
        let rc = self.settings.bound_core_radius_m;
        let factored = self
            .factor
            .as_ref()
            .is_some_and(|f| same_geometry(&f.lu_key, &key));
        let x = if factored {
            self.factor
                .as_ref()
                .map(|f| f.lu.solve(&b))
                .unwrap_or_else(|| Col::zeros(n))
        } else {
            let assembled = self
                .factor
                .as_ref()
                .is_some_and(|f| same_geometry(&f.aic_key, &key));
            if !assembled {
                let aic = self.topology.influence_matrix(
                    vertices,
                    colloc,
                    normals,
                    rc,
                    self.settings.wake_on_surface_core(),
                );
                self.stats.assemblies += 1;
                if let Some(f) = &mut self.factor {
                    f.aic = aic;
                    f.aic_key = key.clone();
                } else {
                    let lu = aic.partial_piv_lu();
                    self.stats.factorizations += 1;
                    self.factor = Some(Factor {
                        aic,
                        aic_key: key.clone(),
                        lu,
                        lu_key: key.clone(),
                    });
                }
            }
            let f = self.factor.as_mut().ok_or_else(|| AeroError::Solve {
                t_s: t,
                message: "no influence matrix".into(),
            })?;
            if same_geometry(&f.lu_key, &key) {
                f.lu.solve(&b)
            } else {
                match gmres_lu(
                    &f.aic,
                    &f.lu,
                    &b,
                    self.settings.solve_tolerance,
                    GMRES_MAX_ITER,
                ) {
                    Some(sol) => {
                        self.stats.gmres_iterations += sol.iterations;
                        if sol.iterations > REFACTOR_ITER {
                            f.lu = f.aic.partial_piv_lu();
                            f.lu_key = key;
                            self.stats.factorizations += 1;
                        }
                        sol.x
                    }
                    None => {
                        f.lu = f.aic.partial_piv_lu();
                        f.lu_key = key;
                        self.stats.factorizations += 1;
                        f.lu.solve(&b)
                    }
                }
            }
        };
        let g: Vec<f64> = (0..n).map(|i| x[i]).collect();
        if g.iter().any(|v| !v.is_finite()) {
            return Err(AeroError::Solve {
                t_s: t,
                message: "non-finite circulation (singular influence matrix?)".into(),
            });
        }
        Ok(g)
    }
}
