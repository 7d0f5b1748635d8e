//! The task folders of a sweep and one task's run.
//!
//! Layout of the output folder `DIR`:
//! - `DIR/sweep.json`: the task list (index, folder, hash, the point's values);
//! - `DIR/tasks/<index>-<hash>/case.toml`: the resolved case file (runs alone: `flexrom fly case.toml`);
//! - `DIR/tasks/<index>-<hash>/results/`: the results, renamed into place whole when the task ends well;
//! - `done.json` (wall time, host, finish time) or `failed.json` (the error text) beside them;
//! - `running.json` (pid and its start time, host, Slurm job id) while the task runs: a killed task leaves it
//!   behind with no result (a `.results.tmp-*` folder at most, removed by the next run), which [`status`] names
//!   stale, and so does a later process given the same pid (another start time).
//!
//! A task is complete when `done.json` and `results/` are both there; nothing else is ever reused.

use super::SweepError;
use super::tasks::Task;
use crate::output::{write_atomic, write_json};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What runs one task: its resolved case file and the (empty, temporary) folder its results go into.
pub type Runner<'a> = dyn Fn(&Task, &Path, &Path) -> anyhow::Result<()> + Sync + 'a;

/// The marker of a finished task (`done.json`, or `failed.json` with `error`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Finished {
    /// `done` or `failed`.
    pub status: String,
    /// Wall time of the run [s].
    pub wall_time_s: f64,
    /// When it ended [s since the Unix epoch].
    pub finished_unix_s: f64,
    /// Host and process that ran it.
    pub host: String,
    pub pid: u32,
    /// The Slurm job (`<array job>_<task>`), when Slurm ran it.
    pub slurm_job: Option<String>,
    /// The error, with its causes (failed tasks only).
    pub error: Option<String>,
}

impl Finished {
    /// The first line of the error (empty for a task that did not fail).
    pub fn error_line(&self) -> &str {
        self.error
            .as_deref()
            .unwrap_or("")
            .lines()
            .next()
            .unwrap_or("")
    }
}

/// The marker of a running task (`running.json`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Running {
    /// Host and process running it.
    pub host: String,
    pub pid: u32,
    /// The Slurm job (`<array job>_<task>`), when Slurm runs it.
    pub slurm_job: Option<String>,
    /// When it started [s since the Unix epoch].
    pub started_unix_s: f64,
    /// The process's start time on its host (`/proc/<pid>/stat`, clock ticks since boot), which tells it from a
    /// later process given the same pid; absent in markers of earlier versions and where there is no `/proc`.
    #[serde(default)]
    pub process_start: Option<u64>,
}

/// The state of one task.
#[derive(Debug, Clone)]
pub enum TaskState {
    /// Complete: its marker.
    Done(Finished),
    /// Ended with an error: its marker.
    Failed(Finished),
    /// A `running.json` is there; `alive` is whether its process still runs (checked when it is on this host:
    /// `Some(false)` is a killed run, stale), `None` when it cannot be told from here.
    Running {
        /// The marker.
        marker: Running,
        /// Whether the process is alive.
        alive: Option<bool>,
    },
    /// Never run, or its folder was deleted.
    Missing,
}

impl TaskState {
    /// `done`, `failed`, `running`, `stale` (a running marker of a dead process) or `missing`.
    pub fn word(&self) -> &'static str {
        match self {
            TaskState::Done(_) => "done",
            TaskState::Failed(_) => "failed",
            TaskState::Running {
                alive: Some(false), ..
            } => "stale",
            TaskState::Running { .. } => "running",
            TaskState::Missing => "missing",
        }
    }

    /// Whether a run of the sweep must (re)run the task: not done and not running elsewhere.
    pub fn needs_run(&self) -> bool {
        matches!(
            self,
            TaskState::Failed(_)
                | TaskState::Missing
                | TaskState::Running {
                    alive: Some(false),
                    ..
                }
        )
    }
}

/// The name of this host (`/proc/sys/kernel/hostname`, else `$HOSTNAME`, else `unknown`).
pub fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown".into())
}

/// The start time of process `pid` of this host (field 22 of `/proc/<pid>/stat`, clock ticks since boot) and
/// whether it has ended (a zombie); `None` when it is not there.
fn process_stat(pid: u32) -> Option<(u64, bool)> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // the fields after the command name in parentheses: state (3), ..., starttime (22)
    let rest: Vec<&str> = stat.rsplit(')').next()?.split_whitespace().collect();
    let start = rest.get(19)?.parse().ok()?;
    Some((start, rest.first() == Some(&"Z")))
}

