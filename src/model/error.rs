//! Errors of the cross-referencing stage (Deck -> Model).

use crate::bdf::Location;

/// A model that is syntactically fine but inconsistent: every error names the card, its id
/// and where it is.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("{loc}: {card} {id} is defined twice (first at {first})")]
    Duplicate {
        card: &'static str,
        id: u32,
        loc: Location,
        first: Location,
    },
    #[error("{loc}: {card} {id} references {what} {target}, which does not exist")]
    MissingReference {
        card: &'static str,
        id: u32,
        what: &'static str,
        target: u32,
        loc: Location,
    },
    #[error("{loc}: {card} {id}: {msg}")]
    Invalid {
        card: &'static str,
        id: u32,
        msg: String,
        loc: Location,
    },
    #[error("{loc}: coordinate system {id} cannot be resolved: {msg}")]
    Coordinate { id: u32, msg: String, loc: Location },
    #[error("subcase {subcase}: {msg}")]
    Subcase { subcase: u32, msg: String },
    #[error("load set {sid}: {msg}")]
    LoadSet { sid: u32, msg: String },
    #[error("constraint set {sid}: {msg}")]
    SpcSet { sid: u32, msg: String },
}
