//! `flexrom fit`: load cases, corotational solves and the least-squares fit of the reduced-order
//! model, written as JSON.

use super::deck::{choose_spc, load_model};
use crate::fe::assembly::assemble;
use crate::fe::modes::lowest_modes;
use crate::fe::structure::{Structure, StructureOptions};
use crate::rom::design::{Deflection, DesignOptions, design, reference_length, solve_cases};
use crate::rom::fit::{FitCase, RetainedModes, fit};
use crate::rom::model::{Provenance, StiffnessForm};
use crate::statics::SolverOptions;
use anyhow::{Context, bail};
use clap::Args;
use std::path::PathBuf;

/// Arguments of `flexrom fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// BDF files forming one deck (a clamped model).
    #[arg(required = true)]
    pub decks: Vec<PathBuf>,
    /// Number of retained clamped modes (the lowest N).
    #[arg(long, default_value_t = 6)]
    pub modes: usize,
    /// Output ROM file (JSON).
    #[arg(long)]
    pub out: PathBuf,
    /// Largest deflection of the fit cases: a fraction of the largest free length (0.4) or
    /// metres (1.2m).
    #[arg(long, default_value = "0.4")]
    pub max_tip_deflection: Deflection,
    /// Use the conservative strain-energy form for static solves (both forms are stored).
    #[arg(long)]
    pub conservative: bool,
    /// Constraint set (default: the subcase's or the only one).
    #[arg(long)]
    pub spc: Option<u32>,
    /// Initial load steps of each corotational solve.
    #[arg(long, default_value_t = 8)]
    pub steps: usize,
}

/// Run `flexrom fit`.
pub fn run(args: &FitArgs) -> anyhow::Result<()> {
    let t0 = std::time::Instant::now();
    let model = load_model(&args.decks)?;
    let spc = choose_spc(&model, args.spc, None)?;
    let s = Structure::new(
        &model,
        StructureOptions {
            spc_set: spc,
            ..Default::default()
        },
    )?;
    let (length, tip) = reference_length(&s).context("the model has no constraints: the reduced-order model is built on clamped modes (give --spc)")?;
    let sys = assemble(&s)?;
    if args.modes == 0 {
        bail!("--modes must be at least 1");
    }
    let modes = lowest_modes(&sys.stiffness, &sys.mass, args.modes).context("clamped modes")?;
    if modes.eigenvalues[0] <= 0.0 {
        bail!("the constrained model still has a zero-frequency mode: it is not clamped");
    }
    let retained = RetainedModes {
        modes: &modes,
        columns: (0..args.modes).collect(),
    };
    let opts = DesignOptions {
        max_deflection: args.max_tip_deflection,
        ..Default::default()
    };
    let need = crate::rom::monomials::Monomials::new(args.modes, 2..=4, 3).len();
    let cases = design(&s, &sys, &retained, &opts, need + need / 2);
    eprintln!(
        "{} modes ({:.4} .. {:.4} Hz), {} load cases, free length {:.4} m at grid {}",
        args.modes,
        modes.frequencies_hz()[0],
        modes.frequencies_hz()[args.modes - 1],
        cases.len(),
        length,
        model.grids[tip.0].id
    );
    let pb = indicatif::ProgressBar::new(cases.len() as u64);
    pb.set_style(
        indicatif::ProgressStyle::with_template(
            "solving {bar:40} {pos}/{len} {elapsed_precise} eta {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let solver = SolverOptions {
        steps: args.steps,
        ..Default::default()
    };
    let loads: Vec<_> = cases.iter().map(|c| c.load.clone()).collect();
    let t1 = std::time::Instant::now();
    let sols = solve_cases(&s, &loads, &solver, &pb);
    pb.finish_and_clear();
    let solve_time = t1.elapsed().as_secs_f64();
    let mut fit_cases = Vec::new();
    let mut failed = 0;
    let mut max_tip: f64 = 0.0;
    for (c, r) in cases.iter().zip(sols) {
        match r {
            Ok(sol) => {
                max_tip = max_tip.max(sol.translations[tip.0].norm());
                fit_cases.push(FitCase {
                    load: c.load.clone(),
                    solution: sol,
                });
            }
            Err(e) => {
                failed += 1;
                eprintln!("warning: case '{}' excluded: {e}", c.name);
            }
        }
    }
    let provenance = Provenance {
        decks: args.decks.iter().map(|d| d.display().to_string()).collect(),
        spc_set: spc,
        load_cases_solved: cases.len(),
        load_cases_used: fit_cases.len(),
        max_tip_deflection_m: max_tip,
        reference_length_m: length,
        tip_grid: model.grids[tip.0].id.0,
        flexrom_version: env!("CARGO_PKG_VERSION").to_string(),
    };
    let form = if args.conservative {
        StiffnessForm::Energy
    } else {
        StiffnessForm::Tensors
    };
    let t2 = std::time::Instant::now();
    let mut rom =
        fit(&s, &sys, &retained, &fit_cases, provenance, form).context("least-squares fit")?;
    if failed > 0 {
        rom.fit.notes.push(format!(
            "{failed} of {} load cases did not converge and were excluded",
            cases.len()
        ));
    }
    let fit_time = t2.elapsed().as_secs_f64();
    crate::output::write_json(&args.out, &rom)
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    let f = &rom.fit;
    println!("ROM written to {}", args.out.display());
    println!(
        "  modes {}, field rows {}, mode-component monomials {}, load cases {} used of {}",
        rom.m(),
        rom.rows(),
        rom.field_monomials.len(),
        fit_cases.len(),
        cases.len()
    );
    println!(
        "  largest tip deflection of the cases {:.4} m ({:.1} % of {:.3} m)",
        max_tip,
        100.0 * max_tip / length,
        length
    );
    println!(
        "  mode components: condition {:.3e}, relative residual {:.3e}",
        f.displacement_condition, f.displacement_residual_relative
    );
    println!(
        "  stiffness tensors: condition {:.3e}, relative residual {:.3e}",
        f.stiffness_condition, f.stiffness_residual_relative
    );
    println!(
        "  strain energy: condition {:.3e}, relative residual {:.3e}",
        f.energy_condition, f.energy_residual_relative
    );
    println!(
        "  time: solves {solve_time:.2} s, fit {fit_time:.2} s, total {:.2} s",
        t0.elapsed().as_secs_f64()
    );
    for n in &f.notes {
        eprintln!("note: {n}");
    }
    Ok(())
}
