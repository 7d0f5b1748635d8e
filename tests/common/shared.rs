//! The reference data beside the repository (`../shared`: the published X-HALE and 16 m wing decks), shared by
//! the test binaries that compare against it. Included with `#[path]`, so it is not a test target of its own.
#![allow(dead_code)]

use std::path::PathBuf;

/// The `../shared` folder (relative to the crate root) when every file of `required` (paths inside it) is
/// there. When one is absent: a notice on stderr naming `what` and `None`, so the test passes without the
/// data, or a panic when `FLEXROM_REQUIRE_SHARED=1` (CI with the data must not skip silently).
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
    if std::env::var("FLEXROM_REQUIRE_SHARED").as_deref() == Ok("1") {
        panic!("{what}: reference data missing (FLEXROM_REQUIRE_SHARED=1): {missing:?}");
    }
    eprintln!(
        "NOTICE: {what} skipped: reference data not found: {missing:?} \
         (set FLEXROM_REQUIRE_SHARED=1 to make this a failure)"
    );
    None
}

/// The files `parts` (paths inside `../shared`) when all are there; otherwise as [`shared_dir`].
pub fn shared_files(what: &str, parts: &[&str]) -> Option<Vec<PathBuf>> {
    let dir = shared_dir(what, parts)?;
    Some(parts.iter().map(|p| dir.join(p)).collect())
}
