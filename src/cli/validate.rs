//! `flexrom validate`: a reduced-order model against full nonlinear solutions it was not fitted
//! on; JSON report and a plot of the error against the deflection.

use super::deck::load_model;
use crate::app::free_flight_check::{FreeFlight, free_flight};
use crate::app::rom_file::read_rom;
use crate::app::rom_validation::{
    CaseReport, TIP_ERROR_BANDS, ValidationSummary, summary, validate,
};
use crate::fe::assembly::assemble;
use crate::fe::modes::lowest_modes;
use crate::fe::structure::{Structure, StructureOptions};
use crate::output::plot::{Series, plot_series};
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
    /// BDF files of the deck the ROM was fitted on.
    #[arg(required = true, value_name = "DECK")]
    pub decks: Vec<PathBuf>,
    /// The ROM file written by `flexrom fit` (after the deck files).
    #[arg(required = true, value_name = "ROM")]
    pub rom: PathBuf,
    /// Print the report as one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
    /// Compare a single case: the LOAD set of this subcase (times --scale).
    #[arg(long)]
    pub subcase: Option<u32>,
    /// Factor on the --subcase load set (negative reverses it).
    #[arg(
        long,
        default_value_t = 1.0,
        allow_negative_numbers = true,
        requires = "subcase"
    )]
    pub scale: f64,
    /// Folder for the report (validation.json) and the plot (validation.svg, .png).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Deflection levels of the distributed and tip loads (fractions of the free length, linear tip
    /// deflection); the default reaches 40 %, the range of the default fit design.
    #[arg(long, value_delimiter = ',', default_values_t = vec![0.1, 0.2, 0.3, 0.4], allow_hyphen_values = true)]
    pub levels: Vec<f64>,
}

#[derive(Serialize)]
struct Report {
    rom: String,
    modes: usize,
    summary: ValidationSummary,
    cases: Vec<CaseReport>,
    free_flight: FreeFlight,
}

/// Run `flexrom validate`.
pub fn run(args: &ValidateArgs) -> anyhow::Result<()> {
    if let Some(l) = args.levels.iter().find(|l| !(**l > 0.0 && l.is_finite())) {
        bail!("--levels {l}: a deflection level must be a positive fraction of the free length");
    }
    if !args.scale.is_finite() {
        bail!("--scale {}: must be a finite number", args.scale);
    }
    let (rom_path, decks) = (&args.rom, &args.decks);
    let rom = read_rom(rom_path)?;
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
                family: format!("subcase {id}"),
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
    let free_flight = free_flight(&model, &rom);
    let report = Report {
        rom: rom_path.display().to_string(),
        modes: rom.m(),
        summary: summary(&reports, &free_flight),
        cases: reports,
        free_flight,
    };
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir)?;
        crate::output::write_json(&dir.join("validation.json"), &report)?;
        let (names, data) = plot_data(&report.cases);
        let series: Vec<Series> = names
            .iter()
            .zip(&data)
            .map(|(n, p)| Series { name: n, points: p })
            .collect();
        for ext in ["svg", "png"] {
            plot_series(
                &dir.join(format!("validation.{ext}")),
                &format!(
                    "ROM ({} modes) vs corotational solution: {}",
                    rom.m(),
                    report.summary.verdict.label()
                ),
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
        "{:<45} {:>10} {:>10} {:>12} {:>12} {:>12} {:>10} {:>10}  verdict",
        "case", "tip m", "tip %L", "tip err %", "bound %", "rms err %", "max err %", "speed-up"
    );
    for c in &report.cases {
        match (&c.error, &c.failure) {
            (Some(e), _) => println!(
                "{:<45} {:>10.4} {:>10.2} {:>12.4} {:>12.1} {:>12.4} {:>10.4} {:>10.0}  {}",
                c.name,
                c.tip_deflection_m,
                100.0 * c.tip_deflection_fraction,
                100.0 * e.tip_relative,
                100.0 * c.tip_error_threshold,
                100.0 * e.field_rms_relative,
                100.0 * e.field_max_relative,
                c.full_seconds / c.rom_seconds.max(1e-9),
                c.verdict.label()
            ),
            (None, Some(f)) => println!("{:<45} {}: {f}", c.name, c.verdict.label()),
            _ => {}
        }
    }
    let ff = &report.free_flight;
    println!(
        "\nfree flight (mass points with the retained modes) vs free-free modes of the full model \
         (retained clamped modes up to {:.3} Hz):",
        ff.retained_up_to_hz
    );
    println!(
        "{:>6} {:>14} {:>14} {:>10}  verdict",
        "mode", "ROM Hz", "full model Hz", "diff %"
    );
    for m in &ff.modes {
        println!(
            "{:>6} {:>14.5} {:>14.5} {:>10.3}  {}",
            m.mode,
            m.rom_hz,
            m.full_model_hz,
            100.0 * m.difference_relative,
            m.verdict.label()
        );
    }
    for n in &ff.notes {
        println!("  {n}");
    }
    println!("\nthresholds: {}", report.summary.thresholds);
    println!("{}", report.summary.text);
    Ok(())
}

/// The plot's series: one per case family (its points in deflection order), then the tip-error
/// threshold ([`TIP_ERROR_BANDS`]) over the plotted deflections; x in % of the free length, y the
/// tip error in %.
fn plot_data(cases: &[CaseReport]) -> (Vec<String>, Vec<Vec<(f64, f64)>>) {
    let mut names: Vec<String> = Vec::new();
    let mut data: Vec<Vec<(f64, f64)>> = Vec::new();
    for c in cases {
        let Some(e) = &c.error else { continue };
        let p = (100.0 * c.tip_deflection_fraction, 100.0 * e.tip_relative);
        match names.iter().position(|n| *n == c.family) {
            Some(k) => data[k].push(p),
            None => {
                names.push(c.family.clone());
                data.push(vec![p]);
            }
        }
    }
    let xmax = data.iter().flatten().map(|p| p.0).fold(0.0, f64::max);
    if xmax > 0.0 {
        // A staircase: each band's bound from the previous corner to its own, up to the largest deflection.
        let mut bound = Vec::new();
        let mut from = 0.0;
        for &(upto, err) in &TIP_ERROR_BANDS {
            let to = (100.0 * upto).min(xmax);
            bound.extend([(from, 100.0 * err), (to, 100.0 * err)]);
            if to >= xmax {
                break;
            }
            from = to;
        }
        names.push("threshold".into());
        data.push(bound);
    }
    (names, data)
}
