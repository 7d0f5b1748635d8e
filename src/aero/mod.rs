//! Unsteady vortex-lattice aerodynamics (UVLM) for rigid or deforming lifting surfaces.
//!
//! This is the engine; the `flexrom aero` case file, its runs, reports and VTK snapshots are the application
//! layer's (`app::aero_case`, `app::aero_run`, `app::aero_vtk`). Surfaces ([`geometry`]) become panel-corner
//! grids ([`SurfaceGrid`], row 0 at the leading edge, columns spanwise); the solver lays vortex rings on them (leading segment at the panel quarter chord,
//! collocation at three-quarter chord), sheds a wake every step and returns the loads of every panel
//! ([`UvlmSolver::step`] -> [`PanelLoads`]). Frames: the solver works in any frame the caller chooses, given the
//! corner positions and velocities in it and the air velocity field seen in it ([`AirField`]); the CLI uses the
//! body frame `b` of DESIGN.md sec. 3 (x aft, y right, z up, air flowing in +x). SI units; degrees only in the
//! case file (`_deg` keys). Method: Katz & Plotkin, Low-Speed Aerodynamics (2001), ch. 12-13; loads after
//! Simpson, Palacios & Murua (2013).

pub mod airfoil;
pub mod biot_savart;
pub mod error;
pub mod far_field;
pub mod flow;
pub mod frozen;
pub mod geometry;
pub mod hinge_moment;
pub mod influence;
pub mod lattice;
pub mod loads;
pub mod multipole;
pub mod patches;
pub mod polar;
pub mod settings;
pub mod solver;
pub mod spline;
pub mod viscous;
pub mod wake;

pub use error::AeroError;
pub use lattice::{Lattice, SurfaceGrid, SurfaceLattice, SurfaceState};
pub use loads::PanelLoads;
pub use solver::{
    AirField, PhaseTimes, SolverSettings, SolverStats, UniformFlow, UvlmSolver, WakeModel,
};
