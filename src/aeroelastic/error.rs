//! Errors of the aeroelastic stage: each names the quantity, surface or residual at fault.

use crate::aero::AeroError;
use crate::flight::{CouplingError, MotionError};

/// Anything that can go wrong in building or solving the aeroelastic model.
#[derive(Debug, thiserror::Error)]
pub enum AeroelasticError {
    /// The vortex lattice failed.
    #[error(transparent)]
    Aero(#[from] AeroError),
    /// The flight equations failed.
    #[error(transparent)]
    Motion(#[from] MotionError),
    /// Points could not be attached to the structure.
    #[error("attaching {what}")]
    Coupling {
        /// What was being attached (a surface or motor name).
        what: String,
        /// Why.
        source: CouplingError,
    },
    /// The inputs do not fit together (names, sizes, ranges).
    #[error("{0}")]
    Input(String),
    /// A Newton solve (static aeroelastic or trim) did not converge.
    #[error(
        "{problem} did not converge in {iterations} iterations: the largest scaled residual is {residual:.3e} \
         ({worst}, tolerance {tolerance:.1e})"
    )]
    DidNotConverge {
        /// Which problem (trim, static aeroelastic solve).
        problem: &'static str,
        /// Iterations taken.
        iterations: usize,
        /// The residual that failed, by name (e.g. "pitching moment My", "elastic mode 3").
        worst: String,
        /// Its scaled value.
        residual: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// The Newton matrix is singular (a trim variable has no effect on its residual).
    #[error(
        "{problem}: singular Jacobian at iteration {iteration} (does every trim variable act on the aircraft?)"
    )]
    Singular {
        /// Which problem.
        problem: &'static str,
        /// Iteration.
        iteration: usize,
    },
    /// The coupled time integration diverged or produced a non-finite number.
    #[error("time integration stopped at t = {t_s:.4} s (step {step}): {quantity} {why}")]
    Diverged {
        /// Time [s] of the failing step.
        t_s: f64,
        /// Step number.
        step: usize,
        /// The quantity that failed (e.g. "modal coordinate q3", "aerodynamic force").
        quantity: String,
        /// What happened to it.
        why: String,
    },
}
