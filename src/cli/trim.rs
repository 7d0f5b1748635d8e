//! `flexrom trim CASE.toml [--rom FILE] [--out DIR] [--speed U] [--json] [--no-sweep] [--structure rom|full]
//! [--compare-full [--speeds A:B:STEP]] [--modes M]`: the steady aeroelastic solution of a case. A free
//! aircraft is trimmed in level flight (and over the case's speed sweep); a clamped wing gets its static
//! aeroelastic equilibrium and, with a `[time]` table, its time response from a perturbation. Each solution's
//! stall check (`aeroelastic::stall`) goes into its report and one line per stalled surface onto stderr; the sweep
//! reports the lowest speed that trims without stall. `--structure full` solves a clamped wing on the deck's
//! corotational structure (continuation in the dynamic pressure), or trims a free aircraft on it (held at the
//! grid its SPC set fixes; no speed sweep); `--compare-full` solves it with both and writes compare.json and
//! compare.csv.

use crate::aeroelastic::stall::StallReport;
use crate::app::aeroelastic_case::{AeroelasticCase, StructureKind};
use crate::app::aeroelastic_path::write_path;
use crate::app::aeroelastic_run::{
    SweepReport, TrimReport, clamped, history_csv, static_report, steady_vtk, time_run, trim_at,
    trim_report, trim_sweep,
};
use crate::app::progress::{bar, note, suspend};
use crate::output::plot::{Series, plot_series};
use crate::output::{write_atomic, write_json};
use anyhow::Context;
use std::path::{Path, PathBuf};

/// Arguments of `flexrom trim`.
#[derive(Debug, clap::Args)]
pub struct TrimArgs {
    /// The aeroelastic case (TOML; format in bdf-examples/flight/README.md).
    pub case: PathBuf,
    /// The ROM file (overrides the case's `rom` key).
    #[arg(long)]
    pub rom: Option<PathBuf>,
    /// Output folder (default: outputs/flight/<case name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Flight (or tunnel) speed [m/s] instead of the case's.
    #[arg(long)]
    pub speed: Option<f64>,
    /// Print the report as JSON on stdout (and nothing else there).
    #[arg(long)]
    pub json: bool,
    /// Trim at the case's speed only, without its speed sweep.
    #[arg(long)]
    pub no_sweep: bool,
    /// Past a static divergence on the continuation path, return the equilibrium of the unstable branch
    /// (labelled unstable, with its negative stiffness) instead of stopping with the divergence.
    #[arg(long)]
    pub allow_unstable: bool,
    /// The structure of the steady solve: `rom` (the reduced-order model) or `full` (the deck's corotational
    /// finite-element structure); default: the case's `structure` key, else `rom`.
    #[arg(long)]
    pub structure: Option<String>,
    /// Solve a clamped case with the ROM and the full-order structure, at the target and at the speeds of
    /// `--speeds` (else the points of the full order's continuation), or trim a free aircraft with both at the
    /// case's speed; writes compare.json and compare.csv.
    #[arg(long)]
    pub compare_full: bool,
    /// Speeds of `--compare-full` [m/s] as A:B:STEP.
    #[arg(long)]
    pub speeds: Option<String>,
    /// Modes of the full-order Newton's aerodynamic stiffness (default: the ROM's mode count, else 6; for a
    /// free aircraft's trim at least 12).
    #[arg(long)]
    pub modes: Option<usize>,
}

/// The speeds of `--speeds A:B:STEP` [m/s], A to B inclusive.
pub(crate) fn parse_speeds(text: &str) -> anyhow::Result<Vec<f64>> {
    let v: Vec<f64> = text
        .split(':')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .with_context(|| format!("--speeds {text}: expected A:B:STEP in m/s"))?;
    let [a, b, h] = v[..] else {
        anyhow::bail!("--speeds {text}: expected A:B:STEP in m/s");
    };
    if !(a > 0.0 && b >= a && h > 0.0 && a.is_finite() && b.is_finite()) {
        anyhow::bail!("--speeds {text}: need 0 < A <= B and STEP > 0");
    }
    let n = ((b - a) / h + 1e-9).floor() as usize;
    Ok((0..=n).map(|k| a + k as f64 * h).collect())
}

