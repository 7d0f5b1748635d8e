//! Errors of the aerodynamic stage: every variant names the config key, file or surface at fault.

use std::path::PathBuf;

/// Anything that can go wrong while building or running a vortex-lattice case.
#[derive(Debug, thiserror::Error)]
pub enum AeroError {
    /// A case file could not be read.
    #[error("cannot read {path}")]
    Io {
        /// The file that failed.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// The TOML text is malformed or has an unknown or mistyped key.
    #[error("{path}: {message}")]
    Toml {
        /// The case file.
        path: PathBuf,
        /// The parser's message (it names the key and the line).
        message: String,
    },
    /// A config value is out of range or inconsistent.
    #[error("config key `{key}`: {message}")]
    Config {
        /// The dotted key, e.g. `surface.wing.panels_chord`.
        key: String,
        /// What is wrong with it.
        message: String,
    },
    /// A config value of the case file `path` is out of range or inconsistent.
    #[error("{path}: config key `{key}`: {message}")]
    FileConfig {
        /// The case file.
        path: PathBuf,
        /// The dotted key, e.g. `surface.wing.panels_chord`.
        key: String,
        /// What is wrong with it.
        message: String,
    },
    /// An airfoil or polar file is malformed.
    #[error("{path}:{line}: {message}")]
    DataFile {
        /// The data file.
        path: PathBuf,
        /// 1-based line number (0 when the problem is the file as a whole).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The surface state passed to the solver does not match its lattice layout.
    #[error("surface state: {0}")]
    State(String),
    /// The linear system is singular or the solution is not finite.
    #[error("vortex-lattice solve failed at t = {t_s} s: {message}")]
    Solve {
        /// Time of the failing step [s].
        t_s: f64,
        /// Diagnosis.
        message: String,
    },
}

impl AeroError {
    /// A [`AeroError::Config`] for `key`.
    pub fn config(key: impl Into<String>, message: impl Into<String>) -> Self {
        AeroError::Config {
            key: key.into(),
            message: message.into(),
        }
    }
}
