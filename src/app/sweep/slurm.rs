//! The Slurm backend: one `sbatch` job-array script in the output folder, the tasks that need a run submitted
//! as its array (`--array=1,4,7`), followed with `squeue` (and `sacct` where accounting is on) until none is
//! queued ([`run_array`]: the one function of every caller). Each array task of a sweep runs `flexrom sweep
//! run-task SWEEP.toml --out DIR --index $SLURM_ARRAY_TASK_ID` with the absolute path of the running binary, so it
//! writes the same task folders as the local backend; those of `flexrom fit --backend slurm` run `flexrom fit ...
//! --task $SLURM_ARRAY_TASK_ID` ([`ArrayJob`] holds the command).

use super::file::{SlurmOptions, SweepFile};
use super::store::{Store, TaskState};
use super::tasks::Task;
use crate::progress::Progress;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A Slurm command that could not run, failed, or answered what could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SlurmError {
    /// The command could not be started (not installed, not on PATH).
    #[error("cannot run `{command}` (is Slurm installed and on PATH?)")]
    Spawn {
        /// The command line.
        command: String,
        /// The error of the spawn.
        source: std::io::Error,
    },
    /// The command ended with an error status.
    #[error("`{command}` failed ({status}): {stderr}")]
    Failed {
        /// The command line.
        command: String,
        /// Its exit status.
        status: String,
        /// Its standard error, trimmed.
        stderr: String,
    },
    /// The command's output is not what was expected.
    #[error("`{command}`: cannot read its output `{output}`")]
    Parse {
        /// The command line.
        command: String,
        /// What it printed.
        output: String,
    },
}

