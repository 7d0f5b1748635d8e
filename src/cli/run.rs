//! `flexrom run`: the X-HALE pipeline on the bundled deck, into `outputs/xhale/`: what is in
//! the deck (inspect), its clamped normal modes (JSON + VTK), the reduced-order model (fit on
//! corotational solves) and its validation against held-out nonlinear solves, the rigid
//! aircraft's steady vortex-lattice aerodynamics at 16 m/s, the trim of the flexible aircraft
//! (16 m/s and a 10-19 m/s sweep), and the free flight of the four maneuvers (symmetric and asymmetric tail
//! inputs, DARPA gusts of 0.5 and 2 m/s), each from the 16 m/s trim and two at a time (each maneuver's lattice is
//! parallel and its structure sequential, so two keep both cores busy). `summary.md` (and `summary.json`; `--json`
//! prints it) collects what a reader looks at first.
//!
//! Every file written holds only what the inputs determine, so a rerun leaves the committed outputs as they
//! were; the wall times go to the terminal and to `timings.json` (not stored in the repository).

use super::fly::FlightSummary;
use crate::app::aeroelastic_case::AeroelasticCase;
use crate::output::{write_atomic, write_json};
use anyhow::Context;
use clap::Args;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

/// Arguments of `flexrom run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The structural deck.
    #[arg(long, default_value = "bdf-examples/xhale.bdf")]
    pub deck: PathBuf,
    /// The aerodynamic case of the rigid aircraft.
    #[arg(long, default_value = "bdf-examples/aero/xhale_steady.toml")]
    pub aero: PathBuf,
    /// The aeroelastic trim case (the ROM fitted here replaces its `rom`).
    #[arg(long, default_value = "bdf-examples/flight/xhale_trim.toml")]
    pub trim: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "outputs/xhale")]
    pub out: PathBuf,
    /// Number of clamped modes written out.
    #[arg(long, default_value_t = 10)]
    pub modes: usize,
    /// Number of modes retained in the reduced-order model (12 reaches the third bending pair
    /// of the X-HALE wing).
    #[arg(long, default_value_t = 12)]
    pub rom_modes: usize,
    /// The free-flight cases flown from the trim (default: the four bundled X-HALE maneuvers; the ROM fitted
    /// here replaces their `rom`); each writes into OUT/<case name>/.
    #[arg(
        long,
        num_args = 1..,
        default_values = [
            "bdf-examples/flight/xhale_tails_symmetric.toml",
            "bdf-examples/flight/xhale_tails_asymmetric.toml",
            "bdf-examples/flight/xhale_darpa_0p5.toml",
            "bdf-examples/flight/xhale_darpa_2.toml",
        ]
    )]
    pub maneuvers: Vec<PathBuf>,
    /// Stop after the trim (no maneuvers).
    #[arg(long)]
    pub no_flight: bool,
    /// Trim at 16 m/s only, without the 10-19 m/s sweep (about 20 s less).
    #[arg(long)]
    pub no_sweep: bool,
    /// Fly every maneuver again on the deck's full-order corotational structure (`fly --structure full`, into
    /// OUT/<case name>_full/, its history and plots without a ParaView series) and compare the ROM flight with
    /// it (compare.md there, a table in summary.md). About twice the flights' time.
    #[arg(long)]
    pub full_reference: bool,
    /// Print the summary as JSON on standard output.
    #[arg(long)]
    pub json: bool,
}

/// An input path as given, or, when it is relative and not found from the working directory, the same path in
/// this source tree (the bundled decks and cases), so that `flexrom run` works from any directory.
fn input(path: &std::path::Path) -> PathBuf {
    let bundled = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    if path.is_relative() && !path.exists() && bundled.exists() {
        bundled
    } else {
        path.to_path_buf()
    }
}

