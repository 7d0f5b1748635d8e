//! The Deck: every card of the input, typed where flexrom gives it meaning, raw otherwise.

use super::card_list::CardList;
use super::cards::*;
use super::case_control::CaseControl;
use super::error::{BdfError, FileId, Location};
use super::issue::{Issue, Scope};
use super::lines::CardBuffer;
use super::reader::CardReader;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// A card flexrom does not interpret, kept with its fields and location.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RawCard {
    pub name: String,
    pub fields: Vec<String>,
    pub loc: Location,
}

/// The syntax-level content of one or more BDF files.
#[derive(Debug, Default)]
pub struct Deck {
    /// Files read, in order (including INCLUDEd files).
    pub files: Vec<PathBuf>,
    pub case_control: CaseControl,
    /// The GRID cards (in pieces for a deck read in parallel, see [`CardList`]).
    pub grids: CardList<Grid>,
    /// GRDSET (Nastran allows one): defaults for blank GRID fields, applied when the deck is
    /// complete.
    pub grdsets: Vec<Grdset>,
    pub cord2: Vec<Cord2>,
    pub cord1: Vec<Cord1>,
    /// The CBEAM and CBAR cards, in pieces as the grids.
    pub beams: CardList<Beam>,
    pub pbeams: Vec<PBeam>,
    pub pbars: Vec<PBar>,
    pub pshapes: Vec<PShape>,
    pub mat1s: Vec<Mat1>,
    pub conm2s: Vec<Conm2>,
    pub rbe2s: Vec<Rbe2>,
    pub rbars: Vec<Rbar>,
    pub spcs: Vec<Spc>,
    pub nodal_loads: Vec<NodalLoad>,
    pub load_combinations: Vec<LoadCombination>,
    pub gravs: Vec<Grav>,
    pub params: Vec<Param>,
    pub eigrls: Vec<Eigrl>,
    /// The aerodynamic model's cards (CAERO1, PAERO1, AERO, AEROS, AEFACT, SET1, splines, AESURF, AELIST).
    pub aero: AeroCards,
    /// Cards flexrom does not interpret.
    pub unsupported: Vec<RawCard>,
    /// Count of every bulk card by name (supported and unsupported).
    pub card_counts: BTreeMap<String, usize>,
    /// Count of the unsupported cards by name.
    pub unsupported_counts: BTreeMap<String, usize>,
    /// Non-fatal findings (ignored text, parameters without effect, ...).
    pub warnings: Vec<String>,
    /// What flexrom reads past but does not model (superelement grids, warping points, stray
    /// lines, part superelements): warnings in `inspect`, errors where an analysis needs them.
    pub issues: Vec<Issue>,
    /// Part superelements (`BEGIN SUPER = n` sections): counted, their cards not read.
    pub parts: Vec<Part>,
}

/// A part superelement section of the bulk data (`BEGIN SUPER = n`, `BEGIN BULK SUPER = n`,
/// `BEGIN AUXMODEL = n`, ...): where it starts, what the BEGIN line names, how many cards it has.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Part {
    /// The BEGIN line's qualifier, upper case (e.g. `SUPER=10`).
    pub name: String,
    pub cards: usize,
    pub loc: Location,
}

/// Append `src` to `dst`; an empty `dst` takes `src`'s buffer (no copy).
fn join<T>(dst: &mut Vec<T>, src: Vec<T>) {
    if dst.is_empty() {
        *dst = src;
    } else {
        dst.extend(src);
    }
}

fn bump(map: &mut BTreeMap<String, usize>, name: &str) {
    match map.get_mut(name) {
        Some(n) => *n += 1,
        None => {
            map.insert(name.to_string(), 1);
        }
    }
}