/// The start time of this process ([`process_stat`]).
pub fn process_start_here() -> Option<u64> {
    process_stat(std::process::id()).map(|(s, _)| s)
}

/// Whether process `pid` of this host, started at `start` (when known: a process given the same pid later is
/// another one), is alive (`None` where it cannot be told: no `/proc`).
pub fn process_alive(pid: u32, start: Option<u64>) -> Option<bool> {
    if !Path::new("/proc/self").exists() {
        return None;
    }
    Some(match process_stat(pid) {
        None => false,
        Some((_, true)) => false,
        Some((s, false)) => start.is_none_or(|t| t == s),
    })
}

fn now_unix_s() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// The Slurm job of this process (`SLURM_ARRAY_JOB_ID_SLURM_ARRAY_TASK_ID`, else `SLURM_JOB_ID`), if any.
pub fn slurm_job_here() -> Option<String> {
    match (
        std::env::var("SLURM_ARRAY_JOB_ID"),
        std::env::var("SLURM_ARRAY_TASK_ID"),
    ) {
        (Ok(j), Ok(t)) => Some(format!("{j}_{t}")),
        _ => std::env::var("SLURM_JOB_ID").ok(),
    }
}

/// The task folders of one sweep's output folder.
#[derive(Debug, Clone)]
pub struct Store {
    /// The output folder `DIR`.
    pub dir: PathBuf,
}

#[derive(Serialize)]
struct ListEntry<'a> {
    index: usize,
    folder: String,
    hash: &'a str,
    values: toml::Table,
}

impl Store {
    /// The store in `dir` (created when missing).
    pub fn open(dir: &Path) -> Result<Store, SweepError> {
        let dir = std::path::absolute(dir).map_err(SweepError::io(dir))?;
        std::fs::create_dir_all(dir.join("tasks")).map_err(SweepError::io(&dir))?;
        Ok(Store { dir })
    }

    /// The folder of `task`.
    pub fn folder(&self, task: &Task) -> PathBuf {
        self.dir.join("tasks").join(task.folder_name())
    }

    /// The results folder of `task` (there when the task is done).
    pub fn results(&self, task: &Task) -> PathBuf {
        self.folder(task).join("results")
    }

    /// Write `sweep.json` (the task list) and every task's `case.toml` (unchanged files are not rewritten).
    pub fn write_tasks(&self, tasks: &[Task]) -> Result<(), SweepError> {
        let list: Vec<ListEntry> = tasks
            .iter()
            .map(|t| ListEntry {
                index: t.index,
                folder: t.folder_name(),
                hash: &t.hash,
                values: t.values.iter().cloned().collect(),
            })
            .collect();
        let p = self.dir.join("sweep.json");
        write_json(&p, &list).map_err(SweepError::io(&p))?;
        for t in tasks {
            self.write_case(t)?;
        }
        Ok(())
    }

    fn write_case(&self, task: &Task) -> Result<PathBuf, SweepError> {
        let p = self.folder(task).join("case.toml");
        if std::fs::read_to_string(&p).ok().as_deref() != Some(task.case_text.as_str()) {
            write_atomic(&p, task.case_text.as_bytes()).map_err(SweepError::io(&p))?;
        }
        Ok(p)
    }

