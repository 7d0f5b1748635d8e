//! The reference data beside the repository (`../shared`: the published values and decks the checks compare
//! with), shared by the test binaries that compare against it. Included with `#[path]`, so it is not a test
//! target of its own.
//!
//! A check that needs the data asks for it here: when it is there the check runs; when it is not, the check
//! prints a notice naming the missing files and passes without comparing (a fresh clone without `../shared`),
//! unless `FLEXROM_REQUIRE_SHARED=1` (set by `.ci/run`), which makes the missing data a failure.
#![allow(dead_code)]

use std::path::PathBuf;

/// Whether missing reference data fails the check (`FLEXROM_REQUIRE_SHARED=1`) instead of skipping it.
pub fn required() -> bool {
    std::env::var("FLEXROM_REQUIRE_SHARED").is_ok_and(|v| v == "1")
}

/// The `../shared` folder (relative to the crate root) when every file of `required` (paths inside it) is
/// there. Otherwise a notice naming `what` and the missing files and `None` (the caller returns: the check is
/// skipped), or a panic under `FLEXROM_REQUIRE_SHARED=1`.
pub fn shared_dir(what: &str, required: &[&str]) -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("shared");
    let missing: Vec<PathBuf> = required
        .iter()
        .map(|p| dir.join(p))
        .filter(|p| !p.is_file())
        .collect();
    if missing.is_empty() {
        return Some(dir);
    }
    let message = format!(
        "{what}: reference data missing: {missing:?}. This check needs the reference data `../shared` beside the \
         repository (README, \"Tests and the reference data\")"
    );
    assert!(!self::required(), "{message} (FLEXROM_REQUIRE_SHARED=1)");
    eprintln!("NOTICE: skipped, {message}; set FLEXROM_REQUIRE_SHARED=1 to make this a failure");
    None
}

/// The files `parts` (paths inside `../shared`), or `None` as in [`shared_dir`] when one is missing.
pub fn shared_files(what: &str, parts: &[&str]) -> Option<Vec<PathBuf>> {
    let dir = shared_dir(what, parts)?;
    Some(parts.iter().map(|p| dir.join(p)).collect())
}
