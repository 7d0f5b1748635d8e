//! The application layer: case files, drivers of whole runs, progress bars, reports and output files.
//! The CLI calls it; it calls the library stages, which compute from typed inputs and report progress through
//! [`crate::progress::Progress`].

pub mod aero_case;
pub mod aero_case_deck;
pub mod aero_case_hinge;
pub mod aero_case_toml;
pub mod aero_report;
pub mod aero_run;
pub mod aero_vtk;
pub mod aeroelastic_case;
pub mod aeroelastic_case_checks;
pub mod aeroelastic_case_toml;
pub mod aeroelastic_path;
pub mod aeroelastic_run;
pub mod deck_analysis;
pub mod deck_gust;
pub mod deck_monitors;
pub mod deck_surfaces;
pub mod flight_compare;
pub mod free_flight_check;
pub mod full_flight_run;
pub mod full_order_run;
pub mod modes_report;
pub mod monitor_loads;
pub mod progress;
pub mod rom_build;
pub mod rom_file;
pub mod rom_fit_tasks;
pub mod rom_validation;
pub mod stability_run;
pub mod sweep;
pub mod trim_allocation;
