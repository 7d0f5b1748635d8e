//! Normal-modes cost on generated beam decks: parse + model, structure + assembly, and the 20
//! lowest modes, with wall and CPU time per phase and the peak resident memory, for decks of
//! 5,000, 50,000 and 500,000 grids.
//!
//! Run: `cargo bench --bench modes` (writes `outputs/benchmarks/modes.md`); other sizes:
//! `cargo bench --bench modes -- 20000 80000`. Each size runs in its own child process so that
//! the peak memory (VmHWM) is that of one size.
//!
//! The deck is a fishbone: a clamped spine along x with a rib of 98 beam elements along y at
//! every spine grid, and at each rib tip a CONM2 on a grid carried by an RBE2 with an arm
//! (100 grids per spine grid). The ribs are alike, so their first bending modes form a dense
//! band that the spine couples: the 20 lowest modes are closely spaced (0.26 to 0.46 Hz at
//! 5,000 grids), a hard case for the Lanczos iteration; with more grids the spine grows longer
//! and its own first modes drop below that band.

use flexrom::fe::assembly::assemble;
use flexrom::fe::beam::MassKind;
use flexrom::fe::modes::lowest_modes;
use flexrom::fe::structure::{Structure, StructureOptions};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const GRIDS_PER_STATION: usize = 100;
const RIB_ELEMENTS: usize = 98;
const MODES: usize = 20;

/// Write the fishbone deck with `stations` spine grids (`100 * stations` grids).
fn generate(path: &Path, stations: usize) -> std::io::Result<usize> {
    let mut s = String::with_capacity(stations * GRIDS_PER_STATION * 120);
    s.push_str("$ generated fishbone deck for the modes benchmark\n");
    s.push_str("MAT1,1,7.E10,,0.3,2700.\n");
    // Spine: a stiff box; ribs: a slender strip.
    s.push_str("PBAR,1,1,4.E-3,2.E-5,4.E-5,5.E-5\n");
    s.push_str("PBAR,2,1,2.E-4,4.E-9,1.E-7,1.E-8\n");
    let (hs, hr) = (0.5, 0.05);
    let mut grids = 0;
    let mut eid = 1;
    for st in 0..stations {
        let base = st * GRIDS_PER_STATION + 1;
        let x = hs * st as f64;
        writeln!(s, "GRID,{base},,{x:.4},0.,0.").unwrap();
        grids += 1;
        if st > 0 {
            writeln!(
                s,
                "CBAR,{eid},1,{},{base},0.,0.,1.",
                base - GRIDS_PER_STATION
            )
            .unwrap();
            eid += 1;
        }
        // Rib grids base+1 ..= base+RIB_ELEMENTS along y.
        for k in 1..=RIB_ELEMENTS {
            writeln!(s, "GRID,{},,{x:.4},{:.4},0.", base + k, hr * k as f64).unwrap();
            writeln!(s, "CBAR,{eid},2,{},{},0.,0.,1.", base + k - 1, base + k).unwrap();
            eid += 1;
            grids += 1;
        }
        // Tip mass on a rigid arm: grid base+99 carried by the rib tip base+98.
        let tip = base + RIB_ELEMENTS;
        let dep = tip + 1;
        let y = hr * RIB_ELEMENTS as f64;
        writeln!(s, "GRID,{dep},,{:.4},{y:.4},-0.02", x + 0.05).unwrap();
        writeln!(s, "RBE2,{},{tip},123456,{dep}", 1_000_000 + st).unwrap();
        writeln!(
            s,
            "CONM2,{},{dep},,0.2\n,1.E-4,,1.E-4,,,1.E-4",
            2_000_000 + st
        )
        .unwrap();
        grids += 1;
    }
    s.push_str("SPC1,1,123456,1\n");
    std::fs::write(path, s)?;
    Ok(grids)
}

/// Process CPU time (user + system, all threads) in seconds, from /proc/self/stat (clock ticks
/// of 1/100 s, the Linux USER_HZ).
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = s.rsplit_once(')').map(|x| x.1).unwrap_or("");
    let f: Vec<&str> = after.split_whitespace().collect();
    // Fields after the command: state is index 0, utime 11, stime 12.
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

/// Peak resident set size in MB (VmHWM).
fn peak_mb() -> f64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse::<f64>().ok())
        .map(|kb| kb / 1024.0)
        .unwrap_or(f64::NAN)
}

