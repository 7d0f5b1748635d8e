//! Benchmark of the nonlinear static solver: a straight cantilever under a tip dead load
//! k = P L^2 / EI = 5 with 100, 1,000 and 10,000 elements in 20 load steps; OpenSees'
//! corotational elastic beam (OpenSeesPy, same mesh, loads and steps; LoadControl + Newton) is
//! timed in the same run when python3 can import openseespy. Writes
//! outputs/benchmarks/statics.md.
//!
//! Run: `cargo bench --bench statics` (optionally `-- 100 1000` for a subset of meshes,
//! `-- --flexrom-only` without OpenSees).

use flexrom::fe::structure::{Structure, StructureOptions};
use flexrom::math::Vec3;
use flexrom::model::loads::{LoadCase, NodalLoad};
use flexrom::model::{GridId, Model};
use flexrom::statics::{SolverOptions, solve};
use std::fmt::Write as _;
use std::time::Instant;

const LENGTH: f64 = 10.0;
const E: f64 = 7.0e10;
const G: f64 = 2.7e10;
/// Square solid section 0.1 m x 0.1 m... scaled to slenderness L / r = 1000 (r = 1 cm).
const A: f64 = 1.0e-2;
const I: f64 = 1.0e-6;
const J: f64 = 2.0e-6;
const K: f64 = 5.0;
const STEPS: usize = 20;

fn deck(n: usize) -> String {
    let mut d = String::with_capacity(80 * n + 400);
    d += "BEGIN BULK\n";
    for k in 0..=n {
        let _ = writeln!(
            d,
            "GRID,{},,{:.17e},0.,0.",
            k + 1,
            LENGTH * k as f64 / n as f64
        );
    }
    for k in 0..n {
        let _ = writeln!(d, "CBAR,{},1,{},{},0.,1.,0.", k + 1, k + 1, k + 2);
    }
    let _ = writeln!(d, "PBAR,1,1,{A:.6e},{I:.6e},{I:.6e},{J:.6e}");
    let _ = writeln!(d, "MAT1,1,{E:.6e},{G:.6e},,0.");
    d += "SPC1,1,123456,1\nENDDATA\n";
    d
}

struct Row {
    n: usize,
    seconds: f64,
    increments: usize,
    iterations: usize,
    tip: [f64; 3],
    outcome: String,
}

fn run_flexrom(n: usize) -> Row {
    let text = deck(n);
    let deck = flexrom::bdf::parse_str(&text, "bench.bdf").expect("deck");
    let model = Model::from_deck(&deck).expect("model");
    let s = Structure::new(
        &model,
        StructureOptions {
            spc_set: Some(1),
            ..Default::default()
        },
    )
    .expect("structure");
    let tip = model.node(GridId(n as u32 + 1)).expect("tip");
    let p = K * E * I / (LENGTH * LENGTH);
    let lc = LoadCase {
        nodal: vec![NodalLoad {
            node: tip,
            force: Vec3::new(0.0, 0.0, p),
            moment: Vec3::zeros(),
        }],
        gravity: Vec3::zeros(),
    };
    let options = SolverOptions {
        steps: STEPS,
        ..Default::default()
    };
    let t = Instant::now();
    let result = solve(&s, &lc, &options);
    let seconds = t.elapsed().as_secs_f64();
    match result {
        Ok(sol) => {
            let u = sol.translations[tip.0];
            Row {
                n,
                seconds,
                increments: sol.steps.len(),
                iterations: sol.steps.iter().map(|s| s.iterations).sum(),
                tip: [
                    -u.x / LENGTH,
                    u.z / LENGTH,
                    flexrom::math::rotation::rotvec_from_quat(&sol.rotations[tip.0]).norm(),
                ],
                outcome: "converged".into(),
            }
        }
        Err(e) => Row {
            n,
            seconds,
            increments: 0,
            iterations: 0,
            tip: [f64::NAN; 3],
            outcome: e.to_string(),
        },
    }
}

const OPENSEES: &str = r#"
import sys, time, math
import openseespy.opensees as ops
n = int(sys.argv[1]); L, E, G, A, I, J, k, steps = [float(x) for x in sys.argv[2:10]]
steps = int(steps)
ops.wipe(); ops.model('basic', '-ndm', 3, '-ndf', 6)
for i in range(n + 1):
    ops.node(i + 1, L * i / n, 0.0, 0.0)