/// `--structure full` and `--compare-full` on a clamped case.
fn run_full(args: &TrimArgs, case: &AeroelasticCase, out: &Path) -> anyhow::Result<()> {
    use crate::aeroelastic::continuation::PathSummary;
    use crate::app::full_order_run as fo;
    let rom = case.read_rom();
    let rom = match (rom, args.compare_full || case.decks.is_empty()) {
        (Ok(r), _) => Some(r),
        (Err(e), true) => return Err(e.into()),
        (Err(_), false) => None,
    };
    let decks = fo::deck_paths(case, rom.as_ref())?;
    let spc = fo::spc_of(case, rom.as_ref())?;
    let model = fo::load_model(case, &decks)?;
    let s = fo::clamped_structure(case, &model, spc)?;
    let m = args.modes.unwrap_or_else(|| {
        let m = rom.as_ref().map_or(6, |r| r.m());
        if case.clamped {
            m
        } else {
            m.max(fo::TRIM_NEWTON_MODES)
        }
    });
    let ac = fo::full_order_aircraft(case, &s, m)?;
    crate::app::progress::note(&format!(
        "full-order structure: {} (SPC set {spc}, {} free DOFs), Newton basis of {m} modes: {}",
        decks
            .iter()
            .map(|d| d.display().to_string())
            .collect::<Vec<_>>()
            .join(", "),
        s.n_free(),
        ac.basis.names.join(", ")
    ));
    if !case.clamped {
        return run_full_trim(args, case, out, rom.as_ref(), &ac, spc);
    }
    let pb = bar("full-order continuation {bar:30} {pos} points {elapsed_precise} {msg}");
    let (path, sol) = fo::full_clamped_path(&ac, fo::clamped_setup(case, &s), &pb)?;
    pb.finish_and_clear();
    let mut rep = fo::full_static_report(case, &ac, &sol);
    rep.path = path.points.clone();
    rep.cutbacks = path.cutbacks;
    write_json(&out.join("static.json"), &rep)?;
    write_json(&out.join("path.json"), &path.points)?;
    write_path(out, "static", &path.points)?;
    write_full_vtk(out, "static", &case.title, &sol.point, &s, &sol.state)?;
    if args.json && !args.compare_full {
        let doc = serde_json::json!({ "static": rep, "path": path.points });
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else if !args.json {
        println!(
            "full-order static aeroelastic solution of {} at {:.3} m/s, alpha {:.3} deg",
            rep.title, rep.speed_m_s, rep.alpha_deg
        );
        for t in &rep.tips {
            println!(
                "  {} tip (grid {}): deflection {:.5} m ({:.2} % of the half span), twist {:.4} deg",
                t.side, t.grid, t.deflection_m, t.deflection_percent_half_span, t.twist_deg
            );
        }
        println!(
            "  root force ({:.4}, {:.4}, {:.4}) N, root moment ({:.4}, {:.4}, {:.4}) N m",
            rep.root_force_n[0],
            rep.root_force_n[1],
            rep.root_force_n[2],
            rep.root_moment_nm[0],
            rep.root_moment_nm[1],
            rep.root_moment_nm[2]
        );
        println!(
            "  path: {} points, {} Newton iterations, {} lattice solves in all, {} cutbacks, {:.2} s",
            path.points.len(),
            path.points.iter().map(|p| p.iterations).sum::<usize>(),
            path.points.iter().map(|p| p.evaluations).sum::<usize>(),
            path.cutbacks,
            path.points.iter().map(|p| p.seconds).sum::<f64>()
        );
        for p in &path.points {
            println!(
                "    U {:7.3} m/s: tip {:?} m, twist {:?} deg, lift {:.3} N, root bending {:.3} N m, stiffness ratio {}",
                p.condition.speed_m_s,
                p.summary.tip_deflection_m,
                p.summary.tip_twist_deg,
                p.summary.lift_n,
                p.summary.root_bending_n_m,
                p.lowest_stiffness.as_ref().map_or("-".into(), |l| format!(
                    "{:.4} ({})",
                    l.ratio,
                    l.describe()
                ))
            );
        }
    }
    if !args.compare_full {
        return Ok(());
    }
    let rom = rom.context("--compare-full needs the ROM")?;
    // the speeds: the list, else the path's points; the full order at each by the continuation's guesses
    let speeds: Vec<f64> = match &args.speeds {
        Some(t) => parse_speeds(t)?,
        None => path.points.iter().map(|p| p.condition.speed_m_s).collect(),
    };
    let mut rows = Vec::new();
    let mut full =
        crate::aeroelastic::full_order::FullClamped::new(&ac, fo::clamped_setup(case, &s))?;
    let mut guess = crate::statics::State::reference(&s);
    let mut from = 0.0;
    let pb = bar("ROM against full {bar:30} {pos}/{len} {elapsed_precise}");
    pb.set_length(speeds.len() as u64);
    for &u in &speeds {
        let lambda = (u / case.speed_m_s).powi(2);
        let f = full
            .solve_between(from, lambda, &guess, 5, &crate::progress::Silent)
            .with_context(|| format!("full order at {u} m/s"))?;
        (guess, from) = (f.state.clone(), lambda);
        let mut c = case.clone();
        c.set_speed(u);
        let rac = c.aircraft(&rom)?;
        let r: Result<PathSummary, String> =
            crate::app::aeroelastic_run::clamped(&c, &rac, &crate::progress::Silent)
                .map(|(sol, _)| fo::rom_summary(&c, &rac, &sol))
                .map_err(|e| e.to_string());
        rows.push(fo::compare_row(u, r, f.summary));
        pb.inc(1);
    }
    pb.finish_and_clear();
    write_json(&out.join("compare.json"), &rows)?;
    write_atomic(&out.join("compare.csv"), fo::compare_csv(&rows).as_bytes())?;
    if args.json {
        let doc = serde_json::json!({ "static": rep, "path": path.points, "compare": rows });
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        println!("\nROM against full order (first tip; differences ROM - full):");
        println!(
            "{:>8} {:>11} {:>11} {:>8} {:>10} {:>10} {:>9} {:>10} {:>8} {:>12} {:>8}",
            "U_m_s",
            "rom_tip_m",
            "full_tip_m",
            "diff_%",
            "rom_tw_deg",
            "full_tw_deg",
            "diff_deg",
            "full_lift_N",
            "diff_%",
            "full_root_Nm",
            "diff_%"
        );
        for r in &rows {
            let nan = f64::NAN;
            let rz = r.rom.as_ref().map_or(nan, |p| p.tip_deflection_m[0]);
            let rt = r.rom.as_ref().map_or(nan, |p| p.tip_twist_deg[0]);
            println!(
                "{:>8.3} {:>11.5} {:>11.5} {:>8.3} {:>10.4} {:>10.4} {:>9.4} {:>10.3} {:>8.3} {:>12.3} {:>8.3}{}",
                r.speed_m_s,
                rz,
                r.full.tip_deflection_m[0],
                r.tip_deflection_difference_percent[0],
                rt,
                r.full.tip_twist_deg[0],
                r.tip_twist_difference_deg[0],
                r.full.lift_n,
                r.lift_difference_percent,
                r.full.root_bending_n_m,
                r.root_bending_difference_percent,
                r.rom_error
                    .as_ref()
                    .map_or(String::new(), |e| format!("  ROM failed: {e}"))
            );
        }
    }
    Ok(())
}

/// `--structure full` and `--compare-full` on a free aircraft's trim case: the full-order trim at the case's
/// speed (trim.json with the structure's fields, trim_path.csv, trim_lattice.vtk, trim_structure.vtk) and, with
/// `--compare-full`, the ROM's trim beside it (compare.json, compare.csv).
fn run_full_trim(
    args: &TrimArgs,
    case: &AeroelasticCase,
    out: &Path,
    rom: Option<&crate::rom::model::ReducedModel>,
    ac: &crate::aeroelastic::full_order::FullOrderAircraft,
    spc: u32,
) -> anyhow::Result<()> {
    use crate::app::full_order_run as fo;
    if args.speeds.is_some() {
        anyhow::bail!(
            "--speeds is for a clamped case's --compare-full (a trim compares at the case's speed)"
        );
    }
    let t = case
        .trim
        .as_ref()
        .context("the case has no [trim] table (and is not clamped)")?;
    let s = ac.structure;
    let pb = bar("full-order trim {bar:30} {pos}/{len} {elapsed_precise}");
    let sol = fo::full_trim_at(case, ac, case.speed_m_s, t.guess, &pb)?;
    pb.finish_and_clear();
    let rep = fo::full_trim_report(case, ac, &sol, case.speed_m_s, spc);
    write_json(&out.join("trim.json"), &rep)?;
    write_path(out, "trim", &rep.trim.path)?;
    write_full_vtk(out, "trim", &case.title, &sol.point, s, &sol.state)?;
    if !args.json {
        suspend(|| {
            println!(
                "full-order structure held at grid {:?} (SPC set {spc}, {} free DOFs)",
                rep.reference_grids, rep.free_dofs
            );
            print_trim(&rep.trim);
        });
    }
    note_stall("", &rep.trim.stall);
    if !args.compare_full {
        if args.json {
            println!("{}", serde_json::to_string_pretty(&rep)?);
        }
        return Ok(());
    }
    let rom = rom.context("--compare-full needs the ROM")?;
    let rac = case.aircraft(rom)?;
    let pb = bar("ROM trim Newton {bar:30} {pos}/{len} {elapsed_precise}");
    let r = trim_at(case, &rac, case.speed_m_s, t.guess, &pb);
    pb.finish_and_clear();
    let tips = crate::app::aeroelastic_run::tip_grids(case, rom);
    let total = |v: &mut dyn Iterator<Item = f64>| v.sum::<f64>();
    let full_trim = [
        sol.alpha_rad.to_degrees(),
        sol.elevator_rad.to_degrees(),
        total(&mut sol.motor_thrust_n.iter().copied()),
    ];
    let (summary, rom_trim) = match &r {
        Ok((rs, _)) => (
            Ok(fo::rom_trim_summary(&rac, rs, &tips)),
            Some([
                rs.alpha_rad.to_degrees(),
                rs.elevator_rad.to_degrees(),
                total(&mut rs.point.thrust_n.iter().copied()),
            ]),
        ),
        Err(e) => (Err(e.to_string()), None),
    };
    let rows = vec![
        fo::compare_row(case.speed_m_s, summary, sol.summary.clone())
            .with_trim(rom_trim, full_trim),
    ];
    write_json(&out.join("compare.json"), &rows)?;
    write_atomic(&out.join("compare.csv"), fo::compare_csv(&rows).as_bytes())?;
    if args.json {
        let doc = serde_json::json!({ "trim": rep, "compare": rows });
        println!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    let row = &rows[0];
    let nan = [f64::NAN; 3];
    let (a, b, d) = (
        row.rom_trim.unwrap_or(nan),
        full_trim,
        row.trim_difference.unwrap_or(nan),
    );
    println!(
        "\nROM against full order at {:.3} m/s (differences ROM - full):",
        case.speed_m_s
    );
    println!(
        "  alpha      ROM {:>9.4} deg  full {:>9.4} deg  diff {:>8.4} deg",
        a[0], b[0], d[0]
    );
    println!(
        "  elevator   ROM {:>9.4} deg  full {:>9.4} deg  diff {:>8.4} deg",
        a[1], b[1], d[1]
    );
    println!(
        "  thrust     ROM {:>9.4} N    full {:>9.4} N    diff {:>8.3} %",
        a[2], b[2], d[2]
    );
    for (k, f) in row.full.tip_deflection_m.iter().enumerate() {
        let rz = row.rom.as_ref().map_or(f64::NAN, |p| p.tip_deflection_m[k]);
        let rt = row.rom.as_ref().map_or(f64::NAN, |p| p.tip_twist_deg[k]);
        println!(
            "  tip {}     ROM {:>9.5} m    full {:>9.5} m    diff {:>8.3} %; twist ROM {:.4} deg, full {:.4} deg",
            k + 1,
            rz,
            f,
            row.tip_deflection_difference_percent[k],
            rt,
            row.full.tip_twist_deg[k]
        );
    }
    let (rl, rb) = row
        .rom
        .as_ref()
        .map_or((f64::NAN, f64::NAN), |p| (p.lift_n, p.root_bending_n_m));
    println!(
        "  lift       ROM {rl:>9.3} N    full {:>9.3} N    diff {:>8.3} %",
        row.full.lift_n, row.lift_difference_percent
    );
    println!(
        "  root bending (half aircraft y > 0) ROM {rb:.3} N m, full {:.3} N m, diff {:.3} %",
        row.full.root_bending_n_m, row.root_bending_difference_percent
    );
    if let Some(e) = &row.rom_error {
        println!("  ROM failed: {e}");
    }
    Ok(())
}

/// `<stem>_lattice.vtk` and `<stem>_structure.vtk` of a full-order solution: its lattice at `point` and the
/// deformed structure `s` at `state`.
fn write_full_vtk(
    out: &Path,
    stem: &str,
    title: &str,
    point: &crate::aeroelastic::full_order::aircraft::FullPoint,
    s: &crate::fe::structure::Structure<'_>,
    state: &crate::statics::State,
) -> anyhow::Result<()> {
    let snap = crate::app::aero_run::Snapshot {
        step: 0,
        surfaces: point.lattice.surfaces.surfaces.clone(),
        gamma: point.panel.gamma.clone(),
        wakes: vec![],
    };
    write_atomic(
        &out.join(format!("{stem}_lattice.vtk")),
        crate::app::aero_vtk::snapshot_vtk(&snap, title).as_bytes(),
    )?;
    write_atomic(
        &out.join(format!("{stem}_structure.vtk")),
        crate::app::full_order_run::full_structure_vtk(title, s, state).as_bytes(),
    )?;
    Ok(())
}

pub(crate) fn out_dir(case: &Path, out: &Option<PathBuf>) -> PathBuf {
    out.clone().unwrap_or_else(|| {
        PathBuf::from("outputs").join("flight").join(
            case.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "case".into()),
        )
    })
}

fn print_trim(r: &TrimReport) {
    println!(
        "trim of {} at {:.2} m/s, rho {:.5} kg/m^3, mass {:.4} kg",
        r.title, r.speed_m_s, r.density_kg_m3, r.mass_kg
    );
    println!("  alpha (pitch)   {:>9.4} deg", r.alpha_deg);
    println!("  elevator        {:>9.4} deg", r.elevator_deg);
    let total: f64 = r.thrust_n.iter().map(|t| t.1).sum();
    println!(
        "  thrust          {:>9.4} N in all, per motor: {}",
        total,
        r.thrust_n
            .iter()
            .map(|(n, t)| format!("{n} {t:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for t in &r.tips {
        println!(
            "  {} tip (grid {}) deflection {:.4} m = {:.2} % of the half span, displacement ({:.4}, {:.4}, {:.4}) m, twist {:.3} deg",
            t.side,
            t.grid,
            t.deflection_m,
            t.deflection_percent_half_span,
            t.displacement_m[0],
            t.displacement_m[1],
            t.displacement_m[2],
            t.twist_deg
        );
    }
    let c = &r.coefficients;
    println!(
        "  CL {:.5}  CD {:.5} (induced {:.5}, viscous {:.5})  L/D {:.2}",
        c.cl, c.cd, c.cd_induced, c.cd_viscous, c.l_over_d
    );
    println!(
        "  lateral residuals (not trimmed): Fy {:.3e} N, Mx {:.3e} N m, Mz {:.3e} N m",
        r.lateral_residuals[0], r.lateral_residuals[1], r.lateral_residuals[2]
    );
    println!(
        "  {} Newton iterations ({} with a forward-difference Jacobian), {} lattice solves, {:.2} s",
        r.iterations, r.jacobians, r.evaluations, r.wall_time_s
    );
}

/// Run `flexrom trim`.
pub fn run(args: &TrimArgs) -> anyhow::Result<()> {
    let mut case = AeroelasticCase::from_file(&args.case, args.rom.as_deref())?;
    if let Some(u) = args.speed {
        if !(u > 0.0 && u.is_finite()) {
            anyhow::bail!("--speed {u}: must be a positive speed in m/s");
        }
        case.set_speed(u);
    }
    case.allow_unstable = args.allow_unstable;
    let full = match args.structure.as_deref() {
        Some("full") => true,
        Some("rom") => false,
        Some(other) => anyhow::bail!("--structure {other}: expected `rom` or `full`"),
        None => case.structure == StructureKind::Full,
    };
    if args.speeds.is_some() && !args.compare_full {
        anyhow::bail!("--speeds is for --compare-full");
    }
    let out = out_dir(&args.case, &args.out);
    if full || args.compare_full {
        std::fs::create_dir_all(&out)
            .with_context(|| format!("cannot create {}", out.display()))?;
        return run_full(args, &case, &out);
    }
    let rom = case.read_rom()?;
    let ac = case.aircraft(&rom)?;
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    if case.clamped {
        let pb = bar("static aeroelastic Newton {bar:30} {pos}/{len} {elapsed_precise}");
        let (sol, solver) = clamped(&case, &ac, &pb)?;
        pb.finish_and_clear();
        let rep = static_report(&case, &ac, &sol);
        write_json(&out.join("static.json"), &rep)?;
        write_path(&out, "static", &rep.path)?;
        if let Some(d) = &rep.unstable {
            crate::app::progress::note(&format!(
                "warning: this equilibrium is UNSTABLE: it lies past the static divergence near {:.2} m/s \
                 (stiffness ratio {:.3}: {})",
                d.speed_m_s,
                d.mode.ratio,
                d.mode.describe()
            ));
        }
        note_stall("", &rep.stall);
        let (lat, st) = steady_vtk(&case.title, &rom, &sol.point);
        write_atomic(&out.join("static_lattice.vtk"), lat.as_bytes())?;
        write_atomic(&out.join("static_structure.vtk"), st.as_bytes())?;
        if args.json {
            println!("{}", serde_json::to_string_pretty(&rep)?);
        } else {
            println!(
                "static aeroelastic solution of {} at {:.3} m/s, alpha {:.3} deg",
                rep.title, rep.speed_m_s, rep.alpha_deg
            );
            for t in &rep.tips {
                println!(
                    "  {} tip (grid {}): deflection {:.5} m ({:.2} % of the half span), twist {:.4} deg",
                    t.side, t.grid, t.deflection_m, t.deflection_percent_half_span, t.twist_deg
                );
            }
            let c = &rep.coefficients;
            println!(
                "  CL {:.5}  CD_induced {:.6}  CD_viscous {:.6}",
                c.cl, c.cd_induced, c.cd_viscous
            );
            println!(
                "  root force ({:.4}, {:.4}, {:.4}) N, root moment ({:.4}, {:.4}, {:.4}) N m",
                rep.root_force_n[0],
                rep.root_force_n[1],
                rep.root_force_n[2],
                rep.root_moment_nm[0],
                rep.root_moment_nm[1],
                rep.root_moment_nm[2]
            );
            println!(
                "  {} Newton iterations, {:.2} s",
                rep.iterations, rep.wall_time_s
            );
        }
        if case.time.is_some() {
            let pb = bar("time steps {bar:40} {pos}/{len} {elapsed_precise} eta {eta}");
            let rec = time_run(&case, &ac, solver, sol.point, &pb)?;
            pb.finish_and_clear();
            write_history(&case, &out, &rec, "")?;
            if let Some(why) = &rec.stopped {
                anyhow::bail!(
                    "{why} (history so far in {})",
                    out.join("history.csv").display()
                );
            }
        }
        return Ok(());
    }
    let t = case
        .trim
        .as_ref()
        .context("the case has no [trim] table (and is not clamped)")?;
    let pb = bar("trim Newton {bar:30} {pos}/{len} {elapsed_precise}");
    let (sol, _) = trim_at(&case, &ac, case.speed_m_s, t.guess, &pb)?;
    pb.finish_and_clear();
    let rep = trim_report(&case, &ac, &sol, case.speed_m_s);
    write_json(&out.join("trim.json"), &rep)?;
    write_path(&out, "trim", &rep.path)?;
    let (lat, st) = steady_vtk(&case.title, &rom, &sol.point);
    write_atomic(&out.join("trim_lattice.vtk"), lat.as_bytes())?;
    write_atomic(&out.join("trim_structure.vtk"), st.as_bytes())?;
    if !args.json {
        suspend(|| print_trim(&rep));
    }
    note_stall("", &rep.stall);
    let mut sweep = SweepReport {
        sweep: vec![],
        lowest_speed_without_stall_m_s: None,
    };
    if !args.no_sweep && !t.sweep_speeds_m_s.is_empty() {
        let pb = bar("trim sweep {bar:30} {pos}/{len} {elapsed_precise}");
        let guess = [sol.alpha_rad, sol.elevator_rad, sol.thrust_n];
        sweep = trim_sweep(&case, &ac, &t.sweep_speeds_m_s, guess, &pb)?;
        pb.finish_and_clear();
        write_sweep(&out, &sweep)?;
        if !args.json {
            suspend(|| print_sweep(&sweep));
        }
    }
    if args.json {
        let doc = serde_json::json!({
            "trim": rep,
            "sweep": sweep.sweep,
            "lowest_speed_without_stall_m_s": sweep.lowest_speed_without_stall_m_s,
        });
        println!("{}", serde_json::to_string_pretty(&doc)?);
    }
    Ok(())
}

/// The stall check of a solution on stderr: one line per surface with stalled strips, or how close it is (after
/// `label`, which may be empty).
pub fn note_stall(label: &str, stall: &StallReport) {
    for line in stall.lines() {
        note(&format!("{label}{line}"));
    }
}

/// The sweep's lowest speed without stall, in words.
fn lowest_without_stall(sweep: &SweepReport) -> String {
    match sweep.lowest_speed_without_stall_m_s {
        Some(u) => format!("the lowest speed that trims without stall: {u:.2} m/s"),
        None => "every speed of the sweep trims with stalled sections".into(),
    }
}

/// The sweep's table on stdout.
fn print_sweep(report: &SweepReport) {
    let sweep = &report.sweep;
    println!("\ntrim sweep ({} speeds):", sweep.len());
    println!(
        "{:>8} {:>10} {:>12} {:>12} {:>12} {:>12} {:>8} {:>8} {:>8} {:>8} {:>10}",
        "U_m_s",
        "alpha_deg",
        "elevator_deg",
        "thrust_N",
        "tip_left_m",
        "tip_right_m",
        "CL",
        "L/D",
        "time_s",
        "stalled",
        "cl/cl_max"
    );
    for r in sweep {
        let tip = |k: usize| r.tips.get(k).map_or(f64::NAN, |t| t.deflection_m);
        println!(
            "{:>8.2} {:>10.4} {:>12.4} {:>12.4} {:>12.4} {:>12.4} {:>8.4} {:>8.2} {:>8.2} {:>8} {:>10.3}",
            r.speed_m_s,
            r.alpha_deg,
            r.elevator_deg,
            r.thrust_n.iter().map(|t| t.1).sum::<f64>(),
            tip(0),
            tip(1),
            r.coefficients.cl,
            r.coefficients.l_over_d,
            r.wall_time_s,
            r.stall.stalled_sections(),
            r.stall.max_cl_over_cl_max
        );
    }
    println!("{}", lowest_without_stall(report));
}

/// `trim_sweep.csv`, `trim_sweep.json` and plots of alpha, elevator, thrust and tip deflection against speed (the
/// speeds with stalled sections marked as a series of their own).
fn write_sweep(out: &Path, report: &SweepReport) -> anyhow::Result<()> {
    let sweep = &report.sweep;
    write_json(&out.join("trim_sweep.json"), report)?;
    let mut csv = String::from(
        "speed_m_s,alpha_deg,elevator_deg,thrust_total_n,tip_left_z_m,tip_right_z_m,tip_left_pct,tip_right_pct,cl,cd,l_over_d,iterations,jacobians,lattice_solves,stalled_sections,max_cl_over_cl_max\n",
    );
    for r in sweep {
        let tip = |k: usize| {
            r.tips.get(k).map_or((f64::NAN, f64::NAN), |t| {
                (t.deflection_m, t.deflection_percent_half_span)
            })
        };
        csv.push_str(&format!(
            "{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.4},{:.4},{:.6},{:.6},{:.4},{},{},{},{},{:.6}\n",
            r.speed_m_s,
            r.alpha_deg,
            r.elevator_deg,
            r.thrust_n.iter().map(|t| t.1).sum::<f64>(),
            tip(0).0,
            tip(1).0,
            tip(0).1,
            tip(1).1,
            r.coefficients.cl,
            r.coefficients.cd,
            r.coefficients.l_over_d,
            r.iterations,
            r.jacobians,
            r.evaluations,
            r.stall.stalled_sections(),
            r.stall.max_cl_over_cl_max
        ));
    }
    write_atomic(&out.join("trim_sweep.csv"), csv.as_bytes())?;
    let col = |f: &dyn Fn(&TrimReport) -> f64| -> Vec<(f64, f64)> {
        sweep.iter().map(|r| (r.speed_m_s, f(r))).collect()
    };
    // (file stem, axis label, points over speed)
    type SweepPlot<'a> = (&'a str, &'a str, Vec<(f64, f64)>);
    let plots: [SweepPlot; 4] = [
        ("alpha", "alpha [deg]", col(&|r| r.alpha_deg)),
        ("elevator", "elevator [deg]", col(&|r| r.elevator_deg)),
        (
            "thrust",
            "total thrust [N]",
            col(&|r| r.thrust_n.iter().map(|t| t.1).sum()),
        ),
        (
            "tip",
            "tip deflection [m]",
            col(&|r| {
                r.tips
                    .iter()
                    .map(|t| t.deflection_m)
                    .fold(f64::NEG_INFINITY, f64::max)
            }),
        ),
    ];
    let stalled = |pts: &[(f64, f64)]| -> Vec<(f64, f64)> {
        pts.iter()
            .zip(sweep)
            .filter(|(_, r)| !r.stall.stalled.is_empty())
            .map(|(p, _)| *p)
            .collect()
    };
    for (name, label, pts) in &plots {
        let marked = stalled(pts);
        let mut series = vec![Series { name, points: pts }];
        if !marked.is_empty() {
            series.push(Series {
                name: "stalled sections (cl > cl_max)",
                points: &marked,
            });
        }
        for ext in ["svg", "png"] {
            plot_series(
                &out.join(format!("trim_sweep_{name}.{ext}")),
                &format!("trim: {label} against speed"),
                "speed [m/s]",
                label,
                &series,
                false,
            )
            .map_err(|e| anyhow::anyhow!("plot {name}: {e}"))?;
        }
    }
    Ok(())
}

/// `history.csv`, tip and pitch plots and the VTK series of a time run; its wall times on stderr, after
/// `label` (the case's name when several run at once; may be empty).
pub fn write_history(
    case: &AeroelasticCase,
    out: &Path,
    rec: &crate::app::aeroelastic_run::TimeRecord,
    label: &str,
) -> anyhow::Result<()> {
    write_atomic(
        &out.join("history.csv"),
        history_csv(case, &rec.rows).as_bytes(),
    )?;
    let n_tips = rec.rows.first().map_or(0, |r| r.tip_m.len());
    let tips: Vec<Vec<(f64, f64)>> = (0..n_tips)
        .map(|k| rec.rows.iter().map(|r| (r.t_s, r.tip_m[k])).collect())
        .collect();
    let names: Vec<String> = (0..n_tips)
        .map(|k| {
            if n_tips == 2 {
                ["left tip", "right tip"][k].to_string()
            } else {
                format!("tip {}", k + 1)
            }
        })
        .collect();
    let series: Vec<Series> = tips
        .iter()
        .zip(&names)
        .map(|(p, n)| Series { name: n, points: p })
        .collect();
    if !series.is_empty() {
        for ext in ["svg", "png"] {
            plot_series(
                &out.join(format!("tip_deflection.{ext}")),
                &format!("{}: tip deflection", case.title),
                "t [s]",
                "tip z [m]",
                &series,
                false,
            )
            .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
        }
    }
    let mut pvd = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
    );
    let dt = case.time.as_ref().map_or(0.0, |t| t.dt_s);
    let mut written = Vec::with_capacity(rec.vtk.len());
    for (step, text) in &rec.vtk {
        let name = crate::output::series_file("lattice", 5, *step as u64, "vtk");
        write_atomic(&out.join(&name), text.as_bytes())?;
        pvd.push_str(&format!(
            "<DataSet timestep=\"{:.6}\" file=\"{name}\"/>\n",
            *step as f64 * dt
        ));
        written.push(name);
    }
    pvd.push_str("</Collection>\n</VTKFile>\n");
    let pvd_path = out.join("lattice.pvd");
    if !rec.vtk.is_empty() {
        write_atomic(&pvd_path, pvd.as_bytes())?;
    } else if pvd_path.is_file() {
        // no snapshots this time: an earlier run's collection would list files that are gone
        std::fs::remove_file(&pvd_path)
            .with_context(|| format!("cannot remove {}", pvd_path.display()))?;
    }
    crate::output::remove_stale_series(out, "lattice", 5, "vtk", &written)
        .with_context(|| format!("cannot remove the earlier snapshots in {}", out.display()))?;
    crate::app::progress::note(&format!(
        "{label}{} steps in {:.2} s (lattice {:.2} s, structure {:.2} s, coupling {:.2} s); work: aero {:.4e} J, thrust {:.4e} J, damping {:.4e} J",
        rec.steps,
        rec.wall_time_s,
        rec.timing_s[0],
        rec.timing_s[1],
        rec.timing_s[2],
        rec.work_j[0],
        rec.work_j[1],
        rec.work_j[2]
    ));
    let (ls, ph) = (&rec.lattice, &rec.lattice.phase_s);
    crate::app::progress::note(&format!(
        "{label}lattice: {} solves, {} assemblies, {} factorizations, {} GMRES iterations; wake {:.2} s, right-hand side {:.2} s, solve {:.2} s, loads {:.2} s",
        ls.steps,
        ls.assemblies,
        ls.factorizations,
        ls.gmres_iterations,
        ph.wake_s,
        ph.rhs_s,
        ph.solve_s,
        ph.loads_s
    ));
    Ok(())
}
