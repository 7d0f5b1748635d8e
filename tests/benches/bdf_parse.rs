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

/// The continuation line of a CONM2 (I11, I22 and I33; the products of inertia blank), after
/// the continuation marker `marker` in field 1.
fn conm2_inertia_line(s: &mut String, marker: &str) {
    writeln!(
        s,
        "{marker:<8}{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}",
        "1.0-4", "", "2.0-4", "", "", "3.0-4"
    )
    .unwrap();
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
                conm2_inertia_line(&mut s, &format!("+M{}", id % 100000));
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

/// Write the beam model of a large aircraft in small field, about 25 MB: a chain of `n` grids
/// and `n - 1` CBEAMs (orientation vector on the card, 100 PBEAM properties, one MAT1), a CONM2
/// with offset and inertia (continuation line) on every seventh grid, an RBE2 on every fiftieth
/// grid tying the next two, an SPC1 at grid 1, comment lines between the blocks. With the
/// default `n = 200_000`: 200,000 GRID, 199,999 CBEAM, 28,572 CONM2, 4,000 RBE2.
fn generate_beam_deck(path: &Path, n: usize) -> std::io::Result<u64> {
    let mut r = Lcg(2024);
    let mut s = String::with_capacity(n * 135);
    s.push_str("$ beam deck of a large aircraft (synthetic)\nMAT1           1  7.0+10              .3   2700.\n");
    for p in 1..=100 {
        writeln!(
            s,
            "PBEAM   {p:>8}       1  1.00-4  1.00-8  1.00-8          2.00-8"
        )
        .unwrap();
    }
    s.push_str("$ grids\n");
    for i in 1..=n {
        writeln!(
            s,
            "GRID    {i:>8}        {:>8.3}{:>8.5}{:>8.5}",
            i as f64 * 0.01,
            r.next(),
            r.next()
        )
        .unwrap();
    }
    s.push_str("$ beams\n");
    for i in 1..n {
        writeln!(
            s,
            "CBEAM   {i:>8}{:>8}{i:>8}{:>8}      0.      0.      1.",
            1 + i % 100,
            i + 1
        )
        .unwrap();
    }
    s.push_str("$ concentrated masses\n");
    for (k, g) in (1..=n).step_by(7).enumerate() {
        writeln!(
            s,
            "CONM2   {:>8}{g:>8}        {:>8.5}  .01     .02     .03",
            1_000_000 + k,
            r.next()
        )
        .unwrap();
        conm2_inertia_line(&mut s, "");
    }
    s.push_str("$ rigid elements\n");
    for (k, g) in (1..n.saturating_sub(2)).step_by(50).enumerate() {
        writeln!(
            s,
            "RBE2    {:>8}{g:>8}  123456{:>8}{:>8}",
            2_000_000 + k,
            g + 1,
            g + 2
        )
        .unwrap();
    }
    s.push_str("SPC1           1  123456       1\nENDDATA\n");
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

/// What one deck's measurements gave.
struct Figures {
    mb: f64,
    parse: f64,
    model: f64,
    mass: f64,
    cli: f64,
    /// Peak resident memory of `flexrom inspect --json` (MB), when `/usr/bin/time` can tell.
    cli_peak_mb: Option<f64>,
    /// pyNastran's `read_bdf(xref=False)` time, when it is installed.
    pynastran: Option<f64>,
}

/// Peak resident memory (MB) of `flexrom inspect --json deck`, through GNU time's `%M`.
fn peak_memory_mb(exe: &str, deck: &Path) -> Option<f64> {
    let o = std::process::Command::new("/usr/bin/time")
        .args(["-f", "%M", exe, "inspect", "--json"])
        .arg(deck)
        .output()
        .ok()?;
    let err = String::from_utf8_lossy(&o.stderr);
    let kb: f64 = err.lines().last()?.trim().parse().ok()?;
    Some(kb / 1e3)
}

/// pyNastran's bulk-data read of `deck` (one run), when pyNastran is installed.
fn pynastran_time(deck: &Path) -> Option<f64> {
    let py = "import sys,time\nfrom pyNastran.bdf.bdf import read_bdf\nt=time.perf_counter()\nm=read_bdf(sys.argv[1], xref=False, punch=True, debug=None)\nprint(time.perf_counter()-t)\n";
    let o = std::process::Command::new("python3")
        .args(["-c", py])
        .arg(deck)
        .output()
        .ok()
        .filter(|o| o.status.success())?;
    String::from_utf8_lossy(&o.stdout)
        .trim()
        .lines()
        .last()?
        .parse()
        .ok()
}

fn measure(deck_path: &Path, bytes: u64, with_pynastran: bool) -> Figures {
    let mb = bytes as f64 / 1e6;
    let (parse, deck) = best_of(3, || flexrom::bdf::parse_file(deck_path).expect("parse"));
    let (model_t, model) = best_of(3, || {
        flexrom::model::Model::from_deck(&deck).expect("model")
    });
    let (mass, _) = best_of(3, || model.mass_properties());
    drop((deck, model));
    let exe = env!("CARGO_BIN_EXE_flexrom");
    let (cli, out) = best_of(3, || {
        std::process::Command::new(exe)
            .args(["inspect", "--json"])
            .arg(deck_path)
            .output()
            .expect("run flexrom")
    });
    assert!(out.status.success(), "flexrom inspect failed");
    let f = Figures {
        mb,
        parse,
        model: model_t,
        mass,
        cli,
        cli_peak_mb: peak_memory_mb(exe, deck_path),
        pynastran: if with_pynastran {
            pynastran_time(deck_path)
        } else {
            None
        },
    };
    println!(
        "{}: parse {parse:.3} s ({:.0} MB/s), cross-reference {model_t:.3} s, mass {mass:.3} s, \
         flexrom inspect {cli:.3} s ({:.0} MB/s), pyNastran {:?}",
        deck_path.display(),
        mb / parse,
        mb / cli,
        f.pynastran
    );
    f
}

fn table(md: &mut String, f: &Figures) {
    let rel = |t: f64| {
        f.pynastran
            .map(|p| format!("{:.0}x", p / t))
            .unwrap_or_else(|| "-".into())
    };
    writeln!(
        md,
        "| reader | time (s) | MB/s | vs pyNastran |\n|---|---|---|---|"
    )
    .unwrap();
    writeln!(
        md,
        "| `flexrom inspect --json` (whole command: read, cross-reference, mass properties, JSON) | {:.3} | {:.0} | {} |",
        f.cli,
        f.mb / f.cli,
        rel(f.cli)
    )
    .unwrap();
    writeln!(
        md,
        "| of which `bdf::parse_file` (text -> Deck) | {:.3} | {:.0} | {} |",
        f.parse,
        f.mb / f.parse,
        rel(f.parse)
    )
    .unwrap();
    writeln!(
        md,
        "| of which `Model::from_deck` (cross-reference) | {:.3} | - | - |",
        f.model
    )
    .unwrap();
    writeln!(
        md,
        "| of which `Model::mass_properties` | {:.3} | - | - |",
        f.mass
    )
    .unwrap();
    match f.pynastran {
        Some(p) => writeln!(
            md,
            "| pyNastran `read_bdf(xref=False, punch=True)` (bulk data only, no cross-reference) | {p:.3} | {:.1} | 1x |",
            f.mb / p
        )
        .unwrap(),
        None => writeln!(
            md,
            "| pyNastran | not run (not installed, or `FLEXROM_BENCH_PYNASTRAN=0`) | | |"
        )
        .unwrap(),
    }
    if let Some(m) = f.cli_peak_mb {
        writeln!(md, "\nPeak memory of `flexrom inspect --json`: {m:.0} MB.").unwrap();
    }
}

fn main() {
    let n: usize = std::env::var("FLEXROM_BENCH_CARDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1_000_000);
    let grids: usize = std::env::var("FLEXROM_BENCH_GRIDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(200_000);
    let with_py = std::env::var("FLEXROM_BENCH_PYNASTRAN").map_or(true, |v| v != "0");
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
        .join("bench-data");
    std::fs::create_dir_all(&dir).unwrap();

    let beam_path = dir.join(format!("beam_{grids}.bdf"));
    let beam_bytes = generate_beam_deck(&beam_path, grids).unwrap();
    let beam = measure(&beam_path, beam_bytes, with_py);
    let mixed_path = dir.join(format!("synthetic_{n}.bdf"));
    let mixed_bytes = generate(&mixed_path, n).unwrap();
    let mixed = measure(&mixed_path, mixed_bytes, with_py);

    let threads = rayon::current_num_threads();
    let ver = std::process::Command::new("python3")
        .args(["-c", "import pyNastran; print(pyNastran.__version__)"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "not installed".into());
    let load = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|l| l.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "unknown".into());
    let mut md = String::new();
    writeln!(md, "# BDF reading speed\n").unwrap();
    writeln!(
        md,
        "Generated by `cargo bench --bench bdf_parse` (tests/benches/bdf_parse.rs, which writes the \
         decks too) on {threads} threads; pyNastran {ver}, run side by side on the same decks. \
         Load average of the machine when the run ended: {load} (other jobs share the cores).\n"
    )
    .unwrap();
    writeln!(
        md,
        "## Beam deck ({:.1} MB)\n\n`generate_beam_deck`: {grids} GRID, {} CBEAM, {} CONM2 with a \
         continuation line, {} RBE2, 100 PBEAM, MAT1, SPC1, all small field \
         (`FLEXROM_BENCH_GRIDS` changes the size).\n",
        beam.mb,
        grids - 1,
        grids.div_ceil(7),
        grids.saturating_sub(3).div_ceil(50)
    )
    .unwrap();
    table(&mut md, &beam);
    writeln!(
        md,
        "\n## Mixed-format deck ({:.1} MB)\n\n`generate`: {n} cards: GRID in small, large (`*`) and \
         free field, CBEAM, CONM2 with `+name` continuations, SPC1, comment lines \
         (`FLEXROM_BENCH_CARDS` changes the size).\n",
        mixed.mb
    )
    .unwrap();
    table(&mut md, &mixed);
    writeln!(
        md,
        "\nBest of three runs for flexrom, one run for pyNastran. Times include reading the file from \
         the page cache."
    )
    .unwrap();
    let out = root.join("outputs/benchmarks/bdf_parse.md");
    // Hand-written notes (profile, history) below the tables are kept.
    if let Some(notes) = std::fs::read_to_string(&out)
        .ok()
        .and_then(|old| old.find("\n## Notes").map(|i| old[i..].to_string()))
    {
        md.push_str(&notes);
    }
    flexrom::output::write_atomic(&out, md.as_bytes()).unwrap();
    println!("{md}");
}
