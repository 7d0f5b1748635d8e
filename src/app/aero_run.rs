//! Running a case: surface states over time, the solver, viscous strip drag and coefficients.
//!
//! Coefficients use q = rho U^2 / 2 and the reference area and chord. Wind axes from the mean angle of
//! attack alpha (body frame): drag along d = (cos alpha, 0, sin alpha) (the free stream), lift along
//! l = (-sin alpha, 0, cos alpha), CM = M_y / (q S c) about the reference point (nose-up positive). CD_induced is
//! the inviscid (Kutta-Joukowski + unsteady) force along d; CD_viscous the polar drag of the strips. Span
//! efficiency e = CL^2 / (pi AR CD_induced), AR = b^2 / S.

use crate::aero::flow::{BodyFrameAir, RigidMotion};
use crate::aero::hinge_moment::hinge_moment;
use crate::aero::lattice::{Lattice, SurfaceGrid, SurfaceState};
use crate::aero::solver::{AirField, SolverSettings, UvlmSolver};
use crate::aero::viscous::{ViscousAir, strip_drag, totals};
use crate::aero::{AeroError, PanelLoads};
use crate::app::aero_case::{AeroCase, RunMode};
use crate::math::Vec3;

/// One output row: coefficients and forces at one time (unsteady) or angle (steady).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    /// Time [s] (0 for steady rows).
    pub t_s: f64,
    /// Angle of attack [deg].
    pub alpha_deg: f64,
    /// Lift coefficient (inviscid + viscous).
    pub cl: f64,
    /// Induced (inviscid) drag coefficient.
    pub cd_induced: f64,
    /// Viscous (profile) drag coefficient.
    pub cd_viscous: f64,
    /// Pitching-moment coefficient about the reference point.
    pub cm: f64,
    /// Span efficiency (steady rows; NaN for unsteady rows).
    pub span_efficiency: f64,
    /// Total force [N], body frame.
    pub force_n: [f64; 3],
    /// Total moment [N m] about the reference point, body frame.
    pub moment_nm: [f64; 3],
    /// Hinge moment [N m] of each hinged surface, in surface order ([`crate::aero::hinge_moment`]: the moving
    /// panels' inviscid loads about the hinge axis, positive in the sense of a positive deflection).
    pub hinge_moment_nm: Vec<f64>,
}

/// A snapshot of the lattice and the wake for VTK output.
#[derive(Debug, Clone)]
pub struct Snapshot {
    /// Step number (0 for steady).
    pub step: usize,
    /// Panel corner grids.
    pub surfaces: Vec<SurfaceGrid>,
    /// Ring circulations [m^2/s].
    pub gamma: Vec<f64>,
    /// Wake point grids and ring circulations per surface.
    pub wakes: Vec<crate::aero::wake::SurfaceWake>,
}

/// Result of a case run.
#[derive(Debug, Clone)]
pub struct CaseResult {
    /// One row per step (unsteady) or angle (steady).
    pub rows: Vec<Row>,
    /// VTK snapshots.
    pub snapshots: Vec<Snapshot>,
    /// Panels and the largest wake ring count, for the log.
    pub panels: usize,
    /// Wake rings at the end.
    pub wake_rings: usize,
}

impl AeroCase {
    /// Surface state at time `t` [s] (hinge deflections; velocities by central difference of the schedule).
    pub fn state_at(&self, t: f64, dt: f64) -> SurfaceState {
        let surfaces = self
            .geometry
            .surfaces
            .iter()
            .zip(&self.geometry.deflections)
            .map(|(s, d)| match d {
                Some(sched) if sched.varies() => {
                    let h = 1e-3 * dt.max(1e-9);
                    let mut g = s.grid(sched.at(t));
                    let (gp, gm) = (s.grid(sched.at(t + h)), s.grid(sched.at(t - h)));
                    g.velocities = gp
                        .corners
                        .iter()
                        .zip(&gm.corners)
                        .map(|(a, b)| (a - b) / (2.0 * h))
                        .collect();
                    g
                }
                Some(sched) => s.grid(sched.at(t)),
                None => s.grid(0.0),
            })
            .collect();
        SurfaceState { surfaces }
    }

    /// The solver settings of the case: its numerics in its air.
    fn settings(&self) -> SolverSettings {
        SolverSettings {
            density_kg_m3: self.flow.density_kg_m3,
            ..self.numerics.clone()
        }
    }

    /// Run the case. `vtk` enables the snapshots.
    pub fn run(&self, vtk: bool) -> Result<CaseResult, AeroError> {
        self.run_with_progress(vtk, &crate::progress::Silent)
    }

    /// Run the case, advancing `progress` by one per time step (unsteady) or per angle of attack (steady); its
    /// length is set here.
    pub fn run_with_progress(
        &self,
        vtk: bool,
        progress: &dyn crate::progress::Progress,
    ) -> Result<CaseResult, AeroError> {
        match self.schedule.mode {
            RunMode::Steady => self.run_steady(vtk, progress),
            RunMode::Unsteady => self.run_unsteady(vtk, progress),
        }
    }

