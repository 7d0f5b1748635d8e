//! Stability about the nonlinear equilibrium: the clamped wing's static aeroelastic equilibrium (the
//! large-deflection continuation) linearized with the reduced-order model's tangent and the lattice's exact
//! discrete-time transfer (`linearized`), the roots of each structural branch by the p-method (`roots`), and
//! the sweep over speeds with branch tracking and the flutter and divergence onsets (`sweep`).

pub mod linearized;
pub mod roots;
pub mod sweep;

pub use linearized::Linearized;
pub use sweep::{StabilityReport, sweep};
