//! `flexrom sweep SWEEP.toml [--backend local|slurm] [--jobs N] [--out DIR]`: one aeroelastic case over a grid or
//! a list of points of its keys (see `app::sweep`), each point a task run in-process by the very function of
//! `flexrom fly`, `trim` or `stability`; `flexrom sweep status|collect|run-task SWEEP.toml`.

use crate::app::progress::{labelled_bar, note};
use crate::app::sweep::file::{Kind, SlurmOptions, SweepFile};
use crate::app::sweep::store::{Store, TaskState, counts};
use crate::app::sweep::tasks::{Task, resolve};
use crate::app::sweep::{SweepError, envelope, local, slurm};
use std::path::{Path, PathBuf};

/// Arguments of `flexrom sweep`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub action: Option<Action>,
    #[command(flatten)]
    pub run: RunArgs,
}

/// `flexrom sweep SWEEP.toml`: run the tasks that are not done.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The sweep file (TOML; format in the README, "Sweeps").
    #[arg(required = true)]
    pub sweep: Option<PathBuf>,
    /// Where the tasks run: `local` (this process) or `slurm` (a job array, followed until it ends).
    #[arg(long, default_value = "local")]
    pub backend: String,
    /// Local backend: tasks at a time (each task uses every core through rayon).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    #[command(flatten)]
    pub out: OutArg,
    #[command(flatten)]
    pub slurm: SlurmArgs,
}

/// The Slurm options of `flexrom sweep` and `flexrom fit --backend slurm`.
#[derive(Debug, Clone, clap::Args)]
pub struct SlurmArgs {
    /// Slurm: the partition (a sweep: over its file's `slurm.partition`).
    #[arg(long)]
    pub partition: Option<String>,
    /// Slurm: the time limit of each task (`HH:MM:SS`; a sweep: over `slurm.time`).
    #[arg(long)]
    pub time: Option<String>,
    /// Slurm: the memory of each task (`4G`; a sweep: over `slurm.memory`).
    #[arg(long)]
    pub memory: Option<String>,
    /// Slurm: the CPUs of each task, also its rayon threads (a sweep: over `slurm.cpus_per_task`).
    #[arg(long)]
    pub cpus_per_task: Option<usize>,
    /// Slurm: seconds between two looks at the queue.
    #[arg(long, default_value_t = 1.0)]
    pub poll: f64,
}

impl Default for SlurmArgs {
    fn default() -> SlurmArgs {
        SlurmArgs {
            partition: None,
            time: None,
            memory: None,
            cpus_per_task: None,
            poll: 1.0,
        }
    }
}

impl SlurmArgs {
    /// The options of the job array: these flags over `file`'s (the sweep file's `[slurm]` table).
    pub fn options(&self, file: &SlurmOptions) -> SlurmOptions {
        SlurmOptions {
            partition: self.partition.clone().or(file.partition.clone()),
            time: self.time.clone().or(file.time.clone()),
            memory: self.memory.clone().or(file.memory.clone()),
            cpus_per_task: self.cpus_per_task.or(file.cpus_per_task),
        }
    }

    /// The time between two looks at the queue (`--poll`, held within 0.05 s to 10 min).
    pub fn poll(&self) -> std::time::Duration {
        std::time::Duration::from_secs_f64(self.poll.clamp(0.05, 600.0))
    }
}

/// Run the tasks of `store` that need a run as one Slurm job array of `job` (`slurm::run_array`) behind a
/// progress bar, saying what `sacct` knows of the tasks that did not complete.
pub fn run_on_slurm(
    store: &Store,
    tasks: &[Task],
    job: &slurm::ArrayJob,
    options: &SlurmOptions,
    script_file: &str,
    args: &SlurmArgs,
) -> Result<slurm::ArrayRun, SweepError> {
    let pb = labelled_bar(
        "{prefix}slurm {bar:30} {pos}/{len} tasks {elapsed_precise} {msg}",
        "",
    );
    let r = slurm::run_array(store, tasks, job, options, script_file, args.poll(), &pb);
    pb.finish_and_clear();
    let r = r?;
    if let Some(a) = &r.accounting {
        for (id, state) in a.iter().filter(|(_, s)| s != "COMPLETED") {
            note(&format!("sacct: {id} {state}"));
        }
    }
    Ok(r)
}

