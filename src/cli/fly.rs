//! `flexrom fly CASE.toml [--rom FILE] [--speed U] [--out DIR]`: the free flexible aircraft in the time domain:
//! the trim of the case, then the coupled time loop with the case's control inputs and gusts, thrust held at its
//! trim value; the history (CSV, plots) and a ParaView series of the lattice and wake.

use crate::app::aeroelastic_case::AeroelasticCase;
use crate::app::aeroelastic_run::{time_run, trim_at, trim_report};
use crate::app::progress::bar;
use crate::output::plot::{Series, plot_series};
use crate::output::write_json;
use anyhow::Context;
use std::path::PathBuf;

/// Arguments of `flexrom fly`.
#[derive(Debug, clap::Args)]
pub struct FlyArgs {
    /// The aeroelastic case with `[trim]` and `[time]` tables (format in bdf-examples/flight/README.md).
    pub case: PathBuf,
    /// The ROM file (overrides the case's `rom` key).
    #[arg(long)]
    pub rom: Option<PathBuf>,
    /// Flight speed [m/s] instead of the case's.
    #[arg(long)]
    pub speed: Option<f64>,
    /// Output folder (default: outputs/flight/<case name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Run `flexrom fly`.
pub fn run(args: &FlyArgs) -> anyhow::Result<()> {
    let mut case = AeroelasticCase::from_file(&args.case, args.rom.as_deref())?;
    if let Some(u) = args.speed {
        if !(u > 0.0 && u.is_finite()) {
            anyhow::bail!("--speed {u}: must be a positive speed in m/s");
        }
        case.set_speed(u);
    }
    if case.clamped {
        anyhow::bail!(
            "{}: `flexrom fly` is for a free aircraft (flight.clamped = false); `flexrom trim` runs clamped wings",
            args.case.display()
        );
    }
    let t = case
        .trim
        .clone()
        .context("the case has no [trim] table: `fly` starts from the trim")?;
    if case.time.is_none() {
        anyhow::bail!("{}: the case has no [time] table", args.case.display());
    }
    let rom = case.read_rom()?;
    let ac = case.aircraft(&rom)?;
    let out = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("outputs").join("flight").join(
            args.case
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "case".into()),
        )
    });
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let pb = bar("trim Newton {bar:30} {pos}/{len} {elapsed_precise}");
    let (sol, solver) = trim_at(&case, &ac, case.speed_m_s, t.guess, &pb)?;
    pb.finish_and_clear();
    let rep = trim_report(&case, &ac, &sol, case.speed_m_s);
    write_json(&out.join("trim.json"), &rep)?;
    eprintln!(
        "trim at {:.2} m/s: alpha {:.4} deg, elevator {:.4} deg, thrust {:.4} N per unit share, {} iterations",
        case.speed_m_s, rep.alpha_deg, rep.elevator_deg, sol.thrust_n, rep.iterations
    );
    let pb = bar("time steps {bar:40} {pos}/{len} {elapsed_precise} eta {eta}");
    let rec = time_run(&case, &ac, solver, sol.point, &pb)?;
    pb.finish_and_clear();
    super::trim::write_history(&case, &out, &rec)?;
    let col = |f: &dyn Fn(&crate::app::aeroelastic_run::HistoryRow) -> f64| -> Vec<(f64, f64)> {
        rec.rows.iter().map(|r| (r.t_s, f(r))).collect()
    };
    let plots: [(&str, &str, Vec<(&str, Vec<(f64, f64)>)>); 3] = [
        (
            "pitch",
            "pitch theta [deg]",
            vec![("theta", col(&|r| r.euler_deg[1]))],
        ),
        (
            "position",
            "inertial position [m]",
            vec![
                (
                    "x - x0 + U t",
                    col(&|r| r.position_m[0] + case.speed_m_s * r.t_s),
                ),
                ("z", col(&|r| r.position_m[2])),
            ],
        ),
        (
            "roll_yaw",
            "roll phi and yaw psi [deg]",
            vec![
                ("phi", col(&|r| r.euler_deg[0])),
                ("psi", col(&|r| r.euler_deg[2])),
            ],
        ),
    ];
    for (name, label, series) in &plots {
        let s: Vec<Series> = series
            .iter()
            .map(|(n, p)| Series { name: n, points: p })
            .collect();
        for ext in ["svg", "png"] {
            plot_series(
                &out.join(format!("{name}.{ext}")),
                &format!("{}: {label}", case.title),
                "t [s]",
                label,
                &s,
                false,
            )
            .map_err(|e| anyhow::anyhow!("plot {name}: {e}"))?;
        }
    }
    let peak = rec
        .rows
        .iter()
        .flat_map(|r| r.tip_m.iter().copied())
        .fold(f64::NEG_INFINITY, f64::max);
    let (tmin, tmax) = rec
        .rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, r| {
            (a.0.min(r.euler_deg[1]), a.1.max(r.euler_deg[1]))
        });
    println!(
        "{}: {:.2} s of flight in {:.1} s wall; peak tip deflection {:.4} m ({:.1} % of the half span), pitch {:.3} .. {:.3} deg; results in {}",
        case.title,
        rec.rows.last().map_or(0.0, |r| r.t_s),
        rec.wall_time_s,
        peak,
        100.0 * peak / (0.5 * case.aero.reference.span_m),
        tmin,
        tmax,
        out.display()
    );
    if let Some(why) = &rec.stopped {
        anyhow::bail!(
            "{why} (history so far in {})",
            out.join("history.csv").display()
        );
    }
    Ok(())
}
