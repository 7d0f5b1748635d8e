//! Command-line interface: one file per subcommand. `--json` output goes to stdout alone;
//! progress and diagnostics go to stderr.

mod deck;
mod inspect;
mod modes;
mod run;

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
    /// Normal modes of the constrained structure: frequencies (Hz), generalized and effective
    /// masses, mode shapes per grid (basic frame); `--json` for all of it, `--vtk DIR` for
    /// ParaView files. Shift-invert Lanczos on the sparse stiffness and mass.
    Modes(modes::ModesArgs),
    /// The X-HALE pipeline on the bundled deck, results into outputs/xhale/ (deck summary,
    /// clamped modes as JSON and VTK, and the later stages as they are added).
    Run(run::RunArgs),
}

/// Parse the process arguments and run the chosen subcommand.
pub fn run() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Inspect(args) => inspect::run(&args),
        Command::Modes(args) => modes::run(&args),
        Command::Run(args) => run::run(&args),
    }
}
