//! GRID resolution: positions in the basic frame, displacement bases, the dense index of every
//! grid id, and the lookup of a referenced grid that every element resolver shares.

use super::coords::CoordSystem;
use super::dof_set::DofSet;
use super::error::ModelError;
use super::ids::{GridId, NodeIndex};
use crate::bdf::{Deck, Location};
use crate::math::{Mat3, Vec3};
use std::collections::HashMap;

/// A grid point.
#[derive(Debug, Clone)]
pub struct GridPoint {
    pub id: GridId,
    /// Position in the basic frame (m).
    pub x: Vec3,
    /// Displacement basis: columns are the CD system's axes at this grid, in basic components.
    pub cd_basis: Mat3,
    /// CD system id (0 = basic).
    pub cd: u32,
    /// Permanent single-point constraints (in the CD frame).
    pub ps: DofSet,
}

/// The grids of `deck` at their basic-frame `positions` (same order), each with its CD basis,
/// and the index of every grid id.
pub(super) fn resolve(
    deck: &Deck,
    coords: &HashMap<u32, CoordSystem>,
    positions: &[Vec3],
) -> Result<(Vec<GridPoint>, HashMap<GridId, NodeIndex>), ModelError> {
    let mut grids = Vec::with_capacity(deck.grids.len());
    let mut grid_index = HashMap::with_capacity(deck.grids.len());
    for (i, g) in deck.grids.iter().enumerate() {
        let cs = coords.get(&g.cd).ok_or(ModelError::MissingReference {
            card: "GRID",
            id: g.id,
            what: "coordinate system (CD)",
            target: g.cd,
            loc: g.loc.clone(),
        })?;
        let x = positions[i];
        grids.push(GridPoint {
            id: GridId(g.id),
            x,
            cd_basis: cs.basis_at(&x),
            cd: g.cd,
            ps: g.ps.into(),
        });
        grid_index.insert(GridId(g.id), NodeIndex(i));
    }
    Ok((grids, grid_index))
}

/// The index of grid `g` that `card` `id` references as `what`, or the missing-reference error.
pub(super) fn lookup(
    grid_index: &HashMap<GridId, NodeIndex>,
    card: &'static str,
    id: u32,
    what: &'static str,
    g: u32,
    loc: &Location,
) -> Result<NodeIndex, ModelError> {
    grid_index
        .get(&GridId(g))
        .copied()
        .ok_or(ModelError::MissingReference {
            card,
            id,
            what,
            target: g,
            loc: loc.clone(),
        })
}
