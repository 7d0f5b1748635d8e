//! Command-line interface: one file per subcommand. `--json` output goes to stdout alone;
//! progress and diagnostics go to stderr.

mod aero;
mod compare;
mod deck;
mod fit;
mod fit_slurm;
mod fly;
mod inspect;
mod modes;
mod run;
mod run_reference;
mod solve;
mod stability;
mod sweep;
mod trim;
mod trim_full;
mod validate;

use clap::{Parser, Subcommand};

/// flexrom: Nastran beam models to nonlinear reduced-order models and flexible-aircraft flight
/// simulation.
#[derive(Debug, Parser)]
#[command(name = "flexrom", version, about, long_about = None)]
pub struct Cli {
    /// Refuse what flexrom reads past but does not model, instead of a warning.
    ///
    /// Superelement grids, warping points, part superelements, ids shared by masses and elements,
    /// stray lines, subcases selecting sets flexrom cannot build.
    #[arg(long, global = true, display_order = 1000)]
    pub strict: bool,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Report what a deck holds: cards, model sizes, subcases, mass properties.
    ///
    /// Card counts (supported and unsupported), model sizes, subcases, and mass properties (total
    /// mass, CG, inertia about the CG, basic frame).
    Inspect(inspect::InspectArgs),
    /// Normal modes of the constrained structure.
    ///
    /// Frequencies (Hz), generalized and effective masses, mode shapes per grid (basic frame);
    /// `--json` for all of it, `--vtk DIR` for ParaView files. Shift-invert Lanczos on the sparse
    /// stiffness and mass; pieces of the structure that share no element (the two halves of a wing
    /// clamped at its centre) are solved apart, so each mode lives on one piece. Each mode's component of
    /// largest magnitude is positive.
    Modes(modes::ModesArgs),
    /// Static solution of a subcase's load, geometrically nonlinear or linear.
    ///
    /// The subcase's LOAD set (times `--scale`): corotational beams, Newton-Raphson with load steps
    /// and automatic cutback; dead or `--follower` loads, gravity on every mass; or `--linear`. Per
    /// grid the displaced position, translation and rotation vector (basic frame); `--json` for all
    /// of it with the convergence history, `--vtk DIR` for the deformed shape. Exit status 1 when
    /// Newton does not converge.
    Solve(solve::SolveArgs),
    /// Fit the nonlinear reduced-order model (ROM) of a clamped deck.
    ///
    /// Load cases shaped like the lowest N modes, corotational solves in parallel (in this process, or
    /// as one Slurm job array with --backend slurm), least squares of the quadratic to quartic mode
    /// components and the stiffness tensors (and a strain-energy polynomial); writes the ROM file.
    Fit(fit::FitArgs),
    /// Validate a ROM against full nonlinear solutions it was not fitted on.
    ///
    /// Held-out cases (other amplitudes and mode combinations, tip, uniform and elliptic loads,
    /// gravity), or one subcase with --subcase/--scale; also the free-flight vibration of the ROM's
    /// mass model against the full model's free-free modes; JSON report and an error-vs-deflection
    /// plot, with a pass/warn verdict against stated thresholds.
    Validate(validate::ValidateArgs),
    /// Vortex-lattice aerodynamics of rigid or prescribed-motion surfaces.
    ///
    /// From a TOML case: steady solves (CL, induced drag, CM, span efficiency) or unsteady runs
    /// (time histories CSV, SVG and PNG plots, VTK of the wake).
    Aero(aero::AeroArgs),
    /// Trim of the free aircraft, or the static aeroelastic solution of a clamped wing.
    ///
    /// The trim in level flight (angle of attack, elevator, thrust, elastic state; optionally over
    /// a speed sweep), or the static aeroelastic equilibrium of a clamped wing and its time
    /// response; JSON report, VTK of the deformed lattice and structure, CSV and plots.
    Trim(trim::TrimArgs),
    /// Stability about the nonlinear equilibrium over a list of speeds: a clamped wing or the free aircraft.
    ///
    /// At each speed the large-deflection equilibrium (or the trim), then the reduced-order model, the
    /// flight equations and the vortex lattice linearized about it (the lattice's exact discrete-time
    /// transfer, its wake frozen), and the roots of every branch by the p-method; branches continued from
    /// speed to speed, the free aircraft's flight modes named, flutter and divergence onsets
    /// interpolated. stability.json, stability.csv, V-g, V-f and root-locus plots, a ParaView series of a
    /// branch's motion (--animate).
    Stability(stability::StabilityArgs),
    /// Free flight of the flexible aircraft in the time domain.
    ///
    /// The case's trim, then the coupled lattice and flight equations with its control inputs and
    /// gusts; CSV history, plots (tip, pitch, position, roll and yaw), ParaView series of the
    /// lattice and wake.
    Fly(fly::FlyArgs),
    /// Two flights side by side: a ROM flight against the full-order one, or any two histories.
    ///
    /// Every column the two history.csv files share (tips, pitch, angle of attack, lift coefficient,
    /// monitor loads), the reference (the second) read at the first one's times: each column's ranges,
    /// its largest difference and when, RMS, and that difference against the reference's peak and its
    /// excursion from the start. A Markdown table on stdout (--json for JSON); --out DIR writes
    /// compare.json, compare.md and a figure of the tips, pitch and lift coefficient of both.
    Compare(compare::CompareArgs),
    /// The X-HALE pipeline on the bundled deck, results into outputs/xhale/.
    ///
    /// Deck summary, clamped modes (JSON, VTK), the reduced-order model, its validation against
    /// held-out nonlinear solves, the steady aerodynamics of the rigid aircraft, its trim, and the four
    /// free-flight maneuvers (tail inputs, DARPA gusts; two at a time) with a summary.md to open first.
    Run(run::RunArgs),
    /// One aeroelastic case over a grid or a list of points of its keys, on this machine or as a Slurm job array.
    ///
    /// Each point a task with its own folder (the resolved case file and its results, renamed into place when
    /// it ends); a rerun skips the done tasks and redoes the failed, killed and missing ones. `status` lists
    /// them, `collect` writes the envelope (the extremes of every result over all tasks and times, the
    /// monitor loads against span, peaks against the axes, a potato plot with its convex hull) and sweep.md.
    Sweep(sweep::SweepArgs),
}

/// Create the missing folder of the output file `file` (given as option `option`), saying so on
/// stderr: `--out results/rom.json` makes `results/` when it is not there, and the user learns where the
/// file goes before the run, not after.
pub fn create_output_folder(option: &str, file: &std::path::Path) -> anyhow::Result<()> {
    use anyhow::Context;
    match file.parent() {
        Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => {
            std::fs::create_dir_all(dir).with_context(|| {
                format!(
                    "{option} {}: cannot create the folder {}",
                    file.display(),
                    dir.display()
                )
            })?;
            eprintln!(
                "{option} {}: created the folder {}",
                file.display(),
                dir.display()
            );
            Ok(())
        }
        _ => Ok(()),
    }
}

/// Parse the process arguments and run the chosen subcommand. A command line that does not parse
/// prints clap's message and exits with status 1, like every other error (help and version exit 0).
pub fn run() -> anyhow::Result<()> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if e.use_stderr() => {
            let _ = e.print();
            std::process::exit(1);
        }
        Err(e) => e.exit(),
    };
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
        Command::Compare(args) => compare::run(&args),
        Command::Stability(args) => stability::run(&args),
        Command::Sweep(args) => sweep::run(&args),
    }
}
