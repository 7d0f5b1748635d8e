//! The gust request of a Nastran deck (SOL 146: `GUST =` in a subcase), cross-referenced: the GUST card (SID,
//! DLOAD, WG, X0, V), the dynamic load it names (a TLOAD1, or a DLOAD combination of TLOAD1s) and each TLOAD1's
//! TABLED1 time function. Nastran's gust angle at the aerodynamic x [m] and time t [s] is
//!   alpha_g(x, t) = WG sum_i S S_i T_i(t - tau_i - (x - X0) / V)
//! (T_i the TABLED1 of the i-th TLOAD1, tau_i its DELAY, S and S_i the DLOAD scales, 1 for a lone TLOAD1), its
//! vertical velocity w = V alpha_g [m/s] along +z of the aerodynamic frame: a gust frozen in the air, which moves
//! aft at the flight speed V. What flexrom cannot fly is refused by card, id and place: the frequency-domain loads
//! RLOAD1/RLOAD2, TLOAD2, the tables TABLED2/3/4, a DELAY card, an excitation other than LOAD, a GUST whose DLOAD
//! is in no card.

use crate::bdf::cards::{Delay, Tload1};
use crate::bdf::{Deck, Location};
use crate::model::aero_requests::{AeroRequestError, aero_card, refused, requesting};

/// One time function of a gust request: a TLOAD1 with its table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GustTimeFunction {
    /// The TLOAD1's SID.
    pub tload1: u32,
    /// Its TABLED1's id.
    pub table: u32,
    /// The scale S S_i of a DLOAD combination (1 for a lone TLOAD1).
    pub scale: f64,
    /// The TLOAD1's delay tau [s].
    pub delay_s: f64,
    /// The TABLED1's points (t [s], T), t not decreasing; T is held at its end values outside them.
    pub points: Vec<(f64, f64)>,
}

/// A subcase's gust request.
#[derive(Debug, Clone, serde::Serialize)]
pub struct GustRequest {
    /// The subcase.
    pub subcase: u32,
    /// The GUST card's id.
    pub gust_id: u32,
    /// The dynamic load it names (a TLOAD1 or DLOAD SID).
    pub dload: u32,
    /// WG: the gust velocity over the flight velocity [rad].
    pub wg: f64,
    /// X0: the aerodynamic x [m] the gust reaches at t = 0 (where the time functions' t = 0 is).
    pub x0_m: f64,
    /// V: the flight speed [m/s].
    pub speed_m_s: f64,
    /// Air density [kg/m^3] (AERO RHOREF).
    pub density_kg_m3: f64,
    /// The time functions, summed.
    pub functions: Vec<GustTimeFunction>,
    /// The GUST card.
    pub loc: Location,
}

/// The dynamic-load cards a gust cannot fly (frequency-domain loads, the other transient load) and the tables
/// flexrom does not read.
const NOT_FLOWN_LOADS: &[&str] = &["RLOAD1", "RLOAD2", "TLOAD2"];
const NOT_READ_TABLES: &[&str] = &["TABLED2", "TABLED3", "TABLED4"];

/// The unread card (of the kinds `names`) whose first field is `id`, if any: (its name, where it is).
fn unread<'d>(deck: &'d Deck, names: &[&str], id: u32) -> Option<(&'d str, &'d Location)> {
    deck.unsupported
        .iter()
        .find(|c| {
            names.contains(&c.name.as_str())
                && c.fields.first().and_then(|f| f.trim().parse::<u32>().ok()) == Some(id)
        })
        .map(|c| (c.name.as_str(), &c.loc))
}

