//! The aeroelastic model: the reduced-order model's flexible aircraft (`flight`) and the vortex lattice (`aero`)
//! joined through rigid bars, with thrust, structural damping, the static aeroelastic solve of a clamped wing,
//! the trim of the free aircraft and the coupled time loop.
