//! BDF reading speed: a generated deck of about a million cards (small, large and free field,
//! continuations, comments), read by the library (parse and cross-reference timed apart) and by
//! `flexrom inspect`, and by pyNastran's `read_bdf(xref=False)` when it is installed.
//!
//! Run: `cargo bench --bench bdf_parse` (writes `outputs/benchmarks/bdf_parse.md`).
//! `FLEXROM_BENCH_CARDS=N` changes the deck size.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A small deterministic generator (no dependency needed for a benchmark deck).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Write a deck of `n` cards: grids in three formats, beams with continuations, masses with
/// continuation lines, comments every few cards.
fn generate(path: &Path, n: usize) -> std::io::Result<u64> {
    let mut r = Lcg(12345);
    let mut s = String::with_capacity(n * 90);
    s.push_str("$ synthetic benchmark deck\nMAT1,1,7.E10,,0.3,2700.\n");
    s.push_str("PBEAM          1       1  1.00-4  1.00-8  1.00-8          2.00-8\n");
    let mut id = 6usize;
    let mut cards = 2usize;
    while cards < n {
        match id % 6 {
            0 => writeln!(
                s,
                "GRID    {id:>8}        {:>8.5}{:>8.5}{:>8.5}",
                r.next(),
                r.next(),
                r.next()
            )
            .unwrap(),
            1 => {
                writeln!(
                    s,
                    "GRID*   {id:>16}                {:>16.9E}{:>16.9E}",
                    r.next(),
                    r.next()
                )
                .unwrap();
                writeln!(s, "*       {:>16.9E}", r.next()).unwrap();
            }
            2 => writeln!(
                s,
                "GRID,{id},,{:.6},{:.6},{:.6} $ free field",
                r.next(),
                r.next(),
                r.next()
            )
            .unwrap(),
            3 => writeln!(
                s,
                "CBEAM   {id:>8}       1{:>8}{:>8}      0.      1.      0.",
                id - 1,
                id - 2
            )
            .unwrap(),
            4 => {
                writeln!(
                    s,
                    "CONM2   {id:>8}{:>8}        {:>8.5}                                +M{:<6}",
                    id - 2,
                    r.next(),
                    id % 100000
                )
                .unwrap();
                writeln!(
                    s,
                    "+M{:<6}{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}",
                    id % 100000,
                    "1.0-4",
                    "",
                    "2.0-4",
                    "",
                    "",
                    "3.0-4"
                )
                .unwrap();
            }
            _ => writeln!(
                s,
                "$ comment line {id}\nSPC1           1     123{:>8}",
                id - 5
            )
            .unwrap(),
        }
        id += 1;
        cards += 1;
    }
    std::fs::write(path, &s)?;
    Ok(s.len() as u64)
}

fn best_of<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..runs {
        let t = Instant::now();
        let v = f();
        best = best.min(t.elapsed().as_secs_f64());
        out = Some(v);
    }
    (best, out.unwrap())
}

fn main() {
    let n: usize = std::env::var("FLEXROM_BENCH_CARDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1_000_000);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("target/bench-data");
    std::fs::create_dir_all(&dir).unwrap();
    let deck_path = dir.join(format!("synthetic_{n}.bdf"));
    let bytes = generate(&deck_path, n).unwrap();
    let mb = bytes as f64 / 1e6;
    println!("deck: {} ({mb:.1} MB, {n} cards)", deck_path.display());

    let (t_parse, deck) = best_of(3, || flexrom::bdf::parse_file(&deck_path).expect("parse"));
    let (t_model, _) = best_of(3, || {
        flexrom::model::Model::from_deck(&deck)
            .expect("model")
            .mass_properties()
    });
    let exe = env!("CARGO_BIN_EXE_flexrom");
    let (t_cli, status) = best_of(3, || {
        std::process::Command::new(exe)
            .args(["inspect", "--json"])
            .arg(&deck_path)
            .output()
            .expect("run flexrom")
    });
    assert!(status.status.success(), "flexrom inspect failed");
    println!(
        "parse {t_parse:.3} s ({:.0} MB/s), cross-reference + mass {t_model:.3} s, flexrom inspect {t_cli:.3} s ({:.0} MB/s)",
        mb / t_parse,
        mb / t_cli
    );

    let py = "import sys,time\nfrom pyNastran.bdf.bdf import read_bdf\nt=time.perf_counter()\nm=read_bdf(sys.argv[1], xref=False, punch=True, debug=None)\nprint(time.perf_counter()-t)\n";
    let pyn = std::process::Command::new("python3")
        .args(["-c", py])
        .arg(&deck_path)
        .output();
    let pyn_time = match pyn {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout)
            .trim()
            .lines()
            .last()
            .and_then(|l| l.parse::<f64>().ok()),
        _ => None,
    };
    let ver = std::process::Command::new("python3")
        .args(["-c", "import pyNastran; print(pyNastran.__version__)"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    let threads = rayon::current_num_threads();
    let mut md = String::new();
    writeln!(md, "# BDF reading speed\n").unwrap();
    writeln!(md, "Generated by `cargo bench --bench bdf_parse` (tests/benches/bdf_parse.rs) on {threads} threads.\n").unwrap();
    writeln!(md, "Deck: {n} cards, {mb:.1} MB: GRID in small, large (`*`) and free field, CBEAM, CONM2 with `+name` continuations, SPC1, comment lines.\n").unwrap();
    writeln!(
        md,
        "| reader | time (s) | MB/s | vs pyNastran |\n|---|---|---|---|"
    )
    .unwrap();
    let rel = |t: f64| {
        pyn_time
            .map(|p| format!("{:.0}x faster", p / t))
            .unwrap_or_else(|| "-".into())
    };
    writeln!(
        md,
        "| flexrom `bdf::parse_file` (text -> Deck) | {t_parse:.3} | {:.0} | {} |",
        mb / t_parse,
        rel(t_parse)
    )
    .unwrap();
    writeln!(
        md,
        "| flexrom `Model::from_deck` + mass properties | {t_model:.3} | - | - |"
    )
    .unwrap();
    writeln!(
        md,
        "| `flexrom inspect --json` (whole command) | {t_cli:.3} | {:.0} | {} |",
        mb / t_cli,
        rel(t_cli)
    )
    .unwrap();
    match (pyn_time, ver) {
        (Some(p), Some(v)) => writeln!(
            md,
            "| pyNastran {v} `read_bdf(xref=False, punch=True)` (bulk data only) | {p:.3} | {:.1} | 1x |",
            mb / p
        )
        .unwrap(),
        _ => writeln!(
            md,
            "| pyNastran | not installed (`pip install pyNastran`) | | |"
        )
        .unwrap(),
    }
    writeln!(md, "\nBest of three runs for flexrom, one run for pyNastran. Times include reading the file from the page cache.").unwrap();
    let out = root.join("outputs/benchmarks/bdf_parse.md");
    flexrom::output::write_atomic(&out, md.as_bytes()).unwrap();
    println!("{md}");
}