/// Run the pipeline. The step headings go to stdout with the tables they title (a redirected run keeps
/// both); progress bars and diagnostics stay on stderr.
pub fn run(args: &RunArgs) -> anyhow::Result<()> {
    let resolved = RunArgs {
        deck: input(&args.deck),
        aero: input(&args.aero),
        trim: input(&args.trim),
        out: args.out.clone(),
        modes: args.modes,
        rom_modes: args.rom_modes,
        maneuvers: args.maneuvers.iter().map(|p| input(p)).collect(),
        no_flight: args.no_flight,
        no_sweep: args.no_sweep,
        full_reference: args.full_reference,
        json: args.json,
    };
    let args = &resolved;
    std::fs::create_dir_all(&args.out)?;
    // Every case is read first, so that a mistake in one is reported at once, not after the ROM fit (the ROM
    // they name is the one this run writes); the maneuvers are flown from what is read here.
    let rom = args.out.join("rom.json");
    crate::app::aero_case::AeroCase::from_file(&args.aero)
        .with_context(|| format!("aerodynamic case {}", args.aero.display()))?;
    AeroelasticCase::from_file(&args.trim, Some(&rom))
        .with_context(|| format!("trim case {}", args.trim.display()))?;
    let maneuvers: Vec<(&PathBuf, AeroelasticCase)> = if args.no_flight {
        Vec::new()
    } else {
        args.maneuvers
            .iter()
            .map(|path| {
                AeroelasticCase::from_file(path, Some(&rom))
                    .map(|case| (path, case))
                    .with_context(|| format!("maneuver {}", path.display()))
            })
            .collect::<anyhow::Result<_>>()?
    };
    let mut timings = Timings::default();
    let deck = vec![args.deck.clone()];
    let full_reference = args.full_reference && !maneuvers.is_empty();
    let steps = if args.no_flight {
        6
    } else if full_reference {
        8
    } else {
        7
    };
    println!("[1/{steps}] reading {}", args.deck.display());
    timings.start();
    super::inspect::run(&super::inspect::InspectArgs {
        decks: deck.clone(),
        json: false,
    })?;
    timings.step("inspect");
    println!("[2/{steps}] clamped normal modes");
    super::modes::run(&super::modes::ModesArgs {
        decks: deck.clone(),
        count: Some(args.modes),
        spc: None,
        subcase: None,
        lumped: false,
        json: false,
        out: Some(args.out.join("modes.json")),
        vtk: Some(args.out.join("modes_vtk")),
        plot: Some(args.out.join("mode_shapes")),
    })?;
    timings.step("modes");
    println!("[3/{steps}] reduced-order model: load cases, corotational solves, fit");
    let rom_for_validation = rom.clone();
    super::fit::run(&super::fit::FitArgs {
        decks: deck.clone(),
        modes: args.rom_modes,
        out: rom.clone(),
        max_tip_deflection: crate::rom::design::Deflection::Fraction(0.4),
        max_rotation: crate::rom::design::DEFAULT_MAX_ROTATION_RAD,
        conservative: false,
        tangent_weight: 0.0,
        spc: None,
        steps: 8,
        backend: Default::default(),
    })?;
    timings.step("fit");
    println!("[4/{steps}] validation against held-out nonlinear solutions");
    super::validate::run(&super::validate::ValidateArgs {
        decks: deck.clone(),
        rom: rom_for_validation,
        json: false,
        subcase: None,
        scale: 1.0,
        out: Some(args.out.join("validation")),
        levels: vec![0.1, 0.2, 0.3],
    })?;
    timings.step("validate");
    println!("[5/{steps}] steady aerodynamics of the rigid aircraft");
    super::aero::run(&super::aero::AeroArgs {
        case: args.aero.clone(),
        out: Some(args.out.join("aero_steady")),
        export_case: false,
    })?;
    timings.step("aero");
    let n = maneuvers.len();
    let lanes = std::thread::available_parallelism()
        .map_or(1, |c| c.get())
        .clamp(1, MANEUVER_LANES)
        .min(n.max(1));
    if args.no_sweep {
        println!("[6/{steps}] trim of the flexible aircraft at 16 m/s");
    } else {
        println!("[6/{steps}] trim of the flexible aircraft at 16 m/s and over 10-19 m/s");
    }
    // The maneuvers need only the ROM: they start beside the trim (each from its own trim on the flight
    // lattice); after a failure of either no further maneuver starts.
    let stop = AtomicBool::new(false);
    let flight_start = std::time::Instant::now();
    let (trim, flown) = std::thread::scope(|scope| {
        let lanes_job = (n > 0)
            .then(|| scope.spawn(|| fly_maneuvers(&maneuvers, &args.out, lanes, &stop, false)));
        let trim = super::trim::run(&super::trim::TrimArgs {
            case: args.trim.clone(),
            rom: Some(rom.clone()),
            out: Some(args.out.join("trim")),
            speed: None,
            json: false,
            no_sweep: args.no_sweep,
            allow_unstable: false,
            structure: None,
            compare_full: false,
            speeds: None,
            modes: None,
        });
        if trim.is_err() {
            stop.store(true, Ordering::SeqCst);
        }
        timings.step("trim");
        if n > 0 {
            crate::app::progress::suspend(|| {
                println!(
                    "[7/{steps}] free flight of {n} maneuver{}, {lanes} at a time, started beside the trim: {}",
                    if n == 1 { "" } else { "s" },
                    args.maneuvers
                        .iter()
                        .map(|p| p.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            });
        }
        let flown = lanes_job.map_or_else(Vec::new, |job| {
            job.join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
        });
        (trim, flown)
    });
    trim?;
    let mut flights = Vec::new();
    if n > 0 {
        timings.step_since(
            &format!("free flight ({n} maneuvers, {lanes} at a time)"),
            flight_start,
        );
        for m in flown {
            let f = m.result?;
            if let Some(why) = &f.stopped {
                eprintln!("  {} stopped early: {why}", m.name);
            }
            timings.maneuvers.push(ManeuverTiming {
                name: m.name.clone(),
                wall_s: m.wall_s,
                flight_s: f.wall_time_s,
                lattice_s: f.timing_s[0],
                structure_s: f.timing_s[1],
                coupling_s: f.timing_s[2],
            });
            flights.push((m.name, f));
        }
    }
    let mut reference = Vec::new();
    if full_reference {
        println!(
            "[8/{steps}] the same {n} maneuver{} on the full-order structure, {lanes} at a time, compared with the ROM's",
            if n == 1 { "" } else { "s" }
        );
        let started = std::time::Instant::now();
        let stop = AtomicBool::new(false);
        let mut names = Vec::new();
        for m in fly_maneuvers(&maneuvers, &args.out, lanes, &stop, true) {
            let f = m.result?;
            if let Some(why) = &f.stopped {
                anyhow::bail!(
                    "maneuver {} on the full-order structure stopped early: {why}",
                    m.name
                );
            }
            timings.maneuvers.push(ManeuverTiming {
                name: format!("{}_full", m.name),
                wall_s: m.wall_s,
                flight_s: f.wall_time_s,
                lattice_s: f.timing_s[0],
                structure_s: f.timing_s[1],
                coupling_s: f.timing_s[2],
            });
            names.push(m.name);
        }
        timings.step_since(
            &format!("full-order reference flights ({n} maneuvers, {lanes} at a time)"),
            started,
        );
        reference = super::run_reference::compare_with_full(&args.out, &names)?;
        print!("{}", super::run_reference::reference_markdown(&reference));
    }
    let mut summary = summary(args, &flights)?;
    summary.full_reference = reference;
    write_json(&args.out.join("summary.json"), &summary)?;
    write_atomic(
        &args.out.join("summary.md"),
        summary_markdown(&summary).as_bytes(),
    )?;
    timings.step("summary");
    write_json(&args.out.join("timings.json"), &timings)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        println!("{}", timings.table());
    }
    eprintln!(
        "results in {} (start with {})",
        args.out.display(),
        args.out.join("summary.md").display()
    );
    if let Some((name, f)) = flights.iter().find(|(_, f)| f.stopped.is_some()) {
        anyhow::bail!(
            "maneuver {name} stopped early: {}",
            f.stopped.as_deref().unwrap_or_default()
        );
    }
    Ok(())
}

/// Maneuvers flown at the same time by `flexrom run`: each one's lattice is parallel and its structure
/// sequential, so two at once keep two cores busy (more would only share them).
const MANEUVER_LANES: usize = 2;

/// A maneuver flown by [`fly_maneuvers`]: its name (the case file's stem), its summary or why it failed, and
/// its wall time [s] with its trim (beside the other lane's maneuver).
struct Flown {
    name: String,
    result: anyhow::Result<FlightSummary>,
    wall_s: f64,
}

/// Fly the `cases` (each read from its path, each from its own trim) into `out/<case name>/`, `lanes` at a
/// time, and return them in their order; with `full`, on the full-order structure into `out/<case name>_full/`.
/// No further maneuver is started once `stop` is set; a failure sets it.
fn fly_maneuvers(
    cases: &[(&PathBuf, AeroelasticCase)],
    out: &std::path::Path,
    lanes: usize,
    stop: &AtomicBool,
    full: bool,
) -> Vec<Flown> {
    use crate::app::progress::note;
    use std::sync::Mutex;
    use std::sync::atomic::AtomicUsize;
    let names: Vec<String> = cases
        .iter()
        .enumerate()
        .map(|(k, (p, _))| {
            p.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| format!("maneuver_{}", k + 1))
        })
        .collect();
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<Flown>>> = cases.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..lanes.max(1) {
            scope.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::SeqCst);
                    if k >= cases.len() || stop.load(Ordering::SeqCst) {
                        break;
                    }
                    let ((path, case), name) = (&cases[k], &names[k]);
                    note(&format!("  {name}: trim and flight started ({})", path.display()));
                    let t0 = std::time::Instant::now();
                    let result = if full {
                        // the reference flight's history is what is compared: no ParaView series (`flexrom fly
                        // --structure full` writes one)
                        let mut case = case.clone();
                        if let Some(t) = case.time.as_mut() {
                            t.vtk_every = 0;
                        }
                        let label = format!("{name} (full order): ");
                        super::fly::fly_full_case(&case, path, &out.join(format!("{name}_full")), &label)
                    } else {
                        super::fly::fly_case(case, path, &out.join(name), &format!("{name}: "))
                    }
                    .with_context(|| format!("maneuver {}", path.display()));
                    let wall_s = t0.elapsed().as_secs_f64();
                    match &result {
                        Ok(f) => note(&format!(
                            "  {name}: {:.1} s of flight in {wall_s:.1} s wall (with its trim), peak tip {:.3} m, \
                             pitch {:.2} .. {:.2} deg",
                            f.flight_s, f.peak_tip_m, f.pitch_min_deg, f.pitch_max_deg
                        )),
                        Err(_) => stop.store(true, Ordering::SeqCst),
                    }
                    let flown = Flown {
                        name: name.clone(),
                        result,
                        wall_s,
                    };
                    if let Ok(mut slot) = slots[k].lock() {
                        *slot = Some(flown);
                    }
                }
            });
        }
    });
    slots
        .into_iter()
        .filter_map(|m| m.into_inner().ok().flatten())
        .collect()
}

