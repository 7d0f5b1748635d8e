//! `flexrom fly CASE.toml [--rom FILE] [--speed U] [--out DIR] [--structure rom|full]`: the free flexible aircraft
//! in the time domain: the trim of the case, then the coupled time loop with the case's control inputs and gusts,
//! thrust held at its trim value; the history (CSV, plots) and a ParaView series of the lattice and wake. A clamped
//! wing flies from its static aeroelastic solution. `flexrom fly DECK` flies a Nastran deck's gust request (SOL
//! 146, `GUST =`) through the same loop: the deck's case with its gust (`app::deck_gust`). With
//! `--structure full` the same loop flies the deck's corotational finite-element structure from its full-order
//! trim (`app::full_flight_run`), the body frame carried by the grid the ROM's SPC set clamps; a clamped wing from
//! its full-order static solution, the case's disturbance through the ROM's modes.

use crate::app::aeroelastic_case::AeroelasticCase;
use crate::app::aeroelastic_run::{
    HistoryRow, TimeRecord, clamped, static_report, time_run, trim_at, trim_report,
};
use crate::app::progress::{labelled_bar, note};
use crate::output::panels::{Panel, plot_panels};
use crate::output::plot::Series;
use crate::output::write_json;
use anyhow::Context;
use std::path::{Path, PathBuf};

/// Arguments of `flexrom fly`.
#[derive(Debug, clap::Args)]
pub struct FlyArgs {
    /// The aeroelastic case with `[trim]` (a free aircraft) and `[time]` tables (format in
    /// bdf-examples/flight/README.md), or a Nastran deck with a gust request (SOL 146, GUST = with its TLOAD1 or
    /// DLOAD and TABLED1): flown at the GUST's V and the AERO density; the case TOML beside the deck (DECK.toml)
    /// gives the [time] table and what else the deck lacks.
    pub case: PathBuf,
    /// The ROM file (overrides the case's `rom` key).
    #[arg(long)]
    pub rom: Option<PathBuf>,
    /// Flight speed [m/s] instead of the case's.
    #[arg(long)]
    pub speed: Option<f64>,
    /// Output folder (default: outputs/flight/<case name>, with `_full` for the full-order structure).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The structure in the loop: `rom` (the reduced-order model) or `full` (the deck's corotational
    /// finite-element structure in absolute coordinates, from the full-order trim; the body frame carried by the
    /// ROM's clamp grid; the decks and SPC set from the case's `deck`/`spc_set` or the ROM's provenance).
    #[arg(long, value_enum, default_value_t = FlyStructure::Rom)]
    pub structure: FlyStructure,
}

/// The structure `flexrom fly` flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FlyStructure {
    /// The reduced-order model.
    Rom,
    /// The full-order corotational finite-element structure.
    Full,
}

/// What one flight gives: the figures a reader looks at first (the pipeline's summary collects them).
#[derive(Debug, Clone, serde::Serialize)]
pub struct FlightSummary {
    /// The case's title.
    pub title: String,
    /// Output folder.
    pub out: PathBuf,
    /// Flight time simulated [s] and the wall time it took [s] (the wall times are printed and kept in
    /// `flexrom run`'s `timings.json`, not in the summary: a rerun must not change it).
    pub flight_s: f64,
    #[serde(skip)]
    pub wall_time_s: f64,
    /// Time steps taken and the time step [s].
    pub steps: usize,
    pub dt_s: f64,
    /// Trim: angle of attack and elevator [deg], tip deflections (left, right) [m, body z].
    pub trim_alpha_deg: f64,
    pub trim_elevator_deg: f64,
    pub trim_tip_m: Vec<f64>,
    /// Peak tip deflection [m] (either tip, body z) and as % of the half span.
    pub peak_tip_m: f64,
    pub peak_tip_percent_half_span: f64,
    /// Largest excursion of a tip from its trim deflection [m] (the dynamic tip deflection).
    pub dynamic_tip_m: f64,
    /// Pitch theta range [deg].
    pub pitch_min_deg: f64,
    pub pitch_max_deg: f64,
    /// Largest |roll phi| and |yaw psi| [deg] and lateral drift |y| [m].
    pub roll_max_deg: f64,
    pub yaw_max_deg: f64,
    pub side_max_m: f64,
    /// Work [J] of the aerodynamic loads, thrust and damping, and the energy balance residual [J] (change of the
    /// kinetic, strain and potential energy minus that work).
    pub work_aero_j: f64,
    pub work_thrust_j: f64,
    pub work_damping_j: f64,
    pub energy_residual_j: f64,
    /// Wall time [s] by part: lattice, structure (ROM, inertia, integration), coupling.
    #[serde(skip)]
    pub timing_s: [f64; 3],
    /// Mean sub-iterations per step, and the steps taken with sub-iterations that did not converge.
    pub mean_subiterations: f64,
    pub unconverged_steps: usize,
    /// Time steps at whose end some strip was past its polar's cl_max (or cl_min), and the largest cl / cl_max
    /// of any strip over the flight (the lattice is linear: flagged, not modelled; `aeroelastic::stall`).
    pub stalled_steps: usize,
    pub max_cl_over_cl_max: f64,
    /// Why the run stopped early (divergence), if it did.
    pub stopped: Option<String>,
}

