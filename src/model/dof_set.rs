//! A set of a grid's six displacement components, `1..=6` = `[T1, T2, T3, R1, R2, R3]` in the
//! grid's displacement (CD) frame (or an element's frame, for pin flags): the model's own form of
//! the component lists of SPC, GRID PS, rigid elements and pin flags. It keeps the card's bit set
//! inside, so the stages above the model never name the card type.

use crate::bdf::Components;

/// A set of displacement components, 1-6.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct DofSet(Components);

impl DofSet {
    /// All six components, `123456`.
    pub const ALL: DofSet = DofSet(Components::ALL);
    /// No component.
    pub const NONE: DofSet = DofSet(Components::NONE);

    /// Component `k` (1-6) is in the set.
    pub fn has(self, k: usize) -> bool {
        self.0.has(k)
    }

    /// The set is empty.
    pub fn is_empty(self) -> bool {
        self.0.is_empty()
    }

    /// The components of both sets.
    pub fn union(self, other: DofSet) -> DofSet {
        DofSet(Components(self.0.0 | other.0.0))
    }

    /// The components as 0-based DOF indices (0 = T1 ... 5 = R3), ascending.
    pub fn dofs(self) -> impl Iterator<Item = usize> {
        self.0.dofs()
    }

    /// Nastran component digits (e.g. 456 for R1-R3), 0 when empty.
    pub fn digits(self) -> u32 {
        (1..=6)
            .filter(|&k| self.has(k))
            .fold(0, |a, k| a * 10 + k as u32)
    }
}

impl From<Components> for DofSet {
    fn from(c: Components) -> Self {
        DofSet(c)
    }
}

impl PartialEq<Components> for DofSet {
    fn eq(&self, other: &Components) -> bool {
        self.0 == *other
    }
}

impl std::fmt::Display for DofSet {
    /// `123456` style; `0` for the empty set (as in a BDF field).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}
