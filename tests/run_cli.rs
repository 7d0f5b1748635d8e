//! `flexrom run` from a folder outside the repository: the bundled deck and cases are found through the source
//! tree, every result lands in the chosen output folder and nothing else is written. Kept short: 2 clamped
//! modes, a 2-mode ROM, the trim at 16 m/s without its sweep, no maneuvers (`--no-flight`); every step of the
//! pipeline up to the trim still runs on the bundled X-HALE inputs.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Every file under `dir`, relative to it.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn run_works_from_another_directory() {
    let cwd = std::env::temp_dir().join(format!("flexrom-run-elsewhere-{}", std::process::id()));
    std::fs::create_dir_all(&cwd).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .current_dir(&cwd)
        .args([
            "run",
            "--no-flight",
            "--no-sweep",
            "--modes",
            "2",
            "--rom-modes",
            "2",
            "--out",
            "results",
        ])
        .output()
        .expect("run flexrom");
    let (stdout, stderr) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert!(o.status.success(), "{stdout}\n{stderr}");
    let out = cwd.join("results");
    let files = files_under(&out);
    for f in [
        "modes.json",
        "modes_vtk/mode_001.vtk",
        "modes_vtk/mode_002.vtk",
        "mode_shapes.svg",
        "mode_shapes.png",
        "rom.json",
        "rom.tensors.msgpack",
        "validation/validation.json",
        "validation/validation.svg",
        "validation/validation.png",
        "aero_steady/steady.csv",
        "aero_steady/steady.png",
        "trim/trim.json",
        "trim/trim_lattice.vtk",
        "summary.md",
        "summary.json",
        "timings.json",
    ] {
        assert!(files.contains(&PathBuf::from(f)), "{f} missing: {files:?}");
    }
    assert!(
        !files.iter().any(|f| f.starts_with("trim/trim_sweep")),
        "--no-sweep: {files:?}"
    );
    // nothing written beside the output folder
    let top: Vec<_> = std::fs::read_dir(&cwd)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(top, vec![std::ffi::OsString::from("results")]);
    // the bundled deck was read, and the trim and validation reached the summary
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let deck = PathBuf::from(summary["deck"].as_str().unwrap());
    assert_eq!(
        deck,
        Path::new(env!("CARGO_MANIFEST_DIR")).join("bdf-examples/xhale.bdf")
    );
    assert_eq!(summary["rom_modes"], 2);
    assert!(summary["trim"]["alpha_deg"].as_f64().is_some(), "{summary}");
    assert!(summary["validation_cases"].as_u64().unwrap() > 0);
    // wall times only in timings.json
    let trim = std::fs::read_to_string(out.join("trim/trim.json")).unwrap();
    assert!(!trim.contains("wall_time"), "{trim}");
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.contains("(mode_shapes.png)"), "{md}");
    std::fs::remove_dir_all(&cwd).ok();
}

/// A copy of the bundled case `name` (bdf-examples/flight/) in `dir`, its lattice path made absolute and its
/// flight shortened to `duration_s`.
fn short_case(dir: &Path, name: &str, duration_s: f64) -> PathBuf {
    let flight = Path::new(env!("CARGO_MANIFEST_DIR")).join("bdf-examples/flight");
    let text = std::fs::read_to_string(flight.join(name)).unwrap();
    let aero = flight.join("../aero/xhale_flight.toml");
    let text = text
        .replace(
            "aero = \"../aero/xhale_flight.toml\"",
            &format!("aero = {:?}", aero.display().to_string()),
        )
        .replace("duration_s = 10.0", &format!("duration_s = {duration_s}"));
    assert!(text.contains("duration_s = 0.") && text.contains(&aero.display().to_string()));
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The maneuvers of `flexrom run` fly two at a time: each one's history is byte for byte the one `flexrom fly`
/// gives for the same case and ROM alone (a short flight of two gust cases on a 2-mode ROM). A flight again into
/// the same folder with other snapshot steps leaves only its own VTK snapshots there.
#[test]
fn maneuvers_flown_side_by_side_match_single_flights() {
    let cwd = std::env::temp_dir().join(format!("flexrom-run-lanes-{}", std::process::id()));
    std::fs::create_dir_all(&cwd).unwrap();
    let cases = [
        short_case(&cwd, "xhale_darpa_2.toml", 0.1),
        short_case(&cwd, "xhale_tails_asymmetric.toml", 0.1),
    ];
    let mut args: Vec<String> = [
        "run",
        "--no-sweep",
        "--modes",
        "2",
        "--rom-modes",
        "2",
        "--out",
        "results",
        "--maneuvers",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    args.extend(cases.iter().map(|c| c.display().to_string()));
    let o = Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .current_dir(&cwd)
        .args(&args)
        .output()
        .expect("run flexrom");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    assert!(
        o.status.success(),
        "{}\n{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    assert!(
        text(&o.stdout).contains("2 maneuvers, 2 at a time"),
        "{}",
        text(&o.stdout)
    );
    // `flexrom fly CASE --rom results/rom.json --out OUT`, which must succeed
    let fly = |case: &Path, out: &Path| {
        let f = Command::new(env!("CARGO_BIN_EXE_flexrom"))
            .current_dir(&cwd)
            .args([
                "fly",
                &case.display().to_string(),
                "--rom",
                "results/rom.json",
                "--out",
            ])
            .arg(out)
            .output()
            .expect("fly");
        assert!(f.status.success(), "{}", text(&f.stderr));
    };
    for case in &cases {
        let name = case.file_stem().unwrap().to_string_lossy().into_owned();
        let alone = cwd.join(format!("alone_{name}"));
        fly(case, &alone);
        let lanes = std::fs::read(cwd.join("results").join(&name).join("history.csv")).unwrap();
        let single = std::fs::read(alone.join("history.csv")).unwrap();
        assert!(lanes.len() > 1000, "{name}: short history");
        assert!(
            lanes == single,
            "{name}: history differs from the single flight"
        );
    }
    // flown again into the same folder with other snapshot steps: only the new snapshots stay, the ones the
    // collection lists (every 3 steps, then every 4 of the 8, then none and no collection)
    let alone = cwd.join("alone_xhale_darpa_2");
    for (every, expected) in [(3, vec![0, 3, 6]), (4, vec![0, 4, 8]), (0, vec![])] {
        let case = std::fs::read_to_string(&cases[0]).unwrap();
        let again = cwd.join(format!("vtk_every_{every}.toml"));
        let edited = case.replace("vtk_every = 40", &format!("vtk_every = {every}"));
        assert_ne!(edited, case, "the case sets vtk_every");
        std::fs::write(&again, edited).unwrap();
        fly(&again, &alone);
        let mut snapshots: Vec<String> = std::fs::read_dir(&alone)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("lattice_") && n.ends_with(".vtk"))
            .collect();
        snapshots.sort();
        let names: Vec<String> = expected
            .iter()
            .map(|s| format!("lattice_{s:05}.vtk"))
            .collect();
        assert_eq!(snapshots, names, "every {every} steps");
        if names.is_empty() {
            assert!(
                !alone.join("lattice.pvd").exists(),
                "no collection without snapshots"
            );
        } else {
            let pvd = std::fs::read_to_string(alone.join("lattice.pvd")).unwrap();
            assert_eq!(pvd.matches("<DataSet").count(), names.len());
            assert!(names.iter().all(|n| pvd.contains(n.as_str())), "{pvd}");
        }
    }
    std::fs::remove_dir_all(&cwd).ok();
}