/// The output folder option shared by the actions.
#[derive(Debug, Clone, clap::Args)]
pub struct OutArg {
    /// Output folder (default: outputs/sweep/<sweep file name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The actions besides running the sweep.
#[derive(Debug, clap::Subcommand)]
pub enum Action {
    /// Done, running, stale (killed), failed and missing tasks.
    Status {
        /// The sweep file.
        sweep: PathBuf,
        #[command(flatten)]
        out: OutArg,
    },
    /// The envelope of the done tasks: envelope.csv, envelope.json, plots, sweep.md.
    Collect {
        /// The sweep file.
        sweep: PathBuf,
        #[command(flatten)]
        out: OutArg,
    },
    /// Run one task (what each task of the Slurm job array runs).
    RunTask {
        /// The sweep file.
        sweep: PathBuf,
        /// The task's index (0-based, as `status` lists them).
        #[arg(long)]
        index: usize,
        #[command(flatten)]
        out: OutArg,
    },
}

/// The output folder of `sweep`: `--out`, else `outputs/sweep/<file stem>`.
fn out_dir(sweep: &Path, out: &OutArg) -> PathBuf {
    out.out.clone().unwrap_or_else(|| {
        PathBuf::from("outputs").join("sweep").join(
            sweep
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "sweep".into()),
        )
    })
}

/// Read the sweep, resolve its tasks, open its store and write the task list.
fn open(path: &Path, out: &OutArg) -> Result<(SweepFile, Vec<Task>, Store), SweepError> {
    let sweep = SweepFile::read(path)?;
    let tasks = resolve(&sweep)?;
    let store = Store::open(&out_dir(path, out))?;
    store.write_tasks(&tasks)?;
    Ok((sweep, tasks, store))
}

/// Run one task's case with the function of its command, into `out`.
pub fn run_case(kind: Kind, speeds: Option<&str>, case: &Path, out: &Path) -> anyhow::Result<()> {
    let (case, out) = (case.to_path_buf(), Some(out.to_path_buf()));
    match kind {
        Kind::Fly => super::fly::run(&super::fly::FlyArgs {
            case,
            rom: None,
            speed: None,
            out,
            structure: super::fly::FlyStructure::Rom,
        }),
        Kind::Trim => super::trim::run(&super::trim::TrimArgs {
            case,
            rom: None,
            out,
            speed: None,
            json: false,
            no_sweep: false,
            allow_unstable: false,
            structure: None,
            compare_full: false,
            speeds: None,
            modes: None,
        }),
        Kind::Stability => super::stability::run(&super::stability::StabilityArgs {
            case,
            rom: None,
            speeds: speeds.map(str::to_string),
            out,
            json: false,
            animate: None,
            animate_speed: None,
        }),
    }
}

/// Run `flexrom sweep`.
pub fn run(args: &SweepArgs) -> anyhow::Result<()> {
    match &args.action {
        Some(Action::Status { sweep, out }) => status(sweep, out),
        Some(Action::Collect { sweep, out }) => collect(sweep, out),
        Some(Action::RunTask { sweep, index, out }) => run_task(sweep, *index, out),
        None => {
            let path = args.run.sweep.as_deref().unwrap_or(Path::new(""));
            match args.run.backend.as_str() {
                "local" => run_sweep_local(path, &args.run),
                "slurm" => run_sweep_slurm(path, &args.run),
                other => anyhow::bail!("--backend {other}: expected `local` or `slurm`"),
            }
        }
    }
}

/// The end of a run: counts on stdout, an error when some task failed or did not run.
fn report(
    sweep: &SweepFile,
    store: &Store,
    tasks: &[Task],
    st: &[TaskState],
) -> anyhow::Result<()> {
    let c = counts(st);
    println!(
        "{}: {} tasks: {} done, {} failed, {} not run; results in {} (`flexrom sweep collect {}` for the envelope)",
        sweep.title,
        tasks.len(),
        c[0],
        c[3],
        c[1] + c[2] + c[4],
        store.dir.display(),
        sweep.path.display()
    );
    for (t, s) in tasks.iter().zip(st) {
        if let TaskState::Failed(f) = s {
            println!(
                "  task {} ({}) failed: {}",
                t.index,
                t.label(),
                f.error_line()
            );
        }
    }
    if c[0] < tasks.len() {
        anyhow::bail!(
            "{} of {} tasks are not done (see `flexrom sweep status {}`)",
            tasks.len() - c[0],
            tasks.len(),
            sweep.path.display()
        );
    }
    Ok(())
}

fn run_sweep_local(path: &Path, args: &RunArgs) -> anyhow::Result<()> {
    let (sweep, tasks, store) = open(path, &args.out)?;
    let (kind, speeds) = (sweep.kind, sweep.speeds.clone());
    let runner =
        move |_: &Task, case: &Path, out: &Path| run_case(kind, speeds.as_deref(), case, out);
    let pb = labelled_bar(
        "{prefix}sweep {bar:30} {pos}/{len} tasks {elapsed_precise} eta {eta} {msg}",
        "",
    );
    let st = local::run_local(&store, &tasks, &runner, args.jobs, &pb)?;
    pb.finish_and_clear();
    report(&sweep, &store, &tasks, &st)
}

