//! `flexrom run`: the X-HALE pipeline on the bundled deck, into `outputs/xhale/`: what is in
//! the deck (inspect), its clamped normal modes (JSON + VTK), and the later stages as they
//! exist.

use clap::Args;
use std::path::PathBuf;

/// Arguments of `flexrom run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The structural deck (default: the bundled X-HALE deck).
    #[arg(long, default_value = "bdf-examples/xhale.bdf")]
    pub deck: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "outputs/xhale")]
    pub out: PathBuf,
    /// Number of clamped modes.
    #[arg(long, default_value_t = 10)]
    pub modes: usize,
}

/// Run the pipeline.
pub fn run(args: &RunArgs) -> anyhow::Result<()> {
    std::fs::create_dir_all(&args.out)?;
    eprintln!("[1/2] reading {}", args.deck.display());
    let inspect = super::inspect::InspectArgs {
        decks: vec![args.deck.clone()],
        json: false,
    };
    super::inspect::run(&inspect)?;
    eprintln!("[2/2] clamped normal modes");
    let modes = super::modes::ModesArgs {
        decks: vec![args.deck.clone()],
        count: Some(args.modes),
        spc: None,
        subcase: None,
        lumped: false,
        json: false,
        out: Some(args.out.join("modes.json")),
        vtk: Some(args.out.join("modes_vtk")),
    };
    super::modes::run(&modes)?;
    eprintln!("results in {}", args.out.display());
    Ok(())
}
