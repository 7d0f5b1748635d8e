//! `flexrom sweep --backend slurm` on a real one-node Slurm cluster on this machine (`.ci/slurm start`: installs
//! slurm-wlm and munge when missing and it can, starts munged, slurmctld and slurmd). Without a cluster the test
//! prints `NOTICE: skipped, ...` and passes, unless `FLEXROM_REQUIRE_SLURM=1`, which makes it a failure.
//!
//! The 4 short Patil-wing tasks of `sweep_local.rs` through Slurm equal the local backend's byte for byte (JSON
//! without wall times), and so do their envelopes (`envelope.json` and `envelope.csv` byte for byte). Two tasks
//! faulted side by side while they run, one cancelled with `scancel` and one whose process is killed with
//! SIGKILL, leave no result and `status` names both stale; the next submission runs only those two, and the
//! envelope after it equals the uninterrupted one byte for byte; a further submission submits nothing.

mod sweep_common;
use std::path::PathBuf;
use sweep_common::*;

#[test]
fn slurm_equals_local_and_resubmits_only_a_cancelled_and_a_killed_task() {
    let Some(conf) = cluster() else { return };
    let env = [("SLURM_CONF", conf.to_str().unwrap())];
    let run = |args: &[&str]| {
        let o = flexrom_env(args, &env);
        (
            o.status.success(),
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let dir = scratch("slurm");
    let sweep = patil_sweep(&dir, "[slurm]\ntime = \"00:10:00\"\n");
    let s = sweep.to_str().unwrap();
    let (local, remote) = (dir.join("local"), dir.join("slurm"));
    let t0 = std::time::Instant::now();
    ok(&["sweep", s, "--out", local.to_str().unwrap()]);
    let t_local = t0.elapsed().as_secs_f64();
    let t0 = std::time::Instant::now();
    let (good, out, err) = run(&[
        "sweep",
        s,
        "--backend",
        "slurm",
        "--out",
        remote.to_str().unwrap(),
        "--poll",
        "0.2",
    ]);
    let t_slurm = t0.elapsed().as_secs_f64();
    assert!(good, "{out}\n{err}");
    assert!(
        err.contains("submitted job") && err.contains("4 of 4 tasks"),
        "{err}"
    );
    eprintln!("4 tasks: local {t_local:.1} s, through Slurm {t_slurm:.1} s");
    let (lt, rt) = (task_dirs(&local), task_dirs(&remote));
    assert_eq!(lt.len(), 4);
    for (a, b) in lt.iter().zip(&rt) {
        assert_eq!(a.file_name(), b.file_name(), "other task hashes");
        assert_same_results(&a.join("results"), &b.join("results"));
        let m = marker(b, "done.json").unwrap();
        assert!(m["slurm_job"].is_string(), "{m}");
    }
    assert!(remote.join("sweep.sbatch").is_file());
    let (ls, rs) = (local.to_str().unwrap(), remote.to_str().unwrap());
    let envelope = |out: &str| {
        ok(&["sweep", "collect", s, "--out", out]);
        let d = PathBuf::from(out);
        (
            std::fs::read(d.join("envelope.json")).unwrap(),
            std::fs::read(d.join("envelope.csv")).unwrap(),
        )
    };
    let uninterrupted = envelope(ls);
    assert!(
        envelope(rs) == uninterrupted,
        "the envelopes of the local and the Slurm backend differ"
    );
    // two tasks faulted while they run, side by side: one cancelled with `scancel`, one whose process is
    // killed with SIGKILL (what the kernel's out-of-memory killer or a node's failure does)
    let (cancelled, killed) = (&rt[2], &rt[3]);
    std::fs::remove_dir_all(cancelled).unwrap();
    std::fs::remove_dir_all(killed).unwrap();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args([
            "sweep",
            s,
            "--backend",
            "slurm",
            "--out",
            rs,
            "--poll",
            "0.2",
        ])
        .env("SLURM_CONF", &conf)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let wait = std::time::Instant::now();
    let (job, pid) = loop {
        if let (Some(a), Some(b)) = (
            marker(cancelled, "running.json"),
            marker(killed, "running.json"),
        ) {
            break (
                a["slurm_job"].as_str().unwrap().to_string(),
                b["pid"].as_u64().unwrap().to_string(),
            );
        }
        assert!(
            wait.elapsed().as_secs() < 60,
            "the two tasks never ran side by side"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    std::thread::sleep(std::time::Duration::from_millis(300));
    for t in [cancelled, killed] {
        assert!(
            marker(t, "done.json").is_none(),
            "{} ended before it could be faulted",
            t.display()
        );
    }
    let o = std::process::Command::new("scancel")
        .arg(&job)
        .env("SLURM_CONF", &conf)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "scancel {job}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let o = std::process::Command::new("kill")
        .args(["-9", &pid])
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "kill -9 {pid}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let status = child.wait().unwrap();
    assert!(
        !status.success(),
        "a sweep with a cancelled and a killed task must end with an error"
    );
    // the batch step may take a moment to die after the controller forgets it
    let wait = std::time::Instant::now();
    let stale = loop {
        let (_, st, _) = run(&["sweep", "status", s, "--out", rs]);
        if st.contains("2 done, 0 running, 2 stale") || wait.elapsed().as_secs() > 20 {
            break st;
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
    };
    assert!(stale.contains("2 done, 0 running, 2 stale"), "{stale}");
    for k in ["2", "3"] {
        let line = stale
            .lines()
            .find(|l| l.split_whitespace().next() == Some(k))
            .unwrap_or_else(|| panic!("status names no task {k}:\n{stale}"));
        assert!(line.contains("stale"), "{stale}");
    }
    for t in [cancelled, killed] {
        assert!(
            !t.join("results").exists() && !t.join("done.json").exists(),
            "a faulted task left results in {}",
            t.display()
        );
    }
    // resubmission runs only those two
    let finished = |t: &PathBuf| marker(t, "done.json").map(|m| m["finished_unix_s"].clone());
    let before: Vec<_> = rt.iter().map(finished).collect();
    let (good, out, err) = run(&[
        "sweep",
        s,
        "--backend",
        "slurm",
        "--out",
        rs,
        "--poll",
        "0.2",
    ]);
    assert!(good, "{out}\n{err}");
    assert!(err.contains("2 of 4 tasks (2,3)"), "{err}");
    let after: Vec<_> = rt.iter().map(finished).collect();
    assert_eq!(before[..2], after[..2], "a done task was recomputed");
    for k in [2, 3] {
        assert_same_results(&lt[k].join("results"), &rt[k].join("results"));
        let leftovers: Vec<_> = std::fs::read_dir(&rt[k])
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.') || n == "running.json")
            .collect();
        assert!(leftovers.is_empty(), "task {k}: {leftovers:?}");
    }
    assert!(
        envelope(rs) == uninterrupted,
        "the envelope after the recovery differs from the uninterrupted one"
    );
    // nothing left to submit
    let (good, out, err) = run(&[
        "sweep",
        s,
        "--backend",
        "slurm",
        "--out",
        remote.to_str().unwrap(),
    ]);
    assert!(good, "{out}\n{err}");
    assert!(
        out.contains("nothing to submit") && !err.contains("submitted"),
        "{out}\n{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
