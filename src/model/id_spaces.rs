//! Id spaces as Nastran has them. Beam and rigid elements (CBEAM, CBAR, RBE2, RBAR, RBAR1) share
//! one element id space; mass elements (CONM2; CONM1 and CMASS* are not modelled) have their
//! own, and a mass sharing an id with an element is reported, not refused (MSC Nastran accepts
//! it). Property, material, coordinate-system, set and grid ids are each their own space and are
//! checked where they are resolved. Also here: grid references of unsupported element cards,
//! checked so that a deck whose shells or solids point at missing grids says so.

use super::{ModelError, check_unique};
use crate::bdf::{Deck, Issue, Location, RawCard, Scope};

/// Element ids: unique among beams and rigid elements, unique among masses; a mass with the id
/// of an element is an [`Issue`] of scope [`Scope::Reading`].
pub(crate) fn check_elements(deck: &Deck, issues: &mut Vec<Issue>) -> Result<(), ModelError> {
    let elements = check_unique(
        "element",
        deck.beams
            .iter()
            .map(|b| (b.id, &b.loc))
            .chain(deck.rbe2s.iter().map(|r| (r.id, &r.loc)))
            .chain(deck.rbars.iter().map(|r| (r.id, &r.loc))),
    )?;
    check_unique("CONM2", deck.conm2s.iter().map(|m| (m.id, &m.loc)))?;
    let element_loc = |i: usize| -> &Location {
        let nb = deck.beams.len();
        let nr = deck.rbe2s.len();
        if i < nb {
            &deck.beams[i].loc
        } else if i < nb + nr {
            &deck.rbe2s[i - nb].loc
        } else {
            &deck.rbars[i - nb - nr].loc
        }
    };
    for m in &deck.conm2s {
        if let Some(i) = elements.get(m.id) {
            issues.push(Issue::at(
                m.loc.clone(),
                Some("CONM2"),
                Scope::Reading,
                format!(
                    "id {} is also the id of the element at {} (mass elements have their own \
                     id space here, as in MSC Nastran)",
                    m.id,
                    element_loc(i)
                ),
            ));
        }
    }
    Ok(())
}

/// Data fields (1-based) holding grid ids in unsupported element cards of fixed layout. Cards
/// whose points may be scalar points (CELAS*, CDAMP*, CMASS*) are left out.
fn grid_fields(card: &str) -> &'static [usize] {
    match card {
        "CQUAD4" | "CQUADR" | "CSHEAR" => &[3, 4, 5, 6],
        "CTRIA3" | "CTRIAR" => &[3, 4, 5],
        "CQUAD8" => &[3, 4, 5, 6, 7, 8, 9, 10],
        "CTRIA6" => &[3, 4, 5, 6, 7, 8],
        "CROD" | "CTUBE" | "CBUSH" | "CGAP" | "CBEND" | "CVISC" => &[3, 4],
        "CONROD" | "PLOTEL" => &[2, 3],
        "CONM1" => &[2],
        "CTETRA" => &[3, 4, 5, 6, 7, 8, 9, 10, 11, 12],
        "CPENTA" => &[3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17],
        "CHEXA" => &[
            3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22,
        ],
        _ => &[],
    }
}

/// Unsupported element cards that reference grids the deck does not define: one
/// [`Scope::Analysis`] issue per card (Nastran would refuse the deck).
pub(crate) fn check_unsupported_grids(
    unsupported: &[RawCard],
    grid_index: &crate::model::IdIndex,
    issues: &mut Vec<Issue>,
) {
    for c in unsupported {
        let missing: Vec<u32> = grid_fields(&c.name)
            .iter()
            .filter_map(|&i| c.fields.get(i - 1))
            .filter_map(|t| t.parse::<u32>().ok())
            .filter(|&g| g != 0 && !grid_index.contains(g))
            .collect();
        if !missing.is_empty() {
            issues.push(Issue::at(
                c.loc.clone(),
                Some(&c.name),
                Scope::Analysis,
                format!(
                    "{} {} references grid(s) {missing:?}, which do not exist",
                    c.name,
                    c.fields.first().map(String::as_str).unwrap_or("")
                ),
            ));
        }
    }
}