/// The wall times of a run (`timings.json`, beside the results and not stored in the repository: they change
/// from run to run and machine to machine).
#[derive(Debug, Default, serde::Serialize)]
pub struct Timings {
    /// Each step and its wall time, in order.
    pub steps: Vec<StepTiming>,
    /// The whole run [s].
    pub total_s: f64,
    /// Each maneuver's flight split into its parts.
    pub maneuvers: Vec<ManeuverTiming>,
    #[serde(skip)]
    started: Option<std::time::Instant>,
    #[serde(skip)]
    last: Option<std::time::Instant>,
}

/// A step of the run and its wall time [s].
#[derive(Debug, Clone, serde::Serialize)]
pub struct StepTiming {
    pub step: String,
    pub wall_s: f64,
}

/// A maneuver's wall times [s]: the whole of it with its trim (flown beside another maneuver), the flight
/// (without its trim) and the flight's lattice, structure and coupling parts.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ManeuverTiming {
    pub name: String,
    pub wall_s: f64,
    pub flight_s: f64,
    pub lattice_s: f64,
    pub structure_s: f64,
    pub coupling_s: f64,
}

impl Timings {
    /// Start the clock.
    fn start(&mut self) {
        let now = std::time::Instant::now();
        self.started = Some(now);
        self.last = Some(now);
    }

