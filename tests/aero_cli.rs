//! `flexrom aero` end to end: every case in bdf-examples/aero parses; the quick ones run and write their
//! outputs; a bad key or value exits with status 1 and names the key (never a panic).

use std::path::{Path, PathBuf};
use std::process::Command;

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("bdf-examples/aero")
}

fn flexrom(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(args)
        .output()
        .expect("run flexrom")
}

#[test]
fn every_case_file_parses() {
    let mut n = 0;
    for e in std::fs::read_dir(examples()).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            flexrom::app::aero_case::AeroCase::from_file(&p)
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            n += 1;
        }
    }
    assert!(n >= 8, "only {n} cases");
}

fn run_case(name: &str, out: &Path) -> String {
    let case = examples().join(name);
    let o = flexrom(&[
        "aero",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        o.status.success(),
        "{name}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn quick_cases_run_and_write_outputs() {
    let tmp = std::env::temp_dir().join(format!("flexrom-aero-cli-{}", std::process::id()));
    let stdout = run_case("steady_rect_ar4.toml", &tmp.join("ar4"));
    assert!(stdout.contains("CL") && stdout.contains("e"), "{stdout}");
    let csv = std::fs::read_to_string(tmp.join("ar4/steady.csv")).unwrap();
    assert!(csv.starts_with("alpha_deg,CL,CD_induced,CD_viscous,CM,span_efficiency,Fx_N"));
    assert_eq!(csv.lines().count(), 5);
    assert!(tmp.join("ar4/steady.svg").exists() && tmp.join("ar4/lattice_00000.vtk").exists());
    run_case("wagner_2d.toml", &tmp.join("wagner"));
    let csv = std::fs::read_to_string(tmp.join("wagner/history.csv")).unwrap();
    assert!(csv.starts_with("t_s,CL,CD_induced,CD_viscous,CM,Fx_N,Fy_N,Fz_N,Mx_Nm,My_Nm,Mz_Nm"));
    assert_eq!(csv.lines().count(), 161);
    let vtk = std::fs::read_to_string(tmp.join("wagner/lattice_00160.vtk")).unwrap();
    assert!(vtk.starts_with("# vtk DataFile Version 3.0") && vtk.contains("POLYGONS 176 880"));
    run_case("kussner_2d.toml", &tmp.join("kussner"));
    run_case("hinge_tail_history.toml", &tmp.join("hinge"));
    std::fs::remove_dir_all(&tmp).ok();
}

#[test]
fn bad_input_exits_1_and_names_the_key() {
    let tmp = std::env::temp_dir().join(format!("flexrom-aero-bad-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let good = std::fs::read_to_string(examples().join("steady_rect_ar4.toml")).unwrap();
    for (from, to, key) in [
        (
            "panels_chord = 16",
            "panels_chord = 16\nchord_panels = 3",
            "chord_panels",
        ),
        (
            "panels_chord = 16",
            "panels_chord = 0",
            "surface.wing.panels_chord",
        ),
        (
            "density_kg_m3 = 1.225",
            "density_kg_m3 = \"dense\"",
            "density_kg_m3",
        ),
        (
            "spacing_span = \"cosine\"",
            "spacing_span = \"sine\"",
            "spacing_span",
        ),
        ("mode = \"steady\"", "mode = \"unsteady\"", "run.dt_s"),
        // degenerate geometry and absurd sizes: named, not NaN loads or an out-of-memory abort
        (
            "trailing_edge_m = [[1.0, -2.0, 0.0], [1.0, 2.0, 0.0]]",
            "trailing_edge_m = [[1.0, -2.0, 0.0], [0.0, 2.0, 0.0]]",
            "surface.wing.trailing_edge_m`: point 1 coincides",
        ),
        (
            "leading_edge_m = [[0.0, -2.0, 0.0], [0.0, 2.0, 0.0]]\ntrailing_edge_m = [[1.0, -2.0, 0.0], [1.0, 2.0, 0.0]]",
            "leading_edge_m = [[0.0, 2.0, 0.0], [0.0, 2.0, 0.0]]\ntrailing_edge_m = [[1.0, 2.0, 0.0], [1.0, 2.0, 0.0]]",
            "zero span",
        ),
        (
            "panels_span = 96",
            "panels_span = 1000000",
            "surface.wing.panels_span",
        ),
    ] {
        let p = tmp.join("bad.toml");
        assert!(good.contains(from), "fixture lacks `{from}`");
        std::fs::write(&p, good.replace(from, to)).unwrap();
        let o = flexrom(&["aero", p.to_str().unwrap(), "--out", tmp.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{key}: {err}");
        assert!(err.contains(key), "message should name `{key}`: {err}");
    }
    let o = flexrom(&["aero", tmp.join("missing.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    std::fs::remove_dir_all(&tmp).ok();
}
