//! Errors of the BDF reader. Every error names where it happened: file, line, card and field.

pub use super::file_id::FileId;
use std::path::PathBuf;

/// Where a card or field came from in the input.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Location {
    /// The file, as given by the user or resolved from an INCLUDE.
    pub file: FileId,
    /// 1-based line number in `file`.
    pub line: u32,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.file.path().display(), self.line)
    }
}

/// What was wrong with a field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FieldProblem {
    #[error("is required but blank")]
    Missing,
    #[error("'{0}' is not a number")]
    NotANumber(String),
    #[error("expects a real number (with a decimal point), found the integer '{0}'")]
    IntegerForReal(String),
    #[error("expects an integer, found the real '{0}'")]
    RealForInteger(String),
    #[error("expects a string, found the number '{0}'")]
    NumberForString(String),
    #[error("'{0}' is not a valid component list (digits 1-6, each at most once)")]
    BadComponents(String),
    #[error("'{0}' has an embedded blank")]
    EmbeddedBlank(String),
    #[error("holds '{0}' but the card defines no field here")]
    Unexpected(String),
    #[error("{0}")]
    Invalid(String),
}

/// An error of the syntax stage (text -> Deck).
#[derive(Debug, thiserror::Error)]
pub enum BdfError {
    #[error("{path}: cannot read file")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{loc}: INCLUDE file '{target}' cannot be read")]
    Include {
        loc: Location,
        target: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{loc}: INCLUDE nested deeper than {depth} levels (a file includes itself?)")]
    IncludeDepth { loc: Location, depth: usize },
    #[error("{path}: not a text file (byte {offset} is not valid UTF-8/ASCII text)")]
    NotText { path: PathBuf, offset: usize },
    #[error("{path}: the file is empty (no bulk data)")]
    Empty { path: PathBuf },
    #[error("{loc}: {msg}")]
    Syntax { loc: Location, msg: String },
    #[error("{loc}: card {card}, field {field} ({name}) {problem}")]
    Field {
        loc: Location,
        card: String,
        /// Nastran field number on that line (1-10).
        field: usize,
        /// The field's name in the Nastran card table.
        name: &'static str,
        problem: FieldProblem,
    },
    #[error("{loc}: case control: {msg}")]
    CaseControl { loc: Location, msg: String },
}
