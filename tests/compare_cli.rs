//! `flexrom compare A B`: two flight histories side by side, as a user runs it: the table on stdout, `--json`,
//! the files of `--out`, and bad input named with a non-zero exit.

use std::path::{Path, PathBuf};
use std::process::Command;

fn flexrom(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(args)
        .output()
        .unwrap()
}

/// A history of a tip z = amplitude sin(t) and a pitch theta = t at `n` times over 0..2 s.
fn history(dir: &Path, name: &str, amplitude: f64, n: usize) -> PathBuf {
    let d = dir.join(name);
    std::fs::create_dir_all(&d).unwrap();
    let mut s = String::from("t_s,theta_deg,right_tip_z_m,CL,q1\n");
    for k in 0..n {
        let t = 2.0 * k as f64 / (n - 1) as f64;
        s += &format!("{t},{t},{},0.5,{t}\n", amplitude * t.sin());
    }
    std::fs::write(d.join("history.csv"), s).unwrap();
    d
}

#[test]
fn compare_two_flights_from_their_folders() {
    let dir = std::env::temp_dir().join(format!("flexrom_compare_cli_{}", std::process::id()));
    let a = history(&dir, "rom", 1.1, 201);
    let b = history(&dir, "full", 1.0, 101);
    let out = dir.join("cmp");
    let o = flexrom(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    println!("{stdout}{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success());
    assert!(
        stdout.contains("rom (") && stdout.contains("against full"),
        "{stdout}"
    );
    assert!(stdout.contains("| right_tip_z_m |"), "{stdout}");
    for f in ["compare.json", "compare.md", "compare.svg", "compare.png"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let o = flexrom(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["same_times"], false);
    let tip = v["columns"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["column"] == "right_tip_z_m")
        .unwrap();
    // 0.1 sin t, largest at t = pi/2, where the reference, linear between its 0.02-s samples, lies below sin t
    // by at most h^2 / 8 = 5e-5; the pitch equal (linear in t, interpolated exactly); the modal column not
    // compared
    let d = tip["max_difference"].as_f64().unwrap();
    assert!((d - 0.1).abs() < 6e-5, "{d}");
    assert!((tip["at_t_s"].as_f64().unwrap() - std::f64::consts::FRAC_PI_2).abs() < 0.011);
    let theta = v["columns"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["column"] == "theta_deg")
        .unwrap();
    assert!(theta["max_difference"].as_f64().unwrap() < 1e-12);
    assert!(
        v["columns"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c["column"] != "q1")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_missing_history_is_named() {
    let dir = std::env::temp_dir().join(format!("flexrom_compare_bad_{}", std::process::id()));
    let a = history(&dir, "rom", 1.0, 11);
    let missing = dir.join("nowhere");
    let o = flexrom(&["compare", a.to_str().unwrap(), missing.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("nowhere") && stderr.contains("no such file or folder"),
        "{stderr}"
    );
    assert_eq!(stderr.matches("nowhere").count(), 1, "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}
