//! The aeroelastic analyses a deck asks for, cross-referenced: the subcases' `FMETHOD =` (FLUTTER with its
//! FLFACT densities, Mach numbers and velocities, checked against MKAERO1) and `TRIM =` (the TRIM card's fixed
//! variables against the AESTAT and AESURF labels), resolved into what flexrom runs: flutter sweeps at given air
//! densities [kg/m^3] and speeds [m/s], and the clamped static aeroelastic solution at a speed [m/s] and angle of
//! attack [rad]. What flexrom cannot run is refused by name (the card, its id, where it is and why): a Mach number
//! above 0, a K-method flutter solution, a free trim variable of a clamped deck, a nonzero rate or acceleration.

use crate::bdf::cards::{Aero, Flfact, FlutterMethod, TrimVariable};
use crate::bdf::{Deck, Location};

/// Why a deck's analysis request cannot be run.
#[derive(Debug, thiserror::Error)]
pub enum AeroRequestError {
    /// A request card (or one it references) asks for what flexrom does not do, or is inconsistent.
    #[error("{loc}: {card}: {msg}")]
    Refused {
        /// Where the card is.
        loc: Location,
        /// The card and its id (`FLUTTER 30`, `MKAERO1`).
        card: String,
        /// Why.
        msg: String,
    },
    /// The deck has no request of that kind, or the case control is incomplete.
    #[error("{0}")]
    NoRequest(String),
}

pub(crate) fn refused(loc: &Location, card: String, msg: String) -> AeroRequestError {
    AeroRequestError::Refused {
        loc: loc.clone(),
        card,
        msg,
    }
}

/// One density of a flutter request with its speeds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FlutterRun {
    /// Density ratio to AERO RHOREF (the FLFACT value).
    pub density_ratio: f64,
    /// Air density [kg/m^3].
    pub density_kg_m3: f64,
    /// Speeds [m/s] in the FLFACT's order (their magnitudes: a negative velocity asks Nastran for eigenvectors).
    pub velocities_m_s: Vec<f64>,
}

/// A subcase's flutter request.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FlutterRequest {
    /// The subcase (1 for a deck without SUBCASE).
    pub subcase: u32,
    /// The FLUTTER card's id.
    pub flutter_id: u32,
    /// PK or PKNL.
    pub method: FlutterMethod,
    /// The densities, each with its speeds.
    pub runs: Vec<FlutterRun>,
    /// Reference chord [m] (AERO REFC): the reduced frequency k = omega REFC / (2 V).
    pub reference_chord_m: f64,
    /// The FLUTTER card.
    pub loc: Location,
}

/// A subcase's static aeroelastic trim of a clamped deck.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TrimRequest {
    /// The subcase.
    pub subcase: u32,
    /// The TRIM card's id.
    pub trim_id: u32,
    /// Dynamic pressure [Pa] (TRIM Q).
    pub q_pa: f64,
    /// Air density [kg/m^3] (AERO RHOREF).
    pub density_kg_m3: f64,
    /// Speed [m/s]: sqrt(2 Q / RHOREF).
    pub speed_m_s: f64,
    /// Angle of attack [rad] (ANGLEA; 0 when the deck has no ANGLEA).
    pub alpha_rad: f64,
    /// The fixed variables as the card gives them.
    pub fixed: Vec<TrimVariable>,
    /// The TRIM card.
    pub loc: Location,
}

/// The deck's AERO card (the densities' reference), or the refusal of `card` that needs it.
pub(crate) fn aero_card<'d>(
    deck: &'d Deck,
    loc: &Location,
    card: String,
) -> Result<&'d Aero, AeroRequestError> {
    deck.aero.aero.first().ok_or_else(|| {
        refused(
            loc,
            card,
            "needs the air density of an AERO card (RHOREF), and the deck has none".into(),
        )
    })
}

fn flfact<'d>(
    deck: &'d Deck,
    id: u32,
    field: &str,
    loc: &Location,
    card: &str,
) -> Result<&'d Flfact, AeroRequestError> {
    deck.aero
        .requests
        .flfact
        .iter()
        .find(|f| f.id == id)
        .ok_or_else(|| {
            refused(
                loc,
                card.into(),
                format!("{field} = {id}: no FLFACT {id} in the deck"),
            )
        })
}