ops.fix(1, 1, 1, 1, 1, 1, 1)
ops.geomTransf('Corotational', 1, 0.0, 1.0, 0.0)
for i in range(n):
    ops.element('elasticBeamColumn', i + 1, i + 1, i + 2, A, E, G, J, I, I, 1)
P = k * E * I / L**2
ops.timeSeries('Linear', 1); ops.pattern('Plain', 1, 1); ops.load(n + 1, 0.0, 0.0, P, 0.0, 0.0, 0.0)
ops.constraints('Plain'); ops.numberer('RCM'); ops.system('BandGeneral')
ops.test('NormDispIncr', 1e-9 * L, 25); ops.algorithm('Newton')
ops.integrator('LoadControl', 1.0 / steps); ops.analysis('Static')
t = time.perf_counter(); its = 0; ok = 0; done = 0
for s in range(steps):
    ok = ops.analyze(1)
    its += ops.testIter()
    if ok != 0:
        break
    done += 1
dt = time.perf_counter() - t
u = ops.nodeDisp(n + 1)
print(f"{dt} {done} {its} {ok} {-u[0]/L} {u[2]/L} {abs(u[4])}")
"#;

/// Folder of the shared libraries that the openseespy Linux wheel bundles (its BLAS/LAPACK are
/// not found without it on a machine without system BLAS), if the package is installed.
fn opensees_lib_dir() -> Option<String> {
    let out = std::process::Command::new("python3")
        .args(["-c", "import importlib.util as u; print(u.find_spec('openseespylinux').submodule_search_locations[0])"])
        .output()
        .ok()?;
    let dir = String::from_utf8_lossy(&out.stdout).trim().to_string();
    if !out.status.success() || dir.is_empty() {
        return None;
    }
    let lib = format!("{dir}/lib");
    Some(match std::env::var("LD_LIBRARY_PATH") {
        Ok(old) if !old.is_empty() => format!("{lib}:{old}"),
        _ => lib,
    })
}

fn python() -> std::process::Command {
    let mut c = std::process::Command::new("python3");
    if let Some(lib) = opensees_lib_dir() {
        c.env("LD_LIBRARY_PATH", lib);
    }
    c
}

fn run_opensees(n: usize) -> Option<Row> {
    let script =
        std::env::temp_dir().join(format!("flexrom-bench-opensees-{}.py", std::process::id()));
    std::fs::write(&script, OPENSEES).ok()?;
    let out = python()
        .arg(&script)
        .args([
            n.to_string(),
            LENGTH.to_string(),
            E.to_string(),
            G.to_string(),
            A.to_string(),
            I.to_string(),
            J.to_string(),
            K.to_string(),
            STEPS.to_string(),
        ])
        .output()
        .ok()?;
    let _ = std::fs::remove_file(&script);
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().last()?;
    let v: Vec<f64> = line
        .split_whitespace()
        .filter_map(|x| x.parse().ok())
        .collect();
    if v.len() != 7 {
        eprintln!(
            "opensees n = {n}: no result ({})",
            String::from_utf8_lossy(&out.stderr)
                .lines()
                .last()
                .unwrap_or("")
        );
        return None;
    }
    let done = v[1] as usize;
    Some(Row {
        n,
        seconds: v[0],
        increments: done,
        iterations: v[2] as usize,
        tip: [v[4], v[5], v[6]],
        outcome: if v[3] == 0.0 && done == STEPS {
            "converged".into()
        } else {
            format!("failed at step {} of {STEPS}", done + 1)
        },
    })
}

