//! The full-order aeroelastic aircraft: the deck's corotational finite-element structure ([`Structure`]), the
//! lattice riding on its grids ([`RidingLattice`]), the polars and the air, gravity, and the structure's lowest
//! clamped modes (the basis of the aerodynamic stiffness of the Newton solves), with the one evaluation every
//! full-order solver uses: the steady lattice on the deformed structure and its loads as nodal loads over the
//! free DOFs. Frames: body `b` = the deck's basic frame; SI units.

use super::riding::{RidingLattice, RidingState};
use crate::aero::polar::Polar;
use crate::aero::viscous::{StripDrag, ViscousAir};
use crate::aero::{PanelLoads, SolverSettings, UvlmSolver};
use crate::aeroelastic::AeroelasticError;
use crate::aeroelastic::air::AircraftAir;
use crate::aeroelastic::model::corner_loads;
use crate::fe::assembly::assemble;
use crate::fe::modes::lowest_modes;
use crate::fe::structure::Structure;
use crate::math::Vec3;
use crate::model::NodeIndex;
use crate::statics::State;
use faer::Mat;

/// The lowest clamped modes of a structure over its free DOFs, mass-normalized (Phi^T M Phi = I).
#[derive(Debug, Clone)]
pub struct ModalBasis {
    /// Phi, n_free x m (translations m and rotations rad per unit modal coordinate, DOF frames).
    pub shapes: Mat<f64>,
    /// M Phi, n_free x m.
    pub mass_shapes: Mat<f64>,
    /// omega^2 per mode [rad^2/s^2].
    pub omega2: Vec<f64>,
    /// A name per mode: "mode 2 (torsion about y)", from the component of the basic frame that holds most of its
    /// modal mass.
    pub names: Vec<String>,
    /// Difference step per mode [modal coordinate]: the amplitude that moves the structure by 1e-4 of its size
    /// (translations over the bounding-box diagonal, rotations in rad), see [`ModalBasis::lowest`].
    pub steps: Vec<f64>,
}

impl ModalBasis {
    /// The `m` lowest modes of the structure `s` as its boundary conditions clamp it. The difference step of a
    /// mode moves it by 1e-4 of the structure's size: the loads of a lattice on deformed geometry carry rounding
    /// noise near 1e-7 of their size, so the step keeps both that noise and the truncation error of the
    /// aerodynamic stiffness near 1e-4 relative (as the ROM's Newton does with 1e-4 of each mode's range).
    pub fn lowest(s: &Structure, m: usize) -> Result<Self, AeroelasticError> {
        let err = |what: &str, message: String| AeroelasticError::Structure {
            what: what.into(),
            message,
        };
        if m == 0 {
            return Err(AeroelasticError::Input(
                "the full-order Newton needs at least one mode".into(),
            ));
        }
        let sys = assemble(s).map_err(|e| err("assembly", e.to_string()))?;
        let modes =
            lowest_modes(&sys.stiffness, &sys.mass, m).map_err(|e| err("modes", e.to_string()))?;
        let n = s.n_free();
        let shapes = modes.shapes.clone();
        let mut mass_shapes = Mat::<f64>::zeros(n, m);
        for j in 0..m {
            let col = &sys.mass * shapes.col(j);
            for i in 0..n {
                mass_shapes[(i, j)] = col[i];
            }
        }
        let length = size_of(s);
        let mut names = Vec::with_capacity(m);
        let mut steps = Vec::with_capacity(m);
        for j in 0..m {
            let x: Vec<f64> = (0..n).map(|i| shapes[(i, j)]).collect();
            let mx: Vec<f64> = (0..n).map(|i| mass_shapes[(i, j)]).collect();
            let mut share = [0.0; 6];
            let mut size = 0.0f64;
            for g in 0..s.model.grids.len() {
                let [u, r] = s.dofs().gather(NodeIndex(g), &x);
                let [mu, mr] = s.dofs().gather(NodeIndex(g), &mx);
                for k in 0..3 {
                    share[k] += u[k] * mu[k];
                    share[3 + k] += r[k] * mr[k];
                }
                size = size.max(u.amax() / length).max(r.amax());
            }
            let k = (0..6)
                .max_by(|&a, &b| share[a].total_cmp(&share[b]))
                .unwrap_or(0);
            let kind = [
                "in-plane along x",
                "axial along y",
                "flap along z",
                "roll about x",
                "torsion about y",
                "yaw about z",
            ][k];
            names.push(format!("mode {} ({kind})", j + 1));
            steps.push(if size > 0.0 { 1e-4 / size } else { 1e-4 });
        }
        Ok(Self {
            shapes,
            mass_shapes,
            omega2: modes.eigenvalues.clone(),
            names,
            steps,
        })
    }

    /// Number of modes.
    pub fn len(&self) -> usize {
        self.shapes.ncols()
    }

    /// True without modes (never built by [`ModalBasis::lowest`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Column `j` of Phi as a free-DOF vector scaled by `h`.
    pub fn mode(&self, j: usize, h: f64) -> Vec<f64> {
        (0..self.shapes.nrows())
            .map(|i| self.shapes[(i, j)] * h)
            .collect()
    }
}

