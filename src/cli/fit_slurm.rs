//! `flexrom fit --backend slurm`: the corotational solves of the fit's load cases as the tasks of one Slurm job
//! array (the sweep's task store and submission, `app::sweep::slurm::run_array`; the tasks and their stored
//! solutions in `app::rom_fit_tasks`), then the least-squares fit in this process from the solutions read back.
//! Each array task runs `flexrom fit <the same arguments> --work DIR --task $SLURM_ARRAY_TASK_ID`.

use super::fit::FitArgs;
use super::sweep::{SlurmArgs, run_on_slurm, task_outcome};
use crate::app::rom_build::{BuildSummary, design_cases, fit_solved};
use crate::app::rom_fit_tasks::{case_range, read_solutions, tasks, write_solutions};
use crate::app::sweep::file::SlurmOptions;
use crate::app::sweep::slurm::ArrayJob;
use crate::app::sweep::store::{Store, TaskState};
use crate::app::sweep::tasks::Task;
use crate::fe::assembly::LinearSystem;
use crate::fe::structure::Structure;
use crate::progress::Silent;
use crate::rom::design::{Deflection, DesignOptions, solve_cases};
use crate::rom::model::{Provenance, ReducedModel, StiffnessForm};
use crate::rom::retained::RetainedModes;
use crate::statics::SolverOptions;
use anyhow::{Context, bail};
use std::path::{Path, PathBuf};

/// Where `flexrom fit` solves its load cases.
#[derive(Debug, Clone, clap::Args)]
pub struct FitBackend {
    /// Where the corotational solves of the load cases run: `local` (this process, on every core) or `slurm`
    /// (one Slurm job array, --cases-per-task cases a task, its task folders in --work; this process submits
    /// it, follows it with squeue and fits when every task is done). A job that was cancelled, killed or failed
    /// in part is resumed by the same command: only the tasks not done are submitted again, and a finished one
    /// submits nothing. The solutions come back bit for bit, so the ROM equals the local fit's.
    #[arg(long, default_value = "local", value_parser = ["local", "slurm"])]
    pub backend: String,
    /// Slurm: load cases solved by one array task.
    #[arg(long, value_name = "N", default_value_t = 8)]
    pub cases_per_task: usize,
    /// Slurm: the task folder (default: the ROM file's name with the extension `.fit-tasks`, beside it).
    #[arg(long, value_name = "DIR")]
    pub work: Option<PathBuf>,
    #[command(flatten)]
    pub slurm: SlurmArgs,
    /// Solve the load cases of task N of --work and store them (what each array task of --backend slurm runs).
    #[arg(long, value_name = "N", hide = true)]
    pub task: Option<usize>,
}

impl Default for FitBackend {
    fn default() -> FitBackend {
        FitBackend {
            backend: "local".into(),
            cases_per_task: 8,
            work: None,
            slurm: SlurmArgs::default(),
            task: None,
        }
    }
}

/// What the solves of the fit's cases need: the structure, its linear system, the retained modes, the design
/// and solver options and the constraint set.
pub struct FitProblem<'a> {
    pub s: &'a Structure<'a>,
    pub sys: &'a LinearSystem,
    pub retained: &'a RetainedModes<'a>,
    pub design: &'a DesignOptions,
    pub solver: &'a SolverOptions,
    pub spc: Option<u32>,
}

impl FitProblem<'_> {
    /// What the solves depend on besides the decks and the loads (the tasks' hash and case files).
    fn settings(&self) -> String {
        format!(
            "spc={:?} steps={} tangent_weight={:?}",
            self.spc, self.solver.steps, self.design.tangent_weight
        )
    }
}

fn absolute(p: &Path) -> anyhow::Result<PathBuf> {
    std::path::absolute(p)
        .with_context(|| format!("{}: cannot make the path absolute", p.display()))
}

/// The decks' absolute paths, the store and the tasks of the fit's `cases`.
fn open(
    args: &FitArgs,
    problem: &FitProblem,
    cases: &[crate::rom::design::DesignedCase],
) -> anyhow::Result<(Vec<PathBuf>, Store, Vec<Task>)> {
    let decks = args
        .decks
        .iter()
        .map(|d| absolute(d))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let work = match &args.backend.work {
        Some(w) => w.clone(),
        None => args.out.with_extension("fit-tasks"),
    };
    let store = Store::open(&work)?;
    let tasks = tasks(
        &problem.settings(),
        &decks,
        cases,
        args.backend.cases_per_task,
    )?;
    Ok((decks, store, tasks))
}

