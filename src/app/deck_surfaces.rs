//! The lattice surfaces of a deck's aerodynamic model: which CAERO1 panels make one surface (each its own, or
//! several joined by a case's `[[deck_surface]]` table) and what a case adds to them that CAERO1 cannot say
//! (camber line, polar), and the rigid-bar riding of each surface (`app::aero_case_deck` writes the lattice).

use crate::app::aero_case_deck::{DeckAeroError, surface_name};
use crate::app::aeroelastic_case::Ride;
use crate::model::aero_deck::AeroModel;

/// What a case adds to some of a deck's surfaces that CAERO1 cannot say (the case's `[[deck_surface]]` tables): a
/// camber line and a viscous polar, files relative to the case's folder, written into those surfaces' tables of the
/// lattice case ([`lattice_case_toml_with`]) and read there like a TOML lattice's.
#[derive(Debug, Clone, Default)]
pub struct DeckAirfoil {
    /// The surfaces (`caero<EID>`).
    pub surfaces: Vec<String>,
    /// The camber line file (Selig order), relative to the case's folder.
    pub camber_file: Option<std::path::PathBuf>,
    /// The viscous polar file (CSV), relative to the case's folder.
    pub polar_file: Option<std::path::PathBuf>,
    /// Join the surfaces into one lattice surface named after the first (`join = true`): consecutive CAERO1
    /// cards in the listed order, each starting on the previous one's outboard edge (points 1 and 2 on its
    /// points 4 and 3), with the same chordwise divisions and all-moving AESURF. The outboard edge of one and the
    /// inboard edge of the next are then one lattice station (as a TOML surface's segments share their stations),
    /// not two coincident edges of two surfaces.
    pub join: bool,
}

