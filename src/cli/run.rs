//! `flexrom run`: the X-HALE pipeline on the bundled deck, into `outputs/xhale/`: what is in
//! the deck (inspect), its clamped normal modes (JSON + VTK), the reduced-order model (fit on
//! corotational solves) and its validation against held-out nonlinear solves, the rigid
//! aircraft's steady vortex-lattice aerodynamics at 16 m/s, and the trim of the flexible aircraft
//! (16 m/s and a 10-19 m/s sweep).

use clap::Args;
use std::path::PathBuf;

/// Arguments of `flexrom run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The structural deck.
    #[arg(long, default_value = "bdf-examples/xhale.bdf")]
    pub deck: PathBuf,
    /// The aerodynamic case of the rigid aircraft.
    #[arg(long, default_value = "bdf-examples/aero/xhale_steady.toml")]
    pub aero: PathBuf,
    /// The aeroelastic trim case (the ROM fitted here replaces its `rom`).
    #[arg(long, default_value = "bdf-examples/flight/xhale_trim.toml")]
    pub trim: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "outputs/xhale")]
    pub out: PathBuf,
    /// Number of clamped modes written out.
    #[arg(long, default_value_t = 10)]
    pub modes: usize,
    /// Number of modes retained in the reduced-order model (12 reaches the third bending pair
    /// of the X-HALE wing).
    #[arg(long, default_value_t = 12)]
    pub rom_modes: usize,
}

/// Run the pipeline. The step headings go to stdout with the tables they title (a redirected run keeps
/// both); progress bars and diagnostics stay on stderr.
pub fn run(args: &RunArgs) -> anyhow::Result<()> {
    std::fs::create_dir_all(&args.out)?;
    let deck = vec![args.deck.clone()];
    println!("[1/6] reading {}", args.deck.display());
    super::inspect::run(&super::inspect::InspectArgs {
        decks: deck.clone(),
        json: false,
    })?;
    println!("[2/6] clamped normal modes");
    super::modes::run(&super::modes::ModesArgs {
        decks: deck.clone(),
        count: Some(args.modes),
        spc: None,
        subcase: None,
        lumped: false,
        json: false,
        out: Some(args.out.join("modes.json")),
        vtk: Some(args.out.join("modes_vtk")),
    })?;
    println!("[3/6] reduced-order model: load cases, corotational solves, fit");
    let rom = args.out.join("rom.json");
    let rom_for_validation = rom.clone();
    super::fit::run(&super::fit::FitArgs {
        decks: deck.clone(),
        modes: args.rom_modes,
        out: rom.clone(),
        max_tip_deflection: crate::rom::design::Deflection::Fraction(0.4),
        conservative: false,
        spc: None,
        steps: 8,
    })?;
    println!("[4/6] validation against held-out nonlinear solutions");
    super::validate::run(&super::validate::ValidateArgs {
        decks: deck.clone(),
        rom: rom_for_validation,
        json: false,
        subcase: None,
        scale: 1.0,
        out: Some(args.out.join("validation")),
        levels: vec![0.1, 0.2, 0.3],
    })?;
    println!("[5/6] steady aerodynamics of the rigid aircraft");
    super::aero::run(&super::aero::AeroArgs {
        case: args.aero.clone(),
        out: Some(args.out.join("aero_steady")),
    })?;
    println!("[6/6] trim of the flexible aircraft at 16 m/s and over 10-19 m/s");
    super::trim::run(&super::trim::TrimArgs {
        case: args.trim.clone(),
        rom: Some(rom),
        out: Some(args.out.join("trim")),
        speed: None,
        json: false,
    })?;
    println!("results in {}", args.out.display());
    Ok(())
}
