//! # flexrom
//!
//! From a Nastran beam model to a nonlinear reduced-order model and a flight simulation of a very
//! flexible aircraft:
//!
//! ```text
//! BDF text --bdf::parse--> Deck --model::Model::from_deck--> Model --fe--> K, M, modes
//!   --statics (corotational)--> nonlinear static solutions --rom--> reduced-order model
//!   --aero (UVLM) + flight--> trim, maneuvers, gusts
//! ```
//!
//! Units are SI throughout. The structural frame `b` is the basic coordinate system of the BDF.
//!

pub mod aero;
pub mod cli;
pub mod math;
pub mod output;
