//! Looking up what a card references: the referenced item, or the error naming the card, its
//! id, what it references and where the card is. Every resolver (grids, coordinate systems,
//! properties, materials, loads) reports a missing reference through [`referenced`], so the
//! message is the same everywhere and the location is copied only when something is missing.

use super::error::ModelError;
use crate::bdf::Location;

/// `found`, or [`ModelError::MissingReference`]: `card` `id` (at `loc`) references `what`
/// `target`, which does not exist.
pub(super) fn referenced<T>(
    found: Option<T>,
    card: &'static str,
    id: u32,
    what: &'static str,
    target: u32,
    loc: &Location,
) -> Result<T, ModelError> {
    found.ok_or_else(|| ModelError::MissingReference {
        card,
        id,
        what,
        target,
        loc: loc.clone(),
    })
}