/// The diagonal [m] of the bounding box of the structure's grids (1 for a point).
pub fn size_of(s: &Structure) -> f64 {
    let (mut lo, mut hi) = (Vec3::repeat(f64::MAX), Vec3::repeat(f64::MIN));
    for g in &s.model.grids {
        lo = lo.inf(&g.x);
        hi = hi.sup(&g.x);
    }
    let d = (hi - lo).norm();
    if d.is_finite() && d > 0.0 { d } else { 1.0 }
}

/// The full-order aeroelastic model of an aircraft (free, clamped at a reference grid) or a wing (clamped).
pub struct FullOrderAircraft<'s, 'm> {
    /// The structure, clamped by its SPC set.
    pub structure: &'s Structure<'m>,
    /// The lattice on its grids.
    pub lattice: RidingLattice,
    /// Polar of each real surface (no viscous drag without one).
    pub polars: Vec<Option<Polar>>,
    /// Air density and viscosity.
    pub air: ViscousAir,
    /// Vortex-lattice settings (density taken from `air`).
    pub settings: SolverSettings,
    /// Gravity acceleration [m/s^2], `b` (zero without gravity).
    pub gravity_b: Vec3,
    /// The structure's lowest clamped modes.
    pub basis: ModalBasis,
}

/// One steady lattice evaluation on the deformed structure.
#[derive(Debug, Clone)]
pub struct FullPoint {
    /// The lattice.
    pub lattice: RidingState,
    /// The lattice solution (inviscid).
    pub panel: PanelLoads,
    /// The viscous strip drag.
    pub drag: Vec<StripDrag>,
    /// Corner forces with the drag [N], `b`, global corner order.
    pub corner_force: Vec<Vec3>,
    /// The aerodynamic loads over the free DOFs (DOF frames, N and N m).
    pub nodal: Vec<f64>,
    /// Inviscid force of the real surfaces [N], `b`.
    pub force_inviscid_b: Vec3,
    /// Viscous force of the real surfaces [N], `b`.
    pub force_viscous_b: Vec3,
    /// Moment of the real surfaces' loads about the body origin [N m], `b`.
    pub moment_b: Vec3,
}

impl<'s, 'm> FullOrderAircraft<'s, 'm> {
    /// Check the sizes of the parts.
    pub fn check(&self) -> Result<(), AeroelasticError> {
        if self.polars.len() != self.lattice.len() {
            return Err(AeroelasticError::Input(format!(
                "{} polars for {} surfaces",
                self.polars.len(),
                self.lattice.len()
            )));
        }
        if !(self.air.density_kg_m3 > 0.0 && self.air.viscosity_pa_s > 0.0) {
            return Err(AeroelasticError::Input(
                "air density and viscosity must be positive".into(),
            ));
        }
        Ok(())
    }

    /// The lattice settings with the model's air density.
    pub fn lattice_settings(&self) -> SolverSettings {
        SolverSettings {
            density_kg_m3: self.air.density_kg_m3,
            ..self.settings.clone()
        }
    }

    /// A vortex-lattice solver laid out for the undeformed surfaces.
    pub fn new_solver(&self) -> Result<UvlmSolver, AeroelasticError> {
        let ls = self.lattice.state(&State::reference(self.structure), &[]);
        Ok(UvlmSolver::new(&ls.surfaces, self.lattice_settings(), 0.0)?)
    }

    /// The steady lattice at the structural state `state` with hinge deflections `deflection` [rad] in the air
    /// `air` (the wake laid for time step `dt` [s]), and its loads on the structure.
    pub fn evaluate(
        &self,
        solver: &mut UvlmSolver,
        state: &State,
        deflection: &[f64],
        air: &AircraftAir<'_>,
        dt: f64,
    ) -> Result<FullPoint, AeroelasticError> {
        let lattice = self.lattice.state(state, deflection);
        let panel = solver.solve_steady_start(&lattice.surfaces, air, dt)?;
        let (drag, corner_force) =
            corner_loads(solver.lattice(), &panel, &self.polars, self.air, air, 0.0);
        let nodal = self
            .lattice
            .nodal_loads(self.structure, state, &lattice, &corner_force);
        let real = self.lattice.real_corners();
        let force_inviscid_b: Vec3 = panel.corner_force[..real].iter().sum();
        let force_viscous_b: Vec3 = drag.iter().map(|d| d.force).sum();
        let mut moment_b = Vec3::zeros();
        let mut at = 0;
        for g in lattice.surfaces.surfaces.iter().take(self.lattice.len()) {
            for (x, f) in g.corners.iter().zip(&corner_force[at..]) {
                moment_b += x.cross(f);
            }
            at += g.corners.len();
        }
        Ok(FullPoint {
            lattice,
            panel,
            drag,
            corner_force,
            nodal,
            force_inviscid_b,
            force_viscous_b,
            moment_b,
        })
    }
}
