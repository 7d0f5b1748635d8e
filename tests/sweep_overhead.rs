//! The Slurm backend's overhead per task against running the same task alone, measured on the one-node cluster
//! of `.ci/slurm` and written into `outputs/benchmarks/sweep.md` (the section between its
//! `<!-- slurm-overhead -->` markers). Not a check: ignored in the test runs; regenerate with
//!
//! `cargo test --locked --test sweep_overhead -- --ignored --nocapture`
//!
//! Rounds of: one sweep task (the Patil-wing task of `sweep_local.rs`) alone (`flexrom sweep run-task`) and through
//! Slurm (a one-point sweep, `--backend slurm --poll 0.05`), each in a fresh folder; the cantilever's 2-mode fit
//! locally and through Slurm with 4 cases a task and with every case in one task.

mod sweep_common;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use sweep_common::*;

const ROUNDS: usize = 5;
const BEGIN: &str = "<!-- slurm-overhead: written by tests/sweep_overhead.rs -->";
const END: &str = "<!-- /slurm-overhead -->";

/// Wall time of `flexrom args` (with `env`), which must succeed [s].
fn timed(args: &[&str], env: &[(&str, &str)]) -> f64 {
    let t0 = std::time::Instant::now();
    let o = flexrom_env(args, env);
    let t = t0.elapsed().as_secs_f64();
    assert!(
        o.status.success(),
        "flexrom {args:?}:\n{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    t
}

/// The task's own wall time from its `done.json` [s].
fn own(out: &Path) -> f64 {
    marker(&task_dirs(out)[0], "done.json").unwrap()["wall_time_s"]
        .as_f64()
        .unwrap()
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

fn range(v: &[f64]) -> String {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    format!("{:.2} (from {lo:.2} to {hi:.2})", median(v))
}

#[test]
#[ignore = "a measurement: writes outputs/benchmarks/sweep.md"]
fn slurm_overhead_per_task() {
    let Some(conf) = cluster() else { return };
    let env = [("SLURM_CONF", conf.to_str().unwrap())];
    let dir = scratch("overhead");
    let sweep = dir.join("one.toml");
    std::fs::write(
        &sweep,
        format!(
            "title = \"one task\"\nbase = \"{}\"\nkind = \"trim\"\nrom = \"{}\"\n[[point]]\n\
             \"flight.speed_m_s\" = 25.0\n\"time.initial_qdot\" = [0.02, 0.02, 0.02, 0.0, 0.02]\n\
             \"time.duration_s\" = 0.05\n\"time.wake_rows\" = 20\n",
            root()
                .join("bdf-examples/flight/patil_flutter.toml")
                .display(),
            rom_file().display()
        ),
    )
    .unwrap();
    let s = sweep.to_str().unwrap();
    let deck = root().join("bdf-examples/cantilever.bdf");
    let d = deck.to_str().unwrap();
    let mut table = String::from(
        "| round | task alone [s] | its own wall time [s] | through Slurm [s] | its own wall time [s] | overhead [s] \
         | fit local [s] | fit, 4 cases a task [s] | fit, 1 task [s] |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    let (mut overhead, mut per_fit_task, mut fit_one) = (vec![], vec![], vec![]);
    let mut cases = 0;
    for round in 1..=ROUNDS {
        let (a, b) = (
            dir.join(format!("alone{round}")),
            dir.join(format!("slurm{round}")),
        );
        let t_alone = timed(
            &[
                "sweep",
                "run-task",
                s,
                "--index",
                "0",
                "--out",
                a.to_str().unwrap(),
            ],
            &[],
        );
        let t_slurm = timed(
            &[
                "sweep",
                s,
                "--backend",
                "slurm",
                "--poll",
                "0.05",
                "--out",
                b.to_str().unwrap(),
            ],
            &env,
        );
        let fit_dir = dir.join(format!("fit{round}"));
        let rom = |name: &str| fit_dir.join(name).to_string_lossy().into_owned();
        let (local, seven, one) = (rom("local.json"), rom("seven.json"), rom("one.json"));
        let t_fit = timed(&["fit", d, "--modes", "2", "--out", &local], &[]);
        let slurm_fit = |out: &str, per_task: &str| {
            let args = [
                "fit",
                d,
                "--modes",
                "2",
                "--out",
                out,
                "--backend",
                "slurm",
                "--cases-per-task",
                per_task,
                "--poll",
                "0.05",
            ];
            timed(&args, &env)
        };
        let t_seven = slurm_fit(&seven, "4");
        let t_one = slurm_fit(&one, "1000");
        let tasks = task_dirs(&PathBuf::from(&seven).with_extension("fit-tasks")).len();
        let list: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(
                PathBuf::from(&one)
                    .with_extension("fit-tasks")
                    .join("sweep.json"),
            )
            .unwrap(),
        )
        .unwrap();
        cases = list[0]["values"]["last_case"].as_u64().unwrap() + 1;
        overhead.push(t_slurm - t_alone);
        // two array tasks run at a time on the node's 2 CPUs
        per_fit_task.push((t_seven - t_fit) / (tasks as f64 / 2.0));
        fit_one.push(t_one - t_fit);
        let _ = writeln!(
            table,
            "| {round} | {t_alone:.2} | {:.2} | {t_slurm:.2} | {:.2} | {:.2} | {t_fit:.2} | {t_seven:.2} | {t_one:.2} |",
            own(&a),
            own(&b),
            t_slurm - t_alone
        );
        eprintln!("round {round} done");
    }
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let config = std::process::Command::new("scontrol")
        .args(["show", "config"])
        .env("SLURM_CONF", &conf)
        .output()
        .unwrap();
    let scheduler = String::from_utf8_lossy(&config.stdout)
        .lines()
        .find(|l| l.starts_with("SchedulerParameters"))
        .and_then(|l| l.split_once('='))
        .map_or("?".to_string(), |(_, v)| v.trim().to_string());
    let section = format!(
        "{BEGIN}\n\n{ROUNDS} rounds, `SchedulerParameters={scheduler}`, load average at the end {}. Overhead of a sweep task: the whole \
         `flexrom sweep --backend slurm` of the one task less `flexrom sweep run-task` of it alone, \
         {} s median. The cantilever's 2-mode fit ({cases} load cases) through Slurm with 4 cases a task, two array \
         tasks at a time, against the local fit: {} s per pair of array tasks; with every case in one array task, \
         {} s more than the local fit (an array task loads the deck, computes the modes and designs the cases \
         again before it solves its own).\n\n{table}\n{END}",
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" "),
        range(&overhead),
        range(&per_fit_task),
        range(&fit_one)
    );
    let md = root().join("outputs/benchmarks/sweep.md");
    let text = std::fs::read_to_string(&md).unwrap();
    let new = match (text.find(BEGIN), text.find(END)) {
        (Some(a), Some(b)) if a < b => format!("{}{section}{}", &text[..a], &text[b + END.len()..]),
        _ => panic!("{}: no section between {BEGIN} and {END}", md.display()),
    };
    flexrom::output::write_atomic(&md, new.as_bytes()).unwrap();
    eprintln!("{section}");
    std::fs::remove_dir_all(&dir).unwrap();
}