/// One size, in this process: prints one tab-separated result line.
fn child(grids_wanted: usize) {
    let stations = grids_wanted.div_ceil(GRIDS_PER_STATION);
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let path = dir.join(format!("modes_bench_{grids_wanted}.bdf"));
    let grids = generate(&path, stations).expect("write deck");

    let (t0, c0) = (Instant::now(), cpu_seconds());
    let deck = flexrom::bdf::parse_file(&path).expect("parse");
    let model = flexrom::model::Model::from_deck(&deck).expect("model");
    drop(deck);
    let (t1, c1) = (Instant::now(), cpu_seconds());
    let s = Structure::new(
        &model,
        StructureOptions {
            spc_set: Some(1),
            mass: MassKind::Consistent,
        },
    )
    .expect("structure");
    let sys = assemble(&s).expect("assembly");
    let (t2, c2) = (Instant::now(), cpu_seconds());
    let modes = lowest_modes(&sys.stiffness, &sys.mass, MODES).expect("modes");
    let (t3, c3) = (Instant::now(), cpu_seconds());
    let f = modes.frequencies_hz();
    let _ = std::fs::remove_file(&path);
    println!(
        "RESULT\t{grids}\t{}\t{}\t{:.3}\t{:.2}\t{:.3}\t{:.2}\t{:.3}\t{:.2}\t{:.0}\t{:.5}\t{:.5}",
        s.n_free(),
        sys.stiffness.compute_nnz(),
        (t1 - t0).as_secs_f64(),
        c1 - c0,
        (t2 - t1).as_secs_f64(),
        c2 - c1,
        (t3 - t2).as_secs_f64(),
        c3 - c2,
        peak_mb(),
        f[0],
        f[MODES - 1]
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Some(i) = args.iter().position(|a| a == "--child") {
        child(args[i + 1].parse().expect("grid count"));
        return;
    }
    let mut sizes: Vec<usize> = args.iter().filter_map(|a| a.parse().ok()).collect();
    if sizes.is_empty() {
        sizes = vec![5_000, 50_000, 500_000];
    }
    let exe = std::env::current_exe().expect("own path");
    let uptime = |label: &str| {
        let u = Command::new("uptime")
            .output()
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
        format!("{label}: `{}`", u.unwrap_or_default())
    };
    let mut md = String::new();
    md.push_str("# Normal modes: cost against model size\n\n");
    md.push_str("Command: `cargo bench --bench modes` (release profile; source `tests/benches/modes.rs`).\n\n");
    md.push_str(
        "Deck: a generated fishbone, a clamped spine along x (PBAR, 0.5 m elements) with a rib of 98 elements \
         (0.05 m) along y at every spine grid and a CONM2 on an RBE2 arm at each rib tip: 100 grids per spine \
         grid. Phases: parse + model (read the BDF file, cross-reference), assembly (rigid-element elimination, \
         DOF map, element matrices, sparse K and M), modes (20 lowest, shift-invert Lanczos with a sparse \
         Cholesky). Wall and CPU time (user + system of all threads) per phase; peak memory is the process \
         VmHWM, one process per size.\n\n",
    );
    let cpus = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(0);
    writeln!(
        md,
        "Machine: {cpus} cores available to the process. {}\n",
        uptime("Load before")
    )
    .unwrap();
    md.push_str("| grids | free DOFs | nnz(K) | parse+model s (CPU s) | assembly s (CPU s) | 20 modes s (CPU s) | total s (CPU s) | peak MB | f1 Hz | f20 Hz |\n");
    md.push_str("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for g in sizes {
        let o = Command::new(&exe)
            .args(["--child", &g.to_string()])
            .output()
            .expect("child runs");
        let out = String::from_utf8_lossy(&o.stdout);
        let Some(line) = out.lines().find(|l| l.starts_with("RESULT")) else {
            eprintln!("size {g} failed: {}", String::from_utf8_lossy(&o.stderr));
            writeln!(md, "| {g} | failed | | | | | | | | |").unwrap();
            continue;
        };
        let v: Vec<&str> = line.split('\t').skip(1).collect();
        let num = |i: usize| v[i].parse::<f64>().unwrap_or(f64::NAN);
        let row = format!(
            "| {} | {} | {} | {} ({}) | {} ({}) | {} ({}) | {:.2} ({:.2}) | {} | {} | {} |",
            v[0],
            v[1],
            v[2],
            v[3],
            v[4],
            v[5],
            v[6],
            v[7],
            v[8],
            num(3) + num(5) + num(7),
            num(4) + num(6) + num(8),
            v[9],
            v[10],
            v[11]
        );
        println!("{row}");
        md.push_str(&row);
        md.push('\n');
    }
    writeln!(md, "\n{}", uptime("Load after")).unwrap();
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("outputs/benchmarks/modes.md");
    std::fs::create_dir_all(out.parent().unwrap()).unwrap();
    std::fs::write(&out, md).unwrap();
    println!("wrote {}", out.display());
}
