//! RBE2, RBAR and RBAR1 resolution: the independent grid and the dependent grids with their
//! dependent components. An RBAR whose independent components are split over both grids is
//! refused.

use super::dof_set::DofSet;
use super::error::ModelError;
use super::grids::lookup;
use super::ids::NodeIndex;
use crate::bdf::{Components, Deck};

/// A rigid element: the listed components of the dependent grids follow the independent grid
/// rigidly (RBE2, RBAR, RBAR1).
#[derive(Debug, Clone)]
pub struct RigidLink {
    pub id: u32,
    pub card: &'static str,
    pub independent: NodeIndex,
    /// Dependent grids and their dependent components.
    pub dependent: Vec<(NodeIndex, DofSet)>,
    /// Components are in the basic frame (RBAR1) rather than the dependent grid's CD frame.
    pub components_in_basic: bool,
}

/// The rigid elements of `deck`: RBE2s, then RBARs and RBAR1s.
pub(super) fn resolve(
    deck: &Deck,
    grid_index: &crate::model::IdIndex,
) -> Result<Vec<RigidLink>, ModelError> {
    let mut rigid = Vec::new();
    for r in &deck.rbe2s {
        let indep = lookup(
            grid_index,
            "RBE2",
            r.id,
            "independent grid (GN)",
            r.gn,
            &r.loc,
        )?;
        let mut dep = Vec::with_capacity(r.gm.len());
        for &g in &r.gm {
            dep.push((
                lookup(grid_index, "RBE2", r.id, "dependent grid (GM)", g, &r.loc)?,
                r.cm.into(),
            ));
        }
        rigid.push(RigidLink {
            id: r.id,
            card: "RBE2",
            independent: indep,
            dependent: dep,
            components_in_basic: false,
        });
    }
    for r in &deck.rbars {
        let card = if r.rbar1 { "RBAR1" } else { "RBAR" };
        let a = lookup(grid_index, card, r.id, "grid (GA)", r.ga, &r.loc)?;
        let b = lookup(grid_index, card, r.id, "grid (GB)", r.gb, &r.loc)?;
        let (indep, dep) = if r.cna == Components::ALL && r.cma.is_empty() {
            (a, (b, r.cmb.into()))
        } else if r.cnb == Components::ALL && r.cmb.is_empty() {
            (b, (a, r.cma.into()))
        } else {
            return Err(ModelError::Invalid {
                card,
                id: r.id,
                msg: format!(
                    "independent components split over both grids (CNA={}, CNB={}) are not supported",
                    r.cna, r.cnb
                ),
                loc: r.loc.clone(),
            });
        };
        rigid.push(RigidLink {
            id: r.id,
            card,
            independent: indep,
            dependent: vec![dep],
            components_in_basic: r.rbar1,
        });
    }
    Ok(rigid)
}
