//! `flexrom trim CASE.toml [--rom FILE] [--out DIR] [--speed U] [--json] [--no-sweep] [--structure rom|full]
//! [--compare-full [--speeds A:B:STEP]] [--modes M]`: the steady aeroelastic solution of a case. A free
//! aircraft is trimmed in level flight (and over the case's speed sweep); a clamped wing gets its static
//! aeroelastic equilibrium and, with a `[time]` table, its time response from a perturbation. Each solution's
//! stall check (`aeroelastic::stall`) goes into its report and one line per stalled surface onto stderr; the sweep
//! reports the lowest speed that trims without stall. `--structure full` solves a clamped wing on the deck's
//! corotational structure (continuation in the dynamic pressure; with a `[time]` table its time response on the
//! same structure, the disturbance through the ROM's modes), or trims a free aircraft on it (held at the
//! grid its SPC set fixes; no speed sweep); `--compare-full` solves it with both and writes compare.json and
//! compare.csv.

use crate::aeroelastic::stall::StallReport;
use crate::app::aeroelastic_case::{AeroelasticCase, StructureKind};
use crate::app::aeroelastic_path::write_path;
use crate::app::aeroelastic_run::{
    SweepReport, TrimReport, clamped, history_csv, next_guess, static_report, steady_vtk, time_run,
    trim_at, trim_report, trim_sweep,
};
use crate::app::progress::{bar, note, suspend};
use crate::output::plot::{Series, plot_series};
use crate::output::{write_atomic, write_json};
use anyhow::Context;
use std::path::{Path, PathBuf};

