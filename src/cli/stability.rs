//! `flexrom stability CASE.toml [--rom FILE] [--speeds A:B:STEP] [--out DIR] [--json]`: the stability of a
//! clamped wing about its static aeroelastic equilibrium at each speed (see `app::stability_run`).
//! `flexrom stability DECK [--rom FILE] [--out DIR] [--json]`: the deck's flutter request (FMETHOD, SOL 145) at its
//! FLFACT densities and velocities, with Nastran's flutter summary (see `app::deck_analysis`).

use crate::app::aeroelastic_case::AeroelasticCase;
use crate::app::stability_run::{linearize_at, mode_animation, stability, write_outputs};
use crate::cli::trim::{out_dir, parse_speeds};
use std::path::PathBuf;

/// Arguments of `flexrom stability`.
#[derive(Debug, clap::Args)]
pub struct StabilityArgs {
    /// The aeroelastic case of a clamped wing (TOML; format in bdf-examples/flight/README.md), or a Nastran
    /// deck with a flutter request (FMETHOD = / SOL 145: FLUTTER method PK or PKNL, its FLFACT densities, Mach 0
    /// and velocities; a case TOML beside it, DECK.toml, may add what the deck lacks). A deck's run writes
    /// flutter_summary.txt (Nastran's flutter summary: KFREQ, 1./KFREQ, VELOCITY, DAMPING g, FREQUENCY Hz and the
    /// complex eigenvalue per branch and velocity), flutter_summary.csv and one folder of stability files per
    /// density.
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
    /// Write a ParaView animation (one period: the lattice as mode_B_NN.vtk, the grids as
    /// mode_B_structure_NN.vtk) of branch B (1-based, as the report numbers
    /// them) at the last speed of the sweep, or at `--animate-speed`.
    #[arg(long)]
    pub animate: Option<usize>,
    /// The speed [m/s] of `--animate` (default: the sweep's last speed that has an equilibrium).
    #[arg(long)]
    pub animate_speed: Option<f64>,
}

/// Run `flexrom stability` on a deck's flutter request.
fn run_deck(args: &StabilityArgs) -> anyhow::Result<()> {
    use crate::app::deck_analysis::{
        deck_case, flutter_summary, run_deck_flutter, write_deck_flutter,
    };
    if args.speeds.is_some() || args.animate.is_some() || args.animate_speed.is_some() {
        anyhow::bail!(
            "{}: a deck's velocities are its FLFACT's: --speeds, --animate and --animate-speed are for a case TOML",
            args.case.display()
        );
    }
    // the request first: a deck flexrom cannot run is refused before the ROM is read
    let deck = crate::bdf::parse_files(&[&args.case])?;
    crate::app::deck_analysis::deck_flutter_requests(&args.case, &deck)?;
    let case = deck_case(&args.case, args.rom.as_deref())?;
    let rom = case.read_rom()?;
    eprintln!(
        "flutter requests of {} ({} modes, case {})",
        args.case.display(),
        rom.m(),
        case.path.display()
    );
    let runs = run_deck_flutter(&args.case, &case, &rom)?;
    let out = out_dir(&args.case, &args.out);
    write_deck_flutter(&runs, &out)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&runs)?);
    } else {
        for f in &runs {
            print!("{}", flutter_summary(f));
        }
    }
    for f in &runs {
        for r in &f.runs {
            for s in &r.report.failed_speeds {
                eprintln!(
                    "warning: density ratio {}: no equilibrium at {:.2} m/s: {}",
                    r.density_ratio, s.speed_m_s, s.message
                );
            }
        }
    }
    eprintln!("wrote {}", out.join("flutter_summary.txt").display());
    Ok(())
}

/// Run `flexrom stability`.
pub fn run(args: &StabilityArgs) -> anyhow::Result<()> {
    if crate::app::deck_analysis::is_deck(&args.case) {
        return run_deck(args);
    }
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
    if let Some(b) = args.animate {
        let br = r.branches.get(b.wrapping_sub(1)).ok_or_else(|| {
            anyhow::anyhow!(
                "--animate {b}: the report has {} branches",
                r.branches.len()
            )
        })?;
        let u = args
            .animate_speed
            .or_else(|| br.points.last().map(|p| p.speed_m_s))
            .ok_or_else(|| anyhow::anyhow!("--animate {b}: the branch has no point"))?;
        let w = linearize_at(&case, &rom, u)?;
        // the root of this branch at that speed: continued from the report's nearest point
        let near = br
            .points
            .iter()
            .min_by(|x, y| (x.speed_m_s - u).abs().total_cmp(&(y.speed_m_s - u).abs()))
            .ok_or_else(|| anyhow::anyhow!("--animate {b}: the branch has no point"))?;
        let guess = faer::c64::new(near.growth_rate_1_s, near.frequency_rad_s);
        let root = crate::stability::roots::root_near(
            &w,
            guess,
            None,
            crate::stability::sweep::TOLERANCE,
            crate::stability::sweep::MAX_ITERATIONS,
        );
        let frames = mode_animation(&case, &rom, &w, &root)?;
        for (k, f) in frames.iter().enumerate() {
            crate::output::write_atomic(
                &out.join(format!("mode_{b}_{k:02}.vtk")),
                f.lattice.as_bytes(),
            )?;
            crate::output::write_atomic(
                &out.join(format!("mode_{b}_structure_{k:02}.vtk")),
                f.structure.as_bytes(),
            )?;
        }
        eprintln!(
            "wrote {} frames of branch {b} at {u:.2} m/s (root {:+.4} {:+.4}i 1/s) to {} (mode_{b}_NN.vtk: the \
             lattice; mode_{b}_structure_NN.vtk: the grids)",
            frames.len(),
            root.s.re,
            root.s.im,
            out.display()
        );
    }
    eprintln!(
        "{:.2} s ({:.2} s per speed on average); wrote {}",
        r.seconds,
        r.seconds_per_speed.iter().sum::<f64>() / r.seconds_per_speed.len().max(1) as f64,
        out.join("stability.json").display()
    );
    Ok(())
}
