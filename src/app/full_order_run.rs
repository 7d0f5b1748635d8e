//! Drivers of the full-order steady aeroelastic runs of a case (`flexrom trim CASE --structure full`): the
//! case's lattice, polars and air on the deck's corotational structure (`aeroelastic::full_order`), the
//! continuation of the clamped wing in the dynamic pressure, and the comparison of the ROM with the full order.
//! Tips, lift and root bending as in `app::aeroelastic_run` (the tips by [`tip_grids_in`]).

use crate::aeroelastic::full_order::{FullOrderAircraft, ModalBasis, RidingLattice};
use crate::aeroelastic::{AeroelasticError, CarriedSurface, Carrier};
use crate::app::aeroelastic_case::{AeroelasticCase, CaseError};
use crate::app::aeroelastic_run::tip_grids_in;
use crate::fe::structure::Structure;
use crate::math::Vec3;

/// The full-order aircraft of `case` on the structure `s` (its SPC set clamps it) with the `modes` lowest
/// clamped modes as the basis of the aerodynamic stiffness. Surfaces ride on the case's grids (by id, looked up
/// in the deck).
pub fn full_order_aircraft<'s, 'm>(
    case: &AeroelasticCase,
    s: &'s Structure<'m>,
    modes: usize,
) -> Result<FullOrderAircraft<'s, 'm>, CaseError> {
    let err = |source| CaseError::Model {
        path: case.path.clone(),
        source,
    };
    let mut carriers = vec![Carrier::Body; case.aero.geometry.surfaces.len()];
    for (names, ids) in &case.rides {
        let grids: Vec<usize> = ids
            .iter()
            .filter_map(|&id| s.model.grids.iter().position(|g| g.id.0 == id))
            .collect();
        if grids.is_empty() {
            return Err(err(AeroelasticError::Input(format!(
                "none of the grids {ids:?} for {names:?} is in the deck"
            ))));
        }
        for n in names {
            if let Some(k) = case
                .aero
                .geometry
                .surfaces
                .iter()
                .position(|x| &x.name == n)
            {
                carriers[k] = Carrier::Grids(grids.clone());
            }
        }
    }
    let surfaces = case
        .aero
        .geometry
        .surfaces
        .iter()
        .zip(carriers)
        .map(|(spec, carrier)| CarriedSurface {
            spec: spec.clone(),
            carrier,
        })
        .collect();
    let lattice = RidingLattice::new(s, surfaces, case.symmetry_plane).map_err(err)?;
    let basis = ModalBasis::lowest(s, modes).map_err(err)?;
    let settings = case.lattice_settings();
    let ac = FullOrderAircraft {
        structure: s,
        lattice,
        polars: case.aero.geometry.polars.clone(),
        air: case.air,
        settings,
        gravity_b: if case.gravity {
            Vec3::new(0.0, 0.0, -crate::flight::motion::STANDARD_GRAVITY)
        } else {
            Vec3::zeros()
        },
        basis,
    };
    ac.check().map_err(err)?;
    Ok(ac)
}

/// The case's tip grids as indices into the deck's grids (see [`tip_grids_in`]).
pub fn full_tip_grids(case: &AeroelasticCase, s: &Structure) -> Vec<usize> {
    let grids: Vec<(u32, f64)> = s.model.grids.iter().map(|g| (g.id.0, g.x.y)).collect();
    tip_grids_in(case, &grids)
}
