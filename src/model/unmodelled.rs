//! The structural cards of a deck that flexrom reads past and does not model: elements other than
//! beams and bars, their properties and materials, scalar and other mass elements, rigid elements other
//! than RBE2/RBAR/RBAR1. An analysis leaves their stiffness and mass out, so every analysis command
//! names them before it starts, and a mechanism or singular stiffness names them as the likely cause.

use std::collections::BTreeMap;

/// Unsupported cards that would add stiffness, mass or a constraint to the structure.
const STRUCTURAL: &[&str] = &[
    // elements
    "CQUAD4", "CQUAD8", "CQUADR", "CQUAD", "CTRIA3", "CTRIA6", "CTRIAR", "CSHEAR", "CROD", "CONROD",
    "CTUBE", "CBUSH", "CBUSH1D", "CGAP", "CBEND", "CBEAM3", "CVISC", "CELAS1", "CELAS2", "CELAS3",
    "CELAS4", "CDAMP1", "CDAMP2", "CDAMP3", "CDAMP4", "CTETRA", "CPENTA", "CHEXA", "CPYRAM",
    "CWELD", "CFAST", "CSEAM", "CTRAX3", "CQUADX", "CTRIAX", "CTRIAX6",
    // mass elements
    "CONM1", "CMASS1", "CMASS2", "CMASS3", "CMASS4", "PMASS", // properties
    "PSHELL", "PCOMP", "PCOMPG", "PSHEAR", "PROD", "PTUBE", "PBUSH", "PBUSH1D", "PGAP", "PBEND",
    "PBEAM3", "PBCOMP", "PVISC", "PELAS", "PDAMP", "PSOLID", "PWELD", "PFAST", "PLSOLID",
    // materials
    "MAT2", "MAT3", "MAT4", "MAT5", "MAT8", "MAT9", "MAT10", "MATS1", "MATT1",
    // rigid elements and constraints between grids
    "RBE1", "RBE3", "RROD", "RSPLINE", "RJOINT",
];

/// True when `card` (upper case) is a structural card flexrom does not model.
pub fn is_unmodelled_structure(card: &str) -> bool {
    STRUCTURAL.contains(&card)
}

/// The structural cards of `unsupported` (card name -> count), as "CQUAD4 (2), PSHELL (1)"; None when
/// there are none.
pub fn summary(unsupported: &BTreeMap<String, usize>) -> Option<String> {
    let list: Vec<String> = unsupported
        .iter()
        .filter(|(name, _)| is_unmodelled_structure(name))
        .map(|(name, n)| format!("{name} ({n})"))
        .collect();
    (!list.is_empty()).then(|| list.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shells_are_named_and_aerodynamic_cards_are_not() {
        let counts: BTreeMap<String, usize> =
            [("CQUAD4", 2), ("PSHELL", 1), ("CAERO1", 3), ("DEQATN", 1)]
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect();
        assert_eq!(summary(&counts).as_deref(), Some("CQUAD4 (2), PSHELL (1)"));
        assert_eq!(summary(&BTreeMap::new()), None);
    }
}
