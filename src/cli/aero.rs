//! `flexrom aero CASE.toml [--out DIR]`: rigid-surface vortex-lattice runs (steady and unsteady).

use crate::app::aero_case::{AeroCase, RunMode};
use crate::app::aero_report::write_outputs;
use std::path::PathBuf;

/// Arguments of `flexrom aero`.
#[derive(Debug, clap::Args)]
pub struct AeroArgs {
    /// The case file (TOML; format in bdf-examples/aero/README.md).
    pub case: PathBuf,
    /// Output folder (default: outputs/aero/<case name>).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Run a case and write its outputs.
pub fn run(args: &AeroArgs) -> anyhow::Result<()> {
    let case = AeroCase::from_file(&args.case)?;
    let stem = args
        .case
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "aero".into());
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("outputs").join("aero").join(stem));
    let t0 = std::time::Instant::now();
    let pb = crate::app::progress::bar(if case.schedule.mode == RunMode::Steady {
        "steady solves {bar:40} {pos}/{len} {elapsed_precise}"
    } else {
        "time steps {bar:40} {pos}/{len} {elapsed_precise} eta {eta}"
    });
    let result = case.run_with_progress(true, &pb);
    pb.finish_and_clear();
    let result = result?;
    eprintln!(
        "{}: {} panels, {} rows, {} wake rings at the end, {:.2} s",
        case.title,
        result.panels,
        result.rows.len(),
        result.wake_rings,
        t0.elapsed().as_secs_f64()
    );
    if case.schedule.mode == RunMode::Steady {
        println!(
            "{:>10} {:>10} {:>11} {:>11} {:>10} {:>8}",
            "alpha_deg", "CL", "CD_induced", "CD_viscous", "CM", "e"
        );
        for r in &result.rows {
            println!(
                "{:>10.3} {:>10.5} {:>11.6} {:>11.6} {:>10.5} {:>8.4}",
                r.alpha_deg, r.cl, r.cd_induced, r.cd_viscous, r.cm, r.span_efficiency
            );
        }
    } else if let Some(r) = result.rows.last() {
        println!(
            "t = {:.4} s: CL {:.5}, CD_induced {:.6}, CD_viscous {:.6}, CM {:.5}",
            r.t_s, r.cl, r.cd_induced, r.cd_viscous, r.cm
        );
    }
    for p in write_outputs(&case, &result, &out)? {
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