    /// Record the step that ends now.
    fn step(&mut self, name: &str) {
        let now = std::time::Instant::now();
        if let (Some(last), Some(started)) = (self.last, self.started) {
            self.steps.push(StepTiming {
                step: name.to_string(),
                wall_s: (now - last).as_secs_f64(),
            });
            self.total_s = (now - started).as_secs_f64();
        }
        self.last = Some(now);
    }

    /// Record a step that began at `since`, beside the previous one, and ends now.
    fn step_since(&mut self, name: &str, since: std::time::Instant) {
        let now = std::time::Instant::now();
        if let Some(started) = self.started {
            self.steps.push(StepTiming {
                step: name.to_string(),
                wall_s: (now - since).as_secs_f64(),
            });
            self.total_s = (now - started).as_secs_f64();
        }
        self.last = Some(now);
    }

    /// The wall times as a terminal table.
    fn table(&self) -> String {
        use std::fmt::Write as _;
        let mut t = String::from(
            "
wall time by step:
",
        );
        for st in &self.steps {
            let _ = writeln!(t, "  {:<44} {:>9.1} s", st.step, st.wall_s);
        }
        let _ = writeln!(t, "  {:<44} {:>9.1} s", "total", self.total_s);
        if !self.maneuvers.is_empty() {
            let _ = write!(
                t,
                "maneuvers (wall with trim / flight: lattice, structure, coupling):"
            );
        }
        for m in &self.maneuvers {
            let _ = write!(
                t,
                "\n  {:<44} {:>9.1} s / {:.1} s: {:.1}, {:.1}, {:.1} s",
                m.name, m.wall_s, m.flight_s, m.lattice_s, m.structure_s, m.coupling_s
            );
        }
        t
    }
}

