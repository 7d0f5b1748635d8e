//! `flexrom compare A B [--out DIR] [--json]`: two flights side by side (`app::flight_compare`), A checked
//! against the reference B: each a `history.csv` of `flexrom fly` or the folder holding one.

use crate::app::flight_compare::{compare_histories, markdown, write_comparison};
use std::path::{Path, PathBuf};

/// Arguments of `flexrom compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// The flight checked: a `history.csv` of `flexrom fly`, or the folder holding it.
    pub a: PathBuf,
    /// The reference flight (for example the same case flown with `--structure full`): a `history.csv` or
    /// its folder.
    pub b: PathBuf,
    /// Names of the two flights in the table and the figure (default: their folders' names).
    #[arg(long, num_args = 2, value_names = ["A", "B"])]
    pub labels: Option<Vec<String>>,
    /// Write compare.json, compare.md and compare.svg/.png into this folder (created when missing).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the comparison as JSON on standard output instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// A flight's history file: the path itself, or `history.csv` in it when it is a folder.
fn history_path(p: &Path) -> PathBuf {
    if p.is_dir() {
        p.join("history.csv")
    } else {
        p.to_path_buf()
    }
}

/// The default label of a flight: its folder's name.
fn label(p: &Path) -> String {
    let dir = if p.is_dir() { Some(p) } else { p.parent() };
    dir.and_then(|d| d.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| p.display().to_string())
}

/// Run `flexrom compare`.
pub fn run(args: &CompareArgs) -> anyhow::Result<()> {
    for p in [&args.a, &args.b] {
        if !p.exists() {
            anyhow::bail!(
                "{}: no such file or folder (a flight's history.csv, or the folder `flexrom fly` wrote it into)",
                p.display()
            );
        }
    }
    let (a, b) = (history_path(&args.a), history_path(&args.b));
    let labels = match &args.labels {
        Some(l) => [l[0].clone(), l[1].clone()],
        None => [label(&args.a), label(&args.b)],
    };
    let c = compare_histories(&a, &b, [&labels[0], &labels[1]])?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&c)?);
    } else {
        print!("{}", markdown(&c));
    }
    if let Some(dir) = &args.out {
        let files = write_comparison(dir, &c)?;
        eprintln!(
            "wrote {}",
            files
                .iter()
                .map(|f| f.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(())
}
