//! The application layer: case files, drivers of whole runs, progress bars, reports and output files.
//! The CLI calls it; it calls the library stages, which compute from typed inputs and report progress through
//! [`crate::progress::Progress`].

pub mod aeroelastic_case;
pub mod aeroelastic_run;
pub mod progress;
