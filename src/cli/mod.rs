//! Command-line interface: one file per subcommand. `--json` output goes to stdout alone;
//! progress and diagnostics go to stderr.

mod aero;

use clap::{Parser, Subcommand};

/// flexrom: Nastran beam models to nonlinear reduced-order models and flexible-aircraft flight
/// simulation.
#[derive(Debug, Parser)]
#[command(name = "flexrom", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the version.
    Version,
    /// Vortex-lattice aerodynamics of rigid or prescribed-motion surfaces from a TOML case: steady solves
    /// (CL, induced drag, CM, span efficiency) or unsteady runs (time histories CSV, SVG plot, VTK of the wake).
    Aero(aero::AeroArgs),
}

/// Parse the process arguments and run the chosen subcommand.
pub fn run() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Version => {
            println!("flexrom {}", env!("CARGO_PKG_VERSION"));
            Ok(())
        }
        Command::Aero(args) => aero::run(&args),
    }
}