/// The command line of one array task: this binary, `fit` with the arguments that shape the solves, `--task`.
fn task_command(
    args: &FitArgs,
    problem: &FitProblem,
    decks: &[PathBuf],
    store: &Store,
) -> anyhow::Result<Vec<String>> {
    let exe = std::env::current_exe()
        .map_err(|e| anyhow::anyhow!("cannot find the path of the running flexrom: {e}"))?;
    let deflection = match args.max_tip_deflection {
        Deflection::Fraction(f) => format!("{f}"),
        Deflection::Metres(m) => format!("{m}m"),
    };
    let mut c: Vec<String> = vec![exe.to_string_lossy().into_owned(), "fit".into()];
    c.extend(decks.iter().map(|d| d.to_string_lossy().into_owned()));
    for (flag, value) in [
        ("--modes", args.modes.to_string()),
        ("--max-tip-deflection", deflection),
        ("--max-rotation", format!("{}", args.max_rotation)),
        ("--tangent-weight", format!("{}", args.tangent_weight)),
        ("--steps", args.steps.to_string()),
        ("--cases-per-task", args.backend.cases_per_task.to_string()),
        ("--work", store.dir.to_string_lossy().into_owned()),
        ("--out", absolute(&args.out)?.to_string_lossy().into_owned()),
    ] {
        c.push(flag.into());
        c.push(value);
    }
    if let Some(spc) = problem.spc {
        c.extend(["--spc".into(), spc.to_string()]);
    }
    c.push("--task".into());
    Ok(c)
}

/// Design the cases, solve them as a Slurm job array of the tasks not done yet, and fit from their solutions.
pub fn fit_on_slurm(
    args: &FitArgs,
    problem: &FitProblem,
    provenance: Provenance,
    form: StiffnessForm,
) -> anyhow::Result<(ReducedModel, BuildSummary)> {
    let p = problem;
    let cases = design_cases(p.s, p.sys, p.retained, p.design);
    let (decks, store, tasks) = open(args, p, &cases)?;
    store.write_tasks(&tasks)?;
    let stem = args
        .out
        .file_stem()
        .map_or("rom".into(), |s| s.to_string_lossy().into_owned());
    let job = ArrayJob {
        name: format!("flexrom-fit-{stem}"),
        command: task_command(args, p, &decks, &store)?,
    };
    let options = args.backend.slurm.options(&SlurmOptions::default());
    let t = std::time::Instant::now();
    let r = run_on_slurm(
        &store,
        &tasks,
        &job,
        &options,
        "fit.sbatch",
        &args.backend.slurm,
    )?;
    if r.submitted.is_none() {
        eprintln!(
            "every fit task in {} is done or running: nothing to submit",
            store.dir.display()
        );
    }
    let not_done: Vec<String> = tasks
        .iter()
        .zip(&r.states)
        .filter(|(_, s)| !matches!(s, TaskState::Done(_)))
        .map(|(t, s)| match s {
            TaskState::Failed(f) => format!("task {} failed: {}", t.index, f.error_line()),
            _ => format!("task {} {}", t.index, s.word()),
        })
        .collect();
    if !not_done.is_empty() {
        bail!(
            "{} of {} fit tasks are not done ({}); task folders and Slurm logs in {}: the same command submits \
             only those again",
            not_done.len(),
            tasks.len(),
            not_done.join("; "),
            store.dir.display()
        );
    }
    let sols = read_solutions(&store, &tasks, &cases, args.backend.cases_per_task)?;
    fit_solved(
        p.s,
        p.sys,
        p.retained,
        p.design,
        &cases,
        sols,
        t.elapsed().as_secs_f64(),
        provenance,
        form,
    )
    .context("least-squares fit")
}

/// Solve the cases of task `index` (one array task): the design made anew from the same arguments, the task run
/// through the store only when the submission wrote its folder (the same inputs, so the same loads).
pub fn run_task(args: &FitArgs, problem: &FitProblem, index: usize) -> anyhow::Result<()> {
    let p = problem;
    let cases = design_cases(p.s, p.sys, p.retained, p.design);
    let (_, store, tasks) = open(args, p, &cases)?;
    let Some(task) = tasks.get(index) else {
        bail!(
            "--task {index}: the fit has {} tasks of {} load cases",
            tasks.len(),
            cases.len()
        );
    };
    if !store.folder(task).is_dir() {
        bail!(
            "fit task {index}: no folder {} in {}: the load cases designed here differ from those of the \
             submission (other decks, flexrom version or arithmetic)",
            task.folder_name(),
            store.dir.display()
        );
    }
    let per_task = args.backend.cases_per_task;
    let with_response = p.design.tangent_weight > 0.0;
    let runner = |t: &Task, _case: &Path, out: &Path| -> anyhow::Result<()> {
        let mine = &cases[case_range(t.index, per_task, cases.len())];
        let sols: Vec<_> = solve_cases(
            p.s,
            p.sys,
            p.retained,
            mine,
            p.solver,
            with_response,
            &Silent,
        )
        .into_iter()
        .map(|r| r.map_err(|e| e.to_string()))
        .collect();
        write_solutions(out, mine, &sols)?;
        Ok(())
    };
    task_outcome(&store, task, store.run(task, &runner)?)
}
