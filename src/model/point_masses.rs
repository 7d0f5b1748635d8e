//! CONM2 resolution: the mass, its offset from the grid and its inertia about the mass centre in
//! basic components (from the card's CID system, or the basic-frame position with CID = -1), all
//! scaled by WTMASS.

use super::coords::{CoordSystem, coord_lookup};
use super::error::ModelError;
use super::grids::{GridPoint, lookup};
use super::ids::NodeIndex;
use crate::bdf::Deck;
use crate::math::{Mat3, Vec3};
use rustc_hash::FxHashMap;

/// A concentrated mass (CONM2), in the basic frame, kg and kg m^2.
#[derive(Debug, Clone)]
pub struct PointMass {
    pub id: u32,
    pub node: NodeIndex,
    pub mass: f64,
    /// Offset from the grid to the mass centre, basic components (m).
    pub offset: Vec3,
    /// Inertia tensor about the mass centre, basic components.
    pub inertia: Mat3,
}

/// The point masses of `deck`.
pub(super) fn resolve(
    deck: &Deck,
    grids: &[GridPoint],
    grid_index: &crate::model::IdIndex,
    coords: &FxHashMap<u32, CoordSystem>,
    wtmass: f64,
) -> Result<Vec<PointMass>, ModelError> {
    super::resolve_all(&deck.conm2s, |m| {
        let n = lookup(grid_index, "CONM2", m.id, "grid", m.g, &m.loc)?;
        let gx = grids[n.0].x;
        let x = Vec3::new(m.x[0], m.x[1], m.x[2]);
        let [i11, i21, i22, i31, i32, i33] = m.inertia;
        let local = Mat3::new(i11, -i21, -i31, -i21, i22, -i32, -i31, -i32, i33);
        let (offset, inertia) = match m.cid {
            -1 => (x - gx, local),
            cid => {
                let cs = coord_lookup(
                    coords,
                    "CONM2",
                    m.id,
                    "coordinate system",
                    cid as u32,
                    &m.loc,
                )?;
                let q = cs.basis_at(&gx);
                (q * x, q * local * q.transpose())
            }
        };
        if m.mass < 0.0 {
            return Err(ModelError::Invalid {
                card: "CONM2",
                id: m.id,
                msg: "negative mass".into(),
                loc: m.loc.clone(),
            });
        }
        Ok(PointMass {
            id: m.id,
            node: n,
            mass: m.mass * wtmass,
            offset,
            inertia: inertia * wtmass,
        })
    })
}