impl Deck {
    /// Interpret one finished card.
    pub(crate) fn add_card(&mut self, card: &CardBuffer, file: FileId) -> Result<(), BdfError> {
        let r = CardReader::new(card, file);
        let name = card.name.as_str();
        bump(&mut self.card_counts, name);
        match name {
            "GRID" => {
                let g = Grid::read(&r)?;
                if g.seid != 0 {
                    self.issues.push(r.issue(
                        8,
                        "SEID",
                        Scope::Analysis,
                        format!(
                            "grid {} belongs to superelement {}: flexrom models the residual \
                             structure only",
                            g.id, g.seid
                        ),
                    ));
                }
                self.grids.push(g);
            }
            "GRDSET" => self.grdsets.push(Grdset::read(&r)?),
            "CORD2R" => self.cord2.push(Cord2::read(&r, CoordKind::Rectangular)?),
            "CORD2C" => self.cord2.push(Cord2::read(&r, CoordKind::Cylindrical)?),
            "CORD2S" => self.cord2.push(Cord2::read(&r, CoordKind::Spherical)?),
            "CORD1R" => self.cord1.extend(Cord1::read(&r, CoordKind::Rectangular)?),
            "CORD1C" => self.cord1.extend(Cord1::read(&r, CoordKind::Cylindrical)?),
            "CORD1S" => self.cord1.extend(Cord1::read(&r, CoordKind::Spherical)?),
            "CBEAM" => {
                let b = Beam::read(&r, BeamCard::Cbeam)?;
                for (k, (i, n)) in [(17, "SA"), (18, "SB")].into_iter().enumerate() {
                    if b.warping[k] != 0 {
                        self.issues.push(r.issue(
                            i,
                            n,
                            Scope::Analysis,
                            format!(
                                "CBEAM {}: warping scalar point {} is not modelled by flexrom",
                                b.id, b.warping[k]
                            ),
                        ));
                    }
                }
                self.beams.push(b);
            }
            "CBAR" => self.beams.push(Beam::read(&r, BeamCard::Cbar)?),
            "PBEAM" => self.pbeams.push(PBeam::read(&r)?),
            "PBAR" => self.pbars.push(PBar::read(&r)?),
            "PBEAML" => self.pshapes.push(PShape::read(&r, false)?),
            "PBARL" => self.pshapes.push(PShape::read(&r, true)?),
            "MAT1" => self.mat1s.push(Mat1::read(&r)?),
            "CONM2" => self.conm2s.push(Conm2::read(&r)?),
            "RBE2" => self.rbe2s.push(Rbe2::read(&r)?),
            "RBAR" => self.rbars.push(Rbar::read(&r)?),
            "RBAR1" => self.rbars.push(Rbar::read_rbar1(&r)?),
            "SPC" => self.spcs.push(Spc::read_spc(&r)?),
            "SPC1" => self.spcs.push(Spc::read_spc1(&r)?),
            "FORCE" => self
                .nodal_loads
                .push(NodalLoad::read(&r, NodalLoadKind::Force)?),
            "MOMENT" => self
                .nodal_loads
                .push(NodalLoad::read(&r, NodalLoadKind::Moment)?),
            "LOAD" => self.load_combinations.push(LoadCombination::read(&r)?),
            "GRAV" => self.gravs.push(Grav::read(&r)?),
            "PARAM" => {
                let p = Param::read(&r)?;
                if p.name != "WTMASS" {
                    self.warnings.push(format!(
                        "{}: PARAM {} has no effect in flexrom",
                        p.loc, p.name
                    ));
                }
                self.params.push(p);
            }
            "EIGRL" => self.eigrls.push(Eigrl::read(&r)?),
            "CAERO1" => self.aero.caero1.push(Caero1::read(&r)?),
            "PAERO1" => {
                let p = Paero1::read(&r)?;
                if !p.bodies.is_empty() {
                    self.issues.push(r.issue(
                        2,
                        "B1",
                        Scope::Reading,
                        format!(
                            "PAERO1 {}: the bodies {:?} (CAERO2) are not modelled by flexrom: the \
                             lattice leaves them out",
                            p.id, p.bodies
                        ),
                    ));
                }
                self.aero.paero1.push(p);
            }
            "AERO" => self.aero.aero.push(Aero::read(&r)?),
            "AEROS" => self.aero.aeros.push(Aeros::read(&r)?),
            "AEFACT" => self.aero.aefact.push(Aefact::read(&r)?),
            "SET1" => self.aero.set1.push(Set1::read(&r)?),
            "SPLINE1" => self
                .aero
                .splines
                .push(Spline::read(&r, SplineCard::Spline1)?),
            "SPLINE2" => self
                .aero
                .splines
                .push(Spline::read(&r, SplineCard::Spline2)?),
            "SPLINE4" => self
                .aero
                .splines
                .push(Spline::read(&r, SplineCard::Spline4)?),
            "AESURF" => self.aero.aesurf.push(Aesurf::read(&r)?),
            "AELIST" => self.aero.aelist.push(Aelist::read(&r)?),
            "FLUTTER" => self.aero.requests.flutter.push(Flutter::read(&r)?),
            "FLFACT" => self.aero.requests.flfact.push(Flfact::read(&r)?),
            "MKAERO1" => {
                let m = Mkaero1::read(&r)?;
                if m.machs.iter().any(|&x| x != 0.0) {
                    self.issues.push(Issue::at(
                        r.location(),
                        Some(name),
                        Scope::Reading,
                        format!(
                            "Mach numbers {:?}: flexrom's vortex lattice is incompressible (Mach 0 only); \
                             a flutter analysis that uses them is refused",
                            m.machs
                        ),
                    ));
                }
                self.aero.requests.mkaero1.push(m);
            }
            "TRIM" => self.aero.requests.trim.push(Trim::read(&r)?),
            "AESTAT" => self.aero.requests.aestat.push(Aestat::read(&r)?),
            "GUST" => self.aero.requests.gust.push(GustCard::read(&r)?),
            "TABLED1" => self.aero.requests.tabled1.push(Tabled1::read(&r)?),
            "TLOAD1" => self.aero.requests.tload1.push(Tload1::read(&r)?),
            "MONPNT1" => self.aero.monpnt1.push(Monpnt1::read(&r)?),
            "AECOMP" => self.aero.aecomp.push(Aecomp::read(&r)?),
            "DLOAD" => self.aero.requests.dload.push(DloadCard::read(&r)?),
            _ => {
                if name.is_empty()
                    || !name.as_bytes()[0].is_ascii_alphabetic()
                    || !name.bytes().all(|b| b.is_ascii_alphanumeric())
                {
                    let msg = if name.starts_with('=') {
                        format!(
                            "'{name}': replication of the previous card ('=', '==', '*x', '=n' \
                             fields) is not supported by flexrom; write the cards out"
                        )
                    } else {
                        format!("'{name}' is not a card name")
                    };
                    return Err(BdfError::Syntax {
                        loc: r.location(),
                        msg,
                    });
                }
                bump(&mut self.unsupported_counts, name);
                if aero::READ_PAST.contains(&name) {
                    self.issues.push(Issue::at(
                        r.location(),
                        Some(name),
                        Scope::Reading,
                        format!(
                            "{name}: an aerodynamic card flexrom reads past (its vortex lattice is \
                             built from CAERO1 panels, SPLINE1/2/4 and AESURF only)"
                        ),
                    ));
                }
                let n = r.nfields();
                self.unsupported.push(RawCard {
                    name: name.to_string(),
                    fields: (1..=n).map(|i| r.text(i).to_string()).collect(),
                    loc: r.location(),
                });
            }
        }
        Ok(())
    }