fn run_sweep_slurm(path: &Path, args: &RunArgs) -> anyhow::Result<()> {
    let (sweep, tasks, store) = open(path, &args.out)?;
    let exe = std::env::current_exe()
        .map_err(|e| anyhow::anyhow!("cannot find the path of the running flexrom: {e}"))?;
    let job = slurm::ArrayJob::sweep(&sweep, &store, &exe);
    let options = args.slurm.options(&sweep.slurm);
    let r = run_on_slurm(&store, &tasks, &job, &options, "sweep.sbatch", &args.slurm)?;
    if r.submitted.is_none() {
        println!(
            "{}: nothing to submit ({} tasks done, {} running)",
            sweep.title,
            counts(&r.states)[0],
            counts(&r.states)[1]
        );
    }
    report(&sweep, &store, &tasks, &r.states)
}

fn run_task(path: &Path, index: usize, out: &OutArg) -> anyhow::Result<()> {
    let (sweep, tasks, store) = open(path, out)?;
    let task = tasks.get(index).ok_or_else(|| SweepError::NoTask {
        path: sweep.path.clone(),
        index,
        count: tasks.len(),
    })?;
    let (kind, speeds) = (sweep.kind, sweep.speeds.clone());
    let runner =
        move |_: &Task, case: &Path, out: &Path| run_case(kind, speeds.as_deref(), case, out);
    task_outcome(&store, task, store.run(task, &runner)?)
}

/// What one task's run ended in (`flexrom sweep run-task`, `flexrom fit --task`): a line on stdout when it is
/// done, else an error naming the task.
pub fn task_outcome(store: &Store, task: &Task, state: TaskState) -> anyhow::Result<()> {
    let index = task.index;
    match state {
        TaskState::Done(f) => {
            println!(
                "task {} ({}) done in {:.2} s: {}",
                index,
                task.label(),
                f.wall_time_s,
                store.results(task).display()
            );
            Ok(())
        }
        TaskState::Failed(f) => anyhow::bail!(
            "task {} ({}) failed: {}",
            index,
            task.label(),
            f.error.unwrap_or_default()
        ),
        TaskState::Running { marker, .. } => anyhow::bail!(
            "task {index} ({}) is running in process {} on {}: not started again",
            task.label(),
            marker.pid,
            marker.host
        ),
        TaskState::Missing => {
            anyhow::bail!("task {index} ({}): no result after its run", task.label())
        }
    }
}

fn status(path: &Path, out: &OutArg) -> anyhow::Result<()> {
    let (sweep, tasks, store) = open(path, out)?;
    let st = slurm::states(&store, &tasks);
    for (t, s) in tasks.iter().zip(&st) {
        let info = match s {
            TaskState::Done(f) => format!("{:.2} s on {}", f.wall_time_s, f.host),
            TaskState::Failed(f) => f.error_line().to_string(),
            TaskState::Running { marker, .. } => format!(
                "pid {} on {}{}",
                marker.pid,
                marker.host,
                marker
                    .slurm_job
                    .as_ref()
                    .map_or(String::new(), |j| format!(", Slurm job {j}"))
            ),
            TaskState::Missing => String::new(),
        };
        println!(
            "{:>4} {:<8} {}  {}{}",
            t.index,
            s.word(),
            t.folder_name(),
            t.label(),
            if info.is_empty() {
                String::new()
            } else {
                format!("  [{info}]")
            }
        );
    }
    let c = counts(&st);
    println!(
        "{}: {} tasks: {} done, {} running, {} stale, {} failed, {} missing",
        sweep.title,
        tasks.len(),
        c[0],
        c[1],
        c[2],
        c[3],
        c[4]
    );
    Ok(())
}

fn collect(path: &Path, out: &OutArg) -> anyhow::Result<()> {
    let (sweep, tasks, store) = open(path, out)?;
    let st = slurm::states(&store, &tasks);
    let r = envelope::collect(&sweep, &store, &tasks, &st)?;
    println!(
        "{}: envelope of {} columns over {} done tasks ({} failed, {} not run); {} plots; {}",
        sweep.title,
        r.columns.len(),
        r.done,
        r.failed,
        r.missing,
        r.plots.len(),
        store.dir.join("sweep.md").display()
    );
    Ok(())
}