/// The pipeline's summary: the trim against the references, the ROM validation, and each maneuver's figures.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Summary {
    pub deck: PathBuf,
    pub rom_modes: usize,
    /// Trim at the case's speed: angle of attack, elevator [deg], thrust per unit share [N], tips [m].
    pub trim: Option<serde_json::Value>,
    /// The tip deflection of the reference study's lattice trim at 16 m/s [m] (about).
    pub reference_trim_tip_m: f64,
    /// The trim sweep's stall check (`trim/trim_sweep.json`; none without the sweep).
    pub sweep_stall: Option<SweepStall>,
    /// Validation: worst relative tip error of the held-out static solves, the case it occurs in, and the
    /// number of cases.
    pub validation_worst_tip_relative: Option<f64>,
    pub validation_worst_case: Option<String>,
    pub validation_cases: usize,
    /// The validation's verdict line (pass/warn against its stated thresholds).
    pub validation_summary: Option<String>,
    /// Free-flight frequencies [Hz] of the ROM and of the full model (first elastic ones).
    pub free_flight_rom_hz: Vec<f64>,
    pub free_flight_full_hz: Vec<f64>,
    /// The maneuvers, by case name.
    pub maneuvers: Vec<(String, FlightSummary)>,
    /// With `--full-reference`: each maneuver's ROM flight against its full-order flight.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub full_reference: Vec<super::run_reference::ReferenceRow>,
}

/// The stall check of the trim sweep, for the summary.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SweepStall {
    /// The lowest speed of the sweep that trims without stalled sections [m/s] (`None`: every speed stalls).
    pub lowest_speed_without_stall_m_s: Option<f64>,
    /// Per speed of the sweep [m/s]: the stalled sections and the largest cl / cl_max.
    pub speeds: Vec<(f64, usize, f64)>,
}

/// The stall check of the sweep report `sweep` (`trim_sweep.json`).
fn sweep_stall(sweep: &serde_json::Value) -> SweepStall {
    let speeds = sweep["sweep"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|r| {
                    Some((
                        r["speed_m_s"].as_f64()?,
                        r["stall"]["stalled"].as_array()?.len(),
                        r["stall"]["max_cl_over_cl_max"].as_f64()?,
                    ))
                })
                .collect()
        })
        .unwrap_or_default();
    SweepStall {
        lowest_speed_without_stall_m_s: sweep["lowest_speed_without_stall_m_s"].as_f64(),
        speeds,
    }
}

fn read_value(path: &std::path::Path) -> anyhow::Result<serde_json::Value> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{} is not valid JSON", path.display()))
}

