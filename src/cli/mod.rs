//! Command-line interface: one file per subcommand. `--json` output goes to stdout alone;
//! progress and diagnostics go to stderr.

mod inspect;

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
    /// Read BDF decks and report what is in them: card counts (supported and unsupported),
    /// model sizes, subcases, and mass properties (total mass, CG, inertia about the CG, basic frame).
    Inspect(inspect::InspectArgs),
}

/// Parse the process arguments and run the chosen subcommand.
pub fn run() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Inspect(args) => inspect::run(&args),
    }
}
