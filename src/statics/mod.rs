//! Geometrically nonlinear statics of a [`Structure`]: the corotational beam solver.
//!
//! Contract shared with the reduced-order model and the CLI: [`solve`] takes a load case
//! (nodal forces and moments at any grid, carried grids included, and a gravity acceleration on
//! every mass) and returns the displaced state of every grid. Loads are dead (fixed direction)
//! or follower (rotating with their grid). Frames: basic; rotations are total rotations from
//! the reference configuration.

mod linear;
pub mod loads;
mod newton;
pub mod sensitivity;
pub mod state;
pub mod system;

pub use linear::solve_linear;
pub use loads::{PointLoad, PreparedLoads};
pub use newton::Solver as TangentSolver;
pub use sensitivity::solve_with_response;
pub use state::State;
pub use system::{ElementFailure, Evaluation, System};

use crate::fe::structure::Structure;
use crate::math::Vec3;
use crate::model::NodeIndex;
use crate::model::loads::LoadCase;
use nalgebra::UnitQuaternion;

/// How the load acts while the structure deforms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum LoadBehaviour {
    /// Fixed directions in the basic frame.
    #[default]
    Dead,
    /// Nodal forces and moments rotate with their grid (gravity stays dead).
    Follower,
}

/// Options of the Newton-Raphson solution with load stepping.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolverOptions {
    /// Initial number of equal load increments.
    pub steps: usize,
    /// Newton iterations allowed per increment before it is cut back.
    pub max_iterations: usize,
    /// Convergence: relative norm of the correction and of the residual.
    pub tolerance: f64,
    /// Cutbacks (halvings) allowed in a row before giving up.
    pub max_cutbacks: usize,
    pub behaviour: LoadBehaviour,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            steps: 10,
            max_iterations: 25,
            tolerance: 1e-9,
            max_cutbacks: 8,
            behaviour: LoadBehaviour::Dead,
        }
    }
}

/// Displaced state of every grid (carried grids included), basic frame.
#[derive(Debug, Clone)]
pub struct StaticSolution {
    /// Translation of each grid (m), indexed like `model.grids`.
    pub translations: Vec<Vec3>,
    /// Total rotation of each grid.
    pub rotations: Vec<UnitQuaternion<f64>>,
    /// Load factors reached at each converged increment and the Newton history.
    pub steps: Vec<StepRecord>,
}

/// One converged load increment.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepRecord {
    pub load_factor: f64,
    pub iterations: usize,
    /// Relative residual `|r| / |lambda f_ext|` at the start of each iteration (the last one is
    /// the converged state).
    pub residuals: Vec<f64>,
    /// Size of each Newton correction relative to the configuration, `max(|du| / L, |dw|)` over
    /// `max(|u| / L, |psi|)` (`L`: size of the structure's bounding box).
    pub corrections: Vec<f64>,
}

/// Why the solver stopped.
#[derive(Debug, thiserror::Error)]
pub enum StaticsError {
    #[error(
        "did not converge: load step {load_step} (load factor {load_factor:.4}), {iterations} iterations, relative residual {residual:.3e}"
    )]
    DidNotConverge {
        load_step: usize,
        load_factor: f64,
        iterations: usize,
        residual: f64,
    },
    #[error(
        "the tangent stiffness is singular at load factor {load_factor:.4}: the structure is a mechanism or unconstrained"
    )]
    Singular { load_factor: f64 },
    #[error("the load factors of a load path must be finite and increasing")]
    InvalidPath,
    #[error(transparent)]
    Structure(#[from] crate::fe::structure::StructureError),
}

impl StaticSolution {
    /// Rotation vectors (rad, basic) of every grid.
    pub fn rotation_vectors(&self) -> Vec<Vec3> {
        self.rotations
            .iter()
            .map(crate::math::rotation::rotvec_from_quat)
            .collect()
    }

    /// The state as a vector over the structure's free DOFs (translations and rotation vectors
    /// in each grid's DOF frame), as the modal projection `q = Phi^T M u` uses it.
    pub fn free_dof_vector(&self, s: &Structure) -> Vec<f64> {
        let mut x = vec![0.0; s.n_free()];
        let rv = self.rotation_vectors();
        for g in 0..s.model.grids.len() {
            s.dofs()
                .scatter(NodeIndex(g), [self.translations[g], rv[g]], &mut x);
        }
        x
    }
}

/// Solve the nonlinear static equilibrium of `s` under `load` (scaled to load factor 1) in
/// `options.steps` equal load increments (cut back and re-grown automatically).
pub fn solve(
    s: &Structure,
    load: &LoadCase,
    options: &SolverOptions,
) -> Result<StaticSolution, StaticsError> {
    let n = options.steps.max(1);
    let targets: Vec<f64> = (1..=n).map(|k| k as f64 / n as f64).collect();
    solve_path(s, load, options, &targets)
}

/// Like [`solve`], through the given increasing load factors `targets` (each reached exactly,
/// with automatic cutback between them; `options.steps` is not used). The result is the state
/// at the last target.
pub fn solve_path(
    s: &Structure,
    load: &LoadCase,
    options: &SolverOptions,
    targets: &[f64],
) -> Result<StaticSolution, StaticsError> {
    let loads = PreparedLoads::new(s, load, options.behaviour);
    solve_prepared(s, loads, options, targets)
}

/// Like [`solve_path`] with loads already resolved onto the carrying grids (arbitrary nodal
/// load sets, e.g. from the reduced-order fit or the aerodynamic coupling).
pub fn solve_prepared(
    s: &Structure,
    loads: PreparedLoads,
    options: &SolverOptions,
    targets: &[f64],
) -> Result<StaticSolution, StaticsError> {
    if targets.iter().any(|t| !t.is_finite()) || targets.windows(2).any(|w| w[1] <= w[0]) {
        return Err(StaticsError::InvalidPath);
    }
    let system = System::new(s, loads)?;
    let (state, records) = newton::run(&system, options, targets)?;
    let mut out = state.solution(s);
    out.steps = records;
    Ok(out)
}