fn summary(args: &RunArgs, flights: &[(String, FlightSummary)]) -> anyhow::Result<Summary> {
    let trim = read_value(&args.out.join("trim").join("trim.json")).ok();
    // with --no-sweep, an earlier run's sweep in the same folder is not this run's
    let sweep = (!args.no_sweep)
        .then(|| read_value(&args.out.join("trim").join("trim_sweep.json")).ok())
        .flatten();
    let val = read_value(&args.out.join("validation").join("validation.json"))?;
    let cases = val["cases"].as_array().cloned().unwrap_or_default();
    let worst = cases
        .iter()
        .filter_map(|c| {
            Some((
                c["error"]["tip_relative"].as_f64()?,
                c["name"].as_str()?.to_string(),
            ))
        })
        .max_by(|a, b| a.0.total_cmp(&b.0));
    let hz = |key: &str| -> Vec<f64> {
        val["free_flight"]["modes"]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|m| m[key].as_f64())
                    .filter(|f| *f > 0.01)
                    .collect()
            })
            .unwrap_or_default()
    };
    Ok(Summary {
        deck: args.deck.clone(),
        rom_modes: args.rom_modes,
        trim,
        reference_trim_tip_m: 0.16,
        sweep_stall: sweep.as_ref().map(sweep_stall),
        validation_worst_tip_relative: worst.as_ref().map(|w| w.0),
        validation_worst_case: worst.map(|w| w.1),
        validation_cases: cases.len(),
        validation_summary: val["summary"]["text"].as_str().map(str::to_string),
        free_flight_rom_hz: hz("rom_hz"),
        free_flight_full_hz: hz("full_model_hz"),
        maneuvers: flights.to_vec(),
        full_reference: Vec::new(),
    })
}

/// The reference study's figures for a maneuver, by case name (what its text states).
fn study_note(name: &str) -> &'static str {
    match name {
        "xhale_darpa_0p5" => {
            "dynamic tip deflection about 0.22 m (12 % of the half span with the trim's 0.16 m)"
        }
        "xhale_darpa_2" => "total tip deflection about 30 % of the half span",
        "xhale_tails_symmetric" => {
            "linear structural response; pitch and x follow the tail input for 4 s, then a phugoid"
        }
        "xhale_tails_asymmetric" => {
            "asymmetric deflections, motion about all axes; yaw differs between the codes"
        }
        _ => "-",
    }
}