/// Run `flexrom fly`.
pub fn run(args: &FlyArgs) -> anyhow::Result<()> {
    let mut case = if crate::app::deck_analysis::is_deck(&args.case) {
        if args.speed.is_some() {
            anyhow::bail!("--speed: the GUST card's V is the flight speed of `flexrom fly DECK`");
        }
        let (case, r) = crate::app::deck_gust::deck_gust_case(&args.case, args.rom.as_deref())?;
        note(&format!(
            "{}: GUST {} (subcase {}): WG {} rad, X0 {} m, V {} m/s, dynamic load {} ({} TLOAD1 time function{}),              density {} kg/m^3",
            r.loc,
            r.gust_id,
            r.subcase,
            r.wg,
            r.x0_m,
            r.speed_m_s,
            r.dload,
            r.functions.len(),
            if r.functions.len() == 1 { "" } else { "s" },
            r.density_kg_m3
        ));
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
    let full = args.structure == FlyStructure::Full;
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args
            .case
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "case".into());
        PathBuf::from("outputs").join("flight").join(if full {
            format!("{stem}_full")
        } else {
            stem
        })
    });
    let s = if full {
        fly_full_case(&case, &args.case, &out, "")?
    } else {
        fly_case(&case, &args.case, &out, "")?
    };
    println!(
        "{}: {:.2} s of flight in {:.1} s wall; peak tip deflection {:.4} m ({:.1} % of the half span, {:.4} m from \
         trim), pitch {:.3} .. {:.3} deg; energy balance residual {:.2e} J ({:.2e} of the aerodynamic work); {} steps \
         taken unconverged; {} steps with stalled sections (largest cl / cl_max {:.3}); results in {}",
        s.title,
        s.flight_s,
        s.wall_time_s,
        s.peak_tip_m,
        s.peak_tip_percent_half_span,
        s.dynamic_tip_m,
        s.pitch_min_deg,
        s.pitch_max_deg,
        s.energy_residual_j,
        s.energy_residual_j / s.work_aero_j.abs().max(1e-300),
        s.unconverged_steps,
        s.stalled_steps,
        s.max_cl_over_cl_max,
        out.display()
    );
    if let Some(why) = &s.stopped {
        anyhow::bail!(
            "{why} (history so far in {})",
            out.join("history.csv").display()
        );
    }
    Ok(())
}

/// Trim the free aircraft of `case` (read from `path`), fly it for the case's duration and write the results into
/// `out`: trim.json, history.csv, response and tip plots (SVG and PNG), the ParaView series. A clamped wing flies
/// from its static aeroelastic solution instead (static.json in place of trim.json; the trim's alpha is the
/// tunnel's, the elevator 0). A divergence ends the flight early: the results so far are written and the summary
/// says why (`stopped`). `label` heads the progress bars and the trim line (the case's name when several fly at
/// once; may be empty).
pub fn fly_case(
    case: &AeroelasticCase,
    path: &Path,
    out: &Path,
    label: &str,
) -> anyhow::Result<FlightSummary> {
    if case.clamped {
        return fly_clamped(case, path, out, label);
    }
    let t = case.trim.clone().with_context(|| {
        format!(
            "{}: the case has no [trim] table: `fly` starts from the trim",
            path.display()
        )
    })?;
    let tc = case
        .time
        .clone()
        .with_context(|| format!("{}: the case has no [time] table", path.display()))?;
    let rom = case.read_rom()?;
    let ac = case.aircraft(&rom)?;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let pb = labelled_bar(
        "{prefix}trim Newton {bar:30} {pos}/{len} {elapsed_precise}",
        label,
    );
    let (sol, solver) = trim_at(case, &ac, case.speed_m_s, t.guess, &pb)?;
    pb.finish_and_clear();
    let rep = trim_report(case, &ac, &sol, case.speed_m_s);
    write_json(&out.join("trim.json"), &rep)?;
    note(&format!(
        "{label}trim at {:.2} m/s: alpha {:.4} deg, elevator {:.4} deg, thrust {:.4} N per unit share, {} iterations",
        case.speed_m_s, rep.alpha_deg, rep.elevator_deg, sol.thrust_n, rep.iterations
    ));
    super::trim::note_stall(&format!("{label}trim: "), &rep.stall);
    let pb = labelled_bar(
        "{prefix}time steps {bar:40} {pos}/{len} {elapsed_precise} eta {eta}",
        label,
    );
    let rec = time_run(case, &ac, solver, sol.point, &pb)?;
    pb.finish_and_clear();
    summarize(
        case,
        out,
        &rec,
        tc.dt_s,
        [rep.alpha_deg, rep.elevator_deg],
        label,
    )
}