/// The deck's subcases that request an analysis (`pick` gives the request's card id, `TRIM = 1`: 1) with that id;
/// none when no subcase asks, which is an error when the executive's `SOL sol` is that analysis (`request` names
/// the case-control entry, `card` the bulk card it selects).
pub(crate) fn requesting(
    deck: &Deck,
    pick: impl Fn(&crate::bdf::case_control::Subcase) -> Option<u32>,
    sol: u32,
    request: &str,
    card: &str,
) -> Result<Vec<(crate::bdf::case_control::Subcase, u32)>, AeroRequestError> {
    let cc = &deck.case_control;
    let subcases: Vec<_> = cc
        .effective_subcases()
        .into_iter()
        .filter_map(|s| pick(&s).map(|id| (s, id)))
        .collect();
    if subcases.is_empty() && cc.sol_number() == Some(sol) {
        return Err(AeroRequestError::NoRequest(format!(
            "SOL {sol} without {request} = in the case control: no {card} card is selected"
        )));
    }
    Ok(subcases)
}

/// The flutter requests of the deck's subcases (`FMETHOD =`); none when no subcase asks for one (a SOL 145 deck
/// without FMETHOD is an error).
pub fn flutter_requests(deck: &Deck) -> Result<Vec<FlutterRequest>, AeroRequestError> {
    let mut out = Vec::new();
    for (s, id) in requesting(deck, |s| s.fmethod, 145, "FMETHOD", "FLUTTER")? {
        let f = deck
            .aero
            .requests
            .flutter
            .iter()
            .find(|f| f.id == id)
            .ok_or_else(|| {
                AeroRequestError::NoRequest(format!(
                    "subcase {}: FMETHOD = {id}, and the deck has no FLUTTER {id}",
                    s.id
                ))
            })?;
        let name = format!("FLUTTER {}", f.id);
        match f.method {
            FlutterMethod::Pk | FlutterMethod::Pknl => {}
            FlutterMethod::K | FlutterMethod::Ke => {
                return Err(refused(
                    &f.loc,
                    name,
                    format!(
                        "METHOD {}: the K methods' artificial structural damping at given reduced frequencies has \
                         no counterpart in flexrom's roots about the equilibrium at each speed: use PK or PKNL",
                        f.method.name()
                    ),
                ));
            }
            FlutterMethod::Pks | FlutterMethod::Pknls => {
                return Err(refused(
                    &f.loc,
                    name,
                    format!(
                        "METHOD {}: the sweep variants are not run by flexrom: use PK or PKNL",
                        f.method.name()
                    ),
                ));
            }
        }
        let aero = aero_card(deck, &f.loc, name.clone())?;
        let dens = flfact(deck, f.dens, "DENS", &f.loc, &name)?;
        let mach = flfact(deck, f.mach, "MACH", &f.loc, &name)?;
        let vel = flfact(deck, f.rfreq, "RFREQ", &f.loc, &name)?;
        if let Some(m) = mach.values.iter().find(|&&m| m != 0.0) {
            return Err(refused(
                &mach.loc,
                format!("FLFACT {}", mach.id),
                format!(
                    "Mach {m} (the MACH list of {name}): flexrom's vortex lattice is incompressible, Mach 0 only"
                ),
            ));
        }
        if let Some(mk) = deck
            .aero
            .requests
            .mkaero1
            .iter()
            .find(|mk| mk.machs.iter().any(|&m| m != 0.0))
        {
            return Err(refused(
                &mk.loc,
                "MKAERO1".into(),
                format!(
                    "Mach numbers {:?} for {name}: flexrom's vortex lattice is incompressible, Mach 0 only",
                    mk.machs
                ),
            ));
        }
        for (card, list) in [(dens, "density ratio"), (vel, "velocity")] {
            if let Some(v) = card.values.iter().find(|v| !(v.abs() > 0.0)) {
                return Err(refused(
                    &card.loc,
                    format!("FLFACT {}", card.id),
                    format!("{list} {v} of {name}: must be nonzero"),
                ));
            }
        }
        if dens.values.iter().any(|&d| d < 0.0) {
            return Err(refused(
                &dens.loc,
                format!("FLFACT {}", dens.id),
                format!("the density ratios of {name} must be positive"),
            ));
        }
        let speeds: Vec<f64> = vel.values.iter().map(|v| v.abs()).collect();
        let mut runs: Vec<FlutterRun> = Vec::new();
        let mut add =
            |ratio: f64, v: &[f64]| match runs.iter_mut().find(|r| r.density_ratio == ratio) {
                Some(r) => r.velocities_m_s.extend_from_slice(v),
                None => runs.push(FlutterRun {
                    density_ratio: ratio,
                    density_kg_m3: ratio * aero.rhoref,
                    velocities_m_s: v.to_vec(),
                }),
            };
        if f.method == FlutterMethod::Pk {
            for &d in &dens.values {
                add(d, &speeds);
            }
        } else {
            let n = dens.values.len();
            if mach.values.len() != n || speeds.len() != n {
                return Err(refused(
                    &f.loc,
                    name,
                    format!(
                        "METHOD PKNL pairs the i-th density, Mach number and velocity: FLFACT {} has {n} values, \
                         FLFACT {} {} and FLFACT {} {}",
                        dens.id,
                        mach.id,
                        mach.values.len(),
                        vel.id,
                        speeds.len()
                    ),
                ));
            }
            for (d, v) in dens.values.iter().zip(&speeds) {
                add(*d, std::slice::from_ref(v));
            }
        }
        out.push(FlutterRequest {
            subcase: s.id,
            flutter_id: f.id,
            method: f.method,
            runs,
            reference_chord_m: aero.refc,
            loc: f.loc.clone(),
        });
    }
    Ok(out)
}

