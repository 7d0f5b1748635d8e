//! Full-order steady aeroelasticity: the vortex lattice and its rigid-bar coupling of the reduced-order model's
//! solvers (`aeroelastic::steady`) on the deck's corotational finite-element structure (`statics`) instead of the
//! ROM, as a reference for the ROM at large deflection.
//!
//! * [`riding`]: the lattice corners on the finite-element grids and the corner forces back as nodal loads;
//! * [`aircraft`]: the full-order aircraft (structure, lattice, polars, air, gravity, the modal basis of the
//!   aerodynamic stiffness) and its steady lattice evaluation;
//! * [`clamped`]: the static aeroelastic equilibrium of a clamped wing by Newton with the aerodynamic stiffness in
//!   the modal basis, and its continuation in the dynamic pressure;
//! * [`disturbance`]: a ROM's modal coordinates as a field over the structure's free DOFs (a flight's initial
//!   disturbance given in the ROM's modes);
//! * [`flight`]: the structure in the coupled time loop (`time_loop::CoupledLoop`), moving in absolute
//!   coordinates by the generalized-alpha dynamics of `crate::dynamics`, the body frame carried by a reference grid;
//! * [`trim`]: the free aircraft's trim in level flight, the structure held at its reference grid, the three trim
//!   unknowns bordered onto the clamped solve's Newton, and its continuation in the load factor.
//!
//! Frames: body `b` = the deck's basic frame; SI units, radians.

pub mod aircraft;
pub mod clamped;
pub mod disturbance;
pub mod flight;
pub mod riding;
pub mod trim;

pub use aircraft::{FullOrderAircraft, FullPoint, ModalBasis};
pub use clamped::{FullClamped, FullClampedSetup, FullNewtonReport, FullSolution};
pub use disturbance::modal_field;
pub use flight::{FullFlight, FullFlightState, FullLattice};
pub use riding::{RidingLattice, RidingState};
pub use trim::{
    FullTrim, FullTrimNewtonReport, FullTrimSetup, FullTrimSolution, FullTrimState, full_trim,
};
