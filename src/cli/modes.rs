//! `flexrom modes`: clamped (or free) normal modes of a deck.

use super::deck::{choose_spc, load_model};
use crate::app::modes_report::{
    ModesReport, PLOTTED_MODES, mode_count, modes_report, unsupported_dofs, write_mode_plot,
    write_mode_vtk,
};
use crate::fe::assembly::assemble;
use crate::fe::beam::MassKind;
use crate::fe::modes::lowest_modes;
use crate::fe::structure::{Structure, StructureOptions};
use anyhow::Context;
use clap::Args;
use std::path::PathBuf;

/// Arguments of `flexrom modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// BDF files forming one deck.
    #[arg(required = true)]
    pub decks: Vec<PathBuf>,
    /// Number of modes (default: ND of the deck's EIGRL, else 10).
    #[arg(long, short = 'n')]
    pub count: Option<usize>,
    /// Constraint set (SPC/SPC1 id); default: the subcase's, or the deck's only set.
    #[arg(long)]
    pub spc: Option<u32>,
    /// Take the constraint set from this subcase.
    #[arg(long)]
    pub subcase: Option<u32>,
    /// Lumped instead of consistent beam mass.
    #[arg(long)]
    pub lumped: bool,
    /// Print one JSON document (frequencies, generalized and effective masses, shapes) on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the JSON document to this file as well (a missing folder is created).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write one legacy VTK file per mode (shape as point vectors) into this folder.
    #[arg(long, value_name = "DIR")]
    pub vtk: Option<PathBuf>,
    /// Draw the first six mode shapes in a 3-D view as PATH.svg and PATH.png.
    #[arg(long, value_name = "PATH")]
    pub plot: Option<PathBuf>,
}

/// Run `flexrom modes`.
pub fn run(args: &ModesArgs) -> anyhow::Result<()> {
    if args.count == Some(0) {
        anyhow::bail!("--count 0: ask for at least one mode");
    }
    if let Some(out) = &args.out {
        super::create_output_folder("--out", out)?;
    }
    if let Some(plot) = &args.plot {
        super::create_output_folder("--plot", plot)?;
    }
    let model = load_model(&args.decks)?;
    let spc = choose_spc(&model, args.spc, args.subcase)?;
    let count = mode_count(&model, args.count, args.subcase);
    let options = StructureOptions {
        spc_set: spc,
        mass: if args.lumped {
            MassKind::Lumped
        } else {
            MassKind::Consistent
        },
    };
    if count == 0 {
        anyhow::bail!("--count 0: ask for at least one mode");
    }
    let structure = Structure::new(&model, options)?;
    let sys = assemble(&structure)?;
    let t = std::time::Instant::now();
    let modes = lowest_modes(&sys.stiffness, &sys.mass, count.min(structure.n_free()))
        .map_err(|e| match unsupported_dofs(&structure, &sys) {
            Some(names) => {
                let cause = super::deck::unmodelled_cause(&model)
                    .map(|c| format!("; {c}"))
                    .unwrap_or_default();
                anyhow::anyhow!(e).context(format!(
                    "normal modes: degrees of freedom with neither stiffness nor mass: {names} (constrain them or connect the grids{cause})"
                ))
            }
            None => super::deck::name_unmodelled(&model, anyhow::anyhow!(e).context("normal modes")),
        })?;
    eprintln!(
        "{} modes of {} free DOFs in {:.3} s",
        modes.eigenvalues.len(),
        structure.n_free(),
        t.elapsed().as_secs_f64()
    );
    let mass = if args.lumped { "lumped" } else { "consistent" };
    let (report, shapes_basic) = modes_report(&structure, &sys, &modes, spc, mass);
    if let Some(dir) = &args.vtk {
        write_mode_vtk(dir, &model, &report.frequencies_hz, &shapes_basic)?;
        eprintln!(
            "wrote {} VTK files to {}",
            shapes_basic.len(),
            dir.display()
        );
    }
    if let Some(path) = &args.plot {
        let name = args
            .decks
            .iter()
            .map(|d| d.file_name().unwrap_or(d.as_os_str()).to_string_lossy())
            .collect::<Vec<_>>()
            .join(" + ");
        let [svg, png] =
            write_mode_plot(path, &name, &model, &report.frequencies_hz, &shapes_basic)?;
        eprintln!(
            "drew the first {} mode shapes in {} and {}",
            shapes_basic.len().min(PLOTTED_MODES),
            svg.display(),
            png.display()
        );
    }
    if let Some(path) = &args.out {
        crate::output::write_json(path, &report)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
        return Ok(());
    }
    print_table(&report);
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}

/// The text form: one line per mode with its frequency and effective-mass fractions (%).
fn print_table(report: &ModesReport) {
    let rigid_body_mass = report.rigid_body_mass;
    println!(
        "{} modes, {} free DOFs, SPC set {}",
        report.frequencies_hz.len(),
        report.free_dofs,
        report
            .spc_set
            .map(|s| s.to_string())
            .unwrap_or_else(|| "none".into())
    );
    println!(
        "{:>5} {:>14} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "mode", "frequency Hz", "Mx %", "My %", "Mz %", "Ix %", "Iy %", "Iz %"
    );
    for m in &report.modes {
        let pct = |k: usize| {
            if rigid_body_mass[k] > 0.0 {
                100.0 * m.effective_mass[k] / rigid_body_mass[k]
            } else {
                0.0
            }
        };
        println!(
            "{:>5} {:>14.6} {:>10.2} {:>10.2} {:>10.2} {:>10.2} {:>10.2} {:>10.2}",
            m.mode,
            m.frequency_hz,
            pct(0),
            pct(1),
            pct(2),
            pct(3),
            pct(4),
            pct(5)
        );
    }
}
