//! Command-line interface: one file per subcommand. `--json` output goes to stdout alone;
//! progress and diagnostics go to stderr.

mod deck;
mod inspect;
mod modes;
mod solve;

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
    /// Static solution of a subcase's LOAD set (times `--scale`): geometrically nonlinear
    /// (corotational beams, Newton-Raphson with load steps and automatic cutback; dead or
    /// `--follower` loads, gravity on every mass) or `--linear`. Per grid the displaced position,
    /// translation and rotation vector (basic frame); `--json` for all of it with the convergence
    /// history, `--vtk DIR` for the deformed shape. Exit status 1 when Newton does not converge.
    Solve(solve::SolveArgs),
}

/// Parse the process arguments and run the chosen subcommand.
pub fn run() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Inspect(args) => inspect::run(&args),
        Command::Modes(args) => modes::run(&args),
        Command::Solve(args) => solve::run(&args),
    }
}