fn summary_markdown(s: &Summary) -> String {
    use std::fmt::Write as _;
    let mut md = String::new();
    let _ = writeln!(md, "# X-HALE: pipeline summary\n");
    let _ = writeln!(
        md,
        "Written by `flexrom run` from `{}` with a {}-mode reduced-order model. Every figure below comes from the \
         files beside this one.\n",
        s.deck.display(),
        s.rom_modes
    );
    let _ = writeln!(md, "## Clamped modes (`modes.json`)\n");
    let _ = writeln!(
        md,
        "![the first clamped mode shapes](mode_shapes.png)\n\n`mode_shapes.svg` as well; `modes_vtk/` for ParaView.\n"
    );
    let _ = writeln!(md, "## Trim (`trim/trim.json`)\n");
    if let Some(t) = &s.trim {
        let f = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
        let tips: Vec<String> = t["tips"]
            .as_array()
            .map(|a| {
                a.iter()
                    .map(|x| {
                        format!(
                            "{} {:.3} m ({:.1} %)",
                            x["side"].as_str().unwrap_or("?"),
                            f(&x["deflection_m"]),
                            f(&x["deflection_percent_half_span"])
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        let _ = writeln!(
            md,
            "| speed [m/s] | alpha [deg] | elevator [deg] | thrust [N/motor] | tips | CL | CD | L/D |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
        let c = &t["coefficients"];
        let _ = writeln!(
            md,
            "| {:.1} | {:.2} | {:.2} | {:.2} | {} | {:.3} | {:.4} | {:.1} |\n",
            f(&t["speed_m_s"]),
            f(&t["alpha_deg"]),
            f(&t["elevator_deg"]),
            t["thrust_n"]
                .as_array()
                .map(|m| {
                    let v: Vec<f64> = m.iter().filter_map(|x| x[1].as_f64()).collect();
                    v.iter().sum::<f64>() / v.len().max(1) as f64
                })
                .unwrap_or(f64::NAN),
            tips.join(", "),
            f(&c["cl"]),
            f(&c["cd"]),
            f(&c["l_over_d"])
        );
        let _ = writeln!(
            md,
            "Reference: the reference study's lattice trim deflects the tips about {:.2} m at 16 m/s (UM/NAST's strip \
             theory 0.25 m; see the README's trim table).\n",
            s.reference_trim_tip_m
        );
    }
    if let Some(st) = &s.sweep_stall {
        let stalled: Vec<String> = st
            .speeds
            .iter()
            .filter(|x| x.1 > 0)
            .map(|x| {
                format!(
                    "{:.1} m/s ({} sections, cl / cl_max up to {:.2})",
                    x.0, x.1, x.2
                )
            })
            .collect();
        let lowest = match st.lowest_speed_without_stall_m_s {
            Some(u) => format!("the lowest speed that trims without stall is {u:.1} m/s"),
            None => "every speed trims with stalled sections".into(),
        };
        let _ = writeln!(
            md,
            "Stall (trim sweep, `trim/trim_sweep.json`): {lowest}; {}. The lattice is linear: a section past its \
             polar's cl_max is flagged, not modelled, so a trim with stalled sections is not a valid flight \
             condition.\n",
            if stalled.is_empty() {
                "no speed of the sweep has stalled sections".to_string()
            } else {
                format!("stalled sections at {}", stalled.join(", "))
            }
        );
    }
    let _ = writeln!(
        md,
        "## Reduced-order model validation (`validation/validation.json`)\n"
    );
    if let (Some(w), Some(name)) = (s.validation_worst_tip_relative, &s.validation_worst_case) {
        let _ = writeln!(
            md,
            "{} held-out nonlinear static solves; worst tip error {:.2} % ({name}).",
            s.validation_cases,
            100.0 * w
        );
    }
    if let Some(t) = &s.validation_summary {
        let _ = writeln!(md, "\n{t}");
    }
    let pairs: Vec<String> = s
        .free_flight_rom_hz
        .iter()
        .zip(&s.free_flight_full_hz)
        .take(4)
        .map(|(r, f)| format!("{r:.3} / {f:.3}"))
        .collect();
    let _ = writeln!(
        md,
        "First free-flight elastic frequencies, ROM / full model [Hz]: {}.\n",
        pairs.join(", ")
    );
    if let Some((_, f)) = s.maneuvers.first() {
        let _ = writeln!(md, "## Maneuvers, each from the trim\n");
        let _ = writeln!(
            md,
            "Each maneuver starts from its own trim on the flight lattice (`bdf-examples/aero/xhale_flight.toml`, \
             coarser than the trim above): alpha {:.2} deg, elevator {:.2} deg, tips {} m. Dynamic tip: the largest \
             excursion of a tip from that trim deflection.\n",
            f.trim_alpha_deg,
            f.trim_elevator_deg,
            f.trim_tip_m
                .iter()
                .map(|x| format!("{x:.3}"))
                .collect::<Vec<_>>()
                .join(" / ")
        );
        let _ = writeln!(
            md,
            "| case | flight [s] | peak tip [m] (% half span) | dynamic tip [m] | pitch [deg] | max roll, yaw [deg] | \
             energy residual / aero work | unconverged steps | reference study |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
        for (name, f) in &s.maneuvers {
            let _ = writeln!(
                md,
                "| {} | {:.1}{} | {:.3} ({:.1} %) | {:.3} | {:.2} .. {:.2} | {:.3}, {:.3} | {:.1e} | {} | {} |",
                f.title,
                f.flight_s,
                if f.stopped.is_some() {
                    " (stopped)"
                } else {
                    ""
                },
                f.peak_tip_m,
                f.peak_tip_percent_half_span,
                f.dynamic_tip_m,
                f.pitch_min_deg,
                f.pitch_max_deg,
                f.roll_max_deg,
                f.yaw_max_deg,
                f.energy_residual_j / f.work_aero_j.abs().max(1e-300),
                f.unconverged_steps,
                study_note(name)
            );
        }
        let _ = writeln!(md);
        md.push_str(&super::run_reference::reference_markdown(&s.full_reference));
        if !s.full_reference.is_empty() {
            let _ = writeln!(md);
        }
        for (name, f) in &s.maneuvers {
            let _ = writeln!(md, "### {}\n", f.title);
            if let Some(why) = &f.stopped {
                let _ = writeln!(md, "Stopped early: {why}\n");
            }
            let _ = writeln!(
                md,
                "![{}]({name}/response.png)\n\n`{name}/history.csv` (every quantity), `{name}/lattice.pvd` \
                 (ParaView). {} steps of {:.2} ms, {:.2} sub-iterations per step, {} steps taken unconverged; \
                 {} steps with stalled sections (largest cl / cl_max {:.2}).\n",
                f.title,
                f.steps,
                1e3 * f.dt_s,
                f.mean_subiterations,
                f.unconverged_steps,
                f.stalled_steps,
                f.max_cl_over_cl_max
            );
        }
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aeroelastic::stall::{StallReport, StripStall};
    use crate::app::aeroelastic_run::{
        Coefficients, SweepReport, TrimReport, lowest_speed_without_stall,
    };

    /// A trim report at `u` [m/s] with `stalled` stalled strips (the other figures are placeholders).
    fn trim_at(u: f64, stalled: usize) -> TrimReport {
        let strip = StripStall {
            surface: "wing_right".into(),
            strip: 0,
            y_m: 0.01,
            cl: 1.3,
            cl_max: 1.17,
            cl_min: -0.58,
            ratio: 1.3 / 1.17,
            alpha_eff_deg: 13.5,
            alpha_stall_deg: 13.5,
            reynolds: 1.1e5,
        };
        TrimReport {
            title: "t".into(),
            speed_m_s: u,
            density_kg_m3: 1.2,
            mass_kg: 10.0,
            alpha_deg: 1.0,
            elevator_deg: 0.0,
            thrust_n: vec![],
            tips: vec![],
            coefficients: Coefficients {
                cl: 1.0,
                cd_induced: 0.01,
                cd_viscous: 0.01,
                cd: 0.02,
                l_over_d: 50.0,
            },
            lateral_residuals: [0.0; 3],
            iterations: 1,
            jacobians: 1,
            evaluations: 1,
            residual_history: vec![],
            path: vec![],
            cutbacks: 0,
            stall: StallReport {
                strips_checked: 10,
                stalled: vec![strip.clone(); stalled],
                max_cl_over_cl_max: if stalled > 0 { strip.ratio } else { 0.9 },
                closest: Some(strip),
            },
            monitor_loads: vec![],
            monitor_loads_element: vec![],
            monitor_points: vec![],
            wall_time_s: 0.0,
            allocation: None,
        }
    }

    /// The sweep's JSON as `flexrom trim` writes it gives the summary's stall line: the lowest speed without
    /// stall and the stalled speeds with their counts.
    #[test]
    fn summary_states_the_sweep_stall() {
        let sweep: Vec<TrimReport> = [(14.0, 0), (12.0, 0), (10.0, 3), (8.0, 5)]
            .iter()
            .map(|&(u, n)| trim_at(u, n))
            .collect();
        let report = SweepReport {
            lowest_speed_without_stall_m_s: lowest_speed_without_stall(&sweep),
            sweep,
        };
        assert_eq!(report.lowest_speed_without_stall_m_s, Some(12.0));
        let st = sweep_stall(&serde_json::to_value(&report).unwrap());
        assert_eq!(st.lowest_speed_without_stall_m_s, Some(12.0));
        assert_eq!(
            st.speeds.iter().map(|s| (s.0, s.1)).collect::<Vec<_>>(),
            vec![(14.0, 0), (12.0, 0), (10.0, 3), (8.0, 5)]
        );
        let s = Summary {
            deck: "xhale.bdf".into(),
            rom_modes: 2,
            trim: None,
            reference_trim_tip_m: 0.16,
            sweep_stall: Some(st),
            validation_worst_tip_relative: None,
            validation_worst_case: None,
            validation_cases: 0,
            validation_summary: None,
            free_flight_rom_hz: vec![],
            free_flight_full_hz: vec![],
            maneuvers: vec![],
            full_reference: vec![],
        };
        let md = summary_markdown(&s);
        assert!(
            md.contains("the lowest speed that trims without stall is 12.0 m/s")
                && md.contains(
                    "stalled sections at 10.0 m/s (3 sections, cl / cl_max up to 1.11), 8.0 m/s (5"
                ),
            "{md}"
        );
    }
}
