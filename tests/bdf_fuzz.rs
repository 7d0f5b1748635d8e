//! Property tests of the BDF line and field layer: random text never panics the reader; it is
//! either read or rejected with an error that names the file. One million inputs by default
//! (`FLEXROM_FUZZ_CASES` changes the count), split over three input shapes.

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

fn cases() -> u32 {
    std::env::var("FLEXROM_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1_000_000)
}

fn check(text: &str) -> Result<(), TestCaseError> {
    match flexrom::bdf::parse_str(text, "fuzz.bdf") {
        Ok(deck) => {
            // Whatever was read must also survive cross-referencing without a panic.
            let _ = flexrom::model::Model::from_deck(&deck);
        }
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(
                msg.contains("fuzz.bdf"),
                "error does not name the file: {msg}"
            );
        }
    }
    Ok(())
}

fn run(strategy: impl Strategy<Value = String>, n: u32) {
    let mut runner = TestRunner::new(Config {
        cases: n,
        failure_persistence: None,
        ..Config::default()
    });
    runner.run(&strategy, |s| check(&s)).unwrap();
}

/// Raw bytes-ish text: every character class the reader treats specially, plus control
/// characters and non-ASCII.
#[test]
fn random_text_never_panics() {
    let chars = prop::sample::select(vec![
        'G', 'R', 'I', 'D', 'C', 'B', 'E', 'A', 'M', 'P', 'S', '1', '2', '3', '0', '9', '.', '+',
        '-', '*', ',', '$', ' ', ' ', ' ', '\t', '\n', '\n', '\'', 'é', '\u{0}', '\r', 'e', 'd',
        'T', 'H', 'R', 'U',
    ]);
    run(
        prop::collection::vec(chars, 0..200).prop_map(|v| v.into_iter().collect()),
        cases() / 2,
    );
}

/// Lines that look like cards: a known or unknown name and random fields in small, large or
/// free format.
#[test]
fn card_like_lines_never_panic() {
    let name = prop::sample::select(vec![
        "GRID",
        "GRID*",
        "CBEAM",
        "CBAR",
        "PBEAM",
        "PBAR",
        "PBEAML",
        "PBARL",
        "MAT1",
        "CONM2",
        "RBE2",
        "RBAR",
        "RBAR1",
        "SPC",
        "SPC1",
        "FORCE",
        "MOMENT",
        "LOAD",
        "GRAV",
        "PARAM",
        "EIGRL",
        "CORD2R",
        "CORD1R",
        "CORD2C",
        "CQUAD4",
        "+",
        "*",
        "",
        "INCLUDE",
        "ENDDATA",
        "BEGIN BULK",
    ]);
    let field = prop::sample::select(vec![
        "", "1", "2", "10", "-1", "0", "1.", ".5", "1.5+3", "-2.-4", "1.E3", "1.D3", "7.", "abc",
        "1.2.3", "THRU", "YES", "NO", "123456", "ROD", "BAR", "I", "GGG", "BOO", "9+2", "1e999",
        "+A", "1 2", "99999999",
    ]);
    let line =
        (name, prop::collection::vec(field, 0..12), 0..3u8).prop_map(|(n, fs, fmt)| match fmt {
            0 => {
                let mut s = format!("{n:<8}");
                for f in fs {
                    s.push_str(&format!("{f:>8}"));
                }
                s
            }
            1 => {
                let mut s = format!("{n:<8}");
                for f in fs {
                    s.push_str(&format!("{f:>16}"));
                }
                s
            }
            _ => std::iter::once(n.to_string())
                .chain(fs.into_iter().map(String::from))
                .collect::<Vec<_>>()
                .join(","),
        });
    run(
        prop::collection::vec(line, 1..6).prop_map(|v| v.join("\n")),
        cases() / 4,
    );
}

/// Mutations of a valid deck: one byte replaced, deleted or duplicated.
#[test]
fn mutated_valid_deck_never_panics() {
    let base = "SOL 101\nCEND\nSUBCASE 1\n LOAD = 2\n SPC = 1\nBEGIN BULK\nGRID           1               0.      0.      0.\nGRID           2               1.      0.      0.\nCBEAM          1       1       1       2      0.      1.      0.\nPBEAM          1       1    1.-4    1.-8    1.-8            2.-8\nMAT1,1,7.E10,,0.3,2700.\nCONM2         10       2             1.5\nSPC1           1  123456       1\nFORCE          2       2            10.      0.      0.      1.\nENDDATA\n";
    let strategy =
        (0..base.len(), 0..3u8, prop::char::range(' ', '~')).prop_map(move |(pos, op, c)| {
            let mut s: Vec<char> = base.chars().collect();
            match op {
                0 => s[pos] = c,
                1 => {
                    s.remove(pos);
                }
                _ => s.insert(pos, c),
            }
            s.into_iter().collect()
        });
    run(strategy, cases() / 4);
}
