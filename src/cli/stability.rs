//! `flexrom stability CASE.toml [--rom FILE] [--speeds A:B:STEP] [--out DIR] [--json]`: the stability of a
//! clamped wing about its static aeroelastic equilibrium at each speed (see `app::stability_run`).

use crate::app::aeroelastic_case::AeroelasticCase;
use crate::app::stability_run::{stability, write_outputs};
use crate::cli::trim::{out_dir, parse_speeds};
use std::path::PathBuf;

/// Arguments of `flexrom stability`.
#[derive(Debug, clap::Args)]
pub struct StabilityArgs {
    /// The aeroelastic case of a clamped wing (TOML; format in bdf-examples/flight/README.md).
    pub case: PathBuf,
    /// The ROM file (overrides the case's `rom` key).
    #[arg(long)]
    pub rom: Option<PathBuf>,
    /// Speeds [m/s] as A:B:STEP (default: from half the case's speed to 1.5 times it, 11 speeds).
    #[arg(long)]
    pub speeds: Option<String>,
    /// Output folder (default: outputs/flight/<case name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the report as JSON on stdout (and nothing else there).
    #[arg(long)]
    pub json: bool,
}

/// Run `flexrom stability`.
pub fn run(args: &StabilityArgs) -> anyhow::Result<()> {
    let case = AeroelasticCase::from_file(&args.case, args.rom.as_deref())?;
    let speeds = match &args.speeds {
        Some(t) => parse_speeds(t)?,
        None => {
            let u = case.speed_m_s;
            (0..11).map(|k| u * (0.5 + 0.1 * k as f64)).collect()
        }
    };
    let rom = case.read_rom()?;
    eprintln!(
        "stability of {} at {} speeds from {:.2} to {:.2} m/s ({} modes)",
        case.title,
        speeds.len(),
        speeds[0],
        speeds[speeds.len() - 1],
        rom.m()
    );
    let r = stability(&case, &rom, &speeds)?;
    let out = out_dir(&args.case, &args.out);
    write_outputs(&r, &out)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        for b in &r.branches {
            if let (Some(a), Some(z)) = (b.points.first(), b.points.last()) {
                println!(
                    "{}: {:.3} Hz, damping {:+.4} at {:.2} m/s -> {:.3} Hz, damping {:+.4} at {:.2} m/s",
                    b.name,
                    a.frequency_hz,
                    a.damping_ratio,
                    a.speed_m_s,
                    z.frequency_hz,
                    z.damping_ratio,
                    z.speed_m_s
                );
            }
        }
        if r.onsets.is_empty() {
            println!(
                "no flutter or divergence between {:.2} and {:.2} m/s",
                speeds[0],
                speeds[speeds.len() - 1]
            );
        }
        for f in &r.failed_speeds {
            eprintln!(
                "warning: no equilibrium at {:.2} m/s: {}",
                f.speed_m_s, f.message
            );
        }
        for o in &r.onsets {
            println!(
                "{} near U = {:.3} m/s ({:.3} rad/s): {} [{}]",
                o.kind, o.speed_m_s, o.frequency_rad_s, o.branch, o.label
            );
        }
    }
    eprintln!(
        "{:.2} s ({:.2} s per speed on average); wrote {}",
        r.seconds,
        r.seconds_per_speed.iter().sum::<f64>() / r.seconds_per_speed.len().max(1) as f64,
        out.join("stability.json").display()
    );
    Ok(())
}