/// Run `program args`, returning its standard output; a failure is typed with the command and its stderr.
fn run(program: &str, args: &[String]) -> Result<String, SlurmError> {
    let command = std::iter::once(program.to_string())
        .chain(args.iter().cloned())
        .collect::<Vec<_>>()
        .join(" ");
    let out = Command::new(program)
        .args(args)
        .output()
        .map_err(|source| SlurmError::Spawn {
            command: command.clone(),
            source,
        })?;
    if !out.status.success() {
        return Err(SlurmError::Failed {
            command,
            status: out.status.to_string(),
            stderr: String::from_utf8_lossy(&out.stderr).trim().to_string(),
        });
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Quote `s` for a POSIX shell.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// What each array task of a job runs: the job's name (`flexrom-sweep-<title>`) and the command line (the
/// absolute path of the program first), to which the script appends the array index (`"$SLURM_ARRAY_TASK_ID"`).
#[derive(Debug, Clone)]
pub struct ArrayJob {
    /// The job name (`--job-name`; characters other than ASCII letters and digits become `_`, at most 64).
    pub name: String,
    /// The command line of one array task, without its index.
    pub command: Vec<String>,
}

impl ArrayJob {
    /// The array job of a sweep: `exe sweep run-task SWEEP --out DIR --index $SLURM_ARRAY_TASK_ID`.
    pub fn sweep(sweep: &SweepFile, store: &Store, exe: &Path) -> ArrayJob {
        ArrayJob {
            name: format!("flexrom-sweep-{}", sweep.title),
            command: [
                exe.as_os_str(),
                "sweep".as_ref(),
                "run-task".as_ref(),
                sweep.path.as_os_str(),
                "--out".as_ref(),
                store.dir.as_os_str(),
                "--index".as_ref(),
            ]
            .iter()
            .map(|a| a.to_string_lossy().into_owned())
            .collect(),
        }
    }
}

/// The job-array script's text: its `#SBATCH` lines from `options`, then `job`'s command with the array index.
pub fn script(job: &ArrayJob, store: &Store, options: &SlurmOptions) -> String {
    let mut s = String::from("#!/bin/sh\n");
    let name: String = job
        .name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .take(64)
        .collect();
    s.push_str(&format!("#SBATCH --job-name={name}\n"));
    s.push_str(&format!(
        "#SBATCH --output={}/slurm/%A_%a.out\n",
        store.dir.display()
    ));
    if let Some(p) = &options.partition {
        s.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(t) = &options.time {
        s.push_str(&format!("#SBATCH --time={t}\n"));
    }
    if let Some(m) = &options.memory {
        s.push_str(&format!("#SBATCH --mem={m}\n"));
    }
    if let Some(c) = options.cpus_per_task {
        s.push_str(&format!("#SBATCH --cpus-per-task={c}\n"));
        s.push_str(&format!("export RAYON_NUM_THREADS={c}\n"));
    }
    let command: Vec<String> = job.command.iter().map(|a| quote(a)).collect();
    s.push_str(&format!(
        "exec {} \"$SLURM_ARRAY_TASK_ID\"\n",
        command.join(" ")
    ));
    s
}

/// Write the job-array script `DIR/<file>` (`sweep.sbatch`, `fit.sbatch`); returns its path.
pub fn write_script(
    job: &ArrayJob,
    store: &Store,
    options: &SlurmOptions,
    file: &str,
) -> Result<PathBuf, super::SweepError> {
    let p = store.dir.join(file);
    let slurm_dir = store.dir.join("slurm");
    std::fs::create_dir_all(&slurm_dir).map_err(super::SweepError::io(&slurm_dir))?;
    crate::output::write_atomic(&p, script(job, store, options).as_bytes())
        .map_err(super::SweepError::io(&p))?;
    Ok(p)
}

/// Submit the array tasks `indices` of `script`; returns the job id.
pub fn submit(script: &Path, indices: &[usize]) -> Result<String, SlurmError> {
    let array = indices
        .iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let args = vec![
        "--parsable".to_string(),
        format!("--array={array}"),
        script.to_string_lossy().into_owned(),
    ];
    let out = run("sbatch", &args)?;
    // `--parsable` prints `jobid` or `jobid;cluster`
    let id = out.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        return Err(SlurmError::Parse {
            command: format!("sbatch {}", args.join(" ")),
            output: out.trim().to_string(),
        });
    }
    Ok(id)
}

/// The queued (pending or running) entries of job `job`: `squeue`'s job ids (`123_4`, `123_[5-7]`).
pub fn queued(job: &str) -> Result<Vec<String>, SlurmError> {
    let args = vec![
        "-h".to_string(),
        "-j".to_string(),
        job.to_string(),
        "-o".to_string(),
        "%i".to_string(),
    ];
    match run("squeue", &args) {
        Ok(out) => Ok(out.lines().map(|l| l.trim().to_string()).collect()),
        // a job gone from the controller's memory is no longer queued
        Err(SlurmError::Failed { stderr, .. }) if stderr.contains("Invalid job id") => Ok(vec![]),
        Err(e) => Err(e),
    }
}

/// Every job id in the queue (array tasks as `123_4`), to tell a running marker's job from a gone one.
pub fn all_queued() -> Result<Vec<String>, SlurmError> {
    let args = vec!["-h".to_string(), "-o".to_string(), "%i".to_string()];
    Ok(run("squeue", &args)?
        .lines()
        .map(|l| l.trim().to_string())
        .collect())
}

/// What `sacct` says of an array's tasks: (job id, state).
pub type Accounting = Vec<(String, String)>;

/// The final states of job `job`'s array tasks from `sacct` (`(job id, state)`), or `None` where accounting is off.
pub fn accounting(job: &str) -> Option<Accounting> {
    let args = vec![
        "-n".to_string(),
        "-X".to_string(),
        "-P".to_string(),
        "-j".to_string(),
        job.to_string(),
        "-o".to_string(),
        "JobID,State".to_string(),
    ];
    let out = run("sacct", &args).ok()?;
    Some(
        out.lines()
            .filter_map(|l| l.split_once('|'))
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect(),
    )
}

/// A running marker's Slurm job that is no longer queued makes the task stale (it was cancelled or its node
/// died): `states` refined with the queue `queue` ([`all_queued`]).
pub fn refine(states: &mut [TaskState], queue: &[String]) {
    for s in states.iter_mut() {
        if let TaskState::Running { marker, alive } = s
            && let Some(job) = &marker.slurm_job
            && alive.is_none()
            && !queue.iter().any(|q| q == job)
        {
            *alive = Some(false);
        }
    }
}

/// Every task's state; the running markers of Slurm jobs no longer queued are stale (when `squeue` answers).
pub fn states(store: &Store, tasks: &[Task]) -> Vec<TaskState> {
    let mut s: Vec<TaskState> = tasks.iter().map(|t| store.state(t)).collect();
    let slurm_markers = s.iter().any(
        |x| matches!(x, TaskState::Running { marker, alive: None } if marker.slurm_job.is_some()),
    );
    if slurm_markers && let Ok(q) = all_queued() {
        refine(&mut s, &q);
    }
    s
}

/// What [`run_array`] did.
#[derive(Debug, Clone)]
pub struct ArrayRun {
    /// The job id and the indices of the tasks it ran; `None` when every task was done or running already.
    pub submitted: Option<(String, Vec<usize>)>,
    /// What `sacct` says of the submitted tasks (where accounting is on).
    pub accounting: Option<Accounting>,
    /// Every task's state afterwards ([`states`]), in the order of the tasks.
    pub states: Vec<TaskState>,
}

/// Run the tasks of `tasks` that [need a run](TaskState::needs_run) as one Slurm job array of `job`: the script
/// `DIR/<script_file>`, `sbatch` of their indices (said through `progress`), followed until none is queued
/// (every `poll`). The one way every caller (`flexrom sweep`, `flexrom fit`) runs tasks on Slurm.
pub fn run_array(
    store: &Store,
    tasks: &[Task],
    job: &ArrayJob,
    options: &SlurmOptions,
    script_file: &str,
    poll: std::time::Duration,
    progress: &dyn Progress,
) -> Result<ArrayRun, super::SweepError> {
    let todo: Vec<Task> = tasks
        .iter()
        .zip(states(store, tasks))
        .filter(|(_, s)| s.needs_run())
        .map(|(t, _)| t.clone())
        .collect();
    if todo.is_empty() {
        return Ok(ArrayRun {
            submitted: None,
            accounting: None,
            states: states(store, tasks),
        });
    }
    let script = write_script(job, store, options, script_file)?;
    let indices: Vec<usize> = todo.iter().map(|t| t.index).collect();
    let id = submit(&script, &indices)?;
    progress.note(&format!(
        "submitted job {id}: {} of {} tasks ({}), script {}",
        todo.len(),
        tasks.len(),
        indices
            .iter()
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(","),
        script.display()
    ));
    let (_, accounting) = follow(store, &todo, &id, progress, poll)?;
    Ok(ArrayRun {
        submitted: Some((id, indices)),
        accounting,
        states: states(store, tasks),
    })
}

/// Follow job `job` (running `tasks`) until `squeue` lists none of it, every `poll`; `progress` counts the
/// finished tasks (done or failed). Returns the tasks' states afterwards and what `sacct` says of them (if on).
pub fn follow(
    store: &Store,
    tasks: &[Task],
    job: &str,
    progress: &dyn Progress,
    poll: std::time::Duration,
) -> Result<(Vec<TaskState>, Option<Accounting>), SlurmError> {
    progress.set_length(tasks.len() as u64);
    let mut shown = 0;
    loop {
        let q = queued(job)?;
        let finished = tasks
            .iter()
            .filter(|t| matches!(store.state(t), TaskState::Done(_) | TaskState::Failed(_)))
            .count();
        if finished > shown {
            progress.inc((finished - shown) as u64);
            shown = finished;
        }
        progress.set_message(&format!("job {job}: {} queued", q.len()));
        if q.is_empty() {
            break;
        }
        std::thread::sleep(poll);
    }
    let mut states: Vec<TaskState> = tasks.iter().map(|t| store.state(t)).collect();
    refine(&mut states, &[]);
    Ok((states, accounting(job)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_script_runs_the_jobs_command_quoted_with_the_array_index() {
        let store = Store {
            dir: PathBuf::from("/runs/fit it"),
        };
        let job = ArrayJob {
            name: "flexrom-fit-wing's rom".into(),
            command: vec![
                "/bin/flexrom".into(),
                "fit".into(),
                "/d/it's.bdf".into(),
                "--task".into(),
            ],
        };
        let options = SlurmOptions {
            partition: Some("short".into()),
            time: Some("00:05:00".into()),
            memory: None,
            cpus_per_task: Some(2),
        };
        let s = script(&job, &store, &options);
        assert_eq!(
            s,
            "#!/bin/sh\n#SBATCH --job-name=flexrom-fit-wing_s_rom\n#SBATCH --output=/runs/fit it/slurm/%A_%a.out\n\
             #SBATCH --partition=short\n#SBATCH --time=00:05:00\n#SBATCH --cpus-per-task=2\n\
             export RAYON_NUM_THREADS=2\n\
             exec '/bin/flexrom' 'fit' '/d/it'\\''s.bdf' '--task' \"$SLURM_ARRAY_TASK_ID\"\n"
        );
    }

    #[test]
    fn a_running_marker_of_a_job_gone_from_the_queue_is_stale() {
        let running = |job: &str| TaskState::Running {
            marker: super::super::store::Running {
                host: "other".into(),
                pid: 1,
                slurm_job: Some(job.into()),
                started_unix_s: 0.0,
                process_start: None,
            },
            alive: None,
        };
        let mut st = vec![running("7_1"), running("7_2")];
        refine(&mut st, &["7_2".to_string()]);
        assert_eq!(st[0].word(), "stale");
        assert_eq!(st[1].word(), "running");
    }
}
