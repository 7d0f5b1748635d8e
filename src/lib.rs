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
//! ```
//! let text = "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nCONM2,10,2,,3.5\n";
//! let deck = flexrom::bdf::parse_str(text, "inline.bdf").unwrap();
//! let model = flexrom::model::Model::from_deck(&deck).unwrap();
//! let mp = model.mass_properties();
//! assert!((mp.total_kg - 3.5).abs() < 1e-12);
//! assert!((mp.cg_m[0] - 1.0).abs() < 1e-12);
//! ```

// Units are written in brackets in the doc comments ("velocity [m/s]"), which rustdoc would read as links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod aero;
pub mod aeroelastic;
pub mod app;
pub mod bdf;
pub mod cli;
pub mod fe;
pub mod flight;
pub mod math;
pub mod model;
pub mod output;
pub mod progress;
pub mod rom;
pub mod statics;
