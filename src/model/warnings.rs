//! Findings of the cross-referencing stage that stop an analysis but not the reading: subcases
//! that select LOAD, SPC or MPC sets flexrom cannot build (defined only by cards it does not
//! model, such as SPCADD, SPCD, PLOAD4, MPC, or not defined at all), and LOAD combinations with
//! such terms. `inspect` lists them as warnings; an analysis of the subcase refuses them.

use super::loads::LoadData;
use crate::bdf::{Deck, Issue, Location, Scope};
use std::collections::BTreeMap;

/// Unsupported cards whose field 1 is the id of a set selected by case control `LOAD =`.
const LOAD_SET_CARDS: &[&str] = &[
    "FORCE1", "FORCE2", "MOMENT1", "MOMENT2", "PLOAD", "PLOAD1", "PLOAD2", "PLOAD4", "PLOADX1",
    "RFORCE", "RFORCE1", "ACCEL", "ACCEL1", "SLOAD", "SPCD", "DEFORM",
];
/// ... by `SPC =`.
const SPC_SET_CARDS: &[&str] = &["SPCADD", "SPCAX", "GMSPC"];
/// ... by `MPC =`.
const MPC_SET_CARDS: &[&str] = &["MPC", "MPCADD", "MPCAX"];

/// Set id -> (card names, location of the first) for the unsupported cards of one family.
type SetCards<'a> = BTreeMap<u32, (Vec<&'a str>, &'a Location)>;

fn set_cards<'a>(deck: &'a Deck, family: &[&str]) -> SetCards<'a> {
    let mut out: SetCards = BTreeMap::new();
    for c in &deck.unsupported {
        if !family.contains(&c.name.as_str()) {
            continue;
        }
        let Some(sid) = c.fields.first().and_then(|t| t.parse::<u32>().ok()) else {
            continue;
        };
        let e = out.entry(sid).or_insert_with(|| (Vec::new(), &c.loc));
        if !e.0.contains(&c.name.as_str()) {
            e.0.push(&c.name);
        }
    }
    out
}

/// Why set `sid` cannot be built, and where its cards are.
fn why(kind: &str, sid: u32, cards: &SetCards) -> (String, Option<Location>) {
    match cards.get(&sid) {
        Some((names, loc)) => (
            format!(
                "{kind} set {sid} is defined only by {} (first at {loc}), which flexrom does \
                 not model",
                names.join(", ")
            ),
            Some((*loc).clone()),
        ),
        None => (format!("the deck has no {kind} set {sid}"), None),
    }
}

/// Every finding about load combinations and the subcases' set selections.
pub(crate) fn check_sets(deck: &Deck, loads: &LoadData) -> Vec<Issue> {
    let mut issues = Vec::new();
    let load_cards = set_cards(deck, LOAD_SET_CARDS);
    let applicable = |l: u32| loads.nodal_sets.contains_key(&l) || loads.grav_sets.contains_key(&l);
    // LOAD combinations with terms flexrom cannot apply: which terms, per combination.
    let mut partial: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
    for c in &deck.load_combinations {
        for &(_, l) in &c.terms {
            if applicable(l) {
                continue;
            }
            partial.entry(c.sid).or_default().push(l);
            let (msg, _) = why("load", l, &load_cards);
            issues.push(Issue::at(
                c.loc.clone(),
                Some("LOAD"),
                Scope::Reading,
                format!("LOAD {} combines set {l}, but {msg}", c.sid),
            ));
        }
    }
    let subcases = deck.case_control.effective_subcases();
    if subcases.is_empty() {
        return issues;
    }
    let spc_cards = set_cards(deck, SPC_SET_CARDS);
    let mpc_cards = set_cards(deck, MPC_SET_CARDS);
    let mut push = |id: u32, loc: Option<Location>, msg: String| {
        issues.push(Issue {
            loc,
            card: None,
            field: None,
            scope: Scope::Subcase(id),
            msg,
        })
    };
    for s in &subcases {
        if let Some(l) = s.load {
            if !loads.has_load_set(l) {
                let (msg, loc) = why("load", l, &load_cards);
                push(s.id, loc, format!("selects LOAD = {l}, but {msg}"));
            } else if let Some(terms) = partial.get(&l) {
                let loc = deck
                    .load_combinations
                    .iter()
                    .find(|c| c.sid == l)
                    .map(|c| c.loc.clone());
                push(
                    s.id,
                    loc,
                    format!(
                        "selects LOAD = {l}, which combines sets {terms:?} flexrom cannot build"
                    ),
                );
            }
        }
        if let Some(c) = s.spc
            && !loads.spc_sets.contains_key(&c)
        {
            let (msg, loc) = why("constraint", c, &spc_cards);
            push(s.id, loc, format!("selects SPC = {c}, but {msg}"));
        }
        if let Some(m) = s.mpc {
            let (msg, loc) = why("multipoint-constraint", m, &mpc_cards);
            push(s.id, loc, format!("selects MPC = {m}: {msg}"));
        }
    }
    issues
}
