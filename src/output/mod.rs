//! Output files: every file is written whole or not at all (temporary file in the same folder,
//! then an atomic rename).

pub mod panels;
pub mod plot;
pub mod shapes;
pub mod solution;
pub mod vtk;

use std::io::Write;
use std::path::Path;

/// Write `bytes` to `path` atomically: a temporary sibling file is written, flushed and renamed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}

/// The file name of member `number` of a numbered series: `{stem}_{number:0width$}.{ext}` (`lattice_00040.vtk`
/// for stem `lattice`, width 5, extension `vtk`).
pub fn series_file(stem: &str, width: usize, number: u64, ext: &str) -> String {
    format!("{stem}_{number:0width$}.{ext}")
}

/// Remove from `dir` the files of a numbered series `{stem}_{number:0width$}.{ext}` (VTK snapshots, mode files)
/// whose names are not in `keep`: a rerun that writes other steps or fewer modes leaves no file of an earlier run
/// beside its own. Only names this format gives are touched (`lattice_00040.vtk` with width 5, not `lattice_40.vtk`
/// or `lattice_000040.vtk`); a missing `dir` removes nothing. Returns the number removed.
pub fn remove_stale_series(
    dir: &Path,
    stem: &str,
    width: usize,
    ext: &str,
    keep: &[String],
) -> std::io::Result<usize> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(e),
    };
    let mut removed = 0;
    for entry in entries {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let number = name
            .strip_prefix(stem)
            .and_then(|r| r.strip_prefix('_'))
            .and_then(|r| r.strip_suffix(ext))
            .and_then(|r| r.strip_suffix('.'));
        // a name [`series_file`] gives for its number, no other spelling of it
        let in_series = number.is_some_and(|n| {
            n.bytes().all(|b| b.is_ascii_digit())
                && n.parse::<u64>()
                    .is_ok_and(|v| series_file(stem, width, v, ext) == name)
        });
        if in_series && !keep.contains(&name) && entry.file_type()?.is_file() {
            std::fs::remove_file(entry.path())?;
            removed += 1;
        }
    }
    Ok(removed)
}

/// Serialize `value` as pretty JSON and write it atomically.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> std::io::Result<()> {
    let text = serde_json::to_string_pretty(value).map_err(std::io::Error::other)?;
    write_atomic(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_whole_file() {
        let dir = std::env::temp_dir().join(format!("flexrom-out-{}", std::process::id()));
        let p = dir.join("a.txt");
        write_atomic(&p, b"first").unwrap();
        write_atomic(&p, b"second").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "second");
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .collect();
        assert_eq!(leftovers.len(), 1, "no temporary file left behind");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A series rewritten with other steps: the earlier run's snapshots go (a step number past the width too),
    /// the new ones and every other file stay: another stem or extension, a name with more than digits, numbers
    /// written with another width.
    #[test]
    fn stale_series_files_are_removed_and_nothing_else() {
        let dir = std::env::temp_dir().join(format!("flexrom-series-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let names = [
            "lattice_00000.vtk",
            "lattice_00040.vtk",
            "lattice_00080.vtk",
            "lattice_123456.vtk",
            "lattice.pvd",
            "lattice_00040.vtk.bak",
            "lattice_final.vtk",
            "lattice_.vtk",
            "lattice_40.vtk",
            "lattice_000040.vtk",
            "mode_001.vtk",
            "history.csv",
        ];
        for n in names {
            write_atomic(&dir.join(n), b"x").unwrap();
        }
        let keep = vec!["lattice_00000.vtk".to_string()];
        assert_eq!(
            remove_stale_series(&dir, "lattice", 5, "vtk", &keep).unwrap(),
            3
        );
        let mut left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        let removed = [
            "lattice_00040.vtk",
            "lattice_00080.vtk",
            "lattice_123456.vtk",
        ];
        let mut expected: Vec<&str> = names
            .iter()
            .copied()
            .filter(|n| !removed.contains(n))
            .collect();
        expected.sort();
        assert_eq!(left, expected);
        assert_eq!(
            remove_stale_series(&dir.join("absent"), "lattice", 5, "vtk", &[]).unwrap(),
            0
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