/// [`fly_case`] of a clamped wing: its static aeroelastic solution, then the same time loop.
fn fly_clamped(
    case: &AeroelasticCase,
    path: &Path,
    out: &Path,
    label: &str,
) -> anyhow::Result<FlightSummary> {
    let tc = case
        .time
        .clone()
        .with_context(|| format!("{}: the case has no [time] table", path.display()))?;
    let rom = case.read_rom()?;
    let ac = case.aircraft(&rom)?;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let pb = labelled_bar(
        "{prefix}static aeroelastic Newton {bar:30} {pos}/{len} {elapsed_precise}",
        label,
    );
    let (sol, solver) = clamped(case, &ac, &pb)?;
    pb.finish_and_clear();
    let rep = static_report(case, &ac, &sol);
    write_json(&out.join("static.json"), &rep)?;
    note(&format!(
        "{label}clamped wing at {:.2} m/s, alpha {:.4} deg: static solution in {} iterations",
        case.speed_m_s, rep.alpha_deg, rep.iterations
    ));
    super::trim::note_stall(&format!("{label}static solution: "), &rep.stall);
    let pb = labelled_bar(
        "{prefix}time steps {bar:40} {pos}/{len} {elapsed_precise} eta {eta}",
        label,
    );
    let rec = time_run(case, &ac, solver, sol.point, &pb)?;
    pb.finish_and_clear();
    summarize(case, out, &rec, tc.dt_s, [rep.alpha_deg, 0.0], label)
}

/// [`fly_case`] with the deck's full-order structure (`app::full_flight_run`): the full-order trim (12 clamped
/// modes in its Newton basis) and flight, or for a clamped wing its full-order static solution and time response
/// (the case's disturbance through the ROM's modes), the same outputs, and `full_flight.json` (reference grid,
/// free DOFs, trim).
pub fn fly_full_case(
    case: &AeroelasticCase,
    path: &Path,
    out: &Path,
    label: &str,
) -> anyhow::Result<FlightSummary> {
    use crate::app::full_order_run::{deck_paths, load_model, newton_modes, spc_of};
    let tc = case
        .time
        .clone()
        .with_context(|| format!("{}: the case has no [time] table", path.display()))?;
    let rom = case.read_rom().ok();
    let model = load_model(case, &deck_paths(case, rom.as_ref())?)?;
    let spc = spc_of(case, rom.as_ref())?;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let pb = labelled_bar(
        "{prefix}full-order trim and time steps {bar:40} {pos}/{len} {elapsed_precise}",
        label,
    );
    let (rec, info) = crate::app::full_flight_run::full_time_run(
        case,
        &model,
        spc,
        newton_modes(case, rom.as_ref()),
        rom.as_ref(),
        crate::dynamics::DynamicsOptions::default(),
        &pb,
    )?;
    pb.finish_and_clear();
    write_json(&out.join("full_flight.json"), &info)?;
    let trim_deg = if case.clamped {
        note(&format!(
            "{label}full-order static solution at {:.2} m/s, alpha {:.4} deg; {} free DOFs",
            case.speed_m_s,
            case.alpha_rad.to_degrees(),
            info.free_dofs
        ));
        [case.alpha_rad.to_degrees(), 0.0]
    } else {
        note(&format!(
            "{label}full-order trim at {:.2} m/s: alpha {:.4} deg, elevator {:.4} deg, thrust {:.4} N per unit \
             share; body frame carried by grid {}, {} free DOFs",
            case.speed_m_s,
            info.trim[0].to_degrees(),
            info.trim[1].to_degrees(),
            info.trim[2],
            info.reference_grid,
            info.free_dofs
        ));
        [info.trim[0].to_degrees(), info.trim[1].to_degrees()]
    };
    summarize(case, out, &rec, tc.dt_s, trim_deg, label)
}

