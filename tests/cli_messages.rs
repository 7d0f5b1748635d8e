//! What the commands say when the input is not what they model or a value is out of range: exit status 1,
//! and the message names the file, the key, the option or the cards at fault (never clap's refusal of a
//! negative number, never an OS error printed twice).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("bdf-examples")
}

fn tmp_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli_messages_{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn flexrom(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexrom"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Exit status 1 and the stderr text.
fn fails(args: &[&str]) -> String {
    let o = flexrom(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    err
}

fn shell_deck() -> String {
    examples()
        .join("bad/unsupported_cquad4.bdf")
        .to_string_lossy()
        .into_owned()
}

#[test]
fn modes_of_a_deck_with_shells_names_the_shells_up_front_and_as_the_cause() {
    let err = fails(&["modes", &shell_deck()]);
    let warning = err
        .lines()
        .position(|l| l.starts_with("warning:") && l.contains("CQUAD4 (1), PSHELL (1)"))
        .unwrap_or_else(|| panic!("no up-front warning naming the shells: {err}"));
    let error = err
        .lines()
        .position(|l| l.starts_with("error:"))
        .expect("an error line");
    assert!(warning < error, "{err}");
    let e = &err.lines().nth(error).unwrap();
    assert!(
        e.contains("neither stiffness nor mass")
            && e.contains("likely cause")
            && e.contains("CQUAD4"),
        "{err}"
    );
}

#[test]
fn a_singular_static_solve_names_the_unmodelled_cards() {
    let dir = tmp_dir("solve");
    let bulk = std::fs::read_to_string(shell_deck()).unwrap();
    let deck = dir.join("shell_solve.bdf");
    std::fs::write(
        &deck,
        format!("SOL 101\nCEND\nSUBCASE 1\n  SPC = 1\n  LOAD = 10\nBEGIN BULK\n{bulk}FORCE,10,2,,1.,0.,0.,1.\nENDDATA\n"),
    )
    .unwrap();
    for linear in [false, true] {
        let mut args = vec!["solve", deck.to_str().unwrap()];
        if linear {
            args.push("--linear");
        }
        let err = fails(&args);
        assert!(
            err.contains("warning: flexrom does not model the deck's CQUAD4"),
            "{err}"
        );
        assert!(
            err.contains("singular")
                && err.contains("likely cause: the deck's cards CQUAD4 (1), PSHELL (1)"),
            "{err}"
        );
    }
}

#[test]
fn aero_value_errors_name_the_file_and_the_key() {
    let dir = tmp_dir("aero");
    let good = std::fs::read_to_string(examples().join("aero/steady_rect_ar4.toml")).unwrap();
    let p = dir.join("zero_panels.toml");
    std::fs::write(&p, good.replace("panels_chord = 16", "panels_chord = 0")).unwrap();
    let err = fails(&["aero", p.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert!(
        err.contains("zero_panels.toml") && err.contains("surface.wing.panels_chord"),
        "{err}"
    );
}

#[test]
fn a_missing_case_file_prints_its_os_error_once() {
    let dir = tmp_dir("missing");
    let p = dir.join("missing.toml");
    let cantilever = examples().join("cantilever.bdf");
    for args in [
        vec!["aero", p.to_str().unwrap()],
        vec!["trim", p.to_str().unwrap()],
        vec!["fly", p.to_str().unwrap()],
        vec!["modes", p.to_str().unwrap()],
        vec![
            "validate",
            cantilever.to_str().unwrap(),
            p.to_str().unwrap(),
        ],
    ] {
        let err = fails(&args);
        assert!(err.contains("missing.toml"), "{err}");
        assert_eq!(err.matches("No such file").count(), 1, "{err}");
    }
}

#[test]
fn negative_option_values_reach_the_programs_own_check() {
    let cantilever = examples().join("cantilever.bdf");
    let c = cantilever.to_str().unwrap();
    let dir = tmp_dir("negative");
    let out = dir.join("rom.json");
    let err = fails(&[
        "fit",
        c,
        "--modes",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--max-tip-deflection",
        "-1",
    ]);
    assert!(
        err.contains("--max-tip-deflection") && err.contains("must be positive"),
        "{err}"
    );
    let err = fails(&["validate", c, out.to_str().unwrap(), "--levels", "-0.1"]);
    assert!(
        err.contains("--levels -0.1") && err.contains("positive"),
        "{err}"
    );
    // a negative scale is a reversed load, not an error
    let o = flexrom(&["solve", c, "--subcase", "1", "--scale", "-1", "--linear"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn zero_modes_are_refused_before_the_deck_is_read() {
    let err = fails(&[
        "fit",
        "no_such_deck.bdf",
        "--modes",
        "0",
        "--out",
        "rom.json",
    ]);
    assert!(
        err.contains("--modes") && !err.contains("no_such_deck.bdf"),
        "{err}"
    );
    let err = fails(&["modes", "no_such_deck.bdf", "--count", "0"]);
    assert!(
        err.contains("--count 0") && !err.contains("no_such_deck.bdf"),
        "{err}"
    );
}

#[test]
fn an_output_file_in_a_missing_folder_says_it_creates_the_folder() {
    let dir = tmp_dir("out_folder");
    let out = dir.join("new/modes.json");
    let cantilever = examples().join("cantilever.bdf");
    let o = flexrom(&[
        "modes",
        cantilever.to_str().unwrap(),
        "-n",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("created the folder") && err.contains("new"),
        "{err}"
    );
    assert!(out.is_file());
}

#[test]
fn an_unparsable_command_line_exits_1_and_help_exits_0() {
    let err = fails(&["modes"]);
    assert!(err.contains("DECKS"), "{err}");
    assert!(flexrom(&["--help"]).status.success());
}

/// The commands of `flexrom --help`, in its order.
fn help_commands() -> Vec<String> {
    let o = flexrom(&["--help"]);
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    text.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|c| c != "help")
        .collect()
}

#[test]
fn help_lists_the_commands_in_the_readmes_order_and_the_readme_has_every_option() {
    let readme =
        std::fs::read_to_string(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("README.md"))
            .unwrap();
    let commands = help_commands();
    let in_readme: Vec<usize> = commands
        .iter()
        .map(|c| {
            readme
                .find(&format!("| `flexrom {c}"))
                .unwrap_or_else(|| panic!("README's command table has no `flexrom {c}`"))
        })
        .collect();
    assert!(
        in_readme.windows(2).all(|w| w[0] < w[1]),
        "order {commands:?}"
    );
    for c in &commands {
        let o = flexrom(&[c.as_str(), "--help"]);
        let text = String::from_utf8_lossy(&o.stdout).into_owned();
        let mut options = 0;
        for l in text.lines().map(str::trim_start) {
            if !l.starts_with('-') {
                continue;
            }
            let Some(long) = l.split([' ', ',', '<']).find(|w| w.starts_with("--")) else {
                continue;
            };
            if long == "--help" || long == "--version" {
                continue;
            }
            options += 1;
            assert!(
                readme.contains(&format!("`{long}")) || readme.contains(&format!("[{long}")),
                "{c} {long} is not in the README"
            );
        }
        assert!(
            options > 0 || c == "inspect",
            "{c}: no options found in its help"
        );
        // every option is described: no option line is followed directly by another option or the end
        let lines: Vec<&str> = text.lines().collect();
        for (i, l) in lines.iter().enumerate() {
            if l.trim_start().starts_with("--") || l.trim_start().starts_with("-n") {
                let next = lines.get(i + 1).map(|n| n.trim()).unwrap_or("");
                assert!(
                    !next.is_empty() && !next.starts_with('-') && !next.starts_with('['),
                    "{c}: `{}` has no description",
                    l.trim()
                );
            }
        }
    }
}