fn main() {
    let meshes: Vec<usize> = {
        let args: Vec<usize> = std::env::args()
            .skip(1)
            .filter_map(|a| a.parse().ok())
            .collect();
        if args.is_empty() {
            vec![100, 1000, 10000]
        } else {
            args
        }
    };
    let skip_opensees = std::env::args().any(|a| a == "--flexrom-only");
    let opensees_available = !skip_opensees
        && python()
            .args(["-c", "import openseespy.opensees"])
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false);
    let threads = rayon::current_num_threads();
    let mut md = String::new();
    let _ = writeln!(md, "# Nonlinear statics benchmark\n");
    let _ = writeln!(
        md,
        "Command: `cargo bench --bench statics` (release profile), {threads} rayon threads.\n"
    );
    let _ = writeln!(
        md,
        "Straight cantilever, L = {LENGTH} m, E = {E:e} Pa, A = {A:e} m^2, I = {I:e} m^4 (slenderness L/r = 1000, EA L^2/EI = 1e6), shear-rigid, \
         tip dead load k = P L^2 / EI = {K}, {STEPS} equal load steps, Newton to a relative residual of 1e-9 (flexrom) / displacement increment 1e-9 L (OpenSees). \
         Exact elastica (A1): u/L = 0.387628, w/L = 0.713792, theta = 1.215368.\n"
    );
    let _ = writeln!(
        md,
        "| solver | elements | outcome | time (s) | increments | Newton iterations | time per iteration (ms) | u/L | w/L | theta |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    for &n in &meshes {
        let r = run_flexrom(n);
        eprintln!(
            "flexrom  n = {n:>6}: {:.3} s, {} increments, {} iterations, {}",
            r.seconds, r.increments, r.iterations, r.outcome
        );
        rows.push(("flexrom", r));
        if let Some(r) = opensees_available.then(|| run_opensees(n)).flatten() {
            eprintln!(
                "OpenSees n = {n:>6}: {:.3} s, {} increments, {} iterations, {}",
                r.seconds, r.increments, r.iterations, r.outcome
            );
            rows.push(("OpenSees (openseespy)", r));
        }
    }
    for (name, r) in &rows {
        let per = if r.iterations > 0 {
            1e3 * r.seconds / r.iterations as f64
        } else {
            f64::NAN
        };
        let _ = writeln!(
            md,
            "| {name} | {} | {} | {:.4} | {} | {} | {per:.3} | {:.6} | {:.6} | {:.6} |",
            r.n, r.outcome, r.seconds, r.increments, r.iterations, r.tip[0], r.tip[1], r.tip[2]
        );
    }
    let _ = writeln!(md);
    for &n in &meshes {
        let f = rows.iter().find(|(s, r)| *s == "flexrom" && r.n == n);
        let o = rows.iter().find(|(s, r)| *s != "flexrom" && r.n == n);
        if let (Some((_, f)), Some((_, o))) = (f, o) {
            let per = |r: &Row| r.seconds / r.iterations.max(1) as f64;
            match (f.outcome == "converged", o.outcome == "converged") {
                (true, true) => {
                    let _ = writeln!(
                        md,
                        "- {n} elements: OpenSees / flexrom wall time = {:.1}, per Newton iteration = {:.1}",
                        o.seconds / f.seconds,
                        per(o) / per(f)
                    );
                }
                (true, false) => {
                    let _ = writeln!(
                        md,
                        "- {n} elements: OpenSees did not converge ({}); flexrom did, in {:.1} s. Per Newton iteration OpenSees / flexrom = {:.1}",
                        o.outcome,
                        f.seconds,
                        per(o) / per(f)
                    );
                }
                _ => {
                    let _ = writeln!(
                        md,
                        "- {n} elements: flexrom: {}; OpenSees: {}",
                        f.outcome, o.outcome
                    );
                }
            }
        }
    }
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let _ = writeln!(
        md,
        "- Machine load average at the end of the run: {} (other jobs share the {threads} cores, so absolute times are noisy).",
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    if opensees_available {
        let _ = writeln!(
            md,
            "- OpenSees: elasticBeamColumn with geomTransf Corotational, BandGeneral, RCM, NormDispIncr 1e-9 L, 25 iterations, LoadControl 1/20, Newton; \
             timed inside python around `analyze` only. The openseespy Linux wheel needs its bundled BLAS/LAPACK on LD_LIBRARY_PATH, which this benchmark sets."
        );
    }
    if !opensees_available {
        let _ = writeln!(
            md,
            "- OpenSeesPy is not importable by python3 on this machine: no comparison in this run."
        );
    }
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("outputs/benchmarks/statics.md");
    flexrom::output::write_atomic(&path, md.as_bytes()).expect("write the benchmark report");
    println!("{md}");
}