    /// Give every GRID the GRDSET defaults for the fields it left blank (the deck complete: a
    /// GRDSET applies to the grids of every file, before it or after). A default superelement
    /// and a second GRDSET are findings.
    pub(crate) fn apply_grid_defaults(&mut self) {
        let Some(set) = self.grdsets.first().cloned() else {
            return;
        };
        let mut in_superelement = 0usize;
        for g in self.grids.iter_mut() {
            g.apply_defaults(&set);
            if g.blank.seid && set.seid != 0 {
                in_superelement += 1;
            }
        }
        if in_superelement > 0 {
            self.issues.push(Issue::at(
                set.loc.clone(),
                Some("GRDSET"),
                Scope::Analysis,
                format!(
                    "GRDSET puts {in_superelement} grid(s) in superelement {}: flexrom models the \
                     residual structure only",
                    set.seid
                ),
            ));
        }
        if let Some(second) = self.grdsets.get(1) {
            self.issues.push(Issue::at(
                second.loc.clone(),
                Some("GRDSET"),
                Scope::Analysis,
                format!(
                    "a second GRDSET: Nastran allows one; flexrom applied the first, at {}",
                    set.loc
                ),
            ));
        }
    }

    /// Keep a card whose text is not in fields (DEQATN): counted as unsupported, its text as
    /// one field.
    pub(crate) fn add_text_card(&mut self, name: &str, text: &str, loc: Location) {
        bump(&mut self.card_counts, name);
        bump(&mut self.unsupported_counts, name);
        self.unsupported.push(RawCard {
            name: name.to_string(),
            fields: vec![text.trim().to_string()],
            loc,
        });
    }

