//! [`FileId`]: a small handle for an input file, so that a card's [`super::Location`] is two
//! integers (no reference count to update for every card read, nothing to free per card).
//!
//! The files are interned in one table for the process: equal paths get the same id, so
//! locations compare as their paths do. A deck names a handful of files; the table only grows
//! by the files read.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};

/// Every file named so far; a [`FileId`] is a position in it.
static FILES: Mutex<Vec<Arc<Path>>> = Mutex::new(Vec::new());

/// An input file (see the module documentation); printed and serialised as its path.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct FileId(u32);

impl FileId {
    /// The id of `path` (the same for equal paths).
    pub fn of(path: &Path) -> FileId {
        // The table is never left half-updated: a poisoned lock is still consistent.
        let mut files = FILES.lock().unwrap_or_else(PoisonError::into_inner);
        let k = match files.iter().position(|f| **f == *path) {
            Some(k) => k,
            None => {
                files.push(Arc::from(path));
                files.len() - 1
            }
        };
        FileId(k as u32)
    }

    /// The file's path.
    pub fn path(self) -> Arc<Path> {
        let files = FILES.lock().unwrap_or_else(PoisonError::into_inner);
        // Ids are only made by `of`, which stores the path first.
        files
            .get(self.0 as usize)
            .cloned()
            .unwrap_or_else(|| Arc::from(Path::new("")))
    }
}

impl From<&Path> for FileId {
    fn from(path: &Path) -> Self {
        FileId::of(path)
    }
}

impl From<PathBuf> for FileId {
    fn from(path: PathBuf) -> Self {
        FileId::of(&path)
    }
}

impl std::fmt::Debug for FileId {
    /// As the path.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(&self.path(), f)
    }
}

impl serde::Serialize for FileId {
    /// As the path.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.path().serialize(s)
    }
}

#[cfg(test)]
mod tests {
    use super::FileId;
    use std::path::Path;

    #[test]
    fn equal_paths_share_an_id() {
        let a = FileId::of(Path::new("file_id_test_a.bdf"));
        let b = FileId::of(Path::new("file_id_test_b.bdf"));
        assert_ne!(a, b);
        assert_eq!(a, FileId::of(Path::new("file_id_test_a.bdf")));
        assert_eq!(&*a.path(), Path::new("file_id_test_a.bdf"));
        assert_eq!(format!("{a:?}"), "\"file_id_test_a.bdf\"");
        assert_eq!(serde_json::to_string(&b).unwrap(), "\"file_id_test_b.bdf\"");
    }
}