    /// The state of `task` from its markers.
    pub fn state(&self, task: &Task) -> TaskState {
        let f = self.folder(task);
        let read = |name: &str| -> Option<Finished> {
            serde_json::from_str(&std::fs::read_to_string(f.join(name)).ok()?).ok()
        };
        if f.join("results").is_dir()
            && let Some(m) = read("done.json")
        {
            return TaskState::Done(m);
        }
        if let Some(m) = std::fs::read_to_string(f.join("running.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<Running>(&t).ok())
        {
            let alive = if m.host == host_name() {
                process_alive(m.pid, m.process_start)
            } else {
                None
            };
            return TaskState::Running { marker: m, alive };
        }
        if let Some(m) = read("failed.json") {
            return TaskState::Failed(m);
        }
        TaskState::Missing
    }

    /// Run `task` with `runner` unless it is complete or running in a live process of this host: the results are written into a temporary folder and renamed
    /// into place at the end, then `done.json`; an error (or a panic) writes `failed.json` and no results. Returns
    /// the task's state after it.
    pub fn run(&self, task: &Task, runner: &Runner) -> Result<TaskState, SweepError> {
        if let s @ (TaskState::Done(_)
        | TaskState::Running {
            alive: Some(true), ..
        }) = self.state(task)
        {
            return Ok(s);
        }
        let folder = self.folder(task);
        let case = self.write_case(task)?;
        for name in ["done.json", "failed.json"] {
            let p = folder.join(name);
            if p.exists() {
                std::fs::remove_file(&p).map_err(SweepError::io(&p))?;
            }
        }
        self.remove_temporaries(&folder)?;
        let (host, pid, slurm_job) = (host_name(), std::process::id(), slurm_job_here());
        let running = folder.join("running.json");
        write_json(
            &running,
            &Running {
                host: host.clone(),
                pid,
                slurm_job: slurm_job.clone(),
                started_unix_s: now_unix_s(),
                process_start: process_start_here(),
            },
        )
        .map_err(SweepError::io(&running))?;
        let tmp = folder.join(format!(".results.tmp-{pid}-{}", task.index));
        std::fs::create_dir_all(&tmp).map_err(SweepError::io(&tmp))?;
        let t0 = std::time::Instant::now();
        let outcome =
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| runner(task, &case, &tmp)))
                .unwrap_or_else(|p| {
                    let what = p
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_else(|| "a panic".into());
                    Err(anyhow::anyhow!("the run panicked: {what}"))
                });
        let mut marker = Finished {
            status: "done".into(),
            wall_time_s: t0.elapsed().as_secs_f64(),
            finished_unix_s: 0.0,
            host,
            pid,
            slurm_job,
            error: None,
        };
        let results = folder.join("results");
        match outcome {
            Ok(()) => {
                if results.exists() {
                    std::fs::remove_dir_all(&results).map_err(SweepError::io(&results))?;
                }
                std::fs::rename(&tmp, &results).map_err(SweepError::io(&results))?;
                marker.finished_unix_s = now_unix_s();
                let p = folder.join("done.json");
                write_json(&p, &marker).map_err(SweepError::io(&p))?;
            }
            Err(e) => {
                std::fs::remove_dir_all(&tmp).map_err(SweepError::io(&tmp))?;
                marker.status = "failed".into();
                marker.error = Some(format!("{e:#}"));
                marker.finished_unix_s = now_unix_s();
                let p = folder.join("failed.json");
                write_json(&p, &marker).map_err(SweepError::io(&p))?;
            }
        }
        std::fs::remove_file(&running).map_err(SweepError::io(&running))?;
        Ok(self.state(task))
    }

    /// Remove the temporary results folders a killed run left in `folder`.
    fn remove_temporaries(&self, folder: &Path) -> Result<(), SweepError> {
        let entries = match std::fs::read_dir(folder) {
            Ok(e) => e,
            Err(_) => return Ok(()),
        };
        for e in entries.flatten() {
            if e.file_name().to_string_lossy().starts_with(".results.tmp-") {
                let p = e.path();
                std::fs::remove_dir_all(&p).map_err(SweepError::io(&p))?;
            }
        }
        let running = folder.join("running.json");
        if running.exists() {
            std::fs::remove_file(&running).map_err(SweepError::io(&running))?;
        }
        Ok(())
    }
}

/// The states of all tasks, counted: (done, running, stale, failed, missing).
pub fn counts(states: &[TaskState]) -> [usize; 5] {
    let mut c = [0; 5];
    for s in states {
        let k = match s.word() {
            "done" => 0,
            "running" => 1,
            "stale" => 2,
            "failed" => 3,
            _ => 4,
        };
        c[k] += 1;
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_process_is_alive_only_with_its_own_start_time() {
        if !Path::new("/proc/self").exists() {
            return;
        }
        let me = std::process::id();
        let start = process_start_here().expect("a start time in /proc/self/stat");
        assert_eq!(process_alive(me, Some(start)), Some(true));
        assert_eq!(process_alive(me, None), Some(true));
        // the same pid with another start time is a later process: the marker's one has ended
        assert_eq!(process_alive(me, Some(start + 1)), Some(false));
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        child.wait().unwrap();
        assert_eq!(process_alive(pid, None), Some(false));
    }
}
