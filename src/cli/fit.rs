//! `flexrom fit`: load cases, corotational solves and the least-squares fit of the reduced-order
//! model, written as a JSON header and a MessagePack tensor file.

use super::deck::{choose_spc, load_model};
use crate::app::rom_build::build;
use crate::app::rom_file::write_rom;
use crate::fe::assembly::assemble;
use crate::fe::modes::lowest_modes;
use crate::fe::structure::{Structure, StructureOptions};
use crate::rom::design::{
    DEFAULT_MAX_ROTATION_RAD, Deflection, DesignOptions, reference_length, rotation_cap_message,
    rotation_caps, target_metres,
};
use crate::rom::model::{Provenance, StiffnessForm};
use crate::rom::retained::RetainedModes;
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
    /// Output ROM file: a JSON header, with the tensors beside it in <name>.tensors.msgpack; a missing folder
    /// is created (and said so on stderr).
    #[arg(long, value_name = "ROM")]
    pub out: PathBuf,
    /// Largest deflection of the fit cases: a fraction of the largest free length (0.4) or
    /// metres (1.2m). A mode reaches it unless the rotation limit (--max-rotation) or its stiffness
    /// holds it lower; fit says on stderr which modes the rotation limit holds and what they reach.
    #[arg(long, default_value = "0.4", allow_hyphen_values = true)]
    pub max_tip_deflection: Deflection,
    /// Largest rotation of the fit cases (rad): no mode is driven beyond this rotation of any grid.
    /// Default 0.8 rad (46 deg): enough for the first bending modes of slender wings to reach the default
    /// 40 % deflection (at 0.6 rad they stop at 32-37 %), while torsion modes are held where the quartic
    /// field polynomial still reproduces the finite rotations; raise it with --max-tip-deflection for
    /// larger deflections.
    #[arg(long, value_name = "RAD", default_value_t = DEFAULT_MAX_ROTATION_RAD)]
    pub max_rotation: f64,
    /// Weight of each fit case's tangent stiffness in the fit of the stiffness tensors, against its force
    /// (0: forces only, the default). Above 0, every case's solve also gives how its modal coordinates respond
    /// to small modal loads there, and the tensors match that response as well as the force: the model's
    /// stiffness is then right in the directions the cases did not move, which holds its equilibria in the
    /// aeroelastic loop at larger deflection. Measured with 8 modes fitted to 45 % (0.01, one extra solve of the
    /// factored tangent per case): the flexible tunnel wing's tip against the full order at 27 % of its span
    /// +0.7 % (-9.5 % with forces only); the Patil wing at 4 deg -0.4 % at 17 % of its span (-1.1 %), the
    /// model's spurious divergence moved from 20.6 to about 25 m/s. Large weights trade the forces for the
    /// tangents.
    #[arg(long, value_name = "W", default_value_t = 0.0)]
    pub tangent_weight: f64,
    /// Use the conservative strain-energy form for static solves (both forms are stored).
    #[arg(long)]
    pub conservative: bool,
    /// Constraint set (default: the subcase's or the only one).
    #[arg(long)]
    pub spc: Option<u32>,
    /// Initial load steps of each corotational solve.
    #[arg(long, default_value_t = 8)]
    pub steps: usize,
    #[command(flatten)]
    pub backend: super::fit_slurm::FitBackend,
}

/// Run `flexrom fit`.
pub fn run(args: &FitArgs) -> anyhow::Result<()> {
    let t0 = std::time::Instant::now();
    if args.modes == 0 {
        bail!("--modes must be at least 1");
    }
    if !(args.max_rotation > 0.0 && args.max_rotation.is_finite()) {
        bail!(
            "--max-rotation {}: the rotation limit must be a positive angle in rad",
            args.max_rotation
        );
    }
    if !(args.tangent_weight >= 0.0 && args.tangent_weight.is_finite()) {
        bail!(
            "--tangent-weight {}: the weight must be a finite number >= 0",
            args.tangent_weight
        );
    }
    super::create_output_folder("--out", &args.out)?;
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
    let modes = lowest_modes(&sys.stiffness, &sys.mass, args.modes)
        .context("clamped modes")
        .map_err(|e| super::deck::name_unmodelled(&model, e))?;
    if modes.eigenvalues[0] <= 0.0 {
        bail!("the constrained model still has a zero-frequency mode: it is not clamped");
    }
    let retained = RetainedModes {
        modes: &modes,
        columns: (0..args.modes).collect(),
    };
    let opts = DesignOptions {
        max_deflection: args.max_tip_deflection,
        max_rotation_rad: args.max_rotation,
        tangent_weight: args.tangent_weight,
        ..Default::default()
    };
    eprintln!(
        "{} modes ({:.4} .. {:.4} Hz), free length {:.4} m at grid {}",
        args.modes,
        modes.frequencies_hz()[0],
        modes.frequencies_hz()[args.modes - 1],
        length,
        model.grids[tip.0].id
    );
    let target = target_metres(opts.max_deflection, length);
    let caps = rotation_caps(&s, &retained, target, opts.max_rotation_rad);
    if let Some(msg) = rotation_cap_message(&caps, target, length, opts.max_rotation_rad) {
        eprintln!("warning: {msg}");
    }
    let solver = SolverOptions {
        steps: args.steps,
        ..Default::default()
    };
    let provenance = Provenance::new(
        args.decks.iter().map(|d| d.display().to_string()).collect(),
        spc,
        length,
        model.grids[tip.0].id.0,
    );
    let form = if args.conservative {
        StiffnessForm::Energy
    } else {
        StiffnessForm::Tensors
    };
    let problem = super::fit_slurm::FitProblem {
        s: &s,
        sys: &sys,
        retained: &retained,
        design: &opts,
        solver: &solver,
        spc,
    };
    if let Some(task) = args.backend.task {
        return super::fit_slurm::run_task(args, &problem, task);
    }
    let (rom, summary) = if args.backend.backend == "slurm" {
        super::fit_slurm::fit_on_slurm(args, &problem, provenance, form)?
    } else {
        let pb = crate::app::progress::bar(
            "solving load cases {bar:40} {pos}/{len} {elapsed_precise} eta {eta}",
        );
        let r = build(&s, &sys, &retained, &opts, &solver, provenance, form, &pb)
            .context("least-squares fit")?;
        pb.finish_and_clear();
        r
    };
    for (name, why) in &summary.failures {
        eprintln!("warning: case '{name}' left out: {why}");
    }
    let (max_tip, solve_time, fit_time) = (
        summary.max_tip_deflection_m,
        summary.solve_seconds,
        summary.fit_seconds,
    );
    let tensors = write_rom(&args.out, &rom)?;
    let f = &rom.fit;
    println!(
        "ROM written to {} (header) and {} (tensors, {:.1} MB)",
        args.out.display(),
        tensors.display(),
        std::fs::metadata(&tensors).map_or(0.0, |m| m.len() as f64 / 1e6)
    );
    println!(
        "  modes {}, field rows {}, mode-component monomials {}, load cases {} used of {}",
        rom.m(),
        rom.rows(),
        rom.field_monomials.len(),
        rom.provenance.load_cases_used,
        summary.cases_designed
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
    for w in &f.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
