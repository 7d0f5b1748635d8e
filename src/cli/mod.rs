//! Command-line interface: one file per subcommand. `--json` output goes to stdout alone;
//! progress and diagnostics go to stderr.

mod aero;
mod deck;
mod fit;
mod fly;
mod inspect;
mod modes;
mod run;
mod solve;
mod trim;
mod validate;

use clap::{Parser, Subcommand};

/// flexrom: Nastran beam models to nonlinear reduced-order models and flexible-aircraft flight
/// simulation.
#[derive(Debug, Parser)]
#[command(name = "flexrom", version, about, long_about = None)]
pub struct Cli {
    /// Refuse every deck item flexrom reads past but does not model (superelement grids,
    /// warping points, part superelements, ids shared by masses and elements, stray lines,
    /// subcases selecting sets flexrom cannot build), instead of reporting it.
    #[arg(long, global = true)]
    pub strict: bool,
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
    /// Fit the enhanced-modal reduced-order model of a clamped deck: load cases shaped like the
    /// lowest N modes, corotational solves in parallel, least squares of the quadratic to
    /// quartic mode components and the stiffness tensors (and a strain-energy polynomial);
    /// writes the ROM as JSON.
    Fit(fit::FitArgs),
    /// Validate a ROM against full nonlinear solutions it was not fitted on (other amplitudes
    /// and mode combinations, tip, uniform and elliptic loads, gravity), or one subcase with
    /// --subcase/--scale; also the free-flight vibration of the ROM's mass model against the full
    /// model's free-free modes; JSON report and an error-vs-deflection plot.
    Validate(validate::ValidateArgs),
    /// The X-HALE pipeline on the bundled deck, results into outputs/xhale/: deck summary,
    /// clamped modes (JSON, VTK), the reduced-order model, its validation against held-out
    /// nonlinear solves, and the steady aerodynamics of the rigid aircraft.
    Run(run::RunArgs),
    /// Vortex-lattice aerodynamics of rigid or prescribed-motion surfaces from a TOML case: steady solves
    /// (CL, induced drag, CM, span efficiency) or unsteady runs (time histories CSV, SVG plot, VTK of the wake).
    Aero(aero::AeroArgs),
    /// Static solution of a subcase's LOAD set (times `--scale`): geometrically nonlinear
    /// (corotational beams, Newton-Raphson with load steps and automatic cutback; dead or
    /// `--follower` loads, gravity on every mass) or `--linear`. Per grid the displaced position,
    /// translation and rotation vector (basic frame); `--json` for all of it with the convergence
    /// history, `--vtk DIR` for the deformed shape. Exit status 1 when Newton does not converge.
    Solve(solve::SolveArgs),
    /// Steady aeroelastic solution of a case: the trim of the free aircraft in level flight (angle of attack,
    /// elevator, thrust, elastic state; optionally over a speed sweep), or the static aeroelastic equilibrium of a
    /// clamped wing and its time response; JSON report, VTK of the deformed lattice and structure, CSV and plots.
    Trim(trim::TrimArgs),
    /// Free flight of the flexible aircraft in the time domain: the case's trim, then the coupled lattice and
    /// flight equations with its control inputs and gusts; CSV history, plots (tip, pitch, position, roll and
    /// yaw), ParaView series of the lattice and wake.
    Fly(fly::FlyArgs),
}

/// Parse the process arguments and run the chosen subcommand.
pub fn run() -> anyhow::Result<()> {
    let cli = Cli::parse();
    deck::set_strict(cli.strict);
    match cli.command {
        Command::Inspect(args) => inspect::run(&args),
        Command::Modes(args) => modes::run(&args),
        Command::Run(args) => run::run(&args),
        Command::Fit(args) => fit::run(&args),
        Command::Validate(args) => validate::run(&args),
        Command::Aero(args) => aero::run(&args),
        Command::Solve(args) => solve::run(&args),
        Command::Trim(args) => trim::run(&args),
        Command::Fly(args) => fly::run(&args),
    }
}
