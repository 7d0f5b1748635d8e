//! Progress reporting of long computations: stages below the application layer report through this trait
//! and never draw anything themselves; the application layer (`app`) gives them a progress bar or nothing.

/// A sink for the progress of one long computation (load cases solved, time steps taken, ...).
pub trait Progress: Sync {
    /// The number of units the computation will take (may be called again when it changes).
    fn set_length(&self, len: u64);
    /// `n` more units are done.
    fn inc(&self, n: u64);
    /// A short description of the current phase.
    fn set_message(&self, _message: &str) {}
    /// A line of record worth keeping in the log (a converged point of a continuation path), not a transient
    /// message.
    fn note(&self, _line: &str) {}
}

/// Progress that goes nowhere (library callers, tests).
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {
    fn set_length(&self, _len: u64) {}
    fn inc(&self, _n: u64) {}
}