/// Arguments of `flexrom trim`.
#[derive(Debug, clap::Args)]
pub struct TrimArgs {
    /// The aeroelastic case (TOML; format in bdf-examples/flight/README.md), or a Nastran deck with a static
    /// aeroelastic request (TRIM = / SOL 144) of a clamped wing: the TRIM's dynamic pressure Q at the AERO density
    /// gives the speed, ANGLEA the angle of attack; every other trim variable must be fixed at 0 (rates,
    /// accelerations, AESURF deflections), Mach 0. A case TOML beside the deck (DECK.toml) may add what the deck
    /// lacks; without one, give --rom.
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
    /// The structure of the steady solve (and of a clamped case's time response): `rom` (the reduced-order
    /// model) or `full` (the deck's corotational finite-element structure); default: the case's `structure` key,
    /// else `rom`.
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

/// One line of a clamped solution's root force [N] and moment [N m].
pub(crate) fn print_root_loads(force: &[f64], moment: &[f64]) {
    println!(
        "  root force ({:.4}, {:.4}, {:.4}) N, root moment ({:.4}, {:.4}, {:.4}) N m",
        force[0], force[1], force[2], moment[0], moment[1], moment[2]
    );
}

/// The monitor loads of a report as a small table (nothing without stations).
pub(crate) fn print_monitor_loads(rows: &[crate::app::monitor_loads::MonitorRow]) {
    if !rows.is_empty() {
        println!(
            "  monitor loads (outboard on inboard, station axes; monitors.json describes them):"
        );
        print!("{}", crate::app::monitor_loads::monitor_table(rows));
    }
}

/// The deck's MONPNT1 loads, one line each (nothing without them).
pub(crate) fn print_monitor_points(points: &[crate::app::deck_monitors::MonitorPointLoads]) {
    if points.is_empty() {
        return;
    }
    println!("  MONPNT1 (lattice loads of the AECOMP about the point, CD axes):");
    println!(
        "  {:<16} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "name", "Fx [N]", "Fy [N]", "Fz [N]", "Mx [N m]", "My [N m]", "Mz [N m]"
    );
    for p in points {
        let l = &p.loads;
        println!(
            "  {:<16} {:>12.5} {:>12.5} {:>12.5} {:>12.5} {:>12.5} {:>12.5}",
            p.name, l[0], l[1], l[2], l[3], l[4], l[5]
        );
    }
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

/// The effectors of an allocated trim, one line each: value, limits, the active one.
fn print_allocation(a: &crate::aeroelastic::allocation::AllocationReport) {
    use crate::aeroelastic::allocation::EffectorKind;
    use crate::math::qp::ActiveBound;
    println!(
        "  allocation by minimum effort ({} outer iterations, effort {:.4}, last change {:.1e} of an effort unit):",
        a.iterations, a.effort, a.last_change
    );
    for e in &a.effectors {
        let (unit, k) = match e.kind {
            EffectorKind::Surface => ("deg", 180.0 / std::f64::consts::PI),
            EffectorKind::Motor => ("N", 1.0),
        };
        let lim = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{:.4}", v * k));
        let active = match e.active {
            ActiveBound::None => "",
            ActiveBound::Lower => "  at its lower limit",
            ActiveBound::Upper => "  at its upper limit",
        };
        println!(
            "    {:<22} {:>9.4} {unit:<3} (limits {} to {}){active}",
            e.name,
            e.value * k,
            lim(e.lower),
            lim(e.upper)
        );
    }
}

pub(crate) fn print_trim(r: &TrimReport) {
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
    if let Some(a) = &r.allocation {
        print_allocation(a);
    }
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
    print_monitor_loads(&r.monitor_loads);
    print_monitor_points(&r.monitor_points);
    println!(
        "  {} Newton iterations ({} with a forward-difference Jacobian), {} lattice solves, {:.2} s",
        r.iterations, r.jacobians, r.evaluations, r.wall_time_s
    );
}

/// Run `flexrom trim`.
pub fn run(args: &TrimArgs) -> anyhow::Result<()> {
    let mut case = if crate::app::deck_analysis::is_deck(&args.case) {
        let (case, t) = crate::app::deck_analysis::deck_trim_case(&args.case, args.rom.as_deref())?;
        eprintln!(
            "{}: subcase {}, TRIM {} ({}): Q {} Pa at {} kg/m^3 = {:.6} m/s, alpha {:.6} deg",
            args.case.display(),
            t.subcase,
            t.trim_id,
            t.loc,
            t.q_pa,
            t.density_kg_m3,
            t.speed_m_s,
            t.alpha_rad.to_degrees()
        );
        case
    } else {
        AeroelasticCase::from_file(&args.case, args.rom.as_deref())?
    };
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
        return crate::cli::trim_full::run_full(args, &case, &out);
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
            print_root_loads(&rep.root_force_n, &rep.root_moment_nm);
            print_monitor_loads(&rep.monitor_loads);
            print_monitor_points(&rep.monitor_points);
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
        let guess = next_guess(&case, &sol);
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

/// The root bending moment history (SVG and PNG, `root_moment`): My and Mz (station axes) of every station
/// whose name starts with `root`, beside the tip plots.
fn root_moment_plot(
    case: &AeroelasticCase,
    out: &Path,
    rec: &crate::app::aeroelastic_run::TimeRecord,
    names: &[String],
) -> anyhow::Result<()> {
    let mut pts: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (k, n) in names
        .iter()
        .enumerate()
        .filter(|(_, n)| n.starts_with("root"))
    {
        for (c, axis) in [(4, "My"), (5, "Mz")] {
            pts.push((
                format!("{n} {axis}"),
                rec.rows
                    .iter()
                    .filter_map(|r| r.monitor.get(k).map(|m| (r.t_s, m[c])))
                    .collect(),
            ));
        }
    }
    if pts.is_empty() {
        return Ok(());
    }
    let series: Vec<Series> = pts
        .iter()
        .map(|(n, p)| Series { name: n, points: p })
        .collect();
    for ext in ["svg", "png"] {
        plot_series(
            &out.join(format!("root_moment.{ext}")),
            &format!("{}: root bending moment (station axes)", case.title),
            "t [s]",
            "moment [N m]",
            &series,
            false,
        )
        .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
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
    let monitor_names: Vec<String> = rec
        .monitors
        .as_ref()
        .map(|m| m.stations.iter().map(|s| s.name.clone()).collect())
        .unwrap_or_default();
    write_atomic(
        &out.join("history.csv"),
        history_csv(case, &rec.rows, &monitor_names).as_bytes(),
    )?;
    if let Some(m) = &rec.monitors {
        write_json(&out.join("monitors.json"), m)?;
        root_moment_plot(case, out, rec, &monitor_names)?;
        crate::app::progress::note(&format!(
            "{label}monitor loads at {} stations: {:.1} us per history row ({} rows, {:.3} s in all; the lattice took {:.1} ms per step)",
            monitor_names.len(),
            1e6 * rec.monitor_s / rec.monitor_rows.max(1) as f64,
            rec.monitor_rows,
            rec.monitor_s,
            1e3 * rec.timing_s[0] / rec.steps.max(1) as f64
        ));
    }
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