/// The lattice surfaces of a deck: panel indices per surface, in input order, each panel its own surface unless a
/// `join` of `airfoils` makes several one (see [`DeckAirfoil::join`]); the surface is named after its first panel.
pub fn surface_groups(
    aero: &AeroModel,
    airfoils: &[DeckAirfoil],
) -> Result<Vec<Vec<usize>>, DeckAeroError> {
    let mut group_of: Vec<usize> = (0..aero.panels.len()).collect();
    let index = |n: &String| aero.panels.iter().position(|p| &surface_name(p) == n);
    for (entry, a) in airfoils.iter().enumerate().filter(|(_, a)| a.join) {
        let err = |msg: String| DeckAeroError::Join { entry, msg };
        let ks: Vec<usize> = a
            .surfaces
            .iter()
            .map(|n| {
                index(n).ok_or(DeckAeroError::Surface {
                    entry,
                    name: n.clone(),
                })
            })
            .collect::<Result<_, _>>()?;
        for w in ks.windows(2) {
            let (pa, pb) = (&aero.panels[w[0]], &aero.panels[w[1]]);
            let (na, nb) = (surface_name(pa), surface_name(pb));
            if w[1] != w[0] + 1 {
                return Err(err(format!(
                    "{nb} is not the CAERO1 card after {na}: joined panels are consecutive cards"
                )));
            }
            if group_of[w[0]] != w[0] || group_of[w[1]] != w[1] {
                return Err(err(format!("{na} or {nb} is already joined")));
            }
            let chord = (pa.corners[1] - pa.corners[0]).norm().max(1e-300);
            let gap = (pb.corners[0] - pa.corners[3])
                .norm()
                .max((pb.corners[1] - pa.corners[2]).norm());
            if gap > 1e-9 * chord {
                return Err(err(format!(
                    "{nb} does not start on {na}'s outboard edge (points 1 and 2 {gap:e} m from its points 4 and 3)"
                )));
            }
            if pa.chord_fractions != pb.chord_fractions {
                return Err(err(format!(
                    "{na} and {nb} have different chordwise divisions"
                )));
            }
            let id = |k: usize| aero.all_moving_control(k).map(|c| c.id);
            if id(w[0]) != id(w[1]) {
                return Err(err(format!(
                    "{na} and {nb} are not moved by the same AESURF"
                )));
            }
        }
        for &k in ks.iter().skip(1) {
            group_of[k] = ks[0];
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (k, &g) in group_of.iter().enumerate() {
        if g == k {
            groups.push(vec![k]);
        } else {
            groups
                .iter_mut()
                .find(|v| v[0] == g)
                .expect("a group starts before its members")
                .push(k);
        }
    }
    Ok(groups)
}

/// [`deck_rides`] of the lattice surfaces `groups` ([`surface_groups`]): a joined surface rides the grids of all
/// its panels' splines (each once, in order of appearance).
pub fn rides_of(aero: &AeroModel, groups: &[Vec<usize>]) -> Vec<Ride> {
    let riding = aero.riding_grids();
    groups
        .iter()
        .filter_map(|g| {
            let mut ids: Vec<u32> = Vec::new();
            for id in g.iter().flat_map(|&k| riding[k].iter()) {
                if !ids.contains(id) {
                    ids.push(*id);
                }
            }
            (!ids.is_empty()).then(|| (vec![surface_name(&aero.panels[g[0]])], ids))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::aero_case::AeroCase;
    use crate::app::aero_case_deck::{DeckFlow, lattice_case_toml_with};
    use crate::model::Model;
    use std::path::Path;

    use crate::app::aero_case_deck::TEST_DECK as DECK;

    #[test]
    fn joined_panels_are_one_surface_sharing_their_station() {
        // CAERO1 2000 moved onto 1000's outboard edge: y = 1 to 2
        let deck = DECK.replace("+,2.,0.,0.,1.,2.,1.,0.,1.", "+,-0.5,1.,0.,1.,-0.5,2.,0.,1.");
        let build = |joined: bool| {
            let d = crate::bdf::parse_str(&deck, "t.bdf").unwrap();
            let model = Model::from_deck(&d).unwrap();
            let aero = AeroModel::from_deck(&d, &model).unwrap().unwrap();
            let a = DeckAirfoil {
                surfaces: vec!["caero1000".into(), "caero2000".into()],
                join: joined,
                ..Default::default()
            };
            (surface_groups(&aero, std::slice::from_ref(&a)), aero, a)
        };
        let (groups, aero, a) = build(true);
        assert_eq!(groups.unwrap(), vec![vec![0, 1]]);
        let flow = DeckFlow {
            speed_m_s: 10.0,
            density_kg_m3: 1.2,
            alpha_deg: 0.0,
        };
        let t = lattice_case_toml_with(&aero, &flow, "t", &[a]).unwrap();
        assert_eq!(t.matches("[[surface]]").count(), 1, "{t}");
        assert!(t.contains("panels_span = [2, 2]"), "{t}");
        assert!(
            t.contains("leading_edge_m = [[-0.5, 0.0, 0.0], [-0.5, 1.0, 0.0], [-0.5, 2.0, 0.0]]"),
            "{t}"
        );
        let c = AeroCase::from_toml(&t, Path::new("."), "t").unwrap();
        assert_eq!(c.geometry.surfaces[0].grid(0.0).n_span, 4);
        assert_eq!(build(false).0.unwrap(), vec![vec![0], vec![1]]);
        // not on the previous panel's edge: refused by name
        let d = crate::bdf::parse_str(DECK, "t.bdf").unwrap();
        let model = Model::from_deck(&d).unwrap();
        let aero = AeroModel::from_deck(&d, &model).unwrap().unwrap();
        let a = DeckAirfoil {
            surfaces: vec!["caero1000".into(), "caero2000".into()],
            join: true,
            ..Default::default()
        };
        let e = surface_groups(&aero, &[a]).unwrap_err().to_string();
        assert!(
            e.contains("deck_surface[0]: join: caero2000 does not start on caero1000's"),
            "{e}"
        );
    }
}
