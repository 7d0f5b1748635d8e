//! A modal disturbance on the full-order structure: the modal coordinates of a reduced-order model built on the
//! same deck (its linear mode shapes `Phi`, mass-normalized clamped modes) as a field over the structure's free
//! DOFs, so that a ROM flight and a full-order flight can start from the same physical disturbance.
//!
//! The ROM's field rows hold every grid's translation [m] and rotation vector [rad] in the basic frame per unit
//! modal coordinate; the structure's free DOFs hold translations and spatial rotations in each grid's DOF frame
//! ([`crate::fe::dof_map::DofMap::scatter`] turns the one into the other; grids carried by rigid elements and
//! fixed components have no DOFs of their own and are dropped). Grids are matched by id and must be where the
//! ROM has them.

use crate::aeroelastic::AeroelasticError;
use crate::fe::structure::Structure;
use crate::math::Vec3;
use crate::model::NodeIndex;
use crate::rom::model::ReducedModel;
use std::collections::HashMap;

/// Distance beyond which a grid of the deck is not the ROM's grid of the same id, relative to the structure's
/// size (its farthest grid from the origin, at least 1 m): the ROM stores the deck's positions as read, so a
/// grid of the same deck is within rounding.
const POSITION_TOLERANCE: f64 = 1e-9;

/// The linear field `Phi q` of the ROM `rom` over the free DOFs of the structure `s` (translations [m] and
/// rotations [rad] in the grids' DOF frames per the units of `q`; rates `Phi qdot` [m/s, rad/s] alike). `q` holds
/// at most one value per ROM mode (missing ones are zero). Errors: more values than modes, a grid of `s` with
/// free DOFs that the ROM does not have, or has elsewhere (another deck).
pub fn modal_field(
    s: &Structure,
    rom: &ReducedModel,
    q: &[f64],
) -> Result<Vec<f64>, AeroelasticError> {
    let m = rom.m();
    if q.len() > m {
        return Err(AeroelasticError::Input(format!(
            "{} modal coordinates for the ROM's {m} modes",
            q.len()
        )));
    }
    let rom_grid: HashMap<u32, usize> = rom
        .grids
        .iter()
        .enumerate()
        .map(|(k, g)| (g.id, k))
        .collect();
    let size = s.model.grids.iter().map(|g| g.x.norm()).fold(1.0, f64::max);
    let dofs = s.dofs();
    let mut x = vec![0.0; s.n_free()];
    for (g, grid) in s.model.grids.iter().enumerate() {
        if !dofs.has_free(NodeIndex(g)) {
            continue;
        }
        let k = *rom_grid.get(&grid.id.0).ok_or_else(|| {
            AeroelasticError::Input(format!(
                "grid {} of the structure is not in the ROM: its mode shapes are of another deck",
                grid.id.0
            ))
        })?;
        let at = Vec3::from(rom.grids[k].x);
        if (at - grid.x).norm() > POSITION_TOLERANCE * size {
            return Err(AeroelasticError::Input(format!(
                "grid {} is at {:?} m in the deck and at {:?} m in the ROM: its mode shapes are of another deck",
                grid.id.0, grid.x, rom.grids[k].x
            )));
        }
        let row = |r: usize| -> f64 { (0..q.len()).map(|j| rom.phi.at(6 * k + r, j) * q[j]).sum() };
        let u = Vec3::new(row(0), row(1), row(2));
        let w = Vec3::new(row(3), row(4), row(5));
        dofs.scatter(NodeIndex(g), [u, w], &mut x);
    }
    Ok(x)
}