/// Write the history and the response figure of a flight's record `rec` into `out` and sum it up (`trim_deg`:
/// the trim's alpha and elevator).
fn summarize(
    case: &AeroelasticCase,
    out: &Path,
    rec: &TimeRecord,
    dt_s: f64,
    trim_deg: [f64; 2],
    label: &str,
) -> anyhow::Result<FlightSummary> {
    super::trim::write_history(case, out, rec, label)?;
    response_plot(case, out, rec)?;
    let rows = &rec.rows;
    let trim_tip: Vec<f64> = rows.first().map(|r| r.tip_m.clone()).unwrap_or_default();
    let fold = |f: &dyn Fn(&HistoryRow) -> f64| {
        rows.iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
                (a.0.min(v), a.1.max(v))
            })
    };
    let peak = fold(&|r| r.tip_m.iter().copied().fold(f64::NEG_INFINITY, f64::max)).1;
    let dynamic = fold(&|r| {
        r.tip_m
            .iter()
            .zip(&trim_tip)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    })
    .1;
    let pitch = fold(&|r| r.euler_deg[1]);
    let amax = |f: &dyn Fn(&HistoryRow) -> f64| fold(&|r| f(r).abs()).1;
    let half_span = 0.5 * case.aero.reference.span_m;
    let subits: usize = rows.iter().skip(1).map(|r| r.subiterations).sum();
    Ok(FlightSummary {
        title: case.title.clone(),
        out: out.to_path_buf(),
        flight_s: rows.last().map_or(0.0, |r| r.t_s) - rows.first().map_or(0.0, |r| r.t_s),
        wall_time_s: rec.wall_time_s,
        steps: rec.steps,
        dt_s,
        trim_alpha_deg: trim_deg[0],
        trim_elevator_deg: trim_deg[1],
        trim_tip_m: trim_tip,
        peak_tip_m: peak,
        peak_tip_percent_half_span: 100.0 * peak / half_span,
        dynamic_tip_m: dynamic,
        pitch_min_deg: pitch.0,
        pitch_max_deg: pitch.1,
        roll_max_deg: amax(&|r| r.euler_deg[0]),
        yaw_max_deg: amax(&|r| r.euler_deg[2]),
        side_max_m: amax(&|r| r.position_m[1]),
        work_aero_j: rec.work_j[0],
        work_thrust_j: rec.work_j[1],
        work_damping_j: rec.work_j[2],
        energy_residual_j: rec.energy_residual_j(),
        timing_s: rec.timing_s,
        mean_subiterations: subits as f64 / (rows.len().saturating_sub(1)).max(1) as f64,
        unconverged_steps: rec.unconverged_steps,
        stalled_steps: rec.stalled_steps,
        max_cl_over_cl_max: rec.max_cl_over_cl_max,
        stopped: rec.stopped.clone(),
    })
}

/// The response figure (SVG and PNG): tip deflections, pitch, inertial x (relative to the trim flight path) and
/// z, roll and yaw, stacked over time.
fn response_plot(case: &AeroelasticCase, out: &Path, rec: &TimeRecord) -> anyhow::Result<()> {
    let rows = &rec.rows;
    let col = |f: &dyn Fn(&HistoryRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|r| (r.t_s, f(r))).collect()
    };
    let n_tips = rows.first().map_or(0, |r| r.tip_m.len());
    let tips: Vec<Vec<(f64, f64)>> = (0..n_tips).map(|k| col(&|r| r.tip_m[k])).collect();
    let tip_names: Vec<String> = (0..n_tips)
        .map(|k| {
            if n_tips == 2 {
                ["left tip", "right tip"][k].into()
            } else {
                format!("tip {}", k + 1)
            }
        })
        .collect();
    let (x0, u) = (
        rows.first().map_or(0.0, |r| r.position_m[0]),
        case.speed_m_s,
    );
    let dx = col(&|r| r.position_m[0] - x0 + u * r.t_s);
    let z = col(&|r| r.position_m[2]);
    let theta = col(&|r| r.euler_deg[1]);
    let (phi, psi) = (col(&|r| r.euler_deg[0]), col(&|r| r.euler_deg[2]));
    let panels = [
        Panel {
            y_label: "tip z [m] (body)",
            series: tips
                .iter()
                .zip(&tip_names)
                .map(|(p, n)| Series { name: n, points: p })
                .collect(),
        },
        Panel {
            y_label: "pitch theta [deg]",
            series: vec![Series {
                name: "theta",
                points: &theta,
            }],
        },
        Panel {
            y_label: "x - x0 + U t [m]",
            series: vec![Series {
                name: "x (g) off the trim path",
                points: &dx,
            }],
        },
        Panel {
            y_label: "z [m] (g, up)",
            series: vec![Series {
                name: "z",
                points: &z,
            }],
        },
        Panel {
            y_label: "roll, yaw [deg]",
            series: vec![
                Series {
                    name: "roll phi",
                    points: &phi,
                },
                Series {
                    name: "yaw psi",
                    points: &psi,
                },
            ],
        },
    ];
    for ext in ["svg", "png"] {
        plot_panels(
            &out.join(format!("response.{ext}")),
            &case.title,
            "t [s]",
            &panels,
        )
        .map_err(|e| anyhow::anyhow!("response plot: {e}"))?;
    }
    Ok(())
}