/// The TLOAD1 of SID `id` with its table as a time function scaled by `scale`, or the refusal (the referencing card
/// `by` at `by_loc` when there is no such TLOAD1).
fn time_function(
    deck: &Deck,
    id: u32,
    scale: f64,
    by: &str,
    by_loc: &Location,
) -> Result<GustTimeFunction, AeroRequestError> {
    let req = &deck.aero.requests;
    let found: Vec<&Tload1> = req.tload1.iter().filter(|t| t.id == id).collect();
    let t = match found.as_slice() {
        [t] => *t,
        [a, ..] => {
            return Err(refused(
                &a.loc,
                format!("TLOAD1 {id}"),
                format!(
                    "{} TLOAD1 cards share SID {id}: combine loads with a DLOAD",
                    found.len()
                ),
            ));
        }
        [] => {
            if let Some((name, loc)) = unread(deck, NOT_FLOWN_LOADS, id) {
                return Err(refused(
                    loc,
                    format!("{name} {id}"),
                    format!(
                        "the dynamic load of {by}: flexrom flies a gust in the time domain from a TLOAD1 with a \
                         TABLED1 only ({name} is not read)"
                    ),
                ));
            }
            return Err(refused(
                by_loc,
                by.into(),
                format!("its dynamic load {id} is in no TLOAD1 (or DLOAD) card of the deck"),
            ));
        }
    };
    let name = format!("TLOAD1 {id}");
    if t.excitation != "LOAD" {
        return Err(refused(
            &t.loc,
            name,
            format!(
                "TYPE {}: a gust's time function is a load (TYPE 0, LOAD), not an enforced motion",
                t.excitation
            ),
        ));
    }
    let delay_s = match t.delay {
        Delay::Time(tau) => tau,
        Delay::Card(n) => {
            return Err(refused(
                &t.loc,
                name,
                format!(
                    "DELAY = {n}: DELAY cards are not read by flexrom; give the delay [s] as a real"
                ),
            ));
        }
    };
    let table = match req.tabled1.iter().find(|x| x.id == t.table_id) {
        Some(x) => x,
        None => {
            if let Some((tname, loc)) = unread(deck, NOT_READ_TABLES, t.table_id) {
                return Err(refused(
                    loc,
                    format!("{tname} {}", t.table_id),
                    format!("the time function of {name}: flexrom reads TABLED1 tables only"),
                ));
            }
            return Err(refused(
                &t.loc,
                name,
                format!(
                    "TID = {}: no TABLED1 {} in the deck",
                    t.table_id, t.table_id
                ),
            ));
        }
    };
    Ok(GustTimeFunction {
        tload1: t.id,
        table: table.id,
        scale,
        delay_s,
        points: table.points.clone(),
    })
}

