//! `flexrom solve` end to end: JSON output of a cantilever under a FORCE card against the
//! elastica, VTK output, and the exit status on bad input.

mod statics_common;

use statics_common::*;
use std::process::Command;

fn write_deck(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("flexrom-statics-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn solve_json_matches_the_elastica_and_writes_vtk() {
    let n = 20;
    // k = P L^2 / EI = 2 with FORCE scale 1 and --scale 2
    let p = EI / (LENGTH * LENGTH);
    let deck = cantilever_deck(n, &format!("FORCE,10,{},,{p:.17e},0.,0.,1.\n", n + 1))
        .replace("  SPC = 1\n", "  SPC = 1\n  LOAD = 10\n");
    let path = write_deck("cantilever.bdf", &deck);
    let vtk = path.parent().unwrap().join("vtk");
    let out = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args([
            "solve",
            path.to_str().unwrap(),
            "--scale",
            "2",
            "--steps",
            "5",
            "--json",
            "--vtk",
            vtk.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
    assert_eq!(v["converged"], true);
    assert!(v["load_steps"].as_u64().unwrap() >= 5);
    assert!(v["iterations"].as_u64().unwrap() > 5);
    assert_eq!(
        v["history"].as_array().unwrap().len() as u64,
        v["load_steps"].as_u64().unwrap()
    );
    let tip = &v["grids"][(n + 1).to_string()];
    let pos: Vec<f64> = tip["position_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let tr: Vec<f64> = tip["translation_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let rot: Vec<f64> = tip["rotation_rad"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    // A1 at k = 2: u/L 0.160642, w/L 0.493457, theta 0.781750 (about -y); 20 elements: < 1e-3
    assert!(
        ((LENGTH - pos[0]) / LENGTH / 0.160642 - 1.0).abs() < 1e-3,
        "{pos:?}"
    );
    assert!((tr[2] / LENGTH / 0.493457 - 1.0).abs() < 1e-3, "{tr:?}");
    assert!((pos[0] - LENGTH - tr[0]).abs() < 1e-12);
    assert!(
        (-rot[1] / 0.781750 - 1.0).abs() < 1e-3 && rot[0].abs() < 1e-12,
        "{rot:?}"
    );
    let text = std::fs::read_to_string(vtk.join("solve.vtk")).expect("VTK written");
    assert!(text.starts_with("# vtk DataFile") && text.contains("VECTORS translation double"));

    // linear: w = P L^3 / 3 EI exactly
    let out = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(["solve", path.to_str().unwrap(), "--linear", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let w = v["grids"][(n + 1).to_string()]["translation_m"][2]
        .as_f64()
        .unwrap();
    assert!(
        (w / (p * LENGTH.powi(3) / (3.0 * EI)) - 1.0).abs() < 1e-9,
        "linear {w}"
    );

    // text summary
    let out = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(["solve", path.to_str().unwrap(), "--follower"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("follower") && text.contains(&format!("at grid {}", n + 1)),
        "{text}"
    );
}

#[test]
fn solve_fails_with_exit_1_on_bad_input() {
    let n = 4;
    let p = EI / (LENGTH * LENGTH);
    // no LOAD in the subcase
    let path = write_deck(
        "noload.bdf",
        &cantilever_deck(n, &format!("FORCE,10,{},,{p:.6e},0.,0.,1.\n", n + 1)),
    );
    let out = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(["solve", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no LOAD set"));
    // unconstrained: a mechanism
    let deck = cantilever_deck(n, &format!("FORCE,10,{},,{p:.6e},0.,0.,1.\n", n + 1))
        .replace("  SPC = 1\n", "  LOAD = 10\n")
        .replace("SPC1,1,123456,1\n", "");
    let path = write_deck("free.bdf", &deck);
    let out = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(["solve", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("{}", String::from_utf8_lossy(&out.stderr));
    // far beyond what the increments allow: DidNotConverge names where it stopped
    let deck = cantilever_deck(n, &format!("FORCE,10,{},,{p:.6e},0.,0.,1.\n", n + 1))
        .replace("  SPC = 1\n", "  SPC = 1\n  LOAD = 10\n");
    let path = write_deck("huge.bdf", &deck);
    let out = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args([
            "solve",
            path.to_str().unwrap(),
            "--scale",
            "1e6",
            "--steps",
            "1",
            "--follower",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    eprintln!("{err}");
    assert_eq!(out.status.code(), Some(1));
    assert!(err.contains("did not converge: load step"), "{err}");
}
