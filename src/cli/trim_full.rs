//! `flexrom trim --structure full` and `--compare-full`: the case solved on the deck's corotational structure
//! (a clamped wing by the continuation in the dynamic pressure, a free aircraft trimmed with the structure held
//! at the grid its SPC set fixes), and with `--compare-full` beside the ROM's solution (compare.json,
//! compare.csv).

use crate::app::aeroelastic_case::AeroelasticCase;
use crate::app::aeroelastic_path::write_path;
use crate::app::aeroelastic_run::trim_at;
use crate::app::progress::{bar, suspend};
use crate::cli::trim::{
    TrimArgs, note_stall, parse_speeds, print_monitor_loads, print_monitor_points,
    print_root_loads, print_trim,
};
use crate::output::{write_atomic, write_json};
use anyhow::Context;
use std::path::Path;

/// `--structure full` and `--compare-full` on a clamped case.
pub(crate) fn run_full(args: &TrimArgs, case: &AeroelasticCase, out: &Path) -> anyhow::Result<()> {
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
    let m = args
        .modes
        .unwrap_or_else(|| fo::newton_modes(case, rom.as_ref()));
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
        print_root_loads(&rep.root_force_n, &rep.root_moment_nm);
        print_monitor_loads(&rep.monitor_loads);
        print_monitor_points(&rep.monitor_points);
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
        if case.time.is_some() {
            // the case's time response on the same structure (the ROM's case flies it after its static solve
            // too): from the static equilibrium, with the case's disturbance through the ROM's modes
            let pb = bar("full-order time steps {bar:40} {pos}/{len} {elapsed_precise} eta {eta}");
            let (rec, _) = crate::app::full_flight_run::full_time_run(
                case,
                &model,
                spc,
                m,
                rom.as_ref(),
                crate::dynamics::DynamicsOptions::default(),
                &pb,
            )?;
            pb.finish_and_clear();
            crate::cli::trim::write_history(case, out, &rec, "")?;
            if let Some(why) = &rec.stopped {
                anyhow::bail!(
                    "{why} (history so far in {})",
                    out.join("history.csv").display()
                );
            }
        }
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