    fn run_steady(
        &self,
        vtk: bool,
        progress: &dyn crate::progress::Progress,
    ) -> Result<CaseResult, AeroError> {
        let alphas = if self.schedule.alpha_sweep_rad.is_empty() {
            vec![self.flow.motion.alpha_rad]
        } else {
            self.schedule.alpha_sweep_rad.clone()
        };
        let state = self.state_at(0.0, 1.0);
        let mut solver = UvlmSolver::new(&state, self.settings(), 0.0)?;
        let mut rows = Vec::new();
        let mut snapshots = Vec::new();
        progress.set_length(alphas.len() as u64);
        for (k, &alpha) in alphas.iter().enumerate() {
            progress.inc(1);
            let air = BodyFrameAir {
                motion: RigidMotion::steady(self.flow.motion.speed_m_s, alpha),
                gusts: vec![],
            };
            let loads = solver.solve_steady(&state, &air, self.schedule.steady_wake_length_m)?;
            let mut row = self.row(solver.lattice(), &loads, &air, alpha, 0.0);
            let ar = self.reference.span_m.powi(2) / self.reference.area_m2;
            row.span_efficiency = row.cl.powi(2) / (std::f64::consts::PI * ar * row.cd_induced);
            rows.push(row);
            if vtk && k == 0 {
                snapshots.push(Snapshot {
                    step: 0,
                    surfaces: state.surfaces.clone(),
                    gamma: loads.gamma.clone(),
                    wakes: vec![],
                });
            }
        }
        Ok(CaseResult {
            rows,
            snapshots,
            panels: solver.lattice().len(),
            wake_rings: 0,
        })
    }

    fn run_unsteady(
        &self,
        vtk: bool,
        progress: &dyn crate::progress::Progress,
    ) -> Result<CaseResult, AeroError> {
        let air = BodyFrameAir {
            motion: self.flow.motion,
            gusts: self.flow.gusts.clone(),
        };
        let dt = self.schedule.dt_s;
        let mut solver = UvlmSolver::new(&self.state_at(0.0, dt), self.settings(), 0.0)?;
        let mut rows = Vec::with_capacity(self.schedule.steps);
        let mut snapshots = Vec::new();
        progress.set_length(self.schedule.steps as u64);
        for n in 1..=self.schedule.steps {
            progress.inc(1);
            let t = n as f64 * dt;
            let state = self.state_at(t, dt);
            let loads = solver.step(&state, &air, dt)?;
            rows.push(self.row(
                solver.lattice(),
                &loads,
                &air,
                self.flow.motion.alpha_rad,
                t,
            ));
            if vtk && self.output.vtk_steps.contains(&n) {
                snapshots.push(Snapshot {
                    step: n,
                    surfaces: state.surfaces.clone(),
                    gamma: loads.gamma.clone(),
                    wakes: solver.wakes().to_vec(),
                });
            }
        }
        let wake_rings = solver.wakes().iter().map(|w| w.len()).sum();
        Ok(CaseResult {
            rows,
            snapshots,
            panels: solver.lattice().len(),
            wake_rings,
        })
    }

    /// Coefficients of one instant (see the module docs).
    pub fn row(
        &self,
        lat: &Lattice,
        loads: &PanelLoads,
        air: &dyn AirField,
        alpha: f64,
        t: f64,
    ) -> Row {
        let q = 0.5 * self.flow.density_kg_m3 * self.flow.motion.speed_m_s.powi(2);
        let (s, c) = (self.reference.area_m2, self.reference.chord_m);
        let d = Vec3::new(alpha.cos(), 0.0, alpha.sin());
        let l = Vec3::new(-alpha.sin(), 0.0, alpha.cos());
        let f_inv = loads.total_force();
        let m_inv = loads.total_moment_about(&self.reference.point_m);
        let (f_visc, m_visc) = self.viscous(lat, loads, air, t);
        let f = f_inv + f_visc;
        let m = m_inv + m_visc;
        Row {
            t_s: t,
            alpha_deg: alpha.to_degrees(),
            cl: f.dot(&l) / (q * s),
            cd_induced: f_inv.dot(&d) / (q * s),
            cd_viscous: f_visc.dot(&d) / (q * s),
            cm: m.y / (q * s * c),
            span_efficiency: f64::NAN,
            force_n: [f.x, f.y, f.z],
            moment_nm: [m.x, m.y, m.z],
            hinge_moment_nm: self
                .geometry
                .surfaces
                .iter()
                .enumerate()
                .filter_map(|(k, spec)| hinge_moment(spec, lat, k, loads))
                .collect(),
        }
    }

    /// Viscous strip drag: total force [N] and moment [N m] about the reference point.
    fn viscous(
        &self,
        lat: &Lattice,
        loads: &PanelLoads,
        air: &dyn AirField,
        t: f64,
    ) -> (Vec3, Vec3) {
        let props = ViscousAir {
            density_kg_m3: self.flow.density_kg_m3,
            viscosity_pa_s: self.flow.viscosity_pa_s,
        };
        let drag = strip_drag(lat, loads, &self.geometry.polars, props, air, t);
        totals(&drag, &self.reference.point_m)
    }
}
