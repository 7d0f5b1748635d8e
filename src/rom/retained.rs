//! The clamped normal modes a reduced-order model keeps: which columns of a [`Modes`] set are
//! retained (ascending frequency), borrowed while a model is fitted or owned when they are
//! recomputed for validation. Mode shapes are over the structure's free DOFs (each grid's DOF
//! frame), mass-normalized; eigenvalues are `omega^2` in rad^2/s^2.

use crate::fe::modes::Modes;

/// The retained modes of a structure, borrowing the mode set.
pub struct RetainedModes<'a> {
    pub modes: &'a Modes,
    /// Column indices of `modes.shapes` retained (0-based, ascending frequency).
    pub columns: Vec<usize>,
}

/// Retained modes owning their data (for validation, where they are recomputed).
pub struct RetainedModesOwned {
    pub modes: Modes,
    /// Column indices of `modes.shapes` retained (0-based, ascending frequency).
    pub columns: Vec<usize>,
}

impl RetainedModesOwned {
    /// The borrowed view.
    pub fn as_ref(&self) -> RetainedModes<'_> {
        RetainedModes {
            modes: &self.modes,
            columns: self.columns.clone(),
        }
    }
}
