//! `flexrom modes` as a user runs it: JSON document, output files, VTK files per mode, the
//! EIGRL mode count, subcase constraint selection, and the exit status of bad input (1 with a
//! message, never a panic).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tmp_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("modes_cli_{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, file: &str, text: &str) -> PathBuf {
    let p = dir.join(file);
    std::fs::write(&p, text).unwrap();
    p
}

fn flexrom(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const NEL: usize = 12;
const L: f64 = 1.2;
const E: f64 = 7.0e10;
const RHO: f64 = 2700.0;
const AREA: f64 = 2.0e-4;
const I1: f64 = 2.0e-9;
const I2: f64 = 5.0e-9;
/// CONM2 on the grid carried by the tip through an RBE2.
const TIP_MASS: f64 = 0.05;
/// Arm from the tip grid to the carried grid.
const ARM: [f64; 3] = [0.1, 0.05, -0.02];

/// Cantilever along basic x, SPC set 1 at grid 1 and a second set 2 that clamps grid 1 only
/// in translation, a grid 100 carried by the tip grid through an RBE2 with a CONM2 on it,
/// EIGRLs 5, 10 and 20 with ND = 9, 7, 3, and a case control whose subcase 1 selects SPC 1 and
/// METHOD 10, subcase 2 SPC 1 and METHOD 20.
fn deck() -> String {
    let mut t = String::from(
        "SOL 103\nCEND\nSUBCASE 1\n  SPC = 1\n  METHOD = 10\nSUBCASE 2\n  SPC = 1\n  METHOD = 20\nBEGIN BULK\n",
    );
    for i in 0..=NEL {
        t.push_str(&format!(
            "GRID,{},,{:.12e},0.,0.\n",
            i + 1,
            L * i as f64 / NEL as f64
        ));
    }
    for i in 0..NEL {
        t.push_str(&format!("CBAR,{},1,{},{},0.,1.,0.\n", i + 1, i + 1, i + 2));
    }
    t.push_str(&format!(
        "PBAR,1,1,{AREA:.6e},{I1:.6e},{I2:.6e},{:.6e}\nMAT1,1,{E:.6e},,0.3,{RHO:.6e}\n",
        I1 + I2
    ));
    let tip = NEL + 1;
    let x = L + ARM[0];
    t.push_str(&format!(
        "GRID,100,,{x:.12e},{:.12e},{:.12e}\nRBE2,200,{tip},123456,100\nCONM2,300,100,,{TIP_MASS:.6e}\n",
        ARM[1], ARM[2]
    ));
    t.push_str("SPC1,1,123456,1\nSPC1,2,123,1\nEIGRL,5,,,9\nEIGRL,10,,,7\nEIGRL,20,,,3\nENDDATA\n");
    t
}

fn json_of(o: &Output) -> Value {
    assert!(o.status.success(), "flexrom failed: {}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("stdout is one JSON document")
}

fn frequencies(v: &Value) -> Vec<f64> {
    v["frequencies_hz"]
        .as_array()
        .expect("frequencies_hz")
        .iter()
        .map(|f| f.as_f64().unwrap())
        .collect()
}

#[test]
fn json_document_shapes_and_eigrl_count() {
    let dir = tmp_dir("json");
    let bdf = write(&dir, "beam.bdf", &deck());
    let out = dir.join("modes.json");
    let o = flexrom(&[
        "modes",
        bdf.to_str().unwrap(),
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let v = json_of(&o);
    // No --count: EIGRL ND = 7.
    let f = frequencies(&v);
    assert_eq!(f.len(), 7, "EIGRL ND = 7 sets the count");
    assert_eq!(v["spc_set"], 1, "the subcase selects SPC 1");
    assert!(f.windows(2).all(|w| w[0] <= w[1]) && f[0] > 0.0);
    // The --out file holds the same document.
    let file: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(frequencies(&file), f);
    let modes = v["modes"].as_array().expect("modes");
    assert_eq!(modes.len(), 7);
    let n_grids = NEL + 2;
    let mut eff_z = 0.0;
    for (j, m) in modes.iter().enumerate() {
        assert_eq!(m["mode"], j + 1);
        assert_eq!(m["frequency_hz"].as_f64().unwrap(), f[j]);
        // Mass-normalized shapes: generalized mass 1 to the eigensolver's accuracy.
        let gm = m["generalized_mass"].as_f64().unwrap();
        assert!(
            (gm - 1.0).abs() < 1e-8,
            "mode {}: generalized mass {gm}",
            j + 1
        );
        eff_z += m["effective_mass"][2].as_f64().unwrap();
        let shape = m["shape"].as_object().expect("shape per grid");
        assert_eq!(shape.len(), n_grids, "every grid, carried ones included");
        let comp = |g: &str| -> Vec<f64> {
            let c = shape[g].as_array().unwrap();
            assert_eq!(c.len(), 6, "T1 T2 T3 R1 R2 R3");
            c.iter().map(|x| x.as_f64().unwrap()).collect()
        };
        // Clamped root.
        assert!(comp("1").iter().all(|x| *x == 0.0));
        // The carried grid moves rigidly with the tip: u = u_tip + theta_tip x arm.
        let tip = comp(&(NEL + 1).to_string());
        let dep = comp("100");
        let th = [tip[3], tip[4], tip[5]];
        let cross = [
            th[1] * ARM[2] - th[2] * ARM[1],
            th[2] * ARM[0] - th[0] * ARM[2],
            th[0] * ARM[1] - th[1] * ARM[0],
        ];
        let scale = tip.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for k in 0..3 {
            assert!(
                (dep[k] - tip[k] - cross[k]).abs() < 1e-12 * scale,
                "mode {} T{}",
                j + 1,
                k + 1
            );
            assert!((dep[k + 3] - tip[k + 3]).abs() < 1e-12 * scale);
        }
    }
    // Rigid-body mass over the free DOFs: the total minus the clamped root grid's rows of the
    // consistent mass of element 1 (156/420 on the diagonal, twice 54/420 coupling to grid 2).
    let total_z = v["rigid_body_mass"][2].as_f64().unwrap();
    let m_el = RHO * AREA * L / NEL as f64;
    let mass = RHO * AREA * L + TIP_MASS - m_el * (156.0 + 2.0 * 54.0) / 420.0;
    // Effective masses: their sum over the first modes is at most that mass, and the first
    // bending modes carry most of it.
    assert!(
        (total_z - mass).abs() < 1e-9 * mass,
        "rigid-body mass {total_z} vs {mass}"
    );
    assert!(eff_z <= total_z * (1.0 + 1e-9) && eff_z > 0.6 * total_z);
}

/// The EIGRL of the selected subcase's METHOD gives the count (not the first EIGRL of the deck).
#[test]
fn eigrl_of_the_subcase_method() {
    let dir = tmp_dir("method");
    let bdf = write(&dir, "beam.bdf", &deck());
    let bdf = bdf.to_str().unwrap();
    for (args, n) in [
        (vec!["modes", bdf, "--json"], 7),
        (vec!["modes", bdf, "--subcase", "2", "--json"], 3),
        (vec!["modes", bdf, "--subcase", "2", "-n", "5", "--json"], 5),
    ] {
        let v = json_of(&flexrom(&args));
        assert_eq!(frequencies(&v).len(), n, "{args:?}");
    }
}

#[test]
fn count_spc_and_vtk_files() {
    let dir = tmp_dir("vtk");
    let bdf = write(&dir, "beam.bdf", &deck());
    let vtk = dir.join("vtk");
    let o = flexrom(&[
        "modes",
        bdf.to_str().unwrap(),
        "-n",
        "4",
        "--spc",
        "2",
        "--json",
        "--vtk",
        vtk.to_str().unwrap(),
    ]);
    let v = json_of(&o);
    let f = frequencies(&v);
    assert_eq!(f.len(), 4);
    assert_eq!(v["spc_set"], 2);
    // SPC 2 pins grid 1 in translation only: the beam can turn rigidly about the root point
    // in three ways, which come out as zero-frequency modes (a negative shift is needed).
    let rigid = f.iter().filter(|x| **x < 1e-3 * f[3]).count();
    assert_eq!(rigid, 3, "three rotations about the pinned root: {f:?}");
    let mut files: Vec<String> = std::fs::read_dir(&vtk)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(
        files,
        [
            "mode_001.vtk",
            "mode_002.vtk",
            "mode_003.vtk",
            "mode_004.vtk"
        ]
    );
    let text = std::fs::read_to_string(vtk.join("mode_004.vtk")).unwrap();
    assert!(text.starts_with("# vtk DataFile"), "legacy VTK header");
    assert!(
        text.contains(&format!("POINTS {}", NEL + 2)),
        "one point per grid"
    );
    assert!(text.contains("translation") && text.contains("rotation"));
}

#[test]
fn text_table() {
    let dir = tmp_dir("table");
    let bdf = write(&dir, "beam.bdf", &deck());
    let o = flexrom(&["modes", bdf.to_str().unwrap(), "-n", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("frequency Hz"), "{s}");
    assert_eq!(
        s.lines()
            .filter(|l| l.trim_start().starts_with(char::is_numeric))
            .count(),
        4
    );
}

/// Bad input exits with status 1 and a message naming the problem, never with a panic (101).
#[test]
fn bad_input_exits_1_with_message() {
    let dir = tmp_dir("bad");
    let bdf = write(&dir, "beam.bdf", &deck());
    let bdf = bdf.to_str().unwrap();
    // A grid that no element or mass touches: K and M are both zero on its DOFs.
    let orphan = write(
        &dir,
        "orphan.bdf",
        &deck().replace("ENDDATA\n", "GRID,999,,5.,5.,5.\nENDDATA\n"),
    );
    // A massless beam hanging free: a mechanism without mass (K singular, M zero on it).
    let massless = write(
        &dir,
        "massless.bdf",
        &deck().replace(
            "ENDDATA\n",
            "GRID,900,,0.,1.,0.\nGRID,901,,0.,2.,0.\nCBAR,900,9,900,901,1.,0.,0.\nPBAR,9,9,1.e-4,1.e-9,1.e-9,2.e-9\nMAT1,9,7.e10,,0.3,0.\nENDDATA\n",
        ),
    );
    let missing = dir.join("missing.bdf");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["modes", bdf, "--spc", "77"], "no SPC/SPC1 set 77"),
        (vec!["modes", bdf, "--subcase", "9"], "no such subcase"),
        (
            vec!["modes", orphan.to_str().unwrap()],
            "not positive definite",
        ),
        (
            vec!["modes", massless.to_str().unwrap()],
            "not positive definite",
        ),
        (vec!["modes", bdf, "-n", "0"], "at least one mode"),
        (vec!["modes", missing.to_str().unwrap()], "missing.bdf"),
    ];
    for (args, needle) in cases {
        let o = flexrom(&args);
        let e = stderr(&o);
        assert_eq!(
            o.status.code(),
            Some(1),
            "{args:?}: status {:?}, stderr {e}",
            o.status
        );
        assert!(e.contains("error:") && e.contains(needle), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{args:?}: {e}");
    }
}
