//! `flexrom validate`: a reduced-order model against full nonlinear solutions it was not fitted
//! on; JSON report and a plot of the error against the deflection.

use super::deck::load_model;
use crate::app::free_flight_check::{FreeFlight, free_flight};
use crate::app::rom_validation::{CaseReport, validate};
use crate::fe::assembly::assemble;
use crate::fe::modes::lowest_modes;
use crate::fe::structure::{Structure, StructureOptions};
use crate::output::plot::{Series, plot_series};
use crate::rom::ReducedModel;
use crate::rom::retained::RetainedModesOwned;
use crate::rom::validate::{ValidationCase, held_out_cases};
use crate::statics::SolverOptions;
use anyhow::{Context, bail};
use clap::Args;
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `flexrom validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// BDF files of the deck the ROM was fitted on, then the ROM file (last).
    #[arg(required = true, num_args = 2..)]
    pub files: Vec<PathBuf>,
    /// Print the report as one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
    /// Compare a single case: the LOAD set of this subcase (times --scale).
    #[arg(long)]
    pub subcase: Option<u32>,
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// Folder for the report (validation.json) and the plot (validation.svg, .png).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Deflection levels of the distributed and tip loads (fractions of the free length).
    #[arg(long, value_delimiter = ',', default_values_t = vec![0.1, 0.2, 0.3])]
    pub levels: Vec<f64>,
}

#[derive(Serialize)]
struct Report {
    rom: String,
    modes: usize,
    cases: Vec<CaseReport>,
    free_flight: FreeFlight,
}

/// Run `flexrom validate`.
pub fn run(args: &ValidateArgs) -> anyhow::Result<()> {
    let (rom_path, decks) = args
        .files
        .split_last()
        .context("give the deck and the ROM file")?;
    let text = std::fs::read_to_string(rom_path)
        .with_context(|| format!("cannot read {}", rom_path.display()))?;
    let rom: ReducedModel = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a flexrom ROM file", rom_path.display()))?;
    if rom.schema_version != crate::rom::model::SCHEMA_VERSION {
        bail!(
            "{}: ROM schema version {} (this flexrom reads {})",
            rom_path.display(),
            rom.schema_version,
            crate::rom::model::SCHEMA_VERSION
        );
    }
    rom.check()
        .map_err(|e| anyhow::anyhow!("{}: inconsistent ROM file: {e}", rom_path.display()))?;
    let model = load_model(decks)?;
    if model.grids.len() != rom.grids.len()
        || model
            .grids
            .iter()
            .zip(&rom.grids)
            .any(|(a, b)| a.id.0 != b.id)
    {
        bail!(
            "{}: the ROM was fitted on a deck with other grids than {}",
            rom_path.display(),
            decks
                .iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
    let s = Structure::new(
        &model,
        StructureOptions {
            spc_set: rom.provenance.spc_set,
            ..Default::default()
        },
    )?;
    let sys = assemble(&s)?;
    let cases: Vec<ValidationCase> = match args.subcase {
        Some(id) => {
            let sc = super::deck::find_subcase(&model, id)?;
            let l = sc
                .load
                .with_context(|| format!("subcase {id} selects no LOAD set"))?;
            vec![ValidationCase {
                name: format!("subcase {id} x {}", args.scale),
                kind: "subcase",
                load: model.loads.load_case(l)?.scaled(args.scale),
            }]
        }
        None => {
            let nmax = rom.modes.iter().map(|m| m.number).max().unwrap_or(1);
            let modes = lowest_modes(&sys.stiffness, &sys.mass, nmax).context("clamped modes")?;
            let retained = RetainedModesOwned {
                modes,
                columns: rom.modes.iter().map(|m| m.number - 1).collect(),
            };
            held_out_cases(&s, &sys, &retained, &args.levels)?
        }
    };
    let pb = indicatif::ProgressBar::new(cases.len() as u64);
    let reports = validate(&s, &rom, &cases, &SolverOptions::default(), &pb)?;
    pb.finish_and_clear();
    let report = Report {
        rom: rom_path.display().to_string(),
        modes: rom.m(),
        cases: reports,
        free_flight: free_flight(&model, &rom),
    };
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir)?;
        crate::output::write_json(&dir.join("validation.json"), &report)?;
        let mut kinds: Vec<&str> = report.cases.iter().map(|c| c.kind).collect();
        kinds.dedup();
        let mut data: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
        for k in &kinds {
            let pts: Vec<(f64, f64)> = report
                .cases
                .iter()
                .filter(|c| c.kind == *k)
                .filter_map(|c| {
                    c.error
                        .as_ref()
                        .map(|e| (100.0 * c.tip_deflection_fraction, 100.0 * e.tip_relative))
                })
                .collect();
            if !pts.is_empty() {
                data.push((k.to_string(), pts));
            }
        }
        let series: Vec<Series> = data
            .iter()
            .map(|(n, p)| Series { name: n, points: p })
            .collect();
        for ext in ["svg", "png"] {
            plot_series(
                &dir.join(format!("validation.{ext}")),
                &format!("ROM ({} modes) vs corotational solution", rom.m()),
                "tip deflection (% of free length)",
                "tip displacement error (%)",
                &series,
                true,
            )?;
        }
    }
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
        return Ok(());
    }
    println!(
        "{:<45} {:>10} {:>10} {:>12} {:>12} {:>12} {:>10}",
        "case", "tip m", "tip %L", "tip err %", "rms err %", "max err %", "speed-up"
    );
    for c in &report.cases {
        match (&c.error, &c.failure) {
            (Some(e), _) => println!(
                "{:<45} {:>10.4} {:>10.2} {:>12.4} {:>12.4} {:>12.4} {:>10.0}",
                c.name,
                c.tip_deflection_m,
                100.0 * c.tip_deflection_fraction,
                100.0 * e.tip_relative,
                100.0 * e.field_rms_relative,
                100.0 * e.field_max_relative,
                c.full_seconds / c.rom_seconds.max(1e-9)
            ),
            (None, Some(f)) => println!("{:<45} failed: {f}", c.name),
            _ => {}
        }
    }
    let ff = &report.free_flight;
    println!(
        "\nfree flight (mass points with the retained modes) vs free-free modes of the full model:"
    );
    println!(
        "{:>6} {:>14} {:>14} {:>10}",
        "mode", "ROM Hz", "full model Hz", "diff %"
    );
    for (i, (a, b)) in ff.rom_hz.iter().zip(&ff.full_model_hz).enumerate().skip(6) {
        println!(
            "{:>6} {a:>14.5} {b:>14.5} {:>10.3}",
            i - 5,
            100.0 * (a / b - 1.0)
        );
    }
    for n in &ff.notes {
        println!("  {n}");
    }
    Ok(())
}