/// The gust requests of the deck's subcases (`GUST =`); none when no subcase asks for one (a SOL 146 deck without
/// GUST = is an error). A subcase's `DLOAD =`, when given, must select the GUST's DLOAD.
pub fn gust_requests(deck: &Deck) -> Result<Vec<GustRequest>, AeroRequestError> {
    let req = &deck.aero.requests;
    let mut out = Vec::new();
    for (s, id) in requesting(deck, |s| s.gust, 146, "GUST", "GUST")? {
        let g = req.gust.iter().find(|g| g.id == id).ok_or_else(|| {
            AeroRequestError::NoRequest(format!(
                "subcase {}: GUST = {id}, and the deck has no GUST {id}",
                s.id
            ))
        })?;
        let name = format!("GUST {}", g.id);
        if let Some(d) = s.dload
            && d != g.dload
        {
            return Err(refused(
                &g.loc,
                name,
                format!(
                    "subcase {} selects DLOAD = {d}, and the GUST's DLOAD is {}: they must be the same load",
                    s.id, g.dload
                ),
            ));
        }
        let aero = aero_card(deck, &g.loc, name.clone())?;
        let combos: Vec<_> = req.dload.iter().filter(|c| c.id == g.dload).collect();
        let functions = match combos.as_slice() {
            [] => vec![time_function(deck, g.dload, 1.0, &name, &g.loc)?],
            [c] => {
                if req.tload1.iter().any(|t| t.id == c.id) {
                    return Err(refused(
                        &c.loc,
                        format!("DLOAD {}", c.id),
                        format!(
                            "SID {} is both a DLOAD and a TLOAD1: the ids must differ",
                            c.id
                        ),
                    ));
                }
                let by = format!("DLOAD {}", c.id);
                c.loads
                    .iter()
                    .map(|&(si, li)| time_function(deck, li, c.scale * si, &by, &c.loc))
                    .collect::<Result<Vec<_>, _>>()?
            }
            [c, ..] => {
                return Err(refused(
                    &c.loc,
                    format!("DLOAD {}", c.id),
                    format!("{} DLOAD cards share SID {}", combos.len(), c.id),
                ));
            }
        };
        out.push(GustRequest {
            subcase: s.id,
            gust_id: g.id,
            dload: g.dload,
            wg: g.wg,
            x0_m: g.x0_m,
            speed_m_s: g.v_m_s,
            density_kg_m3: aero.rhoref,
            functions,
            loc: g.loc.clone(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deck(case: &str, bulk: &str) -> Deck {
        crate::bdf::parse_str(
            &format!("CEND\n{case}\nBEGIN BULK\nAERO,0,,1.0,0.5\n{bulk}ENDDATA\n"),
            "gust.bdf",
        )
        .unwrap()
    }

    const TABLE: &str = "TABLED1,9,,,,,,,,+\n+,0.0,0.0,0.5,1.0,1.0,0.0,ENDT\n";

    #[test]
    fn gust_with_a_tload1_and_a_dload_combination() {
        let d = deck(
            "GUST = 7\nDLOAD = 8",
            &format!("GUST,7,8,0.01,-2.0,30.0\nTLOAD1,8,1,0.1,,9\n{TABLE}"),
        );
        let r = gust_requests(&d).unwrap();
        assert_eq!(r.len(), 1);
        let g = &r[0];
        assert_eq!(
            (
                g.gust_id,
                g.dload,
                g.wg,
                g.x0_m,
                g.speed_m_s,
                g.density_kg_m3
            ),
            (7, 8, 0.01, -2.0, 30.0, 0.5)
        );
        assert_eq!(
            g.functions,
            vec![GustTimeFunction {
                tload1: 8,
                table: 9,
                scale: 1.0,
                delay_s: 0.1,
                points: vec![(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)],
            }]
        );
        let d = deck(
            "GUST = 7",
            &format!(
                "GUST,7,8,0.01,0.0,30.0\nDLOAD,8,2.0,0.5,11,-1.0,12\nTLOAD1,11,1,,,9\nTLOAD1,12,1,,LOAD,9\n{TABLE}"
            ),
        );
        let f = &gust_requests(&d).unwrap()[0].functions;
        assert_eq!(
            f.iter().map(|f| (f.tload1, f.scale)).collect::<Vec<_>>(),
            vec![(11, 1.0), (12, -2.0)]
        );
    }

    #[test]
    fn what_is_not_flown_is_refused_by_card_and_line() {
        for (case, bulk, words) in [
            (
                "GUST = 7",
                format!("GUST,7,8,0.01,0.0,30.0\nRLOAD1,8,1,,,9\n{TABLE}"),
                &["gust.bdf:6", "RLOAD1 8", "time domain"][..],
            ),
            (
                "GUST = 7",
                "GUST,7,8,0.01,0.0,30.0\n".to_string(),
                &["gust.bdf:5", "GUST 7", "in no TLOAD1"],
            ),
            (
                "GUST = 7",
                "GUST,7,8,0.01,0.0,30.0\nTLOAD1,8,1,,,9\nTABLED2,9,0.0,,,,,,,+\n+,0.0,0.0,1.0,1.0,ENDT\n"
                    .to_string(),
                &["gust.bdf:7", "TABLED2 9", "TABLED1 tables only"],
            ),
            (
                "GUST = 7",
                format!("GUST,7,8,0.01,0.0,30.0\nTLOAD1,8,1,5,,9\n{TABLE}"),
                &["gust.bdf:6", "TLOAD1 8", "DELAY = 5"],
            ),
            (
                "GUST = 7",
                format!("GUST,7,8,0.01,0.0,30.0\nTLOAD1,8,1,,DISP,9\n{TABLE}"),
                &["TLOAD1 8", "TYPE DISP"],
            ),
            (
                "GUST = 7\nDLOAD = 3",
                format!("GUST,7,8,0.01,0.0,30.0\nTLOAD1,8,1,,,9\n{TABLE}"),
                &["gust.bdf:6", "GUST 7", "DLOAD = 3"],
            ),
            (
                "GUST = 7",
                "GUST,7,8,0.01,0.0,30.0\nTLOAD1,8,1,,,9\n".to_string(),
                &["TLOAD1 8", "no TABLED1 9"],
            ),
        ] {
            let e = gust_requests(&deck(case, &bulk)).unwrap_err().to_string();
            for w in words {
                assert!(e.contains(w), "{w}: {e}");
            }
        }
        let sol = crate::bdf::parse_str(
            "SOL 146\nCEND\nBEGIN BULK\nAERO,0,,1.0,0.5\nENDDATA\n",
            "gust.bdf",
        )
        .unwrap();
        let e = gust_requests(&sol).unwrap_err().to_string();
        assert!(e.contains("without GUST"), "{e}");
        let e = gust_requests(&deck("GUST = 4", ""))
            .unwrap_err()
            .to_string();
        assert!(e.contains("no GUST 4"), "{e}");
    }
}