    /// Continue the text of the last text card.
    pub(crate) fn continue_text_card(&mut self, text: &str) {
        if let Some(f) = self
            .unsupported
            .last_mut()
            .and_then(|c| c.fields.last_mut())
        {
            f.push(' ');
            f.push_str(text.trim());
        }
    }

    /// Append the cards of `others`, in order (read after this deck's cards).
    pub(crate) fn append_all(&mut self, others: Vec<Deck>) {
        for d in others {
            self.append(d);
        }
    }

    /// Append the cards of `other` (read after this deck's cards).
    pub(crate) fn append(&mut self, other: Deck) {
        let Deck {
            files,
            case_control: _,
            grids,
            grdsets,
            cord2,
            cord1,
            beams,
            pbeams,
            pbars,
            pshapes,
            mat1s,
            conm2s,
            rbe2s,
            rbars,
            spcs,
            nodal_loads,
            load_combinations,
            gravs,
            params,
            eigrls,
            aero,
            unsupported,
            card_counts,
            unsupported_counts,
            warnings,
            issues,
            parts,
        } = other;
        join(&mut self.files, files);
        self.grids.append(grids);
        join(&mut self.grdsets, grdsets);
        join(&mut self.cord2, cord2);
        join(&mut self.cord1, cord1);
        self.beams.append(beams);
        join(&mut self.pbeams, pbeams);
        join(&mut self.pbars, pbars);
        join(&mut self.pshapes, pshapes);
        join(&mut self.mat1s, mat1s);
        join(&mut self.conm2s, conm2s);
        join(&mut self.rbe2s, rbe2s);
        join(&mut self.rbars, rbars);
        join(&mut self.spcs, spcs);
        join(&mut self.nodal_loads, nodal_loads);
        join(&mut self.load_combinations, load_combinations);
        join(&mut self.gravs, gravs);
        join(&mut self.params, params);
        join(&mut self.eigrls, eigrls);
        self.aero.append(aero);
        join(&mut self.unsupported, unsupported);
        for (k, v) in card_counts {
            *self.card_counts.entry(k).or_insert(0) += v;
        }
        for (k, v) in unsupported_counts {
            *self.unsupported_counts.entry(k).or_insert(0) += v;
        }
        join(&mut self.warnings, warnings);
        join(&mut self.issues, issues);
        join(&mut self.parts, parts);
    }

    /// Total number of bulk cards read.
    pub fn card_total(&self) -> usize {
        self.card_counts.values().sum()
    }

    /// The WTMASS parameter (mass = WTMASS * input mass), 1.0 when absent.
    pub fn wtmass(&self) -> f64 {
        self.params
            .iter()
            .rev()
            .find_map(|p| match (p.name.as_str(), &p.value) {
                ("WTMASS", ParamValue::Real(x)) => Some(*x),
                _ => None,
            })
            .unwrap_or(1.0)
    }
}
