//! `flexrom fit --backend slurm` on the one-node Slurm cluster of `.ci/slurm` (without one the test prints
//! `NOTICE: skipped, ...` and passes, unless `FLEXROM_REQUIRE_SLURM=1`, which makes it a failure).
//!
//! The cantilever deck's 2-mode fit with its load cases solved as a Slurm job array (4 cases a task) equals the
//! local fit: every number of the ROM file (tensors, mode shapes, fit report) within 1e-12 of the largest
//! magnitude of its array (the solutions come back bit for bit, so the fit repeats the local arithmetic and the
//! difference found is 0; 1e-12 is the bound the fit must meet, far below the solver's tolerance), the rest of the
//! file equal. A task whose folder is deleted is the only one submitted again and the ROM stays the same; a
//! finished fit submits nothing. Without Slurm's commands the fit is an error naming `sbatch`; `flexrom fit --help`
//! explains the backend.

mod sweep_common;
use std::path::Path;
use sweep_common::*;

/// The largest difference between the numbers of `a` and `b`, each relative to the largest magnitude of the array
/// it is in (of itself when it is not in an array); panics where the documents differ otherwise.
fn largest_difference(a: &serde_json::Value, b: &serde_json::Value, at: &str) -> f64 {
    use serde_json::Value as V;
    match (a, b) {
        (V::Object(x), V::Object(y)) => {
            let (kx, ky): (Vec<_>, Vec<_>) = (x.keys().collect(), y.keys().collect());
            assert_eq!(kx, ky, "{at}: other keys");
            x.iter()
                .map(|(k, v)| largest_difference(v, &y[k], &format!("{at}.{k}")))
                .fold(0.0, f64::max)
        }
        (V::Array(x), V::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: other lengths");
            let scale = x
                .iter()
                .chain(y)
                .filter_map(V::as_f64)
                .fold(0.0, |m: f64, v| m.max(v.abs()));
            x.iter()
                .zip(y)
                .enumerate()
                .map(|(k, (u, v))| match (u.as_f64(), v.as_f64()) {
                    (Some(u), Some(v)) if scale > 0.0 => (u - v).abs() / scale,
                    (Some(u), Some(v)) => (u - v).abs(),
                    _ => largest_difference(u, v, &format!("{at}[{k}]")),
                })
                .fold(0.0, f64::max)
        }
        (V::Number(_), V::Number(_)) => {
            let (u, v) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            let scale = u.abs().max(v.abs());
            if scale > 0.0 {
                (u - v).abs() / scale
            } else {
                0.0
            }
        }
        _ => {
            assert_eq!(a, b, "{at}");
            0.0
        }
    }
}

/// The ROM file `p` (header and tensors) as one JSON document without wall times.
fn rom_json(p: &Path) -> serde_json::Value {
    let rom = flexrom::app::rom_file::read_rom(p).unwrap();
    let mut v = serde_json::to_value(&rom).unwrap();
    without_timings(&mut v);
    v
}

#[test]
fn a_fit_through_slurm_equals_the_local_fit_and_resubmits_only_a_lost_task() {
    let Some(conf) = cluster() else { return };
    let env = [("SLURM_CONF", conf.to_str().unwrap())];
    let dir = scratch("fit-slurm");
    let deck = root().join("bdf-examples/cantilever.bdf");
    let d = deck.to_str().unwrap();
    let (local, remote) = (dir.join("local/rom.json"), dir.join("slurm/rom.json"));
    let work = dir.join("slurm/rom.fit-tasks");
    let t0 = std::time::Instant::now();
    ok(&["fit", d, "--modes", "2", "--out", local.to_str().unwrap()]);
    let t_local = t0.elapsed().as_secs_f64();
    let fit = || {
        let o = flexrom_env(
            &[
                "fit",
                d,
                "--modes",
                "2",
                "--out",
                remote.to_str().unwrap(),
                "--backend",
                "slurm",
                "--cases-per-task",
                "4",
                "--poll",
                "0.2",
            ],
            &env,
        );
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(
            o.status.success(),
            "{}\n{err}",
            String::from_utf8_lossy(&o.stdout)
        );
        err
    };
    let t0 = std::time::Instant::now();
    let err = fit();
    let t_slurm = t0.elapsed().as_secs_f64();
    let tasks = task_dirs(&work);
    let n = tasks.len();
    assert!(n >= 3, "{n} tasks");
    assert!(
        err.contains("submitted job") && err.contains(&format!(" {n} of {n} tasks")),
        "{err}"
    );
    eprintln!("fit of {n} tasks: local {t_local:.1} s, through Slurm {t_slurm:.1} s");
    assert!(work.join("fit.sbatch").is_file());
    for t in &tasks {
        let m = marker(t, "done.json").expect("done.json");
        assert!(m["slurm_job"].is_string(), "{m}");
        assert!(t.join("results/cases.msgpack").is_file());
    }
    let reference = rom_json(&local);
    let e = largest_difference(&reference, &rom_json(&remote), "rom");
    eprintln!("largest relative difference between the local and the Slurm fit: {e:e}");
    assert!(
        e <= 1e-12,
        "the fit through Slurm differs from the local fit by {e:e}"
    );
    // a lost task is the only one submitted again
    std::fs::remove_dir_all(&tasks[1]).unwrap();
    let err = fit();
    assert!(err.contains(&format!("1 of {n} tasks (1)")), "{err}");
    let e = largest_difference(&reference, &rom_json(&remote), "rom");
    assert!(
        e <= 1e-12,
        "after the resubmission the fit differs by {e:e}"
    );
    // nothing left to submit
    let err = fit();
    assert!(
        err.contains("nothing to submit") && !err.contains("submitted job"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Without Slurm's commands the fit stops with an error naming `sbatch`, after writing its task folders, and
/// writes no ROM.
#[test]
fn a_fit_through_slurm_without_sbatch_is_an_error() {
    let dir = scratch("fit-no-slurm");
    let deck = root().join("bdf-examples/cantilever.bdf");
    let rom = dir.join("rom.json");
    let empty = dir.join("bin");
    std::fs::create_dir_all(&empty).unwrap();
    let o = flexrom_env(
        &[
            "fit",
            deck.to_str().unwrap(),
            "--modes",
            "1",
            "--out",
            rom.to_str().unwrap(),
            "--backend",
            "slurm",
        ],
        &[("PATH", empty.to_str().unwrap())],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("sbatch") && !err.contains("panicked"), "{err}");
    assert!(!rom.exists(), "a ROM was written");
    assert!(!task_dirs(&dir.join("rom.fit-tasks")).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn fit_help_explains_the_slurm_backend() {
    let help = ok(&["fit", "--help"]);
    for s in [
        "--backend",
        "slurm",
        "--cases-per-task",
        "--work",
        "--partition",
        "ROM equals the local fit",
    ] {
        assert!(
            help.contains(s),
            "`fit --help` says nothing of {s}:\n{help}"
        );
    }
    assert!(
        !help.contains("--task "),
        "the array task's flag is hidden:\n{help}"
    );
}
