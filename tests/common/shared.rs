//! The reference data beside the repository (`../shared`: the published values and decks the checks compare
//! with), shared by the test binaries that compare against it. Included with `#[path]`, so it is not a test
//! target of its own.
//!
//! Every test that calls these functions is marked `#[ignore = "needs ../shared reference data"]`: plain
//! `cargo test` lists it as ignored in its summary, `cargo test -- --include-ignored` (the README's and CI's
//! command) runs it, and then missing data is a failure, never a silent pass.
#![allow(dead_code)]

use std::path::PathBuf;

/// The `../shared` folder (relative to the crate root) when every file of `required` (paths inside it) is
/// there; a panic naming `what` and the missing files otherwise.
pub fn shared_dir(what: &str, required: &[&str]) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("shared");
    let missing: Vec<PathBuf> = required
        .iter()
        .map(|p| dir.join(p))
        .filter(|p| !p.is_file())
        .collect();
    assert!(
        missing.is_empty(),
        "{what}: reference data missing: {missing:?}. This check needs the reference data `../shared` \
         beside the repository (README, \"Tests and the reference data\"); without it run plain \
         `cargo test`, which lists the reference-data checks as ignored"
    );
    dir
}

/// The files `parts` (paths inside `../shared`); a panic as in [`shared_dir`] when one is missing.
pub fn shared_files(what: &str, parts: &[&str]) -> Vec<PathBuf> {
    let dir = shared_dir(what, parts);
    parts.iter().map(|p| dir.join(p)).collect()
}