/// The rigid-body trim variables whose value a clamped wing in the tunnel has as zero.
const ZERO_ON_A_CLAMPED_WING: &[&str] = &[
    "SIDES", "ROLL", "PITCH", "YAW", "URDD1", "URDD2", "URDD3", "URDD4", "URDD5", "URDD6",
];

/// The static aeroelastic trims of the deck's subcases (`TRIM =`), for a clamped deck (no SUPORT): every trim
/// variable fixed, ANGLEA the tunnel's angle of attack, the rates, sideslip and accelerations zero (a clamped wing
/// has none), the AESURF deflections zero (the deck's lattice has no hinged boxes), Mach 0, AEQR 1 (the elastic
/// wing). None when no subcase asks for a trim (a SOL 144 deck without TRIM = is an error).
pub fn trim_requests(deck: &Deck) -> Result<Vec<TrimRequest>, AeroRequestError> {
    let req = &deck.aero.requests;
    let mut out = Vec::new();
    for (s, id) in requesting(deck, |s| s.trim, 144, "TRIM", "TRIM")? {
        let t = req.trim.iter().find(|t| t.id == id).ok_or_else(|| {
            AeroRequestError::NoRequest(format!(
                "subcase {}: TRIM = {id}, and the deck has no TRIM {id}",
                s.id
            ))
        })?;
        let name = format!("TRIM {}", t.id);
        let no = |msg: String| Err(refused(&t.loc, name.clone(), msg));
        for card in ["SUPORT", "SUPORT1"] {
            if deck.card_counts.contains_key(card) {
                return no(format!(
                    "the deck has {card}: the free aircraft's trim is not built from a deck; trim it from a case \
                     TOML (flexrom trim CASE.toml, its [trim] table)"
                ));
            }
        }
        if let Some(l) = s.load {
            return no(format!(
                "subcase {} selects LOAD = {l}: the deck's trim adds no applied load to the aerodynamic one",
                s.id
            ));
        }
        if t.mach != 0.0 {
            return no(format!(
                "MACH {}: flexrom's vortex lattice is incompressible, Mach 0 only",
                t.mach
            ));
        }
        if t.aeqr != 1.0 {
            return no(format!(
                "AEQR {}: flexrom solves the elastic wing (AEQR = 1) only",
                t.aeqr
            ));
        }
        let aero = aero_card(deck, &t.loc, name.clone())?;
        let surfaces: Vec<&str> = deck.aero.aesurf.iter().map(|a| a.label.as_str()).collect();
        let states: Vec<&str> = req.aestat.iter().map(|a| a.label.as_str()).collect();
        let mut alpha_rad = 0.0;
        for v in &t.fixed {
            let l = v.label.as_str();
            if surfaces.contains(&l) {
                if v.value != 0.0 {
                    return no(format!(
                        "{l} = {}: the deflection of an AESURF is not laid into the deck's lattice (its boxes do \
                         not turn); only 0 is run",
                        v.value
                    ));
                }
            } else if !states.contains(&l) {
                return no(format!(
                    "{l}: neither an AESTAT nor an AESURF label of the deck"
                ));
            } else if l == "ANGLEA" {
                alpha_rad = v.value;
            } else if ZERO_ON_A_CLAMPED_WING.contains(&l) {
                if v.value != 0.0 {
                    return no(format!(
                        "{l} = {}: a clamped deck (no SUPORT) has no rigid-body rate, sideslip or acceleration; \
                         only 0 is run",
                        v.value
                    ));
                }
            } else {
                return no(format!(
                    "{l}: a user trim variable (AESTAT) flexrom cannot map onto its static aeroelastic solve"
                ));
            }
        }
        for l in states.iter().chain(&surfaces) {
            if !t.fixed.iter().any(|v| v.label == *l) {
                return no(format!(
                    "{l} is free: a clamped deck (no SUPORT) has no trim equation to find it; fix it on the TRIM card"
                ));
            }
        }
        out.push(TrimRequest {
            subcase: s.id,
            trim_id: t.id,
            q_pa: t.q_pa,
            density_kg_m3: aero.rhoref,
            speed_m_s: (2.0 * t.q_pa / aero.rhoref).sqrt(),
            alpha_rad,
            fixed: t.fixed.clone(),
            loc: t.loc.clone(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BULK: &str = "AERO,0,,1.0,0.5\nAESTAT,1,ANGLEA\nAESTAT,2,URDD3\n";

    fn deck(case: &str, bulk: &str) -> Deck {
        crate::bdf::parse_str(
            &format!("{case}\nCEND\n{case}\nBEGIN BULK\n{BULK}{bulk}ENDDATA\n"),
            "requests.bdf",
        )
        .unwrap()
    }

    #[test]
    fn pk_runs_every_density_over_the_velocities() {
        let d = deck(
            "FMETHOD = 30",
            "FLFACT,1,1.0,0.5\nFLFACT,2,0.0\nFLFACT,3,10.0,-20.0\nFLUTTER,30,PK,1,2,3\nMKAERO1,0.0,,,,,,,,+\n+,0.1\n",
        );
        let r = flutter_requests(&d).unwrap();
        assert_eq!(r.len(), 1);
        let runs = &r[0].runs;
        assert_eq!(runs.len(), 2);
        assert_eq!((runs[0].density_kg_m3, runs[1].density_kg_m3), (0.5, 0.25));
        assert_eq!(runs[1].velocities_m_s, vec![10.0, 20.0]);
        assert_eq!(r[0].reference_chord_m, 1.0);
    }

    #[test]
    fn pknl_pairs_and_the_refusals_name_the_card() {
        let d = deck(
            "FMETHOD = 30",
            "FLFACT,1,1.0,1.0,0.5\nFLFACT,2,0.0,0.0,0.0\nFLFACT,3,10.0,20.0,30.0\nFLUTTER,30,PKNL,1,2,3\n",
        );
        let runs = &flutter_requests(&d).unwrap()[0].runs;
        assert_eq!(runs[0].velocities_m_s, vec![10.0, 20.0]);
        assert_eq!(runs[1].velocities_m_s, vec![30.0]);
        for (bulk, words) in [
            (
                "FLFACT,1,1.0\nFLFACT,2,0.5\nFLFACT,3,10.0\nFLUTTER,30,PK,1,2,3\n",
                &["requests.bdf:9", "FLFACT 2", "Mach 0.5"][..],
            ),
            (
                "FLFACT,1,1.0\nFLFACT,2,0.0\nFLFACT,3,10.0\nFLUTTER,30,KE,1,2,3\n",
                &["requests.bdf:11", "FLUTTER 30", "METHOD KE"],
            ),
            (
                "FLFACT,1,1.0\nFLFACT,3,10.0\nFLUTTER,30,PK,1,2,3\n",
                &["FLUTTER 30", "MACH = 2: no FLFACT 2"],
            ),
        ] {
            let e = flutter_requests(&deck("FMETHOD = 30", bulk))
                .unwrap_err()
                .to_string();
            for w in words {
                assert!(e.contains(w), "{w}: {e}");
            }
        }
        let e = flutter_requests(&deck("SOL 145", ""))
            .unwrap_err()
            .to_string();
        assert!(e.contains("without FMETHOD"), "{e}");
    }

    #[test]
    fn trim_maps_anglea_and_q_and_refuses_what_a_clamped_wing_has_not() {
        let d = deck("TRIM = 1", "TRIM,1,0.0,100.0,ANGLEA,0.05,URDD3,0.0\n");
        let t = &trim_requests(&d).unwrap()[0];
        assert_eq!(t.alpha_rad, 0.05);
        assert_eq!(t.speed_m_s, 20.0);
        for (bulk, words) in [
            (
                "TRIM,1,0.0,100.0,ANGLEA,0.05,URDD3,9.81\n",
                &["TRIM 1", "URDD3 = 9.81"][..],
            ),
            ("TRIM,1,0.0,100.0,ANGLEA,0.05\n", &["URDD3 is free"]),
            ("TRIM,1,0.5,100.0,ANGLEA,0.05,URDD3,0.0\n", &["MACH 0.5"]),
            (
                "TRIM,1,0.0,100.0,ANGLEA,0.05,URDD3,0.0,,+\n+,FLAP,0.1\n",
                &["FLAP: neither"],
            ),
        ] {
            let e = trim_requests(&deck("TRIM = 1", bulk))
                .unwrap_err()
                .to_string();
            for w in words {
                assert!(e.contains(w), "{w}: {e}");
            }
        }
    }
}
