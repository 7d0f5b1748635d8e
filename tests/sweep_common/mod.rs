//! Shared by the sweep tests: a 5-mode ROM of the clamped Patil wing written once per test binary, a sweep file of
//! short time responses of that wing (a twentieth of a second, a 20-row wake: about 2 s a task in the test
//! profile), running the binary, comparing result folders, and the one-node Slurm cluster of `.ci/slurm`.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

#[path = "../rom_common/mod.rs"]
pub mod rom_common;

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh scratch folder for test `name`.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexrom-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The Patil wing's ROM file, fitted and written once per test binary (into cargo's folder for test files,
/// replaced by each binary: the fit is deterministic, so its bytes and the task hashes are the same).
pub fn rom_file() -> &'static Path {
    static ROM: OnceLock<PathBuf> = OnceLock::new();
    ROM.get_or_init(|| {
        let p = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sweep-patil.rom.json");
        flexrom::app::rom_file::write_rom(&p, &rom_common::patil_wing()).unwrap();
        p
    })
}

/// A sweep file in `dir` of the Patil wing's time response (`patil_flutter.toml`) at 25 and 30 m/s from two
/// initial modal rates: 4 tasks, `extra` appended (more tables).
pub fn patil_sweep(dir: &Path, extra: &str) -> PathBuf {
    let text = format!(
        r#"title = "Patil wing, short responses"
base = "{base}"
kind = "trim"
rom = "{rom}"
[[axis]]
key = "flight.speed_m_s"
values = [25.0, 30.0]
[[axis]]
key = "time.initial_qdot"
values = [[0.02, 0.02, 0.02, 0.0, 0.02], [0.04, 0.0, 0.0, 0.0, 0.0]]
[[axis]]
key = "time.duration_s"
values = [0.05]
[[axis]]
key = "time.wake_rows"
values = [20]
[collect]
peak = ["tip1_tip_z_m"]
potato = ["CL", "tip1_tip_z_m"]
{extra}"#,
        base = root()
            .join("bdf-examples/flight/patil_flutter.toml")
            .display(),
        rom = rom_file().display()
    );
    let p = dir.join("sweep.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Run the binary with `args` (and `env`).
pub fn flexrom_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flexrom"));
    c.args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().unwrap()
}

pub fn flexrom(args: &[&str]) -> Output {
    flexrom_env(args, &[])
}

/// [`flexrom`], which must succeed; returns its stdout.
pub fn ok(args: &[&str]) -> String {
    let o = flexrom(args);
    assert!(
        o.status.success(),
        "flexrom {args:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The task folders of a sweep's output folder, in index order.
pub fn task_dirs(out: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(out.join("tasks"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

/// A JSON document without its wall times (keys `seconds`, `wall_time_s`, ...: the computation's cost, which
/// differs from run to run), as the envelope reads it.
pub fn without_timings(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.retain(|k, _| !flexrom::app::sweep::envelope::is_timing(k));
            m.values_mut().for_each(without_timings);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(without_timings),
        _ => {}
    }
}

/// Assert that folders `a` and `b` hold the same files with the same bytes; JSON files compare as documents
/// without their wall times ([`without_timings`]). Returns the number of files compared.
pub fn assert_same_results(a: &Path, b: &Path) -> usize {
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let (na, nb) = (names(a), names(b));
    assert_eq!(
        na,
        nb,
        "{} and {} hold other files",
        a.display(),
        b.display()
    );
    for n in &na {
        let (x, y) = (
            std::fs::read(a.join(n)).unwrap(),
            std::fs::read(b.join(n)).unwrap(),
        );
        if n.ends_with(".json") {
            let mut x: serde_json::Value = serde_json::from_slice(&x).unwrap();
            let mut y: serde_json::Value = serde_json::from_slice(&y).unwrap();
            without_timings(&mut x);
            without_timings(&mut y);
            assert_eq!(
                x,
                y,
                "{n} differs between {} and {}",
                a.display(),
                b.display()
            );
        } else {
            assert!(
                x == y,
                "{n} differs between {} and {}",
                a.display(),
                b.display()
            );
        }
    }
    na.len()
}

/// A task marker (`done.json`, `failed.json`) as JSON.
pub fn marker(task: &Path, name: &str) -> Option<serde_json::Value> {
    serde_json::from_str(&std::fs::read_to_string(task.join(name)).ok()?).ok()
}

/// The cluster's `slurm.conf`, or `None` (with a notice) when it cannot be started.
pub fn cluster() -> Option<PathBuf> {
    let required = std::env::var("FLEXROM_REQUIRE_SLURM").is_ok_and(|v| v == "1");
    let t0 = std::time::Instant::now();
    let o = std::process::Command::new(root().join(".ci/slurm"))
        .arg("start")
        .output();
    let why = match &o {
        Ok(o) if o.status.success() => None,
        Ok(o) => Some(String::from_utf8_lossy(&o.stderr).trim().to_string()),
        Err(e) => Some(e.to_string()),
    };
    if let Some(why) = why {
        assert!(
            !required,
            "no Slurm cluster (FLEXROM_REQUIRE_SLURM=1): .ci/slurm start: {why}"
        );
        eprintln!(
            "NOTICE: skipped, no Slurm cluster: .ci/slurm start: {why}; set FLEXROM_REQUIRE_SLURM=1 to make this a failure"
        );
        return None;
    }
    eprintln!("cluster up in {:.1} s", t0.elapsed().as_secs_f64());
    let dir = std::env::var("FLEXROM_SLURM_DIR").unwrap_or_else(|_| "/tmp/flexrom-slurm".into());
    Some(PathBuf::from(dir).join("etc/slurm.conf"))
}
